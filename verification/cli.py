"""Command line: ``python -m verification {solve,pin,open-hole,two-pin,catalogue} ...``: one
sub-command per scene of :data:`verification.scenes.SCENES` (hybrid's commands), and ``catalogue``.

``solve`` works under ``mpirun -n N``; rank 0 writes ``DIR/<stem>.fenicsx-p<k>-l<l>.json``
(``meta`` and the surface arrays, scalars, options and stats of
:class:`verification.VerificationResult`) and prints a summary. The case is a paper case id,
a JSON file of ``PunchCase.to_dict()`` (``--case``) or hybrid's TOML form (``--file``, ``python
-m hybrid example``). ``pin`` does the same for a pin case read from hybrid's TOML form
(``python -m hybrid example --scene pin``; :class:`verification.PinVerificationResult`),
``open-hole`` for an open-hole case (``python -m hybrid example --scene open_hole``;
:class:`verification.OpenHoleVerificationResult`; options ``--degree`` (default 2) and
``--level``), ``two-pin`` for a two-pin row (``python -m hybrid example --scene two_pin``;
:class:`verification.TwoPinVerificationResult`; ``--degree`` default 2, ``--level`` default 0).
Outputs go through :mod:`hybrid.output`, as hybrid's: one naming rule (the method suffix keeps
them apart from hybrid's ``<stem>.json``), atomic writes, and a file holding another case or
method, or the same case solved with other options (``meta.options_key``: every solver and
mesh option, ``--theta``, ``--gamma0``, ``--delta``, ``--steps``, ``--strategy``, ``--h-min``,
``--ratio``, ``--stick``, ``--mixed``; the file name holds only degree, level and cell) is not
overwritten without ``--force`` (or another ``--name``); the output is checked before the solve, on rank
0, and a refusal reaches every rank.
``catalogue`` runs :mod:`verification.paper.catalogue`.

Errors are one line on stderr (``error: ...``), no traceback unless ``--debug``: exit code 2
for usage errors (bad arguments, an unknown case, a missing case file, an invalid value, a
case verification does not support, an output path that is a file or not writable, an output
file of another case), 1 for a solve that failed. ``--verbose`` shows the Newton iterations
and the JIT compiler's build lines. A closed stdout (``... | head -1``): exit 141, nothing
printed (:func:`hybrid.output.closed_stdout`).
"""
from __future__ import annotations

import argparse
import json
import math
import os

from hybrid.output import claim, fenicsx_method, on_root, output_path, prepare_folder

from ._cli_base import Parser, UsageError, add_common_arguments, run_command

__all__ = ["main", "run", "Parser", "UsageError", "add_common_arguments"]


def _punch_arguments(s: argparse.ArgumentParser) -> None:
    src = s.add_mutually_exclusive_group(required=True)
    src.add_argument("--case", help="a paper case id (T1-01 ... T2-17) or a JSON file of "
                                    "PunchCase.to_dict()")
    src.add_argument("--file", help="TOML case file, as for `python -m hybrid solve --file` "
                                    "(its mesh is ignored)")
    s.add_argument("--reading", default=None, help="material reading of a paper case "
                   "(indentation-axis-1 or fiber-along-y)")
    s.add_argument("--angle", type=float, default=None,
                   help="fiber angle of a paper case (degrees; default 0)")
    s.add_argument("--mu", type=float, default=None, help="override the friction coefficient "
                   "('inf' = bonded)")
    s.add_argument("--delta", type=float, default=None, help="override the platen displacement")
    s.add_argument("--degree", type=int, default=1, choices=(1, 2))
    s.add_argument("--level", type=int, default=1)
    s.add_argument("--cell", default="quad", choices=("quad", "triangle"))
    s.add_argument("--h-min", type=float, default=None, help="smallest cell size / w at level 0")
    s.add_argument("--ratio", type=float, default=None, help="mesh grading ratio")
    s.add_argument("--gamma0", type=float, default=None)
    s.add_argument("--theta", type=float, default=1.0, choices=(1.0, 0.0, -1.0))
    s.add_argument("--steps", type=int, default=None)
    s.add_argument("--strategy", default="auto",
                   choices=("auto", "newton", "continuation", "fixed-point"),
                   help="friction strategy (see verification.nonlinear)")
    s.add_argument("--stick", action="store_true",
                   help="with mu = inf: unilateral contact with full stick instead of a tied interface")
    s.add_argument("--mixed", action="store_true",
                   help="Taylor-Hood P2-P1 displacement-pressure elements (--degree 2, isotropic "
                        "bodies): no volumetric locking as nu -> 0.5")
    add_output_arguments(s)
    s.add_argument("--xdmf", action="store_true", help="also write the fields as XDMF")
    add_common_arguments(s)


def _plate_arguments(command: str, degree: int, level: int, level_help: str,
                     overrides: tuple = ()):
    """The arguments of a plate scene's sub-command ``command`` (hybrid's): ``--file`` (the
    TOML case), ``--degree``, ``--level`` with these defaults, the output options, and
    ``overrides``: ``(option, help)`` pairs of float options replacing the file's values."""
    def add(p: argparse.ArgumentParser) -> None:
        p.add_argument("--file", required=True, help=f"TOML {command} case, as for `python -m "
                                                     f"hybrid {command} --file` (its mesh is "
                                                     "ignored)")
        for option, text in overrides:
            p.add_argument(option, type=float, default=None, help=text)
        p.add_argument("--degree", type=int, default=degree, choices=(1, 2))
        p.add_argument("--level", type=int, default=level, help=level_help)
        add_output_arguments(p)
        add_common_arguments(p)
    return add


def _parser() -> argparse.ArgumentParser:
    from .scenes import SCENES
    p = Parser(prog="python -m verification",
               description="dolfinx (Nitsche contact) cross-check of hybrid's scenes")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for scene in SCENES.values():     # one sub-command per registered scene
        _ARGUMENTS[scene.name](sub.add_parser(scene.command, help=scene.description))
    c = sub.add_parser("catalogue", help="hybrid.paper.stability.scenarios() through both methods")
    from .paper.catalogue import add_arguments
    add_arguments(c)
    add_common_arguments(c)
    return p


def add_output_arguments(p: argparse.ArgumentParser) -> None:
    """``--out``, ``--name`` and ``--force`` of a command that writes one result."""
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--name", default=None, help="case name for the output file stem "
                   "(default: the case's name; <stem>.fenicsx-p<degree>-l<level>.json)")
    p.add_argument("--force", action="store_true",
                   help="overwrite an output file that holds another case or method, or the "
                        "same case solved with other options")


def _claim_output(args, case, method: str, options_key: str, comm):
    """``case`` renamed by ``--name`` and its JSON path for ``method`` and ``options_key``
    (the solve's ``meta.options_key``), checked before the solve on rank 0 of ``comm`` (the
    folder writable, no file of another case or other options in the way); every rank gets
    the path or the error."""
    case = case if args.name is None else case.with_(name=args.name)
    return case, on_root(comm, lambda: claim(output_path(prepare_folder(args.out), case.name,
                                                         case.key(), method),
                                             case.key(), method, args.force, options_key))


def _case(args):
    import hybrid
    from hybrid.cli import case_file
    src = args.case
    if args.file:
        case = case_file(args.file, args.reading, args.angle)
    elif os.path.isfile(src):
        try:
            with open(src) as f:
                case = hybrid.PunchCase.from_dict(json.load(f))
        except json.JSONDecodeError as exc:
            raise UsageError(f"--case {src}: not a JSON case file ({exc})") from None
    elif src.endswith(".json") or os.sep in src:
        raise UsageError(f"--case {src}: no such file")
    else:
        if src not in hybrid.paper_case_ids():
            raise UsageError(f"--case {src}: not a paper case id (T1-01 ... T1-13, T2-01 ... "
                             "T2-17) and not a JSON file")
        kw = {"angle": args.angle or 0.0}
        if args.reading:
            kw["reading"] = args.reading
        case = hybrid.paper_case(src, **kw)
    if args.mu is not None:
        case = case.with_(mu=args.mu)
    return case


def _solve(args) -> int:
    from mpi4py import MPI

    from . import check_supported, solve_punch
    from .scenes.punch import punch_options_key, resolve_options
    comm = MPI.COMM_WORLD
    case = _case(args)
    check_supported(case)
    mesh = {"level": args.level, "cell": args.cell}
    if args.h_min is not None:
        mesh["h_min"] = args.h_min
    if args.ratio is not None:
        mesh["ratio"] = args.ratio
    opts = {"degree": args.degree, "theta": args.theta, "steps": args.steps,
            "strategy": args.strategy, "stick": args.stick, "mixed": args.mixed}
    if args.gamma0 is not None:
        opts["gamma0"] = args.gamma0
    opts, mesh = resolve_options(opts, mesh, {})
    case, path = _claim_output(args, case, fenicsx_method(
        args.degree, args.level, "" if args.cell == "quad" else args.cell),
        punch_options_key(opts, mesh, args.delta), comm)
    res = solve_punch(case, opts, mesh, delta=args.delta, comm=comm)
    if comm.rank == 0:
        res.to_json(path)
        st = res.stats
        mu = "inf" if math.isinf(case.mu) else f"{case.mu:g}"
        print(f"{case.name or case.key()}: mu={mu} degree={args.degree} level={args.level} "
              f"cell={args.cell} ranks={comm.size} dofs={st['dofs']} newton={st['newton_iterations']} "
              f"sigma_av={res.sigma_av:.6e} contact/reaction-1={res.contact_force / res.reaction - 1:.1e} "
              f"slip={res.slip_fraction:.4f} time={st['time_total']:.1f}s -> {path}")
    if args.xdmf:
        from .scenes.punch import write_xdmf
        write_xdmf(res, str(path.with_suffix(".xdmf")))
    return 0


def _plate_scene(args, scene: str, options_key: str, solve, describe, overrides=(),
                 contact: bool = True) -> int:
    """Run a plate scene's sub-command: its --file read by hybrid's reader (the options named
    in ``overrides`` replace the file's), checked, claimed, ``solve(case, comm)``d, written and
    summarised on rank 0 (``describe(res, comm)``: the scene's part of the line)."""
    from mpi4py import MPI

    from hybrid.cli import load_pin_file

    from . import check_supported
    comm = MPI.COMM_WORLD
    if not os.path.isfile(args.file):
        raise UsageError(f"--file {args.file}: no such file")
    case = load_pin_file(args.file, scene=scene)
    case = case.with_(**{k: getattr(args, k) for k in overrides if getattr(args, k) is not None})
    check_supported(case)
    case, path = _claim_output(args, case, fenicsx_method(args.degree, args.level, contact=contact),
                               options_key, comm)
    res = solve(case, comm)
    if comm.rank == 0:
        res.to_json(path)
        print(f"{case.name or case.key()}: degree={args.degree} level={args.level} "
              f"{describe(res, comm)} time={res.stats['time_total']:.1f}s -> {path}")
    return 0


def _pin(args) -> int:
    from . import NitscheOptions, solve_pin
    from .scenes.pin import pin_options_key
    opts = NitscheOptions(degree=args.degree)

    def describe(res, comm):
        st = res.stats
        return (f"ranks={comm.size} dofs={st['dofs']} newton={st['newton_iterations']} "
                f"bearing={res.bearing_stress:.6e} half-angle={res.contact_half_angle:.2f} deg "
                f"sigma_tt(90)={res.sigma_tt_at(90.0):.4f}"
                + (f" fit_pressure={res.fit_pressure:.6e}" if res.fit_pressure is not None else ""))
    return _plate_scene(args, "pin", pin_options_key(opts, args.level),
                        lambda case, comm: solve_pin(case, opts, level=args.level, comm=comm),
                        describe, overrides=("mu", "clearance"))


def _open_hole(args) -> int:
    from . import solve_open_hole
    from .scenes.open_hole import open_hole_options_key

    def describe(res, comm):
        return (f"model={res.options['model']} ranks={comm.size} dofs={res.stats['dofs']} "
                f"kt={res.kt:.5f} at {res.kt_theta:.2f} deg kt_net={res.kt_net:.5f}")
    return _plate_scene(args, "open_hole", open_hole_options_key(args.degree, args.level),
                        lambda case, comm: solve_open_hole(case, args.degree, args.level, comm=comm),
                        describe, contact=False)


def _two_pin(args) -> int:
    from . import NitscheOptions, solve_two_pin
    from .scenes.two_pin import two_pin_options_key
    opts = NitscheOptions(degree=args.degree)

    def describe(res, comm):
        st = res.stats
        arcs = " ".join(f"arc{k + 1}={h.contact_arc[1]:.2f}" for k, h in enumerate(res.holes))
        return (f"ranks={comm.size} dofs={st['dofs']} newton={st['newton_iterations']} "
                f"share={res.load_share[0]:.5f},{res.load_share[1]:.5f} {arcs} deg")
    return _plate_scene(args, "two_pin", two_pin_options_key(opts, args.level),
                        lambda case, comm: solve_two_pin(case, opts, level=args.level, comm=comm),
                        describe)


#: each registered scene's sub-command: its arguments and its run (by scene name)
_ARGUMENTS = {
    "punch": _punch_arguments,
    "pin": _plate_arguments("pin", 1, 1, "mesh level (48 * 2**level facets per half hole)",
                            (("--mu", "override the friction coefficient"),
                             ("--clearance", "override the radial clearance"))),
    "open_hole": _plate_arguments("open-hole", 2, 1,
                                  "mesh level (16 * 2**level hole facets per quarter)"),
    "two_pin": _plate_arguments("two-pin", 2, 0, "mesh level (48 * 2**level facets per half hole)"),
}
_RUNNERS = {"punch": _solve, "pin": _pin, "open_hole": _open_hole, "two_pin": _two_pin}


def main(argv=None) -> int:
    from .scenes import SCENES
    args = _parser().parse_args(argv)
    if args.command == "catalogue":
        from .paper.catalogue import run_catalogue
        return run_catalogue(args)
    by_command = {s.command: name for name, s in SCENES.items()}
    return _RUNNERS[by_command[args.command]](args)


def run(main_fn=main, argv=None) -> int:
    """``main_fn(argv)`` with the command line's error handling (see the module docstring)."""
    return run_command(main_fn, argv)
