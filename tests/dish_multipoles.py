"""Pinned circular contact lines in a dish by a multipole expansion: a spectral reference.

h is the real part of an analytic function plus logarithms: about each circle k (centre
c_k, radius a_k) a constant-flux term A_k0 ln|z - c_k| and decaying multipoles
Re A_km (a_k / (z - c_k))^m, m = 1..M; about the dish's centre growing terms
Re B_m (z / R)^m, m = 0..M.  Every term is harmonic in the liquid; the coefficients
satisfy h = data on each contact line and h = 0 on the wall in the least-squares sense at
twice as many equispaced points as unknowns.  For separated circles the error falls
geometrically with M; the residual on a finer set of points is returned as the error.

Energy, forces and torques follow the conventions of ``fem_reference`` (gamma = 1):
E = (1/2) int |grad h|^2 = -(1/2) sum_k oint_k h d_r h ds (h = 0 on the wall), and the
stress integrals F = oint_k T nu ds, torque = oint_k (x - c_k) x (T nu) ds with nu = -r_hat
the normal out of the liquid, evaluated by the trapezoidal rule (spectral for periodic
integrands).  Nothing here is shared with ``capsym.meniscus`` or the FE reference.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["DishSolution", "solve"]


@dataclass(frozen=True)
class DishSolution:
    """Energy, forces (N, 2), torques (N,) and the max boundary residual (``error``)."""

    energy: float
    forces: np.ndarray
    torques: np.ndarray
    error: float


def _columns(z, centres, radii, R, M):
    """Values and complex derivatives (h_x - i h_y) of every basis function at z."""
    vals, ders = [], []
    for c, a in zip(centres, radii, strict=True):
        w = z - c
        vals.append(np.log(np.abs(w)))
        ders.append(1.0 / w)
        for m in range(1, M + 1):
            f = (a / w) ** m
            df = -m * f / w
            vals += [f.real, (1j * f).real]
            ders += [df, 1j * df]
    vals.append(np.ones_like(z.real))
    ders.append(np.zeros_like(z))
    for m in range(1, M + 1):
        f = (z / R) ** m
        df = m * f / z
        vals += [f.real, (1j * f).real]
        ders += [df, 1j * df]
    return np.column_stack(vals), np.column_stack(ders)


def solve(
    centres: Sequence[complex],
    radii: Sequence[float],
    data: Sequence[Callable[[np.ndarray], np.ndarray]],
    R: float = 6.0,
    M: int = 60,
) -> DishSolution:
    """Solve for circles (centres as complex numbers) with data g_k(phi) in a dish of radius R.

    ``data[k]`` is a vectorised function of phi, the polar angle about circle k's centre.
    """
    n_unknown = len(centres) * (2 * M + 1) + 2 * M + 1
    npts = max(64, n_unknown)  # per boundary, so the system is over-determined

    def boundary(n):
        t = 2 * np.pi * np.arange(n) / n
        zs = [c + a * np.exp(1j * t) for c, a in zip(centres, radii, strict=True)]
        zs.append(R * np.exp(1j * t))
        rhs = [g(t) for g in data] + [np.zeros(n)]
        return t, zs, rhs

    _, zs, rhs = boundary(npts)
    A = np.vstack([_columns(z, centres, radii, R, M)[0] for z in zs])
    b = np.concatenate(rhs)
    scale = np.linalg.norm(A, axis=0)
    coef, *_ = np.linalg.lstsq(A / scale, b, rcond=None)
    coef /= scale

    # residual and integrals on a finer, interleaved set of points
    t, zs, rhs = boundary(3 * npts + 1)
    error = 0.0
    energy = 0.0
    forces, torques = [], []
    for k, (z, g) in enumerate(zip(zs, rhs, strict=True)):
        V, D = _columns(z, centres, radii, R, M)
        h = V @ coef
        fp = D @ coef  # h_x - i h_y
        error = max(error, float(np.max(np.abs(h - g))))
        if k == len(centres):
            continue
        c, a = centres[k], radii[k]
        hx, hy = fp.real, -fp.imag
        nx, ny = -np.cos(t), -np.sin(t)  # out of the liquid, into the particle
        ds = a * 2 * np.pi / len(t)
        hn = hx * nx + hy * ny
        energy += 0.5 * float(np.sum(h * hn)) * ds
        sq = hx * hx + hy * hy
        tx = hn * hx - 0.5 * sq * nx
        ty = hn * hy - 0.5 * sq * ny
        forces.append((float(np.sum(tx)) * ds, float(np.sum(ty)) * ds))
        rx, ry = (z - c).real, (z - c).imag
        torques.append(float(np.sum(rx * ty - ry * tx)) * ds)
    return DishSolution(energy, np.array(forces), np.array(torques), error)
