"""The log host's modes n >= 3 about a free disk: the derived energy against direct sums and the scene's host term."""

import math

import mpmath
import numpy as np
import sympy as sp


def test_mode_cost_is_proved_and_twice_the_modes_area(session):
    # the run's shared session (conftest.py): derived once per run, its checks proved there
    r = session.derive("micropost.host_mode_cost")
    n, A_n = sp.Symbol("n", integer=True, positive=True), sp.Symbol("A_n", positive=True)
    gamma = next(s for s in r.rhs.free_symbols if s.name.startswith("gamma"))
    assert sp.simplify(r.rhs - gamma * sp.pi * n * A_n**2) == 0
    assert session.proved("micropost.host_mode_cost")


def test_modes_energy_against_the_series_and_the_scene(session):
    r = session.derive("micropost.log_host_modes")
    names = {s.name: s for s in r.rhs.free_symbols}
    f = sp.lambdify([names["x"], names["R_m"], names[r"\psi"], names["gamma_LV"]], r.rhs, "mpmath")
    with mpmath.workdps(60):  # the closed form cancels x and x^2 / 2: digits to spare
        for x in (mpmath.mpf("0.01"), mpmath.mpf("0.25"), mpmath.mpf("0.7")):
            s = 2 * mpmath.tan(mpmath.mpf("0.3"))
            direct = mpmath.pi * s**2 * mpmath.fsum(x**k / k for k in range(3, 600))  # the rest below 0.7^600
            assert abs(f(x, 2, mpmath.mpf("0.3"), 1) - direct) < mpmath.mpf(10) ** -35 * abs(direct)
    # the scene's host term uses the same closed form: pi s^2 (-log1p(-x) - x - x^2/2)
    x, s = 0.04, 5.0 * math.tan(0.2)
    scene_form = math.pi * s**2 * (-np.log1p(-x) - x - x**2 / 2)
    with mpmath.workdps(30):  # at mpmath's default 15 digits the cancellation costs 3 of them
        closed = float(f(mpmath.mpf(x), 5, mpmath.mpf("0.2"), 1))
    assert math.isclose(closed, scene_form, rel_tol=1e-12)
