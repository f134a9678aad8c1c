"""The cell sums that bound the unlisted pairs, against the sums themselves."""

import mpmath as mp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from capsym.scene.tail_sums import beyond


def _exact(z, rc, p):
    d = np.abs(z[:, None] - z[None, :])
    far = d > rc
    return float(np.max(np.sum(np.where(far, d, np.inf) ** -p, axis=1)))


@pytest.mark.parametrize("p", [4, 5, 8, 9, 12])
@pytest.mark.parametrize("kind", ["uniform", "clustered", "line", "lattice"])
def test_bounds_the_sum_and_is_not_loose(kind, p):
    rng = np.random.default_rng(3)
    n = 600
    if kind == "uniform":
        z = rng.uniform(0, 400, n) + 1j * rng.uniform(0, 400, n)
    elif kind == "clustered":  # dense knots far apart: the cells' boxes matter
        c = rng.uniform(0, 2000, 6) + 1j * rng.uniform(0, 2000, 6)
        z = c[rng.integers(0, 6, n)] + rng.normal(0, 5, n) + 1j * rng.normal(0, 5, n)
    elif kind == "line":
        z = np.arange(n) * 2.5 + 0j
    else:
        g = np.arange(25) * 3.0
        z = (g[:, None] + 1j * g[None, :]).ravel()
    for rc in (3.0, 10.0, 40.0):
        exact, b = _exact(z, rc, p), beyond(z, rc, [p])[p]
        assert exact <= b * (1 + 1e-12), (kind, rc, exact, b)
        if exact > 0:  # and not loose (measured: 1.25x uniform, 2.7x lattice or line at p = 12)
            assert b <= 3 * exact, (kind, rc, exact, b)


def test_against_mpmath_on_a_small_crowd():
    z = np.array([0, 7.5, 3 + 11j, -9 - 2j, 20 + 20j, 0.5 + 30j])
    rc = 8.0
    best = mp.mpf(0)
    with mp.workdps(40):
        for v in z:
            s = mp.fsum(mp.mpf(abs(complex(w - v))) ** -4 for w in z if abs(complex(w - v)) > rc)
            best = max(best, s)
    assert float(best) <= beyond(z, rc, [4])[4]


@settings(max_examples=60, deadline=None)
@given(
    st.lists(st.tuples(st.floats(-1e3, 1e3), st.floats(-1e3, 1e3)), min_size=2, max_size=40),
    st.floats(0.5, 200.0),
)
def test_bounds_any_arrangement(points, rc):
    z = np.array([complex(x, y) for x, y in points])
    assert _exact(z, rc, 4) <= beyond(z, rc, [4])[4] * (1 + 1e-12)


def test_points_exactly_at_rc_and_coincident_points():
    # a centre at exactly rc is not beyond it; coinciding centres are at distance 0
    z = np.array([0, 5.0, 5.0, 10.0 + 0j])
    assert beyond(z, 5.0, [4])[4] >= 10.0**-4


@pytest.mark.parametrize(
    "rc, powers, message",
    [(0.0, [4], "rc"), (float("nan"), [4], "rc"), (1.0, [2], "powers"), (1.0, [4.5], "powers")],
)
def test_bad_input(rc, powers, message):
    with pytest.raises(ValueError, match=message):
        beyond(np.array([0, 1 + 0j]), rc, powers)
