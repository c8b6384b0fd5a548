"""The paper's 30 cases (Tables 1 and 2) as data, runnable by id.

Ids follow table order: ``T1-01`` ... ``T1-13`` (frictionless) and ``T2-01`` ... ``T2-17``
(frictional). Moduli in 10^6 psi, punch half-width w = 1. The block material of a row is
built by :func:`hybrid.materials.paper_material` with the chosen :class:`MaterialReading`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..scenes.punch import PunchCase
from ..materials import MaterialReading, paper_material

__all__ = ["PaperRow", "PAPER_ROWS", "FIG7_POINT", "paper_case", "paper_case_ids"]

#: The point of the paper's Figs. 7-8, (x/w, y/w). The paper prints y/w = -0.04687; that is
#: 3/64 = 0.046875 cut to five decimals (the centroid depth of the second layer of a w/32 cell grid, where
#: the paper's program apparently reported element stresses), which is the value used here.
#: From mesh level 2 on the point lies on a cell edge, where ``stress_at`` averages the cells.
FIG7_POINT = (1.0, -0.046875)


@dataclass(frozen=True)
class PaperRow:
    """One table row: ``Ey``, ``G`` (10^6 psi), ``nu``, the paper's ``k = E1/E2``, ``mu``,
    and (Table 2) the reported slide and stick fractions of the contact width."""

    id: str
    isotropic: bool
    Ey: float
    G: float
    nu: float
    k: float
    mu: float = 0.0
    slide: float | None = None
    stick: float | None = None

    @property
    def paper_ratio_percent(self) -> float | None:
        """The paper's "slide/stick" column: 100 * slide / stick."""
        return None if self.slide is None else 100.0 * self.slide / self.stick


def _rows() -> dict[str, PaperRow]:
    t1 = [(True, 90, 34.62, 0.3, 3.0), (True, 30, 11.54, 0.3, 1.0), (True, 18, 6.92, 0.3, 0.6),
          (True, 12, 4.62, 0.3, 0.4), (True, 6, 2.31, 0.3, 0.2),
          (False, 90, 0.7, 0.2, 3.0), (False, 30, 0.7, 0.2, 1.0), (False, 18, 0.7, 0.2, 0.6),
          (False, 12, 0.7, 0.2, 0.4), (False, 6, 0.7, 0.2, 0.2), (False, 6, 0.23, 0.2, 0.2),
          (False, 1.68, 0.7, 0.2, 0.056), (False, 1.68, 0.065, 0.2, 0.056)]
    t2 = [(True, 90, 34.62, 0.3, 3.0, 0.5, 0.0039, 0.9961),
          (True, 30, 11.54, 0.3, 1.0, 0.5, 0.0039, 0.9961),
          (True, 18, 6.92, 0.3, 0.6, 0.5, 0.0039, 0.9961),
          (True, 12, 4.62, 0.3, 0.4, 0.5, 0.0039, 0.9961),
          (True, 6, 2.31, 0.3, 0.2, 0.5, 0.0039, 0.9961),
          (True, 30, 11.54, 0.3, 1.0, 0.4, 0.01171, 0.9829),
          (True, 30, 11.54, 0.3, 1.0, 0.2, 0.375, 0.625),
          (True, 18, 6.92, 0.3, 0.6, 0.2, 0.375, 0.625),
          (False, 18, 0.7, 0.2, 0.6, 0.5, 0.0039, 0.9961),
          (False, 12, 0.7, 0.2, 0.4, 0.5, 0.0039, 0.9961),
          (False, 6, 0.7, 0.2, 0.2, 0.5, 0.0039, 0.9961),
          (False, 1.68, 0.7, 0.2, 0.056, 0.5, 0.0039, 0.9961),
          (False, 6, 0.23, 0.2, 0.2, 0.5, 0.0, 1.0),
          (False, 1.68, 0.065, 0.2, 0.056, 0.5, 0.0, 1.0),
          (False, 18, 0.7, 0.2, 0.6, 0.2, 0.03125, 0.96875),
          (False, 18, 4.0, 0.2, 0.6, 0.2, 0.25, 0.75),
          (False, 18, 7.5, 0.2, 0.6, 0.2, 0.5, 0.5)]
    rows = {}
    for i, r in enumerate(t1, 1):
        rows[f"T1-{i:02d}"] = PaperRow(f"T1-{i:02d}", *r)
    for i, r in enumerate(t2, 1):
        rows[f"T2-{i:02d}"] = PaperRow(f"T2-{i:02d}", *r)
    return rows


#: All 30 rows by id, in table order.
PAPER_ROWS: dict[str, PaperRow] = _rows()


def paper_case_ids() -> list[str]:
    """``["T1-01", ..., "T1-13", "T2-01", ..., "T2-17"]``."""
    return list(PAPER_ROWS)


def paper_case(case_id: str, reading: MaterialReading | str = MaterialReading.INDENTATION_AXIS_1,
               angle: float = 0.0, **changes: Any) -> PunchCase:
    """The case of a table row, with the material ``reading`` and fiber ``angle`` (degrees);
    further keyword arguments are applied with :meth:`PunchCase.with_`."""
    if case_id not in PAPER_ROWS:
        raise ValueError(f"unknown paper case {case_id!r}; ids are {paper_case_ids()[0]} .. "
                         f"{paper_case_ids()[-1]}")
    row = PAPER_ROWS[case_id]
    block = paper_material(row.Ey, row.G, row.nu, row.isotropic, reading, angle)
    return PunchCase(block=block, mu=row.mu, name=case_id).with_(**changes)
