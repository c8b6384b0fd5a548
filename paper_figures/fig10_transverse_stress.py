"""Fig. 10: transverse stress sigma_x / sigma_AV on the contact surface, with and without friction.

Blocks E_y = 6 and 18e6 psi (G = 0.7e6 psi): frictionless T1-10, T1-08 and mu = 0.5 T2-11,
T2-09. The paper: "as the friction increases on the contact surface, the magnitude of stress
sigma_x decreases, although it is compressive in the present case" (and the abstract: friction
relaxes the transverse stress). With sigma_AV < 0, a positive sigma_x / sigma_AV is
compressive.

Data (``compute``): the nodal x/w and sigma_x/sigma_AV per case (edge node flagged), and per
material: sigma_x/sigma_AV at x/w = 0 and 0.5 (linear interpolation between nodes) with and
without friction, their ratio (frictional / frictionless), and the mean |sigma_x|/|sigma_AV|
over the nodes x/w <= 0.9 of both.
"""
from __future__ import annotations

import numpy as np

from . import style
from .common import entry_point, interior, interp_at, surface_csv, surface_data

PAIRS = [("T1-10", "T2-11"), ("T1-08", "T2-09")]  # (frictionless, mu = 0.5): E_y = 6, 18
STEM = "fig10_transverse_stress"


def _metrics(curves: dict) -> dict:
    out = {}
    for a, b in PAIRS:
        if a not in curves or b not in curves:
            continue
        ca, cb = curves[a], curves[b]
        ma, mb = ca["x"] <= 0.9, cb["x"] <= 0.9
        r = {"at_0": (float(ca["sigma_x"][0]), float(cb["sigma_x"][0])),
             "at_0.5": (interp_at(ca["x"], ca["sigma_x"], 0.5), interp_at(cb["x"], cb["sigma_x"], 0.5)),
             "mean_abs_x_le_0.9": (float(np.mean(np.abs(ca["sigma_x"][ma]))),
                                   float(np.mean(np.abs(cb["sigma_x"][mb]))))}
        for k in list(r):
            f0, f1 = r[k]
            r[k + "_ratio"] = f1 / f0 if f0 != 0 else float("nan")
        out[f"{a}/{b}"] = r
    return out


def compute(cache) -> dict:
    ids = [c for p in PAIRS for c in p]
    data = surface_data(cache, ids, ("sigma_x",))
    data["pairs"] = [list(p) for p in PAIRS]
    data["metrics"] = _metrics(data["hybrid"])
    data["verification_metrics"] = _metrics(data["verification"])
    return data


def plot(data: dict, outdir) -> list:
    fig, ax = style.new_figure(width=6.8, height=4.6)
    for i, (a, b) in enumerate(data["pairs"]):
        for cid, dashed in ((a, False), (b, True)):
            d = data["hybrid"][cid]
            m = interior(d["x"])
            ax.plot(d["x"][m], d["sigma_x"][m], **style.hybrid_style(i, dashed, "^" if dashed else "o"),
                    label=style.case_label(cid))
            v = data["verification"].get(cid)
            if v is not None:
                mv = interior(v["x"])
                ax.plot(v["x"][mv], v["sigma_x"][mv], **style.verif_style(i, "D" if dashed else "s"),
                        clip_on=False)
    ax.axhline(0.0, color="0.2", lw=0.8)
    ax.set_xlim(0, 1.0)
    ax.set_ylim(-0.5, 6.0)
    ax.text(0.02, 0.56, r"$\sigma_x/\sigma_{AV} > 0$: compressive $\sigma_x$", transform=ax.transAxes,
            fontsize=8, color="0.35")
    style.finish(ax, style.X_W, style.SIG_X,
                 title="Fig. 10  Transverse stress on the contact surface (lines: hybrid FE)",
                 legend=False)
    style.legend(ax, verification=bool(data["verification"]), loc="upper left")
    return style.save(fig, outdir, STEM, csv_data=surface_csv(data, ["sigma_x"]))


main = entry_point(__name__)


if __name__ == "__main__":
    main()
