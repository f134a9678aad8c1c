"""An exact integral confirmed independently: both sides evaluated by mpmath quadrature.

SymPy's closed form of an integral is checked against the stated value symbolically; this
module evaluates the stated relation a second way, with no use of SymPy's integrator: every
``Integral`` by mpmath's tanh-sinh quadrature (nested for a multiple integral, innermost
variable first), at seeded sample points of the free symbols drawn inside the ranges their
assumptions and the step's conditions (``where``) allow.  The points and the difference
found are returned as evidence, to be recorded with the step.
"""

from __future__ import annotations

import random
from collections.abc import Iterable

import mpmath
import sympy as sp

__all__ = ["QuadratureFailed", "confirm"]


class QuadratureFailed(Exception):
    """The sides differ at a sample point, or could not be evaluated there."""


def _draw(symbol: sp.Symbol, rng: random.Random) -> sp.Expr:
    """A real value of the symbol's sign (either sign without one); an integer of magnitude
    2 to 6 for an integer (an integral's value may change at 0 or 1, a special case a step
    states on its own)."""
    negative = bool(symbol.is_negative or symbol.is_nonpositive)
    signed = negative or bool(symbol.is_positive or symbol.is_nonnegative)
    sign = -1 if negative else 1 if signed else rng.choice((-1, 1))
    if symbol.is_integer:
        return sp.Integer(sign * rng.randint(2, 6))
    # exact rationals: the sides are then evaluated to the working precision, not a Float's
    return sign * sp.Rational(rng.randint(300, 1700), 1000)


def _points(symbols, where: Iterable[sp.Basic], count: int, seed: int) -> list[dict]:
    """``count`` points at which every condition of ``where`` holds (rejection sampling)."""
    conditions = list(where)
    if not symbols:
        return [{}]
    rng = random.Random(seed)
    found = []
    for _ in range(200 * count):
        values = {s: _draw(s, rng) for s in symbols}
        if all(bool(c.subs(values)) for c in conditions):
            found.append(values)
            if len(found) == count:
                return found
    raise QuadratureFailed(f"no sample point satisfies {conditions} (tried {200 * count})")


def _mp(value: sp.Basic) -> mpmath.mpc:
    value = sp.N(value, mpmath.mp.dps)
    if not value.is_number or value.has(sp.nan, sp.zoo, sp.oo, -sp.oo):
        raise QuadratureFailed(f"not a finite number: {value}")
    re_, im_ = value.as_real_imag()
    return mpmath.mpc(mpmath.mpf(str(sp.N(re_, mpmath.mp.dps))), mpmath.mpf(str(sp.N(im_, mpmath.mp.dps))))


def _bound(b: sp.Basic, outer: list, env: dict):
    if b is sp.oo:
        return mpmath.inf
    if b is -sp.oo:
        return -mpmath.inf
    return mpmath.re(_mp(b.xreplace({v: sp.Float(str(env[v]), mpmath.mp.dps) for v in outer if v in env})))


class _Scale:
    """The largest integrand seen: the size against which a zero value is judged."""

    def __init__(self):
        self.largest = mpmath.mpf(0)

    def seen(self, y):
        a = abs(y)
        if a > self.largest:
            self.largest = a
        return y


def _integral(integral: sp.Integral, scale: _Scale) -> mpmath.mpc:
    limits = integral.limits
    if any(len(lim) != 3 for lim in limits):
        raise QuadratureFailed(f"an indefinite integral has no value to compare: {integral}")
    variables = [lim[0] for lim in limits]
    f = integral.function
    if f.has(sp.Integral):

        def integrand(*xs):
            values = {
                v: sp.Float(str(mpmath.re(x)), mpmath.mp.dps) for v, x in zip(variables, xs, strict=True)
            }
            return _value(f.xreplace(values), scale)
    else:
        # what does not depend on the variables (a Bessel function of the parameters) once;
        # common subexpressions (the cos k phi of a trigonometric polynomial) once per node
        integrand = sp.lambdify(variables, f.evalf(mpmath.mp.dps), modules="mpmath", cse=True)

    def nested(k: int, env: dict):
        x, lower, upper = limits[k]
        outer = variables[k + 1 :]
        lo, hi = _bound(lower, outer, env), _bound(upper, outer, env)
        # Gauss-Legendre: the integrands are smooth on their ranges (an end-point singularity
        # or an infinite range is left to tanh-sinh), and it needs fewer nodes per digit
        method = "gauss-legendre" if lo != hi and all(mpmath.isfinite(b) for b in (lo, hi)) else "tanh-sinh"
        if k == 0:
            rest = [env[v] for v in variables[1:]]
            return mpmath.quad(lambda t: scale.seen(integrand(t, *rest)), [lo, hi], method=method)
        return mpmath.quad(lambda t: nested(k - 1, {**env, x: t}), [lo, hi], method=method)

    return mpmath.mpmathify(nested(len(limits) - 1, {}))


def _value(expr: sp.Basic, scale: _Scale) -> mpmath.mpc:
    """The number ``expr`` (free of free symbols) with each outermost Integral by quadrature."""

    def numeric(e):
        if isinstance(e, sp.Integral):
            v = _integral(e, scale)
            return sp.Float(str(mpmath.re(v)), mpmath.mp.dps) + sp.I * sp.Float(
                str(mpmath.im(v)), mpmath.mp.dps
            )
        if not e.args or not e.has(sp.Integral):
            return e
        return e.func(*(numeric(a) for a in e.args))

    return _mp(numeric(expr))


#: digits for a multiple integral: nested quadrature at 40 digits costs 10-60 s of CPU per
#: step (the product of the nodes), at 20 digits under a second or two
MULTIPLE_DPS = 40


def confirm(lhs: sp.Basic, rhs: sp.Basic, *, where=(), points: int = 2, dps: int = 40, seed: int = 0) -> str:
    """Evaluate ``lhs`` and ``rhs`` by quadrature at ``points`` seeded sample points.

    ``dps`` digits for single integrals, :data:`MULTIPLE_DPS` where a multiple one occurs.

    Each difference must lie below ``10**-(3 dps / 4)`` times the larger of the sides and the
    largest integrand met (an absolute tolerance for a value that is exactly 0).  Returns the
    evidence in words; raises :class:`QuadratureFailed` otherwise.
    """
    entries = list(zip(_flat(lhs), _flat(rhs), strict=True))
    symbols = sorted(
        set().union(*(sp.sympify(e).free_symbols for pair in entries for e in pair)), key=sp.default_sort_key
    )
    multiple = any(
        len(i.limits) > 1 or i.function.has(sp.Integral)
        for pair in entries
        for e in pair
        for i in e.atoms(sp.Integral)
    )
    dps = min(dps, MULTIPLE_DPS) if multiple else dps
    tolerance = mpmath.mpf(10) ** (-((3 * dps) // 4))
    worst = mpmath.mpf(0)
    shown = []
    with mpmath.workdps(dps + 5):
        for values in _points(symbols, where, points, seed):
            for left, right in entries:
                scale = _Scale()
                try:
                    a, b = _value(left.xreplace(values), scale), _value(right.xreplace(values), scale)
                except (TypeError, ValueError, ZeroDivisionError) as why:
                    raise QuadratureFailed(f"quadrature could not evaluate the sides: {why}") from None
                size = max(abs(a), abs(b), scale.largest)
                gap = abs(a - b)
                if not mpmath.isfinite(gap) or gap > tolerance * size:
                    at = {str(k): float(v) for k, v in values.items()}
                    raise QuadratureFailed(
                        f"by quadrature the sides differ by {mpmath.nstr(gap, 3)} (size {mpmath.nstr(size, 3)}) at {at}"
                    )
                worst = max(worst, gap / size if size else gap)
            shown.append(
                ", ".join(f"${sp.latex(k)} = {sp.N(v, 4)}$" for k, v in values.items()) or "no free symbol"
            )
    where_ = "; ".join(shown)
    return (
        f"confirmed by quadrature at {dps} digits at {points} points ({where_}): "
        f"relative difference at most {mpmath.nstr(worst, 2)}"
    )


def _flat(x):
    return list(x) if isinstance(x, sp.MatrixBase) else [sp.sympify(x)]
