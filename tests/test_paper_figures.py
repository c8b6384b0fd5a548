"""paper_figures: every figure module's compute() on a temporary cache, checked against
reference numbers derived from the solver (not copied from a run), the cache, the claims and
the entry point. No verification (FEniCSx) overlays here; the overlay code path is exercised
with a stand-in module. Total time ~20 s (43 hybrid solves at mesh level 1, plots once).

Every tolerance is stated with its origin. Each check was seen to fail once by a temporary
mutation of the code or data (noted as "fails if: ..." in the comments).
"""
from __future__ import annotations

import copy
import dataclasses
import json
import math
import shutil
import sys
import types
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import solve_banded

import hybrid
from hybrid.paper.cases import FIG7_POINT
from paper_figures import MODULES
from paper_figures.cache import Cache, code_fingerprint, source_files
from paper_figures.common import crossings, loglog_slope, paper_case, rigid_punch, row
from roundoff import EPS, roundoff_bound

#: (b) a few flops on numbers <= 1: 10 eps
ROUND = roundoff_bound(1.0, 1.0)
#: the relative accuracy asked of quad below (epsabs 1e-13 is below it for integrals of O(1))
QUAD_REL = 1e-12


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return Cache(tmp_path_factory.mktemp("pf_cache"), verification=False)


@pytest.fixture(scope="module")
def figdata(cache):
    return {}


def _data(name, cache, figdata):
    if name not in figdata:
        figdata[name] = MODULES[name].compute(cache)
    return figdata[name]


# --------------------------------------------------------------------------- Fig. 3
def test_fig03_isotropic_pressure(cache, figdata):
    d = _data("fig03", cache, figdata)
    assert d["cases"] == ["T1-02", "T1-01"]
    for cid in d["cases"]:
        # sigma_AV = P / w and the contact traction is linear between pairs, so its mean over
        # 0..w is 1 up to the solver's precision (tol 1e-8 of a unit quantity; solves are
        # exact linear algebra, ~1e-13 seen). Fails if: the mean is taken of the node-averaged
        # surface stresses instead of the contact tractions (0.997).
        assert d["traction_mean"][cid] == pytest.approx(1.0, abs=1e-8)
        # elastic punch: the edge singularity is weaker than the rigid punch's (1-x)^-1/2 and
        # sigma_y still grows toward the edge: -0.5 < slope < 0 (strict physical bounds).
        # Fails if: the fit uses log(x) instead of log(1 - x) (slope > 0).
        assert -0.5 < d["edge_slope"][cid] < 0.0
    # a stiffer block (k = 3) relative to the punch spreads the load more evenly than k = 1:
    # a higher centre value and a weaker singularity. Fails if: the "centre" is read at the
    # last node before the edge instead of x = 0.
    assert d["centre"]["T1-01"] > d["centre"]["T1-02"]
    assert d["edge_slope"]["T1-01"] > d["edge_slope"]["T1-02"]
    # the plotted reference curve is the rigid flat punch's pressure: it carries the load
    # (mean 1 over the contact -w..w) and presses the half-plane surface down uniformly under
    # the punch, i.e. int p(t) ln|x - t| dt is the same for every |x| < w (the logarithmic
    # kernel of the half-plane's surface displacement). Checked by quadrature of the function
    # the figure plots (t = sin(theta) removes the end singularities; quad reaches 1e-12).
    # Fails if: the curve is 1/(pi sqrt(1 - x^2)) (load 1/2) or 2/(pi sqrt(1 - x)) (not flat).
    np.testing.assert_array_equal(d["rigid"], rigid_punch(d["rigid_x"]))

    def integral(g, x=None):
        f = lambda th: rigid_punch(abs(math.sin(th))) * math.cos(th) * g(math.sin(th))  # noqa: E731
        return quad(f, -math.pi / 2, math.pi / 2, points=None if x is None else [math.asin(x)],
                    limit=200, epsabs=1e-13, epsrel=QUAD_REL)[0]

    # (d) quadrature: QUADPACK's requested accuracy, 10 times for its estimate's looseness
    # (measured 1.9e-14 and 3.2e-13 relative)
    assert integral(lambda t: 1.0) == pytest.approx(2.0, rel=10 * QUAD_REL)
    settlement = [integral(lambda t: math.log(abs(x - t)), x) for x in (0.0, 0.3, 0.6, 0.9)]
    np.testing.assert_allclose(settlement, settlement[0], rtol=10 * QUAD_REL)


def test_common_helpers():
    # crossing of two lines: y = x and y = 1 - x cross at 0.5, (a) a node of the grid of
    # quarters where a - b = 0 exactly (an exact zero is returned as its node)
    x = np.linspace(0, 1, 5)
    assert crossings(x, x, 1 - x) == [0.5]
    # a pure power law s = (1-x)^-0.5 has log-log slope -0.5 exactly; (b) 1 - xs loses
    # eps / (1 - x) relative (2.2e-13 at 1 - x = 1e-3), an absolute error in both logs, which a
    # two-parameter fit over ln-span 6.2 carries to the slope: 10 eps / min(1 - x) (measured 3e-16)
    xs = 1 - np.geomspace(1e-3, 0.5, 12)[::-1]
    xs = np.r_[xs, 1.0]
    s = np.r_[(1 - xs[:-1]) ** -0.5, 0.0]
    assert loglog_slope(xs, s)[0] == pytest.approx(-0.5, abs=10 * EPS / (1 - xs[:-1]).min())


def test_fig7_point_is_the_package_constant():
    # One constant for the Figs. 7-8 point (the figures had their own copy); the labels name
    # both the value used and the paper's. Fails if: common.py defines its own tuple.
    from paper_figures import common
    assert common.FIG7_POINT is FIG7_POINT
    assert FIG7_POINT[1] == -3 / 64                      # exact in binary
    assert math.trunc(FIG7_POINT[1] * 1e5) / 1e5 == common.PAPER_FIG7_Y   # the printed digits
    label = common.fig7_point_label()
    assert "-3/64" in label and "-0.046875" in label and "paper: -0.04687" in label


# --------------------------------------------------------------------------- Fig. 4
def test_fig04_reversal_and_friction(cache, figdata):
    d = _data("fig04", cache, figdata)
    # at the centre the stiffest block carries the most, at the last node the softest
    # (the reversal itself). Fails if: the surface arrays come in reverse node order.
    h = d["hybrid"]
    assert h["T1-08"]["sigma_y"][0] > h["T1-12"]["sigma_y"][0]
    assert h["T1-08"]["sigma_y"][-2] < h["T1-12"]["sigma_y"][-2]
    for label in ("frictionless", "mu=0.5"):
        rev = d["reversal"][label]
        # the paper's statement: all curves reverse their order (every pair crosses). Fails
        # if: the crossing filter keeps only x/w < 0.5.
        assert rev["n_pairs_crossing"] == rev["n_pairs"] == 6
    # Without friction each pair crosses once, on levels 1-3 alike (with mu = 0.5 the E_y = 6
    # and 1.68 curves nearly touch near x/w = 0.7 and cross three times from level 2 on).
    assert all(len(v) == 1 for v in d["crossings"]["frictionless"].values())
    # Where they cross is our result, not a check of the paper's 0.78 (the claims table judges
    # that, C4, with REVERSAL_TOL): it must be mesh-converged. Mean frictionless crossing,
    # measured on levels 0 / 1 / 2 / 3: 0.7330 / 0.8297 / 0.8348 / 0.8343, so level 2 is
    # converged to 5e-4 and level 1 is 0.0051 off; tolerance 2 x 0.0051 = 0.01.
    # Fails if: crossings are not interpolated between nodes (levels 1 / 2 then 0.8099 / 0.8203).
    lvl2 = np.mean(MODULES["claims"].crossings_at_level(cache, ["T1-08", "T1-09", "T1-10",
                                                                "T1-12"], 2))
    assert abs(d["reversal"]["frictionless"]["mean"] - lvl2) <= 0.01
    # "nearly independent of friction": max |delta sigma_y/sigma_AV| <= 0.05 over x/w <= 0.9
    # (the claims table's NEAR_INDEPENDENT, 5 % of the mean pressure); ours 0.02-0.03.
    # (Robust: even mu = 0.8 or bonded changes it by < 0.03.) Fails if: the frictionless and
    # frictional lists are paired out of order (T1-12 with T2-09).
    assert max(d["friction_delta"].values()) <= 0.05


# --------------------------------------------------------------------------- Figs. 5-6
def test_fig05_shear_line_constant_G(cache, figdata):
    d = _data("fig05", cache, figdata)
    assert d["series"] == ["T2-09", "T2-10", "T2-11", "T2-12"]
    assert all(row(c).mu == 0.5 and row(c).G == 0.7 for c in d["series"])  # the table's cases
    for cid in d["series"] + d["extra"]:
        tau = d["layer_tau"][cid]
        # sign: at the +x punch edge the block is sheared with tau_xy of the sign of sigma_AV
        # (ratio < 0) all the way down the line (exact sign test).
        # Fails if: tau is divided by |sigma_AV| (ratio > 0).
        assert np.all(tau < 0)
        # the shear concentrates at the singular corner: |tau| at the first cell layer is
        # larger than at y/w = -0.5 by a factor > 3 (ours 5-10). Fails if: the line is
        # sampled at x/w = 2 (outside the punch, tau -> 0 at the free surface).
        assert abs(tau[0]) > 3 * abs(tau[-1])
        # the Fig. 7 point is a layer mid-depth: the point value equals that layer's value
        # (same cells, same point; (b) mesh coordinates <= 1 and the same few flops of the
        # stress modes: 10 eps, measured 0)
        k = int(np.argmin(np.abs(d["layer_y"][cid] - FIG7_POINT[1])))
        assert d["layer_y"][cid][k] == pytest.approx(FIG7_POINT[1], abs=ROUND)
        assert d["at_point"][cid] == pytest.approx(tau[k], rel=ROUND)
    # the paper: constant G, stiffer E_y -> lower shear (strict order). Fails if: the
    # ordering helper sorts by -E_y (stiff first).
    assert d["order_ok"] == {"at_point": True, "mean_abs": True}


def test_fig06_shear_line_varying_G(cache, figdata):
    d = _data("fig06", cache, figdata)
    # the paper: higher G -> higher shear, in each group (strict order).
    # Fails if: the ordering helper sorts by -G.
    for g, ok in d["order_ok"].items():
        assert ok == {"at_point": True, "mean_abs": True}, g
    assert all(row(c).mu == 0.2 for c in d["groups"]["Ey=18, mu=0.2"])


# --------------------------------------------------------------------------- Figs. 7-8
def test_fig07_point_vs_modulus(cache, figdata):
    d = _data("fig07", cache, figdata)
    # |tau| falls monotonically with E_y in every series. Fails if: the series are sorted
    # stiff-first in the check.
    assert all(d["monotone"].values()), d["monotone"]
    assert all(v < 0 for v in d["tau"].values())  # sign as in Fig. 5
    # friction adds surface shear at the edge: frictional > frictionless at equal E_y
    # (ours +20 to +80 %; strict). Fails if: T2 rows are solved frictionless.
    for a, b in zip(["T1-01", "T1-02", "T1-03", "T1-04", "T1-05", "T1-08", "T1-09", "T1-10", "T1-12"],
                    ["T2-01", "T2-02", "T2-03", "T2-04", "T2-05", "T2-09", "T2-10", "T2-11", "T2-12"]):
        assert row(a).Ey == row(b).Ey
        assert abs(d["tau"][b]) > abs(d["tau"][a])
    # the abscissa E_y^B / E^A uses the modulus of the punch actually solved (exact division)
    for c, v in d["ratio"].items():
        assert v == row(c).Ey / paper_case(c).punch.E_a


def test_fig08_no_linear_relation(cache, figdata):
    d = _data("fig08", cache, figdata)
    assert len(d["tau"]) == 30
    # no linear relation over all cases: R^2 well below 0.9 (the claims' LINEAR_R2); ours
    # 0.41. Fails if: only Fig. 7's frictionless G = 0.7 series is fitted (R^2 0.96).
    assert d["fit_all"]["r2"] < 0.9
    # but the trend has the direction of the fiber model: positive slope in the low range
    # (ours 1.66). Fails if: |tau| is replaced by the signed tau (negative slope).
    assert d["fit_low"]["slope"] > 0
    # all isotropic rows sit at one abscissa, (1 / (2 (1 + 0.3)))^1/2 = 0.6202 (tol: the
    # table's rounded G values, e.g. 6.92 for 18 / 2.6 = 6.923: 1e-3)
    for c in d["cases"]:
        if row(c).isotropic:
            assert d["s"][c] == pytest.approx(math.sqrt(1 / 2.6), abs=1e-3)


# --------------------------------------------------------------------------- Fig. 9
def test_fig09_cox_shear_lag_linear_and_correct():
    d = MODULES["fig09"].compute(None)
    # The plotted curves against the shear-lag model itself: solve the ODE sigma'' = beta^2
    # sigma, beta^2 = 2 G_m / (E_f r^2 ln(R/r)), on a long fiber (length 40/beta, sigma(0) = 1,
    # sigma(L) = 0) by finite differences and take tau_max = -(r/2) sigma'(0). 4000 cells,
    # second-order one-sided derivative: error ~1e-5 relative; tolerance 1e-3. Three values of
    # s = (G_m/E_f)^1/2 on the plotted grid and both readings of R/r; tau_max(0.3) = 3
    # tau_max(0.1) is the linearity Fig. 8 is read against. Fails if: the closed form drops
    # the factor 2 in ln, or the two readings are swapped.
    for s, R_over_r, key in ((0.1, 1.5, "tau"), (0.3, 1.5, "tau"), (0.6, 1.5, "tau"),
                             (0.3, 2.0, "tau_alt")):
        r, Ef, ln = 1.0, 1.0, math.log(R_over_r)
        Gm = s * s * Ef
        beta = math.sqrt(2 * Gm / (Ef * r * r * ln))
        n, L = 4000, 40.0 / beta
        z = np.linspace(0, L, n + 1)
        h = z[1] - z[0]
        ab = np.zeros((3, n - 1))  # tridiagonal (banded) form of the FD operator
        ab[0, 1:] = 1.0
        ab[1, :] = -2 - (beta * h) ** 2
        ab[2, :-1] = 1.0
        b = np.zeros(n - 1)
        b[0] = -1.0
        sig = np.r_[1.0, solve_banded((1, 1), ab, b), 0.0]
        dsig0 = (-3 * sig[0] + 4 * sig[1] - sig[2]) / (2 * h)
        i = int(np.argmin(np.abs(d["s"] - s)))
        assert d["s"][i] == pytest.approx(s, abs=ROUND)      # (b) a linspace node <= 1: 10 eps
        assert -(r / 2) * dsig0 == pytest.approx(d[key][i], rel=1e-3)


# --------------------------------------------------------------------------- Fig. 10
def test_fig10_friction_relaxes_sigma_x(cache, figdata):
    d = _data("fig10", cache, figdata)
    for key, m in d["metrics"].items():
        f0, f1 = m["at_0.5"]
        # frictionless sigma_x is compressive (ratio > 0, sigma_AV < 0)
        assert f0 > 0, key
        # the paper: friction lowers |sigma_x|. At least halved at x/w = 0.5 (ours: by ~90 %).
        # Fails if: the frictional twin is solved frictionless (ratio 1).
        assert abs(f1) < 0.5 * abs(f0), key
        assert m["mean_abs_x_le_0.9"][1] < 0.5 * m["mean_abs_x_le_0.9"][0], key


# --------------------------------------------------------------------------- tables, claims
def test_tables(cache, figdata, tmp_path):
    t1 = _data("table1", cache, figdata)
    assert len(t1["rows"]) == 13 and t1["k_consistent"]
    t2 = _data("table2", cache, figdata)
    assert len(t2["rows"]) == 17
    for cid, v in t2["cases"].items():
        a, b = v["indentation-axis-1"], v["fiber-along-y"]
        # A flat punch sticks in the middle and slides at the edge: the pairs read S...SL...L
        # (or all S), so the slip zone runs from the last sticking pair to the edge and the
        # fractions follow from that pair's x alone ((b) a few flops on x <= 1: 10 eps, and
        # d ratio = 100 d slide / (1 - slide)^2; measured 0). Fails if: a
        # segment slides only when both ends slide (results.py), stick = slide in the cache,
        # or the states string cannot tell stick from slip.
        x = cache.hybrid(paper_case(cid)).tractions["x"]
        n_stick = a["states"].count("S")
        assert n_stick >= 1, cid             # the symmetry-line pair cannot slide
        assert a["states"] == "S" * n_stick + "L" * (len(x) - n_stick), cid
        slide = 1.0 - x[n_stick - 1]
        assert a["slide"] == pytest.approx(slide, abs=ROUND), cid
        assert a["stick"] == pytest.approx(1.0 - slide, abs=ROUND), cid
        assert a["ratio"] == pytest.approx(100 * slide / (1 - slide), abs=100 * ROUND / (1 - slide) ** 2), cid
        # isotropic rows do not depend on the reading (same material object, exact)
        if row(cid).isotropic:
            assert a["slide"] == b["slide"]
    # stick/slide dominated by mu: the mu = 0.5 and mu = 0.2 ranges do not overlap.
    # Fails if: the ranges are taken of the stick instead of the slide fractions.
    assert t2["grouping"]["indentation-axis-1"]["mu_ranges_separate"]
    files = MODULES["table2"].write(t2, tmp_path)
    assert (tmp_path / "table2.md").read_text().count("\n| T2-") == 17
    assert all(f.exists() for f in files)


def test_claims(cache, figdata):
    for name in MODULES["claims"].NEEDS:
        _data(name, cache, figdata)
    c = MODULES["claims"].compute(cache, figdata)
    ids = [r["id"] for r in c["rows"]]
    assert ids == [f"C{i}" for i in range(1, len(ids) + 1)] and len(ids) >= 12
    assert {r["verdict"] for r in c["rows"]} <= {"holds", "partly holds", "differs"}
    verdict = {r["id"]: r["verdict"] for r in c["rows"]}
    # the orderings of Figs. 5-6 and the Fig. 8 non-linearity are robust results of ours
    assert verdict["C5"] == verdict["C6"] == verdict["C9"] == "holds"
    # our mesh-converged reversal (0.830 on level 1, test_fig04) is 0.05 from the paper's
    # 0.78, beyond REVERSAL_TOL = 0.03: the table must not call the number confirmed
    assert verdict["C4"] == "partly holds"
    md = MODULES["claims"].markdown(c)
    assert md.count("\n| C") == len(ids)


def test_claims_prose_follows_the_numbers(cache, figdata):
    # The notes quote computed numbers, not numbers frozen from one run: change the inputs
    # and the prose changes with them. Fails on the previous claims.py ("0.85 vs 0.64",
    # "~6x", "~90 %" were literal text).
    for name in MODULES["claims"].NEEDS:
        _data(name, cache, figdata)
    fd = copy.deepcopy(figdata)
    fd["fig03"]["centre"]["T1-02"] = 0.5
    pc = fd["table2"]["grouping"]["indentation-axis-1"]["pair_changes"]
    pc["mu_only"], pc["material_only"] = 0.3, 0.1
    for v in fd["fig10"]["metrics"].values():
        v["at_0.5_ratio"] = 0.25
    notes = {r["id"]: r["note"] for r in MODULES["claims"].compute(cache, fd)["rows"]}
    assert "(0.50 vs 0.64 at the centre)" in notes["C1"]
    assert "material-only changes are 3.0x smaller" in notes["C7"]
    assert "down to +0.25 .. +0.25 times its frictionless value" in notes["C11"]


# --------------------------------------------------------------------------- cache
def test_cache_reuse_and_invalidation(tmp_path):
    c1 = Cache(tmp_path, verification=False)
    case = paper_case("T2-01")
    e1 = c1.hybrid(case)
    assert c1.hybrid_solves == 1 and not e1.from_disk
    c1.hybrid(case)
    assert c1.hybrid_solves == 1  # same key reused in memory
    c2 = Cache(tmp_path, verification=False)
    e2 = c2.hybrid(paper_case("T2-01"))
    assert c2.hybrid_solves == 0 and e2.from_disk  # same key reused from disk
    np.testing.assert_array_equal(e2.surface["sigma_y"], e1.surface["sigma_y"])
    # a changed parameter is a new key and a new solve, never the stale entry
    for changed in (case.with_(mu=0.3), case.with_(mesh={"level": 0}),
                    paper_case("T2-01", reading=hybrid.MaterialReading.FIBER_ALONG_Y).with_(
                        block=hybrid.Material.isotropic(89.0, 0.3))):
        n = c2.hybrid_solves
        assert c2.entry_key(changed) != c2.entry_key(case)
        e = c2.hybrid(changed)
        assert c2.hybrid_solves == n + 1 and not e.from_disk
    # the name is not a parameter: a renamed case reuses the entry
    c2.hybrid(case.with_(name="renamed"))
    assert c2.hybrid_solves == 3
    # stress values: stored per point set; the same points are reused from disk, new points
    # are computed
    pts = np.array([FIG7_POINT, [0.5, -0.1]])
    s1 = c2.stress(case, pts)
    c3 = Cache(tmp_path, verification=False)
    s2 = c3.stress(case, pts)
    assert c3.hybrid_solves == 0
    np.testing.assert_array_equal(s1, s2)
    c3.stress(case, pts[:1] * [1, 2])
    assert c3.hybrid_solves == 1  # the live result was gone: solved again for new points
    # a tampered entry (stored case differs from the requested one) is not trusted
    path = c3._path("hybrid", c3.entry_key(case))
    d = json.loads(path.read_text())
    d["case"]["mu"] = 0.123
    path.write_text(json.dumps(d))
    c4 = Cache(tmp_path, verification=False)
    c4.hybrid(case)
    assert c4.hybrid_solves == 1


def test_code_fingerprint_follows_the_imports(tmp_path):
    # The verification entries must change with the hybrid code the verification solver runs
    # (materials, case, results), not with code it does not run. Fails on the previous
    # fingerprint (the bytes of verification/*.py only): the materials edit kept its key.
    repo = Path(hybrid.__file__).parent.parent
    for pkg in ("hybrid", "verification"):
        shutil.copytree(repo / pkg, tmp_path / pkg, ignore=shutil.ignore_patterns("__pycache__"))
    files = {f.relative_to(tmp_path).as_posix() for f in source_files("verification", tmp_path)}
    # (verification builds its cases with hybrid.scenes.punch, which imports the whole core)
    assert {"hybrid/materials.py", "hybrid/case.py", "hybrid/results.py", "hybrid/scenes/punch.py",
            "verification/scenes/punch.py", "verification/_compat.py", "verification/__init__.py"} <= files
    assert not files & {"hybrid/cli.py", "hybrid/stability.py", "hybrid/paper/stability.py",
                        "verification/paper/report.py", "verification/__main__.py"}

    def keys():
        return {p: code_fingerprint(p, tmp_path) for p in ("hybrid", "verification")}

    def edit(rel):
        f = tmp_path / rel
        f.write_text(f.read_text() + "\n# edited\n")

    base = keys()
    assert base == keys() and "unavailable" not in base.values()
    for rel, changes in [("verification/paper/report.py", set()), ("hybrid/cli.py", set()),
                         ("hybrid/stability.py", set()),
                         ("hybrid/materials.py", {"hybrid", "verification"}),
                         ("verification/scenes/punch_meshing.py", {"verification"})]:
        edit(rel)
        now = keys()
        assert {p for p in now if now[p] != base[p]} == changes, rel
        base = now


def test_source_files_resolves_names_to_their_modules(tmp_path):
    # ``from pkg import name`` follows the module that defines name (through re-exports and
    # subpackages); ``import pkg`` then ``pkg.attr`` likewise; imports inside functions count;
    # a name defined in an __init__ takes the whole __init__ and what it imports.
    def write(rel, text):
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / rel).write_text(text)

    write("lib/__init__.py", "from .core import f\nfrom .sub import g\nfrom .heavy import h\n"
                             "CONST = 1\n")
    write("lib/core.py", "from ._util import u\ndef f(): return u\n")
    write("lib/_util.py", "u = 1\n")
    write("lib/heavy.py", "h = 2\n")
    write("lib/sub/__init__.py", "from .deep import g\n")
    write("lib/sub/deep.py", "g = 3\n")
    write("app/__init__.py", "def run():\n    from lib import f\n    return f()\n")
    write("app/other.py", "import lib\nx = lib.g\n")
    write("app2/__init__.py", "from lib import CONST\n")

    def names(pkg):
        return sorted(f.relative_to(tmp_path).as_posix() for f in source_files(pkg, tmp_path))

    assert names("app") == ["app/__init__.py", "lib/__init__.py", "lib/_util.py", "lib/core.py"]
    write("app/__init__.py", "from . import other\n")
    assert names("app") == ["app/__init__.py", "app/other.py", "lib/__init__.py",
                            "lib/sub/__init__.py", "lib/sub/deep.py"]
    assert names("app2") == ["app2/__init__.py", "lib/__init__.py", "lib/_util.py",
                             "lib/core.py", "lib/heavy.py", "lib/sub/__init__.py",
                             "lib/sub/deep.py"]


def test_verification_overlay_path(tmp_path, monkeypatch):
    """The guarded optional import: a stand-in ``verification`` module whose solve raises
    ImportError disables the overlays; NotImplementedError skips only that case; one that
    returns a result adds them."""
    fake = types.ModuleType("verification")

    def unavailable(case, **kw):
        raise ImportError("no dolfinx here")

    fake.solve_punch = unavailable
    monkeypatch.setitem(sys.modules, "verification", fake)
    c = Cache(tmp_path / "a", verification=True)
    d = MODULES["fig03"].compute(c)
    assert d["verification"] == {} and "ImportError" in c.verification_status()["reason"]

    def lacks_t1_01(case, **kw):
        if case.name == "T1-01":
            raise NotImplementedError("not for this case")
        return Result(case)

    class Result:  # the hybrid solution dressed as a verification result
        def __init__(self, case):
            self._r = hybrid.solve_punch(case)
            self.surface, self.sigma_av = self._r.surface, self._r.sigma_av
            self.slip_fraction = self.stick_fraction = self.contact_fraction = math.nan
            self.stats = {}

        def stress_at(self, pts):
            return self._r.stress_at(pts)

    fake.solve_punch = lacks_t1_01
    c = Cache(tmp_path / "c", verification=True)
    d = MODULES["fig03"].compute(c)
    assert set(d["verification"]) == {"T1-02"} and "T1-01" in c.verification_failures

    fake.solve_punch = lambda case, **kw: Result(case)
    c = Cache(tmp_path / "b", verification=True)
    d = MODULES["fig03"].compute(c)
    assert set(d["verification"]) == {"T1-02", "T1-01"}
    # identical solutions: zero difference (exact)
    assert max(d["max_diff_vs_verification_x_le_0.9"].values()) == 0.0
    files = MODULES["fig03"].plot(d, tmp_path / "out")
    assert all(f.exists() for f in files)


# --------------------------------------------------------------------------- entry point
def test_main_writes_everything(cache, tmp_path):
    from paper_figures.__main__ import main
    out = tmp_path / "pf"
    rc = main(["--out", str(out), "--no-verification", "--cache", str(cache.root)])
    assert rc == 0
    report = (out / "report.md").read_text()
    for stem in ("fig03_isotropic_pressure", "fig04_orthotropic_pressure", "fig05_shear_line_Ey",
                 "fig06_shear_line_G", "fig07_shear_point_modulus", "fig08_shear_point_G",
                 "fig09_shear_lag", "fig10_transverse_stress"):
        for ext in ("png", "pdf", "csv"):
            assert (out / f"{stem}.{ext}").stat().st_size > 0, (stem, ext)
        assert f"{stem}.png" in report
    for name in ("table1.md", "table1.csv", "table2.md", "table2.csv", "claims.md", "claims.csv"):
        assert (out / name).exists()
    assert "## Claims" in report and "| C1 |" in report and "Disabled (`--no-verification`)" in report


def test_a_failed_cache_write_leaves_no_temporary_file_and_the_old_entry(tmp_path, monkeypatch):
    """The cache writes through hybrid.output.write_atomic: a write that fails at the rename
    (the last step) leaves the old file byte for byte and nothing else in the folder."""
    import os

    from paper_figures.cache import CachedResult
    c = Cache(tmp_path, verification=False)
    entry = CachedResult("hybrid", "k", {}, 1.0, {}, {}, (), 0.0, 1.0, 0.0, {}, {})
    c._store(entry)
    target = tmp_path / "hybrid" / "k.json"
    old = target.read_bytes()

    def fail(src, dst):
        raise OSError(28, "No space left on device")
    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(OSError):
        c._store(dataclasses.replace(entry, sigma_av=2.0))
    assert sorted(p.name for p in target.parent.iterdir()) == ["k.json"]
    assert target.read_bytes() == old
