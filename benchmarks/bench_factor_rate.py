"""The MUMPS factorization's flop rate against a dense matrix multiply timed in the same run.

    python benchmarks/bench_factor_rate.py [--levels 3 4 5:1.5] [--threads 1 2] [--repeat 3]
                                           [--configs default pord amd metis scotch blr]

The punch T2-07 (as ``benchmarks/bench_punch.py``; ``5:1.5`` is the 1.17 M-dof mesh): the
stiffness K and the contact dofs of ``hybrid.solve_punch`` are taken at its factorization
call, then K is factored by MUMPS (LDL^T, one MPI rank) in each configuration:

* ``default``: hybrid's, with the Schur complement on the contact dofs (MUMPS then uses AMD
  whatever ICNTL(7) asks);
* ``pord`` / ``amd`` / ``metis`` / ``scotch``: without the Schur complement, ICNTL(7) = 4 /
  0 / 5 / 3 (the ordering MUMPS reports it used, INFOG(7), is in the table);
* ``blr`` / ``blr-pord``: ``default`` / ``pord`` with block low-rank factorization,
  ICNTL(35) = 2, CNTL(7) = 1e-12 (relative; the solution's change against ``default`` on a
  random right-hand side is in the table).

Rates = MUMPS's elimination flops RINFOG(3) / the wall time of the whole factor call
(``gflops``: matrix hand-over, analysis, factorization, Schur complement) and / the numeric
factorization alone (``gflops_numeric``: PETSc's MatCholFctrNum event; the analysis, with the
ordering, is ``analysis_s``, MatCholFctrSym). The dense rate: C = A B of two 3000 x 3000 matrices
(2 n^3 flops), best of 3, in the same process. BLAS threads (OpenBLAS, which MUMPS and numpy
share) are set per fresh process by ``OPENBLAS_NUM_THREADS``; each (mesh, threads) job runs
``repeat`` times in fresh processes and the best time per configuration is kept. Writes
``benchmarks/results/factor_rate.csv`` and ``factor_rate.md`` (the table), with the load
average of each process.
"""
from __future__ import annotations

import argparse
import gc
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from _common import provenance, write_csv  # noqa: E402

CONFIGS = {"default": (True, None, {}), "pord": (False, 4, {}), "amd": (False, 0, {}),
           "metis": (False, 5, {}), "scotch": (False, 3, {}),
           "blr": (True, None, {"mat_mumps_icntl_35": 2, "mat_mumps_cntl_7": 1e-12}),
           "blr-pord": (False, 4, {"mat_mumps_icntl_35": 2, "mat_mumps_cntl_7": 1e-12})}
ORDERINGS = {0: "AMD", 1: "user", 2: "AMF", 3: "SCOTCH", 4: "PORD", 5: "METIS", 6: "QAMD"}
DENSE_N = 3000
FIELDS = ("level", "grading", "dofs", "schur_dofs", "threads", "config", "ordering_used",
          "factor_nnz", "flops", "best_s", "runs_s", "analysis_s", "numeric_s", "gflops",
          "gflops_numeric", "dense_gflops", "rate_over_dense", "numeric_rate_over_dense",
          "solution_change", "load_avgs", "python", "date")
EVENTS = ("MatCholFctrSym", "MatCholFctrNum")


class _Captured(Exception):
    pass


def system(level: int, grading: float):
    """(K, contact dofs) of the punch T2-07 at its factorization call."""
    import hybrid
    from hybrid import linalg
    box = {}
    mumps = linalg._BACKENDS[linalg.Backend.MUMPS]

    def capture(K, schur_dofs=None):
        box["K"], box["schur"] = K, schur_dofs
        raise _Captured

    linalg._BACKENDS[linalg.Backend.MUMPS] = capture
    try:
        hybrid.solve_punch(hybrid.paper_case("T2-07", mesh={"level": level, "grading": grading},
                                             solver={"backend": "mumps"}))
    except _Captured:
        pass
    finally:
        linalg._BACKENDS[linalg.Backend.MUMPS] = mumps
    return box["K"], box["schur"]


def dense_rate(n: int = DENSE_N) -> float:
    """GFLOP/s of a dense n x n matrix product, best of 3."""
    rng = np.random.default_rng(0)
    a, b = rng.random((n, n)), rng.random((n, n))
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        a @ b
        best = min(best, time.perf_counter() - t0)
    return 2.0 * n ** 3 / best / 1e9


def worker(level: int, grading: float, configs: list[str]) -> dict:
    from hybrid import linalg
    from hybrid._mumps_schur import petsc
    linalg.available_backends()
    PETSc = petsc()
    PETSc.Log.begin()
    events = [PETSc.Log.Event(e) for e in EVENTS]
    K, schur = system(level, grading)
    rhs = np.random.default_rng(1).standard_normal(K.shape[0])
    out = {"dofs": K.shape[0], "schur_dofs": len(schur), "dense_gflops": dense_rate(),
           "configs": {}}
    reference = None
    for name in configs:
        use_schur, ordering, controls = CONFIGS[name]
        kwargs = {} if ordering is None else {"ordering": ordering}
        gc.collect()
        before = [e.getPerfInfo()["time"] for e in events]
        t0 = time.perf_counter()
        f = linalg._Mumps(K, schur if use_schur else None, controls=controls, **kwargs)
        wall = time.perf_counter() - t0
        analysis, numeric = (e.getPerfInfo()["time"] - b for e, b in zip(events, before))
        x = f.solve(rhs)
        if name == "default":
            reference = x
        change = (float(np.abs(x - reference).max() / np.abs(reference).max())
                  if reference is not None else float("nan"))
        out["configs"][name] = {"time_s": wall, "analysis_s": analysis, "numeric_s": numeric,
                                "flops": f.flops, "nnz": f.nnz,
                                "ordering": ORDERINGS.get(f.ordering, str(f.ordering)),
                                "solution_change": change}
        del f
    return {**out, **provenance()}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--levels", nargs="+", default=["3", "4", "5:1.5"])
    ap.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--configs", nargs="+", default=list(CONFIGS), choices=list(CONFIGS))
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("results"))
    ap.add_argument("--worker", nargs=2, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if "default" not in args.configs:
        args.configs.insert(0, "default")
    if args.worker:
        level, grading = args.worker
        print(json.dumps(worker(int(level), float(grading), args.configs)))
        return
    rows = []
    for spec in args.levels:
        level, _, grading = spec.partition(":")
        grading = grading or "2.0"
        for threads in args.threads:
            env = {**os.environ, "OPENBLAS_NUM_THREADS": str(threads)}
            runs = []
            for _ in range(args.repeat):
                proc = subprocess.run([sys.executable, __file__, "--worker", level, grading,
                                       "--configs", *args.configs], env=env,
                                      capture_output=True, text=True, check=False)
                if proc.returncode:
                    raise RuntimeError(f"level {spec}, {threads} threads:\n{proc.stderr[-3000:]}")
                runs.append(json.loads(proc.stdout.strip().splitlines()[-1]))
            dense = max(r["dense_gflops"] for r in runs)
            for name in args.configs:
                times = [r["configs"][name]["time_s"] for r in runs]
                numeric = min(r["configs"][name]["numeric_s"] for r in runs)
                c = runs[0]["configs"][name]
                rate = c["flops"] / min(times) / 1e9
                rows.append({"level": int(level), "grading": float(grading),
                             "dofs": runs[0]["dofs"], "schur_dofs": runs[0]["schur_dofs"],
                             "threads": threads, "config": name, "ordering_used": c["ordering"],
                             "factor_nnz": c["nnz"], "flops": f"{c['flops']:.3e}",
                             "best_s": round(min(times), 3),
                             "runs_s": " ".join(f"{t:.3f}" for t in times),
                             "analysis_s": round(min(r["configs"][name]["analysis_s"]
                                                     for r in runs), 3),
                             "numeric_s": round(numeric, 3),
                             "gflops": round(rate, 2),
                             "gflops_numeric": round(c["flops"] / numeric / 1e9, 2),
                             "dense_gflops": round(dense, 2),
                             "rate_over_dense": round(rate / dense, 3),
                             "numeric_rate_over_dense": round(c["flops"] / numeric / 1e9
                                                              / dense, 3),
                             "solution_change": f"{c['solution_change']:.1e}",
                             "load_avgs": " ".join(r["load_avg"] for r in runs),
                             "python": runs[0]["python"], "date": runs[0]["date"]})
                print(rows[-1], flush=True)
            write_csv(args.out / "factor_rate.csv", FIELDS, rows)
    _markdown(rows, args.out / "factor_rate.md")


def _markdown(rows, path: Path) -> None:
    cols = ("dofs", "threads", "config", "ordering_used", "factor_nnz", "flops", "best_s",
            "analysis_s", "numeric_s", "gflops", "gflops_numeric", "dense_gflops",
            "numeric_rate_over_dense", "solution_change", "load_avgs")
    lines = ["# MUMPS factorization rate against the dense rate (punch T2-07)", "",
             "Measured under load (2 shared cores; the load averages of the three fresh "
             "processes are beside each row); `benchmarks/bench_factor_rate.py`.", "",
             "| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(str(r[c]) for c in cols) + " |" for r in rows]
    path.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
