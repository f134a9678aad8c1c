"""The derivations, one module per section (or subsection) of the paper.

``PAPER`` lists the paper's sections in order, each with the slug of its LaTeX file in
``derivations/``; ``MODULES`` lists the modules that hold derivations.
"""

import importlib

__all__ = ["MODULES", "OWN", "PAPER", "UNTIED", "load"]

#: slug -> the paper's section title, in the paper's order
PAPER = {
    "planar": "The trapping of isolated particles on planar interfaces",
    "elongated": "Non-spherical particles",
    "curved": "Isolated particles trapped on curved interfaces",
    "pair": "Pair interaction on planar interfaces",
    "curvature_energy": "Capillary curvature energy",
    "asymptotics": "Local expansion of the curvature field in terms of matched asymptotics",
    "electrostatics": "Electrostatic analogies",
    "experiments": "Experimental observations",
    "near_field": "Near-field repulsion",
    "micropost": "Curved interface",
    "meniscus": "The general meniscus (capsym's solver, not a section of the review)",
}

#: slugs of PAPER that are capsym's own (its solvers' mathematics), not sections of the review
OWN = frozenset({"meniscus"})

#: results not yet a side of a checked step (nor following from one by a checked relation):
#: ``capsym check`` reports them as not proved; any other result that is not tied fails the
#: check, and a listed result that becomes tied must leave the list
UNTIED: frozenset[str] = frozenset()

#: modules of capsym.sections holding derivations, in the paper's order
MODULES = (
    "planar",
    "elongated",
    "curved",
    "reflections",
    "bipolar",
    "curvature_energy",
    "asymptotics",
    "electrostatics",
    "micropost",
    "log_host",
    "greens",
    "repulsion",
    "claims",
    "meniscus",
)


def load() -> None:
    """Import every derivation module, which registers its derivations."""
    for name in MODULES:
        importlib.import_module(f"capsym.sections.{name}")
