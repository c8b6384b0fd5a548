"""The claims table: every quantitative statement of the paper's Results and Discussion (and the
summary), our number (hybrid, and the FEniCSx verification where available), and a verdict.

Each verdict is computed from the numbers with the criterion printed in the table:

* **holds** -- our number satisfies the paper's statement within the stated tolerance;
* **partly holds** -- the qualitative statement holds, a number attached to it does not
  (or only part of the evidence agrees);
* **differs** -- our number contradicts the statement; the note gives by how much and the
  likely cause.

Tolerances (and why):

* ``NEAR_INDEPENDENT = 0.05``: "nearly independent" -- |delta sigma_y / sigma_AV| <= 0.05
  (5 % of the mean pressure);
* ``REVERSAL_TOL = 0.03``: the reversal point within +-0.03 of x/w = 0.78 (half a cell of
  our surface grid there, 0.0625; the paper's own grid is unknown);
* ``AGREEMENT = 0.05``: agreement of two pressure curves, max |delta| over x/w <= 0.9;
* ``LINEAR_R2 = 0.9``: a relation is called "linear" if a least-squares line has R^2 >= 0.9;
* ``FRICTION_EFFECT = 0.10``: "will not affect" tau_xy if friction changes |tau_xy| at the
  Fig. 7 point by less than 10 %.
"""
from __future__ import annotations

import math

import numpy as np

from hybrid import STEEL
from hybrid.theory import edge_exponent

from .common import (FIG7_POINT, crossings, entry_point, interior, interp_at, loglog_slope,
                     paper_case, row)

NEAR_INDEPENDENT = 0.05
REVERSAL_TOL = 0.03
AGREEMENT = 0.05
LINEAR_R2 = 0.9
#: The log-log fit over 3-30 edge cells (hybrid.theory.EDGE_WINDOW) on the default mesh
#: (level 1) is 0.0006 (T1-01) to 0.024 (T1-13) below the theory's exponent, less on finer
#: meshes (tests/test_theory.py has the ladder); 0.05 calls a slope that misses the theory by
#: twice the largest such gap a mismatch.
EXPONENT_TOL = 0.05
FRICTION_EFFECT = 0.10

#: Same material, several friction coefficients (frictionless first), for the summary's claim.
MU_SERIES = {"isotropic E=30": ["T1-02", "T2-07", "T2-06", "T2-02"],
             "isotropic E=18": ["T1-03", "T2-08", "T2-03"],
             "orthotropic Ey=18 G=0.7": ["T1-08", "T2-15", "T2-09"]}
ISO_PAIRS = [("T1-01", "T2-01"), ("T1-02", "T2-02"), ("T1-03", "T2-03"), ("T1-04", "T2-04"),
             ("T1-05", "T2-05")]
#: Figures whose data the claims read.
NEEDS = ["fig03", "fig04", "fig05", "fig06", "fig07", "fig08", "fig10", "table2"]


def _f(v, d=3) -> str:
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "n/a"
    return f"{v:.{d}f}"


def _figdata(cache, figdata: dict | None) -> dict:
    from . import MODULES
    figdata = dict(figdata or {})
    for name in NEEDS:
        if name not in figdata:
            figdata[name] = MODULES[name].compute(cache)
    return figdata


def _row(cid, claim, paper, hybrid_txt, verif_txt, verdict, note, criterion, numbers=None) -> dict:
    return {"id": cid, "claim": claim, "paper": paper, "hybrid": hybrid_txt,
            "verification": verif_txt, "verdict": verdict, "note": note, "criterion": criterion,
            "numbers": numbers or {}}


def _max_delta(cache, a: str, b: str, xmax: float = 0.9) -> float:
    ea, eb = cache.hybrid(paper_case(a)), cache.hybrid(paper_case(b))
    m = ea.surface["x"] <= xmax
    return float(np.max(np.abs(ea.surface["sigma_y"][m] - eb.surface["sigma_y"][m])))


def crossings_at_level(cache, ids, level: int = 1, **changes) -> list:
    """Crossing points of the frictionless pressure curves of ``ids`` for a variant of the
    cases (mesh ``level`` and any further :meth:`PunchCase.with_` changes)."""
    cur = {}
    for cid in ids:
        e = cache.hybrid(paper_case(cid, mesh={"level": level}, **changes))
        m = interior(e.surface["x"])
        cur[cid] = (e.surface["x"][m], e.surface["sigma_y"][m])
    pts = []
    for i, a in enumerate(ids):
        for b in ids[i + 1:]:
            pts += [c for c in crossings(cur[a][0], cur[a][1], cur[b][1]) if 0 < c < 1]
    return pts


def _curve_gap_near(curves: dict, ids, x0: float, half: float) -> float:
    """Largest |difference| of the sigma_y curves of ``ids`` (same surface grid) for
    |x/w - x0| <= half: how close the curves run where they cross."""
    x = curves[ids[0]]["x"]
    near = np.abs(x - x0) <= half
    ys = np.array([curves[c]["sigma_y"][near] for c in ids])
    return float((ys.max(0) - ys.min(0)).max())


def _spacing_ratio_near(fig4: dict, x0: float) -> float:
    """Surface node spacing of the verification over hybrid's near x/w = x0 (first case)."""
    def spacing(d):
        x = np.sort(d["x"])
        return float(np.diff(x)[np.searchsorted(x, x0) - 1])
    cid = next(iter(fig4["verification"]), None)
    return spacing(fig4["verification"][cid]) / spacing(fig4["hybrid"][cid]) if cid else math.nan


def _claim_c1(cache, fd: dict) -> dict:
    """C1 -- Fig. 3: agreement with the analytical solution (isotropic, frictionless)"""
    f3 = fd["fig03"]
    c_k1, c_k3 = f3["centre"]["T1-02"], f3["centre"]["T1-01"]
    rms = f3["rms_vs_rigid_x_le_0.9"]
    vdiff = f3["max_diff_vs_verification_x_le_0.9"]
    soft = cache.hybrid(paper_case("T1-05")).surface["sigma_y"][0]
    vtxt = (f"max delta(hybrid - FEniCSx), x/w<=0.9: k=1 {_f(vdiff.get('T1-02'))}, "
            f"k=3 {_f(vdiff.get('T1-01'))}") if vdiff else "n/a"
    ok_v = bool(vdiff) and max(vdiff.values()) <= AGREEMENT
    return _row(
        "C1", "Fig. 3: good agreement with the analytical solution (isotropic, frictionless)",
        "agreement (curve only)",
        f"centre sigma_y/sigma_AV: k=1 {_f(c_k1)}, k=3 {_f(c_k3)} vs rigid punch 2/pi = "
        f"{_f(2 / math.pi)}; RMS vs rigid-punch curve (x/w<=0.9): k=1 {_f(rms['T1-02'])}, "
        f"k=3 {_f(rms['T1-01'])}",
        vtxt, "differs" if max(rms.values()) > AGREEMENT else "holds",
        "Differs from the rigid-punch formula (the paper does not say which analytical solution "
        "it used; Okubo's elastic-punch solution is not reproduced here). The paper's punch is elastic (steel, as "
        f"stiff as the k=1 block), so the pressure is flatter in the middle ({c_k1:.2f} vs "
        f"{2 / math.pi:.2f} at the centre). The curve tends to the rigid one as the block softens (k=0.2, T1-05: centre "
        f"{_f(soft)}). Against an independent FE solution of the same elastic problem "
        + ("hybrid agrees within the tolerance." if ok_v else
           ("hybrid does not agree within the tolerance." if vdiff else "no check was available.")),
        f"agreement = RMS (vs the formula) / max |delta| (vs FEniCSx) <= {AGREEMENT} over x/w <= 0.9",
        {"centre": f3["centre"], "rms": rms, "verification_max_diff": vdiff})


def _claim_c2(cache, fd: dict) -> dict:
    """C2 -- singular point at the punch edge"""
    slopes = dict(fd["fig03"]["edge_slope"])
    for cid in ("T1-05", "T1-08", "T1-12"):
        e = cache.hybrid(paper_case(cid))
        slopes[cid] = loglog_slope(e.surface["x"], e.surface["sigma_y"])[0]
    theory = {cid: -edge_exponent(STEEL, paper_case(cid).block) for cid in slopes}
    grows = all(s < -0.05 for s in slopes.values())
    matches = all(abs(slopes[c] - t) <= EXPONENT_TOL for c, t in theory.items())
    worst = max(theory, key=lambda c: abs(slopes[c] - theory[c]))
    return _row(
        "C2", "A singular stress point near the edge of the punch",
        "singular (rigid flat punch: sigma_y ~ (1 - x/w)^-0.5)",
        "log-log slope of sigma_y vs (1-x/w) over 3-30 edge cells: "
        + ", ".join(f"{c} {_f(s, 3)}" for c, s in slopes.items())
        + "; eigen-analysis of a 90-degree elastic wedge on a half-plane (Williams for the "
        "isotropic, Stroh for the orthotropic blocks): "
        + ", ".join(f"{c} {_f(t, 3)}" for c, t in theory.items()),
        "n/a (its level-0 mesh has too few nodes near the edge for a slope)",
        "holds" if grows and matches else "differs",
        "sigma_y grows as a power of the distance to the edge, weaker than the rigid punch's "
        "-0.5: the square corner of an elastic punch has a weaker singularity, the stronger the "
        "softer the block in the loading direction and in shear. Hybrid reproduces the theory "
        f"for isotropic and orthotropic blocks (largest gap {worst}: {_f(slopes[worst], 3)} vs "
        f"{_f(theory[worst], 3)}).",
        f"slope < -0.05 for every case; every slope within {EXPONENT_TOL} of the theory",
        {"slopes": slopes, "theory": theory})


def _claim_c3(cache, fd: dict) -> dict:
    """C3 -- Fig. 4: pressure nearly independent of friction"""
    f4 = fd["fig04"]
    dortho = f4["friction_delta"]
    diso = {f"{a}/{b}": _max_delta(cache, a, b) for a, b in ISO_PAIRS}
    iso_worst = max(diso, key=diso.get)
    _a, _b = iso_worst.split("/")
    _ea, _eb = cache.hybrid(paper_case(_a)), cache.hybrid(paper_case(_b))
    iso_rel = float((_ea.surface["sigma_y"][0] - _eb.surface["sigma_y"][0]) / _ea.surface["sigma_y"][0])
    vd = f4["verification_friction_delta"]
    coarser = _spacing_ratio_near(f4, 0.9)
    return _row(
        "C3", "Fig. 4: pressure distribution nearly independent of friction (same material)",
        "nearly independent",
        "max |delta sigma_y/sigma_AV| (mu=0 vs 0.5), x/w<=0.9: orthotropic "
        + ", ".join(f"{k} {_f(v)}" for k, v in dortho.items()) + "; isotropic "
        + ", ".join(f"{k} {_f(v)}" for k, v in diso.items()),
        (", ".join(f"{k} {_f(v)}" for k, v in vd.items()) if vd else "n/a"),
        "holds" if max(dortho.values()) <= NEAR_INDEPENDENT else "differs",
        f"Fig. 4's materials: largest change {max(dortho.values()):.3f} of sigma_AV (friction lowers "
        "the pressure slightly in the middle and raises it toward the edge). The isotropic pairs "
        f"(not in Fig. 4) change more, up to {max(diso.values()):.3f} ({iso_worst}: friction lowers "
        f"the central pressure by {iso_rel:.0%})"
        + (" - beyond the tolerance, so the statement is not general." if max(diso.values()) >
           NEAR_INDEPENDENT else ".") + " "
        + (f"The FEniCSx level-0 solutions differ more ({max(vd.values()):.3f}); its surface grid is "
           f"{coarser:.1f}x coarser near x/w = 0.9, where the largest differences sit." if vd and
           max(vd.values()) > NEAR_INDEPENDENT else ""),
        f"max |delta| <= {NEAR_INDEPENDENT} for Fig. 4's pairs", {"orthotropic": dortho, "isotropic": diso,
                                               "verification": vd})


def _claim_c4(cache, fd: dict) -> dict:
    """C4 -- Fig. 4: reversal at x/w = 0.78"""
    f4 = fd["fig04"]
    rev = f4["reversal"]
    ids4 = ["T1-08", "T1-09", "T1-10", "T1-12"]
    lvl2 = crossings_at_level(cache, ids4, 2)
    sens = {"mesh level 0 (~paper's size)": crossings_at_level(cache, ids4, 0),
            "block 4w x 4w": crossings_at_level(cache, ids4, 1, geometry={"block_width": 4.0,
                                                                           "block_depth": 4.0}),
            "punch height 0.5w": crossings_at_level(cache, ids4, 1, geometry={"punch_height": 0.5})}
    r0, r1 = rev["frictionless"], rev["mu=0.5"]
    mean_all = float(np.mean(r0["all"] + r1["all"]))
    vr = f4["verification_reversal"]
    vtxt = ("; ".join(f"{k}: {v['min']:.3f}-{v['max']:.3f}" for k, v in vr.items()) if vr else "n/a")
    within = abs(r0["mean"] - 0.78) <= REVERSAL_TOL
    gap = _curve_gap_near(f4["hybrid"], ids4, r0["mean"], 0.1)
    small = [np.mean(sens[k]) for k in list(sens)[:2]]
    return _row(
        "C4", "Fig. 4: the relative magnitudes of the pressure curves reverse at x/w = 0.78",
        "x/w = 0.78",
        f"{r0['n_pairs_crossing']} of {r0['n_pairs']} pairs of curves cross ({len(r0['all'])} "
        f"crossings frictionless, {len(r1['all'])} with mu=0.5); frictionless {r0['min']:.3f}-{r0['max']:.3f} "
        f"(mean {r0['mean']:.3f}); mu=0.5 {r1['min']:.3f}-{r1['max']:.3f} (mean {r1['mean']:.3f}); "
        f"mesh level 2 (frictionless): {min(lvl2):.3f}-{max(lvl2):.3f} (mean {np.mean(lvl2):.3f})",
        vtxt, "holds" if within else "partly holds",
        ("A reversal exists, as stated; " if r0["n_pairs_crossing"] == r0["n_pairs"] else "")
        + f"our frictionless mean crossing is {r0['mean'] - 0.78:+.3f} from 0.78 "
        f"(level 2: {np.mean(lvl2):.3f}). The curves differ by at most {gap:.3f} of sigma_AV "
        f"within +-0.1 of the crossing, so its position moves with model details the paper does "
        "not give: mean crossing "
        + ", ".join(f"{k}: {np.mean(v):.3f}" for k, v in sens.items())
        + f". A coarser mesh or a smaller block (both plausible for 684 dofs) move it to "
        f"{min(small):.2f}-{max(small):.2f}"
        + (", i.e. across the paper's 0.78." if min(small) <= 0.78 <= max(r0["mean"], *small)
           else "."),
        f"mean frictionless crossing within +-{REVERSAL_TOL} of 0.78",
        {"frictionless": r0, "mu=0.5": r1, "level2": lvl2, "mean_all": mean_all, "sensitivity": sens,
         "verification": vr})


def _claim_c5(cache, fd: dict) -> dict:
    """C5 -- Fig. 5: constant G, stiffer E_y -> lower shear"""
    f5 = fd["fig05"]
    ids5 = sorted(f5["series"], key=lambda c: -row(c).Ey)
    f7 = fd["fig07"]
    mono7 = f7["monotone"]
    ok5 = f5["order_ok"]["at_point"] and f5["order_ok"]["mean_abs"]
    v5 = f5["verification_at_point"]
    return _row(
        "C5", "Fig. 5: for constant G, the stiffer the block along the orthotropic axis, the lower "
        "the shear stresses (along x/w = 1)", "monotone decrease with E_y",
        "|tau_xy|/sigma_AV at the Fig. 7 point, G=0.7, mu=0.5, E_y = "
        + ", ".join(f"{row(c).Ey:g}: {abs(f5['at_point'][c]):.3f}" for c in ids5)
        + "; mean over the line y/w = 0..-0.5: "
        + ", ".join(f"{abs(f5['mean_abs'][c]):.3f}" for c in ids5)
        + f"; monotone in every Fig. 7 series: {all(mono7.values())}",
        (", ".join(f"E_y={row(c).Ey:g}: {abs(v5[c]):.3f}" for c in ids5 if c in v5) or "n/a"),
        "holds" if ok5 and all(mono7.values()) else "differs",
        "Holds at the point, on average over the line and for all four Fig. 7 series "
        "(frictionless/frictional, isotropic/orthotropic). Caption mismatch: Fig. 5 says mu = 0.2, "
        "but Table 2's constant-G, varying-E_y rows are at mu = 0.5 (used here).",
        "|tau| strictly decreasing with E_y", {"at_point": f5["at_point"], "mean_abs": f5["mean_abs"]})


def _claim_c6(cache, fd: dict) -> dict:
    """C6 -- Fig. 6: higher G -> higher shear"""
    f6 = fd["fig06"]
    ok6 = all(v["at_point"] and v["mean_abs"] for v in f6["order_ok"].values())
    parts = []
    for g, ids in f6["groups"].items():
        ids = sorted(ids, key=lambda c: row(c).G)
        parts.append(f"{g}: G = " + ", ".join(f"{row(c).G:g}: {abs(f6['at_point'][c]):.3f}" for c in ids))
    v6 = f6["verification_at_point"]
    return _row(
        "C6", "Fig. 6: the higher the shear modulus, the higher the shear stresses",
        "monotone increase with G", "|tau_xy|/sigma_AV at the Fig. 7 point: " + "; ".join(parts),
        (", ".join(f"{c}: {abs(v):.3f}" for c, v in v6.items()) or "n/a"),
        "holds" if ok6 else "differs",
        "Holds in all three groups, at the point and on average over the line. Caption mismatch: "
        "Fig. 6 says mu = 0.5, but Table 2's varying-G series (E_y = 18) is at mu = 0.2; the "
        "mu = 0.5 rows only give two G pairs (both plotted).",
        "|tau| strictly increasing with G in each group", {"at_point": f6["at_point"]})


def _claim_c7(cache, fd: dict) -> dict:
    """C7 -- Table 2: stick/slide dominated by mu"""
    t2 = fd["table2"]
    g1 = t2["grouping"]["indentation-axis-1"]
    g2 = t2["grouping"]["fiber-along-y"]
    gp = t2["grouping"]["paper"]
    dom = lambda g: g["omega2_mu"] > max(g["omega2_material"], 0) and g["mu_ranges_separate"]  # noqa: E731
    rng = g1["range_by_mu"]
    return _row(
        "C7", "Table 2: the stick-slide phenomenon is dominated by the friction coefficient",
        f"paper's own table: omega^2(mu) {gp['omega2_mu']:.2f} vs omega^2(material) "
        f"{gp['omega2_material']:.2f}",
        f"reading 1: omega^2(mu) {g1['omega2_mu']:.2f} vs omega^2(material) {g1['omega2_material']:.2f}; "
        f"mean |delta slide| mu-only pairs {g1['pair_changes']['mu_only']:.3f} vs material-only "
        f"{g1['pair_changes']['material_only']:.3f}; slide ranges: "
        + ", ".join(f"mu={m}: {a:.4f}-{b:.4f}" for m, (a, b) in rng.items())
        + f"; reading 2: omega^2(mu) {g2['omega2_mu']:.2f}",
        "n/a (frictional FEniCSx slip fractions only where solved; see Table 2)",
        "holds" if dom(g1) and dom(g2) else "differs",
        "mu explains most of the spread and the mu = 0.5 and mu = 0.2 ranges do not overlap, "
        "under both material readings; material-only changes are "
        f"{g1['pair_changes']['mu_only'] / g1['pair_changes']['material_only']:.1f}x smaller than "
        "mu-only ones (reading 1).",
        "omega^2(mu) > omega^2(material) and the mu=0.5 / mu=0.2 slide ranges disjoint",
        {"reading1": g1, "reading2": g2, "paper": gp})


def _claim_c8(cache, fd: dict) -> dict:
    """C8 -- Table 2: the slide/stick numbers themselves"""
    cases = fd["table2"]["cases"]
    cell = 1.0 / 256.0
    match = [c for c, v in cases.items()
             if abs(v["indentation-axis-1"]["slide"] - v["paper"]["slide"]) <= cell + 1e-12]
    ratios = {c: (v["indentation-axis-1"]["slide"], v["paper"]["slide"]) for c, v in cases.items()}
    r2diff = [c for c, v in cases.items() if abs(v["indentation-axis-1"]["slide"]
                                                 - v["fiber-along-y"]["slide"]) > 1e-12]
    mu02 = [c for c in cases if row(c).mu == 0.2]
    wider = [ratios[c][0] / ratios[c][1] for c in mu02 if ratios[c][1] > 0]
    widest = max((c for c in cases if row(c).mu == 0.5), key=lambda c: ratios[c][0])
    return _row(
        "C8", "Table 2: slide/stick fractions per case (e.g. 0.0039/0.9961 for every mu = 0.5 row, "
        "0.375/0.625 for the isotropic mu = 0.2 rows)", "17 tabulated values",
        f"slide fraction within one edge cell (w/256) of the paper's in {len(match)}/17 rows "
        f"({', '.join(match) or 'none'}); mu = 0.2 rows: "
        + ", ".join(f"{c} {ratios[c][0]:.3f} (paper {ratios[c][1]:.3f})" for c in mu02)
        + f"; the second reading changes {len(r2diff)} row(s) ({', '.join(r2diff) or 'none'})",
        "n/a", "differs" if len(match) < 9 else "partly holds",
        "Ordering by mu agrees (C7), the magnitudes do not: our slip zones are wider, most for "
        f"mu = 0.2 (x{min(wider):.1f} to x{max(wider):.1f}) and for the softest block in y at "
        f"mu = 0.5 ({widest}, E_y = {row(widest).Ey:g}: {ratios[widest][0]:.2f} vs "
        f"{ratios[widest][1]:.4f}). "
        "Likely causes: the paper's slide count is tied to its node pairs and its incremental path "
        "(the first edge pair that slips); the elastic punch's lateral expansion relative to the "
        "block (our Poisson ratios under either reading); the paper's coarser mesh away from the edge.",
        "|slide_ours - slide_paper| <= w/256 (one edge cell) in most rows",
        {"match": match, "slides": ratios})


def _claim_c9(cache, fd: dict) -> dict:
    """C9 -- Fig. 8: no linear relation"""
    f8 = fd["fig08"]
    fa = f8["fit_all"]
    iso = f8["iso_spread"]
    v_nonlin = fa["r2"] < LINEAR_R2
    return _row(
        "C9", "Fig. 8: the linear relation between maximum shear and (G/E)^1/2 of the single-fiber "
        "model is not observed", "not linear",
        f"R^2 of a linear fit, all 30 cases: {fa['r2']:.2f} (frictionless {f8['fit_frictionless']['r2']:.2f}, "
        f"mu=0.5 {f8['fit_mu05']['r2']:.2f}); all 13 isotropic cases share (G/E)^1/2 = {iso['s']:.3f} "
        f"with |tau|/sigma_AV from {iso['min']:.3f} to {iso['max']:.3f}",
        "n/a (point values only for the cases FEniCSx solved)",
        "holds" if v_nonlin else "differs",
        "No single line: at fixed (G/E)^1/2 the shear still depends on E_y and mu.",
        f"R^2 < {LINEAR_R2}", {"fit_all": fa})


def _claim_c10(cache, fd: dict) -> dict:
    """C10 -- Fig. 8: could be linear in the low range"""
    f8 = fd["fig08"]
    fl = f8["fit_low"]
    lin_low = fl["r2"] >= LINEAR_R2
    return _row(
        "C10", "Fig. 8: the trend is in a similar direction and could still be linear in the same "
        "low range of (G/E)^1/2 as the fiber model", "could be linear (speculation)",
        f"orthotropic cases with (G/E)^1/2 <= 0.35: slope {fl['slope']:.2f} > 0 (same direction as "
        f"Fig. 9), R^2 {fl['r2']:.2f} (n = {fl['n']}); frictionless only R^2 "
        f"{f8['fit_low_frictionless']['r2']:.2f}",
        "n/a", "holds" if lin_low else "partly holds",
        "Same direction (positive slope) and much more linear than over the whole range, but "
        "friction scatters the points at equal (G/E)^1/2 (mu = 0.5 sits above mu = 0), so "
        "R^2 stays below the 'linear' threshold unless one friction condition is taken.",
        f"positive slope; linear if R^2 >= {LINEAR_R2}", {"fit_low": fl,
                                                          "fit_low_frictionless": f8["fit_low_frictionless"]})


def _claim_c11(cache, fd: dict) -> dict:
    """C11 -- Fig. 10: friction lowers |sigma_x|, sigma_x compressive"""
    f10 = fd["fig10"]
    m = f10["metrics"]
    vm = f10["verification_metrics"]
    lowers = all(v["at_0.5_ratio"] < 1 and abs(v["at_0.5"][1]) < abs(v["at_0.5"][0]) for v in m.values())
    tens = {k: v["at_0"][1] < 0 for k, v in m.items()}
    return _row(
        "C11", "Fig. 10: as the friction increases, the magnitude of sigma_x decreases, although it "
        "is compressive", "|sigma_x| decreases; sigma_x compressive",
        "; ".join(f"{k}: sigma_x/sigma_AV at x/w=0.5 {v['at_0.5'][0]:.3f} -> {v['at_0.5'][1]:.3f} "
                  f"(ratio {v['at_0.5_ratio']:.3f}); mean |.| x/w<=0.9 {v['mean_abs_x_le_0.9'][0]:.3f} -> "
                  f"{v['mean_abs_x_le_0.9'][1]:.3f}" for k, v in m.items()),
        ("; ".join(f"{k}: at 0.5 {v['at_0.5'][0]:.3f} -> {v['at_0.5'][1]:.3f}" for k, v in vm.items())
         or "n/a"),
        ("holds" if not any(tens.values()) else "partly holds") if lowers else "differs",
        "Friction brings the compressive sigma_x at x/w = 0.5 down to "
        f"{min(v['at_0.5_ratio'] for v in m.values()):+.2f} .. "
        f"{max(v['at_0.5_ratio'] for v in m.values()):+.2f} times its frictionless value (the "
        "punch expands laterally more than the "
        "block surface, so friction pulls the block surface outward). "
        + ("With E_y = 18 and mu = 0.5 sigma_x even turns slightly tensile near the centre "
           f"(sigma_x/sigma_AV = {m['T1-08/T2-09']['at_0'][1]:.3f} at x = 0), so 'although it is "
           "compressive' does not hold everywhere; the abstract's 'transverse tensile stress is "
           "relaxed' has no counterpart: without friction sigma_x is compressive." if any(tens.values())
           else ""),
        "frictional |sigma_x| < frictionless |sigma_x| at x/w = 0.5; sign kept compressive",
        {"metrics": m, "verification": vm})


def _claim_c12(cache, fd: dict) -> dict:
    """C12 -- summary: friction does not affect sigma_y and tau_xy, but sigma_x"""
    sy, tau, sx = {}, {}, {}
    p7 = np.array([FIG7_POINT])
    for name, ids in MU_SERIES.items():
        base = cache.hybrid(paper_case(ids[0]))
        t0 = abs(cache.stress_ratio(paper_case(ids[0]), p7)[0, 2])
        msk = base.surface["x"] <= 0.9
        sx0 = interp_at(base.surface["x"], base.surface["sigma_x"], 0.5)
        for cid in ids[1:]:
            e = cache.hybrid(paper_case(cid))
            sy[cid] = float(np.max(np.abs(e.surface["sigma_y"][msk] - base.surface["sigma_y"][msk])))
            tau[cid] = abs(cache.stress_ratio(paper_case(cid), p7)[0, 2]) / t0 - 1.0
            sx[cid] = interp_at(e.surface["x"], e.surface["sigma_x"], 0.5) / sx0 - 1.0
    sy_ok = max(sy.values()) <= NEAR_INDEPENDENT
    tau_ok = max(abs(v) for v in tau.values()) <= FRICTION_EFFECT
    sx_ok = max(abs(v) for v in sx.values()) > FRICTION_EFFECT
    return _row(
        "C12", "Summary: for the same material, varying mu does not affect sigma_y and tau_xy, but "
        "influences sigma_x", "sigma_y, tau_xy unaffected; sigma_x affected",
        "vs frictionless, same material (mu = 0.2/0.4/0.5): max |delta sigma_y/sigma_AV| (x/w<=0.9) "
        + ", ".join(f"{c} {v:.3f}" for c, v in sy.items())
        + "; relative change of |tau_xy| at the Fig. 7 point "
        + ", ".join(f"{c} {v:+.0%}" for c, v in tau.items())
        + "; of sigma_x at x/w = 0.5 " + ", ".join(f"{c} {v:+.0%}" for c, v in sx.items()),
        "n/a", "holds" if sy_ok and tau_ok and sx_ok else ("partly holds" if sy_ok and sx_ok else "differs"),
        "sigma_y: holds; sigma_x: holds (strongly affected). tau_xy just below the punch edge is "
        "NOT unaffected: the frictional surface traction (mu p, large at the singular edge) adds "
        f"directly to it, raising |tau_xy| by up to {max(tau.values()):.0%}.",
        f"sigma_y: max |delta| <= {NEAR_INDEPENDENT}; tau_xy: |relative change| <= "
        f"{FRICTION_EFFECT:.0%}; sigma_x: > {FRICTION_EFFECT:.0%}", {"sigma_y": sy, "tau": tau, "sigma_x": sx})


def _claim_c13(cache, fd: dict) -> dict:
    """C13 -- abstract/summary: stiffness in the loading direction dominates the surface stresses"""
    by_e = ["T1-06", "T1-07", "T1-08", "T1-09", "T1-10", "T1-12"]
    by_g = [("T1-10", "T1-11"), ("T1-12", "T1-13")]

    def surf(cid):
        e = cache.hybrid(paper_case(cid))
        last = np.flatnonzero(interior(e.surface["x"]))[-1]
        return float(e.surface["sigma_y"][0]), float(e.surface["sigma_y"][last])

    se = {c: surf(c) for c in by_e}
    spread_e0 = max(v[0] for v in se.values()) - min(v[0] for v in se.values())
    spread_e1 = max(v[1] for v in se.values()) - min(v[1] for v in se.values())
    spread_g0 = max(abs(surf(a)[0] - surf(b)[0]) for a, b in by_g)
    spread_g1 = max(abs(surf(a)[1] - surf(b)[1]) for a, b in by_g)
    return _row(
        "C13", "Summary/abstract: for the same friction, the stiffness in the loading direction "
        "dominates the stresses on the contact surface", "E_y dominates",
        f"sigma_y/sigma_AV spread over E_y = {max(row(c).Ey for c in by_e):g}.."
        f"{min(row(c).Ey for c in by_e):g} (G = 0.7, frictionless): centre {spread_e0:.3f}, "
        f"last node {spread_e1:.3f}; over G at fixed E_y (T1-10/11, T1-12/13): centre {spread_g0:.3f}, "
        f"last node {spread_g1:.3f}",
        "n/a", "holds" if spread_e0 > 3 * spread_g0 and spread_e1 > 3 * spread_g1 else "differs",
        f"Changing E_y moves the surface pressure {min(spread_e0 / spread_g0, spread_e1 / spread_g1):.0f}-"
        f"{max(spread_e0 / spread_g0, spread_e1 / spread_g1):.0f}x more than changing G (a factor "
        f"{min(row(a).G / row(b).G for a, b in by_g):.1f}-{max(row(a).G / row(b).G for a, b in by_g):.1f} "
        "in G).",
        "spread over E_y > 3x spread over G", {"by_Ey": se})


#: One function per claim, in the table's order.
CLAIMS = (_claim_c1, _claim_c2, _claim_c3, _claim_c4, _claim_c5, _claim_c6, _claim_c7, _claim_c8,
          _claim_c9, _claim_c10, _claim_c11, _claim_c12, _claim_c13)


def compute(cache, figdata: dict | None = None) -> dict:
    """Evaluate every claim; ``figdata`` holds already computed figure data by short name
    (``fig03`` ... ``table2``), the rest is computed through ``cache``."""
    fd = _figdata(cache, figdata)
    rows = [claim(cache, fd) for claim in CLAIMS]
    return {"rows": rows, "verification": cache.verification_status(),
            "tolerances": {"NEAR_INDEPENDENT": NEAR_INDEPENDENT, "REVERSAL_TOL": REVERSAL_TOL,
                           "AGREEMENT": AGREEMENT, "LINEAR_R2": LINEAR_R2,
                           "FRICTION_EFFECT": FRICTION_EFFECT}}


def markdown(data: dict) -> str:
    """The claims table as Markdown (one row per claim)."""
    head = "| # | Paper's claim | Paper | Ours (hybrid) | Ours (FEniCSx) | Verdict | Criterion | Why / how much |"
    out = [head, "|---|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        cells = [r["id"], r["claim"], r["paper"], r["hybrid"], r["verification"],
                 f"**{r['verdict']}**", r["criterion"], r["note"]]
        out.append("| " + " | ".join(str(c).replace("|", "\\|").replace("\n", " ") for c in cells) + " |")
    return "\n".join(out)


def write(data: dict, outdir) -> list:
    from pathlib import Path

    from hybrid.output import write_atomic, write_csv
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    p_md = out / "claims.md"
    write_atomic(p_md, "### Claims of the paper vs our results\n\n" + markdown(data) + "\n")
    p_csv = out / "claims.csv"
    keys = ["id", "claim", "paper", "hybrid", "verification", "verdict", "criterion", "note"]
    write_csv(p_csv, keys, [[r[k] for k in keys] for r in data["rows"]])
    return [p_md, p_csv]


plot = write


main = entry_point(__name__)


