"""Electrostatic analogies: a grounded and a charged disk in a quadrupolar external potential.

The external potential psi_ext = psi_0 r^2 cos 2phi plays the host saddle (psi_0 = Delta c_0 / 4),
the potential outside the disk the interface height, eps_0 the tension.  The energy U is the
charges' energy (1/2) int rho psi dA, evaluated directly and by Green's identity on the disk
r < R.  Both routes agree for every R.  The grounded disk has U = 0 and the charged disk
U = 2 pi eps_0 (q_p^2 - psi_0 q_p a^2).

The analogy is exact, term by term, with the capillary excess area closed angle first (the
paper's closure of the fifth term, ``curved.fifth_term``): the "contested" cross integral is
zero on every disk, as the paper's fifth term is.  With the far interface pinned (the closure
consistent with the torque) the capillary energy has in addition the contact-line integral
-int eta d(h_host)/dr a dphi, which U has not; and U has the field energy inside a charged
disk, which the capillary problem has not.  :func:`analogy_table` sets the terms side by side.
"""

from __future__ import annotations

from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Session, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, PHI, A, R, described, gradient_polar, laplacian_polar
from capsym.sections._laplace import exterior_dirichlet

__all__ = ["analogy_rows", "analogy_table"]

_grounded = partial(
    derivation, section=PAPER["electrostatics"], subsection="A grounded disk in an external potential"
)
_charged = partial(
    derivation,
    section=PAPER["electrostatics"],
    subsection="A charged disk in an external potential: Handle with care",
)

psi0 = sp.Symbol("psi_0", real=True)
qp = sp.Symbol("q_p", real=True)
eps0 = sp.Symbol("epsilon_0", positive=True)
R_out = sp.Symbol("R", positive=True)  # radius of the disk of integration, R > a
U = sp.Symbol("U")
psi = sp.Symbol("psi")
sigma = sp.Symbol("sigma_s")

_SYMBOLS = (
    Symbol(psi0, "strength of the external quadrupolar potential psi_ext = psi_0 r^2 cos 2phi", "V/m^2"),
    Symbol(qp, "amplitude of the quadrupolar potential on the disk's edge", "V"),
    Symbol(eps0, "permittivity of free space", "F/m"),
    Symbol(R_out, "radius of the disk r < R over which the energy is integrated (R > a)", "m"),
)
_PLANE = "two-dimensional electrostatics in the plane of the disk (the paper's setting)"


def _described(expr: sp.Expr) -> tuple[Symbol, ...]:
    return described(*_SYMBOLS, among=expr)


def external() -> sp.Expr:
    """The applied potential psi_ext = psi_0 r^2 cos 2phi (eq. ext)."""
    return psi0 * R**2 * sp.cos(2 * PHI)


def _dot(u: sp.Expr, v: sp.Expr) -> sp.Expr:
    return gradient_polar(u).dot(gradient_polar(v))


def _area(integrand: sp.Expr, inner, outer) -> sp.Integral:
    return sp.Integral(integrand * R, (PHI, 0, 2 * sp.pi), (R, inner, outer))


def _circle(integrand: sp.Expr, radius) -> sp.Integral:
    """The contour integral of ``integrand`` (a radial flux density) over r = radius."""
    return sp.Integral(integrand.subs(R, radius) * radius, (PHI, 0, 2 * sp.pi))


def _grounded_parts() -> tuple[sp.Expr, sp.Expr]:
    solution = exterior_dirichlet(sp.S.Zero, external(), r=R, phi=PHI, a=A)
    return external(), solution.eta


def _charged_parts() -> tuple[sp.Expr, sp.Expr]:
    """(inside, outside) potentials of the charged disk."""
    outside = external() + exterior_dirichlet(qp * sp.cos(2 * PHI), external(), r=R, phi=PHI, a=A).eta
    inside = qp * (R / A) ** 2 * sp.cos(2 * PHI)  # the regular interior continuation of the edge data
    return inside, outside


# -- the grounded disk -------------------------------------------------------------------------


@_grounded("electrostatics.grounded_potential", title="Potential outside a grounded disk")
def grounded_potential(d: Derivation):
    ext, induced = _grounded_parts()
    d.step(laplacian_polar(ext, evaluate=False), 0, rule="the applied potential is harmonic")
    d.step(laplacian_polar(induced, evaluate=False), 0, rule="the induced potential is harmonic")
    d.step(sp.Limit(induced, R, sp.oo), 0, rule="the induced potential decays at infinity")
    d.step(sp.Subs(ext + induced, R, A), 0, rule="the disk is grounded: psi(a) = 0")
    potential = d.step(
        ext + induced, psi0 * (R**2 - A**4 / R**2) * sp.cos(2 * PHI), rule="applied and induced together"
    )
    printed = psi0 * (R**2 - A**4 / R**2) * sp.cos(2 * PHI)
    return d.result(
        psi,
        potential,
        symbols=_described(potential),
        conditions=(_PLANE, "r >= a; psi = 0 for r < a"),
        printed=printed,
        printed_tex=r"{{\psi _0}\left({{r^2} - \frac{{{a^4}}}{{{r^2}}}}\right)\cos 2\phi ,}&{r \ge a}",
        verdict=Verdict.AGREES,
    )


@_grounded(
    "electrostatics.grounded_induced", title="The induced potential of the grounded disk", label="induced"
)
def grounded_induced(d: Derivation):
    potential = d.use("electrostatics.grounded_potential").rhs
    induced = d.step(
        potential - external(), _grounded_parts()[1], rule="psi_induced = psi - psi_ext (eq. decomposition)"
    )
    return d.result(
        sp.Symbol(r"\psi_{induced}"),
        induced,
        symbols=_described(induced),
        conditions=(_PLANE, "r >= a"),
        printed=-psi0 * A**4 / R**2 * sp.cos(2 * PHI),
        printed_tex=r"{\psi _{induced}} =  - {\psi _0}\frac{{{a^4}}}{{{r^2}}}\cos 2\phi,~~{\rm{for}}~r\ge a.",
        verdict=Verdict.AGREES,
    )


def _surface_charge(d: Derivation, inside: sp.Expr, outside: sp.Expr) -> sp.Expr:
    jump = d.step(
        (sp.diff(inside, R) - sp.diff(outside, R)).subs(R, A),
        sp.expand((sp.diff(inside, R) - sp.diff(outside, R)).subs(R, A)),
        rule="Maxwell's condition: sigma_s / eps_0 is the jump e_r . (grad psi_inside - grad psi_outside) at r = a",
    )
    return eps0 * jump


@_grounded("electrostatics.grounded_charge", title="Surface charge induced on the grounded disk")
def grounded_charge(d: Derivation):
    potential = d.use("electrostatics.grounded_potential").rhs
    charge = d.step(
        _surface_charge(d, sp.S.Zero, potential),
        -4 * eps0 * psi0 * A * sp.cos(2 * PHI),
        rule="psi = 0 inside, so sigma_s = -eps_0 e_r . grad psi(r >= a) at r = a",
    )
    return d.result(
        sigma,
        charge,
        symbols=_described(charge),
        conditions=(_PLANE,),
        printed=-4 * eps0 * psi0 * A * sp.cos(2 * PHI),
        printed_tex=r"{\sigma _s} =  - 4{\epsilon _0}{\psi _0}a\cos 2\phi.",
        verdict=Verdict.AGREES,
    )


def _direct(charge: sp.Expr, potential_at_edge: sp.Expr) -> sp.Integral:
    """(1/2) int rho psi dA with rho = sigma_s delta(r - a): the delta integrated out, the whole
    charge counted (the disk r < R with R > a contains the circle r = a)."""
    return sp.Integral(charge * potential_at_edge * A / 2, (PHI, 0, 2 * sp.pi))


@_grounded("electrostatics.grounded_direct_integrand", title="The grounded disk's direct energy integrand")
def grounded_direct_integrand(d: Derivation):
    charge = d.use("electrostatics.grounded_charge").rhs
    potential = d.use("electrostatics.grounded_potential").rhs
    integrand = d.step(
        charge * potential * R / 2,
        -2 * eps0 * psi0**2 * A * (R**3 - A**4 / R) * sp.cos(2 * PHI) ** 2,
        rule="(1/2) sigma_s psi r, before the delta function sets r = a",
    )
    printed = -2 * eps0 * psi0**2 * A * (R**3 - A**4 / R) * sp.cos(PHI) ** 2
    return d.result(
        sp.Symbol(r"\frac{1}{2}\sigma_s \psi r"),
        integrand,
        symbols=_described(integrand),
        conditions=(_PLANE,),
        printed=printed,
        printed_tex=r"&=  - 2{\epsilon _0}\psi _0^2a\int_a^R {\delta (r - a)\left({{r^3} - \frac{{{a^4}}}{r}}\right){\rm{d}}r\left( {\int_0^{2\pi } {{{\cos }^2}\phi {\rm{d}}\phi } } \right)}  = 0,",
        verdict=Verdict.TYPO,
        differs_by=integrand - printed,
        reason="The angular factor is cos^2 2phi, not cos^2 phi (both potential and charge vary as cos 2phi); "
        "the value, 0, is unaffected because r^3 - a^4/r vanishes at r = a. The radial integral "
        "from a, with the delta function at its end point, is better taken from 0 (as the charged case does).",
    )


@_grounded("electrostatics.grounded_energy_direct", title="Energy of the grounded disk, directly")
def grounded_energy_direct(d: Derivation):
    charge = d.use("electrostatics.grounded_charge").rhs
    potential = d.use("electrostatics.grounded_potential").rhs
    energy = d.step(
        _direct(charge, potential.subs(R, A)),
        0,
        rule="U = (1/2) int rho psi dA: the only charge sits where psi = 0",
        by=Check.INTEGRAL,
    )
    return d.result(
        U,
        energy,
        symbols=(),
        conditions=(_PLANE, "any R > a"),
        printed=sp.S.Zero,
        printed_tex=r"\text{The above integral is zero since the potential at the disk surface is zero.}",
        verdict=Verdict.AGREES,
    )


def _green(d: Derivation, inside: sp.Expr | None, outside: sp.Expr) -> sp.Expr:
    """-(eps_0/2) (contour at R of psi dpsi/dr) + (eps_0/2) int |grad psi|^2 over r < R."""
    boundary = -eps0 / 2 * _circle(outside * sp.diff(outside, R), R_out)
    field = eps0 / 2 * _area(_dot(outside, outside), A, R_out)
    if inside is not None:
        field += eps0 / 2 * _area(_dot(inside, inside), 0, A)
    return boundary + field


@_grounded(
    "electrostatics.grounded_energy_green",
    title="Energy of the grounded disk by Green's identity",
    label="en-elc",
)
def grounded_energy_green(d: Derivation):
    outside = d.use("electrostatics.grounded_potential").rhs
    d.step(
        -eps0 / 2 * _circle(outside * sp.diff(outside, R), A),
        0,
        rule="the contour integral on the disk's edge vanishes: psi(a) = 0",
        by=Check.INTEGRAL,
    )
    boundary = d.step(
        _circle(outside * sp.diff(outside, R), R_out),
        2 * sp.pi * psi0**2 * (R_out**4 - A**8 / R_out**4),
        rule="the contour integral on r = R",
        by=Check.INTEGRAL,
    )
    field = d.step(
        _area(_dot(outside, outside), A, R_out),
        2 * sp.pi * psi0**2 * (R_out**4 - A**8 / R_out**4),
        rule="the field integral over the annulus a < r < R",
        by=Check.INTEGRAL,
    )
    energy = d.step(
        _green(d, None, outside),
        -eps0 / 2 * boundary + eps0 / 2 * field,
        rule="U = -(eps_0/2) contour of psi grad psi . n + (eps_0/2) int (grad psi)^2 (eq. en-elc), r < R",
        by=Check.INTEGRAL,
    )
    energy = d.step(
        energy,
        d.use("electrostatics.grounded_energy_direct").rhs,
        rule="the same as the direct route, for every R",
    )
    return d.result(
        U,
        energy,
        symbols=(),
        conditions=(_PLANE, "any R > a; each term grows as R^4, their difference is zero"),
        verdict=Verdict.NOT_PRINTED,
    )


@_grounded("electrostatics.hole_integral", title="The external field's energy over the disk", label="1aa")
def hole_integral(d: Derivation):
    value = d.step(
        _area(_dot(external(), external()) / 2, 0, A),
        sp.pi * psi0**2 * A**4,
        rule="integrate |grad psi_ext|^2 / 2 over the disk r < a",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol(r"I_{1aa}"),
        value,
        symbols=_described(value),
        conditions=(_PLANE,),
        printed=sp.pi * psi0**2 * A**4,
        printed_tex=r"&\int_0^a {\int_0^{2\pi } {\frac{{{{(\nabla {\psi _{ext}})}^2}}}{2}r{\rm{d}}\phi {\rm{d}}r} }  = \pi \psi _0^2{a^4},",
        verdict=Verdict.AGREES,
    )


@_grounded(
    "electrostatics.induced_integral", title="The induced field's energy outside the disk", label="2aa"
)
def induced_integral(d: Derivation):
    induced = d.use("electrostatics.grounded_induced").rhs
    value = d.step(
        _area(_dot(induced, induced) / 2, A, R_out),
        sp.pi * psi0**2 * (A**4 - A**8 / R_out**4),
        rule="integrate |grad psi_induced|^2 / 2 over the annulus a < r < R",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol(r"I_{2aa}"),
        value,
        symbols=_described(value),
        conditions=(_PLANE,),
        printed=sp.pi * psi0**2 * (A**4 - A**8 / R_out**4),
        printed_tex=r"&\int_a^R {\int_0^{2\pi } {\frac{{{{(\nabla {\psi _{induced}})}^2}}}{2}rd\phi {\rm{d}}r} }  = \pi \psi _0^2\left({{a^4} - \frac{{{a^8}}}{{{R^4}}}}\right),",
        verdict=Verdict.AGREES,
    )


@_grounded("electrostatics.cross_integrand", title="The integrand of the contested cross integral")
def cross_integrand(d: Derivation):
    induced = d.use("electrostatics.grounded_induced").rhs
    integrand = d.step(
        _dot(external(), induced),
        4 * psi0**2 * A**4 / R**2 * (sp.cos(2 * PHI) ** 2 - sp.sin(2 * PHI) ** 2),
        rule="grad psi_ext . grad psi_induced in polar components",
    )
    printed = 4 * psi0**2 * A**4 / R**2 * (sp.cos(PHI) ** 2 - sp.sin(PHI) ** 2)
    return d.result(
        sp.Symbol(r"\nabla\psi_{ext}\cdot\nabla\psi_{induced}"),
        integrand,
        symbols=_described(integrand),
        conditions=(_PLANE, "r >= a"),
        printed=printed,
        printed_tex=r"4\psi _0^2\int_a^R {\frac{{{a^4}}}{{{r^2}}}r{\rm{d}}r\int_0^{2\pi } {({{\cos }^2}\phi  - {{\sin }^2}\phi ){\rm{d}}\phi } }  = 0",
        verdict=Verdict.TYPO,
        differs_by=integrand - printed,
        reason="The angular factor is cos^2 2phi - sin^2 2phi = cos 4phi, not cos^2 phi - sin^2 phi; either "
        "integrates to zero over a full turn, so the printed value 0 stands.",
    )


@_grounded("electrostatics.cross_integral", title="The contested cross integral", label="contested")
def cross_integral(d: Derivation):
    integrand = d.use("electrostatics.cross_integrand").rhs
    induced = d.use("electrostatics.grounded_induced").rhs
    value = d.step(
        sp.Integral(integrand * R, (PHI, 0, 2 * sp.pi), (R, A, R_out)),
        0,
        rule="over the annulus a < r < R the angular integral of cos 4phi vanishes at every r",
        by=Check.INTEGRAL,
    )
    d.step(
        sp.Integral(4 * psi0**2 * A**4 / R, (R, A, R_out)),
        4 * psi0**2 * A**4 * sp.log(R_out / A),
        rule="but |integrand| r ~ 1/r: the integral converges only conditionally as R -> infinity",
        by=Check.INTEGRAL,
    )
    d.step(
        _circle(-induced * sp.diff(external(), R), A) + _circle(induced * sp.diff(external(), R), R_out),
        value,
        rule="Green's first identity (psi_ext harmonic): the edge term 2 pi psi_0^2 a^4 and the term on r = R, "
        "-2 pi psi_0^2 a^4, cancel; the disk's own condition fixes psi_induced, no far boundary pins it",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol(r"I_{contested}"),
        value,
        symbols=(),
        conditions=(_PLANE, "integrated over concentric disks r < R (angle first)"),
        printed=sp.S.Zero,
        printed_tex=r"\int_a^R {\int_0^{2\pi } {\nabla {\psi _{ext}}\cdot\nabla {\psi _{induced}}r{\rm{d}}\phi {\rm{d}}r} }",
        verdict=Verdict.AGREES,
    )


@_grounded(
    "electrostatics.grounded_energy_decomposed",
    title="Energy of the grounded disk from the decomposed field",
    label="energy-1",
)
def grounded_energy_decomposed(d: Derivation):
    ext = external()
    induced = d.use("electrostatics.grounded_induced").rhs
    hole = d.use("electrostatics.hole_integral").rhs
    own = d.use("electrostatics.induced_integral").rhs
    cross = d.use("electrostatics.cross_integral").rhs
    d.step(
        _circle(induced * sp.diff(ext, R) + ext * sp.diff(induced, R), R_out),
        0,
        rule="the mixed contour integral on r = R (second term of eq. c-int): its integrand is exactly zero",
        by=Check.INTEGRAL,
    )
    tail = d.step(
        _circle(induced * sp.diff(induced, R), R_out),
        -2 * sp.pi * psi0**2 * A**8 / R_out**4,
        rule="the induced contour integral on r = R (third term of eq. c-int), O(R^-4)",
        by=Check.INTEGRAL,
    )
    d.step(
        _circle(ext * sp.diff(ext, R), R_out),
        _area(_dot(ext, ext), 0, R_out),
        rule="the external contour integral is the external field's integral over r < R (psi_ext harmonic)",
        by=Check.INTEGRAL,
    )
    finite = eps0 * (own + cross - hole) - eps0 / 2 * tail
    energy = d.step(
        finite,
        d.use("electrostatics.grounded_energy_green").rhs,
        rule="eq. energy-1 with the induced contour term kept: for every R it is the energy by Green's identity",
    )
    d.step(
        sp.Limit(eps0 * (own + cross - hole), R_out, sp.oo),
        energy,
        rule="as printed (the induced contour term dropped), eq. energy-1 holds only as R -> infinity",
    )
    return d.result(
        U,
        energy,
        symbols=(),
        conditions=(_PLANE, "R -> infinity for the printed form of eq. energy-1"),
        printed=sp.S.Zero,
        printed_tex=r"\text{eq.~(\ref{energy-1}) requires that  $U=0$}",
        verdict=Verdict.AGREES,
    )


# -- the charged disk --------------------------------------------------------------------------


@_charged("electrostatics.charged_potential", title="Potential outside the charged disk")
def charged_potential(d: Derivation):
    inside, outside = _charged_parts()
    d.step(laplacian_polar(outside, evaluate=False), 0, rule="psi_outside is harmonic")
    d.step(sp.Limit(outside - external(), R, sp.oo), 0, rule="psi_outside - psi_ext decays at infinity")
    d.step(outside.subs(R, A), qp * sp.cos(2 * PHI), rule="the quadrupolar potential on the edge")
    d.step(outside.subs(R, A), inside.subs(R, A), rule="continuous at the edge (eq. eq-pot)")
    outside = d.step(
        outside,
        qp * A**2 / R**2 * sp.cos(2 * PHI) + psi0 * (R**2 - A**4 / R**2) * sp.cos(2 * PHI),
        rule="written out: the edge's own quadrupole and the grounded disk's potential",
    )
    printed = qp * A**2 / R**2 * sp.cos(2 * PHI) + psi0 * (R**2 - A**4 / R**2) * sp.cos(2 * PHI)
    return d.result(
        sp.Symbol(r"\psi^{outside}"),
        outside,
        symbols=_described(outside),
        conditions=(_PLANE, "r >= a"),
        printed=printed,
        printed_tex=r"&{\psi ^{outside}} = q_p\frac{a^2}{r^2}\cos 2\phi+{\psi _0}({r^2} - \frac{{{a^4}}}{{{r^2}}})\cos 2\phi,",
        verdict=Verdict.AGREES,
    )


@_charged("electrostatics.charged_inside", title="Potential inside the charged disk")
def charged_inside(d: Derivation):
    inside, outside = _charged_parts()
    d.step(laplacian_polar(inside, evaluate=False), 0, rule="psi_inside is harmonic")
    d.step(sp.Subs(inside, R, 0), 0, rule="and finite at the centre, so it is r^2 times the edge mode")
    inside = d.step(
        (R / A) ** 2 * sp.Subs(outside, R, A),
        qp * R**2 / A**2 * sp.cos(2 * PHI),
        rule="the edge value of the outer potential, continued inside as (r/a)^2 (the regular cos 2phi mode)",
    )
    return d.result(
        sp.Symbol(r"\psi^{inside}"),
        inside,
        symbols=_described(inside),
        conditions=(_PLANE, "r <= a"),
        printed=qp * R**2 / A**2 * sp.cos(2 * PHI),
        printed_tex=r"&{\psi ^{inside}} = q_p\frac{r^2}{a^2}\cos 2\phi",
        verdict=Verdict.AGREES,
    )


@_charged("electrostatics.charged_charge", title="Surface charge of the charged disk", label="maxwel")
def charged_charge(d: Derivation):
    inside = d.use("electrostatics.charged_inside").rhs
    outside = d.use("electrostatics.charged_potential").rhs
    charge = d.step(
        _surface_charge(d, inside, outside),
        4 * eps0 * (qp / A - psi0 * A) * sp.cos(2 * PHI),
        rule="gather the cos 2phi mode",
    )
    return d.result(
        sigma,
        charge,
        symbols=_described(charge),
        conditions=(_PLANE,),
        printed=4 * eps0 * (qp / A - psi0 * A) * sp.cos(2 * PHI),
        printed_tex=r"{\sigma _s} = 4\epsilon_0(\frac{q_p}{a}- {\psi _0}a)\cos 2\phi.",
        verdict=Verdict.AGREES,
    )


@_charged("electrostatics.charged_energy_direct", title="Energy of the charged disk, directly", label="en-r")
def charged_energy_direct(d: Derivation):
    charge = d.use("electrostatics.charged_charge").rhs
    inside = d.use("electrostatics.charged_inside").rhs
    energy = d.step(
        _direct(charge, inside.subs(R, A)),
        2 * sp.pi * eps0 * (qp**2 - psi0 * qp * A**2),
        rule="U = (1/2) int sigma_s delta(r - a) psi r dphi dr over r < R, any R > a",
        by=Check.INTEGRAL,
    )
    return d.result(
        U,
        energy,
        symbols=_described(energy),
        conditions=(_PLANE, "any R > a"),
        printed=2 * sp.pi * eps0 * (qp**2 - psi0 * qp * A**2),
        printed_tex=r"= 2\pi {\epsilon _0}\left({q_p^2 - {\psi _0}{q_p}{a^2}}\right),",
        verdict=Verdict.AGREES,
    )


@_charged("electrostatics.inside_integral", title="The field energy inside the charged disk")
def inside_integral(d: Derivation):
    inside = d.use("electrostatics.charged_inside").rhs
    value = d.step(
        _area(_dot(inside, inside), 0, A),
        2 * sp.pi * qp**2,
        rule="integrate |grad psi_inside|^2 over the disk r < a",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol(r"I_P"),
        value,
        symbols=_described(value),
        conditions=(_PLANE,),
        printed=2 * sp.pi * qp**2,
        printed_tex=r"{{{(\nabla {\psi ^{inside}})}^2}{\rm{d}}A = \int_0^{2\pi } {({{\cos }^2}2\phi  + {{\sin }^2}2\phi ){\rm{d}}\phi \int_0^a {\frac{{4q_p^2}}{{{a^4}}}{r^3}{\rm{d}}r}  = 2\pi } } q_p^2,",
        verdict=Verdict.AGREES,
    )


@_charged(
    "electrostatics.charged_energy_green",
    title="Energy of the charged disk by Green's identity",
    label="en-elc-1",
)
def charged_energy_green(d: Derivation):
    inside = d.use("electrostatics.charged_inside").rhs
    outside = d.use("electrostatics.charged_potential").rhs
    energy = d.step(
        _green(d, inside, outside),
        d.use("electrostatics.charged_energy_direct").rhs,
        rule="U = -(eps_0/2) contour at r = R + (eps_0/2)(field inside + field in a < r < R): the direct value, "
        "for every R",
        by=Check.INTEGRAL,
    )
    return d.result(
        U,
        energy,
        symbols=_described(energy),
        conditions=(_PLANE, "any R > a"),
        verdict=Verdict.NOT_PRINTED,
    )


def _charged_split() -> tuple[sp.Expr, sp.Expr]:
    """The charged disk's outside potential less psi_ext: its own quadrupole and the induced part."""
    return qp * A**2 / R**2 * sp.cos(2 * PHI), _grounded_parts()[1]


@_charged("electrostatics.charged_own_integral", title="The edge quadrupole's own field energy")
def charged_own_integral(d: Derivation):
    own, _ = _charged_split()
    value = d.step(
        _area(_dot(own, own) / 2, A, sp.oo),
        sp.pi * qp**2,
        rule="integrate |grad psi_qp|^2 / 2 over r > a, psi_qp = q_p (a/r)^2 cos 2phi",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol("I_{qp}"),
        value,
        symbols=_described(value),
        conditions=(_PLANE,),
        verdict=Verdict.NOT_PRINTED,
    )


@_charged(
    "electrostatics.charged_cross_integral", title="The edge quadrupole's interaction with the induced field"
)
def charged_cross_integral(d: Derivation):
    own, induced = _charged_split()
    value = d.step(
        _area(_dot(own, induced), A, sp.oo),
        -2 * sp.pi * psi0 * qp * A**2,
        rule="integrate grad psi_qp . grad psi_induced over r > a (absolutely convergent)",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol(r"I_{qp,ind}"),
        value,
        symbols=_described(value),
        conditions=(_PLANE,),
        verdict=Verdict.NOT_PRINTED,
    )


@_charged("electrostatics.charged_outside_energy", title="The charged disk's energy less the field inside it")
def charged_outside_energy(d: Derivation):
    outside = d.use("electrostatics.charged_potential").rhs
    own, induced = _charged_split()
    d.step(outside, external() + own + induced, rule="psi_outside = psi_ext + psi_qp + psi_induced")
    inside_part = eps0 / 2 * d.use("electrostatics.inside_integral").rhs
    total = d.use("electrostatics.charged_energy_green").rhs
    rest = d.step(
        -eps0 / 2 * _circle(outside * sp.diff(outside, R), R_out)
        + eps0 / 2 * _area(_dot(outside, outside), A, R_out),
        total - inside_part,
        rule="the contour integral and the field outside, which the paper likens to the capillary energy",
        by=Check.INTEGRAL,
    )
    d.step(
        sp.Integral(sp.expand(_dot(external(), own + induced) * R), (PHI, 0, 2 * sp.pi), (R, A, R_out)),
        0,
        rule="the applied field's cross integral with psi_qp + psi_induced vanishes on every disk, as eq. contested",
        by=Check.INTEGRAL,
    )
    terms = (
        d.use("electrostatics.charged_own_integral").rhs
        + d.use("electrostatics.charged_cross_integral").rhs
        + sp.limit(d.use("electrostatics.induced_integral").rhs, R_out, sp.oo)
        + d.use("electrostatics.cross_integral").rhs
        - d.use("electrostatics.hole_integral").rhs
    )
    value = d.step(
        rest,
        eps0 * terms,
        rule="decomposed as eq. energy-1 (R -> infinity): own field, quadrupole-induced, induced, contested "
        "(zero) and minus the hole",
    )
    value = d.step(value, sp.pi * eps0 * qp**2 - 2 * sp.pi * eps0 * psi0 * qp * A**2, rule="evaluate")
    return d.result(
        sp.Symbol(r"U - \frac{\epsilon_0}{2} I_P"),
        value,
        symbols=_described(value),
        conditions=(_PLANE, "any R > a"),
        verdict=Verdict.NOT_PRINTED,
    )


@_charged("electrostatics.energy_terms", title="The energy term by term, on the disk r < R")
def energy_terms(d: Derivation):
    outside = d.use("electrostatics.charged_potential").rhs
    quadrupole, induced = _charged_split()
    R_inf = {R_out: sp.oo}
    own = d.use("electrostatics.charged_own_integral").rhs
    cross = d.use("electrostatics.charged_cross_integral").rhs
    hole = d.use("electrostatics.hole_integral").rhs
    inside = d.use("electrostatics.inside_integral").rhs
    contested = d.use("electrostatics.cross_integral").rhs
    field = d.use("electrostatics.induced_integral").rhs
    own_R = d.step(
        _area(_dot(quadrupole, quadrupole) / 2, A, R_out),
        own - sp.pi * qp**2 * A**4 / R_out**4,
        rule="the edge quadrupole's field energy on a < r < R",
        by=Check.INTEGRAL,
    )
    cross_R = d.step(
        _area(_dot(quadrupole, induced), A, R_out),
        cross * (1 - A**4 / R_out**4),
        rule="its interaction with the induced field on a < r < R",
        by=Check.INTEGRAL,
    )
    tail = d.step(
        _circle((outside - external()) * sp.diff(outside - external(), R), R_out),
        -2 * sp.pi * (qp - psi0 * A**2) ** 2 * A**4 / R_out**4,
        rule="the decaying part's own contour integral on r = R, which eq. energy-1 drops as R -> infinity",
        by=Check.INTEGRAL,
    )
    gathered = sp.Matrix(
        [
            eps0 * own_R,
            eps0 * cross_R,
            eps0 * field,
            eps0 * contested,
            -eps0 * hole,
            eps0 * inside / 2,
            -eps0 * tail / 2,
        ]
    )
    terms = d.step(
        gathered,
        gathered.applyfunc(sp.expand),
        rule="each term is epsilon_0 times a checked integral (on a < r < R, the contour, or a result used), expanded",
    )
    d.step(
        sum(terms),
        d.use("electrostatics.charged_energy_green").rhs,
        rule="Green's identity regrouped as eq. energy-1, the contour term of the decaying part kept: U for every R",
    )
    d.step(
        terms.subs(R_inf),
        sp.Matrix(
            [eps0 * own, eps0 * cross, eps0 * field.subs(R_inf), 0, -eps0 * hole, eps0 * inside / 2, 0]
        ),
        rule="as R -> infinity",
    )
    return d.result(
        sp.Symbol(r"(U_{qp}, U_{qp,ind}, U_{ind}, U_{contested}, U_{hole}, U_P, U_{\partial})"),
        terms,
        symbols=_described(terms),
        conditions=(_PLANE, "R > a"),
        verdict=Verdict.NOT_PRINTED,
    )


#: the analogy's dictionary, capillary symbol -> electrostatic one
def _dictionary():
    from capsym.sections import curved

    return {curved.dc0: 4 * psi0, curved.h_qp: qp, curved.alpha: 0, GAMMA: eps0, curved.H0: 0}


@derivation(
    "electrostatics.analogy_gap",
    title="The capillary energy less its electrostatic analogue",
    section=PAPER["electrostatics"],
)
def analogy_gap(d: Derivation):
    from capsym.sections import curved

    d.premise(
        sp.Tuple(sp.Symbol("h"), curved.dc0 / 4, curved.h_qp, GAMMA),
        sp.Tuple(psi, psi0, qp, eps0),
        rule="the analogy: the height is the potential outside the disk, the host saddle (Delta c_0/4) r^2 cos 2phi "
        "the applied potential, the pinned quadrupole the edge potential, the tension the permittivity",
    )
    angle_first = (
        sum(d.use(k).rhs for k in ("curved.hole_term", "curved.induced_term", "curved.cross_term"))
        + d.use("planar.distortion_energy").rhs / GAMMA
    )
    electric = d.use("electrostatics.charged_outside_energy").rhs
    d.step(
        (GAMMA * angle_first).subs(_dictionary()),
        electric,
        rule="the capillary excess area with the fifth term taken angle first (zero, as printed), plus "
        "E_dist = gamma pi h_qp^2, is term by term the charged disk's energy outside it",
    )
    pinned = GAMMA * d.use("curved.fifth_term").rhs
    gap = d.step(
        (GAMMA * angle_first + pinned).subs(_dictionary()) - electric,
        -2 * sp.pi * eps0 * psi0 * qp * A**2 + 2 * sp.pi * eps0 * psi0**2 * A**4,
        rule="with the far interface pinned the capillary energy has the fifth term as well; U has no such term",
    )
    return d.result(
        sp.Symbol(r"\Delta E_{pinned} - (U - \frac{\epsilon_0}{2} I_P)"),
        gap,
        symbols=_described(gap),
        conditions=(_PLANE, "alpha = 0", "zero mean curvature"),
        verdict=Verdict.NOT_PRINTED,
    )


@derivation(
    "electrostatics.grounded_analogy",
    title="The grounded disk's capillary counterpart: a flat disk pinned in a saddle",
    section=PAPER["electrostatics"],
)
def grounded_analogy(d: Derivation):
    from capsym.sections import curved

    E0 = sp.Symbol(r"\Delta E_0")
    flat = d.step(
        (d.use("curvature_energy.aligned").rhs - E0).subs(curved.h_qp, 0),
        GAMMA * sp.pi * curved.dc0**2 * A**4 / 8,
        rule="the curvature energy of a flat pinned disk (h_qp = 0), far interface pinned (curvature_energy.aligned)",
    )
    gap = d.use("electrostatics.analogy_gap").rhs
    d.step(
        sp.Subs(flat, (curved.dc0, GAMMA), (4 * psi0, eps0)),
        gap.subs(qp, 0),
        rule="it is the analogy's gap at q_p = 0: U = 0 answers to the fifth term taken angle first, not pinned",
    )
    return d.result(
        sp.Symbol(r"\Delta E_{flat}"),
        flat,
        symbols=described(curved._HOST[1], among=flat),
        conditions=(_PLANE, "zero mean curvature", "the far interface pinned to the host"),
        printed=sp.S.Zero,
        printed_tex=r"\text{we find $U=0$ is analogous to the capillary energy for the disk with a pinned contact line}",
        verdict=Verdict.SUBTLE,
        reason="U = 0 is the capillary energy only with the conditionally convergent fifth term taken angle first "
        "(the paper's closure, which the electrostatic U shares: eq. contested vanishes on every disk). With the far "
        "interface pinned, the closure consistent with the torque (curved.fifth_term), a flat disk pinned in a "
        "saddle costs gamma pi Delta c_0^2 a^4 / 8 > 0, as Dirichlet's principle requires; the analogy holds term "
        "by term for the other terms (electrostatics.term_by_term).",
    )


@derivation(
    "electrostatics.term_by_term",
    title="The analogy term by term, and the term without a capillary counterpart",
    section=PAPER["electrostatics"],
)
def term_by_term(d: Derivation):
    from capsym.sections import curved

    scene = {curved.alpha: 0, curved.H0: 0}
    total = sp.S.Zero
    for cap_text, cap_key, ele_text, ele in _ROWS:
        if cap_key is None or ele is None:
            continue
        key, _, form = cap_key.partition(":")
        result = d.use(key)
        value = result.printed if form == "printed" else result.rhs
        value = value if key.startswith("planar.") else GAMMA * value
        electric = sp.limit(ele[1] * eps0 * d.use(ele[0]).rhs, R_out, sp.oo)
        mapping = _dictionary()
        d.step(
            sp.Subs(value.subs(scene), tuple(mapping), tuple(mapping.values())),
            electric,
            rule=f"{cap_text} is {ele_text} under the analogy",
        )
        total += electric
    inside = eps0 / 2 * d.use("electrostatics.inside_integral").rhs
    rest = d.step(
        d.use("electrostatics.charged_energy_direct").rhs - total,
        inside,
        rule="U less the terms with a capillary counterpart: the field inside the charged disk, which the "
        "capillary problem (no height inside the contact line) has not",
    )
    return d.result(
        sp.Symbol(r"U - U_{analogue}"),
        rest,
        symbols=_described(rest),
        conditions=(_PLANE, "R -> infinity", "the capillary fifth term taken angle first (as printed)"),
        verdict=Verdict.NOT_PRINTED,
    )


# -- the term-by-term table --------------------------------------------------------------------

_ROWS = (
    # capillary term, its result key, electrostatic term, its result key and factor
    (
        "hole under the particle, $-\\gamma\\int_P (\\nabla h_{host})^2/2$ (eq. host-11)",
        "curved.hole_term",
        "$-\\epsilon_0\\int_P (\\nabla\\psi_{ext})^2/2$ (eq. 1aa)",
        ("electrostatics.hole_integral", -1),
    ),
    (
        "induced disturbance, $\\gamma\\int (\\nabla\\eta_{ind})^2/2$",
        "curved.induced_term",
        "$\\epsilon_0\\int (\\nabla\\psi_{induced})^2/2$ (eq. 2aa, $R\\to\\infty$)",
        ("electrostatics.induced_integral", 1),
    ),
    (
        "quadrupole-induced, $\\gamma\\int \\nabla\\eta_{qp}\\cdot\\nabla\\eta_{ind}$",
        "curved.cross_term",
        "$\\epsilon_0\\int \\nabla\\psi_{qp}\\cdot\\nabla\\psi_{induced}$",
        ("electrostatics.charged_cross_integral", 1),
    ),
    (
        "own distortion, $E_{dist}$ (eq. p2)",
        "planar.distortion_energy",
        "$\\epsilon_0\\int (\\nabla\\psi_{qp})^2/2$",
        ("electrostatics.charged_own_integral", 1),
    ),
    (
        "fifth term $\\gamma\\int\\nabla\\eta\\cdot\\nabla h_{host}$, angle first (as printed)",
        "curved.fifth_term:printed",
        "$\\epsilon_0\\int\\nabla\\psi_{ext}\\cdot\\nabla\\psi_{induced}$ (eq. contested)",
        ("electrostatics.cross_integral", 1),
    ),
    ("fifth term, far interface pinned", "curved.fifth_term", "none", None),
    ("Pieranski's wetting term (eq. p1)", "planar.trapping_energy", "none", None),
    (
        "none",
        None,
        "field inside the charged disk, $\\epsilon_0\\int_P (\\nabla\\psi^{inside})^2/2$",
        ("electrostatics.inside_integral", sp.Rational(1, 2)),
    ),
)


def analogy_rows(
    session: Session | None = None,
) -> list[tuple[str, sp.Expr | None, str, sp.Expr | None, str]]:
    """The capillary and electrostatic energies term by term.

    Each row is (capillary term, its value, electrostatic term, its value, relation).  The
    capillary values are derived results at alpha = 0 and H_0 = 0; the electrostatic ones
    derived results for the charged disk (the grounded disk is q_p = 0) as R -> infinity;
    None where a side has no such term.  The relation is computed, not declared: "equal"
    when the capillary value becomes the electrostatic one under the analogy (Delta c_0 =
    4 psi_0, h_qp = q_p, gamma = eps_0), "differ" when it does not, or which side lacks the
    term.  Deterministic: the same rows on every call.
    """
    from capsym.engine import is_zero
    from capsym.sections import curved

    session = session or Session()
    scene = {curved.alpha: 0, curved.H0: 0}
    rows = []
    for cap_text, cap_key, ele_text, ele in _ROWS:
        cap = None
        if cap_key is not None:
            key, _, form = cap_key.partition(":")
            result = session.derive(key)
            value = result.printed if form == "printed" else result.rhs
            value = value if key.startswith("planar.") else GAMMA * value
            cap = sp.factor(sp.expand(value.subs(scene)))
        value = None
        if ele is not None:
            value = sp.factor(sp.limit(ele[1] * eps0 * session.derive(ele[0]).rhs, R_out, sp.oo))
        if cap is not None and value is not None:
            relation = "equal" if is_zero(cap.subs(_dictionary()) - value) else "differ"
        else:
            relation = "no electrostatic counterpart" if value is None else "no capillary counterpart"
        rows.append((cap_text, cap, ele_text, value, relation))
    return rows


def analogy_table(session: Session | None = None, fmt: str = "markdown") -> str:
    """:func:`analogy_rows` as a Markdown (``fmt="markdown"``) or LaTeX (``fmt="latex"``) table."""
    if fmt not in ("markdown", "latex"):
        raise ValueError(f"fmt must be 'markdown' or 'latex'; got {fmt!r}")
    rows = analogy_rows(session)

    def value(v: sp.Expr | None) -> str:
        if v is None:
            return "none"
        tex = sp.latex(v)
        if fmt == "markdown":
            tex = tex.replace("|", r"\vert ")  # a bar would end the Markdown cell
        return f"${tex}$"

    cells = [(c, value(cv), e, value(ev), rel) for c, cv, e, ev, rel in rows]
    header = ("capillary term", "value", "electrostatic term", "value", "under the analogy")
    if fmt == "markdown":
        lines = ["| " + " | ".join(header) + " |", "|---|---|---|---|---|"]
        lines += ["| " + " | ".join(row) + " |" for row in cells]
    else:
        lines = [r"\begin{tabular}{p{4.4cm}lp{4.4cm}lp{2.4cm}}", " & ".join(header) + r" \\ \hline"]
        lines += [" & ".join(row) + r" \\" for row in cells]
        lines.append(r"\end{tabular}")
    return "\n".join(lines)


# -- numeric functions ------------------------------------------------------------------------

# U / eps_0 depends on a only through s = psi_0 a^2 (a potential) and rho = a / R, so no
# intermediate power of a can overflow when U does not.
_s, _rho = sp.Symbol("s", real=True), sp.Symbol("rho", nonnegative=True)
_SCALED = {psi0: _s / A**2, R_out: A / _rho}
_E_ARGS = (("s", _s), ("qp", qp), ("eps0", eps0))

NUMERIC = (
    Numeric("energy_direct", "electrostatics.charged_energy_direct", _E_ARGS, fix=_SCALED),
    Numeric("energy_terms", "electrostatics.energy_terms", (*_E_ARGS, ("rho", _rho)), fix=_SCALED),
)
