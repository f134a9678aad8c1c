"""Input validation and evaluation shared by the numeric API.

Every public numeric function validates its arguments here (a ValueError naming the
argument, never a silent NaN) and then evaluates a generated function either in float64
over broadcast NumPy arrays or, with ``dps``, elementwise in mpmath at ``dps`` digits.
"""

from __future__ import annotations

import importlib
import math
from collections.abc import Callable

import numpy as np

__all__ = ["Arg", "evaluate"]


class Arg:
    """Validation of one argument: finite, optionally bounded, optionally an integer."""

    def __init__(self, lo=-math.inf, hi=math.inf, *, lo_open=False, hi_open=False, integer=False):
        self.lo, self.hi, self.lo_open, self.hi_open, self.integer = lo, hi, lo_open, hi_open, integer

    def admits(self, x: float) -> bool:
        if not math.isfinite(x) or (x <= self.lo if self.lo_open else x < self.lo):
            return False
        return not (x >= self.hi if self.hi_open else x > self.hi) and (not self.integer or x == int(x))

    def describe(self) -> str:
        kind = "an integer" if self.integer else "a finite number"
        name = {math.pi: "pi", math.pi / 2: "pi/2"}
        lo, hi = (name.get(x, f"{x:g}") for x in (self.lo, self.hi))
        if self.hi == math.inf:
            return kind if self.lo == -math.inf else f"{kind} {'>' if self.lo_open else '>='} {lo}"
        if self.lo == -math.inf:
            return f"{kind} {'<' if self.hi_open else '<='} {hi}"
        return f"{kind} in {'(' if self.lo_open else '['}{lo}, {hi}{')' if self.hi_open else ']'}"

    def validate(self, name: str, value, mp: bool) -> np.ndarray:
        if type(value) is float and not mp:  # the scalar fast path: no array is made
            if self.admits(value):
                return np.float64(value)
            raise ValueError(f"{name} must be {self.describe()}; got {value}")
        if mp:
            import mpmath

            try:
                array = np.vectorize(mpmath.mpf, otypes=[object])(np.asarray(value, dtype=object))
            except (TypeError, ValueError) as err:
                raise TypeError(f"{name} must be a real number or array of them; got {value!r}") from err
            finite = np.vectorize(mpmath.isfinite, otypes=[bool])(array)
        else:
            try:
                array = np.asarray(value, dtype=np.float64)
            except (TypeError, ValueError) as err:
                raise TypeError(f"{name} must be a real number or array of them; got {value!r}") from err
            finite = np.isfinite(array)
        bad = ~finite
        if not bad.any():
            below = array <= self.lo if self.lo_open else array < self.lo
            above = array >= self.hi if self.hi_open else array > self.hi
            bad = np.asarray(below | above, dtype=bool)
            if self.integer and not bad.any():
                bad = np.vectorize(lambda x: x != int(x), otypes=[bool])(array)
        if bad.any():
            first = array.flat[int(np.flatnonzero(bad)[0])]
            raise ValueError(f"{name} must be {self.describe()}; got {first}")
        return array


def evaluate(section: str, name: str, args: dict[str, tuple[object, Arg]], dps: int | None):
    """Validate ``args`` and evaluate the generated function ``name`` of ``section``."""
    mp = dps is not None
    if mp and (not isinstance(dps, int) or dps < 1):
        raise ValueError(f"dps must be a positive integer number of digits; got {dps!r}")
    values = [arg.validate(key, value, mp) for key, (value, arg) in args.items()]
    if not mp:
        function: Callable = getattr(importlib.import_module(f"capsym._generated.{section}"), name)
        out = function(*values)
        return out[()] if np.ndim(out) == 0 else out
    import mpmath

    function = getattr(importlib.import_module(f"capsym._generated.{section}_mp"), f"{name}_mp")
    with mpmath.workdps(dps):
        arrays = np.broadcast_arrays(*values)
        out = np.empty(arrays[0].shape, dtype=object)
        for index in np.ndindex(out.shape):
            out[index] = function(*(a[index] for a in arrays))
    return out[()] if out.ndim == 0 else out
