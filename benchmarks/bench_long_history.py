"""Cost of long load histories: it must grow linearly with the number of load steps.

    python benchmarks/bench_long_history.py [--steps 1000 10000] [--repeat 3]

Paper case T2-07 (steel punch, isotropic block, mu = 0.2) on the default mesh, a normal load
P, then ``steps`` tiny steps of two histories: ``ramp``, the normal load growing to 2 P (no
tangential load: a scan of the history for one stops only at its end), and ``fretting``,
triangular cycles of the tangential load +-0.5 mu P, 100 steps a cycle. Writes
``benchmarks/results/long_history.csv`` with the best of ``repeat`` wall times of
``hybrid.solve_punch``, the solver's own ``stats["time_total"]`` and its phase split; the
target is 10 000 steps in at most 12x the time of 1 000.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import hybrid  # noqa: E402
from hybrid import LoadStep  # noqa: E402

from _common import provenance, timed, write_csv  # noqa: E402

CASE = hybrid.paper_case("T2-07")
P = 0.01
CYCLE = 100
FIELDS = ("history", "steps", "increments", "best_s", "runs_s", "time_total_s", "phases",
          "load_avg", "python", "date")


def history(kind: str, steps: int) -> list:
    if kind == "ramp":
        return [LoadStep(P * (1 + k / steps)) for k in range(steps + 1)]
    q = 0.5 * CASE.mu * P
    return [LoadStep(P)] + [LoadStep(P, q * (1 - abs(k % CYCLE - CYCLE / 2) / (CYCLE / 4)))
                            for k in range(1, steps + 1)]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--steps", type=int, nargs="+", default=[1000, 10000])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--csv", type=Path, default=Path(__file__).parent / "results" / "long_history.csv")
    args = p.parse_args(argv)
    hybrid.solve_punch(CASE.with_(load=history("fretting", 1)))     # imports, first-call set-up
    rows = []
    for kind in ("ramp", "fretting"):
        for n in args.steps:
            case = CASE.with_(load=history(kind, n))
            runs, res = timed(lambda: hybrid.solve_punch(case), args.repeat)
            st = res.stats
            rows.append({"history": kind, "steps": n, "increments": st["increments"],
                         "best_s": round(min(runs), 3), "runs_s": " ".join(f"{r:.3f}" for r in runs),
                         "time_total_s": round(st["time_total"], 3),
                         "phases": " ".join(f"{k}={v:.3f}" for k, v in st["times"].items()),
                         **provenance()})
            print(rows[-1])
        a, b = rows[-len(args.steps)], rows[-1]
        print(f"{kind}: {b['steps']} / {a['steps']} steps: {b['best_s'] / a['best_s']:.2f}x the "
              f"time (target <= {1.2 * b['steps'] / a['steps']:.0f}x)")
    write_csv(args.csv, FIELDS, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
