"""Contact-line footprints: closed curves in the plane, each with a periodic parameter.

Every shape is a smooth closed curve z(theta) = x + i y, counter-clockwise, with theta in
[0, 2 pi) and dz/dtheta known in closed form (or spectrally, for a sampled curve): the
boundary-integral solver puts its nodes at a smooth reparametrisation of theta, so the
trapezoidal rule converges spectrally on every shape.  The parameter is the polar angle
about the centre for a circle, the elliptic angle eta in the ellipse's own frame, and the
polar angle about the centroid for a (rounded, convex) polygon.

Units: any length unit; angles in radians.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

__all__ = ["Circle", "Curve", "Ellipse", "Polygon", "Shape"]


def _point(name: str, value) -> np.ndarray:
    try:
        p = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"{name} must be a pair of numbers (x, y); got {value!r}") from err
    if p.shape != (2,) or not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be a pair of finite numbers (x, y); got {value!r}")
    return p


def _real(name: str, value) -> float:
    """A finite real number, or a TypeError / ValueError naming ``name``."""
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise TypeError(f"{name} must be a real number; got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be finite; got {value}")
    return value


def _positive(name: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise TypeError(f"{name} must be a number; got {value!r}")
    value = float(value)
    if not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0; got {value}")
    return value


class Shape:
    """A closed counter-clockwise curve with a periodic parameter theta in [0, 2 pi)."""

    centre: np.ndarray

    def z(self, theta: np.ndarray) -> np.ndarray:
        """Points x + i y at the parameters ``theta``."""
        raise NotImplementedError

    def dz(self, theta: np.ndarray) -> np.ndarray:
        """dz/dtheta at ``theta``."""
        raise NotImplementedError

    @property
    def area(self) -> float:
        """Enclosed area, (1/2) int (x dy - y dx), by the spectrally accurate trapezoidal rule."""
        theta = 2 * np.pi * np.arange(self._resolution) / self._resolution
        z, dz = self.z(theta), self.dz(theta)
        return float(0.5 * np.mean(np.imag(np.conj(z - complex(*self.centre)) * dz)) * 2 * np.pi)

    @property
    def size(self) -> float:
        """Largest distance from the centre to the curve (length)."""
        theta = 2 * np.pi * np.arange(self._resolution) / self._resolution
        return float(np.max(np.abs(self.z(theta) - complex(*self.centre))))

    #: nodes that resolve the curve's own geometry to rounding (the solver starts here)
    base_nodes: int = 32
    _resolution: int = 512

    def points(self, n: int) -> np.ndarray:
        """``n`` boundary points, counter-clockwise, uniform in the parameter: shape (n, 2)."""
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 3:
            raise ValueError(f"n must be an integer >= 3; got {n!r}")
        z = self.z(2 * np.pi * np.arange(n) / n)
        return np.column_stack([z.real, z.imag])

    def polar_angle(self, theta: np.ndarray) -> np.ndarray:
        """The polar angle about the centre, from the x axis, of the points at ``theta``."""
        return np.angle(self.z(theta) - complex(*self.centre))

    def corners(self) -> list[tuple[float, float]]:
        """(parameter, half-width in the parameter) of regions that need extra nodes."""
        return []

    def moved(self, shift=(0.0, 0.0), rotation: float = 0.0, about=(0.0, 0.0)) -> Shape:
        """A copy translated by ``shift`` after rotating by ``rotation`` about ``about``."""
        raise NotImplementedError


def _rotate(p: np.ndarray, rotation: float, about) -> np.ndarray:
    c = complex(*about)
    w = (complex(*p) - c) * np.exp(1j * rotation) + c
    return np.array([w.real, w.imag])


@dataclass(frozen=True)
class Circle(Shape):
    """The circle of radius ``radius`` about ``centre``; theta is the polar angle phi."""

    centre: np.ndarray
    radius: float
    base_nodes: int = field(default=24, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "centre", _point("centre", self.centre))
        object.__setattr__(self, "radius", _positive("radius", self.radius))

    def z(self, theta):
        return complex(*self.centre) + self.radius * np.exp(1j * np.asarray(theta))

    def dz(self, theta):
        return 1j * self.radius * np.exp(1j * np.asarray(theta))

    @property
    def area(self) -> float:
        return math.pi * self.radius**2

    @property
    def size(self) -> float:
        return self.radius

    def polar_angle(self, theta):
        return np.asarray(theta, dtype=float)

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        return Circle(_rotate(self.centre, rotation, about) + _point("shift", shift), self.radius)


@dataclass(frozen=True)
class Ellipse(Shape):
    """The ellipse with semi-axes ``a`` >= ``b``, major axis at ``angle`` from the x axis.

    theta is the elliptic angle eta in the ellipse's frame: x' = a cos eta, y' = b sin eta,
    so the tips are at eta = 0 and pi.  It is also the angle of the elliptic coordinates
    about the foci, in which every exterior harmonic mode is smooth: uniform nodes in eta
    are the natural ones.
    """

    centre: np.ndarray
    a: float
    b: float
    angle: float = 0.0
    base_nodes: int = field(default=32, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "centre", _point("centre", self.centre))
        object.__setattr__(self, "a", _positive("a", self.a))
        object.__setattr__(self, "b", _positive("b", self.b))
        if self.b > self.a:
            raise ValueError(
                f"an Ellipse needs a >= b (a is the major semi-axis); got a={self.a}, b={self.b}"
            )
        angle = self.angle
        if isinstance(angle, bool) or not isinstance(angle, int | float | np.integer | np.floating):
            raise TypeError(f"angle must be a number; got {angle!r}")
        if not math.isfinite(angle):
            raise ValueError(f"angle must be finite; got {angle}")
        object.__setattr__(self, "angle", float(angle))
        # the exterior modes decay as exp(-2 xi0 m) per node spacing: nodes ~ 1 / xi0
        xi0 = math.atanh(self.b / self.a) if self.b < self.a else math.inf
        object.__setattr__(self, "base_nodes", int(max(32, min(4096, 8 * math.ceil(4 / min(xi0, 1.0))))))

    def z(self, theta):
        t = np.asarray(theta)
        return complex(*self.centre) + np.exp(1j * self.angle) * (
            self.a * np.cos(t) + 1j * self.b * np.sin(t)
        )

    def dz(self, theta):
        t = np.asarray(theta)
        return np.exp(1j * self.angle) * (-self.a * np.sin(t) + 1j * self.b * np.cos(t))

    @property
    def area(self) -> float:
        return math.pi * self.a * self.b

    @property
    def size(self) -> float:
        return self.a

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        centre = _rotate(self.centre, rotation, about) + _point("shift", shift)
        return Ellipse(centre, self.a, self.b, self.angle + rotation)


@dataclass(frozen=True)
class Polygon(Shape):
    """A convex polygon with rounded corners, vertices counter-clockwise.

    The corners are rounded analytically: the curve is the level set
    sum_i exp(k (n_i . x - d_i)) = 1 of the edges' half-planes n_i . x <= d_i, with
    k = sqrt(2) / corner_radius, so that a right-angled corner has radius of curvature
    ``corner_radius`` at its tip, the edges stay straight to within exp(-k d) at distance d
    from a corner, and the curve is analytic (the solver converges spectrally on it).  A
    sharp corner (corner_radius=0) is not accepted: the rounding is what the solver
    resolves, and it is reported (``corner_radius``) with every solution.  theta is the
    polar angle about the vertices' centroid.
    """

    vertices: np.ndarray
    corner_radius: float
    centre: np.ndarray = field(init=False)
    base_nodes: int = field(default=64, repr=False)

    def __post_init__(self):
        try:
            v = np.asarray(self.vertices, dtype=float)
        except (TypeError, ValueError) as err:
            raise TypeError(f"vertices must be an (n, 2) array of numbers; got {self.vertices!r}") from err
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3 or not np.all(np.isfinite(v)):
            raise ValueError(
                f"vertices must be an (n, 2) array of finite numbers, n >= 3; got shape {v.shape}"
            )
        edges = np.roll(v, -1, axis=0) - v
        lengths = np.hypot(edges[:, 0], edges[:, 1])
        if np.any(lengths <= 0):
            raise ValueError("vertices must be distinct: a polygon edge has zero length")
        cross = edges[:, 0] * np.roll(edges[:, 1], -1) - edges[:, 1] * np.roll(edges[:, 0], -1)
        if np.any(cross <= 0):
            raise ValueError(
                "vertices must be a convex polygon listed counter-clockwise (non-convex and "
                "self-intersecting footprints: use Curve)"
            )
        r = self.corner_radius
        if isinstance(r, bool) or not isinstance(r, int | float | np.integer | np.floating):
            raise TypeError(f"corner_radius must be a number; got {r!r}")
        r = float(r)
        if not (math.isfinite(r) and r > 0):
            raise ValueError(
                f"corner_radius must be > 0 (sharp corners are rounded, and the rounding is "
                f"reported); got {r}"
            )
        if r > 0.25 * lengths.min():
            raise ValueError(
                f"corner_radius must be <= a quarter of the shortest edge, {0.25 * lengths.min():g}"
            )
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "corner_radius", r)
        object.__setattr__(self, "centre", v.mean(axis=0))
        normals = np.column_stack([edges[:, 1], -edges[:, 0]]) / lengths[:, None]
        offsets = np.einsum("ij,ij->i", normals, v)
        object.__setattr__(self, "_normals", normals)
        object.__setattr__(self, "_offsets", offsets - normals @ self.centre)
        object.__setattr__(self, "_k", math.sqrt(2) / r)
        object.__setattr__(self, "base_nodes", 64)
        object.__setattr__(self, "_resolution", int(min(2**16, 2 ** np.ceil(np.log2(64 * self.size / r)))))

    def _radius(self, theta):
        """r(theta) on the level set, by Newton's method from the polygon's own radius."""
        u = np.stack([np.cos(theta), np.sin(theta)], axis=-1)
        proj = u @ self._normals.T  # (..., n_edges)
        with np.errstate(divide="ignore"):
            r = np.min(np.where(proj > 0, self._offsets / np.where(proj > 0, proj, 1), np.inf), axis=-1)
        k = self._k
        for _ in range(60):
            arg = k * (r[..., None] * proj - self._offsets)
            top = arg.max(axis=-1, keepdims=True)
            w = np.exp(arg - top)
            s = w.sum(axis=-1)
            g = (np.log(s) + top[..., 0]) / k  # LSE / k: zero on the curve
            gr = (w * proj).sum(axis=-1) / s
            step = g / gr
            r = r - step
            if np.max(np.abs(step)) < 1e-15 * np.max(r):
                break
        return r, proj, u

    def _weights(self, theta):
        r, proj, u = self._radius(theta)
        arg = self._k * (r[..., None] * proj - self._offsets)
        w = np.exp(arg - arg.max(axis=-1, keepdims=True))
        return r, w / w.sum(axis=-1, keepdims=True), u

    def z(self, theta):
        theta = np.asarray(theta, dtype=float)
        r, _, _ = self._radius(theta)
        return complex(*self.centre) + r * np.exp(1j * theta)

    def dz(self, theta):
        theta = np.asarray(theta, dtype=float)
        r, w, u = self._weights(theta)
        du = np.stack([-np.sin(theta), np.cos(theta)], axis=-1)
        # implicit differentiation of sum_i w_i (r u . n_i - d_i) = 0 (weights normalised)
        dr = -r * (w * (du @ self._normals.T)).sum(axis=-1) / (w * (u @ self._normals.T)).sum(axis=-1)
        return (dr + 1j * r) * np.exp(1j * theta)

    def corners(self):
        out = []
        for v in self.vertices:
            d = v - self.centre
            out.append((float(np.arctan2(d[1], d[0])), float(self.corner_radius / np.hypot(*d))))
        return out

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        v = np.array([_rotate(p, rotation, about) for p in self.vertices]) + _point("shift", shift)
        return Polygon(v, self.corner_radius)


@dataclass(frozen=True)
class Curve(Shape):
    """A smooth closed curve from samples or from a callable.

    ``points_or_callable`` is either an (M, 2) array of points, counter-clockwise and
    uniform in some periodic parameter (the curve is their trigonometric interpolant; M
    large enough that it is resolved), or a vectorised callable ``theta -> (x, y)`` on
    [0, 2 pi), sampled at 1024 points.  The curve must be simple (not self-intersecting);
    ``centre`` (default: the centroid of the samples) must lie inside it.
    """

    points_or_callable: object
    centre: np.ndarray = None
    samples: int = 1024

    def __post_init__(self):
        src = self.points_or_callable
        if callable(src):
            t = 2 * np.pi * np.arange(self.samples) / self.samples
            try:
                xy = np.asarray(src(t), dtype=float)
            except (TypeError, ValueError) as err:
                raise TypeError(f"the curve callable must return (x, y) arrays of numbers: {err}") from err
            if xy.shape == (self.samples, 2):
                xy = xy.T
            if xy.shape != (2, self.samples):
                raise ValueError(
                    f"the curve callable must return (x, y), each of shape theta.shape; got {xy.shape}"
                )
            zs = xy[0] + 1j * xy[1]
        else:
            try:
                xy = np.asarray(src, dtype=float)
            except (TypeError, ValueError) as err:
                raise TypeError(f"points must be an (M, 2) array of numbers; got {src!r}") from err
            if xy.ndim != 2 or xy.shape[1] != 2 or xy.shape[0] < 8:
                raise ValueError(f"points must be an (M, 2) array with M >= 8; got shape {xy.shape}")
            zs = xy[:, 0] + 1j * xy[:, 1]
        if not np.all(np.isfinite(zs)):
            raise ValueError("the curve's points must be finite")
        if abs(zs[0] - zs[-1]) < 1e-12 * np.max(np.abs(zs - zs.mean())):
            zs = zs[:-1]  # a closed list repeating its first point
        m = zs.size
        coef = np.fft.fft(zs) / m
        k = np.fft.fftfreq(m, 1 / m)
        tail = np.abs(coef[np.abs(k) >= m // 3]).max(initial=0.0)
        if tail > 1e-9 * np.abs(coef).max():
            raise ValueError(
                "the curve is not resolved by its samples (its trigonometric interpolant's "
                f"top third of modes is {tail / np.abs(coef).max():.1e} of the largest): give more "
                "points, or a smooth callable"
            )
        area = 0.5 * np.mean(np.imag(np.conj(zs) * np.fft.ifft(1j * k * coef) * m)) * 2 * np.pi
        if area <= 0:
            raise ValueError("the curve must run counter-clockwise (its signed area is not positive)")
        centre = zs.mean() if self.centre is None else complex(*_point("centre", self.centre))
        object.__setattr__(self, "centre", np.array([centre.real, centre.imag]))
        object.__setattr__(self, "_coef", coef)
        object.__setattr__(self, "_k", k)
        # a simple curve: no two non-adjacent samples closer than they are to their neighbours
        fine = np.fft.ifft(coef * m) if m >= 256 else self.z(2 * np.pi * np.arange(256) / 256)
        seg = np.abs(np.diff(np.append(fine, fine[0])))
        dist = np.abs(fine[:, None] - fine[None, :])
        n = fine.size
        idx = np.arange(n)
        near = np.minimum(np.abs(idx[:, None] - idx[None, :]), n - np.abs(idx[:, None] - idx[None, :])) > 3
        if np.any(dist[near] < 0.5 * seg.max()):
            raise ValueError("the curve intersects itself (or nearly touches itself)")
        object.__setattr__(
            self,
            "base_nodes",
            int(min(4096, max(32, 2 * np.count_nonzero(np.abs(coef) > 1e-15 * np.abs(coef).max())))),
        )

    def z(self, theta):
        theta = np.asarray(theta, dtype=float)
        return np.exp(1j * np.multiply.outer(theta, self._k)) @ self._coef

    def dz(self, theta):
        theta = np.asarray(theta, dtype=float)
        return np.exp(1j * np.multiply.outer(theta, self._k)) @ (1j * self._k * self._coef)

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        t = 2 * np.pi * np.arange(self._coef.size) / self._coef.size
        w = (
            (self.z(t) - complex(*about)) * np.exp(1j * rotation)
            + complex(*about)
            + complex(*_point("shift", shift))
        )
        return Curve(np.column_stack([w.real, w.imag]), centre=_rotate(self.centre, rotation, about) + shift)
