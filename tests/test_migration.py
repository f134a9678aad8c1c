"""Migration: forces, power laws, trajectories, track inference, CSV errors, CLI, energy scales."""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp

from capsym import migration, units
from capsym.cli import main
from capsym.engine import Verdict
from capsym.sections import micropost as M
from capsym.track import Track, TrackError, infer, loglog_slope, read_track

KW = {"a": 5e-6, "gamma": 0.05, "mu": 3e-3, "Cd": 10.0, "Rm": 1e-4, "psi": 0.28}


@pytest.mark.slow
def test_verdicts_of_the_migration_results(session):
    assert session.derive("micropost.power_law").verdict is Verdict.TYPO
    assert session.derive("micropost.power_law_constant").verdict is Verdict.AGREES
    assert session.derive("micropost.force").verdict is Verdict.SUBTLE
    assert session.derive("micropost.loglog_slope").rhs == sp.Rational(1, 4)
    assert session.derive("experiments.pair_slope").rhs == sp.Rational(1, 6)


@pytest.mark.slow
def test_power_law_solves_its_equation_and_printed_one_does_not(session):
    law = session.derive("micropost.power_law")
    rhs, printed = law.rhs, law.printed
    rate = -M.B / rhs**3
    assert sp.simplify(sp.diff(rhs, M.t) - rate) == 0
    assert sp.simplify(sp.diff(printed, M.t) + M.B / printed**3) != 0


def test_power_law_against_mpmath():
    B, tf, Lf = 3e-15, 200.0, 2e-4
    t = np.linspace(-1e3, tf, 7)
    got = migration.power_law(t, tf=tf, Lf=Lf, B=B)
    with mpmath.workdps(40):
        ref = [mpmath.root(4 * mpmath.mpf(B) * (tf - mpmath.mpf(x)) + mpmath.mpf(Lf) ** 4, 4) for x in t]
    assert np.allclose(got, np.array(ref, dtype=float), rtol=1e-14, atol=0)
    with pytest.raises(ValueError, match="t must be <="):
        migration.power_law(tf + Lf**4 / (4 * B) * 1.01, tf=tf, Lf=Lf, B=B)


def test_numerical_trajectory_matches_closed_forms():
    t = np.linspace(0, 300, 31)
    paper = migration.trajectory(t, L0=6e-4, h=25e-9, closure="paper", **KW)
    B = migration.power_law_constant(h=25e-9, **KW)
    assert np.allclose(paper.L, migration.power_law(paper.t, tf=0.0, Lf=6e-4, B=B), rtol=1e-9)
    pinned = migration.trajectory(t, L0=6e-4, h=25e-9, **KW)
    elapsed = migration.time_to_reach(pinned.L[1:], L0=6e-4, h=25e-9, **KW)
    assert np.allclose(elapsed, pinned.t[1:], rtol=1e-7)
    assert pinned.error < 1e-9


def test_pinned_particle_stalls_at_the_stall_radius():
    stall = migration.stall_radius(a=5e-6, h=25e-9, Rm=1e-4, psi=0.28)
    path = migration.trajectory(np.linspace(0, 1000, 11), L0=6e-4, h=25e-9, rtol=1e-8, **KW)
    assert path.t_stop is None and abs(path.L[-1] / stall - 1) < 1e-5
    assert migration.capillary_force(
        stall, h=25e-9, **{k: KW[k] for k in ("a", "Rm", "psi", "gamma")}
    ) == pytest.approx(0.0, abs=1e-25)


def test_exact_host_trajectory_approaches_the_log_one_for_a_large_capillary_length():
    t = np.linspace(0, 200, 5)
    log = migration.trajectory(t, L0=6e-4, h=25e-9, closure="paper", **KW)
    exact = migration.trajectory(t, L0=6e-4, h=25e-9, closure="paper", lc=1.0, Rring=4.0, Hm=1e-3, **KW)
    assert np.allclose(exact.L, log.L, rtol=1e-4)


def test_drag_coefficients():
    assert migration.drag_coefficient("disk", viscosity_ratio=1.0) == pytest.approx(32 / 3)
    assert migration.drag_coefficient("sphere", viscosity_ratio=0.0) == pytest.approx(3 * math.pi)
    with pytest.raises(ValueError, match="shape"):
        migration.drag_coefficient("cube")
    with pytest.raises(ValueError, match="viscosity_ratio"):
        migration.drag_coefficient("disk", viscosity_ratio=-1)


def test_pair_law_and_its_slope():
    kw = {"a": 1e-6, "h1": 50e-9, "h2": 50e-9, "gamma": 0.07, "mu": 1e-3, "Cd": 6 * math.pi}
    tau = np.array([1.0, 10.0, 100.0])
    r = migration.pair_separation(100.0 - tau, tc=100.0, **kw)
    assert np.allclose(np.diff(np.log(r)) / np.diff(np.log(tau)), 1 / 6)
    k = 96 * math.pi * 0.07 * 1e-18 * 2.5e-15 / (6 * math.pi * 1e-3)
    assert np.allclose(r, (6 * k * tau) ** (1 / 6), rtol=1e-13)
    assert migration.pair_contact_time(r[1], **kw) == pytest.approx(10.0)
    with pytest.raises(ValueError, match="attract"):
        migration.pair_separation(0.0, tc=1.0, **{**kw, "h2": -1e-9})


def _noisy(h, noise, seed, closure="paper", n=200, T=300.0):
    path = migration.trajectory(np.linspace(0, T, n), L0=6e-4, h=h, closure=closure, **KW)
    rng = np.random.default_rng(seed)
    return Track(path.t, path.L + rng.normal(0, noise, path.L.size))


@pytest.mark.parametrize("closure", ["paper", "pinned"])
def test_inference_recovers_h_within_its_uncertainty(closure):
    h = 25e-9
    fit = infer(_noisy(h, 0.5e-6, 3, closure), boot=40, **KW)
    value, err = (fit.h_paper, fit.h_paper_err) if closure == "paper" else (fit.h_pinned, fit.h_pinned_err)
    assert abs(value - h) < 4 * err + 2e-3 * h
    assert fit.linearity > 0.99


def test_the_closures_differ_by_about_a_factor_two():
    fit = infer(_noisy(25e-9, 0.0, 0), boot=0, **KW)
    assert fit.h_paper == pytest.approx(25e-9, rel=1e-3)
    assert 0.45 < fit.h_pinned / fit.h_paper < 0.6


def test_loglog_slope_is_a_quarter_for_the_paper_law():
    slope = loglog_slope(_noisy(25e-9, 0.2e-6, 1))
    assert abs(slope.n - 0.25) < 4 * slope.n_err + 1e-3


def _write(tmp_path, text):
    path = tmp_path / "track.csv"
    path.write_text(text)
    return path


GOOD = "t,L\n" + "".join(f"{i},{1e-3 - i * 1e-6}\n" for i in range(10))


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "row 1: no header"),
        ("time,L\n0,1\n", "no column 't'"),
        ("t,z\n0,1\n", "need a column 'L'"),
        (GOOD.replace("3,0.000997\n", "3,abc\n"), "row 5: column 'L' is not a number"),
        (GOOD.replace("3,0.000997\n", "3,\n"), "row 5: column 'L' is empty"),
        (GOOD.replace("3,0.000997\n", "3,nan\n"), "row 5: column 'L' is not finite"),
        (GOOD.replace("4,0.000996\n", "2,0.000996\n"), "row 6: time 2 is before"),
        (GOOD.replace("4,0.000996\n", "3,0.000996\n"), "row 6: time 3 repeats"),
        ("t,L\n0,1\n1,0.9\n", "2 data rows"),
        (GOOD.replace("3,0.000997\n", "3,-1\n"), "row 5: L must be > 0"),
    ],
)
def test_malformed_csv_names_the_row(tmp_path, text, message):
    with pytest.raises(TrackError, match=message):
        read_track(_write(tmp_path, text))


def test_csv_with_positions(tmp_path):
    rows = "t,x,y,frame\n" + "".join(
        f"{i},{1 + 3 * (1 - i / 100)},{2 + 4 * (1 - i / 100)},{i}\n" for i in range(9)
    )
    track = read_track(_write(tmp_path, rows), centre=(1.0, 2.0))
    assert track.L[0] == pytest.approx(5.0) and track.L[-1] == pytest.approx(5 * 0.92)


def test_cli_migrate_and_fit(tmp_path, capsys):
    assert main(["migrate", "--points", "4", "--time", "100", "--plot", str(tmp_path / "m.png")]) == 0
    out = capsys.readouterr().out
    assert "t_s,L_pinned_m,L_paper_m" in out and (tmp_path / "m.png").exists()
    track = _noisy(25e-9, 0.3e-6, 2, n=60)
    path = tmp_path / "t.csv"
    path.write_text("t,L\n" + "".join(f"{a},{b}\n" for a, b in zip(track.t, track.L, strict=True)))
    common = ["--cd", "10", "--mu", "3e-3", "--Rm", "1e-4", "--psi", str(math.degrees(0.28)), "--boot", "10"]
    assert main(["fit", str(path), *common]) == 0
    assert "h_p (paper's closure)" in capsys.readouterr().out
    bad = tmp_path / "bad.csv"
    bad.write_text("t,L\n0,1\n1,x\n")
    assert main(["fit", str(bad)]) == 2
    assert "row 3" in capsys.readouterr().err


def test_energy_scales(session):
    assert units.tension_kT_per_nm2(72.0) == pytest.approx(72e-21 / (units.BOLTZMANN * 298.15))
    kappa = units.chain_rigidity(0.003, 0.070, 2.25e-6) / units.kT() / 1e-6
    assert 5.5e5 < kappa < 6.5e5
    verdicts = {c.printed: c.follows for c in units.claims(session)}
    assert verdicts["microcylinders 7-10 um in diameter: gamma pi a^2 ~ 10^7 kT"] is False
    e = units.particle_energies(a=5e-6, gamma=0.05, h=25e-9, dc0=1e3)
    assert e["coupling (pinned)"] == pytest.approx(2 * e["coupling (paper)"])
