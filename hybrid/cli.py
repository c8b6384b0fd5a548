"""Command-line interface: ``python -m hybrid {list,solve,sweep,pin,open-hole,two-pin,example}``.

Exit codes: 0 success, 1 a solve failed (one line on stderr per failed case), 2 a usage
error (bad option, unreadable file, invalid case). Tracebacks only with ``--debug``.
Outputs ``<name>.json`` (and ``.vtu``) are written through :mod:`hybrid.output` (atomic, one
naming rule, keyed by case key and method); a file that holds another case is not overwritten
unless ``--force`` is given, and this is checked before the solve. A mesh too large for the
memory, and ``mpirun`` without ``sweep --mpi``, are refused before meshing. Ctrl-C: exit 130.
A closed stdout (``python -m hybrid list | head -1``): exit 141, nothing printed. ``solve`` and
``pin`` show ``step k/n`` on stderr while a history of over 10 steps solves, if stderr is a
terminal.
"""
from __future__ import annotations

import argparse
import dataclasses
import fnmatch
import os
import sys
import textwrap
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from .contact import ConvergenceError
from .linalg import Backend
from .materials import MaterialReading, Plane, paper_material
from .output import (HYBRID_METHOD, OutputError, claim, closed_stdout, flushed, output_path,
                     prepare_folder)
from .paper.cases import PAPER_ROWS, paper_case, paper_case_ids
from .scenes import SCENES
from .scenes.open_hole import OpenHoleCase
from .scenes.pin import PinCase
from .scenes.punch import PunchCase
from .scenes.two_pin import TwoPinCase

__all__ = ["main", "load_case_file", "case_file", "load_pin_file", "pin_case_from_dict",
           "UsageError", "estimated_dofs", "available_memory"]

class UsageError(ValueError):
    """Bad command-line input (exit code 2)."""


#: What a failed solve raises (exit code 1): ConvergenceError, ValueError (e.g. an inverted
#: element, no contact), LinAlgError (a structure that is not supported), ArithmeticError,
#: MemoryError (a mesh larger than the memory estimate said).
_SOLVE_ERRORS = (ValueError, ConvergenceError, np.linalg.LinAlgError, ArithmeticError,
                 MemoryError)


class OutOfRangeError(ValueError):
    """A result outside the model's validity range under ``--strict`` (exit code 1)."""


def _in_range(res, strict: bool):
    """``res``, after a ``warning:`` line on stderr per validity-range warning
    (:meth:`hybrid.results.Result.validity`); under ``strict`` any warning fails the case."""
    warnings = res.validity()["warnings"]
    for w in warnings:
        print(f"warning: {res.case.name or 'case'}: {w}", file=sys.stderr)
    if strict and warnings:
        raise OutOfRangeError(f"{len(warnings)} warning(s): outside the model's validity range "
                              "(--strict)")
    return res


def _merge(base: dict, override: dict) -> dict:
    """``base`` with the tables of ``override`` merged in; a load history (``steps``)
    replaces the base's load instead of merging with it."""
    out = dict(base)
    for k, v in override.items():
        nested = isinstance(v, dict) and isinstance(out.get(k), dict) and "steps" not in v
        out[k] = _merge(out[k], v) if nested else v
    return out


def _read_toml(path) -> dict:
    try:
        import tomllib
    except ModuleNotFoundError:  # Python < 3.11
        import tomli as tomllib
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"case file {str(path)!r} " + ("is a directory" if path.is_dir() else
                                                         "does not exist"))
    try:
        with open(path, "rb") as fh:
            return tomllib.load(fh)
    except UnicodeDecodeError as exc:
        raise UsageError(f"cannot read case file {str(path)!r}: not UTF-8 text "
                         f"(byte {exc.start})") from None
    except (OSError, tomllib.TOMLDecodeError) as exc:
        raise UsageError(f"cannot read case file {str(path)!r}: {exc}") from None


#: What an empty case file of each scene should give.
_NEEDS = {"punch": 'base = "T2-09" or a [block] table', "pin": 'plate_row = "T1-08" or a [plate] table',
          "open_hole": 'plate_row = "T1-08", a [plate] or a [laminate] table',
          "two_pin": 'plate_row = "T1-08" or a [plate] table'}


def _scene_data(path, scene: str) -> dict:
    """The TOML data of ``path`` for ``scene``; an empty file, or one with keys that ``scene``
    does not have but another registered scene has all of, is refused, saying which scene
    it is for (other unknown keys are left to the case's own check, which names them)."""
    data = _read_toml(path)
    if not data:
        raise UsageError(f"case file {str(path)!r} is empty: give {_NEEDS[scene]}")
    foreign = [k for k in data if k not in SCENES[scene].keys]
    fits = [o for o in SCENES.values() if o.name != scene and set(data) <= o.keys]
    if foreign and fits:
        names = ", ".join(o.name for o in fits[:-1]) + (" or " if len(fits) > 1 else "") + fits[-1].name
        more = f" (or {', '.join(o.command for o in fits[1:])})" if len(fits) > 1 else ""
        raise UsageError(f"case file {str(path)!r} is a {names} case file ({', '.join(foreign)}): "
                         f"run it with `python -m hybrid {fits[0].command} --file`{more}")
    return data


def load_case_file(path: str | Path) -> PunchCase:
    """Read a TOML case file (see ``python -m hybrid example``); unknown keys are errors, and
    every error names the file."""
    data = _scene_data(path, "punch")
    try:
        base_id = data.pop("base", None)
        if base_id is None:
            extra = sorted({"reading", "angle"} & set(data))
            if extra:
                raise ValueError(f"{' and '.join(extra)} apply to a base paper case "
                                 "(base = \"T2-09\"); without one, give the fiber angle in the "
                                 "[block] table")
            return PunchCase.from_dict(data)
        reading = data.pop("reading", MaterialReading.INDENTATION_AXIS_1.value)
        angle = data.pop("angle", 0.0)
        return PunchCase.from_dict(_merge(paper_case(base_id, reading, angle).to_dict(), data))
    except (ValueError, TypeError) as exc:
        raise UsageError(f"{path}: {exc}") from None


def _plate_from_row(row_id: str, reading, angle, plane):
    """The plate of a pin case from a paper table row (a ply with its fibers along x)."""
    if row_id not in PAPER_ROWS:
        raise ValueError(f"unknown paper row {row_id!r} for the plate; ids are T1-01 .. T2-17")
    row = PAPER_ROWS[row_id]
    mat = paper_material(row.Ey, row.G, row.nu, row.isotropic, reading, angle)
    return dataclasses.replace(mat, plane=Plane(plane))


def pin_case_from_dict(data: dict, cls=PinCase):
    """A :class:`PinCase` (or another plate scene's ``cls``, e.g. :class:`OpenHoleCase`) from
    the plain data of a TOML file: its fields, or ``plate_row`` (a paper table row) with
    ``reading``, ``angle`` and ``plane`` instead of a [plate] table."""
    data = dict(data)
    row = data.pop("plate_row", None)
    extra = {k: data.pop(k) for k in ("reading", "angle", "plane") if k in data}
    if row is None:
        if extra:
            raise ValueError(f"{' and '.join(sorted(extra))} apply to plate_row; give them in the "
                             "[plate] table instead")
        return cls.from_dict(data)
    if "plate" in data:
        raise ValueError("give plate_row or a [plate] table, not both")
    plate = _plate_from_row(row, extra.get("reading", MaterialReading.INDENTATION_AXIS_1),
                            extra.get("angle", 0.0), extra.get("plane", Plane.STRESS))
    return cls.from_dict({**data, "plate": plate.to_dict()})


def load_pin_file(path: str | Path, plate_options: dict | None = None, scene: str = "pin"):
    """Read a TOML pin case (see ``python -m hybrid example --scene pin``), or with ``scene``
    "open_hole" an open-hole case; errors name the file.

    ``plate_options``: ``plate`` (a paper row), ``plane``, ``reading``, ``angle`` overriding
    the file's ``plate_row``, ``plane``, ``reading``, ``angle`` (``plate`` replaces a [plate]
    table too; the others need a plate row)."""
    data = _scene_data(path, scene)
    given = dict(plate_options or {})
    if "plate" in given:
        data.pop("plate", None)
        data["plate_row"] = given.pop("plate")
    if given and "plate_row" not in data:
        raise UsageError(f"--{next(iter(given))} applies to a plate row (plate_row or --plate), "
                         f"but {str(path)!r} gives a [plate] table: set it there")
    data.update(given)
    try:
        return pin_case_from_dict(data, SCENES[scene].case)
    except (ValueError, TypeError) as exc:
        raise UsageError(f"{path}: {exc}") from None


def _pin_summary(res) -> str:
    """One line for the case, then the load steps if the load is a history."""
    pk = res.hole.peaks()
    st = res.stats
    head = (f"{res.case.name or 'pin'}: dofs {st['dofs']}, pairs {st['pairs']}, bearing stress "
            f"{res.bearing_stress:.5g} (stress units), contact half-angle "
            f"{res.contact_half_angle:.2f} deg, peak sigma_rr {pk['sigma_rr']['value']:.4f} at "
            f"{pk['sigma_rr']['theta']:.1f} deg, peak |tau_rt| {abs(pk['tau_rt']['value']):.4f} at "
            f"{pk['tau_rt']['theta']:.1f} deg, peak sigma_tt {pk['sigma_tt']['value']:.4f} at "
            f"{pk['sigma_tt']['theta']:.1f} deg (/ bearing stress), "
            f"{_states(res.pair_states, 'theta = 0')}, {st['increments']} increments, "
            f"{st['time_total']:.3f} s")
    return _with_steps(head, res, lambda step: f"pin u = {_pair(step.pin_u)}, "
                                               f"F = {_pair(step.pin_force)}")


#: Options of ``hybrid pin`` that choose the plate, and their defaults without --file (with
#: --file they override the file's plate_row, plane, reading, angle).
_PLATE_OPTIONS = {"plate": "T1-08", "plane": Plane.STRESS.value,
                  "reading": MaterialReading.INDENTATION_AXIS_1.value, "angle": 0.0}


def _plate_case_from_args(args, scene: str, default: Callable, keys: tuple[str, ...]):
    """The case of a plate scene's command line: ``--file`` (its plate overridden by the plate
    options) or ``default(plate, row)`` for the paper row of ``--plate``, then the ``keys``
    given as options (lists as tuples), ``--name``, ``--level`` and a ``--bearing-stress``
    (force control) where the scene has it."""
    try:
        plate_options = {k: getattr(args, k) for k in _PLATE_OPTIONS if getattr(args, k) is not None}
        if args.file:
            case = load_pin_file(args.file, plate_options, scene)
        else:
            opts = {**_PLATE_OPTIONS, **plate_options}
            case = default(_plate_from_row(opts["plate"], opts["reading"], opts["angle"],
                                           opts["plane"]), opts["plate"])
        changes = {k: (tuple(v) if isinstance(v, list) else v) for k in keys + ("name",)
                   if (v := getattr(args, k)) is not None}
        if getattr(args, "bearing_stress", None) is not None:
            changes["load"] = {"control": "force", "value": args.bearing_stress}
        if args.level is not None:
            changes["mesh"] = {"level": args.level}
        return case.with_(**changes)
    except UsageError:
        raise
    except (ValueError, TypeError) as exc:
        raise UsageError(str(exc)) from None


def _pin_from_args(args) -> PinCase:
    return _plate_case_from_args(
        args, "pin", lambda plate, row: PinCase(plate=plate, name=f"pin-{row}"),
        ("radius", "clearance", "mu", "width", "edge_distance", "length"))


#: The bypass of ``hybrid open-hole`` on a paper row without --file: 10^4 psi in the paper's
#: unit (10^6 psi), a strain of ~1e-3 at the hole.
_PAPER_BYPASS = 0.01


def _open_hole_from_args(args) -> OpenHoleCase:
    return _plate_case_from_args(
        args, "open_hole", lambda plate, row: OpenHoleCase(plate=plate, bypass=_PAPER_BYPASS,
                                                           name=f"open-hole-{row}"),
        ("radius", "width", "length", "bypass"))


def _two_pin_from_args(args) -> TwoPinCase:
    return _plate_case_from_args(
        args, "two_pin", lambda plate, row: TwoPinCase(plate=plate, name=f"two-pin-{row}"),
        ("pitch", "clearance", "mu"))


def _two_pin_summary(res) -> str:
    st, link = res.stats, res.channels["link_x"]
    holes = "; ".join(
        f"hole {k + 1}: share {share:.4f}, bearing stress {sb:.5g}, contact arc "
        f"({h.contact_arc[0]:.2f}, {h.contact_arc[1]:.2f}) deg, peak sigma_tt "
        f"{h.sigma_tt.max():.4f}, {_states(h.pair_states)}"
        for k, (share, sb, h) in enumerate(zip(res.load_share, res.bearing_stress, res.holes)))
    return (f"{res.case.name or 'two pins'}: dofs {st['dofs']}, pairs {st['pairs']}, link u "
            f"{link.u:.5g}, F {link.F:.5g}, mean bearing stress {res.mean_bearing_stress:.5g} "
            f"(stresses / it); {holes}; {st['increments']} increments, {st['time_total']:.3f} s")


def _open_hole_summary(res) -> str:
    st = res.stats
    return (f"{res.case.name or 'open hole'}: dofs {st['dofs']}, bypass {res.bypass:.5g} (stress "
            f"units), K_T {res.kt:.4f} at {res.kt_theta:.1f} deg (gross; net {res.kt_net:.4f}), "
            f"largest |sigma_rr|, |tau_rt| on the free edge {np.abs(res.hole.sigma_rr).max():.2g}, "
            f"{np.abs(res.hole.tau_rt).max():.2g} (/ bypass), {st['time_total']:.3f} s")


#: What the state strings of the summaries mean (one character per contact pair).
STATES_LEGEND = "| stick, ~ slip, o open"
#: Histories longer than this print their first and last steps only.
_MAX_STEP_LINES = 10


def _states(pair_states, origin: str = "") -> str:
    """``states [|||~~o]``, one character per pair; with the legend and where the pairs start
    (``origin``, e.g. ``x = 0``) if it is given."""
    chars = "".join({"OPEN": "o", "STICK": "|", "SLIP": "~"}[p.name] for p in pair_states)
    return f"states ({STATES_LEGEND}; from {origin}) [{chars}]" if origin else f"states [{chars}]"


def _pair(v) -> str:
    return f"({v[0]:.4g}, {v[1]:.4g})"


def _progress():
    """A progress line for the load steps of a long history (over :data:`_MAX_STEP_LINES`
    steps, whose summary skips steps): ``step k/n`` rewritten with ``\\r`` on stderr, a
    newline after the last step; None if stderr is not a terminal (no ``\\r`` lines in logs
    and pipes)."""
    if not sys.stderr.isatty():
        return None

    def show(k: int, n: int) -> None:
        if n > _MAX_STEP_LINES:
            sys.stderr.write(f"\rstep {k}/{n}" + ("\n" if k == n else ""))
            sys.stderr.flush()
    return show


def _with_steps(head: str, res, describe) -> str:
    """``head`` and, for a history, one line per load step (``describe(step)``: the scene's
    driver state); a long history shows its first and last steps only."""
    if len(res.steps) == 1:
        return head
    lines = [head]
    n, keep = len(res.steps), _MAX_STEP_LINES // 2 - 2
    for i, (step, spec) in enumerate(zip(res.steps, res.case.history), 1):
        if n > _MAX_STEP_LINES and keep < i <= n - keep:
            if i == keep + 1:
                lines.append(f"  ... steps {i} to {n - keep} ({n - 2 * keep} steps): see the "
                             "JSON output")
            continue
        lines.append(f"  step {i} ({spec.control.value} {spec.normal:.4g}, {spec.tangential:.4g}):"
                     f" {describe(step)}, {_states(step.pair_states)}")
    return "\n".join(lines)


def _summary(res) -> str:
    """One line for the case, then the load steps if the load is a history."""
    st = res.stats
    head = (f"{res.case.name or 'case'}: dofs {st['dofs']}, pairs {st['pairs']}, sigma_AV = "
            f"{res.sigma_av:.5g} (stress units), slide fraction {res.slide_fraction:.4f} (100 "
            f"slide/stick {res.paper_ratio:.3g}), "
            f"{_states(res.pair_states, 'x = -w' if res.case.full_model else 'x = 0')}, "
            f"{st['increments']} increments, {st['iterations']} iterations, "
            f"{st['time_total']:.3f} s")
    return _with_steps(head, res, lambda step: f"platen u = {_pair(step.platen_u)}, "
                                               f"F = {_pair(step.platen_force)}")


def case_file(path: str | Path, reading: str | None = None,
              angle: float | None = None) -> PunchCase:
    """The punch case of a ``--file`` (:func:`load_case_file`); the ``--reading`` and
    ``--angle`` of a paper case are refused (the file sets them)."""
    if angle is not None or reading is not None:
        raise UsageError("--angle and --reading apply to --case; with --file set `angle` and "
                         "`reading` (with `base`) in the file")
    return load_case_file(path)


def _case_from_args(args, case_id: str | None = None) -> PunchCase:
    if args.file:
        case = case_file(args.file, args.reading, args.angle)
    else:
        case = paper_case(case_id or args.case, args.reading or MaterialReading.INDENTATION_AXIS_1,
                          args.angle or 0.0)
    changes = {}
    if args.mu is not None:
        changes["mu"] = args.mu
    if args.level is not None:
        changes["mesh"] = {"level": args.level}
    if args.element is not None:
        changes.setdefault("mesh", {})["element"] = args.element
    if args.algorithm is not None:
        changes["solver"] = {"algorithm": args.algorithm}
    if getattr(args, "name", None) is not None:
        changes["name"] = args.name
    return case.with_(**changes)


def _cases(args, ids) -> list:
    """The cases the command line asks for; an invalid one is a usage error."""
    try:
        return [_case_from_args(args, cid) for cid in ids]
    except UsageError:
        raise
    except (ValueError, TypeError) as exc:
        raise UsageError(str(exc)) from None


#: dofs ~ a 4^level + b 2^level of each scene's half model (fitted to the meshes of levels 4
#: and 5; within 0.5 % from level 0: punch 822 ... 701380, pin 1638 ... 1417156; the two-pin
#: row's default geometry to levels 3 and 4, within 0.4 % from level 0: 3014 ... 657766),
#: twice that on the full model.
_DOF_FIT = {PunchCase: (680.7, 136.1), PinCase: (1375.6, 266.6), TwoPinCase: (2540.5, 463.2)}
#: Peak memory per dof (benchmarks/results/punch_timing.csv: MUMPS 2.0 kB at 1.17M and 2.8M
#: dofs, SuperLU 9.9 kB at 176k dofs) and the interpreter's own.
_BYTES_PER_DOF = {Backend.SUPERLU: 10e3, Backend.MUMPS: 2.1e3, Backend.AUTO: 2.1e3}
_BASE_BYTES = 100e6


def estimated_dofs(case) -> float:
    """The number of dofs of ``case``'s mesh, from its level and model alone (no meshing; the
    open hole's also from its plate's size)."""
    if isinstance(case, OpenHoleCase):
        return float(case.estimated_dofs())
    a, b = _DOF_FIT[type(case)]
    level = case.mesh.level
    return (a * 4.0 ** level + b * 2.0 ** level) * (2.0 if case.full_model else 1.0)


def available_memory() -> float:
    """Bytes of memory available: MemAvailable of /proc/meminfo, else the physical memory."""
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:
        pass
    return float(os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))


def _check_memory(case) -> None:
    """Refuse a case whose estimated peak memory exceeds the available memory."""
    dofs = estimated_dofs(case)
    need = _BASE_BYTES + _BYTES_PER_DOF[case.solver.backend] * dofs
    have = available_memory()
    if need > have:
        raise UsageError(f"{case.name or 'case'}: mesh level {case.mesh.level} has an estimated "
                         f"{dofs / 1e6:.3g}M dofs needing ~{need / 1e9:.1f} GB of memory, "
                         f"{have / 1e9:.1f} GB available; choose a lower --level")


def _mpi_ranks() -> int:
    """The number of ranks mpirun started this process among (1 outside mpirun)."""
    for var in ("OMPI_COMM_WORLD_SIZE", "PMI_SIZE"):
        if os.environ.get(var, "").isdigit():
            return int(os.environ[var])
    return 1


def _claims(cases, out: Path | None, force: bool) -> list:
    """The JSON path of each case in ``out`` (None without ``out``), claimed before any solve;
    two cases of one run under one name are refused too."""
    if out is None:
        return [None] * len(cases)
    prepare_folder(out)
    paths = [claim(output_path(out, c.name, c.key(), HYBRID_METHOD), c.key(), HYBRID_METHOD, force)
             for c in cases]
    if len(set(paths)) < len(paths):
        raise OutputError(f"two cases of this run would write the same file in {out}")
    return paths


def _checked_claims(cases, out: Path | None, force: bool) -> list:
    """The cases' memory checked (:func:`_check_memory`) and their outputs claimed
    (:func:`_claims`): everything that can refuse a run before it solves anything."""
    for case in cases:
        _check_memory(case)
    return _claims(cases, out, force)


def _write(res, path: Path, vtu: bool, force: bool) -> None:
    res.to_json(path)
    stale = path.with_suffix(".vtu")
    if vtu:
        res.write_vtu(stale)
    elif stale.exists() and force:
        stale.unlink()            # it belonged to the case this JSON replaced


def _solve_all(cases, paths, solve, vtu, force, report) -> list[tuple[str, str]]:
    """Solve each case, write it to its path (if any), report progress; returns (case name,
    error) of the failures."""
    failed = []
    for case, path in zip(cases, paths):
        try:
            res = solve(case)
            if path:
                _write(res, path, vtu, force)
            report(case, res, None)
        except (*_SOLVE_ERRORS, OSError) as exc:
            failed.append((case.name, f"{type(exc).__name__}: {exc}"))
            report(case, None, failed[-1][1])
    return failed


def _line(case, res, error) -> str:
    if error:
        return f"{case.name}: FAILED {error}"
    return (f"{case.name}: sigma_AV = {res.sigma_av:.5g}, slide fraction {res.slide_fraction:.4f}, "
            f"{res.stats['increments']} increments, {res.stats['time_total']:.2f} s")


def _sweep_mpi(cases, solve, out, vtu, force) -> list[tuple[str, str]]:
    """Solve ``cases`` round-robin over the ranks of MPI.COMM_WORLD; rank 0 claims every
    output first (a refusal reaches every rank); each rank writes its own cases and reports
    progress; every rank learns every failure, so none waits forever."""
    from mpi4py import MPI

    from .output import on_root
    comm = MPI.COMM_WORLD
    paths = on_root(comm, lambda: _checked_claims(cases, out, force))
    mine = range(comm.rank, len(cases), comm.size)
    count = [0]

    def report(case, res, error):
        count[0] += 1
        sys.stderr.write(f"[rank {comm.rank}, {count[0]}/{len(mine)}] {_line(case, res, error)}\n")
        sys.stderr.flush()
    try:
        failed = _solve_all([cases[i] for i in mine], [paths[i] for i in mine], solve, vtu,
                            force, report)
    except Exception as exc:          # anything unexpected: still meet the other ranks
        failed = [(f"rank {comm.rank}", f"{type(exc).__name__}: {exc}")]
    failed = [f for part in comm.allgather(failed) for f in part]
    if comm.rank == 0:
        print(f"solved {len(cases) - len(failed)} of {len(cases)} cases on {comm.size} ranks"
              + (f"; wrote them to {out}/" if out else ""))
        _print_failures(failed)
    return failed


def _print_failures(failed) -> None:
    for name, error in failed:
        print(f"error: {name}: {error}", file=sys.stderr)


class HelpFormatter(argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter):
    """Help with each option's default once: none for options without one (None, False) or
    whose help already gives it; the description and epilog as written."""

    def _get_help_string(self, action) -> str:
        if action.default in (None, False) or "default" in (action.help or ""):
            return action.help or ""
        return super()._get_help_string(action)


#: The epilog of the commands that solve: what the summary line says.
_SUMMARY_HELP = (f"The summary's states: one character per contact pair, {STATES_LEGEND}.\n"
                 + textwrap.fill(
    "Stresses in the unit of the moduli (paper cases: 10^6 psi), lengths in the "
    "case's unit. Punch: sigma_AV = mean sigma_y on the punch top (< 0 pressing), "
    "slide fraction = slide length / contact width, 100 slide/stick = the paper's "
    "Table 2 column. Pin: angles in degrees from the load axis, hole stresses / "
    "bearing stress P / (2 R).", 79))


def _plate_arguments(q: argparse.ArgumentParser) -> None:
    """The options that choose a plate scene's plate (a paper table row, its reading, fiber
    angle and 2D idealisation); with --file they override the file's."""
    q.add_argument("--plate", help="paper table row for the plate material; overrides the "
                   f"file's plate_row or [plate] (default {_PLATE_OPTIONS['plate']})")
    q.add_argument("--reading", choices=[r.value for r in MaterialReading],
                   help="how the row's (Ey, G, nu) map to orthotropic constants; overrides the "
                        f"file's reading (default {_PLATE_OPTIONS['reading']})")
    q.add_argument("--angle", type=float, help="plate fiber angle in degrees; overrides the "
                                               "file's angle (default 0)")
    q.add_argument("--plane", choices=[p.value for p in Plane],
                   help="2D idealisation of plate and pin; overrides the file's plane (default "
                        f"{_PLATE_OPTIONS['plane']}: a thin laminate)")


def _output_arguments(q: argparse.ArgumentParser, what: str = "<name>.json") -> None:
    """What every solving command has: the output folder and its rules, --debug, --strict."""
    q.add_argument("--out", type=Path, help=f"folder for {what} (and .vtu)")
    q.add_argument("--vtu", action="store_true", help="also write a ParaView .vtu field file")
    q.add_argument("--force", action="store_true", help="overwrite output files of another case")
    q.add_argument("--debug", action="store_true", help="show tracebacks of errors")
    q.add_argument("--strict", action="store_true", help="fail outside the validity range")


def _punch_options(q: argparse.ArgumentParser) -> None:
    """The punch's options beyond the source (shared by ``solve`` and ``sweep``)."""
    q.add_argument("--reading", choices=[r.value for r in MaterialReading],
                   help="how the paper's (Ey, G, nu) map to orthotropic constants "
                        f"(default {MaterialReading.INDENTATION_AXIS_1.value})")
    q.add_argument("--angle", type=float, help="fiber angle in degrees (default 0)")
    q.add_argument("--mu", type=float, help="override the friction coefficient")
    q.add_argument("--level", type=int, help="override the mesh level (0 = paper-sized)")
    q.add_argument("--element", choices=["ps4", "q4"], help="override the element family")
    q.add_argument("--algorithm", choices=["incremental", "active-set"],
                   help="override the contact algorithm")
    _output_arguments(q, "<case>.json")


def _punch_arguments(q: argparse.ArgumentParser) -> None:
    src = q.add_mutually_exclusive_group(required=True)
    src.add_argument("--case", help="paper case id, e.g. T2-09")
    src.add_argument("--file", help="TOML case file (see `python -m hybrid example`)")
    q.add_argument("--name", help="override the case name (the output file stem)")
    _punch_options(q)


def _pin_arguments(q: argparse.ArgumentParser) -> None:
    q.add_argument("--file", help="TOML pin case (see `python -m hybrid example --scene pin`)")
    _plate_arguments(q)
    for name in ("radius", "clearance", "mu", "width", "edge-distance", "length", "bearing-stress"):
        q.add_argument(f"--{name}", type=float, help=f"override the {name.replace('-', ' ')}")
    q.add_argument("--level", type=int, help="override the mesh level")
    q.add_argument("--name", help="override the case name (the output file stem; default "
                                  "pin-<plate>)")
    _output_arguments(q)


def _open_hole_arguments(q: argparse.ArgumentParser) -> None:
    q.add_argument("--file", help="TOML open-hole case (see `python -m hybrid example --scene "
                                  "open_hole`)")
    _plate_arguments(q)
    for name in ("radius", "width", "length", "bypass"):
        q.add_argument(f"--{name}", type=float, help=f"override the {name}"
                       + (f" (remote stress along x, tension > 0; default {_PAPER_BYPASS} on a paper "
                          "row without --file)" if name == "bypass" else ""))
    q.add_argument("--level", type=int, help="override the mesh level")
    q.add_argument("--name", help="override the case name (the output file stem)")
    _output_arguments(q)


def _two_pin_arguments(q: argparse.ArgumentParser) -> None:
    q.add_argument("--file", help="TOML two-pin case (see `python -m hybrid example --scene "
                                  "two_pin`)")
    _plate_arguments(q)
    q.add_argument("--pitch", type=float, help="override the pitch")
    for name in ("clearance", "mu"):
        q.add_argument(f"--{name}", type=float, nargs=2, metavar=("HOLE1", "HOLE2"),
                       help=f"override the {name} of each hole")
    q.add_argument("--bearing-stress", type=float,
                   help="override the load: the mean bearing stress P / (4 R), force control")
    q.add_argument("--level", type=int, help="override the mesh level")
    q.add_argument("--name", help="override the case name (the output file stem)")
    _output_arguments(q)


@dataclass(frozen=True)
class _Command:
    """The command line of one scene of :data:`hybrid.scenes.SCENES`: its own ``arguments``,
    the case ``from_args``, the one-line ``summary`` of a result, whether its solver takes a
    ``progress`` callback, and the ``epilog`` of its help."""

    arguments: Callable[[argparse.ArgumentParser], None]
    from_args: Callable
    summary: Callable
    progress: bool = True
    epilog: str | None = None


def _punch_from_args(args) -> PunchCase:
    return _cases(args, [None])[0]


#: One entry per registered scene (tests/test_cli.py checks that none is missing).
_COMMANDS = {
    "punch": _Command(_punch_arguments, _punch_from_args, _summary, epilog=_SUMMARY_HELP),
    "pin": _Command(_pin_arguments, _pin_from_args, _pin_summary, epilog=_SUMMARY_HELP),
    "open_hole": _Command(_open_hole_arguments, _open_hole_from_args, _open_hole_summary,
                          progress=False),
    "two_pin": _Command(_two_pin_arguments, _two_pin_from_args, _two_pin_summary,
                        epilog=_SUMMARY_HELP),
}


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m hybrid",
        description="Hybrid-stress FE contact solver for fiber composites (plane strain or "
                    "stress, Coulomb friction):\none sub-command per scene ("
                    + ", ".join(s.command for s in SCENES.values()) + ").",
        epilog="Examples:\n  python -m hybrid list\n  python -m hybrid solve --case T2-09 --out results/\n"
               "  python -m hybrid pin --plate T1-08 --clearance 0.01 --mu 0.2 --out results/\n"
               "  python -m hybrid solve --file my_case.toml --vtu --out results/\n"
               "  python -m hybrid sweep --cases 'T2-*' --level 2 --out results/\n"
               "  python -m hybrid example --scene pin > my_pin.toml",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list the paper's 30 cases (Tables 1-2; moduli in 10^6 psi)")
    ex = sub.add_parser("example", help="print a commented TOML case file to start from")
    ex.add_argument("--scene", choices=sorted(SCENES), default="punch")
    for name, scene in SCENES.items():
        cmd = _COMMANDS[name]
        q = sub.add_parser(scene.command, help=f"solve {scene.description}",
                           formatter_class=HelpFormatter, epilog=cmd.epilog,
                           aliases=[name] if name != scene.command.replace("-", "_") else [])
        q.set_defaults(solve_scene=name)
        cmd.arguments(q)
    q = sub.add_parser("sweep", help="solve several paper cases (punch)",
                       formatter_class=HelpFormatter, epilog=_SUMMARY_HELP)
    q.add_argument("--cases", default="*", help="glob over case ids, e.g. 'T2-*'")
    q.add_argument("--mpi", action="store_true",
                   help="distribute the cases over MPI ranks (mpi4py); run as "
                        "`mpirun -n N python -m hybrid sweep --mpi ...`")
    q.set_defaults(file=None)
    _punch_options(q)
    return p


def _run(args) -> int:
    if args.command == "list":
        print("id     material     moduli in 10^6 psi (E_x = 30), Poisson ratio, friction; "
              "Table 2: the paper's 100 slide/stick")
        for cid, row in PAPER_ROWS.items():
            extra = (f"  paper 100 slide/stick {row.paper_ratio_percent:.2f}"
                     if row.slide is not None else "")
            kind = "isotropic  " if row.isotropic else "orthotropic"
            print(f"{cid}  {kind}  Ey={row.Ey:<5g} G={row.G:<6g} nu={row.nu:<4g} mu={row.mu:<4g}{extra}")
        return 0
    if args.command == "example":
        print(SCENES[args.scene].example.read_text(), end="")
        return 0
    ranks = _mpi_ranks()
    if ranks > 1 and not getattr(args, "mpi", False):
        raise UsageError(f"running under mpirun with {ranks} ranks, every rank would solve and "
                         "write every case: "
                         + ("add --mpi to share the cases out" if args.command == "sweep" else
                            f"`{args.command}` is serial; run it without mpirun"))
    if getattr(args, "solve_scene", None) is not None:
        cmd, solver = _COMMANDS[args.solve_scene], SCENES[args.solve_scene].solve
        case = cmd.from_args(args)
        path = _checked_claims([case], args.out, args.force)[0]
        res = _in_range(solver(case, progress=_progress()) if cmd.progress else solver(case),
                        args.strict)
        if path:
            _write(res, path, args.vtu, args.force)
        print(cmd.summary(res))
        return 0
    ids = [c for c in paper_case_ids() if fnmatch.fnmatch(c, args.cases)]
    if not ids:
        raise UsageError(f"no paper case matches {args.cases!r}; ids are T1-01 .. T2-17")
    cases = _cases(args, ids)

    def solve(case):
        return _in_range(SCENES["punch"].solve(case), args.strict)
    if args.mpi:
        failed = _sweep_mpi(cases, solve, args.out, args.vtu, args.force)
    else:
        t0 = time.perf_counter()
        done = [0]

        def report(case, res, error):
            done[0] += 1
            print(f"[{done[0]}/{len(cases)} {time.perf_counter() - t0:6.1f} s] "
                  f"{_line(case, res, error)}", flush=True)
        paths = _checked_claims(cases, args.out, args.force)
        failed = _solve_all(cases, paths, solve, args.vtu, args.force, report)
        print(f"solved {len(cases) - len(failed)} of {len(cases)} cases"
              + (f"; results in {args.out}/" if args.out else " (no --out: nothing written)"))
        _print_failures(failed)
    return 1 if failed else 0


def main(argv: list[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    try:
        return flushed(_main, argv)
    except BrokenPipeError:
        return closed_stdout()


def _main(argv: list[str] | None) -> int:
    args = _parser().parse_args(argv)
    debug = getattr(args, "debug", False)
    try:
        return _run(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except (UsageError, OutputError) as exc:
        if debug:
            traceback.print_exc()
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except _SOLVE_ERRORS as exc:
        if debug:
            traceback.print_exc()
        print(f"error: the solve failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    except BrokenPipeError:        # stdout closed: main ends quietly
        raise
    except OSError as exc:         # a write that failed after the solve
        if debug:
            traceback.print_exc()
        print(f"error: {exc}", file=sys.stderr)
        return 1
