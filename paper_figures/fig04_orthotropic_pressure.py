"""Fig. 4: sigma_y / sigma_AV on the contact surface, orthotropic blocks, with and without friction.

Blocks G = 0.7e6 psi, E_y = 18, 12, 6, 1.68e6 psi: frictionless T1-08, T1-09, T1-10, T1-12
and frictional (mu = 0.5) T2-09, T2-10, T2-11, T2-12. The paper states that the pressure is
nearly independent of friction for a given material and that "the relative magnitudes of the
pressure distribution are reversed at the local point x/w = 0.78".

Data (``compute``):

* ``hybrid`` / ``verification``: nodal x/w and sigma_y/sigma_AV per case (edge node flagged);
* ``crossings``: for each friction condition and each pair of materials, the points
  0 < x/w < 1 where the two curves cross (linear interpolation between the contact nodes;
  the edge node is excluded); ``reversal``: their summary -- ``all`` crossing points, their
  ``mean``, ``min``, ``max``, and ``extreme`` (the crossing of the stiffest and softest
  blocks, E_y = 18 vs 1.68);
* ``friction_delta``: per material, max |sigma_y(mu = 0.5) - sigma_y(mu = 0)| / sigma_AV over
  the nodes x/w <= 0.9 (both solves share the surface grid).
"""
from __future__ import annotations

from itertools import combinations

import numpy as np

from . import style
from .common import crossings, entry_point, interior, surface_csv, surface_data

FRICTIONLESS = ["T1-08", "T1-09", "T1-10", "T1-12"]
FRICTIONAL = ["T2-09", "T2-10", "T2-11", "T2-12"]
PAPER_REVERSAL = 0.78
STEM = "fig04_orthotropic_pressure"


def _crossings(curves: dict, ids: list) -> dict:
    out = {}
    for a, b in combinations(ids, 2):
        ca, cb = curves[a], curves[b]
        ma, mb = interior(ca["x"]), interior(cb["x"])
        xa, xb = ca["x"][ma], cb["x"][mb]
        if len(xa) == len(xb) and np.allclose(xa, xb):
            x, ya, yb = xa, ca["sigma_y"][ma], cb["sigma_y"][mb]
        else:  # different grids (never for hybrid): compare on the union of nodes
            x = np.union1d(xa, xb)
            ya, yb = np.interp(x, xa, ca["sigma_y"][ma]), np.interp(x, xb, cb["sigma_y"][mb])
        out[f"{a}/{b}"] = [c for c in crossings(x, ya, yb) if 0.0 < c < 1.0]
    return out


def _summary(cr: dict, ids: list) -> dict:
    pts = [c for v in cr.values() for c in v]
    extreme = cr.get(f"{ids[0]}/{ids[-1]}", [])
    return {"all": pts, "n_pairs": len(cr), "n_pairs_crossing": sum(1 for v in cr.values() if v),
            "mean": float(np.mean(pts)) if pts else float("nan"),
            "min": float(np.min(pts)) if pts else float("nan"),
            "max": float(np.max(pts)) if pts else float("nan"),
            "extreme": extreme[0] if extreme else float("nan")}


def compute(cache) -> dict:
    data = surface_data(cache, FRICTIONLESS + FRICTIONAL, ("sigma_y",))
    data["crossings"], data["reversal"] = {}, {}
    data["verification_crossings"], data["verification_reversal"] = {}, {}
    for label, ids in (("frictionless", FRICTIONLESS), ("mu=0.5", FRICTIONAL)):
        cr = _crossings(data["hybrid"], ids)
        data["crossings"][label] = cr
        data["reversal"][label] = _summary(cr, ids)
        if all(c in data["verification"] for c in ids):
            vc = _crossings(data["verification"], ids)
            data["verification_crossings"][label] = vc
            data["verification_reversal"][label] = _summary(vc, ids)
    delta, vdelta = {}, {}
    for a, b in zip(FRICTIONLESS, FRICTIONAL):
        ha, hb = data["hybrid"][a], data["hybrid"][b]
        m = ha["x"] <= 0.9
        assert np.allclose(ha["x"], hb["x"]), "frictionless and frictional grids differ"
        delta[a + "/" + b] = float(np.max(np.abs(ha["sigma_y"][m] - hb["sigma_y"][m])))
        if a in data["verification"] and b in data["verification"]:
            va, vb = data["verification"][a], data["verification"][b]
            mv = va["x"] <= 0.9
            vdelta[a + "/" + b] = float(np.max(np.abs(va["sigma_y"][mv] - vb["sigma_y"][mv])))
    data["friction_delta"] = delta
    data["verification_friction_delta"] = vdelta
    return data


def _draw(ax, data, xlim, ylim, markers=True):
    for i, (a, b) in enumerate(zip(FRICTIONLESS, FRICTIONAL)):
        for cid, dashed in ((a, False), (b, True)):
            d = data["hybrid"][cid]
            m = interior(d["x"]) & (d["x"] >= xlim[0] - 0.05) & (d["x"] <= xlim[1] + 0.05)
            st = style.hybrid_style(i, dashed=dashed, marker="o" if not dashed else "^")
            if not markers:
                st["marker"] = "none"
            ax.plot(d["x"][m], d["sigma_y"][m], **st)
            v = data["verification"].get(cid)
            if v is not None:
                mv = interior(v["x"]) & (v["x"] >= xlim[0]) & (v["x"] <= xlim[1])
                ax.plot(v["x"][mv], v["sigma_y"][mv], **style.verif_style(i, "s" if not dashed else "D"),
                        clip_on=False)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)


def _diff_panel(az, data, xlim):
    """sigma_y of each block minus that of the stiffest block (E_y = 18), same friction: the
    reversal of the curves is where these differences change sign."""
    for label, ids, dashed in (("frictionless", FRICTIONLESS, False), ("mu=0.5", FRICTIONAL, True)):
        ref = data["hybrid"][ids[0]]
        m = interior(ref["x"]) & (ref["x"] >= xlim[0] - 0.02) & (ref["x"] <= xlim[1] + 0.02)
        for i, cid in enumerate(ids[1:], 1):
            d = data["hybrid"][cid]
            az.plot(d["x"][m], d["sigma_y"][m] - ref["sigma_y"][m],
                    **style.hybrid_style(i, dashed=dashed, marker="^" if dashed else "o"))
        vref = data["verification"].get(ids[0])
        if vref is not None:
            mv = interior(vref["x"]) & (vref["x"] >= xlim[0]) & (vref["x"] <= xlim[1])
            for i, cid in enumerate(ids[1:], 1):
                v = data["verification"].get(cid)
                if v is not None and np.allclose(v["x"], vref["x"]):
                    az.plot(v["x"][mv], v["sigma_y"][mv] - vref["sigma_y"][mv],
                            **style.verif_style(i, "D" if dashed else "s"))
    az.axhline(0.0, color="0.2", lw=0.8)
    az.axvline(PAPER_REVERSAL, color="0.3", lw=0.9, ls=":")
    az.set_xlim(*xlim)
    az.set_ylim(-0.08, 0.16)
    lo, hi = az.get_ylim()
    az.text(PAPER_REVERSAL + 0.004, lo + 0.03 * (hi - lo), "paper: reversal at 0.78", fontsize=8,
            color="0.3", ha="left", va="bottom")
    rev = data["reversal"]
    f0, f1 = rev["frictionless"], rev["mu=0.5"]
    az.text(0.02, 0.97, "crossings of all 6 pairs of curves (hybrid):\n"
            f"  frictionless  x/w = {f0['min']:.3f} ... {f0['max']:.3f}\n"
            f"  $\\mu$ = 0.5        x/w = {f1['min']:.3f} ... {f1['max']:.3f}",
            transform=az.transAxes, fontsize=8, va="top")


def plot(data: dict, outdir) -> list:
    from matplotlib.lines import Line2D

    fig, (ax, az) = style.new_figure(ncols=2, width=11.0, height=4.6)
    _draw(ax, data, (0.0, 1.0), (0.0, 4.0))
    _diff_panel(az, data, (0.5, 0.95))
    handles = [Line2D([], [], **style.hybrid_style(i), label=style.material_label(a))
               for i, a in enumerate(FRICTIONLESS)]
    handles += [Line2D([], [], color="0.3", ls="-", marker="o", label="frictionless (Table 1)"),
                Line2D([], [], color="0.3", ls="--", marker="^", label=r"$\mu$ = 0.5 (Table 2)")]
    if data["verification"]:
        handles.append(Line2D([], [], **style.verif_style(6), label=style.VERIF_NAME + " (open)"))
    style.finish(ax, style.X_W, style.SIG_Y, title="(a) contact pressure", legend=False)
    ax.legend(handles=handles, title=style.MODULI_NOTE + "; lines: hybrid FE", loc="upper left")
    style.finish(az, style.X_W, r"$\sigma_y/\sigma_{AV}\;-\;(\sigma_y/\sigma_{AV})_{E_y = 18}$",
                 title=r"(b) difference to the stiffest block ($E_y$ = 18), same $\mu$", legend=False)
    fig.suptitle("Fig. 4  Contact pressure, orthotropic blocks, frictionless and frictional", fontsize=11)
    return style.save(fig, outdir, STEM, csv_data=surface_csv(data, ["sigma_y"]))


main = entry_point(__name__)


if __name__ == "__main__":
    main()
