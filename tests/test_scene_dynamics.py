"""Scene dynamics: the single-particle migration to a post and the pair approach law as special cases."""

import math

import numpy as np
import pytest

from capsym import migration
from capsym.meniscus import Circle, Particle, quadrupole
from capsym.scene import Micropost, Scene, SceneError
from capsym.scene.dynamics import run


def test_migration_toward_a_post():
    """One aligned particle: the path of capsym.migration.trajectory (pinned closure).

    The scene's host term adds the log host's modes n >= 3, relative size
    s (a/L)^4 / (2 h) ~ 1e-5 at these distances, so 1e-4 is the test's tolerance."""
    a, h, Rm, psi, gamma, mu, Cd = 5e-6, 25e-9, 1e-4, 0.28, 0.05, 3e-3, 10.0
    L0 = 4e-4
    scene = Scene(
        [Particle(Circle((0.0, L0), a), quadrupole(h, math.pi / 2))],
        interface=Micropost(Rm=Rm, psi=psi),
        gamma=gamma,
        drag=[(mu * a * Cd, 1.0)],
    )
    path = run(scene, 80.0, n_out=5, rtol=1e-9, tol=1e-4, relative=True, progress=False)
    ref = migration.trajectory(path.t, L0=L0, a=a, h=h, Rm=Rm, psi=psi, gamma=gamma, mu=mu, Cd=Cd)
    L = np.hypot(*path.positions[:, 0].T)
    assert path.stop == "end" and L[-1] < 0.7 * L0
    assert np.allclose(L, ref.L, rtol=1e-4)
    assert np.allclose(path.positions[:, 0, 0], 0.0, atol=1e-12)  # radial: no tangential force


def test_pair_approach_law():
    """Two aligned quadrupoles from 20a to 10a: r^6 = 6K(t_c - t), to the (a/r)^4 correction."""
    a, h, gamma, mu, Cd = 1e-5, 1e-7, 0.072, 1e-3, 32 / 3
    kw = {"a": a, "h1": h, "h2": h, "gamma": gamma, "mu": mu, "Cd": Cd}
    r0 = 20 * a
    tc = migration.pair_contact_time(r0, **kw)
    t10 = tc - (10 * a) ** 6 / (r0**6 / tc)
    ps = [Particle(Circle((0, 0), a), quadrupole(h)), Particle(Circle((r0, 0), a), quadrupole(h))]
    path = run(
        Scene(ps, gamma=gamma, drag=[(mu * a * Cd, 1e-9)] * 2), float(t10), n_out=6, rtol=1e-9, progress=False
    )
    r = path.positions[:, 1, 0] - path.positions[:, 0, 0]
    law = migration.pair_separation(path.t, tc=tc, **kw)
    assert r[-1] == pytest.approx(10 * a, rel=2e-3)
    # the next term, +36 pi gamma h^2 a^8 / r^8, slows the approach: dr/dt = -K r^-5 (1 - 6 a^4 / r^4),
    # so r^6 = r0^6 - 6 K t + 18 a^4 (r0^2 - r^2), and r / r_law - 1 = 3 a^4 (r0^2 - r^2) / r^6
    slower = 3 * a**4 * (r0**2 - r**2) / r**6
    assert np.all(np.abs(r / law - 1 - slower) <= 0.1 * slower + 1e-8)


def test_contact_stops_the_run(tmp_path):
    a = 1e-5
    ps = [Particle(Circle((0, 0), a), quadrupole(1e-7)), Particle(Circle((2.6 * a, 0), a), quadrupole(1e-7))]
    path = run(Scene(ps), 1e3, n_out=4, progress=False, contact_gap=0.05 * a)
    assert path.stop == "contact 0 1"
    gap = path.positions[-1, 1, 0] - path.positions[-1, 0, 0] - 2 * a
    assert gap == pytest.approx(0.05 * a, rel=1e-6)
    path.to_csv(tmp_path / "t.csv")
    assert (tmp_path / "t.csv").read_text().count("\n") == 1 + 2 * len(path.t)


def test_limits_and_bad_input():
    a = 1e-5
    ps = [Particle(Circle((0, 0), a), quadrupole(1e-7)), Particle(Circle((4 * a, 0), a), quadrupole(1e-7))]
    path = run(Scene(ps), 1e3, n_out=50, max_steps=20, progress=False)
    assert path.stop == "steps" and path.t[-1] < 1e3
    with pytest.raises(SceneError, match="t_end"):
        run(Scene(ps), -1.0)
    with pytest.raises(SceneError, match="external"):
        run(Scene(ps), 1.0, external=[[1.0, 2.0]])


def test_external_force_drags_a_lone_particle():
    a, zeta = 1e-5, 1e-7
    scene = Scene([Particle(Circle((0, 0), a), quadrupole(1e-7))], drag=[(zeta, 1.0)])
    path = run(scene, 2.0, n_out=3, external=[[1e-9, 0.0]], progress=False)
    assert path.positions[-1, 0, 0] == pytest.approx(2.0 * 1e-9 / zeta, rel=1e-9)


def test_contact_merges_into_a_rigid_body():
    """on_contact="merge": two disks that touch move on as one body (their separation frozen),
    turning and translating together while the third comes on."""
    a = 5e-6
    ps = [
        Particle(Circle((x * a, y * a), a), quadrupole(2.5e-7, al))
        for x, y, al in [(0, 0, 0.0), (2.6, 0, 0.0), (1.3, 6.0, 0.3)]
    ]
    scene = Scene(ps, gamma=0.05, viscosity=3e-3)
    path = run(scene, 2e-3, n_out=3, tol=0.2, relative=True, on_contact="merge", progress=False, rtol=1e-4)
    assert [w for _, w in path.merges][:1] == ["contact 0 1"]
    t_merge = path.merges[0][0]
    after = path.t > t_merge
    assert after.any()
    sep = np.hypot(*(path.positions[:, 1] - path.positions[:, 0]).T)
    assert np.allclose(sep[after], 2 * a + 1e-2 * a, rtol=1e-9)  # the contact gap, frozen
    # both members turn by the same angle after the merge
    turn = path.angles[after] - path.angles[-1:]
    assert np.allclose(turn[:, 0], turn[:, 1])
    with pytest.raises(SceneError, match="on_contact"):
        run(scene, 1.0, on_contact="glue", progress=False)
