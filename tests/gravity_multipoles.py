"""An independent reference for two pinned disks with gravity: K_n multipoles and Graf's addition theorem.

Disk 1 (radius a1) at the origin, disk 2 (radius a2) at (d, 0); lambda = 1/lc.  The height
outside both is

    u = sum_n A_n K_n(lambda r1) / K_n(lambda a1) e^{i n theta1} + sum_n B_n K_n(lambda r2) / K_n(lambda a2) e^{i n theta2},

and Graf's addition theorem, K_n(lambda |x - c|) e^{i n arg(x - c)} = sum_m (-1)^m K_{n-m}(lambda |c|)
e^{i (n-m) arg(-c)} I_m(lambda |x|) e^{i m arg x} for |x| < |c|, re-expands each disk's
multipoles about the other's centre.  The pinned data f1_m, f2_m (Fourier coefficients in
each disk's polar angle) give A + G1 B = f1, B + G2 A = f2 with

    G1[m, n] = (-1)^n I_m(lambda a1) K_{n-m}(lambda d) / K_n(lambda a2),
    G2[m, n] = (-1)^m I_m(lambda a2) K_{n-m}(lambda d) / K_n(lambda a1),

solved for the departures from the isolated disks (A - f1, B - f2) so that the interaction
energy, -(1/2) sum_k 2 pi a_k Re sum_m conj(f_m) (the rest's radial derivative)_m, is formed
from small quantities only.  Every Bessel function is carried as its logarithm (forward
recurrence for K, the continued fraction for I), so no order overflows.  Shares no code with
``capsym.meniscus``.
"""

from __future__ import annotations

import numpy as np
from scipy import special


def _log_k(top: int, x: float) -> np.ndarray:
    """ln K_n(x) for n = 0..top (K_{n+1} = K_{n-1} + (2n/x) K_n, stable upwards)."""
    out = np.empty(top + 1)
    out[0] = np.log(special.k0e(x)) - x
    if top == 0:
        return out
    ratio = special.k1e(x) / special.k0e(x)  # K1 / K0
    out[1] = out[0] + np.log(ratio)
    for n in range(1, top):
        ratio = 1 / ratio + 2 * n / x  # K_{n+1} / K_n
        out[n + 1] = out[n] + np.log(ratio)
    return out


def _i_ratios(top: int, x: float) -> np.ndarray:
    """r_n = I_{n+1}(x) / I_n(x) for n = 0..top, by the backward continued fraction."""
    start = top + 64 + int(2 * x)
    r = 0.0
    out = np.empty(top + 1)
    for n in range(start, -1, -1):
        r = 1.0 / (2 * (n + 1) / x + r)
        if n <= top:
            out[n] = r
    return out


def _log_i(top: int, x: float) -> np.ndarray:
    r = _i_ratios(top, x)
    return np.concatenate(
        [[np.log(special.i0e(x)) + x], np.log(special.i0e(x)) + x + np.cumsum(np.log(r[:-1]))]
    )


def _log_derivatives(top: int, x: float):
    """K_n'(x) / K_n(x) and I_n'(x) / I_n(x) for n = 0..top."""
    lk = _log_k(top + 1, x)
    n = np.arange(top + 1)
    kr = np.exp(lk[1:] - lk[:-1])  # K_{n+1} / K_n
    dk = n / x - kr  # K_n' = (n / x) K_n - K_{n+1}
    ir = _i_ratios(top, x)
    di = np.where(n == 0, ir, n / x + ir)  # I_n' = I_{n+1} + (n / x) I_n
    return dk, di


def interaction(f1, f2, a1, a2, d, lc, modes, radial=False):
    """Interaction energy (gamma = 1) of two pinned disks with gravity, with ``modes`` per disk.

    ``f1``, ``f2``: dicts {m: complex coefficient} of the real data sum_m f_m e^{i m theta}
    (give m >= 0 only; the negative ones are the conjugates).
    """
    lam = 1.0 / lc
    M = modes
    orders = np.arange(-M, M + 1)
    top = 2 * M
    lk_d = _log_k(top, lam * d)
    lk_1, lk_2 = _log_k(M, lam * a1), _log_k(M, lam * a2)
    li_1, li_2 = _log_i(M, lam * a1), _log_i(M, lam * a2)
    m, n = np.meshgrid(orders, orders, indexing="ij")
    sign_n, sign_m = (-1.0) ** np.abs(n), (-1.0) ** np.abs(m)
    g1 = sign_n * np.exp(li_1[np.abs(m)] + lk_d[np.abs(n - m)] - lk_2[np.abs(n)])
    g2 = sign_m * np.exp(li_2[np.abs(m)] + lk_d[np.abs(n - m)] - lk_1[np.abs(n)])

    def vector(f):
        v = np.zeros(orders.size, complex)
        for k, c in f.items():
            v[k + M] += c
            if k:
                v[-k + M] += np.conj(c)
        return v

    v1, v2 = vector(f1), vector(f2)
    size = orders.size
    a = np.block([[np.eye(size), g1], [g2, np.eye(size)]])
    rhs = np.concatenate([-g1 @ v2, -g2 @ v1])
    x = np.linalg.solve(a, rhs)
    da, db = x[:size], x[size:]
    dk1, di1 = _log_derivatives(M, lam * a1)
    dk2, di2 = _log_derivatives(M, lam * a2)
    b1 = lam * (da * dk1[np.abs(orders)] + (g1 @ (v2 + db)) * di1[np.abs(orders)])
    b2 = lam * (db * dk2[np.abs(orders)] + (g2 @ (v1 + da)) * di2[np.abs(orders)])
    if radial:  # the total radial derivative's coefficients on disk 1 (orders -M..M)
        return orders, b1 + lam * v1 * dk1[np.abs(orders)]
    e = -0.5 * 2 * np.pi * (a1 * np.real(np.vdot(v1, b1)) + a2 * np.real(np.vdot(v2, b2)))
    return float(e)


def disk_near_post(data, a, Rm, d, lc, host, modes=64, samples=None):
    """Interaction energy of a pinned disk (radius a, at the origin) beside a post (radius Rm at (d, 0)).

    ``data(phi)`` is the disk's contact-line height, ``host(z) -> (value, gradient)`` the
    decaying host (zero disturbance on the post).  The disturbance eta = h - host is the
    two-disk multipole solution with data - host on the disk and 0 on the post; then
    (gamma = 1) E = -(1/2) oint eta d_n eta - oint eta d_n H - (1/2) oint H d_n H - E_alone,
    all on the disk's contact line (the boundary identity of the energy with the host,
    as ``capsym.meniscus.solver`` states it), E_alone the disk's own K_n energy.
    """
    samples = samples or max(512, 4 * modes)
    phi = 2 * np.pi * np.arange(samples) / samples
    z = a * np.exp(1j * phi)
    f = data(phi)
    hv, hg = host(z)
    dn_h = np.real(np.conj(np.exp(1j * phi)) * hg)
    eta = f - hv
    ce = np.fft.fft(eta) / samples
    cf = np.fft.fft(f) / samples
    f1 = {m: ce[m] for m in range(modes + 1)}
    orders, d1 = interaction(f1, {}, a, Rm, d, lc, modes, radial=True)
    dn_eta = np.real(sum(c * np.exp(1j * m * phi) for m, c in zip(orders, d1, strict=True)))
    ds = a * 2 * np.pi / samples
    total = np.sum(-0.5 * eta * dn_eta - eta * dn_h - 0.5 * hv * dn_h) * ds
    dk, _ = _log_derivatives(modes, a / lc)
    alone = 0.0
    for m in range(-modes, modes + 1):
        alone += -0.5 * 2 * np.pi * a * abs(cf[m]) ** 2 * dk[abs(m)] / lc
    return float(total - alone)


def converged(f1, f2, a1, a2, d, lc, tol=1e-14):
    """(energy, error): modes raised by 3/2 until two successive energies agree to tol."""
    modes, previous = 16, None
    while True:
        e = interaction(f1, f2, a1, a2, d, lc, modes)
        if previous is not None and abs(e - previous) <= tol * abs(e):
            return e, abs(e - previous)
        if modes > 2000:
            raise RuntimeError(f"the multipole series did not converge by {modes} modes")
        previous, modes = e, int(1.5 * modes)
