""":func:`solve_two_pin`: a :class:`hybrid.TwoPinCase` (two pinned holes behind one rigid link)
through the Nitsche model.

The model (:class:`TwoPinModel`): verification's own triangle mesh
(:mod:`verification.scenes.two_pin_meshing`; both pins of radius R fill their holes and share the
hole circles with the plate), the two-body field ``(u_pins, u_plate)`` of
:class:`verification.model.Model` (both pins are the "punch" body, the plate the "block"), and
two contact interfaces (the hole circles, facet tags INTERFACE and INTERFACE_2, one Nitsche
measure) with the radial normal about each hole's centre ``n = -e_r`` and ``t = e_theta``.
Each interface has its own Coulomb coefficient: a DG0 field equal to ``mu_k`` on every cell
nearer hole k (both sides of its facets), so the one Coulomb law of
:mod:`verification.forms` is frictionless where ``mu_k = 0``.

The clearances enter as the initial gap: pin k (radius ``R - c_k``) sits ``min(c)`` along +x
from its hole's centre (hybrid's reference state: the pin of the smallest clearance touches at
theta = 0), so along the hole's ray at theta its gap is ``R - min(c) cos(theta) -
sqrt((R - c_k)^2 - min(c)^2 sin(theta)^2)``, ``c_k - min(c)`` (the take-up) at theta = 0
(:meth:`TwoPinModel.initial_gap`).

Supports, as hybrid's half model: ``u_y = 0`` on y = 0 (all bodies), the reacted edge x =
-length on rollers, and the rigid link: both pins' cores (the cells within the core squares of
half-size ``core R``) have ``u_y = 0`` and one common ``u_x``, the driver. Force control makes
that u_x one more unknown (bordered, :class:`verification.nonlinear.PathSolver`), with the
cores' reaction on the half model equal to ``P / 2 = 2 R sigma_m`` (sigma_m = P / (4 R), the
case's load); displacement control prescribes it. With any clearance the contact grows with
the load (steps uniform in sqrt(load), a displacement-controlled trial step first).

Only a single :class:`hybrid.Load` on the half model is modelled
(:func:`verification.check_supported`).
"""
from __future__ import annotations

import math
import time

import numpy as np
import ufl
from mpi4py import MPI
from dolfinx import fem
from dolfinx import mesh as dmesh

import hybrid
from hybrid import Control, TwoPinCase
from hybrid.description import SupportKind
from hybrid.output import options_key
from hybrid.validate import integer

from .. import _compat as C
from .._logging import quiet_jit
from ..errors import UnsupportedCase
from ..forms import NitscheForms, contact_law
from ..model import Model, boundary_markers
from ..nonlinear import PathSolver
from ..options import NitscheOptions
from ..readoff import facet_midpoint_stress, facet_zones, stress_field
from ..support import check_supported
from ..tags import FREE, INTERFACE, INTERFACE_2, REACTED, SYMMETRY
from .two_pin_meshing import build_two_pin_grid
from .two_pin_result import TwoPinHole, TwoPinVerificationResult

__all__ = ["TwoPinModel", "solve_two_pin", "two_pin_options_key"]

#: angles at which the Nitsche moduli are maximized (the holes' normals)
_NORMAL_SAMPLES = 181


class TwoPinModel(Model):
    """Mesh, tags, spaces, materials, friction field and supports of a two-pin case on the
    half model. ``grid``: the :class:`~verification.hole_meshing.PinnedPlateGrid`;
    ``core_cells``: the local cells of both rigid cores; ``top``: the link's u_x (a Constant,
    > 0 pushing), the driver."""

    interface_tags = (INTERFACE, INTERFACE_2)

    def __init__(self, case: TwoPinCase, level: int, degree: int, comm):
        self.case = case
        self.full = False
        self.comm = comm
        t0 = time.perf_counter()
        grid = build_two_pin_grid(case, level)
        self.grid = grid
        R, p = case.radius, case.pitch
        x0, x1 = -case.length, p + case.edge_distance
        tol = 1e-10 * (x1 - x0)
        a = grid.core + tol

        def about(k, x):
            return x[0] - grid.centres[k, 0], x[1]

        def in_core(x):
            return np.any([(np.abs(about(k, x)[0]) <= a) & (np.abs(x[1]) <= a) for k in (0, 1)],
                          axis=0)

        def in_plate(x):
            return np.all([np.hypot(*about(k, x)) >= R - tol for k in (0, 1)], axis=0)

        # the described boundaries; the pins fill their holes here (their clearances are the
        # gap g0), so the symmetry line is all of y = 0
        self.description = desc = hybrid.describe(case)
        self.boundary_tags = {"hole_1": INTERFACE, "hole_2": INTERFACE_2, "reacted edge": REACTED,
                              "free edge": FREE}
        markers = boundary_markers(desc, {t: n for n, t in self.boundary_tags.items()}, tol)
        markers[SYMMETRY] = lambda x: np.abs(x[1]) <= tol
        self._mesh(grid.cells, grid.nodes, False, in_plate, markers)
        msh = self.msh
        self.core_cells = dmesh.locate_entities(msh, 2, in_core)
        self.t_mesh = time.perf_counter() - t0

        x = ufl.SpatialCoordinate(msh)
        second = ufl.gt(x[0], 0.5 * p)
        rel = ufl.as_vector((x[0] - ufl.conditional(second, p, 0.0), x[1]))
        e_r = rel / ufl.sqrt(ufl.dot(rel, rel))
        self.normal = -e_r
        self.tangent = ufl.as_vector((-e_r[1], e_r[0]))
        xy = msh.geometry.x[:, :2][C.geometry_dofmap(msh)]
        r = np.min([np.hypot(xy[..., 0] - c[0], xy[..., 1]) for c in grid.centres], axis=0)
        th = np.linspace(0.0, np.pi, _NORMAL_SAMPLES)
        self._discretize(degree, case.pin, case.plate, r.max(axis=1) - r.min(axis=1),
                         np.column_stack([np.cos(th), np.sin(th)]))
        Q0 = C.scalar_space(msh, "DG", 0)
        self._mu = fem.Function(Q0, name="friction")
        mid = xy.mean(axis=1)[:, 0]
        mu1, mu2 = (0.0 if math.isinf(m) else m
                    for m in (itf.friction.coefficient for itf in desc.interfaces))
        self._mu.x.array[C.dofmap_array(Q0)[:, 0]] = np.where(mid > 0.5 * p, mu2, mu1)
        self._mu.x.scatter_forward()

    def friction_coefficient(self):
        """mu_k on hole k's facets (both sides carry it; see the module docstring)."""
        return self._mu("+")

    def initial_gap(self, x: np.ndarray) -> np.ndarray:
        """g0 at interface points x (3, n): each pin's gap along its hole's ray (length)."""
        case = self.case
        R, c = case.radius, case.clearance
        d = min(c)
        k = (x[0] > 0.5 * case.pitch).astype(int)
        th = np.arctan2(x[1], x[0] - self.grid.centres[k, 0])
        rk = R - np.asarray(c)[k]
        return R - d * np.cos(th) - np.sqrt(rk ** 2 - (d * np.sin(th)) ** 2)

    def _driver_dofs(self) -> np.ndarray:
        return self._core_dofs(0)

    def _supports(self, top_value) -> list:
        (reacted,) = [s for s in self.description.supports if s.site.part == "reacted edge"]
        return self._rigid_core_supports(top_value, clamped=reacted.kind is SupportKind.FIXED)


def solve_two_pin(case: TwoPinCase, options: NitscheOptions | dict | None = None, *,
                  level: int = 0, comm=None, **changes) -> TwoPinVerificationResult:
    """Solve the two-pin case ``case`` with dolfinx (Nitsche contact; see the module docstring).

    ``options``: :class:`~verification.NitscheOptions` (or a dict of its fields), updated by
    keyword ``changes``; ``level``: the mesh level of :mod:`verification.scenes.two_pin_meshing`
    (0 .. 4), independent of ``case.mesh``. Unsupported cases raise
    :class:`~verification.UnsupportedCase` at once; a load path that does not converge,
    :class:`~verification.NitscheConvergenceError`. Collective over ``comm`` (default
    COMM_WORLD).
    """
    check_supported(case)
    if isinstance(options, dict):
        options = NitscheOptions.from_dict(options)
    opts = (options or NitscheOptions()).with_(**changes)
    if opts.mixed:
        raise UnsupportedCase(["the mixed formulation on the two-pin scene"],
                              what=f"case {case.name or case.key()}")
    level = integer("mesh level", level, 0, 4)
    with quiet_jit():
        res = _solve(case, opts, level, MPI.COMM_WORLD if comm is None else comm)
    res.options["options_key"] = two_pin_options_key(opts, level)
    return res


def two_pin_options_key(opts: NitscheOptions, level: int) -> str:
    """``meta.options_key`` of a two-pin solve: ``opts`` and the mesh ``level``."""
    return options_key({**opts.to_dict(), "level": level})


def _solve(case: TwoPinCase, opts: NitscheOptions, level: int, comm) -> TwoPinVerificationResult:
    t_start = time.perf_counter()
    law = contact_law(max(i.friction.coefficient for i in hybrid.describe(case).interfaces), False)
    load = case.history[0]             # one Load (support.py)
    force_control = load.control is Control.FORCE
    model = TwoPinModel(case, level, opts.degree, comm)
    t_setup0 = time.perf_counter()
    forms = NitscheForms(model, opts, law, force_control)
    R = case.radius
    if force_control:
        target = 2.0 * R * load.normal     # P / 2 on the half model
        trial = target / (model.Eb + model.Ep)
    else:
        target, trial = None, load.normal
    path = PathSolver(model, forms, opts, max(case.clearance) > 0.0, -trial, target,
                      f"verification two-pin {case.name or case.key()}")
    t_setup = time.perf_counter() - t_setup0
    t_solve = path.solve()
    return _result(model, forms, path, opts, level, {
        "time_mesh": model.t_mesh, "time_setup": t_setup, "time_solve": t_solve}, t_start)


def _contact_arc(facets: dict) -> tuple[float, float]:
    """(first facet in contact, + the contact set's angular measure) degrees; NaN if none."""
    span = facets["theta_hi"] - facets["theta_lo"]
    on = np.flatnonzero(facets["contact"] > 0.0)
    if not len(on):
        return (math.nan, math.nan)
    lo = float(facets["theta_lo"][on[0]])
    return (lo, lo + float(np.sum(facets["contact"] * span)))


def _result(model: TwoPinModel, forms: NitscheForms, path: PathSolver, opts: NitscheOptions,
            level: int, times: dict, t_start: float) -> TwoPinVerificationResult:
    t_post0 = time.perf_counter()
    comm, case, grid = model.comm, model.case, model.grid

    def total(form) -> float:
        return comm.allreduce(float(fem.assemble_scalar(form)), op=MPI.SUM)

    n, t = model.normal, model.tangent
    traction_x = forms.lam_n * n[0] + (forms.lam_t * t[0] if forms.lam_t is not None else 0.0)
    loads = tuple(2.0 * total(fem.form(traction_x * forms.dS(tag)))
                  for tag in model.interface_tags)
    link_force = 2.0 * total(forms.exact.reaction)
    P = sum(loads)
    if not P > 0.0:
        raise ValueError("the pins never carried a load: no contact at the end of the load path")
    R = case.radius
    mean = P / (4.0 * R)
    sigma, stress_at = stress_field(model, forms.stress, opts.degree)
    holes = []
    for k, tag in enumerate(model.interface_tags):
        c = grid.centres[k]
        facets = facet_zones(model, forms, forms.dS(tag), c, R)
        th, polar = facet_midpoint_stress(lambda pts, c=c: stress_at(pts + c),
                                          grid.hole_facets(k) - c)
        polar = polar / mean
        holes.append(TwoPinHole(np.degrees(th), polar[:, 0], polar[:, 2], polar[:, 1],
                                _contact_arc(facets), facets))
    t_post = time.perf_counter() - t_post0
    ndofs, free = model.count_free_dofs()
    stats = {
        "dofs": ndofs, "free_dofs": free, "cells": int(model.num_cells_global),
        "h_min": grid.h_min, "hole_facets": int(len(grid.theta) - 1),
        "nitsche_modulus": {"plate": model.Eb, "pin": model.Ep},
        **path.statistics(), "mpi_size": comm.size,
        **times, "time_post": t_post, "time_total": time.perf_counter() - t_start,
    }
    options = {**opts.to_dict(), "level": level, "law": forms.law.value, "model": "half",
               "steps_nominal": path.nominal,
               "quadrature_degree": opts.interface_quadrature_degree,
               "dolfinx": ".".join(map(str, C.DOLFINX_VERSION))}
    res = TwoPinVerificationResult(
        case=case, channels={model.description.channel_names[0]: {"u": float(model.top.value),
                                                                  "F": link_force}},
        pin_loads=loads, load_share=(loads[0] / P, loads[1] / P),
        bearing_stress=(loads[0] / (2 * R), loads[1] / (2 * R)), mean_bearing_stress=mean,
        holes=tuple(holes), stats=stats, options=options, _stress_at=stress_at)
    res._fields = {"model": model, "forms": forms, "sigma": sigma}
    return res

