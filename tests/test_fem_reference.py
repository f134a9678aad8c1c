"""The finite-element reference (tests/fem_reference.py) on problems with exact solutions.

Two closed forms, derived here: a circle centred in the dish with a pinned quadrupole
(energy, by SymPy), and a circle off centre with a constant height (the eccentric annulus:
energy and the force towards the wall, by the common inverse points of the two circles,
checked against the capacitance of eccentric cylinders).  They fix the FE's convergence
rate, the Richardson extrapolation, the sign convention of the stress forces, and the
accuracy of the domain form of the stress integral against the contact-line form.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp

pytest.importorskip("skfem", reason="the FE reference needs scikit-fem (the test extra)")
pytest.importorskip("gmsh", reason="the FE reference needs gmsh (the test extra)")

sys.path.insert(0, str(Path(__file__).parent))  # the reference lives beside the tests
import fem_reference as fr

# in a parallel run, one worker: its module fixtures (FE studies) are shared by its tests
pytestmark = pytest.mark.xdist_group("fem_reference")

DISH = 6.0
SIZES = (0.1, 0.05, 0.025, 0.0125)


def centred_mode_energy():
    """(1/2) int |grad h|^2 for h = H f(r) cos n phi in a <= r <= R, h(a) = H cos n phi,
    h(R) = 0: derived, with f = (r^n/R^n - R^n/r^n) / (a^n/R^n - R^n/a^n)."""
    r, phi, a, R, H = sp.symbols("r phi a R H", positive=True)
    n = 2
    f = (r**n / R**n - R**n / r**n) / (a**n / R**n - R**n / a**n)
    h = H * f * sp.cos(n * phi)
    assert sp.simplify(sp.diff(h, r, 2) + sp.diff(h, r) / r + sp.diff(h, phi, 2) / r**2) == 0
    assert sp.simplify(h.subs(r, a) - H * sp.cos(n * phi)) == 0
    assert sp.simplify(h.subs(r, R)) == 0
    density = (sp.diff(h, r) ** 2 + sp.diff(h, phi) ** 2 / r**2) * r / 2
    E = sp.integrate(sp.integrate(density, (phi, 0, 2 * sp.pi)), (r, a, R))
    closed = n * sp.pi * H**2 / 2 * sp.coth(n * sp.log(R / a))
    assert sp.simplify((E - closed).rewrite(sp.exp)) == 0
    return sp.lambdify((a, R, H), closed, "mpmath")


def eccentric_energy(d, a, h0, R):
    """Energy of h = h0 on the circle |z - d| = a, 0 on |z| = R, with its check.

    The two circles have common inverse points x1, x2 (x1 x2 = R^2, (x1 - d)(x2 - d) = a^2),
    so ln|z - x1| / |z - x2| is constant on each; h is linear in it, the flux of
    ln|z - x1| out of the particle is 2 pi, and E = pi h0^2 / |ln(k_a / k_R)|.  It must
    equal pi h0^2 / arccosh((R^2 + a^2 - d^2) / (2 a R)) (eccentric cylinders).
    """
    d, a, h0, R = (mpmath.mpf(v) for v in (d, a, h0, R))
    s = (R**2 - a**2 + d**2) / d
    x1 = (s - mpmath.sqrt(s * s - 4 * R**2)) / 2  # inside the particle
    x2 = R**2 / x1

    def k(z):
        return abs(z - x1) / abs(z - x2)

    t = mpmath.mpf("0.7")
    kR = k(R * mpmath.expjpi(t))
    ka = k(d + a * mpmath.expjpi(t))
    for u in ("0.1", "1.3", "1.9"):  # constant on each circle
        assert mpmath.almosteq(k(R * mpmath.expjpi(mpmath.mpf(u))), kR, 1e-25)
        assert mpmath.almosteq(k(d + a * mpmath.expjpi(mpmath.mpf(u))), ka, 1e-25)
    E = mpmath.pi * h0**2 / abs(mpmath.log(ka / kR))
    assert mpmath.almosteq(E, mpmath.pi * h0**2 / mpmath.acosh((R**2 + a**2 - d**2) / (2 * a * R)), 1e-25)
    return E


@pytest.fixture(scope="module")
def centred():
    holes = [fr.circle((0.0, 0.0), 1.0, fr.quadrupole_data(0.1, 0.3), reach=1.5)]
    return fr.convergence(holes, SIZES, dish=DISH)


@pytest.fixture(scope="module")
def eccentric():
    holes = [fr.circle((2.0, 0.0), 1.0, lambda x, y: np.full_like(x, 0.1), reach=1.8)]
    return fr.convergence(holes, SIZES, dish=DISH)


@pytest.mark.slow
def test_centred_quadrupole_rate_and_extrapolation(centred):
    with mpmath.workdps(30):
        exact = float(centred_mode_energy()(1, DISH, mpmath.mpf("0.1")))
    errors = np.array([abs(s.energy - exact) / exact for s in centred.solutions])
    # P2 on quadratic triangles: energy error O(size^4), i.e. O(dofs^-2)
    assert 3.5 < centred.rate < 4.5, centred.rate
    assert errors[-1] < 2e-7
    # Richardson gains more than a decade, and its distance from the finest run bounds the
    # finest run's true error
    assert abs(centred.energy - exact) / exact < errors[-1] / 10
    assert abs(centred.solutions[-1].energy - exact) <= 2 * centred.error
    # no net force or torque on a centred quadrupole
    assert np.all(np.abs(centred.solutions[-1].forces) < 1e-7)
    assert abs(centred.solutions[-1].torques[0]) < 1e-7


@pytest.mark.slow
def test_centred_quadrupole_heights(centred):
    sol = centred.solutions[-1]
    rng = np.random.default_rng(0)
    r = rng.uniform(1.05, 5.9, 200)
    phi = rng.uniform(0, 2 * math.pi, 200)
    f = (r**2 / DISH**2 - DISH**2 / r**2) / (1 / DISH**2 - DISH**2)
    exact = 0.1 * f * np.cos(2 * (phi - 0.3))
    assert np.max(np.abs(sol.height(r * np.cos(phi), r * np.sin(phi)) - exact)) < 1e-6


@pytest.mark.slow
def test_eccentric_disk_energy_and_force(eccentric):
    with mpmath.workdps(30):
        E = float(eccentric_energy(2, 1, "0.1", DISH))
        F = -float(mpmath.diff(lambda d: eccentric_energy(d, 1, "0.1", DISH), 2))
    assert F < 0  # pushed from the near wall towards the dish's centre
    assert abs(eccentric.energy - E) / E < 1e-9
    assert 3.5 < eccentric.rate < 4.5
    finest = eccentric.solutions[-1]
    # the domain form of the stress integral converges like the energy ...
    assert abs(finest.forces[0, 0] - F) / abs(F) < 1e-6
    assert abs(finest.forces[0, 0] - F) <= eccentric.force_error
    assert abs(finest.forces[0, 1]) < 1e-8 * 1e2 * abs(F)
    # ... the contact-line integral of the same stress only like the boundary gradient
    line, _ = finest.line_forces()
    assert 1e-6 < abs(line[0, 0] - F) / abs(F) < 1e-3


def rafts(phase2=0.3, shift=(0.0, 0.0)):
    c1, c2 = (-1.3, 0.0), (1.3 + shift[0], shift[1])
    return [
        fr.circle(c1, 1.0, fr.undulation_data(6, 0.05, 0.0, c1), reach=1.5),
        fr.circle(c2, 1.0, fr.undulation_data(6, 0.05, phase2, c2), reach=1.5),
    ]


@pytest.mark.slow
def test_stress_force_and_torque_are_minus_energy_derivatives():
    """F = -dE/dX and torque = -dE/dpsi with the data carried rigidly (own FE energies)."""
    size, step = 0.025, 0.01
    base = fr.solve(rafts(), size=size)
    # force on raft 2: remeshed energies at +-step (truncation ~ step^2, remeshing noise
    # ~ 1e-9 / step: both ~ 1e-4 of the force)
    for j in range(2):
        shift = [tuple(sgn * step * (i == j) for i in range(2)) for sgn in (1, -1)]
        e = [fr.solve(rafts(shift=d), size=size).energy for d in shift]
        fd = -(e[0] - e[1]) / (2 * step)
        assert abs(fd - base.forces[1, j]) < 2e-3 * np.max(np.abs(base.forces)), (j, fd, base.forces[1, j])
    # torque on raft 2: rotating a circle moves only its data, so one mesh serves
    e = []
    for dpsi in (1e-3, -1e-3):
        e.append(fr.solve(rafts(phase2=0.3 + dpsi), size=size).energy)
    fd = -(e[0] - e[1]) / 2e-3
    assert abs(fd - base.torques[1]) < 1e-4 * abs(base.torques[1]), (fd, base.torques[1])
    # no net torque about the dish's centre on particles and wall together: the wall's
    # stress is radial (h = 0 there), so the particles' torques and moments balance
    moment = sum(
        h.centre[0] * base.forces[k, 1] - h.centre[1] * base.forces[k, 0] + base.torques[k]
        for k, h in enumerate(base.holes)
    )
    assert abs(moment) < 1e-6 * abs(base.torques[1])


@pytest.mark.slow
def test_convergence_table_reports_each_run(centred):
    table = fr.convergence_table(centred)
    lines = table.splitlines()
    assert len(lines) == 2 + len(SIZES) + 1
    assert lines[0].startswith("| size | dofs | energy |")
    assert f"{centred.solutions[-1].dofs}" in lines[-2]
    assert "rate" in lines[-1]


def test_bad_input():
    with pytest.raises(ValueError, match="ellipse needs"):
        fr.ellipse((0, 0), 0.4, 1.0, fr.quadrupole_data(0.1, 0))
    with pytest.raises(ValueError, match="corner_radius"):
        fr.rounded_rectangle((0, 0), 2, 0.5, 0.6, fr.quadrupole_data(0.1, 0))
    with pytest.raises(ValueError, match="does not fit"):
        fr.solve([fr.circle((5.5, 0), 1.0, fr.quadrupole_data(0.1, 0))])
