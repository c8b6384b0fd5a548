"""Load histories of the punch in the dolfinx cross-check (:mod:`verification`): a history
step by step, with the slip increment since the last converged sub-step in the Coulomb law.

P1 on level 0 (the full model's 22 interface facets); ~20 s including form compilation (the
force control of both platen channels adds ~10 s). The fretting tests (slow: ~95 s, 140 s on
this machine under load; one solve for both) run hybrid's Cattaneo-Mindlin case with the mixed
formulation; its force-controlled version (slow) ~40 s."""
from __future__ import annotations

import json

import numpy as np
import pytest

pytest.importorskip("dolfinx")

import hybrid  # noqa: E402
from hybrid import Control, Load, LoadStep, PairState  # noqa: E402

from verification import NitscheOptions, solve_punch  # noqa: E402

pytestmark = pytest.mark.dolfinx

T2_07 = hybrid.paper_case("T2-07")          # isotropic block, steel punch, mu = 0.2
#: a 45 degree ply (plane strain): its shear-normal coupling ties the platen's x and y channels
OFF_AXIS_BLOCK = hybrid.Material.orthotropic(30.0, 18.0, 18.0, 0.2, 0.2, 0.2, 0.7, angle=45.0)
D = Control.DISPLACEMENT
PRESS = 1e-3                                # platen displacement of the press
MESH = {"degree": 1, "level": 0}
#: A step has converged at a residual of rtol times its out-of-balance force (or less); the
#: forces and tractions that must vanish are held to that fraction of the peak load.
RTOL = NitscheOptions().rtol


def history(*steps):
    return T2_07.with_(load=[LoadStep(n, t, control=D) for n, t in steps])


def test_a_one_step_history_is_the_plain_load():
    # The same path through the same solver: equal to round-off (1e-12 relative).
    for load, step in ((Load(D, PRESS), LoadStep(PRESS, control=D)),
                       (Load(Control.FORCE, 0.01), LoadStep(0.01))):
        plain = solve_punch(T2_07.with_(load=load), **MESH)
        hist = solve_punch(T2_07.with_(load=[step]), **MESH)
        assert len(plain.steps) == len(hist.steps) == 1
        a, b = plain.steps[0], hist.steps[0]
        np.testing.assert_allclose(b.platen_force, a.platen_force, rtol=1e-12)
        np.testing.assert_allclose(b.platen_u, a.platen_u, rtol=1e-12)
        for k in ("x", "t_n", "t_t"):
            np.testing.assert_allclose(getattr(b, k), getattr(a, k), rtol=1e-12, atol=0.0)
        assert b.pair_states == a.pair_states
        np.testing.assert_allclose(hist.reaction, plain.reaction, rtol=1e-12)
        assert plain.steps[0].platen_force[1] == pytest.approx(plain.reaction, rel=1e-12)


def test_gross_sliding_carries_mu_times_the_normal_force():
    # Press, then drag the platen 2x the press along +x: every facet slides along +x.
    res = solve_punch(history((PRESS, 0.0), (PRESS, 2 * PRESS)), **MESH)
    assert res.options["model"] == "full"       # chosen for a tangential load, as in hybrid
    st = res.steps[-1]
    assert set(st.pair_states) == {PairState.SLIP}
    assert st.platen_u == pytest.approx((2 * PRESS, -PRESS), rel=1e-15)
    Fx, Fy = st.platen_force
    # the Coulomb limit holds exactly at every quadrature point (a projection); the platen
    # forces are the residual at the top's dofs, equal to the interface integrals to the
    # convergence tolerance of the step (rtol times its out-of-balance force, ~|F|)
    assert Fx == pytest.approx(-T2_07.mu * Fy, rel=100 * RTOL)
    np.testing.assert_allclose(st.t_t, -T2_07.mu * st.t_n, rtol=1e-12, atol=0.0)
    assert (st.t_t > 0).all()                   # the block is dragged along the slip, +x
    assert (st.slip_direction == 1.0).all()     # as hybrid's on the same history
    assert Fx == pytest.approx(res.tangential_force, rel=100 * RTOL)


def test_unloading_after_partial_slip_returns_to_zero():
    # Press, drag to partial slip, then unload both channels to zero in one step.
    res = solve_punch(history((PRESS, 0.0), (PRESS, 1e-4), (0.0, 0.0)), **MESH)
    loaded, unloaded = res.steps[1], res.steps[2]
    assert {PairState.STICK, PairState.SLIP} <= set(loaded.pair_states)   # partial slip
    peak_F = np.abs(loaded.platen_force).max()
    peak_t = np.abs(loaded.t_n).max()
    assert np.abs(unloaded.platen_force).max() <= RTOL * peak_F
    assert np.abs(unloaded.t_n).max() <= RTOL * peak_t
    assert np.abs(unloaded.t_t).max() <= RTOL * peak_t
    assert res.stats["load_step"][-1] == 2


def test_press_drag_reverse_agrees_with_hybrid():
    # Against hybrid level 2 (89 pairs) on press, partial slip along +x, reversal to -x.
    # The tolerance: 4 times the two discretizations' difference on the plain press (the
    # normal force; measured 0.36 %): the tangential forces, set by the stick/slip zones
    # that level 0's 22 facets resolve coarsely, differ by 0.8-0.9 %.
    case = history((PRESS, 0.0), (PRESS, 1e-4), (PRESS, -1e-4))
    ver = solve_punch(case, **MESH)
    hyb = hybrid.solve_punch(case.with_(mesh={"level": 2}))
    press = abs(ver.steps[0].platen_force[1] / hyb.steps[0].platen_force[1] - 1.0)
    assert press < 0.005
    for k, (a, b) in enumerate(zip(ver.steps, hyb.steps)):
        assert a.platen_u == pytest.approx(b.platen_u, abs=1e-15)
        scale = abs(b.platen_force[1])
        assert abs(a.platen_force[1] - b.platen_force[1]) <= 4 * press * scale, k
        if k:
            assert a.platen_force[0] == pytest.approx(b.platen_force[0], rel=4 * press), k
    # the reversal turns the tangential force and the slip with it
    assert ver.steps[1].platen_force[0] > 0 > ver.steps[2].platen_force[0]
    for st, sign in zip(ver.steps[1:], (1.0, -1.0)):
        slip = np.asarray(st.pair_states) == PairState.SLIP
        assert slip.any() and (st.slip_direction[slip] == sign).all()
        assert (st.slip_direction[~slip] == 0.0).all()


def test_returning_the_platen_leaves_the_locked_in_shear():
    # Press, drag to partial slip, drag back to u_x = 0: the edge zones slipped and do not
    # slip back all the way, so a shear force against the drag remains (with the total
    # tangential displacement in the law instead of its increment it would vanish). Against
    # hybrid level 2 to 4 times the press difference of the two methods (0.36 %) times the
    # peak tangential force (measured: 2.6 % of the small remaining force, 0.16 % of the peak).
    case = history((PRESS, 0.0), (PRESS, 1e-4), (PRESS, 0.0))
    ver = solve_punch(case, **MESH)
    hyb = hybrid.solve_punch(case.with_(mesh={"level": 2}))
    press = abs(ver.steps[0].platen_force[1] / hyb.steps[0].platen_force[1] - 1.0)
    peak, back = ver.steps[1].platen_force[0], ver.steps[2].platen_force[0]
    assert back < 0.0
    assert abs(back - hyb.steps[2].platen_force[0]) <= 4 * press * peak


def test_force_and_displacement_steps_switch_control():
    # Frictionless: the state depends on the final load only. Press by force, unload by
    # force to half, then go to a platen displacement: the plain displacement solve, to the
    # tolerance of the solver (rtol times the step's out-of-balance force, ~ the load).
    case = T2_07.with_(mu=0.0)
    hist = solve_punch(case.with_(load=[LoadStep(0.01), LoadStep(0.005),
                                        LoadStep(PRESS, control=D)]), **MESH)
    plain = solve_punch(case.with_(load=Load(D, PRESS)), **MESH)
    assert hist.steps[1].platen_force[1] == pytest.approx(-0.005 * case.geometry.half_width,
                                                          rel=100 * RTOL)
    np.testing.assert_allclose(hist.steps[-1].platen_force, plain.steps[0].platen_force,
                               rtol=100 * RTOL, atol=100 * RTOL * abs(plain.reaction))
    np.testing.assert_allclose(hist.steps[-1].t_n, plain.steps[0].t_n, rtol=0.0,
                               atol=100 * RTOL * np.abs(plain.steps[0].t_n).max())


def test_steps_are_written_to_json(tmp_path):
    res = solve_punch(history((PRESS, 0.0), (PRESS, 2 * PRESS)), **MESH)
    path = tmp_path / "history.json"
    res.to_json(path)
    data = json.loads(path.read_text())
    assert len(data["steps"]) == 2
    last = data["steps"][-1]
    assert set(last["pair_states"]) == {"SLIP"}
    assert last["platen_force"] == list(res.steps[-1].platen_force)
    assert len(last["x"]) == len(last["t_n"]) == len(last["t_t"]) == len(last["pair_states"])
    # the load path as hybrid's: a zero start row, then one row per converged sub-step
    assert data["load_path"][0] == [0.0] * 4
    assert data["load_path"][-1] == [*last["platen_u"], *last["platen_force"]]
    assert data["path_step"] == [0] + res.stats["load_step"]
    assert data["path_step"][-1] == 1


# --- fretting of a cylinder on a nearly incompressible block (mixed formulation) -------------

#: Taylor-Hood (P2 displacements lock at nu = 0.4999), facets of w/16 along the punch face
#: (16 in the contact), grading ratio 2 away from it, 8 sub-steps per load step
FRETTING_MESH = {"degree": 2, "mixed": True, "level": 0, "h_min": 1 / 16, "h_near": 1 / 16,
                 "ratio": 2.0, "steps": 8}


@pytest.fixture(scope="module")
def fretting():
    """hybrid's Cattaneo-Mindlin case (studies.partial_slip: rigid cylinder R = 20 w on a
    nu = 0.4999 block, mu = 0.5, Hertz half-width a = w/2), by displacement in both channels
    (verification's tangential channel): the press and the u_x amplitude of hybrid's force-
    controlled P and Q* = 0.6 mu P (level 2), then -u_x, +u_x (the first full cycle) and
    -u_x again; both methods."""
    from studies import partial_slip as ps
    case, pav = ps.cylinder_case(2)
    forced = hybrid.solve_punch(case.with_(load=[LoadStep(pav), LoadStep(pav, 0.6 * ps.MU * pav)]))
    delta, amp = -forced.steps[0].platen_u[1], forced.steps[1].platen_u[0]
    hist = case.with_(load=[LoadStep(delta, 0.0, control=D)] + [
        LoadStep(delta, s * amp, control=D) for s in (1, -1, 1, -1)])
    return {"ps": ps, "case": case, "hybrid": hybrid.solve_punch(hist),
            "verification": solve_punch(hist, **FRETTING_MESH)}


def _loop(ps, res):
    """(energy of the first full cycle, P, Q*, E*) of a fretting result."""
    from hybrid.theory.partial_slip import contact_modulus
    P = -np.mean([s.platen_force[1] for s in res.steps[1:]])
    Q = max(abs(s.platen_force[0]) for s in res.steps[1:])
    return ps.loop_energies(res)[0], P, Q, contact_modulus(res.case.punch, res.case.block)


@pytest.mark.slow
def test_fretting_loop_energy_against_mindlin_deresiewicz_and_hybrid(fretting):
    # The area of the (u_x, F_x) loop, the energy dissipated per cycle, against the plane
    # Mindlin-Deresiewicz loop W = (2 mu^2 P^2 / (pi E*)) [2t - t^2 + 2(1-t) ln(1-t)],
    # t = Q*/(mu P) (hybrid.theory.fretting_energy, with each method's own P and Q*), and
    # against hybrid (level 2, 89 pairs): 2 % (the tolerance). Measured: verification
    # -0.66 % (the trapezoid rule over 8 sub-steps per branch underestimates the area),
    # hybrid +0.28 %, verification / hybrid -1.22 %.
    from hybrid.theory.partial_slip import fretting_energy
    ps = fretting["ps"]
    Wv, P, Q, e_star = _loop(ps, fretting["verification"])
    Wh, Ph, Qh, _ = _loop(ps, fretting["hybrid"])
    assert Q / (ps.MU * P) == pytest.approx(0.6, abs=0.01)      # the intended amplitude
    assert Wv == pytest.approx(fretting_energy(Q, P, ps.MU, e_star), rel=0.02)
    assert Wh == pytest.approx(fretting_energy(Qh, Ph, ps.MU, e_star), rel=0.02)
    assert Wv == pytest.approx(Wh, rel=0.02)
    # steady from the first full cycle on (Masing): the second unloading branch (+u_x to
    # -u_x) repeats the first, sub-step by sub-step, to 1e-3 Q* (measured 2.3e-5 Q*: the
    # normal channel is held by displacement and beta ~ 1e-4 couples it weakly)
    res = fretting["verification"]
    first, second = (res.load_path[res.path_step == k] for k in (2, 4))
    np.testing.assert_allclose(second, first, rtol=0.0, atol=1e-3 * Q)


@pytest.mark.slow
def test_cattaneo_mindlin_stick_zone_and_shear(fretting):
    # After the press and the first +u_x (Q = 0.6 mu P): the stick-zone half-width
    # c = a sqrt(1 - Q/(mu P)) (Johnson 1985, Eq. 7.28, plane case) lies within one facet
    # (w/16) of the facet centres that bracket verification's stick zone, and of hybrid's
    # bracket; the shear traction within 3 % of mu p0 for |x| < 0.9 a (facet means against
    # the closed form at the facet centres). Measured: c = 0.316 w in verification's bracket
    # [0.281, 0.344] w (hybrid's [0.289, 0.320] w, midpoints 0.008 w apart); shear error
    # 1.7 % of mu p0 (hybrid level 2: 4.7 %, at the stick edge; not asserted here).
    from hybrid.theory.partial_slip import cattaneo_tractions, hertz_contact
    ps = fretting["ps"]
    facet = 1 / 16
    out = {}
    for name in ("verification", "hybrid"):
        res = fretting[name]
        _, P, _, e_star = _loop(ps, res)
        st = res.steps[1]
        Q = st.platen_force[0]
        a = hertz_contact(P, ps.RADIUS, e_star)[0]
        c = a * np.sqrt(1.0 - Q / (ps.MU * P))
        lo, hi = ps.stick_bracket(st)
        out[name] = (lo, hi)
        p_ref, q_ref = cattaneo_tractions(st.x, P, Q, ps.MU, a)
        inside = np.abs(st.x) < 0.9 * a
        if name == "verification":
            assert lo - facet <= c <= hi + facet, (lo, c, hi)
            err = np.abs(st.t_t - q_ref)[inside].max() / (ps.MU * p_ref.max())
            assert err <= 0.03, err
    (vlo, vhi), (hlo, hhi) = out["verification"], out["hybrid"]
    assert abs(0.5 * (vlo + vhi) - 0.5 * (hlo + hhi)) <= facet


# --- force control of both platen channels (the 2 x 2 bordered correction) -------------------

#: press by force to 0.01 (average pressure), then the average shear +-0.5 mu p (partial slip,
#: below gross sliding at mu p) and back to zero: hybrid's force-controlled fretting half-cycle
FORCE_FRETTING = (LoadStep(0.01), LoadStep(0.01, 0.5 * T2_07.mu * 0.01),
                  LoadStep(0.01, -0.5 * T2_07.mu * 0.01), LoadStep(0.01, 0.0))


def test_force_controlled_fretting_is_the_displacement_history_it_reaches():
    # Each step of the flat punch is one sub-step from the last converged state (the slip
    # increment from it), so the force run's step k and a displacement run to the platen
    # displacements the force run reached solve the same discrete problem: the same tractions
    # and stick/slip states to the solver tolerance (both stop at a residual of at most rtol
    # times the step's out-of-balance force, ~|F|; tractions ~F / w: held to rtol of the peak
    # traction, measured 2e-13 of it).
    force = solve_punch(T2_07.with_(load=FORCE_FRETTING), **MESH)
    assert force.options["model"] == "full"          # chosen for the tangential load
    width = 2.0 * T2_07.geometry.half_width            # the full model's punch face
    assert force.stats["step_cuts"] == 0 and len(force.stats["load_step"]) == len(FORCE_FRETTING)
    for st, target in zip(force.steps, FORCE_FRETTING):
        # the targets met to the Newton tolerance (rtol times the step's out-of-balance force)
        np.testing.assert_allclose(st.platen_force, (target.tangential * width,
                                                     -target.normal * width),
                                   rtol=0.0, atol=10 * RTOL * target.normal * width)
    # partial slip: the +Q step slips at the contact edges only; the reversal turns the shear
    assert PairState.STICK in force.steps[1].pair_states
    assert PairState.SLIP in force.steps[1].pair_states
    assert force.steps[1].platen_u[0] > 0 > force.steps[2].platen_u[0]
    disp = solve_punch(history(*[(-st.platen_u[1], st.platen_u[0]) for st in force.steps]), **MESH)
    peak = max(np.abs(st.t_n).max() for st in force.steps)
    for k, (a, b) in enumerate(zip(force.steps, disp.steps)):
        np.testing.assert_allclose(b.t_n, a.t_n, rtol=0.0, atol=RTOL * peak, err_msg=k)
        np.testing.assert_allclose(b.t_t, a.t_t, rtol=0.0, atol=RTOL * peak, err_msg=k)
        assert b.pair_states == a.pair_states, k
        np.testing.assert_allclose(b.platen_force, a.platen_force, rtol=0.0,
                                   atol=RTOL * 0.01 * width, err_msg=k)


def test_a_tied_punch_under_force_control_of_both_channels_takes_one_newton_step():
    # Bonded (mu = inf, the tied law): the residual is linear in u and both platen
    # displacements, so the exact bordered Newton correction (the 2 x 2 Schur system of the
    # two unit liftings, cross terms included) meets both force targets in one iteration per
    # step; the targets are then met to round-off (the load scale times 1e-12). The off-axis
    # block couples the channels (a tangential platen motion changes F_y), so the cross
    # terms matter (on the isotropic block they vanish by symmetry).
    steps = (LoadStep(0.01), LoadStep(0.01, 0.004), LoadStep(0.005, -0.002))
    res = solve_punch(T2_07.with_(mu=float("inf"), block=OFF_AXIS_BLOCK, load=steps), **MESH)
    assert res.stats["newton_iterations"] == [1, 1, 1]
    width = 2.0 * T2_07.geometry.half_width
    for st, target in zip(res.steps, steps):
        np.testing.assert_allclose(st.platen_force, (target.tangential * width,
                                                     -target.normal * width),
                                   rtol=0.0, atol=1e-12 * 0.01 * width)


@pytest.mark.slow
def test_cattaneo_mindlin_under_force_control_of_both_channels():
    # hybrid's Cattaneo-Mindlin case (see ``fretting``) as hybrid runs it: P and then
    # Q = 0.6 mu P by force (both platen channels force controlled). The forces are met to
    # the Newton tolerance (rtol times the step's out-of-balance force ~ the load: 10 rtol of
    # it); the stick zone c = a sqrt(1 - Q/(mu P)) lies within one facet of verification's
    # bracket and the shear within 3 % of mu p0 for |x| < 0.9 a, the tolerances of the
    # displacement-controlled test (test_cattaneo_mindlin_stick_zone_and_shear).
    from hybrid.theory.partial_slip import cattaneo_tractions, contact_modulus, hertz_contact
    from studies import partial_slip as ps
    case, pav = ps.cylinder_case(2)
    steps = [LoadStep(pav), LoadStep(pav, 0.6 * ps.MU * pav)]
    res = solve_punch(case.with_(load=steps), **{**FRETTING_MESH, "steps": 4})
    width = 2.0 * case.geometry.half_width                   # the full model's punch face
    st = res.steps[1]
    Q, P = st.platen_force[0], -st.platen_force[1]
    assert (Q, P) == pytest.approx((0.6 * ps.MU * pav * width, pav * width),
                                   abs=10 * RTOL * pav * width)
    e_star = contact_modulus(case.punch, case.block)
    a = hertz_contact(P, ps.RADIUS, e_star)[0]
    c = a * np.sqrt(1.0 - Q / (ps.MU * P))
    lo, hi = ps.stick_bracket(st)
    facet = 1 / 16
    assert lo - facet <= c <= hi + facet, (lo, c, hi)
    p_ref, q_ref = cattaneo_tractions(st.x, P, Q, ps.MU, a)
    inside = np.abs(st.x) < 0.9 * a
    err = np.abs(st.t_t - q_ref)[inside].max() / (ps.MU * p_ref.max())
    assert err <= 0.03, err
