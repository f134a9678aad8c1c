"""Bounds on the compiled forces' and torques' errors, from the terms the energy bound covers.

A pair term is E = (|Q1|^2 + |Q2|^2) R(r) + Re(Q1 Q2 e^{4 i theta}) P(r) with Q the
effective quadrupoles.  R and |P| are series in (a/r)^2 whose terms are all of one sign, so
each is a positive, decreasing, convex function of r.  For such f, the secant bounds the
slope: |f'(r)| <= (f(r - h) - f(r)) / h, with f(r - h) taken from above and f(r) from
below (their bounds with their errors).  The angular derivative is exact in form:
|dE/dtheta| <= 4 |Q1 Q2| |P|, and the torque on 1 (dQ1/dalpha1 = -2 i Q1):
|dE/dalpha1| <= 4 |Q1| |Qe1| R + 2 |Q1| |Qe2| |P|.  Where the host's quadrupole varies
(the post), dE/dx also carries 2 |W| |dQhost/dx|, |W| <= |Qe1| R + |Qe2| |P| / 2.

Bounded here: the neglected pairs, the unlisted tail (|r f'(r) / f(r)| falls with r for a
one-signed series, so its value at the neighbour radius serves for every pair beyond), and
the kept pairs' series or exact-solution errors (the energy's error in P for the angular
and torque parts; for the radial part, the series slope's truncation bounded as the series'
own (``capsym.scene.compile._far_slopes``), and ``capsym.pair.force``'s a-posteriori estimate
for the exact solution).

For a particle outside the pair law (not a free circle with quadrupole data) the largest
contact-line height stands for abs(Q), as in the energy's neglect bound, and its footprint's
own turning is not covered: its torque bound from neglected pairs is an estimate.

Estimated, not bounded: the three-body rest, the post's and the host's rests and the host
modes (their energy bound times p / s with p = 12 and s the particle's nearest-neighbour
centre distance, or its distance to the post, and times 6 for the torque), and the
cluster solves (the meniscus solver's ``force_error``, an a-posteriori estimate).
"""

from __future__ import annotations

import numpy as np

from capsym import bipolar
from capsym import pair as pairs

__all__ = ["estimate", "kept_pairs", "neglected", "tail"]

#: the secant's step, as a fraction of r
_STEP = 0.1
#: the power and the angular factor of the estimated parts (see the module docstring)
_P_EST, _T_EST = 12.0, 6.0


def _RP_bounds(r, a):
    """Upper and lower bounds of R and |P| at r (far-field series with its error, or the exact pair)."""
    one, zero = np.ones_like(r), np.zeros_like(r)
    far = r >= 4 * a  # where the series' error is stated (a / r <= 1/4)
    R, eR = np.empty_like(r), np.empty_like(r)
    S, eS = np.empty_like(r), np.empty_like(r)
    if far.any():
        R[far], eR[far] = bipolar.far_field(
            r[far], a[far], one[far], zero[far], zero[far], zero[far], bipolar.SERIES_ORDER
        )
        S[far], eS[far] = bipolar.far_field(
            r[far], a[far], one[far], one[far], zero[far], zero[far], bipolar.SERIES_ORDER
        )
    if (~far).any():
        R[~far], eR[~far] = pairs.energy(r[~far], a=a[~far], h1=one[~far], h2=zero[~far], error=True)
        S[~far], eS[~far] = pairs.energy(r[~far], a=a[~far], h1=one[~far], h2=one[~far], error=True)
    P, eP = np.abs(S - 2 * R), eS + 2 * eR
    return np.abs(R) + eR, np.maximum(np.abs(R) - eR, 0.0), P + eP, np.maximum(P - eP, 0.0)


def _slopes(r, a):
    """Upper bounds of R, |P| and of |R'|, |P'| at r (secant over [r - h, r])."""
    h = _STEP * r
    Ru, Rl, Pu, Pl = _RP_bounds(r, a)
    Ru_h, _, Pu_h, _ = _RP_bounds(r - h, a)
    return Ru, Pu, np.maximum(Ru_h - Rl, 0.0) / h, np.maximum(Pu_h - Pl, 0.0) / h


def _accumulate(n, i, j, r, qe, qa, dq, R, P, dR, dP):
    """Per-particle force and torque bounds from bounds of R, |P| and their r-derivatives."""
    fb, tb = np.zeros(n), np.zeros(n)
    q1, q2 = qe[i], qe[j]
    radial = (q1**2 + q2**2) * dR + q1 * q2 * dP
    angular = 4 * q1 * q2 * P / r
    geo = radial + angular
    for k, qs, qo in ((i, q1, q2), (j, q2, q1)):
        W = qs * R + qo * P / 2
        np.add.at(fb, k, geo + 2 * W * dq[k])
        np.add.at(tb, k, 4 * qa[k] * qs * R + 2 * qa[k] * qo * P)
    return fb, tb


def neglected(n, i, j, r, a, qe, qa, dq):
    """Bounds on each particle's force and torque from the neglected pairs (i, j) at r.

    Parameters
    ----------
    n : int
        Number of particles.
    i, j : ndarray of int
        The pairs' members.
    r, a : ndarray
        Centre distance and radius, in the scene's length unit; (1 - 0.1) r > 2 a (the
        secant's far end must not overlap; neglected pairs are at r >= 4 a).
    qe, qa, dq : ndarray (n,)
        |Q - Q_host|, |Q| and |d Q_host / d(x, y)| per particle (lengths in the same unit).

    Returns
    -------
    fb, tb : ndarray (n,)
        Bounds on the force (gamma times length) and the torque (gamma times length^2).

    Examples
    --------
    >>> from capsym import pair
    >>> fb, tb = neglected(2, np.array([0]), np.array([1]), np.array([5.0]), np.ones(1),
    ...                    np.full(2, 0.01), np.full(2, 0.01), np.zeros(2))
    >>> f, _ = pair.force(5.0, a=1.0, h1=0.01, h2=0.01)
    >>> bool(abs(f) <= fb[1] < 10 * abs(f))
    True
    """
    if np.any((1 - _STEP) * np.asarray(r) <= 2 * np.asarray(a)):
        raise ValueError(f"r: expected r > 2 a / {1 - _STEP:g} (the secant's far end overlaps)")
    if not len(r):
        return np.zeros(n), np.zeros(n)
    R, P, dR, dP = _slopes(r, a)
    return _accumulate(n, i, j, r, qe, qa, dq, R, P, dR, dP)


def tail(n, rc, amax, qe, qa, dq, packing, pair_rest=None):
    """Bounds on each particle's force and torque from every pair beyond rc (not listed).

    ``packing(p)`` bounds sum_j r_j^-p over the centres beyond rc.  With kappa = rc |f'(rc)| / f(rc)
    (an upper bound of r |f'| / f for r >= rc), |R'| <= kappa_R R(rc) rc^8 / r^9 and
    |P'| <= kappa_P |P(rc)| rc^4 / r^5.  ``pair_rest = (P~, kappa)``
    (``capsym.scene.far_sums.remainder``): the pair part's leading term is summed over these
    pairs, and only its remainder, <= P~ (rc/r)^12, is bounded.
    """
    e, am = np.array([rc]), np.array([amax])
    R, P, dR, dP = (float(v[0]) for v in _slopes(e, am))
    Rl, Pl = (float(v[0]) for v in _RP_bounds(e, am)[1::2])
    kR = rc * dR / Rl if Rl > 0 else np.inf
    kP = rc * dP / Pl if Pl > 0 else np.inf
    qm = float(qe.max())
    sR8, sR9 = R * rc**8 * packing(8), R * rc**8 * packing(9)
    if pair_rest is None:
        sP4, sP5 = P * rc**4 * packing(4), P * rc**4 * packing(5)
    else:
        P, kP = pair_rest
        sP4, sP5 = P * rc**12 * packing(12), P * rc**12 * packing(13)
    geo = 2 * qm**2 * kR * sR9 + qm**2 * (kP + 4) * sP5
    W = qm * sR8 + qm * sP4 / 2
    fb = geo + 2 * W * dq
    tb = 4 * qa * qm * sR8 + 2 * qa * qm * sP4
    return fb + 0 * qe, tb + 0 * qe


def kept_pairs(n, i, j, r, qe, qa, dq, eR, eP, eFR, eFS):
    """Bounds from the kept pairs' errors: eR, eP those of R and P, eFR, eFS of the radial
    forces of the self and the symmetric pair (so that P' errs by at most eFS + 2 eFR)."""
    if not len(r):
        return np.zeros(n), np.zeros(n)
    return _accumulate(n, i, j, r, qe, qa, dq, eR, eP, eFR, eFS + 2 * eFR)


def estimate(energy_bound, spacing):
    """Estimated force and torque errors of a part bounded in energy only (see the module docstring)."""
    s = np.maximum(np.asarray(spacing, float), 1e-300)
    return _P_EST * energy_bound / s, _T_EST * energy_bound * np.ones_like(s)
