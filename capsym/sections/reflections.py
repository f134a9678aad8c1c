"""Pair interaction on planar interfaces: the method of reflections (the far field).

Particle 1 sits at the origin and particle 2 at distance r12 along the x axis (the line of
centres, from 1 to 2); both angles phi_j and orientations alpha_j are measured from that
axis, counter-clockwise.  A quadrupole is written in the complex variable z = r e^{i phi}
as Re[h a^2 e^{2 i alpha} / z^2], which makes its expansion about the other particle a
binomial series.  This module derives the neighbour's far field at particle 1, the field
reflected by particle 1, the deviatoric curvature the neighbour imposes, and from the
curvature energy (module curvature_energy) the pair energy to O(r_12^-4).
"""

from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, A, described
from capsym.sections._laplace import exterior_dirichlet, shifted_multipole

_reflections = partial(derivation, section=PAPER["pair"], subsection="Method of reflections")

r1 = sp.Symbol("r_1", positive=True)
phi1 = sp.Symbol("phi_1", real=True)
r2 = sp.Symbol("r_2", positive=True)
phi2 = sp.Symbol("phi_2", real=True)
r12 = sp.Symbol("r_12", positive=True)
alpha1, alpha2 = sp.symbols("alpha_1 alpha_2", real=True)
h1, h2 = sp.symbols("h_qp1 h_qp2", real=True)
x, y = sp.symbols("x y", real=True)
eps = sp.Symbol("epsilon", positive=True)
field2 = sp.Symbol("h_2")
eta1 = sp.Symbol("eta_1")

FAR = "a / r12 << 1 (far field)"
_PAIR = (
    Symbol(r1, "distance from the centre of particle 1", "m"),
    Symbol(phi1, "polar angle about particle 1, from the line of centres", "rad"),
    Symbol(r12, "distance between the particle centres", "m"),
    Symbol(alpha1, "orientation of particle 1's quadrupole", "rad"),
    Symbol(alpha2, "orientation of particle 2's quadrupole", "rad"),
    Symbol(h1, "quadrupole amplitude of particle 1 at its contact line", "m"),
    Symbol(h2, "quadrupole amplitude of particle 2 at its contact line", "m"),
)
_TERMS = 3  # constant, dipole and quadrupole: the terms the paper prints


def _polar(expr: sp.Expr) -> sp.Expr:
    return expr.subs({x: r1 * sp.cos(phi1), y: r1 * sp.sin(phi1)}, simultaneous=True)


@_reflections(
    "reflections.far_field", title="The far field of particle 2 about particle 1", label="expansion"
)
def far_field(d: Derivation):
    own = d.premise(
        field2,
        h2 * A**2 / r2**2 * sp.cos(2 * (phi2 - alpha2)),
        rule="particle 2's quadrupole in polar coordinates about its own centre",
    )
    amplitude = h2 * A**2 * sp.exp(2 * sp.I * alpha2)
    z2 = r2 * sp.exp(sp.I * phi2)
    d.step(
        sp.re(sp.expand_complex(amplitude / z2**2)),
        own,
        rule="as the real part of h_qp2 a^2 e^{2 i alpha_2} / z_2^2",
    )
    z1 = r1 * (sp.cos(phi1) + sp.I * sp.sin(phi1))
    series = d.step(
        amplitude / (eps * z1 - r12) ** 2,
        shifted_multipole(amplitude, 2, z=eps * z1, centre=r12, terms=_TERMS),
        rule="z_2 = z_1 - r_12: expand 1/(z_1 - r_12)^2 in powers of z_1 / r_12 (binomial series)",
        by=Check.SERIES,
        order=(eps, _TERMS),
    ).subs(eps, 1)
    terms = (
        h2
        * A**2
        * sum((n + 1) * r1**n / r12 ** (n + 2) * sp.cos(n * phi1 + 2 * alpha2) for n in range(_TERMS))
    )
    terms = d.step(sp.re(sp.expand_complex(series)), terms, rule="take the real part, z_1 = r_1 e^{i phi_1}")
    # The printed Taylor form: value, gradient and Hessian of h_2 at the centre of particle 1.
    cartesian = sp.re(sp.expand_complex(amplitude / (x - r12 + sp.I * y) ** 2))
    at0 = {x: 0, y: 0}
    gradient = [sp.diff(cartesian, v).subs(at0) for v in (x, y)]
    hessian = [[sp.diff(cartesian, u, v).subs(at0) for v in (x, y)] for u in (x, y)]
    taylor = (
        cartesian.subs(at0)
        + gradient[0] * x
        + gradient[1] * y
        + sum(hessian[i][j] * u * v for i, u in enumerate((x, y)) for j, v in enumerate((x, y))) / 2
    )
    d.step(_polar(taylor), terms, rule="the same terms from the Taylor series (eq. taylor) about particle 1")
    printed = (
        h2 * A**2 / r12**2
        - 2 * h2 * A**2 / r12**3 * (sp.cos(2 * alpha2) - sp.sin(2 * alpha2)) * r1 * sp.cos(phi1)
        + 3 * h2 * A**2 / r12**4 * r1**2 * sp.cos(2 * (phi1 + alpha2))
    )
    return d.result(
        field2,
        terms,
        symbols=described(*_PAIR, among=terms),
        conditions=(FAR, "terms to O(r_12^-4); the next is O(r_1^3 / r_12^5)"),
        printed=printed,
        printed_tex=r"{\left. {{h_2}} \right|_{{{\bf{r}}_{12}}}} &= \frac{{{h_{{{qp}_2}}}{a^2}}}{{{r_{12} ^2}}} - "
        r"\frac{{2{h_{{{qp}_2}}}{a^2}}}{{{r_{12} ^3}}}[\cos2\alpha_2-\sin2\alpha_2]{r_1}\cos {\phi _1} \\"
        "\n"
        r"&+ \frac{{3{h_{{{qp}_2}}}{a^2}}}{{{r_{12} ^4}}}r_1^2\cos 2({\phi _1}+\alpha_2).",
        verdict=Verdict.TYPO,
        agrees_when={alpha2: 0},
        differs_by=4 * h2 * A**2 * r1 * sp.cos(phi1) / r12**3,
        reason="The constant term lacks its factor cos 2 alpha_2, and the dipole term is "
        "(2 h_qp2 a^2 / r_12^3) r_1 cos(phi_1 + 2 alpha_2), i.e. cos 2alpha_2 cos phi_1 - sin 2alpha_2 sin phi_1, "
        "not (cos 2alpha_2 - sin 2alpha_2) cos phi_1; its minus sign holds for particle 2 on the negative "
        "axis. The curvature term is right, and the constant (an offset) and the dipole (removed by a tilt) "
        "do not enter the energy; the same dipole recurs in the bipolar boundary conditions.",
    )


def _curvature_term(far: sp.Expr) -> sp.Expr:
    """The part of the far field quadratic in r_1: the neighbour's curvature."""
    return sp.expand(far).coeff(r1, 2) * r1**2


@_reflections(
    "reflections.reflected_field", title="The disturbance around particle 1 in its neighbour's field"
)
def reflected_field(d: Derivation):
    far = d.use("reflections.far_field").rhs
    host = d.step(
        _curvature_term(far),
        3 * h2 * A**2 / r12**4 * r1**2 * sp.cos(2 * (phi1 + alpha2)),
        rule="particle 1 shifts (constant) and tilts (dipole) freely, so only the curvature term acts on it",
    )
    data = h1 * sp.cos(2 * (phi1 - alpha1))
    solution = exterior_dirichlet(data, host, r=r1, phi=phi1, a=A)
    if solution.offset != 0:
        raise ValueError("the quadrupolar boundary data have no constant part")
    eta = solution.eta
    laplacian = sp.Derivative(r1 * sp.Derivative(eta, r1), r1) / r1 + sp.Derivative(eta, (phi1, 2)) / r1**2
    d.step(laplacian, 0, rule="eta_1 is harmonic: each mode of the boundary data continues as (a/r_1)^m")
    d.step((host + eta).subs(r1, A), data, rule="h_1 = host + eta_1 meets the pinned contact line at r_1 = a")
    d.step(sp.Limit(eta * r1, r1, sp.oo), 0, rule="eta_1 decays at infinity")
    eta = d.step(
        eta,
        h1 * A**2 / r1**2 * sp.cos(2 * (phi1 - alpha1))
        - 3 * h2 * A**6 / (r12**4 * r1**2) * sp.cos(2 * (phi1 + alpha2)),
        rule="written out: the pinned quadrupole and the reflection of the neighbour's saddle",
    )
    printed = h1 * A**2 / r1**2 * sp.cos(
        2 * (phi1 - alpha1)
    ) - 3 * h2 * A**2 / r12**4 * A**4 / r1**2 * sp.cos(2 * (phi1 + alpha2))
    return d.result(
        eta1,
        eta,
        symbols=described(*_PAIR, among=eta),
        conditions=(FAR, "particle 1 free to shift and tilt"),
        printed=printed,
        printed_tex=r"&{\eta _1} = {h_{{{qp}_1}}}\frac{{{a^2}}}{{r_1^2}}\cos 2({\phi _1} - {\alpha _1}) - "
        r"\frac{{3{h_{{{qp}_2}}}{a^2}}}{{r_{12}^4}}\frac{{{a^4}}}{{r_1^2}}\cos 2({\phi _1} + {\alpha _2}).",
        verdict=Verdict.AGREES,
    )


@derivation(
    "reflections.neighbour_curvature",
    title="The deviatoric curvature a neighbour imposes",
    section=PAPER["curvature_energy"],
)
def neighbour_curvature(d: Derivation):
    far = d.use("reflections.far_field").rhs
    term = _curvature_term(far)
    cartesian = sp.re(
        sp.expand_complex(3 * h2 * A**2 / r12**4 * sp.exp(2 * sp.I * alpha2) * (x + sp.I * y) ** 2)
    )
    d.step(_polar(cartesian), term, rule="the curvature term in Cartesian coordinates about particle 1")
    hessian = sp.hessian(cartesian, (x, y))
    d.step(
        hessian.trace() / 2,
        0,
        rule="mean curvature H_0 = (c_1 + c_2)/2 = trace/2 vanishes: the field is harmonic",
    )
    root = sp.sqrt(hessian[0, 0] ** 2 + hessian[0, 1] ** 2)
    for sign, name in ((1, "c_1"), (-1, "c_2")):
        d.step(
            (hessian - sign * root * sp.eye(2)).det(),
            0,
            rule=f"{name} = {'+' if sign > 0 else '-'}sqrt(H_xx^2 + H_xy^2) is a principal curvature",
        )
    deviatoric = d.step(
        2 * root,
        12 * sp.Abs(h2) * A**2 / r12**4,
        rule="deviatoric curvature Delta c_0 = c_1 - c_2 (c_1 > c_2)",
    )
    dc0 = sp.Symbol(r"|\Delta c_0|")
    return d.result(
        dc0,
        deviatoric,
        symbols=described(*_PAIR, among=deviatoric),
        conditions=(FAR,),
        printed=12 * h2 * A**2 / r12**4,
        printed_tex=r"|\Delta {c_0}| =  \frac{12h_{{qp}_2}{a^2}}{r_{12}^4}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={sp.Abs(h2): h2},
        reason="Holds for h_qp2 >= 0; in general |Delta c_0| = 12 |h_qp2| a^2 / r_12^4 (a negative amplitude "
        "is the same quadrupole turned by 90 degrees).",
    )


def _leading_coupling():
    return -12 * GAMMA * sp.pi * A**4 * h1 * h2 * sp.cos(2 * (alpha1 + alpha2)) / r12**4


@_reflections(
    "reflections.particle_energy", title="Energy of particle 1 in its neighbour's field", label="pair-22"
)
def particle_energy(d: Derivation):
    from capsym.sections import curved
    from capsym.sections._common import PHI, R

    E0 = sp.Symbol(r"\Delta E_0")
    coupling = sp.expand(d.use("curvature_energy.rotated").rhs - E0)
    far = d.use("reflections.far_field").rhs
    term = _curvature_term(far)
    curvature = 12 * h2 * A**2 / r12**4  # signed: a negative h_qp2 turns the saddle by 90 degrees
    d.step(
        term.subs({r1: R, phi1: PHI}),
        curved.host_field(-alpha2).subs({curved.H0: 0, curved.dc0: curvature}),
        rule="near particle 1 the neighbour's curvature term is a saddle with Delta c_0 = 12 h_qp2 a^2 / r_12^4 "
        "and its c_1 axis at -alpha_2",
    )
    turn = sp.Symbol("psi", real=True)
    d.step(
        curved.host_field(turn).subs(PHI, PHI + turn),
        curved.host_field(0),
        rule="rotating the coordinates by psi turns the saddle to psi = 0 and the quadrupole to alpha - psi",
    )
    full = coupling.subs(
        {curved.alpha: alpha1 + alpha2, curved.h_qp: h1, curved.dc0: curvature}, simultaneous=True
    )
    t = sp.Symbol("t", positive=True)  # 1 / r_12
    energy = d.step(
        full.subs(r12, 1 / t),
        _leading_coupling().subs(r12, 1 / t),
        rule="to O(r_12^-4): the pinning cost gamma pi Delta c_0^2 a^4 / 8 is O(r_12^-8)",
        by=Check.SERIES,
        order=(t, 5),
    )
    energy = d.step(sp.Subs(energy, t, 1 / r12), _leading_coupling(), rule="back to r_12 = 1/t")
    return d.result(
        sp.Symbol(r"\Delta E_1"),
        energy,
        symbols=described(*_PAIR[2:], among=energy),
        conditions=(FAR, "the curvature energy closed consistently (curvature_energy.rotated)"),
        printed=-GAMMA * sp.pi * A**2 * 6 * h1 * h2 * A**2 / r12**4 * sp.cos(2 * (alpha1 + alpha2)),
        printed_tex=r"\Delta {E_1}=E_{II}-E_{I} =  - \gamma_{LV} \pi {a^2}\frac{{6{h_{{{qp}_1}}}{h_{{{qp}_2}}}{a^2}}}{{r_{12}^4}}\cos 2({\alpha _1} + {\alpha _2}).",
        verdict=Verdict.SUBTLE,
        differs_by=_leading_coupling() / 2,
        reason="With the consistent curvature energy the energy of particle 1 in its neighbour's field is "
        "-12 gamma pi a^4 h_qp1 h_qp2 cos 2(alpha_1 + alpha_2) / r_12^4, twice the printed value and by itself "
        "the whole interaction; the printed pair energy is right because the superposition "
        "Delta E_1 + Delta E_2 doubles the halved single-particle energy.",
    )


@_reflections("reflections.pair_energy", title="Pair interaction energy in the far field")
def pair_energy(d: Derivation):
    single = d.use("reflections.particle_energy").rhs
    d.premise(
        sp.Symbol(r"\Delta E"),
        sp.Symbol(r"\Delta E_1"),
        rule="inserting particle 1 into the interface shaped by particle 2 changes the energy by particle 1's "
        "own energy and the interaction; its disturbance vanishes far away and on particle 2's pinned "
        "contact line, which is the closure of the curvature energy, so Delta E_1 is the interaction",
    )
    swapped = single.subs({h1: h2, h2: h1, alpha1: alpha2, alpha2: alpha1}, simultaneous=True)
    energy = d.step(swapped, single, rule="symmetric in the two particles: counted once, not twice")
    return d.result(
        sp.Symbol(r"\Delta E"),
        energy,
        symbols=described(*_PAIR[2:], among=energy),
        conditions=(FAR, "to O(a^4 / r_12^4)", "both particles free to shift and tilt"),
        printed=-GAMMA * sp.pi * A**2 * 12 * h1 * h2 * A**2 / r12**4 * sp.cos(2 * (alpha1 + alpha2)),
        printed_tex=r"\Delta E = \Delta {E_1} + \Delta {E_2}=- \gamma_{LV} \pi {a^2}\frac{{12{h_{{qp_1}}}{h_{{qp_2}}}{a^2}}}{{{r_{12} ^4}}}\cos 2({\alpha _1} + {\alpha _2}).",
        verdict=Verdict.AGREES,
    )


# -- numeric functions ------------------------------------------------------------------------

NUMERIC = (
    Numeric(
        "pair_energy_order4",
        "reflections.pair_energy",
        (
            ("r12", r12),
            ("a", A),
            ("h1", h1),
            ("h2", h2),
            ("alpha1", alpha1),
            ("alpha2", alpha2),
            ("gamma", GAMMA),
        ),
    ),
)
