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

from capsym.scene import scatter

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


def _mode_tail(x, top=MODES):
    """sum_{m > top} |c_m| x^(m - 2), for x <= 1/2 (c_m grows as m^3)."""
    m0 = top + 1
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
        g = scatter.at_ends(i_idx, j_idx, w_ij * m, w_ji * m, n)
        h = scatter.at_ends(i_idx, j_idx, (w_ij * m) ** 2, (w_ji * m) ** 2, n)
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


def mode_sums(z, a, Q, i_idx, j_idx, tail_budget=0.0):
    """E_3 over every triple whose two pairs are listed, with its gradients, by sums over the
    listed pairs for each mode (no list of triples).

    With c_j = a_j^2 conj(Q_j) and A_p(i) = sum_j c_j (z_i - z_j)^-p over the j listed with
    i, the sums over the pairs {j, k} of ``energy`` collapse for each mode m (p = m + 2) into

        E_3 = sum_i sum_m pi m (m + 1)^2 a_i^(2m) (|A_p(i)|^2 - S_p(i)),
        S_p(i) = sum_j |c_j|^2 |z_i - z_j|^-2p

    (the product of the sums over j and k is every ordered pair, less j = k).  Gradient
    (dE/dx + i dE/dy = 2 dE/dconj(z)) and W (dE = 2 Re(W dQ)) from the same sums with the
    weights a_i^(2m) conj(A_p(i)).  O(pairs x modes).

    Parameters
    ----------
    z : (N,) complex
        Centres, no two equal (scaled lengths).
    a : (N,) float
        Radii.
    Q : (N,) complex
        Effective quadrupoles.
    i_idx, j_idx : (P,) int
        The listed pairs, each once.
    tail_budget : float
        The modes summed are the fewest (up to ``MODES``) whose tail bound is within this.

    Returns
    -------
    E, grad, W, tail : as ``energy`` over those triples (``tail`` bounds the modes left out,
    |base| <= a_i^4 w_ij w_ik summed by g_i^2 - h_i with x <= a_i^2 / r_min^2, and the
    rounding, where |A_p|^2 - S_p may cancel).

    Examples
    --------
    >>> z = np.array([0, 4, 1 + 5j]); a = np.ones(3); Q = np.array([0.01, 0.02j, -0.01])
    >>> i, j = np.array([0, 0, 1]), np.array([1, 2, 2])
    >>> ci, cj, ck = triples(3, i, j)
    >>> bool(np.isclose(mode_sums(z, a, Q, i, j)[0], energy(z, a, Q, ci, cj, ck)[0], rtol=1e-12))
    True
    """
    z, a, Q = np.asarray(z, complex), np.asarray(a, float), np.asarray(Q, complex)
    i_idx, j_idx = np.asarray(i_idx, int), np.asarray(j_idx, int)
    n = len(z)
    grad, W = np.zeros(n, complex), np.zeros(n, complex)
    if n < 3 or not len(i_idx):
        return 0.0, grad, W, 0.0

    def at_both(v_i, v_j):
        """(N,) sums: v_i added at i, v_j at j, over the pairs."""
        return scatter.at_ends(i_idx, j_idx, v_i, v_j, n)

    c = a**2 * np.conj(Q)
    c2 = np.abs(c) ** 2
    ac = np.abs(c)
    d = z[i_idx] - z[j_idx]  # z_i - z_j; seen from j, -d
    r2 = d.real**2 + d.imag**2
    r4 = 1 / (r2 * r2)
    g = at_both(ac[j_idx] * r4, ac[i_idx] * r4)  # sum_j |c_j| r^-4
    h = at_both(c2[j_idx] * r4**2, c2[i_idx] * r4**2)
    rmin2 = np.full(n, np.inf)
    np.minimum.at(rmin2, i_idx, r2)
    np.minimum.at(rmin2, j_idx, r2)
    x = a**2 / rmin2
    weight = a**4 * np.maximum(g**2 - h, 0.0)
    top = next((m for m in range(2, MODES) if np.sum(weight * _mode_tail(x, m)) <= tail_budget), MODES)
    tail = float(np.sum(weight * _mode_tail(x, top)))
    inv = 1 / d
    cinv = np.conj(inv)  # 1 / conj(d)
    E = 0.0
    eps = (
        4
        * max(np.bincount(i_idx, minlength=n).max(), np.bincount(j_idx, minlength=n).max())
        * np.finfo(float).eps
    )
    rounding = 0.0
    A = {}
    pw = inv**3
    for p in range(4, top + 4):  # A_p(i), to p = top + 3 (the gradient needs A_(p + 1))
        pw = pw * inv
        A[p] = at_both(c[j_idx] * pw, c[i_idx] * pw * (-1) ** p)
    pw = inv**3
    rp = r4 / r2  # r^-6
    for m in range(2, top + 1):
        p = m + 2
        K = math.pi * m * (m + 1) ** 2
        pw = pw * inv  # d^-p
        rp = rp / r2  # r^-2p
        a2m = a ** (2 * m)
        S = at_both(c2[j_idx] * rp, c2[i_idx] * rp)
        U = at_both(a2m[j_idx] * rp, a2m[i_idx] * rp)
        E += K * float(np.sum(a2m * (np.abs(A[p]) ** 2 - S)))
        M = g * rmin2 ** (-(m - 2) / 2)  # sum_j |c_j| r^-p
        rounding += K * float(np.sum(a2m * ((2 * np.abs(A[p]) + eps * M) * eps * M + eps * S)))
        w = a2m * np.conj(A[p])
        # B(l) = sum_i w_i (z_l - z_i)^-(p + 1), C(l) = sum_i w_i (z_l - z_i)^-p (z_l - z_i = d at l = i)
        pw1 = pw * inv
        B = at_both(w[j_idx] * pw1, w[i_idx] * pw1 * (-1) ** (p + 1))
        Cm = at_both(w[j_idx] * pw, w[i_idx] * pw * (-1) ** p)
        # T1 = sum_j |c_j|^2 r^-2p / conj(z_l - z_j), T2 the same with a_j^(2m)
        rc_ = rp * cinv
        T1 = at_both(c2[j_idx] * rc_, -c2[i_idx] * rc_)
        T2 = at_both(a2m[j_idx] * rc_, -a2m[i_idx] * rc_)
        sign = (-1.0) ** p
        grad += (
            2
            * K
            * p
            * (-a2m * A[p] * np.conj(A[p + 1]) + np.conj(c) * np.conj(-sign * B) + a2m * T1 + c2 * T2)
        )
        W += a**2 * K * (np.conj(sign * Cm) - c * U)
    return E, grad, W, tail + rounding


def inside(groups):
    """(centre, one, other) of every triple whose three particles are in one group."""
    out = [], [], []
    for grp in groups:
        grp = np.asarray(grp, int)
        if len(grp) < 3:
            continue
        for pos, i in enumerate(grp):
            others = np.delete(grp, pos)
            p, q = np.triu_indices(len(others), 1)
            out[0].append(np.full(len(p), i))
            out[1].append(others[p])
            out[2].append(others[q])
    if not out[0]:
        e = np.zeros(0, int)
        return e, e, e
    return tuple(np.concatenate(v) for v in out)
