"""Capillary curvature energy: the energy, torque and force of a particle in a curvature field.

The energy is that of ``curved.trapping_energy`` with the fifth term closed by a pinned far
boundary.  The torque is computed independently, from the contact-line integral of the
surface tension at second order in slopes, and agrees with -dE/dalpha only for that closure.
"""

from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, PHI, A, R, described, eps
from capsym.sections.curved import _HOST, _PARTICLE, H0, V_d, alpha, dc0, h_qp, host_field

_curvature = partial(derivation, section=PAPER["curvature_energy"])

E0 = sp.Symbol(r"\Delta E_0")
L = sp.Symbol("L", real=True)  # position along the gradient of the curvature field
dc0_of_L = sp.Function(r"\Delta c_0")(L)
h_fn = sp.Function("h")
_E0 = Symbol(E0, "the energy without the deviatoric coupling: planar and mean-curvature terms", "J")


def _consistent(d: Derivation) -> sp.Expr:
    """E0 plus the deviatoric part of the energy, from curved.trapping_energy (the
    substitutions kept unevaluated, so that the written-out part is checked)."""
    energy = d.use("curved.trapping_energy").rhs
    return d.step(
        E0 + sp.Subs(energy, H0, 0) - sp.Subs(energy, (H0, dc0), (0, 0)),
        E0 - GAMMA * sp.pi * A**2 * h_qp * dc0 * sp.cos(2 * alpha) + GAMMA * sp.pi * dc0**2 * A**4 / 8,
        rule="the part of the trapping energy (curved.trapping_energy) that depends on Delta c_0",
    )


@_curvature(
    "curvature_energy.aligned", title="Curvature capillary energy, aligned quadrupole", label="energy-22"
)
def aligned(d: Derivation):
    energy = d.step(
        sp.Subs(_consistent(d), alpha, 0),
        E0 - GAMMA * sp.pi * A**2 * h_qp * dc0 + GAMMA * sp.pi * dc0**2 * A**4 / 8,
        rule="aligned: alpha = 0",
    )
    return d.result(
        sp.Symbol(r"\Delta E"),
        energy,
        symbols=(_E0, *described(*_HOST[1:2], *_PARTICLE, among=energy)),
        conditions=("constant mean curvature", "quadrupole aligned with the principal axes (alpha = 0)"),
        printed=E0 - GAMMA * sp.pi * A**2 * h_qp * dc0 / 2,
        printed_tex=r"\Delta E = \Delta {E_{0}} - {\gamma _{LV}}\pi {a^2} \frac{{{h_{qp}}\Delta {c_0}}}{2}.",
        verdict=Verdict.SUBTLE,
        differs_by=-GAMMA * sp.pi * A**2 * h_qp * dc0 / 2 + GAMMA * sp.pi * dc0**2 * A**4 / 8,
        reason="The coupling is -gamma pi a^2 h_qp Delta c_0, twice the printed one, once the conditionally "
        "convergent term of the excess area is closed consistently (see curved.fifth_term); the "
        "h_qp-independent +gamma pi Delta c_0^2 a^4 / 8 is the cost of pinning any contact line in a saddle.",
    )


@_curvature(
    "curvature_energy.rotated", title="Curvature capillary energy, rotated quadrupole", label="energy-23"
)
def rotated(d: Derivation):
    energy = _consistent(d)
    return d.result(
        sp.Symbol(r"\Delta E"),
        energy,
        symbols=(_E0, *described(*_HOST[1:2], *_PARTICLE, among=energy)),
        conditions=("constant mean curvature", "alpha measured from the principal axis of c_1"),
        printed=E0 - GAMMA * sp.pi * A**2 * h_qp * dc0 / 2 * sp.cos(2 * alpha),
        printed_tex=r"\Delta E = \Delta {E_0} - {\gamma _{LV}}\pi {a^2}\frac{{{h_{qp}}\Delta {c_0}}}{2}\cos 2{\alpha _1}.",
        verdict=Verdict.SUBTLE,
        differs_by=-GAMMA * sp.pi * A**2 * h_qp * dc0 / 2 * sp.cos(2 * alpha)
        + GAMMA * sp.pi * dc0**2 * A**4 / 8,
        reason="As for energy-22: the consistent coupling -gamma pi a^2 h_qp Delta c_0 cos 2alpha is twice the printed "
        "one, which is what the torque from the contact-line stress (curvature_energy.torque) requires.",
    )


@_curvature("curvature_energy.torque", title="Torque on the particle from the contact-line stress")
def torque(d: Derivation):
    h = h_fn(R, PHI)
    grad_r, grad_phi = sp.diff(eps * h, R), sp.diff(eps * h, PHI) / R
    normal = sp.Matrix([-grad_r, -grad_phi, 1]) / sp.sqrt(1 + grad_r**2 + grad_phi**2)
    tangent = sp.Matrix([0, R, sp.diff(eps * h, PHI)])
    tangent = tangent / sp.sqrt(tangent.dot(tangent))
    conormal_phi = d.step(
        tangent.cross(normal)[1],
        -(eps**2) * sp.diff(h, PHI) * sp.diff(h, R) / R,
        rule="the e_phi part of m = e_t x e_n, with unit vectors, at second order in the slope",
        by=Check.SERIES,
        order=(eps, 3),
    ).subs(eps, 1)
    # (R x m) . e_z = a m_phi for R = a e_r + h e_z; ds = a dphi.
    field = host_field().subs(H0, 0) + d.use("curved.disturbance").rhs
    on_line = conormal_phi.subs(h, field).doit().subs(R, A)
    value = -2 * sp.pi * GAMMA * A**2 * h_qp * dc0 * sp.sin(2 * alpha)
    moment = d.step(
        sp.Integral(sp.expand(GAMMA * A * on_line * A), (PHI, 0, 2 * sp.pi)),
        value,
        rule="T_z = gamma times the contour integral of (R x m) . e_z ds over the contact line",
        by=Check.INTEGRAL,
    )
    consistent = d.use("curvature_energy.rotated").rhs
    d.step(moment, -sp.diff(consistent, alpha), rule="it equals -dE/dalpha of the consistent energy")
    printed = d.use("curvature_energy.rotated").printed
    d.step(
        moment + sp.diff(printed, alpha),
        -sp.pi * GAMMA * A**2 * h_qp * dc0 * sp.sin(2 * alpha),
        rule="but not -dE/dalpha of the printed energy, which is half of it",
    )
    return d.result(
        sp.Symbol("T_z"),
        moment,
        symbols=described(*_HOST[1:2], *_PARTICLE, among=moment),
        conditions=("zero mean curvature (no pressure on the particle)", "second order in slopes"),
        verdict=Verdict.NOT_PRINTED,
    )


def _force(d: Derivation, energy: sp.Expr) -> sp.Expr:
    energy = energy.subs(dc0, dc0_of_L)
    return -sp.diff(energy, L)


_GRADIENT = sp.Symbol(r"\mathrm{d}\Delta c_0/\mathrm{d}L")
_FORCE_SYMBOLS = (Symbol(_GRADIENT, "gradient of the deviatoric curvature along L", "1/m^2"),)
_SLOW = ("a |grad Delta c_0| << Delta c_0 (slowly varying field)", "constant mean curvature")


def _at_gradient(expr: sp.Expr) -> sp.Expr:
    return expr.subs(sp.diff(dc0_of_L, L), _GRADIENT).subs(dc0_of_L, dc0)


@_curvature("curvature_energy.force", title="Force on a particle in a varying deviatoric curvature field")
def force(d: Derivation):
    value = d.step(
        _at_gradient(_force(d, d.use("curvature_energy.rotated").rhs)),
        GAMMA * sp.pi * A**2 * (h_qp * sp.cos(2 * alpha) - A**2 * dc0 / 4) * _GRADIENT,
        rule="F = -dE/dL at fixed orientation, in a field whose principal axes do not turn along L",
    )
    symbols = (*described(*_HOST[1:2], *_PARTICLE, among=value), *_FORCE_SYMBOLS)
    return d.result(sp.Symbol("F_L"), value, symbols=symbols, conditions=_SLOW, verdict=Verdict.NOT_PRINTED)


@_curvature("curvature_energy.force_paper", title="Force implied by the printed curvature energy")
def force_paper(d: Derivation):
    value = d.step(
        _at_gradient(_force(d, d.use("curvature_energy.rotated").printed)),
        GAMMA * sp.pi * A**2 * h_qp * sp.cos(2 * alpha) / 2 * _GRADIENT,
        rule="F = -dE/dL of the printed energy-23, for comparison with what experiments infer",
    )
    symbols = (*described(*_HOST[1:2], *_PARTICLE, among=value), *_FORCE_SYMBOLS)
    return d.result(sp.Symbol("F_L"), value, symbols=symbols, conditions=_SLOW, verdict=Verdict.NOT_PRINTED)


# -- numeric functions ------------------------------------------------------------------------

_ARGS = (("dc0", dc0), ("a", A), ("h", h_qp), ("alpha", alpha), ("gamma", GAMMA))

NUMERIC = (
    Numeric(
        "mean_pinned",
        "curved.trapping_energy",
        (("a", A), ("gamma", GAMMA), ("H0", H0), ("displaced", V_d)),
        fix={sp.Symbol(r"\Delta E_{planar}"): 0, dc0: 0},
    ),
    Numeric(
        "mean_paper",
        "curved.trapping_energy",
        (("a", A), ("gamma", GAMMA), ("H0", H0)),
        fix={sp.Symbol(r"\Delta E_{planar}"): 0, dc0: 0},
        form="printed",
    ),
    Numeric("coupling_pinned", "curvature_energy.rotated", _ARGS, fix={E0: 0}),
    Numeric("coupling_paper", "curvature_energy.rotated", _ARGS, fix={E0: 0}, form="printed"),
    Numeric("torque", "curvature_energy.torque", _ARGS),
    Numeric("force_pinned", "curvature_energy.force", (*_ARGS, ("gradient", _GRADIENT))),
    Numeric("force_paper", "curvature_energy.force_paper", (*_ARGS, ("gradient", _GRADIENT))),
)
