"""The nonlinear solution of the Nitsche contact problem: Newton, line searches, friction
strategies and adaptive load steps.

Newton. Each iteration assembles the Jacobian of the current residual, factors it with MUMPS
(PETSc KSP ``preonly`` + LU) and solves for the correction. Under force control the platen
displacement of each force-controlled channel (the platen's u_y, and its u_x where the model
drives it: k = 1 or 2) is one more unknown: the correction is bordered,
``d = z1 + sum_j ds_j z_j`` with ``J z1 = -F`` and ``z_j`` the response to a unit motion of
channel j (the same factorization), and the ``ds`` from the k x k Schur system of the
linearized reactions ``R_i + R_i'(z1) + sum_j ds_j R_i'(z_j) = R_i,target``.

Line searches. ``EXACT`` (for residuals that are the gradient of a convex energy phi: the
frictionless, tied and fixed-point laws with theta = 1, displacement formulation): the full step if it decreases the
energy by Armijo's rule (this lets the active set jump) or if ``phi'(1) <= 0.1 |phi'(0)|``
(a test free of the cancellation of energy differences near convergence), else the root of
the directional derivative ``phi'(a) = F(u + a d).d (+ (R - R_target) ds)``, found by the
Illinois method on the piecewise-linear, increasing phi' until ``|phi'(a)| <= 0.1 |phi'(0)|``;
this makes the semi-smooth Newton globally convergent. ``RESIDUAL`` (the Coulomb law, which
has no energy): backtracking on the residual norm (Armijo, halving to 1/128); if no trial
decreases the norm, the full step is taken (a kink of the non-smooth residual can make the
Newton direction no descent direction; the iteration bound then decides).

Friction strategies (:class:`~verification.options.FrictionStrategy`): ``NEWTON`` on the
Coulomb residual; ``CONTINUATION``: ``NEWTON`` with gamma0 / 3, then with gamma0 from that
solution (the Nitsche parameter is the augmentation parameter of the stick/slip switch; a
large one makes the semi-smooth Newton jump between stick and slip at points of tiny slip;
measured on the off-axis ply of 60 degrees, P2 level 1: 18 + 13 iterations, against no
convergence in 30 directly); ``FIXED_POINT``: repeatedly freeze the friction threshold at
the current iterate and solve the Tresca problem (``EXACT`` line search for theta = 1) until
the Coulomb residual itself is below the tolerance (slow where most of the interface slips,
but each Tresca solve converges); ``AUTO``: these three in turn, each from the step's start.

Load steps. Each step of a load history is a :class:`Segment`, marched in sub-steps from the
previous step's converged state; ``u_old`` is the previous converged sub-step, so the
tangential condition acts on the slip increment and reversal, unloading and reloading are
followed. Within a segment the load factor goes from 0 to 1 in steps of at most ``1 / steps`` (for curved
profiles in steps of its square root); the predictor extrapolates the last two converged states linearly (exact for a flat punch, whose
solution is proportional to the load). A step that fails is retried with half the increment;
after a step of at most ``easy_iterations`` Newton iterations the increment doubles again (up
to ``1 / steps``). Below ``min_step``: :class:`~verification.NitscheConvergenceError` (at once
for the first step of a flat punch, whose problem is the same at every load scale).
A step has converged when the residual norm is at most ``max(rtol * F_step, atol * F_load)``
(``F_step``: the out-of-balance force the step's load increment causes at the previous
state; ``F_load``: that of the whole load from the unloaded state).
"""
from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from enum import Enum
from itertools import count

import numpy as np
from petsc4py import PETSc
from dolfinx import fem
from mpi4py import MPI

from . import _compat as C
from .errors import NitscheConvergenceError
from .forms import NitscheForms, Variant
from .model import Model
from .options import FrictionStrategy, NitscheOptions

__all__ = ["LineSearch", "Equations", "Segment", "PathSolver"]

log = logging.getLogger("verification")
_ids = count()
_FWD = dict(addv=PETSc.InsertMode.INSERT, mode=PETSc.ScatterMode.FORWARD)


class LineSearch(str, Enum):
    EXACT = "exact"
    RESIDUAL = "residual"


class Equations:
    """Assembly of one :class:`~verification.forms.Variant` and its linear solver."""

    def __init__(self, comm, variant: Variant, bcs, petsc_options: dict):
        self.variant = variant
        self.bcs = bcs
        self.A = C.create_matrix(variant.J)
        self.b = C.create_vector(variant.F)
        self.ksp = PETSc.KSP().create(comm)
        prefix = f"verif{next(_ids)}_"
        self.ksp.setOptionsPrefix(prefix)
        opts = PETSc.Options()
        settings = {"ksp_type": "preonly", "pc_type": "lu", "pc_factor_mat_solver_type": "mumps",
                    **petsc_options}
        for k, val in settings.items():
            opts[prefix + k] = val
        self.ksp.setOperators(self.A)
        self.ksp.setFromOptions()
        for k in settings:
            opts.delValue(prefix + k)

    def residual(self, uvec) -> PETSc.Vec:
        """``b = F(u)`` with the Dirichlet rows ``u - g`` (u holds the Dirichlet values, so
        they are zero)."""
        b = self.b
        with b.localForm() as bl:
            bl.set(0.0)
        C.assemble_vector(b, self.variant.F)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        C.set_bc(b, self.bcs, uvec, -1.0)
        return b

    def factor(self) -> None:
        self.A.zeroEntries()
        C.assemble_matrix(self.A, self.variant.J, self.bcs)
        self.A.assemble()
        self.ksp.setOperators(self.A)

    def solve(self, rhs, x) -> bool:
        self.ksp.solve(rhs, x)
        x.ghostUpdate(**_FWD)
        return self.ksp.getConvergedReason() > 0

    def destroy(self) -> None:
        for o in (self.ksp, self.A, self.b):
            o.destroy()


@dataclass
class NewtonOutcome:
    converged: bool
    iterations: int
    history: list = field(default_factory=list)


@dataclass
class StepRecord:
    """One converged sub-step: ``load`` factor, Newton ``iterations``, the ``strategy`` that
    converged, the fixed point's threshold updates (0 without), the load ``step`` of the
    history (0-based) it belongs to and the ``platen`` state at its end (u_x, u_y, F_x, F_y:
    the driver's displacements and the reactions, F_x = 0 where the platen x is not driven)."""

    load: float
    iterations: int
    strategy: str
    fixed_point_updates: int = 0
    step: int = 0
    platen: tuple = ()


@dataclass(frozen=True)
class Segment:
    """One load step as the path solver marches it, load factor 0 to 1: under ``force``
    control the reaction target moves linearly from ``start[0]`` to ``end[0]`` (the platen's
    u_y is an unknown), else the platen's u_y does; ``start[1]`` to ``end[1]``: the platen's
    u_x (a model with a driven platen x only), under ``force`` control its reaction F_x (both
    channels are force controlled, as hybrid's :class:`hybrid.LoadStep`); ``traction``:
    (start, end) of the model's distributed load scale
    (:attr:`verification.model.Model.traction`; a model with one only), linear in the same
    load factor."""

    force: bool
    start: tuple[float, float]
    end: tuple[float, float]
    traction: tuple[float, float] = (0.0, 0.0)


class PathSolver:
    """Drives a :class:`~verification.forms.NitscheForms` problem along its load path.

    ``delta``: the final platen displacement (downward positive) under displacement control;
    ``force``: the final reaction (negative pressing) under force control (then ``delta`` is
    the trial displacement that first establishes the contact). ``curved``: a curved
    profile, whose contact zone grows with the load (half-width ~ sqrt(load) for a Hertz
    contact): its load steps are uniform in sqrt(load factor), so that the contact edge
    advances evenly and the first steps, where it moves fastest, are small.

    ``u_x``: the platen's u_x at the end of the first step (a driven platen x only; under
    force control its reaction F_x, then the trial holds u_x = 0);
    ``bordered``: whether any step is force controlled (default: the first one is);
    ``traction``: the model's distributed load scale at the end of the first step (a model
    with one only), applied in proportion to the first step's load (to the force under force
    control, to the platen displacement under displacement control).
    """

    def __init__(self, model: Model, forms: NitscheForms, opts: NitscheOptions, curved: bool,
                 delta: float, force: float | None, label: str, u_x: float = 0.0,
                 bordered: bool | None = None, traction: float = 0.0):
        self.model, self.forms, self.opts = model, forms, opts
        self.comm = model.comm
        self.delta, self.force, self.label, self.u_x = delta, force, label, u_x
        if traction and model.traction is None:
            raise ValueError(f"{label}: a traction {traction!r} on a model without a distributed load")
        self.traction = traction
        self._follow_motion = 0.0   # the trial's driver motion per unit traction fraction
        bordered = force is not None if bordered is None else bordered
        self.nominal = opts.nominal_steps(curved)
        self.curved = curved
        self.power = 2.0 if curved else 1.0
        petsc = dict(opts.petsc_options)
        self.exact = Equations(self.comm, forms.exact, model.bcs, petsc)
        self.fixed = (Equations(self.comm, forms.fixed, model.bcs, petsc)
                      if forms.fixed is not None else None)
        self.uvec = C.petsc_vec(forms.u)
        self.x0 = self.uvec.duplicate()
        self.d = self.uvec.duplicate()
        self.top, self.top_x = model.top, model.top_x
        # per channel (u_y, then u_x where driven): the unit lifting and its response
        xs = (False, True) if bordered and self.top_x is not None else (False,) if bordered else ()
        self.unit_bcs = [model.unit_platen_supports(x) for x in xs]
        self.z = [self.uvec.duplicate() for _ in xs]
        self.target: float | None = None    # the current step's reaction target (force control)
        self.target_x: float | None = None  # and the platen's F_x target (a driven x only)
        self.segment: Segment | None = None
        self.step = 0                     # the load step of the history being marched
        self.linear_solves = 0
        self.steps: list[StepRecord] = []
        self.cuts = 0
        self.F_load = 0.0

    # --- state ----------------------------------------------------------------------------
    def _state(self) -> tuple:
        """(u, platen u_y) and, where the platen x is driven, its u_x."""
        s = self.forms.u.x.array.copy(), float(self.top.value)
        return s if self.top_x is None else s + (float(self.top_x.value),)

    @staticmethod
    def _x(state) -> float:
        return state[2] if len(state) > 2 else 0.0

    def _restore(self, state) -> None:
        self.forms.u.x.array[:] = state[0]
        self.top.value = state[1]
        if self.top_x is not None and self.target_x is not None:
            self.top_x.value = self._x(state)

    def _impose_supports(self) -> None:
        C.set_bc(self.uvec, self.model.bcs, None, 1.0)
        self.uvec.ghostUpdate(**_FWD)

    def _total(self, form) -> float:
        return self.comm.allreduce(float(fem.assemble_scalar(form)), op=MPI.SUM)

    def _platen(self) -> tuple[float, float, float, float]:
        """(u_x, u_y, F_x, F_y) of the driver now (see :class:`StepRecord`)."""
        driven_x = self.top_x is not None
        return (float(self.top_x.value) if driven_x else 0.0, float(self.top.value),
                self._total(self.forms.reaction_x) if driven_x else 0.0,
                self._total(self.forms.exact.reaction))

    # --- Newton ---------------------------------------------------------------------------
    def _channels(self, variant: Variant) -> list:
        """(reaction form, its derivative form, target) of the force-controlled channels."""
        if self.target is None:
            return []
        out = [(variant.reaction, variant.reaction_derivative, self.target)]
        if self.target_x is not None:
            out.append((variant.reaction_x, variant.reaction_x_derivative, self.target_x))
        return out

    def _merit(self, eq: Equations) -> tuple[float, tuple]:
        """(residual norm including the force equations, reaction mismatches R - R_target
        per force-controlled channel)."""
        b = eq.residual(self.uvec)
        f2 = b.norm() ** 2
        mismatch = tuple(self._total(R) - target for R, _, target in self._channels(eq.variant))
        f2 += sum(m ** 2 for m in mismatch)
        return math.sqrt(f2), mismatch

    def _slope(self, eq: Equations, mismatch: tuple, ds: tuple) -> float:
        """phi'(a) at the current u: F(u).d + sum (R_i - R_i,target) ds_i (eq.b holds F(u))."""
        return eq.b.dot(self.d) + sum(m * s for m, s in zip(mismatch, ds))

    def _drivers(self) -> list:
        """The driver Constants of the force-controlled channels (platen u_y, u_x)."""
        return [self.top, self.top_x][:len(self._channels(self.exact.variant))]

    def _move(self, alpha: float, ds: tuple, t0: tuple) -> None:
        self.uvec.waxpy(alpha, self.d, self.x0)
        self.uvec.ghostUpdate(**_FWD)
        if not ds:
            self.top.value = t0[0]
        for c, s, t in zip(self._drivers(), ds, t0):
            c.value = t + alpha * s

    def _direction(self, eq: Equations, mismatch: tuple) -> tuple[bool, tuple]:
        """Newton correction into self.d (and the driver corrections ds, one per
        force-controlled channel); False if a linear solve failed."""
        eq.factor()
        rhs = eq.b
        rhs.scale(-1.0)
        ok = eq.solve(rhs, self.d)
        rhs.scale(-1.0)
        self.linear_solves += 1
        channels = self._channels(eq.variant)
        if not channels or not ok:
            return ok, ()
        zs = [self.d] + self.z[:len(channels)]
        for z, bcs in zip(zs[1:], self.unit_bcs):
            b2 = z.duplicate()
            with b2.localForm() as bl:
                bl.set(0.0)
            C.apply_lifting(b2, eq.variant.J, bcs, None, 1.0)
            b2.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
            C.set_bc(b2, bcs, None, 1.0)
            ok = eq.solve(b2, z) and ok
            b2.destroy()
            self.linear_solves += 1
        direction = C.petsc_vec(self.forms.direction)
        # slopes[i][j]: channel i's reaction derivative along z1 (j = 0) and z_j
        slopes = [[0.0] * len(zs) for _ in channels]
        for j, z in enumerate(zs):
            z.copy(direction)
            direction.ghostUpdate(**_FWD)
            for i, (_, dR, _) in enumerate(channels):
                slopes[i][j] = self._total(dR)
        if len(channels) == 1:
            if not (ok and slopes[0][1] != 0.0):
                return False, ()
            ds = ((-mismatch[0] - slopes[0][0]) / slopes[0][1],)
        else:
            S = np.array([row[1:] for row in slopes])
            if not (ok and np.all(np.isfinite(S)) and np.linalg.cond(S) < 1e14):
                return False, ()
            ds = tuple(np.linalg.solve(S, [-m - row[0] for m, row in zip(mismatch, slopes)]))
        for s, z in zip(ds, zs[1:]):
            self.d.axpy(s, z)
        self.d.ghostUpdate(**_FWD)
        return True, ds

    def _energy(self, eq: Equations) -> float:
        """The energy of eq's residual at the current u (minus the work of the target force)."""
        E = self._total(eq.variant.energy)
        for c, (_, _, target) in zip(self._drivers(), self._channels(eq.variant)):
            E -= target * float(c.value)
        return E

    def _line_search(self, eq: Equations, kind: LineSearch, f0: float, mismatch: tuple,
                     ds: tuple, t0: tuple):
        """Step length, new merit and mismatch (u and the platen left at the new point)."""
        if kind is LineSearch.EXACT:
            g0 = self._slope(eq, mismatch, ds)
            if g0 < 0.0:
                return self._exact(eq, g0, ds, t0)
        best = (math.inf, 1.0)
        alpha = 1.0
        while alpha >= 1.0 / 128:
            self._move(alpha, ds, t0)
            f, mismatch = self._merit(eq)
            if f <= (1.0 - 1e-4 * alpha) * f0:
                return alpha, f, mismatch
            best = min(best, (f, alpha))
            alpha *= 0.5
        alpha = best[1] if best[0] < f0 else 1.0
        self._move(alpha, ds, t0)
        f, mismatch = self._merit(eq)
        return alpha, f, mismatch

    def _exact(self, eq: Equations, g0: float, ds: tuple, t0: tuple):
        """The full step if phi'(1) <= 0.1 |g0| or (with an energy) if it decreases the energy
        by Armijo's rule; else the root of phi' on (0, 1) by the Illinois method (phi convex,
        phi'(0) = g0 < 0), to |phi'(a)| <= 0.1 |g0|."""
        E0 = self._energy(eq) if eq.variant.energy is not None else None
        self._move(1.0, ds, t0)
        f, mismatch = self._merit(eq)
        g = self._slope(eq, mismatch, ds)
        alpha = 1.0
        if g <= 0.1 * abs(g0) or (E0 is not None and self._energy(eq) <= E0 + 1e-4 * g0):
            return alpha, f, mismatch
        (a_lo, g_lo), (a_hi, g_hi), side = (0.0, g0), (1.0, g), 0
        for _ in range(12):
            alpha = a_hi - g_hi * (a_hi - a_lo) / (g_hi - g_lo)
            self._move(alpha, ds, t0)
            f, mismatch = self._merit(eq)
            g = self._slope(eq, mismatch, ds)
            if abs(g) <= 0.1 * abs(g0):
                break
            if g > 0.0:
                a_hi, g_hi = alpha, g
                if side == 1:
                    g_lo *= 0.5
                side = 1
            else:
                a_lo, g_lo = alpha, g
                if side == -1:
                    g_hi *= 0.5
                side = -1
        return alpha, f, mismatch

    def newton(self, eq: Equations, kind: LineSearch, tol: float, max_it: int) -> NewtonOutcome:
        """Semi-smooth Newton from the current state (after imposing the supports)."""
        self._impose_supports()
        f, mismatch = self._merit(eq)
        out = NewtonOutcome(False, 0, [f])
        while True:
            if f <= tol:
                out.converged = True
                return out
            if out.iterations == max_it or not math.isfinite(f):
                return out
            t0 = (float(self.top.value),) + tuple(float(c.value) for c in self._drivers()[1:])
            self.uvec.copy(self.x0)
            ok, ds = self._direction(eq, mismatch)
            out.iterations += 1
            if not ok:
                return out
            alpha, f, mismatch = self._line_search(eq, kind, f, mismatch, ds, t0)
            out.history.append(f)
            log.debug("%s: newton %d |F| = %.3e (step %.3g)", self.label, out.iterations, f, alpha)

    # --- one load step --------------------------------------------------------------------
    def _law_search(self) -> LineSearch:
        convex = self.opts.theta == 1.0 and not self.model.mixed
        return LineSearch.EXACT if convex else LineSearch.RESIDUAL

    def _fixed_point(self, tol: float) -> tuple[NewtonOutcome, int]:
        forms, opts = self.forms, self.opts
        total = NewtonOutcome(False, 0, [])
        for k in range(1, opts.fixed_point_max_it + 1):
            forms.u_k.x.array[:] = forms.u.x.array
            inner = self.newton(self.fixed, self._law_search(), tol, opts.tresca_max_it)
            total.iterations += inner.iterations
            total.history += inner.history
            if not inner.converged:
                return total, k
            f, _ = self._merit(self.exact)
            total.history.append(f)
            if f <= tol:
                total.converged = True
                return total, k
        return total, opts.fixed_point_max_it

    def _continuation(self, tol: float) -> NewtonOutcome:
        """Newton on the exact law with gamma0 / 3, then with gamma0 from there."""
        gamma0 = self.opts.gamma0
        total = NewtonOutcome(False, 0, [])
        try:
            for g in (gamma0 / 3.0, gamma0):
                self.forms.gamma0.value = g
                out = self.newton(self.exact, LineSearch.RESIDUAL, tol, self.opts.newton_max_it)
                total.iterations += out.iterations
                total.history += out.history
                if not out.converged:
                    return total
            total.converged = True
            return total
        finally:
            self.forms.gamma0.value = gamma0

    _CHAINS = {FrictionStrategy.AUTO: ("newton", "continuation", "fixed-point"),
               FrictionStrategy.NEWTON: ("newton",),
               FrictionStrategy.CONTINUATION: ("continuation",),
               FrictionStrategy.FIXED_POINT: ("fixed-point",)}

    def solve_step(self, tol: float) -> tuple[NewtonOutcome, str, int]:
        """(outcome, the strategy that ended it, fixed-point updates) of the current load step."""
        opts = self.opts
        if self.fixed is None:
            return self.newton(self.exact, self._law_search(), tol, opts.newton_max_it), "newton", 0
        chain = self._CHAINS[opts.strategy]
        start = self._state()
        total = NewtonOutcome(False, 0, [])
        updates = 0
        for name in chain:
            self._restore(start)
            if name == "newton":
                out = self.newton(self.exact, LineSearch.RESIDUAL, tol, opts.newton_max_it)
            elif name == "continuation":
                out = self._continuation(tol)
            else:
                out, updates = self._fixed_point(tol)
            total.iterations += out.iterations
            total.history += out.history
            if out.converged:
                total.converged = True
                return total, name, updates
        return total, chain[-1], updates

    # --- the load path --------------------------------------------------------------------
    def _set_load(self, lam: float) -> None:
        (y0, x0), (y1, x1) = self.segment.start, self.segment.end
        y = y0 + lam * (y1 - y0)
        x = x0 + lam * (x1 - x0)
        force_x = self.segment.force and self.top_x is not None
        self.target_x = x if force_x else None
        if self.segment.force:
            self.target = y
        else:
            self.target = None
            self.top.value = y
        if self.top_x is not None and not force_x:
            self.top_x.value = x
        if self.model.traction is not None:
            t0, t1 = self.segment.traction
            self.model.traction.value = t0 + lam * (t1 - t0)

    def _out_of_balance(self, state, lam: float) -> float:
        """Residual norm at the converged ``state`` with the load of factor ``lam``."""
        self._restore(state)
        self._set_load(lam)
        self._impose_supports()
        return self._merit(self.exact)[0]

    def march(self, lam0: float, prev, steps: int) -> None:
        """At most ``steps`` load steps (more after failures) from the converged state at
        ``lam0`` to 1; ``prev``: an earlier (state, load factor) pair for the predictor. The
        steps are uniform in ``xi = lam ** (1 / power)`` (see :class:`PathSolver`)."""
        opts, p = self.opts, self.power
        xi, lam = lam0 ** (1.0 / p), lam0
        dxi_max = (1.0 - xi) / steps
        dxi = dxi_max
        cur = self._state()
        while lam < 1.0 - 1e-12:
            xi_new = min(1.0, xi + dxi)
            new = 1.0 if xi_new == 1.0 else xi_new ** p
            f_step = self._out_of_balance(cur, new)
            if not self.F_load:
                self.F_load = f_step / (new - lam)
            tol = max(opts.rtol * f_step, opts.atol * self.F_load)
            # predictor: linear extrapolation of the last two converged states
            r = (new - lam) / (lam - prev[1]) if lam > prev[1] else 0.0
            self.forms.u.x.array[:] = cur[0] + r * (cur[0] - prev[0][0])
            self.top.value = cur[1] + r * (cur[1] - prev[0][1])
            self._set_load(new)
            if self.target_x is not None:
                self.top_x.value = self._x(cur) + r * (self._x(cur) - self._x(prev[0]))
            self.forms.u_old.x.array[:] = cur[0]
            out, strategy, updates = self.solve_step(tol)
            if not out.converged:
                # a flat punch's first step is scale free: a smaller one is the same problem
                scale_free = not self.curved and lam == 0.0 and not self.steps
                self._restore(cur)
                dxi *= 0.5
                log.debug("%s: step to %.6g failed (%s)", self.label, new, strategy)
                if dxi < opts.min_step or scale_free:
                    why = ("the first load step of a flat punch is scale free, a smaller one "
                           "cannot help" if scale_free else
                           f"load increments down to {new - lam:.3g} (min_step {opts.min_step:.3g})")
                    raise NitscheConvergenceError(
                        f"{self.label}: no convergence at load factor {new:.6g} (last converged "
                        f"{lam:.6g}; {why}); strategy {strategy}, last residual "
                        f"{out.history[-1] if out.history else math.nan:.3e} (tolerance {tol:.3e})",
                        load_factor=new, converged_factor=lam, residual_history=out.history,
                        step_iterations=[s.iterations for s in self.steps], strategy=strategy)
                self.cuts += 1
                continue
            self.steps.append(StepRecord(new, out.iterations, strategy, updates, self.step,
                                         self._platen()))
            log.debug("%s: load %.6g converged in %d iterations (%s)", self.label, new,
                      out.iterations, strategy)
            prev, cur, lam, xi = (cur, lam), self._state(), new, xi_new
            if out.iterations <= opts.easy_iterations:
                dxi = min(2.0 * dxi, dxi_max)

    def run(self) -> None:
        """The whole load path. Under force control of a curved punch a displacement-
        controlled trial step first establishes the contact (at zero load a curved punch
        touches at one point and the platen has no stiffness), then the force is the load
        parameter; a flat punch is in contact from the start. The trial is one step, to a
        displacement well below the final one. With a ``traction`` the trial's traction is
        the fraction g of it that the trial's reaction is of the force (found by the secant
        method, :meth:`_proportional_trial`), so the whole path is proportional; the trial
        displacement then adds g times the driver motion that follows the traction's own
        motion of the interface (:meth:`_follower`: a compressive bypass moves the pin's hole
        onto it by far more than the trial displacement)."""
        self._press((self.forms.u.x.array * 0.0, 0.0), 0.0)

    def run_traction_first(self) -> None:
        """A two-step force-controlled path: the ``traction`` alone with the driver force-free
        (the pin's bypass first), then the force with the traction held. The first step
        moves the driver with the traction's own motion of the interface where the bodies
        touch (:meth:`_follower`), so they stay in touch without load; a reaction left where
        the traction closes the interface elsewhere (the hole's far side squeezing the pin)
        is then released to zero under force control. The second step is :meth:`run`'s from
        that state (a trial step first if the bodies only touch)."""
        zero = (self.forms.u.x.array * 0.0, 0.0)
        held = (self.traction, self.traction)
        self.segment = Segment(False, (0.0, 0.0), (self._follower(zero), self.u_x), (0.0, self.traction))
        self.march(0.0, (zero, 0.0), self.nominal)
        left = self._total(self.forms.exact.reaction)
        if abs(left) > self.TRIAL_RTOL * abs(self.force):
            self.segment = Segment(True, (left, 0.0), (0.0, self.u_x), held)
            self.march(0.0, (self._state(), 0.0), 1)
        self.step += 1
        self.F_load = 0.0
        self._press(self._state(), self.traction)

    def _press(self, base, t0: float) -> None:
        """The first step's load from the converged state ``base`` at zero force (see
        :meth:`run`), the traction from ``t0`` to ``traction``."""
        ends = (t0, self.traction)
        y0 = base[1]
        pressed = Segment(True, (0.0, 0.0), (self.force, self.u_x), ends) \
            if self.force is not None else None
        if self.force is None or not self.curved:
            self.segment = pressed or Segment(False, (y0, 0.0), (y0 - self.delta, self.u_x), ends)
            self.march(0.0, (base, 0.0), self.nominal)
            return
        first = len(self.steps)
        self._follow_motion = self._follower(base) if self.traction != t0 else 0.0
        for _ in range(8):
            lam0 = self._trial(base, first, t0, 0.0)
            if self.traction != t0 and 0.0 < lam0 < 1.0:
                lam0 = self._proportional_trial(base, first, t0, lam0)
            if 0.0 < lam0 < 1.0:
                break
            self.delta *= 0.25 if lam0 >= 1.0 else 4.0
        else:
            raise NitscheConvergenceError(
                f"{self.label}: no trial displacement gave a reaction between 0 and the target "
                f"{self.force:.6g}", load_factor=0.0, converged_factor=0.0)
        self.F_load /= lam0  # the out-of-balance force of the whole load, not of the trial's
        self.steps[first].load = lam0  # the trial step, as a fraction of the force
        self.segment = pressed
        self.march(lam0, (base, 0.0), self.nominal)

    def _trial(self, base, first: int, t0: float, g: float) -> float:
        """One displacement-controlled step from ``base`` (the sub-steps from ``first`` on
        dropped; a driven platen x held at its u_x there) by the trial displacement with the
        traction from ``t0`` by the fraction g of the rest; the reaction as a fraction of the
        force."""
        del self.steps[first:]
        self.F_load = 0.0
        y0 = base[1]
        self.segment = Segment(False, (y0, 0.0),
                               (y0 - self.delta + g * self._follow_motion, self._x(base)),
                               (t0, t0 + g * (self.traction - t0)))
        self._restore(base)
        self.march(0.0, (base, 0.0), 1)
        return self._total(self.forms.exact.reaction) / self.force

    #: the trial's traction fraction g meets its reaction fraction to this (relative)
    TRIAL_RTOL = 1e-9

    def _proportional_trial(self, base, first: int, t0: float, lam0: float) -> float:
        """The trial whose traction fraction g equals its reaction fraction ``lam(g)`` (the
        secant method on ``lam(g) - g`` from g = 0, whose ``lam0`` is given, and g = lam0);
        the state left is that trial's, its reaction fraction returned. Outside (0, 1) it
        stops at once (the caller changes the trial displacement)."""
        g0, h0 = 0.0, lam0
        g1 = lam0
        for _ in range(12):
            lam = self._trial(base, first, t0, g1)
            h1 = lam - g1
            if abs(h1) <= self.TRIAL_RTOL * abs(g1) or not 0.0 < lam < 1.0:
                return lam
            if h1 == h0:
                break
            g0, h0, g1 = g1, h1, g1 - h1 * (g1 - g0) / (h1 - h0)
        raise NitscheConvergenceError(
            f"{self.label}: no trial traction fraction met its reaction fraction (last g "
            f"{g1:.6g}, lam(g) - g = {h1:.3e})", load_factor=0.0, converged_factor=0.0)

    def _follower(self, zero) -> float:
        """:meth:`verification.model.Model.traction_follower` of the state under the whole
        ``traction`` with the driver at zero and the contact switched off (the initial gap
        raised by the model's size, far beyond any small-strain displacement), from the
        unloaded state ``zero``, which is restored after, as the gap and the step records."""
        recorded = len(self.steps)
        x = self.model.msh.geometry.x
        size = self.comm.allreduce(float(np.ptp(x[:, :2])) if len(x) else 0.0, op=MPI.MAX)
        g0 = self.forms.g0.x.array
        g0 += size
        try:
            self.segment = Segment(False, (0.0, 0.0), (0.0, self.u_x), (0.0, self.traction))
            self._restore(zero)
            self.march(0.0, (zero, 0.0), 1)
            return self.model.traction_follower(self.forms.u)
        finally:
            g0 -= size
            del self.steps[recorded:]
            self.F_load = 0.0
            self._restore(zero)

    def follow(self, force: bool, y: float, x: float) -> None:
        """The next load step of a history, from the current converged state: to the reaction
        ``y`` (``force``) or the platen u_y ``y``, and the platen u_x ``x`` (``force``: its
        reaction F_x; a driven platen x only), the distributed
        load (if any) kept; uniform sub-steps (the contact zone no longer starts from a
        point)."""
        start_y = self._total(self.forms.exact.reaction) if force else float(self.top.value)
        start_x = (0.0 if self.top_x is None else self._total(self.forms.reaction_x) if force
                   else float(self.top_x.value))
        kept = float(self.model.traction.value) if self.model.traction is not None else 0.0
        self.segment = Segment(force, (start_y, start_x), (y, x), (kept, kept))
        self.step += 1
        self.power = 1.0
        cur = self._state()
        self.march(0.0, (cur, 0.0), self.nominal)

    def statistics(self) -> dict:
        """Per converged step its Newton iterations, load factor, friction strategy and
        fixed-point updates; the step cuts and linear solves of the whole path."""
        steps = self.steps
        return {"newton_iterations": [s.iterations for s in steps],
                "load_factors": [s.load for s in steps],
                "friction_strategy": [s.strategy for s in steps],
                "fixed_point_updates": [s.fixed_point_updates for s in steps],
                "load_step": [s.step for s in steps],
                "step_cuts": self.cuts, "linear_solves": self.linear_solves}

    def install(self) -> None:
        """The zero-load state of an initial overlap (g0 < 0: an interference fit), from
        u = 0 in one step of the full g0: the platen held at zero displacement, or (force
        control) at zero reaction. The load path then starts from it."""
        zero = self.forms.u.x.array * 0.0
        self.segment = Segment(self.force is not None, (0.0, self.u_x), (0.0, self.u_x))
        self.march(0.0, ((zero, 0.0), 0.0), 1)
        self.F_load = 0.0   # the load path's own out-of-balance scale

    def solve(self, later=(), on_step=None, installed=None, traction_first: bool = False) -> float:
        """:meth:`run` (:meth:`run_traction_first` if ``traction_first``), then :meth:`follow`
        for each ``(force, y, x)`` of ``later``, calling ``on_step()`` after every load step
        (collective); then :meth:`destroy` (also on failure). With ``installed``,
        :meth:`install` first and ``installed()`` on the installed state (collective). The
        wall time of the run (s)."""
        t0 = time.perf_counter()
        try:
            if installed is not None:
                self.install()
                installed()
            self.run_traction_first() if traction_first else self.run()
            on_step = on_step or (lambda: None)
            on_step()
            for target in later:
                self.follow(*target)
                on_step()
        finally:
            self.destroy()
        return time.perf_counter() - t0

    def destroy(self) -> None:
        for o in (self.x0, self.d, *self.z):
            o.destroy()
        self.exact.destroy()
        if self.fixed is not None:
            self.fixed.destroy()
