import pytest

from capsym.engine import Session


@pytest.fixture(scope="session")
def check_cache(request, tmp_path_factory):
    """The check cache every session of the run shares: pytest's cache directory, so that a
    rerun proves only what changed (a fresh temporary one with ``-p no:cacheprovider``).

    The CLI finds it as $XDG_CACHE_HOME/capsym/checks.json; it stays out of the user's home.
    """
    cache = getattr(request.config, "cache", None)
    base = cache.mkdir("xdg") if cache is not None else tmp_path_factory.mktemp("xdg")
    return base / "capsym" / "checks.json"


@pytest.fixture(scope="session")
def session(check_cache):
    """One derivation session for the whole run: each result is derived once."""
    s = Session(check_cache)
    yield s
    s.save()


@pytest.fixture(scope="session")
def derived(session):
    """The shared session with every result derived and saved, once per run: a command run
    in the test (``capsym check``, ``latex --check``, ...) or a second session then recalls
    them from the results cache instead of deriving them all again."""
    from capsym.engine import entries

    for e in entries():
        session.derive(e.key)
    session.save()
    return session


@pytest.fixture(autouse=True)
def _private_cache(monkeypatch, check_cache, request):
    """CLI runs use the shared cache, with whatever the session has proved so far."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(check_cache.parent.parent))
    request.getfixturevalue("session").save_if_grown()
