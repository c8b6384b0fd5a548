"""The result of :func:`verification.solve_punch` (plain numpy; no dolfinx import here)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from hybrid import PairState, PunchCase, SurfaceDistribution, describe
from hybrid.output import fenicsx_method
from hybrid.results import jsonable
from hybrid.scenes.punch import PunchResult

from ..result import FieldResult

__all__ = ["VerificationResult", "HistoryStep"]


@dataclass(frozen=True, eq=False)
class HistoryStep:
    """The state at the end of one load step, with the names of :class:`hybrid.PunchStep`.

    ``x``: x / w of the interface facets' midpoints (increasing); ``t_n``, ``t_t``: the
    facet means of the Nitsche multipliers, the block's surface traction (stress units,
    t_n < 0 in compression, t_t along +x); ``pair_states``: :class:`hybrid.PairState` per
    facet, the state of most of its quadrature weight (OPEN: not in contact, SLIP: on the
    Coulomb limit, else STICK; frictionless contact is SLIP); ``slip_direction``: +-1 along
    x for slipping facets (the sign of t_t, the block dragged along the punch's slip), else 0;
    ``platen_u`` (u_x, u_y) and
    ``platen_force`` (F_x, F_y): the platen's displacement and the force on the punch top
    (per unit thickness, F_y < 0 presses; F_x = 0 where the platen x is not driven);
    ``newton_iterations``: per sub-step of the step."""

    x: np.ndarray
    t_n: np.ndarray
    t_t: np.ndarray
    pair_states: tuple
    slip_direction: np.ndarray
    platen_u: tuple
    platen_force: tuple
    newton_iterations: tuple

    def __post_init__(self) -> None:
        n = len(self.x)
        for name in ("x", "t_n", "t_t", "slip_direction"):
            a = np.array(getattr(self, name), float)
            if a.shape != (n,):
                raise ValueError(f"step array {name} has shape {a.shape}, expected ({n},)")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        states = tuple(PairState(p) for p in self.pair_states)
        if len(states) != n:
            raise ValueError(f"{len(states)} pair states for {n} interface points")
        object.__setattr__(self, "pair_states", states)
        for name in ("platen_u", "platen_force"):
            v = tuple(float(c) for c in getattr(self, name))
            if len(v) != 2:
                raise ValueError(f"{name} must be (x, y), got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)
        object.__setattr__(self, "newton_iterations", tuple(int(i) for i in self.newton_iterations))

    def to_dict(self) -> dict:
        return {"x": self.x.tolist(), "t_n": self.t_n.tolist(), "t_t": self.t_t.tolist(),
                "pair_states": [p.name for p in self.pair_states],
                "slip_direction": self.slip_direction.tolist(), "platen_u": list(self.platen_u), "platen_force": list(self.platen_force),
                "newton_iterations": list(self.newton_iterations)}


@dataclass(eq=False)
class VerificationResult(FieldResult):
    """A converged displacement-based (Nitsche contact) solution of a :class:`hybrid.PunchCase`.

    Identical on every MPI rank (all arrays and numbers are gathered/reduced).

    ``surface``: the block's stresses on ``y = 0, 0 <= x <= w`` (``-w <= x <= w`` on the full
        model) normalized by ``sigma_av`` (same meaning as hybrid's
        :class:`~hybrid.SurfaceDistribution`). The stress at a surface
        point is the average of the block cells touching it, each cell's own (exactly
        interpolated) stress evaluated at the point: surface nodes, plus edge midpoints for
        degree 2.
    ``sigma_av``: reaction / loaded width (w, or 2 w on the full model), the mean sigma_y on
        the punch top (negative under compression).
    ``reaction``: total vertical force the platen exerts on the punch top (the assembled
        residual at the top u_y dofs; negative under compression).
    ``contact_force``: the vertical force the punch exerts on the block, the integral of the
        Nitsche normal multiplier ``[sigma_n + gamma gap]_-`` over the interface (negative
        under compression; equals ``reaction`` at convergence).
    ``tangential_force``: the x-force on the block, the integral of the tangential multiplier.
    ``contact_fraction`` / ``slip_fraction`` / ``stick_fraction``: lengths of the interface
        (divided by the loaded width) where, at the interface quadrature points, the normal
        multiplier is negative / the tangential multiplier is on / inside the Coulomb limit
        (NaN when frictionless; slip_fraction 0 when tied or stuck).
    ``stats``: dofs, cells, per load step the load factor, Newton iterations and the
        friction strategy that converged, step cuts, the final platen displacement, wall
        times per phase, ...
    ``options``: the solver options used (NitscheOptions fields, mesh, law, model) and
        ``options_key``, their key in ``meta`` (:func:`verification.scenes.punch.punch_options_key`).
    ``steps``: one :class:`HistoryStep` per load step (one for a :class:`hybrid.Load`); the
        other fields describe the end of the last step.
    ``load_path`` (n, 4): platen u_x, u_y, F_x, F_y at the start and after every converged
        sub-step (hybrid's columns and signs); ``path_step``: the load step of each row.
    ``channels``: the platen's load channels by the description's names
        (:func:`hybrid.describe`: ``platen_y``, with a tangential load ``platen_x``), each
        ``{"u", "F"}`` at the end of the path (the ``load_path`` columns of its axis), as
        hybrid's ``to_dict``.
    """

    case: PunchCase
    surface: SurfaceDistribution
    sigma_av: float
    reaction: float
    contact_force: float
    tangential_force: float
    contact_fraction: float
    slip_fraction: float
    stick_fraction: float
    stats: dict
    options: dict
    steps: tuple = ()
    load_path: np.ndarray = field(default_factory=lambda: np.zeros((1, 4)))
    path_step: np.ndarray = field(default_factory=lambda: np.zeros(1, int))
    _stress_at: Optional[Callable[[np.ndarray], np.ndarray]] = field(default=None, repr=False)

    DESCRIPTION = {
        **FieldResult.DESCRIPTION,
        "normalization": "surface stresses are divided by sigma_av (the mean sigma_y on the "
                         "punch top, < 0 in compression), so a contact pressure is > 0; x is "
                         "x / w; sigma_av in stress units, reaction and forces per unit "
                         "thickness; fractions of the loaded width",
        "model": PunchResult.DESCRIPTION["model"],
        "load_path": PunchResult.DESCRIPTION["load_path"],
        "steps": "per load step: x (x / w of the interface facets' midpoints), t_n, t_t (facet "
                 "means of the block's surface traction, stress units, t_n < 0 in compression), "
                 "pair_states, slip_direction, platen_u (u_x, u_y), platen_force (F_x, F_y on the "
                 "punch top, F_y < 0 presses), newton_iterations per sub-step",
    }

    @property
    def channels(self) -> dict:
        """See the class docstring."""
        return {c.name: {"u": float(self.load_path[-1, c.axis]),
                         "F": float(self.load_path[-1, 2 + c.axis])}
                for d in describe(self.case).drivers for c in d.channels}

    @property
    def method(self) -> str:
        mesh = self.options["mesh"]
        return fenicsx_method(self.options["degree"], mesh["level"],
                              "" if mesh["cell"] == "quad" else mesh["cell"])

    def to_dict(self) -> dict:
        """Plain data (JSON-able): meta, case, options, scalars, surface arrays and stats."""
        return jsonable({
            "meta": self.meta(), "case": self.case.to_dict(), "options": self.options,
            "sigma_av": self.sigma_av, "reaction": self.reaction,
            "contact_force": self.contact_force, "tangential_force": self.tangential_force,
            "contact_fraction": self.contact_fraction, "slip_fraction": self.slip_fraction,
            "stick_fraction": self.stick_fraction,
            "surface": self.surface.to_dict(), "stats": self.stats,
            "steps": [st.to_dict() for st in self.steps],
            "load_path": self.load_path, "path_step": self.path_step,
            "channels": self.channels,
        })
