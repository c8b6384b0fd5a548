"""``python -m paper_figures --out DIR``: every figure, both tables, the claims table and
``DIR/report.md``.

Options: ``--cache DIR`` (default ``OUT/.cache``), ``--no-verification`` (skip the FEniCSx
overlays), ``--verification-level N`` (its mesh level, default 0), ``--verification-budget SECONDS`` (stop starting verification solves after this much
verification time, default 150 s), ``--only fig03,fig04,...`` (a subset; the claims need all
figures and are skipped unless every one they read is made).
"""
from __future__ import annotations

import argparse
import datetime as _dt
import math
import os
import platform
import sys
import time
import traceback
from pathlib import Path

import hybrid

from hybrid.output import write_atomic

from . import FIGURES, MODULES, TABLES
from .cache import Cache, code_fingerprint
from .common import fig7_point_label
from .tables import markdown_table

ORDER = ["fig03", "fig04", "fig10", "fig05", "fig06", "fig07", "fig08", "fig09", "table1", "table2"]


def _parse(argv):
    ap = argparse.ArgumentParser(prog="python -m paper_figures", description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--cache", default=None, help="cache directory (default OUT/.cache)")
    ap.add_argument("--no-verification", action="store_true",
                    help="skip the FEniCSx (verification package) overlays")
    ap.add_argument("--verification-budget", type=float, default=150.0,
                    help="seconds of verification solving after which no new verification "
                         "solve is started (default 150)")
    ap.add_argument("--verification-level", type=int, default=0,
                    help="mesh level of the verification solves (default 0: smallest cell w/32)")
    ap.add_argument("--only", default=None, help="comma-separated subset, e.g. fig03,fig04,table2")
    return ap.parse_args(argv)


def _doc_first_line(mod) -> str:
    return (mod.__doc__ or "").strip().splitlines()[0].strip()


def _rel(p, out) -> str:
    return os.path.relpath(p, out)


def main(argv=None) -> int:
    args = _parse(argv)
    out = Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    cache_dir = Path(args.cache).resolve() if args.cache else out / ".cache"
    t_start = time.perf_counter()
    cache = Cache(cache_dir, verification=not args.no_verification, log=print,
                  verification_budget=args.verification_budget,
                  verification_options={"degree": 1, "level": args.verification_level})
    todo = ORDER if not args.only else [n for n in ORDER if n in args.only.split(",")]
    figdata, files, times, errors = {}, {}, {}, {}
    for name in todo:
        mod = MODULES[name]
        print(f"[paper_figures] {name}: {_doc_first_line(mod)}", flush=True)
        t0 = time.perf_counter()
        try:
            data = mod.compute(cache)
            files[name] = [Path(f) for f in mod.plot(data, out)]
            figdata[name] = data
        except Exception as exc:  # noqa: BLE001 - report and go on with the others
            errors[name] = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
            print(f"[paper_figures] {name} FAILED:\n{errors[name]}", file=sys.stderr, flush=True)
        times[name] = time.perf_counter() - t0
        print(f"[paper_figures] {name}: {times[name]:.1f} s", flush=True)
    claims = None
    from .claims import NEEDS
    if all(n in figdata for n in NEEDS):
        t0 = time.perf_counter()
        try:
            claims = MODULES["claims"].compute(cache, figdata)
            files["claims"] = MODULES["claims"].write(claims, out)
        except Exception as exc:  # noqa: BLE001
            errors["claims"] = "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))
            print(f"[paper_figures] claims FAILED:\n{errors['claims']}", file=sys.stderr, flush=True)
        times["claims"] = time.perf_counter() - t0
    total = time.perf_counter() - t_start
    report = write_report(out, cache, figdata, files, times, errors, claims, total, args)
    print(f"[paper_figures] report: {report} ({total:.1f} s total)")
    return 1 if errors else 0


def write_report(out: Path, cache: Cache, figdata, files, times, errors, claims, total, args) -> Path:
    vs = cache.verification_status()
    L = ["# Reproduction of \"Bearing / Contact for Anisotropic Materials\"", ""]
    L += [f"Generated {_dt.datetime.now().isoformat(timespec='seconds')} by `python -m paper_figures "
          f"--out {args.out}{' --no-verification' if args.no_verification else ''}` in "
          f"{total:.1f} s on {platform.node()} ({os.cpu_count()} cores, Python "
          f"{platform.python_version()}).", ""]
    L += ["Solver: `hybrid` (assumed-stress hybrid FE, PS4/PS5 cells, node-to-node Coulomb contact; "
          f"version {hybrid.__version__}, source fingerprint {code_fingerprint('hybrid')}), every case "
          "at its defaults: mesh level 1 (smallest edge cell w/256), block 64w x 64w, steel punch "
          "E^A = 30e6 psi, nu = 0.3, displacement-controlled flat punch; material reading "
          "`indentation-axis-1` unless stated. Stresses are normalized by sigma_AV (the mean sigma_y "
          "on the punch top, negative), so compressive stresses give positive ratios.", ""]
    L += [f"Cache: `{_rel(cache.root, out)}` - {cache.hybrid_solves} hybrid solves "
          f"({cache.hybrid_time:.1f} s), {cache.verification_solves} verification solves, "
          f"{cache.hits} cache hits."]
    if cache.fallbacks:
        L += ["", "Hybrid's incremental (Fig. 2) solver raised ConvergenceError for "
              f"{len(cache.fallbacks)} case(s); they were solved with its active-set solver instead: "
              + ", ".join(f"{k} ({v})" for k, v in sorted(cache.fallbacks.items()))]
    L += ["", "## Verification (FEniCSx Nitsche cross-check)", ""]
    if not vs["enabled"]:
        L += ["Disabled (`--no-verification`): no overlays."]
    elif not vs["available"] and vs["reason"]:
        L += [f"Not available: {vs['reason']}. The figures carry no overlays."]
    else:
        L += [f"Available; options {vs['options']} (one mesh per case), {vs['solves']} solves in "
              f"{vs['time']:.1f} s (budget {vs['budget']:.0f} s). Overlaid (open markers) on Figs. 3, "
              "4, 5, 6 and 10; Figs. 7 and 8 show it only for the cases solved for those figures."
              + _verif_mesh_note(cache)]
        if vs["failures"]:
            L += ["", "Verification solves that failed (no overlay for these cases):", ""]
            L += [f"* {k}: {v}" for k, v in sorted(vs["failures"].items())]
        if vs["skipped_over_budget"]:
            L += ["", "Skipped (time budget exhausted): " + ", ".join(vs["skipped_over_budget"])]
    L += ["", "## Mismatch in the paper: Figs. 5 and 6 vs Table 2", "",
          "Fig. 5's caption says mu = 0.2 (constant G, varying E_y) and Fig. 6's says mu = 0.5 "
          "(varying G). Table 2 has it the other way round: its constant-G (0.7), varying-E_y rows "
          "are at mu = 0.5 (T2-09 .. T2-12), its varying-G series at one E_y is at mu = 0.2 "
          "(T2-15 .. T2-17: E_y = 18, G = 0.7, 4.0, 7.5), and at mu = 0.5 it only has the G pairs "
          "T2-11/T2-13 (E_y = 6) and T2-12/T2-14 (E_y = 1.68). We plot the table's cases with mu "
          "in every legend: Fig. 5 = T2-09 .. T2-12 (+ T2-15 at mu = 0.2 dashed), Fig. 6 = (a) "
          "T2-15 .. T2-17 and (b) the two mu = 0.5 pairs.", ""]
    L += ["## Figures", ""]
    for name in list(FIGURES):
        if name not in files:
            if name in errors:
                L += [f"* **{name} FAILED** (see below)"]
            continue
        mod = MODULES[name]
        fl = files[name]
        png = next((f for f in fl if f.suffix == ".png"), None)
        links = " / ".join(f"[{f.suffix[1:]}]({_rel(f, out)})" for f in fl)
        L += [f"### {_doc_first_line(mod)}", "", f"![{name}]({_rel(png, out)})" if png else "",
              "", f"Files: {links}. Cases: {', '.join(_cases_of(figdata.get(name, {})))}.", ""]
        L += _key_numbers(name, figdata.get(name, {}))
        L += [""]
    L += ["## Tables", ""]
    for name in TABLES:
        if name in files:
            md = next(f for f in files[name] if f.suffix == ".md")
            L += [md.read_text(), "", f"CSV: [{name}.csv]({name}.csv)", ""]
    L += ["## Claims", ""]
    if claims is not None:
        L += ["Every quantitative statement of the paper's Results and Discussion (and its summary), "
              "our number and a verdict computed from it (criteria in `paper_figures/claims.py`). "
              "Also as [claims.csv](claims.csv).", "", MODULES["claims"].markdown(claims), ""]
        counts = {}
        for r in claims["rows"]:
            counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
        L += ["Summary: " + ", ".join(f"{v} {k}" for k, v in counts.items()) + ".", ""]
    else:
        L += ["Not evaluated (a figure it needs was not made)."]
    L += ["## Run times", ""]
    L += [markdown_table(["step", "seconds"], [[k, v] for k, v in times.items()] + [["total", total]], 3)]
    if errors:
        L += ["", "## Errors", ""]
        for k, v in errors.items():
            L += [f"### {k}", "", "```", v.strip(), "```", ""]
    path = out / "report.md"
    write_atomic(path, "\n".join(L) + "\n")
    return path


def _verif_mesh_note(cache: Cache) -> str:
    """One sentence on the verification mesh, from a stored result's statistics."""
    import json
    for p in sorted((cache.root / "verification").glob("*.json")):
        if p.name.endswith(".failed.json"):
            continue
        try:
            st = json.loads(p.read_text()).get("stats", {})
        except ValueError:
            continue
        if "h_min" in st:
            return (f" Its mesh is coarse near the punch edge (smallest cell {st['h_min']:g} w, "
                    f"{st.get('surface_points', '?')} surface points, ~{st.get('dofs', '?')} dofs; "
                    f"hybrid: {_hybrid_mesh_note(cache)}), so values close to the singular corner "
                    "(the last surface points, the Fig. 5-8 point) are under-resolved there.")
    return ""


def _hybrid_mesh_note(cache: Cache) -> str:
    import numpy as np
    e = cache.hybrid(hybrid.paper_case("T1-02"))
    x = np.asarray(e.surface["x"])
    return f"smallest cell {np.diff(x).min():.4g} w, {len(x)} contact pairs, {e.stats.get('dofs', '?')} dofs"


def _cases_of(data: dict) -> list:
    if "cases" in data and isinstance(data["cases"], list):
        return data["cases"]
    if "series" in data and isinstance(data["series"], dict):
        return [c for s in data["series"].values() for c in s]
    if "pairs" in data:
        return [c for p in data["pairs"] for c in p]
    return ["none (closed form)"]


def _key_numbers(name: str, d: dict) -> list:
    f = lambda v: f"{v:.3f}"  # noqa: E731
    if not d:
        return []
    if name == "fig03":
        return ["Centre sigma_y/sigma_AV: " + ", ".join(f"{k} {f(v)}" for k, v in d["centre"].items())
                + f" (rigid punch {2 / math.pi:.3f}); edge log-log slopes: "
                + ", ".join(f"{k} {f(v)}" for k, v in d["edge_slope"].items()) + " (rigid: -0.5)."]
    if name == "fig04":
        r = d["reversal"]
        return [f"Crossing points of the pressure curves (paper: 0.78): frictionless "
                f"{f(r['frictionless']['min'])}-{f(r['frictionless']['max'])} (mean {f(r['frictionless']['mean'])}), "
                f"mu = 0.5 {f(r['mu=0.5']['min'])}-{f(r['mu=0.5']['max'])} (mean {f(r['mu=0.5']['mean'])}). "
                "Max |delta sigma_y/sigma_AV| from friction (x/w <= 0.9): "
                + ", ".join(f"{k} {f(v)}" for k, v in d["friction_delta"].items()) + "."]
    if name in ("fig05", "fig06"):
        return [f"tau_xy/sigma_AV at {fig7_point_label(tex=False)}: "
                + ", ".join(f"{k} {f(v)}" for k, v in d["at_point"].items()) + "."]
    if name == "fig07":
        return ["Monotone (|tau| falls as E_y grows) per series: "
                + ", ".join(f"{k}: {v}" for k, v in d["monotone"].items()) + "."]
    if name == "fig08":
        return [f"Linear fit R^2: all 30 cases {f(d['fit_all']['r2'])}, orthotropic low range "
                f"(G/E)^1/2 <= 0.35 {f(d['fit_low']['r2'])}."]
    if name == "fig09":
        return [f"Cox shear lag, R/r = {d['R_over_r']:g}: tau_max/sigma_0 = {f(d['slope'])} (G_m/E_f)^1/2 "
                f"(R^2 = {d['fit']['r2']:.3f})."]
    if name == "fig10":
        return ["sigma_x/sigma_AV at x/w = 0.5 (frictionless -> mu = 0.5): "
                + ", ".join(f"{k} {f(v['at_0.5'][0])} -> {f(v['at_0.5'][1])}" for k, v in d["metrics"].items())
                + "."]
    return []


if __name__ == "__main__":
    sys.exit(main())
