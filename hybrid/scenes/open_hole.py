"""The open hole: a rectangular plate with a traction-free central circular hole under a remote
(bypass) stress, the stress concentration of the hole and the unloaded-hole part of the
bearing-bypass problem of a bolted joint.

Geometry: the plate ``|x| <= length / 2``, ``|y| <= width / 2``, a hole of radius R at the
origin. The bypass stress ``sigma_inf`` acts along x on the edges x = +-length / 2 (a uniform
traction, consistent nodal forces; tension > 0). Quarter model (x, y >= 0, symmetry conditions
on both axes) when the plate's material is symmetric about both axes (fiber angle 0 or 90
degrees, a balanced laminate), else the full plate, held against rigid motion at the two
nodes (+-length / 2, 0) (no reaction: the load is self-equilibrated).

Normalisation: every stress of the result is divided by the bypass, the gross remote stress
(``kt``: the peak hole-edge hoop stress over it, Lekhnitskii's K_T of an infinite plate as the
plate grows); ``kt_net`` refers it to the net-section stress ``sigma_inf W / (W - 2 R)``.

A 2D plane-stress model: a compressive bypass large enough to buckle the real plate is not
detected (no error; the linear response is returned).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum

import numpy as np
from scipy.integrate import trapezoid

from ..case import CaseData, ElementFamily, LaminatePlate, SolverOptions, _check, _enum
from ..contact import PathStep
from ..core import Timer, channels, solve_problem
from ..materials import Material
from ..problem import ContactProblem
from .. import discretize
from ..case import Control
from ..description import (Arc, Boundary, BoundarySupport, ChannelStep, Extent, Readout, Region,
                           SceneDescription, Segment, Site, SupportKind, Traction)
from ..recovery import polar_stress, stress_at
from ..results import PlyReadout, Result, StepState, channel_data
from ..strength import Laminate
from ..validate import integer, real
from .open_hole_mesh import OpenHoleMesh, build_open_hole_mesh, estimated_dofs

__all__ = ["HoleModel", "OpenHoleMeshSpec", "OpenHoleCase", "HoleEdge", "OpenHoleResult",
           "open_hole_problem", "solve_open_hole", "describe", "mesh_sites"]


class HoleModel(str, Enum):
    """Which part of the plate is meshed: ``QUARTER`` (x, y >= 0; valid when the plate is
    symmetric about both axes), ``FULL``, or ``AUTO`` (``QUARTER`` when valid)."""

    AUTO = "auto"
    QUARTER = "quarter"
    FULL = "full"


@dataclass(frozen=True)
class OpenHoleMeshSpec:
    """Mesh of the open hole: ``level`` 0 has 96 cells round the hole (3.75 degrees), each level
    halves every cell; ``element``: the element family."""

    level: int = 2
    element: ElementFamily = ElementFamily.PS

    def __post_init__(self) -> None:
        object.__setattr__(self, "level", integer("mesh level", self.level, 0, 5))
        object.__setattr__(self, "element", _enum(ElementFamily, "mesh element", self.element))


@dataclass(frozen=True)
class OpenHoleCase(LaminatePlate, CaseData):
    """One open-hole plate (see the module docstring).

    ``plate``: a :class:`Material` (plane stress for a thin laminate) or a
    :class:`hybrid.Laminate` (then ``laminate`` holds it, ``plate`` its smeared material, and
    the result has ply strains and stresses). ``radius`` R, plate ``width`` W (along y) and
    ``length`` L (along x, the load axis); ``bypass``: the remote stress along x (stress
    units, tension > 0, finite and non-zero). No bearing load: a loaded hole is a
    :class:`hybrid.PinCase`.
    """

    plate: Material
    radius: float = 1.0
    width: float = 80.0
    length: float = 80.0
    bypass: float = 1.0
    model: HoleModel = HoleModel.AUTO
    mesh: OpenHoleMeshSpec = field(default_factory=OpenHoleMeshSpec)
    solver: SolverOptions = field(default_factory=SolverOptions)
    name: str = ""
    laminate: Laminate | None = None

    _MATERIALS = ("plate",)
    _SPECS = {"mesh": OpenHoleMeshSpec, "solver": SolverOptions}

    def __post_init__(self) -> None:
        self._take_laminate()
        self._check_fields()
        R = real("radius", self.radius, positive=True)
        object.__setattr__(self, "radius", R)
        for name in ("width", "length"):
            v = real(name, getattr(self, name), positive=True)
            _check(v > 2.0 * R, f"{name} {v!r} must exceed the hole's diameter 2 R = {2.0 * R!r}")
            object.__setattr__(self, name, v)
        s = real("bypass", self.bypass)
        _check(s != 0.0, "bypass 0.0: the open hole needs a non-zero remote stress")
        object.__setattr__(self, "bypass", s)
        object.__setattr__(self, "model", _enum(HoleModel, "model", self.model))
        _check(self.model is not HoleModel.QUARTER or self.mirror_symmetric,
               f"a plate fiber angle of {self.plate.angle} deg couples normal and shear stress: "
               "the plate is not symmetric about its axes; use model 'full' or 'auto'")

    @property
    def full_model(self) -> bool:
        """Whether the solver meshes the whole plate."""
        return self.model is HoleModel.FULL or (self.model is HoleModel.AUTO
                                                and not self.mirror_symmetric)

    def estimated_dofs(self) -> int:
        """The mesh's dofs, without meshing."""
        return estimated_dofs(self.radius, self.width, self.length, self.full_model, self.mesh.level)

    @classmethod
    def from_dict(cls, data: dict):
        """:meth:`LaminatePlate.from_dict`, refusing a bearing load by name."""
        if isinstance(data, dict) and "load" in data:
            raise ValueError(f"an open hole carries no bearing load, got load = {data['load']!r}: "
                             "the remote stress is 'bypass' (a loaded hole is a pin case)")
        return super().from_dict(data)


def describe(case: OpenHoleCase) -> SceneDescription:
    """The solver-neutral description of ``case`` (:mod:`hybrid.description`): the plate (the
    quarter x, y >= 0 or the full plate) with its traction-free ``hole``, the ``bypass``
    traction on the ends, symmetry rollers on the quarter's axes or two anchors on the full
    plate; no contact, no driver."""
    R, a, b = case.radius, 0.5 * case.length, 0.5 * case.width
    full = case.full_model
    boundaries = [Boundary("hole", [Arc((0.0, 0.0), R, 0.0, (2.0 if full else 0.5) * math.pi)]),
                  Boundary("right edge", [Segment((a, -b if full else 0.0), (a, b))]),
                  Boundary("top edge", [Segment((-a if full else 0.0, b), (a, b))])]
    tractions = [Traction("bypass", "right edge", (1.0, 0.0))]
    if full:
        boundaries += [Boundary("left edge", [Segment((-a, -b), (-a, b))]),
                       Boundary("bottom edge", [Segment((-a, -b), (a, -b))])]
        tractions.append(Traction("bypass", "left edge", (-1.0, 0.0)))
        supports = (BoundarySupport(Site("left edge", (-a, 0.0)), SupportKind.FIXED),
                    BoundarySupport(Site("right edge", (a, 0.0)), SupportKind.ROLLER_Y))
        symmetry = ()
    else:
        boundaries += [Boundary("symmetry x = 0", [Segment((0.0, R), (0.0, b))]),
                       Boundary("symmetry y = 0", [Segment((R, 0.0), (a, 0.0))])]
        supports = (BoundarySupport("symmetry x = 0", SupportKind.ROLLER_X),
                    BoundarySupport("symmetry y = 0", SupportKind.ROLLER_Y))
        symmetry = ("symmetry x = 0", "symmetry y = 0")
    return SceneDescription(
        "open_hole", Extent.FULL if full else Extent.QUARTER, symmetry,
        (Region("plate", case.plate, tuple(b.name for b in boundaries)),), tuple(boundaries),
        supports, (), tuple(tractions), (), (ChannelStep(Control.FORCE, {"bypass": case.bypass}),),
        Readout(("hole", "kt", "kt_theta", "kt_net", "net_section", "channels"),
                OpenHoleResult.DESCRIPTION["normalization"],
                "tension positive; theta degrees counter-clockwise from the load axis +x"))


def mesh_sites(case: OpenHoleCase) -> tuple[OpenHoleMesh, dict]:
    """The open-hole mesh of ``case`` and its nodes on the described boundaries, by name
    (:mod:`hybrid.discretize`)."""
    om = build_open_hole_mesh(case.radius, case.width, case.length, full=case.full_model,
                              level=case.mesh.level)
    return om, {"hole": om.hole, "right edge": om.right, "left edge": om.left,
                "symmetry x = 0": om.symmetry_x, "symmetry y = 0": om.symmetry_y}


def open_hole_problem(case: OpenHoleCase) -> tuple[ContactProblem, list[PathStep], OpenHoleMesh]:
    """The core's (linear) problem, its one-step load path and the mesh for ``case``, from its
    description (:func:`describe`)."""
    desc = describe(case)
    om, sites = mesh_sites(case)
    mesh = om.mesh
    problem = ContactProblem(mesh, np.full(mesh.ncells, case.plate, dtype=object),
                             np.ones(mesh.ncells), case.mesh.element.value,
                             supports=discretize.supports(desc, sites, mesh),
                             loads=discretize.loads(desc, sites, mesh))
    return problem, discretize.load_path(desc, problem), om


@dataclass(frozen=True, eq=False)
class HoleEdge:
    """Stresses of the plate at the hole's nodes divided by the bypass: ``theta`` (degrees from
    +x, counter-clockwise), ``sigma_tt`` (the hoop stress) and ``sigma_rr``, ``tau_rt`` (zero on
    the traction-free edge: their size measures the discretisation error), all element
    stresses evaluated at the node and averaged over its cells."""

    theta: np.ndarray
    sigma_rr: np.ndarray
    tau_rt: np.ndarray
    sigma_tt: np.ndarray

    def to_dict(self) -> dict:
        return {k: getattr(self, k).tolist() for k in ("theta", "sigma_rr", "tau_rt", "sigma_tt")}


@dataclass(frozen=True, eq=False)
class OpenHoleResult(Result, PlyReadout):
    """The open hole solved.

    * ``hole``: :class:`HoleEdge` (stresses / bypass).
    * ``kt``: the largest ``hole.sigma_tt`` (the gross stress concentration) at ``kt_theta``
      (degrees); ``kt_net = kt (W - 2 R) / W``, referred to the net-section stress.
    * ``net_section``: the FE mean of sigma_xx / bypass over the ligament x = 0,
      R <= |y| <= W / 2 against its nominal ``W / (W - 2 R)`` (equilibrium of the recovered
      stresses) and its peak.
    * ``steps`` (one, no pairs), ``load_path`` (2, 1): the bypass amplitude.
    * ``channels``: ``{"bypass": LoadChannel}`` (:func:`describe`; ``.p`` the bypass stress).
    """

    open_hole_mesh: OpenHoleMesh
    bypass: float
    hole: HoleEdge
    kt: float
    kt_theta: float
    kt_net: float
    net_section: dict
    channels: dict

    DESCRIPTION = {**Result.DESCRIPTION,
                   "normalization": "hole-edge stresses, kt and net_section divided by the bypass "
                                    "(the gross remote stress); kt_net by the net-section stress "
                                    "bypass W / (W - 2 R)",
                   "theta": "degrees from the load axis +x, counter-clockwise"}

    def stress_at(self, points: np.ndarray) -> np.ndarray:
        """Plate stresses (n, 3) ``[s_x, s_y, t_xy]`` (stress units) at points (n, 2) of the
        modelled part of the plate."""
        pts = np.atleast_2d(np.asarray(points, float))
        return self.stresses_in(pts, np.ones(len(pts), int))

    def to_dict(self) -> dict:
        return {**super().to_dict(), "bypass": self.bypass, "hole": self.hole.to_dict(),
                "kt": self.kt, "kt_theta": self.kt_theta, "kt_net": self.kt_net,
                "net_section": self.net_section, "channels": channel_data(self.channels)}


def solve_open_hole(case: OpenHoleCase) -> OpenHoleResult:
    """Solve one open-hole plate (see :class:`hybrid.OpenHoleCase`); ``ValueError`` for
    invalid input."""
    timer = Timer()
    problem, path, om = open_hole_problem(case)
    timer.lap("mesh")
    ps = solve_problem(problem, path, case.solver, timer)
    s, R, W = case.bypass, case.radius, case.width
    sig = stress_at(om.mesh, ps.assembly, ps.u, om.mesh.nodes[om.hole]) / s
    srr, stt, trt = polar_stress(sig, om.theta).T
    theta = np.degrees(om.theta)
    hole = HoleEdge(theta, srr, trt, stt)
    i = int(np.argmax(stt))
    ys = np.linspace(R, 0.5 * W, 401)
    net = stress_at(om.mesh, ps.assembly, ps.u, np.column_stack([np.zeros_like(ys), ys]))[:, 0] / s
    net_section = {"nominal": W / (W - 2 * R), "mean": float(trapezoid(net, ys) / (ys[-1] - ys[0])),
                   "peak": float(net.max())}
    end = ps.solution.steps[-1]
    timer.lap("read-off")
    return OpenHoleResult(case=case, problem=problem, assembly=ps.assembly, u=ps.u,
                          steps=(StepState.build(end, 0),), load_path=np.array([[0.0], [s]]),
                          path_step=np.array([0, 0]),
                          stats=Result.finish_stats(ps.stats, timer.times), open_hole_mesh=om,
                          bypass=s, hole=hole, kt=float(stt[i]), kt_theta=float(theta[i]),
                          kt_net=float(stt[i] * (W - 2 * R) / W), net_section=net_section,
                          channels=channels(problem, ps.solution))
