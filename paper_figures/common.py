"""Helpers shared by the figure modules: cases, sampling points and small analyses."""
from __future__ import annotations

import math
import os
import sys
import time
from fractions import Fraction
from pathlib import Path

import numpy as np
from scipy.integrate import trapezoid

import hybrid
from hybrid.paper.cases import FIG7_POINT
from hybrid.theory import edge_slope as loglog_slope
from hybrid.theory import rigid_flat_punch_pressure as rigid_punch

from .cache import Cache

__all__ = ["paper_case", "row", "interior", "crossings", "loglog_slope", "line_points",
           "LINE_DEPTH", "FIG7_POINT", "PAPER_FIG7_Y", "fig7_point_label", "standalone", "entry_point", "rigid_punch", "linear_fit",
           "surface_of", "E_PUNCH", "surface_data", "interp_at", "surface_csv", "line_data", "line_csv"]

#: The punch modulus E^A (steel, 10^6 psi): the paper's E_2 = 30e6 psi.
E_PUNCH = 30.0

#: Depth of the Fig. 5-6 line x/w = 1 (the paper plots to about y/w = -0.5).
LINE_DEPTH = 0.5

#: y/w of the Figs. 7-8 point as the paper prints it; we use FIG7_POINT (hybrid.paper.cases),
#: the exact 3/64 = 0.046875 that it cuts to five decimals.
PAPER_FIG7_Y = -0.04687


def fig7_point_label(tex: bool = True, wrap: bool = False) -> str:
    """The Figs. 7-8 point for axis labels and notes: the value used and the paper's;
    ``wrap`` puts the values on a second line (for an axis label)."""
    x, y = FIG7_POINT
    q = Fraction(y).limit_denominator(1000)
    where = (rf"$x/w$ = {x:g}, $y/w$ = $-{-q.numerator}/{q.denominator}$" if tex
             else f"x/w = {x:g}, y/w = -{-q.numerator}/{q.denominator}")
    return where + ("\n(" if wrap else " = ") + f"{y:g}" + ("; " if wrap else " (") \
        + f"paper: {PAPER_FIG7_Y:g})"


def paper_case(case_id: str, **kw) -> hybrid.PunchCase:
    """The paper's case ``case_id`` at the package defaults (mesh level 1, reading 1)."""
    return hybrid.paper_case(case_id, **kw)


def row(case_id: str) -> hybrid.paper.cases.PaperRow:
    return hybrid.PAPER_ROWS[case_id]


def surface_of(entry, name: str, drop_edge: bool = True) -> tuple[np.ndarray, np.ndarray]:
    """``(x/w, values)`` of a surface array of a cached result; ``drop_edge`` leaves out the
    node at the punch edge x = w (a singular point where the node average of the cells inside
    and outside the contact has no meaning)."""
    x = np.asarray(entry.surface["x"], float)
    v = np.asarray(entry.surface[name], float)
    if drop_edge:
        keep = interior(x)
        return x[keep], v[keep]
    return x, v


def interior(x: np.ndarray) -> np.ndarray:
    """Mask of the contact nodes strictly inside the punch edge (x/w < 1)."""
    return np.asarray(x) < 1.0 - 1e-9


def crossings(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> list[float]:
    """Positions where the piecewise-linear curves ``a(x)`` and ``b(x)`` cross (sign changes of
    ``a - b``, linearly interpolated; exact zeros count once)."""
    d = np.asarray(a, float) - np.asarray(b, float)
    x = np.asarray(x, float)
    out = []
    for i in range(len(d) - 1):
        if d[i] == 0.0:
            if i == 0 or d[i - 1] != 0.0:
                out.append(float(x[i]))
        elif d[i] * d[i + 1] < 0:
            out.append(float(x[i] + (x[i + 1] - x[i]) * d[i] / (d[i] - d[i + 1])))
    return out


def linear_fit(x: np.ndarray, y: np.ndarray) -> dict:
    """Ordinary least squares ``y = a + b x``: ``{"intercept", "slope", "r2", "n"}``."""
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    b, a = np.polyfit(x, y, 1)
    resid = y - (a + b * x)
    ss_tot = float(((y - y.mean()) ** 2).sum())
    r2 = 1.0 - float((resid ** 2).sum()) / ss_tot if ss_tot > 0 else math.nan
    return {"intercept": float(a), "slope": float(b), "r2": r2, "n": int(len(x))}


def line_points(depth: float = LINE_DEPTH, n: int = 401) -> np.ndarray:
    """Points (n, 2) on the line x/w = 1 from y = 0 down to y = -depth: uniformly spaced plus a
    geometric cluster toward the surface (the first block cells there are w/256 tall)."""
    y = np.unique(np.r_[np.linspace(0.0, depth, n), np.geomspace(1e-4, 0.05, 60)])
    return np.column_stack([np.ones_like(y), -y])


def standalone(module, outdir, verification: bool = False) -> dict:
    """``main(outdir)`` of a figure module: a cache in ``outdir/.cache``, compute, plot."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    cache = Cache(outdir / ".cache", verification=verification, log=print)
    t0 = time.perf_counter()
    data = module.compute(cache)
    files = module.plot(data, outdir)
    print(f"{module.__name__}: {time.perf_counter() - t0:.1f} s -> "
          + ", ".join(os.fspath(f) for f in files))
    return data


def entry_point(module_name: str):
    """The ``main(outdir, verification)`` of the figure or table module ``module_name``."""
    def main(outdir="paper_output", verification: bool = False) -> dict:
        return standalone(sys.modules[module_name], outdir, verification)
    main.__doc__ = f"Compute and write {module_name.rpartition('.')[2]} into ``outdir``."
    return main


def surface_data(cache: Cache, case_ids, names=("sigma_y",), verification: bool = True) -> dict:
    """Surface arrays of several table cases, hybrid and (if enabled) verification.

    Returns ``{"cases": [...], "hybrid": {id: {"x", <names>..., "edge"}}, "verification":
    {id: {...}} (only the cases that have one), "solved_with": {id: {...}},
    "verification_status": {...}}``; ``edge`` marks the node at x/w = 1. All nodes are kept
    here; plots and analyses drop the edge node."""
    out = {"cases": list(case_ids), "hybrid": {}, "verification": {}, "solved_with": {}}
    for cid in case_ids:
        case = paper_case(cid)
        e = cache.hybrid(case)
        x = np.asarray(e.surface["x"], float)
        out["hybrid"][cid] = {"x": x, "edge": ~interior(x),
                              **{n: np.asarray(e.surface[n], float) for n in names}}
        out["solved_with"][cid] = dict(e.solved_with)
        if verification:
            v = cache.verification(case)
            if v is not None:
                xv = np.asarray(v.surface["x"], float)
                out["verification"][cid] = {"x": xv, "edge": ~interior(xv),
                                            **{n: np.asarray(v.surface[n], float) for n in names}}
    out["verification_status"] = cache.verification_status()
    return out


def interp_at(x: np.ndarray, v: np.ndarray, x0: float) -> float:
    """Linear interpolation of the nodal values ``v(x)`` at ``x0`` (inside the node range)."""
    return float(np.interp(x0, np.asarray(x, float), np.asarray(v, float)))


def surface_csv(data: dict, names) -> tuple[list, list]:
    """Header and long-format CSV rows ``(case_id, label, source, x/w, values..., edge_node)``
    of :func:`surface_data` (values normalized by sigma_AV)."""
    from .style import plain_label
    header = ["case_id", "label", "source", "x_over_w",
              *(f"{n}_over_sigma_av" for n in names), "edge_node"]
    rows = []
    for source in ("hybrid", "verification"):
        for cid, d in data.get(source, {}).items():
            for i in range(len(d["x"])):
                rows.append([cid, plain_label(cid), source, d["x"][i],
                             *[d[n][i] for n in names], int(bool(d["edge"][i]))])
    return header, rows


def line_data(cache: Cache, case_ids, verification: bool = True, n: int = 401) -> dict:
    """tau_xy / sigma_AV along x/w = 1 (y/w from 0 to -LINE_DEPTH) for several table cases.

    Returns ``{"cases", "y": (n,) y/w values, "hybrid": {id: tau (n,)}, "verification": {id:
    tau}, "at_point": {id: tau at FIG7_POINT}, "verification_at_point", "mean_abs": {id: mean
    |tau| over the line (trapezoidal in y)}, "solved_with", "verification_status"}``. On the line
    x = w the stress is the mean over the cells on both sides (``stress_at``)."""
    pts = line_points(LINE_DEPTH, n)
    y = pts[:, 1]
    out = {"cases": list(case_ids), "y": y, "hybrid": {}, "verification": {}, "at_point": {},
           "verification_at_point": {}, "mean_abs": {}, "solved_with": {}, "layer_y": {},
           "layer_tau": {}}
    p7 = np.array([FIG7_POINT])
    for cid in case_ids:
        case = paper_case(cid)
        tau = cache.stress_ratio(case, pts)[:, 2]
        out["hybrid"][cid] = tau
        yc = layer_centres(case, LINE_DEPTH)
        out["layer_y"][cid] = yc
        out["layer_tau"][cid] = cache.stress_ratio(case, np.column_stack([np.ones_like(yc), yc]))[:, 2]
        out["at_point"][cid] = float(cache.stress_ratio(case, p7)[0, 2])
        out["mean_abs"][cid] = float(trapezoid(np.abs(tau), -y) / LINE_DEPTH)
        out["solved_with"][cid] = dict(cache.hybrid(case).solved_with)
        if verification and cache.verification(case) is not None:
            tv = cache.stress_ratio(case, pts, "verification")
            if tv is not None:
                out["verification"][cid] = tv[:, 2]
                out["verification_at_point"][cid] = float(
                    cache.stress_ratio(case, p7, "verification")[0, 2])
    out["verification_status"] = cache.verification_status()
    return out


def layer_centres(case, depth: float = LINE_DEPTH) -> np.ndarray:
    """Mid-depths y/w of the block's cell layers between y = 0 and y = -depth (the hybrid mesh is
    layered: every block cell spans one interval between consecutive node depths)."""
    from hybrid.scenes.punch import punch_problem
    problem = punch_problem(case)[0]
    ys = []
    for ids, conn in problem.mesh.blocks.values():
        blk = problem.body[ids] == 1
        ys.append(problem.mesh.nodes[conn[blk]].reshape(-1, 2)[:, 1])
    w = case.geometry.half_width
    yl = np.unique(np.round(np.concatenate(ys) / w, 12))
    yl = yl[(yl <= 0.0) & (yl >= -depth - 0.2)]
    mid = 0.5 * (yl[:-1] + yl[1:])
    return np.sort(mid[mid >= -depth])[::-1]


def line_csv(data: dict) -> tuple[list, list]:
    """Header and long-format CSV rows ``(case_id, label, source, sampling, y/w,
    tau/sigma_AV)`` of :func:`line_data`; sampling is ``dense`` (the staircase) or
    ``layer_centre`` (one value per hybrid cell layer)."""
    from .style import plain_label
    header = ["case_id", "label", "source", "sampling", "y_over_w", "tau_xy_over_sigma_av"]
    rows = []
    for source in ("hybrid", "verification"):
        for cid, tau in data.get(source, {}).items():
            rows += [[cid, plain_label(cid), source, "dense", yy, tt] for yy, tt in zip(data["y"], tau)]
    for cid, tau in data.get("layer_tau", {}).items():
        rows += [[cid, plain_label(cid), "hybrid", "layer_centre", yy, tt]
                 for yy, tt in zip(data["layer_y"][cid], tau)]
    return header, rows
