"""Input validation and evaluation shared by the numeric API.

Every public numeric function validates its arguments here and then evaluates a generated
function either in float64 over broadcast NumPy arrays or, with ``dps``, elementwise in
mpmath at ``dps`` digits.  The contract, the same for every function:

* ``TypeError`` naming the argument for None, strings, bools, complex numbers and arrays
  of them (a bool is not a length, and a complex part would be silently dropped);
* ``ValueError`` naming the argument and the allowed range for a value out of range or
  not finite, and naming the arguments whose shapes do not broadcast together;
* :class:`ResultOverflow` (a ``ValueError`` and an ``OverflowError``) naming the quantity
  when finite inputs give a result float64 cannot hold: no nan or inf is ever returned.
"""

from __future__ import annotations

import functools
import importlib
import inspect
import math
import numbers
from collections.abc import Callable

import numpy as np

__all__ = [
    "ANGLE_MAX",
    "Arg",
    "ResultOverflow",
    "broadcast_shape",
    "evaluate",
    "finite",
    "real_array",
    "shapes_named",
]

#: the largest |angle| (radians) accepted for an orientation: beyond ~1e15 the spacing of
#: float64 numbers is a sizeable fraction of a turn, so the value names no orientation
ANGLE_MAX = 1e15


class ResultOverflow(ValueError, OverflowError):
    """Finite inputs whose result is outside float64 (or not a number): the message names it."""


def _reject(name: str, value, mp: bool = False) -> None:
    """TypeError for what is not a real number: None, str, bytes, bool, complex.

    With ``mp`` a string is a decimal number given exactly (``"0.1"``), as mpmath takes it.
    """
    if mp and isinstance(value, str):
        return
    if value is None or isinstance(value, str | bytes | bool | np.bool_ | complex | np.complexfloating):
        got = "None" if value is None else f"{type(value).__name__} {value!r}"
        raise TypeError(f"{name} must be a real number or array of them; got {got}")


def _element_kind(x) -> bool:
    """Whether one element of an object array is a real number."""
    if x is None or isinstance(x, bool | np.bool_ | str | bytes):
        return False
    return isinstance(x, numbers.Real) or type(x).__name__ == "mpf"


def _element_kind_mp(x) -> bool:
    return isinstance(x, str) or _element_kind(x)


def real_array(name: str, value, mp: bool = False):
    """``value`` as a float64 array (object array of mpf if ``mp``), or a TypeError naming it."""
    _reject(name, value, mp)
    try:
        raw = value if isinstance(value, np.ndarray) else np.asarray(value)
    except (TypeError, ValueError) as err:  # ragged lists
        raise TypeError(f"{name} must be a real number or array of them; got {value!r}") from err
    kind = raw.dtype.kind
    if mp and kind == "U":
        raw, kind = raw.astype(object), "O"
    element = _element_kind_mp if mp else _element_kind
    if kind in "bcUSVMm" or (kind == "O" and not all(map(element, raw.flat))):
        what = {"b": "bool", "c": "complex", "U": "str", "S": "bytes"}.get(kind, "non-numeric")
        raise TypeError(f"{name} must be a real number or array of them; got {what} values")
    if mp:
        import mpmath

        try:
            return np.vectorize(mpmath.mpf, otypes=[object])(np.asarray(raw, dtype=object))
        except (TypeError, ValueError) as err:  # a string that is not a real number
            raise TypeError(f"{name} must be a real number or array of them; got {value!r}") from err
    try:
        return np.asarray(raw, dtype=np.float64)
    except OverflowError as err:  # Python ints beyond float64
        raise ValueError(f"{name} must be a finite number; got a value beyond float64") from err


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
        name = {math.pi: "pi", math.pi / 2: "pi/2", -math.pi / 2: "-pi/2"}
        lo, hi = (name.get(x, f"{x:g}") for x in (self.lo, self.hi))
        if self.hi == math.inf:
            return kind if self.lo == -math.inf else f"{kind} {'>' if self.lo_open else '>='} {lo}"
        if self.lo == -math.inf:
            return f"{kind} {'<' if self.hi_open else '<='} {hi}"
        return f"{kind} in {'(' if self.lo_open else '['}{lo}, {hi}{')' if self.hi_open else ']'}"

    def validate(self, name: str, value, mp: bool) -> np.ndarray:
        kind = type(value)
        if kind is float and not mp:  # the scalar fast path: no array is made
            if self.admits(value):
                return np.float64(value)
            raise ValueError(f"{name} must be {self.describe()}; got {value}")
        if kind is int and not mp:
            try:
                x = float(value)
            except OverflowError:
                raise ValueError(f"{name} must be {self.describe()}; got an integer beyond float64") from None
            if self.admits(x):
                return np.float64(x)
            raise ValueError(f"{name} must be {self.describe()}; got {value}")
        array = real_array(name, value, mp)
        if mp:
            import mpmath

            finite = np.vectorize(mpmath.isfinite, otypes=[bool])(array)
        else:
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


#: an orientation in radians: finite and |angle| <= ANGLE_MAX
ANGLE = Arg(-ANGLE_MAX, ANGLE_MAX)


def broadcast_shape(named: dict):
    """The common shape of the named arrays, or a ValueError naming each one's shape."""
    try:
        return np.broadcast_shapes(*(np.shape(v) for v in named.values()))
    except ValueError:
        shapes = ", ".join(f"{k} {np.shape(v)}" for k, v in named.items() if np.ndim(v))
        raise ValueError(f"arguments do not broadcast together: shapes {shapes}") from None


def shapes_named(function: Callable) -> Callable:
    """Decorate a public function so that NumPy's anonymous broadcasting error names the
    arguments; nothing is added to a call that succeeds but a frame."""

    @functools.wraps(function)
    def named(*args, **kwargs):
        try:
            return function(*args, **kwargs)
        except ValueError as err:
            if "broadcast" not in str(err):
                raise
            bound = inspect.signature(function).bind(*args, **kwargs)
            arrays = {
                k: v for k, v in bound.arguments.items() if not isinstance(v, str | bytes) and np.ndim(v)
            }
            broadcast_shape(arrays)  # raises, naming this function's own arguments
            raise

    return named


def finite(quantity: str, out, inputs: dict | None = None, hint: str = "rescale the units"):
    """``out`` if every value is finite, else a ResultOverflow naming ``quantity``.

    ``inputs`` (name -> value) lets the message give the first offending point.
    """
    if type(out) is float or type(out) is np.float64:  # the scalar fast path
        if math.isfinite(out):
            return out
    else:
        values = np.asarray(out)
        if values.dtype.kind == "O" or np.isfinite(values).all():
            return out
    where = ""
    if inputs:
        flat = np.asarray(out)
        index = np.unravel_index(int(np.flatnonzero(~np.isfinite(flat))[0]), flat.shape) if flat.ndim else ()
        point = []
        for k, v in inputs.items():
            v = np.asarray(v)
            try:
                x = np.broadcast_to(v, flat.shape)[index] if flat.ndim and v.ndim else v.ravel()[0]
            except ValueError:
                x = v.ravel()[0]
            point.append(f"{k}={float(np.real(x)):.6g}")
        where = " at " + ", ".join(point)
    raise ResultOverflow(
        f"{quantity} is not representable in float64{where}: the inputs are too large or too"
        f" small for this quantity; {hint}"
    )


def evaluate(section: str, name: str, args: dict[str, tuple[object, Arg]], dps: int | None):
    """Validate ``args`` and evaluate the generated function ``name`` of ``section``.

    Shapes that do not broadcast are named by the public function's :func:`shapes_named`;
    a result that is not finite raises :class:`ResultOverflow` (NumPy may warn first).
    """
    mp = dps is not None
    if mp and (isinstance(dps, bool) or not isinstance(dps, int) or dps < 1):
        raise ValueError(f"dps must be a positive integer number of digits; got {dps!r}")
    values = [arg.validate(key, value, mp) for key, (value, arg) in args.items()]
    if not mp:
        out = getattr(importlib.import_module(f"capsym._generated.{section}"), name)(*values)
        if type(out) is np.float64:  # one point: the fast path
            if math.isfinite(out):
                return out
        else:
            out = out[()] if np.ndim(out) == 0 else out
            if np.isfinite(out).all():
                return out
        inputs = dict(zip(args, values, strict=True))
        return finite(f"{section}.{name}", out, inputs, "rescale the units, or use dps= for mpmath")
    import mpmath

    broadcast_shape(dict(zip(args, values, strict=True)))
    function = getattr(importlib.import_module(f"capsym._generated.{section}_mp"), f"{name}_mp")
    with mpmath.workdps(dps):
        arrays = np.broadcast_arrays(*values)
        out = np.empty(arrays[0].shape, dtype=object)
        for index in np.ndindex(out.shape):
            out[index] = function(*(a[index] for a in arrays))
    return out[()] if out.ndim == 0 else out
