"""The command line: check, list, errata, and the freshness of generated files."""

import json

import pytest

from capsym import codegen, latex
from capsym.cli import main
from capsym.engine import Session, entries
from capsym.engine.registry import _survives_pickling


def test_check_json_lists_every_result(derived, capsys):
    assert main(["check", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {"key", "section", "paper_label", "verdict", "steps", "seconds"} <= set(rows[0])
    by_key = {r["key"]: r for r in rows}
    assert by_key["planar.distortion_energy"]["paper_label"] == "p2"
    assert by_key["planar.wetted_area"]["verdict"] == "typo"
    assert all(r["steps"] > 0 for r in rows)
    assert all(sum(r["kinds"].values()) == r["steps"] for r in rows)  # steps of each kind
    assert all(r["proved"] is False for r in rows if "computed by SymPy" in r["kinds"])
    assert any(r["proved"] for r in rows)


def test_check_table_and_progress(derived, capsys):
    assert main(["check"]) == 0
    out = capsys.readouterr()
    assert "planar.trapping_energy" in out.out and "verdict" in out.out
    assert "ok (" in out.err
    kept = sum(_survives_pickling(derived.derive(e.key)) for e in entries())  # the rest is re-derived
    assert f"{kept} results recalled unchanged" in out.out and kept >= 0.9 * len(entries())
    assert "printed forms read by the LaTeX parser" in out.out  # the test extra has antlr


def test_check_says_why_printed_forms_were_not_read(derived, monkeypatch, capsys):
    """Without antlr (a bare install) the check says the parser is missing, not that
    every printed form "could not be parsed" (on a few planar results with printed forms,
    derived again without the parser)."""
    from capsym.engine import printed, registry

    keep = [e.key for e in entries() if e.key.startswith("planar.") and not derived.derive(e.key).depends]
    keep = [k for k in keep if derived.derive(k).printed_tex][:2]
    monkeypatch.setattr(registry, "_REGISTRY", {k: registry._REGISTRY[k] for k in keep})
    monkeypatch.setattr(printed, "_parser", lambda: None)
    assert main(["check", "--no-cache"]) == 0
    out = capsys.readouterr().out
    assert "printed forms not read: SymPy's LaTeX parser needs antlr4-python3-runtime" in out
    assert "could not be parsed" not in out


def test_no_cache_rederives_and_reproves(derived, monkeypatch, capsys):
    """--no-cache ignores both caches: every check is run again and nothing is recalled (on a
    few planar results, so that the run does not derive all of them a second time)."""
    from capsym.engine import registry

    keep = [e.key for e in entries() if e.key.startswith("planar.") and not derived.derive(e.key).depends][:3]
    monkeypatch.setattr(registry, "_REGISTRY", {k: registry._REGISTRY[k] for k in keep})
    assert main(["check", "--no-cache"]) == 0
    out = capsys.readouterr().out
    assert "0 from the cache" in out and "0 results recalled" in out
    assert main(["check"]) == 0  # the same results with the caches: all recalled
    assert "3 results recalled" in capsys.readouterr().out


def test_errata_json(derived, capsys):
    assert main(["errata", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {"key", "paper_label", "printed", "derived", "verdict", "reason"} <= set(rows[0])
    assert {r["verdict"] for r in rows} <= {"typo", "convention", "underspecified", "subtle"}
    assert any(r["key"] == "planar.pinned_trapping_energy" and r["paper_label"] == "p1" for r in rows)


def test_list(capsys):
    assert main(["list"]) == 0
    assert "planar.pinned_hole" in capsys.readouterr().out


def test_a_failing_step_makes_check_exit_nonzero(derived, monkeypatch, capsys):
    import sympy as sp

    from capsym.engine import registry

    def broken(d):
        d.step(sp.Integer(1), sp.Integer(2), rule="one is two")

    monkeypatch.setitem(
        registry._REGISTRY, "test.broken", registry.Entry("test.broken", "broken", "s", None, broken)
    )
    assert main(["check"]) == 1  # the broken step is never cached
    assert "one is two" in capsys.readouterr().err


def test_generated_numeric_modules_are_fresh(derived):
    assert codegen.stale(derived) == [], "run `capsym codegen` and commit"


def test_generated_latex_is_fresh_and_deterministic(derived, check_cache):
    assert latex.stale(session=derived) == [], "run `capsym latex` and commit"
    derived.save()
    # a second, independent session renders the same files (each rendering is compared
    # with the committed copy, so the two are equal to each other)
    assert latex.stale(session=Session(check_cache)) == []


@pytest.mark.parametrize("cmd", [["latex", "--check"], ["codegen", "--check"]])
def test_check_flags_pass_on_a_fresh_tree(derived, cmd, monkeypatch, tmp_path):
    monkeypatch.chdir(tmp_path)  # the generated files are found from the package, not the working directory
    assert main(cmd) == 0


def test_check_imports_neither_the_scene_solver_nor_the_benchmarks():
    """The parser of ``capsym check`` lists the scene and bench commands without importing
    them (the meniscus solver, SciPy, the benchmarks' NumPy: a second of a warm check)."""
    import subprocess
    import sys

    code = (
        "import sys; from capsym.cli import _parser; _parser('check').parse_args(['check']); "
        "print(*(m in sys.modules for m in ('capsym.scene', 'capsym.bench', 'scipy')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.split() == ["False", "False", "False"]


def test_the_lean_parser_lists_the_commands_of_the_full_one():
    from capsym.cli import _parser

    def commands(parser):
        (group,) = [a for a in parser._actions if a.dest == "command"]
        return [(a.dest, a.help) for a in group._choices_actions]

    assert commands(_parser("check")) == commands(_parser()) and len(commands(_parser())) == 9
