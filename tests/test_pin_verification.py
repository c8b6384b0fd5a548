"""The pin-loaded hole in verification (dolfinx, displacement P1/P2, Nitsche contact with
friction on the hole): its own shared-interface mesh, what it refuses, its consistency, the
command line, and cross-method checks against hybrid.solve_pin."""
from __future__ import annotations

import json
from functools import lru_cache

import numpy as np
import pytest

import hybrid
from hybrid import Load, LoadStep, Material, PinCase
from hybrid.theory import contact_modulus
from verification import UnsupportedCase, check_supported
from verification.scenes.pin_meshing import build_pin_grid, pin_gap
from verification.tags import BLOCK, PUNCH

EPS = np.finfo(float).eps
ISO = Material.isotropic(10.0, 0.3, "stress")
#: the shear-soft ply of tests/test_pin.py (fibers along the load): a steep hoop concentration
ORTHO = Material.orthotropic(30.0, 18.0, 18.0, 0.2, 0.2, 0.2, 0.7, plane="stress")
#: clearance 2e-3 R: verification's pin has radius R, hybrid's R - clearance; the O(clearance/R)
#: geometric difference stays far below the tolerances below
CLEARANCE = 2e-3


def pin_case(plate=ISO, **kw) -> PinCase:
    """mu = 0.2, clearance 2e-3 R, the bearing stress E* clearance / R (P / (E* clearance) = 2
    for the isotropic plate and the steel pin: a contact half-angle of ~66 deg)."""
    kw.setdefault("mu", 0.2)
    kw.setdefault("clearance", CLEARANCE)
    sigma_b = contact_modulus(ISO, hybrid.scenes.pin.steel()) * CLEARANCE
    kw.setdefault("load", Load(control="force", value=sigma_b))
    return PinCase(plate=plate, **kw)


# --- the mesh (numpy only) --------------------------------------------------------------------

@pytest.mark.parametrize("full", [False, True], ids=["half", "full"])
@pytest.mark.parametrize("level", [0, 1])
def test_grid_is_its_own_conforming_triangulation_sharing_the_hole(level, full):
    case = pin_case()
    g = build_pin_grid(case, level, full)
    R, H = case.radius, case.width / 2
    xy = g.nodes[g.cells]
    d1, d2 = xy[:, 1] - xy[:, 0], xy[:, 2] - xy[:, 0]
    area = 0.5 * (d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0])
    # every triangle counter-clockwise and not degenerate (the smallest, at the core's corners,
    # is ~(pi R / 2 N)^2 / 4 ~ 1e-4 R^2 at level 1)
    assert area.min() > 1e-6 * R * R
    # conforming: an edge is shared by two triangles, or lies on the outer boundary
    e = np.sort(np.vstack([g.cells[:, [0, 1]], g.cells[:, [1, 2]], g.cells[:, [2, 0]]]), axis=1)
    edges, count = np.unique(e, axis=0, return_counts=True)
    assert count.max() == 2
    x, y = g.nodes[edges[count == 1]].transpose(2, 0, 1)
    tol = 1e-12 * case.length
    outer = (np.all(np.abs(y - (-H if full else 0.0)) <= tol, axis=1)
             | np.all(np.abs(y - H) <= tol, axis=1)
             | np.all(np.abs(x + case.length) <= tol, axis=1)
             | np.all(np.abs(x - case.edge_distance) <= tol, axis=1))
    assert outer.all()
    # the hole: its nodes on the circle by increasing angle, 48 * 2**level facets on the half
    # circle (hybrid's angular resolution at the same level); pin inside, plate outside; the
    # total area is the rectangle's (the hole polygon cancels)
    (hole,) = g.holes
    n = 48 * 2 ** level
    assert len(g.hole_facets(0)) == (2 * n if full else n)
    pts = g.nodes[hole]
    assert np.abs(np.hypot(*pts.T) - R).max() <= 8 * EPS * R
    np.testing.assert_allclose(np.mod(np.arctan2(pts[:, 1], pts[:, 0]), 2 * np.pi)[1:],
                               g.theta[1:], rtol=0, atol=8 * EPS)   # round-off of cos, sin
    assert np.all(np.diff(g.theta) > 0) and g.theta[0] == 0.0
    centroid_r = np.hypot(*xy.mean(axis=1).T)
    assert np.all(centroid_r[g.body == PUNCH] < R) and np.all(centroid_r[g.body == BLOCK] > R)
    plate_box = case.width * (0.5 if not full else 1.0) * (case.length + case.edge_distance)
    np.testing.assert_allclose(area.sum(), plate_box, rtol=1e-12)  # area sums: round-off
    # the pin disc (pi R^2, half of it on the half model) less the chords' polygonal error
    # < (pi / N)^2 / 6 relative
    np.testing.assert_allclose(area[g.body == PUNCH].sum(), np.pi * R * R * (1 if full else 0.5),
                               rtol=(np.pi / n) ** 2 / 6)
    # the rigid core (the cells within the square of half-size core R) is the whole square
    a = g.core
    core = np.all((np.abs(xy[..., 0]) <= a * (1 + 1e-9)) & (np.abs(xy[..., 1]) <= a * (1 + 1e-9)),
                  axis=1)
    np.testing.assert_allclose(area[core].sum(), (4 if full else 2) * a * a, rtol=1e-9)  # round-off
    # the full model is the half model mirrored: the same node set
    if full:
        half = build_pin_grid(case, level).nodes
        mirrored = np.unique(np.round(np.vstack([half, half * (1, -1)]) / 1e-9), axis=0)
        assert np.array_equal(mirrored, np.unique(np.round(g.nodes / 1e-9), axis=0))


@pytest.mark.parametrize("clearance", [0.0, 0.01, -0.005],
                         ids=["neat", "clearance", "interference"])
def test_pin_gap_is_the_offset_pins_distance_along_the_ray(clearance):
    # independent: intersect the ray theta from the hole centre with the pin circle of radius
    # R - c at (c, 0) numerically (brentq on |s e_r - c e_x| - (R - c)); the interference fit
    # is the uniform -delta (hybrid's linearised concentric pin)
    from scipy.optimize import brentq
    R, th = 1.0, np.linspace(0.0, np.pi, 13)
    g = pin_gap(R, clearance, th)
    if clearance < 0:
        np.testing.assert_array_equal(g, clearance)
        return
    c = clearance
    s = [brentq(lambda s, t=t: np.hypot(s * np.cos(t) - c, s * np.sin(t)) - (R - c), 0.0, 2 * R,
                xtol=1e-15) for t in th]
    # brentq to xtol 1e-15 R (and its rtol 9e-16)
    np.testing.assert_allclose(g, R - np.array(s), rtol=0, atol=1e-14)
    assert g[0] == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_allclose(g, c * (1 - np.cos(th)), atol=c ** 2 / R + 1e-15)   # O(c^2 / R)


# --- what verification refuses ------------------------------------------------------------------

def test_half_model_pin_cases_are_supported():
    for case in (pin_case(), pin_case(ORTHO, mu=0.0, clearance=0.0), pin_case(clearance=-1e-3),
                 pin_case(reacted_edge="clamped", load=Load(control="displacement", value=1e-3)),
                 pin_case(bypass=-0.01), pin_case(bypass=(0.01,)),
                 pin_case(bypass=0.01, load=[LoadStep(0.0), LoadStep(0.02)])):
        assert check_supported(case) is None


def _laminate_case() -> PinCase:
    """A quasi-isotropic T300/5208 plate (MPa) on a steel pin, neat fit: symmetric about the
    load axis, so the half model."""
    from hybrid.strength import PLY_DATA
    qi = hybrid.Laminate(PLY_DATA["T300/5208"], (0, 45, -45, 90, 90, -45, 45, 0))
    return PinCase(plate=qi, pin=Material.isotropic(210000.0, 0.3, "stress"), clearance=0.0,
                   mu=0.2, load=Load(control="force", value=100.0))


def test_a_laminate_plate_is_supported_as_its_smeared_plate():
    case = _laminate_case()
    assert case.laminate is not None and check_supported(case) is None


@pytest.mark.dolfinx
def test_verification_solves_a_laminate_as_its_smeared_plate():
    """verification reads case.plate (the laminate's smeared material): the laminate case and
    the same case with the Material plate alone are one computation on the same data, equal
    to round-off (rtol 1e-12: far below any discretization effect, above a reordering of
    sums)."""
    pytest.importorskip("dolfinx")
    case = _laminate_case()
    lam, plain = fem(case, 1, 0), fem(case.with_(laminate=None), 1, 0)
    assert lam.case.laminate is not None and plain.case.laminate is None
    assert lam.bearing_stress == pytest.approx(plain.bearing_stress, rel=1e-12)
    np.testing.assert_allclose(lam.hole.sigma_tt, plain.hole.sigma_tt, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("case, missing", [
    (pin_case(model="full", clearance=-1e-3), "an interference fit on the full pin model"),
    (pin_case(mu=float("inf")), "a bonded pin"),
    (pin_case(load=[LoadStep(0.01), LoadStep(0.0)]), "force control to a bearing load 0"),
    (pin_case(bypass=(0.01, 0.02), load=[LoadStep(0.0), LoadStep(0.02)]),
     "a bypass in a load history"),
    (pin_case(bypass=0.01, load=[LoadStep(0.01), LoadStep(0.02)]), "a bypass in a load history"),
    (pin_case(bypass=0.01, clearance=-1e-3, load=[LoadStep(0.0), LoadStep(0.02)]),
     "bypass first with an interference fit"),
], ids=["full-interference", "bonded", "force-to-zero", "bypass-grows-in-step-2",
        "bearing-in-step-1", "bypass-first-interference"])
def test_unsupported_pin_cases_are_refused_by_name(case, missing):
    with pytest.raises(UnsupportedCase) as info:
        check_supported(case)
    assert any(missing in m for m in info.value.missing), info.value.missing


# --- dolfinx --------------------------------------------------------------------------------------

@lru_cache(maxsize=None)
def fem(case: PinCase, degree: int, level: int, steps: int | None = None):
    import verification
    return verification.solve_pin(case, degree=degree, level=level, steps=steps)


@lru_cache(maxsize=None)
def hyb(case: PinCase, level: int = 3):
    return hybrid.solve_pin(case.with_(mesh={"level": level}))


@pytest.mark.dolfinx
@pytest.mark.parametrize("mu, clearance", [(0.0, 0.0), (0.2, CLEARANCE)],
                         ids=["neat-frictionless", "clearance-mu0.2"])
def test_equilibrium_and_the_prescribed_bearing_stress(mu, clearance):
    pytest.importorskip("dolfinx")
    case = pin_case(mu=mu, clearance=clearance)
    res = fem(case, 1, 0)
    # the hole's Nitsche traction carries the core's reaction: both are assembled from the
    # converged solution, which satisfies the residual to the Newton tolerance (~1e-10 relative)
    assert res.contact_force == pytest.approx(res.reaction, rel=1e-8)
    # force control: the bordered unknown meets the load to the same tolerance
    assert res.bearing_stress == pytest.approx(case.load.value, rel=1e-8)
    assert 0.0 < res.contact_half_angle < 90.0
    if mu == 0.0:
        assert np.isnan(res.stick_angle) and np.isnan(res.slip_angle)
    else:   # the contact arc is the union of the stick and slip arcs
        assert res.stick_angle + res.slip_angle == pytest.approx(res.contact_half_angle, rel=1e-12)
    # facets: zone fractions in [0, 1], the arcs contiguous (contact from theta = 0 on)
    f = res.facets
    assert np.all((f["contact"] >= 0) & (f["contact"] <= 1))
    closed = f["contact"] > 0.5
    assert closed[0] and not np.any(np.diff(closed.astype(int)) > 0)


@pytest.mark.quick
@pytest.mark.dolfinx
def test_command_line_solves_a_toml_pin_case(tmp_path, capsys):
    pytest.importorskip("dolfinx")
    from verification.cli import main, run
    src = tmp_path / "pin.toml"
    src.write_text('name = "iso"\nclearance = 0.002\nmu = 0.2\n[plate]\nkind = "isotropic"\n'
                   'E = 10.0\nnu = 0.3\nplane = "stress"\n[load]\ncontrol = "force"\n'
                   'value = 0.04\n')
    assert main(["pin", "--file", str(src), "--level", "0", "--out", str(tmp_path)]) == 0
    data = json.loads((tmp_path / "iso.fenicsx-p1-l0.json").read_text())
    assert 0.0 < data["contact_half_angle"] < 90.0
    assert data["bearing_stress"] == pytest.approx(0.04, rel=1e-8)
    assert "half-angle=" in capsys.readouterr().out
    assert run(main, ["pin", "--file", str(tmp_path / "nope.toml"), "--out", str(tmp_path)]) == 2
    bonded = tmp_path / "bonded.toml"
    bonded.write_text(src.read_text().replace("mu = 0.2", "mu = inf"))
    assert run(main, ["pin", "--file", str(bonded), "--out", str(tmp_path)]) == 2
    assert "a bonded pin" in capsys.readouterr().err


# --- cross-method: hybrid (level 3, 0.47 deg pairs) against FEniCSx --------------------------------
#
# Measured (c = 2e-3 R, mu = 0.2, P / (E* c) = 2; FEniCSx's own mesh, hole facets of 3.75 deg at
# level 0 and 1.875 deg at level 1; hybrid's contact end located between its pairs; sigma_tt at
# the FEniCSx facet midpoint nearest 90 deg, 89.06 and 90.94 deg being equidistant, and hybrid's
# interpolated there):
#
#                          half-angle   stick arc   peak sigma_rr   sigma_tt at ~90 deg
#   isotropic   hybrid L3   66.82                    -1.0808         1.2998
#               P2 L1       66.56        14.06       -1.0808         1.2984
#               P1 L1       65.63        13.13       -1.0956         1.3014
#   orthotropic hybrid L3   64.91                    -1.1198         4.6309
#               P2 L1       64.69         3.75       -1.1239         4.6114
#               P1 L1       63.75         2.40       -1.1933         4.3533
#
# On hybrid's nodes (the pin's mesh before it had its own) P2 L1 gave the same half-angles and
# stick arcs, peak sigma_rr -1.0768 / -1.1263 (-0.36 / +0.58 % of hybrid, now +0.00 / +0.36 %),
# sigma_tt -0.11 / -0.46 % (now -0.11 / -0.42 %); P1 L1 peak sigma_rr -0.36 / +1.40 % (now +1.37 /
# +6.6 %, level 2 +4.0 %: the first-order triangles at the hole are near square here, hybrid's
# radially finer).
# FEniCSx's own error (against hybrid level 4) fell from level 0 to 1 on hybrid's nodes: P2
# sigma_tt 2.7 -> 1.0 %, peak sigma_rr 1.4 -> 0.6 % (orthotropic); P1 sigma_tt 14.8 -> 6.6 %.
PLATES = {"isotropic": ISO, "orthotropic": ORTHO}
#: (degree, plate): (angle tolerance in facets, peak sigma_rr rtol, sigma_tt at 90 deg rtol)
TOLERANCES = {
    (2, "isotropic"): (1.0, 0.015, 0.02), (2, "orthotropic"): (1.0, 0.015, 0.02),
    (1, "isotropic"): (1.0, 0.015, 0.02), (1, "orthotropic"): (1.0, 0.08, 0.10),
}
# P1 orthotropic peak sigma_rr: the constant stress of the facet's triangle, measured +6.6 % at
# level 1 and +4.0 % at level 2 (half-angle 64.43 deg): discretization error, converging
FACET = 1.875   # degrees: a hole facet of the FEniCSx level-1 mesh


def _tt_near_90(res, ref) -> tuple[float, float]:
    """FEniCSx's sigma_tt / sigma_b at its facet midpoint nearest 90 deg, and hybrid's there."""
    i = int(np.argmin(np.abs(res.hole.theta - 90.0)))
    return res.hole.sigma_tt[i], float(np.interp(res.hole.theta[i], ref.hole.theta, ref.hole.sigma_tt))


@pytest.mark.dolfinx
@pytest.mark.slow
@pytest.mark.parametrize("degree", [2, 1], ids=["P2", "P1"])
@pytest.mark.parametrize("plate", list(PLATES), ids=list(PLATES))
def test_hole_stresses_and_contact_arc_agree_with_hybrid(plate, degree):
    pytest.importorskip("dolfinx")
    case = pin_case(PLATES[plate])
    res, ref = fem(case, degree, 1), hyb(case)
    angle, rr, tt = TOLERANCES[degree, plate]
    assert abs(res.contact_half_angle - ref.contact_half_angle) <= angle * FACET
    assert res.hole.peaks()["sigma_rr"]["value"] == pytest.approx(
        ref.hole.peaks()["sigma_rr"]["value"], rel=rr)
    fe_tt, ref_tt = _tt_near_90(res, ref)
    assert fe_tt == pytest.approx(ref_tt, rel=tt)


@pytest.mark.dolfinx
@pytest.mark.slow
@pytest.mark.parametrize("plate", list(PLATES), ids=list(PLATES))
def test_stick_and_slip_arcs_agree_with_hybrid(plate):
    pytest.importorskip("dolfinx")
    case = pin_case(PLATES[plate])
    res, ref = fem(case, 2, 1), hyb(case)
    (stick,) = ref.arcs["STICK"]            # one stick arc round theta = 0 in hybrid
    (slip,) = ref.arcs["SLIP"]              # and one slip arc out to the contact edge
    assert stick[0] == 0.0 and slip[1] == pytest.approx(ref.contact_half_angle_bounds[0], rel=1e-12)
    # hybrid's arc ends lie half-way between its pairs (0.47 deg): within one FEniCSx facet
    assert abs(res.stick_angle - 0.5 * (stick[1] + slip[0])) <= FACET
    assert abs(res.slip_angle - (ref.contact_half_angle - 0.5 * (stick[1] + slip[0]))) <= FACET
    # FEniCSx's zones are contiguous too: stick, then slip, then open
    f = res.facets
    assert not np.any(np.diff((f["stick"] > 0.5).astype(int)) > 0)


# --- the interference fit: Lame's fit pressure and hybrid (level 2) ----------------------------------
#
# A similar pin (the plate's material) in a 320 R plate (the infinite plate of Lame's p0),
# interference 0.005 R, the bearing stress 0.8 P_sep / (2 R) (full contact: below separation).
# Measured (FEniCSx P2 level 0 / level 1; hybrid level 2):
#
#                     fit pressure vs Lame   vs hybrid   sigma_tt at ~90 deg vs hybrid
#   mu = 0    P2 L0   +0.78 %                +0.05 %     -0.47 % (88.1 deg)
#             P2 L1   +0.73 %                +0.003 %    -0.47 % (89.1 deg)
#   mu = 0.2  P2 L0   +0.78 %                +0.05 %     -0.39 %
#             P2 L1   +0.73 %                +0.003 %    -0.44 %
#   hybrid L2         +0.73 %
#
# Both methods are +0.73 % off Lame's solid pin: the pin's rigid core (0.1 R) stiffens it (the
# README; tests/test_pin_interference.py). The tolerances are the 2 %.
INTERFERENCE, LARGE_PLATE = 0.005, 320.0


def interference_case(mu: float) -> PinCase:
    from hybrid.theory import fit_pressure
    p0 = fit_pressure(INTERFERENCE, 1.0, ISO, ISO)
    return PinCase(plate=ISO, pin=ISO, clearance=-INTERFERENCE, mu=mu, width=LARGE_PLATE,
                   edge_distance=LARGE_PLATE / 2, length=LARGE_PLATE,
                   load=Load(control="force", value=0.8 * 0.5 * np.pi * p0))


def _check_interference(mu: float, level: int) -> None:
    from hybrid.theory import fit_pressure
    case = interference_case(mu)
    res, ref = fem(case, 2, level), hyb(case, 2)
    p0 = fit_pressure(INTERFERENCE, 1.0, ISO, ISO)
    assert res.fit_pressure == pytest.approx(p0, rel=0.02)
    assert res.fit_pressure == pytest.approx(ref.fit_pressure, rel=0.02)
    # below separation the contact stays closed all round; the load is met (force control)
    assert res.contact_half_angle == pytest.approx(180.0, rel=1e-12)
    assert res.bearing_stress == pytest.approx(case.load.value, rel=1e-8)
    fe_tt, ref_tt = _tt_near_90(res, ref)
    assert fe_tt == pytest.approx(ref_tt, rel=0.02)
    assert json.loads(json.dumps(res.to_dict()))["fit_pressure"] == pytest.approx(res.fit_pressure)


@pytest.mark.dolfinx
def test_interference_fit_pressure_and_hoop_stress_agree_with_lame_and_hybrid():
    pytest.importorskip("dolfinx")
    _check_interference(0.0, 0)


@pytest.mark.dolfinx
@pytest.mark.slow
@pytest.mark.parametrize("mu", [0.0, 0.2], ids=["frictionless", "mu0.2"])
def test_interference_on_level_1_closer_to_hybrid(mu):
    pytest.importorskip("dolfinx")
    _check_interference(mu, 1)
    case = interference_case(mu)
    ref = hyb(case, 2).fit_pressure
    # the fit pressure converges onto hybrid's: measured 0.05 % -> 0.003 %
    assert abs(fem(case, 2, 1).fit_pressure / ref - 1) < abs(fem(case, 2, 0).fit_pressure / ref - 1)


# --- bypass and interference beyond separation: hybrid (level 3) against FEniCSx P2 level 0 --------
#
# The criterion (issue 20): the methods agree on each new loading as on the clearance case
# above: the contact half-angle within one FEniCSx facet, the peak pressure and the hoop stress
# (at ~90 deg, as above) within 2 %. Frictionless, so the path is irrelevant (frictionless elastic
# contact is path independent) and FEniCSx takes one load step after its trial (measured: 4 steps
# change no number below by more than 1e-4); bypass first, then bearing (the history
# (LoadStep(0), LoadStep(s_b)), the bypass held) ends where the proportional path does, in both
# methods (measured: FEniCSx 7e-14, hybrid 1e-12 in sigma_tt / sigma_b), so the numbers below are
# those of both paths. Measured (relative differences FEniCSx / hybrid - 1):
#
#                             half-angle (deg)     peak sigma_rr   sigma_tt ~90   peak sigma_tt
#   bypass -0.5 sigma_b       52.50 vs 52.62       -0.37 %         +0.01 %        -9.8 % (53.4 deg)
#   bypass +0.5 sigma_b       75.00 vs 75.16       -0.93 %         -0.08 %        +0.31 % (82.5 deg)
#   interference, 2 P_sep     103.13 vs 104.06     -0.04 %         -0.46 %        -3.7 % (105 deg)
#
# The peak hoop stress of the compressive bypass and of the interference fit lies at the contact
# edge (where the pressure falls to zero), which neither method resolves to 2 % on these meshes:
# hybrid's own peak moves +3.4 % and +2.6 % from level 2 to 3 to 4 (bypass -0.5; interference:
# +1.1 %, +0.5 %), and FEniCSx's level 0 samples it at facet midpoints 3.75 deg apart (level 1:
# -3.1 % for bypass -0.5, at 70 s). There only its position is checked (at the contact edge, within
# a facet, in both methods); the tensile bypass's peak, at ~82 deg inside the arc, is checked to 2 %.
FACET_L0 = 3.75   # degrees: a hole facet of the FEniCSx level-0 mesh


def _agree_on_arc_pressure_and_hoop(res, ref) -> None:
    """The issue's criterion between FEniCSx ``res`` (level 0) and hybrid ``ref``: the contact
    half-angle within one facet, the peak pressure and sigma_tt at ~90 deg within 2 %."""
    assert abs(res.contact_half_angle - ref.contact_half_angle) <= FACET_L0
    assert res.hole.peaks()["sigma_rr"]["value"] == pytest.approx(
        ref.hole.peaks()["sigma_rr"]["value"], rel=0.02)
    fe_tt, ref_tt = _tt_near_90(res, ref)
    assert fe_tt == pytest.approx(ref_tt, rel=0.02)


def _peak_at_contact_edge(res) -> bool:
    """Whether the peak hoop stress lies within one level-0 facet of the contact edge."""
    return abs(res.hole.peaks()["sigma_tt"]["theta"] - res.contact_half_angle) <= FACET_L0


def bypass_case(ratio: float, path: str, mu: float = 0.0) -> PinCase:
    """pin_case (frictionless by default) with the bypass ``ratio`` sigma_b, applied in
    proportion to the bearing load or first (then held while the bearing load is applied)."""
    plain = pin_case(mu=mu)
    case = plain.with_(bypass=ratio * plain.load.value)
    if path == "bypass-first":
        case = case.with_(load=(LoadStep(0.0), LoadStep(plain.load.value)))
    return case


@pytest.mark.dolfinx
@pytest.mark.parametrize("path", ["proportional", "bypass-first"])
@pytest.mark.parametrize("ratio", [-0.5, 0.5], ids=["compressive", "tensile"])
def test_bypass_agrees_with_hybrid(ratio, path):
    pytest.importorskip("dolfinx")
    case = bypass_case(ratio, path)
    res, ref = fem(case, 2, 0, 1), hyb(case)
    # the loads are met: force control to the Newton tolerance (~1e-10 relative), the bypass
    # is the set value of its Constant at the end of the path (round-off)
    assert res.bearing_stress == pytest.approx(ref.bearing_stress, rel=1e-8)
    assert res.contact_force == pytest.approx(res.reaction, rel=1e-8)
    assert res.bypass_stress == pytest.approx(ref.bypass_stress, rel=1e-12)
    _agree_on_arc_pressure_and_hoop(res, ref)
    fe_peak, ref_peak = res.hole.peaks()["sigma_tt"], ref.hole.peaks()["sigma_tt"]
    if ratio > 0:
        assert fe_peak["value"] == pytest.approx(ref_peak["value"], rel=0.02)
    else:
        assert _peak_at_contact_edge(res) and _peak_at_contact_edge(ref)
    # the NASA trend in both methods: compressive bypass shrinks the arc, tensile lengthens it
    # (by 10 deg and more against the bearing-only arc of ~65.6 deg, many facets)
    base = hyb(pin_case(mu=0.0)).contact_half_angle
    for r in (res, ref):
        assert np.sign(r.contact_half_angle - base) == np.sign(ratio)
        assert abs(r.contact_half_angle - base) > 2 * FACET_L0


@pytest.mark.dolfinx
@pytest.mark.parametrize("ratio", [-0.5, 0.5], ids=["compressive", "tensile"])
def test_bypass_first_ends_where_the_proportional_path_does(ratio):
    """Frictionless elastic contact is path independent: FEniCSx's two paths (the trial and
    the follower of the bypass-first path are its own code) end in the same state, to the
    Newton tolerance (rtol 1e-10 of the step's out-of-balance force; measured 2e-14 / 7e-14 in
    sigma_tt / sigma_b and the same contact zones); the bound 1e-8 leaves the margin of the
    conditioning of the stress recovery."""
    pytest.importorskip("dolfinx")
    first, prop = fem(bypass_case(ratio, "bypass-first"), 2, 0, 1), fem(bypass_case(ratio, "proportional"), 2, 0, 1)
    assert first.stats["load_step"][-1] == 1 and set(prop.stats["load_step"]) == {0}
    np.testing.assert_allclose(first.hole.sigma_tt, prop.hole.sigma_tt, rtol=0, atol=1e-8)
    np.testing.assert_allclose(first.hole.sigma_rr, prop.hole.sigma_rr, rtol=0, atol=1e-8)
    np.testing.assert_array_equal(first.facets["contact"], prop.facets["contact"])


# With friction (mu = 0.2, FEniCSx's default 16 load steps, 11-23 s each) the path matters: the
# stick arc round theta = 0 is ~7.5 deg on the proportional path and ~24.4 deg bypass first for
# the compressive bypass, 22.5 and 5.6 deg for the tensile one, in both methods. Measured
# (FEniCSx P2 level 0 - hybrid level 3; compressive proportional, first, tensile proportional,
# first): stick arc -0.23 deg in all four (against the middle of hybrid's last stick and first
# slip pair, 0.47 deg apart; FEniCSx's zone ends on its 3.75-deg facets' quadrature points),
# half-angle -0.43 / -0.29 / +0.47 / +0.34 deg, peak sigma_rr -0.13 / -0.15 / -1.50 / -1.47 %,
# sigma_tt ~90 +0.04 / +0.08 / -0.09 / -0.09 %; the peak sigma_tt, at the contact edge here in
# all four, -10.6 / -10.7 / -2.2 / -2.1 % (not checked, as above).
@pytest.mark.dolfinx
@pytest.mark.slow
@pytest.mark.parametrize("ratio", [-0.5, 0.5], ids=["compressive", "tensile"])
def test_bypass_path_with_friction_agrees_with_hybrid(ratio):
    pytest.importorskip("dolfinx")
    stick = {}
    for path in ("proportional", "bypass-first"):
        case = bypass_case(ratio, path, mu=0.2)
        res, ref = fem(case, 2, 0), hyb(case)
        _agree_on_arc_pressure_and_hoop(res, ref)
        (hyb_stick,) = ref.arcs["STICK"]      # one stick arc round theta = 0 in hybrid
        (hyb_slip,) = ref.arcs["SLIP"]
        # hybrid's stick end lies between its last sticking and first slipping pair
        middle = 0.5 * (hyb_stick[1] + hyb_slip[0])
        assert abs(res.stick_angle - middle) <= FACET_L0
        stick[path] = res.stick_angle, middle
    # the path dependence is many facets, so the agreement above is not the paths' sameness
    (fe_p, hy_p), (fe_f, hy_f) = stick["proportional"], stick["bypass-first"]
    assert abs(fe_p - fe_f) > 3 * FACET_L0 and abs(hy_p - hy_f) > 3 * FACET_L0


@pytest.mark.dolfinx
def test_interference_beyond_separation_agrees_with_hybrid():
    pytest.importorskip("dolfinx")
    from hybrid.theory import fit_pressure
    # twice the bearing stress of first separation (pi p0 / 2 in an infinite plate): the pin
    # has left the hole's far side, the contact arc is partial (~104 deg)
    p0 = fit_pressure(INTERFERENCE, 1.0, ISO, ISO)
    case = interference_case(0.0).with_(load=Load(control="force", value=np.pi * p0))
    res, ref = fem(case, 2, 0), hyb(case)
    assert ref.separation_bearing_stress < case.load.value
    assert 90.0 < ref.contact_half_angle < 180.0 - FACET_L0
    assert res.bearing_stress == pytest.approx(case.load.value, rel=1e-8)
    assert res.fit_pressure == pytest.approx(ref.fit_pressure, rel=0.02)
    _agree_on_arc_pressure_and_hoop(res, ref)
    assert _peak_at_contact_edge(res) and _peak_at_contact_edge(ref)
