"""Time ``solve_punch`` per mesh level and factorization backend, with the phase split.

    python benchmarks/bench_punch.py --levels 0 1 2 3 4 5 5:1.5 6 --backend superlu mumps

Runs the frictional case T2-07 on every mesh (``L`` = mesh level L, ``L:g`` = level L
with grading g; level 5 with grading 1.5 has 1.17M dofs) and the paper-sized case
(``--paper-case``, default T1-01, at mesh level 0, close to the paper's 684-dof mesh)
once per backend. Prints dofs, contact pairs, total time (including the result's
surface stresses) and the phases of ``r.stats['times']``: mesh, elements (element
matrices), assembly (of the sparse K), factorization (with MUMPS including the Schur
complement on the contact dofs), condensation (the contact flexibility W K^-1 W^T: from
that Schur complement, or by 2m solves with SuperLU; plus two solves), contact,
recovery. It rewrites ``benchmarks/results/punch_timing.csv`` (or ``--csv``; ``--append``
adds to it). Targets: >= 100k dofs under 10 s; >= 1M dofs under 60 s.

The backend's one-off import (petsc4py/MPI start-up, ~0.4 s) is done before the timings.
"""
from __future__ import annotations

import argparse
import csv
import platform
import time
from pathlib import Path

import hybrid
from hybrid.linalg import Backend, available_backends, resolve_backend

PHASES = ("mesh", "elements", "assembly", "factorization", "condensation", "contact",
          "recovery")
FIELDS = ("case", "level", "grading", "backend", "schur_complement", "dofs", "free_dofs",
          "pairs", "factor_nnz", "total_s", *(f"{p}_s" for p in PHASES), "increments",
          "iterations", "P", "python", "date")


def parse_mesh(spec: str) -> tuple[int, float]:
    """``"5"`` -> (5, 2.0) (the default grading), ``"5:1.5"`` -> (5, 1.5)."""
    level, _, grading = spec.partition(":")
    return int(level), float(grading) if grading else hybrid.MeshSpec().grading


def run(case_id: str, level: int, grading: float, backend: Backend) -> dict:
    case = hybrid.paper_case(case_id, mesh={"level": level, "grading": grading},
                             solver={"backend": backend.value})
    t0 = time.perf_counter()
    r = hybrid.solve_punch(case)
    total = time.perf_counter() - t0
    st, times = r.stats, r.stats["times"]
    row = {"case": case_id, "level": level, "grading": grading, "backend": backend.value,
           "schur_complement": st["schur_complement"], "dofs": st["dofs"],
           "free_dofs": st["free_dofs"], "pairs": st["pairs"], "factor_nnz": st["factor_nnz"],
           "total_s": round(total, 3), "increments": st.get("increments"),
           "iterations": st.get("iterations"), "P": getattr(r, "P", ""),
           "python": platform.python_version(), "date": time.strftime("%Y-%m-%d %H:%M")}
    for p in PHASES:
        row[f"{p}_s"] = round(times.get(p, 0.0), 3)
    return row


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--levels", type=parse_mesh, nargs="+", default=["0", "1", "2", "3", "4"],
                    help="mesh levels, each L or L:grading")
    ap.add_argument("--backend", nargs="+", default=["auto"],
                    help="superlu, mumps, auto (resolved to what is available) or all")
    ap.add_argument("--case", default="T2-07", help="frictional case run at every level")
    ap.add_argument("--paper-case", default="T1-01", help="run at level 0 ('' to skip)")
    ap.add_argument("--csv", type=Path,
                    default=Path(__file__).resolve().parent / "results" / "punch_timing.csv")
    ap.add_argument("--append", action="store_true", help="append rows to --csv")
    args = ap.parse_args(argv)

    if args.backend == ["all"]:
        backends = available_backends()
    else:
        backends = list(dict.fromkeys(resolve_backend(b) for b in args.backend))
    available_backends()          # one-off imports (petsc4py, MPI) outside the timings
    jobs = [(args.case, lv, g, b) for lv, g in args.levels for b in backends]
    if args.paper_case:
        jobs += [(args.paper_case, 0, hybrid.MeshSpec().grading, b) for b in backends]

    head = (f"{'case':6} {'lvl':>3} {'grad':>4} {'backend':8} {'dofs':>9} {'pairs':>6} "
            f"{'total':>7} " + " ".join(f"{p[:6]:>7}" for p in PHASES))
    print(head)
    print("-" * len(head))
    rows = []
    for case_id, level, grading, backend in jobs:
        row = run(case_id, level, grading, backend)
        rows.append(row)
        print(f"{case_id:6} {level:3d} {grading:4.2g} {backend.value:8} {row['dofs']:9d} "
              f"{row['pairs']:6d} {row['total_s']:7.2f} "
              + " ".join(f"{row[p + '_s']:7.2f}" for p in PHASES), flush=True)
    args.csv.parent.mkdir(parents=True, exist_ok=True)
    append = args.append and args.csv.exists()
    with open(args.csv, "a" if append else "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        if not append:
            w.writeheader()
        w.writerows(rows)
    print(f"wrote {args.csv}")


if __name__ == "__main__":
    main()
