"""The open hole in verification (dolfinx, displacement P1/P2 on its own polar mesh): the mesh,
what it accepts, Lekhnitskii's K_T and hole-edge hoop stress with measured mesh convergence,
the full model against the quarter, and the cross-method check against hybrid.solve_open_hole."""
from __future__ import annotations

import json
from functools import lru_cache

import numpy as np
import pytest

import hybrid
from hybrid import Material, OpenHoleCase
from hybrid.theory.hole import finite_width_correction, open_hole_hoop_stress, orthotropic_kt
from verification import UnsupportedCase, check_supported
from verification.scenes.open_hole_result import parabola_peak
from verification.scenes.open_hole_meshing import QUARTER_FACETS, build_open_hole_grid
from references import FWC_ACCURACY

PLY = hybrid.PLY_DATA["T300/5208"]            # MPa
PLATES = {"isotropic": Material.isotropic(70e3, 0.3, "stress"), "UD 0": PLY.material(0.0),
          "UD 90": PLY.material(90.0),
          "QI": hybrid.Laminate(PLY, (0, 45, -45, 90, 90, -45, 45, 0)).material}
#: 320 R: the finite plate moves K_T by +0.01 % (isotropic) and +0.05 % (UD 0; P2 level 3:
#: 3.0003 and 6.7540 against 3 and 6.7505), far below the discretization error measured below
LARGE = 320.0


def kt_lekhnitskii(material: Material) -> float:
    C = material.compliance
    return orthotropic_kt(1 / C[0, 0], 1 / C[1, 1], 1 / C[2, 2], -C[0, 1] / C[0, 0])


# --- the mesh (numpy only) ----------------------------------------------------------------------

@pytest.mark.parametrize("full", [False, True], ids=["quarter", "full"])
@pytest.mark.parametrize("width, length", [(80.0, 80.0), (20.0, 40.0)], ids=["square", "long"])
def test_grid_is_a_conforming_counter_clockwise_triangulation(width, length, full):
    R, level = 1.0, 1
    g = build_open_hole_grid(R, width, length, full, level)
    xy = g.nodes[g.cells]
    d1, d2 = xy[:, 1] - xy[:, 0], xy[:, 2] - xy[:, 0]
    area = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    assert area.min() > 0.0
    e = np.sort(np.vstack([g.cells[:, [0, 1]], g.cells[:, [1, 2]], g.cells[:, [2, 0]]]), axis=1)
    edges, count = np.unique(e, axis=0, return_counts=True)
    assert count.max() == 2
    # a boundary edge lies on the hole, the plate's edges or (quarter) the symmetry lines
    x, y = g.nodes[edges[count == 1]].transpose(2, 0, 1)
    tol = 1e-12 * length
    on = (lambda v, c: np.all(np.abs(v - c) <= tol, axis=1))
    outer = (on(np.abs(x), length / 2) | on(np.abs(y), width / 2)
             | np.all(np.abs(np.hypot(x, y) - R) <= tol, axis=1))
    if not full:
        outer |= on(x, 0.0) | on(y, 0.0)
    assert outer.all()
    # the area: the plate's minus the hole's inscribed polygon (exact to round-off)
    facets = g.hole_facets()
    copies = 1 if full else 4
    assert len(facets) * copies == 4 * QUARTER_FACETS * 2 ** level
    a, b = facets[:, 0], facets[:, 1]          # the z of the 2D cross product (numpy 2
    polygon = 0.5 * np.sum(a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]) * copies   # deprecates 2D)
    np.testing.assert_allclose(area.sum() * copies, width * length - polygon, rtol=1e-12)
    # the hole nodes on the circle by increasing angle; the plate's corner is a node
    hole = g.nodes[g.hole]
    assert np.abs(np.hypot(*hole.T) - R).max() <= 4 * np.finfo(float).eps * R
    assert np.all(np.diff(np.mod(np.arctan2(hole[:, 1], hole[:, 0]), 2 * np.pi)) > 0)
    assert np.any(np.all(np.abs(g.nodes - (length / 2, width / 2)) <= tol, axis=1))


def test_parabola_peak_recovers_a_peak_between_samples():
    th = np.array([10.0, 30.0, 50.0, 70.0, 85.0])
    f = 3.0 - 1e-3 * (th - 90.0) ** 2          # the peak at the quarter's end, 90 deg
    assert parabola_peak(th, f, False) == pytest.approx((3.0, 90.0), rel=1e-12)
    ring = np.arange(0.0, 360.0, 15.0)
    g = np.cos(np.radians(ring - 352.0))       # a peak across the 0 / 360 wrap
    peak, at = parabola_peak(ring, g, True)
    assert abs(at - 352.0) < 1.0 and peak == pytest.approx(1.0, abs=2e-3)


# --- what verification accepts ----------------------------------------------------------------------

@pytest.mark.dolfinx
@pytest.mark.parametrize("case", [
    hybrid.PinCase(plate=Material.isotropic(10.0, 0.3, "stress")),
    hybrid.TwoPinCase(plate=Material.isotropic(10.0, 0.3, "stress")),
    hybrid.paper_case("T1-01")], ids=["pin", "two-pin", "punch"])
def test_solve_open_hole_refuses_another_scenes_case_by_name(case):
    # a pin case has the open hole's plate, width, length and bypass fields: it used to be
    # solved as an open hole (duck typing); now refused naming its class, before any work
    pytest.importorskip("dolfinx")
    import verification
    with pytest.raises(ValueError, match=f"OpenHoleCase, got a {type(case).__name__}$"):
        verification.solve_open_hole(case, degree=1, level=0)


def test_open_hole_cases_are_supported_and_other_scenes_refused_by_name():
    lam = hybrid.Laminate(PLY, (0, 45, -45, 90, 90, -45, 45, 0))
    for case in (OpenHoleCase(PLATES["isotropic"]), OpenHoleCase(PLY.material(30.0)),
                 OpenHoleCase(lam, width=20.0, length=20.0, bypass=-50.0)):
        assert check_supported(case) is None
    with pytest.raises(UnsupportedCase) as info:
        check_supported(object())
    assert "hybrid.OpenHoleCase" in str(info.value)


# --- dolfinx ----------------------------------------------------------------------------------------

@lru_cache(maxsize=None)
def fem(case: OpenHoleCase, degree: int, level: int):
    import verification
    return verification.solve_open_hole(case, degree=degree, level=level)


def large(name: str) -> OpenHoleCase:
    return OpenHoleCase(PLATES[name], width=LARGE, length=LARGE, bypass=100.0)


# Measured (P2, 320 R plate; K_T error against Lekhnitskii, the largest |sigma_tt - Lekhnitskii|
# over the facet midpoints / K_T):
#
#               level 0      level 1      level 2      level 3
#   isotropic   -0.044 %     -0.003 %     +0.008 %     +0.010 %     K_T
#               0.18 %       0.05 %       0.02 %       0.01 %       sigma_tt(theta)
#   UD 0        -3.50 %      -0.64 %      -0.009 %     +0.051 %     K_T
#               9.7 %        4.6 %        1.8 %        0.55 %       sigma_tt(theta)
#   UD 90                    -0.022 %     +0.000 %     +0.006 %     K_T
#                            10.2 %       3.8 %        1.2 %        sigma_tt(theta)
#   QI                       -0.003 %     +0.007 %     +0.010 %     K_T
#                            0.054 %      0.017 %      0.011 %      sigma_tt(theta)
#
# P1 (levels 1 / 2): K_T -0.15 / +0.20 % and 0.78 / 0.56 % (isotropic), -5.1 / -0.83 % and
# 15.5 / 10.0 % (UD 0), -0.36 / -0.11 % and 36.6 / 22.3 % (UD 90: the steep compressive hoop
# stress near theta = 0), -0.16 / +0.19 % and 0.75 / 0.55 % (QI): the facet value of a linear
# triangle is its constant stress.
# The bounds are the measured values with ~30 % margin (the isotropic K_T: the finite plate's
# +0.01 % and the level-3 value).
KT_TOL = {("isotropic", 2, 1): 3e-4, ("isotropic", 2, 2): 3e-4,
          ("UD 0", 2, 1): 0.0085, ("UD 0", 2, 2): 0.0015,
          ("isotropic", 1, 1): 0.002, ("isotropic", 1, 2): 0.0026,
          ("UD 0", 1, 1): 0.066, ("UD 0", 1, 2): 0.011,
          ("UD 90", 2, 1): 3e-4, ("UD 90", 2, 2): 3e-4,
          ("UD 90", 1, 1): 0.0047, ("UD 90", 1, 2): 0.0015,
          ("QI", 2, 1): 3e-4, ("QI", 2, 2): 3e-4,
          ("QI", 1, 1): 0.0021, ("QI", 1, 2): 0.0024}
PROFILE_TOL = {("isotropic", 2, 1): 7e-4, ("isotropic", 2, 2): 3e-4,
               ("UD 0", 2, 1): 0.060, ("UD 0", 2, 2): 0.024,
               ("isotropic", 1, 1): 0.010, ("isotropic", 1, 2): 0.0075,
               ("UD 0", 1, 1): 0.20, ("UD 0", 1, 2): 0.13,
               ("UD 90", 2, 1): 0.133, ("UD 90", 2, 2): 0.050,
               ("UD 90", 1, 1): 0.48, ("UD 90", 1, 2): 0.29,
               ("QI", 2, 1): 7e-4, ("QI", 2, 2): 3e-4,
               ("QI", 1, 1): 0.010, ("QI", 1, 2): 0.0072}

#: the largest |sigma_rr|, |tau_rt| / K_T on the free edge, P2 level 1, measured: 0.0022, 0.0019
#: (isotropic), 0.0076, 0.025 (UD 0; level 2: 0.0023, 0.0099), 0.010, 0.049 (UD 90), 0.0021,
#: 0.0019 (QI), with ~30 % margin
FREE_EDGE_TOL = {"isotropic": 0.003, "UD 0": 0.033, "UD 90": 0.063, "QI": 0.003}


def _errors(name: str, degree: int, level: int) -> tuple[float, float]:
    res = fem(large(name), degree, level)
    kt = kt_lekhnitskii(PLATES[name])
    ref = open_hole_hoop_stress(res.hole.theta, PLATES[name])
    return res.kt / kt - 1.0, float(np.abs(res.hole.sigma_tt - ref).max() / kt)


@pytest.mark.dolfinx
@pytest.mark.parametrize("name", list(PLATES))
def test_kt_and_hoop_stress_agree_with_lekhnitskii_on_level_1(name):
    pytest.importorskip("dolfinx")
    res = fem(large(name), 2, 1)
    assert res.options["model"] == "quarter" and res.kt_theta == pytest.approx(90.0, abs=1e-9)
    kt_err, profile = _errors(name, 2, 1)
    assert abs(kt_err) <= KT_TOL[name, 2, 1]
    assert profile <= PROFILE_TOL[name, 2, 1]
    # the free edge: sigma_rr and tau_rt are the discretization error
    assert np.abs(res.hole.sigma_rr).max() <= FREE_EDGE_TOL[name] * res.kt
    assert np.abs(res.hole.tau_rt).max() <= FREE_EDGE_TOL[name] * res.kt


@pytest.mark.dolfinx
@pytest.mark.slow
@pytest.mark.parametrize("degree", [2, 1], ids=["P2", "P1"])
@pytest.mark.parametrize("name", list(PLATES))
def test_the_error_against_lekhnitskii_shrinks_from_level_1_to_2(name, degree):
    pytest.importorskip("dolfinx")
    (kt1, prof1), (kt2, prof2) = _errors(name, degree, 1), _errors(name, degree, 2)
    assert abs(kt1) <= KT_TOL[name, degree, 1] and abs(kt2) <= KT_TOL[name, degree, 2]
    assert prof1 <= PROFILE_TOL[name, degree, 1] and prof2 <= PROFILE_TOL[name, degree, 2]
    assert prof2 < prof1
    # the K_T error of the in-plane isotropic plates is the finite plate's at level 1 already
    if name not in ("isotropic", "QI"):
        assert abs(kt2) < abs(kt1)


@pytest.mark.dolfinx
@pytest.mark.parametrize("name", list(PLATES))
def test_the_full_model_reproduces_the_quarter(name):
    """The full mesh is the quarter mirrored, so a symmetric plate gives the quarter's answer
    on every quadrant; atol 1e-8 of the bypass: round-off of two LU factorizations of
    condition ~1e6, far below any discretization effect."""
    pytest.importorskip("dolfinx")
    case = OpenHoleCase(PLATES[name], width=20.0, length=30.0, bypass=-7.0)
    quarter, full = fem(case, 2, 0), fem(case.with_(model="full"), 2, 0)
    assert full.options["model"] == "full" and quarter.options["model"] == "quarter"
    n = len(quarter.hole.theta)
    for k, mirror in enumerate((lambda t: t, lambda t: 180.0 - t, lambda t: 180.0 + t,
                                lambda t: 360.0 - t)):
        th = mirror(quarter.hole.theta)
        i = np.argsort(th)
        part = slice(k * n, (k + 1) * n)
        np.testing.assert_allclose(full.hole.theta[part], th[i], atol=1e-9)
        np.testing.assert_allclose(full.hole.sigma_tt[part], quarter.hole.sigma_tt[i], atol=1e-8)
    assert full.kt == pytest.approx(quarter.kt, abs=1e-8)


@pytest.mark.dolfinx
def test_an_off_axis_ply_on_the_full_model_agrees_with_lekhnitskii():
    """UD 30 deg (normal-shear coupling: the full model), 320 R plate. Measured against
    Lekhnitskii (peak 5.5225 at 113.66 deg): K_T -1.32 / +1.01 %, the largest |sigma_tt -
    Lekhnitskii| / peak 0.094 / 0.050 on levels 0 / 1 (the parabola through Lekhnitskii's own
    samples at the level-1 midpoints: +0.13 %); the bounds with ~30 % margin."""
    pytest.importorskip("dolfinx")
    ply = PLY.material(30.0)
    case = OpenHoleCase(ply, width=LARGE, length=LARGE, bypass=100.0)
    fine = np.arange(0.0, 360.0, 0.01)
    peak = open_hole_hoop_stress(fine, ply).max()
    profile = []
    for level in (0, 1):
        res = fem(case, 2, level)
        assert res.options["model"] == "full"
        profile.append(np.abs(res.hole.sigma_tt - open_hole_hoop_stress(res.hole.theta, ply)).max()
                       / peak)
    assert res.kt == pytest.approx(peak, rel=0.014)
    assert profile[1] <= 0.065 and profile[1] < profile[0]
    # the peak where Lekhnitskii's is, or at its point-symmetric image (within a level-1 facet)
    assert min(abs(res.kt_theta - 113.66), abs(res.kt_theta - 293.66)) < 360.0 / 128


# hybrid level 2 (80 R plate, node values at 90 deg) against FEniCSx P2 level 1 (parabola peak),
# measured: isotropic 3.0113 / 3.0049 (-0.21 %), UD 0 6.7203 / 6.7454 (+0.37 %), UD 90 2.3744 /
# 2.3739 (-0.02 %), QI 3.0112 / 3.0049 (-0.21 %); the 2 % of the
# issue's cross-method tolerance
@pytest.mark.dolfinx
@pytest.mark.parametrize("name", list(PLATES))
def test_kt_agrees_with_hybrid(name):
    pytest.importorskip("dolfinx")
    case = OpenHoleCase(PLATES[name], width=80.0, length=80.0, bypass=100.0, mesh={"level": 2})
    ref, res = hybrid.solve_open_hole(case), fem(case, 2, 1)
    assert res.kt == pytest.approx(ref.kt, rel=0.02)
    assert res.kt_theta == pytest.approx(ref.kt_theta, abs=1e-9)


# Narrow UD strips (W/D = 2, 3, L = 8 W: tests/test_open_hole.py), where Tan's finite-width
# correction misses hybrid: hybrid level 2 against FEniCSx P2 level 1, measured 8.2792 / 8.3634
# (-1.0 %), 7.2690 / 7.3316 (-0.85 %) (UD 0), 3.8255 / 3.8103 (+0.40 %), 2.9182 / 2.9153
# (+0.10 %) (UD 90); tolerance the cross-method 2 %. P2 level 1 is within 0.23 % of
# P2 level 3 here (measured) and misses Tan by more than the correction's isotropic-limit
# accuracy plus that: P2 / Tan measured 0.972, 0.961 (UD 0), 1.113, 1.068 (UD 90), so the
# miss is the correction's, not the solver's.
@pytest.mark.dolfinx
@pytest.mark.parametrize("angle", [0.0, 90.0], ids=["UD 0", "UD 90"])
@pytest.mark.parametrize("wd", [2, 3], ids=["W/D=2", "W/D=3"])
def test_narrow_ud_strip_kt_agrees_with_hybrid_not_with_tan(angle, wd):
    pytest.importorskip("dolfinx")
    plate = PLY.material(angle)
    case = OpenHoleCase(plate, width=2.0 * wd, length=16.0 * wd, mesh={"level": 2})
    ref, res = hybrid.solve_open_hole(case), fem(case, 2, 1)
    assert res.kt == pytest.approx(ref.kt, rel=0.02)
    kt_inf = kt_lekhnitskii(plate)
    tan = kt_inf / finite_width_correction(1.0 / wd, kt_inf)
    assert abs(res.kt / tan - 1) > FWC_ACCURACY + 0.003


@pytest.mark.dolfinx
def test_to_json_writes_the_verification_method(tmp_path):
    pytest.importorskip("dolfinx")
    res = fem(OpenHoleCase(PLATES["isotropic"], width=20.0, length=30.0, bypass=-7.0), 2, 0)
    res.to_json(tmp_path / "hole.json")
    data = json.loads((tmp_path / "hole.json").read_text())
    assert data["meta"]["method"] == "fenicsx-galerkin P2 level 0"
    assert data["kt"] == pytest.approx(res.kt) and len(data["hole"]["sigma_tt"]) == len(res.hole.theta)


@pytest.mark.quick
@pytest.mark.dolfinx
def test_command_line_solves_hybrids_open_hole_toml(tmp_path, capsys):
    pytest.importorskip("dolfinx")
    from pathlib import Path

    import hybrid.cli
    from verification.cli import main, run
    src = tmp_path / "hole.toml"
    example = Path(hybrid.cli.__file__).with_name("data") / "example_open_hole.toml"
    src.write_text(example.read_text().replace('name = "QI T300/5208, W = 40 R"',
                                                             'name = "qi"'))
    assert main(["open-hole", "--file", str(src), "--level", "0", "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "qi.fenicsx-p2-l0.json").read_text())
    # the method and options the command claims the file for are the ones the result writes:
    # no contact, so Galerkin, not Nitsche; the same command again may rewrite its own file
    from verification.scenes.open_hole import open_hole_options_key
    assert data["meta"]["method"] == "fenicsx-galerkin P2 level 0"
    assert data["meta"]["options_key"] == open_hole_options_key(2, 0)
    assert main(["open-hole", "--file", str(src), "--level", "0", "--out", str(tmp_path)]) == 0
    # the quasi-isotropic plate's K_T is 3 (Lekhnitskii): level 0 within 1 % (the 40 R plate:
    # Heywood's finite-width factor +0.25 %; level 0 measured +0.65 %)
    assert data["kt"] == pytest.approx(3.0, rel=0.01) and data["options"]["model"] == "quarter"
    assert "kt=" in capsys.readouterr().out
    assert run(main, ["open-hole", "--file", str(tmp_path / "nope.toml"), "--out",
                      str(tmp_path)]) == 2
    assert "no such file" in capsys.readouterr().err
