"""The model ladder: each part of a scene by the cheapest method that meets its share of the tolerance.

Lengths are scaled once by the smallest particle size ``ell`` and energies by gamma ell^2;
the model converts back to SI (J, N, N m) at its boundary.

Energy (as ``capsym.meniscus``: total, less each particle alone and the undisturbed host):

    E = sum_k E_host(k) + sum_{pairs} E_pair(k, l) + (cluster solves replacing both for their members).

A free circular particle with data h cos 2(phi - alpha) sees, about its centre, the host's
constant and tilt (absorbed by its heave and tilt) and the host's quadrupole, Q_host; its
neighbours see the effective quadrupole Q_eff = Q - Q_host (complex, the coefficient of
e^{2 i phi}; Q = h e^{-2 i alpha}).  In a uniform saddle this superposition is exact (the
disturbance problem is the planar one with data Q_eff; checked against the meniscus solver
in ``tests/test_scene.py``), so the pair energy is

    E_pair = (|Q1|^2 + |Q2|^2) R(r) + Re(Q1 Q2 e^{4 i theta}) P(r),

R and P the self and pair parts of ``capsym.pair`` (theta the direction from 1 to 2).

Ladder per pair, each with its error bound:

- neglected, bound |E_pair| <= (|Q1|^2 + |Q2|^2) R(r) + |Q1 Q2| |P(r)| with R, P summed
  from the exact far-field series (all terms of one sign, so the leading terms
  12 pi a^4 |h1 h2| / r^4 and 18 pi a^8 (h1^2 + h2^2) / r^8 times the safety factor of the
  next terms); pairs beyond the neighbour radius are bounded together by sums of r^-p over
  the centres beyond it (``capsym.scene.tail_sums``: cell sums of where they are); where
  every particle is a free circle of one radius, those pairs' leading term
  -12 pi a^4 Re(conj(Q1 Q2) / d^4) is summed over all of them (``capsym.scene.far_sums``,
  direct or by the FMM) and only the r^-8 and r^-12 remainders are bounded;
- the far-field series at the lowest order whose error (``capsym.bipolar.far_field``) fits;
- the exact pair (``capsym.pair``);
- a cluster solve (``capsym.meniscus.solve``) for particles that are not free circles with
  quadrupole data, unequal radii close together, and where the three-body rest does not fit.

Three-body (``capsym.scene.three_body``): for free circles at least 3 radii apart, the
first non-additive term, j's field reflected by i (every mode) acting on k, is computed for
every triple of listed pairs by sums over the pairs for each mode (no list of triples), the
others' leading term bounded, and the
rest (three hops or more) is bounded by the hop gains; elsewhere clusters are formed until
the old leading bound T <= 72 pi sum_i a_i^4 (g_i^2 - g_i,cluster^2), g_i = sum_j |Q_j| a_j^2
/ r_ij^4 (4x the leading term, for the rest), fits.

Host terms per particle: planar nothing; ``Curved``: ``capsym.curvature.curvature_energy``
(pinned closure by default); ``Micropost``: the same with the local dc0 (and H0) of the log
host, or of the Bessel host where the log's error exceeds its share, plus the log host's
higher modes n >= 3 about the particle, pi gamma s^2 [-ln(1 - x) - x - x^2/2], x = (a/L)^2,
s = Rm tan psi.  Those modes also act on the neighbours and the post
(``capsym.scene.host_modes``): their direct interactions are computed for the near pairs
and every other interaction of theirs is bounded.  The post's and the ring's reflections of
every particle's quadrupole are computed (``capsym.scene.post_reflection``, exact in all
modes, the rest bounded) when no cluster is needed; otherwise each particle's reflection is
bounded (coefficients g_n = (n + 1) |Q_eff| a^2 / L^(n + 2), a pinned post answering mode
n >= 1 at pi n Rm^(2n) g_n^2 and the constant at 2 pi g_0^2 / ln(Rring / Rm), times 2) and
those that do not fit are solved with the post.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from capsym import bipolar, curvature, micropost
from capsym import pair as pairs
from capsym.meniscus import Circle, Particle, Saddle, solve
from capsym.meniscus import Micropost as PostHost
from capsym.meniscus.heights import Constant, Undulation, _Sum
from capsym.scene import (
    far_sums,
    gradient_bounds,
    host_modes,
    post_reflection,
    scatter,
    tail_sums,
    three_body,
)
from capsym.scene.model import Curved, Micropost, Scene, SceneError

__all__ = ["Model", "StalePlan", "Unreachable", "compile"]

_ORDERS = (4, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26)
#: pairs closer than this (in particle sizes) are never neglected: the series' safety factor
#: is computed for a / r <= 1/4
_NEGLECT_MIN = 4.0
_THREE_BODY = 72 * math.pi
#: the tolerance's split; the three-body rest and the post's reflections are the hardest to meet
_SHARES = {"host": 0.1, "post": 0.25, "neglected": 0.15, "pairs": 0.1, "three-body": 0.3, "clusters": 0.1}
#: candidate cluster thresholds, in sizes (centre distance)
_CLUSTER_RADII = (2.2, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 8.0, 11.0, 16.0)
_MAX_CLUSTER = 40
#: decide an unreachable tolerance from what no choice removes, before any cluster solve or
#: second plan (off only to test that decision)
_EARLY_CHECK = True
#: scenes up to this many particles enumerate every pair
_ALL_PAIRS = 64
#: the powers of the tail sums the bounds use (``_packing``)
_POWERS = (4, 5, 8, 9, 12, 13)


def _quadrupole(p: Particle):
    """(Q, ok): the data's quadrupole h e^{-2 i alpha} if the particle is a free circle with
    a constant plus polar quadrupole (what the pair solutions cover)."""
    if not isinstance(p.shape, Circle) or p.free is not True:
        return 0j, False
    parts = p.height.parts if isinstance(p.height, _Sum) else (p.height,)
    q = 0j
    for part in parts:
        if isinstance(part, Constant):
            continue  # absorbed by the free heave
        if isinstance(part, Undulation) and part.n in (0, 1):
            continue  # a constant or tilt: absorbed by the free heave and tilt
        if isinstance(part, Undulation) and part.n == 2:
            q += part.amplitude * np.exp(-2j * part.phase)
            continue
        return 0j, False
    return complex(q), True


def _data_size(p: Particle) -> float:
    """Largest |height| on the contact line (sets bounds for particles outside the pair law)."""
    theta = 2 * np.pi * np.arange(64) / 64
    return float(np.max(np.abs(p.height.on(p.shape, theta))))


@dataclass
class Model:
    """A compiled scene: energy (J), forces (N), torques (N m), error bound (J), and the choices made."""

    scene: Scene
    ell: float
    unit: float  # gamma ell^2 (J)
    _energy: float
    _forces: np.ndarray
    _torques: np.ndarray
    _bound: float
    _force_bound: np.ndarray
    _torque_bound: np.ndarray
    gradient_bounds: dict
    tol_abs: float
    budget: dict
    pairs: dict
    host: dict
    clusters: list
    timings: dict = field(default_factory=dict)
    plan: dict | None = None  # the choices made, for ``compile(..., plan=...)`` along a trajectory

    def energy(self) -> float:
        """Interaction energy (J): total less the isolated particles and the undisturbed host."""
        return self._energy * self.unit

    def energy_kT(self) -> float:
        return self.energy() / self.scene.kT

    def forces(self) -> np.ndarray:
        """(N, 2) in-plane capillary forces (N)."""
        return self._forces * (self.unit / self.ell)

    def torques(self) -> np.ndarray:
        """(N,) torques about the vertical through each centre (N m), counter-clockwise > 0."""
        return self._torques * self.unit

    @property
    def error_bound(self) -> float:
        """A bound on the energy's error (J): the sum of the bounds of every approximation."""
        return self._bound * self.unit

    @property
    def force_bound(self) -> np.ndarray:
        """(N,) bounds on abs(F_k - F_k,true) (N), from the gradients of the terms ``error_bound``
        covers (``capsym.scene.gradient_bounds``): bounded for the neglected pairs, the
        unlisted tail and the series pairs; estimated for the exact pairs' radial part, the
        three-body, post and host rests and the cluster solves (``explain()`` lists which).

        Examples
        --------
        >>> from capsym.meniscus import Circle, Particle, quadrupole
        >>> from capsym.scene import Scene
        >>> s = Scene([Particle(Circle((0, 0), 1e-5), quadrupole(1e-7)),
        ...            Particle(Circle((4e-5, 0), 1e-5), quadrupole(1e-7))])
        >>> m = compile(s, tol=1e-6, relative=True)
        >>> bool(np.all(m.force_bound < 1e-6 * np.abs(m.forces()).max()))
        True
        """
        return self._force_bound * (self.unit / self.ell)

    @property
    def torque_bound(self) -> np.ndarray:
        """(N,) bounds on abs(T_k - T_k,true) (N m), as ``force_bound``."""
        return self._torque_bound * self.unit

    def explain(self, as_dict: bool = False):
        """Every choice: pairs by method, terms dropped with their bounds, the budget's use."""
        from capsym.scene.explain import explain

        return explain(self, as_dict)


# ---------------------------------------------------------------- preparation


@dataclass
class _Prep:
    z: np.ndarray  # centres (complex, scaled)
    a: np.ndarray  # sizes
    Q: np.ndarray  # data quadrupoles
    ok: np.ndarray  # pair law applies
    amp: np.ndarray  # largest |data| (for bounds of general particles)
    inner: np.ndarray  # a disk radius each footprint holds (packing bound)
    Qhost: np.ndarray
    dQhost: np.ndarray  # (N, 2): d Qhost / dx, dy
    sums: dict = field(default_factory=dict)  # rc -> {p: tail_sums.beyond}
    #: how far any two centres may move apart or together (twice the skin): the cell sums hold
    #: for every configuration within it of the one they were computed at
    shift: float = 0.0


def _host_quadrupole(z, a, interface, ell, lc_log):
    """Q_host at centres z (complex coefficient of e^{2 i phi} on the circle of radius a)."""
    if interface is None:
        return np.zeros(len(z), complex)
    if isinstance(interface, Curved):
        return interface.dc0 * ell / 4 * a**2 * np.exp(-2j * interface.axis) * np.ones(len(z))
    w = z - complex(*interface.centre) / ell
    L, phi = np.abs(w), np.angle(w)
    dc0 = _post_dc0(L, interface, ell, lc_log)
    return dc0 / 4 * a**2 * np.exp(-2j * phi)


def _post_kw(interface, ell, lc_log):
    lc = math.inf if lc_log else interface.lc / ell
    return {
        "Rm": interface.Rm / ell,
        "psi": interface.psi,
        "Hm": interface.Hm / ell,
        "Rring": interface.Rring / ell,
        "lc": lc,
    }


def _post_dc0(L, interface, ell, lc_log):
    return micropost.deviatoric_curvature(L, **_post_kw(interface, ell, lc_log))


def _prepare(scene: Scene, ell: float, lc_log: bool) -> _Prep:
    ps = scene.particles
    z = np.array([complex(*p.shape.centre) for p in ps]) / ell
    a = np.array([p.shape.size for p in ps]) / ell
    Qok = [_quadrupole(p) for p in ps]
    Q = np.array([q for q, _ in Qok]) / ell
    ok = np.array([k for _, k in Qok])
    # the largest height matters only where the pair law does not apply (``np.where(ok, ...)``)
    amp = np.array([0.0 if k else _data_size(p) for p, k in zip(ps, ok, strict=True)]) / ell
    inner = np.array([p.shape.area / (math.pi * p.shape.size) for p in ps]) / ell
    qh = _host_quadrupole(z, a, scene.interface, ell, lc_log)
    iface = scene.interface
    if iface is None or isinstance(iface, Curved):
        return _Prep(z, a, Q, ok, amp, inner, qh, np.zeros((len(z), 2), complex))
    if lc_log:  # the log host -s ln|w|: Q_host = s a^2 / (2 w^2), holomorphic in w
        w = z - complex(*iface.centre) / ell
        dq = -iface.Rm * math.tan(iface.psi) / ell * a**2 / w**3
        return _Prep(z, a, Q, ok, amp, inner, qh, np.column_stack([dq, 1j * dq]))
    step = 1e-6
    dqh = np.column_stack(
        [
            (
                _host_quadrupole(z + d, a, scene.interface, ell, lc_log)
                - _host_quadrupole(z - d, a, scene.interface, ell, lc_log)
            )
            / (2 * step)
            for d in (step, 1j * step)
        ]
    )
    return _Prep(z, a, Q, ok, amp, inner, qh, dqh)


# ---------------------------------------------------------------- host terms


def _host_terms(prep: _Prep, scene: Scene, ell: float, share: float):
    """Per particle host energy, force (complex Fx + i Fy), torque, the bound, and the choice."""
    n = len(prep.z)
    E, F, T = np.zeros(n), np.zeros(n, complex), np.zeros(n)
    iface, closure = scene.interface, scene.closure
    info = {"kind": "planar", "terms": "none"}
    if iface is None:
        return E, F, T, 0.0, info
    h = np.abs(prep.Q)
    if isinstance(iface, Curved):
        alpha = -np.angle(prep.Q) / 2 - iface.axis
        H0, dc0 = iface.H0 * ell, iface.dc0 * ell
        E = curvature.curvature_energy(dc0, a=prep.a, h=h, alpha=alpha, H0=H0, closure=closure)
        T = curvature.curvature_torque(dc0, a=prep.a, h=h, alpha=alpha) * (0.5 if closure == "paper" else 1.0)
        info = {
            "kind": "curved",
            "terms": f"curvature_energy ({closure} closure)",
            "H0 on pairs": "not modelled" if H0 else "none",
        }
        return np.asarray(E, float), F, np.asarray(T, float), 0.0, info
    w = prep.z - complex(*iface.centre) / ell
    L, phi = np.abs(w), np.angle(w)
    s = iface.Rm * math.tan(iface.psi) / ell

    def terms(lc_log):
        kw = _post_kw(iface, ell, lc_log)
        dc0 = micropost.deviatoric_curvature(L, **kw)
        grad = micropost.curvature_gradient(L, **kw)
        H0 = micropost.mean_curvature(L, **kw)
        axis = np.where(dc0 >= 0, phi, phi + math.pi / 2)
        alpha = -np.angle(prep.Q) / 2 - axis
        e = curvature.curvature_energy(np.abs(dc0), a=prep.a, h=h, alpha=alpha, H0=H0, closure=closure)
        fr = curvature.curvature_force(
            np.abs(dc0), np.sign(dc0) * grad, a=prep.a, h=h, alpha=alpha, closure=closure
        )
        t = curvature.curvature_torque(np.abs(dc0), a=prep.a, h=h, alpha=alpha) * (
            0.5 if closure == "paper" else 1.0
        )
        if not lc_log:  # the mean-curvature term pi a^4 H0^2 / 4 varies with L
            d = 1e-5 * L
            Hp = micropost.mean_curvature(L + d, **kw)
            Hm = micropost.mean_curvature(L - d, **kw)
            fr = fr - math.pi * prep.a**4 * H0 * (Hp - Hm) / (2 * d) / 2
        x = (prep.a / L) ** 2
        e3 = math.pi * s**2 * (-np.log1p(-x) - x - x**2 / 2)
        fr3 = math.pi * s**2 * 2 * x**3 / ((1 - x) * L)
        return np.asarray(e + e3, float), np.asarray(fr + fr3, float), np.asarray(t, float)

    e_log, fr, t = terms(True)
    host_error, kind = 0.0, "log"
    if math.isfinite(iface.lc):
        e_bes, fr_b, t_b = terms(False)
        gap = float(np.sum(np.abs(e_log - e_bes)))
        if gap > share:
            e_log, fr, t, kind = e_bes, fr_b, t_b, "Bessel"
        else:
            host_error = gap
    E, T = e_log, t
    F = (fr - 1j * T / L) * np.exp(1j * phi)  # tangential: E depends on alpha - phi
    info = {
        "kind": "micropost",
        "host": kind,
        "terms": f"curvature_energy ({closure} closure) at the local dc0, H0; the log host's modes n >= 3",
        "log host error": host_error,
    }
    return E, F, T, host_error, info


def _post_bounds(prep: _Prep, iface, ell):
    """Bound on each particle's reflection by the pinned post (see the module docstring)."""
    w = prep.z - complex(*iface.centre) / ell
    L = np.abs(w)
    Rm, Rring = iface.Rm / ell, iface.Rring / ell
    q = np.where(prep.ok, np.abs(prep.Q - prep.Qhost), prep.amp)
    g0 = q * prep.a**2 / L**2
    x = (Rm / L) ** 2
    n = np.arange(1, 200)[:, None]
    modes = np.sum(n * (n + 1) ** 2 * x**n, axis=0)
    log = 0.0 if not math.isfinite(Rring) else 2 * math.pi / math.log(Rring / Rm)
    return 2 * (log * g0**2 + math.pi * g0**2 * modes)


# ---------------------------------------------------------------- pairs


def _far_RP(r, a, order):
    """R, P and their errors from the far-field series (per unit amplitudes)."""
    one, zero = np.ones_like(r), np.zeros_like(r)
    R, eR = bipolar.far_field(r, a, one, zero, zero, zero, order)
    S, eS = bipolar.far_field(r, a, one, one, zero, zero, order)
    return R, S - 2 * R, eR, eS + 2 * eR


def _neglect_bound(r, a, q1, q2):
    R, P, eR, eP = _far_RP(r, a, bipolar.SERIES_ORDER)
    return (q1**2 + q2**2) * (np.abs(R) + eR) + q1 * q2 * (np.abs(P) + eP)


def _tail(prep: _Prep, rc: float, far: bool = False) -> float:
    """Bound on all pairs farther apart than rc (not enumerated), from sums of r^-p over the
    centres beyond rc (``_packing``); with ``far``, on what they leave beyond the leading term
    that ``capsym.scene.far_sums`` sums over them (the r^-8 self part and the pair part's
    r^-12 remainder).

    Footprints hold disjoint disks of radius ``inner`` about their centres, so the centres
    beyond rc number at most (area) / (pi inner^2) per area, and sum_j r^-p over them is at
    most (2 / inner^2) [u^(2-p)/(p-2) + a u^(1-p)/(p-1)], u = rc - 2 a_max, whatever the
    arrangement; the cell sums of where the centres are is usually far less.
    """
    amax = prep.a.max()
    if rc <= 2 * amax:
        return math.inf

    def packing(p):
        return _packing(prep, rc, p)

    q = np.where(prep.ok, np.abs(prep.Q - prep.Qhost), prep.amp)
    qmax = q.max()
    e = np.array([rc])
    R, P, eR, eP = _far_RP(e, np.array([amax]), bipolar.SERIES_ORDER)
    # R(r) <= R(rc) (rc/r)^8 and |P(r)| <= |P(rc)| (rc/r)^4 (one-signed series in (a/r)^2)
    if far:  # the pair part beyond its leading term: <= P~(rc) (rc/r)^12
        pair = far_sums.remainder(rc, amax)[0] * rc**12 * packing(12)
    else:
        pair = (abs(P[0]) + eP[0]) * rc**4 * packing(4)
    per = 2 * q.sum() * qmax * (R[0] + eR[0]) * rc**8 * packing(8) + q.sum() * qmax * pair
    return float(per / 2 * 2)  # each pair counted twice, the self part for both members


def _packing(prep, rc, p):
    """sum_j r_j^-p over centres beyond rc, for every particle: the least of the densest
    packing's bound (see ``_tail``), every particle at rc, and the cell sums of where the
    centres are (``capsym.scene.tail_sums``; computed once per rc for the powers used)."""
    amax, inner = prep.a.max(), prep.inner.min()
    u = rc - 2 * amax
    dense = 2 / inner**2 * (u ** (2 - p) / (p - 2) + amax * u ** (1 - p) / (p - 1))
    if rc not in prep.sums:
        # centres beyond rc now were beyond rc - shift, and r >= r0 rc / (rc + shift) for them:
        # sum r^-p <= (1 + shift / rc)^p sum_{r0 > rc - shift} r0^-p, for any moves within the skin
        shift = prep.shift
        r0 = rc - shift
        raw = tail_sums.beyond(prep.z, r0, _POWERS) if r0 > 0 else {}
        prep.sums[rc] = {q: v * (1 + shift / rc) ** q for q, v in raw.items()}
    cells = prep.sums[rc].get(float(p), math.inf)
    return min(dense, len(prep.z) / rc**p, cells)


def _far_slopes(r, a, order):
    """dR/dr, dP/dr of the far-field series to (a/r)^order, and bounds on their truncation.

    R = sum_k s_k x^k, P = sum_k p_k x^k, x = (a/r)^2, so dF/dr = -(2/r) sum_k k c_k x^k.  Each
    series is one-signed, and so is the neglected part of its slope: it is bounded as
    ``bipolar.far_field`` bounds the energy's, by twice its first term within the derived
    order, or beyond it by the geometric tail with ratio 4 x (the growth of the coefficients),
    here of k c_k x^k: sum_{k >= K} k t_K (4x)^(k - K) = t_K [K / (1 - 4x) + 4x / (1 - 4x)^2]."""
    self_part, pair_part = bipolar._far_coefficients()
    keep = order // 2 + 1
    x = (a / r) ** 2
    out = []
    for c in (self_part, pair_part):
        slope = 0 * x
        for k in range(keep - 1, 0, -1):
            slope = slope * x + k * c[k]
        slope = -(2 / r) * slope * x
        nxt = next((k for k in range(keep, len(c)) if c[k]), None)
        if nxt is not None:
            err = 2 * (2 / r) * nxt * abs(c[nxt]) * x**nxt
        else:
            K, y = len(c), 4 * x
            tK = abs(c[-1]) * x ** (K - 1) * y  # the first term beyond the derived ones
            err = 2 * (2 / r) * tK * (K / (1 - y) + y / (1 - y) ** 2)
        out += [slope, err]
    dR, eR, dP, eP = out
    return dR, dP, eR, eP


def _pair_values(method, order, r, a, q1, q2, theta):
    """Energy, dE/dr, dE/dtheta, the two Wirtinger derivatives, the error, and the errors of
    R, P and of the radial forces of the self and symmetric pairs (for the force bounds)."""
    one, zero = np.ones_like(r), np.zeros_like(r)
    if method == "series":
        R, P, eR, eP = _far_RP(r, a, order)
        dR, dP, edR, edP = _far_slopes(r, a, order)
        eFR, eFS = edR, edP + 2 * edR  # the symmetric pair's force is -(P' + 2 R')
    else:
        R, eR = pairs.energy(r, a=a, h1=one, h2=zero, error=True)
        S, eS = pairs.energy(r, a=a, h1=one, h2=one, error=True)
        P, eP = S - 2 * R, eS + 2 * eR
        with warnings.catch_warnings():
            # capsym.bipolar stores the complex step's error estimates in a real array (harmless)
            warnings.simplefilter("ignore", np.exceptions.ComplexWarning)
            fR, eFR = pairs.force(r, a=a, h1=one, h2=zero)
            fS, eFS = pairs.force(r, a=a, h1=one, h2=one)
        dR, dP = -fR, -(fS - 2 * fR)
    e4 = np.exp(4j * theta)
    mix = q1 * q2 * e4
    E = (np.abs(q1) ** 2 + np.abs(q2) ** 2) * R + mix.real * P
    dE_dr = (np.abs(q1) ** 2 + np.abs(q2) ** 2) * dR + mix.real * dP
    dE_dth = (4j * mix).real * P
    W1 = np.conj(q1) * R + q2 * e4 * P / 2
    W2 = np.conj(q2) * R + q1 * e4 * P / 2
    err = (np.abs(q1) ** 2 + np.abs(q2) ** 2) * eR + np.abs(q1 * q2) * eP
    errs = tuple(np.abs(np.real(v)) * np.ones_like(r) for v in (eR, eP, eFR, eFS))
    return E, dE_dr, dE_dth, W1, W2, err, errs


# ---------------------------------------------------------------- clusters


def _components(n, edges):
    """The connected groups (two members or more) of the graph on n nodes with these edges."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    e = np.asarray(list(edges) if not isinstance(edges, np.ndarray) else edges, int).reshape(-1, 2)
    graph = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    order = np.argsort(label, kind="stable")
    cuts = np.flatnonzero(np.diff(label[order])) + 1
    return [g.tolist() for g in np.split(order, cuts) if len(g) > 1]


def _labels(n, groups):
    label = np.arange(n)
    for g in groups:
        label[g] = g[0]
    return label


def _three_body(prep, qe, i_idx, j_idx, r, cluster_of, g_tail=0.0, cache=None):
    """72 pi sum_i a_i^4 sum_{j != k} w_ij w_ik over triples not all in one cluster,
    w_ij = |Q_j| a_j^2 / r_ij^4; g_tail bounds each particle's sum over unenumerated j.
    ``cache`` (a dict) keeps the sums over every pair between calls on the same pairs."""
    n = len(prep.z)
    cache = {} if cache is None else cache
    if "w" not in cache:
        w_ij = qe[j_idx] * prep.a[j_idx] ** 2 / r**4
        w_ji = qe[i_idx] * prep.a[i_idx] ** 2 / r**4
        g = scatter.at_ends(i_idx, j_idx, w_ij, w_ji, n)
        h = scatter.at_ends(i_idx, j_idx, w_ij**2, w_ji**2, n)
        cache["w"], cache["gh"] = (w_ij, w_ji), (g, h)
    (w_ij, w_ji), (g, h) = cache["w"], cache["gh"]
    same = np.flatnonzero(cluster_of[i_idx] == cluster_of[j_idx])  # the pairs inside a cluster
    i, j, wi, wj = i_idx[same], j_idx[same], w_ij[same], w_ji[same]
    gc = scatter.at_ends(i, j, wi, wj, n)
    hc = scatter.at_ends(i, j, wi**2, wj**2, n)
    g = g + g_tail
    return float(_THREE_BODY * np.sum(prep.a**4 * ((g**2 - h) - (gc**2 - hc))))


def _cluster_solve(scene, members, ell, tol_share):
    iface = scene.interface
    ps = [scene.particles[k] for k in members]
    scaled = [Particle(p.shape.moved((0.0, 0.0)), p.height, p.free) for p in ps]
    scaled = [_scaled(p, ell) for p in scaled]
    host, container, extra = None, None, 0.0
    if isinstance(iface, Curved):
        host = Saddle(iface.dc0 * ell, iface.axis)
        a = np.array([p.shape.size for p in scaled])
        extra = float(
            np.sum(math.pi * a**4 * (iface.H0 * ell) ** 2 / 4)
        )  # the mean-curvature terms, per particle
    elif isinstance(iface, Micropost):
        if math.isfinite(iface.lc):
            raise SceneError(
                "interface.lc: a cluster solve near the post needs lc = inf (the meniscus solver has no gravity)"
            )
        c = (iface.centre[0] / ell, iface.centre[1] / ell)
        host = PostHost(iface.Rm / ell, iface.psi, iface.Hm / ell, c)
        if math.isfinite(iface.Rring):
            container = Circle(c, iface.Rring / ell)
    first = solve(scaled, host=host, container=container, tol=1e-6)
    rel = min(1e-6, max(1e-13, tol_share / max(abs(first.energy), 1e-300)))
    sol = first if rel >= 1e-6 else solve(scaled, host=host, container=container, tol=rel)
    return sol, extra


def _scaled(p: Particle, ell: float) -> Particle:
    """The particle with lengths divided by ell (shape and data)."""
    from capsym.meniscus import Ellipse, Polygon
    from capsym.meniscus.heights import EllipticQuadrupole, Function

    s = p.shape
    c = (s.centre[0] / ell, s.centre[1] / ell)
    if isinstance(s, Circle):
        shape = Circle(c, s.radius / ell)
    elif isinstance(s, Ellipse):
        shape = Ellipse(c, s.a / ell, s.b / ell, s.angle)
    elif isinstance(s, Polygon):
        shape = Polygon(np.asarray(s.vertices) / ell, s.corner_radius / ell, rounding=s.rounding)
    else:
        raise SceneError(f"particles: a {type(s).__name__} footprint is not modelled by scenes")

    def height(hh):
        if isinstance(hh, _Sum):
            return _Sum(tuple(height(x) for x in hh.parts))
        if isinstance(hh, Constant):
            return Constant(hh.value / ell)
        if isinstance(hh, Undulation):
            return Undulation(hh.n, hh.amplitude / ell, hh.phase)
        if isinstance(hh, EllipticQuadrupole):
            return EllipticQuadrupole(hh.H / ell)
        if isinstance(hh, Function):
            return Function(lambda th, f=hh.function: np.asarray(f(th)) / ell)
        raise SceneError(f"particles: contact-line data {hh!r} cannot be scaled")

    return Particle(shape, height(p.height), p.free)


# ---------------------------------------------------------------- compile


class StalePlan(Exception):
    """A plan's choices no longer meet the tolerance at the scene given: compile afresh."""


def compile(scene: Scene, *, tol=None, relative=None, plan=None, skin=0.0, _scale=None) -> Model:
    """Compile a scene into the cheapest model whose error bound meets ``tol``.

    Parameters
    ----------
    scene : Scene
    tol : float, optional
        Energy tolerance: absolute in J, or relative to the energy with ``relative=True``
        (defaults: the scene's own ``tol`` and ``relative``).
    relative : bool, optional
    plan : dict, optional
        ``model.plan`` of an earlier compile of the same particles (moved by at most its
        ``skin``): every choice (pairs enumerated, neglected, clustered, series orders,
        triples, the post's and the host modes' treatment) is kept and only the numbers and
        every bound are re-evaluated here, at this scene's positions, so the bound is as
        honest as a fresh compile's; raises ``StalePlan`` when a particle moved beyond the
        skin or the bound no longer meets ``tol``.
    skin : float
        Distance (m) the particles may move before this model's plan is stale: pairs up to
        the neighbour radius plus twice the skin are enumerated, so that the bound on the
        pairs left out (recomputed at each evaluation) covers every pair not listed.

    Returns
    -------
    Model
        ``.energy()`` (J), ``.forces()`` (N, (N, 2)), ``.torques()`` (N m), ``.error_bound``
        (J, at most the absolute tolerance), ``.explain()``.

    Examples
    --------
    >>> from capsym.meniscus import Circle, Particle, quadrupole
    >>> from capsym.scene import Scene
    >>> s = Scene([Particle(Circle((0, 0), 1e-5), quadrupole(1e-7)), Particle(Circle((4e-5, 0), 1e-5), quadrupole(1e-7))])
    >>> m = compile(s, tol=1e-6, relative=True)
    >>> from capsym import pair
    >>> exact = pair.energy(4.0, a=1.0, h1=0.01, h2=0.01) * 0.072 * 1e-10
    >>> bool(abs(m.energy() - exact) <= m.error_bound <= 1e-6 * abs(exact))
    True
    """
    import time

    if not isinstance(scene, Scene):
        raise SceneError(f"scene: expected a capsym.scene.Scene; got {scene!r}")
    tol = scene.tol if tol is None else tol
    relative = scene.relative if relative is None else relative
    if isinstance(tol, bool) or not isinstance(tol, int | float) or not (math.isfinite(tol) and tol > 0):
        raise SceneError(f"tol: expected a number > 0; got {tol!r}")
    if relative and not tol < 1:
        raise SceneError(f"tol: a relative tolerance must be < 1; got {tol}")
    if isinstance(skin, bool) or not isinstance(skin, int | float) or not (math.isfinite(skin) and skin >= 0):
        raise SceneError(f"skin: expected a distance >= 0 (m); got {skin!r}")
    t0, c0 = time.perf_counter(), time.process_time()
    sizes = np.array([p.shape.size for p in scene.particles])
    ell = float(sizes.min())
    unit = scene.gamma * ell**2
    iface = scene.interface
    prep = _prepare(scene, ell, lc_log=not (isinstance(iface, Micropost) and math.isfinite(iface.lc)))
    if plan is not None:  # the tail sums of the plan: computed once, for every move within its skin
        prep.sums, prep.shift = dict(plan["sums"]), 2 * plan["skin"] / ell
    else:
        prep.shift = 2 * skin / ell
    n = len(prep.z)
    qe = np.where(prep.ok, np.abs(prep.Q - prep.Qhost), prep.amp)
    if plan is not None:
        moved = np.abs(prep.z - plan["z"]).max() if n else 0.0
        if len(plan["z"]) != n or moved > plan["skin"] / ell * (1 + 1e-12):
            raise StalePlan("a particle moved beyond the plan's skin")

    # the scale of the energy, for a relative tolerance: host terms and the nearest pairs' leading terms
    from scipy.spatial import cKDTree

    if plan is None:  # (a plan has its scale and its pairs)
        E_host, F_host, T_host, _, _ = _host_terms(prep, scene, ell, math.inf)
        tree = cKDTree(np.column_stack([prep.z.real, prep.z.imag]))
    if plan is not None:
        tol_abs = plan["tol_abs"]
    elif relative and _scale is not None:
        tol_abs = tol * _scale
    elif relative:
        span0 = float(np.ptp(prep.z.real) + np.ptp(prep.z.imag)) + 2 * prep.a.max()
        scale = abs(float(np.sum(E_host)))
        for reach in (min(span0, 20 * prep.a.max()), span0):
            near = tree.query_pairs(reach, output_type="ndarray")
            if len(near):
                i, j = near.T
                d = prep.z[j] - prep.z[i]
                a_ij = np.maximum(prep.a[i], prep.a[j])
                # particles outside the pair law count as quadrupoles of their largest height
                qq = np.where(prep.ok, prep.Q - prep.Qhost, prep.amp)
                qi, qj = qq[i], qq[j]
                R, P, _, _ = _far_RP(np.abs(d), a_ij, bipolar.SERIES_ORDER)
                lead = (np.abs(qi) ** 2 + np.abs(qj) ** 2) * R + (qi * qj * np.exp(4j * np.angle(d))).real * P
                scale = max(scale, abs(float(np.sum(lead))))
            if scale > 0:
                break
        if scale == 0 and n == 1 and iface is None:
            scale = 0.0  # one particle on a planar interface: the energy is zero, exactly
        elif scale == 0:
            raise SceneError(
                "tol: a relative tolerance needs a non-zero energy; this scene's is zero to leading order (give an absolute tol)"
            )
        tol_abs = tol * scale
    else:
        tol_abs = tol / unit

    parts = [
        k
        for k in _SHARES
        if not ((k == "host" and iface is None) or (k == "post" and not isinstance(iface, Micropost)))
    ]
    total = sum(_SHARES[k] for k in parts)
    share = {k: tol_abs * _SHARES[k] / total for k in parts}
    spent = dict.fromkeys(parts, 0.0)

    host_share = share.get("host", math.inf)
    if plan is not None:  # keep the plan's host: the log one (its error counted) or the Bessel one
        host_share = -1.0 if plan["host"] == "Bessel" else math.inf
    E_host, F_host, T_host, host_err, host_info = _host_terms(prep, scene, ell, host_share)
    if "host" in spent:
        spent["host"] = host_err
    post_b = _post_bounds(prep, iface, ell) if isinstance(iface, Micropost) else np.zeros(n)

    # free circles of one radius: the pairs not listed keep their leading term (far_sums)
    far_mode = bool(prep.ok.all() and np.allclose(prep.a, prep.a[0], rtol=1e-12)) if n else False
    # neighbour radius: the tail of unenumerated pairs within half the neglect share
    span = float(np.ptp(prep.z.real) + np.ptp(prep.z.imag)) + 2 * prep.a.max() + 1
    rc = max(_NEGLECT_MIN * prep.a.max(), 2.5 * prep.a.max())
    if n <= _ALL_PAIRS:
        rc = span  # few particles: every pair is enumerated, nothing is left to the packing bound

    g_each = None

    def three_tail(rc):
        # the unenumerated part of every g_i = sum_j |Q_j| a_j^2 / r_ij^4:
        # 72 pi sum_i a_i^4 ((g_i + t)^2 - g_i^2) <= 72 pi a_max^4 t sum_i (2 g_i + t)
        nonlocal g_each
        if g_each is None:  # each g_i: the pairs within 8 sizes from the tree, the rest by cells
            r_g = 8 * prep.a.max()
            w = qe * prep.a**2
            pairs = tree.query_pairs(r_g, output_type="ndarray")
            g_each = tail_sums.beyond(prep.z, r_g, [4], weights=w, each=True)[4]
            if len(pairs):
                i, j = pairs.T
                r4 = np.abs(prep.z[j] - prep.z[i]) ** -4
                g_each = g_each + scatter.at_ends(i, j, w[j] * r4, w[i] * r4, n)
        t = float(qe.max() * prep.a.max() ** 2 * _packing(prep, rc, 4))
        return _THREE_BODY * prep.a.max() ** 4 * t * float(np.sum(2 * g_each + t))

    if plan is not None:
        rc, span = plan["rc"], plan["span"]
    else:
        # the least rc of the ladder rc0 1.5^k whose tails fit, searched from the top down: the
        # cell sums cost least at large rc, and the search stops at the first that does not fit
        ladder = [rc]
        while ladder[-1] < span:
            ladder.append(ladder[-1] * 1.5)
        rc = ladder[-1]
        for trial in reversed(ladder[:-1]):
            if (
                _tail(prep, trial, far_mode) > share["neglected"] / 2
                or three_tail(trial) > share["three-body"] / 4
            ):
                break
            rc = trial
    tail = 0.0 if rc >= span else _tail(prep, rc, far_mode)
    if plan is not None:
        ij = plan["ij"]
    elif n <= 1:
        ij = np.zeros((0, 2), int)
    elif rc >= span:  # every pair, so that none is left out wherever they move
        ij = np.array(np.triu_indices(n, 1)).T
    else:  # a Verlet list: pairs beyond rc + 2 skin now stay beyond rc while each moves by the skin
        ij = tree.query_pairs(rc + 2 * skin / ell, output_type="ndarray")
    i_idx, j_idx = (ij[:, 0], ij[:, 1]) if len(ij) else (np.zeros(0, int), np.zeros(0, int))
    d = prep.z[j_idx] - prep.z[i_idx]
    r, theta = np.abs(d), np.angle(d)
    a_pair = np.maximum(prep.a[i_idx], prep.a[j_idx])
    law = prep.ok[i_idx] & prep.ok[j_idx] & np.isclose(prep.a[i_idx], prep.a[j_idx], rtol=1e-12)
    far = r >= _NEGLECT_MIN * a_pair
    if plan is not None:
        neglected = plan["neglected"]
        if np.any(neglected & ~far):
            raise StalePlan("a neglected pair came closer than its bound holds")
    # the neglect bound where it is used: the far pairs (the neglected ones with a plan)
    candidates = neglected if plan is not None else far
    bound = np.full(len(r), np.inf)
    bound[candidates] = _neglect_bound(
        r[candidates], a_pair[candidates], qe[i_idx[candidates]], qe[j_idx[candidates]]
    )
    if plan is None:
        # neglect the smallest bounds first until half the neglect share is used
        order = np.argsort(np.where(far, bound, np.inf))
        cum = np.cumsum(bound[order])
        take = order[: np.searchsorted(cum, share["neglected"] / 2 - tail, side="right")]
        neglected = np.zeros(len(r), bool)
        neglected[take[far[take]]] = True
    spent["neglected"] = float(tail + bound[neglected].sum())
    # the forces' and torques' error bounds (``capsym.scene.gradient_bounds``), per particle
    qa = np.where(prep.ok, np.abs(prep.Q), prep.amp)
    dq = np.hypot(np.abs(prep.dQhost[:, 0]), np.abs(prep.dQhost[:, 1]))
    fb_neg, tb_neg = gradient_bounds.neglected(
        n, i_idx[neglected], j_idx[neglected], r[neglected], a_pair[neglected], qe, qa, dq
    )
    fb_tail, tb_tail = (np.zeros(n), np.zeros(n))
    if tail > 0:
        fb_tail, tb_tail = gradient_bounds.tail(
            n,
            rc,
            prep.a.max(),
            qe,
            qa,
            dq,
            lambda p: _packing(prep, rc, p),
            pair_rest=far_sums.remainder(rc, prep.a.max()) if far_mode else None,
        )
    fb_pairs, tb_pairs = np.zeros(n), np.zeros(n)

    # clusters: pairs the pair law cannot take, then by distance until the three-body bound fits
    must = ~neglected & ~law
    g_tail = 0.0 if rc >= span else float(qe.max() * prep.a.max() ** 2 * _packing(prep, rc, 4))
    groups, chosen = [], None
    # the hop gains between the particles (and the post), built once for every bound that uses them
    graphs = {}

    def pair_graph(with_post):
        if with_post not in graphs:
            if with_post:
                c = complex(*iface.centre) / ell
                graphs[True] = post_reflection.graph(
                    prep.a, i_idx, j_idx, r, np.abs(prep.z - c), iface.Rm / ell, iface.Rring / ell
                )
            elif isinstance(iface, Micropost) and pair_graph(True) is not False:
                graphs[False] = pair_graph(True)  # its particle block
            else:
                graphs[False] = post_reflection.graph(prep.a, i_idx, j_idx, r)
        return graphs[with_post]

    # each particle's sum of (a_max / r)^4 over the pairs not listed, for the reflections' bounds
    tail_row = 0.0 if rc >= span else prep.a.max() ** 4 * _packing(prep, rc, 4)

    def three_rest():
        t_tail = min(prep.a.max() / rc, 0.25)
        return three_body.rest_bound(
            prep.a, qe, i_idx, j_idx, r, tail_row, t_tail=t_tail, built=pair_graph(False)
        )

    # free circles of one kind far enough apart: the three-body term computed, the rest bounded
    three = None
    alternatives = {}  # the least bound of the choices not taken (for the floor of an unreachable tol)
    if plan is not None:
        if must.any() and plan["three"] is not None:
            raise StalePlan("a pair outside the pair law")
        groups, chosen = plan["groups"], plan["chosen"]
        if plan["three"] is not None:
            rest = three_rest()
            near = plan["three"]["near"]  # the pairs whose triples are computed
            three = {
                **plan["three"],
                "rest": rest,
                "uncomputed": three_body.leading_bound(prep.a, qe, i_idx, j_idx, r, near, g_tail),
            }
    elif prep.ok.all() and not must.any() and n > 2:
        # every triple of listed pairs by mode sums (``three_body.mode_sums``); the others'
        # leading term bounded (through the unlisted pairs only), and the rest
        rest = three_rest()
        every = np.ones(len(r), bool)
        uncomputed = three_body.leading_bound(prep.a, qe, i_idx, j_idx, r, every, g_tail)
        alternatives["three-body"] = rest + uncomputed
        summed = {
            "mode sums": True,
            "rest": rest,
            "uncomputed": uncomputed,
            "radius": math.inf,
            "near": every,
        }
        if rest + uncomputed <= share["three-body"] * 0.9:  # the modes' tail comes on top
            three, chosen = summed, "none: the three-body term is computed"
    # which parts met their share: one that did not has had every choice tried (its bound is a
    # floor on what this scene can reach, whatever the tolerance)
    fitted = {"three-body": True, "post": True, "host": True}
    host_floor = 0.0  # the host modes' bound (the log-versus-Bessel gap is not a floor)
    host_all = math.inf
    searched = three is None and plan is None
    if searched:
        fitted["three-body"] = False
    tb_cache = {}
    for radius in () if not searched else (None, *_CLUSTER_RADII, math.inf):
        if radius is None:
            edges = must
        elif math.isfinite(radius):
            edges = must | (~neglected & (r < radius * a_pair))
        else:  # all enumerated pairs: the neglected ones' triples too
            edges = np.ones(len(r), bool)
        trial = _components(n, np.column_stack([i_idx[edges], j_idx[edges]]))
        if any(len(g) > _MAX_CLUSTER for g in trial):
            break
        groups, chosen = trial, radius
        if (
            _three_body(prep, qe, i_idx, j_idx, r, _labels(n, groups), g_tail, tb_cache)
            <= share["three-body"]
        ):
            fitted["three-body"] = True
            break
    if (
        searched
        and not fitted["three-body"]
        and alternatives.get("three-body", math.inf)
        < _three_body(prep, qe, i_idx, j_idx, r, _labels(n, groups), g_tail, tb_cache)
    ):
        # neither fits, and the triples computed leave less than the largest clusters: compute them
        three = summed
        groups, chosen = [], "none: the three-body term is computed"
    # the post: its reflection computed where the particles are free circles that need no
    # cluster, else particles whose reflection bound does not fit are solved with it
    post = None
    post_planned = plan is None or plan["post"]
    if isinstance(iface, Micropost) and prep.ok.all() and not must.any() and post_planned:
        c = complex(*iface.centre) / ell
        Rm, Rring = iface.Rm / ell, iface.Rring / ell
        graph = pair_graph(True)
        rest_p = post_reflection.rest_bound(
            prep.a,
            qe,
            i_idx,
            j_idx,
            r,
            np.abs(prep.z - c),
            Rm,
            Rring,
            tail_row,
            min(prep.a.max() / rc, 0.25),
            graph,
        )
        alternatives["post"] = rest_p
        if groups:
            pass  # computed only with no cluster: its bound is the alternative to the solves
        elif rest_p <= share["post"] * 0.9 or plan is not None:  # the modes' tail comes on top
            post = {"centre": c, "Rm": Rm, "Rring": Rring, "rest": rest_p}
    if isinstance(iface, Micropost) and post is None:
        member = np.zeros(n, bool)
        for g in groups:
            member[g] = True
        root = np.sqrt(np.where(member, 0.0, post_b))
        acc, post_members = float(root.sum()), []
        for k in () if plan is not None else np.argsort(-root):
            if acc**2 <= share["post"] or len(post_members) >= _MAX_CLUSTER or root[k] == 0:
                break
            post_members.append(int(k))
            acc -= float(root[k])
        spent["post"] = max(acc, 0.0) ** 2  # (sum_k sqrt(B_k))^2: each reflection and its cross terms
        fitted["post"] = plan is not None or spent["post"] <= share["post"]
        if not fitted["post"] and not groups and alternatives.get("post", math.inf) < spent["post"]:
            # neither fits, and the reflections computed leave less than the most solved: compute them
            c = complex(*iface.centre) / ell
            post = {
                "centre": c,
                "Rm": iface.Rm / ell,
                "Rring": iface.Rring / ell,
                "rest": alternatives["post"],
            }
            post_members = []
        elif post_members:
            groups = _merge(groups, post_members)
    cluster_of = _labels(n, groups)
    hi, hi_radius = None, 0.0
    if isinstance(iface, Micropost) and prep.ok.all():
        # the host's modes n >= 3 about each particle: their direct interactions computed for
        # the pairs closer than r_hi (on the log host), the rest of their interactions bounded
        c = complex(*iface.centre) / ell
        s_post = iface.Rm * math.tan(iface.psi) / ell
        L_post = np.abs(prep.z - c)
        args = (prep.a, prep.Q - prep.Qhost, qe, i_idx, j_idx, r, prep.z, c, s_post, iface.Rm / ell)
        kw = {"tail_row": tail_row, "t_tail": min(prep.a.max() / rc, 0.25)}
        kw["built"] = pair_graph(True)
        best = (math.inf, None)
        radii = (0.0,) if math.isfinite(iface.lc) else (0.0, 12.0, 24.0, 48.0, 96.0)
        if plan is not None:
            radii = (plan["host modes radius"],)
        masks = [r < r_hi * prep.a.max() for r_hi in radii]
        for r_hi, near, b in zip(
            radii, masks, host_modes.bounds(*args, iface.Rring / ell, **kw, masks=masks), strict=True
        ):
            if near.any() and math.isfinite(b):
                b += host_modes.direct_tail(prep.a, qe, i_idx[near], j_idx[near], r[near], L_post, s_post)
            if r_hi == 0.0:
                host_all = b  # nothing computed: a bound on all the host modes' interactions
            if b < best[0] or plan is not None:
                best, hi_radius = (b, near), r_hi
            if b <= share["host"] * 0.5:
                break
        else:  # every radius tried
            fitted["host"] = plan is not None
        b, near = best
        host_info["host modes n >= 3"] = (
            "not bounded (particles closer than 3 radii, or a / L above 1/2)"
            if not math.isfinite(b)
            else f"direct terms computed for {int(near.sum())} pairs, the rest bounded"
            + (" (the log host's modes: lc is finite)" if math.isfinite(iface.lc) else "")
        )
        if math.isfinite(b):
            spent["host"] += b
            host_floor = b
            if near.any():
                hi = (c, s_post, near)
    in_cluster = cluster_of[i_idx] == cluster_of[j_idx]
    if (
        plan is None
        and _EARLY_CHECK
        and relative
        and not groups
        and far.all()
        and "three-body" in alternatives
    ):
        # before the evaluation: what no choice removes against an upper bound on |E|, from
        # the host terms and bounds on the magnitude of everything else
        floor0 = {k: alternatives.get(k, 0.0) for k in ("three-body", "post") if not fitted[k]}
        floor0["host"] = 0.0 if fitted["host"] else host_floor
        floor0 = {k: v for k, v in floor0.items() if v > 0}
        E_hi = abs(float(np.sum(E_host))) + float(np.sum(bound)) + (0.0 if rc >= span else _tail(prep, rc))
        E_hi += alternatives["three-body"] + three_body.leading_bound(
            prep.a, qe, i_idx, j_idx, r, np.zeros(len(r), bool), g_tail
        )
        if isinstance(iface, Micropost):
            E_hi += float(np.sum(np.sqrt(post_b))) ** 2 + host_all
        if math.isfinite(E_hi) and sum(floor0.values()) > tol * E_hi * (1 + 1e-9):
            raise _unreachable(tol, relative, floor0, unit, (0.0, E_hi), floor=True, estimated="evaluation")
    if three is None:
        spent["three-body"] = _three_body(prep, qe, i_idx, j_idx, r, cluster_of, g_tail, tb_cache)
    else:  # every triple of listed pairs, less those inside a cluster (solved)
        Qe = prep.Q - prep.Qhost
        budget3 = max(share["three-body"] - three["rest"] - three["uncomputed"], 0.0) / 2
        E3, grad3, W3, mode_tail = three_body.mode_sums(prep.z, prep.a, Qe, i_idx, j_idx, budget3)
        ci, cj, ck = _listed_inside(n, groups, i_idx, j_idx)
        if len(ci):
            e_in, g_in, w_in, _ = three_body.energy(prep.z, prep.a, Qe, ci, cj, ck)
            E3, grad3, W3 = E3 - e_in, grad3 - g_in, W3 - w_in
        spent["three-body"] = three["rest"] + three["uncomputed"] + mode_tail
        deg = np.bincount(np.concatenate([i_idx, j_idx]), minlength=n)
        n_triples = int(np.sum(deg * (deg - 1) // 2)) - len(ci)
    t1, c1 = time.perf_counter(), time.process_time()

    # pairs kept: series at the lowest order within each pair's share, else exact
    kept = ~neglected & ~in_cluster
    n_kept = int(kept.sum())
    per = share["pairs"] / max(n_kept, 1)
    method = np.full(len(r), _NEGLECTED, dtype=np.int8)  # codes: see _method_name
    method[in_cluster] = _CLUSTER
    E, F, T = float(np.sum(E_host)), F_host.copy(), T_host.copy()
    pair_err = 0.0
    remaining = kept.copy()
    counts = {}
    for ordr in () if plan is not None else _ORDERS:
        idx = np.flatnonzero(remaining)
        if not len(idx):
            break
        q1, q2 = qe[i_idx[idx]], qe[j_idx[idx]]
        _, _, _, _, _, e_true = _far_errors(r[idx], a_pair[idx], q1, q2, ordr)
        fit = idx[(e_true <= per) & far[idx]]  # the series' error is stated for a / r <= 1/4
        method[fit] = ordr
        remaining[fit] = False
    method[remaining] = _EXACT
    if plan is not None:
        if np.any((plan["method"] == _CLUSTER) != in_cluster):
            raise StalePlan("the clusters changed")
        method = plan["method"]
    kept_idx = np.flatnonzero(kept)
    by_method = kept_idx[np.argsort(method[kept_idx], kind="stable")]
    codes, starts = np.unique(method[by_method], return_index=True)
    groups_by_method = np.split(by_method, starts[1:]) if len(by_method) else []
    for code, idx in zip(codes, groups_by_method, strict=True):
        m = _method_name(code)
        kind, ordr = ("series", int(code)) if code > 0 else ("exact", 0)
        i, j = i_idx[idx], j_idx[idx]
        q1, q2 = prep.Q[i] - prep.Qhost[i], prep.Q[j] - prep.Qhost[j]
        e, dr, dth, W1, W2, err, errs = _pair_values(kind, ordr, r[idx], a_pair[idx], q1, q2, theta[idx])
        fk, tk = gradient_bounds.kept_pairs(n, i, j, r[idx], qe, qa, dq, *errs)
        fb_pairs += fk
        tb_pairs += tk
        E += float(np.sum(e))
        pair_err += float(np.sum(err))
        u = np.exp(1j * theta[idx])
        grad2 = dr * u + dth * 1j * u / r[idx]  # dE/dx2 + i dE/dy2 from the geometry
        f2 = -grad2
        # the effective quadrupoles move with the host: dE/dx_k = 2 Re(W_k dQe_k/dx)
        for side, W, k in ((1, W1, i), (2, W2, j)):
            dx = 2 * np.real(W * -prep.dQhost[k, 0])
            dy = 2 * np.real(W * -prep.dQhost[k, 1])
            geo = f2 if side == 2 else -f2
            f = geo - (dx + 1j * dy)
            F += scatter.at(k, f, n)
            # torque: dQe/dalpha = -2 i Q
            T += scatter.at(k, -2 * np.real(W * (-2j) * prep.Q[k]), n)
        counts[m] = len(idx)
    if far_mode and rc < span:
        # the pairs not listed: their leading term summed (far_sums), the rest in ``tail``
        cq = np.conj(prep.Q - prep.Qhost) * prep.a**2
        phi4, phi5, e4, e5 = far_sums.leading_sums(prep.z, cq, i_idx, j_idx, rc)
        W = -6 * math.pi * prep.a**2 * np.conj(phi4)
        E += far_sums.pair_energy(cq, phi4)
        F -= (
            np.conj(48 * math.pi * cq * phi5)
            + 2 * np.real(W * -prep.dQhost[:, 0])
            + 2j * np.real(W * -prep.dQhost[:, 1])
        )
        T -= 2 * np.real(W * (-2j) * prep.Q)
        pair_err += float(6 * math.pi * np.sum(np.abs(cq) * e4))
        eW = 6 * math.pi * prep.a**2 * e4
        fb_pairs += 48 * math.pi * np.abs(cq) * e5 + 2 * eW * dq
        tb_pairs += 4 * eW * np.abs(prep.Q)
        counts["far pairs (leading term summed)"] = n * (n - 1) // 2 - len(r)
    spent["pairs"] = pair_err
    if hi is not None:
        c, s_post, near = hi
        Qe = prep.Q - prep.Qhost
        D = host_modes.data(prep.z, prep.a, Qe, c, s_post)
        Eh, gradh, Wh = host_modes.direct(prep.z, prep.a, D, c, i_idx[near], j_idx[near])
        E += Eh
        F -= gradh + 2 * np.real(Wh * -prep.dQhost[:, 0]) + 2j * np.real(Wh * -prep.dQhost[:, 1])
        T -= 2 * np.real(Wh * (-2j) * prep.Q)
        counts["host modes (pairs)"] = int(near.sum())
    if post is not None:
        Ep, gradp, Wp, tail_p = post_reflection.energy(
            prep.z, prep.a, prep.Q - prep.Qhost, post["centre"], post["Rm"], post["Rring"]
        )
        spent["post"] = post["rest"] + tail_p
        E += Ep
        F -= gradp + 2 * np.real(Wp * -prep.dQhost[:, 0]) + 2j * np.real(Wp * -prep.dQhost[:, 1])
        T -= 2 * np.real(Wp * (-2j) * prep.Q)
    if three is not None:
        E += E3
        F -= grad3 + 2 * np.real(W3 * -prep.dQhost[:, 0]) + 2j * np.real(W3 * -prep.dQhost[:, 1])
        T -= 2 * np.real(W3 * (-2j) * prep.Q)
        counts["three-body triples"] = n_triples

    # before any cluster solve: is the tolerance out of reach whatever is solved?
    floor = {
        k: host_floor if k == "host" else min(spent[k], alternatives.get(k, 0.0))
        for k, ok in fitted.items()
        if not ok
    }
    floor = {k: v for k, v in floor.items() if v > 0}  # what no choice of this compiler removes
    if plan is None and groups and _EARLY_CHECK:
        E_range = None
        if relative and not must.any():
            E_range = _energy_range(
                prep,
                qe,
                E,
                spent,
                (i_idx, j_idx, r, theta, a_pair),
                in_cluster & ~neglected,
                g_tail,
                three,
                cluster_of,
                post,
                post_b,
                tb_cache,
            )
        reach = tol_abs if not relative else (tol * E_range[1] if E_range else math.inf)
        if sum(floor.values()) > reach * (1 + 1e-9):
            raise _unreachable(tol, relative, floor, unit, E_range, floor=True, estimated=True)
        if relative and E_range and _scale is None and E_range[0] > 0 and tol_abs > tol * E_range[0]:
            # the first estimate of the energy's scale may be too large: plan again with a lower
            # bound on |E| (before the solves, so that none is made twice)
            return compile(scene, tol=tol, relative=True, skin=skin, _scale=E_range[0])

    # cluster solves: replace their members' host terms and intra-cluster pairs
    clusters, cluster_force_errors = [], []
    for g in groups:
        sol, extra = _cluster_solve(scene, g, ell, share["clusters"] / max(len(groups), 1))
        g = np.asarray(g)
        E += sol.energy + extra - float(np.sum(E_host[g]))
        F[g] += sol.forces[:, 0] + 1j * sol.forces[:, 1] - F_host[g]
        T[g] += sol.torques - T_host[g]
        clusters.append(
            {
                "members": [int(k) for k in g],
                "energy": float(sol.energy),
                "error": float(sol.error),
                "nodes": int(np.sum(sol.nodes)),
            }
        )
        pair_err += float(sol.error)
        cluster_force_errors.append(float(sol.force_error))
    spent["clusters"] = float(sum(c["error"] for c in clusters))
    bound = float(sum(spent.values()))
    # the parts bounded in energy only: their forces and torques estimated
    spacing = np.full(n, math.inf)
    if len(r):
        np.minimum.at(spacing, i_idx, r)
        np.minimum.at(spacing, j_idx, r)
    if isinstance(iface, Micropost):
        spacing = np.minimum(spacing, np.abs(prep.z - complex(*iface.centre) / ell))
    est = sum(spent.get(k, 0.0) for k in ("three-body", "post", "host"))
    fb_est, tb_est = gradient_bounds.estimate(est, spacing) if est > 0 else (np.zeros(n), np.zeros(n))
    fb_cl, tb_cl = np.zeros(n), np.zeros(n)
    for g, sol_err in zip(groups, cluster_force_errors, strict=True):
        fb_cl[np.asarray(g)] += math.sqrt(2) * sol_err
        tb_cl[np.asarray(g)] += sol_err
    fparts = {
        "neglected pairs (bounded)": (fb_neg, tb_neg),
        "unlisted tail (bounded)": (fb_tail, tb_tail),
        "kept pairs (bounded; exact pairs' radial part estimated)": (fb_pairs, tb_pairs),
        "three-body, post and host rests (estimated)": (fb_est, tb_est),
        "cluster solves (estimated)": (fb_cl, tb_cl),
    }
    force_bound = sum(v[0] for v in fparts.values())
    torque_bound = sum(v[1] for v in fparts.values())
    gradient_info = {
        k: {
            "force (N)": float(v[0].max(initial=0.0)) * unit / ell,
            "torque (N m)": float(v[1].max(initial=0.0)) * unit,
        }
        for k, v in fparts.items()
    }
    t2, c2 = time.perf_counter(), time.process_time()
    if plan is not None and bound > (tol * abs(E) if relative else tol_abs) * (1 + 1e-9):
        raise StalePlan("the plan's choices no longer meet the tolerance here")
    if (
        plan is None
        and _EARLY_CHECK
        and sum(floor.values()) > (tol * abs(E) if relative else tol_abs) * (1 + 1e-9)
    ):
        raise _unreachable(tol, relative, floor, unit, (abs(E), abs(E)) if relative else None, floor=True)
    if (
        plan is None
        and relative
        and bound > tol * abs(E) * (1 + 1e-9)
        and (_scale is None or _scale > abs(E) * 1.0001)
        and E != 0
    ):
        # the first estimate of the energy's scale was too large: plan again with the energy found
        return compile(scene, tol=tol, relative=True, skin=skin, _scale=abs(E) * 0.999)
    if plan is None and bound > tol_abs * (1 + 1e-9):
        raise _unreachable(tol, relative, spent, unit, (abs(E), abs(E)) if relative else None)
    pair_info = {
        "neighbour radius": rc * ell,
        "enumerated": len(r),
        "neglected": int(neglected.sum()),
        "unenumerated bound (J)": tail * unit,
        "cluster": int(in_cluster.sum()),
        "cluster radius (sizes)": chosen,
        **{k: int(v) for k, v in sorted(counts.items())},
    }
    return Model(
        scene=scene,
        ell=ell,
        unit=unit,
        _energy=E,
        _forces=np.column_stack([F.real, F.imag]),
        _torques=T,
        _bound=bound,
        _force_bound=force_bound,
        _torque_bound=torque_bound,
        gradient_bounds=gradient_info,
        tol_abs=tol_abs * unit,
        budget={k: {"share (J)": share.get(k, 0.0) * unit, "spent (J)": v * unit} for k, v in spent.items()},
        pairs=pair_info,
        host=host_info,
        clusters=clusters,
        timings={
            "plan (s)": t1 - t0,
            "evaluate (s)": t2 - t1,
            "plan CPU (s)": c1 - c0,
            "evaluate CPU (s)": c2 - c1,
        },
        plan={
            "z": prep.z.copy() if plan is None else plan["z"],
            "skin": float(skin) if plan is None else plan["skin"],
            "tol_abs": tol_abs,
            "host": host_info.get("host", "log"),
            "rc": rc,
            "span": span,
            "ij": ij,
            "neglected": neglected,
            "three": None if three is None else {k: three[k] for k in ("radius", "near", "mode sums")},
            "groups": groups,
            "chosen": chosen,
            "post": post is not None,
            "host modes radius": hi_radius,
            "method": method,
            "sums": ({rc: prep.sums[rc]} if rc in prep.sums else {}) if plan is None else plan["sums"],
        },
    )


class Unreachable(SceneError):
    """A tolerance out of reach: ``bound`` (J) is what the compiler's choices leave at best,
    ``relative`` that bound over the largest abs(E) possible (None for an absolute tol)."""

    def __init__(self, message, bound, relative=None):
        super().__init__(message)
        self.bound, self.relative = bound, relative


def _unreachable(tol, relative, parts, unit, E_range=None, floor=False, estimated=False) -> Unreachable:
    """The error for an unreachable tolerance: the bound achieved (or with ``floor``, what every
    choice leaves at least), its parts, its largest part and, with ``E_range`` (bounds on
    abs(E), scaled; ``estimated`` before any cluster solve), the relative tolerance."""
    bound = float(sum(parts.values()))
    what = "every choice tried leaves a bound of at least" if floor else "the error bound achieved is"
    text = (
        f"tol: {tol:g}{' (relative)' if relative else ' J'} is not reachable: {what} "
        f"{bound * unit:.3g} J ({', '.join(f'{k} {v * unit:.2g}' for k, v in parts.items())})"
    )
    rel = None
    if E_range is not None and E_range[1] > 0:
        hi = E_range[1]
        rel = bound / hi
        if estimated:
            before = "any cluster solve" if estimated is True else f"the {estimated}"
            text += f", at least {rel:.2g} of the energy (|E| <= {hi * unit:.3g} J, bounded before {before})"
        else:
            text += f", {'at least ' if floor else ''}{rel:.2g} of the energy"
    largest = max(parts, key=parts.get)
    why = {
        "host": "the post's log-host modes n >= 3 (their bound does not shrink with more pairs computed)",
        "three-body": "the three-body rest (the triples computed, or the largest clusters solved)",
        "post": "the post's reflections with the most particles solved with it",
    }.get(largest, largest)
    return Unreachable(text + f"; the largest part sets what is achievable: {why}", bound * unit, rel)


def _listed_inside(n, groups, i_idx, j_idx):
    """The triples (centre, one, other) inside one group whose two pairs are both listed."""
    ci, cj, ck = three_body.inside(groups)
    if not len(ci):
        return ci, cj, ck
    keys = np.minimum(i_idx, j_idx) * n + np.maximum(i_idx, j_idx)

    def listed(u, v):
        return np.isin(np.minimum(u, v) * n + np.maximum(u, v), keys)

    keep = listed(ci, cj) & listed(ci, ck)
    return ci[keep], cj[keep], ck[keep]


def _energy_range(prep, qe, E_pre, spent, pairs_, intra, g_tail, three, cluster_of, post, post_b, tb_cache):
    """Bounds (lo, hi) on abs(E), before any cluster solve: the energy with every pair by the
    pair law (the intra-cluster ones too) and its bound without clusters (three-body by the
    leading bound of ``_three_body``, the post's reflections by the sum of each one's bound)."""
    n = len(prep.z)
    i_idx, j_idx, r, theta, a_pair = pairs_
    i, j = i_idx[intra], j_idx[intra]
    q1, q2 = prep.Q[i] - prep.Qhost[i], prep.Q[j] - prep.Qhost[j]
    E_u, err = E_pre, float(spent.get("neglected", 0.0) + spent.get("pairs", 0.0) + spent.get("host", 0.0))
    if len(i):
        e, *_, pe, _ = _pair_values("exact", 0, r[intra], a_pair[intra], q1, q2, theta[intra])
        E_u += float(np.sum(e))
        err += float(np.sum(pe))
    if three is None:
        err += _three_body(prep, qe, i_idx, j_idx, r, np.arange(n), g_tail, tb_cache)
    else:  # the triples inside a cluster, left out of E_pre
        groups = [np.flatnonzero(cluster_of == k) for k in np.unique(cluster_of)]
        ci, cj, ck = _listed_inside(n, groups, i_idx, j_idx)
        if len(ci):
            E_u += three_body.energy(prep.z, prep.a, prep.Q - prep.Qhost, ci, cj, ck)[0]
        err += spent.get("three-body", 0.0)
    if "post" in spent:
        err += spent["post"] if post is not None else float(np.sum(np.sqrt(post_b))) ** 2
    return max(abs(E_u) - err, 0.0), abs(E_u) + err


#: the method codes of the listed pairs (a positive code is the far-field series' order)
_NEGLECTED, _CLUSTER, _EXACT = -2, -1, 0


def _method_name(code) -> str:
    return {_NEGLECTED: "neglected", _CLUSTER: "cluster", _EXACT: "exact"}.get(
        int(code), f"series {int(code)}"
    )


def _far_errors(r, a, q1, q2, order):
    """The far-field series' error at ``order`` for amplitudes q1, q2 (the sixth entry)."""
    R, P, eR, eP = _far_RP(r, a, order)
    err = (q1**2 + q2**2) * eR + q1 * q2 * eP
    return R, P, eR, eP, None, err


def _merge(groups, members):
    """Join ``members`` and every group that shares one of them into a single group."""
    members = set(members)
    joined = set(members)
    rest = []
    for g in groups:
        if members & set(g):
            joined |= set(g)
        else:
            rest.append(g)
    return [*rest, sorted(joined)]
