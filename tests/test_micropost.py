"""The micropost host: the derivations, and the numeric host against mpmath."""

import mpmath
import numpy as np
import pytest
import sympy as sp

from capsym import micropost
from capsym.engine import Verdict
from capsym.sections import micropost as M

KEYS = [
    "micropost.bessel_host",
    "micropost.pinning",
    "micropost.log_host",
    "micropost.bessel_curvature",
    "micropost.log_curvature",
    "micropost.log_gradient",
]


@pytest.fixture(scope="module")
def reference(session):
    """The derived exact host and its deviatoric curvature, lambdified for mpmath."""
    A, B, offset = session.derive("micropost.pinning").rhs
    height = session.derive("micropost.bessel_host").rhs.subs({M.A_I: A, M.B_K: B, M.dp: offset * M.drho_g})
    curvature = session.derive("micropost.bessel_curvature").rhs.subs({M.A_I: A, M.B_K: B})
    args = (M.L, M.Rm, M.psi, M.Hm, M.Rring, M.lc)
    fh = sp.lambdify(args, height.subs(M.drho_g, 1), "mpmath", dummify=True)
    fc = sp.lambdify(args, curvature, "mpmath", dummify=True)

    def at(f, *values):
        with mpmath.workdps(60):
            return f(*map(mpmath.mpf, values))

    return lambda *v: at(fh, *v), lambda *v: at(fc, *v)


pytestmark = pytest.mark.slow  # derives the section (about a minute without the check cache)


@pytest.mark.parametrize("key", KEYS)
def test_results_derive(session, key):
    r = session.derive(key)  # every step checks (or is computed by SymPy); none rests on numbers alone
    assert r.steps and not r.numeric_only


def test_verdicts(session):
    assert session.derive("micropost.bessel_host").verdict is Verdict.AGREES
    assert session.derive("micropost.log_host").verdict is Verdict.AGREES
    assert session.derive("micropost.log_curvature").verdict is Verdict.AGREES
    assert session.derive("micropost.log_gradient").rhs == -4 * M.Rm * sp.tan(M.psi) / M.L**3


def test_log_host_has_zero_mean_curvature(session):
    log = session.derive("micropost.log_host").rhs
    assert sp.simplify(sp.diff(log, M.L, 2) + sp.diff(log, M.L) / M.L) == 0


def test_pinning_conditions_hold_numerically(session, reference):
    height, _ = reference
    Rm, psi, Hm, Rr, lc = 1.0, 0.3, 2.0, 50.0, 7.0
    assert abs(height(Rm, Rm, psi, Hm, Rr, lc) - Hm) < 1e-50
    assert abs(height(Rr, Rm, psi, Hm, Rr, lc)) < 1e-50
    step = mpmath.mpf(10) ** -20
    with mpmath.workdps(60):
        slope = (height(Rm + step, Rm, psi, Hm, Rr, lc) - height(Rm - step, Rm, psi, Hm, Rr, lc)) / (2 * step)
        assert abs(slope + mpmath.tan(mpmath.mpf(psi))) < 1e-30


CASES = [
    # L, Rm, psi, Hm, Rring, lc: ordinary, a ring far in capillary lengths (I0 overflows in
    # float64), lc much larger than the ring, a steep field near the ring, tiny post
    (3.0, 1.0, 0.3, 2.0, 100.0, 10.0),
    (3.0, 1.0, 0.3, 2.0, 5000.0, 1.0),
    (1.5, 1.0, 0.3, 2.0, 1e4, 1e6),
    (40.0, 1.0, 0.27, 0.5, 60.0, 5.0),
    (2e-3, 1e-3, 0.2, 0.1, 10.0, 2.0),
    (50.0, 1.0, -0.2, -0.5, 80.0, 30.0),
]


@pytest.mark.parametrize("case", CASES)
def test_exact_host_against_mpmath(case, reference):
    height, curvature = reference
    L, Rm, psi, Hm, Rr, lc = case
    kw = {"Rm": Rm, "psi": psi, "Hm": Hm, "Rring": Rr, "lc": lc}
    h_ref, c_ref = height(*case), curvature(*case)
    assert abs(micropost.host_height(L, **kw) - float(h_ref)) <= 1e-13 * max(1.0, abs(float(h_ref)))
    assert abs(micropost.deviatoric_curvature(L, **kw) / float(c_ref) - 1) < 1e-12
    assert abs(micropost.deviatoric_curvature(L, **kw, dps=40) - c_ref) < 1e-35 * abs(c_ref)


def test_gradient_and_slope_against_mpmath_derivatives(reference):
    height, curvature = reference
    case = (4.0, 1.0, 0.3, 2.0, 100.0, 10.0)
    kw = dict(zip(("Rm", "psi", "Hm", "Rring", "lc"), case[1:], strict=True))
    step, x = mpmath.mpf(10) ** -20, mpmath.mpf(case[0])
    with mpmath.workdps(60):
        dh = (height(x + step, *case[1:]) - height(x - step, *case[1:])) / (2 * step)
        dc = (curvature(x + step, *case[1:]) - curvature(x - step, *case[1:])) / (2 * step)
    assert abs(micropost.host_slope(case[0], **kw) / float(dh) - 1) < 1e-12
    assert abs(micropost.curvature_gradient(case[0], **kw) / float(dc) - 1) < 1e-12


def test_no_overflow_for_a_ring_thousands_of_capillary_lengths_away():
    L = np.geomspace(1.0, 3000.0, 50)
    kw = {"Rm": 1.0, "psi": 0.3, "Hm": 2.0, "Rring": 3000.0, "lc": 1.0}
    with np.errstate(over="raise", invalid="raise", divide="raise"):
        h = micropost.host_height(L, **kw)
        c = micropost.deviatoric_curvature(L, **kw)
    assert np.all(np.isfinite(h)) and np.all(np.isfinite(c))
    assert abs(h[-1]) < 1e-12


def test_log_limit_is_approached_as_the_capillary_length_grows():
    kw = {"Rm": 1.0, "psi": 0.3, "Hm": 3.0}
    errors = [micropost.log_error(5.0, Rring=4 * lc, lc=lc, **kw)[1] for lc in (1e2, 1e3, 1e4)]
    # O(epsilon^2 ln epsilon): a factor 10 in lc gains about two decades
    assert errors[0] > 50 * errors[1] > 2500 * errors[2]


def test_log_validity_is_where_the_error_crosses_the_tolerance():
    kw = {"Rm": 1.0, "psi": 0.3, "Hm": 3.0, "Rring": 4000.0, "lc": 1000.0}
    edge = micropost.log_validity(0.05, **kw)
    assert micropost.log_error(edge * 0.999, **kw)[1] <= 0.05 < micropost.log_error(edge * 1.01, **kw)[1]


def test_validation_names_the_argument():
    kw = {"Rm": 1.0, "psi": 0.3, "Hm": 2.0, "Rring": 100.0, "lc": 10.0}
    with pytest.raises(ValueError, match="L must be >= Rm"):
        micropost.host_height(0.5, **kw)
    with pytest.raises(ValueError, match="L must be <= Rring"):
        micropost.host_height(200.0, **kw)
    with pytest.raises(ValueError, match="psi"):
        micropost.host_height(2.0, **{**kw, "psi": 2.0})
    with pytest.raises(ValueError, match="lc"):
        micropost.host_height(2.0, **{**kw, "lc": -1.0})
    with pytest.raises(ValueError, match="Rring"):
        micropost.host_height(2.0, **{**kw, "Rring": 0.5})
    with pytest.raises(ValueError, match="L must be"):
        micropost.host_height(np.nan, **kw)
