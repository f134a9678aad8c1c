"""A compiled plan reused along a trajectory: the same numbers, honest bounds, stale beyond its skin."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from capsym.scene import Scene, compile
from capsym.scene.compile import StalePlan
from capsym.scene.dynamics import run

CROWD = Path(__file__).resolve().parents[1] / "examples" / "crowd_on_post.toml"


def _crowd(n):
    s = Scene.from_toml(CROWD)
    return dataclasses.replace(s, particles=s.particles[:n])


def test_planned_model_matches_a_fresh_compile_inside_the_skin():
    s = _crowd(8)
    a = 5e-6
    m0 = compile(s, skin=a / 2)
    rng = np.random.default_rng(3)
    start = np.array([p.shape.centre for p in s.particles])
    for _ in range(3):
        step = rng.uniform(-1, 1, (8, 2))
        step *= 0.45 * a / np.hypot(*step.T).max()
        moved = s.moved(start + step, rng.uniform(-0.3, 0.3, 8))
        planned, fresh = compile(moved, plan=m0.plan), compile(moved)
        assert planned.error_bound <= s.tol * abs(planned.energy())
        gap = abs(planned.energy() - fresh.energy())
        assert gap <= planned.error_bound + fresh.error_bound
    with pytest.raises(StalePlan):
        compile(s.moved(start + np.array([0.6 * a, 0.0]), np.zeros(8)), plan=m0.plan)


def test_reduced_crowd_reuses_its_plan_along_the_same_trajectory():
    s = _crowd(20)
    fresh = run(s, 0.1, n_out=5, progress=False, skin=0.0)
    reused = run(s, 0.1, n_out=5, progress=False)
    assert fresh.compiles == fresh.evaluations + len(fresh.t)  # every evaluation and output compiled
    assert reused.compiles <= 3 < reused.evaluations
    assert reused.stop == fresh.stop == "end"
    # the same trajectory, within the integrator's own tolerance (rtol 1e-6 of a size)
    assert np.abs(reused.positions - fresh.positions).max() <= 1e-6 * 5e-6


def test_a_tolerance_out_of_reach_stops_the_run():
    """One disk migrating in from 3 post radii: the host modes' bound grows toward the post,
    so 1e-7 goes out of reach on the way; the run stops there and says why."""
    from capsym.meniscus import Circle, Particle, quadrupole
    from capsym.scene import Micropost

    a, Rm = 5e-6, 1e-4
    scene = Scene(
        [Particle(Circle((0.0, 3 * Rm), a), quadrupole(25e-9, np.pi / 2))],
        interface=Micropost(Rm=Rm, psi=0.28),
    )
    path = run(scene, 10.0, n_out=3, tol=1e-7, relative=True, progress=False)
    assert path.stop == "tol" and 0 < path.t_stop < 10.0
    assert "not reachable" in path.unreachable and np.isfinite(path.energies[0])


def test_a_bad_skin_is_one_error_naming_it():
    from capsym.scene import SceneError

    s = _crowd(3)
    for bad in (-1e-6, float("nan"), "1", True):
        with pytest.raises(SceneError, match="skin"):
            compile(s, skin=bad)
        with pytest.raises(SceneError, match="skin"):
            run(s, 1.0, skin=bad, progress=False)


def test_plan_tail_sums_hold_for_every_move_within_the_skin():
    """200 disks around a post (pairs beyond the neighbour radius left to the tail sums): the
    plan's cell sums, taken once for the worst case inside the skin, bound the true sums over
    the centres beyond rc after random moves of up to the skin (and moves that bring every
    pair closer, a contraction about the crowd's centre); the planned model at the moved
    positions is within its bound of a fresh compile at 4e-6."""
    from capsym.scene.benchmark import A, crowd
    from capsym.scene.compile import _POWERS

    s = crowd(200)
    skin = A / 2
    m = compile(s, tol=1e-5, relative=True, skin=skin)
    rc = m.plan["rc"]
    assert rc < m.plan["span"] and m.plan["sums"]  # the tail is in use
    sums = m.plan["sums"][rc]
    start = np.array([p.shape.centre for p in s.particles])
    centre = start.mean(axis=0)
    rng = np.random.default_rng(7)
    steps = []
    for _ in range(2):
        step = rng.normal(size=start.shape)
        steps.append(step / np.hypot(*step.T)[:, None] * rng.uniform(0, 1, (len(start), 1)) * skin * 0.999)
    inward = centre - start
    steps.append(inward / np.hypot(*inward.T)[:, None] * skin * 0.999)
    for step in steps:
        z = ((start + step) / A) @ np.array([1, 1j])
        r = np.abs(z[:, None] - z[None, :])
        far = r > rc
        for p in _POWERS:
            true = np.max(np.sum(np.where(far, r, np.inf) ** -float(p), axis=1))
            assert true <= sums[float(p)]
        moved = s.moved(start + step, np.zeros(len(start)))
        planned = compile(moved, tol=1e-5, relative=True, plan=m.plan)
        tight = compile(moved, tol=4e-6, relative=True)
        assert abs(planned.energy() - tight.energy()) <= planned.error_bound + tight.error_bound
        assert planned.error_bound <= 1e-5 * abs(planned.energy())
