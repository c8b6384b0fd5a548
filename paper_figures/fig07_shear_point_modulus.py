"""Fig. 7: tau_xy / sigma_AV at x/w = 1.0, y/w = -3/64 versus the modulus ratio E_y^B / E^A.

The paper prints the point as y/w = -0.04687, 3/64 = 0.046875 cut to five decimals; we use 3/64
(:data:`hybrid.paper.cases.FIG7_POINT`), and the axis label says so.

E^A = 30e6 psi is the steel punch, E_y^B the block's modulus in the indentation direction,
so E_y^B / E^A = E_y / 30 (the paper's k for the isotropic rows). Four series, as in the
paper's "frictionless and frictional contact" (moduli in 10^6 psi):

* isotropic, frictionless: T1-01 .. T1-05 (E = 90, 30, 18, 12, 6);
* isotropic, mu = 0.5: T2-01 .. T2-05;
* orthotropic G = 0.7, frictionless: T1-06 .. T1-10, T1-12 (E_y = 90, 30, 18, 12, 6, 1.68);
* orthotropic G = 0.7, mu = 0.5: T2-09 .. T2-12 (E_y = 18, 12, 6, 1.68).

The point is the mid-depth of a cell layer of the hybrid mesh (and, apparently, of the
paper's), on the cell edge x = w: the value is the mean of the two cells on either side.
tau_xy / sigma_AV < 0 at this point (the +x punch edge of the half model); the plot shows
|tau_xy| / sigma_AV and the CSV the signed value.

Data (``compute``): per series the ids, ``ratio`` (E_y/30) and ``tau`` (signed), the
verification value where it exists, and ``monotone``: whether |tau| decreases as E_y grows
within each series.
"""
from __future__ import annotations

import numpy as np

from . import style
from .common import E_PUNCH, FIG7_POINT, entry_point, fig7_point_label, paper_case, row

SERIES = {
    "isotropic, frictionless": ["T1-01", "T1-02", "T1-03", "T1-04", "T1-05"],
    "isotropic, mu = 0.5": ["T2-01", "T2-02", "T2-03", "T2-04", "T2-05"],
    "orthotropic G = 0.7, frictionless": ["T1-06", "T1-07", "T1-08", "T1-09", "T1-10", "T1-12"],
    "orthotropic G = 0.7, mu = 0.5": ["T2-09", "T2-10", "T2-11", "T2-12"],
}
LABELS = {
    "isotropic, frictionless": "isotropic, frictionless",
    "isotropic, mu = 0.5": r"isotropic, $\mu$ = 0.5",
    "orthotropic G = 0.7, frictionless": r"orthotropic $G$ = 0.7, frictionless",
    "orthotropic G = 0.7, mu = 0.5": r"orthotropic $G$ = 0.7, $\mu$ = 0.5",
}
STEM = "fig07_shear_point_modulus"


def point_values(cache, ids) -> tuple[dict, dict]:
    """(hybrid, verification) tau_xy / sigma_AV at the Fig. 7 point for table cases ``ids``;
    the verification dict only holds the cases already solved by another figure (no solves)."""
    p = np.array([FIG7_POINT])
    h, v = {}, {}
    for cid in ids:
        case = paper_case(cid)
        h[cid] = float(cache.stress_ratio(case, p)[0, 2])
        if cache.verification(case, solve=False) is not None:
            vv = cache.stress_ratio(case, p, "verification")
            if vv is not None and np.isfinite(vv[0, 2]):
                v[cid] = float(vv[0, 2])
    return h, v


def compute(cache) -> dict:
    ids = [c for s in SERIES.values() for c in s]
    h, v = point_values(cache, ids)
    data = {"series": {k: list(s) for k, s in SERIES.items()}, "point": FIG7_POINT,
            "ratio": {c: row(c).Ey / E_PUNCH for c in ids}, "tau": h, "verification": v,
            "verification_status": cache.verification_status()}
    mono = {}
    for k, s in SERIES.items():
        by_e = sorted(s, key=lambda c: row(c).Ey)
        mags = [abs(h[c]) for c in by_e]
        mono[k] = all(a > b for a, b in zip(mags, mags[1:]))
    data["monotone"] = mono
    return data


def plot(data: dict, outdir) -> list:
    fig, ax = style.new_figure(width=6.6, height=4.6)
    marks = {"isotropic, frictionless": ("o", False), "isotropic, mu = 0.5": ("o", True),
             "orthotropic G = 0.7, frictionless": ("s", False),
             "orthotropic G = 0.7, mu = 0.5": ("s", True)}
    rows = []
    for i, (k, ids) in enumerate(data["series"].items()):
        mk, dashed = marks[k]
        ci = 0 if k.startswith("iso") else 1
        st = style.hybrid_style(ci, dashed=dashed, marker=mk)
        st["markersize"] = 5.0
        if dashed:
            st["markerfacecolor"] = "white"
        ids = sorted(ids, key=lambda c: data["ratio"][c])
        x = [data["ratio"][c] for c in ids]
        ax.plot(x, [abs(data["tau"][c]) for c in ids], **st, label=LABELS[k])
        for c in ids:
            rows.append([c, style.plain_label(c), k, "hybrid", data["ratio"][c], data["tau"][c]])
            if c in data["verification"]:
                rows.append([c, style.plain_label(c), k, "verification", data["ratio"][c],
                             data["verification"][c]])
        vx = [data["ratio"][c] for c in ids if c in data["verification"]]
        if vx:
            ax.plot(vx, [abs(data["verification"][c]) for c in ids if c in data["verification"]],
                    **style.verif_style(ci, "x" if dashed else "+"), label=None)
    ax.set_xscale("log")
    ax.set_xticks([0.056, 0.1, 0.2, 0.4, 0.6, 1, 2, 3])
    ax.set_xticklabels(["0.056", "0.1", "0.2", "0.4", "0.6", "1", "2", "3"])
    ax.set_ylim(bottom=0)
    style.finish(ax, r"$E_y^B\,/\,E^A$  (block modulus in the indentation direction / punch modulus)",
                 r"$|\tau_{xy}|\,/\,\sigma_{AV}$ at " + fig7_point_label(wrap=True),
                 title="Fig. 7  Shear below the punch edge vs. modulus ratio (hybrid FE)",
                 legend=False)
    leg = style.legend(ax, r"$E^A$ = 30 (steel); " + style.MODULI_NOTE, loc="upper right")
    if data["verification"]:
        ax.text(0.99, 0.02, f"+, x: {style.VERIF_NAME} (cases solved for Figs. 3-6)",
                transform=ax.transAxes, ha="right", fontsize=7.5, color="0.35")
    del leg
    return style.save(fig, outdir, STEM, csv_data=(
        ["case_id", "label", "series", "source", "Ey_over_EA", "tau_xy_over_sigma_av"], rows))


main = entry_point(__name__)


if __name__ == "__main__":
    main()
