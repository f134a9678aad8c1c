"""The electrostatic analogy: a disk of radius ``a`` in the applied potential psi_0 r^2 cos 2phi.

Two cases, in two-dimensional electrostatics:

* ``"grounded"``: the disk held at psi = 0; its induced surface charge is
  -4 eps_0 psi_0 a cos 2phi and its energy U = 0.
* ``"charged"``: the disk's edge held at psi = q_p cos 2phi (q_p = 0 is the grounded disk);
  U = 2 pi eps_0 (q_p^2 - psi_0 q_p a^2), of which pi eps_0 q_p^2 is the field inside the disk,
  a term with no capillary counterpart.

U is the charges' energy (1/2) int rho psi dA over the disk r < R.  ``method="direct"``
evaluates that integral (the charge sits on r = a, so it does not depend on R > a);
``method="green"`` sums the terms of Green's identity regrouped as the paper's eq. energy-1,
each integrated over r < R, with the contour term the paper drops as R -> infinity kept, so
the two agree for every R.  Every term is a closed form (no approximation, no error estimate
needed); ``dps`` evaluates in mpmath.

Units: any consistent set (lengths in L, psi_0 in V/L^2, q_p in V, eps_0 in F per unit of
the out-of-plane length); U is then in J per that length.

References
----------
The review's section "Electrostatic analogies" (eqs. en-elc, energy-1, 1aa, 2aa, contested,
en-r, en-elc-1); results ``electrostatics.*``.  The term-by-term table capillary against
electrostatic is ``capsym.sections.electrostatics.analogy_table()``.
"""

from __future__ import annotations

import importlib
import math

import numpy as np

from capsym._numeric import Arg, broadcast_shape, finite, real_array, shapes_named

__all__ = ["CASES", "METHODS", "energy", "energy_terms"]

CASES = ("grounded", "charged")
METHODS = ("direct", "green")
_POSITIVE = Arg(0.0, lo_open=True)
_REAL = Arg()
#: the terms of :func:`energy_terms`, in order
TERMS = ("quadrupole", "quadrupole-induced", "induced", "contested", "hole", "inside", "contour")


def _choice(name: str, value, allowed) -> str:
    if value not in allowed:
        raise ValueError(f"{name} must be one of {', '.join(map(repr, allowed))}; got {value!r}")
    return value


def _validated(case, a, psi0, qp, eps0, R, dps) -> tuple[bool, list]:
    """Checked arguments as the generated code takes them: s = psi_0 a^2, q_p, eps_0, rho = a / R."""
    mp = dps is not None
    if mp and (not isinstance(dps, int) or dps < 1):
        raise ValueError(f"dps must be a positive integer number of digits; got {dps!r}")
    a = _POSITIVE.validate("a", a, mp)
    psi0 = _REAL.validate("psi0", psi0, mp)
    qp = _REAL.validate("qp", qp, mp)
    eps0 = _POSITIVE.validate("eps0", eps0, mp)
    if _choice("case", case, CASES) == "grounded" and np.any(qp != 0):
        raise ValueError("qp must be 0 for a grounded disk; use case='charged'")
    radius = real_array("R", R)
    if np.isnan(radius).any() or np.any(radius <= np.asarray(a, dtype=np.float64)):
        raise ValueError(f"R must be larger than the disk radius a (or inf); got R = {R!r}, a = {a!r}")
    if mp:
        import mpmath

        radius = np.vectorize(mpmath.mpf, otypes=[object])(np.asarray(R, dtype=object))
        with mpmath.workdps(dps):
            return mp, [psi0 * a * a, qp, eps0, a / radius]
    with np.errstate(all="ignore"):  # an overflow of psi0 a^2 is reported by _run, by name
        return mp, [psi0 * a * a, qp, eps0, a / radius]


def _run(name: str, mp: bool, values: list, dps, width: int | None = None):
    broadcast_shape(dict(zip(("psi0 a^2", "qp", "eps0", "a/R"), values, strict=False)))
    if not mp:
        module = importlib.import_module("capsym._generated.electrostatics")
        with np.errstate(all="ignore"):  # overflow is reported below, by name
            out = getattr(module, name)(*values)
        out = out[()] if np.ndim(out) == 0 else out
        inputs = dict(zip(("psi0 a^2", "qp", "eps0"), values, strict=False))
        return finite(f"electrostatics.{name}", out, None if width else inputs, "rescale the units")
    import mpmath

    function = getattr(importlib.import_module("capsym._generated.electrostatics_mp"), f"{name}_mp")
    arrays = np.broadcast_arrays(*values)
    shape = arrays[0].shape
    out = np.empty(shape if width is None else (*shape, width), dtype=object)
    with mpmath.workdps(dps):
        for index in np.ndindex(shape):
            out[index] = function(*(x[index] for x in arrays))
    return out[()] if out.ndim == 0 else out


@shapes_named
def energy_terms(case, *, a, psi0, qp=0.0, eps0=1.0, R=math.inf, dps=None):
    """The terms of U over the disk r < R, in the order of :data:`TERMS`, on a last axis.

    eps_0 times: the edge quadrupole's own field energy, its interaction with the induced
    field, the induced field's energy (eq. 2aa), the contested cross integral (eq. contested,
    zero), minus the applied field's energy over the disk (eq. 1aa), half the field energy
    inside the disk (eq. en-elc-1), and minus half the contour integral of the decaying part
    on r = R (dropped by the paper as R -> infinity).  They sum to U.  Arguments as
    :func:`energy`.

    Examples
    --------
    >>> import math
    >>> t = energy_terms("grounded", a=1.0, psi0=0.5)
    >>> [round(float(x / math.pi), 12) + 0.0 for x in t]
    [0.0, 0.0, 0.25, 0.0, -0.25, 0.0, 0.0]
    """
    mp, values = _validated(case, a, psi0, qp, eps0, R, dps)
    return _run("energy_terms", mp, values, dps, width=len(TERMS))


@shapes_named
def energy(case, *, a, psi0, qp=0.0, eps0=1.0, R=float("inf"), method="direct", dps=None):
    """The electrostatic energy U of the disk in the applied potential psi_0 r^2 cos 2phi.

    Parameters
    ----------
    case : {"grounded", "charged"}
        A grounded disk (``qp`` must be 0) or one whose edge is held at q_p cos 2phi.
    a : array_like
        Radius of the disk, > 0 (length).
    psi0 : array_like
        Strength of the applied potential psi_0 r^2 cos 2phi (potential / length^2).
    qp : array_like
        Amplitude of the edge potential (potential).
    eps0 : array_like
        Permittivity, > 0.
    R : array_like
        Outer radius of the region of integration, > a, or inf: the annulus a < r < R, with the
        disk's interior for the charged case (the grounded disk has no field inside).  U does
        not depend on it; the terms of :func:`energy_terms` do.
    method : {"direct", "green"}
        (1/2) int rho psi dA, or Green's identity term by term (:func:`energy_terms`).
    dps : int, optional
        Evaluate in mpmath at this many digits.

    Returns
    -------
    float or ndarray
        U (energy per unit out-of-plane length in the units given).

    Examples
    --------
    >>> float(energy("grounded", a=1.0, psi0=2.0))
    0.0
    >>> import math
    >>> math.isclose(energy("charged", a=1.0, psi0=0.5, qp=1.0, method="green", R=3.0), math.pi)
    True
    """
    _choice("method", method, METHODS)
    mp, values = _validated(case, a, psi0, qp, eps0, R, dps)
    if method == "green":
        terms = _run("energy_terms", mp, values, dps, width=len(TERMS))
        if mp:
            import mpmath

            with mpmath.workdps(dps):
                out = np.sum(terms, axis=-1)
        else:
            with np.errstate(all="ignore"):
                out = finite("electrostatics.energy (sum of the terms)", np.sum(terms, axis=-1))
        return out[()] if isinstance(out, np.ndarray) and out.ndim == 0 else out
    # the direct value does not depend on R (> a); R still sets the shape
    values[:3] = np.broadcast_arrays(*values[:3], values[3])[:3]
    return _run("energy_direct", mp, values[:3], dps)
