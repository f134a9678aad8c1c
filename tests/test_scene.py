"""Scenes: the file format, its checks, and the compiled model against the meniscus solver."""

import functools
import math
import sys
from pathlib import Path

import numpy as np
import pytest

from capsym import pair
from capsym.meniscus import Circle, Ellipse, Particle, Saddle, elliptic_quadrupole, quadrupole, solve
from capsym.meniscus import Micropost as PostHost
from capsym.scene import Curved, Micropost, Scene, SceneError, compile

sys.path.insert(0, str(Path(__file__).parent))  # the shared cases live beside the tests
from scene_cases import random_centres

ELL = 1e-5  # m: the particles' radius; the references are solved in units of it
GAMMA = 0.072


def _scene(centres, hs, alphas, radius=1.0, **kw):
    ps = [
        Particle(Circle(np.asarray(c) * ELL, radius * ELL), quadrupole(h * ELL, al))
        for c, h, al in zip(centres, hs, alphas, strict=True)
    ]
    return Scene(ps, gamma=GAMMA, **kw)


def _reference(centres, hs, alphas, radius=1.0, **kw):
    ps = [
        Particle(Circle(c, radius), quadrupole(h, al)) for c, h, al in zip(centres, hs, alphas, strict=True)
    ]
    return solve(ps, tol=1e-12, **kw)


# ------------------------------------------------------------------ the file


def _write(tmp_path, text):
    path = tmp_path / "s.toml"
    path.write_text(text)
    return path


GOOD = """
gamma = 0.05
tol = 1e-6
[interface]
kind = "micropost"
Rm = 1e-4
psi = 0.2
Rring = 1e-2
[[particles]]
shape = "circle"
centre = [3e-4, 0.0]
radius = 1e-5
h = 2.5e-8
alpha = 0.1
[[particles]]
shape = "ellipse"
centre = [0.0, 4e-4]
a = 2e-5
b = 1e-5
angle = 0.3
H = 1e-8
free = "heave"
"""


def test_toml_round_trip(tmp_path):
    scene = Scene.from_toml(_write(tmp_path, GOOD))
    assert isinstance(scene.interface, Micropost) and scene.gamma == 0.05
    text = scene.to_toml(tmp_path / "out.toml")
    again = Scene.from_toml(tmp_path / "out.toml")
    assert again.to_toml() == text
    assert isinstance(again.particles[1].shape, Ellipse) and again.particles[1].free == "heave"
    assert again.particles[0].height.amplitude == 2.5e-8


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (("radius = 1e-5", "radius = -1e-5"), r"particles\[0\]\.radius \(line 12\): expected a radius > 0"),
        (("radius = 1e-5", "radius = 1e-5\ncolour = 3"), r"particles\[0\]\.colour \(line 13\): unknown key"),
        (("psi = 0.2", 'psi = "0.2"'), r"interface\.psi \(line 7\): expected a number"),
        (("Rm = 1e-4\n", ""), r"interface\.Rm: missing"),
        (("centre = [0.0, 4e-4]", "centre = [3.1e-4, 0.0]"), r"particles\[0\] and particles\[1\].*overlap"),
        (("centre = [3e-4, 0.0]", "centre = [1.05e-4, 0.0]"), r"particles\[0\].*overlaps the post"),
        (('free = "heave"', "free = 2"), r"particles\[1\]\.free \(line 22\)"),
        (("gamma = 0.05", "gamma = 0.05 0.1"), r"not valid TOML: .*line 2"),
    ],
)
def test_toml_errors_name_the_key(tmp_path, change, message):
    path = _write(tmp_path, GOOD.replace(*change, 1))
    with pytest.raises(SceneError, match=message) as err:
        Scene.from_toml(path)
    assert "\n" not in str(err.value)  # one line


def test_no_text_is_evaluated(tmp_path):
    path = _write(tmp_path, GOOD.replace("h = 2.5e-8", "h = \"__import__('os').getcwd()\""))
    with pytest.raises(SceneError, match=r"particles\[0\]\.h .*expected a number"):
        Scene.from_toml(path)


def test_scene_checks_arguments():
    with pytest.raises(SceneError, match="particles: expected a non-empty list"):
        Scene([])
    with pytest.raises(SceneError, match=r"interface\.psi"):
        Micropost(Rm=1e-4, psi=2.0)
    with pytest.raises(SceneError, match="overlap"):
        _scene([(0, 0), (1.5, 0)], [0.01, 0.01], [0, 0])


# ------------------------------------------------------------------ the model


@pytest.mark.parametrize("tol", [1e-2, 1e-5, 1e-9])
@pytest.mark.parametrize("r", [2.2, 3.0, 6.0, 30.0])
def test_pair_within_bound(r, tol):
    scene = _scene([(0, 0), (r * math.cos(0.4), r * math.sin(0.4))], [0.01, 0.007], [0.3, -0.2])
    m = compile(scene, tol=tol, relative=True)
    exact = (
        pair.energy(r, a=1.0, h1=0.01, h2=0.007, alpha1=0.3 - 0.4, alpha2=-0.2 - 0.4, tol=1e-13)
        * GAMMA
        * ELL**2
    )
    assert abs(m.energy() - exact) <= m.error_bound <= tol * abs(exact) * (1 + 1e-6)


def test_forces_and_torques_against_the_solver():
    centres, hs, als = [(0, 0), (3, 1), (-1, 3.5)], [0.01, 0.007, -0.008], [0.3, -0.4, 1.0]
    m = compile(_scene(centres, hs, als), tol=1e-9, relative=True)
    sol = _reference(centres, hs, als)
    assert abs(m.energy() - sol.energy * GAMMA * ELL**2) <= m.error_bound
    scale = np.abs(sol.forces).max()
    assert np.allclose(m.forces() / (GAMMA * ELL), sol.forces, atol=1e-7 * scale)
    assert np.allclose(m.torques() / (GAMMA * ELL**2), sol.torques, atol=1e-7 * np.abs(sol.torques).max())


def test_saddle_superposition_is_exact():
    """In a uniform saddle each particle's neighbours see Q - Q_host: the model equals the solver."""
    centres, hs, als = [(0.3, -0.2), (3.3, 0.8)], [0.01, 0.007], [0.3, -0.4]
    scene = _scene(centres, hs, als, interface=Curved(dc0=0.02 / ELL, axis=0.5))
    m = compile(scene, tol=1e-10, relative=True)
    sol = _reference(centres, hs, als, host=Saddle(0.02, 0.5))
    assert abs(m.energy() / (GAMMA * ELL**2) - sol.energy) <= 1e-10 * abs(sol.energy)
    assert np.allclose(m.forces() / (GAMMA * ELL), sol.forces, atol=1e-8 * np.abs(sol.forces).max())
    assert np.allclose(m.torques() / (GAMMA * ELL**2), sol.torques, rtol=1e-8)


@pytest.mark.parametrize("L", [2.0, 3.0, 5.0, 10.0])
def test_particle_near_post_within_bound(L):
    """Host terms, higher log modes and the post's reflection bound, against the solver with the post."""
    scene = _scene(
        [(5 * L, 0.0)], [0.02], [0.3], radius=1.0, interface=Micropost(Rm=5 * ELL, psi=0.2, Rring=250 * ELL)
    )
    m = compile(scene, tol=1e-3, relative=True)
    sol = solve(
        [Particle(Circle((5 * L, 0.0), 1.0), quadrupole(0.02, 0.3))],
        host=PostHost(5.0, 0.2),
        container=Circle((0, 0), 250.0),
        tol=1e-12,
    )
    err = abs(m.energy() / (GAMMA * ELL**2) - sol.energy)
    assert err <= m.error_bound / (GAMMA * ELL**2)


def test_ring_on_post_within_bound():
    k = np.arange(5)
    centres = [(3.0 * 5 * math.cos(t), 3.0 * 5 * math.sin(t)) for t in 2 * np.pi * k / 5]
    hs, als = [0.02] * 5, list(2 * np.pi * k / 5)
    iface = Micropost(Rm=5 * ELL, psi=0.2, Rring=250 * ELL)
    sol = _reference(centres, hs, als, host=PostHost(5.0, 0.2), container=Circle((0, 0), 250.0))
    for tol in (1e-2, 1e-5):
        m = compile(_scene(centres, hs, als, interface=iface), tol=tol, relative=True)
        assert (
            abs(m.energy() / (GAMMA * ELL**2) - sol.energy)
            <= m.error_bound / (GAMMA * ELL**2)
            <= tol * abs(sol.energy) * 1.01
        )


@functools.cache
def _close_scenes():
    """8 random scenes of 3 to 6 disks a few radii apart, each with its solver reference."""
    rng = np.random.default_rng(7)
    scenes = []
    for _ in range(8):
        n = int(rng.integers(3, 7))
        centres = random_centres(rng, n, 2.5 * n, 2.4)
        hs, als = rng.uniform(-0.01, 0.01, n), rng.uniform(0, np.pi, n)
        scenes.append((centres, hs, als, _reference(centres, hs, als)))
    return scenes


def test_random_close_scenes_within_bound():
    """3 to 6 particles a few radii apart: the compiled error never exceeds error_bound."""
    methods = set()
    for centres, hs, als, sol in _close_scenes():
        for tol in (1e-2, 1e-4, 1e-7):
            m = compile(_scene(centres, hs, als), tol=tol, relative=True)
            err = abs(m.energy() / (GAMMA * ELL**2) - sol.energy)
            assert err <= m.error_bound / (GAMMA * ELL**2), (len(centres), tol, m.pairs)
            methods |= {
                k for k, v in m.pairs.items() if isinstance(v, int) and v and k not in ("enumerated",)
            }
    assert "cluster" in methods and any(
        k.startswith("series") for k in methods
    )  # exact: test_pair_within_bound


def test_non_circular_particles_are_solved_in_clusters():
    ps = [
        Particle(Ellipse((0, 0), 2 * ELL, ELL, angle=0.3), elliptic_quadrupole(0.01 * ELL)),
        Particle(Circle((4 * ELL, 0.5 * ELL), ELL), quadrupole(0.01 * ELL)),
    ]
    m = compile(Scene(ps, gamma=GAMMA), tol=1e-6, relative=True)
    sol = solve(
        [
            Particle(Ellipse((0, 0), 2, 1, angle=0.3), elliptic_quadrupole(0.01)),
            Particle(Circle((4, 0.5), 1.0), quadrupole(0.01)),
        ],
        tol=1e-12,
    )
    assert m.clusters and abs(m.energy() / (GAMMA * ELL**2) - sol.energy) <= m.error_bound / (GAMMA * ELL**2)


def test_unreachable_tolerance_says_what_is_achievable():
    scene = _scene([(0, 0), (3, 0)], [0.01, 0.01], [0, 0])
    with pytest.raises(SceneError, match="not reachable: the error bound achieved is"):
        compile(scene, tol=1e-40, relative=False)


def test_explain_lists_every_choice():
    m = compile(_scene([(0, 0), (3, 0), (40, 0)], [0.01, 0.01, 0.01], [0, 0, 0]), tol=1e-6, relative=True)
    text, data = m.explain(), m.explain(as_dict=True)
    assert "budget" in text and "pairs" in text and "force error bound" in text and "estimated" in text
    assert data["force bound (N)"] == pytest.approx(m.force_bound.tolist())
    assert len(data["torque bound (N m)"]) == 3
    assert sum(v["spent (J)"] for v in data["budget"].values()) == pytest.approx(data["error bound (J)"])
    assert data["error bound (J)"] <= data["tolerance (J)"]


def test_random_close_scenes_forces_and_torques_within_bound():
    """The same random close scenes: |F - F_solver| <= force_bound and |T - T_solver| <= torque_bound
    for every particle (the reference's own a-posteriori error allowed), and a bound 10x smaller
    fails in some case (the test can fail)."""
    worst_f = worst_t = 0.0
    for centres, hs, als, sol in _close_scenes():
        ref = sol.force_error
        for tol in (1e-2, 1e-4, 1e-7):
            m = compile(_scene(centres, hs, als), tol=tol, relative=True)
            ef = np.hypot(*(m.forces() / (GAMMA * ELL) - sol.forces).T)
            et = np.abs(m.torques() / (GAMMA * ELL**2) - sol.torques)
            fb, tb = m.force_bound / (GAMMA * ELL), m.torque_bound / (GAMMA * ELL**2)
            assert np.all(ef <= fb + math.sqrt(2) * ref), (len(centres), tol, ef, fb, m.pairs)
            assert np.all(et <= tb + ref), (len(centres), tol, et, tb, m.pairs)
            worst_f = max(worst_f, float(np.max((ef - math.sqrt(2) * ref) / fb)))
            worst_t = max(worst_t, float(np.max((et - ref) / tb)))
    assert worst_f > 0.1 and worst_t > 0.1, (worst_f, worst_t)


def test_neglected_pair_gradient_bound_holds_against_the_exact_pair():
    """The secant bound of the neglected pairs' force and torque, against the exact pair's
    radial force and its angular derivatives (central differences of the exact energy)."""
    from capsym.scene import gradient_bounds

    rng = np.random.default_rng(3)
    worst = 0.0
    for r in (4.0, 5.0, 8.0, 15.0, 40.0):
        h1, h2 = rng.uniform(0.002, 0.01, 2)
        a1, a2 = rng.uniform(0, np.pi, 2)

        def energy(b1, b2, rr=r, h1=h1, h2=h2):
            return pair.energy(rr, a=1.0, h1=h1, h2=h2, alpha1=b1, alpha2=b2, tol=1e-14)

        d = 1e-4
        fr, _ = pair.force(r, a=1.0, h1=h1, h2=h2, alpha1=a1, alpha2=a2, tol=1e-14)
        dE1 = (energy(a1 + d, a2) - energy(a1 - d, a2)) / (2 * d)
        dE2 = (energy(a1, a2 + d) - energy(a1, a2 - d)) / (2 * d)
        force = math.hypot(fr, (dE1 + dE2) / r)  # the line turning by theta turns both alphas by -theta
        one = np.array([r])
        fb, tb = gradient_bounds.neglected(
            2,
            np.array([0]),
            np.array([1]),
            one,
            np.ones(1),
            np.array([h1, h2]),
            np.array([h1, h2]),
            np.zeros(2),
        )
        for k, torque in ((0, abs(dE1)), (1, abs(dE2))):
            assert force <= fb[k] and torque <= tb[k], (r, force, fb, torque, tb)
            worst = max(worst, force / fb[k], torque / tb[k])
    assert worst > 0.1  # a bound 10x smaller fails


def test_unlisted_tail_gradient_bound_covers_every_pair_beyond_the_radius():
    """The tail's bound (cell sums of where the centres are) against the force and torque
    that every pair beyond the radius exerts on the lattice's centre, summed by magnitude
    (the pair law's series to (a/r)^26 with its slopes, r >= 10 a)."""
    from types import SimpleNamespace

    from capsym.scene import gradient_bounds
    from capsym.scene.compile import _far_RP, _far_slopes, _packing

    g = np.arange(-20, 21) * 2.5
    z = (g[:, None] + 1j * g[None, :]).ravel()
    z = z[np.abs(z) < 50]
    n, rc = len(z), 10.0
    prep = SimpleNamespace(z=z, a=np.ones(n), inner=np.ones(n), sums={}, shift=0.0)
    rng = np.random.default_rng(5)
    Q = 0.01 * np.exp(1j * rng.uniform(0, np.pi, n))
    q = np.abs(Q)
    fb, tb = gradient_bounds.tail(n, rc, 1.0, q, q, np.zeros(n), lambda p: _packing(prep, rc, p))
    c = int(np.argmin(np.abs(z)))  # the centre, where the tail is largest
    far = np.flatnonzero(np.abs(z - z[c]) > rc)
    d = z[far] - z[c]
    r, u = np.abs(d), d / np.abs(d)
    _, P, _, _ = _far_RP(r, np.ones_like(r), 26)
    dR, dP, _, _ = _far_slopes(r, np.ones_like(r), 26)
    mix = Q[c] * Q[far] * u**4
    dE_dr = (q[c] ** 2 + q[far] ** 2) * dR + mix.real * dP
    dE_dth = (4j * mix).real * P
    force = np.sum(np.abs(dE_dr * u + 1j * u * dE_dth / r))
    torque = np.sum(np.abs((-2j * mix).real * P))
    assert force <= fb[c] and torque <= tb[c], (force, fb[c], torque, tb[c])
    assert force > fb[c] / 10 and torque > tb[c] / 10  # measured 0.43 and 0.66: a 10x looser bound fails


@pytest.mark.parametrize("L", [2.0, 10.0])
def test_post_forces_and_torques_within_bound(L):
    """Around a post the estimated parts (host and post rests) dominate the force bound: it
    holds against the solver with the post for one disk and a ring of five."""
    iface = Micropost(Rm=5 * ELL, psi=0.2, Rring=250 * ELL)
    post = {"host": PostHost(5.0, 0.2), "container": Circle((0, 0), 250.0)}
    k = np.arange(5)
    cases = [([(5 * L, 0.0)], [0.02], [0.3])]
    if L == 2.0:
        t = 2 * np.pi * k / 5
        cases.append(([(15 * math.cos(u), 15 * math.sin(u)) for u in t], [0.02] * 5, list(t)))
    for centres, hs, als in cases:
        sol = _reference(centres, hs, als, **post)
        m = compile(_scene(centres, hs, als, interface=iface), tol=1e-2, relative=True)
        ef = np.hypot(*(m.forces() / (GAMMA * ELL) - sol.forces).T)
        et = np.abs(m.torques() / (GAMMA * ELL**2) - sol.torques)
        assert np.all(ef <= m.force_bound / (GAMMA * ELL) + math.sqrt(2) * sol.force_error)
        assert np.all(et <= m.torque_bound / (GAMMA * ELL**2) + sol.force_error)


@pytest.mark.parametrize("order", [4, 8, 14, 20, 26])
def test_series_slopes_within_their_bound(order):
    """The series pairs' radial forces (``_far_slopes``) against the exact free pair's force,
    where that is accurate enough to judge (4 <= r / a <= 8), and the bound not 10x loose."""
    from capsym import pair
    from capsym.scene.compile import _far_slopes

    r = np.array([4.0, 4.5, 5.0, 6.0, 8.0])
    one, zero = np.ones_like(r), np.zeros_like(r)
    fR, eFR = pair.force(r, a=one, h1=one, h2=zero, tol=1e-15)
    fS, eFS = pair.force(r, a=one, h1=one, h2=one, tol=1e-15)
    dR, dP, eR, eP = _far_slopes(r, one, order)
    judged = (eR > 10 * eFR) & (eP > 10 * (eFS + 2 * eFR))
    assert judged.sum() >= 2
    errR, errP = np.abs(dR + fR), np.abs(dP + (fS - 2 * fR))
    assert np.all(errR[judged] <= eR[judged]) and np.all(errP[judged] <= eP[judged])
    assert np.all(errR[judged] > eR[judged] / 10) and np.all(errP[judged] > eP[judged] / 10)
