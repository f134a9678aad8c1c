"""The derivation engine: checked steps, results with verdicts, and their registry."""

from capsym.engine.checks import Check, CheckFailed, exact_integrals, is_zero
from capsym.engine.derivation import Derivation, Regions, StepError, VerdictError
from capsym.engine.registry import Session, derivation, entries
from capsym.engine.results import Result, Step, Symbol, Verdict

__all__ = [
    "Check",
    "CheckFailed",
    "Derivation",
    "Regions",
    "Result",
    "Session",
    "Step",
    "StepError",
    "Symbol",
    "Verdict",
    "VerdictError",
    "derivation",
    "entries",
    "exact_integrals",
    "is_zero",
]
