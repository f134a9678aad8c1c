"""The general meniscus solver's own mathematics (``capsym.meniscus``): what it rests on, derived.

Not a section of the review: the identities the boundary-integral solver uses in place of
the paper's special solutions, each checked here so that a change to one fails the build.

- ``meniscus.kernel``: the real part of the Cauchy integral's kernel is the double-layer
  kernel, (1/2 pi) d/dn log|zeta - z| |zeta'|.
- ``meniscus.jump``: on a circle the density's modes give (1/2)(z/a)^m inside and
  -(1/2)(a/z)^m outside, so the interior limit is the exterior one plus the density.
- ``meniscus.free_tilt``: a free contact line with data d cos phi tilts to halve its dipole,
  and then the density's dipole moment is minus the data's, the condition the solver imposes.
- ``meniscus.stress_divergence``: the Maxwell stress of the area functional is divergence
  free on a harmonic height, so its contact-line integral is the force on the particle.
- ``meniscus.energy_identity``: (1/2)|grad h|^2 is a divergence on a harmonic height, so the
  energy is a contact-line integral.
"""

from functools import partial

import sympy as sp

from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import A

_meniscus = partial(derivation, section=PAPER["meniscus"])

x, y, X, Y, Xt, Yt = sp.symbols("x y X Y X_t Y_t", real=True)
theta, phi = sp.symbols("theta phi", real=True)
t = sp.Symbol("t")
zz = sp.Symbol("z")
p, dip = sp.symbols("p d", real=True)
h = sp.Function("h")(x, y)
kernel = sp.Symbol("K")

_POINT = (
    Symbol(x, "x of the evaluation point", "m"),
    Symbol(y, "y of the evaluation point", "m"),
    Symbol(X, "x of the curve point zeta", "m"),
    Symbol(Y, "y of the curve point zeta", "m"),
    Symbol(Xt, "dX/dt along the curve", "m"),
    Symbol(Yt, "dY/dt along the curve", "m"),
)


@_meniscus("meniscus.kernel", title="The Cauchy kernel's real part is the double-layer kernel")
def double_layer_kernel(d: Derivation):
    zeta, dzeta, z = X + sp.I * Y, Xt + sp.I * Yt, x + sp.I * y
    cauchy = d.premise(
        kernel,
        sp.re(dzeta / (2 * sp.pi * sp.I * (zeta - z))),
        rule="the trapezoidal weight of the Cauchy integral (1/2 pi i) int sigma dzeta / (zeta - z), real part",
    )
    # the outward normal times the speed of a counter-clockwise curve: -i zeta' = (Y_t, -X_t)
    normal_derivative = (Yt * (X - x) - Xt * (Y - y)) / ((X - x) ** 2 + (Y - y) ** 2)
    d.step(
        sp.expand_complex(cauchy),
        normal_derivative / (2 * sp.pi),
        rule="multiply through by the conjugate of zeta - z and take the real part",
    )
    log = sp.log(sp.sqrt((X - x) ** 2 + (Y - y) ** 2))
    grad = (sp.diff(log, X), sp.diff(log, Y))
    d.step(
        (Yt * grad[0] - Xt * grad[1]) / (2 * sp.pi),
        normal_derivative / (2 * sp.pi),
        rule="(1/2 pi) n . grad_zeta log|zeta - z| |zeta'|, with n |zeta'| = (Y_t, -X_t)",
    )
    return d.result(
        kernel,
        (Yt * grad[0] - Xt * grad[1]) / (2 * sp.pi),
        symbols=_POINT,
        conditions=("the curve runs counter-clockwise; n is its normal out of the enclosed region",),
        verdict=Verdict.NOT_PRINTED,
    )


@_meniscus("meniscus.jump", title="On a circle the interior limit is the exterior one plus the density")
def jump(d: Derivation):
    rows = []
    for m in (1, 2, 3):
        density = (t**m + t ** (-m)) / 2  # cos m theta, t = e^{i theta}
        integrand = density * A / (A * t - zz)  # dzeta / (2 pi i) = a dt / (2 pi i t) . t
        # |z| < a: poles at t = z/a and (for the t^-m part) t = 0; |z| > a: only t = 0 inside
        inner = sp.residue(integrand, t, zz / A) + sp.residue(integrand, t, 0)
        outer = sp.residue(integrand, t, 0)
        d.step(inner, (zz / A) ** m / 2, rule=f"m = {m}: residues inside the circle, |z| < a")
        d.step(outer, -((A / zz) ** m) / 2, rule=f"m = {m}: residues inside the circle, |z| > a")
        on = A * sp.exp(sp.I * phi)
        rows.append(
            d.step(
                sp.re(sp.expand_complex(((on / A) ** m / 2) - (-((A / on) ** m) / 2))),
                sp.cos(m * phi),
                rule="the limits on the circle z = a e^{i phi}: interior minus exterior is cos m phi",
            )
        )
    return d.result(
        sp.Symbol(r"\Delta F"),
        rows[-1],
        symbols=(Symbol(phi, "polar angle on the circle", "rad"),),
        conditions=("density cos m phi on the circle r = a, shown for m = 1, 2, 3",),
        verdict=Verdict.NOT_PRINTED,
    )


@_meniscus(
    "meniscus.free_tilt",
    title="A free contact line halves its dipole; the density's moment cancels the data's",
)
def free_tilt(d: Derivation):
    energy = d.premise(
        sp.Symbol("E"),
        sp.pi / 2 * (dip + p * A) ** 2 + sp.pi * A**2 / 2 * p**2,
        rule="(1/2) int |grad h|^2 = (pi/2) m c_m^2 for the mode c_m cos m phi (here m = 1, c_1 = d + p a), "
        "plus the tilted contact line's projected-area cost (1/2) pi a^2 p^2",
    )
    tilt = d.solve(sp.Eq(sp.diff(energy, p), 0), p, rule="no torque: the energy is stationary in the tilt")
    d.step(tilt, -dip / (2 * A), rule="the tilt halves the dipole: c_1 = d / 2")
    sigma1 = -2 * (dip + tilt * A)  # the exterior limit of the density mode is -sigma/2 (meniscus.jump)
    moment = d.step(
        sp.Integral(sigma1 * sp.cos(phi) * sp.cos(phi) * A, (phi, 0, 2 * sp.pi)),
        -sp.pi * A * dip,
        rule="int sigma n_x ds with sigma = -2 c_1 cos phi (the exterior limit is -sigma/2)",
        by=Check.INTEGRAL,
    )
    data_moment = d.step(
        sp.Integral(dip * sp.cos(phi) * sp.cos(phi) * A, (phi, 0, 2 * sp.pi)),
        sp.pi * A * dip,
        rule="the data's own dipole moment int d cos(phi) n_x ds",
        by=Check.INTEGRAL,
    )
    d.step(moment, -data_moment, rule="the density's moment is minus the data's")
    return d.result(
        sp.Symbol(r"\oint \sigma n_x \, ds"),
        -data_moment,
        symbols=(
            Symbol(dip, "dipole amplitude of the contact-line data", "m"),
            Symbol(A, "contact-line radius", "m"),
        ),
        conditions=("a free particle: no torque about the horizontal axes", "shown on a circle"),
        verdict=Verdict.NOT_PRINTED,
    )


@_meniscus("meniscus.stress_divergence", title="The Maxwell stress of the area functional is divergence free")
def stress_divergence(d: Derivation):
    hx, hy = sp.diff(h, x), sp.diff(h, y)
    stress = sp.Matrix([[hx * hx - (hx**2 + hy**2) / 2, hx * hy], [hy * hx, hy * hy - (hx**2 + hy**2) / 2]])
    divergence = sp.Matrix([sp.diff(stress[i, 0], x) + sp.diff(stress[i, 1], y) for i in range(2)])
    laplacian = sp.diff(h, x, 2) + sp.diff(h, y, 2)
    result = d.step(
        divergence,
        sp.Matrix([hx * laplacian, hy * laplacian]),
        rule="d_j T_ij = h_i laplacian(h): the derivatives of |grad h|^2 / 2 cancel the cross terms",
    )
    return d.result(
        sp.Symbol(r"\partial_j T_{ij}"),
        result,
        symbols=(Symbol(x, "x", "m"), Symbol(y, "y", "m")),
        conditions=("T_ij = h_i h_j - (1/2) delta_ij |grad h|^2; zero where h is harmonic",),
        verdict=Verdict.NOT_PRINTED,
    )


@_meniscus("meniscus.energy_identity", title="The Dirichlet energy is a contact-line integral")
def energy_identity(d: Derivation):
    hx, hy = sp.diff(h, x), sp.diff(h, y)
    laplacian = sp.Derivative(h, (x, 2)) + sp.Derivative(h, (y, 2))
    divergence = sp.Derivative(h * hx, x) + sp.Derivative(h * hy, y)
    identity = d.step(
        hx**2 + hy**2, divergence - h * laplacian, rule="div(h grad h) = |grad h|^2 + h laplacian(h)"
    )
    return d.result(
        hx**2 + hy**2,
        identity,
        symbols=(Symbol(x, "x", "m"), Symbol(y, "y", "m")),
        conditions=(
            "so (1/2) int |grad h|^2 = -(1/2) sum_k int_{contact line k} h dh/dn ds where h is harmonic",
        ),
        verdict=Verdict.NOT_PRINTED,
    )
