"""The result of :func:`verification.solve_pin` (plain numpy; no dolfinx import here)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from hybrid import PinCase
from hybrid.output import fenicsx_method
from hybrid.results import jsonable
from hybrid.scenes.pin import HoleDistribution

from ..result import FieldResult

__all__ = ["PinStepState", "PinVerificationResult"]


@dataclass(frozen=True, eq=False)
class PinStepState:
    """The state at the end of one load step of the path: the plate's hole-edge stresses at
    the hole facets' midpoints (``theta``: degrees in (-180, 180], in the facets' order
    counter-clockwise from theta = 0, as :class:`hybrid.PinResult`'s; ``sigma_rr``,
    ``sigma_tt``, ``tau_rt``: stress units, tension positive, not normalised), the rigid
    core's displacement ``core_u`` (u_x, u_y; length) and the force ``core_force`` (F_x, F_y)
    the core exerts on the pin, on the modelled part per unit thickness (u_y, F_y = 0 on the
    half model)."""

    theta: np.ndarray
    sigma_rr: np.ndarray
    sigma_tt: np.ndarray
    tau_rt: np.ndarray
    core_u: tuple
    core_force: tuple

    def to_dict(self) -> dict:
        return jsonable({"theta": self.theta, "sigma_rr": self.sigma_rr,
                         "sigma_tt": self.sigma_tt, "tau_rt": self.tau_rt,
                         "core_u": self.core_u, "core_force": self.core_force})


@dataclass(eq=False)
class PinVerificationResult(FieldResult):
    """A converged displacement-based (Nitsche contact) solution of a :class:`hybrid.PinCase`
    on the half or the full model (``options["model"]``), in the terms of
    :class:`hybrid.PinResult` where they exist.

    Identical on every MPI rank. Angles in degrees from the bearing direction +x;
    stresses tension positive.

    ``bearing_stress``: P / (2 R) with P the pin load of the whole joint (twice the half
        model's ``reaction``, the full model's).
    ``reaction``: the force the rigid core exerts on the pin along +x on the modelled part (the
        assembled residual at the core's u_x dofs; > 0 pushing).
    ``contact_force``: the x-force the pin exerts on the plate, the integral of the plate's
        Nitsche traction ``lam_n n + lam_t t`` over the hole (equals ``reaction`` at
        convergence).
    ``hole``: :class:`hybrid.HoleDistribution` of the plate on the hole edge, divided by the
        bearing stress, at the midpoints of the hole facets (``theta``: their polar angles):
        the stress of the facet's plate cell there, in polar components (``sigma_rr``,
        ``tau_rt`` from the stress field, not from the multipliers). The edge midpoints are
        where the linear stress of a quadratic triangle is most accurate (at the vertices it
        oscillates from node to node by up to ~10 % at a stress concentration); a linear
        triangle's stress is constant.
    ``contact_half_angle``, ``stick_angle``, ``slip_angle``: the angular measure of the
        contact, stick and slip sets of the interface quadrature points (half of it on the full
        model; ``stick_angle`` and ``slip_angle`` NaN when frictionless); with a contact arc
        ``[-a, a]`` and a stick zone round theta = 0 they are its half angle and the stick /
        slip arc lengths on either side.
    ``facets``: per hole facet by increasing angle, ``theta_lo``, ``theta_hi`` and the
        fractions ``contact``, ``stick``, ``slip`` of its quadrature weight in each zone (the
        arcs, e.g. to check that they are contiguous).
    ``core_displacement``: the core's u_x (length). ``stats``, ``options``: as for
        :class:`~verification.VerificationResult`.
    ``fit_pressure``: an interference fit's mean contact pressure -lam_n over the hole at zero
        load, after the install (stress units; Lame's p0, as :attr:`hybrid.PinResult.fit_pressure`);
        None otherwise.
    ``bypass_stress``: the far-field (bypass) stress at the end of the path (stress units,
        tension > 0; 0 without bypass), as :attr:`hybrid.PinResult.bypass_stress`.
    ``steps``: :class:`PinStepState` at the end of every load step of the case's history
        (the bypass-first history: of its bearing step only).
    ``channels``: the described load channels (:func:`hybrid.describe`) at the end of the path,
        as :attr:`hybrid.PinResult.channels`: ``pin_x`` (and ``pin_y`` on the full model)
        ``{"u": the core's displacement (length), "F": the force the core exerts on the pin on
        the modelled part}``, ``bypass`` ``{"p": the far-field stress}`` with bypass.
    """

    case: PinCase
    bearing_stress: float
    reaction: float
    contact_force: float
    contact_half_angle: float
    stick_angle: float
    slip_angle: float
    hole: HoleDistribution
    facets: dict
    core_displacement: float
    stats: dict
    options: dict
    fit_pressure: Optional[float] = None
    bypass_stress: float = 0.0
    steps: tuple = ()
    channels: dict = field(default_factory=dict)
    _stress_at: Optional[Callable[[np.ndarray], np.ndarray]] = field(default=None, repr=False)

    DESCRIPTION = {
        **FieldResult.DESCRIPTION,
        "normalization": "hole stresses (sigma_rr, tau_rt, sigma_tt, peaks) are divided by the "
                         "bearing stress P / (2 R); angles in degrees from the load axis +x; "
                         "bearing_stress in stress units, reaction and forces of the half model "
                         "per unit thickness",
    }

    @property
    def method(self) -> str:
        return fenicsx_method(self.options["degree"], self.options["level"])

    def sigma_tt_at(self, theta_deg: float) -> float:
        """The hole-edge hoop stress / bearing stress at the hole point nearest ``theta_deg``."""
        return float(self.hole.sigma_tt[np.argmin(np.abs(self.hole.theta - theta_deg))])

    def to_dict(self) -> dict:
        """Plain data (JSON-able): meta, case, options, the hole and contact zones, stats."""
        return jsonable({
            "meta": self.meta(), "case": self.case.to_dict(), "options": self.options,
            "bearing_stress": self.bearing_stress, "reaction": self.reaction,
            "contact_force": self.contact_force, "contact_half_angle": self.contact_half_angle,
            "stick_angle": self.stick_angle, "slip_angle": self.slip_angle,
            "hole": self.hole.to_dict(), "peaks": self.hole.peaks(),
            "facets": {k: np.asarray(v).tolist() for k, v in self.facets.items()},
            "core_displacement": self.core_displacement, "fit_pressure": self.fit_pressure,
            "bypass_stress": self.bypass_stress,
            "steps": [st.to_dict() for st in self.steps],
            "channels": self.channels, "stats": self.stats,
        })
