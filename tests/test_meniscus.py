"""The general meniscus solver against every exact solution capsym has, and its invariances.

References: ``capsym.pair`` (two free circles: the bipolar series; and the printed
formulation), ``capsym.greens.particle_near_post`` (a disk near a post, the annulus Green's
function), ``capsym.curvature`` (one disk in a saddle, the pinned closure).  None of them
shares code with the boundary-integral solver.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from capsym import curvature, greens, pair
from capsym.meniscus import (
    Circle,
    Curve,
    Ellipse,
    Micropost,
    Particle,
    Polygon,
    Saddle,
    Tilt,
    elliptic_quadrupole,
    fourier,
    quadrupole,
    samples,
    solve,
    undulation,
)

sys.path.insert(0, str(Path(__file__).parent))  # the tests' shared set-ups
from rigid_motion import solved_and_moved

H1, H2, A1, A2 = 0.1, 0.07, 0.3, 0.2


def _pair(r12, **kw):
    return [
        Particle(Circle((0.0, 0.0), 1.0), quadrupole(H1, A1), **kw),
        Particle(Circle((r12, 0.0), 1.0), quadrupole(H2, A2), **kw),
    ]


@pytest.mark.parametrize("gap", [1e-2, 3e-2, 0.1, 0.3, 1.0, 3.0, 10.0, 100.0])
def test_two_free_circles_match_the_bipolar_series(gap):
    r12 = 2 + gap
    sol = solve(_pair(r12))
    ref, ref_err = pair.energy(r12, a=1.0, h1=H1, h2=H2, alpha1=A1, alpha2=A2, tol=1e-13, error=True)
    assert abs(sol.energy - ref) <= 1e-10 * abs(ref)
    assert abs(sol.energy - ref) <= sol.error + ref_err  # the estimate bounds the error
    f, f_err = pair.force(r12, a=1.0, h1=H1, h2=H2, alpha1=A1, alpha2=A2, tol=1e-13)
    assert sol.forces[1, 0] == pytest.approx(f, rel=1e-8, abs=10 * f_err)
    assert sol.forces[0, 0] == pytest.approx(-f, rel=1e-8, abs=10 * f_err)
    assert np.sum(sol.forces, axis=0) == pytest.approx([0, 0], abs=1e-9 * abs(f) + 1e-18)
    for k in (1, 2):
        t, t_err = pair.torque(r12, a=1.0, h1=H1, h2=H2, alpha1=A1, alpha2=A2, tol=1e-13, particle=k)
        assert sol.torques[k - 1] == pytest.approx(t, rel=1e-8, abs=10 * t_err)
    exact = pair.solve(r12, a=1.0, h1=H1, h2=H2, alpha1=A1, alpha2=A2, tol=1e-13)
    assert sol.tilt[0] == pytest.approx(exact.tilt1, rel=1e-7, abs=1e-14)
    assert sol.heave[1] == pytest.approx(exact.offset2, rel=1e-7, abs=1e-14)


@pytest.mark.parametrize("r12", [2.1, 3.0, 10.0, 102.0])
def test_pinned_circles_with_the_printed_dipoles_give_the_printed_formulation(r12):
    """method="paper": contact lines pinned with the printed dipole terms, a bounded solution."""
    dipole = 2 / r12**3
    d1 = -dipole * H2 * (math.cos(2 * A2) - math.sin(2 * A2))
    d2 = dipole * H1 * (math.cos(2 * A1) - math.sin(2 * A1))
    sol = solve(
        [
            Particle(Circle((0, 0), 1.0), quadrupole(H1, A1) + undulation(1, d1), free=False),
            Particle(Circle((r12, 0), 1.0), quadrupole(H2, A2) + undulation(1, d2), free=False),
        ]
    )
    # the printed energy subtracts only the quadrupoles' own pi h^2: add back the dipoles'
    # own (pi / 2) d^2 instead of subtracting two O(h^2) numbers
    printed = sol.energy + math.pi / 2 * (d1**2 + d2**2)
    ref = pair.energy(r12, a=1.0, h1=H1, h2=H2, alpha1=A1, alpha2=A2, method="paper", tol=1e-13)
    assert printed == pytest.approx(ref, rel=1e-10)
    assert sol.self_energies == pytest.approx(
        [math.pi * (H1**2 + d1**2 / 2), math.pi * (H2**2 + d2**2 / 2)], rel=1e-12
    )


def test_a_disk_near_a_post_matches_the_annulus_greens_function():
    Rm, Rring, a, L0, h, psi = 1.0, 20.0, 0.1, 3.0, 1e-3, 0.2
    ref = greens.particle_near_post(Rm=Rm, Rring=Rring, a=a, L0=L0, h_qp=h, psi=psi, tol=1e-12)
    sol = solve(
        [Particle(Circle((L0, 0.0), a), quadrupole(h))],
        host=Micropost(Rm, psi),
        container=Circle((0.0, 0.0), Rring),
    )
    # greens counts the particle's own energy gamma pi h^2 in its energy
    assert sol.energy + math.pi * h**2 == pytest.approx(ref.energy, rel=1e-9)
    assert sol.heave[0] == pytest.approx(ref.heave, rel=1e-9)
    assert sol.tilt[0] == pytest.approx(ref.tilt, rel=1e-9, abs=1e-14)


@pytest.mark.parametrize("alpha", [0.0, 0.4, 1.2])
def test_a_free_disk_in_a_saddle_has_the_pinned_closure_energy_and_torque(alpha):
    dc0, h = 0.02, 0.05
    sol = solve([Particle(Circle((0.3, -0.2), 1.0), quadrupole(h, alpha))], host=Saddle(dc0))
    assert sol.energy == pytest.approx(curvature.curvature_energy(dc0, a=1.0, h=h, alpha=alpha), rel=1e-11)
    assert sol.torques[0] == pytest.approx(
        curvature.curvature_torque(dc0, a=1.0, h=h, alpha=alpha), abs=1e-13
    )
    assert sol.forces[0] == pytest.approx([0.0, 0.0], abs=1e-15)  # a uniform saddle pushes nowhere


def test_a_free_particle_rides_a_tilted_plane_at_no_cost():
    sol = solve(
        [Particle(Ellipse((0.5, 0.2), 1.0, 0.5, 0.3), elliptic_quadrupole(0.05))], host=Tilt(0.01, -0.02)
    )
    assert sol.tilt[0] == pytest.approx([0.01, -0.02], rel=1e-12)
    # it tilts with the plane: the only cost is the projected hole, (1/2) A |grad h|^2,
    # less the host's own Dirichlet energy over the hole, (1/2) A |grad h|^2: zero
    assert sol.energy == pytest.approx(0.0, abs=1e-15)


@pytest.mark.parametrize("shape", [Circle((0.2, 0.1), 1.3), Ellipse((0, 0), 1.0, 0.6, 0.4)])
def test_a_free_particle_relieves_half_its_own_dipole_by_tilting(shape):
    """Data d cos phi: the energy (1/2) int |grad h|^2 + (1/2) A |t|^2 is least at a tilt
    that halves the dipole on a circle (E = pi d^2 / 4 there); on any shape the tilt is
    where the energy is stationary, checked by the energy of held tilts either side."""
    d = 0.03
    free = solve([Particle(shape, undulation(1, d, 0.5))])
    if isinstance(shape, Circle):
        radius = shape.radius
        assert free.tilt[0] == pytest.approx(
            -d / (2 * radius) * np.array([math.cos(0.5), math.sin(0.5)]), rel=1e-12
        )
        assert free.self_energies[0] == pytest.approx(math.pi * d**2 / 4, rel=1e-12)
    tilt = free.tilt[0]

    def held(t):
        # the same particle pinned at tilt t (its projected-area cost added by hand)
        def rel(theta):
            return shape.z(theta) - complex(*shape.centre)

        def data(theta):
            return (
                d * np.cos(shape.polar_angle(theta) - 0.5) + t[0] * rel(theta).real + t[1] * rel(theta).imag
            )

        sol = solve([Particle(shape, data, free="heave")], tol=1e-12)
        return sol.self_energies[0] + 0.5 * shape.area * (t @ t)

    step = 1e-3 * abs(d)
    for e in (np.array([step, 0.0]), np.array([0.0, step])):
        assert held(tilt + e) - held(tilt - e) == pytest.approx(0.0, abs=1e-10 * held(tilt))
    assert held(tilt) == pytest.approx(free.self_energies[0], rel=1e-10)


def _scene():
    return [
        Particle(Circle((0.0, 0.0), 1.0), quadrupole(0.1, 0.2)),
        Particle(Ellipse((2.6, 0.4), 1.2, 0.5, 0.7), elliptic_quadrupole(0.08)),
        Particle(
            Polygon([(-1.2, 2.0), (0.8, 2.0), (0.8, 2.6), (-1.2, 2.6)], corner_radius=0.1),
            quadrupole(0.05, 1.0),
            free="heave",
        ),
    ]


def test_translating_rotating_and_permuting_the_scene_changes_nothing():
    scene = _scene()
    base, turned, rot = solved_and_moved(scene, tol=1e-11)
    assert turned.energy == pytest.approx(base.energy, rel=1e-11)
    assert turned.forces == pytest.approx(
        base.forces @ rot.T, rel=1e-8, abs=1e-12 * np.abs(base.forces).max()
    )
    assert turned.torques == pytest.approx(base.torques, rel=1e-8, abs=1e-12 * np.abs(base.torques).max())
    order = [2, 0, 1]
    permuted = solve([scene[k] for k in order], tol=1e-11)
    assert permuted.energy == pytest.approx(base.energy, rel=1e-12)
    assert permuted.forces == pytest.approx(base.forces[order], rel=1e-9, abs=1e-13)


def test_stress_forces_and_torques_equal_the_energy_derivatives():
    sol = solve(_scene(), tol=1e-11)
    forces, torques = sol.forces_from_energy()
    scale = np.abs(sol.forces).max()
    assert forces == pytest.approx(sol.forces, abs=1e-7 * scale)
    assert torques == pytest.approx(sol.torques, abs=1e-7 * np.abs(sol.torques).max())


def test_the_three_body_energy_falls_as_the_eighth_power():
    """Three free quadrupoles on a triangle: what a sum of pair energies misses."""

    def non_additive(side):
        centres = [side / math.sqrt(3) * np.exp(2j * math.pi * k / 3) for k in range(3)]
        ps = [
            Particle(Circle((c.real, c.imag), 1.0), quadrupole(0.1, 0.3 * k)) for k, c in enumerate(centres)
        ]
        pairs = sum(solve([ps[i], ps[j]]).energy for i in range(3) for j in range(i + 1, 3))
        return solve(ps).energy - pairs

    sides = np.array([8.0, 12.0, 16.0])
    values = np.array([non_additive(s) for s in sides])
    slope = np.polyfit(np.log(sides), np.log(np.abs(values)), 1)[0]
    # the first three-body term: a neighbour's saddle reflected by one particle acts on the
    # third, amplitude h (a/r)^4 times a field (a/r)^4: order (a/r)^8
    assert slope == pytest.approx(-8.0, abs=0.3)


def test_an_undulated_raft_in_a_dish_converges_and_its_estimate_bounds_the_error():
    rafts = [
        Particle(Circle((-1.3, 0.0), 1.0), undulation(6, 0.05), free=False),
        Particle(Circle((1.3, 0.0), 1.0), undulation(6, 0.05, 0.3), free=False),
    ]
    dish = Circle((0.0, 0.0), 6.0)
    fine = solve(rafts, container=dish, tol=1e-13)
    sol = solve(rafts, container=dish, tol=1e-8)
    assert abs(sol.energy - fine.energy) <= sol.error
    assert abs(sol.energy - fine.energy) <= 1e-8 * abs(sol.energy)


def test_the_height_field_meets_the_contact_line_data():
    sol = solve(_scene())
    p = _scene()[0]
    phi = np.linspace(0, 2 * np.pi, 7)
    x, y = 1.02 * np.cos(phi), 1.02 * np.sin(phi)  # just outside particle 0
    on_line = (
        0.1 * np.cos(2 * (phi - 0.2)) + sol.heave[0] + sol.tilt[0] @ np.array([np.cos(phi), np.sin(phi)])
    )
    slope = sol.slope(x, y)
    assert sol.height(x, y) == pytest.approx(
        on_line + 0.02 * (slope[:, 0] * np.cos(phi) + slope[:, 1] * np.sin(phi)), abs=2e-4
    )
    # the interface returns to its datum; particle 2's tilt is held, so a dipole remains: 1/r
    assert sol.height(0.0, 1e3) / sol.height(0.0, 2e3) == pytest.approx(2.0, rel=3e-2)
    assert p.shape.radius == 1.0


@pytest.mark.parametrize(
    ("particles", "kwargs", "message"),
    [
        ([], {}, "at least one Particle"),
        (
            [Particle(Circle((0, 0), 1.0)), Particle(Circle((1.5, 0), 1.0))],
            {},
            "particle 0 and particle 1 touch or overlap",
        ),
        ([Particle(Circle((0, 0), 1.0)), Particle(Circle((2.0, 0), 1.0))], {}, "touch or overlap"),
        ([Particle(Circle((0, 0), 1.0))], {"container": Circle((0.5, 0), 1.2)}, "not inside the container"),
        ([Particle(Circle((0, 0), 1.0))], {"tol": 0.0}, "tol must be"),
        ([Particle(Circle((0, 0), 1.0))], {"lc": -2.7}, "lc must be a capillary length"),
        ([Particle(Circle((0, 0), 1.0))], {"lc": 2.7, "host": Saddle(0.1)}, "does not"),
        ([Particle(Circle((0, 0), 1.0))], {"host": "saddle"}, "host must be"),
        ([Particle(Circle((3, 0), 0.5))], {"host": Micropost(3.0, 0.1)}, "overlap"),
    ],
)
def test_bad_scenes_are_refused_with_a_message_that_names_the_culprit(particles, kwargs, message):
    with pytest.raises((ValueError, TypeError), match=message):
        solve(particles, **kwargs)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: Circle((0, 0), -1.0), "radius must be"),
        (lambda: Circle((0, math.nan), 1.0), "centre must be"),
        (lambda: Ellipse((0, 0), 0.5, 1.0), "a >= b"),
        (lambda: Polygon([(0, 0), (1, 1), (1, 0), (0, 1)], corner_radius=0.1), "intersects itself: edge 0"),
        (lambda: Polygon([(0, 0), (1, 0), (1, 1)], corner_radius=0.0), "corner_radius must be > 0"),
        (lambda: Curve(lambda t: (np.cos(t), np.sin(2 * t))), "counter-clockwise|intersects"),
        (lambda: Curve(np.zeros((3, 2))), "M >= 8"),
        (lambda: Particle(Circle((0, 0), 1.0), free="tilt"), "free must be"),
        (lambda: Particle(Circle((0, 0), 1.0), height=None), "height must be"),
        (lambda: quadrupole("0.1"), "h must be a real number"),
        (lambda: undulation(-1, 0.1), "non-negative integer"),
    ],
)
def test_bad_shapes_and_data_are_refused(make, message):
    with pytest.raises((ValueError, TypeError), match=message):
        make()


def test_data_as_fourier_modes_or_samples_give_the_same_solution():
    theta = 2 * np.pi * np.arange(16) / 16
    shape = Circle((0.0, 0.0), 1.0)
    ways = [
        quadrupole(0.1, 0.3),
        fourier([0, 0, 0.1 * np.exp(-0.6j)]),
        samples(0.1 * np.cos(2 * theta - 0.6)),
    ]
    energies = [solve([Particle(shape, w)]).self_energies[0] for w in ways]
    assert energies == pytest.approx([math.pi * 0.01] * 3, rel=1e-13)
    with pytest.raises(ValueError, match="do not resolve"):
        samples([0.0, 1.0, 0.0, 1.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="at least 3"):
        samples([0.1, 0.2])


def test_a_height_callable_of_the_wrong_shape_is_refused():
    with pytest.raises(ValueError, match="shape"):
        solve([Particle(Circle((0, 0), 1.0), height=lambda t: np.zeros(3))])


def test_heights_next_to_a_contact_line_continue_its_data_and_slope():
    """h(zeta + e n) = data + e dh/dn + O(e^2), down to e = 3e-4 of the size (near-field quadrature)."""
    ps = [
        Particle(Ellipse((0, 0), 1.0, 0.4), elliptic_quadrupole(0.1), free=False),
        Particle(Ellipse((2.5, 0), 1.0, 0.4), elliptic_quadrupole(0.1), free=False),
    ]
    sol = solve(ps, container=Circle((0, 0), 6.0), tol=1e-10)
    z, dn, _ = sol.contact_line(0)
    nd = sol._state["curves"][0].nodes
    data = 0.1 * np.cos(2 * nd.theta)
    for i in (0, 7, 20):
        curvature_terms = []
        for e in (3e-3, 1e-3, 3e-4):
            p = z[i] + e * nd.normal[i]
            curvature_terms.append((sol.height(p.real, p.imag) - (data[i] + e * dn[i])) / e**2)
        # the second-order coefficient settles: the near field is smooth and consistent
        assert curvature_terms[2] == pytest.approx(curvature_terms[1], rel=0.05, abs=1e-3)


def test_points_inside_a_footprint_are_not_on_the_interface():
    sol = solve([Particle(Circle((0, 0), 1.0), quadrupole(0.1))])
    with pytest.raises(ValueError, match="inside particle 0"):
        sol.height(0.5, 0.0)
