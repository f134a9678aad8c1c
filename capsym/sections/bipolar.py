"""Pair interaction on planar interfaces: the exact solution in bipolar coordinates.

Particle 1 is the circle v = -s and particle 2 the circle v = s of bipolar coordinates
(u, v), with cosh s = r_12 / 2a; q = e^{-s} and t = e^{i u}.  The derivations fit the
coordinates to the two contact lines, find the polar angle about each centre as a
function of u on its circle (which the paper leaves out), the Fourier coefficients of the
contact-line data in closed form, the Dirichlet energy of each Fourier mode of the strip
-s < v < s, and from them the far-field series of the interaction of free particles with
exact coefficients.  The numeric solver is ``capsym.bipolar``.
"""

from fractions import Fraction
from functools import cache, partial
from math import comb

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, A, described
from capsym.sections.reflections import _PAIR, alpha1, alpha2, h1, h2, phi1, r12

_bipolar = partial(derivation, section=PAPER["pair"], subsection="Exact solution in bipolar coordinate")

u = sp.Symbol("u", real=True)
v = sp.Symbol("v", real=True)
s = sp.Symbol("s", positive=True)
zeta = sp.Symbol("zeta", positive=True)
q = sp.Symbol("q", positive=True)
t = sp.Symbol("t")
m = sp.Symbol("m", positive=True, integer=True)
f, g = sp.symbols("f_m g_m", real=True)
epsilon = sp.Symbol("varepsilon", positive=True)  # a / r_12

_SYMBOLS = (
    Symbol(u, "bipolar angle coordinate, 0 <= u < 2 pi", "rad"),
    Symbol(v, "bipolar coordinate labelling the circles; -s < v < s outside both particles", "1"),
    Symbol(s, "contact lines at v = -s (particle 1) and v = s (particle 2); cosh s = r_12 / 2a", "1"),
    Symbol(zeta, "half the distance between the foci", "m"),
    Symbol(q, "e^{-s}", "1"),
    Symbol(t, "e^{i u}", "1"),
    Symbol(m, "Fourier mode number in u", "1"),
    Symbol(f, "mode-m Fourier coefficient of the height on particle 1", "m"),
    Symbol(g, "mode-m Fourier coefficient of the height on particle 2", "m"),
    Symbol(epsilon, "a / r_12", "1"),
    *_PAIR[1:],  # phi_1, r_12, the orientations and amplitudes, as the reflections describe them
)
_SMALL = "|grad h| << 1 (small slopes)"


@_bipolar("bipolar.focus", title="Bipolar coordinates fitted to the contact lines", label="x-el")
def focus(d: Derivation):
    w = u + sp.I * v
    z = d.premise(
        sp.Symbol("x") + sp.I * sp.Symbol("y"),
        sp.I * zeta * sp.cot(w / 2),
        rule="bipolar coordinates: the conformal map z = i zeta cot((u + i v)/2)",
    )
    denominator = sp.cosh(v) - sp.cos(u)
    split = d.step(
        z,
        sp.I * zeta * (sp.sin(u) - sp.I * sp.sinh(v)) / denominator,
        rule="cot((u + i v)/2) in real and imaginary parts",
    )
    d.step(sp.re(split), zeta * sp.sinh(v) / denominator, rule="its real part is eq. x-el")
    d.step(sp.im(split), zeta * sp.sin(u) / denominator, rule="its imaginary part is eq. y-el")
    v0 = sp.Symbol("v_0", positive=True)
    x, y = zeta * sp.sinh(v0) / (sp.cosh(v0) - sp.cos(u)), zeta * sp.sin(u) / (sp.cosh(v0) - sp.cos(u))
    d.step(
        (x - zeta * sp.cosh(v0) / sp.sinh(v0)) ** 2 + y**2,
        zeta**2 / sp.sinh(v0) ** 2,
        rule="v = v_0 is the circle of centre zeta coth v_0 and radius zeta / |sinh v_0|",
    )
    radius = d.solve(sp.Eq(zeta / sp.sinh(s), A), zeta, rule="particle 2 is v = s: radius zeta / sinh s = a")
    centre = d.step(
        (zeta * sp.cosh(s) / sp.sinh(s)).subs(zeta, radius),
        A * sp.cosh(s),
        rule="and its centre is at a cosh s",
    )
    cosh_s = d.solve(
        sp.Eq(centre, r12 / 2), sp.cosh(s), rule="the centre a cosh s is at r_12 / 2", solution=r12 / (2 * A)
    )
    focal = d.step(
        A**2 * (cosh_s**2 - 1),
        (r12**2 - 4 * A**2) / 4,
        rule="zeta^2 = a^2 sinh^2 s = a^2 (cosh^2 s - 1)",
    )
    b = r12 - 2 * A
    d.step(
        (b**2 + 4 * A * (b + A)) / (2 * (b + 2 * A)),
        r12 / 2,
        rule="the printed distance of each centre from the origin, L_1 = L_2, with b = r_12 - 2a, is r_12 / 2",
    )
    return d.result(
        zeta**2,
        focal,
        symbols=described(*_SYMBOLS, among=focal),
        conditions=("r_12 > 2a",),
        printed=(r12**2 - 4 * A**2) / 4,
        printed_tex=r"{\zeta ^2} = \frac{1}{4}\left( {r_{12}^2 - 4{a^2}} \right).",
        verdict=Verdict.AGREES,
    )


@_bipolar("bipolar.laplacian", title="The Laplacian in bipolar coordinates")
def laplacian(d: Derivation):
    w = sp.Symbol("w")
    d.step(sp.diff(sp.I * zeta * sp.cot(w / 2), w), -sp.I * zeta / (2 * sp.sin(w / 2) ** 2), rule="dz/dw")
    half = (u + sp.I * v) / 2
    modulus = d.step(
        sp.expand_complex(sp.sin(half) * sp.sin(half.conjugate())),
        (sp.cosh(v) - sp.cos(u)) / 2,
        rule="|sin((u + i v)/2)|^2 = (cosh v - cos u)/2",
    )
    scale = d.step(
        (zeta / 2) ** 2 / modulus**2,
        zeta**2 / (sp.cosh(v) - sp.cos(u)) ** 2,
        rule="the map is conformal: the scale factor is |dz/dw|^2 = zeta^2 / (4 |sin(w/2)|^4)",
    )
    factor = d.step(
        1 / scale,
        (sp.cosh(v) - sp.cos(u)) ** 2 / zeta**2,
        rule="so the Laplacian is this factor "
        "times d^2/du^2 + d^2/dv^2, and harmonic functions of (u, v) stay harmonic",
    )
    lhs = sp.Symbol(r"\nabla^2 / (\partial_u^2 + \partial_v^2)")
    return d.result(
        lhs,
        factor,
        symbols=described(*_SYMBOLS, among=factor),
        printed=(sp.cosh(v) - sp.cos(u)) ** 2 / zeta**2,
        printed_tex=r"{\nabla ^2} = \frac{{{{\left( {\cosh v - \cos u} \right)}^2}}}{{{\zeta ^2}}}\left( "
        r"{\frac{{{\partial ^2}}}{{\partial {v^2}}} + \frac{{{\partial ^2}}}{{\partial {u^2}}}} \right),",
        verdict=Verdict.AGREES,
    )


@_bipolar("bipolar.contact_lines", title="The polar angle about each centre on its contact line")
def contact_lines(d: Derivation):
    # on v = +-s, e^{i w} = t e^{-+s}; z = i zeta cot(w/2) = zeta (1 + e^{iw}) / (1 - e^{iw})
    on2 = zeta * (1 + q * t) / (1 - q * t)
    on1 = zeta * (1 + t / q) / (1 - t / q)
    d.step(
        sp.I * zeta * sp.cot((u + sp.I * s) / 2),
        on2.subs({t: sp.exp(sp.I * u), q: sp.exp(-s)}),
        rule="on v = s, z = zeta (1 + q t) / (1 - q t)",
    )
    sizes = {zeta: A * (1 / q - q) / 2}
    centre = A * (1 / q + q) / 2  # r_12 / 2 = a cosh s
    second = d.step(
        ((on2 - centre) / A).subs(sizes), (t - q) / (1 - q * t), rule="about centre 2 (x = r_12 / 2)"
    )
    d.step(
        ((on1 + centre) / A).subs(sizes),
        (1 - q * t) / (q - t),
        rule="about centre 1 (x = -r_12 / 2), on v = -s",
    )
    d.step(
        -((1 / t - q) / (1 - q / t)),
        (1 - q * t) / (q - t),
        rule="on |t| = 1 the two are mirror images: e^{i phi_1}(u) = -conj(e^{i phi_2}(u)), phi_1 = pi - phi_2",
    )
    lhs = sp.Symbol(r"e^{i \phi_2}")
    return d.result(
        lhs,
        second,
        symbols=described(*_SYMBOLS, among=second),
        conditions=("on the contact line v = s; particle 1: e^{i phi_1} = (1 - q t) / (q - t) on v = -s",),
        verdict=Verdict.NOT_PRINTED,
    )


def b_coefficient(mode):
    """Coefficient of t^m in e^{2 i phi_2} on v = s (m >= 1)."""
    return q ** (mode - 2) * (1 - q**2) * ((mode - 1) - (mode + 1) * q**2)


def c_coefficient(mode):
    """Coefficient of t^m in e^{i phi_2} on v = s (m >= 1)."""
    return (1 - q**2) * q ** (mode - 1)


_ORDER = 10  # modes checked term by term in the Fourier series


def _geometric_sum(term: sp.Expr) -> sp.Expr:
    """sum_{m>=1} of term = polynomial in m times powers of q^m, by sum m^k x^m = Li_{-k}(x)."""
    x = sp.Symbol("x", positive=True)
    closed = {
        0: x / (1 - x),
        1: x / (1 - x) ** 2,
        2: x * (1 + x) / (1 - x) ** 3,
        3: x * (1 + 4 * x + x**2) / (1 - x) ** 4,
    }
    total = 0
    for part in sp.Add.make_args(sp.expand(sp.powsimp(sp.expand(term)))):
        k = sp.degree(part.as_independent(q)[0], m) if part.has(m) else 0
        rest = sp.expand_power_exp(part / m**k)
        power = sp.powsimp(rest).as_coeff_exponent(q)  # rest = c q^(a m + b)
        linear = sp.Poly(power[1], m)
        a, b = (linear.coeff_monomial(m), linear.coeff_monomial(1))
        total += power[0] * q**b * closed[k].subs(x, q**a)
    return total


@_bipolar("bipolar.fourier", title="Fourier coefficients of the contact-line data in u")
def fourier(d: Derivation):
    blaschke = d.use("bipolar.contact_lines").rhs
    d.step(
        blaschke**2,
        q**2 + sum(b_coefficient(k) * t**k for k in range(1, _ORDER)),
        rule="e^{2 i phi_2} is analytic in |t| < 1/q: its Fourier series in u has t^m, m >= 0, only",
        by=Check.SERIES,
        order=(t, _ORDER),
    )
    d.step(
        blaschke,
        -q + sum(c_coefficient(k) * t**k for k in range(1, _ORDER)),
        rule="and e^{i phi_2}",
        by=Check.SERIES,
        order=(t, _ORDER),
    )
    # every m: the coefficients obey the recurrence the rational form gives, which with the first
    # coefficients (checked above to t^9) fixes them all
    for relation, coefficient, recurrence, what in (
        ("(1 - q t) e^{i phi_2} = t - q", c_coefficient, q * c_coefficient(m - 1), "C_m - q C_{m-1}, m >= 2"),
        (
            "(1 - q t)^2 e^{2 i phi_2} = (t - q)^2",
            b_coefficient,
            2 * q * b_coefficient(m - 1) - q**2 * b_coefficient(m - 2),
            "B_m - 2 q B_{m-1} + q^2 B_{m-2}, m >= 3",
        ),
    ):
        d.step(
            coefficient(m),
            recurrence,
            rule=f"{relation} (bipolar.contact_lines): the coefficient of t^m on the left, {what}, is zero, "
            "as on the right; the closed form obeys this recurrence, so with the first coefficients (above) it "
            "is every coefficient",
        )
    for name, coefficient, value in (("B", b_coefficient, 2), ("C", c_coefficient, 1)):
        d.step(
            _geometric_sum(m * coefficient(m) ** 2),
            value,
            rule=f"sum_m m {name}_m^2 = {value} for every q < 1 (sums of m^k q^(2m) in closed form): the Dirichlet "
            "energy pi m / 2 per unit coefficient (bipolar.mode_energy) of the data alone is that of the "
            "isolated particle, as conformal invariance requires",
        )
    bm = b_coefficient(m)
    return d.result(
        sp.Symbol("B_m"),
        bm,
        symbols=described(*_SYMBOLS, among=bm),
        conditions=(
            "e^{2 i phi_2} = q^2 + sum_m B_m t^m and e^{i phi_2} = -q + sum_m C_m t^m, C_m = (1 - q^2) q^{m-1}; "
            "on particle 1, e^{i n phi_1} = (-1)^n times the same series in 1/t",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_bipolar("bipolar.mode_energy", title="Dirichlet energy of one Fourier mode between the contact lines")
def mode_energy(d: Derivation):
    profile = (g * sp.sinh(m * (s + v)) + f * sp.sinh(m * (s - v))) / sp.sinh(2 * m * s)
    d.step(sp.Derivative(profile, (v, 2)) - m**2 * profile, 0, rule="X(v) cos(m u) is harmonic: X'' = m^2 X")
    d.step(profile.subs(v, -s), f, rule="X(-s) = f_m on particle 1")
    d.step(profile.subs(v, s), g, rule="X(s) = g_m on particle 2")
    x_v = sp.diff(profile, v)
    d.step(
        sp.diff(profile * x_v, v),
        x_v**2 + m**2 * profile**2,
        rule="(X X')' = X'^2 + X X'' = X'^2 + m^2 X^2",
    )
    half = sp.pi / 2  # (1/2) times the integral of cos^2(m u) over a period
    energy = half * (profile * x_v).subs(v, s) - half * (profile * x_v).subs(v, -s)
    d.premise(
        sp.Symbol("D_m"),
        energy,
        rule="(1/2) int |grad h|^2 dA = (1/2) int int (h_u^2 + h_v^2) du dv is conformally invariant; "
        "the u integral gives pi, the v integral of the line above gives [X X'] between the contact lines",
    )
    closed = d.step(
        energy,
        sp.pi
        * m
        / 2
        * ((f**2 + g**2) * sp.cosh(2 * m * s) / sp.sinh(2 * m * s) - 2 * f * g / sp.sinh(2 * m * s)),
        rule="in terms of coth and csch",
    )
    far = sp.Symbol("S", positive=True)
    isolated = sp.Limit(closed.subs({f: 0, s: far}).rewrite(sp.exp), far, sp.oo)
    d.step(isolated, sp.pi * m * g**2 / 2, rule="alone (particle 1 far away, s -> oo): pi m g_m^2 / 2")
    return d.result(
        sp.Symbol("D_m"),
        closed,
        symbols=described(*_SYMBOLS, among=closed),
        conditions=(
            _SMALL,
            "each of cos(m u) and sin(m u); mode 0: A_0 v + B_0 has pi (g_0 - f_0)^2 / (2 s)",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_bipolar("bipolar.isolated_energy", title="Dirichlet energy of an isolated pinned quadrupole")
def isolated_energy(d: Derivation):
    from capsym.sections._common import PHI, R

    h = h1 * A**2 / R**2 * sp.cos(2 * PHI)
    gradient = sp.diff(h, R) ** 2 + sp.diff(h, PHI) ** 2 / R**2
    value = d.step(
        sp.Integral(gradient * R, (R, A, sp.oo), (PHI, 0, 2 * sp.pi)),
        2 * sp.pi * h1**2,
        rule="integrate |grad h_j|^2 over the plane outside the contact line",
        by=Check.INTEGRAL,
    )
    lhs = sp.Symbol(r"\int_I (\nabla h_j)^2 \, dA")
    return d.result(
        lhs,
        value,
        symbols=described(*_SYMBOLS, among=value),
        conditions=(_SMALL,),
        printed=sp.pi * h1**2,
        printed_tex=r"{(\nabla {h_j})^2{\rm{d}}A}  = \pi h_{{qp_j}}^2,~~(j = 1,2).",
        verdict=Verdict.TYPO,
        differs_by=sp.pi * h1**2,
        reason="The integral is 2 pi h_qp_j^2; half of it, pi h_qp_j^2, is the Dirichlet energy, which is what "
        "the final energy subtracts (gamma [... - pi (h_1^2 + h_2^2)]), so that formula is right.",
    )


@_bipolar("bipolar.boundary_data", title="Contact-line data of a free particle 1", label="pinned_c1")
def boundary_data(d: Derivation):
    from capsym.sections import reflections

    far = d.use("reflections.far_field").rhs
    tilt = sp.expand(far).coeff(reflections.r1, 1) * reflections.r1
    slope = d.step(
        tilt.subs(reflections.r1, A),
        2 * h2 * A**3 / r12**3 * sp.cos(phi1 + 2 * alpha2),
        rule="the neighbour's tilt term (reflections.far_field) on the contact line r_1 = a",
    )
    data = d.step(
        h1 * sp.cos(2 * (phi1 - alpha1)) + sp.Subs(tilt, reflections.r1, A),
        h1 * sp.cos(2 * (phi1 - alpha1)) + slope,
        rule="its own quadrupole plus the neighbour's tilt on r_1 = a",
    )
    printed = h1 * sp.cos(2 * (phi1 - alpha1)) - 2 * h2 * A**3 / r12**3 * (
        sp.cos(2 * alpha2) - sp.sin(2 * alpha2)
    ) * sp.cos(phi1)
    return d.result(
        sp.Symbol("h(v = -s)"),
        data,
        symbols=described(*_SYMBOLS, among=data),
        conditions=("to first reflection; the mean height c_1 is fixed by force balance and drops out",),
        printed=printed,
        printed_tex=r"h(v =  - {s_1}) = {h_{q{p_1}}}\cos 2\left( {{\phi _1} - {\alpha _1}} \right) - "
        r"\frac{{2{h_{q{p_2}}}{a^3}}}{{r_{12}^3}}\left( {\cos 2{\alpha _2} - \sin 2{\alpha _2}} \right)\cos {\phi _1}",
        verdict=Verdict.TYPO,
        differs_by=data - printed,
        reason="A free particle's contact line follows the neighbour's slope, so the dipole enters with a plus "
        "sign (subtracting it doubles the tilt disturbance instead of removing it), and it is "
        "cos(phi_1 + 2 alpha_2) = cos 2alpha_2 cos phi_1 - sin 2alpha_2 sin phi_1, not "
        "(cos 2alpha_2 - sin 2alpha_2) cos phi_1 (the typo of eq. expansion).  The exact free-body solution "
        "(capsym.pair.solve) gives these tilts; method='paper' keeps the printed data.  Eq. pinned_c2 has the "
        "same two errors.",
    )


@_bipolar("bipolar.mean_heights", title="Mean heights of the printed contact-line data in u")
def mean_heights(d: Derivation):
    f0, g0 = sp.symbols("f_0 g_0", real=True)
    a0, b0 = sp.symbols("A_0 B_0", real=True)
    solution = a0 * v + b0
    d.step(sp.Derivative(solution, (v, 2)), 0, rule="mode 0 of the strip: A_0 v + B_0 is harmonic")
    slope = d.solve(
        sp.Eq(solution.subs(v, s) - solution.subs(v, -s), g0 - f0),
        a0,
        rule="it takes the mean g_0 at v = s ...",
    )
    d.solve(
        sp.Eq(solution.subs({a0: slope, v: -s}), f0), b0, rule="... and f_0 at v = -s (the printed A_0, B_0)"
    )
    d.step(
        2 * sp.pi * slope,
        sp.pi * (g0 - f0) / s,
        rule="its flux 2 pi A_0 is a net vertical force gamma 2 pi A_0 on each particle, of opposite signs",
    )
    # the u-means of cos 2(phi - alpha) and cos phi on each line: the t^0 terms of bipolar.fourier
    mean_quadrupole1, mean_cos_phi1, mean_cos_phi2 = q**2 * sp.cos(2 * alpha1), q, -q
    d.step(
        sp.re(sp.expand_complex(sp.exp(-2 * sp.I * alpha1) * q**2)),
        mean_quadrupole1,
        rule="the u-mean of cos 2(phi_1 - alpha_1) is Re(e^{-2 i alpha_1} q^2); of cos phi_1, q; of cos phi_2, -q",
    )
    dipole = 2 * A**3 / r12**3
    means = sp.symbols(r"\langle{}q\rangle \langle{}c\rangle", real=True)
    derived = d.step(
        sp.Subs(
            h1 * means[0] - dipole * h2 * (sp.cos(2 * alpha2) - sp.sin(2 * alpha2)) * means[1],
            means,
            (mean_quadrupole1, mean_cos_phi1),
        ),
        h1 * mean_quadrupole1 - dipole * h2 * (sp.cos(2 * alpha2) - sp.sin(2 * alpha2)) * mean_cos_phi1,
        rule="the derived data (bipolar.boundary_data) with those u-means of cos 2(phi_1 - alpha_1) and cos phi_1",
    )
    printed = h1 * mean_quadrupole1 + dipole * h1 * (sp.cos(2 * alpha1) - sp.sin(2 * alpha1)) * mean_cos_phi2
    return d.result(
        sp.Symbol("I_0"),
        derived,
        symbols=described(*_SYMBOLS, among=derived),
        conditions=("the u-mean of the printed data of eq. pinned_c1",),
        printed=printed,
        printed_tex=r"&{I_0} = \frac{1}{2\pi}\int_0^{2\pi } {\left[ {{h_{q{p_1}}}\cos 2({\phi _1} - {\alpha _1}) + "
        r"\frac{{2{h_{q{p_1}}}{a^3}}}{{r_{12}^3}}(\cos 2{\alpha _1} - \sin 2{\alpha _1})\cos {\phi _2}} \right] "
        r"{\rm{d}}u},",
        verdict=Verdict.TYPO,
        differs_by=derived - printed,
        reason="The printed I_0 (and J_0) average the dipole term of the other particle's boundary condition: I_0 "
        "must be the mean of eq. pinned_c1, whose dipole is -2 h_qp2 a^3 / r_12^3 (...) cos phi_1.  Evaluated, "
        "I_0 = h_qp1 q^2 cos 2alpha_1 + q (dipole coefficient): nonzero, so unless I_0 = J_0 the printed solution "
        "has A_0 != 0, a net vertical force on each particle, and it tends to B_0 + sum_m (C_m + E_m) / (2 cosh ms), "
        "not to zero, far away: 'the height tends to zero far from the particles' is not imposed by "
        "A_0 v + B_0.  method='paper' solves the problem as printed with these means; method='free' imposes "
        "no net force and h -> 0 through the contact lines' offsets.",
    )


# -- the far-field series, by exact power-series arithmetic ----------------------------------

_SERIES = 26  # highest power of a / r_12 kept


def _poly_mul(a, b, n):
    out = [Fraction(0)] * (n + 1)
    for i, x in enumerate(a[: n + 1]):
        if x:
            for j, y in enumerate(b[: n + 1 - i]):
                out[i + j] += x * y
    return out


def _poly_inv(a, n):
    out = [Fraction(0)] * (n + 1)
    out[0] = 1 / a[0]
    for k in range(1, n + 1):
        out[k] = -sum(a[j] * out[k - j] for j in range(1, k + 1)) / a[0]
    return out


def _monomial(power, n, c=1):
    p = [Fraction(0)] * (n + 1)
    if 0 <= power <= n:
        p[power] = Fraction(c)
    return p


def _lin(*terms):
    """sum of c * p over (c, p) pairs."""
    n = len(terms[0][1])
    return [sum((c * p[i] for c, p in terms), Fraction(0)) for i in range(n)]


@cache
def _q_series(n: int):
    """R(q)/pi and P(q)/pi to q^n with exact rational coefficients (see far_field_self)."""

    def b(mode):
        p = [Fraction(0)] * (n + 1)
        for power, c in ((mode - 2, mode - 1), (mode, -2 * mode), (mode + 2, mode + 1)):
            if 0 <= power <= n:
                p[power] += c
        return p

    def c(mode):
        return _lin((1, _monomial(mode - 1, n)), (-1, _monomial(mode + 1, n)))

    sums = {}
    for name, (x, y) in {"bb": (b, b), "bc": (b, c), "cc": (c, c)}.items():
        same, cross = [Fraction(0)] * (n + 1), [Fraction(0)] * (n + 1)
        for mode in range(1, n + 2):
            xy = _poly_mul(x(mode), y(mode), n)
            # coth(2ms) - 1 = 2 sum_{j>=1} q^{4mj};  csch(2ms) = 2 sum_{j>=0} q^{2m(2j+1)}
            w_same = _lin(*((2 * mode, _monomial(4 * mode * j, n)) for j in range(1, n + 1)))
            w_cross = _lin(*((2 * mode, _monomial(2 * mode * (2 * j + 1), n)) for j in range(n + 1)))
            same = _lin((1, same), (1, _poly_mul(xy, w_same, n)))
            cross = _lin((1, cross), (1, _poly_mul(xy, w_cross, n)))
        sums[name] = same, cross
    (ss_bb, sc_bb), (ss_bc, sc_bc), (ss_cc, sc_cc) = sums["bb"], sums["bc"], sums["cc"]
    diag = _lin((2, _monomial(0, n)), (1, ss_cc))
    det = _poly_inv(_lin((1, _poly_mul(diag, diag, n)), (-1, _poly_mul(sc_cc, sc_cc, n))), n)

    def relief(x, y):  # lin K^{-1} lin / pi^2 for lin = pi (x, y), K = pi [[diag, o], [o, diag]]
        squares = _lin((1, _poly_mul(x, x, n)), (1, _poly_mul(y, y, n)))
        top = _lin((1, _poly_mul(diag, squares, n)), (-2, _poly_mul(sc_cc, _poly_mul(x, y, n), n)))
        return _poly_mul(top, det, n)

    half = Fraction(1, 2)
    self_part = _lin((half, ss_bb), (-half, relief(ss_bc, sc_bc)))
    x = _lin((1, sc_bc), (-1, ss_bc))
    both = _lin((1, ss_bb), (-1, sc_bb), (-half, relief(x, _lin((-1, x)))))
    return tuple(self_part), tuple(_lin((1, both), (-2, self_part)))


def _to_epsilon(series, n):
    """Substitute q = sum_k Catalan(k) eps^{2k+1}, the root of eps (q + 1/q) = 1 below 1."""
    q_of_eps = [Fraction(0)] * (n + 1)
    for k in range((n + 1) // 2):
        q_of_eps[2 * k + 1] = Fraction(comb(2 * k, k), k + 1)
    out, power = [Fraction(0)] * (n + 1), _monomial(0, n)
    for coefficient in series:
        out = _lin((1, out), (coefficient, power))
        power = _poly_mul(power, q_of_eps, n)
    return out


def _polynomial(coefficients, x):
    return sum(sp.Rational(c.numerator, c.denominator) * x**k for k, c in enumerate(coefficients) if c)


def _sympy_residuals(n: int, self_part: sp.Expr, pair_part: sp.Expr):
    """SymPy polynomials that vanish to O(q^n) if R(q)/pi and P(q)/pi are right (a check).

    The finite sums are built from b_coefficient and c_coefficient in SymPy's polynomial
    ring over the rationals (code independent of the power-series helpers above); the tilt
    relief (d (x^2 + y^2) - 2 o x y) / (d^2 - o^2) is cleared of its denominator, so only
    polynomials are multiplied, truncated above q^n.
    """
    ring, x_q = sp.ring("q", sp.QQ)

    def cut(p):
        return ring({k: c for k, c in p.items() if k[0] <= n})

    def poly(expr):
        return cut(ring(sp.expand(expr.subs(q, sp.Symbol("q")))))

    bb, bc, cc = ({"s": ring(0), "c": ring(0)} for _ in range(3))
    for mode in range(1, n // 2 + 2):
        b, c = poly(b_coefficient(mode)), poly(c_coefficient(mode))
        w_same = sum((2 * mode * x_q ** (4 * mode * j) for j in range(1, n // (4 * mode) + 2)), ring(0))
        w_cross = sum(
            (2 * mode * x_q ** (2 * mode * (2 * j + 1)) for j in range(n // (4 * mode) + 2)), ring(0)
        )
        for sums, product in ((bb, cut(b * b)), (bc, cut(b * c)), (cc, cut(c * c))):
            sums["s"] = cut(sums["s"] + product * w_same)
            sums["c"] = cut(sums["c"] + product * w_cross)
    diag, off = 2 + cc["s"], cc["c"]
    den = cut(diag * diag - off * off)

    def top(x, y):
        return cut(diag * cut(x * x + y * y) - 2 * off * cut(x * y))

    r_part, p_part = poly(self_part), poly(pair_part)
    x = bc["c"] - bc["s"]
    # the last products are left untruncated: the step's series check discards their tails
    residuals = (
        2 * den * r_part - bb["s"] * den + top(bc["s"], bc["c"]),
        2 * den * (p_part + 2 * r_part - bb["s"] + bb["c"]) + top(x, -x),
    )
    return tuple(r.as_expr().subs(sp.Symbol("q"), q) for r in residuals)


_CHECKED = _SERIES  # the SymPy cross-check runs to the order the numeric code uses


def _far_field(d: Derivation, which: int) -> tuple[sp.Expr, sp.Expr]:
    """The series in a / r_12 and pi gamma times it, a side of the step that checks it."""
    q_exact = _q_series(_SERIES)[which]
    truncated = [_polynomial(p[: _CHECKED + 1], q) for p in _q_series(_SERIES)]
    d.step(
        _sympy_residuals(_CHECKED, *truncated)[which],
        0,
        rule="the energy of free particles as a series in q = e^{-s}: the quadrupole-quadrupole sums of "
        "bipolar.mode_energy with the Fourier coefficients of bipolar.fourier, the tilts eliminated "
        "(exact rational arithmetic; SymPy's expansion of the same sums, in its polynomial ring, agrees "
        "to q^26, the order the numeric code uses)",
        by=Check.SERIES,
        order=(q, _CHECKED + 1),
    )
    root = d.solve(
        sp.Eq(epsilon * (q + 1 / q), 1),
        q,
        rule="a / r_12 = 1 / (2 cosh s) = 1 / (q + 1/q): the root q < 1",
        solution=(1 - sp.sqrt(1 - 4 * epsilon**2)) / (2 * epsilon),
    )
    eps_exact = _to_epsilon(q_exact, _SERIES)
    series = _polynomial(eps_exact, epsilon)
    value = d.step(
        sp.pi * GAMMA * _polynomial(q_exact[: _CHECKED + 1], q).subs(q, root),
        sp.pi * GAMMA * series,
        rule="in powers of a / r_12, to (a / r_12)^26 (SymPy's series of the root against the exact "
        "Catalan substitution)",
        by=Check.SERIES,
        order=(epsilon, _CHECKED + 1),
    )
    return series, value


_FAR = "a / r_12 < 1/2; the series converges like (2a / r_12)^{2k}"


def _far_result(d: Derivation, name: str, value: sp.Expr):
    return d.result(
        sp.Symbol(name),
        value,
        symbols=described(*_SYMBOLS, among=value),
        conditions=(_FAR, "free particles; Delta E = (h_1^2 + h_2^2) R + h_1 h_2 cos 2(alpha_1 + alpha_2) P"),
        verdict=Verdict.NOT_PRINTED,
    )


@_bipolar("bipolar.far_field_self", title="Far-field series: each particle's image in its free neighbour")
def far_field_self(d: Derivation):
    series, value = _far_field(d, 0)
    from capsym.sections import curved

    cost = sp.expand(d.use("curvature_energy.aligned").rhs).coeff(curved.dc0, 2) * curved.dc0**2
    neighbour = d.use("reflections.neighbour_curvature").rhs
    d.step(
        (sp.pi * GAMMA * series.coeff(epsilon, 8) * epsilon**8 * h2**2).subs(epsilon, A / r12),
        cost.subs(curved.dc0, neighbour),
        rule="its leading term is the cost of pinning a flat contact line in the saddle the neighbour makes "
        "there: gamma pi Delta c_0^2 a^4 / 8 (curvature_energy.aligned) with Delta c_0 = 12 |h| a^2 / r_12^4 "
        "(reflections.neighbour_curvature), an independent derivation",
    )
    return _far_result(d, "R", value)


@_bipolar("bipolar.far_field_pair", title="Far-field series: the quadrupole-quadrupole interaction")
def far_field_pair(d: Derivation):
    series, value = _far_field(d, 1)
    leading = d.use("reflections.pair_energy").rhs
    d.step(
        (sp.pi * GAMMA * series.coeff(epsilon, 4) * epsilon**4).subs(epsilon, A / r12)
        * h1
        * h2
        * sp.cos(2 * (alpha1 + alpha2)),
        leading,
        rule="its leading term is the method of reflections' pair energy (reflections.pair_energy)",
    )
    return _far_result(d, "P", value)


# -- numeric functions ------------------------------------------------------------------------

NUMERIC = (
    Numeric(
        "far_field_self_coefficients", "bipolar.far_field_self", (), fix={GAMMA: 1}, coefficients=epsilon
    ),
    Numeric(
        "far_field_pair_coefficients", "bipolar.far_field_pair", (), fix={GAMMA: 1}, coefficients=epsilon
    ),
)
