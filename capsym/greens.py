"""A particle near a micropost: the annulus Green's function and a boundary-integral solver.

The interface is the annulus ``Rm < L < Rring`` about a circular micropost, in the
small-slope (Laplace) model of the review's section "Shape of the interface in the presence
of a particle".  Without a particle it is the host ``h_host = Hm - Rm tan(psi) ln(L/Rm)``,
pinned at height ``Hm`` on the post (slope angle ``psi`` there) and at the host's height on
the ring.  A disk of contact-line radius ``a`` centred at ``L = L0`` (on the axis theta = 0)
pins its contact line at ``heave + tilt . (x - x0) + h_qp cos 2(phi - alpha)``, where phi is
measured about the particle from the radial direction (the principal axis of the larger
curvature); heave and tilt are free (force- and torque-free particle) unless given.

Method.  The disturbance ``eta = h - h_host`` vanishes on both circles, so it is a single
layer of the annulus Dirichlet Green's function G on the contact line:
``eta(x) = sum_j w sigma_j G(x, y_j)`` with N point singularities y_j on the contact line.
G is split (result ``greens.image_split``) into the free-space logarithm, whose single layer
of a trigonometric density is known in closed form on and off the circle, and a regular part
summed by the trapezoidal rule, which converges spectrally.  The strengths solve the pinning
condition at the N points, with zero net strength and zero dipole (no vertical force, no
torque on the particle).

Units: any consistent set; lengths in L, gamma in energy/L^2, energies in that energy unit.
G is dimensionless.  Angles in radians.

References
----------
The review's section "Curved interface", subsection "Shape of the interface in the presence
of a particle" (its G and eq. bi-eq; Fig. 29); results ``greens.*`` (see ``capsym errata``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from capsym._generated import greens as _gen
from capsym._numeric import Arg, broadcast_shape, finite, shapes_named

__all__ = ["ParticleNearPost", "annulus_green", "green_terms", "particle_near_post"]

_FINITE = Arg()
_POSITIVE = Arg(0.0, lo_open=True)
_CHUNK = 2**20  # array elements per block of the remainder series
_ROUNDING = 16 * np.finfo(float).eps  # float64 floor of heights of this size
_N_MAX = 513  # the adaptive solve stops here (a few seconds) and reports its error bound
#: caps on the remainder series: terms per point, and terms times points per call (a few
#: seconds of work); a ring just outside the post needs ln(1/tol) / ln(Rring/Rm) terms
TERMS_MAX = 20_000
WORK_MAX = 2 * 10**8


def _scalar(name, value, arg=_POSITIVE) -> float:
    array = arg.validate(name, value, mp=False)
    if array.ndim != 0:
        raise ValueError(f"{name} must be a scalar; got shape {array.shape}")
    return float(array)


def _radii(Rm, Rring) -> tuple[float, float]:
    Rm = _scalar("Rm", Rm)
    Rring = _scalar("Rring", Rring)
    if not Rring > Rm:
        raise ValueError(f"Rring must be > Rm = {Rm:g}; got {Rring:g}")
    if not Rm / Rring >= 1e-300:  # the series are in powers of Rm / Rring
        raise ValueError(f"Rring / Rm must be <= 1e300; got {Rring / Rm:g}")
    return Rm, Rring


def _largest_ratio(Lless, Lgreater, Rm, Rring):
    """The largest ratio in the remainder's coefficients (result greens.remainder_coefficient)."""
    # as ratios of lengths: no power of a length is formed, so no scale of units overflows
    post, lesser, greater = Rm / Rring, Lless / Rring, Lgreater / Rring
    first = post * post * (greater / lesser)
    return np.maximum(
        first,
        np.maximum((lesser * post) * (greater * post), (post / lesser) * (post / greater) * post * post),
    )


def _tail_bound(ratio, terms, Rm, Rring):
    """Bound on the remainder series after ``terms`` terms: each coefficient is at most
    4 T^n / (2 pi n (1 - (Rm/Rring)^2)) for the largest ratio T."""
    ratio = np.asarray(ratio, dtype=float)
    scale = 4 / (2 * math.pi * (1 - (Rm / Rring) ** 2))
    return scale * ratio ** (terms + 1) / ((terms + 1) * (1 - ratio))


def green_terms(ratio, tol, Rm, Rring) -> int:
    """The number of remainder terms that brings its tail bound below ``tol``.

    The tolerance rule: with T the largest ratio (at most Rm/Rring), the tail after M terms is
    at most 4 T^(M+1) / (2 pi (M+1) (1-T) (1 - (Rm/Rring)^2)); M grows as ln(1/tol) / ln(1/T).
    """
    T = float(np.max(ratio)) if np.size(ratio) else 0.0
    if T <= 0:
        return 0
    scale = 4 / (2 * math.pi * (1 - (Rm / Rring) ** 2) * (1 - T))
    if scale <= tol:
        return 0
    terms = max(0, math.ceil(math.log(tol / scale) / math.log(T)) - 1)
    if terms > TERMS_MAX:  # before counting them one by one
        _capped(terms, 1, Rm, Rring)
    while terms > 0 and _tail_bound(T, terms - 1, Rm, Rring) <= tol:
        terms -= 1
    while _tail_bound(T, terms, Rm, Rring) > tol:
        terms += 1
    return terms


def _capped(terms: int, points: int, Rm, Rring) -> int:
    if terms > TERMS_MAX or terms * points > WORK_MAX:
        raise ValueError(
            f"the Green's function needs {terms} terms at {points} points (Rring / Rm = {Rring / Rm:.6g}),"
            f" beyond the caps of {TERMS_MAX} terms and {WORK_MAX:.0e} term-points per call: raise tol,"
            " pass fewer points, or widen the ring"
        )
    return terms


def _remainder(Lless, Lgreater, dtheta, Rm, Rring, terms):
    """sum_{n=1}^{terms} c_n cos(n dtheta), blockwise to bound memory."""
    _capped(terms, Lless.size, Rm, Rring)
    out = np.zeros(Lless.shape)
    if terms == 0 or out.size == 0:
        return out
    flat = [a.reshape(-1) for a in (Lless, Lgreater, dtheta)]
    block = max(1, _CHUNK // terms)
    n = np.arange(1, terms + 1, dtype=float)
    result = out.reshape(-1)
    for start in range(0, result.size, block):
        less, greater, angle = (a[start : start + block, None] for a in flat)
        c = _gen.remainder_coefficient(n, less, greater, Rm, Rring)
        result[start : start + block] = np.sum(c * np.cos(n * angle), axis=-1)
    return out


def _pair(L, Lp):
    return np.minimum(L, Lp), np.maximum(L, Lp)


def _green_parts(L, theta, Lp, thetap, Rm, Rring, tol, terms, regular):
    Lless, Lgreater = _pair(L, Lp)
    dtheta = np.remainder(theta - thetap + np.pi, 2 * np.pi) - np.pi
    ratio = _largest_ratio(Lless, Lgreater, Rm, Rring)
    if terms is None:
        terms = green_terms(ratio, tol, Rm, Rring)
    closed = _gen.regular_closed if regular else _gen.green_closed
    with np.errstate(divide="ignore"):
        value = closed(Lless, Lgreater, dtheta, Rm, Rring)
    value = value + _remainder(Lless, Lgreater, dtheta, Rm, Rring, terms)
    bound = _tail_bound(ratio, terms, Rm, Rring)
    return value, bound, terms


@shapes_named
def annulus_green(L, theta, Lp, thetap, *, Rm, Rring, tol=1e-15, terms=None, error=False):
    """Dirichlet Green's function of the annulus Rm < L < Rring: -laplacian G = delta(x - x').

    G vanishes on both circles, is symmetric in its two points and behaves as
    -ln|x - x'| / (2 pi) at the source.  The free-space logarithm and its images in the post
    and the ring are summed in closed form; the remaining Fourier series converges at least
    as (Rm/Rring)^n, also at L = L', and is cut where its tail bound falls below ``tol``.

    Parameters
    ----------
    L, theta : array_like
        Field point: distance from the post's centre (Rm <= L <= Rring) and polar angle.
    Lp, thetap : array_like
        Source point, likewise.
    Rm, Rring : float
        Radii of the post and the ring, 0 < Rm < Rring.
    tol : float
        Absolute bound on the truncated remainder series (G is dimensionless).
    terms : int, optional
        Use this many remainder terms instead of the tolerance rule.
    error : bool
        Also return the bound on the truncation error, per point.

    Returns
    -------
    ndarray (and its error bound if ``error``); +inf where the two points coincide (the
    logarithmic singularity, the one infinite value).  The remainder series is capped at
    :data:`TERMS_MAX` terms and :data:`WORK_MAX` term-points per call: a ValueError says
    when ``tol`` needs more (a ring just outside the post).

    Examples
    --------
    >>> import math
    >>> g = annulus_green(2.0, 0.0, 3.0, 1.0, Rm=1.0, Rring=5.0)
    >>> math.isclose(g, annulus_green(3.0, 1.0, 2.0, 0.0, Rm=1.0, Rring=5.0))
    True
    >>> abs(annulus_green(1.0, 0.3, 3.0, 1.0, Rm=1.0, Rring=5.0)) < 1e-15
    True
    """
    Rm, Rring = _radii(Rm, Rring)
    tol = _scalar("tol", tol)
    if terms is not None:
        terms = int(_scalar("terms", terms, Arg(0, integer=True)))
    inside = Arg(Rm, Rring)
    L, Lp = inside.validate("L", L, mp=False), inside.validate("Lp", Lp, mp=False)
    theta, thetap = _FINITE.validate("theta", theta, mp=False), _FINITE.validate("thetap", thetap, mp=False)
    broadcast_shape({"L": L, "theta": theta, "Lp": Lp, "thetap": thetap})
    L, theta, Lp, thetap = np.broadcast_arrays(L, theta, Lp, thetap)
    if not 1e-30 < Rm < Rring < 1e30:  # G is scale-free: extreme units are taken out first
        L, Lp, Rm, Rring = L / Rring, Lp / Rring, Rm / Rring, 1.0
    try:
        value, bound, _ = _green_parts(L, theta, Lp, thetap, Rm, Rring, tol, terms, regular=False)
    except (OverflowError, ZeroDivisionError):  # Python floats overflow by raising
        value = bound = np.nan
        finite("annulus_green", np.nan, {"L": L, "Lp": Lp})  # raises, naming the point
    same = (L == Lp) & (np.cos(theta - thetap) == 1)
    value = np.where(same, np.inf, value)  # the source point itself: the log singularity, exactly
    finite("annulus_green", np.where(same, 0.0, value), {"L": L, "Lp": Lp})
    if np.ndim(value) == 0:
        value, bound = float(value), float(bound)
    return (value, bound) if error else value


# -- the particle ------------------------------------------------------------------------------


@dataclass(frozen=True)
class ParticleNearPost:
    """The solved interface around a pinned particle near a micropost.

    ``sigma`` holds the N singularity strengths per unit length of contact line (at
    phi_j = 2 pi j / N about the particle), ``heave`` and ``tilt`` the particle's rigid
    motion (solved or given), ``error`` a bound on the height error anywhere on the
    interface (the largest pinning residual on the contact line, by the maximum principle,
    plus the Green's series truncation, plus the change of heave and tilt from a solve with
    about half the singularities), and ``energy`` the capillary energy (see
    :attr:`energy`) with ``energy_error`` its change from a solve with fewer singularities.
    """

    Rm: float
    Rring: float
    Hm: float
    psi: float
    a: float
    L0: float
    h_qp: float
    alpha: float
    gamma: float
    N: int
    terms: int
    sigma: np.ndarray = field(repr=False)
    heave: float
    tilt: tuple[float, float]
    error: float
    energy: float
    energy_error: float

    @property
    def slope(self) -> float:
        """Rm tan(psi): the host is Hm - slope ln(L / Rm)."""
        return self.Rm * math.tan(self.psi)

    @property
    def dc0(self) -> float:
        """The host's deviatoric curvature at the particle's centre, 2 Rm tan(psi) / L0^2."""
        return 2 * self.slope / self.L0**2

    @property
    def distortion_energy(self) -> float:
        """gamma pi h_qp^2: the same particle's distortion energy on a planar, unbounded interface."""
        return self.gamma * math.pi * self.h_qp**2

    def host(self, L, theta=0.0):
        """The host interface (no particle) at (L, theta)."""
        L = np.asarray(L, dtype=float)
        return self.Hm - self.slope * np.log(L / self.Rm) + 0 * np.asarray(theta, dtype=float)

    def disturbance(self, L, theta, *, fill=None):
        """eta = h - h_host at (L, theta) on the interface.

        Points inside the particle or outside the annulus raise ValueError, unless ``fill``
        is given: such points then get that value.
        """
        L, theta = np.broadcast_arrays(
            _FINITE.validate("L", L, mp=False), _FINITE.validate("theta", theta, mp=False)
        )
        X, Y = L * np.cos(theta), L * np.sin(theta)
        r = np.hypot(X - self.L0, Y)
        ok = (L >= self.Rm) & (L <= self.Rring) & (r >= self.a * (1 - 1e-12))
        if not ok.all() and fill is None:
            bad = np.flatnonzero(~ok.reshape(-1))[0]
            raise ValueError(
                f"(L, theta) = ({L.reshape(-1)[bad]:g}, {theta.reshape(-1)[bad]:g}) is not on the interface "
                f"(inside the particle or outside Rm <= L <= Rring); pass fill= to mask such points"
            )
        out = np.full(L.shape, np.nan if fill is None else float(fill))
        out[ok] = _single_layer(self, L[ok], theta[ok])
        return float(out) if out.ndim == 0 else out

    def height(self, L, theta, *, fill=None):
        """The interface height h = h_host + eta at (L, theta); see :meth:`disturbance`."""
        eta = self.disturbance(L, theta, fill=fill)
        host = self.host(np.clip(L, self.Rm, self.Rring), theta)
        out = host + eta
        return float(out) if np.ndim(out) == 0 else out

    def curvature_part(self) -> float:
        """energy - distortion_energy: what eq. energy-22 describes (capsym.curvature.curvature_energy)."""
        return self.energy - self.distortion_energy


def _nodes(N: int, a: float, L0: float):
    phi = 2 * np.pi * np.arange(N) / N
    X, Y = L0 + a * np.cos(phi), a * np.sin(phi)
    return phi, np.hypot(X, Y), np.arctan2(Y, X)


def _free_modes(N: int, a: float) -> np.ndarray:
    """Fourier multipliers of the free-space single layer on the circle r = a."""
    m = np.fft.fftfreq(N, 1.0 / N)
    out = np.empty(N)
    out[0] = -a * math.log(a)
    out[1:] = a / (2 * np.abs(m[1:]))
    return out


def _single_layer(sol: ParticleNearPost, L, theta):
    """eta at points on the interface: the free part of the trigonometric density in closed
    form, the regular part by the trapezoidal rule."""
    N, a = sol.N, sol.a
    X, Y = L * np.cos(theta) - sol.L0, L * np.sin(theta)
    r, phi = np.hypot(X, Y), np.arctan2(Y, X)
    coeffs = np.fft.rfft(sol.sigma) / N
    outside = a / np.maximum(r, a)  # r < a only by rounding on the contact line
    free = -a * np.log(a / outside) * coeffs[0].real
    for k in range(1, (N - 1) // 2 + 1):
        c = coeffs[k]
        free = free + (a / k) * outside**k * (c.real * np.cos(k * phi) - c.imag * np.sin(k * phi))
    _, Lj, thetaj = _nodes(N, a, sol.L0)
    w = 2 * np.pi * a / N
    Lg, Tg = L.reshape(-1, 1), theta.reshape(-1, 1)
    reg, _, _ = _green_parts(
        *np.broadcast_arrays(Lg, Tg, Lj[None, :], thetaj[None, :]),
        sol.Rm,
        sol.Rring,
        0.0,
        sol.terms,
        regular=True,
    )
    return free + (reg @ (w * sol.sigma)).reshape(L.shape)


def _layer_matrix(Rm, Rring, a, L0, N, tol_green):
    """The single layer from the N singularities to the N points: the free part exactly (a
    circulant matrix), the regular part by the trapezoidal rule."""
    phi, Lj, thetaj = _nodes(N, a, L0)
    kernel = np.real(np.fft.ifft(_free_modes(N, a)))  # f(phi_k) = (1/N) sum_m lambda_m e^{i m phi_k}
    index = np.arange(N)
    free = kernel[(index[:, None] - index[None, :]) % N]
    Li, Ti, Lk, Tk = np.broadcast_arrays(Lj[:, None], thetaj[:, None], Lj[None, :], thetaj[None, :])
    terms = green_terms(_largest_ratio(*_pair(Li, Lk), Rm, Rring), tol_green, Rm, Rring)
    reg, _, _ = _green_parts(Li, Ti, Lk, Tk, Rm, Rring, 0.0, terms, regular=True)
    return phi, Lj, free + 2 * np.pi * a / N * reg, terms


def _dirichlet(Rm, Rring, a, L0, values, N, tol_green=1e-16) -> ParticleNearPost:
    """The harmonic field outside the particle, zero on the post and the ring, equal to
    ``values(phi)`` on the contact line (a check of the layer on its own)."""
    phi, _, single, terms = _layer_matrix(Rm, Rring, a, L0, N, tol_green)
    sigma = np.linalg.solve(single, values(phi))
    return ParticleNearPost(
        Rm, Rring, 0.0, 0.0, a, L0, 0.0, 0.0, 1.0, N, terms, sigma, 0.0, (0.0, 0.0), 0.0, 0.0, 0.0
    )


def _solve(Rm, Rring, Hm, psi, a, L0, h_qp, alpha, N, tol_green, rigid):
    phi, Lj, single, terms = _layer_matrix(Rm, Rring, a, L0, N, tol_green)
    slope = Rm * math.tan(psi)
    host = Hm - slope * np.log(Lj / Rm)
    data = h_qp * np.cos(2 * (phi - alpha))
    w = 2 * np.pi * a / N
    rows = [np.ones(N), a * np.cos(phi), a * np.sin(phi)]
    if rigid is None:
        # Pinning at the N points; zero net strength and dipole: no force, no torque.
        matrix = np.zeros((N + 3, N + 3))
        matrix[:N, :N] = single
        for i, row in enumerate(rows):
            matrix[:N, N + i] = -row
            matrix[N + i, :N] = w * row / a
        rhs = np.concatenate([data - host, np.zeros(3)])
        solution = np.linalg.solve(matrix, rhs)
        sigma, (heave, tx, ty) = solution[:N], solution[N:]
    else:
        heave, tx, ty = rigid
        sigma = np.linalg.solve(single, data - host + heave + a * (tx * np.cos(phi) + ty * np.sin(phi)))
    return phi, sigma, float(heave), (float(tx), float(ty)), terms, slope


def _energy(Rm, psi, a, L0, gamma, N, phi, sigma, tilt, slope, boundary):
    """gamma [ (1/2) int_{annulus - disk} (grad h)^2 + (1/2) pi a^2 (tilt)^2 - (1/2) int_annulus (grad h_host)^2 ]."""
    w = 2 * np.pi * a / N
    eta = boundary  # eta on the contact line at the nodes
    X, Y = L0 + a * np.cos(phi), a * np.sin(phi)
    L2 = X**2 + Y**2
    # d h_host / dr about the particle: grad h_host = -slope x / L^2.
    dhost_dr = -slope * (X * np.cos(phi) + Y * np.sin(phi)) / L2
    hole = slope**2 * math.pi * math.log(L0**2 / (L0**2 - a**2))
    cross = -np.sum(eta * dhost_dr) * w
    # Dirichlet energy of eta's harmonic extension inside the disk: pi sum_m m (a_m^2 + b_m^2).
    coeffs = np.fft.rfft(eta) / N
    m = np.arange(coeffs.size)
    interior = math.pi * np.sum(m * 4 * np.abs(coeffs) ** 2)
    own = np.sum(eta * sigma) * w - interior
    return gamma * (-hole / 2 + cross + own / 2 + math.pi * a**2 * (tilt[0] ** 2 + tilt[1] ** 2) / 2)


def _build(Rm, Rring, Hm, psi, a, L0, h_qp, alpha, gamma, N, tol_green, rigid):
    phi, sigma, heave, tilt, terms, slope = _solve(
        Rm, Rring, Hm, psi, a, L0, h_qp, alpha, N, tol_green, rigid
    )
    _, Lj, _ = _nodes(N, a, L0)
    data = h_qp * np.cos(2 * (phi - alpha)) + heave + a * (tilt[0] * np.cos(phi) + tilt[1] * np.sin(phi))
    eta = data - (Hm - slope * np.log(Lj / Rm))
    energy = float(_energy(Rm, psi, a, L0, gamma, N, phi, sigma, tilt, slope, eta))
    sol = ParticleNearPost(
        Rm, Rring, Hm, psi, a, L0, h_qp, alpha, gamma, N, terms, sigma, heave, tilt, 0.0, energy, 0.0
    )
    # The pinning residual between the nodes bounds the error everywhere (maximum principle).
    check = 4 * N
    phic = 2 * np.pi * (np.arange(check) + 0.5) / check
    Xc, Yc = L0 + a * np.cos(phic), a * np.sin(phic)
    Lc, Tc = np.hypot(Xc, Yc), np.arctan2(Yc, Xc)
    wanted = h_qp * np.cos(2 * (phic - alpha)) + heave + a * (tilt[0] * np.cos(phic) + tilt[1] * np.sin(phic))
    got = _single_layer(sol, Lc, Tc) + Hm - slope * np.log(Lc / Rm)
    residual = float(np.max(np.abs(got - wanted)))
    series = tol_green * float(np.sum(np.abs(sigma)) * 2 * np.pi * a / N)
    rounding = _ROUNDING * float(np.max(np.abs(wanted)) + np.max(np.abs(got - wanted + wanted)))
    return sol, residual + series + rounding


def particle_near_post(
    *,
    Rm,
    Rring,
    a,
    L0,
    h_qp,
    psi,
    Hm=0.0,
    alpha=0.0,
    gamma=1.0,
    N=None,
    tol=1e-10,
    heave=None,
    tilt=None,
) -> ParticleNearPost:
    """Solve for the interface around a pinned quadrupolar particle near a micropost.

    Parameters
    ----------
    Rm, Rring : float
        Radii of the post and of the confining ring, 0 < Rm < Rring (length).
    a : float
        Contact-line radius of the particle (length), > 0.
    L0 : float
        Distance of the particle's centre from the post's centre, Rm + a < L0 < Rring - a.
    h_qp : float
        Quadrupole amplitude of the pinned contact line (length).
    psi : float
        Slope angle of the host at the post (radians, abs(psi) < pi/2): the host is
        Hm - Rm tan(psi) ln(L/Rm), pinned on the post and on the ring.
    Hm : float
        Height of the host on the post (length).
    alpha : float
        Orientation of the quadrupole's rise axis from the radial direction (radians).
    gamma : float
        Interfacial tension (energy/length^2).
    N : int, optional
        Number of singularities on the contact line (made odd).  By default N = 17, 33, 65, ... until
        the error bound falls below ``tol`` times the scale of the data, or N = 513 (then
        ``error`` says how far it got).
    tol : float
        Relative tolerance on the height, against max(abs(h_qp), the host's departure from its
        tangent plane on the contact line).
    heave, tilt : float and (float, float), optional
        Prescribe the particle's height and slope (d/dx, d/dy) instead of solving for a
        force- and torque-free particle.

    Returns
    -------
    ParticleNearPost
        Call ``.height(L, theta)`` for the height anywhere; ``.error`` bounds its error.

    The energy is gamma times the excess area relative to the host without the particle,
    in small slopes: (1/2) int (grad h)^2 over the interface outside the hole, plus the
    shrinkage (1/2) pi a^2 (tilt)^2 of the tilted particle's projected hole, less
    (1/2) int (grad h_host)^2 over the whole annulus.

    Examples
    --------
    >>> s = particle_near_post(Rm=1.0, Rring=20.0, a=0.1, L0=3.0, h_qp=1e-3, psi=0.2)
    >>> s.error < 1e-10 * 1e-3
    True
    >>> abs(s.height(3.1, 0.0) - (s.heave + 0.1 * s.tilt[0] + 1e-3)) < 1e-12
    True
    """
    Rm, Rring = _radii(Rm, Rring)
    a = _scalar("a", a)
    h_qp = _scalar("h_qp", h_qp, _FINITE)
    psi = _scalar("psi", psi, Arg(-math.pi / 2, math.pi / 2, lo_open=True, hi_open=True))
    Hm = _scalar("Hm", Hm, _FINITE)
    alpha = _scalar("alpha", alpha, _FINITE)
    gamma = _scalar("gamma", gamma)
    tol = _scalar("tol", tol, Arg(1e-15, 1.0, hi_open=True))
    L0 = _scalar("L0", L0)
    if not (Rm + a < L0 < Rring - a):
        raise ValueError(f"L0 must lie in (Rm + a, Rring - a) = ({Rm + a:g}, {Rring - a:g}); got {L0:g}")
    rigid = None
    if (heave is None) != (tilt is None):
        raise ValueError("give both heave and tilt, or neither")
    if heave is not None:
        tilt = np.asarray(tilt, dtype=float)
        if tilt.shape != (2,):
            raise ValueError(f"tilt must be a pair (d/dx, d/dy); got {tilt!r}")
        rigid = (_scalar("heave", heave, _FINITE), *(_scalar("tilt", v, _FINITE) for v in tilt))
    slope = Rm * math.tan(psi)
    # The host's departure from its tangent plane on the contact line sets the scale.
    scale = max(abs(h_qp), abs(slope) * (a / (L0 - a)) ** 2, 1e-300)
    args = (Rm, Rring, Hm, psi, a, L0, h_qp, alpha, gamma)
    if N is not None:
        N = int(_scalar("N", N, Arg(5, _N_MAX, integer=True)))
        N += 1 - N % 2  # odd: no Nyquist mode
        coarse, _ = _build(*args, (N // 2) | 1, tol * scale * 1e-3, rigid)
        sol, residual = _build(*args, N, tol * scale * 1e-3, rigid)
        return _finish(sol, residual, coarse)
    previous, N = None, 17
    while True:
        sol, residual = _build(*args, N, tol * scale * 1e-3, rigid)
        if previous is not None:
            sol = _finish(sol, residual, previous)
            if sol.error <= tol * scale or N >= _N_MAX:
                return sol
        previous, N = sol, 2 * N - 1


def _finish(sol, residual, coarse):
    """The error bound: the pinning residual bounds the error of the field for the particle's
    heave and tilt (maximum principle); their own error is bounded by their change from a
    coarser solve (the solve converges geometrically)."""
    rigid = abs(sol.heave - coarse.heave) + sol.a * math.hypot(*np.subtract(sol.tilt, coarse.tilt))
    spread = abs(sol.energy - coarse.energy)
    return ParticleNearPost(
        **{**sol.__dict__, "error": float(residual + rigid), "energy_error": float(spread)}
    )
