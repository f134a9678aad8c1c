"""The mean-curvature energy in both ensembles, against a finite-element minimisation.

The interface over a < r < R is discretised with linear elements on a geometric grid; its
small-slope area is minimised, with the particle's height free, either with the pressure
jump fixed (Young-Laplace of the host) or with the liquid volume fixed (a multiplier).  No
part of the derivation is used: not the form of the disturbance, nor Green's identity.
"""

import math

import numpy as np
import pytest
import sympy as sp
from scipy.linalg import solve_banded

from capsym import curvature as C
from capsym.sections import curved as K

# a scene where the displaced volume's spreading cost is visible: 1.5% of the energy
SCENE = {"a": 1.0, "R": 3.0, "H0": 0.1, "V_d": 0.3, "gamma": 1.7}


def _elements(a, R, n):
    """Linear elements on nodes a = r_0 < ... < r_n = R, graded towards the particle."""
    r = a * (R / a) ** np.linspace(0.0, 1.0, n + 1)
    dr = np.diff(r)
    stiffness = (r[1:] + r[:-1]) / (2 * dr)  # int (h')^2 r dr = sum k_e (h_{i+1} - h_i)^2
    weights = np.zeros(n + 1)  # int h 2 pi r dr = weights . h, exact for linear h
    weights[:-1] += 2 * np.pi * dr * (2 * r[:-1] + r[1:]) / 6
    weights[1:] += 2 * np.pi * dr * (r[:-1] + 2 * r[1:]) / 6
    return stiffness, weights


def _minimise(a, R, H0, V_d, gamma, n, ensemble, omega=None):
    """Minimum of the energy change on n elements, the particle held at ``omega`` or free."""
    k, weights = _elements(a, R, n)
    edge = H0 * R**2 / 2
    # the contact line's height is the particle's: node 0 also carries the liquid over the hole
    volume = weights.copy()
    volume[0] += np.pi * a**2
    held = omega is not None
    first = 1 if held else 0  # the unknowns are h_first ... h_{n-1}; h_n = edge
    diagonal = np.r_[k[1:] + k[:-1], k[-1]][: n - 1]
    band = np.zeros((3, n - first))
    band[1] = np.r_[k[0], diagonal][first:]
    band[0, 1:] = -k[first : n - 1]
    band[2, :-1] = -k[first : n - 1]
    force = np.zeros(n - first)
    force[-1] += k[-1] * edge
    if held:
        force[0] += k[0] * omega

    def full(h):
        return np.r_[omega, h, edge] if held else np.r_[h, edge]

    liquid = lambda h: volume @ full(h) - V_d - np.pi * H0 * R**4 / 4  # noqa: E731  (change)
    solve = lambda rhs: solve_banded((1, 1), band, rhs)  # noqa: E731
    if ensemble == "pressure":
        # d/dh [gamma pi sum k (dh)^2 + 2 gamma H0 liquid] = 0
        h = solve(force - H0 / np.pi * volume[first:n])
    else:
        # liquid(h) = 0 with a multiplier
        base, response = solve(force), solve(volume[first:n])
        h = base - liquid(base) / (volume[first:n] @ response) * response
    energy = gamma * np.pi * (k @ np.diff(full(h)) ** 2 - H0**2 * R**4 / 4)
    if ensemble == "pressure":
        energy += 2 * gamma * H0 * liquid(h)
    return energy


def _extrapolated(*args, **kw):
    """Richardson extrapolation of the O(n^-2) element error."""
    coarse, fine = (_minimise(*args, n=n, **kw) for n in (4000, 8000))
    return fine + (fine - coarse) / 3


def _result(key, session, **values):
    r = session.derive(key)
    subs = {
        K.A: values["a"],
        K.R_out: values["R"],
        K.H0: values["H0"],
        K.V_d: values["V_d"],
        K.GAMMA: values["gamma"],
    }
    return float(r.rhs.subs(subs))


def test_fixed_volume_energy_against_finite_elements(session):
    s = SCENE
    got = _extrapolated(s["a"], s["R"], s["H0"], s["V_d"], s["gamma"], ensemble="volume")
    derived = _result("curved.fixed_volume_energy", session, **s)
    pressure = _result("curved.mean_curvature_energy", session, **s)
    assert math.isclose(got, derived, rel_tol=1e-9)
    # the spreading cost is resolved: the fixed-pressure energy alone would fail
    assert not math.isclose(got, pressure, rel_tol=1e-3)


@pytest.mark.parametrize("R", [2.0, 3.0, 10.0])
def test_fixed_pressure_energy_is_exact_at_every_radius(session, R):
    s = {**SCENE, "R": R}
    got = _extrapolated(s["a"], R, s["H0"], s["V_d"], s["gamma"], ensemble="pressure")
    assert math.isclose(got, _result("curved.mean_curvature_energy", session, **s), rel_tol=1e-9)


def test_a_held_particle_pays_for_its_height(session):
    """At fixed pressure a particle held at omega pays gamma pi (omega - a^2 H0/2)^2 / ln(R/a)."""
    s = SCENE
    omega = s["H0"] * s["a"] ** 2 / 2 + 0.05
    got = _extrapolated(s["a"], s["R"], s["H0"], s["V_d"], s["gamma"], ensemble="pressure", omega=omega)
    base = _result("curved.mean_curvature_energy", session, **s)
    assert math.isclose(got - base, s["gamma"] * math.pi * 0.05**2 / math.log(s["R"] / s["a"]), rel_tol=1e-7)


def test_the_ensembles_converge_as_r_to_the_minus_four(session):
    s = SCENE
    gaps = []
    for R in (4.0, 8.0):
        fv = _extrapolated(s["a"], R, s["H0"], s["V_d"], s["gamma"], ensemble="volume")
        fp = _extrapolated(s["a"], R, s["H0"], s["V_d"], s["gamma"], ensemble="pressure")
        gaps.append(fv - fp)
    assert gaps[0] > gaps[1] > 0
    slope = math.log(gaps[0] / gaps[1]) / math.log(2.0)
    assert abs(slope - 4) < 0.05


def test_curvature_energy_takes_the_displaced_volume():
    e0 = C.curvature_energy(0.0, a=1.0, h=0.0, H0=0.1)
    e = C.curvature_energy(0.0, a=1.0, h=0.0, H0=0.1, displaced=0.3, gamma=1.0)
    assert math.isclose(e - e0, -2 * 0.1 * 0.3, rel_tol=1e-14)
    # vectorised over the volume, and mpmath at 40 digits agrees
    v = np.array([0.0, 0.3, -0.2])
    np.testing.assert_allclose(
        C.curvature_energy(0.0, a=1.0, h=0.0, H0=0.1, displaced=v), e0 - 0.2 * v, rtol=1e-14
    )
    slow = C.curvature_energy(0.0, a=1.0, h=0.0, H0=0.1, displaced=0.3, dps=40)
    assert math.isclose(float(slow), e, rel_tol=1e-15)
    with pytest.raises(ValueError, match="paper"):
        C.curvature_energy(0.0, a=1.0, h=0.0, H0=0.1, displaced=0.3, closure="paper")
    with pytest.raises(ValueError, match="displaced"):
        C.curvature_energy(0.0, a=1.0, h=0.0, H0=0.1, displaced=float("nan"))


def test_the_displaced_volume_dominates_for_a_sphere(session):
    """Half a sphere below the contact line: V_d = 2 pi a^3 / 3, 16 / (3 a H0) times the a^4 H0^2 term."""
    energy = session.derive("curved.mean_curvature_energy").rhs
    own = energy - energy.subs(K.V_d, 0)
    ratio = sp.simplify(own.subs(K.V_d, 2 * sp.pi * K.A**3 / 3) / energy.subs(K.V_d, 0))
    assert sp.simplify(ratio + 16 / (3 * K.A * K.H0)) == 0
