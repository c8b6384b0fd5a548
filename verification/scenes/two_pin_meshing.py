"""The triangle mesh of the two-pin row, verification's own (not hybrid's nodes).

The half plate ``-length <= x <= pitch + edge_distance``, ``0 <= y <= width / 2`` with the holes
of radius R at ``(0, 0)`` and ``(pitch, 0)``, both pins filling their holes (the clearances enter
as the initial gap g0), triangulated by :func:`verification.hole_meshing.build_pinned_plate_grid`:
plate rings out to ``0.9 pitch / 2`` about each hole, the lattice bands about the holes' box
``[-p/2, 3p/2] x [0, p/2]``.
"""
from __future__ import annotations

from hybrid import TwoPinCase

from ..hole_meshing import HALF_FACETS, PinnedPlateGrid, build_pinned_plate_grid

__all__ = ["build_two_pin_grid", "HALF_FACETS"]


def build_two_pin_grid(case: TwoPinCase, level: int) -> PinnedPlateGrid:
    """The half-model grid of ``case`` at mesh ``level`` (0 .. 4; see the module docstring)."""
    p = case.pitch
    return build_pinned_plate_grid(-case.length, p + case.edge_distance, 0.5 * case.width,
                                   (0.0, p), case.radius, case.core * case.radius, 0.5 * p,
                                   0.45 * p, level)
