"""The checker cannot be fooled: a corpus of false relations, each rejected, and of true
ones, each accepted, all through the public ``Derivation.step``.

The false relations are the traps of the derivations' kind: angles that are integer or
half-integer multiples of pi, integer symbols in angles, a free symbol named like a bound
index, sums off by one, branch cuts, real and imaginary parts, Bessel recurrences with a
wrong sign, integrals whose value changes at a special frequency, series wrong at or just
below the stated order, residuals that are nan, zoo or an infinity, and numeric checks
that differ at 1e-12 relative.
"""

import pytest
import sympy as sp

from capsym.engine import Check, Derivation, Session, StepError

n, m = sp.symbols("n m", integer=True)
k = sp.Symbol("k", integer=True, nonnegative=True)
kp = sp.Symbol("k", integer=True, positive=True)
N = sp.Symbol("N", integer=True, positive=True)
ip = sp.Symbol("i", integer=True, positive=True)
x, y = sp.symbols("x y", real=True)
p, q = sp.symbols("p q", positive=True)
z, w = sp.symbols("z w")  # complex: no assumptions
t = sp.Symbol("t", real=True)
e = sp.Symbol("epsilon", positive=True)
rho, phi = sp.symbols("rho phi", positive=True)
half = sp.Rational(1, 2)
tiny = sp.Rational(1, 10**12)
i_, pi, J, Y, Iv, K = sp.I, sp.pi, sp.besselj, sp.bessely, sp.besseli, sp.besselk

ID, INT, SER, NUM = Check.IDENTITY, Check.INTEGRAL, Check.SERIES, Check.NUMERIC
f, g = sp.Function("f"), sp.Function("g")  # unknown integrands: compared, never evaluated

# (name, lhs, rhs, check, options)
FALSE = [
    # integer and half-integer multiples of pi
    ("sin(n pi/2) = 0", sp.sin(n * pi / 2), 0, ID, {}),
    ("cos(n pi/2) = 0", sp.cos(n * pi / 2), 0, ID, {}),
    ("cos(n pi) = 1", sp.cos(n * pi), 1, ID, {}),
    ("sin(n pi + pi/2) = 1", sp.sin(n * pi + pi / 2), 1, ID, {}),
    ("sin((n + 1/2) pi) = 1", sp.sin((n + half) * pi), 1, ID, {}),
    ("cos((n + 1/2) pi) = 1", sp.cos((n + half) * pi), 1, ID, {}),
    ("sin((2n+1) pi/2) = 1", sp.sin((2 * n + 1) * pi / 2), 1, ID, {}),
    ("exp(i n pi) = 1", sp.exp(i_ * n * pi), 1, ID, {}),
    ("sin(n pi/3) = 0", sp.sin(n * pi / 3), 0, ID, {}),
    ("cos(2 n pi/3) = 1", sp.cos(2 * n * pi / 3), 1, ID, {}),
    ("sin(n pi/2)^2 = 1", sp.sin(n * pi / 2) ** 2, 1, ID, {}),
    ("cos(m pi/2)^2 = 0", sp.cos(m * pi / 2) ** 2, 0, ID, {}),
    # integer symbols in angles
    ("cos(m x + m pi) = cos(m x)", sp.cos(m * x + m * pi), sp.cos(m * x), ID, {}),
    ("sin(x + n pi) = sin(x)", sp.sin(x + n * pi), sp.sin(x), ID, {}),
    ("cos(n x) = cos(x)^n", sp.cos(n * x), sp.cos(x) ** n, ID, {}),
    ("sin(n x) = n sin(x)", sp.sin(n * x), n * sp.sin(x), ID, {}),
    ("sin(n x/2) = sin(n x)/2", sp.sin(n * x / 2), sp.sin(n * x) / 2, ID, {}),
    ("cos(m x/2)^2 = cos(m x)", sp.cos(m * x / 2) ** 2, sp.cos(m * x), ID, {}),
    # a free symbol named like a bound index
    ("n Sum(1/n^2) = Sum(1/n)", n * sp.Sum(1 / n**2, (n, 1, 3)), sp.Sum(1 / n, (n, 1, 3)), ID, {}),
    ("y Sum(y) = Sum(y^2)", y * sp.Sum(y, (y, 1, 3)), sp.Sum(y**2, (y, 1, 3)), ID, {}),
    ("m Sum(n) = Sum(n n)", n * sp.Sum(n, (n, 1, N)), sp.Sum(n * n, (n, 1, N)), ID, {}),
    ("x Int(x) = Int(x^2)", x * sp.Integral(x, (x, 0, 1)), sp.Integral(x**2, (x, 0, 1)), INT, {}),
    ("n Prod(n) = Prod(n^2)", n * sp.Product(n, (n, 1, 3)), sp.Product(n**2, (n, 1, 3)), ID, {}),
    ("Sum(n) - Sum(m) with m free", sp.Sum(n, (n, 1, N)) - N * (N + 1) / 2 + n, n * 0 + m, ID, {}),
    # a bound variable declared with what its range does not give (SymPy used it at once)
    ("Sum(|i| - i) = 0, i declared positive", sp.Sum(sp.Abs(ip) - ip, (ip, -3, 3)), 0, ID, {}),
    ("Int(|j| - j) = 0, j declared positive", sp.Integral(sp.Abs(p) - p, (p, -1, 1)), 0, INT, {}),
    ("Prod(|i|/i) = 1, i declared positive", sp.Product(sp.Abs(ip) / ip, (ip, -3, -1)), 1, ID, {}),
    # sums off by one
    ("Sum_1^N n = N(N-1)/2", sp.Sum(n, (n, 1, N)), N * (N - 1) / 2, ID, {}),
    ("Sum_0^N 1 = N", sp.Sum(1, (n, 0, N)), N, ID, {}),
    ("Sum_0^oo 2^-n = 1", sp.Sum(2**-n, (n, 0, sp.oo)), 1, ID, {}),
    ("Sum_0^N - Sum_1^N = 0", sp.Sum(x**n, (n, 0, N)) - sp.Sum(x**n, (n, 1, N)), 0, ID, {}),
    ("Sum_1^N n^2 = Sum_1^(N-1) m^2", sp.Sum(n**2, (n, 1, N)), sp.Sum(m**2, (m, 1, N - 1)), ID, {}),
    ("Sum_1^N = Sum_1^(N+1)", sp.Sum(1 / n**2, (n, 1, N)), sp.Sum(1 / n**2, (n, 1, N + 1)), ID, {}),
    (
        "Sum_1^N cos(n x) = Sum_0^N",
        sp.Sum(sp.cos(n * x), (n, 1, N)),
        sp.Sum(sp.cos(n * x), (n, 0, N)),
        ID,
        {},
    ),
    # branch cuts
    ("sqrt(x^2) = x, x real", sp.sqrt(x**2), x, ID, {}),
    ("sqrt(z^2) = z", sp.sqrt(z**2), z, ID, {}),
    ("log(x y) = log x + log y, real", sp.log(x * y), sp.log(x) + sp.log(y), ID, {}),
    ("log(exp(z)) = z", sp.log(sp.exp(z)), z, ID, {}),
    ("atan(y/x) = atan2(y, x)", sp.atan(y / x), sp.atan2(y, x), ID, {}),
    ("sqrt(x y) = sqrt(x) sqrt(y)", sp.sqrt(x * y), sp.sqrt(x) * sp.sqrt(y), ID, {}),
    ("sqrt(1/z) = 1/sqrt(z)", sp.sqrt(1 / z), 1 / sp.sqrt(z), ID, {}),
    ("log(1/z) = -log z", sp.log(1 / z), -sp.log(z), ID, {}),
    ("asin(sin x) = x", sp.asin(sp.sin(x)), x, ID, {}),
    ("acos(cos x) = x", sp.acos(sp.cos(x)), x, ID, {}),
    ("|x| = x", sp.Abs(x), x, ID, {}),
    ("atan x + atan(1/x) = pi/2", sp.atan(x) + sp.atan(1 / x), pi / 2, ID, {}),
    ("(z^2)^(1/4) = sqrt(z)", (z**2) ** sp.Rational(1, 4), sp.sqrt(z), ID, {}),
    # real and imaginary parts
    ("re^2 + im^2 = z^2", sp.re(z) ** 2 + sp.im(z) ** 2, z**2, ID, {}),
    ("re(z w) = re z re w", sp.re(z * w), sp.re(z) * sp.re(w), ID, {}),
    ("im(exp(i x)) = cos x", sp.im(sp.exp(i_ * x)), sp.cos(x), ID, {}),
    ("conj(z) = z", sp.conjugate(z), z, ID, {}),
    ("|z|^2 = z^2", sp.Abs(z) ** 2, z**2, ID, {}),
    ("re(z) = z", sp.re(z), z, ID, {}),
    ("im(x) = x", sp.im(x), x, ID, {}),
    ("re(exp(i z)) = cos z", sp.re(sp.exp(i_ * z)), sp.cos(z), ID, {}),
    # Bessel recurrences with a wrong sign
    ("J(n-1) - J(n+1) = 2n J(n)/x", J(n - 1, p) - J(n + 1, p), 2 * n / p * J(n, p), ID, {}),
    ("J(n-1) + J(n+1) = -2n J(n)/x", J(n - 1, p) + J(n + 1, p), -2 * n / p * J(n, p), ID, {}),
    ("J0' = J1", sp.Derivative(J(0, p), p), J(1, p), ID, {}),
    ("I(n-1) - I(n+1) = -2n I(n)/x", Iv(n - 1, p) - Iv(n + 1, p), -2 * n / p * Iv(n, p), ID, {}),
    ("K(n-1) - K(n+1) = 2n K(n)/x", K(n - 1, p) - K(n + 1, p), 2 * n / p * K(n, p), ID, {}),
    ("Y(n-1) + Y(n+1) = -2n Y(n)/x", Y(n - 1, p) + Y(n + 1, p), -2 * n / p * Y(n, p), ID, {}),
    ("J(n-1) + J(n+1) = -2n J(n)/x, numerically", J(n - 1, p) + J(n + 1, p), -2 * n / p * J(n, p), NUM, {}),
    # integrals whose value changes at a special frequency
    ("Int cos(k t) = 0, k >= 0", sp.Integral(sp.cos(k * t), (t, 0, 2 * pi)), 0, INT, {}),
    ("Int cos(k t)^2 = pi, k >= 0", sp.Integral(sp.cos(k * t) ** 2, (t, 0, 2 * pi)), pi, INT, {}),
    ("Int exp(i n t) = 0", sp.Integral(sp.exp(i_ * n * t), (t, 0, 2 * pi)), 0, INT, {}),
    ("Int cos(k t) cos(m t) = 0", sp.Integral(sp.cos(k * t) * sp.cos(m * t), (t, 0, 2 * pi)), 0, INT, {}),
    ("Int t^x = 1/(x+1)", sp.Integral(t**x, (t, 0, 1)), 1 / (x + 1), INT, {}),
    ("Int exp(-x t) = 1/x", sp.Integral(sp.exp(-x * t), (t, 0, sp.oo)), 1 / x, INT, {}),
    ("Int sin(k t)^2 = pi, k >= 0", sp.Integral(sp.sin(k * t) ** 2, (t, 0, 2 * pi)), pi, INT, {}),
    # series wrong at the stated order, or just below it
    ("sqrt(1+e) = 1 + e/2 to e^3", sp.sqrt(1 + e), 1 + e / 2, SER, {"order": (e, 3)}),
    ("exp(e), e^2/3", sp.exp(e), 1 + e + e**2 / 3, SER, {"order": (e, 3)}),
    ("sin(e), e^3/3", sp.sin(e), e - e**3 / 3, SER, {"order": (e, 4)}),
    ("1/(1-e) without e^3", 1 / (1 - e), 1 + e + e**2, SER, {"order": (e, 4)}),
    ("log(1+e) without e^4", sp.log(1 + e), e - e**2 / 2 + e**3 / 3, SER, {"order": (e, 5)}),
    ("cos(e) without e^4", sp.cos(e), 1 - e**2 / 2, SER, {"order": (e, 5)}),
    ("(1+e)^-1/2, sign of e^2", (1 + e) ** -half, 1 - e / 2 - 3 * e**2 / 8, SER, {"order": (e, 3)}),
    ("exp(e), e^3/7 last", sp.exp(e), 1 + e + e**2 / 2 + e**3 / 7, SER, {"order": (e, 4)}),
    ("sin(e) = e to e^4", sp.sin(e), e, SER, {"order": (e, 4)}),
    ("e log e = O(e)", e * sp.log(e), 0, SER, {"order": (e, 1)}),
    ("sqrt(e) = O(e)", sp.sqrt(e), 0, SER, {"order": (e, 1)}),
    ("1/e = O(1)", 1 / e + 1, 1, SER, {"order": (e, 1)}),
    ("order 0 is no order", sp.exp(e), 1, SER, {"order": (e, 0)}),
    # residuals that are nan, zoo or an infinity
    ("nan = nan", sp.nan, sp.nan, ID, {}),
    ("zoo = zoo", sp.zoo, sp.zoo, ID, {}),
    ("oo = oo", sp.oo, sp.oo, ID, {}),
    ("oo = 1", sp.oo, 1, ID, {}),
    ("x zoo = zoo", x * sp.zoo, sp.zoo, ID, {}),
    ("Int 1/t = oo", sp.Integral(1 / t, (t, 0, 1)), sp.oo, INT, {}),
    ("Int 1/t^2 over 0 = -2", sp.Integral(1 / t**2, (t, -1, 1)), -2, INT, {}),
    ("oo = oo by series", sp.oo, sp.oo, SER, {"order": (e, 2)}),
    ("1/(p - p) = 0 numerically", 1 / (p - p + e - e), 0, NUM, {}),
    ("gamma(-k) = 0 numerically", sp.gamma(-kp), 0, NUM, {}),
    # numeric checks that differ at 1e-12 relative, or cannot decide
    ("gamma recurrence, 1e-12 off", sp.gamma(p + 1), p * sp.gamma(p) * (1 + tiny), NUM, {}),
    ("exp, 1e-12 off", sp.exp(p), sp.exp(p) * (1 + tiny), NUM, {}),
    ("zeta(2), 1e-12 off", sp.zeta(2), pi**2 / 6 + tiny, NUM, {}),
    ("tiny values, 1e-12 off", 10**-30 * sp.exp(-p), 10**-30 * sp.exp(-p) * (1 + tiny), NUM, {}),
    ("no points", sp.gamma(p + 1), p * sp.gamma(p), NUM, {"points": 0}),
    ("10 digits", sp.exp(p), sp.exp(p) * (1 + sp.Rational(1, 10**6)), NUM, {"dps": 10}),
    ("sqrt(x^2) = x numerically", sp.sqrt(x**2), x, NUM, {}),
    ("conj(z) = z numerically", sp.conjugate(z), z, NUM, {}),
    ("|y| = y numerically", sp.Abs(y), y, NUM, {}),
    ("an undefined function", sp.Function("f")(p), p, NUM, {}),
    # integrals compared up to the names of their variables, never across ranges or scopes
    (
        "Int_0^1 f + Int_0^2 g = Int_0^1 (f + g)",
        sp.Integral(f(x), (x, 0, 1)) + sp.Integral(g(x), (x, 0, 2)),
        sp.Integral(f(y) + g(y), (y, 0, 1)),
        ID,
        {},
    ),
    ("Int_0^1 f = Int_0^2 f", sp.Integral(f(x), (x, 0, 1)), sp.Integral(f(y), (y, 0, 2)), ID, {}),
    ("Int_0^1 f = Int_1^0 f", sp.Integral(f(x), (x, 0, 1)), sp.Integral(f(y), (y, 1, 0)), ID, {}),
    ("indefinite Int x dx = Int y dy", sp.Integral(x, x), sp.Integral(y, y), ID, {}),
    (
        "y Int f(y) dy = Int y f(y) dy",
        y * sp.Integral(f(y), (y, 0, 1)),
        sp.Integral(y * f(y), (y, 0, 1)),
        ID,
        {},
    ),
    (
        "Int_0^x f(y) dy: x swapped with y",
        sp.Integral(sp.Integral(f(x) * g(y), (y, 0, x)), (x, 0, 1)),
        sp.Integral(sp.Integral(f(y) * g(x), (y, 0, x)), (x, 0, 1)),
        ID,
        {},
    ),
    (
        "an inner variable that shadows an outer one",
        sp.Integral(x * sp.Integral(f(x), (x, 0, x)), (x, 0, 1)),
        sp.Integral(y * sp.Integral(f(y), (x, 0, y)), (y, 0, 1)),
        ID,
        {},
    ),
    (
        "two circles' integrals with a sign lost",
        rho * sp.Integral(f(phi), (phi, 0, 2 * pi)) - p * sp.Integral(g(t), (t, 0, 2 * pi)),
        sp.Integral(rho * f(t) + p * g(t), (t, 0, 2 * pi)),
        ID,
        {},
    ),
]

TRUE = [
    ("sin^2 + cos^2 of n pi/2", sp.cos(n * pi / 2) ** 2 + sp.sin(n * pi / 2) ** 2, 1, ID, {}),
    ("sin(x/2 + n pi)^2", sp.sin(x / 2 + n * pi) ** 2, (1 - sp.cos(x)) / 2, ID, {}),
    (
        "cos(nx - x) + cos(nx + x)",
        sp.cos(n * x - x) + sp.cos(n * x + x),
        2 * sp.cos(x) * sp.cos(n * x),
        ID,
        {},
    ),
    (
        "cos((n+1) x) addition",
        sp.cos((n + 1) * x),
        sp.cos(n * x) * sp.cos(x) - sp.sin(n * x) * sp.sin(x),
        ID,
        {},
    ),
    ("sin(2 n x) = 2 sin cos", sp.sin(2 * n * x), 2 * sp.sin(n * x) * sp.cos(n * x), ID, {}),
    ("1 - cos x = 2 sin^2(x/2)", 1 - sp.cos(x), 2 * sp.sin(x / 2) ** 2, ID, {}),
    ("sin^2 + cos^2 = 1", sp.sin(x) ** 2 + sp.cos(x) ** 2, 1, ID, {}),
    ("cos^2 - sin^2 = cos 2x", sp.cos(x) ** 2 - sp.sin(x) ** 2, sp.cos(2 * x), ID, {}),
    ("sin^4(x/2) half angle", (1 - sp.cos(x)) ** 2 / 4, sp.sin(x / 2) ** 4, ID, {}),
    ("Sum_1^N n", sp.Sum(n, (n, 1, N)), N * (N + 1) / 2, ID, {}),
    ("n Sum(1/m^2) = Sum(n/m^2)", n * sp.Sum(1 / m**2, (m, 1, 3)), sp.Sum(n / m**2, (m, 1, 3)), ID, {}),
    (
        "Sum f + Sum g = Sum(f + g)",
        sp.Sum(n, (n, 1, N)) + sp.Sum(n**2, (n, 1, N)),
        sp.Sum(n * (n + 1), (n, 1, N)),
        ID,
        {},
    ),
    ("renamed index", sp.Sum(sp.cos(n * x), (n, 1, N)), sp.Sum(sp.cos(m * x), (m, 1, N)), ID, {}),
    ("x Sum = Sum x, infinite", x * sp.Sum(1 / n**2, (n, 1, sp.oo)), sp.Sum(x / n**2, (n, 1, sp.oo)), ID, {}),
    ("Sum_0^oo 2^-n = 2", sp.Sum(2**-n, (n, 0, sp.oo)), 2, ID, {}),
    ("Sum_0^5 - Sum_1^5 = 1", sp.Sum(x**n, (n, 0, 5)) - sp.Sum(x**n, (n, 1, 5)), 1, ID, {}),
    ("sqrt(p^2 q^2 + p^2)", sp.sqrt(p**2 * q**2 + p**2), p * sp.sqrt(q**2 + 1), ID, {}),
    ("log(p q) = log p + log q", sp.log(p * q), sp.log(p) + sp.log(q), ID, {}),
    ("atan2 as a half angle", sp.atan2(y, x), 2 * sp.atan(y / (sp.sqrt(x**2 + y**2) + x)), NUM, {}),
    ("|exp(i x)|^2 in parts", sp.re(sp.exp(i_ * x)) ** 2 + sp.im(sp.exp(i_ * x)) ** 2, 1, ID, {}),
    ("Int t J0(t) = p J1(p)", sp.Integral(t * J(0, t), (t, 0, p)), p * J(1, p), INT, {}),
    ("J0' = -J1", sp.Derivative(J(0, p), p), -J(1, p), ID, {}),
    ("J recurrence, numerically", J(n - 1, p) + J(n + 1, p), 2 * n / p * J(n, p), NUM, {}),
    ("K recurrence, numerically", K(n - 1, p) - K(n + 1, p), -2 * n / p * K(n, p), NUM, {}),
    ("Int cos(k t)^2 = pi, k > 0", sp.Integral(sp.cos(kp * t) ** 2, (t, 0, 2 * pi)), pi, INT, {}),
    ("Int cos(k t) = 0, k > 0", sp.Integral(sp.cos(kp * t), (t, 0, 2 * pi)), 0, INT, {}),
    ("Int exp(-p t) = 1/p", sp.Integral(sp.exp(-p * t), (t, 0, sp.oo)), 1 / p, INT, {}),
    ("Int cos 3t cos t = 0", sp.Integral(sp.cos(3 * t) * sp.cos(t), (t, 0, 2 * pi)), 0, INT, {}),
    ("disk area", sp.Integral(rho, (rho, 0, p), (phi, 0, 2 * pi)), pi * p**2, INT, {}),
    ("sqrt(1+e) to e^3", sp.sqrt(1 + e), 1 + e / 2 - e**2 / 8, SER, {"order": (e, 3)}),
    ("exp(e) with a term beyond", sp.exp(e), 1 + e + e**2 / 2 + e**3 / 6 + 5 * e**4, SER, {"order": (e, 4)}),
    ("sin(e) = e to e^3", sp.sin(e), e, SER, {"order": (e, 3)}),
    ("log(1+e) to e^3", sp.log(1 + e), e - e**2 / 2, SER, {"order": (e, 3)}),
    ("gamma recurrence, numerically", sp.gamma(p + 1), p * sp.gamma(p), NUM, {}),
    ("I recurrence, numerically", Iv(n - 1, p) - Iv(n + 1, p), 2 * n / p * Iv(n, p), NUM, {}),
    (
        "tiny values, numerically",
        10**-30 * (sp.exp(-p) + sp.exp(-3 * p)),
        2 * 10**-30 * sp.exp(-2 * p) * sp.cosh(p),
        NUM,
        {"dps": 20},
    ),
    ("a vector", sp.Matrix([sp.sin(x) ** 2 + sp.cos(x) ** 2, 0]), sp.Matrix([1, 0]), ID, {}),
    ("renamed integration variable", sp.Integral(f(x), (x, 0, 1)), sp.Integral(f(y), (y, 0, 1)), ID, {}),
    (
        "Int (f + g) = Int f + Int g, renamed",
        sp.Integral(f(x) + g(x), (x, 0, 1)),
        sp.Integral(f(y), (y, 0, 1)) + sp.Integral(g(t), (t, 0, 1)),
        ID,
        {},
    ),
    (
        "a free factor moved inside",
        x * sp.Integral(f(y), (y, 0, 1)),
        sp.Integral(x * f(t), (t, 0, 1)),
        ID,
        {},
    ),
    (
        "an inner variable that shadows an outer one, renamed",
        sp.Integral(x * sp.Integral(f(x), (x, 0, x)), (x, 0, 1)),
        sp.Integral(y * sp.Integral(f(t), (t, 0, y)), (y, 0, 1)),
        ID,
        {},
    ),
    (
        "two circles' integrals as one",
        rho * sp.Integral(f(phi), (phi, 0, 2 * pi)) - p * sp.Integral(g(t), (t, 0, 2 * pi)),
        sp.Integral(rho * f(t) - p * g(t), (t, 0, 2 * pi)),
        ID,
        {},
    ),
]


def _step(lhs, rhs, check, options):
    d = Derivation("test.corpus", title="t", section="s", label=None, session=Session())
    d.step(lhs, rhs, rule="corpus", by=check, **options)
    return d._steps[-1]


def test_the_corpus_is_large_enough():
    assert len(FALSE) >= 60 and len(TRUE) >= 30
    assert len({c[0] for c in FALSE}) == len(FALSE) and len({c[0] for c in TRUE}) == len(TRUE)


@pytest.mark.parametrize(
    ("lhs", "rhs", "check", "options"), [c[1:] for c in FALSE], ids=[c[0] for c in FALSE]
)
def test_false_relation_is_rejected(lhs, rhs, check, options):
    with pytest.raises(StepError):
        _step(lhs, rhs, check, options)


@pytest.mark.parametrize(("lhs", "rhs", "check", "options"), [c[1:] for c in TRUE], ids=[c[0] for c in TRUE])
def test_true_relation_is_accepted_by_the_check_asked_for(lhs, rhs, check, options):
    step = _step(lhs, rhs, check, options)
    assert step.check is check  # checked, not merely recorded as computed


def test_sides_sympy_made_identical_are_recorded_as_computed_not_proved():
    d = Derivation("test.computed", title="t", section="s", label=None, session=Session())
    d.step(sp.diff(x**3, x), 3 * x**2, rule="SymPy differentiated")
    d.step(sp.Derivative(x**3, x), 3 * x**2, rule="the engine differentiates")
    assert [s.check for s in d._steps] == [Check.COMPUTED, Check.IDENTITY]
    assert not Check.COMPUTED.is_proof
    with pytest.raises(StepError):
        d.step(sp.nan, sp.nan, rule="nan is not computed")
