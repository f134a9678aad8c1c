"""Every public numeric function: bad input is a named TypeError or ValueError, never a nan.

The same table of functions drives three checks: each numeric argument replaced by a
value of the wrong type or out of range raises the documented error naming it; shapes
that do not broadcast are named; and random magnitudes from 1e-300 to 1e300 give either
a finite result or a ResultOverflow, never nan, inf or another exception.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from capsym import asymptotics, curvature, electrostatics, greens, micropost, migration, pair, trapping
from capsym._numeric import ResultOverflow

POST = {"Rm": 1e-4, "psi": 0.3, "Hm": 0.0, "Rring": 1e-2}
MIGRATION = {"a": 5e-6, "h": 25e-9, "Rm": 1e-4, "psi": 0.28, "gamma": 0.05, "mu": 3e-3, "Cd": 10.0}
PAIR_LAW = {"a": 1.0, "h1": 0.1, "h2": 0.1, "gamma": 1.0, "mu": 1.0, "Cd": 10.0}
NEAR_POST = {"a": 0.2, "h_qp": 0.004, "L0": 3.0, "Rm": 1.0, "psi": 0.26}

#: name -> (function, valid keyword arguments); every argument listed is numeric
CASES = {
    "trapping.trapping_energy": (trapping.trapping_energy, {"a": 1.0, "theta": 1.0, "gamma": 1.0}),
    "trapping.distortion_energy": (trapping.distortion_energy, {"h": 0.1, "gamma": 1.0, "m": 2}),
    "trapping.pinned_trapping_energy": (
        trapping.pinned_trapping_energy,
        {"a": 1.0, "theta": 1.0, "gamma": 1.0, "h": 0.01, "theta0": 1.2},
    ),
    "trapping.capillary_force": (trapping.capillary_force, {"gamma": 1.0, "b0": 0.1}),
    "trapping.capillary_torque": (trapping.capillary_torque, {"a": 1.0, "gamma": 1.0, "b1": 0.1, "d1": 0.1}),
    "curvature.curvature_energy": (
        curvature.curvature_energy,
        {"dc0": 0.01, "a": 1.0, "h": 0.02, "alpha": 0.1, "gamma": 1.0, "H0": 0.01, "displaced": 0.1},
    ),
    "curvature.curvature_torque": (
        curvature.curvature_torque,
        {"dc0": 0.01, "a": 1.0, "h": 0.02, "alpha": 0.1, "gamma": 1.0},
    ),
    "curvature.curvature_force": (
        curvature.curvature_force,
        {"dc0": 0.01, "gradient": 1e-3, "a": 1.0, "h": 0.02, "alpha": 0.1, "gamma": 1.0},
    ),
    "pair.reflections_energy": (
        pair.reflections_energy,
        {"r12": 5.0, "a": 1.0, "h1": 0.1, "h2": 0.2, "alpha1": 0.1, "alpha2": 0.2, "gamma": 1.0},
    ),
    "pair.energy": (
        pair.energy,
        {"r12": 3.0, "a": 1.0, "h1": 0.1, "h2": 0.2, "alpha1": 0.1, "alpha2": 0.2, "gamma": 1.0},
    ),
    "pair.force": (
        pair.force,
        {"r12": 3.0, "a": 1.0, "h1": 0.1, "h2": 0.2, "alpha1": 0.1, "alpha2": 0.2, "gamma": 1.0},
    ),
    "pair.torque": (
        pair.torque,
        {"r12": 3.0, "a": 1.0, "h1": 0.1, "h2": 0.2, "alpha1": 0.1, "alpha2": 0.2, "gamma": 1.0},
    ),
    "pair.solve": (
        pair.solve,
        {"r12": 3.0, "a": 1.0, "h1": 0.1, "h2": 0.2, "alpha1": 0.1, "alpha2": 0.2, "gamma": 1.0},
    ),
    "micropost.host_height (log)": (partial(micropost.host_height, lc=math.inf), {"L": 3e-4, **POST}),
    "micropost.deviatoric_curvature (log)": (
        partial(micropost.deviatoric_curvature, lc=math.inf),
        {"L": 3e-4, **POST},
    ),
    "micropost.curvature_gradient (exact)": (micropost.curvature_gradient, {"L": 3e-4, **POST, "lc": 2e-3}),
    "micropost.host_slope (exact)": (micropost.host_slope, {"L": 3e-4, **POST, "lc": 2e-3}),
    "micropost.mean_curvature (exact)": (micropost.mean_curvature, {"L": 3e-4, **POST, "lc": 2e-3}),
    "electrostatics.energy": (
        partial(electrostatics.energy, "charged"),
        {"a": 1.0, "psi0": 0.5, "qp": 1.0, "eps0": 1.0, "R": 2.0},
    ),
    "electrostatics.energy_terms": (
        partial(electrostatics.energy_terms, "charged"),
        {"a": 1.0, "psi0": 0.5, "qp": 1.0, "eps0": 1.0, "R": 2.0},
    ),
    "migration.capillary_force": (
        migration.capillary_force,
        {"L": 3e-4, "a": 5e-6, "h": 25e-9, "Rm": 1e-4, "psi": 0.3, "gamma": 0.05},
    ),
    "migration.power_law_constant": (migration.power_law_constant, dict(MIGRATION)),
    "migration.power_law": (migration.power_law, {"t": 0.0, "tf": 1.0, "Lf": 2.0, "B": 3.0}),
    "migration.stall_radius": (migration.stall_radius, {"a": 5e-6, "h": 25e-9, "Rm": 1e-4, "psi": 0.28}),
    "migration.time_to_reach": (migration.time_to_reach, {"L": 3e-4, "L0": 6e-4, **MIGRATION}),
    "migration.pair_separation": (migration.pair_separation, {"t": 0.0, "tc": 10.0, **PAIR_LAW}),
    "migration.pair_contact_time": (migration.pair_contact_time, {"r12": 5.0, **PAIR_LAW}),
    "asymptotics.host_height": (asymptotics.host_height, {"X": 3.0, "Y": 0.5, "Rm": 1.0, "psi": 0.26}),
    "asymptotics.composite_height": (asymptotics.composite_height, {"X": 3.3, "Y": 0.1, **NEAR_POST}),
    "asymptotics.inner_height": (asymptotics.inner_height, {"X": 3.3, "Y": 0.1, **NEAR_POST}),
    "asymptotics.image_height": (asymptotics.image_height, {"X": 3.3, "Y": 0.1, **NEAR_POST}),
    "greens.annulus_green": (
        greens.annulus_green,
        {"L": 2.0, "theta": 0.0, "Lp": 3.0, "thetap": 1.0, "Rm": 1.0, "Rring": 5.0},
    ),
}

#: arguments that may be infinite (the logarithmic host, an unbounded region)
MAY_BE_INFINITE = {"Rring", "lc", "R"}
#: arguments whose documented default is None
NONE_IS_DEFAULT = {"theta0"}
#: arguments of the trajectory, checked by name like the others (the integration never starts)
TRAJECTORY = {"L0": 6e-4, **MIGRATION}

WRONG_TYPES = [None, "1.0", b"1", True, np.bool_(False), 1 + 0j, np.array([1 + 1j]), [1.0, None], object()]


def _arguments():
    for name, (function, valid) in CASES.items():
        for argument in valid:
            yield pytest.param(function, valid, argument, id=f"{name}:{argument}")


@pytest.mark.parametrize(("function", "valid", "argument"), list(_arguments()))
def test_wrong_types_and_values_name_the_argument(function, valid, argument):
    result = function(**valid)  # the valid call works and is finite
    assert np.all(np.isfinite(result[0] if isinstance(result, tuple) else getattr(result, "energy", result)))
    for bad in WRONG_TYPES:
        if bad is None and argument in NONE_IS_DEFAULT:
            continue
        with pytest.raises(TypeError, match=rf"^{argument} must be a real number"):
            function(**{**valid, argument: bad})
    bad_values = [math.nan, np.array([1.0, math.nan])]
    if argument not in MAY_BE_INFINITE:
        bad_values += [math.inf, -math.inf]
    for bad in bad_values:
        with pytest.raises(ValueError, match=rf"\b{argument}\b"):
            function(**{**valid, argument: bad})


@pytest.mark.parametrize("argument", list(TRAJECTORY))
def test_trajectory_names_its_arguments(argument):
    times = np.linspace(0.0, 1.0, 3)
    for bad in (None, "1", True, 1j):
        with pytest.raises(TypeError, match=rf"^{argument} must be a real number"):
            migration.trajectory(times, **{**TRAJECTORY, argument: bad})
    with pytest.raises(ValueError, match=rf"^{argument} must be"):
        migration.trajectory(times, **{**TRAJECTORY, argument: math.nan})


@pytest.mark.parametrize("name", sorted(CASES))
def test_shapes_that_do_not_broadcast_are_named(name):
    function, valid = CASES[name]
    keys = list(valid)
    first, second = keys[0], keys[1]
    values = {**valid, first: np.full(3, valid[first]), second: np.full(4, valid[second])}
    with pytest.raises(ValueError, match=rf"do not broadcast.*{first} \(3,\).*{second} \(4,\)"):
        function(**values)


def _magnitudes(valid, draw):
    """Each real argument scaled by a random power of ten (angles kept in range)."""
    angles = {"theta", "theta0", "psi", "alpha", "alpha1", "alpha2", "thetap", "m"}
    out = {}
    for key, value in valid.items():
        if key in angles or (key in MAY_BE_INFINITE and value == math.inf):
            out[key] = value
            continue
        exponent = draw(st.integers(-300, 300))
        out[key] = value * 10.0**exponent if value else draw(st.sampled_from([0.0, 10.0**exponent]))
    return out


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from(sorted(CASES)), st.data())
def test_extreme_magnitudes_give_a_finite_result_or_a_named_error(name, data):
    function, valid = CASES[name]
    values = _magnitudes(valid, data.draw)
    try:
        with np.errstate(over="raise", invalid="raise"):  # a nan or inf made unguarded raises here
            result = function(**values)
    except ResultOverflow as err:
        assert "not representable in float64" in str(err)
        return
    except ValueError as err:  # the inputs out of the function's domain (r12 < 2a, L < Rm, ...)
        assert "must" in str(err) or "need" in str(err), str(err)
        return
    except FloatingPointError:
        # an overflow inside NumPy: the function must then report it by name, with errstate off
        try:
            result = function(**values)
        except (ResultOverflow, ValueError):
            return
    parts = result if isinstance(result, tuple) else (getattr(result, "energy", result),)
    for part in parts:
        assert np.all(np.isfinite(np.asarray(part, dtype=float))), (name, values, part)


def test_none_is_not_reported_as_nan():
    with pytest.raises(TypeError, match="got None"):
        trapping.trapping_energy(None, 1.0, 1.0)


def test_complex_arrays_are_not_truncated():
    with pytest.raises(TypeError, match="complex"):
        curvature.curvature_energy(np.array([0.01 + 1e-3j]), a=1.0, h=0.02)


def test_huge_python_integers_are_named():
    with pytest.raises(ValueError, match=r"^a must be"):
        trapping.trapping_energy(10**400, 1.0, 1.0)


def test_mpmath_takes_exact_decimal_strings_but_float64_does_not():
    assert abs(float(trapping.distortion_energy("0.1", "1", dps=30)) - math.pi * 0.01) < 1e-15
    with pytest.raises(TypeError, match=r"^h must be a real number"):
        trapping.distortion_energy("0.1", 1.0)
    with pytest.raises(TypeError, match=r"^h must be a real number"):
        trapping.distortion_energy("zero", 1.0, dps=30)


def test_overflow_names_the_quantity_and_the_point():
    with pytest.raises(ResultOverflow, match=r"planar\.trapping_from_liquid .* a=1e\+200"):
        trapping.trapping_energy(1e200, 1.0, 1.0)
    with pytest.raises(ResultOverflow, match=r"pair"):
        pair.energy(3.0, a=1.0, h1=1e155, h2=0.7)
    with pytest.raises(ResultOverflow, match=r"pair\.energy"):
        pair.energy(np.array([3.0, 30.0]), a=1.0, h1=1e155, h2=0.7)
    assert isinstance(ResultOverflow("x"), ValueError) and isinstance(ResultOverflow("x"), OverflowError)
