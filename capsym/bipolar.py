"""The exact pair interaction of two pinned quadrupoles: a series in bipolar coordinates.

Two disks of contact-line radius ``a`` at centre distance ``r12`` are the circles
``v = -s`` and ``v = s`` of bipolar coordinates, ``cosh s = r12 / (2a)``.  With
``q = exp(-s)`` and ``t = exp(i u)``, the polar angle about each centre is a Moebius
function of ``t`` on its circle (result ``bipolar.contact_lines``), so the Fourier
coefficients of the contact-line data in ``u`` are closed forms (``bipolar.fourier``):

    e^{2 i phi_2} = sum_m B_m t^m,  B_m = q^{m-2} (1 - q^2) (m (1 - q^2) - (1 + q^2)),
    e^{i phi_2}   = sum_m C_m t^m,  C_m = (1 - q^2) q^{m-1}            (m >= 1),

and on particle 1 the same with ``t -> 1/t`` and a sign (-1)^n.  Each Fourier mode of
the height solves Laplace's equation in the strip ``-s < v < s`` in closed form, and its
Dirichlet energy is (``bipolar.mode_energy``)

    D_m = (pi m / 2) [(f_m^2 + g_m^2) coth(2 m s) - 2 f_m g_m csch(2 m s)]

for data ``f_m`` on particle 1 and ``g_m`` on particle 2.  The isolated particles' own
energies are the same sums with coth and csch replaced by 1 and 0, so the interaction is
computed from ``coth - 1 = 2 / expm1(4 m s)`` and ``csch`` directly: no difference of two
O(gamma h^2) numbers is ever formed, and the far field is as accurate as the near field.

Two formulations (see ``capsym.pair.solve``):

``free``
    Each particle is a free body: its contact line may shift (``c_j``) and tilt
    (``p_j, q_j``).  No net vertical force on either particle (no ``v`` term in the
    solution, i.e. no logarithm in either particle's field) and ``h -> 0`` at infinity fix
    the shifts; the tilts minimise the excess area, which counts the shrinkage of the
    tilted contact line's projection, ``pi a^2 (p^2 + q^2) / 2`` each.
``paper``
    The boundary-value problem as the review prints it: the contact lines carry the
    quadrupoles and the printed dipole terms (eqs. pinned_c1, pinned_c2), the solution
    ``A0 v + B0 + series`` is bounded (it tends to ``h(inf) = B0 + ...``, not to zero, and
    ``A0`` is a net vertical force on each particle), and the energy is the two contour
    integrals minus ``pi (h1^2 + h2^2)``.

Truncation: every sum's terms decay like ``m^3 q^{4m}``; ``modes(s, tol)`` picks the
number of modes from that rate, with ``tol`` scaled to the interaction's size
(``direct_tol``), and the returned error estimate is the bound on the neglected tail plus
the rounding of the terms kept.  Free particles far enough apart take the exact far-field
series instead (``far_field``), wherever its error estimate meets ``tol``: it is both more
accurate there (the direct sums lose digits to the cancellation of each particle's fixed
image with its tilt relief) and faster.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass
from functools import cache

import numpy as np

__all__ = ["PairSolution", "coefficients", "far_field", "interaction", "interaction_mp", "modes", "solve"]

_EPS = np.finfo(float).eps


@dataclass(frozen=True)
class PairSolution:
    """The exact pair problem solved at each input point (arrays broadcast from the inputs).

    Attributes
    ----------
    energy : ndarray
        Interaction energy Delta E = E(r12) - gamma pi (h1^2 + h2^2) (energy units).
    error : ndarray
        Estimated bound on abs(error of energy) (truncation plus rounding).
    modes : ndarray
        Number of Fourier modes summed (0 where the far-field series gave the energy).
    tilt1, tilt2 : ndarray, shape (..., 2)
        Each contact line's slope (p_j, q_j): the line carries a (p_j cos phi_j +
        q_j sin phi_j).  Free: the equilibrium tilt; paper: the printed dipole term / a.
    offset1, offset2 : ndarray
        Each contact line's mean height c_j relative to the interface at infinity
        (length).  Free: from no net force and h -> 0 at infinity; paper: zero.
    height_at_infinity : ndarray
        The height the solution tends to far away, relative to the contact lines' mean
        planes: zero for "free" by construction; B0 + sum ... for "paper".
    force_balance : ndarray
        The net vertical force on particle 2 divided by gamma, 2 pi A0 (length); zero for
        "free" by construction.
    """

    energy: np.ndarray
    error: np.ndarray
    modes: np.ndarray
    tilt1: np.ndarray
    tilt2: np.ndarray
    offset1: np.ndarray
    offset2: np.ndarray
    height_at_infinity: np.ndarray
    force_balance: np.ndarray


def strip_half_width(r12, a):
    """s = arccosh(r12 / 2a), accurate near contact (written for complex steps too)."""
    x = (r12 - 2 * a) / (2 * a)
    if isinstance(x, float):  # a single point: no NumPy call
        return math.log1p(x + math.sqrt(x * (x + 2)))
    return np.log1p(x + np.sqrt(x * (x + 2)))


def modes(s, tol: float):
    """Modes needed so the neglected tail of every sum is below ``tol`` of its first term.

    The slowest sums (the csch couplings) have terms ~ m^3 q^{4m} = m^3 e^{-4 m s}; the
    tail after M is below tol once 4 M s - 3 ln M >= ln(1/tol) + ln 8 (the 8 bounds the
    geometric tail factor).  Two fixed-point steps solve for M, which is then rounded up to
    one of a few levels (quarter octaves) so that a sweep of separations makes few groups.
    """
    if isinstance(s, float):
        target = math.log(8 / tol)
        m = max(target / (4 * s), 1.0)
        for _ in range(2):
            m = (target + 3 * math.log(m)) / (4 * s)
        return math.ceil(2.0 ** (math.ceil(math.log2(max(m, 4.0)) * 4) / 4))
    target = np.log(8 / tol)
    m = np.maximum(target / (4 * s), 1.0)
    for _ in range(2):
        m = (target + 3 * np.log(m)) / (4 * s)
    level = np.ceil(np.log2(np.maximum(m, 4.0)) * 4) / 4
    return np.ceil(2.0**level).astype(int)


def _multiply_sum(x, y):
    return (x * y).sum(axis=-1)  # not vecdot, which conjugates a complex step


def coefficients(s, m):
    """(B_m, C_m, q^m) on the contact line v = s, modes m (result ``bipolar.fourier``).

    Written so that every mode is accurate near contact (q -> 1) and far away (q -> 0):
    C_m = (1 - q^2) q^{m-1} with 1 - q^2 = -expm1(-2s), and
    B_m = C_m ((m - 1)/q - (m + 1) q), exact at m = 1 where B_1 = -2 q (1 - q^2).
    """
    q = np.exp(-s)
    e = np.exp(-m * s)  # q^m
    c = (-np.expm1(-2 * s) / q) * e
    return c * ((m - 1) / q - (m + 1) * q), c, e


def _sums(s, m):
    """The six interaction sums over modes 1..M, the last kept term and the terms' size.

    ``same`` weights m (coth(2ms) - 1) and ``cross`` weights m csch(2ms), both written with
    e^{-ms} so that no term overflows or cancels at any s; B_m and C_m are the Fourier
    coefficients of the module docstring.  Shapes: s (...,) or a scalar, m (M,); sums in the
    order same BB, cross BB, same BC, cross BC, same CC, cross CC.  Few array operations:
    a scalar call is dominated by their fixed cost.
    """
    if np.ndim(s):
        s = s[..., None]
    b, c, e = coefficients(s, m)
    e2 = e * e
    e4 = e2 * e2
    cross = (2 * m) * e2 / (1 - e4)  # 1 - e^{-4ms} is >= 1 - e^{-4s}: no cancellation to fear
    same = cross * e2  # coth(2ms) - 1 = csch(2ms) e^{-2ms}
    dot = _multiply_sum if np.iscomplexobj(e) else np.vecdot
    b_cross, b_same, cc = b * cross, b * same, c * c
    sums = [dot(b, b_same), dot(b, b_cross), dot(c, b_same), dot(c, b_cross), dot(cc, same), dot(cc, cross)]
    last = (np.abs(b[..., -1] * b[..., -1]) + np.abs(b[..., -1] * c[..., -1])) * cross[..., -1]
    # sum of the terms' magnitudes: exact for BB and CC, Cauchy-Schwarz for BC
    absolute = [np.abs(x) for x in sums]
    size = sum(absolute) + 2 * (np.sqrt(absolute[0] * absolute[4]) + np.sqrt(absolute[1] * absolute[5]))
    return sums, last, size


#: up to this many modes a single point's sums run in Python floats: a NumPy call on a
#: short array costs about as much as a mode of the loop
_LOOP_MODES = 64


def _sums_loop(s, m_count: int):
    """``_sums`` for one point (s a float or complex) and modes 1..m_count, in Python."""
    exp, expm1 = (math.exp, math.expm1) if isinstance(s, float) else (cmath.exp, lambda z: cmath.exp(z) - 1)
    q = exp(-s)
    inverse = 1 / q
    front = -expm1(-2 * s) * inverse
    s0 = s1 = s2 = s3 = s4 = s5 = 0.0  # locals, not a list: the loop is the cost
    for m in range(1, m_count + 1):
        e = exp(-m * s)
        c = front * e
        b = c * ((m - 1) * inverse - (m + 1) * q)
        e2 = e * e
        cross = 2 * m * e2 / (1 - e2 * e2)
        same = cross * e2
        bb, bc, cc = b * b, b * c, c * c
        s0, s1, s2 = s0 + bb * same, s1 + bb * cross, s2 + bc * same
        s3, s4, s5 = s3 + bc * cross, s4 + cc * same, s5 + cc * cross
    sums = [s0, s1, s2, s3, s4, s5]
    last = (abs(b * b) + abs(b * c)) * cross
    absolute = [abs(x) for x in sums]
    size = sum(absolute) + 2 * (math.sqrt(absolute[0] * absolute[4]) + math.sqrt(absolute[1] * absolute[5]))
    return sums, last, size


def _solve_bucket(s, h1, h2, alpha1, alpha2, a, free: bool, m_count: int, offsets: bool):
    """Every output of ``solve`` at points sharing a mode count (s: shape (n,) or ())."""
    pi = math.pi
    point = not offsets and all(isinstance(x, float | complex) for x in (s, h1, h2, alpha1, alpha2))
    if point:  # one point: Python scalars throughout
        fn = math if all(isinstance(x, float) for x in (s, alpha1, alpha2)) else cmath
        if m_count <= _LOOP_MODES:
            sums, last, size = _sums_loop(s, m_count)
        else:
            sums, last, size = _sums(s, np.arange(1.0, m_count + 1))
            sums, last, size = [x.item() for x in sums], last.item(), size.item()
    else:
        fn = np
        sums, last, size = _sums(s, np.arange(1.0, m_count + 1))
    ss_bb, sc_bb, ss_bc, sc_bc, ss_cc, sc_cc = sums
    q = fn.exp(-s)
    c1, s1, c2, s2 = fn.cos(2 * alpha1), fn.sin(2 * alpha1), fn.cos(2 * alpha2), fn.sin(2 * alpha2)
    energy = 0.5 * pi * ss_bb * (h1 * h1 + h2 * h2) - pi * sc_bb * (c1 * c2 - s1 * s2) * h1 * h2
    # linear coupling of the tilts (a p_j, a q_j) to the quadrupoles
    lin_p = (pi * (sc_bc * c2 * h2 - ss_bc * c1 * h1), pi * (ss_bc * c2 * h2 - sc_bc * c1 * h1))
    lin_q = (-pi * (ss_bc * s1 * h1 + sc_bc * s2 * h2), pi * (ss_bc * s2 * h2 + sc_bc * s1 * h1))
    off = pi * sc_cc
    if free:
        # minimise 1/2 t K t + lin . t over the tilts: t = -K^{-1} lin, in two 2x2 blocks;
        # the 2 pi on the diagonal is the own Dirichlet energy plus the projected-area cost
        diag = pi * ss_cc + 2 * pi
        det = diag * diag - off * off
        tp = ((off * lin_p[1] - diag * lin_p[0]) / det, (off * lin_p[0] - diag * lin_p[1]) / det)
        tq = (-(diag * lin_q[0] + off * lin_q[1]) / det, -(diag * lin_q[1] + off * lin_q[0]) / det)
        energy = energy + 0.5 * (lin_p[0] * tp[0] + lin_p[1] * tp[1] + lin_q[0] * tq[0] + lin_q[1] * tq[1])
    else:
        # the printed dipoles (eqs. pinned_c1, pinned_c2) as a p_j; own energy, no tilt cost
        dipole = 2 * (q / (1 + q * q)) ** 3  # 2 (a / r12)^3, without cosh(s) overflowing
        tp = (-dipole * h2 * (c2 - s2), dipole * h1 * (c1 - s1))
        tq = (0 * tp[0], 0 * tp[1])
        diag = pi * ss_cc + pi
        energy = energy + lin_p[0] * tp[0] + lin_p[1] * tp[1]
        energy = energy + 0.5 * diag * (tp[0] ** 2 + tp[1] ** 2) + off * tp[0] * tp[1]
    # u-means of the contact-line data (mode 0)
    f0 = h1 * q * q * c1 + q * tp[0]
    g0 = h2 * q * q * c2 - q * tp[1]
    if not free:
        energy = energy + pi * (g0 - f0) ** 2 / (2 * s)
    ratio = abs(fn.exp(-4 * s)) * (1 + 1 / m_count) ** 3  # bounds the ratio of successive terms
    scale = pi * (abs(h1) + abs(h2)) ** 2
    error = (abs(last) * ratio / (1 - ratio) + 8 * _EPS * abs(size)) * scale
    error = error + 4 * _EPS * (abs(energy) + abs(pi * sc_bb * h1 * h2))  # rounding, angle factor too
    if not offsets:
        return energy, error
    # h at u = v = 0: the cosine coefficients on both lines summed with weight 1/(2 cosh m s);
    # these terms fall only as q^{2m}, so twice the energy's modes
    b_m, c_m, e = coefficients(s[..., None] if np.ndim(s) else s, np.arange(1.0, 2 * m_count + 1))
    weight = e / (1 + e * e)
    far = (h1 * c1 + h2 * c2) * _multiply_sum(b_m, weight) + (tp[1] - tp[0]) * _multiply_sum(c_m, weight)
    if free:
        # no net force: f0 + c1 = g0 + c2; and h(inf) = (f0 + c1) + far = 0
        offset1, offset2 = -far - f0, -far - g0
        at_infinity = balance = 0 * energy
    else:
        offset1 = offset2 = 0 * energy
        at_infinity = (f0 + g0) / 2 + far
        balance = pi * (g0 - f0) / s  # 2 pi A0
    tilt1 = np.stack([tp[0], tq[0]], axis=-1) / np.asarray(a)[..., None]
    tilt2 = np.stack([tp[1], tq[1]], axis=-1) / np.asarray(a)[..., None]
    return energy, error, tilt1, tilt2, offset1, offset2, at_infinity, balance


#: a / r12 at or below which free particles always use the far-field series
#: (bipolar.far_field_*): its first neglected term is then below 1e-16 of the energy
FAR_FIELD = 0.05
#: a / r12 above which the series is not tried: even at order 26 it is off by > 1e-7 there
FAR_TRY = 0.3
#: the series takes over only where its error estimate is below this fraction of the energy
#: (from r12 ~ 7a): there both methods agree to ~1e-15, so the switch leaves no visible step
#: in the energy or the force, as a switch at the user's tol (1e-10: r12 ~ 4.7a) would
SWITCH_TOL = 3e-14


def _far_served(e, error, energy, tol):
    """Whether the far-field series serves a point (elementwise): see SWITCH_TOL."""
    return (e <= FAR_FIELD) | (error <= min(tol, SWITCH_TOL) * abs(energy))


def direct_tol(e, tol):
    """The tolerance of the direct sums that makes ``tol`` relative to the interaction.

    ``e`` is a / r12.  ``modes`` bounds each sum's tail relative to the particles' own
    energy scale, pi (abs(h1) + abs(h2))^2; the interaction of free particles is at least about
    9 (a/r12)^8 of that scale (its self part, 18 pi (h1^2 + h2^2) (a/r12)^8, dominates far
    away), so the tail is bounded by that fraction of ``tol``.  It costs a few modes: M
    grows as ln(1/tol).
    """
    # floored so that ln(1/tol) stays finite far away, where a mode or two is exact anyway
    if isinstance(e, float):
        return max(tol * min(1.0, 9 * e**8), 1e-290)
    return np.maximum(tol * np.minimum(1.0, 9 * e**8), 1e-290)


@cache
def _far_coefficients():
    from capsym._generated import bipolar as generated

    # R and P are even in a / r12: keep the coefficients of eps^0, eps^2, ... for Horner
    # as Python floats: a scalar call then never touches an array
    self_part, pair_part = generated.far_field_self_coefficients(), generated.far_field_pair_coefficients()
    self_part, pair_part = tuple(float(c) for c in self_part[::2]), tuple(float(c) for c in pair_part[::2])
    # each series has terms of one sign, so |sum| is the sum of the terms' magnitudes (the
    # rounding bound of far_field relies on it)
    if min(self_part) < 0 or max(pair_part) > 0:
        raise RuntimeError("far-field coefficients of mixed sign: regenerate capsym/_generated")
    return self_part, pair_part


SERIES_ORDER = 26  # the far-field series is derived to (a / r12)^26


def far_field(r12, a, h1, h2, alpha1, alpha2, order: int = SERIES_ORDER):
    """(Delta E / gamma, error) of free particles from the exact series in a / r12 to ^order.

    The error is twice the first neglected term of the series, or beyond the derived order
    the geometric estimate of its tail (the coefficients grow by about 4 per power of
    (a / r12)^2: the series converges up to contact, a / r12 = 1/2), plus a bound on the
    rounding.
    """
    self_part, pair_part = _far_coefficients()
    keep = order // 2 + 1
    x = (a / r12) ** 2
    r_sum = p_sum = 0 * x
    for c_self, c_pair in zip(self_part[keep - 1 :: -1], pair_part[keep - 1 :: -1], strict=True):
        r_sum, p_sum = r_sum * x + c_self, p_sum * x + c_pair
    # cos 2 alpha1 cos 2 alpha2 - sin sin, not cos 2(alpha1 + alpha2): no rounding of the sum
    if all(isinstance(y, float) for y in (alpha1, alpha2)):
        cos, sin = math.cos, math.sin
    else:
        cos, sin = np.cos, np.sin
    angle = cos(2 * alpha1) * cos(2 * alpha2) - sin(2 * alpha1) * sin(2 * alpha2)
    energy = (h1 * h1 + h2 * h2) * r_sum + h1 * h2 * angle * p_sum
    size, power, x_abs = abs(h1 * h1 + h2 * h2), abs(h1 * h2), abs(x)
    if keep < len(self_part):
        k = next(k for k in range(keep, len(self_part)) if self_part[k] or pair_part[k])
        neglected = 2 * (size * abs(self_part[k]) + power * abs(pair_part[k])) * x_abs**k
    else:
        last = (size * abs(self_part[-1]) + power * abs(pair_part[-1])) * x_abs ** (keep - 1)
        neglected = 2 * last * 4 * x_abs / (1 - 4 * x_abs)
    # rounding: Horner's bound 2 n eps on the sums of the terms' magnitudes (|r_sum|, |p_sum|:
    # one sign each), and the angle factor's ~eps
    r_abs, p_abs = abs(r_sum), abs(p_sum)
    rounding = 2 * keep * (size * r_abs + power * p_abs) + 4 * (abs(energy) + power * p_abs)
    return energy, neglected + _EPS * rounding


def _broadcast(*args):
    arrays = np.broadcast_arrays(*(np.asarray(x) for x in args))
    return arrays[0].shape, [x.ravel() for x in arrays]


def _grouped(s, tol, compute, n_out):
    """Evaluate ``compute(index, m_count)`` on the points grouped by their mode count."""
    if s.size == 1:  # a scalar: numpy scalars, not 1-element arrays, are the fast path
        count = modes(float(np.real(s[0])), float(np.ravel(tol)[0]))
        return compute(0, int(count)), count
    count = modes(np.real(s), tol)
    out = None
    for m_count in np.unique(count):
        idx = np.flatnonzero(count == m_count)
        parts = compute(idx, int(m_count))
        if out is None:
            out = [np.empty(s.shape + np.shape(p)[1:], np.result_type(p, s)) for p in parts[:n_out]]
        for target, value in zip(out, parts, strict=True):
            target[idx] = value
    return out, count


def interaction(r12, a, h1, h2, alpha1, alpha2, *, free: bool, tol: float):
    """(Delta E / gamma, error estimate, modes): the fast path of ``solve``; inputs validated.

    Free particles take the far-field series wherever its error estimate is below ``tol``
    of the energy (modes 0); elsewhere the direct sums, to ``direct_tol``.  Works for
    complex r12 or alpha (the complex-step derivatives of ``capsym.pair``).
    """
    if all(isinstance(x, _SCALARS) for x in (r12, a, h1, h2, alpha1, alpha2)):
        return _scalar_interaction(r12, a, h1, h2, alpha1, alpha2, free, tol)
    with np.errstate(over="ignore", invalid="ignore"):  # the caller reports overflow by name
        return _array_interaction(r12, a, h1, h2, alpha1, alpha2, free, tol)


def _array_interaction(r12, a, h1, h2, alpha1, alpha2, free, tol):
    shape, (r12, a, h1, h2, alpha1, alpha2) = _broadcast(r12, a, h1, h2, alpha1, alpha2)
    energy = np.zeros(r12.shape, np.result_type(r12, a, h1, h2, alpha1, alpha2, float))
    error, count = np.zeros(r12.shape), np.zeros(r12.shape, int)
    rest = np.flatnonzero(~_far_points(energy, error, free, tol, r12, a, h1, h2, alpha1, alpha2))
    if rest.size:
        s, args = strip_half_width(r12[rest], a[rest]), [x[rest] for x in (h1, h2, alpha1, alpha2, a)]

        def compute(i, m_count):
            h1_, h2_, alpha1_, alpha2_, a_ = (x[i] for x in args)
            energy_, error_ = _solve_bucket(s[i], h1_, h2_, alpha1_, alpha2_, a_, free, m_count, False)
            return energy_, np.real(error_)

        ratio = np.real(a[rest] / r12[rest])
        (energy[rest], error[rest]), count[rest] = _grouped(s, direct_tol(ratio, tol), compute, 2)
    return energy.reshape(shape), error.reshape(shape), count.reshape(shape)


_SCALARS = (int, float, complex, np.number)
_COMPLEX = (complex, np.complexfloating)


def _scalar_interaction(r12, a, h1, h2, alpha1, alpha2, free, tol):
    """One point: Python and NumPy scalars throughout, no arrays but the modes."""
    r12, a, h1, h2, alpha1, alpha2 = (
        complex(x) if isinstance(x, _COMPLEX) else float(x) for x in (r12, a, h1, h2, alpha1, alpha2)
    )
    e = (a / r12).real
    if free and e <= FAR_TRY:
        energy, error = far_field(r12, a, h1, h2, alpha1, alpha2)
        if e <= FAR_FIELD or error <= min(tol, SWITCH_TOL) * abs(energy):  # _far_served, inline
            return energy, float(error), 0
    s = (
        strip_half_width(r12, a)
        if isinstance(r12, float)
        else complex(strip_half_width(np.complex128(r12), a))
    )
    m_count = modes(float(np.real(s)), direct_tol(e, tol))
    energy, error = _solve_bucket(s, h1, h2, alpha1, alpha2, a, free, m_count, False)
    return energy, float(np.real(error)), m_count


def _far_points(energy, error, free, tol, r12, a, h1, h2, alpha1, alpha2):
    """Fill in the points the far-field series serves (in place); which points those are."""
    e = np.real(a / r12)
    tried = np.flatnonzero(e <= FAR_TRY) if free else np.arange(0)
    served = np.zeros(r12.size, bool)
    if tried.size:
        far, far_error = far_field(r12[tried], a[tried], h1[tried], h2[tried], alpha1[tried], alpha2[tried])
        good = _far_served(e[tried], far_error, far, tol)
        energy[tried[good]], error[tried[good]] = far[good], far_error[good]
        served[tried[good]] = True
    return served


def solve(r12, a, h1, h2, alpha1, alpha2, *, free: bool, tol: float) -> PairSolution:
    """Solve the exact pair problem (gamma = 1); inputs validated and broadcastable."""
    shape, (r12, a, h1, h2, alpha1, alpha2) = _broadcast(r12, a, h1, h2, alpha1, alpha2)
    s = strip_half_width(r12, a)

    def compute(i, m_count):
        return _solve_bucket(s[i], h1[i], h2[i], alpha1[i], alpha2[i], a[i], free, m_count, True)

    parts, count = _grouped(s, direct_tol(np.real(a / r12), tol), compute, 8)
    energy, error, tilt1, tilt2, offset1, offset2, at_infinity, balance = (np.array(p) for p in parts)
    count = np.array(count).reshape(-1)
    if free:  # the energy where the far-field series serves it, as in ``interaction``
        energy, error = energy.reshape(-1), np.real(error).reshape(-1)
        count[_far_points(energy, error, free, tol, r12, a, h1, h2, alpha1, alpha2)] = 0
    return PairSolution(
        energy=energy.reshape(shape),
        error=error.reshape(shape),
        modes=np.reshape(count, shape),
        tilt1=tilt1.reshape((*shape, 2)),
        tilt2=tilt2.reshape((*shape, 2)),
        offset1=offset1.reshape(shape),
        offset2=offset2.reshape(shape),
        height_at_infinity=at_infinity.reshape(shape),
        force_balance=balance.reshape(shape),
    )


def interaction_mp(r12, a, h1, h2, alpha1, alpha2, *, free: bool, dps: int = 50):
    """Delta E / gamma by the same series in mpmath at ``dps`` digits: the reference.

    Summed until the terms fall below 10^-dps of the leading sum; no truncation
    rule, no far-field series, no float64 rounding.
    """
    import mpmath as mp

    with mp.workdps(dps):
        r12, a = mp.mpf(r12), mp.mpf(a)
        s = mp.acosh(r12 / (2 * a))
        q = mp.exp(-s)
        h1, h2, alpha1, alpha2 = (mp.mpf(x) for x in (h1, h2, alpha1, alpha2))
        sums = dict.fromkeys(("bbs", "bbc", "bcs", "bcc", "ccs", "ccc"), mp.mpf(0))
        m = 1
        while True:
            b = q ** (m - 2) * (1 - q**2) * (m * (1 - q**2) - (1 + q**2))
            c = (1 - q**2) * q ** (m - 1)
            cross, same = m / mp.sinh(2 * m * s), m * (mp.coth(2 * m * s) - 1)
            terms = {"bb": b * b, "bc": b * c, "cc": c * c}
            for k, v in terms.items():
                sums[k + "s"] += v * same
                sums[k + "c"] += v * cross
            if abs(terms["bb"] * cross) < mp.mpf(10) ** (-dps) * abs(sums["bbc"]) and m > 5:
                break
            m += 1
        c1, s1, c2, s2 = mp.cos(2 * alpha1), mp.sin(2 * alpha1), mp.cos(2 * alpha2), mp.sin(2 * alpha2)
        pi = mp.pi
        e = pi / 2 * sums["bbs"] * (h1**2 + h2**2) - pi * sums["bbc"] * (c1 * c2 - s1 * s2) * h1 * h2
        bs, bc = sums["bcs"], sums["bcc"]
        lin_p = mp.matrix([pi * (bc * c2 * h2 - bs * c1 * h1), pi * (bs * c2 * h2 - bc * c1 * h1)])
        lin_q = mp.matrix([-pi * (bs * s1 * h1 + bc * s2 * h2), pi * (bs * s2 * h2 + bc * s1 * h1)])
        if free:
            diag, off = pi * sums["ccs"] + 2 * pi, pi * sums["ccc"]
            kp = mp.matrix([[diag, off], [off, diag]])
            kq = mp.matrix([[diag, -off], [-off, diag]])
            tp, tq = -mp.lu_solve(kp, lin_p), -mp.lu_solve(kq, lin_q)
            return +(e + (lin_p.T * tp)[0] / 2 + (lin_q.T * tq)[0] / 2)
        dipole = 2 * a**3 / r12**3
        tp = mp.matrix([-dipole * h2 * (c2 - s2), dipole * h1 * (c1 - s1)])
        diag, off = pi * sums["ccs"] + pi, pi * sums["ccc"]
        e += (lin_p.T * tp)[0] + diag * (tp[0] ** 2 + tp[1] ** 2) / 2 + off * tp[0] * tp[1]
        f0, g0 = h1 * q**2 * c1 + q * tp[0], h2 * q**2 * c2 - q * tp[1]
        return +(e + pi * (g0 - f0) ** 2 / (2 * s))
