"""Trapping of an isolated particle on a planar interface: energies, forces and torques.

Units: any consistent set.  Lengths (``a``, ``h``, ``b0``, ...) in one unit L and the
tension ``gamma`` in energy per L^2 give energies in that energy unit (a in m and gamma in
N/m give J; a in nm and gamma in kT/nm^2 give kT), forces in energy/L and torques in
energy.  Angles are in radians, measured through the liquid (the lower phase), so that
Young's law reads gamma_SV - gamma_SL = gamma cos(theta).

Every function takes NumPy arrays (broadcast together) and returns float64, or, with
``dps=N``, evaluates in mpmath at N significant digits and returns mpmath numbers.  The
formulas are generated from the derivations in :mod:`capsym.sections.planar`; importing
this module does not import SymPy.

References
----------
The review's section "The trapping of isolated particles on planar interfaces", eqs. (p1),
(p2) and the unlabelled displays before them; see ``capsym errata``.
"""

from __future__ import annotations

import math

import numpy as np

from capsym._numeric import Arg, evaluate, shapes_named

__all__ = [
    "capillary_force",
    "capillary_torque",
    "distortion_energy",
    "pinned_trapping_energy",
    "trapping_energy",
]

_POSITIVE = Arg(0.0, lo_open=True)
_NONNEGATIVE = Arg(0.0)
_REAL = Arg()
_ANGLE = Arg(0.0, math.pi)
_PHASES = ("preferred", "liquid", "vapour")


def _phase(phase: str) -> str:
    if phase not in _PHASES:
        raise ValueError(f"phase must be one of {', '.join(map(repr, _PHASES))}; got {phase!r}")
    return phase


def _by_phase(phase, theta, liquid, vapour, dps):
    """Pick the arrival phase; "preferred" is the liquid where theta <= pi/2.

    Both branches agree at theta = pi/2, so where exactly the switch falls does not matter.
    """
    if phase == "liquid":
        return liquid()
    if phase == "vapour":
        return vapour()
    from_liquid, from_vapour = liquid(), vapour()  # validates theta before it is compared
    if dps is None:
        wet = np.asarray(theta, dtype=np.float64) <= math.pi / 2
    else:
        import mpmath

        with mpmath.workdps(dps):
            wet = np.vectorize(lambda t: mpmath.mpf(t) <= mpmath.pi / 2, otypes=[bool])(
                np.asarray(theta, dtype=object)
            )
    out = np.where(wet, from_liquid, from_vapour)
    return out[()] if out.ndim == 0 else out


@shapes_named
def trapping_energy(a, theta, gamma, *, phase="preferred", dps=None):
    r"""Energy change when a sphere with equilibrium contact angle ``theta`` attaches.

    .. math:: \Delta E = -\gamma \pi a^2 (1 \mp \cos\theta)^2

    from the liquid (upper sign) or the vapour (lower sign); ``phase="preferred"``, the
    default, starts the sphere in the phase that wets it better, which gives the paper's
    :math:`-\gamma\pi a^2(1-|\cos\theta|)^2`.  Computed in half-angle form, so that it keeps
    full relative accuracy as theta -> 0 or pi.

    Parameters
    ----------
    a : array_like
        Sphere radius, > 0.
    theta : array_like
        Equilibrium contact angle through the liquid, in [0, pi] (radians).
    gamma : array_like
        Interfacial tension, > 0.
    phase : {"preferred", "liquid", "vapour"}
        The phase the sphere starts in.
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        Delta E <= 0, in units of gamma * a**2.

    Examples
    --------
    >>> import math
    >>> round(float(trapping_energy(1.0, math.pi / 2, 1.0)), 12) == round(-math.pi, 12)
    True
    >>> float(trapping_energy(1.0, 0.0, 1.0))
    -0.0

    References
    ----------
    Unlabelled display in "Particle with an equilibrium contact angle"; result
    ``planar.trapping_energy``.
    """
    args = {"a": (a, _POSITIVE), "theta": (theta, _ANGLE), "gamma": (gamma, _POSITIVE)}
    _phase(phase)
    return _by_phase(
        phase,
        theta,
        lambda: evaluate("planar", "trapping_from_liquid", args, dps),
        lambda: evaluate("planar", "trapping_from_vapour", args, dps),
        dps,
    )


@shapes_named
def distortion_energy(h, gamma, m=2, *, dps=None):
    r"""Excess interfacial energy of a pinned contact-line mode of order ``m``.

    .. math:: E_{dist} = \gamma \pi m h^2 / 2

    for :math:`h(r,\phi) = h (a/r)^m \cos m(\phi - \phi_0)` outside r = a; m = 2 gives the
    paper's quadrupole energy :math:`\gamma\pi h_{qp}^2` (eq. p2).  It does not depend on a.

    Parameters
    ----------
    h : array_like
        Amplitude of the mode at the contact line (any sign).
    gamma : array_like
        Interfacial tension, > 0.
    m : int or array_like of int
        Order of the mode, >= 1 (the monopole's excess area diverges logarithmically).
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        E_dist >= 0, in units of gamma * h**2.

    Examples
    --------
    >>> import math
    >>> float(distortion_energy(0.5, 2.0)) == 2.0 * math.pi * 0.25
    True

    References
    ----------
    Eq. (p2); results ``planar.mode_energy`` and ``planar.distortion_energy``.
    """
    args = {"h": (h, _REAL), "gamma": (gamma, _POSITIVE), "m": (m, Arg(1, integer=True))}
    return evaluate("planar", "mode_energy", args, dps)


@shapes_named
def pinned_trapping_energy(
    a, theta, gamma, h, *, theta0=None, phase="preferred", contact_line="sphere", dps=None
):
    r"""Trapping energy of a sphere whose contact line is pinned with a quadrupolar undulation.

    The contact line has mean height a cos(theta) above the sphere's centre (``theta`` is
    the paper's theta_trapped) and undulates by h cos 2 phi.  The energy adds the wetting
    energy at the intrinsic angle ``theta0`` (default: theta), the hole and the distortion
    energy:

    .. math:: \Delta E = -\gamma\pi a^2 (1-\cos\theta)(1+\cos\theta-2\cos\theta_0)
              + \tfrac{3}{2}\gamma\pi h^2

    from the liquid.  On a sphere the undulation shrinks the projected hole by
    :math:`\pi h^2/2`, hence 3/2 rather than the paper's 1 (eq. p1).
    ``contact_line="circle"`` drops that term: a contact line whose projection is a
    circle, which is what eq. p1 describes.

    Parameters
    ----------
    a : array_like
        Sphere radius, > 0.
    theta : array_like
        Immersion angle theta_trapped through the liquid, in [0, pi].
    gamma : array_like
        Interfacial tension, > 0.
    h : array_like
        Quadrupole amplitude h_qp at the contact line; abs(h) << a sin(theta) for validity.
    theta0 : array_like, optional
        Equilibrium (Young) contact angle that sets gamma_SV - gamma_SL; default theta.
    phase : {"preferred", "liquid", "vapour"}
        Phase the particle starts in; "preferred" is the liquid where cos(theta0) >= 0.
    contact_line : {"sphere", "circle"}
        Whether the undulation lies on the sphere (its projection shrinks the hole) or
        projects onto a circle.
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray

    Examples
    --------
    >>> import math
    >>> e = pinned_trapping_energy(1.0, math.pi / 2, 1.0, 0.01)
    >>> round(float(e), 10) == round(-math.pi + 1.5 * math.pi * 1e-4, 10)
    True

    References
    ----------
    Eqs. (p1), (p2); results ``planar.pinned_trapping_energy``, ``planar.pinned_hole``,
    ``planar.hole_shrinkage``.
    """
    if contact_line not in ("sphere", "circle"):
        raise ValueError(f"contact_line must be 'sphere' or 'circle'; got {contact_line!r}")
    theta0 = theta if theta0 is None else theta0
    args = {
        "a": (a, _POSITIVE),
        "theta": (theta, _ANGLE),
        "gamma": (gamma, _POSITIVE),
        "h": (h, _REAL),
        "theta0": (theta0, _ANGLE),
    }
    _phase(phase)
    energy = _by_phase(
        phase,
        theta0,
        lambda: evaluate("planar", "pinned_from_liquid", args, dps),
        lambda: evaluate("planar", "pinned_from_vapour", args, dps),
        dps,
    )
    if contact_line == "circle":
        # The circle's hole is pi a^2 sin^2(theta) exactly: no shrinkage to pay for.
        shrinkage = {"h": (h, _REAL), "gamma": (gamma, _POSITIVE)}
        energy = energy - evaluate("planar", "hole_shrinkage", shrinkage, dps)
    return energy


@shapes_named
def capillary_force(gamma, b0, *, dps=None):
    r"""Capillary force on a particle whose interface has the monopole h = b0 ln r.

    .. math:: \mathbf{F} = 2\pi\gamma b_0 \mathbf{e}_z

    Every mode of order >= 1 exerts no force (result ``planar.mode_force``).

    Parameters
    ----------
    gamma : array_like
        Interfacial tension, > 0.
    b0 : array_like
        Monopole strength (length).
    dps : int, optional
        Evaluate in mpmath at this many digits (returns a tuple per point).

    Returns
    -------
    ndarray, shape (..., 3)
        (F_x, F_y, F_z), in units of gamma * b0.

    Examples
    --------
    >>> capillary_force(1.0, 1.0 / (2 * 3.141592653589793)).round(12).tolist()
    [0.0, 0.0, 1.0]

    References
    ----------
    Eq. (force); result ``planar.monopole_force``.
    """
    return evaluate("planar", "monopole_force", {"gamma": (gamma, _POSITIVE), "b0": (b0, _REAL)}, dps)


@shapes_named
def capillary_torque(a, gamma, b1, d1=0.0, *, dps=None):
    r"""Capillary torque on a particle with the dipole h = (a/r)(b1 cos phi + d1 sin phi).

    .. math:: \mathbf{T} = 2\pi a\gamma (-d_1 \mathbf{e}_x + b_1 \mathbf{e}_y)

    about the particle's centre; the monopole and every mode of order >= 2 exert none
    (result ``planar.mode_torque``).

    Parameters
    ----------
    a : array_like
        Contact-line radius, > 0.
    gamma : array_like
        Interfacial tension, > 0.
    b1, d1 : array_like
        Cosine and sine dipole amplitudes at the contact line (length).
    dps : int, optional
        Evaluate in mpmath at this many digits (returns a tuple per point).

    Returns
    -------
    ndarray, shape (..., 3)
        (T_x, T_y, T_z), in units of gamma * a * b1.

    Examples
    --------
    >>> capillary_torque(1.0, 1.0, 1.0 / (2 * 3.141592653589793)).round(12).tolist()
    [-0.0, 1.0, 0.0]

    References
    ----------
    The unlabelled torque display in "Particle with a pinned, undulated contact line";
    result ``planar.dipole_torque``.
    """
    args = {"a": (a, _POSITIVE), "gamma": (gamma, _POSITIVE), "b1": (b1, _REAL), "d1": (d1, _REAL)}
    return evaluate("planar", "dipole_torque", args, dps)
