""":func:`solve_pin`: a :class:`hybrid.PinCase` (the pin-loaded hole) through the Nitsche model.

The model (:class:`PinModel`): verification's own triangle mesh of
:mod:`verification.scenes.pin_meshing` (pin and plate share the hole circle, the clearance
enters as the initial gap g0, :func:`~verification.scenes.pin_meshing.pin_gap`), the two-body
field ``(u_pin, u_plate)`` of :class:`verification.model.Model` with the pin as its "punch" and
the plate as its "block", and the radial normal ``n = -e_r`` (the plate's outward normal on the
hole, into the pin), tangent ``t = e_theta``. The Nitsche forms, friction and the load path are
the punch's (:mod:`verification.forms`, :mod:`verification.nonlinear`): the gap ``g0 + [u]_n``
with ``[u]_n = n.(u_pin - u_plate)`` is hybrid's linearised gap. The Nitsche cell size h is the
radial extent of a cell; the moduli are maximized over the normals of the hole.

Supports, as hybrid's half model: ``u_y = 0`` on y = 0 (both bodies), the reacted edge
``x = -length`` on rollers (``u_x = 0``; clamped: also u_y), and the pin's rigid core (the
cells of the core square of half-size ``core R``): ``u_y = 0`` and ``u_x`` = the core
displacement, the driver of the load path. Displacement control prescribes it; force control
makes it one more unknown, bordered as the punch's platen displacement
(:class:`verification.nonlinear.PathSolver`), with the core's reaction on the half model
equal to ``P / 2 = R sigma_b``. With clearance the contact grows with the load (the steps
are uniform in sqrt(load), a displacement-controlled trial step first establishes the
contact under force control); at neat fit the problem is scale free (one step by default). An
interference fit (clearance < 0: the uniform initial gap g0 = clearance) is installed first:
one Newton solve of the full overlap from u = 0 at zero load (the core held, or at zero
reaction under force control), whose mean contact pressure is ``fit_pressure``; the bearing
load then follows from that state (one step by default: the contact stays closed below
separation).

A bypass (``case.bypass``, hybrid's meaning: the far-field stress along x, tension > 0) is the
uniform traction ``(bypass, 0)`` on the plate's free edge x = +edge_distance, reacted with the
pin load at x = -length, applied in proportion to the load (hybrid's path for a single
:class:`hybrid.Load`: to the force under force control, to the core displacement under
displacement control). With clearance under force control the trial step carries the bypass
fraction equal to its own load fraction (:class:`verification.nonlinear.PathSolver`), and its
core displacement follows the bypass' own motion of the hole's front point (x = R), read off one
contact-free solve, so that the trial stays a small bearing load whatever the bypass.

Bypass first (the history ``(LoadStep(0), LoadStep(s_b))``, the bypass held in the second
step): the bypass alone with the core moved along with the hole's front point (the pin touches
it without load; a reaction left where the bypass closes the hole's far side on the pin is
released to zero under force control), then the bearing load from there as above
(:meth:`verification.nonlinear.PathSolver.run_traction_first`).

The full model (``case.full_model``: an off-axis plate, a transverse load or model "full";
the mesh both halves, :mod:`verification.scenes.pin_meshing`): no symmetry line; the core's
u_y is a second driven channel (the model's ``top_x``), rollers hold the plate's u_y at the
reacted edge's point on the axis (hybrid's anchor), a clamped edge all of it. A history of
displacement- or force-controlled :class:`hybrid.LoadStep` (the core's u_x = ``normal``, u_y =
``tangential``; half or full model) is followed step by step from the last converged state
(:meth:`verification.nonlinear.PathSolver.follow`: the slip increment of each sub-step from
the one before), the state at the end of each step in ``result.steps``. A force-controlled
step controls both channels (hybrid's :class:`hybrid.LoadStep`): the core's F_x and, on the
full model, F_y, targets per modelled part (P / 2 = R sigma_b on the half model, P on the
full), bordered as one 2 x 2 system. Bypass in a history and an interference fit on the full
model are refused (:func:`verification.check_supported`).
"""
from __future__ import annotations

import time

import numpy as np
import ufl
from mpi4py import MPI
from dolfinx import fem
from dolfinx import mesh as dmesh

import hybrid
from hybrid import Control, HoleDistribution, PinCase
from hybrid.description import SupportKind
from hybrid.output import options_key
from hybrid.validate import integer

from .. import _compat as C
from .._logging import quiet_jit
from ..errors import UnsupportedCase
from ..forms import Law, NitscheForms, contact_law
from ..model import Model, boundary_markers, split
from ..nonlinear import PathSolver
from ..options import NitscheOptions
from ..readoff import facet_midpoint_stress, facet_zones, stress_field
from ..support import check_supported
from ..tags import FREE, INTERFACE, REACTED, SYMMETRY
from .pin_meshing import build_pin_grid, pin_gap
from .pin_result import PinStepState, PinVerificationResult

__all__ = ["PinModel", "solve_pin"]

#: angles at which the Nitsche moduli are maximized (the hole's normals)
_NORMAL_SAMPLES = 181


class PinModel(Model):
    """Mesh, tags, spaces, materials and supports of a pin case on the half or the full model
    (``full``; then ``top_x`` is the core's u_y, the second channel).

    ``grid``: the :class:`~verification.hole_meshing.PinnedPlateGrid`; ``core_cells``: the local
    cells of the rigid core; ``top``: the core displacement u_x (a Constant, > 0 pushing),
    the driver (``top_dofs``: the core's u_x dofs); ``traction``: the bypass stress (a
    Constant, tension > 0) of a case with bypass, the traction ``(traction, 0)`` on the
    plate's free edge x = +edge_distance (:meth:`load_work`), else None.
    """

    def __init__(self, case: PinCase, level: int, degree: int, comm):
        self.case = case
        self.full = case.full_model
        self.comm = comm
        t0 = time.perf_counter()
        grid = build_pin_grid(case, level, self.full)
        self.grid = grid
        R, L = case.radius, case.length
        tol = 1e-10 * max(case.width, case.edge_distance, L)
        a = grid.core + tol
        # the described boundaries; the pin fills its hole here (the clearance is the gap g0),
        # so the symmetry line is all of y = 0 and the pin has no surface of its own
        self.description = desc = hybrid.describe(case)
        self.boundary_tags = {"hole": INTERFACE, "reacted edge": REACTED, "free edge": FREE}
        markers = boundary_markers(desc, {t: n for n, t in self.boundary_tags.items()}, tol)
        if not self.full:
            markers[SYMMETRY] = lambda x: np.abs(x[1]) <= tol
        self._mesh(grid.cells, grid.nodes, False, lambda x: np.hypot(x[0], x[1]) >= R - tol,
                   markers)
        msh = self.msh
        edge = [s for s in desc.supports if s.site.part == "reacted edge"]
        self.clamped = any(s.kind is SupportKind.FIXED for s in edge)
        self._anchor = None
        if self.full:
            self.top_x = fem.Constant(msh, C.ScalarType(0.0))
            for p in (s.site.point for s in edge if s.site.point is not None):
                self._anchor = dmesh.locate_entities(
                    msh, 0, lambda x, p=p: np.hypot(x[0] - p[0], x[1] - p[1]) <= tol)
        if desc.tractions:
            self.traction = fem.Constant(msh, C.ScalarType(0.0))
            self._front = dmesh.locate_entities(msh, 0, lambda x: (np.abs(x[0] - R) <= tol)
                                                & (np.abs(x[1]) <= tol))
        self.core_cells = dmesh.locate_entities(msh, 2, lambda x: (np.abs(x[0]) <= a)
                                                & (np.abs(x[1]) <= a))
        self.t_mesh = time.perf_counter() - t0

        x = ufl.SpatialCoordinate(msh)
        e_r = x / ufl.sqrt(ufl.dot(x, x))
        self.normal = -e_r
        self.tangent = ufl.as_vector((-e_r[1], e_r[0]))
        xy = msh.geometry.x[:, :2][C.geometry_dofmap(msh)]
        r = np.hypot(xy[..., 0], xy[..., 1])
        th = np.linspace(0.0, np.pi, _NORMAL_SAMPLES)
        self._discretize(degree, case.pin, case.plate, r.max(axis=1) - r.min(axis=1),
                         np.column_stack([np.cos(th), np.sin(th)]))

    def initial_gap(self, x: np.ndarray) -> np.ndarray:
        """g0 at interface points x (3, n): the clearance gap along the hole's ray."""
        return pin_gap(self.case.radius, self.case.clearance, np.arctan2(x[1], x[0]))

    def load_work(self, v):
        """The described tractions' virtual work on v: ``traction * direction . v_plate`` over
        their boundaries (the bypass on the free edge; None without bypass)."""
        if self.traction is None:
            return None
        return self.traction_work(split(v)[1], lambda channel: self.traction)

    def traction_follower(self, u) -> float:
        """The plate's u_x at the hole's front point (R, 0) in the field u (collective): the
        core displacement that follows the bypass' own motion of the hole where the pin
        first touches it (the path solver's trial step, see
        :meth:`verification.nonlinear.PathSolver.run`)."""
        dofs = fem.locate_dofs_topological(self.W.sub(2), 0, self._front)
        owned = dofs[dofs < 4 * self.W.dofmap.index_map.size_local]
        total = self.comm.allreduce(float(u.x.array[owned].sum()), op=MPI.SUM)
        return total / self.comm.allreduce(len(owned), op=MPI.SUM)

    def _driver_dofs(self) -> np.ndarray:
        return self._core_dofs(0)

    def _driver_x_dofs(self) -> np.ndarray:
        """The full model's second channel: the core's u_y dofs (``top_x`` is its u_y)."""
        return self._core_dofs(1)

    def _supports(self, top_value) -> list:
        # the described reacted edge: clamped (FIXED) or rollers (ROLLER_X; on the full model
        # the plate's u_y held at the described point on the axis)
        anchor = None if self._anchor is None else fem.locate_dofs_topological(
            self.sub(3), 0, self._anchor)
        return self._rigid_core_supports(top_value, self.clamped, anchor)


def solve_pin(case: PinCase, options: NitscheOptions | dict | None = None, *, level: int = 1,
              comm=None, **changes) -> PinVerificationResult:
    """Solve the pin case ``case`` with dolfinx (Nitsche contact; see the module docstring).

    ``options``: :class:`~verification.NitscheOptions` (or a dict of its fields), updated by
    keyword ``changes``; ``level``: the mesh level of :mod:`verification.scenes.pin_meshing`
    (0 .. 4; ``48 * 2**level`` facets on the half hole, as hybrid's level), independent of
    ``case.mesh``. Unsupported cases raise
    :class:`~verification.UnsupportedCase` at once; a load path that does not converge,
    :class:`~verification.NitscheConvergenceError`. Collective over ``comm`` (default
    COMM_WORLD); the result is the same on every rank.
    """
    check_supported(case)
    if isinstance(options, dict):
        options = NitscheOptions.from_dict(options)
    opts = (options or NitscheOptions()).with_(**changes)
    if opts.mixed:
        raise UnsupportedCase(["the mixed formulation on the pin scene"],
                              what=f"case {case.name or case.key()}")
    level = integer("mesh level", level, 0, 4)
    with quiet_jit():
        res = _solve(case, opts, level, MPI.COMM_WORLD if comm is None else comm)
    res.options["options_key"] = pin_options_key(opts, level)
    return res


def pin_options_key(opts: NitscheOptions, level: int) -> str:
    """``meta.options_key`` of a pin solve (:func:`hybrid.output.options_key`): ``opts`` and
    the mesh ``level``, every option that changes the answer besides the case."""
    return options_key({**opts.to_dict(), "level": level})


def _solve(case: PinCase, opts: NitscheOptions, level: int, comm) -> PinVerificationResult:
    t_start = time.perf_counter()
    law = contact_law(case.mu, False)
    # one Load; bypass first: (LoadStep(0), LoadStep(s_b)) with the bypass held; or a history
    # of LoadSteps under either control (support.py)
    bypass_first = any(case.bypass_targets) and len(case.history) == 2
    first, *later = case.history[-1:] if bypass_first else case.history
    force_control = first.control is Control.FORCE
    model = PinModel(case, level, opts.degree, comm)
    t_setup0 = time.perf_counter()
    forms = NitscheForms(model, opts, law, force_control)
    R = case.radius
    # force targets per modelled part: P / 2 = R sigma_b on the half model, P on the full
    scale = 2.0 * R if model.full else R
    if force_control:
        target = first.normal * scale
        trial = target / (model.Eb + model.Ep)
    else:
        target, trial = None, first.normal

    def driven(st) -> tuple[bool, float, float]:
        """(force control, the core's x and y targets: forces per modelled part or
        displacements) of a step."""
        k = scale if st.control is Control.FORCE else 1.0
        return st.control is Control.FORCE, st.normal * k, st.tangential * k

    # the path solver drives ``top = -delta * load factor``; the core moves along +x (and on
    # the full model ``top_x``, its u_y, along +y)
    path = PathSolver(model, forms, opts, case.clearance > 0.0, -trial, target,
                      f"verification pin {case.name or case.key()}",
                      u_x=driven(first)[2] if model.full else 0.0,
                      traction=case.bypass_targets[0])
    t_setup = time.perf_counter() - t_setup0
    fit, steps = {}, []

    def installed() -> None:
        fit["pressure"] = _mean_pressure(model, forms)

    def record() -> None:
        steps.append(_step_state(model, forms, opts))

    t_solve = path.solve([driven(st) for st in later], record,
                         installed=installed if case.clearance < 0.0 else None,
                         traction_first=bypass_first)
    return _result(model, forms, path, opts, level, {
        "time_mesh": model.t_mesh, "time_setup": t_setup, "time_solve": t_solve}, t_start,
        fit.get("pressure"), tuple(steps))


def _hole_stress(model: PinModel, forms: NitscheForms, opts: NitscheOptions):
    """(stress field, stress_at, facet-midpoint angles (radians, (-pi, pi]), polar stresses
    (f, 3) ``[sigma_rr, sigma_tt, tau_rt]`` in stress units) of the current state."""
    sigma, stress_at = stress_field(model, forms.stress, opts.degree)
    th, polar = facet_midpoint_stress(stress_at, model.grid.hole_facets(0))
    return sigma, stress_at, th, polar


def _step_state(model: PinModel, forms: NitscheForms, opts: NitscheOptions) -> PinStepState:
    """The state at the end of a load step (collective)."""
    def total(form) -> float:
        return model.comm.allreduce(float(fem.assemble_scalar(form)), op=MPI.SUM)

    *_, th, polar = _hole_stress(model, forms, opts)
    full = model.full
    return PinStepState(
        theta=np.degrees(th), sigma_rr=polar[:, 0], sigma_tt=polar[:, 1], tau_rt=polar[:, 2],
        core_u=(float(model.top.value), float(model.top_x.value) if full else 0.0),
        core_force=(total(forms.exact.reaction), total(forms.reaction_x) if full else 0.0))


def _mean_pressure(model: PinModel, forms: NitscheForms) -> float:
    """The mean contact pressure -lam_n over the hole (stress units; collective)."""
    def total(expr) -> float:
        return model.comm.allreduce(float(fem.assemble_scalar(fem.form(expr * forms.dS_contact))),
                                    op=MPI.SUM)

    return -total(forms.lam_n) / total(fem.Constant(model.msh, C.ScalarType(1.0)))


def _result(model: PinModel, forms: NitscheForms, path: PathSolver, opts: NitscheOptions,
            level: int, times: dict, t_start: float, fit_pressure: float | None,
            steps: tuple) -> PinVerificationResult:
    t_post0 = time.perf_counter()
    comm, law, case = model.comm, forms.law, model.case

    def total(form) -> float:
        return comm.allreduce(float(fem.assemble_scalar(form)), op=MPI.SUM)

    reaction = total(forms.exact.reaction)
    n, t = model.normal, model.tangent
    traction_x = forms.lam_n * n[0] + (forms.lam_t * t[0] if forms.lam_t is not None else 0.0)
    contact_force = total(fem.form(traction_x * forms.dS_contact))
    R = case.radius
    share = 1.0 if model.full else 0.5           # of the joint's load P = 2 R sigma_b
    bearing = reaction / (2.0 * R * share)
    facets = facet_zones(model, forms, forms.dS_contact, (0.0, 0.0), case.radius)
    span = facets["theta_hi"] - facets["theta_lo"]

    def measure(name: str) -> float:
        # the full model's zones are both halves of the arc
        return float(np.sum(facets[name] * span)) * (0.5 if model.full else 1.0)

    frictionless = law is Law.FRICTIONLESS
    sigma, stress_at, th, polar = _hole_stress(model, forms, opts)
    polar = polar / bearing
    hole = HoleDistribution(np.degrees(th), polar[:, 0], polar[:, 2], polar[:, 1])
    t_post = time.perf_counter() - t_post0

    ndofs, free = model.count_free_dofs()
    stats = {
        "dofs": ndofs, "free_dofs": free, "cells": int(model.num_cells_global),
        "h_min": model.grid.h_min, "hole_facets": len(th),
        "nitsche_modulus": {"plate": model.Eb, "pin": model.Ep},
        **path.statistics(), "mpi_size": comm.size,
        **times, "time_post": t_post, "time_total": time.perf_counter() - t_start,
    }
    options = {**opts.to_dict(), "level": level, "law": law.value,
               "model": "full" if model.full else "half",
               "steps_nominal": path.nominal,
               "quadrature_degree": opts.interface_quadrature_degree,
               "dolfinx": ".".join(map(str, C.DOLFINX_VERSION))}
    core = {"pin_x": {"u": float(model.top.value), "F": reaction}}
    if model.full:
        core["pin_y"] = {"u": float(model.top_x.value), "F": total(forms.reaction_x)}
    bypass = float(model.traction.value) if model.traction is not None else 0.0
    channels = {name: core[name] if name in core else {"p": bypass}
                for name in model.description.channel_names}
    res = PinVerificationResult(
        case=case, bearing_stress=bearing, reaction=reaction, contact_force=contact_force,
        contact_half_angle=measure("contact"),
        stick_angle=float("nan") if frictionless else measure("stick"),
        slip_angle=float("nan") if frictionless else measure("slip"),
        hole=hole, facets=facets, core_displacement=float(model.top.value), stats=stats,
        options=options, fit_pressure=fit_pressure,
        bypass_stress=bypass, steps=steps, channels=channels, _stress_at=stress_at)
    res._fields = {"model": model, "forms": forms, "sigma": sigma}
    return res
