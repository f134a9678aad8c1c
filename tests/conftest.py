import os

import pytest

from capsym.engine import Session, entries
from capsym.engine.parallel import derive_many

#: the sessions made in this process (one: the session fixture's), for ``_private_cache``
_SESSIONS: list[Session] = []


def _worker() -> str | None:
    """The pytest-xdist worker this process is ("gw0", ...), None in a serial run."""
    return os.environ.get("PYTEST_XDIST_WORKER")


def _cores() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


@pytest.fixture(scope="session")
def check_cache(request, tmp_path_factory):
    """The check cache every session of the run shares: pytest's cache directory, so that a
    rerun proves only what changed (a fresh temporary one with ``-p no:cacheprovider``, the
    same for every worker of a parallel run).

    The CLI finds it as $XDG_CACHE_HOME/capsym/checks.json; it stays out of the user's home.
    """
    cache = getattr(request.config, "cache", None)
    if cache is not None:
        base = cache.mkdir("xdg")
    elif _worker() is not None:  # the workers' temporary folders share a parent
        base = tmp_path_factory.getbasetemp().parent / "xdg"
        base.mkdir(exist_ok=True)
    else:
        base = tmp_path_factory.mktemp("xdg")
    return base / "capsym" / "checks.json"


@pytest.fixture(scope="session")
def session(check_cache):
    """One derivation session per test process: each result is derived once per run.

    In a serial run results are derived as the tests ask for them.  In a parallel run
    (pytest-xdist) the first worker that needs the session derives every result, on all the
    cores, and saves them, while the others wait at a lock; each other worker's session then
    recalls them from the results cache, so that no result is derived in two workers.
    """
    if _worker() is None:
        s = Session(check_cache)
    else:
        from filelock import FileLock

        check_cache.parent.mkdir(parents=True, exist_ok=True)
        with FileLock(check_cache.with_name("derive.lock")):
            s = Session(check_cache)
            derive_many(s, [e.key for e in entries()], jobs=_cores())
            s.save()
    _SESSIONS.append(s)
    yield s
    s.save()


@pytest.fixture(scope="session")
def derived(session):
    """The shared session with every result derived and saved, once per run (in worker
    processes on all the cores): a command run in the test (``capsym check``, ``latex
    --check``, ...) or a second session then recalls them from the results cache instead of
    deriving them all again."""
    _, failures = derive_many(session, [e.key for e in entries()], jobs=_cores())
    session.save()
    if failures:
        raise AssertionError("results that fail to derive:\n" + "\n".join(failures.values()))
    return session


@pytest.fixture(autouse=True)
def _private_cache(monkeypatch, check_cache):
    """CLI runs use the shared cache, with whatever the session has proved so far."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(check_cache.parent.parent))
    for s in _SESSIONS:
        s.save_if_grown()
