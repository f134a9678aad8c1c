"""The exact pair solver (capsym.bipolar via capsym.pair) against references and limits."""

import math
import warnings

import mpmath as mp
import numpy as np
import pytest

from capsym import bipolar, pair

GAPS = [
    1e-3,
    1e-2,
    0.1,
    1.0,
    2.0,
    3.0,
    4.0,
    6.0,
    10.0,
    100.0,
    1e3,
]  # (r12 - 2a) / a; 2-6: the switch to the far series
ORIENTATIONS = [(0.0, 0.0), (0.3, 0.5), (np.pi / 4, 0.0), (1.0, -0.7), (np.pi / 2, np.pi / 2)]


def reference(gap, h1, h2, alpha1, alpha2, *, free=True, dps=50):
    """The mpmath evaluation of the series at the float separation 2 + gap (a = 1)."""
    r12 = mp.mpf(2 + gap) if isinstance(gap, float) else 2 + gap
    return bipolar.interaction_mp(r12, 1, h1, h2, alpha1, alpha2, free=free, dps=dps)


@pytest.mark.parametrize("method", ["free", "paper"])
@pytest.mark.parametrize("gap", GAPS)
def test_energy_against_mpmath_to_the_requested_tolerance(gap, method):
    for (alpha1, alpha2), (h1, h2) in zip(
        ORIENTATIONS, [(1, 1), (1, 0.3), (0.5, -2), (1, 0), (1, 1)], strict=True
    ):
        e, err = pair.energy(
            2.0 + gap, a=1.0, h1=h1, h2=h2, alpha1=alpha1, alpha2=alpha2, method=method, error=True
        )
        ref = float(reference(gap, h1, h2, alpha1, alpha2, free=method == "free"))
        actual = abs(e - ref)
        assert actual <= max(1e-10 * abs(ref), 1e-12 * abs(h1 * h2)), (gap, alpha1, alpha2, e, ref)
        assert actual <= err + 1e-300, "the error estimate must bound the error"


def test_the_error_estimate_tracks_the_tolerance():
    gap = 0.05
    ref = float(reference(gap, 1, 1, 0.2, 0.1))
    for tol in [1e-4, 1e-6, 1e-8, 1e-12]:
        e, err = pair.energy(2 + gap, a=1.0, h1=1.0, h2=1.0, alpha1=0.2, alpha2=0.1, tol=tol, error=True)
        assert abs(e - ref) <= err
        assert err <= 10 * tol * abs(ref)


def test_far_field_without_cancellation_or_overflow():
    # Delta E is ~1e-32 of the particles' own energies at r12 = 1e8 a; no cancellation,
    # no overflow of sinh/cosh, and the exact asymptotic series is reached.
    r12 = np.array([1e2, 1e4, 1e8])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        e = pair.energy(r12, a=1.0, h1=1.0, h2=1.0, alpha1=0.2, alpha2=0.3)
        lone = pair.energy(r12, a=1.0, h1=1.0, h2=0.0)
    eps = 1 / r12
    series = math.pi * (-12 * math.cos(1.0) * eps**4 + 36 * eps**8 + 96 * eps**10)
    np.testing.assert_allclose(e, series, rtol=1e-11)
    np.testing.assert_allclose(lone, math.pi * (18 * eps**8 + 48 * eps**10), rtol=1e-7)


def test_far_field_matches_the_method_of_reflections():
    r12 = np.geomspace(20, 1e3, 7)
    exact = pair.energy(r12, a=1.0, h1=0.7, h2=1.3, alpha1=0.4, alpha2=-0.1)
    approx = pair.reflections_energy(r12, a=1.0, h1=0.7, h2=1.3, alpha1=0.4, alpha2=-0.1)
    relative = np.abs(exact / approx - 1)
    # the free-particle series has no r12^-6 term: the first correction is relative (a/r12)^4
    slope = np.polyfit(np.log(r12), np.log(relative), 1)[0]
    assert slope == pytest.approx(-4, abs=0.05)


def test_orientations_with_no_leading_term():
    # cos 2(alpha1 + alpha2) = 0: the r12^-4 term vanishes and the self-images remain
    r12 = 50.0
    e, err = pair.energy(r12, a=1.0, h1=1.0, h2=1.0, alpha1=np.pi / 8, alpha2=np.pi / 8, error=True)
    ref = float(reference(r12 - 2, 1, 1, np.pi / 8, np.pi / 8))
    # the angle factor is zero only to rounding: the absolute bound 1e-12 gamma h1 h2 applies
    assert abs(e - ref) <= max(1e-10 * abs(ref), 1e-12) and abs(e - ref) <= err
    assert e > 0


@pytest.mark.parametrize("method", ["free", "paper"])
def test_symmetries(method):
    kw = {"a": 1.0, "method": method}
    r12 = np.array([2.01, 2.5, 7.0])
    e = pair.energy(r12, h1=0.4, h2=1.1, alpha1=0.3, alpha2=1.2, **kw)
    # turning the pair through pi exchanges the particles; a mirror image reverses the angles
    swapped = pair.energy(r12, h1=1.1, h2=0.4, alpha1=1.2, alpha2=0.3, **kw)
    mirrored = pair.energy(r12, h1=0.4, h2=1.1, alpha1=-0.3, alpha2=-1.2, **kw)
    np.testing.assert_allclose(swapped, e, rtol=1e-12)
    if method == "free":  # the printed dipole term (cos 2 alpha - sin 2 alpha) is not mirror symmetric
        np.testing.assert_allclose(mirrored, e, rtol=1e-12)
    scaled = pair.energy(3 * r12, a=3.0, h1=0.8, h2=2.2, alpha1=0.3, alpha2=1.2, gamma=2.0, method=method)
    np.testing.assert_allclose(scaled, 2 * 4 * e, rtol=1e-12)


def test_free_particles_tilt_and_shift_with_their_neighbour():
    r12, h1, h2, alpha1, alpha2 = 200.0, 0.6, 1.4, 0.3, -0.5
    sol = pair.solve(r12, a=1.0, h1=h1, h2=h2, alpha1=alpha1, alpha2=alpha2)
    # neighbour 2's field near 1: h2 a^2 [cos 2 alpha2 / r^2 + 2 r1 cos(phi1 + 2 alpha2) / r^3 + ...]
    slope1 = 2 * h2 / r12**3 * np.array([np.cos(2 * alpha2), -np.sin(2 * alpha2)])
    slope2 = -2 * h1 / r12**3 * np.array([np.cos(2 * alpha1), -np.sin(2 * alpha1)])
    np.testing.assert_allclose(sol.tilt1, slope1, rtol=1e-3)
    np.testing.assert_allclose(sol.tilt2, slope2, rtol=1e-3)
    assert sol.offset1 == pytest.approx(h2 * np.cos(2 * alpha2) / r12**2, rel=1e-3)
    assert sol.offset2 == pytest.approx(h1 * np.cos(2 * alpha1) / r12**2, rel=1e-3)
    assert sol.height_at_infinity == 0 and sol.force_balance == 0


def test_the_printed_problem_tilts_against_the_slope_and_carries_a_net_force():
    sol = pair.solve(200.0, a=1.0, h1=1.0, h2=1.0, method="paper")
    assert sol.tilt1[0] == pytest.approx(-2 / 200.0**3)  # opposite to the free tilt
    assert sol.force_balance == 0  # aligned: the two contact lines have equal u-means
    sol = pair.solve(5.0, a=1.0, h1=1.0, h2=1.0, alpha1=0.4, method="paper")
    assert abs(sol.force_balance) > 1e-3 and abs(sol.height_at_infinity) > 1e-3


@pytest.mark.parametrize("method", ["free", "paper", "reflections"])
def test_force_and_torque_against_mpmath_differences(method):
    kw = {"a": 1.0, "h1": 0.9, "h2": 1.2, "alpha1": 0.3, "alpha2": -0.2, "method": method}
    for gap in [0.01, 0.5, 30.0]:
        f, ferr = pair.force(2 + gap, **kw)
        t, terr = pair.torque(2 + gap, particle=2, **kw)
        if method == "reflections":
            r = 2 + gap
            e = -12 * math.pi * 0.9 * 1.2 * math.cos(0.2) / r**4
            assert f == pytest.approx(4 * e / r, rel=1e-13)
            assert t == pytest.approx(-12 * math.pi * 0.9 * 1.2 * 2 * math.sin(0.2) / r**4, rel=1e-13)
            continue
        free = method == "free"
        with mp.workdps(40):
            ref_f = -mp.diff(lambda g, free=free: reference(g, 0.9, 1.2, 0.3, -0.2, free=free, dps=100), gap)
            ref_t = -mp.diff(
                lambda al, gap=gap, free=free: reference(gap, 0.9, 1.2, 0.3, al, free=free, dps=100), -0.2
            )
        assert abs(f - float(ref_f)) <= max(1e-9 * abs(float(ref_f)), ferr)
        assert abs(t - float(ref_t)) <= max(1e-9 * abs(float(ref_t)), terr)


def test_fourier_coefficients_of_the_contact_lines():
    # the closed forms B_m, C_m against an FFT of the contact-line data as a function of u
    s, n = 0.4, 2048
    q, u = math.exp(-s), 2 * np.pi * np.arange(n) / n
    t = np.exp(1j * u)
    phi2 = np.angle(np.sinh(s) * (1 + q * t) / (1 - q * t) - np.cosh(s))
    phi1 = np.angle(np.sinh(s) * (q + t) / (q - t) + np.cosh(s))
    b, c, _ = bipolar.coefficients(s, np.arange(1.0, 9))
    two2 = np.fft.rfft(np.exp(2j * phi2).real)[1:9] / n * 2
    one1 = np.fft.rfft(np.cos(phi1))[1:9] / n * 2
    np.testing.assert_allclose(two2.real, b, atol=1e-13)
    np.testing.assert_allclose(one1.real, -c, atol=1e-13)


def test_coefficients_are_the_derived_ones(session):
    # the float code's B_m against result bipolar.fourier at 30 digits, near contact to far away
    import sympy as sp

    from capsym.sections import bipolar as derived

    closed = session.derive("bipolar.fourier").rhs
    for s in (1e-4, 0.03, 1.0, 20.0):
        b, _, _ = bipolar.coefficients(s, np.arange(1.0, 40))
        q = sp.exp(-sp.Float(s, 30))
        exact = [float(closed.subs({derived.q: q, derived.m: k}).evalf(30)) for k in range(1, 40)]
        np.testing.assert_allclose(b, exact, rtol=1e-12, atol=1e-300)


def test_mode_count_follows_the_gap():
    counts = [bipolar.modes(bipolar.strip_half_width(2 + g, 1.0), 1e-10) for g in (1e-3, 1e-2, 1.0, 1e3)]
    assert counts == sorted(counts, reverse=True)
    assert counts[0] < 600 and counts[-1] <= 8


def test_vectorised_over_separations_and_orientations():
    r12 = np.linspace(2.01, 30, 12).reshape(3, 4)
    alpha = np.linspace(0, np.pi, 4)
    e = pair.energy(r12, a=1.0, h1=1.0, h2=0.5, alpha1=alpha)
    assert e.shape == (3, 4)
    one = [
        pair.energy(float(r), a=1.0, h1=1.0, h2=0.5, alpha1=float(al))
        for r, al in zip(r12.flat, np.tile(alpha, 3), strict=True)
    ]
    np.testing.assert_allclose(e.ravel(), one, rtol=1e-14)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"r12": 1.9}, "overlap"),
        ({"r12": float("nan")}, "r12 must be"),
        ({"a": -1.0}, "a must be"),
        ({"h1": float("inf")}, "h1 must be"),
        ({"method": "bipolar"}, "method must be"),
        ({"tol": 0.0}, "tol must be"),
        ({"gamma": 0.0}, "gamma must be"),
    ],
)
def test_invalid_input(kwargs, message):
    args = {"r12": 3.0, "a": 1.0, "h1": 1.0, "h2": 1.0} | kwargs
    with pytest.raises(ValueError, match=message):
        pair.energy(args.pop("r12"), **args)


def test_offsets_and_tilts_converge_with_the_energy():
    r12 = 2 + np.array([1e-2, 1.0, 10.0])
    coarse = pair.solve(r12, a=1.0, h1=1.0, h2=0.4, alpha1=0.3, alpha2=-0.2)
    fine = pair.solve(r12, a=1.0, h1=1.0, h2=0.4, alpha1=0.3, alpha2=-0.2, tol=1e-15)
    for name in ("offset1", "offset2", "tilt1", "tilt2"):
        np.testing.assert_allclose(getattr(coarse, name), getattr(fine, name), rtol=1e-9, err_msg=name)


@pytest.mark.parametrize("s", [0.03, 0.4, 1.5, 3.0 + 1e-20j])
def test_the_scalar_loop_sums_as_the_array_path(s):
    """A single point sums its modes in Python (bipolar._sums_loop); arrays use bipolar._sums."""
    for m_count in (1, 7, 64):
        loop, loop_last, loop_size = bipolar._sums_loop(s, m_count)
        array, array_last, array_size = bipolar._sums(s, np.arange(1.0, m_count + 1))
        np.testing.assert_allclose(loop, array, rtol=1e-13, atol=1e-15 * abs(array_size))
        assert math.isclose(abs(loop_last), abs(array_last), rel_tol=1e-12)
        assert math.isclose(loop_size, float(np.real(array_size)), rel_tol=1e-12)
    if isinstance(s, complex):  # the complex step survives the loop
        loop, *_ = bipolar._sums_loop(s, 16)
        array, *_ = bipolar._sums(s, np.arange(1.0, 17))
        np.testing.assert_allclose(np.imag(loop), np.imag(array), rtol=1e-12)
        assert all(x.imag != 0 for x in loop)
