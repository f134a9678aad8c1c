"""Two walls with pinned sinusoidal contact lines: closed forms, numerics against mpmath at 50
digits over q d from 1e-8 to 1e3, an independent quadrature of the energy, the limits, the
section's statements, and the equilibrium gap."""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest

from capsym.repulsion import equilibrium_gap, wall_energy, wall_force, wall_interaction

KD = np.geomspace(1e-8, 1e3, 221)
#: (name, keyword arguments): matched, unequal, dephased, opposite signs, mismatched, gravity
CASES = [
    ("identical", {"k": 1.0, "A1": 1.0, "A2": 1.0}),
    ("amplitudes", {"k": 1.0, "A1": 1.0, "A2": 0.7}),
    ("phase", {"k": 1.0, "A1": 0.3, "A2": 0.9, "phase": 2.0}),
    ("near phase", {"k": 1.0, "A1": 1.0, "A2": 1.0, "phase": 1e-7}),
    ("opposite", {"k": 1.0, "A1": 1.0, "A2": -1.0, "phase": math.pi}),
    ("quarter", {"k": 1.0, "A1": 1.0, "A2": 0.5, "phase": math.pi / 2}),
    ("wavelengths", {"k": 1.0, "A1": 1.0, "A2": 0.6, "k2": 1.7}),
    ("gravity", {"k": 1.0, "A1": 0.4, "A2": 0.5, "phase": 0.4, "lc": 2.0, "gamma": 3.0}),
]
DPS = 50


def _reference(kind, d, k, A1, A2, phase=0.0, gamma=1.0, lc=math.inf, k2=None):
    """The plain coth / 1/sinh forms (not the scaled ones the code evaluates), at 50 digits,
    on the same float64 inputs; with the size of their terms, against which a result that
    changes sign is measured.  coth x - 1 cancels as x grows, so the digits grow with q d."""
    x_max = float(d) * math.hypot(k, 0 if lc == math.inf else 1 / lc) * max(1.0, (k2 or k) / k)
    with mpmath.workdps(DPS + int(x_max)):
        d, k, A1, A2, phase, gamma = map(mpmath.mpf, (d, k, A1, A2, phase, gamma))
        inv = 0 if lc == math.inf else 1 / mpmath.mpf(lc) ** 2
        q1 = mpmath.sqrt(k**2 + inv)
        if k2 is None or k2 == k:
            x, S, P = q1 * d, A1**2 + A2**2, 2 * A1 * A2 * mpmath.cos(phase)
            if kind == "energy":
                terms = (gamma * q1 / 4 * S * mpmath.coth(x), -gamma * q1 / 4 * P / mpmath.sinh(x))
            elif kind == "interaction":
                terms = (gamma * q1 / 4 * S * (mpmath.coth(x) - 1), -gamma * q1 / 4 * P / mpmath.sinh(x))
            else:
                terms = (
                    gamma * q1**2 / 4 * (S - P) / mpmath.sinh(x) ** 2,
                    -gamma * q1**2 / 4 * P * (mpmath.cosh(x) - 1) / mpmath.sinh(x) ** 2,
                )
        else:
            q2 = mpmath.sqrt(mpmath.mpf(k2) ** 2 + inv)
            if kind == "energy":
                terms = tuple(gamma / 4 * A**2 * q * mpmath.coth(q * d) for A, q in ((A1, q1), (A2, q2)))
            elif kind == "interaction":
                terms = tuple(
                    gamma / 4 * A**2 * q * (mpmath.coth(q * d) - 1) for A, q in ((A1, q1), (A2, q2))
                )
            else:
                terms = tuple(
                    gamma / 4 * A**2 * q**2 / mpmath.sinh(q * d) ** 2 for A, q in ((A1, q1), (A2, q2))
                )
        return +sum(terms), +sum(abs(t) for t in terms)


FUNCTIONS = {"energy": wall_energy, "force": wall_force, "interaction": wall_interaction}


def _ulps(kind, kw):
    """Largest error in ulps of the result (energy: its terms never cancel) or of the size of
    its terms (force and interaction, which change sign), divided by 1 + q d: rounding q d
    once, as any float64 evaluation must, moves e^{-qd} by q d times that rounding, so this
    is the error the inputs' own conditioning allows for (q = k exactly without gravity)."""
    d = KD / kw["k"]
    got = FUNCTIONS[kind](d, **kw)
    rate = max(kw["k"], kw.get("k2") or 0.0)
    rate = math.hypot(rate, 1 / kw["lc"]) if "lc" in kw else rate
    worst = 0.0
    for di, g in zip(d, got, strict=True):
        value, size = _reference(kind, di, **kw)
        scale = float(abs(value)) if kind == "energy" else float(size)
        if scale < 1e-300:  # beneath float64's range the result is 0 (or subnormal)
            assert abs(g) < 1e-290
            continue
        ulps = float(abs(mpmath.mpf(g) - value)) / np.spacing(scale)
        worst = max(worst, ulps / (1 + rate * di) if (rate != kw["k"] or "lc" in kw) else ulps)
    return worst


@pytest.mark.parametrize("name,kw", CASES, ids=[c[0] for c in CASES])
def test_energy_within_a_few_ulps_of_mpmath_from_contact_to_far(name, kw):
    assert _ulps("energy", kw) <= 8


@pytest.mark.parametrize("name,kw", CASES, ids=[c[0] for c in CASES])
@pytest.mark.parametrize("kind", ["force", "interaction"])
def test_force_and_interaction_within_a_few_ulps_of_their_terms(kind, name, kw):
    assert _ulps(kind, kw) <= 16


def test_mpmath_path_agrees_with_the_plain_forms():
    for _, kw in CASES:
        for kind, fn in FUNCTIONS.items():
            for x in (1e-6, 0.3, 5.0):
                d = x / kw["k"]
                got = fn(d, **kw, dps=40)
                value, size = _reference(kind, d, **kw)
                assert abs(got - value) <= mpmath.mpf(10) ** -35 * size


def _quadrature_energy(d, k, A1, A2, phase, k2, lc=math.inf, n=160):
    """gamma/2 <integral |grad h|^2 + h^2 / lc^2> by Gauss-Legendre over 0 < x < d and one
    common period in y, from the explicit modes: independent of every identity."""
    inv = 0.0 if lc == math.inf else 1 / lc**2
    q1, q2 = math.sqrt(k**2 + inv), math.sqrt(k2**2 + inv)
    period = 2 * math.pi / math.gcd(round(k), round(k2)) if k2 != k else 2 * math.pi / k
    nodes, weights = np.polynomial.legendre.leggauss(n)
    x = (nodes + 1) * d / 2
    y = (nodes + 1) * period / 2
    X, Y = np.meshgrid(x, y, indexing="ij")
    u1 = np.sinh(q1 * (d - X)) / np.sinh(q1 * d)
    du1 = -q1 * np.cosh(q1 * (d - X)) / np.sinh(q1 * d)
    u2 = np.sinh(q2 * X) / np.sinh(q2 * d)
    du2 = q2 * np.cosh(q2 * X) / np.sinh(q2 * d)
    h = A1 * u1 * np.cos(k * Y) + A2 * u2 * np.cos(k2 * Y + phase)
    hx = A1 * du1 * np.cos(k * Y) + A2 * du2 * np.cos(k2 * Y + phase)
    hy = -A1 * u1 * k * np.sin(k * Y) - A2 * u2 * k2 * np.sin(k2 * Y + phase)
    density = 0.5 * (hx**2 + hy**2 + inv * h**2)
    integral = np.einsum("i,j,ij->", weights, weights, density) * d / 2 * period / 2
    return integral / period


@pytest.mark.parametrize(
    "d,k,A1,A2,phase,k2,lc",
    [
        (0.7, 1.0, 1.0, 0.6, 0.9, 1.0, math.inf),
        (0.3, 2.0, 0.5, -0.8, 2.5, 2.0, 1.5),
        (1.2, 1.0, 1.0, 0.6, 0.4, 2.0, math.inf),  # one common period: the cross term is exactly zero
        (0.5, 2.0, 0.3, 0.9, 1.0, 3.0, 0.8),
    ],
)
def test_energy_equals_a_direct_quadrature_of_the_explicit_interface(d, k, A1, A2, phase, k2, lc):
    direct = _quadrature_energy(d, k, A1, A2, phase, k2, lc)
    got = wall_energy(d, k=k, A1=A1, A2=A2, phase=phase, k2=None if k2 == k else k2, lc=lc)
    assert got == pytest.approx(direct, rel=1e-11)


def test_cross_term_of_different_wavelengths_decays_as_one_over_the_wall_length():
    """On a finite wall the cross term is O(1 / (L |k - k2|)); it vanishes on average."""
    k, k2, phase = 1.0, 1.3, 0.4
    w = k2 - k
    for L in (1e2, 1e4):
        y = np.linspace(0, L, 200001)
        mean = np.trapezoid(np.cos(k * y) * np.cos(k2 * y + phase), y) / L
        assert abs(mean) <= 1 / (L * w) + 1e-6


def test_force_is_minus_the_derivative_of_the_energy():
    for _, kw in CASES:
        d = np.array([0.05, 0.4, 2.0]) / kw["k"]
        h = 1e-6 * d
        slope = (wall_energy(d + h, **kw) - wall_energy(d - h, **kw)) / (2 * h)
        assert np.allclose(wall_force(d, **kw), -slope, rtol=1e-7, atol=1e-9)


def test_interaction_is_energy_less_its_far_value():
    for _, kw in CASES:
        d = np.array([0.05, 0.4, 2.0]) / kw["k"]
        assert np.allclose(
            wall_interaction(d, **kw), wall_energy(d, **kw) - wall_energy(1e3, **kw), atol=1e-12
        )


def test_limits_near_contact_and_far_apart():
    kw = {"k": 1.0, "A1": 1.0, "A2": 0.7, "phase": 0.3}
    S, P = 1.0 + 0.49, 2 * 0.7 * math.cos(0.3)
    for d in (1e-3, 1e-2):
        series = (S - P) / (4 * d) + d * (S + P / 2) / 12
        assert wall_energy(d, **kw) == pytest.approx(series, rel=3 * d**3)
    for d in (10.0, 15.0):
        far = -P / 2 * math.exp(-d) + S / 2 * math.exp(-2 * d)
        assert wall_interaction(d, **kw) == pytest.approx(far, rel=3 * math.exp(-2 * d))


def test_statements_identical_attract_mismatched_repel_unequal_change_sign():
    d = np.geomspace(1e-6, 50, 400)
    assert np.all(wall_force(d, k=1.0, A1=0.5, A2=0.5) < 0)
    assert np.all(wall_force(d[d < 300], k=1.0, A1=0.5, A2=-0.2, k2=1.2, phase=1.0) > 0)
    A1, A2, phase = 1.0, 0.4, 0.5
    star = math.acosh((A1**2 + A2**2) / (2 * A1 * A2 * math.cos(phase)))
    kw = {"k": 1.0, "A1": A1, "A2": A2, "phase": phase}
    assert wall_force(star * (1 - 1e-6), **kw) > 0 > wall_force(star * (1 + 1e-6), **kw)
    assert math.acosh((1 + 0.25) / (2 * 0.5)) == pytest.approx(abs(math.log(0.5)))
    # phase beyond pi/2: repulsion at every separation
    assert np.all(wall_force(d, k=1.0, A1=A1, A2=A2, phase=2.0) > 0)


def test_amplitudes_of_opposite_sign_are_a_phase_of_pi():
    d = np.geomspace(1e-4, 20, 50)
    for fn in FUNCTIONS.values():
        a = fn(d, k=1.0, A1=0.8, A2=-0.5, phase=0.3)
        b = fn(d, k=1.0, A1=0.8, A2=0.5, phase=0.3 + math.pi)
        assert np.allclose(a, b, rtol=1e-12, atol=1e-15)


def test_broadcasting_and_scalars():
    out = wall_energy(np.array([[0.1], [1.0]]), k=np.array([1.0, 2.0, 3.0]), A1=1.0, A2=0.5, k2=2.0)
    assert out.shape == (2, 3)
    assert np.isclose(out[0, 1], wall_energy(0.1, k=2.0, A1=1.0, A2=0.5))  # k = k2 there: matched
    assert isinstance(wall_force(1.0, k=1.0, A1=1.0, A2=1.0), float)


@pytest.mark.parametrize(
    "kwargs,message",
    [
        ({"d": 0.0}, "d must be"),
        ({"d": float("nan")}, "d must be"),
        ({"k": -1.0}, "k must be"),
        ({"A1": float("inf")}, "A1 must be"),
        ({"lc": 0.0}, "lc must be"),
        ({"lc": float("nan")}, "lc must be"),
        ({"k2": 0.0}, "k2 must be"),
        ({"gamma": 0.0}, "gamma must be"),
        ({"dps": 0}, "dps must be"),
    ],
)
def test_bad_inputs_are_named(kwargs, message):
    base = {"d": 1.0, "k": 1.0, "A1": 1.0, "A2": 0.5}
    with pytest.raises(ValueError, match=message):
        wall_energy(**{**base, **kwargs})


GAP = {
    "k": 1.0,
    "A1": 0.1,
    "A2": 0.1,
    "k2": 1.5,
    "width": 20.0,
    "a": 5.0,
    "h1": 0.5,
    "h2": 0.5,
    "offset": 20.0,
}


def test_gap_balances_the_forces_and_is_stable():
    gap, err = equilibrium_gap(**GAP, error=True)
    C = 12 * math.pi * 5.0**4 * 0.25
    wall = {k: GAP[k] for k in ("k", "A1", "A2", "k2")}

    def total(d):
        return GAP["width"] * wall_force(d, **wall) - 4 * C / (d + GAP["offset"]) ** 5

    assert abs(total(gap)) < 1e-12 * 4 * C / GAP["offset"] ** 5
    assert total(gap * 0.99) > 0 > total(gap * 1.01)
    assert 0 < err < 1e-12 * gap


def test_gap_limits():
    # strong attraction: a small gap, q d << 1, against sqrt(gamma W D r0^5 / (16 C))
    kw = {**GAP, "A2": 0.05, "k2": None, "h1": 30.0, "h2": 30.0, "offset": 10.0}
    C = 12 * math.pi * 5.0**4 * 900.0
    small = math.sqrt(20.0 * 0.05**2 * 10.0**5 / (16 * C))
    gap = equilibrium_gap(**kw)
    assert gap == pytest.approx(small, rel=0.05)
    # weak attraction, mismatched: far apart, against ln(gamma W A1^2 q1^2 r0^5 / (4C)) / (2 q1)
    kw = {**GAP, "h1": 1e-4, "h2": 1e-4, "offset": 1e3}
    C = 12 * math.pi * 5.0**4 * 1e-8
    far = math.log(20.0 * 0.1**2 * 1e15 / (4 * C)) / 2
    assert equilibrium_gap(**kw) == pytest.approx(far, rel=0.02)


def test_identical_lines_reach_contact_and_unequal_ones_stop_inside_their_own_gap():
    assert equilibrium_gap(**{**GAP, "k2": None}) == 0.0
    gap = equilibrium_gap(**{**GAP, "k2": None, "A2": 0.05})
    assert 0 < gap < math.log(2)  # the wall pair's own gap is |ln(A1/A2)| / q


def test_gap_validation():
    with pytest.raises(ValueError, match="h1 \\* h2"):
        equilibrium_gap(**{**GAP, "h2": -0.5})
    with pytest.raises(ValueError, match="width must be"):
        equilibrium_gap(**{**GAP, "width": 0.0})


def test_generated_numpy_and_mpmath_back_ends_agree():
    from capsym._generated import repulsion as fast
    from capsym._generated import repulsion_mp as slow

    rng = np.random.default_rng(0)
    for name in ("energy_matched", "force_matched", "interaction_matched_far", "interaction_matched_near"):
        for _ in range(20):
            d, q = rng.uniform(0.01, 5, 2)
            A1, A2 = rng.uniform(0, 1, 2)
            phase = rng.uniform(0, math.pi)
            args = (d, q, A1, A2, math.sin(phase / 2), math.cos(phase), 1.3)
            with mpmath.workdps(30):
                assert getattr(fast, name)(*args) == pytest.approx(
                    float(getattr(slow, f"{name}_mp")(*args)), rel=1e-13
                )
    for name in ("energy_mismatched", "force_mismatched", "interaction_mismatched"):
        for _ in range(20):
            args = (*rng.uniform(0.01, 5, 3), *rng.uniform(-1, 1, 2), 0.7)
            with mpmath.workdps(30):
                assert getattr(fast, name)(*args) == pytest.approx(
                    float(getattr(slow, f"{name}_mp")(*args)), rel=1e-13
                )


def test_derived_forms_and_verdicts(session):
    import sympy as sp

    from capsym.engine import Verdict
    from capsym.sections.repulsion import A1, A2, GAMMA, D, phi, q

    r = session.derive("repulsion.energy")
    plain = GAMMA * q / 4 * ((A1**2 + A2**2) * sp.coth(q * D) - 2 * A1 * A2 * sp.cos(phi) / sp.sinh(q * D))
    point = {A1: 0.3, A2: -0.8, phi: 1.1, q: 1.7, D: 0.4, GAMMA: 2.0}
    assert float(r.rhs.subs(point)) == pytest.approx(float(plain.subs(point)), rel=1e-14)
    verdicts = {
        key: session.derive(f"repulsion.{key}").verdict
        for key in (
            "identical_walls",
            "mismatched_walls",
            "repulsive_range",
            "normalisation",
            "pinned_energy",
        )
    }
    assert verdicts == {
        "identical_walls": Verdict.AGREES,
        "mismatched_walls": Verdict.AGREES,
        "repulsive_range": Verdict.SUBTLE,
        "normalisation": Verdict.TYPO,
        "pinned_energy": Verdict.AGREES,
    }
    root = session.derive("repulsion.repulsive_range").rhs
    assert root.subs({A2: A1, phi: 0}) == 0
    assert float(root.subs({A1: 1.0, A2: 0.25, phi: 0})) == pytest.approx(math.log(4))


def test_the_energy_scale_is_a_definition_that_the_steps_check(session):
    """gamma A^2 is chosen: a definition, tied (checked steps rest on it) but not proved;
    the printed gamma A, put in its place, fails the step it rests on."""
    import sympy as sp

    from capsym.engine import Check, Derivation, StepError
    from capsym.sections.repulsion import _A, GAMMA

    r = session.derive("repulsion.normalisation")
    assert r.tie == "definition" and not session.proved(r.key)
    assert [(s.lhs, s.rhs) for s in r.definitions] == [(r.lhs, r.rhs)]
    resting = [s for s in r.steps if r.lhs in s.lhs.free_symbols and s.check is Check.IDENTITY]
    assert len(resting) == 2 and all("definition" in s.detail for s in resting)
    for scale in (GAMMA * _A, GAMMA * _A**3):
        d = Derivation("test.scale", title="t", section="s", label=None, session=session)
        d.define(r.lhs, scale, rule="another scale")
        with pytest.raises(StepError):
            d.step(resting[0].lhs, resting[0].rhs, rule="scale free?")
    d = Derivation("test.scale", title="t", section="s", label=None, session=session)
    d.define(r.lhs, r.rhs, rule="the scale")
    d.step(resting[0].lhs, resting[0].rhs, rule="scale free")
    assert sp.Symbol("E_{scale}", positive=True) == r.lhs
