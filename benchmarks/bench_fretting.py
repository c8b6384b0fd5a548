"""Cost of a load history against one monotonic solve of the same case.

    python benchmarks/bench_fretting.py [--level 3] [--cycles 100] [--repeat 3]

The Cattaneo-Mindlin cylinder of ``studies/partial_slip.py`` (rigid cylinder, nearly
incompressible block, mu = 0.5, full model) on mesh ``level``: (a) one monotonic solve,
normal load then Q = 0.6 mu P; (b) the same followed by ``cycles`` tangential cycles
+-Q. A history reuses the one factorization and the condensed system, so (b) costs (a) plus
the contact events of the cycles. Writes ``benchmarks/results/fretting_cost.csv`` with the
best of ``repeat`` runs of each and the phase split; the target is (b) < 3 (a).
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import hybrid  # noqa: E402
from hybrid import LoadStep  # noqa: E402
from studies.partial_slip import MU, cylinder_case  # noqa: E402

from _common import provenance, timed, write_csv  # noqa: E402

FIELDS = ("kind", "level", "cycles", "dofs", "pairs", "increments", "best_s", "runs_s",
          "contact_s", "factorization_s", "load_avg", "python", "date")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--level", type=int, default=3)
    p.add_argument("--cycles", type=int, default=100)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--csv", type=Path, default=Path(__file__).parent / "results" / "fretting_cost.csv")
    args = p.parse_args(argv)
    case, pav = cylinder_case(args.level)
    q = 0.6 * MU * pav
    mono = case.with_(load=[LoadStep(pav), LoadStep(pav, q)])
    cycles = mono.with_(load=list(mono.history) + [LoadStep(pav, s * q) for _ in range(args.cycles)
                                                   for s in (-1.0, 1.0)])
    # imports, PETSc start-up: level 2 is the first that MUMPS factors (level 0 is SuperLU's)
    hybrid.solve_punch(case.with_(load=[LoadStep(pav)], mesh={"level": 2}))
    rows = []
    for kind, c in (("monotonic", mono), ("fretting", cycles)):
        runs, res = timed(lambda: hybrid.solve_punch(c), args.repeat)
        st = res.stats
        rows.append({"kind": kind, "level": args.level, "cycles": args.cycles if kind == "fretting" else 0,
                     "dofs": st["dofs"], "pairs": st["pairs"], "increments": st["increments"],
                     "best_s": round(min(runs), 3), "runs_s": " ".join(f"{r:.3f}" for r in runs),
                     "contact_s": round(st["times"]["contact"], 3),
                     "factorization_s": round(st["times"]["factorization"], 3),
                     **provenance()})
        print(rows[-1])
    ratio = rows[1]["best_s"] / rows[0]["best_s"]
    print(f"fretting / monotonic = {ratio:.2f} (target < 3)")
    write_csv(args.csv, FIELDS, rows)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
