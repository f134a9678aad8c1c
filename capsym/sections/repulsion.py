"""Near-field repulsion: two parallel walls with pinned sinusoidal contact lines.

The model of the section: vertical walls at x = 0 and x = d, the interface z = h(x, y)
between them pinned at h(0, y) = A_1 cos(k y) and h(d, y) = A_2 cos(k_2 y + phi).  With
gravity the small-slope interface obeys (laplacian - 1/l_c^2) h = 0, and its energy per unit
wall length is gamma/2 times the wall-length average of the integral over 0 < x < d of
|grad h|^2 + h^2 / l_c^2 (surface and gravity; the second term vanishes as l_c -> oo).
Each Fourier mode of the contact lines continues across the strip on its own; the energy
is derived mode by mode, then for matched wavenumbers (k_2 = k: the modes of the two walls
interfere) and mismatched ones (k_2 != k: their cross term averages out along the walls).
Every final form is exponentially scaled (expm1, e^{-q d}), so that it neither cancels
near contact nor overflows far away, and is what the generated code evaluates.
"""

from functools import partial

import sympy as sp
from sympy.codegen.cfunctions import expm1

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, described

_near = partial(derivation, section=PAPER["near_field"])

X = sp.Symbol("x", real=True)
Y = sp.Symbol("y", real=True)
D = sp.Symbol("d", positive=True)
k, k2 = sp.symbols("k k_2", positive=True)
q, q1, q2 = sp.symbols("q q_1 q_2", positive=True)
lc = sp.Symbol("l_c", positive=True)
A1, A2 = sp.symbols("A_1 A_2", real=True)
Au, Bu = sp.symbols("A B", real=True)  # a mode's amplitudes on the two walls
phi = sp.Symbol("phi", real=True)
theta = sp.Symbol("theta", real=True)
W = sp.Symbol("W", positive=True)
FWALL = sp.Symbol("F_{wall}")
r0 = sp.Symbol("r_0", positive=True)
Cq = sp.Symbol("C", positive=True)
L = sp.Symbol("L", positive=True)
h = sp.Symbol("h")
E = sp.Symbol("E")
u = sp.Function("u")

_SYMBOLS = (
    Symbol(X, "distance from wall 1, across the strip", "m"),
    Symbol(Y, "distance along the walls", "m"),
    Symbol(D, "separation of the walls (gap between the particles' end faces)", "m"),
    Symbol(k, "wavenumber of wall 1's contact line (of both, when matched)", "1/m"),
    Symbol(k2, "wavenumber of wall 2's contact line", "1/m"),
    Symbol(q, "decay rate of a mode across the strip, sqrt(k^2 + 1/l_c^2)", "1/m"),
    Symbol(q1, "decay rate of wall 1's mode, sqrt(k^2 + 1/l_c^2)", "1/m"),
    Symbol(q2, "decay rate of wall 2's mode, sqrt(k_2^2 + 1/l_c^2)", "1/m"),
    Symbol(lc, "capillary length", "m"),
    Symbol(A1, "amplitude of wall 1's contact line", "m"),
    Symbol(A2, "amplitude of wall 2's contact line", "m"),
    Symbol(Au, "a mode's amplitude on wall 1", "m"),
    Symbol(Bu, "a mode's amplitude on wall 2", "m"),
    Symbol(phi, "phase of wall 2's contact line relative to wall 1's", "rad"),
    Symbol(theta, "phase of a mode along the walls", "rad"),
    Symbol(W, "length of the facing walls (the end faces' width)", "m"),
    Symbol(r0, "centre-to-centre distance of the particles at contact, r_12 = d + r_0", "m"),
    Symbol(Cq, "strength of the far-field attraction, 12 pi gamma a^4 h_1 h_2", "J m^3"),
)
WALLS = "two parallel vertical walls, contact lines pinned, small slopes"
LONG = "walls long compared with the wavelength (energies per unit wall length, averaged along it)"


def _symbols(*exprs):
    among = sp.Tuple(*exprs)
    return (*described(among=among), *(s for s in _SYMBOLS if s.symbol in among.free_symbols))


_X = sp.Symbol("X", positive=True)
#: exponentially scaled forms: no cancellation as X -> 0 (expm1) and no overflow as X -> oo
_LEMMAS = {
    "sinh": (sp.sinh(_X), -expm1(-2 * _X) / (2 * sp.exp(-_X))),
    "tanh_half": (sp.tanh(_X / 2), -expm1(-_X) / (1 + sp.exp(-_X))),
    "cosh_half": (sp.cosh(_X / 2), (1 + sp.exp(-_X)) / (2 * sp.exp(-_X / 2))),
    "coth": (sp.coth(_X), (1 + sp.exp(-2 * _X)) / -expm1(-2 * _X)),
    "one_minus_t2": (1 - sp.exp(-2 * _X), -expm1(-2 * _X)),
    "t_minus_one": (sp.exp(-_X) - 1, expm1(-_X)),
    "coth_minus_one": (sp.coth(_X) - 1, 2 * sp.exp(-2 * _X) / (1 - sp.exp(-2 * _X))),
    "csch": (1 / sp.sinh(_X), 2 * sp.exp(-_X) / (1 - sp.exp(-2 * _X))),
}
#: the same quantities through a hyperbolic form, where the checker needs the bridge
_VIA = {
    "one_minus_t2": 2 * sp.exp(-_X) * sp.sinh(_X),
    "t_minus_one": -2 * sp.exp(-_X / 2) * sp.sinh(_X / 2),
}


def _scaled(d: Derivation, expr: sp.Expr, uses) -> sp.Expr:
    """Rewrite ``expr`` in exponentially scaled form: each lemma of ``uses`` (name, rate) is
    proved for a generic X, and then substituted with X = rate * d."""
    placeholders = {}
    for name, rate in uses:
        plain, scaled = _LEMMAS[name]
        if name in _VIA:
            d.step(plain, _VIA[name], rule=f"{plain} = {_VIA[name]}")
            d.step(_VIA[name], scaled, rule=f"exponentially scaled: {_VIA[name]} = {scaled} for X > 0")
        else:
            d.step(plain, scaled, rule=f"exponentially scaled: {plain} = {scaled} for X > 0")
        mark = sp.Symbol(f"P_{{{name},{rate}}}")
        replaced = expr.subs(plain.subs(_X, rate * D), mark)
        if replaced == expr:
            raise ValueError(f"{plain} at X = {rate} d does not occur in {expr}")
        expr = replaced
        placeholders[mark] = scaled.subs(_X, rate * D)
    value = expr.subs(placeholders)
    return d.step(
        sp.Subs(expr, tuple(placeholders), tuple(placeholders.values())),
        value,
        rule="substitute the scaled forms just proved",
    )


def _mode_field(A, B, rate):
    return (A * sp.sinh(rate * (D - X)) + B * sp.sinh(rate * X)) / sp.sinh(rate * D)


@_near("repulsion.mode", title="One mode of the interface between the walls")
def mode(d: Derivation):
    d.premise(
        sp.Derivative(h, X, 2) + sp.Derivative(h, Y, 2) - h / lc**2,
        0,
        rule="small-slope Young-Laplace with gravity: the pressure jump is rho g h, and l_c^2 = gamma / (rho g)",
    )
    field = u(X) * sp.cos(k * Y + theta)
    d.step(
        sp.diff(field, X, 2) + sp.diff(field, Y, 2) - field / lc**2,
        (sp.diff(u(X), X, 2) - (k**2 + 1 / lc**2) * u(X)) * sp.cos(k * Y + theta),
        rule="a contact-line mode cos(k y + theta) continues across the strip as u(x) cos(k y + theta)",
    )
    d.premise(q, sp.sqrt(k**2 + 1 / lc**2), rule="so u'' = q^2 u, with q the mode's decay rate")
    profile = _mode_field(Au, Bu, q)
    d.step(
        sp.diff(profile, X, 2) - q**2 * profile,
        0,
        rule="u = [A sinh q(d - x) + B sinh qx] / sinh qd solves it",
    )
    d.step(profile.subs(X, 0), Au, rule="u(0) = A: pinned on wall 1")
    d.step(profile.subs(X, D), Bu, rule="u(d) = B: pinned on wall 2")
    c1, c2 = sp.symbols("c_1 c_2")
    general = c1 * sp.exp(q * X) + c2 * sp.exp(-q * X)
    ends = sp.solve([general.subs(X, 0) - Au, general.subs(X, D) - Bu], [c1, c2], dict=True)[0]
    d.step(
        sp.Subs(general, (c1, c2), (ends[c1], ends[c2])),
        profile,
        rule="it is the general solution c_1 e^{qx} + c_2 e^{-qx} with u(0) = A and u(d) = B",
    )
    return d.result(
        u(X),
        profile,
        symbols=_symbols(profile),
        conditions=(WALLS, "one mode cos(k y + theta) on each wall"),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.mode_energy", title="The energy of one mode per unit wall length")
def mode_energy(d: Derivation):
    profile = d.use("repulsion.mode").rhs
    U, Up = sp.symbols("u u'", real=True)
    wavelength = 2 * sp.pi / k
    c = sp.cos(k * Y + theta)
    s = -k * sp.sin(k * Y + theta)  # d/dy of cos(k y + theta), per unit u
    d.premise(
        E,
        sp.Symbol(r"\frac{\gamma}{2}\langle\int_0^d |\nabla h|^2 + h^2/l_c^2\,\mathrm{d}x\rangle_y"),
        rule="surface energy to second order in the slopes, plus the gravitational energy, per unit wall "
        "length (the angle brackets: the average along the walls)",
    )
    d.step(
        sp.Integral((Up * c) ** 2 + (U * s) ** 2 + (U * c) ** 2 / lc**2, (Y, 0, wavelength)) / wavelength,
        (Up**2 + (k**2 + 1 / lc**2) * U**2) / 2,
        rule="average over a wavelength: cos^2 and sin^2 average to 1/2; this is (u'^2 + q^2 u^2) / 2",
        by=Check.INTEGRAL,
    )
    slope = sp.diff(profile, X)
    d.step(
        slope**2 + q**2 * profile**2,
        sp.diff(profile * slope, X),
        rule="u'^2 + q^2 u^2 = (u u')' because u'' = q^2 u",
    )
    ends = (profile * slope).subs(X, D) - (profile * slope).subs(X, 0)
    d.step(
        sp.Integral(sp.diff(profile * slope, X), (X, 0, D)),
        ends,
        rule="integrate across the strip",
        by=Check.INTEGRAL,
    )
    energy = GAMMA * q / 4 * ((Au**2 + Bu**2) * sp.coth(q * D) - 2 * Au * Bu / sp.sinh(q * D))
    d.step(GAMMA / 4 * ends, energy, rule="E = (gamma/4) [u u']_0^d")
    return d.result(
        E,
        energy,
        symbols=_symbols(energy),
        conditions=(WALLS, "one mode, amplitude A on wall 1 and B on wall 2"),
        verdict=Verdict.NOT_PRINTED,
    )


def _plain_matched(d: Derivation, single: sp.Expr) -> sp.Expr:
    """The matched energy as the sum of a cosine and a sine mode, in coth and 1/sinh."""
    total = single.subs({Au: A1, Bu: A2 * sp.cos(phi)}) + single.subs({Au: 0, Bu: -A2 * sp.sin(phi)})
    return d.step(
        total,
        GAMMA * q / 4 * ((A1**2 + A2**2) * sp.coth(q * D) - 2 * A1 * A2 * sp.cos(phi) / sp.sinh(q * D)),
        rule="add the two modes' energies (the mode energy with A = A_1, B = A_2 cos phi and A = 0, "
        "B = -A_2 sin phi)",
    )


def _plain_mismatched(d: Derivation, single: sp.Expr) -> sp.Expr:
    energy = single.subs({Au: A1, Bu: 0, q: q1}) + single.subs({Au: 0, Bu: A2, q: q2})
    return d.step(
        energy,
        GAMMA / 4 * (A1**2 * q1 * sp.coth(q1 * D) + A2**2 * q2 * sp.coth(q2 * D)),
        rule="the two modes, each pinned on its own wall and at zero height on the other",
    )


@_near("repulsion.energy", title="Matched wavelengths: the energy per unit wall length")
def matched_energy(d: Derivation):
    single = d.use("repulsion.mode_energy").rhs
    U1, U2, V1, V2 = sp.symbols("u_c u_s u_c' u_s'", real=True)
    c, s = sp.cos(k * Y), sp.sin(k * Y)
    d.premise(
        h.subs(X, D),
        A2 * sp.cos(k * Y + phi),
        rule="wall 2's contact line, = A_2 cos(phi) cos ky - A_2 sin(phi) sin ky: a cosine mode "
        "(amplitudes A_1 and A_2 cos phi) and a sine mode (0 and -A_2 sin phi)",
    )
    wavelength = 2 * sp.pi / k
    field_x = V1 * c + V2 * s
    field_y = k * (-U1 * s + U2 * c)
    d.step(
        sp.Integral(field_x**2 + field_y**2 + (U1 * c + U2 * s) ** 2 / lc**2, (Y, 0, wavelength))
        / wavelength,
        (V1**2 + (k**2 + 1 / lc**2) * U1**2) / 2 + (V2**2 + (k**2 + 1 / lc**2) * U2**2) / 2,
        rule="h = u_c(x) cos ky + u_s(x) sin ky: the cross terms, all proportional to sin ky cos ky, average "
        "to zero over a wavelength, so the two modes' energies add",
        by=Check.INTEGRAL,
    )
    plain = _plain_matched(d, single)
    mismatch = (A1 - A2) ** 2 + 4 * A1 * A2 * sp.sin(phi / 2) ** 2
    x = q * D
    stable = GAMMA * q / 4 * (mismatch / sp.sinh(x) + (A1**2 + A2**2) * sp.tanh(x / 2))
    d.step(
        plain,
        stable,
        rule="(A_1^2 + A_2^2) cosh x - 2 A_1 A_2 cos phi = (A_1 - A_2)^2 + 4 A_1 A_2 sin^2(phi/2) + 2 (A_1^2 + A_2^2) "
        "sinh^2(x/2): for A_1 A_2 >= 0 a sum of terms that are never negative, so nothing cancels",
    )
    scaled = _scaled(d, stable, [("sinh", q), ("tanh_half", q)])
    return d.result(
        E,
        scaled,
        symbols=_symbols(scaled),
        conditions=(
            WALLS,
            LONG,
            "matched wavenumbers k_2 = k; for A_1 A_2 < 0 replace A_2 by -A_2 and phi by phi + pi",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.mismatched_energy", title="Mismatched wavelengths: the energy per unit wall length")
def mismatched_energy(d: Derivation):
    single = d.use("repulsion.mode_energy").rhs
    w = sp.Symbol("w", positive=True)
    c0 = sp.Symbol("c", real=True)
    d.step(
        sp.cos(k * Y) * sp.cos(k2 * Y + phi),
        (sp.cos((k - k2) * Y - phi) + sp.cos((k + k2) * Y + phi)) / 2,
        rule="the cross terms of |grad h|^2 + h^2/l_c^2 hold cos ky cos(k_2 y + phi) and sin ky sin(k_2 y + phi): "
        "each a sum of two cosines of wavenumber |k - k_2| and k + k_2, both non-zero when k_2 != k",
    )
    d.step(
        sp.sin(k * Y) * sp.sin(k2 * Y + phi),
        (sp.cos((k - k2) * Y - phi) - sp.cos((k + k2) * Y + phi)) / 2,
        rule="likewise",
    )
    mean = d.step(
        sp.Integral(sp.cos(w * Y + c0), (Y, 0, L)) / L,
        (sp.sin(w * L + c0) - sp.sin(c0)) / (w * L),
        rule="the average of cos(w y + c) over a wall of length L, w > 0; it is at most 2 / (w L) in magnitude",
        by=Check.INTEGRAL,
    )
    d.step(
        sp.Limit(mean, L, sp.oo), 0, rule="so the cross terms average out along long walls, L |k - k_2| >> 1"
    )
    plain = _plain_mismatched(d, single)
    scaled = _scaled(d, plain, [("coth", q1), ("coth", q2)])
    return d.result(
        E,
        scaled,
        symbols=_symbols(scaled),
        conditions=(
            WALLS,
            LONG,
            "k_2 != k with L |k - k_2| >> 1 (on walls of length L the neglected cross term is O(1 / (L |k - k_2|)))",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


def _mismatch(a1, a2, phase):
    """A_1^2 + A_2^2 - 2 A_1 A_2 cos phi as terms that are never negative for A_1 A_2 >= 0."""
    return (a1 - a2) ** 2 + 4 * a1 * a2 * sp.sin(phase / 2) ** 2


@_near("repulsion.force", title="Matched wavelengths: the force per unit wall length")
def matched_force(d: Derivation):
    d.use("repulsion.energy")
    energy = _plain_matched(d, d.use("repulsion.mode_energy").rhs)
    x = q * D
    S = A1**2 + A2**2
    plain = d.step(
        -sp.diff(energy, D),
        GAMMA * q**2 / 4 * (S - 2 * A1 * A2 * sp.cos(phi) * sp.cosh(x)) / sp.sinh(x) ** 2,
        rule="F = -dE/dd, positive when the walls repel",
    )
    stable = (
        GAMMA
        * q**2
        / 4
        * (_mismatch(A1, A2, phi) / sp.sinh(x) ** 2 - A1 * A2 * sp.cos(phi) / sp.cosh(x / 2) ** 2)
    )
    d.step(
        plain,
        stable,
        rule="cosh x = 1 + 2 sinh^2(x/2) and sinh x = 2 sinh(x/2) cosh(x/2): a repulsion that never changes "
        "sign less an attraction A_1 A_2 cos phi",
    )
    scaled = _scaled(d, stable, [("sinh", q), ("cosh_half", q)])
    return d.result(
        sp.Symbol("F"),
        scaled,
        symbols=_symbols(scaled),
        conditions=(WALLS, LONG, "matched wavenumbers k_2 = k"),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.mismatched_force", title="Mismatched wavelengths: the force per unit wall length")
def mismatched_force(d: Derivation):
    d.use("repulsion.mismatched_energy")
    energy = _plain_mismatched(d, d.use("repulsion.mode_energy").rhs)
    plain = d.step(
        -sp.diff(energy, D),
        GAMMA / 4 * (A1**2 * q1**2 / sp.sinh(q1 * D) ** 2 + A2**2 * q2**2 / sp.sinh(q2 * D) ** 2),
        rule="F = -dE/dd",
    )
    scaled = _scaled(d, plain, [("sinh", q1), ("sinh", q2)])
    return d.result(
        sp.Symbol("F"),
        scaled,
        symbols=_symbols(scaled),
        conditions=(WALLS, LONG, "k_2 != k, L |k - k_2| >> 1"),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.interaction", title="Matched wavelengths: the part of the energy that depends on d")
def matched_interaction(d: Derivation):
    d.use("repulsion.energy")
    energy = _plain_matched(d, d.use("repulsion.mode_energy").rhs)
    x = q * D
    S = A1**2 + A2**2
    far = d.step(
        sp.Limit(energy, D, sp.oo), GAMMA * q * S / 4, rule="far apart each wall carries its own mode"
    )
    t = sp.exp(-x)
    grouped = d.step(
        energy - far,
        GAMMA * q / 4 * (S * (sp.coth(x) - 1) - 2 * A1 * A2 * sp.cos(phi) / sp.sinh(x)),
        rule="Delta E = E(d) - E(oo)",
    )
    in_t = _scaled(d, grouped, [("coth_minus_one", q), ("csch", q)])
    value = GAMMA * q / 2 * t * (S * t - 2 * A1 * A2 * sp.cos(phi)) / (1 - t**2)
    d.step(in_t, value, rule="gather the terms over 1 - e^{-2qd}")
    return d.result(
        sp.Symbol(r"\Delta E"),
        value,
        symbols=_symbols(value),
        conditions=(WALLS, LONG, "matched wavenumbers k_2 = k", "the form evaluated for q d >= 1"),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.interaction_near", title="Matched wavelengths: the d-dependent energy, form for q d < 1")
def matched_interaction_near(d: Derivation):
    value = d.use("repulsion.interaction").rhs
    x = q * D
    S = A1**2 + A2**2
    t = sp.exp(-x)
    regrouped = GAMMA * q / 2 * t * (_mismatch(A1, A2, phi) + S * (t - 1)) / (1 - t**2)
    d.step(
        value,
        regrouped,
        rule="S e^{-x} - 2 A_1 A_2 cos phi = (A_1^2 + A_2^2 - 2 A_1 A_2 cos phi) + S (e^{-x} - 1): this form does "
        "not cancel as x -> 0 for nearly matched lines (the first cancels there; this one as x -> oo when "
        "cos phi -> 0, so the generated code takes each where it is stable)",
    )
    near = _scaled(d, regrouped, [("t_minus_one", q), ("one_minus_t2", q)])
    return d.result(
        sp.Symbol(r"\Delta E"),
        near,
        symbols=_symbols(near),
        conditions=(WALLS, LONG, "matched wavenumbers k_2 = k", "the form evaluated for q d < 1"),
        verdict=Verdict.NOT_PRINTED,
    )


@_near(
    "repulsion.mismatched_interaction",
    title="Mismatched wavelengths: the part of the energy that depends on d",
)
def mismatched_interaction(d: Derivation):
    d.use("repulsion.mismatched_energy")
    energy = _plain_mismatched(d, d.use("repulsion.mode_energy").rhs)
    far = d.step(
        sp.Limit(energy, D, sp.oo),
        GAMMA / 4 * (A1**2 * q1 + A2**2 * q2),
        rule="each wall's own mode, far apart",
    )
    grouped = d.step(
        energy - far,
        GAMMA / 4 * (A1**2 * q1 * (sp.coth(q1 * D) - 1) + A2**2 * q2 * (sp.coth(q2 * D) - 1)),
        rule="Delta E = E(d) - E(oo): two terms that are never negative",
    )
    value = _scaled(d, grouped, [("coth_minus_one", q1), ("coth_minus_one", q2)])
    scaled = _scaled(d, value, [("one_minus_t2", q1), ("one_minus_t2", q2)])
    return d.result(
        sp.Symbol(r"\Delta E"),
        scaled,
        symbols=_symbols(scaled),
        conditions=(WALLS, LONG, "k_2 != k, L |k - k_2| >> 1"),
        verdict=Verdict.NOT_PRINTED,
    )


# -- the limits kd << 1 and kd >> 1 ----------------------------------------------------------


@_near("repulsion.contact_limit", title="Near contact, q d << 1: the energy")
def contact_limit(d: Derivation):
    d.use("repulsion.energy")
    matched = _plain_matched(d, d.use("repulsion.mode_energy").rhs)
    S = A1**2 + A2**2
    series = (
        GAMMA * (S - 2 * A1 * A2 * sp.cos(phi)) / (4 * D)
        + GAMMA * q**2 * D * (S + A1 * A2 * sp.cos(phi)) / 12
    )
    d.step(
        matched,
        series,
        rule="coth x = 1/x + x/3 + O(x^3), 1/sinh x = 1/x - x/6 + O(x^3)",
        by=Check.SERIES,
        order=(D, 3),
    )
    d.use("repulsion.mismatched_energy")
    mismatched = _plain_mismatched(d, d.use("repulsion.mode_energy").rhs)
    d.step(
        mismatched,
        GAMMA * S / (4 * D) + GAMMA * D * (A1**2 * q1**2 + A2**2 * q2**2) / 12,
        rule="and for k_2 != k: each wall's mode as if the other wall were flat",
        by=Check.SERIES,
        order=(D, 3),
    )
    return d.result(
        E,
        series,
        symbols=_symbols(series),
        conditions=(WALLS, LONG, "matched wavenumbers", "q d << 1: the remainder is O(q^4 d^3)"),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.far_limit", title="Far apart, q d >> 1: the d-dependent energy")
def far_limit(d: Derivation):
    value = d.use("repulsion.interaction").rhs
    t = sp.Symbol("t", positive=True)
    S = A1**2 + A2**2
    in_t = value.subs(sp.exp(-q * D), t)
    if in_t.has(D):
        raise ValueError("the interaction is not a function of e^{-qd} alone")
    leading = -GAMMA * q * A1 * A2 * sp.cos(phi) * t + GAMMA * q * S / 2 * t**2
    d.step(
        in_t,
        leading,
        rule="in t = e^{-qd}: t (S t - 2 A_1 A_2 cos phi) / (1 - t^2) to O(t^3)",
        by=Check.SERIES,
        order=(t, 3),
    )
    far = d.step(
        sp.Subs(leading, t, sp.exp(-q * D)),
        -GAMMA * q * A1 * A2 * sp.cos(phi) * sp.exp(-q * D) + GAMMA * q * S / 2 * sp.exp(-2 * q * D),
        rule="back to t = e^{-qd}",
    )
    return d.result(
        sp.Symbol(r"\Delta E"),
        far,
        symbols=_symbols(far),
        conditions=(WALLS, LONG, "matched wavenumbers", "q d >> 1: the remainder is O(e^{-3qd})"),
        verdict=Verdict.NOT_PRINTED,
    )


# -- what the section says --------------------------------------------------------------------

_A = sp.Symbol("A", positive=True)
_B1, _B2 = sp.symbols("A_1 A_2", real=True, nonzero=True)
_AMPLITUDES = (
    Symbol(_A, "amplitude of both contact lines", "m"),
    Symbol(_B1, "amplitude of wall 1's contact line (non-zero)", "m"),
    Symbol(_B2, "amplitude of wall 2's contact line (non-zero)", "m"),
)


def _sign_symbols(expr):
    return (*_symbols(expr), *(s for s in _AMPLITUDES if s.symbol in expr.free_symbols))


@_near(
    "repulsion.pinned_energy", title="With pinned contact lines the energy is gamma times the interface area"
)
def pinned_energy(d: Derivation):
    S_LV, A_SL, A_SV = sp.symbols("S_LV A_SL A_SV", positive=True)
    g_SL, g_SV = sp.symbols("gamma_SL gamma_SV", positive=True)
    d.premise(
        E,
        GAMMA * S_LV + g_SL * A_SL + g_SV * A_SV,
        rule="the surface energies of the liquid-vapour, solid-liquid and solid-vapour interfaces",
    )
    d.premise(
        sp.Derivative(g_SL * A_SL + g_SV * A_SV, D),
        0,
        rule="pinned contact lines do not move on the particles, so their wetted areas, and the wetting "
        "energies, do not change as the particles approach: they are the reference energy",
    )
    slope2 = sp.Symbol(r"|\nabla h|^2", positive=True)
    eps = sp.Symbol("epsilon", positive=True)
    d.step(
        sp.sqrt(1 + eps**2 * slope2),
        1 + eps**2 * slope2 / 2,
        rule="the area element of z = eps h(x, y): gamma S_LV = gamma (projected area) + (gamma/2) integral "
        "|grad h|^2 to second order in the slopes; the projected area is fixed (what the strip between the "
        "particles loses, the interface outside gains), so the d-dependent energy is the wall energy",
        by=Check.SERIES,
        order=(eps, 4),
    )
    energy = d.step(
        sp.Add(GAMMA * S_LV + g_SL * A_SL + g_SV * A_SV, -(g_SL * A_SL + g_SV * A_SV), evaluate=False),
        GAMMA * S_LV,
        rule="less the constant wetting energies, the energy is gamma S_LV",
    )
    return d.result(
        E,
        energy,
        symbols=(*described(among=GAMMA), Symbol(S_LV, "area of the liquid-vapour interface", "m^2")),
        conditions=(
            "pinned contact lines",
            "up to the constant wetting energies",
            "gravity neglected (l_c -> oo)",
        ),
        printed=GAMMA * S_LV,
        printed_tex=r"\text{the pair interaction energy $E$ is given by $E=\gamma S_{LV}$}",
        verdict=Verdict.AGREES,
    )


@_near("repulsion.identical_walls", title="Identical contact lines in phase attract at every separation")
def identical_walls(d: Derivation):
    force = d.use("repulsion.force").rhs.subs({A1: _A, A2: _A, phi: 0})
    simple = d.step(
        force, -GAMMA * q**2 * _A**2 / (4 * sp.cosh(q * D / 2) ** 2), rule="A_1 = A_2 = A, phi = 0"
    )
    gain = d.use("repulsion.interaction").rhs.subs({A1: _A, A2: _A, phi: 0})
    d.step(gain, -GAMMA * q * _A**2 / (sp.exp(q * D) + 1), rule="the d-dependent energy falls monotonically")
    d.step(
        sp.Limit(-GAMMA * q * _A**2 / (sp.exp(q * D) + 1), D, 0),
        -GAMMA * q * _A**2 / 2,
        rule="to -gamma q A^2 / 2 per unit length at contact, where the interface between the walls vanishes",
    )
    sign = d.step(
        sp.sign(simple, evaluate=False),
        sp.Integer(-1),
        rule="gamma, q, A^2 and cosh^2 are positive: the force is negative, an attraction",
    )
    return d.result(
        sp.Symbol(r"\operatorname{sign} F"),
        sign,
        symbols=_sign_symbols(simple),
        conditions=(WALLS, LONG, "identical contact lines in phase"),
        printed=sp.Integer(-1),
        printed_tex=r"\text{identical microparticles with features in phase attract each other}",
        verdict=Verdict.AGREES,
    )


@_near("repulsion.mismatched_walls", title="Walls of different wavelengths repel at every separation")
def mismatched_walls(d: Derivation):
    force = d.use("repulsion.mismatched_force").rhs.subs({A1: _B1, A2: _B2})
    squares = GAMMA / 4 * ((_B1 * q1 / sp.sinh(q1 * D)) ** 2 + (_B2 * q2 / sp.sinh(q2 * D)) ** 2)
    d.step(force, squares, rule="the force is a sum of squares")
    sign = d.step(
        sp.sign(squares, evaluate=False),
        sp.Integer(1),
        rule="a sum of squares of non-zero terms is positive: a repulsion",
    )
    return d.result(
        sp.Symbol(r"\operatorname{sign} F"),
        sign,
        symbols=_sign_symbols(squares),
        conditions=(WALLS, LONG, "k_2 != k, L |k - k_2| >> 1", "whatever the amplitudes and phase"),
        printed=sp.Integer(1),
        printed_tex=r"\text{microparticles with different wavelengths, under certain conditions, repel each other in the near-field}",
        verdict=Verdict.AGREES,
    )


@_near(
    "repulsion.repulsive_range",
    title="Matched wavelengths, unequal lines: the separation inside which they repel",
)
def repulsive_range(d: Derivation):
    d.use("repulsion.force")
    energy = _plain_matched(d, d.use("repulsion.mode_energy").rhs)
    S = A1**2 + A2**2
    z = sp.Symbol("z", positive=True)
    ratio = S / (2 * A1 * A2 * sp.cos(phi))
    plain = GAMMA * q**2 / 4 * (S - 2 * A1 * A2 * sp.cos(phi) * sp.cosh(q * D)) / sp.sinh(q * D) ** 2
    d.step(-sp.diff(energy, D), plain, rule="the force, F = -dE/dd, as in repulsion.force")
    root = sp.acosh(ratio)
    d.step(
        plain.subs(D, sp.acosh(z) / q).subs(z, ratio),
        0,
        rule="F vanishes where cosh(q d) = (A_1^2 + A_2^2) / (2 A_1 A_2 cos phi), which is >= 1 when A_1 A_2 cos phi > 0: "
        "repulsion inside, attraction outside; for A_1 A_2 cos phi <= 0 the walls repel at every separation",
    )
    d.solve(
        sp.Eq(S - 2 * A1 * A2 * sp.cos(phi) * sp.cosh(sp.Symbol("q d_*")), 0),
        sp.Symbol("q d_*"),
        rule="the root on the positive branch of arccosh: the numerator of F vanishes there",
        solution=root,
    )
    d.step(root.subs({A2: A1, phi: 0}), 0, rule="identical lines in phase: no repulsive range")
    ratio_r = sp.Symbol("rho", positive=True)
    d.step(
        sp.cosh(sp.log(ratio_r)),
        (ratio_r**2 + 1) / (2 * ratio_r),
        rule="in phase, A_1 / A_2 = rho: q d_* = |ln rho|, since cosh ln rho = (rho + 1/rho) / 2",
    )
    return d.result(
        sp.Symbol("q d_*"),
        root,
        symbols=_symbols(root),
        conditions=(WALLS, LONG, "matched wavenumbers, A_1 A_2 cos phi > 0"),
        printed=sp.oo,
        printed_tex=r"\text{the interfacial area increases unless the sinusoidal contact lines are of identical amplitude and wavelength and are in phase}",
        verdict=Verdict.SUBTLE,
        reason="On approach the area increases, i.e. the walls repel, at every separation only when the wavelengths "
        "differ or A_1 A_2 cos phi <= 0. Lines of equal wavelength that differ only in amplitude, or in phase by "
        "less than pi/2, attract while q d > arccosh((A_1^2 + A_2^2) / (2 A_1 A_2 cos phi)) (in phase: q d > |ln(A_1/A_2)|) "
        "and repel only inside it: the wall pair has an equilibrium gap of its own, with no far-field attraction.",
    )


@_near("repulsion.normalisation", title="The energy scale: quadratic in the amplitude")
def normalisation(d: Derivation):
    energy = d.use("repulsion.energy").rhs
    lam = sp.Symbol("lambda", positive=True)
    d.step(
        energy.subs({A1: lam * A1, A2: lam * A2}),
        lam**2 * energy,
        rule="E is homogeneous of degree two in the amplitudes",
    )
    mismatched = d.use("repulsion.mismatched_energy").rhs
    d.step(
        mismatched.subs({A1: lam * A1, A2: lam * A2}),
        lam**2 * mismatched,
        rule="and so for mismatched wavelengths",
    )
    # the scale is a choice, recorded as a definition: what is checked is that it is the one
    # that makes E / E_scale free of the amplitudes' common size (which gamma A, as printed,
    # would not: that step would fail)
    E_scale = sp.Symbol("E_{scale}", positive=True)
    scale = d.define(
        E_scale,
        GAMMA * _A**2,
        rule="the energy scale: gamma A^2, with A the size of the contact lines' amplitudes",
    )
    size = {A1: lam * A1, A2: lam * A2, _A: lam * _A}
    for name, e in (("matched", energy), ("mismatched", mismatched)):
        d.step(
            sp.Subs(e / scale, tuple(size), tuple(size.values())),
            e / scale,
            rule=f"so E / E_scale ({name} wavelengths) is unchanged when the amplitudes, and A with them, are "
            "scaled together: it depends on their ratios, the wavenumbers and d alone",
        )
    A_2 = sp.Symbol("A_2")
    value = GAMMA * _A**2
    return d.result(
        E_scale,
        value,
        symbols=(*described(among=value), Symbol(_A, "amplitude of the contact lines", "m")),
        conditions=(WALLS, "small slopes, k A << 1: exactly quadratic"),
        printed=GAMMA * A_2,
        printed_tex=r"\text{we normalize the capillary energy by $\gamma A_2$}",
        verdict=Verdict.TYPO,
        agrees_when={A_2: _A**2},
        reason="gamma A_2 should read gamma A^2 (the energy is exactly quadratic in the amplitudes at small slope; "
        "per unit wall length E / (gamma A^2) is k times a function of k d alone). With distances in units of A "
        "and forces of gamma A, as printed, the normalised curves still depend on k A: the length that sets the "
        "decay is the wavelength, 1/q, not the amplitude.",
    )


# -- the equilibrium gap ----------------------------------------------------------------------


@_near("repulsion.balance", title="The gap where the near-field repulsion balances the far-field attraction")
def balance(d: Derivation):
    from capsym.sections._common import A as radius
    from capsym.sections.reflections import alpha1, alpha2, h1, h2, r12

    pair = d.use("reflections.pair_energy").rhs
    d.step(
        pair.subs({alpha1: 0, alpha2: 0, r12: D + r0}),
        -(12 * sp.pi * GAMMA * radius**4 * h1 * h2) / (D + r0) ** 4,
        rule="the far-field pair energy, mirror symmetric (alpha_1 = alpha_2 = 0), at r_12 = d + r_0: -C / r_12^4 "
        "with C = 12 pi gamma a^4 h_1 h_2",
    )
    d.premise(
        sp.Symbol(r"E_{tot}"),
        W * sp.Symbol(r"\Delta E_{wall}(d)") - Cq / (D + r0) ** 4,
        rule="model: the facing end faces of length W are the walls (their d-dependent energy per unit length "
        "times W); the rest of each particle acts only through its far-field quadrupole; the two add",
    )
    pull = d.step(
        sp.Derivative(-Cq / (D + r0) ** 4, D),
        4 * Cq / (D + r0) ** 5,
        rule="the attraction's strength, d/dd of -C/(d + r_0)^4 (its force is minus this), which the "
        "walls' repulsion balances",
    )
    return d.result(
        W * FWALL,
        pull,
        symbols=(*_symbols(pull), Symbol(FWALL, "repulsion per unit wall length (repulsion.force)", "N/m")),
        conditions=(
            "end-to-end, mirror-symmetric pair: walls of length W at gap d, quadrupoles at r_12 = d + r_0",
            "stable where W F_wall - 4C/(d + r_0)^5 falls through zero as d grows",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.gap_contact", title="The equilibrium gap when it is small, q d << 1")
def gap_contact(d: Derivation):
    d.use("repulsion.balance")
    d.use("repulsion.force")
    matched = -sp.diff(_plain_matched(d, d.use("repulsion.mode_energy").rhs), D)
    mismatch = A1**2 + A2**2 - 2 * A1 * A2 * sp.cos(phi)
    d.step(
        D**2 * matched,
        GAMMA * mismatch / 4,
        rule="near contact (q d << 1): d^2 F = gamma (A_1^2 + A_2^2 - 2 A_1 A_2 cos phi) / 4 + O(d^2)",
        by=Check.SERIES,
        order=(D, 2),
    )
    gap = d.solve(
        sp.Eq(W * GAMMA * mismatch / (4 * D**2), 4 * Cq / r0**5),
        D,
        rule="q d << 1 and d << r_0: the positive root",
        solution=sp.sqrt(GAMMA * W * mismatch * r0**5 / (16 * Cq)),
    )
    return d.result(
        D,
        gap,
        symbols=_symbols(gap),
        conditions=(
            "matched wavenumbers (for k_2 != k put phi = pi/2: A_1^2 + A_2^2)",
            "q d << 1 and d << r_0",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_near("repulsion.gap_far", title="The equilibrium gap when it is large, q d >> 1")
def gap_far(d: Derivation):
    d.use("repulsion.balance")
    t = sp.Symbol("t", positive=True)
    d.use("repulsion.mismatched_force")
    one = GAMMA / 4 * A1**2 * q1**2 / sp.sinh(q1 * D) ** 2
    in_exp = d.step(
        one,
        GAMMA * A1**2 * q1**2 * sp.exp(-2 * q1 * D) / (1 - sp.exp(-2 * q1 * D)) ** 2,
        rule="wall 1's term of the mismatched force, in e^{-q_1 d}",
    )
    d.step(
        in_exp.subs(sp.exp(-2 * q1 * D), t**2),
        GAMMA * A1**2 * q1**2 * t**2,
        rule="far apart, in t = e^{-q_1 d}",
        by=Check.SERIES,
        order=(t, 4),
    )
    gap = d.solve(
        sp.Eq(W * GAMMA * A1**2 * q1**2 * sp.exp(-2 * q1 * D), 4 * Cq / r0**5),
        D,
        rule="q_1 d >> 1 and d << r_0: the root",
        solution=sp.log(GAMMA * W * A1**2 * q1**2 * r0**5 / (4 * Cq)) / (2 * q1),
    )
    return d.result(
        D,
        gap,
        symbols=_symbols(gap),
        conditions=(
            "mismatched wavelengths, wall 1's mode the slower (q_1 < q_2), so it dominates far apart",
            "q_1 d >> 1 and d << r_0; relative error O(e^{-2 q_1 d}, e^{-2 (q_2 - q_1) d}, d / r_0)",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


# -- numeric functions ------------------------------------------------------------------------

# the phase enters as s = sin(phi/2) in the mismatch, which never cancels, and as c = cos phi in
# the attraction, each computed from phi to full precision (1 - 2 s^2 would lose cos phi near pi/2);
# for amplitudes of opposite sign the caller passes cos(phi/2), -cos phi and -A_2
S_HALF = sp.Symbol("s", real=True)
C_PHI = sp.Symbol("c", real=True)
_M = (("d", D), ("q", q), ("A1", A1), ("A2", A2), ("s", S_HALF), ("c", C_PHI), ("gamma", GAMMA))
_HALF = {sp.sin(phi / 2): S_HALF, sp.cos(phi): C_PHI}
_U = (("d", D), ("q1", q1), ("q2", q2), ("A1", A1), ("A2", A2), ("gamma", GAMMA))
NUMERIC = (
    Numeric("energy_matched", "repulsion.energy", _M, fix=_HALF),
    Numeric("force_matched", "repulsion.force", _M, fix=_HALF),
    Numeric("interaction_matched_far", "repulsion.interaction", _M, fix=_HALF),
    Numeric("interaction_matched_near", "repulsion.interaction_near", _M, fix=_HALF),
    Numeric("energy_mismatched", "repulsion.mismatched_energy", _U),
    Numeric("force_mismatched", "repulsion.mismatched_force", _U),
    Numeric("interaction_mismatched", "repulsion.mismatched_interaction", _U),
)
