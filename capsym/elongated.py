"""Elongated particles: the elliptic quadrupole, its far field, asymmetry, pairs and paths.

A particle's contact line is an ellipse with semi-axes ``a >= b > 0`` carrying the height
H cos 2 eta, eta the elliptic angle in the ellipse's own frame (x' = a cos eta,
y' = b sin eta), zero at the tips, so H > 0 raises the tips.  Outside it the interface is
the elliptic quadrupole h = H Re[((a + b) / (z' + sqrt(z'^2 - c^2)))^2], c^2 = a^2 - b^2.
Pair orientations ``alpha1``, ``alpha2`` are the angles of the major axes from the line of
centres (from particle 1 to 2, counter-clockwise), as in :mod:`capsym.pair`; both particles
are free to shift and tilt.  Units: lengths in L, gamma in energy/L^2, energies in that
unit, torques in energy, angles in radians.

References
----------
The review's subsection "Non-spherical particles" (results ``elongated.*`` of the shape)
and the part of "Experimental observations" on cylinders and ellipsoids (the pair, torque
and approach results).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from capsym._numeric import Arg, evaluate

__all__ = [
    "Trajectory",
    "approach_separation",
    "collocation_energy",
    "elliptic_quadrupole",
    "far_field_amplitude",
    "isolated_energy",
    "pair_energy",
    "tip_aperture",
    "tip_area_fraction",
    "torque",
    "trajectory",
]

_POSITIVE = Arg(0.0, lo_open=True)
_REAL = Arg()


def _shape(a, b, mp: bool):
    a_arr = _POSITIVE.validate("a", a, mp)
    b_arr = _POSITIVE.validate("b", b, mp)
    if np.any(b_arr > a_arr):
        raise ValueError("b must not exceed a: a is the major semi-axis")
    return a_arr, b_arr


def elliptic_quadrupole(x, y, *, a, b, H, angle=0.0, dps=None):
    """Height of the interface around an elliptic contact line carrying H cos 2 eta.

    h = H Re[((a + b) / (z' + sqrt(z' - c) sqrt(z' + c)))^2], z' = (x + i y) e^{-i angle},
    c^2 = a^2 - b^2 (result ``elongated.exterior_solution``).  The form has no cancellation
    as b -> a, where it becomes the polar quadrupole H a^2 cos 2 phi / r^2.

    Parameters
    ----------
    x, y : array_like
        Position relative to the ellipse's centre (length), on or outside the contact line.
    a, b : array_like
        Semi-axes, a >= b > 0 (length).
    H : array_like
        Amplitude at the contact line (length); H > 0 raises the tips.
    angle : array_like
        Angle of the major axis from the x axis (radians).
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        The height (length).

    Examples
    --------
    >>> float(elliptic_quadrupole(2.0, 0.0, a=2.0, b=1.0, H=0.1))   # at a tip
    0.1
    >>> round(float(elliptic_quadrupole(0.0, 1.0, a=2.0, b=1.0, H=0.1)), 12)  # at a side
    -0.1
    """
    mp = dps is not None
    if mp and (not isinstance(dps, int) or dps < 1):
        raise ValueError(f"dps must be a positive integer number of digits; got {dps!r}")
    a_arr, b_arr = _shape(a, b, mp)
    xs, ys = _REAL.validate("x", x, mp), _REAL.validate("y", y, mp)
    amp, turn = _REAL.validate("H", H, mp), _REAL.validate("angle", angle, mp)
    if mp:
        import mpmath

        with mpmath.workdps(dps):
            arrays = np.broadcast_arrays(xs, ys, a_arr, b_arr, amp, turn)
            out = np.empty(arrays[0].shape, dtype=object)
            for i in np.ndindex(out.shape):
                X, Y, A, B, Hh, T = (v[i] for v in arrays)
                z = mpmath.mpc(X, Y) * mpmath.expj(-T)
                _outside(float(z.real), float(z.imag), float(A), float(B))
                c = mpmath.sqrt((A - B) * (A + B))
                out[i] = Hh * mpmath.re(((A + B) / (z + mpmath.sqrt(z - c) * mpmath.sqrt(z + c))) ** 2)
        return out[()] if out.ndim == 0 else out
    z = (xs + 1j * ys) * np.exp(-1j * turn)
    _outside(z.real, z.imag, a_arr, b_arr)
    out = amp * (((a_arr + b_arr) / (z + _root(z, a_arr, b_arr))) ** 2).real
    return out[()] if np.ndim(out) == 0 else out


def _root(z, a, b):
    """sqrt(z - c) sqrt(z + c), the branch ~ z, with z -+ c = (z -+ a) +- b^2 / (a + c): no
    cancellation at the tips of a slender ellipse, where z - c is small."""
    c = np.sqrt((a - b) * (a + b))
    gap = b * b / (a + c)
    return np.sqrt((z - a) + gap) * np.sqrt((z + a) - gap)


def _outside(xp, yp, a, b) -> None:
    # points within a relative 1e-8 of the line pass (rounding in the rotation); there the
    # formula is the field's smooth continuation
    inside = (np.asarray(xp) / a) ** 2 + (np.asarray(yp) / b) ** 2 < 1 - 1e-8
    if np.any(inside):
        raise ValueError("(x, y) must lie on or outside the contact line: the field is the exterior one")


def isolated_energy(*, H, gamma=1.0):
    """Distortion energy gamma pi H^2 of an isolated elliptic quadrupole, for every a/b.

    (gamma/2) int (grad h)^2 over the exterior (result ``elongated.isolated_energy``): the
    map to elliptic coordinates is conformal, so the energy is that of a circle carrying
    the same amplitude.

    Examples
    --------
    >>> import math
    >>> math.isclose(isolated_energy(H=0.1), math.pi * 0.01)
    True
    """
    h = _REAL.validate("H", H, False)
    g = _POSITIVE.validate("gamma", gamma, False)
    out = g * math.pi * h**2
    return out[()] if np.ndim(out) == 0 else out


def far_field_amplitude(*, a, b, H, mode=2, dps=None):
    """Coefficient of cos(mode phi) / r^mode in the far field (phi from the major axis).

    ``mode=2``: H (a + b)^2 / 4, the polar quadrupole of a circle of radius (a + b)/2
    carrying the same amplitude H (which also has the same energy, gamma pi H^2).
    ``mode=4``: H (a + b)^3 (a - b) / 8, the next mode; in general the coefficient of
    cos 2k phi / r^{2k} is H (a + b)^2 C_k (a^2 - b^2)^{k-1} / 4^k, C_k the Catalan numbers
    (result ``elongated.far_field``).  There are no odd modes.

    Parameters
    ----------
    a, b : array_like
        Semi-axes, a >= b > 0.
    H : array_like
        Amplitude at the contact line.
    mode : {2, 4}
        Which coefficient.
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        The coefficient (length^(mode + 1)).

    Examples
    --------
    >>> float(far_field_amplitude(a=3.0, b=1.0, H=1.0))
    4.0
    >>> float(far_field_amplitude(a=3.0, b=1.0, H=1.0, mode=4))
    16.0
    """
    if mode not in (2, 4):
        raise ValueError(f"mode must be 2 or 4; got {mode!r}")
    _shape(a, b, dps is not None)
    args = {"a": (a, _POSITIVE), "b": (b, _POSITIVE), "H": (H, _REAL)}
    return evaluate("elongated", "far_amplitude" if mode == 2 else "hexadecapole", args, dps)


def tip_aperture(*, a, b, dps=None):
    """Polar angle spanned by the rise at each tip, 2 arctan(b/a), at the contact line.

    The height is zero on the hyperbolae eta = +-pi/4, +-3pi/4; they leave the contact line
    at polar angle arctan(b/a) and open to pi/4 far away.  The fall along each side spans
    pi - 2 arctan(b/a); both are pi/2 for a circle (result ``elongated.aperture``).

    Examples
    --------
    >>> import math
    >>> math.isclose(tip_aperture(a=1.0, b=1.0), math.pi / 2)
    True
    >>> round(math.degrees(tip_aperture(a=3.0, b=1.0)), 2)
    36.87
    """
    _shape(a, b, dps is not None)
    return evaluate("elongated", "tip_aperture", {"a": (a, _POSITIVE), "b": (b, _POSITIVE)}, dps)


_SERIES_Q = 0.1  # below it the closed form of the tip fraction cancels; the series has 9 terms
_SERIES_TERMS = 9


def tip_area_fraction(*, a, b, dps=None):
    """Fraction of the excess area in the polar quadrants abs(phi) < pi/4 about the two tips.

    1/2 + (2/pi) [(1 + 1/q^2) arctan q - 1/q], q = (a - b)/(a + b) (result
    ``elongated.tip_fraction``): 1/2 for a circle, 3/2 - 2/pi = 0.863 for a needle.  (The
    regions of rise themselves, abs(eta) < pi/4, always hold exactly half: result
    ``elongated.area_by_sign``.)  Below q = 0.1 the series 1/2 + (4/pi) sum_n (-1)^(n-1)
    q^(2n-1) / (4 n^2 - 1) is summed (9 terms, error < 1e-19) instead of the closed form,
    which cancels there.

    Examples
    --------
    >>> float(tip_area_fraction(a=1.0, b=1.0))
    0.5
    >>> round(float(tip_area_fraction(a=3.0, b=1.0)), 6)
    0.702597
    """
    a_arr, b_arr = _shape(a, b, dps is not None)
    if dps is not None:
        import mpmath

        with mpmath.workdps(dps):
            qv = np.vectorize(lambda A, B: (A - B) / (A + B), otypes=[object])(a_arr, b_arr)
            out = np.vectorize(_tip_fraction_mp, otypes=[object])(qv)
        return out[()] if out.ndim == 0 else out
    from capsym._generated import elongated as generated

    qv = np.asarray((a_arr - b_arr) / (a_arr + b_arr), dtype=float)
    small = qv < _SERIES_Q
    safe = np.where(small, 0.5, qv)
    series = sum((-1) ** (n - 1) * qv ** (2 * n - 1) / (4 * n * n - 1) for n in range(_SERIES_TERMS, 0, -1))
    out = np.where(small, 0.5 + 4 / math.pi * series, generated.tip_fraction(safe))
    return out[()] if np.ndim(out) == 0 else out


def _tip_fraction_mp(qv):
    import mpmath

    from capsym._generated import elongated_mp

    if qv == 0:
        return mpmath.mpf(1) / 2
    return elongated_mp.tip_fraction_mp(qv)


def _pair_args(r12, a, b, H1, H2, alpha1, alpha2, gamma, mp):
    a_arr, _ = _shape(a, b, mp)
    r = _POSITIVE.validate("r12", r12, mp)
    if np.any(r <= 2 * a_arr):
        raise ValueError(
            "r12 must exceed 2a: the far-field series needs the particles' circumscribed circles apart"
        )
    return {
        "r12": (r12, _POSITIVE),
        "a": (a, _POSITIVE),
        "b": (b, _POSITIVE),
        "H1": (H1, _REAL),
        "H2": (H2, _REAL),
        "alpha1": (alpha1, _REAL),
        "alpha2": (alpha2, _REAL),
        "gamma": (gamma, _POSITIVE),
    }


def _q(k, a, b, H):
    """Far-field coefficient q_k = H (a + b)^2 C_k (a^2 - b^2)^(k-1) / 4^k."""
    return H * (a + b) ** 2 * math.comb(2 * k, k) / (k + 1) * ((a - b) * (a + b)) ** (k - 1) / 4**k


def _neglected(r12, a, b, H1, H2, alpha1, alpha2, gamma):
    """An estimate of the O(r12^-10) terms the series leaves out (not a bound).

    The first-order cross terms at r12^-10 are exact; the second-order ones (each contact
    line pinning its neighbour's z^3 term, and the cross term of its z^2 terms at r12^-4 and
    r12^-6) are sized by the circle's 48 pi gamma q_1^2 a^6 / r12^10 and by
    4 pi gamma a^4 abs(P_4 P_6), and the whole is doubled.
    """
    r12, a, b, H1, H2, alpha1, alpha2, gamma = (
        np.asarray(v, dtype=float) for v in (r12, a, b, H1, H2, alpha1, alpha2, gamma)
    )
    cross = 0.0
    for k in range(1, 5):
        j = 5 - k
        weight = math.factorial(2 * k + 2 * j - 1) / (math.factorial(2 * k - 1) * math.factorial(2 * j - 1))
        cross = cross - 2 * math.pi * gamma * weight * _q(k, a, b, H1) * _q(j, a, b, H2) * np.cos(
            2 * k * alpha1 + 2 * j * alpha2
        )
    pins = 0.0
    for h in (H1, H2):
        q1, q2 = np.abs(_q(1, a, b, h)), np.abs(_q(2, a, b, h))
        pins = pins + math.pi * gamma * (48 * q1**2 * a**6 + 4 * a**4 * 3 * q1 * 10 * q2)
    return 2 * (np.abs(cross) + pins) / r12**10


def pair_energy(r12, *, a, b, H1, H2, alpha1, alpha2, gamma=1.0, error=False, dps=None):
    """Interaction energy of two free elliptic quadrupoles of the same shape, to O(r12^-8).

    E = sum over k + j <= 4 of -2 pi gamma (2k + 2j - 1)! / ((2k - 1)! (2j - 1)!)
    q_k(H1) q_j(H2) cos(2k alpha1 + 2j alpha2) / r12^(2(k + j)) plus each particle's cost of
    pinning its neighbour's saddle (result ``elongated.pair_energy``).  The leading term is
    -12 pi gamma a_eff^4 H1 H2 cos 2(alpha1 + alpha2) / r12^4, a_eff = (a + b)/2; the first
    shape term is -(5 pi / 4) gamma H1 H2 (a + b)^4 (a^2 - b^2)
    [cos(2 alpha1 + 4 alpha2) + cos(4 alpha1 + 2 alpha2)] / r12^6.

    Parameters
    ----------
    r12 : array_like
        Centre distance, > 2a (length).
    a, b : array_like
        Semi-axes of both contact lines, a >= b > 0 (length).
    H1, H2 : array_like
        Elliptic-quadrupole amplitudes (length).
    alpha1, alpha2 : array_like
        Angles of the major axes from the line of centres (radians).
    gamma : array_like
        Interfacial tension (energy/length^2).
    error : bool
        Also return an estimate of the neglected O(r12^-10) terms.
    dps : int, optional
        Evaluate in mpmath at this many digits (the estimate stays float64).

    Returns
    -------
    float or ndarray, or (energy, error estimate)

    Examples
    --------
    >>> import math
    >>> e = pair_energy(50.0, a=1.0, b=1.0, H1=0.1, H2=0.1, alpha1=0.0, alpha2=0.0)
    >>> math.isclose(e, -12 * math.pi * 0.01 / 50**4 + 18 * math.pi * 0.02 / 50**8)
    True
    >>> e, err = pair_energy(20.0, a=2.0, b=1.0, H1=0.1, H2=0.1, alpha1=0.0, alpha2=0.0, error=True)
    >>> bool(err < 1e-3 * abs(e))
    True
    """
    args = _pair_args(r12, a, b, H1, H2, alpha1, alpha2, gamma, dps is not None)
    energy = evaluate("elongated", "pair_energy", args, dps)
    if not error:
        return energy
    return energy, _neglected(r12, a, b, H1, H2, alpha1, alpha2, gamma)


def torque(r12, *, a, b, H1, H2, alpha1, alpha2, gamma=1.0, error=False, dps=None):
    """Torque on particle 1 about the vertical, -dE/dalpha1, to O(r12^-8).

    Counter-clockwise positive (result ``elongated.torque``).  Its leading term is
    -24 pi gamma a_eff^4 H1 H2 sin 2(alpha1 + alpha2) / r12^4, which turns the pair towards
    mirror symmetry (alpha2 = -alpha1 for H1 H2 > 0); there that term vanishes and the
    torque is -(5 pi / 2) gamma H1 H2 (a + b)^4 (a^2 - b^2) sin 2 alpha1 / r12^6
    (result ``elongated.mirror_torque``), turning the tips together.  The torque on
    particle 2 is this function with the particles' arguments swapped.  Arguments as
    :func:`pair_energy`; the error estimate is 8 times the energy's (angles enter as at
    most 8 alpha at r12^-10).

    Examples
    --------
    >>> import math
    >>> t = torque(40.0, a=2.0, b=1.0, H1=0.1, H2=0.1, alpha1=0.2, alpha2=-0.2)
    >>> lead = -2.5 * math.pi * 0.01 * 3**4 * 3 * math.sin(0.4) / 40**6
    >>> bool(abs(t / lead - 1) < 1e-2)
    True
    """
    args = _pair_args(r12, a, b, H1, H2, alpha1, alpha2, gamma, dps is not None)
    value = evaluate("elongated", "torque1", args, dps)
    if not error:
        return value
    return value, 8 * _neglected(r12, a, b, H1, H2, alpha1, alpha2, gamma)


def approach_separation(tau, *, a, b, H1, H2, zeta_t, gamma=1.0, corrected=True):
    """Separation of a tip-to-tip pair a time ``tau`` = t_c - t before the law's contact.

    r12 = R0 + 5 (a^2 - b^2) / (4 R0), R0 = (6 k tau)^(1/6), k = 96 pi gamma q_1(H1) q_1(H2)
    / zeta_t, q_1 = H (a + b)^2 / 4 (result ``elongated.approach``): the far-field law
    r12 ~ (t_c - t)^(1/6) and its first correction, from the r12^-6 term of the energy.
    Each particle has translational drag ``zeta_t`` (force per velocity); orientations
    are held at alpha1 = alpha2 = 0.  With ``corrected=False``, R0 alone.

    Examples
    --------
    >>> r = approach_separation(1.0, a=1.0, b=1.0, H1=1.0, H2=1.0, zeta_t=1.0)
    >>> round(float(r**6 / (6 * 96 * 3.141592653589793)), 12)
    1.0
    """
    tau_arr = Arg(0.0, lo_open=True).validate("tau", tau, False)
    a_arr, b_arr = _shape(a, b, False)
    g = _POSITIVE.validate("gamma", gamma, False)
    z = _POSITIVE.validate("zeta_t", zeta_t, False)
    h1, h2 = _REAL.validate("H1", H1, False), _REAL.validate("H2", H2, False)
    k = 96 * math.pi * g * _q(1, a_arr, b_arr, h1) * _q(1, a_arr, b_arr, h2) / z
    if np.any(k <= 0):
        raise ValueError("H1 H2 must be positive: tip to tip, the pair attracts only then")
    r0 = (6 * k * tau_arr) ** (1 / 6)
    out = r0 + 5 * (a_arr - b_arr) * (a_arr + b_arr) / (4 * r0) if corrected else r0
    return out[()] if np.ndim(out) == 0 else out


@dataclass(frozen=True)
class Trajectory:
    """A pair's path: times, separation, orientations from the line of centres, and the
    line of centres' own angle in the laboratory (all arrays of the same length)."""

    t: np.ndarray
    r12: np.ndarray
    alpha1: np.ndarray
    alpha2: np.ndarray
    theta: np.ndarray
    reached: bool  # whether r12 reached r_stop


def _rates(r, al1, al2, a, b, H1, H2, gamma, zeta_t, zeta_r):
    from capsym._generated import elongated as generated

    step = 1e-30 * r
    dE_dr = generated.pair_energy(r + 1j * step, a, b, H1, H2, al1, al2, gamma).imag / step
    tau1 = generated.torque1(r, a, b, H1, H2, al1, al2, gamma)
    tau2 = generated.torque1(r, a, b, H2, H1, al2, al1, gamma)
    # a rotation of the line of centres by theta lowers each alpha by theta; the pair's
    # transverse forces -(1/r) dE/dtheta = -(tau1 + tau2)/r turn that line
    dtheta = -2 * (tau1 + tau2) / (zeta_t * r**2)
    return -2 * dE_dr / zeta_t, tau1 / zeta_r - dtheta, tau2 / zeta_r - dtheta, dtheta


def trajectory(
    t_end,
    *,
    r0,
    alpha1,
    alpha2,
    a,
    b,
    H1,
    H2,
    zeta_t,
    zeta_r,
    gamma=1.0,
    r_stop=None,
    rtol=1e-10,
    points=400,
):
    """Two elongated particles approaching and rotating in creeping flow (Fig. 17a).

    Each particle moves with velocity F / zeta_t and turns with angular velocity
    tau / zeta_r, F and tau from :func:`pair_energy` (to O(r12^-8)); no hydrodynamic
    interaction.  The state is (r12, alpha1, alpha2, theta), theta the angle of the line of
    centres in the laboratory; integrated by scipy's ``solve_ivp`` (DOP853) until ``t_end``
    or until r12 reaches ``r_stop`` (default 2a + b, where the series is no longer a far
    field).

    Parameters
    ----------
    t_end : float
        Time span (time unit of the drags).
    r0, alpha1, alpha2 : float
        Initial separation (> 2a) and orientations (radians).
    a, b, H1, H2, gamma : float
        As in :func:`pair_energy`.
    zeta_t : float
        Translational drag of each particle (force per velocity).
    zeta_r : float
        Rotational drag of each particle (torque per angular velocity).
    r_stop : float, optional
        Separation at which to stop.
    rtol : float
        Relative tolerance of the integrator (absolute tolerance rtol * r0 for r12 and
        rtol for the angles).
    points : int
        Number of output times, uniform in t.

    Returns
    -------
    Trajectory

    Examples
    --------
    >>> path = trajectory(50.0, r0=10.0, alpha1=0.6, alpha2=-0.6, a=2.0, b=1.0, H1=1.0, H2=1.0,
    ...                   zeta_t=1.0, zeta_r=1.0)
    >>> bool(path.r12[-1] < path.r12[0] and abs(path.alpha1[-1]) < 0.6)
    True
    """
    from scipy.integrate import solve_ivp

    values = {"a": a, "b": b, "H1": H1, "H2": H2, "gamma": gamma, "zeta_t": zeta_t, "zeta_r": zeta_r}
    for name in ("a", "b", "gamma", "zeta_t", "zeta_r"):
        _POSITIVE.validate(name, float(values[name]), False)
    _shape(float(a), float(b), False)
    for name, v in (("H1", H1), ("H2", H2), ("alpha1", alpha1), ("alpha2", alpha2)):
        _REAL.validate(name, float(v), False)
    _POSITIVE.validate("t_end", float(t_end), False)
    stop = 2 * a + b if r_stop is None else float(r_stop)
    if stop <= 2 * a:
        raise ValueError(f"r_stop must exceed 2a = {2 * a}")
    if float(r0) <= stop:
        raise ValueError(f"r0 must exceed r_stop = {stop}; got {r0}")

    def rhs(_t, s):
        return _rates(s[0], s[1], s[2], a, b, H1, H2, gamma, zeta_t, zeta_r)

    def contact(_t, s):
        return s[0] - stop

    contact.terminal, contact.direction = True, -1
    times = np.linspace(0.0, float(t_end), int(points))
    sol = solve_ivp(
        rhs,
        (0.0, float(t_end)),
        [float(r0), float(alpha1), float(alpha2), 0.0],
        method="DOP853",
        t_eval=times,
        events=contact,
        rtol=rtol,
        atol=[rtol * float(r0), rtol, rtol, rtol],
    )
    if sol.status < 0:
        raise RuntimeError(f"the integration failed: {sol.message}")
    t, s = sol.t, sol.y
    reached = sol.status == 1
    if reached:
        t = np.append(t, sol.t_events[0])
        s = np.concatenate([s, sol.y_events[0].T], axis=1)
    return Trajectory(t, s[0], s[1], s[2], s[3], bool(reached))


# -- an independent reference: two-centre collocation in elliptic multipoles ------------------


def _exterior_powers(z, centre, angle, a, b):
    """s = e^{-(w - xi0)} of an ellipse, abs(s) <= 1 outside, and 1/sqrt(z'^2 - c^2) e^{-i angle}."""
    zp = (z - centre) * np.exp(-1j * angle)
    root = _root(zp + 0j, a, b)
    return (a + b) / (zp + root), np.exp(-1j * angle) / root


def collocation_energy(r12, *, a, b, H1, H2, alpha1, alpha2, gamma=1.0, modes=48):
    """Interaction energy of two free elliptic quadrupoles by two-centre collocation.

    Independent of the series: each particle's disturbance is sum_m Re[d_m s^m], s the
    decaying elliptic mode e^{-(w - xi_0)} about its own centre (complete outside an
    ellipse), and the contact lines' heights, heaves and tilts are matched at 2 modes + 1
    points per particle; a free tilt T makes the moment of the contact-line force balance
    the tilted hole, oint x dh/dn ds = pi a b T.  The energy is
    gamma sum_k [-(1/2) oint h dh/dxi d eta + (1/2) pi a b (T_k)^2] less gamma pi H_k^2 each
    (the small-slope energy of free particles, as in :mod:`capsym.pair`).  Returns
    (energy, estimate), the estimate the change from ``modes // 2`` modes.

    Examples
    --------
    >>> e, err = collocation_energy(12.0, a=2.0, b=1.0, H1=0.1, H2=0.1, alpha1=0.0, alpha2=0.0)
    >>> series = pair_energy(12.0, a=2.0, b=1.0, H1=0.1, H2=0.1, alpha1=0.0, alpha2=0.0)
    >>> bool(abs(e / series - 1) < 1e-3)   # the series to O(r12^-8); its error is O(r12^-10)
    True
    """
    for name, v in (("r12", r12), ("a", a), ("b", b), ("gamma", gamma)):
        _POSITIVE.validate(name, float(v), False)
    _shape(float(a), float(b), False)
    if float(r12) <= 2 * float(a):
        raise ValueError("r12 must exceed 2a")
    fine = _collocate(float(r12), float(a), float(b), float(H1), float(H2), alpha1, alpha2, gamma, modes)
    coarse = _collocate(
        float(r12), float(a), float(b), float(H1), float(H2), alpha1, alpha2, gamma, modes // 2
    )
    return fine, abs(fine - coarse)


def _collocate(r12, a, b, H1, H2, alpha1, alpha2, gamma, M):
    n = 2 * M + 1
    eta = 2 * math.pi * np.arange(n) / n
    centres = (0.0 + 0j, r12 + 0j)
    angles = (float(alpha1), float(alpha2))
    heights = (H1, H2)
    c = math.sqrt((a - b) * (a + b))
    xi0 = math.atanh(b / a) if b < a else math.inf
    # boundary points of each ellipse, parametrised by its own elliptic angle
    local = a * np.cos(eta) + 1j * b * np.sin(eta)
    points = [centres[k] + local * np.exp(1j * angles[k]) for k in range(2)]
    # d z / d xi on the contact line: e^{i angle} c sinh(xi0 + i eta) = e^{i angle}(b cos + i a sin)
    dz_dxi = [(b * np.cos(eta) + 1j * a * np.sin(eta)) * np.exp(1j * angles[k]) for k in range(2)]
    del xi0, c
    size = 2 * (2 * M + 3)
    value_rows = [np.zeros((n, size)) for _ in range(2)]  # h at the points of body k per unknown
    flux_rows = [np.zeros((n, size)) for _ in range(2)]  # dh/dxi there
    for j in range(2):  # the field of body j
        base = j * (2 * M + 3)
        for k in range(2):  # at the points of body k
            s, ds = _exterior_powers(points[k], centres[j], angles[j], a, b)
            power = np.ones_like(s)
            for mm in range(1, M + 1):
                power = power * s
                grad = -mm * power * ds  # d/dz of s^m
                for col, coefficient in ((base + 2 * (mm - 1), 1.0), (base + 2 * (mm - 1) + 1, 1j)):
                    # unknown d_m = d_r + i d_i: Re[(d_r + i d_i) s^m]
                    value_rows[k][:, col] = (coefficient * power).real
                    flux_rows[k][:, col] = (coefficient * grad * dz_dxi[k]).real
        # heave and tilts of body j act on its own contact line only
        rel = points[j] - centres[j]
        value_rows[j][:, base + 2 * M] = -1.0
        value_rows[j][:, base + 2 * M + 1] = -rel.real
        value_rows[j][:, base + 2 * M + 2] = -rel.imag
    rows, rhs = [], []
    for k in range(2):
        rows.append(value_rows[k])
        rhs.append(heights[k] * np.cos(2 * eta))
        rel = points[k] - centres[k]
        # free tilt: the moment of the contact-line force balances the tilted hole's area,
        # oint x' dh/dn ds = pi a b T_x (and y): the stationarity of the energy below
        base = k * (2 * M + 3)
        for i, arm in enumerate((rel.real, rel.imag)):
            row = (arm[:, None] * flux_rows[k]).sum(axis=0, keepdims=True) * (2 * math.pi / n)
            row[0, base + 2 * M + 1 + i] -= math.pi * a * b
            rows.append(row)
            rhs.append(np.zeros(1))
    matrix, vector = np.vstack(rows), np.concatenate(rhs)
    solution = np.linalg.solve(matrix, vector)
    total = 0.0
    for k in range(2):
        h = value_rows[k] @ solution
        rel = points[k] - centres[k]
        base = k * (2 * M + 3)
        h = (
            h
            + solution[base + 2 * M]
            + solution[base + 2 * M + 1] * rel.real
            + solution[base + 2 * M + 2] * rel.imag
        )
        flux = flux_rows[k] @ solution
        tilt2 = solution[base + 2 * M + 1] ** 2 + solution[base + 2 * M + 2] ** 2
        total += -0.5 * gamma * (h * flux).sum() * (2 * math.pi / n) + 0.5 * gamma * math.pi * a * b * tilt2
    return total - gamma * math.pi * (H1**2 + H2**2)
