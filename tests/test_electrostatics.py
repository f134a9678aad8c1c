"""The electrostatic analogy: results, an independent quadrature, the numeric API, the table."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from capsym import electrostatics as E
from capsym.engine import is_zero
from capsym.sections import electrostatics as S

RNG = np.random.default_rng(0)
a, psi0, qp, eps0, r, phi, R = S.A, S.psi0, S.qp, S.eps0, S.R, S.PHI, S.R_out


def test_potentials_meet_their_conditions(session):
    grounded = session.derive("electrostatics.grounded_potential").rhs
    assert grounded.subs(r, a) == 0
    outside = session.derive("electrostatics.charged_potential").rhs
    inside = session.derive("electrostatics.charged_inside").rhs
    assert is_zero(outside.subs(r, a) - inside.subs(r, a))
    # the grounded disk is the charged one with q_p = 0
    assert is_zero(outside.subs(qp, 0) - grounded)
    assert is_zero(sp.limit(outside - S.external(), r, sp.oo))


def test_energies_by_both_routes(session):
    assert session.derive("electrostatics.grounded_energy_direct").rhs == 0
    assert session.derive("electrostatics.grounded_energy_green").rhs == 0
    charged = 2 * sp.pi * eps0 * (qp**2 - psi0 * qp * a**2)
    assert is_zero(session.derive("electrostatics.charged_energy_direct").rhs - charged)
    assert is_zero(session.derive("electrostatics.charged_energy_green").rhs - charged)
    terms = session.derive("electrostatics.energy_terms").rhs
    assert is_zero(sum(terms) - charged)  # for every R, not only as R -> infinity
    assert terms.free_symbols >= {R}


def test_typos_in_the_angular_factors(session):
    for key in ("electrostatics.cross_integrand", "electrostatics.grounded_direct_integrand"):
        result = session.derive(key)
        assert result.verdict.value == "typo"
        # both the printed and the derived integrands integrate to the same value over a turn
        turn = [sp.integrate(x, (phi, 0, 2 * sp.pi)) for x in (result.rhs, result.printed)]
        assert is_zero(turn[0] - turn[1].subs(r, a)) or is_zero(turn[0] - turn[1])
        assert not is_zero(result.rhs - result.printed)


def _field_energy_by_quadrature(q, p, radius, outer):
    """-(eps_0/2) contour + (eps_0/2) int |grad psi|^2 over r < outer, by SciPy (eps_0 = 1)."""
    integrate = pytest.importorskip("scipy.integrate")

    def grad2_out(rr):  # |grad psi|^2 averaged over the angle, times 2 pi
        c = q * radius**2 - p * radius**4
        dr = -2 * c / rr**3 + 2 * p * rr
        dphi = -2 * (c / rr**3 + p * rr)  # (1/r) d/dphi, times sin 2phi
        return math.pi * (dr**2 + dphi**2)

    def grad2_in(rr):
        return math.pi * ((2 * q * rr / radius**2) ** 2 * 2)

    outside = integrate.quad(lambda rr: grad2_out(rr) * rr, radius, outer, epsabs=0, epsrel=1e-13)[0]
    inside = integrate.quad(lambda rr: grad2_in(rr) * rr, 0, radius, epsabs=0, epsrel=1e-13)[0]
    c = q * radius**2 - p * radius**4
    value = c / outer**2 + p * outer**2
    slope = -2 * c / outer**3 + 2 * p * outer
    contour = math.pi * value * slope * outer
    return -contour / 2 + (outside + inside) / 2


@pytest.mark.parametrize("outer", [1.5, 4.0, 30.0])
def test_green_route_against_an_independent_quadrature(outer):
    q, p, radius = 0.7, -0.3, 1.2
    expected = _field_energy_by_quadrature(q, p, radius, outer)
    got = E.energy("charged", a=radius, psi0=p, qp=q, R=outer, method="green")
    assert got == pytest.approx(expected, rel=1e-9)
    assert E.energy("charged", a=radius, psi0=p, qp=q, R=outer) == pytest.approx(expected, rel=1e-9)


def _reference(a_, p, q, e):
    with mpmath.workdps(40):
        a_, p, q, e = map(mpmath.mpf, (a_, p, q, e))
        return 2 * mpmath.pi * e * (q**2 - p * q * a_**2)


def test_both_methods_against_mpmath_on_random_inputs():
    n = 200
    a_ = 10 ** RNG.uniform(-3, 3, n)
    p = RNG.uniform(-2, 2, n) / a_**2
    q = RNG.uniform(-2, 2, n)
    e = 10 ** RNG.uniform(-12, 0, n)
    outer = a_ * (1 + 10 ** RNG.uniform(-6, 3, n))
    exact = np.array([float(_reference(*x)) for x in zip(a_, p, q, e, strict=True)])
    s = p * a_**2
    # the sizes of the terms that are summed: rounding is relative to these, not to U
    scale = 2 * math.pi * e * (q**2 + np.abs(s * q) + s**2)
    for method in E.METHODS:
        for radius in (outer, np.inf):
            got = E.energy("charged", a=a_, psi0=p, qp=q, eps0=e, R=radius, method=method)
            assert got.shape == (n,)
            err = np.max(np.abs(got - exact) / scale)
            assert err < 10 * np.finfo(float).eps


def test_mpmath_path_agrees_with_float64():
    args = {"a": 0.8, "psi0": 0.3, "qp": -0.2, "eps0": 2.0, "R": 5.0}
    for method in E.METHODS:
        fast = E.energy("charged", **args, method=method)
        slow = E.energy("charged", **args, method=method, dps=40)
        assert isinstance(slow, mpmath.mpf)
        assert abs(slow - _reference(0.8, 0.3, -0.2, 2.0)) < mpmath.mpf(10) ** -35
        assert fast == pytest.approx(float(slow), rel=1e-15)


def test_grounded_disk_has_zero_energy_for_every_radius():
    outer = np.array([1.0 + 1e-12, 2.0, 1e6, np.inf])
    np.testing.assert_array_equal(E.energy("grounded", a=1.0, psi0=3.0, R=outer), 0.0)
    green = E.energy("grounded", a=1.0, psi0=3.0, R=outer, method="green")
    assert np.all(np.abs(green) <= 4 * np.finfo(float).eps * 9 * math.pi)  # rounding of terms of size pi s^2
    terms = E.energy_terms("grounded", a=1.0, psi0=3.0, R=outer)
    assert terms.shape == (4, len(E.TERMS))
    # eq. 2aa: the induced term grows to pi psi_0^2 a^4 and is cancelled by the hole (eq. 1aa) and the contour term
    induced = terms[:, E.TERMS.index("induced")]
    assert np.all(np.diff(induced) >= 0) and induced[0] < induced[1] < induced[2]
    assert induced[-1] == pytest.approx(9 * math.pi)


def test_extreme_scales_do_not_overflow():
    """U / eps_0 depends on psi_0 a^2 and a / R only: huge radii and tiny fields are exact."""
    got = E.energy("charged", a=1e150, psi0=1e-300, qp=2.0, R=3e150, method="green")
    assert got == pytest.approx(2 * math.pi * (4 - 2), rel=1e-14)
    got = E.energy("charged", a=1e-150, psi0=1e300, qp=0.5, method="green")
    assert got == pytest.approx(2 * math.pi * (0.25 - 0.5), rel=1e-14)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"case": "floating"}, "case must be one of"),
        ({"method": "approx"}, "method must be one of"),
        ({"a": 0.0}, "a must be"),
        ({"a": -1.0}, "a must be"),
        ({"eps0": 0.0}, "eps0 must be"),
        ({"psi0": np.nan}, "psi0 must be"),
        ({"qp": np.inf, "case": "charged"}, "qp must be"),
        ({"qp": 1.0}, "qp must be 0 for a grounded disk"),
        ({"R": 1.0}, "R must be larger"),
        ({"R": np.array([3.0, 0.5])}, "R must be larger"),
        ({"R": np.nan}, "R must be larger"),
        ({"dps": 0}, "dps must be"),
    ],
)
def test_invalid_arguments(kwargs, message):
    args = {"case": "grounded", "a": 1.0, "psi0": 1.0, **kwargs}
    case = args.pop("case")
    with pytest.raises(ValueError, match=message):
        E.energy(case, **args)


def test_analogy_table_is_derived_and_deterministic(session):
    rows = S.analogy_rows(session)
    relations = [row[-1] for row in rows]
    assert relations.count("equal") == 5
    assert relations.count("no electrostatic counterpart") == 2
    assert relations == sorted(
        relations, key=["equal", "no electrostatic counterpart", "no capillary counterpart"].index
    )
    inside = rows[-1]
    assert inside[1] is None and is_zero(inside[3] - sp.pi * eps0 * qp**2)
    table = S.analogy_table(session)
    lines = table.splitlines()[2:]
    assert len(lines) == len(rows)
    for line, row in zip(lines, rows, strict=True):  # each row in its place, in the derived order
        cells = [c.strip() for c in line.strip("|").split("|")]
        assert cells[0] == row[0] and cells[2] == row[2] and cells[4] == row[4]
        assert cells[1] == ("none" if row[1] is None else f"${sp.latex(row[1])}$".replace("|", r"\vert "))
    assert all(line.count("|") == 6 for line in table.splitlines())  # no stray bar splits a cell
    assert r"\end{tabular}" in S.analogy_table(session, fmt="latex")
    with pytest.raises(ValueError, match="fmt"):
        S.analogy_table(session, fmt="html")


def test_analogy_gap_is_the_pinned_fifth_term(session):
    """The capillary energy (pinned closure) less the electrostatic one is exactly the fifth term."""
    from capsym.sections import curved

    gap = session.derive("electrostatics.analogy_gap").rhs
    fifth = (curved.GAMMA * session.derive("curved.fifth_term").rhs).subs(S._dictionary())
    assert is_zero(gap - fifth)
    assert not is_zero(gap)


def test_term_by_term_leaves_only_the_inside_field(session):
    result = session.derive("electrostatics.term_by_term")
    assert is_zero(result.rhs - sp.pi * eps0 * qp**2)
    assert sum("under the analogy" in step.rule for step in result.steps) == 5


def test_grounded_disk_answers_to_the_angle_first_closure(session):
    from capsym.sections import curved

    result = session.derive("electrostatics.grounded_analogy")
    assert result.verdict.value == "subtle" and result.printed == 0
    assert is_zero(result.rhs - curved.GAMMA * sp.pi * curved.dc0**2 * a**4 / 8)
