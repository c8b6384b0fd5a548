"""The punch problem's definition: frozen, validated, hashable dataclasses.

Half model by symmetry about x = 0 (the paper's Fig. 1). The punch occupies
``0 <= x <= w, 0 <= y <= punch_height`` and the block ``0 <= x <= block_width,
-block_depth <= y <= 0``; they touch along ``y = 0, 0 <= x <= w``. Lengths are in any
unit (the paper's cases use w = 1), moduli in the matching stress unit (10^6 psi for the
paper's cases). Stresses are tension positive; the punch is pressed in -y.
"""
from __future__ import annotations

import hashlib
import json
import math
from dataclasses import asdict, dataclass, field, fields, replace
from enum import Enum
from typing import Any

import numpy as np

from .linalg import Backend
from .materials import STEEL, Material

__all__ = ["ProfileKind", "Profile", "Model", "Geometry", "ElementFamily", "MeshSpec", "Control", "Load",
           "ContactAlgorithm", "SolverOptions", "PunchCase"]


def _check(cond: bool, message: str) -> None:
    if not cond:
        raise ValueError(message)


def _finite_positive(name: str, value: float) -> None:
    _check(isinstance(value, (int, float)) and math.isfinite(value) and value > 0,
           f"{name} must be a finite positive number, got {value!r}")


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
        object.__setattr__(self, "kind", ProfileKind(self.kind))
        object.__setattr__(self, "radius", float(self.radius))
        if self.kind is ProfileKind.FLAT:
            _check(self.radius == 0.0, f"a flat profile takes no radius, got {self.radius!r}")
        else:
            _finite_positive("profile radius", self.radius)

    def gap(self, x: np.ndarray, w: float) -> np.ndarray:
        """Initial gap (length, >= 0) between the punch face and the block surface at x (>= 0)."""
        x = np.abs(np.asarray(x, float))
        if self.kind is ProfileKind.FLAT:
            return np.zeros_like(x)
        if self.kind is ProfileKind.ROUNDED:
            _check(self.radius <= w, f"edge radius {self.radius} exceeds the half-width {w}")
            s = np.clip(x - (w - self.radius), 0.0, None)
            return self.radius - np.sqrt(np.clip(self.radius ** 2 - s ** 2, 0.0, None))
        _check(self.radius >= w, f"cylinder radius {self.radius} is smaller than the half-width {w}")
        return self.radius - np.sqrt(self.radius ** 2 - x ** 2)


class Model(str, Enum):
    """Which part of the problem is meshed.

    ``HALF``: x >= 0 with symmetry conditions on x = 0 (the paper's Fig. 1); valid only when
    both materials are mirror symmetric about x = 0 (fiber angle 0 or 90 degrees).
    ``FULL``: both halves, mirrored mesh; needed for off-axis plies. ``AUTO``: ``HALF`` when
    it is valid, else ``FULL``.
    """

    AUTO = "auto"
    HALF = "half"
    FULL = "full"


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
        object.__setattr__(self, "model", Model(self.model))
        for f in fields(self):
            if f.name != "model":
                _finite_positive(f.name, getattr(self, f.name))
        _check(self.block_width > self.half_width,
               f"block_width {self.block_width} must exceed the punch half-width {self.half_width}")


class ElementFamily(str, Enum):
    """Element formulation: ``PS`` hybrid stress (ps4 + ps5 transitions), ``Q`` displacement (q4 + q5)."""

    PS = "ps4"
    Q = "q4"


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
        object.__setattr__(self, "element", ElementFamily(self.element))
        _check(isinstance(self.level, int) and 0 <= self.level <= 8,
               f"mesh level must be an integer in 0..8, got {self.level!r}")
        _check(isinstance(self.grading, (int, float)) and 1.0 <= self.grading <= 4.0,
               f"mesh grading must lie in [1, 4], got {self.grading!r}")
        _check(isinstance(self.edge_cells, int) and 1 <= self.edge_cells <= 20,
               f"edge_cells must be an integer in 1..20, got {self.edge_cells!r}")


class Control(str, Enum):
    """What the load prescribes at the punch top (a rigid platen: all top nodes move together in y)."""

    DISPLACEMENT = "displacement"
    FORCE = "force"


@dataclass(frozen=True)
class Load:
    """The final load, reached proportionally from zero.

    ``DISPLACEMENT``: ``value`` is the downward platen displacement (length, > 0).
    ``FORCE``: ``value`` is the average pressure ``-sigma_AV = P / w`` (stress, > 0), with P
    the total downward force on the half model per unit thickness.
    """

    control: Control = Control.DISPLACEMENT
    value: float = 1e-3

    def __post_init__(self) -> None:
        object.__setattr__(self, "control", Control(self.control))
        _finite_positive("load value", self.value)


class ContactAlgorithm(str, Enum):
    """``INCREMENTAL``: the paper's Fig. 2 (event-driven increments + stick/slide inner loop).
    ``ACTIVE_SET``: a primal-dual active-set (semi-smooth Newton) solve of the same discrete
    problem in as many load steps as ``SolverOptions.steps``."""

    INCREMENTAL = "incremental"
    ACTIVE_SET = "active-set"


@dataclass(frozen=True)
class SolverOptions:
    """Contact-solver settings.

    ``steps``: load steps of the active-set solver (the incremental solver sizes its own).
    ``max_increments``: bound on the incremental solver's state-change events.
    ``max_inner``: bound on stick/slide (or active-set) iterations per step.
    ``tol``: relative tolerance of the Coulomb and contact conditions.
    ``backend``: sparse direct solver of the one factorization (:class:`hybrid.linalg.Backend`).
    ``condition_estimate``: also estimate the 1-norm condition number of the structure
    stiffness on the free dofs (a few extra solves; ``stats["stiffness_condition"]``).
    """

    algorithm: ContactAlgorithm = ContactAlgorithm.INCREMENTAL
    steps: int = 1
    max_increments: int = 2000
    max_inner: int = 200
    tol: float = 1e-9
    backend: Backend = Backend.AUTO
    condition_estimate: bool = False

    def __post_init__(self) -> None:
        object.__setattr__(self, "algorithm", ContactAlgorithm(self.algorithm))
        _check(isinstance(self.condition_estimate, bool),
               f"condition_estimate must be true or false, got {self.condition_estimate!r}")
        object.__setattr__(self, "backend", Backend(self.backend))
        for name in ("steps", "max_increments", "max_inner"):
            v = getattr(self, name)
            _check(isinstance(v, int) and v >= 1, f"{name} must be a positive integer, got {v!r}")
        _check(isinstance(self.tol, float) and 0 < self.tol < 1e-2,
               f"tol must be a float in (0, 1e-2), got {self.tol!r}")


_SUBSPECS = {"geometry": Geometry, "profile": Profile, "mesh": MeshSpec, "load": Load,
             "solver": SolverOptions}


@dataclass(frozen=True)
class PunchCase:
    """One punch/contact problem.

    ``block``: the composite half-space material; ``punch``: the indentor (default steel,
    E = 30e6 psi, nu = 0.3). ``mu``: Coulomb friction coefficient (>= 0; ``math.inf``
    means bonded, full stick). The other fields are the specs documented in this module.
    """

    block: Material
    punch: Material = STEEL
    mu: float = 0.0
    geometry: Geometry = field(default_factory=Geometry)
    profile: Profile = field(default_factory=Profile)
    mesh: MeshSpec = field(default_factory=MeshSpec)
    load: Load = field(default_factory=Load)
    solver: SolverOptions = field(default_factory=SolverOptions)
    name: str = ""

    def __post_init__(self) -> None:
        _check(isinstance(self.block, Material), f"block must be a Material, got {self.block!r}")
        _check(isinstance(self.punch, Material), f"punch must be a Material, got {self.punch!r}")
        mu = float(self.mu)
        _check(mu >= 0.0 and not math.isnan(mu), f"friction coefficient mu must be >= 0, got {self.mu!r}")
        object.__setattr__(self, "mu", mu)
        for name, cls in _SUBSPECS.items():
            _check(isinstance(getattr(self, name), cls), f"{name} must be a {cls.__name__}")
        if self.geometry.model is Model.HALF and not self.mirror_symmetric:
            raise ValueError(
                f"fiber angles (block {self.block.angle} deg, punch {self.punch.angle} deg) couple "
                "normal and shear stress, so the problem is not symmetric about x = 0 and the half "
                "model does not apply; use geometry model 'full' or 'auto'")
        if self.profile.kind is not ProfileKind.FLAT:
            self.profile.gap(np.array([self.geometry.half_width]), self.geometry.half_width)

    @property
    def mirror_symmetric(self) -> bool:
        """True if both materials are symmetric about x = 0 (no normal-shear coupling)."""
        return all(abs(C[0, 2]) + abs(C[1, 2]) <= 1e-12 * np.abs(C).max()
                   for C in (self.block.compliance, self.punch.compliance))

    @property
    def full_model(self) -> bool:
        """Whether the solver meshes both halves (see :class:`Model`)."""
        if self.geometry.model is Model.AUTO:
            return not self.mirror_symmetric
        return self.geometry.model is Model.FULL

    def with_(self, **changes: Any) -> "PunchCase":
        """A copy with fields replaced; nested specs may be given as dicts of their fields,
        e.g. ``case.with_(mu=0.2, mesh={"level": 2})``."""
        for name, cls in _SUBSPECS.items():
            if isinstance(changes.get(name), dict):
                changes[name] = replace(getattr(self, name), **changes[name])
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain data (JSON-able) identifying the case completely."""
        out: dict = {"name": self.name, "block": self.block.to_dict(), "punch": self.punch.to_dict(),
                     "mu": self.mu}
        for name in _SUBSPECS:
            out[name] = {k: (v.value if isinstance(v, Enum) else v)
                         for k, v in asdict(getattr(self, name)).items()}
        return out

    @classmethod
    def from_dict(cls, data: dict) -> "PunchCase":
        """Inverse of :meth:`to_dict`; unknown keys raise ``ValueError`` naming them."""
        data = dict(data)
        known = {"name", "block", "punch", "mu", *_SUBSPECS}
        unknown = set(data) - known
        _check(not unknown, f"unknown case keys {sorted(unknown)}; known: {sorted(known)}")
        _check("block" in data, "a case needs a 'block' material")
        kwargs: dict = {"block": Material.from_dict(data["block"])}
        if "punch" in data:
            kwargs["punch"] = Material.from_dict(data["punch"])
        for name in ("name", "mu"):
            if name in data:
                kwargs[name] = data[name]
        for name, spec in _SUBSPECS.items():
            if name in data:
                sub = dict(data[name])
                allowed = {f.name for f in fields(spec)}
                bad = set(sub) - allowed
                _check(not bad, f"unknown {name} keys {sorted(bad)}; known: {sorted(allowed)}")
                kwargs[name] = spec(**sub)
        return cls(**kwargs)

    def key(self) -> str:
        """A hash of every parameter that affects the solution (the name excluded)."""
        d = self.to_dict()
        d.pop("name")
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]
