"""Bearing study of the pin-loaded hole: contact arc and hole-edge stress peaks against the
plate's stiffness, fiber angle, friction and clearance.

    python -m studies.bearing --out DIR [--level 3]
    python -m studies.bearing --out DIR --convergence      # the mesh check behind the level

The default joint (:func:`joint_case`): hole radius R = 1 in a plate of width W = 8 R
(W/D = 4), the free edge e = 6 R from the hole centre (e/D = 3), the reacted edge 12 R behind
it (on rollers); a steel pin (E = 30e6 psi, nu = 0.3) in a neat fit with Coulomb friction
mu = 0.2; bearing stress P / (2 R) = :data:`BEARING_STRESS` = 0.04e6 psi (40 ksi, about a
third of the ~120 ksi bearing strength of a carbon/epoxy quasi-isotropic laminate); plane
stress. Moduli in 10^6 psi. At neat fit the contact problem is homogeneous in the load, so
the normalized results do not depend on the bearing stress; with clearance Delta they depend
on P / (E* Delta) and so on the load level.

Four sweeps (each row: contact half-angle, peak pressure, peak contact shear, peak hoop stress,
the angle of each peak, the hoop stress at theta = 0 and 90 deg, the peak shear-out stress):

(a) the paper's 15 distinct materials (Tables 1-2, ``paper_material`` with the default reading,
    in plane stress) as the plate: orientation 0 puts the paper's 30e6 psi axis 2 (its fiber
    direction) along the load axis x, so E_x = 30, E_y = Ey; orientation 90 puts it across
    the load, E_x = Ey, E_y = 30 (the punch analogue: Ey is the modulus in the loading
    direction). Isotropic rows are one orientation.
(b) a carbon/epoxy-like ply (:data:`PLY`) at 0, 45 and 90 deg (fibers along, diagonal to and
    across the load) and the quasi-isotropic laminate [0/45/-45/90]s from classical
    lamination theory (:func:`laminate_stiffness`, :class:`hybrid.strength.Laminate`), an
    isotropic plate in plane.
(c) friction mu = 0 ... 0.5 at neat fit: the QI laminate, the 0 and 90 deg ply.
(d) clearance 0 ... 2 % of R: the QI laminate, mu = 0 and 0.2.

The stresses are divided by the bearing stress. The peak radial and shear stresses on the hole
edge are the contact multipliers (sigma_rr = -p, tau_rt = -q on the arc, q the shear traction
on the plate along e_theta; zero off the arc): they converge much faster than the stresses
recovered from the elements (``res.hole``), from which the hoop stress is read. :func:`convergence` is the mesh check behind the default level.
Writes ``bearing_*.png`` (panels (a1) against E_y / E_x and (a2) against G_xy of sweep (a),
then (b)-(d)) with the plotted data as CSV and ``bearing.md`` (the table); with
``--convergence`` instead ``convergence.csv`` / ``convergence.md`` and
``default_case_convergence.csv`` (issue 11 item 7: the peak hoop stress of a default pin case
on levels 0-5 with its wall times).
"""
from __future__ import annotations

import argparse
import functools
import math
import os
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

import hybrid
from hybrid import Material, PairState, PinCase, Plane
from hybrid.output import write_atomic, write_csv, write_figure
from hybrid.validate import real
from hybrid.paper.cases import PAPER_ROWS
from hybrid.strength import (Laminate, Ply, engineering_constants, plate_material, ply_stiffness,
                             rotated_stiffness)
from hybrid.theory import contact_modulus

__all__ = ["Ply", "PLY", "QI_LAYUP", "SHEAR_SOFT", "BEARING_STRESS", "MU", "LEVEL", "ply_stiffness",
           "rotated_stiffness", "laminate_stiffness", "hole_distribution", "engineering_constants", "laminate_material",
           "qi_invariant_constants", "plate_constants", "joint_case", "measure", "solve",
           "paper_plates", "materials_study", "layup_plates", "layup_study", "friction_study", "clearance_study",
           "compute", "convergence", "richardson", "default_case_convergence", "convergence_report",
           "table", "plot",
           "main"]

#: bearing stress P / (2 R) of the default joint, 10^6 psi (40 ksi)
BEARING_STRESS = 0.04
#: friction of the default joint (steel on carbon/epoxy)
MU = 0.2
#: the study's mesh level (see :func:`convergence` and the report)
LEVEL = 3
#: the sweeps of (c) and (d)
FRICTIONS = (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)
CLEARANCES_PERCENT = (0.0, 0.25, 0.5, 1.0, 1.5, 2.0)
#: a plate with max(E_x, E_y) / G_xy above this is shear-soft: its hoop stress concentrates in
#: a layer a few degrees wide at theta = 0 or 90 deg that the study's level does not resolve
#: (convergence.md, levels 2 / 3 / 4: peak s_tt 9.07 / 9.67 / 9.96 for T1-11 and 17.4 / 20.2 /
#: 22.4 for T1-13 in orientation 0, shear-out peak 0.31 / 0.37 / 0.43 for T1-13)
SHEAR_SOFT = 100.0
#: the quasi-isotropic laminate [0/45/-45/90]s, the whole stack
QI_LAYUP = (0.0, 45.0, -45.0, 90.0, 90.0, -45.0, 45.0, 0.0)


#: carbon/epoxy-like ply, 10^6 psi (stiffness only: the study needs no strengths)
PLY = Ply(E1=20.0, E2=1.4, G12=0.7, nu12=0.3)


def laminate_stiffness(ply: Ply, angles) -> np.ndarray:
    """In-plane laminate stiffness A / h (3, 3) of a stack of equal plies at ``angles``
    (degrees, the whole stack, bottom to top): :class:`hybrid.strength.Laminate`'s
    ``stiffness`` (the thickness-weighted mean of the plies' Q-bar). The study keeps to
    symmetric stacks (B = 0, no membrane-bending coupling, which the 2D plate neglects)."""
    angles = tuple(angles)
    if not angles:
        raise ValueError("a laminate needs at least one ply angle")
    if tuple(real("ply angle", a) for a in angles) != tuple(real("ply angle", a) for a in angles[::-1]):
        raise ValueError(f"stack {list(angles)} is not symmetric: B != 0 couples membrane "
                         "and bending, which a 2D plate model cannot represent")
    return Laminate(ply, angles).stiffness


def laminate_material(A: np.ndarray, rtol: float = 1e-9) -> Material:
    """The homogeneous plane-stress :class:`hybrid.Material` of an in-plane stiffness A / h
    (:func:`hybrid.strength.plate_material`: isotropic if A is isotropic to ``rtol``, else
    orthotropic in the laminate axes); the study refuses an unbalanced laminate (A16, A26 != 0)."""
    A = np.asarray(A, float)
    if max(abs(A[0, 2]), abs(A[1, 2])) > rtol * np.abs(A).max():
        raise ValueError(f"A16 = {A[0, 2]!r}, A26 = {A[1, 2]!r}: an unbalanced laminate couples "
                         "normal and shear strain; give a balanced one")
    return plate_material(A, rtol)


def qi_invariant_constants(ply: Ply) -> dict:
    """Textbook in-plane constants of any quasi-isotropic laminate of the ply from Tsai and
    Pagano's invariants: U1 = (3 Q11 + 3 Q22 + 2 Q12 + 4 Q66) / 8, U4 = (Q11 + Q22 + 6 Q12
    - 4 Q66) / 8; E = (U1^2 - U4^2) / U1, nu = U4 / U1, G = (U1 - U4) / 2."""
    Q = ply_stiffness(ply)
    Q11, Q12, Q22, Q66 = Q[0, 0], Q[0, 1], Q[1, 1], Q[2, 2]
    U1 = (3 * Q11 + 3 * Q22 + 2 * Q12 + 4 * Q66) / 8
    U4 = (Q11 + Q22 + 6 * Q12 - 4 * Q66) / 8
    return {"E": (U1 * U1 - U4 * U4) / U1, "nu": U4 / U1, "G": 0.5 * (U1 - U4)}


def plate_constants(m: Material) -> dict:
    """Apparent in-plane constants of a material in the global axes (x = the load axis)."""
    return engineering_constants(m.stiffness)


# --- the joint -------------------------------------------------------------------------------

def joint_case(plate: Material, mu: float = MU, clearance_percent: float = 0.0,
               level: int = LEVEL, bearing: float = BEARING_STRESS) -> PinCase:
    """The default joint (module docstring) with ``plate``, friction ``mu`` and a radial
    clearance of ``clearance_percent`` % of R."""
    return PinCase(plate=plate, mu=mu, clearance=clearance_percent / 100.0, width=8.0,
                   edge_distance=6.0, length=12.0, mesh={"level": level},
                   load=hybrid.Load("force", bearing))


def measure(res: hybrid.PinResult) -> dict:
    """The study's numbers of one solve (stresses / bearing stress, angles in degrees from the
    bearing direction, in (-180, 180]):

    * ``half_angle`` and its ``half_angle_bounds`` (last closed, first open pair);
      ``stick_angle``: the largest |theta| of a sticking pair (0 if none sticks);
    * ``p_max`` / ``p_theta``: the peak contact pressure (= -sigma_rr) and where;
    * ``trt_max`` / ``trt_theta``: the hole edge's shear stress tau_rt of largest magnitude on
      the contact arc, signed, and where (tau_rt = -q, q the contact shear traction on the
      plate along e_theta: the plate's outward normal there is -e_r);
    * ``stt_max`` / ``stt_theta``: the peak hoop stress (recovered, ``res.hole``) and where;
      ``stt_0`` at the bearing point, ``stt_90`` the larger of theta = +-90 deg (the net
      section's ends);
    * ``shear_out_max`` / ``shear_out_x``: the largest |tau_xy| on the shear-out lines
      y = +-R, 0 < x < e, and its x / R;
    * ``slip_over_R``: the largest relative tangential displacement of a closed pair / R.
    """
    R = res.case.radius
    th = res.tractions["theta"]
    p, q = res.tractions["p"], res.tractions["q"]
    ip, iq = int(np.argmax(p)), int(np.argmax(np.abs(q)))
    hole = res.hole
    it = int(np.argmax(hole.sigma_tt))
    at = lambda deg: np.isclose(th, deg, atol=1e-9)
    lines = [R] + ([-R] if res.pin_mesh.full else [])
    xs = np.linspace(0.0, res.case.edge_distance, 201)[1:-1]
    tau = np.array([res.stress_at(np.column_stack([xs, np.full_like(xs, y)]))[:, 2] for y in lines])
    tau = np.abs(tau).max(axis=0) / res.bearing_stress
    pm = res.pin_mesh
    du = res.u.reshape(-1, 2)
    rel = du[pm.pairs[:, 0]] - du[pm.pairs[:, 1]]
    closed = np.array([s is not PairState.OPEN for s in res.pair_states])
    slip = np.abs((rel * res.problem.interface.tangent).sum(1))[closed].max() / R
    stick = np.array([s is PairState.STICK for s in res.pair_states])
    return {"half_angle": res.contact_half_angle,
            "stick_angle": float(np.abs(th[stick]).max()) if stick.any() else 0.0,
            "half_angle_bounds": res.contact_half_angle_bounds,
            "arc": res.contact_arc,
            "p_max": float(p[ip]), "p_theta": float(th[ip]),
            "trt_max": float(-q[iq]), "trt_theta": float(th[iq]),
            "stt_max": float(hole.sigma_tt[it]), "stt_theta": float(th[it]),
            "stt_0": float(hole.sigma_tt[at(0.0)][0]),
            "stt_90": float(hole.sigma_tt[at(90.0) | at(-90.0)].max()),
            "shear_out_max": float(tau.max()), "shear_out_x": float(xs[np.argmax(tau)] / R),
            "slip_over_R": float(slip), "full_model": bool(pm.full)}


def solve(case: PinCase, keep_hole: bool = False) -> dict:
    """Solve ``case`` and :func:`measure` it; ``time_s`` the wall time of the solve; with
    ``keep_hole`` the hole-edge distributions too (``hole``: theta in (-180, 180], sorted)."""
    t0 = time.perf_counter()
    res = hybrid.solve_pin(case)
    out = measure(res)
    out["time_s"] = time.perf_counter() - t0
    if keep_hole:
        out["hole"] = hole_distribution(res)
    return out


def hole_distribution(res: hybrid.PinResult) -> dict:
    """Round the whole hole, theta ascending: the full model's own angles, in (-180, 180], or
    the half model mirrored (sigma_rr, sigma_tt even, tau_rt odd), in [-180, 180] with both
    ends: ``sigma_rr`` = -p and ``tau_rt`` = -q from the contact multipliers (zero off the
    arc), ``sigma_tt`` recovered (``res.hole``); / bearing stress."""
    th = res.tractions["theta"]
    cols = {"sigma_rr": -res.tractions["p"], "tau_rt": -res.tractions["q"],
            "sigma_tt": res.hole.sigma_tt}
    if res.pin_mesh.full:
        order = np.argsort(th, kind="stable")
        return {"theta": th[order], **{k: v[order] for k, v in cols.items()}}
    sign = {"sigma_rr": 1.0, "tau_rt": -1.0, "sigma_tt": 1.0}
    return {"theta": np.r_[-th[:0:-1], th],
            **{k: np.r_[sign[k] * v[:0:-1], v] for k, v in cols.items()}}


@functools.lru_cache(maxsize=None)
def _joint(plate: Material, mu: float, clearance_percent: float, level: int) -> dict:
    """:func:`solve` of a default joint, once per argument set (the sweeps share joints)."""
    return solve(joint_case(plate, mu, clearance_percent, level), keep_hole=True)


def _row(label: str, series: str, plate: Material, mu: float, clearance_percent: float,
         level: int, keep_hole: bool = False) -> dict:
    solved = _joint(plate, mu, clearance_percent, level)
    k = plate_constants(plate)
    return {"label": label, "series": series, "E_x": k["E_x"], "E_y": k["E_y"], "G_xy": k["G_xy"],
            "nu_xy": k["nu_xy"], "Ey_over_Ex": k["E_y"] / k["E_x"], "mu": mu,
            "clearance_percent": clearance_percent,
            **{key: v for key, v in solved.items() if keep_hole or key != "hole"}}


# --- the sweeps -----------------------------------------------------------------------------

def paper_plates() -> list[tuple[str, str, Material]]:
    """(ids, series, plane-stress plate) for each distinct material of the paper's Tables 1-2
    (rows that differ only in mu share a material): isotropic rows once (series "isotropic"),
    orthotropic rows in orientation 0 (series "axis 2 along the load") and 90 ("axis 2 across
    the load")."""
    groups: dict = {}
    for rid, row in PAPER_ROWS.items():
        groups.setdefault((row.isotropic, row.Ey, row.G, row.nu), []).append(rid)
    out = []
    for (iso, Ey, G, nu), ids in groups.items():
        label = "/".join(ids)
        for angle in ((0.0,) if iso else (0.0, 90.0)):
            m = hybrid.paper_material(Ey, G, nu, iso, angle=angle)
            series = "isotropic" if iso else f"orientation {angle:g}"
            out.append((label, series, replace(m, plane=Plane.STRESS)))
    return out


def materials_study(level: int = LEVEL, mu: float = MU) -> list[dict]:
    """(a): the default joint with each of :func:`paper_plates`."""
    return [_row(label, series, m, mu, 0.0, level) for label, series, m in paper_plates()]


def layup_plates() -> list[tuple[str, Material]]:
    """(b): the ply at 0, 45, 90 deg and the QI laminate."""
    plates = [(f"ply {a:g} deg", PLY.material(a)) for a in (0.0, 45.0, 90.0)]
    return plates + [("[0/45/-45/90]s", laminate_material(laminate_stiffness(PLY, QI_LAYUP)))]


def layup_study(level: int = LEVEL, mu: float = MU) -> list[dict]:
    """(b): the default joint with each of :func:`layup_plates`, with the hole distributions."""
    return [_row(label, "layup", m, mu, 0.0, level, keep_hole=True) for label, m in layup_plates()]


def friction_study(level: int = LEVEL, mus=FRICTIONS) -> list[dict]:
    """(c): neat fit, mu swept, for the QI laminate and the 0 and 90 deg ply."""
    plates = dict(layup_plates())
    return [_row(name, name, plates[name], mu, 0.0, level)
            for name in ("[0/45/-45/90]s", "ply 0 deg", "ply 90 deg") for mu in mus]


def clearance_study(level: int = LEVEL, clearances=CLEARANCES_PERCENT, mus=(0.0, MU)) -> list[dict]:
    """(d): the QI laminate, clearance swept (% of R) at each mu; ``load_parameter`` is
    P / (E* Delta) with E* the plane-stress contact modulus of pin and plate."""
    qi = dict(layup_plates())["[0/45/-45/90]s"]
    e_star = contact_modulus(qi, hybrid.scenes.pin.steel())
    rows = []
    for mu in mus:
        for c in clearances:
            row = _row("[0/45/-45/90]s", f"mu = {mu:g}", qi, mu, c, level)
            P = 2.0 * BEARING_STRESS
            row["load_parameter"] = P / (e_star * c / 100.0) if c > 0 else math.inf
            rows.append(row)
    return rows


def compute(level: int = LEVEL) -> dict:
    """All four sweeps on mesh ``level``."""
    return {"level": level, "materials": materials_study(level), "layups": layup_study(level),
            "friction": friction_study(level), "clearance": clearance_study(level)}


# --- mesh convergence -----------------------------------------------------------------------

#: the quantities whose convergence decides the level
CONVERGED = ("half_angle", "p_max", "trt_max", "stt_max", "stt_0", "stt_90", "shear_out_max")


def richardson(values) -> tuple[float, float]:
    """(observed order, extrapolated value) from three values on meshes halved twice; (nan,
    nan) if the differences do not shrink monotonically (not in the asymptotic range)."""
    f1, f2, f3 = (float(v) for v in values)
    d1, d2 = f2 - f1, f3 - f2
    if d1 == 0.0 or d2 == 0.0 or d1 * d2 < 0.0 or abs(d2) >= abs(d1):
        return math.nan, math.nan
    order = math.log2(d1 / d2)
    return order, f3 + d2 / (2.0 ** order - 1.0)


def convergence(levels=(1, 2, 3, 4)) -> list[dict]:
    """The reported quantities of representative joints on each of ``levels``: the QI laminate
    and the 0 and 90 deg ply at neat fit, the QI laminate with 1 % clearance (mu = 0.2 and 0),
    and the two shear-softest of the paper's plates (:data:`SHEAR_SOFT`)."""
    plates = {name: m for name, m in layup_plates()}
    plates |= {f"{label} {series}": m for label, series, m in paper_plates()}
    cases = [("[0/45/-45/90]s", MU, 0.0), ("ply 0 deg", MU, 0.0), ("ply 90 deg", MU, 0.0),
             ("[0/45/-45/90]s", MU, 1.0), ("[0/45/-45/90]s", 0.0, 1.0),
             ("T1-11/T2-13 orientation 0", MU, 0.0), ("T1-13/T2-14 orientation 0", MU, 0.0)]
    return [_row(name, f"level {lv}", plates[name], mu, c, lv) | {"level": lv}
            for name, mu, c in cases for lv in levels]


def default_case_convergence(levels=(0, 1, 2, 3, 4, 5), repeats: int = 3) -> list[dict]:
    """Issue 11 item 7: the peak hoop stress of a default pin case (``PinCase`` defaults, the
    QI plate) on each level, with ``repeats`` wall times of the solve (one on level 5: 1.4M
    dofs, ~100 s and 5 GB)."""
    qi = dict(layup_plates())["[0/45/-45/90]s"]
    rows = []
    for lv in levels:
        case = PinCase(plate=qi, mesh={"level": lv})
        times, res = [], None
        for _ in range(repeats if lv < 5 else 1):
            t0 = time.perf_counter()
            res = hybrid.solve_pin(case)
            times.append(time.perf_counter() - t0)
            row = {"level": lv, "dofs": int(res.u.size), "stt_max": float(res.hole.sigma_tt.max())}
        rows.append(row | {"times_s": times, "load_average": os.getloadavg()})
    return rows


# --- output -----------------------------------------------------------------------------------

COLUMNS = [("label", "plate"), ("series", "series"), ("E_x", "E_x"), ("E_y", "E_y"),
           ("G_xy", "G_xy"), ("mu", "mu"), ("clearance_percent", "Delta/R %"),
           ("half_angle", "half-angle deg"), ("arc", "arc deg"), ("stick_angle", "stick to deg"), ("p_max", "p_max"), ("p_theta", "at deg"),
           ("trt_max", "tau_rt max"), ("trt_theta", "at deg"), ("stt_max", "s_tt max"),
           ("stt_theta", "at deg"), ("stt_0", "s_tt(0)"), ("stt_90", "s_tt(90)"),
           ("shear_out_max", "shear-out max"), ("shear_out_x", "at x/R"),
           ("slip_over_R", "slip/R")]


def _fmt(v) -> str:
    if isinstance(v, str):
        return v
    if isinstance(v, tuple):
        return " .. ".join(f"{x:.1f}" for x in v)
    if isinstance(v, float) and abs(v) >= 1e3:
        return f"{v:.3g}"
    return f"{v:.4g}" if isinstance(v, float) and abs(v) < 1e-2 and v != 0.0 else (
        f"{v:.3f}" if isinstance(v, float) else str(v))


def table(data: dict) -> str:
    """The Markdown table of all four sweeps."""
    head = "| " + " | ".join(h for _, h in COLUMNS) + " |"
    rule = "|" + "|".join("---" if k in ("label", "series") else "---:" for k, _ in COLUMNS) + "|"
    out = [f"# Bearing study (mesh level {data['level']})", "",
           "Stresses / bearing stress P/(2R); angles in degrees from the bearing direction; "
           "moduli 10^6 psi (x = the load axis). p_max: peak contact pressure (= -sigma_rr); "
           "tau_rt max: the hole edge's shear stress of largest magnitude (signed); s_tt: hoop stress at "
           "the hole edge; shear-out max: largest |tau_xy| on y = +-R, 0 < x < e. Default joint: "
           f"W/D = 4, e/D = 3, steel pin, neat fit, mu = {MU}, bearing stress "
           f"{BEARING_STRESS * 1e3:g} ksi.", ""]
    titles = {"materials": "(a) the paper's materials as the plate",
              "layups": "(b) ply angle and the quasi-isotropic laminate",
              "friction": "(c) friction, neat fit", "clearance": "(d) clearance (QI laminate)"}
    for key, title in titles.items():
        out += [f"## {title}", "", head, rule]
        out += ["| " + " | ".join(_fmt(r[k]) + (" (s)" if k == "label" and _shear_soft(r) else "")
                                  for k, _ in COLUMNS) + " |" for r in data[key]]
        out.append("")
    out += [f"(s): shear-soft, max(E_x, E_y) / G_xy > {SHEAR_SOFT:g}: the peak hoop and shear-out "
            "stresses concentrate in a layer a few degrees wide that this mesh does not resolve; "
            "they still grow with refinement (convergence.md), so read them as lower bounds.", ""]
    return "\n".join(out)


def _shear_soft(row: dict) -> bool:
    return max(row["E_x"], row["E_y"]) / row["G_xy"] > SHEAR_SOFT


def _csv(path: Path, rows: list[dict], keys) -> None:
    write_csv(path, keys, [[f"{r[k]:.7g}" if isinstance(r[k], float) else r[k] for k in keys]
                           for r in rows])


PANELS = [("half_angle", "contact half-angle (deg)"), ("p_max", r"peak pressure $p/\sigma_b$"),
          ("trt_max", r"peak contact shear $|\tau_{r\theta}|/\sigma_b$"),
          ("stt_max", r"peak hoop stress $\sigma_{\theta\theta}/\sigma_b$"),
          ("stt_0", r"hoop stress at $\theta=0$, $/\sigma_b$"),
          ("shear_out_max", r"peak shear-out $|\tau_{xy}|/\sigma_b$")]
CSV_KEYS = ["label", "series", "E_x", "E_y", "G_xy", "nu_xy", "mu", "clearance_percent",
            "half_angle", "stick_angle", "p_max", "p_theta", "trt_max", "trt_theta", "stt_max", "stt_theta", "stt_0",
            "stt_90", "shear_out_max", "shear_out_x", "slip_over_R", "time_s"]


def _panels(plt, title: str):
    fig, axes = plt.subplots(2, 3, figsize=(11, 6.2))
    fig.suptitle(title, fontsize=10)
    return fig, axes.ravel()


def _load_parameter_at(data: dict, clearance_percent: float) -> float:
    return next(r["load_parameter"] for r in data["clearance"]
                if r["clearance_percent"] == clearance_percent)


def plot(data: dict, out: Path) -> list[Path]:
    """The figures, their CSV files and the Markdown table in ``out``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    paths = []

    def save(fig, name):
        fig.tight_layout()
        paths.append(out / name)
        write_figure(fig, paths[-1], dpi=110)
        plt.close(fig)

    # (a) against E_y / E_x (G = 0.7) and against G
    mats = data["materials"]
    ortho = [r for r in mats if r["series"] != "isotropic"]
    fig, axes = _panels(plt, f"(a1) paper's orthotropic materials, G = 0.7e6 psi; default joint "
                             f"(neat fit, mu = {MU}, steel pin)")
    for series, style, name in (("orientation 0", "o-", r"$E_x$ = 30 (axis 2 along the load)"),
                                ("orientation 90", "s--", r"$E_y$ = 30 (axis 2 across the load)")):
        rows = sorted((r for r in ortho if r["series"] == series and r["G_xy"] == 0.7),
                      key=lambda r: r["Ey_over_Ex"])
        for ax, (key, lab) in zip(axes, PANELS):
            v = [abs(r[key]) if key == "trt_max" else r[key] for r in rows]
            ax.semilogx([r["Ey_over_Ex"] for r in rows], v, style, ms=4, label=name)
            ax.set_xlabel(r"$E_y/E_x$ (x = load axis)")
            ax.set_ylabel(lab)
    axes[0].legend(fontsize=8, frameon=False)
    save(fig, "bearing_materials.png")
    _csv(out / "bearing_materials.csv", mats, CSV_KEYS + ["Ey_over_Ex"])

    fig, axes = _panels(plt, "(a2) shear modulus: paper's materials with equal $E$ and different $G$")
    for (Ey, color) in ((18.0, "C0"), (6.0, "C1"), (1.68, "C2")):
        for series, style in (("orientation 0", "o-"), ("orientation 90", "s--")):
            E_of = (lambda r: r["E_y"]) if series == "orientation 0" else (lambda r: r["E_x"])
            rows = sorted((r for r in ortho if r["series"] == series and abs(E_of(r) - Ey) < 1e-9),
                          key=lambda r: r["G_xy"])
            if len(rows) < 2:
                continue
            lab = (f"$E_y$ = {Ey:g}, $E_x$ = 30" if series == "orientation 0"
                   else f"$E_x$ = {Ey:g}, $E_y$ = 30")
            for ax, (key, ylab) in zip(axes, PANELS):
                v = [abs(r[key]) if key == "trt_max" else r[key] for r in rows]
                ax.semilogx([r["G_xy"] for r in rows], v, style, color=color, ms=4, label=lab)
                ax.set_xlabel(r"$G_{xy}$ ($10^6$ psi)")
                ax.set_ylabel(ylab)
    axes[1].legend(fontsize=7, frameon=False, loc="upper right")   # the empty corner
    save(fig, "bearing_shear_modulus.png")

    # (b) hole-edge distributions of the four layups
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8), sharex=True)
    rows_csv = []
    for r, color in zip(data["layups"], ("C0", "C1", "C2", "k")):
        h = r["hole"]
        for ax, key, lab in zip(axes, ("sigma_rr", "tau_rt", "sigma_tt"),
                                (r"$\sigma_{rr}/\sigma_b$", r"$\tau_{r\theta}/\sigma_b$",
                                 r"$\sigma_{\theta\theta}/\sigma_b$")):
            ax.plot(h["theta"], h[key], "-", color=color, lw=1.2, label=r["label"])
            ax.set_ylabel(lab)
            ax.set_xlabel(r"$\theta$ (deg from the bearing direction)")
        rows_csv += [[r["label"], t, a, b, c] for t, a, b, c in
                     zip(h["theta"], h["sigma_rr"], h["tau_rt"], h["sigma_tt"])]
    for ax in axes:
        ax.set_xlim(-180, 180)
        ax.set_xticks(range(-180, 181, 60))
        ax.axhline(0.0, color="0.7", lw=0.6)
    axes[0].legend(fontsize=8, frameon=False)
    fig.suptitle(f"(b) hole edge, carbon/epoxy ply (E1 = {PLY.E1:g}, E2 = {PLY.E2:g}, "
                 f"G12 = {PLY.G12:g}e6 psi) at 0/45/90 deg and [0/45/-45/90]s; mu = {MU}, neat fit",
                 fontsize=10)
    save(fig, "bearing_layups.png")
    _csv(out / "bearing_layups.csv", data["layups"], CSV_KEYS)
    _csv(out / "bearing_layups_hole.csv", [dict(zip(
        ("label", "theta", "sigma_rr", "tau_rt", "sigma_tt"), r)) for r in rows_csv],
        ("label", "theta", "sigma_rr", "tau_rt", "sigma_tt"))

    # (c) friction, (d) clearance
    for key, xkey, xlab, name, title in (
            ("friction", "mu", r"friction coefficient $\mu$", "bearing_friction.png",
             "(c) friction, neat fit"),
            ("clearance", "clearance_percent", r"radial clearance $\Delta/R$ (%)",
             "bearing_clearance.png",
             f"(d) clearance, [0/45/-45/90]s, bearing stress {BEARING_STRESS * 1e3:g} ksi: "
             f"$P/(E^*\\Delta)$ = {_load_parameter_at(data, 1.0):.3g} at $\\Delta$ = 1 % R")):
        rows = data[key]
        fig, axes = _panels(plt, title)
        for series, style in zip(dict.fromkeys(r["series"] for r in rows), ("o-", "s--", "^:")):
            sel = [r for r in rows if r["series"] == series]
            for ax, (k, lab) in zip(axes, PANELS):
                v = [abs(r[k]) if k == "trt_max" else r[k] for r in sel]
                ax.plot([r[xkey] for r in sel], v, style, ms=4, label=series)
                ax.set_xlabel(xlab)
                ax.set_ylabel(lab)
        axes[0].legend(fontsize=8, frameon=False)
        save(fig, name)
        _csv(out / name.replace(".png", ".csv"), rows,
             CSV_KEYS + (["load_parameter"] if key == "clearance" else []))

    write_atomic(out / "bearing.md", table(data) + "\n")
    paths.append(out / "bearing.md")
    return paths


def convergence_report(rows: list[dict], default_rows: list[dict], out: Path) -> list[Path]:
    """``convergence.csv``/``.md``: each quantity per level with the Richardson estimate from
    the three finest levels, and the default case's hoop stress with its timings."""
    out.mkdir(parents=True, exist_ok=True)
    keys = ["label", "mu", "clearance_percent", "level"] + list(CONVERGED) + ["time_s"]
    _csv(out / "convergence.csv", rows, keys)
    levels = sorted({r["level"] for r in rows})
    lines = ["# Mesh convergence of the reported quantities", "",
             f"The default joint (neat fit unless Delta/R > 0) on levels {levels}; Richardson: "
             "extrapolation from the three finest levels (observed order in brackets; '-' where "
             "the differences do not shrink monotonically).", ""]
    groups: dict = {}
    for r in rows:
        groups.setdefault((r["label"], r["mu"], r["clearance_percent"]), []).append(r)
    lines += ["| plate | mu | Delta/R % | quantity | " + " | ".join(
        f"level {r['level']}" for r in next(iter(groups.values()))) + " | Richardson |",
        "|---|---:|---:|---|" + "---:|" * (len(next(iter(groups.values()))) + 1)]
    for (label, mu, c), rs in groups.items():
        for q in CONVERGED:
            vals = [r[q] for r in rs]
            order, est = richardson(vals[-3:])
            rich = "-" if math.isnan(est) else f"{est:.4f} ({order:.2f})"
            lines.append(f"| {label} | {mu:g} | {c:g} | {q} | "
                         + " | ".join(f"{v:.4f}" for v in vals) + f" | {rich} |")
    lines += ["", "## Default pin case (PinCase defaults, QI plate): peak hoop stress", "",
              "| level | dofs | s_tt max | wall times (s) | load average (1, 5, 15 min) |",
              "|---:|---:|---:|---|---|"]
    for r in default_rows:
        lines.append(f"| {r['level']} | {r['dofs']} | {r['stt_max']:.5f} | "
                     + ", ".join(f"{t:.2f}" for t in r["times_s"]) + " | "
                     + ", ".join(f"{v:.2f}" for v in r["load_average"]) + " |")
    order, est = richardson([r["stt_max"] for r in default_rows[-3:]])
    if not math.isnan(est):
        lines += ["", f"Richardson estimate {est:.5f} (order {order:.2f}); error per level: "
                  + ", ".join(f"{r['level']}: {100 * (r['stt_max'] / est - 1):+.2f} %"
                              for r in default_rows)]
    write_atomic(out / "convergence.md", "\n".join(lines) + "\n")
    _csv(out / "default_case_convergence.csv",
         [r | {"times_s": " ".join(f"{t:.3f}" for t in r["times_s"]),
               "load_average": " ".join(f"{v:.2f}" for v in r["load_average"])} for r in default_rows],
         ["level", "dofs", "stt_max", "times_s", "load_average"])
    return [out / "convergence.csv", out / "convergence.md", out / "default_case_convergence.csv"]


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m studies.bearing", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("studies_output/bearing"))
    p.add_argument("--level", type=int, default=LEVEL)
    p.add_argument("--convergence", action="store_true",
                   help="run the mesh convergence check instead of the study (levels 0-5, "
                        "~8 min, ~10 GB)")
    args = p.parse_args(argv)
    paths = (convergence_report(convergence(), default_case_convergence(), args.out)
             if args.convergence else plot(compute(args.level), args.out))
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
