"""The check cache: keyed by the checker's source, corrupt files ignored with one warning,
hits counted, and nothing recalled that the checker would not prove."""

import json
import warnings

import pytest
import sympy as sp

from capsym.engine import Check, Derivation, Session, Symbol, registry

x = sp.Symbol("x", positive=True)


def _prove(session):
    d = Derivation("test.cache", title="t", section="s", label=None, session=session)
    d.step(1 - sp.cos(x), 2 * sp.sin(x / 2) ** 2, rule="half angle")
    return d._steps[-1]


@pytest.mark.parametrize("text", ["[]", "null", "garbage{", '{"k": 1}', '{"k": ["no such kind", ""]}', "7"])
def test_a_corrupt_cache_is_ignored_with_one_warning(tmp_path, text):
    path = tmp_path / "checks.json"
    path.write_text(text)
    with pytest.warns(UserWarning, match="ignoring the check cache") as caught:
        session = Session(path)
    assert len(caught) == 1
    step = _prove(session)
    assert step.check is Check.IDENTITY and not step.cached
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        session.save()  # overwrites the corrupt file without a second warning
    assert isinstance(json.loads(path.read_text()), dict)


def test_hits_are_counted_and_the_key_includes_the_checker(tmp_path, monkeypatch):
    path = tmp_path / "checks.json"
    first = Session(path)
    _prove(first)
    first.save()
    assert (first.proofs, first.hits) == (1, 0)
    second = Session(path)
    assert _prove(second).cached and (second.proofs, second.hits) == (0, 1)
    # another checker (its source changed) does not trust the old entries
    monkeypatch.setattr(registry, "checker_hash", lambda: "another checker")
    third = Session(path)
    assert not _prove(third).cached and (third.proofs, third.hits) == (1, 0)


def test_no_cache_reproves(tmp_path):
    path = tmp_path / "checks.json"
    first = Session(path)
    _prove(first)
    first.save()
    assert not _prove(Session(None)).cached


def test_checker_hash_follows_the_checks_source():
    import hashlib
    from pathlib import Path

    from capsym.engine import checks, quadrature

    registry.checker_hash.cache_clear()
    sources = b"".join(Path(m.__file__).read_bytes() for m in (checks, quadrature))
    assert registry.checker_hash() == hashlib.sha256(sources).hexdigest()


def test_results_are_recalled_only_while_their_sources_are_unchanged(tmp_path, monkeypatch):
    path = tmp_path / "checks.json"
    first = Session(path)
    derived = first.derive("planar.distortion_energy")
    first.save()
    second = Session(path)
    recalled = second.derive("planar.distortion_energy")
    # recalled with the results it uses, none derived again
    assert second.recalled == len(first._results) > 1 and not second._fresh
    assert recalled.rhs == derived.rhs and recalled.steps == derived.steps
    monkeypatch.setattr(registry, "_source_key", lambda module: "the section was edited")
    third = Session(path)
    third.derive("planar.distortion_energy")
    assert third.recalled == 0  # re-derived
    assert Session(None).derive("planar.distortion_energy") is not None  # --no-cache derives


def test_a_corrupt_results_cache_is_ignored_with_one_warning(tmp_path):
    path = tmp_path / "checks.json"
    path.with_name("results.pickle").write_bytes(b"not a pickle")
    with pytest.warns(UserWarning, match="ignoring the results cache") as caught:
        session = Session(path)
    assert len(caught) == 1
    session.derive("planar.distortion_energy")
    assert session.recalled == 0
    session.save()
    assert Session(path).derive("planar.distortion_energy") is not None


def test_the_source_key_covers_the_modules_a_section_imports():
    key = registry._source_key("capsym.sections.planar")
    imported = registry._imports(
        registry.Path(registry.__file__).resolve().parents[1] / "sections" / "planar.py"
    )
    assert any(p.name == "_common.py" for p in imported)
    assert key != registry._source_key("capsym.sections.curved")


def _fake_sections(monkeypatch, sources: dict[str, str], funcs: dict[str, tuple[str, object]]):
    """A registry of ``funcs`` (key -> (module, derivation)), each module's source key the
    text ``sources`` gives it now (a test edits a "module" by changing its entry)."""
    from capsym import sections

    sections.load()  # first: a section imported under the patch would register into it
    table = {}
    for key, (module, func) in funcs.items():
        func.__module__ = module
        table[key] = registry.Entry(key, key, "s", None, func)
    monkeypatch.setattr(registry, "_REGISTRY", table)
    monkeypatch.setattr(registry, "_source_key", lambda module: sources[module])


def _constant(name: str, value: list, uses: str | None = None):
    """A derivation of ``name = value[0]`` (plus what ``uses`` gives, when it uses a result)."""

    def derive(d):
        base = d.use(uses).rhs if uses else 0
        v = d.step(sp.Integer(value[0]) + base + x - x, value[0] + base, rule="the value")
        return d.result(sp.Symbol(name), v, symbols=(), verdict=_not_printed())

    return derive


def _not_printed():
    from capsym.engine import Verdict

    return Verdict.NOT_PRINTED


def test_a_result_is_not_recalled_on_top_of_a_result_derived_again(tmp_path, monkeypatch):
    """t.top uses t.mid, which uses t.base, each by key in a module that does not import the
    other's: editing t.base's module leaves both users' sources unchanged, yet both must be
    derived again, on top of the new value (each stored result records the stamps of what
    it used, and the stamp of a result includes those of what it used)."""
    path = tmp_path / "checks.json"
    sources = {"fake.a": "a, first text", "fake.b": "b", "fake.c": "c"}
    value = [1]
    funcs = {
        "t.base": ("fake.a", _constant("B", value)),
        "t.mid": ("fake.b", _constant("M", [10], uses="t.base")),
        "t.top": ("fake.c", _constant("T", [100], uses="t.mid")),
    }
    _fake_sections(monkeypatch, sources, funcs)
    first = Session(path)
    assert first.derive("t.top").rhs == 111
    first.save()
    sources["fake.a"], value[0] = "a, edited", 2
    edited = Session(path)
    assert edited.derive("t.base").rhs == 2  # its source changed: derived again
    assert edited.derive("t.top").rhs == 112  # not the stored 111
    assert edited.derive("t.mid").rhs == 12 and edited.recalled == 0
    edited.save()
    after = Session(path)
    assert after.derive("t.top").rhs == 112 and after.recalled == 3  # unchanged: all recalled


def test_a_result_derived_again_from_the_same_source_keeps_its_users(tmp_path, monkeypatch):
    """A used result that is derived again from an unchanged source (its stored copy was
    lost) is the same result: what uses it is still recalled."""
    path = tmp_path / "checks.json"
    sources = {"fake.a": "a", "fake.b": "b"}
    funcs = {
        "t.base": ("fake.a", _constant("B", [1])),
        "t.user": ("fake.b", _constant("U", [10], uses="t.base")),
    }
    _fake_sections(monkeypatch, sources, funcs)
    first = Session(path)
    first.derive("t.user")
    first.save()
    again = Session(path)
    del again._stored["t.base"]  # as if it could not be stored
    assert again.derive("t.user").rhs == 11
    assert "t.base" in again._fresh and "t.user" not in again._fresh and again.recalled == 1


def test_an_unevaluated_expression_is_stored_and_recalled_unchanged(tmp_path, monkeypatch):
    """An unevaluated floor comes back from a plain pickle evaluated (as 1); it is stored to
    be unpickled with SymPy's evaluation off, and comes back as it went in."""
    path = tmp_path / "checks.json"

    def rounding(d):
        shown = sp.floor(sp.Rational(29032809987, 16465619974), evaluate=False)
        d.step(shown + sp.cos(x) ** 2, 1 + sp.cos(x) ** 2, rule="the floor of 1.76")
        return d.result(
            sp.Symbol("F"), shown + sp.cos(x) ** 2, symbols=(Symbol(x, "x"),), verdict=_not_printed()
        )

    _fake_sections(monkeypatch, {"fake.a": "a"}, {"t.rounding": ("fake.a", rounding)})
    first = Session(path)
    derived = first.derive("t.rounding")
    assert registry._pickled(derived)[1]  # unpickled with evaluation off
    first.save()
    again = Session(path)
    back = again.derive("t.rounding")
    assert again.recalled == 1 and back.rhs == derived.rhs and back.rhs.has(sp.floor)


def test_a_warm_session_reports_without_unpickling(tmp_path, monkeypatch):
    """What ``capsym check`` reports of a recalled result (its outline) comes without its
    expressions; the result is unpickled when asked for."""
    path = tmp_path / "checks.json"
    funcs = {
        "t.base": ("fake.a", _constant("B", [1])),
        "t.user": ("fake.b", _constant("U", [10], uses="t.base")),
    }
    _fake_sections(monkeypatch, {"fake.a": "a", "fake.b": "b"}, funcs)
    first = Session(path)
    derived = first.derive("t.user")
    first.save()
    again = Session(path)
    assert again.proved("t.user") == first.proved("t.user") and again.recalled == 2 and not again._results
    outline = again.outline("t.user")
    assert (outline.kinds, outline.depends, outline.tie) == (derived.kinds, derived.depends, derived.tie)
    assert again.derive("t.user") == derived and set(again._results) == {"t.user"}
