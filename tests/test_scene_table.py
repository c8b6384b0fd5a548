"""The registries drive what the user reads: the README's table of scenes is the one
generated from ``hybrid.scenes.SCENES`` and ``verification.scenes.SCENES``, and both command
lines' ``--help`` list exactly the registered scenes (numpy only, no dolfinx)."""
import dataclasses
import importlib.util
import re
from pathlib import Path

import pytest

import hybrid
import hybrid.cli
import verification.cli
import verification.scenes
from verification.scenes import scene_table

ROOT = Path(__file__).resolve().parents[1]
_spec = importlib.util.spec_from_file_location("scene_table_script",
                                               ROOT / "scripts" / "scene_table.py")
script = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(script)


def readme_table() -> str:
    return script.split((ROOT / "README.md").read_text())[1]


def test_the_readmes_table_of_scenes_is_the_registries():
    assert readme_table() == scene_table(), "run python scripts/scene_table.py"


@pytest.fixture
def extra_scene(monkeypatch):
    """A third registered scene ("slot", an open hole under another name) in both registries."""
    h = dataclasses.replace(hybrid.scenes.SCENES["open_hole"], name="slot", command="slot",
                            description="a slot")
    v = dataclasses.replace(verification.scenes.SCENES["open_hole"], name="slot", command="slot")
    monkeypatch.setitem(hybrid.scenes.SCENES, "slot", h)
    monkeypatch.setitem(verification.scenes.SCENES, "slot", v)
    return h


def test_a_scene_registered_without_the_readme_fails_the_readme_check(extra_scene):
    table = scene_table()
    assert "| `slot` | `python -m hybrid slot --file case.toml` |" in table
    assert "`python -m verification slot --file case.toml`" in table
    assert readme_table() != table
    assert script.main(["--check"]) == 1


def test_a_scene_only_hybrid_has_gets_no_verification_command(monkeypatch):
    h = dataclasses.replace(hybrid.scenes.SCENES["pin"], name="lug", command="lug")
    monkeypatch.setitem(hybrid.scenes.SCENES, "lug", h)
    row = "| `lug` | `python -m hybrid lug --file case.toml` | - | `hybrid.PinCase` |"
    assert row in scene_table()


@pytest.mark.parametrize("text", ["no markers\n", "<!-- scenes:end -->\n<!-- scenes:begin -->\n"],
                         ids=["none", "reversed"])
def test_a_readme_without_its_markers_is_named(text):
    with pytest.raises(ValueError, match="scenes:begin"):
        script.split(text)


def _choices(parser) -> set[str]:
    """The sub-commands a parser's --help lists (the usage line's {a,b,...})."""
    return set(re.search(r"\{([^}]*)\}", parser.format_help()).group(1).split(","))


def test_hybrid_help_lists_exactly_the_registered_scenes():
    # besides the scenes' commands (and the punch's alias "punch" of "solve"): list, example,
    # sweep, which are no scenes
    scenes = hybrid.scenes.SCENES.values()
    commands = {s.command for s in scenes} | {
        s.name for s in scenes if s.name != s.command.replace("-", "_")}
    assert _choices(hybrid.cli._parser()) == commands | {"list", "example", "sweep"}


def test_verification_help_lists_exactly_the_registered_scenes():
    # besides the scenes' commands: catalogue (the paper's extreme cases), no scene
    commands = {s.command for s in verification.scenes.SCENES.values()}
    assert commands == {s.command for s in hybrid.scenes.SCENES.values()}
    assert _choices(verification.cli._parser()) == commands | {"catalogue"}


def test_a_registered_scene_appears_in_both_helps(extra_scene, monkeypatch):
    monkeypatch.setitem(hybrid.cli._COMMANDS, "slot", hybrid.cli._COMMANDS["open_hole"])
    monkeypatch.setitem(verification.cli._ARGUMENTS, "slot",
                        verification.cli._ARGUMENTS["open_hole"])
    assert "slot" in _choices(hybrid.cli._parser())
    assert "slot" in _choices(verification.cli._parser())
