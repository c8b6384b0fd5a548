"""Pin histories in verification: the full model (the rigid core's u_y a second channel) and
load histories under displacement or force control (bearing, transverse load, its
reversal), against the half model and against hybrid.solve_pin."""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest

import hybrid
from hybrid import Load, LoadStep, Material, PinCase
from verification import UnsupportedCase, check_supported

ISO = Material.isotropic(10.0, 0.3, "stress")
OFF_AXIS = Material.orthotropic(30.0, 18.0, 18.0, 0.2, 0.2, 0.2, 0.7, angle=45.0, plane="stress")
#: clearance 2e-3 R; the core's bearing displacement 3e-3 R (P / (E* c) ~ 2, a contact
#: half-angle of ~65 deg) and a transverse one as large (F_y ~ 0.13 F_x)
CLEARANCE, BEARING, TRANSVERSE = 2e-3, 3e-3, 3e-3
HISTORY = (LoadStep(BEARING, 0.0, "displacement"), LoadStep(BEARING, TRANSVERSE, "displacement"),
           LoadStep(BEARING, -TRANSVERSE, "displacement"))


def history_case(plate=ISO, steps=HISTORY, **kw) -> PinCase:
    """mu = 0.2, clearance 2e-3 R, the full model, ``steps`` (default: HISTORY)."""
    kw = {"mu": 0.2, "clearance": CLEARANCE, "model": "full", **kw}
    return PinCase(plate=plate, load=steps, **kw)


# --- what verification accepts and refuses (no dolfinx) ------------------------------------------

@pytest.mark.parametrize("case", [
    history_case(),
    history_case(OFF_AXIS, steps=(LoadStep(BEARING, 0.0, "displacement"),)),
    PinCase(plate=OFF_AXIS, load=Load(control="displacement", value=BEARING)),
    history_case(steps=HISTORY + (LoadStep(0.0, 0.0, "displacement"),), clearance=0.0),
    PinCase(plate=ISO, load=(LoadStep(BEARING, 0.0, "displacement"),
                             LoadStep(0.5 * BEARING, 0.0, "displacement"))),
    PinCase(plate=OFF_AXIS, load=Load(control="force", value=0.01)),
    history_case(steps=(LoadStep(0.01), LoadStep(0.01, 0.002))),
    history_case(steps=(LoadStep(BEARING, 0.0, "displacement"), LoadStep(0.01))),
], ids=["transverse-history", "off-axis-step", "off-axis-load", "unloading-neat-fit",
        "half-model-history", "off-axis-force", "force-history", "mixed-controls"])
def test_histories_and_the_full_model_are_supported(case):
    assert check_supported(case) is None


@pytest.mark.parametrize("case, missing", [
    (history_case(clearance=-1e-3), "an interference fit on the full pin model"),
    (history_case(bypass=0.01), "a bypass in a load history"),
    (PinCase(plate=OFF_AXIS, bypass=0.01, load=Load(control="displacement", value=BEARING)),
     "a bypass on the full pin model"),
    (history_case(steps=(LoadStep(0.01), LoadStep(0.0, 0.002))),
     "load step 2: force control to a bearing load 0 <= 0"),
], ids=["interference", "bypass-history", "bypass-full", "force-lift-off"])
def test_the_full_model_gaps_are_refused_by_name(case, missing):
    with pytest.raises(UnsupportedCase) as info:
        check_supported(case)
    assert any(missing in m for m in info.value.missing), info.value.missing


# --- dolfinx ------------------------------------------------------------------------------------

@lru_cache(maxsize=None)
def fem(case: PinCase, degree: int, level: int):
    import verification
    return verification.solve_pin(case, degree=degree, level=level)


@pytest.mark.dolfinx
def test_the_full_model_of_a_symmetric_case_is_the_half_model():
    # an isotropic plate, u_y = 0 on the core: the full model is the half model mirrored. The
    # meshes' node sets are mirror images, but the Delaunay triangles of the many cocircular
    # points (the rings' isosceles trapezoids) are not, so the two differ by the discretization:
    # measured (P1 level 0) bearing stress +0.036 %, F_y 7e-5 of F_x, the contact half-angle and
    # stick arc within one facet
    pytest.importorskip("dolfinx")
    half = PinCase(plate=ISO, mu=0.2, clearance=CLEARANCE,
                   load=Load(control="displacement", value=BEARING))
    full = half.with_(model="full")
    h, f = fem(half, 1, 0), fem(full, 1, 0)
    assert f.options["model"] == "full" and h.options["model"] == "half"
    assert f.bearing_stress == pytest.approx(h.bearing_stress, rel=2e-3)
    (step,) = f.steps
    assert abs(step.core_force[1]) <= 1e-3 * step.core_force[0]
    assert step.core_u == (BEARING, 0.0)
    facet = 3.75     # degrees: a hole facet at level 0
    assert abs(f.contact_half_angle - h.contact_half_angle) <= facet
    assert abs(f.stick_angle - h.stick_angle) <= facet
    assert f.stats["hole_facets"] == 2 * h.stats["hole_facets"] == 96   # 48 per half at level 0


# --- the pin history against hybrid -------------------------------------------------------------
#
# Bearing, then the transverse core displacement +t, then its reversal to -t (mu = 0.2, c = 2e-3 R,
# the isotropic plate, full model), FEniCSx P2 level 0 (3.75 deg hole facets) against hybrid level
# 3 (0.47 deg pairs). hybrid's own convergence (level 3 -> 4) changes sigma_tt(+-90 deg) by at most
# 0.17 % and the peak pressure by at most 0.09 %; level 3 is its reference here. Measured
# (FEniCSx - hybrid) / hybrid, steps 1 / 2 / 3:
#
#   sigma_tt(+90 deg)   -0.19 %   +0.09 %   -0.40 %
#   sigma_tt(-90 deg)   -0.18 %   -0.40 %   +0.07 %
#   peak -sigma_rr      -0.24 %   +0.27 %   +0.93 %   (at 0, 7.5, -9.4 deg in hybrid)
#   F_x of the core     +0.01 %   +0.06 %   +0.05 %
#   F_y of the core         -     +3.9 %    +3.9 %    (hybrid's F_y falls 1.7, 1.6, 1.5 % per
#                                                       level from 1 to 4: not converged)
#
# The peak hoop stress at the contact end (FEniCSx -5.0 / -3.8 / -4.0 %) is not tested: hybrid's
# moves +1.7 % from level 3 to 4 and FEniCSx samples it 3.75 deg apart. The tolerances are the
# issue's 2 % for the hole-edge stresses and F_x, and 6 % for F_y (its measured 3.9 % and hybrid's
# unconverged 1.5 % per level).


def _at(theta_deg, values, angle: float) -> float:
    """``values`` at ``angle`` (degrees), linear between the samples by angle."""
    order = np.argsort(theta_deg)
    return float(np.interp(angle, np.asarray(theta_deg)[order], np.asarray(values)[order]))


@lru_cache(maxsize=None)
def hyb_step(k: int, level: int = 3):
    """hybrid's state after step k of the history: the history truncated to k steps (the path
    up to it is the same)."""
    return hybrid.solve_pin(history_case(steps=HISTORY[:k]).with_(mesh={"level": level}))


@pytest.mark.dolfinx
@pytest.mark.slow
def test_pin_history_hole_edge_stresses_agree_with_hybrid():
    pytest.importorskip("dolfinx")
    res = fem(history_case(), 2, 0)
    assert len(res.steps) == len(HISTORY)
    assert res.options["model"] == "full"
    for k, st in enumerate(res.steps, 1):
        ref = hyb_step(k)
        s = ref.bearing_stress
        th, tt, rr = ref.hole.theta, ref.hole.sigma_tt * s, ref.hole.sigma_rr * s
        where = f"step {k}"
        assert st.core_u == pytest.approx((HISTORY[k - 1].normal, HISTORY[k - 1].tangential),
                                          abs=1e-15), where
        for angle in (90.0, -90.0):
            assert _at(st.theta, st.sigma_tt, angle) == pytest.approx(_at(th, tt, angle),
                                                                      rel=0.02), where
        assert st.sigma_rr.min() == pytest.approx(rr.min(), rel=0.02), where
        F = ref.load_path[-1]
        assert st.core_force[0] == pytest.approx(F[2], rel=0.02), where
        if k > 1:
            assert st.core_force[1] == pytest.approx(F[3], rel=0.06), where
    # the reversal is not the mirror image of the transverse step (friction's memory): the
    # peak pressure of step 3 is 1.1 % (hybrid) / 1.8 % (FEniCSx) above step 2's
    p2, p3 = -res.steps[1].sigma_rr.min(), -res.steps[2].sigma_rr.min()
    assert p3 > 1.005 * p2
    # steps 2 and 3 follow from the converged state of the one before: sub-steps of both
    assert sorted(set(res.stats["load_step"])) == [0, 1, 2]


# --- the full model under force control (the core's F_x and F_y both force controlled) ----------

#: the bearing stress of P / (E* c) ~ 2 (HISTORY's bearing displacement gives ~ this), then a
#: transverse force of 0.1 of it (half of mu: below gross sliding of the pin in the hole)
SIGMA_B = 0.03
FORCE_HISTORY = (LoadStep(SIGMA_B), LoadStep(SIGMA_B, 0.1 * SIGMA_B))


@pytest.mark.dolfinx
@pytest.mark.slow
def test_full_model_force_history_hole_edge_stresses_agree_with_hybrid():
    # Bearing then transverse force on the full model (isotropic plate, c = 2e-3 R, mu = 0.2),
    # FEniCSx P1 level 0 against hybrid level 3 (its sigma_tt(+-90 deg) converged to 0.17 %
    # from level 3 to 4, see above). The forces per modelled part (P = 2 R sigma_b on the full
    # model) are met to the Newton tolerance (rtol times the step's out-of-balance force ~ P:
    # 10 rtol of P); sigma_tt(+-90 deg) within the 2 %. Measured (FEniCSx - hybrid) /
    # hybrid: +0.01 / -0.03 % (step 1), -0.06 / -0.05 % (step 2). The core's u_y is not
    # compared: FEniCSx 6.17e-3, hybrid 6.86e-3 (the transverse stiffness that makes F_y
    # unconverged in hybrid, 1.5 % per level, above).
    pytest.importorskip("dolfinx")
    from verification import NitscheOptions
    case = history_case(steps=FORCE_HISTORY)
    res = fem(case, 1, 0)
    assert res.options["model"] == "full" and len(res.steps) == 2
    P = 2.0 * case.radius * SIGMA_B
    rtol = NitscheOptions().rtol
    for k, st in enumerate(res.steps, 1):
        target = FORCE_HISTORY[k - 1]
        assert st.core_force == pytest.approx((target.normal / SIGMA_B * P,
                                               target.tangential / SIGMA_B * P),
                                              abs=10 * rtol * P), k
        ref = hybrid.solve_pin(case.with_(load=FORCE_HISTORY[:k], mesh={"level": 3}))
        s = ref.bearing_stress
        for angle in (90.0, -90.0):
            assert _at(st.theta, st.sigma_tt, angle) == pytest.approx(
                _at(ref.hole.theta, ref.hole.sigma_tt * s, angle), rel=0.02), (k, angle)
    # the transverse force moves the core along +y
    assert res.steps[1].core_u[1] > 0.0
