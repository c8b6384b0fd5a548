"""Assumed-stress hybrid finite elements for frictional punch/contact on orthotropic composites.

Needs numpy and scipy only; the FEniCSx cross-check lives in the separate ``verification``
package. Sign convention everywhere: tension positive; the punch presses in -y.

Layers, in the order data flows: :mod:`~hybrid.materials`, :mod:`~hybrid.mesh` and
:mod:`~hybrid.punch_mesh`, :mod:`~hybrid.elements`, :mod:`~hybrid.assembly`,
:mod:`~hybrid.linalg`, :mod:`~hybrid.contact`, :mod:`~hybrid.recovery`,
:mod:`~hybrid.results`; :mod:`~hybrid.solver` runs them for a :class:`PunchCase`,
:mod:`~hybrid.cli` from the command line, :mod:`~hybrid.theory` has the closed forms and
:mod:`~hybrid.stability` the extreme-case catalogue and the soundness diagnostics.
"""
from .assembly import assemble, assemble_stiffness, edge_load, element_stresses, solve_linear
from .case import (ContactAlgorithm, Control, ElementFamily, Geometry, Load, MeshSpec, Model,
                   Profile, ProfileKind, PunchCase, SolverOptions)
from .contact import ConvergenceError, PairState
from .elements import ELEMENTS, PS4, PS5, Q4, Q5
from .linalg import Backend
from .materials import STEEL, Material, MaterialReading, Plane, paper_material
from .mesh import Mesh, rectangle_mesh
from .paper_cases import PAPER_ROWS, paper_case, paper_case_ids
from .results import PunchResult, SurfaceDistribution
from .solver import solve_punch

__version__ = "0.1.0"

__all__ = [
    "Material", "MaterialReading", "Plane", "STEEL", "paper_material",
    "Mesh", "rectangle_mesh", "ELEMENTS", "PS4", "PS5", "Q4", "Q5",
    "assemble", "assemble_stiffness", "edge_load", "element_stresses", "solve_linear",
    "PunchCase", "Geometry", "Model", "Profile", "ProfileKind", "MeshSpec", "ElementFamily",
    "Load", "Control", "SolverOptions", "ContactAlgorithm", "Backend",
    "PAPER_ROWS", "paper_case", "paper_case_ids",
    "solve_punch", "PunchResult", "SurfaceDistribution", "PairState", "ConvergenceError",
]
