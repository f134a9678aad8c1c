"""The least-area surface beside the small-slope energy (tests/fem_area.py).

Checked on the half-catenoid, the exact least-area graph between a disk pinned at height h0
and the dish wall at 0: z(r) = c (arccosh(R/c) - arccosh(r/c)), c fixed by z(1) = h0, with
excess area 2 pi int_1^R (r^2 / sqrt(r^2 - c^2) - r) dr.  Then the departure of the
small-slope energy from the least area for undulated rafts must scale as the amplitude
squared (the area's next term is -(1/8) int |grad h|^4).
"""

from __future__ import annotations

import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest

pytest.importorskip("skfem", reason="the FE reference needs scikit-fem (the test extra)")
pytest.importorskip("gmsh", reason="the FE reference needs gmsh (the test extra)")

sys.path.insert(0, str(Path(__file__).parent))  # the references live beside the tests
import fem_area as fa
import fem_reference as fr

DISH = 6.0


@pytest.mark.slow
def test_catenoid_area():
    h0 = 0.3
    with mpmath.workdps(30):
        c = mpmath.findroot(lambda c: c * (mpmath.acosh(DISH / c) - mpmath.acosh(1 / c)) - h0, 0.17)
        exact = float(
            2 * mpmath.pi * mpmath.quad(lambda r: r * r / mpmath.sqrt(r * r - c * c) - r, [1, DISH])
        )
    errors = []
    for size in (0.05, 0.025):
        linear = fr.solve([fr.circle((0, 0), 1.0, lambda x, y: np.full_like(x, h0))], size=size)
        area = fa.minimal_surface(linear)
        assert area.minimal < area.linear_shape < area.small_slope
        errors.append(abs(area.minimal - exact) / exact)
    assert errors[-1] < 5e-7
    assert errors[0] / errors[1] > 10  # ~ 16: the P2 rate carries over to the nonlinear problem
    # the small-slope energy pi h0^2 / ln R overestimates the area by 0.19 % here
    assert 1.8e-3 < area.small_slope / exact - 1 < 2.0e-3


@pytest.mark.slow
def test_departure_scales_as_amplitude_squared():
    departures = []
    for amplitude in (0.05, 0.025):
        holes = [
            fr.circle((-1.3, 0), 1.0, fr.undulation_data(6, amplitude, 0.0, (-1.3, 0)), reach=1.5),
            fr.circle((1.3, 0), 1.0, fr.undulation_data(6, amplitude, 0.3, (1.3, 0)), reach=1.5),
        ]
        area = fa.minimal_surface(fr.solve(holes, size=0.05))
        departures.append(1 - area.minimal / area.small_slope)
    assert departures[0] > departures[1] > 0
    assert abs(departures[0] / departures[1] - 4) < 0.1, departures


def test_newton_gives_up_with_a_clear_error():
    linear = fr.solve([fr.circle((0, 0), 1.0, lambda x, y: np.full_like(x, 0.3))], size=0.2)
    with pytest.raises(ValueError, match="did not converge in 1 steps"):
        fa.minimal_surface(linear, tol=1e-300, max_iterations=1)
