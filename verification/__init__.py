"""Independent displacement-based FEniCSx (dolfinx) solution of hybrid's scenes.

A cross-check of :mod:`hybrid`: the same :class:`hybrid.PunchCase` (geometry, supports,
materials with fiber angle on the half or full model, flat / rounded / cylinder profiles,
friction, displacement or force control) and :class:`hybrid.PinCase` (the pin-loaded hole
on the half model, with clearance or interference and friction) solved with Lagrange
displacement elements of degree 1 or 2 on a two-body mesh, contact by Nitsche's method (frictionless, Coulomb,
full stick, tied), PETSc + MUMPS, serial or MPI parallel; and :class:`hybrid.OpenHoleCase`
(the open hole under a bypass stress; no contact, one linear solve on verification's own
polar mesh, :mod:`~verification.scenes.open_hole_meshing` and
:mod:`~verification.scenes.open_hole`); and :class:`hybrid.TwoPinCase` (two pinned holes behind
one rigid link, two contact interfaces each with its own friction, on verification's own
Delaunay mesh, :mod:`~verification.scenes.two_pin`).
:data:`verification.scenes.SCENES` registers them under hybrid's scene names;
:func:`solve` dispatches on the case's class.

Importing this package does not import dolfinx; :func:`solve_punch` does (dolfinx 0.5 or
0.9, Debian's python3-dolfinx). Entry points::

    from verification import solve, solve_punch, check_supported, NitscheOptions
    res = solve(case, degree=2, level=1)        # any registered scene's case
    check_supported(case)                        # UnsupportedCase at once, or None
    res = solve_punch(case, degree=2, level=2)   # -> VerificationResult
    res.surface.sigma_y, res.sigma_av, res.stress_at(points), res.stats
    pin = solve_pin(pin_case, degree=2, level=1)   # -> PinVerificationResult
    pin.contact_half_angle, pin.hole.sigma_tt, pin.stick_angle
    hole = solve_open_hole(open_hole_case, degree=2, level=1)   # -> OpenHoleVerificationResult
    hole.kt, hole.hole.theta, hole.hole.sigma_tt                 # / bypass

    python -m verification solve --case T2-09 --degree 2 --level 2 --out DIR
    mpirun -n 2 python -m verification solve --case T2-09 --out DIR      # same answer
    python -m verification pin --file pin.toml --degree 2 --level 1 --out DIR
    python -m verification two-pin --file two_pin.toml --level 0 --out DIR   # hybrid's TOML
    python -m verification catalogue --out DIR   # hybrid.paper.stability.scenarios(), both methods

Layers: :mod:`~verification.support` (what is solvable), :mod:`~verification.options`; the
generic Nitsche layer (no scene): :mod:`~verification.model`, :mod:`~verification.forms`,
:mod:`~verification.nonlinear`, :mod:`~verification.readoff`, :mod:`~verification.tags`,
:mod:`~verification.result`; the scenes in :mod:`verification.scenes` (each
``<name>.py`` with its ``<name>_meshing.py`` (numpy) and ``<name>_result.py``: ``punch``,
``pin``, ``open_hole``, ``two_pin``; :data:`verification.scenes.SCENES`). All dolfinx 0.5 / 0.9 API
differences live in :mod:`verification._compat`.
"""
from __future__ import annotations

from .errors import NitscheConvergenceError, UnsupportedCase
from .scenes.punch_meshing import MeshParams
from .options import DEFAULT_GAMMA0, FrictionStrategy, NitscheOptions
from .support import check_supported
from .theory import rigid_flat_punch_pressure

__all__ = ["solve", "solve_punch", "solve_pin", "solve_open_hole", "solve_two_pin",
           "check_supported", "VerificationResult", "PinVerificationResult",
           "OpenHoleVerificationResult", "TwoPinVerificationResult", "NitscheOptions",
           "FrictionStrategy", "MeshParams", "UnsupportedCase", "NitscheConvergenceError",
           "rigid_flat_punch_pressure", "DEFAULT_GAMMA0", "write_xdmf", "nitsche_modulus"]


def solve(case, **options):
    """Solve ``case`` with its scene's solver (:data:`verification.scenes.SCENES`, by the case's
    class), e.g. ``solve(two_pin_case, degree=2, level=0)``; ``options`` go to that solver
    (:func:`solve_punch`, :func:`solve_pin`, :func:`solve_open_hole`, :func:`solve_two_pin`)."""
    from .scenes import scene_of
    return scene_of(case).solve(case, **options)


def solve_punch(case, options=None, mesh=None, **kwargs):
    """Solve a :class:`hybrid.PunchCase` with dolfinx; see
    :func:`verification.scenes.punch.solve_punch`."""
    from .scenes.punch import solve_punch as _solve
    return _solve(case, options, mesh, **kwargs)


def solve_pin(case, options=None, **kwargs):
    """Solve a :class:`hybrid.PinCase` with dolfinx; see
    :func:`verification.scenes.pin.solve_pin`."""
    from .scenes.pin import solve_pin as _solve
    return _solve(case, options, **kwargs)


def solve_two_pin(case, options=None, **kwargs):
    """Solve a :class:`hybrid.TwoPinCase` with dolfinx; see
    :func:`verification.scenes.two_pin.solve_two_pin`."""
    from .scenes.two_pin import solve_two_pin as _solve
    return _solve(case, options, **kwargs)


def solve_open_hole(case, degree: int = 2, level: int = 1, **kwargs):
    """Solve a :class:`hybrid.OpenHoleCase` with dolfinx; see
    :func:`verification.scenes.open_hole.solve_open_hole`."""
    from .scenes.open_hole import solve_open_hole as _solve
    return _solve(case, degree, level, **kwargs)


def __getattr__(name):
    # lazy: VerificationResult needs only numpy; the others import dolfinx
    if name == "VerificationResult":
        from .scenes.punch_result import VerificationResult
        return VerificationResult
    if name == "PinVerificationResult":
        from .scenes.pin_result import PinVerificationResult
        return PinVerificationResult
    if name == "TwoPinVerificationResult":
        from .scenes.two_pin_result import TwoPinVerificationResult
        return TwoPinVerificationResult
    if name == "OpenHoleVerificationResult":
        from .scenes.open_hole_result import OpenHoleVerificationResult
        return OpenHoleVerificationResult
    if name == "write_xdmf":
        from .scenes.punch import write_xdmf
        return write_xdmf
    if name == "nitsche_modulus":
        from .model import nitsche_modulus
        return nitsche_modulus
    raise AttributeError(f"module 'verification' has no attribute {name!r}")
