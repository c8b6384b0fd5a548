"""The verification report: ``python -m verification.paper.report --out DIR`` writes
``DIR/report.md`` with figures: hybrid and FEniCSx curves overlaid for the key cases, the agreement table,
the edge exponents next to the theory, the Nitsche parameter study and (from
``benchmarks/results/error_vs_time.csv``, made by ``benchmarks/error_vs_time.py``) error
against run time for both methods.
"""
from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

import numpy as np

import hybrid
from hybrid.output import prepare_folder, write_atomic, write_figure
from hybrid.paper.cases import FIG7_POINT
from hybrid.theory import edge_exponent, edge_slope

from .compare import shear_at_point, surface_difference

KEY_CASES = ["T1-02", "T1-08", "T2-09", "T2-11"]
HYBRID_LEVEL, FEM = 2, {"degree": 2, "level": 1}
EVT = Path(__file__).resolve().parents[2] / "benchmarks" / "results" / "error_vs_time.csv"


def _edge_shear_ratio(res) -> float:
    """tau_xy / sigma_y of the contact pair next to the edge: +-mu where the edge slides,
    0 without friction (the interface condition of the edge eigen-analysis)."""
    t = res.tractions
    k = np.flatnonzero(t["x"] < 1 - 1e-9)[-1]
    return float(t["t_t"][k] / t["t_n"][k]) if t["t_n"][k] else 0.0


def _overlay(results, out: Path) -> str:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2), constrained_layout=True)
    for (cid, (h, f)), color in zip(results.items(), plt.rcParams["axes.prop_cycle"].by_key()["color"]):
        for ax, name, label in zip(axes, ("sigma_y", "sigma_x", "tau_xy"),
                                   ("$\\sigma_y/\\sigma_{AV}$", "$\\sigma_x/\\sigma_{AV}$",
                                    "$\\tau_{xy}/\\sigma_{AV}$")):
            ax.plot(h.surface.x, getattr(h.surface, name), "-", color=color, label=f"{cid} hybrid")
            ax.plot(f.surface.x, getattr(f.surface, name), "o", mfc="none", ms=4, color=color,
                    label=f"{cid} FEniCSx P2")
            ax.set_xlabel("$x/w$")
            ax.set_ylabel(label)
            ax.set_xlim(0, 1)
            ax.grid(alpha=0.3)
    for ax, lim in zip(axes, ((0, 3), (-1, 4), (-2, 0.5))):
        ax.set_ylim(*lim)  # the edge node is singular; its value is off the scale
    axes[0].legend(fontsize=8, ncol=2)
    write_figure(fig, out / "overlay_surface.png", dpi=110)
    plt.close(fig)
    return "overlay_surface.png"


def main(argv=None) -> int:
    import verification

    ap = argparse.ArgumentParser(prog="python -m verification.paper.report", description=__doc__)
    ap.add_argument("--out", type=Path, default=Path("verification_report"))
    args = ap.parse_args(argv)
    args.out = prepare_folder(args.out)
    t0 = time.perf_counter()
    results = {cid: (hybrid.solve_punch(hybrid.paper_case(cid, mesh={"level": HYBRID_LEVEL})),
                     verification.solve_punch(hybrid.paper_case(cid), **FEM)) for cid in KEY_CASES}
    lines = ["# Verification report: hybrid vs FEniCSx (Nitsche)", "",
             f"hybrid mesh level {HYBRID_LEVEL}; FEniCSx Lagrange degree {FEM['degree']}, level "
             f"{FEM['level']}, gamma0 = {verification.DEFAULT_GAMMA0}, theta = 1.", "",
             f"![surface stresses]({_overlay(results, args.out)})", "",
             "## Agreement (x/w <= 0.8 unless stated)", "",
             f"| case | max d(sigma_y/sigma_AV) | max d(sigma_x/sigma_AV) | tau/sigma_AV at {FIG7_POINT} hybrid / FEniCSx | edge slope hybrid / FEniCSx | theory (edge sliding at the hybrid tau/sigma_y) |",
             "|---|---|---|---|---|---|"]
    for cid, (h, f) in results.items():
        case = hybrid.paper_case(cid)
        theory = f"{-edge_exponent(case.punch, case.block, shear_ratio=_edge_shear_ratio(h)):.3f}"
        lines.append(f"| {cid} | {surface_difference(h, f, 'sigma_y'):.4f} | {surface_difference(h, f, 'sigma_x'):.4f} "
                     f"| {shear_at_point(h):.3f} / {shear_at_point(f):.3f} | {edge_slope(h.surface.x, h.surface.sigma_y)[0]:.3f}"
                     f" / {edge_slope(f.surface.x, f.surface.sigma_y)[0]:.3f} | {theory} |")
    lines += ["", "## Nitsche parameter study (T2-09, P1, level 0)", "",
              f"| theta | gamma0 | sigma_AV | max d(sigma_y/sigma_AV) vs gamma0 = "
              f"{verification.DEFAULT_GAMMA0:g}, theta = 1 |", "|---|---|---|---|"]
    case = hybrid.paper_case("T2-09")
    ref = verification.solve_punch(case, degree=1, level=0)
    for theta in (1.0, 0.0, -1.0):
        for g0 in (10.0, 100.0, 1000.0):
            try:
                r = verification.solve_punch(case, degree=1, level=0, theta=theta, gamma0=g0)
            except verification.NitscheConvergenceError:
                lines.append(f"| {theta:g} | {g0:g} | no convergence | |")
                continue
            lines.append(f"| {theta:g} | {g0:g} | {r.sigma_av:.6g} | "
                         f"{surface_difference(r, ref, 'sigma_y'):.2e} |")
    lines += ["", "## Error against run time", ""]
    if EVT.exists():
        with open(EVT) as fh:
            rows = list(csv.DictReader(fh))
        lines += ["From `benchmarks/error_vs_time.py` (see its docstring for the references).", "",
                  "| case | method | level | time (s) | pressure error |", "|---|---|---|---|---|"]
        lines += [f"| {r['case']} | {r['method']} | {r['level']} | {float(r['time_s']):.3g} | "
                  f"{float(r['pressure_error']):.2e} |" for r in rows]
    else:
        lines.append("Run `python benchmarks/error_vs_time.py` first.")
    lines += ["", f"Generated in {time.perf_counter() - t0:.0f} s."]
    write_atomic(args.out / "report.md", "\n".join(lines) + "\n")
    print(f"wrote {args.out / 'report.md'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
