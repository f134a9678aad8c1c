"""The uniformly valid composite near a micropost against the boundary-integral solution.

The exact reference is ``capsym.greens.particle_near_post`` (the annulus Green's function
with singularities on the contact line; ring far away), which shares no code with the
matched asymptotics.  The scene is the paper's Fig. 29: a disk of a = 5 um with
h_qp = 4 nm near a post of R_m = 100 um, slope 15 degrees.
"""

import math

import numpy as np
import pytest

from capsym import asymptotics, greens

SCENE = {"Rm": 100.0, "a": 5.0, "h_qp": 0.004, "psi": math.radians(15)}  # lengths in um
RING = 1e4
DISTANCES = [150.0, 300.0, 600.0, 1200.0]


def _errors(L0, radius=1.2):
    """Largest error of each order on a circle of ``radius`` a about the particle.

    A constant is removed: the post's pinning reflects the particle's disturbance back as
    a nearly uniform shift, which no order of the local composite contains.
    """
    sol = greens.particle_near_post(Rring=RING, L0=L0, **SCENE)
    theta = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    x = L0 + radius * SCENE["a"] * np.cos(theta)
    y = radius * SCENE["a"] * np.sin(theta)
    exact = sol.height(np.hypot(x, y), np.arctan2(y, x))
    out = []
    for order in (0, 1, 2):
        d = asymptotics.composite_height(x, y, L0=L0, order=order, **SCENE) - exact
        out.append(np.max(np.abs(d - d.mean())))
    return np.array(out), sol.error


@pytest.fixture(scope="module")
def table():
    return {L0: _errors(L0) for L0 in DISTANCES}


def test_each_order_improves_on_the_last(table):
    for L0, (errors, exact_error) in table.items():
        assert errors[0] > 10 * errors[1] > 100 * errors[2], L0
        assert exact_error < 1e-3 * errors[2], "the reference must be far more accurate than the composite"


def test_error_falls_as_a_power_of_a_over_L0(table):
    # order N leaves out the host's modes beyond N + 1: the error is O((a/L0)^(N+2))
    x = np.log(SCENE["a"] / np.array(DISTANCES))
    for order, expected in ((0, 2), (1, 3), (2, 4)):
        y = np.log([table[L0][0][order] for L0 in DISTANCES])
        slope = np.polyfit(x, y, 1)[0]
        assert slope == pytest.approx(expected, abs=0.3), order


def test_fig29_scene_order_two_is_within_a_ten_thousandth_of_h_qp(table):
    errors, _ = table[300.0]
    assert errors[2] < 1e-4 * SCENE["h_qp"]
