"""The discrete model of a two-body case in dolfinx (generic: no scene): mesh, tags, spaces,
materials, supports.

One mesh holds both bodies (cell tags PUNCH and BLOCK of :mod:`verification.tags`: the loading
body and the loaded one); they share nodes along the contact interfaces, whose facets are
interior facets of the mesh. The unknown is one continuous vector field with four components
``(u_p, u_b)``: the first body's displacement (active on its cells) and the second's. Dofs of
a body's field not touched by that body's cells are pinned to zero; they are found from the
diagonal of an assembled body mass matrix (an assembled, ghost-updated indicator, so the
decision is the same on every rank in parallel). A scene (:mod:`verification.scenes`)
subclasses :class:`Model`: its mesh and tags, n, t, g0, driver and supports.

What the case is comes from its solver-neutral description (:func:`hybrid.describe`,
:mod:`hybrid.description`): :func:`boundary_markers` tags the facets on the described
boundaries' curves, :meth:`Model.described_supports` turns the described supports into
Dirichlet conditions, :meth:`Model.friction_coefficient` reads the interfaces' friction.
"""
from __future__ import annotations

import numpy as np
import ufl
import hybrid
from mpi4py import MPI
from dolfinx import fem
from dolfinx import mesh as dmesh

from . import _compat as C
from .tags import BLOCK, INTERFACE, PUNCH, REACTED, SYMMETRY

__all__ = ["Model", "nitsche_modulus", "split", "pressures", "boundary_markers"]


def boundary_markers(desc, tags: dict, tol: float) -> dict:
    """Facet markers ``{tag: marker}`` of the described boundaries ``tags`` ``{tag: boundary
    name}`` of the description ``desc`` (:class:`hybrid.description.SceneDescription`): a
    point (dolfinx's (3, n) array) is on the boundary within ``tol`` (length) of its curves."""
    return {tag: (lambda x, b=desc.boundary(name): b.distance(x[:2].T) <= tol)
            for tag, name in tags.items()}


def nitsche_modulus(D: np.ndarray, normals=((0.0, 1.0),)) -> float:
    """The modulus E of one side in the Nitsche parameter: the constant of the trace
    inequality behind the Nitsche stability condition, ``sup |sigma(e) n|^2 / (e.D e)`` =
    the largest eigenvalue of ``N D N^T`` (``N``: the 2 x 3 Voigt traction operator of the
    unit normal n), maximized over ``normals`` (k, 2). For n = e_y (the default, the punch)
    it is the largest eigenvalue of ``D[1:, 1:]`` (rows/columns sigma_y, tau_xy); for an
    isotropic body lambda + 2 mu at any n; for the shear-soft orthotropic blocks it is far
    below max(E_a, E_b), which would over-penalize by up to ~500 times."""
    D = np.asarray(D, float)
    n = np.atleast_2d(np.asarray(normals, float))
    N = np.zeros((len(n), 2, 3))
    N[:, 0, 0] = N[:, 1, 2] = n[:, 0]
    N[:, 1, 1] = N[:, 0, 2] = n[:, 1]
    return float(np.linalg.eigvalsh(np.einsum("kij,jl,kml->kim", N, D, N)).max())


def split(u):
    """(punch, block) 2-vectors of a 4-component field (or of the first four components of
    a mixed one)."""
    return ufl.as_vector([u[0], u[1]]), ufl.as_vector([u[2], u[3]])


def pressures(u):
    """(punch, block) pressures of a mixed field: its components 4 and 5 (see
    :attr:`Model.mixed`)."""
    return u[4], u[5]


class Model:
    """Mesh, tags, spaces, indicator functions, materials and supports of one discretization
    (a scene's subclass sets the mesh, n, t, g0, driver and supports; see the module docstring).

    ``top``: the driver's displacement (a Constant), the value of its Dirichlet condition;
    ``top_dofs``: its dofs; ``top_x``: a second driven displacement (a Constant) where the
    scene has one, else None; ``top_x_dofs`` (None without): its dofs. ``normal`` /
    ``tangent``: the interface's unit normal n (the block's outward normal) and tangent t as
    UFL vectors; :meth:`initial_gap`: g0 at interface points; ``traction``: the scale of the
    model's distributed load (a Constant, stress units, moved along the load path by
    :class:`verification.nonlinear.PathSolver`; None without one) and :meth:`load_work` its
    virtual work; ``interface_tags``: the facet tags of the contact interfaces.
    """

    top_x = None
    top_x_dofs = None
    traction = None
    #: the facet tags of the contact interfaces (one Nitsche measure over all of them)
    interface_tags = (INTERFACE,)

    def _mesh(self, cells: np.ndarray, nodes: np.ndarray, quad: bool, block_marker,
              markers: dict) -> None:
        """The dolfinx mesh of the numpy grid (given on rank 0, distributed), the cell tags
        (BLOCK where ``block_marker`` holds at all of a cell's vertices, else PUNCH) and the
        facet tags ``{tag: marker}`` (the tagged lines may meet only at vertices)."""
        comm = self.comm
        if comm.rank != 0:
            cells = np.empty((0, cells.shape[1]), np.int64)
            nodes = np.empty((0, 2), np.float64)
        msh = C.create_mesh(comm, cells, nodes, quad)
        self.msh = msh
        tdim, fdim = 2, 1
        msh.topology.create_connectivity(fdim, tdim)
        msh.topology.create_connectivity(tdim, fdim)
        msh.topology.create_connectivity(0, tdim)
        msh.topology.create_connectivity(tdim, tdim)   # cell dofs (dolfinx 0.9 needs it)
        cmap = msh.topology.index_map(tdim)
        self.n_owned_cells = cmap.size_local
        self.num_cells_global = cmap.size_global
        nloc = cmap.size_local + cmap.num_ghosts
        body = np.full(nloc, PUNCH, dtype=np.int32)
        body[dmesh.locate_entities(msh, tdim, block_marker)] = BLOCK
        self.body = body
        self.cell_tags = dmesh.meshtags(msh, tdim, np.arange(nloc, dtype=np.int32), body)
        facets, values = [], []
        self.facets = {}
        for tag, fn in markers.items():
            f = dmesh.locate_entities(msh, fdim, fn)
            self.facets[tag] = f
            facets.append(f)
            values.append(np.full(len(f), tag, dtype=np.int32))
        f_all = np.concatenate(facets)
        v_all = np.concatenate(values)
        order = np.argsort(f_all, kind="stable")
        f_all, v_all = f_all[order], v_all[order]
        uniq, first = np.unique(f_all, return_index=True)
        self.facet_tags = dmesh.meshtags(msh, fdim, uniq.astype(np.int32), v_all[first])

    def _discretize(self, degree: int, punch, block, height: np.ndarray,
                    normals=((0.0, 1.0),), mixed: bool = False) -> None:
        """Spaces, the block indicator, the Nitsche cell size h (``height``: per local cell),
        materials (:class:`hybrid.Material` of each body; their Nitsche moduli maximized over
        the interface ``normals``), the driver and the supports; after the mesh, ``body``,
        the tags and the facets are set.

        ``mixed``: the Taylor-Hood space (P2 ``(u_p, u_b)``, P1 ``(p_p, p_b)``: six
        components) instead of Lagrange ``degree`` displacements; then ``Dp`` / ``Db`` are
        each body's stiffness less its volumetric part, ``lam_p`` / ``lam_b`` the modulus of
        that part (see :meth:`_split_stiffness`), else the full stiffness and None; the
        Nitsche moduli ``Ep`` / ``Eb`` are those of ``Dp`` / ``Db``."""
        msh = self.msh
        self.degree = degree
        self.mixed = mixed
        self.W = C.taylor_hood_space(msh, 4, 2) if mixed else C.vector_space(msh, degree, 4)
        Q0 = C.scalar_space(msh, "DG", 0)
        cell_dof = C.dofmap_array(Q0)[:, 0]  # DG0: one dof per local cell (not cell-ordered)
        self.chi = fem.Function(Q0, name="block_indicator")
        self.chi.x.array[cell_dof] = (self.body == BLOCK).astype(float)
        self.chi.x.scatter_forward()
        self.hcell = fem.Function(Q0, name="cell_height")
        self.hcell.x.array[cell_dof] = height
        self.hcell.x.scatter_forward()

        sc = C.ScalarType
        (Dp, lam_p), (Db, lam_b) = (self._split_stiffness(m) for m in (punch, block))
        self.Dp, self.Db = (fem.Constant(msh, np.asarray(D, dtype=sc)) for D in (Dp, Db))
        self.lam_p, self.lam_b = (None if lam is None else fem.Constant(msh, sc(lam))
                                  for lam in (lam_p, lam_b))
        # mixed: the stiffness the displacement carries (as the Nitsche parameter of Stokes
        # scales with the viscosity only, the pressure's trace held by the inf-sup condition)
        self.Ep = nitsche_modulus(Dp, normals)
        self.Eb = nitsche_modulus(Db, normals)
        self.top = fem.Constant(msh, sc(0.0))
        self.dx = ufl.Measure("dx", domain=msh, subdomain_data=self.cell_tags)
        self.unused = self._unused_dofs()
        self.top_dofs = self._driver_dofs()
        if self.top_x is not None:
            self.top_x_dofs = self._driver_x_dofs()
        self.bcs = self._supports(self.top)

    def _split_stiffness(self, material) -> tuple[np.ndarray, float | None]:
        """(D, None) of a displacement model; for the mixed one (an isotropic ``material``)
        ``(D - lam m m^T, lam)`` with ``m = [1, 1, 0]`` and ``lam = D_xy`` (the Lame constant
        in plane strain, ``2 G nu / (1 - nu)`` in plane stress): the stress is
        ``(D - lam m m^T) eps + p m`` with the pressure ``p = lam tr(eps)`` an unknown of
        its own, so that no stiffness of order ``lam`` multiplies the displacement."""
        D = np.asarray(material.stiffness, float)
        if not self.mixed:
            return D, None
        lam = float(D[0, 1])
        m = np.array([1.0, 1.0, 0.0])
        return D - lam * np.outer(m, m), lam

    def sub(self, comp: int):
        """The subspace of field component ``comp``: 0-3 ``(u_p, u_b)``, 4-5 ``(p_p, p_b)``
        (mixed only)."""
        if not self.mixed:
            return self.W.sub(comp)
        return self.W.sub(0).sub(comp) if comp < 4 else self.W.sub(1).sub(comp - 4)

    @property
    def components(self) -> int:
        """Field components: 4 displacements, and 2 pressures when mixed."""
        return 6 if self.mixed else 4

    def initial_gap(self, x: np.ndarray) -> np.ndarray:
        """The initial normal gap g0 at points x (3, n) of the interface (the scene's)."""
        raise NotImplementedError(type(self).__name__)

    def friction_coefficient(self):
        """The Coulomb coefficient on the interfaces as UFL (a Constant: the described
        interface's :attr:`hybrid.Friction.coefficient`, 0 where it is infinite, whose law
        needs none); a scene with several interfaces gives a field restricted to the facets."""
        (itf,) = hybrid.describe(self.case).interfaces
        mu = itf.friction.coefficient
        return fem.Constant(self.msh, C.ScalarType(0.0 if np.isinf(mu) else mu))

    def traction_work(self, v, amplitude):
        """The virtual work on ``v`` (the loaded body's test 2-vector) of the described
        tractions (``self.description``): per traction ``amplitude(channel) * direction . v``
        over its boundary (facet tag ``self.boundary_tags[boundary]``); ``amplitude``: a
        channel's load scale (stress units) as UFL or a number."""
        ds = ufl.Measure("ds", domain=self.msh, subdomain_data=self.facet_tags)
        return sum(amplitude(t.channel) * sum(C.ScalarType(d) * v[c]
                                              for c, d in enumerate(t.direction) if d)
                   * ds(self.boundary_tags[t.boundary]) for t in self.description.tractions)

    def described_supports(self, desc, tags: dict) -> list:
        """Zero Dirichlet conditions of the supports of ``desc`` (a
        :class:`hybrid.description.SceneDescription`): on a boundary, the facets of its tag
        (``tags`` ``{boundary name: facet tag}``); at a site's ``point``, the vertex there.
        Each held component of the body whose region lists the boundary (PUNCH: the regions
        of the interfaces' indenters, components 0-1; BLOCK 2-3), of both bodies for a line of
        no region (a symmetry line through both)."""
        indenters = {i.indenter for i in desc.interfaces}
        punch = {b for r in desc.regions if indenters & set(r.boundaries) for b in r.boundaries}
        block = {b for r in desc.regions if not indenters & set(r.boundaries) for b in r.boundaries}
        zero = C.ScalarType(0.0)
        tol = 1e-10 * float(np.abs(self.msh.geometry.x).max())
        bcs = []
        for s in desc.supports:
            part = s.site.part
            offsets = [0] * (part in punch) + [2] * (part in block) or [0, 2]
            for axis in s.kind.axes:
                for off in offsets:
                    V = self.sub(off + int(axis))
                    if s.site.point is None:
                        dofs = fem.locate_dofs_topological(V, 1, self.facets[tags[part]])
                    else:
                        p = s.site.point
                        v = dmesh.locate_entities(self.msh, 0, lambda x: np.hypot(
                            x[0] - p[0], x[1] - p[1]) <= tol)
                        dofs = fem.locate_dofs_topological(V, 0, v)
                    bcs.append(fem.dirichletbc(zero, dofs, V))
        return bcs

    def load_work(self, v):
        """The virtual work of the distributed load at the current ``traction`` on the test
        field v (UFL), or None without a distributed load."""
        return None

    def traction_follower(self, u) -> float:
        """The driver displacement that follows the distributed load's own motion of the
        interface where the bodies first touch, read off a contact-free field u (a model with
        a distributed load only; collective)."""
        raise NotImplementedError(f"{type(self).__name__} has no distributed load")

    def _driver_dofs(self) -> np.ndarray:
        """The dofs the driver's displacement ``top`` prescribes (the scene's)."""
        raise NotImplementedError(type(self).__name__)

    def _driver_x_dofs(self) -> np.ndarray:
        """The dofs the driver's u_x ``top_x`` prescribes (a scene with a driven x only)."""
        raise NotImplementedError(type(self).__name__)

    def block_side(self, expr):
        """The value of ``expr`` on the block cell of an interface facet."""
        chi = self.chi
        return chi("+") * expr("+") + chi("-") * expr("-")

    def punch_side(self, expr):
        """The value of ``expr`` on the punch cell of an interface facet."""
        chi = self.chi
        return (1.0 - chi("+")) * expr("+") + (1.0 - chi("-")) * expr("-")

    def _unused_dofs(self) -> list[np.ndarray]:
        """Per component c (see :meth:`sub`), the local dofs (indices into the Function's
        array) of the component not touched by its body: decided from the diagonal of an
        assembled, ghost-updated mass matrix."""
        W = self.W
        a, b = ufl.TrialFunction(W), ufl.TestFunction(W)
        (up, ub), (vp, vb) = split(a), split(b)
        mp, mb = ufl.inner(up, vp), ufl.inner(ub, vb)
        if self.mixed:
            (pp, pb), (qp, qb) = pressures(a), pressures(b)
            mp, mb = mp + pp * qp, mb + pb * qb
        m = fem.form(mp * self.dx(PUNCH) + mb * self.dx(BLOCK))
        M = C.create_matrix(m)
        C.assemble_matrix(M, m, [])
        M.assemble()
        ind = fem.Function(W)
        d = M.getDiagonal()
        vec = C.petsc_vec(ind)
        vec.array[:] = d.array_r
        ind.x.scatter_forward()
        d.destroy()
        M.destroy()
        out = []
        for c in range(self.components):
            dofs = np.asarray(self.sub(c).collapse()[1], dtype=np.int32)
            out.append(dofs[ind.x.array[dofs] <= 0.0])
        return out

    def _core_dofs(self, comp: int) -> np.ndarray:
        """The dofs of component ``comp`` on ``core_cells`` (the rigid cores of a pinned
        scene)."""
        return fem.locate_dofs_topological(self.sub(comp), 2, self.core_cells)

    def _rigid_core_supports(self, top_value, clamped: bool, anchor=None) -> list:
        """The supports of a pinned plate: pinned unused dofs, the reacted edge (tag REACTED:
        u_x = 0, ``clamped`` also u_y), the rigid cores ``core_cells`` (u_x = ``top_value``,
        the driver); on the half model symmetry (u_y = 0 on y = 0, both bodies) and the cores'
        u_y = 0, on the full model (``self.full``) the cores' u_y = ``top_x`` and the plate's
        u_y held at the ``anchor`` dofs (a rollers edge's point on the axis; None: none)."""
        zero = C.ScalarType(0.0)
        bcs = [fem.dirichletbc(zero, self.unused[c], self.sub(c)) for c in range(4)]
        if not self.full:
            bcs += [fem.dirichletbc(zero, self._facet_dofs(SYMMETRY, c), self.sub(c))
                    for c in (1, 3)]
        held = (2, 3) if clamped else (2,)
        bcs += [fem.dirichletbc(zero, self._facet_dofs(REACTED, c), self.sub(c)) for c in held]
        if anchor is not None:
            bcs.append(fem.dirichletbc(zero, anchor, self.sub(3)))
        bcs.append(fem.dirichletbc(self.top_x if self.full else zero, self._core_dofs(1),
                                   self.sub(1)))
        bcs.append(fem.dirichletbc(top_value, self.top_dofs, self.sub(0)))
        return bcs

    def _facet_dofs(self, tag: int, comp: int) -> np.ndarray:
        return fem.locate_dofs_topological(self.sub(comp), 1, self.facets[tag])

    def _supports(self, top_value) -> list:
        """The Dirichlet conditions with the driver at ``top_value`` (the scene's)."""
        raise NotImplementedError(type(self).__name__)

    def unit_platen_supports(self, x: bool = False) -> list:
        """The supports with every value 0 except the platen's u_y (``x``: its driven u_x
        ``top_x``), 1: the lifting of a unit platen motion of that channel (force control)."""
        one, zero = (fem.Constant(self.msh, C.ScalarType(v)) for v in (1.0, 0.0))
        if self.top_x is None:
            if x:
                raise ValueError(f"{type(self).__name__}: no driven platen x to lift")
            return self._supports(one)
        driven = self.top_x
        self.top_x = one if x else zero
        try:
            return self._supports(zero if x else one)
        finally:
            self.top_x = driven

    def count_free_dofs(self) -> tuple[int, int]:
        """(all dofs, dofs not pinned as unused), global."""
        imap = self.W.dofmap.index_map
        bs = self.W.dofmap.index_map_bs
        n_unused_owned = sum(int(np.count_nonzero(d < bs * imap.size_local)) for d in self.unused)
        ndofs = imap.size_global * bs
        return int(ndofs), int(ndofs - self.comm.allreduce(n_unused_owned, op=MPI.SUM))
