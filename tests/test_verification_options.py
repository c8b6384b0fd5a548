"""The verification package's options, its refusal of unsupported cases, its command-line
errors and its quiet JIT compilation. The option and support checks need no dolfinx;
the command-line and JIT tests run ``python -m verification`` (dolfinx)."""
from __future__ import annotations

import dataclasses
import logging
import math
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

import hybrid
from hybrid import Load, LoadStep, Material, Profile

from verification import (FrictionStrategy, NitscheOptions, UnsupportedCase,  # noqa: E402
                          check_supported)
from verification._logging import quiet_jit

REPO = Path(__file__).resolve().parents[1]


# --- NitscheOptions ---------------------------------------------------------------------------

def test_options_defaults_and_round_trip():
    o = NitscheOptions()
    assert (o.degree, o.gamma0, o.theta, o.strategy) == (1, 30.0, 1.0, FrictionStrategy.AUTO)
    assert o.interface_quadrature_degree == 4 and o.nominal_steps(False) == 1
    assert o.nominal_steps(True) == 16 and o.with_(steps=3).nominal_steps(True) == 3
    p = o.with_(strategy="fixed-point", petsc_options={"mat_mumps_icntl_14": 50})
    assert p.strategy is FrictionStrategy.FIXED_POINT
    assert NitscheOptions.from_dict(p.to_dict()) == p
    assert hash(p) == hash(NitscheOptions.from_dict(p.to_dict()))  # frozen and hashable
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.gamma0 = 1.0


BAD_OPTIONS = [("degree", 3, "degree"), ("degree", 1.0, "degree"), ("gamma0", -1.0, "gamma0"),
               ("gamma0", "30", "gamma0"), ("gamma0", math.inf, "gamma0"),
               ("theta", 0.5, "theta"), ("steps", 0, "steps"), ("strategy", "bogus", "strategy"),
               ("rtol", 0.0, "rtol"), ("stick", "yes", "stick"), ("min_step", 2.0, "min_step"),
               ("quadrature_degree", 0, "quadrature_degree"),
               ("mixed", "yes", "mixed"),
               ("mixed", True, r"mixed \(Taylor-Hood P2-P1\) needs degree 2, got degree=1"),
               ("petsc_options", {"-ksp_type": "cg"}, "PETSc option"),
               ("petsc_options", ["ksp_type"], "petsc_options")]


@pytest.mark.parametrize("name,value,match", BAD_OPTIONS,
                         ids=[f"{n}={v!r}" for n, v, _ in BAD_OPTIONS])
def test_options_reject_bad_values_by_name(name, value, match):
    with pytest.raises(ValueError, match=match):
        NitscheOptions(**{name: value})


def test_options_reject_unknown_keys_and_list_the_known_ones():
    with pytest.raises(ValueError, match=r"unknown NitscheOptions keys \['gama0'\]; known: .*gamma0"):
        NitscheOptions().with_(gama0=10.0)
    with pytest.raises(ValueError, match="unknown NitscheOptions keys"):
        NitscheOptions.from_dict({"degree": 2, "friction_solver": "auto"})


# --- check_supported --------------------------------------------------------------------------

SUPPORTED = {
    "paper": hybrid.paper_case("T2-09"),
    "full-model": hybrid.paper_case("T2-12", angle=30.0),
    "cylinder-friction-force": hybrid.paper_case(
        "T1-02", mu=0.3, profile=Profile("cylinder", 20.0), load={"control": "force", "value": 0.1}),
    "rounded-bonded": hybrid.paper_case("T2-09", mu=math.inf, profile=Profile("rounded", 0.2)),
    "plane-stress": hybrid.PunchCase(block=Material.isotropic(30.0, 0.3, plane="stress")),
}


@pytest.mark.parametrize("case", list(SUPPORTED.values()), ids=list(SUPPORTED))
def test_supported_cases_pass(case):
    assert check_supported(case) is None


@dataclasses.dataclass(frozen=True)
class _PinScene(hybrid.PunchCase):
    """A stand-in for a future scene: a PunchCase with a field verification does not know."""

    pin_radius: float = 0.0


@dataclasses.dataclass(frozen=True)
class _Load(Load):
    tangential: float = 0.0


def _with_load(load):
    case = hybrid.paper_case("T2-09")
    object.__setattr__(case, "load", load)  # what a load history will look like
    return case


UNSUPPORTED = {
    "not-a-case": ({"block": "T2-09"}, "scenes other than hybrid.PunchCase"),
    "load-history-of-loads": (_with_load((Load(value=1e-3), Load(value=2e-3))),
                              "load step 1: Load (not a hybrid.LoadStep)"),
    "force-to-zero": (hybrid.paper_case("T2-07").with_(load=[LoadStep(0.01), LoadStep(0.0)]),
                      "load step 2: force control to a normal load 0 <= 0"),
    "pin-force-to-zero": (hybrid.PinCase(plate=Material.isotropic(30.0, 0.3),
                                         load=[LoadStep(1e-3), LoadStep(0.0)]),
                          "load step 2: force control to a bearing load 0 <= 0"),
    "load-subclass": (_with_load(_Load(value=1e-3, tangential=1e-4)), "load histories"),
    "new-case-field": (_PinScene(block=Material.isotropic(30.0, 0.3), pin_radius=0.5),
                       "case.pin_radius = 0.5"),
}


@pytest.mark.parametrize("obj,missing", list(UNSUPPORTED.values()), ids=list(UNSUPPORTED))
def test_unsupported_cases_are_refused_by_name(obj, missing):
    with pytest.raises(UnsupportedCase, match="verification cannot solve") as info:
        check_supported(obj)
    assert any(missing in m for m in info.value.missing), info.value.missing
    assert isinstance(info.value, ValueError)


def test_a_new_field_at_its_default_is_accepted():
    assert check_supported(_PinScene(block=Material.isotropic(30.0, 0.3))) is None


@pytest.mark.dolfinx
def test_solve_punch_refuses_at_once():
    pytest.importorskip("dolfinx")
    import verification
    verification.solve_punch(hybrid.paper_case("T1-09"), degree=1, level=0)  # imports, compiles
    orthotropic = hybrid.paper_case("T1-09")
    for bad, kwargs, error, match in (
            (_with_load((Load(), Load())), {}, UnsupportedCase, "load"),
            (orthotropic, {"levle": 1}, ValueError, "levle"),
            (orthotropic, {"degree": 2, "mixed": True}, UnsupportedCase,
             "the mixed formulation with an anisotropic block")):
        t0 = time.perf_counter()
        with pytest.raises(error, match=match):
            verification.solve_punch(bad, **{"degree": 1, **kwargs})
        assert time.perf_counter() - t0 < 0.5  # before any mesh or form is built
    pin = hybrid.PinCase(plate=Material.isotropic(30.0, 0.3))
    with pytest.raises(UnsupportedCase, match="the mixed formulation on the pin scene"):
        verification.solve_pin(pin, degree=2, mixed=True)


# --- quiet JIT --------------------------------------------------------------------------------

def test_quiet_jit_drops_the_compiler_info_records(caplog):
    # distutils raises the root logger to INFO and logs the build lines on it
    root = logging.getLogger()
    level = root.level
    with caplog.at_level(logging.DEBUG, logger="ffcx"):
        with quiet_jit():
            root.setLevel(logging.INFO)
            logging.info("running build_ext")
            logging.getLogger("ffcx").info("compiling form")
            logging.warning("a warning stays")
            logging.getLogger("verification.progress").info("verification's own lines stay")
        assert root.level == level
        text = caplog.text
    assert "a warning stays" in text and "verification's own lines stay" in text
    assert "build_ext" not in text and "compiling form" not in text


def test_quiet_jit_lets_everything_through_at_debug(caplog):
    logger = logging.getLogger("verification")
    old = logger.level
    logger.setLevel(logging.DEBUG)
    try:
        with caplog.at_level(logging.INFO), quiet_jit():
            logging.info("running build_ext")
    finally:
        logger.setLevel(old)
    assert "running build_ext" in caplog.text


def _run(args, **env) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "verification", *args], cwd=REPO,
                          env={**os.environ, "PYTHONPATH": str(REPO), **env},
                          capture_output=True, text=True, timeout=600)


@pytest.mark.dolfinx
def test_a_first_solve_prints_no_compiler_lines(tmp_path):
    # a fresh JIT cache compiles every form: none of its build lines reach the terminal
    pytest.importorskip("dolfinx")
    p = _run(["solve", "--case", "T1-09", "--level", "0", "--out", str(tmp_path / "o")],
             XDG_CACHE_HOME=str(tmp_path / "cache"))
    assert p.returncode == 0, p.stderr
    assert list((tmp_path / "cache").rglob("*.so")), "nothing was compiled"
    assert p.stderr == ""
    assert p.stdout.count("\n") == 1 and p.stdout.startswith("T1-09:")


# --- command-line errors ----------------------------------------------------------------------

CLI_ERRORS = {
    "unknown-case": (["--case", "T3-99"], 2, "not a paper case id"),
    "negative-mu": (["--case", "T2-09", "--mu", "-1"], 2, "mu must be >= 0"),
    "missing-json": (["--case", "nothing-here.json"], 2, "no such file"),
    "bad-steps": (["--case", "T2-09", "--steps", "0"], 2, "steps must be"),
    "bad-choice": (["--case", "T2-09", "--degree", "3"], 2, "invalid choice"),
    "mixed-p1": (["--case", "T2-09", "--mixed"], 2, "mixed (Taylor-Hood P2-P1) needs degree 2"),
    "failed-solve": (["--case", "T2-09", "--level", "0", "--theta", "0", "--gamma0", "1000"], 1,
                     "no convergence at load factor 1"),
}


@pytest.mark.dolfinx
@pytest.mark.parametrize("args,code,message", list(CLI_ERRORS.values()), ids=list(CLI_ERRORS))
def test_cli_errors_are_one_line(tmp_path, args, code, message):
    pytest.importorskip("dolfinx")
    p = _run(["solve", *args, "--out", str(tmp_path / "o")])
    assert p.returncode == code
    assert p.stderr.startswith("error: ") and p.stderr.count("\n") == 1, p.stderr
    assert message in p.stderr and "Traceback" not in p.stderr


@pytest.mark.dolfinx
def test_cli_out_that_is_a_file_and_debug_traceback(tmp_path):
    pytest.importorskip("dolfinx")
    f = tmp_path / "file"
    f.write_text("")
    p = _run(["solve", "--case", "T2-09", "--out", str(f)])
    assert p.returncode == 2 and p.stderr == f"error: --out {f}: is a file, not a folder\n"
    p = _run(["solve", "--case", "T3-99", "--out", str(tmp_path), "--debug"])
    assert p.returncode == 2 and "Traceback" in p.stderr
