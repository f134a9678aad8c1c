"""A particle in a curvature field: energy, torque and force.

A disk-like particle of contact-line radius ``a`` with a pinned quadrupole of amplitude
``h``, oriented at ``alpha`` from the principal axis of the larger curvature, sits in a host
interface of mean curvature ``H0`` and deviatoric curvature ``dc0 = c1 - c2 >= 0``.

Units: any consistent set: lengths in L, curvatures in 1/L, gamma in energy/L^2; energies
then come in that energy unit, torques in energy, forces in energy/L.  Angles in radians.

Closures.  The excess area contains an integral that converges only conditionally.  The
default ``closure="pinned"`` closes it with the far interface pinned to the host, which
is the closure consistent with the torque from the contact-line stress (this module's
:func:`curvature_torque`, computed independently of any closure), with Dirichlet's principle
for a flat pinned disk, and with the pair interaction; it gives

    E = gamma pi a^4 H0^2 / 4 - gamma pi a^2 h dc0 cos 2 alpha + gamma pi dc0^2 a^4 / 8
        - 2 gamma H0 V_d,

the last term being the pressure work on the liquid volume V_d the particle displaces
(``displaced``).  The mean-curvature terms are derived in explicit ensembles: at fixed
pressure (the grand potential gamma A + (p_V - p_L) V_liquid) and at fixed liquid volume,
which agree as the interface grows.  For any particle that is not a thin disk the V_d term
dominates: for a sphere half immersed it is 16 / (3 a H0) times the a^4 H0^2 term.

``closure="paper"`` gives the printed eqs. energy-221/energy-23,
-gamma pi a^2 (3 a^2 H0^2 / 4 + h dc0 cos(2 alpha) / 2).  See ``capsym errata``.

References
----------
The review's sections "Isolated particles trapped on curved interfaces" (eq. energy-221)
and "Capillary curvature energy" (eqs. energy-22, energy-23); results
``curved.fifth_term``, ``curved.trapping_energy``, ``curvature_energy.*``.
"""

from __future__ import annotations

import numpy as np

from capsym._numeric import Arg, evaluate, shapes_named

__all__ = ["CLOSURES", "curvature_energy", "curvature_force", "curvature_torque"]

CLOSURES = ("pinned", "paper")
_POSITIVE = Arg(0.0, lo_open=True)
_REAL = Arg()


def _closure(closure: str) -> str:
    if closure not in CLOSURES:
        raise ValueError(f"closure must be one of {', '.join(map(repr, CLOSURES))}; got {closure!r}")
    return closure


def _args(dc0, a, h, alpha, gamma) -> dict:
    return {
        "dc0": (dc0, Arg(0.0)),
        "a": (a, _POSITIVE),
        "h": (h, _REAL),
        "alpha": (alpha, _REAL),
        "gamma": (gamma, _POSITIVE),
    }


@shapes_named
def curvature_energy(dc0, *, a, h, alpha=0.0, gamma=1.0, H0=0.0, displaced=0.0, closure="pinned", dps=None):
    """The curvature-dependent part of a trapped particle's energy.

    Add it to the planar trapping energy (:func:`capsym.trapping.pinned_trapping_energy`).

    Parameters
    ----------
    dc0 : array_like
        Deviatoric curvature c1 - c2 >= 0 at the particle's centre (1/length).
    a : array_like
        Contact-line radius, > 0.
    h : array_like
        Quadrupole amplitude at the contact line (length, any sign).
    alpha : array_like
        Orientation of the quadrupole from the principal axis of c1 (radians).
    gamma : array_like
        Interfacial tension, > 0.
    H0 : array_like
        Mean curvature (1/length), positive where the interface curves towards the vapour
        (the liquid below it).
    displaced : array_like
        Liquid volume the particle displaces on arrival (length^3): its volume below the
        plane of its contact line if it comes from the vapour, minus its volume above that
        plane if it comes from the liquid; 0 for a thin disk.  The printed energy has no
        such term, so ``closure="paper"`` requires 0.
    closure : {"pinned", "paper"}
        The derived energy (pinned far boundary; fixed pressure, or fixed volume on a
        large interface) or the printed one; see the module docstring.
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray

    Examples
    --------
    >>> import math
    >>> e = curvature_energy(0.01, a=1.0, h=0.02)
    >>> math.isclose(e, -math.pi * 0.02 * 0.01 + math.pi * 0.01**2 / 8)
    True
    >>> math.isclose(curvature_energy(0.01, a=1.0, h=0.02, closure="paper"), -math.pi * 0.02 * 0.01 / 2)
    True
    """
    args = _args(dc0, a, h, alpha, gamma)
    closure = _closure(closure)
    mean_args = {"a": args["a"], "gamma": args["gamma"], "H0": (H0, _REAL)}
    if closure == "pinned":
        mean_args["displaced"] = (displaced, _REAL)
    elif np.any(np.asarray(displaced) != 0):
        raise ValueError("closure='paper' has no displaced-volume term: the printed energy-221 omits it")
    mean = evaluate("curvature_energy", f"mean_{closure}", mean_args, dps)
    coupling = evaluate("curvature_energy", f"coupling_{closure}", args, dps)
    return mean + coupling


@shapes_named
def curvature_torque(dc0, *, a, h, alpha=0.0, gamma=1.0, dps=None):
    """Torque T_z on the particle from the contact-line integral of the surface tension.

    T_z = -2 pi gamma a^2 h dc0 sin 2 alpha: it turns the quadrupole towards alpha = 0
    (h > 0).  It is a local stress integral, so it needs no closure; it equals
    -dE/dalpha of the pinned closure's energy and twice that of the printed one.

    Examples
    --------
    >>> import math
    >>> math.isclose(curvature_torque(0.01, a=1.0, h=0.02, alpha=math.pi / 4), -2 * math.pi * 0.02 * 0.01)
    True
    """
    return evaluate("curvature_energy", "torque", _args(dc0, a, h, alpha, gamma), dps)


@shapes_named
def curvature_force(dc0, gradient, *, a, h, alpha=0.0, gamma=1.0, closure="pinned", dps=None):
    """Force -dE/dL on the particle along a direction L in which dc0 varies.

    ``gradient`` is d(dc0)/dL (1/length^2), at fixed orientation of the field's principal
    axes.  Pinned closure: F = gamma pi a^2 (h cos 2 alpha - a^2 dc0 / 4) gradient;
    paper: gamma pi a^2 h cos(2 alpha) gradient / 2.

    Examples
    --------
    >>> import math
    >>> math.isclose(curvature_force(0.0, 1e-3, a=1.0, h=0.02), math.pi * 0.02 * 1e-3)
    True
    """
    args = {**_args(dc0, a, h, alpha, gamma), "gradient": (gradient, _REAL)}
    return evaluate("curvature_energy", f"force_{_closure(closure)}", args, dps)
