"""The independent confirmation of an exact integral by quadrature."""

import pytest
import sympy as sp

from capsym.engine import Check
from capsym.engine.checks import CheckFailed, run_check
from capsym.engine.quadrature import QuadratureFailed, confirm

x, y = sp.symbols("x y", real=True)
a, b = sp.symbols("a b", positive=True)
n = sp.Symbol("n", integer=True, positive=True)


def test_an_exact_integral_carries_its_quadrature_evidence():
    outcome = run_check(Check.INTEGRAL, sp.Integral(sp.exp(-a * x), (x, 0, sp.oo)), 1 / a)
    assert outcome.check is Check.INTEGRAL
    assert outcome.detail.startswith("confirmed by quadrature at 40 digits at 2 points")
    assert "a =" in outcome.detail


def test_a_multiple_integral_is_confirmed_by_nested_quadrature():
    disk = sp.Integral(x * y**2, (x, 0, a), (y, 0, b))
    assert "relative difference" in confirm(disk, a**2 * b**3 / 6)
    with pytest.raises(QuadratureFailed, match="differ"):
        confirm(disk, a**2 * b**3 / 6 * (1 + sp.Rational(1, 10**20)))


def test_a_value_of_zero_is_judged_against_the_integrand():
    # orthogonality: the value is exactly 0, so only an absolute tolerance can pass it
    confirm(sp.Integral(sp.cos(n * x) * sp.cos((n + 1) * x), (x, 0, 2 * sp.pi)), 0)
    with pytest.raises(QuadratureFailed):
        confirm(sp.Integral(sp.cos(n * x) ** 2, (x, 0, 2 * sp.pi)), 0)


def test_conditions_keep_the_sample_points_off_a_pole():
    c = sp.Symbol("c", positive=True)
    integral = sp.Integral(1 / (x - c), (x, a, b))
    value = sp.log(b - c) - sp.log(a - c)
    with pytest.raises(QuadratureFailed):
        confirm(integral, value)  # a point with c between a and b: a pole inside the range
    assert "confirmed" in confirm(integral, value, where=(a > c, b > c))


def test_a_failed_confirmation_fails_the_step(monkeypatch):
    from capsym.engine import checks

    def refuse(*_, **__):
        raise QuadratureFailed("the sides differ")

    monkeypatch.setattr(checks, "confirm", refuse)
    with pytest.raises(CheckFailed, match="not confirmed"):
        run_check(Check.INTEGRAL, sp.Integral(x, (x, 0, 1)), sp.Rational(1, 2))
