"""The solver-neutral scene description (:mod:`hybrid.description`): every registered scene's
example describes and validates; hybrid's meshes (and verification's tagged facets, dolfinx)
lie on the described curves and cover them; both solvers' channel and interface names are the
description's; the named channels equal the positional read-offs; bad descriptions are refused
in one line."""
from __future__ import annotations

import dataclasses
import importlib
import math

import numpy as np
import pytest

import hybrid
from hybrid import Control
from hybrid.cli import load_case_file, load_pin_file
from hybrid.description import (Arc, Boundary, BoundarySupport, Channel, ChannelStep, Extent,
                                Interface, RigidDriver, SceneDescription, Segment, SupportKind,
                                Traction)
from hybrid.scenes import SCENES

#: Nodes on a boundary are computed by the meshers with a few floating-point operations per
#: coordinate (trig, interpolation) and the distance by a projection / hypot: each rounds to
#: an ulp of the largest coordinate. 16 ulps of max |x| bounds them (measured: at most 1.6 ulps,
#: open hole full model).
ULPS = 16


def example(name: str):
    """The scene's example case (``Scene.example``)."""
    path = SCENES[name].example
    return load_case_file(path) if name == "punch" else load_pin_file(path, scene=name)


def full(case):
    """The case on the full model."""
    if isinstance(case, hybrid.PunchCase):
        return case.with_(geometry=dataclasses.replace(case.geometry, model="full"))
    return case.with_(model="full")


def half(case):
    """The case on the half (quarter) model: its plate / block with fibres along x."""
    key = "block" if isinstance(case, hybrid.PunchCase) else "plate"
    return case.with_(**{key: dataclasses.replace(getattr(case, key), angle=0.0)})


def variants(name: str) -> list:
    """The example, its full and its symmetric (half / quarter) model, and per scene the cases
    whose description differs (a pressure-loaded punch top, a pin clearance and interference,
    a two-pin clearance)."""
    c = example(name)
    out = [("example", c), ("full", full(c)), ("half", half(c))]
    if name == "punch":
        out += [("pressure", half(c).with_(boundary=hybrid.Boundary(top="pressure"),
                                           load=hybrid.Load(Control.FORCE, 0.02))),
                ("pressure-full-shear", c.with_(
                    boundary=hybrid.Boundary(top="pressure", bottom="rollers", far_side="free"),
                    mu=0.5, load=(hybrid.LoadStep(0.02), hybrid.LoadStep(0.02, 0.004))))]
    elif name == "pin":
        out += [("clearance", half(c).with_(clearance=0.01)),
                ("interference", c.with_(clearance=-0.002))]
    elif name == "two_pin":
        out += [("clearance", half(c).with_(clearance=(0.0, 0.02)))]
    return out


CASES = [pytest.param(name, case, id=f"{name}-{label}")
         for name in SCENES for label, case in variants(name)]


@pytest.mark.parametrize("name", list(SCENES), ids=list(SCENES))
def test_each_example_describes_and_validates(name):
    case = example(name)
    d = hybrid.describe(case)
    assert isinstance(d, SceneDescription) and d.scene == name
    assert d == SCENES[name].describe(case)          # a value: the same case, the same description
    assert d.extent is (Extent.FULL if case.full_model else
                        Extent.QUARTER if name == "open_hole" else Extent.HALF)
    assert set(d.symmetry) <= {s.site.part for s in d.supports}   # symmetry lines are held


@pytest.mark.parametrize("name,case", CASES)
def test_hybrid_mesh_lies_on_the_described_boundaries_and_covers_them(name, case):
    d = hybrid.describe(case)
    mesh, sites = importlib.import_module(f"hybrid.scenes.{name}").mesh_sites(case)
    X = mesh.mesh.nodes
    tol = ULPS * np.finfo(X.dtype).eps * np.abs(X).max()
    used = {s.site.part for s in d.supports} | {s.part for dr in d.drivers for s in dr.sites} \
        | {t.boundary for t in d.tractions} | {n for i in d.interfaces for n in (i.indenter, i.target)}
    assert used <= set(sites), f"the mesh gives no nodes for {sorted(used - set(sites))}"
    checked = 0
    for b in d.boundaries:
        nodes = sites.get(b.name)
        if nodes is None:
            continue                     # a boundary hybrid's mesh has no node set for
        assert len(nodes), b.name
        assert b.distance(X[nodes]).max() <= tol, b.name
        for curve in b.curves:           # the curve's end points are nodes of the boundary
            for p in curve.ends:
                assert np.hypot(*(X[nodes] - p).T).min() <= tol, (b.name, curve, p)
        checked += 1
    assert checked >= 3
    for core in d.cores:
        nodes = sites[core.name]
        assert core.outside(X[nodes]).max() <= tol, core.name
        # the square's corners lie on the core's node set (the core fills its square)
        corners = np.array(core.centre) + core.half_size * np.array([[1, 1], [-1, 1]])
        for p in corners:
            assert np.hypot(*(X[nodes] - p).T).min() <= tol, (core.name, p)


@pytest.mark.parametrize("name,case", CASES)
def test_hybrid_problem_has_the_described_channels_and_interfaces(name, case):
    d = hybrid.describe(case)
    builder = getattr(importlib.import_module(f"hybrid.scenes.{name}"), f"{name}_problem")
    problem, path, _ = builder(case)
    assert problem.channels == d.channel_names
    assert [i.name for i in problem.interfaces] == [i.name for i in d.interfaces]
    assert [i.friction for i in problem.interfaces] == [i.friction for i in d.interfaces]
    assert len(path) == len(d.path) == len(case.history if name != "open_hole" else (1,))


def _solve_small(name: str):
    """The example at hybrid's coarsest mesh, solved."""
    case = example(name)
    spec = type(case.mesh)
    return hybrid.solve(case.with_(mesh=dataclasses.replace(spec(), level=0))), case


@pytest.mark.parametrize("name", list(SCENES), ids=list(SCENES))
def test_named_channels_equal_the_positional_read_off(name):
    res, case = _solve_small(name)
    d = hybrid.describe(res.case)
    assert list(res.channels) == d.channel_names
    assert [i.name for i in res.problem.interfaces] == [i.name for i in d.interfaces]
    lp = res.load_path
    # the same numbers: the channels and the positional read-off come from one solution
    if name == "punch":
        ch = res.channels["platen_y"]
        assert (ch.u, ch.F) == (lp[-1, 1], lp[-1, 3]) == (-res.s, -res.P)
        np.testing.assert_array_equal(ch.F_path, lp[:, 3])
    elif name == "pin":
        ch = res.channels["pin_x"]
        assert (ch.u, ch.F) == (lp[-1, 0], lp[-1, 2])
        if "pin_y" in res.channels:
            assert (res.channels["pin_y"].u, res.channels["pin_y"].F) == (lp[-1, 1], lp[-1, 3])
        np.testing.assert_array_equal(ch.u_path, lp[:, 0])
    elif name == "open_hole":
        assert res.channels["bypass"].p == lp[-1, 0] == res.bypass
    else:
        ch = res.channels["link_x"]
        assert (ch.u, ch.F) == (lp[-1, 0], lp[-1, 1])
    for q in d.readout.quantities:       # what the description says is read off, is
        assert hasattr(res, q), q
    data = res.to_dict()["channels"]
    assert list(data) == d.channel_names
    for n, ch in res.channels.items():
        assert data[n] == ({"u": ch.u, "F": ch.F} if hasattr(ch, "F") else {"p": ch.p})


# --- bad descriptions ------------------------------------------------------------------------

def _pin():
    return hybrid.describe(example("pin"))


BAD = {
    "support-on-unknown-boundary": (lambda d: dataclasses.replace(
        d, supports=d.supports + (BoundarySupport("nowhere", SupportKind.ROLLER_X),)), "'nowhere'"),
    "driver-on-unknown-core": (lambda d: dataclasses.replace(
        d, drivers=(RigidDriver("pin", ["pin kernel"], [Channel("pin_x", 0)]),)), "'pin kernel'"),
    "step-on-unknown-channel": (lambda d: dataclasses.replace(
        d, path=(ChannelStep(Control.FORCE, {"pin_z": 1.0}),)), "'pin_z'"),
    "interface-on-unknown-target": (lambda d: dataclasses.replace(
        d, interfaces=(dataclasses.replace(d.interfaces[0], target="hole 9"),)), "'hole 9'"),
    "traction-on-unknown-boundary": (lambda d: dataclasses.replace(
        d, tractions=(Traction("bypass", "far edge", (1.0, 0.0)),)), "'far edge'"),
    "duplicate-boundary": (lambda d: dataclasses.replace(
        d, boundaries=d.boundaries + (d.boundaries[0],)), "'hole'"),
    "duplicate-channel": (lambda d: dataclasses.replace(
        d, tractions=(Traction("pin_x", "free edge", (1.0, 0.0)),)), "'pin_x'"),
    "unknown-symmetry-line": (lambda d: dataclasses.replace(d, symmetry=("axis",)), "'axis'"),
    "arc-backwards": (lambda d: Arc((0.0, 0.0), 1.0, 1.0, 0.5), r"\(1.0, 0.5\)"),
    "arc-radius-zero": (lambda d: Arc((0.0, 0.0), 0.0, 0.0, 1.0), "radius"),
    "segment-point": (lambda d: Segment((1.0, 2.0), (1.0, 2.0)), r"\(1.0, 2.0\)"),
    "traction-not-unit": (lambda d: Traction("bypass", "free edge", (1.0, 1.0)), r"\(1.0, 1.0\)"),
    "boundary-no-curves": (lambda d: Boundary("rim", ()), "'rim'"),
    "interface-friction-scalar": (lambda d: Interface("pin", "a", "b", 0.3), "0.3"),
    "step-nan": (lambda d: ChannelStep(Control.FORCE, {"pin_x": math.nan}), "'pin_x'"),
}


@pytest.mark.parametrize("make,words", list(BAD.values()), ids=list(BAD))
def test_bad_descriptions_are_refused_in_one_line(make, words):
    d = _pin()
    with pytest.raises(ValueError, match=words) as err:
        make(d)
    assert "\n" not in str(err.value)


@pytest.mark.parametrize("curve,points,expected", [
    pytest.param(Segment((0.0, 0.0), (2.0, 0.0)), [[1.0, 1.0], [-3.0, 4.0], [2.0, 0.0]],
                 [1.0, 5.0, 0.0], id="segment"),
    pytest.param(Arc((1.0, 0.0), 2.0, 0.0, math.pi), [[1.0, 5.0], [1.0, -1.0], [3.0, 0.0]],
                 [3.0, math.hypot(2.0, 1.0), 0.0], id="half-circle"),
    pytest.param(Arc((0.0, 0.0), 1.0, 0.0, 2 * math.pi), [[0.0, -3.0], [0.5, 0.0]], [2.0, 0.5],
                 id="full-circle"),
])
def test_curve_distances_by_hand(curve, points, expected):
    # the distances worked out by hand: to the nearest point of the segment / arc (below the
    # half circle the nearer end point (-1, 0) or (3, 0) of it); exact up to hypot's round-off
    np.testing.assert_allclose(curve.distance(points), expected, rtol=1e-15, atol=1e-15)


# --- verification's own meshes (dolfinx) -----------------------------------------------------

def _verification_model(name: str, case):
    """verification's model of ``case`` at its coarsest mesh, P1 (the tags do not depend on
    the degree)."""
    from mpi4py import MPI
    if name == "punch":
        from verification.scenes.punch import PunchModel
        from verification.scenes.punch_meshing import MeshParams
        return PunchModel(case, MeshParams(level=0), 1, MPI.COMM_WORLD)
    if name == "open_hole":
        from verification.scenes.open_hole import OpenHoleModel
        return OpenHoleModel(case, 0, 1, MPI.COMM_WORLD)
    if name == "pin":
        from verification.scenes.pin import PinModel
        return PinModel(case, 0, 1, MPI.COMM_WORLD)
    from verification.scenes.two_pin import TwoPinModel
    return TwoPinModel(case, 0, 1, MPI.COMM_WORLD)


def _vertex_coordinates(msh) -> np.ndarray:
    """(n_vertices, 2) coordinates of the mesh's vertices (P1 geometry: a cell's geometry nodes
    are its vertices, in the same local order)."""
    from verification import _compat as C
    c2v = msh.topology.connectivity(2, 0).array.reshape(-1, C.geometry_dofmap(msh).shape[1])
    xy = np.zeros((c2v.max() + 1, 2))
    xy[c2v] = msh.geometry.x[C.geometry_dofmap(msh), :2]
    return xy


#: verification's scenes, each on its own mesh tagged from the description; the pins fill their
#: holes there (the clearance is the initial gap), so no pin surface is tagged
VERIFIED = [pytest.param(name, case, id=f"{name}-{label}")
            for name in ("punch", "pin", "open_hole", "two_pin") for label, case in variants(name)
            if name != "two_pin" or not case.full_model]      # verification's two-pin: half model


@pytest.mark.dolfinx
@pytest.mark.parametrize("name,case", VERIFIED)
def test_verification_tags_lie_on_the_described_boundaries_and_cover_them(name, case):
    d = hybrid.describe(case)
    model = _verification_model(name, case)
    xy = _vertex_coordinates(model.msh)
    tol = ULPS * np.finfo(xy.dtype).eps * np.abs(xy).max()    # as for hybrid's nodes
    f2v = model.msh.topology.connectivity(1, 0).array.reshape(-1, 2)
    assert model.boundary_tags, name
    for boundary, tag in model.boundary_tags.items():
        b = d.boundary(boundary)
        pts = xy[f2v[model.facets[tag]].ravel()]
        assert len(pts), boundary
        assert b.distance(pts).max() <= tol, boundary
        for curve in b.curves:
            for p in curve.ends:
                assert np.hypot(*(pts - p).T).min() <= tol, (boundary, curve, p)
    if name != "open_hole":        # the contact interfaces: the targets' tags, in order
        assert [model.boundary_tags[i.target] for i in d.interfaces] == list(model.interface_tags)


@pytest.mark.slow
@pytest.mark.dolfinx
def test_verification_two_pin_channels_are_the_description_s():
    from verification.scenes.two_pin import solve_two_pin
    case = example("two_pin").with_(model="half", mesh=hybrid.TwoPinMeshSpec(level=0),
                                    plate=hybrid.Material.isotropic(10.0, 0.3, "stress"))
    res = solve_two_pin(case, level=0)
    assert list(res.channels) == hybrid.describe(case).channel_names


@pytest.mark.dolfinx
@pytest.mark.parametrize("model", ["half", "full"])
def test_verification_pin_channels_are_the_description_s(model):
    from verification.scenes.pin import solve_pin
    # a bypass on the half model only (verification's full pin model refuses it)
    bypass = 0.015 if model == "half" else 0.0
    case = example("pin").with_(model=model, clearance=0.0, mu=0.0,
                                load=hybrid.Load(Control.DISPLACEMENT, 1e-3), bypass=bypass,
                                plate=hybrid.Material.isotropic(10.0, 0.3, "stress"))
    res = solve_pin(case, level=0)
    data = res.to_dict()["channels"]
    assert list(data) == hybrid.describe(case).channel_names
    # the driven core: its displacement is the prescribed one, its force the core's reaction
    # on the modelled part (the same numbers as the result's own fields)
    assert data["pin_x"] == {"u": res.core_displacement, "F": res.reaction}
    assert data["pin_x"]["u"] == pytest.approx(1e-3, rel=1e-12)   # prescribed, to round-off
    if bypass:
        assert data["bypass"] == {"p": res.bypass_stress}
        assert res.bypass_stress == pytest.approx(bypass, rel=1e-12)
    else:       # a symmetric case: the transverse force vanishes to the
        # mesh's asymmetry (Delaunay splits cocircular points either way: ~1e-4 of F_x)
        assert data["pin_y"]["u"] == 0.0
        assert abs(data["pin_y"]["F"]) <= 1e-3 * abs(data["pin_x"]["F"])


@pytest.mark.dolfinx
def test_verification_open_hole_channels_are_the_description_s_and_hybrid_s():
    from verification.scenes.open_hole import solve_open_hole
    case = half(example("open_hole"))
    res = solve_open_hole(case, degree=1, level=0)
    assert list(res.channels) == hybrid.describe(case).channel_names
    # the bypass amplitude, the same number in both solvers' JSON
    hyb = hybrid.solve(case.with_(mesh=hybrid.OpenHoleMeshSpec(level=0))).to_dict()["channels"]
    assert res.to_dict()["channels"] == hyb == {"bypass": {"p": case.bypass}}


@pytest.mark.slow
@pytest.mark.dolfinx
def test_verification_punch_channels_are_the_description_s():
    from verification.scenes.punch import solve_punch
    case = hybrid.paper_case("T2-07")
    res = solve_punch(case, degree=1, level=0)
    data = res.to_dict()["channels"]
    assert list(data) == hybrid.describe(case).channel_names == ["platen_y"]
    # the platen's u_y and F_y at the end of the path: hybrid's load_path columns 1 and 3
    assert data["platen_y"] == {"u": res.load_path[-1, 1], "F": res.load_path[-1, 3]}
    # sigma_av is that force over the loaded width: multiplied back, equal to round-off
    assert data["platen_y"]["F"] == pytest.approx(res.sigma_av * case.face_width, rel=1e-12)
