"""One plotting style for every figure, plus the shared writers (PNG + PDF + CSV).

The figures follow the paper's notation: stresses normalized by the average applied
stress sigma_AV (``sigma_y / sigma_AV`` etc.), lengths by the punch half-width w, moduli in
10^6 psi. Hybrid results are lines with small filled markers at the computed points;
the FEniCSx (Nitsche) cross-check, where available, is drawn as open markers of the same
colour.
"""
from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hybrid  # noqa: E402
from hybrid import output  # noqa: E402

__all__ = ["apply", "new_figure", "save", "write_csv", "case_label", "material_label",
           "COLORS", "SIG_Y", "SIG_X", "TAU", "X_W", "Y_W", "MODULI_NOTE", "HYBRID_NAME",
           "VERIF_NAME", "plain_label", "legend", "hybrid_style", "verif_style", "finish"]

#: Axis labels in the paper's normalization.
SIG_Y = r"$\sigma_y\,/\,\sigma_{AV}$"
SIG_X = r"$\sigma_x\,/\,\sigma_{AV}$"
TAU = r"$\tau_{xy}\,/\,\sigma_{AV}$"
X_W = r"$x\,/\,w$"
Y_W = r"$y\,/\,w$"
MODULI_NOTE = r"moduli in $10^6$ psi"
HYBRID_NAME = "hybrid FE"
VERIF_NAME = "FEniCSx Nitsche (P1)"

#: A colour-blind-safe qualitative palette (Okabe-Ito), in a fixed order.
COLORS = ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
          "#F0E442"]

_RC = {
    "figure.figsize": (6.4, 4.4),
    "figure.dpi": 100,
    "savefig.dpi": 200,
    "font.size": 10,
    "axes.labelsize": 11,
    "axes.titlesize": 10.5,
    "legend.fontsize": 8.5,
    "legend.frameon": False,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "axes.grid": True,
    "grid.color": "0.88",
    "grid.linewidth": 0.6,
    "lines.linewidth": 1.5,
    "lines.markersize": 3.5,
    "mathtext.fontset": "dejavusans",
    "pdf.fonttype": 42,
}


def apply() -> None:
    """Install the shared rcParams (idempotent)."""
    plt.rcParams.update(_RC)


def new_figure(ncols: int = 1, nrows: int = 1, width: float | None = None,
               height: float | None = None, **kw):
    """A figure with the shared style; returns ``(fig, axes)`` like ``plt.subplots``."""
    apply()
    w = width if width is not None else (6.4 if ncols == 1 else 5.0 * ncols)
    h = height if height is not None else 4.4 * nrows
    return plt.subplots(nrows, ncols, figsize=(w, h), constrained_layout=True, **kw)


def hybrid_style(i: int, dashed: bool = False, marker: str = "o") -> dict:
    """Line style of hybrid series ``i`` (``dashed`` for the frictional twin of a curve)."""
    return {"color": COLORS[i % len(COLORS)], "linestyle": "--" if dashed else "-",
            "marker": marker, "markersize": 3.0 if dashed else 3.5,
            "markerfacecolor": COLORS[i % len(COLORS)]}


def verif_style(i: int, marker: str = "s") -> dict:
    """Marker style of the verification series ``i`` (open markers, no line)."""
    return {"color": COLORS[i % len(COLORS)], "linestyle": "none", "marker": marker,
            "markersize": 5.0, "markerfacecolor": "none", "markeredgewidth": 0.9}


def material_label(case_id: str, with_k: bool = False) -> str:
    """The block of a table row in the paper's terms, e.g. ``E_y = 18, G = 0.7``."""
    row = hybrid.PAPER_ROWS[case_id]
    if row.isotropic:
        s = rf"isotropic, $E$ = {row.Ey:g}"
    else:
        s = rf"$E_y$ = {row.Ey:g}, $G$ = {row.G:g}"
    if with_k:
        s += rf" ($k$ = {row.k:g})"
    return s


def case_label(case_id: str, with_mu: bool = True, with_k: bool = False) -> str:
    """Legend text of a table row: material and friction, e.g. ``E_y = 18, G = 0.7, mu = 0.5``."""
    row = hybrid.PAPER_ROWS[case_id]
    s = material_label(case_id, with_k)
    if with_mu:
        s += rf", $\mu$ = {row.mu:g}" if row.mu > 0 else ", frictionless"
    return s


def plain_label(case_id: str) -> str:
    """The legend text without mathtext (for CSV files and Markdown tables)."""
    row = hybrid.PAPER_ROWS[case_id]
    s = f"isotropic E={row.Ey:g}" if row.isotropic else f"Ey={row.Ey:g} G={row.G:g}"
    return s + (f" mu={row.mu:g}" if row.mu > 0 else " frictionless")


def finish(ax, xlabel: str, ylabel: str, title: str | None = None,
           legend_title: str | None = MODULI_NOTE, legend: bool = True, **legend_kw) -> None:
    """Axis labels, optional title and legend with the shared conventions."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if title:
        ax.set_title(title)
    if legend:
        leg = ax.legend(title=legend_title, **legend_kw)
        if leg.get_title() is not None:
            leg.get_title().set_fontsize(8.5)


def legend(ax, title: str | None = MODULI_NOTE, verification: bool = False, **kw):
    """Legend of the labelled (hybrid) lines plus, if ``verification``, one generic entry for
    the open verification markers (which carry no label of their own)."""
    from matplotlib.lines import Line2D

    handles, labels = ax.get_legend_handles_labels()
    if verification:
        handles.append(Line2D([], [], **verif_style(6)))
        labels.append(f"open markers: {VERIF_NAME}")
    leg = ax.legend(handles, labels, title=title, **kw)
    if leg.get_title() is not None:
        leg.get_title().set_fontsize(8.5)
    return leg


def save(fig, outdir: str | os.PathLike, stem: str,
         csv_data: tuple[Sequence[str], Iterable[Sequence]] | None = None) -> list[Path]:
    """Write ``stem.png``, ``stem.pdf`` and, from ``csv_data = (header, rows)``, the plotted
    data as ``stem.csv`` into ``outdir``; close the figure."""
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in ("png", "pdf"):
        p = out / f"{stem}.{ext}"
        output.write_figure(fig, p, metadata={"CreationDate": None} if ext == "pdf" else None)
        paths.append(p)
    plt.close(fig)
    if csv_data is not None:
        paths.append(write_csv(out / f"{stem}.csv", *csv_data))
    return paths


def _fmt(v) -> str:
    if isinstance(v, (float, np.floating)):
        return "" if not np.isfinite(v) else f"{float(v):.8g}"
    return str(v)


def write_csv(path: str | os.PathLike, header: Sequence[str], rows: Iterable[Sequence]) -> Path:
    """Write a plain CSV (NaN / inf written as empty cells)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    output.write_csv(path, header, ([_fmt(v) for v in r] for r in rows))
    return path
