"""Random valid inputs: every public function agrees with its mpmath path within its
documented error (the README's accuracy table), and the error estimates of the solvers
bound their true errors."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from capsym import bipolar, pair


def _cases():
    """tests/accuracy_cases.py, shared with the README's table (the tests are no package)."""
    if "accuracy_cases" not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            "accuracy_cases", Path(__file__).with_name("accuracy_cases.py")
        )
        module = importlib.util.module_from_spec(spec)
        sys.modules["accuracy_cases"] = module
        spec.loader.exec_module(module)
    return sys.modules["accuracy_cases"]


CASES, error = _cases().CASES, _cases().error

SLOW = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])


@settings(max_examples=600, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(CASES)), st.data())
def test_every_function_agrees_with_mpmath_within_its_documented_error(name, data):
    kw = CASES[name][1](data.draw)
    value = CASES[name][0](**kw)
    assert np.all(np.isfinite(value))
    assert error(name, kw) <= CASES[name][3], (name, kw)


GAP = st.floats(-3.0, 3.0).map(lambda e: 10.0**e)
AMPLITUDE = st.floats(-1.0, 1.0, allow_subnormal=False).filter(lambda h: abs(h) > 1e-3)
ORIENTATION = st.floats(-4.0, 4.0, allow_subnormal=False)


@SLOW
@given(GAP, AMPLITUDE, AMPLITUDE, ORIENTATION, ORIENTATION, st.sampled_from(["free", "paper"]))
def test_pair_energy_estimate_bounds_its_error(gap, h1, h2, alpha1, alpha2, method):
    r12 = 2.0 + 2.0 * gap
    e, err = pair.energy(r12, a=1.0, h1=h1, h2=h2, alpha1=alpha1, alpha2=alpha2, method=method, error=True)
    exact = bipolar.interaction_mp(r12, 1.0, h1, h2, alpha1, alpha2, free=method == "free", dps=34)
    assert abs(e - float(exact)) <= err, (r12, e, float(exact), err)
    if method == "free":  # a useful estimate (the default tol is 1e-10); the printed problem's
        # rounding bound is relative to the particles' own energies, which can dwarf it far away
        assert err <= 1e-9 * abs(float(exact)) + 1e-300


@SLOW
@given(GAP, AMPLITUDE, AMPLITUDE, ORIENTATION, ORIENTATION, st.sampled_from([4, 8, 12, 20, 26]))
def test_reflections_estimate_bounds_its_error_up_to_contact(gap, h1, h2, alpha1, alpha2, order):
    r12 = 2.0 + 2.0 * gap
    kw = {"a": 1.0, "h1": h1, "h2": h2, "alpha1": alpha1, "alpha2": alpha2}
    e, err = pair.energy(r12, **kw, method="reflections", order=order, error=True)
    exact = float(bipolar.interaction_mp(r12, 1.0, h1, h2, alpha1, alpha2, free=True, dps=34))
    assert abs(e - exact) <= err


def _exact_force(r12, h1, h2, alpha1, alpha2):
    """-dE/dr12 by a central difference at 50 digits (step 1e-12: truncation ~1e-24)."""
    with mpmath.workdps(50):
        step = mpmath.mpf("1e-12")
        r = mpmath.mpf(r12)
        up, down = (
            bipolar.interaction_mp(x, 1.0, h1, h2, alpha1, alpha2, free=True, dps=50)
            for x in (r + step, r - step)
        )
        return -(up - down) / (2 * step)


@settings(max_examples=16, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.floats(-2.0, 2.0).map(lambda e: 10.0**e), AMPLITUDE, AMPLITUDE, ORIENTATION, ORIENTATION)
def test_pair_force_estimate_bounds_its_error(gap, h1, h2, alpha1, alpha2):
    r12 = 2.0 + 2.0 * gap
    f, err = pair.force(r12, a=1.0, h1=h1, h2=h2, alpha1=alpha1, alpha2=alpha2)
    exact = float(_exact_force(r12, h1, h2, alpha1, alpha2))
    assert abs(f - exact) <= err, (r12, f, exact, err)


@pytest.mark.parametrize("r12", [7.0, 7.5, 8.0, 20.0])
def test_the_far_field_force_estimate_counts_its_truncation(r12):
    """Where the far-field series serves, the force's estimate includes the derivative of
    the neglected terms (it was the rounding alone, exceeded 12 times at r12 = 7)."""
    f, err = pair.force(r12, a=1.0, h1=1.0, h2=0.7, alpha1=0.3, alpha2=0.2)
    assert pair.solve(r12, a=1.0, h1=1.0, h2=0.7, alpha1=0.3, alpha2=0.2).modes == 0
    assert abs(f - float(_exact_force(r12, 1.0, 0.7, 0.3, 0.2))) <= err


def test_the_switch_to_the_far_field_series_leaves_no_step():
    """Across the switch the energy and force follow the mpmath reference to 1e-14."""
    kw = {"a": 1.0, "h1": 1.0, "h2": 0.7, "alpha1": 0.3, "alpha2": 0.2}
    r12 = np.linspace(6.0, 8.5, 26)
    modes = pair.solve(r12, **kw).modes
    assert modes[0] > 0 and modes[-1] == 0  # the switch lies inside the sweep
    e = pair.energy(r12, **kw)
    exact = np.array(
        [float(bipolar.interaction_mp(r, 1.0, 1.0, 0.7, 0.3, 0.2, free=True, dps=34)) for r in r12]
    )
    assert np.max(np.abs(e / exact - 1)) < 1e-14
    # the scalar path and the array path switch at the same place
    assert [pair.energy(float(r), **kw) for r in r12] == pytest.approx(e, rel=1e-15, abs=0)


def test_pair_near_contact_is_bounded_or_refused():
    kw = {"a": 1.0, "h1": 1.0, "h2": 0.7}
    e, err = pair.energy(2.0 + pair.MIN_GAP, **kw, error=True)
    assert np.isfinite(e) and err < 1e-10 * abs(e)
    assert pair.solve(2.0 + pair.MIN_GAP, **kw).modes <= 20_000
    with pytest.raises(ValueError, match="MIN_GAP"):
        pair.energy(2.0 + 1e-12, **kw)
    with pytest.raises(ValueError, match="MIN_GAP"):
        pair.force(np.array([3.0, 2.0 + 1e-9]), **kw)
    # the reflections are cheap at any gap; only their measured error needs the exact solution
    assert np.isfinite(pair.energy(2.0 + 1e-12, **kw, method="reflections"))
    with pytest.raises(ValueError, match="MIN_GAP"):
        pair.energy(2.0 + 1e-12, **kw, method="reflections", error=True)


@pytest.mark.parametrize("r12", [1e38, 1e100, 1e300])
def test_pair_far_away_underflows_to_zero_without_error(r12):
    e, err = pair.energy(r12, a=1.0, h1=1.0, h2=1.0, error=True)
    assert np.isfinite(e) and abs(e) <= 12 * math.pi * (1.0 / r12) ** 4 * 1.01 and err >= 0
    with pytest.raises(ValueError, match="method='paper'"):
        pair.energy(1e300, a=1.0, h1=1.0, h2=1.0, method="paper")
    assert np.isfinite(pair.energy(min(r12, 1e100), a=1.0, h1=1.0, h2=1.0, method="paper"))


def test_orientations_beyond_float_resolution_are_refused():
    with pytest.raises(ValueError, match=r"^alpha1 must be"):
        pair.energy(3.0, a=1.0, h1=1.0, h2=1.0, alpha1=1e308)
    assert np.isfinite(pair.energy(3.0, a=1.0, h1=1.0, h2=1.0, alpha1=1e15))
