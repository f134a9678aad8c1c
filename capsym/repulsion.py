"""Near-field repulsion: two walls with pinned sinusoidal contact lines, and the gap it sets.

The model of the review's section "Near-field repulsion": two parallel vertical walls at
separation ``d`` (the facing end faces of two particles), the interface between them pinned
at h = A1 cos(k y) on wall 1 and h = A2 cos(k2 y + phase) on wall 2.  With gravity the
small-slope interface obeys (laplacian - 1/lc^2) h = 0; each mode decays across the strip at
q = sqrt(k^2 + 1/lc^2).  The energy is gamma/2 times the integral over the strip of
(grad h)^2 + h^2/lc^2 (surface and gravity; the second term is zero for ``lc = inf``),
averaged along the walls, so it is an energy per unit wall length.

- Matched wavenumbers (``k2`` None or equal to ``k``): the modes of the two walls
  interfere, E = (gamma q / 4) [(A1^2 + A2^2) coth(qd) - 2 A1 A2 cos(phase) / sinh(qd)].
  Identical lines in phase attract at every separation; lines that differ only in amplitude
  or by a phase under pi/2 attract far away and repel inside q d* = arccosh((A1^2 + A2^2) /
  (2 A1 A2 cos phase)).
- Mismatched wavenumbers (``k2 != k``): the cross term averages out along walls long
  compared with 1/abs(k - k2), E = (gamma/4) [A1^2 q1 coth(q1 d) + A2^2 q2 coth(q2 d)], and
  the walls repel at every separation.

Units: any consistent set: lengths (d, A, 1/k, lc) in L, gamma in energy/L^2; energies per
unit wall length come in energy/L, forces per unit length in energy/L^2.  Phases in radians.
Every form is evaluated exponentially scaled (expm1, e^{-qd}): no cancellation as
q d -> 0 and no overflow as q d -> oo; from q d = 1e-8 to 1e3 the energy is within a few
ulps of mpmath at 50 digits (``capsym bench repulsion``).

References
----------
The review's section "Near-field repulsion" (Figs. 21, 22); results ``repulsion.*`` of
``capsym check``.
"""

from __future__ import annotations

import math

import numpy as np

from capsym._numeric import Arg

__all__ = ["equilibrium_gap", "wall_energy", "wall_force", "wall_interaction"]

_POSITIVE = Arg(0.0, lo_open=True)
_REAL = Arg()


def _gravity(lc, mp: bool):
    """lc > 0, math.inf allowed (no gravity); returns 1/lc^2."""
    if mp:
        import mpmath

        array = np.vectorize(mpmath.mpf, otypes=[object])(np.asarray(lc, dtype=object))
        good = np.vectorize(lambda x: x > 0 and not mpmath.isnan(x), otypes=[bool])(array)
        inverse = np.vectorize(lambda x: 1 / x**2, otypes=[object])(array) if good.all() else None
    else:
        array = np.asarray(lc, dtype=np.float64)
        good = array > 0  # False for NaN
        with np.errstate(divide="ignore"):
            inverse = 1.0 / array**2
    if not np.all(good):
        first = array.flat[int(np.flatnonzero(~np.asarray(good))[0])]
        raise ValueError(f"lc must be a number > 0 (math.inf for no gravity); got {first}")
    return inverse


def _validated(d, k, A1, A2, phase, gamma, lc, k2, mp):
    values = {
        "d": _POSITIVE.validate("d", d, mp),
        "k": _POSITIVE.validate("k", k, mp),
        "A1": _REAL.validate("A1", A1, mp),
        "A2": _REAL.validate("A2", A2, mp),
        "phase": _REAL.validate("phase", phase, mp),
        "gamma": _POSITIVE.validate("gamma", gamma, mp),
        "inverse_lc2": _gravity(lc, mp),
    }
    values["k2"] = values["k"] if k2 is None else _POSITIVE.validate("k2", k2, mp)
    return values


def _float(kind: str, v: dict) -> np.ndarray:
    from capsym._generated import repulsion as g

    d, k, k2, A1, A2, gamma = v["d"], v["k"], v["k2"], v["A1"], v["A2"], v["gamma"]
    q1 = np.sqrt(k * k + v["inverse_lc2"])
    q2 = np.sqrt(k2 * k2 + v["inverse_lc2"])
    same = A1 * A2 >= 0
    # amplitudes of opposite sign: h2 -> -h2 and phase -> phase + pi, so that the mismatch
    # (A1 - A2)^2 + 4 A1 A2 s^2 stays a sum of terms that are never negative
    s = np.where(same, np.sin(v["phase"] / 2), np.cos(v["phase"] / 2))
    c = np.where(same, 1.0, -1.0) * np.cos(v["phase"])
    B2 = np.where(same, A2, -A2)
    with np.errstate(over="ignore", under="ignore", invalid="ignore", divide="ignore"):
        if kind == "interaction":
            near = g.interaction_matched_near(d, q1, A1, B2, s, c, gamma)
            far = g.interaction_matched_far(d, q1, A1, B2, s, c, gamma)
            matched = np.where(q1 * d < 1, near, far)
        else:
            matched = getattr(g, f"{kind}_matched")(d, q1, A1, B2, s, c, gamma)
        if np.all(k2 == k):
            out = matched
        else:
            mismatched = getattr(g, f"{kind}_mismatched")(d, q1, q2, A1, A2, gamma)
            out = np.where(k2 == k, matched, mismatched)
    out = np.asarray(out, dtype=np.float64)
    return out[()] if out.ndim == 0 else out


def _mp(kind: str, v: dict, dps: int):
    import mpmath

    from capsym._generated import repulsion_mp as g

    names = ("d", "k", "k2", "A1", "A2", "phase", "gamma", "inverse_lc2")
    arrays = np.broadcast_arrays(*(np.asarray(v[n], dtype=object) for n in names))
    out = np.empty(arrays[0].shape, dtype=object)
    with mpmath.workdps(dps):
        for index in np.ndindex(out.shape):
            d, k, k2, A1, A2, phase, gamma, inv = (mpmath.mpf(a[index]) for a in arrays)
            q1, q2 = mpmath.sqrt(k**2 + inv), mpmath.sqrt(k2**2 + inv)
            if k2 == k:
                same = A1 * A2 >= 0
                s = mpmath.sin(phase / 2) if same else mpmath.cos(phase / 2)
                c = mpmath.cos(phase) if same else -mpmath.cos(phase)
                B2 = A2 if same else -A2
                name = f"{kind}_matched" if kind != "interaction" else "interaction_matched_near"
                out[index] = getattr(g, f"{name}_mp")(d, q1, A1, B2, s, c, gamma)
            else:
                out[index] = getattr(g, f"{kind}_mismatched_mp")(d, q1, q2, A1, A2, gamma)
    return out[()] if out.ndim == 0 else out


def _evaluate(kind, d, k, A1, A2, phase, gamma, lc, k2, dps):
    mp = dps is not None
    if mp and (not isinstance(dps, int) or dps < 1):
        raise ValueError(f"dps must be a positive integer number of digits; got {dps!r}")
    values = _validated(d, k, A1, A2, phase, gamma, lc, k2, mp)
    return _mp(kind, values, dps) if mp else _float(kind, values)


def wall_energy(d, *, k, A1, A2, phase=0.0, gamma=1.0, lc=math.inf, k2=None, dps=None):
    """Energy per unit wall length of the interface between two walls at separation ``d``.

    gamma/2 times the wall-length average of the integral over the strip of
    (grad h)^2 + h^2/lc^2, the contact lines pinned at A1 cos(k y) and A2 cos(k2 y + phase).

    Parameters
    ----------
    d : array_like
        Separation of the walls, > 0 (length).
    k : array_like
        Wavenumber of wall 1's contact line, > 0 (1/length).
    A1, A2 : array_like
        Amplitudes of the two contact lines (length, any sign).
    phase : array_like
        Phase of wall 2's contact line (radians); only matters for matched wavenumbers.
    gamma : array_like
        Interfacial tension, > 0 (energy/length^2).
    lc : array_like
        Capillary length, > 0; ``math.inf`` (default) for no gravity.
    k2 : array_like, optional
        Wavenumber of wall 2's contact line, > 0; None (default) for ``k2 = k``.  Where
        ``k2 != k`` the cross term is taken as averaged out (walls long compared with
        1/abs(k - k2)).
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        Energy per unit wall length (energy/length).

    Examples
    --------
    >>> import math
    >>> e = wall_energy(0.5, k=2.0, A1=0.1, A2=0.1)       # identical lines: (gamma k A^2 / 2) tanh(kd/2)
    >>> math.isclose(e, 2.0 * 0.1**2 / 2 * math.tanh(0.5))
    True
    >>> far = wall_energy(50.0, k=2.0, A1=0.1, A2=0.05, k2=3.0)   # each wall's own mode
    >>> math.isclose(far, (0.1**2 * 2.0 + 0.05**2 * 3.0) / 4)
    True
    """
    return _evaluate("energy", d, k, A1, A2, phase, gamma, lc, k2, dps)


def wall_interaction(d, *, k, A1, A2, phase=0.0, gamma=1.0, lc=math.inf, k2=None, dps=None):
    """The part of :func:`wall_energy` that depends on ``d``: E(d) - E(oo), per unit length.

    Negative where the walls have gained energy by approaching.  Same parameters as
    :func:`wall_energy`.  For matched wavenumbers it is evaluated in the form that does not
    cancel on each side of q d = 1.

    Examples
    --------
    >>> import math
    >>> e = wall_interaction(1.0, k=1.0, A1=1.0, A2=1.0)    # identical: -gamma k A^2 / (e^{kd} + 1)
    >>> math.isclose(e, -1.0 / (math.e + 1))
    True
    """
    return _evaluate("interaction", d, k, A1, A2, phase, gamma, lc, k2, dps)


def wall_force(d, *, k, A1, A2, phase=0.0, gamma=1.0, lc=math.inf, k2=None, dps=None):
    """Force per unit wall length between the walls, -dE/dd: positive when they repel.

    Same parameters as :func:`wall_energy`; returns energy/length^2.  For matched
    wavenumbers F = (gamma q^2 / 4) [D / sinh^2(qd) - A1 A2 cos(phase) / cosh^2(qd/2)],
    D = A1^2 + A2^2 - 2 A1 A2 cos(phase) >= 0; for mismatched ones a sum of positive terms.

    Examples
    --------
    >>> import math
    >>> f = wall_force(1.0, k=1.0, A1=1.0, A2=1.0)          # identical lines attract
    >>> math.isclose(f, -1.0 / (4 * math.cosh(0.5) ** 2))
    True
    >>> bool(wall_force(1.0, k=1.0, A1=1.0, A2=1.0, k2=1.5) > 0)   # different wavelengths repel
    True
    """
    return _evaluate("force", d, k, A1, A2, phase, gamma, lc, k2, dps)


def equilibrium_gap(
    *,
    k,
    A1,
    A2,
    width,
    a,
    h1,
    h2,
    offset,
    phase=0.0,
    gamma=1.0,
    lc=math.inf,
    k2=None,
    error=False,
):
    """The gap at which the walls' repulsion balances a far-field quadrupolar attraction.

    Model (result ``repulsion.balance``): two particles end to end, mirror symmetric, with
    quadrupoles h1, h2 at contact-line radius ``a`` attracting as -C / r12^4,
    C = 12 pi gamma a^4 h1 h2 (the method of reflections), r12 = d + ``offset``; their
    facing end faces, of length ``width``, are the walls.  The energies add, so the total
    force is width * F_wall(d) - 4 C / (d + offset)^5.  Assumes the wall model holds across
    the faces (width >> 1/q), the far-field attraction down to contact, and drag-free
    statics.  The gap returned is the largest at which the total force falls through zero
    as d grows: the stable gap a pair approaching from afar stops at.  Where the walls never
    repel enough (identical lines in phase), it is 0: the particles come into contact.

    It is found by scanning q d from 1e-9 to 800 on a logarithmic grid and refining the
    outermost sign change with Brent's method.  Limits (results ``repulsion.gap_contact``
    and ``repulsion.gap_far``): d = sqrt(gamma W D r0^5 / (16 C)) when q d << 1, and
    d = ln(gamma W A1^2 q1^2 r0^5 / (4 C)) / (2 q1) when q1 d >> 1 (mismatched, q1 < q2).

    Parameters
    ----------
    k, A1, A2, phase, gamma, lc, k2
        As for :func:`wall_energy`.
    width : array_like
        Length of the facing walls, > 0.
    a : array_like
        Contact-line radius of the quadrupoles, > 0.
    h1, h2 : array_like
        Quadrupole amplitudes, h1 h2 > 0 (an attraction).
    offset : array_like
        Centre-to-centre distance at contact (r12 = d + offset), > 0.
    error : bool
        Also return an estimate of the error of the gap: the root finder's tolerance plus
        the rounding of the force near the root divided by its slope.

    Returns
    -------
    float or ndarray (and its error estimate with ``error=True``)

    Examples
    --------
    >>> gap = equilibrium_gap(k=1.0, A1=0.1, A2=0.1, k2=1.5, width=20.0, a=5.0, h1=0.5, h2=0.5, offset=20.0)
    >>> round(float(gap), 4)
    2.0359
    """
    from scipy.optimize import brentq

    p = {
        "width": _POSITIVE.validate("width", width, False),
        "a": _POSITIVE.validate("a", a, False),
        "h1": _REAL.validate("h1", h1, False),
        "h2": _REAL.validate("h2", h2, False),
        "offset": _POSITIVE.validate("offset", offset, False),
    }
    if np.any(p["h1"] * p["h2"] <= 0):
        raise ValueError("h1 * h2 must be > 0: the far-field quadrupoles must attract")
    v = _validated(1.0, k, A1, A2, phase, gamma, lc, k2, False)
    names = ("k", "k2", "A1", "A2", "phase", "gamma", "inverse_lc2", "width", "a", "h1", "h2", "offset")
    arrays = np.broadcast_arrays(*(np.asarray({**v, **p}[n], dtype=np.float64) for n in names))
    gaps = np.empty(arrays[0].shape)
    errors = np.empty(arrays[0].shape)
    for index in np.ndindex(gaps.shape):
        kk, kk2, a1, a2, ph, gam, inv, w, rad, c1, c2, r0 = (float(x[index]) for x in arrays)
        C = 12 * math.pi * gam * rad**4 * c1 * c2
        kw = {"k": kk, "A1": a1, "A2": a2, "phase": ph, "gamma": gam, "lc": inv**-0.5 if inv else math.inf}
        if kk2 != kk:
            kw["k2"] = kk2

        def total(dd, kw=kw, w=w, C=C, r0=r0):
            return w * float(wall_force(float(dd), **kw)) - 4 * C / (dd + r0) ** 5

        rate = min(math.sqrt(kk**2 + inv), math.sqrt(kk2**2 + inv))
        grid = np.geomspace(1e-9, 800.0, 600) / rate
        values = np.array([total(x) for x in grid])
        change = np.flatnonzero((values[:-1] > 0) & (values[1:] <= 0))
        if change.size == 0:
            gaps[index], errors[index] = 0.0, 0.0
            continue
        i = int(change[-1])
        root = brentq(total, grid[i], grid[i + 1], xtol=1e-300, rtol=4 * np.finfo(float).eps)
        h = 1e-6 * root
        slope = (total(root + h) - total(root - h)) / (2 * h)
        scale = w * abs(float(wall_force(root, **kw))) + 4 * C / (root + r0) ** 5
        gaps[index] = root
        errors[index] = 8 * np.finfo(float).eps * root + 4 * np.finfo(float).eps * scale / abs(slope)
    gaps_out = gaps[()] if gaps.ndim == 0 else gaps
    errors_out = errors[()] if errors.ndim == 0 else errors
    return (gaps_out, errors_out) if error else gaps_out


# -- speed against error (``capsym bench repulsion``) ------------------------------------------

_BENCH_CASES = (
    ("identical lines", {"k": 1.0, "A1": 1.0, "A2": 1.0}),
    ("A2 = 0.7 A1", {"k": 1.0, "A1": 1.0, "A2": 0.7}),
    ("phase pi/2", {"k": 1.0, "A1": 1.0, "A2": 0.5, "phase": math.pi / 2}),
    ("opposite signs", {"k": 1.0, "A1": 1.0, "A2": -1.0, "phase": math.pi}),
    ("k2 = 1.7 k", {"k": 1.0, "A1": 1.0, "A2": 0.6, "k2": 1.7}),
    ("gravity, lc = 2/k", {"k": 1.0, "A1": 0.4, "A2": 0.5, "phase": 0.4, "lc": 2.0}),
)


def _plain(kind, d, k, A1, A2, phase=0.0, gamma=1.0, lc=math.inf, k2=None):
    """The plain coth and 1/sinh forms in mpmath, with digits enough for coth x - 1, and the
    size of their terms (the scale of a result that changes sign)."""
    import mpmath

    x_max = d * math.hypot(max(k, k2 or k), 0 if lc == math.inf else 1 / lc)
    with mpmath.workdps(50 + int(x_max)):
        d, k, A1, A2, phase, gamma = map(mpmath.mpf, (d, k, A1, A2, phase, gamma))
        inv = 0 if lc == math.inf else 1 / mpmath.mpf(lc) ** 2
        q1 = mpmath.sqrt(k**2 + inv)
        if k2 is None or k2 == k:
            x, S, P = q1 * d, A1**2 + A2**2, 2 * A1 * A2 * mpmath.cos(phase)
            terms = {
                "energy": (S * q1 * mpmath.coth(x) / 4, -P * q1 / mpmath.sinh(x) / 4),
                "interaction": (S * q1 * (mpmath.coth(x) - 1) / 4, -P * q1 / mpmath.sinh(x) / 4),
                "force": (
                    q1**2 * (S - P) / mpmath.sinh(x) ** 2 / 4,
                    -(q1**2) * P * mpmath.tanh(x / 2) / mpmath.sinh(x) / 4,
                ),
            }[kind]
        else:
            q2 = mpmath.sqrt(mpmath.mpf(k2) ** 2 + inv)
            pairs = ((A1, q1), (A2, q2))
            terms = {
                "energy": tuple(A**2 * q * mpmath.coth(q * d) / 4 for A, q in pairs),
                "interaction": tuple(A**2 * q * (mpmath.coth(q * d) - 1) / 4 for A, q in pairs),
                "force": tuple(A**2 * q**2 / mpmath.sinh(q * d) ** 2 / 4 for A, q in pairs),
            }[kind]
        return gamma * sum(terms), gamma * sum(abs(t) for t in terms)


def bench(points: int = 10**5) -> str:
    """Time per point and the largest error in ulps against mpmath (plain forms, 50 digits and
    more) over q d from 1e-8 to 1e3; for the force and the d-dependent energy, which change
    sign, in ulps of the size of their terms."""
    import time

    import mpmath

    functions = {"energy": wall_energy, "interaction": wall_interaction, "force": wall_force}
    kd = np.geomspace(1e-8, 1e3, points)
    sample = np.geomspace(1e-8, 1e3, 111)
    rows = []
    for label, kw in _BENCH_CASES:
        cells = [label]
        for kind, fn in functions.items():
            best = min(_time(lambda fn=fn, kw=kw: fn(kd, **kw), time) for _ in range(3))
            got = fn(sample, **kw)
            worst = worst_scaled = 0.0
            rate = math.hypot(max(kw["k"], kw.get("k2") or 0.0), 1 / kw.get("lc", math.inf))
            for x, g in zip(sample, got, strict=True):
                value, size = _plain(kind, float(x), **kw)
                scale = float(abs(value) if kind == "energy" else size)
                if scale < 1e-300:
                    continue
                ulps = float(abs(mpmath.mpf(float(g)) - value)) / float(np.spacing(scale))
                worst = max(worst, ulps)
                worst_scaled = max(worst_scaled, ulps / (1 + rate * x))
            cells.append(f"{best / points * 1e9:.0f} ns, {worst:.1f} ({worst_scaled:.1f})")
        rows.append(cells)
    header = "| contact lines | energy | interaction | force |\n|---|---|---|---|\n"
    table = header + "\n".join("| " + " | ".join(r) + " |" for r in rows)
    gap = {
        "k": 1.0,
        "A1": 0.1,
        "A2": 0.1,
        "k2": 1.5,
        "width": 20.0,
        "a": 5.0,
        "h1": 0.5,
        "h2": 0.5,
        "offset": 20.0,
    }
    seconds = min(_time(lambda: equilibrium_gap(**gap), time) for _ in range(3))
    value, err = equilibrium_gap(**gap, error=True)
    return (
        f"{table}\n\nEach cell: time per point ({points} separations in one call), then the largest error in "
        "ulps against mpmath over 111 separations, and in brackets that error divided by 1 + q d (rounding "
        "q d once moves e^{-qd} by q d ulps; without gravity and with k2 = None q = k exactly).\n\n"
        f"`equilibrium_gap` (k2 = 1.5 k): {seconds * 1e3:.1f} ms per gap, d = {value:.6f}, "
        f"estimated error {err:.1e}."
    )


def _time(fn, time) -> float:
    start = time.perf_counter()
    fn()
    return time.perf_counter() - start
