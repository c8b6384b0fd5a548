"""The pairs a load path cannot close left out of the contact solve
(:attr:`hybrid.problem.ContactProblem.may_close`, the scenes' prior
:func:`hybrid.discretize.may_close`): the same solution as with all pairs, and a wrong prior
caught and widened."""
import math
from dataclasses import replace

import numpy as np
import pytest

from hybrid import Load, LoadStep, Material, PinCase, TwoPinCase
from hybrid.contact import PathStep
from hybrid.core import solve_problem
from hybrid.problem import ContactProblem
from hybrid.discretize import MAY_CLOSE_CONE, may_close
from hybrid.scenes.pin import pin_problem
from hybrid.scenes.two_pin import two_pin_problem
from roundoff import roundoff_bound

PLATE = Material.isotropic(10.0, 0.3, "stress")


def case(**kw):
    return PinCase(plate=PLATE, clearance=kw.pop("clearance", 0.01),
                   mesh={"level": kw.pop("level", 1)}, **kw)


PRIOR = "prior"


def solve(c: PinCase, mask=PRIOR):
    """The core's solution of ``c`` with the pin's prior (``mask=PRIOR``), all pairs (None)
    or the given mask."""
    problem, path, _ = (pin_problem if isinstance(c, PinCase) else two_pin_problem)(c)
    if mask is not PRIOR:
        problem = replace(problem, may_close=mask)
    return problem, solve_problem(problem, path, c.solver)


CASES = {
    "clearance-force": case(mu=0.2),
    "neat-fit": case(mu=0.2, clearance=0.0),
    "frictionless": case(mu=0.0),
    "displacement": case(mu=0.2, load=[LoadStep(0.004, control="displacement")]),
    "unload": case(mu=0.3, load=[LoadStep(0.03), LoadStep(0.01)]),
    "full-transverse": case(mu=0.3, model="full", load=[LoadStep(0.03), LoadStep(0.03, 0.005)]),
    "two-pin": TwoPinCase(plate=PLATE, mesh={"level": 1}, clearance=(0.0, 0.01),
                          load=Load("force", 0.03)),
}


@pytest.mark.parametrize("name", list(CASES), ids=list(CASES))
def test_prior_gives_the_solution_of_all_pairs(name):
    c = CASES[name]
    problem, ps = solve(c)
    _, full = solve(c, None)
    m = problem.interface.m
    assert ps.stats["solved_pairs"] < m and "may_close_widened" not in ps.stats
    assert full.stats["solved_pairs"] == m
    sol, ref = ps.solution, full.solution
    assert [r[5] for r in sol.path] == [r[5] for r in ref.path]        # the same events
    assert [e.states.tolist() for e in sol.steps] == [e.states.tolist() for e in ref.steps]
    # Two routes to one solution: the contact condition of the full system times eps
    # (roundoff_bound) of the peak traction / displacement / weighted gap; measured <= 7e-12
    # of the peak against a bound of 1e-9..1e-8 on these meshes.
    cond = full.stats["contact_condition"]
    for got, want in [(sol.t, ref.t), (ps.u, full.u), (sol.d, ref.d),
                      *[(a.d, b.d) for a, b in zip(sol.steps, ref.steps)],
                      *[(a, b) for a, b in zip(sol.path_t, ref.path_t)]]:
        scale = np.abs(want).max()
        assert np.abs(got - want).max() <= roundoff_bound(cond, scale)
    assert np.isfinite(sol.d).all()


def test_pin_prior_is_a_cone_round_the_pin_directions():
    problem, _, lay = pin_problem(case(level=0, model="full"))
    theta = lay.pm.theta            # the pairs' normals point to the hole's centre
    away = lambda phi: np.abs(np.angle(np.exp(1j * (theta - phi))))
    bearing = may_close(problem, [[_step((0.03, 0.0))]])
    assert bearing.tolist() == (away(0.0) <= MAY_CLOSE_CONE).tolist()
    assert 0.3 < (~bearing).mean() < 0.4            # 140 of 360 deg left out
    # a transverse step adds its own cone, here round atan(1/3) = 18.4 deg
    both = may_close(problem, [[_step((0.03, 0.0)), _step((0.03, 0.01))]])
    assert both.tolist() == ((away(0.0) <= MAY_CLOSE_CONE)
                             | (away(math.atan2(0.01, 0.03)) <= MAY_CLOSE_CONE)).tolist()
    assert 0 < (~both).sum() < (~bearing).sum()
    # a bypass deforms the hole all round; a path that never moves the pin closes anything;
    # nonzero targets of two controls (a force and a displacement) give no direction
    assert may_close(problem, [[_step((0.0, 0.0), (1.0,))]]) is None
    assert may_close(problem, [[_step((0.0, 0.0))]]) is None
    assert may_close(problem, [[PathStep((True, False), (0.03, 0.01))]]) is None


def _step(target, loads=()):
    return PathStep((True,) * len(target), target, loads)


def test_interference_and_bypass_solve_all_pairs():
    _, ps = solve(case(mu=0.2, clearance=-0.005))
    assert ps.stats["solved_pairs"] == ps.problem.interface.m
    _, ps = solve(case(mu=0.2, bypass=0.01))
    assert ps.stats["solved_pairs"] == ps.problem.interface.m


WRONG = {
    # The contact arc is 0 .. ~55 deg. Only the first 30 deg solved: the solved pair next to
    # the unsolved ones closes.
    "border-closes": (lambda deg: deg <= 30.0, "force", "next to the pairs outside may_close closed"),
    # Only 100 .. 180 deg solved, the pin pushed in by displacement: the arc lies among the
    # unsolved pairs, whose gaps go negative.
    "outside-closes": (lambda deg: deg >= 100.0, "displacement", "pair 0 outside may_close closed"),
    # The same under force control: no solved pair can carry the load.
    "load-not-carried": (lambda deg: deg >= 100.0, "force", "may_close pairs failed: the load "
                         "cannot reach the target"),
}


@pytest.mark.parametrize("wrong", list(WRONG), ids=list(WRONG))
def test_a_wrong_prior_is_widened_to_all_pairs(wrong):
    pick, control, reason = WRONG[wrong]
    c = case(mu=0.2, load=[LoadStep(0.004 if control == "displacement" else 0.03,
                                    control=control)])
    problem, _, lay = pin_problem(c)
    _, ps = solve(c, pick(np.degrees(lay.pm.theta)))
    _, full = solve(c, None)
    assert reason in ps.stats["may_close_widened"]
    assert ps.stats["solved_pairs"] == problem.interface.m
    np.testing.assert_array_equal(ps.u, full.u)          # the same full solve, repeated


@pytest.mark.parametrize("mask", [np.ones(3, bool), "all", np.ones(49, int)],
                         ids=["short", "string", "integers"])
def test_bad_mask_is_refused(mask):
    problem, _, _ = pin_problem(case(level=0))
    assert problem.interface.m == 49
    with pytest.raises(ValueError, match="may_close must be a boolean mask over the 49 contact"):
        replace(problem, may_close=mask)


def test_no_pair_may_close_is_refused():
    problem, _, _ = pin_problem(case(level=0))
    with pytest.raises(ValueError, match="at least one True"):
        replace(problem, may_close=np.zeros(problem.interface.m, bool))
    assert isinstance(problem, ContactProblem)
