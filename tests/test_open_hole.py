"""The open-hole scene against Lekhnitskii's infinite anisotropic plate with a circular hole
(S. G. Lekhnitskii, Anisotropic Plates, Gordon and Breach 1968, Sec. 31; K_T = 1 +
sqrt(2 (sqrt(E_x/E_y) - nu_xy) + E_x/G_xy)) and Kirsch's isotropic solution (Z. VDI 42 (1898);
Timoshenko & Goodier, Theory of Elasticity, Art. 35), both in :mod:`hybrid.theory.hole`.

The plates are 80 R square (D/W = 1/40). Finite width: the isotropic correction
K_T / K_T_inf = (2 + (1 - D/W)^3) / (3 (1 - D/W)) (Heywood, Designing by Photoelasticity,
1952; as quoted by S. C. Tan, Stress Concentrations in Laminated Composites, Technomic 1994,
Ch. 4) is 1 + 6e-4 here; the UD 0 deg plate, the most width-sensitive, gains 1.7 % in K_T from
W = 80 R to W = 40 R on the level-2 mesh (measured), so ~0.4 % at 80 R if the effect scales like
(D/W)^2: well inside the 1 % of the K_T check, which therefore compares with the infinite plate.

Narrow strips (W/D = 2 .. 6) against Tan's finite-width correction of Lekhnitskii's K_T
(:func:`hybrid.theory.hole.finite_width_correction`) and the isotropic ones against Howland's
series solution: at the end of this file.
"""
import numpy as np
import pytest

import hybrid
from hybrid.scenes.open_hole import HoleModel, OpenHoleCase, solve_open_hole
from hybrid.recovery import polar_stress
from hybrid.theory.hole import (finite_width_correction, kirsch_stress, open_hole_hoop_stress,
                                orthotropic_kt)
from references import FWC_ACCURACY, HOWLAND
from roundoff import roundoff_bound

PLY = hybrid.PLY_DATA["T300/5208"]
PLATES = {"isotropic": hybrid.Material.isotropic(70.0, 0.3, "stress"),
          "UD 0": PLY.material(0.0), "UD 90": PLY.material(90.0),
          "QI": hybrid.Laminate(PLY, (0.0, 45.0, -45.0, 90.0, 90.0, -45.0, 45.0, 0.0))}
SIZE = 80.0

#: the largest |sigma_tt - Lekhnitskii| / max |sigma_tt| over the hole's nodes on the mesh
#: levels 1 and 2, measured (isotropic, UD 0, UD 90, QI): 0.0049 / 0.0038, 0.090 / 0.054,
#: 0.123 / 0.074, 0.0048 / 0.0037; the bounds are these with 10 % margin. The error sits where
#: the hoop stress is steepest (80 deg for UD 0, 10 deg for UD 90) and falls by ~0.6 per level.
PROFILE_TOL = {"isotropic": (0.0055, 0.0042), "UD 0": (0.10, 0.060), "UD 90": (0.135, 0.082),
               "QI": (0.0055, 0.0042)}


def hoop_reference(name, theta_deg, material):
    """Kirsch's hoop stress for the isotropic plate, Lekhnitskii's for the others."""
    if name != "isotropic":
        return open_hole_hoop_stress(theta_deg, material)
    th = np.radians(theta_deg)
    return polar_stress(kirsch_stress(np.column_stack([np.cos(th), np.sin(th)])), th)[:, 1]


def kt_lekhnitskii(material):
    C = material.compliance
    return orthotropic_kt(1 / C[0, 0], 1 / C[1, 1], 1 / C[2, 2], -C[0, 1] / C[0, 0])


@pytest.fixture(scope="module")
def solved():
    return {(name, level): solve_open_hole(OpenHoleCase(plate, width=SIZE, length=SIZE,
                                                        mesh={"level": level}))
            for name, plate in PLATES.items() for level in (1, 2)}


@pytest.mark.parametrize("name", list(PLATES))
def test_kt_within_one_percent_of_lekhnitskii(solved, name):
    res = solved[name, 2]
    assert not res.case.full_model and res.kt_theta == 90.0
    # 1 %: the tolerance; level 2 measured: isotropic +0.38 %, UD 0 -0.45 %,
    # UD 90 +0.11 %, QI +0.37 % (finite width ~0.4 % at most, module docstring)
    np.testing.assert_allclose(res.kt, kt_lekhnitskii(res.case.plate), rtol=0.01)
    # (a) the result computes kt_net = stt * (W - 2 R) / W with R = 1 from the same stt: bit-identical
    assert res.kt_net == res.kt * (SIZE - 2) / SIZE


def test_isotropic_kt_is_kirschs_three():
    # (b) 1 + sqrt(2 (sqrt(Ex/Ey) - nu) + Ex/G) from compliance entries: ten flops of O(1)
    # numbers, 10 eps (measured 0)
    assert kt_lekhnitskii(PLATES["isotropic"]) == pytest.approx(3.0, rel=roundoff_bound(1.0, 1.0))
    assert kt_lekhnitskii(PLATES["QI"].material) == pytest.approx(3.0, rel=1e-9)  # in-plane isotropic


@pytest.mark.parametrize("name", list(PLATES))
def test_hoop_stress_at_every_hole_node_converges_to_lekhnitskii(solved, name):
    errors = []
    for level, tol in zip((1, 2), PROFILE_TOL[name]):
        res = solved[name, level]
        ref = hoop_reference(name, res.hole.theta, res.case.plate)
        err = np.abs(res.hole.sigma_tt - ref).max() / np.abs(ref).max()
        assert err < tol, (level, err)
        errors.append(err)
    # the error shrinks with the mesh (measured ratio 0.61 .. 0.78)
    assert errors[1] < 0.85 * errors[0]


@pytest.mark.parametrize("name", list(PLATES))
def test_traction_free_edge(solved, name):
    # recovered sigma_rr and tau_rt on the free edge: zero up to the discretisation, which
    # falls by 0.52 .. 0.60 per level (measured; at level 2 1.5 % (isotropic, QI), 2.1 % (UD 0),
    # 3.0 % (UD 90) of the largest |sigma_tt|)
    small = []
    for level in (1, 2):
        h = solved[name, level].hole
        small.append(max(np.abs(h.sigma_rr).max(), np.abs(h.tau_rt).max()) / np.abs(h.sigma_tt).max())
    assert small[1] < 0.035 and small[1] < 0.65 * small[0]


@pytest.mark.parametrize("name", ["isotropic", "UD 0"])
def test_equilibrium(solved, name):
    res = solved[name, 2]
    om = res.open_hole_mesh
    K = hybrid.assemble_stiffness(res.problem.mesh, res.problem.materials, "ps4")
    reaction = (K @ res.u)[2 * om.symmetry_x].sum()
    # the reaction on the quarter's x = 0 line carries the bypass over half the width, up to
    # the round-off of the 45 202-dof solve
    np.testing.assert_allclose(-2 * reaction, res.bypass * SIZE, rtol=1e-9)
    # the recovered sigma_xx over the net section: W / (W - 2R) on average (measured 0.02 %)
    np.testing.assert_allclose(res.net_section["mean"], res.net_section["nominal"], rtol=3e-3)


def test_off_axis_full_model_and_laminate_readout():
    # UD at 30 deg: no mirror symmetry, the full model; its peak (113 deg) is as steep as UD 0's.
    # Largest |sigma_tt - Lekhnitskii| / max |sigma_tt| measured on levels 0, 1 (2): 0.212,
    # 0.139 (0.081); bounds with 10 % margin
    ply30 = PLY.material(30.0)
    errors = []
    for level, tol in ((0, 0.235), (1, 0.155)):
        res = solve_open_hole(OpenHoleCase(ply30, width=40.0, length=40.0, mesh={"level": level},
                                           bypass=-2.0))
        assert res.case.full_model and len(res.hole.theta) == 4 * 24 * 2 ** level
        ref = open_hole_hoop_stress(res.hole.theta, ply30)
        errors.append(np.abs(res.hole.sigma_tt - ref).max() / np.abs(ref).max())
        assert errors[-1] < tol
    assert errors[1] < 0.7 * errors[0]
    # point symmetry of the off-axis plate: sigma(theta + 180) = sigma(theta), to round-off;
    # (c) the 36 480-dof solve has condition_estimate 4.5e6, so the first-order bound
    # kappa eps max|sigma_tt| is 5.4e-9: 1e-9 is tighter and kept, as measured (5.4e-12 at 1 and
    # 2 BLAS threads, spread 7e-14)
    half = len(res.hole.theta) // 2
    np.testing.assert_allclose(res.hole.sigma_tt[:half], res.hole.sigma_tt[half:], rtol=0, atol=1e-9)
    lam = PLATES["QI"]
    qi = solve_open_hole(OpenHoleCase(lam, width=20.0, length=20.0, mesh={"level": 0}))
    p = np.array([[0.0, 1.0]])
    # (a) the result calls the same laminate method on the same stress_at: bit-identical
    np.testing.assert_array_equal(qi.ply_stresses_at(p), lam.ply_stresses_at(qi.stress_at, p))
    with pytest.raises(ValueError, match="laminate plate: give OpenHoleCase"):
        res.ply_strains_at(p)
    d = res.to_dict()
    assert d["kt"] == res.kt and len(d["hole"]["sigma_tt"]) == len(res.hole.theta)
    assert d["validity"]["within_range"]


def test_case_round_trip():
    case = OpenHoleCase(PLATES["QI"], radius=0.5, width=10.0, length=12.0, bypass=3.0,
                        model="full", name="qi")
    back = OpenHoleCase.from_dict(case.to_dict())
    assert back == case and back.key() == case.key() and back.model is HoleModel.FULL


@pytest.mark.parametrize("bad, match", [
    (dict(bypass=float("inf")), "bypass must be a finite number, got inf"),
    (dict(bypass=float("nan")), "bypass must be a finite number, got nan"),
    (dict(bypass=0.0), "bypass 0.0"),
    (dict(radius=5.0, width=8.0), "width 8.0 must exceed the hole's diameter 2 R = 10.0"),
    (dict(length=1.5), "length 1.5 must exceed the hole's diameter"),
    (dict(model="half"), "model must be one of .*'quarter'.*got 'half'"),
])
def test_bad_input(bad, match):
    with pytest.raises(ValueError, match=match):
        OpenHoleCase(PLATES["isotropic"], **bad)


def test_bearing_load_and_off_axis_quarter_refused():
    data = OpenHoleCase(PLATES["isotropic"]).to_dict()
    with pytest.raises(ValueError, match=r"no bearing load, got load = \{'value': 0.03\}"):
        OpenHoleCase.from_dict({**data, "load": {"value": 0.03}})
    with pytest.raises(TypeError, match="load"):
        OpenHoleCase(PLATES["isotropic"], load=hybrid.Load("force", 0.03))
    with pytest.raises(ValueError, match="fiber angle of 30.0 deg"):
        OpenHoleCase(PLY.material(30.0), model="quarter")


#: narrow strips W / D (2R / W = 1/2 .. 1/6), length L = 8 W. The length by measurement (level
#: 4): from L = 8 W to 16 W K_T moves by <= 0.08 % on every plate, from 4 W to 8 W by 1.8 % on
#: UD 0 (0.01 % isotropic): along stiff fibres the hole's disturbance and the end's reach far
#: (the decay length of end effects in a strip grows like sqrt(E_1 / G_12), Horgan, J. Compos.
#: Mater. 16 (1982) 411; 5.0 for T300/5208)
NARROW = (2, 3, 4, 6)
STRIP_LENGTH = 8.0
#: the level-2 discretisation error of K_T on these strips: the largest |hybrid level 2 over
#: verification P2 level 3 - 1|, measured at W/D = 2, 3, 6: 1.23 % (UD 0, W/D = 2; isotropic
#: <= 0.23 %, UD 90 <= 0.32 %), rounded up; the converged solvers agree to 0.1 %
FE_LEVEL2 = 0.013
#: the strips where Tan's K_T misses the solver by more than FWC_ACCURACY + FE_LEVEL2:
#: K_T(solver) / K_T(Tan) measured at level 2 (converged: hybrid level 4 / P2 level 3)
TAN_MISSES = {("UD 0", 2): "0.962 (0.974)", ("UD 0", 3): "0.953 (0.963)", ("UD 0", 4): "0.965 (0.975)",
              ("UD 90", 2): "1.117 (1.114)", ("UD 90", 3): "1.069 (1.068)",
              ("UD 90", 4): "1.041 (1.041)"}


@pytest.fixture(scope="module")
def strips():
    return {(name, wd): solve_open_hole(OpenHoleCase(plate, width=2.0 * wd, length=STRIP_LENGTH * 2.0 * wd,
                                                     mesh={"level": 2}))
            for name, plate in PLATES.items() for wd in NARROW}


def _strip_params():
    for name in PLATES:
        for wd in NARROW:
            miss = TAN_MISSES.get((name, wd))
            marks = ([pytest.mark.xfail(strict=True, raises=AssertionError,
                                        reason=f"Tan's FWC off the solver: {miss}")] if miss else [])
            yield pytest.param(name, wd, marks=marks, id=f"{name}-W/D={wd}")


@pytest.mark.parametrize("name, wd", list(_strip_params()))
def test_narrow_strip_kt_against_tan_finite_width_correction(strips, name, wd):
    # K_T here and in Tan's correction is the gross one: the peak hoop stress over the remote
    # (bypass) stress on the full width. Measured K_T(solver) / K_T(Tan), level 2, W/D = 2 / 3 /
    # 4 / 6: isotropic and QI (Tan = Heywood there) 1.025 / 1.012 / 1.008 / 1.005; UD 0 0.962 /
    # 0.953 / 0.965 / 0.979; UD 90 1.117 / 1.069 / 1.041 / 1.018. Tolerance: the correction's
    # accuracy in its isotropic limit (FWC_ACCURACY, against Howland) plus the discretisation
    # (FE_LEVEL2); Tan states his accuracy only qualitatively. The UD strips it misses are xfail
    # (strict): the verification solver confirms the solver's K_T there
    # (tests/test_open_hole_verification.py), so the miss is the correction's: it rests on
    # Konish & Whitney's approximate ligament stress, fitted to the isotropic plate.
    res = strips[name, wd]
    assert res.kt_theta == 90.0
    # (a) kt_net = kt (W - 2R) / W from the same number
    assert res.kt_net == res.kt * (2.0 * wd - 2.0) / (2.0 * wd)
    kt_inf = kt_lekhnitskii(res.case.plate)
    tan = kt_inf / finite_width_correction(1.0 / wd, kt_inf)
    assert abs(res.kt / tan - 1) < FWC_ACCURACY + FE_LEVEL2, res.kt / tan


@pytest.mark.parametrize("name", ["isotropic", "QI"])
def test_narrowest_isotropic_strip_against_howland(strips, name):
    # 2R/W = 1/2: Howland's K_T = 4.32 (three digits: +-0.12 %); tolerance the discretisation
    # FE_LEVEL2 plus the rounding. Measured +0.87 % (level 2); both converged solvers give 4.347
    # (+0.63 %, hybrid level 4 and P2 level 3 within 0.07 %; the length changes it by 0.002 %):
    # a residual difference to the tabulated value whose cause is not established here
    assert abs(strips[name, 2].kt / HOWLAND[0.5] - 1) < FE_LEVEL2 + 0.005 / HOWLAND[0.5]


def test_cli(tmp_path, capsys):
    from hybrid.cli import main
    assert main(["open-hole", "--plate", "T1-08", "--level", "0", "--width", "20", "--length", "20",
                 "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("open-hole-T1-08: dofs ") and "K_T " in out
    assert (tmp_path / "open-hole-T1-08.json").is_file()
    assert main(["open-hole", "--bypass", "inf"]) == 2
    assert "bypass must be a finite number, got inf" in capsys.readouterr().err
    example = tmp_path / "oh.toml"
    assert main(["example", "--scene", "open_hole"]) == 0
    example.write_text(capsys.readouterr().out)
    case = hybrid.cli.load_pin_file(example, scene="open_hole")
    assert case.laminate is not None and case.bypass == 100.0 and not case.full_model
