"""The method of reflections: the far field, the reflected field, the neighbour's curvature."""

import mpmath
import numpy as np
import pytest
import sympy as sp

from capsym.engine import is_zero
from capsym.sections import reflections as M
from capsym.sections._laplace import exterior_dirichlet, fourier_modes

phi = sp.Symbol("phi", real=True)
r, a = sp.symbols("r a", positive=True)
c = sp.Symbol("c", real=True)


def test_fourier_modes_of_a_trigonometric_polynomial():
    modes = fourier_modes(3 + sp.cos(phi) ** 2 - 2 * sp.sin(2 * phi + c), phi)
    assert set(modes) == {0, 2}
    assert modes[0] == (sp.Rational(7, 2), 0)
    assert is_zero(modes[2][0] - (sp.Rational(1, 2) - 2 * sp.sin(c))) and is_zero(modes[2][1] + 2 * sp.cos(c))
    with pytest.raises(ValueError, match="trigonometric polynomial"):
        fourier_modes(sp.exp(sp.cos(phi)) * phi, phi)


def test_exterior_dirichlet_solution_and_offset():
    host = r**2 * sp.cos(2 * phi)
    s = exterior_dirichlet(1 + sp.sin(3 * phi), host, r=r, phi=phi, a=a)
    assert s.offset == 1
    assert is_zero(s.eta - ((a / r) ** 3 * sp.sin(3 * phi) - a**2 * (a / r) ** 2 * sp.cos(2 * phi)))


def test_far_field_expansion_converges_at_third_order(session):
    """The three printed orders against the exact field: the error falls as (r1/r12)^3."""
    field = sp.lambdify(
        (M.r1, M.phi1, M.r12, M.alpha2, M.h2, M.A), session.derive("reflections.far_field").rhs, "mpmath"
    )
    alpha2, hq, radius, angle = mpmath.mpf("0.4"), mpmath.mpf("0.03"), mpmath.mpf(1), mpmath.mpf("0.7")
    errors = []
    distances = [mpmath.mpf(d) for d in (20, 40, 80, 160)]
    with mpmath.workdps(40):
        for r12 in distances:
            z1 = radius * mpmath.expjpi(angle / mpmath.pi)
            exact = mpmath.re(hq * mpmath.expj(2 * alpha2) / (z1 - r12) ** 2)  # particle 2 at +r12
            errors.append(abs(field(radius, angle, r12, alpha2, hq, 1) - exact))
    slopes = np.diff(np.log([float(e) for e in errors])) / np.diff(np.log([float(d) for d in distances]))
    np.testing.assert_allclose(slopes, -5.0, atol=0.05)  # error ~ r1^3 / r12^5


def test_reflected_field_and_neighbour_curvature(session):
    eta = session.derive("reflections.reflected_field").rhs
    expected = M.h1 * (M.A / M.r1) ** 2 * sp.cos(2 * (M.phi1 - M.alpha1)) - 3 * M.h2 * M.A**6 / (
        M.r12**4 * M.r1**2
    ) * sp.cos(2 * (M.phi1 + M.alpha2))
    assert is_zero(eta - expected)
    dc0 = session.derive("reflections.neighbour_curvature").rhs
    assert is_zero(dc0 - 12 * sp.Abs(M.h2) * M.A**2 / M.r12**4)


def test_far_field_errata(session):
    r = session.derive("reflections.far_field")
    assert r.verdict.value == "typo"
    constant = r.printed.subs(M.r1, 0) - r.rhs.subs(M.r1, 0)
    assert is_zero(constant - M.h2 * M.A**2 / M.r12**2 * (1 - sp.cos(2 * M.alpha2)))
