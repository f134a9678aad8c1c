"""How a step is checked: symbolic identity, exact integral, series order, numeric spot check.

Each checker takes the two sides of a relation and returns a :class:`Outcome`, or raises
:class:`CheckFailed` with the residual.  Vectors and matrices are compared entrywise.
"""

from __future__ import annotations

import enum
import random
from dataclasses import dataclass

import mpmath
import sympy as sp
from sympy.simplify.fu import TR8

__all__ = ["Check", "CheckFailed", "Outcome", "exact_integrals", "is_zero", "run_check"]


class Check(enum.Enum):
    """The kinds of evidence a step can carry, strongest first."""

    PREMISE = "premise"
    IDENTITY = "symbolic identity"
    INTEGRAL = "exact integral"
    SERIES = "series to stated order"
    NUMERIC = "numeric spot check"

    @property
    def is_proof(self) -> bool:
        """A numeric spot check is evidence, never a proof; a premise is assumed."""
        return self in (Check.IDENTITY, Check.INTEGRAL, Check.SERIES)


class CheckFailed(Exception):
    """A relation did not check; carries the residual that was not zero."""

    def __init__(self, message: str, residual: sp.Basic | None = None):
        super().__init__(message)
        self.residual = residual


@dataclass(frozen=True)
class Outcome:
    """What a successful check established, in words fit for the LaTeX record."""

    check: Check
    detail: str = ""


# -- symbolic zero -------------------------------------------------------------------------


def _entries(expr: sp.Basic) -> list[sp.Expr]:
    if isinstance(expr, sp.MatrixBase):
        return list(expr)
    return [expr]


def _double_angles(expr: sp.Expr) -> sp.Expr:
    """Replace each angle x by 2x and expand: half angles become whole, which
    ``expand_trig`` can reduce.  An identity in x holds iff it holds in 2x."""
    angles = {s for f in expr.atoms(sp.sin, sp.cos, sp.tan) for s in f.free_symbols}
    doubled = sp.expand(sp.expand_trig(expr.subs({s: 2 * s for s in angles}, simultaneous=True)))
    return sp.expand(doubled.subs({sp.sin(s) ** 2: 1 - sp.cos(s) ** 2 for s in angles}))


def _series_terms_zero(expr: sp.Expr) -> bool:
    """Sums over one index with one range vanish if, gathered into one sum, the summand
    does, and so does what lies outside them (a sufficient condition)."""
    sums = expr.atoms(sp.Sum)
    if len({s.limits for s in sums}) != 1:
        return False
    inside, outside = sp.S.Zero, sp.S.Zero
    for term in sp.Add.make_args(sp.expand(expr)):
        factor, rest = term.as_independent(sp.Sum, as_Add=False)
        if isinstance(rest, sp.Sum):
            inside += factor * rest.function
        elif rest == 1:
            outside += term
        else:
            return False
    return _zero(outside) and _zero(inside)


def _zero(expr: sp.Expr) -> bool:
    """True if ``expr`` simplifies to zero; tries cheap rewrites before ``simplify``."""
    if expr == 0:
        return True
    if expr.has(sp.Sum) and _series_terms_zero(expr):
        return True
    rewrites = (sp.expand, sp.cancel, lambda e: sp.expand(sp.expand_trig(e)), _double_angles, sp.trigsimp)
    for rewrite in rewrites:
        if rewrite(expr) == 0:
            return True
    # simplify may return an equivalent expression that is not literally 0 (e.g. a
    # Piecewise); only an exact 0 counts.
    if sp.simplify(expr) == 0:
        return True
    # trigonometric and hyperbolic functions of the same arguments mixed (a conformal map):
    # in exponentials they become rational functions
    hyperbolic = (sp.sinh, sp.cosh, sp.tanh, sp.coth, sp.cot, sp.tan)
    return any(expr.has(f) for f in hyperbolic) and sp.simplify(sp.together(expr.rewrite(sp.exp))) == 0


def is_zero(expr: sp.Basic) -> bool:
    """Whether every entry of ``expr`` is symbolically zero."""
    return all(_zero(e) for e in _entries(expr))


def _difference(lhs: sp.Basic, rhs: sp.Basic) -> sp.Basic:
    if isinstance(lhs, sp.MatrixBase) != isinstance(rhs, sp.MatrixBase):
        raise CheckFailed("one side is a vector and the other a scalar")
    if isinstance(lhs, sp.MatrixBase) and lhs.shape != rhs.shape:
        raise CheckFailed(f"shapes differ: {lhs.shape} and {rhs.shape}")
    return lhs - rhs


# -- exact integrals ------------------------------------------------------------------------


def _integrate_one(integral: sp.Integral) -> sp.Expr:
    # Products of trigonometric functions of symbolic integer multiples of an angle defeat
    # SymPy's integrator; product-to-sum first turns them into single cosines and sines.
    integrand = TR8(sp.expand(integral.function))
    result = sp.integrate(sp.expand(integrand), *integral.limits)
    if result.has(sp.Integral):
        raise CheckFailed(f"SymPy could not evaluate {integral}")
    return result


def exact_integrals(expr: sp.Basic) -> sp.Basic:
    """Evaluate every ``Integral`` in ``expr`` exactly, innermost first."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(exact_integrals)
    return expr.replace(lambda e: isinstance(e, sp.Integral), _integrate_one)


# -- checkers ------------------------------------------------------------------------------


def _derivatives(expr: sp.Basic) -> sp.Basic:
    """Evaluate derivatives, substitutions and limits kept unevaluated so the record reads well."""
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(_derivatives)
    return expr.replace(
        lambda e: isinstance(e, sp.Derivative | sp.Subs | sp.Limit), lambda e: e.doit(deep=False)
    )


def _identity(lhs, rhs, **_):
    residual = _difference(_derivatives(lhs), _derivatives(rhs))
    if not is_zero(residual):
        raise CheckFailed("the two sides are not identical", residual)
    return Outcome(Check.IDENTITY)


def _integral(lhs, rhs, **_):
    if not (lhs.has(sp.Integral) or rhs.has(sp.Integral)):
        raise CheckFailed("an integral check needs an Integral on one side")
    residual = _difference(exact_integrals(lhs), exact_integrals(rhs))
    if not is_zero(residual):
        raise CheckFailed("the evaluated integral differs from the stated value", residual)
    return Outcome(Check.INTEGRAL)


def _series(lhs, rhs, *, order, **_):
    """``lhs - rhs = O(eps**n)`` for ``order = (eps, n)``."""
    eps, n = order
    residual = _difference(_derivatives(lhs), _derivatives(rhs))
    for entry in _entries(residual):
        truncated = sp.series(entry, eps, 0, n).removeO()
        if not _zero(truncated):
            raise CheckFailed(f"the sides differ below order {eps}**{n}", truncated)
    return Outcome(Check.SERIES, f"to $O({sp.latex(eps)}^{{{n}}})$")


def _sample(symbol: sp.Symbol, rng: random.Random) -> mpmath.mpf:
    """A random value consistent with the symbol's assumptions."""
    x = mpmath.mpf(rng.uniform(0.3, 1.7))
    if symbol.is_integer:
        return mpmath.mpf(rng.randint(2, 6))
    if symbol.is_positive or symbol.is_nonnegative:
        return x
    return x if rng.random() < 0.5 else -x


def _numeric(lhs, rhs, *, points=4, dps=40, seed=0, **_):
    """Evaluate the residual at seeded random points at ``dps`` digits (never a proof)."""
    residual = _difference(lhs, rhs)
    symbols = sorted(residual.free_symbols, key=sp.default_sort_key)
    rng = random.Random(seed)
    tolerance = mpmath.mpf(10) ** (-(dps - 10))
    with mpmath.workdps(dps):
        for _ in range(points):
            values = {s: _sample(s, rng) for s in symbols}
            for entry, left in zip(_entries(residual), _entries(lhs), strict=True):
                value = sp.N(entry.subs(values), dps)
                scale = max(1, abs(complex(sp.N(left.subs(values), 15))))
                if not value.is_number or abs(complex(value)) > tolerance * scale:
                    raise CheckFailed(f"residual {value} at {values}", entry)
    return Outcome(Check.NUMERIC, f"{points} seeded random points at {dps} digits")


_CHECKERS = {
    Check.IDENTITY: _identity,
    Check.INTEGRAL: _integral,
    Check.SERIES: _series,
    Check.NUMERIC: _numeric,
}


def run_check(check: Check, lhs: sp.Basic, rhs: sp.Basic, **options) -> Outcome:
    """Check ``lhs = rhs`` by the given method; raises :class:`CheckFailed` if it fails."""
    if check is Check.PREMISE:
        return Outcome(Check.PREMISE)
    lhs, rhs = (x if isinstance(x, sp.MatrixBase) else sp.sympify(x) for x in (lhs, rhs))
    return _CHECKERS[check](lhs, rhs, **options)
