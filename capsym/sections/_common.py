"""Symbols and small-slope vector algebra shared by the sections.

Vectors are 3x1 SymPy matrices.  At a point of the plane, (e_r, e_phi, e_z) is a right-handed
orthonormal basis, so cross products of component vectors can be taken in it directly;
:func:`to_cartesian` rotates components to (e_x, e_y, e_z) before anything is integrated
over the angle.
"""

import sympy as sp

from capsym.engine import Symbol

__all__ = [
    "GAMMA",
    "PHI",
    "A",
    "R",
    "axisymmetric_curvatures",
    "cross",
    "described",
    "eps",
    "gradient_polar",
    "laplacian_polar",
    "to_cartesian",
]

#: particle (contact-line) radius
A = sp.Symbol("a", positive=True)
#: liquid-vapour (or liquid-liquid) interfacial tension
GAMMA = sp.Symbol("gamma_LV", positive=True)
#: polar coordinates centred on the particle
R = sp.Symbol("r", positive=True)
PHI = sp.Symbol("phi", real=True)
#: bookkeeping parameter of the small-slope expansion (h -> eps h)
eps = sp.Symbol("epsilon", positive=True)

_MEANINGS = {
    A: ("radius of the particle (of its contact line for a pinned particle)", "m"),
    GAMMA: ("interfacial tension of the fluid interface", "N/m"),
    R: ("distance from the particle centre", "m"),
    PHI: ("polar angle about the particle centre", "rad"),
}


def described(*extra: Symbol, among: sp.Basic | None = None) -> tuple[Symbol, ...]:
    """The shared symbols followed by ``extra``: those occurring in ``among``, or all."""
    every = [Symbol(s, m, u) for s, (m, u) in _MEANINGS.items()] + list(extra)
    return tuple(s for s in every if among is None or s.symbol in among.free_symbols)


def cross(u: sp.Matrix, v: sp.Matrix) -> sp.Matrix:
    return u.cross(v)


def to_cartesian(v: sp.Matrix, phi: sp.Symbol = PHI) -> sp.Matrix:
    """Components on (e_r, e_phi, e_z) at angle ``phi`` -> components on (e_x, e_y, e_z)."""
    rotation = sp.Matrix([[sp.cos(phi), -sp.sin(phi), 0], [sp.sin(phi), sp.cos(phi), 0], [0, 0, 1]])
    return rotation * v


def gradient_polar(f: sp.Expr, r: sp.Symbol = R, phi: sp.Symbol = PHI) -> sp.Matrix:
    """Gradient of f(r, phi) on (e_r, e_phi, e_z)."""
    return sp.Matrix([sp.diff(f, r), sp.diff(f, phi) / r, 0])


def laplacian_polar(f: sp.Expr, r: sp.Symbol = R, phi: sp.Symbol = PHI, evaluate: bool = True) -> sp.Expr:
    """The Laplacian in polar coordinates; unevaluated for a step's left-hand side."""
    d = sp.Derivative
    return (
        d(r * d(f, r, evaluate=evaluate), r, evaluate=evaluate) / r + d(f, (phi, 2), evaluate=evaluate) / r**2
    )


def axisymmetric_curvatures(h: sp.Expr, r: sp.Symbol) -> tuple[sp.Expr, sp.Expr]:
    """Small-slope (mean, deviatoric) curvature of an axisymmetric surface z = h(r).

    The principal curvatures are h'' (radial) and h'/r (azimuthal), so
    H = (h'' + h'/r)/2 and dc0 = h'' - h'/r (radial minus azimuthal).
    """
    radial, azimuthal = sp.diff(h, r, 2), sp.diff(h, r) / r
    return (radial + azimuthal) / 2, radial - azimuthal
