"""The first non-additive (three-body) term of free circular quadrupoles, and a bound on the rest.

Conventions as in ``capsym.scene.compile``: particle k (centre z_k complex, radius a_k) carries
the data Re(Q_k e^{2 i phi}) on its contact line; energies in gamma L^2.

Derivation (method of reflections, all modes).  About particle i the meniscus is
Re(sum_n alpha_n w^-n + beta_n w^n), w = z - z_i.  A free particle's heave and tilt remove
the n = 0, 1 outgoing modes, and its pinned data fix, for n >= 2,
alpha_n = (conj(Q_i) delta_n2 - conj(beta_n) a_i^2) a_i^2 ... in general
alpha_n = delta_n2 conj(Q_i) a_i^2 - conj(beta_n) a_i^(2n).  Green's identity with zero net
force and torque leaves only the data's mode 2 against the normal slope, so the interaction
energy is exactly

    E_int = -2 pi sum_k a_k^2 Re(conj(Q_k) beta_2^(k)),

beta^(k) the regular part about k of every other particle's outgoing field.  A field
alpha (z - z_i)^-n about k (d = z_k - z_i) has the regular coefficients
beta_p = alpha (-1)^p C(n + p - 1, p) d^-(n + p).  One hop (j's data to k) gives the pair law
-12 pi a_j^2 a_k^2 Re(conj(Q_j Q_k) / d^4); two hops through the same pair are in the exact
pair solution; two hops j -> i -> k through a third particle i, with every mode m >= 2 that
j's data excites at i, give the three-body term

    E_3 = sum_{i} sum_{j != k} sum_{m >= 2} pi (-1)^m m (m + 1)^2 a_j^2 a_k^2 a_i^(2m)
          Re(conj(Q_k) Q_j conj(d_ij)^-(m + 2) d_ki^-(m + 2)),     d_ij = z_i - z_j, d_ki = z_k - z_i,

(the terms (j, k) and (k, j) are equal: reciprocity), 18 pi a^4 ... at m = 2, so on an
equilateral triangle of side L it falls as L^-8.  ``tests/test_scene_three_body.py`` checks
it against the meniscus solver on triangles.

The rest (three hops or more through three or more particles) is bounded with the hop
gains: in the norm sup_m |alpha_m| / a^m of each particle's outgoing field, one reflection
from i at l multiplies by at most G_li = sum_{n, m >= 2} C(n + m - 1, m) t^n s^m,
t = a_i / r, s = a_l / r, and the last hop into k's mode 2 by F_ki = sum_n C(n + 1, 2) a_i^n a_k^2 / r^(n + 2).
So |rest| <= 2 pi sum_{p >= 2} q^T F M^p q, q_k = |Q_k|: the p = 2 term is computed with
sparse products, and the rest by ||M||_2 <= sqrt(||M||_1 ||M||_inf) as a geometric series.
"""

from __future__ import annotations

import math

import numpy as np

#: modes m kept at the intermediate particle; the rest is bounded (see ``_mode_tail``)
MODES = 12
#: the weight of successive modes in the norm of the reflections' bound
LAMBDA = 0.5


def triples(n, i_idx, j_idx):
    """Every intermediate particle with each unordered pair of its neighbours.

    ``i_idx, j_idx``: the pair list (i < j).  Returns (centre, one, other) index arrays.
    """
    a = np.concatenate([i_idx, j_idx])
    b = np.concatenate([j_idx, i_idx])
    order = np.lexsort((b, a))
    a, b = a[order], b[order]
    start = np.searchsorted(a, np.arange(n))
    deg = np.bincount(a, minlength=n)
    centres, ones, others = [], [], []
    for d in np.unique(deg[deg >= 2]):
        c = np.flatnonzero(deg == d)
        p, q = np.triu_indices(d, 1)
        nb = b[start[c][:, None] + np.arange(d)[None, :]]  # (len(c), d) neighbours
        centres.append(np.repeat(c, len(p)))
        ones.append(nb[:, p].ravel())
        others.append(nb[:, q].ravel())
    if not centres:
        e = np.zeros(0, int)
        return e, e, e
    return np.concatenate(centres), np.concatenate(ones), np.concatenate(others)


def _coefficients(m):
    return math.pi * (-1.0) ** m * m * (m + 1) ** 2


def energy(z, a, Q, ci, cj, ck):
    """E_3 over the given triples (centre i, pair {j, k}), with its gradients.

    Returns
    -------
    E : float
    grad : (N,) complex, dE/dx + i dE/dy per particle
    W : (N,) complex, dE/dQ_k (Wirtinger: dE = 2 Re(W dQ))
    tail : float, a bound on the modes m > MODES left out
    """
    n = len(z)
    grad = np.zeros(n, complex)
    W = np.zeros(n, complex)
    if not len(ci):
        return 0.0, grad, W, 0.0
    dij = z[ci] - z[cj]
    dki = z[ck] - z[ci]
    ai2 = a[ci] ** 2
    u = ai2 / (np.conj(dij) * dki)  # (a_i^2 / (conj d_ij d_ki)): the ratio of successive modes
    # the m = 2 term's geometry without its coefficient, times conj(Q_k) Q_j
    geo2 = a[cj] ** 2 * a[ck] ** 2 * ai2**2 / (np.conj(dij) ** 4 * dki**4)
    base = geo2 * np.conj(Q[ck]) * Q[cj]
    G = np.zeros(len(ci), complex)  # sum_m c_m u^(m - 2) times base
    Gp = np.zeros(len(ci), complex)  # sum_m c_m (m + 2) u^(m - 2): for the derivatives
    um = np.ones(len(ci), complex)
    for m in range(2, MODES + 1):
        c = _coefficients(m)
        G += c * um
        Gp += c * (m + 2) * um
        um = um * u
    X = base * G  # one orientation; the other is equal
    E = float(np.sum(2 * X.real))
    # d/dz of 2 Re(X): the m-th term goes as conj(d_ij)^-(m+2) d_ki^-(m+2)
    Y = 2 * base * Gp  # sum_m (m + 2) X_m, doubled for the two orientations
    np.add.at(grad, ck, np.conj(-Y / dki))
    np.add.at(grad, cj, Y / np.conj(dij))
    np.add.at(grad, ci, -Y / np.conj(dij) + np.conj(Y / dki))
    # E = X + conj(X), X = conj(Q_k) Q_j geo: dE/dQ_j = X / Q_j, dE/dQ_k = conj(X) / Q_k
    geo = geo2 * G
    np.add.at(W, cj, np.conj(Q[ck]) * geo)
    np.add.at(W, ck, np.conj(Q[cj] * geo))
    x = np.abs(u)
    tail_terms = np.abs(base) * 2 * _mode_tail(x)
    return E, grad, W, float(np.sum(tail_terms))


def _mode_tail(x):
    """sum_{m > MODES} |c_m| x^(m - 2), for x <= 1/2 (c_m grows as m^3)."""
    m0 = MODES + 1
    first = abs(_coefficients(m0)) * x ** (m0 - 2)
    ratio = ((m0 + 1) / m0) ** 3 * x  # the largest ratio of successive terms beyond m0
    return np.where(ratio < 1, first / (1 - np.minimum(ratio, 0.999)), np.inf)


def leading_bound(a, qe, i_idx, j_idx, r, mask, g_tail=0.0):
    """sum_i |E_3(i)| over triples not all inside ``mask``'s kept set, by magnitudes:
    sum_i sum_{j != k} sum_m |c_m| a_i^(2m) w_ij w_ik (a_i^2 / (r_ij r_ik))^(m - 2),
    bounded with x <= a_i^2 / r_min^2; w_ij = |Q_j| a_j^2 / r_ij^4 (``mask`` marks the pairs
    whose triples are computed; a triple is computed when both its pairs are)."""
    return leading_bounds(a, qe, i_idx, j_idx, r, [mask], g_tail)[0]


def leading_bounds(a, qe, i_idx, j_idx, r, masks, g_tail=0.0):
    """``leading_bound`` for each of several masks (the sums over every pair are shared)."""
    n = len(a)
    w_ij = qe[j_idx] * a[j_idx] ** 2 / r**4
    w_ji = qe[i_idx] * a[i_idx] ** 2 / r**4

    def sums(m):
        g = np.bincount(i_idx, w_ij * m, n) + np.bincount(j_idx, w_ji * m, n)
        h = np.bincount(i_idx, (w_ij * m) ** 2, n) + np.bincount(j_idx, (w_ji * m) ** 2, n)
        return g, h

    g, h = sums(1.0)
    g = g + g_tail
    rmin = np.full(n, np.inf)
    if len(r):
        np.minimum.at(rmin, i_idx, r)
        np.minimum.at(rmin, j_idx, r)
    x = np.minimum(a**2 / rmin**2, 0.25)
    series = sum(abs(_coefficients(m)) * x ** (m - 2) for m in range(2, MODES + 1)) + _mode_tail(x)
    weight = a**4 * series
    out = []
    for mask in masks:
        gk, hk = sums(np.asarray(mask, float))
        out.append(float(np.sum(weight * ((g**2 - h) - (gk**2 - hk)))))
    return out


def _gain(t, s, lam=LAMBDA):
    """G(t, s): one reflection's gain, from i (t = a_i / r) to l (s = a_l / r), in the norm
    sup_m |alpha_m| / (a^m lam^(m - 2)):

        G = sup_{m >= 2} sum_{n >= 2} C(n + m - 1, m) (t lam)^n (s / lam)^m
          = sup_m (s / lam)^m y [(1 - y)^-(m + 1) - 1],   y = t lam,

    the sup taken over m = 2, 3 and, beyond, bounded by y / (1 - y) (s / (lam (1 - y)))^4
    (each term is below y (1 - y)^-(m + 1) (s / lam)^m)."""
    y = t * lam
    v = s / lam
    inv = 1 / (1 - y)
    inv3 = inv * inv * inv
    v2 = v * v
    # (1 - y)^-3 - 1 and (1 - y)^-4 - 1 without cancellation for small y
    best = np.maximum(
        v2 * y * (y * (3 - 3 * y + y * y) * inv3), v2 * v * y * (y * (4 - y * (6 - y * (4 - y))) * inv3 * inv)
    )
    w = v * inv
    w2 = w * w
    beyond = np.where(w < 1, y * inv * (w2 * w2), np.inf)
    return np.maximum(best, beyond)


def _last_hop(t, s, lam=LAMBDA):
    """F = sum_{n >= 2} C(n + 1, 2) t^n lam^(n - 2) s^2 = (s / lam)^2 y [(1 - y)^-3 - 1], y = t lam:
    the last hop, from i's outgoing field (in the norm of ``_gain``) to l's regular mode 2."""
    y = t * lam
    inv = 1 / (1 - y)
    v = s / lam
    return v * v * y * (y * (3 - 3 * y + y * y) * inv * inv * inv)  # (1 - y)^-3 - 1, no cancellation


def rest_bound(a, qe, i_idx, j_idx, r, tail_row=0.0, t_tail=0.25, built=None):
    """Bound on every path of three hops or more (see the module docstring).

    ``tail_row`` bounds, for every particle, the sum of (a_max / r)^4 over the pairs not
    enumerated, all with a_max / r <= ``t_tail`` (G / (t s)^2 and F / (t s)^2 grow with t and s).
    ``built``: the gains and last hops of ``capsym.scene.post_reflection.graph`` for these
    pairs, if already built (its particle block is M and F here).
    """
    from capsym.scene.post_reflection import graph

    n = len(a)
    if not len(r):
        return 0.0
    built = graph(a, i_idx, j_idx, r) if built is None else built
    if built is False:
        return math.inf
    M, F = built
    if M.shape[0] > n:
        M, F = M[:n, :n], F[:n, :n]
    v = M @ (M @ qe)
    # three hops; those that only go back and forth between two particles are in the pair solution
    two = F.multiply(M.T).multiply(M)
    first = float(qe @ (F @ v)) - float(qe @ (two @ qe))
    k_inf = float(np.max(np.asarray(M.sum(axis=1)).ravel()))
    k_one = float(np.max(np.asarray(M.sum(axis=0)).ravel()))
    f_inf = float(np.max(np.asarray(F.sum(axis=1)).ravel()))
    tt = np.array([t_tail])
    tau = tail_row * float(max(_gain(tt, tt)[0], _last_hop(tt, tt)[0])) / t_tail**4
    rho = math.sqrt((k_inf + tau) * (k_one + tau))
    if rho >= 1 or k_inf + tau >= 1:
        return math.inf
    u = F.T @ qe
    rest = float(np.linalg.norm(u) * np.linalg.norm(M @ v) / (1 - rho))
    # the pairs not enumerated: every product with one of their factors, in the inf-norm
    x, x0 = k_inf + tau, k_inf
    missing = n * float(qe.max()) ** 2 * ((f_inf + tau) * x**2 / (1 - x) - f_inf * x0**2 / (1 - x0))
    missing = max(missing, 0.0)
    return 2 * math.pi * (first + rest + missing)
