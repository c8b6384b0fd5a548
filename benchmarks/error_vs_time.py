"""Error against run time: hybrid (ps4/ps5), hybrid with q4/q5, FEniCSx Nitsche P1/P2.

    python benchmarks/error_vs_time.py [--hybrid-levels 0 1 2 3 4 5] [--fenics-levels 0 1 2 3]
                                       [--no-fenics] [--out benchmarks/results]

Two cases, a ladder of meshes per method, wall time of each solve (mesh to recovery):

* frictionless: a rigid punch (1000 x stiffer) on the isotropic block T1-02; reference is the
  analytic rigid-flat-punch pressure 2 / (pi sqrt(1 - (x/w)^2)); error = max relative
  error of sigma_y / sigma_AV over the level-0 contact nodes with x/w <= 0.8.
* frictional: the paper's T2-09 (orthotropic, mu = 0.5); reference = Richardson
  extrapolation of the two finest hybrid ps4 levels (order from the three finest); errors
  in the contact pressure (as above), the shear tau_xy / sigma_AV at the paper's point
  ``hybrid.paper.cases.FIG7_POINT`` (x/w = 1, y/w = -3/64) just below the punch edge, and the total load for the given
  indentation.

Writes ``error_vs_time.csv`` (with each solve's time split in ``phases``: hybrid's mesh,
elements, assembly, factorization, condensation, contact, recovery; FEniCSx's mesh,
setup = forms, JIT and assembly set-up, solve = the Newton load steps, post) and
``error_vs_time.png``, and prints the observed rates and, at equal contact-pressure
error, the time ratio of FEniCSx P1 to hybrid.
"""
from __future__ import annotations

import argparse
import csv
import math
import time
from pathlib import Path

import numpy as np

import hybrid
from hybrid.theory import rigid_flat_punch_pressure

RIGID = hybrid.Material.isotropic(30000.0, 0.3)
POINT = np.array([hybrid.paper.cases.FIG7_POINT])
X_MAX = 0.8


def _cases():
    return {"frictionless": hybrid.paper_case("T1-02", punch=RIGID),
            "frictional": hybrid.paper_case("T2-09")}


def _pressure_points(case) -> np.ndarray:
    x = hybrid.solve_punch(case.with_(mesh={"level": 0})).surface.x
    return x[x <= X_MAX]


def _run(method: str, case, level: int):
    """(wall time, phases, surface x, sigma_y/sigma_AV, tau at POINT / sigma_AV, load) of one
    solve; phases: "name seconds; ..." of the solver's own timers."""
    t0 = time.perf_counter()
    if method.startswith("hybrid"):
        element = "q4" if method.endswith("q4") else "ps4"
        res = hybrid.solve_punch(case.with_(mesh={"level": level, "element": element}))
        load = res.P
        phases = res.stats["times"]
    else:
        import verification
        res = verification.solve_punch(case, degree=int(method[-1]), level=level)
        load = -res.reaction
        phases = {k[5:]: res.stats[k] for k in ("time_mesh", "time_setup", "time_solve",
                                                "time_post")}
    wall = time.perf_counter() - t0
    tau = res.stress_at(POINT)[0, 2] / res.sigma_av
    split = "; ".join(f"{k} {v:.3g}" for k, v in phases.items())
    return wall, split, res.surface.x, res.surface.sigma_y, tau, load


def richardson(values: list[np.ndarray]) -> tuple[np.ndarray, float]:
    """Extrapolated values from the three finest (h halving) and the observed order."""
    f0, f1, f2 = (np.asarray(v, float) for v in values[-3:])
    d1, d2 = np.abs(f1 - f0).max(), np.abs(f2 - f1).max()
    p = math.log2(d1 / d2) if d2 > 0 and d1 > 0 else float("nan")
    p_used = p if np.isfinite(p) and p > 0.3 else 1.0
    return f2 + (f2 - f1) / (2 ** p_used - 1), p


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hybrid-levels", type=int, nargs="+", default=[0, 1, 2, 3, 4, 5])
    ap.add_argument("--fenics-levels", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--no-fenics", action="store_true")
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("results"))
    args = ap.parse_args(argv)
    methods = {"hybrid-ps4": args.hybrid_levels, "hybrid-q4": args.hybrid_levels}
    if not args.no_fenics:
        methods.update({"fenics-p1": args.fenics_levels, "fenics-p2": args.fenics_levels[:-1]})

    hybrid.linalg.available_backends()   # one-off petsc4py/MPI import outside the timings
    rows = []
    for cname, case in _cases().items():
        xp = _pressure_points(case)
        runs = {}
        for method, levels in methods.items():
            if method.startswith("fenics"):   # JIT-compile the forms outside the timings
                _run(method, case, min(levels))
            for level in levels:
                wall, split, x, sy, tau, load = _run(method, case, level)
                runs[method, level] = (wall, split, np.interp(xp, x, sy), tau, load)
                print(f"{cname:12s} {method:10s} level {level}: {wall:8.2f} s", flush=True)
        fine = [runs["hybrid-ps4", lv] for lv in args.hybrid_levels[-3:]]
        if cname == "frictionless":
            ref_p = rigid_flat_punch_pressure(xp)
            order = {}
        else:
            ref_p, p_p = richardson([r[2] for r in fine])
            ref_tau, p_tau = richardson([np.array([r[3]]) for r in fine])
            ref_load, p_load = richardson([np.array([r[4]]) for r in fine])
            order = {"pressure": p_p, "tau": p_tau, "load": p_load}
            print(f"Richardson orders (hybrid ps4, finest three): {order}")
        for (method, level), (wall, split, p, tau, load) in runs.items():
            row = {"case": cname, "method": method, "level": level, "time_s": wall,
                   "phases": split,
                   "pressure_error": float(np.abs(p / ref_p - 1).max())}
            if cname == "frictional":
                row["tau_error"] = float(abs(tau / ref_tau[0] - 1))
                row["load_error"] = float(abs(load / ref_load[0] - 1))
            rows.append(row)

    args.out.mkdir(parents=True, exist_ok=True)
    keys = ["case", "method", "level", "time_s", "pressure_error", "tau_error", "load_error",
            "phases"]
    with open(args.out / "error_vs_time.csv", "w", newline="") as fh:
        wr = csv.DictWriter(fh, keys)
        wr.writeheader()
        wr.writerows(rows)
    _report(rows)
    _plot(rows, args.out / "error_vs_time.png")
    print(f"wrote {args.out / 'error_vs_time.csv'} and {args.out / 'error_vs_time.png'}")


def series(rows, case, method, metric):
    sel = sorted((r for r in rows if r["case"] == case and r["method"] == method),
                 key=lambda r: r["level"])
    return np.array([r["time_s"] for r in sel]), np.array([r[metric] for r in sel])


def _report(rows) -> None:
    for case in ("frictionless", "frictional"):
        for method in sorted({r["method"] for r in rows}):
            t, e = series(rows, case, method, "pressure_error")
            if len(e) >= 2 and (e > 0).all():
                rate = np.log2(e[:-1] / e[1:])
                print(f"{case:12s} {method:10s} pressure error "
                      f"{' '.join(f'{v:.2e}' for v in e)}; observed rate per halving "
                      f"{' '.join(f'{v:.2f}' for v in rate)}")
        at = time_at_error(rows, case, "pressure_error")
        if at:
            target, th, tf = at
            print(f"{case}: at pressure error {target:.3g}: hybrid {th:.3g} s, FEniCSx P1 "
                  f"{tf:.3g} s, ratio {tf / th:.3g}")


def _nonzero(t, e):
    keep = e > 0
    return t[keep], e[keep]


def _front(t, e):
    """The points of (time, error) not beaten by a faster one (sorted by time): a
    non-monotone ladder (e.g. a bracket's midpoint) interpolated by its best so far."""
    order = np.argsort(t, kind="stable")
    t, e = t[order], e[order]
    keep = e <= np.minimum.accumulate(e)
    return t[keep], e[keep]


def time_at_error(rows, case, metric, fast="hybrid-ps4", slow="fenics-p1", min_points=2):
    """(error, time of ``fast``, time of ``slow``) at the smallest error both reach (log-log
    interpolation of each method's error against time along its front, :func:`_front`; a
    zero error, the reference itself, left out), or None with fewer than ``min_points``
    ``slow`` points. An error above all of a method's is given its fastest time."""
    (t_h, e_h), (t_f, e_f) = (_front(*_nonzero(*series(rows, case, m, metric)))
                              for m in (fast, slow))
    if len(e_f) < min_points:
        return None
    target = max(e_f.min(), e_h.min())
    th = np.exp(np.interp(np.log(target), np.log(e_h[::-1]), np.log(t_h[::-1])))
    tf = np.exp(np.interp(np.log(target), np.log(e_f[::-1]), np.log(t_f[::-1])))
    return target, th, tf


def print_ratios(rows, case, metrics, slows=("fenics-p1", "fenics-p2"), fast="hybrid-ps4"):
    """Print, per metric and slow method, the time ratio at equal error of
    :func:`time_at_error` (one slow point suffices); a ratio at an error above all of
    ``fast``'s is a lower bound, marked ">=", with ``fast``'s largest error."""
    for metric in metrics:
        for slow in slows:
            at = time_at_error(rows, case, metric, fast=fast, slow=slow, min_points=1)
            if not at:
                continue
            target, th, tf = at
            coarsest = max(r[metric] for r in rows if r["case"] == case and r["method"] == fast)
            bound = target > coarsest
            print(f"{metric}: at error {target:.3g}: {fast} {th:.3g} s, {slow} {tf:.3g} s, "
                  f"ratio {'>= ' if bound else ''}{tf / th:.3g}"
                  + (f" ({fast}'s coarsest level has {coarsest:.3g})" if bound else ""))


def _plot(rows, path: Path) -> None:
    plot_panels(rows, [
        ("frictionless", "pressure_error", "frictionless: $\\sigma_y/\\sigma_{AV}$ vs analytic"),
        ("frictional", "pressure_error", "T2-09: $\\sigma_y/\\sigma_{AV}$ vs Richardson"),
        ("frictional", "tau_error", "T2-09: $\\tau_{xy}$ at (1, -0.047) w"),
        ("frictional", "load_error", "T2-09: load for the given indentation")], path)


STYLES = {"hybrid-ps4": "o-", "hybrid-q4": "s--", "fenics-p1": "^-", "fenics-p2": "v-"}


def plot_panels(rows, panels, path: Path, styles=None) -> None:
    """One log-log panel of relative error against wall time per ``(case, metric, title)``,
    a line per method of ``styles`` (``{method: (line style, legend label)}``; default
    :data:`STYLES`, labelled by the method's name); zero errors left out."""
    styles = styles or {m: (s, m) for m, s in STYLES.items()}
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, len(panels), figsize=(4 * len(panels), 4),
                             constrained_layout=True)
    for ax, (case, metric, title) in zip(axes, panels):
        for method, (style, label) in styles.items():
            t, e = _nonzero(*series(rows, case, method, metric))
            if len(e):
                ax.loglog(t, e, style, label=label)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("wall time (s)")
        ax.set_ylabel("relative error")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    fig.savefig(path, dpi=120)


if __name__ == "__main__":
    main()
