"""Frictional node-to-node contact on the condensed (Schur complement) system, along a load path.

The paper's Eq. 24 with the structure stiffness factored once: eliminating the nodal
displacements leaves a small dense problem in the contact tractions and the load channels.

Notation (m contact pairs; vectors of length 2m ordered ``[normal..., tangential...]``):

* ``t = [t_n, t_t]``: nodal values of the traction on body B's surface, linear between
  nodes (the paper's ``T~ = M t``); ``t_n < 0`` in compression.
* ``d = [gap, slip]``: weighted gap (>= 0) and accumulated slip (A relative to B along the
  tangent), ``d~ = Mhat d`` with ``Mhat = diag(M, M)``, M the consistent line matrix
  ``int N_i N_j ds`` (the paper's K_c, Eqs. 13-14 and 21-22).
* Load channels: ``u`` (nd,) and ``F`` (nd,) the displacements of the rigid drivers and the
  forces they apply to the structure (along their axes), ``p`` (np,) the amplitudes of the
  distributed loads. Then::

      d~ = c + E u + G p - A t          F = K u + E^T t + H p

  (``A = Mhat S Mhat``, S the contact flexibility, K the drivers' condensed stiffness).

A load path is a sequence of :class:`PathStep`; each moves every channel linearly from where the
previous step ended to its target, a driver in force or in displacement control. Coulomb's law
(paper Eqs. 1-6) holds pair by pair: open (``t = 0``, ``d~_n >= 0``), stick (``d~_n = 0`` and no
slip increment, ``|t_t| <= mu |t_n|``) or slip (``t_t = mu xi |t_n|``, xi the slip direction).

The single-driver form of earlier versions, ``d~ = c + e s - A t`` and ``P = k s + e . t``, is the
case nd = 1 (``u = s``, ``F = P``): :func:`solve_incremental` and :func:`solve_active_set` keep it.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from enum import IntEnum
from functools import cached_property
from typing import Callable

import numpy as np
import scipy.linalg as sla

from .problem import line_matrix

__all__ = ["PairState", "ConvergenceError", "CondensedContact", "PathStep", "ContactSolution",
           "StepEnd", "follow_path", "active_set_path", "solve_incremental", "solve_active_set",
           "line_matrix"]


class PairState(IntEnum):
    """State of a contact node pair."""

    OPEN = 0
    STICK = 1
    SLIP = 2


#: PairState values as plain ints for the hot loops (enum lookups cost there)
_OPEN, _STICK, _SLIP = int(PairState.OPEN), int(PairState.STICK), int(PairState.SLIP)


class ConvergenceError(RuntimeError):
    """The contact iteration did not settle or the load cannot be carried; ``pairs`` lists the
    pairs still changing, ``history`` the state patterns visited (one string per iteration,
    O/S/+/- per pair), ``step`` the load step (0-based) and ``lam`` its load fraction."""

    def __init__(self, message: str, pairs=(), history=(), step: int | None = None,
                 lam: float | None = None):
        super().__init__(message)
        self.pairs = list(pairs)
        self.history = list(history)
        self.step = step
        self.lam = lam


def _as_2d(a, rows: int) -> np.ndarray:
    a = np.asarray(a, float)
    return a.reshape(rows, -1) if a.ndim < 2 else a


@dataclass(frozen=True, eq=False)
class CondensedContact:
    """The condensed contact problem ``d~ = c + E u + G p - A t``, ``F = K u + E^T t + H p``.

    ``e`` (2m,) or (2m, nd) is E; ``k`` a scalar or (nd, nd) is K; ``G`` (2m, np) and ``H``
    (nd, np) couple the distributed loads. ``frozen`` (m,): tangential components held at
    zero. ``mu``: friction coefficient, one for all pairs or (m,) one per pair (0
    frictionless, inf bonded; stored as (m,)). ``monitors`` (optional):
    ``(Mu (nmon, nd), Mp (nmon, np), Mt (nmon, 2m), m0 (nmon,))`` with monitor values
    ``m0 + Mu u + Mp p + Mt t`` recorded along the path.
    """

    A: np.ndarray
    c: np.ndarray
    e: np.ndarray
    k: np.ndarray | float
    mu: np.ndarray | float
    frozen: np.ndarray
    G: np.ndarray | None = None
    H: np.ndarray | None = None
    monitors: tuple | None = None

    #: ``e`` as a (2m, nd) matrix and ``k`` as (nd, nd): what the algorithms use (``e`` and
    #: ``k`` stay as given, e.g. a vector and a scalar for one driver).
    E: np.ndarray = field(init=False, repr=False)
    K: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        m2 = len(self.c)
        E = _as_2d(self.e, m2)
        nd = E.shape[1]
        object.__setattr__(self, "E", E)
        object.__setattr__(self, "K", np.asarray(self.k, float).reshape(nd, nd))
        G = np.zeros((m2, 0)) if self.G is None else _as_2d(self.G, m2)
        object.__setattr__(self, "G", G)
        H = np.zeros((nd, G.shape[1])) if self.H is None else np.asarray(self.H, float).reshape(nd, -1)
        object.__setattr__(self, "H", H)
        object.__setattr__(self, "frozen", np.asarray(self.frozen, bool))
        mu = np.broadcast_to(np.asarray(self.mu, float), (m2 // 2,)).copy()
        if np.isnan(mu).any() or (mu < 0).any():
            raise ValueError(f"friction coefficients must be >= 0, got {self.mu!r}")
        mu.setflags(write=False)
        object.__setattr__(self, "mu", mu)
        if self.A.shape != (m2, m2) or m2 % 2 or self.frozen.shape != (m2 // 2,):
            raise ValueError(f"inconsistent condensed shapes: A {self.A.shape}, c {m2}, "
                             f"frozen {self.frozen.shape}")

    @property
    def m(self) -> int:
        return len(self.c) // 2

    @property
    def nd(self) -> int:
        return self.E.shape[1]

    @property
    def np_(self) -> int:
        return self.G.shape[1]

    @cached_property
    def coulomb(self) -> np.ndarray:
        """(m,) pairs with a finite friction coefficient > 0 (the others never change between
        stick and slip)."""
        return np.isfinite(self.mu) & (self.mu > 0)

    @cached_property
    def any_coulomb(self) -> bool:
        """Whether any pair has Coulomb friction."""
        return bool(self.coulomb.any())

    @cached_property
    def coulomb_free(self) -> np.ndarray:
        """(m,) the Coulomb pairs whose tangential component is not frozen."""
        return self.coulomb & ~self.frozen

    @cached_property
    def mu_coulomb(self) -> np.ndarray:
        """(m,) ``mu`` of the Coulomb pairs, 0 elsewhere (finite arithmetic on the cone)."""
        return np.where(self.coulomb, self.mu, 0.0)

    @cached_property
    def closing(self) -> np.ndarray:
        """(m,) the state a pair closes into: slip if frictionless, else stick."""
        return np.where(self.mu == 0, _SLIP, _STICK)

    @cached_property
    def indicator_scale(self) -> float:
        """``1 / mean diag(A)``: turns weighted displacements into tractions in the active-set
        indicators ``-t_n - c d~_n`` and ``t_t + c d~_t``."""
        return 1.0 / np.abs(np.diag(self.A)).mean()

    def kinematics(self, u, p, t) -> np.ndarray:
        return self.c + self.E @ u + self.G @ p - self.A @ t

    def forces(self, u, p, t) -> np.ndarray:
        return self.K @ u + self.E.T @ t + self.H @ p

    def monitor_values(self, u, p, t) -> np.ndarray:
        if self.monitors is None:
            return np.zeros(0)
        Mu, Mp, Mt, m0 = self.monitors
        return m0 + Mu @ u + Mp @ p + Mt @ t


@dataclass(frozen=True)
class PathStep:
    """One load step: every channel moves linearly to its target.

    ``force`` (nd,) bool: driver j is force controlled (target = its force) or displacement
    controlled (target = its displacement); ``target`` (nd,); ``loads`` (np,): the
    distributed loads' final amplitudes.
    """

    force: tuple
    target: tuple
    loads: tuple = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "force", tuple(bool(f) for f in self.force))
        object.__setattr__(self, "target", tuple(float(v) for v in self.target))
        object.__setattr__(self, "loads", tuple(float(v) for v in self.loads))
        if len(self.force) != len(self.target):
            raise ValueError("a path step needs one control flag per target")
        if not all(np.isfinite(self.target)) or not all(np.isfinite(self.loads)):
            raise ValueError(f"load step targets must be finite, got {self.target} {self.loads}")


@dataclass(frozen=True, eq=False)
class StepEnd:
    """The state at the end of a load step (tractions ``t`` (2m), weighted kinematics ``d``,
    pair ``states``, slip directions ``xi``, channel values ``u``, ``F``, ``p``)."""

    t: np.ndarray
    d: np.ndarray
    states: np.ndarray
    xi: np.ndarray
    u: np.ndarray
    F: np.ndarray
    p: np.ndarray
    increments: int


@dataclass
class ContactSolution:
    """Final tractions ``t`` (2m), weighted kinematics ``d`` (2m), pair ``states``, slip
    directions ``xi``, channel values ``u``, ``F`` (nd,), ``p`` (np,), one :class:`StepEnd`
    per load step, ``path``: one entry ``(u, F, p, monitors, step, pattern)`` at the end
    of every increment, ``path_t``: the tractions t (2m,) at the end of every increment (one
    per ``path`` entry: with ``u`` and ``p`` they fix the whole state there, and between two
    events of the incremental algorithm every quantity is linear in the load fraction), and
    ``factorizations``, the pattern systems factored; ``replayed``, the load steps repeated
    from an earlier one (:func:`follow_path`). ``s`` and ``P`` are ``u[0]`` and ``F[0]``
    (single-driver problems)."""

    t: np.ndarray
    d: np.ndarray
    states: np.ndarray
    xi: np.ndarray
    u: np.ndarray
    F: np.ndarray
    p: np.ndarray
    increments: int = 0
    iterations: int = 0
    path: list = field(default_factory=list)
    steps: list = field(default_factory=list)
    factorizations: int = 0
    path_t: list = field(default_factory=list)
    replayed: int = 0

    @property
    def s(self) -> float:
        return float(self.u[0])

    @property
    def P(self) -> float:
        return float(self.F[0])


_CODES = np.frombuffer(b"OS+-", np.uint8)


def _pattern(states: np.ndarray) -> str:
    return np.frombuffer(b"OSL", np.uint8)[np.asarray(states, np.intp)].tobytes().decode()


def _signature(states: np.ndarray, xi: np.ndarray) -> str:
    """Pattern with slip directions: O open, S stick, + / - slip along +/- the tangent."""
    code = states + ((states == _SLIP) & ~(xi > 0))     # SLIP (2) -> 3 along -t
    return _CODES[code].tobytes().decode()


def _tried(seen: list[str], states: np.ndarray, xi: np.ndarray) -> list[str]:
    """The signatures an increment tried (``seen``, kept from its first change of pattern), or
    the current one if it changed none: a :class:`ConvergenceError`'s ``history``."""
    return seen or [_signature(states, xi)]


class _Singular(Exception):
    """The linear system of a pattern has no solution for the given right-hand side."""


#: A pattern's linear system counts as singular below this reciprocal condition number.
_RCOND = 1e-13


def _bordered(cc: CondensedContact) -> np.ndarray:
    """``[[-A, E], [E^T, K]]``, from which every pattern system is taken (rows and columns
    ``r < m`` the pairs' normal components, ``m <= r < 2m`` the tangential ones, ``2m + j``
    driver j)."""
    return np.block([[-cc.A, cc.E], [cc.E.T, cc.K]])


def _block(big: np.ndarray, m: int, rows: np.ndarray, cols: np.ndarray, coef: np.ndarray):
    """Rows ``rows`` of the columns ``cols`` of ``big``, a normal column plus ``coef`` times
    its pair's tangential column (a slipping pair's ``t_t = coef t_n``)."""
    B = big[np.ix_(rows, cols)]
    slips = coef != 0
    if slips.any():
        B[:, slips] += big[np.ix_(rows, cols[slips] + m)] * coef[slips]
    return B


def _factor(B: np.ndarray):
    """LU factors of ``B``, None if singular (reciprocal condition number <= ``_RCOND``)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sla.LinAlgWarning)   # singular: handled below
        lu = sla.lu_factor(B, check_finite=False)
    return lu if sla.lapack.dgecon(lu[0], np.abs(B).sum(0).max(), norm="1")[0] > _RCOND else None


def _getrs(lu: tuple, rhs: np.ndarray) -> np.ndarray:
    """``scipy.linalg.lu_solve(lu, rhs)`` (the same LAPACK call) without its per-call checks."""
    x, info = _DGETRS(*lu, rhs)
    if info:
        raise ValueError(f"illegal value in argument {-info} of the LAPACK getrs call")
    return x


_DGETRS = sla.get_lapack_funcs("getrs", dtype=float)


@dataclass(frozen=True, eq=False)
class _PatternSystem:
    """The linear system of one state pattern (see :func:`_solve_pattern`): its equations and
    unknowns ``index`` into :func:`_bordered`, ``coef`` (the slipping pairs' ``t_t / t_n``, 0
    for the other unknowns), the matrix ``B`` and its LU factors (None: singular)."""

    index: np.ndarray
    coef: np.ndarray
    B: np.ndarray
    lu: tuple | None

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        if self.lu is not None:
            return _getrs(self.lu, rhs)
        x, *_ = np.linalg.lstsq(self.B, rhs, rcond=None)
        scale = max(np.abs(rhs).max(), np.abs(self.B).max() * np.abs(x).max(), 1e-300)
        if not np.isfinite(x).all() or np.abs(self.B @ x - rhs).max() > 1e-9 * scale:
            raise _Singular()
        return x


@dataclass(frozen=True, eq=False)
class _UpdatedSystem:
    """A pattern system solved through the factors of a ``base`` pattern's (capacitance
    matrix): the base system with the unknowns it lacks (``added``) and a slack for each of
    its equations this pattern drops, the unknowns this pattern drops held at zero and its
    new equations appended. ``Z = B_base^-1 U`` for the new columns ``U`` (the added unknowns
    and the slacks), ``R`` the new equations over the base's unknowns, ``cap`` the LU factors
    of the capacitance matrix; ``kept`` maps the base's unknowns to this pattern's (-1:
    dropped)."""

    index: np.ndarray
    coef: np.ndarray
    base: _PatternSystem
    rows_kept: np.ndarray     # base equation -> this pattern's, -1 dropped
    dropped: np.ndarray       # base unknowns held at zero
    new_rows: np.ndarray      # this pattern's equations not in the base
    R: np.ndarray             # those equations over the base's unknowns
    kept: np.ndarray
    added: np.ndarray         # this pattern's unknowns not in the base
    Z: np.ndarray
    cap: tuple

    @cached_property
    def _maps(self):
        """The base's equations this pattern keeps, and its kept unknowns (base -> own)."""
        keep = self.kept >= 0
        return self.rows_kept >= 0, keep, self.kept[keep]

    def solve(self, rhs: np.ndarray) -> np.ndarray:
        rows, keep, kept = self._maps
        g0 = np.where(rows, rhs[self.rows_kept], 0.0)
        w = _getrs(self.base.lu, g0)
        g1 = np.concatenate([-w[self.dropped], rhs[self.new_rows] - self.R @ w])
        ys = _getrs(self.cap, g1)
        x0 = w - self.Z @ ys
        x = np.empty(len(self.index))
        x[kept] = x0[keep]
        x[self.added] = ys[:len(self.added)]
        return x


def _update(big: np.ndarray, m: int, base: _PatternSystem, index: np.ndarray, coef: np.ndarray):
    """``index, coef`` as an update of ``base`` (:class:`_UpdatedSystem`), or None if they
    differ in more than ``2 sqrt(n)`` unknowns and equations (n the base's unknowns) or the
    capacitance matrix is singular."""
    where = np.full(len(big), -1)
    where[index] = np.arange(len(index))
    where0 = np.full(len(big), -1)
    where0[base.index] = np.arange(len(base.index))
    rows_kept = where[base.index]
    kept = np.where((rows_kept >= 0) & (coef[np.maximum(rows_kept, 0)] == base.coef), rows_kept, -1)
    pos0 = where0[index]
    added = np.flatnonzero((pos0 < 0) | (base.coef[np.maximum(pos0, 0)] != coef))
    dropped = np.flatnonzero(kept < 0)
    new_rows = np.flatnonzero(pos0 < 0)
    gone = np.flatnonzero(rows_kept < 0)
    k = len(added) + len(gone)
    if not k:
        return base
    if k > 2 * np.sqrt(len(base.index)):
        return None
    U = np.zeros((len(base.index), len(added) + len(gone)))
    U[:, :len(added)] = _block(big, m, base.index, index[added], coef[added])
    # slacks as large as B's entries: no small rcond of the capacitance matrix from scale alone
    U[gone, len(added) + np.arange(len(gone))] = np.abs(base.B).max()
    Z = sla.lu_solve(base.lu, U, check_finite=False)
    R = _block(big, m, index[new_rows], base.index, base.coef)
    D = np.zeros((len(dropped) + len(new_rows), U.shape[1]))
    D[len(dropped):, :len(added)] = _block(big, m, index[new_rows], index[added], coef[added])
    cap = _factor(D - np.vstack([Z[dropped], R @ Z]))
    if cap is None:
        return None
    return _UpdatedSystem(index, coef, base, rows_kept, dropped, new_rows, R, kept, added, Z, cap)


class _PatternCache:
    """Pattern systems by (pattern, slip directions, force mask). Along a history the same
    patterns recur (every cycle of a steady fretting loop visits the same ones), and a
    recurring pattern then costs one solve.

    A new pattern differs from a recent one in a few pairs: it is solved through the factors
    of the last factored pattern (the base) and a capacitance matrix of the k unknowns and
    equations in which they differ (:class:`_UpdatedSystem`), k^3 + 2 n^2 k flops against the
    2 n^3 / 3 of a factorization (n the base's unknowns). A pattern that differs in more than
    2 sqrt(n) becomes the new base: along a growing arc (k + 2 per closing pair) that is a
    factorization every ~sqrt(n) events, both terms ~n^2.5 per event, and it bounds the
    round-off the updates add. ``factorizations`` counts the patterns factored."""

    def __init__(self, cc: CondensedContact, size: int = 1024):
        self.cc, self.size, self.store = cc, size, {}
        self.big = _bordered(cc)
        self.base: _PatternSystem | None = None
        self.factorizations = 0

    def get(self, states, xi, force):
        slip = states == _SLIP
        key = (states.tobytes(), (xi[slip] > 0).tobytes(), force.tobytes())
        system = self.store.get(key)
        if system is None:
            if len(self.store) >= self.size:
                self.store.pop(next(iter(self.store)))
            system = self.store[key] = self._new(*_pattern_index(self.cc, states, xi, force))
        return system

    def _new(self, index, coef):
        m, base = self.cc.m, self.base
        if base is not None:
            system = _update(self.big, m, base, index, coef)
            if system is not None:
                return system
        B = _block(self.big, m, index, index, coef)
        system = _PatternSystem(index, coef, B, _factor(B) if len(B) else None)
        self.factorizations += 1
        if system.lu is not None:
            self.base = system
        return system


def _pattern_index(cc: CondensedContact, states, xi, force):
    """The unknowns of a pattern's system as indices into :func:`_bordered` and the slipping
    pairs' ``coef``: ``t_n`` of the closed pairs, ``t_t`` of the sticking ones, ``u_F``."""
    m = cc.m
    closed = np.flatnonzero(states != _OPEN)
    stick = np.flatnonzero((states == _STICK) & ~cc.frozen)
    index = np.r_[closed, m + stick, 2 * m + np.flatnonzero(force)]
    coef = np.zeros(len(index))
    # t_t of a closed pair = coef * t_n: -mu xi when it slips, 0 when it sticks (own unknown)
    slips = (states[closed] == _SLIP) & ~cc.frozen[closed] & cc.coulomb[closed]
    if slips.any():
        coef[:len(closed)][slips] = -cc.mu[closed[slips]] * xi[closed[slips]]
    return index, coef


def _solve_pattern(cc: CondensedContact, system, bf):
    """Tractions and force-controlled driver displacements for a fixed state pattern.

    Unknowns: ``t_n`` of the closed pairs, ``t_t`` of the sticking ones (``t_t = -mu xi t_n``
    substituted for slipping pairs, zero for open or frozen ones) and ``u_F`` (the drivers
    under force control). Equations: ``(E_F u_F - A t)_r = b_r`` on the closed normal and
    sticking tangential rows, ``(K_FF u_F + E_F^T t) = f`` on the force rows; ``bf`` is
    ``[b, f]``. Returns ``(t, u_F)``; a singular but consistent system gets its minimum-norm
    solution; ``_Singular`` if the right-hand side cannot be met.
    """
    m = cc.m
    index = system.index
    if not len(index):
        return np.zeros(2 * m), np.zeros(0)
    x = system.solve(bf[index])
    if not np.isfinite(x).all():
        raise _Singular()
    full = np.zeros(2 * m + cc.nd)
    full[index] = x
    slips = system.coef != 0
    full[index[slips] + m] = system.coef[slips] * x[slips]
    return full[:2 * m], x[index >= 2 * m]


def _initial_states(cc: CondensedContact, d: np.ndarray, tol_d: float) -> np.ndarray:
    closed = d[:cc.m] <= tol_d
    return np.where(closed, cc.closing, _OPEN)


def _rate_consistent(cc: CondensedContact, t, d, states, xi, tdot, ddot, tol_t, tol_d):
    """The pattern the rates of a trial pattern call for at the current point.

    Only pairs on the boundary of their state can change (zero pressure, zero gap, on the
    Coulomb cone). Their new state follows the primal-dual active-set indicators of the
    rate problem: closed iff ``-tdot_n - c ddot_n > 0``; with ``lam = tdot_t + c ddot_t``,
    slip iff ``xi lam > mu pdot`` (xi the current slip direction, or sign(lam) at t = 0).
    Evaluating both stick and slip conditions in one indicator avoids the stick <-> slip
    flip-flop of testing them one after the other.
    """
    m = cc.m
    c = cc.indicator_scale
    new = states.copy()
    tn, tt = t[:m], t[m:]
    closed = states != _OPEN
    at_zero = np.where(closed, tn >= -tol_t, d[:m] <= tol_d)
    indicator = -tdot[:m] - c * ddot[:m]
    # a degenerate pair (|indicator| <= tol: neither pressure nor gap changes) keeps its
    # state, which stops the open/close flip-flop of a pair that touches with no force
    new[at_zero & closed & (indicator < -tol_t)] = _OPEN
    reopen = at_zero & ~closed & (indicator > tol_t)
    new[reopen] = cc.closing[reopen]
    if not cc.any_coulomb:
        return new, xi.copy()
    mu = cc.mu_coulomb
    p = -tn
    lam = tdot[m:] + c * ddot[m:]
    free_dir = (np.abs(tt) <= tol_t) & (p <= tol_t)   # at the apex of the cone
    on_cone = (new != _OPEN) & cc.coulomb_free & ((np.abs(tt) >= mu * p - tol_t) | free_dir)
    if not on_cone.any():
        return new, xi.copy()
    direction = np.where(free_dir, np.sign(lam), np.sign(tt))
    slips = on_cone & (direction * lam > mu * -tdot[:m] + tol_t)
    new[slips] = _SLIP
    new_xi = np.where(slips, direction, xi)
    new[on_cone & ~slips] = _STICK
    return new, new_xi


def _next_event(cc: CondensedContact, states, t, d, tdot, ddot, tol_t, remaining):
    """Length of the next increment (at most ``remaining``) and the events that end it, a
    list of ``(pair, predicted state, predicted slip direction)`` (empty at the end of the step).
    Events: a pressure reaching zero (the pair opens), a gap closing (it sticks, or slips if
    mu = 0), a sticking traction reaching either side of the cone (it slips along +-)."""
    m = cc.m
    closed = states != _OPEN
    bound = np.full((4, m), np.inf)
    tn, tndot = t[:m], tdot[:m]
    # each bound only where its denominator is nonzero (where=): no division by zero
    np.divide(-tn, tndot, out=bound[0], where=closed & (tndot > tol_t))
    np.divide(-d[:m], ddot[:m], out=bound[1], where=~closed & (ddot[:m] < 0))
    if cc.any_coulomb:
        # the two sides of the cone, t_t + mu t_n and -t_t + mu t_n, as rows 2 and 3
        mu = cc.mu_coulomb
        fs, fsdot = np.empty((2, m)), np.empty((2, m))
        fs[0], fs[1], fsdot[0], fsdot[1] = t[m:], -t[m:], tdot[m:], -tdot[m:]
        fs += mu * tn
        fsdot += mu * tndot
        np.negative(fs, out=fs)
        stick = (states == _STICK) & cc.coulomb_free
        np.divide(fs, fsdot, out=bound[2:], where=stick & (fsdot > 0))
    first = float(bound.min())
    if not first < remaining:
        return max(remaining, 0.0), []
    dlam = max(first, 0.0)
    # events that coincide to round-off (mirror-symmetric pairs) switch together
    span = remaining if np.isfinite(remaining) else abs(first)
    kinds, pairs = np.nonzero(bound <= first + 1e-9 * abs(first) + 1e-12 * span)
    out = []
    for kind, pair in zip(kinds.tolist(), pairs.tolist()):
        state = (_OPEN, int(cc.closing[pair]), _SLIP, _SLIP)[kind]
        out.append((pair, state, -1.0 if kind == 3 else 1.0))
    return dlam, out


def _merge_cycle(cycle: list[str], mu: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One pattern from the signatures of a cycle: a pair closed in any of them is closed,
    sticking if it sticks in any, else slipping along its last direction."""
    codes = np.array([np.frombuffer(s.encode(), np.uint8) for s in cycle])
    closed = (codes != ord("O")).any(0)
    stick = (codes == ord("S")).any(0) & (mu > 0)
    last = np.where(codes == ord("-"), -1.0, np.where(codes == ord("+"), 1.0, 0.0))
    xi = np.ones(codes.shape[1])
    for row in last:
        xi = np.where(row != 0, row, xi)
    states = np.where(closed, np.where(stick, _STICK, _SLIP), _OPEN)
    return states, xi


def _scales_along(cc: CondensedContact, steps: list[PathStep]) -> list[tuple[float, float, float]]:
    """Traction, weighted-displacement and driver-force scales of the loads reached by the end
    of each of the ``steps`` (for the tolerances): entry k is that of ``steps[:k + 1]``."""
    u_scale = f_scale = tf_scale = p_scale = 0.0
    col = np.abs(cc.E).sum(0)
    g_max = np.abs(cc.G).max(0, initial=0.0)
    a_max = max(np.abs(np.diag(cc.A)).max(initial=0.0), 1e-300)
    e_max, col_max = np.abs(cc.E).max(initial=0.0), col.max(initial=0.0)
    c_max = max(np.abs(cc.c).max(), 1e-300)
    out = []
    for st in steps:
        for j, (is_force, v) in enumerate(zip(st.force, st.target)):
            if is_force:
                # a driver force spread over the weights of the pairs it moves: a traction
                if col[j] > 0.0:
                    tf_scale = max(tf_scale, abs(v) / col[j])
                f_scale = max(f_scale, abs(v))
            else:
                u_scale = max(u_scale, abs(v))
        p_scale = max([p_scale] + [g_max[j] * abs(v) for j, v in enumerate(st.loads)])
        # the load's own scale: initial gaps far larger than the indentation must not hide it
        d_scale = max(e_max * u_scale, p_scale, tf_scale * a_max) or c_max
        t_scale = max(d_scale / a_max, tf_scale)
        out.append((t_scale, d_scale, max(f_scale, t_scale * col_max, 1e-300)))
    return out


def _check_path(cc: CondensedContact, steps) -> list[PathStep]:
    steps = list(steps)
    if not steps:
        raise ValueError("a load path needs at least one step")
    for i, st in enumerate(steps):
        if len(st.target) != cc.nd or len(st.loads) != cc.np_:
            raise ValueError(f"load step {i + 1} addresses {len(st.target)} drivers and "
                             f"{len(st.loads)} loads; the problem has {cc.nd} and {cc.np_}")
    return steps


def _names(names, force) -> str:
    return ", ".join(n for n, fo in zip(names, force) if fo)


def follow_path(cc: CondensedContact, steps, tol: float = 1e-9, max_increments: int = 2000,
                max_inner: int = 200, names=None,
                progress: Callable[[int, int], None] | None = None) -> ContactSolution:
    """The paper's Fig. 2 along a load path: increments, each ending where one pair changes
    state, with an inner loop that settles the stick/slide pattern before every increment.

    Within an increment the response is linear, so every increment is exact and the result
    does not depend on a step size. Slip may reverse, slipping pairs re-stick, pairs open
    and close again. Under force control a body that no closed pair holds moves along the
    unbalanced load until a pair closes (the load stays). ``max_increments`` bounds the
    increments of each load step. ``names``: channel names for the error messages.
    ``progress(k, n)``: called after load step ``k`` (1-based) of the ``n`` has ended.

    A load step with the controls, targets and loads of an earlier one that starts where that
    one started (the same pair states and slip directions; tractions, weighted kinematics and
    driver forces within the tolerances) repeats its increments: the algorithm is
    deterministic, so they are copied, not recomputed (the steady cycles of a fretting
    history; :attr:`ContactSolution.replayed` counts them).
    """
    steps = _check_path(cc, steps)
    m, nd = cc.m, cc.nd
    names = names or [f"driver {j}" for j in range(nd)]
    t = np.zeros(2 * m)
    u = np.zeros(nd)
    p = np.zeros(cc.np_)
    d = cc.kinematics(u, p, t)
    F = cc.forces(u, p, t)
    scales = _scales_along(cc, steps)
    states = _initial_states(cc, d, tol * scales[0][1])
    xi = np.ones(m)
    cache = _PatternCache(cc)
    iterations = increments = replayed = 0
    path, path_t, ends = [], [], []
    starts = {}     # the steps' starting points by their loads and pattern: (t, d, F, rows, end)
    for k, st in enumerate(steps):
        # the loads reached so far set the tolerances: a later, far larger step must not
        # coarsen them for this one
        t_scale, d_scale, f_scale = scales[k]
        tol_t, tol_d = tol * t_scale, tol * d_scale
        force = np.array(st.force)
        target = np.array(st.target)
        key = b"|".join(np.asarray(a).tobytes() for a in (force, target, st.loads, states, xi))
        same = next((s for s in starts.get(key, ()) if np.abs(t - s[0]).max(initial=0.0) <= tol_t
                     and np.abs(d - s[1]).max(initial=0.0) <= tol_d
                     and np.abs(F - s[2]).max(initial=0.0) <= tol * f_scale), None)
        if same is not None:
            rows, end = same[3], ends[same[4]]
            for (ur, Fr, pr, mon, _, pattern), tr in zip(path[rows], path_t[rows]):
                path.append((ur.copy(), Fr.copy(), pr.copy(), mon.copy(), k, pattern))
                path_t.append(tr.copy())
            t, d, states, xi, u, F, p = (a.copy() for a in (end.t, end.d, end.states, end.xi,
                                                            end.u, end.F, end.p))
            increments += end.increments
            replayed += 1
            ends.append(StepEnd(t.copy(), d.copy(), states.copy(), xi.copy(), u.copy(),
                                F.copy(), p.copy(), end.increments))
            if progress is not None:
                progress(k + 1, len(steps))
            continue
        start = (t.copy(), d.copy(), F.copy(), len(path))
        du = np.where(force, 0.0, target - u)
        dF = np.where(force, target - F, 0.0)
        dp = np.array(st.loads) - p
        # the rates' right-hand side: the same for every pattern and increment of the step
        b = -(cc.E[:, ~force] @ du[~force] + cc.G @ dp)
        f = dF - cc.K[:, ~force] @ du[~force] - cc.H @ dp
        bf = np.concatenate([b, f])
        lam = 0.0
        for inc in range(1, max_increments + 1):
            if lam >= 1.0 - tol:          # the last event fell on the end of the step
                break
            seen = []   # the patterns tried in this increment (signatures), from its first change
            approach = merged = False
            for _ in range(max_inner):
                iterations += 1
                try:
                    tdot, uF = _solve_pattern(cc, cache.get(states, xi, force), bf)
                    approach = False
                    udot = du.copy()
                    udot[force] = uF
                    pdot = dp
                except _Singular:
                    if (states != _OPEN).any() or not force.any():
                        raise ConvergenceError(
                            f"the contact cannot carry the load of {_names(names, force)} "
                            f"in load step {k + 1} at load fraction {lam:.6g} (pattern "
                            f"{_signature(states, xi)}): singular contact system - gross "
                            "sliding, or no friction to hold a tangential load",
                            history=_tried(seen, states, xi), step=k, lam=lam) from None
                    # nothing closed: a free body moves along its unbalanced load
                    KF = cc.K[np.ix_(force, force)]
                    fF = f[force]
                    v = fF - KF @ np.linalg.lstsq(KF, fF, rcond=None)[0]
                    tdot = np.zeros(2 * m)
                    udot = np.where(force, 0.0, du)
                    pdot = dp
                    if (1.0 - lam) * np.abs(v).max() > tol * f_scale:
                        udot = np.zeros(nd)
                        udot[force] = v / np.linalg.norm(v)
                        pdot = np.zeros_like(dp)
                        approach = True
                ddot = cc.E @ udot + cc.G @ pdot - cc.A @ tdot
                new, new_xi = _rate_consistent(cc, t, d, states, xi, tdot, ddot, tol_t, tol_d)
                if (new == states).all() and (new_xi == xi).all():
                    break
                if not seen:
                    seen.append(_signature(states, xi))
                sig = _signature(new, new_xi)
                if sig in seen:
                    cycle = seen[seen.index(sig):]
                    if merged:
                        changing = np.flatnonzero([len({h[i] for h in seen}) > 1 for i in range(m)])
                        raise ConvergenceError(
                            f"stick/slide pattern cycles in load step {k + 1} at load fraction "
                            f"{lam:.6g} (increment {inc}); pairs {changing.tolist()} keep changing",
                            changing, seen + [sig], step=k, lam=lam)
                    # Degenerate (e.g. mirror-symmetric) switches flip-flop between patterns
                    # that each close only part of what must close together: try them merged.
                    merged = True
                    new, new_xi = _merge_cycle(cycle, cc.mu)
                    sig = _signature(new, new_xi)
                states, xi = new, new_xi
                seen.append(sig)
            else:
                raise ConvergenceError(f"stick/slide inner loop did not settle in {max_inner} "
                                       f"iterations in load step {k + 1} at load fraction "
                                       f"{lam:.6g}", history=_tried(seen, states, xi),
                                       step=k, lam=lam)
            remaining = np.inf if approach else 1.0 - lam
            dlam, event = _next_event(cc, states, t, d, tdot, ddot, tol_t, remaining)
            if not np.isfinite(dlam):
                raise ConvergenceError(
                    f"the load cannot reach the target of load step {k + 1}: at load fraction "
                    f"{lam:.6g} no pair carries load and none is closing under the load of "
                    f"{_names(names, force)}", history=_tried(seen, states, xi),
                    step=k, lam=lam)
            t = t + dlam * tdot
            d = d + dlam * ddot
            u = u + dlam * udot
            p = p + dlam * pdot
            if not approach:
                lam += dlam
            F = cc.forces(u, p, t)
            increments += 1
            path.append((u.copy(), F.copy(), p.copy(), cc.monitor_values(u, p, t), k,
                         _pattern(states)))
            path_t.append(t.copy())
            if not approach and dlam >= remaining * (1 - 1e-12):
                break
            for i, state, direction in event:   # the pairs that hit a bound most likely switch
                states[i], xi[i] = state, direction
        else:
            raise ConvergenceError(f"no end of load step {k + 1} after {max_increments} "
                                   f"increments (load fraction {lam:.6g}); raise max_increments",
                                   history=[q[-1] for q in path[-10:]], step=k, lam=lam)
        ends.append(StepEnd(t.copy(), d.copy(), states.copy(), xi.copy(), u.copy(), F.copy(),
                            p.copy(), inc))
        starts.setdefault(key, []).append((*start[:3], slice(start[3], len(path)), k))
        if progress is not None:
            progress(k + 1, len(steps))
    return ContactSolution(t, d, states, xi, u, F, p, increments, iterations, path, ends,
                           cache.factorizations, path_t, replayed)


def active_set_path(cc: CondensedContact, steps, substeps: int = 1, tol: float = 1e-9,
                    max_inner: int = 200,
                    progress: Callable[[int, int], None] | None = None) -> ContactSolution:
    """Primal-dual active set (semi-smooth Newton) along a load path, ``substeps`` equal
    sub-steps per load step.

    Each sub-step solves the nonsmooth complementarity system exactly (the active sets are
    updated from ``-t_n - c d~_n`` and ``t_t + c (d~_t - d~_t,old)``); friction is
    incremental, with the slip of a sub-step measured from the previous sub-step's end. A
    force-controlled problem whose guess touches nowhere restarts from all pairs closed.
    ``progress(k, n)``: called after load step ``k`` (1-based) of the ``n`` has ended.
    """
    steps = _check_path(cc, steps)
    m, nd = cc.m, cc.nd
    t_scale, d_scale, _ = _scales_along(cc, steps)[-1]
    tol_t = tol * t_scale
    cN = cc.indicator_scale
    t = np.zeros(2 * m)
    u = np.zeros(nd)
    p = np.zeros(cc.np_)
    F = cc.forces(u, p, t)
    d_old = cc.kinematics(u, p, t)
    states = _initial_states(cc, d_old, tol * d_scale)
    all_closed = cc.closing.copy()
    xi = np.ones(m)
    cache = _PatternCache(cc)
    iterations = 0
    path, path_t, ends = [], [], []
    for k, st in enumerate(steps):
        force = np.array(st.force)
        u0, F0, p0 = u.copy(), F.copy(), p.copy()
        target = np.array(st.target)
        for sub in range(1, substeps + 1):
            frac = sub / substeps
            uD = u0 + frac * (target - u0)
            FF = F0 + frac * (target - F0)
            pk = p0 + frac * (np.array(st.loads) - p0)
            seen = []
            for _ in range(max_inner):
                iterations += 1
                stick_target = np.r_[np.zeros(m), d_old[m:]]
                b = stick_target - (cc.c + cc.E[:, ~force] @ uD[~force] + cc.G @ pk)
                f = FF - cc.K[:, ~force] @ uD[~force] - cc.H @ pk
                try:
                    t, uF = _solve_pattern(cc, cache.get(states, xi, force), np.concatenate([b, f]))
                except _Singular:
                    if (states == all_closed).all():
                        raise ConvergenceError(
                            f"the contact cannot carry the load in load step {k + 1}: singular "
                            f"contact system for pattern {_pattern(states)}",
                            history=seen, step=k, lam=frac) from None
                    states = all_closed.copy()
                    continue
                u = np.where(force, 0.0, uD)
                u[force] = uF
                d = cc.kinematics(u, pk, t)
                closed = (-t[:m] - cN * d[:m]) > tol_t
                new = np.where(closed, cc.closing, _OPEN)
                new_xi = xi.copy()
                if cc.coulomb.any():
                    lam = t[m:] + cN * (d[m:] - d_old[m:])
                    slip = (closed & ~cc.frozen & cc.coulomb
                            & (np.abs(lam) > cc.mu_coulomb * -t[:m] + tol_t))
                    new[slip] = _SLIP
                    new_xi[slip] = np.sign(lam[slip])
                if np.array_equal(new, states) and np.array_equal(new_xi, xi):
                    break
                sig = _signature(new, new_xi)
                if sig in seen:
                    raise ConvergenceError(f"active-set iteration cycles in load step {k + 1}, "
                                           f"sub-step {sub}", history=seen + [sig], step=k, lam=frac)
                seen.append(sig)
                states, xi = new, new_xi
            else:
                raise ConvergenceError(f"active-set iteration did not converge in {max_inner} "
                                       f"iterations (load step {k + 1}, sub-step {sub})",
                                       history=seen, step=k, lam=frac)
            d_old = d
            p = pk
            F = cc.forces(u, p, t)
            path.append((u.copy(), F.copy(), p.copy(), cc.monitor_values(u, p, t), k,
                         _pattern(states)))
            path_t.append(t.copy())
        ends.append(StepEnd(t.copy(), d_old.copy(), states.copy(), xi.copy(), u.copy(), F.copy(),
                            p.copy(), substeps))
        if progress is not None:
            progress(k + 1, len(steps))
    return ContactSolution(t, d_old, states, xi, u, F, p, len(path), iterations, path, ends,
                           cache.factorizations, path_t)


def _one_step(s_target, P_target) -> PathStep:
    if (s_target is None) == (P_target is None):
        raise ValueError("give exactly one of s_target and P_target")
    return PathStep((P_target is not None,), (s_target if P_target is None else P_target,))


def solve_incremental(cc: CondensedContact, s_target: float | None = None,
                      P_target: float | None = None, tol: float = 1e-9, max_increments: int = 2000,
                      max_inner: int = 200) -> ContactSolution:
    """:func:`follow_path` for one driver loaded proportionally from zero to the displacement
    ``s_target`` or the force ``P_target``."""
    return follow_path(cc, [_one_step(s_target, P_target)], tol, max_increments, max_inner)


def solve_active_set(cc: CondensedContact, s_target: float | None = None,
                     P_target: float | None = None, steps: int = 1, tol: float = 1e-9,
                     max_inner: int = 200) -> ContactSolution:
    """:func:`active_set_path` for one driver loaded from zero to ``s_target`` or
    ``P_target`` in ``steps`` equal steps."""
    return active_set_path(cc, [_one_step(s_target, P_target)], steps, tol, max_inner)
