"""``python -m verification`` writes through hybrid.output like hybrid: its own file names
beside hybrid's, atomic, keyed, checked before the solve on every MPI rank, with ``meta``."""
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import hybrid

pytestmark = pytest.mark.dolfinx
REPO = Path(__file__).resolve().parent.parent
ENV = {**os.environ, "PYTHONPATH": str(REPO), "OMPI_ALLOW_RUN_AS_ROOT": "1",
       "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM": "1", "OMPI_MCA_rmaps_base_oversubscribe": "1",
       "OPENBLAS_NUM_THREADS": "1"}


def run(*args, prefix=(), package="verification") -> subprocess.CompletedProcess:
    return subprocess.run([*prefix, sys.executable, "-m", package, *args], cwd=REPO, env=ENV,
                          capture_output=True, text=True, timeout=120)


@pytest.fixture(autouse=True)
def _dolfinx():
    pytest.importorskip("dolfinx")


def test_verification_writes_beside_hybrid_with_meta(tmp_path, umask_022):
    out = tmp_path / "results"
    assert run("solve", "--case", "T2-09", "--level", "0", "--out", str(out),
               package="hybrid").returncode == 0
    hybrid_file = (out / "T2-09.json").read_text()
    p = run("solve", "--case", "T2-09", "--level", "0", "--out", str(out))
    assert p.returncode == 0, p.stderr
    assert (out / "T2-09.json").read_text() == hybrid_file
    path = out / "T2-09.fenicsx-p1-l0.json"
    assert p.stdout.rstrip().endswith(f"-> {path}")
    assert path.stat().st_mode & 0o777 == 0o644
    meta = json.loads(path.read_text())["meta"]
    assert meta["method"] == "fenicsx-nitsche P1 level 0" and meta["code"] == "hybrid-contact"
    assert meta["case_key"] == hybrid.paper_case("T2-09").key()      # its mesh is not used
    assert {"version", "units", "signs", "normalization"} <= set(meta)
    assert run("solve", "--case", "T2-09", "--level", "0", "--out", str(out),
               package="hybrid").returncode == 0           # hybrid's next run still works


def test_names_cannot_leave_the_output_folder(tmp_path):
    p = run("solve", "--case", "T2-09", "--level", "0", "--name", "../escaped", "--out",
            str(tmp_path / "out" / "sub"))
    assert p.returncode == 0, p.stderr
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == ["sub"]
    assert (tmp_path / "out" / "sub" / "escaped.fenicsx-p1-l0.json").exists()


def test_another_case_is_refused_before_the_solve(tmp_path):
    path = tmp_path / "T2-09.fenicsx-p1-l0.json"
    path.write_text(json.dumps({"meta": {"case_key": "0123", "method": "x"}}))
    p = run("solve", "--case", "T2-09", "--level", "0", "--out", str(tmp_path))
    assert p.returncode == 2 and "holds another case" in p.stderr and p.stderr.count("\n") == 1
    assert json.loads(path.read_text())["meta"]["case_key"] == "0123"
    assert run("solve", "--case", "T2-09", "--level", "0", "--out", str(tmp_path),
               "--force").returncode == 0
    assert json.loads(path.read_text())["meta"]["method"] == "fenicsx-nitsche P1 level 0"


def test_a_rerun_with_other_solver_or_mesh_options_is_refused_before_the_solve(tmp_path):
    """The file name holds case, degree, level and cell only; meta.options_key holds the rest
    (every option that changes the answer), so a rerun with other options is refused instead
    of overwriting the first result, and a rerun with the same options is not."""
    args = ("solve", "--case", "T2-09", "--level", "0", "--out", str(tmp_path))
    assert run(*args).returncode == 0
    path = tmp_path / "T2-09.fenicsx-p1-l0.json"
    first = path.read_text()
    for other in (["--theta", "0"], ["--gamma0", "10"], ["--h-min", "0.05"], ["--stick"]):
        p = run(*args, *other)
        assert p.returncode == 2 and "with other options" in p.stderr, (other, p.stderr)
        assert "--name" in p.stderr and "--force" in p.stderr and p.stderr.count("\n") == 1
    assert path.read_text() == first
    assert run(*args, "--gamma0", "30", "--strategy", "auto").returncode == 0   # the defaults
    assert json.loads(path.read_text())["meta"]["options_key"] == \
        json.loads(first)["meta"]["options_key"]


def test_an_unwritable_out_is_refused_before_the_solve(tmp_path):
    # /proc/self is a folder that no one (root neither) can create files in
    p = run("solve", "--case", "T2-09", "--level", "0", "--out", "/proc/self")
    assert p.returncode == 2 and p.stderr.startswith("error: --out /proc/self: not writable")


def test_a_usage_error_under_mpirun_ends_every_rank(tmp_path):
    mpirun = shutil.which("mpirun") or pytest.skip("mpirun not found (Debian: mpi-default-bin)")
    f = tmp_path / "README.md"
    f.write_text("")
    p = run("solve", "--case", "T2-09", "--level", "0", "--out", str(f), prefix=[mpirun, "-n", "2"])
    assert p.returncode == 2 and p.stderr.count("is a file, not a folder") == 2, p.stderr


def test_solve_reads_hybrids_toml(tmp_path):
    src = tmp_path / "case.toml"
    src.write_text('base = "T2-09"\nname = "T2-09 / mu 0.3"\nmu = 0.3\n')
    p = run("solve", "--file", str(src), "--level", "0", "--out", str(tmp_path))
    assert p.returncode == 0, p.stderr
    data = json.loads((tmp_path / "T2-09_mu_0_3.fenicsx-p1-l0.json").read_text())
    assert data["case"]["mu"] == 0.3 and data["case"]["name"] == "T2-09 / mu 0.3"
    p = run("solve", "--file", str(src), "--angle", "30", "--out", str(tmp_path))
    assert p.returncode == 2 and "--angle and --reading apply to --case" in p.stderr


def test_pin_names_follow_the_same_rule(tmp_path):
    src = tmp_path / "pin.toml"
    src.write_text('name = "a/b"\nclearance = 0.002\nmu = 0.0\n[plate]\nkind = "isotropic"\n'
                   'E = 10.0\nnu = 0.3\nplane = "stress"\n')
    p = run("pin", "--file", str(src), "--level", "0", "--out", str(tmp_path / "o"))
    assert p.returncode == 0, p.stderr
    data = json.loads((tmp_path / "o" / "a_b.fenicsx-p1-l0.json").read_text())
    assert data["meta"]["method"] == "fenicsx-nitsche P1 level 0"
    assert "bearing stress" in data["meta"]["normalization"]
