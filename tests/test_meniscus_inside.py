"""The point-in-footprint test (``capsym.meniscus.geometry.inside``) against the winding number.

``inside`` counts the crossings of a horizontal ray with the polygon of a curve's samples;
the reference sums the angles the polygon's edges subtend at the point (its winding number
over 2 pi), a different computation of the same property, on random points, points within
1e-9 of the boundary and points on grids, for convex and non-convex footprints.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from capsym.meniscus import Circle, Ellipse, Polygon
from capsym.meniscus.geometry import _samples, inside

SHAPES = {
    "circle": Circle((0.3, 0.2), 1.0),
    "ellipse": Ellipse((0.0, 0.0), 1.0, 0.3, 0.7),
    "rectangle": Polygon([(-2, -0.5), (2, -0.5), (2, 0.5), (-2, 0.5)], corner_radius=0.1),
    "non-convex": Polygon([(0, 0), (2, 0), (2, 2), (1, 0.5), (0, 2)], corner_radius=0.05),
}


def winding(shape, points, m=1024):
    z = _samples(shape, m)[1]
    w = np.asarray(points)[..., None] - z
    return np.rint(np.angle(np.roll(w, -1, axis=-1) / w).sum(axis=-1) / (2 * np.pi)).astype(int)


@pytest.mark.parametrize("name", SHAPES)
def test_the_crossing_test_is_the_winding_number(name):
    shape = SHAPES[name]
    rng = np.random.default_rng(7)
    boundary = _samples(shape, 1024)[1]
    points = np.concatenate(
        [
            rng.uniform(-3, 3, 4000) + 1j * rng.uniform(-3, 3, 4000),
            boundary[rng.integers(0, 1024, 2000)] * (1 + rng.normal(0, 1e-9, 2000)),
            0.5 * (boundary[:-2] + boundary[1:-1]) * (1 + 1e-9),  # edge midpoints, just outside or in
        ]
    ).reshape(-1, 2)
    w = winding(shape, points)
    assert set(np.unique(w)) <= {0, 1}  # counter-clockwise simple curves
    np.testing.assert_array_equal(inside(shape, points), w == 1)


@settings(max_examples=60, deadline=None)
@given(
    x=st.floats(-3, 3),
    y=st.floats(-3, 3),
    name=st.sampled_from(sorted(SHAPES)),
)
def test_any_point(x, y, name):
    shape = SHAPES[name]
    assert bool(inside(shape, np.array([x + 1j * y]))[0]) == (winding(shape, np.array([x + 1j * y]))[0] == 1)


def test_shape_is_kept_and_empty_input_works():
    shape = SHAPES["circle"]
    grid = np.linspace(-2, 2, 12)[:, None] + 1j * np.linspace(-2, 2, 5)[None, :]
    assert inside(shape, grid).shape == (12, 5)
    assert inside(shape, np.zeros(0, complex)).shape == (0,)
