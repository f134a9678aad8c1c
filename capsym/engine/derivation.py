"""The derivation builder: a chain of checked steps ending in a :class:`Result`."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING

import sympy as sp

from capsym.engine.checks import Check, CheckFailed, _entries, _nonfinite, bound_violations, is_zero
from capsym.engine.printed import read_printed
from capsym.engine.results import Result, Step, Symbol, Verdict

if TYPE_CHECKING:
    from capsym.engine.registry import Session

__all__ = ["COMPUTED_DETAIL", "Derivation", "StepError", "VerdictError"]

BOOKKEEPING = sp.Symbol("epsilon", positive=True)
"""The parameter that counts powers of a small amplitude (``capsym.sections._common.eps``)."""

COMPUTED_DETAIL = "the sides were identical as built: SymPy computed one from the other"


class StepError(Exception):
    """A step that did not check, shown whole."""

    def __init__(self, key: str, rule: str, lhs, rhs, why: CheckFailed):
        residual = "" if why.residual is None else f"\n  residual: {why.residual}"
        super().__init__(
            f"step of {key!r} does not check: {why}\n  rule: {rule}\n  lhs:  {lhs}\n  rhs:  {rhs}{residual}"
        )


class VerdictError(Exception):
    """The declared verdict does not match the comparison of printed and derived forms."""


class Derivation:
    """Builds one result; every ``step`` is checked as it is taken."""

    def __init__(
        self,
        key: str,
        *,
        title: str,
        section: str,
        label: str | None,
        session: Session,
        subsection: str | None = None,
    ):
        self.key = key
        self.title = title
        self.section = section
        self.subsection = subsection
        self.label = label
        self._session = session
        self._steps: list[Step] = []
        self._depends: list[str] = []
        self._start = time.perf_counter()

    # -- steps ---------------------------------------------------------------------------

    def premise(self, lhs: sp.Basic, rhs: sp.Basic, *, rule: str, label: str | None = None):
        """State a modelling premise (unchecked by nature); returns ``rhs``."""
        self._steps.append(Step(_sympify(lhs), _sympify(rhs), rule, Check.PREMISE, label=label))
        return rhs

    def step(
        self,
        lhs: sp.Basic,
        rhs: sp.Basic,
        *,
        rule: str,
        by: Check = Check.IDENTITY,
        label: str | None = None,
        **options,
    ):
        """Check ``lhs = rhs`` by ``by`` and record it; returns ``rhs``.

        ``options`` go to the checker: ``order=(eps, n)`` for :attr:`Check.SERIES`,
        ``points`` and ``dps`` for :attr:`Check.NUMERIC`.  Sides that are already the same
        expression (SymPy computed one from the other) are recorded as
        :attr:`Check.COMPUTED`, which is not a proof.
        """
        if by in (Check.PREMISE, Check.COMPUTED):
            raise ValueError(f"a step cannot be taken by {by.value!r}")
        lhs, rhs = _sympify(lhs), _sympify(rhs)
        if lhs == rhs:
            # SymPy computed one side from the other before the step was taken: there is
            # nothing left to check, and the record says so instead of calling it an identity
            if any(_nonfinite(e) for e in _entries(lhs)):
                raise StepError(self.key, rule, lhs, rhs, CheckFailed("the sides are not finite"))
            if violations := bound_violations(lhs):
                raise StepError(self.key, rule, lhs, rhs, CheckFailed("; ".join(violations)))
            self._steps.append(Step(lhs, rhs, rule, Check.COMPUTED, COMPUTED_DETAIL, label))
            return rhs
        start = time.perf_counter()
        try:
            outcome, cached = self._session.check(by, lhs, rhs, options)
        except CheckFailed as why:
            raise StepError(self.key, rule, lhs, rhs, why) from None
        self._steps.append(
            Step(
                lhs,
                rhs,
                rule,
                outcome.check,
                outcome.detail,
                label,
                time.perf_counter() - start,
                cached,
            )
        )
        return rhs

    def solve(
        self,
        equation: sp.Eq,
        unknown: sp.Symbol,
        *,
        rule: str,
        pick: int = 0,
        solution: sp.Basic | None = None,
        label: str | None = None,
    ):
        """Solve ``equation`` for ``unknown`` and record ``unknown = solution``.

        SymPy's solution number ``pick`` is taken unless ``solution`` is given (the root on
        the physical branch, which ``rule`` names); either way the step is checked by
        substituting the solution back into the equation.
        """
        if solution is None:
            solutions = sp.solve(equation, unknown)
            if len(solutions) <= pick:
                raise StepError(self.key, rule, equation, unknown, CheckFailed(f"no solution number {pick}"))
            solution = solutions[pick]
        residual = (equation.lhs - equation.rhs).subs(unknown, solution)
        start = time.perf_counter()
        try:
            outcome, cached = self._session.check(Check.IDENTITY, residual, sp.S.Zero, {})
        except CheckFailed as why:
            raise StepError(self.key, rule, unknown, solution, why) from None
        detail = f"solves ${sp.latex(equation)}$ (substituted back)"
        self._steps.append(
            Step(unknown, solution, rule, outcome.check, detail, label, time.perf_counter() - start, cached)
        )
        return solution

    def use(self, key: str) -> Result:
        """The result registered under ``key`` (derived once per session)."""
        self._depends.append(key)
        return self._session.derive(key)

    # -- the result ----------------------------------------------------------------------

    def result(
        self,
        lhs: sp.Basic,
        rhs: sp.Basic,
        *,
        symbols: Iterable[Symbol],
        conditions: Iterable[str] = (),
        printed: sp.Basic | None = None,
        printed_tex: str | None = None,
        verdict: Verdict,
        reason: str = "",
        printed_case: Mapping[sp.Basic, sp.Basic] | None = None,
        convention: Mapping[sp.Basic, sp.Basic] | None = None,
        agrees_when: Mapping[sp.Basic, sp.Basic] | None = None,
        differs_by: sp.Basic | None = None,
    ) -> Result:
        """Close the derivation, checking the declared ``verdict`` against print.

        ``printed_case`` is the special case the paper prints (a premise of the printed
        equation, applied to the derived form before any comparison).  For a verdict other
        than "agrees": ``convention`` maps the paper's symbols to ours (applied to the
        printed form only) and ``agrees_when`` is a substitution (applied to both) under
        which, with ``differs_by`` added to the printed form, the two become identical.
        Every such relation is checked, and a differing verdict needs print to differ.
        """
        symbols = tuple(symbols)
        plain = {s for s in rhs.free_symbols if isinstance(s, sp.Symbol)}  # not Indexed entries
        missing = plain - {s.symbol for s in symbols}
        if missing:
            raise VerdictError(f"{self.key}: symbols without a description: {sorted(map(str, missing))}")
        case = dict(printed_case or {})
        compared = _sub(rhs, case)
        self._check_verdict(
            compared,
            printed,
            printed_tex,
            verdict,
            reason,
            dict(convention or {}),
            dict(agrees_when or {}),
            differs_by,
        )
        reading = self._read_printed(printed_tex, printed)
        return Result(
            tie=self._tie(lhs, rhs),
            reading=reading.status if reading else None,
            reading_detail=reading.detail if reading else "",
            printed_is_derived=printed is not None
            and not getattr(printed, "is_Atom", False)
            and (printed is rhs or printed is compared),
            key=self.key,
            title=self.title,
            section=self.section,
            subsection=self.subsection,
            label=self.label,
            lhs=lhs,
            rhs=rhs,
            symbols=symbols,
            conditions=tuple(conditions),
            verdict=verdict,
            reason=reason,
            printed=printed,
            printed_tex=printed_tex,
            steps=tuple(self._steps),
            printed_case=tuple(case.items()),
            convention=tuple((convention or {}).items()),
            agrees_when=tuple((agrees_when or {}).items()),
            differs_by=differs_by,
            depends=tuple(dict.fromkeys(self._depends)),
            seconds=time.perf_counter() - self._start,
        )

    def _read_printed(self, printed_tex, printed):
        """The paper's LaTeX parsed and compared with the transcription (None if not printed)."""
        if printed is None or printed_tex is None:
            return None

        def same(parsed, transcribed) -> bool:
            try:
                self._session.check(Check.IDENTITY, parsed, transcribed, {})
            except CheckFailed:
                return False
            return True

        return read_printed(printed_tex, printed, same)

    def _tie(self, lhs, rhs) -> str | None:
        """How the result rests on the steps: "step" if its right side is a side of a
        checked step; "relation" if it expands to the last checked step's right side, restates
        a tied result it uses, is a checked step's equation rearranged, or is a side with the
        bookkeeping parameter epsilon set to 1; "premise" if it is a side of a premise only;
        else None."""
        checked = [s for s in self._steps if s.check is not Check.PREMISE]
        sides = {id(x) for s in checked for x in (s.lhs, s.rhs)}
        if any(rhs == x for s in checked for x in (s.lhs, s.rhs)) or id(rhs) in sides:
            return "step"
        # a result it uses restated (that result rests on its own steps, and this one is
        # tied only as well as that one is)
        used = [self._session.derive(k) for k in dict.fromkeys(self._depends)]
        if any(u.tie in ("step", "relation") and _same(u.rhs, rhs) for u in used):
            return "relation"
        # the result's equation is a checked step's equation rearranged (a step that solved
        # for a symbol of the result's left side)
        scalar = not isinstance(rhs, sp.MatrixBase) and not isinstance(lhs, sp.MatrixBase)
        if scalar and any(
            isinstance(s.lhs, sp.Symbol)
            and s.lhs in lhs.free_symbols
            and not isinstance(s.rhs, sp.MatrixBase)
            and sp.expand((lhs - rhs) - (s.lhs - s.rhs)) == 0
            for s in checked
        ):
            return "relation"
        # a side with the bookkeeping parameter epsilon, which counts powers of a small
        # amplitude, set to 1: the step holds to its stated order in that amplitude
        for s in checked:
            for x in (s.lhs, s.rhs):
                if BOOKKEEPING in x.free_symbols and _sub(x, {BOOKKEEPING: 1}) == rhs:
                    return "relation"
        last = checked[-1].rhs if checked else None
        if last is not None and isinstance(last, sp.MatrixBase) == isinstance(rhs, sp.MatrixBase):
            # expanded only: simplify would cost more than the derivation for the many
            # results that are not tied
            if (not isinstance(rhs, sp.MatrixBase) or last.shape == rhs.shape) and _expands_to_zero(
                rhs - last
            ):
                return "relation"
        if any(rhs == x for s in self._steps for x in (s.lhs, s.rhs)):
            return "premise"
        return None

    def _check_verdict(self, rhs, printed, printed_tex, verdict, reason, convention, subs, differs_by):
        where = f"{self.key}: verdict {verdict.value!r}"
        if printed is None or printed_tex is None:
            if verdict is not Verdict.NOT_PRINTED or printed is not None or printed_tex is not None:
                raise VerdictError(f"{where} needs both the printed form and its LaTeX")
            return
        if verdict is Verdict.NOT_PRINTED:
            raise VerdictError(f"{where}, but a printed form was given")
        same = is_zero(rhs - printed)
        if verdict is Verdict.AGREES:
            if not same:
                raise VerdictError(
                    f"{where}, but print and derivation differ by {sp.simplify(rhs - printed)}"
                )
            if convention or subs or differs_by is not None:
                raise VerdictError(f"{where} takes no convention, agrees_when or differs_by")
            return
        if verdict is Verdict.CONVENTION and not convention:
            raise VerdictError(f"{where} needs the convention map")
        if same:
            raise VerdictError(f"{where}, but print and derivation are identical")
        if not reason.strip():
            raise VerdictError(f"{where} needs a reason")
        if convention or subs or differs_by is not None:
            mapped = _sub(_sub(printed, convention), subs)
            gap = _sub(rhs, subs) - mapped - (differs_by if differs_by is not None else 0)
            if not is_zero(gap):
                raise VerdictError(f"{where}: the stated relation to print fails by {sp.simplify(gap)}")


def _same(a, b) -> bool:
    return isinstance(a, sp.MatrixBase) == isinstance(b, sp.MatrixBase) and a == b


def _expands_to_zero(expr) -> bool:
    entries = list(expr) if isinstance(expr, sp.MatrixBase) else [expr]
    return all(sp.expand(e) == 0 for e in entries)


def _sympify(x):
    return x if isinstance(x, sp.MatrixBase) else sp.sympify(x)


def _sub(expr: sp.Basic, subs: Mapping) -> sp.Basic:
    return expr.subs(subs, simultaneous=True) if subs else expr


DerivationFunction = Callable[[Derivation], Result]
