"""The two-pin row (hybrid/scenes/two_pin.py) and what it rests on: several contact interfaces
with their own friction (hybrid.problem.Friction, PairSet), named load channels, the spring
model of the load share (hybrid/theory/joint.py) checked against its own numerical solution,
and the solver's equilibrium, a loose pin, the share at equal clearances and as the
clearance difference grows against the spring model from the single-pin scene."""
import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

import hybrid
from hybrid import (Friction, FrictionLaw, Load, Material, PairState, PinCase, TwoPinCase,
                    solve_two_pin)
from hybrid.contact import CondensedContact, PathStep, follow_path
from hybrid.problem import ContactInterface, PairSet
from hybrid.stability import diagnose
from hybrid.theory.joint import rigid_link_loads

PLATE = Material.isotropic(10.0, 0.3, "stress")
#: Mean bearing stress P / (4 R) of the force-controlled checks (strain ~ 1e-2 at the hole).
BEARING = 0.03
#: One factorization, contact condition <= 1e6 (stats): the nodal forces of a solve agree with
#: its multipliers to ~1e-13 relative (measured 2e-14 ... 3e-13); 1e-9 as elsewhere.
LINEAR = 1e-9


def row(level=1, **kw):
    return TwoPinCase(plate=PLATE, mesh={"level": level}, **kw)


@pytest.fixture(scope="module")
def neat():
    return solve_two_pin(row(load=Load("force", BEARING)))


@pytest.fixture(scope="module")
def single():
    """The single-pin scene on the same plate, hole 1's geometry, at the link's load: the
    bearing compliance C_b (pin displacement per load less the strip's C11 L / W) and the
    drag C_f (the free edge's mean displacement per load less the strip's), neat fit,
    frictionless (linear: load independent)."""
    res = hybrid.solve_pin(PinCase(plate=PLATE, mesh={"level": 1},
                                   load=Load("force", 2 * BEARING)))
    P = 2 * res.case.radius * res.bearing_stress
    strip = PLATE.compliance[0, 0] * res.case.length / res.case.width
    free = res.pin_mesh.free_edge
    return {"C_b": res.steps[-1].pin_u[0] / P - strip,
            "C_f": res.u[2 * free].mean() / P - strip,
            "C_s": PLATE.compliance[0, 0] * 6.0 / 8.0}


# --- the problem-level pieces ------------------------------------------------------------


@pytest.mark.parametrize("mu, law, coefficient", [
    (0.0, FrictionLaw.FRICTIONLESS, 0.0), (0.3, FrictionLaw.COULOMB, 0.3),
    (math.inf, FrictionLaw.TIED, math.inf)], ids=["frictionless", "coulomb", "tied"])
def test_friction_of_a_coefficient(mu, law, coefficient):
    f = Friction.of(mu)
    assert f.law is law and f.coefficient == coefficient


@pytest.mark.parametrize("kw, message", [
    ({"law": FrictionLaw.COULOMB, "mu": 0.0}, "Coulomb friction coefficient mu must be > 0"),
    ({"law": FrictionLaw.COULOMB, "mu": math.inf}, "must be a finite number"),
    ({"law": FrictionLaw.TIED, "mu": 0.2}, "a tied interface takes no mu"),
    ({"law": "sticky"}, "'sticky' is not a valid FrictionLaw")], ids=["zero", "inf", "tied-mu", "law"])
def test_bad_friction_is_refused(kw, message):
    with pytest.raises(ValueError, match=message):
        Friction(**kw)


def test_interface_friction_given_once():
    base = dict(pairs=[[0, 1]], normal=[[0.0, 1.0]], tangent=[[1.0, 0.0]], s=[0.0], gap=[0.0])
    assert ContactInterface(**base, friction=Friction(FrictionLaw.TIED)).mu == math.inf
    assert ContactInterface(**base, mu=0.2).friction == Friction(FrictionLaw.COULOMB, 0.2)
    with pytest.raises(ValueError, match="as a Friction or as mu"):
        ContactInterface(**base, mu=0.2, friction=Friction(FrictionLaw.TIED))


def test_pair_set_concatenates():
    a = ContactInterface(pairs=[[0, 1], [2, 3]], normal=[[0, 1.0]] * 2, tangent=[[1.0, 0]] * 2,
                         s=[0.0, 2.0], gap=[0.0, 0.1], mu=0.2, name="a")
    b = ContactInterface(pairs=[[4, 5], [6, 7], [8, 9]], normal=[[0, 1.0]] * 3,
                         tangent=[[1.0, 0]] * 3, s=[0.0, 1.0, 3.0], gap=[0.0] * 3,
                         friction=Friction(FrictionLaw.TIED), name="b")
    ps = PairSet((a, b))
    assert ps.m == 5 and ps.slices == (slice(0, 2), slice(2, 5))
    np.testing.assert_array_equal(ps.mu, [0.2, 0.2, math.inf, math.inf, math.inf])
    M = ps.line_matrix()
    # no segment joins the interfaces: block diagonal, each block its own line matrix
    np.testing.assert_array_equal(M[:2, :2], a.line_matrix())
    np.testing.assert_array_equal(M[2:, 2:], b.line_matrix())
    assert not M[:2, 2:].any() and not M[2:, :2].any()


def test_uniform_per_pair_friction_is_the_scalar():
    # The same condensed system with mu as one number and as one per pair: the same
    # arithmetic pair by pair, so the same path bit for bit.
    rng = np.random.default_rng(3)
    m = 6
    S = rng.normal(size=(2 * m, 2 * m))
    A = S @ S.T + 2 * m * np.eye(2 * m)
    c = np.r_[rng.uniform(0, 0.2, m), np.zeros(m)]
    e = np.r_[-np.ones(m), rng.normal(scale=0.5, size=m)]
    steps = [PathStep((False,), (1.0,)), PathStep((False,), (0.3,))]
    sols = [follow_path(CondensedContact(A=A, c=c, e=e, k=1.0, mu=mu, frozen=np.zeros(m, bool)),
                        steps) for mu in (0.3, np.full(m, 0.3))]
    for key in ("t", "d", "states", "u", "F"):
        np.testing.assert_array_equal(getattr(sols[0], key), getattr(sols[1], key))


def test_channels_by_name(neat):
    ch = neat.channels["link_x"]
    assert set(neat.channels) == {"link_x"}
    np.testing.assert_array_equal(neat.load_path, np.column_stack([ch.u_path, ch.F_path]))
    assert ch.u > 0 and ch.F == pytest.approx(4 * BEARING, rel=1e-12)   # whole joint


# --- the spring model --------------------------------------------------------------------


@pytest.mark.parametrize("C, a, P", [((2.0, 3.0), (0.0, 0.0), 1.0), ((2.0, 3.0), (0.0, 0.5), 1.0),
                                     ((2.0, 3.0), (0.0, 5.0), 1.0), ((1.0, 2.0, 0.5), (0.3, 0.0, 1.0), 2.0)],
                         ids=["equal", "engaged", "disengaged", "three"])
def test_spring_model_against_its_root(C, a, P):
    # rigid_link_loads solves sum max(u - a_k, 0) / C_k = P piecewise; a root finder on the
    # same equation is the independent solution (tolerance: brentq's xtol 1e-14 on u ~ 1).
    C, a = np.array(C), np.array(a)
    u = brentq(lambda u: (np.maximum(u - a, 0) / C).sum() - P, 0.0, 100.0, xtol=1e-14)
    np.testing.assert_allclose(rigid_link_loads(C, a, P), np.maximum(u - a, 0) / C, rtol=0,
                               atol=1e-12)


def test_strip_compliance_of_the_single_pin():
    # The spring model's plate strip over the pitch, C11 p / W: the single-pin scene's pin
    # displacement per load grows by exactly that when the reacted edge moves p further away
    # (rollers: a uniform sigma_xx = P / W there, which the elements represent exactly).
    # Measured 4.2e-8 relative: the hole's disturbance decaying toward the reacted edge.
    u = [hybrid.solve_pin(PinCase(plate=PLATE, mesh={"level": 1}, length=L,
                                  load=Load("force", 0.03))).steps[-1].pin_u[0] / 0.06
         for L in (12.0, 18.0)]
    np.testing.assert_allclose(u[1] - u[0], PLATE.compliance[0, 0] * 6.0 / 8.0, rtol=1e-6)


# --- the scene -----------------------------------------------------------------------------


@pytest.mark.parametrize("kw, message", [
    ({"clearance": (0.0,)}, r"clearance needs one value per hole \(2\)"),
    ({"clearance": (0.0, -0.01)}, "clearance of hole 2 must be >= 0"),
    ({"clearance": (0.0, 0.3)}, "exceeds 0.25 R"),
    ({"mu": (0.1, -1.0)}, "friction coefficient mu of hole 2 must be >= 0"),
    ({"pitch": 2.0}, "pitch 2.0 must be at least 2.5 R"),
    ({"width": 6.1}, r"width / 2 = 3.05 must equal pitch / 2 = 3.0 or exceed it"),
    ({"load": [hybrid.LoadStep(0.03, 0.01)]}, "only a load along the row's axis"),
], ids=["one-clearance", "negative", "large", "mu", "pitch", "width", "transverse"])
def test_bad_input_is_refused(kw, message):
    with pytest.raises(ValueError, match=message):
        solve_two_pin(row(level=0, **kw))


def _reactions(res):
    """The nodal forces K u (N, 2) of the solved structure (the element forces, independent
    of the contact multipliers)."""
    K = hybrid.assemble_stiffness(res.problem.mesh, res.problem.materials, res.problem.element)
    return (K @ res.u).reshape(-1, 2)


@pytest.mark.parametrize("kw", [
    {}, {"mu": (0.2, math.inf), "clearance": (0.0, 0.003)}, {"mu": (0.1, 0.4)},
    {"mu": (0.2, 0.0), "model": "full", "clearance": (0.002, 0.0)}],
    ids=["neat", "coulomb-tied", "two-coulomb", "full-model"])
def test_equilibrium_of_each_pin_and_the_plate(kw):
    res = solve_two_pin(row(load=Load("force", BEARING), **kw))
    whole = 1.0 if res.case.full_model else 2.0
    f = _reactions(res)
    # each pin: the link's force on its core (the element forces there) is its contact force
    link = [whole * f[c, 0].sum() for c in _cores(res)]
    np.testing.assert_allclose(link, res.pin_loads, rtol=LINEAR, atol=LINEAR * 4 * BEARING)
    np.testing.assert_allclose(sum(res.pin_loads), res.channels["link_x"].F, rtol=LINEAR)
    # the plate: the reacted edge carries the link's load back
    edge = res.problem.supports[0].nodes
    np.testing.assert_allclose(-whole * f[edge, 0].sum(), res.channels["link_x"].F, rtol=LINEAR)
    # and every pair keeps its own friction law (the KKT conditions pair by pair)
    assert diagnose(res).sound()


def _cores(res):
    """Each pin's core nodes: the link's nodes, split by the pin they belong to."""
    nodes = res.problem.drivers[0].nodes
    x = res.problem.mesh.nodes[nodes, 0]
    return nodes[x < 0.5 * res.case.pitch], nodes[x > 0.5 * res.case.pitch]


@pytest.mark.parametrize("clearance, loose", [((0.0, 0.01), 1), ((0.01, 0.0), 0)],
                         ids=["pin-2-loose", "pin-1-loose"])
def test_loose_pin_carries_nothing(clearance, loose):
    # the link moves 0.004 R: less than the loose pin's take-up of 0.01 R, so its pairs
    # never close and its load is exactly zero (no arithmetic touches an open pair's traction)
    res = solve_two_pin(row(clearance=clearance, load=Load("displacement", 0.004)))
    assert res.pin_loads[loose] == 0.0 and res.load_share[loose] == 0.0
    assert res.load_share[1 - loose] == 1.0
    hole = res.holes[loose]
    assert all(p is PairState.OPEN for p in hole.pair_states)
    assert not hole.sigma_rr.any() and not hole.tau_rt.any()
    assert all(math.isnan(v) for v in hole.contact_arc)


def test_equal_clearances_share(neat, single):
    # Hole 1, nearer the reacted edge, carries more: the plate between the holes stretches
    # under hole 2's load only, in series with hole 2's bearing (C_s). Measured at level 1:
    # 0.6587 (level 2: 0.6583). The two-spring model (C_1 = C_b, C_2 = C_b + C_s) gives
    # 0.613: it lets the plate ahead of hole 1 stay behind with the strip, where pin 1 drags
    # it forward; with that drag (C_1 = C_b - C_f, C_f the single pin's free-edge
    # displacement per load) 0.679. The solver lies between the two.
    P = sum(neat.pin_loads)
    spring = rigid_link_loads((single["C_b"], single["C_b"] + single["C_s"]), (0, 0), P) / P
    drag = rigid_link_loads((single["C_b"] - single["C_f"], single["C_b"] + single["C_s"]),
                            (0, 0), P) / P
    assert neat.load_share[0] > 0.5 and sum(neat.load_share) == pytest.approx(1.0, abs=1e-15)
    assert spring[0] < neat.load_share[0] < drag[0]


@pytest.mark.parametrize("fraction", [0.2, 0.5, 1.1], ids=["0.2", "0.5", "1.1"])
def test_share_as_the_clearance_difference_grows(single, fraction):
    # Pin 2's clearance Delta in units of the drag model's take-up at which it stops loading,
    # Delta* = P (C_b - C_f). Against the drag model within 0.03 of the share: its neglects
    # (the holes' interaction beyond the drag, pin 2's clearance shortening its contact arc,
    # which the neat-fit C_b does not see) measured 0.003 (0.2 Delta*), 0.019 (0.5), and 0.022
    # at equal clearances, here and on the study's laminate at level 2; beyond Delta* both zero.
    P = 4 * BEARING
    C_1, C_2 = single["C_b"] - single["C_f"], single["C_b"] + single["C_s"]
    delta = fraction * P * C_1
    res = solve_two_pin(row(clearance=(0.0, delta), load=Load("force", BEARING)))
    model = rigid_link_loads((C_1, C_2), (0.0, delta), P) / P
    np.testing.assert_allclose(res.load_share, model, rtol=0, atol=0.03)
    if fraction > 1:
        assert res.pin_loads[1] == 0.0


def test_command_line_reads_the_example(tmp_path, capsys):
    # python -m hybrid example --scene two_pin, then two-pin --file on it: the case file's
    # case, solved and written with the result's keys
    from hybrid.cli import main
    assert main(["example", "--scene", "two_pin"]) == 0
    path = tmp_path / "two_pin.toml"
    path.write_text(capsys.readouterr().out)
    assert main(["two-pin", "--file", str(path), "--level", "0", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "hole 1: share" in out and "hole 2: share" in out
    data = json.loads((tmp_path / "T1-08_plate_two_pins.json").read_text())
    assert data["case"]["clearance"] == [0.0, 0.002] and data["case"]["mesh"]["level"] == 0
    assert data["load_share"][0] > data["load_share"][1] > 0
    assert set(data["channels"]) == {"link_x"} and len(data["holes"]) == 2


def test_study_sweep_runs(tmp_path):
    # studies/two_pin.py on the coarsest mesh, two clearance differences: both models and the
    # solver in every row, written as PNG and CSV
    from studies.two_pin import base_case, plot, sweep
    rows, C = sweep(base_case(level=0), deltas=(0.0, 1.2))
    assert rows[0]["share_1"] + rows[0]["share_2"] == pytest.approx(1.0, abs=1e-15)
    assert rows[1]["share_2"] == 0.0 and rows[1]["share_2_drag"] == 0.0
    assert rows[0]["share_2_drag"] < rows[0]["share_2_spring"]
    assert all(p.exists() for p in plot(rows, C, tmp_path))



@pytest.mark.parametrize("cls", [PinCase, TwoPinCase], ids=["pin", "two_pin"])
@pytest.mark.parametrize("change,words", [
    ({"radius": -1.0}, "radius must be > 0, got -1.0"),
    ({"core": 0.7}, "core must lie in"),
    ({"pin": Material.isotropic(30.0, 0.3, "strain")}, "same 2D idealisation"),
    ({"model": "half", "plate": hybrid.paper_material(1.5, 0.05, 0.3, False, angle=30.0)},
     "fiber angle of 30.0 deg"),
], ids=["radius", "core", "idealisation", "half-off-axis"])
def test_pinned_plates_share_their_case_checks(cls, change, words):
    # one set of checks (hybrid.case.PinnedPlate) for both pinned scenes, in one line each
    with pytest.raises(ValueError, match=words) as err:
        cls(**{"plate": PLATE, **change})
    assert "\n" not in str(err.value)
