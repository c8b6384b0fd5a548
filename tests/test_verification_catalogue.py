"""The reduced CI set of the extreme-case catalogue through both methods
(``python -m verification.paper.catalogue`` runs all of it, see benchmarks/results/).

FEniCSx P2 on level 0 (smallest cell w/32) against hybrid on level 2: one scenario per
difficulty the Nitsche solver meets (a block 1000x stiffer than the punch, one 1000x softer,
a tied interface, an off-axis ply on the full model with friction). Tolerances: about 3x
the measured differences (P2 level 0 vs hybrid level 2, this machine), which are FEniCSx's
discretization error on this coarse mesh (they fall with its level, see the catalogue).
"""
from __future__ import annotations

import csv
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("dolfinx")

from hybrid.paper.stability import scenarios  # noqa: E402

from verification.paper.catalogue import Row, run_scenario, write_tables  # noqa: E402

pytestmark = pytest.mark.dolfinx
REPO = Path(__file__).resolve().parents[1]
SCENARIOS = {s.id: s for s in scenarios()}

# id: (measured max |d sigma_y/sigma_AV| over x/w <= 0.8, measured |d tau/sigma_AV| at the
# Figs. 7-8 point, asserted bounds)
REDUCED = {
    "k=1000": (0.0014, 0.0092, 0.005, 0.03),
    "k=0.001": (0.0078, 0.0069, 0.02, 0.02),
    "mu=inf": (0.0042, 0.0051, 0.012, 0.015),
    "angle=30": (0.0145, 0.0287, 0.04, 0.08),
}


@pytest.mark.parametrize("sid", list(REDUCED), ids=list(REDUCED))
def test_scenario_converges_in_both_methods_and_agrees(sid):
    _, _, dp_tol, dtau_tol = REDUCED[sid]
    row = run_scenario(SCENARIOS[sid], degree=2, level=0, hybrid_level=2, pressure_tol=dp_tol,
                       shear_tol=dtau_tol, max_level=0, solved={})
    assert row.hybrid_ok and row.verification_ok, row.error
    assert row.newton and all(n >= 1 for n in row.newton)
    assert row.dp < dp_tol and row.dtau < dtau_tol, (row.dp, row.dtau)
    assert row.agrees


def test_tables_are_written(tmp_path):
    rows = [Row("a", "g", True, 0.1, verification_ok=True, degree=2, level=1, dofs=10,
                newton=[3, 2], strategies="newton", verification_time=1.0, dp=0.004,
                tau_hybrid=-0.5, tau_verification=-0.51, levels={1: 0.004}, agrees=True),
            Row("b", "g", True, 0.1, error="verification level 1: no convergence")]
    write_tables(rows, tmp_path, ["# title"])
    with open(tmp_path / "verification_catalogue.csv") as fh:
        got = list(csv.DictReader(fh))
    assert [r["id"] for r in got] == ["a", "b"]
    assert got[0]["newton_per_step"] == "3 2" and float(got[0]["dtau"]) == pytest.approx(0.01)
    md = (tmp_path / "verification_catalogue.md").read_text()
    assert "| a | g | converged | 5 (2 steps, max 3) |" in md and "| L1: 0.0040 | - |" in md
    assert "FAILED: verification level 1: no convergence" in md


@pytest.mark.quick
def test_catalogue_command(tmp_path):
    p = subprocess.run([sys.executable, "-m", "verification.paper.catalogue", "--out", str(tmp_path),
                        "--only", "mu=0", "--degree", "1", "--level", "0", "--max-level", "0",
                        "--hybrid-level", "1"], cwd=REPO, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr
    assert p.stdout == "" and "[1/1] mu=0: ok" in p.stderr and "build_ext" not in p.stderr
    assert (tmp_path / "verification_catalogue.md").exists()
    bad = subprocess.run([sys.executable, "-m", "verification.paper.catalogue", "--out", str(tmp_path),
                          "--only", "nothing*"], cwd=REPO, capture_output=True, text=True)
    assert bad.returncode == 2 and bad.stderr.startswith("error: --only")


def test_a_failed_table_write_leaves_the_old_tables(tmp_path, monkeypatch):
    """The tables are written through hybrid.output.write_atomic: a row that cannot be
    formatted leaves the old .csv and .md as they were, and no temporary file."""
    import verification.paper.catalogue as catalogue
    old = {name: f"old {name}\n" for name in ("verification_catalogue.csv",
                                              "verification_catalogue.md")}
    for name, text in old.items():
        (tmp_path / name).write_text(text)

    def fail(row):
        raise ValueError("unformattable row")
    monkeypatch.setattr(catalogue, "_csv_row", fail)
    with pytest.raises(ValueError):
        write_tables([Row("a", "g")], tmp_path, ["# title"])
    assert {p.name: p.read_text() for p in tmp_path.iterdir()} == old
