"""The stiff cylinder with friction (issue 12): a punch 1000 times stiffer than the block,
a cylindrical face (contact growing with the load) and Coulomb friction, through both
methods.

The reference is hybrid on mesh level 2 (pair spacing w/32 around the stick and contact
edges). FEniCSx P2 on level 1 has the same node spacing there (its facets are w/16 with a
mid-side node); P1 on level 1 half of it. Measured (this machine, 16 load steps uniform in
sqrt(load)): P2 max |d sigma_y| over x <= 0.8 a = 0.41 % of the peak pressure, stick zone
0.4366 w vs hybrid 0.4453 w, contact 0.6757 w vs 0.6641 w; P1 1.8 %, stick 0.4257 w.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest

import hybrid
from hybrid import Material

pytest.importorskip("dolfinx")
import verification  # noqa: E402
from verification.paper.compare import contact_zone  # noqa: E402

pytestmark = [pytest.mark.dolfinx, pytest.mark.slow]

CASE = hybrid.paper_case("T1-02").with_(
    punch=Material.isotropic(E=30e3, nu=0.3), mu=0.2857,
    profile={"kind": "cylinder", "radius": 20.0}, load={"control": "displacement", "value": 0.0627})


@lru_cache(maxsize=None)
def hyb():
    return hybrid.solve_punch(CASE.with_(mesh={"level": 2}))


@lru_cache(maxsize=None)
def fem(degree: int):
    return verification.solve_punch(CASE, degree=degree, level=1)


def pressure_error(h, v) -> float:
    """max |d(sigma_y/sigma_AV)| over 0 <= x <= 0.8 a, relative to the peak pressure."""
    a = contact_zone(h)["a"]
    xs = np.linspace(0.0, 0.8 * a, 41)
    ph = np.interp(xs, h.surface.x, h.surface.sigma_y)
    pv = np.interp(xs, v.surface.x, v.surface.sigma_y)
    return float(np.abs(pv - ph).max() / ph.max())


@pytest.mark.parametrize("degree", [1, 2], ids=["P1", "P2"])
def test_stiff_cylinder_converges_and_balances(degree):
    v = fem(degree)
    st = v.stats
    assert st["load_factors"][-1] == 1.0
    assert len(st["newton_iterations"]) == len(st["load_factors"]) >= 16
    # the contact force is the platen reaction (solver precision; see test_verification.py)
    assert v.contact_force == pytest.approx(v.reaction, rel=1e-8)
    # the friction force on the block is bounded by mu times the normal force
    assert abs(v.tangential_force) <= CASE.mu * abs(v.contact_force) * (1 + 1e-9)


@pytest.mark.parametrize("degree, tol", [(1, 0.03), (2, 0.01)], ids=["P1", "P2"])
def test_stiff_cylinder_pressure_agrees_with_hybrid(degree, tol):
    # P2: the 1 % (measured 0.41 %); P1, half the resolution: 3 % (measured 1.8 %,
    # and 1.06 % on level 2: first order)
    assert pressure_error(hyb(), fem(degree)) < tol


@pytest.mark.parametrize("degree", [1, 2], ids=["P1", "P2"])
def test_stiff_cylinder_stick_and_contact_zones_agree_to_one_pair_spacing(degree):
    # The stick zone is |x| <= c (hybrid: the outermost sticking pair; FEniCSx: the stick
    # length at the interface quadrature points), the contact zone |x| <= a. Measured
    # |dc| = 0.009 w (P2) / 0.020 w (P1), |da| = 0.012 w, against a spacing of w/32.
    z = contact_zone(hyb())
    v = fem(degree)
    assert z["spacing_c"] == pytest.approx(1 / 32) and z["spacing_a"] == pytest.approx(1 / 32)
    assert abs(v.stick_fraction - z["c"]) <= z["spacing_c"]
    assert abs(v.contact_fraction - z["a"]) <= z["spacing_a"]
    assert v.slip_fraction + v.stick_fraction == pytest.approx(v.contact_fraction, abs=1e-12)
