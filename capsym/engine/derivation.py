"""The derivation builder: a chain of checked steps ending in a :class:`Result`."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import sympy as sp

from capsym.engine.checks import (
    _FACTS,
    _LIMITED,
    Check,
    CheckFailed,
    _entries,
    _nonfinite,
    bound_violations,
    is_zero,
)
from capsym.engine.printed import read_printed
from capsym.engine.results import Result, Step, Symbol, Verdict

if TYPE_CHECKING:
    from capsym.engine.registry import Session

__all__ = ["COMPUTED_DETAIL", "Derivation", "Regions", "StepError", "VerdictError"]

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


@dataclass(frozen=True)
class Regions:
    """A result stated in symbols defined piecewise, to be tied region by region.

    ``meaning`` maps each such symbol to what it stands for (``L_<: Min(L, L')``);
    ``cases`` are the regions, relations ``a < b``, ``a <= b``, ``a > b``, ``a >= b`` or
    ``Eq(a, b)`` comparing the same real difference ``a - b``, which together must cover
    every sign of it.  In each region the meaning is evaluated with the region assumed,
    and every entry of the result so evaluated must be a side of a checked step, also
    with the region assumed.
    """

    meaning: Mapping[sp.Symbol, sp.Basic]
    cases: tuple[sp.Basic, ...]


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
        self._definitions: dict[sp.Symbol, sp.Basic] = {}
        self._start = time.perf_counter()

    # -- steps ---------------------------------------------------------------------------

    def premise(self, lhs: sp.Basic, rhs: sp.Basic, *, rule: str, label: str | None = None):
        """State a modelling premise (unchecked by nature); returns ``rhs``."""
        self._steps.append(Step(_sympify(lhs), _sympify(rhs), rule, Check.PREMISE, label=label))
        return rhs

    def define(self, symbol: sp.Symbol, value: sp.Basic, *, rule: str, label: str | None = None):
        """Define ``symbol`` as ``value`` (a choice, not a proof); returns ``symbol``.

        Later steps may use ``symbol``: each is checked with the definitions unfolded, so a
        result resting on a definition is proved relative to it, as one resting on a
        premise is.  A result that restates the definition is tied to it only if some
        checked step uses the symbol, and is a definition, not a proved result.
        """
        value = _sympify(value)
        why = None
        if not isinstance(symbol, sp.Symbol):
            why = f"a definition names a symbol, not {symbol}"
        elif symbol in self._definitions:
            why = f"{symbol} is defined already"
        elif symbol in _free(value) or any(symbol in _free(v) for v in self._definitions.values()):
            why = f"{symbol} occurs in its own definition or in an earlier one"
        elif any(_nonfinite(e) for e in _entries(value)):
            why = "the value is not finite"
        elif violations := bound_violations(value):
            why = "; ".join(violations)
        if why is not None:
            raise StepError(self.key, rule, symbol, value, CheckFailed(why))
        self._definitions[symbol] = value
        self._steps.append(Step(symbol, value, rule, Check.DEFINITION, label=label))
        return symbol

    def _unfold(self, expr):
        """``expr`` with the derivation's definitions substituted (each may use earlier ones)."""
        for _ in range(len(self._definitions)):
            if not (_free(expr) & self._definitions.keys()):
                break
            expr = expr.xreplace(self._definitions)
        return expr

    def step(
        self,
        lhs: sp.Basic,
        rhs: sp.Basic,
        *,
        rule: str,
        by: Check = Check.IDENTITY,
        label: str | None = None,
        using: str | None = None,
        at: Sequence[Mapping[sp.Symbol, sp.Basic]] = (),
        region: sp.Basic | None = None,
        **options,
    ):
        """Check ``lhs = rhs`` by ``by`` and record it; returns ``rhs``.

        ``options`` go to the checker: ``order=(eps, n)`` for :attr:`Check.SERIES`,
        ``points`` and ``dps`` for :attr:`Check.NUMERIC`.  Sides that are already the same
        expression (SymPy computed one from the other) are recorded as
        :attr:`Check.COMPUTED`, which is not a proof.

        ``by=Check.BY_RESULT`` with ``using=key`` substitutes the relation of the result
        registered under ``key`` (which the derivation then uses: this result is proved
        only if that one is) into the sides, once for each substitution of its free
        symbols in ``at``, and checks the identity that remains.  Each instance must occur
        in a side; each value must have the assumptions of the symbol it replaces.  The used
        result's conditions beyond its symbols' assumptions (say 0 < t < 1) are words, not
        checked: ``rule`` must say why they hold.

        ``region`` (a relation such as ``L <= L'``) takes the step for that region: if the
        relation does not hold for all values it is checked with the region assumed, one of
        its symbols written in terms of a new variable of the region's sign (``L' = L + u``,
        ``u >= 0``).  A result tied region by region (:class:`Regions`) rests on the steps
        taken for each region.
        """
        if by in (Check.PREMISE, Check.DEFINITION, Check.COMPUTED):
            raise ValueError(f"a step cannot be taken by {by.value!r}")
        if (using is not None or at) and by is not Check.BY_RESULT:
            raise ValueError("using= and at= go with by=Check.BY_RESULT")
        lhs, rhs = _sympify(lhs), _sympify(rhs)
        sides = (self._unfold(lhs), self._unfold(rhs))
        if lhs == rhs or sides[0] == sides[1]:
            # SymPy computed one side from the other before the step was taken: there is
            # nothing left to check, and the record says so instead of calling it an identity
            if any(_nonfinite(e) for e in _entries(lhs)):
                raise StepError(self.key, rule, lhs, rhs, CheckFailed("the sides are not finite"))
            if violations := bound_violations(lhs):
                raise StepError(self.key, rule, lhs, rhs, CheckFailed("; ".join(violations)))
            self._steps.append(Step(lhs, rhs, rule, Check.COMPUTED, COMPUTED_DETAIL, label))
            return rhs
        if by is Check.BY_RESULT:
            return self._by_result(lhs, rhs, sides, rule=rule, label=label, using=using, at=at)
        assume = None
        if region is not None:
            try:
                difference, signs = _signs_of(region, f"the region {region}")
            except VerdictError as why:
                raise StepError(self.key, rule, lhs, rhs, CheckFailed(str(why))) from None
        start = time.perf_counter()
        try:
            try:
                outcome, cached = self._session.check(by, *sides, options)
            except CheckFailed:
                if region is None:
                    raise
                # not for every value: then for those in the region (a relation that holds
                # everywhere holds in it, and is checked so, without the harder substitution)
                try:
                    names = {str(x) for e in sides for x in _free(e)}
                    assume, back = _assume(difference, signs, f"the region {region}", avoid=names)
                except VerdictError as why:
                    raise CheckFailed(str(why)) from None
                outcome, cached = self._session.check(by, *(_substitute(e, assume) for e in sides), options)
        except CheckFailed as why:
            raise StepError(self.key, rule, lhs, rhs, why) from None
        detail = outcome.detail
        if assume is not None:
            (old, new), fresh = next(iter(assume.items())), next(iter(back), None)
            assumed = f"${sp.latex(old)} = {sp.latex(new)}$"
            if fresh is not None:
                relation = ">" if fresh.is_positive else r"\ge"
                assumed += f", ${sp.latex(fresh)} {relation} 0$"
            detail = ", ".join([*filter(None, [detail]), f"for ${sp.latex(region)}$ assumed ({assumed})"])
        elif region is not None:
            detail = ", ".join(
                [*filter(None, [detail]), f"taken for ${sp.latex(region)}$ (it holds for all values)"]
            )
        if used := sorted((_free(lhs) | _free(rhs)) & self._definitions.keys(), key=str):
            named = ", ".join(f"${sp.latex(x)}$" for x in used)
            detail = ", ".join([*filter(None, [detail]), f"with the definition of {named}"])
        self._steps.append(
            Step(
                lhs,
                rhs,
                rule,
                outcome.check,
                detail,
                label,
                time.perf_counter() - start,
                cached,
                region=region,
            )
        )
        return rhs

    def _by_result(self, lhs, rhs, sides, *, rule, label, using, at):
        def fail(why: str):
            raise StepError(self.key, rule, lhs, rhs, CheckFailed(why))

        if using is None:
            fail("a step by a result names it: using='section.result'")
        try:
            used = self.use(using)
        except KeyError:
            fail(f"no result is registered as {using!r}")
        if isinstance(used.rhs, sp.MatrixBase) or isinstance(used.lhs, sp.MatrixBase):
            fail(f"{using} is a vector: substitute its entries' results instead")
        free = _free(used.lhs) | _free(used.rhs)
        shown = []
        for subs in at or ({},):
            for symbol, value in subs.items():
                if symbol not in free:
                    fail(f"{symbol} is not a free symbol of {using}")
                value = sp.sympify(value)
                lacking = [
                    f for f in _FACTS if symbol.assumptions0.get(f) and getattr(value, f"is_{f}") is not True
                ]
                if lacking:
                    fail(f"{symbol} = {value} is not known to be {', '.join(lacking)}, as {symbol} is")
            instance = used.lhs.subs(subs, simultaneous=True)
            value = used.rhs.subs(subs, simultaneous=True)
            if _free(instance) & (_bound(sides[0]) | _bound(sides[1])):
                fail(f"the instance of {using} names a variable bound in the step: it could be captured")
            if not any(side.has(instance) for side in sides):
                fail(f"{using} at {subs}: its left side {instance} occurs in neither side")
            sides = tuple(side.xreplace({instance: value}) for side in sides)
            shown.append(", ".join(f"${sp.latex(k)} = {sp.latex(v)}$" for k, v in subs.items()))
        start = time.perf_counter()
        try:
            _, cached = self._session.check(Check.IDENTITY, *sides, {})
        except CheckFailed as why:
            raise StepError(self.key, rule, lhs, rhs, why) from None
        where = "; ".join(f"at {s}" for s in shown if s)
        detail = f"{using}" + (f" {where}" if where else "") + ", then an identity"
        self._steps.append(
            Step(
                lhs,
                rhs,
                rule,
                Check.BY_RESULT,
                detail,
                label,
                time.perf_counter() - start,
                cached,
                uses=using,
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
        residual = self._unfold((equation.lhs - equation.rhs).subs(unknown, solution))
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
        regions: Regions | None = None,
    ) -> Result:
        """Close the derivation, checking the declared ``verdict`` against print.

        ``printed_case`` is the special case the paper prints (a premise of the printed
        equation, applied to the derived form before any comparison).  For a verdict other
        than "agrees": ``convention`` maps the paper's symbols to ours (applied to the
        printed form only) and ``agrees_when`` is a substitution (applied to both) under
        which, with ``differs_by`` added to the printed form, the two become identical.
        Every such relation is checked, and a differing verdict needs print to differ.

        ``regions`` ties a result stated in piecewise-defined symbols region by region
        (:class:`Regions`); without it the result must be a side of a checked step or
        follow from one by a checked relation.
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
        if regions is not None:
            tie, pieces = "regions", self._region_tie(rhs, regions)
        else:
            tie, pieces = self._tie(lhs, rhs), ()
        return Result(
            tie=tie,
            regions=pieces,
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
        bookkeeping parameter epsilon set to 1; "definition" if it restates a definition a
        checked step uses; "premise" if it is a side of a premise or definition only; else
        None."""
        checked = [s for s in self._steps if not s.check.is_stated]
        sides = {id(x) for s in checked for x in (s.lhs, s.rhs)}
        if any(rhs == x for s in checked for x in (s.lhs, s.rhs)) or id(rhs) in sides:
            return "step"
        # a result it uses restated (that result rests on its own steps, and this one is
        # tied only as well as that one is)
        used = [self._session.derive(k) for k in dict.fromkeys(self._depends)]
        if any(u.tie in ("step", "relation", "regions") and _same(u.rhs, rhs) for u in used):
            return "relation"
        # a definition restated: tied only if a checked step rests on it (so a wrong value
        # would have failed that step), and a definition, not a proved result
        if isinstance(lhs, sp.Symbol) and _same(self._definitions.get(lhs), rhs):
            if any(lhs in _free(s.lhs) | _free(s.rhs) for s in checked if s.check is not Check.COMPUTED):
                return "definition"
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

    def _region_tie(self, rhs, regions: Regions) -> tuple:
        """Check that ``rhs`` is tied region by region (see :class:`Regions`); returns each
        region's condition with the values of the piecewise symbols there."""
        where = f"{self.key}: tied region by region"
        if not regions.meaning or not regions.cases:
            raise VerdictError(f"{where} needs the symbols' meaning and the regions")
        difference, signs = _cover(regions.cases, where)
        checked = [s for s in self._steps if not s.check.is_stated and s.check is not Check.COMPUTED]
        meaning = {k: _sympify(v) for k, v in regions.meaning.items()}
        names = {str(x) for e in (rhs, *meaning.values()) for x in _free(e)}
        names |= {str(x) for st in checked for e in (st.lhs, st.rhs) for x in _free(e)}
        pieces = []
        for case, sign in zip(regions.cases, signs, strict=True):
            assume, back = _assume(difference, sign, f"{where}: in {case}", avoid=names)
            values = {k: _substitute(v, assume) for k, v in meaning.items()}
            undecided = [k for k, v in values.items() if v.has(sp.Min, sp.Max, sp.Piecewise, sp.Abs, sp.sign)]
            if undecided:
                raise VerdictError(
                    f"{where}: in {case} the region does not decide {sorted(map(str, undecided))}"
                )
            # the sides of the steps taken for this region (or for every one), in it
            sides = {
                _substitute(_sympify(x).xreplace(meaning), assume)
                for st in checked
                if st.region is None or st.region == case
                for x in (st.lhs, st.rhs)
                if not isinstance(x, sp.MatrixBase)
            }
            for entry in _entries(rhs):
                piece = _substitute(entry.xreplace(meaning), assume)
                if piece not in sides:
                    raise VerdictError(
                        f"{where}: in {case} the result's piece {entry.xreplace(values)} is not a side of a "
                        "checked step taken for that region"
                    )
            pieces.append((case, tuple((k, v.xreplace(back)) for k, v in values.items())))
        return tuple(pieces)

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


def _substitute(expr, mapping: dict):
    """``expr`` with ``mapping`` put in; where a symbol replaced is a variable of a derivative
    (which xreplace cannot rename to an expression), by ``subs``, which keeps the meaning."""
    try:
        return expr.xreplace(mapping)
    except (ValueError, TypeError):
        return expr.subs(mapping)


def _free(expr) -> set:
    return set() if expr is None else set(_sympify(expr).free_symbols)


def _bound(expr) -> set:
    """The variables bound by the sums, products and integrals in ``expr``."""
    return {
        lim[0]
        for e in _entries(expr)
        for node in sp.preorder_traversal(e)
        if isinstance(node, _LIMITED)
        for lim in node.limits
    }


# the sign of a - b each kind of region allows: -1, 0, 1
_SIGNS = {sp.StrictLessThan: {-1}, sp.LessThan: {-1, 0}, sp.StrictGreaterThan: {1}, sp.GreaterThan: {0, 1}}


def _signs_of(case, where: str) -> tuple[sp.Expr, frozenset]:
    """The real difference ``a - b`` a region ``a < b`` (<=, >, >=, =) compares, and the
    signs of it the region allows."""
    if isinstance(case, sp.Equality):
        allowed = {0}
    elif type(case) in _SIGNS:
        allowed = _SIGNS[type(case)]
    else:
        raise VerdictError(
            f"{where}: a region is a relation a < b, a <= b, a > b, a >= b or a = b, not {case}"
        )
    difference = sp.expand(case.lhs - case.rhs)
    if difference.is_real is not True or not difference.free_symbols:
        raise VerdictError(
            f"{where}: the region compares {difference}, which is not a real variable quantity"
        )
    return difference, frozenset(allowed)


def _cover(cases, where: str) -> tuple[sp.Expr, list[frozenset]]:
    """The real difference the regions compare, and the signs of it each region allows;
    raises unless every region compares the same difference and together they allow all
    three signs."""
    difference, signs = None, []
    for case in cases:
        d, allowed = _signs_of(case, where)
        if difference is None:
            difference = d
        elif sp.expand(d + difference) == 0:
            allowed = frozenset(-a for a in allowed)
        elif sp.expand(d - difference) != 0:
            raise VerdictError(f"{where}: the regions compare different quantities, {difference} and {d}")
        signs.append(allowed)
    if set().union(*signs) != {-1, 0, 1}:
        raise VerdictError(f"{where}: the regions {', '.join(map(str, cases))} do not cover every case")
    return difference, signs


def _assume(
    difference: sp.Expr, signs: frozenset, where: str, avoid: Iterable[str] = ()
) -> tuple[dict, dict]:
    """A substitution that makes ``difference`` take only the given signs: one of its
    symbols solved for in terms of a new variable of that sign (the others keep theirs);
    and the new variable in terms of the old ones, to state what was found.  The new
    variable is a symbol named apart from ``avoid`` (so a check's cache key is the same
    from one run to the next) and from the difference's symbols."""
    back = {}
    if signs == {0}:
        u = sp.S.Zero
    elif signs in ({1}, {-1}, {0, 1}, {-1, 0}):
        sign = max(signs, key=abs)
        taken = set(avoid) | {str(x) for x in difference.free_symbols}
        name = "u"
        while name in taken:
            name += "'"
        fresh = sp.Symbol(name, positive=True) if 0 not in signs else sp.Symbol(name, nonnegative=True)
        u, back = sign * fresh, {fresh: difference / sign}
    else:
        raise VerdictError(f"{where}: a region that allows every sign assumes nothing")
    found = []
    for symbol in sorted(difference.free_symbols, key=sp.default_sort_key):
        if not isinstance(symbol, sp.Symbol):
            continue
        try:
            if sp.degree(difference, symbol) != 1:
                continue
        except sp.PolynomialError:  # not a polynomial in it
            continue
        solutions = sp.solve(sp.Eq(difference, u), symbol)
        if len(solutions) == 1:
            found.append((symbol, solutions[0]))
    # a symbol whose value keeps its assumptions (L' = L + u for L' >= L, L = L' + u for
    # L >= L'); any other is sound too (an assumption lost makes a check harder, not easier)
    for symbol, value in found:
        if all(getattr(value, f"is_{f}") is True for f in _FACTS if symbol.assumptions0.get(f)):
            return {symbol: value}, back
    if found:
        return dict(found[:1]), back
    raise VerdictError(f"{where}: cannot assume the region (no symbol of {difference} to solve for)")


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
