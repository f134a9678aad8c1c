"""Deriving many results at once, in worker processes that share what they derive.

``capsym check`` derives 173 results, most of them independent of each other; on a machine
with several cores the cold check runs them in ``jobs`` worker processes forked from the
session (so each starts with every result and check the session already holds).  The
session's process hands out results in registry order and passes on, with each task, the
results and checks the other workers have derived since.  A worker that needs a result it
lacks asks for it: it receives it if it is derived, waits for it if another worker is
deriving it, and otherwise derives it itself; so no result is derived twice, and every
step is checked exactly as in one process.

A result that would not come back from a pickle as it went in (see
``registry._survives_pickling``) is derived again by the session itself, with its checks
recalled from the workers' ones.  Where ``fork`` is not available, or with ``jobs=1``,
everything is derived in the session's own process.
"""

from __future__ import annotations

import ast
import inspect
import itertools
import multiprocessing
import sys
import textwrap
import time
import traceback
from collections.abc import Callable, Iterable
from multiprocessing.connection import wait

from capsym.engine.derivation import StepError, VerdictError
from capsym.engine.registry import Session, _pickled, entries

__all__ = ["derive_many", "parallel_available"]

#: called as each result is done: key, seconds, and the failure's message (None if it held)
Progress = Callable[[str, float, str | None], None]

_COUNTERS = ("hits", "repeats", "proofs", "recalled")

#: fewer results left to derive than this are derived in the session's own process: a warm
#: check leaves a handful, mostly results a pickle cannot carry back from a worker, and
#: forking would cost more than it saves
MIN_PARALLEL = 8


def parallel_available() -> bool:
    """Whether workers can be forked here (POSIX: Linux and the BSDs; not Windows)."""
    return "fork" in multiprocessing.get_all_start_methods()


def derive_many(
    session: Session, keys: Iterable[str], *, jobs: int = 1, progress: Progress | None = None
) -> tuple[dict[str, float], dict[str, str]]:
    """Derive every result of ``keys`` in ``session``, in up to ``jobs`` worker processes.

    Returns the seconds each result took to derive (0 for one recalled from the results
    cache) and the message of each that failed (a :class:`StepError` or
    :class:`VerdictError`).  Results recalled unchanged are recalled here, in this process;
    only the rest go to the workers, and only if there are :data:`MIN_PARALLEL` of them.
    """
    keys = list(dict.fromkeys(keys))
    seconds: dict[str, float] = {}
    failures: dict[str, str] = {}
    todo = []
    for key in keys:
        start = time.perf_counter()
        try:
            recalled = session.holds(key)  # unpickled only when asked for
        except (StepError, VerdictError) as err:
            _note(progress, failures, seconds, key, time.perf_counter() - start, str(err))
            continue
        if not recalled:
            todo.append(key)
        else:
            _note(progress, failures, seconds, key, time.perf_counter() - start, None)
    jobs = min(jobs, len(todo))
    took: dict[str, float] = {}  # what the workers took for the results derived again here
    if jobs >= 2 and len(todo) >= MIN_PARALLEL and parallel_available():
        _Pool(session, jobs, progress, seconds, failures, took).run(todo)
    for key in todo:  # in one process, or what the workers could not hand over
        if key in seconds:
            continue
        start = time.perf_counter()
        try:
            session.derive(key)
        except (StepError, VerdictError) as err:
            _note(progress, failures, seconds, key, time.perf_counter() - start, str(err))
            continue
        _note(progress, failures, seconds, key, took.get(key, time.perf_counter() - start), None)
    return seconds, failures


def _note(progress, failures, seconds, key, took, error) -> None:
    seconds[key] = took
    if error is not None:
        failures[key] = error
    if progress is not None:
        progress(key, took, error)


class _Pool:
    """The session's side: hands out keys, answers the workers' requests, merges their work."""

    def __init__(self, session: Session, jobs: int, progress, seconds, failures, took):
        self.session, self.jobs, self.progress = session, jobs, progress
        self.seconds, self.failures, self.took = seconds, failures, took
        self.log: list[
            tuple
        ] = []  # what the workers derived, in order: ("result", key, blob) or ("checks", dict)
        self.sent: dict[int, int] = {}  # per worker, how much of the log it has
        self.state: dict[str, str] = {}  # key -> "running", "done", "local" (derive here) or "failed"
        self.waiting: dict[str, list[int]] = {}  # key -> workers waiting for it

    def run(self, todo: list[str]) -> None:
        context = multiprocessing.get_context("fork")
        uses = static_uses()
        pending = _by_dependents(todo, uses)
        conns, procs = {}, []
        try:
            for w in range(self.jobs):
                mine, theirs = context.Pipe()
                proc = context.Process(target=_worker, args=(theirs, self.session), daemon=True)
                proc.start()
                theirs.close()
                conns[w], self.sent[w] = mine, len(self.log)
                procs.append(proc)
            idle = list(conns)
            while conns:
                for w in idle:
                    pending = [k for k in pending if k not in self.state]
                    # first a result whose known uses are all derived, so that few workers wait
                    key = next((k for k in pending if self._ready(k, uses)), pending[0] if pending else None)
                    if key is None:
                        conns.pop(w).send(("stop",))
                        continue
                    self.state[key] = "running"
                    conns[w].send(("derive", key, self._updates(w)))
                idle = []
                if not conns:
                    break
                for conn in wait(list(conns.values())):
                    w = next(i for i, c in conns.items() if c is conn)
                    try:
                        message = conn.recv()
                    except EOFError:
                        raise RuntimeError(f"derivation worker {w} ended unexpectedly") from None
                    if message[0] == "crash":
                        raise RuntimeError(f"derivation worker {w} failed:\n{message[1]}")
                    if message[0] == "need":
                        self._need(w, message[1], conns)
                    elif message[0] == "done":
                        if self._done(w, *message[1:], conns):
                            idle.append(w)
            for proc in procs:
                proc.join()
        finally:
            for proc in procs:
                if proc.is_alive():
                    proc.terminate()
                    proc.join()

    def _ready(self, key: str, uses: dict[str, set[str]]) -> bool:
        return all(
            self.state.get(u) in ("done", "failed", "local") or u in self.session._outlines
            for u in uses.get(key, ())
        )

    def _updates(self, w: int) -> list[tuple]:
        updates = self.log[self.sent[w] :]
        self.sent[w] = len(self.log)
        return updates

    def _need(self, w: int, key: str, conns) -> None:
        state = self.state.get(key)
        if state == "done":
            conns[w].send(("have", self._updates(w)))
        elif state == "running":
            self.waiting.setdefault(key, []).append(w)
        else:  # not started, or not to be had from here: the worker derives it
            if state is None:
                self.state[key] = "running"
            conns[w].send(("self",))

    def _done(self, w, key, blob, checks, took, counts, fresh, error, top, conns) -> bool:
        s = self.session
        for name, n in zip(_COUNTERS, counts, strict=True):
            setattr(s, name, getattr(s, name) + n)
        if checks:
            s._cache.update(checks)
            self.log.append(("checks", checks))
        if error is not None:
            self.state[key] = "failed"
        elif blob is None:
            self.state[key] = "local"  # its pickle would change it: derived again here
        elif self.state.get(key) != "done":
            s._adopt_pickled(key, *blob, fresh=fresh)  # unpickled here only if asked for
            self.state[key] = "done"
            self.log.append(("result", key, blob))
        if self.state[key] == "local":
            self.took.setdefault(key, took)  # noted when derived again here
        elif key not in self.seconds:
            _note(self.progress, self.failures, self.seconds, key, took, error)
        for v in self.waiting.pop(key, []):
            conns[v].send(("have", self._updates(v)) if self.state[key] == "done" else ("self",))
        return top


def static_uses() -> dict[str, set[str]]:
    """The results each derivation names in its source (``d.use("key")``, directly or in a
    function of its module it calls): the order in which workers take them up.  Only a
    schedule rests on it; a use it misses is found when the derivation asks for it."""
    known = {e.key: e for e in entries()}
    found: dict[str, set[str]] = {}
    for e in known.values():
        module = sys.modules.get(e.func.__module__)
        todo, seen, names = [e.func], set(), set()
        while todo:
            f = todo.pop()
            if f in seen:
                continue
            seen.add(f)
            try:
                tree = ast.parse(textwrap.dedent(inspect.getsource(f)))
            except (OSError, TypeError, SyntaxError):
                continue
            for node in ast.walk(tree):
                if isinstance(node, ast.Constant) and node.value in known and node.value != e.key:
                    names.add(node.value)
                elif isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and module is not None:
                    g = getattr(module, node.func.id, None)
                    if inspect.isfunction(g) and g.__module__ == module.__name__:
                        todo.append(g)
        found[e.key] = names
    return found


def _by_dependents(todo: list[str], uses: dict[str, set[str]]) -> list[str]:
    """``todo`` with the results many others wait on (transitively) first, else in order."""
    users: dict[str, set[str]] = {}
    for key, used in uses.items():
        for u in used:
            users.setdefault(u, set()).add(key)

    def dependents(key: str) -> int:
        seen, stack = set(), [key]
        while stack:
            for k in users.get(stack.pop(), ()):
                if k not in seen:
                    seen.add(k)
                    stack.append(k)
        return len(seen)

    rank = {k: i for i, k in enumerate(todo)}
    return sorted(todo, key=lambda k: (-dependents(k), rank[k]))


def _worker(conn, session: Session) -> None:
    """A worker's loop: derive what it is given, report each result as it is done."""
    derive = session.derive
    received: dict[str, tuple] = {}  # results derived elsewhere, unpickled when first used
    marks = {"cache": len(session._cache), "counts": [getattr(session, n) for n in _COUNTERS]}

    def apply(updates) -> None:
        for update in updates:
            if update[0] == "checks":
                session._cache.update(update[1])
            else:
                received.setdefault(update[1], update[2])
        marks["cache"] = len(session._cache)

    def have(key: str):
        if key in received:
            session._adopt_pickled(key, *received.pop(key), fresh=False)
        return session.recall(key)

    def report(key, result, took, error, top) -> None:
        checks = dict(itertools.islice(session._cache.items(), marks["cache"], None))
        marks["cache"] = len(session._cache)
        counts = [getattr(session, n) for n in _COUNTERS]
        delta = [a - b for a, b in zip(counts, marks["counts"], strict=True)]
        marks["counts"] = counts
        blob = None  # the pickle, whether it is unpickled with evaluation off, the outline
        if result is not None and (packed := _pickled(result)) is not None:
            blob = (*packed, session.outline(key))
        conn.send(("done", key, blob, checks, took, delta, key in session._fresh, error, top))

    def run(key: str, top: bool):
        """Derive ``key`` here and report it; a failure is reported and raised."""
        start = time.perf_counter()
        try:
            result = have(key) or derive(key)
        except (StepError, VerdictError) as err:
            report(key, None, time.perf_counter() - start, str(err), top)
            raise
        report(key, result, time.perf_counter() - start, None, top)
        return result

    def derive_shared(key: str):
        """What a derivation's ``d.use`` calls: a result derived elsewhere, awaited if under
        way, else derived here."""
        found = have(key)
        if found is not None:
            return found
        conn.send(("need", key))
        answer = conn.recv()
        if answer[0] == "have":
            apply(answer[1])
            found = have(key)
            if found is not None:
                return found
        return run(key, top=False)

    session.derive = derive_shared  # the derivations' ``d.use`` comes here
    try:
        while True:
            message = conn.recv()
            if message[0] == "stop":
                return
            _, key, updates = message
            apply(updates)
            try:
                run(key, top=True)
            except (StepError, VerdictError):
                pass  # reported
    except BaseException:
        try:
            conn.send(("crash", traceback.format_exc()))
        except OSError:
            pass
