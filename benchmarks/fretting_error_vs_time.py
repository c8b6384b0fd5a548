"""Error against run time for one fretting cycle: hybrid (ps4) and FEniCSx Nitsche P1 / P2-P1.

    python benchmarks/fretting_error_vs_time.py [--hybrid-levels 0 1 2 3 4]
                                                [--p1-levels 0] [--p2-levels 0]
                                                [--repeat 3] [--fenics-repeat 1]
                                                [--out benchmarks/results] [--replot]

The case: the Cattaneo-Mindlin / Mindlin-Deresiewicz cylinder of ``studies/partial_slip.py``
and tests/test_verification_history.py (rigid cylinder R = 20 w on a nu = 0.4999 block,
mu = 0.5, Hertz half-width a = w/2, full model). The history, by displacement in both
channels as the tests drive it: the press and the u_x amplitude that hybrid level 2 reaches
under P and Q* = 0.6 mu P, then +u_x, -u_x, +u_x (one full cycle). FEniCSx: P1 displacement
elements (they lock on the nearly incompressible block) and Taylor-Hood P2-P1 (``mixed``),
the tests' mesh (facets w/16 along the face, grading 2) halved per level, with 8 2^level
sub-steps per load step (the trapezoid rule over the sub-steps is part of the loop area).

Errors against closed forms (each method's own P and Q*): the frictional energy of the cycle
(area of the (u_x, F_x) loop) against Mindlin-Deresiewicz ``hybrid.theory.fretting_energy``;
the stick-zone half-width after the first +u_x (midpoint of the bracket last sticking /
first non-sticking facet) against Cattaneo-Mindlin ``a sqrt(1 - Q/(mu P))``, relative to a.
Wall time: each solve (mesh to result) timed inside a fresh process, best of ``repeat``
processes (``fenics-repeat`` for FEniCSx, whose runs take minutes; the form JIT is on disk
after the first), with each process's load average. Writes ``fretting_error_vs_time.csv`` and
``.png``; prints the time ratio of FEniCSx to hybrid at equal error (log-log interpolation)
and FEniCSx's Newton iterations per sub-step and per tangential load step (the press left
out). Level 0 of FEniCSx takes 2.5-6 min under load (P1: 60 Newton iterations a sub-step),
hence the default ladders (P2-P1 level 1, 4x the cells and 16 sub-steps a step, was stopped
unfinished after 3 min for lack of time, not measured). ``--replot`` redoes the
figure and the ratios from the CSV.
"""
from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import hybrid  # noqa: E402
from hybrid import Control, LoadStep  # noqa: E402
from hybrid.theory.partial_slip import contact_modulus, fretting_energy, hertz_contact  # noqa: E402
from studies import partial_slip as ps  # noqa: E402

from _common import best_fresh_run, provenance, read_csv, write_csv  # noqa: E402
from error_vs_time import plot_panels, print_ratios  # noqa: E402

CASE = "fretting"
RATIO = 0.6
#: the FEniCSx mesh of tests/test_verification_history.py at level 0
FENICS_MESH = {"h_min": 1 / 16, "h_near": 1 / 16, "ratio": 2.0}
SUB_STEPS = 8
METHODS = ("hybrid-ps4", "fenics-p1", "fenics-p2")
STYLES = {"hybrid-ps4": ("o-", "hybrid ps4"), "fenics-p1": ("^-", "FEniCSx P1"),
          "fenics-p2": ("v-", "FEniCSx P2-P1 (mixed)")}
METRICS = {"energy_error": "energy per cycle vs Mindlin-Deresiewicz",
           "stick_error": "stick half-width vs Cattaneo-Mindlin, / a"}
FIELDS = ("case", "method", "level", "dofs", "time_s", "runs_s", "load_avgs", "energy",
          "energy_closed_form", "energy_error", "stick_mid", "stick_closed_form",
          "stick_error", "newton_per_substep", "newton_per_step", "substeps", "python", "date")


def amplitudes() -> tuple[float, float]:
    """(press u_y, tangential u_x amplitude): hybrid level 2 under P then Q* = 0.6 mu P."""
    case, pav = ps.cylinder_case(2)
    res = hybrid.solve_punch(case.with_(load=[LoadStep(pav), LoadStep(pav, RATIO * ps.MU * pav)]))
    return -res.steps[0].platen_u[1], res.steps[1].platen_u[0]


def history(case, delta: float, amp: float):
    d = Control.DISPLACEMENT
    return case.with_(load=[LoadStep(delta, 0.0, control=d)]
                      + [LoadStep(delta, s * amp, control=d) for s in (1, -1, 1)])


def solve(method: str, level: int, delta: float, amp: float) -> dict:
    """One solve and its errors (the worker of a fresh process)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    case = history(ps.cylinder_case(level)[0], delta, amp)
    t0 = time.perf_counter()
    if method == "hybrid-ps4":
        res = hybrid.solve_punch(case)
        dofs = res.stats["dofs"]
    else:
        import verification
        degree = int(method[-1])
        res = verification.solve_punch(case, degree=degree, mixed=degree == 2, level=level,
                                       steps=SUB_STEPS * 2 ** level, **FENICS_MESH)
        dofs = res.stats["dofs"]
    wall = time.perf_counter() - t0
    e_star = contact_modulus(case.punch, case.block)
    P = -np.mean([s.platen_force[1] for s in res.steps[1:]])
    Q = max(abs(s.platen_force[0]) for s in res.steps[1:])
    W, W_ref = float(ps.loop_energies(res)[0]), fretting_energy(Q, P, ps.MU, e_star)
    a = hertz_contact(P, ps.RADIUS, e_star)[0]
    c = a * np.sqrt(1.0 - res.steps[1].platen_force[0] / (ps.MU * P))
    mid = float(np.mean(ps.stick_bracket(res.steps[1])))
    out = {"time_s": wall, "dofs": int(dofs), "energy": W, "energy_closed_form": W_ref,
           "energy_error": abs(W / W_ref - 1.0), "stick_mid": mid, "stick_closed_form": float(c),
           "stick_error": abs(mid - c) / a}
    if method != "hybrid-ps4":
        its = [n for s in res.steps[1:] for n in s.newton_iterations]
        out.update(newton_per_substep=float(np.mean(its)), substeps=len(its),
                   newton_per_step=float(sum(its) / (len(res.steps) - 1)))
    return out


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hybrid-levels", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    ap.add_argument("--p1-levels", type=int, nargs="*", default=[0])
    ap.add_argument("--p2-levels", type=int, nargs="*", default=[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--fenics-repeat", type=int, default=1)
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("results"))
    ap.add_argument("--replot", action="store_true", help="figure and ratios from the CSV")
    ap.add_argument("--worker", nargs=4, metavar=("METHOD", "LEVEL", "DELTA", "AMP"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        m, lv, d, u = args.worker
        print(json.dumps({**solve(m, int(lv), float(d), float(u)), **provenance()}))
        return
    csv_path = args.out / "fretting_error_vs_time.csv"
    if args.replot:
        summarize(read_csv(csv_path, ("time_s", *METRICS, "newton_per_substep",
                                      "newton_per_step")), args.out)
        return
    delta, amp = amplitudes()
    print(f"press u_y = {delta:.6g}, amplitude u_x = {amp:.6g}")
    rows = []
    for method, levels in zip(METHODS, (args.hybrid_levels, args.p1_levels, args.p2_levels)):
        for level in levels:
            row = {"case": CASE, "method": method, "level": level,
                   **best_fresh_run(Path(__file__), ["--worker", method, str(level),
                                                     repr(delta), repr(amp)],
                                    args.repeat if method == "hybrid-ps4"
                                    else args.fenics_repeat)}
            rows.append(row)
            print({k: row.get(k) for k in ("method", "level", "dofs", "runs_s", "load_avgs",
                                          "energy_error", "stick_error", "newton_per_substep",
                                          "newton_per_step")}, flush=True)
            write_csv(csv_path, FIELDS, rows)
    summarize(rows, args.out)


def summarize(rows: list[dict], out: Path) -> None:
    """Print the time ratios at equal error and FEniCSx's Newton iterations; write the PNG."""
    for r in rows:
        if r["method"] != "hybrid-ps4":
            print(f"{r['method']} level {r['level']}: {r['newton_per_substep']:.2f} Newton "
                  f"iterations per sub-step, {r['newton_per_step']:.1f} per load step")
    print_ratios(rows, CASE, METRICS)
    plot_panels(rows, [(CASE, m, f"fretting cycle, cylinder on a nu = 0.4999 block:\n{t}")
                       for m, t in METRICS.items()], out / "fretting_error_vs_time.png",
                styles=STYLES)
    print(f"wrote {out / 'fretting_error_vs_time.png'}")


if __name__ == "__main__":
    main()
