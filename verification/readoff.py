"""Read-off of a solved Nitsche model on its holes and contact interfaces (generic: no scene).

:func:`stress_field` (the stress of each cell's own body, evaluated at points),
:func:`facet_midpoint_stress` (polar hole-edge stresses at facet midpoints) and
:func:`facet_zones` (the contact / stick / slip fractions of each facet of one hole).
"""
from __future__ import annotations

import numpy as np
import ufl
from mpi4py import MPI
from petsc4py import PETSc
from dolfinx import fem

from hybrid.recovery import polar_stress

from . import _compat as C
from .forms import NitscheForms
from .tags import BLOCK, PUNCH
from .model import Model

__all__ = ["stress_field", "facet_midpoint_stress", "facet_zones"]


def _allreduce(comm, a: np.ndarray, op) -> np.ndarray:
    a = np.ascontiguousarray(a)
    out = np.empty_like(a)
    comm.Allreduce(a, out, op=op)
    return out


def stress_field(model: Model, stress, degree: int):
    """The UFL Voigt ``stress`` (each cell's own body and material, e.g.
    :attr:`NitscheForms.stress`), interpolated exactly into the DG space of ``degree``, and
    ``stress_at(points (n, 2)) -> (n, 3)`` (see :func:`_evaluate`)."""
    S = C.dg_vector_space(model.msh, degree, 3)
    sigma = fem.Function(S, name="stress")
    sigma.interpolate(C.expression(stress, S))
    sigma.x.scatter_forward()

    def stress_at(points: np.ndarray) -> np.ndarray:
        return _evaluate(model, sigma, points)

    return sigma, stress_at


def facet_midpoint_stress(stress_at, facets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The polar angles (f,) (radians, (-pi, pi]) of the midpoints of the hole ``facets``
    (f, 2, 2) (their end points) and the stress there in polar components (f, 3)
    ``[sigma_rr, sigma_tt, tau_rt]`` from ``stress_at`` (collective). A quadratic triangle's
    linear stress is most accurate at its edge midpoints: at the vertices it oscillates from
    node to node by up to ~10 % at a stress concentration."""
    pts = facets.mean(axis=1)
    th = np.arctan2(pts[:, 1], pts[:, 0])
    return th, polar_stress(stress_at(pts), th)


def _evaluate(model: Model, f, points: np.ndarray, prefer_block: bool = True) -> np.ndarray:
    """Values of ``f`` at points (n, 2): the average over the containing cells of one body
    (the block if any block cell contains the point anywhere in the communicator, else the
    punch; ``prefer_block=False`` swaps the preference), NaN outside the mesh."""
    comm = model.comm
    n = len(points)
    vs = int(np.prod(f.ufl_shape)) if f.ufl_shape else 1
    p3 = np.zeros((n, 3))
    p3[:, :2] = points
    hits = C.colliding_cells(model.msh, p3) if n else []
    owned = model.n_owned_cells
    first, second = (BLOCK, PUNCH) if prefer_block else (PUNCH, BLOCK)
    has_first = np.zeros(n, dtype=np.int32)
    hits = [cells[cells < owned] for cells in hits]
    for i, cells in enumerate(hits):
        if np.any(model.body[cells] == first):
            has_first[i] = 1
    if comm.size > 1:
        has_first = _allreduce(comm, has_first, MPI.MAX)
    pidx, cidx = [], []
    for i, cells in enumerate(hits):
        cells = cells[model.body[cells] == (first if has_first[i] else second)]
        pidx.extend([i] * len(cells))
        cidx.extend(cells.tolist())
    sums = np.zeros((n, vs))
    cnt = np.zeros(n)
    if pidx:
        pidx_a = np.asarray(pidx, dtype=np.int64)
        vals = f.eval(p3[pidx_a], np.asarray(cidx, dtype=np.int32))
        np.add.at(sums, pidx_a, np.asarray(vals).reshape(len(pidx_a), vs))
        np.add.at(cnt, pidx_a, 1.0)
    if comm.size > 1:
        sums = _allreduce(comm, sums, MPI.SUM)
        cnt = _allreduce(comm, cnt, MPI.SUM)
    out = np.full((n, vs), np.nan)
    ok = cnt > 0
    out[ok] = sums[ok] / cnt[ok, None]
    return out


def facet_zones(model: Model, forms: NitscheForms, dS, centre, radius: float) -> dict:
    """Per facet of the hole of ``radius`` about ``centre`` (x, y) (by increasing angle about
    it): its angles (degrees, ``theta_lo`` in (-180, 180], ``theta_hi - theta_lo`` its span)
    and the fractions of its quadrature weight in each zone of
    ``forms.zones``, from the zone integrals over the interface measure ``dS`` (that hole's
    facets) tested with a DG0 function on the facet's plate cell (gathered over the ranks)."""
    msh = model.msh
    Q0 = C.scalar_space(msh, "DG", 0)
    v = ufl.TestFunction(Q0)
    owned = model.n_owned_cells
    cell_dof = C.dofmap_array(Q0)[:owned, 0]
    one = fem.Constant(msh, C.ScalarType(1.0))

    def per_cell(expr) -> np.ndarray:
        L = fem.form(expr * model.block_side(v) * dS)
        b = C.create_vector(L)
        with b.localForm() as bl:
            bl.set(0.0)
        C.assemble_vector(b, L)
        b.ghostUpdate(addv=PETSc.InsertMode.ADD, mode=PETSc.ScatterMode.REVERSE)
        out = b.array_r[cell_dof].copy()
        b.destroy()
        return out

    length = per_cell(one)
    on = np.flatnonzero(length > 0.0)
    R = radius
    xy = msh.geometry.x[:, :2][C.geometry_dofmap(msh)[on]] - np.asarray(centre, float)
    on_circle = np.abs(np.hypot(xy[..., 0], xy[..., 1]) - R) <= 1e-9 * R
    angles = np.arctan2(xy[..., 1], xy[..., 0])[on_circle].reshape(len(on), 2)
    angles = np.sort(angles, axis=1)
    # a facet across theta = pi (a full circle) runs from its upper end to its lower + 2 pi
    across = angles[:, 1] - angles[:, 0] > np.pi
    angles[across] = np.column_stack([angles[across, 1], angles[across, 0] + 2 * np.pi])
    cols = [angles.T]
    for name in ("contact", "stick", "slip"):
        zone = forms.zones[name]
        cols.append(per_cell(zone)[on] / length[on] if zone is not None
                    else np.full(len(on), np.nan))
    table = np.vstack(model.comm.allgather(np.vstack(cols).T))
    table = table[np.argsort(table[:, 0])]
    keys = ("theta_lo", "theta_hi", "contact", "stick", "slip")
    out = {k: table[:, i] for i, k in enumerate(keys)}
    out["theta_lo"], out["theta_hi"] = np.degrees(out["theta_lo"]), np.degrees(out["theta_hi"])
    return out
