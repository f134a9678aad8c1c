"""The boundary-integral solver for a particle near a micropost: the layer against a known
harmonic field, pinning, force and torque balance, the energy and the closures, convergence
and the error bound, hard geometries, validation."""

import math

import numpy as np
import pytest

from capsym.curvature import curvature_energy
from capsym.greens import _dirichlet, annulus_green, particle_near_post

BASE = {"Rm": 1.0, "Rring": 20.0, "a": 0.1, "L0": 3.0, "h_qp": 1e-3, "psi": 0.2}


def _on_circle(L0, r, phi):
    X, Y = L0 + r * np.cos(phi), r * np.sin(phi)
    return np.hypot(X, Y), np.arctan2(Y, X)


def test_the_layer_reproduces_a_greens_function_sourced_inside_the_particle():
    # G(., x*) with x* inside the particle is harmonic outside it and zero on both circles:
    # given its trace on the contact line, the layer must rebuild it everywhere.
    Rm, Rring, a, L0 = 1.0, 4.0, 0.5, 2.0
    star = _on_circle(L0, 0.3 * a, 0.7)

    def values(phi):
        return annulus_green(*_on_circle(L0, a, phi), *star, Rm=Rm, Rring=Rring)

    solved = _dirichlet(Rm, Rring, a, L0, values, 65)
    rng = np.random.default_rng(0)
    r, phi = rng.uniform(a, 1.2, 40), rng.uniform(0, 2 * np.pi, 40)
    L, theta = _on_circle(L0, r, phi)
    keep = (L > Rm) & (L < Rring)
    got = solved.disturbance(L[keep], theta[keep])
    want = annulus_green(L[keep], theta[keep], *star, Rm=Rm, Rring=Rring)
    np.testing.assert_allclose(got, want, atol=1e-12)


def test_pinned_on_the_contact_line_the_post_and_the_ring():
    s = particle_near_post(**BASE, Hm=0.5)
    phi = np.linspace(0, 2 * np.pi, 37)
    L, theta = _on_circle(BASE["L0"], BASE["a"], phi)
    line = (
        s.heave
        + BASE["a"] * (s.tilt[0] * np.cos(phi) + s.tilt[1] * np.sin(phi))
        + BASE["h_qp"] * np.cos(2 * phi)
    )
    np.testing.assert_allclose(s.height(L, theta), line, atol=1e-14)
    theta = np.linspace(0, 2 * np.pi, 13)
    np.testing.assert_allclose(s.height(1.0, theta), 0.5, atol=1e-15)
    np.testing.assert_allclose(s.height(20.0, theta), s.host(20.0), atol=1e-15)
    # the particle takes up the host's height and slope at its centre
    assert s.heave == pytest.approx(s.host(3.0), abs=1e-4)
    assert s.tilt[0] == pytest.approx(-s.slope / 3.0, rel=1e-3) and abs(s.tilt[1]) < 1e-14


def test_free_particle_minimises_the_energy_over_heave_and_tilt():
    s = particle_near_post(**BASE, N=33)
    step = 1e-4
    for k, shift in enumerate(((step, 0, 0), (0, step, 0), (0, 0, step))):
        energies = []
        for sign in (-1, 1):
            heave = s.heave + sign * shift[0]
            tilt = (s.tilt[0] + sign * shift[1], s.tilt[1] + sign * shift[2])
            energies.append(particle_near_post(**BASE, N=33, heave=heave, tilt=tilt).energy)
        assert min(energies) > s.energy, k
        slope = (energies[1] - energies[0]) / (2 * step)
        curvature = (energies[1] + energies[0] - 2 * s.energy) / step**2
        assert abs(slope) < 1e-8 * curvature * step


def test_planar_limit_is_the_distortion_energy():
    s = particle_near_post(**{**BASE, "psi": 0.0, "L0": 10.0})
    assert s.energy == pytest.approx(math.pi * 1e-6, rel=1e-8)  # gamma pi h_qp^2


def _coupling(L0, a):
    """The part of the energy bilinear in h_qp and the host (E is a quadratic form)."""
    plus = particle_near_post(**{**BASE, "L0": L0, "a": a})
    minus = particle_near_post(**{**BASE, "L0": L0, "a": a, "h_qp": -BASE["h_qp"]})
    return (plus.energy - minus.energy) / 2, plus


@pytest.mark.parametrize("L0", [1.5, 3.0, 8.0])
def test_the_exact_energy_supports_the_pinned_closure(L0):
    exact, s = _coupling(L0, 0.05)
    pinned = curvature_energy(s.dc0, a=0.05, h=BASE["h_qp"]) - curvature_energy(s.dc0, a=0.05, h=0.0)
    paper = curvature_energy(s.dc0, a=0.05, h=BASE["h_qp"], closure="paper")
    assert exact / pinned == pytest.approx(1, abs=5e-3)
    assert exact / paper == pytest.approx(2, abs=1e-2)


def test_the_coupling_approaches_energy_22_as_a_to_the_fourth():
    deviation = []
    sizes = np.array([0.4, 0.2, 0.1, 0.05])  # the correction is O((a/L0)^4), as the paper says
    for a in sizes:
        exact, s = _coupling(3.0, a)
        deviation.append(abs(exact / (-math.pi * a**2 * BASE["h_qp"] * s.dc0) - 1))
    rate = np.polyfit(np.log(sizes), np.log(deviation), 1)[0]
    assert rate == pytest.approx(4, abs=0.2)


def test_the_pinning_cost_of_a_flat_disk():
    s = particle_near_post(**{**BASE, "h_qp": 0.0, "a": 0.05})
    assert s.energy == pytest.approx(math.pi * s.dc0**2 * 0.05**4 / 8, rel=2e-2)


def test_exponential_convergence_and_an_honest_error_bound():
    reference = particle_near_post(**BASE, N=129)
    L, theta = _on_circle(3.0, np.array([0.1, 0.12, 0.2, 0.5]), np.array([0.3, 1.0, 2.0, 3.0]))
    errors = []
    for N in (5, 9, 13, 17):
        s = particle_near_post(**BASE, N=N)
        actual = np.max(np.abs(s.height(L, theta) - reference.height(L, theta)))
        assert actual <= s.error * (1 + 1e-6) + 1e-17
        errors.append(actual)
    rate = np.polyfit([5, 9, 13, 17], np.log(errors), 1)[0]
    assert rate < -1.0  # faster than e^-N
    assert abs(particle_near_post(**BASE, N=17).energy - reference.energy) <= 1e-14


@pytest.mark.parametrize(
    "geometry",
    [
        {"L0": 1.11},  # gap to the post a/10
        {"L0": 19.89},  # gap to the ring a/10
        {"Rring": 1.3, "L0": 1.15},  # thin annulus
        {"Rring": 1e5},  # large ring
        {"a": 1.0, "L0": 2.5, "Rring": 5.0},  # large particle
    ],
)
def test_hard_geometries(geometry):
    s = particle_near_post(**{**BASE, **geometry}, tol=1e-9)
    scale = max(abs(s.h_qp), abs(s.slope) * (s.a / (s.L0 - s.a)) ** 2)  # the documented scale of tol
    assert s.error <= 1e-9 * scale
    coarse = particle_near_post(**{**BASE, **geometry}, N=(s.N // 2) | 1)
    L, theta = _on_circle(s.L0, s.a * 1.05, np.array([0.0, 2.0, math.pi]))
    assert np.max(np.abs(coarse.height(L, theta) - s.height(L, theta))) <= coarse.error + s.error
    assert s.energy_error < 1e-6 * abs(s.energy)


def test_masked_points_and_validation():
    s = particle_near_post(**BASE, N=17)
    with pytest.raises(ValueError, match="not on the interface"):
        s.height(3.0, 0.0)
    out = s.height(np.array([3.0, 5.0]), 0.0, fill=np.nan)
    assert np.isnan(out[0]) and np.isfinite(out[1])
    for bad, match in (
        ({"L0": 1.05}, "L0"),
        ({"L0": 19.95}, "L0"),
        ({"a": -0.1}, "a must"),
        ({"psi": math.pi / 2}, "psi"),
        ({"h_qp": math.nan}, "h_qp"),
        ({"Rring": 0.5}, "Rring"),
    ):
        with pytest.raises(ValueError, match=match):
            particle_near_post(**{**BASE, **bad})
    with pytest.raises(ValueError, match="heave and tilt"):
        particle_near_post(**BASE, heave=0.0)
