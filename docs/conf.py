"""Sphinx configuration: ``sphinx-build -W -b html docs docs/_build/html``."""

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "docs" / "_ext"))

import nbcache  # noqa: E402

import capsym  # noqa: E402

# the notebooks' kernels inherit this: figures as PNG outputs, drawn off screen
os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"

project = "capsym"
version = release = capsym.__version__
copyright = "capsym"

extensions = [
    "capsym_pages",  # the derivation, errata and API pages, from the engine
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "sphinxarg.ext",
]

exclude_patterns = ["_build", "_ext"]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb"}
nitpicky = False

# MyST: $...$ and $$...$$ math, as in the notebooks and the generated pages
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3

# myst-nb: the tests' executed notebooks are reused from this cache; a notebook not in it
# is executed here, and any error fails the build
nb_execution_mode = "cache"
nb_execution_cache_path = str(nbcache.cache_path(ROOT))
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600

autosummary_generate = True
autodoc_default_options = {"members": False}
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

html_theme = "pydata_sphinx_theme"
html_title = f"capsym {release}"
html_theme_options = {"navigation_depth": 2, "show_toc_level": 2}
