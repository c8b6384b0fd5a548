"""Error against run time on the pin against an independent reference: the frictionless
clearance pin's closed form, hybrid (ps4) and FEniCSx Nitsche P1 / P2.

    python benchmarks/pin_closed_form_error_vs_time.py [--hybrid-levels 0 1 2 3]
        [--p1-levels 0 1 2] [--p2-levels 0 1] [--repeat 3] [--fenics-repeat 1]
        [--width 5120] [--check-width 20480] [--out benchmarks/results] [--replot]

``benchmarks/pin_error_vs_time.py`` measures both methods against hybrid's own Richardson
extrapolation. Here the reference is ``hybrid.theory.pin_contact_for_load`` (Persson 1964,
Ciavarella & Decuzzi 2001: an infinite isotropic plate, frictionless): a plane-stress plate
E = 10, nu = 0.3, a rigid pin (1000 x stiffer; the theory's ``pin=None``), mu = 0, clearance
2e-3 R, P / (E* Delta) = 2, on a square plate of side ``width`` R with the hole in its
middle. Errors: the peak hole-edge hoop stress ``max sigma_tt / sigma_b`` (at the contact
edge, ~62 deg) against the closed form's maximum over theta, and the contact half-angle
(hybrid: midpoint of its closed/open bracket; FEniCSx: the angular measure of its quadrature
points in contact). The finite plate adds a net-section hoop stress ~4 R / W of the bearing
stress (tests/test_pin_theory.py), hence the 5120 R plate; its remaining effect is measured
by hybrid's finest level on a ``check-width`` plate and printed beside the smallest error
plotted. The peak pressure ``-min sigma_rr / sigma_b`` against ``p(0)`` is in the CSV but not
plotted: it is converged to ~5e-4 from level 1 on, as small as the plate's effect on it.

Wall time: each solve timed inside a fresh process, best of ``repeat`` processes
(``fenics-repeat`` for FEniCSx), each process's load average beside it. Writes
``pin_closed_form_error_vs_time.csv`` and ``.png`` and prints the time ratio of FEniCSx P1
and P2 to hybrid at equal error (the default ladder: ~40 min under load, FEniCSx P1 level 2
alone 17 min; hybrid level 3 on this plate has 0.4 M dofs); ``--replot`` redoes the figure and the ratios from the CSV.
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from hybrid import Load, Material, PinCase  # noqa: E402
from hybrid.theory import contact_modulus, pin_contact_for_load  # noqa: E402

from _common import best_fresh_run, provenance, read_csv, write_csv  # noqa: E402
from error_vs_time import plot_panels, print_ratios  # noqa: E402
from pin_error_vs_time import solve_pin_by  # noqa: E402

PLATE = Material.isotropic(10.0, 0.3, "stress")
RIGID = Material.isotropic(1e4, 0.3, "stress")
CLEARANCE = 2e-3
LOAD_PARAMETER = 2.0
SCENE = "pin-closed-form"
METHODS = ("hybrid-ps4", "fenics-p1", "fenics-p2")
STYLES = {"hybrid-ps4": ("o-", "hybrid ps4"), "fenics-p1": ("^-", "FEniCSx P1"),
          "fenics-p2": ("v-", "FEniCSx P2")}
METRICS = {"peak_hoop": "peak hoop stress $\\sigma_{\\theta\\theta}/\\sigma_b$",
           "half_angle": "contact half-angle"}
FIELDS = ("case", "method", "level", "width", "dofs", "time_s", "runs_s", "load_avgs",
          "peak_hoop", "half_angle", "peak_pressure", "peak_hoop_error", "half_angle_error",
          "peak_pressure_error", "python", "date")


def pin_case(width: float) -> PinCase:
    if not width >= 20.0:
        raise ValueError(f"width must be >= 20 R (a large plate), got {width!r}")
    sigma_b = LOAD_PARAMETER * contact_modulus(PLATE, RIGID) * CLEARANCE / 2.0
    return PinCase(plate=PLATE, pin=RIGID, clearance=CLEARANCE, mu=0.0, width=width,
                   edge_distance=width / 2, length=width, load=Load("force", sigma_b))


def solve(method: str, level: int, width: float) -> dict:
    """One solve (the worker of a fresh process)."""
    if method not in METHODS:
        raise ValueError(f"method must be one of {METHODS}, got {method!r}")
    res, dofs, half, wall = solve_pin_by(method, pin_case(width), level)
    return {"time_s": wall, "dofs": dofs,
            "peak_hoop": float(res.hole.sigma_tt.max()),
            "peak_pressure": float(-res.hole.sigma_rr.min()), "half_angle": half}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hybrid-levels", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--p1-levels", type=int, nargs="*", default=[0, 1, 2])
    ap.add_argument("--p2-levels", type=int, nargs="*", default=[0, 1])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--fenics-repeat", type=int, default=1)
    ap.add_argument("--width", type=float, default=5120.0)
    ap.add_argument("--check-width", type=float, default=20480.0)
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("results"))
    ap.add_argument("--replot", action="store_true", help="figure and ratios from the CSV")
    ap.add_argument("--worker", nargs=3, metavar=("METHOD", "LEVEL", "WIDTH"),
                    help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.worker:
        m, lv, w = args.worker
        print(json.dumps({**solve(m, int(lv), float(w)), **provenance()}))
        return
    csv_path = args.out / "pin_closed_form_error_vs_time.csv"
    if args.replot:
        numeric = ("width", "time_s", "peak_hoop", "half_angle", "peak_pressure",
                   "peak_hoop_error", "half_angle_error", "peak_pressure_error")
        summarize(read_csv(csv_path, numeric), args.out, args.width)
        return
    ref = pin_contact_for_load(LOAD_PARAMETER, PLATE, None)
    refs = {"peak_hoop": float(ref.hoop_stress(np.linspace(0.0, 180.0, 18001)).max()),
            "peak_pressure": ref.peak_pressure, "half_angle": ref.half_angle}
    print(f"closed form: peak hoop stress {refs['peak_hoop']:.6g} sigma_b, peak pressure "
          f"{ref.peak_pressure:.6g} sigma_b, half-angle {ref.half_angle:.4f} deg")
    rows = []

    def run(method, level, width, repeat):
        best = best_fresh_run(Path(__file__), ["--worker", method, str(level), repr(width)],
                              repeat)
        row = {"case": SCENE if width == args.width else f"{SCENE}-W{width:g}",
               "method": method, "level": level, "width": width, **best,
               **{f"{m}_error": abs(best[m] / refs[m] - 1.0) for m in refs}}
        rows.append(row)
        print({k: row[k] for k in ("case", "method", "level", "dofs", "runs_s", "load_avgs",
                                   "peak_hoop_error", "half_angle_error",
                                   "peak_pressure_error")}, flush=True)
        write_csv(csv_path, FIELDS, rows)
        return row

    for method, levels in zip(METHODS, (args.hybrid_levels, args.p1_levels, args.p2_levels)):
        for level in levels:
            run(method, level, args.width, args.repeat if method == "hybrid-ps4"
                else args.fenics_repeat)
    run("hybrid-ps4", max(args.hybrid_levels), args.check_width, 1)
    summarize(rows, args.out, args.width)


def summarize(rows: list[dict], out: Path, width: float) -> None:
    """Print the plate-size check and the time ratios at equal error; write the PNG."""
    main_rows = [r for r in rows if r["case"] == SCENE]
    for check in (r for r in rows if r["case"] != SCENE):
        fine = next(r for r in main_rows if r["method"] == check["method"]
                    and r["level"] == check["level"])
        for m in ("peak_hoop", "half_angle", "peak_pressure"):
            plotted = min(r[f"{m}_error"] for r in main_rows)
            print(f"{m}: W = {width:g} R -> {check['width']:g} R changes hybrid level "
                  f"{fine['level']} by {abs(check[m] / fine[m] - 1.0):.2e} (smallest error "
                  f"{plotted:.2e})")
    print_ratios(rows, SCENE, [f"{m}_error" for m in METRICS])
    plot_panels(rows, [(SCENE, f"{m}_error", f"frictionless rigid pin, {width:g} R plate:"
                        f"\n{t} vs closed form") for m, t in METRICS.items()],
                out / "pin_closed_form_error_vs_time.png", styles=STYLES)
    print(f"wrote {out / 'pin_closed_form_error_vs_time.png'}")


if __name__ == "__main__":
    main()
