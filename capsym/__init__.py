"""capsym: capillary interactions of particles at fluid interfaces, derived and computed.

Importing capsym, or its numeric modules (:mod:`capsym.trapping`), does not import SymPy;
the derivations live in :mod:`capsym.sections` and the engine in :mod:`capsym.engine`.
"""

__version__ = "0.1.0"
__all__ = ["__version__"]
