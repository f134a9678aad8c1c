"""The bench's naive model: its forces are the gradient of its energy."""

import numpy as np

from capsym.scene.benchmark import A, crowd, naive


def test_naive_forces_are_the_gradient_of_its_energy():
    """Central differences of the naive energy (every pair exact, every host term) for two
    disks of a 30-disk crowd around a post; the forces left out the pairs' dependence on the
    effective quadrupoles Q - Q_host before (off by up to 1.5e-4 here)."""
    s = crowd(30)
    _, F = naive(s)
    start = np.array([p.shape.centre for p in s.particles])
    h = 1e-3 * A
    for k in (0, 17):
        for ax in (0, 1):
            dp = np.zeros_like(start)
            dp[k, ax] = h
            ep = naive(s.moved(start + dp, np.zeros(len(start))))[0]
            em = naive(s.moved(start - dp, np.zeros(len(start))))[0]
            assert abs(-(ep - em) / (2 * h) - F[k, ax]) <= 1e-7 * np.abs(F[k]).max()
