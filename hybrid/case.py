"""Specs shared by every scene: frozen, validated, hashable dataclasses, and the machinery that
turns a scene's case into plain data and back.

Loads: a case's load is a :class:`Load` (one proportional step from zero, as in the paper) or
a history, a sequence of :class:`LoadStep`. Scenes say what ``normal`` and ``tangential`` mean
for them (for the punch: the average pressure and shear traction on the punch face, or the
platen displacements).
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import MISSING, asdict, dataclass, fields, replace
from enum import Enum
from typing import Any, ClassVar, Union

import numpy as np

from .validate import boolean, integer, real
from .linalg import Backend
from .materials import Material, Plane
from .strength.laminate import Laminate

__all__ = ["Model", "ElementFamily", "Control", "Load", "LoadStep", "LoadSpec", "history",
           "ContactAlgorithm", "SolverOptions", "CaseData", "LaminatePlate", "PinnedPlate",
           "spec_from_dict"]


def _check(cond: bool, message: str) -> None:
    if not cond:
        raise ValueError(message)


def _enum(cls, name: str, value):
    try:
        return cls(value)
    except ValueError:
        raise ValueError(f"{name} must be one of {[e.value for e in cls]}, got {value!r}") from None


class Model(str, Enum):
    """Which part of a symmetric problem is meshed.

    ``HALF``: one side of the symmetry line, with symmetry conditions on it; valid only when
    the materials are mirror symmetric about it and the load is too. ``FULL``: both halves,
    mirrored mesh; needed for off-axis plies and tangential loads. ``AUTO``: ``HALF`` when it
    is valid, else ``FULL``.
    """

    AUTO = "auto"
    HALF = "half"
    FULL = "full"


class ElementFamily(str, Enum):
    """Element formulation: ``PS`` hybrid stress (ps4 + ps5 transitions), ``Q`` displacement (q4 + q5)."""

    PS = "ps4"
    Q = "q4"


class Control(str, Enum):
    """What a load channel prescribes: a displacement or a force."""

    DISPLACEMENT = "displacement"
    FORCE = "force"


@dataclass(frozen=True)
class Load:
    """The final load, reached proportionally from zero (a one-step history).

    ``DISPLACEMENT``: ``value`` is the downward platen displacement (length, > 0).
    ``FORCE``: ``value`` is the average pressure ``-sigma_AV = P / w`` (stress, > 0), with P
    the total downward force on the modelled face per unit thickness.
    """

    control: Control = Control.DISPLACEMENT
    value: float = 1e-3

    def __post_init__(self) -> None:
        object.__setattr__(self, "control", _enum(Control, "load control", self.control))
        object.__setattr__(self, "value", real("load value", self.value, positive=True))


@dataclass(frozen=True)
class LoadStep:
    """One step of a load history: the load moves linearly from where the previous step ended
    to this target.

    Under ``FORCE`` control ``normal`` is the average pressure on the loaded face (stress, > 0
    pressing) and ``tangential`` the average shear traction on it (along +x for the punch);
    under ``DISPLACEMENT`` control they are the loading member's displacements (``normal``
    toward the other body, ``tangential`` along +x). Values may decrease (unloading) and
    change sign (cycles).
    """

    normal: float
    tangential: float = 0.0
    control: Control = Control.FORCE

    def __post_init__(self) -> None:
        object.__setattr__(self, "normal", real("load step normal", self.normal))
        object.__setattr__(self, "tangential", real("load step tangential", self.tangential))
        object.__setattr__(self, "control", _enum(Control, "load step control", self.control))


LoadSpec = Union[Load, tuple]


def history(load: LoadSpec) -> tuple[LoadStep, ...]:
    """The load as a sequence of steps (a :class:`Load` is one step from zero)."""
    if isinstance(load, Load):
        return (LoadStep(load.value, 0.0, load.control),)
    return load


def _load_spec(value) -> LoadSpec:
    """A :class:`Load`, or a non-empty tuple of :class:`LoadStep`, from what a user gave."""
    if isinstance(value, Load):
        return value
    if isinstance(value, LoadStep):
        return (value,)
    if isinstance(value, dict):
        if "steps" not in value:
            return spec_from_dict(Load, value, "load")
        _check(set(value) == {"steps"}, "a load is either [load] fields (control, value) or "
               f"[[load.steps]] tables, not both: got keys {sorted(value)}")
        value = value["steps"]
    if isinstance(value, (list, tuple)):
        _check(len(value) > 0, "a load history needs at least one step")
        steps = []
        for i, st in enumerate(value):
            if isinstance(st, dict):
                st = spec_from_dict(LoadStep, st, f"load step {i + 1}")
            _check(isinstance(st, LoadStep), f"load step {i + 1} must be a LoadStep, got {st!r}")
            steps.append(st)
        return tuple(steps)
    raise ValueError(f"load must be a Load, a LoadStep or a list of LoadSteps, got {value!r}")


class ContactAlgorithm(str, Enum):
    """``INCREMENTAL``: the paper's Fig. 2 (event-driven increments + stick/slide inner loop).
    ``ACTIVE_SET``: a primal-dual active-set (semi-smooth Newton) solve of the same discrete
    problem in ``SolverOptions.steps`` sub-steps per load step."""

    INCREMENTAL = "incremental"
    ACTIVE_SET = "active-set"


@dataclass(frozen=True)
class SolverOptions:
    """Contact-solver settings.

    ``steps``: sub-steps per load step of the active-set solver (the incremental solver sizes
    its own). ``max_increments``: bound on the incremental solver's state-change events per
    load step. ``max_inner``: bound on stick/slide (or active-set) iterations per increment.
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
        object.__setattr__(self, "algorithm", _enum(ContactAlgorithm, "solver algorithm", self.algorithm))
        object.__setattr__(self, "condition_estimate",
                           boolean("condition_estimate", self.condition_estimate))
        object.__setattr__(self, "backend", _enum(Backend, "solver backend", self.backend))
        for name in ("steps", "max_increments", "max_inner"):
            object.__setattr__(self, name, integer(name, getattr(self, name), lo=1))
        tol = real("tol", self.tol)
        _check(0 < tol < 1e-2, f"tol must lie in (0, 1e-2), got {self.tol!r}")
        object.__setattr__(self, "tol", tol)


def spec_from_dict(cls, data, what: str):
    """``cls(**data)`` for a spec dataclass; unknown keys raise ``ValueError`` naming them."""
    _check(isinstance(data, dict), f"{what} must be a table of fields, got {data!r}")
    allowed = {f.name for f in fields(cls)}
    bad = set(data) - allowed
    _check(not bad, f"unknown {what} keys {sorted(bad)}; known: {sorted(allowed)}")
    return cls(**data)


def _plain(v):
    return v.value if isinstance(v, Enum) else v


class CaseData:
    """Plain-data machinery of a scene's case dataclass.

    A subclass declares ``_MATERIALS`` (names of its :class:`Material` fields) and ``_SPECS``
    (``{field name: spec dataclass}``; the constructor also takes a dict of a spec's fields);
    its ``load`` field is a :data:`LoadSpec`. It gets :meth:`with_`, :meth:`to_dict`,
    :meth:`from_dict` and :meth:`key`.
    """

    _MATERIALS: ClassVar[tuple[str, ...]] = ()
    _SPECS: ClassVar[dict] = {}

    def _check_fields(self) -> None:
        for name in self._MATERIALS:
            _check(isinstance(getattr(self, name), Material),
                   f"{name} must be a Material, got {getattr(self, name)!r}")
        for name, cls in self._SPECS.items():
            if isinstance(getattr(self, name), dict):
                object.__setattr__(self, name, spec_from_dict(cls, getattr(self, name), name))
            _check(isinstance(getattr(self, name), cls), f"{name} must be a {cls.__name__}")
        if any(f.name == "load" for f in fields(self)):   # a scene without a load has no history
            object.__setattr__(self, "load", _load_spec(self.load))
            # the scenes ask for it repeatedly: one scan of the history per case, not per question
            object.__setattr__(self, "_tangential", any(st.tangential != 0.0 for st in self.history))
        _check(isinstance(self.name, str), f"case name must be a string, got {self.name!r}")

    @property
    def history(self) -> tuple[LoadStep, ...]:
        """The load as a sequence of :class:`LoadStep` (a :class:`Load` is one step)."""
        return history(self.load)

    @property
    def mirror_symmetric(self) -> bool:
        """True if every material is symmetric about the model's symmetry line (no
        normal-shear coupling: fiber angle 0 or 90 degrees)."""
        return all(abs(C[0, 2]) + abs(C[1, 2]) <= 1e-12 * np.abs(C).max()
                   for C in (getattr(self, name).compliance for name in self._MATERIALS))

    @property
    def tangential(self) -> bool:
        """Whether any load step has a tangential load (which breaks the symmetry)."""
        return self._tangential

    def _full(self, model: Model) -> bool:
        """Whether ``model`` (:class:`Model`) means meshing both halves for this case."""
        if model is Model.AUTO:
            return not self.mirror_symmetric or self.tangential
        return model is Model.FULL

    def with_(self, **changes: Any):
        """A copy with fields replaced; nested specs may be given as dicts of their fields,
        e.g. ``case.with_(mu=0.2, mesh={"level": 2})``; ``load`` as a :class:`Load`, a dict of
        its fields, or a list of :class:`LoadStep` (or dicts of their fields)."""
        for name, cls in self._SPECS.items():
            if isinstance(changes.get(name), dict):
                changes[name] = replace(getattr(self, name), **changes[name])
        load = changes.get("load")
        if isinstance(load, dict) and isinstance(self.load, Load) and "steps" not in load:
            changes["load"] = replace(self.load, **load)
        return replace(self, **changes)

    def to_dict(self) -> dict:
        """Plain data (JSON-able) identifying the case completely."""
        out: dict = {"name": self.name}
        for f in fields(self):
            v = getattr(self, f.name)
            if f.name in self._MATERIALS:
                out[f.name] = v.to_dict()
            elif f.name in self._SPECS:
                out[f.name] = {k: _plain(x) for k, x in asdict(v).items()}
            elif f.name == "load":
                out["load"] = ({k: _plain(x) for k, x in asdict(v).items()} if isinstance(v, Load)
                               else {"steps": [{k: _plain(x) for k, x in asdict(s).items()} for s in v]})
            elif f.name != "name":
                out[f.name] = v
        return out

    @classmethod
    def from_dict(cls, data: dict):
        """Inverse of :meth:`to_dict`; unknown keys raise ``ValueError`` naming them."""
        _check(isinstance(data, dict), f"a case must be a table of fields, got {data!r}")
        data = dict(data)
        known = {f.name for f in fields(cls)}
        unknown = set(data) - known
        _check(not unknown, f"unknown case keys {sorted(unknown)}; known: {sorted(known)}")
        missing = [f.name for f in fields(cls) if f.name not in data
                   and f.default is MISSING and f.default_factory is MISSING]
        _check(not missing, f"a {cls.__name__.removesuffix('Case').lower()} case needs "
               + " and ".join(f"a [{n}] table" if n in cls._MATERIALS else f"a {n!r} value"
                              for n in missing))
        kwargs: dict = {}
        for name, v in data.items():
            if name in cls._MATERIALS:
                _check(isinstance(v, dict), f"{name} must be a table of material constants, got {v!r}")
                kwargs[name] = Material.from_dict(v)
            elif name in cls._SPECS:
                kwargs[name] = spec_from_dict(cls._SPECS[name], v, name)
            elif name == "load":
                kwargs[name] = _load_spec(v)
            else:
                kwargs[name] = v
        return cls(**kwargs)

    def key(self) -> str:
        """A hash of every parameter that affects the solution (the name excluded)."""
        d = self.to_dict()
        d.pop("name")
        return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()[:16]


class PinnedPlate:
    """A case mixin (before :class:`CaseData`) for a plate with pinned holes (the pin and
    two-pin scenes): fields ``plate``, ``pin``, ``radius``, ``core``, ``model``."""

    def _check_pinned(self) -> None:
        """The checks the pinned scenes share, to call before their own: the pin by default
        steel (E = 30, nu = 0.3) in the plate's 2D idealisation; the fields; plate and pin in
        one idealisation; ``radius`` > 0; ``core`` in (0, 0.5]; the ``model``, half only for a
        plate mirror symmetric about the load axis."""
        if self.pin is None:
            plane = self.plate.plane if isinstance(self.plate, Material) else Plane.STRESS
            object.__setattr__(self, "pin", Material.isotropic(30.0, 0.3, plane))
        self._check_fields()
        _check(self.plate.plane is self.pin.plane,
               f"plate ({self.plate.plane.value}) and pin ({self.pin.plane.value}) must use the same "
               "2D idealisation")
        object.__setattr__(self, "radius", real("radius", self.radius, positive=True))
        object.__setattr__(self, "core", real("core", self.core, positive=True, hi=0.5))
        object.__setattr__(self, "model", _enum(Model, "model", self.model))
        if self.model is Model.HALF:
            _check(self.mirror_symmetric,
                   f"a plate fiber angle of {self.plate.angle} deg couples normal and shear stress: "
                   "the problem is not symmetric about the load axis; use model 'full' or 'auto'")


class LaminatePlate:
    """A case mixin (before :class:`CaseData`) for a ``plate`` that may be a
    :class:`hybrid.Laminate`: then the case's ``laminate`` field holds it and ``plate`` becomes
    its smeared material ``laminate.material``; its plies and angles go to and come from the
    case's plain data as a ``laminate`` table."""

    def _take_laminate(self) -> None:
        """To call first in ``__post_init__``."""
        if isinstance(self.plate, Laminate):
            object.__setattr__(self, "laminate", self.plate)
            object.__setattr__(self, "plate", self.plate.material)
        elif self.laminate is not None:
            _check(isinstance(self.laminate, Laminate), f"laminate must be a Laminate, got {self.laminate!r}")
            _check(self.plate == self.laminate.material,
                   "plate and laminate disagree: give the plate as the Laminate (plate=laminate) or "
                   "laminate=None with another plate material")

    def to_dict(self) -> dict:
        """:meth:`CaseData.to_dict`, with the laminate's plies and angles when the plate is a
        laminate (no ``laminate`` key otherwise, so a Material plate's case key is unchanged)."""
        out = super().to_dict()
        out.pop("laminate")
        if self.laminate is not None:
            out["laminate"] = self.laminate.to_dict()
        return out

    @classmethod
    def from_dict(cls, data: dict):
        """:meth:`CaseData.from_dict`; a ``laminate`` table (plies, angles) gives the plate
        (a ``plate`` table beside it must be its smeared material)."""
        data = dict(data) if isinstance(data, dict) else data
        if isinstance(data, dict) and isinstance(data.get("laminate"), dict):
            data["laminate"] = Laminate.from_dict(data["laminate"])
            data.setdefault("plate", data["laminate"].material.to_dict())
        return super().from_dict(data)
