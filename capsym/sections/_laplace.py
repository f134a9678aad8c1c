"""Laplace's equation outside a disk, mode by mode, for the sections that need it.

Fields are written in polar coordinates (r, phi) about a particle.  A trigonometric
polynomial in phi is split into Fourier modes by the substitution w = exp(i phi); the
exterior Dirichlet problem then has, for each mode m >= 1, the decaying solution
(a/r)^m times that mode.  Multipoles centred elsewhere are expanded with the complex
variable z = r exp(i phi), where a quadrupole is Re[c / z^2].
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

__all__ = ["ExteriorSolution", "exterior_dirichlet", "fourier_modes", "shifted_multipole"]


def fourier_modes(expr: sp.Expr, phi: sp.Symbol) -> dict[int, tuple[sp.Expr, sp.Expr]]:
    """The modes of a trigonometric polynomial: {m: (A_m, B_m)} with
    expr = A_0 + sum_m (A_m cos m phi + B_m sin m phi).

    Raises ValueError if ``expr`` is not a finite trigonometric polynomial in ``phi``.
    """
    w = sp.Symbol("w", nonzero=True)
    laurent = sp.expand(sp.expand(expr.rewrite(sp.exp)).subs(sp.exp(sp.I * phi), w))
    laurent = sp.expand(
        laurent.replace(lambda e: e.func is sp.exp and e.has(phi), lambda e: _power_of_w(e, phi, w))
    )
    if laurent.has(phi):
        raise ValueError(f"not a trigonometric polynomial in {phi}: {expr}")
    coefficients: dict[int, sp.Expr] = {}
    for term in sp.Add.make_args(laurent):
        coefficient, power = term.as_coeff_exponent(w)
        if not power.is_integer:
            raise ValueError(f"non-integer frequency {power} in {expr}")
        coefficients[int(power)] = coefficients.get(int(power), 0) + coefficient
    modes = {}
    for m in sorted({abs(p) for p in coefficients}):
        plus, minus = coefficients.get(m, 0), coefficients.get(-m, 0)
        if m == 0:
            modes[0] = (_real(plus), sp.S.Zero)
        else:
            modes[m] = (_real(plus + minus), _real(sp.I * (plus - minus)))
    return {m: ab for m, ab in modes.items() if ab != (0, 0)}


def _real(c: sp.Expr) -> sp.Expr:
    """A coefficient of a real field, back in cosines and sines of real angles."""
    return sp.simplify(sp.expand_complex(c))


def _power_of_w(e: sp.Expr, phi: sp.Symbol, w: sp.Symbol) -> sp.Expr:
    """exp(i k phi + c) -> exp(c) w^k."""
    exponent = sp.expand(e.args[0])
    k = sp.simplify(exponent.coeff(phi) / sp.I)
    rest = sp.simplify(exponent - sp.I * k * phi)
    return sp.exp(rest) * w**k


@dataclass(frozen=True)
class ExteriorSolution:
    """The decaying harmonic field ``eta`` outside r = a with eta + host = data on r = a.

    ``offset`` is the constant (m = 0) part of data - host on the circle: no decaying
    harmonic field carries it (ln r grows), so the caller assigns it, for example to the
    particle's vertical offset.  ``modes`` holds eta's amplitudes on r = a.
    """

    eta: sp.Expr
    offset: sp.Expr
    modes: dict[int, tuple[sp.Expr, sp.Expr]]


def exterior_dirichlet(
    data: sp.Expr, host: sp.Expr, *, r: sp.Symbol, phi: sp.Symbol, a: sp.Symbol
) -> ExteriorSolution:
    """Solve Laplace's equation for eta outside r = a, eta -> 0 at infinity, with
    host + eta = data on r = a (``host`` harmonic, ``data`` a function of ``phi``)."""
    modes = fourier_modes(sp.expand(data - host.subs(r, a)), phi)
    offset = modes.pop(0, (sp.S.Zero, sp.S.Zero))[0]
    eta = sum(
        ((a / r) ** m * (c * sp.cos(m * phi) + s * sp.sin(m * phi)) for m, (c, s) in modes.items()),
        sp.S.Zero,
    )
    return ExteriorSolution(eta, offset, modes)


def shifted_multipole(amplitude: sp.Expr, order: int, *, z: sp.Expr, centre: sp.Expr, terms: int) -> sp.Expr:
    """Re[amplitude / (z - centre)^order] expanded about z = 0 to ``terms`` terms.

    1/(z - c)^n = (-c)^(-n) sum_k binomial(n + k - 1, k) (z/c)^k, for |z| < |c|.
    The real part is left to the caller (it needs the real and imaginary parts of z).
    """
    k = sp.Symbol("k", integer=True, nonnegative=True)
    term = amplitude * (-centre) ** (-order) * sp.binomial(order + k - 1, k) * (z / centre) ** k
    return sp.Add(*(term.subs(k, j) for j in range(terms)))
