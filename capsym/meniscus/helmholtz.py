"""The modified-Helmholtz layer potentials on a curve, by Kress's log-splitting quadrature.

With gravity the height obeys (laplacian - 1/lc^2) h = 0, whose fundamental solution is
G(r) = K0(r / lc) / (2 pi).  On a curve z(t), t uniform in [0, 2 pi) (``capsym.meniscus.nodes``):

- the single layer S phi (z_t) = int G(|z_t - z_s|) phi(s) |z'(s)| ds,
- the double layer D tau (z_t) = -int dG/dn_s tau(s) |z'(s)| ds, with kernel
  (1 / (2 pi lc)) K1(r / lc) n_s . (z_s - z_t) / r (the Laplace double layer of
  ``capsym.meniscus.kernels`` as lc -> infinity: 1 inside, 0 outside for tau = 1, then),
- its normal derivative T tau = dD tau / dn_t, continuous across the curve, by Maue's
  identity for (laplacian - lambda^2): T = -(d/ds S d/ds - lambda^2 n_t . S n_s), lambda = 1/lc.

The kernels have a logarithmic singularity, K0(x) = -I0(x) ln(x/2) + (analytic) and
K1(x) = 1/x + I1(x) ln(x/2) + (analytic), so each is split as M1(t, s) ln(4 sin^2((t - s)/2))
+ M2(t, s) with M1, M2 analytic, and the log part is integrated with the product weights of
the trigonometric interpolant (Kress 1991; Colton & Kress, *Inverse Acoustic and Electromagnetic
Scattering Theory*, section 3.5): R_j(t) = -(4 pi / n) sum_{m=1}^{n/2-1} cos(m (t - t_j)) / m
- (4 pi / n^2) cos((n/2)(t - t_j)).  The rule converges spectrally in n.  Rounding: M1 holds
I0(r / lc), which the split cancels against K0(r / lc) far along the curve: the plain
split would lose about log10(I0(diameter / lc)) digits (7 at diameter / lc = 20, all at
80), so the log part is confined by a C-infinity window chi(r / lc), 1 for r < 2 lc and 0
beyond 12 lc (chi(r) is a smooth function of r^2, so the split stays exact and M2 smooth;
the convergence is then super-algebraic rather than geometric in the window's transition,
which needs node spacings below ~lc, as the decaying solution itself does).  The loss is
then at most log10(I0(12)) ~ 4 digits; ``rounding_floor`` states it.

Between different curves the kernels are smooth and the plain trapezoidal rule applies.
"""

from __future__ import annotations

import numpy as np
from scipy import special

from capsym.meniscus.nodes import CurveNodes

__all__ = [
    "double_layer_matrix",
    "dtn",
    "kress_weights",
    "rounding_floor",
    "self_blocks",
]

_EULER = 0.5772156649015329


def kress_weights(n: int) -> np.ndarray:
    """R_{|i - j|}: the product weights of ln(4 sin^2((t_i - t_j)/2)), a circulant (n, n).

    Examples
    --------
    The rule integrates ln(4 sin^2((t - s)/2)) cos(s) exactly: -2 pi cos(t).

    >>> import numpy as np
    >>> t = 2 * np.pi * np.arange(16) / 16
    >>> bool(np.allclose(kress_weights(16) @ np.cos(t), -2 * np.pi * np.cos(t), atol=1e-13))
    True
    """
    if n % 2:
        raise ValueError(f"Kress weights need an even node count; got {n}")
    half = n // 2
    m = np.arange(1, half)
    k = np.arange(n)
    x = 2 * np.pi * k / n
    r = -(4 * np.pi / n) * (np.cos(np.outer(x, m)) / m).sum(axis=1) - (4 * np.pi / n**2) * np.cos(half * x)
    return r[(k[:, None] - k[None, :]) % n]


#: the log split is confined to r / lc < WINDOW[1] (exactly there below WINDOW[0])
WINDOW = (2.0, 12.0)


def window(x):
    """chi(x): 1 for x <= 2, 0 for x >= 12, a C-infinity blend between (x = r / lc)."""
    lo, hi = WINDOW
    u = np.clip((np.asarray(x, dtype=float) - lo) / (hi - lo), 0.0, 1.0)
    with np.errstate(divide="ignore", over="ignore"):
        a = np.where(u > 0, np.exp(-1.0 / np.where(u > 0, u, 1.0)), 0.0)
        b = np.where(u < 1, np.exp(-1.0 / np.where(u < 1, 1 - u, 1.0)), 0.0)
    return b / (a + b)


def rounding_floor(diameter: float, lc: float) -> float:
    """Relative rounding of the self blocks: machine epsilon times I0 at the split's reach."""
    return float(np.finfo(float).eps * special.i0(min(diameter / lc, WINDOW[1])))


def _second_derivative(nodes: CurveNodes) -> np.ndarray:
    return nodes.derivative(nodes.zt)


def self_blocks(nodes: CurveNodes, lc: float):
    """(S, D, T) on one curve: single layer, double layer (principal value) and its normal derivative.

    Matrices (n, n) acting on nodal values; D is the principal value (add -1/2 for the
    exterior limit, +1/2 for the interior one).  n is the curve's normal ``nodes.normal``.
    On a circle with uniform nodes the kernels depend on t_j - t_i only: S and D are
    circulants, computed from their first rows.
    """
    n = nodes.n
    lam = 1.0 / lc
    z, zt = nodes.z, nodes.zt
    speed = nodes.speed
    circulant = nodes.circle_radius is not None
    rows = np.arange(1 if circulant else n)  # the target nodes computed
    diff = z[None, :] - z[rows, None]  # z_s - z_t, rows t (targets), columns s (sources)
    r = np.abs(diff)
    off = np.arange(n)[None, :] != rows[:, None]
    r_safe = np.where(off, r, 1.0)
    x = lam * r_safe
    tt = 2 * np.pi * np.arange(n) / n
    log_sin = np.log(np.where(off, 4 * np.sin((tt[rows, None] - tt[None, :]) / 2) ** 2, 1.0))
    R = kress_weights(n)[rows]
    w = 2 * np.pi / n
    chi = window(x)
    xc = np.minimum(x, WINDOW[1])
    # single layer: M = K0(lam r) |z'_s| / (2 pi), M1 = -chi I0(lam r) |z'_s| / (4 pi)
    m1 = -chi * special.i0(xc) * speed[None, :] / (4 * np.pi)
    m = special.k0(x) * speed[None, :] / (2 * np.pi)
    m2 = np.where(off, m - m1 * log_sin, 0.0)
    m1[~off] = -speed[rows] / (4 * np.pi)
    m2[~off] = speed[rows] / (2 * np.pi) * (-_EULER - np.log(lam * speed[rows] / 2))
    S = R * m1 + w * m2
    # double layer: L = K1(lam r) lam n_s.(z_s - z_t) / r |z'_s| / (2 pi), L1 its log coefficient / 2
    normal = nodes.normal
    ndot = np.real(np.conj(normal)[None, :] * diff) / r_safe  # n_s . (z_s - z_t) / r
    l1 = chi * lam * special.i1(xc) * ndot * speed[None, :] / (4 * np.pi)
    lk = lam * special.k1(x) * ndot * speed[None, :] / (2 * np.pi)
    l2 = np.where(off, lk - l1 * log_sin, 0.0)
    curvature = np.imag(np.conj(zt) * _second_derivative(nodes)) / speed**2
    l1[~off] = 0.0
    l2[~off] = curvature[rows] / (4 * np.pi)
    D = R * l1 + w * l2
    if circulant:
        shift = (np.arange(n)[None, :] - np.arange(n)[:, None]) % n
        S, D = S[0][shift], D[0][shift]
    # Maue: T = -(d/ds S d/ds - lam^2 (n_t . n_s) S)
    dt = _derivative_matrix(n)
    ds = dt / speed[:, None]
    nn = np.real(np.conj(normal)[:, None] * normal[None, :])
    T = -(ds @ S @ ds - lam**2 * nn * S)
    return S, D, T


def _derivative_matrix(n: int) -> np.ndarray:
    """The spectral d/dt on n periodic samples (the Nyquist mode dropped, as ``CurveNodes.derivative``)."""
    k = np.fft.fftfreq(n, 1 / n)
    if n % 2 == 0:
        k[n // 2] = 0.0
    eye = np.eye(n)
    return np.real(np.fft.ifft(1j * k[:, None] * np.fft.fft(eye, axis=0), axis=0))


def double_layer_matrix(targets: np.ndarray, nodes: CurveNodes, lc: float) -> np.ndarray:
    """The plain trapezoidal double layer of one curve at targets off it (n_targets, n)."""
    diff = nodes.z[None, :] - targets[:, None]
    r = np.abs(diff)
    if np.any(r == 0):
        raise ValueError("a target lies on the curve: use the self block")
    ndot = np.real(np.conj(nodes.normal)[None, :] * diff) / r
    x = r / lc
    return special.k1e(x) * np.exp(-x) / lc * ndot * (nodes.ds / (2 * np.pi))[None, :]


def dtn(nodes: CurveNodes, D: np.ndarray, T: np.ndarray, lc: float, circle_radius: float | None = None):
    """The interior Dirichlet-to-Neumann map of (laplacian - 1/lc^2) on the curve, an (n, n) matrix.

    u solves the equation inside the curve with u = v on it; d u / dn (n out of the enclosed
    region) is Lambda v.  For a circle of radius a with uniform nodes, Lambda is the Fourier
    multiplier I_m'(a / lc) / (lc I_m(a / lc)) (exact); otherwise u is the interior double
    layer, (D + 1/2) mu = v, and d u / dn = T mu.
    """
    n = nodes.n
    if circle_radius is not None:
        k = np.abs(np.fft.fftfreq(n, 1 / n))
        if n % 2 == 0:
            k[n // 2] = n // 2
        mult = bessel_i_log_derivative(k.astype(int), circle_radius / lc) / lc
        eye = np.eye(n)
        return np.real(np.fft.ifft(mult[:, None] * np.fft.fft(eye, axis=0), axis=0))
    return T @ np.linalg.inv(D + 0.5 * np.eye(n))


def bessel_i_log_derivative(orders, x: float) -> np.ndarray:
    """I_m'(x) / I_m(x) for integer orders m >= 0, by the continued fraction of I_{m+1} / I_m.

    I_m' / I_m = m / x + I_{m+1} / I_m, and r_m = I_{m+1} / I_m = 1 / (2 (m+1) / x + r_{m+1})
    is stable downwards from a start far above the largest order (no underflow of I_m).
    """
    orders = np.asarray(orders)
    top = int(orders.max()) + 64 + int(2 * x)
    r = np.zeros(top + 2)
    for m in range(top, -1, -1):
        r[m] = 1.0 / (2 * (m + 1) / x + r[m + 1])
    return np.where(orders == 0, r[0], orders / x + r[np.minimum(orders, top)])
