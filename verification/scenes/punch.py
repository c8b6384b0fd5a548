""":func:`solve_punch`: a :class:`hybrid.PunchCase` through the Nitsche contact model.

The pieces: :mod:`verification.support` (what can be solved, refused before any work),
:mod:`verification.model` (mesh, spaces, materials, supports), :mod:`verification.forms`
(the Nitsche forms), :mod:`verification.nonlinear` (Newton, friction strategies, load
steps); this module runs them, one :class:`hybrid.LoadStep` of the case's history after
the other, and turns the fields into a :class:`~verification.VerificationResult` with the
state at the end of every load step. Collective over ``comm`` (default COMM_WORLD); the
result is the same on every rank.
"""
from __future__ import annotations

import time
from dataclasses import fields, replace

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc
from dolfinx import fem

import hybrid
from hybrid import Control, Load, PairState, ProfileKind, PunchCase, SurfaceDistribution
from hybrid.output import options_key
from hybrid.validate import real

from .. import _compat as C
from .._logging import quiet_jit
from ..errors import UnsupportedCase
from ..forms import Law, NitscheForms, contact_law
from ..model import Model, boundary_markers
from ..nonlinear import PathSolver
from ..options import NitscheOptions, split_changes
from ..readoff import stress_field
from ..support import check_supported
from ..tags import INTERFACE, SYMMETRY
from .punch_meshing import (BLOCK_FREE, BOTTOM, FAR_SIDE, PUNCH_SIDE, TOP, MeshParams,
                            build_grid)
from .punch_result import HistoryStep, VerificationResult

__all__ = ["PunchModel", "solve_punch", "write_xdmf", "resolve_options", "punch_options_key"]

class PunchModel(Model):
    """The punch case's :class:`~verification.model.Model`: its two-body grid
    (:mod:`~verification.scenes.punch_meshing`; punch and block share ``y = 0, |x| <= w``),
    n = e_y, t = e_x, the profile's gap g0 and the supports: block bottom clamped, block far
    side(s) on rollers (u_x = 0), punch top a rigid platen (u_y prescribed, u_x free). Half
    model: u_x = 0 on x = 0 in both bodies. Full model (off-axis plies): no symmetry line; the
    punch top's node on x = 0 is held in x, which removes the punch's rigid sliding. A history
    with a tangential load (full model) drives the platen in x instead: the whole top's u_x is
    prescribed (``top_x``), as in hybrid. ``width``: the loaded width of the punch face in the
    model (w half, 2 w full); ``top``: the platen's u_y (negative pressing down)."""

    def __init__(self, case: PunchCase, params: MeshParams, degree: int, comm,
                 mixed: bool = False):
        g = case.geometry
        self.case = case
        self.full = case.full_model
        self.w = g.half_width
        self.width = self.w * (2.0 if self.full else 1.0)
        self.comm = comm
        t0 = time.perf_counter()
        grid = build_grid(g.half_width, g.punch_height, g.block_width, g.block_depth, params,
                          full=self.full)
        self.grid = grid
        tol = 1e-10 * max(g.block_width, g.block_depth, g.punch_height)
        self.description = desc = hybrid.describe(case)
        self.boundary_tags = {name: tag for tag, name in _TAGS.items()
                              if tag != SYMMETRY or not self.full}
        markers = boundary_markers(desc, {t: n for n, t in self.boundary_tags.items()}, tol)
        self._mesh(grid.cells, grid.nodes, grid.quad, lambda x: x[1] <= tol, markers)
        msh = self.msh
        if case.tangential:
            self.top_x = fem.Constant(msh, C.ScalarType(0.0))
        self.t_mesh = time.perf_counter() - t0

        self.normal = ufl.as_vector((0.0, 1.0))
        self.tangent = ufl.as_vector((1.0, 0.0))
        # cell height normal to the interface (y-extent), the h of the Nitsche parameter
        ys = msh.geometry.x[:, 1][C.geometry_dofmap(msh)]
        self._discretize(degree, case.punch, case.block, ys.max(axis=1) - ys.min(axis=1),
                         mixed=mixed)

    def initial_gap(self, x: np.ndarray) -> np.ndarray:
        """The initial normal gap g0 at points x (3, n) of the interface: the punch profile's."""
        return self.case.profile.gap(np.minimum(np.abs(x[0]), self.w), self.w)

    def _driver_dofs(self) -> np.ndarray:
        """The dofs the driver's displacement ``top`` prescribes: the punch top's u_y."""
        return self._facet_dofs(TOP, 1)

    def _driver_x_dofs(self) -> np.ndarray:
        """The punch top's u_x dofs (the driven platen x)."""
        return self._facet_dofs(TOP, 0)

    def _supports(self, top_value) -> list:
        """Dirichlet conditions: pinned unused dofs, the driven platen ``u_x = top_x`` where it
        is driven, the described supports (:meth:`Model.described_supports`: the block's
        bottom and far sides, the symmetry line of the half model or the punch top's anchor
        node of the full one), platen ``u_y = top_value``."""
        zero = C.ScalarType(0.0)
        bcs = [fem.dirichletbc(zero, self.unused[c], self.sub(c)) for c in range(self.components)]
        if self.top_x is not None:
            bcs.append(fem.dirichletbc(self.top_x, self.top_x_dofs, self.sub(0)))
        bcs += self.described_supports(self.description, self.boundary_tags)
        bcs.append(fem.dirichletbc(top_value, self.top_dofs, self.sub(1)))
        return bcs


_MESH_FIELDS = tuple(f.name for f in fields(MeshParams))
#: the facet tags of the described boundaries (:func:`hybrid.describe`; SYMMETRY on the half
#: model only)
_TAGS = {INTERFACE: "block face", TOP: "punch top", BOTTOM: "block bottom", FAR_SIDE: "block side",
         BLOCK_FREE: "block free surface", PUNCH_SIDE: "punch side", SYMMETRY: "symmetry line"}


def resolve_options(options: NitscheOptions | dict | None, mesh: MeshParams | dict | None,
                    changes: dict) -> tuple[NitscheOptions, MeshParams]:
    """The options and mesh of a solve: ``options`` / ``mesh`` (dataclasses or dicts of their
    fields; the default mesh is level 1) updated by keyword ``changes`` naming fields of
    either; unknown keys raise ``ValueError``."""
    opt_changes, mesh_changes = split_changes(changes, _MESH_FIELDS)
    if isinstance(options, dict):
        options = NitscheOptions.from_dict(options)
    opts = (options or NitscheOptions()).with_(**opt_changes)
    if isinstance(mesh, dict):
        bad = sorted(set(mesh) - set(_MESH_FIELDS))
        if bad:
            raise ValueError(f"unknown mesh keys {bad}; known: {sorted(_MESH_FIELDS)}")
        mesh_changes = {**mesh, **mesh_changes}
        mesh = None
    return opts, replace(mesh or MeshParams(level=1), **mesh_changes)


def solve_punch(case: PunchCase, options: NitscheOptions | dict | None = None,
                mesh: MeshParams | dict | None = None, *, delta: float | None = None,
                comm=None, **changes) -> VerificationResult:
    """Solve ``case`` with dolfinx (Nitsche contact; see :mod:`verification.forms`).

    ``options``: :class:`~verification.NitscheOptions` (or a dict of its fields); ``mesh``:
    :class:`~verification.MeshParams` (or a dict; default level 1); keyword ``changes``
    replace fields of either, e.g. ``solve_punch(case, degree=2, level=1, gamma0=10)``.
    ``delta``: overrides the case's platen displacement (downward positive; negative lifts
    the punch; a displacement-controlled :class:`hybrid.Load` only). A load history (a
    tuple of :class:`hybrid.LoadStep`) is followed step by step (see
    :func:`~verification.check_supported` for what it may hold); ``result.steps`` has the
    state at the end of each. Unsupported cases raise
    :class:`~verification.UnsupportedCase` at once (:func:`~verification.check_supported`);
    a load path that does not converge raises :class:`~verification.NitscheConvergenceError`.
    """
    check_supported(case)
    opts, params = resolve_options(options, mesh, changes)
    if opts.mixed:
        aniso = [f"the mixed formulation with an anisotropic {name}"
                 for name, m in (("punch", case.punch), ("block", case.block)) if not m.isotropic_]
        if aniso:
            raise UnsupportedCase(aniso, what=f"case {case.name or case.key()}")
    if delta is not None:
        delta = real("delta", delta)
        if delta == 0.0:
            raise ValueError("delta must be nonzero")
        if type(case.load) is not Load:
            raise ValueError("delta overrides a single Load's displacement; the case has a load "
                             "history")
        if case.load.control is Control.FORCE:
            raise ValueError("delta overrides a displacement-controlled load; the case is force "
                             "controlled")
    with quiet_jit():
        res = _solve(case, opts, params, delta, MPI.COMM_WORLD if comm is None else comm)
    res.options["options_key"] = punch_options_key(opts, params, delta)
    return res


def punch_options_key(opts: NitscheOptions, params: MeshParams, delta: float | None) -> str:
    """``meta.options_key`` of a punch solve (:func:`hybrid.output.options_key`): every
    option that changes the answer besides the case: ``opts``, the mesh ``params`` and the
    ``delta`` override (None: the case's load)."""
    return options_key({**opts.to_dict(), "mesh": {f: getattr(params, f) for f in _MESH_FIELDS},
                        "delta": delta})


def _solve(case: PunchCase, opts: NitscheOptions, params: MeshParams, delta, comm):
    t_start = time.perf_counter()
    (itf,) = hybrid.describe(case).interfaces
    law = contact_law(itf.friction.coefficient,
                      case.profile.kind is ProfileKind.FLAT and not opts.stick)
    first, *later = case.history
    bordered = any(st.control is Control.FORCE for st in case.history)
    model = PunchModel(case, params, opts.degree, comm, mixed=opts.mixed)
    t_setup0 = time.perf_counter()
    forms = NitscheForms(model, opts, law, bordered)
    width = model.width

    def reaction(st) -> float:
        return -st.normal * width

    def platen_x(st) -> float:
        """The step's platen u_x, or under force control its F_x (hybrid's ``platen_x``)."""
        return st.tangential * (width if st.control is Control.FORCE else 1.0)

    if first.control is Control.FORCE:
        # a trial displacement below the one that carries the load (the stiffness of either
        # body alone exceeds the series stiffness); the path solver adjusts it if not
        target = reaction(first)
        delta = first.normal * model.w / (model.Eb + model.Ep)
    else:
        target = None
        delta = first.normal if delta is None else delta
    label = f"verification {case.name or case.key()}"
    path = PathSolver(model, forms, opts, case.profile.kind is not ProfileKind.FLAT, delta,
                      target, label, u_x=platen_x(first), bordered=bordered)
    interface = InterfaceSampler(model, forms)
    steps = []

    def record() -> None:
        steps.append(interface.step(path))

    later = [(st.control is Control.FORCE,
              reaction(st) if st.control is Control.FORCE else -st.normal, platen_x(st))
             for st in later]
    t_setup = time.perf_counter() - t_setup0
    try:
        t_solve = path.solve(later, record)
    finally:
        interface.destroy()
    return _result(model, forms, path, opts, params, {
        "time_mesh": model.t_mesh, "time_setup": t_setup, "time_solve": t_solve}, t_start,
        tuple(steps))


class InterfaceSampler:
    """The interface's state per facet, from one compiled form: the integrals over each
    interface facet of 1, x, the multipliers and the zone indicators, tested with a DG0
    function on the facet's block cell (each block cell touches the interface along at most
    one facet), gathered over the ranks and ordered by x."""

    def __init__(self, model: Model, forms: NitscheForms):
        self.model, self.forms = model, forms
        msh = model.msh
        zero = fem.Constant(msh, C.ScalarType(0.0))
        zones = forms.zones
        contact = zones["contact"]
        slip = contact if forms.law is Law.FRICTIONLESS else zones["slip"]
        values = ufl.as_vector([zero + 1.0, ufl.SpatialCoordinate(msh)("+")[0], forms.lam_n,
                                zero if forms.lam_t is None else forms.lam_t, contact,
                                zero if slip is None else slip])
        self._n = len(values)
        Q = C.dg_vector_space(msh, 0, self._n)
        v = ufl.TestFunction(Q)
        self._form = fem.form(ufl.inner(values, model.block_side(v)) * forms.dS_contact)
        self._b = C.create_vector(self._form)
        self._cells = C.dofmap_array(Q)[:model.n_owned_cells, 0]

    def _table(self) -> np.ndarray:
        """Rows (length, x, t_n, t_t, contact, slip) per facet, the last five facet means."""
        b = self._b
        with b.localForm() as bl:
            bl.set(0.0)
        C.assemble_vector(b, self._form)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        rows = b.array_r.reshape(-1, self._n)[self._cells]
        rows = rows[rows[:, 0] > 0.0]
        rows[:, 1:] /= rows[:, :1]
        table = np.vstack(self.model.comm.allgather(rows))
        return table[np.argsort(table[:, 1])]

    def step(self, path: PathSolver) -> HistoryStep:
        """The state now, at the end of load step ``path.step`` (collective)."""
        t = self._table()
        states = np.where(t[:, 4] < 0.5, PairState.OPEN,
                          np.where(t[:, 5] > 0.5, PairState.SLIP, PairState.STICK))
        ux, uy, Fx, Fy = path.steps[-1].platen
        iterations = [s.iterations for s in path.steps if s.step == path.step]
        slip = np.where(states == PairState.SLIP, np.sign(t[:, 3]), 0.0)
        return HistoryStep(x=t[:, 1] / self.model.w, t_n=t[:, 2], t_t=t[:, 3],
                           pair_states=states, slip_direction=slip, platen_u=(ux, uy),
                           platen_force=(Fx, Fy),
                           newton_iterations=iterations)

    def destroy(self) -> None:
        self._b.destroy()


def _result(model: Model, forms: NitscheForms, path: PathSolver, opts: NitscheOptions,
            params: MeshParams, times: dict, t_start: float,
            steps: tuple) -> VerificationResult:
    """The converged fields as a :class:`VerificationResult` (forces, zones, surface
    stresses, statistics)."""
    t_post0 = time.perf_counter()
    comm, law, width = model.comm, forms.law, model.width

    def total(form) -> float:
        return comm.allreduce(float(fem.assemble_scalar(form)), op=MPI.SUM)

    reaction = total(forms.exact.reaction)
    contact_force = total(forms.contact_force)
    tangential_force = total(forms.tangential_force)
    contact_fraction = total(forms.contact_length) / width
    if law is Law.FRICTIONLESS:
        slip_fraction = stick_fraction = float("nan")
    else:
        stick_fraction = total(forms.stick_length) / width
        slip_fraction = total(forms.slip_length) / width if forms.slip_length is not None else 0.0

    sigma, stress_at = stress_field(model, forms.stress, opts.degree)

    xs = model.grid.x_surface
    if opts.degree == 2:
        xs = np.sort(np.concatenate([xs, 0.5 * (xs[1:] + xs[:-1])]))
    s_surf = stress_at(np.column_stack([xs, np.zeros_like(xs)]))
    sigma_av = reaction / width
    # no load transmitted (e.g. the punch lifted off): the normalized stresses are undefined
    scale = max(model.Eb, model.Ep) * abs(path.delta) * width
    inv = 1.0 / sigma_av if abs(reaction) > 1e-12 * scale else float("nan")
    w = model.w
    surface = SurfaceDistribution(x=xs / w, sigma_y=s_surf[:, 1] * inv,
                                  sigma_x=s_surf[:, 0] * inv, tau_xy=s_surf[:, 2] * inv)
    t_post = time.perf_counter() - t_post0

    ndofs, free = model.count_free_dofs()
    stats = {
        "dofs": ndofs,
        "free_dofs": free,
        "cells": int(model.num_cells_global),
        "h_min": model.grid.h_min,
        "nitsche_modulus": {"block": model.Eb, "punch": model.Ep},
        "surface_points": int(len(xs)),
        **path.statistics(),
        "platen_displacement": -float(model.top.value),
        "mpi_size": comm.size,
        **times,
        "time_post": t_post,
        "time_total": time.perf_counter() - t_start,
    }
    options = {**opts.to_dict(), "mesh": {f: getattr(params, f) for f in _MESH_FIELDS},
               "law": law.value, "model": "full" if model.full else "half",
               "steps_nominal": path.nominal, "quadrature_degree": opts.interface_quadrature_degree,
               "dolfinx": ".".join(map(str, C.DOLFINX_VERSION))}
    res = VerificationResult(case=model.case, surface=surface, sigma_av=sigma_av,
                             reaction=reaction,
                             contact_force=contact_force, tangential_force=tangential_force,
                             contact_fraction=contact_fraction, slip_fraction=slip_fraction,
                             stick_fraction=stick_fraction, stats=stats, options=options,
                             steps=steps,
                             load_path=np.array([(0.0,) * 4] + [s.platen for s in path.steps]),
                             path_step=np.array([0] + [s.step for s in path.steps]),
                             _stress_at=stress_at)
    # keep the fields alive for stress_at / output
    res._fields = {"model": model, "forms": forms, "sigma": sigma}
    return res



def write_xdmf(result: VerificationResult, path: str) -> None:
    """Mesh, body tags, displacement (each cell's own body field, degree-1 interpolant) and
    the cell-average stress [sigma_x, sigma_y, tau_xy] to an XDMF file (collective)."""
    fields = getattr(result, "_fields", None)
    if not fields:
        raise RuntimeError("this result holds no finite element fields")
    model, forms, sigma = fields["model"], fields["forms"], fields["sigma"]
    with quiet_jit():
        V1 = C.vector_space(model.msh, 1, 2)
        disp = fem.Function(V1, name="displacement")
        disp.interpolate(C.expression(forms.displacement, V1))
        S0 = C.dg_vector_space(model.msh, 0, 3)
        s0 = fem.Function(S0, name="stress")
        s0.interpolate(C.expression(sigma, S0))
        C.write_xdmf(model.comm, path, model.msh, model.cell_tags, [disp, s0])
