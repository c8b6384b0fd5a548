"""Global assembly, stress recovery and a general linear elastic solve."""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Mapping, Sequence, Union

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .elements import Element, ElementMatrices, element_matrices, partner_element
from .materials import Material
from .mesh import Mesh

__all__ = ["Assembly", "assemble", "assemble_stiffness", "element_stresses", "solve_linear",
           "edge_load"]

MaterialSpec = Union[Material, Sequence[Material]]


def _cell_compliances(mesh: Mesh, material: MaterialSpec) -> np.ndarray:
    if isinstance(material, Material):
        return np.broadcast_to(material.compliance, (mesh.ncells, 3, 3))
    mats = list(material)
    if len(mats) != mesh.ncells:
        raise ValueError(f"got {len(mats)} materials for {mesh.ncells} cells")
    keys = np.fromiter(map(id, mats), np.int64, len(mats))
    _, first, index = np.unique(keys, return_index=True, return_inverse=True)
    return np.stack([mats[i].compliance for i in first])[index]


@dataclass(frozen=True, eq=False)
class Assembly:
    """The assembled stiffness of a mesh and the per-block element data for recovery.

    ``blocks`` maps node count to ``(element class, cell_ids, connectivity, ElementMatrices)``.
    """

    mesh: Mesh
    K: sp.csr_matrix
    blocks: dict
    #: wall times (s): ``elements`` (validation + element matrices), ``sparse`` (global K)
    times: dict = field(default_factory=dict, compare=False)

    def stresses(self, u: np.ndarray, xi: np.ndarray = np.zeros((1, 2))) -> np.ndarray:
        """Stresses (ncells, npts, 3) ``[s_x, s_y, t_xy]`` at natural points ``xi`` (npts, 2).

        Hybrid elements return ``P(xi) beta``; displacement elements ``D B(xi) q``.
        """
        u = np.asarray(u, float)
        xi = np.atleast_2d(np.asarray(xi, float))
        out = np.empty((self.mesh.ncells, len(xi), 3))
        for element, ids, conn, mats, C in self.blocks.values():
            q = u[self.mesh.cell_dofs(conn)]
            if element.hybrid:
                beta = np.einsum("ebj,ej->eb", mats.recovery, q)
                P = element.stress_modes(xi, mats.J0)
                out[ids] = np.einsum("eqkb,eb->eqk", P, beta)
            else:
                X = self.mesh.nodes[conn]
                _, _, dNdx = element.jacobian(X, xi)
                B = element.strain_matrix(dNdx)
                eps = np.einsum("eqkj,ej->eqk", B, q)
                out[ids] = np.einsum("ekl,eql->eqk", np.linalg.inv(C), eps)
        return out


    def stresses_at(self, u: np.ndarray, cells: np.ndarray, xi: np.ndarray) -> np.ndarray:
        """Stresses (k, 3) of cell ``cells[i]`` at its natural point ``xi[i]`` (k, 2)."""
        u = np.asarray(u, float)
        cells = np.asarray(cells, np.int64)
        xi = np.asarray(xi, float).reshape(-1, 2)
        out = np.empty((len(cells), 3))
        for element, ids, conn, mats, C in self.blocks.values():
            local = -np.ones(self.mesh.ncells, np.int64)
            local[ids] = np.arange(len(ids))
            k = np.flatnonzero(local[cells] >= 0)
            if not len(k):
                continue
            e = local[cells[k]]
            q = u[self.mesh.cell_dofs(conn[e])]
            if element.hybrid:
                beta = np.einsum("ebj,ej->eb", mats.recovery[e], q)
                P = element.stress_modes(xi[k, None, :], mats.J0[e])[:, 0]
                out[k] = np.einsum("ekb,eb->ek", P, beta)
            else:
                N, dN = element.shape(xi[k])
                X = self.mesh.nodes[conn[e]]
                J = np.einsum("kna,kni->kai", dN, X)
                dNdx = np.einsum("kna,kia->kni", dN, np.linalg.inv(J))
                B = element.strain_matrix(dNdx[:, None])[:, 0]
                out[k] = np.einsum("ekl,el->ek", np.linalg.inv(C[e]), np.einsum("ekj,ej->ek", B, q))
        return out


def _csr_from_blocks(n: int, parts: list[tuple[np.ndarray, np.ndarray]]) -> sp.csr_matrix:
    total = sum(Ke.size for _, Ke in parts)
    index = np.int32 if max(n, total) < 2 ** 31 else np.int64
    rows, cols = np.empty(total, index), np.empty(total, index)
    vals = np.empty(total)
    at = 0
    for dofs, Ke in parts:
        ne, m = dofs.shape
        block = slice(at, at + Ke.size)
        rows[block].reshape(ne, m, m)[...] = dofs[:, :, None]
        cols[block].reshape(ne, m, m)[...] = dofs[:, None, :]
        vals[block] = Ke.reshape(-1)
        at += Ke.size
    K = sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()
    K.sum_duplicates()
    return K


def assemble(mesh: Mesh, material: MaterialSpec, element: str = "ps4") -> Assembly:
    """Element matrices of every cell and the global stiffness (see :func:`assemble_stiffness`)."""
    t0 = time.perf_counter()
    C_all = _cell_compliances(mesh, material)
    blocks, parts = {}, []
    for n, (ids, conn) in mesh.blocks.items():
        cls: type[Element] = partner_element(element, n)
        C = np.ascontiguousarray(C_all[ids])
        mats: ElementMatrices = element_matrices(cls, mesh.nodes[conn], C, ids)
        blocks[n] = (cls, ids, conn, mats, C)
        parts.append((mesh.cell_dofs(conn), mats.K))
    t1 = time.perf_counter()
    K = _csr_from_blocks(mesh.ndofs, parts)
    return Assembly(mesh, K, blocks, {"elements": t1 - t0, "sparse": time.perf_counter() - t1})


def assemble_stiffness(mesh: Mesh, material: MaterialSpec, element: str = "ps4") -> sp.csr_matrix:
    """Global stiffness (2N, 2N), interleaved dofs ``[u0x, u0y, u1x, u1y, ...]``.

    ``element`` names the family: ``"ps4"`` (hybrid; 5-node cells use ``ps5``) or ``"q4"``
    (displacement; 5-node cells use ``q5``). ``material`` is one :class:`Material` or
    one per cell. Units: force / length per unit thickness.
    """
    return assemble(mesh, material, element).K


def element_stresses(mesh: Mesh, material: MaterialSpec, u: np.ndarray, element: str = "ps4",
                     xi: np.ndarray = np.zeros((1, 2))) -> np.ndarray:
    """Element stresses (ncells, npts, 3) ``[s_x, s_y, t_xy]`` (tension positive) for nodal
    displacements ``u`` (2N,), at natural points ``xi`` (default: the element centre)."""
    return assemble(mesh, material, element).stresses(u, xi)


def edge_load(mesh: Mesh, edge_nodes: Sequence[int], traction: Sequence[float]) -> np.ndarray:
    """Consistent nodal forces (2N,) of a constant traction (force / length) on the polyline
    through ``edge_nodes`` (in order), for elements with linear edge interpolation."""
    f = np.zeros(mesh.ndofs)
    idx = np.asarray(edge_nodes, dtype=np.int64)
    seg = np.linalg.norm(np.diff(mesh.nodes[idx], axis=0), axis=1)
    share = np.zeros(len(idx))
    share[:-1] += 0.5 * seg
    share[1:] += 0.5 * seg
    t = np.asarray(traction, float)
    f[2 * idx] += share * t[0]
    f[2 * idx + 1] += share * t[1]
    return f


def solve_linear(K: sp.spmatrix, f: np.ndarray, fixed: Mapping[int, float] | None = None) -> np.ndarray:
    """Solve ``K u = f`` with prescribed dofs ``fixed`` ({dof: value}); returns u (2N,).

    Raises ``np.linalg.LinAlgError`` if the constrained system is singular (e.g. an
    unrestrained rigid-body mode).
    """
    n = K.shape[0]
    u = np.zeros(n)
    fixed = dict(fixed or {})
    fdofs = np.fromiter(fixed.keys(), dtype=np.int64, count=len(fixed))
    u[fdofs] = np.fromiter(fixed.values(), dtype=float, count=len(fixed))
    free = np.setdiff1d(np.arange(n), fdofs)
    K = sp.csr_matrix(K)
    rhs = np.asarray(f, float)[free] - K[free][:, fdofs] @ u[fdofs]
    Kff = K[free][:, free].tocsc()
    try:
        lu = spla.splu(Kff)
    except RuntimeError as exc:
        raise np.linalg.LinAlgError(f"stiffness is singular on the free dofs: {exc}") from exc
    u[free] = lu.solve(rhs)
    if not np.isfinite(u).all():
        raise np.linalg.LinAlgError("stiffness is singular on the free dofs (non-finite solution)")
    return u
