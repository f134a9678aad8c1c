"""Each result of the planar section against its printed or corrected form.

Exact symbolic equality with the closed form, and the LaTeX the package prints; the
provenance of the printed forms is tested for every section in test_provenance.py.
"""

import pytest
import sympy as sp

from capsym.engine import entries, is_zero
from capsym.sections import planar as P

PLANAR = [e.key for e in entries() if e.key.startswith("planar.")]

a, g, th, h = P.A, P.GAMMA, P.theta0, P.h_qp


def closed(key):
    return {
        "planar.wetted_area": 2 * sp.pi * a**2 * (1 - sp.cos(th)),
        "planar.hole_area": -sp.pi * a**2 * sp.sin(th) ** 2,
        "planar.young": g * sp.cos(th),
        "planar.trapping_from_liquid": -g * sp.pi * a**2 * (1 - sp.cos(th)) ** 2,
        "planar.trapping_from_vapour": -g * sp.pi * a**2 * (1 + sp.cos(th)) ** 2,
        "planar.trapping_energy": -g * sp.pi * a**2 * (1 - sp.Abs(sp.cos(th))) ** 2,
        "planar.distortion_energy": g * sp.pi * h**2,
        "planar.mode_energy": g * sp.pi * P.n * (P.A_n**2 + P.B_n**2) / 2,
        "planar.monopole_force": sp.Matrix([0, 0, 2 * sp.pi * g * P.b0]),
        "planar.dipole_torque": 2 * sp.pi * a * g * sp.Matrix([-P.d1, P.b1, 0]),
        "planar.mode_force": sp.zeros(3, 1),
        "planar.mode_torque": sp.zeros(3, 1),
        "planar.pinned_hole": sp.pi * a**2 * sp.sin(P.theta_t) ** 2 - sp.pi * h**2 / 2,
        "planar.hole_shrinkage": g * sp.pi * h**2 / 2,
        "planar.pinned_trapping_energy": -g
        * sp.pi
        * a**2
        * (1 - sp.cos(P.theta_t))
        * (1 + sp.cos(P.theta_t) - 2 * sp.cos(th))
        + sp.Rational(3, 2) * g * sp.pi * h**2,
    }[key]


CLOSED = [
    "planar.wetted_area", "planar.hole_area", "planar.young", "planar.trapping_from_liquid", "planar.trapping_from_vapour",
    "planar.trapping_energy", "planar.distortion_energy", "planar.mode_energy", "planar.monopole_force",
    "planar.dipole_torque", "planar.mode_force", "planar.mode_torque", "planar.pinned_hole", "planar.hole_shrinkage",
    "planar.pinned_trapping_energy",
]  # fmt: skip


@pytest.mark.parametrize("key", CLOSED)
def test_result_equals_its_closed_form(session, key):
    assert is_zero(session.derive(key).rhs - closed(key))


def test_the_errata_of_this_section(session):
    verdicts = {k: session.derive(k).verdict for k in PLANAR}
    errata = {k: v.value for k, v in verdicts.items() if v.is_erratum}
    assert errata == {
        "planar.wetted_area": "typo",
        "planar.young": "convention",
        "planar.pinned_trapping_energy": "subtle",
    }


def test_p1_differs_from_print_by_the_hole_shrinkage(session):
    r = session.derive("planar.pinned_trapping_energy")
    on_print = r.rhs.subs(th, P.theta_t) - r.printed.subs(sp.Abs(sp.cos(P.theta_t)), sp.cos(P.theta_t))
    assert is_zero(on_print - g * sp.pi * h**2 / 2)


def test_latex_of_results(session):
    assert sp.latex(session.derive("planar.distortion_energy").rhs) == r"\pi \gamma_{LV} h_{qp}^{2}"
    r = session.derive("planar.trapping_energy")
    assert (
        sp.latex(r.rhs)
        == r"- \pi a^{2} \gamma_{LV} \left(1 - \left|{\cos{\left(\theta_{0} \right)}}\right|\right)^{2}"
    )
    assert r._repr_latex_().startswith(r"$\Delta E = ")
