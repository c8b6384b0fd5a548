"""The paper's catalogue of stiff and extreme punch cases, and their reference errors.

:func:`scenarios` is the catalogue that ``tests/test_stability.py`` runs in CI on the
default mesh, ``benchmarks/stability_report.py`` over a mesh ladder with condition estimates
and ``python -m verification catalogue`` through both methods. :func:`diagnose` is
:func:`hybrid.stability.diagnose` (what every result of any scene satisfies) with, where the
scenario's punch acts as a rigid flat punch without friction, the error against the
closed-form pressure.

Moduli in Msi (the paper's unit; any consistent unit works), ``k = E_block / E_punch``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields
from enum import Enum

import numpy as np

from .. import stability
from ..materials import STEEL, Material
from ..results import Result
from ..scenes.punch import PunchCase, PunchResult
from ..theory import rigid_flat_punch_pressure
from .cases import paper_case

__all__ = ["Reference", "Scenario", "ScenarioDiagnostics", "diagnose", "scenarios", "RIGID",
           "X_MAX"]

#: A punch 1000x stiffer than steel: the rigid-punch limit.
RIGID = Material.isotropic(30000.0, 0.3)
#: Pressure errors are measured for x/w <= X_MAX, away from the singular edge.
X_MAX = 0.8


class Reference(str, Enum):
    """What a scenario's answer can be compared with besides a finer mesh."""

    RIGID_PUNCH = "rigid flat punch"   # frictionless, punch >> block: 2 / (pi sqrt(1 - x^2))
    MESH = "finer mesh"                # only a mesh-convergence estimate


@dataclass(frozen=True)
class Scenario:
    """One extreme case. ``group`` names the kind of extremity; ``note`` what to expect."""

    id: str
    group: str
    case: PunchCase
    reference: Reference = Reference.MESH
    note: str = ""


def _iso_block(E: float, nu: float = 0.3, **changes) -> PunchCase:
    return PunchCase(block=Material.isotropic(E, nu)).with_(**changes)


def scenarios() -> list[Scenario]:
    """The catalogue, on the default mesh (change it with ``s.case.with_(mesh=...)``)."""
    out = []
    for element in ("ps4", "q4"):
        out.append(Scenario(f"incompressible-block-{element}", "nearly incompressible",
                            _iso_block(30.0, 0.4999, punch=RIGID, mesh={"element": element}),
                            Reference.RIGID_PUNCH,
                            "nu = 0.4999 block under a rigid punch; q4 locks volumetrically"))
    out.append(Scenario("incompressible-punch", "nearly incompressible",
                        PunchCase(block=STEEL).with_(punch=Material.isotropic(3e4, 0.4999)),
                        Reference.RIGID_PUNCH, "stiff nu = 0.4999 punch on steel"))
    for k in (1e-3, 1e-1, 1e1, 1e3):
        out.append(Scenario(f"k={k:g}", "modulus ratio", _iso_block(30.0 * k, mu=0.5),
                            note="E_block / E_punch = k, mu = 0.5"))
    out.append(Scenario("k=1e-3-frictionless", "modulus ratio", _iso_block(0.03),
                        Reference.RIGID_PUNCH, "a block 1000x softer than the punch"))
    for G in (0.065, 0.03, 0.003):
        block = Material.orthotropic(30.0, 30.0, 30.0, 0.2, 0.2, 0.2, G)
        out.append(Scenario(f"G={G:g}", "soft shear", PunchCase(block=block).with_(mu=0.5),
                            note=f"G / E = {G / 30.0:.1e}, mu = 0.5"))
    for mu in (0.0, 0.1, 1.0, 2.0, math.inf):
        out.append(Scenario(f"mu={mu:g}", "friction", paper_case("T2-07", mu=mu),
                            note="full stick from mu = 1" if mu >= 1.0 else ""))
    for value in (1e-9, 1e-1):
        out.append(Scenario(f"indentation={value:g}", "indentation",
                            paper_case("T2-07", load={"value": value}),
                            note="a flat punch is scale free: same normalized answer"))
    for angle in (0.0, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0):
        out.append(Scenario(f"angle={angle:g}", "fiber angle", paper_case("T2-12", angle=angle),
                            note="0 and 90 on the half model, off-axis plies on the full (mirrored) one"))
    return out


@dataclass(frozen=True)
class ScenarioDiagnostics(stability.Diagnostics):
    """:class:`hybrid.stability.Diagnostics` and ``pressure_error``: the max relative error of
    sigma_y / sigma_AV against the rigid-punch curve for |x|/w <= X_MAX (None unless the
    reference is :attr:`Reference.RIGID_PUNCH`)."""

    pressure_error: float | None = None


def diagnose(res: Result, reference: Reference = Reference.MESH) -> ScenarioDiagnostics:
    """The diagnostics of a solved case (:func:`hybrid.stability.diagnose`) and its error
    against ``reference`` (RIGID_PUNCH needs a :class:`~hybrid.PunchResult`)."""
    if reference is Reference.RIGID_PUNCH and not isinstance(res, PunchResult):
        raise ValueError(f"the rigid-punch reference applies to a punch result, got a "
                         f"{type(res).__name__}")
    generic = stability.diagnose(res)
    pressure = None
    if reference is Reference.RIGID_PUNCH:
        away = np.abs(res.surface.x) <= X_MAX
        ref = rigid_flat_punch_pressure(res.surface.x[away])
        pressure = float(np.abs(res.surface.sigma_y[away] / ref - 1).max())
    return ScenarioDiagnostics(**{f.name: getattr(generic, f.name) for f in fields(generic)},
                               pressure_error=pressure)
