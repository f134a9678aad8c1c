"""The review's energy-scale numbers, recomputed by the derivations claims.*: each against an
independent float64 computation from the same stated parameters."""

from __future__ import annotations

import math

import pytest

from capsym import units
from capsym.engine import Verdict

KT = 1.380649e-23 * 298.15


def _value(expr):
    return [float(x) for x in expr] if hasattr(expr, "shape") else float(expr)


def test_tensions_round_to_the_stated_range(session):
    r = session.derive("claims.tension_scale")
    assert r.verdict is Verdict.AGREES
    assert [round(g * 1e-18 / KT, -1) for g in (0.052, 0.072)] == _value(r.rhs) == [10.0, 20.0]


def test_cylinder_scale_is_a_hundred_times_the_print(session):
    r = session.derive("claims.cylinder_scale")
    assert r.verdict is Verdict.TYPO
    scales = [0.072 * math.pi * a**2 / KT for a in (3.5e-6, 5e-6)]
    assert [round(math.log10(s)) for s in scales] == _value(r.rhs) == [9, 9]
    assert _value(r.printed) == [7, 7]


def test_rigidity_follows(session):
    r = session.derive("claims.chain_rigidity")
    kappa = 0.003 * 0.070 * (2.25e-6) ** 3 / KT / 1e-6
    assert r.verdict is Verdict.AGREES and _value(r.rhs) == round(kappa, -5) == 6e5


def test_chain_lengths_that_store_the_stated_energy(session):
    r = session.derive("claims.chain_energy")
    per_um = 0.003 * 0.070 * (2.25e-6) ** 3 / KT * (1 / 100e-6) ** 2 * 1e-6 / 2
    lengths = [float(v) for _, v in r.agrees_when]
    assert lengths == pytest.approx([1e3 / per_um, 1e4 / per_um], rel=1e-12)


def test_implied_quadrupole_amplitudes(session):
    gamma, a = 0.072, 5e-6
    far = session.derive("claims.far_field_dissipation")
    ((_, h_far),) = far.agrees_when
    assert 12 * math.pi * gamma * a**4 * float(h_far) ** 2 / 40e-6**4 / KT == pytest.approx(2.24e5, rel=1e-12)
    bond = session.derive("claims.bond_strength")
    lo, hi = (float(v) for _, v in bond.agrees_when)
    assert 0.75 * math.pi * gamma * lo**2 / KT == pytest.approx(1e5, rel=1e-12)
    assert hi / lo == pytest.approx(10.0)


def test_disk_paths_ending_ten_radii_from_the_post_fall_short(session):
    r = session.derive("claims.disk_dissipation")
    gamma, a, h, tan = 0.052, 5e-6, 30e-9, math.tan(math.radians(16.5))
    best = max(
        gamma * math.pi * a**2 * h / 2 * 2 * Rm * tan / (Rm + 10 * a) ** 2 / KT
        for Rm in (x * 1e-6 for x in range(1, 2000))
    )
    assert float(r.rhs) == pytest.approx(best, rel=1e-6)
    assert float(r.rhs) < 1e5


def test_units_view_keeps_its_claims(session):
    verdicts = {c.printed: c.follows for c in units.claims(session)}
    assert verdicts["microcylinders 7-10 um in diameter: gamma pi a^2 ~ 10^7 kT"] is False
    assert verdicts["typical surface tensions are roughly 10-20 kT/nm^2"] is True
    assert verdicts["10^3-10^4 kT of elastic energy for a chain of curvature (100 um)^-1"] is None
    assert len(verdicts) == 10
