"""A solver-neutral scene description: what both solvers read about a scene's case.

Each scene module has ``describe(case) -> SceneDescription`` (:func:`hybrid.describe` dispatches
on the case's scene). The description says *what* the problem is, never how a solver
discretises it: hybrid meshes it with its quads (:mod:`hybrid.scenes`), verification with its
own triangles (:mod:`verification.scenes`); both take from it the names and the data below.
It imports no solver and no scene.

Geometry, in the case's length unit, of the modelled part (half / quarter / full model):

* curves: :class:`Segment` ``(start, end)``, :class:`Arc` ``(centre, radius, start, end)``
  (angles in radians, counter-clockwise from ``start`` to ``end > start``), each with a
  vectorised ``distance(points)`` (points (n, 2) -> (n,) Euclidean distance to the curve);
* :class:`Boundary` ``(name, curves)``: a named part of a body's boundary (or a line of the
  model, e.g. a symmetry line), :meth:`Boundary.distance` the distance to its nearest curve;
* :class:`Region` ``(name, material, boundaries)``: a body and the named boundaries on it;
* :class:`RigidCore` ``(name, region, centre, half_size)``: the nodes of ``region`` in the
  square ``|x - centre|_inf <= half_size`` move rigidly (a pin's kinematic coupling).

Loading and supports, by name:

* :class:`Site` ``(part, point=None)``: a boundary or rigid core by name, or with ``point``
  only its node nearest that point (an anchor against rigid motion);
* :class:`BoundarySupport` ``(site, kind)``: :class:`SupportKind` ``ROLLER_X`` (u_x = 0),
  ``ROLLER_Y`` (u_y = 0), ``FIXED`` (u = 0);
* :class:`RigidDriver` ``(name, sites, channels)``: the nodes of ``sites`` move together along
  each :class:`Channel` ``(name, axis, control)``'s axis (``control`` None: each load step's
  control; ``Control.FORCE``: a force-free channel unless a step targets it);
* :class:`Traction` ``(channel, boundary, direction)``: a uniform traction of unit amplitude
  along ``direction`` (a unit vector) on ``boundary``, scaled by the load channel ``channel``
  (stress units; several tractions may share one channel, e.g. both ends of a plate);
* :class:`Interface` ``(name, indenter, target, friction, clearance)``: a contact interface
  between the boundary ``indenter`` (body A: punch, pin) and ``target`` (body B: block, plate),
  its :class:`hybrid.Friction` and initial radial gap (> 0 a clearance, < 0 an interference;
  0 neat fit or a flat punch, whose profile enters the scene's gap function);
* :class:`ChannelStep` ``(control, targets)``: one load step, ``targets`` ``{channel name:
  value at the step's end}`` (a driver's displacement (length) or force on the modelled part
  (force per unit thickness) along its axis, a traction channel's amplitude); a channel not
  listed is at zero (force free for ``Control.FORCE`` channels).

Read-off: :class:`Readout` ``(quantities, normalisation, sign_convention)``: the result
attributes a user reads, what their stresses are divided by, and the signs.

:class:`SceneDescription` ``(scene, extent, symmetry, regions, boundaries, supports, drivers,
tractions, interfaces, path, readout, cores)`` validates every cross reference: an unknown
boundary, core, region or channel name raises ``ValueError`` naming it. ``extent`` is the
:class:`Extent` modelled (``HALF``, ``QUARTER``, ``FULL``), ``symmetry`` the names of the
boundaries on the symmetry lines. :meth:`SceneDescription.channel_names` lists the load
channels in the order hybrid's problem has them (drivers' channels, then tractions').

How a solver reads it: facet markers from ``boundary(name).distance(x) <= tol``
(:func:`verification.model.boundary_markers`), Dirichlet conditions from ``supports`` (a
:class:`SupportKind` per site; :meth:`verification.model.Model.described_supports`), the
driven dofs from ``drivers`` (their ``Channel`` names the result's channel names), Neumann
terms from ``tractions``, each interface's friction from ``interface(name).friction``; hybrid
through :mod:`hybrid.discretize`. The pin's names: boundaries ``hole``, ``pin surface``,
``reacted edge``, ``free edge``, ``plate sides`` (+ ``plate symmetry``, ``pin symmetry`` on the
half model), core ``pin core``, channels ``pin_x`` (+ ``pin_y`` full, ``bypass`` with a bypass
traction on ``free edge``), interface ``pin``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import Enum
from typing import Mapping

import numpy as np

from .case import Control
from .materials import Material
from .problem import Axis, Friction

__all__ = ["Segment", "Arc", "Boundary", "Region", "RigidCore", "Site", "SupportKind",
           "BoundarySupport", "Channel", "RigidDriver", "Traction", "Interface", "ChannelStep",
           "Readout", "Extent", "SceneDescription"]


def _point(name: str, value) -> tuple[float, float]:
    p = np.asarray(value, float)
    if p.shape != (2,) or not np.isfinite(p).all():
        raise ValueError(f"{name} must be a finite point (x, y), got {value!r}")
    return float(p[0]), float(p[1])


def _name(what: str, value) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"{what} must be a non-empty string, got {value!r}")
    return value


def _points(points) -> np.ndarray:
    p = np.atleast_2d(np.asarray(points, float))
    if p.ndim != 2 or p.shape[1] != 2:
        raise ValueError(f"points must have shape (n, 2), got {p.shape}")
    return p


@dataclass(frozen=True)
class Segment:
    """The straight segment from ``start`` to ``end`` (points, length units; distinct)."""

    start: tuple
    end: tuple

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", _point("segment start", self.start))
        object.__setattr__(self, "end", _point("segment end", self.end))
        if self.start == self.end:
            raise ValueError(f"segment from {self.start} to itself has no length")

    @property
    def ends(self) -> np.ndarray:
        """(2, 2) its end points."""
        return np.array([self.start, self.end])

    def distance(self, points) -> np.ndarray:
        """Distance (n,) of points (n, 2) to the segment."""
        p, a = _points(points), np.array(self.start)
        d = np.array(self.end) - a
        s = np.clip((p - a) @ d / (d @ d), 0.0, 1.0)
        return np.hypot(*(p - a - s[:, None] * d).T)


@dataclass(frozen=True)
class Arc:
    """The circular arc about ``centre`` of ``radius`` (> 0) from angle ``start`` to ``end``
    (radians, counter-clockwise, ``start < end <= start + 2 pi``; a full circle spans 2 pi)."""

    centre: tuple
    radius: float
    start: float
    end: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "centre", _point("arc centre", self.centre))
        r, a, b = (float(v) for v in (self.radius, self.start, self.end))
        if not (math.isfinite(r) and r > 0):
            raise ValueError(f"arc radius must be finite and > 0, got {self.radius!r}")
        if not (math.isfinite(a) and math.isfinite(b) and a < b <= a + 2 * math.pi):
            raise ValueError(f"arc angles must satisfy start < end <= start + 2 pi, got "
                             f"({self.start!r}, {self.end!r})")
        object.__setattr__(self, "radius", r)
        object.__setattr__(self, "start", a)
        object.__setattr__(self, "end", b)

    @property
    def ends(self) -> np.ndarray:
        """(2, 2) its end points (equal for a full circle)."""
        c = np.array(self.centre)
        return c + self.radius * np.array([[math.cos(t), math.sin(t)] for t in (self.start, self.end)])

    def distance(self, points) -> np.ndarray:
        """Distance (n,) of points (n, 2) to the arc: ``|r - radius|`` where the point's angle
        lies in the arc's range, else the distance to the nearer end point."""
        p = _points(points) - np.array(self.centre)
        r = np.hypot(*p.T)
        inside = np.mod(np.arctan2(p[:, 1], p[:, 0]) - self.start, 2 * math.pi) \
            <= self.end - self.start
        e = self.ends - np.array(self.centre)
        to_ends = np.min([np.hypot(*(p - q).T) for q in e], axis=0)
        return np.where(inside | (self.end - self.start >= 2 * math.pi), np.abs(r - self.radius),
                        to_ends)


@dataclass(frozen=True)
class Boundary:
    """A named boundary: one or more curves (:class:`Segment`, :class:`Arc`)."""

    name: str
    curves: tuple

    def __post_init__(self) -> None:
        _name("boundary name", self.name)
        curves = tuple(self.curves)
        if not curves or not all(isinstance(c, (Segment, Arc)) for c in curves):
            raise ValueError(f"boundary {self.name!r} needs one or more Segment / Arc curves, "
                             f"got {self.curves!r}")
        object.__setattr__(self, "curves", curves)

    def distance(self, points) -> np.ndarray:
        """Distance (n,) of points (n, 2) to the nearest of the boundary's curves."""
        return np.min([c.distance(points) for c in self.curves], axis=0)


@dataclass(frozen=True)
class Region:
    """A body: ``name``, its :class:`hybrid.Material`, the names of the boundaries on it."""

    name: str
    material: Material
    boundaries: tuple

    def __post_init__(self) -> None:
        _name("region name", self.name)
        if not isinstance(self.material, Material):
            raise ValueError(f"region {self.name!r} needs a Material, got {self.material!r}")
        object.__setattr__(self, "boundaries", tuple(self.boundaries))


@dataclass(frozen=True)
class RigidCore:
    """The nodes of ``region`` in the square ``|x - centre|_inf <= half_size`` (length),
    moving rigidly together (a pin's kinematic coupling)."""

    name: str
    region: str
    centre: tuple
    half_size: float

    def __post_init__(self) -> None:
        _name("core name", self.name)
        object.__setattr__(self, "centre", _point(f"core {self.name!r} centre", self.centre))
        h = float(self.half_size)
        if not (math.isfinite(h) and h > 0):
            raise ValueError(f"core {self.name!r} half_size must be finite and > 0, got "
                             f"{self.half_size!r}")
        object.__setattr__(self, "half_size", h)

    def outside(self, points) -> np.ndarray:
        """How far (n,) points (n, 2) lie outside the square (0 inside it; length)."""
        d = np.abs(_points(points) - np.array(self.centre)).max(axis=1) - self.half_size
        return np.maximum(d, 0.0)


@dataclass(frozen=True)
class Site:
    """Where a support or driver acts: the boundary or rigid core named ``part``, or with
    ``point`` only its node nearest that point."""

    part: str
    point: tuple | None = None

    def __post_init__(self) -> None:
        _name("site part", self.part)
        if self.point is not None:
            object.__setattr__(self, "point", _point(f"site {self.part!r} point", self.point))


class SupportKind(Enum):
    """What a support holds: ``ROLLER_X`` u_x = 0, ``ROLLER_Y`` u_y = 0, ``FIXED`` u = 0."""

    ROLLER_X = "roller_x"
    ROLLER_Y = "roller_y"
    FIXED = "fixed"

    @property
    def axes(self) -> tuple[Axis, ...]:
        """The held displacement components."""
        return {SupportKind.ROLLER_X: (Axis.X,), SupportKind.ROLLER_Y: (Axis.Y,),
                SupportKind.FIXED: (Axis.X, Axis.Y)}[self]


def _site(value) -> Site:
    return value if isinstance(value, Site) else Site(value)


@dataclass(frozen=True)
class BoundarySupport:
    """A support of kind :class:`SupportKind` at ``site`` (a :class:`Site` or a part name)."""

    site: Site
    kind: SupportKind

    def __post_init__(self) -> None:
        object.__setattr__(self, "site", _site(self.site))
        object.__setattr__(self, "kind", SupportKind(self.kind))

    @property
    def name(self) -> str:
        at = "" if self.site.point is None else f" at {self.site.point}"
        return f"{self.site.part}{at} {self.kind.value}"


@dataclass(frozen=True)
class Channel:
    """A named load channel of a rigid driver along ``axis``; ``control`` None follows each
    load step's control, ``Control.FORCE`` is force control always (force free at zero)."""

    name: str
    axis: Axis
    control: Control | None = None

    def __post_init__(self) -> None:
        _name("channel name", self.name)
        object.__setattr__(self, "axis", Axis(self.axis))
        if self.control is not None:
            object.__setattr__(self, "control", Control(self.control))


@dataclass(frozen=True)
class RigidDriver:
    """A rigid driver: the nodes of ``sites`` (sites or part names) move together along each
    of its ``channels``' axes."""

    name: str
    sites: tuple
    channels: tuple

    def __post_init__(self) -> None:
        _name("driver name", self.name)
        object.__setattr__(self, "sites", tuple(_site(s) for s in self.sites))
        chans = tuple(self.channels)
        if not self.sites or not chans or not all(isinstance(c, Channel) for c in chans):
            raise ValueError(f"driver {self.name!r} needs sites and Channel channels")
        object.__setattr__(self, "channels", chans)


@dataclass(frozen=True)
class Traction:
    """A uniform traction of unit amplitude along the unit vector ``direction`` on the boundary
    ``boundary``, scaled by the load channel ``channel`` (its amplitude in stress units)."""

    channel: str
    boundary: str
    direction: tuple

    def __post_init__(self) -> None:
        _name("traction channel", self.channel)
        d = _point(f"traction {self.channel!r} direction", self.direction)
        if abs(math.hypot(*d) - 1.0) > 1e-12:
            raise ValueError(f"traction {self.channel!r} direction {d} is not a unit vector")
        object.__setattr__(self, "direction", d)


@dataclass(frozen=True)
class Interface:
    """A contact interface ``name`` between the boundaries ``indenter`` (body A) and ``target``
    (body B) with its :class:`hybrid.Friction` and initial radial gap ``clearance`` (length;
    > 0 a clearance, < 0 an interference)."""

    name: str
    indenter: str
    target: str
    friction: Friction
    clearance: float = 0.0

    def __post_init__(self) -> None:
        _name("interface name", self.name)
        if not isinstance(self.friction, Friction):
            raise ValueError(f"interface {self.name!r} needs a Friction, got {self.friction!r}")
        c = float(self.clearance)
        if not math.isfinite(c):
            raise ValueError(f"interface {self.name!r} clearance must be finite, got "
                             f"{self.clearance!r}")
        object.__setattr__(self, "clearance", c)


@dataclass(frozen=True)
class ChannelStep:
    """One load step: ``control`` (of the channels that follow the step's control) and
    ``targets`` ``{channel: value at the end of the step}`` (see the module docstring; kept as
    a tuple of (channel, value) pairs, hashable; :meth:`target` reads one)."""

    control: Control
    targets: Mapping = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "control", Control(self.control))
        t = {}
        for k, v in dict(self.targets).items():
            v = float(v)
            if not math.isfinite(v):
                raise ValueError(f"load step target of channel {k!r} must be finite, got {v!r}")
            t[_name("target channel", k)] = v
        object.__setattr__(self, "targets", tuple(t.items()))

    def target(self, channel: str) -> float:
        """The value of ``channel`` at the end of the step (0 if not listed)."""
        return dict(self.targets).get(channel, 0.0)


@dataclass(frozen=True)
class Readout:
    """What is read off: ``quantities`` (result attribute names), ``normalisation`` (what the
    stresses are divided by), ``sign_convention``."""

    quantities: tuple
    normalisation: str
    sign_convention: str

    def __post_init__(self) -> None:
        object.__setattr__(self, "quantities", tuple(_name("quantity", q) for q in self.quantities))


class Extent(Enum):
    """The part modelled: ``HALF`` (one side of the load axis), ``QUARTER``, ``FULL``."""

    HALF = "half"
    QUARTER = "quarter"
    FULL = "full"


def _unique(what: str, names) -> None:
    seen = set()
    for n in names:
        if n in seen:
            raise ValueError(f"{what} name {n!r} is used twice")
        seen.add(n)


@dataclass(frozen=True)
class SceneDescription:
    """One scene's case, described for any solver (see the module docstring)."""

    scene: str
    extent: Extent
    symmetry: tuple
    regions: tuple
    boundaries: tuple
    supports: tuple
    drivers: tuple = ()
    tractions: tuple = ()
    interfaces: tuple = ()
    path: tuple = ()
    readout: Readout | None = None
    cores: tuple = ()

    def __post_init__(self) -> None:
        _name("scene", self.scene)
        object.__setattr__(self, "extent", Extent(self.extent))
        for f in ("symmetry", "regions", "boundaries", "supports", "drivers", "tractions",
                  "interfaces", "path", "cores"):
            object.__setattr__(self, f, tuple(getattr(self, f)))
        for f, cls in (("regions", Region), ("boundaries", Boundary), ("supports", BoundarySupport),
                       ("drivers", RigidDriver), ("tractions", Traction), ("interfaces", Interface),
                       ("path", ChannelStep), ("cores", RigidCore)):
            bad = [x for x in getattr(self, f) if not isinstance(x, cls)]
            if bad:
                raise ValueError(f"{self.scene}: {f} must be {cls.__name__} objects, got {bad[0]!r}")
        _unique("boundary", [b.name for b in self.boundaries])
        _unique("region", [r.name for r in self.regions])
        _unique("core", [c.name for c in self.cores])
        _unique("interface", [i.name for i in self.interfaces])
        _unique("driver", [d.name for d in self.drivers])
        _unique("channel", [c.name for d in self.drivers for c in d.channels]
                + sorted({t.channel for t in self.tractions}))
        bnames, cnames = {b.name for b in self.boundaries}, {c.name for c in self.cores}
        rnames = {r.name for r in self.regions}

        def known(what: str, name: str, names: set) -> None:
            if name not in names:
                raise ValueError(f"{self.scene}: {what} refers to unknown {name!r}; known: "
                                 f"{sorted(names)}")

        for r in self.regions:
            for b in r.boundaries:
                known(f"region {r.name!r}", b, bnames)
        for c in self.cores:
            known(f"core {c.name!r}", c.region, rnames)
        for b in self.symmetry:
            known("symmetry", b, bnames)
        for s in self.supports:
            known("support", s.site.part, bnames | cnames)
        for d in self.drivers:
            for s in d.sites:
                known(f"driver {d.name!r}", s.part, bnames | cnames)
        for t in self.tractions:
            known(f"traction {t.channel!r}", t.boundary, bnames)
        for i in self.interfaces:
            known(f"interface {i.name!r} indenter", i.indenter, bnames)
            known(f"interface {i.name!r} target", i.target, bnames)
        channels = set(self.channel_names)
        for k, st in enumerate(self.path):
            for name, _ in st.targets:
                known(f"load step {k + 1}", name, channels)

    @property
    def channel_names(self) -> list[str]:
        """The load channels: each driver's channels in order, then the tractions' (first
        appearance)."""
        out = [c.name for d in self.drivers for c in d.channels]
        return out + [t for t in dict.fromkeys(t.channel for t in self.tractions)]

    def boundary(self, name: str) -> Boundary:
        """The boundary ``name``; ValueError naming it otherwise."""
        return self._get("boundary", self.boundaries, name)

    def interface(self, name: str) -> Interface:
        """The interface ``name``; ValueError naming it otherwise."""
        return self._get("interface", self.interfaces, name)

    def core(self, name: str) -> RigidCore:
        """The rigid core ``name``; ValueError naming it otherwise."""
        return self._get("core", self.cores, name)

    def _get(self, what, items, name):
        for x in items:
            if x.name == name:
                return x
        raise ValueError(f"{self.scene} has no {what} {name!r}; known: {[x.name for x in items]}")

    def tractions_of(self, channel: str) -> tuple[Traction, ...]:
        """The tractions of load channel ``channel``."""
        return tuple(t for t in self.tractions if t.channel == channel)
