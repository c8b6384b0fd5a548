"""Strength study (issue 22): the solver's ply strains round a hole against Lekhnitskii, and the
first-ply failure of a pin-loaded joint on the Chang-Scott-Springer curve.

    python -m studies.strength --out DIR [--levels 1 2 3] [--size 1280]   # part 1 (~4 min)
    python -m studies.strength --out DIR --joint [--level 3]              # part 2 (~10 s)
    python -m studies.strength --out DIR --envelope [--level 3]           # part 3 (~1 min)

**Part 1.**
A large plate (``size`` R wide, the pin scene's mesh with the pin's cells held and no contact)
with a hole of radius R = 1, two load cases:

* ``open``: the open hole under a remote tension sigma = 1 along x (uniform traction on the
  free edge x = size/2, the edge x = -size on rollers), against
  :func:`hybrid.theory.hole.open_hole_stress` (infinite plate);
* ``cosine``: Bickley's cosine pressure p0 cos(theta) on the loaded half of the hole (bearing
  stress 1), reacted at x = -size, against :func:`hybrid.theory.hole.cosine_loaded_hole_stress`
  (Lekhnitskii's series, de Jong 1977);

for the T300/5208 laminates [0/45/-45/90]s (quasi-isotropic), [0/90]s and [0/45/-45/0]s. The
ply strains (``Laminate.ply_strains_at`` of the recovered smeared stress) at the
characteristic distance d0 = 0.2 R and 0.5 R round the hole (every 5 deg, the half plane), the
largest error over angles and plies divided by the largest ply strain; the hoop stress on the
edge (off 87-93 deg for the cosine load's kinks). Writes ``strength_holes.csv`` / ``.md``.

The finite plate differs from the infinite one by ~ the nominal stress times R / size (the
remote field's reaction), 1e-3 of the peak for size 1280; the rest is the mesh.

**Part 2** (:func:`joint`): an IM7/8552 quasi-isotropic [0/45/-45/90]s plate (MPa, mm; hole
R = 3 mm, W/D = 4, e/D = 3, a steel pin E = 200 GPa, neat fit, mu = 0.2) under a bearing stress
of 100 MPa; every criterion on the Chang-Scott-Springer characteristic curve with R_ot =
0.5 mm and R_oc = 1.5 mm (illustrative values, not measured for this material), and the
point stress at d0 = 0.5 mm. At neat fit the contact problem is homogeneous in the load (the
bearing study's test), so the stresses are proportional to the load and the first-ply failure
bearing stress is 100 MPa / index exactly. Writes ``strength_joint.csv`` / ``.md`` and
``strength_joint.png`` (the index round the curve, each criterion's critical ply).

**Part 3** (:func:`failure_study`, :func:`envelope_study`): part 2's joint, Tsai-Wu on the
same curve, first-ply failure along the load path (:func:`hybrid.strength.failure_load`)

* for the neat fit and a clearance fit c = :data:`CLEARANCE` R: the failure bearing
  stress, angle, ply and mode, against what scaling the path's end state would say (exact
  at neat fit, not with clearance); the index round the hole per ply at failure
  (``strength_plies.png`` / ``.csv``);
* the bearing-bypass envelope (:data:`ENVELOPE_RATIOS`: 20 bypass/bearing ratios tan(phi),
  phi from -60 to 60 deg; failure bearing stress against the bypass strain S_bp / E_x) by
  exact contact (neat fit and the clearance fit, each timed) beside the cosine-pressure +
  superposition answer of an infinite plate (BJSFM-style,
  :func:`hybrid.strength.superposition_envelope`) (``strength_envelope.png`` / ``.csv``).

Writes ``strength_failure.md`` with the tables and run times.
"""
from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

import hybrid
from hybrid.output import write_atomic, write_csv, write_figure
from hybrid.problem import line_matrix
from hybrid.recovery import stress_at
from hybrid.recovery import polar_stress
from hybrid.scenes.pin_mesh import build_pin_mesh
from hybrid.strength import (CRITERIA, PLY_DATA, CharacteristicCurve, Laminate, Mode,
                             bearing_bypass_envelope, chang_scott_springer, envelope_ratios,
                             failure_load, point_stress, superposition_envelope)
from hybrid.theory.hole import cosine_loaded_hole_stress, open_hole_stress

__all__ = ["LAYUPS", "solve_hole", "compare", "joint_case", "joint", "failure_study",
           "envelope_study", "main"]

LAYUPS = {"[0/45/-45/90]s": (0, 45, -45, 90, 90, -45, 45, 0), "[0/90]s": (0, 90, 90, 0),
          "[0/45/-45/0]s": (0, 45, -45, 0, 0, -45, 45, 0)}
DISTANCES = (0.2, 0.5)


def solve_hole(lam: Laminate, load: str, level: int, size: float = 1280.0):
    """The finite-plate solution: (stress_at callable, hole angles, hole-edge stresses, dofs)."""
    pm = build_pin_mesh(1.0, 0.0, size, size / 2, size, full=False, level=level)
    mesh = pm.mesh
    asm = hybrid.assemble(mesh, [lam.material] * mesh.ncells)
    f = np.zeros(mesh.ndofs)
    hole, th = pm.pairs[:, 1], pm.theta
    if load == "cosine":
        p = np.where(np.abs(th) <= np.pi / 2, 4 / np.pi * np.cos(th), 0.0)
        fn = line_matrix(th) @ p                     # R = 1: arc length = theta
        f[2 * hole], f[2 * hole + 1] = fn * np.cos(th), fn * np.sin(th)
    elif load == "open":
        edge = pm.free_edge
        y = mesh.nodes[edge, 1]
        f[2 * edge] = line_matrix(y) @ np.ones(len(edge))    # sigma = 1 along x
    else:
        raise ValueError(f"unknown load {load!r}")
    pin_nodes = np.unique(np.concatenate([c for c, b in zip(mesh.cells, pm.body) if b == 0]))
    held = np.r_[2 * pin_nodes, 2 * pin_nodes + 1, 2 * pm.reacted_edge, 2 * pm.symmetry_plate + 1]
    u = hybrid.solve_linear(asm.K, f, {int(d): 0.0 for d in held})
    plate = pm.body == 1
    at = lambda q: stress_at(mesh, asm, u, np.atleast_2d(q), plate)
    return at, th, at(mesh.nodes[hole]), mesh.ndofs


def compare(name: str, load: str, level: int, size: float = 1280.0) -> dict:
    """Errors of one laminate, load and level against the infinite plate (module docstring)."""
    lam = Laminate(PLY_DATA["T300/5208"], LAYUPS[name])
    t0 = time.perf_counter()
    fe, th, edge, ndofs = solve_hole(lam, load, level, size)
    wall = time.perf_counter() - t0
    theory = ((lambda q: open_hole_stress(q, lam.material)) if load == "open"
              else (lambda q: cosine_loaded_hole_stress(q, lam.material)))
    row = {"laminate": name, "load": load, "level": level, "dofs": ndofs, "seconds": round(wall, 2)}
    stt_fe = polar_stress(edge, th)[:, 1]
    stt = polar_stress(theory(np.column_stack([np.cos(th), np.sin(th)])), th)[:, 1]
    sel = np.abs(np.degrees(th) - 90.0) > 3.0 if load == "cosine" else np.ones(len(th), bool)
    row["hoop_peak"] = float(np.abs(stt).max())
    row["hoop_err"] = float(np.abs(stt_fe - stt)[sel].max() / np.abs(stt).max())
    deg = np.arange(0.0, 180.1, 5.0)
    t = np.radians(deg)
    inner = (deg > 0) & (deg < 180)
    for d0 in DISTANCES:
        pts = np.column_stack([(1 + d0) * np.cos(t), (1 + d0) * np.sin(t)])
        e_fe, e_th = lam.ply_strains_at(fe, pts), lam.ply_strains_at(theory, pts)
        err = np.abs(e_fe - e_th) / np.abs(e_th).max()
        row[f"ply_strain_err_d{d0:g}"] = float(err.max())
        row[f"ply_strain_err_d{d0:g}_off_axis"] = float(err[inner].max())
    return row


#: part 2's joint: bearing stress (MPa) and the characteristic distances (mm)
JOINT_BEARING, R_OT, R_OC, D0 = 100.0, 0.5, 1.5, 0.5


def joint_case(level: int = 3) -> hybrid.PinCase:
    """Part 2's joint (module docstring)."""
    lam = Laminate(PLY_DATA["IM7/8552"], LAYUPS["[0/45/-45/90]s"])
    return hybrid.PinCase(plate=lam, pin=hybrid.Material.isotropic(200000.0, 0.3, "stress"),
                          radius=3.0, width=24.0, edge_distance=18.0, length=36.0, mu=0.2,
                          mesh={"level": level}, load=hybrid.Load("force", JOINT_BEARING))


def joint(level: int = 3) -> tuple[list, dict]:
    """Rows (one per criterion and method) and the CSS evaluations of part 2."""
    case = joint_case(level)
    res = hybrid.solve_pin(case)
    lam, R = case.laminate, case.radius
    theta = np.arange(-180.0, 180.0, 1.0) if case.full_model else np.arange(0.0, 180.1, 1.0)
    rows, curves = [], {}
    for name in CRITERIA:
        for method, ev in (("CSS curve", chang_scott_springer(res.stress_at, lam, R, R_OT, R_OC, name, theta)),
                           (f"point stress d0 = {D0:g}", point_stress(res.stress_at, lam, name, R, D0, theta))):
            sm = ev.summary()
            rows.append({"criterion": name, "method": method, "index": sm["index"],
                         "failure_bearing_MPa": JOINT_BEARING / sm["index"], "theta": sm["theta"],
                         "ply": sm["ply"], "ply_angle": sm["ply_angle"], "mode": sm["mode"],
                         "css_mode": sm["css_mode"]})
            if method == "CSS curve":
                curves[name] = ev
    return rows, curves


def _joint_report(out: Path, level: int) -> None:
    rows, curves = joint(level)
    write_csv(out / "strength_joint.csv", list(rows[0]), [list(r.values()) for r in rows])
    lines = [f"# First-ply failure of the IM7/8552 [0/45/-45/90]s pin joint (level {level})", "",
             f"Bearing stress {JOINT_BEARING:g} MPa, neat fit, mu = 0.2; CSS curve R_ot = {R_OT:g} mm, "
             f"R_oc = {R_OC:g} mm (illustrative); failure bearing = {JOINT_BEARING:g} MPa / index.", "",
             "| criterion | method | index | failure bearing (MPa) | theta (deg) | ply | mode | CSS mode |",
             "|---|---|---:|---:|---:|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['criterion']} | {r['method']} | {r['index']:.4f} | {r['failure_bearing_MPa']:.1f} | "
                     f"{r['theta']:g} | {r['ply']} ({r['ply_angle']:g} deg) | {r['mode']} | {r['css_mode']} |")
    write_atomic(out / "strength_joint.md", "\n".join(lines) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4))
    for name, ev in curves.items():
        k = ev.critical_ply
        ax.plot(ev.theta, ev.index[:, k], label=f"{name} (critical ply {k}: {ev.angles[k]:g} deg)")
    ax.set_xlabel("theta on the characteristic curve (deg from the bearing direction)")
    ax.set_ylabel(f"failure index (1 / reserve factor)\nat bearing stress {JOINT_BEARING:g} MPa")
    ax.set_title(f"IM7/8552 [0/45/-45/90]s pin joint, neat fit, mu = 0.2, level {level}:\n"
                 f"Chang-Scott-Springer curve R_ot = {R_OT:g} mm, R_oc = {R_OC:g} mm (illustrative)",
                 fontsize=10)
    ax.legend(fontsize=8)
    fig.tight_layout()
    write_figure(fig, out / "strength_joint.png", dpi=120)
    plt.close(fig)


#: part 3: the clearance fit (/ R), the criterion, the envelope's ratios and first load guess (MPa)
CLEARANCE, CRITERION = 0.005, "tsai_wu"
ENVELOPE_RATIOS = tuple(envelope_ratios(20, 60.0))
GUESS = 600.0


def failure_study(level: int = 3) -> tuple[list, dict]:
    """Part 3's failure loads (rows) and the failures (by fit) for the per-ply map."""
    curve = CharacteristicCurve(R_OT, R_OC)
    rows, fails = [], {}
    for fit, c in (("neat", 0.0), (f"clearance {CLEARANCE:g} R", CLEARANCE)):
        case = joint_case(level).with_(clearance=c * 3.0, load=hybrid.Load("force", GUESS))
        t0 = time.perf_counter()
        fl = failure_load(case, CRITERION, curve)
        rows.append({"fit": fit, "seconds": round(time.perf_counter() - t0, 2), **fl.summary(),
                     "end_bearing_stress": fl.end_bearing_stress, "end_index": fl.end_index})
        fails[fit] = fl
    return rows, fails


def envelope_study(level: int = 3) -> dict:
    """Part 3's envelopes: exact contact (neat fit and the clearance fit) and superposition."""
    curve = CharacteristicCurve(R_OT, R_OC)
    base = joint_case(level).with_(load=hybrid.Load("force", GUESS))
    loose = base.with_(clearance=CLEARANCE * base.radius)
    return {"neat": bearing_bypass_envelope(base, ENVELOPE_RATIOS, CRITERION, curve),
            f"clearance {CLEARANCE:g} R": bearing_bypass_envelope(loose, ENVELOPE_RATIOS,
                                                                CRITERION, curve),
            "superposition": superposition_envelope(base.laminate, base.radius, ENVELOPE_RATIOS,
                                                    CRITERION, curve)}


def _failure_report(out: Path, level: int) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    rows, fails = failure_study(level)
    envs = envelope_study(level)
    lam = joint_case(level).laminate
    # the per-ply index map at failure (plies k and n-1-k of the symmetric laminate coincide)
    n = len(lam.angles)
    shown = range(n // 2) if lam.symmetric else range(n)
    fig, axes = plt.subplots(1, len(fails), figsize=(12, 4.4), sharey=True)
    table = []
    for ax, (fit, fl) in zip(axes, fails.items()):
        ev = fl.evaluation
        table += [[fit, fl.bearing_stress, ev.theta[i], ev.r[i]] + list(ev.index[i])
                  for i in range(len(ev.theta))]
        for k in shown:
            ax.plot(ev.theta, ev.index[:, k], label=f"ply {k} ({lam.angles[k]:g} deg)"
                    + (f" = ply {n - 1 - k}" if lam.symmetric else ""))
        ax.plot([fl.theta], [1.0], "k*", ms=12,
                label=f"first failure: {fl.theta:g} deg, ply {fl.ply}, {fl.mode.name.lower()}")
        ax.set_title(f"{fit}: failure at S_b = {fl.bearing_stress:.1f} MPa\n"
                     f"(scaling the path's end state: {fl.proportional_bearing_stress:.1f} MPa)",
                     fontsize=9)
        ax.set_xlabel("theta on the characteristic curve (deg from the bearing direction)")
        ax.legend(fontsize=7)
    axes[0].set_ylabel("Tsai-Wu failure index at the failure load")
    write_csv(out / "strength_plies.csv", ["fit", "failure_bearing_MPa", "theta_deg", "r_mm"]
              + [f"index_ply{k}_{lam.angles[k]:g}deg" for k in range(n)], table)
    fig.suptitle(f"IM7/8552 [0/45/-45/90]s pin joint, mu = 0.2, level {level}: ply failure index "
                 f"round the hole at first-ply failure\n(CSS curve R_ot = {R_OT:g} mm, "
                 f"R_oc = {R_OC:g} mm, illustrative)", fontsize=10)
    fig.tight_layout()
    write_figure(fig, out / "strength_plies.png", dpi=120)
    plt.close(fig)

    write_csv(out / "strength_envelope.csv",
              ["method", "ratio", "bypass_strain", "bypass_MPa", "failure_bearing_MPa",
               "theta_deg", "ply", "mode"],
              [[name, env.ratio[i], env.bypass_strain[i], env.bypass_stress[i],
                env.bearing_stress[i], env.theta[i], env.ply[i], Mode(env.mode[i]).name]
               for name, env in envs.items() for i in range(len(env.ratio))])
    fig, ax = plt.subplots(figsize=(8, 5.5))
    colors = dict(zip(envs, ("C0", "C2", "C3")))
    markers = {Mode.FIBRE_COMPRESSION: "v", Mode.MATRIX_TENSION: "o", Mode.FIBRE_TENSION: "^",
               Mode.MATRIX_COMPRESSION: "D", Mode.SHEAR: "s"}
    for name, env in envs.items():
        label = ("cosine pressure + superposition (infinite plate)" if name == "superposition"
                 else f"exact contact, {name} fit ({env.seconds:.0f} s)")
        ax.plot(1e6 * env.bypass_strain, env.bearing_stress, "--" if name == "superposition" else "-",
                color=colors[name], label=label)
        for mode, marker in markers.items():
            sel = env.mode == int(mode)
            if sel.any():
                ax.plot(1e6 * env.bypass_strain[sel], env.bearing_stress[sel], marker,
                        color=colors[name], mfc="none", ms=6)
    used = {Mode(int(m)) for env in envs.values() for m in env.mode}
    for mode in (m for m in markers if m in used):
        ax.plot([], [], markers[mode], color="k", mfc="none",
                label=f"first-ply mode: {mode.name.lower().replace('_', ' ')}")
    ax.axvline(0.0, color="0.7", lw=0.8)
    ax.set_xlabel("bypass strain S_bp / E_x (microstrain; tension > 0)")
    ax.set_ylabel("first-ply failure bearing stress P / (2R) (MPa)")
    ax.set_title(f"Bearing-bypass envelope, IM7/8552 [0/45/-45/90]s, W/D = 4, e/D = 3, mu = 0.2, "
                 f"level {level}\nTsai-Wu on the CSS curve (R_ot = {R_OT:g}, R_oc = {R_OC:g} mm, "
                 "illustrative), bypass applied with the bearing load", fontsize=9)
    ax.legend(fontsize=8)
    fig.tight_layout()
    write_figure(fig, out / "strength_envelope.png", dpi=120)
    plt.close(fig)

    lines = [f"# First-ply failure along the load path and the bearing-bypass envelope (level {level})", "",
             f"IM7/8552 [0/45/-45/90]s joint of part 2 (mu = 0.2), {CRITERION} on the CSS curve "
             f"R_ot = {R_OT:g} mm, R_oc = {R_OC:g} mm (illustrative).", "",
             "| fit | failure S_b (MPa) | scaling the end state (MPa) | theta | ply | mode | CSS mode | increment | s |",
             "|---|---:|---:|---:|---:|---|---|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['fit']} | {r['bearing_stress']:.2f} | {r['proportional_bearing_stress']:.2f} | "
                     f"{r['theta']:g} | {r['ply']} ({r['ply_angle']:g} deg) | {r['mode']} | {r['css_mode']} | "
                     f"{r['increment']} | {r['seconds']} |")
    lines += ["", "Envelope (20 ratios) wall time: " + ", ".join(
        f"{k} {v.seconds:.1f} s" for k, v in envs.items()), "",
        "| S_bp/S_b | " + " | ".join(f"{k}: S_b (MPa), theta, mode" for k in envs) + " |",
        "|---:|" + "---:|" * len(envs)]
    for i, r in enumerate(ENVELOPE_RATIOS):
        lines.append(f"| {r:.3f} | " + " | ".join(
            f"{env.bearing_stress[i]:.1f}, {env.theta[i]:g} deg, "
            f"{Mode(env.mode[i]).name.lower()}" for env in envs.values()) + " |")
    write_atomic(out / "strength_failure.md", "\n".join(lines) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--levels", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--size", type=float, default=1280.0)
    ap.add_argument("--joint", action="store_true", help="part 2: the pin joint's first-ply failure")
    ap.add_argument("--envelope", action="store_true",
                    help="part 3: failure along the load path and the bearing-bypass envelope")
    ap.add_argument("--level", type=int, default=3, help="part 2's and 3's mesh level")
    args = ap.parse_args(argv)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.envelope:
        _failure_report(args.out, args.level)
        print((args.out / "strength_failure.md").read_text())
        return 0
    if args.joint:
        _joint_report(args.out, args.level)
        print((args.out / "strength_joint.md").read_text())
        return 0
    rows = []
    for load in ("open", "cosine"):
        for name in LAYUPS:
            for level in args.levels:
                rows.append(compare(name, load, level, args.size))
                print(rows[-1], flush=True)
    write_csv(args.out / "strength_holes.csv", list(rows[0]), [list(r.values()) for r in rows])
    lines = [f"# Ply strains round a hole: hybrid (plate {args.size:g} R) against Lekhnitskii's "
             "infinite plate", "",
             "Errors: the largest |difference| over angles (and plies) / the largest value. "
             "Hoop stress on the edge (cosine load: off 87-93 deg); ply strains at r = R + d0 every "
             "5 deg of 0-180, and in brackets without theta = 0 and 180 (the symmetry line y = 0 "
             "is a cell edge, where the recovered stress is one cell's).", "",
             "| load | laminate | level | dofs | s | hoop peak | hoop err | ply strain err d0 = 0.2 R | d0 = 0.5 R |",
             "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['load']} | {r['laminate']} | {r['level']} | {r['dofs']} | {r['seconds']} | "
                     f"{r['hoop_peak']:.4f} | {100 * r['hoop_err']:.2f} % | "
                     f"{100 * r['ply_strain_err_d0.2']:.2f} % ({100 * r['ply_strain_err_d0.2_off_axis']:.2f} %) | "
                     f"{100 * r['ply_strain_err_d0.5']:.2f} % ({100 * r['ply_strain_err_d0.5_off_axis']:.2f} %) |")
    write_atomic(args.out / "strength_holes.md", "\n".join(lines) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
