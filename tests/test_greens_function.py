"""The annulus Green's function: against an mpmath sum of the derived modes, its defining
properties, the summed logarithms near L = L', the tolerance rule, and hard geometries."""

import math

import mpmath
import numpy as np
import pytest

from capsym.greens import annulus_green, green_terms

RM, RRING = 1.0, 5.0


def reference(L, theta, Lp, thetap, Rm=RM, Rring=RRING, dps=30):
    """The derived mode series u_n(L_<) v_n(L_>) cos n(theta - theta') / (2 pi n (rho^n - rho^-n))
    plus the n = 0 term, summed term by term at ``dps`` digits (no closed-form parts)."""
    with mpmath.workdps(dps):
        L, Lp, Rm, Rring = (mpmath.mpf(v) for v in (L, Lp, Rm, Rring))
        less, greater = min(L, Lp), max(L, Lp)
        rho = Rring / Rm
        total = mpmath.log(less / Rm) * mpmath.log(Rring / greater) / (2 * mpmath.pi * mpmath.log(rho))
        angle = mpmath.mpf(theta) - mpmath.mpf(thetap)
        n, small = 1, mpmath.mpf(10) ** (-dps + 3)
        while True:
            u = (less / Rm) ** n - (Rm / less) ** n
            v = (Rring / greater) ** n - (greater / Rring) ** n
            term = u * v / (rho**n - rho ** (-n)) * mpmath.cos(n * angle) / (2 * mpmath.pi * n)
            total += term
            if abs(u * v / (rho**n - rho ** (-n))) < small:
                return float(total)
            n += 1


def test_matches_the_mode_series_at_high_precision():
    rng = np.random.default_rng(0)
    L, Lp = rng.uniform(RM, RRING, (2, 12))
    theta, thetap = rng.uniform(-4, 4, (2, 12))
    # keep L_</L_> <= 0.9 so that the plain series converges in a few hundred terms
    keep = np.minimum(L, Lp) / np.maximum(L, Lp) < 0.9
    got = annulus_green(L[keep], theta[keep], Lp[keep], thetap[keep], Rm=RM, Rring=RRING)
    want = [reference(*p) for p in zip(L[keep], theta[keep], Lp[keep], thetap[keep], strict=True)]
    np.testing.assert_allclose(got, want, rtol=0, atol=2e-15)


def brute_force(L, dtheta, Lp, Rm=RM, Rring=RRING, terms=2_000_000):
    """The same mode series in float64, expanded so that every power is of a ratio below 1,
    summed exactly (math.fsum) over ``terms`` terms: slow, but free of the closed forms."""
    less, greater, rho = min(L, Lp), max(L, Lp), Rring / Rm
    n = np.arange(1, terms + 1, dtype=float)
    ratios = (
        less / greater,
        less * greater / Rring**2,
        Rm**2 / (less * greater),
        Rm**2 * greater / (Rring**2 * less),
    )
    signs = (1, -1, -1, 1)
    coefficient = sum(s * r**n for s, r in zip(signs, ratios, strict=True)) / (1 - rho ** (-2 * n))
    zero = math.log(less / Rm) * math.log(Rring / greater) / (2 * math.pi * math.log(rho))
    return zero + math.fsum(coefficient * np.cos(n * dtheta) / (2 * math.pi * n))


@pytest.mark.parametrize(
    ("L", "Lp", "dtheta"), [(2.0, 2.0002, 0.0001), (4.99, 4.9901, 0.0), (1.001, 1.0011, 2e-5)]
)
def test_near_the_source_the_summed_logarithms_match_the_slow_series(L, Lp, dtheta):
    # The plain series needs ~10^5 terms here; the split form needs a handful.
    want = brute_force(L, dtheta, Lp)
    got, bound = annulus_green(L, dtheta, Lp, 0.0, Rm=RM, Rring=RRING, error=True)
    # |x - x'| ~ 1e-4 L: float64 inputs fix G only to ~ 1e-16 L / |x - x'|
    assert abs(got - want) < 1e-12
    assert bound < 1e-15


def test_the_printed_series_truncated_converges_slowly_near_the_diagonal():
    L, Lp, dtheta = 2.0, 2.002, 0.001
    exact = annulus_green(L, dtheta, Lp, 0.0, Rm=RM, Rring=RRING)
    less, greater, rho = L, Lp, RRING / RM
    partial = math.log(less / RM) * math.log(RRING / greater) / (2 * math.pi * math.log(rho))
    for n in range(1, 201):
        u = (less / RM) ** n - (RM / less) ** n
        v = (RRING / greater) ** n - (greater / RRING) ** n
        partial += u * v / (rho**n - rho ** (-n)) * math.cos(n * dtheta) / (2 * math.pi * n)
    assert abs(partial - exact) > 1e-3  # 200 terms of the raw series: still far off
    assert annulus_green(L, dtheta, Lp, 0.0, Rm=RM, Rring=RRING, terms=10) == pytest.approx(exact, abs=1e-13)


def test_zero_on_both_circles_and_symmetric():
    rng = np.random.default_rng(1)
    Lp, thetap, theta = rng.uniform(RM, RRING, 50), rng.uniform(0, 6, 50), rng.uniform(0, 6, 50)
    assert np.max(np.abs(annulus_green(RM, theta, Lp, thetap, Rm=RM, Rring=RRING))) < 1e-15
    assert np.max(np.abs(annulus_green(RRING, theta, Lp, thetap, Rm=RM, Rring=RRING))) < 1e-15
    L = rng.uniform(RM, RRING, 50)
    forward = annulus_green(L, theta, Lp, thetap, Rm=RM, Rring=RRING)
    np.testing.assert_allclose(annulus_green(Lp, thetap, L, theta, Rm=RM, Rring=RRING), forward, atol=1e-15)
    assert np.all(forward > 0)  # the maximum principle: positive inside


def test_harmonic_away_from_the_source_and_logarithmic_at_it():
    x0, y0, step = 2.5, 0.4, 1e-3
    source = (3.0, 0.2)

    def g(x, y):
        return annulus_green(np.hypot(x, y), np.arctan2(y, x), *source, Rm=RM, Rring=RRING)

    laplacian = (
        g(x0 + step, y0) + g(x0 - step, y0) + g(x0, y0 + step) + g(x0, y0 - step) - 4 * g(x0, y0)
    ) / step**2
    assert abs(laplacian) < 1e-6
    # G + ln|x - x'| / (2 pi) has a finite limit at the source
    sx, sy = source[0] * math.cos(source[1]), source[0] * math.sin(source[1])
    regular = [g(sx + r, sy) + math.log(r) / (2 * math.pi) for r in (1e-3, 1e-5, 1e-7)]
    assert abs(regular[1] - regular[2]) < 1e-5 and abs(regular[0] - regular[1]) < 1e-3
    # the flux of -grad G through a small circle about the source is 1
    r, phi = 1e-3, np.linspace(0, 2 * np.pi, 400, endpoint=False)
    outer = g(sx + (r + 1e-6) * np.cos(phi), sy + (r + 1e-6) * np.sin(phi))
    inner = g(sx + (r - 1e-6) * np.cos(phi), sy + (r - 1e-6) * np.sin(phi))
    flux = -np.mean((outer - inner) / 2e-6) * 2 * np.pi * r
    assert flux == pytest.approx(1, abs=1e-4)
    assert annulus_green(*source, *source, Rm=RM, Rring=RRING) == math.inf


def test_tolerance_rule_bounds_the_actual_error_and_its_rate():
    L, Lp, dtheta = 1.2, 4.8, 0.3  # the slowest remainder: points near opposite circles
    exact = reference(L, dtheta, Lp, 0.0)
    errors, bounds = [], []
    for terms in range(0, 12):
        got, bound = annulus_green(L, dtheta, Lp, 0.0, Rm=RM, Rring=RRING, terms=terms, error=True)
        errors.append(abs(got - exact))
        bounds.append(bound)
        assert abs(got - exact) <= bound + 1e-16
    slope = np.polyfit(np.arange(2, 10), np.log(errors[2:10]), 1)[0]
    ratio = RM**2 * Lp / (RRING**2 * L)
    assert slope == pytest.approx(math.log(ratio), abs=0.35)
    tol = 1e-12
    terms = green_terms(ratio, tol, RM, RRING)
    got, bound = annulus_green(L, dtheta, Lp, 0.0, Rm=RM, Rring=RRING, terms=terms, error=True)
    assert abs(got - exact) <= bound <= tol
    assert terms <= 20  # ln(1e-12) / ln(0.16) ~ 15


@pytest.mark.parametrize(("Rm", "Rring"), [(1.0, 1.05), (1.0, 1e6), (1e-6, 3e-6)])
def test_hard_geometries(Rm, Rring):
    rng = np.random.default_rng(2)
    L, Lp = rng.uniform(Rm, Rring, (2, 6))
    theta, thetap = rng.uniform(0, 6, (2, 6))
    got, bound = annulus_green(L, theta, Lp, thetap, Rm=Rm, Rring=Rring, error=True)
    assert np.all(np.isfinite(got)) and np.all(bound <= 1e-15)
    want = [
        brute_force(p[0], p[1] - p[3], p[2], Rm, Rring, 20_000)
        for p in zip(L, theta, Lp, thetap, strict=True)
    ]
    np.testing.assert_allclose(got, want, atol=1e-14)
    assert np.max(np.abs(annulus_green(Rm, theta, Lp, thetap, Rm=Rm, Rring=Rring))) < 1e-14


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"Rm": -1.0, "Rring": 5.0}, "Rm"),
        ({"Rm": 1.0, "Rring": 1.0}, "Rring"),
        ({"Rm": 1.0, "Rring": 5.0, "tol": 0.0}, "tol"),
    ],
)
def test_rejects_bad_geometry(kwargs, match):
    with pytest.raises(ValueError, match=match):
        annulus_green(2.0, 0.0, 3.0, 0.0, **kwargs)


def test_rejects_points_outside_the_annulus_and_nan():
    with pytest.raises(ValueError, match="L "):
        annulus_green(0.5, 0.0, 3.0, 0.0, Rm=RM, Rring=RRING)
    with pytest.raises(ValueError, match="Lp"):
        annulus_green(2.0, 0.0, 6.0, 0.0, Rm=RM, Rring=RRING)
    with pytest.raises(ValueError, match="theta"):
        annulus_green(2.0, math.nan, 3.0, 0.0, Rm=RM, Rring=RRING)


def test_vectorised_shapes():
    L = np.linspace(1.5, 4.5, 6).reshape(2, 3)
    out = annulus_green(L, 0.0, 3.0, np.array([0.1, 0.2, 0.3]), Rm=RM, Rring=RRING)
    assert out.shape == (2, 3)
    assert out[0, 1] == annulus_green(L[0, 1], 0.0, 3.0, 0.2, Rm=RM, Rring=RRING)
