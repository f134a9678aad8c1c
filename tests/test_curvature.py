"""Curved interfaces and the curvature energy: results, closures, and the numeric API."""

import math

import numpy as np
import pytest
import sympy as sp

from capsym import curvature as C
from capsym import pair
from capsym.engine import is_zero
from capsym.sections import curved as K

RNG = np.random.default_rng(0)
a, g, h, dc, al, H0 = K.A, K.GAMMA, K.h_qp, K.dc0, K.alpha, K.H0


def test_host_and_disturbance(session):
    host = session.derive("curved.host").rhs
    # along the principal axes the host is (c1 X^2 + c2 Y^2)/2 with c1 - c2 = dc0, c1 + c2 = 2 H0
    along = host.subs({K.psi: 0, K.PHI: 0})
    assert is_zero(along - (H0 + dc / 2) * K.R**2 / 2)
    eta = session.derive("curved.disturbance").rhs
    assert is_zero(
        eta.subs(K.R, a) + (host.subs({K.psi: 0, K.R: a}) - H0 * a**2 / 2) - h * sp.cos(2 * (K.PHI - al))
    )


def test_excess_area_terms(session):
    assert is_zero(session.derive("curved.cross_term").rhs + sp.pi / 2 * dc * a**2 * h * sp.cos(2 * al))
    assert is_zero(
        session.derive("curved.induced_term").rhs + session.derive("curved.hole_term").rhs.subs(H0, 0)
    )
    fifth = session.derive("curved.fifth_term")
    assert fifth.printed == 0
    assert is_zero(fifth.rhs - (-sp.pi / 2 * dc * a**2 * h * sp.cos(2 * al) + sp.pi * dc**2 * a**4 / 8))


def test_pinned_disturbance_is_independent_of_the_outer_radius():
    """The closure's value comes from the contact line alone: the same for every R."""
    R = K.R_out
    host = K.host_field()
    pinned = K.pinned_disturbance()
    integrand = sp.expand(K._dot(pinned, host) * K.R)
    for radius in (3, 10, 1000):
        value = sp.integrate(
            sp.integrate(integrand.subs(R, radius * a), (K.PHI, 0, 2 * sp.pi)), (K.R, a, radius * a)
        )
        assert is_zero(value - (-sp.pi / 2 * dc * a**2 * h * sp.cos(2 * al) + sp.pi * dc**2 * a**4 / 8))


def test_dirichlet_principle_for_a_flat_pinned_disk():
    """A flat disk (h = 0) pinned in a saddle must raise the energy: the pinned closure does,
    the printed one does not."""
    dcs = RNG.uniform(1e-3, 1e-1, 5)
    assert np.all(C.curvature_energy(dcs, a=1.0, h=0.0) > 0)
    assert np.all(C.curvature_energy(dcs, a=1.0, h=0.0, closure="paper") == 0)


def test_torque_is_minus_the_derivative_of_the_pinned_energy():
    for _ in range(5):
        dcv, av, hv, alv = (
            RNG.uniform(0, 0.1),
            RNG.uniform(0.5, 2),
            RNG.uniform(-0.1, 0.1),
            RNG.uniform(-3, 3),
        )
        step = 1e-6
        energies = [C.curvature_energy(dcv, a=av, h=hv, alpha=alv + s * step) for s in (1, -1)]
        derivative = (energies[0] - energies[1]) / (2 * step)
        torque = C.curvature_torque(dcv, a=av, h=hv, alpha=alv)
        assert math.isclose(torque, -derivative, rel_tol=1e-7, abs_tol=1e-14)
        paper = [C.curvature_energy(dcv, a=av, h=hv, alpha=alv + s * step, closure="paper") for s in (1, -1)]
        assert abs(torque) < 1e-12 or not math.isclose(
            torque, -(paper[0] - paper[1]) / (2 * step), rel_tol=0.1
        )


def test_pair_torque_and_force_agree_with_the_single_particle_formula():
    """Check (iii): the pair energy's torque and force on particle 1 are those of the
    single-particle formula in the neighbour's curvature field, with the pinned closure."""
    av, h1, h2, a1, a2, r = 1.0, 0.03, 0.02, 0.3, -0.8, 12.0
    dcv = 12 * h2 * av**2 / r**4
    step = 1e-6

    def e(**k):
        return pair.reflections_energy(
            **{"r12": r, "a": av, "h1": h1, "h2": h2, "alpha1": a1, "alpha2": a2, **k}
        )

    torque_pair = -(e(alpha1=a1 + step) - e(alpha1=a1 - step)) / (2 * step)
    assert math.isclose(torque_pair, C.curvature_torque(dcv, a=av, h=h1, alpha=a1 + a2), rel_tol=1e-7)
    force_pair = -(e(r12=r + step) - e(r12=r - step)) / (2 * step)
    gradient = -48 * h2 * av**2 / r**5
    single = C.curvature_force(dcv, gradient, a=av, h=h1, alpha=a1 + a2)
    # the single-particle force also carries the pinning cost's O(r^-9) force, which the
    # pair energy to O(r^-4) does not; without it they agree
    pinning = -math.pi * av**4 * dcv * gradient / 4
    assert not math.isclose(force_pair, single, rel_tol=1e-6)
    assert math.isclose(force_pair, single - pinning, rel_tol=1e-7)
    assert math.isclose(
        force_pair,
        2 * C.curvature_force(dcv, gradient, a=av, h=h1, alpha=a1 + a2, closure="paper"),
        rel_tol=1e-7,
    )


def test_curvature_energy_against_the_result(session):
    r = session.derive("curved.trapping_energy")
    planar = sp.Symbol(r"\Delta E_{planar}")
    for _ in range(5):
        v = {
            dc: RNG.uniform(0, 0.1),
            a: RNG.uniform(0.5, 2),
            h: RNG.uniform(-0.1, 0.1),
            al: RNG.uniform(-3, 3),
            g: RNG.uniform(0.1, 2),
            H0: RNG.uniform(-0.1, 0.1),
            K.V_d: RNG.uniform(-0.5, 0.5),
            planar: 0,
        }
        ref = float(sp.N(r.rhs.subs(v), 30))
        got = C.curvature_energy(v[dc], a=v[a], h=v[h], alpha=v[al], gamma=v[g], H0=v[H0], displaced=v[K.V_d])
        assert math.isclose(got, ref, rel_tol=1e-13, abs_tol=1e-17)
        ref = float(sp.N(r.printed.subs(v), 30))
        got = C.curvature_energy(v[dc], a=v[a], h=v[h], alpha=0.0, gamma=v[g], H0=v[H0], closure="paper")
        assert math.isclose(got, ref, rel_tol=1e-13, abs_tol=1e-17)
    slow = C.curvature_energy(0.01, a=1.0, h=0.02, alpha=0.1, dps=40)
    assert math.isclose(float(slow), C.curvature_energy(0.01, a=1.0, h=0.02, alpha=0.1), rel_tol=1e-14)


def test_pair_energy_against_the_result(session):
    from capsym.sections import reflections as M

    expr = session.derive("reflections.pair_energy").rhs
    for _ in range(5):
        v = {
            M.r12: RNG.uniform(2.5, 50),
            M.A: 1.0,
            M.h1: RNG.uniform(-0.1, 0.1),
            M.h2: RNG.uniform(-0.1, 0.1),
            M.alpha1: RNG.uniform(-3, 3),
            M.alpha2: RNG.uniform(-3, 3),
            M.GAMMA: 0.7,
        }
        ref = float(sp.N(expr.subs(v), 30))
        got = pair.reflections_energy(
            v[M.r12], a=1.0, h1=v[M.h1], h2=v[M.h2], alpha1=v[M.alpha1], alpha2=v[M.alpha2], gamma=0.7
        )
        assert math.isclose(got, ref, rel_tol=1e-13, abs_tol=1e-300)
    assert pair.reflections_energy([3.0, 4.0], a=1.0, h1=0.1, h2=0.1).shape == (2,)
    assert pair.reflections_energy(3.0, a=1.0, h1=0.1, h2=0.1, order=3) == 0
    # orientations with cos 2(alpha1 + alpha2) = 0 give no interaction at this order
    assert (
        abs(pair.reflections_energy(3.0, a=1.0, h1=0.1, h2=0.1, alpha1=math.pi / 8, alpha2=math.pi / 8))
        < 1e-18
    )


@pytest.mark.parametrize(
    "call,match",
    [
        (lambda: C.curvature_energy(-0.1, a=1.0, h=0.1), "^dc0 "),
        (lambda: C.curvature_energy(0.1, a=0.0, h=0.1), "^a "),
        (lambda: C.curvature_energy(0.1, a=1.0, h=np.nan), "^h "),
        (lambda: C.curvature_energy(0.1, a=1.0, h=0.1, closure="angle"), "^closure "),
        (lambda: C.curvature_force(0.1, np.inf, a=1.0, h=0.1), "^gradient "),
        (lambda: pair.reflections_energy(1.5, a=1.0, h1=0.1, h2=0.1), "^r12 must exceed 2a"),
        (lambda: pair.reflections_energy(3.0, a=1.0, h1=0.1, h2=0.1, order=28), "^order "),
        (lambda: pair.reflections_energy(3.0, a=1.0, h1=0.1, h2=0.1, order=2.5), "^order "),
        (lambda: pair.reflections_energy(3.0, a=1.0, h1=0.1, h2=0.1, order=True), "^order "),
        (lambda: pair.reflections_energy(3.0, a=1.0, h1=0.1, h2=0.1, gamma=0), "^gamma "),
    ],
)
def test_bad_inputs(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_curvature_errata(session):
    verdicts = {
        k: session.derive(k).verdict.value
        for k in (
            "curved.fifth_term",
            "curved.trapping_energy",
            "curvature_energy.aligned",
            "curvature_energy.rotated",
            "reflections.particle_energy",
            "reflections.pair_energy",
        )
    }
    assert verdicts == {
        "curved.fifth_term": "subtle",
        "curved.trapping_energy": "subtle",
        "curvature_energy.aligned": "subtle",
        "curvature_energy.rotated": "subtle",
        "reflections.particle_energy": "subtle",
        "reflections.pair_energy": "agrees",
    }
