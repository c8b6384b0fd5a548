"""A row of two pinned holes: the load share of two fasteners in one plate, driven by one rigid link.

A rectangular plate ``-length <= x <= pitch + edge_distance``, ``|y| <= width / 2`` with two
holes of radius R on the load axis: hole 1 at the origin (nearer the reacted edge x =
-length), hole 2 at ``(pitch, 0)`` (nearer the free edge). Pin k (radius ``R - c_k``, radial
clearance ``c_k >= 0``, friction ``mu_k``: its own contact interface, :class:`hybrid.Friction`)
is held in a rigid link: both pins' cores move together along +x (one driver channel,
``"link_x"``; on the full model ``"link_y"`` too, force free), so how the link's load splits
between the holes is an output (:attr:`TwoPinResult.load_share`).

Reference state: the pins sit concentric in the link, the link where the pin with the
smallest clearance touches its hole at theta = 0; pin k is then ``a_k = c_k - min(c)`` (its
take-up) short of its bearing point, its centre ``min(c)`` along +x from its hole's. A pin
whose take-up exceeds the link's motion carries nothing. Contact as in the pin scene:
node-to-node pairs on rays from each hole's centre with the linearised gap
``g0 + n . (u_pin - u_plate)`` (small displacements: take-ups, like the clearances, small
against R and the pair spacing). Half model about the load axis when the materials are
mirror symmetric about it (:class:`hybrid.Model`), else the full model. Only a load along
the axis is modelled.

Units: lengths in any unit, moduli in the matching stress unit; forces per unit thickness,
always of the whole joint (both halves). Stresses tension positive; at each hole edge the
polar components about that hole's centre (theta counter-clockwise from +x, degrees in
(-180, 180]), ``sigma_rr`` and ``tau_rt`` the contact tractions, ``sigma_tt`` recovered.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from ..case import (CaseData, Control, ElementFamily, Load, LoadSpec, Model, PinnedPlate, SolverOptions,
                    _check, _enum)
from ..contact import PairState, PathStep
from ..contact_edge import zone_ends
from ..core import Timer, channels, solve_problem
from ..materials import Material
from ..meshing import HOLE_CELLS
from ..problem import Axis, ContactInterface, ContactProblem, Friction
from .. import discretize
from ..description import (Arc, Boundary, BoundarySupport, Channel, ChannelStep, Extent, Interface,
                           Readout, Region, RigidCore, RigidDriver, SceneDescription, Segment, Site,
                           SupportKind)
from ..recovery import polar_stress, stress_at
from ..results import Result, StepState, channel_data, pair_gaps
from ..validate import integer, real
from .two_pin_mesh import TwoPinMesh, build_two_pin_mesh

__all__ = ["TwoPinMeshSpec", "TwoPinCase", "TwoPinResult", "HoleEdge", "solve_two_pin",
           "two_pin_problem", "MAX_CLEARANCE", "describe", "mesh_sites"]

#: Largest clearance / R: the pins' surface nodes sit on the rays of the hole nodes.
MAX_CLEARANCE = 0.25
#: The pins, in the row's order, and their interfaces' names.
PINS = ("pin_1", "pin_2")


@dataclass(frozen=True)
class TwoPinMeshSpec:
    """Mesh of the two-pin row: ``level`` 0 is the coarsest (96 cells round each hole), each
    level halves every cell; ``element``: the element family."""

    level: int = 2
    element: ElementFamily = ElementFamily.PS

    def __post_init__(self) -> None:
        object.__setattr__(self, "level", integer("mesh level", self.level, 0, 5))
        object.__setattr__(self, "element", _enum(ElementFamily, "mesh element", self.element))


def _pair(name: str, value, **checks) -> tuple[float, float]:
    _check(isinstance(value, (list, tuple)) and len(value) == 2,
           f"{name} needs one value per hole (2), got {value!r}")
    return tuple(real(f"{name} of hole {k + 1}", v, **checks) for k, v in enumerate(value))


@dataclass(frozen=True)
class TwoPinCase(PinnedPlate, CaseData):
    """Two pinned holes in a row, driven by one rigid link.

    ``plate``: its material (plane stress for a thin laminate); ``pin``: both pins' (default
    steel, E = 30, nu = 0.3, in the plate's idealisation). ``radius`` R of both holes,
    ``pitch`` p between their centres (>= 2.5 R), ``clearance`` (c_1, c_2) radial, >= 0, of hole
    1 (nearer the reacted edge) and hole 2, ``mu`` (mu_1, mu_2) their Coulomb coefficients (0
    frictionless, inf tied), plate ``width`` W, ``edge_distance`` e from hole 2's centre to the
    free edge, ``length`` L from hole 1's centre to the reacted edge (each of e, W / 2, L equal
    to p / 2 or larger by a hole cell). ``core``: the half-size of each pin's rigid core, as a
    fraction of its radius. ``load``: a :class:`hybrid.Load` or a list of :class:`hybrid.LoadStep`
    (``normal`` only): under force control the mean bearing stress P / (4 R) of the link's
    load P over both holes, under displacement control the link's displacement along +x.
    """

    plate: Material
    pin: Material | None = None
    radius: float = 1.0
    pitch: float = 6.0
    clearance: tuple = (0.0, 0.0)
    mu: tuple = (0.0, 0.0)
    width: float = 8.0
    edge_distance: float = 6.0
    length: float = 12.0
    model: Model = Model.AUTO
    core: float = 0.1
    mesh: TwoPinMeshSpec = field(default_factory=TwoPinMeshSpec)
    load: LoadSpec = field(default_factory=lambda: Load(Control.FORCE, 0.03))
    solver: SolverOptions = field(default_factory=SolverOptions)
    name: str = ""

    _MATERIALS = ("plate", "pin")
    _SPECS = {"mesh": TwoPinMeshSpec, "solver": SolverOptions}

    def __post_init__(self) -> None:
        self._check_pinned()
        R = self.radius
        c = _pair("clearance", self.clearance, nonnegative=True)
        _check(max(c) <= MAX_CLEARANCE * R, f"clearance {c!r} exceeds {MAX_CLEARANCE} R: the pin's "
               "surface nodes sit on the rays of the hole nodes; so small a pin is not meshed")
        object.__setattr__(self, "clearance", c)
        object.__setattr__(self, "mu", _pair("friction coefficient mu", self.mu, nonnegative=True,
                                             finite=False))
        for name in ("pitch", "width", "edge_distance", "length"):
            object.__setattr__(self, name, real(name, getattr(self, name), positive=True))
        _check(self.pitch >= 2.5 * R, f"pitch {self.pitch} must be at least 2.5 R = {2.5 * R}")
        S, h0 = 0.5 * self.pitch, 2 * math.pi * R / HOLE_CELLS
        for name, v in (("edge_distance", self.edge_distance), ("width / 2", 0.5 * self.width),
                        ("length", self.length)):
            _check(v == S or v >= S + h0, f"{name} = {v!r} must equal pitch / 2 = {S!r} or exceed "
                   f"it by one level-0 hole cell ({h0:.4g}): the holes' O-grid squares reach it")
        for i, st in enumerate(self.history):
            _check(st.tangential == 0.0, f"load step {i + 1} has a transverse load "
                   f"({st.tangential}): only a load along the row's axis is modelled")
            _check(st.normal >= 0.0, f"load step {i + 1} pulls the link back (normal {st.normal} "
                   "< 0): only bearing is modelled")

    @property
    def full_model(self) -> bool:
        """Whether the solver meshes both halves (see :class:`hybrid.Model`)."""
        return self._full(self.model)

    @property
    def take_up(self) -> tuple[float, float]:
        """Each pin's gap at theta = 0 in the reference state, ``c_k - min(c)`` (length)."""
        return tuple(ck - min(self.clearance) for ck in self.clearance)


def describe(case: TwoPinCase) -> SceneDescription:
    """The solver-neutral description of ``case`` (:mod:`hybrid.description`): the plate with
    ``hole_1`` at the origin and ``hole_2`` at ``(pitch, 0)``, pin k's surface (radius
    ``R - c_k`` about ``(x_k + min(c), 0)``) and rigid core, the link driving both cores
    (``link_x``; ``link_y`` on the full model), the interfaces ``pin_1`` and ``pin_2``."""
    R, p, c = case.radius, case.pitch, case.clearance
    L, e, W = case.length, case.edge_distance, case.width
    full = case.full_model
    turn, y0, d = (2.0 if full else 1.0) * math.pi, -0.5 * W if full else 0.0, min(c)
    boundaries = [Boundary("reacted edge", [Segment((-L, y0), (-L, 0.5 * W))]),
                  Boundary("free edge", [Segment((p + e, y0), (p + e, 0.5 * W))])]
    cores, interfaces = [], []
    for k, name in enumerate(PINS):
        xk, Rk = k * p, R - c[k]
        boundaries += [Boundary(f"hole_{k + 1}", [Arc((xk, 0.0), R, 0.0, turn)]),
                       Boundary(f"{name} surface", [Arc((xk + d, 0.0), Rk, 0.0, turn)])]
        cores.append(RigidCore(f"{name} core", name, (xk + d, 0.0), case.core * Rk))
        interfaces.append(Interface(name, f"{name} surface", f"hole_{k + 1}",
                                    Friction.of(case.mu[k]), c[k]))
    supports = [BoundarySupport("reacted edge", SupportKind.ROLLER_X)]
    channels = [Channel("link_x", Axis.X)]
    if full:
        supports.append(BoundarySupport(Site("reacted edge", (-L, 0.0)), SupportKind.ROLLER_Y))
        channels.append(Channel("link_y", Axis.Y))
    else:
        boundaries += [Boundary("plate symmetry", [Segment((-L, 0.0), (-R, 0.0)),
                                                   Segment((R, 0.0), (p - R, 0.0)),
                                                   Segment((p + R, 0.0), (p + e, 0.0))]),
                       Boundary("pin symmetry", [Segment((xk + d - (R - ck), 0.0),
                                                         (xk + d + R - ck, 0.0))
                                                 for xk, ck in zip((0.0, p), c)])]
        supports += [BoundarySupport(name, SupportKind.ROLLER_Y) for name in
                     ("plate symmetry", "pin symmetry", *(core.name for core in cores))]
    share = 4.0 * R * (1.0 if full else 0.5)    # link force of the modelled part / (P / 4R)
    path = []
    for st in case.history:
        target = st.normal * (share if st.control is Control.FORCE else 1.0)
        path.append(ChannelStep(st.control, {"link_x": target, **({"link_y": 0.0} if full else {})}))
    return SceneDescription(
        "two_pin", Extent.FULL if full else Extent.HALF,
        () if full else ("plate symmetry", "pin symmetry"),
        tuple(Region(name, case.pin, (f"{name} surface",)) for name in PINS)
        + (Region("plate", case.plate, ("reacted edge", "free edge", "hole_1", "hole_2")
                  + (() if full else ("plate symmetry",))),),
        tuple(boundaries), tuple(supports),
        (RigidDriver("link", [core.name for core in cores], channels),), (), tuple(interfaces),
        tuple(path),
        Readout(("pin_loads", "load_share", "holes", "channels", "mean_bearing_stress"),
                TwoPinResult.DESCRIPTION["normalization"],
                "tension positive; theta degrees about each hole's centre from +x, "
                "counter-clockwise"),
        tuple(cores))


def mesh_sites(case: TwoPinCase) -> tuple[TwoPinMesh, dict]:
    """The two-pin mesh of ``case`` and its nodes on the described boundaries and cores, by
    name (:mod:`hybrid.discretize`)."""
    c = case.clearance
    tm = build_two_pin_mesh(case.radius, c, (min(c),) * 2, case.pitch, case.width,
                            case.edge_distance, case.length, full=case.full_model,
                            level=case.mesh.level, core=case.core)
    sites = {"reacted edge": tm.reacted_edge, "free edge": tm.free_edge,
             "plate symmetry": tm.symmetry_plate, "pin symmetry": tm.symmetry_pins}
    for k, name in enumerate(PINS):
        sites.update({f"hole_{k + 1}": tm.pairs[k][:, 1], f"{name} surface": tm.pairs[k][:, 0],
                      f"{name} core": tm.cores[k]})
    return tm, sites


def two_pin_problem(case: TwoPinCase) -> tuple[ContactProblem, list[PathStep], TwoPinMesh]:
    """The core's problem and load path for ``case``, from its description (:func:`describe`):
    one interface per hole, the link a driver on both pins' cores."""
    desc = describe(case)
    R = case.radius
    tm, sites = mesh_sites(case)
    th = tm.theta
    radial = np.column_stack([np.cos(th), np.sin(th)])
    tangent = np.column_stack([-np.sin(th), np.cos(th)])
    interfaces = tuple(
        ContactInterface(pairs=tm.pairs[k], normal=-radial, tangent=tangent, s=R * th,
                         gap=tm.gaps[k], friction=itf.friction, name=itf.name,
                         period=2 * np.pi * R if tm.full else None)
        for k, itf in enumerate(desc.interfaces))
    materials = np.array([case.pin, case.plate], dtype=object)[tm.body]
    mesh = tm.mesh
    problem = ContactProblem(mesh, materials, tm.body, case.mesh.element.value, interfaces,
                             discretize.supports(desc, sites, mesh),
                             discretize.drivers(desc, sites, mesh))
    path = discretize.load_path(desc, problem)
    return replace(problem, may_close=discretize.may_close(problem, [path])), path, tm


@dataclass(frozen=True, eq=False)
class HoleEdge:
    """One hole's edge at its contact pairs: ``theta`` (degrees in (-180, 180] about the hole's
    centre, the pairs' order), ``sigma_rr`` and ``tau_rt`` (the contact tractions, zero off the
    contact arc) and ``sigma_tt`` (the hoop stress, recovered at the nodes), all divided by the
    joint's mean bearing stress P / (4 R); ``contact_arc`` (from, to) degrees, the contact zone's
    ends located between the pairs (:func:`hybrid.contact_edge.zone_ends`), NaN if the hole
    carries nothing; ``pair_states``."""

    theta: np.ndarray
    sigma_rr: np.ndarray
    tau_rt: np.ndarray
    sigma_tt: np.ndarray
    contact_arc: tuple
    pair_states: tuple

    def to_dict(self) -> dict:
        return {"theta": self.theta, "sigma_rr": self.sigma_rr, "tau_rt": self.tau_rt,
                "sigma_tt": self.sigma_tt, "contact_arc": self.contact_arc,
                "pair_states": [p.name for p in self.pair_states]}


@dataclass(frozen=True, eq=False)
class TwoPinResult(Result):
    """The two-pin row solved.

    * ``channels``: the link's load channels by name (``"link_x"``, on the full model also
      ``"link_y"``; :class:`hybrid.core.DriverChannel`: ``.u`` its displacement, ``.F`` the
      force on the whole joint, and their paths).
    * ``pin_loads`` (P_1, P_2): each pin's bearing load along +x (force per unit thickness,
      whole joint), the resultant of its interface's contact tractions; ``load_share``
      P_k / (P_1 + P_2); ``bearing_stress`` P_k / (2 R); ``mean_bearing_stress`` P / (4 R).
    * ``holes``: one :class:`HoleEdge` per hole (stresses / the mean bearing stress).
    * ``load_path`` (n, 2): link u_x and the link's force F_x on the whole joint, at the start
      and at the end of every increment.
    """

    channels: dict
    pin_loads: tuple
    load_share: tuple
    bearing_stress: tuple
    mean_bearing_stress: float
    holes: tuple

    DESCRIPTION = {**Result.DESCRIPTION,
                   "normalization": "hole-edge stresses divided by the mean bearing stress "
                                    "P / (4 R), P the link's load; pin_loads, bearing_stress and "
                                    "the channels' forces of the whole joint (both halves)",
                   "theta": "degrees about each hole's centre from the load axis +x, "
                            "counter-clockwise"}

    def stress_at(self, points: np.ndarray) -> np.ndarray:
        """Plate stresses (n, 3) ``[s_x, s_y, t_xy]`` at points (n, 2) of the plate."""
        pts = np.atleast_2d(np.asarray(points, float))
        return self.stresses_in(pts, np.ones(len(pts), int))

    def to_dict(self) -> dict:
        return {**super().to_dict(), "pin_loads": self.pin_loads, "load_share": self.load_share,
                "bearing_stress": self.bearing_stress,
                "mean_bearing_stress": self.mean_bearing_stress,
                "channels": channel_data(self.channels),
                "holes": [h.to_dict() for h in self.holes]}


def _reported_angle(theta_deg: np.ndarray) -> np.ndarray:
    return np.where(theta_deg > 180.0, theta_deg - 360.0, theta_deg)


def solve_two_pin(case: TwoPinCase, *,
                  progress: Callable[[int, int], None] | None = None) -> TwoPinResult:
    """Solve the two-pin row (see :class:`hybrid.TwoPinCase`).

    Raises :class:`hybrid.ConvergenceError` if the contact iteration does not settle or the
    load cannot be carried, ``ValueError`` for invalid input. ``progress(k, n)``: called
    after load step ``k`` of ``n`` (not part of the case).
    """
    timer = Timer()
    problem, path, tm = two_pin_problem(case)
    timer.lap("mesh")
    ps = solve_problem(problem, path, case.solver, timer, progress=progress)
    sol, R = ps.solution, case.radius
    whole = 1.0 if tm.full else 2.0           # modelled part -> whole joint
    slices = problem.interface_slices()
    m = problem.interface.m
    M = problem.interface.line_matrix()
    t_n, t_t = sol.t[:m], sol.t[m:]
    # the force of pin k on the plate: the weighted tractions along the normals and tangents
    fx = problem.interface.normal[:, 0] * (M @ t_n) + problem.interface.tangent[:, 0] * (M @ t_t)
    loads = tuple(float(whole * fx[slices[name]].sum()) for name in PINS)
    total = loads[0] + loads[1]
    if not total > 0.0:
        raise ValueError("the pins never carried a load: no contact pair is closed at the end "
                         "of the load path")
    mean = total / (4.0 * R)
    raw = np.degrees(tm.theta)
    theta = _reported_angle(raw)
    states = np.asarray(sol.states)
    gaps = pair_gaps(problem, ps.u)
    X = tm.mesh.nodes
    holes = []
    for name, pairs in zip(PINS, tm.pairs):
        sl = slices[name]
        closed = states[sl] != PairState.OPEN
        if closed.any():
            ends = np.array([e.s for e in zone_ends(raw, closed, ~closed, -t_n[sl], gaps[sl],
                                                    period=360.0 if tm.full else None)])
            ends = _reported_angle(ends % 360.0) if len(ends) else theta[closed]
            arc = (float(ends.min()), float(ends.max()))
        else:
            arc = (np.nan, np.nan)
        sig = stress_at(tm.mesh, ps.assembly, ps.u, X[pairs[:, 1]], tm.body == 1)
        holes.append(HoleEdge(theta, t_n[sl] / mean, -t_t[sl] / mean,
                              polar_stress(sig, tm.theta)[:, 1] / mean, arc,
                              tuple(PairState(v) for v in states[sl])))
    chans = channels(problem, sol)
    chans = {n: type(ch)(n, ch.u_path, whole * ch.F_path) for n, ch in chans.items()}
    load_path = np.column_stack([chans["link_x"].u_path, chans["link_x"].F_path])
    steps = tuple(StepState.build(end, m) for end in sol.steps)
    path_step = np.array([0] + [r[4] for r in sol.path])
    assembly, u, stats = ps.assembly, ps.u, ps.stats
    del ps, sol
    timer.lap("read-off")
    return TwoPinResult(case=case, problem=problem, assembly=assembly, u=u, steps=steps,
                        load_path=load_path, path_step=path_step,
                        stats=Result.finish_stats(stats, timer.times), channels=chans,
                        pin_loads=loads, load_share=(loads[0] / total, loads[1] / total),
                        bearing_stress=(loads[0] / (2 * R), loads[1] / (2 * R)),
                        mean_bearing_stress=mean, holes=tuple(holes))
