"""The result of :func:`verification.solve_open_hole` (plain numpy; no dolfinx import here)."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Optional

import numpy as np

from hybrid import HoleEdge, OpenHoleCase
from hybrid.output import fenicsx_method
from hybrid.results import jsonable

from ..result import FieldResult

__all__ = ["OpenHoleVerificationResult", "parabola_peak"]


@dataclass(frozen=True, eq=False)
class OpenHoleVerificationResult(FieldResult):
    """A displacement-based solution of a :class:`hybrid.OpenHoleCase`, in the terms of
    :class:`hybrid.OpenHoleResult`. Identical on every MPI rank.

    ``hole``: :class:`hybrid.HoleEdge` divided by the bypass at the midpoints of the hole
        facets (``theta``: their polar angles, degrees in [0, 360)): the stress of the facet's
        cell there in polar components (``sigma_rr`` and ``tau_rt`` vanish on the free edge:
        their size is the discretization error).
    ``kt``, ``kt_theta``: the peak of the parabola through the largest ``hole.sigma_tt`` and
        its two neighbours (mirrored across a symmetry line of the quarter), and its angle:
        the facet midpoints straddle the peak (at 90 deg on a symmetric plate), which the
        largest sample alone misses by O(facet^2) (~1 % on a UD 0 deg ply at level 1).
    ``kt_net``: ``kt (W - 2 R) / W``. ``stats``, ``options``: as for
        :class:`~verification.VerificationResult`. ``channels``: the load channels by the
        description's names (:func:`hybrid.describe`), ``{"bypass": {"p": the bypass stress}}``
        as hybrid's ``to_dict``.
    """

    case: OpenHoleCase
    hole: HoleEdge
    kt: float
    kt_theta: float
    kt_net: float
    stats: dict
    options: dict
    channels: dict
    _stress_at: Optional[Callable[[np.ndarray], np.ndarray]] = field(default=None, repr=False)
    _fields: Optional[dict] = field(default=None, repr=False)

    DESCRIPTION = {
        **FieldResult.DESCRIPTION,
        "normalization": "hole-edge stresses and kt divided by the bypass (the gross remote "
                         "stress); kt_net by the net-section stress bypass W / (W - 2 R)",
        "theta": "degrees from the load axis +x, counter-clockwise",
    }

    @property
    def method(self) -> str:
        return fenicsx_method(self.options["degree"], self.options["level"], contact=False)

    def to_dict(self) -> dict:
        """Plain data (JSON-able): meta, case, options, the hole edge, K_T, stats."""
        return jsonable({
            "meta": self.meta(), "case": self.case.to_dict(), "options": self.options,
            "bypass": self.case.bypass, "hole": self.hole.to_dict(), "kt": self.kt,
            "kt_theta": self.kt_theta, "kt_net": self.kt_net, "stats": self.stats,
            "channels": self.channels,
        })


def parabola_peak(theta_deg: np.ndarray, values: np.ndarray, full: bool) -> tuple[float, float]:
    """(peak, its angle) of the parabola through the largest of ``values`` sampled at
    increasing ``theta_deg`` and its two neighbours: cyclic on the ``full`` circle, else the
    samples of a quarter [0, 90] deg mirrored across its ends. The largest sample where the
    three do not bracket a maximum."""
    i = int(np.argmax(values))
    n = len(values)
    if full:
        idx = [(i - 1) % n, i, (i + 1) % n]
        x = (theta_deg[idx] - theta_deg[i] + 180.0) % 360.0 - 180.0
        y = values[idx]
    else:
        left = (-theta_deg[0], values[0]) if i == 0 else (theta_deg[i - 1], values[i - 1])
        right = ((180.0 - theta_deg[-1], values[-1]) if i == n - 1
                 else (theta_deg[i + 1], values[i + 1]))
        x = np.array([left[0], theta_deg[i], right[0]]) - theta_deg[i]
        y = np.array([left[1], values[i], right[1]])
    c2, c1, c0 = np.polyfit(x, y, 2)
    if c2 >= 0.0:
        return float(values[i]), float(theta_deg[i])
    xv = float(np.clip(-c1 / (2.0 * c2), x[0], x[2]))
    return float(np.polyval((c2, c1, c0), xv)), float((theta_deg[i] + xv) % 360.0)
