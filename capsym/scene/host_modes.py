"""A bound on the interactions of each particle's higher host modes, which the model leaves out.

Around a post the log host -s ln|w| (s = R_m tan psi) has about particle k, at distance L_k
from the post's centre, the modes n >= 3 with coefficients beta_n = -s (-1)^(n + 1) / (n w_k^n);
a free particle cancels them on its contact line, so its disturbance carries, besides its
effective quadrupole, the data D_n = -beta_n a^n, |D_n| = s (a / L)^n / n, and the outgoing
multipoles alpha_n = -conj(beta_n) a^(2n).  Their own energy is in the host term
(pi s^2 [-ln(1 - x) - x - x^2 / 2], x = (a / L)^2); their interactions with the other
particles and the post are not modelled, and this module bounds them.

With data in every mode the interaction energy is -pi sum_k sum_m m a_k^m Re(conj(D_km) beta_m^(k))
(``capsym.scene.three_body`` for mode 2), so a path ending at k in mode m >= 3 weighs
pi s (a_k / L_k)^m |beta_m^(k)| a_k^m.  In the norm of ``capsym.scene.three_body`` the higher
modes start with sup_n s (a / L)^n / (n lam^(n - 2)) = s (a / L)^3 / (3 lam) (a / L < lam).  The
bound is the sum over every path of hops (``capsym.scene.post_reflection.graph``) of
(end weight) x (gains) x (start norm), less the paths that start and end in mode 2 (the
model's own): p = 0, 1 and 2 hops path by path, the rest by the spectral-norm series; the
paths through pairs not listed in the inf-norm, by the kinds of their start and end (the
mode-2-to-mode-2 ones are the pair law's tail and the three-body and post bounds').
"""

from __future__ import annotations

import math

import numpy as np

from capsym.scene import post_reflection as pr
from capsym.scene import scatter
from capsym.scene import three_body as tb

#: end modes m summed; the rest bounded geometrically
MODES = 6


def _sum_modes(x, y, first):
    """sum_{m >= 3} x^m S_first(m, y), S_2 = y [(1 - y)^-(m + 1) - 1], S_1 = y (1 - y)^-(m + 1);
    the modes beyond MODES by a geometric series in x / (1 - y) (inf where it diverges)."""
    total = np.zeros_like(x)
    inv = 1 / (1 - y)
    log1m = np.log1p(-y)
    inv_m1 = inv**4  # (1 - y)^-(m + 1) at m = 3, then by products (powers of arrays are slow)
    xm = x**3
    for m in range(3, MODES + 1):
        # (1 - y)^-(m + 1) - 1 without cancellation for small y
        S = -np.expm1((m + 1) * log1m) * inv_m1 if first == 2 else inv_m1
        total += xm * (y * S)
        inv_m1 = inv_m1 * inv
        xm = xm * x
    w = x * inv
    tail = np.where(w < 1, y / (1 - y) * w ** (MODES + 1) / (1 - np.minimum(w, 0.999)), np.inf)
    return total + tail


def bound(
    a, Q, qe, i_idx, j_idx, r, z, centre, s, Rm, Rring, tail_row=0.0, t_tail=0.25, computed=None, built=None
):
    """Bound (gamma L^2) on every interaction that involves a particle's host modes n >= 3.

    ``Q``: effective quadrupoles (complex), ``qe`` = |Q|; ``z`` centres, ``centre`` the post's,
    ``s`` = R_m tan psi, all in the scaled lengths; ``computed`` marks the pairs whose direct
    terms (``direct``) are in the energy, left out of the first term here.  Returns inf where the
    series do not converge.
    """
    args = (a, Q, qe, i_idx, j_idx, r, z, centre, s, Rm, Rring)
    return bounds(*args, tail_row=tail_row, t_tail=t_tail, masks=[computed], built=built)[0]


def bounds(
    a, Q, qe, i_idx, j_idx, r, z, centre, s, Rm, Rring, tail_row=0.0, t_tail=0.25, masks=(None,), built=None
):
    """``bound`` for each of several ``computed`` masks (the rest of the bound is shared)."""
    from scipy.sparse import coo_matrix

    n = len(a)
    lam, mu = tb.LAMBDA, pr.MU
    d = np.abs(z - centre)
    u = a / d  # a / L
    if np.max(u) >= lam:
        return [math.inf] * len(masks)
    built = pr.graph(a, i_idx, j_idx, r, d, Rm, Rring) if built is None else built
    if built is False:
        return [math.inf] * len(masks)
    M, F = built
    size = M.shape[0]
    # end weights: mode 2 (the model's quadrupole) and the higher modes
    Eq = F.multiply(np.concatenate([2 * math.pi * qe, [0.0, 0.0]])[:, None]).tocsr()
    rows, cols, vals = [], [], []
    for ki, ii in ((j_idx, i_idx), (i_idx, j_idx)):  # end k, source i
        x = u[ki] * a[ki] / r
        y = lam * a[ii] / r
        rows.append(ki)
        cols.append(ii)
        vals.append(math.pi * s * lam**-2 * _sum_modes(x, y, 2))
    pair_vals = np.concatenate(vals)  # one entry per pair and orientation
    pair_cols = np.concatenate(cols)
    k = np.arange(n)
    # from the post's multipoles (weight mu, modes >= 1) and from its mean
    y = mu * Rm / d
    rows.append(k)
    cols.append(np.full(n, n))
    vals.append(math.pi * s * mu**-2 * _sum_modes(u * u, y, 1))
    if math.isfinite(Rring):
        Lam = math.log(Rring / Rm)
        x = u * u
        rows.append(k)
        cols.append(np.full(n, n + 1))
        vals.append(math.pi * s / Lam * x**3 / 3 / (1 - x))
    v = np.concatenate(vals)
    if np.any(~np.isfinite(v)):
        return [math.inf] * len(masks)
    Eh = coo_matrix((v, (np.concatenate(rows), np.concatenate(cols))), shape=(size, size)).tocsr()
    q = np.concatenate([qe, [0.0, 0.0]])
    qh = np.concatenate([s * u**3 / (3 * lam), [0.0, 0.0]])
    E_all, x_all = Eq + Eh, q + qh
    ones = np.ones(size)
    # direct terms (no hop) of each pair: their end weights, both kinds of end, less the
    # model's own (mode 2 to mode 2); summed over the pairs whose direct terms are not computed
    fq0 = np.concatenate(
        [
            2 * math.pi * qe[ki] * tb._last_hop(a[ii] / r, a[ki] / r)
            for ki, ii in ((j_idx, i_idx), (i_idx, j_idx))
        ]
    )
    direct0 = (fq0 + pair_vals) * x_all[pair_cols] - fq0 * q[pair_cols]
    # one and two hops summed path by path (every weight is >= 0), three or more by the norm series
    Mx, Mq = M @ x_all, M @ q
    MMx = M @ Mx
    hops = float(ones @ (E_all @ Mx) - ones @ (Eq @ Mq))
    hops += float(ones @ (E_all @ MMx) - ones @ (Eq @ (M @ Mq)))
    k_inf, k_one, tau = pr.norms(M, tail_row, t_tail)
    rho = math.sqrt((k_inf + tau) * (k_one + tau))
    if rho >= 1 or k_inf + tau >= 1:
        return [math.inf] * len(masks)
    rest = float(np.linalg.norm(E_all.T @ ones) * np.linalg.norm(M @ MMx) / (1 - rho))
    # pairs not enumerated, in the inf-norm, by the kinds of a path's start and end: every path
    # with a factor from an unlisted pair is below start x (row sums + tau)^hops x end, and
    # the paths from mode 2 to mode 2 are the model's own (the pair law's tail and the
    # three-body and post bounds), so only the other three kinds are summed here
    xk, x0 = k_inf + tau, k_inf
    ends = {
        "q": (float(np.max(np.asarray(Eq.sum(axis=1)).ravel())), tau * 2 * math.pi * float(qe.max())),
        "h": (float(np.max(np.asarray(Eh.sum(axis=1)).ravel())), tau * math.pi * s * float(np.max(u)) ** 3),
    }
    starts = {"q": float(qe.max()), "h": float(np.max(qh))}
    missing = 0.0
    for start, end in (("q", "h"), ("h", "q"), ("h", "h")):
        e_inf, e_tau = ends[end]
        missing += n * starts[start] * max(0.0, (e_inf + e_tau) / (1 - xk) - e_inf / (1 - x0))
    out = []
    for computed in masks:
        keep = np.ones(len(r), bool) if computed is None else ~np.asarray(computed, bool)
        low = float(np.sum(direct0[np.concatenate([keep, keep])])) + hops
        out.append(max(low, 0.0) + rest + missing)
    return out


#: modes of the host's disturbance computed in the direct interactions (the rest bounded)
DIRECT_MODES = 6


def data(z, a, Qe, centre, s, modes=DIRECT_MODES):
    """(N, modes + 1) complex: column 2 the effective quadrupole, column n >= 3 the data
    D_n = s (-1)^(n + 1) a^n / (n w^n), w = z - centre (columns 0, 1 unused)."""
    w = z - centre
    D = np.zeros((len(z), modes + 1), complex)
    D[:, 2] = Qe
    for n in range(3, modes + 1):
        D[:, n] = s * (-1) ** (n + 1) * a**n / (n * w**n)
    return D


def direct(z, a, D, centre, i_idx, j_idx):
    """The direct interactions (no reflection) between the data of every mode 2..DIRECT_MODES
    of each pair, less the quadrupole-quadrupole term (the pair solution's own):

        sum over ends k and sources j of -pi sum_{m, n} m a_k^m Re(conj(D_km) alpha_jn (-1)^m
        C(n + m - 1, m) d^-(n + m)),  alpha_jn = conj(D_jn) a_j^n,  d = z_k - z_j.

    Returns E, the gradient dE/dx + i dE/dy (N,), dE/dQ (N,) (through column 2)."""
    n_all = len(z)
    modes = D.shape[1] - 1
    E = 0.0
    w = z - centre
    grad_parts, W_parts = [], []  # per pair, summed into the particles once at the end
    for src, end in ((i_idx, j_idx), (j_idx, i_idx)):
        d = z[end] - z[src]
        inv = 1 / d
        wk, wj = np.conj(w[end]), np.conj(w[src])
        ge_sum = np.zeros(len(d), complex)
        gs_sum = np.zeros(len(d), complex)
        We_sum = np.zeros(len(d), complex)
        Ws_sum = np.zeros(len(d), complex)
        inv_p = {4: inv**4}
        for p in range(5, 2 * modes + 1):
            inv_p[p] = inv_p[p - 1] * inv
        a_end = {m: a[end] ** m for m in range(2, modes + 1)}
        a_src = {m: a[src] ** m for m in range(2, modes + 1)}
        for m in range(2, modes + 1):
            for n in range(2, modes + 1):
                if m == n == 2:
                    continue
                p = n + m
                K = -math.pi * m * (-1) ** m * math.comb(n + m - 1, m)
                geo = K * a_end[m] * a_src[n] * inv_p[p]
                G = np.conj(D[end, m]) * np.conj(D[src, n]) * geo
                E += float(np.sum(G.real))
                ge = np.conj(-p * G * inv)
                gs = np.conj(p * G * inv)
                if m >= 3:
                    ge = ge - m * G / wk
                if n >= 3:
                    gs = gs - n * G / wj
                ge_sum += ge
                gs_sum += gs
                if m == 2:  # E = Re(G), G linear in conj(Q_end): dE/dQ_end = conj(G / conj(Q_end)) / 2
                    We_sum += np.conj(np.conj(D[src, n]) * geo) / 2
                if n == 2:
                    Ws_sum += np.conj(np.conj(D[end, m]) * geo) / 2
        grad_parts += [(end, ge_sum), (src, gs_sum)]
        W_parts += [(end, We_sum), (src, Ws_sum)]

    def gather(parts):
        idx = np.concatenate([k for k, _ in parts])
        v = np.concatenate([x for _, x in parts])
        return scatter.at(idx, v, n_all)

    return E, gather(grad_parts), gather(W_parts)


def direct_tail(a, qe, i_idx, j_idx, r, L, s, modes=DIRECT_MODES):
    """Bound on the direct terms with a mode above ``modes``, both orientations.

    With |D_n| <= sigma (a / L)^n / n (sigma = max(s, 2 |Q| L^2 / a^2)) and
    C(n + m - 1, m) <= 2^(n + m), a term is below pi sigma^2 (2 X)^(n + m), X = max a^2 / (L r)
    over the pair, so the terms with n or m above ``modes`` sum to at most
    2 pi sigma^2 (2 X)^(modes + 3) / (1 - 2 X)^2 per orientation."""
    if not len(r):
        return 0.0
    X = np.maximum(a[i_idx] ** 2 / (L[i_idx] * r), a[j_idx] ** 2 / (L[j_idx] * r))
    if np.max(X) >= 0.5:
        return math.inf
    sigma = max(s, float(np.max(2 * qe * (L / a) ** 2)))
    return float(np.sum(2 * 2 * math.pi * sigma**2 * (2 * X) ** (modes + 3) / (1 - 2 * X) ** 2))
