"""The output layer that hybrid and verification share (stdlib only).

* Writes are atomic: a temporary file in the target folder, renamed over the target, so a
  failed write never leaves a fragment or a truncated old file; the file gets the mode the
  umask gives (as ``open`` would), and an error names the target, not the temporary file.
  Every file the packages, studies and paper figures write goes through :func:`write_atomic`:
  text and bytes directly, tables by :func:`write_csv`, figures by :func:`write_figure`
  (``tests/test_output.py`` finds any other writer).
* One naming rule: the stem is the case name with anything but letters, digits, ``-`` and ``_``
  replaced by ``_`` (so no name can leave the output folder), or the case key if nothing is
  left; the method adds a suffix, so the two solvers never write the same file:
  ``<stem>.json`` for hybrid, ``<stem>.fenicsx-p<k>-l<l>.json`` for verification.
* A closed stdout (``python -m hybrid list | head -1``) is no error: both command lines
  end quietly with exit code 141 (:func:`closed_stdout`).
* Keyed outputs: every JSON file carries ``meta.case_key`` and ``meta.method``, and a
  verification file ``meta.options_key`` too (:func:`options_key` of the solver and mesh
  options that change the answer but are not part of the case; hybrid's are, so its files
  have none); :func:`claim` refuses a file that holds another case, method or options unless
  forced, and is called before the solve.
"""
from __future__ import annotations

import csv
import hashlib
import io
import json
import os
import pickle
import re
import sys
import tempfile
from pathlib import Path
from typing import Any, Callable, Iterable, Sequence, TypeVar

__all__ = ["OutputError", "HYBRID_METHOD", "fenicsx_method", "stem", "output_path", "claim",
           "prepare_folder", "write_atomic", "write_csv", "write_figure", "meta", "options_key",
           "on_root", "closed_stdout", "BROKEN_PIPE_EXIT", "flushed"]

#: ``meta.method`` of hybrid's results.
HYBRID_METHOD = "hybrid-stress"

_T = TypeVar("_T")

#: The exit code after the reader of stdout went away: 128 + SIGPIPE, what the shell reports
#: for a tool that SIGPIPE ended (``yes | head -1``), so ``set -o pipefail`` scripts still see
#: that the output was cut short.
BROKEN_PIPE_EXIT = 141


class OutputError(ValueError):
    """An output that cannot or must not be written (a usage error: exit code 2)."""


def fenicsx_method(degree: int, level: int, cell: str = "", contact: bool = True) -> str:
    """``meta.method`` of a verification result: ``fenicsx-nitsche P<degree> level <level>``
    (``fenicsx-galerkin ...`` for a scene without contact, ``contact=False``: the open hole),
    then ``cell`` if the solver offers a choice of cells and another than its default was used
    (e.g. ``triangle`` for the punch)."""
    return (f"fenicsx-{'nitsche' if contact else 'galerkin'} P{degree} level {level}"
            + (f" {cell}" if cell else ""))


def _suffix(method: str) -> str:
    """The file-name suffix of ``method``: none for hybrid, ``.fenicsx-p2-l1`` (or
    ``.fenicsx-p2-l1-triangle``) for FEniCSx."""
    if method == HYBRID_METHOD:
        return ""
    m = re.fullmatch(r"fenicsx-(?:nitsche|galerkin) P(\d+) level (\d+)( [a-z]+)?", method)
    if m is None:
        raise ValueError(f"unknown output method {method!r}")
    return f".fenicsx-p{m[1]}-l{m[2]}" + (f"-{m[3][1:]}" if m[3] else "")


def stem(name: str, fallback: str) -> str:
    """The file stem of a case called ``name``: anything but letters, digits, '-' and '_'
    replaced by '_' (runs collapsed, ends stripped), so that it cannot leave the folder;
    ``fallback`` (e.g. the case key) if nothing is left."""
    return re.sub(r"[^A-Za-z0-9_-]+", "_", name).strip("_") or fallback


def output_path(folder: str | os.PathLike, name: str, key: str, method: str) -> Path:
    """The JSON file of the case ``name`` (key ``key``) solved by ``method`` in ``folder``."""
    return Path(folder) / f"{stem(name, key)}{_suffix(method)}.json"


def options_key(options: dict) -> str:
    """The key of a solve's ``options`` (plain JSON data: the solver and mesh options that
    change the answer besides the case): 16 hex digits of the SHA-256 of their JSON with
    sorted keys, so the order of the keys does not matter."""
    blob = json.dumps(options, sort_keys=True, allow_nan=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def claim(path: Path, key: str, method: str, force: bool, options_key: str | None = None) -> Path:
    """``path`` if the result of case ``key`` by ``method`` with options ``options_key``
    (:func:`options_key`; None: the case key covers them, as for hybrid) may be written there:
    a folder in the way is refused, and a file holding another case, method or options unless
    ``force``."""
    path = Path(path)
    if path.is_dir():
        raise OutputError(f"{path} is a folder; remove it or choose another --out or --name")
    if path.exists() and not force:
        try:
            held = json.loads(path.read_text()).get("meta", {})
        except (OSError, ValueError, AttributeError):
            held = {}
        held = held if isinstance(held, dict) else {}
        # hybrid's files had no meta.method before verification wrote through this module
        other = (held.get("case_key"), held.get("method", HYBRID_METHOD if held else None))
        if other != (key, method):
            raise OutputError(f"{path} holds another case or method (key {other[0]}, "
                              f"method {other[1]}; this one {key}, {method}); give the case "
                              "another --name (solve, pin) or --out, or use --force to "
                              "overwrite")
        if held.get("options_key") != options_key:
            raise OutputError(f"{path} holds case {key} by {method} with other options "
                              f"(options key {held.get('options_key')}; this run "
                              f"{options_key}); give the run another --name or --out, or use "
                              "--force to overwrite")
    return path


def prepare_folder(out: str | os.PathLike) -> Path:
    """The output folder ``out``, created if needed and checked to be writable (before any
    solve); :class:`OutputError` naming ``--out`` otherwise."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise OutputError(f"--out {out}: is a file, not a folder")
    probe = out / f".hybrid-write-test-{os.getpid()}"   # one per process: MPI ranks too
    try:
        out.mkdir(parents=True, exist_ok=True)
        write_atomic(probe, "")
        probe.unlink()
    except OSError as exc:
        raise OutputError(f"--out {out}: not writable: {exc.strerror or exc}") from None
    return out


def _umask() -> int:
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def write_atomic(path: str | os.PathLike, content: str | bytes) -> None:
    """Write ``content`` (text, or bytes such as an ``np.savez`` archive built in memory) to
    ``path`` through a temporary file in its folder, renamed over it; on any failure the
    temporary file is removed and ``path`` keeps its old content."""
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise FileNotFoundError(f"cannot write {path}: the folder {folder} does not exist")
    if os.path.isdir(path):
        raise IsADirectoryError(f"cannot write {path}: it is a folder")
    fd, tmp = tempfile.mkstemp(prefix=".tmp-", suffix=os.path.splitext(path)[1], dir=folder)
    try:
        os.fchmod(fd, 0o666 & ~_umask())
        with os.fdopen(fd, "wb" if isinstance(content, bytes) else "w") as fh:
            fh.write(content)
        os.replace(tmp, path)
    except BaseException:
        os.unlink(tmp)
        raise


def write_csv(path: str | os.PathLike, header: Sequence[str], rows: Iterable[Sequence]) -> None:
    """Write a CSV table (the ``csv`` module's dialect: ``\\r\\n`` line ends; cells by ``str``)
    with one ``header`` row, built in memory and written by :func:`write_atomic`."""
    table = io.StringIO()
    writer = csv.writer(table)
    writer.writerow(list(header))
    writer.writerows(rows)
    write_atomic(path, table.getvalue())


def write_figure(fig: Any, path: str | os.PathLike, **savefig: Any) -> None:
    """Write a matplotlib figure in the format of ``path``'s suffix (``.png``, ``.pdf``,
    ...), rendered in memory by ``fig.savefig(..., **savefig)`` and written by
    :func:`write_atomic` (no matplotlib import here)."""
    suffix = Path(path).suffix.lstrip(".")
    if not suffix:
        raise ValueError(f"cannot write the figure {path}: no suffix to name its format")
    buf = io.BytesIO()
    buf.name = os.fspath(path)        # what the figure is saved as, for whoever looks
    fig.savefig(buf, format=suffix, **savefig)
    write_atomic(path, buf.getvalue())


def flushed(main_fn: Callable[..., int], *args) -> int:
    """``main_fn(*args)``, then stdout flushed, also after a ``SystemExit`` (``--help``): a
    closed pipe then fails inside the command line's handling of :class:`BrokenPipeError`,
    not in the interpreter's final flush (exit 120 on Python 3.13, with stdout buffered)."""
    try:
        return main_fn(*args)
    finally:
        sys.stdout.flush()


def closed_stdout() -> int:
    """After a :class:`BrokenPipeError` on stdout: stdout pointed at the null device (so the
    interpreter's final flush cannot fail again and print a traceback); returns
    :data:`BROKEN_PIPE_EXIT` for the command line to exit with, printing nothing."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)
    return BROKEN_PIPE_EXIT


def meta(key: str, method: str, description: dict, options_key: str | None = None) -> dict:
    """The ``meta`` block of a result file: code, version, case key, method, the options key
    if any (:func:`options_key`), then the ``description`` (units, signs, normalization,
    ...)."""
    from . import __version__
    return {"code": "hybrid-contact", "version": __version__, "case_key": key, "method": method,
            **({} if options_key is None else {"options_key": options_key}), **description}


def on_root(comm, check: Callable[[], _T]) -> _T:
    """``check()`` run on rank 0 of ``comm`` (None: serially), its value broadcast; an error it
    raises is raised on every rank (a copy on the others; a ``RuntimeError`` with its message
    if it cannot be pickled), so that no rank waits for one that stopped."""
    if comm is None or getattr(comm, "size", 1) == 1:
        return check()
    failure = value = sent = None
    if comm.rank == 0:
        try:
            value = check()
        except Exception as exc:  # noqa: BLE001 - every rank must learn of it
            failure = exc
        try:
            pickle.dumps(failure)
            sent = failure
        except Exception:  # noqa: BLE001 - any pickling failure
            sent = RuntimeError(str(failure))
    error = comm.bcast(sent, root=0)
    if failure is not None:
        raise failure
    if error is not None:
        raise error
    return comm.bcast(value, root=0)
