"""The discrete double layer, in the complex-variable form, and the interior Dirichlet-to-Neumann map.

A real density sigma on a curve gives the Cauchy integral F(z) = (1/2 pi i) int sigma
dzeta / (zeta - z), whose real part is the double-layer potential.  With nodes uniform in a
periodic parameter (``capsym.meniscus.nodes``), the trapezoidal rule is spectrally accurate
once the singularity is subtracted: since int dzeta / (zeta - z) is 0 outside the curve and
2 pi i inside, the limits on the curve itself are

    Re F_out(zeta_i) = sum_{j != i} (sigma_j - sigma_i) K_ij,
    Re F_in(zeta_i)  = sum_{j != i} (sigma_j - sigma_i) K_ij + sigma_i,
    K_ij = Im[zeta'_j / (zeta_j - zeta_i)] dt / (2 pi),

the integrands being smooth with value 0 at j = i.  On another curve the plain rule
applies.  The same subtraction gives the derivative F'(z), the Cauchy integral of
sigma'(zeta) = (d sigma / dt) / zeta'(t), hence the normal derivative of a harmonic function
from its boundary values (``interior_dtn``).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from capsym.meniscus.nodes import CurveNodes

__all__ = ["cauchy_matrix", "double_layer_matrix", "interior_dtn", "self_block"]


def double_layer_matrix(targets: np.ndarray, z: np.ndarray, zt_dt: np.ndarray) -> np.ndarray:
    """K_ij = Im[zeta'_j dt / (zeta_j - z_i)] / (2 pi): the plain trapezoidal double layer.

    ``z`` and ``zt_dt`` are the source nodes and their weights zeta'(t) dt (any number of
    curves); an entry whose target is its own source node is zero.
    """
    diff = z[None, :] - targets[:, None]
    same = diff == 0
    k = np.imag(zt_dt[None, :] / (2 * np.pi * np.where(same, 1.0, diff)))
    k[same] = 0.0
    return k


def self_block(nodes: CurveNodes) -> np.ndarray:
    """The exterior limit of Re F on the curve itself: K with the singularity subtracted.

    On a circle with uniform nodes Im[zeta'_j / (zeta_j - zeta_i)] = 1/2 for every j != i,
    so K is 1 / (2 n) off the diagonal and -(n - 1) / (2 n) on it, whatever the radius
    (the block is shared between calls: read-only).
    """
    if nodes.circle_radius is not None:
        return _circle_block(nodes.n)
    k = double_layer_matrix(nodes.z, nodes.z, nodes.zt * nodes.dt)
    k[np.diag_indices_from(k)] = -k.sum(axis=1)
    return k


@lru_cache(maxsize=32)
def _circle_block(n: int) -> np.ndarray:
    k = np.full((n, n), 0.5 / n)
    np.fill_diagonal(k, -(n - 1) * 0.5 / n)
    k.flags.writeable = False
    return k


def cauchy_matrix(nodes: CurveNodes) -> np.ndarray:
    """C_ij = zeta'_j dt / (2 pi i (zeta_j - zeta_i)), zero on the diagonal."""
    diff = nodes.z[None, :] - nodes.z[:, None]
    np.fill_diagonal(diff, 1.0)
    c = (nodes.zt * nodes.dt / (2j * np.pi))[None, :] / diff
    np.fill_diagonal(c, 0.0)
    return c


def interior_dtn(
    nodes: CurveNodes, block: np.ndarray, values: np.ndarray, circle_radius: float | None = None
):
    """d u / dn on the curve for each column of ``values`` (n, k): u harmonic inside, u = values there.

    n is the normal out of the enclosed region.  For a circle with uniform nodes this is the
    Fourier multiplier |m| / a; otherwise u is the interior double layer with density mu,
    (I + block) mu = values, and d u / dn = Re[n F'] with F' the subtracted Cauchy integral
    of mu' = (d mu / dt) / zeta' (its diagonal term is (d/dt) mu', the integrand's limit).
    """
    n = nodes.n
    if circle_radius is not None:
        k = np.abs(np.fft.fftfreq(n, 1 / n))
        if n % 2 == 0:
            k[n // 2] = 0.5 * n  # the Nyquist mode cos(n t / 2): |m| / a for it too
        return np.real(np.fft.ifft(k[:, None] / circle_radius * np.fft.fft(values, axis=0), axis=0))
    mu = np.linalg.solve(np.eye(n) + block, values)
    m = nodes.derivative(mu.T).T / nodes.zt[:, None]  # mu' = (d mu / dt) / zeta'
    c = cauchy_matrix(nodes)
    grad = c @ m - c.sum(axis=1)[:, None] * m + m + (nodes.dt / (2j * np.pi)) * nodes.derivative(m.T).T
    return np.real(nodes.normal[:, None] * grad)
