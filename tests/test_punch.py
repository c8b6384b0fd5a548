"""End-to-end checks of the punch solver (hybrid.solve_punch)."""
import json

import numpy as np
import pytest

import hybrid
from hybrid.paper.cases import FIG7_POINT
from hybrid.theory import hertz_half_width, rigid_flat_punch_pressure
from hybrid.cli import load_case_file, main
from roundoff import roundoff_bound

EPS = np.finfo(float).eps

RIGID = hybrid.Material.isotropic(30000.0, 0.3)  # 1000x the block: the rigid-punch limit
# Linear problems solved with one LU factorization of a ~3000-dof SPD system: the results
# agree to ~1e-13 relative; 1e-9 leaves room for condition numbers up to ~1e6.
LINEAR = 1e-9


@pytest.mark.parametrize("case_id", ["T1-02", "T1-07", "T1-13"],
                         ids=["isotropic", "orthotropic-G0.7", "orthotropic-G0.065"])
def test_rigid_punch_limit(case_id):
    # The acceptance: within 2 % for x/w <= 0.8 on the default mesh (measured:
    # 0.3 %, 1.1 %, 0.7 %). The orthotropic half-plane has the same pressure shape.
    res = hybrid.solve_punch(hybrid.paper_case(case_id, punch=RIGID))
    x = res.surface.x
    away = x <= 0.8
    ref = rigid_flat_punch_pressure(x[away])
    np.testing.assert_allclose(res.surface.sigma_y[away], ref, rtol=0.02)
    np.testing.assert_allclose(res.tractions["t_n"][away], ref, rtol=0.02)


def test_block_size_independence():
    # Surface pressure of the shear-soft block: 64 w vs 128 w differ by < 0.3 % (measured
    # 0.1 %); a 16 w block is 3 % off, which is why the default is 64 w.
    base = hybrid.paper_case("T1-07", punch=RIGID)
    big = hybrid.solve_punch(base.with_(geometry={"block_width": 128.0, "block_depth": 128.0}))
    ref = hybrid.solve_punch(base)
    away = ref.surface.x <= 0.9
    np.testing.assert_allclose(ref.surface.sigma_y[away], big.surface.sigma_y[away], rtol=3e-3)


@pytest.mark.parametrize("case_id", ["T1-07", "T2-07", "T2-15"])
def test_load_level_independence(case_id):
    # Flat punch from the unloaded state: the problem is positively homogeneous in the
    # platen displacement, so 10x the displacement gives the same normalized result.
    case = hybrid.paper_case(case_id)
    a = hybrid.solve_punch(case)
    b = hybrid.solve_punch(case.with_(load={"value": 10 * case.load.value}))
    assert a.pair_states == b.pair_states
    for name in ("sigma_y", "sigma_x", "tau_xy"):
        np.testing.assert_allclose(getattr(b.surface, name), getattr(a.surface, name),
                                   rtol=LINEAR, atol=LINEAR)
    np.testing.assert_allclose(b.P, 10 * a.P, rtol=LINEAR)


def layer_resultants(res) -> list[tuple[set, float]]:
    """Per horizontal layer of block cells: (the cells' node counts, integral of sigma_y
    along the layer's mid-depth across the whole block, by 2-point Gauss in every cell)."""
    pm, mesh = res.punch_mesh, res.punch_mesh.mesh
    g = 0.5 / np.sqrt(3.0)
    cells = []
    for n, (ids, conn) in mesh.blocks.items():
        xy = mesh.nodes[conn[pm.body[ids] == 1]]
        cells.append(np.column_stack([xy[..., 0].min(1), xy[..., 0].max(1), xy[..., 1].min(1),
                                      xy[..., 1].max(1), np.full(len(xy), n)]))
    c = np.concatenate(cells)
    out = []
    for lo, hi in np.unique(c[:, 2:4], axis=0):
        row = c[(c[:, 2] == lo) & (c[:, 3] == hi)]
        xm, h = 0.5 * (row[:, 0] + row[:, 1]), row[:, 1] - row[:, 0]
        pts = np.r_[xm - g * h, xm + g * h]
        s = res.stress_at(np.column_stack([pts, np.full(len(pts), 0.5 * (lo + hi))]))[:, 1]
        out.append((set(row[:, 4].astype(int)), 0.5 * float(np.r_[h, h] @ s)))
    return out


@pytest.mark.parametrize("case_id", ["T1-02", "T2-07", "T2-12", "T1-13"])
def test_block_stresses_carry_the_load(case_id):
    # Equilibrium of the stresses recovered at points, not of the contact tractions (whose
    # integral is the load by construction): across the mid-depth of every layer of block
    # cells (34 layers, from w/512 to 62 w deep) sigma_y integrates to -P, the platen
    # reaction. On a layer of rectangular ps4 cells the mid-depth resultant equals the sum of
    # the layer's nodal forces exactly and sigma_y is linear along the cut (2-point Gauss
    # exact): round-off of the contact system, roundoff_bound(contact condition) = 3.8e-10
    # ... 8.8e-9 relative here (measured <= 3.0e-12 on 1 and 2 BLAS threads). Layers holding ps5
    # transition cells are off by <= 2.3e-4 (T1-13; 3.2e-5 the others): their beta_6 (tau^xx
    # = beta_6 xi) is not self-equilibrated, so the mid-depth cut is not the nodal balance;
    # 1e-3. Fails if: the left half of a 5-node cell is located as its right half (stress_at),
    # or the displacements of deep cells are read 0.1 % off.
    res = hybrid.solve_punch(hybrid.paper_case(case_id))
    layers = layer_resultants(res)
    assert len(layers) == 34
    exact = roundoff_bound(res.stats["contact_condition"], 1.0)
    for kinds, force in layers:
        np.testing.assert_allclose(force, -res.P, rtol=exact if kinds == {4} else 1e-3)


@pytest.mark.parametrize("case_id", ["T1-02", "T2-07"])
def test_symmetry_line(case_id):
    # The half model holds x = 0 in x; the full model does not (only the punch's top node on
    # x = 0, against rigid sliding): there the symmetry of the answer must come out by
    # itself. u_x on x = 0 vanishes to round-off (measured <= 5.6e-13 of max |u_x|), the pair
    # on x = 0 carries no shear, the pressure is even and the shear odd in x (measured
    # <= 3.2e-13; a mirrored mesh, one factorization: 1e-9 as for the other linear
    # comparisons). T2-07 slides at the edges, T1-02 has no shear at all. Fails if: a pair
    # starting to slip from zero shear always slips along +x (contact.py).
    res = hybrid.solve_punch(hybrid.paper_case(case_id, geometry={"model": "full"}))
    nodes = res.punch_mesh.mesh.nodes
    on_axis = np.setdiff1d(np.flatnonzero(nodes[:, 0] == 0.0), res.punch_mesh.anchor)
    ux = res.u[0::2]
    assert len(on_axis) >= 20            # 53 nodes of both bodies on the default mesh
    assert np.abs(ux[on_axis]).max() <= LINEAR * np.abs(ux).max()
    x, tn, tt = res.tractions["x"], res.tractions["t_n"], res.tractions["t_t"]
    mid = int(np.flatnonzero(x == 0.0)[0])
    np.testing.assert_array_equal(x, -x[::-1])      # the mesh is mirrored: negation is exact
    assert abs(tt[mid]) <= LINEAR * np.abs(tt).max()
    np.testing.assert_allclose(tn, tn[::-1], rtol=LINEAR)
    np.testing.assert_allclose(tt, -tt[::-1], rtol=0, atol=LINEAR * np.abs(tt).max())


def test_tiny_friction_approaches_frictionless():
    # mu -> 0 through the stick/slip code path: tangential tractions <= mu |t_n|, so the
    # difference to the frictionless solution is O(mu) = 1e-9.
    case = hybrid.paper_case("T1-02")
    free = hybrid.solve_punch(case)
    tiny = hybrid.solve_punch(case.with_(mu=1e-9))
    np.testing.assert_allclose(tiny.surface.sigma_y, free.surface.sigma_y, rtol=1e-7, atol=1e-7)


@pytest.mark.parametrize("case_id", ["T1-06", "T2-07", "T2-14", "T2-17"])
def test_incremental_equals_active_set(case_id):
    # Both algorithms solve the same discrete problem; for a flat punch the path is
    # proportional, so one active-set step is exact.
    case = hybrid.paper_case(case_id)
    a = hybrid.solve_punch(case)
    b = hybrid.solve_punch(case.with_(solver={"algorithm": "active-set"}))
    assert a.pair_states == b.pair_states
    np.testing.assert_allclose(b.tractions["t_t"], a.tractions["t_t"], rtol=LINEAR, atol=LINEAR)
    np.testing.assert_allclose(b.surface.sigma_y, a.surface.sigma_y, rtol=LINEAR)


@pytest.mark.parametrize("algorithm", ["incremental", "active-set"])
def test_force_control_matches_displacement_control(algorithm):
    case = hybrid.paper_case("T2-09", solver={"algorithm": algorithm})
    by_disp = hybrid.solve_punch(case)
    by_force = hybrid.solve_punch(case.with_(load={"control": "force", "value": 0.02}))
    # the flat punch is linear in the load: the platen moves in proportion to it (sigma_AV =
    # -0.02 itself is what force control prescribes, not a result)
    np.testing.assert_allclose(by_force.s, by_disp.s * 0.02 / -by_disp.sigma_av, rtol=LINEAR)
    np.testing.assert_allclose(by_force.surface.tau_xy, by_disp.surface.tau_xy, rtol=LINEAR,
                               atol=LINEAR)


@pytest.mark.parametrize("load", [0.004, 0.016], ids=["P=0.004", "P=0.016"])
def test_cylinder_contact_width_brackets_hertz(load):
    # Hertz (plane strain, two elastic bodies): a = sqrt(4 F R / (pi E*)), F = 2 w p the
    # full-model load. The half-width must lie between the last closed and first open pair.
    R, w = 20.0, 1.0
    case = hybrid.paper_case("T1-02", profile={"kind": "cylinder", "radius": R},
                             mesh={"level": 2}, load={"control": "force", "value": load})
    res = hybrid.solve_punch(case)
    a = hertz_half_width(2 * w * load, R, case.punch, case.block)
    closed = np.array([s is not hybrid.PairState.OPEN for s in res.pair_states])
    x = res.surface.x
    assert x[closed].max() <= a <= x[~closed].min()
    assert res.stats["increments"] > 1  # contact grew event by event


def test_friction_lowers_transverse_stress():
    # The paper's Fig. 10 claim; measured sigma_x/sigma_AV at x = 0: 0.75 -> 0.31 (k = 1).
    free = hybrid.solve_punch(hybrid.paper_case("T1-02"))
    fric = hybrid.solve_punch(hybrid.paper_case("T2-02"))
    assert fric.surface.sigma_x[0] < 0.6 * free.surface.sigma_x[0]


def test_stick_slide_dominated_by_mu():
    # Table 2: every mu = 0.5 case slides over less of the contact than every mu = 0.2 case.
    frac = {cid: hybrid.solve_punch(hybrid.paper_case(cid)).slide_fraction
            for cid in hybrid.paper_case_ids() if cid.startswith("T2")}
    mu = {cid: hybrid.PAPER_ROWS[cid].mu for cid in frac}
    high = max(f for c, f in frac.items() if mu[c] == 0.5)
    low = min(f for c, f in frac.items() if mu[c] == 0.2)
    print("slide fractions:", {c: round(f, 4) for c, f in frac.items()})
    assert high < low


def test_stress_at_points_and_outside():
    res = hybrid.solve_punch(hybrid.paper_case("T2-15"))
    s = res.stress_at([FIG7_POINT, [0.5, -0.5]])
    assert s.shape == (2, 3) and np.isfinite(s).all()
    with pytest.raises(ValueError, match="outside"):
        res.stress_at([[100.0, -1.0]])


def test_point_location_is_independent_of_batching():
    # 300 scattered points in both bodies, located together (in chunks of neighbours) and
    # one at a time: the same cells, hence the same stresses up to the averaging order of
    # points on shared edges and the rounding of the per-batch recovery matrices (the 5x5
    # H^-1 G of each cell, recomputed for the cells a batch needs: batched matmuls of other
    # shapes round differently, a few ulp times cond(H) <= 1e2; measured 10 ulp of the
    # largest stress).
    res = hybrid.solve_punch(hybrid.paper_case("T2-09"))
    rng = np.random.default_rng(4)
    pts = np.column_stack([rng.uniform(0.0, 8.0, 300), rng.uniform(-8.0, 2.0, 300)])
    pts[pts[:, 1] > 0, 0] /= 8.0             # the punch covers 0 <= x <= w = 1
    pts[::7, 1] = 0.0                       # on the contact line: two bodies' cells meet
    pts[::11, 0] = 1.0                      # on the column line below the punch edge
    together = res.stress_at(pts)
    alone = np.concatenate([res.stress_at(p[None]) for p in pts])
    np.testing.assert_allclose(together, alone, rtol=0, atol=128 * EPS * abs(alone).max())


def test_json_and_vtu(tmp_path):
    res = hybrid.solve_punch(hybrid.paper_case("T2-09"))
    res.to_json(tmp_path / "r.json")
    data = json.loads((tmp_path / "r.json").read_text())
    assert data["pair_states"][-1] == "SLIP"
    assert hybrid.PunchCase.from_dict(data["case"]) == res.case
    res.write_vtu(tmp_path / "r.vtu")
    assert "UnstructuredGrid" in (tmp_path / "r.vtu").read_text()


def test_cli_and_case_file(tmp_path, capsys):
    assert main(["solve", "--case", "T2-09", "--level", "0", "--out", str(tmp_path)]) == 0
    assert (tmp_path / "T2-09.json").exists()
    assert main(["example"]) == 0
    text = capsys.readouterr().out.split("\n", 1)[1]
    (tmp_path / "c.toml").write_text(text)
    case = load_case_file(tmp_path / "c.toml")
    assert case.block.angle == 30.0 and case.mesh.level == 2 and case.mu == 0.3
    (tmp_path / "bad.toml").write_text('base = "T2-09"\n[mesh]\nlevle = 2\n')
    with pytest.raises(ValueError, match="levle"):
        load_case_file(tmp_path / "bad.toml")


@pytest.mark.parametrize("change, message", [
    ({"mu": -0.1}, "mu"),
    ({"geometry": {"block_width": 0.5}}, "block_width"),
    ({"mesh": {"level": -1}}, "level"),
    ({"profile": {"kind": "flat", "radius": 1.0}}, "radius"),
    ({"load": {"value": float("nan")}}, "load value"),
], ids=["mu", "block", "level", "profile", "load"])
def test_bad_case_input(change, message):
    with pytest.raises(ValueError, match=message):
        hybrid.paper_case("T2-09", **change)


def test_unknown_case_keys_rejected():
    d = hybrid.paper_case("T2-09").to_dict()
    d["frcition"] = 0.3
    with pytest.raises(ValueError, match="frcition"):
        hybrid.PunchCase.from_dict(d)
    with pytest.raises(ValueError, match="T3-01"):
        hybrid.paper_case("T3-01")


@pytest.mark.parametrize("cls, message", [
    (hybrid.PunchCase, r"^a punch case needs a \[block\] table"),
    (hybrid.PinCase, r"^a pin case needs a \[plate\] table"),
], ids=["punch", "pin"])
def test_missing_required_fields_are_named(cls, message):
    with pytest.raises(ValueError, match=message):
        cls.from_dict({})


def test_load_value_and_steps_together_are_refused():
    d = hybrid.paper_case("T2-09").to_dict()
    d["load"] = {"value": 0.01, "steps": [{"normal": 0.01}]}
    with pytest.raises(ValueError, match=r"either \[load\] fields .* or \[\[load.steps\]\] tables, "
                                         r"not both: got keys \['steps', 'value'\]"):
        hybrid.PunchCase.from_dict(d)


def test_paper_mesh_preset_size():
    # Level 0 is close to the paper's mesh (50 + 206 cells, 684 dofs).
    res = hybrid.solve_punch(hybrid.paper_case("T2-09", mesh={"level": 0}))
    assert 600 <= res.stats["dofs"] <= 900 and res.stats["transition_cells"] > 0


def test_punch_height_independence():
    # The default punch height 2 w is tall enough: 8 w changes the surface shear by < 0.1 %
    # (measured 0.01 %); 0.5 w changes it by ~20 %.
    case = hybrid.paper_case("T2-07")
    tall = hybrid.solve_punch(case.with_(geometry={"punch_height": 8.0}))
    ref = hybrid.solve_punch(case)
    np.testing.assert_allclose(ref.surface.tau_xy, tall.surface.tau_xy, rtol=1e-3, atol=1e-3)


def test_rounded_edge_grows_contact_and_removes_the_edge_peak():
    # A flat punch with rounded edges (r = 0.3 w, the arc starts at x = 0.7 w): contact grows
    # onto the arc as the load grows (measured: to 0.70 w at p = 0.1, 0.85 w at p = 2), and
    # under the heavy load the peak pressure is below the flat punch's edge value.
    case = hybrid.paper_case("T1-02", profile={"kind": "rounded", "radius": 0.3},
                             mesh={"level": 2})
    light = hybrid.solve_punch(case.with_(load={"control": "force", "value": 0.1}))
    heavy = hybrid.solve_punch(case.with_(load={"control": "force", "value": 2.0}))

    def width(res):
        closed = [s is not hybrid.PairState.OPEN for s in res.pair_states]
        return res.surface.x[closed].max()

    assert width(light) < 0.75 < 0.8 < width(heavy) < 1.0
    assert heavy.stats["increments"] > light.stats["increments"] > 1
    flat = hybrid.solve_punch(hybrid.paper_case("T1-02", mesh={"level": 2}))
    assert heavy.surface.sigma_y.max() < flat.surface.sigma_y.max()


def test_full_model_equals_half_model():
    # The mirrored full mesh of a symmetric case reproduces the half model: same cells, and
    # u_x = 0 on x = 0 follows from symmetry instead of being imposed (round-off agreement;
    # the x = 0 node is left out: there the half model averages one cell, the full two).
    case = hybrid.paper_case("T2-07")
    half = hybrid.solve_punch(case)
    full = hybrid.solve_punch(case.with_(geometry={"model": "full"}))
    m = len(half.surface.x)
    assert full.pair_states[m - 1:] == half.pair_states
    np.testing.assert_allclose(full.sigma_av, half.sigma_av, rtol=LINEAR)
    np.testing.assert_allclose(full.surface.sigma_y[m:], half.surface.sigma_y[1:], rtol=LINEAR)
    np.testing.assert_allclose(full.surface.tau_xy[m:], half.surface.tau_xy[1:], rtol=LINEAR,
                               atol=LINEAR)


def test_off_axis_mirror_image():
    # Fibers at +30 and -30 degrees are mirror images: sigma_y(x) = sigma_y(-x) and
    # tau_xy(x) = -tau_xy(-x) on the mirror-symmetric full mesh.
    plus = hybrid.solve_punch(hybrid.paper_case("T2-12", angle=30.0))
    minus = hybrid.solve_punch(hybrid.paper_case("T2-12", angle=-30.0))
    np.testing.assert_allclose(plus.surface.sigma_y, minus.surface.sigma_y[::-1], rtol=LINEAR)
    np.testing.assert_allclose(plus.surface.tau_xy, -minus.surface.tau_xy[::-1], rtol=LINEAR,
                               atol=LINEAR)
    assert plus.surface.sigma_y[0] != pytest.approx(plus.surface.sigma_y[-1], rel=0.01)


def test_stress_on_a_cell_edge_is_the_mean_of_both_sides():
    # x = w is a column line of the block mesh: the value there must be the mean of the two
    # adjacent cells' values (each cell's field is smooth up to its edge).
    res = hybrid.solve_punch(hybrid.paper_case("T2-09"))
    y = FIG7_POINT[1]
    eps = 1e-9
    on_edge = res.stress_at([[1.0, y]])[0]
    left, right = res.stress_at([[1.0 - eps, y], [1.0 + eps, y]])
    np.testing.assert_allclose(on_edge, 0.5 * (left + right), rtol=1e-6, atol=1e-12)
    assert abs(left[2] - right[2]) > 1e-3 * abs(left[2])  # the two sides do differ


def test_time_split_has_every_phase():
    # The phases the benchmarks report, in data-flow order; each a non-negative wall time
    # and together no more than the whole call (they are disjoint laps of one clock).
    import time
    t0 = time.perf_counter()
    res = hybrid.solve_punch(hybrid.paper_case("T2-07"))
    wall = time.perf_counter() - t0
    times = res.stats["times"]
    assert list(times) == ["mesh", "elements", "assembly", "factorization", "condensation",
                           "contact", "recovery", "read-off"]
    assert all(t >= 0 for t in times.values())
    assert sum(times.values()) <= wall


def test_singular_stiffness_of_extreme_moduli_names_their_ratio():
    # E_block / E_punch = 3.3e28: the punch's pivots fall below 1e-10 of the block's entries;
    # the error says so instead of suggesting a rigid-body mode.
    case = hybrid.PunchCase(block=hybrid.Material.isotropic(1e30, 0.3), mesh={"level": 0})
    with pytest.raises(np.linalg.LinAlgError, match=r"moduli from 30 to 1e\+30 \(ratio 3.33e\+28\)"):
        hybrid.solve_punch(case)


def test_validity_range_flags_a_huge_indentation():
    # A platen displacement of 1e6 half-widths: strains far above 1e-2; the paper's
    # indentation (1e-3 w) stays inside (max principal strain 2.7e-3 for T2-09, level 1).
    huge = hybrid.solve_punch(hybrid.paper_case("T2-09", mesh={"level": 0},
                                                load={"value": 1e6})).validity()
    assert not huge["within_range"]
    assert any(w.startswith("max principal strain") for w in huge["warnings"])
    assert hybrid.solve_punch(hybrid.paper_case("T2-09", mesh={"level": 0})).to_dict()["validity"] \
        == {"within_range": True, "warnings": []}


def test_solve_and_sweep_cli_strict(tmp_path, capsys):
    path = tmp_path / "huge.toml"
    path.write_text('[block]\nkind = "isotropic"\nE = 10.0\nnu = 0.3\n[load]\nvalue = 1e6\n'
                    '[mesh]\nlevel = 0\n')
    assert main(["solve", "--file", str(path)]) == 0
    assert "warning: case: max principal strain" in capsys.readouterr().err
    assert main(["solve", "--file", str(path), "--strict"]) == 1
    assert main(["sweep", "--cases", "T2-09", "--level", "0", "--strict"]) == 0
