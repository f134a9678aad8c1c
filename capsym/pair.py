"""Two particles with pinned quadrupoles on a planar interface: the pair energy.

Particles of contact-line radius ``a`` at centre distance ``r12``, with quadrupole
amplitudes ``h1``, ``h2`` and orientations ``alpha1``, ``alpha2`` measured from the line of
centres (counter-clockwise, both from the same axis).  Units: lengths in L, gamma in
energy/L^2, energies in that energy unit; angles in radians.

References
----------
The review's section "Pair interaction on planar interfaces", subsection "Method of
reflections"; results ``reflections.*``.
"""

from __future__ import annotations

import numpy as np

from capsym._numeric import Arg, evaluate

__all__ = ["reflections_energy"]

_DERIVED_ORDERS = 4  # the highest power of a/r12 derived so far


def reflections_energy(r12, *, a, h1, h2, alpha1=0.0, alpha2=0.0, gamma=1.0, order=4, dps=None):
    """Pair energy in the far field, by the method of reflections, to (a/r12)^order.

    To order 4: -12 pi gamma a^4 h1 h2 cos 2(alpha1 + alpha2) / r12^4.  Lower orders
    vanish: the neighbour's field adds a constant and a tilt at each particle, which free
    particles absorb by shifting and tilting at no cost at these orders.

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
        Highest power of a/r12 kept; orders above 4 are not derived yet and raise.
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        The interaction energy; its relative error is O((a/r12)^2) at order 4 (the next
        terms of the series are not derived yet).

    Examples
    --------
    >>> import math
    >>> e = reflections_energy(10.0, a=1.0, h1=0.1, h2=0.1)
    >>> math.isclose(e, -12 * math.pi * 0.01 / 10**4)
    True
    """
    if isinstance(order, bool) or not isinstance(order, int | np.integer) or order < 0:
        raise ValueError(f"order must be a non-negative integer; got {order!r}")
    if order > _DERIVED_ORDERS:
        raise ValueError(
            f"order must be <= {_DERIVED_ORDERS}: higher orders of the reflections series are not derived yet"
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
        "alpha1": (alpha1, Arg()),
        "alpha2": (alpha2, Arg()),
        "gamma": (gamma, Arg(0.0, lo_open=True)),
    }
    energy = evaluate("reflections", "pair_energy_order4", args, dps)
    return energy if order == 4 else 0 * energy
