"""The Nitsche contact forms (UFL, compiled by dolfinx) on a :class:`~verification.model.Model`.

Notation: ``n`` the block's outward unit normal on Gamma_c and ``t`` a unit tangent (the
model's ``normal`` and ``tangent``: e_y and e_x for the punch, radial for the pin); the
traction of the interface is the weighted mean of the two sides' tractions,
``sigma(u) n = w_b sigma_b(u_b) n + w_p sigma_p(u_p) n`` (each side's stress taken from its
own cell: the side is selected by a DG0 block indicator, never by assuming which side is
'+'), ``sigma_n = n.sigma n`` and ``sigma_t = t.sigma n``; the jumps ``[u]_n = (u_p - u_b).n``,
``[u]_t = (u_p - u_b).t``; the gap ``g = g0 + [u]_n`` (g0: the model's initial gap, e.g. the
punch profile's, nodal interpolant). With ``k = E / h`` of each side (E: :func:`~verification.model.nitsche_modulus`,
h: the cell height normal to the interface) the weights are ``w_b = k_p / (k_b + k_p)``,
``w_p = k_b / (k_b + k_p)`` and the Nitsche parameter ``gamma = gamma0 k_b k_p / (k_b + k_p)``
(the series stiffness of the two sides, the constant of the trace inequality of the
weighted traction): for a rigid punch this is the block-sided method with ``gamma0 E_b / h``,
for a rigid block the punch-sided one, and neither side's stiffness over-penalizes the other.

The residual (Chouly-Hild-Renard Nitsche contact; ``l(v)`` the virtual work of the model's
distributed load, :meth:`~verification.model.Model.load_work`, if it has one)::

    a_p(u_p, v_p) + a_b(u_b, v_b) - l(v)
      - theta/gamma <sigma_n(u), sigma_n(v)> + 1/gamma <lambda_n, theta sigma_n(v) + gamma [v]_n>
      - theta/gamma <sigma_t(u), sigma_t(v)> + 1/gamma <lambda_t, theta sigma_t(v) + gamma [v]_t>

with ``P_n = sigma_n + gamma g``, ``lambda_n = [P_n]_-`` (the contact pressure is
``-lambda_n``), ``P_t = sigma_t + gamma ([u]_t - [u_old]_t)`` (slip increment over a load step)
and, by :class:`Law`: FRICTIONLESS ``lambda_t = 0`` (the tangential line dropped); COULOMB
``lambda_t = [P_t]_{-mu lambda_n}`` (the projection onto ``[-mu p, mu p]``); STICK (mu = inf,
unilateral) ``lambda_t = P_t`` where ``P_n <= 0``, else 0; TIED (mu = inf, bonded flat punch)
``lambda_n = P_n``, ``lambda_t = P_t`` (a linear problem).

Fixed-point forms (COULOMB and STICK): the same residual with the friction threshold taken
from a frozen field ``u_k`` (``-mu lambda_n(u_k)``, resp. the contact set of ``u_k``): a
Tresca problem. For theta = 1 it is the gradient of the convex energy
``1/2 a(u, u) - 1/(2 gamma) (|sigma_n|^2 + |sigma_t|^2) + 1/(2 gamma) [P_n]_-^2
+ 1/gamma psi_s(P_t)`` (psi_s the Huber function of threshold s), which is what makes its
Newton solve with an exact line search globally convergent.

Mixed formulation (:attr:`NitscheOptions.mixed`, isotropic bodies): each body's stress is
``sigma = D_dev eps(u) + p m`` (``m = [1, 1, 0]`` in Voigt form, ``D_dev = D - lam m m^T``,
``lam = D_xy``) with a continuous P1 pressure p per body and P2 displacements (Taylor-Hood,
inf-sup stable), and the bulk form gains ``(div u - p / lam, q)``: in the continuum the
displacement form (``p = lam div u``), discretely free of the locking of P2 displacements as
nu -> 1/2 (lam -> inf). The Nitsche terms use this stress, and the moduli of gamma are those
of ``D_dev`` (2 G for an isotropic body; as the Nitsche parameter of Stokes flow scales with
the viscosity alone). The residual is no longer the gradient of a convex energy (a saddle
in (u, p)): its Newton solves use the residual line search.

The interface quadrature degree is fixed explicitly (default 2 degree + 2) and shared by the
residual and the force functionals, so the contact force equals the top reaction to solver
precision.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import Enum
from typing import Any

import ufl
from dolfinx import fem

from . import _compat as C
from .tags import BLOCK, PUNCH
from .model import Model, pressures, split
from .options import NitscheOptions

__all__ = ["Law", "contact_law", "Variant", "NitscheForms", "voigt_strain", "voigt_stress"]


class Law(str, Enum):
    """The interface law of a case (see the module docstring)."""

    FRICTIONLESS = "frictionless"
    COULOMB = "coulomb"
    STICK = "stick"
    TIED = "tied"


def contact_law(mu: float, tie: bool) -> Law:
    """mu = 0: FRICTIONLESS; finite mu: COULOMB; mu = inf: TIED if ``tie`` (a flat punch
    without the ``stick`` option), else STICK (a curved interface must be free to open)."""
    if mu == 0.0:
        return Law.FRICTIONLESS
    if not math.isinf(mu):
        return Law.COULOMB
    return Law.TIED if tie else Law.STICK


def voigt_strain(u):
    """[e_xx, e_yy, 2 e_xy] of the 2-vector field u (UFL)."""
    return ufl.as_vector([u[0].dx(0), u[1].dx(1), u[0].dx(1) + u[1].dx(0)])


def voigt_stress(z, D):
    """The Voigt stress D [e_xx, e_yy, 2 e_xy] of the 2-vector field z (UFL)."""
    return ufl.dot(D, voigt_strain(z))


def _neg(x):
    # [x]_- as a conditional whose kink x = 0 takes the active branch: from u = 0 (P_n = 0
    # on a flat punch) the first Newton step already sees the punch in contact
    return ufl.conditional(ufl.le(x, 0.0), x, 0.0)


def _clip(x, r):
    """Projection onto [-r, r]; |x| = r takes the stick branch."""
    return ufl.conditional(ufl.le(abs(x), r), x, r * ufl.sign(x))


@dataclass(frozen=True, eq=False)
class Variant:
    """Compiled forms of one residual: ``F``, its Jacobian ``J``, ``reaction`` (the residual
    tested with the platen's unit vertical motion: the force the platen exerts on the punch,
    negative pressing), ``reaction_derivative`` (its derivative along the field
    :attr:`NitscheForms.direction`; force control only, else None), ``energy`` (the
    energy whose gradient F is: theta = 1 and a law with a potential, else None) and
    ``reaction_x``, ``reaction_x_derivative``: the same for the driven platen's unit x
    motion (the platen's F_x, same sign convention: positive along +x; None where the
    platen x is not driven, the derivative also without force control)."""

    F: Any
    J: Any
    reaction: Any
    reaction_derivative: Any
    energy: Any = None
    reaction_x: Any = None
    reaction_x_derivative: Any = None


class NitscheForms:
    """Fields and compiled forms of one case on one model.

    Fields: ``u`` (the solution), ``u_old`` (the state at the start of the load step),
    ``u_k`` (the frozen iterate of the fixed point), ``direction`` (force control); the
    Constant ``gamma0`` (lowered for a while by the continuation strategy). Forms:
    ``exact`` (the :class:`Variant` of the exact law), ``reaction_x`` (its residual tested
    with the driven platen's unit x motion, the platen's F_x; None where the platen x is not
    driven), ``fixed`` (that of the fixed-point law;
    COULOMB and STICK only, else None) and the interface functionals ``contact_force``
    (integral of lambda_n), ``tangential_force``, ``contact_length``, ``slip_length`` and
    ``stick_length`` (None where the law has no such zone; ``zones``: their integrands, the
    UFL indicators "contact", "slip", "stick" of the interface's quadrature points); UFL
    expressions ``stress`` and ``displacement`` of each cell's own body, ``lam_n`` and
    ``lam_t`` (the multipliers: the block's traction ``lam_n n + lam_t t`` on the interface;
    ``lam_t`` None when frictionless); ``dS_contact``: the measure of all the model's
    interfaces (:attr:`~verification.model.Model.interface_tags`, with the quadrature degree
    of the residual), ``dS``: the interior facet measure it restricts (``dS(tag)``: one
    interface, e.g. for its own read-off).
    """

    def __init__(self, model: Model, opts: NitscheOptions, law: Law, force_control: bool):
        msh, W = model.msh, model.W
        self.model, self.law = model, law
        sc = C.ScalarType
        self.u = fem.Function(W, name="u")
        self.u_old = fem.Function(W, name="u_old")
        self.u_k = fem.Function(W, name="u_k")
        self.direction = fem.Function(W, name="direction") if force_control else None
        self._v, self._du = ufl.TestFunction(W), ufl.TrialFunction(W)
        self._theta = fem.Constant(msh, sc(opts.theta))
        self.gamma0 = fem.Constant(msh, sc(opts.gamma0))
        mu = model.friction_coefficient()
        self.g0 = fem.Function(C.scalar_space(msh, "CG", opts.degree), name="gap0")
        self.g0.interpolate(model.initial_gap)
        dS = ufl.Measure("dS", domain=msh, subdomain_data=model.facet_tags,
                         metadata={"quadrature_degree": opts.interface_quadrature_degree})
        self.dS = dS
        tags = model.interface_tags
        self.dS_contact = dS(tags[0] if len(tags) == 1 else tags)
        kb = fem.Constant(msh, sc(model.Eb)) / model.block_side(model.hcell)
        kp = fem.Constant(msh, sc(model.Ep)) / model.punch_side(model.hcell)
        self._w_b, self._w_p = kp / (kb + kp), kb / (kb + kp)
        self._gamma = self.gamma0 * kb * kp / (kb + kp)
        self._w_top = fem.Function(W)
        self._w_top.x.array[model.top_dofs] = 1.0
        self._w_x = None
        if model.top_x is not None:
            self._w_x = fem.Function(W)
            self._w_x.x.array[model.top_x_dofs] = 1.0

        u = self.u
        Pn = self._P_n(u)
        Pt = self._traction(u)[1] + self._gamma * (self._jumps(u)[1] - self._jumps(self.u_old)[1])
        terms = _law_terms(law, Pn, Pt, self._P_n(self.u_k), mu)
        self.lam_n, self.lam_t = terms.lam_n, terms.lam_t
        # the mixed formulation's energy is a saddle in (u, p): no convex potential
        symmetric = opts.theta == 1.0 and not model.mixed
        potential = law in (Law.FRICTIONLESS, Law.TIED) and symmetric
        F = self._residual(terms.lam_n, terms.lam_t)
        self.exact = self._variant(F, self._energy(terms, law is Law.TIED) if potential else None)
        self.reaction_x = self.exact.reaction_x
        self.fixed = None
        if terms.frozen_lam_t is not None:
            self.fixed = self._variant(self._residual(terms.lam_n, terms.frozen_lam_t),
                                       self._energy(terms, True) if symmetric else None)
        self._functionals(terms, Pn, Pt, mu)
        up, ub = split(u)
        chi = model.chi
        sp, sb = self._stresses(u)
        self.stress = chi * sb + (1.0 - chi) * sp
        self.displacement = chi * ub + (1.0 - chi) * up

    # --- interface kinematics and tractions -----------------------------------------------
    def _stresses(self, z):
        """(punch, block) Voigt stresses of the field z: ``D eps``, or in the mixed
        formulation ``D_dev eps + p m`` (``m = [1, 1, 0]``, p the body's pressure)."""
        m = self.model
        zp, zb = split(z)
        sp, sb = voigt_stress(zp, m.Dp), voigt_stress(zb, m.Db)
        if m.mixed:
            one = ufl.as_vector([1.0, 1.0, 0.0])
            pp, pb = pressures(z)
            sp, sb = sp + pp * one, sb + pb * one
        return sp, sb

    def _traction(self, z):
        """(sigma_n, sigma_t): the weighted mean of both sides' tractions of the field z."""
        m = self.model
        sp, sb = self._stresses(z)
        s = self._w_b * m.block_side(sb) + self._w_p * m.punch_side(sp)
        n = m.normal
        tr = ufl.as_vector([s[0] * n[0] + s[2] * n[1], s[2] * n[0] + s[1] * n[1]])
        return ufl.dot(tr, n), ufl.dot(tr, m.tangent)

    def _jumps(self, z):
        """([z]_n, [z]_t): punch minus block (continuous fields: either side)."""
        zp, zb = split(z)
        j = (zp - zb)("+")
        return ufl.dot(j, self.model.normal), ufl.dot(j, self.model.tangent)

    def _P_n(self, z):
        return self._traction(z)[0] + self._gamma * (self.g0("+") + self._jumps(z)[0])

    # --- forms ----------------------------------------------------------------------------
    def _bulk(self, a, b):
        """The bulk bilinear form; mixed: ``(sigma(a), eps(b)) + (div a_u - a_p / lam, b_p)``
        per body (symmetric: the pressure equation ``p = lam div u`` tested with b_p)."""
        m = self.model
        (ap, ab), (bp, bb) = split(a), split(b)
        sp, sb = self._stresses(a)
        fp, fb = ufl.inner(sp, voigt_strain(bp)), ufl.inner(sb, voigt_strain(bb))
        if m.mixed:
            (pp, pb), (qp, qb) = pressures(a), pressures(b)
            fp = fp + (ufl.div(ap) - pp / m.lam_p) * qp
            fb = fb + (ufl.div(ab) - pb / m.lam_b) * qb
        return fp * m.dx(PUNCH) + fb * m.dx(BLOCK)

    def _residual(self, lam_n, lam_t):
        u, v, theta, gamma = self.u, self._v, self._theta, self._gamma
        sn_u, st_u = self._traction(u)
        sn_v, st_v = self._traction(v)
        jn_v, jt_v = self._jumps(v)
        Rc = (lam_n * (theta * sn_v + gamma * jn_v) - theta * sn_u * sn_v) / gamma
        if lam_t is not None:
            Rc = Rc + (lam_t * (theta * st_v + gamma * jt_v) - theta * st_u * st_v) / gamma
        return self._minus_load_work(self._bulk(u, v) + Rc * self.dS_contact, v)

    def _minus_load_work(self, form, z):
        """``form`` minus the virtual work of the model's distributed load on z (if any)."""
        work = self.model.load_work(z)
        return form if work is None else form - work

    def _energy(self, terms, tangential: bool):
        """1/2 a(u, u) + the interface terms whose derivative is the theta = 1 residual."""
        sn_u, st_u = self._traction(self.u)
        dens = terms.psi_n - 0.5 * sn_u ** 2
        if tangential:
            dens = dens + terms.psi_t - 0.5 * st_u ** 2
        return fem.form(self._minus_load_work(
            0.5 * self._bulk(self.u, self.u) + dens / self._gamma * self.dS_contact, self.u))

    def _variant(self, F, energy) -> Variant:
        def tested(w):
            R = ufl.replace(F, {self._v: w})
            dR = (fem.form(ufl.derivative(R, self.u, self.direction))
                  if self.direction is not None else None)
            return fem.form(R), dR

        R, dR = tested(self._w_top)
        Rx, dRx = tested(self._w_x) if self._w_x is not None else (None, None)
        return Variant(fem.form(F), fem.form(ufl.derivative(F, self.u, self._du)), R, dR,
                       energy, Rx, dRx)

    def _functionals(self, terms, Pn, Pt, mu) -> None:
        dSc, law = self.dS_contact, self.law
        one = fem.Constant(self.model.msh, C.ScalarType(1.0))
        zero = 0.0 * one
        self.contact_force = fem.form(terms.lam_n * dSc)
        self.tangential_force = fem.form((terms.lam_t if terms.lam_t is not None else zero) * dSc)
        contact = one if law is Law.TIED else ufl.conditional(ufl.lt(Pn, 0.0), one, zero)
        zones = {"contact": contact, "slip": None, "stick": None}
        if law is Law.COULOMB:
            r = -mu * terms.lam_n
            in_contact = ufl.lt(Pn, 0.0)
            zones["slip"] = ufl.conditional(ufl.And(in_contact, ufl.gt(abs(Pt), r)), one, zero)
            zones["stick"] = ufl.conditional(ufl.And(in_contact, ufl.le(abs(Pt), r)), one, zero)
        elif law is not Law.FRICTIONLESS:
            zones["stick"] = contact
        self.zones = zones
        self.contact_length, self.slip_length, self.stick_length = (
            None if zones[k] is None else fem.form(zones[k] * dSc)
            for k in ("contact", "slip", "stick"))


@dataclass(frozen=True, eq=False)
class _LawTerms:
    """The multipliers of a law (``frozen_lam_t``: the fixed-point one, or None) and its
    interface energy densities times gamma (``psi_t`` None without a tangential energy)."""

    lam_n: Any
    lam_t: Any
    frozen_lam_t: Any
    psi_n: Any
    psi_t: Any


def _law_terms(law: Law, Pn, Pt, Pn_k, mu) -> _LawTerms:
    """The multipliers and energy densities of ``law`` (see the module docstring); ``Pn_k``:
    P_n of the frozen fixed-point iterate."""
    if law is Law.TIED:
        return _LawTerms(Pn, Pt, None, 0.5 * Pn ** 2, 0.5 * Pt ** 2)
    lam_n = _neg(Pn)
    psi_n = 0.5 * lam_n ** 2
    if law is Law.FRICTIONLESS:
        return _LawTerms(lam_n, None, None, psi_n, None)
    if law is Law.STICK:
        return _LawTerms(lam_n, ufl.conditional(ufl.le(Pn, 0.0), Pt, 0.0),
                         ufl.conditional(ufl.le(Pn_k, 0.0), Pt, 0.0), psi_n,
                         ufl.conditional(ufl.le(Pn_k, 0.0), 0.5 * Pt ** 2, 0.0))
    s_k = -mu * _neg(Pn_k)
    # the Huber function of threshold s_k: its derivative is the projection onto [-s_k, s_k]
    huber = ufl.conditional(ufl.le(abs(Pt), s_k), 0.5 * Pt ** 2, s_k * abs(Pt) - 0.5 * s_k ** 2)
    return _LawTerms(lam_n, _clip(Pt, -mu * lam_n), _clip(Pt, s_k), psi_n, huber)
