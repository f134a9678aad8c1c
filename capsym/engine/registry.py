"""The registry of derivations, and a session that derives them once each.

A session memoises step checks on disk, keyed by the exact relation, the check, the SymPy
version and a hash of the checker's own source, so a repeated ``capsym check`` re-runs
every derivation but skips re-proving relations it has proved before.  Any change to a
step, or to how steps are checked, changes its key.  A cache file that cannot be read as
such is ignored, with one warning.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import pickle
import warnings
from dataclasses import dataclass
from pathlib import Path

import sympy as sp

from capsym.engine.checks import Check, Outcome, run_check
from capsym.engine.derivation import Derivation, DerivationFunction, VerdictError
from capsym.engine.results import PROVING_TIES, TIES, Result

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
    order = {e.key: i for i, e in enumerate(listed)}
    return sorted(listed, key=lambda e: (rank.get(e.func.__module__, len(rank)), order[e.key]))


def default_cache_path() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "capsym" / "checks.json"


class Session:
    """Derives results on demand, each once, with an optional on-disk check cache.

    With a cache, derived results are kept too (``results.pickle`` beside the checks), each
    keyed by the source of its module and of every capsym module that one imports, the
    engine's source and the versions; a result is recalled only if its key and those of
    every result it uses still hold, so a warm ``capsym check`` re-derives only what changed.
    """

    def __init__(self, cache: Path | None = None):
        self._results: dict[str, Result] = {}
        self._cache_path = cache
        self._cache: dict[str, list[str]] = _read_cache(cache, warn=True) if cache is not None else {}
        self._stored: dict[str, tuple[str, Result]] = _read_results(cache) if cache is not None else {}
        self.recalled = 0  # results recalled from the results cache
        self._fresh: set[str] = set()  # results derived (not recalled) in this session
        self._survivors: set[str] = set()  # fresh results already known to survive their pickle
        if cache is not None:
            # the sources' keys as the session starts, close to when the modules were imported:
            # a file edited during a long run must not stamp results derived from its old text
            for module in {e.func.__module__ for e in entries()}:
                _source_key(module)
        self._on_disk = frozenset(self._cache)
        self.hits = 0  # checks recalled from the cache file
        self.repeats = 0  # checks recalled from earlier in this session
        self.proofs = 0  # checks run

    @classmethod
    def cached(cls) -> Session:
        """A session on the caches ``capsym check`` keeps (the user's cache directory): a
        result whose sources are unchanged is recalled as derived, not proved again; what it
        derives is saved when the process ends.  ``Session()`` has no cache and proves all."""
        import atexit

        session = cls(default_cache_path())
        atexit.register(session.save_if_grown)
        return session

    def derive(self, key: str) -> Result:
        if key not in self._results:
            recalled = self.recall(key)
            if recalled is not None:
                return recalled
            e = self._entry(key)
            d = Derivation(
                e.key, title=e.title, section=e.section, subsection=e.subsection, label=e.label, session=self
            )
            result = e.func(d)
            if result.key != key:
                raise ValueError(f"derivation {key!r} returned result {result.key!r}")
            _require_tie(result)
            self._results[key] = result
            self._fresh.add(key)
        return self._results[key]

    def recall(self, key: str) -> Result | None:
        """The result of ``key`` if this session holds it or it is recalled unchanged from the
        results cache (see :meth:`derive`); None if it would have to be derived."""
        if key in self._results:
            return self._results[key]
        stored = self._recall(key, self._entry(key))
        if stored is None:
            return None
        _require_tie(stored)
        self._results[key] = stored
        self.recalled += 1
        return stored

    def _entry(self, key: str) -> Entry:
        registry = {e.key: e for e in entries()}
        if key not in registry:
            raise KeyError(f"no result registered as {key!r}")
        return registry[key]

    def _recall(self, key: str, entry: Entry) -> Result | None:
        """The stored result of ``key`` if its sources and those of what it uses are unchanged."""
        if key not in self._stored or self._stored[key][0] != _source_key(entry.func.__module__):
            return None
        result = self._stored[key][1]
        registry = {e.key: e for e in entries()}
        for dep in result.depends:  # each used result must still hold, and is recalled with it
            if dep not in registry or (dep not in self._results and self._recall(dep, registry[dep]) is None):
                return None
        return result

    def proved(self, key: str) -> bool:
        """Whether ``key`` is proved: every step a premise, a definition or a proof, the result
        a side of a checked step (or tied to one by a checked relation, or region by region),
        and every result it uses proved in turn or a definition (a result that restates a
        definition is not proved, but one resting on it is proved relative to it, as on a
        premise)."""
        r = self.derive(key)
        return (
            r.proved
            and r.tie in PROVING_TIES
            and all(self.proved(k) or self.derive(k).tie == "definition" for k in r.depends)
        )

    def check(self, check: Check, lhs, rhs, options: dict) -> tuple[Outcome, bool]:
        """Run (or recall) a check; returns the outcome and whether it came from the cache."""
        digest = _digest(check, lhs, rhs, options)
        if digest in self._cache:
            kind, detail = self._cache[digest]
            if digest in self._on_disk:
                self.hits += 1
            else:
                self.repeats += 1
            return Outcome(Check(kind), detail), True
        outcome = run_check(check, lhs, rhs, **options)
        self.proofs += 1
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
        on_disk = _read_cache(self._cache_path, warn=False)  # another session may have written
        tmp = _private(self._cache_path)
        tmp.write_text(json.dumps({**on_disk, **self._cache}, sort_keys=True))
        tmp.replace(self._cache_path)
        registry = {e.key: e for e in entries()}
        stored = {  # a recalled result is stored already, and survived its pickle
            k: (_source_key(registry[k].func.__module__), r)
            for k, r in self._results.items()
            if k in registry and k in self._fresh and (k in self._survivors or _survives_pickling(r))
        }
        path = _results_path(self._cache_path)
        tmp = _private(path)
        with tmp.open("wb") as f:
            pickle.dump({**self._stored, **stored}, f, protocol=pickle.HIGHEST_PROTOCOL)
        tmp.replace(path)


def _private(path: Path) -> Path:
    """A temporary name beside ``path`` that no other process writes (sessions in several
    processes, say the workers of a parallel test run, may save at once): each writes its
    own file and renames it into place, which is atomic."""
    return path.with_name(f"{path.name}.{os.getpid()}.tmp")


def _require_tie(result: Result) -> None:
    """A registered result must be a side of a checked step or follow from one by a checked
    relation; the results listed in ``capsym.sections.UNTIED`` are the known exceptions,
    reported by ``capsym check``, and a listed result that is now tied must leave the list."""
    from capsym.sections import UNTIED

    tied = result.tie in TIES
    if not tied and result.key not in UNTIED:
        raise VerdictError(
            f"{result.key}: the result is neither a side of a checked step nor follows from one by a "
            "checked relation (end the derivation with a step whose side it is)"
        )
    if tied and result.key in UNTIED:
        raise VerdictError(f"{result.key} is tied to its steps now: remove it from capsym.sections.UNTIED")


def _survives_pickling(result: Result) -> bool:
    """Whether a result comes back from a pickle as it went in.

    SymPy rebuilds an expression through its constructors, which evaluate: an unevaluated
    floor(29032809987/16465619974) (a step that shows a rounding) comes back as 1.  A result
    that would change is not cached, so that a recalled result is always the derived one.
    """
    try:
        back = pickle.loads(pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL))
    except Exception:  # anything that cannot be pickled is simply not cached
        return False
    return all(a.lhs == b.lhs and a.rhs == b.rhs for a, b in zip(result.steps, back.steps, strict=True)) and (
        result.lhs,
        result.rhs,
    ) == (back.lhs, back.rhs)


def _results_path(cache: Path) -> Path:
    return cache.with_name("results.pickle")


def _read_results(cache: Path) -> dict[str, tuple[str, Result]]:
    """The stored results; a file that cannot be read as such is ignored (with a warning)."""
    path = _results_path(cache)
    if not path.exists():
        return {}
    try:
        with path.open("rb") as f:
            data = pickle.load(f)  # the user's own cache directory, written by save()
        if not isinstance(data, dict) or not all(
            isinstance(v, tuple) and len(v) == 2 and isinstance(v[1], Result) for v in data.values()
        ):
            raise ValueError("not a mapping of results")
    except Exception as why:  # unpickling raises many kinds; each means "unusable"
        warnings.warn(f"ignoring the results cache {path}: {why}", stacklevel=3)
        return {}
    return data


@functools.cache
def _imports(path: Path) -> frozenset[Path]:
    """The capsym modules a source file imports (absolute ``capsym...`` imports)."""
    import ast

    root = Path(__file__).resolve().parents[1]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names = []
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        for name in names:
            if name == "capsym" or name.startswith("capsym."):
                parts = name.split(".")[1:]
                for candidate in (
                    root.joinpath(*parts).with_suffix(".py"),
                    root.joinpath(*parts, "__init__.py"),
                ):
                    if candidate.exists():
                        found.add(candidate)
    return frozenset(found)


@functools.cache
def _source_key(module: str) -> str:
    """A hash of a module's source, of every capsym module it imports (transitively), of the
    engine's source and of the versions."""
    from capsym import __version__

    root = Path(__file__).resolve().parents[1]
    start = root.joinpath(*module.split(".")[1:]).with_suffix(".py")
    seen, todo = set(), [start, *Path(__file__).resolve().parent.glob("*.py")]
    while todo:
        path = todo.pop()
        if path in seen or not path.exists():
            continue
        seen.add(path)
        todo.extend(_imports(path))
    digest = hashlib.sha256(f"{sp.__version__}\n{__version__}".encode())
    for path in sorted(seen):
        digest.update(str(path.relative_to(root)).encode() + b"\0" + path.read_bytes())
    return digest.hexdigest()


def _valid_entry(key, value) -> bool:
    kinds = {c.value for c in Check}
    return (
        isinstance(key, str)
        and isinstance(value, list)
        and len(value) == 2
        and value[0] in kinds
        and isinstance(value[1], str)
    )


def _read_cache(path: Path, *, warn: bool) -> dict[str, list[str]]:
    """The cache's entries; a file that is not a mapping of valid entries is ignored whole."""
    if not path.exists():
        return {}
    try:
        data = json.loads(path.read_text())
        if not isinstance(data, dict) or not all(_valid_entry(k, v) for k, v in data.items()):
            raise ValueError("not a mapping of checks")
    except (OSError, ValueError) as why:
        if warn:
            warnings.warn(f"ignoring the check cache {path}: {why}", stacklevel=3)
        return {}
    return data


@functools.cache
def checker_hash() -> str:
    """A hash of the source of the modules that decide whether a step checks."""
    from capsym.engine import checks, quadrature

    return hashlib.sha256(b"".join(Path(m.__file__).read_bytes() for m in (checks, quadrature))).hexdigest()


def _digest(check: Check, lhs, rhs, options: dict) -> str:
    from capsym import __version__

    opts = sorted((k, sp.srepr(v) if isinstance(v, sp.Basic) else repr(v)) for k, v in options.items())
    fields = [
        check.value,
        sp.srepr(lhs),
        sp.srepr(rhs),
        repr(opts),
        sp.__version__,
        __version__,
        checker_hash(),
    ]
    return hashlib.sha256("\n".join(fields).encode()).hexdigest()
