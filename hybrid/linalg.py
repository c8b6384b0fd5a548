"""Sparse factorization backends behind one small interface.

``factorize(K, backend, schur_dofs)`` returns an object with ``solve(B)`` for a dense
right-hand side (n,) or (n, k), ``flexibility(W)`` = ``W K^-1 W^T`` for a sparse (r, n)
``W``, ``nnz`` (entries stored in the factors) and ``backend`` (the :class:`Backend`
actually used). The default, ``SUPERLU``, needs only scipy. Optional backends import
their packages lazily, so ``import hybrid`` never needs them:

``MUMPS``
    petsc4py (PETSc built with MUMPS), serial, Cholesky of the SPD matrix; ``solve`` of a
    block of right-hand sides is one MUMPS multi-RHS solve (``MatMatSolve``). With
    ``schur_dofs`` the factorization also returns the dense Schur complement of ``K`` on
    those dofs (MUMPS ICNTL(19), reached through PETSc's C API with ctypes because
    petsc4py does not wrap ``MatFactorSetSchurIS``: :mod:`hybrid._mumps_schur`), and
    ``flexibility(W)`` for a ``W`` supported on them costs one small dense Cholesky instead
    of ``r`` sparse solves.
``AUTO``
    ``MUMPS`` if petsc4py with MUMPS is importable, else ``SUPERLU``
    (see :func:`resolve_backend`).

A singular ``K`` raises :class:`numpy.linalg.LinAlgError` in every backend.
"""
from __future__ import annotations

import ctypes
import itertools
from enum import Enum
from functools import lru_cache
from typing import Mapping

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from . import _mumps_schur

__all__ = ["Backend", "available_backends", "condition_estimate", "factorize", "resolve_backend"]


class Backend(str, Enum):
    """Direct solver used for the one factorization of the structure stiffness."""

    SUPERLU = "superlu"
    MUMPS = "mumps"
    AUTO = "auto"


#: A pivot below ``NULL_PIVOT * max|K|`` counts as zero (K singular). An SPD matrix has
#: every Cholesky pivot >= its smallest eigenvalue, so only matrices with a condition
#: number above 1 / NULL_PIVOT = 1e10 can trip this, where the solution would have lost
#: all but a few digits anyway; rounded rigid-body modes give pivots of 1e-16..1e-11.
NULL_PIVOT = 1e-10


#: Columns of ``W^T`` solved at once by the generic ``flexibility`` (memory n x _CHUNK).
_CHUNK = 128


class _Factorization:
    def solve(self, B: np.ndarray) -> np.ndarray:   # pragma: no cover - abstract
        raise NotImplementedError

    def flexibility(self, W: sp.spmatrix) -> np.ndarray:
        """``W K^-1 W^T`` (r, r), symmetric, by solves with chunks of ``W^T``'s columns."""
        WT = sp.csc_matrix(W.T)
        S = np.empty((W.shape[0], W.shape[0]))
        for j in range(0, W.shape[0], _CHUNK):
            S[:, j:j + _CHUNK] = W @ self.solve(WT[:, j:j + _CHUNK].toarray())
        return 0.5 * (S + S.T)


class _SuperLU(_Factorization):
    backend = Backend.SUPERLU
    schur_dofs = None

    def __init__(self, K: sp.spmatrix, schur_dofs=None):
        try:
            self._lu = spla.splu(sp.csc_matrix(K), permc_spec="MMD_AT_PLUS_A",
                                 options={"SymmetricMode": True})
        except RuntimeError as exc:
            raise np.linalg.LinAlgError(f"structure stiffness is singular: {exc}") from exc
        self.nnz = int(self._lu.L.nnz + self._lu.U.nnz)
        scale = abs(K).max() if K.nnz else 0.0
        pivot = abs(self._lu.U.diagonal()).min(initial=np.inf)
        if not pivot > NULL_PIVOT * scale:
            raise np.linalg.LinAlgError(
                f"structure stiffness is singular: smallest pivot {pivot:.3g} <= "
                f"{NULL_PIVOT:g} * max|K| (a rigid-body mode not fixed by the supports?)")

    def solve(self, B: np.ndarray) -> np.ndarray:
        return self._lu.solve(np.asarray(B, float))


# --------------------------------------------------------------------------- MUMPS

#: MUMPS ICNTL(7), the fill-reducing ordering: 0 AMD, 2 AMF, 3 SCOTCH, 4 PORD, 5 METIS,
#: 6 QAMD, 7 automatic. Debian's PETSc/MUMPS has no METIS/SCOTCH in MUMPS (a request
#: for them silently falls back to automatic); PORD gave the smallest factors on the punch
#: meshes (benchmarks/bench_punch.py). With a Schur complement requested MUMPS uses AMD
#: whatever ICNTL(7) says (level 5 punch mesh: 92M factor entries against PORD's 65M).
MUMPS_ORDERING = 4

_MUMPS_ERRORS = {
    -8: "integer workspace too small", -9: "real workspace too small",
    -10: "numerically singular matrix (zero or negative pivot)",
    -13: "memory allocation failed", -17: "internal workspace too small",
    -19: "maximum allowed memory too small", -20: "internal reception buffer too small",
}
_prefix_ids = itertools.count()


@lru_cache(maxsize=None)
@lru_cache(maxsize=None)
def _malloc_trim():
    """glibc's ``malloc_trim``, or None (another C library)."""
    return getattr(ctypes.CDLL(None), "malloc_trim", None)


def _release_freed_memory() -> None:
    """Hand the pages of memory freed so far back to the system before MUMPS allocates its
    workspace (malloc keeps freed heap pages; the assembly's temporaries were ~290 MB of the
    peak at level 5, grading 1.5)."""
    trim = _malloc_trim()
    if trim is not None:
        trim(0)


@lru_cache(maxsize=None)
def _mumps_available() -> bool:
    try:
        PETSc = _mumps_schur.petsc()
        A = PETSc.Mat().createAIJ(size=(1, 1), nnz=1, comm=PETSc.COMM_SELF)
        A.setValue(0, 0, 1.0)
        A.assemble()
        _Mumps._factor(PETSc, A, "hybrid_probe_", ordering=0).destroy()
        A.destroy()
        return True
    except Exception:   # no petsc4py, or PETSc without MUMPS
        return False


#: Rows of ``W`` per block of :func:`_staircase_flexibility`.
_STAIR = 256


def _lower_solve(L: np.ndarray, B: np.ndarray) -> np.ndarray:
    """``L^-1 B`` for a lower triangular ``L``; LAPACK refuses order 0 (rows of ``W`` with no
    entry: a tangential row of a pair whose nodes are held along it)."""
    return sla.solve_triangular(L, B, lower=True, check_finite=False) if len(B) else B


def _staircase_flexibility(SK: np.ndarray, W: sp.csr_matrix) -> np.ndarray:
    """``W SK^-1 W^T`` for a dense SPD ``SK`` (n, n) and a sparse ``W`` (r, n), as ``Y^T Y``
    with ``Y = L^-1 W^T`` (``SK = L L^T``).

    The unknowns are reordered by the first row of ``W`` that touches them, so a column of
    ``W^T`` is zero above the first unknown of its row, and so is its column of ``Y``: rows of
    ``W`` in blocks of ``_STAIR`` solve with the trailing part of ``L`` only, and a block of
    ``Y^T Y`` multiplies only the rows both columns have. With each row's first unknown
    spread evenly (node-to-node pairs, each with its own unknowns) that is about
    (n^2 r + n r^2) / 3 flops besides the Cholesky, against 2 n^2 r for ``cho_solve``."""
    W = sp.csr_matrix(W)
    n, r = SK.shape[0], W.shape[0]
    row_of = np.repeat(np.arange(r), np.diff(W.indptr))
    first_row = np.full(n, r)
    np.minimum.at(first_row, W.indices, row_of)
    order = np.argsort(first_row, kind="stable")
    try:
        L = sla.cholesky(SK[np.ix_(order, order)], lower=True, check_finite=False)
    except np.linalg.LinAlgError as exc:
        raise np.linalg.LinAlgError(
            "structure stiffness is not positive definite: its Schur complement on the "
            f"contact dofs is not ({exc})") from exc
    position = np.empty(n, np.int64)
    position[order] = np.arange(n)
    W = sp.csr_matrix((W.data, position[W.indices], W.indptr), shape=(r, n))
    start = np.full(r, n)
    np.minimum.at(start, row_of, W.indices)
    rows = np.argsort(start, kind="stable")
    W, start = W[rows], start[rows]
    blocks = range(0, r, _STAIR)
    Y = [_lower_solve(L[start[i]:, start[i]:], W[i:i + _STAIR, start[i]:].toarray().T)
         for i in blocks]
    S = np.empty((r, r))
    for a, i in enumerate(blocks):
        for j, Yj in zip(blocks[a:], Y[a:]):
            S[i:i + _STAIR, j:j + _STAIR] = Y[a][start[j] - start[i]:].T @ Yj
            S[j:j + _STAIR, i:i + _STAIR] = S[i:i + _STAIR, j:j + _STAIR].T
    out = np.empty((r, r))
    out[np.ix_(rows, rows)] = S
    return out


class _Mumps(_Factorization):
    backend = Backend.MUMPS

    def __init__(self, K: sp.spmatrix, schur_dofs=None, ordering: int = MUMPS_ORDERING,
                 controls: Mapping[str, float] | None = None):
        """``controls``: extra MUMPS settings by their PETSc names without the prefix,
        e.g. ``{"mat_mumps_icntl_35": 2, "mat_mumps_cntl_7": 1e-12}`` (block low-rank),
        overriding the defaults of :meth:`_factor` (benchmarks/bench_factor_rate.py)."""
        for key in controls or {}:
            if not key.startswith(("mat_mumps_icntl_", "mat_mumps_cntl_")):
                raise ValueError(f"MUMPS controls are named mat_mumps_icntl_N or "
                                 f"mat_mumps_cntl_N, got {key!r}")
        PETSc = _mumps_schur.petsc()
        self._PETSc = PETSc
        K = sp.csr_matrix(K, dtype=float)
        n = K.shape[0]
        if K.shape != (n, n):
            raise ValueError(f"K must be square, got shape {K.shape}")
        K.sum_duplicates()
        K.sort_indices()
        if n and np.diff(K.indptr).min() == 0:
            raise np.linalg.LinAlgError(
                f"structure stiffness is singular: row {int(np.argmin(np.diff(K.indptr)))} "
                "is empty")
        self.n = n
        # PETSc uses K's arrays (no copy; MUMPS makes its own of the upper triangle)
        self._A = PETSc.Mat().createAIJWithArrays(
            size=(n, n), comm=PETSc.COMM_SELF,
            csr=(K.indptr.astype(PETSc.IntType, copy=False),
                 K.indices.astype(PETSc.IntType, copy=False),
                 np.ascontiguousarray(K.data, dtype=PETSc.ScalarType)))
        self._A.assemble()
        # MUMPS Cholesky reads only the upper triangle: make sure it is the whole matrix.
        # (K - K^T) x with x in [1, 2) (fixed seed) is an entry d x_j >= d of any asymmetry d,
        # against round-off of ~(row length) eps max|K|; two matvecs instead of a transpose.
        x = np.random.default_rng(0).uniform(1.0, 2.0, n)
        asym = np.abs(K @ x - K.T @ x).max(initial=0.0)
        if asym > 1e-12 * np.abs(K.data).max(initial=1.0) * 2.0:
            raise ValueError(f"K is not symmetric (max |(K - K^T) x| = {asym:.3g} for x in "
                             "[1, 2)); the MUMPS backend factors symmetric matrices only")
        prefix = f"hybrid_mumps{next(_prefix_ids)}_"
        _release_freed_memory()
        self.schur_dofs = None
        if schur_dofs is not None and len(schur_dofs) and _mumps_schur.library() is not None:
            self.schur_dofs = np.unique(np.asarray(schur_dofs, np.int64))
            if self.schur_dofs[0] < 0 or self.schur_dofs[-1] >= n:
                raise ValueError(f"schur_dofs must lie in 0..{n - 1}")
        self._ksp = self._factor(PETSc, self._A, prefix, ordering, self.schur_dofs,
                                 controls or {})
        self._F = self._ksp.getPC().getFactorMatrix()
        #: floating-point operations of the elimination, MUMPS RINFOG(3)
        self.flops = float(self._F.getMumpsRinfog(3))
        nnz = int(self._F.getMumpsInfog(29))
        self.nnz = nnz if nnz >= 0 else -nnz * 10 ** 6   # MUMPS: < 0 means millions
        self.ordering = int(self._F.getMumpsInfog(7))
        self._schur = (None if self.schur_dofs is None
                       else _mumps_schur.schur_complement(self._F, len(self.schur_dofs)))

    def flexibility(self, W: sp.spmatrix) -> np.ndarray:
        """``W K^-1 W^T``; if ``W`` is supported on ``schur_dofs``, from the Schur complement
        S_K on them: ``K^-1`` restricted to those dofs is ``S_K^-1``."""
        W = sp.csc_matrix(W)
        if self._schur is None:
            return super().flexibility(W)
        used = np.flatnonzero(np.diff(W.indptr))
        if not np.isin(used, self.schur_dofs).all():
            return super().flexibility(W)
        return _staircase_flexibility(self._schur, sp.csr_matrix(W[:, self.schur_dofs]))

    @staticmethod
    def _factor(PETSc, A, prefix: str, ordering: int, schur_dofs=None, controls=None):
        """KSP(preonly) + PC(Cholesky, MUMPS) set up (= factored), or LinAlgError."""
        # SYM=2 (symmetric, LDL^T): with SYM=1 (SPD) MUMPS ignores the null-pivot detection
        # and returns garbage for a floating structure; SYM=2 costs the same here.
        A.setOption(PETSc.Mat.Option.SYMMETRIC, True)
        opts = PETSc.Options()
        # MatMumpsSetIcntl before the factorization is not honoured by PETSc 3.18,
        # the options database is (and is in every version).
        settings = {"mat_mumps_icntl_7": ordering,   # fill-reducing ordering
                    "mat_mumps_icntl_14": 50,        # workspace relaxation (%)
                    "mat_mumps_icntl_24": 1,         # null-pivot detection ...
                    "mat_mumps_cntl_3": NULL_PIVOT,  # ... |pivot| <= CNTL(3) * ||K||
                    **(controls or {})}
        for attempt in range(3):
            for key, value in settings.items():
                opts.setValue(prefix + key, value)
            ksp = PETSc.KSP().create(comm=PETSc.COMM_SELF)
            ksp.setOptionsPrefix(prefix)
            ksp.setOperators(A)
            ksp.setType(PETSc.KSP.Type.PREONLY)
            pc = ksp.getPC()
            pc.setType(PETSc.PC.Type.CHOLESKY)
            pc.setFactorSolverType("mumps")
            pc.setFromOptions()
            pc.setFactorSetUpSolverType()
            F = pc.getFactorMatrix()
            err = None
            try:
                if schur_dofs is not None:
                    _mumps_schur.set_schur_dofs(F, schur_dofs)
                ksp.setUp()
            except PETSc.Error as exc:
                err = exc
            finally:
                for key in settings:
                    opts.delValue(prefix + key)
            info1 = int(F.getMumpsInfog(1))
            info2 = int(F.getMumpsInfog(2))
            null_pivots = int(F.getMumpsInfog(28))
            negative = int(F.getMumpsInfog(12))
            if info1 in (-8, -9, -17, -20) and attempt < 2:   # retry with more workspace
                settings["mat_mumps_icntl_14"] *= 4
                ksp.destroy()
                continue
            if info1 < 0 or null_pivots > 0 or err is not None:
                ksp.destroy()
                what = (f"{null_pivots} null pivot(s)" if null_pivots > 0 and info1 >= 0
                        else _MUMPS_ERRORS.get(info1, f"MUMPS error INFOG(1)={info1}, "
                                               f"INFOG(2)={info2}"))
                if info1 == -10 or (null_pivots > 0 and info1 >= 0):
                    raise np.linalg.LinAlgError(
                        f"structure stiffness is singular: MUMPS found {what} (a rigid-body "
                        "mode not fixed by the supports?)")
                raise np.linalg.LinAlgError(
                    f"MUMPS factorization failed: {what}" + (f" ({err})" if err else ""))
            if negative > 0:
                ksp.destroy()
                raise np.linalg.LinAlgError(
                    f"structure stiffness is not positive definite: MUMPS found {negative} "
                    "negative pivot(s)")
            return ksp
        raise AssertionError("unreachable")  # pragma: no cover

    def _check(self, what: str) -> None:
        info1 = int(self._F.getMumpsInfog(1))
        if info1 < 0:
            raise np.linalg.LinAlgError(
                f"MUMPS {what} failed: " + _MUMPS_ERRORS.get(info1, f"INFOG(1)={info1}"))

    def solve(self, B: np.ndarray) -> np.ndarray:
        PETSc = self._PETSc
        B = np.asarray(B, float)
        if B.shape[:1] != (self.n,) or B.ndim not in (1, 2):
            raise ValueError(f"B must have shape ({self.n},) or ({self.n}, k), got {B.shape}")
        if B.ndim == 1:
            b = PETSc.Vec().createWithArray(np.ascontiguousarray(B), comm=PETSc.COMM_SELF)
            out = np.empty(self.n)
            x = PETSc.Vec().createWithArray(out, comm=PETSc.COMM_SELF)
            self._F.solve(b, x)
            self._check("solve")
            arr = x.getArray(readonly=True)
            if not np.shares_memory(arr, out):
                out[:] = arr
            b.destroy()
            x.destroy()
            return out
        k = B.shape[1]
        if k == 0:
            return np.empty((self.n, 0))
        Bf = np.asfortranarray(B)
        out = np.empty((self.n, k), order="F")
        Bm = PETSc.Mat().createDense((self.n, k), array=Bf, comm=PETSc.COMM_SELF)
        Xm = PETSc.Mat().createDense((self.n, k), array=out, comm=PETSc.COMM_SELF)
        Bm.assemble()
        Xm.assemble()
        self._F.matSolve(Bm, Xm)   # one MUMPS solve with k right-hand sides
        self._check("solve")
        arr = Xm.getDenseArray()
        if not np.shares_memory(arr, out):
            out[:] = arr
        Bm.destroy()
        Xm.destroy()
        return out

    def __del__(self):
        # every handle this object holds, the factor included: petsc4py (3.18) frees a dropped
        # object only at PETSc.garbage_cleanup(), so each solve would leak its factor
        for name in ("_F", "_ksp", "_A"):
            obj = getattr(self, name, None)
            if obj is not None:
                try:
                    obj.destroy()
                except Exception:  # pragma: no cover - interpreter shutdown
                    pass


# --------------------------------------------------------------------------- selection

_BACKENDS = {Backend.SUPERLU: _SuperLU, Backend.MUMPS: _Mumps}
_PROBES = {Backend.SUPERLU: lambda: True, Backend.MUMPS: _mumps_available}


def available_backends() -> list[Backend]:
    """The concrete backends usable in this environment (SUPERLU always)."""
    return [b for b, probe in _PROBES.items() if probe()]


#: ``AUTO`` uses MUMPS from this many unknowns on: below it SuperLU is about as fast and
#: needs no PETSc start-up (~0.4 s once per process). Frictional T2-07 without start-up
#: (benchmarks/results/punch_timing.csv): 3k dofs 0.04 s SuperLU / 0.03 s MUMPS, 11k 0.24
#: / 0.08 s, 45k 1.7 / 0.31 s.
AUTO_MUMPS_SIZE = 10_000


def resolve_backend(backend: Backend | str = Backend.AUTO, size: int = AUTO_MUMPS_SIZE) -> Backend:
    """The concrete backend ``factorize`` uses for ``size`` unknowns: ``AUTO`` -> ``MUMPS``
    if available and ``size >= AUTO_MUMPS_SIZE``, else ``SUPERLU``; a concrete backend is
    returned as is (ImportError later if missing)."""
    backend = Backend(backend)
    if backend is Backend.AUTO:
        use_mumps = size >= AUTO_MUMPS_SIZE and _mumps_available()
        return Backend.MUMPS if use_mumps else Backend.SUPERLU
    return backend


def factorize(K: sp.spmatrix, backend: Backend | str = Backend.SUPERLU,
              schur_dofs: np.ndarray | None = None):
    """Factor the symmetric positive definite ``K`` once with ``backend``.

    ``schur_dofs``: the dofs that later ``flexibility(W)`` calls couple (the columns of
    ``W`` with entries). MUMPS then also forms the Schur complement on them during the
    factorization; SuperLU ignores them.

    With the Schur complement MUMPS is confined to AMD, which breaks ties in the order it
    meets the unknowns: the numbering of ``K`` matters (``benchmarks/bench_ordering.py``;
    for the punch, unknowns sorted by (y, x) need 34 % fewer flops than the mesh's).

    Raises :class:`numpy.linalg.LinAlgError` if ``K`` is singular and ImportError if an
    explicitly requested optional backend is not installed.
    """
    return _BACKENDS[resolve_backend(backend, K.shape[0])](K, schur_dofs)


def condition_estimate(K: sp.spmatrix, factor) -> float:
    """1-norm condition number estimate ``||K||_1 ||K^-1||_1`` of the SPD ``K`` from its
    ``factor`` (Higham-Tisseur block estimator, scipy's ``onenormest``: a few solves; the
    estimate is a lower bound, in practice within a factor ~3 of the true value)."""
    n = K.shape[0]
    inverse = spla.LinearOperator((n, n), matvec=factor.solve, rmatvec=factor.solve,
                                  matmat=factor.solve, dtype=float)
    return float(abs(K).sum(axis=0).max() * spla.onenormest(inverse))
