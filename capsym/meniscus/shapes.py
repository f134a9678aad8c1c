"""Contact-line footprints: closed curves in the plane, each with a periodic parameter.

Every shape is a smooth closed curve z(theta) = x + i y, counter-clockwise, with theta in
[0, 2 pi) and dz/dtheta known in closed form (or spectrally, for a sampled curve): the
boundary-integral solver puts its nodes at a smooth reparametrisation of theta, so the
trapezoidal rule converges spectrally on every smooth shape.  The parameter is the polar
angle about the centre for a circle, the elliptic angle eta in the ellipse's own frame, the
polar angle about the vertices' mean for a convex polygon smoothed analytically, and a
graded arclength for a polygon rounded by exact arcs (C^1 only: a high algebraic order).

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


#: grading at the ends of every arc and segment of a polygon rounded by arcs: ds/dtheta
#: grows from a floor like u^(p-1) (u the piece's own parameter), so the curvature jump at
#: the arc ends is pushed to high order in theta (see ``Polygon``)
_GRADE = 7
_FLOOR = 1e-3


def _vertices(value) -> np.ndarray:
    try:
        v = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise TypeError(f"vertices must be an (n, 2) array of numbers; got {value!r}") from err
    if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3 or not np.all(np.isfinite(v)):
        raise ValueError(f"vertices must be an (n, 2) array of finite numbers, n >= 3; got shape {v.shape}")
    return v


def _segments_cross(p, q, a, b) -> bool:
    """Whether the closed segments pq and ab share a point (exact predicates up to rounding)."""

    def orient(o, s, t):
        return (s[0] - o[0]) * (t[1] - o[1]) - (s[1] - o[1]) * (t[0] - o[0])

    def on(o, s, t):  # t on the segment os, given collinear
        return min(o[0], s[0]) <= t[0] <= max(o[0], s[0]) and min(o[1], s[1]) <= t[1] <= max(o[1], s[1])

    d1, d2, d3, d4 = orient(a, b, p), orient(a, b, q), orient(p, q, a), orient(p, q, b)
    if ((d1 > 0 > d2) or (d1 < 0 < d2)) and ((d3 > 0 > d4) or (d3 < 0 < d4)):
        return True
    return (
        (d1 == 0 and on(a, b, p))
        or (d2 == 0 and on(a, b, q))
        or (d3 == 0 and on(p, q, a))
        or (d4 == 0 and on(p, q, b))
    )


def _check_simple(v: np.ndarray) -> None:
    """A ValueError naming two edges that cross or touch (edge k runs from vertex k to k + 1)."""
    n = len(v)
    for i in range(n):
        for j in range(i + 2, n):
            if i == 0 and j == n - 1:
                continue  # adjacent through vertex 0
            if _segments_cross(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]):
                raise ValueError(
                    f"the polygon intersects itself: edge {i} (vertices {i}-{(i + 1) % n}) and edge {j} "
                    f"(vertices {j}-{(j + 1) % n}) cross or touch"
                )


@dataclass(frozen=True)
class Polygon(Shape):
    """A simple polygon with rounded corners, vertices counter-clockwise.

    Two roundings, chosen by ``rounding`` (default: ``"smooth"`` for a convex polygon,
    ``"arcs"`` otherwise):

    ``"arcs"``, any simple polygon (an L, a cross, a star): every corner, convex or reflex,
    is cut by the circular arc of radius ``corner_radius`` tangent to both its edges.  The
    curve is exact arcs and straight segments, C^1 with curvature jumps at the arc ends
    (``arcs`` lists each corner's arc, ``perimeter`` the length).  theta is a graded
    parameter: each piece (segment or arc) of length L_k takes a share W_k ~ L_k^(1/p) of
    [0, 2 pi), and within it the arclength is s = c0 W_k u + (L_k - c0 W_k) I_u(p, p), with
    u in [0, 1] the piece's own parameter and I the regularised incomplete beta function,
    p = 7: ds/dtheta falls to the floor c0 (1e-3 of the mean) at every arc end, which
    clusters the nodes there and makes z(theta) smooth to high order in theta, so the
    trapezoidal rule converges at a high algebraic order despite the curvature jumps.
    theta = 0 is the start of edge 0's straight part; the centre is the polygon's area
    centroid (or, if that falls outside, the inside point of greatest clearance among the
    centroids of the triangles at the convex vertices).

    ``"smooth"``, convex polygons only: the level set sum_i exp(k (n_i . x - d_i)) = 1 of
    the edges' half-planes n_i . x <= d_i, k = sqrt(2) / corner_radius, so that a
    right-angled corner has radius of curvature ``corner_radius`` at its tip, the edges
    stay straight to within exp(-k d) at distance d from a corner, and the curve is
    analytic (the solver converges spectrally on it); theta is the polar angle about the
    vertices' mean, which is the centre.

    A sharp corner (corner_radius=0) is not accepted: the rounding is what the solver
    resolves, and it is reported (``corner_radius``, ``rounding``).  Self-intersecting
    polygons, fewer than 3 vertices, a radius whose arcs do not fit on an edge: a
    ValueError naming the vertex or edge (edge k runs from vertex k to vertex k + 1).
    """

    vertices: np.ndarray
    corner_radius: float
    rounding: str | None = None
    centre: np.ndarray = field(init=False)
    base_nodes: int = field(default=64, repr=False)

    def __post_init__(self):
        v = _vertices(self.vertices)
        n = len(v)
        edges = np.roll(v, -1, axis=0) - v
        lengths = np.hypot(edges[:, 0], edges[:, 1])
        for k in np.flatnonzero(lengths <= 0):
            raise ValueError(f"vertices {k} and {(k + 1) % n} coincide: edge {k} has zero length")
        r = self.corner_radius
        if isinstance(r, bool) or not isinstance(r, int | float | np.integer | np.floating):
            raise TypeError(f"corner_radius must be a number; got {r!r}")
        r = float(r)
        if not (math.isfinite(r) and r > 0):
            raise ValueError(
                f"corner_radius must be > 0 (sharp corners are rounded, and the rounding is reported); got {r}"
            )
        u = edges / lengths[:, None]
        u_in = np.roll(u, 1, axis=0)  # the edge arriving at vertex k
        cross = u_in[:, 0] * u[:, 1] - u_in[:, 1] * u[:, 0]
        dot = np.einsum("ij,ij->i", u_in, u)
        for k in range(n):
            if abs(cross[k]) < 1e-12:
                what = "is collinear with its neighbours (drop it)" if dot[k] > 0 else "folds its edges back"
                raise ValueError(f"vertex {k} {what}")
        _check_simple(v)
        signed = 0.5 * float(np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]))
        if signed <= 0:
            raise ValueError(
                "vertices must be listed counter-clockwise (the polygon's signed area is negative)"
            )
        convex = bool(np.all(cross > 0))
        rounding = self.rounding if self.rounding is not None else ("smooth" if convex else "arcs")
        if rounding not in ("smooth", "arcs"):
            raise ValueError(f"rounding must be 'smooth' or 'arcs'; got {rounding!r}")
        if rounding == "smooth" and not convex:
            k = int(np.flatnonzero(cross < 0)[0])
            raise ValueError(
                f"the smooth rounding is for convex polygons, and vertex {k} is reflex: use rounding='arcs'"
            )
        object.__setattr__(self, "vertices", v)
        object.__setattr__(self, "corner_radius", r)
        object.__setattr__(self, "rounding", rounding)
        if rounding == "smooth":
            self._init_smooth(v, edges, lengths, r)
        else:
            self._init_arcs(v, u, lengths, np.arctan2(cross, dot), r, signed)

    # -- the analytic smoothing of a convex polygon

    def _init_smooth(self, v, edges, lengths, r):
        if r > 0.25 * lengths.min():
            k = int(np.argmin(lengths))
            raise ValueError(
                f"corner_radius must be <= a quarter of the shortest edge (edge {k}), {0.25 * lengths.min():g}"
            )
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

    # -- arcs and segments

    def _init_arcs(self, v, u, lengths, turn, r, signed):
        n = len(v)
        tangent = r * np.tan(np.abs(turn) / 2)  # from each vertex to its arc's ends
        straight = lengths - tangent - np.roll(tangent, -1)
        for k in np.flatnonzero(straight <= 0):
            k1 = (k + 1) % n
            fit = lengths[k] / (np.tan(abs(turn[k]) / 2) + np.tan(abs(turn[k1]) / 2))
            raise ValueError(
                f"corner_radius {r:g} is too large for edge {k} (vertices {k}-{k1}, length "
                f"{lengths[k]:.4g}): the arcs rounding vertices {k} and {k1} would overlap; it fits "
                f"below {fit:.4g}"
            )
        uc = u[:, 0] + 1j * u[:, 1]
        vc = v[:, 0] + 1j * v[:, 1]
        nxt = np.roll(np.arange(n), -1)
        # pieces in order: the straight part of edge k, then the arc at vertex k + 1
        start = np.empty(2 * n, complex)
        start[0::2] = vc + tangent * uc
        start[1::2] = vc[nxt] - tangent[nxt] * uc
        direction = np.repeat(uc, 2)
        kappa = np.zeros(2 * n)
        kappa[1::2] = np.sign(turn[nxt]) / r
        length = np.empty(2 * n)
        length[0::2] = straight
        length[1::2] = r * np.abs(turn[nxt])
        width = length ** (1 / _GRADE)
        width *= 2 * np.pi / width.sum()
        perimeter = float(length.sum())
        c0 = min(_FLOOR * perimeter / (2 * np.pi), 0.5 * float(np.min(length / width)))
        object.__setattr__(
            self, "_pieces", (start, direction, kappa, length, width, np.cumsum(width) - width, c0)
        )
        object.__setattr__(self, "_turn", turn)
        # exact area: the polygon's, less each convex corner's cut, plus each reflex fillet
        cut = r * r * (np.tan(np.abs(turn) / 2) - np.abs(turn) / 2)
        object.__setattr__(self, "_area", float(signed - np.sum(np.sign(turn) * cut)))
        object.__setattr__(self, "_perimeter", perimeter)
        # samples along the curve, for the centre's clearance, size and simplicity
        per = np.maximum(8, np.ceil(length / (r / 4))).astype(int)
        per = np.minimum(per, max(8, 16384 // (2 * n)))
        s_pts = np.concatenate([k + (np.arange(m) + 0.5) / m for k, m in enumerate(per)])
        theta = np.interp(s_pts, np.arange(2 * n + 1), np.append(np.cumsum(width) - width, 2 * np.pi))
        pts = self._eval(theta)[0]
        owner = np.floor(s_pts).astype(int)
        self._check_rounded(pts, owner, n)
        centre = self._centre(v, cross_sign=np.sign(turn), pts=pts)
        object.__setattr__(self, "centre", centre)
        object.__setattr__(self, "_size", float(np.max(np.abs(pts - complex(*centre)))))
        object.__setattr__(self, "base_nodes", int(32 * n + 32))

    def _check_rounded(self, pts, owner, n):
        """The rounded curve must not cross or nearly touch itself where the polygon did not."""
        from scipy.spatial import cKDTree

        spacing = float(np.max(np.abs(np.diff(np.append(pts, pts[0])))))
        pairs = cKDTree(np.column_stack([pts.real, pts.imag])).query_pairs(spacing, output_type="ndarray")
        if not len(pairs):
            return
        m = len(pts)
        gap = np.abs(pairs[:, 0] - pairs[:, 1])
        far = np.minimum(gap, m - gap) > 3
        a, b = owner[pairs[far, 0]], owner[pairs[far, 1]]
        apart = np.minimum(np.abs(a - b), 2 * n - np.abs(a - b)) > 1
        if np.any(apart):
            i, j = sorted((int(a[apart][0]), int(b[apart][0])))

            def name(p):
                return f"edge {p // 2}" if p % 2 == 0 else f"the arc at vertex {(p // 2 + 1) % n}"

            raise ValueError(
                f"with corner_radius {self.corner_radius:g} the rounded polygon crosses or nearly touches "
                f"itself: {name(i)} comes within {spacing:.2g} of {name(j)}"
            )

    def _centre(self, v, cross_sign, pts):
        """The area centroid if it lies inside the rounded curve, else the clearest of the
        convex vertices' triangle centroids (both move rigidly with the vertices)."""
        x, y = v[:, 0], v[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        w = x * yn - xn * y
        a = 0.5 * w.sum()
        centroid = np.array([np.sum((x + xn) * w), np.sum((y + yn) * w)]) / (6 * a)
        candidates = [centroid] + [
            (v[k - 1] + v[k] + v[(k + 1) % len(v)]) / 3 for k in range(len(v)) if cross_sign[k] > 0
        ]
        best, clearance = None, 0.0
        for c in candidates:
            zc = complex(*c)
            turn = np.angle(np.roll(pts - zc, -1) / (pts - zc)).sum()
            d = float(np.min(np.abs(pts - zc)))
            if abs(turn) > np.pi and d > clearance:
                best, clearance = c, d
                if best is centroid:
                    break
        if best is None:
            raise ValueError("no interior point found for the polygon's centre")
        return np.asarray(best, dtype=float)

    def _eval(self, theta):
        from scipy.special import beta, betainc

        start, direction, kappa, length, width, begin, c0 = self._pieces
        t = np.mod(np.asarray(theta, dtype=float), 2 * np.pi)
        k = np.clip(np.searchsorted(begin, t, side="right") - 1, 0, len(begin) - 1)
        w = width[k]
        u = np.clip((t - begin[k]) / w, 0.0, 1.0)
        p = _GRADE
        graded = length[k] - c0 * w
        s = c0 * w * u + graded * betainc(p, p, u)
        ds = c0 + graded / w * (u * (1 - u)) ** (p - 1) / beta(p, p)
        kap = kappa[k]
        e = np.exp(1j * kap * s)
        with np.errstate(divide="ignore", invalid="ignore"):
            along = np.where(kap == 0, s, (e - 1) / (1j * np.where(kap == 0, 1.0, kap)))
        return start[k] + direction[k] * along, direction[k] * e * ds

    @property
    def arcs(self) -> list[dict]:
        """The rounding, corner by corner: vertex, arc centre (x, y), radius, turning angle
        (> 0 convex, < 0 reflex) and arc length (``"arcs"`` rounding only)."""
        if self.rounding != "arcs":
            return []
        start, direction, kappa, length, *_ = self._pieces
        n = len(self.vertices)
        out = []
        for k in range(n):
            piece = 2 * ((k - 1) % n) + 1
            c = start[piece] + 1j * direction[piece] / kappa[piece]
            out.append(
                {
                    "vertex": k,
                    "centre": (float(c.real), float(c.imag)),
                    "radius": self.corner_radius,
                    "turn": float(self._turn[k]),
                    "length": float(length[piece]),
                }
            )
        return out

    @property
    def perimeter(self) -> float:
        """Length of the rounded curve."""
        if self.rounding == "arcs":
            return self._perimeter
        theta = 2 * np.pi * np.arange(self._resolution) / self._resolution
        return float(np.mean(np.abs(self.dz(theta))) * 2 * np.pi)

    @property
    def area(self) -> float:
        return self._area if self.rounding == "arcs" else Shape.area.fget(self)

    @property
    def size(self) -> float:
        return self._size if self.rounding == "arcs" else Shape.size.fget(self)

    def z(self, theta):
        theta = np.asarray(theta, dtype=float)
        if self.rounding == "arcs":
            return self._eval(theta)[0]
        r, _, _ = self._radius(theta)
        return complex(*self.centre) + r * np.exp(1j * theta)

    def dz(self, theta):
        theta = np.asarray(theta, dtype=float)
        if self.rounding == "arcs":
            return self._eval(theta)[1]
        r, w, u = self._weights(theta)
        du = np.stack([-np.sin(theta), np.cos(theta)], axis=-1)
        # implicit differentiation of sum_i w_i (r u . n_i - d_i) = 0 (weights normalised)
        dr = -r * (w * (du @ self._normals.T)).sum(axis=-1) / (w * (u @ self._normals.T)).sum(axis=-1)
        return (dr + 1j * r) * np.exp(1j * theta)

    def corners(self):
        if self.rounding == "arcs":
            return []  # the graded parameter already clusters the nodes at the arc ends
        out = []
        for v in self.vertices:
            d = v - self.centre
            out.append((float(np.arctan2(d[1], d[0])), float(self.corner_radius / np.hypot(*d))))
        return out

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)):
        v = np.array([_rotate(p, rotation, about) for p in self.vertices]) + _point("shift", shift)
        return Polygon(v, self.corner_radius, self.rounding)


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
