"""Load steps repeated from an earlier one (:func:`hybrid.contact.follow_path`): a steady
fretting cycle is copied, not recomputed, and gives what computing it gives; a step that
starts near, not at, an earlier start is computed."""
import numpy as np
import pytest

import hybrid
from hybrid import LoadStep
from roundoff import roundoff_bound

T2_07 = hybrid.paper_case("T2-07")          # isotropic block, steel punch, mu = 0.2
P1 = 0.01
Q1 = 0.5 * T2_07.mu * P1


def distinct(steps):
    """The same history with the k-th tangential target moved by k ulps-sized parts (4 eps
    each): no two steps alike, so none is replayed."""
    eps = np.finfo(float).eps
    return [LoadStep(s.normal, s.tangential * (1.0 + 4 * eps * k)) for k, s in enumerate(steps)]


def solve(steps):
    return hybrid.solve_punch(T2_07.with_(load=steps))


def assert_same(res, ref):
    # two routes to one path (copied vs recomputed cycles): the contact condition times eps
    # of the peak traction (roundoff_bound); measured <= 4e-12 of the peak here
    peak = max(np.abs(np.r_[st.t_n, st.t_t]).max() for st in ref.steps)
    bound = roundoff_bound(ref.stats["contact_condition"], peak)
    for a, b in zip(res.steps, ref.steps):
        assert a.pair_states == b.pair_states
        assert np.abs(a.t_n - b.t_n).max() <= bound and np.abs(a.t_t - b.t_t).max() <= bound
    assert len(res.load_path) == len(ref.load_path)
    scale = np.abs(ref.load_path).max(axis=0)
    assert (np.abs(res.load_path - ref.load_path) <= roundoff_bound(
        ref.stats["contact_condition"], scale)).all()


@pytest.mark.parametrize("cycles", [1, 4], ids=["1-cycle", "4-cycles"])
def test_steady_fretting_cycles_are_replayed(cycles):
    steps = [LoadStep(P1), LoadStep(P1, Q1)] + [LoadStep(P1, s * Q1) for _ in range(cycles)
                                                for s in (-1.0, 1.0)]
    res, ref = solve(steps), solve(distinct(steps))
    assert ref.stats["replayed_steps"] == 0
    # +Q reached from -Q ends in a pattern one pair away from the first +Q's, so the loop
    # closes one step later: from the second -Q on every step repeats its predecessor but one
    assert res.stats["replayed_steps"] == max(0, 2 * cycles - 3)
    assert_same(res, ref)


def test_a_step_from_a_nearby_start_is_computed():
    # The last -Q starts where the -Q of step 5 started but for +Q (1 + 1e-6) instead of +Q
    # before it: the same pattern (no event between the two +Q targets), tractions 1e-6 of
    # the peak apart; it must be computed, not copied.
    steps = [LoadStep(P1), LoadStep(P1, Q1), LoadStep(P1, -Q1), LoadStep(P1, Q1),
             LoadStep(P1, -Q1), LoadStep(P1, Q1 * (1 + 1e-6)), LoadStep(P1, -Q1)]
    res, ref = solve(steps), solve(distinct(steps))
    assert res.steps[3].pair_states == res.steps[5].pair_states
    assert res.stats["replayed_steps"] == 0
    assert_same(res, ref)
