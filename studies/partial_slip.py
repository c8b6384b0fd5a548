"""Partial slip of a cylinder with the punch scene, against the plane closed forms.

    python -m studies.partial_slip --out DIR [--level 3]

A rigid cylinder (the punch 1000x stiffer than the block, face radius R = 20 w) on a nearly
incompressible block (nu = 0.4999): Dundurs' beta is ~1e-4, so normal and tangential fields
uncouple as in the Cattaneo-Mindlin solution. Pressed to a Hertz half-width a = w/2, then:

* Cattaneo-Mindlin: a tangential load Q = 0.3, 0.6, 0.9 mu P: stick-zone half-width against
  ``a sqrt(1 - Q/(mu P))`` and the shear traction against the closed form;
* Mindlin-Deresiewicz: +-Q* cycles: the Q-delta hysteresis loop (delta in excess of the
  stuck compliance) and the energy per cycle against the closed form;
* Spence: a stiff cylinder pressed with friction into a compressible block (beta = 0.286):
  the stick fraction c/a during the loading against the exact coupled result and Goodman's
  approximation.

Writes ``partial_slip_shear.png``, ``fretting_loop.png`` and the plotted data as CSV. The
figure module :func:`compute` exposes every number the tests check.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
from scipy.integrate import trapezoid

import hybrid
from hybrid import LoadStep, Material, PairState
from hybrid.output import write_csv, write_figure
from hybrid.theory.partial_slip import (cattaneo_stick_ratio, cattaneo_tractions, contact_modulus,
                                        dundurs_beta, fretting_energy, fretting_loop,
                                        goodman_stick_ratio, hertz_contact, spence_stick_ratio)

__all__ = ["RIGID", "INCOMPRESSIBLE", "RADIUS", "MU", "cylinder_case", "stick_bracket",
           "contact_bracket", "cattaneo", "fretting", "loop_energies", "spence", "compute",
           "case_label", "plot", "main"]

RIGID = Material.isotropic(30000.0, 0.3)
INCOMPRESSIBLE = Material.isotropic(30.0, 0.4999)
RADIUS = 20.0
MU = 0.5
HALF_WIDTH = 0.5          # Hertz half-width a / w


def cylinder_case(level: int, mu: float = MU, block: Material = INCOMPRESSIBLE,
                  punch: Material = RIGID) -> tuple[hybrid.PunchCase, float]:
    """The cylinder case on mesh ``level`` and the average face pressure that gives the
    Hertz half-width a = w / 2 (full model: face width 2 w)."""
    e_star = contact_modulus(punch, block)
    P = HALF_WIDTH ** 2 * np.pi * e_star / (4 * RADIUS)      # Hertz: a^2 = 4 P R / (pi E*)
    case = hybrid.PunchCase(block=block, punch=punch, mu=mu, mesh={"level": level},
                            profile={"kind": "cylinder", "radius": RADIUS},
                            geometry={"model": "full"})
    return case, P / 2.0


def stick_bracket(step) -> tuple[float, float]:
    """(largest |x| of a sticking pair, smallest |x| beyond it of a pair that does not stick),
    in x/w: the stick-zone edge lies between them."""
    return _bracket(step, lambda s: s is PairState.STICK)


def contact_bracket(step) -> tuple[float, float]:
    """(largest |x| of a closed pair, smallest |x| beyond it of an open pair), in x/w."""
    return _bracket(step, lambda s: s is not PairState.OPEN)


def _bracket(step, inside) -> tuple[float, float]:
    x = np.abs(step.x)
    ins = np.array([inside(s) for s in step.pair_states])
    inner = x[ins].max() if ins.any() else 0.0
    beyond = x[~ins & (x > inner)]
    return float(inner), float(beyond.min()) if len(beyond) else float("inf")


def cattaneo(level: int = 3, ratios=(0.3, 0.6, 0.9)) -> dict:
    """FE stick zones and shear tractions after P then Q = ratio mu P, with the closed forms."""
    case, pav = cylinder_case(level)
    P = 2.0 * pav
    e_star = contact_modulus(case.punch, case.block)
    a = hertz_contact(P, RADIUS, e_star)[0]
    out = {"a": a, "beta": dundurs_beta(case.punch, case.block), "rows": []}
    for ratio in ratios:
        res = hybrid.solve_punch(case.with_(load=[LoadStep(pav), LoadStep(pav, ratio * MU * pav)]))
        st = res.steps[-1]
        Q = st.platen_force[0]
        p_ref, q_ref = cattaneo_tractions(st.x, P, Q, MU, a)
        inside = np.abs(st.x) < 0.9 * a                  # away from the contact edges
        out["rows"].append({
            "ratio": ratio, "P": P, "Q": Q, "c_closed_form": a * cattaneo_stick_ratio(P, Q, MU),
            "stick_bracket": stick_bracket(st), "x": st.x, "q_fe": st.t_t, "q_closed_form": q_ref,
            "p_fe": -st.t_n, "p_closed_form": p_ref,
            "q_error": float(np.abs(st.t_t - q_ref)[inside].max() / (MU * p_ref.max())),
            "increments": res.stats["increments"]})
    return out


def loop_energies(res, first_step: int = 2) -> np.ndarray:
    """Area of the (u_x, F_x) loop of each full cycle: load steps first_step + 2k and
    first_step + 2k + 1 (the path rows of those steps and the row before them)."""
    ux, Fx = res.load_path[:, 0], res.load_path[:, 2]
    out = []
    for k in range((len(res.steps) - first_step) // 2):
        rows = np.flatnonzero(np.isin(res.path_step, (first_step + 2 * k, first_step + 2 * k + 1)))
        rows = np.r_[rows[0] - 1, rows]
        out.append(trapezoid(Fx[rows], ux[rows]))
    return np.abs(np.array(out))


def fretting(level: int = 3, ratio: float = 0.6, cycles: int = 3) -> dict:
    """Q between +-ratio mu P for ``cycles`` cycles after P and Q*: loop energies and the loop
    against the closed form."""
    case, pav = cylinder_case(level)
    P = 2.0 * pav
    q = ratio * MU * pav
    hist = [LoadStep(pav), LoadStep(pav, q)] + [LoadStep(pav, s * q) for _ in range(cycles)
                                                for s in (-1.0, 1.0)]
    res = hybrid.solve_punch(case.with_(load=hist))
    e_star = contact_modulus(case.punch, case.block)
    Qstar = 2.0 * q
    W = loop_energies(res)
    # stuck compliance from the first increment of the tangential step (all pairs stick)
    rows = np.flatnonzero(res.path_step == 1)
    start = rows[0] - 1
    C = (res.load_path[rows[0], 0] - res.load_path[start, 0]) / (res.load_path[rows[0], 2]
                                                                   - res.load_path[start, 2])
    last = np.flatnonzero(np.isin(res.path_step, (len(res.steps) - 2, len(res.steps) - 1)))
    last = np.r_[last[0] - 1, last]
    ux, Fx = res.load_path[last, 0], res.load_path[last, 2]
    slip = ux - C * Fx
    tips = slip[[0, np.argmin(Fx)]]                      # at +Q* and -Q*
    slip = slip - tips.mean()                           # the closed form is centred so
    Qc, dc = fretting_loop(Qstar, P, MU, e_star)
    # the hybrid loop against the closed form on each branch (unloading, then reloading)
    turn = int(np.argmin(Fx))
    nc = len(Qc) // 2
    down = np.interp(-Fx[:turn + 1], -Qc[:nc + 1], dc[:nc + 1])
    up = np.interp(Fx[turn:], Qc[nc:], dc[nc:])
    shape_error = np.abs(np.r_[down, up[1:]] - slip).max() / np.ptp(dc)
    return {"ratio": ratio, "energies": W, "energy_closed_form": fretting_energy(Qstar, P, MU, e_star),
            "Q": Fx, "delta_slip": slip, "Q_closed_form": Qc, "delta_closed_form": dc,
            "shape_error": float(shape_error), "compliance": C, "mu_P": MU * P,
            "increments": res.stats["increments"]}


def spence(level: int = 3, mu: float = 0.3, loads=(0.02, 0.04, 0.08, 0.16)) -> dict:
    """Stick fraction during a growing normal load: a stiff cylinder (E = 30e3, nu = 0.3) on a
    steel-like block (E = 30, nu = 0.3), beta = 0.285. Each row brackets the contact
    half-width a, the stick half-width c and their ratio by the pairs around their edges."""
    block = Material.isotropic(30.0, 0.3)
    case, _ = cylinder_case(level, mu=mu, block=block)
    res = hybrid.solve_punch(case.with_(load=[LoadStep(v) for v in loads],
                                        geometry={"model": "half"}))
    beta = dundurs_beta(case.punch, block)
    rows = []
    for st in res.steps:
        (c_lo, c_hi), (a_lo, a_hi) = stick_bracket(st), contact_bracket(st)
        rows.append({"a": (a_lo, a_hi), "c": (c_lo, c_hi), "ratio": (c_lo / a_hi, c_hi / a_lo)})
    return {"beta": beta, "mu": mu, "spence": spence_stick_ratio(beta, mu),
            "goodman": goodman_stick_ratio(beta, mu), "rows": rows}


def compute(level: int = 3) -> dict:
    return {"level": level, "cattaneo": cattaneo(level), "fretting": fretting(level),
            "spence": spence(level)}


def case_label(level: int) -> str:
    """The case of the Cattaneo-Mindlin and fretting figures, in one line."""
    return (f"rigid cylinder (R = {RADIUS:g} w, E = {RIGID.E_a:g}) on a block (E = "
            f"{INCOMPRESSIBLE.E_a:g}, nu = {INCOMPRESSIBLE.nu_ab:g}), mu = {MU:g}, "
            f"a = {HALF_WIDTH:g} w; mesh level {level}")


def plot(data: dict, out: Path) -> list[Path]:
    """The two figures and their CSV files in ``out``."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    cat = data["cattaneo"]
    fig, ax = plt.subplots(figsize=(7.2, 4.4))
    rows_csv = []
    for row, color in zip(cat["rows"], ("C0", "C1", "C2")):
        norm = MU * row["p_closed_form"].max()
        a = cat["a"]
        ax.plot(row["x"] / a, row["q_fe"] / norm, "o", ms=3, color=color,
                label=f"hybrid, Q = {row['ratio']:.1f} $\\mu P$")
        xx = np.linspace(-a, a, 401)
        _, qc = cattaneo_tractions(xx, row["P"], row["Q"], MU, a)
        ax.plot(xx / a, qc / norm, "-", lw=1, color=color)
        rows_csv += [[row["ratio"], x / a, qf / norm, qr / norm]
                     for x, qf, qr in zip(row["x"], row["q_fe"], row["q_closed_form"])]
    ax.plot([], [], "k-", lw=1, label="Cattaneo-Mindlin")
    ax.set_xlim(-1.2, 1.2)
    ax.set_title(case_label(data["level"]), fontsize=8)
    ax.set_xlabel("x / a  (a: Hertz half-width)")
    ax.set_ylabel(r"shear traction $q / (\mu p_0)$")
    ax.set_ylim(-0.3, 1.0)
    ax.legend(fontsize=8, frameon=False, loc="lower center", ncol=2)
    fig.tight_layout()
    paths = [out / "partial_slip_shear.png"]
    write_figure(fig, paths[-1], dpi=150)
    plt.close(fig)
    write_csv(out / "partial_slip_shear.csv", ["Q_over_muP", "x_over_a", "q_hybrid_over_mu_p0",
                                              "q_closed_form_over_mu_p0"], rows_csv)

    fr = data["fretting"]
    fig, ax = plt.subplots(figsize=(7.4, 4.6))
    scale = fr["mu_P"]
    ax.plot(fr["delta_slip"] * 1e3, fr["Q"] / scale, "o-", ms=2, lw=0.8, label="hybrid (last cycle)")
    ax.plot(fr["delta_closed_form"] * 1e3, fr["Q_closed_form"] / scale, "k-", lw=1,
            label="Mindlin-Deresiewicz (plane)")
    ax.set_xlabel(r"slip displacement $\delta - C\,Q$  ($10^{-3}$ w)" + "\n"
                  "C: the tangential compliance while all pairs stick", fontsize=9)
    ax.set_ylabel(r"tangential load $Q / (\mu P)$")
    ax.set_title(f"{case_label(data['level'])}\nenergy per cycle per unit thickness (modulus "
                 f"unit $\\times\\, w^2$): hybrid {fr['energies'][-1]:.4g}, closed form "
                 f"{fr['energy_closed_form']:.4g}", fontsize=8)
    ax.legend(fontsize=8, frameon=False)
    fig.tight_layout()
    paths.append(out / "fretting_loop.png")
    write_figure(fig, paths[-1], dpi=150)
    plt.close(fig)
    write_csv(out / "fretting_loop.csv", ["source", "delta_slip", "Q"],
              [["hybrid", d, q] for d, q in zip(fr["delta_slip"], fr["Q"])]
              + [["closed_form", d, q]
                 for d, q in zip(fr["delta_closed_form"], fr["Q_closed_form"])])
    return paths


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m studies.partial_slip", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("studies_output"))
    p.add_argument("--level", type=int, default=3)
    args = p.parse_args(argv)
    data = compute(args.level)
    for path in plot(data, args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
