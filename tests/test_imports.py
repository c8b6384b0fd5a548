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


def _graph(mods: dict[str, Path], packages_too: bool = False) -> dict[str, set[str]]:
    """Module -> the modules it imports anywhere in its body (function-level imports too);
    a package (its ``__init__``) only with ``packages_too``."""
    packages = set() if packages_too else {m for m, p in mods.items() if p.name == "__init__.py"}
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
    # <name>_meshing.py and <name>_result.py; the generic layer (model, forms, nonlinear,
    # readoff, tags, result, ...: every module but the scenes, the paper package and the
    # registry's users, the package's entry points and its command line) imports no scene
    graph = _graph(_modules())
    prefix = "verification.scenes."
    scene = {m: m[len(prefix):].removesuffix("_meshing").removesuffix("_result")
             for m in graph if m.startswith(prefix)}
    crossing = {m: sorted(d for d in graph[m] if d in scene and scene[d] != scene[m])
                for m in scene}
    assert {m: d for m, d in crossing.items() if d} == {}
    generic = _generic(graph, "verification")
    assert {"model", "forms", "nonlinear", "readoff", "tags", "result", "support", "hole_meshing"} <= {
        g.removeprefix("verification.") for g in generic}
    assert {g: sorted(graph[g] & set(scene)) for g in generic} == {g: [] for g in generic}


#: The modules that use the scene registry (and so import scenes): the packages' entry points
#: and command lines; hybrid.strength applies the pin scene's result to strength.
_REGISTRY_USERS = {"hybrid", "hybrid.__main__", "hybrid.cli", "verification",
                   "verification.__main__", "verification.cli"}
_PAPER = ("hybrid.paper", "verification.paper")


def _generic(graph: dict[str, set[str]], package: str) -> set[str]:
    """The generic layer of ``package``: every module but its scenes, its paper package, its
    strength application and the registry's users."""
    own = (f"{package}.scenes", f"{package}.paper", f"{package}.strength")
    return {m for m in graph if (m == package or m.startswith(package + "."))
            and m not in _REGISTRY_USERS and not any(m == o or m.startswith(o + ".") for o in own)}


def _in(module: str, packages) -> bool:
    return any(module == p or module.startswith(p + ".") for p in packages)


def test_the_paper_packages_are_imported_only_where_the_papers_data_is_needed():
    # The paper's data (hybrid.paper: Tables 1-2, the Figs. 7-8 point, the extreme-case
    # catalogue) and tools (verification.paper: compare, catalogue, report) sit above the
    # scenes. Inside hybrid and verification they are imported only by
    #   hybrid (the package):   re-exports paper_case, paper_case_ids, PAPER_ROWS;
    #   hybrid.cli:             the TOML reader (base = "T1-05", plate_row = "T1-08"), `list`;
    #   verification.cli:       its `catalogue` sub-command (verification.paper.catalogue);
    # and by each other. No scene and no module of either generic core imports them.
    graph = _graph(_modules(), packages_too=True)
    users = {m for m, deps in graph.items() if _in(m, ("hybrid", "verification"))
             and not _in(m, _PAPER) and any(_in(d, _PAPER) for d in deps)}
    assert users == {"hybrid", "hybrid.cli", "verification.cli"}
    scenes_and_cores = {m for m in graph if _in(m, ("hybrid.scenes", "verification.scenes"))}
    scenes_and_cores |= _generic(graph, "hybrid") | _generic(graph, "verification")
    assert {"hybrid.stability", "hybrid.core", "hybrid.output",
            "verification.model"} <= scenes_and_cores
    assert {m: sorted(d for d in graph[m] if _in(d, _PAPER)) for m in scenes_and_cores
            if any(_in(d, _PAPER) for d in graph[m])} == {}


def test_the_generic_hybrid_core_imports_no_scene():
    # hybrid.stability's diagnose works on any scene's result: it imports no scene (it did
    # import the punch scene for the rigid-punch reference, now in hybrid.paper.stability)
    graph = _graph(_modules())
    core = _generic(graph, "hybrid")
    assert {m: sorted(d for d in graph[m] if _in(d, ("hybrid.scenes",))) for m in core
            if any(_in(d, ("hybrid.scenes",)) for d in graph[m])} == {}


def test_no_test_module_imports_another():
    # what several test modules share (published references, round-off bounds, fixtures) sits
    # in tests/references.py, tests/roundoff.py, tests/conftest.py: importing a test module
    # runs its module-level work and ties one module's tests to another's internals
    tests = {p.stem: p for p in (ROOT / "tests").glob("test_*.py")}
    found = {}
    for name, path in tests.items():
        for node in ast.walk(ast.parse(path.read_text())):
            mods = ([node.module] if isinstance(node, ast.ImportFrom) and not node.level else
                    [a.name for a in node.names] if isinstance(node, ast.Import) else [])
            found.update({name: m for m in mods if m and m.split(".")[0] in tests})
    assert found == {}
