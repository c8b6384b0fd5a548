"""Fig. 9: maximum interface shear of a single fiber vs (G_m / E_f)^1/2 -- classical Cox shear lag.

The paper quotes this figure from its ref. 9 ("maximum shear stress at interface vs
(G_m/E_f)^1/2 for d_sigma/d_f = 0.50, imposed pressure"), a single-fiber model, to contrast
its linearity with Fig. 8. Ref. 9's model is not given in the paper; this module REPRODUCES
THE TREND FROM THE CLASSICAL COX (1952) SHEAR-LAG MODEL, not from ref. 9's computation:

A fiber of radius r (modulus E_f) in a coaxial matrix cylinder of radius R (shear modulus
G_m); the matrix shear carries the load between fiber and far field. The fiber's axial force
obeys  d^2 sigma_f / dz^2 = beta^2 sigma_f  with  beta^2 = 2 G_m / (E_f r^2 ln(R / r)).
"Imposed pressure": a pressure sigma_0 imposed on the end of a long (semi-infinite) embedded
fiber gives  sigma_f(z) = sigma_0 exp(-beta z)  and the interface shear
tau(z) = -(r/2) d sigma_f/dz = (r beta / 2) sigma_0 exp(-beta z), largest at the loaded end:

    tau_max / sigma_0 = r beta / 2 = sqrt(G_m / (2 E_f ln(R/r))) = c * (G_m / E_f)^1/2,
    c = 1 / sqrt(2 ln(R/r)).

(Cox's finite fiber of length L loaded through the matrix gives the same value times
tanh(beta L / 2), -> 1 for long fibers.) So tau_max is exactly linear in (G_m/E_f)^1/2, with
a slope set by the geometry ratio only.

Interpretation of "d_sigma / d_f = 0.50" (ours): d_f is the fiber diameter and d_sigma the
thickness of the matrix layer between neighbouring fibers that carries the shear, so the
matrix cylinder has R = r + d_sigma / 2 and R/r = 1 + d_sigma/d_f = 1.5 (c = 1.110). The
alternative reading "fiber diameter / matrix-cylinder diameter = 0.5" (R/r = 2, c = 0.849) is
drawn thin for comparison; any reading only changes the slope, not the linearity that Fig. 8
is read against.
"""
from __future__ import annotations

import math

import numpy as np

from . import style
from .common import linear_fit

D_SIGMA_OVER_D_F = 0.5
R_OVER_R = 1.0 + D_SIGMA_OVER_D_F  # our interpretation (see the module docstring)
R_OVER_R_ALT = 2.0  # alternative reading: d_f / d_matrix = 0.5
STEM = "fig09_shear_lag"


def cox_tau_max(s: np.ndarray, R_over_r: float = R_OVER_R, beta_L: float = math.inf) -> np.ndarray:
    """tau_max / sigma_0 of the Cox shear-lag fiber for s = (G_m/E_f)^1/2; ``beta_L`` = beta L
    of a finite fiber (tanh(beta L / 2) factor), infinite for the long-fiber limit."""
    s = np.asarray(s, float)
    c = 1.0 / math.sqrt(2.0 * math.log(R_over_r))
    return c * s * (1.0 if math.isinf(beta_L) else math.tanh(beta_L / 2.0))


def compute(cache=None) -> dict:
    """No solve: the closed-form Cox curves (``cache`` is accepted for a uniform interface)."""
    s = np.linspace(0.0, 0.7, 71)
    tau = cox_tau_max(s, R_OVER_R)
    alt = cox_tau_max(s, R_OVER_R_ALT)
    return {"s": s, "tau": tau, "tau_alt": alt, "R_over_r": R_OVER_R, "R_over_r_alt": R_OVER_R_ALT,
            "slope": 1.0 / math.sqrt(2.0 * math.log(R_OVER_R)),
            "slope_alt": 1.0 / math.sqrt(2.0 * math.log(R_OVER_R_ALT)),
            "fit": linear_fit(s, tau), "d_sigma_over_d_f": D_SIGMA_OVER_D_F}


def plot(data: dict, outdir) -> list:
    fig, ax = style.new_figure(width=6.4, height=4.4)
    ax.plot(data["s"], data["tau"], color=style.COLORS[0], lw=1.8,
            label=rf"$R/r$ = {data['R_over_r']:g} (our reading of $d_\sigma/d_f$ = 0.5), "
                  rf"slope {data['slope']:.3f}")
    ax.plot(data["s"], data["tau_alt"], color=style.COLORS[0], lw=0.9, ls="--",
            label=rf"$R/r$ = {data['R_over_r_alt']:g} (alternative reading), slope {data['slope_alt']:.3f}")
    ax.set_xlim(0.0, 0.7)
    ax.set_ylim(0.0, None)
    style.finish(ax, r"$(G_m\,/\,E_f)^{1/2}$", r"$\tau_{max}\,/\,\sigma_0$ at the fiber-matrix interface",
                 title="Fig. 9  Single fiber, imposed end pressure: classical Cox shear-lag model\n"
                       r"$\tau_{max}/\sigma_0 = (G_m/E_f)^{1/2}\,/\,\sqrt{2\ln(R/r)}$"
                       " (stands in for the paper's ref. 9)",
                 legend_title=None, loc="upper left")
    rows = [[s, t, a] for s, t, a in zip(data["s"], data["tau"], data["tau_alt"])]
    return style.save(fig, outdir, STEM, csv_data=(
        ["sqrt_Gm_over_Ef", f"tau_max_over_sigma0_R_over_r_{data['R_over_r']:g}",
         f"tau_max_over_sigma0_R_over_r_{data['R_over_r_alt']:g}"], rows))


def main(outdir="paper_output", verification: bool = False) -> dict:
    data = compute()
    files = plot(data, outdir)
    print(f"{__name__}: -> " + ", ".join(str(f) for f in files))
    return data


if __name__ == "__main__":
    main()
