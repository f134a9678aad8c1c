"""The pair law's leading term summed over the pairs a compiled scene does not list.

Free circles of one radius a with effective quadrupoles Q interact, to leading order in
a / r, as -12 pi Re(c_i c_j / (z_i - z_j)^4), c = conj(Q) a^2 (``capsym.scene.three_body``'s
one hop); the next terms fall as r^-8 (the self part) and r^-12 (the pair part's next).
So the compiler lists only the pairs near enough to need more than this term and takes the
others' from

    Phi_p(z_i) = sum_{j not listed with i, j != i} c_j (z_i - z_j)^-p,    p = 4, 5,

bounding only their r^-8 and r^-12 remainders.  Energy -6 pi Re sum_i c_i Phi_4(z_i); the
gradient dE/dx_i + i dE/dy_i = conj(48 pi c_i Phi_5(z_i)) (E is the real part of a function
holomorphic in each z_i); in the sense dE = 2 Re(W dQ), W_i = -6 pi a^2 conj(Phi_4(z_i)).

Up to ``DENSE`` particles the sums are direct (every pair, less the listed ones: blocks of
rows).  Beyond, pyfmmlib's Laplace FMM gives the Cauchy sums S(zeta) = sum_j c_j / (zeta - z_j)
at ``POINTS`` points on a circle of radius rho_i = min(d_i, rc) / 2 about each centre (d_i
its nearest neighbour's distance); less z_i's own term and its listed neighbours' (computed
directly), S holds only centres beyond rc, so it is holomorphic in the disk and its Taylor
coefficients, the trapezoidal means b_n = <S (zeta - z_i)^-n>, are b_n = (-1)^n Phi_(n+1)(z_i)
up to the aliased b_(n+kM) rho^(kM): below 2^(1 - M) of sum_j abs(c_j) r^-(n+1) over the
centres beyond rc, since rho <= rc / 2.
"""

from __future__ import annotations

import math

import numpy as np

from capsym.scene import scatter

__all__ = ["DENSE", "POINTS", "leading_sums", "pair_energy", "remainder"]

#: particles up to which the sums are direct (N^2 complex terms, in blocks; measured: 0.47 s
#: at N = 4000 against the FMM's 1.8 s, which grows as N)
DENSE = 16000
#: points per circle for the FMM's Taylor coefficients (aliasing below 2^(1 - POINTS))
POINTS = 32
#: pyfmmlib's relative precision at iprec = 4, taken 10x above ``capsym.meniscus.operator``'s
#: (the circles' values, amplified by rho^-3, were measured off by 1.5x that)
_FMM_PRECISION = 1e-13
_BLOCK = 256


def leading_sums(z, c, i_idx, j_idx, rc, *, method=None):
    """(Phi_4, Phi_5, err_4, err_5) at every centre, over the centres not listed with it.

    Parameters
    ----------
    z : (N,) complex
        Centres, no two equal (scaled lengths).
    c : (N,) complex
        Weights (conj(Q) a^2 for the pair law).
    i_idx, j_idx : (P,) int
        The listed pairs (each once); every pair not listed must be farther apart than rc.
    rc : float
        The neighbour radius (> 0).
    method : {"direct", "fmm", None}
        None: direct up to ``DENSE`` centres, the FMM beyond.

    Returns
    -------
    Phi4, Phi5 : (N,) complex
    err4, err5 : (N,) float, bounds on their errors (rounding; or aliasing and the FMM's
        precision).

    Examples
    --------
    >>> z = np.array([0, 3, 7j]); c = np.array([1, 2j, -1])
    >>> p4, p5, e4, e5 = leading_sums(z, c, np.array([0]), np.array([1]), 3.5)
    >>> bool(abs(p4[0] - (-1) / (0 - 7j) ** 4) <= e4[0])  # the pair (0, 1) is listed
    True
    """
    z = np.asarray(z, complex)
    c = np.asarray(c, complex)
    i_idx, j_idx = np.asarray(i_idx, int), np.asarray(j_idx, int)
    if z.shape != c.shape or z.ndim != 1:
        raise ValueError(f"z, c: expected two arrays of one shape (N,); got {z.shape} and {c.shape}")
    if i_idx.shape != j_idx.shape:
        raise ValueError("i_idx, j_idx: expected two arrays of one shape")
    if not (math.isfinite(rc) and rc > 0):
        raise ValueError(f"rc: expected a radius > 0; got {rc!r}")
    if method not in (None, "direct", "fmm"):
        raise ValueError(f"method: expected 'direct', 'fmm' or None; got {method!r}")
    n = len(z)
    if n < 2:
        zero = np.zeros(n, complex)
        return zero, zero.copy(), np.zeros(n), np.zeros(n)
    if method == "direct" or (method is None and n <= DENSE):
        return _direct(z, c, i_idx, j_idx)
    return _fmm(z, c, i_idx, j_idx, rc)


def _listed(z, c, i_idx, j_idx, powers):
    """sum over the listed pairs of c_j (z_i - z_j)^-p, at both ends, for each p."""
    n = len(z)
    inv = 1 / (z[i_idx] - z[j_idx])
    out = []
    for p in powers:
        k = inv**p
        # (z_j - z_i)^-p = (-1)^p (z_i - z_j)^-p
        v = c[j_idx] * k
        w = c[i_idx] * k * (-1) ** p
        out.append(scatter.at_ends(i_idx, j_idx, v, w, n))
    return out


def _direct(z, c, i_idx, j_idx):
    n = len(z)
    p4, p5 = np.empty(n, complex), np.empty(n, complex)
    mag4, mag5 = np.empty(n), np.empty(n)
    for s in range(0, n, _BLOCK):
        d = z[s : s + _BLOCK, None] - z[None, :]
        rows = np.arange(s, min(s + _BLOCK, n))
        d[rows - s, rows] = np.inf  # no self term
        inv = 1 / d
        inv4 = (inv * inv) ** 2
        p4[rows] = inv4 @ c
        p5[rows] = (inv4 * inv) @ c
        mag4[rows] = np.abs(inv4) @ np.abs(c)
        mag5[rows] = np.abs(inv4 * inv) @ np.abs(c)
    l4, l5 = _listed(z, c, i_idx, j_idx, (4, 5))
    # rounding of N terms and of the listed ones taken off: a few eps of the magnitudes each
    eps = 8 * n * np.finfo(float).eps
    return p4 - l4, p5 - l5, eps * mag4, eps * mag5


def _fmm(z, c, i_idx, j_idx, rc):
    import pyfmmlib
    from scipy.spatial import cKDTree

    n, m = len(z), POINTS
    xy = np.column_stack([z.real, z.imag])
    dist, _ = cKDTree(xy).query(xy, k=2)
    rho = np.minimum(dist[:, 1], rc) / 2
    w = np.exp(2j * np.pi * np.arange(m) / m)
    u = rho[:, None] * w[None, :]  # zeta - z_i
    zeta = (z[:, None] + u).ravel()
    targets = np.ascontiguousarray(np.vstack([zeta.real, zeta.imag]))
    out = pyfmmlib.lfmm2dparttarg(
        *(4, np.ascontiguousarray(xy.T), 1, c, 0, np.zeros(n, complex), np.zeros((2, n))),
        *(0, 0, 0, len(zeta), targets, 0, np.zeros(len(zeta), complex)),
        *(1, np.zeros((2, len(zeta)), complex), 0, np.zeros((3, len(zeta)), complex)),
    )
    if out[0] != 0:
        raise RuntimeError(f"the fast multipole sum failed (pyfmmlib ier={out[0]})")
    fld = out[5]
    # sum_j c_j / (zeta - z_j) = fld_x - i fld_y (as in capsym.meniscus.operator)
    total = (fld[0] - 1j * fld[1]).reshape(n, m)
    S = total - c[:, None] / u
    for a, b in ((i_idx, j_idx), (j_idx, i_idx)):  # the listed neighbours' own terms
        np.subtract.at(S, a, c[b, None] / (z[a, None] + u[a] - z[b, None]))
    b3 = np.mean(S / u**3, axis=1)
    b4 = np.mean(S / u**4, axis=1)
    # the FMM's error, relative to the largest sum on the circle, amplified by rho^-n
    scale = np.max(np.abs(total), axis=1) * _FMM_PRECISION * 4
    # aliasing: 2^(1 - M) of sum_j |c_j| r^-(n+1) over the centres beyond rc
    far = np.abs(c).sum()
    alias4 = 2.0 ** (1 - m) * far / rc**4
    alias5 = 2.0 ** (1 - m) * far / rc**5
    return -b3, b4, scale / rho**3 + alias4, scale / rho**4 + alias5


def remainder(rc: float, a: float):
    """(P~, kappa): bounds at r = rc >= 4a on abs(P(r) + 12 pi (a/r)^4), the pair part beyond its
    leading term, and on r abs(P~') / P~, which falls with r (P~ = sum_{k >= 6} abs(p_k) (a/r)^(2k)
    is one-signed), so that abs(P~(r)) <= P~ (rc/r)^12 and abs(P~'(r)) <= kappa P~ rc^12 / r^13
    beyond rc.

    The derived coefficients to (a/r)^26, then, as ``bipolar.far_field`` bounds its own
    truncation, twice the geometric tail with ratio 4 x (x = (a/r)^2)."""
    from capsym import bipolar

    if not (math.isfinite(rc) and rc >= 4 * a > 0):
        raise ValueError(f"rc: expected rc >= 4 a > 0; got rc = {rc!r}, a = {a!r}")
    _, pair_part = bipolar._far_coefficients()
    p = [abs(v) for v in pair_part]
    if any(p[k] for k in range(3, 6)) or not math.isclose(p[2], 12 * math.pi, rel_tol=1e-13):
        raise RuntimeError(
            "the pair series' first terms are not -12 pi x^2 alone: regenerate capsym/_generated"
        )
    x = (a / rc) ** 2
    K = len(p)
    value = sum(p[k] * x**k for k in range(6, K))
    slope = sum(2 * k * p[k] * x**k for k in range(6, K))
    y = 4 * x
    tK = p[-1] * x ** (K - 1) * y  # the first term beyond the derived ones
    value += 2 * tK / (1 - y)
    slope += 2 * tK * (2 * K / (1 - y) + 2 * y / (1 - y) ** 2)
    return value, slope / value


def pair_energy(c, phi4):
    """-6 pi Re sum_i c_i Phi_4(z_i): the leading term over the pairs the sums hold."""
    return float(-6 * math.pi * np.sum((c * phi4).real))
