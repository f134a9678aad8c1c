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

With gravity, (laplacian - 1/lc^2) h = 0 (``capsym.meniscus.gravity``):

- ``meniscus.gravity_energy_identity``: |grad h|^2 + h^2/lc^2 = div(h grad h) on a solution, so
  the energy (gamma/2) int (|grad h|^2 + h^2/lc^2) is again -(gamma/2) oint h dh/dn ds.
- ``meniscus.gravity_stress_divergence``: the stress h_i h_j - (1/2) delta_ij (|grad h|^2 +
  h^2/lc^2) is divergence free on a solution: the contact-line force.
- ``meniscus.gravity_disk``: the pinned disk's mode H K_n(r/lc)/K_n(a/lc) cos n phi and its
  energy (pi/2)(1 + delta_n0) H^2 x (K_(n-1)(x) + K_(n+1)(x)) / (2 K_n(x)), x = a/lc, n = 0..4.
- ``meniscus.gravity_free``: the footprint counted as interface at the particle's rigid plane
  (projected area and displaced liquid); a free disk's heave and tilt then balance the contact
  line's vertical force and torque against them: oint phi dh/dn ds = <rho, phi>.
- ``meniscus.gravity_post_host``: the decaying host lc tan(psi) K0(L/lc)/K1(Rm/lc) around a post
  and its limit, the logarithmic host plus Rm tan(psi)(ln(2 lc/Rm) - gamma_E).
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


# -- gravity: (laplacian - 1/lc^2) h = 0 -----------------------------------------------------

LC = sp.Symbol("l_c", positive=True)
R_ = sp.Symbol("r", positive=True)
HH, CC, PP, DD = sp.symbols("H C p d", real=True)
XI = sp.Symbol("x", positive=True)  # a / lc


@_meniscus("meniscus.gravity_energy_identity", title="With gravity the energy density is a divergence")
def gravity_energy_identity(d: Derivation):
    hx, hy = sp.diff(h, x), sp.diff(h, y)
    helmholtz = sp.Derivative(h, (x, 2)) + sp.Derivative(h, (y, 2)) - h / LC**2
    divergence = sp.Derivative(h * hx, x) + sp.Derivative(h * hy, y)
    identity = d.step(
        hx**2 + hy**2 + h**2 / LC**2,
        divergence - h * helmholtz,
        rule="div(h grad h) = |grad h|^2 + h laplacian(h): add h^2/lc^2 to both sides",
    )
    return d.result(
        hx**2 + hy**2 + h**2 / LC**2,
        identity,
        symbols=(Symbol(x, "x", "m"), Symbol(y, "y", "m"), Symbol(LC, "capillary length", "m")),
        conditions=(
            "so (gamma/2) int (|grad h|^2 + h^2/lc^2) dA = -(gamma/2) sum_k oint h dh/dn ds where "
            "(laplacian - 1/lc^2) h = 0 and h decays (n into the liquid)",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_meniscus(
    "meniscus.gravity_stress_divergence",
    title="With gravity the Maxwell stress of the energy density is divergence free",
)
def gravity_stress_divergence(d: Derivation):
    hx, hy = sp.diff(h, x), sp.diff(h, y)
    density = (hx**2 + hy**2 + h**2 / LC**2) / 2
    stress = sp.Matrix([[hx * hx - density, hx * hy], [hy * hx, hy * hy - density]])
    divergence = sp.Matrix([sp.diff(stress[i, 0], x) + sp.diff(stress[i, 1], y) for i in range(2)])
    helmholtz = sp.diff(h, x, 2) + sp.diff(h, y, 2) - h / LC**2
    result = d.step(
        divergence,
        sp.Matrix([hx * helmholtz, hy * helmholtz]),
        rule="d_j T_ij = h_i (laplacian(h) - h/lc^2): the gravity term's gradient h h_i / lc^2 joins the Laplacian's",
    )
    return d.result(
        sp.Symbol(r"\partial_j T_{ij}"),
        result,
        symbols=(Symbol(x, "x", "m"), Symbol(y, "y", "m"), Symbol(LC, "capillary length", "m")),
        conditions=(
            "T_ij = h_i h_j - (1/2) delta_ij (|grad h|^2 + h^2/lc^2); zero where (laplacian - 1/lc^2) h = 0, "
            "so F = -gamma oint T n ds is the force on a contact line",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


def _disk_mode(n):
    """H K_n(r/lc) / K_n(a/lc) cos(n phi) and the energy of the pinned disk, with its checked steps."""
    return HH * sp.besselk(n, R_ / LC) / sp.besselk(n, A / LC) * sp.cos(n * phi)


@_meniscus("meniscus.gravity_disk", title="A pinned disk with gravity: the K_n mode and its energy")
def gravity_disk(d: Derivation):
    energies = []
    for n in range(5):
        u = _disk_mode(n)
        radial = sp.diff(u, R_, 2) + sp.diff(u, R_) / R_ + sp.diff(u, phi, 2) / R_**2 - u / LC**2
        d.step(
            radial,
            0,
            rule=f"n = {n}: the modified Bessel equation, so the mode solves (laplacian - 1/lc^2) h = 0",
        )
        slope = sp.diff(u, R_).subs(R_, A)
        e = d.step(
            -sp.Rational(1, 2) * sp.Integral((u.subs(R_, A) * slope * A), (phi, 0, 2 * sp.pi)),
            -sp.pi
            * (2 if n == 0 else 1)
            / 2
            * A
            * HH**2
            * sp.diff(sp.besselk(n, R_ / LC), R_).subs(R_, A)
            / sp.besselk(n, A / LC),
            rule=f"n = {n}: E = -(gamma/2) oint h dh/dr ds on r = a (meniscus.gravity_energy_identity), gamma = 1",
            by=Check.INTEGRAL,
        )
        closed = (
            sp.pi
            * (2 if n == 0 else 1)
            / 2
            * HH**2
            * XI
            * (sp.besselk(n - 1, XI) + sp.besselk(n + 1, XI))
            / (2 * sp.besselk(n, XI))
        )
        if n == 0:  # K_0' = -K_1 is how SymPy differentiates: the closed form is the integral's side
            continue
        energies.append(
            d.step(
                e.subs(A, XI * LC),
                closed,
                rule=f"n = {n}: K_n' = -(K_(n-1) + K_(n+1))/2, with x = a/lc",
            )
        )
    d.use("meniscus.gravity_energy_identity")
    return d.result(
        sp.Symbol("E_4"),
        energies[-1],
        symbols=(
            Symbol(HH, "amplitude of the pinned mode H cos(n phi)", "m"),
            Symbol(XI, "a / lc, disk radius over capillary length", "1"),
        ),
        conditions=(
            "gamma = 1; shown for n = 0..4 (n = 0: H K_0(r/lc)/K_0(a/lc), twice the cos^2 average); "
            "E_n = (pi/2)(1 + delta_n0) H^2 x (K_(n-1)(x) + K_(n+1)(x)) / (2 K_n(x)), "
            "-> (pi/2) n H^2 as lc -> infinity for n >= 1, -> 0 like pi H^2 / ln(2 lc/a) for n = 0",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_meniscus(
    "meniscus.gravity_free",
    title="A free disk with gravity: heave and tilt balance the contact line against the displaced liquid",
)
def gravity_free(d: Derivation):
    k = sp.besselk
    # heave C of a disk with flat data H: h = (H + C) K0(r/lc)/K0(a/lc) outside; the footprint
    # counts as interface at the plane C: (1/2) int_fp C^2/lc^2 dA = pi a^2 C^2 / (2 lc^2)
    energy = d.premise(
        sp.Symbol("E_C"),
        sp.pi * (HH + CC) ** 2 * (A / LC) * k(1, A / LC) / k(0, A / LC) + sp.pi * A**2 * CC**2 / (2 * LC**2),
        rule="meniscus.gravity_disk at n = 0 with H + C, plus the footprint's hydrostatic term "
        "(gamma/2) int_fp rho^2/lc^2 dA for rho = C (the liquid the heave displaces)",
    )
    heave = d.solve(sp.Eq(sp.diff(energy, CC), 0), CC, rule="no net vertical force: E stationary in C")
    flux = sp.Integral(
        sp.diff((HH + CC) * k(0, R_ / LC) / k(0, A / LC), R_).subs(R_, A) * A, (phi, 0, 2 * sp.pi)
    )
    d.step(
        (flux.doit() - sp.pi * A**2 * CC / LC**2).subs(CC, heave),
        0,
        rule="at that heave the contact line's force gamma oint dh/dn ds (n into the liquid, here -d/dr "
        "outwards) balances the buoyancy gamma A C / lc^2 of the displaced liquid",
    )
    # tilt p of a disk with dipole data d cos(phi): h = (d + p a) cos(phi) K1(r/lc)/K1(a/lc)
    tilt_energy = d.premise(
        sp.Symbol("E_p"),
        sp.pi / 2 * (DD + PP * A) ** 2 * (A / LC) * (k(0, A / LC) + k(2, A / LC)) / (2 * k(1, A / LC))
        + PP**2 / 2 * (sp.pi * A**2 + sp.pi * A**4 / (4 * LC**2)),
        rule="meniscus.gravity_disk at n = 1 with d + p a, plus (gamma/2) int_fp (p^2 + (p x)^2/lc^2) dA "
        "(projected area and displaced liquid of the tilted footprint)",
    )
    tilt = d.solve(sp.Eq(sp.diff(tilt_energy, PP), 0), PP, rule="no torque: E stationary in p")
    moment = sp.Integral(
        sp.diff((DD + PP * A) * sp.cos(phi) * k(1, R_ / LC) / k(1, A / LC), R_).subs(R_, A)
        * A
        * sp.cos(phi)
        * A,
        (phi, 0, 2 * sp.pi),
    )
    condition = d.step(
        (moment.doit() - (sp.pi * A**2 + sp.pi * A**4 / (4 * LC**2)) * PP).subs(PP, tilt),
        0,
        rule="at that tilt oint x dh/dn ds = (A + J_xx / lc^2) p: the contact line's torque balances the "
        "tilted footprint's area and displaced liquid (J_xx = pi a^4 / 4)",
    )
    d.use("meniscus.gravity_disk")
    return d.result(
        sp.Symbol(r"\oint x \partial_n h \, ds - (A + J_{xx}/l_c^2) p"),
        condition,
        symbols=(
            Symbol(HH, "flat contact-line height", "m"),
            Symbol(DD, "dipole amplitude of the contact-line data", "m"),
            Symbol(A, "disk radius", "m"),
            Symbol(LC, "capillary length", "m"),
        ),
        conditions=(
            "the footprint counts as interface at the rigid plane rho = C + p.(x - x_c): "
            "(gamma/2) int_fp (|p|^2 + rho^2/lc^2) dA; in general oint phi dh/dn ds = <rho, phi> for "
            "phi = 1, x - x_c, y - y_c with <u, v> = int_fp (grad u . grad v + u v / lc^2) dA",
            "shown on a disk",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


@_meniscus(
    "meniscus.gravity_post_host",
    title="The decaying host around a post with gravity, and its logarithmic limit",
)
def gravity_post_host(d: Derivation):
    psi_ = sp.Symbol("psi", real=True)
    rm, big_l, eps = sp.symbols("R_m L epsilon", positive=True)
    host = LC * sp.tan(psi_) * sp.besselk(0, big_l / LC) / sp.besselk(1, rm / LC)
    d.step(
        sp.diff(host, big_l, 2) + sp.diff(host, big_l) / big_l - host / LC**2,
        0,
        rule="K0(L/lc) solves the radial modified Bessel equation: (laplacian - 1/lc^2) h = 0",
    )
    d.step(
        sp.Subs(sp.Derivative(host, big_l), big_l, rm),
        -sp.tan(psi_),
        rule="K0' = -K1: the slope at the post's edge L = Rm is -tan(psi), as the logarithmic host's",
    )
    # lc = 1/eps -> infinity: K0(eps L) / K1(eps Rm) / eps -> Rm (ln(2/(eps L)) - gamma_E)
    limit = d.step(
        host.subs(LC, 1 / eps),
        rm * sp.tan(psi_) * (sp.log(2 / (eps * rm)) - sp.EulerGamma) - rm * sp.tan(psi_) * sp.log(big_l / rm),
        rule="lc = 1/epsilon -> infinity: the logarithmic host plus the constant Rm tan(psi) (ln(2 lc/Rm) - gamma_E)",
        by=Check.SERIES,
        order=(eps, 1),
    )
    return d.result(
        host.subs(LC, 1 / eps),
        limit,
        symbols=(
            Symbol(rm, "post radius", "m"),
            Symbol(psi_, "slope angle at the post's edge", "rad"),
            Symbol(big_l, "distance from the post's centre", "m"),
            Symbol(eps, "1 / lc, inverse capillary length", "1/m"),
        ),
        conditions=(
            "the host h = lc tan(psi) K0(L/lc) / K1(Rm/lc) on an unbounded interface (h -> 0 far away), "
            "to O(epsilon) as lc = 1/epsilon -> infinity; the post's height lc tan(psi) K0(Rm/lc)/K1(Rm/lc) "
            "is set by psi",
        ),
        verdict=Verdict.NOT_PRINTED,
    )
