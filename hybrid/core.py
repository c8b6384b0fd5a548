"""The generic solve, for any scene: problem -> element matrices -> assembly in reduced dofs ->
one factorization -> condensed contact system -> contact algorithm along the load path ->
recovery of the final displacement. A problem without a contact interface is linear: one solve
per load step along the same channels.

Nothing here knows the geometry: a scene describes its problem as a
:class:`hybrid.problem.ContactProblem` and its load history as
:class:`hybrid.contact.PathStep` s over the problem's channels (drivers, then distributed
loads).

Interference (initial gaps < 0): the state at zero load is itself a contact problem. The core
first *installs* it: the negative part of the gap enters as one more load channel (its weighted
gap ``Mhat [min(gap, 0), 0]``, no force) that an extra first step ramps from 0 to 1 with every
driver at zero (in the first step's control); the scene's steps follow with it held at 1. The
contact algorithm is unchanged, the channel is removed from what the core returns, and the
install step's end is :attr:`ProblemSolution.install`.

Pairs that cannot close (:attr:`ContactProblem.may_close`, a scene's prior): the core condenses
and solves the pairs marked there only (the Schur complement, the flexibility and the contact
path scale with their number) and treats the others as open. That is the full problem's
solution as long as the others stay open and so do the solved pairs next to them (a solved
pair's line-matrix row reaches its unsolved neighbour's gap): checked at the end of every load
step (the unsolved pairs' gaps from the recovered displacements, one solve with a right-hand
side per step) and at every increment (the neighbours' states). If a check fails the whole
problem is solved again with all pairs (``stats["may_close_widened"]`` says why), and so it is if
the contact solve of the marked pairs fails; the check is not made between the ends of a load
step for the unsolved pairs.
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp

from ._blas import single_thread
from .assembly import Assembly, DofMap, assemble
from .case import ContactAlgorithm, SolverOptions
from .contact import (CondensedContact, ContactSolution, ConvergenceError, PathStep, StepEnd,
                      active_set_path, follow_path)
from .linalg import NULL_PIVOT, condition_estimate, factorize
from .problem import ContactProblem

__all__ = ["Timer", "ProblemSolution", "DriverChannel", "LoadChannel", "channels", "dof_map",
           "solve_problem", "solve_paths", "MODULUS_SPREAD"]

#: A singular stiffness of materials whose moduli (``Material.E_ref``) span more than this
#: ratio is blamed on the ratio: the punch on its level-0 mesh fails from a ratio of 1e7
#: (1e6 solves), as the softer body's pivots fall below ``NULL_PIVOT`` of the largest entry.
MODULUS_SPREAD = 1e6


class Timer:
    """Wall time per phase (s), in the order the phases ran."""

    def __init__(self):
        self.times: dict[str, float] = {}
        self._t = time.perf_counter()

    def lap(self, name: str) -> None:
        now = time.perf_counter()
        self.times[name] = self.times.get(name, 0.0) + now - self._t
        self._t = now

    def restart(self) -> None:
        """Start the running lap now: the time since the last lap is not booked."""
        self._t = time.perf_counter()

    def split(self, name: str, seconds: float) -> None:
        """Book ``seconds`` of the running lap, measured inside it, as phase ``name``; the
        next :meth:`lap` gets the rest."""
        self.times[name] = self.times.get(name, 0.0) + seconds
        self._t += seconds


def dof_map(problem: ContactProblem) -> DofMap:
    """Free dofs, then one reduced dof per driver; supports held at zero.

    The free dofs are numbered node by node with the nodes sorted bottom to top, row by row
    (by y, then x): with the Schur complement of the contact dofs MUMPS can only use AMD,
    which breaks its ties in this order (punch, level 5 grading 1.5: 34 % fewer flops and
    137M instead of 166M factor entries than the mesh's own numbering); numbering node by
    node keeps the assembly on its fast path."""
    n = problem.mesh.ndofs
    role = np.full(n, -1, np.int64)          # -1 free, -2 held, j >= 0 driver j
    for sup in problem.supports:
        role[2 * sup.nodes + sup.axis] = -2
    for j, drv in enumerate(problem.drivers):
        dofs = 2 * drv.nodes + drv.axis
        taken = role[dofs] != -1
        if taken.any():
            node = int(drv.nodes[np.flatnonzero(taken)[0]])
            raise ValueError(f"node {node} of driver {drv.name!r} is already held or driven "
                             f"along {drv.axis.name.lower()}")
        role[dofs] = j
    free = np.flatnonzero(role == -1)
    xy = problem.mesh.nodes[free // 2]
    index = np.full(n, -1, np.int64)
    # by y, then x, then node (the two bodies' coincident nodes), then component
    index[free[np.lexsort((free % 2, free // 2, xy[:, 0], xy[:, 1]))]] = np.arange(len(free))
    driven = role >= 0
    index[driven] = len(free) + role[driven]
    return DofMap(index, len(free), len(problem.drivers))


def _reduced(dofmap: DofMap, vectors: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Global dof vectors (k of them) as free (n_free, k) and driver (n_drivers, k) parts."""
    nf, nd = dofmap.n_free, dofmap.n_drivers
    out = np.zeros((nf + nd + 1, len(vectors)))
    for j, v in enumerate(vectors):
        np.add.at(out[:, j], dofmap.index, v)   # held dofs (-1) land in the last row
    return out[:nf], out[nf:nf + nd]


#: Components of the unit normals and tangents below this are round-off (e.g. cos(pi/2)):
#: they would couple a pair to a dof it does not move and hide a held tangential component.
_ROUND_OFF = 1e-12


def _contact_operator(problem: ContactProblem, dofmap: DofMap):
    """``W_f`` (2m, n_free) sparse and ``W_d`` (2m, n_drivers) dense: normal rows
    ``n . (u_A - u_B)``, tangential rows ``t . (u_A - u_B)``, in reduced dofs."""
    itf = problem.interface
    m, nf, nd = itf.m, dofmap.n_free, dofmap.n_drivers
    rows, cols, vals = [], [], []
    for offset, vec in ((0, itf.normal), (m, itf.tangent)):
        for comp in (0, 1):
            for sign, nodes in ((1.0, itf.pairs[:, 0]), (-1.0, itf.pairs[:, 1])):
                coef = sign * vec[:, comp]
                r = dofmap.index[2 * nodes + comp]
                ok = (r >= 0) & (np.abs(coef) > _ROUND_OFF)
                rows.append(offset + np.flatnonzero(ok))
                cols.append(r[ok])
                vals.append(coef[ok])
    rows, cols, vals = map(np.concatenate, (rows, cols, vals))
    on_free = cols < nf
    W_f = sp.csr_matrix((vals[on_free], (rows[on_free], cols[on_free])), shape=(2 * m, nf))
    W_d = np.zeros((2 * m, nd))
    np.add.at(W_d, (rows[~on_free], cols[~on_free] - nf), vals[~on_free])
    moves = np.zeros(2 * m, bool)
    moves[rows] = True
    if not moves[:m].all():
        i = int(np.flatnonzero(~moves[:m])[0])
        raise ValueError(f"contact pair {i} (nodes {itf.pairs[i].tolist()}) cannot move normal to "
                         "the interface: both nodes are held")
    frozen = ~moves[m:] | itf.hold_tangential
    return W_f, W_d, frozen


@dataclass(frozen=True, eq=False)
class DriverChannel:
    """A rigid driver's channel along the path: ``u_path`` its displacement along its axis
    (length) and ``F_path`` the force it applies to the structure along it (force per unit
    thickness), at the start (zero) and at the end of every increment; ``u`` and ``F`` at the
    end of the path."""

    name: str
    u_path: np.ndarray
    F_path: np.ndarray

    @property
    def u(self) -> float:
        return float(self.u_path[-1])

    @property
    def F(self) -> float:
        return float(self.F_path[-1])


@dataclass(frozen=True, eq=False)
class LoadChannel:
    """A distributed load's channel along the path: ``p_path`` its amplitude (the load's own
    unit, e.g. a stress) at the start (zero) and at the end of every increment; ``p`` at the
    end of the path."""

    name: str
    p_path: np.ndarray

    @property
    def p(self) -> float:
        return float(self.p_path[-1])


def channels(problem: ContactProblem, sol: ContactSolution) -> dict:
    """The problem's load channels by name (:class:`DriverChannel` for each driver, then
    :class:`LoadChannel` for each distributed load) along the path of ``sol``."""
    nd, npat = len(problem.drivers), len(problem.loads)
    rows = [(np.zeros(nd), np.zeros(nd), np.zeros(npat))] + [r[:3] for r in sol.path]
    u, F, p = (np.array([r[i] for r in rows]).reshape(len(rows), -1) for i in range(3))
    out = {d.name: DriverChannel(d.name, u[:, j], F[:, j]) for j, d in enumerate(problem.drivers)}
    out.update({ld.name: LoadChannel(ld.name, p[:, j]) for j, ld in enumerate(problem.loads)})
    return out


@dataclass(frozen=True, eq=False)
class ProblemSolution:
    """What the core returns: the ``problem``, its ``assembly`` (element data for the stress
    recovery), the final global displacement ``u`` (2N,), the contact ``solution`` along the
    path (:class:`hybrid.contact.ContactSolution`; no pairs without an interface), the condensed
    contact system (None without an interface) and statistics; ``install``: the state at zero
    load after an interference is installed (see the module docstring), None without
    interference. ``event_u`` (only with ``solve_problem(..., events=True)``, else None):
    the global displacement (1 + len(solution.path), 2N) at the start of the path (zero
    load: the installed interference, or zero) and at the end of every increment; between
    two rows the displacement is linear in the load fraction (the increments end at the
    events of the incremental algorithm)."""

    problem: ContactProblem
    assembly: Assembly
    u: np.ndarray
    solution: ContactSolution
    condensed: CondensedContact | None
    stats: dict
    install: StepEnd | None = None
    event_u: np.ndarray | None = None

    @property
    def channels(self) -> dict:
        """The load channels by name along the path (:func:`channels`)."""
        return channels(self.problem, self.solution)


def _with_install(cc: CondensedContact, gap: np.ndarray, Mhat: sp.spmatrix, path: list[PathStep]):
    """The condensed system with the interference as a last load channel, and the path with the
    install step in front (see the module docstring)."""
    m, nd = cc.m, cc.nd
    g = Mhat @ np.r_[np.minimum(gap, 0.0), np.zeros(m)]
    monitors = cc.monitors
    if monitors is not None:
        Mu, Mp, Mt, m0 = monitors
        monitors = (Mu, np.column_stack([Mp, np.zeros(len(m0))]), Mt, m0)
    staged = CondensedContact(A=cc.A, c=cc.c - g, e=cc.E, k=cc.K, mu=cc.mu, frozen=cc.frozen,
                              G=np.column_stack([cc.G, g]), H=np.column_stack([cc.H, np.zeros(nd)]),
                              monitors=monitors)
    install = PathStep(path[0].force, (0.0,) * nd, (0.0,) * cc.np_ + (1.0,))
    return staged, [install] + [PathStep(st.force, st.target, st.loads + (1.0,)) for st in path]


def _without_install(sol: ContactSolution) -> tuple[ContactSolution, StepEnd]:
    """``sol`` of the staged system (:func:`_with_install`) in the problem's own channels: the
    install step's increments dropped, the others' step numbers shifted back."""
    strip = lambda e: StepEnd(e.t, e.d, e.states, e.xi, e.u, e.F, e.p[:-1], e.increments)
    keep = [i for i, row in enumerate(sol.path) if row[4] > 0]
    path = [(u, F, p[:-1], mon, k - 1, pattern) for u, F, p, mon, k, pattern in
            (sol.path[i] for i in keep)]
    out = ContactSolution(sol.t, sol.d, sol.states, sol.xi, sol.u, sol.F, sol.p[:-1],
                          sol.increments, sol.iterations, path, [strip(e) for e in sol.steps[1:]],
                          sol.factorizations, [sol.path_t[i] for i in keep], sol.replayed)
    return out, strip(sol.steps[0])


class _OutsideMayClose(Exception):
    """An unsolved pair, or a solved pair next to one, closed: solve all pairs."""


def _solved_pairs(problem: ContactProblem) -> np.ndarray | None:
    """The pairs to condense and solve (bool (m,)), or None for all: ``may_close`` with the
    interfering pairs (installed at zero load from all pairs' gaps, so then all)."""
    itf, mask = problem.interface, problem.may_close
    if itf is None or mask is None or mask.all() or (itf.gap < 0).any():
        return None
    return mask


def _on_all_pairs(sol: ContactSolution, solved: np.ndarray) -> ContactSolution:
    """``sol`` of the solved pairs with the unsolved ones added as open pairs (zero traction;
    their weighted kinematics ``d`` NaN until :func:`_check_open` sets them and those of the
    solved pairs next to them)."""
    m, idx = len(solved), np.flatnonzero(solved)
    rows = np.r_[idx, m + idx]

    def per_row(v, fill=0.0):
        out = np.full(2 * m, fill)
        out[rows] = v
        return out

    def per_pair(v):
        out = np.zeros(m, np.asarray(v).dtype)
        out[idx] = v
        return out

    def pattern(code: str) -> str:
        out = np.full(m, ord("O"), np.uint8)
        out[idx] = np.frombuffer(code.encode(), np.uint8)
        return out.tobytes().decode()

    ends = [StepEnd(per_row(e.t), per_row(e.d, np.nan), per_pair(e.states), per_pair(e.xi), e.u, e.F,
                    e.p, e.increments) for e in sol.steps]
    path = [(*row[:5], pattern(row[5])) for row in sol.path]
    return ContactSolution(per_row(sol.t), per_row(sol.d, np.nan), per_pair(sol.states), per_pair(sol.xi),
                           sol.u, sol.F, sol.p, sol.increments, sol.iterations, path, ends,
                           sol.factorizations, [per_row(t) for t in sol.path_t], sol.replayed)


def _check_open(sol: ContactSolution, solved: np.ndarray, Mhat: sp.spmatrix, kinematics,
                tol: float) -> np.ndarray:
    """Check a solution of the ``solved`` pairs (on all pairs, :func:`_on_all_pairs`) against
    the full problem (see the module docstring) and complete its ``d`` from the displacements
    at the ends of the load steps: ``kinematics(ends)`` (2m, k) the relative kinematics
    ``[gap, 0] + W u`` there, ``Mhat`` their weights. Returns the free displacements at the
    path's end (its last column) or raises :class:`_OutsideMayClose`."""
    m = len(solved)
    # rows whose weighted gap reaches an unsolved pair's: those pairs and their solved neighbours
    reached = (abs(Mhat) @ np.r_[~solved, ~solved].astype(float)) > 0
    border = solved & reached[:m]
    codes = np.frombuffer("".join(row[5] for row in sol.path).encode(), np.uint8).reshape(-1, m)
    closed = (codes[:, border] != ord("O")).any(axis=0)
    if closed.any():
        raise _OutsideMayClose(f"pair {int(np.flatnonzero(border)[closed][0])} next to the "
                               "pairs outside may_close closed")
    g, Uf = kinematics(sol.steps)
    opened = g[:m][~solved]
    bound = -tol * max(float(np.abs(g[:m]).max()), np.finfo(float).tiny)
    if (opened < bound).any():
        j = int(np.flatnonzero(~solved)[np.argmin(opened.min(axis=1))])
        raise _OutsideMayClose(f"pair {j} outside may_close closed (gap {opened.min():.3g})")
    D = Mhat @ g
    for j, end in enumerate(sol.steps):
        end.d[reached] = D[reached, j]
    sol.d[:] = sol.steps[-1].d
    return Uf[:, -1]


def _round_off_free(Kc: np.ndarray, Kdd: np.ndarray) -> np.ndarray:
    # A driver of a body that only the contact holds has an exactly zero condensed stiffness;
    # what is left is cancellation round-off, which for a stiff, nearly incompressible body
    # would show as a 1e-8 mismatch between the driver force and the contact force.
    d = np.sqrt(np.abs(np.diag(Kdd)))
    return np.where(np.abs(Kc) <= 1e-8 * np.outer(d, d), 0.0, Kc)


def _linear_path(Kc: np.ndarray, H: np.ndarray, monitors, path: list[PathStep]) -> ContactSolution:
    """The load path of a problem without contact: ``F = Kc u + H p`` on the drivers, each
    step's force-controlled drivers' displacements solved from their targets (one increment
    per step, the response being linear). The solution has no pairs (m = 0)."""
    none, nd = np.zeros(0), len(Kc)
    rows, ends = [], []
    for k, st in enumerate(path):
        force = np.asarray(st.force, bool).reshape(nd)
        target = np.asarray(st.target, float).reshape(nd)
        p = np.asarray(st.loads, float).reshape(H.shape[1])
        u = np.where(force, 0.0, target)
        if force.any():
            rhs = target[force] - H[force] @ p - Kc[np.ix_(force, ~force)] @ u[~force]
            u[force] = np.linalg.solve(Kc[np.ix_(force, force)], rhs)
        F = Kc @ u + H @ p
        mon = none if monitors is None else monitors[0] @ u + monitors[1] @ p
        rows.append((u, F, p, mon, k, ""))
        ends.append(StepEnd(none, none, np.zeros(0, np.int8), none, u, F, p, 1))
    u, F, p = rows[-1][:3]
    return ContactSolution(none, none, np.zeros(0, np.int8), none, u, F, p, increments=len(path),
                           path=rows, steps=ends, path_t=[none] * len(rows))


def solve_problem(problem: ContactProblem, path: list[PathStep], options: SolverOptions,
                  timer: Timer | None = None, *,
                  progress: Callable[[int, int], None] | None = None,
                  events: bool = False) -> ProblemSolution:
    """Solve ``problem`` along the load ``path`` (see the module docstring): :func:`solve_paths`
    with one path."""
    return solve_paths(problem, [path], options, [timer or Timer()], progress=progress,
                       events=events)[0]


def solve_paths(problem: ContactProblem, paths: list[list[PathStep]], options: SolverOptions,
                timers: list[Timer] | None = None, *,
                progress: Callable[[int, int], None] | None = None,
                events: bool = False) -> list[ProblemSolution]:
    """Solve ``problem`` along each of the load ``paths``, one assembly, factorization and
    condensation for all of them (a sweep over load paths: e.g. bypass/bearing ratios);
    ``timers``: one :class:`Timer` per path (the shared phases are booked on the first).

    ``events``: also recover the displacement at the start and at the end of every
    increment (:attr:`ProblemSolution.event_u`; one solve with as many right-hand sides,
    2N doubles each).

    ``progress(k, n)``: called once after each load step ``k`` (1-based) of the ``n`` of
    a path has been solved (e.g. a progress line); not part of the case.

    With :attr:`ContactProblem.may_close` only those pairs are condensed and solved, checked
    and widened to all pairs if need be (the module docstring); ``stats["solved_pairs"]``
    says how many were.

    Raises :class:`hybrid.ConvergenceError` if the contact iteration does not settle or the
    load cannot be carried, ``ValueError`` for invalid input (e.g. an inverted element) and
    :class:`numpy.linalg.LinAlgError` if the structure with its drivers held is not supported.
    """
    paths = list(paths)
    timers = [Timer() for _ in paths] if timers is None else list(timers)
    if not paths or len(timers) != len(paths):
        raise ValueError(f"{len(paths)} load paths for {len(timers)} timers: give at least one "
                         "path and one timer each")
    solved = _solved_pairs(problem)
    if solved is not None:
        try:
            return _solve_paths(problem, paths, options, timers, progress, events, solved)
        except (_OutsideMayClose, ConvergenceError) as exc:
            why = (str(exc) if isinstance(exc, _OutsideMayClose) else
                   f"the solve of the {int(solved.sum())} may_close pairs failed: {exc}")
            out = _solve_paths(problem, paths, options, timers, progress, events, None)
            for ps in out:
                ps.stats["may_close_widened"] = why
            return out
    return _solve_paths(problem, paths, options, timers, progress, events, None)


def _solve_paths(problem: ContactProblem, paths: list[list[PathStep]], options: SolverOptions,
                 timers: list[Timer], progress, events: bool,
                 solved: np.ndarray | None) -> list[ProblemSolution]:
    """:func:`solve_paths` on the ``solved`` pairs (bool (m,)) or, None, on all."""
    timer = timers[0]
    dm = dof_map(problem)
    asm = assemble(problem.mesh, problem.materials, problem.element, dm)
    timer.split("elements", asm.times["elements"])
    timer.lap("assembly")

    itf = problem.interface
    m = 0 if itf is None else itf.m
    if itf is not None:
        W_f, W_d, frozen = _contact_operator(problem, dm)
        Mhat = sp.kron(sp.eye(2), sp.csr_matrix(itf.line_matrix()), format="csr")
        if solved is None:
            ms, Ws_f, Ws_d, Ms, gap_s, frozen_s = m, W_f, W_d, Mhat, itf.gap, frozen
        else:
            ms, rows = int(solved.sum()), np.r_[solved, solved]
            Ws_f, Ws_d, Ms = W_f[rows], W_d[rows], Mhat[rows][:, rows]
            gap_s, frozen_s = itf.gap[solved], frozen[solved]
    try:
        lu = factorize(asm.K, options.backend,
                       schur_dofs=None if itf is None else np.unique(Ws_f.indices))
    except np.linalg.LinAlgError as exc:
        moduli = [mat.E_ref for mat in set(problem.materials)]
        lo, hi = min(moduli), max(moduli)
        if hi <= MODULUS_SPREAD * lo:
            raise
        raise np.linalg.LinAlgError(
            f"structure stiffness is numerically singular with moduli from {lo:g} to {hi:g} "
            f"(ratio {hi / lo:.3g}): the softer body's stiffness falls below the pivot "
            f"threshold, {NULL_PIVOT:g} of the largest entry; bring the moduli closer") from exc
    timer.lap("factorization")
    extra = {}
    if options.condition_estimate:
        extra["stiffness_condition"] = condition_estimate(asm.K, lu)
        timer.lap("condition estimate")

    f_free, f_drv = _reduced(dm, [ld.vector for ld in problem.loads])
    w_free, w_drv = _reduced(dm, [mo.weights for mo in problem.monitors])
    nd, npat = dm.n_drivers, len(problem.loads)
    rhs = np.hstack([asm.K_fd, f_free, w_free])
    sol_rhs = lu.solve(rhs) if rhs.shape[1] else rhs
    Z, Y, Q = sol_rhs[:, :nd], sol_rhs[:, nd:nd + npat], sol_rhs[:, nd + npat:]
    Kc = _round_off_free(asm.K_dd - asm.K_fd.T @ Z, asm.K_dd)
    H = asm.K_fd.T @ Y - f_drv
    mon = (w_drv.T - w_free.T @ Z, w_free.T @ Y) if problem.monitors else None
    cc, contact_stats = None, {}
    if itf is not None:
        monitors = None if mon is None else (*mon, -(Ms @ (Ws_f @ Q)).T,
                                             np.zeros(len(problem.monitors)))
        mu = itf.mu if solved is None or np.ndim(itf.mu) == 0 else itf.mu[solved]
        cc = CondensedContact(A=Ms @ (Ms @ lu.flexibility(Ws_f)).T,
                              c=Ms @ np.r_[gap_s, np.zeros(ms)], e=Ms @ (Ws_d - Ws_f @ Z),
                              k=Kc, mu=mu, frozen=frozen_s, G=Ms @ (Ws_f @ Y), H=H,
                              monitors=monitors)
        contact_stats["solved_pairs"] = ms
        keep = ~np.r_[np.zeros(ms, bool), frozen_s]
        eig = np.linalg.eigvalsh(cc.A[np.ix_(keep, keep)])
        if eig[0] <= 0:
            raise ConvergenceError(f"the contact flexibility is not positive definite (eigenvalues "
                                   f"{eig[0]:.3e} .. {eig[-1]:.3e}): the structure is not supported")
        contact_stats["contact_condition"] = float(eig[-1] / eig[0])
        if not math.isfinite(contact_stats["contact_condition"]):
            raise ConvergenceError("the contact flexibility has a non-finite condition number")
        timer.lap("condensation")

    out = []
    for j, (path, timer) in enumerate(zip(paths, timers)):
        if j:
            timer.restart()
        install = None
        if itf is None:
            sol = _linear_path(Kc, H, mon, path)
            timer.lap("linear solve")
            uf = lu.solve(f_free @ sol.p - asm.K_fd @ sol.u)
        else:
            interference = bool((itf.gap < 0).any())
            staged, staged_path = _with_install(cc, itf.gap, Mhat, path) if interference else (cc, path)
            staged_progress = progress
            if interference and progress is not None:    # the install step is not the case's
                staged_progress = lambda k, n: progress(k - 1, n - 1) if k > 1 else None
            with single_thread():
                if options.algorithm is ContactAlgorithm.INCREMENTAL:
                    sol = follow_path(staged, staged_path, tol=options.tol,
                                      max_increments=options.max_increments,
                                      max_inner=options.max_inner, names=problem.channels,
                                      progress=staged_progress)
                else:
                    sol = active_set_path(staged, staged_path, substeps=options.steps,
                                          tol=options.tol, max_inner=options.max_inner,
                                          progress=staged_progress)
            sol, install = _without_install(sol) if interference else (sol, None)
            timer.lap("contact")
            if solved is None:
                uf = lu.solve(f_free @ sol.p - asm.K_fd @ sol.u - W_f.T @ (Mhat @ sol.t))
            else:
                def kinematics(ends):
                    U = np.array([e.u for e in ends]).reshape(len(ends), nd).T
                    P = np.array([e.p for e in ends]).reshape(len(ends), npat).T
                    T = np.array([e.t for e in ends]).T
                    Uf = lu.solve(f_free @ P - asm.K_fd @ U - W_f.T @ (Mhat @ T))
                    return np.r_[itf.gap, np.zeros(m)][:, None] + W_f @ Uf + W_d @ U, Uf
                sol = _on_all_pairs(sol, solved)
                uf = _check_open(sol, solved, Mhat, kinematics, options.tol)
        u = dm.expand(uf, sol.u)
        if not (np.isfinite(u).all() and np.isfinite(sol.F).all()):
            raise ConvergenceError("the recovered displacements are not finite")
        timer.lap("recovery")
        event_u = None
        if events:
            t0, u0, p0 = ((install.t, install.u, install.p) if install is not None
                          else (np.zeros(2 * m), np.zeros(nd), np.zeros(npat)))
            U = np.array([u0] + [row[0] for row in sol.path]).T
            P = np.array([p0] + [row[2] for row in sol.path]).reshape(1 + len(sol.path), npat).T
            rhs = f_free @ P - asm.K_fd @ U
            if itf is not None:
                T = np.array([t0] + sol.path_t).T
                rhs = rhs - W_f.T @ (Mhat @ T)
            event_u = np.array([dm.expand(x, U[:, j]) for j, x in enumerate(lu.solve(rhs).T)])
            timer.lap("events")
        mesh = problem.mesh
        stats = {"dofs": mesh.ndofs, "free_dofs": dm.n_free, "pairs": m, "cells": mesh.ncells,
                 "transition_cells": len(mesh.blocks.get(5, [()])[0]),
                 "increments": sol.increments, "iterations": sol.iterations,
                 "pattern_factorizations": sol.factorizations, "replayed_steps": sol.replayed,
                 "factor_nnz": lu.nnz,
                 "backend": lu.backend.value, "schur_complement": lu.schur_dofs is not None,
                 **contact_stats, **extra}
        out.append(ProblemSolution(problem, asm, u, sol, cc, stats, install, event_u))
    return out
