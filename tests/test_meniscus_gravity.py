"""The meniscus solver with gravity, (laplacian - 1/lc^2) h = 0, against independent solutions.

References: the pinned disk's K_n mode and its energy in closed form (result
``meniscus.gravity_disk``, evaluated here with mpmath at 30 digits); a disk in a circular
container (K_n and I_n, mpmath); two pinned disks by K_n multipoles and Graf's addition
theorem (``tests/gravity_multipoles.py``, no shared code); a free disk's heave and tilt
(result ``meniscus.gravity_free``); the Laplace solver and ``capsym.pair`` as lc -> infinity;
the stress forces against finite differences of the energy.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest

from capsym import pair
from capsym.meniscus import (
    Circle,
    Curve,
    Ellipse,
    Particle,
    Polygon,
    Saddle,
    Tilt,
    quadrupole,
    solve,
    undulation,
)

sys.path.insert(0, str(Path(__file__).parent))  # the multipole reference lives beside the tests
DIGITS = 30  # mpmath's precision for the references, set in each test that uses it (mp.workdps)


def _disk_energy(n, h, a, lc):
    """(pi/2)(1 + delta_n0) h^2 x (K_(n-1)(x) + K_(n+1)(x)) / (2 K_n(x)), x = a/lc, gamma = 1."""
    with mp.workdps(DIGITS):
        x = mp.mpf(a) / lc
        k = mp.besselk
        return (
            mp.pi
            / 2
            * (2 if n == 0 else 1)
            * mp.mpf(h) ** 2
            * x
            * (k(n - 1, x) + k(n + 1, x))
            / (2 * k(n, x))
        )


def _warped_circle(centre, a, warp=0.3):
    """The circle r = a as a Curve whose parameter theta is not the polar angle: phi = theta + warp sin(theta)."""
    cz = complex(*centre)

    def points(t):
        z = cz + a * np.exp(1j * (t + warp * np.sin(t)))
        return z.real, z.imag

    return Curve(points, centre=centre)


@pytest.mark.parametrize("n", [0, 1, 2, 3, 4])
@pytest.mark.parametrize("a_over_lc", [1e-3, 1e-2, 0.1, 1.0, 3.0, 10.0])
def test_one_pinned_disk_matches_the_closed_form(n, a_over_lc):
    a, h = 0.7, 0.1
    lc = a / a_over_lc
    data = h if n == 0 else undulation(n, h, 0.4)
    sol = solve([Particle(Circle((0.2, -0.1), a), data, free=False)], lc=lc, tol=1e-12)
    ref = float(_disk_energy(n, h, a, lc))
    assert abs(sol.self_energies[0] - ref) <= 1e-11 * ref
    assert abs(sol.self_energies[0] - ref) <= sol.self_error + 1e-15 * ref
    # the height: H K_n(r/lc)/K_n(a/lc) cos n(phi - phase)
    r, phi = np.array([1.0001 * a, 1.001 * a, 1.05 * a, 1.5 * a, 3 * a]), np.array([0.3, 1.0, 0.3, 2.0, -1.0])
    z = 0.2 - 0.1j + r * np.exp(1j * phi)
    k = mp.besselk
    with mp.workdps(DIGITS):
        exact = [
            float(h * k(n, rk / lc) / k(n, a / lc) * mp.cos(n * (pk - 0.4)))
            for rk, pk in zip(r, phi, strict=True)
        ]
    assert sol.height(z.real, z.imag) == pytest.approx(exact, abs=1e-10 * h)
    # the slope: radial K_n' = -(K_(n-1) + K_(n+1))/2, and the angular part
    with mp.workdps(DIGITS):
        radial = [
            float(
                -h
                * (k(n - 1, rk / lc) + k(n + 1, rk / lc))
                / (2 * lc * k(n, a / lc))
                * mp.cos(n * (pk - 0.4))
            )
            for rk, pk in zip(r, phi, strict=True)
        ]
        angular = [
            float(-h * n * k(n, rk / lc) / (rk * k(n, a / lc)) * mp.sin(n * (pk - 0.4)))
            for rk, pk in zip(r, phi, strict=True)
        ]
    gx = np.array(radial) * np.cos(phi) - np.array(angular) * np.sin(phi)
    gy = np.array(radial) * np.sin(phi) + np.array(angular) * np.cos(phi)
    slope = sol.slope(z.real, z.imag)
    scale = h * max(1.0, n) / min(a, lc)
    # within 1e-4 of the size the gravity part's gradient (log-singular kernel) is summed on
    # the curve refined at most 1024 times: 1e-6 there, 1e-8 from 1e-3 of the size on
    assert slope[0] == pytest.approx([gx[0], gy[0]], abs=1e-6 * scale)
    assert slope[1:, 0] == pytest.approx(gx[1:], abs=1e-8 * scale)
    assert slope[1:, 1] == pytest.approx(gy[1:], abs=1e-8 * scale)


@pytest.mark.parametrize("n", [0, 2, 3])
@pytest.mark.parametrize("a_over_lc", [1e-2, 1.0, 5.0])
def test_the_general_quadrature_on_a_reparametrised_circle(n, a_over_lc):
    """A Curve whose parameter is not the polar angle: Kress's self blocks and Maue's operator, no Fourier shortcut."""
    a, h = 1.0, 0.1
    lc = a / a_over_lc
    warp = 0.3

    def data(t):
        return h * np.cos(n * (t + warp * np.sin(t)))

    sol = solve([Particle(_warped_circle((0.0, 0.0), a, warp), data, free=False)], lc=lc, tol=1e-11)
    ref = float(_disk_energy(n, h, a, lc))
    assert abs(sol.self_energies[0] - ref) <= 1e-10 * ref


@pytest.mark.parametrize("a_over_lc", [0.1, 1.0, 4.0])
def test_a_disk_in_a_circular_container(a_over_lc):
    a, big, h, n = 1.0, 3.0, 0.1, 2
    lc = a / a_over_lc
    sol = solve(
        [Particle(Circle((0, 0), a), quadrupole(h), free=False)],
        container=Circle((0, 0), big),
        lc=lc,
        tol=1e-12,
    )
    k, i = mp.besselk, mp.besseli
    with mp.workdps(DIGITS):
        x, y = mp.mpf(a) / lc, mp.mpf(big) / lc

        def radial(s):  # the mode vanishing on r = R, 1 on r = a
            return (k(n, s) * i(n, y) - i(n, s) * k(n, y)) / (k(n, x) * i(n, y) - i(n, x) * k(n, y))

        slope = mp.diff(radial, x) / lc
        total = float(-mp.pi / 2 * h**2 * a * slope)
    assert sol.total_energy == pytest.approx(total, rel=1e-11)


def test_a_free_disk_heaves_and_tilts_against_the_displaced_liquid():
    a, lc, hflat, dip = 1.0, 0.8, 0.05, 0.03
    sol = solve([Particle(Circle((0, 0), a), hflat + undulation(1, dip), free=True)], lc=lc, tol=1e-12)
    k = mp.besselk
    with mp.workdps(DIGITS):
        x = mp.mpf(a) / lc
        q0 = x * k(1, x) / k(0, x)
        heave = float(-2 * hflat * q0 / (2 * q0 + x**2))  # meniscus.gravity_free: E stationary in C
        q1 = x * (k(0, x) + k(2, x)) / (2 * k(1, x))
        # E_p = (pi/2)(d + p a)^2 q1 + (p^2/2)(pi a^2 + pi a^4/(4 lc^2)), stationary in p
        tilt = float(-dip * q1 / (a * q1 + a * (1 + x**2 / 4)))
    assert sol.heave[0] == pytest.approx(heave, rel=1e-11)
    assert sol.tilt[0] == pytest.approx([tilt, 0.0], rel=1e-11, abs=1e-15)


@pytest.mark.parametrize("lc", [0.3, 1.0, 10.0])
@pytest.mark.parametrize("gap", [1e-2, 1e-1, 1.0, 10.0, 100.0])
def test_two_pinned_disks_match_graf_multipoles(lc, gap):
    from gravity_multipoles import converged

    d = 2.0 + gap
    f1 = {0: 0.05, 1: 0.015, 2: 0.05 * np.exp(-2j * 0.3)}
    f2 = {0: -0.02, 2: 0.035 * np.exp(-2j * 0.2), 3: 0.01}
    ref, ref_err = converged(f1, f2, 1.0, 1.0, d, lc)
    particles = [
        Particle(Circle((0, 0), 1.0), 0.05 + undulation(1, 0.03) + quadrupole(0.1, 0.3), free=False),
        Particle(Circle((d, 0), 1.0), -0.02 + quadrupole(0.07, 0.2) + undulation(3, 0.02), free=False),
    ]
    sol = solve(particles, lc=lc)
    assert abs(sol.energy - ref) <= 1e-10 * abs(ref)
    assert abs(sol.energy - ref) <= sol.error + ref_err


@pytest.mark.parametrize("free", [True, False, "heave"])
def test_stress_forces_are_the_energy_derivatives(free):
    particles = [
        Particle(Ellipse((0, 0), 1.5, 0.7, 0.3), quadrupole(0.1, 0.3) + 0.05, free=free),
        Particle(Circle((2.9, 0.4), 1.0), quadrupole(0.07, 0.2) + undulation(1, 0.03), free=free),
    ]
    sol = solve(particles, lc=1.0, tol=1e-11)
    forces, torques = sol.forces_from_energy()
    scale = np.max(np.abs(sol.forces))
    assert sol.forces == pytest.approx(forces, abs=1e-8 * scale)
    assert sol.torques == pytest.approx(torques, abs=1e-8 * scale)
    assert np.sum(sol.forces, axis=0) == pytest.approx([0, 0], abs=1e-10 * scale)


@pytest.mark.parametrize("gap", [1e-2, 0.3, 3.0])
def test_free_circles_tend_to_the_laplace_pair_as_lc_grows(gap):
    r12 = 2 + gap
    particles = [
        Particle(Circle((0, 0), 1.0), quadrupole(0.1, 0.3)),
        Particle(Circle((r12, 0), 1.0), quadrupole(0.07, 0.2)),
    ]
    sol = solve(particles, lc=1e8)
    ref = pair.energy(r12, a=1.0, h1=0.1, h2=0.07, alpha1=0.3, alpha2=0.2, tol=1e-13)
    assert abs(sol.energy - ref) <= 1e-10 * abs(ref)
    laplace = solve(particles)
    assert sol.forces == pytest.approx(laplace.forces, rel=1e-8, abs=1e-12)
    assert sol.tilt == pytest.approx(laplace.tilt, rel=1e-7, abs=1e-13)


def test_pinned_footprints_tend_to_laplace_like_one_over_log_lc():
    """Pinned footprints carry net vertical forces in the Laplace solve (its logarithms, summing to zero).

    With gravity each is a K0 monopole, K0(r/lc) ~ ln(2 lc / r) - gamma: the energy reaches the
    Laplace one only as 1/ln(lc), (E - E_Laplace) ln(lc) tending to a constant.
    """
    particles = [
        Particle(Ellipse((0, 0), 1.4, 0.6, 0.2), quadrupole(0.1, 0.3), free=False),
        Particle(
            Polygon([(2.2, -0.5), (3.4, -0.5), (3.4, 0.6), (2.2, 0.6)], corner_radius=0.2),
            quadrupole(0.05),
            free=False,
        ),
    ]
    laplace = solve(particles, tol=1e-9).energy
    scaled = [(solve(particles, lc=lc, tol=1e-9).energy - laplace) * math.log(lc) for lc in (1e8, 1e16, 1e32)]
    assert abs(scaled[2] - scaled[1]) < 0.6 * abs(scaled[1] - scaled[0])
    assert scaled[2] == pytest.approx(scaled[1], rel=0.01)


def test_the_limit_that_does_not_exist_a_pinned_flat_contact_line():
    """Pinned at height H, the energy falls like pi H^2 / ln(2 lc / a): no Laplace limit (there h = H)."""
    sol = solve([Particle(Circle((0, 0), 1.0), 0.1, free=False)], lc=1e8)
    ref = float(_disk_energy(0, 0.1, 1.0, 1e8))
    assert sol.self_energies[0] == pytest.approx(ref, rel=1e-11)
    assert sol.self_energies[0] > 0.01 * math.pi * 0.1**2 / math.log(2e8) * 0.9


@pytest.mark.parametrize("a_over_lc", [0.1, 1.0])
def test_convergence_is_spectral_for_an_ellipse(a_over_lc):
    """Nodes against error (``capsym bench meniscus``): each 16 more nodes gain >= 2.5 digits."""
    from capsym.meniscus.benchmark import _at_scale

    p = [Particle(Ellipse((0, 0), 1.0, 0.5), quadrupole(0.1, 0.2), free=False)]
    lc = 1.0 / a_over_lc
    reference = _at_scale(p, 2.25, lc=lc, energy="self")[0]
    rows = [_at_scale(p, s, lc=lc, energy="self") for s in (0.25, 0.5, 0.75)]
    errors = [abs(e - reference) / abs(reference) for e, _ in rows]
    nodes = [n for _, n in rows]
    assert nodes == sorted(nodes) and nodes[-1] - nodes[0] <= 40
    assert errors[0] > 300 * errors[1] > 300**2 * errors[2]  # geometric, not algebraic
    assert errors[2] < 1e-8


def test_harmonic_hosts_are_refused_with_gravity():
    p = [Particle(Circle((0, 0), 1.0), quadrupole(0.1))]
    for host in (Tilt(0.1), Saddle(0.2)):
        with pytest.raises(ValueError, match="does not"):
            solve(p, host=host, lc=1.0)
    for lc in (0.0, -1.0, float("nan"), True, "1"):
        with pytest.raises(ValueError, match="lc must be"):
            solve(p, lc=lc)


def test_an_unresolvable_capillary_length_is_refused():
    with pytest.raises(ValueError, match=r"particle 0 needs .* nodes"):
        solve([Particle(Circle((0, 0), 1.0), quadrupole(0.1))], lc=1e-3)


def test_the_gmres_path_gives_the_direct_answer(monkeypatch):
    from capsym.meniscus import gravity

    particles = [
        Particle(Circle((0, 0), 1.0), quadrupole(0.1, 0.3)),
        Particle(Ellipse((2.6, 0.3), 1.2, 0.5, 0.4), quadrupole(0.07) + 0.02, free=False),
        Particle(Circle((0.4, 2.4), 0.8), undulation(3, 0.05), free="heave"),
    ]
    direct = solve(particles, lc=1.5, tol=1e-10)
    monkeypatch.setattr(gravity, "DIRECT", 10)
    iterative = solve(particles, lc=1.5, tol=1e-10)
    assert iterative.energy == pytest.approx(direct.energy, rel=1e-11)
    assert iterative.forces == pytest.approx(direct.forces, rel=1e-9, abs=1e-14)


@pytest.mark.parametrize("lc", [0.5, 2.0])
@pytest.mark.parametrize("d", [1.52, 1.6, 2.0, 4.0])
def test_a_disk_beside_a_post_matches_the_multipoles(lc, d):
    """A pinned disk (a = 0.5) beside a post (Rm = 1, psi = 0.2) with its decaying K0 host."""
    from gravity_multipoles import disk_near_post

    from capsym.meniscus import Micropost

    host = Micropost(1.0, 0.2).with_gravity(lc).moved((d, 0.0))
    particle = Particle(Circle((0, 0), 0.5), quadrupole(0.05, 0.3) + undulation(1, 0.02), free=False)
    sol = solve([particle], host=host, lc=lc, tol=1e-12)

    def data(phi):
        return 0.05 * np.cos(2 * (phi - 0.3)) + 0.02 * np.cos(phi)

    def field(z):
        return host.value(z), host.gradient(z)

    modes, coarse = 64, disk_near_post(data, 0.5, 1.0, d, lc, field, modes=64)
    while True:  # modes doubled until the expansion has converged
        modes *= 2
        fine = disk_near_post(data, 0.5, 1.0, d, lc, field, modes=modes)
        if abs(fine - coarse) < 1e-14 * abs(fine) or modes >= 512:
            break
        coarse = fine
    assert abs(fine - coarse) < 1e-13 * abs(fine)
    assert sol.energy == pytest.approx(fine, rel=1e-11)
    assert abs(sol.energy - fine) <= sol.error + abs(fine - coarse) + 1e-15 * abs(fine)


def test_a_free_disk_beside_a_post_stress_is_the_energy_derivative():
    from capsym.meniscus import Micropost

    p = [Particle(Ellipse((2.6, 0.4), 0.6, 0.3, 0.5), quadrupole(0.05, 0.2), free=True)]
    sol = solve(p, host=Micropost(1.0, 0.2), lc=1.5, tol=1e-11)
    forces, torques = sol.forces_from_energy()
    assert sol.forces == pytest.approx(forces, rel=1e-7, abs=1e-12)
    assert sol.torques == pytest.approx(torques, rel=1e-7, abs=1e-12)
    with pytest.raises(ValueError, match="Hm=0"):
        solve(p, host=Micropost(1.0, 0.2, Hm=0.3), lc=1.5)


def test_the_fast_multipole_path_gives_the_assembled_answer(monkeypatch):
    from capsym.meniscus import gravity

    particles = [
        Particle(Circle((0, 0), 1.0), quadrupole(0.1, 0.3)),
        Particle(Ellipse((2.6, 0.3), 1.2, 0.5, 0.4), quadrupole(0.07) + 0.02, free=False),
        Particle(Circle((0.4, 2.4), 0.8), undulation(3, 0.05), free="heave"),
    ]
    for lc in (0.7, 1e6):
        assembled = solve(particles, lc=lc, tol=1e-10)
        with monkeypatch.context() as patch:
            patch.setattr(gravity, "DENSE", 10)
            fast = solve(particles, lc=lc, tol=1e-10)
        assert fast.energy == pytest.approx(assembled.energy, rel=1e-10)
        assert fast.forces == pytest.approx(assembled.forces, rel=1e-8, abs=1e-13)
        assert fast.heave == pytest.approx(assembled.heave, rel=1e-9, abs=1e-13)
