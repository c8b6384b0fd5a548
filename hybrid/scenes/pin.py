"""The pin-loaded hole: the bearing problem of a bolted or pinned joint in a composite plate.

A rectangular plate ``-length <= x <= edge_distance``, ``|y| <= width / 2`` with a circular
hole of radius R at the origin; an elastic pin of radius ``R - clearance`` in it, touching the
hole at theta = 0 in the reference state. The pin is pushed along +x (the bearing direction,
theta = 0) toward the free edge x = +edge_distance; the plate's edge x = -length is reacted.
The load enters the pin through a small rigid core (a kinematic coupling of the pin nodes
in a square of half-size ``core`` R_p round its centre); a bypass (far-field) stress
``PinCase.bypass`` along x is a uniform traction on the free edge x = +edge_distance (tension
> 0 pulls it along +x), reacted with the pin load at x = -length, so the reacted edge carries
P + sigma_bypass W (the NASA bearing-bypass specimens, loaded at both ends). A 2D model: a
compressive bypass large enough to buckle the real plate is not detected. A transverse load
(``LoadStep.tangential``, along +y) is possible on the full model. Half model about the
load axis (y >= 0) when the plate's material is mirror symmetric about it (fiber angle 0 or
90 degrees) and the load is along it, else the full model.

Units: lengths in any unit, moduli in the matching stress unit; forces per unit thickness.
Stresses tension positive. Polar components at the hole edge: ``sigma_rr`` (< 0 under the
bearing pressure), ``tau_rt`` and ``sigma_tt`` (the hoop stress), theta counter-clockwise from
+x. The bearing stress is ``P / (2 R)`` with P the pin load of the whole joint.

Contact: node-to-node pairs on the hole edge and the pin surface, aligned along the hole's
normal in the reference state, with the linearised (small-displacement) gap
``g0 + n . (u_pin - u_plate)``, as in the closed-form references. The pin starts in contact at
theta = 0, so closing the clearance is not a sliding: under load the pin moves only by the
elastic approach, and a pair's tangential offset s stays small against R. On these conforming
circles the linearised gap then errs by about ``s^2 |1/(R - clearance) - 1/R| / 2`` (zero at
neat fit), which the result reports (``gap_error``, relative to the clearance) with the largest
offset of a closed pair in pair spacings and in R; no re-pairing is done.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from enum import Enum
from typing import Callable

import numpy as np
from scipy.integrate import trapezoid

from ..validate import integer, real
from ..case import (CaseData, Control, ElementFamily, LaminatePlate, Load, LoadSpec, Model, PinnedPlate,
                    SolverOptions, _check, _enum)
from ..contact import PairState
from ..core import Timer, channels, solve_paths, solve_problem
from ..materials import Material, Plane
from ..contact import PathStep
from ..problem import Axis, ContactInterface, ContactProblem, Friction
from .. import discretize
from ..description import (Arc, Boundary, BoundarySupport, Channel, ChannelStep, Extent, Interface,
                           Readout, Region, RigidCore, RigidDriver, SceneDescription, Segment, Site,
                           SupportKind, Traction)
from ..contact_edge import NO_END, farthest_end, zone_ends
from ..recovery import polar_stress, stress_at
from ..results import PlyReadout, Result, StepState, channel_data, closed_pair_offset, pair_gaps
from ..strength import Laminate
from .pin_mesh import PinMesh, build_pin_mesh

__all__ = ["GAP_ERROR_LIMIT", "PinMeshSpec", "ReactedEdge", "PinCase", "HoleDistribution", "PinStep",
           "PinResult", "solve_pin", "solve_pins", "pin_problem", "steel", "describe", "mesh_sites"]


#: The largest error bound of the linearised gap, as a fraction of the clearance, within the
#: model's range: the clearance is what the load closes, so an error of a tenth of it moves
#: the pairs' closing loads, and the contact arc, by about as much.
GAP_ERROR_LIMIT = 0.1


def steel(plane: Plane | str = Plane.STRESS) -> Material:
    """Steel in the paper's unit (10^6 psi): E = 30, nu = 0.3, in plane stress by default."""
    return Material.isotropic(30.0, 0.3, plane)


@dataclass(frozen=True)
class PinMeshSpec:
    """Mesh of the pin model: ``level`` 0 is the coarsest (48 cells round the hole), each
    level halves every cell; ``element``: the element family. The default level 3 is the
    first whose peak hoop stress and peak pressure are within 1 % of their converged values
    on the README's example (benchmarks/pin_default_level.py)."""

    level: int = 3
    element: ElementFamily = ElementFamily.PS

    def __post_init__(self) -> None:
        object.__setattr__(self, "level", integer("mesh level", self.level, 0, 6))
        object.__setattr__(self, "element", _enum(ElementFamily, "mesh element", self.element))


class ReactedEdge(str, Enum):
    """Support of the plate's edge x = -length: ``ROLLERS`` (u_x = 0, free to contract
    laterally; the default) or ``CLAMPED`` (u = 0)."""

    ROLLERS = "rollers"
    CLAMPED = "clamped"


#: Largest interference (``-clearance``) over R: strains of order delta / R stay small.
MAX_INTERFERENCE = 0.02


@dataclass(frozen=True)
class PinCase(PinnedPlate, LaminatePlate, CaseData):
    """One pin-loaded hole.

    ``plate``: the laminate (any :class:`Material`, plane stress for a thin laminate, or a
    :class:`hybrid.Laminate`: then ``laminate`` holds it and ``plate`` becomes its smeared
    material ``laminate.material``, and the result has ply strains and stresses);
    ``pin``: the pin (default steel in the plate's idealisation, see :func:`steel`).
    ``radius`` R of the hole, radial ``clearance`` ``R - R_pin`` (0 = neat fit; < 0 an
    interference fit, pin radius ``R + delta``, ``delta = -clearance <= MAX_INTERFERENCE R``:
    the small-strain range; the core installs the pin at zero load first, see
    :class:`PinResult`), ``mu`` Coulomb friction, plate ``width`` W, ``edge_distance`` e from
    the hole centre to the free edge, ``length`` L from the centre to the reacted edge. ``core``: the
    half-size, as a fraction of the pin radius, of the pin's rigid core through which the
    load enters (a kinematic coupling; the frictionless solutions of a point-loaded pin in
    :mod:`hybrid.theory.pin` are approached as it shrinks: with 0.25 the contact arc of a
    pin of the plate's material is ~1 deg shorter, with 0.1 it agrees to the pair spacing).
    ``load``: a :class:`hybrid.Load` or a list of :class:`hybrid.LoadStep`: under force
    control ``normal`` is the bearing stress P / (2 R) (> 0 pushes the pin toward the free
    edge) and ``tangential`` the transverse one (along +y); under displacement control the
    pin core's displacements along +x and +y. ``bypass``: the far-field stress along x
    (stress units, as the bearing stress; tension > 0, compression allowed; a uniform traction
    on the free edge, reacted at x = -length), the target of every load step: with a
    :class:`hybrid.Load` it grows in proportion to the bearing load (a fixed bypass/bearing
    ratio); with a history ``(LoadStep(0.0), LoadStep(s_b))`` it is applied first, then the
    bearing load; a tuple gives one target per load step (as many as the history's steps).
    """

    plate: Material
    pin: Material | None = None
    radius: float = 1.0
    clearance: float = 0.0
    mu: float = 0.0
    width: float = 8.0
    edge_distance: float = 6.0
    length: float = 12.0
    model: Model = Model.AUTO
    reacted_edge: ReactedEdge = ReactedEdge.ROLLERS
    core: float = 0.1
    mesh: PinMeshSpec = field(default_factory=PinMeshSpec)
    load: LoadSpec = field(default_factory=lambda: Load(Control.FORCE, 0.03))
    solver: SolverOptions = field(default_factory=SolverOptions)
    name: str = ""
    laminate: Laminate | None = None
    bypass: float | tuple = 0.0

    _MATERIALS = ("plate", "pin")
    _SPECS = {"mesh": PinMeshSpec, "solver": SolverOptions}

    def __post_init__(self) -> None:
        self._take_laminate()
        self._check_pinned()
        object.__setattr__(self, "mu", real("friction coefficient mu", self.mu, nonnegative=True,
                                            finite=False))
        c = real("clearance", self.clearance)
        _check(c >= -MAX_INTERFERENCE * self.radius,
               f"clearance {c!r} is an interference of {-c / self.radius:.3g} R > "
               f"{MAX_INTERFERENCE} R: beyond the small-strain range (strains ~ delta / R)")
        _check(c < 0.5 * self.radius, f"clearance {c!r} leaves a pin of radius {self.radius - c!r}: "
               "a pin larger than the hole or this small is not a pin joint")
        object.__setattr__(self, "clearance", c)
        R = self.radius
        for name in ("width", "edge_distance", "length"):
            v = real(name, getattr(self, name), positive=True)
            object.__setattr__(self, name, v)
        _check(self.edge_distance > 1.25 * R,
               f"edge_distance {self.edge_distance} must exceed 1.25 R = {1.25 * R}: the ligament "
               "between the hole and the free edge is too thin")
        _check(self.width > 2.5 * R, f"width {self.width} must exceed 2.5 R = {2.5 * R}")
        _check(self.length > 1.25 * R, f"length {self.length} must exceed 1.25 R = {1.25 * R}")
        object.__setattr__(self, "reacted_edge", _enum(ReactedEdge, "reacted_edge", self.reacted_edge))
        if self.model is Model.HALF:
            _check(not self.tangential, "a transverse load breaks the symmetry about the load axis; "
                   "use model 'full' or 'auto'")
        for i, st in enumerate(self.history):
            _check(st.control is not Control.FORCE or st.normal >= 0.0,
                   f"load step {i + 1} pulls the pin out of the hole (bearing stress {st.normal} < 0): "
                   "the pin would lose contact; only bearing (normal >= 0) is modelled")
        if isinstance(self.bypass, (list, tuple)):
            n = len(self.history)
            _check(len(self.bypass) == n, f"bypass {tuple(self.bypass)!r} gives {len(self.bypass)} "
                   f"targets for a load history of {n} steps: give one per step (or one number)")
            object.__setattr__(self, "bypass", tuple(real(f"bypass of load step {i + 1}", v)
                                                     for i, v in enumerate(self.bypass)))
        else:
            object.__setattr__(self, "bypass", real("bypass", self.bypass))

    @property
    def bypass_targets(self) -> tuple[float, ...]:
        """The bypass stress at the end of each load step (see ``bypass``)."""
        b = self.bypass
        return b if isinstance(b, tuple) else (b,) * len(self.history)

    def to_dict(self) -> dict:
        """The case's plain data; no ``bypass`` key without bypass (a bearing-only case keeps
        its key)."""
        out = super().to_dict()
        b = out.pop("bypass")
        if any(self.bypass_targets):
            out["bypass"] = list(b) if isinstance(b, tuple) else b
        return out

    @property
    def full_model(self) -> bool:
        """Whether the solver meshes both halves (see :class:`hybrid.Model`)."""
        return self._full(self.model)


@dataclass(frozen=True, eq=False)
class _Layout:
    pm: PinMesh
    x_driver: int
    y_driver: int | None


def describe(case: PinCase) -> SceneDescription:
    """The solver-neutral description of ``case`` (:mod:`hybrid.description`): the plate with
    its ``hole`` and the pin (``pin surface``: radius ``R - c`` about ``(c, 0)`` for a clearance
    c >= 0; an interference pin at the hole's radius, its interference the interface's
    clearance < 0), the pin's rigid ``pin core`` driven by ``pin_x`` (+ ``pin_y`` on the full
    model), the ``bypass`` traction on the free edge, the interface ``pin``."""
    R, W, e, L = case.radius, case.width, case.edge_distance, case.length
    full = case.full_model
    c = max(case.clearance, 0.0)
    Rp, turn, y0 = R - c, (2.0 if full else 1.0) * math.pi, -0.5 * W if full else 0.0
    sides = [Segment((-L, 0.5 * W), (e, 0.5 * W))] + ([Segment((-L, -0.5 * W), (e, -0.5 * W))]
                                                      if full else [])
    boundaries = [Boundary("hole", [Arc((0.0, 0.0), R, 0.0, turn)]),
                  Boundary("pin surface", [Arc((c, 0.0), Rp, 0.0, turn)]),
                  Boundary("reacted edge", [Segment((-L, y0), (-L, 0.5 * W))]),
                  Boundary("free edge", [Segment((e, y0), (e, 0.5 * W))]),
                  Boundary("plate sides", sides)]
    supports = [BoundarySupport("reacted edge", SupportKind.FIXED
                                if case.reacted_edge is ReactedEdge.CLAMPED else SupportKind.ROLLER_X)]
    channels = [Channel("pin_x", Axis.X)]
    if full:
        if case.reacted_edge is ReactedEdge.ROLLERS:
            supports.append(BoundarySupport(Site("reacted edge", (-L, 0.0)), SupportKind.ROLLER_Y))
        channels.append(Channel("pin_y", Axis.Y))
    else:
        boundaries += [Boundary("plate symmetry", [Segment((-L, 0.0), (-R, 0.0)),
                                                   Segment((R, 0.0), (e, 0.0))]),
                       Boundary("pin symmetry", [Segment((c - Rp, 0.0), (c + Rp, 0.0))])]
        supports += [BoundarySupport(name, SupportKind.ROLLER_Y)
                     for name in ("plate symmetry", "pin symmetry", "pin core")]  # core on the axis
    bypass = any(case.bypass_targets)
    share = 2.0 * R * (1.0 if full else 0.5)
    path = []
    for st, sb in zip(case.history, case.bypass_targets):
        scale = share if st.control is Control.FORCE else 1.0
        targets = {"pin_x": st.normal * scale}
        if full:
            targets["pin_y"] = st.tangential * scale
        if bypass:
            targets["bypass"] = sb
        path.append(ChannelStep(st.control, targets))
    return SceneDescription(
        "pin", Extent.FULL if full else Extent.HALF,
        () if full else ("plate symmetry", "pin symmetry"),
        (Region("pin", case.pin, ("pin surface",) + (() if full else ("pin symmetry",))),
         Region("plate", case.plate, ("hole", "reacted edge", "free edge", "plate sides")
                + (() if full else ("plate symmetry",)))),
        tuple(boundaries), tuple(supports),
        (RigidDriver("pin", ["pin core"], channels),),
        (Traction("bypass", "free edge", (1.0, 0.0)),) if bypass else (),
        (Interface("pin", "pin surface", "hole", Friction.of(case.mu), case.clearance),),
        tuple(path),
        Readout(("hole", "tractions", "bearing_stress", "contact_arc", "pair_states", "channels"),
                PinResult.DESCRIPTION["normalization"],
                "tension positive; theta degrees counter-clockwise from the bearing direction +x"),
        (RigidCore("pin core", "pin", (c, 0.0), case.core * Rp),))


def mesh_sites(case: PinCase) -> tuple[PinMesh, dict]:
    """The pin mesh of ``case`` and its nodes on the described boundaries and core, by name
    (:mod:`hybrid.discretize`)."""
    # an interference pin is meshed at the hole's radius, concentric, its interference the
    # uniform linearised gap -delta (small-displacement theory, as for the clearance)
    pm = build_pin_mesh(case.radius, max(case.clearance, 0.0), case.width, case.edge_distance,
                        case.length, full=case.full_model, level=case.mesh.level, core=case.core)
    return pm, {"hole": pm.pairs[:, 1], "pin surface": pm.pairs[:, 0],
                "reacted edge": pm.reacted_edge, "free edge": pm.free_edge,
                "plate sides": pm.plate_sides, "plate symmetry": pm.symmetry_plate,
                "pin symmetry": pm.symmetry_pin, "pin core": pm.pin_core}


def pin_problem(case: PinCase) -> tuple[ContactProblem, list[PathStep], _Layout]:
    """The core's problem and load path for ``case``, from its description (:func:`describe`)."""
    desc = describe(case)
    pm, sites = mesh_sites(case)
    (itf,) = desc.interfaces
    gap = pm.gap if itf.clearance >= 0 else np.full(len(pm.gap), itf.clearance)
    th = pm.theta
    radial = np.column_stack([np.cos(th), np.sin(th)])
    interface = ContactInterface(pairs=pm.pairs, normal=-radial,
                                 tangent=np.column_stack([-np.sin(th), np.cos(th)]),
                                 s=case.radius * th, gap=gap, friction=itf.friction, name=itf.name,
                                 period=2 * np.pi * case.radius if pm.full else None)
    materials = np.array([case.pin, case.plate], dtype=object)[pm.body]
    mesh = pm.mesh
    problem = ContactProblem(mesh, materials, pm.body, case.mesh.element.value, interface,
                             discretize.supports(desc, sites, mesh),
                             discretize.drivers(desc, sites, mesh),
                             discretize.loads(desc, sites, mesh))
    path = discretize.load_path(desc, problem)
    layout = _Layout(pm, 0, 1 if pm.full else None)
    return replace(problem, may_close=discretize.may_close(problem, [path])), path, layout


@dataclass(frozen=True, eq=False)
class HoleDistribution:
    """Stresses of the plate on the hole edge at the contact pairs, divided by the bearing
    stress: ``theta`` (degrees in (-180, 180], 0 = the bearing direction, counter-clockwise;
    in the pairs' order, see :class:`PinResult`), ``sigma_rr`` and ``tau_rt`` (the contact
    tractions: the multipliers, zero off the contact arc) and ``sigma_tt`` (the hoop stress:
    element stresses evaluated at the nodes and averaged over the adjacent cells)."""

    theta: np.ndarray
    sigma_rr: np.ndarray
    tau_rt: np.ndarray
    sigma_tt: np.ndarray

    def peaks(self) -> dict:
        """Peak values and their angles: the most compressive sigma_rr, the largest |tau_rt|,
        the largest (tensile) sigma_tt."""
        out = {}
        for name, pick in (("sigma_rr", np.argmin), ("tau_rt", lambda v: np.argmax(np.abs(v))),
                           ("sigma_tt", np.argmax)):
            v = getattr(self, name)
            i = int(pick(v))
            out[name] = {"value": float(v[i]), "theta": float(self.theta[i])}
        return out

    def to_dict(self) -> dict:
        return {k: getattr(self, k).tolist() for k in ("theta", "sigma_rr", "tau_rt", "sigma_tt")}


@dataclass(frozen=True, eq=False)
class PinStep(StepState):
    """The state at the end of a load step: ``theta`` (degrees in (-180, 180], as
    :class:`PinResult`'s) of the pairs, the pin core's displacement ``pin_u`` (u_x, u_y) and
    the force ``pin_force`` (F_x, F_y) applied to it (on the modelled part, per unit
    thickness)."""

    theta: np.ndarray
    pin_u: tuple
    pin_force: tuple


def _reported_angle(theta_deg: np.ndarray) -> np.ndarray:
    """Hole angles in degrees from [0, 360) mapped to the range every pin output uses,
    (-180, 180] (counter-clockwise from the bearing direction): exactly, as ``theta - 360``
    above 180 (Sterbenz) and unchanged up to 180, so the half model's [0, 180] is kept."""
    theta_deg = np.asarray(theta_deg, float)
    return np.where(theta_deg > 180.0, theta_deg - 360.0, theta_deg)


def _arcs(theta_deg: np.ndarray, states, periodic: bool) -> dict:
    """Contiguous runs of each pair state along the interface: ``{"STICK": [(from, to), ...],
    ...}`` in degrees, counter-clockwise from ``from`` to ``to``. ``periodic`` (the full
    model): a run through the last pair and the first (theta = 0) is one arc, so the arc
    round theta = 0 has ``from <= 0 <= to``; only an arc across theta = 180 has from > to."""
    runs, start = [], 0
    for i in range(1, len(states) + 1):
        if i == len(states) or states[i] != states[start]:
            runs.append([states[start], start, i - 1])
            start = i
    if periodic and len(runs) > 1 and runs[0][0] == runs[-1][0]:
        runs[0][1] = runs.pop()[1]
    out: dict = {s.name: [] for s in PairState}
    for state, first, last in runs:
        out[PairState(state).name].append((float(theta_deg[first]), float(theta_deg[last])))
    return out


@dataclass(frozen=True, eq=False)
class PinResult(Result, PlyReadout):
    """Everything a joint analyst reads off one pin solve.

    Angles: every angle it reports (``hole.theta``, ``tractions["theta"]``, ``arcs``,
    ``contact_arc``, the steps' ``theta``, the half angles) is in degrees in (-180, 180],
    counter-clockwise from the bearing direction (+x, theta = 0), so the contact arc round
    theta = 0 is contiguous; the half model's are in [0, 180]. The per-pair arrays keep the
    pairs' order along the interface, counter-clockwise from theta = 0: on the full model
    theta rises from 0 to 180, then from just above -180 to just below 0
    (``np.argsort(theta)`` orders them by angle).

    * ``bearing_stress``: P / (2 R) at the end of the path (P: the pin load of the whole joint).
    * ``bypass_stress``: the far-field stress at the end of the path (stress units, tension > 0;
      0 without bypass); ``bypass_bearing_ratio`` its ratio to ``bearing_stress`` (None at zero
      bearing). Without any bearing load along the path (bypass only, the pin not loaded) the
      stresses below are divided by the largest |bypass| along the path instead.
    * ``contact_half_angle``: degrees from the load axis to the farthest contact end, located
      between the pairs from the pressure's square-root decay and the gap's 3/2-power opening
      (:func:`hybrid.contact_edge.zone_ends`; ``contact_arc``: the smallest and largest end,
      degrees; on the half model the arc is symmetric). ``contact_half_angle_bounds``: (last
      closed, first open) pair angles, which bracket it. All NaN if no pair is closed at the
      end (a history unloaded to zero).
    * ``stick_half_angle``: degrees from the load axis to the farthest stick-zone end next to a
      slipping pair, located between the pairs from the friction slack ``mu p - |q|`` of the
      sticking pairs, which falls like a square root into the stick zone near a smooth
      stick/slip boundary (:func:`hybrid.contact_edge.zone_ends`, as the punch's
      ``stick_half_width``); ``stick_half_angle_bounds``: (last sticking, first slipping) pair
      angles, which bracket it. NaN without friction, bonded (mu = inf), or where no sticking
      pair neighbours a slipping one (a stick zone that ends at the contact edge is a contact
      end).
    * ``hole``: :class:`HoleDistribution` (stresses / bearing stress, or / the peak bearing
      stress along the path if it ends unloaded or with the pin pushed back, F_x <= 0);
      ``hole.peaks()``.
    * ``tractions``: the contact multipliers per pair / bearing stress: ``theta`` (degrees),
      ``p`` = -t_n (pressure, > 0), ``q`` = the shear traction on the plate along e_theta.
    * ``pair_states`` and ``arcs`` (stick/slip/open runs (from, to), counter-clockwise; only
      an arc across theta = 180 has from > to).
    * ``net_section``: nominal P / (W - 2 R), the FE mean and peak of sigma_xx over the net
      section x = 0, R <= |y| <= W/2 (divided by the bearing stress), and the peak's y / R.
    * ``shear_out``: nominal P / (2 e), the FE mean of |tau_xy| on the shear-out planes
      y = +-R, 0 <= x <= e (divided by the bearing stress).
    * ``max_tangential_offset``: the largest relative tangential displacement s of a closed
      pair divided by the local pair spacing, ``offset_over_radius`` s / R, and ``gap_error``
      the bound ``s^2 |1/R_p - 1/R| / 2`` of the linearised gap's error (see the module
      docstring), divided by the clearance (0 at neat fit or interference).
    * Interference fit (``clearance < 0``; the core installs the pin at zero load first):
      ``fit_pressure`` the mean contact pressure at zero load (stress units; Lame's p0,
      :func:`hybrid.theory.fit_pressure`), ``separation_bearing_stress`` the bearing stress
      P / (2 R) at which the first pair opens along the load path (an event of the
      incremental algorithm, so exact, not interpolated; with the active set the end of the
      sub-step before; ``pi p0 / 2`` in an infinite plate,
      :func:`hybrid.theory.separation_load`), None if none opens. Both None for a clearance.
    * ``event_u`` (only from ``solve_pin(case, events=True)``, else None): the displacement
      (rows of ``load_path``, 2N) at the start and at the end of every increment of the
      path; between two rows every field is linear in the load
      (:func:`hybrid.strength.failure_load` reads the failure off it); ``event_bypass``
      the bypass stress at the same rows.
    * ``steps`` (:class:`PinStep`), ``load_path`` (n, 4): pin core u_x, u_y, F_x, F_y.
    * ``channels``: the load channels by name (:func:`describe`: ``pin_x``, on the full model
      ``pin_y``, with bypass ``bypass``): :class:`hybrid.core.DriverChannel` ``.u`` / ``.F``
      (the pin core's displacement, length, and the force on it of the modelled part),
      :class:`hybrid.core.LoadChannel` ``.p`` (the bypass stress), with their paths.
    """

    pin_mesh: PinMesh
    bearing_stress: float
    contact_half_angle: float
    contact_arc: tuple
    contact_half_angle_bounds: tuple
    stick_half_angle: float
    stick_half_angle_bounds: tuple
    hole: HoleDistribution
    tractions: dict
    pair_states: tuple
    arcs: dict
    net_section: dict
    shear_out: dict
    max_tangential_offset: float
    offset_over_radius: float
    gap_error: float
    channels: dict
    fit_pressure: float | None = None
    separation_bearing_stress: float | None = None
    bypass_stress: float = 0.0
    bypass_bearing_ratio: float | None = None
    event_u: np.ndarray | None = None
    event_bypass: np.ndarray | None = None

    DESCRIPTION = {**Result.DESCRIPTION,
                   "normalization": "hole-edge stresses and tractions divided by the bearing "
                                    "stress P / (2 R), P the pin load of the whole joint; "
                                    "bearing_stress, bypass_stress and fit_pressure in stress "
                                    "units; the channels' forces those of the modelled part"}

    def range_checks(self) -> list[tuple[str, float, float]]:
        return super().range_checks() + [("gap_error (of the clearance)", self.gap_error,
                                          GAP_ERROR_LIMIT)]

    def stress_at(self, points: np.ndarray) -> np.ndarray:
        """Plate stresses (n, 3) ``[s_x, s_y, t_xy]`` (stress units) at points (n, 2) of the plate."""
        pts = np.atleast_2d(np.asarray(points, float))
        return self.stresses_in(pts, np.ones(len(pts), int))

    def to_dict(self) -> dict:
        return {**super().to_dict(), "bearing_stress": self.bearing_stress,
                "contact_half_angle": self.contact_half_angle, "contact_arc": self.contact_arc,
                "contact_half_angle_bounds": self.contact_half_angle_bounds,
                "stick_half_angle": self.stick_half_angle,
                "stick_half_angle_bounds": self.stick_half_angle_bounds,
                "hole": self.hole.to_dict(), "peaks": self.hole.peaks(),
                "tractions": {k: np.asarray(v).tolist() for k, v in self.tractions.items()},
                "pair_states": [p.name for p in self.pair_states], "arcs": self.arcs,
                "net_section": self.net_section, "shear_out": self.shear_out,
                "max_tangential_offset": self.max_tangential_offset,
                "offset_over_radius": self.offset_over_radius, "gap_error": self.gap_error,
                "fit_pressure": self.fit_pressure,
                "separation_bearing_stress": self.separation_bearing_stress,
                "bypass_stress": self.bypass_stress, "bypass_bearing_ratio": self.bypass_bearing_ratio,
                "channels": channel_data(self.channels)}


def _interference(ps, share: float) -> dict:
    """``fit_pressure`` and ``separation_bearing_stress`` of :class:`PinResult` (empty without
    interference)."""
    if ps.install is None:
        return {}
    M = ps.problem.interface.line_matrix()
    m = len(M)
    fit = float(-(M @ ps.install.t[:m]).sum() / M.sum())
    rows = ps.solution.path
    closed = [np.frombuffer(r[5].encode(), np.uint8) != ord("O") for r in rows]
    opens = [i for i in range(len(rows) - 1) if (closed[i] & ~closed[i + 1]).any()]
    sep = float(rows[opens[0]][1][0] / share) if opens else None
    return {"fit_pressure": fit, "separation_bearing_stress": sep}


def solve_pin(case: PinCase, *, progress: Callable[[int, int], None] | None = None,
              events: bool = False) -> PinResult:
    """Solve one pin-loaded hole (see :class:`hybrid.PinCase`).

    Raises :class:`hybrid.ConvergenceError` if the contact iteration does not settle or the
    load cannot be carried, ``ValueError`` for invalid input. ``progress(k, n)``: called
    after load step ``k`` of ``n`` (:func:`hybrid.core.solve_problem`; not part of the case).
    ``events``: keep the displacement at every increment's end (``PinResult.event_u``).
    """
    timer = Timer()
    problem, path, lay = pin_problem(case)
    timer.lap("mesh")
    ps = solve_problem(problem, path, case.solver, timer, progress=progress, events=events)
    return _pin_result(case, problem, lay, ps, timer)


def solve_pins(cases, *, events: bool = False) -> list[PinResult]:
    """Solve pin cases that differ only in their ``load`` and ``bypass`` (a sweep over load
    paths, e.g. bypass/bearing ratios) on one mesh, one assembly, factorization and
    condensation (:func:`hybrid.core.solve_paths`; with a bypass channel if any case has
    bypass, at zero for those without); the shared phases' times are in the first result's
    stats. ``events`` as :func:`solve_pin`."""
    cases = list(cases)
    if not cases:
        raise ValueError("solve_pins needs at least one case")
    first = cases[0]
    for i, c in enumerate(cases):
        if not isinstance(c, PinCase):
            raise ValueError(f"case {i} is a {type(c).__name__}, not a PinCase")
        if c.with_(load=first.load, bypass=first.bypass) != first:
            raise ValueError(f"case {i} differs from case 0 in more than its load and bypass")
    timers = [Timer() for _ in cases]
    problem, _, lay = pin_problem(next((c for c in cases if any(c.bypass_targets)), first))
    timers[0].lap("mesh")
    paths = [discretize.load_path(describe(c), problem) for c in cases]
    problem = replace(problem, may_close=discretize.may_close(problem, paths))
    sols = solve_paths(problem, paths, first.solver, timers, events=events)
    # read off one by one, each solution's path arrays released after its read-off
    return [_pin_result(c, problem, lay, sols.pop(0), t) for c, t in zip(cases, timers)]


def _pin_result(case: PinCase, problem, lay: _Layout, ps, timer: Timer) -> PinResult:
    """The :class:`PinResult` of a solved pin problem (the read-off)."""
    sol = ps.solution
    pm = lay.pm
    m = len(pm.pairs)
    R = case.radius
    share = 2.0 * R * (1.0 if pm.full else 0.5)

    def channel(u, F):
        uy = u[lay.y_driver] if lay.y_driver is not None else 0.0
        Fy = F[lay.y_driver] if lay.y_driver is not None else 0.0
        return float(u[0]), float(uy), float(F[0]), float(Fy)

    load_path = np.array([(0.0, 0.0, 0.0, 0.0)] + [channel(r[0], r[1]) for r in sol.path])
    bearing = float(sol.F[0] / share)
    peak = float(load_path[:, 2].max() / share)
    bypass = float(sol.p[0]) if len(sol.p) else 0.0
    peak_bypass = max((abs(r[2][0]) for r in sol.path), default=0.0) if len(sol.p) else 0.0
    ref = bearing if bearing > 1e-9 * abs(peak) else peak   # an end unloaded or pushed back
    if not ref > 0.0:
        ref = peak_bypass                                    # bypass only: the pin not loaded
    if not ref > 0.0:
        raise ValueError("the pin never carried a load: no contact pair closed along the load path")
    raw = np.degrees(pm.theta)           # [0, 360) along the interface
    theta = _reported_angle(raw)
    states = np.asarray(sol.states)
    closed = states != PairState.OPEN
    if closed.any():
        ends = np.array([e.s for e in zone_ends(raw, closed, ~closed, -sol.t[:m],
                                                pair_gaps(problem, ps.u),
                                                period=360.0 if pm.full else None)])
        ends = _reported_angle(ends % 360.0) if len(ends) else theta[closed]
        arc = (float(ends.min()), float(ends.max()))
        half = float(np.abs(ends).max())
        last_closed = float(np.abs(theta[closed]).max())
        open_beyond = np.abs(theta[~closed])
        beyond = open_beyond > last_closed
        first_open = float(open_beyond[beyond].min()) if beyond.any() else 180.0
    else:
        arc, half, last_closed, first_open = (np.nan, np.nan), np.nan, np.nan, np.nan
    stick_end = NO_END
    if 0.0 < case.mu < math.inf:
        sticking, slipping = states == PairState.STICK, states == PairState.SLIP
        stick_end = farthest_end([e for e in zone_ends(raw, sticking, slipping,
                                                       -case.mu * sol.t[:m] - np.abs(sol.t[m:]),
                                                       period=360.0 if pm.full else None)
                                  if e.inner != e.outer], lambda s: _reported_angle(s % 360.0))
    # stresses of the plate on the hole edge
    X = pm.mesh.nodes
    sig = stress_at(pm.mesh, ps.assembly, ps.u, X[pm.pairs[:, 1]], pm.body == 1)
    # sigma_rr and tau_rt on the hole edge are the contact tractions themselves (the
    # multipliers: n = -e_r, tangent e_theta, so sigma_rr = t_n, tau_rt = -t_t), exact where
    # the recovered stresses are not; sigma_tt is recovered
    sigma_tt = polar_stress(sig, pm.theta)[:, 1] / ref
    hole = HoleDistribution(theta, sol.t[:m] / ref, -sol.t[m:] / ref, sigma_tt)
    tractions = {"theta": theta, "p": -sol.t[:m] / ref, "q": sol.t[m:] / ref}
    steps = []
    for end in sol.steps:
        ux, uy, Fx, Fy = channel(end.u, end.F)
        steps.append(PinStep.build(end, m, theta=theta, pin_u=(ux, uy), pin_force=(Fx, Fy)))
    P = 2.0 * R * ref
    W, e = case.width, case.edge_distance
    ys = np.linspace(R, 0.5 * W, 201)[1:-1]
    net = stress_at(pm.mesh, ps.assembly, ps.u, np.column_stack([np.zeros_like(ys), ys]),
                    pm.body == 1)[:, 0] / ref
    xs = np.linspace(0.0, e, 201)[1:-1]
    shear = stress_at(pm.mesh, ps.assembly, ps.u, np.column_stack([xs, np.full_like(xs, R)]),
                      pm.body == 1)[:, 2] / ref
    net_section = {"nominal": P / (W - 2 * R) / ref, "mean": float(trapezoid(net, ys) / (ys[-1] - ys[0])),
                   "peak": float(net.max()), "peak_y_over_R": float(ys[np.argmax(net)] / R)}
    shear_out = {"nominal": P / (2 * e) / ref,
                 "mean": float(trapezoid(np.abs(shear), xs) / (xs[-1] - xs[0]))}
    offset, s_max = closed_pair_offset(problem, ps.u, states)
    Rp = R - case.clearance
    gap_error = 0.5 * s_max ** 2 * (1 / Rp - 1 / R) / case.clearance if case.clearance > 0 else 0.0
    path_step = np.array([0] + [r[4] for r in sol.path])
    pair_states = tuple(PairState(v) for v in states)
    arcs = _arcs(theta, states, pm.full)
    assembly, u, stats, event_u = ps.assembly, ps.u, ps.stats, ps.event_u
    event_bypass = None if event_u is None else np.array(
        [0.0] + [float(r[2][0]) if len(r[2]) else 0.0 for r in sol.path])
    interference = _interference(ps, share)
    chans = channels(problem, sol)
    del ps, sol       # release the contact path's per-increment arrays inside the timed phase
    timer.lap("read-off")
    return PinResult(problem=problem, assembly=assembly, u=u, steps=tuple(steps),
                     load_path=load_path, path_step=path_step,
                     stats=Result.finish_stats(stats, timer.times), case=case, pin_mesh=pm,
                     bearing_stress=bearing, contact_half_angle=half, contact_arc=arc,
                     contact_half_angle_bounds=(last_closed, first_open),
                     stick_half_angle=stick_end[0], stick_half_angle_bounds=stick_end[1],
                     hole=hole, tractions=tractions,
                     pair_states=pair_states,
                     arcs=arcs, net_section=net_section, shear_out=shear_out,
                     max_tangential_offset=offset, offset_over_radius=s_max / R,
                     gap_error=gap_error, channels=chans, bypass_stress=bypass,
                     bypass_bearing_ratio=bypass / bearing if bearing > 0.0 else None,
                     event_u=event_u, event_bypass=event_bypass, **interference)
