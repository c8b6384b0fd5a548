""":func:`solve_open_hole`: a :class:`hybrid.OpenHoleCase` by displacement elements in dolfinx.

The plate (``case.plate``: a Material, or a Laminate's smeared plate) on verification's own
polar triangle mesh (:mod:`verification.scenes.open_hole_meshing`), Lagrange P1 or P2 plane
elasticity with the plate's stiffness, the bypass a uniform traction ``(+-bypass, 0)`` on the
ends ``x = +-length / 2``. Supports as hybrid's: the quarter model (a plate symmetric about
both axes) ``u_x = 0`` on x = 0 and ``u_y = 0`` on y = 0; the full plate held at the vertices
``(-length / 2, 0)`` (u_x, u_y) and ``(length / 2, 0)`` (u_y) (the load is self-equilibrated:
no reaction). No contact: one linear solve (PETSc LU, MUMPS). Collective over ``comm``; the
result is the same on every rank.
"""
from __future__ import annotations

import time

import numpy as np
import ufl
from mpi4py import MPI
from dolfinx import fem
from dolfinx import mesh as dmesh

import hybrid
from hybrid import HoleEdge, HoleModel, OpenHoleCase
from hybrid.output import options_key
from hybrid.validate import integer

from .. import _compat as C
from .._logging import quiet_jit
from ..forms import Variant, voigt_strain, voigt_stress
from ..model import Model, boundary_markers
from ..nonlinear import Equations
from ..readoff import facet_midpoint_stress, stress_field
from ..support import check_supported
from .open_hole_meshing import build_open_hole_grid
from .open_hole_result import OpenHoleVerificationResult, parabola_peak

__all__ = ["OpenHoleModel", "solve_open_hole", "open_hole_options_key"]

#: facet tags of the ends x = +-length / 2 and the quarter's symmetry lines x = 0, y = 0
RIGHT, LEFT, SYMMETRY_X, SYMMETRY_Y = 1, 2, 3, 4
#: the described boundaries (:func:`hybrid.describe`) these tags mark
_TAGS = {"right edge": RIGHT, "left edge": LEFT, "symmetry x = 0": SYMMETRY_X,
         "symmetry y = 0": SYMMETRY_Y}


class OpenHoleModel(Model):
    """Mesh, tags, space and supports of an open-hole case: one body (every cell is the
    plate, tagged BLOCK, so :func:`verification.readoff.stress_field` reads it), the
    displacement space ``V`` of ``degree``, the Dirichlet conditions ``bcs``."""

    def __init__(self, case: OpenHoleCase, level: int, degree: int, comm):
        self.case, self.comm, self.full = case, comm, case.full_model
        t0 = time.perf_counter()
        grid = build_open_hole_grid(case.radius, case.width, case.length, self.full, level)
        self.grid = grid
        tol = 1e-10 * max(case.length, case.width)
        self.description = desc = hybrid.describe(case)
        self.boundary_tags = {name: tag for name, tag in _TAGS.items()
                              if name in {b.name for b in desc.boundaries}}
        self._mesh(grid.cells, grid.nodes, False, lambda x: np.full(x.shape[1], True),
                   boundary_markers(desc, {t: n for n, t in self.boundary_tags.items()}, tol))
        self.t_mesh = time.perf_counter() - t0
        msh = self.msh
        self.degree = degree
        self.V = C.vector_space(msh, degree, 2)
        zero = C.ScalarType(0.0)
        V = self.V
        self.bcs = []
        for s in desc.supports:            # the plate is one body: u = (u_x, u_y)
            if s.site.point is None:
                dim, entities = 1, self.facets[self.boundary_tags[s.site.part]]
            else:
                p = s.site.point
                dim, entities = 0, dmesh.locate_entities(
                    msh, 0, lambda x: (np.abs(x[0] - p[0]) <= tol) & (np.abs(x[1] - p[1]) <= tol))
            self.bcs += [fem.dirichletbc(zero, fem.locate_dofs_topological(V.sub(c), dim, entities),
                                         V.sub(c)) for c in map(int, s.kind.axes)]
        self.D = fem.Constant(msh, np.asarray(case.plate.stiffness, dtype=C.ScalarType))

    def count_dofs(self) -> int:
        imap = self.V.dofmap.index_map
        return int(imap.size_global * self.V.dofmap.index_map_bs)


def solve_open_hole(case: OpenHoleCase, degree: int = 2, level: int = 1, *,
                    comm=None) -> OpenHoleVerificationResult:
    """Solve ``case`` with Lagrange elements of ``degree`` (1 or 2) on the mesh ``level``
    (0 .. 6: ``16 * 2**level`` hole facets per quarter; independent of ``case.mesh``).
    A case of another class is refused (ValueError naming it), unsupported ones raise
    :class:`~verification.UnsupportedCase`, both at once."""
    if type(case) is not OpenHoleCase:
        raise ValueError(f"solve_open_hole solves a hybrid.OpenHoleCase, got a "
                         f"{type(case).__name__}")
    check_supported(case)
    degree = integer("degree", degree, 1, 2)
    level = integer("mesh level", level, 0, 6)
    with quiet_jit():
        return _solve(case, degree, level, MPI.COMM_WORLD if comm is None else comm)


def open_hole_options_key(degree: int, level: int) -> str:
    """``meta.options_key`` of an open-hole solve: degree and level are all its options."""
    return options_key({"degree": degree, "level": level})


def _solve(case: OpenHoleCase, degree: int, level: int, comm) -> OpenHoleVerificationResult:
    t_start = time.perf_counter()
    model = OpenHoleModel(case, level, degree, comm)
    t_setup0 = time.perf_counter()
    V = model.V
    u, v = fem.Function(V, name="displacement"), ufl.TestFunction(V)
    # the described tractions: the bypass channel's amplitude along each edge's direction
    (step,) = model.description.path
    work = model.traction_work(v, lambda channel: C.ScalarType(step.target(channel)))
    F = ufl.inner(voigt_stress(u, model.D), voigt_strain(v)) * ufl.dx - work
    eq = Equations(comm, Variant(fem.form(F), fem.form(ufl.derivative(F, u)), None, None),
                   model.bcs, {})
    t_setup = time.perf_counter() - t_setup0
    t0 = time.perf_counter()
    eq.factor()
    x = C.petsc_vec(u)
    du = x.duplicate()
    if not eq.solve(eq.residual(x), du):
        raise RuntimeError(f"open hole {case.name or case.key()}: the LU solve failed "
                           f"(KSP reason {eq.ksp.getConvergedReason()})")
    x.axpy(-1.0, du)
    u.x.scatter_forward()
    du.destroy()
    eq.destroy()
    t_solve = time.perf_counter() - t0

    t_post0 = time.perf_counter()
    sigma, stress_at = stress_field(model, voigt_stress(u, model.D), degree)
    th, polar = facet_midpoint_stress(stress_at, model.grid.hole_facets())
    polar = polar / case.bypass
    theta = np.degrees(np.mod(th, 2.0 * np.pi))
    hole = HoleEdge(theta, polar[:, 0], polar[:, 2], polar[:, 1])
    kt, kt_theta = parabola_peak(theta, hole.sigma_tt, model.full)
    R, W = case.radius, case.width
    stats = {"dofs": model.count_dofs(), "cells": int(model.num_cells_global),
             "h_min": model.grid.h_min, "hole_facets": int(len(theta)), "mpi_size": comm.size,
             "time_mesh": model.t_mesh, "time_setup": t_setup, "time_solve": t_solve,
             "time_post": time.perf_counter() - t_post0,
             "time_total": time.perf_counter() - t_start}
    options = {"degree": degree, "level": level,
               "model": (HoleModel.FULL if model.full else HoleModel.QUARTER).value,
               "dolfinx": ".".join(map(str, C.DOLFINX_VERSION)),
               "options_key": open_hole_options_key(degree, level)}
    return OpenHoleVerificationResult(
        case=case, hole=hole, kt=kt, kt_theta=kt_theta, kt_net=kt * (W - 2 * R) / W,
        stats=stats, options=options, _stress_at=stress_at,
        channels={name: {"p": step.target(name)} for name in model.description.channel_names},
        _fields={"model": model, "sigma": sigma, "u": u})
