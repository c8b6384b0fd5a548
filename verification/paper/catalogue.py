"""The extreme-case catalogue through both methods.

``python -m verification.paper.catalogue --out DIR`` (or ``python -m verification catalogue``)
solves every :func:`hybrid.paper.stability.scenarios` case with hybrid (mesh ``--hybrid-level``,
and one level coarser to show how far the reference itself has converged) and with
verification (Lagrange ``--degree`` on ``--level``), and writes
``DIR/verification_catalogue.md`` and ``.csv``: whether each method converged, the Newton
iterations per load step, the wall times, and the differences from hybrid in the surface
pressure (max |d sigma_y / sigma_AV| over |x|/w <= 0.8) and in the shear tau_xy / sigma_AV at
the Figs. 7-8 point. A scenario whose differences exceed ``--pressure-tol`` or
``--shear-tol`` is solved again one mesh level finer, up to ``--max-level``: the table says
which level agreed (or that none did). The two nearly incompressible block scenarios differ
only in hybrid's element (ps4 / q4), so verification solves that case once.

Exit code 0 if every scenario converged in both methods, 1 otherwise (the table is written
either way). ``--only 'k=*,angle=30'`` picks scenarios by id (globs).
"""
from __future__ import annotations

import argparse
import fnmatch
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import hybrid
from hybrid.output import write_atomic, write_csv
from hybrid.paper.cases import FIG7_POINT
from hybrid.paper.stability import Reference, diagnose, scenarios

from .._cli_base import Parser, UsageError, add_common_arguments, run_command
from .compare import X_MAX, shear_at_point, surface_difference
from ..options import DEFAULT_GAMMA0

__all__ = ["Row", "run_scenario", "add_arguments", "run_catalogue", "main"]

STEM = "verification_catalogue"


@dataclass
class Row:
    """One scenario's outcome; ``levels``: max pressure difference per verification level;
    ``hybrid_change``: the same difference between hybrid's two finest levels (how well the
    reference itself is converged)."""

    id: str
    group: str
    hybrid_ok: bool = False
    hybrid_time: float = math.nan
    hybrid_change: float = math.nan
    hybrid_rigid_error: float = math.nan
    verification_ok: bool = False
    degree: int = 0
    level: int = 0
    dofs: int = 0
    newton: list = field(default_factory=list)
    step_cuts: int = 0
    strategies: str = ""
    verification_time: float = math.nan
    dp: float = math.nan
    tau_hybrid: float = math.nan
    tau_verification: float = math.nan
    levels: dict = field(default_factory=dict)
    agrees: bool = False
    error: str = ""

    @property
    def dtau(self) -> float:
        return abs(self.tau_verification - self.tau_hybrid)


def _verification_key(case) -> str:
    """The case without hybrid's own discretization settings (mesh, solver)."""
    return case.with_(mesh=hybrid.MeshSpec(), solver=hybrid.SolverOptions()).key()


def run_scenario(s, degree: int, level: int, hybrid_level: int, pressure_tol: float,
                 shear_tol: float, max_level: int, solved: dict) -> Row:
    """Solve one scenario in both methods (``solved``: verification results by case and
    level, shared between scenarios)."""
    import verification

    row = Row(s.id, s.group, degree=degree)
    try:
        h = hybrid.solve_punch(s.case.with_(mesh={"level": hybrid_level}))
        coarser = hybrid.solve_punch(s.case.with_(mesh={"level": max(hybrid_level - 1, 0)}))
    except (hybrid.ConvergenceError, ValueError) as exc:
        row.error = f"hybrid: {exc}"
        return row
    row.hybrid_ok = True
    row.hybrid_time = h.stats["time_total"]
    row.hybrid_change = surface_difference(coarser, h, "sigma_y", X_MAX)
    if s.reference is Reference.RIGID_PUNCH:
        row.hybrid_rigid_error = diagnose(h, s.reference).pressure_error
    row.tau_hybrid = shear_at_point(h)
    for lv in range(level, max(level, max_level) + 1):
        key = (_verification_key(s.case), degree, lv)
        if key not in solved:
            try:
                v = verification.solve_punch(s.case, degree=degree, level=lv)
                # keep what the table needs, not the fields (meshes, forms: gigabytes)
                solved[key] = (v.surface, v.stats, shear_at_point(v))
                del v
            except (verification.NitscheConvergenceError, verification.UnsupportedCase) as exc:
                solved[key] = exc
        if isinstance(solved[key], Exception):
            row.verification_ok = False
            row.error = f"verification level {lv}: {solved[key]}"
            return row
        surface, st, row.tau_verification = solved[key]
        row.verification_ok, row.level, row.dofs = True, lv, st["dofs"]
        row.newton, row.step_cuts = st["newton_iterations"], st["step_cuts"]
        row.strategies = "+".join(sorted(set(st["friction_strategy"])))
        row.verification_time = st["time_total"]
        row.dp = surface_difference(h, surface, "sigma_y", X_MAX)
        row.levels[lv] = row.dp
        row.agrees = row.dp <= pressure_tol and row.dtau <= shear_tol
        if row.agrees:
            break
    return row


def _fmt(x: float, spec: str = ".4f") -> str:
    return "-" if not math.isfinite(x) else format(x, spec)


def _newton(row: Row) -> str:
    if not row.newton:
        return "-"
    return f"{sum(row.newton)} ({len(row.newton)} steps, max {max(row.newton)})"


_CSV = ["id", "group", "hybrid_converged", "hybrid_time_s", "hybrid_dsigma_y_from_coarser",
        "hybrid_rigid_punch_error",
        "verification_converged", "degree", "level", "dofs", "load_steps", "newton_per_step",
        "step_cuts", "strategy", "verification_time_s", "max_dsigma_y", "tau_hybrid",
        "tau_verification", "dtau", "agrees", "dsigma_y_by_level", "error"]


def _csv_row(r: Row) -> list:
    return [r.id, r.group, r.hybrid_ok, _fmt(r.hybrid_time, ".3f"), _fmt(r.hybrid_change, ".5f"),
            _fmt(r.hybrid_rigid_error),
            r.verification_ok, r.degree, r.level, r.dofs, len(r.newton),
            " ".join(map(str, r.newton)), r.step_cuts, r.strategies,
            _fmt(r.verification_time, ".1f"), _fmt(r.dp, ".5f"), _fmt(r.tau_hybrid),
            _fmt(r.tau_verification), _fmt(r.dtau, ".5f"), r.agrees,
            " ".join(f"{k}:{v:.5f}" for k, v in r.levels.items()), r.error]


def write_tables(rows: list[Row], out: Path, header: list[str]) -> None:
    """Write ``out/verification_catalogue.csv`` and ``.md`` (``header``: the .md's opening
    lines), each built in memory and written atomically (hybrid.output)."""
    table = [_csv_row(r) for r in rows]
    lines = [*header, "",
             "| scenario | group | hybrid | verification: Newton iterations (load steps) | "
             "time hybrid / verification (s) | max d(sigma_y/sigma_AV), abs(x)/w <= 0.8, by "
             "verification level | the same, hybrid one level coarser | "
             "tau/sigma_AV at the Figs. 7-8 point hybrid / verification | agrees at level |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        levels = ", ".join(f"L{k}: {v:.4f}" for k, v in r.levels.items())
        agree = (f"{r.level} (dofs {r.dofs})" if r.agrees else
                 f"none up to {r.level}" if r.verification_ok else "-")
        lines.append(
            f"| {r.id} | {r.group} | {'converged' if r.hybrid_ok else 'FAILED'} | "
            f"{_newton(r) if r.verification_ok else 'FAILED: ' + r.error} | "
            f"{_fmt(r.hybrid_time, '.2f')} / {_fmt(r.verification_time, '.1f')} | "
            f"{levels or '-'} | {_fmt(r.hybrid_change)} | "
            f"{_fmt(r.tau_hybrid, '.3f')} / {_fmt(r.tau_verification, '.3f')} | {agree} |")
    write_csv(out / f"{STEM}.csv", _CSV, table)
    write_atomic(out / f"{STEM}.md", "\n".join(lines) + "\n")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--only", default="*", help="comma-separated scenario id globs")
    p.add_argument("--degree", type=int, default=2, choices=(1, 2))
    p.add_argument("--level", type=int, default=1, help="first verification mesh level")
    p.add_argument("--max-level", type=int, default=2,
                   help="finest verification level tried where the methods disagree")
    p.add_argument("--hybrid-level", type=int, default=2)
    p.add_argument("--pressure-tol", type=float, default=0.01,
                   help="agreement: max |d sigma_y / sigma_AV| for |x|/w <= 0.8")
    p.add_argument("--shear-tol", type=float, default=0.02,
                   help="agreement: |d tau_xy / sigma_AV| at the Figs. 7-8 point")


def run_catalogue(args) -> int:
    from hybrid.output import prepare_folder

    out = prepare_folder(args.out)
    patterns = [p.strip() for p in args.only.split(",") if p.strip()]
    chosen = [s for s in scenarios() if any(fnmatch.fnmatch(s.id, p) for p in patterns)]
    if not chosen:
        raise UsageError(f"--only {args.only!r}: no scenario matches")
    rows, solved = [], {}
    t0 = time.perf_counter()
    for i, s in enumerate(chosen, 1):
        r = run_scenario(s, args.degree, args.level, args.hybrid_level, args.pressure_tol,
                         args.shear_tol, args.max_level, solved)
        rows.append(r)
        state = "ok" if r.hybrid_ok and r.verification_ok else "FAILED"
        print(f"[{i}/{len(chosen)}] {s.id}: {state}, dp {_fmt(r.dp)}, dtau {_fmt(r.dtau)}, "
              f"level {r.level}, {time.perf_counter() - t0:.0f} s", file=sys.stderr, flush=True)
    header = [
        "# hybrid.paper.stability.scenarios() through both methods", "",
        f"hybrid: ps4 (or the scenario's element) on mesh level {args.hybrid_level}; "
        f"verification: Lagrange P{args.degree} from level {args.level} (up to "
        f"{args.max_level} where the methods disagree), Nitsche gamma0 = {DEFAULT_GAMMA0:g}, "
        "theta = 1. "
        f"Agreement: max |d sigma_y/sigma_AV| <= {args.pressure_tol} over abs(x)/w <= 0.8 and "
        f"|d tau_xy/sigma_AV| <= {args.shear_tol} at (x, y)/w = {FIG7_POINT}. "
        f"Generated by `python -m verification.paper.catalogue` in "
        f"{time.perf_counter() - t0:.0f} s."]
    write_tables(rows, out, header)
    print(f"wrote {out / STEM}.md and .csv", file=sys.stderr)
    return 0 if all(r.hybrid_ok and r.verification_ok for r in rows) else 1


def main(argv=None) -> int:
    p = Parser(prog="python -m verification.paper.catalogue", description=__doc__,
                formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(p)
    add_common_arguments(p)
    return run_catalogue(p.parse_args(argv))


if __name__ == "__main__":
    sys.exit(run_command(main))
