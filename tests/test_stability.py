"""Stiff and extreme cases: the paper's catalogue ``hybrid.paper.stability.scenarios()`` on
the default mesh (``benchmarks/stability_report.py`` runs it over a mesh ladder). Each must give a
finite, equilibrated, converged answer, or a clear error."""
import math

import numpy as np
import pytest

import hybrid
from hybrid.paper.stability import Reference, scenarios
from hybrid.paper.stability import diagnose as diagnose_scenario
from hybrid.stability import diagnose
from roundoff import roundoff_bound

SCENARIOS = {s.id: s for s in scenarios()}
# Pressure error against the rigid flat punch (x/w <= 0.8) allowed on the default mesh
# (level 1): the mesh error there is 0.3 % (rigid-limit check, test_punch.py) plus the
# finite-block error 0.1 %; measured 0.17 % (ps4 block), 0.29 % (punch), 0.28 % (soft
# block). 1 % keeps a factor 3 and still fails a locking element by two orders.
RIGID_TOL = 0.01


@pytest.mark.parametrize("scenario", list(SCENARIOS.values()), ids=list(SCENARIOS))
def test_scenario_is_sound(scenario):
    # Every extreme case: finite; the nodal equilibrium holds as a componentwise backward
    # error to 1e-9 (round-off of the solves; measured <= 3.2e-11); the Signorini-Coulomb
    # conditions hold pair by pair to 1e-8 (10x the contact solvers' tolerance 1e-9;
    # measured <= 4.4e-16 here and on the 30 paper cases with both algorithms); contact condition < 1e12; the structure stiffness estimate < 1e14
    # (measured <= 3.5e11: a stiff nearly incompressible punch); and within RIGID_TOL of
    # the rigid-punch curve where that applies, except for the displacement element q4,
    # which must be seen to lock (measured 205 %).
    res = hybrid.solve_punch(scenario.case.with_(solver={"condition_estimate": True}))
    d = diagnose_scenario(res, scenario.reference)
    assert d.sound(), d
    assert d.stiffness_condition < 1e14, d
    if scenario.reference is Reference.RIGID_PUNCH:
        if scenario.case.mesh.element is hybrid.ElementFamily.Q:
            assert d.pressure_error > 0.5, d
        else:
            assert d.pressure_error < RIGID_TOL, d


def test_diagnostics_catch_a_broken_equilibrium():
    # The soundness check can fail: normal tractions 1e-4 off the ones that balance the
    # structure leave a nodal residual of 1e-4 of the contact force at the contact dofs; as a
    # backward error (divided by |K| |u| + |f_c| there, ~600 |f_c|) that is at most 1e-4 and
    # measured 1.6e-7, far above the round-off of a correct state (measured 2e-16).
    res = hybrid.solve_punch(SCENARIOS["mu=0.1"].case)
    res.steps[-1].t_n[:] *= 1 + 1e-4
    d = diagnose(res)
    assert not d.sound() and 1e-8 < d.equilibrium_error <= 1e-4


def test_diagnostics_catch_broken_contact_conditions():
    # Pair-by-pair Coulomb and Signorini violations in a real result are reported with their
    # size, in units of the largest |t_n| (tractions) and of the gap scale.
    res = hybrid.solve_punch(SCENARIOS["mu=0.1"].case)
    # the residuals of a sound result are round-off of the contact system (units: max |t_n|
    # and the gap scale): bound 3.8e-10; measured 5.6e-17 (1 BLAS thread), 1.1e-16 (2)
    zero = roundoff_bound(res.stats["contact_condition"], 1.0)
    assert diagnose(res).kkt.worst < zero
    st = res.steps[-1]
    slipping = [i for i, s in enumerate(st.pair_states) if s is hybrid.PairState.SLIP]
    i = slipping[len(slipping) // 2]
    st.slip_direction[i] *= -1                         # friction along the slip, not against it
    d = diagnose(res)
    assert not d.sound()
    # |t_t - mu xi |t_n|| = 2 mu |t_n| on the cone, in units of max |t_n|
    assert d.kkt.slip[i] == pytest.approx(2 * 0.1 * abs(st.t_n[i]) / np.abs(st.t_n).max(),
                                          rel=1e-12)
    assert np.flatnonzero(d.kkt.slip > zero).tolist() == [i]
    st.slip_direction[i] *= -1
    st.gap[3] = -1e-6 * abs(st.gap).max() - 1e-6 * res.s   # an overlap
    d = diagnose(res)
    assert not d.sound() and d.kkt.penetration[3] > 0 and d.kkt.maxima()["slip"] < zero


PIN = hybrid.PinCase(plate=hybrid.Material.isotropic(10.0, 0.3, "stress"), clearance=0.01, mu=0.2,
                     mesh={"level": 0})


@pytest.mark.parametrize("case", [
    hybrid.paper_case("T2-07", mesh={"level": 0}, load=[
        hybrid.LoadStep(0.01), hybrid.LoadStep(0.01, 0.001), hybrid.LoadStep(0.0)]),
    PIN.with_(load=[hybrid.LoadStep(0.03), hybrid.LoadStep(0.03, 0.005)]),
    PIN.with_(load=[hybrid.LoadStep(0.005, control="displacement"),
                    hybrid.LoadStep(0.0, control="displacement")]),
    hybrid.OpenHoleCase(plate=hybrid.Material.isotropic(10.0, 0.3, "stress"), mesh={"level": 0}),
], ids=["punch-unloaded", "pin-transverse", "pin-unloaded", "open-hole"])
def test_diagnose_any_scene_and_unloaded_states(case):
    # A correct state is sound whatever the scene, and when the path ends unloaded too:
    # equilibrium within 1e-14 (a backward error: round-off, measured <= 3.3e-16), KKT within
    # 1e-12 (measured <= 8e-14, the slip condition after a transverse step).
    # The open hole has no contact: no pairs, no contact condition, equilibrium only.
    res = hybrid.solve(case)
    d = diagnose(res)
    assert d.sound(), d
    assert d.equilibrium_error < 1e-14 and d.kkt.worst < 1e-12, d
    # a displacement 1e-3 of the largest off anywhere is no equilibrium (measured 6e-3 on the
    # open hole): the check is alive
    res.u[10] += 1e-3 * np.abs(res.u).max()
    assert not diagnose(res).sound()


def test_the_paper_diagnostics_extend_the_generic_ones():
    # hybrid.paper.stability.diagnose is the generic diagnose (the same numbers, bit for bit)
    # plus the rigid-punch error, which only a punch result has: a pin result is refused
    # naming its class, before any work
    res = hybrid.solve_punch(SCENARIOS["k=1e-3-frictionless"].case.with_(mesh={"level": 0}))
    generic, paper = diagnose(res), diagnose_scenario(res, Reference.RIGID_PUNCH)
    assert (paper.equilibrium_error, paper.kkt.maxima(), paper.contact_condition) == (
        generic.equilibrium_error, generic.kkt.maxima(), generic.contact_condition)
    assert paper.pressure_error is not None and diagnose_scenario(res).pressure_error is None
    with pytest.raises(ValueError, match="applies to a punch result, got a PinResult"):
        diagnose_scenario(hybrid.solve(PIN), Reference.RIGID_PUNCH)


@pytest.mark.parametrize("mu", [1.0, 2.0, math.inf], ids=lambda m: f"mu={m}")
def test_full_stick_from_mu_one(mu):
    # measured: every pair but the one on the symmetry axis sticks from mu = 1 on
    res = hybrid.solve_punch(SCENARIOS[f"mu={mu:g}"].case)
    assert all(s is hybrid.PairState.STICK for s in res.pair_states[1:])


@pytest.mark.parametrize("value", [1e-9, 1e-1], ids=["tiny", "large"])
def test_indentation_extremes_are_scale_free(value):
    # A linear problem with a scale-free contact set: normalized results equal to the
    # contact tolerance scaled by the condition (1e-8 relative).
    ref = hybrid.solve_punch(hybrid.paper_case("T2-07"))
    res = hybrid.solve_punch(SCENARIOS[f"indentation={value:g}"].case)
    assert res.pair_states == ref.pair_states
    np.testing.assert_allclose(res.surface.sigma_y, ref.surface.sigma_y, rtol=1e-8)


@pytest.mark.parametrize("angle", [0.0, 15.0, 45.0, 90.0], ids=lambda a: f"{a:g}deg")
def test_off_axis_plies_use_the_full_model(angle):
    res = hybrid.solve_punch(SCENARIOS[f"angle={angle:g}"].case)
    assert res.punch_mesh.full == (angle % 90.0 != 0.0)


def test_off_axis_fibers_rejected_for_half_model():
    # An off-axis ply couples normal and shear stress: the mirror symmetry of the half model
    # is lost, so an explicit half model must be refused rather than solved wrongly.
    with pytest.raises(ValueError, match="not symmetric about x = 0"):
        hybrid.paper_case("T2-12", angle=30.0, geometry={"model": "half"})


def test_slender_elements_aspect_100():
    # A strip of 100:1 cells under uniaxial stress: the hybrid element is exact.
    mesh = hybrid.rectangle_mesh(20, 2, width=2.0, height=0.002)  # cells 0.1 x 0.001
    mat = hybrid.Material.isotropic(1.0, 0.3, "stress")
    K = hybrid.assemble_stiffness(mesh, mat)
    left = mesh.nodes_where(lambda x, y: x == 0.0)
    right = mesh.nodes_where(lambda x, y: np.isclose(x, 2.0))
    right = right[np.argsort(mesh.nodes[right, 1])]
    f = hybrid.edge_load(mesh, right, (1.0, 0.0))
    fixed = {int(2 * n): 0.0 for n in left}
    fixed[int(2 * left[0] + 1)] = 0.0
    u = hybrid.solve_linear(K, f, fixed)
    np.testing.assert_allclose(u[2 * right], 2.0, rtol=1e-8)  # u = sigma L / E
