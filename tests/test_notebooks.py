"""Every notebook under notebooks/ (MyST markdown) runs from top to bottom without an error.

The executed notebooks are stored in the execution cache the documentation site reads
(``docs/_ext/nbcache.py``), so the site shows these outputs without running them again.
"""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("*.md"))


def _nbcache():
    spec = importlib.util.spec_from_file_location("nbcache", ROOT / "docs" / "_ext" / "nbcache.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_there_are_notebooks():
    assert NOTEBOOKS, f"no notebooks found in {NOTEBOOK_DIR}"


def test_notebooks_are_text_only():
    assert not list(NOTEBOOK_DIR.glob("*.ipynb")), "keep notebooks as MyST markdown (jupytext), not .ipynb"


@pytest.mark.slow
@pytest.mark.xdist_group("notebooks")  # one worker writes the execution cache (an SQLite file)
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_executes(path: Path, monkeypatch: pytest.MonkeyPatch, derived):
    """``derived``: every result is in the run's caches first, which the kernels'
    ``Session.cached()`` recall (the autouse fixture points $XDG_CACHE_HOME at them)."""
    jupytext = pytest.importorskip("jupytext")
    nbclient = pytest.importorskip("nbclient")
    # The kernel inherits the environment: draw figures off screen, as the PNG outputs the
    # site shows (CI's MPLBACKEND=Agg would leave the notebooks without figures).
    monkeypatch.setenv("MPLBACKEND", "module://matplotlib_inline.backend_inline")
    notebook = jupytext.read(path)
    assert notebook.metadata.get("kernelspec", {}).get("name") == "python3", "the site needs a kernelspec"
    client = nbclient.NotebookClient(
        notebook,
        timeout=600,
        record_timing=False,  # timings in the cells would change the key the site looks up
        kernel_name="python3",
        resources={"metadata": {"path": str(path.parent)}},
    )
    client.execute()  # raises CellExecutionError, with the cell and traceback, on any error
    errors = [
        output
        for cell in notebook.cells
        if cell.cell_type == "code"
        for output in cell.get("outputs", [])
        if output.get("output_type") == "error"
    ]
    assert not errors, errors
    plots = [c for c in notebook.cells if c.cell_type == "code" and "plt.show()" in c.source]
    drawn = [c for c in plots if any("image/png" in o.get("data", {}) for o in c.get("outputs", []))]
    assert len(drawn) == len(plots), f"{len(plots) - len(drawn)} cells that show a figure gave no image"
    cache = pytest.importorskip("jupyter_cache")
    from jupyter_cache.base import CacheBundleIn

    store = cache.get_cache(_nbcache().cache_path())
    record = store.cache_notebook_bundle(
        CacheBundleIn(notebook, str(path)), check_validity=True, overwrite=True
    )
    # what the site will look up is what ran here
    assert store.match_cache_notebook(jupytext.read(path)).pk == record.pk


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_code_is_linted(path: Path, tmp_path: Path):
    """ruff lints the notebooks' code as it linted the .ipynb: the cells as a script, with the
    rules ruff relaxes for notebooks (imports in later cells, a closing semicolon, display)."""
    jupytext = pytest.importorskip("jupytext")
    ruff = shutil.which("ruff")
    if ruff is None:
        pytest.skip("ruff is not installed")
    script = tmp_path / f"{path.stem}.py"
    script.write_text(jupytext.writes(jupytext.read(path), "py:percent"))
    done = subprocess.run(
        [
            ruff,
            "check",
            "--quiet",
            "--no-cache",
            "--config",
            str(ROOT / "pyproject.toml"),  # the project's rules, as for the package
            "--config",
            "builtins = ['display']",
            "--extend-ignore",
            "E402,E703",
            str(script),
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stdout + done.stderr
