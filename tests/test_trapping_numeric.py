"""capsym.trapping against high-precision evaluations of the symbolic results."""

import math
import subprocess
import sys

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st

from capsym import trapping as T
from capsym.sections import planar as P

RNG = np.random.default_rng(0)
EDGES = [0.0, 1e-8, 1e-4, math.pi / 2, math.pi - 1e-6, math.pi]


def reference(session, key, values, fix=None):
    """The derived result evaluated by SymPy at 50 digits (float inputs taken exactly)."""
    expr = session.derive(key).rhs.subs(fix or {})
    exact = {s: sp.Float(v, 60) if isinstance(v, float) else v for s, v in values.items()}
    return complex(sp.N(expr.subs(exact), 50)).real


def close(value, ref, rtol=4e-15, atol=0.0):
    return abs(value - ref) <= rtol * abs(ref) + atol


@pytest.mark.parametrize(
    "phase,key", [("liquid", "planar.trapping_from_liquid"), ("vapour", "planar.trapping_from_vapour")]
)
def test_trapping_energy_against_the_result(session, phase, key):
    thetas = np.concatenate([RNG.uniform(0, math.pi, 8), EDGES])
    a, g = RNG.uniform(0.1, 10, thetas.size), RNG.uniform(0.01, 0.1, thetas.size)
    got = T.trapping_energy(a, thetas, g, phase=phase)
    for i, t in enumerate(thetas):
        ref = reference(session, key, {P.A: a[i], P.theta0: t, P.GAMMA: g[i]})
        assert close(got[i], ref, atol=1e-300), (t, got[i], ref)


def test_preferred_phase_is_the_papers_absolute_value_form(session):
    thetas = np.concatenate([RNG.uniform(0, math.pi, 8), EDGES])
    got = T.trapping_energy(1.0, thetas, 1.0)
    for t, value in zip(thetas, got, strict=True):
        ref = reference(session, "planar.trapping_energy", {P.A: 1.0, P.theta0: t, P.GAMMA: 1.0})
        # the printed form cancels as theta -> 0, pi; so compare in absolute terms there
        assert close(value, ref, rtol=1e-14, atol=1e-15), t


def test_extreme_angles_keep_relative_accuracy():
    """(1 - cos t)^2 in float64 would be 0 or wrong here; the half-angle form is not."""
    for t in (1e-8, 1e-5, 1e-3):
        with mpmath.workdps(50):
            ref = -mpmath.pi * (1 - mpmath.cos(mpmath.mpf(t))) ** 2
        assert close(float(T.trapping_energy(1.0, t, 1.0)), float(ref), rtol=1e-14)
        mirror = math.pi - t
        with mpmath.workdps(50):
            ref = -mpmath.pi * (1 + mpmath.cos(mpmath.mpf(mirror))) ** 2
        assert close(
            float(T.trapping_energy(1.0, mirror, 1.0)), float(ref), rtol=1e-9
        )  # input rounding of pi - t


def test_pinned_energy_against_the_result(session):
    for _ in range(6):
        a, t, t0, g, h = (
            RNG.uniform(0.5, 2),
            RNG.uniform(0, math.pi),
            RNG.uniform(0, math.pi),
            RNG.uniform(0.1, 1),
            RNG.uniform(-0.05, 0.05),
        )
        values = {P.A: a, P.theta_t: t, P.theta0: t0, P.GAMMA: g, P.h_qp: h}
        got = T.pinned_trapping_energy(a, t, g, h, theta0=t0, phase="liquid")
        assert close(got, reference(session, "planar.pinned_trapping_energy", values), rtol=1e-13, atol=1e-15)
        got = T.pinned_trapping_energy(a, t, g, h, theta0=t0, phase="vapour")
        assert close(
            got, reference(session, "planar.pinned_trapping_from_vapour", values), rtol=1e-13, atol=1e-15
        )


def test_pinned_circle_is_the_printed_p1(session):
    r = session.derive("planar.pinned_trapping_energy")
    for t in np.concatenate([RNG.uniform(0, math.pi / 2, 4), [0.0, math.pi / 2]]):
        values = {P.A: 1.3, P.theta_t: float(t), P.GAMMA: 0.7, P.h_qp: 0.02}
        printed = complex(sp.N(r.printed.subs(values), 30)).real
        assert close(
            T.pinned_trapping_energy(1.3, t, 0.7, 0.02, contact_line="circle"),
            printed,
            rtol=1e-13,
            atol=1e-15,
        )


def test_distortion_energy_against_the_result(session):
    for m in (1, 2, 3, 7):
        h, g = RNG.uniform(-1, 1), RNG.uniform(0.1, 2)
        ref = reference(session, "planar.mode_energy", {P.A_n: h, P.B_n: 0, P.GAMMA: g, P.n: m})
        assert close(T.distortion_energy(h, g, m), ref)


def test_force_and_torque_against_the_results(session):
    g, b0, b1, d1, a = 0.3, 0.01, 0.02, -0.03, 1.7
    ref = session.derive("planar.monopole_force").rhs.subs({P.GAMMA: g, P.b0: b0})
    np.testing.assert_allclose(T.capillary_force(g, b0), np.array(ref, dtype=float).ravel(), rtol=1e-15)
    ref = session.derive("planar.dipole_torque").rhs.subs({P.A: a, P.GAMMA: g, P.b1: b1, P.d1: d1})
    np.testing.assert_allclose(
        T.capillary_torque(a, g, b1, d1), np.array(ref, dtype=float).ravel(), rtol=1e-15
    )
    assert T.capillary_force([1.0, 2.0], [[0.1], [0.2]]).shape == (2, 2, 3)


def test_mpmath_back_end_agrees_with_float64_and_exceeds_it():
    thetas = RNG.uniform(0, math.pi, 5)
    fast = T.trapping_energy(2.0, thetas, 0.5)
    slow = T.trapping_energy(2.0, thetas, 0.5, dps=40)
    assert slow.dtype == object and isinstance(slow[0], mpmath.mpf)
    np.testing.assert_allclose(fast, slow.astype(float), rtol=1e-14)
    with mpmath.workdps(40):
        exact = T.trapping_energy("1", mpmath.pi / 3, "1", dps=40)
        assert abs(exact - (-mpmath.pi / 4)) < mpmath.mpf(10) ** -38
    np.testing.assert_allclose(
        T.distortion_energy([0.1, 0.2], 1.0, dps=30).astype(float), T.distortion_energy([0.1, 0.2], 1.0)
    )


def test_vectorised_shapes_and_scalars():
    assert np.ndim(T.trapping_energy(1.0, 1.0, 1.0)) == 0
    assert T.trapping_energy(np.ones((3, 1)), np.linspace(0, 3, 4), 1.0).shape == (3, 4)
    assert T.pinned_trapping_energy(1.0, [0.5, 2.5], 1.0, 0.01).shape == (2,)


@pytest.mark.parametrize(
    "call,name",
    [
        (lambda: T.trapping_energy(0.0, 1.0, 1.0), "a"),
        (lambda: T.trapping_energy(1.0, -0.1, 1.0), "theta"),
        (lambda: T.trapping_energy(1.0, math.pi + 1e-9, 1.0), "theta"),
        (lambda: T.trapping_energy(1.0, 1.0, -1.0), "gamma"),
        (lambda: T.trapping_energy(1.0, [1.0, np.nan], 1.0), "theta"),
        (lambda: T.trapping_energy(np.inf, 1.0, 1.0), "a"),
        (lambda: T.trapping_energy(1.0, 1.0, 1.0, phase="oil"), "phase"),
        (lambda: T.distortion_energy(1.0, 1.0, m=0), "m"),
        (lambda: T.distortion_energy(1.0, 1.0, m=2.5), "m"),
        (lambda: T.distortion_energy(np.nan, 1.0), "h"),
        (lambda: T.pinned_trapping_energy(1.0, 1.0, 1.0, 0.1, theta0=4.0), "theta0"),
        (lambda: T.pinned_trapping_energy(1.0, 1.0, 1.0, 0.1, contact_line="square"), "contact_line"),
        (lambda: T.capillary_torque(-1.0, 1.0, 0.1), "a"),
        (lambda: T.trapping_energy(1.0, 1.0, 1.0, dps=0), "dps"),
        (lambda: T.trapping_energy(1.0, "nan", 1.0, dps=30), "theta"),
    ],
)
def test_bad_inputs_raise_naming_the_argument(call, name):
    with pytest.raises(ValueError, match=rf"^{name} "):
        call()


def test_non_numbers_raise_type_error():
    with pytest.raises(TypeError, match=r"^a "):
        T.trapping_energy("one", 1.0, 1.0)


@given(st.floats(0, math.pi), st.floats(1e-3, 1e3), st.floats(1e-3, 1e3))
def test_trapping_energy_properties(theta, a, gamma):
    e = float(T.trapping_energy(a, theta, gamma))
    assert -math.pi * a**2 * gamma * (1 + 1e-15) <= e <= 0
    assert (
        close(e, float(T.trapping_energy(a, math.pi - theta, gamma)), rtol=1e-6, atol=1e-300)
        or min(theta, math.pi - theta) < 1e-4
    )


def test_numeric_api_does_not_import_sympy():
    code = "import sys, capsym.trapping as t; t.trapping_energy(1.0, 1.0, 1.0); t.trapping_energy(1.0, 1.0, 1.0, dps=20); print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"
