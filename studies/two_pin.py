"""Two pins in a row behind one rigid link: the load share against the clearance difference, the
solver next to the spring model.

    python -m studies.two_pin --out DIR        # ~1 min

The row is :class:`hybrid.TwoPinCase`'s default geometry (R = 1, pitch 6 R, W = 8 R, hole 2
6 R from the free edge, hole 1 12 R from the reacted edge, rollers) with the T300/5208
[0/45/-45/90]s laminate smeared (``hybrid.PLY_DATA``, MPa) and steel pins (E = 200 GPa,
nu = 0.3), frictionless, on mesh level :data:`LEVEL`, the link's load P = 4 R S at the mean
bearing stress S = :data:`BEARING` MPa. Pin 1 (nearer the reacted edge) fits neatly, pin 2 has
the radial clearance Delta = :data:`DELTAS` times the take-up Delta* = P C_1 at which the drag
model below says pin 2 stops carrying load.

Spring models (:func:`hybrid.theory.joint.rigid_link_loads`), both from one single-pin solve
(the same hole, plate, pin and load, neat fit, frictionless: linear): the bearing compliance
C_b (its pin's displacement per load less the strip's C11 L / W), the drag C_f (the free edge's
mean displacement per load less the strip's: how far the loaded pin pushes the plate ahead of
it) and the strip between the holes C_s = C11 p / W, in series with hole 2.

* two springs: C_1 = C_b, C_2 = C_b + C_s (the plate ahead of hole 1 stays with the strip);
* with drag: C_1 = C_b - C_f, C_2 = C_b + C_s (pin 1 pushes the plate at hole 2 forward by
  C_f P_1, which closes pin 2 that much less).

Assumptions: beyond the drag the holes do not interact (hole 1's bearing field is the single
pin's though a loaded ligament and not a free edge lies ahead of it, pin 2's load passes hole
1 as through an unperforated strip), and pin 2's clearance leaves its stiffness at the neat
fit's (a clearance pin's contact arc is shorter).

Writes ``two_pin.png`` and ``two_pin.csv``.
"""
from __future__ import annotations

import argparse
from pathlib import Path

import hybrid
from hybrid import Laminate, Load, Material, PinCase, TwoPinCase
from hybrid.output import write_figure
from hybrid.theory.joint import rigid_link_loads
from studies.bearing import QI_LAYUP, _csv

__all__ = ["LEVEL", "BEARING", "DELTAS", "PLATE", "STEEL", "base_case", "compliances", "sweep",
           "plot", "main"]

LEVEL = 2
BEARING = 200.0
DELTAS = (0.0, 0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 1.0, 1.2)
PLATE = Laminate(hybrid.PLY_DATA["T300/5208"], QI_LAYUP).material
STEEL = Material.isotropic(200e3, 0.3, "stress")


def base_case(level: int = LEVEL, bearing: float = BEARING, plate: Material = PLATE,
              pin: Material = STEEL) -> TwoPinCase:
    """The study's row (module docstring), neat fits."""
    return TwoPinCase(plate=plate, pin=pin, mesh={"level": level}, load=Load("force", bearing))


def compliances(case: TwoPinCase) -> dict:
    """The spring models' compliances (length per force per unit thickness) of ``case``'s row
    from the single-pin scene with hole 1 carrying the link's load alone (module docstring):
    ``C_b``, ``C_f``, ``C_s``."""
    R, W, C11 = case.radius, case.width, case.plate.compliance[0, 0]
    single = hybrid.solve_pin(PinCase(plate=case.plate, pin=case.pin, radius=R, width=W,
                                      edge_distance=case.edge_distance, length=case.length,
                                      core=case.core, mesh={"level": case.mesh.level},
                                      load=Load("force", 2.0 * case.load.value)))
    P = 2.0 * R * single.bearing_stress
    strip = C11 * case.length / W
    free = single.pin_mesh.free_edge
    return {"C_b": float(single.steps[-1].pin_u[0] / P - strip),
            "C_f": float(single.u[2 * free].mean() / P - strip),
            "C_s": float(C11 * case.pitch / W)}


def sweep(case: TwoPinCase, deltas=DELTAS) -> tuple[list[dict], dict]:
    """Rows of the share of each solve and of both models at clearance differences
    ``deltas`` (units of the model's Delta*), and the compliances."""
    C = compliances(case)
    P = 4.0 * case.radius * case.load.value
    star = P * (C["C_b"] - C["C_f"])
    rows = []
    for f in deltas:
        d = f * star
        res = hybrid.solve(case.with_(clearance=(0.0, d)))
        spring = rigid_link_loads((C["C_b"], C["C_b"] + C["C_s"]), (0.0, d), P) / P
        drag = rigid_link_loads((C["C_b"] - C["C_f"], C["C_b"] + C["C_s"]), (0.0, d), P) / P
        rows.append({"delta_over_star": f, "delta_over_R": d / case.radius,
                     "share_1": res.load_share[0], "share_2": res.load_share[1],
                     "share_2_spring": float(spring[1]), "share_2_drag": float(drag[1]),
                     "link_u_over_R": res.channels["link_x"].u / case.radius,
                     "arc_1_deg": res.holes[0].contact_arc[1], "arc_2_deg": res.holes[1].contact_arc[1],
                     "stt_max_1": float(res.holes[0].sigma_tt.max()),
                     "stt_max_2": float(res.holes[1].sigma_tt.max()),
                     "within_range": res.validity()["within_range"]})
    return rows, {**C, "Delta_star": star, "P": P}


def plot(rows: list[dict], C: dict, out: Path) -> list[Path]:
    import matplotlib.pyplot as plt

    out.mkdir(parents=True, exist_ok=True)
    x = [r["delta_over_R"] * 1e3 for r in rows]
    fig, ax = plt.subplots(figsize=(7.5, 5))
    ax.set_title("Two pins, one rigid link: T300/5208 QI, steel pins, frictionless, p = 6R, "
                 f"W = 8R,\nmean bearing stress {BEARING:g} MPa, level {LEVEL}; pin 1 neat fit, "
                 "pin 2 radial clearance $\\Delta$", fontsize=9)
    ax.plot(x, [r["share_1"] for r in rows], "o-", color="C0", label="solver: hole 1 (nearer the reacted edge)")
    ax.plot(x, [r["share_2"] for r in rows], "s-", color="C1", label="solver: hole 2")
    ax.plot(x, [r["share_2_spring"] for r in rows], "--", color="C1",
            label="spring model, hole 2: $C_1 = C_b$, $C_2 = C_b + C_s$")
    ax.plot(x, [r["share_2_drag"] for r in rows], ":", color="C1", lw=2,
            label="spring model with drag, hole 2: $C_1 = C_b - C_f$, $C_2 = C_b + C_s$")
    ax.plot(x, [1 - r["share_2_spring"] for r in rows], "--", color="C0",
            label="spring model, hole 1")
    ax.plot(x, [1 - r["share_2_drag"] for r in rows], ":", color="C0", lw=2,
            label="spring model with drag, hole 1")
    ax.axvline(C["Delta_star"] * 1e3, color="0.6", lw=0.8)
    ax.text(C["Delta_star"] * 1e3, 0.22, r" $\Delta^* = P (C_b - C_f)$", color="0.4", fontsize=8)
    ax.set_xlabel(r"clearance difference $\Delta$ (10$^{-3}$ R)")
    ax.set_ylabel(r"load share $P_k / P$")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, frameon=False, loc="center right")
    fig.tight_layout()
    paths = [out / "two_pin.png", out / "two_pin.csv"]
    write_figure(fig, paths[0], dpi=110)
    plt.close(fig)
    _csv(paths[1], rows, list(rows[0]))
    return paths


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="python -m studies.two_pin", description=__doc__.split("\n\n")[0])
    p.add_argument("--out", type=Path, default=Path("studies_output/two_pin"))
    args = p.parse_args(argv)
    rows, C = sweep(base_case())
    print({k: f"{v:.6g}" for k, v in C.items()})
    for path in plot(rows, C, args.out):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
