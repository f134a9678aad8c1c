"""The host interface around a circular micropost: height, curvatures, and the log approximation.

A post of radius ``Rm`` pins the interface at height ``Hm`` with slope angle ``psi`` at its
edge (the interface descends away from the post for psi > 0); a confining ring of radius
``Rring`` pins it at height 0.  The linearised Young-Laplace equation
gamma lap h = dp + drho g h gives (result ``micropost.bessel_host``)

    h = A I0(L/lc) + B K0(L/lc) - dp/(drho g),

with A, B and dp fixed by the three pinning conditions (``micropost.pinning``): for
Rm << lc the slope at the post fixes B = Rm tan(psi); the two heights then fix A and dp
(the liquid volume).  Its limit for Rm, L << lc is the printed logarithmic host
h = Hm - Rm tan(psi) ln(L/Rm) with deviatoric curvature 2 Rm tan(psi) / L^2
(``micropost.log_host``, ``micropost.log_curvature``); pass ``lc=math.inf`` for it.

The Bessel functions are evaluated scaled (scipy's ``ive``/``kve``) with the exponentials
combined before they are taken, so no intermediate overflows for any Rring/lc; the
difference I0(x) - I0(xm) is summed from its series where x is small, so the large-lc
limit keeps its digits.

Units: any consistent length unit for L, Rm, Hm, Rring, lc; curvatures in 1/length.

References
----------
The review's section "Curved interface", subsections "Interface shape" (eqs. exact_h,
app_h, Fig. 27) and "Molding of the fluid interface".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from capsym._numeric import Arg, evaluate, finite, real_array, shapes_named

__all__ = [
    "HostConstants",
    "curvature_gradient",
    "deviatoric_curvature",
    "host_constants",
    "host_height",
    "host_slope",
    "log_error",
    "log_validity",
    "mean_curvature",
]

_POSITIVE = Arg(0.0, lo_open=True)
_ANGLE = Arg(-math.pi / 2, math.pi / 2, lo_open=True, hi_open=True)


@dataclass(frozen=True)
class HostConstants:
    """The constants of the exact host, scaled so that none overflows.

    A = alpha exp(-Rring/lc), B = beta exp(Rm/lc); ``offset`` is dp/(drho g).  ``A``,
    ``B`` and ``offset`` are the unscaled values (``A`` underflows to 0 and ``offset`` may
    overflow for Rring/lc beyond ~700; the scaled ones never do).
    """

    alpha: np.ndarray
    beta: np.ndarray
    xm: np.ndarray
    xr: np.ndarray

    @property
    def A(self):
        with np.errstate(under="ignore"):
            return self.alpha * np.exp(-self.xr)

    @property
    def B(self):
        with np.errstate(over="ignore"):
            return self.beta * np.exp(self.xm)


def _special():
    from scipy import special

    return special


def _i0_minus_1(x):
    """I0(x) - 1 from its series (x < 2): no cancellation for small x."""
    q = np.asarray(x, dtype=float) ** 2 / 4
    term = np.ones_like(q)
    total = np.zeros_like(q)
    for k in range(1, 25):
        term = term * q / k**2
        total = total + term
    return total


def _di0(x, xm, xr):
    """exp(-xr) (I0(x) - I0(xm)) for xm <= x <= xr."""
    sp = _special()
    with np.errstate(under="ignore"):
        direct = sp.ive(0, x) * np.exp(x - xr) - sp.ive(0, xm) * np.exp(xm - xr)
        small = x < 2
        if np.any(small):
            xs, xms = np.where(small, x, 0.0), np.where(small, xm, 0.0)
            series = (_i0_minus_1(xs) - _i0_minus_1(xms)) * np.exp(-xr)
            direct = np.where(small, series, direct)
    return direct


def _dk0(x, xm):
    """exp(xm) (K0(x) - K0(xm))."""
    sp = _special()
    return sp.kve(0, x) * np.exp(xm - x) - sp.kve(0, xm)


def _validate(L, Rm, psi, Hm, Rring, lc, mp):
    Lv = _POSITIVE.validate("L", L, mp)
    Rmv = _POSITIVE.validate("Rm", Rm, mp)
    psiv = _ANGLE.validate("psi", psi, mp)
    Hmv = Arg().validate("Hm", Hm, mp)
    lcv = real_array("lc", lc, mp)
    if np.any(np.vectorize(lambda v: not (float(v) > 0))(lcv)):
        raise ValueError(f"lc must be > 0 (or math.inf for the logarithmic limit); got {lc!r}")
    if np.any(Lv < Rmv):
        raise ValueError("L must be >= Rm: the interface starts at the post's edge")
    log = np.all(np.vectorize(lambda v: math.isinf(float(v)))(lcv))
    if not log and np.any(np.vectorize(lambda v: math.isinf(float(v)))(lcv)):
        raise ValueError("lc must be all finite or all math.inf")
    if log:
        Rr = real_array("Rring", Rring)
        if np.any(np.isnan(Rr)) or np.any(Rr <= Rmv):
            raise ValueError("Rring must exceed Rm")
        return Lv, Rmv, psiv, Hmv, None, None
    Rrv = _POSITIVE.validate("Rring", Rring, mp)
    if np.any(Rrv <= Rmv):
        raise ValueError("Rring must exceed Rm")
    if np.any(Lv > Rrv):
        raise ValueError("L must be <= Rring: the interface ends at the ring")
    return Lv, Rmv, psiv, Hmv, Rrv, lcv


def host_constants(*, Rm, psi, Hm, Rring, lc) -> HostConstants:
    """The constants of the exact host from the pinning conditions (float64, scaled).

    h(Rm) = Hm, h'(Rm) = -tan(psi), h(Rring) = 0; solved by Cramer's rule in the scaled
    unknowns alpha = A exp(xr), beta = B exp(-xm) (xm = Rm/lc, xr = Rring/lc), whose
    coefficients are all of order one.

    Examples
    --------
    >>> c = host_constants(Rm=1.0, psi=0.3, Hm=2.0, Rring=200.0, lc=50.0)
    >>> round(float(c.B / math.tan(0.3)), 2)    # ~ Rm for Rm << lc
    1.0
    """
    _, Rm, psi, Hm, Rring, lc = _validate(Rm, Rm, psi, Hm, Rring, lc, False)
    if lc is None:
        raise ValueError("lc must be finite for the exact host's constants")
    sp = _special()
    xm, xr = Rm / lc, Rring / lc
    with np.errstate(under="ignore"):
        q = np.exp(xm - xr)
    i1m, k0m, k1m, k0r = sp.ive(1, xm), sp.kve(0, xm), sp.kve(1, xm), sp.kve(0, xr)
    di = _di0(xr, xm, xr)  # exp(-xr)(I0(xr) - I0(xm))
    dk = k0r * q - k0m  # exp(xm)(K0(xr) - K0(xm))
    slope = -np.tan(psi) * lc
    # alpha i1m q - beta k1m = -tan(psi) lc ;  alpha di + beta dk = -Hm
    det = i1m * q * dk + k1m * di
    alpha = (slope * dk - k1m * Hm) / det
    beta = (-i1m * q * Hm - di * slope) / det
    return HostConstants(np.asarray(alpha), np.asarray(beta), np.asarray(xm), np.asarray(xr))


def _mp_constants(Rm, psi, Hm, Rring, lc):
    import mpmath

    xm, xr = Rm / lc, Rring / lc
    I0m, I1m, I0r = mpmath.besseli(0, xm), mpmath.besseli(1, xm), mpmath.besseli(0, xr)
    K0m, K1m, K0r = mpmath.besselk(0, xm), mpmath.besselk(1, xm), mpmath.besselk(0, xr)
    t = mpmath.tan(psi)
    # A I1m - B K1m = -t lc ; A (I0m - I0r) + B (K0m - K0r) = Hm
    det = I1m * (K0m - K0r) + K1m * (I0m - I0r)
    A = (-t * lc * (K0m - K0r) + K1m * Hm) / det
    Bc = (I1m * Hm + t * lc * (I0m - I0r)) / det
    return A, Bc, xm


def _exact(kind, L, Rm, psi, Hm, Rring, lc, dps):
    if dps is not None:
        import mpmath

        def one(Lx, Rmx, psix, Hmx, Rrx, lcx):
            A, Bc, xm = _mp_constants(Rmx, psix, Hmx, Rrx, lcx)
            x = Lx / lcx
            bi, bk = mpmath.besseli, mpmath.besselk
            if kind == "height":
                return Hmx + A * (bi(0, x) - bi(0, xm)) + Bc * (bk(0, x) - bk(0, xm))
            if kind == "slope":
                return (A * bi(1, x) - Bc * bk(1, x)) / lcx
            if kind == "mean":
                return (A * bi(0, x) + Bc * bk(0, x)) / (2 * lcx**2)
            if kind == "deviatoric":
                return (A * bi(2, x) + Bc * bk(2, x)) / lcx**2
            return (A * (bi(1, x) + bi(3, x)) - Bc * (bk(1, x) + bk(3, x))) / (2 * lcx**3)

        with mpmath.workdps(dps):
            arrays = np.broadcast_arrays(*(np.asarray(v, dtype=object) for v in (L, Rm, psi, Hm, Rring, lc)))
            out = np.empty(arrays[0].shape, dtype=object)
            for index in np.ndindex(out.shape):
                out[index] = one(*(mpmath.mpf(a[index]) for a in arrays))
        return out[()] if out.ndim == 0 else out
    sp = _special()
    c = host_constants(Rm=Rm, psi=psi, Hm=Hm, Rring=Rring, lc=lc)
    x = L / lc
    xm, xr = c.xm, c.xr
    with np.errstate(all="ignore"):  # overflow is reported by the caller, by name
        gi, gk = np.exp(x - xr), np.exp(xm - x)
        if kind == "height":
            out = Hm + c.alpha * _di0(x, xm, xr) + c.beta * _dk0(x, xm)
        elif kind == "slope":
            out = (c.alpha * sp.ive(1, x) * gi - c.beta * sp.kve(1, x) * gk) / lc
        elif kind == "mean":
            out = (c.alpha * sp.ive(0, x) * gi + c.beta * sp.kve(0, x) * gk) / (2 * lc**2)
        elif kind == "deviatoric":
            out = (c.alpha * sp.ive(2, x) * gi + c.beta * sp.kve(2, x) * gk) / lc**2
        else:
            i13 = sp.ive(1, x) + sp.ive(3, x)
            k13 = sp.kve(1, x) + sp.kve(3, x)
            out = (c.alpha * i13 * gi - c.beta * k13 * gk) / (2 * lc**3)
    return out[()] if np.ndim(out) == 0 else out


_LOG = {"height": "host_log", "deviatoric": "dc0_log", "gradient": "gradient_log"}


def _field(kind, L, Rm, psi, Hm, Rring, lc, dps):
    Lv, Rmv, psiv, Hmv, Rrv, lcv = _validate(L, Rm, psi, Hm, Rring, lc, dps is not None)
    if lcv is None:
        if kind in ("slope", "mean"):
            with np.errstate(all="ignore"):
                value = -Rmv * np.tan(psiv) / Lv if kind == "slope" else 0.0 * Lv
            value = value[()] if np.ndim(value) == 0 else value
            return value if dps is not None else finite(f"micropost host {kind}", value, {"L": Lv, "Rm": Rmv})
        args = {"L": (L, _POSITIVE), "Rm": (Rm, _POSITIVE), "psi": (psi, _ANGLE)}
        if kind == "height":
            args["Hm"] = (Hm, Arg())
        return evaluate("micropost", _LOG[kind], args, dps)
    out = _exact(kind, Lv, Rmv, psiv, Hmv, Rrv, lcv, dps)
    return out if dps is not None else finite(f"micropost host {kind}", out, {"L": Lv, "lc": lcv})


@shapes_named
def host_height(L, *, Rm, psi, Hm, Rring, lc, dps=None):
    """Height of the host interface at distance ``L`` from the post's centre.

    Parameters
    ----------
    L : array_like
        Distance from the centre of the post, Rm <= L <= Rring.
    Rm, Rring : array_like
        Radii of the post and of the confining ring, 0 < Rm < Rring.
    psi : array_like
        Slope angle at the post's edge, in (-pi/2, pi/2) (radians).
    Hm : array_like
        Height at the post's edge above the ring's contact line.
    lc : float
        Capillary length sqrt(gamma / (drho g)); ``math.inf`` for the logarithmic limit
        (Rm, L << lc), in which ``Rring`` only sets the volume and drops out.
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Examples
    --------
    >>> import math
    >>> h = host_height(3.0, Rm=1.0, psi=0.3, Hm=2.0, Rring=100.0, lc=math.inf)
    >>> math.isclose(h, 2.0 - math.tan(0.3) * math.log(3.0))
    True
    >>> exact = host_height(3.0, Rm=1.0, psi=0.3, Hm=2.0, Rring=5000.0, lc=1000.0)
    >>> bool(abs(exact - h) < 1e-4)
    True
    """
    return _field("height", L, Rm, psi, Hm, Rring, lc, dps)


@shapes_named
def host_slope(L, *, Rm, psi, Hm, Rring, lc, dps=None):
    """dh/dL of the host; -tan(psi) at the post's edge.  Arguments as :func:`host_height`."""
    return _field("slope", L, Rm, psi, Hm, Rring, lc, dps)


@shapes_named
def mean_curvature(L, *, Rm, psi, Hm, Rring, lc, dps=None):
    """Mean curvature (h'' + h'/L)/2 = (dp + drho g h)/(2 gamma); zero for the log host."""
    return _field("mean", L, Rm, psi, Hm, Rring, lc, dps)


@shapes_named
def deviatoric_curvature(L, *, Rm, psi, Hm, Rring, lc, dps=None):
    """Deviatoric curvature h'' - h'/L (radial minus azimuthal), 1/length.

    (A I2(L/lc) + B K2(L/lc)) / lc^2 for the exact host, 2 Rm tan(psi) / L^2 for the log
    host (``lc=math.inf``).  It equals c1 - c2 >= 0 where the radial curvature is the
    larger, which holds for tan(psi) > 0 near the post; where it turns negative the
    principal axes swap.  Arguments as :func:`host_height`.

    Examples
    --------
    >>> import math
    >>> dc0 = deviatoric_curvature(2.0, Rm=1.0, psi=0.3, Hm=2.0, Rring=100.0, lc=math.inf)
    >>> math.isclose(dc0, 2 * math.tan(0.3) / 4)
    True
    """
    return _field("deviatoric", L, Rm, psi, Hm, Rring, lc, dps)


@shapes_named
def curvature_gradient(L, *, Rm, psi, Hm, Rring, lc, dps=None):
    """d(dc0)/dL along L (1/length^2); -4 Rm tan(psi)/L^3 for the log host."""
    return _field("gradient", L, Rm, psi, Hm, Rring, lc, dps)


@shapes_named
def log_error(L, *, Rm, psi, Hm, Rring, lc):
    """The error of the logarithmic host against the exact one (the map of Fig. 27).

    Returns
    -------
    (height, curvature) : tuple of ndarray
        abs(h_log - h) / (Rm tan psi), the height error in units of the log's prefactor, and
        abs(dc0_log / dc0 - 1), the relative error of the deviatoric curvature.

    Examples
    --------
    >>> height, curvature = log_error(2.0, Rm=1.0, psi=0.3, Hm=3.0, Rring=4000.0, lc=1000.0)
    >>> bool(curvature < 1e-4)
    True
    """
    kw = {"Rm": Rm, "psi": psi, "Hm": Hm, "Rring": Rring}
    exact_h = host_height(L, lc=lc, **kw)
    log_h = host_height(L, lc=math.inf, **kw)
    exact_c = deviatoric_curvature(L, lc=lc, **kw)
    log_c = deviatoric_curvature(L, lc=math.inf, **kw)
    scale = np.abs(np.asarray(Rm, dtype=float) * np.tan(psi))
    if np.any(scale == 0):
        raise ValueError("psi must be nonzero: the errors are relative to the host's Rm tan(psi)")
    with np.errstate(all="ignore"):
        height, curvature = np.abs(log_h - exact_h) / scale, np.abs(log_c / exact_c - 1)
    point = {"L": L, "lc": lc}
    return finite("micropost.log_error (height)", height, point), finite(
        "micropost.log_error (curvature)", curvature, point
    )


def log_validity(tol, *, Rm, psi, Hm, Rring, lc, points=2000) -> float:
    """The largest L such that the log host's deviatoric curvature is within relative ``tol``
    of the exact one everywhere on [Rm, L] (scalar parameters).

    The error is sampled on ``points`` log-spaced distances and the crossing refined by
    bisection; returns ``Rring`` if the error never exceeds ``tol``, ``Rm`` if it does at
    the post already.

    Examples
    --------
    >>> L = log_validity(0.01, Rm=1.0, psi=0.3, Hm=3.0, Rring=4000.0, lc=1000.0)
    >>> bool(50 < L < 400)
    True
    """
    tol = float(Arg(0.0, lo_open=True).validate("tol", tol, False))
    points = int(Arg(2, 10**6, integer=True).validate("points", points, False))
    for name, value in (("Rm", Rm), ("psi", psi), ("Hm", Hm), ("Rring", Rring), ("lc", lc)):
        if np.ndim(real_array(name, value)):
            raise ValueError(f"{name} must be a scalar here")
    if math.isinf(float(lc)):
        raise ValueError("lc must be finite: the log host is its own limit")
    grid = np.geomspace(float(Rm), float(Rring), points)
    kw = {"Rm": Rm, "psi": psi, "Hm": Hm, "Rring": Rring, "lc": lc}
    err = log_error(grid, **kw)[1]
    bad = np.flatnonzero(~(err <= tol))
    if bad.size == 0:
        return float(Rring)
    if bad[0] == 0:
        return float(Rm)
    lo, hi = grid[bad[0] - 1], grid[bad[0]]
    for _ in range(60):
        mid = math.sqrt(lo * hi)
        if log_error(mid, **kw)[1] <= tol:
            lo = mid
        else:
            hi = mid
    return float(lo)
