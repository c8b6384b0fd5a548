"""Assumed-stress hybrid finite elements for frictional punch/contact on orthotropic composites.

Needs numpy and scipy only; the FEniCSx cross-check lives in the separate ``verification``
package. Sign convention everywhere: tension positive; the punch presses in -y.

The geometry-free core, in the order data flows: :mod:`~hybrid.materials`, :mod:`~hybrid.mesh`,
:mod:`~hybrid.problem` (what a scene hands over: supports, drivers, loads, the contact
interface), :mod:`~hybrid.elements`, :mod:`~hybrid.assembly`, :mod:`~hybrid.linalg`,
:mod:`~hybrid.contact` (the condensed contact problem along a load path),
:mod:`~hybrid.recovery`, :mod:`~hybrid.results`; :mod:`~hybrid.core` runs them for any
problem. Scenes (:mod:`hybrid.scenes`) build problems: :mod:`~hybrid.scenes.punch` is the
paper's punch, :mod:`~hybrid.scenes.pin` the pin-loaded hole of a bolted joint,
:mod:`~hybrid.scenes.open_hole` the open hole under a bypass stress,
:mod:`~hybrid.scenes.two_pin` two pins in a row behind one rigid link; :func:`solve` runs any
scene's case, :func:`describe` gives its solver-neutral description
(:mod:`~hybrid.description`, read by both solvers; :mod:`~hybrid.discretize` is hybrid's reading).
:mod:`~hybrid.strength` turns stresses into ply stresses and failure indices (plies,
laminates, criteria, characteristic distances).
:mod:`~hybrid.cli` runs them from the command line, :mod:`~hybrid.theory` has the closed forms,
:mod:`~hybrid.stability` the soundness diagnostics of any result, and :mod:`hybrid.paper`
the paper's Tables 1-2 cases and its catalogue of extreme cases.
"""
from .assembly import assemble, assemble_stiffness, edge_load, element_stresses, solve_linear
from .case import ContactAlgorithm, Control, ElementFamily, Load, LoadStep, Model, SolverOptions
from .contact import ConvergenceError, PairState
from .core import DriverChannel, LoadChannel, solve_problem
from .problem import (Axis, ContactInterface, ContactProblem, DistributedLoad, Driver, Friction,
                      FrictionLaw, Monitor, PairSet, Support)
from .elements import ELEMENTS, PS4, PS5, Q4, Q5
from .linalg import Backend
from .materials import STEEL, Material, MaterialReading, Plane, paper_material
from .mesh import Mesh, rectangle_mesh
from .paper.cases import PAPER_ROWS, paper_case, paper_case_ids
from .results import Result, StepState
from .scenes import describe, solve
from .scenes.open_hole import HoleEdge, HoleModel, OpenHoleCase, OpenHoleMeshSpec, OpenHoleResult, solve_open_hole
from .scenes.pin import (HoleDistribution, PinCase, PinMeshSpec, PinResult, PinStep, ReactedEdge, solve_pin,
                         solve_pins)
from .scenes.punch import (BlockBottom, Boundary, FarSide, Geometry, MeshSpec, Profile, ProfileKind,
                           PunchCase, PunchResult, PunchStep, PunchTop, SurfaceDistribution, solve_punch)
from .scenes.two_pin import HoleEdge as TwoPinHoleEdge
from .scenes.two_pin import TwoPinCase, TwoPinMeshSpec, TwoPinResult, solve_two_pin
from .strength import PLY_DATA, Laminate, Ply

__version__ = "0.1.0"

__all__ = [
    "Material", "MaterialReading", "Plane", "STEEL", "paper_material",
    "Mesh", "rectangle_mesh", "ELEMENTS", "PS4", "PS5", "Q4", "Q5",
    "assemble", "assemble_stiffness", "edge_load", "element_stresses", "solve_linear",
    "ContactProblem", "ContactInterface", "Support", "Driver", "DistributedLoad", "Monitor", "Axis",
    "Friction", "FrictionLaw", "PairSet", "DriverChannel", "LoadChannel",
    "solve_problem", "Result", "StepState",
    "PunchCase", "Geometry", "Model", "Profile", "ProfileKind", "MeshSpec", "ElementFamily",
    "Boundary", "BlockBottom", "FarSide", "PunchTop",
    "Load", "LoadStep", "Control", "SolverOptions", "ContactAlgorithm", "Backend",
    "PAPER_ROWS", "paper_case", "paper_case_ids",
    "solve_punch", "PunchResult", "PunchStep", "SurfaceDistribution", "PairState", "ConvergenceError",
    "PinCase", "PinMeshSpec", "ReactedEdge", "solve_pin", "solve_pins", "PinResult", "PinStep", "HoleDistribution",
    "Ply", "Laminate", "PLY_DATA",
    "OpenHoleCase", "OpenHoleMeshSpec", "HoleModel", "solve_open_hole", "OpenHoleResult", "HoleEdge",
    "TwoPinCase", "TwoPinMeshSpec", "solve_two_pin", "TwoPinResult", "TwoPinHoleEdge",
    "solve", "describe",
]
