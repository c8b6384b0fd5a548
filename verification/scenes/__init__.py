"""The scenes verification solves, by hybrid's names (:data:`hybrid.scenes.SCENES`): each its
hybrid case class, its solver (imported when called: dolfinx loads only then) and its
sub-command of ``python -m verification``. :func:`verification.solve`, the command line's
scene sub-commands, :func:`verification.check_supported`'s list of scenes and the README's
table of scenes (:func:`scene_table`) follow it."""
from __future__ import annotations

import importlib
from dataclasses import dataclass

import hybrid

__all__ = ["Scene", "SCENES", "scene_of", "scene_table"]


@dataclass(frozen=True)
class Scene:
    """One scene: ``name`` (hybrid's registry key), ``command`` (its sub-command, hybrid's),
    ``case`` (the hybrid case class), ``solver`` (``"module:function"`` in verification,
    called as ``function(case, **options)``), ``description`` (one line for ``--help``)."""

    name: str
    command: str
    case: type
    solver: str
    description: str

    def solve(self, case, **options):
        """Solve ``case`` with this scene's solver."""
        module, function = self.solver.split(":")
        return getattr(importlib.import_module(f"verification.{module}"), function)(case, **options)


def _scene(name: str, solver: str, description: str) -> Scene:
    h = hybrid.scenes.SCENES[name]
    return Scene(name, h.command, h.case, solver, description)


#: The scenes by name (the same names and commands as hybrid's).
SCENES = {s.name: s for s in (
    _scene("punch", "scenes.punch:solve_punch",
           "solve one punch case and write its surface stresses as JSON"),
    _scene("pin", "scenes.pin:solve_pin",
           "solve one pin-loaded hole and write its hole-edge stresses as JSON"),
    _scene("open_hole", "scenes.open_hole:solve_open_hole",
           "solve one open hole and write its hole-edge stresses and K_T as JSON"),
    _scene("two_pin", "scenes.two_pin:solve_two_pin",
           "solve one two-pin row and write its load share and hole-edge stresses as JSON"),
)}


def scene_of(case) -> Scene:
    """The registered scene of ``case``'s class; ValueError naming the classes otherwise."""
    for s in SCENES.values():
        if type(case) is s.case:
            return s
    raise ValueError(f"verification solves no {type(case).__name__}: give one of "
                     f"{', '.join(s.case.__name__ for s in SCENES.values())}")


def scene_table() -> str:
    """The README's table of scenes (Markdown), from both registries: per scene of
    :data:`hybrid.scenes.SCENES` (verification's are among them) its name, both commands
    (``-`` where verification has none), its case class and what it solves (hybrid's
    description). ``python scripts/scene_table.py``
    writes it into the README."""
    rows = ["| scene | hybrid | verification | case | what it solves |", "|---|---|---|---|---|"]
    for name, h in hybrid.scenes.SCENES.items():
        v = SCENES.get(name)
        check = f"`python -m verification {v.command} --file case.toml`" if v else "-"
        rows.append(f"| `{name}` | `python -m hybrid {h.command} --file case.toml` | {check} | "
                    f"`hybrid.{h.case.__name__}` | {h.description} |")
    return "\n".join(rows) + "\n"
