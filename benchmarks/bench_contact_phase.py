"""Cost of the contact phase (condensation + contact path) against the factorization.

    python benchmarks/bench_contact_phase.py [--pin-levels 2 3 4 5] [--fretting-level 3]
                                             [--cycles 100] [--repeat 3] [--label after]

Cases: the pin-loaded hole of the README ("The pin-loaded hole": orthotropic plate,
clearance 0.01 R, mu = 0.2, force control to a bearing stress 0.03) on mesh levels
``--pin-levels``, and the fretting history of ``benchmarks/bench_fretting.py`` (one monotonic
solve and the same with ``--cycles`` tangential cycles). Every run is a fresh process (a
warm-up solve on level 2 first, the first level MUMPS factors: imports, PETSc start-up),
``--repeat`` runs per case, the
load average recorded beside each. Appends one row per run to
``benchmarks/results/contact_phase.csv`` and prints the least-squares exponent of the best
contact-phase time against the number of pairs over the pin levels.
"""
from __future__ import annotations

import argparse
import csv
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
FIELDS = ("label", "commit", "case", "level", "run", "dofs", "pairs", "solved_pairs", "increments",
          "pattern_factorizations", "factorization_s", "condensation_s", "contact_s", "total_s",
          "load_avg", "date")

CHILD = r"""
import json, sys, time
import hybrid
from hybrid import LoadStep
kind, level, cycles = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
if kind == "pin":
    plate = hybrid.Material.orthotropic(30.0, 18.0, 18.0, 0.2, 0.2, 0.2, 0.7, plane="stress")
    make = lambda lv: hybrid.PinCase(plate=plate, radius=1.0, clearance=0.01, mu=0.2, width=8.0,
                                     edge_distance=6.0, length=12.0, mesh={"level": lv},
                                     load=hybrid.Load(control="force", value=0.03))
    solve, case, warm = hybrid.solve_pin, make(level), make(2)
else:
    from studies.partial_slip import MU, cylinder_case
    base, pav = cylinder_case(level)
    q = 0.6 * MU * pav
    history = [LoadStep(pav), LoadStep(pav, q)]
    if kind == "fretting":
        history += [LoadStep(pav, s * q) for _ in range(cycles) for s in (-1.0, 1.0)]
    solve, case = hybrid.solve_punch, base.with_(load=history)
    warm = base.with_(load=[LoadStep(pav)], mesh={"level": 2})
solve(warm)
t0 = time.perf_counter()
res = solve(case)
total = time.perf_counter() - t0
st = res.stats
print(json.dumps({"dofs": st["dofs"], "pairs": st["pairs"],
                  "solved_pairs": st.get("solved_pairs", ""), "increments": st["increments"],
                  "pattern_factorizations": st.get("pattern_factorizations", ""),
                  "times": st["times"], "total": total}))
"""


def _run(kind: str, level: int, cycles: int) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT), OPENBLAS_NUM_THREADS="1")
    out = subprocess.run([sys.executable, "-c", CHILD, kind, str(level), str(cycles)], cwd=ROOT,
                         env=env, check=True, capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--pin-levels", type=int, nargs="*", default=[2, 3, 4, 5])
    ap.add_argument("--fretting-level", type=int, default=3)
    ap.add_argument("--cycles", type=int, default=100)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--label", default="")
    ap.add_argument("--csv", type=Path, default=ROOT / "benchmarks" / "results" / "contact_phase.csv")
    args = ap.parse_args(argv)
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    cases = [("pin", lv) for lv in args.pin_levels]
    if args.fretting_level >= 0:
        cases += [("monotonic", args.fretting_level), ("fretting", args.fretting_level)]
    new = not args.csv.exists()
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    best = {}
    with open(args.csv, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        if new:
            w.writeheader()
        for kind, level in cases:
            for run in range(1, args.repeat + 1):
                r = _run(kind, level, args.cycles)
                t = r["times"]
                row = {"label": args.label, "commit": commit, "case": kind, "level": level,
                       "run": run, "dofs": r["dofs"], "pairs": r["pairs"],
                       "solved_pairs": r["solved_pairs"],
                       "increments": r["increments"],
                       "pattern_factorizations": r["pattern_factorizations"],
                       "factorization_s": round(t["factorization"], 3),
                       "condensation_s": round(t["condensation"], 3),
                       "contact_s": round(t["contact"], 3), "total_s": round(r["total"], 3),
                       "load_avg": f"{os.getloadavg()[0]:.2f}",
                       "date": time.strftime("%Y-%m-%d %H:%M", time.gmtime())}
                w.writerow(row)
                fh.flush()
                print(row, flush=True)
                key = (kind, level)
                phase = row["condensation_s"] + row["contact_s"]
                b = best.get(key, (np.inf,))
                best[key] = min(b, (phase, row["factorization_s"], row["total_s"], r["pairs"]))
    for (kind, level), (phase, fact, total, pairs) in best.items():
        print(f"{kind} level {level}: {pairs} pairs, contact phase {phase:.3f} s, "
              f"factorization {fact:.3f} s, ratio {phase / fact:.2f}, total {total:.3f} s")
    pins = [v for (kind, _), v in best.items() if kind == "pin"]
    if len(pins) >= 2:
        slope = np.polyfit(np.log([p[3] for p in pins]), np.log([p[0] for p in pins]), 1)[0]
        print(f"contact phase ~ m^{slope:.2f} over the pin levels")
    if ("fretting", args.fretting_level) in best:
        ratio = best["fretting", args.fretting_level][2] / best["monotonic", args.fretting_level][2]
        print(f"fretting / monotonic (total) = {ratio:.2f} (target <= 1.5)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
