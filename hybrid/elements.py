"""Quadrilateral elements, each computed for all elements of a block at once.

Natural coordinates (xi, eta) in [-1, 1]^2. Corner nodes are numbered counter-clockwise
from (-1, -1). The 5-node cell has its extra node at (0, -1), the middle of edge 0-1;
its shape function is the piecewise-linear hat ``(1 - |xi|)(1 - eta) / 2`` so that the
edge 0-4-1 matches two 4-node neighbours exactly (a conforming 2:1 transition). The
element is therefore integrated in its two halves xi < 0 and xi > 0.

* :class:`Q4`, :class:`Q5` -- displacement elements, ``K = int B^T D B``.
* :class:`PS4` -- the Pian-Sumihara 5-beta hybrid-stress quadrilateral.
* :class:`PS5` -- its 5-node partner with 7 stress parameters.

For the hybrid elements (Hellinger-Reissner form of the paper's Eqs. 10-19)
``H = int P^T C P``, ``G = int P^T B``, ``K = G^T H^-1 G`` and the stress parameters
are ``beta = H^-1 G q`` (Eq. 16), ``sigma = P beta``. The higher stress modes are
tensor components in natural coordinates, transformed with the Jacobian at the element
centre (Pian & Sumihara 1984): ``tau^{xi xi} = beta_4 eta``, ``tau^{eta eta} = beta_5 xi``;
PS5 adds ``tau^{xi xi} = beta_6 xi`` and ``tau^{xi eta} = beta_7 xi eta``, each of which
works against one displacement mode of the mid-side node only.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

__all__ = ["Element", "Q4", "Q5", "PS4", "PS5", "ELEMENTS", "ElementMatrices", "element_matrices",
           "partner_element"]

_G2 = np.array([-1.0, 1.0]) / np.sqrt(3.0)
_CORNERS = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]])


def _gauss_2x2(x_lo: float = -1.0, x_hi: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    half = 0.5 * (x_hi - x_lo)
    xs = 0.5 * (x_hi + x_lo) + half * _G2
    pts = np.array([[x, e] for e in _G2 for x in xs])
    return pts, np.full(4, half)


def _bilinear(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    x, e = xi[:, 0], xi[:, 1]
    N = 0.25 * np.stack([(1 - x) * (1 - e), (1 + x) * (1 - e), (1 + x) * (1 + e), (1 - x) * (1 + e)], 1)
    dN = 0.25 * np.stack(
        [
            np.stack([-(1 - e), -(1 - x)], 1),
            np.stack([(1 - e), -(1 + x)], 1),
            np.stack([(1 + e), (1 + x)], 1),
            np.stack([-(1 + e), (1 - x)], 1),
        ],
        1,
    )
    return N, dN


def _five_node(xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    N4, dN4 = _bilinear(xi)
    x, e = xi[:, 0], xi[:, 1]
    s = np.sign(x)
    N5 = 0.5 * (1 - np.abs(x)) * (1 - e)
    dN5 = np.stack([-0.5 * s * (1 - e), -0.5 * (1 - np.abs(x))], 1)
    N = np.concatenate([N4, N5[:, None]], 1)
    dN = np.concatenate([dN4, dN5[:, None, :]], 1)
    N[:, :2] -= 0.5 * N5[:, None]
    dN[:, :2] -= 0.5 * dN5[:, None, :]
    return N, dN


@dataclass(frozen=True)
class ElementMatrices:
    """Per-element results for a block of ``ne`` elements of one type.

    ``K``: (ne, 2n, 2n) stiffness with interleaved dofs ``[u0x, u0y, u1x, ...]``.
    ``recovery``: (ne, nbeta, 2n) map q_e -> beta (hybrid) or ``None`` (displacement).
    ``J0``: (ne, 2, 2) centre Jacobian ``[[dx/dxi, dy/dxi], [dx/deta, dy/deta]]``.
    """

    K: np.ndarray
    recovery: np.ndarray | None
    J0: np.ndarray


class Element:
    """Base class: subclasses set ``name``, ``nnodes``, ``nbeta`` and the shape functions."""

    name: ClassVar[str]
    nnodes: ClassVar[int]
    nbeta: ClassVar[int] = 0
    hybrid: ClassVar[bool] = False

    # --- geometry --------------------------------------------------------------------
    @classmethod
    def quadrature(cls) -> tuple[np.ndarray, np.ndarray]:
        return _gauss_2x2()

    @classmethod
    def shape(cls, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Shape functions N (nq, n) and natural derivatives dN (nq, n, 2) at points xi (nq, 2)."""
        return _bilinear(xi)

    @classmethod
    def check_points(cls) -> np.ndarray:
        """Natural points where the Jacobian must be positive (corners of each smooth piece)."""
        return _CORNERS

    @classmethod
    def jacobian(cls, X: np.ndarray, xi: np.ndarray, inverse: bool = True):
        """J (ne, nq, 2, 2) with ``J[..., a, i] = d x_i / d xi_a``, det J, and (if ``inverse``)
        dN/dx (ne, nq, n, 2)."""
        _, dN = cls.shape(xi)
        J = np.matmul(dN.transpose(0, 2, 1)[None], X[:, None])
        det = J[..., 0, 0] * J[..., 1, 1] - J[..., 0, 1] * J[..., 1, 0]
        if not inverse:
            return J, det, None
        inv = np.empty_like(J)
        inv[..., 0, 0] = J[..., 1, 1]
        inv[..., 1, 1] = J[..., 0, 0]
        inv[..., 0, 1] = -J[..., 0, 1]
        inv[..., 1, 0] = -J[..., 1, 0]
        with np.errstate(divide="ignore", invalid="ignore"):
            inv /= det[..., None, None]
        dNdx = np.matmul(dN[None], inv.transpose(0, 1, 3, 2))
        return J, det, dNdx

    @classmethod
    def validate(cls, X: np.ndarray, cell_ids: np.ndarray) -> None:
        """Raise ``ValueError`` naming the element if it is inverted or degenerate."""
        _, det, _ = cls.jacobian(X, cls.check_points(), inverse=False)
        _, detq, _ = cls.jacobian(X, cls.quadrature()[0], inverse=False)
        det = np.concatenate([det, detq], 1)
        size = np.ptp(X, axis=1).max(axis=1)
        bad = ~(det > 1e-10 * size[:, None] ** 2)
        if bad.any():
            e = int(np.flatnonzero(bad.any(axis=1))[0])
            raise ValueError(
                f"{cls.name} element (cell {int(cell_ids[e])}) is inverted or degenerate: "
                f"Jacobian determinant {det[e].min():.3e} <= 0 (nodes {X[e].tolist()}); "
                "corners must be counter-clockwise and the element convex"
            )

    @staticmethod
    def strain_matrix(dNdx: np.ndarray) -> np.ndarray:
        """B (ne, nq, 3, 2n): engineering strains from interleaved nodal displacements."""
        ne, nq, n, _ = dNdx.shape
        B = np.zeros((ne, nq, 3, 2 * n))
        B[..., 0, 0::2] = dNdx[..., 0]
        B[..., 1, 1::2] = dNdx[..., 1]
        B[..., 2, 0::2] = dNdx[..., 1]
        B[..., 2, 1::2] = dNdx[..., 0]
        return B

    @staticmethod
    def centre_jacobian(X: np.ndarray) -> np.ndarray:
        _, dN = _bilinear(np.zeros((1, 2)))
        return np.einsum("na,eni->eai", dN[0], X[:, :4])

    # --- hybrid stress modes ---------------------------------------------------------
    @classmethod
    def stress_modes(cls, xi: np.ndarray, J0: np.ndarray) -> np.ndarray:
        """P (ne, nq, 3, nbeta) at natural points xi (nq, 2), or per element (ne, nq, 2)."""
        raise NotImplementedError(f"{cls.name} is a displacement element and has no stress modes")

    # --- matrices --------------------------------------------------------------------
    @classmethod
    def matrices(cls, X: np.ndarray, C: np.ndarray) -> ElementMatrices:
        """Element matrices for coordinates X (ne, n, 2) and compliances C (ne, 3, 3)."""
        xi, w = cls.quadrature()
        _, det, dNdx = cls.jacobian(X, xi)
        B = cls.strain_matrix(dNdx)
        wdet = det * w
        J0 = cls.centre_jacobian(X)
        ne, nq = wdet.shape
        if not cls.hybrid:
            DB = np.matmul(np.linalg.inv(C)[:, None], B) * wdet[..., None, None]
            K = np.matmul(B.reshape(ne, nq * 3, -1).transpose(0, 2, 1), DB.reshape(ne, nq * 3, -1))
            return ElementMatrices(K, None, J0)
        P = cls.stress_modes(xi, J0)
        Pw = (P * wdet[..., None, None]).reshape(ne, nq * 3, -1).transpose(0, 2, 1)
        H = np.matmul(Pw, np.matmul(C[:, None], P).reshape(ne, nq * 3, -1))
        G = np.matmul(Pw, B.reshape(ne, nq * 3, -1))
        R = np.linalg.solve(H, G)
        K = np.matmul(G.transpose(0, 2, 1), R)
        K = 0.5 * (K + K.transpose(0, 2, 1))
        return ElementMatrices(K, R, J0)


def _tensor_mode(ga: np.ndarray, gb: np.ndarray) -> np.ndarray:
    """Cartesian stress (ne, 3) of the symmetric natural tensor ``(g_a g_b + g_b g_a) / 2``."""
    return np.stack([ga[:, 0] * gb[:, 0], ga[:, 1] * gb[:, 1],
                     0.5 * (ga[:, 0] * gb[:, 1] + ga[:, 1] * gb[:, 0])], 1)


def _ps_modes(xi: np.ndarray, J0: np.ndarray, nbeta: int) -> np.ndarray:
    ne = J0.shape[0]
    xi = np.broadcast_to(xi, (ne,) + xi.shape[-2:])
    P = np.zeros((ne, xi.shape[1], 3, nbeta))
    P[:, :, [0, 1, 2], [0, 1, 2]] = 1.0
    g_xi, g_eta = J0[:, 0, :], J0[:, 1, :]
    x, e = xi[..., 0, None], xi[..., 1, None]
    m_xx = _tensor_mode(g_xi, g_xi)[:, None, :]
    m_ee = _tensor_mode(g_eta, g_eta)[:, None, :]
    P[..., 3] = m_xx * e
    P[..., 4] = m_ee * x
    if nbeta > 5:
        m_xe = 2.0 * _tensor_mode(g_xi, g_eta)[:, None, :]
        P[..., 5] = m_xx * x
        P[..., 6] = m_xe * (x * e)
    return P


class Q4(Element):
    """Bilinear displacement quadrilateral, 2x2 Gauss."""

    name = "q4"
    nnodes = 4


class _FiveNode:
    nnodes = 5

    @classmethod
    def quadrature(cls):
        p1, w1 = _gauss_2x2(-1.0, 0.0)
        p2, w2 = _gauss_2x2(0.0, 1.0)
        return np.concatenate([p1, p2]), np.concatenate([w1, w2])

    @classmethod
    def shape(cls, xi):
        return _five_node(xi)

    @classmethod
    def check_points(cls):
        halves = np.array([[-1, -1], [0, -1], [0, 1], [-1, 1], [0, -1], [1, -1], [1, 1], [0, 1]], float)
        halves[:, 0] += np.array([0, -1, -1, 0, 1, 0, 0, 1]) * 1e-9  # stay inside each half
        return halves


class Q5(_FiveNode, Q4):
    """5-node displacement transition element (bilinear plus a mid-side hat on edge 0-1)."""

    name = "q5"


class PS4(Element):
    """Pian-Sumihara 4-node, 5-beta assumed-stress hybrid quadrilateral."""

    name = "ps4"
    nnodes = 4
    nbeta = 5
    hybrid = True

    @classmethod
    def stress_modes(cls, xi, J0):
        return _ps_modes(xi, J0, cls.nbeta)


class PS5(_FiveNode, PS4):
    """5-node, 7-beta hybrid transition element (mid-side node on edge 0-1)."""

    name = "ps5"
    nbeta = 7


ELEMENTS: dict[str, type[Element]] = {cls.name: cls for cls in (Q4, Q5, PS4, PS5)}
_PARTNERS = {("ps4", 4): PS4, ("ps4", 5): PS5, ("ps5", 4): PS4, ("ps5", 5): PS5,
             ("q4", 4): Q4, ("q4", 5): Q5, ("q5", 4): Q4, ("q5", 5): Q5}


def partner_element(element: str, nnodes: int) -> type[Element]:
    """The element of ``element``'s family for cells of ``nnodes`` nodes (ps4 <-> ps5, q4 <-> q5)."""
    key = (str(element).lower(), int(nnodes))
    if key not in _PARTNERS:
        raise ValueError(f"unknown element {element!r} for {nnodes}-node cells; "
                         f"choose one of {sorted(ELEMENTS)}")
    return _PARTNERS[key]


#: Elements computed together: the batched temporaries of one chunk (~20 MB for ps5)
#: stay in cache-sized pieces; one block of a million cells would need gigabytes.
ELEMENT_CHUNK = 8192


def element_matrices(element: type[Element], X: np.ndarray, C: np.ndarray,
                     cell_ids: np.ndarray | None = None) -> ElementMatrices:
    """Validate the geometry, then compute the matrices of all elements (vectorized over
    chunks of ``ELEMENT_CHUNK`` elements)."""
    X = np.asarray(X, float)
    ids = np.arange(len(X)) if cell_ids is None else cell_ids
    C = np.broadcast_to(C, (len(X), 3, 3))
    if len(X) <= ELEMENT_CHUNK:
        element.validate(X, ids)
        return element.matrices(X, C)
    out = None
    for s in range(0, len(X), ELEMENT_CHUNK):
        chunk = slice(s, s + ELEMENT_CHUNK)
        element.validate(X[chunk], ids[chunk])
        part = element.matrices(X[chunk], C[chunk])
        if out is None:
            out = ElementMatrices(*(None if a is None else np.empty((len(X),) + a.shape[1:])
                                    for a in (part.K, part.recovery, part.J0)))
        for a, b in ((out.K, part.K), (out.recovery, part.recovery), (out.J0, part.J0)):
            if a is not None:
                a[chunk] = b
    return out
