"""What a scene hands to the core: a geometry-free description of a two-body contact problem.

A scene (:mod:`hybrid.scenes`) turns its case into a :class:`ContactProblem`: the mesh of both
bodies with a material per cell, the supports, the rigid drivers and distributed loads that
carry the load channels, linear monitors of the displacement, and its
:class:`ContactInterface` s (none: a linear problem, e.g. an open hole), each with its own
:class:`Friction`. The core (:func:`hybrid.core.solve_problem`) never asks what the geometry
is: it solves the interfaces' pairs concatenated, one friction coefficient per pair
(:class:`PairSet`).

Conventions: lengths and forces in the case's units, forces per unit thickness; node ``i`` has
dofs ``2 i`` (u_x) and ``2 i + 1`` (u_y). On the interface, body A is the indenter (punch,
pin) and body B the target (block, plate); ``normal`` is B's outward unit normal at the pair
(pointing into A), ``tangent`` the unit direction of positive slip and shear traction.
The normal gap is ``gap0 + normal . (u_A - u_B)`` and the slip ``tangent . (u_A - u_B)``; the
tractions on B's surface are ``t_n = normal . sigma_B . normal`` (< 0 in compression) and
``t_t = tangent . sigma_B . normal``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum, IntEnum
from typing import Sequence

import numpy as np

from .validate import real
from .mesh import Mesh

__all__ = ["Axis", "Support", "Driver", "DistributedLoad", "Monitor", "FrictionLaw", "Friction",
           "ContactInterface", "PairSet", "ContactProblem", "line_matrix"]


class Axis(IntEnum):
    """A global displacement component."""

    X = 0
    Y = 1


def _node_array(name: str, nodes, nnodes: int | None = None) -> np.ndarray:
    a = np.unique(np.asarray(nodes, np.int64).ravel())
    if not len(a):
        raise ValueError(f"{name} has no nodes")
    if nnodes is not None and (a[0] < 0 or a[-1] >= nnodes):
        raise ValueError(f"{name} refers to nodes outside 0..{nnodes - 1}")
    a.setflags(write=False)
    return a


@dataclass(frozen=True, eq=False)
class Support:
    """``nodes`` held at zero displacement along ``axis``."""

    name: str
    nodes: np.ndarray
    axis: Axis

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _node_array(f"support {self.name!r}", self.nodes))
        object.__setattr__(self, "axis", Axis(self.axis))


@dataclass(frozen=True, eq=False)
class Driver:
    """A rigid driver: ``nodes`` move together along ``axis`` (one load channel).

    Under displacement control the channel prescribes their common displacement; under force
    control the total force that the driver applies to the structure along ``axis``.
    """

    name: str
    nodes: np.ndarray
    axis: Axis

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", _node_array(f"driver {self.name!r}", self.nodes))
        object.__setattr__(self, "axis", Axis(self.axis))


@dataclass(frozen=True, eq=False)
class DistributedLoad:
    """A fixed pattern of nodal forces ``vector`` (ndofs,) scaled by the channel's amplitude
    (force control only), e.g. a uniform pressure: amplitude in stress units, ``vector`` the
    consistent nodal forces of a unit pressure."""

    name: str
    vector: np.ndarray

    def __post_init__(self) -> None:
        v = np.array(self.vector, float)
        if v.ndim != 1 or not np.isfinite(v).all() or not np.abs(v).max(initial=0.0) > 0:
            raise ValueError(f"distributed load {self.name!r} needs a finite, non-zero vector")
        v.setflags(write=False)
        object.__setattr__(self, "vector", v)


@dataclass(frozen=True, eq=False)
class Monitor:
    """A linear functional ``weights . u`` of the displacement, recorded at every increment
    (e.g. the mean vertical displacement of a loaded face)."""

    name: str
    weights: np.ndarray

    def __post_init__(self) -> None:
        v = np.array(self.weights, float)
        if v.ndim != 1 or not np.isfinite(v).all():
            raise ValueError(f"monitor {self.name!r} needs finite weights (ndofs,)")
        v.setflags(write=False)
        object.__setattr__(self, "weights", v)


def line_matrix(s: np.ndarray, consistent: bool = True, period: float | None = None) -> np.ndarray:
    """The matrix ``int N_i N_j ds`` (m, m) of linear hats on nodes at arc length ``s`` (m,)
    (the paper's Eqs. 13-14), or its row-sum lumping. With ``period`` the nodes lie on a closed
    curve of that length: the last node connects to the first."""
    s = np.asarray(s, float)
    m = len(s)
    h = np.diff(s)
    i = np.arange(m - 1)
    j = i + 1
    if period is not None:
        h, i, j = np.r_[h, s[0] + period - s[-1]], np.r_[i, m - 1], np.r_[j, 0]
    M = np.zeros((m, m))
    np.add.at(M, (i, i), h / 3)
    np.add.at(M, (j, j), h / 3)
    np.add.at(M, (i, j), h / 6)
    np.add.at(M, (j, i), h / 6)
    if not consistent:
        M = np.diag(M.sum(1))
    return M


class FrictionLaw(Enum):
    """The tangential law of a contact interface's closed pairs."""

    FRICTIONLESS = "frictionless"   #: no shear traction
    COULOMB = "coulomb"             #: |t_t| <= mu |t_n|, slipping on the cone
    TIED = "tied"                   #: no slip while closed (mu = inf)


@dataclass(frozen=True)
class Friction:
    """An interface's friction: its ``law`` and, for :attr:`FrictionLaw.COULOMB`, the
    coefficient ``mu`` (> 0, finite). :attr:`coefficient` is what the contact algorithm uses
    per pair: 0 frictionless, ``mu``, ``math.inf`` tied."""

    law: FrictionLaw
    mu: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "law", FrictionLaw(self.law))
        if self.law is FrictionLaw.COULOMB:
            object.__setattr__(self, "mu", real("Coulomb friction coefficient mu", self.mu,
                                                positive=True))
        elif self.mu != 0.0:
            raise ValueError(f"a {self.law.value} interface takes no mu, got mu={self.mu!r}")

    @classmethod
    def of(cls, mu: float) -> "Friction":
        """The friction of a scalar coefficient: 0 frictionless, ``math.inf`` tied, else
        Coulomb with ``mu`` (>= 0)."""
        mu = real("friction coefficient mu", mu, nonnegative=True, finite=False)
        if mu == 0.0:
            return cls(FrictionLaw.FRICTIONLESS)
        return cls(FrictionLaw.TIED) if math.isinf(mu) else cls(FrictionLaw.COULOMB, mu)

    @property
    def coefficient(self) -> float:
        return {FrictionLaw.FRICTIONLESS: 0.0, FrictionLaw.TIED: math.inf}.get(self.law, self.mu)


@dataclass(frozen=True, eq=False)
class ContactInterface:
    """Node-to-node contact pairs between body A (indenter) and body B (target).

    ``pairs`` (m, 2): node of A, node of B, ordered along the interface. ``normal``,
    ``tangent`` (m, 2): unit vectors (see the module docstring). ``s`` (m,): increasing arc
    length of B's surface at the pairs; with ``period`` the interface is a closed curve of
    that length (the last pair connects to the first). ``gap`` (m,): initial normal gap
    (length; < 0 an interference, which the core installs at zero load before the load path:
    :mod:`hybrid.core`). ``hold_tangential`` (m,): pairs whose tangential traction is held at zero
    besides those whose both nodes cannot move tangentially (found by the core).
    ``friction``: a :class:`Friction`; or give its scalar coefficient ``mu`` instead (>= 0; 0
    frictionless, ``math.inf`` tied where closed; :meth:`Friction.of`); ``mu`` is then the
    friction's :attr:`Friction.coefficient`. ``consistent``: the consistent line
    matrix of Eqs. 13-14 (default) or its lumped form. ``name``: for messages and read-offs.
    """

    pairs: np.ndarray
    normal: np.ndarray
    tangent: np.ndarray
    s: np.ndarray
    gap: np.ndarray
    mu: float = 0.0
    hold_tangential: np.ndarray | None = None
    period: float | None = None
    consistent: bool = True
    name: str = "interface"
    friction: Friction | None = None

    def __post_init__(self) -> None:
        pairs = np.asarray(self.pairs, np.int64)
        if pairs.ndim != 2 or pairs.shape[1] != 2 or not len(pairs):
            raise ValueError(f"pairs must have shape (m, 2), m >= 1, got {pairs.shape}")
        m = len(pairs)
        arrays = {"normal": (m, 2), "tangent": (m, 2), "s": (m,), "gap": (m,)}
        for name, shape in arrays.items():
            a = np.array(getattr(self, name), float)
            if a.shape != shape or not np.isfinite(a).all():
                raise ValueError(f"interface {name} must be finite with shape {shape}, got {a.shape}")
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        for name in ("normal", "tangent"):
            if not np.allclose(np.linalg.norm(getattr(self, name), axis=1), 1.0, atol=1e-12):
                raise ValueError(f"interface {name} vectors must have unit length")
        if np.abs((self.normal * self.tangent).sum(1)).max() > 1e-12:
            raise ValueError("interface normal and tangent must be perpendicular at every pair")
        if m > 1 and not (np.diff(self.s) > 0).all():
            raise ValueError("interface arc length s must increase along the pairs")
        if self.period is not None and not self.period > self.s[-1] - self.s[0]:
            raise ValueError(f"interface period {self.period} must exceed the arc length spanned")
        if self.friction is None:
            object.__setattr__(self, "friction", Friction.of(self.mu))
        elif not isinstance(self.friction, Friction) or self.mu != 0.0:
            raise ValueError(f"give the friction of {self.name!r} as a Friction or as mu, not "
                             f"{self.friction!r} with mu={self.mu!r}")
        object.__setattr__(self, "mu", self.friction.coefficient)
        hold = np.zeros(m, bool) if self.hold_tangential is None else \
            np.asarray(self.hold_tangential, bool)
        if hold.shape != (m,):
            raise ValueError(f"hold_tangential must have shape ({m},)")
        hold.setflags(write=False)
        object.__setattr__(self, "hold_tangential", hold)
        pairs.setflags(write=False)
        object.__setattr__(self, "pairs", pairs)

    @property
    def m(self) -> int:
        return len(self.pairs)

    def line_matrix(self) -> np.ndarray:
        """``int N_i N_j ds`` (m, m) along the interface."""
        return line_matrix(self.s, self.consistent, self.period)


@dataclass(frozen=True, eq=False)
class PairSet:
    """Several interfaces' pairs concatenated in their order, as the core solves them: the
    arrays of :class:`ContactInterface` stacked (``s`` each interface's own arc length), ``mu``
    (m,) each pair's friction coefficient, the line matrix block diagonal (no segment joins
    two interfaces). ``slices``: each interface's pairs in the concatenation."""

    interfaces: tuple

    def __post_init__(self) -> None:
        itfs = tuple(self.interfaces)
        if len(itfs) < 2:
            raise ValueError(f"a pair set joins two or more interfaces, got {len(itfs)}")
        object.__setattr__(self, "interfaces", itfs)
        for name in ("pairs", "normal", "tangent", "s", "gap", "hold_tangential"):
            a = np.concatenate([getattr(i, name) for i in itfs])
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        mu = np.concatenate([np.full(i.m, i.mu) for i in itfs])
        mu.setflags(write=False)
        object.__setattr__(self, "mu", mu)
        ends = np.cumsum([0] + [i.m for i in itfs])
        object.__setattr__(self, "slices", tuple(slice(a, b) for a, b in zip(ends[:-1], ends[1:])))

    @property
    def m(self) -> int:
        return len(self.pairs)

    def line_matrix(self) -> np.ndarray:
        """``int N_i N_j ds`` (m, m), block diagonal over the interfaces."""
        M = np.zeros((self.m, self.m))
        for itf, sl in zip(self.interfaces, self.slices):
            M[sl, sl] = itf.line_matrix()
        return M


@dataclass(frozen=True, eq=False)
class ContactProblem:
    """The two-body problem the core solves.

    ``materials``: one :class:`hybrid.Material` per cell (a sequence or object array).
    ``body``: per cell 0 (body A) or 1 (body B), for point location in the recovery.
    ``element``: the element family name (``"ps4"`` hybrid or ``"q4"`` displacement).
    ``interfaces``: the contact interfaces (one :class:`ContactInterface`, a sequence of them
    with unique names, or None); the core solves :attr:`interface`, their pairs.
    ``drivers`` and ``loads`` are the load channels, in this order, that a load step
    addresses; ``monitors`` are recorded along the path. Without an ``interface`` the problem is
    linear (e.g. an open hole): one solve per load step. The structure with every driver held
    must be free of rigid-body modes (a floating body needs a driver, e.g. a force-free anchor).

    ``may_close`` (m,) bool over :attr:`interface`'s pairs, or None (all): the pairs the load
    path can close, a scene's prior (e.g. the loaded side of a clearance hole). The core then
    condenses and solves only those and checks that the others stay open; see
    :func:`hybrid.core.solve_paths`.
    """

    mesh: Mesh
    materials: Sequence
    body: np.ndarray
    element: str
    interfaces: tuple[ContactInterface, ...] | ContactInterface | None = ()
    supports: tuple[Support, ...] = ()
    drivers: tuple[Driver, ...] = ()
    loads: tuple[DistributedLoad, ...] = ()
    monitors: tuple[Monitor, ...] = ()
    may_close: np.ndarray | None = None

    def __post_init__(self) -> None:
        n = self.mesh.nnodes
        body = np.asarray(self.body, np.int8)
        if body.shape != (self.mesh.ncells,) or not np.isin(body, (0, 1)).all():
            raise ValueError(f"body must give 0 or 1 for each of the {self.mesh.ncells} cells")
        object.__setattr__(self, "body", body)
        if len(self.materials) != self.mesh.ncells:
            raise ValueError(f"got {len(self.materials)} materials for {self.mesh.ncells} cells")
        itfs = self.interfaces
        itfs = () if itfs is None else (itfs,) if isinstance(itfs, ContactInterface) else tuple(itfs)
        if not all(isinstance(i, ContactInterface) for i in itfs):
            raise ValueError("interfaces must be ContactInterface objects")
        object.__setattr__(self, "interfaces", itfs)
        for name in ("supports", "drivers", "loads", "monitors"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        names = [d.name for d in self.drivers] + [ld.name for ld in self.loads]
        if len(set(names)) != len(names):
            raise ValueError(f"load channel names must be unique, got {names}")
        for group in (self.supports, self.drivers):
            for item in group:
                _node_array(item.name, item.nodes, n)
        for item in (*self.loads, *self.monitors):
            v = item.vector if isinstance(item, DistributedLoad) else item.weights
            if len(v) != self.mesh.ndofs:
                raise ValueError(f"{item.name!r} has {len(v)} entries, the mesh {self.mesh.ndofs} dofs")
        for itf in itfs:
            if itf.pairs.min() < 0 or itf.pairs.max() >= n:
                raise ValueError(f"{itf.name} pairs refer to nodes outside 0..{n - 1}")
        if len({i.name for i in itfs}) != len(itfs):
            raise ValueError(f"interface names must be unique, got {[i.name for i in itfs]}")
        object.__setattr__(self, "interface", None if not itfs else itfs[0] if len(itfs) == 1
                           else PairSet(itfs))
        if self.may_close is not None:
            mask = np.asarray(self.may_close)
            m = 0 if self.interface is None else self.interface.m
            if mask.dtype != bool or mask.shape != (m,) or not mask.any():
                raise ValueError(f"may_close must be a boolean mask over the {m} contact pairs "
                                 f"with at least one True, got {mask.dtype} {mask.shape}")
            mask = mask.copy()
            mask.setflags(write=False)
            object.__setattr__(self, "may_close", mask)

    #: The pairs the core solves: the one interface itself, several as a :class:`PairSet`, or
    #: None without contact (set from ``interfaces``).
    interface = None

    def interface_slices(self) -> dict[str, slice]:
        """Each interface's pairs in :attr:`interface`, by interface name."""
        if len(self.interfaces) == 1:
            return {self.interfaces[0].name: slice(0, self.interfaces[0].m)}
        return {i.name: sl for i, sl in zip(self.interfaces, self.interface.slices)}

    @property
    def channels(self) -> list[str]:
        """Load channel names: the drivers', then the distributed loads'."""
        return [d.name for d in self.drivers] + [ld.name for ld in self.loads]
