"""The import graph of the packages has no cycle between modules (a package's ``__init__``
re-exporting its modules is not counted: the modules import each other, never through it)."""
import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("hybrid", "verification", "paper_figures", "studies")


def _modules() -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in (ROOT / pkg).rglob("*.py"):
            parts = path.relative_to(ROOT).with_suffix("").parts
            out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def _graph(mods: dict[str, Path]) -> dict[str, set[str]]:
    """Module -> the modules it imports anywhere in its body (function-level imports too)."""
    packages = {m for m, p in mods.items() if p.name == "__init__.py"}
    graph = {}
    for name, path in mods.items():
        here = name if path.name == "__init__.py" else name.rpartition(".")[0]
        deps = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                base = here.split(".")[:len(here.split(".")) - node.level + 1] if node.level else []
                mod = ".".join(base + ([node.module] if node.module else []))
                named = [f"{mod}.{a.name}" for a in node.names if f"{mod}.{a.name}" in mods]
                targets = named or [mod]
            elif isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            else:
                continue
            deps |= {t for t in targets if t in mods and t != name and t not in packages}
        graph[name] = deps
    return graph


def _cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """Strongly connected components of more than one module (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on.add(v)
        for w in graph[v]:
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def test_the_module_import_graph_has_no_cycle():
    assert _cycles(_graph(_modules())) == []


@pytest.mark.parametrize("edges, cycle", [({"a": {"b"}, "b": {"a"}}, [["a", "b"]]),
                                          ({"a": {"b"}, "b": set()}, [])], ids=["cycle", "none"])
def test_the_cycle_finder(edges, cycle):
    assert _cycles(edges) == cycle


def test_no_hybrid_scene_imports_another_scene():
    # a scene is its module and its mesher (hybrid/scenes/<name>.py, <name>_mesh.py); what two
    # scenes share lives in the core (e.g. hybrid.meshing)
    graph = _graph(_modules())
    prefix = "hybrid.scenes."
    scene = {m: m[len(prefix):].removesuffix("_mesh") for m in graph if m.startswith(prefix)}
    crossing = {m: sorted(d for d in graph[m] if d in scene and scene[d] != scene[m])
                for m in scene}
    assert {m: d for m, d in crossing.items() if d} == {}


def test_no_verification_scene_imports_another_and_the_generic_layer_imports_none():
    # verification mirrors hybrid: a scene is verification/scenes/<name>.py with its
    # <name>_meshing.py and <name>_result.py; the rest of the package (model, forms, nonlinear,
    # readoff, tags, result, ...) imports no scene, except the registry's users (the package's
    # entry points, the command line, check_supported's scene list, and the punch-only
    # catalogue, compare and report tools)
    graph = _graph(_modules())
    prefix = "verification.scenes."
    scene = {m: m[len(prefix):].removesuffix("_meshing").removesuffix("_result")
             for m in graph if m.startswith(prefix)}
    crossing = {m: sorted(d for d in graph[m] if d in scene and scene[d] != scene[m])
                for m in scene}
    assert {m: d for m, d in crossing.items() if d} == {}
    generic = ("model", "forms", "nonlinear", "readoff", "tags", "result", "options", "errors",
               "_compat", "_logging", "theory", "hole_meshing")
    assert {g: sorted(graph[f"verification.{g}"] & set(scene)) for g in generic} == {
        g: [] for g in generic}
