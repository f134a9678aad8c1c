"""Matched asymptotics: the general Van Dyke procedure, the micropost's results, the energy."""

import math

import numpy as np
import pytest
import sympy as sp

from capsym.engine import is_zero
from capsym.sections import asymptotics as M
from capsym.sections import curved
from capsym.sections._common import PHI

X, Y, lam, rt, eps = M.X, M.Y, M.lam, M.rt, M.slope
k = sp.Symbol("k", positive=True)
x0 = sp.Symbol("x_0", positive=True)


def test_matching_of_a_saddle_host_is_exact_at_second_order():
    """A pure saddle has no terms beyond lambda^2: the procedure must not invent any."""
    host = k * (X**2 - Y**2) / 2
    _, mean, deviatoric = M.local_curvatures(host, X, Y, (x0, 0))
    assert mean == 0 and deviatoric == 2 * k
    c = M.outer_in_inner(host, X, Y, at=(x0, 0), scale=1 / deviatoric, order=3)
    assert len(c) == 5
    assert is_zero(c[2] - rt**2 * sp.cos(2 * PHI) / 4)
    assert c[3] == 0 and c[4] == 0
    solved = M.inner_expansion(c, sp.S.Zero, order=3)
    assert is_zero(solved.orders[1] - (rt**2 - rt**-2) * sp.cos(2 * PHI) / 4)
    assert solved.orders[2] == 0 and solved.orders[3] == 0


def test_matching_of_a_rotated_saddle_gives_its_principal_axes():
    host = k * X * Y
    _, mean, deviatoric = M.local_curvatures(host, X, Y, (x0, 0))
    assert mean == 0 and deviatoric == 2 * k
    c = M.outer_in_inner(host, X, Y, at=(x0, 0), scale=1 / deviatoric, order=1)
    assert is_zero(c[2] - rt**2 * sp.sin(2 * PHI) / 4)  # principal axis at 45 degrees


def test_matching_of_a_neighbour_quadrupole_gives_the_reflections_curvature(session):
    """The far field of a particle at distance d: the same saddle as reflections.far_field."""
    from capsym.sections import reflections as F

    d, hq = sp.symbols("d h", positive=True)
    host = hq * F.A**2 * ((X - d) ** 2 - Y**2) / ((X - d) ** 2 + Y**2) ** 2  # Re[h a^2 / (z - d)^2]
    _, mean, deviatoric = M.local_curvatures(host, X, Y, (0, 0))
    assert is_zero(mean)
    assert is_zero(deviatoric - 12 * hq * F.A**2 / d**4)
    scale = sp.Symbol("R_c", positive=True)
    c = M.outer_in_inner(host, X, Y, at=(0, 0), scale=scale, order=1)
    far = session.derive("reflections.far_field").rhs
    curvature = F._curvature_term(far).subs({F.alpha2: 0, F.h2: hq, F.r12: d})
    expected = curvature.subs({F.r1: lam * scale * rt, F.phi1: PHI}) / scale
    assert is_zero(c[2] * lam**2 - expected)


def test_a_host_with_mean_curvature_shifts_the_particle(session):
    """The constant mode of a curved host is carried by the particle's rise, as curved.vertical_shift."""
    H0 = sp.Symbol("H_0", positive=True)
    host = H0 * (X**2 + Y**2) / 2
    c = M.outer_in_inner(host, X, Y, at=(x0, 0), scale=1 / H0, order=1)
    solved = M.inner_expansion(c, sp.S.Zero, order=1)
    shift = session.derive("curved.vertical_shift").rhs  # H_0 a^2 / 2
    a = sp.Symbol("a", positive=True)
    # in units of a, with lambda = a H_0: the offset of h~_1 is -(shift / a) / lambda
    assert is_zero(-solved.offsets[1] * lam * a - shift.subs({curved.H0: lam / a, curved.A: a}))


def test_general_procedure_rejects_bad_input():
    with pytest.raises(ValueError, match="host must be"):
        M.outer_in_inner(sp.Integer(3), X, Y, at=(x0, 0), scale=1, order=1)
    with pytest.raises(ValueError, match="order"):
        M.outer_in_inner(X**2, X, Y, at=(x0, 0), scale=1, order=-1)
    with pytest.raises(ValueError, match="power series"):
        M.outer_in_inner(sp.sqrt(X - x0), X, Y, at=(x0, 0), scale=1, order=1)
    with pytest.raises(ValueError, match="power series"):
        M.outer_in_inner(sp.log(X - x0), X, Y, at=(x0, 0), scale=1, order=1)
    c = M.outer_in_inner(X**2 - Y**2, X, Y, at=(x0, 0), scale=1, order=1)
    with pytest.raises(ValueError, match="trigonometric polynomial"):
        M.inner_expansion(c, PHI * sp.cos(PHI), order=1)
    with pytest.raises(ValueError, match="needs"):
        M.inner_expansion(c, sp.S.Zero, order=3)


def test_micropost_host_and_its_curvatures(session):
    assert session.derive("asymptotics.host_mean_curvature").rhs == 0
    dc = session.derive("asymptotics.host_deviatoric").rhs
    assert is_zero(dc - 2 * M.Rm * sp.tan(M.psi) / M.L**2)
    # the gradient of the deviatoric curvature, as the section "Curved interface" prints it
    assert is_zero(sp.diff(dc, M.L) + 4 * sp.tan(M.psi) * M.Rm / M.L**3)


def test_matched_coefficients_of_the_micropost_follow_the_logarithm():
    """c_n = 2 epsilon^2 (-1)^n / n (lambda / (2 epsilon))^n r~^n cos(n phi) / lambda^n: the series of the
    logarithm, with a / L_0 = -lambda / (2 epsilon)."""
    c = M._micropost_coefficients(2)
    for n in (1, 2, 3):
        expected = -2 * eps**2 * (-1) ** (n + 1) / n * (-1 / (2 * eps)) ** n * rt**n * sp.cos(n * PHI)
        assert is_zero(c[n] - expected), n


def test_inner_solution_terms(session):
    inner = session.derive("asymptotics.inner_solution")
    assert inner.verdict.value == "agrees"
    second = session.derive("asymptotics.inner_second_order").rhs
    assert is_zero(second - (rt**3 - rt**-3) * sp.cos(3 * PHI) / (12 * eps))
    outer_typo = session.derive("asymptotics.outer_about_particle")
    assert outer_typo.verdict.value == "typo"


def test_disturbance_orders_sum_to_the_image_series(session):
    """eta_1 + eta_2 are the first terms of R_m tan(psi) [ln|1 + w| - Re w], w = a^2 / (L_0 z)."""
    terms = session.derive("asymptotics.disturbance_orders").rhs
    r, a = M.R, M.A
    w = sp.Symbol("w", positive=True)
    t = M.Rm * sp.tan(M.psi)
    # along phi = 0, z = r and w = a^2 / (L_0 r)
    tail = sp.series(t * (sp.log(1 + w) - w), w, 0, 4).removeO().subs(w, a**2 / (M.L0 * r))
    assert is_zero((terms[1] + terms[2]).subs(PHI, 0) - tail)


@pytest.mark.slow
def test_energy_has_no_cubic_term_and_its_quartic_remainder(session):
    energy = sp.expand(session.derive("asymptotics.energy").rhs)
    assert energy.coeff(lam, 3) == 0
    assert is_zero(energy.coeff(lam, 4) - M.GAMMA * sp.pi * M.A**2 / (48 * eps**2))
    assert energy.coeff(lam, 5) == 0
    remainder = session.derive("asymptotics.energy_remainder")
    assert remainder.verdict.value == "underspecified"
    assert session.derive("asymptotics.energy_cubic").rhs == 0


def _image_energy(a, L0, t, h, alpha, n_phi=64, n_r=200):
    """The excess area (pinned closure) with the exact image disturbance, by quadrature.

    gamma = 1.  The host in the tangent frame is -t [ln|1 + z/L_0| - Re(z/L_0)], the
    disturbance h (a/r)^2 cos 2(phi - alpha) + t [ln|1 + w| - Re w], w = a^2/(L_0 z).
    """
    phi = 2 * np.pi * np.arange(n_phi) / n_phi
    u, wu = np.polynomial.legendre.leggauss(n_r)

    def host_grad2(r):
        z = r[:, None] * np.exp(1j * phi)[None, :]
        derivative = -t * (1 / (L0 + z) - 1 / L0)  # d/dz of the analytic host
        return np.abs(derivative) ** 2

    def eta_grad2(r):
        z = r[:, None] * np.exp(1j * phi)[None, :]
        quad = h * a**2 * np.exp(2j * alpha) / z**2  # its real part is the quadrupole
        dq = -2 * quad / z
        w = a**2 / (L0 * z)
        dw = -w / z
        dtail = t * (dw / (1 + w) - dw)
        return np.abs(dq + dtail) ** 2

    r_in = a * (u + 1) / 2
    hole = -np.sum(wu[:, None] * host_grad2(r_in) * r_in[:, None]) * (a / 2) * (2 * np.pi / n_phi) / 2
    s = (u + 1) / 2  # r = a / s maps (0, 1] onto [a, infinity)
    r_out = a / s
    own = np.sum(wu[:, None] * eta_grad2(r_out) * (r_out**3 / a)[:, None]) / 2 * (2 * np.pi / n_phi) / 2
    z = a * np.exp(1j * phi)
    w = a / L0 * np.exp(1j * phi)
    eta_edge = h * np.cos(2 * (phi - alpha)) + t * (np.log(np.abs(1 + w)) - w.real)
    dhost_dr = (-t * (1 / (L0 + z) - 1 / L0) * np.exp(1j * phi)).real
    fifth = -np.sum(eta_edge * dhost_dr) * a * (2 * np.pi / n_phi)
    return hole + own + fifth


def test_energy_polynomial_against_quadrature_with_every_mode():
    """Independent: quadrature of the excess area with the exact disturbance (all host modes).
    The polynomial's error must fall as (a / L_0)^8 (mode 4), far below its quartic term."""
    t, h, alpha = 0.3, 0.01, 0.4
    errors, ratios = [], [0.2, 0.1, 0.05]
    for ratio in ratios:
        a, L0 = 1.0, 1.0 / ratio
        lam_v, eps_v = 2 * a * t / L0**2, -t / L0
        poly = (
            math.pi
            * a**2
            * ((h / a) ** 2 - h / a * lam_v * math.cos(2 * alpha) + lam_v**2 / 8 + lam_v**4 / (48 * eps_v**2))
        )
        quartic = math.pi * a**2 * lam_v**4 / (48 * eps_v**2)
        got = _image_energy(a, L0, t, h, alpha)
        errors.append(abs(got - poly))
        assert abs(got - poly) < 0.05 * quartic
    slopes = np.diff(np.log(errors)) / np.diff(np.log(ratios))
    np.testing.assert_allclose(slopes, 8.0, atol=0.3)


def test_general_composite_of_the_micropost_is_the_numeric_one():
    from capsym import asymptotics as numeric

    a, hq, L0v, psi_v = 0.2, 0.004, 3.0, math.radians(15)
    host = M.micropost_host(sp.sqrt(X**2 + Y**2)).subs({M.Hm: 0, M.Rm: 1, M.psi: psi_v})
    dc = 2 * math.tan(psi_v) / L0v**2
    data = hq / a * sp.cos(2 * PHI)
    for order in (0, 1, 2):
        expr = M.composite(host, X, Y, at=(L0v, 0), scale=1 / dc, data=data, a=a, order=order)
        f = sp.lambdify((X, Y), expr, "mpmath")
        for point in ((3.3, 0.1), (2.7, -0.2), (3.0, 0.45)):
            expected = numeric.composite_height(*point, a=a, h_qp=hq, L0=L0v, Rm=1.0, psi=psi_v, order=order)
            assert float(f(*point)) == pytest.approx(expected, rel=1e-13, abs=1e-15)


def test_general_composite_refuses_a_host_with_mean_curvature():
    H0 = sp.Symbol("H_0", positive=True)
    with pytest.raises(ValueError, match="constant mode"):
        M.composite(H0 * (X**2 + Y**2) / 2, X, Y, at=(x0, 0), scale=1 / H0, data=sp.S.Zero, a=1, order=1)
