"""Bearing-bypass study of the pin-loaded hole: the contact arc and the peak hoop stress of a
T300/5208 quasi-isotropic laminate against the bypass/bearing ratio, exact contact next to the
classical superposition, and the interference fit's hoop stress at 90 deg against the bearing load.

    python -m studies.bearing_bypass --out DIR        # ~1 min

The joint is the bearing study's default (:func:`studies.bearing.joint_case`: W/D = 4, e/D = 3,
the reacted edge 12 R behind the hole, rollers, neat fit, mu = 0.2) with the T300/5208
[0/45/-45/90]s laminate (``hybrid.PLY_DATA``, MPa) and a steel pin (E = 200 GPa, nu = 0.3) on
the default pin mesh, bearing stress P / (2 R) = :data:`BEARING` MPa; a bypass stress S_bp
along x (tension > 0) on the free edge, applied with the bearing load (a fixed ratio
S_bp / S_b, :data:`RATIOS`).

* exact: one solve with both loads;
* superposition (the classical approach, e.g. BJSFM): the bearing-only hole-edge stresses plus
  S_bp times the open hole's per unit bypass, both solved on the same plate mesh (the open hole:
  the pin scene with bypass only and a :data:`OPEN_CLEARANCE` R clearance, so the unloaded pin
  never touches the hole); its contact arc is the bearing-only arc.

The contact half-angle reported is the bearing arc's (:func:`bearing_half_angle`: the closed run
of pairs through theta = 0); at neat fit a compressive bypass also closes the hole's far side
onto the pin (``back_contact``: the half-width of that arc round 180 deg, 0 if open).

Interference: delta = :data:`INTERFERENCES` R, frictionless, the hoop stress at 90 deg against
the bearing stress on an :data:`LARGE` R square plate (the infinite plate of
:mod:`hybrid.theory.interference`: sigma_tt(90) = p0 up to separation at S_b = pi p0 / 2) and
on the default joint.

Writes ``bearing_bypass.png`` / ``.csv``, ``interference_hoop.png`` / ``.csv`` and
``bearing_bypass.md`` (the tables).
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

import hybrid
from hybrid import Laminate, LoadStep, Material, PairState, PinCase, PinMeshSpec
from hybrid.output import write_atomic, write_figure
from hybrid.theory import fit_pressure, separation_load
from studies.bearing import MU, QI_LAYUP, _csv, _fmt, joint_case, measure

__all__ = ["QI", "STEEL", "BEARING", "RATIOS", "OPEN_CLEARANCE", "INTERFERENCES", "LARGE",
           "LEVEL", "bearing_half_angle", "back_contact", "joint", "bypass_study",
           "interference_study", "table", "plot", "main"]

QI = Laminate(hybrid.PLY_DATA["T300/5208"], QI_LAYUP)
STEEL = Material.isotropic(200e3, 0.3, "stress")
#: bearing stress P / (2 R), MPa (about half the bearing strength of a carbon/epoxy QI laminate)
BEARING = 300.0
#: bypass / bearing stress ratios
RATIOS = tuple(np.round(np.linspace(-1.0, 1.0, 9), 12))
#: the open hole's pin clearance, / R: far beyond the hole's change of shape under the bypass
OPEN_CLEARANCE = 0.1
#: interferences delta / R of the interference-fit panel
INTERFERENCES = (0.002, 0.005, 0.01)
#: the size (W = 2 e = L, / R) of the plate standing in for the infinite one
LARGE = 80.0
#: the default pin mesh
LEVEL = PinMeshSpec().level
#: bearing stresses (MPa) of the interference panel
INTERFERENCE_BEARINGS = tuple(np.linspace(60.0, 900.0, 15))


def bearing_half_angle(res: hybrid.PinResult) -> float:
    """Degrees from the load axis to the end of the closed run of pairs through theta = 0 (the
    bearing arc; the larger side on a full model)."""
    th = res.tractions["theta"]
    closed = np.array([s is not PairState.OPEN for s in res.pair_states])
    above = th[~closed & (th >= 0)].min(initial=np.inf)
    below = th[~closed & (th < 0)].max(initial=-np.inf)
    run = closed & (th < above) & (th > below)
    return float(np.abs(th[run]).max(initial=0.0))


def back_contact(res: hybrid.PinResult) -> float:
    """Half-width (degrees) round theta = 180 of the closed pairs beyond the bearing arc, 0 if
    there are none."""
    th = res.tractions["theta"]
    closed = np.array([s is not PairState.OPEN for s in res.pair_states])
    beyond = closed & (np.abs(th) > bearing_half_angle(res))
    return float(180.0 - np.abs(th[beyond]).min()) if beyond.any() else 0.0


def joint(bypass: float = 0.0, **changes) -> PinCase:
    """The study's joint (module docstring) with a bypass stress ``bypass`` (MPa)."""
    return joint_case(QI, MU, 0.0, LEVEL, BEARING).with_(pin=STEEL, bypass=bypass, **changes)


def _at(res: hybrid.PinResult, deg: float) -> float:
    return float(res.hole.sigma_tt[np.isclose(res.tractions["theta"], deg, atol=1e-9)][0])


def bypass_study(ratios=RATIOS) -> list[dict]:
    """One row per ratio S_bp / S_b: the exact and the superposed half-angle, peak hoop stress
    (/ S_b) and hoop stress at 90 deg, and the superposition's error on the peak."""
    bearing = hybrid.solve_pin(joint())
    open_hole = hybrid.solve_pin(joint(BEARING, clearance=OPEN_CLEARANCE, load=(LoadStep(0.0),)))
    assert np.array_equal(bearing.pin_mesh.mesh.nodes[bearing.pin_mesh.pairs[:, 1]],
                          open_hole.pin_mesh.mesh.nodes[open_hole.pin_mesh.pairs[:, 1]])
    assert np.abs(open_hole.hole.sigma_rr).max() == 0.0   # the pin never touched the hole
    rows = []
    for r in ratios:
        res = hybrid.solve_pin(joint(r * BEARING))
        m = measure(res)
        sup = bearing.hole.sigma_tt + r * open_hole.hole.sigma_tt
        i = int(np.argmax(sup))
        rows.append({"ratio": float(r), "bypass_MPa": float(r * BEARING),
                     "half_angle": bearing_half_angle(res), "back_contact": back_contact(res),
                     "half_angle_superposed": bearing_half_angle(bearing),
                     "stt_max": m["stt_max"], "stt_theta": m["stt_theta"],
                     "stt_max_superposed": float(sup[i]),
                     "stt_theta_superposed": float(bearing.tractions["theta"][i]),
                     "stt_90": _at(res, 90.0),
                     "stt_90_superposed": _at(bearing, 90.0) + r * _at(open_hole, 90.0),
                     "superposition_error_percent": 100.0 * (sup[i] / m["stt_max"] - 1.0)})
    return rows


def interference_study(deltas=INTERFERENCES, bearings=INTERFERENCE_BEARINGS) -> list[dict]:
    """Frictionless interference fits: the hoop stress at 90 deg (MPa) against the bearing
    stress on the large plate and on the default joint, with Lame's p0 and the separation
    bearing stress pi p0 / 2 of the infinite plate."""
    plates = {"large": dict(width=LARGE, edge_distance=LARGE / 2, length=LARGE), "joint": {}}
    rows = []
    for d in deltas:
        p0 = fit_pressure(d, 1.0, QI.material, STEEL)
        for plate, geometry in plates.items():
            for s in bearings:
                res = hybrid.solve_pin(joint(mu=0.0, clearance=-d, load=hybrid.Load("force", s),
                                             **geometry))
                sep = res.separation_bearing_stress
                rows.append({"delta_over_R": d, "plate": plate, "bearing_MPa": float(s),
                             "stt_90_MPa": _at(res, 90.0) * s, "p0_MPa": p0,
                             "separation_theory_MPa": separation_load(p0, 1.0) / 2.0,
                             "separation_MPa": math.nan if sep is None else sep,
                             "fit_pressure_MPa": res.fit_pressure})
    return rows


BYPASS_COLUMNS = [("ratio", "S_bp/S_b"), ("bypass_MPa", "S_bp (MPa)"),
                  ("half_angle", "half-angle exact"), ("back_contact", "far-side arc"),
                  ("half_angle_superposed", "half-angle superposed"),
                  ("stt_max", "s_tt max exact"), ("stt_theta", "at (deg)"),
                  ("stt_max_superposed", "s_tt max superposed"),
                  ("stt_theta_superposed", "at (deg) "),
                  ("superposition_error_percent", "superposition error (%)"),
                  ("stt_90", "s_tt(90) exact"), ("stt_90_superposed", "s_tt(90) superposed")]


def _markdown(rows, columns) -> list[str]:
    return (["| " + " | ".join(h for _, h in columns) + " |", "|" + "---:|" * len(columns)]
            + ["| " + " | ".join(_fmt(r[k]) for k, _ in columns) + " |" for r in rows])


def table(bypass_rows: list[dict], interference_rows: list[dict]) -> str:
    """The Markdown tables of both studies."""
    sep = {}
    for r in interference_rows:
        if r["plate"] == "large" and not math.isnan(r["separation_MPa"]):
            sep.setdefault(r["delta_over_R"], r)
    fits = [{**r, "sep_error": 100.0 * (r["separation_MPa"] / r["separation_theory_MPa"] - 1.0),
             "p0_error": 100.0 * (r["fit_pressure_MPa"] / r["p0_MPa"] - 1.0)} for r in sep.values()]
    out = ["# Bearing-bypass study", "",
           f"T300/5208 [0/45/-45/90]s (smeared, MPa), steel pin, W/D = 4, e/D = 3, neat fit, "
           f"mu = {MU}, mesh level {LEVEL}, bearing stress S_b = P/(2R) = {BEARING:g} MPa, "
           "bypass S_bp along the load axis (tension > 0) applied with it. Half-angles in degrees "
           "from the bearing direction (the bearing arc through theta = 0); far-side arc: the "
           "half-width round 180 deg of a contact of the hole's far side on the pin (0: open); "
           "s_tt: hole-edge hoop stress / S_b (peak: the largest tensile value). Superposed: the "
           "bearing-only solve plus S_bp times the open hole's on the same mesh (its arc is the "
           "bearing-only arc); error = superposed / exact - 1 on the peak.", "",
           "## Bypass / bearing ratio (the NASA trend)", ""]
    out += _markdown(bypass_rows, BYPASS_COLUMNS)
    out += ["", f"## Interference fit: first separation, {LARGE:g} R plate, frictionless", "",
            "The bearing stress at the first opening event along the load path (the result's "
            "separation_bearing_stress) against the infinite plate's S_sep = pi p0 / 2; the FE "
            "fit pressure against Lame's p0 (solid pin, infinite plate).", ""]
    out += _markdown(fits, [("delta_over_R", "delta/R"), ("p0_MPa", "p0 Lame (MPa)"),
                            ("fit_pressure_MPa", "p0 FE (MPa)"), ("p0_error", "error (%)"),
                            ("separation_theory_MPa", "S_sep theory (MPa)"),
                            ("separation_MPa", "S_sep FE (MPa)"), ("sep_error", "error (%)")])
    out.append("")
    return "\n".join(out)


def plot(bypass_rows: list[dict], interference_rows: list[dict], out: Path) -> list[Path]:
    """The figures, their CSV files and the Markdown tables in ``out``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    paths = []
    x = [r["ratio"] for r in bypass_rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4.2))
    fig.suptitle(f"Bearing-bypass: T300/5208 [0/45/-45/90]s, steel pin, neat fit, mu = {MU}, "
                 f"W/D = 4, e/D = 3, $S_b$ = P/(2R) = {BEARING:g} MPa, mesh level {LEVEL}",
                 fontsize=10)
    for ax, (key, label) in zip(axes, (("half_angle", "contact half-angle (deg)"),
                                       ("stt_max", r"peak hoop stress $\sigma_{\theta\theta,max}/S_b$"),
                                       ("stt_90", r"hoop stress at $\theta$ = 90 deg, $/S_b$"))):
        ax.plot(x, [r[key] for r in bypass_rows], "o-", ms=4, label="exact contact (one solve)")
        ax.plot(x, [r[f"{key}_superposed"] for r in bypass_rows], "s--", ms=4,
                label="superposition: bearing only + open hole")
        ax.set_xlabel(r"bypass / bearing stress $S_{bp}/S_b$ (tension > 0)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    back = [r for r in bypass_rows if r["back_contact"] > 0]
    if back:
        axes[0].plot([r["ratio"] for r in back], [r["half_angle"] for r in back], "x", ms=9,
                     color="C3", label="the hole's far side also closes on the pin")
    axes[0].legend(fontsize=8, frameon=False)
    fig.tight_layout()
    paths.append(out / "bearing_bypass.png")
    write_figure(fig, paths[-1], dpi=110)
    plt.close(fig)
    _csv(out / "bearing_bypass.csv", bypass_rows, [k for k, _ in BYPASS_COLUMNS])
    paths.append(out / "bearing_bypass.csv")

    fig, ax = plt.subplots(figsize=(7.5, 5))
    ax.set_title(f"Interference fit: hoop stress at 90 deg, T300/5208 QI, steel pin, frictionless,"
                 f" level {LEVEL}", fontsize=9)
    for color, d in zip(("C0", "C1", "C2"), INTERFERENCES):
        for plate, style, name in (("large", "o-", f"{LARGE:g} R plate"), ("joint", "s:", "W/D = 4 joint")):
            rows = [r for r in interference_rows if r["delta_over_R"] == d and r["plate"] == plate]
            ax.plot([r["bearing_MPa"] for r in rows], [r["stt_90_MPa"] for r in rows], style,
                    color=color, ms=3.5, label=rf"FE, $\delta$ = {d:g} R, {name}")
        p0, s_sep = rows[0]["p0_MPa"], rows[0]["separation_theory_MPa"]
        ax.plot([0.0, s_sep], [p0, p0], "-", color=color, lw=5, alpha=0.3,
                label=rf"theory (infinite plate): $p_0$ = {p0:.0f} MPa up to separation "
                      rf"$S_{{sep}} = \pi p_0/2$ (|)")
        ax.plot([s_sep], [p0], "|", color=color, ms=14, mew=2)
    ax.set_xlabel(r"bearing stress $S_b$ = P/(2R) (MPa)")
    ax.set_ylabel(r"hole-edge hoop stress $\sigma_{\theta\theta}$ at $\theta$ = 90 deg (MPa)")
    ax.set_xlim(0.0, None)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, frameon=False)
    fig.tight_layout()
    paths.append(out / "interference_hoop.png")
    write_figure(fig, paths[-1], dpi=110)
    plt.close(fig)
    _csv(out / "interference_hoop.csv", interference_rows, list(interference_rows[0]))
    paths.append(out / "interference_hoop.csv")
    write_atomic(out / "bearing_bypass.md", table(bypass_rows, interference_rows))
    paths.append(out / "bearing_bypass.md")
    return paths


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m studies.bearing_bypass",
                                description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("studies_output/bearing_bypass"))
    args = p.parse_args(argv)
    for path in plot(bypass_study(), interference_study(), args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
