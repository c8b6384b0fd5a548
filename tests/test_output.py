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
