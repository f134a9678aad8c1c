"""An unreachable tolerance is decided before any cluster solve, and what it states is honest."""

import importlib

import pytest

from capsym.scene.benchmark import crowd
from capsym.scene.compile import Unreachable

compile_module = importlib.import_module("capsym.scene.compile")


@pytest.fixture
def solves(monkeypatch):
    """Counts the meniscus solver's calls made by the compiler (cluster solves)."""
    count = {"n": 0}
    solve = compile_module.solve

    def counted(*args, **kw):
        count["n"] += 1
        return solve(*args, **kw)

    monkeypatch.setattr(compile_module, "solve", counted)
    return count


def test_unreachable_relative_tolerance_is_decided_before_any_cluster_solve(solves):
    """The 100-disk crowd around a post at 1e-9: the host modes' bound alone leaves ~4e-8 (it
    took 76 cluster solves, 40 s, to say so before)."""
    with pytest.raises(Unreachable, match="every choice tried leaves a bound of at least") as err:
        compile_module.compile(crowd(100), tol=1e-9, relative=True)
    assert solves["n"] == 0
    assert 1e-9 < err.value.relative < 1e-3
    assert f"at least {err.value.relative:.2g} of the energy" in str(err.value)
    assert "the largest part sets what is achievable: the post's log-host modes" in str(err.value)
    # and a tolerance above what is stated may be reached (here it is)
    m = compile_module.compile(crowd(100), tol=30 * err.value.relative, relative=True)
    assert m.error_bound <= 30 * err.value.relative * abs(m.energy())


def test_unreachable_absolute_tolerance_is_decided_before_any_cluster_solve(solves):
    scene = crowd(100)
    with pytest.raises(Unreachable) as err:
        compile_module.compile(scene, tol=1e-9, relative=True)
    solves["n"] = 0
    with pytest.raises(Unreachable, match=r"tol: \S+ J is not reachable: every choice tried") as abs_err:
        compile_module.compile(scene, tol=0.5 * err.value.bound, relative=False)
    assert solves["n"] == 0 and abs_err.value.relative is None


def test_the_floor_stated_is_below_the_bound_of_the_full_attempt(solves, monkeypatch):
    """20 and 100 disks at 1e-9: the floor stated at once is at most the bound that the full
    attempt (second plan, clusters where chosen) ends with, and the full attempt fails too."""
    for n in (20, 100):
        scene = crowd(n)
        monkeypatch.setattr(compile_module, "_EARLY_CHECK", True)
        solves["n"] = 0
        with pytest.raises(Unreachable) as early:
            compile_module.compile(scene, tol=1e-9, relative=True)
        assert solves["n"] == 0
        monkeypatch.setattr(compile_module, "_EARLY_CHECK", False)
        with pytest.raises(Unreachable, match="the error bound achieved is") as late:
            compile_module.compile(scene, tol=1e-9, relative=True)
        assert early.value.bound <= late.value.bound
        assert early.value.relative <= late.value.relative * (1 + 1e-9)
