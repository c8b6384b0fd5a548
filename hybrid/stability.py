"""The soundness diagnostics of a result of any scene (imports no scene).

:func:`diagnose` measures what every result should satisfy, whatever the case and the
scene: finite fields, the nodal equilibrium of the structure with the contact forces, the
Signorini-Coulomb conditions pair by pair (:func:`kkt_residuals`) and a contact system far
from singular. The paper's catalogue of extreme punch cases, and their error against the
rigid-punch pressure, are :mod:`hybrid.paper.stability`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contact import PairState
from .results import Result

__all__ = ["Diagnostics", "KKTResiduals", "diagnose", "kkt_residuals"]


@dataclass(frozen=True, eq=False)
class KKTResiduals:
    """Pair-by-pair violations of the Signorini-Coulomb conditions: arrays (m,), >= 0, zero
    where the condition holds; tractions in units of the traction scale, gaps in units of the
    gap scale (see :func:`kkt_residuals`).

    ``pressure``: ``max(t_n, 0)``, a pair in tension; ``penetration``: ``max(-gap, 0)``;
    ``complementarity``: ``|t_n| gap`` for ``gap > 0``, pressure on an open gap; ``cone``:
    ``max(|t_t| - mu |t_n|, 0)``, outside the Coulomb cone (any pair: stick pairs must lie
    inside or on it, open ones carry nothing); ``slip``: slipping pairs only,
    ``|t_t - mu xi |t_n||``: off the cone, or against the slip direction ``xi``.
    """

    pressure: np.ndarray
    penetration: np.ndarray
    complementarity: np.ndarray
    cone: np.ndarray
    slip: np.ndarray

    CONDITIONS = ("pressure", "penetration", "complementarity", "cone", "slip")

    def maxima(self) -> dict[str, float]:
        """The largest violation of each condition (0.0 for no pairs)."""
        return {c: float(getattr(self, c).max(initial=0.0)) for c in self.CONDITIONS}

    @property
    def worst(self) -> float:
        """The largest violation of any condition at any pair."""
        return max(self.maxima().values())

    def __repr__(self) -> str:
        worst = max(self.CONDITIONS, key=lambda c: self.maxima()[c])
        pair = int(np.argmax(getattr(self, worst))) if len(self.pressure) else -1
        parts = ", ".join(f"{c} {v:.2g}" for c, v in self.maxima().items())
        return f"KKTResiduals(worst {self.worst:.3g}: {worst} at pair {pair}; {parts})"


def kkt_residuals(t_n, t_t, gap, states, slip_direction, mu, t_scale: float,
                  gap_scale: float) -> KKTResiduals:
    """The Signorini-Coulomb conditions checked pair by pair.

    ``t_n``, ``t_t``: contact tractions (m,) on the block surface (``t_n = sigma_y``, negative
    in compression; ``t_t = tau_xy``); ``gap``: normal gaps (m,) (any consistent measure, e.g.
    the weighted gaps ``d~_n`` of :mod:`hybrid.contact`, >= 0 open); ``states``:
    :class:`~hybrid.contact.PairState` per pair; ``slip_direction``: +1 / -1 (the sign of the
    slip of the punch relative to the block along +x) at slipping pairs, ignored elsewhere;
    ``mu``: friction coefficient, one or (m,) one per pair (0 frictionless, inf bonded: no
    pair may slip);
    ``t_scale`` (> 0, e.g. the mean pressure) and ``gap_scale`` (> 0) make the residuals
    dimensionless. A slipping pair must have ``t_t = mu xi |t_n|`` (the traction on the block
    follows the punch's slip)."""
    t_n, t_t, gap, xi = (np.asarray(a, float) for a in (t_n, t_t, gap, slip_direction))
    slipping = np.asarray([PairState(v) is PairState.SLIP for v in states], bool)
    m = len(t_n)
    for name, a in (("t_t", t_t), ("gap", gap), ("slip_direction", xi), ("states", slipping)):
        if a.shape != (m,):
            raise ValueError(f"{name} has shape {a.shape}, expected ({m},) like t_n")
    if not ((np.asarray(mu) >= 0.0).all() and t_scale > 0.0 and gap_scale > 0.0):
        raise ValueError(f"need mu >= 0 and positive scales, got mu={mu!r}, t_scale={t_scale!r}, "
                         f"gap_scale={gap_scale!r}")
    tn, tt, g = t_n / t_scale, t_t / t_scale, gap / gap_scale
    p = np.abs(tn)
    tied = np.broadcast_to(np.isinf(mu), (m,))
    mu_c = np.where(tied, 0.0, mu)
    cone = np.where(tied, 0.0, np.maximum(np.abs(tt) - mu_c * p, 0.0))
    slip = np.where(slipping, np.where(tied, np.inf, np.abs(tt - mu_c * xi * p)), 0.0)
    return KKTResiduals(pressure=np.maximum(tn, 0.0), penetration=np.maximum(-g, 0.0),
                        complementarity=p * np.maximum(g, 0.0), cone=cone, slip=slip)


@dataclass(frozen=True)
class Diagnostics:
    """``equilibrium_error``: the discrete equilibrium ``K u = f_c`` (``f_c`` the nodal contact
    forces) at the end of the path, at each free dof that no distributed load acts on, as the
    largest componentwise backward error ``|K u - f_c|_i / ((|K| |u|)_i + |f_c|_i + eps F)``
    with ``F`` the largest nodal contact force along the path (the step ends): round-off for
    any correct state, an unloaded or a nearly incompressible one too.
    ``kkt``: the Signorini-Coulomb residuals of the contact pairs at the end of the path
    (tractions in units of the largest |t_n| along the path, weighted gaps in units of the gap
    the softer material opens under that traction over the interface, or of the largest gap
    if that is larger).
    ``contact_condition``: of the condensed contact matrix (None without contact: then
    ``kkt`` has no pairs); ``stiffness_condition``: 1-norm
    estimate of the free-dof stiffness, if the solve asked for it
    (``SolverOptions.condition_estimate``)."""

    finite: bool
    equilibrium_error: float
    kkt: KKTResiduals
    contact_condition: float | None
    stiffness_condition: float | None

    def sound(self, equilibrium_tol: float = 1e-9, max_condition: float = 1e12,
              kkt_tol: float = 1e-8) -> bool:
        """Finite, equilibrated to ``equilibrium_tol``, every KKT residual below ``kkt_tol``,
        contact condition below ``max_condition``."""
        return (self.finite and self.equilibrium_error <= equilibrium_tol
                and self.kkt.worst <= kkt_tol
                and (self.contact_condition is None or self.contact_condition < max_condition))


def _contact_forces(res: Result, st) -> np.ndarray:
    """Nodal contact forces (N, 2) of a :class:`hybrid.results.StepState`: ``(M t_n)_i n_i +
    (M t_t)_i t_i`` on pair i's body-B node (B's surface tractions, weighted), its opposite
    on the body-A node."""
    itf = res.problem.interface
    out = np.zeros((len(res.u) // 2, 2))
    if itf is None:
        return out
    M = itf.line_matrix()
    nodal = (M @ st.t_n)[:, None] * itf.normal + (M @ st.t_t)[:, None] * itf.tangent
    np.add.at(out, itf.pairs[:, 1], nodal)
    np.add.at(out, itf.pairs[:, 0], -nodal)
    return out


def _equilibrium_error(res: Result) -> float:
    """See :class:`Diagnostics`."""
    asm = res.assembly
    index, nf = asm.dofmap.index, asm.dofmap.n_free
    free = np.flatnonzero((index >= 0) & (index < nf))
    free = free[np.argsort(index[free])]            # global dof of each free reduced dof
    driven = np.flatnonzero(index >= nf)
    u_d = np.zeros(asm.dofmap.n_drivers)
    u_d[index[driven] - nf] = res.u[driven]         # a driver's dofs share its value
    u_f, contact = res.u[free], _contact_forces(res, res.steps[-1]).ravel()[free]
    residual = asm.K @ u_f + asm.K_fd @ u_d - contact
    peak = max(np.abs(_contact_forces(res, st)).max() for st in res.steps)
    size = (abs(asm.K) @ np.abs(u_f) + np.abs(asm.K_fd) @ np.abs(u_d) + np.abs(contact)
            + np.finfo(float).eps * peak)
    unloaded = np.ones(nf, bool)
    for load in res.problem.loads:
        unloaded &= load.vector[free] == 0.0
    return float((np.abs(residual) / size)[unloaded].max(initial=0.0))


def diagnose(res: Result) -> Diagnostics:
    """The :class:`Diagnostics` of a solved case of any scene."""
    itf, end = res.problem.interface, res.steps[-1]
    finite = bool(np.isfinite(res.u).all()
                  and all(np.isfinite(np.r_[st.t_n, st.t_t, st.gap]).all() for st in res.steps))
    if itf is None:             # no contact (the open hole): equilibrium only
        none = np.zeros(0)
        kkt = kkt_residuals(none, none, none, (), none, 0.0, t_scale=1.0, gap_scale=1.0)
        return Diagnostics(finite, _equilibrium_error(res), kkt, None,
                           res.stats.get("stiffness_condition"))
    t_scale = max(float(np.abs(st.t_n).max(initial=0.0)) for st in res.steps)
    if not t_scale > 0.0:
        raise ValueError("no contact pair carried a load along the path: nothing to diagnose")
    share = itf.line_matrix().sum(1).max()      # the largest interface length a pair carries
    softest = min(min(mat.E_a, mat.E_b, mat.G_ab) for mat in set(res.problem.materials))
    span = max(float(np.ptp(i.s)) for i in res.problem.interfaces)
    gap_scale = max(t_scale / softest * span * share, float(np.abs(end.gap).max()))
    kkt = kkt_residuals(end.t_n, end.t_t, end.gap, end.pair_states, end.slip_direction, itf.mu,
                        t_scale=t_scale, gap_scale=gap_scale)
    return Diagnostics(finite, _equilibrium_error(res), kkt,
                       float(res.stats["contact_condition"]), res.stats.get("stiffness_condition"))
