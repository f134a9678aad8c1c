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

from capsym.engine.quadrature import QuadratureFailed, confirm

__all__ = ["Check", "CheckFailed", "Outcome", "bound_violations", "exact_integrals", "is_zero", "run_check"]


class Check(enum.Enum):
    """The kinds of evidence a step can carry, strongest first."""

    PREMISE = "premise"
    DEFINITION = "definition"
    IDENTITY = "symbolic identity"
    BY_RESULT = "by result"
    INTEGRAL = "exact integral"
    SERIES = "series to stated order"
    NUMERIC = "numeric spot check"
    COMPUTED = "computed by SymPy"

    @property
    def is_proof(self) -> bool:
        """A numeric spot check is evidence, never a proof; a premise is assumed and a
        definition chosen; a step whose sides SymPy built identical (one computed from the
        other) checks nothing.  A step by a result is an identity once that result's
        relation is substituted: a proof relative to the result, which it uses."""
        return self in (Check.IDENTITY, Check.BY_RESULT, Check.INTEGRAL, Check.SERIES)

    @property
    def is_stated(self) -> bool:
        """A premise or a definition: stated, not checked, and listed among the premises."""
        return self in (Check.PREMISE, Check.DEFINITION)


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
#
# Every rewrite below is an equivalence under the symbols' assumptions (or, for the sum
# rule, a sufficient condition), so a residual it reduces to 0 is zero; a residual none of
# them reduces is not accepted.


def _entries(expr: sp.Basic) -> list[sp.Expr]:
    if isinstance(expr, sp.MatrixBase):
        return list(expr)
    return [expr]


_LIMITED = (sp.Sum, sp.Product, sp.Integral)


def _bound_dummy(e: sp.Basic, lim: tuple) -> sp.Dummy:
    """A fresh variable for a limit of ``e`` with only what its range implies: a declared
    assumption of the bound variable (say positive) need not hold over the range summed or
    integrated, and a rewrite that used it would be unsound."""
    var, *bounds = lim
    if len(bounds) != 2:  # an indefinite integral: the variable keeps its own assumptions
        return sp.Dummy(var.name, **var.assumptions0)
    lower, upper = bounds
    if isinstance(e, sp.Integral):
        facts = _sign_facts(lower, upper)
        if lower.is_extended_real and upper.is_extended_real:
            facts["real"] = True
        return sp.Dummy(var.name, **facts)
    return _index_dummy(lower, upper)


_FACTS = ("integer", "positive", "nonnegative", "negative", "nonpositive", "real", "even", "odd", "prime")


def bound_violations(expr: sp.Basic) -> list[str]:
    """Bound variables declared with an assumption their range does not imply (say a
    positive index summed from -3): SymPy may already have used it when the expression was
    built, which no later renaming undoes.  For an integral, positive on a range that
    starts at 0 is allowed (an end point has measure zero)."""
    found = []
    for e in _entries(expr):
        for node in sp.preorder_traversal(e):
            if not isinstance(node, _LIMITED):
                continue
            for lim in node.limits:
                if not isinstance(lim[0], sp.Symbol) or len(lim) != 3:
                    continue
                implied = _bound_dummy(node, lim)
                for fact in _FACTS:
                    if lim[0].assumptions0.get(fact) and not getattr(implied, f"is_{fact}"):
                        if isinstance(node, sp.Integral) and fact == "positive" and implied.is_nonnegative:
                            continue
                        found.append(f"{lim[0]} is declared {fact} but ranges over [{lim[1]}, {lim[2]}]")
    return found


def _rename_bound(expr: sp.Basic) -> sp.Basic:
    """Each bound variable of a definite sum, product or integral renamed to a dummy with
    the assumptions its range implies, so no rewrite can confuse it with a free symbol of
    the same name or use an assumption the range does not support.

    The renaming is canonical (alpha-equivalence): the dummy depends only on the kind of
    the binder, how many binders enclose it and its bounds, so two integrals over the same
    range that differ only in the name of their variable become the same expression, and
    integrals over different ranges never share a variable.  Binders at the same depth
    have disjoint scopes, so sharing a dummy between them captures nothing; a binder
    inside another is one level deeper and gets a dummy of its own.  The variable of an
    indefinite integral is free in its value and is never renamed.
    """
    dummies: dict[tuple, sp.Dummy] = {}

    def walk(e: sp.Basic, depth: int) -> sp.Basic:
        if not isinstance(e, sp.Basic) or not e.args:
            return e
        if isinstance(e, _LIMITED) and all(
            isinstance(lim[0], sp.Symbol) and len(lim) == 3 for lim in e.limits
        ):
            mapping, limits = {}, [None] * len(e.limits)
            level = depth
            for k in reversed(range(len(e.limits))):  # outermost first: a bound may name outer ones
                var, lower, upper = e.limits[k]
                lower, upper = (walk(b.xreplace(mapping), level) for b in (lower, upper))
                key = (type(e).__name__, level, lower, upper)
                if key not in dummies:
                    dummy = _bound_dummy(e, (var, lower, upper))
                    dummies[key] = dummy
                mapping[var] = dummies[key]
                limits[k] = (dummies[key], lower, upper)
                level += 1
            # the body's own binders rename what they bind after this one (shadowing holds)
            return e.func(walk(e.function.xreplace(mapping), level), *limits)
        args = tuple(walk(a, depth) for a in e.args)
        return e.func(*args) if args != e.args else e

    return walk(sp.sympify(expr), 0)


def _nonfinite(expr: sp.Basic) -> bool:
    """Whether nan, zoo or an infinity occurs outside the limits of a sum or integral."""
    if expr in (sp.nan, sp.zoo, sp.oo, -sp.oo):
        return True
    if isinstance(expr, _LIMITED):
        return _nonfinite(expr.function)  # a bound may be infinite
    if isinstance(expr, sp.Order):
        return False
    return any(_nonfinite(a) for a in expr.args if isinstance(a, sp.Basic))


def _doubles_safely(s: sp.Basic) -> bool:
    """Whether ``x -> 2x`` is a valid change of variable for ``s``: every value y it may
    take has y/2 among its values too (true for real, positive, ... symbols; false for an
    integer, whose half need not be one)."""
    return isinstance(s, sp.Symbol) and s.is_integer is not True


def _double_angles(expr: sp.Expr) -> sp.Expr:
    """Replace each free angle x by 2x and expand: half angles become whole, which
    ``expand_trig`` can reduce.  An identity for all x holds iff it holds for all 2x, so only
    symbols whose halves are admissible values are doubled (never an integer)."""
    inside = {s for f in expr.atoms(sp.sin, sp.cos, sp.tan) for s in f.free_symbols}
    angles = {s for s in inside & expr.free_symbols if _doubles_safely(s)}
    if not angles:
        return expr
    doubled = sp.expand(sp.expand_trig(expr.subs({s: 2 * s for s in angles}, simultaneous=True)))
    return sp.expand(doubled.subs({sp.sin(s) ** 2: 1 - sp.cos(s) ** 2 for s in angles}))


def _sign_facts(lower: sp.Expr, upper: sp.Expr) -> dict[str, bool]:
    """The sign of every point between two bounds (in either order): that of both bounds
    when they share it.  A reversed sum (Karr's convention) runs over the points strictly
    between its bounds, which share it too."""

    def both(fact: str) -> bool:
        return all(
            getattr(b, f"is_{fact}")
            or (b is sp.oo and fact in ("positive", "nonnegative"))
            or (b is -sp.oo and fact in ("negative", "nonpositive"))
            for b in (lower, upper)
        )

    for fact in ("positive", "nonnegative", "negative", "nonpositive"):
        if both(fact):
            return {fact: True}
    return {}


def _index_dummy(lower: sp.Expr, upper: sp.Expr) -> sp.Dummy:
    """A summation index with only what its range implies: an integer when the lower bound
    is one (the index steps by 1 from it), and the sign both bounds share."""
    facts = _sign_facts(lower, upper)
    if lower.is_integer and (upper.is_integer or upper is sp.oo):
        facts["integer"] = True
    return sp.Dummy("i", **facts)


def _bound_terms_zero(expr: sp.Expr, kind: type) -> bool:
    """A sufficient condition: definite sums (or integrals) over the same ranges, gathered
    into one by linearity, have a zero summand (integrand), and what lies outside every one
    of them is zero.

    The bound variables are already canonical (``_rename_bound``): binders over the same
    ranges share them, each with only the assumptions its range implies, and binders over
    different ranges do not.  Only factors free of the bound variables move inside, so a
    free symbol named like one is never captured.  The sums and integrals are treated as
    formal: each is taken to exist.
    """
    groups: dict[tuple, sp.Expr] = {}
    outside = sp.S.Zero
    for term in sp.Add.make_args(sp.expand(expr)):
        factor, rest = term.as_independent(kind, as_Add=False)
        if rest == 1:
            outside += term
            continue
        if not isinstance(rest, kind) or factor.has(kind):
            return False
        if not all(len(lim) == 3 for lim in rest.limits):
            return False  # an indefinite integral: its variable is free in its value
        if factor.free_symbols & {lim[0] for lim in rest.limits}:
            return False
        groups[rest.limits] = groups.get(rest.limits, sp.S.Zero) + factor * rest.function
    return _zero(outside) and all(_zero(inside) for inside in groups.values())


def _zero(expr: sp.Expr) -> bool:
    """True if ``expr`` reduces to exactly zero by one of the equivalences below."""
    if expr == 0:
        return True
    if _nonfinite(expr):
        return False
    if any(expr.has(kind) and _bound_terms_zero(expr, kind) for kind in (sp.Sum, sp.Integral)):
        return True
    rewrites = (
        sp.expand,
        sp.cancel,
        lambda e: sp.expand(sp.expand_trig(e)),
        _double_angles,
        sp.trigsimp,
    )
    for rewrite in rewrites:
        if rewrite(expr) == 0:
            return True
    # trigonometric and hyperbolic functions of the same arguments mixed (a conformal map):
    # in exponentials they become rational functions.  Tried before simplify alone, which
    # spends seconds failing on them; the order changes what it costs, not what is accepted.
    hyperbolic = (sp.sinh, sp.cosh, sp.tanh, sp.coth, sp.cot, sp.tan)
    if any(expr.has(f) for f in hyperbolic) and sp.simplify(sp.together(expr.rewrite(sp.exp))) == 0:
        return True
    # simplify may return an equivalent expression that is not literally 0 (e.g. a
    # Piecewise); only an exact 0 counts.
    return sp.simplify(expr) == 0


def is_zero(expr: sp.Basic) -> bool:
    """Whether every entry of ``expr`` is symbolically zero (finite, and reduced to 0)."""
    return all(_zero(_rename_bound(sp.sympify(e))) for e in _entries(expr))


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
    integral = _rename_bound(integral)  # the variables carry what their ranges imply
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


def _finite(residual: sp.Basic, what: str) -> None:
    for entry in _entries(residual):
        if _nonfinite(entry):
            raise CheckFailed(f"{what} is not finite (nan, zoo or an infinity)", entry)


def _identity(lhs, rhs, **_):
    residual = _difference(_derivatives(lhs), _derivatives(rhs))
    _finite(residual, "the residual")
    if not is_zero(residual):
        raise CheckFailed("the two sides are not identical", residual)
    return Outcome(Check.IDENTITY)


def _integral(lhs, rhs, *, where=(), **_):
    """Evaluated exactly by SymPy and compared symbolically, then confirmed independently
    by quadrature at sample points inside ``where`` (relations the free symbols satisfy
    beyond their assumptions, say a pole kept outside the range)."""
    if not (lhs.has(sp.Integral) or rhs.has(sp.Integral)):
        raise CheckFailed("an integral check needs an Integral on one side")
    residual = _difference(exact_integrals(lhs), exact_integrals(rhs))
    _finite(residual, "the evaluated residual")
    if not is_zero(residual):
        raise CheckFailed("the evaluated integral differs from the stated value", residual)
    try:
        evidence = confirm(lhs, rhs, where=where)
    except QuadratureFailed as why:
        raise CheckFailed(f"the exact value is not confirmed: {why}", residual) from None
    return Outcome(Check.INTEGRAL, evidence)


def _series(lhs, rhs, *, order=None, **_):
    """``lhs - rhs = O(eps**n)`` for ``order = (eps, n)``, ``eps -> 0+``."""
    if order is None or len(order) != 2:
        raise CheckFailed("a series check needs order=(symbol, n)")
    eps, n = order
    if not isinstance(eps, sp.Symbol) or not (sp.sympify(n).is_integer and sp.sympify(n) >= 1):
        raise CheckFailed(f"order=({eps}, {n}) needs a symbol and a positive integer")
    residual = _difference(_derivatives(lhs), _derivatives(rhs))
    for entry in _entries(residual):
        truncated = sp.series(entry, eps, 0, n).removeO()
        _finite(truncated, f"the series of the residual below order {eps}**{n}")
        if not is_zero(truncated):
            raise CheckFailed(f"the sides differ below order {eps}**{n}", truncated)
    return Outcome(Check.SERIES, f"to $O({sp.latex(eps)}^{{{n}}})$")


def _sample(symbol: sp.Symbol, rng: random.Random, point: int) -> sp.Expr:
    """A random value consistent with the symbol's assumptions: complex unless it is real,
    of its sign when it has one, an integer (of magnitude 2 to 6) when it is one.  Without
    a sign, the first point is positive, the second negative, the others random."""
    negative = bool(symbol.is_negative or symbol.is_nonpositive)
    signed = negative or bool(symbol.is_positive or symbol.is_nonnegative)
    free_sign = (1, -1)[point] if point < 2 else rng.choice((-1, 1))
    sign = -1 if negative else 1 if signed else free_sign
    if symbol.is_integer:
        return sp.Integer(sign * rng.randint(2, 6))
    x = sp.Float(rng.uniform(0.3, 1.7), 50)
    if signed or symbol.is_real:
        return sign * x
    return x * sp.exp(sp.I * sp.Float(rng.uniform(-3, 3), 50))


def _magnitude(expr: sp.Basic, dps: int) -> mpmath.mpf:
    """|expr| at ``dps`` digits; raises if it is not a finite number."""
    value = sp.N(expr, dps)
    try:
        if not value.is_number or value.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
            raise ValueError
        re_, im_ = (mpmath.mpf(str(sp.N(p, dps))) for p in value.as_real_imag())
    except (TypeError, ValueError):
        raise CheckFailed(f"not a finite number at the sample point: {value}", expr) from None
    z = mpmath.mpc(re_, im_)
    if not mpmath.isfinite(z):
        raise CheckFailed(f"not a finite number at the sample point: {value}", expr)
    return abs(z)


_MIN_DPS = 20


def _numeric(lhs, rhs, *, points=4, dps=40, seed=0, **_):
    """Evaluate the residual at seeded random points at ``dps`` digits (never a proof).

    Each point must give finite sides and a residual below ``10**-(3 dps / 4)`` of the
    larger side (below ``10**-15`` at the least ``dps`` of 20)."""
    if int(points) < 2:
        raise CheckFailed(f"a numeric check needs at least 2 points, not {points}")
    if int(dps) < _MIN_DPS:
        raise CheckFailed(f"a numeric check needs at least {_MIN_DPS} digits, not {dps}")
    residual = _difference(lhs, rhs)
    symbols = sorted(residual.free_symbols, key=sp.default_sort_key)
    rng = random.Random(seed)
    tolerance = mpmath.mpf(10) ** (-((3 * dps) // 4))
    with mpmath.workdps(dps + 10):
        for point in range(points):
            values = {s: _sample(s, rng, point) for s in symbols}
            sides = zip(_entries(residual), _entries(lhs), _entries(rhs), strict=True)
            for entry, left, right in sides:
                value = _magnitude(entry.subs(values), dps)
                scale = max(_magnitude(left.subs(values), 15), _magnitude(right.subs(values), 15))
                if value > tolerance * scale or (scale == 0 and value > tolerance):
                    shown = {str(k): sp.N(v, 6) for k, v in values.items()}
                    raise CheckFailed(f"residual of size {mpmath.nstr(value, 5)} at {shown}", entry)
    return Outcome(Check.NUMERIC, f"{points} seeded random points at {dps} digits")


_CHECKERS = {
    Check.IDENTITY: _identity,
    Check.INTEGRAL: _integral,
    Check.SERIES: _series,
    Check.NUMERIC: _numeric,
}


def run_check(check: Check, lhs: sp.Basic, rhs: sp.Basic, **options) -> Outcome:
    """Check ``lhs = rhs`` by the given method; raises :class:`CheckFailed` if it fails."""
    if check not in _CHECKERS:  # premises, definitions and computed sides are recorded;
        # a step by a result is checked by the derivation, which substitutes the result
        raise ValueError(f"{check.value!r} is recorded, not checked")
    lhs, rhs = (x if isinstance(x, sp.MatrixBase) else sp.sympify(x) for x in (lhs, rhs))
    violations = bound_violations(lhs) + bound_violations(rhs)
    if violations:
        raise CheckFailed(
            "a bound variable's assumptions do not hold over its range: " + "; ".join(violations)
        )
    return _CHECKERS[check](lhs, rhs, **options)
