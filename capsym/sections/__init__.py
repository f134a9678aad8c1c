"""The derivations, one module per section of the paper, in the paper's order."""

import importlib

__all__ = ["SECTIONS", "load"]

#: module name -> the paper's section title
SECTIONS = {
    "planar": "The trapping of isolated particles on planar interfaces",
}


def load() -> None:
    """Import every section module, which registers its derivations."""
    for name in SECTIONS:
        importlib.import_module(f"capsym.sections.{name}")
