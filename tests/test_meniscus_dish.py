"""A container with its own contact-line data (capsym.meniscus.dish), against closed forms and harmonic hosts."""

import math

import numpy as np
import pytest

from capsym.meniscus import (
    Circle,
    Dish,
    Ellipse,
    Harmonic,
    Micropost,
    Particle,
    Planar,
    quadrupole,
    solve,
    undulation,
)

R, H, ALPHA = 3.0, 0.2, 0.4


@pytest.mark.parametrize("a", [0.5, 1.0, 2.5, 2.8])
@pytest.mark.parametrize("free", [False, True])
def test_concentric_disk_in_a_dish_with_a_cos2phi_wall(a, free):
    """A flat disk at the centre of a dish whose wall is at H cos 2(phi - alpha).

    h = H cos 2(phi - alpha) f(r), f = A r^2 + B / r^2 with f(R) = 1, f(a) = 0; the energy
    relative to the undisturbed dish, (1/2) oint h dh/dn on the wall less pi H^2, is
    E = 2 pi H^2 a^4 / (R^4 - a^4) (heave and tilt are not excited by the m = 2 mode).
    """
    sol = solve(
        [Particle(Circle((0, 0), a), 0.0, free=free)],
        container=Circle((0, 0), R),
        container_height=undulation(2, H, ALPHA),
    )
    exact = 2 * math.pi * H**2 * a**4 / (R**4 - a**4)
    assert abs(sol.energy - exact) <= 1e-10 * exact
    assert abs(sol.energy - exact) <= sol.error + 1e-13 * exact
    # heights between the disk and the wall, up to both
    A = R**2 / (R**4 - a**4)
    r = np.array([1.0005 * a, 0.5 * (a + R), 0.9995 * R])
    phi = np.array([0.3, 2.0, -1.1])
    expected = H * np.cos(2 * (phi - ALPHA)) * (A * r**2 - A * a**4 / r**2)
    got = sol.height(r * np.cos(phi), r * np.sin(phi))
    assert np.max(np.abs(got - expected)) <= 1e-9 * H


def test_a_circular_dish_with_a_cos2phi_wall_is_the_saddle_host():
    """Off-centre particles: the dish's field is H (r/R)^2 cos 2(phi - alpha), the Harmonic host."""
    particles = [
        Particle(Circle((0.7, -0.4), 0.6), quadrupole(0.1, 0.3)),
        Particle(Circle((-0.9, 0.5), 0.5), 0.05, free=False),
    ]
    dish = solve(particles, container=Circle((0, 0), R), container_height=undulation(2, H, ALPHA))
    host = solve(
        particles, container=Circle((0, 0), R), host=Harmonic((0, 0, H / R**2 * np.exp(-2j * ALPHA)))
    )
    assert abs(dish.energy - host.energy) <= 1e-10 * abs(host.energy)
    scale = np.max(np.abs(host.forces))
    assert np.max(np.abs(dish.forces - host.forces)) <= 1e-10 * scale
    assert np.max(np.abs(dish.torques - host.torques)) <= 1e-10 * scale


def test_an_elliptic_dish_holding_a_cubic_is_the_cubic_host():
    """Wall data that are the trace of Re(c z^3) on an ellipse: the field is the cubic host inside.

    This checks the dish's own boundary-integral solve on a non-circular wall, and the
    contact-line stress against the energy's derivatives.
    """
    particles = [
        Particle(Circle((0.7, -0.4), 0.6), quadrupole(0.1, 0.3)),
        Particle(Circle((-0.9, 0.5), 0.5), 0.05, free=False),
    ]
    wall = Ellipse((0.2, 0.1), 3.5, 2.5, 0.3)
    c = 0.02 + 0.01j
    dish = solve(particles, container=wall, container_height=lambda t: np.real(c * wall.z(t) ** 3))
    host = solve(particles, container=wall, host=Harmonic((0, 0, 0, c)))
    assert abs(dish.energy - host.energy) <= 1e-10 * abs(host.energy)
    scale = np.max(np.abs(host.forces))
    assert np.max(np.abs(dish.forces - host.forces)) <= 1e-10 * scale
    assert np.max(np.abs(dish.torques - host.torques)) <= 1e-10 * scale
    forces, torques = dish.forces_from_energy()
    assert np.max(np.abs(forces - dish.forces)) <= 1e-8 * scale
    assert np.max(np.abs(torques - dish.torques)) <= 1e-8 * scale


def test_dish_field_and_its_energy():
    """The field alone: u = H (r/R)^2 cos 2 phi, energy (1/2) int |grad u|^2 = pi H^2."""
    dish = Dish(Planar(), Circle((1.0, -2.0), R), undulation(2, H))
    z = 1.0 - 2.0j + np.array([0.0, 1.0, 2.9 * np.exp(0.7j)])
    w = z - (1.0 - 2.0j)
    assert np.max(np.abs(dish.value(z) - H * np.real(w**2) / R**2)) <= 1e-13
    assert np.max(np.abs(dish.gradient(z) - 2 * H * np.conj(w) / R**2)) <= 1e-12
    assert abs(dish.energy - math.pi * H**2) <= 1e-12 * math.pi * H**2


def test_bad_container_data():
    p = [Particle(Circle((0, 0), 1.0), 0.0)]
    with pytest.raises(ValueError, match="needs a container"):
        solve(p, container_height=0.1)
    with pytest.raises(ValueError, match="without gravity"):
        solve(p, container=Circle((0, 0), 3.0), container_height=0.1, lc=1.0)
    with pytest.raises(ValueError, match="posts"):
        solve(
            [Particle(Circle((3, 0), 1.0), 0.0)],
            host=Micropost(1.0, 0.1),
            container=Circle((0, 0), 8.0),
            container_height=0.1,
        )
    with pytest.raises(ValueError, match="finite"):
        solve(p, container=Circle((0, 0), 3.0), container_height=lambda t: np.where(t > 1, np.nan, 0.0))
