"""Non-convex polygons in the meniscus solver: corners rounded by exact tangent arcs.

An L-shape, a cross and a star, every corner (convex or reflex) cut by a circular arc of
``corner_radius`` tangent to both edges.  Checked here: the geometry (exact area and
perimeter, C^1 joins, the same curve as the FE reference's own construction), the bad
inputs, the convergence of the solver on the graded parameter and its error estimate,
invariance under rigid motions, stress forces against energy derivatives, and (slow) the
energy, forces and torques of a pinned and of a free L-shape in a dish against the P2
finite elements of ``tests/fem_reference.py`` (exact OCC arcs and lines).
"""

from __future__ import annotations

import functools
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from capsym.meniscus import Circle, Particle, Polygon, quadrupole, solve

sys.path.insert(0, str(Path(__file__).parent))  # the FE reference lives beside the tests
import fem_reference as fr
from rigid_motion import solved_and_moved

# in a parallel run, one worker: the L-shape's FE study and solves, cached per process, are shared by its tests
pytestmark = pytest.mark.xdist_group("meniscus_polygon")

# the L-shape, centred on its area centroid (5/6, 5/6) so that the dish is centred on it too
L_SHAPE = [(x - 5 / 6, y - 5 / 6) for x, y in [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]]
CROSS = [(1, 0), (3, 0), (3, 1), (4, 1), (4, 3), (3, 3), (3, 4), (1, 4), (1, 3), (0, 3), (0, 1), (1, 1)]
STAR = [
    (math.cos(k * math.pi / 5 + math.pi / 2) * (1.0 if k % 2 == 0 else 0.45),
     math.sin(k * math.pi / 5 + math.pi / 2) * (1.0 if k % 2 == 0 else 0.45))
    for k in range(10)
]  # fmt: skip
RADIUS = 0.2
DISH = 6.0


def test_the_l_shape_is_rounded_by_exact_arcs():
    p = Polygon(L_SHAPE, RADIUS)
    assert p.rounding == "arcs"
    r = RADIUS
    # five convex right angles lose r^2 (1 - pi/4) each, the reflex one gains as much;
    # each corner shortens the perimeter by 2 r - r pi / 2
    assert p.area == pytest.approx(3 - 4 * r * r * (1 - math.pi / 4), rel=1e-14)
    assert p.perimeter == pytest.approx(8 - 6 * r * (2 - math.pi / 2), rel=1e-14)
    theta = 2 * np.pi * np.arange(400000) / 400000
    z, dz = p.z(theta), p.dz(theta)
    assert np.mean(np.abs(dz)) * 2 * np.pi == pytest.approx(p.perimeter, rel=1e-9)
    assert 0.5 * np.mean(np.imag(np.conj(z) * dz)) * 2 * np.pi == pytest.approx(p.area, rel=1e-9)
    turns = [a["turn"] for a in p.arcs]
    assert turns == pytest.approx([math.pi / 2] * 3 + [-math.pi / 2] + [math.pi / 2] * 2)
    # a C^1 curve: positions and tangent directions agree across every arc end
    begins = p._pieces[5]
    for t in begins:
        a, b = p.z(np.array([t - 1e-13, t + 1e-13]))
        ta, tb = p.dz(np.array([t - 1e-13, t + 1e-13]))
        assert abs(a - b) < 1e-12
        assert abs(ta / abs(ta) - tb / abs(tb)) < 1e-9
    # every point is on the FE reference's curve (built independently from offset lines)
    hole = fr.rounded_polygon(L_SHAPE, RADIUS, fr.quadrupole_data(0.1, 0.3))
    pts = p.z(theta[::40])
    assert np.max(fr._arc_distance(fr._arc_pieces(hole.params), pts.real, pts.imag)) < 1e-13
    assert np.allclose(hole.centre, p.centre, atol=1e-15)
    assert fr.arc_area(hole) == pytest.approx(p.area, rel=1e-13)


@pytest.mark.parametrize("vertices", [CROSS, STAR])
def test_crosses_and_stars_are_accepted(vertices):
    p = Polygon(vertices, 0.05)
    assert p.rounding == "arcs"
    assert sum(a["turn"] for a in p.arcs) == pytest.approx(2 * math.pi)  # one turn in all
    sol = solve([Particle(p, quadrupole(0.1, 0.4), free=False)], tol=1e-9)
    assert sol.self_energies[0] > 0 and sol.error < 1e-9 * sol.self_energies[0]


@pytest.mark.parametrize(
    ("vertices", "radius", "message"),
    [
        ([(0, 0), (1, 1), (1, 0), (0, 1)], 0.1, r"intersects itself: edge 0 \(vertices 0-1\) and edge 2"),
        ([(0, 0), (2, 0), (2, 2), (1, 0), (0, 2)], 0.1, "intersects itself: edge 0 .* and edge 2"),
        (L_SHAPE, 0.6, r"too large for edge 1 \(vertices 1-2, length 1\): .* fits below 0.5"),
        ([(0, 0), (1, 0), (1, 1), (0.5, 0.2), (0, 1)], 0.2, r"too large for edge 2 .* fits below 0.185"),
        ([(0, 0), (1, 0)], 0.1, "n >= 3"),
        ([(0, 0), (1, 0), (1, 0), (0, 1)], 0.1, "vertices 1 and 2 coincide"),
        ([(0, 0), (1, 0), (2, 0), (1, 1)], 0.1, "vertex 1 is collinear"),
        (L_SHAPE[::-1], 0.1, "counter-clockwise"),
        (L_SHAPE, 0.0, "corner_radius must be > 0"),
    ],
)
def test_bad_polygons_are_refused_naming_the_vertex_or_edge(vertices, radius, message):
    with pytest.raises(ValueError, match=message):
        Polygon(vertices, radius)


def test_the_smooth_rounding_is_for_convex_polygons_only():
    with pytest.raises(ValueError, match="vertex 3 is reflex"):
        Polygon(L_SHAPE, RADIUS, rounding="smooth")
    with pytest.raises(ValueError, match="rounding must be"):
        Polygon(L_SHAPE, RADIUS, rounding="round")
    # a convex polygon may take the arcs too (the FE test meshes that rectangle exactly)
    rect = Polygon([(-2, -0.5), (2, -0.5), (2, 0.5), (-2, 0.5)], 0.1, rounding="arcs")
    assert rect.area == pytest.approx(4 - 4 * 0.01 * (1 - math.pi / 4), rel=1e-14)
    assert Polygon([(-2, -0.5), (2, -0.5), (2, 0.5), (-2, 0.5)], 0.1).rounding == "smooth"


@functools.cache
def l_alone(tol, free=False):
    return solve([Particle(Polygon(L_SHAPE, RADIUS), quadrupole(0.1, 0.3), free=free)], tol=tol)


@pytest.mark.slow
@pytest.mark.parametrize("free", [False, True])
def test_the_error_estimate_bounds_the_error_on_the_l_shape(free):
    """The graded parameter converges at a high algebraic order (about 8 to 10, see the
    report), not spectrally: the estimate (the change from 2/3 of the nodes) must still
    bound the true error, here against a solve at 1e-12."""
    ref = l_alone(1e-12, free).self_energies[0]
    for tol in (1e-6, 1e-8, 1e-10):
        sol = l_alone(tol, free)
        err = abs(sol.self_energies[0] - ref)
        assert err <= sol.self_error + 1e-12 * ref, (tol, err, sol.self_error)
        assert err <= max(tol, 1e-12) * ref


def _scene():
    return [
        Particle(Polygon(L_SHAPE, RADIUS), quadrupole(0.1, 0.3)),
        Particle(Circle((2.3, 0.4), 0.7), quadrupole(0.06, -0.2), free="heave"),
        Particle(Polygon([(x + 0.3, y + 3.0) for x, y in STAR], 0.05), quadrupole(0.05, 1.0), free=False),
    ]


def test_rotating_and_translating_an_l_shape_scene_changes_nothing():
    scene = _scene()
    # tol on the interaction energy, a few per cent of the particles' own: 1e-9 of it
    # already takes 2000 nodes; the nodes move with the shapes, so the invariance is sharper
    base, turned, rot = solved_and_moved(scene, tol=1e-9)
    assert turned.energy == pytest.approx(base.energy, rel=1e-10)
    scale_f, scale_t = np.abs(base.forces).max(), np.abs(base.torques).max()
    assert turned.forces == pytest.approx(base.forces @ rot.T, abs=1e-8 * scale_f)
    assert turned.torques == pytest.approx(base.torques, abs=1e-8 * scale_t)
    assert np.abs(base.forces).min() > 1e-6 and scale_t > 1e-6  # the scene is not trivially balanced


@pytest.mark.slow
def test_stress_forces_and_torques_equal_the_energy_derivatives_on_an_l_shape():
    sol = solve(_scene()[:2], tol=1e-9)
    forces, torques = sol.forces_from_energy()
    assert forces == pytest.approx(sol.forces, abs=1e-7 * np.abs(sol.forces).max())
    assert torques == pytest.approx(sol.torques, abs=1e-7 * np.abs(sol.torques).max())


# ---------------------------------------------------------------- against finite elements

needs_fe = pytest.mark.skipif(
    not all(map(lambda m: __import__("importlib").util.find_spec(m), ("skfem", "gmsh"))),
    reason="the FE reference needs scikit-fem and gmsh (the test extra)",
)


@functools.cache
def fe_study(free):
    hole = fr.rounded_polygon(L_SHAPE, RADIUS, fr.quadrupole_data(0.1, 0.3))
    return fr.convergence([hole], fr.SIZES, dish=DISH, free=(0,) if free else ())


@needs_fe
@pytest.mark.slow
@pytest.mark.parametrize("free", [False, True])
def test_l_shape_in_a_dish_against_fe(free):
    study = fe_study(free)
    assert 3.5 < study.rate < 4.5, study.rate  # P2 keeps its O(h^4) on the exact arcs
    assert study.error / study.energy < 1e-7
    geometry = [s.geometry_error() for s in study.solutions]
    assert geometry[-1] < 1e-8 and geometry[-2] / geometry[-1] > 5, geometry
    particle = Particle(Polygon(L_SHAPE, RADIUS), quadrupole(0.1, 0.3), free=free)
    sol = solve([particle], container=Circle((0.0, 0.0), DISH), tol=1e-10)
    de = abs(sol.total_energy - study.energy) / study.energy
    assert de < 1e-6, (sol.total_energy, study.energy)
    assert de <= 3 * study.error / study.energy  # within the FE's own error
    scale = float(np.max(np.abs(study.forces)))
    assert scale > 1e-6  # the L is pulled by the wall: a force to compare
    assert np.max(np.abs(sol.forces - study.forces)) <= max(2 * study.force_error, 1e-4 * scale)
    # rotating about the dish's centre changes nothing: no torque on either side
    assert abs(sol.torques[0]) < 1e-12 and abs(study.torques[0]) <= 2 * study.torque_error + 1e-9
