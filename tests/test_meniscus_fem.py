"""capsym.meniscus against independent references: P2 finite elements and multipoles.

Scenes (``fem_reference.scene``), all in a dish of radius 6 with the height pinned to 0 on
its wall, every particle pinned, gamma = 1:

1. ``rectangle``: the rectangle |x| <= 2, |y| <= 0.5 with its corners smoothed as the
   solver's ``Polygon`` smooths them (the level set sum_i exp(k (n_i . x - d_i)) = 1,
   k = sqrt(2) / 0.1; the test checks that the solver's points lie on it), with the polar
   quadrupole 0.1 cos 2 phi;
2. ``tip`` and ``side``: two ellipses a = 1, b = 0.4 at centre distance 2.5 (tip to tip)
   and 1.2 (side to side), each with the elliptic quadrupole 0.1 cos 2 eta;
3. ``rafts``: two unit circles at centre distance 2.6 with the undulations 0.05 cos 6 phi
   and 0.05 cos 6 (phi - 0.3); also at gaps 0.1 and 0.01 (multipoles only).

The FE reference (tests/fem_reference.py: gmsh meshes, scikit-fem P2 elements on quadratic
triangles, energy extrapolated over four meshes) and, for the circles, a multipole
expansion (tests/dish_multipoles.py) share no code with the solver or each other.  The
solver's total energy, forces, torques and interaction energies in the dish must agree with
them to 1e-5 or better (to 1e-9 against the multipoles), and its heights to 1e-7, away
from the contact lines and down to 1.002 times an ellipse's size.
"""

from __future__ import annotations

import functools
import importlib.util
import math
import sys
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("skfem", reason="the FE reference needs scikit-fem (the test extra)")
pytest.importorskip("gmsh", reason="the FE reference needs gmsh (the test extra)")

sys.path.insert(0, str(Path(__file__).parent))  # the references live beside the tests
import dish_multipoles as dm
import fem_reference as fr

# in a parallel run, one worker: the FE studies and solves, cached per process, are shared by its tests
pytestmark = pytest.mark.xdist_group("meniscus_fem")

DISH = 6.0
AGREE = 1e-5  # the agreement asked of the solver, relative to the scene's scale

has_solver = importlib.util.find_spec("capsym.meniscus") is not None
needs_solver = pytest.mark.skipif(
    not has_solver, reason="capsym.meniscus (the general solver) is not installed"
)


@functools.cache
def fe(name):
    return fr.convergence(fr.scene(name), fr.SIZES, dish=DISH)


RAFT_DATA = (lambda p: 0.05 * np.cos(6 * p), lambda p: 0.05 * np.cos(6 * (p - 0.3)))


@functools.cache
def multipoles(which=(0, 1)):
    """The rafts (or one of them, alone in the dish) by the multipole expansion."""
    centres = (-1.3 + 0j, 1.3 + 0j)
    return dm.solve(
        [centres[k] for k in which], [1.0] * len(which), [RAFT_DATA[k] for k in which], R=DISH, M=40
    )


@functools.cache
def fe_single(name):
    """The first particle of a two-ellipse scene alone in the dish (the second's energy is
    the same by the mirror symmetry x -> -x or y -> -y, which maps its data to itself)."""
    return fr.convergence(fr.scene(name)[:1], fr.SIZES, dish=DISH)


def solver_particles(name):
    """The same scene in the solver's own terms."""
    from capsym import meniscus as m

    if name == "rectangle":
        shape = m.Polygon([(-2, -0.5), (2, -0.5), (2, 0.5), (-2, 0.5)], corner_radius=0.1)
        return [m.Particle(shape, m.quadrupole(0.1, 0.0), free=False)]
    if name in ("tip", "side"):
        centres = [(-1.25, 0.0), (1.25, 0.0)] if name == "tip" else [(0.0, -0.6), (0.0, 0.6)]
        return [
            m.Particle(m.Ellipse(c, a=1.0, b=0.4), m.elliptic_quadrupole(0.1), free=False) for c in centres
        ]
    if name == "rafts":
        return [
            m.Particle(m.Circle((-1.3, 0.0), 1.0), m.undulation(6, 0.05), free=False),
            m.Particle(m.Circle((1.3, 0.0), 1.0), m.undulation(6, 0.05, phase=0.3), free=False),
        ]
    raise ValueError(name)


@functools.cache
def solved(name, which=None):
    from capsym import meniscus as m

    particles = solver_particles(name)
    if which is not None:
        particles = [particles[which]]
    return m.solve(particles, container=m.Circle((0.0, 0.0), DISH), tol=1e-10)


def dish_interaction(name):
    """The solver's interaction energy in the dish: the pair's total less each alone there."""
    return solved(name).total_energy - solved(name, 0).total_energy - solved(name, 1).total_energy


def compare(name, ref_energy, ref_forces, ref_torques):
    """Relative differences of the solver from a reference: energy, forces, torques (each
    relative to the largest magnitude in the scene)."""
    sol = solved(name)
    de = abs(sol.total_energy - ref_energy) / abs(ref_energy)
    scale_f = max(float(np.max(np.abs(ref_forces))), 1e-300)
    df = float(np.max(np.abs(np.asarray(sol.forces) - ref_forces))) / scale_f
    scale_t = max(float(np.max(np.abs(ref_torques))), 1e-300)
    dt = float(np.max(np.abs(np.asarray(sol.torques) - ref_torques))) / scale_t
    return de, df, dt, sol


# ---------------------------------------------------------------- the references agree


@pytest.mark.slow
def test_fe_and_multipoles_agree_on_the_rafts():
    study, mp = fe("rafts"), multipoles()
    assert mp.error < 1e-13  # boundary residual of the expansion
    assert 3.5 < study.rate < 4.5
    assert abs(study.energy - mp.energy) / mp.energy < 3e-7
    # the finest FE run is within its own error estimate of the spectral solution
    assert abs(study.solutions[-1].energy - mp.energy) <= 2 * study.error
    assert np.max(np.abs(study.forces - mp.forces)) <= max(study.force_error, 1e-9)
    assert np.max(np.abs(study.torques - mp.torques)) <= max(study.torque_error, 1e-9)
    # the rafts repel along the line of centres here and are pushed sideways in opposite
    # senses; the net force on the pair is only what the distant wall takes (it vanishes on
    # an unbounded interface)
    assert mp.forces[0, 0] < 0 < mp.forces[1, 0]
    assert np.max(np.abs(mp.forces[0] + mp.forces[1])) < 1e-5 * np.max(np.abs(mp.forces))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["rectangle", "tip", "side"])
def test_fe_energy_converges(name):
    study = fe(name)
    # P2 on quadratic triangles: O(dofs^-2), with graded refinement at the corners and tips
    assert 3.5 < study.rate < 4.5, study.rate
    assert study.error / study.energy < 1e-6
    # the curved edges stay within O(size^3) of the exact contact lines
    geometry = [s.geometry_error() for s in study.solutions]
    assert geometry[-1] < 1e-6 and geometry[-2] / geometry[-1] > 5, geometry


@pytest.mark.slow
def test_fe_symmetries():
    # a centred rectangle with an aligned quadrupole feels no force or torque; the equal
    # ellipses feel equal and opposite forces along their line of centres, no torque
    r = fe("rectangle")
    assert np.max(np.abs(r.forces)) <= 2 * r.force_error + 1e-9
    assert abs(r.torques[0]) <= 2 * r.torque_error + 1e-9
    for name, axis in (("tip", 0), ("side", 1)):
        s = fe(name)
        assert abs(s.forces[0, axis] + s.forces[1, axis]) <= 2 * s.force_error
        assert abs(s.forces[0, 1 - axis]) <= 2 * s.force_error + 1e-9
        assert np.max(np.abs(s.torques)) <= 2 * s.torque_error + 1e-9


# ---------------------------------------------------------------- the solver against them


@needs_solver
def test_solver_geometry_is_the_reference_geometry():
    """The solver's footprints are the curves the FE meshes: the polygon smoothed at its
    corners (the level set of ``fem_reference.smoothed_polygon``), and the ellipse."""
    from capsym import meniscus as m

    hole = fr.scene("rectangle")[0]
    pts = np.asarray(m.Polygon([(-2, -0.5), (2, -0.5), (2, 0.5), (-2, 0.5)], corner_radius=0.1).points(2000))
    assert np.max(np.abs(fr.polygon_level(hole.params, pts[:, 0], pts[:, 1])[0])) < 1e-12
    pts = np.asarray(m.Ellipse((1.25, 0.0), a=1.0, b=0.4).points(500))
    assert np.max(np.abs(((pts[:, 0] - 1.25) / 1.0) ** 2 + (pts[:, 1] / 0.4) ** 2 - 1)) < 1e-12


@needs_solver
@pytest.mark.slow
@pytest.mark.parametrize("name", ["rectangle", "tip", "side", "rafts"])
def test_solver_against_fe(name):
    study = fe(name)
    de, df, dt, sol = compare(name, study.energy, study.forces, study.torques)
    msg = f"{name}: energy {sol.total_energy!r} vs FE {study.energy!r}; rel. diffs E {de:.2e} F {df:.2e} T {dt:.2e}"
    assert de < AGREE, msg
    if name == "rectangle":  # no force, no torque by symmetry: absolute bounds
        assert np.max(np.abs(sol.forces)) < 1e-8, msg
        assert np.max(np.abs(sol.torques)) < 1e-8, msg
        return
    assert df < AGREE, msg
    if name == "rafts":
        assert dt < AGREE, msg
    else:  # the ellipses' torques vanish by symmetry
        assert np.max(np.abs(sol.torques)) < 1e-8, msg


@needs_solver
@pytest.mark.slow
def test_solver_against_multipoles_on_the_rafts():
    mp = multipoles()
    de, df, dt, sol = compare("rafts", mp.energy, mp.forces, mp.torques)
    msg = f"energy {sol.total_energy!r} vs {mp.energy!r}; rel. diffs E {de:.2e} F {df:.2e} T {dt:.2e}"
    assert max(de, df, dt) < 1e-8, msg


@needs_solver
@pytest.mark.slow
@pytest.mark.parametrize("name", ["tip", "side"])
def test_solver_interaction_energy_against_fe(name):
    """E_pair - E_1 - E_2, each in the dish: a few per cent of the total, so a sharper test."""
    pair, single = fe(name), fe_single(name)
    ref = pair.energy - 2 * single.energy
    bound = pair.error + 2 * single.error  # the finest runs' distances from extrapolation
    got = dish_interaction(name)
    assert abs(got - ref) < max(AGREE * abs(ref), bound), (name, got, ref, bound)


@needs_solver
@pytest.mark.slow
@pytest.mark.parametrize(("gap", "M"), [(0.1, 80), (0.01, 160)])
def test_solver_near_contact_against_multipoles(gap, M):
    """The rafts at gaps of a tenth and a hundredth of their radius, where the multipole
    expansion needs many terms (its residual says how many suffice)."""
    from capsym import meniscus as m

    d = 1 + gap / 2
    mp = dm.solve([-d + 0j, d + 0j], [1.0, 1.0], list(RAFT_DATA), R=DISH, M=M)
    assert mp.error < 1e-7
    particles = [
        m.Particle(m.Circle((-d, 0.0), 1.0), m.undulation(6, 0.05), free=False),
        m.Particle(m.Circle((d, 0.0), 1.0), m.undulation(6, 0.05, phase=0.3), free=False),
    ]
    sol = m.solve(particles, container=m.Circle((0.0, 0.0), DISH), tol=1e-10)
    assert abs(sol.total_energy - mp.energy) < 1e-9 * mp.energy, (sol.total_energy, mp.energy)
    assert np.max(np.abs(np.asarray(sol.forces) - mp.forces)) < 1e-8 * np.max(np.abs(mp.forces))
    assert np.max(np.abs(np.asarray(sol.torques) - mp.torques)) < 1e-8 * np.max(np.abs(mp.torques))


@needs_solver
def test_solver_interaction_energy_against_multipoles():
    ref = multipoles().energy - multipoles((0,)).energy - multipoles((1,)).energy
    got = dish_interaction("rafts")
    assert abs(got - ref) < 1e-9 * abs(ref), (got, ref)


def height_points(near):
    """Points around both tip-to-tip ellipses, on rays of the elliptic angle, at gauges
    (x'/a)^2 + (y'/b)^2 = g^2 either near the contact line or away from it."""
    gauges = (1.002, 1.005, 1.01, 1.03, 1.06, 1.1) if near else (1.3, 1.6, 2.0, 3.0)
    eta = np.linspace(0.1, 2 * math.pi, 13)
    pts = []
    for cx in (-1.25, 1.25):
        for g in gauges:
            pts += [(cx + g * np.cos(eta)), g * 0.4 * np.sin(eta)]
    x, y = np.concatenate(pts[0::2]), np.concatenate(pts[1::2])
    inside = np.min([h.gauge(x, y) for h in fr.scene("tip")], axis=0) >= min(gauges) - 1e-12
    return x[inside], y[inside]


def height_differences(near):
    """|solver - FE| and the FE's own change between its two finest meshes, at the points."""
    sol, study = solved("tip"), fe("tip")
    x, y = height_points(near)
    fine, coarse = study.solutions[-1].height(x, y), study.solutions[-2].height(x, y)
    return np.abs(np.asarray(sol.height(x, y)) - fine), np.abs(fine - coarse)


@needs_solver
@pytest.mark.slow
def test_solver_heights_against_fe():
    diff, fe_change = height_differences(near=False)
    assert np.max(diff - 3 * fe_change) < 1e-7, np.max(diff)


@needs_solver
@pytest.mark.slow
def test_solver_heights_near_the_contact_line():
    """Down to 1.002 times the ellipses' size (the barycentric Cauchy formula; the plain
    subtracted sums were off by 8e-6 there, against the FE's own change of 8e-7)."""
    diff, fe_change = height_differences(near=True)
    assert np.max(diff - 3 * fe_change) < 1e-7, np.max(diff)


def eccentric_disk(d, a, h0, R):
    """Exact energy of h = h0 on |z - d| = a, h = 0 on |z| = R: pi h0^2 / arccosh(u),
    u = (R^2 + a^2 - d^2) / (2 a R) (derived and checked in tests/test_fem_reference.py),
    and the force -dE/dd along x."""
    u = (R * R + a * a - d * d) / (2 * a * R)
    energy = math.pi * h0**2 / math.acosh(u)
    force = -math.pi * h0**2 * d / (a * R * math.sqrt(u * u - 1) * math.acosh(u) ** 2)
    return energy, force


@needs_solver
@pytest.mark.slow
def test_solver_mean_height_in_the_dish_against_fe():
    """A disk pinned at a mean height with a quadrupole on top: the logarithmic mode (net
    flux into the wall) beside a multipole."""
    from capsym import meniscus as m

    q = fr.quadrupole_data(0.05, 0.0, (2.0, 0.0))
    study = fr.convergence([fr.circle((2.0, 0.0), 1.0, lambda x, y: 0.1 + q(x, y), reach=1.8)], fr.SIZES[:3])
    # a callable of the circle's parameter, its polar angle about the centre
    particle = m.Particle(m.Circle((2.0, 0.0), 1.0), lambda t: 0.1 + 0.05 * np.cos(2 * t), free=False)
    sol = m.solve([particle], container=m.Circle((0.0, 0.0), DISH), tol=1e-10)
    assert abs(sol.total_energy - study.energy) < AGREE * study.energy
    assert np.max(np.abs(np.asarray(sol.forces) - study.forces)) < AGREE * abs(study.forces[0, 0])


@needs_solver
@pytest.mark.parametrize("centre", [2.0, 0.0])
def test_solver_constant_height_against_exact(centre):
    """Once a runaway refinement (its own energy is exactly zero, so no relative goal was
    ever met); now the scale of the data sets the floor."""
    from capsym import meniscus as m

    energy, force = eccentric_disk(centre, 1.0, 0.1, DISH)
    particle = m.Particle(
        m.Circle((centre, 0.0), 1.0), lambda t: np.full_like(np.asarray(t, float), 0.1), free=False
    )
    sol = m.solve([particle], container=m.Circle((0.0, 0.0), DISH), tol=1e-10)
    assert abs(sol.total_energy - energy) < 1e-9 * energy
    assert abs(sol.forces[0][0] - force) < 1e-8 * abs(force) + 1e-15


# ---------------------------------------------------------------- with gravity


@functools.cache
def fe_gravity(name, lc):
    return fr.convergence(fr.scene(name), fr.SIZES, dish=DISH, lc=lc)


@needs_solver
@pytest.mark.slow
@pytest.mark.parametrize("name", ["rectangle", "tip"])
def test_solver_with_gravity_against_fe_with_the_mass_term(name):
    """(laplacian - 1/lc^2) h = 0 at lc = 1 (the particles' size): P2 with the mass term against the solver."""
    from capsym import meniscus as m

    lc = 1.0
    study = fe_gravity(name, lc)
    assert 3.5 < study.rate < 4.5, study.rate
    sol = m.solve(solver_particles(name), container=m.Circle((0.0, 0.0), DISH), lc=lc, tol=1e-11)
    de = abs(sol.total_energy - study.energy) / study.energy
    assert de < 1e-7, f"{name}: {sol.total_energy!r} vs FE {study.energy!r} ({de:.1e})"
    assert de <= 3 * study.error / study.energy + 1e-9  # within the FE's own error
    scale = max(float(np.max(np.abs(study.forces))), float(np.max(np.abs(study.torques))), 1e-3)
    assert np.max(np.abs(sol.forces - study.forces)) <= max(2 * study.force_error, 1e-7 * scale)
    assert np.max(np.abs(sol.torques - study.torques)) <= max(2 * study.torque_error, 1e-7 * scale)
