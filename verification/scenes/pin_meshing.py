"""The triangle mesh of the pin-loaded hole, verification's own (not hybrid's nodes), and the
pin's initial gap.

The plate ``-length <= x <= edge_distance``, ``0 <= y <= width / 2`` (the half model) or
``|y| <= width / 2`` (the full one) with the hole of radius R at the origin, the pin filling
it (radius R, concentric; pin and plate share the hole circle, interior facets of one dolfinx
mesh), triangulated by :func:`verification.hole_meshing.build_pinned_plate_grid`: plate rings
out to ``0.9 S`` about the hole, ``S = min(edge_distance, width / 2, length)``, the lattice
bands about the box ``[-S, S] x [0, S]``; ``48 * 2**level`` hole facets on the half circle
(hybrid's angular resolution of the same level).

The clearance c enters only as the initial normal gap g0 (:func:`pin_gap`): the pin of radius
``R - c`` at ``(c, 0)``, touching at theta = 0, its distance from the hole along the hole's
ray, as hybrid's pairs have it. The pin of the model therefore has radius R instead of
``R - c``, an O(c / R) geometric difference (the small-clearance linearisation of
:mod:`hybrid.theory.pin`, whose closed forms take the gap on the circle R, is the same): the
cross-method tests take clearances of 1e-3 R. An interference fit (c = -delta < 0) is
hybrid's uniform linearised gap -delta round the hole (the pin of radius R + delta,
concentric).
"""
from __future__ import annotations

import numpy as np

from hybrid import PinCase

from ..hole_meshing import PinnedPlateGrid, build_pinned_plate_grid

__all__ = ["build_pin_grid", "pin_gap"]


def build_pin_grid(case: PinCase, level: int, full: bool = False) -> PinnedPlateGrid:
    """The grid of ``case`` at mesh ``level`` (0 .. 4; see the module docstring); ``full``:
    both halves (else y >= 0)."""
    S = min(case.edge_distance, 0.5 * case.width, case.length)
    return build_pinned_plate_grid(-case.length, case.edge_distance, 0.5 * case.width, (0.0,),
                                   case.radius, case.core * case.radius, S, 0.9 * S, level, full)


def pin_gap(radius: float, clearance: float, theta: np.ndarray) -> np.ndarray:
    """The initial gap (length) at the hole's polar angles ``theta`` (radians): ``R - c cos
    theta - sqrt((R - c)^2 - c^2 sin^2 theta)`` for a clearance c >= 0 (zero at theta = 0,
    ``c (1 - cos theta)`` to O(c^2 / R)), the uniform ``c`` for an interference fit c < 0."""
    th = np.asarray(theta, float)
    R, c = radius, clearance
    if c < 0.0:
        return np.full_like(th, c)
    return R - c * np.cos(th) - np.sqrt((R - c) ** 2 - (c * np.sin(th)) ** 2)
