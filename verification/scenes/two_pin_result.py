"""The result of :func:`verification.solve_two_pin` (plain numpy; no dolfinx import here)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from hybrid import TwoPinCase
from hybrid.output import fenicsx_method
from hybrid.results import jsonable

from ..result import FieldResult

__all__ = ["TwoPinHole", "TwoPinVerificationResult"]


@dataclass(frozen=True, eq=False)
class TwoPinHole:
    """One hole's edge, in the terms of :class:`hybrid.TwoPinHoleEdge`: ``theta`` (degrees about
    the hole's centre, [0, 180], the facet midpoints), the plate's ``sigma_rr``, ``tau_rt``,
    ``sigma_tt`` there (from the stress field), all divided by the joint's mean bearing stress
    P / (4 R); ``contact_arc`` (from, to) degrees: from the first facet in contact over the
    angular measure of the contact set (the arc's ends for a contiguous arc; NaN if the hole
    carries nothing); ``facets``: per facet ``theta_lo``, ``theta_hi`` and the fractions
    ``contact``, ``stick``, ``slip`` of its quadrature weight (NaN where the law has no such
    zone)."""

    theta: np.ndarray
    sigma_rr: np.ndarray
    tau_rt: np.ndarray
    sigma_tt: np.ndarray
    contact_arc: tuple
    facets: dict

    def to_dict(self) -> dict:
        return {"theta": self.theta, "sigma_rr": self.sigma_rr, "tau_rt": self.tau_rt,
                "sigma_tt": self.sigma_tt, "contact_arc": self.contact_arc,
                "facets": {k: np.asarray(v).tolist() for k, v in self.facets.items()}}


@dataclass(eq=False)
class TwoPinVerificationResult(FieldResult):
    """A converged Nitsche solution of a :class:`hybrid.TwoPinCase` on the half model, with
    the names of :class:`hybrid.TwoPinResult`.

    ``channels``: ``{"link_x": {"u": link displacement along +x (length), "F": the link's force
    on the whole joint}}`` (F: twice the half model's core reaction, the assembled residual at
    both cores' u_x dofs); ``pin_loads`` (P_1, P_2): each pin's bearing load along +x on the
    whole joint, the x resultant of its interface's Nitsche traction ``lam_n n + lam_t t``
    (force per unit thickness; 0.0 exactly for a pin out of contact); ``load_share``
    P_k / (P_1 + P_2); ``bearing_stress`` P_k / (2 R); ``mean_bearing_stress`` P / (4 R) with
    P = P_1 + P_2; ``holes``: one :class:`TwoPinHole` per hole. ``stats``, ``options``: as for
    :class:`~verification.VerificationResult`.
    """

    case: TwoPinCase
    channels: dict
    pin_loads: tuple
    load_share: tuple
    bearing_stress: tuple
    mean_bearing_stress: float
    holes: tuple
    stats: dict
    options: dict
    _stress_at: Optional[Callable[[np.ndarray], np.ndarray]] = field(default=None, repr=False)

    DESCRIPTION = {
        **FieldResult.DESCRIPTION,
        "normalization": "hole-edge stresses divided by the mean bearing stress P / (4 R), P the "
                         "sum of the pin loads; pin_loads, bearing_stress and the channels' "
                         "forces of the whole joint (both halves)",
        "theta": "degrees about each hole's centre from the load axis +x, counter-clockwise",
    }

    @property
    def method(self) -> str:
        return fenicsx_method(self.options["degree"], self.options["level"])

    def to_dict(self) -> dict:
        """Plain data (JSON-able), with the keys of :meth:`hybrid.TwoPinResult.to_dict` where
        they exist."""
        return jsonable({
            "meta": self.meta(), "case": self.case.to_dict(), "options": self.options,
            "pin_loads": self.pin_loads, "load_share": self.load_share,
            "bearing_stress": self.bearing_stress,
            "mean_bearing_stress": self.mean_bearing_stress, "channels": self.channels,
            "holes": [h.to_dict() for h in self.holes], "stats": self.stats,
        })
