"""Triangle meshes of a rectangular plate with pinned holes on the x axis, verification's own
(numpy + scipy; not hybrid's nodes). Generic: the pin and two-pin scenes build theirs with it.

The plate ``x0 <= x <= x1``, ``0 <= y <= H`` (the half model) or ``|y| <= H`` (the full one)
with holes of radius R centred at ``(c_k, 0)``, each pin filling its hole (radius R,
concentric: a scene's clearances enter as the initial gap g0), is one Delaunay triangulation of
a point set (the domain is the convex rectangle, pins included):

* about each hole centre the rays ``theta_j = pi j / N`` (``N = HALF_FACETS * 2**level`` hole
  facets on the half circle) carry the hole node (r = R), plate rings ``r = R q^i`` out to
  ``r_out`` and pin rings ``r = R / q^i`` in to R / 2 (``q = 1 + pi / N``: near-square
  cells, fine at the hole); inside R / 2 rings of the hole's spacing ``h_c = R pi / N`` with
  as many points as fit, and the outline of the pin's rigid core square (half-size ``core``)
  at a spacing of at most h_c, so that the core's cells fill the square;
* the rest of the plate: square lattices of spacing ``h_0 2^l`` (``h_0`` the outer ring's
  spacing) in bands of growing Chebyshev distance from the holes' box
  ``[min c - S, max c + S] x [0, S]`` (band l four lattice spacings wide), the edges of the
  rectangle walked at the local spacing.

The full model is the half model's point set mirrored about y = 0 (the points on the axis
merged), its hole nodes the rays ``theta_j = pi j / N``, j = 0 .. 2N - 1. Triangles whose
centroid lies within R of a hole centre are the pins' (PUNCH), the others the plate's
(BLOCK). Concentric rings on common rays make the hole's chords Delaunay edges; the build
asserts it (every triangle on one side of each circle, the area the rectangle's).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial import Delaunay

from hybrid.validate import boolean, integer, real

from .tags import BLOCK, PUNCH

__all__ = ["PinnedPlateGrid", "build_pinned_plate_grid", "HALF_FACETS"]

#: hole facets on the half circle at level 0 (hybrid's 96 cells round a hole, 3.75 degrees)
HALF_FACETS = 48


@dataclass(frozen=True, eq=False)
class PinnedPlateGrid:
    """Nodes (n, 2), counter-clockwise triangles (m, 3), each triangle's body (PUNCH: a pin,
    BLOCK: the plate). ``centres`` (k, 2): the hole centres; ``holes[k]``: hole k's nodes by
    increasing polar angle ``theta`` (radians about its centre: [0, pi] on the half model,
    N + 1 nodes; [0, 2 pi) on the full one, 2N nodes); ``radius``; ``core``: the half-size of
    each pin's rigid core square (length); ``h_min``: the shortest triangle edge; ``full``:
    the full model (else y >= 0)."""

    nodes: np.ndarray
    cells: np.ndarray
    body: np.ndarray
    centres: np.ndarray
    holes: tuple
    theta: np.ndarray
    radius: float
    core: float
    h_min: float
    full: bool

    def hole_facets(self, k: int) -> np.ndarray:
        """(f, 2, 2) end points of hole k's facets, by increasing angle (the full model's last
        facet closes the circle)."""
        ends = self.nodes[self.holes[k]]
        following = np.roll(ends, -1, axis=0) if self.full else ends[1:]
        return np.stack([ends[:len(following)], following], axis=1)


def _disc_points(R: float, n: int, r_out: float, core: float) -> tuple[np.ndarray, np.ndarray]:
    """Points about the origin with y >= 0 (see the module docstring): the hole nodes
    (n + 1, 2) by angle and every other point (plate rings to ``r_out``, pin rings, the core
    square's outline of half-size ``core`` and its inside)."""
    th = np.linspace(0.0, math.pi, n + 1)
    q = 1.0 + math.pi / n
    radii = [R * q ** i for i in range(1, 1 + int(math.log(r_out / R) / math.log(q)))]
    radii += [R / q ** i for i in range(1, 1 + int(math.log(2.0) / math.log(q)))]
    pts = [np.column_stack([r * np.cos(th), r * np.sin(th)]) for r in radii]
    h_c = R * math.pi / n
    r = min(radii) - h_c
    while r > 0.5 * h_c:
        m = max(1, math.ceil(math.pi * r / h_c))
        a = np.linspace(0.0, math.pi, m + 1)
        pts.append(np.column_stack([r * np.cos(a), r * np.sin(a)]))
        r -= h_c
    rest = np.vstack(pts)
    # the rigid core's outline |x| = core, y = core: its edges are edges of the triangulation
    m = max(3, math.ceil(2 * core / h_c))
    s = np.linspace(-core, core, m + 1)
    side = np.linspace(0.0, core, m // 2 + 2)
    outline = np.vstack([np.column_stack([s, np.full_like(s, core)]),
                         np.column_stack([np.full_like(side, -core), side]),
                         np.column_stack([np.full_like(side, core), side])])
    near = np.abs(np.maximum(np.abs(rest[:, 0]), rest[:, 1]) - core) < 0.5 * (s[1] - s[0])
    rest = np.vstack([rest[~near], outline])
    hole = np.column_stack([R * np.cos(th), R * np.sin(th)])
    hole[[0, -1], 1] = 0.0
    rest[np.abs(rest[:, 1]) < 1e-14 * R, 1] = 0.0
    return hole, rest


def _walk(a: float, b: float, size) -> np.ndarray:
    """Points from a to b (inclusive) at the local spacing ``size(t)``, stretched to end at b."""
    ts = [a]
    while ts[-1] < b:
        ts.append(ts[-1] + size(ts[-1]))
    ts = np.array(ts)
    return a + (ts - a) * (b - a) / (ts[-1] - a)


def _full_ring(hole: np.ndarray) -> np.ndarray:
    """The full circle's nodes (2N, 2) by angle in [0, 2 pi) from the half circle's (N + 1)."""
    return np.vstack([hole, hole[-2:0:-1] * (1.0, -1.0)])


def build_pinned_plate_grid(x0: float, x1: float, height: float, centres, radius: float,
                            core: float, spread: float, r_out: float, level: int,
                            full: bool = False) -> PinnedPlateGrid:
    """The grid of the plate ``x0 <= x <= x1``, ``0 <= y <= height`` (``full``: ``|y| <=
    height``) with holes of ``radius`` at ``(c, 0)`` for c in ``centres`` (see the module
    docstring): plate rings out to ``r_out`` about each centre, the lattice bands about the
    box of half-size ``spread`` round the holes; mesh ``level`` 0 .. 4. Lengths in the case's
    unit; ``core``: the rigid core's half-size (length)."""
    R = real("radius", radius, positive=True)
    H = real("height", height, positive=True)
    level = integer("mesh level", level, 0, 4)
    full = boolean("full", full)
    cx = np.atleast_1d(np.asarray(centres, float))
    if not (x0 < cx.min() - r_out and cx.max() + r_out < x1 and r_out < H and r_out > R):
        raise ValueError(f"the rings out to r_out {r_out!r} about the holes at {cx.tolist()!r} "
                         f"must lie inside the plate [{x0!r}, {x1!r}] x [0, {H!r}] and outside "
                         f"the hole (radius {R!r})")
    S = real("spread", spread, positive=True)
    n = HALF_FACETS * 2 ** level
    hole, rest = _disc_points(R, n, r_out, core)
    centres = np.column_stack([cx, np.zeros_like(cx)])
    r_ring = float(np.hypot(*rest.T).max())
    h0 = r_ring * math.pi / n
    lo, hi = cx.min() - S, cx.max() + S

    def band(x, y) -> np.ndarray:
        d = np.maximum.reduce([lo - x, x - hi, y - S, np.zeros_like(x)])
        # band l spans Chebyshev distances (4 h0 (2^l - 1), 4 h0 (2^(l+1) - 1)]
        return np.floor(np.log2(1.0 + d / (4.0 * h0))).astype(int)

    def size(x, y) -> np.ndarray:
        return h0 * 2.0 ** band(np.asarray(x, float), np.asarray(y, float))

    def near_hole(x, y, pad) -> np.ndarray:
        return np.min([np.hypot(x - c, y) for c in cx], axis=0) < r_ring + pad

    lattice = []
    for lv in range(int(band(np.array([x0, x1]), np.array([H, H])).max()) + 1):
        h = h0 * 2.0 ** lv
        X, Y = np.meshgrid(np.arange(math.ceil(x0 / h), math.floor(x1 / h) + 1) * h,
                           np.arange(1, math.floor(H / h) + 1) * h)
        X, Y = X.ravel(), Y.ravel()
        keep = (band(X, Y) == lv) & ~near_hole(X, Y, 0.7 * h)
        keep &= (X - x0 > 0.5 * h) & (x1 - X > 0.5 * h) & (H - Y > 0.5 * h)
        lattice.append(np.column_stack([X[keep], Y[keep]]))
    edges = []
    for xe in (x0, x1):
        ys = _walk(0.0, H, lambda t, xe=xe: float(size(xe, t)))
        edges.append(np.column_stack([np.full_like(ys, xe), ys]))
    xs = _walk(x0, x1, lambda t: float(size(t, H)))
    edges.append(np.column_stack([xs, np.full_like(xs, H)]))
    stops = np.concatenate([[x0], np.ravel(np.column_stack([cx - r_ring, cx + r_ring])), [x1]])
    for a, b in stops.reshape(-1, 2):
        xs = _walk(a, b, lambda t: float(size(t, 0.0)))
        xs = xs[(xs > x0) & (xs < x1)]
        keep = ~near_hole(xs, 0.0 * xs, 0.5 * h0)
        edges.append(np.column_stack([xs[keep], np.zeros(keep.sum())]))
    ring = _full_ring(hole) if full else hole
    others = np.vstack([rest + c for c in centres] + lattice + edges)
    if full:
        others = np.vstack([others, others * (1.0, -1.0)])
    nodes = np.vstack([ring + c for c in centres] + [others])
    _, first = np.unique(np.round(nodes / (1e-9 * max(x1 - x0, H))).astype(np.int64), axis=0,
                         return_index=True)
    first.sort()
    m = len(ring)
    assert np.all(first[:len(cx) * m] == np.arange(len(cx) * m))   # the hole nodes are kept, first
    nodes = nodes[first]
    tri = Delaunay(nodes).simplices
    xy = nodes[tri]
    area = 0.5 * ((xy[:, 1, 0] - xy[:, 0, 0]) * (xy[:, 2, 1] - xy[:, 0, 1])
                  - (xy[:, 2, 0] - xy[:, 0, 0]) * (xy[:, 1, 1] - xy[:, 0, 1]))
    tri = np.where((area < 0)[:, None], tri[:, ::-1], tri)
    area = np.abs(area)
    box = (x1 - x0) * H * (2.0 if full else 1.0)
    ok = area > 1e-12 * box
    tri, area = tri[ok], area[ok]
    assert abs(area.sum() - box) <= 1e-9 * box, "the triangulation does not cover the plate"
    body = np.full(len(tri), BLOCK, np.int32)
    for c in centres:
        r = np.hypot(*(nodes[tri] - c).transpose(2, 0, 1))      # (m, 3)
        inside, outside = r <= R * (1 + 1e-9), r >= R * (1 - 1e-9)
        assert np.all(inside.all(axis=1) | outside.all(axis=1)), "a triangle crosses a hole"
        body[np.hypot(*(nodes[tri].mean(axis=1) - c).T) < R] = PUNCH
    e = nodes[tri] - nodes[np.roll(tri, -1, axis=1)]
    theta = np.arange(2 * n if full else n + 1) * (math.pi / n)
    return PinnedPlateGrid(nodes=nodes, cells=tri.astype(np.int64), body=body, centres=centres,
                           holes=tuple(np.arange(k * m, (k + 1) * m) for k in range(len(cx))),
                           theta=theta, radius=R, core=core,
                           h_min=float(np.linalg.norm(e, axis=2).min()), full=full)
