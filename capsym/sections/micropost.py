"""The interface molded by a circular micropost, and the migration of particles on it.

A post of radius R_m pins the interface at height H_m with slope angle psi at its edge; a
confining ring of radius R_ring pins it at height 0.  The linearised Young-Laplace equation
gives the host as A I0(L/l_c) + B K0(L/l_c) - dp/(drho g); its limit for R_m, L << l_c is the
printed logarithmic host, whose deviatoric curvature 2 R_m tan(psi)/L^2 drives particles
towards the post.  Equating the curvature capillary force (module curvature_energy, both
closures) to the viscous drag gives the trajectories; the pair approach law of the section
"Experimental observations" follows in the same way from the pair energy.
"""

from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, A, axisymmetric_curvatures, described
from capsym.sections.curvature_energy import _GRADIENT
from capsym.sections.curved import _PARTICLE, alpha, dc0, h_qp

_shape = partial(derivation, section=PAPER["micropost"], subsection="Interface shape")
_molding = partial(derivation, section=PAPER["micropost"], subsection="Molding of the fluid interface")
_experiments = partial(derivation, section=PAPER["experiments"])

L = sp.Symbol("L", positive=True)  # distance from the centre of the post
Rm = sp.Symbol("R_m", positive=True)
Rring = sp.Symbol("R_ring", positive=True)
lc = sp.Symbol("l_c", positive=True)
Hm = sp.Symbol("H_m", real=True)
psi = sp.Symbol(r"\psi", real=True)  # slope angle of the interface at the post's edge
dp = sp.Symbol(r"\Delta p", real=True)
drho_g = sp.Symbol(r"\Delta\rho g", positive=True)
A_I = sp.Symbol("A", real=True)  # the constants of the Bessel host
B_K = sp.Symbol("B", real=True)
h_host = sp.Symbol("h_host")
# trajectories
t = sp.Symbol("t", real=True)
t_f = sp.Symbol("t_f", real=True)
t_c = sp.Symbol("t_c", real=True)
L_f = sp.Symbol("L_f", positive=True)
L_0 = sp.Symbol("L_0", positive=True)
mu = sp.Symbol("mu", positive=True)
C_d = sp.Symbol("C_d", positive=True)
B = sp.Symbol("B", positive=True)  # the power-law constant as the paper defines it
eps = sp.Symbol("epsilon", positive=True)  # R_m / l_c
s = sp.Symbol("s", positive=True)  # L / R_m
rho = sp.Symbol("rho", positive=True)  # R_ring / l_c

_GEOMETRY = (
    Symbol(L, "distance from the centre of the micropost", "m"),
    Symbol(Rm, "radius of the micropost", "m"),
    Symbol(Rring, "radius of the confining ring (interface pinned there at height 0)", "m"),
    Symbol(lc, "capillary length sqrt(gamma / (drho g))", "m"),
    Symbol(Hm, "height of the interface at the post's edge, above the ring's contact line", "m"),
    Symbol(psi, "slope angle of the interface at the post's edge (descending away from it)", "rad"),
    Symbol(dp, "pressure jump across the interface (set by the liquid volume)", "Pa"),
    Symbol(drho_g, "density difference of the liquids times gravity", "N/m^3"),
    Symbol(A_I, "amplitude of I0 in the host", "m"),
    Symbol(B_K, "amplitude of K0 in the host", "m"),
)
_MOTION = (
    Symbol(t, "time", "s"),
    Symbol(t_f, "time at which the particle reaches L_f", "s"),
    Symbol(t_c, "time at which the law extrapolates to zero distance", "s"),
    Symbol(L_f, "final distance from the post's centre", "m"),
    Symbol(L_0, "initial distance from the post's centre", "m"),
    Symbol(mu, "viscosity the drag coefficient refers to", "Pa s"),
    Symbol(C_d, "drag coefficient: F_drag = mu a C_d U", "1"),
    Symbol(B, "power-law constant 2 pi gamma a h_p R_m tan(psi) / (C_d mu)", "m^4/s"),
)
_LINEAR = ("|grad h| << 1 (linearised Young-Laplace)", "axisymmetric host")
_INNER = "R_m, L << l_c at fixed R_ring / l_c (the post and the particle well inside a capillary length)"
_CREEP = (
    "creeping flow, Ca << 1 (drag mu a C_d U balances the capillary force)",
    "particle far from walls and neighbours, quadrupole aligned (alpha = 0)",
)


def _bessel(x: sp.Expr) -> sp.Expr:
    return A_I * sp.besseli(0, x) + B_K * sp.besselk(0, x) - dp / drho_g


@_shape("micropost.bessel_host", title="Host interface around a circular micropost", label="exact_h")
def bessel_host(d: Derivation):
    h = sp.Function("h")(L)
    d.premise(
        GAMMA * (sp.diff(h, L, 2) + sp.diff(h, L) / L),
        dp + drho_g * h,
        rule="the linearised Young-Laplace equation gamma lap h = dp + drho g h, axisymmetric about the post",
    )
    d.premise(lc, sp.sqrt(GAMMA / drho_g), rule="the capillary length")
    field = _bessel(L / lc)
    residual = (
        GAMMA * (sp.Derivative(field, (L, 2)) + sp.Derivative(field, L) / L) - dp - drho_g * field
    ).subs(GAMMA, drho_g * lc**2)
    d.step(residual, 0, rule="A I0(L/l_c) + B K0(L/l_c) - dp/(drho g) solves it for every A and B")
    x = sp.Symbol("x", positive=True)
    wronskian = sp.besseli(0, x) * sp.diff(sp.besselk(0, x), x) - sp.diff(sp.besseli(0, x), x) * sp.besselk(
        0, x
    )
    d.step(sp.Derivative(x * wronskian, x), 0, rule="Abel: x times the Wronskian of I0 and K0 is constant")
    d.step(
        sp.Limit(x * wronskian, x, 0),
        -1,
        rule="its value from x -> 0: the Wronskian is -1/x, never zero, so I0 and K0 are independent and "
        "this is the general axisymmetric solution",
    )
    field = d.step(
        sp.Subs(A_I * sp.besseli(0, x) + B_K * sp.besselk(0, x), x, L / lc) - dp / drho_g,
        field,
        rule="in the radius: x = L / l_c",
    )
    return d.result(
        h_host,
        field,
        symbols=described(*_GEOMETRY, among=field),
        conditions=_LINEAR,
        printed=field,
        printed_tex=r"{h_{host}} = A{I_0}\left( {\frac{L}{{{l_c}}}} \right) + B{K_0}\left( {\frac{L}{{{l_c}}}} \right) - \frac{{\Delta p}}{{\Delta \rho g}},",
        verdict=Verdict.AGREES,
    )


def _conditions(field: sp.Expr) -> list[sp.Eq]:
    return [
        sp.Eq(field.subs(L, Rm), Hm),
        sp.Eq(sp.diff(field, L).subs(L, Rm), -sp.tan(psi)),
        sp.Eq(field.subs(L, Rring), 0),
    ]


def _solved() -> dict:
    """A, B and dp from the three pinning conditions (a linear system)."""
    field = _bessel(L / lc)
    (solution,) = sp.solve(_conditions(field), [A_I, B_K, dp], dict=True)
    return solution


@_shape("micropost.pinning", title="The constants of the host from the pinning conditions")
def pinning(d: Derivation):
    field = d.use("micropost.bessel_host").rhs
    solution = _solved()
    exact = field.subs(solution)
    post, slope, ring = _conditions(exact)
    d.step(post.lhs, post.rhs, rule="pinned at the post's edge: h(R_m) = H_m")
    d.step(
        slope.lhs,
        slope.rhs,
        rule="slope at the post's edge: h'(R_m) = -tan psi (the angle set by the volume)",
    )
    d.step(ring.lhs, ring.rhs, rule="pinned at the ring: h(R_ring) = 0 (the datum)")
    d.step(
        _inner(d, solution[B_K]),
        Rm * sp.tan(psi),
        rule="which datum fixes which constant: for R_m << l_c the slope at the post fixes B = R_m tan psi "
        "(to O(epsilon^2 ln epsilon)); the two heights then fix A and dp, i.e. the liquid volume",
        by=Check.SERIES,
        order=(eps, 2),
    )
    lhs = sp.Matrix([A_I, B_K, dp / drho_g])
    system, data = sp.linear_eq_to_matrix([c.lhs - c.rhs for c in _conditions(field)], [A_I, B_K, dp])
    cramer = system.adjugate() * data / system.det()
    value = d.step(
        sp.Matrix([cramer[0], cramer[1], cramer[2] / drho_g]),
        sp.Matrix([solution[A_I], solution[B_K], solution[dp] / drho_g]),
        rule="the three conditions are linear in A, B and dp: Cramer's rule gives the same constants",
    )
    return d.result(
        lhs,
        value,
        symbols=described(*_GEOMETRY, among=value),
        conditions=_LINEAR,
        verdict=Verdict.NOT_PRINTED,
    )


def _exact_host() -> sp.Expr:
    return _bessel(L / lc).subs(_solved())


_z = sp.Symbol("z", positive=True)
_ln_eps = sp.Symbol(r"\ln\epsilon", real=True)
_TERMS = 5  # the Bessel series are kept to O(z^5 ln z): far below the O(epsilon^2) claimed


def _series_table() -> dict:
    return {
        (f, n): f(n, _z).series(_z, 0, _TERMS).removeO() for n in range(4) for f in (sp.besseli, sp.besselk)
    }


def _inner(d: Derivation, expr: sp.Expr) -> sp.Expr:
    """``expr`` for R_m / l_c = epsilon -> 0 with L / R_m = s and R_ring / l_c = rho fixed, every
    Bessel function of a small argument replaced by its series (a checked step) and ln(epsilon)
    by a symbol, so that what remains is rational in epsilon.

    SymPy's series of the unexpanded ratios of Bessel functions is unreliable (it returns a wrong
    leading term for the constant B); expanding each function first avoids that.
    """
    table = _series_table()
    keys = list(table)
    d.step(
        sp.Matrix([f(n, _z) for f, n in keys]),
        sp.Matrix([table[k] for k in keys]),
        rule="the series of I_n and K_n (n = 0..3) about z = 0, used for the arguments L/l_c and R_m/l_c",
        by=Check.SERIES,
        order=(_z, _TERMS),
    )
    scaled = expr.subs({L: Rm * s, Rring: rho * lc}).subs(lc, Rm / eps)

    def expanded(f):
        return table[(type(f), int(f.args[0]))].subs(_z, f.args[1])

    small = scaled.replace(lambda f: isinstance(f, sp.besseli | sp.besselk) and f.args[1].has(eps), expanded)
    return sp.expand_log(small, force=True).subs(sp.log(eps), _ln_eps)


def _plain(expr: sp.Expr) -> sp.Expr:
    return sp.expand_log(expr.subs({L: Rm * s}), force=True)


@_shape("micropost.log_host", title="The logarithmic host, the limit L << l_c", label="app_h")
def log_host(d: Derivation):
    d.use("micropost.pinning")
    log = Hm - Rm * sp.tan(psi) * sp.log(L / Rm)
    d.step(
        _inner(d, _exact_host()),
        _plain(log),
        rule="expand the exact host for R_m / l_c = epsilon -> 0 at fixed L / R_m = s and R_ring / l_c = rho: "
        "K0(x) = -ln(x/2) - gamma_E + O(x^2 ln x), I0(x) = 1 + O(x^2); the ring only sets dp (the volume)",
        by=Check.SERIES,
        order=(eps, 2),
    )
    log = d.step(sp.Subs(_plain(log), s, L / Rm), log, rule="back to L = R_m s")
    return d.result(
        h_host,
        log,
        symbols=described(*_GEOMETRY, among=log),
        conditions=(*_LINEAR, _INNER),
        printed=log,
        printed_tex=r"{h_{host}} \sim {H_m} - {R_m}\tan \psi \ln \left({\frac{L}{{{R_m}}}}\right).",
        verdict=Verdict.AGREES,
    )


@_shape("micropost.bessel_curvature", title="Deviatoric curvature of the exact host")
def bessel_curvature(d: Derivation):
    field = d.use("micropost.bessel_host").rhs
    x = L / lc
    mean, deviatoric = axisymmetric_curvatures(field, L)
    d.step(
        mean,
        (A_I * sp.besseli(0, x) + B_K * sp.besselk(0, x)) / (2 * lc**2),
        rule="the mean curvature (h'' + h'/L)/2 is (dp + drho g h)/(2 gamma): not zero, unlike the log host",
    )
    value = d.step(
        deviatoric,
        (A_I * sp.besseli(2, x) + B_K * sp.besselk(2, x)) / lc**2,
        rule="radial minus azimuthal curvature, h'' - h'/L; I2 = I0 - 2 I1/x and K2 = K0 + 2 K1/x",
    )
    d.step(
        sp.diff(value, L),
        (A_I * (sp.besseli(1, x) + sp.besseli(3, x)) - B_K * (sp.besselk(1, x) + sp.besselk(3, x)))
        / (2 * lc**3),
        rule="its gradient along L (I2' = (I1 + I3)/2, K2' = -(K1 + K3)/2): sums of positive terms, no cancellation",
    )
    return d.result(
        dc0,
        value,
        symbols=described(*_GEOMETRY, among=value),
        conditions=(
            *_LINEAR,
            "radial minus azimuthal: equal to c_1 - c_2 where the radial curvature is the larger",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_molding("micropost.log_curvature", title="Deviatoric curvature of the logarithmic host")
def log_curvature(d: Derivation):
    d.use("micropost.pinning")
    exact = d.use("micropost.bessel_curvature").rhs.subs(_solved())
    value = 2 * Rm * sp.tan(psi) / L**2
    d.step(
        _inner(d, exact * L**2),
        _plain(value * L**2),
        rule="the limit R_m / l_c -> 0 of the exact host's deviatoric curvature, as for the height",
        by=Check.SERIES,
        order=(eps, 2),
    )
    log = d.use("micropost.log_host").rhs
    mean, deviatoric = axisymmetric_curvatures(log, L)
    d.step(mean, 0, rule="the log host has zero mean curvature (it is harmonic)")
    d.step(deviatoric, value, rule="and the same deviatoric curvature computed from it directly")
    return d.result(
        dc0,
        value,
        symbols=described(*_GEOMETRY, among=value),
        conditions=(*_LINEAR, _INNER, "tan psi > 0: the radial curvature is c_1"),
        printed=value,
        printed_tex=r"\Delta c_0(L)={2R_m \tan \psi}/{L^2}",
        verdict=Verdict.AGREES,
    )


@_molding("micropost.log_gradient", title="Gradient of the deviatoric curvature around the post")
def log_gradient(d: Derivation):
    value = d.step(
        sp.diff(d.use("micropost.log_curvature").rhs, L),
        -4 * sp.tan(psi) * Rm / L**3,
        rule="differentiate along L",
    )
    return d.result(
        _GRADIENT,
        value,
        symbols=described(*_GEOMETRY, among=value),
        conditions=(*_LINEAR, _INNER),
        printed=value,
        printed_tex=r"{{{\rm{d}}\Delta {c_0}} \mathord{\left/ {\vphantom {{{\rm{d}}\Delta {c_0}} {{\rm{d}}L}}} \right."
        "\n"
        r" \kern-\nulldelimiterspace} {{\rm{d}}L}} =  - {{4\tan \psi {R_m}} \mathord{\left/ {\vphantom {{4\tan \psi {R_m}} {{L^3}}}} \right."
        "\n"
        r" \kern-\nulldelimiterspace} {{L^3}}}",
        verdict=Verdict.AGREES,
    )


@_molding("micropost.force", title="The curvature capillary force driving migration")
def force(d: Derivation):
    value = d.use("curvature_energy.force").rhs
    printed = GAMMA * sp.pi * A**2 * (h_qp / 2) * _GRADIENT
    d.step(
        d.use("curvature_energy.force_paper").rhs.subs(alpha, 0),
        printed,
        rule="the printed force is -dE/dL of the printed energy (curvature_energy.force_paper) at alpha = 0",
    )
    d.step(
        value.subs(alpha, 0) - printed,
        GAMMA * sp.pi * A**2 * (h_qp / 2 - A**2 * dc0 / 4) * _GRADIENT,
        rule="the consistent force (curvature_energy.force) exceeds it by the second half of the coupling, "
        "less the gradient of the pinning cost",
    )
    return d.result(
        sp.Symbol("F_curvature"),
        value,
        symbols=described(
            Symbol(dc0, "deviatoric curvature at the particle", "1/m"),
            *_PARTICLE,
            Symbol(_GRADIENT, "gradient of the deviatoric curvature along L", "1/m^2"),
            among=value,
        ),
        conditions=("a |grad Delta c_0| << Delta c_0", "zero mean curvature"),
        printed=printed,
        printed_tex=r"{F_{\rm{curvature}}} =  - \frac{{d{E_{\rm{curvature}}}}}{{{\rm{d}}L}} = \gamma \pi {a^2}(\frac{{{h_{p}}}}{2})\frac{{{\rm{d}}\Delta {c_0}}}{{{\rm{d}}L}},",
        printed_case={alpha: 0},
        verdict=Verdict.SUBTLE,
        differs_by=GAMMA * sp.pi * A**2 * (h_qp / 2 - A**2 * dc0 / 4) * _GRADIENT,
        reason="The printed force is -dE/dL of the printed energy (curvature_energy.force_paper); with the "
        "curvature energy closed consistently (curvature_energy.rotated) it is "
        "gamma pi a^2 (h_p - a^2 Delta c_0 / 4) dDelta c_0/dL: twice the printed coupling, less the pull of the "
        "pinning cost gamma pi a^4 Delta c_0^2 / 8 towards weaker curvature.",
    )


def _force_on_log(d: Derivation, key: str) -> sp.Expr:
    generic = d.use(key).rhs.subs(alpha, 0)
    return generic.subs(
        {_GRADIENT: d.use("micropost.log_gradient").rhs, dc0: d.use("micropost.log_curvature").rhs},
        simultaneous=True,
    )


_T = sp.tan(psi)


@_molding("micropost.force_log", title="Curvature force around the post, consistent closure")
def force_log(d: Derivation):
    value = d.step(
        _force_on_log(d, "curvature_energy.force"),
        -4 * sp.pi * GAMMA * A**2 * h_qp * Rm * _T / L**3 + 2 * sp.pi * GAMMA * A**4 * Rm**2 * _T**2 / L**5,
        rule="the consistent force (curvature_energy.force) with alpha = 0 in the log host's field",
    )
    stall = sp.Symbol("L_*", positive=True)
    d.solve(
        sp.Eq(value.subs(L, stall), 0),
        stall,
        solution=A * sp.sqrt(Rm * _T / (2 * h_qp)),
        rule="the force vanishes at L_* = a sqrt(R_m tan(psi) / (2 h_p)): closer in, the pinning cost pushes "
        "the particle out (h_p, tan psi > 0)",
    )
    return d.result(
        sp.Symbol("F_L"),
        value,
        symbols=(*described(*_GEOMETRY, among=value), *described(*_PARTICLE, among=value)),
        conditions=(_INNER, "alpha = 0", "a Delta c_0 << 1"),
        verdict=Verdict.NOT_PRINTED,
    )


@_molding("micropost.force_log_paper", title="Curvature force around the post, the paper's closure")
def force_log_paper(d: Derivation):
    value = d.step(
        _force_on_log(d, "curvature_energy.force_paper"),
        -2 * sp.pi * GAMMA * A**2 * h_qp * Rm * _T / L**3,
        rule="the printed force (curvature_energy.force_paper) with alpha = 0 in the log host's field",
    )
    return d.result(
        sp.Symbol("F_L"),
        value,
        symbols=(*described(*_GEOMETRY, among=value), *described(*_PARTICLE, among=value)),
        conditions=(_INNER, "alpha = 0"),
        verdict=Verdict.NOT_PRINTED,
    )


def _drag_balance(d: Derivation, force_value: sp.Expr) -> sp.Expr:
    velocity = sp.Symbol("U", real=True)  # dL/dt, negative while the particle approaches
    d.premise(
        mu * A * C_d * velocity,
        sp.Symbol("F_L"),
        rule="creeping flow: the drag mu a C_d U balances the capillary force (no inertia, Ca << 1)",
    )
    return force_value / (mu * A * C_d)


@_molding("micropost.power_law_constant", title="The constant of the migration power law")
def power_law_constant(d: Derivation):
    rate = _drag_balance(d, d.use("micropost.force_log_paper").rhs)
    value = d.step(-(L**3) * rate, 2 * sp.pi * GAMMA * A * h_qp * Rm * _T / (C_d * mu), rule="L^3 dL/dt = -B")
    return d.result(
        B,
        value,
        symbols=(*described(*_GEOMETRY, among=value), *described(*_PARTICLE, among=value), *_MOTION[5:7]),
        conditions=(*_CREEP, "the paper's closure of the curvature energy"),
        printed=value,
        printed_tex=r"B = \frac{{2\pi \gamma a{h_{p}}{R_m}}}{{{C_d}\mu }}\tan \psi",
        verdict=Verdict.AGREES,
    )


@_molding("micropost.power_law", title="Distance from the post against time", label="power")
def power_law(d: Derivation):
    d.use("micropost.power_law_constant")
    Lt = sp.Symbol("L(t)", positive=True)
    x = sp.Symbol("x", positive=True)
    d.step(
        sp.Integral(x**3, (x, Lt, L_f)),
        (L_f**4 - Lt**4) / 4,
        rule="integrate L^3 dL/dt = -B from t to t_f: the left side",
        by=Check.INTEGRAL,
    )
    fourth = d.solve(
        sp.Eq((L_f**4 - Lt**4) / 4, -B * (t_f - t)),
        Lt,
        solution=(4 * B * (t_f - t) + L_f**4) ** sp.Rational(1, 4),
        rule="equal to -B (t_f - t), the right side; the positive root",
    )
    printed = (B * (t_f - t) + L_f**4) ** sp.Rational(1, 4)
    return d.result(
        sp.Symbol("L(t)"),
        fourth,
        symbols=described(*_MOTION, among=fourth),
        conditions=(*_CREEP, _INNER, "the paper's closure (B of micropost.power_law_constant)"),
        printed=printed,
        printed_tex=r"L(t) = {\left[ {B({t_f} - t) + L^4{{({t_f})}}} \right]^{1/4}},",
        verdict=Verdict.TYPO,
        convention={B: 4 * B},
        reason="Integrating L^3 dL = -B dt gives (L_f^4 - L^4)/4 = -B (t_f - t), so L^4 = L_f^4 + 4 B (t_f - t); "
        "the printed law drops the 4 (it holds only with B four times the constant defined beside it).",
    )


@_molding("micropost.loglog_slope", title="The log-log slope of distance against time to contact")
def loglog_slope(d: Derivation):
    law = d.use("micropost.power_law").rhs
    tau = sp.Symbol("tau", positive=True)  # t_c - t
    extrapolated = d.step(
        law.subs(t_f, t_c - L_f**4 / (4 * B)),
        (4 * B * (t_c - t)) ** sp.Rational(1, 4),
        rule="with t_c = t_f + L_f^4/(4B), the time at which the law extrapolates to L = 0",
    )
    slope = d.step(
        tau * sp.diff(sp.log(extrapolated.subs(t, t_c - tau)), tau),
        sp.Rational(1, 4),
        rule="d ln L / d ln(t_c - t) = 1/4 exactly",
    )
    finite = sp.Symbol("tau_f", positive=True)  # t_f - t
    d.step(
        finite * sp.diff(sp.log(law.subs(t, t_f - finite)), finite),
        B * finite / (4 * B * finite + L_f**4),
        rule="but against t_f - t (time left to reach L_f) the local slope is below 1/4, reaching it only far "
        "away; a fit over a finite range with the wrong origin of time reads a smaller slope",
    )
    return d.result(
        sp.Symbol(r"\mathrm{d}\ln L/\mathrm{d}\ln(t_c - t)"),
        slope,
        symbols=(),
        conditions=(*_CREEP, _INNER, "t_c = t_f + L_f^4 / (4 B)"),
        printed=sp.Rational(1, 4),
        printed_tex=r"\text{When the particle position is graphed against time remaining to contact in log-log form, a line of slope}",
        verdict=Verdict.AGREES,
    )


@_molding("micropost.trajectory_pinned", title="Time to migrate between two distances, consistent closure")
def trajectory_pinned(d: Derivation):
    rate = _drag_balance(d, d.use("micropost.force_log").rhs)
    paper_b = d.use("micropost.power_law_constant").rhs
    stall2 = A**2 * Rm * _T / (2 * h_qp)
    d.step(rate, -2 * paper_b * (L**2 - stall2) / L**5, rule="dL/dt = -2B (L^2 - L_*^2) / L^5")
    x = sp.Symbol("x", positive=True)
    l2 = sp.Symbol("L_*^2", positive=True)
    b = sp.Symbol("b", positive=True)
    elapsed = (
        (L_0**4 - L**4) / 2 + l2 * (L_0**2 - L**2) + l2**2 * (sp.log(L_0**2 - l2) - sp.log(L**2 - l2))
    ) / (4 * b)
    d.step(
        sp.Integral(x**5 / (2 * b * (x**2 - l2)), (x, L, L_0)),
        elapsed,
        rule="t - t_0 = the integral of dL / |dL/dt| from L to L_0 (both beyond L_*)",
        by=Check.INTEGRAL,
        where=(L**2 > l2, L_0**2 > l2),
    )
    value = d.step(
        sp.Subs(elapsed, (l2, b), (stall2, paper_b)),
        elapsed.subs({l2: stall2, b: paper_b}),
        rule="with L_*^2 = a^2 R_m tan psi / (2 h_p) and b = B",
    )
    d.step(
        sp.limit(elapsed, l2, 0),
        (L_0**4 - L**4) / (8 * b),
        rule="without the pinning cost (L_* -> 0): the paper's power law with 2B in place of B",
    )
    return d.result(
        sp.Symbol("t - t_0"),
        value,
        symbols=(
            *described(*_GEOMETRY, among=value),
            *described(*_PARTICLE, among=value),
            *described(*_MOTION, among=value),
        ),
        conditions=(
            *_CREEP,
            _INNER,
            "the consistent closure",
            "L, L_0 > L_* = a sqrt(R_m tan psi / (2 h_p))",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


# -- pairs (section "Experimental observations") ------------------------------------------------

r12 = sp.Symbol("r_12", positive=True)
h1, h2 = sp.symbols("h_qp1 h_qp2", real=True)
alpha1, alpha2 = sp.symbols("alpha_1 alpha_2", real=True)
_PAIR = (
    Symbol(r12, "distance between the particle centres", "m"),
    Symbol(h1, "quadrupole amplitude of particle 1", "m"),
    Symbol(h2, "quadrupole amplitude of particle 2", "m"),
    Symbol(alpha1, "orientation of particle 1's quadrupole from the line of centres", "rad"),
    Symbol(alpha2, "orientation of particle 2's quadrupole from the line of centres", "rad"),
)


@_experiments("experiments.pair_approach", title="Approach of a quadrupole pair in creeping flow")
def pair_approach(d: Derivation):
    energy = d.use("reflections.pair_energy").rhs
    pull = -sp.diff(energy, r12)
    d.premise(
        sp.Symbol(r"\mathrm{d}r_{12}/\mathrm{d}t"),
        2 * sp.Symbol("F") / (mu * A * C_d),
        rule="each particle moves against its own drag mu a C_d U (no hydrodynamic interaction in the far "
        "field), the two symmetrically, so r_12 closes at twice one particle's speed",
    )
    k = 96 * sp.pi * GAMMA * A**3 * h1 * h2 * sp.cos(2 * (alpha1 + alpha2)) / (C_d * mu)
    rate = d.step(2 * pull / (mu * A * C_d), -k / r12**5, rule="dr_12/dt = -K / r_12^5")
    x = sp.Symbol("x", positive=True)
    d.step(
        sp.Integral(x**5, (x, 0, r12)),
        r12**6 / 6,
        rule="integrate r_12^5 dr_12 = -K dt from t to contact t_c (where the law reaches r_12 = 0)",
        by=Check.INTEGRAL,
    )
    value = d.solve(
        sp.Eq(r12**6 / 6, k * (t_c - t)),
        r12,
        rule="r_12^6 / 6 = K (t_c - t), solved for the real positive root",
        solution=(6 * k * (t_c - t)) ** sp.Rational(1, 6),
    )
    d.step(sp.diff(value, t), rate.subs(r12, value), rule="it solves dr_12/dt = -K / r_12^5")
    return d.result(
        r12,
        value,
        symbols=(*described(*_PAIR, among=value), *described(*_MOTION, among=value)),
        conditions=(
            "a / r_12 << 1 (far field)",
            "orientations fixed, cos 2(alpha_1 + alpha_2) > 0 (attraction)",
            "creeping flow",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_experiments("experiments.pair_slope", title="The log-log slope of a pair's separation against time")
def pair_slope(d: Derivation):
    law = d.use("experiments.pair_approach").rhs
    tau = sp.Symbol("tau", positive=True)
    slope = d.step(
        tau * sp.diff(sp.log(law.subs(t, t_c - tau)), tau),
        sp.Rational(1, 6),
        rule="d ln r_12 / d ln(t_c - t)",
    )
    return d.result(
        sp.Symbol(r"\mathrm{d}\ln r_{12}/\mathrm{d}\ln(t_c - t)"),
        slope,
        symbols=(),
        conditions=("a / r_12 << 1", "creeping flow", "t_c where the far-field law reaches r_12 = 0"),
        printed=sp.Rational(1, 6),
        printed_tex=r"{r_{12}} \sim {({t_c} - t)^{1/6}}",
        verdict=Verdict.AGREES,
    )


# -- numeric functions ------------------------------------------------------------------------

_H = (("Rm", Rm), ("psi", psi))
_P = (("a", A), ("h", h_qp), ("gamma", GAMMA))
NUMERIC = (
    Numeric("host_log", "micropost.log_host", (("L", L), *_H, ("Hm", Hm))),
    Numeric("dc0_log", "micropost.log_curvature", (("L", L), *_H)),
    Numeric("gradient_log", "micropost.log_gradient", (("L", L), *_H)),
    Numeric("force_log_pinned", "micropost.force_log", (("L", L), *_H, *_P)),
    Numeric("force_log_paper", "micropost.force_log_paper", (("L", L), *_H, *_P)),
    Numeric("power_law_constant", "micropost.power_law_constant", (*_H, *_P, ("mu", mu), ("Cd", C_d))),
    Numeric("power_law", "micropost.power_law", (("t", t), ("tf", t_f), ("Lf", L_f), ("B", B))),
    Numeric(
        "elapsed_pinned",
        "micropost.trajectory_pinned",
        (("L", L), ("L0", L_0), *_H, *_P, ("mu", mu), ("Cd", C_d)),
    ),
    Numeric(
        "pair_separation",
        "experiments.pair_approach",
        (
            ("t", t),
            ("tc", t_c),
            ("a", A),
            ("h1", h1),
            ("h2", h2),
            ("alpha1", alpha1),
            ("alpha2", alpha2),
            ("gamma", GAMMA),
            ("mu", mu),
            ("Cd", C_d),
        ),
    ),
)
