"""The check cache: keyed by the checker's source, corrupt files ignored with one warning,
hits counted, and nothing recalled that the checker would not prove."""

import json
import warnings

import pytest
import sympy as sp

from capsym.engine import Check, Derivation, Session, registry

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
    assert second.recalled == 1 and recalled.rhs == derived.rhs and recalled.steps == derived.steps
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
