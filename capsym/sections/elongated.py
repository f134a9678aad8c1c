"""Elongated particles: the elliptic quadrupole, its far field, its asymmetry and its pairs.

An elongated particle's contact line is modelled as an ellipse, semi-axes a >= b, in the
elliptic coordinates x = c cosh(xi) cos(eta), y = c sinh(xi) sin(eta), c^2 = a^2 - b^2,
where it is the line xi = xi_0.  The map z = c cosh(xi + i eta) is conformal, so
Laplace's equation keeps its Cartesian form in (xi, eta) and the Dirichlet energy is the
same integral in either coordinates.  The contact line carries H cos 2 eta (H > 0 raises
the tips, eta = 0 and pi).  Far away the field is a series of polar multipoles
Re[q_k e^{2ik alpha} / z^{2k}]; the pair energy of two such particles follows from the
reciprocity integral of their fields (first order in the interaction) and from the cost of
pinning each contact line in its neighbour's saddle (second order).
"""

from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, PHI, A, R
from capsym.sections._laplace import shifted_multipole
from capsym.sections.reflections import alpha1, alpha2, r12

_shape = partial(derivation, section=PAPER["elongated"])
_pairs = partial(derivation, section=PAPER["experiments"])

b = sp.Symbol("b", positive=True)
c = sp.Symbol("c", positive=True)
xi = sp.Symbol("xi", positive=True)
xi0 = sp.Symbol("xi_0", positive=True)
eta = sp.Symbol("eta", real=True)
H = sp.Symbol("H", real=True)
H1, H2 = sp.symbols("H_1 H_2", real=True)
m = sp.Symbol("m", integer=True, positive=True)
x, y = sp.symbols("x y", real=True)
q = sp.Symbol("q", nonnegative=True)  # (a - b) / (a + b)
t = sp.Symbol("t", positive=True)  # 1 / z in the far-field series
Pr, Pi = sp.symbols("P_r P_i", real=True)  # an external saddle Re[P z^2], P = P_r + i P_i
tau = sp.Symbol("tau", positive=True)  # time to contact t_c - t
lam = sp.Symbol("lambda", real=True)

_SEMI = (
    Symbol(A, "major semi-axis of the elliptic contact line", "m"),
    Symbol(b, "minor semi-axis of the elliptic contact line (b <= a)", "m"),
)
_ELLIPTIC = (
    Symbol(c, "focal half-distance, c^2 = a^2 - b^2", "m"),
    Symbol(xi, "elliptic radial coordinate", "1"),
    Symbol(xi0, "elliptic radial coordinate of the contact line", "1"),
    Symbol(eta, "elliptic angle (eta = 0, pi at the tips)", "rad"),
)
_H = Symbol(H, "amplitude of the elliptic quadrupole H cos 2 eta at the contact line", "m")
_G = Symbol(GAMMA, "interfacial tension", "N/m")
_PAIR = (
    Symbol(r12, "distance between the particle centres", "m"),
    Symbol(alpha1, "angle of particle 1's major axis from the line of centres (1 to 2)", "rad"),
    Symbol(alpha2, "angle of particle 2's major axis from the line of centres (1 to 2)", "rad"),
    Symbol(H1, "elliptic-quadrupole amplitude of particle 1", "m"),
    Symbol(H2, "elliptic-quadrupole amplitude of particle 2", "m"),
)
_ORDER = 8  # the pair energy is kept to O(r_12^-8); the next terms are O(r_12^-10)
SMALL = "|grad h| << 1 (small slopes)"
FAR = "a / r_12 << 1 (far field, series in 1/r_12)"


def _described(expr: sp.Basic, *extra: Symbol) -> tuple[Symbol, ...]:
    every = (*_SEMI, *_ELLIPTIC, _H, _G, *_PAIR, *extra)
    return tuple(s for s in every if s.symbol in expr.free_symbols)


def _mode(k) -> sp.Expr:
    return sp.exp(-k * xi) * sp.cos(k * eta)


def _flat_laplacian(f: sp.Expr) -> sp.Expr:
    return sp.diff(f, xi, 2) + sp.diff(f, eta, 2)


#: the contact line xi_0 in terms of the semi-axes
_XI0 = {sp.exp(xi0): (A + b) / c, c: sp.sqrt(A**2 - b**2)}


def _in_semi_axes(expr: sp.Expr) -> sp.Expr:
    """Eliminate xi_0 (e^{xi_0} = (a + b)/c) and then c (c^2 = a^2 - b^2)."""
    expr = sp.expand(sp.expand_power_exp(sp.expand(expr.rewrite(sp.exp)))).subs(sp.exp(xi0), (A + b) / c)
    return sp.factor(sp.simplify(expr.subs(c, sp.sqrt(A**2 - b**2))))


@_shape("elongated.laplacian", title="Laplace's equation in elliptic coordinates")
def laplacian(d: Derivation):
    X = c * sp.cosh(xi) * sp.cos(eta)
    Y = c * sp.sinh(xi) * sp.sin(eta)
    d.premise(
        sp.Symbol("z"),
        c * sp.cosh(xi + sp.I * eta),
        rule="elliptic coordinates: x + i y = c cosh(xi + i eta), c the focal half-distance",
    )
    d.step(c * sp.cosh(xi + sp.I * eta), X + sp.I * Y, rule="real and imaginary parts")
    d.step(sp.Derivative(X, xi) - sp.Derivative(Y, eta), 0, rule="Cauchy-Riemann: x_xi = y_eta")
    d.step(
        sp.Derivative(X, eta) + sp.Derivative(Y, xi),
        0,
        rule="Cauchy-Riemann: x_eta = -y_xi (the map is conformal)",
    )
    scale = d.step(
        sp.diff(X, xi) ** 2 + sp.diff(Y, xi) ** 2,
        c**2 * (sp.sinh(xi) ** 2 + sp.sin(eta) ** 2),
        rule="the squared scale factor, equal for xi and eta: |dz/dw|^2",
    )
    f = sp.Function("f")(xi, eta)
    # the chain rule inverted: f_xi = x_xi f_x + y_xi f_y and f_eta = -y_xi f_x + x_xi f_y
    # (Cauchy-Riemann) give the Cartesian derivatives as operators in (xi, eta)
    x_xi, y_xi = sp.diff(X, xi), sp.diff(Y, xi)
    jacobian = x_xi**2 + y_xi**2

    def d_x(g):
        return (x_xi * sp.Derivative(g, xi) - y_xi * sp.Derivative(g, eta)) / jacobian

    def d_y(g):
        return (y_xi * sp.Derivative(g, xi) + x_xi * sp.Derivative(g, eta)) / jacobian

    for operator, form, image in (
        (d_x, "d/dx = (x_xi d_xi - y_xi d_eta) / J", "(1, 0)"),
        (d_y, "d/dy = (y_xi d_xi + x_xi d_eta) / J", "(0, 1)"),
    ):
        d.step(
            sp.Matrix([operator(X), operator(Y)]),
            sp.Matrix(sp.sympify(image)),
            rule=f"{form}, J = x_xi^2 + y_xi^2: it maps (x, y) to {image}, which fixes a first-order operator",
        )
    flat = sp.Derivative(f, (xi, 2)) + sp.Derivative(f, (eta, 2))
    d.step(
        d_x(d_x(f)) + d_y(d_y(f)),
        flat / jacobian,
        rule="f_xx + f_yy by the chain rule: the first-order terms cancel, as x_xi and y_xi are harmonic",
    )
    lap = d.step(flat / jacobian, flat / scale, rule="J is the squared scale factor")
    d.step(
        flat.subs(f, _mode(m)),
        0,
        rule="the decaying modes e^{-m xi} cos(m eta) (and sin) are harmonic in (xi, eta), hence in (x, y)",
    )
    return d.result(
        sp.Symbol(r"\nabla^2 f"),
        lap,
        symbols=_described(c * xi * eta),
        conditions=("c > 0, xi >= 0, eta in [0, 2 pi)",),
        verdict=Verdict.NOT_PRINTED,
    )


@_shape("elongated.contact_line", title="The elliptic contact line as a coordinate line")
def contact_line(d: Derivation):
    d.premise(
        sp.Matrix([c * sp.cosh(xi0), c * sp.sinh(xi0)]),
        sp.Matrix([A, b]),
        rule="the contact line xi = xi_0 is the ellipse with semi-axes a (along x) and b",
    )
    d.step(c**2 * (sp.cosh(xi0) ** 2 - sp.sinh(xi0) ** 2), c**2, rule="a^2 - b^2 = c^2")
    d.step(c * sp.cosh(xi0) + c * sp.sinh(xi0), c * sp.exp(xi0), rule="a + b = c e^{xi_0}")
    d.step(c * sp.cosh(xi0) - c * sp.sinh(xi0), c * sp.exp(-xi0), rule="a - b = c e^{-xi_0}")
    value = d.solve(
        sp.Eq(sp.exp(2 * xi0), (A + b) / (A - b)),
        xi0,
        rule="e^{2 xi_0} = (a + b)/(a - b), the ratio of the last two",
        solution=sp.log((A + b) / sp.sqrt(A**2 - b**2)),
    )
    return d.result(
        xi0,
        value,
        symbols=_SEMI,
        conditions=("a > b > 0",),
        verdict=Verdict.NOT_PRINTED,
    )


@_shape("elongated.exterior_solution", title="The elliptic quadrupole outside its contact line")
def exterior_solution(d: Derivation):
    h = H * sp.exp(-2 * (xi - xi0)) * sp.cos(2 * eta)
    d.step(_flat_laplacian(h), 0, rule="h is the m = 2 decaying mode, harmonic (elongated.laplacian)")
    d.step(h.subs(xi, xi0), H * sp.cos(2 * eta), rule="it meets the contact line's height H cos 2 eta")
    d.step(sp.limit(h * sp.exp(xi), xi, sp.oo), 0, rule="and decays (as 1/r^2, r ~ c e^xi / 2)")
    d.step(
        h.subs(eta, eta + sp.pi) - h,
        0,
        rule="even under z -> -z: no monopole or dipole, so the particle carries no net force and no "
        "tilt is needed (free and pinned particles alike)",
    )
    d.step(
        sp.re(sp.expand_complex(H * sp.exp(2 * xi0) * sp.exp(-2 * (xi + sp.I * eta)))),
        h,
        rule="h = Re[H e^{2 xi_0} e^{-2w}], w = xi + i eta, and e^{-w} = (z - sqrt(z^2 - c^2))/c",
    )
    zsym = sp.Symbol("z", positive=True)  # the identities hold on the branch ~ z; checked on z > c
    d.step(
        (zsym - sp.sqrt(zsym**2 - c**2)) * (zsym + sp.sqrt(zsym**2 - c**2)),
        c**2,
        rule="so e^{-w} = c / (z + sqrt(z^2 - c^2)), which does not cancel as c -> 0",
    )
    cart = H * ((A + b) / (zsym + sp.sqrt(zsym**2 - A**2 + b**2))) ** 2
    d.step(
        (H * sp.exp(2 * xi0) * (c / (zsym + sp.sqrt(zsym**2 - c**2))) ** 2).subs(sp.exp(xi0), (A + b) / c),
        cart.subs(A**2 - b**2, c**2).subs(-(A**2) + b**2, -(c**2)),
        rule="e^{xi_0} = (a + b)/c (elongated.contact_line)",
    )
    d.step(
        cart.subs({b: A}),
        H * A**2 / zsym**2,
        rule="a circle (b = a): the polar quadrupole h a^2 cos 2phi / r^2",
    )
    return d.result(
        sp.Symbol("h"),
        h,
        symbols=_described(h),
        conditions=(SMALL, "xi >= xi_0 (outside the contact line)", "z + sqrt(z^2 - c^2) on the branch ~ 2z"),
        verdict=Verdict.NOT_PRINTED,
    )


@_shape("elongated.isolated_energy", title="Distortion energy of an isolated elliptic quadrupole")
def isolated_energy(d: Derivation):
    h = d.use("elongated.exterior_solution").rhs
    grad2 = d.step(
        sp.diff(h, xi) ** 2 + sp.diff(h, eta) ** 2,
        4 * H**2 * sp.exp(-4 * (xi - xi0)),
        rule="|grad h|^2 dA = (h_xi^2 + h_eta^2) dxi deta (conformal: the scale factors cancel); "
        "the density is uniform in eta",
    )
    energy = d.step(
        GAMMA / 2 * sp.Integral(grad2, (xi, xi0, sp.oo), (eta, 0, 2 * sp.pi)),
        GAMMA * sp.pi * H**2,
        rule="(gamma/2) times the integral over the exterior xi > xi_0",
        by=Check.INTEGRAL,
    )
    d.step(
        -GAMMA / 2 * sp.Integral((h * sp.diff(h, xi)).subs(xi, xi0), (eta, 0, 2 * sp.pi)),
        energy,
        rule="the same from the contour integral -(gamma/2) oint h dh/dn ds on the contact line "
        "(dh/dn ds = dh/dxi deta)",
        by=Check.INTEGRAL,
    )
    circle = d.use("planar.distortion_energy").rhs
    h_qp = next(s for s in circle.free_symbols if s.name.startswith("h"))
    d.step(
        circle.subs(h_qp, H).subs({s: GAMMA for s in circle.free_symbols if s.name.startswith("gamma")}),
        energy,
        rule="the same as a circle's gamma pi h_qp^2 (planar.distortion_energy) at h_qp = H, for every "
        "aspect ratio: the energy is conformally invariant",
    )
    return d.result(
        sp.Symbol(r"E_{dist}"),
        energy,
        symbols=_described(energy),
        conditions=(SMALL, "contact line pinned at H cos 2 eta"),
        verdict=Verdict.NOT_PRINTED,
    )


def _catalan_series(terms: int) -> sp.Expr:
    return sum(sp.catalan(k) * (c**2 * t**2 / 4) ** k for k in range(1, terms + 1))


_FAR_TERMS = 4


def far_coefficient(k: int) -> sp.Expr:
    """q_k: the field is Re sum_k q_k e^{2ik alpha} / z^{2k} (major axis at alpha)."""
    return H * (A + b) ** 2 * sp.catalan(k) * (A**2 - b**2) ** (k - 1) / 4**k


@_shape("elongated.far_field", title="The elliptic quadrupole's far field as polar multipoles")
def far_field(d: Derivation):
    d.use("elongated.exterior_solution")
    d.step(
        ((1 - sp.sqrt(1 - c**2 * t**2)) / (c * t)) ** 2,
        _catalan_series(_FAR_TERMS),
        rule="e^{-2w} = ((z - sqrt(z^2 - c^2))/c)^2 in t = 1/z: the square of the Catalan generating "
        "function, sum_k C_k (c^2 / 4z^2)^k, C_k = binomial(2k, k)/(k + 1)",
        by=Check.SERIES,
        order=(t, 2 * _FAR_TERMS + 2),
    )
    coefficient = sp.exp(2 * xi0) * sp.catalan(m) * (c / 2) ** (2 * m)
    d.step(
        coefficient.subs(sp.exp(2 * xi0), ((A + b) / c) ** 2).subs(c, sp.sqrt(A**2 - b**2)),
        H**-1 * far_coefficient(m),
        rule="times H e^{2 xi_0}, e^{xi_0} = (a + b)/c: the coefficient q_m of Re[1/z^{2m}]",
    )
    field = sum(far_coefficient(k) * sp.cos(2 * k * PHI) / R ** (2 * k) for k in range(1, 3))
    inverse = (sp.cos(PHI) - sp.I * sp.sin(PHI)) / R  # 1/z, z = r e^{i phi}
    polar = sum(
        H * coefficient.subs(m, k) * (inverse ** (2 * k) + sp.conjugate(inverse) ** (2 * k)) / 2
        for k in (1, 2)
    )
    d.step(
        field,
        polar.subs(sp.exp(2 * xi0), ((A + b) / c) ** 2).subs(c, sp.sqrt(A**2 - b**2)),
        rule="h = Re[H e^{2 xi_0} e^{-2w}] (elongated.exterior_solution) with the series above, term by term: "
        "Re[1/z^{2k}] = cos(2k phi) / r^{2k}; the terms k = 1, 2 (to O(r^-6))",
    )
    d.step(
        far_coefficient(1).subs(b, A),
        H * A**2,
        rule="a circle: h a^2, the polar quadrupole of planar.multipoles",
    )
    a_eff = (A + b) / 2
    d.step(
        far_coefficient(1),
        H * a_eff**2,
        rule="the polar quadrupole of a circle of radius (a + b)/2 carrying the same amplitude H; "
        "that circle also has the same energy gamma pi H^2 (elongated.isolated_energy)",
    )
    return d.result(
        sp.Symbol("h"),
        field,
        symbols=_described(
            field,
            Symbol(R, "distance from the centre", "m"),
            Symbol(PHI, "polar angle from the major axis", "rad"),
        ),
        conditions=(SMALL, "r > c (the series converges outside the foci)", "terms to O(r^-6)"),
        verdict=Verdict.NOT_PRINTED,
    )


@_shape("elongated.far_amplitude", title="The polar quadrupole of the equivalent circle")
def far_amplitude(d: Derivation):
    field = d.use("elongated.far_field").rhs
    q2 = d.step(
        sp.expand(field).coeff(sp.cos(2 * PHI)) * R**2,
        H * (A + b) ** 2 / 4,
        rule="the coefficient of cos 2phi / r^2",
    )
    return d.result(
        sp.Symbol(r"h_{eff} a_{eff}^2"),
        q2,
        symbols=_described(q2),
        conditions=(SMALL,),
        verdict=Verdict.NOT_PRINTED,
    )


@_shape("elongated.hexadecapole", title="The next polar mode of the elliptic quadrupole")
def hexadecapole(d: Derivation):
    field = d.use("elongated.far_field").rhs
    q4 = d.step(
        sp.expand(field).coeff(sp.cos(4 * PHI)) * R**4,
        H * (A + b) ** 3 * (A - b) / 8,
        rule="the coefficient of cos 4phi / r^4: q_2 = H (a + b)^2 (a^2 - b^2)/8, zero for a circle",
    )
    return d.result(
        sp.Symbol("q_4"),
        q4,
        symbols=_described(q4),
        conditions=(SMALL,),
        verdict=Verdict.NOT_PRINTED,
    )


@_shape("elongated.aperture", title="Angular aperture of the rise at each tip")
def aperture(d: Derivation):
    h = d.use("elongated.exterior_solution").rhs
    d.step(h.subs(eta, sp.pi / 4), 0, rule="h = 0 on the hyperbolae eta = +-pi/4, +-3pi/4 (at every xi)")
    d.step(
        (c * sp.sinh(xi) * sp.sin(eta)) / (c * sp.cosh(xi) * sp.cos(eta)),
        sp.tanh(xi) * sp.tan(eta),
        rule="the polar angle of a point: tan phi = y/x = tanh(xi) tan(eta)",
    )
    line = d.use("elongated.contact_line").rhs
    d.step(sp.tanh(line), b / A, rule="tanh xi_0 = b/a (elongated.contact_line)")
    tip = 2 * sp.atan(b / A)
    d.step(
        2 * sp.atan(sp.tanh(xi) * sp.tan(sp.pi / 4)).subs(sp.tanh(xi), b / A),
        tip,
        rule="the rise at a tip spans |eta| < pi/4, i.e. |phi| < arctan(b/a) on the contact line",
    )
    d.step(
        sp.limit(2 * sp.atan(sp.tanh(xi)), xi, sp.oo), sp.pi / 2, rule="far away the aperture opens to pi/2"
    )
    d.step(tip.subs(b, A), sp.pi / 2, rule="a circle: pi/2, rise and fall alike")
    return d.result(
        sp.Symbol(r"\Delta\phi_{tip}"),
        tip,
        symbols=_SEMI,
        conditions=("at the contact line; the side's fall spans pi - 2 arctan(b/a)",),
        printed=sp.pi / 2,
        printed_tex=r"apertures of exactly ${{\pi  \mathord{\left/ {\vphantom {\pi  2}} \right. "
        r"\kern-\nulldelimiterspace} 2}}$",
        printed_case={b: A},
        verdict=Verdict.AGREES,
    )


@_shape("elongated.area_by_sign", title="Excess area of the rise and of the fall")
def area_by_sign(d: Derivation):
    h = d.use("elongated.exterior_solution").rhs
    density = sp.diff(h, xi) ** 2 + sp.diff(h, eta) ** 2
    total = sp.Integral(density, (xi, xi0, sp.oo), (eta, 0, 2 * sp.pi))
    tips = sp.Integral(density, (xi, xi0, sp.oo), (eta, -sp.pi / 4, sp.pi / 4))
    fraction = d.step(
        2 * tips / total,
        sp.Rational(1, 2),
        rule="the energy density is uniform in eta: the two tip regions of rise (|eta| < pi/4 and its "
        "mirror) hold half the excess area at every aspect ratio, in a polar aperture 2 arctan(b/a) "
        "each instead of pi/2",
        by=Check.INTEGRAL,
    )
    return d.result(
        sp.Symbol(r"A_{rise}/A_{excess}"),
        fraction,
        symbols=(),
        conditions=(SMALL, "regions bounded by the zero-height lines eta = +-pi/4, +-3pi/4"),
        verdict=Verdict.NOT_PRINTED,
    )


@_shape("elongated.tip_fraction", title="Excess area in the polar quadrants about the tips")
def tip_fraction(d: Derivation):
    d.use("elongated.isolated_energy")
    u = sp.Symbol("u", positive=True)
    bound = sp.atan(1 / sp.tanh(xi))
    d.step(
        sp.tanh(xi) * sp.tan(bound),
        1,
        rule="the quadrant |phi| < pi/4 about a tip is |eta| < arctan(coth xi) at each xi",
    )
    d.step(sp.diff(bound, xi), -1 / sp.cosh(2 * xi), rule="d/dxi arctan(coth xi) = -1/cosh 2xi")
    weight = sp.exp(-4 * (xi - xi0))
    d.step(
        weight * bound,
        sp.diff(-weight * bound / 4, xi) - weight / (4 * sp.cosh(2 * xi)),
        rule="the density 4 H^2 e^{-4(xi - xi_0)} is uniform in eta, so the fraction is "
        "4 int e^{-4(xi-xi_0)} eta_b dxi / (2 pi int e^{-4(xi-xi_0)} dxi); integrate by parts "
        "(the boundary term at infinity vanishes)",
    )
    d.step(
        2 * sp.pi * sp.Integral(weight, (xi, xi0, sp.oo)),
        sp.pi / 2,
        rule="the denominator",
        by=Check.INTEGRAL,
    )
    d.step(
        (sp.exp(-4 * xi) / sp.cosh(2 * xi) * sp.Abs(sp.diff(sp.exp(-2 * xi), xi)) ** -1).subs(
            xi, -sp.log(u) / 2
        ),
        u**2 / (1 + u**2),
        rule="substitute u = e^{-2 xi}",
    )
    d.step(
        sp.Integral(u**2 / (1 + u**2), (u, 0, q)),
        q - sp.atan(q),
        rule="and integrate, q = e^{-2 xi_0} = (a - b)/(a + b) (elongated.contact_line)",
        by=Check.INTEGRAL,
    )
    line = d.use("elongated.contact_line").rhs
    d.step(1 / sp.tanh(line), A / b, rule="coth xi_0 = a/b")
    d.step(
        sp.tan(sp.atan(A / b) - sp.pi / 4),
        (A - b) / (A + b),
        rule="arctan(a/b) = pi/4 + arctan q, both sides in [pi/4, pi/2)",
    )
    value = sp.Rational(1, 2) + 2 / sp.pi * ((1 + 1 / q**2) * sp.atan(q) - 1 / q)
    closed = (8 / sp.pi) * ((sp.pi / 4 + sp.atan(q)) / 4 - (q - sp.atan(q)) / (4 * q**2))
    d.step(closed, value, rule="collect")
    series = sp.Rational(1, 2) + 2 / sp.pi * sum(
        (-1) ** (n - 1) * 2 * q ** (2 * n - 1) / (4 * n**2 - 1) for n in range(1, 5)
    )
    d.step(
        value,
        series,
        rule="its series for small q (the closed form cancels there): 1/2 + (4/3pi) q - ...",
        by=Check.SERIES,
        order=(q, 9),
    )
    d.step(sp.limit(value, q, 1), sp.Rational(3, 2) - 2 / sp.pi, rule="a needle (b -> 0): 3/2 - 2/pi = 0.863")
    return d.result(
        sp.Symbol(r"A_{tips}/A_{excess}"),
        value,
        symbols=(Symbol(q, "(a - b)/(a + b), 0 for a circle, 1 for a needle", "1"),),
        conditions=(SMALL, "the quadrants |phi| < pi/4 and |phi - pi| < pi/4 about the major axis"),
        verdict=Verdict.NOT_PRINTED,
    )


# -- pairs ------------------------------------------------------------------------------------


def _complex_field(k_max: int, amplitude: sp.Expr, angle: sp.Symbol) -> list[sp.Expr]:
    """Complex coefficients of z^{-2k} of one particle's far field, k = 1..k_max."""
    return [far_coefficient(k).subs(H, amplitude) * sp.exp(2 * sp.I * k * angle) for k in range(1, k_max + 1)]


def _reciprocity(mu: int, nu: int) -> tuple[sp.Expr, sp.Expr]:
    """oint (u dH/dr - H du/dr) r dphi for u = Re[Q z^-mu], H = Re[P z^nu], and its value."""
    Qr, Qi = sp.symbols("Q_r Q_i", real=True)
    z = R * sp.exp(sp.I * PHI)
    u = sp.re(sp.expand_complex((Qr + sp.I * Qi) * z**-mu))
    Hf = sp.re(sp.expand_complex((Pr + sp.I * Pi) * z**nu))
    lhs = sp.Integral(sp.expand(u * sp.diff(Hf, R) - Hf * sp.diff(u, R)) * R, (PHI, 0, 2 * sp.pi))
    value = 2 * sp.pi * mu * sp.re(sp.expand((Qr + sp.I * Qi) * (Pr + sp.I * Pi))) if mu == nu else 0
    return lhs, value


@_pairs("elongated.cross_energy", title="Pair energy of two elliptic quadrupoles, first order")
def cross_energy(d: Derivation):
    d.use("elongated.far_field")
    d.premise(
        sp.Symbol(r"\Delta E^{(1)}"),
        sp.Symbol(r"-\gamma \oint (h_1 \partial_n h_2 - h_2 \partial_n h_1) ds"),
        rule="to first order in the interaction, the energy of particle 1 (isolated field h_1) in the "
        "harmonic field h_2 of its neighbour, with the far interface pinned (the closure of "
        "curvature_energy): the reciprocity integral on any contour around particle 1 alone",
    )
    for mu, nu in ((2, 2), (2, 4), (4, 4)):
        lhs, value = _reciprocity(mu, nu)
        d.step(
            lhs,
            value,
            rule=f"on a circle about particle 1, mode z^-{mu} against z^{nu}: 2 pi m Re(Q P) if they match, else 0",
            by=Check.INTEGRAL,
        )
    # particle 2's multipoles expanded about particle 1 (binomial series)
    zeta = sp.Symbol("z")
    own = _complex_field(3, H1, alpha1)
    other = _complex_field(3, H2, alpha2)
    expanded = sum(
        shifted_multipole(qj, 2 * j, z=zeta, centre=r12, terms=7) for j, qj in enumerate(other, start=1)
    )
    eps = sp.Symbol("epsilon", positive=True)
    d.step(
        sum(qj / (eps * zeta - r12) ** (2 * j) for j, qj in enumerate(other, start=1)),
        expanded.subs(zeta, eps * zeta),
        rule="about particle 1, 1/(z - r_12)^{2j} = r_12^{-2j} sum_n binomial(2j + n - 1, n) (z / r_12)^n",
        by=Check.SERIES,
        order=(eps, 7),
    )
    P = sp.Poly(sp.expand(expanded), zeta)
    energy = sp.S.Zero
    for k, Qk in enumerate(own, start=1):
        Pk = P.coeff_monomial(zeta ** (2 * k))
        energy += -2 * sp.pi * GAMMA * (2 * k) * sp.re(sp.expand_complex(Qk * Pk))
    energy = sum(
        (
            term
            for term in sp.Add.make_args(sp.expand(energy))
            if -term.as_independent(r12)[1].as_base_exp()[1] <= _ORDER
        ),
        sp.S.Zero,
    )
    closed = _cross_closed()
    energy = d.step(
        energy,
        closed,
        rule="sum -2 pi gamma m Re(Q_m P_m) over the matching modes, to O(r_12^-8): "
        "-2 pi gamma (2k + 2j - 1)!/((2k - 1)!(2j - 1)!) q_k q_j cos(2k alpha_1 + 2j alpha_2) / r_12^{2(k+j)}",
    )
    circle = d.use("reflections.pair_energy").rhs
    a_circle = A
    hq = [s for s in sorted(circle.free_symbols, key=str) if s.name.startswith("h_qp")]
    d.step(
        closed.subs(b, A),
        circle.subs({hq[0]: H1, hq[1]: H2, a_circle: A}),
        rule="a circle: the method of reflections' -12 pi gamma a^4 h_1 h_2 cos 2(alpha_1 + alpha_2)/r_12^4 "
        "(reflections.pair_energy), with no r_12^-6 or r_12^-8 cross terms",
    )
    return d.result(
        sp.Symbol(r"\Delta E^{(1)}"),
        energy,
        symbols=_described(energy),
        conditions=(SMALL, FAR, "both particles free to shift and tilt", "terms to O(r_12^-8)"),
        verdict=Verdict.NOT_PRINTED,
    )


def _bilinear(k: int, j: int) -> sp.Expr:
    return (
        -2
        * sp.pi
        * GAMMA
        * sp.factorial(2 * k + 2 * j - 1)
        / (sp.factorial(2 * k - 1) * sp.factorial(2 * j - 1))
        * far_coefficient(k).subs(H, H1)
        * far_coefficient(j).subs(H, H2)
        * sp.cos(2 * k * alpha1 + 2 * j * alpha2)
        / r12 ** (2 * (k + j))
    )


def _cross_closed(order: int = _ORDER) -> sp.Expr:
    return sum(
        (_bilinear(k, j) for k in range(1, order) for j in range(1, order) if 2 * (k + j) <= order), sp.S.Zero
    )


@_pairs("elongated.pinning_cost", title="Cost of pinning an elliptic contact line in a saddle")
def pinning_cost(d: Derivation):
    P = Pr + sp.I * Pi
    z = x + sp.I * y
    saddle = sp.re(sp.expand_complex(P * z**2))
    d.premise(
        sp.Symbol(r"\Delta E_{pin}"),
        sp.Symbol(
            r"\frac{\gamma}{2}\int_B |\nabla h_s|^2 dA + \frac{\gamma}{2}\int_\Omega |\nabla \eta|^2 dA"
        ),
        rule="a free contact line of zero own height in the saddle h_s = Re[P z^2], the far interface "
        "pinned to h_s: with eta = -h_s + const on the contact line, Green's identity turns the cross "
        "term gamma int grad h_s . grad eta into gamma int_B |grad h_s|^2, which half cancels the "
        "hole's -(gamma/2) int_B |grad h_s|^2",
    )
    d.step(
        sp.diff(saddle, x) ** 2 + sp.diff(saddle, y) ** 2,
        4 * (Pr**2 + Pi**2) * (x**2 + y**2),
        rule="|grad Re[P z^2]|^2 = |2 P z|^2",
    )
    rho_, th = sp.symbols("rho theta", positive=True)
    inside = d.step(
        sp.Integral(
            4
            * (Pr**2 + Pi**2)
            * (A**2 * rho_**2 * sp.cos(th) ** 2 + b**2 * rho_**2 * sp.sin(th) ** 2)
            * A
            * b
            * rho_,
            (th, 0, 2 * sp.pi),
            (rho_, 0, 1),
        ),
        sp.pi * (Pr**2 + Pi**2) * A * b * (A**2 + b**2),
        rule="over the ellipse, x = a rho cos theta, y = b rho sin theta",
        by=Check.INTEGRAL,
    )
    X = sp.Symbol("X", positive=True)  # e^{xi_0}
    rot = sp.exp(sp.I * eta)
    on_line = sp.re(sp.expand_complex(P * (c * (X * rot + 1 / (X * rot)) / 2) ** 2))
    D = P + sp.conjugate(P) * X**4
    d.step(
        on_line,
        c**2 * Pr / 2 + c**2 / 4 * sp.re(sp.expand_complex(D / (X * rot) ** 2)),
        rule="on the contact line, X = e^{xi_0}, z = c (X e^{i eta} + 1/(X e^{i eta}))/2, so "
        "z^2 = (c^2/2)(1 + cosh 2w) and e^{2w} = X^4 e^{-2 conj(w)}: a constant (absorbed by the "
        "particle's heave) and the decaying mode Re[(P + conj(P) X^4) e^{-2w}]",
    )
    reflected = (
        -(c**2) / 4 * sp.re(sp.expand_complex(D.subs(X, sp.exp(xi0)) * sp.exp(-2 * (xi + sp.I * eta))))
    )
    outside = d.step(
        sp.Integral(
            sp.expand(sp.diff(reflected, xi) ** 2 + sp.diff(reflected, eta) ** 2),
            (eta, 0, 2 * sp.pi),
            (xi, xi0, sp.oo),
        ),
        2
        * sp.pi
        * c**4
        / 16
        * ((Pr + Pr * sp.exp(4 * xi0)) ** 2 + (Pi - Pi * sp.exp(4 * xi0)) ** 2)
        * sp.exp(-4 * xi0),
        rule="eta = -(c^2/4) Re[(P + conj(P) e^{4 xi_0}) e^{-2w}] has int |grad eta|^2 = 2 pi |D|^2 e^{-4 xi_0} c^4/16",
        by=Check.INTEGRAL,
    )
    semi = d.step(
        (c**4 / 16 * ((Pr + Pr * sp.exp(4 * xi0)) ** 2 + (Pi - Pi * sp.exp(4 * xi0)) ** 2) * sp.exp(-4 * xi0))
        .subs(sp.exp(4 * xi0), ((A + b) / c) ** 4)
        .subs(c, sp.sqrt(A**2 - b**2)),
        (((A - b) ** 2 + (A + b) ** 2) ** 2 * Pr**2 + ((A + b) ** 2 - (A - b) ** 2) ** 2 * Pi**2) / 16,
        rule="e^{xi_0} = (a + b)/c: (1/16)|(a - b)^2 P + (a + b)^2 conj(P)|^2",
    )
    cost = sp.factor_terms(GAMMA / 2 * inside + GAMMA / 2 * 2 * sp.pi * semi)
    cost = d.step(
        GAMMA / 2 * inside
        + GAMMA / 2 * outside.subs(sp.exp(4 * xi0), ((A + b) / c) ** 4).subs(c, sp.sqrt(A**2 - b**2)),
        cost,
        rule="the two parts",
    )
    dc = sp.Symbol(r"\Delta c_0", positive=True)
    d.step(
        cost.subs({b: A, Pr: dc / 4, Pi: 0}),
        GAMMA * sp.pi * dc**2 * A**4 / 8,
        rule="a circle in a saddle of deviatoric curvature Delta c_0 = 4|P|: the pinning cost "
        "gamma pi Delta c_0^2 a^4 / 8 of curvature_energy.aligned",
    )
    return d.result(
        sp.Symbol(r"\Delta E_{pin}"),
        cost,
        symbols=(
            *_described(cost),
            Symbol(
                Pr,
                "real part of the saddle's amplitude P in the particle's frame (major axis along x)",
                "1/m",
            ),
            Symbol(Pi, "imaginary part of the saddle's amplitude P", "1/m"),
        ),
        conditions=(SMALL, "far interface pinned to the saddle", "particle free to shift and tilt"),
        verdict=Verdict.NOT_PRINTED,
    )


def _pinning_in_neighbour(d: Derivation, cost: sp.Expr, own_angle, other_h, other_angle) -> sp.Expr:
    """The cost of pinning one particle in the z^2 term of its neighbour's quadrupole."""
    saddle = 3 * far_coefficient(1).subs(H, other_h) * sp.exp(2 * sp.I * (other_angle + own_angle)) / r12**4
    return cost.subs(
        {Pr: sp.re(sp.expand_complex(saddle)), Pi: sp.im(sp.expand_complex(saddle))}, simultaneous=True
    )


def _pair_closed() -> sp.Expr:
    second = (
        9
        * sp.pi
        * GAMMA
        / r12**8
        * (
            (A**4 + 6 * A**2 * b**2 + b**4) / 8
            + A * b * (A**2 + b**2) / 2
            + (A**2 - b**2) ** 2 / 8 * sp.cos(4 * (alpha1 + alpha2))
        )
        * (far_coefficient(1).subs(H, H1) ** 2 + far_coefficient(1).subs(H, H2) ** 2)
    )
    return _cross_closed() + second


@_pairs("elongated.pair_energy", title="Pair energy of two free elliptic quadrupoles")
def pair_energy(d: Derivation):
    cross = d.use("elongated.cross_energy").rhs
    cost = d.use("elongated.pinning_cost").rhs
    d.premise(
        sp.Symbol(r"\Delta E"),
        sp.Symbol(r"\Delta E^{(1)} + \Delta E_{pin,1} + \Delta E_{pin,2} + O(r_{12}^{-10})"),
        rule="second order in the interaction: each particle pins its neighbour's saddle (the z^2 term "
        "3 q_1 e^{2i alpha} / r_12^4 about it), O(r_12^-8); its z^3 term and the third reflection "
        "enter at O(r_12^-10) and O(r_12^-12)",
    )
    pins = _pinning_in_neighbour(d, cost, alpha1, H2, alpha2) + _pinning_in_neighbour(
        d, cost, alpha2, H1, alpha1
    )
    second = _pair_closed() - _cross_closed()
    beta = sp.Symbol("beta", real=True)
    d.step(
        pins.subs(alpha2, beta - alpha1),
        second.subs(alpha2, beta - alpha1),
        rule="collect the pinning terms: they depend on beta = alpha_1 + alpha_2 alone, through cos 4 beta",
    )
    energy = d.step(
        cross + pins, cross + second, rule="the first-order energy and the two pinning terms, collected"
    )
    e = sp.Symbol("e", positive=True)
    d.step(
        sp.expand((energy.subs(b, A) - _cross_closed().subs(b, A)) / (sp.pi * GAMMA)).subs(r12, A / e),
        18 * (H1**2 + H2**2) * e**8,
        rule="a circle: the exact free pair's 18 pi gamma (h_1^2 + h_2^2) (a/r_12)^8 (bipolar.far_field_self)",
    )
    return d.result(
        sp.Symbol(r"\Delta E"),
        energy,
        symbols=_described(energy),
        conditions=(SMALL, FAR, "both particles free to shift and tilt", "same shape, terms to O(r_12^-8)"),
        verdict=Verdict.NOT_PRINTED,
    )


@_pairs("elongated.torque", title="Torque on particle 1 of an elliptic-quadrupole pair")
def torque(d: Derivation):
    energy = d.use("elongated.pair_energy").rhs
    value = d.step(-sp.Derivative(energy, alpha1), -sp.diff(energy, alpha1), rule="tau_1 = -dE/dalpha_1")
    leading = (
        -24
        * sp.pi
        * GAMMA
        * far_coefficient(1).subs(H, H1)
        * far_coefficient(1).subs(H, H2)
        * sp.sin(2 * (alpha1 + alpha2))
        / r12**4
    )
    t12 = sp.Symbol("t", positive=True)
    d.step(
        value.subs(r12, 1 / t12),
        leading.subs(r12, 1 / t12),
        rule="its leading term: -24 pi gamma q_1^2 ... sin 2(alpha_1 + alpha_2)/r_12^4",
        by=Check.SERIES,
        order=(t12, 6),
    )
    return d.result(
        sp.Symbol(r"\tau_1"),
        value,
        symbols=_described(value),
        conditions=(SMALL, FAR, "torque about the vertical axis, counter-clockwise positive, = -dE/dalpha_1"),
        verdict=Verdict.NOT_PRINTED,
    )


@_pairs("elongated.mirror_torque", title="The torque on a mirror-symmetric pair")
def mirror_torque(d: Derivation):
    value = d.use("elongated.torque").rhs
    alpha = sp.Symbol("alpha", real=True)
    mirror = {alpha1: alpha, alpha2: -alpha}
    t12 = sp.Symbol("t", positive=True)
    lead = (
        -sp.Rational(5, 2)
        * sp.pi
        * GAMMA
        * H1
        * H2
        * (A + b) ** 4
        * (A**2 - b**2)
        * sp.sin(2 * alpha)
        / r12**6
    )
    d.step(
        value.subs(mirror).subs(r12, 1 / t12),
        lead.subs(r12, 1 / t12),
        rule="mirror symmetry alpha_2 = -alpha_1: sin 2(alpha_1 + alpha_2) = 0, the r_12^-4 torque vanishes and "
        "the r_12^-6 one, from the cos 4phi modes, turns the tips towards each other",
        by=Check.SERIES,
        order=(t12, 8),
    )
    lead = d.step(sp.Subs(lead.subs(r12, 1 / t12), t12, 1 / r12), lead, rule="back to t = 1 / r_12")
    E = d.use("elongated.pair_energy").rhs.subs(mirror)
    d.step(
        sp.series(E.subs(r12, 1 / t12), t12, 0, 7).removeO().subs(t12, 1 / r12),
        -12 * sp.pi * GAMMA * far_coefficient(1).subs(H, H1) * far_coefficient(1).subs(H, H2) / r12**4
        - sp.Rational(5, 2)
        * sp.pi
        * GAMMA
        * H1
        * H2
        * (A + b) ** 4
        * (A**2 - b**2)
        * sp.cos(2 * alpha)
        / r12**6,
        rule="the energy along the mirror-symmetric path: lowest at alpha = 0 (tip to tip) for H_1 H_2 > 0",
    )
    return d.result(
        sp.Symbol(r"\tau_1|_{\alpha_2 = -\alpha_1}"),
        lead,
        symbols=_described(
            lead, Symbol(alpha, "angle of particle 1's major axis; particle 2 at -alpha", "rad")
        ),
        conditions=(SMALL, FAR, "mirror symmetric, alpha_2 = -alpha_1", "leading order, error O(r_12^-8)"),
        verdict=Verdict.NOT_PRINTED,
    )


@_pairs("elongated.torque_scaling", title="How the alignment torque scales with separation")
def torque_scaling(d: Derivation):
    value = d.use("elongated.torque").rhs
    d.use("elongated.mirror_torque")
    t12 = sp.Symbol("t", positive=True)
    leading = sp.series(value.subs(r12, 1 / t12), t12, 0, 5).removeO()
    exponent = d.step(
        sp.degree(sp.Poly(sp.expand(leading), t12)) * -1,
        -4,
        rule="for orientations with sin 2(alpha_1 + alpha_2) != 0 the torque falls as r_12^-4 "
        "(elongated.torque); r_12^-6 only on the mirror-symmetric path (elongated.mirror_torque)",
    )
    return d.result(
        sp.Symbol(r"\mathrm{d}\ln|\tau_1| / \mathrm{d}\ln r_{12}"),
        exponent,
        symbols=(),
        conditions=(FAR, "sin 2(alpha_1 + alpha_2) != 0"),
        printed=sp.Integer(-6),
        printed_tex=r"$r_{12}^{-6}$",
        printed_case={},
        verdict=Verdict.SUBTLE,
        reason="The r_12^-6 torque is the leading torque only for mirror-symmetric pairs (alpha_2 = -alpha_1), "
        "where it is -(5 pi / 2) gamma H_1 H_2 (a + b)^4 (a^2 - b^2) sin 2 alpha_1 / r_12^6, proportional to "
        "a^2 - b^2 and zero for circles; it turns the tips together (alpha -> 0). Off that path the "
        "orientation-dependent part of the quadrupole energy gives -24 pi gamma a_eff^4 H_1 H_2 sin 2(alpha_1 + "
        "alpha_2) / r_12^4, a_eff = (a + b)/2, which restores the mirror symmetry and dominates; both are far-field "
        "(a/r_12 << 1) terms, not a near-field torque.",
    )


@_pairs("elongated.approach", title="Approach of an aligned pair of elongated particles, corrected")
def approach(d: Derivation):
    d.use("experiments.pair_approach")
    energy = d.use("elongated.pair_energy").rhs
    k = sp.Symbol("k", positive=True)
    R0 = (6 * k * tau) ** sp.Rational(1, 6)
    eps = sp.Symbol("epsilon", positive=True)
    d.premise(
        sp.Symbol(r"\mathrm{d}r_{12}/\mathrm{d}t"),
        -k * (1 / r12**5 + lam / r12**7),
        rule="equal drags zeta_t on each particle, orientations fixed: dr_12/dt = -(2/zeta_t) dE/dr_12 with "
        "E = -K_4/r_12^4 - K_6/r_12^6: k = 8 K_4/zeta_t, lambda = 3 K_6/(2 K_4)",
    )
    trial = R0 + eps * lam / (4 * R0)
    d.step(
        -sp.diff(trial, tau) + k * (1 / trial**5 + eps * lam / trial**7),
        0,
        rule="r_12 = R_0 + lambda/(4 R_0), R_0 = (6 k (t_c - t))^{1/6}, solves it to first order in lambda "
        "(d/dt = -d/dtau)",
        by=Check.SERIES,
        order=(eps, 2),
    )
    aligned = energy.subs({alpha1: 0, alpha2: 0})
    t12 = sp.Symbol("t", positive=True)
    series = sp.Poly(sp.series(aligned.subs(r12, 1 / t12), t12, 0, 7).removeO(), t12)
    k4, k6 = -series.coeff_monomial(t12**4), -series.coeff_monomial(t12**6)
    value_lam = d.step(
        sp.Rational(3, 2) * k6 / k4,
        5 * (A**2 - b**2),
        rule="tip to tip (alpha_1 = alpha_2 = 0): K_4 = 12 pi gamma q_1^2 H_1 H_2/H^2, K_6 = 40 pi gamma q_1 q_2 ...: "
        "lambda = 5 (a^2 - b^2) = 5 c^2",
    )
    value = d.step(
        sp.Subs(trial, (eps, lam), (1, value_lam)),
        (6 * k * tau) ** sp.Rational(1, 6) + value_lam / (4 * (6 * k * tau) ** sp.Rational(1, 6)),
        rule="to first order in lambda, with lambda = 5 c^2 for the aligned pair",
    )
    return d.result(
        r12,
        value,
        symbols=(
            *_described(value),
            Symbol(k, "8 K_4 / zeta_t: 96 pi gamma q_1(H_1) q_1(H_2) / zeta_t, q_1 = H (a + b)^2/4", "m^6/s"),
            Symbol(tau, "time to contact t_c - t, t_c where the far-field law reaches r_12 = 0", "s"),
        ),
        conditions=(
            FAR,
            "creeping flow, drag zeta_t on each particle, no hydrodynamic interaction",
            "tip to tip",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


# -- numeric functions ------------------------------------------------------------------------

_SHAPE_ARGS = (("a", A), ("b", b))
_PAIR_ARGS = (
    ("r12", r12),
    ("a", A),
    ("b", b),
    ("H1", H1),
    ("H2", H2),
    ("alpha1", alpha1),
    ("alpha2", alpha2),
    ("gamma", GAMMA),
)
NUMERIC = (
    Numeric("far_amplitude", "elongated.far_amplitude", (*_SHAPE_ARGS, ("H", H))),
    Numeric("hexadecapole", "elongated.hexadecapole", (*_SHAPE_ARGS, ("H", H))),
    Numeric("tip_aperture", "elongated.aperture", _SHAPE_ARGS),
    Numeric("tip_fraction", "elongated.tip_fraction", (("q", q),)),
    Numeric("pair_energy", "elongated.pair_energy", _PAIR_ARGS),
    Numeric("torque1", "elongated.torque", _PAIR_ARGS),
)
