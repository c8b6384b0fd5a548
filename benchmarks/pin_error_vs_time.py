"""Error against run time on the pin-loaded hole: hybrid (ps4/ps5) and FEniCSx Nitsche P1/P2.

    python benchmarks/pin_error_vs_time.py [--hybrid-levels 0 1 2 3 4 5]
                                           [--p1-levels 0 1 2 3] [--p2-levels 0 1 2]
                                           [--out benchmarks/results]

The case: the shear-soft orthotropic plate of the cross-method tests
(tests/test_pin_verification.py: E_x 30, E_y 18, G 0.7, fibers along the load, plane
stress), a steel pin, mu = 0.2, clearance 2e-3 R, P / (E* clearance) = 2 for the isotropic
reference plate (a contact half-angle of ~65 deg); the PinCase defaults otherwise (W = 8 R,
e = 6 R, L = 12 R). Its peak hoop stress sits near 90 deg, on a smooth maximum (an isotropic
plate's peak sits on the kink at the contact edge, where every method converges slowly).

Errors against the Richardson extrapolation of the three finest hybrid levels (order from
them) of the peak hole-edge hoop stress sigma_tt / sigma_b and the peak contact pressure
(sigma_rr / sigma_b; FEniCSx: from its stress field at the hole facets' midpoints), and
against the finest hybrid level's contact half-angle. hybrid's half-angle is the midpoint of
its bracket (last closed pair, first open pair), FEniCSx's the angular measure of its
quadrature points in contact; a bracket halves with each level but does not converge
monotonically, so it is not extrapolated. Wall time of each solve, mesh to recovery, after a warm-up solve of each
method (imports, FEniCSx's JIT). Writes ``pin_error_vs_time.csv`` and ``.png`` and prints,
at equal stress error, the time ratio of FEniCSx P1 and P2 to hybrid. The default ladder
takes ~13 min and 7 GB (FEniCSx P1 level 3 and P2 level 2: ~300 s each).
"""
from __future__ import annotations

import argparse
import csv
import os
import time
from pathlib import Path

import numpy as np

import hybrid
from hybrid import Load, Material, PinCase
from hybrid.theory import contact_modulus

from error_vs_time import plot_panels, richardson, time_at_error

ORTHO = Material.orthotropic(30.0, 18.0, 18.0, 0.2, 0.2, 0.2, 0.7, plane="stress")
CLEARANCE = 2e-3
METRICS = {"stt_max": "peak hoop stress $\\sigma_{\\theta\\theta}/\\sigma_b$",
           "srr_min": "peak pressure $-\\sigma_{rr}/\\sigma_b$",
           "half_angle": "contact half-angle"}
SCENE = "pin"


def pin_case() -> PinCase:
    iso = Material.isotropic(10.0, 0.3, "stress")
    sigma_b = contact_modulus(iso, hybrid.scenes.pin.steel()) * CLEARANCE
    return PinCase(plate=ORTHO, clearance=CLEARANCE, mu=0.2,
                   load=Load(control="force", value=sigma_b))


def solve_pin_by(method: str, case: PinCase, level: int) -> tuple:
    """``(result, dofs, contact half-angle (deg), wall time (s))`` of ``case`` solved by
    ``method`` (``"hybrid-ps4"``, ``"fenics-p1"``, ``"fenics-p2"``) on mesh ``level``."""
    t0 = time.perf_counter()
    if method == "hybrid-ps4":
        res = hybrid.solve_pin(case.with_(mesh={"level": level}))
        dofs, half = int(res.u.size), float(np.mean(res.contact_half_angle_bounds))
    else:
        import verification
        res = verification.solve_pin(case, degree=int(method[-1]), level=level)
        dofs, half = res.stats["free_dofs"], float(res.contact_half_angle)
    return res, dofs, half, time.perf_counter() - t0


def _run(method: str, case: PinCase, level: int) -> dict:
    res, dofs, half, wall = solve_pin_by(method, case, level)
    return {"time_s": wall, "dofs": dofs, "stt_max": float(res.hole.sigma_tt.max()),
            "srr_min": float(res.hole.sigma_rr.min()), "half_angle": half}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--hybrid-levels", type=int, nargs="+", default=[0, 1, 2, 3, 4, 5])
    ap.add_argument("--p1-levels", type=int, nargs="+", default=[0, 1, 2, 3])
    ap.add_argument("--p2-levels", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--out", type=Path, default=Path(__file__).with_name("results"))
    args = ap.parse_args(argv)
    methods = {"hybrid-ps4": args.hybrid_levels, "fenics-p1": args.p1_levels,
               "fenics-p2": args.p2_levels}
    case = pin_case()
    runs = {}
    for method, levels in methods.items():
        _run(method, case, 0)                         # warm-up outside the timings
        for level in levels:
            runs[method, level] = _run(method, case, level)
            print(f"{method:10s} level {level}: {runs[method, level]['time_s']:8.2f} s "
                  f"(load average {os.getloadavg()[0]:.2f})", flush=True)
    fine = [runs["hybrid-ps4", lv] for lv in args.hybrid_levels[-3:]]
    refs = {}
    for m in ("stt_max", "srr_min"):
        ref, order = richardson([np.array([r[m]]) for r in fine])
        refs[m] = float(ref[0])
        print(f"reference {m}: {refs[m]:.6g} (observed order {order:.2f}; finest "
              f"{fine[-1][m]:.6g})")
    refs["half_angle"] = fine[-1]["half_angle"]
    rows = [{"case": SCENE, "method": method, "level": level, **r,
             **{f"{m}_error": abs(r[m] / refs[m] - 1.0) for m in METRICS}}
            for (method, level), r in runs.items()]
    args.out.mkdir(parents=True, exist_ok=True)
    keys = ["case", "method", "level", "dofs", "time_s", *METRICS, *(f"{m}_error" for m in METRICS)]
    with open(args.out / "pin_error_vs_time.csv", "w", newline="") as fh:
        wr = csv.DictWriter(fh, keys)
        wr.writeheader()
        wr.writerows(rows)
    for m in ("stt_max", "srr_min"):   # hybrid's half-angle error is not monotone: no ratio
        for slow in ("fenics-p1", "fenics-p2"):
            at = time_at_error(rows, SCENE, f"{m}_error", slow=slow)
            if at:
                target, th, tf = at
                print(f"{m}: at error {target:.3g}: hybrid {th:.3g} s, {slow} {tf:.3g} s, "
                      f"ratio {tf / th:.3g}")
    _plot(rows, args.out / "pin_error_vs_time.png")
    print(f"wrote {args.out / 'pin_error_vs_time.csv'} and {args.out / 'pin_error_vs_time.png'}")


def _plot(rows, path: Path) -> None:
    plot_panels(rows, [(SCENE, f"{m}_error", f"pin, orthotropic plate: {title}")
                       for m, title in METRICS.items()], path)


if __name__ == "__main__":
    main()
