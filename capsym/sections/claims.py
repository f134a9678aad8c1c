"""Experimental observations: every energy-scale number the review states, recomputed.

Each result takes the parameters the review gives (and states the ones it leaves out:
which tension, which temperature, which chain length or path) and recomputes the number
at the precision the review states it: an order of magnitude as the nearest power of ten
(the floor of log10 + 1/2), "about 6 x 10^5" to one significant figure.  Where a number
needs a parameter the review does not give, the result is the number as a function of it
and ``agrees_when`` gives the value that reproduces the printed one: the review's numbers
then say what that parameter must have been.  Energies are in k_B T at T = 298.15 K.
"""

from functools import partial

import sympy as sp

from capsym.engine import Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, A

__all__ = ["KT", "SUMMARY"]

_experiments = partial(derivation, section=PAPER["experiments"])
_near = partial(derivation, section=PAPER["near_field"])
_disks = partial(
    derivation,
    section=PAPER["micropost"],
    subsection="Observations of microdisk migration on curved interfaces around a circular micropost",
)
_spheres = partial(
    derivation,
    section=PAPER["micropost"],
    subsection="Observations for Microsphere Migration on Curved Interfaces Around a Circular Micropost",
)
_cylinders = partial(
    derivation,
    section=PAPER["micropost"],
    subsection="Observations of microcylinders on curved interfaces around a circular micropost",
)

BOLTZMANN = sp.Rational(1380649, 10**29)  # J/K, exact (SI 2019)
ROOM = sp.Rational(29815, 100)  # K
KT = BOLTZMANN * ROOM
NM, UM, MN = sp.Rational(1, 10**9), sp.Rational(1, 10**6), sp.Rational(1, 1000)
AIR_WATER = 72 * MN  # N/m, at room temperature
OIL_WATER = 52 * MN  # N/m, hexadecane-water; the review gives no value
T_ASSUMED = "T = 298.15 K, k_B T = 4.116e-21 J"

h = sp.Symbol("h", positive=True)
ell1, ell2 = sp.symbols("ell_1 ell_2", positive=True)
h_lo, h_hi = sp.symbols("h_lo h_hi", positive=True)
_SYMBOLS = (
    Symbol(h, "quadrupole amplitude at the contact line", "m"),
    Symbol(ell1, "length of the shorter chain", "um"),
    Symbol(ell2, "length of the longer chain", "um"),
    Symbol(h_lo, "quadrupole amplitude of the weakest particle", "m"),
    Symbol(h_hi, "quadrupole amplitude of the strongest particle", "m"),
)

#: key -> a one-line summary, for capsym.units.claims
SUMMARY: dict[str, str] = {
    "claims.tension_scale": "typical surface tensions are roughly 10-20 kT/nm^2",
    "claims.cylinder_scale": "microcylinders 7-10 um in diameter: gamma pi a^2 ~ 10^7 kT",
    "claims.chain_rigidity": "kappa = e1 gamma R^3 with e1 ~ 0.003, gamma = 70 mN/m, R = 2.25 um: about 6x10^5 kT um",
    "claims.chain_energy": "10^3-10^4 kT of elastic energy for a chain of curvature (100 um)^-1",
    "claims.far_field_dissipation": "energy dissipated in the far field (2.24 +- 0.67) x 10^5 kT",
    "claims.contact_dissipation": "energy dissipated down to contact ~10^7 kT",
    "claims.bond_strength": "typical capillary bond strengths ~10^5-10^7 kT",
    "claims.disk_dissipation": "disks a = 5 um, h_p 25-30 nm: dissipation energies over paths > 10^5 kT",
    "claims.sphere_dissipation": "microspheres: 6x10^3 < Delta E < 5x10^5 kT",
    "claims.cylinder_dissipation": "microcylinders: energy dissipated along a trajectory > 10^7 kT",
}


def _symbols(expr):
    return tuple(s for s in _SYMBOLS if s.symbol in sp.sympify(expr).free_symbols)


def _nearest_power(value):
    """The nearest power of ten's exponent, unevaluated so the record shows the rounding."""
    return sp.floor(sp.log(value, 10) + sp.Rational(1, 2), evaluate=False)


def _rounded(value, exponent):
    """``value`` to the nearest multiple of 10^exponent (one significant figure)."""
    return (
        sp.floor(value / sp.Integer(10) ** exponent + sp.Rational(1, 2), evaluate=False)
        * sp.Integer(10) ** exponent
    )


def _kT(energy):
    return energy / KT


def _num(x, digits=3):
    return f"{float(x):.{digits}g}"


def _implied(d: Derivation, energy, unknown, target, rule):
    """Solve energy(unknown) = target for the positive root, checked by substitution."""
    roots = [r for r in sp.solve(sp.Eq(energy, target), unknown) if r.is_positive]
    if len(roots) != 1:
        raise ValueError(f"expected one positive root for {unknown}, got {roots}")
    return d.solve(sp.Eq(energy, target), unknown, rule=rule, solution=roots[0])


@_experiments("claims.tension_scale", title="Surface tensions in k_B T per nm^2")
def tension_scale(d: Derivation):
    tensions = sp.symbols(r"\gamma_{ow} \gamma_{aw}", positive=True)
    for symbol, value, what in zip(
        tensions, (OIL_WATER, AIR_WATER), ("hexadecane-water", "air-water"), strict=True
    ):
        d.premise(symbol, value, rule=f"{what}, N/m (assumed: the review gives no value)")
    per_nm2 = [g * NM**2 / KT for g in (OIL_WATER, AIR_WATER)]
    rounded = sp.Matrix([_rounded(x, 1) for x in per_nm2])
    value = d.step(
        rounded, sp.Matrix([10, 20]), rule="to the nearest 10 k_B T/nm^2, the precision of the claim"
    )
    return d.result(
        sp.Symbol(r"\gamma / (k_B T\,\mathrm{nm}^{-2})"),
        value,
        symbols=(),
        conditions=(
            T_ASSUMED,
            f"hexadecane-water {OIL_WATER * 1000} mN/m = {_num(per_nm2[0])} kT/nm^2 and air-water "
            f"{AIR_WATER * 1000} mN/m = {_num(per_nm2[1])} kT/nm^2 (the sentence gives none)",
        ),
        printed=sp.Matrix([10, 20]),
        printed_tex=r"\text{typical surface tensions are roughly $10-20~{{{{{k}}_{{B}}}{{T}}} \mathord{\left/ "
        r"{\vphantom {{{{{k}}_{{B}}}{{T}}} {{\rm{n}}{{\rm{m}}^{\rm{2}}}}}} \right. \kern-\nulldelimiterspace} "
        r"{{\rm{n}}{{\rm{m}}^{\rm{2}}}}}$}",
        verdict=Verdict.AGREES,
    )


@_experiments("claims.cylinder_scale", title="The a priori energy scale of the microcylinders")
def cylinder_scale(d: Derivation):
    radii = (sp.Rational(7, 2) * UM, 5 * UM)
    d.premise(A, sp.Matrix(radii), rule="radii of microcylinders 7-10 um in diameter, m")
    scales = [_kT(AIR_WATER * sp.pi * a**2) for a in radii]
    orders = d.step(
        sp.Matrix([_nearest_power(x) for x in scales]), sp.Matrix([9, 9]), rule="nearest power of ten"
    )
    oil = [_kT(OIL_WATER * sp.pi * a**2) for a in radii]
    return d.result(
        sp.Symbol(r"\log_{10}(\gamma \pi a^2 / k_B T)"),
        orders,
        symbols=(),
        conditions=(T_ASSUMED, "diameters 7 and 10 um (a = 3.5 and 5 um), air-water 72 mN/m"),
        printed=sp.Matrix([7, 7]),
        printed_tex=r"\text{An \emph{a priori} estimate of capillary interactions for these particles is "
        r"$\gamma \pi {a^2} \sim {10^7}{k_B}T$}",
        verdict=Verdict.TYPO,
        differs_by=sp.Matrix([2, 2]),
        reason=f"gamma pi a^2 is {_num(scales[0], 2)}-{_num(scales[1], 2)} kT at 72 mN/m "
        f"({_num(oil[0], 2)}-{_num(oil[1], 2)} kT at 52 mN/m): about 10^9 kT, a hundred times the printed "
        "10^7, for any tension in the review's 10-20 kT/nm^2; 10^7 kT is gamma pi a^2 for a ~ 0.4 um.",
    )


_E1, _GAMMA_CHAIN, _R_CHAIN = sp.Rational(3, 1000), 70 * MN, sp.Rational(9, 4) * UM


@_experiments("claims.chain_rigidity", title="Flexural rigidity of a chain of ellipsoids")
def chain_rigidity(d: Derivation):
    kappa = sp.Symbol(r"\kappa")
    d.premise(
        kappa, sp.Symbol("e_1") * GAMMA * sp.Symbol("R") ** 3, rule="the review's kappa = e_1 gamma R^3"
    )
    value = _kT(_E1 * _GAMMA_CHAIN * _R_CHAIN**3) / UM
    rounded = d.step(
        _rounded(value, 5),
        6 * 10**5,
        rule="e_1 = 0.003, gamma = 70 mN/m, R = 2.25 um, in k_B T um, to one significant figure as printed",
    )
    return d.result(
        kappa / sp.Symbol(r"k_B T\,\mu\mathrm{m}"),
        rounded,
        symbols=(),
        conditions=(T_ASSUMED, f"kappa = {_num(value)} kT um before rounding"),
        printed=sp.Integer(6 * 10**5),
        printed_tex=r"\text{$\kappa$ is about $6\times10^5 k_BT \mu$m}",
        verdict=Verdict.AGREES,
    )


@_experiments("claims.chain_energy", title="Elastic energy of a bent chain of ellipsoids")
def chain_energy(d: Derivation):
    kappa = _kT(_E1 * _GAMMA_CHAIN * _R_CHAIN**3)  # k_B T m
    curvature = 1 / (100 * UM)
    ell = sp.Symbol("ell", positive=True)
    bend = d.premise(
        sp.Symbol("E_{bend}"),
        sp.Symbol(r"\kappa") * sp.Symbol("C") ** 2 * ell / 2,
        rule="a chain of length ell bent to a uniform curvature C stores kappa C^2 ell / 2",
    )
    per_um = kappa * curvature**2 * UM / 2  # k_B T per um of chain
    energies = d.step(
        sp.Matrix(
            [
                sp.Subs(bend, (sp.Symbol(r"\kappa"), sp.Symbol("C"), ell), (kappa, curvature, length * UM))
                for length in (ell1, ell2)
            ]
        ),
        sp.Matrix([per_um * ell1, per_um * ell2]),
        rule="kappa = e_1 gamma R^3 in k_B T m, C = (100 um)^-1 and the lengths ell_1, ell_2 in um",
    )
    short = _implied(d, per_um * ell1, ell1, 10**3, rule="the chain length that stores 10^3 k_B T")
    long = _implied(d, per_um * ell2, ell2, 10**4, rule="and 10^4 k_B T")
    return d.result(
        sp.Symbol(r"E_{bend} / k_B T"),
        energies,
        symbols=_symbols(energies),
        conditions=(
            T_ASSUMED,
            "kappa = e_1 gamma R^3 as printed; chain lengths ell_1, ell_2 in um (not given)",
        ),
        printed=sp.Matrix([10**3, 10**4]),
        printed_tex=r"\text{which translates to $\sim 10^{3}-10^{4} k_BT$ of elastic energy for chain of ellipsoids "
        r"having typical curvature $(100)^{-1}\mu$m}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={ell1: short, ell2: long},
        differs_by=sp.zeros(2, 1),
        reason=f"The chain length is not given: kappa C^2 / 2 is {_num(per_um)} k_B T per um of chain, so the range "
        f"holds for chains {_num(short)}-{_num(long)} um long ({_num(short / 4.5, 2)}-{_num(long / 4.5, 2)} "
        "particles 2R = 4.5 um apart).",
    )


def _pair_at(d: Derivation, r):
    """The far-field energy of two equal quadrupoles, mirror symmetric, at r_12 = r (J)."""
    from capsym.sections.reflections import alpha1, alpha2, h1, h2, r12

    pair = d.use("reflections.pair_energy").rhs
    return d.step(
        -pair.subs({alpha1: 0, alpha2: 0, h1: h, h2: h}).subs(r12, r),
        12 * sp.pi * GAMMA * A**4 * h**2 / r**4,
        rule="the energy released bringing two equal quadrupoles, mirror symmetric, from afar to r_12 "
        "(method of reflections)",
    )


_A_CYL, _L_CYL = 5 * UM, 20 * UM


@_experiments(
    "claims.far_field_dissipation", title="Energy dissipated by a pair of cylinders in the far field"
)
def far_field_dissipation(d: Derivation):
    pair = _pair_at(d, 2 * _L_CYL)
    value = d.step(
        sp.Subs(_kT(pair), (GAMMA, A), (AIR_WATER, _A_CYL)),
        _kT(pair.subs({GAMMA: AIR_WATER, A: _A_CYL})),
        rule="air-water, a = 5 um, in k_B T",
    )
    target = sp.Rational(224, 100) * 10**5
    amplitude = _implied(
        d, value, h, target, rule="the quadrupole amplitude that releases the measured energy"
    )
    return d.result(
        sp.Symbol(r"\Delta E_{far} / k_B T"),
        value,
        symbols=_symbols(value),
        conditions=(
            T_ASSUMED,
            "cylinders a = 5 um, 20 um long, at air-water (72 mN/m), as polar quadrupoles of amplitude h",
            "the far field taken to end at r_12 = 40 um, twice the end-to-end contact distance",
        ),
        printed=target,
        printed_tex=r"\text{we can estimate the energy dissipated in the far field, and find it to be "
        r"$\left( {2.24 \pm 0.67} \right) \times {10^5}{k_B}T$}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={h: amplitude},
        reason=f"A measurement; it needs the amplitude h and the path, which the review does not give. With the "
        f"assumptions stated it implies h = {_num(amplitude / UM)} um, a quarter of the radius: the far-field "
        "law's small slopes hold only roughly.",
    )


@_experiments("claims.contact_dissipation", title="Energy dissipated by a pair of cylinders down to contact")
def contact_dissipation(d: Derivation):
    pair = _pair_at(d, _L_CYL)
    value = d.step(
        sp.Subs(_kT(pair), (GAMMA, A), (AIR_WATER, _A_CYL)),
        _kT(pair.subs({GAMMA: AIR_WATER, A: _A_CYL})),
        rule="air-water, a = 5 um, in k_B T",
    )
    amplitude = _implied(d, value, h, 10**7, rule="the amplitude the far-field law would need at contact")
    return d.result(
        sp.Symbol(r"\Delta E_{contact} / k_B T"),
        value,
        symbols=_symbols(value),
        conditions=(
            T_ASSUMED,
            "as claims.far_field_dissipation, the far-field law continued to contact, r_12 = 20 um",
        ),
        printed=sp.Integer(10**7),
        printed_tex=r"\text{Performing such integration all the way to contact, we find energies of $ \sim {10^7}{k_B}T$}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={h: amplitude},
        reason=f"The far-field law continued to contact would need h = {_num(amplitude / UM)} um to release 10^7 kT, "
        "larger than the amplitude the far-field dissipation implies: the near field (elongation, edges) adds "
        "to the attraction, and 10^7 kT is about 1% of gamma pi a^2.",
    )


@_near("claims.bond_strength", title="Capillary bond strengths of microscale particles")
def bond_strength(d: Derivation):
    pair = _pair_at(d, 2 * A)
    weak, strong = (_kT(pair.subs({GAMMA: AIR_WATER, h: x})) for x in (h_lo, h_hi))
    energies = d.step(
        sp.Matrix([sp.Subs(_kT(pair), (GAMMA, h), (AIR_WATER, x)) for x in (h_lo, h_hi)]),
        sp.Matrix([weak, strong]),
        rule="air-water, in k_B T, for the weakest and the strongest particle",
    )
    lo = _implied(d, weak, h_lo, 10**5, rule="the amplitude of a 10^5 k_B T bond")
    hi = _implied(d, strong, h_hi, 10**7, rule="and of a 10^7 k_B T bond")
    return d.result(
        sp.Symbol(r"E_{bond} / k_B T"),
        energies,
        symbols=_symbols(energies),
        conditions=(
            T_ASSUMED,
            "air-water; the bond as the far-field pair energy of two spheres at contact, r_12 = 2a",
        ),
        printed=sp.Matrix([10**5, 10**7]),
        printed_tex=r"\text{Capillary bonds can be remarkably strong for microscale particles, with typical bond "
        r"strengths of $\sim 10^5-10^7~k_BT$}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={h_lo: lo, h_hi: hi},
        differs_by=sp.zeros(2, 1),
        reason=f"At contact the far-field pair energy is (3/4) pi gamma h^2 whatever the radius, so the range "
        f"corresponds to quadrupole amplitudes from {_num(lo / NM)} nm to {_num(hi / NM)} nm: the rough disks "
        "(25-30 nm) lie below it.",
    )


# -- curved interface: energies dissipated around a micropost ---------------------------------

_TAN = sp.tan(sp.pi * sp.Rational(33, 360))  # psi = 16.5 degrees, within the 15-18 degrees measured
_A_DISK = 5 * UM


def _dissipated(d: Derivation, end):
    """The energy the printed curvature energy releases from afar to L = end, in k_B T: the
    inference the experiments make (eq. energy-22 with dc0 = 2 R_m tan psi / L^2)."""
    from capsym.sections.micropost import L, Rm, psi

    dc0 = d.use("micropost.log_curvature").rhs
    released = GAMMA * sp.pi * A**2 * (h / 2) * dc0
    d.premise(
        sp.Symbol(r"\Delta E"),
        GAMMA * sp.pi * A**2 * (h / 2) * sp.Symbol(r"\Delta c_0(L_f)"),
        rule="the printed energy -gamma pi a^2 (h_p / 2) dc0, released from afar (dc0 = 0) to L_f",
    )
    return sp.simplify(released.subs({L: end, psi: sp.pi * sp.Rational(33, 360)})), Rm


@_disks("claims.disk_dissipation", title="Energies dissipated by microdisks around a micropost")
def disk_dissipation(d: Derivation):
    from capsym.sections.micropost import Rm

    released, _ = _dissipated(d, Rm + 10 * A)
    value = _kT(released.subs({GAMMA: OIL_WATER, A: _A_DISK, h: 30 * NM}))
    d.step(sp.diff(value, Rm).subs(Rm, 10 * _A_DISK), 0, rule="over post radii it is largest at R_m = 10 a")
    best = d.step(sp.Subs(value, Rm, 10 * _A_DISK), value.subs(Rm, 10 * _A_DISK), rule="at R_m = 10 a")
    to_contact = _kT(_dissipated(d, Rm + A)[0].subs({GAMMA: OIL_WATER, A: _A_DISK, h: 30 * NM, Rm: _A_DISK}))
    return d.result(
        sp.Symbol(r"\max_{R_m} \Delta E / k_B T"),
        best,
        symbols=(),
        conditions=(
            T_ASSUMED,
            "hexadecane-water 52 mN/m, psi = 16.5 degrees, h_p = 30 nm (the largest inferred), a = 5 um",
            "paths from afar ending 10 radii from the post, L_f = R_m + 10a, as the analysis is said to stop; "
            "the post radius R_m is not given, so the best post, R_m = 10a",
        ),
        printed=sp.Integer(10**5),
        printed_tex=r"\text{find dissipation energies over paths in excess of $\Delta E > {10^5}{k_B}T$}",
        verdict=Verdict.UNDERSPECIFIED,
        reason=f"With the printed energy no path that stops 10 radii from a post releases more than {_num(best)} kT, "
        f"for any post radius (h_p = 30 nm); 10^5 kT needs h_p of at least {_num(30 * 10**5 / best)} nm, or "
        f"paths that continue to the post (up to {_num(to_contact)} kT at contact with a post of radius a).",
    )


def _implied_range(d: Derivation, released, lo_target, hi_target):
    lo_e, hi_e = (_kT(released.subs(h, x)) for x in (h_lo, h_hi))
    energies = d.step(
        sp.Matrix([sp.Subs(_kT(released), h, x) for x in (h_lo, h_hi)]),
        sp.Matrix([lo_e, hi_e]),
        rule="in k_B T, for the smallest and the largest amplitude",
    )
    lo = _implied(d, lo_e, h_lo, lo_target, rule="the amplitude the smallest energy implies")
    hi = _implied(d, hi_e, h_hi, hi_target, rule="the amplitude the largest energy implies")
    return energies, lo, hi


_CURVED_PATH = (
    "hexadecane-water 52 mN/m, psi = 16.5 degrees, a = 5 um, the printed energy; paths from afar to 10 radii "
    "from a post of radius 10a (the path that releases most)"
)


@_spheres("claims.sphere_dissipation", title="Energies dissipated by microspheres around a micropost")
def sphere_dissipation(d: Derivation):
    from capsym.sections.micropost import Rm

    released, _ = _dissipated(d, Rm + 10 * A)
    released = released.subs({GAMMA: OIL_WATER, A: _A_DISK, Rm: 10 * _A_DISK})
    energies, lo, hi = _implied_range(d, released, 6 * 10**3, 5 * 10**5)
    return d.result(
        sp.Symbol(r"\Delta E / k_B T"),
        energies,
        symbols=_symbols(energies),
        conditions=(T_ASSUMED, _CURVED_PATH),
        printed=sp.Matrix([6 * 10**3, 5 * 10**5]),
        printed_tex=r"\text{with  $6 \times {10^3}{k_B}T < \Delta E < 5 \times {10^5}{k_B}T$}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={h_lo: lo, h_hi: hi},
        differs_by=sp.zeros(2, 1),
        reason=f"The amplitudes are not given: on the most favourable path the range needs h_p from {_num(lo / NM)} nm "
        f"to {_num(hi / NM)} nm, an 83-fold spread between particles of one batch (the disks' 25-30 nm lies "
        "inside it).",
    )


@_cylinders("claims.cylinder_dissipation", title="Energies dissipated by microcylinders around a micropost")
def cylinder_dissipation(d: Derivation):
    from capsym.sections.micropost import Rm

    released, _ = _dissipated(d, Rm + 10 * A)
    scene = {GAMMA: OIL_WATER, A: _A_DISK, Rm: 10 * _A_DISK}
    value = d.step(
        sp.Subs(_kT(released), tuple(scene), tuple(scene.values())),
        _kT(released.subs(scene)),
        rule="hexadecane-water, a = 5 um, a post of radius 10 a, in k_B T",
    )
    amplitude = _implied(d, value, h, 10**7, rule="the amplitude that releases 10^7 k_B T")
    contact = _dissipated(d, Rm + A)[0].subs({GAMMA: OIL_WATER, A: _A_DISK, Rm: _A_DISK})
    at_contact = _implied(
        d, _kT(contact), h, 10**7, rule="the same on a path to contact with a post of radius a"
    )
    return d.result(
        sp.Symbol(r"\Delta E / k_B T"),
        value,
        symbols=_symbols(value),
        conditions=(T_ASSUMED, _CURVED_PATH.replace("a = 5 um", "a = 5 um (the cylinders' radius)")),
        printed=sp.Integer(10**7),
        printed_tex=r"\text{The energy dissipated along a trajectory is typically in excess of $10^7~k_BT$}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={h: amplitude},
        reason=f"Through the printed energy, 10^7 kT on a path that stops 10 radii from the post needs "
        f"h_p = {_num(amplitude / UM)} um, more than the particle's radius, where small slopes fail; even on a path "
        f"to contact with the most favourable post it needs {_num(at_contact / UM)} um. The cylinders' distortion "
        "is not the polar quadrupole of a disk: the number measures how far the disk's energy law is stretched.",
    )
