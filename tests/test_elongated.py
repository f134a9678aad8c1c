"""Elongated particles: the derived results, and the numeric API against mpmath."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from capsym import elongated as el
from capsym import pair
from capsym.engine import Verdict

SHAPES = [(1.0, 1.0 - 1e-12), (1.0, 0.999), (2.0, 1.0), (3.0, 1.0), (1.0, 0.05), (1.0, 1e-6)]


def test_results_and_verdicts(session):
    assert session.derive("elongated.isolated_energy").rhs.equals(
        sp.pi * sp.Symbol("H", real=True) ** 2 * sp.Symbol("gamma_LV", positive=True)
    )
    assert session.derive("elongated.area_by_sign").rhs == sp.Rational(1, 2)
    assert session.derive("elongated.aperture").verdict is Verdict.AGREES
    scaling = session.derive("elongated.torque_scaling")
    assert scaling.verdict is Verdict.SUBTLE and scaling.rhs == -4 and scaling.printed == -6
    for key in ("elongated.pair_energy", "elongated.torque", "elongated.mirror_torque", "elongated.approach"):
        assert session.derive(key).verdict is Verdict.NOT_PRINTED


def _ellipse_point(a, b, eta, angle=0.0):
    z = (a * np.cos(eta) + 1j * b * np.sin(eta)) * np.exp(1j * angle)
    return z.real, z.imag


@pytest.mark.parametrize(("a", "b"), SHAPES)
def test_height_meets_the_contact_line_and_is_harmonic(a, b):
    eta = np.linspace(0, 2 * np.pi, 37)
    for angle in (0.0, 0.7):
        x, y = _ellipse_point(a, b, eta, angle)
        h = el.elliptic_quadrupole(x, y, a=a, b=b, H=0.3, angle=angle)
        assert np.max(np.abs(h - 0.3 * np.cos(2 * eta))) < 1e-12
    # harmonic: a five-point Laplacian at points outside, against the size of the field
    x0, y0, s = 1.7 * a, 0.4 * a, 1e-3 * a
    lap = sum(
        el.elliptic_quadrupole(x0 + dx, y0 + dy, a=a, b=b, H=1.0)
        for dx, dy in ((s, 0), (-s, 0), (0, s), (0, -s))
    ) - 4 * el.elliptic_quadrupole(x0, y0, a=a, b=b, H=1.0)
    assert abs(lap / s**2) < 1e-4 / a**2


def test_height_against_mpmath_including_hard_cases():
    rng = np.random.default_rng(1)
    worst = 0.0
    for a, b in SHAPES:
        for _ in range(20):
            r = a * 10 ** rng.uniform(0.0, 3.0) * 1.0001
            phi = rng.uniform(0, 2 * np.pi)
            angle = rng.uniform(-3, 3)
            x, y = r * math.cos(phi), r * math.sin(phi)
            got = float(el.elliptic_quadrupole(x, y, a=a, b=b, H=1.0, angle=angle))
            ref = el.elliptic_quadrupole(x, y, a=a, b=b, H=1.0, angle=angle, dps=40)
            scale = float((a / r) ** 2)  # the field's size: cancellation is measured against it
            worst = max(worst, abs(got - float(ref)) / scale)
    assert worst < 1e-13


def test_height_circle_limit_is_the_polar_quadrupole():
    x, y = 1.3, -2.1
    got = el.elliptic_quadrupole(x, y, a=1.0, b=1.0, H=0.5)
    r2 = x * x + y * y
    assert math.isclose(got, 0.5 * (x * x - y * y) / r2**2, rel_tol=1e-14)


@pytest.mark.parametrize(("a", "b"), [(2.0, 1.0), (1.0, 0.2), (1.0, 0.999)])
def test_far_field_coefficients_are_the_fourier_modes(a, b):
    # outside r = a every Fourier mode 2k of h on a circle is exactly q_k / r^(2k)
    with mpmath.workdps(30):
        r = mpmath.mpf(2.5) * a
        n = 128  # the aliased modes, (c/r)^n, are negligible
        phis = [2 * mpmath.pi * j / n for j in range(n)]
        hs = [
            el.elliptic_quadrupole(r * mpmath.cos(p), r * mpmath.sin(p), a=a, b=b, H=1, dps=30) for p in phis
        ]
        for mode, order in ((2, 2), (4, 4)):
            coef = 2 * sum(h * mpmath.cos(order * p) for h, p in zip(hs, phis, strict=True)) / n
            expected = float(el.far_field_amplitude(a=a, b=b, H=1.0, mode=mode))
            assert abs(float(coef * r**order) - expected) < 1e-13 * max(1.0, abs(expected))
        odd = 2 * sum(h * mpmath.cos(3 * p) for h, p in zip(hs, phis, strict=True)) / n
        assert abs(odd) < 1e-25


def test_far_amplitude_is_the_equivalent_circle_and_matches_mpmath():
    assert math.isclose(el.far_field_amplitude(a=3.0, b=1.0, H=0.2), 0.2 * 2.0**2)
    got = el.far_field_amplitude(a=[1.0, 2.0], b=[0.5, 1.0], H=0.1, mode=4)
    ref = el.far_field_amplitude(a=[1.0, 2.0], b=[0.5, 1.0], H=0.1, mode=4, dps=40)
    assert np.allclose(got, [float(v) for v in ref], rtol=1e-15, atol=0)


def test_isolated_energy_from_the_public_field():
    # -(1/2) oint h dh/dxi d eta on the contact line, dh/dxi by a one-sided difference
    a, b, H = 2.0, 0.7, 0.3
    c, xi0 = math.sqrt(a * a - b * b), math.atanh(b / a)
    n, d = 64, 1e-4
    eta = 2 * np.pi * np.arange(n) / n

    def h_at(xi):
        z = c * np.cosh(xi + 1j * eta)
        return el.elliptic_quadrupole(z.real, z.imag, a=a, b=b, H=H)

    dh = (-3 * h_at(xi0) + 4 * h_at(xi0 + d) - h_at(xi0 + 2 * d)) / (2 * d)
    energy = -0.5 * np.sum(h_at(xi0) * dh) * 2 * np.pi / n
    assert math.isclose(energy, el.isolated_energy(H=H), rel_tol=1e-7)


@pytest.mark.parametrize(("a", "b"), [(1.0, 1.0), (2.0, 1.0), (5.0, 1.0), (1.0, 1e-3)])
def test_tip_aperture_is_where_the_height_vanishes(a, b):
    x, y = _ellipse_point(a, b, math.pi / 4)
    assert abs(el.elliptic_quadrupole(x, y, a=a, b=b, H=1.0)) < 1e-14
    assert math.isclose(2 * math.atan2(y, x), el.tip_aperture(a=a, b=b), rel_tol=1e-14)


def _tip_fraction_by_quadrature(a, b):
    with mpmath.workdps(30):
        xi0 = mpmath.atanh(mpmath.mpf(b) / a)

        def edge(xi):  # |phi| < pi/4 <=> |eta| < eta_b(xi), tan(phi) = tanh(xi) tan(eta)
            return mpmath.atan(1 / mpmath.tanh(xi))

        inner = mpmath.quad(lambda xi: mpmath.exp(-4 * (xi - xi0)) * edge(xi), [xi0, xi0 + 1, mpmath.inf])
        return inner * 4 / (2 * mpmath.pi / 4)


@pytest.mark.parametrize(("a", "b"), [(1.0, 0.9999), (1.0, 0.85), (3.0, 1.0), (1.0, 0.1), (1.0, 1e-4)])
def test_tip_fraction_against_a_direct_quadrature(a, b):
    assert abs(el.tip_area_fraction(a=a, b=b) - float(_tip_fraction_by_quadrature(a, b))) < 1e-13


def test_tip_fraction_against_mpmath_across_the_series_switch():
    q = np.concatenate([np.geomspace(1e-12, 0.0999, 40), np.linspace(0.1, 0.999999, 40)])
    b = (1 - q) / (1 + q)
    got = el.tip_area_fraction(a=1.0, b=b)
    ref = np.array([float(v) for v in el.tip_area_fraction(a=1.0, b=b, dps=50)])
    assert np.max(np.abs(got / ref - 1)) < 5e-15
    assert el.tip_area_fraction(a=1.0, b=1.0) == 0.5
    assert abs(el.tip_area_fraction(a=1.0, b=1e-300) - (1.5 - 2 / math.pi)) < 1e-15


def _pair_cases():
    rng = np.random.default_rng(7)
    for _ in range(30):
        a = 10 ** rng.uniform(-1, 1)
        b = a * rng.uniform(0.01, 1.0)
        yield (a * rng.uniform(2.05, 100.0), a, b, *rng.uniform(-1, 1, 2), *rng.uniform(-4, 4, 2))


def test_pair_energy_and_torque_against_mpmath():
    for r, a, b, h1, h2, al1, al2 in _pair_cases():
        kw = dict(a=a, b=b, H1=h1, H2=h2, alpha1=al1, alpha2=al2, gamma=0.7)
        for fn in (el.pair_energy, el.torque):
            got, ref = fn(r, **kw), fn(r, **kw, dps=40)
            # the scale: the leading term's size, against which the others cancel
            scale = 12 * math.pi * 0.7 * abs(h1 * h2) * ((a + b) / 2) ** 4 / r**4
            assert abs(got - float(ref)) <= 1e-14 * scale


def test_pair_energy_is_the_free_circle_series_for_b_equal_a():
    for r in (2.5, 4.0, 10.0, 100.0):
        kw = dict(a=1.0, H1=0.1, H2=-0.07, alpha1=0.3, alpha2=1.1)
        circle = pair.reflections_energy(r, a=1.0, h1=0.1, h2=-0.07, alpha1=0.3, alpha2=1.1, order=8)
        assert math.isclose(el.pair_energy(r, b=1.0, **kw), circle, rel_tol=1e-13)


def test_torque_is_minus_the_angle_derivative():
    kw = dict(a=2.0, b=0.8, H1=0.1, H2=0.2, alpha2=0.4)
    s = 1e-6
    for al in (-0.5, 0.2, 1.3):
        fd = -(el.pair_energy(9.0, alpha1=al + s, **kw) - el.pair_energy(9.0, alpha1=al - s, **kw)) / (2 * s)
        assert math.isclose(el.torque(9.0, alpha1=al, **kw), fd, rel_tol=1e-7)


def test_mirror_torque_is_r12_to_the_minus_six():
    a, b = 2.0, 1.0
    kw = dict(a=a, b=b, H1=0.1, H2=0.1)
    for al in (0.2, 0.9):
        lead = -2.5 * math.pi * 0.01 * (a + b) ** 4 * (a * a - b * b) * math.sin(2 * al)
        dev = [el.torque(r, alpha1=al, alpha2=-al, **kw) * r**6 / lead - 1 for r in (20.0, 80.0)]
        assert abs(dev[0]) < 0.1 and abs(dev[1] / dev[0] * 16 - 1) < 0.1  # the rest falls as r12^-8
    # off the mirror the r12^-4 torque dominates
    t = el.torque(80.0, alpha1=0.3, alpha2=0.0, **kw)
    q1 = (a + b) ** 2 / 4 * 0.1
    assert math.isclose(t, -24 * math.pi * q1 * q1 * math.sin(0.6) / 80.0**4, rel_tol=1e-2)


def test_validation():
    with pytest.raises(ValueError, match="b must not exceed a"):
        el.far_field_amplitude(a=1.0, b=2.0, H=1.0)
    with pytest.raises(ValueError, match="r12 must exceed 2a"):
        el.pair_energy(3.9, a=2.0, b=1.0, H1=1, H2=1, alpha1=0, alpha2=0)
    with pytest.raises(ValueError, match="outside the contact line"):
        el.elliptic_quadrupole(0.5, 0.1, a=2.0, b=1.0, H=1.0)
    with pytest.raises(ValueError, match="a must be"):
        el.tip_aperture(a=float("nan"), b=1.0)
    with pytest.raises(ValueError, match="mode must be"):
        el.far_field_amplitude(a=1.0, b=1.0, H=1.0, mode=3)
    with pytest.raises(ValueError, match="dps"):
        el.elliptic_quadrupole(3.0, 0.0, a=2.0, b=1.0, H=1.0, dps=0)
    with pytest.raises(ValueError, match="H1 H2 must be positive"):
        el.approach_separation(1.0, a=1.0, b=0.5, H1=1.0, H2=-1.0, zeta_t=1.0)


def test_trajectory_keeps_mirror_symmetry_and_aligns_the_tips():
    path = el.trajectory(
        4000.0, r0=12.0, alpha1=0.7, alpha2=-0.7, a=2.0, b=1.0, H1=0.5, H2=0.5, zeta_t=1.0, zeta_r=1.0
    )
    assert np.max(np.abs(path.alpha1 + path.alpha2)) < 1e-8
    assert np.max(np.abs(path.theta)) < 1e-8
    assert np.all(np.diff(path.r12) < 0)
    assert abs(path.alpha1[-1]) < 0.7 and np.all(np.diff(np.abs(path.alpha1)) <= 1e-12)


def test_trajectory_far_field_law_and_its_correction():
    from scipy.optimize import brentq

    a, b, H, z = 1.0, 0.5, 1.0, 1.0

    def law(tau, corrected):
        return el.approach_separation(tau, a=a, b=b, H1=H, H2=H, zeta_t=z, corrected=corrected)

    span = brentq(lambda s: law(s, False) - 30.0, 1e-3, 1e12)
    path = el.trajectory(
        span,
        r0=30.0,
        alpha1=0.0,
        alpha2=0.0,
        a=a,
        b=b,
        H1=H,
        H2=H,
        zeta_t=z,
        zeta_r=1.0,
        r_stop=6.0,
        points=4000,
        rtol=1e-12,
    )
    assert path.reached and np.count_nonzero(path.r12 > 10.0) > 1000
    errors = {}
    for corrected in (False, True):
        # t_c from the start of the path, then the law along it
        tau0 = brentq(lambda s, c=corrected: law(s, c) - 30.0, 1e-3, 1e12)
        keep = path.r12 > 10.0
        errors[corrected] = np.max(np.abs(law(tau0 - path.t[keep], corrected) / path.r12[keep] - 1))
    assert errors[True] < 2e-3 and errors[True] < errors[False] / 100


def test_collocation_reproduces_the_exact_circle_pair():
    b = 1.0 - 1e-10
    for r in (2.5, 5.0):
        e, err = el.collocation_energy(r, a=1.0, b=b, H1=0.1, H2=0.07, alpha1=0.3, alpha2=0.2, modes=40)
        exact = pair.energy(r, a=1.0, h1=0.1, h2=0.07, alpha1=0.3, alpha2=0.2)
        assert abs(e / exact - 1) < 1e-8 and err < 1e-12


ANGLES = [(0.0, 0.0), (0.4, -0.4), (0.3, 1.1), (math.pi / 2, math.pi / 2), (1.0, 0.2)]


@pytest.mark.parametrize(("alpha1", "alpha2"), ANGLES)
@pytest.mark.parametrize(("a", "b"), [(2.0, 1.0), (1.0, 0.3)])
def test_series_against_the_collocation(a, b, alpha1, alpha2):
    kw = dict(a=a, b=b, H1=0.1, H2=0.07, alpha1=alpha1, alpha2=alpha2)
    residuals = []
    for r in (3 * a, 4 * a, 6 * a, 12 * a):
        e, err_c = el.collocation_energy(r, **kw, modes=48)
        series, estimate = el.pair_energy(r, **kw, error=True)
        leading = pair.reflections_energy(r, a=(a + b) / 2, h1=0.1, h2=0.07, alpha1=alpha1, alpha2=alpha2)
        floor = 1e-15 * math.pi * (0.1**2 + 0.07**2)  # rounding of the total less the self energies
        assert err_c + floor < 1e-3 * abs(series - e)  # the reference is far more accurate than the series
        assert abs(series - e) <= estimate  # the estimate covers the series' error
        assert abs(series - e) < abs(leading - e)  # the shape terms improve on -12 pi a_eff^4 ...
        residuals.append((series - e) * r**8)
    # the series is exact through r12^-8: what is left falls faster (as r12^-10, ratio ~1/4)
    assert abs(residuals[-1] / residuals[-2]) < 0.5


def test_against_the_general_meniscus_solver():
    meniscus = pytest.importorskip(
        "capsym.meniscus", reason="capsym.meniscus (the general solver) is not on this branch"
    )
    a, b, H = 2.0, 1.0, 0.1
    for r, al1, al2 in ((8.0, 0.0, 0.0), (8.0, 0.4, -0.4), (10.0, 0.3, 1.1)):
        particles = [
            meniscus.Particle(
                meniscus.Ellipse(centre=(0.0, 0.0), a=a, b=b, angle=al1), meniscus.elliptic_quadrupole(H)
            ),
            meniscus.Particle(
                meniscus.Ellipse(centre=(r, 0.0), a=a, b=b, angle=al2), meniscus.elliptic_quadrupole(H)
            ),
        ]
        sol = meniscus.solve(particles, tol=1e-11)
        reference, _ = el.collocation_energy(r, a=a, b=b, H1=H, H2=H, alpha1=al1, alpha2=al2)
        assert abs(sol.energy - reference) < 1e-8 * abs(reference) + 10 * sol.error
        series, estimate = el.pair_energy(r, a=a, b=b, H1=H, H2=H, alpha1=al1, alpha2=al2, error=True)
        assert abs(sol.energy - series) <= estimate + 10 * sol.error
        moment = el.torque(r, a=a, b=b, H1=H, H2=H, alpha1=al1, alpha2=al2, error=True)
        assert abs(sol.torques[0] - moment[0]) <= moment[1] + 10 * sol.error
