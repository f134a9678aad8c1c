"""Curvature-driven migration around a micropost: forces, drag, trajectories, pairs.

A particle of contact-line radius ``a`` with pinned quadrupole ``h`` (aligned, alpha = 0)
sits at distance L from a post of radius ``Rm`` (module :mod:`capsym.micropost`).  The
curvature capillary force F = -dE/dL (``closure="pinned"``, the consistent energy of
:mod:`capsym.curvature`, or ``"paper"``, the printed one) is balanced by the drag
mu a C_d U in creeping flow, so dL/dt = F / (mu a C_d).

For the logarithmic host and the paper's closure, L^3 dL/dt = -B with
B = 2 pi gamma a h Rm tan(psi) / (C_d mu), hence L(t) = [4 B (t_f - t) + L_f^4]^(1/4)
(the printed eq. power drops the 4).  The consistent closure doubles the coupling and adds
the pinning cost, dL/dt = -2B (L^2 - L*^2)/L^5 with L* = a sqrt(Rm tan(psi)/(2h)), whose
time of flight is closed form (:func:`time_to_reach`).  Exact-host trajectories are
integrated with scipy's ``solve_ivp``.

Drag.  F_drag = mu a C_d U with mu the viscosity of one fluid (say the upper one) and
C_d from :func:`drag_coefficient`: a thin disk translating edgewise in the plane of a flat
interface between fluids of viscosities mu and lambda mu has C_d = (16/3)(1 + lambda)
(Lamb's edgewise disk drag 32/3 mu a U, half in each fluid); a sphere with a 90 degree
contact angle at a flat interface has C_d = 3 pi (1 + lambda) (Stokes' 6 pi mu a U, half in
each fluid).  Both assume an undeformed, surfactant-free interface without surface
viscosity, and no walls or neighbours; for other contact angles or shapes pass your own C_d.

Units: SI throughout is safest (lengths in m, gamma in N/m, mu in Pa s, times in s,
forces in N); any consistent set works.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from capsym import micropost
from capsym._numeric import ANGLE, Arg, evaluate, finite, shapes_named
from capsym.curvature import CLOSURES, curvature_force

__all__ = [
    "Trajectory",
    "capillary_force",
    "drag_coefficient",
    "pair_contact_time",
    "pair_separation",
    "power_law",
    "power_law_constant",
    "stall_radius",
    "time_to_reach",
    "trajectory",
]

_POS = Arg(0.0, lo_open=True)
_SLOPE = Arg(0.0, math.pi / 2, lo_open=True, hi_open=True)
_DRAG = {"disk": 16 / 3, "sphere": 3 * math.pi}


def drag_coefficient(shape: str = "disk", *, viscosity_ratio: float = 1.0) -> float:
    """C_d in F_drag = mu a C_d U for a particle in the plane of a flat interface.

    ``viscosity_ratio`` is the other fluid's viscosity over mu.  "disk": (16/3)(1 + ratio)
    (Lamb's edgewise disk); "sphere": 3 pi (1 + ratio) (contact angle 90 degrees).

    Examples
    --------
    >>> import math
    >>> drag_coefficient("disk")                       # one fluid on both sides: 32/3
    10.666666666666666
    >>> math.isclose(drag_coefficient("sphere"), 6 * math.pi)
    True
    """
    if shape not in _DRAG:
        raise ValueError(f"shape must be one of {', '.join(map(repr, _DRAG))}; got {shape!r}")
    ratio = float(Arg(0.0).validate("viscosity_ratio", viscosity_ratio, False))
    return _DRAG[shape] * (1 + ratio)


def _closure(closure):
    if closure not in CLOSURES:
        raise ValueError(f"closure must be one of {', '.join(map(repr, CLOSURES))}; got {closure!r}")
    return closure


@shapes_named
def capillary_force(L, *, a, h, Rm, psi, gamma, closure="pinned", Hm=0.0, Rring=math.inf, lc=math.inf):
    """Radial curvature force on an aligned particle at distance L (negative: towards the post).

    F = gamma pi a^2 (h - a^2 dc0/4) d(dc0)/dL (pinned) or gamma pi a^2 (h/2) d(dc0)/dL
    (paper), with dc0 and its gradient from the exact host (finite ``lc``; then ``Hm`` and
    ``Rring`` matter) or the log host (``lc=math.inf``).

    Examples
    --------
    >>> import math
    >>> f = capillary_force(3.0, a=0.1, h=1e-3, Rm=1.0, psi=0.3, gamma=1.0, closure="paper")
    >>> math.isclose(f, -2 * math.pi * 0.1**2 * 1e-3 * math.tan(0.3) / 27)
    True
    """
    host = {"Rm": Rm, "psi": psi, "Hm": Hm, "Rring": Rring, "lc": lc}
    dc0 = micropost.deviatoric_curvature(L, **host)
    gradient = micropost.curvature_gradient(L, **host)
    return curvature_force(
        np.abs(dc0), np.sign(dc0) * gradient, a=a, h=h, gamma=gamma, closure=_closure(closure)
    )


@shapes_named
def power_law_constant(*, a, h, Rm, psi, gamma, mu, Cd, dps=None):
    """B = 2 pi gamma a h Rm tan(psi) / (C_d mu), as the paper defines it (length^4/time)."""
    args = {
        "Rm": (Rm, _POS),
        "psi": (psi, _SLOPE),
        "a": (a, _POS),
        "h": (h, _POS),
        "gamma": (gamma, _POS),
        "mu": (mu, _POS),
        "Cd": (Cd, _POS),
    }
    return evaluate("micropost", "power_law_constant", args, dps)


@shapes_named
def power_law(t, *, tf, Lf, B, dps=None):
    """L(t) = [4 B (t_f - t) + L_f^4]^(1/4): the log host, the paper's closure.

    ``B`` is the paper's constant (:func:`power_law_constant`).  Valid for
    t <= t_f + L_f^4/(4B), when the law reaches L = 0.  With the consistent closure and
    no pinning cost the same law holds with 2B.

    Examples
    --------
    >>> import math
    >>> math.isclose(power_law(0.0, tf=1.0, Lf=2.0, B=3.0), (12.0 + 16.0) ** 0.25)
    True
    """
    Bv = _POS.validate("B", B, dps is not None)
    Lfv = _POS.validate("Lf", Lf, dps is not None)
    tfv = Arg().validate("tf", tf, dps is not None)
    tv = Arg().validate("t", t, dps is not None)
    if np.any(tv > tfv + Lfv**4 / (4 * Bv)):
        raise ValueError("t must be <= tf + Lf^4/(4B): the power law has reached L = 0")
    args = {"t": (t, Arg()), "tf": (tf, Arg()), "Lf": (Lf, _POS), "B": (B, _POS)}
    return evaluate("micropost", "power_law", args, dps)


@shapes_named
def stall_radius(*, a, h, Rm, psi):
    """L* = a sqrt(Rm tan(psi) / (2 h)): where the consistent force on the log host vanishes.

    Closer to the post the pinning cost gamma pi a^4 dc0^2 / 8 outweighs the coupling and
    the particle is pushed out; the paper's closure has no such point.
    """
    a, h, Rm = (_POS.validate(n, v, False) for n, v in (("a", a), ("h", h), ("Rm", Rm)))
    psi = _SLOPE.validate("psi", psi, False)
    with np.errstate(all="ignore"):
        out = a * np.sqrt(Rm * np.tan(psi) / (2 * h))
    return finite("migration.stall_radius", out[()] if np.ndim(out) == 0 else out, {"a": a, "h": h})


@shapes_named
def time_to_reach(L, *, L0, a, h, Rm, psi, gamma, mu, Cd, closure="pinned", dps=None):
    """Time to migrate from L0 in to L on the log host, in closed form.

    Paper's closure: (L0^4 - L^4)/(4B).  Pinned: micropost.trajectory_pinned, valid for
    L, L0 > L* (:func:`stall_radius`); the particle never crosses L*.

    Examples
    --------
    >>> import math
    >>> kw = dict(a=5e-6, h=25e-9, Rm=1e-4, psi=0.28, gamma=0.05, mu=3e-3, Cd=10.0)
    >>> t_paper = time_to_reach(3e-4, L0=6e-4, closure="paper", **kw)
    >>> t_pinned = time_to_reach(3e-4, L0=6e-4, **kw)
    >>> bool(0.5 < t_pinned / t_paper < 0.6)         # twice the pull, less the pinning cost
    True
    """
    mp = dps is not None
    Lv, L0v = _POS.validate("L", L, mp), _POS.validate("L0", L0, mp)
    if np.any(Lv > L0v):
        raise ValueError("L must be <= L0: the particle migrates towards the post")
    kw = {"a": a, "h": h, "Rm": Rm, "psi": psi, "gamma": gamma, "mu": mu, "Cd": Cd}
    if _closure(closure) == "paper":
        B = power_law_constant(**kw, dps=dps)
        if mp:
            return (L0v**4 - Lv**4) / (4 * B)
        with np.errstate(all="ignore"):
            out = (L0v**4 - Lv**4) / (4 * B)
        return finite("migration.time_to_reach", out, {"L": Lv, "L0": L0v})
    stall = stall_radius(a=a, h=h, Rm=Rm, psi=psi)
    if np.any(Lv <= stall):
        raise ValueError("L must exceed the stall radius a sqrt(Rm tan(psi) / (2h)) (pinned closure)")
    args = {"L": (L, _POS), "L0": (L0, _POS), "Rm": (Rm, _POS), "psi": (psi, _SLOPE)}
    args.update({k: (kw[k], _POS) for k in ("a", "h", "gamma", "mu", "Cd")})
    return evaluate("micropost", "elapsed_pinned", args, dps)


@dataclass(frozen=True)
class Trajectory:
    """A computed path: times, distances, the time the stop distance was reached (or None),
    an error estimate (largest difference from a run at 1000x looser tolerance, plus the
    stall bound), and the time the particle stalled (or None)."""

    t: np.ndarray
    L: np.ndarray
    t_stop: float | None
    error: float
    t_stall: float | None = None


#: a particle has stalled when the motion still to come is below this fraction of its
#: distance: at most its speed times the remaining time and, near a stable point (the
#: pinned closure's L*, where the rate falls with L at a rate k > 0), about speed / k, the
#: rest of the exponential approach
STALL = 1e-9


def trajectory(
    t,
    *,
    L0,
    a,
    h,
    Rm,
    psi,
    gamma,
    mu,
    Cd,
    closure="pinned",
    Hm=0.0,
    Rring=math.inf,
    lc=math.inf,
    L_stop=None,
    rtol=1e-10,
) -> Trajectory:
    """Integrate dL/dt = F(L) / (mu a C_d) from L(t[0]) = L0 (scipy's solve_ivp, DOP853).

    ``t`` are the output times (increasing).  Integration stops at ``L_stop`` (default
    contact with the post, Rm + a): the returned arrays end at the last time before it.
    It also stops when the particle stalls (:data:`STALL`; the pinned closure's particle
    creeps towards L* for ever): the later output times then hold the stalled distance,
    within STALL L of the true path, which ``error`` includes.  The drag mu a C_d must
    be > 0.

    Examples
    --------
    >>> import numpy as np
    >>> kw = dict(a=5e-6, h=25e-9, Rm=1e-4, psi=0.28, gamma=0.05, mu=3e-3, Cd=10.0)
    >>> path = trajectory(np.linspace(0, 100, 11), L0=6e-4, closure="paper", **kw)
    >>> B = power_law_constant(**kw)
    >>> bool(np.allclose(path.L, power_law(path.t, tf=0.0, Lf=6e-4, B=B), rtol=1e-8))
    True
    """
    from scipy.integrate import solve_ivp

    times = Arg().validate("t", t, False).ravel()
    if times.size < 1 or np.any(np.diff(times) <= 0):
        raise ValueError("t must be a non-empty array of increasing times")
    a, mu, Cd, Rm, gamma = (
        float(_POS.validate(n, v, False))
        for n, v in (("a", a), ("mu", mu), ("Cd", Cd), ("Rm", Rm), ("gamma", gamma))
    )
    h = float(Arg().validate("h", h, False))
    rtol = float(Arg(1e-14, 1e-3).validate("rtol", rtol, False))
    L0 = float(_POS.validate("L0", L0, False))
    stop = Rm + a if L_stop is None else float(_POS.validate("L_stop", L_stop, False))
    if not stop < L0:
        raise ValueError("L0 must exceed L_stop (default Rm + a)")
    lc_value = float(np.asarray(lc, dtype=float)) if np.ndim(lc) == 0 and lc is not None else lc
    if isinstance(lc_value, float) and math.isfinite(lc_value) and L0 > float(Rring):
        raise ValueError("L0 must be <= Rring")
    drag = mu * a * Cd
    if not (drag > 0 and math.isfinite(drag)):
        raise ValueError(f"the drag mu a C_d must be a finite number > 0; got {drag!r}")
    params = {"a": a, "h": h, "Rm": Rm, "psi": psi, "gamma": gamma, "closure": _closure(closure)}
    host = {"Hm": Hm, "Rring": Rring, "lc": lc}
    capillary_force(L0, **params, **host)  # validates the host and the force once, by name

    inner = Rm
    outer = float(Rring) if isinstance(lc_value, float) and math.isfinite(lc_value) else math.inf
    end = float(times[-1])

    def rate(_, y):
        # trial stages of a step may overshoot the domain; the step is then rejected or tiny
        where = min(max(float(y[0]), inner), outer)
        return [float(capillary_force(where, **params, **host)) / drag]

    def reached(_, y):
        return y[0] - stop

    def stalled(time, y):
        # the motion still to come: at most speed x remaining time, and near a stable point
        # (the rate falls with L at rate k) about speed / k, the exponential approach's rest
        here = float(y[0])
        speed = rate(time, y)[0]
        k = -(rate(time, [here * (1 + 1e-6)])[0] - speed) / (here * 1e-6)
        horizon = min(end - time, 1 / k) if k > 0 else end - time
        return abs(speed) * horizon - STALL * abs(here)

    reached.terminal = True
    stalled.terminal = True
    stalled.direction = -1

    def run(tol):
        return solve_ivp(
            rate,
            (times[0], end),
            [L0],
            method="DOP853",
            t_eval=times,
            events=(reached, stalled),
            rtol=tol,
            atol=tol * stop,
        )

    fine, coarse = run(rtol), run(min(rtol * 1000, 1e-4))
    if fine.status == -1:
        raise RuntimeError(f"the integration failed: {fine.message}")
    t_stop = float(fine.t_events[0][0]) if fine.t_events[0].size else None
    t_stall = float(fine.t_events[1][0]) if fine.t_events[1].size and t_stop is None else None
    out_t, out_L = fine.t, fine.y[0]
    stall_bound = 0.0
    if t_stall is not None:  # the particle has stopped: it holds its distance to the end
        held = float(fine.y_events[1][0][0])
        rest = times[times > t_stall]
        out_t = np.concatenate([out_t[out_t <= t_stall], rest])
        out_L = np.concatenate([out_L[: out_t.size - rest.size], np.full(rest.size, held)])
        stall_bound = STALL * abs(held)
    coarse_L = coarse.y[0]
    if coarse.t_events[1].size and coarse.t_events[0].size == 0:
        held = float(coarse.y_events[1][0][0])
        coarse_L = np.concatenate([coarse_L, np.full(max(0, out_t.size - coarse_L.size), held)])
    n = min(out_L.size, coarse_L.size)
    error = float(np.max(np.abs(out_L[:n] - coarse_L[:n]))) if n else 0.0
    return Trajectory(out_t, out_L, t_stop, error + stall_bound, t_stall)


@shapes_named
def pair_separation(t, *, tc, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma, mu, Cd, dps=None):
    """Centre distance of an approaching quadrupole pair, r12 = [6K(t_c - t)]^(1/6).

    K = 96 pi gamma a^3 h1 h2 cos 2(alpha1 + alpha2) / (C_d mu), from the far-field pair
    energy (reflections.pair_energy) and each particle's own drag; t_c is when the law
    reaches r12 = 0 (actual contact, r12 = 2a, comes slightly earlier).

    Examples
    --------
    >>> import math
    >>> r = pair_separation(0.0, tc=10.0, a=1.0, h1=0.1, h2=0.1, gamma=1.0, mu=1.0, Cd=10.0)
    >>> math.isclose(r, (6 * 96 * math.pi * 0.01 / 10 * 10) ** (1 / 6))
    True
    """
    mp = dps is not None
    tv, tcv = Arg().validate("t", t, mp), Arg().validate("tc", tc, mp)
    if np.any(tv > tcv):
        raise ValueError("t must be <= tc")
    h1v, h2v = Arg().validate("h1", h1, mp), Arg().validate("h2", h2, mp)
    a1v, a2v = ANGLE.validate("alpha1", alpha1, mp), ANGLE.validate("alpha2", alpha2, mp)
    with np.errstate(all="ignore"):
        strength = np.asarray(h1v, dtype=float) * np.asarray(h2v, dtype=float)
        strength = strength * np.cos(2 * (np.asarray(a1v, dtype=float) + np.asarray(a2v, dtype=float)))
    if np.any(strength <= 0):
        raise ValueError("h1 h2 cos 2(alpha1 + alpha2) must be > 0: the pair must attract")
    args = {
        "t": (t, Arg()),
        "tc": (tc, Arg()),
        "a": (a, _POS),
        "h1": (h1, Arg()),
        "h2": (h2, Arg()),
        "alpha1": (alpha1, Arg()),
        "alpha2": (alpha2, Arg()),
        "gamma": (gamma, _POS),
        "mu": (mu, _POS),
        "Cd": (Cd, _POS),
    }
    return evaluate("micropost", "pair_separation", args, dps)


@shapes_named
def pair_contact_time(r12, *, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma, mu, Cd):
    """Time t_c - t for a pair at separation r12 to close to r12 = 0 along the far-field law,
    r12^6 / (6K); to 2a it is (r12^6 - 64 a^6) / (6K)."""
    r = _POS.validate("r12", r12, False)
    one = pair_separation(
        0.0, tc=1.0, a=a, h1=h1, h2=h2, alpha1=alpha1, alpha2=alpha2, gamma=gamma, mu=mu, Cd=Cd
    )
    # r^6 = 6K (t_c - t): with t_c - t = 1 the law's separation is (6K)^(1/6); a ratio of
    # lengths first, so that neither sixth power overflows alone
    with np.errstate(all="ignore"):
        out = (r / np.asarray(one, dtype=float)) ** 6
    return finite("migration.pair_contact_time", out[()] if np.ndim(out) == 0 else out, {"r12": r})
