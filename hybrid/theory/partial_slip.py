"""Partial slip of a cylinder on a half-plane: plane (2D) theory, per unit thickness.

Conventions. Body 1 is the indenter (the cylinder, above), body 2 the block (below, its
surface y = 0). ``p(x) = -sigma_y >= 0`` is the contact pressure and ``q(x) = tau_xy`` the
shear traction on the block surface, i.e. the shear force per unit area that the indenter
exerts on the block along +x; a tangential force Q > 0 pushes the indenter along +x. Loads
``P``, ``Q`` are per unit thickness (force / length), tractions force / area, energies per
unit thickness (force). ``1/E* = (kappa1 + 1)/(8 G1) + (kappa2 + 1)/(8 G2)`` (kappa = 3 - 4 nu
in plane strain, (3 - nu)/(1 + nu) in plane stress), i.e. ``sum (1 - nu_i^2)/E_i`` in plane
strain and ``sum 1/E_i`` in plane stress.

With ``A = 2/E*`` and Dundurs' ``beta`` (:func:`dundurs_beta`, body 1 = indenter), the
surface displacement gradients of the two half-planes give (Hills, Nowell & Sackfield,
*Mechanics of Elastic Contacts*, 1993, ch. 2; Johnson, *Contact Mechanics*, 1985, Eq. 2.25
for each body)::

    (1/A) dh/dx = -(1/pi) PV int p(s) ds/(x - s) + beta q(x)     (h = u_y1 - u_y2)
    (1/A) dg/dx =  (1/pi) PV int q(s) ds/(x - s) + beta p(x)     (g = u_x1 - u_x2)

so the tangential problem uncouples from the normal one when ``beta = 0``, and the
compliance that enters both is the same ``A = 2/E*`` (for two dissimilar bodies the
tangential kernel is ``(kappa1 + 1)/(4 G1) + (kappa2 + 1)/(4 G2)`` as well; only the
coupling term needs ``beta = 0``).

* :func:`hertz_contact` -- Hertz half-width and peak pressure.
* :func:`cattaneo_stick_ratio`, :func:`cattaneo_tractions`, :func:`cattaneo_slip` -- the
  Cattaneo-Mindlin partial slip under P then Q (beta = 0).
* :func:`fretting_energy`, :func:`fretting_loop`, :func:`tangential_slip_displacement` --
  the Mindlin-Deresiewicz-type loop for a cyclic +-Q* at constant P (beta = 0), derived here.
* :func:`goodman_stick_ratio`, :func:`spence_stick_ratio` -- the stick zone under a growing
  normal load with friction (beta != 0, no tangential load).
"""
from __future__ import annotations

import math

import numpy as np
from scipy.optimize import brentq
from scipy.special import ellipkm1

from ..validate import real
from ..materials import Material, Plane

__all__ = ["contact_modulus", "dundurs_beta", "hertz_contact", "cattaneo_stick_ratio",
           "cattaneo_tractions", "cattaneo_slip", "tangential_slip_displacement",
           "fretting_loop", "fretting_energy", "goodman_stick_ratio", "spence_stick_ratio"]


def _shear_kappa(m: Material) -> tuple[float, float]:
    """Shear modulus and Kolosov constant of an isotropic 2D material."""
    if not m.isotropic_:
        raise ValueError("an isotropic material is needed (kappa and beta are defined for "
                         f"isotropic bodies), got {m.to_dict()}")
    nu = m.nu_ab
    kappa = 3 - 4 * nu if m.plane is Plane.STRAIN else (3 - nu) / (1 + nu)
    return m.E_a / (2 * (1 + nu)), kappa


def _pair(body1: Material, body2: Material):
    if body1.plane is not body2.plane:
        raise ValueError(f"both bodies must be in the same 2D state, got {body1.plane.value} "
                         f"and {body2.plane.value}")
    return _shear_kappa(body1), _shear_kappa(body2)


def contact_modulus(body1: Material, body2: Material) -> float:
    """Plane contact modulus ``E*``: ``1/E* = (kappa1 + 1)/(8 G1) + (kappa2 + 1)/(8 G2)``
    (``sum (1 - nu^2)/E`` in plane strain, ``sum 1/E`` in plane stress; Johnson 1985, §4.2
    and §5.6). Isotropic bodies in the same 2D state."""
    (g1, k1), (g2, k2) = _pair(body1, body2)
    return 1.0 / ((k1 + 1) / (8 * g1) + (k2 + 1) / (8 * g2))


def dundurs_beta(indenter: Material, block: Material) -> float:
    """Dundurs' ``beta = [G1 (kappa2 - 1) - G2 (kappa1 - 1)] / [G1 (kappa2 + 1) + G2 (kappa1 + 1)]``
    with body 1 = ``indenter``, body 2 = ``block`` (Dundurs 1969; Hills, Nowell & Sackfield
    1993, Eq. 2.6.2), plane strain or plane stress from the materials' ``plane``.

    ``beta > 0`` when the block is the more compressible body: a rigid indenter gives
    ``(kappa2 - 1)/(kappa2 + 1) = (1 - 2 nu2)/(2 (1 - nu2))`` in plane strain, and then the
    block surface is drawn inward under the pressure, so friction on the block acts outward
    (``q = +mu p sign(x)`` in the slip zones of a growing contact). Swapping the bodies flips
    the sign; elastically similar bodies and an incompressible block under a rigid indenter
    (plane strain) give 0."""
    (g1, k1), (g2, k2) = _pair(indenter, block)
    return (g1 * (k2 - 1) - g2 * (k1 - 1)) / (g1 * (k2 + 1) + g2 * (k1 + 1))


def hertz_contact(load: float, radius: float, e_star: float) -> tuple[float, float]:
    """Plane Hertz contact: half-width ``a = sqrt(4 P R / (pi E*))`` and peak pressure
    ``p0 = 2 P / (pi a) = a E* / (2 R)`` for a load P per unit thickness, relative radius R
    (``1/R = 1/R1 + 1/R2``) and contact modulus E* (Johnson 1985, Eqs. 4.43-4.45).
    ``p(x) = p0 sqrt(1 - x^2/a^2)``."""
    load = real("load", load, positive=True)
    radius = real("radius", radius, positive=True)
    e_star = real("e_star", e_star, positive=True)
    a = math.sqrt(4 * load * radius / (math.pi * e_star))
    return a, 2 * load / (math.pi * a)


def _load_ratio(load: float, tangential: float, mu: float) -> float:
    """``|Q| / (mu P)`` in [0, 1], checked."""
    load = real("load", load, positive=True)
    mu = real("mu", mu, positive=True)
    t = abs(real("tangential", tangential)) / (mu * load)
    if t > 1.0:
        raise ValueError(f"|tangential| = {abs(tangential)!r} exceeds mu P = {mu * load!r}: "
                         "gross sliding, no partial-slip state")
    return t


def cattaneo_stick_ratio(load: float, tangential: float, mu: float) -> float:
    """Stick half-width over contact half-width, ``c/a = sqrt(1 - |Q|/(mu P))``, for a
    cylinder loaded by P and then by a tangential Q with |Q| <= mu P, beta = 0
    (Cattaneo 1938; Mindlin 1949; Johnson 1985, Eq. 7.28 for the plane case)."""
    return math.sqrt(1.0 - _load_ratio(load, tangential, mu))


def cattaneo_tractions(x, load: float, tangential: float, mu: float,
                       half_width: float) -> tuple[np.ndarray, np.ndarray]:
    """Pressure ``p(x)`` and shear ``q(x)`` of the Cattaneo-Mindlin partial-slip state
    (Johnson 1985, §7.1, Eqs. 7.26-7.28, plane case), beta = 0:

    ``p = p0 sqrt(1 - x^2/a^2)``, ``q = sign(Q) mu [p(x) - p0 (c/a) sqrt(1 - x^2/c^2)]``
    (second term only for |x| < c), ``p0 = 2 P/(pi a)``, ``c`` from
    :func:`cattaneo_stick_ratio`. ``a = half_width`` (from :func:`hertz_contact` or the
    measured one); zero outside |x| < a. ``x`` in the units of ``a``; tractions in P/length.
    """
    a = real("half_width", half_width, positive=True)
    k = cattaneo_stick_ratio(load, tangential, mu)
    x = np.asarray(x, float)
    p0 = 2 * load / (math.pi * a)
    p = p0 * np.sqrt(np.clip(1 - (x / a) ** 2, 0.0, None))
    inner = p0 * k * np.sqrt(np.clip(1 - (x / (k * a)) ** 2, 0.0, None)) if k > 0 else 0.0
    return p, math.copysign(1.0, tangential) * mu * (p - inner)


def cattaneo_slip(x, load: float, tangential: float, mu: float, half_width: float,
                  e_star: float) -> np.ndarray:
    """Relative tangential slip ``s(x)`` (indenter surface point minus block surface point,
    measured from the stuck state at Q = 0) of the Cattaneo-Mindlin state, beta = 0:

    ``s = sign(Q) (mu p0 / (a E*)) [|x| sqrt(x^2 - c^2) - c^2 arccosh(|x|/c)]`` for
    c <= |x| <= a, 0 in the stick zone; derived here from ``ds/dx = (2/E*) (1/pi) PV int
    q(t) dt/(x - t)`` (module docstring) with the Hilbert transform of the two semi-ellipses
    (``(1/pi) PV int sqrt(c^2 - t^2)/(x - t) dt = x - sign(x) sqrt(x^2 - c^2)`` for |x| > c).
    Same length unit as ``x``; the slip is along Q on both sides."""
    a = real("half_width", half_width, positive=True)
    e_star = real("e_star", e_star, positive=True)
    c = a * cattaneo_stick_ratio(load, tangential, mu)
    x = np.abs(np.asarray(x, float))
    p0 = 2 * load / (math.pi * a)
    xs = np.clip(x, c, a)
    if c > 0:
        shape = xs * np.sqrt(xs ** 2 - c ** 2) - c ** 2 * np.arccosh(xs / c)
    else:
        shape = xs ** 2
    return math.copysign(1.0, tangential) * mu * p0 / (a * e_star) * np.where(x >= c, shape, 0.0)


def _slip_shape(t):
    """``t + (1 - t) ln(1 - t)`` with its limit 1 at t = 1."""
    t = np.asarray(t, float)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(t < 1.0, t + (1 - t) * np.log1p(-np.minimum(t, 1.0)), 1.0)


def tangential_slip_displacement(tangential, load: float, mu: float, e_star: float) -> np.ndarray:
    """Tangential displacement of the cylinder in excess of its fully-stuck elastic response,
    for a monotonic Q from 0 at constant P, beta = 0:

    ``delta_s(Q) = sign(Q) (mu P / (pi E*)) [t + (1 - t) ln(1 - t)]``, ``t = |Q|/(mu P)``.

    Derived here: the remote relative displacement of the plane problem is ``delta =
    (A/pi) int q(xi) ln(d/|xi|) d xi`` for a reference distance d (2D: the tangential
    compliance grows like ``ln d``), which for the Cattaneo shear is
    ``(2/(pi E*)) [Q (ln(2d/a) + 1/2) + (mu P/2) k^2 ln k^2]``, k = c/a; its initial slope
    ``(2/(pi E*)) ln(2d/a)`` is the stuck compliance, the rest is ``delta_s``, free of d.
    A finite model (FE) has its own stuck compliance C: compare ``delta - C Q`` with
    ``delta_s``, C from the initial slope. ``delta_s ~ Q^2 / (2 pi mu P E*)`` for small Q."""
    load = real("load", load, positive=True)
    mu = real("mu", mu, positive=True)
    e_star = real("e_star", e_star, positive=True)
    q = np.asarray(tangential, float)
    t = np.abs(q) / (mu * load)
    if np.any(t > 1.0) or not np.all(np.isfinite(t)):
        raise ValueError(f"|tangential| must be finite and at most mu P = {mu * load!r}")
    return np.sign(q) * mu * load / (math.pi * e_star) * _slip_shape(t)


def fretting_loop(amplitude: float, load: float, mu: float, e_star: float,
                  n: int = 101) -> tuple[np.ndarray, np.ndarray]:
    """The steady loop of a cyclic ``Q = +-Q*`` at constant P (beta = 0): returns ``(Q,
    delta_s)`` along the unloading branch Q* -> -Q* followed by the reloading branch
    -Q* -> Q* (2 n - 1 points, closed). ``delta_s`` is the displacement in excess of the
    stuck compliance (:func:`tangential_slip_displacement`); by Masing's rule, valid here
    because the unloading shear is the loaded one minus twice a Cattaneo correction with
    friction ``mu`` (Mindlin & Deresiewicz 1953, transposed to the plane problem):
    ``delta_s,unload(Q) = delta_s(Q*) - 2 delta_s((Q* - Q)/2)`` and the reloading branch its
    point reflection. The loop area is :func:`fretting_energy`."""
    _load_ratio(load, amplitude, mu)
    amplitude = abs(float(amplitude))
    qs = np.linspace(amplitude, -amplitude, n)
    top = tangential_slip_displacement(amplitude, load, mu, e_star)
    down = top - 2 * tangential_slip_displacement((amplitude - qs) / 2, load, mu, e_star)
    return np.concatenate([qs, -qs[1:]]), np.concatenate([down, -down[1:]])


def fretting_energy(amplitude: float, load: float, mu: float, e_star: float) -> float:
    """Frictional energy dissipated per cycle of ``Q = +-Q*`` at constant P, plane contact of
    a cylinder, beta = 0 (per unit thickness, force units):

    ``W = (2 mu^2 P^2 / (pi E*)) [2 t - t^2 + 2 (1 - t) ln(1 - t)]``, ``t = Q*/(mu P)``,

    ``~ 2 Q*^3 / (3 pi mu P E*)`` for small t, ``2 mu^2 P^2/(pi E*)`` at t = 1. Derived here
    (no printed 2D formula was found): ``W = 4 int_{c*<|x|<a} mu p(x) s*(x) dx`` with the
    Cattaneo slip ``s*`` of :func:`cattaneo_slip` at Q* (the slip increment over a half
    cycle is twice it), integrated in closed form with ``int_k^1 sqrt(1 - u^2) arccosh(u/k)
    du = (pi/4) [ln(1/k) - (1 - k^2)/2]``; the same W is the area of
    :func:`fretting_loop`. It does not depend on R, nor on the reference depth of the 2D
    compliance."""
    t = _load_ratio(load, amplitude, mu)
    e_star = real("e_star", e_star, positive=True)
    bracket = 2 * t - t * t + 2 * (1 - t) * math.log1p(-t) if t < 1 else 1.0
    return 2 * (mu * load) ** 2 / (math.pi * e_star) * bracket


def _ratio_args(beta: float, mu: float) -> tuple[float, float]:
    beta = real("beta", beta, lo=-0.5, hi=0.5)
    mu = real("mu", mu, nonnegative=True, finite=False)
    return abs(beta), mu


def goodman_stick_ratio(beta: float, mu: float) -> float:
    """Stick-zone ratio c/a of a cylinder pressed with friction into a half-plane under a
    growing normal load, in Goodman's approximation (Goodman 1962, J. Appl. Mech. 29,
    515-522: Hertz pressure, the shear from the beta-coupling only), plane problem:

    ``mu K(sqrt(1 - k^2)) = |beta| K(k)``, ``k = c/a``, K the complete elliptic integral of
    the first kind (modulus). Derived here: in the self-similar growth the stick zone keeps
    ``dg/dx = lambda |x|``, and the shear ``mu sign(x) p - q`` must vanish like
    ``(c - |x|)^(3/2)`` at the advancing stick boundary (bounded and without a square-root
    term, otherwise either the stick inequality or the slip direction fails next to it);
    the two moment conditions of the singular integral equation subtract to
    ``beta int_{-c}^{c} p_dot / sqrt(c^2 - x^2) dx = 2 mu int_c^a p_dot / sqrt(x^2 - c^2) dx``
    with the Hertz pressure rate ``p_dot ~ 1/sqrt(a^2 - x^2)``.

    c/a depends on beta/mu only: 1/sqrt(2) at |beta| = mu, -> 1 as beta/mu -> 0 (full
    stick at beta = 0), -> 0 as beta/mu -> inf (mu = 0 gives 0)."""
    beta, mu = _ratio_args(beta, mu)
    if beta == 0.0 or math.isinf(mu):
        return 1.0
    if mu == 0.0:
        return 0.0
    # z = ln(k/k'): K(k^2) and K(k'^2) both through ellipkm1, accurate up to c/a -> 0 or 1
    z = brentq(lambda z: mu * ellipkm1(1 / (1 + math.exp(-2 * z)))
               - beta * ellipkm1(1 / (1 + math.exp(2 * z))), -350.0, 350.0, xtol=1e-13)
    return 1.0 / math.sqrt(1.0 + math.exp(-2 * z))


def _graded(a: float, b: float, n: int) -> np.ndarray:
    """n + 1 nodes on [a, b], cosine-clustered at both ends."""
    return a + (b - a) * 0.5 * (1 - np.cos(np.linspace(0.0, math.pi, n + 1)))


def _panel_integrals(u: np.ndarray, e: np.ndarray):
    """For points |u| < 1 and panels [e_j, e_j+1] in [0, 1] with their mirror images, the
    Cauchy integrals ``(1/pi) int dt/(u - t)`` of the densities 1, ``1/sqrt(1 - t^2)`` and
    ``sqrt(1 - t^2)`` on panel j, in closed form: returns (even, odd) pairs of (n_u, n_panels)
    matrices (the mirror panel carries +density for even, -density for odd functions)."""
    r = np.sqrt(1 - u * u)[:, None]

    def antiderivatives(t):
        uu, tt = u[:, None], t[None, :]
        st = np.sqrt(np.clip(1 - tt * tt, 0.0, None))
        with np.errstate(divide="ignore", invalid="ignore"):
            flat = -np.log(np.abs(uu - tt))
            g = np.log(np.abs((1 - uu * tt + r * st) / (uu - tt))) / r
        return flat, g, (1 - uu * uu) * g + uu * np.arcsin(np.clip(tt, -1, 1)) - st

    out = []
    for lo, hi, sign in ((e[:-1], e[1:], 1.0), (-e[1:], -e[:-1], -1.0)):
        a_hi, a_lo = antiderivatives(hi), antiderivatives(lo)
        out.append([(h - l) / math.pi for h, l in zip(a_hi, a_lo)])
    return [tuple(d + s * m for d, m in zip(out[0], out[1])) for s in (1.0, -1.0)]


def _spence_residual(k: float, beta: float, mu: float, n: int, iterations: int) -> float:
    """``beta int_stick p_dot/sqrt(k^2-t^2) - 2 mu int_slip p_dot/sqrt(s^2-k^2)`` (a = 1) for
    the pressure rate of the exact coupled incremental problem with stick zone |t| < k.

    Half line by symmetry (p_dot even, q_dot odd). ``p_dot = F/sqrt(1 - t^2)`` with F
    piecewise constant; q_dot piecewise constant on the stick panels and ``mu F/sqrt(1-t^2)``
    on the slip panels, so every Cauchy integral is exact for the representation."""
    e = np.concatenate([_graded(0.0, k, n), _graded(k, 1.0, n)[1:]])
    xm = 0.5 * (e[1:] + e[:-1])
    stick = xm < k
    (_, _, _), (H_flat, H_inv, H_w) = _panel_integrals(xm, e)        # odd densities
    # quadrature of the residual: t = k sin(th) on the stick zone, s = sqrt(1 - k'^2 sin^2 ph)
    # on the slip zone, where ds / sqrt((1 - s^2)(s^2 - k^2)) = dph / s
    g, w = np.polynomial.legendre.leggauss(2 * n)
    th, ph = 0.25 * math.pi * (g + 1), 0.25 * math.pi * (g + 1)
    ut = k * np.sin(th)
    us = np.sqrt(1 - (1 - k * k) * np.sin(ph) ** 2)
    (_, _, _), (Q_flat, _, Q_w) = _panel_integrals(np.concatenate([ut, us]), e)
    A = H_flat[np.ix_(stick, stick)]
    F = np.full(len(xm), 1 / math.pi)         # Hertz pressure rate, unit resultant
    for _ in range(iterations):
        rhs = -beta * F[stick] / np.sqrt(1 - xm[stick] ** 2) - mu * H_inv[np.ix_(stick, ~stick)] @ F[~stick]
        q_stick = np.linalg.solve(A, rhs)
        # F = 1/pi - beta H[sqrt(1 - t^2) q_dot]: zero-resultant inversion of the normal equation
        F = 1 / math.pi - beta * (H_w[:, stick] @ q_stick + mu * H_flat[:, ~stick] @ F[~stick])
    Fq = 1 / math.pi - beta * (Q_w[:, stick] @ q_stick + mu * Q_flat[:, ~stick] @ F[~stick])
    F_t, F_s = Fq[:len(ut)], Fq[len(ut):]
    stick_int = 2 * 0.25 * math.pi * np.sum(w * F_t / np.sqrt(1 - ut ** 2))
    slip_int = 0.25 * math.pi * np.sum(w * F_s / us)
    return beta * stick_int - 2 * mu * slip_int


#: Below this slip-zone width (1 - c/a in Goodman's approximation) the panels cannot resolve
#: the slip zones; :func:`spence_stick_ratio` returns Goodman's value there (at beta = 0.1,
#: mu = 0.5: Goodman 1 - 1.2e-6, the exact solution at n = 160 1 - 5e-6).
_NARROW_SLIP = 1e-4


def spence_stick_ratio(beta: float, mu: float, n: int = 160, iterations: int = 12) -> float:
    """Stick-zone ratio c/a of a cylinder pressed with friction into a half-plane under a
    growing normal load (no tangential load), EXACT coupled plane problem (Spence 1973, Proc.
    Camb. Phil. Soc. 73, 249-268; Spence 1975, J. Elasticity 5, 297-319; Hills, Nowell &
    Sackfield 1993), computed numerically here.

    The self-similar growth makes the incremental problem homogeneous -- Spence's
    eigenvalue problem -- for the pressure rate ``p_dot`` and shear rate ``q_dot``::

        (1/pi) PV int p_dot/(x - t) dt - beta q_dot = 0                on |x| < a
        (1/pi) PV int q_dot/(x - t) dt + beta p_dot = 0                on |x| < c (stick)
        q_dot = mu sign(x) p_dot                                       on c < |x| < a (slip)

    with q_dot bounded at x = +-c; the stick equation alone makes that boundedness
    ``beta int_{-c}^{c} p_dot/sqrt(c^2 - x^2) = 2 mu int_c^a p_dot/sqrt(x^2 - c^2)`` (see
    :func:`goodman_stick_ratio`, where p_dot is Hertz's). Here p_dot = Hertz rate + the
    coupling part ``-beta H[sqrt(1 - t^2) q_dot]/sqrt(1 - x^2)`` (the zero-resultant
    inversion of the normal equation), iterated (``iterations`` times; the coupling is a
    contraction of order beta) with q_dot from a piecewise-constant solution of the stick
    equation on ``n`` panels in each of (0, c) and (c, a), cosine-graded, the Cauchy integrals
    exact for that representation; the c/a with zero boundedness residual is found by
    Brent's method, bracketed from Goodman's value. The discretization error falls like
    1/n: at (0.2, 0.2) n = 40 / 160 / 320 give 0.67991 / 0.68042 / 0.68053, so about 2e-4 at
    the default n = 160; 1-4 s a call.

    Depends on beta and mu separately (Goodman's approximation only on beta/mu); beta = 0
    gives full stick, mu -> 0 gives 0. The sign of beta only flips the slip direction. Where
    Goodman's slip zones are narrower than ``1e-4 a`` his value is returned."""
    beta, mu = _ratio_args(beta, mu)
    if beta == 0.0 or math.isinf(mu):
        return 1.0
    if mu == 0.0:
        return 0.0
    k_goodman = goodman_stick_ratio(beta, mu)
    if 1.0 - k_goodman < _NARROW_SLIP:
        return k_goodman
    residual = lambda k: _spence_residual(k, beta, mu, n, iterations)
    lo = hi = k_goodman
    step = 0.02
    while residual(lo) > 0:                  # the coupling shrinks the stick zone: go down
        hi, lo = lo, max(lo - step, 0.5 * lo)
        step *= 2
    while residual(hi) < 0:
        lo, hi = hi, 1.0 - 0.5 * (1.0 - hi)
    return float(brentq(residual, lo, hi, xtol=1e-10))
