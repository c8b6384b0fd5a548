"""Markdown / CSV writers shared by :mod:`table1` and :mod:`table2`."""
from __future__ import annotations

import math
from pathlib import Path

from hybrid.output import write_atomic

from .style import write_csv

__all__ = ["fmt", "markdown_table", "write_table"]


def fmt(v, digits: int = 4) -> str:
    """Compact text of a table cell (``-`` for missing / NaN, ``inf`` kept)."""
    if v is None:
        return "-"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if math.isnan(v):
            return "-"
        if math.isinf(v):
            return "inf"
        return f"{v:.{digits}g}"
    return str(v)


def markdown_table(header, rows, digits: int = 4) -> str:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    for r in rows:
        out.append("| " + " | ".join(fmt(v, digits).replace("|", "\\|") for v in r) + " |")
    return "\n".join(out)


def write_table(outdir, stem: str, header, rows, title: str, notes: str = "", digits: int = 4) -> list:
    """Write ``stem.md`` (title, table, notes) and ``stem.csv``; returns the paths."""
    outdir = Path(outdir)
    outdir.mkdir(parents=True, exist_ok=True)
    md = f"### {title}\n\n{markdown_table(header, rows, digits)}\n"
    if notes:
        md += "\n" + notes.strip() + "\n"
    p_md = outdir / f"{stem}.md"
    write_atomic(p_md, md)
    p_csv = write_csv(outdir / f"{stem}.csv", header, rows)
    return [p_md, p_csv]
