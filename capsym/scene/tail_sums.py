"""Bounds on sum_j r_ij^-p over the centres farther than rc from each centre, from where they are.

The pairs a compiled scene does not list are bounded together by such sums.  The densest
packing of the footprints bounds them for any arrangement, but a crowd is far sparser than
that (1000 disks 40 radii apart: about 500 times), and a bound that is loose by the crowd's
sparseness makes the compiler list every pair.  Here the centres are binned in square cells
of side rc / 4; every centre j of a cell C lies at least max(rc, dist(z_i, box_C)) from z_i
when it is farther than rc, box_C the bounding box of C's centres, so

    sum_{j: r_ij > rc} r_ij^-p  <=  sum_C n_C max(rc, dist(z_i, box_C))^-p  -  (1 + k_i) rc^-p,

k_i the centres j != i within rc of z_i (counted with scipy's cKDTree): each of them, and z_i
itself, lies in a cell whose box is within rc, so its term is exactly rc^-p and is removed
(as the exact count (centres of the cells within rc) - 1 - k_i times rc^-p: no cancellation;
with weights w_j, the weights instead of the counts, and 8 eps of the cells' for rounding).
What is left over-counts the centres beyond rc in cells that reach inside rc: measured at
rc from 0.2 to 2.5 mean spacings, within 1.25x of the sum for a uniform crowd (p = 4 to 12),
2.7x for a lattice or a line at p = 12 (``tests/test_scene_tail_sums.py``).  Cost: N times
the occupied cells (at most N), in blocks of particles, and the neighbour count.
"""

from __future__ import annotations

import numpy as np

from capsym.scene import scatter

__all__ = ["beyond"]

_BLOCK = 512


def beyond(z, rc: float, powers, *, weights=None, each: bool = False) -> dict:
    """{p: max over i of a bound on sum_{j: abs(z_j - z_i) > rc} w_j abs(z_j - z_i)^-p}
    (w_j = 1 unless ``weights``; with ``each``, the bound for every i, an (N,) array).

    Parameters
    ----------
    z : (N,) complex
        Centres (any length unit; rc in the same).
    rc : float
        The radius beyond which the centres are summed (> 0).
    powers : iterable of int
        The exponents p (> 2, so that the sums stay finite as the crowd grows).
    weights : (N,) float >= 0, optional
    each : bool

    Examples
    --------
    >>> z = np.array([0, 10, 20j, 30 + 30j])
    >>> b = beyond(z, 5.0, [4])[4]
    >>> exact = max(sum(abs(w - v) ** -4 for w in z if abs(w - v) > 5) for v in z)
    >>> bool(exact <= b)
    True
    """
    z = np.asarray(z, complex)
    if not (np.isfinite(rc) and rc > 0):
        raise ValueError(f"rc: expected a radius > 0; got {rc!r}")
    powers = [float(p) for p in powers]
    if any(p != int(p) or p <= 2 for p in powers):
        raise ValueError(f"powers: expected integers > 2; got {powers!r}")
    w = np.ones(len(z)) if weights is None else np.asarray(weights, float)
    if w.shape != z.shape or np.any(~(w >= 0)):
        raise ValueError("weights: expected one number >= 0 per centre")
    if len(z) < 2:
        return {p: np.zeros(len(z)) if each else 0.0 for p in powers}
    x, y = z.real, z.imag
    h = rc / 4
    ix = np.floor((x - x.min()) / h).astype(np.int64)
    iy = np.floor((y - y.min()) / h).astype(np.int64)
    _, cell, count = np.unique(ix * (iy.max() + 1) + iy, return_inverse=True, return_counts=True)
    m = len(count)
    count = np.bincount(cell, w, m)  # each cell's weight
    x0, x1 = np.full(m, np.inf), np.full(m, -np.inf)
    y0, y1 = np.full(m, np.inf), np.full(m, -np.inf)
    np.minimum.at(x0, cell, x)
    np.maximum.at(x1, cell, x)
    np.minimum.at(y0, cell, y)
    np.maximum.at(y1, cell, y)
    from scipy.spatial import cKDTree

    xy = np.column_stack([x, y])
    tree = cKDTree(xy)
    if weights is None:
        near = tree.query_ball_point(xy, rc, return_length=True).astype(float)  # z_i included
    else:  # the weight within rc of each centre, z_i's own included
        pairs = tree.query_pairs(rc, output_type="ndarray")
        near = w + scatter.at_ends(pairs[:, 0], pairs[:, 1], w[pairs[:, 1]], w[pairs[:, 0]], len(z))
    best = {p: np.zeros(len(z)) for p in powers}
    for start in range(0, len(z), _BLOCK):
        xs, ys = x[start : start + _BLOCK, None], y[start : start + _BLOCK, None]
        dx = np.maximum(np.maximum(x0 - xs, xs - x1), 0.0)
        dy = np.maximum(np.maximum(y0 - ys, ys - y1), 0.0)
        d2 = dx * dx + dy * dy
        inside = d2 <= rc * rc  # every centre within rc lies in such a cell
        # the centres of the cells that reach inside rc, less those within rc: an exact count
        held = inside.astype(float) @ count
        extra = np.maximum(held - near[start : start + _BLOCK], 0.0) + 8 * np.finfo(float).eps * held
        inv2 = np.where(inside, 0.0, 1 / np.maximum(d2, rc * rc))  # the other cells, each at its box
        # even powers by products (a float power is slow), odd ones with one square root
        even, root = {1: inv2}, np.sqrt(inv2) if any(int(p) % 2 for p in powers) else None
        for k in range(2, max(int(p) // 2 for p in powers) + 1):
            even[k] = even[k - 1] * inv2 if k - 1 in even else inv2**k
        for p in powers:
            k = int(p) // 2
            mat = even[k] if int(p) % 2 == 0 else even[k] * root
            best[p][start : start + _BLOCK] = mat @ count + extra * rc**-p
    # the rounding of m positive terms: at most 2 (m + 2) eps of the sum
    grow = 1 + 2 * (m + 2) * np.finfo(float).eps
    return {p: v * grow if each else float(v.max()) * grow for p, v in best.items()}
