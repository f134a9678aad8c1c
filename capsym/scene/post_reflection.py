"""The pinned post's reflection of the particles' fields, computed, and a bound on what follows it.

Conventions of ``capsym.scene.three_body``: particle k at z_k, radius a_k, effective data
Q_k (the coefficient of e^{2 i phi}); the post a circle of radius R_m at c on which the
disturbance vanishes (the host is pinned there), inside a ring at R_ring where it vanishes too.

Derivation.  Particle j's field Re(conj(Q_j) a_j^2 (z - z_j)^-2) has about the post the
regular coefficients beta_n = conj(Q_j) a_j^2 (-1)^n (n + 1) (c - z_j)^-(n + 2).  The post
answers mode n >= 1 with alpha_n = -conj(beta_n) R_m^(2n) (zero disturbance on |w| = R_m), and
the mean c_0 = Re(beta_0) with c_0 ln(r / R_ring) / Lambda, Lambda = ln(R_ring / R_m).  With
E_int = -2 pi sum_k a_k^2 Re(conj(Q_k) beta_2^(k)) (``capsym.scene.three_body``) and
d_k = z_k - c, every path j -> post -> k sums to

    E_post = 2 pi sum_{n >= 1} R_m^(2n) n (n + 1)^2 / 2 |S_n|^2 + pi Re(S_0)^2 / Lambda,
    S_n = sum_k a_k^2 conj(Q_k) d_k^-(n + 2),

>= 0 (a pinned post only raises the energy).  The paths with two reflections or more that
meet the post are bounded as in ``capsym.scene.three_body.rest_bound``, with the post as
two more nodes (its multipoles, in the norm sup_n |alpha_n| / (R_m^n mu^(n - 2)), and its
mean c_0); reflections by the ring are left out (its distance is many times the scene's).
"""

from __future__ import annotations

import math

import numpy as np

from capsym.scene import three_body as tb

#: the post's modes computed; the rest is bounded
MODES = 60
#: the weight of successive modes in the post's norm
MU = 0.9


def energy(z, a, Q, centre, Rm, Rring):
    """E_post, its gradient dE/dx + i dE/dy (N,), dE/dQ (N,), and a bound on the modes left out."""
    d = z - centre
    Lam = math.log(Rring / Rm) if math.isfinite(Rring) else math.inf
    w = a**2 * np.conj(Q)
    E, grad, W = 0.0, np.zeros(len(z), complex), np.zeros(len(z), complex)
    inv = 1 / d
    p = inv**2  # d^-(n + 2) at n = 0
    S0 = np.sum(w * p)
    if math.isfinite(Lam):
        E += math.pi * S0.real**2 / Lam
        grad += 2 * math.pi / Lam * S0.real * np.conj(-2 * w * p * inv)
        W += math.pi / Lam * S0.real * a**2 * np.conj(p)
    for n in range(1, MODES + 1):
        p = p * inv
        c = 2 * math.pi * Rm ** (2 * n) * n * (n + 1) ** 2 / 2
        S = np.sum(w * p)
        E += c * abs(S) ** 2
        grad += 2 * c * S * np.conj(-(n + 2) * w * p * inv)
        W += c * S * a**2 * np.conj(p)
    if math.isfinite(Rring):  # the ring's reflection (see ``ring``)
        Er, gr, Wr, tail_r = ring(d, a, Q, Rring)
        E, grad, W = E + Er, grad + gr, W + Wr
    else:
        tail_r = 0.0
    x = Rm**2 / np.min(np.abs(d)) ** 2
    m = MODES + 1
    q = float(np.sum(np.abs(w) / np.abs(d) ** 2))  # |S_n| <= q / L_min^n
    ratio = x * (1 + 1 / m) ** 3  # the largest ratio of successive terms beyond m
    tail = 2 * math.pi * q**2 * m * (m + 1) ** 2 / 2 * x**m / (1 - ratio) if ratio < 1 else math.inf
    return float(E), grad, W, float(tail) + tail_r


def ring(d, a, Q, R):
    """The pinned ring's reflection: E_ring = 2 pi sum_{m >= 2} (m - 1)^2 m / 2 R^-2m |T_m|^2,
    T_m = sum_k a_k^2 conj(Q_k) d_k^(m - 2), d_k from the ring's centre.

    Particle k's field conj(Q_k) a_k^2 (z - z_k)^-2 is, on |z| = R, sum_m (m - 1) conj(Q_k) a_k^2
    d_k^(m - 2) z^-m; the ring cancels each z^-m with -conj(c_m) R^-2m z^m, whose mode 2 at
    particle k is C(m, 2) d_k^(m - 2) times that.  Returns E, gradient, dE/dQ and the modes' tail."""
    w = a**2 * np.conj(Q)
    rho = float(np.max(np.abs(d))) / R
    modes = int(min(400, max(20, math.ceil(60 / max(-math.log(rho), 1e-3)))))
    E, grad, W = 0.0, np.zeros(len(d), complex), np.zeros(len(d), complex)
    dn = d / R  # in units of the ring: T_m R^-(m - 2) stays finite
    pm = np.ones(len(d), complex)  # dn^(m - 2)
    dpm = np.zeros(len(d), complex)  # (m - 2) dn^(m - 3)
    for m in range(2, modes + 1):
        c = 2 * math.pi * (m - 1) ** 2 * m / 2 / R**4
        T = np.sum(w * pm)
        E += c * abs(T) ** 2
        grad += 2 * c * T * np.conj(w * dpm) / R
        W += c * T * a**2 * np.conj(pm)
        dpm = (m - 1) * pm
        pm = pm * dn
    q = float(np.sum(np.abs(w)))
    m = modes + 1
    ratio = rho**2 * (1 + 1 / (m - 1)) ** 3
    tail = (
        2 * math.pi * q**2 * (m - 1) ** 2 * m / 2 * rho ** (2 * m) / R**4 / (1 - ratio)
        if ratio < 1
        else math.inf
    )
    return float(E), grad, W, float(tail)


def _particle_to_post(t, s, lam, mu):
    """Gain from a particle (norm weight lam) to the post's modes n >= 1 (weight mu):
    sup_{n >= 1} sum_{m >= 2} C(m + n - 1, n) t^m lam^(m - 2) s^n mu^-(n - 2),
    t = a_i / L, s = R_m / L: sum_m = y [(1 - y)^-(n + 1) - 1], y = t lam."""
    y = t * lam
    v = s / mu
    best = np.zeros_like(t)
    for n in range(1, 30):
        best = np.maximum(best, v**n * y * ((1 - y) ** (-(n + 1)) - 1))
    ww = v / (1 - y)
    beyond = np.where(ww < 1, y / (1 - y) * ww**30, np.inf)
    return np.maximum(best, beyond) * mu**2 / lam**2


def _post_to_particle(t, s, lam, mu):
    """Gain from the post (t = R_m / L, weight mu) to a particle's modes m >= 2 (s = a_l / L,
    weight lam): sup_m sum_{n >= 1} C(n + m - 1, m) (t mu)^n (s / lam)^m, sum_n = y (1 - y)^-(m + 1)."""
    y = t * mu
    v = s / lam
    best = np.zeros_like(t)
    for m in range(2, 11):
        best = np.maximum(best, v**m * y * (1 - y) ** (-(m + 1)))
    ww = v / (1 - y)
    beyond = np.where(ww < 1, y / (1 - y) * ww**11, np.inf)
    return np.maximum(best, beyond) * lam**2 / mu**2


def graph(a, i_idx, j_idx, r, d=None, Rm=None, Rring=None):
    """The hop gains M and the last hops F (to each particle's mode 2) between the particles
    and, with ``d`` (distances to the post), the post's two nodes N (multipoles) and N + 1
    (its mean).  Returns (M, F), or False where a series does not converge."""
    from scipy.sparse import coo_matrix

    n = len(a)
    lam, mu = tb.LAMBDA, MU
    ti, tj = a[i_idx] / r, a[j_idx] / r
    if len(r) and np.max(np.maximum(ti, tj)) > 1 / 3:
        return False
    rows = [j_idx, i_idx]
    cols = [i_idx, j_idx]
    gm = [tb._gain(ti, tj), tb._gain(tj, ti)]
    fm = [tb._last_hop(ti, tj), tb._last_hop(tj, ti)]
    size = n
    if d is not None:
        size = n + 2
        Lam = math.log(Rring / Rm) if math.isfinite(Rring) else math.inf
        k = np.arange(n)
        tp, sp = a / d, Rm / d
        if np.max(tp) >= lam:  # the mean's gain below takes its sup at mode 2 only for a / L < lam
            return False
        P, P0 = n, n + 1
        # particle -> post multipoles, post multipoles -> particle, and the last hop from the post
        rows += [np.full(n, P), k]
        cols += [k, np.full(n, P)]
        gm += [_particle_to_post(tp, sp, lam, mu), _post_to_particle(sp, tp, lam, mu)]
        y = sp * mu
        fm += [np.zeros(n), tp**2 * y * (1 - y) ** -3 / mu**2]
        if math.isfinite(Lam):
            yl = tp * lam
            rows += [np.full(n, P0), k]
            cols += [k, np.full(n, P0)]
            gm += [yl**2 / (1 - yl) / lam**2, tp**2 / 2 / Lam]
            fm += [np.zeros(n), tp**2 / 2 / Lam]
    g = np.concatenate(gm)
    if np.any(~np.isfinite(g)):
        return False
    ri, ci = np.concatenate(rows), np.concatenate(cols)
    # one sort of the (unique) entries serves both matrices: build with the entries' indices
    order = coo_matrix((np.arange(1, len(g) + 1, dtype=float), (ri, ci)), shape=(size, size)).tocsr()
    perm = order.data.astype(np.int64) - 1
    M = order.copy()
    M.data = g[perm]
    F = order
    F.data = np.concatenate(fm)[perm]
    return M, F


def norms(M, tail_row=0.0, t_tail=0.25):
    """(||M||_inf, ||M||_1, tau): the row and column sums' maxima and the unenumerated pairs' share."""
    k_inf = float(np.max(np.asarray(M.sum(axis=1)).ravel()))
    k_one = float(np.max(np.asarray(M.sum(axis=0)).ravel()))
    tt = np.array([t_tail])
    tau = tail_row * float(max(tb._gain(tt, tt)[0], tb._last_hop(tt, tt)[0])) / t_tail**4
    return k_inf, k_one, tau


def rest_bound(a, qe, i_idx, j_idx, r, d, Rm, Rring, tail_row=0.0, t_tail=0.25, built=None):
    """Bound on the paths with two reflections or more that meet the post.

    ``d``: |z_k - c| per particle.  Nodes 0..N-1 the particles, N the post's multipoles,
    N + 1 its mean (when the ring is finite).  Returns inf where a series does not converge.
    """
    n = len(a)
    built = graph(a, i_idx, j_idx, r, d, Rm, Rring) if built is None else built
    if built is False:
        return math.inf
    M, F = built
    q = np.concatenate([qe, [0.0, 0.0]])
    # three hops with the post, less those without it (bounded in capsym.scene.three_body)
    Mp, Fp = M[:n, :n], F[:n, :n]
    first = float(q @ (F @ (M @ (M @ q)))) - float(qe @ (Fp @ (Mp @ (Mp @ qe))))
    k_inf, k_one, tau = norms(M, tail_row, t_tail)
    rho = math.sqrt((k_inf + tau) * (k_one + tau))
    if rho >= 1:
        return math.inf
    v = M @ (M @ (M @ q))
    rest = float(np.linalg.norm(F.T @ q) * np.linalg.norm(v) / (1 - rho))
    f_inf = float(np.max(np.asarray(F.sum(axis=1)).ravel()))
    x, x0 = k_inf + tau, k_inf
    missing = max(0.0, n * float(qe.max()) ** 2 * ((f_inf + tau) * x**2 / (1 - x) - f_inf * x0**2 / (1 - x0)))
    return 2 * math.pi * (max(first, 0.0) + rest + missing)
