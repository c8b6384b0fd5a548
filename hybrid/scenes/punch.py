"""The paper's scene: an elastic punch pressed into an orthotropic block (Fig. 1).

Half model by symmetry about x = 0 (the paper's Fig. 1), or the full, mirrored model for
off-axis plies and tangential loads. The punch occupies ``0 <= x <= w, 0 <= y <= punch_height``
and the block ``0 <= x <= block_width, -block_depth <= y <= 0``; they touch along
``y = 0, 0 <= x <= w`` (node-to-node pairs, moderate sliding). Lengths are in any unit (the
paper's cases use w = 1), moduli in the matching stress unit (10^6 psi for the paper's cases).
Stresses are tension positive; the punch is pressed in -y.

This module builds the scene's :class:`hybrid.problem.ContactProblem` (supports, the rigid
platen or the pressure on the punch top, the contact interface with its initial gaps) and
its load path, calls the core, and reads the result off in the scene's terms.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, fields
from enum import Enum
from typing import Callable

import numpy as np

from ..validate import integer, real
from ..case import (CaseData, Control, ElementFamily, Load, LoadSpec, Model,
                    SolverOptions, _check, _enum)
from ..contact import PairState, PathStep
from ..core import Timer, channels, solve_problem
from ..materials import STEEL, Material
from ..recovery import stress_at
from ..problem import Axis, ContactInterface, ContactProblem, Friction, Monitor
from .. import discretize
from ..description import (Boundary as DescribedBoundary, BoundarySupport, Channel, ChannelStep, Extent,
                           Interface, Readout, Region, RigidDriver, SceneDescription, Segment, Site,
                           SupportKind, Traction)
from ..contact_edge import NO_END, farthest_end, zone_ends
from ..results import Result, StepState, channel_data, pair_gaps, segment_lengths
from .punch_mesh import PunchMesh, build_punch_mesh

__all__ = ["ProfileKind", "Profile", "Geometry", "MeshSpec", "BlockBottom", "FarSide", "PunchTop",
           "Boundary", "PunchCase", "SurfaceDistribution", "PunchStep", "PunchResult",
           "solve_punch", "punch_problem", "describe", "mesh_sites"]


class ProfileKind(str, Enum):
    """Shape of the punch face (entered as an initial normal gap per node pair)."""

    FLAT = "flat"
    ROUNDED = "rounded"
    CYLINDER = "cylinder"


@dataclass(frozen=True)
class Profile:
    """Punch face profile.

    ``FLAT``: the paper's flat punch (``radius`` unused, must be 0).
    ``ROUNDED``: flat for ``x <= w - radius``, then a circular arc of ``radius`` to the edge.
    ``CYLINDER``: a circular face of ``radius >= w`` (Hertz-like contact that grows with load).
    """

    kind: ProfileKind = ProfileKind.FLAT
    radius: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "kind", _enum(ProfileKind, "profile kind", self.kind))
        if self.kind is ProfileKind.FLAT:
            r = real("profile radius", self.radius)
            _check(r == 0.0, f"a flat profile takes no radius, got {self.radius!r}")
        else:
            r = real("profile radius", self.radius, positive=True)
        object.__setattr__(self, "radius", r)

    def gap(self, x: np.ndarray, w: float) -> np.ndarray:
        """Initial gap (length, >= 0) between the punch face and the block surface at x."""
        x = np.abs(np.asarray(x, float))
        if self.kind is ProfileKind.FLAT:
            return np.zeros_like(x)
        if self.kind is ProfileKind.ROUNDED:
            _check(self.radius <= w, f"edge radius {self.radius} exceeds the half-width {w}")
            s = np.clip(x - (w - self.radius), 0.0, None)
            return self.radius - np.sqrt(np.clip(self.radius ** 2 - s ** 2, 0.0, None))
        _check(self.radius >= w, f"cylinder radius {self.radius} is smaller than the half-width {w}")
        return self.radius - np.sqrt(self.radius ** 2 - x ** 2)


@dataclass(frozen=True)
class Geometry:
    """Lengths of the model (same unit as ``half_width``); ``block_width`` is measured from
    the symmetry line x = 0 (the full model spans ``-block_width <= x <= block_width``).

    The block defaults to 64 w x 64 w: for the shear-soft orthotropic blocks (G/E ~ 0.02)
    the surface pressure of a 16 w block still differs from the half-space by ~3 % (see
    ``tests/test_punch.py::test_block_size_independence``); the graded mesh makes the
    large block cheap (~10 % more dofs than 8 w).
    """

    half_width: float = 1.0
    punch_height: float = 2.0
    block_width: float = 64.0
    block_depth: float = 64.0
    model: Model = Model.AUTO

    def __post_init__(self) -> None:
        object.__setattr__(self, "model", _enum(Model, "geometry model", self.model))
        for f in fields(self):
            if f.name != "model":
                object.__setattr__(self, f.name, real(f.name, getattr(self, f.name), positive=True))
        _check(self.block_width > self.half_width,
               f"block_width {self.block_width} must exceed the punch half-width {self.half_width}")


@dataclass(frozen=True)
class MeshSpec:
    """Mesh of the punch model.

    ``level`` 0 is a mesh close to the paper's (71 punch and 273 block cells, 822 dofs; the
    paper had 50 + 206 cells, 684 dofs); each level halves every cell edge (level 1: 3012
    dofs, the default, resolves the surface pressure to ~1 %; level 4: 176k dofs).
    ``grading`` is the size ratio of neighbouring cells toward the punch edge (the paper's
    mesh halves cell sizes, ratio 2); the smallest level-0 cell at the edge is
    ``w / 2**edge_cells``.
    """

    level: int = 1
    element: ElementFamily = ElementFamily.PS
    grading: float = 2.0
    edge_cells: int = 7

    def __post_init__(self) -> None:
        object.__setattr__(self, "element", _enum(ElementFamily, "mesh element", self.element))
        object.__setattr__(self, "level", integer("mesh level", self.level, 0, 8))
        object.__setattr__(self, "grading", real("mesh grading", self.grading, lo=1.0, hi=4.0))
        object.__setattr__(self, "edge_cells", integer("edge_cells", self.edge_cells, 1, 20))


class BlockBottom(str, Enum):
    """Support of the block's bottom face: ``CLAMPED`` (u = 0, the default) or ``ROLLERS`` (u_y = 0)."""

    CLAMPED = "clamped"
    ROLLERS = "rollers"


class FarSide(str, Enum):
    """The block's far side x = +-block_width: on ``ROLLERS`` (u_x = 0, the default) or ``FREE``."""

    ROLLERS = "rollers"
    FREE = "free"


class PunchTop(str, Enum):
    """The punch top: a rigid ``PLATEN`` (all top nodes share u_y, the default; u_x free unless
    a tangential load ties it too) or a uniform ``PRESSURE`` (force control only)."""

    PLATEN = "platen"
    PRESSURE = "pressure"


@dataclass(frozen=True)
class Boundary:
    """Boundary conditions of the punch model (see :class:`BlockBottom`, :class:`FarSide`,
    :class:`PunchTop`)."""

    bottom: BlockBottom = BlockBottom.CLAMPED
    far_side: FarSide = FarSide.ROLLERS
    top: PunchTop = PunchTop.PLATEN

    def __post_init__(self) -> None:
        object.__setattr__(self, "bottom", _enum(BlockBottom, "boundary bottom", self.bottom))
        object.__setattr__(self, "far_side", _enum(FarSide, "boundary far_side", self.far_side))
        object.__setattr__(self, "top", _enum(PunchTop, "boundary top", self.top))


@dataclass(frozen=True)
class PunchCase(CaseData):
    """One punch/contact problem.

    ``block``: the composite half-space material; ``punch``: the indentor (default steel,
    E = 30e6 psi, nu = 0.3). ``mu``: Coulomb friction coefficient (>= 0; ``math.inf``
    means bonded, full stick). ``load``: a :class:`hybrid.Load` (one proportional step from
    zero) or a history, a list of :class:`hybrid.LoadStep`: under force control ``normal`` is
    the average pressure on the punch face (P / face width, > 0 pressing) and ``tangential``
    the average shear traction on it (Q / face width, along +x); under displacement control
    the platen's displacements (``normal`` downward, ``tangential`` along +x). A tangential
    load needs the full model (``geometry.model`` auto picks it). The other fields are the
    specs of this module.
    """

    block: Material
    punch: Material = STEEL
    mu: float = 0.0
    geometry: Geometry = field(default_factory=Geometry)
    profile: Profile = field(default_factory=Profile)
    mesh: MeshSpec = field(default_factory=MeshSpec)
    boundary: Boundary = field(default_factory=Boundary)
    load: LoadSpec = field(default_factory=Load)
    solver: SolverOptions = field(default_factory=SolverOptions)
    name: str = ""

    _MATERIALS = ("block", "punch")
    _SPECS = {"geometry": Geometry, "profile": Profile, "mesh": MeshSpec, "boundary": Boundary,
              "solver": SolverOptions}

    def __post_init__(self) -> None:
        self._check_fields()
        object.__setattr__(self, "mu", real("friction coefficient mu", self.mu, nonnegative=True,
                                            finite=False))
        tangential = [i for i, st in enumerate(self.history) if st.tangential != 0.0]
        if self.geometry.model is Model.HALF:
            _check(self.mirror_symmetric,
                   f"fiber angles (block {self.block.angle} deg, punch {self.punch.angle} deg) "
                   "couple normal and shear stress, so the problem is not symmetric about x = 0 "
                   "and the half model does not apply; use geometry model 'full' or 'auto'")
            _check(not tangential, f"load step {tangential[0] + 1 if tangential else 0} has a "
                   "tangential load, which breaks the symmetry about x = 0; use geometry model "
                   "'full' or 'auto'")
        for i, st in enumerate(self.history):
            # Coulomb pair by pair bounds the punch's tangential force by mu times its normal
            # one; a step that ends inside the cone stays inside it (the cone is convex)
            _check(st.control is not Control.FORCE or st.tangential == 0.0
                   or abs(st.tangential) <= self.mu * st.normal,
                   f"load step {i + 1}: tangential load {st.tangential:.6g} exceeds mu times the "
                   f"normal load, {self.mu:g} * {st.normal:.6g} = {self.mu * st.normal:.6g}: "
                   "under force control no equilibrium exists (gross sliding without bound)")
        if self.boundary.top is PunchTop.PRESSURE:
            for i, st in enumerate(self.history):
                _check(st.control is Control.FORCE,
                       f"load step {i + 1} is under displacement control, but a pressure-loaded "
                       "punch top (boundary top = 'pressure') takes force control only")
        if self.profile.kind is not ProfileKind.FLAT:
            self.profile.gap(np.array([self.geometry.half_width]), self.geometry.half_width)

    @property
    def full_model(self) -> bool:
        """Whether the solver meshes both halves (see :class:`hybrid.Model`)."""
        return self._full(self.geometry.model)

    @property
    def face_width(self) -> float:
        """Width of the punch face in the model: w (half model) or 2 w (full model)."""
        return self.geometry.half_width * (2.0 if self.full_model else 1.0)


# --------------------------------------------------------------------------- problem


@dataclass(frozen=True, eq=False)
class _Layout:
    """How the scene's quantities sit in the problem: the punch mesh, the index of the y and
    x platen channels among the drivers (or None), the pressure and shear load channels (or
    None), the monitors of the top's mean u_x, u_y (or None)."""

    pm: PunchMesh
    y_driver: int | None
    x_driver: int | None
    pressure: int | None
    shear: int | None
    monitor_x: int | None
    monitor_y: int | None


def describe(case: PunchCase) -> SceneDescription:
    """The solver-neutral description of ``case`` (:mod:`hybrid.description`): the punch
    ``|x| <= w, 0 <= y <= punch_height`` on the block ``|x| <= block_width, -block_depth <= y
    <= 0`` (x >= 0 on the half model), the platen channels ``platen_y`` (+ ``platen_x`` with a
    tangential load) or the ``top_pressure`` (+ ``top_shear``) tractions with force-free
    anchors, the interface ``contact`` (punch face on block face)."""
    g, bc = case.geometry, case.boundary
    w, H, B, D = g.half_width, g.punch_height, g.block_width, g.block_depth
    full = case.full_model
    x0, b0 = (-w, -B) if full else (0.0, 0.0)
    sides = [Segment((B, -D), (B, 0.0))] + ([Segment((-B, 0.0), (-B, -D))] if full else [])
    free = [Segment((w, 0.0), (B, 0.0))] + ([Segment((-B, 0.0), (-w, 0.0))] if full else [])
    punch_sides = [Segment((w, 0.0), (w, H))] + ([Segment((-w, H), (-w, 0.0))] if full else [])
    boundaries = [DescribedBoundary("punch top", [Segment((x0, H), (w, H))]),
                  DescribedBoundary("punch face", [Segment((x0, 0.0), (w, 0.0))]),
                  DescribedBoundary("punch side", punch_sides),
                  DescribedBoundary("block face", [Segment((x0, 0.0), (w, 0.0))]),
                  DescribedBoundary("block free surface", free),
                  DescribedBoundary("block bottom", [Segment((b0, -D), (B, -D))]),
                  DescribedBoundary("block side", sides)]
    if not full:
        boundaries.append(DescribedBoundary("symmetry line", [Segment((0.0, -D), (0.0, H))]))
    supports = [BoundarySupport("block bottom", SupportKind.FIXED if bc.bottom is BlockBottom.CLAMPED
                                else SupportKind.ROLLER_Y)]
    if bc.far_side is FarSide.ROLLERS:
        supports.append(BoundarySupport("block side", SupportKind.ROLLER_X))
    if not full:
        supports.append(BoundarySupport("symmetry line", SupportKind.ROLLER_X))
    elif bc.bottom is BlockBottom.ROLLERS and bc.far_side is FarSide.FREE:
        supports.append(BoundarySupport(Site("block bottom", (0.0, -D)), SupportKind.ROLLER_X))
    anchor = Site("punch top", (0.0, H))
    tangential = case.tangential
    drivers, tractions = [], []
    if bc.top is PunchTop.PLATEN:
        drivers.append(RigidDriver("platen", ["punch top"], [Channel("platen_y", Axis.Y)] + (
            [Channel("platen_x", Axis.X)] if tangential else [])))
    else:
        tractions.append(Traction("top_pressure", "punch top", (0.0, -1.0)))
        if full:
            drivers += [RigidDriver(f"punch anchor y {side}", [Site("punch top", (x, H))],
                                    [Channel(f"punch_anchor_y_{side}", Axis.Y, Control.FORCE)])
                        for side, x in (("left", -w), ("right", w))]
        else:
            drivers.append(RigidDriver("punch anchor y", [anchor],
                                       [Channel("punch_anchor_y", Axis.Y, Control.FORCE)]))
        if tangential:
            tractions.append(Traction("top_shear", "punch top", (1.0, 0.0)))
            drivers.append(RigidDriver("punch anchor x", [anchor],
                                       [Channel("punch_anchor_x", Axis.X, Control.FORCE)]))
    if full and not tangential:
        supports.append(BoundarySupport(anchor, SupportKind.ROLLER_X))
    width = case.face_width
    path = []
    for st in case.history:
        scale = width if st.control is Control.FORCE else 1.0
        if bc.top is PunchTop.PLATEN:
            targets = {"platen_y": -st.normal * scale}
            if tangential:
                targets["platen_x"] = st.tangential * scale
        else:
            targets = {"top_pressure": st.normal}
            if tangential:
                targets["top_shear"] = st.tangential
        path.append(ChannelStep(st.control, targets))
    return SceneDescription(
        "punch", Extent.FULL if full else Extent.HALF, () if full else ("symmetry line",),
        (Region("punch", case.punch, ("punch top", "punch face", "punch side")),
         Region("block", case.block, ("block face", "block free surface", "block bottom",
                                      "block side"))),
        tuple(boundaries), tuple(supports), tuple(drivers), tuple(tractions),
        (Interface("contact", "punch face", "block face", Friction.of(case.mu)),), tuple(path),
        Readout(("surface", "tractions", "sigma_av", "s", "P", "pair_states", "slide_fraction"),
                PunchResult.DESCRIPTION["normalization"],
                "tension positive; the punch presses in -y (F_y < 0 presses)"))


def mesh_sites(case: PunchCase) -> tuple[PunchMesh, dict]:
    """The punch mesh of ``case`` and its nodes on the described boundaries, by name
    (:mod:`hybrid.discretize`)."""
    pm = build_punch_mesh(case)
    top = pm.punch_top
    return pm, {"punch top": top[np.argsort(pm.mesh.nodes[top, 0])], "punch face": pm.pairs[:, 0],
                "block face": pm.pairs[:, 1], "block bottom": pm.block_bottom,
                "block side": pm.block_side, "symmetry line": pm.symmetry}


def punch_problem(case: PunchCase) -> tuple[ContactProblem, list[PathStep], _Layout]:
    """The core's problem and load path for ``case`` (supports, platen, interface, steps), from
    its description (:func:`describe`)."""
    desc = describe(case)
    pm, sites = mesh_sites(case)
    mesh, top = pm.mesh, pm.punch_top
    drivers = discretize.drivers(desc, sites, mesh)
    loads = discretize.loads(desc, sites, mesh)
    driven = {d.name: j for j, d in enumerate(drivers)}
    loaded = {ld.name: j for j, ld in enumerate(loads)}
    monitors = []
    if "platen_y" not in driven:
        monitors.append(Monitor("top mean u_y", _mean_weights(mesh.ndofs, top, Axis.Y)))
    if "platen_x" not in driven:
        monitors.append(Monitor("top mean u_x", _mean_weights(mesh.ndofs, top, Axis.X)))
    watched = {mo.name: j for j, mo in enumerate(monitors)}
    m = len(pm.pairs)
    x = pm.contact_x
    (itf,) = desc.interfaces
    interface = ContactInterface(
        pairs=pm.pairs, normal=np.tile([0.0, 1.0], (m, 1)), tangent=np.tile([1.0, 0.0], (m, 1)),
        s=x, gap=case.profile.gap(x, case.geometry.half_width), friction=itf.friction,
        name=itf.name)
    materials = np.array([case.punch, case.block], dtype=object)[pm.body]
    problem = ContactProblem(mesh, materials, pm.body, case.mesh.element.value, interface,
                             discretize.supports(desc, sites, mesh), drivers, loads, tuple(monitors))
    layout = _Layout(pm, driven.get("platen_y"), driven.get("platen_x"), loaded.get("top_pressure"),
                     loaded.get("top_shear"), watched.get("top mean u_x"),
                     watched.get("top mean u_y"))
    return problem, discretize.load_path(desc, problem), layout


def _mean_weights(ndofs: int, nodes: np.ndarray, axis: Axis) -> np.ndarray:
    w = np.zeros(ndofs)
    w[2 * nodes + axis] = 1.0 / len(nodes)
    return w


# --------------------------------------------------------------------------- results


@dataclass(frozen=True, eq=False)
class SurfaceDistribution:
    """Stresses on the block's contact surface y = 0, normalized by sigma_AV.

    ``x``: positions x / w (increasing, 0 ... 1; -1 ... 1 for the full model); ``sigma_y``,
    ``sigma_x``, ``tau_xy``: the block's stresses there divided by ``sigma_AV`` (the mean
    sigma_y on the punch top, negative under compression), so a compressive contact pressure
    gives sigma_y > 0.
    """

    x: np.ndarray
    sigma_y: np.ndarray
    sigma_x: np.ndarray
    tau_xy: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.x)
        for name in ("x", "sigma_y", "sigma_x", "tau_xy"):
            a = np.asarray(getattr(self, name), float)
            if a.shape != (n,):
                raise ValueError(f"surface array {name} has shape {a.shape}, expected ({n},)")
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    def to_dict(self) -> dict:
        return {k: getattr(self, k).tolist() for k in ("x", "sigma_y", "sigma_x", "tau_xy")}


@dataclass(frozen=True, eq=False)
class PunchStep(StepState):
    """The state at the end of a load step, in the punch's terms: ``x`` (x/w) of the pairs;
    ``platen_u`` (u_x, u_y) the platen's (or the top's mean) displacement and
    ``platen_force`` (F_x, F_y) the force on the punch top (per unit thickness, global axes:
    F_y < 0 presses)."""

    x: np.ndarray
    platen_u: tuple
    platen_force: tuple


def _platen(width: float, lay: _Layout, u, F, p, mon):
    """(u_x, u_y, F_x, F_y) of the platen from the channel values of one state (``width``:
    the face width of the model)."""
    ux = u[lay.x_driver] if lay.x_driver is not None else mon[lay.monitor_x]
    uy = u[lay.y_driver] if lay.y_driver is not None else mon[lay.monitor_y]
    Fy = F[lay.y_driver] if lay.y_driver is not None else -p[lay.pressure] * width
    if lay.x_driver is not None:
        Fx = F[lay.x_driver]
    else:
        Fx = p[lay.shear] * width if lay.shear is not None else 0.0
    return float(ux), float(uy), float(Fx), float(Fy)


@dataclass(frozen=True, eq=False)
class PunchResult(Result):
    """Everything a user reads off one punch solve.

    Units: the case's length and stress units; stresses tension positive; forces per unit
    thickness on the modelled part (half or full model).

    * ``s``, ``P``: the final downward platen displacement and downward load on the model.
    * ``sigma_av``: mean sigma_y on the punch top at the end (= -P / w on the half model,
      -P / (2 w) on the full one; negative in compression). ``sigma_ref``: what the surface
      and traction values are divided by: ``sigma_av``, or if the path ends unloaded the
      extreme sigma_av along it.
    * ``surface``: block stresses on y = 0 at the contact pairs, normalized by sigma_ref
      (element stresses evaluated at the nodes, averaged over the adjacent cells).
    * ``tractions``: dict with ``x`` (x/w) and ``t_n`` (= sigma_y), ``t_t`` (= tau_xy), the
      contact multipliers at the pairs, normalized by sigma_ref; ``gap`` (weighted normal gap,
      length^2) and ``slip_direction`` (+-1 for slipping pairs, else 0).
    * ``pair_states``: ``PairState`` per pair (OPEN, STICK, SLIP), ordered by x.
    * ``slide_fraction``: slide length / contact width (segments touching a sliding pair
      count as sliding); ``paper_ratio``: 100 * slide / stick, the paper's Table 2 column.
    * ``contact_half_width`` (x/w): the farthest contact end of a curved profile, located
      between the pairs from the pressure's square-root decay and the gap's 3/2-power opening
      (:func:`hybrid.contact_edge.zone_ends`), and ``contact_half_width_bounds`` the |x|/w of
      its last closed and first open pair; NaN for the flat punch, whose pressure is singular
      at the corner, where its contact ends. ``stick_half_width`` (x/w) and its bounds (last
      sticking, first slipping pair): the farthest stick-zone end next to a slipping pair,
      from the friction slack ``mu p - |q|`` of the sticking pairs (a square root near a
      Cattaneo-Mindlin stick-zone end); NaN where no sticking pair neighbours a slipping one.
    * ``steps``: one :class:`PunchStep` per load step; ``load_path`` (n, 4): platen u_x, u_y,
      F_x, F_y at the start and after every increment (see :class:`PunchStep` for signs).
    * ``channels``: the load channels by name (:func:`describe`: ``platen_y``, ``platen_x``;
      ``top_pressure``, ``top_shear`` and the force-free anchors of a pressure-loaded top);
      :class:`hybrid.core.DriverChannel` ``.u`` / ``.F`` (length, force on the modelled part
      along the channel's axis), :class:`hybrid.core.LoadChannel` ``.p`` (stress), with paths.
    * ``stats``: sizes, increments, iterations, wall time per phase (s).
    """

    punch_mesh: PunchMesh
    s: float
    P: float
    sigma_av: float
    sigma_ref: float
    surface: SurfaceDistribution
    tractions: dict
    pair_states: tuple
    slide_fraction: float
    paper_ratio: float
    contact_half_width: float
    contact_half_width_bounds: tuple
    stick_half_width: float
    stick_half_width_bounds: tuple
    channels: dict

    DESCRIPTION = {
        **Result.DESCRIPTION,
        "normalization": "surface and tractions (t_n, t_t) are divided by sigma_ref (= sigma_av, "
                         "the mean sigma_y on the punch top, < 0 in compression, or the extreme "
                         "one along the path if it ends unloaded), so a contact pressure is > 0; "
                         "x is x / w; steps' t_n, t_t are in stress units",
        "load_path": "rows: platen u_x, u_y (length), F_x, F_y (force on the punch top, F_y < 0 "
                     "presses) at the start and after every increment; path_step: the load step "
                     "of each row",
        "model": "half model (x >= 0) or full model; forces are those of the modelled part",
    }

    def stress_at(self, points: np.ndarray) -> np.ndarray:
        """Stresses (n, 3) ``[s_x, s_y, t_xy]`` (stress units, not normalized) at physical
        points (n, 2); points on cell edges get the mean of the adjacent cells, and points on
        y = 0 are taken in the block. Raises ``ValueError`` for a point outside the mesh."""
        pts = np.atleast_2d(np.asarray(points, float))
        return self.stresses_in(pts, np.where(pts[:, 1] > 0, 0, 1))

    def to_dict(self) -> dict:
        return {**super().to_dict(),
                "platen_displacement": self.s, "load": self.P, "sigma_av": self.sigma_av,
                "sigma_ref": self.sigma_ref, "surface": self.surface.to_dict(),
                "tractions": {k: np.asarray(v).tolist() for k, v in self.tractions.items()},
                "pair_states": [p.name for p in self.pair_states],
                "slide_fraction": self.slide_fraction,
                "paper_ratio": self.paper_ratio if math.isfinite(self.paper_ratio) else None,
                "contact_half_width": self.contact_half_width,
                "contact_half_width_bounds": self.contact_half_width_bounds,
                "stick_half_width": self.stick_half_width,
                "stick_half_width_bounds": self.stick_half_width_bounds,
                "channels": channel_data(self.channels)}


def solve_punch(case: PunchCase, *,
                progress: Callable[[int, int], None] | None = None) -> PunchResult:
    """Solve one punch/contact case (see :class:`hybrid.PunchCase`) and return its result.

    Raises :class:`hybrid.ConvergenceError` if the contact iteration does not settle or the
    load cannot be carried, and ``ValueError`` for invalid input (e.g. an inverted element; a
    case with a tangential force above mu P under force control is refused when it is built).
    ``progress(k, n)``: called after load step ``k`` of ``n`` (:func:`hybrid.core.solve_problem`;
    not part of the case).
    """
    timer = Timer()
    problem, path, lay = punch_problem(case)
    timer.lap("mesh")
    ps = solve_problem(problem, path, case.solver, timer, progress=progress)
    sol = ps.solution
    pm = lay.pm
    m = len(pm.pairs)
    w = case.geometry.half_width
    width = case.face_width
    x = pm.contact_x
    rows = [(0.0, 0.0, 0.0, 0.0)] + [_platen(width, lay, *row[:4]) for row in sol.path]
    load_path = np.array(rows)
    final = _platen(width, lay, sol.u, sol.F, sol.p,
                    sol.path[-1][3] if sol.path else np.zeros(len(problem.monitors)))
    sigma_av = final[3] / width
    peak = float(load_path[:, 3].min() / width)
    # a path that ends unloaded (to round-off) is normalized by its extreme mean pressure
    sigma_ref = sigma_av if abs(sigma_av) > 1e-9 * abs(peak) else peak
    if not sigma_ref < 0.0:
        raise ValueError(f"the punch never carried a load: no contact pair closed along the load "
                         f"path (platen displacement {-final[1]:.3g}); {_first_contact(ps, lay)}")
    steps = []
    for end, row in zip(sol.steps, _step_rows(sol)):
        ux, uy, Fx, Fy = _platen(width, lay, end.u, end.F, end.p, row)
        steps.append(PunchStep.build(end, m, x=x / w, platen_u=(ux, uy), platen_force=(Fx, Fy)))
    surf = stress_at(pm.mesh, ps.assembly, ps.u, pm.mesh.nodes[pm.pairs[:, 1]], pm.body == 1)
    surface = SurfaceDistribution(x / w, surf[:, 1] / sigma_ref, surf[:, 0] / sigma_ref,
                                  surf[:, 2] / sigma_ref)
    states = np.asarray(sol.states)
    tractions = {"x": x / w, "t_n": sol.t[:m] / sigma_ref, "t_t": sol.t[m:] / sigma_ref,
                 "gap": sol.d[:m].copy(), "slip_direction": np.where(states == PairState.SLIP, sol.xi, 0.0)}
    slide, stick = segment_lengths(x, states)
    p = -sol.t[:m]
    closed, sticking, slipping = states != PairState.OPEN, states == PairState.STICK, states == PairState.SLIP
    contact = (farthest_end(zone_ends(x, closed, ~closed, p, pair_gaps(problem, ps.u)), lambda s: s / w)
               if case.profile.kind is not ProfileKind.FLAT else NO_END)
    stick_end = (farthest_end([e for e in zone_ends(x, sticking, slipping, case.mu * p - np.abs(sol.t[m:]))
                               if e.inner != e.outer], lambda s: s / w)
                 if 0.0 < case.mu < math.inf else NO_END)
    width_c = slide + stick
    path_step = np.array([0] + [row[4] for row in sol.path])
    pair_states = tuple(PairState(v) for v in states)
    chans = channels(problem, sol)
    assembly, u, stats = ps.assembly, ps.u, ps.stats
    del ps, sol       # release the contact path's per-increment arrays inside the timed phase
    timer.lap("read-off")
    return PunchResult(problem=problem, assembly=assembly, u=u, steps=tuple(steps),
                       load_path=load_path, path_step=path_step,
                       stats=Result.finish_stats(stats, timer.times),
                       case=case, punch_mesh=pm, s=-final[1], P=-final[3], sigma_av=sigma_av,
                       sigma_ref=sigma_ref, surface=surface, tractions=tractions,
                       pair_states=pair_states,
                       slide_fraction=slide / width_c if width_c > 0 else 0.0,
                       paper_ratio=100.0 * slide / stick if stick > 0 else math.inf,
                       contact_half_width=contact[0], contact_half_width_bounds=contact[1],
                       stick_half_width=stick_end[0], stick_half_width_bounds=stick_end[1],
                       channels=chans)


def _first_contact(ps, lay: _Layout) -> str:
    """Where the first pair closes when the punch top moves down rigidly (the weighted gaps of
    Eqs. 13-14 average the profile over a pair's neighbours, so a curved face touches only
    after a finite indentation on a given mesh)."""
    cc, m = ps.condensed, ps.problem.interface.m
    rate = -cc.E[:m, lay.y_driver] if lay.y_driver is not None else -cc.G[:m, lay.pressure]
    closing = rate < 0
    if not closing.any():
        return "no pair closes when the punch is pressed"
    first = float((cc.c[:m][closing] / -rate[closing]).min())
    return (f"the first pair closes at a platen displacement of {first:.3g} on this mesh: press "
            "further, or refine the mesh where contact begins")


def _step_rows(sol) -> list:
    """Monitor values at the end of each load step."""
    last = {}
    for row in sol.path:
        last[row[4]] = row[3]
    return [last[k] for k in range(len(sol.steps))]
