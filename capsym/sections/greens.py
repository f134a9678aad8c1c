"""The Dirichlet Green's function of the annulus between a micropost and its confining ring.

Polar coordinates (L, theta) are centred on the micropost; the interface lies in the
annulus R_m < L < R_ring and G(x, x') solves -laplacian G = delta(x - x') with G = 0 on both
circles.  Its Fourier series in theta converges slowly near L = L'; the free-space
logarithm and its images in the two circles are summed here in closed form, which leaves a
remainder whose Fourier coefficients fall off at least as (R_m/R_ring)^n.  The signs of the
printed boundary-integral representation are checked against the n = 0 mode.
"""

from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Regions, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import described, laplacian_polar
from capsym.sections.micropost import L, Rm, Rring

_green = partial(
    derivation, section=PAPER["micropost"], subsection="Shape of the interface in the presence of a particle"
)

Lp = sp.Symbol("L'", positive=True)
theta = sp.Symbol("theta", real=True)
thetap = sp.Symbol("theta'", real=True)
Lless = sp.Symbol("L_<", positive=True)
Lgreater = sp.Symbol("L_>", positive=True)
n = sp.Symbol("n", integer=True, positive=True)
t = sp.Symbol("t", positive=True)  # a ratio of radii, 0 < t < 1
x = sp.Symbol("x", real=True)  # an angle
delta = sp.Symbol(r"\Delta\theta", real=True)  # theta - theta'
G = sp.Symbol("G")
h_fn = sp.Function("h")
rho_fn = sp.Function("rho")
G_fn = sp.Function("G")

ANNULUS = "R_m < L, L' < R_ring"
_SYMBOLS = (
    Symbol(L, "distance of the field point from the micropost's centre", "m"),
    Symbol(Lp, "distance of the source point from the micropost's centre", "m"),
    Symbol(theta, "polar angle of the field point about the micropost", "rad"),
    Symbol(thetap, "polar angle of the source point about the micropost", "rad"),
    Symbol(delta, "angle theta - theta' between field and source points", "rad"),
    Symbol(Rm, "radius of the micropost (inner pinned circle)", "m"),
    Symbol(Rring, "radius of the confining ring (outer pinned circle)", "m"),
    Symbol(Lless, "the smaller of L and L'", "m"),
    Symbol(Lgreater, "the larger of L and L'", "m"),
    Symbol(t, "a ratio of radii, 0 < t < 1", "1"),
    Symbol(x, "an angle", "rad"),
    Symbol(n, "Fourier mode number, n >= 1", "1"),
)


def _described(expr: sp.Basic) -> tuple[Symbol, ...]:
    return described(*_SYMBOLS, among=expr)


_D = sp.log(Rring / Rm)
_ratio = Rring / Rm


def _inner(r):
    """The n-th radial solution vanishing on the post."""
    return (r / Rm) ** n - (Rm / r) ** n


def _outer(r):
    """The n-th radial solution vanishing on the ring."""
    return (Rring / r) ** n - (r / Rring) ** n


def _mode(r_less, r_greater):
    """Amplitude of cos n(theta - theta') in G for given smaller and larger radius."""
    return _inner(r_less) * _outer(r_greater) / (2 * sp.pi * n * (_ratio**n - _ratio ** (-n)))


def _zero_mode(r_less, r_greater):
    return sp.log(r_less / Rm) * sp.log(Rring / r_greater) / (2 * sp.pi * _D)


def _term_printed_order() -> sp.Expr:
    """The n-th term arranged as the paper arranges it, primes where they belong."""
    bracket = ((L / (Rm * Rring)) ** n - (Rm / (Rring * L)) ** n) * Lp**n + (
        (Rm * Rring / L) ** n - (Rm * L / Rring) ** n
    ) * Lp ** (-n)
    return (
        ((Lless / Lgreater) ** n - bracket / (_ratio**n - _ratio ** (-n)))
        * sp.cos(n * (theta - thetap))
        / (2 * sp.pi * n)
    )


def _zero_printed_order() -> sp.Expr:
    return sp.log(Rring / Lgreater) / (2 * sp.pi) + sp.log(Rring / L) * sp.log(Lp / Rring) / (2 * sp.pi * _D)


_REGIONS = {"L < L'": {Lless: L, Lgreater: Lp}, "L > L'": {Lless: Lp, Lgreater: L}}
#: L_< and L_> are the smaller and the larger of L and L': the two regions, each with the
#: diagonal L = L' (where both give the same), cover the annulus
_MINMAX = {Lless: sp.Min(L, Lp), Lgreater: sp.Max(L, Lp)}
_CLOSED_REGIONS = {"L < L'": L <= Lp, "L > L'": L >= Lp}


# The printed equations, verbatim from the paper's source.
_PRINTED_G = (
    r"&G\left( {L,L',\theta ,\theta '} \right) = \frac{1}{{2\pi }}\ln \left( {\frac{{{R_{ring}}}}{{{L_ > }}}} \right) + \frac{{\ln \left( {\frac{{{R_{ring}}}}{L}} \right)}}{{2\pi \ln \left( {\frac{{{R_{ring}}}}{{{R_m}}}} \right)}}\ln \left( {\frac{L}{{{R_{ring}}}}} \right)\\"
    "\n"
    r"&+ \sum\limits_{n = 1}^\infty  {\left[ {{{\left( {\frac{{{L_ < }}}{{{L_ > }}}} \right)}^n} - {{\left[ {{{\left( {\frac{{{R_{ring}}}}{{{R_m}}}} \right)}^n} - {{\left( {\frac{{{R_m}}}{{{R_{ring}}}}} \right)}^n}} \right]}^{ - 1}}\left\{ {\left[ {{{\left( {\frac{L}{{{R_m}{R_{ring}}}}} \right)}^n} - {{\left( {\frac{{{R_m}}}{{{R_{ring}}L}}} \right)}^n}} \right]{L^n}} \right.} \right.} \nonumber\\"
    "\n"
    r"&\left. {\left. { + \left[ {{{\left( {\frac{{{R_m}{R_{ring}}}}{L}} \right)}^n} - {{\left( {\frac{{{R_m}L}}{{{R_{ring}}}}} \right)}^n}} \right]{L^{ - n}}} \right\}} \right]\frac{{\cos n\left( {\theta  - \theta '} \right)}}{{2\pi n}}"
)
_PRINTED_BI = (
    r"h({\bf{x}}) &= \int {\int {G({\bf{x}},{\bf{x}}')\rho ({\bf{x}}')L'{\rm{d}}L'{\rm{d}}\theta '} }  - {R_m}\int {{{\left. {h({\bf{x}}')\frac{{\partial G({\bf{x}},{\bf{x}}')}}{{\partial L'}}} \right|}_{r' = {R_m}}}{\rm{d}}\theta '} \\"
    "\n"
    r" &+ {R_{ring}}\int {{{\left. {h({\bf{x}}')\frac{{\partial G({\bf{x}},{\bf{x}}')}}{{\partial L'}}} \right|}_{r' = {R_{ring}}}}{\rm{d}}\theta '}"
)


def _series(term: sp.Expr) -> sp.Sum:
    return sp.Sum(term, (n, 1, sp.oo))


@_green("greens.annulus_green", title="Dirichlet Green's function of the annulus between post and ring")
def annulus_green(d: Derivation):
    d.premise(
        sp.DiracDelta(theta - thetap),
        1 / (2 * sp.pi) + _series(sp.cos(n * (theta - thetap))) / sp.pi,
        rule="completeness of the Fourier modes on the circle: G = G_0 + sum_n G_n(L, L') cos n(theta - theta'), "
        "with -(1/L)(L G_n')' + n^2 G_n / L^2 = c_n delta(L - L') / L, c_0 = 1/(2 pi), c_n = 1/pi",
    )
    for name, radial in (("the post", _inner(L)), ("the ring", _outer(L))):
        d.step(
            laplacian_polar(radial * sp.cos(n * theta), r=L, phi=theta, evaluate=False),
            0,
            rule=f"the n-th radial solution that vanishes on {name} is harmonic with cos n theta",
        )
    d.step(sp.Subs(_inner(L), L, Rm), 0, rule="it vanishes on the post, L = R_m")
    d.step(sp.Subs(_outer(L), L, Rring), 0, rule="and the other on the ring, L = R_ring")
    d.step(
        L * (_inner(L) * sp.diff(_outer(L), L) - sp.diff(_inner(L), L) * _outer(L)),
        -2 * n * (_ratio**n - _ratio ** (-n)),
        rule="their Wronskian, times L, is constant",
    )
    below, above = _mode(L, Lp), _mode(Lp, L)
    d.step(
        (L * sp.diff(above, L) - L * sp.diff(below, L)).subs(L, Lp),
        -1 / sp.pi,
        rule="G_n = u_n(L_<) v_n(L_>) / (2 pi n (rho^n - rho^-n)), rho = R_ring/R_m: continuous at L = L', "
        "and L dG_n/dL jumps by -c_n = -1/pi there",
    )
    d.step(
        (L * sp.diff(_zero_mode(Lp, L), L) - L * sp.diff(_zero_mode(L, Lp), L)).subs(L, Lp),
        -1 / (2 * sp.pi),
        rule="G_0 = ln(L_</R_m) ln(R_ring/L_>) / (2 pi ln(R_ring/R_m)): zero on both circles, harmonic, "
        "and L dG_0/dL jumps by -c_0 = -1/(2 pi)",
    )
    term, zero = _term_printed_order(), _zero_printed_order()
    for region, subs in _REGIONS.items():
        less, greater = subs[Lless], subs[Lgreater]
        d.step(
            term.subs(subs),
            _mode(less, greater) * sp.cos(n * (theta - thetap)),
            rule=f"for {region}, the n-th term rearranged as in the paper, with L' in the bracket's factors",
            region=_CLOSED_REGIONS[region],
        )
        d.step(
            zero.subs(subs),
            _zero_mode(less, greater),
            rule=f"and the n = 0 term, for {region}",
            region=_CLOSED_REGIONS[region],
        )
    green = zero + _series(term)
    swap = {L: Lp, Lp: L, theta: thetap, thetap: theta}
    d.step(green.subs(swap, simultaneous=True), green, rule="symmetric: G(x, x') = G(x', x)")
    d.step(
        (zero + term).subs(_REGIONS["L < L'"]).subs(L, Rm),
        0,
        rule="every term vanishes on the post (there L < L')",
    )
    d.step(
        (zero + term).subs(_REGIONS["L > L'"]).subs(L, Rring),
        0,
        rule="and on the ring (there L > L'); the singularity is the free-space one (greens.image_split)",
    )
    printed_term = (
        (
            (Lless / Lgreater) ** n
            - (
                ((L / (Rm * Rring)) ** n - (Rm / (Rring * L)) ** n) * L**n
                + ((Rm * Rring / L) ** n - (Rm * L / Rring) ** n) * L ** (-n)
            )
            / (_ratio**n - _ratio ** (-n))
        )
        * sp.cos(n * (theta - thetap))
        / (2 * sp.pi * n)
    )
    printed_zero = sp.log(Rring / Lgreater) / (2 * sp.pi) + sp.log(Rring / L) * sp.log(L / Rring) / (
        2 * sp.pi * _D
    )
    # G = G_0 + sum_n G_n: the result holds the n = 0 term and the n-th term of the series.
    modes = sp.Matrix([zero, term])
    printed = sp.Matrix([printed_zero, printed_term])
    return d.result(
        sp.Matrix([sp.Symbol("G_0"), sp.Symbol("G_n")]),
        modes,
        symbols=_described(modes),
        conditions=(
            ANNULUS,
            "G = G_0 + sum_{n >= 1} G_n",
            "(L_<, L_>) = (min, max) of (L, L')",
            "-laplacian G = delta(x - x')",
        ),
        printed=printed,
        printed_tex=_PRINTED_G,
        verdict=Verdict.TYPO,
        differs_by=modes - printed,
        # in L_< and L_> it is the derivation's G region by region: its n = 0 and n-th terms
        # are, with L_< = min(L, L') and L_> = max(L, L'), the sides of the region's steps
        regions=Regions(_MINMAX, tuple(_CLOSED_REGIONS.values())),
        reason="Three primes are lost: the second logarithm of the n = 0 term is ln(L'/R_ring), not ln(L/R_ring), "
        "and the bracket's factors are L'^n and L'^-n, not L^n and L^-n. As printed the n = 0 term and the "
        "bracket do not depend on the source point, and G neither vanishes on the post and the ring nor is "
        "symmetric; with the primes it is the Green's function derived here.",
    )


@_green("greens.log_series", title="The logarithmic series summed in closed form")
def log_series(d: Derivation):
    closed = -sp.log((1 - t) ** 2 + 4 * t * sp.sin(x / 2) ** 2) / 2
    d.step(closed, -sp.log(1 - 2 * t * sp.cos(x) + t**2) / 2, rule="the argument is |1 - t e^{ix}|^2")
    d.step(
        (1 - 2 * t * sp.cos(x) + t**2) * sp.diff(closed, t),
        sp.cos(x) - t,
        rule="F(t) = -ln|1 - t e^{ix}| solves (1 - 2 t cos x + t^2) F' = cos x - t, with F(0) = 0",
    )
    coefficient = sp.cos(n * x) / n
    d.step(
        (n + 1) * coefficient.subs(n, n + 1)
        - 2 * sp.cos(x) * n * coefficient
        + (n - 1) * coefficient.subs(n, n - 1),
        0,
        rule="matching powers t^n (n >= 2) in that equation gives (n+1) f_{n+1} - 2 cos x n f_n + (n-1) f_{n-1} = 0, "
        "which f_n = cos(n x)/n satisfies",
    )
    d.step(
        closed,
        sp.cos(x) * t + sp.cos(2 * x) / 2 * t**2,
        rule="and the first two coefficients agree, so all do: the series converges to F for 0 < t < 1",
        by=Check.SERIES,
        order=(t, 3),
    )
    series = _series(coefficient * t**n)
    return d.result(
        series,
        closed,
        symbols=_described(closed),
        conditions=("0 < t < 1, or t = 1 with x not a multiple of 2 pi",),
        verdict=Verdict.NOT_PRINTED,
    )


def _log_part(ratio: sp.Expr, angle: sp.Expr = delta) -> sp.Expr:
    """sum_n ratio^n cos(n angle) / n in closed form (greens.log_series)."""
    return -sp.log((1 - ratio) ** 2 + 4 * ratio * sp.sin(angle / 2) ** 2) / 2


_IMAGES = (Lless * Lgreater / Rring**2, Rm**2 / (Lless * Lgreater))
_REMAINDER_RATIOS = (
    Rm**2 * Lgreater / (Rring**2 * Lless),
    Rm**2 * Lless / (Rring**2 * Lgreater),
    Lless * Lgreater * Rm**2 / Rring**4,
    Rm**4 / (Lless * Lgreater * Rring**2),
)


def remainder_coefficient() -> sp.Expr:
    """Fourier coefficient of cos n(theta - theta') in G after the three logarithms."""
    p, q, r, s = (ratio**n for ratio in _REMAINDER_RATIOS)
    return (p + q - r - s) / (1 - _ratio ** (-2 * n)) / (2 * sp.pi * n)


def _free_argument() -> sp.Expr:
    """The argument of the free-space part's logarithm, |x - x'|^2 / L_>^2."""
    return (1 - Lless / Lgreater) ** 2 + 4 * Lless / Lgreater * sp.sin(delta / 2) ** 2


def closed_part() -> sp.Expr:
    """G without the remainder series: the n = 0 term and three summed logarithms."""
    return (
        sp.log(Rring / Lgreater) / (2 * sp.pi)
        + sp.log(Rring / Lless) * sp.log(Lgreater / Rring) / (2 * sp.pi * _D)
        + (-sp.log(_free_argument()) / 2 - sum(_log_part(image) for image in _IMAGES)) / (2 * sp.pi)
    )


#: replacing the free-space logarithm ln(|x - x'|^2 / L_>^2) by -2 ln(L_>) leaves G + ln|x - x'| / (2 pi)
REGULARISE = {sp.log(_free_argument()): -2 * sp.log(Lgreater)}


@_green(
    "greens.image_split", title="The Green's function with the free-space logarithm and its images summed"
)
def image_split(d: Derivation):
    zero, term = d.use("greens.annulus_green").rhs
    symmetric = zero.subs({L: Lless, Lp: Lgreater})
    # for L < L' the n = 0 term is this expression as it stands; for L > L' it is rearranged
    d.step(
        zero.subs(_REGIONS["L > L'"]),
        symmetric.subs(_REGIONS["L > L'"]),
        rule="the n = 0 term in L_< and L_> (for L < L' it is written so already; here L > L')",
    )
    coefficient = sp.expand(term.subs(theta, thetap + delta) / sp.cos(n * delta))
    free, post, ring = (Lless / Lgreater) ** n, _IMAGES[1] ** n, _IMAGES[0] ** n
    remainder = remainder_coefficient()
    for region, subs in _REGIONS.items():
        d.step(
            coefficient.subs(subs),
            ((free - post - ring) / (2 * sp.pi * n) + remainder).subs(subs),
            rule=f"for {region}: 1/(rho^n - rho^-n) = rho^-n + rho^-3n/(1 - rho^-2n) splits each coefficient into "
            "the free-space term, the images of the source in the post and in the ring, and a remainder",
        )
    for region, subs in _REGIONS.items():
        d.step(
            (L**2 - 2 * L * Lp * sp.cos(delta) + Lp**2) / Lgreater.subs(subs) ** 2,
            _free_argument().subs(subs),
            rule=f"|x - x'|^2 / L_>^2 by the law of cosines, free of cancellation near x = x' ({region})",
        )
    lemma = d.use("greens.log_series")
    ratios = {"free": Lless / Lgreater, "ring": _IMAGES[0], "post": _IMAGES[1]}
    # the Fourier series split term by term, and its three parts summed by the lemma
    at = {name: {t: ratio, x: delta} for name, ratio in ratios.items()}
    series = {name: lemma.lhs.subs(subs) for name, subs in at.items()}
    rest = _series(remainder * sp.cos(n * delta))
    parts = d.step(
        symmetric + _series(((free - post - ring) / (2 * sp.pi * n) + remainder) * sp.cos(n * delta)),
        symmetric + (series["free"] - series["post"] - series["ring"]) / (2 * sp.pi) + rest,
        rule="G in L_< and L_>: the n = 0 term and the split coefficients' series, summed term by term",
    )
    split = d.step(
        parts,
        closed_part() + rest,
        rule="greens.log_series sums the free-space series and those of the ring and post images (the "
        "images' ratios are below 1; the free-space one is too, or is 1 at L = L' with x != x'); what is left "
        "is the remainder's series",
        by=Check.BY_RESULT,
        using="greens.log_series",
        at=tuple(at.values()),
    )
    for image, name in zip(_IMAGES, ("ring", "post"), strict=True):
        polar = (image**n * sp.cos(n * delta)).subs({Lless: L, Lgreater: Lp, delta: theta - thetap})
        d.step(
            laplacian_polar(polar, r=L, phi=theta, evaluate=False),
            0,
            rule=f"each term of the {name} image's series is harmonic, so the summed logarithm is harmonic in "
            "the annulus (its pole lies outside)",
        )
    return d.result(
        G,
        split,
        symbols=_described(split),
        conditions=(
            ANNULUS,
            "the remainder's ratios are at most R_m/R_ring, so its series converges geometrically, also at x = x'",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_green("greens.remainder_coefficient", title="Fourier coefficients of the remainder, and their bound")
def remainder_coefficient_result(d: Derivation):
    # from the annulus Green's function itself (not from greens.image_split, whose series
    # was built from this coefficient): its n-th coefficient less the three logarithms' terms
    _, term = d.use("greens.annulus_green").rhs
    coefficient = sp.expand(term.subs(theta, thetap + delta) / sp.cos(n * delta))
    free, post, ring = (Lless / Lgreater) ** n, _IMAGES[1] ** n, _IMAGES[0] ** n
    remainder = remainder_coefficient()
    for region, subs in _REGIONS.items():
        d.step(
            (coefficient - (free - post - ring) / (2 * sp.pi * n)).subs(subs),
            remainder.subs(subs),
            rule=f"for {region}: the coefficient of cos n(theta - theta') in G less the free-space term and the "
            "images' terms (the three logarithms)",
            region=_CLOSED_REGIONS[region],
        )
    worst = {Lless: Rm, Lgreater: Rring}
    d.step(
        sp.Subs(_REMAINDER_RATIOS[0], tuple(worst), tuple(worst.values())),
        1 / _ratio,
        rule="its largest ratio, R_m^2 L_> / (R_ring^2 L_<), is R_m/R_ring at L_< = R_m, L_> = R_ring; the others "
        "are at most (R_m/R_ring)^2: |c_n| <= 2 (rho^-n + rho^-2n) / (2 pi n (1 - rho^-2n))",
    )
    return d.result(
        sp.Symbol("c_n"),
        remainder,
        symbols=_described(remainder),
        conditions=(ANNULUS, "n >= 1", "(L_<, L_>) = (min, max) of (L, L')"),
        verdict=Verdict.NOT_PRINTED,
        # in L_< and L_> it is each region's step: with L_< = min(L, L'), L_> = max(L, L')
        regions=Regions(_MINMAX, tuple(_CLOSED_REGIONS.values())),
    )


@_green(
    "greens.representation",
    title="Boundary-integral representation of the height in the annulus",
    label="bi-eq",
)
def representation(d: Derivation):
    h = h_fn(L, theta)
    on = {"post": (Rm, -1), "ring": (Rring, 1)}
    area = sp.Integral(
        G_fn(L, Lp, theta, thetap) * rho_fn(Lp, thetap) * Lp, (Lp, Rm, Rring), (thetap, 0, 2 * sp.pi)
    )
    boundary = sp.Symbol(r"\oint h \partial_n G \, ds")
    green = d.premise(
        h,
        area - boundary,
        rule="Green's second identity with -laplacian G = delta, G = 0 on the boundary and rho = -laplacian h; "
        "n is the normal pointing out of the annulus",
    )
    # the boundary is the two circles, both traced by theta'; a bound variable named phi, not
    # theta', so that the comparison below needs the integrals' variables renamed alike
    phi = sp.Symbol("phi", real=True)
    dG_at = {
        name: sp.Derivative(G_fn(L, Lp, theta, phi), Lp).subs(Lp, radius) for name, (radius, _) in on.items()
    }
    circles = d.premise(
        boundary,
        sp.Integral(
            sum(sign * radius * h_fn(radius, phi) * dG_at[name] for name, (radius, sign) in on.items()),
            (phi, 0, 2 * sp.pi),
        ),
        rule="the boundary of the annulus is the ring, where n points along +L' and ds = R_ring dtheta', and the "
        "post, where n points along -L' and ds = R_m dtheta'",
    )
    kernel = {}
    for name, (radius, sign) in on.items():
        dG = sp.Derivative(G_fn(L, Lp, theta, thetap), Lp).subs(Lp, radius)
        kernel[name] = -sign * radius * sp.Integral(h_fn(radius, thetap) * dG, (thetap, 0, 2 * sp.pi))
    derived = d.step(
        green.subs(boundary, circles),
        area + kernel["post"] + kernel["ring"],
        rule="the boundary integral put in and split circle by circle: +R_m on the post, -R_ring on the ring",
    )
    # Check the signs on harmonic data: only the n = 0 mode survives the theta' integral.
    zero = d.use("greens.annulus_green").rhs[0]
    d.step(
        sp.Integral(sp.cos(n * (theta - thetap)), (thetap, 0, 2 * sp.pi)),
        0,
        rule="the n >= 1 modes of G integrate to zero against boundary data constant in theta'",
        by=Check.INTEGRAL,
    )
    for data, name in ((sp.S.One, "h = 1"), (sp.log(L / Rm), "h = ln(L/R_m)")):
        terms = []
        for part, (radius, sign) in on.items():
            region = _REGIONS["L > L'"] if part == "post" else _REGIONS["L < L'"]
            dG = sp.diff(zero.subs(region), Lp).subs(Lp, radius)
            terms.append(-sign * radius * sp.Integral(data.subs(L, radius) * dG, (thetap, 0, 2 * sp.pi)))
        d.step(
            terms[0] + terms[1],
            data,
            rule=f"the representation reproduces the harmonic {name} (no source): +R_m on the post, -R_ring on the ring",
            by=Check.INTEGRAL,
        )
    printed = derived - 2 * kernel["post"] - 2 * kernel["ring"]
    return d.result(
        h,
        derived,
        symbols=_described(derived),
        conditions=(ANNULUS, "rho = -laplacian h (zero for the small-slope interface)"),
        printed=printed,
        printed_tex=_PRINTED_BI,
        verdict=Verdict.TYPO,
        differs_by=2 * kernel["post"] + 2 * kernel["ring"],
        reason="The two boundary integrals carry the wrong signs: with -laplacian G = delta and G = 0 on both "
        "circles, h = int G rho dA + R_m int h dG/dL'|_{R_m} dtheta' - R_ring int h dG/dL'|_{R_ring} dtheta'. "
        "As printed, a constant height h = 1 would be represented as -1.",
    )


# -- numeric functions ------------------------------------------------------------------------

_PAIR = (("Lless", Lless), ("Lgreater", Lgreater))
_RADII = (("Rm", Rm), ("Rring", Rring))
NUMERIC = (
    Numeric(
        "regular_closed",
        "greens.image_split",
        (*_PAIR, ("dtheta", delta), *_RADII),
        fix={_series(remainder_coefficient() * sp.cos(n * delta)): 0, **REGULARISE},
    ),
    Numeric(
        "green_closed",
        "greens.image_split",
        (*_PAIR, ("dtheta", delta), *_RADII),
        fix={_series(remainder_coefficient() * sp.cos(n * delta)): 0},
    ),
    Numeric("remainder_coefficient", "greens.remainder_coefficient", (("n", n), *_PAIR, *_RADII)),
)
