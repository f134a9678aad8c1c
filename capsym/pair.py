"""Two particles with pinned quadrupoles on a planar interface: energy, force and torque.

Particles of contact-line radius ``a`` at centre distance ``r12``, with quadrupole
amplitudes ``h1``, ``h2`` and orientations ``alpha1``, ``alpha2`` measured from the line of
centres (from particle 1 to particle 2, counter-clockwise, both from the same axis):
particle j's contact line carries h_j cos 2(phi_j - alpha_j), phi_j its polar angle about
its own centre from that axis.  Units: lengths in L, gamma in energy/L^2, energies in that
energy unit, forces in energy/L, torques in energy; angles in radians.

Methods (``method=``):

``"free"`` (default)
    The exact solution for free particles: each contact line may also shift and tilt, the
    tilts minimise the energy and neither particle carries a net vertical force
    (``capsym.bipolar``).  This is the problem the method of reflections approximates.
``"paper"``
    The exact solution of the boundary-value problem as the review prints it (pinned
    contact lines carrying the printed dipole terms; a bounded solution with a net force
    allowed).  See the errata for where it departs from free particles.
``"reflections"``
    The far-field series of the method of reflections, -12 pi gamma a^4 h1 h2
    cos 2(alpha1 + alpha2) / r12^4 at ``order=4`` (the paper's result); higher orders, to
    26, the exact asymptotic series of free particles in a / r12.

References
----------
The review's section "Pair interaction on planar interfaces", subsections "Method of
reflections" (results ``reflections.*``) and "Exact solution in bipolar coordinate"
(results ``bipolar.*``).
"""

from __future__ import annotations

import math

import numpy as np

from capsym._numeric import ANGLE, ANGLE_MAX, Arg, broadcast_shape, evaluate, finite, shapes_named

__all__ = ["MIN_GAP", "energy", "force", "reflections_energy", "solve", "torque"]

#: the smallest gap (r12 - 2a) / a the exact methods accept.  The mode count grows as
#: ln(1/tol) / (4 sqrt(gap)): 16,384 modes (about 5 ms) at this gap, and without bound below
#: it.  The free energy tends to a finite contact value as E0 + c sqrt(gap), c set by the
#: mismatch of the contact lines' heights where they nearly touch: from this gap to contact
#: it changes by 5e-6 to 1.4e-2 of itself in the cases measured (h2/h1 = 1, -1, 0.7, 0.1).
#: The small-slope model itself needs the gap large against that mismatch / a, so it is
#: outside its validity nearer contact than that anyway.  The printed problem's energy
#: grows as 1 / sqrt(gap).
MIN_GAP = 1e-6
#: the largest r12 / a of method "paper" (the free method's far-field series has no limit)
MAX_PAPER = 1e100

_METHODS = ("free", "paper", "reflections")
_EPS = np.finfo(float).eps
_STEP = 1e-30  # complex step: relative to r12, and in radians for the orientations

_DERIVED_ORDERS = 26  # the exact far-field series (bipolar.far_field_*): capsym.bipolar.SERIES_ORDER


@shapes_named
def reflections_energy(r12, *, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma=1.0, order=4, dps=None):
    """Pair energy of free particles in the far field, as a series in a/r12 to (a/r12)^order.

    To order 4 (the method of reflections, the paper's result):
    -12 pi gamma a^4 h1 h2 cos 2(alpha1 + alpha2) / r12^4.  Lower orders vanish: the
    neighbour's field adds a constant and a tilt at each particle, which free particles
    absorb by shifting and tilting.  Higher orders are the exact asymptotic series of the
    free-particle solution (results ``bipolar.far_field_self`` and ``bipolar.far_field_pair``):

        Delta E / (pi gamma) = (h1^2 + h2^2) (18 e^8 + 48 e^10 + 100 e^12 + ...)
                               + h1 h2 cos 2(alpha1 + alpha2) (-12 e^4 - 108 e^12 - ...),

    e = a / r12, with exact integer coefficients to e^26.

    Parameters
    ----------
    r12 : array_like
        Centre distance, > 2a (the particles may not overlap).
    a : array_like
        Contact-line radius, > 0.
    h1, h2 : array_like
        Quadrupole amplitudes (length).
    alpha1, alpha2 : array_like
        Orientations from the line of centres (radians).
    gamma : array_like
        Interfacial tension, > 0.
    order : int
        Highest power of a/r12 kept, 0 to 26.
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        The interaction energy.  At order 4 its relative error is O((a/r12)^4) when
        cos 2(alpha1 + alpha2) is not small (the next term is 18 pi gamma (h1^2 + h2^2)
        (a/r12)^8); the series converges for r12 > 2a, slowly near contact.

    Examples
    --------
    >>> import math
    >>> e = reflections_energy(10.0, a=1.0, h1=0.1, h2=0.1)
    >>> math.isclose(e, -12 * math.pi * 0.01 / 10**4)
    True
    >>> e8 = reflections_energy(10.0, a=1.0, h1=0.1, h2=0.1, order=8)
    >>> math.isclose(e8 - e, 18 * math.pi * 0.02 / 10**8)
    True
    """
    if isinstance(order, bool) or not isinstance(order, int | np.integer) or order < 0:
        raise ValueError(f"order must be a non-negative integer; got {order!r}")
    if order > _DERIVED_ORDERS:
        raise ValueError(
            f"order must be <= {_DERIVED_ORDERS}: the series is derived to (a/r12)^{_DERIVED_ORDERS}"
        )
    a_arr = Arg(0.0, lo_open=True).validate("a", a, dps is not None)
    r = Arg(0.0, lo_open=True).validate("r12", r12, dps is not None)
    if np.any(r <= 2 * a_arr):
        raise ValueError("r12 must exceed 2a: the particles overlap")
    args = {
        "r12": (r12, Arg(0.0, lo_open=True)),
        "a": (a, Arg(0.0, lo_open=True)),
        "h1": (h1, Arg()),
        "h2": (h2, Arg()),
        "alpha1": (alpha1, ANGLE),
        "alpha2": (alpha2, ANGLE),
        "gamma": (gamma, Arg(0.0, lo_open=True)),
    }
    energy = evaluate("reflections", "pair_energy_order4", args, dps)
    if order < 4:
        return 0 * energy
    if order == 4:
        return energy
    out = _series(order, **{k: v for k, (v, _) in args.items()}, dps=dps)
    return (
        out if dps is not None else finite("pair.reflections_energy", out, {"r12": r12, "h1": h1, "h2": h2})
    )


def _series(order, *, r12, a, h1, h2, alpha1, alpha2, gamma, dps):
    """The far-field series to (a/r12)^order, in float64 or at dps digits."""
    if dps is None:
        from capsym import bipolar

        # arrays (the arguments may be lists); complex ones pass through for the complex steps
        r12, a, h1, h2, alpha1, alpha2, gamma = (
            np.asarray(v) for v in (r12, a, h1, h2, alpha1, alpha2, gamma)
        )
        out = gamma * bipolar.far_field(r12, a, h1, h2, alpha1, alpha2, order)[0]
        return out[()] if np.ndim(out) == 0 else out
    import mpmath

    from capsym._generated import bipolar_mp as generated_mp

    with mpmath.workdps(dps):
        self_c, pair_c = (
            generated_mp.far_field_self_coefficients_mp(),
            generated_mp.far_field_pair_coefficients_mp(),
        )
        arrays = np.broadcast_arrays(
            *(np.asarray(x, dtype=object) for x in (r12, a, h1, h2, alpha1, alpha2, gamma))
        )
        out = np.empty(arrays[0].shape, dtype=object)
        for index in np.ndindex(out.shape):
            r, aa, x1, x2, b1, b2, g = (mpmath.mpf(x[index]) for x in arrays)
            eps = aa / r
            r_sum = sum(self_c[k] * eps**k for k in range(order + 1))
            p_sum = sum(pair_c[k] * eps**k for k in range(order + 1))
            out[index] = g * ((x1**2 + x2**2) * r_sum + x1 * x2 * mpmath.cos(2 * (b1 + b2)) * p_sum)
        return out[()] if out.ndim == 0 else out


def _validated(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol):
    if method not in _METHODS:
        raise ValueError(f"method must be one of {', '.join(map(repr, _METHODS))}; got {method!r}")
    if isinstance(tol, bool) or not isinstance(tol, float | int) or not 1e-15 <= tol < 1:
        raise ValueError(f"tol must be a number in [1e-15, 1); got {tol!r}")
    point = (r12, a, h1, h2, alpha1, alpha2, gamma)
    if (
        type(r12) is float is type(a) is type(h1) is type(h2) is type(alpha1) is type(alpha2) is type(gamma)
        and math.isfinite(r12 + a + h1 + h2 + alpha1 + alpha2 + gamma)  # else the checks below
        and a > 0
        and r12 - 2 * a >= MIN_GAP * a
        and gamma > 0
        and abs(alpha1) <= ANGLE_MAX >= abs(alpha2)
        and (method != "paper" or r12 <= MAX_PAPER * a)
    ):
        return (*point[:-1], np.float64(gamma))  # one valid point: the checks below, without arrays
    positive, real = Arg(0.0, lo_open=True), Arg()
    a = positive.validate("a", a, False)
    r12 = positive.validate("r12", r12, False)
    if np.any(r12 <= 2 * a):
        raise ValueError("r12 must exceed 2a: the particles overlap")
    if method == "paper" and np.any(r12 > MAX_PAPER * a):
        raise ValueError(
            f"r12 / a must be <= {MAX_PAPER:g} for method='paper': its series needs e^s = r12 / a in"
            " float64, and the interaction has underflowed to 0 long before"
        )
    if method != "reflections" and np.any(r12 - 2 * a < MIN_GAP * a):
        raise ValueError(
            f"the gap (r12 - 2a) / a must be >= MIN_GAP = {MIN_GAP:g} for the exact methods: below it"
            " the mode count has no bound (the energy tends to its contact value as sqrt(gap);"
            " see pair.MIN_GAP)"
        )
    values = [
        arg.validate(n, v, False)
        for n, v, arg in (
            ("h1", h1, real),
            ("h2", h2, real),
            ("alpha1", alpha1, ANGLE),
            ("alpha2", alpha2, ANGLE),
        )
    ]
    gamma = positive.validate("gamma", gamma, False)
    names = ("r12", "a", "h1", "h2", "alpha1", "alpha2", "gamma")
    broadcast_shape(dict(zip(names, (r12, a, *values, gamma), strict=True)))
    return r12, a, *values, gamma


@shapes_named
def solve(r12, *, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma=1.0, method="free", tol=1e-10):
    """The exact pair problem solved: energy, its error estimate, tilts and offsets.

    Parameters are those of :func:`energy` (``method`` "free" or "paper").  Returns a
    :class:`capsym.bipolar.PairSolution` whose ``energy`` and ``error`` are in energy
    units (gamma L^2), tilts dimensionless (slopes), offsets and heights in L.

    Examples
    --------
    >>> sol = solve(100.0, a=1.0, h1=1.0, h2=1.0)
    >>> round(float(sol.tilt1[0]) * 100.0**3, 6)  # tilt = the neighbour's slope 2 h2 a^2 / r12^3
    2.0
    """
    from capsym import bipolar

    if method == "reflections":
        raise ValueError('solve needs an exact method, "free" or "paper"')
    r12, a, h1, h2, alpha1, alpha2, gamma = _validated(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol)
    sol = bipolar.solve(r12, a, h1, h2, alpha1, alpha2, free=method == "free", tol=tol)
    g = np.broadcast_to(gamma, np.shape(sol.energy))
    point = {"r12": r12, "h1": h1, "h2": h2, "gamma": gamma}
    with np.errstate(all="ignore"):
        energy, error = g * sol.energy, g * sol.error
    for name in ("tilt1", "tilt2", "offset1", "offset2", "height_at_infinity", "force_balance"):
        finite(f"pair.solve's {name}", getattr(sol, name), point)
    energy, error = finite("pair.solve's energy", energy, point), finite("pair.solve's error", error, point)
    return bipolar.PairSolution(**{**vars(sol), "energy": energy, "error": error})


def _interaction(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol, order=4, bound=True):
    from capsym import bipolar

    try:
        if method != "reflections":
            e, err, modes = bipolar.interaction(
                r12, a, h1, h2, alpha1, alpha2, free=method == "free", tol=tol
            )
            return gamma * e, gamma * err, modes
        return _interaction_unguarded(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol, order, bound)
    except (OverflowError, ZeroDivisionError) as err:  # Python floats overflow by raising
        point = {"r12": r12, "h1": h1, "h2": h2, "gamma": gamma}
        finite("the pair interaction", np.nan, point)  # raises, naming the point
        raise AssertionError("unreachable") from err


def _interaction_unguarded(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol, order, bound):
    from capsym import bipolar

    if method == "reflections":
        if (
            isinstance(order, bool)
            or not isinstance(order, int | np.integer)
            or not 4 <= order <= _DERIVED_ORDERS
        ):
            raise ValueError(f"order must be an integer from 4 to {_DERIVED_ORDERS}; got {order!r}")
        e, err = bipolar.far_field(r12, a, h1, h2, alpha1, alpha2, order)
        if bound:
            if np.any(np.real(r12) - 2 * np.asarray(a) < MIN_GAP * np.asarray(a)):
                raise ValueError(
                    f"the error of the reflections is measured against the exact solution, which needs"
                    f" the gap (r12 - 2a) / a >= MIN_GAP = {MIN_GAP:g}"
                )
            # The truncation error is measured against the exact free solution, not
            # estimated from the neglected terms: near contact those terms fall so slowly
            # (the coefficients grow as 4^k times a power of k) that no few of them bound
            # the tail.
            exact, exact_err, _ = bipolar.interaction(r12, a, h1, h2, alpha1, alpha2, free=True, tol=tol)
            err = np.abs(e - exact) + exact_err
        return gamma * e, gamma * err, 0
    e, err, modes = bipolar.interaction(r12, a, h1, h2, alpha1, alpha2, free=method == "free", tol=tol)
    return gamma * e, gamma * err, modes


@shapes_named
def energy(
    r12, *, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma=1.0, method="free", tol=1e-10, error=False, order=4
):
    """Interaction energy Delta E = E(r12) - gamma pi (h1^2 + h2^2) of two pinned quadrupoles.

    Parameters
    ----------
    r12 : array_like
        Centre distance (L).  The exact methods need the gap (r12 - 2a) / a >= ``MIN_GAP``
        (1e-6; a ValueError below it: the mode count grows without bound as the gap
        closes, while the free energy tends to its contact value as sqrt(gap), see
        ``MIN_GAP``); "paper" also needs r12 <= ``MAX_PAPER`` a.  Far away the energy
        underflows to 0.
    a : array_like
        Contact-line radius (L), > 0.
    h1, h2 : array_like
        Quadrupole amplitudes (L), any sign; zero is allowed.
    alpha1, alpha2 : array_like
        Orientations from the line of centres (rad).
    gamma : array_like
        Interfacial tension (energy/L^2), > 0.
    method : {"free", "paper", "reflections"}
        See the module docstring.
    tol : float
        Relative tolerance of the exact methods on the interaction energy, in [1e-15, 1).
        Free particles take the far-field series where its error estimate is below
        min(``tol``, 3e-14) of the energy (from r12 ~ 7a: there the two methods agree to
        ~1e-15, so the switch leaves no step); elsewhere the number of modes follows from
        the gap and ``tol`` scaled to the interaction (``capsym.bipolar.modes``,
        ``capsym.bipolar.direct_tol``).
    error : bool
        Also return the error estimate, a bound on abs(error) (truncation plus rounding).  For
        "reflections" it is measured against the exact free solution (so it bounds the
        far-field approximation's error at every gap; it costs one exact solve).
    order : int
        For method "reflections": the highest power of a/r12 kept (4 to 26; 4 is the
        method of reflections, higher orders the exact far-field series).

    Returns
    -------
    ndarray or float (and its error estimate if ``error``)

    Raises
    ------
    TypeError
        An argument that is not a real number (None, str, bool, complex).
    ValueError
        An argument out of range (named), a gap below ``MIN_GAP``, shapes that do not
        broadcast; :class:`capsym._numeric.ResultOverflow` (a ValueError) when the energy
        is beyond float64 (amplitudes near 1e154).

    Examples
    --------
    >>> import math
    >>> e = energy(20.0, a=1.0, h1=0.1, h2=0.1)
    >>> math.isclose(e, -12 * math.pi * 0.01 / 20.0**4, rel_tol=1e-3)  # the far field
    True
    """
    args = _validated(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol)
    e, err, _ = _interaction(*args, method, tol, order, bound=error)
    if not (type(e) is float or type(e) is np.float64) or not math.isfinite(e):  # the fast path
        e = finite("pair.energy", e, {"r12": args[0], "h1": args[2], "h2": args[3], "gamma": args[6]})
    if not error:
        return e
    return e, finite("the error estimate of pair.energy", err, {"r12": args[0], "h1": args[2], "h2": args[3]})


@shapes_named
def force(r12, *, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma=1.0, method="free", tol=1e-10, order=4):
    """Force along the line of centres, -d(Delta E)/d r12 (energy/L; > 0 repels), and its error.

    Computed by a complex step in r12 through the whole solution, so there is no
    finite-difference error.  The truncated terms ~ m^3 e^{-4ms} change by 4m per unit of
    s, so the error estimate is 4 M (energy error) ds/dr12, with s = arccosh(r12 / 2a);
    where the far-field series serves, its neglected terms (a/r12)^(2k), k >= 14, change by
    2k / r12 per unit r12, and the estimate is (2 / r12)(14 + 1 / (1 - 4 (a/r12)^2)) times
    the energy's.  For "reflections" it is measured against the exact free force.
    """
    r12, a, h1, h2, alpha1, alpha2, gamma = _validated(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol)
    step = _STEP * np.asarray(r12, dtype=float)
    e, err, modes = _interaction(r12 + 1j * step, a, h1, h2, alpha1, alpha2, gamma, method, tol, order)
    f = -np.imag(e) / step
    point = {"r12": r12, "h1": h1, "h2": h2, "gamma": gamma}
    f = finite("pair.force", f, point)
    if method == "reflections":  # measured against the exact free force, as for the energy
        exact, exact_err = force(r12, a=a, h1=h1, h2=h2, alpha1=alpha1, alpha2=alpha2, gamma=gamma, tol=tol)
        return f, finite("the error estimate of pair.force", np.abs(f - exact) + exact_err, {"r12": r12})
    half = np.asarray(r12) / (2 * np.asarray(a))
    ds_dr = 1 / (2 * np.asarray(a) * np.sqrt((half - 1) * (half + 1)))
    # where the far-field series served (modes 0) its neglected terms (a/r12)^(2k), k >= 14,
    # change by 2k/r12 per unit r12: the geometric tail's sum of 2k t_k is below
    # (2/r12)(14 + 1/(1 - 4 (a/r12)^2)) times that of the t_k
    x4 = 4 * (np.asarray(a) / np.asarray(r12)) ** 2
    far = (np.asarray(modes) == 0) * (2 / np.asarray(r12)) * (_DERIVED_ORDERS // 2 + 1 + 1 / (1 - x4))
    estimate = (4 * modes * ds_dr + far) * err + 4 * _EPS * np.abs(f)
    return f, finite("the error estimate of pair.force", estimate, point)


@shapes_named
def torque(
    r12, *, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma=1.0, method="free", tol=1e-10, particle=1, order=4
):
    """Torque on particle 1 or 2 about the vertical, -d(Delta E)/d alpha_j (energy), and its error."""
    if particle not in (1, 2):
        raise ValueError(f"particle must be 1 or 2; got {particle!r}")
    r12, a, h1, h2, alpha1, alpha2, gamma = _validated(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol)
    if particle == 1:
        alpha1 = alpha1 + 1j * _STEP
    else:
        alpha2 = alpha2 + 1j * _STEP
    e, err, _ = _interaction(r12, a, h1, h2, alpha1, alpha2, gamma, method, tol, order, bound=False)
    t = finite("pair.torque", -np.imag(e) / _STEP, {"r12": r12, "h1": h1, "h2": h2, "gamma": gamma})
    if method == "reflections":  # measured against the exact free torque, as for the energy
        kw = {"a": a, "h1": h1, "h2": h2, "gamma": gamma, "tol": tol, "particle": particle}
        angles = (np.real(alpha1), np.real(alpha2))
        exact, exact_err = torque(r12, alpha1=angles[0], alpha2=angles[1], **kw)
        return t, finite("the error estimate of pair.torque", np.abs(t - exact) + exact_err, {"r12": r12})
    estimate = 2 * err + 4 * _EPS * np.abs(t)  # the data are linear in cos, sin 2 alpha_j
    return t, finite(
        "the error estimate of pair.torque", estimate, {"r12": r12, "h1": h1, "h2": h2, "gamma": gamma}
    )
