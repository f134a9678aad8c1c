"""Bounded work: the caps of the series and solvers, stalls, and the fit's cost."""

from __future__ import annotations

import math

import numpy as np
import pytest

from capsym import asymptotics, greens, migration, track
from capsym.track import Track, infer

KW = {"a": 5e-6, "h": 25e-9, "Rm": 1e-4, "psi": 0.28, "gamma": 0.05, "mu": 3e-3, "Cd": 10.0}


def test_green_function_refuses_a_ring_just_outside_the_post():
    with pytest.raises(ValueError, match=r"needs .* terms .* beyond the caps"):
        greens.annulus_green(1.00001, 0.0, 1.00002, 0.1, Rm=1.0, Rring=1.0001)
    with pytest.raises(ValueError, match="term-points per call"):
        L = np.full(10**5, 1.5)
        greens.annulus_green(L, 0.0, 1.6, 0.1, Rm=1.0, Rring=2.0, terms=5000)
    assert np.isfinite(greens.annulus_green(1.001, 0.0, 1.002, 0.1, Rm=1.0, Rring=1.01))


def test_particle_near_post_caps_its_nodes_and_tolerance():
    scene = {"Rm": 1.0, "Rring": 20.0, "a": 0.1, "L0": 3.0, "h_qp": 1e-3, "psi": 0.2}
    with pytest.raises(ValueError, match=r"^N must be an integer in \[5, 513\]"):
        greens.particle_near_post(**scene, N=10**6)
    with pytest.raises(ValueError, match=r"^tol must be"):
        greens.particle_near_post(**scene, tol=1e-30)


def test_reference_solution_caps_its_multipoles_and_says_so():
    scene = {"a": 0.2, "h_qp": 0.01, "Rm": 1.0, "psi": math.radians(15)}
    with pytest.raises(ValueError, match=r"^max_terms must be"):
        asymptotics.reference_solution(**scene, L0=3.0, max_terms=4096)
    close = asymptotics.reference_solution(**scene, L0=1.21, max_terms=16)
    assert not close.converged and close.terms <= 16 and close.error > 1e-12
    assert asymptotics.reference_solution(**scene, L0=3.0).converged


@pytest.mark.parametrize("drag", [{"mu": 0.0}, {"mu": -3e-3}, {"Cd": 0.0}, {"Cd": -1.0}, {"a": -1e-6}])
def test_trajectory_needs_a_positive_drag(drag):
    with pytest.raises(ValueError, match="must be a finite number > 0"):
        migration.trajectory(np.linspace(0, 10, 3), L0=6e-4, **{**KW, **drag})


def test_trajectory_stops_when_the_particle_stalls():
    stall = migration.stall_radius(a=KW["a"], h=KW["h"], Rm=KW["Rm"], psi=KW["psi"])
    path = migration.trajectory(np.linspace(0, 1e4, 61), L0=6e-4, **KW)
    assert path.t_stop is None and path.t_stall is not None and path.t_stall < 2e3
    assert path.t.size == 61 and np.all(path.L[path.t > path.t_stall] == path.L[-1])
    assert abs(path.L[-1] - stall) <= migration.STALL * stall * 10 + path.error
    # the paper's closure has no stall: it reaches the post and stops there
    paper = migration.trajectory(np.linspace(0, 1e4, 61), L0=6e-4, closure="paper", **KW)
    assert paper.t_stall is None and paper.t_stop is not None and paper.t[-1] <= paper.t_stop


def _track(n, noise=0.3e-6, seed=0):
    path = migration.trajectory(np.linspace(0, 300, n), L0=6e-4, closure="paper", **KW)
    return Track(path.t, path.L + np.random.default_rng(seed).normal(0, noise, path.L.size))


def test_fit_searches_the_smoothing_window_once(monkeypatch):
    calls = []
    search = track._window

    def counted(L, window):
        calls.append(window)
        return search(L, window)

    monkeypatch.setattr(track, "_window", counted)
    infer(_track(400), boot=20, **{k: KW[k] for k in ("a", "gamma", "mu", "Cd", "Rm", "psi")})
    assert sum(w is None for w in calls) == 1  # the replicates reuse the chosen window


def test_fit_refuses_work_beyond_its_cap_before_starting():
    big = Track(np.arange(200_000.0), np.linspace(6e-4, 5e-4, 200_000))
    with pytest.raises(ValueError, match="use at most 49 replicates"):
        infer(big, boot=100, **{k: KW[k] for k in ("a", "gamma", "mu", "Cd", "Rm", "psi")})


def test_long_track_filter_matches_scipy():
    from scipy.signal import savgol_filter

    L = np.cumsum(np.random.default_rng(1).normal(size=3000)) * 1e-3
    for deriv in (0, 1):
        direct = savgol_filter(L, 301, 3, deriv=deriv, delta=0.1)
        monkey = track._DIRECT
        try:
            track._DIRECT = 0
            by_fft = track._filter(L, 301, deriv=deriv, delta=0.1)
        finally:
            track._DIRECT = monkey
        assert np.max(np.abs(by_fft - direct)) <= 1e-12 * np.max(np.abs(direct))


def test_fit_of_a_constant_track_or_a_flat_host_is_a_clear_error():
    flat = Track(np.arange(20.0), np.full(20, 5e-4))
    scene = {k: KW[k] for k in ("a", "gamma", "mu", "Cd", "Rm", "psi")}
    with pytest.raises(ValueError, match="does not change along the track"):
        infer(flat, boot=0, **scene)
    with pytest.raises(ValueError, match="does not change along the track"):
        infer(_track(100), boot=0, **{**scene, "psi": 0.0})
    with pytest.raises(ValueError, match="does not approach the post"):
        track.loglog_slope(flat)
