"""Contact-line data: the pinned height on a footprint, as a function on its curve.

A ``Height`` is evaluated on a shape at parameters theta (see ``capsym.meniscus.shapes``)
and returns the pinned height there (length).  The helpers build the data people use:

- ``quadrupole(h, alpha)``: h cos 2(phi - alpha), phi the polar angle of the contact-line
  point about the shape's centre, from the x axis;
- ``elliptic_quadrupole(H)``: H cos 2 eta on an ``Ellipse``, eta its elliptic angle in its
  own frame (tips at eta = 0, pi), so H > 0 raises the tips; it turns with the ellipse;
- ``undulation(n, amplitude, phase)``: amplitude cos n(phi - phase);
- ``fourier(coefficients)``: Re sum_n c_n e^{i n theta} in the shape's own parameter;
- ``samples(values)``: heights at M points uniform in the shape's parameter (their
  trigonometric interpolant, which must resolve them);
- a number: a flat contact line at that height; a vectorised callable of theta; or the sum
  of any of these (``+``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from capsym.meniscus.shapes import Ellipse, Shape
from capsym.meniscus.shapes import _real as _number

__all__ = ["Height", "as_height", "elliptic_quadrupole", "fourier", "quadrupole", "samples", "undulation"]


class Height:
    """Pinned contact-line height, evaluated on a shape at its parameters theta."""

    def on(self, shape: Shape, theta: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    #: highest Fourier mode in the polar angle, or None if unknown (sets starting nodes)
    bandwidth: int | None = None

    def __add__(self, other):
        return _Sum((self, as_height(other)))

    __radd__ = __add__

    def rotated(self, angle: float) -> Height:
        """The same data on a particle turned by ``angle`` (counter-clockwise)."""
        return self


@dataclass(frozen=True)
class _Sum(Height):
    parts: tuple

    def on(self, shape, theta):
        return sum(p.on(shape, theta) for p in self.parts)

    @property
    def bandwidth(self):
        b = [p.bandwidth for p in self.parts]
        return None if None in b else max(b)

    def rotated(self, angle):
        return _Sum(tuple(p.rotated(angle) for p in self.parts))


@dataclass(frozen=True)
class Constant(Height):
    value: float
    bandwidth: int = 0

    def on(self, shape, theta):
        return np.full(np.shape(theta), self.value)


@dataclass(frozen=True)
class Undulation(Height):
    """amplitude cos n (phi - phase), phi the polar angle about the shape's centre."""

    n: int
    amplitude: float
    phase: float = 0.0

    @property
    def bandwidth(self):
        return self.n

    def on(self, shape, theta):
        return self.amplitude * np.cos(self.n * (shape.polar_angle(theta) - self.phase))

    def rotated(self, angle):
        return Undulation(self.n, self.amplitude, self.phase + angle)


@dataclass(frozen=True)
class EllipticQuadrupole(Height):
    """H cos 2 eta on an Ellipse, eta its elliptic angle (the shape's own parameter)."""

    H: float
    bandwidth: int = 2

    def on(self, shape, theta):
        if not isinstance(shape, Ellipse):
            raise ValueError(f"elliptic_quadrupole needs an Ellipse footprint; got {type(shape).__name__}")
        return self.H * np.cos(2 * np.asarray(theta))


@dataclass(frozen=True)
class Function(Height):
    """A vectorised callable of the shape's parameter theta."""

    function: Callable

    def on(self, shape, theta):
        try:
            out = np.asarray(self.function(theta), dtype=float)
        except (TypeError, ValueError) as err:
            raise TypeError(f"the height callable must return real numbers: {err}") from err
        if out.shape != np.shape(theta):
            raise ValueError(
                f"the height callable must return an array of theta's shape {np.shape(theta)}; got {out.shape}"
            )
        if not np.all(np.isfinite(out)):
            raise ValueError("the height callable returned a non-finite value")
        return out


@dataclass(frozen=True)
class Fourier(Height):
    """Re sum_n c_n e^{i n theta}, theta the shape's own parameter (c_0 real or not: its real part)."""

    coefficients: tuple

    @property
    def bandwidth(self):
        return len(self.coefficients) - 1

    def on(self, shape, theta):
        theta = np.asarray(theta, dtype=float)
        n = np.arange(len(self.coefficients))
        return np.real(np.exp(1j * np.multiply.outer(theta, n)) @ np.asarray(self.coefficients))


def fourier(coefficients) -> Height:
    """Height Re sum_n c_n e^{i n theta} (c_n complex, length units) in the shape's parameter."""
    try:
        c = np.asarray(coefficients, dtype=complex).ravel()
    except (TypeError, ValueError) as err:
        raise TypeError(f"coefficients must be numbers; got {coefficients!r}") from err
    if c.size == 0 or not np.all(np.isfinite(c)):
        raise ValueError("coefficients must be a non-empty list of finite numbers")
    return Fourier(tuple(c))


def samples(values) -> Height:
    """Heights at M points theta_j = 2 pi j / M of the shape's parameter, trigonometrically interpolated.

    M must be at least 3 and the samples must be resolved: their top third of Fourier modes
    below 1e-9 of the largest (otherwise the data are ambiguous between the samples).
    """
    try:
        v = np.asarray(values, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"values must be real numbers; got {values!r}") from err
    if v.ndim != 1 or v.size < 3:
        raise ValueError(f"values must be a 1-d array of at least 3 heights; got shape {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError("values must be finite")
    m = v.size
    c = np.fft.rfft(v) / m
    top = np.abs(c).max()
    k = np.arange(c.size)
    if top > 0 and np.abs(c[k >= m / 3]).max(initial=0.0) > 1e-9 * top:
        raise ValueError(
            f"the {m} samples do not resolve the contact-line data (their top third of Fourier modes "
            "reaches {:.1e} of the largest): give more samples".format(np.abs(c[k >= m / 3]).max() / top)
        )
    coef = 2 * c
    coef[0] = c[0]
    if m % 2 == 0:
        coef[-1] = c[-1]
    return Fourier(tuple(coef))


def quadrupole(h, alpha=0.0) -> Height:
    """The polar quadrupole h cos 2(phi - alpha) (h in length, alpha in radians)."""
    return Undulation(2, _number("h", h), _number("alpha", alpha))


def undulation(n, amplitude, phase=0.0) -> Height:
    """``n`` waves round the contact line: amplitude cos n (phi - phase)."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 0:
        raise ValueError(f"n must be a non-negative integer number of waves; got {n!r}")
    return Undulation(int(n), _number("amplitude", amplitude), _number("phase", phase))


def elliptic_quadrupole(H) -> Height:
    """H cos 2 eta on an ellipse (eta its elliptic angle): H > 0 raises the tips."""
    return EllipticQuadrupole(_number("H", H))


def as_height(value) -> Height:
    """A Height from a Height, a number or a vectorised callable of theta."""
    if isinstance(value, Height):
        return value
    if callable(value):
        return Function(value)
    return Constant(_number("height", value))
