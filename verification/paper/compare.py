"""Agreement measures between two punch results (numpy only; hybrid or verification).

Surface stresses are compared on a common grid of x/w (linear interpolation of each
result's surface arrays), away from the singular punch edge: ``|x|/w <= xmax``. The shear
of the paper's Figs. 7-8 is taken at :data:`hybrid.paper.cases.FIG7_POINT`.
"""
from __future__ import annotations

import numpy as np

from hybrid import PairState
from hybrid.paper.cases import FIG7_POINT
from hybrid.paper.stability import X_MAX

__all__ = ["surface_difference", "shear_at_point", "contact_zone", "X_MAX"]


def surface_difference(a, b, name: str = "sigma_y", xmax: float = X_MAX, n: int = 81) -> float:
    """max |a - b| of the normalized surface stress ``name`` (in units of sigma_AV) over
    ``|x|/w <= xmax`` (``0 <= x/w <= xmax`` unless both span the full model); ``a``, ``b``:
    results or their :class:`hybrid.SurfaceDistribution`."""
    sa, sb = getattr(a, "surface", a), getattr(b, "surface", b)
    lo = -xmax if sa.x.min() < 0 and sb.x.min() < 0 else 0.0
    xs = np.linspace(lo, xmax, n)
    fa = np.interp(xs, sa.x, getattr(sa, name))
    fb = np.interp(xs, sb.x, getattr(sb, name))
    return float(np.abs(fa - fb).max())


def shear_at_point(res, point=FIG7_POINT) -> float:
    """tau_xy / sigma_AV at ``point`` (in units of w; default the Figs. 7-8 point)."""
    w = res.case.geometry.half_width
    return float(res.stress_at(np.array([[point[0] * w, point[1] * w]]))[0, 2] / res.sigma_av)


def contact_zone(res) -> dict:
    """The contact and stick zones of a hybrid result (x/w >= 0 side): ``a`` the outermost
    pair in contact, ``c`` the outermost sticking pair (0 if none), and ``spacing_a`` /
    ``spacing_c`` the distance from each to the next pair outward (the resolution of the
    zone's edge)."""
    x = np.asarray(res.tractions["x"], float)
    states = np.array([int(s) for s in res.pair_states])
    right = x >= 0
    x, states = x[right], states[right]

    def edge(mask):
        if not mask.any():
            return 0.0, float(x[1] - x[0])
        i = int(np.flatnonzero(mask).max())
        return float(x[i]), float(x[min(i + 1, len(x) - 1)] - x[i]) or float(x[i] - x[i - 1])

    a, sa = edge(states != PairState.OPEN)
    c, sc = edge(states == PairState.STICK)
    return {"a": a, "c": c, "spacing_a": sa, "spacing_c": sc}
