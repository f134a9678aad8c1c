"""Steps, verdicts and results: the immutable records a derivation produces."""

from __future__ import annotations

import dataclasses
import enum
import re
from dataclasses import dataclass

import sympy as sp

from capsym.engine.checks import Check

__all__ = ["PROVING_TIES", "TIES", "Result", "Step", "Symbol", "Verdict"]

#: how a result may rest on its steps: a side of a checked step; following from one by a
#: checked relation; region by region, each region's piece a side of a checked step; a
#: definition of its derivation that a checked step uses (tied, but chosen, not proved)
TIES = ("step", "relation", "regions", "definition")
#: the ties under which a result whose steps are proofs (or premises) is proved
PROVING_TIES = ("step", "relation", "regions")


class Verdict(enum.Enum):
    """How the paper's printed form compares with the derived one."""

    AGREES = "agrees"
    TYPO = "typo"
    CONVENTION = "convention"
    UNDERSPECIFIED = "underspecified"
    SUBTLE = "subtle"
    NOT_PRINTED = "not printed"

    @property
    def is_erratum(self) -> bool:
        return self not in (Verdict.AGREES, Verdict.NOT_PRINTED)


@dataclass(frozen=True)
class Step:
    """One checked relation ``lhs = rhs`` with the rule that justifies it."""

    lhs: sp.Basic
    rhs: sp.Basic
    rule: str
    check: Check
    detail: str = ""
    label: str | None = None
    seconds: float = 0.0
    cached: bool = False
    uses: str | None = None  # the result a step "by result" substitutes (a dependency)
    region: sp.Basic | None = None  # the region the step was checked in, assumed (L <= L')

    def _repr_latex_(self) -> str:
        return f"${sp.latex(self.lhs)} = {sp.latex(self.rhs)}$"


@dataclass(frozen=True)
class Symbol:
    """A symbol of a result: the SymPy symbol (with its assumptions), meaning and units."""

    symbol: sp.Symbol
    meaning: str
    units: str = "1"

    @property
    def assumptions(self) -> tuple[str, ...]:
        keys = ("positive", "nonnegative", "real", "integer")
        return tuple(k for k in keys if self.symbol.assumptions0.get(k))


@dataclass(frozen=True)
class Result:
    """The end of a derivation, and the comparison of it with the paper's printed form.

    ``derived`` is the relation ``lhs = rhs`` the steps reached; ``printed`` is the paper's
    form transcribed as a SymPy expression for the same ``lhs`` and ``printed_tex`` the
    verbatim LaTeX from the paper's source.  When they differ, ``reason`` says why in a
    sentence and ``differs_by`` / ``agrees_when`` record the checked relation between them.
    """

    key: str
    title: str
    section: str
    label: str | None
    lhs: sp.Basic
    rhs: sp.Basic
    symbols: tuple[Symbol, ...]
    conditions: tuple[str, ...]
    verdict: Verdict
    reason: str
    printed: sp.Basic | None
    printed_tex: str | None
    steps: tuple[Step, ...]
    printed_case: tuple[tuple[sp.Basic, sp.Basic], ...] = ()
    convention: tuple[tuple[sp.Basic, sp.Basic], ...] = ()
    agrees_when: tuple[tuple[sp.Basic, sp.Basic], ...] = ()
    differs_by: sp.Basic | None = None
    depends: tuple[str, ...] = ()
    seconds: float = 0.0
    subsection: str | None = None
    tie: str | None = None  # how the result rests on its steps: one of TIES, "premise" or None
    # for a result tied region by region: each region's condition and the values its
    # piecewise-defined symbols take there
    regions: tuple[tuple[sp.Basic, tuple[tuple[sp.Basic, sp.Basic], ...]], ...] = ()
    reading: str | None = None  # the printed LaTeX parsed: "agrees", "differs", "unmatched", "unparsed"
    reading_detail: str = ""
    printed_is_derived: bool = False  # the transcription is the derived expression object itself

    @property
    def relation(self) -> sp.Eq:
        return sp.Eq(self.lhs, self.rhs, evaluate=False)

    @property
    def kinds(self) -> dict[str, int]:
        """How many steps are of each kind (premise, identity, ..., computed by SymPy)."""
        counts = {c.value: 0 for c in Check}
        for s in self.steps:
            counts[s.check.value] += 1
        return {k: n for k, n in counts.items() if n}

    @property
    def proved(self) -> bool:
        """True when every step is a premise, a definition or a proof: no numeric spot
        check, and no step whose sides SymPy computed one from the other.  Premises and
        definitions are stated, not proved: the result is proved relative to them (and
        ``Session.proved`` asks, besides, that it be tied and what it uses be proved)."""
        return all(s.check.is_stated or s.check.is_proof for s in self.steps)

    @property
    def definitions(self) -> tuple[Step, ...]:
        """The definitions the derivation took (``Derivation.define``)."""
        return tuple(s for s in self.steps if s.check is Check.DEFINITION)

    @property
    def numeric_only(self) -> bool:
        """True when some step rests on a numeric spot check alone."""
        return any(s.check is Check.NUMERIC for s in self.steps)

    @property
    def printed_display(self) -> str | None:
        """The paper's LaTeX made to stand alone: no alignment marks, no trailing punctuation."""
        if self.printed_tex is None:
            return None
        return re.sub(r"[\s,.]*(\\\\)?\s*$", "", self.printed_tex.replace("&", ""))

    def replace(self, **changes) -> Result:
        """A copy with ``changes``; results are never mutated."""
        return dataclasses.replace(self, **changes)

    def _repr_latex_(self) -> str:
        return f"${sp.latex(self.lhs)} = {sp.latex(self.rhs)}$"
