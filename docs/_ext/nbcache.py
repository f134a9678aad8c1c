"""Where the executed notebooks are kept, shared by the notebook tests and the site.

``tests/test_notebooks.py`` executes every notebook and stores the executed copy here;
myst-nb (``nb_execution_mode = "cache"``) then shows those outputs instead of running the
notebooks a second time, and executes, failing on any error, a notebook it does not find.
jupyter-cache keys a notebook by its code cells and kernel; the folder is keyed by the
package's source and the example scenes, so a change of capsym never shows stale outputs.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def source_hash(root: Path = ROOT) -> str:
    """A hash of every file the notebooks' outputs depend on besides the notebooks."""
    digest = hashlib.sha256()
    files = sorted([*(root / "capsym").rglob("*.py"), *(root / "examples").glob("*.toml")])
    for path in files:
        digest.update(path.relative_to(root).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()[:16]


def cache_path(root: Path = ROOT) -> Path:
    """The jupyter-cache folder for the current source."""
    return root / "docs" / "_build" / ".jupyter_cache" / source_hash(root)
