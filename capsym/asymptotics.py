"""A pinned particle near a circular micropost: outer, inner and composite interface heights.

The micropost of radius ``Rm`` is centred at the origin of the plane (X, Y); the interface is
pinned on its edge at height ``Hm`` with slope -tan(``psi``), so near the post (well within a
capillary length) the host is h = Hm - Rm tan(psi) ln(L / Rm), L = sqrt(X^2 + Y^2).  A
disk-like particle of contact-line radius ``a`` sits at (``L0``, 0); its contact line lies in
the host's tangent plane there, undulated by h_qp cos 2(phi - alpha), phi measured about the
particle's centre from the X axis (away from the post).

* :func:`host_height`: the outer solution.
* :func:`inner_height`: the inner solution of order 0, 1 or 2, in the outer frame (the host's
  Taylor polynomial about the particle plus the disturbance); it grows away from the particle.
* :func:`composite_height`: the uniformly valid composite (eq. uvs), host plus disturbance,
  with a bound on the host modes the truncation omits.
* :func:`image_height`: the exact solution of the same problem with the post replaced by the
  host's source (the post's pinning not re-imposed on the particle's disturbance).
* :func:`reference_solution`: the host-plus-particle problem with the post pinned as well,
  solved by least-squares multipole collocation (the particle free to rise, no net force).
* :func:`composite_error_table`: speed against error of the orders 0, 1, 2 against any
  reference height function.

The composite of order N keeps the disturbance of the host's modes 2 ... N + 1 (order 0:
the particle's own quadrupole only).  With lambda = a Delta c_0 = 2 a Rm tan(psi) / L0^2 and
epsilon = -Rm tan(psi) / L0, the term of order k is lambda^k a / epsilon^(k-1) in size, so the
expansion needs a << L0 as well as lambda << 1.

Units: any one length unit for every length (X, Y, a, h_qp, L0, Rm, Hm); heights come in it.
Angles in radians.

References
----------
The review's section "Local expansion of the curvature field in terms of matched
asymptotics" (eqs. host-1, matching, perturb, uvs); results ``asymptotics.*``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from capsym._numeric import Arg, broadcast_shape, finite, shapes_named

__all__ = [
    "PostParticleSolution",
    "composite_error_table",
    "composite_height",
    "host_height",
    "image_height",
    "inner_height",
    "reference_solution",
]

ORDERS = (0, 1, 2)
_POSITIVE = Arg(0.0, lo_open=True)
_REAL = Arg()
_ANGLE = Arg(-math.pi / 2, math.pi / 2, lo_open=True, hi_open=True)
_SLACK = 1e-12  # relative: a point computed to lie on a circle may round just inside it


def _scalar(out):
    """A 0-d array as its element (a float64 or an mpf)."""
    return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out


def _order(order) -> int:
    if isinstance(order, bool) or order not in ORDERS:
        raise ValueError(f"order must be one of 0, 1, 2; got {order!r}")
    return int(order)


def _scene(a, h_qp, L0, Rm, psi, Hm, alpha, mp=False) -> dict:
    values = {
        "a": _POSITIVE.validate("a", a, mp),
        "h_qp": _REAL.validate("h_qp", h_qp, mp),
        "L0": _POSITIVE.validate("L0", L0, mp),
        "Rm": _POSITIVE.validate("Rm", Rm, mp),
        "psi": _ANGLE.validate("psi", psi, mp),
        "Hm": _REAL.validate("Hm", Hm, mp),
        "alpha": _REAL.validate("alpha", alpha, mp),
    }
    if np.any(values["L0"] <= values["Rm"] + values["a"]):
        raise ValueError(f"L0 must exceed Rm + a (the particle clear of the post); got L0 = {L0!r}")
    return values


def _points(X, Y, Rm, mp=False, scene=None) -> tuple:
    X = _REAL.validate("X", X, mp)
    Y = _REAL.validate("Y", Y, mp)
    if np.any(np.hypot(np.asarray(X, float), np.asarray(Y, float)) < np.asarray(Rm, float) * (1 - _SLACK)):
        raise ValueError("points (X, Y) must lie on the interface: outside the post, sqrt(X^2 + Y^2) >= Rm")
    if scene is not None:
        r = np.hypot(np.asarray(X, float) - np.asarray(scene["L0"], float), np.asarray(Y, float))
        if np.any(r < np.asarray(scene["a"], float) * (1 - _SLACK)):
            raise ValueError("points (X, Y) must lie on the interface: outside the particle, r >= a")
    return X, Y


@shapes_named
def host_height(X, Y, *, Rm, psi, Hm=0.0):
    """The host interface around the micropost, Hm - Rm tan(psi) ln(L / Rm) (eq. host-1).

    Examples
    --------
    >>> import math
    >>> math.isclose(host_height(math.e, 0.0, Rm=1.0, psi=math.pi / 4, Hm=2.0), 1.0)
    True
    """
    from capsym._generated.asymptotics import host_height as host

    Rm = _POSITIVE.validate("Rm", Rm, False)
    psi = _ANGLE.validate("psi", psi, False)
    Hm = _REAL.validate("Hm", Hm, False)
    broadcast_shape({"X": X, "Y": Y, "Rm": Rm, "psi": psi, "Hm": Hm})
    X, Y = _points(X, Y, Rm)
    with np.errstate(all="ignore"):
        out = host(np.hypot(X, Y), Hm, Rm, psi)
    return finite("asymptotics.host_height", _scalar(out), {"X": X, "Y": Y})


def _local(X, Y, s):
    """Polar coordinates about the particle and every length in units of a (the formulas are
    homogeneous of degree one in lengths: no power of a length can overflow)."""
    a = s["a"]
    r = np.hypot(X - s["L0"], Y) / a
    phi = np.arctan2(Y, X - s["L0"])
    return r, phi, s["h_qp"] / a, s["L0"] / a, s["Rm"] / a, s["Hm"] / a


def _parts(X, Y, s, mp: bool, dps, common: bool = True):
    """(disturbance terms, overlap terms) in units of a, each on a last axis, and the host's height."""
    r, phi, h, L0, Rm, Hm = _local(X, Y, s)
    one = np.ones_like(r)
    if not mp:
        from capsym._generated.asymptotics import disturbance_orders, overlap_orders
        from capsym._generated.asymptotics import host_height as host

        return (
            disturbance_orders(r, phi, one, h, s["alpha"], L0, Rm, s["psi"]),
            overlap_orders(r, phi, one, L0, Rm, s["psi"], Hm) if common else None,
            host(np.hypot(X, Y), s["Hm"], s["Rm"], s["psi"]),
        )
    import mpmath

    from capsym._generated.asymptotics_mp import disturbance_orders_mp, host_height_mp, overlap_orders_mp

    keys = ("a", "h_qp", "alpha", "L0", "Rm", "psi", "Hm")
    arrays = np.broadcast_arrays(X, Y, *(s[k] for k in keys))
    shape = arrays[0].shape
    eta, common = np.empty((*shape, 3), dtype=object), np.empty((*shape, 4), dtype=object)
    host = np.empty(shape, dtype=object)
    with mpmath.workdps(dps):
        for i in np.ndindex(shape):
            x, y, a, h, al, l0, rm, ps, hm = (mpmath.mpf(float(v[i])) for v in arrays)
            rr, pp = mpmath.sqrt((x - l0) ** 2 + y**2) / a, mpmath.atan2(y, x - l0)
            eta[i] = disturbance_orders_mp(rr, pp, 1, h / a, al, l0 / a, rm / a, ps)
            common[i] = overlap_orders_mp(rr, pp, 1, l0 / a, rm / a, ps, hm / a)
            host[i] = host_height_mp(mpmath.sqrt(x**2 + y**2), hm, rm, ps)
    return eta, common, host


def _evaluate(X, Y, *, a, h_qp, L0, Rm, psi, Hm, alpha, dps, common=True):
    mp = dps is not None
    if mp and (not isinstance(dps, int) or dps < 1):
        raise ValueError(f"dps must be a positive integer number of digits; got {dps!r}")
    s = _scene(a, h_qp, L0, Rm, psi, Hm, alpha)
    broadcast_shape({"X": X, "Y": Y, **s})
    X, Y = _points(X, Y, s["Rm"], scene=s)
    X, Y = np.broadcast_arrays(X, Y)
    return s, X, Y, *_parts(X, Y, s, mp, dps, common)


def _sum(terms, upto: int, scale, dps):
    out = terms[..., : upto + 1].sum(axis=-1)
    if dps is None:
        out = out * scale
        return _scalar(out)
    import mpmath

    with mpmath.workdps(dps):
        out = terms[..., : upto + 1].sum(axis=-1) * np.vectorize(mpmath.mpf, otypes=[object])(scale)
    return _scalar(out)


@shapes_named
def composite_height(X, Y, *, a, h_qp, L0, Rm, psi, Hm=0.0, alpha=0.0, order=2, error=False, dps=None):
    """The uniformly valid composite height h^uv = h_host + eta (eq. uvs) at the points (X, Y).

    Parameters
    ----------
    X, Y : array_like
        Points of the interface (outside the post and the particle), post-centred.
    a, h_qp : array_like
        Contact-line radius (> 0) and quadrupole amplitude of the particle.
    L0 : array_like
        Distance of the particle's centre from the post's centre, > Rm + a.
    Rm, psi, Hm : array_like
        Post radius (> 0), the interface's angle at its edge (abs(psi) < pi/2) and its height there.
    alpha : array_like
        Orientation of the quadrupole from the X axis (radians).
    order : {0, 1, 2}
        Order in lambda of the inner solution: 0 keeps the particle's quadrupole, 1 adds the
        reflection of the host's saddle, 2 that of its hexapole.
    error : bool
        Also return a bound on the host modes the order omits,
        abs(Rm tan psi) q^(N+2) / ((N+2)(1 - q)) with q = a^2 / (L0 r).  It does not include the
        post's own reflection of the disturbance (see :func:`reference_solution`).
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    ndarray or float, or (height, bound)

    Examples
    --------
    >>> import math
    >>> scene = dict(a=0.2, h_qp=0.01, L0=3.0, Rm=1.0, psi=math.radians(15))
    >>> h, bound = composite_height(3.0, 0.5, **scene, error=True)
    >>> bool(abs(h - image_height(3.0, 0.5, **scene)) <= bound)
    True
    """
    order = _order(order)
    s, X, Y, eta, _, host = _evaluate(
        X, Y, a=a, h_qp=h_qp, L0=L0, Rm=Rm, psi=psi, Hm=Hm, alpha=alpha, dps=dps, common=False
    )
    out = _scalar(host + _sum(eta, order, s["a"], dps))
    if dps is None:
        out = finite("asymptotics.composite_height", out, {"X": X, "Y": Y})
    if not error:
        return out
    q = s["a"] ** 2 / (s["L0"] * np.hypot(X - s["L0"], Y))
    n = order + 2  # the first host mode the order leaves out
    bound = np.abs(s["Rm"] * np.tan(s["psi"])) * q**n / (n * (1 - q))
    return out, (bound[()] if np.ndim(bound) == 0 else bound)


@shapes_named
def inner_height(X, Y, *, a, h_qp, L0, Rm, psi, Hm=0.0, alpha=0.0, order=2, dps=None):
    """The inner solution of the given order, in the outer frame: Z_0 + epsilon x + a h~^inner.

    Valid within a few particle radii; far away it follows the host's Taylor polynomial of
    degree order + 1 about the particle, not the host.  Arguments as :func:`composite_height`.

    Examples
    --------
    >>> import math
    >>> scene = dict(a=0.2, h_qp=0.01, L0=3.0, Rm=1.0, psi=math.radians(15))
    >>> near = inner_height(3.25, 0.0, **scene) - composite_height(3.25, 0.0, **scene)
    >>> bool(abs(near) < 1e-5)
    True
    """
    order = _order(order)
    s, X, Y, eta, common, _ = _evaluate(
        X, Y, a=a, h_qp=h_qp, L0=L0, Rm=Rm, psi=psi, Hm=Hm, alpha=alpha, dps=dps
    )
    out = _sum(common, order + 1, s["a"], dps) + _sum(eta, order, s["a"], dps)
    return out if dps is not None else finite("asymptotics.inner_height", out, {"X": X, "Y": Y})


@shapes_named
def image_height(X, Y, *, a, h_qp, L0, Rm, psi, Hm=0.0, alpha=0.0):
    """The exact height of the particle in the host, the post's pinning not re-imposed:

    h_host + h_qp (a/r)^2 cos 2(phi - alpha) + Rm tan(psi) [ln|1 + w| - Re w],  w = a^2 / (L0 z),

    z = (X - L0) + i Y.  The bracket is the sum of every host mode n >= 2 continued outside
    the contact line (the composite of order N keeps n <= N + 1); its singularity is the image
    of the post's source, at the particle's inverse point.  Arguments as :func:`composite_height`.
    """
    s = _scene(a, h_qp, L0, Rm, psi, Hm, alpha)
    X, Y = _points(X, Y, s["Rm"], scene=s)
    z = (X - s["L0"]) + 1j * Y
    w = s["a"] ** 2 / (s["L0"] * z)
    ratio = s["a"] ** 2 / np.abs(z) ** 2
    quadrupole = s["h_qp"] * ratio * np.cos(2 * (np.angle(z) - s["alpha"]))
    tail = s["Rm"] * np.tan(s["psi"]) * (np.log(np.abs(1 + w)) - w.real)
    out = host_height(X, Y, Rm=s["Rm"], psi=s["psi"], Hm=s["Hm"]) + quadrupole + tail
    return finite("asymptotics.image_height", _scalar(out), {"X": X, "Y": Y})


# -- the reference: the post pinned as well ----------------------------------------------------


@dataclass(frozen=True)
class PostParticleSolution:
    """Height of the interface with both the post and the particle pinned, far field the host.

    The disturbance eta = h - h_host is a constant plus decaying multipoles about the post
    and the particle (no logarithms: no net force on either); it vanishes on the post's
    edge and meets the contact line, which lies in the host's tangent plane at the particle,
    raised by ``shift``.  ``offset`` is eta at infinity.  ``error`` estimates the height's
    error (the change when the number of multipoles is doubled), ``residual`` is the largest
    misfit of the boundary conditions on a finer set of points.
    """

    scene: dict
    terms: int
    coefficients: np.ndarray
    offset: float
    shift: float
    error: float
    residual: float
    #: False when the multipole count reached its cap (``max_terms``) before the change fell
    #: below ``tol``: ``error`` is then the last change, an estimate only
    converged: bool = True

    def __call__(self, X, Y):
        s = self.scene
        X, Y = _points(X, Y, s["Rm"], scene=s)
        out = (
            host_height(X, Y, Rm=s["Rm"], psi=s["psi"], Hm=s["Hm"])
            + _basis(X, Y, s, self.terms) @ self.coefficients
        )
        return _scalar(out)


def _basis(X, Y, s, n: int) -> np.ndarray:
    """Columns: 1, then Re and Im of (a/(z - L0))^k and of (Rm/z)^k for k = 1..n."""
    z = np.asarray(X, float) + 1j * np.asarray(Y, float)
    k = np.arange(1, n + 1)
    particle = (s["a"] / (z - s["L0"]))[..., None] ** k
    post = (s["Rm"] / z)[..., None] ** k
    return np.concatenate(
        [np.ones((*z.shape, 1)), particle.real, particle.imag, post.real, post.imag], axis=-1
    )


def _solve(s: dict, n: int):
    m = 4 * n + 8
    t = 2 * np.pi * np.arange(m) / m
    on_particle = (s["L0"] + s["a"] * np.cos(t), s["a"] * np.sin(t))
    on_post = (s["Rm"] * np.cos(t), s["Rm"] * np.sin(t))
    z0 = host_height(s["L0"], 0.0, Rm=s["Rm"], psi=s["psi"], Hm=s["Hm"])
    tilt = -s["Rm"] * np.tan(s["psi"]) / s["L0"]
    line = z0 + tilt * s["a"] * np.cos(t) + s["h_qp"] * np.cos(2 * (t - s["alpha"]))
    data = line - host_height(*on_particle, Rm=s["Rm"], psi=s["psi"], Hm=s["Hm"])
    rows_p = np.concatenate([_basis(*on_particle, s, n), -np.ones((m, 1))], axis=1)  # last unknown: the shift
    rows_m = np.concatenate([_basis(*on_post, s, n), np.zeros((m, 1))], axis=1)
    matrix = np.concatenate([rows_p, rows_m])
    rhs = np.concatenate([data, np.zeros(m)])
    solution, *_ = np.linalg.lstsq(matrix, rhs, rcond=None)
    return solution[:-1], solution[-1]


#: the cap on the multipoles about each centre: the least-squares matrix has
#: (8n + 16) x (4n + 2) entries, 2 MB and a few seconds at n = 128 on a loaded core
MAX_TERMS = 128


def reference_solution(*, a, h_qp, L0, Rm, psi, Hm=0.0, alpha=0.0, tol=1e-12, max_terms=MAX_TERMS):
    """Solve the host-plus-particle problem with the post pinned, to an estimated ``tol``.

    Least-squares collocation on both circles with n multipoles about each, n doubled from 8
    until the height on the boundaries and around the particle changes by less than ``tol``
    times abs(h_qp) + abs(Rm tan psi) (a scale of the disturbance), or until n would exceed
    ``max_terms`` (at most :data:`MAX_TERMS`); then ``converged`` is False and ``error``
    is the last change.  A particle close to the post needs many multipoles (they converge
    as ((L0 - Rm - a) / a)-dependent powers).  Scalar scene only.

    Examples
    --------
    >>> import math
    >>> ref = reference_solution(a=0.2, h_qp=0.01, L0=3.0, Rm=1.0, psi=math.radians(15))
    >>> bool(ref.error < 1e-12 and ref.residual < 1e-11)
    True
    """
    s = _scene(a, h_qp, L0, Rm, psi, Hm, alpha)
    if any(np.ndim(v) for v in s.values()):
        raise ValueError("reference_solution takes a scalar scene (one particle, one post)")
    s = {k: float(v) for k, v in s.items()}
    tol = float(Arg(1e-15, 1.0).validate("tol", tol, False))
    max_terms = int(Arg(8, MAX_TERMS, integer=True).validate("max_terms", max_terms, False))
    scale = abs(s["h_qp"]) + abs(s["Rm"] * math.tan(s["psi"])) or 1.0
    t = 2 * np.pi * np.arange(97) / 97
    probe = (
        np.concatenate([s["L0"] + s["a"] * np.cos(t) * k for k in (1.0, 1.5, 3.0)]),
        np.concatenate([s["a"] * np.sin(t) * k for k in (1.0, 1.5, 3.0)]),
    )
    probe = (np.concatenate([probe[0], s["Rm"] * np.cos(t)]), np.concatenate([probe[1], s["Rm"] * np.sin(t)]))
    keep = np.hypot(probe[0], probe[1]) >= s["Rm"] * (1 - _SLACK)
    probe = (probe[0][keep], probe[1][keep])
    n, previous, change = 8, None, math.inf
    while True:
        coefficients, shift = _solve(s, n)
        values = _basis(*probe, s, n) @ coefficients
        if previous is not None:
            change = float(np.max(np.abs(values - previous)))
            if change < tol * scale or 2 * n > max_terms:
                break
        previous, n = values, 2 * n
    fine = 2 * np.pi * np.arange(1001) / 1001
    on_particle = (s["L0"] + s["a"] * np.cos(fine), s["a"] * np.sin(fine))
    on_post = (s["Rm"] * np.cos(fine), s["Rm"] * np.sin(fine))
    converged = change < tol * scale
    solution = PostParticleSolution(s, n, coefficients, float(coefficients[0]), float(shift), change, 0.0)
    z0 = host_height(s["L0"], 0.0, Rm=s["Rm"], psi=s["psi"], Hm=s["Hm"])
    line = (
        z0
        - s["Rm"] * math.tan(s["psi"]) / s["L0"] * s["a"] * np.cos(fine)
        + s["h_qp"] * np.cos(2 * (fine - s["alpha"]))
        + shift
    )
    misfit = max(
        float(np.max(np.abs(solution(*on_particle) - line))),
        float(np.max(np.abs(solution(*on_post) - s["Hm"]))),
    )
    return PostParticleSolution(
        s, n, coefficients, float(coefficients[0]), float(shift), change, misfit, converged
    )


# -- speed against error ---------------------------------------------------------------------

#: the scene of the default table: a post of unit radius at the paper's 15 degrees
SCENE = {"a": 0.2, "h_qp": 0.004, "L0": 3.0, "Rm": 1.0, "psi": math.radians(15.0), "Hm": 0.0, "alpha": 0.0}


def _sample(s: dict, count: int, rng) -> tuple[np.ndarray, np.ndarray]:
    """Points around the particle, a <= r <= (L0 - Rm - a) / 2 + a, outside the post."""
    reach = (s["L0"] - s["Rm"] - s["a"]) / 2 + s["a"]
    r = s["a"] * (reach / s["a"]) ** rng.uniform(0, 1, count)  # denser near the contact line
    t = rng.uniform(0, 2 * np.pi, count)
    return s["L0"] + r * np.cos(t), r * np.sin(t)


def composite_error_table(
    reference: Callable | None = None, *, scene: dict | None = None, points: int = 10**5, checked: int = 2000
) -> str:
    """Speed against error of the composite's orders 0, 1, 2 (and the image solution).

    ``reference(X, Y)`` is any height function for the same ``scene`` (default :data:`SCENE`)
    taken as exact: for example a boundary-integral solution; without one, the multipole
    collocation of :func:`reference_solution` is used.  Errors are the largest absolute
    difference on ``checked`` seeded points around the particle, also relative to abs(h_qp) and
    with the median difference removed (a pinned post raises the whole interface near the
    particle by a constant, ``PostParticleSolution.offset``, which no order of the composite
    has); times are per point over ``points`` points.  Markdown.
    """
    s = dict(SCENE if scene is None else scene)
    rng = np.random.default_rng(0)
    X, Y = _sample(s, checked, rng)
    start = time.perf_counter()
    if reference is None:
        solved = reference_solution(**s)
        reference, what = (
            solved,
            f"multipole collocation, {solved.terms} terms, est. error {solved.error:.0e}",
        )
    else:
        what = getattr(reference, "__name__", type(reference).__name__)
    exact = np.asarray(reference(X, Y), dtype=float)
    setup = time.perf_counter() - start
    Xb, Yb = _sample(s, points, np.random.default_rng(1))
    rows = []
    near = np.hypot(X - s["L0"], Y) <= 2 * s["a"]
    cases = [
        (f"composite, order {n}", lambda x, y, n=n: composite_height(x, y, **s, order=n)) for n in ORDERS
    ]
    cases.append(("image solution (post not re-pinned)", lambda x, y: image_height(x, y, **s)))
    for label, fn in cases:
        best = math.inf
        for _ in range(3):
            t0 = time.perf_counter()
            fn(Xb, Yb)
            best = min(best, time.perf_counter() - t0)
        diff = fn(X, Y) - exact
        err = np.abs(diff)
        rows.append(
            [
                label,
                f"{best / points * 1e9:.0f} ns",
                f"{err[near].max():.2e}",
                f"{err.max():.2e}",
                f"{err.max() / abs(s['h_qp']):.1e}",
                f"{np.abs(diff - np.median(diff)).max():.2e}",
            ]
        )
    lam = 2 * s["a"] * s["Rm"] * math.tan(s["psi"]) / s["L0"] ** 2
    header = [
        f"a = {s['a']:g}, L0 = {s['L0']:g}, Rm = {s['Rm']:g}, psi = {math.degrees(s['psi']):.0f} deg, "
        f"h_qp = {s['h_qp']:g} (lambda = {lam:.3g}, a/L0 = {s['a'] / s['L0']:.3g})",
        "time per point",
        "max error, r <= 2a",
        "max error, r <= (L0 - Rm + a)/2",
        "relative to h_qp",
        "less a constant",
    ]
    note = f"\n\nReference: {what} ({setup:.2f} s)."
    return _table(header, rows) + note


def _table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)
