"""The trapping of isolated particles on planar interfaces (the paper's first section).

Conventions: the liquid lies below the vapour; the contact angle theta is measured through
the liquid, so that Young's law reads gamma_SV - gamma_SL = gamma_LV cos(theta_0); a sphere
of radius a at the interface has its centre at z = -a cos(theta).  Slopes are small,
|grad h| << 1, and the expansion parameter epsilon counts powers of h.
"""

from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import (
    GAMMA,
    PHI,
    A,
    R,
    cross,
    described,
    eps,
    gradient_polar,
    laplacian_polar,
    to_cartesian,
)

SECTION = PAPER["planar"]
_equilibrium = partial(derivation, section=SECTION, subsection="Particle with an equilibrium contact angle")
_pinned_line = partial(
    derivation, section=SECTION, subsection="Particle with a pinned, undulated contact line"
)

theta0 = sp.Symbol("theta_0", nonnegative=True)  # equilibrium contact angle, 0 <= theta_0 <= pi
theta_t = sp.Symbol("theta_trapped", nonnegative=True)  # immersion angle of a pinned particle
vartheta = sp.Symbol("vartheta", positive=True)  # polar angle on the sphere, from its top
rho = sp.Symbol("rho", positive=True)  # distance from the axis, in the plane
gamma_SV = sp.Symbol("gamma_SV", positive=True)
gamma_SL = sp.Symbol("gamma_SL", positive=True)
z_c = sp.Symbol("z_c", real=True)
A_SV = sp.Symbol("A_SV", nonnegative=True)  # wetted area of the solid in the vapour
A_hole = sp.Symbol("A_P", nonnegative=True)  # projected hole in the interface
A_I = sp.Symbol("A_{I+P}", positive=True)  # projected area of the whole interface
dA_SV = sp.Symbol(r"\Delta A_{SV}", real=True)
dA_LV = sp.Symbol(r"\Delta A_{LV}", real=True)
dE = sp.Symbol(r"\Delta E", real=True)
E_dist = sp.Symbol("E_dist", nonnegative=True)
h_qp = sp.Symbol("h_qp", real=True)
b0, b1, d1 = sp.symbols("b_0 b_1 d_1", real=True)
A_n, B_n = sp.symbols("A_n B_n", real=True)
n = sp.Symbol("n", integer=True, positive=True)
k = sp.Symbol("k", integer=True, nonnegative=True)
h_fn = sp.Function("h")

SMALL_SLOPE = "|grad h| << 1: first order in the slope for vectors, second order for areas"
NO_GRAVITY = "Bond number rho g a^2 / gamma << 1: gravity neglected, the far interface is flat"

_THETA0 = Symbol(theta0, "equilibrium contact angle, measured through the liquid", "rad")
_THETA_T = Symbol(theta_t, "immersion angle of the trapped particle, through the liquid", "rad")
_TENSIONS = (
    Symbol(gamma_SV, "solid-vapour interfacial tension", "N/m"),
    Symbol(gamma_SL, "solid-liquid interfacial tension", "N/m"),
)


# -- equilibrium contact angle ---------------------------------------------------------------


@_equilibrium("planar.centre_height", title="Immersion of a sphere at contact angle theta")
def centre_height(d: Derivation):
    n_s = sp.Matrix([sp.sin(vartheta), 0, sp.cos(vartheta)])  # sphere normal, (x, y, z)
    e_z = sp.Matrix([0, 0, 1])
    angle = d.premise(
        sp.cos(theta0),
        n_s.dot(e_z),
        rule="the contact angle through the liquid is the angle between the interface normal "
        "(liquid to vapour) and the outward normal of the solid at the contact line, which "
        "sits at polar angle vartheta from the top of the sphere",
    )
    where = d.solve(
        sp.Eq(sp.cos(theta0), angle),
        vartheta,
        rule="so the contact line sits at vartheta = theta_0, the root in [0, pi]",
        solution=theta0,
    )
    on_plane = sp.Eq(z_c + A * sp.cos(where), 0)
    depth = d.solve(on_plane, z_c, rule="the contact line lies in the plane interface z = 0")
    return d.result(
        z_c,
        depth,
        symbols=described(
            _THETA0, Symbol(z_c, "height of the sphere's centre above the interface", "m"), among=depth
        ),
        conditions=("0 < theta_0 < pi",),
        verdict=Verdict.NOT_PRINTED,
    )


@_equilibrium("planar.wetted_area", title="Area of the sphere wetted by the vapour")
def wetted_area(d: Derivation):
    depth = d.use("planar.centre_height").rhs
    d.solve(
        sp.Eq(A * sp.cos(vartheta) + depth, 0),
        vartheta,
        rule="points of the sphere at polar angle vartheta lie above the interface for vartheta < theta_0",
        solution=theta0,
    )
    cap = sp.Integral(A**2 * sp.sin(vartheta), (vartheta, 0, theta0), (PHI, 0, 2 * sp.pi))
    area = d.step(
        cap,
        2 * sp.pi * A**2 * (1 - sp.cos(theta0)),
        rule="integrate the sphere's area element over the cap",
        by=Check.INTEGRAL,
    )
    return d.result(
        dA_SV,
        area,
        symbols=described(_THETA0, among=area),
        conditions=("0 <= theta_0 <= pi",),
        printed=2 * sp.pi * A**2 * (1 - sp.cos(theta0)) ** 2,
        printed_tex=r"- \Delta {A_{LS}} &= \Delta {A_{VS}} = 2\pi {a^2}(1 - \cos {\theta _0})^2",
        verdict=Verdict.TYPO,
        reason="The area of a spherical cap is linear in its height a(1 - cos theta_0) (Archimedes); "
        "the square is a typo, and the printed Delta E follows only from the unsquared area.",
    )


@_equilibrium("planar.hole_area", title="The hole the sphere makes in the interface")
def hole_area(d: Derivation):
    depth = d.use("planar.centre_height").rhs
    radius2 = d.step(
        A**2 - depth**2, A**2 * sp.sin(theta0) ** 2, rule="Pythagoras: squared radius of the contact circle"
    )
    hole = sp.Integral(rho, (rho, 0, sp.sqrt(radius2)), (PHI, 0, 2 * sp.pi))
    area = d.step(
        -hole,
        -sp.pi * A**2 * sp.sin(theta0) ** 2,
        rule="the interface loses the disk P inside the contact circle",
        by=Check.INTEGRAL,
    )
    return d.result(
        dA_LV,
        area,
        symbols=described(_THETA0, among=area),
        conditions=("0 <= theta_0 <= pi",),
        printed=-sp.pi * A**2 * sp.sin(theta0) ** 2,
        printed_tex=r"\Delta {A_{LV}} &=  - \mathop{{\int\!\!\!\!\!\int}\mkern-21mu \bigcirc}\limits_P "
        "\n"
        r" {{\rm{d}}x{\rm{d}}y}  =  - \pi {a^2}{\sin ^2}{\theta _0}",
        verdict=Verdict.AGREES,
    )


def _surface_energy(theta):
    """Energy of state 2 as a function of the immersion angle, up to a constant."""
    cap = 2 * sp.pi * A**2 * (1 - sp.cos(theta))
    return (
        gamma_SV * cap
        + gamma_SL * (4 * sp.pi * A**2 - cap)
        + GAMMA * (A_I - sp.pi * A**2 * sp.sin(theta) ** 2)
    )


@_equilibrium("planar.young", title="Young's equation from the minimum of the surface energy")
def young(d: Derivation):
    theta = theta0
    energy = d.premise(
        sp.Symbol("E_2"),
        _surface_energy(theta),
        rule="wetted areas and hole of a sphere immersed to angle theta (derived above)",
    )
    slope = d.step(
        sp.diff(energy, theta),
        2 * sp.pi * A**2 * sp.sin(theta) * (gamma_SV - gamma_SL - GAMMA * sp.cos(theta)),
        rule="differentiate with respect to the immersion angle",
    )
    stationary = d.solve(
        sp.Eq(slope / (2 * sp.pi * A**2 * sp.sin(theta)), 0),
        gamma_SV,
        rule="the slope vanishes inside 0 < theta_0 < pi only where its last factor does",
        solution=gamma_SL + GAMMA * sp.cos(theta),
    )
    d.step(
        sp.Subs(slope, gamma_SV, stationary),
        0,
        rule="stationary for 0 < theta_0 < pi when gamma_SV - gamma_SL = gamma_LV cos theta_0",
    )
    d.step(
        sp.Subs(sp.diff(energy, theta, 2), gamma_SV, stationary),
        2 * sp.pi * A**2 * GAMMA * sp.sin(theta) ** 2,
        rule="the second derivative there is positive: a minimum",
    )
    difference = stationary - gamma_SL
    return d.result(
        gamma_SV - gamma_SL,
        difference,
        symbols=described(_THETA0, *_TENSIONS, among=difference),
        conditions=("0 < theta_0 < pi (partial wetting)",),
        printed=-GAMMA * sp.cos(theta0),
        printed_tex=r"\cos \theta_0=\frac{\gamma_{SL}-\gamma_{SV}}{\gamma_{LV}}",
        verdict=Verdict.CONVENTION,
        convention={theta0: sp.pi - theta0},
        reason="The printed sign measures theta_0 through the vapour, but the section's cap areas "
        "and Delta E measure it through the liquid; with one convention throughout, "
        "gamma_SV - gamma_SL = gamma_LV cos theta_0.",
    )


@_equilibrium("planar.energy_change", title="Energy change on attachment from the liquid")
def energy_change(d: Derivation):
    A_SL2 = 4 * sp.pi * A**2 - A_SV
    E1 = d.premise(
        sp.Symbol("E_1"),
        gamma_SL * 4 * sp.pi * A**2 + GAMMA * A_I,
        rule="state 1: the sphere wholly in the liquid, the interface intact",
    )
    E2 = d.premise(
        sp.Symbol("E_2"),
        gamma_SL * A_SL2 + gamma_SV * A_SV + GAMMA * (A_I + dA_LV),
        rule="state 2: the sphere at the interface",
    )
    change = d.step(
        (E2 - E1).subs(A_SV, dA_SV),
        (gamma_SV - gamma_SL) * dA_SV + GAMMA * dA_LV,
        rule="the wetted areas add to 4 pi a^2; no solid touches the vapour in state 1, so A_SV = Delta A_SV",
    )
    return d.result(
        dE,
        change,
        symbols=described(
            *_TENSIONS,
            Symbol(dA_SV, "change of the solid area wetted by the vapour", "m^2"),
            Symbol(dA_LV, "change of the liquid-vapour area", "m^2"),
            among=change,
        ),
        printed=(gamma_SV - gamma_SL) * dA_SV + GAMMA * dA_LV,
        printed_tex=r"\Delta E = {E_2} - {E_1} = ({\gamma _{SV}} - {\gamma _{SL}})\Delta {A_{SV}} + {\gamma _{LV}}\Delta {A_{LV}}.",
        verdict=Verdict.AGREES,
    )


def _attachment(d: Derivation, phase: str) -> sp.Expr:
    """E_2 - E_1 for a sphere arriving from ``phase``, in terms of A_SV and Delta A_LV."""
    if phase == "liquid":
        return d.use("planar.energy_change").rhs.subs(dA_SV, A_SV)
    A_SL2 = 4 * sp.pi * A**2 - A_SV
    E1 = d.premise(
        sp.Symbol("E_1"),
        gamma_SV * 4 * sp.pi * A**2 + GAMMA * A_I,
        rule="state 1: the sphere wholly in the vapour",
    )
    E2 = d.premise(
        sp.Symbol("E_2"),
        gamma_SL * A_SL2 + gamma_SV * A_SV + GAMMA * (A_I + dA_LV),
        rule="state 2: the sphere at the interface",
    )
    return d.step(
        E2 - E1, (gamma_SL - gamma_SV) * A_SL2 + GAMMA * dA_LV, rule="the liquid-side cap has changed phase"
    )


def _trapping(d: Derivation, phase: str) -> sp.Expr:
    change = _attachment(d, phase)
    tensions = d.use("planar.young").rhs
    cap = d.use("planar.wetted_area").rhs
    hole = d.use("planar.hole_area").rhs
    sign = 1 if phase == "liquid" else -1
    energy = d.step(
        change.subs({A_SV: cap, dA_LV: hole}).subs(gamma_SV, gamma_SL + tensions),
        -GAMMA * sp.pi * A**2 * (1 - sign * sp.cos(theta0)) ** 2,
        rule="substitute the cap, the hole and Young's equation",
    )
    return d.step(energy, -4 * GAMMA * sp.pi * A**2 * _half(theta0, phase) ** 4, rule=_HALF_ANGLE)


_HALF_ANGLE = "half-angle form, free of cancellation as theta -> 0 or pi (used by the numeric code)"


def _half(theta: sp.Symbol, phase: str) -> sp.Expr:
    """sin(theta/2) from the liquid, cos(theta/2) from the vapour: sqrt((1 -+ cos theta)/2)."""
    return sp.sin(theta / 2) if phase == "liquid" else sp.cos(theta / 2)


def _trapping_from(phase: str) -> None:
    @_equilibrium(f"planar.trapping_from_{phase}", title=f"Trapping energy, arriving from the {phase}")
    def derive(d: Derivation):
        energy = _trapping(d, phase)
        symbols = described(_THETA0, among=energy)
        return d.result(
            dE, energy, symbols=symbols, conditions=("0 <= theta_0 <= pi",), verdict=Verdict.NOT_PRINTED
        )


for _phase in ("liquid", "vapour"):
    _trapping_from(_phase)


@_equilibrium("planar.trapping_energy", title="Trapping energy of a sphere (Pieranski)")
def trapping_energy(d: Derivation):
    liquid = d.use("planar.trapping_from_liquid").rhs
    vapour = d.use("planar.trapping_from_vapour").rhs
    tensions = d.use("planar.young").rhs
    d.step(
        sp.Subs((gamma_SL - gamma_SV) * 4 * sp.pi * A**2, gamma_SV, gamma_SL + tensions),
        -4 * sp.pi * A**2 * GAMMA * sp.cos(theta0),
        rule="E_1(liquid) - E_1(vapour) by Young's equation: the sphere starts in the liquid when cos theta_0 >= 0",
    )
    c, s = sp.Symbol("c", nonnegative=True), sp.Symbol("s", nonnegative=True)
    liquid = d.step(
        liquid, -GAMMA * sp.pi * A**2 * (1 - sp.cos(theta0)) ** 2, rule="from the half-angle form"
    )
    vapour = d.step(
        vapour, -GAMMA * sp.pi * A**2 * (1 + sp.cos(theta0)) ** 2, rule="from the half-angle form"
    )
    # the phase that wets the sphere better is chosen by the sign of cos theta_0
    u = sp.Symbol("u", real=True)
    signed = -GAMMA * sp.pi * A**2 * (1 - sp.sign(u) * u) ** 2
    d.step(
        sp.Subs(signed, u, c),
        liquid.subs(sp.cos(theta0), c),
        rule="cos theta_0 = c >= 0 (sign 1, or 0 at c = 0): the energy from the liquid",
    )
    d.step(
        sp.Subs(signed, u, -s),
        vapour.subs(sp.cos(theta0), -s),
        rule="cos theta_0 = -s <= 0 (sign -1, or 0 at s = 0): the energy from the vapour",
    )
    result = -GAMMA * sp.pi * A**2 * (1 - sp.Abs(sp.cos(theta0))) ** 2
    d.step(
        result,
        signed.subs(u, sp.cos(theta0)),
        rule="both branches in one: |cos theta_0| = sign(cos theta_0) cos theta_0",
    )
    return d.result(
        dE,
        result,
        symbols=described(_THETA0, among=result),
        conditions=(
            "0 <= theta_0 <= pi",
            "the particle arrives from the phase that wets it better",
            NO_GRAVITY,
        ),
        printed=-GAMMA * sp.pi * A**2 * (1 - sp.Abs(sp.cos(theta0))) ** 2,
        printed_tex=r"\Delta E = {E_2} - {E_1} =  - {\gamma _{LV}}\pi {a^2}{(1 - \left| {\cos {\theta _0}} \right|)^2}.",
        verdict=Verdict.AGREES,
    )


# -- pinned, undulated contact line ----------------------------------------------------------

_h = h_fn(R, PHI)


def _mode(order, cos_amplitude=A_n, sin_amplitude=B_n):
    """The mode (a/r)^n (A_n cos n phi + B_n sin n phi): amplitudes are those at r = a."""
    return (A / R) ** order * (cos_amplitude * sp.cos(order * PHI) + sin_amplitude * sp.sin(order * PHI))


@_pinned_line("planar.multipoles", title="Multipole solution of Laplace's equation")
def multipoles(d: Derivation):
    radial = sp.Function("R_n")(R)
    ode = R**2 * radial.diff(R, 2) + R * radial.diff(R) - n**2 * radial
    d.step(
        R**2 * laplacian_polar(radial * sp.cos(n * PHI), evaluate=False) / sp.cos(n * PHI),
        ode,
        rule="separate variables, h = R_n(r) cos(n phi): Euler's equation for R_n",
    )
    solution = sp.dsolve(ode, radial).rhs
    d.step(
        ode.subs(radial, solution), 0, rule="its solutions are r^n and r^-n (sympy.dsolve, substituted back)"
    )
    d.step(laplacian_polar(b0 * sp.log(R), evaluate=False), 0, rule="n = 0: the constant and ln r")
    m = sp.Symbol("m", integer=True, positive=True)
    a0 = sp.Symbol("a_0", real=True)
    am, bm, cm, dm = (sp.IndexedBase(x, real=True) for x in "abcd")
    mode = (am[m] * R**m + bm[m] * R**-m) * sp.cos(m * PHI) + (cm[m] * R**m + dm[m] * R**-m) * sp.sin(m * PHI)
    d.step(laplacian_polar(mode, evaluate=False), 0, rule="each term of the expansion is harmonic")
    h = d.step(
        a0
        + b0 * sp.log(R)
        + sp.Sum((am[m] * R**m + bm[m] * R**-m) * sp.cos(m * PHI), (m, 1, sp.oo))
        + sp.Sum((cm[m] * R**m + dm[m] * R**-m) * sp.sin(m * PHI), (m, 1, sp.oo)),
        a0 + b0 * sp.log(R) + sp.Sum(mode, (m, 1, sp.oo)),
        rule="the cosine and sine series gathered into one sum over m",
    )
    d.step(
        laplacian_polar(h, evaluate=False),
        0,
        rule="Laplace's equation is linear: the series is harmonic wherever it converges",
    )
    coefficients = tuple(
        Symbol(x, "multipole coefficients (indexed by m)", "m^(1-m) or m^(1+m)")
        for x in (a0, b0, *(c.label for c in (am, bm, cm, dm)))
    )
    return d.result(
        _h,
        h,
        symbols=described(*coefficients, among=h),
        conditions=(SMALL_SLOPE, NO_GRAVITY),
        printed=a0 + b0 * sp.log(R) + sp.Sum(mode, (m, 1, sp.oo)),
        printed_tex=r"h(r,\phi ) = {a_0} + {b_0}\ln r + \sum\limits_{m = 1}^\infty  {({a_m}{r^m} + {b_m}{r^{ - m}})\cos m\phi  + ({c_m}{r^m} + {d_m}{r^{ - m}})\sin m\phi }.",
        verdict=Verdict.AGREES,
    )


def _normal(d: Derivation):
    """The small-slope unit normal, liquid to vapour, on (e_r, e_phi, e_z)."""
    grad = gradient_polar(eps * _h)
    exact = (sp.Matrix([0, 0, 1]) - grad) / sp.sqrt(1 + grad.dot(grad))
    return d.step(
        exact,
        sp.Matrix([-eps * _h.diff(R), -eps * _h.diff(PHI) / R, 1]),
        rule="expand the unit normal grad(z - h)/|grad(z - h)| to first order in the slope",
        by=Check.SERIES,
        order=(eps, 2),
    )


@_pinned_line("planar.normal", title="Small-slope normal to the interface", label="en")
def normal(d: Derivation):
    e_n = _normal(d).subs(eps, 1)
    return d.result(
        sp.Symbol(r"\mathbf{e}_n"),
        e_n,
        symbols=described(among=e_n),
        conditions=(SMALL_SLOPE,),
        printed=sp.Matrix([-_h.diff(R), -_h.diff(PHI) / R, 1]),
        printed_tex=r"\sim \pm \left( {{{\bf{e}}_z} - \frac{{\partial h}}{{\partial r}}{{\bf{e}}_r} - \frac{1}{r}\frac{{\partial h}}{{\partial \phi }}{{\bf{e}}_\phi }} \right)",
        verdict=Verdict.AGREES,
    )


def _conormal(d: Derivation) -> sp.Matrix:
    """m = e_t x e_n on a contact line at radius r, to first order in the slope."""
    e_n = _normal(d)
    # The contact line r e_r + h e_z has tangent r e_phi + h_phi e_z, since d(e_r)/d(phi) = e_phi.
    tangent = sp.Matrix([0, R, eps * _h.diff(PHI)])
    e_t = d.step(
        tangent / sp.sqrt(tangent.dot(tangent)),
        sp.Matrix([0, 1, eps * _h.diff(PHI) / R]),
        rule="unit tangent of the contact line; the paper keeps only e_phi",
        by=Check.SERIES,
        order=(eps, 2),
    )
    return d.step(
        cross(e_t, e_n),
        sp.Matrix([1, 0, eps * _h.diff(R)]),
        rule="m = e_t x e_n; the tangent's e_z part enters only at second order",
        by=Check.SERIES,
        order=(eps, 2),
    )


def _on_contact_line(v: sp.Matrix, profile: sp.Expr) -> sp.Matrix:
    return v.subs(_h, profile).doit().subs(R, A)


def _at_contact_line(d: Derivation, v: sp.Matrix, profile: sp.Expr, value: sp.Matrix, rule: str):
    """The step ``v`` on the contact line r = a of ``profile`` = ``value``, the derivatives
    and the substitution kept unevaluated so that the written-out ``value`` is checked."""
    held = v.subs(_h, profile).applyfunc(lambda e: sp.Subs(e, R, A) if e.has(R) else e)
    return d.step(held, value, rule=rule)


def _contour(integrand: sp.Matrix) -> sp.Matrix:
    """The contour integral over the contact line r = a of a vector on (e_r, e_phi, e_z)."""
    cartesian = to_cartesian(integrand) * A  # ds = a dphi
    return cartesian.applyfunc(lambda f: sp.Integral(sp.expand(f), (PHI, 0, 2 * sp.pi)))


def _force(d: Derivation, profile: sp.Expr) -> sp.Matrix:
    m = _conormal(d).subs(eps, 1)
    return _contour(GAMMA * _on_contact_line(m, profile))


def _moment(d: Derivation) -> sp.Matrix:
    """R x m on a contact line at radius r, to first order in the slope."""
    m = _conormal(d)
    lever = sp.Matrix([R, 0, eps * _h])  # the contact line point R = r e_r + h e_z
    return d.step(
        cross(lever, m),
        sp.Matrix([0, eps * (_h - R * _h.diff(R)), 0]),
        rule="R x m with R = a e_r + h e_z, to first order",
        by=Check.SERIES,
        order=(eps, 2),
    )


def _torque(d: Derivation, profile: sp.Expr) -> sp.Matrix:
    return _contour(GAMMA * _on_contact_line(_moment(d).subs(eps, 1), profile))


_E_Z = sp.Matrix([0, 0, 1])
_E_Y = sp.Matrix([0, 1, 0])
_FORCE = sp.Symbol(r"\mathbf{F}")
_TORQUE = sp.Symbol(r"\mathbf{T}")
_B0 = Symbol(b0, "monopole strength", "m")
_B1 = Symbol(b1, "dipole amplitude at the contact line", "m")


@_pinned_line("planar.monopole_conormal", title="Conormal on the contact line of a monopole")
def monopole_conormal(d: Derivation):
    m = _at_contact_line(
        d,
        _conormal(d).subs(eps, 1),
        b0 * sp.log(R),
        sp.Matrix([1, 0, b0 / A]),
        rule="on the contact line r = a of the monopole h = b_0 ln r",
    )
    return d.result(
        sp.Symbol(r"\mathbf{m}"),
        m,
        symbols=described(_B0, among=m),
        conditions=(SMALL_SLOPE,),
        printed=sp.Matrix([1, 0, b0 / A]),
        printed_tex=r"= {{\bf{e}}_r} + \frac{{{b_0}}}{a}{{\bf{e}}_z}.",
        verdict=Verdict.AGREES,
    )


@_pinned_line("planar.dipole_conormal", title="Conormal on the contact line of a dipole")
def dipole_conormal(d: Derivation):
    m = _at_contact_line(
        d,
        _conormal(d).subs(eps, 1),
        _mode(1, b1, 0),
        sp.Matrix([1, 0, -b1 * sp.cos(PHI) / A]),
        rule="on the contact line r = a of the dipole h = b_1 (a/r) cos phi",
    )
    return d.result(
        sp.Symbol(r"\mathbf{m}"),
        m,
        symbols=described(_B1, among=m),
        conditions=(SMALL_SLOPE,),
        printed=sp.Matrix([1, 0, -b1 / A * sp.cos(PHI)]),
        printed_tex=r"{\bf{m}} = {{\bf{e}}_r} - \frac{{{b_1}}}{a}\cos \phi~{{\bf{e}}_z}.",
        verdict=Verdict.AGREES,
    )


@_pinned_line("planar.dipole_moment_arm", title="Moment R x m on the contact line of a dipole")
def dipole_moment_arm(d: Derivation):
    moment = _at_contact_line(
        d,
        _moment(d).subs(eps, 1),
        _mode(1, b1, 0),
        sp.Matrix([0, 2 * b1 * sp.cos(PHI), 0]),
        rule="on the contact line r = a of the dipole: h and -r dh/dr each give b_1 cos phi",
    )
    return d.result(
        sp.Symbol(r"\mathbf{R} \times \mathbf{m}"),
        moment,
        symbols=described(_B1, among=moment),
        conditions=(SMALL_SLOPE, "|b_1| << a"),
        printed=sp.Matrix([0, 2 * b1 * sp.cos(PHI), 0]),
        printed_tex=r"&= {{\bf{e}}_\phi }({b_1}\cos \phi  + {b_1}\cos \phi ) = 2{b_1}\cos \phi~{{\bf{e}}_\phi },",
        verdict=Verdict.AGREES,
    )


@_pinned_line("planar.monopole_force", title="Capillary force on a monopole", label="force")
def monopole_force(d: Derivation):
    integral = _force(d, b0 * sp.log(R))
    force = d.step(
        integral,
        2 * sp.pi * GAMMA * b0 * _E_Z,
        rule="F = contour integral of gamma m ds, ds = a dphi",
        by=Check.INTEGRAL,
    )
    return d.result(
        _FORCE,
        force,
        symbols=described(_B0, among=force),
        conditions=(SMALL_SLOPE,),
        printed=2 * sp.pi * GAMMA * b0 * _E_Z,
        printed_tex=r"&= 2\pi {\gamma _{LV}}{b_0}{{\bf{e}}_z}.",
        verdict=Verdict.AGREES,
    )


_MODE = (
    Symbol(A_n, "cosine amplitude of the mode at the contact line", "m"),
    Symbol(B_n, "sine amplitude of the mode at the contact line", "m"),
)


@_pinned_line("planar.mode_force", title="No capillary force from any mode n >= 1")
def mode_force(d: Derivation):
    force = d.step(
        _force(d, _mode(k + 1)),
        sp.zeros(3, 1),
        rule="integrate over the contact line, n = k + 1 >= 1",
        by=Check.INTEGRAL,
    )
    return d.result(_FORCE, force, symbols=(), conditions=(SMALL_SLOPE,), verdict=Verdict.NOT_PRINTED)


@_pinned_line("planar.dipole_torque", title="Capillary torque on a dipole")
def dipole_torque(d: Derivation):
    torque = _torque(d, _mode(1, b1, d1))
    torque = d.step(
        torque,
        2 * sp.pi * A * GAMMA * (b1 * _E_Y - d1 * sp.Matrix([1, 0, 0])),
        rule="T = contour integral of gamma R x m ds",
        by=Check.INTEGRAL,
    )
    return d.result(
        _TORQUE,
        torque,
        symbols=described(_B1, Symbol(d1, "sine dipole amplitude at the contact line", "m"), among=torque),
        conditions=(SMALL_SLOPE,),
        printed=2 * sp.pi * A * GAMMA * b1 * _E_Y,
        printed_tex=r"&= 2\pi a{\gamma _{LV}}{b_1}~ {{\bf{e}}_y}.",
        printed_case={d1: 0},
        verdict=Verdict.AGREES,
    )


@_pinned_line("planar.mode_torque", title="No capillary torque from the monopole or any mode n >= 2")
def mode_torque(d: Derivation):
    d.step(
        _torque(d, b0 * sp.log(R)),
        sp.zeros(3, 1),
        rule="the monopole's moment is along e_phi with constant size",
        by=Check.INTEGRAL,
    )
    torque = d.step(
        _torque(d, _mode(k + 2)),
        sp.zeros(3, 1),
        rule="integrate over the contact line, n = k + 2 >= 2",
        by=Check.INTEGRAL,
    )
    return d.result(_TORQUE, torque, symbols=(), conditions=(SMALL_SLOPE,), verdict=Verdict.NOT_PRINTED)


# -- distortion energy ------------------------------------------------------------------------


@_pinned_line("planar.area_element", title="Small-slope area element")
def area_element(d: Derivation):
    grad2 = sp.Symbol(r"\nabla h \cdot \nabla h", nonnegative=True)
    element = d.step(
        sp.sqrt(1 + eps**2 * grad2),
        1 + eps**2 * grad2 / 2,
        rule="dA = sqrt(1 + |grad h|^2) dx dy, expanded to second order in the slope",
        by=Check.SERIES,
        order=(eps, 4),
    ).subs(eps, 1)
    return d.result(
        sp.Symbol(r"\mathrm{d}A_{LV} / \mathrm{d}x \mathrm{d}y"),
        element,
        symbols=(Symbol(grad2, "squared slope of the interface"),),
        conditions=(SMALL_SLOPE,),
        printed=1 + grad2 / 2,
        printed_tex=r"{\left({1 + \frac{{\nabla h \cdot \nabla h}}{2}}\right){\rm{d}}x{\rm{d}}y}",
        verdict=Verdict.AGREES,
    )


@_pinned_line("planar.mode_energy", title="Distortion energy of a pinned mode of order n")
def mode_energy(d: Derivation):
    d.use("planar.area_element")
    grad = gradient_polar(_mode(n))
    slope2 = d.step(
        grad.dot(grad),
        n**2 * A ** (2 * n) * (A_n**2 + B_n**2) / R ** (2 * n + 2),
        rule="|grad h|^2 of the mode (a/r)^n (A_n cos n phi + B_n sin n phi) does not depend on phi",
    )
    excess = sp.Integral(GAMMA * slope2 / 2 * R, (PHI, 0, 2 * sp.pi), (R, A, sp.oo))
    energy = d.step(
        excess,
        GAMMA * sp.pi * n * (A_n**2 + B_n**2) / 2,
        rule="integrate the excess area over the interface r > a",
        by=Check.INTEGRAL,
    )
    return d.result(
        E_dist,
        energy,
        symbols=described(Symbol(n, "order of the mode"), *_MODE, among=energy),
        conditions=(SMALL_SLOPE, "n >= 1 (the monopole's excess area diverges logarithmically)"),
        verdict=Verdict.NOT_PRINTED,
    )


@_pinned_line("planar.distortion_energy", title="Distortion energy of the quadrupole", label="p2")
def distortion_energy(d: Derivation):
    general = d.use("planar.mode_energy").rhs
    energy = d.step(
        general.subs({n: 2, A_n: h_qp, B_n: 0}),
        GAMMA * sp.pi * h_qp**2,
        rule="the quadrupole: n = 2, amplitude h_qp",
    )
    return d.result(
        E_dist,
        energy,
        symbols=described(Symbol(h_qp, "quadrupole amplitude at the contact line", "m"), among=energy),
        conditions=(SMALL_SLOPE,),
        printed=GAMMA * sp.pi * h_qp**2,
        printed_tex=r"&{E_{dist,{h_{qp}}}} = {\gamma _{LV}}\pi h_{qp}^2,",
        verdict=Verdict.AGREES,
    )


@_pinned_line("planar.pinned_hole", title="Hole and wetted area of a sphere with an undulated contact line")
def pinned_hole(d: Derivation):
    height = A * sp.cos(theta_t) + eps * h_qp * sp.cos(n * PHI)  # contact line above the centre
    cap = sp.Integral(A * (A - height), (PHI, 0, 2 * sp.pi))
    d.step(
        cap,
        2 * sp.pi * A**2 * (1 - sp.cos(theta_t)),
        rule="a zone of a sphere has area 2 pi a times its height (Archimedes), so the undulation leaves the wetted areas unchanged",
        by=Check.INTEGRAL,
    )
    hole = sp.Integral((A**2 - height**2) / 2, (PHI, 0, 2 * sp.pi))
    area = d.step(
        hole,
        sp.pi * A**2 * sp.sin(theta_t) ** 2 - sp.pi * eps**2 * h_qp**2 / 2,
        rule="the contact line at height z above the centre projects to radius sqrt(a^2 - z^2); integrate rho^2/2 over phi",
        by=Check.INTEGRAL,
    ).subs(eps, 1)
    return d.result(
        A_hole,
        area,
        symbols=described(
            _THETA_T,
            Symbol(h_qp, "amplitude of the contact line's undulation", "m"),
            Symbol(n, "order of the undulation"),
            among=area,
        ),
        conditions=("|h_qp| << a", "the contact line's mean height on the sphere is a cos theta_trapped"),
        verdict=Verdict.NOT_PRINTED,
    )


@_pinned_line("planar.hole_shrinkage", title="Energy of the hole's shrinkage under an undulated contact line")
def hole_shrinkage(d: Derivation):
    hole = d.use("planar.pinned_hole").rhs
    energy = d.step(
        GAMMA * (hole.subs(h_qp, 0) - hole),
        GAMMA * sp.pi * h_qp**2 / 2,
        rule="the interface gains the area the hole loses against a contact line projecting onto a circle",
    )
    return d.result(
        sp.Symbol(r"\Delta E_{hole}"),
        energy,
        symbols=described(Symbol(h_qp, "amplitude of the contact line's undulation", "m"), among=energy),
        conditions=("|h_qp| << a",),
        verdict=Verdict.NOT_PRINTED,
    )


def _pinned(d: Derivation, phase: str) -> sp.Expr:
    change = _attachment(d, phase)
    tensions = d.use("planar.young").rhs
    cap = d.use("planar.wetted_area").rhs.subs(theta0, theta_t)  # unchanged by the undulation
    hole = d.use("planar.pinned_hole").rhs.subs(n, 2)
    distortion = d.use("planar.distortion_energy").rhs
    sign = 1 if phase == "liquid" else -1
    energy = d.step(
        change.subs({A_SV: cap, dA_LV: -hole}).subs(gamma_SV, gamma_SL + tensions) + distortion,
        sign * GAMMA * sp.cos(theta0) * 2 * sp.pi * A**2 * (1 - sign * sp.cos(theta_t))
        - GAMMA * hole
        + distortion,
        rule="wetting at theta_0 on the cap bounded at theta_trapped, the hole, and E_dist",
    )
    s0, st = _half(theta0, phase) ** 2, _half(theta_t, phase) ** 2
    stable = -4 * GAMMA * sp.pi * A**2 * st * (2 * s0 - st) + sp.Rational(3, 2) * GAMMA * sp.pi * h_qp**2
    return d.step(energy, stable, rule=_HALF_ANGLE)


_PINNED_SYMBOLS = (_THETA_T, _THETA0, Symbol(h_qp, "quadrupole amplitude at the contact line", "m"))


@_pinned_line(
    "planar.pinned_trapping_energy",
    title="Trapping energy with a pinned quadrupole",
    label="p1",
)
def pinned_trapping_energy(d: Derivation):
    energy = _pinned(d, "liquid")
    return d.result(
        dE,
        energy,
        symbols=described(*_PINNED_SYMBOLS, among=energy),
        conditions=(SMALL_SLOPE, "|h_qp| << a sin theta_trapped", "the particle arrives from the liquid"),
        printed=-GAMMA * sp.pi * A**2 * (1 - sp.Abs(sp.cos(theta_t))) ** 2 + GAMMA * sp.pi * h_qp**2,
        printed_tex=r"&\Delta E_{planar} = E_2-E_1= - {\gamma _{LV}}\pi {a^2}(1 - \left| {\cos {\theta _{trapped}}} \right|)^{2} + {E_{dist,{h_{qp}}}},",
        verdict=Verdict.SUBTLE,
        agrees_when={theta0: theta_t, sp.Abs(sp.cos(theta_t)): sp.cos(theta_t)},
        differs_by=GAMMA * sp.pi * h_qp**2 / 2,
        reason="p1 takes the wetting energies at theta_trapped (gamma_SV - gamma_SL = gamma_LV cos theta_trapped, "
        "true only if theta_0 = theta_trapped) and a hole bounded by a circle; on a sphere the undulated "
        "contact line also shrinks the projected hole by pi h_qp^2/2, adding gamma_LV pi h_qp^2/2, "
        "the same order as E_dist.",
    )


@_pinned_line(
    "planar.pinned_trapping_from_vapour", title="Trapping energy with a pinned quadrupole, from the vapour"
)
def pinned_trapping_from_vapour(d: Derivation):
    energy = _pinned(d, "vapour")
    return d.result(
        dE,
        energy,
        symbols=described(*_PINNED_SYMBOLS, among=energy),
        conditions=(SMALL_SLOPE, "|h_qp| << a sin theta_trapped", "the particle arrives from the vapour"),
        verdict=Verdict.NOT_PRINTED,
    )


# -- numeric functions ------------------------------------------------------------------------

_ANGLE = (("a", A), ("theta", theta0), ("gamma", GAMMA))
_PINNED = (("a", A), ("theta", theta_t), ("gamma", GAMMA), ("h", h_qp), ("theta0", theta0))

NUMERIC = (
    Numeric("trapping_from_liquid", "planar.trapping_from_liquid", _ANGLE),
    Numeric("trapping_from_vapour", "planar.trapping_from_vapour", _ANGLE),
    Numeric("mode_energy", "planar.mode_energy", (("h", A_n), ("gamma", GAMMA), ("m", n)), fix={B_n: 0}),
    Numeric("pinned_from_liquid", "planar.pinned_trapping_energy", _PINNED),
    Numeric("pinned_from_vapour", "planar.pinned_trapping_from_vapour", _PINNED),
    Numeric("hole_shrinkage", "planar.hole_shrinkage", (("h", h_qp), ("gamma", GAMMA))),
    Numeric("monopole_force", "planar.monopole_force", (("gamma", GAMMA), ("b0", b0))),
    Numeric("dipole_torque", "planar.dipole_torque", (("a", A), ("gamma", GAMMA), ("b1", b1), ("d1", d1))),
)
