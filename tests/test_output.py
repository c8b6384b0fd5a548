"""The output layer both packages share (hybrid.output): atomic writes with the umask's mode,
one naming rule, keyed files that are not overwritten by another case or method."""
import os

import pytest

from hybrid import output
from hybrid.results import write_json


def test_files_get_the_mode_of_the_umask(tmp_path, umask_022):
    path = tmp_path / "r.json"
    write_json(path, {"a": 1})
    assert path.stat().st_mode & 0o777 == 0o644


def test_a_missing_folder_is_named_not_the_temporary_file(tmp_path):
    target = tmp_path / "missing" / "r.json"
    with pytest.raises(FileNotFoundError) as info:
        write_json(target, {"a": 1})
    assert str(target) in str(info.value) and ".tmp" not in str(info.value)


def test_a_folder_in_the_way_is_refused_even_with_force(tmp_path):
    (tmp_path / "T2-09.json").mkdir()
    with pytest.raises(output.OutputError, match="is a folder"):
        output.claim(tmp_path / "T2-09.json", "k", output.HYBRID_METHOD, force=True)


@pytest.mark.parametrize("name, stem", [
    ("T1-08 plate, 1 % clearance", "T1-08_plate_1_clearance"),
    ("../escaped", "escaped"),
    ("/tmp/x", "tmp_x"),
    ("..", "fallback"),
    ("", "fallback"),
])
def test_one_naming_rule_keeps_every_name_inside_the_folder(name, stem):
    assert output.stem(name, "fallback") == stem


def test_the_two_methods_never_share_a_file_name(tmp_path):
    hybrid_path = output.output_path(tmp_path, "T2-09", "k", output.HYBRID_METHOD)
    fenicsx = output.output_path(tmp_path, "T2-09", "k", output.fenicsx_method(2, 1))
    assert hybrid_path.name == "T2-09.json"
    assert fenicsx.name == "T2-09.fenicsx-p2-l1.json"
    assert output.fenicsx_method(2, 1) == "fenicsx-nitsche P2 level 1"
    # the open hole has no contact: its method says so, its file name follows the same rule
    galerkin = output.fenicsx_method(2, 1, contact=False)
    assert galerkin == "fenicsx-galerkin P2 level 1"
    assert output.output_path(tmp_path, "oh", "k", galerkin).name == "oh.fenicsx-p2-l1.json"


def test_a_file_of_another_case_or_method_is_kept_without_force(tmp_path):
    path = tmp_path / "r.json"
    write_json(path, {"meta": {"case_key": "k1", "method": output.HYBRID_METHOD}})
    assert output.claim(path, "k1", output.HYBRID_METHOD, force=False) == path
    for key, method in (("k2", output.HYBRID_METHOD), ("k1", output.fenicsx_method(1, 0))):
        with pytest.raises(output.OutputError, match="holds another case or method.*--name"):
            output.claim(path, key, method, force=False)
    assert output.claim(path, "k2", output.HYBRID_METHOD, force=True) == path
    write_json(path, {"no": "meta"})                    # e.g. an older verification file
    with pytest.raises(output.OutputError, match="key None"):
        output.claim(path, "k1", output.HYBRID_METHOD, force=False)


def test_meta_names_the_method_and_the_version():
    import hybrid
    meta = output.meta("k", output.HYBRID_METHOD, {"units": "u"})
    assert meta == {"code": "hybrid-contact", "version": hybrid.__version__, "case_key": "k",
                    "method": "hybrid-stress", "units": "u"}


def test_the_output_folder_is_checked(tmp_path):
    f = tmp_path / "f"
    f.write_text("")
    with pytest.raises(output.OutputError, match=f"--out {f}: is a file"):
        output.prepare_folder(f)
    new = tmp_path / "a" / "b"
    assert output.prepare_folder(new) == new and new.is_dir()
    assert list(new.iterdir()) == []


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_folder_is_refused(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir(mode=0o555)
    with pytest.raises(output.OutputError, match="not writable"):
        output.prepare_folder(ro)


def test_read_only_folder_check_without_permissions(tmp_path, monkeypatch):
    # as root a mode-0555 folder is writable; a failing probe stands for it
    real = output.write_atomic

    def refuse(path, text):
        raise PermissionError(13, "Permission denied", str(path))
    monkeypatch.setattr(output, "write_atomic", refuse)
    with pytest.raises(output.OutputError, match="not writable: Permission denied"):
        output.prepare_folder(tmp_path)
    monkeypatch.setattr(output, "write_atomic", real)


def test_root_check_reaches_every_rank():
    class Comm:                      # a two-rank communicator seen from rank 1
        rank, size = 1, 2

        def bcast(self, obj, root=0):
            return output.OutputError("--out x: is a file, not a folder")
    with pytest.raises(output.OutputError, match="is a file"):
        output.on_root(Comm(), lambda: None)
    assert output.on_root(None, lambda: 3) == 3


def test_a_hybrid_file_from_before_meta_method_is_hybrids(tmp_path):
    # hybrid's files had meta.case_key but no meta.method before verification shared the layer
    path = tmp_path / "r.json"
    write_json(path, {"meta": {"code": "hybrid-contact", "case_key": "k1"}})
    assert output.claim(path, "k1", output.HYBRID_METHOD, force=False) == path
    write_json(path, {"meta": "not a table"})
    with pytest.raises(output.OutputError, match="key None"):
        output.claim(path, "k1", output.HYBRID_METHOD, force=False)


@pytest.mark.parametrize("buffered", [True, False], ids=["buffered", "unbuffered"])
@pytest.mark.parametrize("package, argv", [("hybrid", ["list"]), ("hybrid", ["--help"]),
                                           ("verification", ["catalogue", "--help"])])
def test_a_closed_stdout_ends_quietly_with_141(package, argv, buffered):
    """`python -m hybrid list | head -1`: a reader that stops early is no error (exit 141, as
    a shell reports a tool ended by SIGPIPE; nothing on stderr). The read end is closed before
    the command starts, so the first write fails deterministically. Buffered (a pipe's
    default, as in CI) the bytes fail when the command line flushes stdout; unbuffered
    (PYTHONUNBUFFERED) at the write."""
    import subprocess
    import sys
    env = {k: v for k, v in os.environ.items() if k != "PYTHONUNBUFFERED"}
    if not buffered:
        env["PYTHONUNBUFFERED"] = "1"
    read, write = os.pipe()
    os.close(read)
    try:
        proc = subprocess.run([sys.executable, "-m", package, *argv], stdout=write, env=env,
                              stderr=subprocess.PIPE, text=True, timeout=120,
                              cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    finally:
        os.close(write)
    # argparse writes its help through _print_message, which from Python 3.12 on swallows the
    # write's OSError: unbuffered, the help's bytes are then simply lost and --help exits 0
    lost = not buffered and "--help" in argv and sys.version_info >= (3, 12)
    assert (proc.returncode, proc.stderr) == (0 if lost else 141, "")


def test_bytes_are_written_atomically_too(tmp_path):
    """An np.savez archive built in memory goes through the same writer as the JSON files."""
    import io

    import numpy as np
    buf = io.BytesIO()
    np.savez(buf, a=np.arange(3.0))
    output.write_atomic(tmp_path / "a.npz", buf.getvalue())
    with np.load(tmp_path / "a.npz") as z:
        assert np.array_equal(z["a"], [0.0, 1.0, 2.0])   # exact: stored, not computed
    assert [p.name for p in tmp_path.iterdir()] == ["a.npz"]


def test_a_file_of_the_same_case_with_other_options_is_kept_without_force(tmp_path):
    """meta.options_key: the solver and mesh options a case key does not cover (verification);
    hybrid's files have none (its options are part of the case key)."""
    path = tmp_path / "r.fenicsx-p1-l0.json"
    method = output.fenicsx_method(1, 0)
    key = output.options_key({"theta": 1.0, "mesh": {"level": 0}})
    assert key == output.options_key({"mesh": {"level": 0}, "theta": 1.0})   # order-free
    write_json(path, {"meta": output.meta("k1", method, {}, key)})
    assert output.claim(path, "k1", method, force=False, options_key=key) == path
    other = output.options_key({"theta": 0.0, "mesh": {"level": 0}})
    for held in (other, None):                # None: no options recorded
        with pytest.raises(output.OutputError, match="with other options.*--name.*--force"):
            output.claim(path, "k1", method, force=False, options_key=held)
    assert output.claim(path, "k1", method, force=True, options_key=other) == path


# --- one output layer: every file written through hybrid.output ---------------------------------

def test_write_csv_is_the_csv_modules_table_written_atomically(tmp_path):
    import csv
    rows = [["a", 1.5, 2], ["b,c", float("nan"), None]]
    path = tmp_path / "t.csv"
    path.write_text("old\n")
    with pytest.raises(ZeroDivisionError):
        output.write_csv(path, ["name", "x", "n"], ([r[0], 1 / 0] for r in rows))
    assert path.read_text() == "old\n"           # a failing table leaves the old file
    output.write_csv(path, ["name", "x", "n"], rows)
    with open(tmp_path / "ref.csv", "w", newline="") as fh:     # what the packages wrote before
        w = csv.writer(fh)
        w.writerow(["name", "x", "n"])
        w.writerows(rows)
    assert path.read_bytes() == (tmp_path / "ref.csv").read_bytes()


def test_write_figure_renders_in_memory_and_keeps_the_old_file_on_failure(tmp_path):
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    path = tmp_path / "f.png"
    output.write_figure(fig, path, dpi=50)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    good = path.read_bytes()
    with pytest.raises(ValueError, match="no suffix"):
        output.write_figure(fig, tmp_path / "f")
    plt.close(fig)
    fig.savefig = lambda buf, **kw: (buf.write(b"half a png"), 1 / 0)    # a failing render
    with pytest.raises(ZeroDivisionError):
        output.write_figure(fig, path)
    assert path.read_bytes() == good and sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]


#: the folders whose files write outputs (benchmarks/ writes its own timing tables: not yet
#: routed, see the issue's closing note)
_WRITERS = ("hybrid", "verification", "studies", "paper_figures")
#: calls that write a file by themselves, outside the shared layer
_BYPASS_ATTRS = {"write_text", "write_bytes", "savefig", "to_csv", "savetxt", "savez",
                 "savez_compressed", "dump", "tofile"}


def _bypasses(root) -> list[str]:
    import ast
    found = []
    for pkg in _WRITERS:
        for path in sorted((root / pkg).rglob("*.py")):
            rel = path.relative_to(root).as_posix()
            if rel == "hybrid/output.py":
                continue
            for node in ast.walk(ast.parse(path.read_text())):
                if not isinstance(node, ast.Call):
                    continue
                f = node.func
                into_buffer = (node.args and isinstance(node.args[0], ast.Name)
                               and node.args[0].id == "buf")     # rendered in memory first
                if isinstance(f, ast.Attribute) and f.attr in _BYPASS_ATTRS and not into_buffer:
                    found.append(f"{rel}:{node.lineno} .{f.attr}(")
                elif isinstance(f, ast.Name) and f.id == "open":
                    mode = node.args[1] if len(node.args) > 1 else next(
                        (k.value for k in node.keywords if k.arg == "mode"), None)
                    if isinstance(mode, ast.Constant) and set(str(mode.value)) & set("wax+"):
                        found.append(f"{rel}:{node.lineno} open(..., {mode.value!r})")
    return found


def test_every_file_is_written_through_the_output_layer():
    # hybrid, verification, studies and paper_figures write text, tables and figures only
    # through hybrid.output (write_atomic, write_csv, write_figure, and what builds on them:
    # write_json, write_vtu): atomic, with the umask's mode. (dolfinx's XDMF writer, behind
    # verification._compat.write_xdmf, writes its .xdmf/.h5 pair itself.)
    from pathlib import Path
    assert _bypasses(Path(__file__).resolve().parents[1]) == []


def test_the_bypass_finder_sees_each_kind(tmp_path):
    pkg = tmp_path / "studies"
    pkg.mkdir()
    (pkg / "x.py").write_text('open("a", "w")\nopen("b")\np.write_text("s")\nfig.savefig(p)\n'
                              'json.dump(d, fh)\nopen(p, mode="a")\nnp.savez(buf, a=1)\n')
    for other in _WRITERS:
        (tmp_path / other).mkdir(exist_ok=True)
    assert _bypasses(tmp_path) == ["studies/x.py:1 open(..., 'w')", "studies/x.py:3 .write_text(",
                                   "studies/x.py:4 .savefig(", "studies/x.py:5 .dump(",
                                   "studies/x.py:6 open(..., 'a')"]


def _result_classes():
    import hybrid
    import verification
    return {"punch": (hybrid.PunchResult, verification.VerificationResult),
            "pin": (hybrid.PinResult, verification.PinVerificationResult),
            "open_hole": (hybrid.OpenHoleResult, verification.OpenHoleVerificationResult),
            "two_pin": (hybrid.TwoPinResult, verification.TwoPinVerificationResult)}


def test_every_scene_has_its_result_classes_in_both_methods():
    import hybrid
    assert set(_result_classes()) == set(hybrid.scenes.SCENES)


@pytest.mark.parametrize("scene", sorted(_result_classes()))
def test_both_methods_describe_a_scenes_numbers_under_the_same_meta_keys(scene):
    # one JSON schema per scene: the meta block the two solvers write has the same description
    # keys (hybrid's own "validity" and the verification punch's "steps" aside)
    h, v = (set(c.DESCRIPTION) - {"validity", "steps"} for c in _result_classes()[scene])
    assert h == v and {"units", "signs"} <= h


def test_every_result_names_its_units_signs_and_normalization():
    missing = {c.__name__: sorted({"units", "signs", "normalization"} - set(c.DESCRIPTION))
               for pair in _result_classes().values() for c in pair}
    assert {k: v for k, v in missing.items() if v} == {}
