"""The log host's higher modes about a particle, and what a free disk pays for them.

About a particle at distance L from the post the log host -R_m tan(psi) ln(L / R_m) has, on
a contact line of radius a, besides its tilt and quadrupole (the curvature energy), every
mode n >= 3 with amplitude s (a / L)^n / n, s = R_m tan psi.  A free disk pins its contact
line and so cancels each; with the far interface pinned to the host (the closure of
``curved.fifth_term``) that costs gamma pi n A_n^2, twice the mode's own excess area, and
the modes n >= 3 together cost gamma pi s^2 [-ln(1 - x) - x - x^2 / 2], x = (a / L)^2.  The
paper's migration energy (the curvature energy at the local dc0) has no such term; it is
relative s (a / L)^4 / (6 h_p) to the coupling energy (s (a / L)^4 / (2 h_p) to its force),
small for a particle far from the post.
``capsym.scene`` adds it to each particle's host term.
"""

from functools import partial

import sympy as sp

from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, PHI, A, R, described, gradient_polar, laplacian_polar
from capsym.sections.micropost import _INNER, _LINEAR, L, Rm, psi

_modes = partial(derivation, section=PAPER["micropost"], subsection="Molding of the fluid interface")

n = sp.Symbol("n", integer=True, positive=True)
A_n = sp.Symbol("A_n", positive=True)  # amplitude of a host mode on the contact line
R_out = sp.Symbol("R", positive=True)  # the far circle on which the disturbance is pinned
eps = sp.Symbol("epsilon", positive=True)  # a / L
x = sp.Symbol("x", positive=True)  # (a / L)^2
w = sp.Symbol("w")  # e^{i phi} on the contact line
ORDER = 13  # the modes n < ORDER are checked term by term

_MODE = (
    Symbol(n, "order of the host's mode about the particle"),
    Symbol(A_n, "amplitude of the host's mode n on the contact line", "m"),
)
_FAR = "the far interface pinned to the host (the disturbance vanishes on a far circle r = R -> infinity)"


@_modes("micropost.host_mode_cost", title="A free disk in a host mode of order n")
def host_mode_cost(d: Derivation):
    host = A_n * (R / A) ** n * sp.cos(n * PHI)
    eta = -A_n * A**n * (R**-n - R**n / R_out ** (2 * n)) / (1 - (A / R_out) ** (2 * n)) * sp.cos(n * PHI)
    d.step(laplacian_polar(host, evaluate=False), 0, rule="the host's mode n is harmonic")
    d.step(laplacian_polar(eta, evaluate=False), 0, rule="the disturbance is harmonic on a < r < R")
    d.step(sp.Subs(eta, R, R_out), 0, rule="closure: the disturbance vanishes on the far circle r = R")
    d.step(eta.subs(R, A) + host.subs(R, A), 0, rule="the free disk cancels the mode on its contact line")
    grad_h, grad_e = gradient_polar(host), gradient_polar(eta)
    hole = d.step(
        sp.Integral(sp.expand(grad_h.dot(grad_h) * R / 2), (PHI, 0, 2 * sp.pi), (R, 0, A)),
        sp.pi * n * A_n**2 / 2,
        rule="the host's excess area over the hole r < a, removed with it",
        by=Check.INTEGRAL,
    )
    own = d.step(
        sp.Integral(sp.expand(grad_e.dot(grad_e) * R / 2), (PHI, 0, 2 * sp.pi), (R, A, R_out)),
        sp.pi * n * A_n**2 / 2 * (1 + (A / R_out) ** (2 * n)) / (1 - (A / R_out) ** (2 * n)),
        rule="the disturbance's own excess area on a < r < R",
        by=Check.INTEGRAL,
    )
    cross = d.step(
        sp.Integral(-(eta * sp.diff(host, R)).subs(R, A) * A, (PHI, 0, 2 * sp.pi)),
        sp.pi * n * A_n**2,
        rule="the cross term, the integral of grad(eta).grad(h) over a < r < R: by Green's first identity "
        "minus the contact-line integral of eta dh/dr a dphi (eta vanishes on r = R and h is harmonic), "
        "the same for every R",
        by=Check.INTEGRAL,
    )
    total = d.step(
        sp.Limit(GAMMA * (cross + own - hole), R_out, sp.oo),
        GAMMA * sp.pi * n * A_n**2,
        rule="the energy change, cross term plus the disturbance's area less the hole's, as R -> infinity",
    )
    return d.result(
        sp.Symbol("E_n"),
        total,
        symbols=described(*_MODE, among=total),
        conditions=(*_LINEAR, _FAR, "n >= 1; the disk free (its heave and tilt absorb n = 0, 1)"),
        verdict=Verdict.NOT_PRINTED,
    )


@_modes("micropost.log_host_modes", title="The log host's modes n >= 3 about a free disk")
def log_host_modes(d: Derivation):
    d.use("micropost.log_host")
    cost = d.use("micropost.host_mode_cost").rhs
    s = Rm * sp.tan(psi)
    d.step(
        sp.log(1 + eps * w),
        sum((-1) ** (k + 1) * (eps * w) ** k / k for k in range(1, ORDER)),
        rule="on the contact line ln|L + a e^{i phi}| = ln L + Re ln(1 + epsilon e^{i phi}), epsilon = a / L: "
        "the host -s ln(L / R_m) has the mode k with amplitude s epsilon^k / k",
        by=Check.SERIES,
        order=(eps, ORDER),
    )
    modes = sum(cost.subs({n: k, A_n: s * eps**k / k}) for k in range(3, ORDER))
    closed = GAMMA * sp.pi * s**2 * (-sp.log(1 - x) - x - x**2 / 2)
    d.step(
        sp.expand(modes).subs(eps, sp.sqrt(x)),
        GAMMA * sp.pi * s**2 * sum(x**k / k for k in range(3, ORDER)),
        rule="each mode k >= 3 costs gamma pi k (s epsilon^k / k)^2 = gamma pi s^2 x^k / k, x = epsilon^2",
    )
    energy = d.step(
        GAMMA * sp.pi * s**2 * sum(x**k / k for k in range(3, ORDER)),
        closed,
        rule="sum_{k >= 3} x^k / k = -ln(1 - x) - x - x^2 / 2 (x < 1: the contact line inside the circle |w| = L)",
        by=Check.SERIES,
        order=(x, ORDER),
    )
    return d.result(
        sp.Symbol("E_modes"),
        energy,
        symbols=described(
            Symbol(L, "distance of the particle's centre from the post's", "m"),
            Symbol(Rm, "radius of the micropost", "m"),
            Symbol(psi, "slope angle of the interface at the post's edge", "rad"),
            Symbol(x, "(a / L)^2"),
            among=energy,
        ),
        conditions=(*_LINEAR, _INNER, _FAR, "a < L; the disk free"),
        verdict=Verdict.NOT_PRINTED,
    )
