"""Deriving in worker processes: each result once, the same results, failures reported."""

import os
import pickle

import sympy as sp

from capsym import sections
from capsym.engine import Check, Session, Symbol, Verdict, parallel, registry
from capsym.engine.parallel import derive_many, parallel_available

x = sp.Symbol("x", positive=True)


class Shown(sp.Function):
    """A function whose expressions cannot be pickled."""

    def __reduce_ex__(self, protocol):
        raise pickle.PicklingError("Shown is not pickled")


def _registry(monkeypatch, log):
    """Six derivations: a chain of uses, one used by two others, one failing, one that cannot
    be pickled (an expression of a class defined in the derivation) and one that uses the
    failing one."""

    def note(d):
        with log.open("a") as f:  # appended by whichever process derives it
            f.write(f"{d.key} {os.getpid()}\n")

    def base(d):
        note(d)
        d.step(sp.sin(x) ** 2 + sp.cos(x) ** 2, 1, rule="Pythagoras")
        return d.result(sp.Symbol("B"), sp.Integer(1), symbols=(), verdict=_not_printed())

    def square(d):
        note(d)
        b = d.use("t.base").rhs
        value = d.step(sp.Integral(2 * x * b, (x, 0, 1)), 1, rule="int 2x", by=Check.INTEGRAL)
        return d.result(sp.Symbol("S"), value, symbols=(), verdict=_not_printed())

    def chain(d):
        note(d)
        s = d.use("t.square").rhs
        b = d.use("t.base").rhs
        value = d.step(sp.expand((s + b) ** 2), 4, rule="(1 + 1)^2")
        return d.result(sp.Symbol("C"), value, symbols=(), verdict=_not_printed())

    def broken(d):
        note(d)
        d.step(sp.Integer(1), sp.Integer(2), rule="one is two")

    def uses_broken(d):
        note(d)
        d.use("t.broken")

    def local(d):
        note(d)
        value = d.step(Shown(x) + sp.cos(x) ** 2 + sp.sin(x) ** 2, Shown(x) + 1, rule="Pythagoras")
        return d.result(sp.Symbol("F"), value, symbols=(Symbol(x, "x"),), verdict=_not_printed())

    funcs = {
        "t.chain": chain,  # first, so that a worker needs what the other is deriving
        "t.base": base,
        "t.square": square,
        "t.broken": broken,
        "t.uses_broken": uses_broken,
        "t.local": local,
    }
    table = {k: registry.Entry(k, k, "s", None, f) for k, f in funcs.items()}
    sections.load()  # first: a section imported under the patch would register into it
    monkeypatch.setattr(registry, "_REGISTRY", table)
    monkeypatch.setattr(parallel, "MIN_PARALLEL", 2)  # the workers, for so few results
    return list(funcs)


def _not_printed():
    return Verdict.NOT_PRINTED


def _derive(jobs, monkeypatch, tmp_path, name):
    log = tmp_path / f"{name}.log"
    keys = _registry(monkeypatch, log)
    session = Session(tmp_path / name / "checks.json")
    seen = []
    seconds, failures = derive_many(session, keys, jobs=jobs, progress=lambda k, s, e: seen.append(k))
    lines = [line.split() for line in log.read_text().splitlines()] if log.exists() else []
    return session, keys, seconds, failures, seen, [k for k, _ in lines], {int(p) for _, p in lines}


def test_workers_derive_each_result_once_and_agree_with_one_process(monkeypatch, tmp_path):
    assert parallel_available()  # Linux: CI must run the parallel path
    one, keys, _, failed_one, _, _, pids = _derive(1, monkeypatch, tmp_path, "one")
    assert pids == {os.getpid()}
    two, _, seconds, failed_two, seen, derived, pids = _derive(2, monkeypatch, tmp_path, "two")
    assert len(pids - {os.getpid()}) == 2  # both workers derived
    assert sorted(seen) == sorted(keys) and set(seconds) == set(keys)  # each reported once
    ok = [k for k in keys if "broken" not in k]
    for k in ok:
        a, b = one.derive(k), two.derive(k)
        assert (a.lhs, a.rhs, a.depends) == (b.lhs, b.rhs, b.depends)
        assert [(s.lhs, s.rhs, s.check) for s in a.steps] == [(s.lhs, s.rhs, s.check) for s in b.steps]
    assert set(failed_one) == set(failed_two) == {"t.broken", "t.uses_broken"}
    assert "one is two" in failed_two["t.uses_broken"]
    # the results that pickle derived once each; the unpicklable one derived again by the session
    # itself (with its check recalled from the worker's); the broken one in each user
    assert sorted(k for k in derived if k not in ("t.broken", "t.local")) == sorted(
        ["t.base", "t.square", "t.chain", "t.uses_broken"]
    )
    assert derived.count("t.local") == 2 and 1 <= derived.count("t.broken") <= 2
    assert two.proofs == one.proofs  # every check run once across the workers
    two.save()
    back = Session(tmp_path / "two" / "checks.json")
    assert back.recall("t.chain") is not None and back.recall("t.local") is None


def test_workers_recall_what_is_cached(monkeypatch, tmp_path):
    first, keys, *_ = _derive(2, monkeypatch, tmp_path, "warm")
    first.save()
    again = Session(tmp_path / "warm" / "checks.json")
    _, failures = derive_many(again, keys, jobs=2)
    assert again.recalled == 3 and set(failures) == {"t.broken", "t.uses_broken"}
    assert again.proofs == 0 and again.hits >= 1  # the unpicklable one's check comes from the cache
