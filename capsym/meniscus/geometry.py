"""Where curves come close: nearest points between footprints, overlap and containment checks.

Curves are sampled densely; a k-d tree (scipy.spatial.cKDTree) finds, for every pair of
curves, whether they come within a given distance, and the nearest pair of samples is then
refined on finer local samples.  The result sets the node clustering
(``capsym.meniscus.nodes``) and the checks that footprints neither overlap nor touch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

__all__ = ["Approach", "approaches", "inside"]

_SAMPLES = 256


@dataclass(frozen=True)
class Approach:
    """Curves i and j come within ``distance`` at parameters ``theta_i``, ``theta_j``."""

    i: int
    j: int
    distance: float
    theta_i: float
    theta_j: float
    curvature_i: float
    curvature_j: float


def _samples(shape, m=_SAMPLES):
    theta = 2 * np.pi * np.arange(m) / m
    return theta, shape.z(theta)


def _curvature(shape, theta):
    """Signed curvature of the counter-clockwise curve (positive where convex)."""
    h = 1e-4
    d1 = shape.dz(np.array([theta]))[0]
    d2 = (shape.dz(np.array([theta + h]))[0] - shape.dz(np.array([theta - h]))[0]) / (2 * h)
    return float(np.imag(np.conj(d1) * d2) / abs(d1) ** 3)


def _refine(si, sj, ti, tj, span_i, span_j):
    for _ in range(4):
        a = ti + np.linspace(-span_i, span_i, 33)
        b = tj + np.linspace(-span_j, span_j, 33)
        d = np.abs(si.z(a)[:, None] - sj.z(b)[None, :])
        k = np.unravel_index(np.argmin(d), d.shape)
        ti, tj = a[k[0]], b[k[1]]
        span_i, span_j = span_i / 8, span_j / 8
    return float(d[k]), float(ti % (2 * np.pi)), float(tj % (2 * np.pi))


def _nearest_samples(zi, zj):
    d = np.abs(zi[:, None] - zj[None, :])
    k = np.unravel_index(np.argmin(d), d.shape)
    return d[k], k[0], k[1]


def approaches(shapes, within: float, enclosing: int | None = None) -> list[Approach]:
    """Every pair of ``shapes`` closer than ``within`` (each pair once, nearest points refined).

    Candidate pairs come from a k-d tree of the shapes' bounding circles, so the work grows
    with the number of neighbours, not with N^2; ``enclosing`` is the index of a shape that
    encloses the others (a container), paired with every shape whose bounding circle reaches
    within ``within`` of it.
    """
    centres = np.array([s.centre for s in shapes])
    sizes = np.array([s.size for s in shapes])
    inner = [k for k in range(len(shapes)) if k != enclosing]
    candidates = set()
    if len(inner) > 1:
        tree = cKDTree(centres[inner])
        reach = 2 * sizes[inner].max() + within
        for a, b in tree.query_pairs(reach, output_type="ndarray"):
            i, j = inner[a], inner[b]
            if np.hypot(*(centres[i] - centres[j])) < sizes[i] + sizes[j] + within:
                candidates.add((min(i, j), max(i, j)))
    if enclosing is not None:
        cont = shapes[enclosing]
        theta = 2 * np.pi * np.arange(4096) / 4096
        zc = cont.z(theta)
        ctree = cKDTree(np.column_stack([zc.real, zc.imag]))
        for k in inner:
            d, _ = ctree.query(centres[k])
            if d < sizes[k] + within + np.max(np.abs(np.diff(zc))):
                candidates.add((min(k, enclosing), max(k, enclosing)))
    samples = {}

    def sampled(k):
        if k not in samples:
            m = 4096 if k == enclosing else int(min(1024, max(128, 2 * shapes[k].base_nodes)))
            samples[k] = _samples(shapes[k], m)
        return samples[k]

    out = []
    for i, j in sorted(candidates):
        (ti_all, zi), (tj_all, zj) = sampled(i), sampled(j)
        _, p, q = _nearest_samples(zi, zj)
        span_i, span_j = 4 * np.pi / ti_all.size, 4 * np.pi / tj_all.size
        d, ti, tj = _refine(shapes[i], shapes[j], ti_all[p], tj_all[q], span_i, span_j)
        if d < within:
            out.append(Approach(i, j, d, ti, tj, _curvature(shapes[i], ti), _curvature(shapes[j], tj)))
    return out


def inside(shape, points: np.ndarray, m: int = 1024) -> np.ndarray:
    """Whether each point x + i y lies inside the closed curve (the polygon of ``m`` samples).

    A crossing-number test: a horizontal ray from each point crosses the polygon's edges an
    odd number of times if it is inside.  Points outside the polygon's bounding box are
    outside; the others are sorted by height, so each edge meets only the points in its
    band of heights (a slice): the work is ~ the number of points times the edges in a
    band, not points times ``m``.
    """
    z = _samples(shape, m)[1]
    pts = np.asarray(points)
    flat = pts.reshape(-1)
    out = np.zeros(flat.shape, bool)
    x0, y0 = z.real, z.imag
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    px, py = flat.real, flat.imag
    box = np.flatnonzero((px >= x0.min()) & (px <= x0.max()) & (py >= y0.min()) & (py <= y0.max()))
    if box.size:
        order = np.argsort(py[box], kind="stable")
        sx, sy = px[box][order], py[box][order]
        odd = np.zeros(box.size, bool)
        # half-open bands [min, max) count a vertex once and skip horizontal edges
        lo = np.searchsorted(sy, np.minimum(y0, y1), side="left")
        hi = np.searchsorted(sy, np.maximum(y0, y1), side="left")
        for e in np.flatnonzero(hi > lo):
            band = slice(lo[e], hi[e])
            cut = x0[e] + (sy[band] - y0[e]) * ((x1[e] - x0[e]) / (y1[e] - y0[e]))
            odd[band] ^= sx[band] < cut
        out[box[order]] = odd
    return out.reshape(pts.shape)
