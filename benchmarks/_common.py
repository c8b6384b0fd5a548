"""Helpers the benchmark scripts share: timing, the run's provenance, CSV output, fresh
processes.

Every timing on this machine is taken under the load of other jobs; :func:`provenance`
records the 1-minute load average beside it.
"""
from __future__ import annotations

import csv
import json
import os
import platform
import subprocess
import sys
import time
from pathlib import Path
from typing import Callable, Iterable, Mapping, Sequence

__all__ = ["timed", "provenance", "write_csv", "read_csv", "fresh_runs", "best_fresh_run"]


def timed(fn: Callable[[], object], repeat: int) -> tuple[list[float], object]:
    """(wall times in s of ``repeat`` calls of ``fn``, the last call's result)."""
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat!r}")
    runs, res = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        res = fn()
        runs.append(time.perf_counter() - t0)
    return runs, res


def provenance() -> dict:
    """The columns every benchmark row carries: 1-minute load average, Python, date (UTC)."""
    return {"load_avg": f"{os.getloadavg()[0]:.2f}", "python": platform.python_version(),
            "date": time.strftime("%Y-%m-%d %H:%M", time.gmtime())}


def write_csv(path: Path, fields: Sequence[str], rows: Iterable[Mapping]) -> None:
    """Write ``rows`` under the header ``fields`` (creating the directory)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(fields))
        w.writeheader()
        w.writerows(rows)


def read_csv(path: Path, numeric: Iterable[str] = ()) -> list[dict]:
    """The rows of a CSV written by :func:`write_csv`, the ``numeric`` columns as floats
    (empty cells as NaN) and ``level`` as int."""
    numeric = set(numeric)
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        for k in numeric & r.keys():
            r[k] = float(r[k]) if r[k] != "" else float("nan")
        if "level" in r:
            r["level"] = int(r["level"])
    return rows


def fresh_runs(script: Path, args: Sequence[str], repeat: int) -> list[dict]:
    """Run ``python script *args`` ``repeat`` times, each in a fresh process, and return the
    JSON object each prints as its last stdout line (the worker times its own solve, so the
    interpreter start-up and the imports are outside its timing)."""
    if repeat < 1:
        raise ValueError(f"repeat must be >= 1, got {repeat!r}")
    out = []
    for _ in range(repeat):
        proc = subprocess.run([sys.executable, str(script), *args], capture_output=True,
                              text=True, check=False)
        if proc.returncode:
            raise RuntimeError(f"{script.name} {' '.join(args)} failed:\n{proc.stderr[-2000:]}")
        out.append(json.loads(proc.stdout.strip().splitlines()[-1]))
    return out


def best_fresh_run(script: Path, args: Sequence[str], repeat: int) -> dict:
    """The :func:`fresh_runs` result with the smallest ``time_s``, with ``runs_s`` (every
    run's time) and ``load_avgs`` (every run's load average) in place of its ``load_avg``."""
    runs = fresh_runs(script, args, repeat)
    best = dict(min(runs, key=lambda r: r["time_s"]))
    best.pop("load_avg")
    return {**best, "runs_s": " ".join(f"{r['time_s']:.3f}" for r in runs),
            "load_avgs": " ".join(r["load_avg"] for r in runs)}
