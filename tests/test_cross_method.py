"""Cross-method checks: hybrid (assumed-stress, Lagrange-multiplier contact) against the
independent FEniCSx solution (displacement P2, Nitsche contact) of the same cases.

Reference meshes: hybrid level 2 (smallest cell w/512), FEniCSx degree 2 level 1 (56k dofs).
Each tolerance is a few times the measured difference and above the change of the FEniCSx
result from level 1 to level 2 (its own discretization error), quoted at each assert.
"""
from functools import lru_cache

import numpy as np
import pytest

import hybrid
from hybrid.theory import edge_exponent, edge_slope

pytest.importorskip("dolfinx")
verification = pytest.importorskip("verification")
from verification.paper.compare import shear_at_point, surface_difference  # noqa: E402

pytestmark = [pytest.mark.dolfinx, pytest.mark.slow]

RIGID = hybrid.Material.isotropic(30000.0, 0.3)


def _case(case_id, rigid=False):
    return hybrid.paper_case(case_id, punch=RIGID) if rigid else hybrid.paper_case(case_id)


@lru_cache(maxsize=None)
def hyb(case_id, rigid=False):
    return hybrid.solve_punch(_case(case_id, rigid).with_(mesh={"level": 2}))


@lru_cache(maxsize=None)
def fem(case_id, rigid=False, degree=2, level=1):
    return verification.solve_punch(_case(case_id, rigid), degree=degree, level=level)


@pytest.mark.parametrize("case_id, tol", [("T1-02", 0.01), ("T1-08", 0.01), ("T2-09", 0.015)],
                         ids=["isotropic", "orthotropic", "orthotropic-mu0.5"])
def test_contact_pressure_agrees_away_from_the_edge(case_id, tol):
    # measured max |delta sigma_y/sigma_AV| over x/w <= 0.8: 0.0010 (T1-02), 0.0027 (T1-08),
    # 0.0048 (T2-09); FEniCSx P2 level 1 -> 2 changes it by up to 0.0043 (T2-09).
    assert surface_difference(hyb(case_id), fem(case_id), "sigma_y") < tol


def test_transverse_stress_and_its_decrease_with_friction():
    # sigma_x on the surface: the methods agree to 0.0071 (measured), and in both friction cuts
    # sigma_x/sigma_AV at x/w = 0.5 by more than half (hybrid 0.99 -> -0.05 for E_y = 18).
    for cid in ("T1-08", "T2-09"):
        assert surface_difference(hyb(cid), fem(cid), "sigma_x") < 0.02
    for solve in (hyb, fem):
        free, fric = solve("T1-08"), solve("T2-09")
        at = [np.interp(0.5, r.surface.x, r.surface.sigma_x) for r in (free, fric)]
        assert abs(at[1]) < 0.5 * abs(at[0])


def test_shear_below_the_edge_agrees():
    # tau_xy/sigma_AV at FIG7_POINT (the default of shear_at_point; on a cell edge of the
    # hybrid level-2 mesh): hybrid -0.558, FEniCSx -0.572 (level 2: -0.573).
    np.testing.assert_allclose(shear_at_point(fem("T2-09")), shear_at_point(hyb("T2-09")),
                               rtol=0.05)


@pytest.mark.parametrize("stiff, soft", [("T2-09", "T2-12"), ("T2-13", "T2-11")],
                         ids=["stiffer-Ey-lower-shear", "higher-G-higher-shear"])
def test_shear_ordering_along_the_edge_line(stiff, soft):
    # Figs. 5-6: along x/w = 1 the shear is lower for the stiffer block in y (E_y 18 vs 1.68,
    # G = 0.7) and for the lower shear modulus (G 0.23 vs 0.7, E_y = 6), in both methods.
    pts = np.column_stack([np.ones(8), -np.linspace(0.02, 0.3, 8)])
    for solve in (hyb, fem):
        low, high = (np.abs(solve(c).stress_at(pts)[:, 2] / solve(c).sigma_av) for c in (stiff, soft))
        assert (low < high).all()


@pytest.mark.parametrize("case_id, rigid", [("T1-02", False), ("T1-02", True), ("T1-08", False),
                                            ("T1-13", False)],
                         ids=["same-material", "rigid-punch", "Ey=18-G=0.7", "Ey=18-G=0.065"])
def test_edge_singularity_exponent(case_id, rigid):
    # Log-log fits of sigma_y over 3-30 smallest cells from the edge against the
    # eigen-analysis of a 90-degree elastic corner on a half-plane (Williams for isotropic,
    # Stroh for orthotropic blocks). Measured (hybrid / FEniCSx P2 / theory): -0.224 /
    # -0.222 / -0.226; rigid -0.484 / -0.458 / -0.499; -0.385 / -0.387 / -0.395; -0.471 /
    # -0.468 / -0.487. Tolerances: 1.5 x the largest measured gap of each comparison
    # (hybrid-theory 0.017, FEniCSx-theory 0.041 and hybrid-FEniCSx 0.026, both rigid).
    h, f = hyb(case_id, rigid), fem(case_id, rigid)
    theory = -edge_exponent(_case(case_id, rigid).punch, _case(case_id, rigid).block)
    sh, sf = edge_slope(h.surface.x, h.surface.sigma_y)[0], edge_slope(f.surface.x, f.surface.sigma_y)[0]
    assert abs(sh - sf) < 0.04
    assert abs(sh - theory) < 0.026
    assert abs(sf - theory) < 0.062


def test_methods_converge_toward_each_other():
    # FEniCSx P1 on levels 0, 1, 2 against hybrid: 0.025, 0.011, 0.0050 (measured, T1-08).
    d = [surface_difference(hyb("T1-08"), fem("T1-08", degree=1, level=lv), "sigma_y")
         for lv in (0, 1, 2)]
    assert d[0] > d[1] > d[2]
    assert d[2] < 0.3 * d[0]
