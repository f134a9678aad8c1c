"""Isolated particles trapped on curved interfaces: the host, the disturbance, the excess area.

The host is the interface without the particle, expanded about the particle's centre in its
tangent plane.  A disk-like particle of contact-line radius a pins its contact line at
h = h_qp cos 2(phi - alpha) + omega, where omega is its vertical shift.  The energy is the
excess area, to second order in slopes.

One of its terms, the integral over the interface of grad(eta) . grad(h_host), converges only
conditionally: the disturbance decays as r^-2 while the host's slope grows as r.  Taken
angle first, as the paper does, it vanishes.  A pinned outer boundary (the disturbance
vanishing on r = R, then R -> infinity) gives it a finite value instead; that closure is the
one that agrees with the torque from the contact-line stress (module curvature_energy),
with Dirichlet's principle for a flat pinned disk, and with the pair interaction.

The mean curvature enters through an ensemble: at fixed pressure the grand potential
gamma A + (p_V - p_L) V_liquid, at fixed liquid volume the area with a multiplier.  Both give
+gamma pi a^4 H_0^2 / 4 - 2 gamma H_0 V_d, where V_d is the liquid volume the particle
displaces; at fixed volume only up to a cost that falls as R^-4.
"""

from functools import partial

import sympy as sp

from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, PHI, A, R, described, gradient_polar, laplacian_polar
from capsym.sections._laplace import exterior_dirichlet

_curved = partial(derivation, section=PAPER["curved"])

X, Y = sp.symbols("X Y", real=True)  # coordinates along the principal axes
x, y = sp.symbols("x y", real=True)
c1, c2 = sp.symbols("c_1 c_2", real=True)
psi = sp.Symbol("psi", real=True)  # direction of the principal axis of c_1
H0 = sp.Symbol("H_0", real=True)
dc0 = sp.Symbol(r"\Delta c_0", nonnegative=True)
h_qp = sp.Symbol("h_qp", real=True)
alpha = sp.Symbol("alpha", real=True)
R_out = sp.Symbol("R", positive=True)  # the pinned outer boundary
omega = sp.Symbol("omega_0", real=True)
V_d = sp.Symbol("V_d", real=True)
h_host = sp.Symbol("h_host")
eta = sp.Symbol("eta")

SMALL = "|grad h| << 1 and a c << 1 for either principal curvature c"

_HOST = (
    Symbol(H0, "mean curvature of the host at the particle's centre, (c_1 + c_2)/2", "1/m"),
    Symbol(dc0, "deviatoric curvature of the host, c_1 - c_2 >= 0", "1/m"),
    Symbol(psi, "direction of the principal axis with the larger curvature c_1", "rad"),
)
_PARTICLE = (
    Symbol(h_qp, "quadrupole amplitude of the pinned contact line", "m"),
    Symbol(alpha, "orientation of the quadrupole from the principal axis of c_1", "rad"),
)
_SYMBOLS = (*_HOST, *_PARTICLE, Symbol(R_out, "radius of the pinned outer boundary", "m"))


def host_field(phase: sp.Expr = 0) -> sp.Expr:
    """The host saddle with the principal axis of c_1 at angle ``phase``."""
    return H0 * R**2 / 2 + dc0 / 4 * R**2 * sp.cos(2 * (PHI - phase))


@_curved("curved.host", title="The host interface as a local Monge expansion")
def host(d: Derivation):
    principal = d.premise(
        h_host,
        (c1 * X**2 + c2 * Y**2) / 2,
        rule="in the tangent plane at the particle's centre, along the principal axes, a smooth "
        "surface is z = (c_1 X^2 + c_2 Y^2)/2 + O(r^3); no linear term in its own tangent plane",
    )
    rotated = principal.subs(
        {X: x * sp.cos(psi) + y * sp.sin(psi), Y: -x * sp.sin(psi) + y * sp.cos(psi)}, simultaneous=True
    )
    polar = rotated.subs({x: R * sp.cos(PHI), y: R * sp.sin(PHI)}, simultaneous=True)
    general = host_field(psi).subs({H0: (c1 + c2) / 2, dc0: c1 - c2})
    d.step(polar, general, rule="rotate the axes by psi and pass to polar coordinates")
    d.step(
        laplacian_polar(host_field(psi), evaluate=False),
        2 * H0,
        rule="small-slope mean curvature: the Laplacian of the host is 2 H_0",
    )
    field = d.step(
        polar.subs({c1: H0 + dc0 / 2, c2: H0 - dc0 / 2}, simultaneous=True),
        host_field(psi),
        rule="in the mean curvature H_0 = (c_1 + c_2)/2 and the deviatoric Delta c_0 = c_1 - c_2",
    )
    return d.result(
        h_host,
        field,
        symbols=described(*_HOST, among=field),
        conditions=(SMALL, "c_1 > c_2, so Delta c_0 > 0 and psi is the direction of c_1"),
        printed=host_field(0),
        printed_tex=r"{h_{host}} = \frac{{{{r^2}H_0}}}{2} + \frac{{\Delta {c_0}}}{4}{r^2}\cos 2\phi.",
        printed_case={psi: 0},
        verdict=Verdict.AGREES,
    )


def _solution():
    return exterior_dirichlet(h_qp * sp.cos(2 * (PHI - alpha)), host_field(), r=R, phi=PHI, a=A)


@_curved("curved.vertical_shift", title="The particle's vertical shift in a curved host")
def vertical_shift(d: Derivation):
    d.use("curved.host")
    solution = _solution()
    shift = d.step(
        -solution.offset,
        H0 * A**2 / 2,
        rule="no decaying harmonic carries the constant mode of the boundary data: the particle shifts",
    )
    return d.result(
        omega,
        shift,
        symbols=described(*_HOST, among=shift),
        conditions=(SMALL,),
        printed=A**2 * H0 / 2,
        printed_tex=r"\omega_0={{{a^2}{H_0}} \mathord{\left/"
        "\n"
        r" {\vphantom {{{a^2}{H_0}} 2}} \right."
        "\n"
        r" \kern-\nulldelimiterspace} 2}",
        verdict=Verdict.AGREES,
    )


@_curved("curved.disturbance", title="The disturbance of the host by the pinned particle")
def disturbance(d: Derivation):
    d.use("curved.host")
    solution = _solution()
    field = solution.eta
    d.step(laplacian_polar(field, evaluate=False), 0, rule="eta is harmonic outside the particle")
    d.step(
        (host_field() + field).subs(R, A),
        h_qp * sp.cos(2 * (PHI - alpha)) + d.use("curved.vertical_shift").rhs,
        rule="host + eta meets the pinned contact line, shifted by omega_0",
    )
    d.step(sp.Limit(field, R, sp.oo), 0, rule="eta decays at infinity")
    split = A**2 / R**2 * (h_qp * sp.cos(2 * (PHI - alpha)) - A**2 * dc0 / 4 * sp.cos(2 * PHI))
    field = d.step(
        field, split, rule="the particle-sourced part eta_qp and the induced (reflected) part eta_ind"
    )
    return d.result(
        eta,
        field,
        symbols=described(*_HOST[:2], *_PARTICLE, among=field),
        conditions=(SMALL,),
        printed=(h_qp - A**2 * dc0 / 4) * A**2 / R**2 * sp.cos(2 * PHI),
        printed_tex=r"&\eta  = \left({{h_{qp}} - \frac{{{a^2}\Delta {c_0}}}{4}}\right)\frac{{{a^2}}}{{{r^2}}}\cos 2\phi ,",
        printed_case={alpha: 0},
        verdict=Verdict.AGREES,
    )


def _parts():
    qp = h_qp * A**2 / R**2 * sp.cos(2 * (PHI - alpha))
    induced = -(A**2) * dc0 / 4 * A**2 / R**2 * sp.cos(2 * PHI)
    return qp, induced


def _area(integrand: sp.Expr, inner=A, outer=sp.oo) -> sp.Integral:
    return sp.Integral(integrand * R, (PHI, 0, 2 * sp.pi), (R, inner, outer))


def _dot(u, v):
    return gradient_polar(u).dot(gradient_polar(v))


@_curved("curved.hole_term", title="The curvature contribution to the hole", label="host-11")
def hole_term(d: Derivation):
    d.use("curved.host")
    field = host_field()
    term = d.step(
        -_area(_dot(field, field) / 2, inner=0, outer=A),
        -sp.pi * A**2 * (A**2 * H0**2 / 4 + A**2 * dc0**2 / 16),
        rule="the host's excess area over the hole P, which the particle removes",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol("A_1"),
        term,
        symbols=described(*_HOST[:2], among=term),
        conditions=(SMALL,),
        printed=-sp.pi * A**2 * (A**2 * H0**2 / 4 + A**2 * dc0**2 / 16),
        printed_tex=r" - \mathop{{\int\!\!\!\!\!\int}\mkern-21mu \bigcirc}\limits_P "
        "\n"
        r" {(\frac{{\nabla {h_{host}} \cdot \nabla {h_{host}}}}{2}){\rm{d}}x{\rm{d}}y}  =  - \pi {a^2}\left({\frac{{{a^2}H_0^2}}{4} + \frac{{{a^2}\Delta c_0^2}}{{16}}}\right).",
        verdict=Verdict.AGREES,
    )


@_curved("curved.induced_term", title="The excess area of the induced disturbance")
def induced_term(d: Derivation):
    d.use("curved.disturbance")
    _, induced = _parts()
    term = d.step(
        _area(_dot(induced, induced) / 2),
        sp.pi * A**4 * dc0**2 / 16,
        rule="equal and opposite to the deviatoric part of the hole term",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol("A_2"),
        term,
        symbols=described(*_HOST[1:2], among=term),
        conditions=(SMALL,),
        verdict=Verdict.NOT_PRINTED,
    )


@_curved("curved.cross_term", title="The interaction of the two parts of the disturbance")
def cross_term(d: Derivation):
    d.use("curved.disturbance")
    qp, induced = _parts()
    term = d.step(
        _area(_dot(qp, induced)),
        -sp.pi / 2 * dc0 * A**2 * h_qp * sp.cos(2 * alpha),
        rule="integrate over the interface r > a (absolutely convergent)",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol("A_3"),
        term,
        symbols=described(*_HOST[1:2], *_PARTICLE, among=term),
        conditions=(SMALL,),
        printed=-sp.pi / 2 * dc0 * A**2 * h_qp,
        printed_tex=r"{{\nabla {\eta _{qp}} \cdot \nabla {\eta _{ind}}}{\rm{d}}x{\rm{d}}y}  =  - \frac{\pi }{2}\Delta {c_0}{a^2}{h_{qp}}.",
        printed_case={alpha: 0},
        verdict=Verdict.AGREES,
    )


def pinned_disturbance(outer: sp.Symbol = R_out) -> sp.Expr:
    """The disturbance with the outer boundary r = ``outer`` pinned to the host."""
    qp, induced = _parts()
    at_a = sp.expand((qp + induced).subs(R, A))
    radial = (A**2 / R**2 - A**2 * R**2 / outer**4) / (1 - A**4 / outer**4)
    return sp.expand(at_a * radial)


@_curved("curved.fifth_term", title="The conditionally convergent fifth term")
def fifth_term(d: Derivation):
    d.use("curved.disturbance")
    qp, induced = _parts()
    host = host_field()
    integrand = sp.expand(_dot(qp + induced, host) * R)
    angle_first = d.step(
        sp.Integral(integrand, (PHI, 0, 2 * sp.pi)),
        0,
        rule="as the paper takes it, angle first: the integrand holds only cos 4phi, sin 4phi and (from H_0) cos 2phi modes",
        by=Check.INTEGRAL,
    )
    d.step(
        sp.Integral(integrand, (R, A, R_out), (PHI, 0, 2 * sp.pi)),
        angle_first,
        rule="over any disk r < R, radius first, also 0; but |integrand| ~ 1/r, so the integral is not "
        "absolutely convergent and its value depends on how the far field is closed",
        by=Check.INTEGRAL,
    )
    pinned = pinned_disturbance()
    d.step(laplacian_polar(pinned, evaluate=False), 0, rule="closure: the disturbance on a < r < R, harmonic")
    d.step(sp.Subs(pinned, R, R_out), 0, rule="closure: pinned to the host on the outer circle r = R")
    d.step(pinned.subs(R, A), sp.expand((qp + induced).subs(R, A)), rule="closure: the same contact line")
    finite = sp.Integral(sp.expand(_dot(pinned, host) * R), (PHI, 0, 2 * sp.pi), (R, A, R_out))
    value = -sp.pi / 2 * dc0 * A**2 * h_qp * sp.cos(2 * alpha) + sp.pi * dc0**2 * A**4 / 8
    d.step(
        finite,
        value,
        rule="with the outer boundary pinned the integral is the same for every R, hence also as R -> infinity",
        by=Check.INTEGRAL,
    )
    d.step(laplacian_polar(host, evaluate=False), 2 * H0, rule="the host is harmonic up to a constant")
    contact = sp.Integral(
        -sp.expand((qp + induced).subs(R, A) * sp.diff(host, R).subs(R, A) * A), (PHI, 0, 2 * sp.pi)
    )
    term = d.step(
        contact,
        value,
        rule="Green's first identity: on any domain whose far boundaries pin the disturbance to zero (a circle, or "
        "a micropost and the ring around it) the integral is minus the contact-line integral of "
        "eta d(h_host)/dr a dphi, less 2 H_0 times the integral of eta (zero here, eta having no constant mode); "
        "eta on the contact line is fixed by the pinning, so the value does not depend on the far geometry",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol("A_5"),
        term,
        symbols=described(*_HOST[1:2], *_PARTICLE, among=term),
        conditions=(SMALL, "the far interface pinned to the host (the disturbance vanishes far away)"),
        printed=sp.S.Zero,
        printed_tex=r"\text{the fifth term is identically zero}",
        verdict=Verdict.SUBTLE,
        reason="The integral of grad(eta).grad(h_host) over the interface converges only conditionally; "
        "angle first it vanishes, but with the disturbance pinned to zero on a far circle r = R it is "
        "-(pi/2) Delta c_0 a^2 h_qp cos 2alpha + pi Delta c_0^2 a^4 / 8 for every R, and only this value "
        "agrees with the torque from the contact-line stress, Dirichlet's principle and the pair energy.",
    )


@_curved("curved.pressure_work", title="Pressure-volume work of the particle's vertical shift")
def pressure_work(d: Derivation):
    shift = d.use("curved.vertical_shift").rhs
    dp = d.premise(
        sp.Symbol("Delta p"),
        2 * GAMMA * H0,
        rule="Young-Laplace: the pressure jump is gamma times the curvature 2 H_0",
    )
    integrand = (host_field() - shift) * R
    work = d.step(
        dp * sp.Integral(integrand, (PHI, 0, 2 * sp.pi), (R, 0, A)),
        -GAMMA * sp.pi * A**2 * H0**2 * A**2 / 2,
        rule="the printed integral: the pressure jump times the volume between the host and the shifted "
        "particle over the hole, with the paper's sign; derived in an explicit ensemble the sign is the "
        "opposite (curved.mean_curvature_energy)",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol("W_p"),
        work,
        symbols=described(*_HOST[:1], among=work),
        conditions=(
            SMALL,
            "fixed pressure jump, the sign as printed",
            "the particle's own volume not counted, as printed",
        ),
        printed=-GAMMA * sp.pi * A**2 * H0**2 * A**2 / 2,
        printed_tex=r"{\left({{h_{host}} - \frac{{{H_0}{a^2}}}{2}}\right){\rm{d}}A}  =  - {\gamma _{LV}\pi}{a^2}\frac{ H_0^2{a^2}}{2}.",
        verdict=Verdict.AGREES,
    )


_VOLUME = Symbol(
    V_d,
    "liquid volume the particle displaces on arrival: its volume below the plane of its contact line if it "
    "comes from the vapour, minus its volume above that plane if it comes from the liquid (0 for a thin disk)",
    "m^3",
)


@_curved("curved.mean_curvature_energy", title="Mean-curvature energy at fixed pressure")
def mean_curvature_energy(d: Derivation):
    dp = sp.Symbol(r"\Delta p")  # p_vapour - p_liquid
    height = sp.Function("h")(x, y)
    density = GAMMA * (sp.diff(height, x) ** 2 + sp.diff(height, y) ** 2) / 2 + dp * height
    d.premise(
        sp.Symbol(r"\Omega"),
        sp.Integral(density, x, y) - dp * V_d,
        rule="grand potential at fixed pressures, up to constants: gamma times the small-slope area plus "
        "(p_V - p_L) times the liquid volume (liquid below the interface z = h), of which the particle "
        "takes V_d",
    )
    euler = sp.euler_equations(density, height, (x, y))[0].lhs
    host_xy = H0 * (x**2 + y**2) / 2
    jump = d.solve(
        sp.Eq(euler.subs(height, host_xy).doit(), 0),
        dp,
        rule="the host is stationary (Euler-Lagrange equation): Young-Laplace, p_V - p_L = 2 gamma H_0",
    )
    w = sp.Symbol("omega", real=True)  # height of the particle's contact line
    host = H0 * R**2 / 2
    shift = d.premise(
        sp.Symbol(r"\eta_0"),
        (w - H0 * A**2 / 2) * sp.log(R / R_out) / sp.log(A / R_out),
        rule="the axisymmetric disturbance when the particle sits at height omega: harmonic, omega - h_host "
        "on the contact line, zero on the pinned outer circle",
    )
    d.step(laplacian_polar(shift, evaluate=False), 0, rule="eta_0 is harmonic")
    d.step(shift.subs(R, A), w - host.subs(R, A), rule="eta_0 meets the contact line")
    d.step(sp.Subs(shift, R, R_out), 0, rule="eta_0 vanishes on the outer circle")
    outside = sp.Integral(
        (GAMMA * (_dot(host, shift) + _dot(shift, shift) / 2) + jump * shift) * R,
        (PHI, 0, 2 * sp.pi),
        (R, A, R_out),
    )
    hole = GAMMA * d.use("curved.hole_term").rhs.subs(dc0, 0)  # the host's excess area it removes
    liquid = sp.Integral(jump * (w - host) * R, (PHI, 0, 2 * sp.pi), (R, 0, A))  # gained up to the particle
    value = GAMMA * sp.pi * A**4 * H0**2 / 4 - 2 * GAMMA * H0 * V_d
    soft = GAMMA * sp.pi * (w - H0 * A**2 / 2) ** 2 / sp.log(R_out / A)
    total = d.step(
        outside + hole + liquid - jump * V_d,
        value + soft,
        rule="change of the grand potential: the interface outside the particle, the hole, and the liquid "
        "volume (gained up to the particle's contact line, less the particle's share V_d)",
        by=Check.INTEGRAL,
    )
    line_force = sp.Integral(GAMMA * sp.diff(host + shift, R).subs(R, A) * A, (PHI, 0, 2 * sp.pi))
    d.step(
        line_force - jump * sp.pi * A**2,
        -sp.diff(total, w),
        rule="check by mechanics: the vertical force on the particle, the contact-line tension (m_z = dh/dr) "
        "plus the uniform pressures on its surface (net (p_L - p_V) pi a^2 whatever its shape), is "
        "-dOmega/domega at every R; with the printed sign of the pressure work the two would differ by "
        "2 Delta p pi a^2",
        by=Check.INTEGRAL,
    )
    d.solve(
        sp.Eq(sp.diff(total, w), 0),
        w,
        rule="a free particle settles where the vertical force vanishes: omega_0 = a^2 H_0 / 2, "
        "curved.vertical_shift, at every R",
        solution=d.use("curved.vertical_shift").rhs,
    )
    volume = d.step(
        liquid.subs(w, A**2 * H0 / 2),
        -d.use("curved.pressure_work").rhs,
        rule="term by term against energy-221: the hole's excess area is as printed (curved.hole_term), but the "
        "pressure work of the shifted particle has the opposite sign to the printed one: the liquid it gains "
        "raises the grand potential",
        by=Check.INTEGRAL,
    )
    d.step(
        hole + volume - jump * V_d + soft.subs(w, A**2 * H0 / 2),
        value,
        rule="and the pressure work on the displaced volume, -2 gamma H_0 V_d, which energy-221 does not have; "
        "the interface outside costs nothing at omega_0",
    )
    d.step(
        (jump * 2 * sp.pi * A**3 / 3) / (sp.pi * A**4 * H0**2 * GAMMA / 4),
        16 / (3 * A * H0),
        rule="for a sphere half immersed (V_d = 2 pi a^3 / 3) the displaced-volume term exceeds the a^4 H_0^2 "
        "term by 16 / (3 a H_0) >> 1: it dominates for any particle that is not a thin disk",
    )
    energy = d.step(
        sp.Limit(total, R_out, sp.oo),
        value,
        rule="R -> infinity: at any fixed height the shift costs nothing",
    )
    return d.result(
        sp.Symbol(r"\Delta \Omega_{H_0}"),
        energy,
        symbols=(*described(*_HOST[:1], among=energy), _VOLUME),
        conditions=(SMALL, "fixed pressures", "a free particle (omega = omega_0), or R -> infinity"),
        printed=-GAMMA * sp.pi * A**2 * 3 * A**2 * H0**2 / 4,
        printed_tex=r"\Delta E = \Delta {E_{planar}} - {\gamma _{LV}}\pi {a^2}\left({\frac{{3{a^2}H_0^2}}{4} + \frac{{{h_{qp}}\Delta {c_0}}}{2}}\right),",
        verdict=Verdict.SUBTLE,
        differs_by=GAMMA * sp.pi * A**4 * H0**2 - 2 * GAMMA * H0 * V_d,
        reason="In an explicit fixed-pressure ensemble (grand potential gamma A + (p_V - p_L) V_liquid, whose "
        "stationarity is Young-Laplace) the mean-curvature energy is +gamma pi a^4 H_0^2 / 4 - 2 gamma H_0 V_d: "
        "the hole's excess area (-1/4, as printed) plus the liquid gained under the shifted particle (+1/2; "
        "printed -1/2, a sign that would leave the particle a net vertical force at its equilibrium height), "
        "plus the pressure work on the liquid volume V_d the particle displaces, which the paper omits and "
        "which dominates unless the particle is a thin disk. At fixed volume the same energy holds up to "
        "a cost that vanishes as R^-4 (curved.fixed_volume_energy).",
    )


@_curved("curved.fixed_volume_energy", title="Mean-curvature energy at fixed liquid volume")
def fixed_volume_energy(d: Derivation):
    height = sp.Function("h")(x, y)
    lam = sp.Symbol("lambda", real=True)  # the multiplier of the volume constraint
    density = GAMMA * (sp.diff(height, x) ** 2 + sp.diff(height, y) ** 2) / 2 + lam * height
    d.premise(
        sp.Symbol("F"),
        sp.Integral(density, x, y) - lam * (V_d + sp.Symbol("V_L")),
        rule="at fixed liquid volume V_L the energy is gamma times the small-slope area; lambda is the "
        "multiplier of the constraint that the region below the interface holds V_L + V_d",
    )
    euler = sp.euler_equations(density, height, (x, y))[0].lhs
    H = sp.Symbol("H", real=True)
    d.solve(
        sp.Eq(euler.subs(height, H * (x**2 + y**2) / 2).doit(), 0),
        lam,
        rule="stationary: the interface keeps a uniform mean curvature H, and lambda = 2 gamma H is the "
        "pressure jump it adjusts to",
    )
    ell = sp.Symbol("ell", positive=True)  # ln(R/a)
    outer = A * sp.exp(ell)
    dH, c = sp.Symbol(r"\delta H", real=True), sp.Symbol("c", real=True)
    w = sp.Symbol(r"\tilde\omega", real=True)  # the particle's height above the host's, omega - a^2 H_0 / 2
    eta = d.premise(
        sp.Symbol("eta"),
        dH * (R**2 - outer**2) / 2 + c * (sp.log(R / A) - ell),
        rule="the disturbance h - h_host on a < r < R = a e^ell: axisymmetric, zero on the pinned outer "
        "circle, with Laplacian 2 (H - H_0) = 2 delta H",
    )
    d.step(laplacian_polar(eta, evaluate=False), 2 * dH, rule="eta has the uniform Laplacian 2 delta H")
    d.step(sp.Subs(eta, R, outer), 0, rule="eta vanishes on the outer circle")
    c_value = d.solve(sp.Eq(eta.subs(R, A), w), c, rule="eta meets the contact line at omega - a^2 H_0 / 2")
    host = H0 * R**2 / 2
    volume = sp.Integral(eta * R, (PHI, 0, 2 * sp.pi), (R, A, outer))
    displaced = V_d - sp.pi * A**2 * w - sp.pi * A**4 * H0 / 4
    dH_value = d.solve(
        sp.Eq(volume.doit().subs(c, c_value), displaced),
        dH,
        rule="the liquid volume is unchanged: the disturbance holds what the particle adds, V_d, less the "
        "liquid up to the particle (pi a^2 omega) net of the host's volume over the hole (pi a^4 H_0 / 4)",
    )
    coupling = d.step(
        sp.Integral(_dot(host, eta) * R, (PHI, 0, 2 * sp.pi), (R, A, outer)).subs(c, c_value),
        -2 * sp.pi * A**2 * H0 * w - 2 * H0 * volume.subs(c, c_value),
        rule="Green's first identity with Laplacian(h_host) = 2 H_0: the coupling to the host is a contact-line "
        "term and the disturbance's volume, whatever the shape of eta",
        by=Check.INTEGRAL,
    )
    value = d.use("curved.mean_curvature_energy").rhs
    dirichlet = sp.Symbol("D")
    hole = GAMMA * d.use("curved.hole_term").rhs.subs(dc0, 0)
    d.step(
        GAMMA * coupling.subs(volume.subs(c, c_value), displaced) + hole + dirichlet,
        value + dirichlet,
        rule="the area change: the coupling on the constraint, the hole, and the disturbance's own Dirichlet "
        "energy D >= 0; so the fixed-volume energy is the fixed-pressure one plus D, exactly, for every R "
        "and omega",
    )
    quadratic = d.step(
        sp.Integral(GAMMA * _dot(eta, eta) / 2 * R, (PHI, 0, 2 * sp.pi), (R, A, outer)),
        GAMMA
        * sp.pi
        * (dH**2 * A**4 * (sp.exp(4 * ell) - 1) / 4 + dH * c * A**2 * (sp.exp(2 * ell) - 1) + c**2 * ell),
        rule="D for the disturbance",
        by=Check.INTEGRAL,
    )
    added = sp.pi * H0 * A**4 - 4 * V_d
    spread = d.step(
        quadratic.subs(c, c_value).subs(dH, dH_value),
        GAMMA
        * (
            ell * added**2
            + 4 * sp.pi * A**2 * w * (sp.exp(2 * ell) - 1) * added
            + 4 * sp.pi**2 * A**4 * w**2 * (sp.exp(4 * ell) - 1)
        )
        / (4 * sp.pi * A**4 * ((ell - 1) * sp.exp(4 * ell) + 2 * sp.exp(2 * ell) - ell - 1)),
        rule="D on the constraint",
    )
    d.step(sp.Limit(spread, ell, sp.oo), 0, rule="it vanishes as R -> infinity at any height omega")
    w_free = d.solve(
        sp.Eq(sp.diff(spread, w), 0),
        w,
        rule="a free particle takes the height that minimises D (its vertical force vanishes)",
    )
    least = d.step(
        spread.subs(w, w_free),
        4 * GAMMA * (V_d - sp.pi * H0 * A**4 / 4) ** 2 / (sp.pi * (outer**4 - A**4)),
        rule="the cost of spreading the volume the particle adds, V_d - pi a^4 H_0 / 4, over the pinned interface",
    )
    energy = d.step(
        value + sp.Subs(least, ell, sp.log(R_out / A)),
        value + least.subs(ell, sp.log(R_out / A)),
        rule="the fixed-pressure energy plus D at its least, with ell = ln(R/a)",
    )
    d.step(
        sp.Limit(energy, R_out, sp.oo),
        value,
        rule="R -> infinity: the fixed-volume energy is the fixed-pressure one (curved.mean_curvature_energy)",
    )
    return d.result(
        sp.Symbol(r"\Delta F_{H_0}"),
        energy,
        symbols=(*described(*_HOST[:1], among=energy), _VOLUME, _SYMBOLS[-1]),
        conditions=(
            SMALL,
            "fixed liquid volume",
            "the interface pinned to the host on r = R",
            "a free particle",
        ),
        verdict=Verdict.NOT_PRINTED,
        reason="The two ensembles agree as the interface grows: at fixed volume the mean-curvature energy exceeds "
        "the fixed-pressure one only by the cost of spreading the added volume, which falls as R^-4.",
    )


@_curved("curved.trapping_energy", title="Trapping energy on a curved interface", label="energy-221")
def trapping_energy(d: Derivation):
    planar = sp.Symbol(r"\Delta E_{planar}")
    hole = d.use("curved.hole_term").rhs
    induced = d.use("curved.induced_term").rhs
    cross = d.use("curved.cross_term").rhs
    fifth = d.use("curved.fifth_term").rhs
    mean = d.use("curved.mean_curvature_energy").rhs
    d.premise(
        sp.Symbol(r"\Delta A_{LV,particle} - \Delta A_{LV,curved}"),
        sp.Symbol("A_1") + sp.Symbol("A_2") + sp.Symbol("A_3") + sp.Symbol("A_4") + sp.Symbol("A_5"),
        rule="the five terms of the excess area (eq. int-1); A_4 = E_dist / gamma is already in Delta E_planar, "
        "and the wetting energies are unchanged from the planar case",
    )
    energy = d.step(
        planar + GAMMA * (hole.subs(H0, 0) + induced + cross + fifth) + mean,
        planar
        + GAMMA * sp.pi * A**4 * H0**2 / 4
        - 2 * GAMMA * H0 * V_d
        - GAMMA * sp.pi * A**2 * h_qp * dc0 * sp.cos(2 * alpha)
        + GAMMA * sp.pi * dc0**2 * A**4 / 8,
        rule="gather the terms; the mean-curvature parts of the hole and the pressure work are in the "
        "ensemble's energy (curved.mean_curvature_energy, curved.fixed_volume_energy)",
    )
    printed = planar - GAMMA * sp.pi * A**2 * (3 * A**2 * H0**2 / 4 + h_qp * dc0 / 2)
    return d.result(
        sp.Symbol(r"\Delta E"),
        energy,
        symbols=(
            Symbol(planar, "trapping energy on the planar interface, eqs. p1 and p2", "J"),
            *described(*_HOST[:2], *_PARTICLE, among=energy),
            _VOLUME,
        ),
        conditions=(
            SMALL,
            "the far interface pinned to the host",
            "fixed pressure, or fixed volume on a large interface",
        ),
        printed=printed,
        printed_tex=r"\Delta E = \Delta {E_{planar}} - {\gamma _{LV}}\pi {a^2}\left({\frac{{3{a^2}H_0^2}}{4} + \frac{{{h_{qp}}\Delta {c_0}}}{2}}\right),",
        verdict=Verdict.SUBTLE,
        agrees_when={alpha: 0},
        differs_by=-GAMMA * sp.pi * A**2 * h_qp * dc0 / 2
        + GAMMA * sp.pi * dc0**2 * A**4 / 8
        + GAMMA * sp.pi * A**4 * H0**2
        - 2 * GAMMA * H0 * V_d,
        reason="With the fifth term closed consistently the coupling to the deviatoric curvature is "
        "-gamma pi a^2 h_qp Delta c_0 cos 2alpha, twice the printed value, and a flat pinned disk costs "
        "+gamma pi Delta c_0^2 a^4 / 8; the mean-curvature term is +gamma pi a^4 H_0^2 / 4, "
        "not -3/4, and the pressure work on the volume V_d the particle displaces, -2 gamma H_0 V_d, is missing "
        "(curved.mean_curvature_energy); the printed form also takes alpha = 0.",
    )
