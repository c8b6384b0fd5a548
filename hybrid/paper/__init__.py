"""The paper's data (*Bearing / Contact for Anisotropic Materials*), punch only:
:mod:`~hybrid.paper.cases` its Tables 1-2 cases and the point of Figs. 7-8,
:mod:`~hybrid.paper.stability` its catalogue of extreme cases. The scenes and the generic
core import none of it; the command line's TOML reader does (``base = "T1-05"``,
``plate_row``)."""
from .cases import FIG7_POINT, PAPER_ROWS, PaperRow, paper_case, paper_case_ids

__all__ = ["FIG7_POINT", "PAPER_ROWS", "PaperRow", "paper_case", "paper_case_ids"]
