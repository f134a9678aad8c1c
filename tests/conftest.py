import pytest

from capsym.engine import Session


@pytest.fixture(scope="session")
def session():
    """One derivation session for the whole run: each result is derived once."""
    return Session()


@pytest.fixture(autouse=True)
def _private_cache(monkeypatch, tmp_path):
    """Keep the check cache of CLI runs out of the user's home."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
