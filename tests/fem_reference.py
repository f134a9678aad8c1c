"""A finite-element reference for the small-slope meniscus around pinned particles in a dish.

The interface height h is harmonic in the liquid region Omega: a disk of radius ``dish``
(h = 0 on its wall) less the particles' footprints, on whose contact lines h is pinned to
given data.  Nothing here comes from :mod:`capsym.meniscus`: the geometry is built from its
exact description with gmsh's OpenCASCADE kernel (circles, ellipses, rectangles rounded by
arcs; a polygon smoothed analytically at its corners is meshed along a spline through 2400
of its points and every boundary node is then moved onto the exact level set by Newton's
method), the mesh is gmsh's, and the Laplace problem (with gravity, ``lc``: the mass term
h / lc^2 added) is assembled and solved with scikit-fem.

Discretisation
--------------
Quadratic (P2) Lagrange elements on quadratic (isoparametric) triangles: gmsh places each
boundary edge's middle node on the exact curve, so the discrete boundary interpolates the
curve with an O(size^3) error and the energy converges as O(size^4) for smooth data.  The
contact-line data are interpolated at the boundary nodes (vertices and middle nodes), all of
which lie on the exact curve (``Solution.geometry_error`` measures how far the curved edges
stray between nodes: 3e-7 at the finest meshes for ellipses and the smoothed rectangle,
1e-10 for circles).  All mesh sizes are proportional to one parameter ``size``, the element
size on the contact lines: it grows to ``far * size`` away from them and falls to
``corner * size`` at strongly curved spots (corners, ellipse tips), so the meshes of a
refinement study form one family.  The linear systems (SPD) are solved directly.

What is computed (gamma = 1, lengths in the particles' unit)
------------------------------------------------------------
- ``energy``: (1/2) int_Omega |grad h|^2 = (1/2) u^T K u.
- ``forces`` and ``torques`` on each particle from the Maxwell stress
  T_ij = d_i h d_j h - (1/2) delta_ij |grad h|^2,
  F_j = -oint_C T_ij n_i ds, n out of the particle into the liquid, and the torque about the
  particle's centre -oint_C (x - c) x (T n) ds.  Since d_i T_ij = 0 where h is harmonic, the
  contact-line integral equals the domain integral int_Omega T_ij d_i theta dA for any
  smooth theta equal to 1 on that contact line and 0 on every other boundary; the domain
  form converges like the energy and is the one returned (``line_forces`` gives the direct
  contact-line integral, which converges only like the boundary gradient).  With the data
  carried rigidly with the particle, F = -dE/dX and the torque is -dE/dpsi (checked against
  finite differences of these energies in the tests).

``convergence`` runs a sequence of meshes, fits E(h) = E_inf + C h^p by least squares
(h = dofs^(-1/2)) and returns the extrapolated energy and the fitted rate;
``convergence_table`` prints a study, ``report`` the tables of the comparison scenes.
"""

from __future__ import annotations

import contextlib
import dataclasses
import functools
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "Hole",
    "Solution",
    "circle",
    "convergence",
    "convergence_table",
    "ellipse",
    "elliptic_quadrupole_data",
    "polygon_level",
    "quadrupole_data",
    "report",
    "rounded_polygon",
    "rounded_rectangle",
    "scene",
    "smoothed_polygon",
    "solve",
    "undulation_data",
]

Data = Callable[[np.ndarray, np.ndarray], np.ndarray]


# ---------------------------------------------------------------- contact-line data


def quadrupole_data(h: float, alpha: float, centre=(0.0, 0.0)) -> Data:
    """Height h cos 2(phi - alpha), phi the polar angle about ``centre`` from the x axis."""
    cx, cy = centre

    def data(x, y):
        phi = np.arctan2(y - cy, x - cx)
        return h * np.cos(2.0 * (phi - alpha))

    return data


def undulation_data(n: int, amplitude: float, phase: float = 0.0, centre=(0.0, 0.0)) -> Data:
    """Height amplitude cos n (phi - phase), phi the polar angle about ``centre``."""
    cx, cy = centre

    def data(x, y):
        phi = np.arctan2(y - cy, x - cx)
        return amplitude * np.cos(n * (phi - phase))

    return data


def elliptic_quadrupole_data(H: float, centre, a: float, b: float, angle: float = 0.0) -> Data:
    """Height H cos 2 eta on an ellipse, x' = a cos eta, y' = b sin eta in its own frame.

    cos 2 eta = (X^2 - Y^2) / (X^2 + Y^2) with X = x'/a, Y = y'/b, exact on the ellipse
    (where X^2 + Y^2 = 1) and independent of how far a node sits from it.
    """
    cx, cy = centre
    c, s = math.cos(angle), math.sin(angle)

    def data(x, y):
        X = ((x - cx) * c + (y - cy) * s) / a
        Y = (-(x - cx) * s + (y - cy) * c) / b
        return H * (X * X - Y * Y) / (X * X + Y * Y)

    return data


# ---------------------------------------------------------------- footprints


@dataclass(frozen=True)
class Hole:
    """A particle's footprint: how gmsh builds it, its pinned data and a cut-off gauge.

    ``gauge(x, y)`` is 1 on the contact line and grows outward; the force weight theta is 1
    where gauge <= 1 and falls smoothly to 0 at gauge = ``reach`` (which must stay clear of
    every other boundary).  ``centre`` is the point torques are taken about.
    """

    kind: str
    centre: tuple[float, float]
    params: tuple[float, ...]
    data: Data = field(compare=False)
    reach: float = 1.5

    def gauge(self, x, y):
        cx, cy = self.centre
        if self.kind == "circle":
            (r,) = self.params
            return np.hypot(x - cx, y - cy) / r
        if self.kind == "ellipse":
            a, b, angle = self.params
            c, s = math.cos(angle), math.sin(angle)
            X = ((x - cx) * c + (y - cy) * s) / a
            Y = (-(x - cx) * s + (y - cy) * c) / b
            return np.hypot(X, Y)
        if self.kind == "arcs":
            # |x - c| / extent: <= 1 on the whole footprint, so theta = 1 on its contact line
            return np.hypot(x - cx, y - cy) / self.extent()
        if self.kind == "polygon":
            # 1 + (signed distance-like level) / (the polygon's inradius-like scale)
            return 1.0 + polygon_level(self.params, x, y)[0] / self.params[0]
        hx, hy, _ = self.params
        return np.maximum(np.abs(x - cx) / hx, np.abs(y - cy) / hy)

    def build(self, occ) -> int:
        """Add the footprint as an OCC surface; return its tag."""
        cx, cy = self.centre
        if self.kind == "circle":
            (r,) = self.params
            return occ.addDisk(cx, cy, 0.0, r, r)
        if self.kind == "ellipse":
            a, b, angle = self.params
            tag = occ.addDisk(cx, cy, 0.0, a, b)
            if angle:
                occ.rotate([(2, tag)], cx, cy, 0.0, 0.0, 0.0, 1.0, angle)
            return tag
        if self.kind == "arcs":
            return _build_arcs(occ, _arc_pieces(self.params))
        if self.kind == "polygon":
            pts = _polygon_points(self.params, self.centre, 2400)
            tags = [occ.addPoint(px, py, 0.0) for px, py in pts]
            spline = occ.addSpline([*tags, tags[0]])
            return occ.addPlaneSurface([occ.addCurveLoop([spline])])
        hx, hy, r = self.params
        return occ.addRectangle(cx - hx, cy - hy, 0.0, 2 * hx, 2 * hy, roundedRadius=r)

    def distance(self, x, y):
        """Signed distance from the contact line to first order: level / |grad level|."""
        if self.kind == "polygon":
            f, gx, gy = polygon_level(self.params, x, y)
            return f / np.hypot(gx, gy)
        if self.kind == "arcs":
            return _arc_distance(_arc_pieces(self.params), x, y)
        eps = 1e-6
        g = self.gauge(x, y) - 1.0
        gx = (self.gauge(x + eps, y) - self.gauge(x - eps, y)) / (2 * eps)
        gy = (self.gauge(x, y + eps) - self.gauge(x, y - eps)) / (2 * eps)
        return g / np.hypot(gx, gy)

    def snap(self, x, y):
        """Boundary nodes moved onto the exact curve (a no-op for gmsh's exact circles and
        ellipses; for a smoothed polygon gmsh meshes a spline through points of it)."""
        if self.kind != "polygon":
            return x, y
        for _ in range(20):
            f, gx, gy = polygon_level(self.params, x, y)
            g2 = gx * gx + gy * gy
            x, y = x - f * gx / g2, y - f * gy / g2
            if np.max(np.abs(f)) < 1e-15:
                break
        return x, y

    def spots(self) -> list[tuple[float, float]]:
        """Points of high curvature where the mesh is refined further."""
        cx, cy = self.centre
        if self.kind == "ellipse":
            a, _, angle = self.params
            c, s = math.cos(angle), math.sin(angle)
            return [(cx + a * c, cy + a * s), (cx - a * c, cy - a * s)]
        if self.kind == "polygon":
            v = np.asarray(self.params[2:]).reshape(-1, 2)
            return [(float(px), float(py)) for px, py in v]
        if self.kind == "arcs":  # the middle of every arc, convex or reflex
            return [tuple(map(float, c + r * m)) for c, r, m in _arc_pieces(self.params)["middles"]]
        if self.kind == "rectangle":
            hx, hy, r = self.params
            d = r * (1.0 - 1.0 / math.sqrt(2.0))
            return [(cx + i * (hx - d), cy + j * (hy - d)) for i in (-1, 1) for j in (-1, 1)]
        return []

    def extent(self) -> float:
        """A radius enclosing the footprint about its centre."""
        if self.kind == "circle":
            return self.params[0]
        if self.kind == "ellipse":
            return self.params[0]
        if self.kind in ("polygon", "arcs"):
            v = np.asarray(self.params[2:] if self.kind == "polygon" else self.params[1:]).reshape(-1, 2)
            v = v - np.asarray(self.centre)
            return float(np.max(np.hypot(v[:, 0], v[:, 1])))
        return math.hypot(self.params[0], self.params[1])


def circle(centre, radius: float, data: Data, reach: float = 1.25) -> Hole:
    """A circular footprint."""
    return Hole("circle", (float(centre[0]), float(centre[1])), (float(radius),), data, reach)


def ellipse(centre, a: float, b: float, data: Data, angle: float = 0.0, reach: float = 1.4) -> Hole:
    """An elliptic footprint, semi-axes a >= b, major axis at ``angle`` from the x axis."""
    if not a >= b > 0:
        raise ValueError(f"ellipse needs a >= b > 0, got a={a}, b={b}")
    return Hole(
        "ellipse", (float(centre[0]), float(centre[1])), (float(a), float(b), float(angle)), data, reach
    )


def _polygon_parts(params):
    v = np.asarray(params[2:]).reshape(-1, 2)
    e = np.roll(v, -1, axis=0) - v
    n = np.column_stack([e[:, 1], -e[:, 0]]) / np.hypot(e[:, 0], e[:, 1])[:, None]  # outward (ccw)
    return n, np.einsum("ij,ij->i", n, v), math.sqrt(2.0) / params[1]


def polygon_level(params, x, y):
    """f = (1/k) log sum_i exp(k (n_i . x - d_i)) and its gradient: f = 0 on the curve."""
    n, d, k = _polygon_parts(params)
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    arg = k * (x[..., None] * n[:, 0] + y[..., None] * n[:, 1] - d)
    top = arg.max(axis=-1, keepdims=True)
    w = np.exp(arg - top)
    total = w.sum(axis=-1)
    w = w / total[..., None]
    return (np.log(total) + top[..., 0]) / k, w @ n[:, 0], w @ n[:, 1]


@functools.lru_cache(maxsize=8)
def _polygon_points(params, centre, count):
    """``count`` points of the smoothed polygon, equally spaced in arclength."""
    cx, cy = centre

    def on_ray(theta):
        u, v = np.cos(theta), np.sin(theta)
        r = np.full_like(theta, params[0])
        for _ in range(100):  # Newton along each ray from the centre (f is convex along it)
            f, gx, gy = polygon_level(params, cx + r * u, cy + r * v)
            step = f / (gx * u + gy * v)
            r = r - step
            if np.max(np.abs(step)) < 1e-15:
                break
        return cx + r * u, cy + r * v

    theta = np.linspace(0.0, 2 * np.pi, 200001)
    x, y = on_ray(theta)
    s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x), np.diff(y)))])
    t = np.interp(np.linspace(0.0, s[-1], count, endpoint=False), s, theta)
    return np.column_stack(on_ray(t))


def smoothed_polygon(vertices, corner_radius: float, data: Data, reach: float = 1.5) -> Hole:
    """A convex polygon (vertices counter-clockwise) smoothed analytically at its corners.

    The contact line is the level set sum_i exp(k (n_i . x - d_i)) = 1 of the sides'
    half-planes n_i . x <= d_i, k = sqrt(2) / corner_radius (a right-angled corner gets the
    radius of curvature ``corner_radius`` at its tip).  The centre is the vertices' mean.
    The gauge for the force weight is 1 + f / w, w the smallest distance from the centre to
    a side, so ``reach`` 1.5 puts theta's edge at half that distance outside the curve.
    """
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"vertices must be (n >= 3, 2); got shape {v.shape}")
    e = np.roll(v, -1, axis=0) - v
    if np.any(e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1) <= 0):
        raise ValueError("vertices must form a convex polygon, counter-clockwise")
    if not corner_radius > 0:
        raise ValueError(f"corner_radius must be > 0, got {corner_radius}")
    centre = v.mean(axis=0)
    n, d, _ = _polygon_parts((1.0, corner_radius, *v.ravel()))
    inner = float(np.min(d - n @ centre))
    params = (inner, float(corner_radius), *map(float, v.ravel()))
    return Hole("polygon", (float(centre[0]), float(centre[1])), params, data, reach)


def rounded_rectangle(
    centre, half_x: float, half_y: float, corner_radius: float, data: Data, reach=1.5
) -> Hole:
    """An axis-aligned rectangle, |x| <= half_x, |y| <= half_y, corners rounded by arcs of
    radius ``corner_radius`` tangent to both sides (the rectangle less its corners)."""
    if not 0 < corner_radius < min(half_x, half_y):
        raise ValueError(f"corner_radius must lie in (0, {min(half_x, half_y)}), got {corner_radius}")
    params = (float(half_x), float(half_y), float(corner_radius))
    return Hole("rectangle", (float(centre[0]), float(centre[1])), params, data, reach)


def _arc_pieces(params):
    """Tangent points, arc centres and signed turns of a polygon rounded by arcs.

    Each corner's arc centre is where the two edge lines, each moved by r to the side the
    arc lies on (the inside at a convex corner, the outside at a reflex one), meet; the
    tangent points are the centre's feet on the two edges.
    """
    r = params[0]
    v = np.asarray(params[1:]).reshape(-1, 2)
    n = len(v)
    out = {"points": [], "centres": [], "convex": [], "middles": []}
    for k in range(n):
        a, b, c = v[k - 1], v[k], v[(k + 1) % n]
        e1, e2 = (b - a) / np.linalg.norm(b - a), (c - b) / np.linalg.norm(c - b)
        turn = e1[0] * e2[1] - e1[1] * e2[0]
        side = 1.0 if turn > 0 else -1.0  # left of the edges (inside) for a convex corner
        n1, n2 = side * np.array([-e1[1], e1[0]]), side * np.array([-e2[1], e2[0]])
        # centre = a + r n1 + s e1 = b + r n2 + t e2: a 2 x 2 system for s, t
        m = np.column_stack([e1, -e2])
        s_t = np.linalg.solve(m, (b + r * n2) - (a + r * n1))
        centre = a + r * n1 + s_t[0] * e1
        p_in, p_out = centre - r * n1, centre - r * n2
        mid = -(n1 + n2) / np.linalg.norm(n1 + n2)
        out["points"].append((p_in, p_out))
        out["centres"].append(centre)
        out["convex"].append(turn > 0)
        out["middles"].append((centre, r, mid))
    return out


def _build_arcs(occ, pieces) -> int:
    """The rounded polygon as OCC lines and exact circle arcs (each less than a half turn)."""
    pts, centres = pieces["points"], pieces["centres"]
    n = len(pts)
    tags = [(occ.addPoint(*p_in, 0.0), occ.addPoint(*p_out, 0.0)) for p_in, p_out in pts]
    curves = []
    for k in range(n):
        c = occ.addPoint(*centres[k], 0.0)
        curves.append(occ.addCircleArc(tags[k][0], c, tags[k][1]))
        curves.append(occ.addLine(tags[k][1], tags[(k + 1) % n][0]))
    return occ.addPlaneSurface([occ.addCurveLoop(curves)])


def _arc_distance(pieces, x, y):
    """Unsigned distance from (x, y) to the rounded polygon (its segments and arcs)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    pts, centres = pieces["points"], pieces["centres"]
    n = len(pts)
    best = np.full(np.broadcast(x, y).shape, np.inf)
    for k in range(n):
        p, q = pts[k][1], pts[(k + 1) % n][0]
        d = q - p
        t = np.clip(((x - p[0]) * d[0] + (y - p[1]) * d[1]) / (d @ d), 0.0, 1.0)
        best = np.minimum(best, np.hypot(x - p[0] - t * d[0], y - p[1] - t * d[1]))
        c = centres[k]
        r = np.linalg.norm(pts[k][0] - c)
        a0 = np.arctan2(*(pts[k][0] - c)[::-1])
        a1 = np.arctan2(*(pts[k][1] - c)[::-1])
        span = (a1 - a0 + np.pi) % (2 * np.pi) - np.pi  # the short way round
        at = (np.arctan2(y - c[1], x - c[0]) - a0 + np.pi) % (2 * np.pi) - np.pi
        within = (at * span >= 0) & (np.abs(at) <= np.abs(span))
        best = np.where(within, np.minimum(best, np.abs(np.hypot(x - c[0], y - c[1]) - r)), best)
    return best


def arc_area(hole: Hole) -> float:
    """Area of a polygon rounded by arcs: the tangent points' polygon plus each convex
    arc's circular segment, less each reflex one's."""
    pieces = _arc_pieces(hole.params)
    r = hole.params[0]
    ring = np.array([p for pair in pieces["points"] for p in pair])
    x, y = ring[:, 0], ring[:, 1]
    area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    for (p_in, p_out), convex in zip(pieces["points"], pieces["convex"], strict=True):
        half = math.asin(min(1.0, np.linalg.norm(p_out - p_in) / (2 * r)))
        segment = 0.5 * r * r * (2 * half - math.sin(2 * half))
        area += segment if convex else -segment
    return area


def rounded_polygon(vertices, corner_radius: float, data: Data, reach: float = 1.4) -> Hole:
    """Any simple polygon (vertices counter-clockwise), every corner, convex or reflex, cut
    by the circular arc of radius ``corner_radius`` tangent to both its edges; meshed from
    exact OCC lines and arcs.  The centre is the polygon's area centroid; the force weight
    is 1 within the footprint's extent about it and falls to 0 at ``reach`` times that."""
    v = np.asarray(vertices, dtype=float)
    if v.ndim != 2 or v.shape[1] != 2 or len(v) < 3:
        raise ValueError(f"vertices must be (n >= 3, 2); got shape {v.shape}")
    x, y = v[:, 0], v[:, 1]
    w = x * np.roll(y, -1) - np.roll(x, -1) * y
    if w.sum() <= 0:
        raise ValueError("vertices must run counter-clockwise")
    centre = (
        np.sum((x + np.roll(x, -1)) * w) / (3 * w.sum()),
        np.sum((y + np.roll(y, -1)) * w) / (3 * w.sum()),
    )
    if not corner_radius > 0:
        raise ValueError(f"corner_radius must be > 0, got {corner_radius}")
    params = (float(corner_radius), *map(float, v.ravel()))
    return Hole("arcs", (float(centre[0]), float(centre[1])), params, data, reach)


# ---------------------------------------------------------------- meshing


@contextlib.contextmanager
def _gmsh():
    import gmsh

    fresh = not gmsh.isInitialized()
    if fresh:
        gmsh.initialize(interruptible=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    gmsh.model.add("dish")
    try:
        yield gmsh
    finally:
        gmsh.model.remove()
        if fresh:
            gmsh.finalize()


def _mesh(holes: Sequence[Hole], dish: float, size: float, far: float, corner: float):
    """Quadratic triangles of the dish less the holes; returns (MeshTri2, curve owner map).

    ``owner[k]`` lists the boundary node indices of hole k (k = len(holes) is the dish wall).
    A mesh depends on the holes' geometry only (``Hole`` compares and hashes without its
    data), so studies of one scene with other data or with gravity reuse it.
    """
    return _mesh_of(tuple(holes), float(dish), float(size), float(far), float(corner))


@functools.lru_cache(maxsize=8)
def _mesh_of(holes: tuple[Hole, ...], dish: float, size: float, far: float, corner: float):
    import skfem

    with _gmsh() as gmsh:
        occ = gmsh.model.occ
        disk = occ.addDisk(0.0, 0.0, 0.0, dish, dish)
        tools = [(2, hole.build(occ)) for hole in holes]
        out, _ = occ.cut([(2, disk)], tools)
        occ.synchronize()
        (surface,) = [tag for dim, tag in out if dim == 2]
        curves = [abs(tag) for _, tag in gmsh.model.getBoundary([(2, surface)], oriented=False)]

        # which hole each curve belongs to: the nearest centre among the holes that enclose it
        owner_of = {}
        for tag in curves:
            x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(1, tag)
            mx, my = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
            if max(x1 - x0, y1 - y0) > 1.5 * dish:
                owner_of[tag] = len(holes)
                continue
            d = [math.hypot(mx - h.centre[0], my - h.centre[1]) / h.extent() for h in holes]
            owner_of[tag] = int(np.argmin(d))
        hole_curves = [t for t in curves if owner_of[t] < len(holes)]

        fields = []
        mesh_field = gmsh.model.mesh.field
        dist = mesh_field.add("Distance")
        mesh_field.setNumbers(dist, "CurvesList", hole_curves)
        mesh_field.setNumber(dist, "Sampling", 400)
        thr = mesh_field.add("Threshold")
        mesh_field.setNumber(thr, "InField", dist)
        mesh_field.setNumber(thr, "SizeMin", size)
        mesh_field.setNumber(thr, "SizeMax", far * size)
        mesh_field.setNumber(thr, "DistMin", 0.05)
        mesh_field.setNumber(thr, "DistMax", 0.05 + (far - 1.0) * 0.25)
        fields.append(thr)
        # graded refinement towards the strongly curved spots (corner arcs, ellipse tips):
        # size * (corner + 5 d) within d < (1 - corner) / 5, so every size is proportional to
        # ``size`` and the meshes form one family
        for hole in holes:
            for sx, sy in hole.spots():
                me = mesh_field.add("MathEval")
                mesh_field.setString(
                    me, "F", f"{size!r} * ({corner!r} + 5 * Sqrt((x - ({sx!r}))^2 + (y - ({sy!r}))^2))"
                )
                fields.append(me)
        mn = mesh_field.add("Min")
        mesh_field.setNumbers(mn, "FieldsList", fields)
        mesh_field.setAsBackgroundMesh(mn)
        gmsh.option.setNumber("Mesh.MeshSizeExtendFromBoundary", 0)
        gmsh.option.setNumber("Mesh.MeshSizeFromPoints", 0)
        gmsh.option.setNumber("Mesh.Algorithm", 6)
        gmsh.model.mesh.generate(2)
        gmsh.model.mesh.setOrder(2)

        tags, coords, _ = gmsh.model.mesh.getNodes()
        coords = coords.reshape(-1, 3)[:, :2]
        types, _, elem_nodes = gmsh.model.mesh.getElements(2)
        (k,) = [i for i, t in enumerate(types) if t == 9]  # 6-node triangles
        tri = elem_nodes[k].reshape(-1, 6)
        used, inverse = np.unique(tri, return_inverse=True)
        index = dict(zip(tags.tolist(), range(len(tags)), strict=True))
        p = coords[[index[t] for t in used.tolist()]].T
        t = inverse.reshape(tri.shape).T.astype(np.int64)
        position = dict(zip(used.tolist(), range(len(used)), strict=True))
        owners = []
        for j in range(len(holes) + 1):
            nodes = set()
            for c in (c for c in curves if owner_of[c] == j):
                ntags, _, _ = gmsh.model.mesh.getNodes(1, c, includeBoundary=True)
                nodes.update(position[n] for n in ntags.tolist() if n in position)
            owners.append(np.array(sorted(nodes), dtype=np.int64))

    mesh = skfem.MeshTri2(p, t)
    # the reordering in MeshTri2 moves the nodes: map the old node numbers to the new
    old_to_new = np.empty(p.shape[1], dtype=np.int64)
    old_to_new[t[:3].ravel()] = mesh.t.ravel()
    old_to_new[t[3:].ravel()] = mesh.dofs.element_dofs[3:].ravel()
    owners = [old_to_new[o] for o in owners]
    if any(h.kind == "polygon" for h in holes):
        doflocs = mesh.doflocs.copy()
        for hole, nodes in zip(holes, owners, strict=False):
            doflocs[0, nodes], doflocs[1, nodes] = hole.snap(doflocs[0, nodes], doflocs[1, nodes])
        mesh = dataclasses.replace(mesh, doflocs=doflocs)
    return mesh, owners


# ---------------------------------------------------------------- solving


@dataclass(frozen=True)
class Solution:
    """One finite-element solution: energy, forces (N, 2), torques (N,) and its mesh size."""

    energy: float
    forces: np.ndarray
    torques: np.ndarray
    size: float
    dofs: int
    basis: object = field(repr=False, compare=False)
    u: np.ndarray = field(repr=False, compare=False)
    owners: list = field(repr=False, compare=False)
    holes: tuple = field(repr=False, compare=False)

    def height(self, x, y):
        """The FE height at points (x, y) of the liquid region (any matching shapes).

        Each point is located in the straight-sided triangle of the mesh's vertices (every
        liquid point is, except within the O(size^2) sliver beside the concave dish wall)
        and mapped back through the element's quadratic map by Newton's method.
        """
        import skfem

        mesh = self.basis.mesh
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        pts = np.vstack([x.ravel(), y.ravel()])
        cells = skfem.MeshTri1(mesh.doflocs[:, : mesh.nvertices], mesh.t).element_finder()(*pts)
        mapping = self.basis.mapping
        ref = mapping.invF(pts[:, :, None], tind=cells)
        values = np.zeros(pts.shape[1])
        for k in range(self.basis.Nbfun):
            phi = np.asarray(self.basis.elem.gbasis(mapping, ref, k, tind=cells)[0])
            values += phi[:, 0] * self.u[self.basis.element_dofs[k, cells]]
        return values.reshape(x.shape)

    def geometry_error(self) -> float:
        """Largest distance of the curved contact-line edges from the exact curves, sampled at
        a quarter and three quarters along each edge (the nodes themselves lie on them)."""
        mesh = self.basis.mesh
        nv = mesh.nvertices
        worst = 0.0
        for k, hole in enumerate(self.holes):
            nodes = set(self.owners[k].tolist())
            for f in mesh.boundary_facets():
                a, b = mesh.facets[:, f]
                if a not in nodes or b not in nodes:
                    continue
                p0, p1, pm = mesh.doflocs[:, a], mesh.doflocs[:, b], mesh.doflocs[:, nv + f]
                for t in (0.25, 0.75):
                    x, y = p0 * (1 - t) * (1 - 2 * t) + pm * 4 * t * (1 - t) + p1 * t * (2 * t - 1)
                    worst = max(worst, abs(hole.distance(x, y)))
        return worst

    def line_forces(self):
        """Forces and torques from the contact-line integral of the stress (converges slower)."""
        import skfem

        mesh = self.basis.mesh
        out_f, out_t = [], []
        for k, hole in enumerate(self.holes):
            nodes = set(self.owners[k].tolist())
            facets = mesh.boundary_facets()
            sel = [f for f in facets if set(mesh.facets[:, f].tolist()) <= nodes]
            fb = skfem.FacetBasis(mesh, self.basis.elem, facets=np.array(sel), intorder=8)
            g = fb.interpolate(self.u).grad
            nu = fb.normals  # out of the liquid, into the particle
            gn = g[0] * nu[0] + g[1] * nu[1]
            sq = g[0] ** 2 + g[1] ** 2
            tx = gn * g[0] - 0.5 * sq * nu[0]
            ty = gn * g[1] - 0.5 * sq * nu[1]
            x, y = fb.global_coordinates()
            dx = fb.dx
            fx, fy = float(np.sum(tx * dx)), float(np.sum(ty * dx))
            cx, cy = hole.centre
            tq = float(np.sum(((x - cx) * ty - (y - cy) * tx) * dx))
            out_f.append((fx, fy))
            out_t.append(tq)
        return np.array(out_f), np.array(out_t)


def _theta(hole: Hole, x, y):
    """Cut-off weight and its gradient: 1 for gauge <= 1, 0 for gauge >= reach, C^2 between."""
    eps = 1e-7
    g = hole.gauge(x, y)
    s = np.clip((g - 1.0) / (hole.reach - 1.0), 0.0, 1.0)
    th = 1.0 - s**3 * (10.0 - 15.0 * s + 6.0 * s * s)
    # gradient by central differences of the (smooth) gauge: the gauge is an analytic
    # function of x, y away from its corners, and the step is far below the mesh size
    gx = (hole.gauge(x + eps, y) - hole.gauge(x - eps, y)) / (2 * eps)
    gy = (hole.gauge(x, y + eps) - hole.gauge(x, y - eps)) / (2 * eps)
    ds = 30.0 * s * s * (1.0 - s) ** 2 / (hole.reach - 1.0)
    return th, -ds * gx, -ds * gy


def solve(
    holes: Sequence[Hole],
    *,
    dish: float = 6.0,
    size: float = 0.05,
    far: float = 8.0,
    corner: float = 0.3,
    lc: float = math.inf,
    free: Sequence[int] = (),
):
    """Solve Laplace's equation (with gravity: (laplacian - 1/lc^2) h = 0) in the dish; see the module doc.

    Parameters
    ----------
    holes : sequence of Hole
        The footprints with their contact-line data (lengths in the particles' unit).
    dish : float
        Radius of the dish wall, centred at the origin, where h = 0.
    size : float
        Element size on the contact lines; the far field has ``far * size``, tight arcs
        ``corner * size``.
    lc : float
        Capillary length: the bilinear form gains the mass term u v / lc^2, the energy is
        (1/2) int (|grad h|^2 + h^2 / lc^2), and the stress T_ij gains -(1/2) delta_ij h^2 / lc^2
        (still divergence free on solutions, so the domain form of the forces holds).
    free : sequence of int
        Holes whose contact line also heaves and tilts rigidly: their data become
        data + a + b (x - cx) + c (y - cy), with (a, b, c) minimising the energy plus
        (1/2) A (b^2 + c^2), A the footprint's area (the projected-area bookkeeping of a
        tilted contact line; ``arcs`` footprints only).  By superposition: one solve per
        rigid mode on the same factorisation, then a 3 x 3 linear system per free hole.

    Returns
    -------
    Solution
        Energy (1/2) int (|grad h|^2 + h^2/lc^2) (gamma = 1), forces (N, 2), torques (N,).
    """
    import scipy.sparse.linalg
    import skfem
    from skfem.helpers import dot, grad

    if size <= 0 or far < 1 or corner <= 0:
        raise ValueError(f"need size > 0, far >= 1, corner > 0; got {size}, {far}, {corner}")
    for hole in holes:
        if math.hypot(*hole.centre) + hole.extent() >= dish:
            raise ValueError(f"hole at {hole.centre} does not fit inside the dish of radius {dish}")
    mesh, owners = _mesh(holes, dish, size, far, corner)
    basis = skfem.Basis(mesh, skfem.ElementTriP2(), intorder=6)

    mass = 0.0 if math.isinf(lc) else 1.0 / lc**2

    @skfem.BilinearForm
    def laplace(u, v, _):
        return dot(grad(u), grad(v)) + mass * u * v

    K = skfem.asm(laplace, basis)
    u = np.zeros(basis.N)
    # every boundary node of the P2 mesh is a dof and lies on the exact curve
    fixed = []
    for k, hole in enumerate(holes):
        n = owners[k]
        u[n] = hole.data(mesh.doflocs[0, n], mesh.doflocs[1, n])
        fixed.append(n)
    fixed.append(owners[len(holes)])
    D = np.unique(np.concatenate(fixed))
    A, b, x, interior = skfem.condense(K, x=u, D=D)
    # SuperLU in symmetric mode on a minimum-degree ordering of A + A^T: the matrix is SPD,
    # so no pivoting is needed, and this is several times faster than the default ordering
    lu = scipy.sparse.linalg.splu(
        A.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
    )
    u = x.copy()
    u[interior] = lu.solve(b)
    tilt_area = np.zeros(0)
    if free:
        modes = []
        for k in free:
            n, (cx, cy) = owners[k], holes[k].centre
            for values in (1.0, mesh.doflocs[0, n] - cx, mesh.doflocs[1, n] - cy):
                g = np.zeros(basis.N)
                g[n] = values
                _, bk, xk, _ = skfem.condense(K, x=g, D=D)
                uk = xk.copy()
                uk[interior] = lu.solve(bk)
                modes.append(uk)
            tilt_area = np.concatenate([tilt_area, [0.0, arc_area(holes[k]), arc_area(holes[k])]])
        U = np.column_stack(modes)
        KU = (K @ U).T
        q = np.linalg.solve(KU @ U + np.diag(tilt_area), -KU @ u)
        u = u + U @ q
    energy = 0.5 * float(u @ (K @ u)) + (0.5 * float(tilt_area @ (q * q)) if free else 0.0)

    # domain form of the stress integrals
    w = basis.interpolate(u)
    gx, gy = w.grad
    x, y = basis.global_coordinates()
    dx = basis.dx
    sq = gx * gx + gy * gy + mass * np.asarray(w) ** 2
    forces, torques = [], []
    for hole in holes:
        _, tx, ty = _theta(hole, x, y)
        # (T grad theta)_j = d_j h (grad h . grad theta) - (1/2) (|grad h|^2 + h^2/lc^2) d_j theta
        gt = gx * tx + gy * ty
        fx = gx * gt - 0.5 * sq * tx
        fy = gy * gt - 0.5 * sq * ty
        cx, cy = hole.centre
        forces.append((float(np.sum(fx * dx)), float(np.sum(fy * dx))))
        torques.append(float(np.sum(((x - cx) * fy - (y - cy) * fx) * dx)))
    return Solution(
        energy, np.array(forces), np.array(torques), size, basis.N, basis, u, owners, tuple(holes)
    )


# ---------------------------------------------------------------- convergence


@dataclass(frozen=True)
class Convergence:
    """A refinement study: the solutions, the extrapolated values and the fitted rate."""

    solutions: tuple
    energy: float
    rate: float
    forces: np.ndarray
    torques: np.ndarray
    force_error: float
    torque_error: float

    @property
    def error(self) -> float:
        """Distance of the finest energy from the extrapolated one (a bound, not an estimate
        of the extrapolated value's own error, which is smaller)."""
        return abs(self.solutions[-1].energy - self.energy)


def _fit(hs: np.ndarray, values: np.ndarray):
    """Least-squares fit of values = v_inf + C h^p over p in [1, 8]; returns (v_inf, p)."""
    best = None
    for p in np.linspace(1.0, 8.0, 1401):
        A = np.column_stack([np.ones_like(hs), hs**p])
        coef, *_ = np.linalg.lstsq(A, values, rcond=None)
        r = float(np.sum((A @ coef - values) ** 2))
        if best is None or r < best[0]:
            best = (r, coef[0], p)
    return best[1], best[2]


def _richardson(hs: np.ndarray, values: np.ndarray, p: float) -> float:
    """Extrapolate the two finest values with the rate p."""
    ratio = (hs[-2] / hs[-1]) ** p
    return float(values[-1] + (values[-1] - values[-2]) / (ratio - 1.0))


def convergence(holes: Sequence[Hole], sizes: Sequence[float], **kw) -> Convergence:
    """Solve on each mesh size (coarse to fine), fit the energy's rate, extrapolate.

    The effective mesh size of each run is dofs^(-1/2), so that unstructured meshes that
    do not halve exactly still give a fair rate; the energy's rate p is fitted by least
    squares over all runs, and the energy is Richardson-extrapolated from the two finest
    runs with that rate.  Forces and torques are the finest run's, with the change from the
    run before as their error (``force_error``, ``torque_error``: max over components).
    """
    sols = tuple(solve(holes, size=s, **kw) for s in sizes)
    hs = np.array([s.dofs**-0.5 for s in sols])
    energies = np.array([s.energy for s in sols])
    _, p = _fit(hs, energies)
    energy = _richardson(hs, energies, p)
    # forces and torques converge as fast but not monotonically: no extrapolation, the
    # finest run with the change from the one before as its error
    last, prev = sols[-1], sols[-2]
    force_error = float(np.max(np.abs(last.forces - prev.forces)))
    torque_error = float(np.max(np.abs(last.torques - prev.torques)))
    return Convergence(sols, energy, p, last.forces, last.torques, force_error, torque_error)


def convergence_table(study: Convergence, exact: float | None = None) -> str:
    """A Markdown table of a refinement study: size, dofs, energy, error, observed order.

    The error is against ``exact`` when given, else against the extrapolated energy; the
    order column is log(e_{k-1}/e_k) / log(h_{k-1}/h_k) with h = dofs^(-1/2).
    """
    ref = study.energy if exact is None else exact
    label = "exact" if exact is not None else "extrapolated"
    rows = [
        f"| size | dofs | energy | error vs {label} | order |",
        "|---|---|---|---|---|",
    ]
    prev = None
    for s in study.solutions:
        err = abs(s.energy - ref)
        h = s.dofs**-0.5
        order = "" if prev is None or err == 0 else f"{math.log(prev[1] / err) / math.log(prev[0] / h):.2f}"
        rows.append(f"| {s.size:.4g} | {s.dofs} | {s.energy:.12g} | {err:.2e} | {order} |")
        prev = (h, err)
    rows.append(f"| extrapolated (rate {study.rate:.2f}) | | {study.energy:.12g} | | |")
    return "\n".join(rows)


# ---------------------------------------------------------------- the comparison scenes

#: the refinement used by the comparison tests: contact-line element sizes, coarse to fine
SIZES = (0.1, 0.05, 0.025, 0.0125)


def scene(name: str) -> list[Hole]:
    """The footprints of a named comparison scene (all pinned, dish radius 6, gamma = 1).

    ``"rectangle"``: the rectangle |x| <= 2, |y| <= 0.5 smoothed at its corners (radius
    0.1, ``smoothed_polygon``), with the polar quadrupole 0.1 cos 2 phi; ``"tip"`` / ``"side"``: two ellipses a = 1, b = 0.4
    (major axes along x) at centre distance 2.5 along x / 1.2 along y, each with the
    elliptic quadrupole 0.1 cos 2 eta; ``"rafts"``: two unit circles at (-1.3, 0), (1.3, 0)
    with 0.05 cos 6 phi and 0.05 cos 6 (phi - 0.3).
    """
    if name == "rectangle":
        corners = [(-2.0, -0.5), (2.0, -0.5), (2.0, 0.5), (-2.0, 0.5)]
        return [smoothed_polygon(corners, 0.1, quadrupole_data(0.1, 0.0))]
    if name in ("tip", "side"):
        centres = [(-1.25, 0.0), (1.25, 0.0)] if name == "tip" else [(0.0, -0.6), (0.0, 0.6)]
        return [ellipse(c, 1.0, 0.4, elliptic_quadrupole_data(0.1, c, 1.0, 0.4)) for c in centres]
    if name == "rafts":
        return [
            circle((-1.3, 0.0), 1.0, undulation_data(6, 0.05, 0.0, (-1.3, 0.0)), reach=1.5),
            circle((1.3, 0.0), 1.0, undulation_data(6, 0.05, 0.3, (1.3, 0.0)), reach=1.5),
        ]
    raise ValueError(f"unknown scene {name!r}: choose rectangle, tip, side or rafts")


def report(
    names: Sequence[str] = ("rectangle", "tip", "side", "rafts"), sizes: Sequence[float] = SIZES
) -> str:
    """The convergence table of each named scene, as Markdown (about 15 s a scene), e.g.
    ``python -c "import sys; sys.path.insert(0, 'tests'); import fem_reference as f; print(f.report())"``.
    """
    parts = []
    for name in names:
        parts += [f"### {name}", "", convergence_table(convergence(scene(name), sizes)), ""]
    return "\n".join(parts)
