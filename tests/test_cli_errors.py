"""The command line's error boundary: one line on stderr, exit 2 for bad input or usage,
no traceback, for every command, malformed arguments and malformed files."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from capsym import migration
from capsym.cli import main

KW = {"a": 5e-6, "h": 25e-9, "Rm": 1e-4, "psi": 0.28, "gamma": 0.05, "mu": 3e-3, "Cd": 10.0}


def _one_line_error(capsys, code):
    err = capsys.readouterr().err
    assert code == 2, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1, err
    assert "Traceback" not in err
    return lines[0]


@pytest.fixture(scope="module")
def good_track(tmp_path_factory):
    path = migration.trajectory(np.linspace(0, 300, 60), L0=6e-4, closure="paper", **KW)
    L = path.L + np.random.default_rng(2).normal(0, 0.3e-6, path.L.size)
    file = tmp_path_factory.mktemp("tracks") / "good.csv"
    file.write_text("t,L\n" + "".join(f"{float(a)!r},{float(b)!r}\n" for a, b in zip(path.t, L, strict=True)))
    return file


FIT = ["--cd", "10", "--mu", "3e-3", "--Rm", "1e-4", "--psi", str(math.degrees(0.28)), "--boot", "5"]


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ([], "required: command"),
        (["nosuch"], "invalid choice"),
        (["bench", "nothing"], "invalid choice"),
        (["bench", "--points", "0"], "--points: must be >= 1"),
        (["latex", "--bogus"], "unrecognized arguments"),
        (["check", "--bogus"], "unrecognized arguments"),
        (["migrate", "--mu", "0"], "--mu: must be > 0"),
        (["migrate", "--mu", "-1"], "--mu: must be > 0"),
        (["migrate", "--a", "nan"], "--a: must be finite"),
        (["migrate", "--L0", "inf"], "--L0: must be finite"),
        (["migrate", "--L0", "abc"], "--L0: not a number"),
        (["migrate", "--points", "1"], "--points: must be >= 2"),
        (["migrate", "--points", "2.5"], "--points: not an integer"),
        (["migrate", "--psi", "90"], "--psi must be strictly between"),
        (["migrate", "--lc", "2e-3"], "--lc needs --Rring"),
        (["migrate", "--L0", "1e-5"], "L0 must exceed L_stop"),
        (["migrate", "--plot", "/nonexistent-folder/m.png"], "does not exist"),
        (["migrate", "--plot", "m.notaformat"], "unknown figure format"),
        (["fit"], "required: track"),
        (["fit", "missing.csv"], "No such file"),
        (["fit", "."], "is a folder"),
        (["fit", "x.csv", "--boot", "-1"], "--boot: must be >= 0"),
    ],
)
def test_bad_usage_is_one_line_and_exit_2(argv, message, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    line = _one_line_error(capsys, main(argv))
    assert message in line


def test_a_plot_in_a_missing_folder_fails_before_the_work(good_track, capsys):
    line = _one_line_error(capsys, main(["fit", str(good_track), *FIT, "--plot", "/no/such/folder/f.png"]))
    assert "--plot" in line and "does not exist" in line


@pytest.mark.parametrize(
    ("content", "message"),
    [
        (b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR", "binary file"),
        ("t,L\n0,1\n1,0.9 \xb5m\n".encode("latin-1"), "not UTF-8 text"),
        (b"", "no header"),
        (b"t,L\n0,1\n", "data rows"),
        (b'"t,L\n0,1', "row"),
    ],
)
def test_malformed_files_are_one_line(content, message, tmp_path, capsys):
    path = tmp_path / "bad.csv"
    path.write_bytes(content)
    line = _one_line_error(capsys, main(["fit", str(path), *FIT]))
    assert message in line


def test_utf8_with_a_byte_order_mark_is_read(good_track, tmp_path, capsys):
    path = tmp_path / "bom.csv"
    path.write_bytes(b"\xef\xbb\xbf" + good_track.read_bytes())
    assert main(["fit", str(path), *FIT]) == 0
    assert "h_p (paper's closure)" in capsys.readouterr().out


def test_a_constant_track_is_one_line(tmp_path, capsys):
    path = tmp_path / "flat.csv"
    path.write_text("t,L\n" + "".join(f"{i},5e-4\n" for i in range(20)))
    assert "does not change" in _one_line_error(capsys, main(["fit", str(path), *FIT]))


def test_a_stalling_migration_stops_early_and_says_so(capsys):
    assert main(["migrate", "--time", "1e4", "--points", "5"]) == 0
    out = capsys.readouterr().out
    assert "stalled at" in out


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(st.binary(max_size=400))
def test_fuzz_fit_with_arbitrary_bytes(tmp_path, capsys, content):
    path = tmp_path / "fuzz.csv"
    path.write_bytes(content)
    code = main(["fit", str(path), *FIT])
    if code != 0:
        _one_line_error(capsys, code)
    capsys.readouterr()


CELL = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.sampled_from(["", " ", "x", "1e999", "-0", "0", "nan", '"', "1,2", "\t", "\u00b5"]),
    st.integers(-5, 100).map(str),
)


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(
    st.sampled_from(["t,L", "t,x,y", "L,t", "t", "t,L,frame", "time,L"]),
    st.lists(st.lists(CELL, min_size=0, max_size=4), min_size=0, max_size=30),
)
def test_fuzz_fit_with_malformed_csv(tmp_path, capsys, header, rows):
    path = tmp_path / "fuzz.csv"
    path.write_text(header + "\n" + "".join(",".join(r) + "\n" for r in rows), encoding="utf-8")
    code = main(["fit", str(path), *FIT])
    if code != 0:
        _one_line_error(capsys, code)
    capsys.readouterr()


TOKENS = st.sampled_from(
    [
        "--a",
        "--gamma",
        "--mu",
        "--cd",
        "--Rm",
        "--psi",
        "--lc",
        "--Rring",
        "--Hm",
        "--L0",
        "--h",
        "--viscosity-ratio",
    ]
)
VALUES = st.sampled_from(
    ["0", "-1", "nan", "inf", "-inf", "1e999", "abc", "", "1e-300", "1e300", "89.999", "5e-4"]
)


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
)
@given(st.lists(st.tuples(TOKENS, VALUES), min_size=1, max_size=4))
def test_fuzz_migrate_options(capsys, options):
    argv = ["migrate", "--time", "1", "--points", "3"]
    for option, value in options:
        argv += [option, value] if value else [option]
    code = main(argv)
    if code != 0:
        _one_line_error(capsys, code)
    capsys.readouterr()
