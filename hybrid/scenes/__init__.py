"""Scenes: each module turns one kind of case into the core's :class:`hybrid.problem.ContactProblem`
and load path, and reads the result off in its own terms. A new scene is a new module here and
an entry of :data:`SCENES`, from which :func:`solve`, the command line (one sub-command per
scene), its TOML reader and ``example --scene`` are generated."""
from __future__ import annotations

from dataclasses import dataclass, fields
from pathlib import Path
from typing import Callable

from . import open_hole, pin, punch, two_pin
from .open_hole import OpenHoleCase, solve_open_hole
from .pin import PinCase, solve_pin
from .punch import PunchCase, solve_punch
from .two_pin import TwoPinCase, solve_two_pin

__all__ = ["Scene", "SCENES", "SOLVERS", "scene_of", "solve", "describe"]

_DATA = Path(__file__).resolve().parent.parent / "data"


@dataclass(frozen=True)
class Scene:
    """One registered scene.

    ``name``: the scene's name (``example --scene``, the registry key); ``command``: its
    sub-command of ``python -m hybrid``; ``case``: its case dataclass; ``solve``: its solver
    (``solve(case, **options)``); ``example``: a commented TOML case file (in ``hybrid/data``);
    ``description``: one line for ``--help``; ``describe``: its case's solver-neutral
    description (``describe(case) -> SceneDescription``, :mod:`hybrid.description`);
    ``file_keys``: top-level TOML keys beyond the case's own fields (e.g. ``plate_row``, a
    paper table row for the plate).
    """

    name: str
    command: str
    case: type
    solve: Callable
    example: Path
    description: str
    describe: Callable
    file_keys: frozenset = frozenset()

    @property
    def keys(self) -> frozenset:
        """Every top-level key a TOML file of this scene may have."""
        return frozenset(f.name for f in fields(self.case)) | self.file_keys


_PLATE_ROW = frozenset({"plate_row", "reading", "angle", "plane"})

#: The scenes by name.
SCENES = {s.name: s for s in (
    Scene("punch", "solve", PunchCase, solve_punch, _DATA / "example_case.toml",
          "an elastic punch pressed into an orthotropic block (the paper's problem)",
          punch.describe, frozenset({"base", "reading", "angle"})),
    Scene("pin", "pin", PinCase, solve_pin, _DATA / "example_pin.toml",
          "a pin-loaded hole (bolted-joint bearing; clearance, interference, bypass)", pin.describe,
          _PLATE_ROW),
    Scene("open_hole", "open-hole", OpenHoleCase, solve_open_hole,
          _DATA / "example_open_hole.toml",
          "an open hole under a bypass stress (its stress concentration)", open_hole.describe,
          _PLATE_ROW),
    Scene("two_pin", "two-pin", TwoPinCase, solve_two_pin, _DATA / "example_two_pin.toml",
          "two pinned holes in a row behind one rigid link (the load share)", two_pin.describe,
          _PLATE_ROW),
)}

#: The solver of each scene's case class.
SOLVERS = {s.case: s.solve for s in SCENES.values()}


def scene_of(case) -> Scene:
    """The registered scene whose case class ``case`` is an instance of."""
    for s in SCENES.values():
        if type(case) is s.case:
            return s
    raise ValueError(f"no scene solves a {type(case).__name__}: give one of "
                     f"{', '.join(s.case.__name__ for s in SCENES.values())}")


def solve(case, **options):
    """Solve ``case`` with its scene's solver (:data:`SCENES`); ``options`` (e.g.
    ``progress``) go to that solver."""
    return scene_of(case).solve(case, **options)


def describe(case):
    """The solver-neutral description of ``case`` by its scene (:mod:`hybrid.description`)."""
    return scene_of(case).describe(case)
