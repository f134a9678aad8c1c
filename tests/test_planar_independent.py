"""Independent numerical check of the review's section "The trapping of isolated
particles on planar interfaces" (paper lines 57-253) against :mod:`capsym.trapping`.

Nothing here uses the package's derivations (no SymPy, no ``capsym.sections``): every
quantity is rebuilt from the geometry by direct quadrature (scipy.integrate), root finding
(scipy.optimize) or mpmath, and only then compared with the package's public numeric API.

Conventions (as in the package): liquid below, vapour above; the contact angle theta is
measured through the liquid; a sphere of radius a has its centre at z = -a cos(theta), so
the undisturbed interface is the plane z = 0; Young: gamma_SV - gamma_SL = gamma cos(theta0).
"""

from __future__ import annotations

import math

import mpmath
import numpy as np
import pytest
from scipy import integrate, optimize

from capsym.trapping import (
    capillary_force,
    capillary_torque,
    distortion_energy,
    pinned_trapping_energy,
    trapping_energy,
)

TWO_PI = 2.0 * math.pi


# ---------------------------------------------------------------------------------------
# Geometry of a sphere cut by the plane z = 0 (scipy, double precision)
# ---------------------------------------------------------------------------------------


def sphere_cut(a: float, d: float) -> tuple[float, float, float]:
    """Sphere of radius a, centre at z = -d, cut by z = 0.

    Returns (area above z=0, area below z=0, projected hole area), all by quadrature /
    root finding.  The polar angle psi is measured from the sphere's top; the point at psi
    has height z(psi) = -d + a cos(psi) above the plane.
    """

    def height(psi):
        return -d + a * math.cos(psi)

    if height(0.0) <= 0.0:
        psi_c = 0.0
    elif height(math.pi) >= 0.0:
        psi_c = math.pi
    else:
        psi_c = optimize.brentq(height, 0.0, math.pi, xtol=1e-300, rtol=8.9e-16)

    def dA(psi):  # area element of the sphere, integrated over the azimuth
        return TWO_PI * a * a * math.sin(psi)

    above = integrate.quad(dA, 0.0, psi_c, epsabs=0.0, epsrel=2e-14)[0] if psi_c > 0 else 0.0
    below = integrate.quad(dA, psi_c, math.pi, epsabs=0.0, epsrel=2e-14)[0] if psi_c < math.pi else 0.0

    # Hole: horizontal radius rho_c of the sphere at z = 0, i.e. (rho_c, 0, 0) on the sphere.
    if abs(d) >= a:
        rho_c = 0.0
    else:
        rho_c = optimize.brentq(lambda rho: rho * rho + d * d - a * a, 0.0, a, xtol=1e-300, rtol=8.9e-16)
    return above, below, math.pi * rho_c * rho_c


def assembled_trapping_energy(a, theta, gamma, phase, gamma_SL=None):
    """E2 - E1 for a sphere with Young angle theta arriving from ``phase``.

    Solid tensions are chosen consistent with Young's law, using the same immersion
    d = a cos(theta) that positions the sphere.  The intact-interface area (I + P) cancels
    exactly between E1 and E2 and is omitted; the energy is assembled from the area changes
    of each interface type.
    """
    d = a * math.cos(theta)
    if gamma_SL is None:
        gamma_SL = 0.37 * gamma  # any value: it cancels, but keep it on the scale of gamma
    gamma_SV = gamma_SL + gamma * (d / a)
    above, below, hole = sphere_cut(a, d)
    total = 4.0 * math.pi * a * a
    if phase == "preferred":  # the sphere starts in the phase it has the lower energy in
        phase = "liquid" if gamma_SL <= gamma_SV else "vapour"
    if phase == "liquid":  # State 1: all solid wetted by liquid
        dA_SL, dA_SV = below - total, above
    elif phase == "vapour":
        dA_SL, dA_SV = below, above - total
    else:
        raise ValueError(phase)
    dA_LV = -hole
    terms = (gamma_SL * dA_SL, gamma_SV * dA_SV, gamma * dA_LV)
    return sum(terms), terms


# ---------------------------------------------------------------------------------------
# The same in mpmath (for angles near 0 and pi, where double precision cancels)
# ---------------------------------------------------------------------------------------


def assembled_trapping_energy_mp(a, theta, gamma, phase, dps=40):
    with mpmath.workdps(dps):
        a, gamma, th = mpmath.mpf(a), mpmath.mpf(gamma), mpmath.mpf(theta)
        d = a * mpmath.cos(th)
        gamma_SL = mpmath.mpf("0.37")
        gamma_SV = gamma_SL + gamma * d / a
        psi_c = mpmath.findroot(
            lambda p: -d + a * mpmath.cos(p), (mpmath.mpf(0), mpmath.pi), solver="anderson"
        )
        above = mpmath.quad(lambda p: 2 * mpmath.pi * a**2 * mpmath.sin(p), [0, psi_c])
        below = mpmath.quad(lambda p: 2 * mpmath.pi * a**2 * mpmath.sin(p), [psi_c, mpmath.pi])
        rho_c = mpmath.findroot(lambda r: r**2 + d**2 - a**2, (mpmath.mpf(0), a), solver="anderson")
        hole = mpmath.pi * rho_c**2
        total = 4 * mpmath.pi * a**2
        if phase == "preferred":
            phase = "liquid" if gamma_SL <= gamma_SV else "vapour"
        if phase == "liquid":
            dA_SL, dA_SV = below - total, above
        else:
            dA_SL, dA_SV = below, above - total
        return gamma_SL * dA_SL + gamma_SV * dA_SV - gamma * hole


# ---------------------------------------------------------------------------------------
# 1. Trapping energy from first principles, and Young's law by minimisation
# ---------------------------------------------------------------------------------------

THETAS_DOUBLE = [0.3, 0.7, 1.0, math.pi / 2, 2.0, 2.6, math.pi - 0.3]


@pytest.mark.parametrize("phase", ["liquid", "vapour", "preferred"])
@pytest.mark.parametrize("theta", THETAS_DOUBLE)
@pytest.mark.parametrize(("a", "gamma"), [(1.0, 1.0), (2.5e-6, 0.072)])
def test_trapping_energy_from_geometry(a, gamma, theta, phase):
    above, below, hole = sphere_cut(a, a * math.cos(theta))
    # sanity of the independent geometry itself
    assert above + below == pytest.approx(4 * math.pi * a * a, rel=1e-14)
    assert hole <= math.pi * a * a * (1 + 1e-15)
    expected, terms = assembled_trapping_energy(a, theta, gamma, phase)
    got = float(trapping_energy(a, theta, gamma, phase=phase))
    assert got == pytest.approx(expected, rel=1e-12, abs=1e-15 * sum(abs(t) for t in terms))
    assert got <= 0.0


@pytest.mark.parametrize("phase", ["liquid", "vapour", "preferred"])
@pytest.mark.parametrize("theta", [1e-3, 0.05, 1.0, math.pi / 2, math.pi - 0.05, math.pi - 1e-3])
def test_trapping_energy_from_geometry_near_0_and_pi(theta, phase):
    """Near 0 (liquid) or pi (vapour) the wetting and hole terms cancel to O(theta^4):
    assemble the same first-principles energy in mpmath at 40 digits."""
    a, gamma = 1.7, 0.9
    expected = assembled_trapping_energy_mp(a, theta, gamma, phase)
    got = trapping_energy(a, theta, gamma, phase=phase)
    assert abs(float(got) - expected) <= 1e-13 * abs(expected)


def test_youngs_law_by_minimising_E2():
    rng = np.random.default_rng(0)
    a = 1.3
    for _ in range(8):
        gamma = rng.uniform(0.5, 2.0)
        gamma_SL = rng.uniform(0.0, 1.0)
        cos_young = rng.uniform(-0.95, 0.95)
        gamma_SV = gamma_SL + gamma * cos_young

        def E2(d, gamma=gamma, gamma_SL=gamma_SL, gamma_SV=gamma_SV):
            # sphere centre at z = -d; the intact-interface area is a constant and dropped
            above, below, hole = sphere_cut(a, d)
            return gamma_SL * below + gamma_SV * above - gamma * hole

        res = optimize.minimize_scalar(E2, bounds=(-a, a), method="bounded", options={"xatol": 1e-12})
        assert res.success
        cos_theta = res.x / a  # centre at -a cos(theta)
        assert cos_theta == pytest.approx((gamma_SV - gamma_SL) / gamma, abs=1e-6)
        # The energy at the minimum, relative to the sphere wholly in the better-wetting
        # phase, is the package's (preferred-phase) trapping energy.
        E1 = min(gamma_SL, gamma_SV) * 4 * math.pi * a * a
        # (E2 is stationary at the minimum, so this is second order in the minimiser's error)
        theta = math.acos((gamma_SV - gamma_SL) / gamma)
        assert res.fun - E1 == pytest.approx(float(trapping_energy(a, theta, gamma)), rel=1e-12, abs=1e-13)

    # Without a Young angle (|gamma_SV - gamma_SL| > gamma) the minimum sits at the edge:
    # the sphere is not trapped.
    gamma, gamma_SL, gamma_SV = 1.0, 0.2, 1.5

    def E2_dry(d):
        above, below, hole = sphere_cut(a, d)
        return gamma_SL * below + gamma_SV * above - gamma * hole

    res = optimize.minimize_scalar(E2_dry, bounds=(-a, a), method="bounded", options={"xatol": 1e-12})
    assert res.x == pytest.approx(a, abs=1e-6)


# ---------------------------------------------------------------------------------------
# 2. Distortion energy without the small-slope expansion
# ---------------------------------------------------------------------------------------


def exact_excess_area(eps, a, m, phi0=0.0):
    """Exact area excess of h = eps (a/r)^m cos(m(phi - phi0)) over r > a.

    h = Re f(z) with f = eps a^m e^{i m phi0} z^{-m}, so |grad h| = |f'(z)|.  The radius is
    mapped to a finite interval with r = a/s, dA = (a^2/s^3) ds dphi.
    """
    coef = -m * eps * a**m * complex(math.cos(m * phi0), math.sin(m * phi0))

    def integrand(phi, s):
        z = (a / s) * complex(math.cos(phi), math.sin(phi))
        g2 = abs(coef * z ** (-m - 1)) ** 2
        return g2 / (math.sqrt(1.0 + g2) + 1.0) * a * a / s**3  # sqrt(1+g2) - 1, no cancellation

    val, _ = integrate.dblquad(integrand, 0.0, 1.0, 0.0, TWO_PI, epsabs=0.0, epsrel=1e-13)
    return val


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_distortion_energy_is_small_slope_limit(m):
    a, gamma = 1.3, 0.8
    eps = a * np.array([0.16, 0.08, 0.04, 0.02])
    rel = []
    for e in eps:
        exact = gamma * exact_excess_area(e, a, m, phi0=0.4)
        small = float(distortion_energy(e, gamma, m))
        rel.append((exact - small) / small)
    rel = np.array(rel)
    assert np.all(rel < 0)  # sqrt(1+x) - 1 < x/2: the small-slope result overestimates
    slope = np.polyfit(np.log(eps), np.log(np.abs(rel)), 1)[0]
    assert abs(slope - 2.0) < 0.2, (slope, rel)
    # the next term of sqrt(1+x) - 1 = x/2 - x^2/8 gives rel -> -eps^2 m^3 / (a^2 (8m+4))
    assert rel[-1] / eps[-1] ** 2 == pytest.approx(-(m**3) / (a * a * (8 * m + 4)), rel=0.01)


# ---------------------------------------------------------------------------------------
# 3. Force and torque with the exact normal and tangent
# ---------------------------------------------------------------------------------------


class Field:
    """Interface height h = Re f(z) (harmonic), with f and f' given."""

    def __init__(self, f, fp):
        self.f, self.fp = f, fp

    def __add__(self, other):
        return Field(lambda z: self.f(z) + other.f(z), lambda z: self.fp(z) + other.fp(z))

    def h(self, x, y):
        return self.f(complex(x, y)).real

    def grad(self, x, y):
        w = self.fp(complex(x, y))
        return w.real, -w.imag  # Cauchy-Riemann


def monopole(b0, a):
    return Field(lambda z: b0 * np.log(z / a), lambda z: b0 / z)


def cos_dipole(b1, a):
    return Field(lambda z: b1 * a / z, lambda z: -b1 * a / z**2)


def sin_dipole(d1, a):
    return Field(lambda z: 1j * d1 * a / z, lambda z: -1j * d1 * a / z**2)


def mode(q, a, m, phi0=0.0):
    c = q * a**m * complex(math.cos(m * phi0), math.sin(m * phi0))
    return Field(lambda z: c * z ** (-m), lambda z: -m * c * z ** (-m - 1))


def contact_line_force_torque(field, a, gamma):
    """F = gamma oint m ds and T = gamma oint C x m ds along C(phi) = (a cos, a sin, h)."""

    def integrand(phi):
        c, s = math.cos(phi), math.sin(phi)
        x, y = a * c, a * s
        hx, hy = field.grad(x, y)
        C = np.array([x, y, field.h(x, y)])
        dC = np.array([-y, x, -hx * y + hy * x])  # dC/dphi
        ds = np.linalg.norm(dC)
        t = dC / ds
        n = np.array([-hx, -hy, 1.0])
        n /= np.linalg.norm(n)  # upward unit normal of z = h(x, y)
        mv = np.cross(t, n)
        return np.concatenate([mv * ds, np.cross(C, mv) * ds])

    val, _ = integrate.quad_vec(integrand, 0.0, TWO_PI, epsabs=1e-16, epsrel=1e-13)
    return gamma * val[:3], gamma * val[3:]


def test_fields_are_what_they_claim():
    """Guard the helpers: heights against the polar forms, gradients against differences."""
    a = 1.1
    rng = np.random.default_rng(0)
    for _ in range(5):
        r, phi = rng.uniform(a, 3 * a), rng.uniform(0, TWO_PI)
        x, y = r * math.cos(phi), r * math.sin(phi)
        cases = [
            (monopole(0.3, a), 0.3 * math.log(r / a)),
            (cos_dipole(0.3, a), 0.3 * a / r * math.cos(phi)),
            (sin_dipole(0.3, a), 0.3 * a / r * math.sin(phi)),
            (mode(0.3, a, 3, 0.2), 0.3 * (a / r) ** 3 * math.cos(3 * (phi - 0.2))),
        ]
        for field, h_polar in cases:
            assert field.h(x, y) == pytest.approx(h_polar, rel=1e-12, abs=1e-14)
            k = 1e-6
            fd = (
                (field.h(x + k, y) - field.h(x - k, y)) / (2 * k),
                (field.h(x, y + k) - field.h(x, y - k)) / (2 * k),
            )
            assert np.allclose(field.grad(x, y), fd, rtol=1e-7, atol=1e-9)


AMPS = np.array([0.08, 0.04, 0.02, 0.01])


def _order(amps, errs, floor):
    """Observed order of errs in amps (log-log slope); inf if everything is at roundoff."""
    errs = np.asarray(errs)
    if np.all(errs <= floor):
        return math.inf
    return np.polyfit(np.log(amps), np.log(np.maximum(errs, floor)), 1)[0]


@pytest.mark.parametrize(
    "case",
    ["monopole", "cos_dipole", "sin_dipole", "quadrupole", "mixed"],
)
def test_force_and_torque_exact_vs_linear(case):
    a, gamma = 1.3, 0.7
    errs, firsts = [], []
    for A in a * AMPS:
        b0 = b1 = d1 = 0.0
        if case == "monopole":
            b0 = A
            field = monopole(b0, a)
        elif case == "cos_dipole":
            b1 = A
            field = cos_dipole(b1, a)
        elif case == "sin_dipole":
            d1 = A
            field = sin_dipole(d1, a)
        elif case == "quadrupole":
            field = mode(A, a, 2, 0.3)
        else:
            b0, b1, d1 = 0.6 * A, -0.8 * A, 0.5 * A
            field = monopole(b0, a) + cos_dipole(b1, a) + sin_dipole(d1, a) + mode(0.9 * A, a, 2, 0.3)
        F, T = contact_line_force_torque(field, a, gamma)
        F_pkg = np.asarray(capillary_force(gamma, b0), dtype=float)
        T_pkg = np.asarray(capillary_torque(a, gamma, b1, d1), dtype=float)
        assert F_pkg.shape == (3,) and T_pkg.shape == (3,)
        errs.append(max(np.max(np.abs(F - F_pkg)), np.max(np.abs(T - T_pkg)) / a) / gamma)
        firsts.append(max(np.max(np.abs(F_pkg)), np.max(np.abs(T_pkg)) / a) / gamma)
    errs = np.array(errs)
    # the package's first-order result is not trivially zero where it should not be
    if case != "quadrupole":
        assert min(firsts) > 0.5 * a * AMPS[-1]
    # error / amplitude -> 0, at order >= 2 in the amplitude
    ratio = errs / (a * AMPS)
    assert ratio[-1] < 0.2 * ratio[0] or np.all(errs < 1e-13 * a)
    order = _order(AMPS, errs, floor=1e-13 * a)
    assert order >= 1.9, (case, order, errs)


@pytest.mark.parametrize(
    "fields",
    [
        [(2, 1.0, 0.3)],
        [(3, 1.0, -0.7)],
        [(2, 1.0, 0.3), (3, -0.6, 1.1)],  # two modes interact at second order
        [(2, 0.7, 0.0), (3, 0.5, 0.2), (4, 0.9, 0.5)],
    ],
)
def test_higher_modes_no_first_order_force_or_torque(fields):
    a, gamma = 0.9, 1.2
    sizes = []
    for A in a * AMPS:
        field = None
        for m, c, phi0 in fields:
            f = mode(c * A, a, m, phi0)
            field = f if field is None else field + f
        F, T = contact_line_force_torque(field, a, gamma)
        sizes.append(max(np.max(np.abs(F)), np.max(np.abs(T)) / a) / gamma)
    sizes = np.array(sizes)
    # package: modes of order >= 2 exert none
    assert np.allclose(capillary_force(gamma, 0.0), 0.0, atol=0)
    assert np.allclose(capillary_torque(a, gamma, 0.0, 0.0), 0.0, atol=0)
    ratio = sizes / (a * AMPS)  # -> 0: nothing at first order
    assert (ratio[-1] < 0.2 * ratio[0] and ratio[-1] < 0.01) or np.all(sizes < 1e-13 * a), sizes
    order = _order(AMPS, sizes, floor=1e-13 * a)
    assert order >= 1.9, (fields, order, sizes)


# ---------------------------------------------------------------------------------------
# 4. The pinned sphere's hole and wetted areas
# ---------------------------------------------------------------------------------------


def pinned_hole_area(a, theta, h):
    """Projected area inside the contact line z(phi) = a cos(theta) + h cos 2phi on the sphere."""

    def half_rho2(phi):
        z = a * math.cos(theta) + h * math.cos(2 * phi)
        return 0.5 * (a * a - z * z)

    return integrate.quad(half_rho2, 0.0, TWO_PI, epsabs=0.0, epsrel=2e-14, limit=200)[0]


def pinned_vapour_area(a, theta, h):
    """Area of the sphere above that contact line, by 2-D quadrature in (psi, phi)."""

    def psi_c(phi):
        return math.acos((a * math.cos(theta) + h * math.cos(2 * phi)) / a)

    val, _ = integrate.dblquad(
        lambda psi, phi: a * a * math.sin(psi), 0.0, TWO_PI, 0.0, psi_c, epsabs=0.0, epsrel=1e-13
    )
    return val


def quadrupole_small_slope_excess(R, h):
    """(1/2) int_{r>R} |grad h|^2 dA for h = h (R/r)^2 cos 2phi, by 2-D quadrature."""
    field = mode(h, R, 2)

    def integrand(phi, s):
        r = R / s
        gx, gy = field.grad(r * math.cos(phi), r * math.sin(phi))
        return 0.5 * (gx * gx + gy * gy) * R * R / s**3

    return integrate.dblquad(integrand, 0.0, 1.0, 0.0, TWO_PI, epsabs=0.0, epsrel=1e-13)[0]


PINNED = [(0.6, f) for f in (0.0, 0.05, 0.3, 0.9)] + [(math.pi / 2, 0.4), (2.2, 0.05), (2.2, 0.8)]


@pytest.mark.parametrize(("theta", "frac"), PINNED)
def test_pinned_hole_and_vapour_area(theta, frac):
    a = 1.4
    h = frac * a * (1 - abs(math.cos(theta)))  # keeps |z| < a
    hole = pinned_hole_area(a, theta, h)
    # The package's hole pi a^2 sin^2 - pi h^2/2 is exact for this parametrisation (the
    # integrand is a trigonometric polynomial): no O(h^4) remainder, even at large h.
    assert hole == pytest.approx(math.pi * a * a * math.sin(theta) ** 2 - math.pi * h * h / 2, rel=1e-13)
    # The vapour-side area does not depend on the undulation at all.
    assert pinned_vapour_area(a, theta, h) == pytest.approx(TWO_PI * a * a * (1 - math.cos(theta)), rel=1e-12)


@pytest.mark.parametrize("phase", ["liquid", "vapour", "preferred"])
@pytest.mark.parametrize(("theta", "theta0"), [(0.9, None), (1.2, 0.8), (2.1, None), (2.1, 2.5), (1.0, 2.0)])
def test_pinned_trapping_energy_assembled(theta, theta0, phase):
    a, gamma = 1.4, 0.6
    t0 = theta if theta0 is None else theta0
    for frac in (0.0, 0.02, 0.1):
        h = frac * a * math.sin(theta)
        A_SV = pinned_vapour_area(a, theta, h)
        A_SL = 4 * math.pi * a * a - A_SV
        hole = pinned_hole_area(a, theta, h)
        dist = gamma * quadrupole_small_slope_excess(a * math.sin(theta), h)
        assert dist == pytest.approx(gamma * math.pi * h * h, rel=1e-12, abs=1e-300)
        wet = gamma * math.cos(t0)  # gamma_SV - gamma_SL
        start = phase if phase != "preferred" else ("liquid" if wet >= 0 else "vapour")
        wetting = wet * A_SV if start == "liquid" else -wet * A_SL
        expected = wetting - gamma * hole + dist
        got = float(pinned_trapping_energy(a, theta, gamma, h, theta0=theta0, phase=phase))
        assert got == pytest.approx(expected, rel=1e-12, abs=1e-14 * gamma * a * a)
        # a contact line projecting onto a circle: hole pi (a sin theta)^2 exactly
        circle = wetting - gamma * math.pi * (a * math.sin(theta)) ** 2 + dist
        got_c = float(
            pinned_trapping_energy(a, theta, gamma, h, theta0=theta0, phase=phase, contact_line="circle")
        )
        assert got_c == pytest.approx(circle, rel=1e-12, abs=1e-14 * gamma * a * a)


# ---------------------------------------------------------------------------------------
# 5. Hard angles against mpmath at 50 digits
# ---------------------------------------------------------------------------------------

HARD = [1e-8, 1e-4, math.pi - 1e-6, math.pi / 2, 0.0, math.pi]


def _reference(a, theta, gamma, phase, dps=50):
    with mpmath.workdps(dps):
        t = mpmath.mpf(theta)  # exactly the same float
        c = mpmath.cos(t)
        if phase == "preferred":
            phase = "liquid" if c >= 0 else "vapour"
        s = -1 if phase == "liquid" else 1
        return -mpmath.mpf(gamma) * mpmath.pi * mpmath.mpf(a) ** 2 * (1 + s * c) ** 2


@pytest.mark.parametrize("phase", ["liquid", "vapour", "preferred"])
@pytest.mark.parametrize("theta", HARD)
@pytest.mark.parametrize(("a", "gamma"), [(1.0, 1.0), (3.7e-6, 0.072)])
def test_trapping_energy_hard_angles(a, gamma, theta, phase):
    ref = _reference(a, theta, gamma, phase)
    got = float(trapping_energy(a, theta, gamma, phase=phase))
    if ref == 0:
        assert got == 0.0
    else:
        assert abs(mpmath.mpf(got) - ref) <= 1e-13 * abs(ref), (got, ref)
    # the package's own mpmath path at 50 digits, against the same formula at 150 digits
    # (at 50 digits 1 -+ cos(theta) itself cancels up to 32 digits at these angles)
    got50 = trapping_energy(a, theta, gamma, phase=phase, dps=50)
    ref = _reference(a, theta, gamma, phase, dps=150)
    with mpmath.workdps(50):
        if ref == 0:
            assert got50 == 0
        else:
            assert abs(mpmath.mpf(got50) - ref) <= mpmath.mpf(10) ** -45 * abs(ref), (got50, ref)


def test_trapping_energy_hard_angles_vectorised():
    th = np.array(HARD)
    got = trapping_energy(2.0, th, 0.5, phase="liquid")
    for g, t in zip(got, HARD, strict=True):
        ref = _reference(2.0, t, 0.5, "liquid")
        assert abs(mpmath.mpf(float(g)) - ref) <= 1e-13 * abs(ref)
