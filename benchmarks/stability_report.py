"""The stability suite over a mesh ladder, with condition estimates and reference errors.

    python benchmarks/stability_report.py [--levels 1 2 3] [--out benchmarks/results]

Runs every scenario of :func:`hybrid.paper.stability.scenarios` (nearly incompressible block
and punch, ps4 and q4; k = E_block / E_punch from 1e-3 to 1e3; G / E down to 1e-4;
mu = 0 ... inf; indentation 1e-9 and 1e-1; fiber angles 0-90 degrees) on each mesh level,
with ``SolverOptions.condition_estimate``. Per run it records the wall time, the
:class:`hybrid.paper.stability.ScenarioDiagnostics` (equilibrium error, contact and stiffness
condition numbers, rigid-punch pressure error where it applies) and the change of
sigma_y / sigma_AV (|x|/w <= 0.8) from the previous level, a mesh-convergence estimate. A
run that raises is recorded with its error message instead (the suite says which case
fails and why). Writes ``stability.csv`` and ``stability.md``.
"""
from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numpy as np

import hybrid
from hybrid.paper.stability import X_MAX, diagnose, scenarios

FIELDS = ("scenario", "group", "level", "dofs", "status", "time_s", "equilibrium_error",
          "contact_condition", "stiffness_condition", "pressure_error", "mesh_change", "note")


def run(scenario, level: int, previous=None) -> tuple[dict, object]:
    """One row of the report and the surface distribution (for the next level's change)."""
    case = scenario.case.with_(mesh={"level": level}, solver={"condition_estimate": True})
    row = {"scenario": scenario.id, "group": scenario.group, "level": level,
           "note": scenario.note}
    t0 = time.perf_counter()
    try:
        res = hybrid.solve_punch(case)
    except (ValueError, ArithmeticError, hybrid.ConvergenceError, np.linalg.LinAlgError) as exc:
        row.update(status=f"error: {type(exc).__name__}: {exc}",
                   time_s=round(time.perf_counter() - t0, 3))
        return row, None
    d = diagnose(res, scenario.reference)
    surface = res.surface
    change = None
    if previous is not None:
        away = np.abs(previous.x) <= X_MAX
        change = float(np.abs(np.interp(previous.x[away], surface.x, surface.sigma_y)
                              - previous.sigma_y[away]).max())
    row.update(dofs=res.stats["dofs"], status="ok" if d.sound() else "UNSOUND",
               time_s=round(time.perf_counter() - t0, 3),
               equilibrium_error=f"{d.equilibrium_error:.2e}",
               contact_condition=f"{d.contact_condition:.2e}",
               stiffness_condition=f"{d.stiffness_condition:.2e}",
               pressure_error="" if d.pressure_error is None else f"{d.pressure_error:.2e}",
               mesh_change="" if change is None else f"{change:.2e}")
    return row, surface


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--levels", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("results"))
    args = ap.parse_args(argv)
    rows = []
    for scenario in scenarios():
        previous = None
        for level in args.levels:
            row, previous = run(scenario, level, previous)
            rows.append(row)
            print(" ".join(f"{row.get(k, '')!s:>10}" for k in FIELDS[:-1]), flush=True)
    args.out.mkdir(parents=True, exist_ok=True)
    with open(args.out / "stability.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    lines = ["| " + " | ".join(FIELDS) + " |", "|" + "---|" * len(FIELDS)]
    lines += ["| " + " | ".join(str(r.get(k, "")) for k in FIELDS) + " |" for r in rows]
    bad = [r for r in rows if r["status"] != "ok"]
    lines += ["", f"{len(rows)} runs, {len(bad)} not ok" + (": " + ", ".join(
        f"{r['scenario']} level {r['level']}" for r in bad) if bad else ".")]
    (args.out / "stability.md").write_text("\n".join(lines) + "\n")
    print(lines[-1])
    print(f"wrote {args.out / 'stability.csv'} and {args.out / 'stability.md'}")


if __name__ == "__main__":
    main()
