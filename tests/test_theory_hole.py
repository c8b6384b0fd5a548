"""hybrid.theory.hole (Lekhnitskii's open hole in an infinite anisotropic plate) against Kirsch,
the orthotropic K_T closed form, and its own boundary conditions, equilibrium and compatibility
(finite differences) for an off-axis anisotropic plate; Tan's finite-width correction re-derived
by quadrature and, in its isotropic limit, against Howland's strip."""
import numpy as np
import pytest

from hybrid import Material
from hybrid.strength import PLY_DATA, Laminate, engineering_constants
from hybrid.theory.hole import (ROOT_SPLIT, characteristic_roots, finite_width_correction,
                                kirsch_stress, open_hole_hoop_stress, open_hole_stress,
                                orthotropic_kt)
from references import FWC_ACCURACY, HOWLAND
from roundoff import EPS

RNG = np.random.default_rng(22)
#: points round the hole, 1 <= r <= 4, every angle
R_PTS = 1.0 + 3.0 * RNG.random(200)
T_PTS = 2 * np.pi * RNG.random(200)
PTS = np.column_stack([R_PTS * np.cos(T_PTS), R_PTS * np.sin(T_PTS)])
EDGE = np.column_stack([np.cos(np.linspace(0, 2 * np.pi, 73)), np.sin(np.linspace(0, 2 * np.pi, 73))])

#: an anisotropic plate: T300/5208 at 30 deg (A16, A26 != 0) and an unbalanced laminate
OFF_AXIS = [PLY_DATA["T300/5208"].material(30.0),
            Laminate(PLY_DATA["IM7/8552"], (0, 45, 0)).material]


@pytest.mark.parametrize("angle", [0.0, 30.0, 90.0, -135.0])
def test_isotropic_limit_is_kirsch(angle):
    # repeated roots mu = i, split by ROOT_SPLIT = 1e-4: error O(ROOT_SPLIT^2) = 1e-8 (measured
    # 6e-10) plus round-off eps/ROOT_SPLIT; atol 1e-8 of the remote stress
    iso = Material.isotropic(70.0, 0.3, "stress")
    got = open_hole_stress(np.vstack([PTS, EDGE]), iso, sigma=2.0, angle=angle)
    np.testing.assert_allclose(got, kirsch_stress(np.vstack([PTS, EDGE]), 2.0, angle), rtol=0, atol=2e-8)
    # a quasi-isotropic laminate (isotropic A to round-off) too, and a nearly isotropic plate
    # (E_y 1e-6 off: roots 1e-6 apart, the material itself moves Kirsch by ~1e-6)
    qi = Laminate(PLY_DATA["AS4/3501-6"], (0, 60, -60, -60, 60, 0)).material
    np.testing.assert_allclose(open_hole_stress(PTS, qi, angle=angle), kirsch_stress(PTS, 1.0, angle),
                               rtol=0, atol=1e-8)
    near = Material.orthotropic(70.0, 70.0 * (1 + 1e-6), 70.0, 0.3, 0.3, 0.3, 70.0 / 2.6, 0.0, "stress")
    np.testing.assert_allclose(open_hole_stress(PTS, near, angle=angle), kirsch_stress(PTS, 1.0, angle),
                               rtol=0, atol=1e-5)


def test_kirsch_values():
    # Kirsch's hoop stress on the edge: 1 - 2 cos(2 theta): 3 at 90 deg, -1 at 0 (textbook)
    iso = Material.isotropic(1.0, 0.25, "stress")
    np.testing.assert_allclose(open_hole_hoop_stress([90.0, 0.0, 45.0, 30.0], iso),
                               [3.0, -1.0, 1.0, 0.0], rtol=0, atol=1e-8)


@pytest.mark.parametrize("plate", ["T300/5208 0", "T300/5208 90", "[0/90]s", "[0/+-45]s"])
def test_orthotropic_kt(plate):
    # Lekhnitskii's K_T = 1 + sqrt(2 (sqrt(Ex/Ey) - nu_xy) + Ex/Gxy) for a load along the
    # orthotropy axis x; both exact. (b) np.roots of the quartic (a 4x4 companion eigen-solve,
    # distinct roots of modulus O(1): a few eps times their condition, O(10)) and a few dozen
    # flops: 100 eps relative (measured 5e-16)
    ply = PLY_DATA["T300/5208"]
    m = {"T300/5208 0": ply.material(0.0), "T300/5208 90": ply.material(90.0),
         "[0/90]s": Laminate(ply, (0, 90, 90, 0)).material,
         "[0/+-45]s": Laminate(ply, (0, 45, -45, -45, 45, 0)).material}[plate]
    k = engineering_constants(m.stiffness)
    kt = orthotropic_kt(k["E_x"], k["E_y"], k["G_xy"], k["nu_xy"])
    assert open_hole_hoop_stress(90.0, m)[0] == pytest.approx(kt, rel=100 * EPS)
    if plate == "T300/5208 0":
        assert kt == pytest.approx(6.7505, abs=1e-4)      # the hand value for these moduli
    # loaded across (along y): the same formula with x and y exchanged, at theta = 0
    kt_y = orthotropic_kt(k["E_y"], k["E_x"], k["G_xy"], k["nu_xy"] * k["E_y"] / k["E_x"])
    assert open_hole_hoop_stress(0.0, m, angle=90.0)[0] == pytest.approx(kt_y, rel=100 * EPS)


def _konish_whitney_balance(r: float, kt_inf: float) -> float:
    """K_T_inf / K_T from the force balance on the ligament 1 <= xi <= 1 / r of Konish &
    Whitney's approximate infinite-plate stress (integrated numerically)."""
    from scipy.integrate import quad
    f = lambda xi: 1 + 0.5 * xi ** -2 + 1.5 * xi ** -4 - 0.5 * (kt_inf - 3) * (5 * xi ** -6 - 7 * xi ** -8)
    return quad(f, 1.0, 1.0 / r, epsabs=0.0, epsrel=1e-13)[0] * r


@pytest.mark.parametrize("rho", [0.05, 0.25, 1 / 3, 0.5, 0.8])
@pytest.mark.parametrize("kt_inf", [2.3718, 3.0, 6.7505], ids=["UD 90", "isotropic", "UD 0"])
def test_tan_fwc_is_the_ligament_force_balance_at_the_magnified_width(kt_inf, rho):
    # the form of finite_width_correction re-derived (its docstring): M found numerically so
    # that the isotropic balance equals Heywood, then the balance integrated by quadrature.
    # (b) quad to 1e-13 and brentq to 1e-15 on O(1) values: 1e-12 relative (measured 1.4e-15)
    from scipy.optimize import brentq
    heywood = 3 * (1 - rho) / (2 + (1 - rho) ** 3)
    r = brentq(lambda r: _konish_whitney_balance(r, 3.0) - heywood, 1e-9, 1.0, xtol=1e-15, rtol=4 * EPS)
    assert finite_width_correction(rho, kt_inf) == pytest.approx(_konish_whitney_balance(r, kt_inf),
                                                                 rel=1e-12)


@pytest.mark.parametrize("rho", list(HOWLAND))
def test_tan_fwc_isotropic_limit_is_heywood_and_close_to_howland(rho):
    # (a) at K_T_inf = 3 the orthotropic term is multiplied by exactly 0: Heywood bit for bit
    heywood = 3 * (1 - rho) / (2 + (1 - rho) ** 3)
    assert finite_width_correction(rho, 3.0) == heywood
    assert abs(3.0 / heywood / HOWLAND[rho] - 1) < FWC_ACCURACY


def test_tan_fwc_limits_and_trend():
    for k in (2.3718, 3.0, 6.7505):
        assert finite_width_correction(0.0, k) == 1.0     # (a) an infinite plate: 1 exactly
        f = [finite_width_correction(rho, k) for rho in np.linspace(0, 0.95, 20)]
        assert np.all(np.diff(f) < 0) and f[-1] > 0     # K_T grows as the strip narrows
    # a stiffer-along-the-load plate (higher K_T_inf) gains less from the narrowing
    assert finite_width_correction(0.5, 6.7505) > finite_width_correction(0.5, 3.0) > \
        finite_width_correction(0.5, 2.3718)


@pytest.mark.parametrize("rho, kt, match", [
    (1.0, 3.0, "diameter / width must be < 1 .*got 1.0"),
    (-0.1, 3.0, "diameter / width must be >= 0, got -0.1"),
    (float("nan"), 3.0, "diameter / width must be a finite number, got nan"),
    (0.5, 0.5, r"kt_inf must lie in \[1.0, None\], got 0.5"),
    (0.5, float("inf"), "kt_inf must be a finite number, got inf"),
], ids=["rho=1", "rho<0", "rho nan", "kt<1", "kt inf"])
def test_tan_fwc_bad_input(rho, kt, match):
    with pytest.raises(ValueError, match=match):
        finite_width_correction(rho, kt)


def _check_equilibrium_and_compatibility(stress, plate):
    """Equilibrium and strain compatibility of the field ``stress(points)`` by central
    differences at 1.2 <= r <= 4: step h = 1e-4 (truncation h^2 O(10) = 1e-7, round-off
    eps/h = 2e-12) for the first derivatives; step 1e-3 for the second (truncation h^2 ~ 1e-6
    relative, round-off eps/h^2 = 2e-10)."""
    pts = PTS[R_PTS > 1.2]
    h = 1e-4
    dx = (stress(pts + [h, 0]) - stress(pts - [h, 0])) / (2 * h)
    dy = (stress(pts + [0, h]) - stress(pts - [0, h])) / (2 * h)
    np.testing.assert_allclose(dx[:, 0] + dy[:, 2], 0.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(dx[:, 2] + dy[:, 1], 0.0, rtol=0, atol=1e-6)
    C = plate.compliance
    e = lambda p: stress(p) @ C.T
    h = 1e-3
    exx = (e(pts + [0, h])[:, 0] - 2 * e(pts)[:, 0] + e(pts - [0, h])[:, 0]) / h ** 2   # d2 ex/dy2
    eyy = (e(pts + [h, 0])[:, 1] - 2 * e(pts)[:, 1] + e(pts - [h, 0])[:, 1]) / h ** 2   # d2 ey/dx2
    gxy = (e(pts + [h, h])[:, 2] - e(pts + [h, -h])[:, 2] - e(pts + [-h, h])[:, 2]
           + e(pts + [-h, -h])[:, 2]) / (4 * h * h)
    scale = np.abs(exx).max() + np.abs(eyy).max()
    np.testing.assert_allclose(exx + eyy - gxy, 0.0, rtol=0, atol=1e-4 * scale)


@pytest.mark.parametrize("plate", OFF_AXIS, ids=["ply 30", "[0/45/0]"])
def test_field_satisfies_its_boundary_value_problem(plate):
    # an independent check of the potentials for an anisotropic plate (C16, C26 != 0) under a
    # remote stress at 20 deg, shear included
    remote = (1.0, -0.4, 0.3)
    # traction-free hole: s_rr = t_rt = 0 on the edge; (b) the roots as above and a few dozen
    # flops on the stresses: 100 eps of the largest stress (measured 2.7e-15 of ~5)
    th = np.arctan2(EDGE[:, 1], EDGE[:, 0])
    s = open_hole_stress(EDGE, plate, remote=remote)
    c, sn = np.cos(th), np.sin(th)
    srr = s[:, 0] * c * c + s[:, 1] * sn * sn + 2 * s[:, 2] * sn * c
    trt = (s[:, 1] - s[:, 0]) * sn * c + s[:, 2] * (c * c - sn * sn)
    np.testing.assert_allclose(np.column_stack([srr, trt]), 0.0, rtol=0, atol=100 * EPS * np.abs(s).max())
    # far away the remote stress: the perturbation decays like K (R/r)^2, K = O(10) (measured
    # 1.0e-7 at r = 1e4 for the ply at 30 deg): 1e-8 at r = 1e5
    far = open_hole_stress(1e5 * EDGE, plate, remote=remote)
    np.testing.assert_allclose(far, np.tile(remote, (len(EDGE), 1)), rtol=0, atol=1e-8)
    _check_equilibrium_and_compatibility(lambda p: open_hole_stress(p, plate, remote=remote),
                                         plate)


def test_roots():
    # orthotropic, axes along x: mu^2 roots of a11 mu^4 + (2 a12 + a66) mu^2 + a22 = 0, both
    # imaginary, mu1 mu2 = -sqrt(a22/a11) (Vieta); the isotropic plate's are split about i
    m = PLY_DATA["T300/5208"].material(0.0)
    mu1, mu2 = characteristic_roots(m)
    a = m.compliance
    # (b) np.roots (4x4 companion eigenvalues, distinct roots): 100 eps of |mu| (measured 0)
    assert abs(mu1.real) < 100 * EPS * abs(mu1) and abs(mu2.real) < 100 * EPS * abs(mu2)
    assert (mu1 * mu2).real == pytest.approx(-np.sqrt(a[1, 1] / a[0, 0]), rel=100 * EPS)
    i1, i2 = characteristic_roots(Material.isotropic(1.0, 0.3, "stress"))
    assert abs(i1 - 1j) < ROOT_SPLIT and abs(i2 - 1j) < ROOT_SPLIT and abs(i1 - i2) > 0.5 * ROOT_SPLIT
    with pytest.raises(ValueError, match="inside the hole"):
        open_hole_stress([[0.5, 0.0]], m)


# --- the loaded (pin-loaded, cosine) hole --------------------------------------------------------
from hybrid.theory import cosine_bearing_hoop_stress              # noqa: E402
from hybrid.theory.hole import cosine_loaded_hole_stress   # noqa: E402


def _edge_polar(plate, theta_deg, terms=4096):
    t = np.radians(np.asarray(theta_deg, float))
    s = cosine_loaded_hole_stress(np.column_stack([np.cos(t), np.sin(t)]), plate, terms=terms)
    c, sn = np.cos(t), np.sin(t)
    return (s[:, 0] * c * c + s[:, 1] * sn * sn + 2 * s[:, 2] * sn * c,
            s[:, 0] * sn * sn + s[:, 1] * c * c - 2 * s[:, 2] * sn * c,
            (s[:, 1] - s[:, 0]) * sn * c + s[:, 2] * (c * c - sn * sn))


@pytest.mark.parametrize("nu, plane", [(0.3, "stress"), (0.3, "strain"), (0.0, "stress")])
def test_cosine_loaded_hole_isotropic_is_bickley(nu, plane):
    # Bickley (1928) via hybrid.theory.pin (checked there against its Fourier series):
    # 4096 harmonics, away from the load's kinks at +-90 deg: measured 1.7e-7 (80 deg);
    # at 90 deg itself 7.8e-5 (the series converges like 1/terms at a kink)
    iso = Material.isotropic(70.0, nu, plane)
    th = np.array([0.0, 20.0, 45.0, 70.0, 80.0, -100.0, 120.0, 150.0, 180.0])
    srr, stt, trt = _edge_polar(iso, th)
    np.testing.assert_allclose(stt, cosine_bearing_hoop_stress(th, iso), rtol=0, atol=1e-6)
    assert _edge_polar(iso, [90.0])[1][0] == pytest.approx(8 / np.pi ** 2, abs=1e-4)


@pytest.mark.parametrize("plate", [PLY_DATA["T300/5208"].material(0.0)] + OFF_AXIS,
                         ids=["ply 0", "ply 30", "[0/45/0]"])
def test_cosine_loaded_hole_anisotropic_boundary_value_problem(plate):
    # the edge carries p = (4/pi) cos(theta) on |theta| < 90 and no shear (series at 4096
    # harmonics away from the kinks: 1e-6); equilibrium and compatibility by central
    # differences as for the open hole; equilibrium of the ring R < r < 20 R: the traction
    # sigma.e_r over the circle r = 20 R balances the pin load P = 2 R (bearing 1) along +x,
    # so it sums to (-2, 0) (trapezoid on a periodic integrand: spectral; 1e-9)
    th = np.array([0.0, 20.0, -45.0, 70.0, 110.0, -150.0, 180.0])
    srr, stt, trt = _edge_polar(plate, th)
    p = np.where(np.abs(th) < 90, 4 / np.pi * np.cos(np.radians(th)), 0.0)
    np.testing.assert_allclose(srr, -p, rtol=0, atol=1e-6)
    np.testing.assert_allclose(trt, 0.0, rtol=0, atol=1e-6)
    f = lambda q: cosine_loaded_hole_stress(q, plate, terms=1024)
    _check_equilibrium_and_compatibility(f, plate)
    t = 2 * np.pi * np.arange(512) / 512
    r = 20.0
    s = f(np.column_stack([r * np.cos(t), r * np.sin(t)]))
    force = np.array([(s[:, 0] * np.cos(t) + s[:, 2] * np.sin(t)).mean(),
                      (s[:, 2] * np.cos(t) + s[:, 1] * np.sin(t)).mean()]) * 2 * np.pi * r
    np.testing.assert_allclose(force, [-2.0, 0.0], rtol=0, atol=1e-9)


@pytest.mark.parametrize("plate", OFF_AXIS, ids=["ply 30", "[0/45/0]"])
def test_loaded_hole_displacements_are_single_valued_and_strain_compatible(plate):
    # The log terms' A_k are fixed by the resultant and single-valued displacements: u just
    # above and below the branch cut of ln zeta (the negative x axis, x < -R) agree (the ln
    # jump 2 pi i A_k cancels in u and v; not round-off alone: the offset 2e-12 times du/dy plus
    # the rounding of a 1024-term series (1024 eps ~ 2e-13 relative): 1e-10, measured 1e-13), and the
    # displacement gradient is the strain C sigma (central differences, h = 1e-5: 1e-8)
    from hybrid.theory.hole import cosine_pressure, loaded_hole_displacement
    p = cosine_pressure(1.0)
    ux = lambda q: loaded_hole_displacement(q, plate, p, terms=1024)
    xs = np.array([-1.5, -3.0, -10.0])
    up, dn = ux(np.column_stack([xs, np.full(3, 1e-12)])), ux(np.column_stack([xs, np.full(3, -1e-12)]))
    np.testing.assert_allclose(up, dn, rtol=0, atol=1e-10 * np.abs(up).max())
    pts = PTS[(R_PTS > 1.2) & (np.abs(np.sin(T_PTS)) > 0.1)]       # off the cut
    h = 1e-5
    dx = (ux(pts + [h, 0]) - ux(pts - [h, 0])) / (2 * h)
    dy = (ux(pts + [0, h]) - ux(pts - [0, h])) / (2 * h)
    strain = cosine_loaded_hole_stress(pts, plate, terms=1024) @ plate.compliance.T
    grad = np.column_stack([dx[:, 0], dy[:, 1], dy[:, 0] + dx[:, 1]])
    np.testing.assert_allclose(grad, strain, rtol=0, atol=1e-6 * np.abs(strain).max())
