"""The registry of derivations, and a session that derives them once each.

A session memoises step checks on disk, keyed by the exact relation, the check and the
SymPy version, so a repeated ``capsym check`` re-runs every derivation but skips
re-proving relations it has proved before.  Any change to a step changes its key.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from capsym.engine.checks import Check, Outcome, run_check
from capsym.engine.derivation import Derivation, DerivationFunction
from capsym.engine.results import Result

__all__ = ["Entry", "Session", "default_cache_path", "derivation", "entries"]


@dataclass(frozen=True)
class Entry:
    key: str
    title: str
    section: str
    label: str | None
    func: DerivationFunction
    subsection: str | None = None


_REGISTRY: dict[str, Entry] = {}


def derivation(
    key: str, *, title: str, section: str, subsection: str | None = None, label: str | None = None
):
    """Register ``func(d: Derivation) -> Result`` under the stable name ``key``.

    ``section`` and ``subsection`` are the paper's headings, ``label`` its ``\\label`` of the
    printed equation (None where the paper gives none).
    """

    def register(func: DerivationFunction) -> DerivationFunction:
        if key in _REGISTRY and _REGISTRY[key].func.__qualname__ != func.__qualname__:
            raise ValueError(f"result key {key!r} registered twice")
        _REGISTRY[key] = Entry(key, title, section, label, func, subsection)
        return func

    return register


def entries() -> list[Entry]:
    """Every registered derivation: modules in the paper's order, each in its own order.

    The order does not depend on which module happened to be imported first.
    """
    from capsym import sections

    sections.load()
    rank = {f"capsym.sections.{name}": i for i, name in enumerate(sections.MODULES)}
    listed = list(_REGISTRY.values())
    return sorted(listed, key=lambda e: (rank.get(e.func.__module__, len(rank)), listed.index(e)))


def default_cache_path() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "capsym" / "checks.json"


class Session:
    """Derives results on demand, each once, with an optional on-disk check cache."""

    def __init__(self, cache: Path | None = None):
        self._results: dict[str, Result] = {}
        self._cache_path = cache
        self._cache: dict[str, list[str]] = {}
        if cache is not None and cache.exists():
            try:
                self._cache = json.loads(cache.read_text())
            except (OSError, ValueError):
                self._cache = {}

    def derive(self, key: str) -> Result:
        if key not in self._results:
            registry = {e.key: e for e in entries()}
            if key not in registry:
                raise KeyError(f"no result registered as {key!r}")
            e = registry[key]
            d = Derivation(
                e.key, title=e.title, section=e.section, subsection=e.subsection, label=e.label, session=self
            )
            result = e.func(d)
            if result.key != key:
                raise ValueError(f"derivation {key!r} returned result {result.key!r}")
            self._results[key] = result
        return self._results[key]

    def check(self, check: Check, lhs, rhs, options: dict) -> tuple[Outcome, bool]:
        """Run (or recall) a check; returns the outcome and whether it came from the cache."""
        digest = _digest(check, lhs, rhs, options)
        if digest in self._cache:
            kind, detail = self._cache[digest]
            return Outcome(Check(kind), detail), True
        outcome = run_check(check, lhs, rhs, **options)
        self._cache[digest] = [outcome.check.value, outcome.detail]
        return outcome, False

    def save_if_grown(self) -> None:
        """Save the cache if it holds checks not yet written (cheap to call often)."""
        if len(self._cache) != getattr(self, "_saved", -1):
            self.save()

    def save(self) -> None:
        self._saved = len(self._cache)
        if self._cache_path is None:
            return
        self._cache_path.parent.mkdir(parents=True, exist_ok=True)
        try:  # merge: another session may have written checks meanwhile
            on_disk = json.loads(self._cache_path.read_text())
        except (OSError, ValueError):
            on_disk = {}
        tmp = self._cache_path.with_suffix(".tmp")
        tmp.write_text(json.dumps({**on_disk, **self._cache}, sort_keys=True))
        tmp.replace(self._cache_path)


def _digest(check: Check, lhs, rhs, options: dict) -> str:
    from capsym import __version__

    opts = sorted((k, sp.srepr(v) if isinstance(v, sp.Basic) else repr(v)) for k, v in options.items())
    text = "\n".join([check.value, sp.srepr(lhs), sp.srepr(rhs), repr(opts), sp.__version__, __version__])
    return hashlib.sha256(text.encode()).hexdigest()
