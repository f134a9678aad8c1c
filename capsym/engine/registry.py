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
from capsym.engine.results import PROVING_TIES, TIES, Result, Verdict

__all__ = ["Entry", "Outline", "Session", "default_cache_path", "derivation", "entries"]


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
    return list(_ordered()[0])


#: the registry in order and by key, with the registry's state they were made from
_ORDERED: list = [None, (), {}]


def _ordered() -> tuple[tuple[Entry, ...], dict[str, Entry]]:
    """The entries in order and by key, made again only when the registry changed (a session
    asks for them on every result it recalls)."""
    from capsym import sections

    sections.load()
    state = (id(_REGISTRY), *map(id, _REGISTRY.values()))
    if _ORDERED[0] != state:
        rank = {f"capsym.sections.{name}": i for i, name in enumerate(sections.MODULES)}
        listed = list(_REGISTRY.values())
        order = {e.key: i for i, e in enumerate(listed)}
        listed.sort(key=lambda e: (rank.get(e.func.__module__, len(rank)), order[e.key]))
        _ORDERED[:] = [state, tuple(listed), {e.key: e for e in listed}]
    return _ORDERED[1], _ORDERED[2]


def default_cache_path() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "capsym" / "checks.json"


@dataclass(frozen=True)
class StepOutline:
    """What ``capsym check`` reports of a step: its rule, how it was checked, the detail."""

    rule: str
    check: Check
    detail: str = ""


@dataclass(frozen=True)
class Outline:
    """A result as ``capsym check`` reports it, without its expressions.

    Stored beside each cached result, so that a warm check reports a recalled result without
    unpickling it (SymPy rebuilding every expression); the result itself is unpickled when
    it is asked for (:meth:`Session.derive`).
    """

    key: str
    title: str
    section: str
    subsection: str | None
    label: str | None
    verdict: Verdict
    steps: tuple[StepOutline, ...]
    depends: tuple[str, ...]
    tie: str | None
    reading: str | None
    reading_detail: str
    printed_is_derived: bool

    @classmethod
    def of(cls, r: Result) -> Outline:
        steps = tuple(StepOutline(s.rule, s.check, s.detail) for s in r.steps)
        return cls(
            r.key,
            r.title,
            r.section,
            r.subsection,
            r.label,
            r.verdict,
            steps,
            tuple(r.depends),
            r.tie,
            r.reading,
            r.reading_detail,
            r.printed_is_derived,
        )

    kinds = Result.kinds
    proved = Result.proved


class Session:
    """Derives results on demand, each once, with an optional on-disk check cache.

    With a cache, derived results are kept too (``results.pickle`` beside the checks), each
    stamped with the source of its module and of every capsym module that one imports, the
    engine's source, the versions, and the stamps of the results it used (so a stamp changes
    with anything a result rests on, whether or not its module imports the other's); a
    result is recalled only if its stamp still holds, so a warm ``capsym check`` re-derives
    only what changed.  A recalled result is unpickled only when it is asked for.
    """

    def __init__(self, cache: Path | None = None):
        self._results: dict[str, Result] = {}  # the results of the session, unpickled
        self._outlines: dict[str, Outline] = {}  # every result of the session, unpickled or not
        self._lazy: dict[str, tuple[bytes, bool]] = {}  # recalled, not unpickled yet
        self._blobs: dict[str, tuple[bytes, bool]] = {}  # fresh results pickled already
        self._stamps: dict[str, str] = {}
        self._cache_path = cache
        self._cache: dict[str, list[str]] = _read_cache(cache, warn=True) if cache is not None else {}
        self._stored: dict[str, Stored] = _read_results(cache) if cache is not None else {}
        self.recalled = 0  # results recalled from the results cache
        self._fresh: set[str] = set()  # results derived (not recalled) in this session
        if cache is not None:
            # the sources' keys as the session starts, close to when the modules were imported:
            # a file edited during a long run must not stamp results derived from its old text
            for module in {e.func.__module__ for e in entries()}:
                _source_key(module)
        self._on_disk = frozenset(self._cache)
        self._written = set(self._cache)  # checks the cache file holds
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
        recalled = self.recall(key)
        if recalled is not None:
            return recalled
        stored = self._stored.get(key)
        if stored is not None and stored[0] == _source_key(self._entry(key).func.__module__):
            # its source is unchanged: the results it used may be derived again (their sources
            # changed, or they could not be recalled); if their stamps are those it was stored
            # with, it is recalled on top of them.  Its derivation would derive them anyway.
            for dep in stored[2].depends:
                if dep in _ordered()[1]:
                    self.derive(dep)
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
        self._adopt(key, result, fresh=True)
        return result

    def recall(self, key: str) -> Result | None:
        """The result of ``key`` if this session holds it or it is recalled unchanged from the
        results cache (see :meth:`derive`); None if it would have to be derived."""
        if key in self._results:
            return self._results[key]
        if not self.holds(key):
            return None
        packed = self._lazy.pop(key)
        try:
            result = _unpickle(*packed)
        except Exception as why:  # a damaged entry: derived again
            warnings.warn(f"ignoring the stored result {key}: {why}", stacklevel=2)
            self._outlines.pop(key)
            self._stamps.pop(key, None)
            self._stored.pop(key, None)
            self.recalled -= key not in self._fresh
            return None
        if result.key != key:
            raise ValueError(f"stored result {key!r} holds result {result.key!r}")
        self._results[key] = result
        return result

    def holds(self, key: str) -> bool:
        """Whether ``key`` is in the session, derived or recalled (or can be recalled now,
        which takes it in without unpickling it)."""
        return key in self._outlines or self._accept(key)

    def outline(self, key: str) -> Outline:
        """What ``capsym check`` reports of ``key``; derives it only if it cannot be recalled."""
        if not self.holds(key):
            self.derive(key)
        return self._outlines[key]

    def _adopt(self, key: str, result: Result, *, fresh: bool) -> None:
        self._results[key] = result
        self._outlines[key] = Outline.of(result)
        self._lazy.pop(key, None)
        if fresh:
            self._fresh.add(key)

    def _adopt_pickled(self, key: str, blob: bytes, lenient: bool, outline: Outline, *, fresh: bool) -> None:
        """Take in a result pickled elsewhere (a worker), to be unpickled when asked for."""
        if key in self._outlines:
            return
        self._outlines[key] = outline
        self._lazy[key] = (blob, lenient)
        if fresh:
            self._fresh.add(key)
            self._blobs[key] = (blob, lenient)

    def _entry(self, key: str) -> Entry:
        registry = _ordered()[1]
        if key not in registry:
            raise KeyError(f"no result registered as {key!r}")
        return registry[key]

    def _accept(self, key: str) -> bool:
        """Take in the stored result of ``key`` if its stamp holds: its sources unchanged, and
        every result it used in the session (recalled or derived) with the stamp it had."""
        stored = self._stored.get(key)
        registry = _ordered()[1]
        if stored is None or key not in registry:
            return False
        source, stamp, outline, blob, lenient = stored
        if source != _source_key(registry[key].func.__module__):
            return False
        if not all(self.holds(dep) for dep in outline.depends):
            return False
        used = {dep: self._stamp(dep) for dep in outline.depends}
        if None in used.values() or _chain(key, source, used) != stamp:
            return False  # something it used was derived again from another source
        _require_tie(outline)
        self._outlines[key] = outline
        self._lazy[key] = (blob, lenient)
        self._stamps[key] = stamp
        self.recalled += 1
        return True

    def _stamp(self, key: str) -> str | None:
        """The stamp of a result of the session: its source's key and the stamps of the
        results it used (None if one of those is not in the session)."""
        if key not in self._stamps:
            outline = self._outlines.get(key)
            registry = _ordered()[1]
            if outline is None or key not in registry:
                return None
            used = {dep: self._stamp(dep) for dep in outline.depends}
            if None in used.values():
                return None
            self._stamps[key] = _chain(key, _source_key(registry[key].func.__module__), used)
        return self._stamps[key]

    def proved(self, key: str) -> bool:
        """Whether ``key`` is proved: every step a premise, a definition or a proof, the result
        a side of a checked step (or tied to one by a checked relation, or region by region),
        and every result it uses proved in turn or a definition (a result that restates a
        definition is not proved, but one resting on it is proved relative to it, as on a
        premise)."""
        r = self.outline(key)
        return (
            r.proved
            and r.tie in PROVING_TIES
            and all(self.proved(k) or self.outline(k).tie == "definition" for k in r.depends)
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
        """Save the caches if they hold checks or results not yet written (cheap to call often)."""
        if (len(self._cache), len(self._fresh)) != getattr(self, "_saved", None):
            self.save()

    def save(self) -> None:
        """Write the checks and the fresh results not yet in the cache files (nothing if none)."""
        self._saved = (len(self._cache), len(self._fresh))
        if self._cache_path is None:
            return
        self._cache_path.parent.mkdir(parents=True, exist_ok=True)
        if not self._written.issuperset(self._cache):
            on_disk = _read_cache(self._cache_path, warn=False)  # another session may have written
            tmp = _private(self._cache_path)
            tmp.write_text(json.dumps({**on_disk, **self._cache}, sort_keys=True))
            tmp.replace(self._cache_path)
            self._written.update(self._cache)
        registry = _ordered()[1]
        new = {}
        for k in self._fresh:
            stamp = self._stamp(k)
            if k not in registry or stamp is None or (k in self._stored and self._stored[k][1] == stamp):
                continue
            packed = self._blobs.get(k) or _pickled(self._results[k])
            if packed is None:  # it would not come back as it went in: not cached
                continue
            self._blobs[k] = packed
            new[k] = (_source_key(registry[k].func.__module__), stamp, self._outlines[k], *packed)
        if not new and _IMPORTS_READ.issuperset(_IMPORT_NAMES):
            return
        self._stored.update(new)
        path = _results_path(self._cache_path)
        tmp = _private(path)
        data = {"format": _FORMAT, "imports": dict(_IMPORT_NAMES), "results": self._stored}
        with tmp.open("wb") as f:
            pickle.dump(data, f, protocol=pickle.HIGHEST_PROTOCOL)
        tmp.replace(path)
        _IMPORTS_READ.update(_IMPORT_NAMES)


#: a stored result: its source's key, its stamp, its outline, the pickle and whether it is
#: unpickled with SymPy's evaluation off
Stored = tuple[str, str, Outline, bytes, bool]

#: the layout of results.pickle; a file of another layout is ignored (with a warning)
_FORMAT = 2


def _chain(key: str, source: str, used: dict[str, str]) -> str:
    """A result's stamp: its own source's key and the stamps of the results it used."""
    parts = [key, source, *(f"{dep} {used[dep]}" for dep in sorted(used))]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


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
    """Whether a result comes back from a pickle as it went in (see :func:`_pickled`)."""
    return _pickled(result) is not None


def _pickled(result: Result) -> tuple[bytes, bool] | None:
    """The pickle of a result and whether it is unpickled with SymPy's evaluation off; None
    if it comes back changed either way.

    SymPy rebuilds an expression through its constructors, which evaluate: an unevaluated
    floor(29032809987/16465619974) (a step that shows a rounding) comes back as 1, unless
    it is unpickled with evaluation off (which rebuilds each expression from the arguments
    it had).  A result that would change is not cached, so that a recalled result is always
    the derived one.
    """
    try:
        blob = pickle.dumps(result, protocol=pickle.HIGHEST_PROTOCOL)
    except Exception:  # anything that cannot be pickled is simply not cached
        return None
    for lenient in (False, True):
        try:
            back = _unpickle(blob, lenient)
        except Exception:
            continue
        if _same_result(result, back):
            return blob, lenient
    return None


def _same_result(a: Result, b: Result) -> bool:
    return (
        len(a.steps) == len(b.steps)
        and all(x.lhs == y.lhs and x.rhs == y.rhs for x, y in zip(a.steps, b.steps, strict=True))
        and (a.lhs, a.rhs) == (b.lhs, b.rhs)
    )


def _unpickle(blob: bytes, lenient: bool) -> Result:
    if not lenient:
        return pickle.loads(blob)  # the user's own cache directory, written by save()
    with sp.evaluate(False):
        return pickle.loads(blob)


def _results_path(cache: Path) -> Path:
    return cache.with_name("results.pickle")


def _read_results(cache: Path) -> dict[str, Stored]:
    """The stored results (each still pickled); a file that cannot be read as such is ignored
    (with a warning).  The import names it keeps are taken in."""
    path = _results_path(cache)
    if not path.exists():
        return {}
    try:
        with path.open("rb") as f:
            data = pickle.load(f)  # the user's own cache directory, written by save()
        if not isinstance(data, dict) or data.get("format") != _FORMAT:
            raise ValueError("not a results cache of this version")
        results, imports = data.get("results"), data.get("imports")
        if not isinstance(results, dict) or not isinstance(imports, dict):
            raise ValueError("not a mapping of results")
        for key, v in results.items():
            if not (
                isinstance(v, tuple)
                and len(v) == 5
                and isinstance(v[0], str)
                and isinstance(v[1], str)
                and isinstance(v[2], Outline)
                and v[2].key == key
                and isinstance(v[3], bytes)
                and isinstance(v[4], bool)
            ):
                raise ValueError(f"not a stored result: {key!r}")
        if not all(
            isinstance(k, str) and isinstance(v, tuple) and all(isinstance(n, str) for n in v)
            for k, v in imports.items()
        ):
            raise ValueError("not a mapping of imports")
    except Exception as why:  # unpickling raises many kinds; each means "unusable"
        warnings.warn(f"ignoring the results cache {path}: {why}", stacklevel=3)
        return {}
    for digest, names in imports.items():
        _IMPORT_NAMES.setdefault(digest, names)
    _IMPORTS_READ.update(imports)
    return results


#: the capsym modules each source file names in its imports, by the hash of its content
#: (parsing every section's imports costs a warm check a second; the same text names the
#: same modules, so the names are kept in the results cache, keyed by that hash)
_IMPORT_NAMES: dict[str, tuple[str, ...]] = {}
_IMPORTS_READ: set[str] = set()  # the hashes whose names the results cache holds


@functools.cache
def _source(path: Path) -> tuple[bytes, str]:
    """A source file's bytes and their hash, read once per process."""
    data = path.read_bytes()
    return data, hashlib.sha256(data).hexdigest()


def _import_names(path: Path) -> tuple[str, ...]:
    """The capsym modules a source file names in absolute ``capsym...`` imports."""
    import ast

    data, digest = _source(path)
    if digest not in _IMPORT_NAMES:
        names = []
        for node in ast.walk(ast.parse(data)):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names += [node.module] + [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                names += [a.name for a in node.names]
        _IMPORT_NAMES[digest] = tuple(sorted({n for n in names if n == "capsym" or n.startswith("capsym.")}))
    return _IMPORT_NAMES[digest]


@functools.cache
def _imports(path: Path) -> frozenset[Path]:
    """The capsym modules a source file imports (absolute ``capsym...`` imports)."""
    root = Path(__file__).resolve().parents[1]
    found = set()
    for name in _import_names(path):
        parts = name.split(".")[1:]
        for candidate in (root.joinpath(*parts).with_suffix(".py"), root.joinpath(*parts, "__init__.py")):
            if candidate.exists():
                found.add(candidate)
    return frozenset(found)


def _versions() -> str:
    """SymPy's and capsym's versions, and the LaTeX parser's runtime (the printed forms'
    readings depend on it), found without importing it."""
    from importlib import metadata

    from capsym import __version__

    try:
        antlr = metadata.version("antlr4-python3-runtime")
    except metadata.PackageNotFoundError:
        antlr = "none"
    return f"{sp.__version__}\n{__version__}\n{antlr}"


@functools.cache
def _source_key(module: str) -> str:
    """A hash of a module's source, of every capsym module it imports (transitively), of the
    engine's source and of the versions."""
    root = Path(__file__).resolve().parents[1]
    start = root.joinpath(*module.split(".")[1:]).with_suffix(".py")
    seen, todo = set(), [start, *Path(__file__).resolve().parent.glob("*.py")]
    while todo:
        path = todo.pop()
        if path in seen or not path.exists():
            continue
        seen.add(path)
        todo.extend(_imports(path))
    digest = hashlib.sha256(_versions_once().encode())
    for path in sorted(seen):
        digest.update(str(path.relative_to(root)).encode() + b"\0" + _source(path)[1].encode())
    return digest.hexdigest()


_versions_once = functools.cache(_versions)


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
