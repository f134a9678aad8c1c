"""Quadrature nodes on a curve: a smooth reparametrisation that clusters them where needed.

Nodes are uniform in a parameter t of [0, 2 pi); the curve's own parameter is
theta(t), the inverse of the cumulative node density

    C(theta) = w0 theta / (2 pi) + sum_b w_b Phi(theta - theta_b; kappa_b),
    Phi(x; kappa) = (x + 2 atan2(kappa sin x, 1 - kappa cos x)) / (2 pi),

whose derivative is a constant plus Poisson kernels (1 - kappa^2) / (2 pi (1 - 2 kappa
cos x + kappa^2)): each bump puts a fraction w_b of the nodes within about 1 - kappa_b of
theta_b.  C is analytic and periodic (less its linear part), so the trapezoidal rule in t
keeps its spectral convergence.  Bumps go where a neighbouring curve comes close (spacing
there a fraction of the gap, widening as the gap does: the bipolar-coordinate spacing) and
at the rounded corners of polygons.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from capsym.meniscus.shapes import Circle

__all__ = ["Bump", "CurveNodes", "place"]


@dataclass(frozen=True)
class Bump:
    """A fraction of a curve's nodes gathered about parameter ``at`` with half-width ``width``."""

    at: float
    width: float
    nodes: float  # how many nodes it holds


def _cumulative(theta, w0, bumps):
    c = w0 * theta / (2 * np.pi)
    dc = np.full(np.shape(theta), w0 / (2 * np.pi))
    for at, kappa, w in bumps:
        x = theta - at
        s, co = np.sin(x), np.cos(x)
        c = c + w * (x + 2 * np.arctan2(kappa * s, 1 - kappa * co)) / (2 * np.pi)
        dc = dc + w * (1 - kappa**2) / (2 * np.pi * (1 - 2 * kappa * co + kappa**2))
    return c, dc


def _invert(n, w0, bumps):
    """theta_j with C(theta_j) - C(0) = j / n, and dtheta/dt there."""
    target = np.arange(n) / n + _cumulative(np.zeros(1), w0, bumps)[0][0]
    lo, hi = np.full(n, -np.pi), np.full(n, 3 * np.pi)
    for _ in range(24):  # bisection into Newton's basin (C is increasing) ...
        mid = 0.5 * (lo + hi)
        below = _cumulative(mid, w0, bumps)[0] < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    theta = 0.5 * (lo + hi)
    for _ in range(8):  # ... then Newton to rounding
        c, dc = _cumulative(theta, w0, bumps)
        step = (c - target) / dc
        theta = theta - step
        if np.max(np.abs(step)) < 1e-15:
            break
    _, dc = _cumulative(theta, w0, bumps)
    return theta, 1 / (2 * np.pi * dc)


@dataclass
class CurveNodes:
    """Nodes on one curve: parameters, points, derivatives and weights.

    ``z`` the points, ``zt`` = dz/dt (t the uniform node parameter, spacing 2 pi / n),
    ``ds`` the arclength weights |zt| 2 pi / n, ``normal`` the unit normal pointing to the
    curve's right (out of a particle: into the liquid), ``theta`` the shape's parameter.
    """

    theta: np.ndarray
    z: np.ndarray
    zt: np.ndarray
    uniform: bool = False  # nodes uniform in the shape's own parameter
    #: the radius when the curve is a circle with uniform nodes (closed-form blocks apply)
    circle_radius: float | None = None

    @property
    def n(self) -> int:
        return self.z.size

    @property
    def dt(self) -> float:
        return 2 * np.pi / self.n

    @cached_property
    def speed(self) -> np.ndarray:
        return np.abs(self.zt)

    @cached_property
    def ds(self) -> np.ndarray:
        return self.speed * self.dt

    @cached_property
    def tangent(self) -> np.ndarray:
        return self.zt / self.speed

    @cached_property
    def normal(self) -> np.ndarray:
        return -1j * self.tangent

    def derivative(self, values: np.ndarray) -> np.ndarray:
        """d/dt of a periodic function sampled at the nodes (spectral; last axis)."""
        out = np.fft.ifft(_wavenumbers(self.n) * np.fft.fft(values, axis=-1), axis=-1)
        return out.real if np.isrealobj(values) else out


@lru_cache(maxsize=64)
def _wavenumbers(n: int) -> np.ndarray:
    """i k for the spectral derivative on n nodes (the Nyquist mode dropped); read-only."""
    k = np.fft.fftfreq(n, 1 / n)
    if n % 2 == 0:
        k[n // 2] = 0.0
    k = 1j * k
    k.flags.writeable = False
    return k


def place(shape, n_base: int, bumps: list[Bump], scale: float = 1.0, n: int | None = None) -> CurveNodes:
    """Nodes on ``shape``: n_base spread uniformly in its parameter plus the bumps, all times ``scale``.

    ``n`` forces the node count (the same map, e.g. a refinement of an existing set).
    """
    n_bumps = [b.nodes for b in bumps]
    if n is None:
        n = math.ceil(scale * (n_base + sum(n_bumps)))
        n += n % 2  # even counts: the FFT derivative's Nyquist mode is dropped symmetrically
    if not bumps:
        theta, dtheta = 2 * np.pi * np.arange(n) / n, np.ones(n)
    else:
        total = n_base + sum(n_bumps)
        spec = [(b.at, max(0.0, 1.0 - b.width), b.nodes / total) for b in bumps]
        theta, dtheta = _invert(n, n_base / total, spec)
    # a circle with uniform nodes: its self blocks and Dirichlet-to-Neumann map are closed forms
    radius = shape.radius if not bumps and isinstance(shape, Circle) else None
    return CurveNodes(
        theta=theta, z=shape.z(theta), zt=shape.dz(theta) * dtheta, uniform=not bumps, circle_radius=radius
    )
