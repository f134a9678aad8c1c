"""Local expansion of the curvature field by matched asymptotics, near a micropost and in general.

The outer solution is the host interface without the particle, in coordinates (X, Y) centred
on the micropost; the particle of contact-line radius a sits at (L_0, 0).  The inner
coordinates are polar, (a r~, phi), about the particle in the host's tangent plane there,
phi measured from the X axis (away from the post).  Van Dyke's matching is done by
:func:`outer_in_inner`: the outer solution written in inner variables and expanded by SymPy
in lambda = a / R_c at fixed r~; its coefficient of lambda^(k+1) is the far field of the
inner term h~_k.  :func:`inner_expansion` then solves the inner problem order by order with
the exterior Dirichlet solver.  Both take any host given as an expression in (X, Y); the
section's derivations apply them to the micropost host h = H_m - R_m tan(psi) ln(L / R_m).

For that host lambda / epsilon = -2 a / L_0, where epsilon = -R_m tan(psi) / L_0 is the
tangent plane's slope: the term of order lambda^k carries epsilon^(2-k).  The inner expansion
is therefore an expansion in a / L_0 as much as in lambda, which the paper's O(lambda^3) and
O(lambda^4) leave unsaid.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from functools import partial

import sympy as sp

from capsym.codegen import Numeric
from capsym.engine import Check, Derivation, Symbol, Verdict, derivation
from capsym.sections import PAPER
from capsym.sections._common import GAMMA, PHI, A, R, axisymmetric_curvatures, described, laplacian_polar
from capsym.sections._laplace import exterior_dirichlet, fourier_modes
from capsym.sections.curved import alpha, dc0, h_qp

__all__ = ["InnerExpansion", "composite", "inner_expansion", "local_curvatures", "outer_in_inner"]

_asymptotics = partial(derivation, section=PAPER["asymptotics"])

X, Y = sp.symbols("X Y", real=True)  # outer coordinates, centred on the post
L = sp.Symbol("L", positive=True)  # distance from the post's centre
L0 = sp.Symbol("L_0", positive=True)  # the particle's distance from the post's centre
Hm = sp.Symbol("H_m", real=True)
Rm = sp.Symbol("R_m", positive=True)
psi = sp.Symbol("psi", real=True)  # the interface's angle at the post's edge
Rc = sp.Symbol("R_c", positive=True)
Z0 = sp.Symbol("Z_0", real=True)
lam = sp.Symbol("lambda", positive=True)
slope = sp.Symbol("epsilon", real=True)  # the tangent plane's slope, negative for psi > 0
rt = sp.Symbol(r"\tilde{r}", positive=True)
Lhat = sp.Symbol(r"\hat{L}", positive=True)
h_outer = sp.Symbol(r"\hat{h}^{outer}")
h_inner = sp.Symbol(r"\tilde{h}^{inner}")
h_uv = sp.Symbol(r"h^{uv}")
eta = sp.Symbol("eta")
_x, _y = sp.symbols("x y", real=True)  # dimensional coordinates about the particle

_SYMBOLS = (
    Symbol(L, "distance from the centre of the micropost", "m"),
    Symbol(L0, "distance of the particle's centre from the centre of the micropost", "m"),
    Symbol(Hm, "height of the interface at the post's edge", "m"),
    Symbol(Rm, "radius of the micropost", "m"),
    Symbol(psi, "angle of the interface at the post's edge (the slope there is -tan psi)", "rad"),
    Symbol(Rc, "outer length: the host's radius of curvature 1 / Delta c_0 at the particle", "m"),
    Symbol(Z0, "height of the host at the particle's centre", "m"),
    Symbol(lam, "a Delta c_0 = a / R_c, the small parameter", "1"),
    Symbol(slope, "slope of the host's tangent plane at the particle, -R_m tan(psi) / L_0", "1"),
    Symbol(rt, "distance from the particle's centre in units of a (inner variable)", "1"),
    Symbol(Lhat, "distance from the post's centre in units of R_c (outer variable)", "1"),
    Symbol(X, "outer coordinate from the post's centre towards the particle", "m"),
    Symbol(Y, "outer coordinate normal to X", "m"),
    Symbol(_x, "X - L_0, from the particle's centre", "m"),
    Symbol(_y, "Y, from the particle's centre", "m"),
    Symbol(h_qp, "quadrupole amplitude of the pinned contact line", "m"),
    Symbol(alpha, "orientation of the quadrupole from the X axis", "rad"),
)
SMALL = "small slopes; lambda = a Delta c_0 << 1 and a << L_0 (lambda / |epsilon| = 2 a / L_0 << 1)"
TILT = "tilt corrections O(epsilon^2) of the tangent frame neglected (the paper's O(epsilon))"


def _described(expr) -> tuple[Symbol, ...]:
    return described(*_SYMBOLS, among=expr)


# -- the general procedure ---------------------------------------------------------------------


def local_curvatures(
    host: sp.Expr, x: sp.Symbol, y: sp.Symbol, at: tuple
) -> tuple[sp.Expr, sp.Expr, sp.Expr]:
    """(slope vector's squared length, mean curvature H_0, deviatoric curvature Delta c_0) of the
    surface z = host(x, y) at the point ``at``, in the small-slope approximation (the Hessian).
    """
    point = dict(zip((x, y), at, strict=True))
    hxx, hyy, hxy = (sp.diff(host, *v).subs(point) for v in ((x, x), (y, y), (x, y)))
    gradient2 = sum(sp.diff(host, v).subs(point) ** 2 for v in (x, y))
    return (
        sp.simplify(gradient2),
        sp.simplify((hxx + hyy) / 2),
        sp.simplify(sp.sqrt((hxx - hyy) ** 2 + 4 * hxy**2)),
    )


def outer_in_inner(
    host: sp.Expr, x: sp.Symbol, y: sp.Symbol, *, at: tuple, scale: sp.Expr, order: int
) -> list[sp.Expr]:
    """Van Dyke's step: the outer solution host(x, y) / scale in inner variables, expanded in lambda.

    The inner variables are x = x0 + a r~ cos(phi), y = y0 + a r~ sin(phi) with a = lambda *
    scale; the result is [c_0, ..., c_{order+1}] with host / scale = sum c_k lambda^k + O(lambda^
    (order+2)) at fixed r~: c_0 is the height at the centre, c_1 the tangent plane, c_{k+1} the
    far field of the inner term h~_k.  ``host`` is any SymPy expression smooth at ``at``.
    """
    if not isinstance(host, sp.Expr) or not host.has(x, y):
        raise ValueError(f"host must be a SymPy expression in {x} and {y}; got {host!r}")
    if not isinstance(order, int) or order < 0:
        raise ValueError(f"order must be a non-negative integer; got {order!r}")
    x0, y0 = at
    inner = host.subs(
        {x: x0 + lam * scale * rt * sp.cos(PHI), y: y0 + lam * scale * rt * sp.sin(PHI)}, simultaneous=True
    )
    series = sp.series(inner / scale, lam, 0, order + 2).removeO()
    series = sp.expand(series)
    raw = [series.coeff(lam, k) for k in range(order + 2)]
    leftover = sp.expand(series - sum(c * lam**k for k, c in enumerate(raw)))
    if leftover != 0 or any(c.has(lam) for c in raw):
        raise ValueError(
            "the host's expansion in lambda is not a power series at this point (not smooth there)"
        )
    return [sp.expand(sp.simplify(c)) for c in raw]


@dataclass(frozen=True)
class InnerExpansion:
    """The inner solution h~ = sum_k lambda^k h~_k (heights in units of a, tangent frame).

    ``far_fields[k]`` is the matched far field of h~_k, ``orders[k]`` = h~_k and
    ``disturbances[k]`` = h~_k - far_fields[k], decaying in r~.  ``offsets[k]`` is the
    constant mode of the boundary data at order k, which no decaying field carries: the
    particle's vertical shift (zero for a harmonic host).
    """

    far_fields: tuple[sp.Expr, ...]
    orders: tuple[sp.Expr, ...]
    disturbances: tuple[sp.Expr, ...]
    offsets: tuple[sp.Expr, ...]

    def inner(self, upto: int | None = None) -> sp.Expr:
        upto = len(self.orders) - 1 if upto is None else upto
        return sum((lam**k * self.orders[k] for k in range(upto + 1)), sp.S.Zero)


def inner_expansion(coefficients: list[sp.Expr], data: sp.Expr, *, order: int) -> InnerExpansion:
    """Solve the inner problem order by order: Laplace's equation outside r~ = 1, the contact
    line ``data`` (a function of phi, in units of a) at order 0 and nothing at higher orders,
    and the far field of h~_k matched to ``coefficients[k + 1]`` (from :func:`outer_in_inner`).
    """
    if len(coefficients) < order + 2:
        raise ValueError(f"order {order} needs {order + 2} matched coefficients; got {len(coefficients)}")
    fourier_modes(data, PHI)  # raises ValueError unless data is a trigonometric polynomial
    far, orders, disturbances, offsets = [], [], [], []
    for k in range(order + 1):
        field = sp.S.Zero if k == 0 else coefficients[k + 1]
        solution = exterior_dirichlet(data if k == 0 else sp.S.Zero, field, r=rt, phi=PHI, a=sp.S.One)
        far.append(field)
        disturbances.append(sp.expand(solution.eta))
        orders.append(sp.expand(field + solution.eta))
        offsets.append(solution.offset)
    return InnerExpansion(tuple(far), tuple(orders), tuple(disturbances), tuple(offsets))


def composite(
    host: sp.Expr,
    x: sp.Symbol,
    y: sp.Symbol,
    *,
    at: tuple,
    scale: sp.Expr,
    data: sp.Expr,
    a: sp.Expr,
    order: int,
) -> sp.Expr:
    """The uniformly valid composite (eq. uvs) for any host: host(x, y) plus the disturbance of
    :func:`inner_expansion` to ``order``, in the outer coordinates.  ``data`` is the contact line
    relative to the host's tangent plane, in units of ``a``; lambda = a / ``scale``.
    """
    solved = inner_expansion(outer_in_inner(host, x, y, at=at, scale=scale, order=order), data, order=order)
    if any(offset != 0 for offset in solved.offsets):
        raise ValueError(
            "the host has a constant mode on the contact line (mean curvature): the particle's "
            "rise is not part of this composite; see InnerExpansion.offsets"
        )
    x0, y0 = at
    distance = sp.sqrt((x - x0) ** 2 + (y - y0) ** 2)
    angle = sp.atan2(y - y0, x - x0)
    eta = a * sum(lam**k * solved.disturbances[k] for k in range(order + 1))
    return host + eta.subs({lam: a / scale, rt: distance / a, PHI: angle}, simultaneous=True)


# -- the micropost -----------------------------------------------------------------------------


def micropost_host(distance: sp.Expr = L) -> sp.Expr:
    """h = H_m - R_m tan(psi) ln(L / R_m) (eq. host-1)."""
    return Hm - Rm * sp.tan(psi) * sp.log(distance / Rm)


def _micropost_outer() -> sp.Expr:
    return micropost_host(sp.sqrt(X**2 + Y**2))


def _deviatoric_at(distance: sp.Expr) -> sp.Expr:
    return 2 * Rm * sp.tan(psi) / distance**2


@functools.cache
def _micropost_coefficients(order: int = 2) -> list[sp.Expr]:
    """The matched coefficients for the micropost, in lambda and epsilon (no L_0, R_m, psi)."""
    raw = outer_in_inner(_micropost_outer(), X, Y, at=(L0, 0), scale=1 / _deviatoric_at(L0), order=order)
    # R_m tan(psi) = -epsilon L_0; every coefficient then depends on L_0 only through Z_0
    return [sp.expand(sp.simplify(c.subs(sp.tan(psi), -slope * L0 / Rm))) for c in raw]


@_asymptotics("asymptotics.host", title="The interface near a circular micropost", label="host-1")
def host(d: Derivation):
    c1, c2 = sp.symbols("C_1 C_2", real=True)
    general = d.premise(
        sp.Symbol("h_{host}"),
        c1 + c2 * sp.log(L / Rm),
        rule="within a few post radii (L << l_c) the host solves Laplace's equation about the post: the "
        "axisymmetric harmonics are a constant and the logarithm (the Bessel solution's limit, section Curved interface)",
    )
    slope_c = d.solve(
        sp.Eq(sp.diff(general, L).subs(L, Rm), -sp.tan(psi)),
        c2,
        rule="slope -tan(psi) at the post's edge L = R_m",
        solution=-Rm * sp.tan(psi),
    )
    height_c = d.solve(
        sp.Eq(general.subs(L, Rm), Hm), c1, rule="pinned at height H_m on the post's edge", solution=Hm
    )
    h = d.step(
        sp.Subs(general, (c1, c2), (height_c, slope_c)),
        micropost_host(),
        rule="the host with its constants",
    )
    d.step(laplacian_polar(h, r=L, evaluate=False), 0, rule="h is harmonic")
    d.step(sp.Subs(h, L, Rm), Hm, rule="pinned at height H_m on the post's edge")
    d.step(sp.Subs(sp.Derivative(h, L), L, Rm), -sp.tan(psi), rule="with slope -tan(psi) there")
    return d.result(
        sp.Symbol("h_{host}"),
        h,
        symbols=_described(h),
        conditions=("small slopes", "R_m <= L << l_c (capillary length)"),
        printed=micropost_host(),
        printed_tex=r"{h_{host}} = {H_m} - {R_m}\tan \psi \ln {\rm{ }}\left( {\frac{L}{{{R_m}}}} \right),",
        verdict=Verdict.AGREES,
    )


@_asymptotics("asymptotics.host_mean_curvature", title="The micropost host has zero mean curvature")
def host_mean_curvature(d: Derivation):
    h = d.use("asymptotics.host").rhs
    mean, _ = axisymmetric_curvatures(h, L)
    value = d.step(
        (sp.Derivative(h, (L, 2)) + sp.Derivative(h, L) / L) / 2,
        mean,
        rule="H_0 = (h'' + h'/L)/2 for an axisymmetric surface (small slopes)",
    )
    return d.result(
        sp.Symbol("H_0"),
        value,
        symbols=(),
        conditions=("small slopes",),
        printed=sp.S.Zero,
        printed_tex=r"\text{This interface has zero mean curvature $H_0$}",
        verdict=Verdict.AGREES,
    )


@_asymptotics("asymptotics.host_deviatoric", title="The deviatoric curvature around the micropost")
def host_deviatoric(d: Derivation):
    h = d.use("asymptotics.host").rhs
    _, deviatoric = axisymmetric_curvatures(h, L)
    value = d.step(
        sp.Derivative(h, (L, 2)) - sp.Derivative(h, L) / L,
        deviatoric,
        rule="Delta c_0 = h'' - h'/L (radial minus azimuthal principal curvature)",
    )
    return d.result(
        dc0,
        value,
        symbols=_described(value),
        conditions=("small slopes", "psi > 0, so the radial curvature is the larger"),
        verdict=Verdict.NOT_PRINTED,
    )


@_asymptotics("asymptotics.tangent_slope", title="The slope of the tangent plane at the particle")
def tangent_slope(d: Derivation):
    value = d.step(
        sp.Subs(sp.Derivative(d.use("asymptotics.host").rhs, L), L, L0),
        -Rm * sp.tan(psi) / L0,
        rule="the host's radial slope at the particle's centre L = L_0",
    )
    return d.result(
        slope,
        value,
        symbols=_described(value),
        conditions=("small slopes",),
        printed=-Rm * sp.tan(psi) / L0,
        printed_tex=r"\epsilon=- {{{R_m}\tan \psi } \mathord{\left/"
        "\n"
        r" {\vphantom {{{R_m}\tan \psi } {{L_0}}}} \right."
        "\n"
        r" \kern-\nulldelimiterspace} {{L_0}}}",
        verdict=Verdict.AGREES,
    )


@_asymptotics("asymptotics.outer", title="The outer solution in outer variables")
def outer(d: Derivation):
    value = d.step(
        micropost_host(Rc * Lhat) / Rc,
        Hm / Rc - Rm * sp.tan(psi) / Rc * sp.log(Rc * Lhat / Rm),
        rule="heights and the distance L = R_c L^ in units of R_c",
    )
    return d.result(
        h_outer,
        value,
        symbols=_described(value),
        conditions=("small slopes",),
        printed=Hm / Rc - Rm * sp.tan(psi) / Rc * sp.log(Rc * Lhat / Rm),
        printed_tex=r"{{\hat h}^{outer}} = \frac{{{H_m}}}{{{R_c}}} - \frac{{{R_m}\tan \psi }}{{{R_c}}}\ln \left({\frac{{{R_c}\hat L}}{{{R_m}}}}\right).",
        verdict=Verdict.AGREES,
    )


@_asymptotics("asymptotics.outer_about_particle", title="The outer solution about the particle's centre")
def outer_about_particle(d: Derivation):
    height = d.premise(
        Z0, d.use("asymptotics.host").rhs.subs(L, L0), rule="Z_0: the host's height at the particle's centre"
    )
    shifted = d.step(
        sp.Subs(micropost_host(L) / Rc, L, sp.sqrt((_x + L0) ** 2 + _y**2)) - Z0 / Rc,
        micropost_host(sp.sqrt((_x + L0) ** 2 + _y**2)) / Rc - Z0 / Rc,
        rule="the host in the particle's coordinates, L = sqrt((L_0 + x)^2 + y^2), over R_c, less Z_0 / R_c",
    )
    d.step(
        (shifted * Rc).subs({_x: 0, _y: 0, Z0: height}),
        0,
        rule="X = L_0 + x, Y = y (eq. trans), heights measured from Z_0: zero at the particle's centre",
    )
    H0 = sp.Symbol("H_0", real=True)
    printed = micropost_host(sp.sqrt((_x + L0) ** 2 + _y**2)) / Rc - H0 / Rc
    return d.result(
        h_outer,
        shifted,
        symbols=_described(shifted),
        conditions=("small slopes", TILT),
        printed=printed,
        printed_tex=r"\hat h^{outer} = \frac{{{H_m}}}{{{R_c}}} - \frac{{{R_m}\tan \psi }}{{{R_c}}}\ln \left({\frac{{\sqrt {{{(x + {L_0})}^2} + {y^2}} }}{{{R_m}}}}\right) - \frac{{{H_0}}}{{{R_c}}}.",
        verdict=Verdict.TYPO,
        differs_by=(H0 - Z0) / Rc,
        reason="The subtracted height is Z_0, the host's height at the particle's centre, not H_0 (the symbol "
        "of the mean curvature, which is zero here); x and y are dimensional.",
    )


def _matched(d: Derivation, order: int = 2) -> list[sp.Expr]:
    """The matched coefficients, each recorded as a series step."""
    coefficients = _micropost_coefficients(order)
    inner_vars = {X: L0 + lam * Rc * rt * sp.cos(PHI), Y: lam * Rc * rt * sp.sin(PHI)}
    expansion = sum(c * lam**k for k, c in enumerate(coefficients))
    at_particle = (_micropost_outer().subs(inner_vars, simultaneous=True) / Rc).subs(
        {Rc: 1 / _deviatoric_at(L0)}
    )
    d.step(
        at_particle.subs(sp.tan(psi), -slope * L0 / Rm),
        expansion,
        rule="Van Dyke: the outer solution in inner variables, X = L_0 + a r~ cos(phi), Y = a r~ sin(phi), "
        "a = lambda R_c, R_c = 1 / Delta c_0(L_0), expanded by SymPy in lambda at fixed r~",
        by=Check.SERIES,
        order=(lam, order + 2),
    )
    return coefficients


@_asymptotics("asymptotics.matching", title="Van Dyke's matching: the outer solution in inner variables")
def matching(d: Derivation):
    d.use("asymptotics.host_deviatoric")
    d.use("asymptotics.tangent_slope")
    c = _matched(d)
    d.step(
        c[0],
        (micropost_host(L0) * _deviatoric_at(L0)).subs(sp.tan(psi), -slope * L0 / Rm),
        rule="order lambda^0: the height Z_0 / R_c at the particle, with R_m tan(psi) = -epsilon L_0",
    )
    d.step(
        c[1],
        slope * rt * sp.cos(PHI),
        rule="order lambda: the tangent plane, epsilon lambda r~ cos(phi), which the inner frame removes",
    )
    value = d.step(
        lam**2 * c[2],
        lam**2 * rt**2 * sp.cos(2 * PHI) / 4,
        rule="order lambda^2: the saddle of the deviatoric curvature",
    )
    d.step(
        c[3],
        rt**3 * sp.cos(3 * PHI) / (12 * slope),
        rule="order lambda^3: a hexapole whose coefficient is 1/(12 epsilon)",
    )
    return d.result(
        sp.Limit(h_outer, lam, 0),
        value,
        symbols=_described(value),
        conditions=(
            SMALL,
            TILT,
            "in the tangent frame: Z_0 and the plane epsilon lambda r~ cos(phi) removed",
            "next term lambda^3 r~^3 cos(3 phi) / (12 epsilon)",
        ),
        printed=lam**2 / 4 * rt**2 * sp.cos(2 * PHI),
        printed_tex=r"\mathop {\lim }\limits_{\scriptstyle\lambda  \to 0\hfill\atop"
        "\n"
        r"\tilde{r}~{\rm{fixed}}\hfill} {{"
        "\n"
        r"\hat h }^{outer}}(\tilde r,\phi ) = \frac{{{\lambda ^2}}}{4}{{\tilde r}^2}\cos 2\phi  + O(\epsilon {\rm{,}}{\lambda ^3}),",
        verdict=Verdict.AGREES,
    )


@_asymptotics("asymptotics.inner_far_field", title="The far field of the inner solution")
def inner_far_field(d: Derivation):
    limit = d.use("asymptotics.matching").rhs
    value = d.step(
        limit / lam, lam * rt**2 * sp.cos(2 * PHI) / 4, rule="eq. matching: lim lambda h~ = lim h^outer"
    )
    return d.result(
        sp.Limit(h_inner, rt, sp.oo),
        value,
        symbols=_described(value),
        conditions=(SMALL, TILT, "next term lambda^2 r~^3 cos(3 phi) / (12 epsilon)"),
        printed=lam / 4 * rt**2 * sp.cos(2 * PHI),
        printed_tex=r"\mathop {\lim }\limits_{\tilde r \to \infty } {\tilde h^{inner}}(\tilde r,\phi ) = \frac{\lambda }{4}{\tilde r^2}\cos 2\phi+ O(\epsilon {\rm{,}}{\lambda^2}).",
        verdict=Verdict.AGREES,
    )


_DATA = h_qp / A * sp.cos(2 * (PHI - alpha))  # the pinned contact line, in units of a


@functools.cache
def _solved() -> InnerExpansion:
    return inner_expansion(_micropost_coefficients(2), _DATA, order=2)


def _expansion(d: Derivation) -> InnerExpansion:
    """The inner problem solved to O(lambda^2), each order's conditions checked."""
    _matched(d)
    d.premise(
        sp.Symbol(r"\tilde{h}^{inner}(\tilde r = 1)"),
        _DATA,
        rule="the pinned contact line, in the tangent frame and in units of a (eq. perturb's boundary condition)",
    )
    solved = _solved()
    for k, (term, far) in enumerate(zip(solved.orders, solved.far_fields, strict=True)):
        d.step(laplacian_polar(term, r=rt, evaluate=False), 0, rule=f"h~_{k} is harmonic outside r~ = 1")
        d.step(term.subs(rt, 1), _DATA if k == 0 else 0, rule=f"h~_{k} on the contact line")
        d.step(sp.Limit(term - far, rt, sp.oo), 0, rule=f"h~_{k} tends to its matched far field")
        if solved.offsets[k] != 0:
            raise ValueError("a harmonic host leaves no constant mode to the particle")
    return solved


@_asymptotics("asymptotics.inner_solution", title="The inner solution to O(lambda)")
def inner_solution(d: Derivation):
    d.use("asymptotics.inner_far_field")
    solved = _expansion(d)
    value = d.step(
        solved.inner(upto=1),
        h_qp / (A * rt**2) * sp.cos(2 * (PHI - alpha)) + lam / 4 * (rt**2 - 1 / rt**2) * sp.cos(2 * PHI),
        rule="orders 0 and 1 together: the pinned quadrupole, and the saddle less its reflection",
    )
    printed = h_qp / (A * rt**2) * sp.cos(2 * PHI) + lam / 4 * (rt**2 - 1 / rt**2) * sp.cos(2 * PHI)
    return d.result(
        h_inner,
        value,
        symbols=_described(value) + described(among=value),
        conditions=(SMALL, TILT, "next order lambda^2 (r~^3 - r~^-3) cos(3 phi) / (12 epsilon)"),
        printed=printed,
        printed_tex=r"{{\tilde h}^{inner}} = \frac{{{h_{qp}}}}{{a{{\tilde r}^2}}}\cos 2\phi  + \frac{\lambda }{4}\left({{{\tilde r}^2} - \frac{1}{{{{\tilde r}^2}}}}\right)\cos 2\phi  + O({\lambda ^2}).",
        printed_case={alpha: 0},
        verdict=Verdict.AGREES,
    )


@_asymptotics("asymptotics.inner_second_order", title="The inner solution's term of order lambda^2")
def inner_second_order(d: Derivation):
    d.use("asymptotics.inner_solution")  # where each order is solved and checked
    solved = _solved()
    value = d.step(
        solved.orders[2],
        (rt**3 - rt**-3) * sp.cos(3 * PHI) / (12 * slope),
        rule="the hexapole of the host, less its decaying continuation: a/L_0 = -lambda / (2 epsilon) sets its size",
    )
    return d.result(
        sp.Symbol(r"\tilde{h}_2"),
        value,
        symbols=_described(value),
        conditions=(SMALL, TILT),
        verdict=Verdict.NOT_PRINTED,
    )


def _dimensional(expr: sp.Expr) -> sp.Expr:
    """lambda, epsilon, r~ and R_c in the micropost's dimensional variables."""
    values = {
        lam: A * _deviatoric_at(L0),
        slope: -Rm * sp.tan(psi) / L0,
        rt: R / A,
        Rc: 1 / _deviatoric_at(L0),
    }
    return sp.expand(expr.subs(values, simultaneous=True))


@_asymptotics("asymptotics.disturbance", title="The disturbance of the composite solution")
def disturbance(d: Derivation):
    d.use("asymptotics.inner_solution")  # where each order is solved and checked
    solved = _solved()
    coefficients = _micropost_coefficients(2)
    d.premise(
        h_uv,
        Rc * h_outer + A * h_inner - Rc * sp.Limit(h_outer, lam, 0),
        rule="the uniformly valid composite (eq. uvs): outer plus inner less their common part",
        label="uvs",
    )
    inner_outer_frame = Rc * (coefficients[0] + coefficients[1] * lam) + A * solved.inner()
    common = Rc * sum(coefficients[k] * lam**k for k in range(4))
    dimensionless = sum(lam**k * solved.disturbances[k] for k in range(3))
    d.step(
        (inner_outer_frame - common).subs(A, lam * Rc),
        (A * dimensionless).subs(A, lam * Rc),
        rule="the inner solution back in the outer frame (Z_0 and the tangent plane restored) less the common "
        "part, the outer solution to O(lambda^3): h^uv = h_host + eta",
    )
    value = d.step(
        A * sum(lam**k * solved.disturbances[k] for k in range(2)),
        h_qp / rt**2 * sp.cos(2 * (PHI - alpha)) - lam * A / (4 * rt**2) * sp.cos(2 * PHI),
        rule="to O(lambda)",
    )
    printed = h_qp / rt**2 * sp.cos(2 * PHI) - lam * A / (4 * rt**2) * sp.cos(2 * PHI)
    return d.result(
        eta,
        value,
        symbols=_described(value) + described(among=value),
        conditions=(SMALL, TILT, "next order -lambda^2 a cos(3 phi) / (12 epsilon r~^3)"),
        printed=printed,
        printed_tex=r"\eta  = {h^{{\rm{uv}}}} - {R_c}{{\hat h}^{outer}} = \frac{{{h_{qp}}}}{{{{\tilde r}^2}}}\cos 2\phi  - \lambda \frac{a}{{4{{\tilde r}^2}}}\cos 2\phi  + O({\lambda ^2}).",
        printed_case={alpha: 0},
        verdict=Verdict.AGREES,
    )


def _modes_of_image(n: int) -> sp.Expr:
    """Mode n of t [ln|1 + w| - Re w], w = a^2 e^{i phi} / (L_0 r), t = R_m tan(psi): the disturbance that
    meets a contact line lying in the tangent plane, the host's mode n continued outside r = a."""
    t = Rm * sp.tan(psi)
    return t * (-1) ** (n + 1) / n * (A / L0) ** n * (A / R) ** n * sp.cos(n * PHI)


@_asymptotics(
    "asymptotics.disturbance_orders", title="The composite's disturbance order by order, dimensional"
)
def disturbance_orders(d: Derivation):
    d.use("asymptotics.inner_solution")  # where each order is solved and checked
    solved = _solved()
    d.use("asymptotics.disturbance")
    terms = sp.Matrix([_dimensional(A * lam**k * solved.disturbances[k]) for k in range(3)])
    d.step(terms[0], h_qp * (A / R) ** 2 * sp.cos(2 * (PHI - alpha)), rule="order 0: the pinned quadrupole")
    for k in (1, 2):
        d.step(
            terms[k],
            _modes_of_image(k + 1),
            rule=f"order {k}: the host's mode {k + 1} on the contact line, continued as (a/r)^{k + 1} with the "
            f"opposite sign (a term of the series of R_m tan(psi) ln|1 + a^2/(L_0 z)|)",
        )
    terms = d.step(
        terms,
        sp.Matrix([h_qp * (A / R) ** 2 * sp.cos(2 * (PHI - alpha)), _modes_of_image(2), _modes_of_image(3)]),
        rule="the three orders together",
    )
    return d.result(
        sp.Symbol(r"(\eta_0, \eta_1, \eta_2)"),
        terms,
        symbols=_described(terms) + described(among=terms),
        conditions=(SMALL, TILT, "the composite of order N is h_host + eta_0 + ... + eta_N"),
        verdict=Verdict.NOT_PRINTED,
    )


@_asymptotics("asymptotics.overlap_orders", title="The common part of inner and outer solutions, dimensional")
def overlap_orders(d: Derivation):
    coefficients = _micropost_coefficients(2)
    terms = sp.Matrix([_dimensional(Rc * lam**k * coefficients[k]) for k in range(4)])
    host_xy = micropost_host(sp.sqrt((L0 + R * sp.cos(PHI)) ** 2 + (R * sp.sin(PHI)) ** 2))
    s = sp.Symbol("s", positive=True)
    d.step(
        host_xy.subs(R, s * R),
        sum(terms).subs(R, s * R),
        rule="the host's Taylor polynomial about the particle: the inner solution of order N holds its terms "
        "to degree N + 1 in r",
        by=Check.SERIES,
        order=(s, 4),
    )
    taylor = sp.Matrix(
        [sp.Subs(sp.Derivative(host_xy.subs(R, s * R), (s, k)), s, 0) / sp.factorial(k) for k in range(4)]
    )
    terms = d.step(
        taylor,
        terms,
        rule="term by term: h_{c,k} is the host's term of degree k in r, (1/k!) d^k/ds^k h_host(s r) at s = 0",
    )
    return d.result(
        sp.Symbol(r"(h_{c,0}, h_{c,1}, h_{c,2}, h_{c,3})"),
        terms,
        symbols=_described(terms) + described(among=terms),
        conditions=(
            SMALL,
            TILT,
            "the inner solution of order N is h_{c,0} + ... + h_{c,N+1} + eta_0 + ... + eta_N",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


# -- the energy --------------------------------------------------------------------------------


def _grad2(u: sp.Expr) -> sp.Expr:
    return sp.diff(u, R) ** 2 + sp.diff(u, PHI) ** 2 / R**2


@_asymptotics("asymptotics.energy", title="The energy of the composite, to O(lambda^2) in the inner solution")
def energy(d: Derivation):
    d.use("curved.fifth_term")
    value = _energy(d)
    return d.result(
        sp.Symbol(r"\Delta E - \Delta E_{planar} + E_{dist}"),
        value,
        symbols=described(*_SYMBOLS, among=value) + described(among=value),
        conditions=(
            SMALL,
            TILT,
            "zero mean curvature",
            "the far interface pinned (curved.fifth_term)",
            "complete to O(lambda^5): the next inner term, mode 4, adds O(lambda^6 / epsilon^4)",
        ),
        verdict=Verdict.NOT_PRINTED,
    )


def _energy(d: Derivation) -> sp.Expr:
    """The excess area (pinned closure) of the composite to O(lambda^2) in h~, as a polynomial in lambda."""
    d.use("asymptotics.inner_solution")  # where each order is solved and checked
    solved = _solved()
    coefficients = _micropost_coefficients(2)
    scaled = {rt: R / A, Rc: A / lam}
    field = sp.expand((A * sum(lam**k * solved.disturbances[k] for k in range(3))).subs(scaled))
    saddle = sp.expand((Rc * sum(coefficients[k] * lam**k for k in (2, 3))).subs(scaled))
    hole = -sp.Integral(sp.expand(_grad2(saddle) / 2 * R), (PHI, 0, 2 * sp.pi), (R, 0, A))
    own = sp.Integral(sp.expand(_grad2(field) / 2 * R), (PHI, 0, 2 * sp.pi), (R, A, sp.oo))
    fifth = -sp.Integral(sp.expand((field * sp.diff(saddle, R)).subs(R, A) * A), (PHI, 0, 2 * sp.pi))
    polynomial = (
        GAMMA
        * sp.pi
        * A**2
        * ((h_qp / A) ** 2 - h_qp / A * lam * sp.cos(2 * alpha) + lam**2 / 8 + lam**4 / (48 * slope**2))
    )
    return d.step(
        GAMMA * (hole + own + fifth),
        polynomial,
        rule="the hole, the disturbance's own area and the fifth term closed by the pinned far boundary "
        "(Green's identity, curved.fifth_term), with the host's saddle and hexapole; mode by mode, as cos n phi "
        "are orthogonal",
        by=Check.INTEGRAL,
    )


@_asymptotics("asymptotics.energy_cubic", title="No term of order lambda^3 in the energy")
def energy_cubic(d: Derivation):
    energy = d.use("asymptotics.energy").rhs
    value = d.step(sp.expand(energy).coeff(lam, 3), 0, rule="the coefficient of lambda^3")
    return d.result(
        sp.Symbol(r"\Delta E_{[\lambda^3]}"),  # the coefficient of lambda^3
        value,
        symbols=(),
        conditions=(SMALL, TILT),
        printed=sp.S.Zero,
        printed_tex=r"\text{there is no term in the energy expression of order $\lambda^3$}",
        verdict=Verdict.AGREES,
    )


@_asymptotics("asymptotics.energy_remainder", title="What eq. energy-22 leaves out")
def energy_remainder(d: Derivation):
    energy = d.use("asymptotics.energy").rhs
    E0 = sp.Symbol(r"\Delta E_0")
    consistent = d.use("curvature_energy.rotated").rhs - E0 + d.use("planar.distortion_energy").rhs
    remainder = d.step(
        energy - consistent.subs(dc0, lam / A),
        GAMMA * sp.pi * A**2 * lam**4 / (48 * slope**2),
        rule="less the energy-22 coupling (derived, curvature_energy.rotated) and E_dist, with Delta c_0 = lambda / a",
    )
    d.step(
        remainder.subs(slope, -lam * L0 / (2 * A)),
        GAMMA * sp.pi * A**2 * lam**2 * (A / L0) ** 2 / 12,
        rule="with epsilon = -lambda L_0 / (2 a): a relative correction (a / L_0)^2 / 12 to the O(lambda^2) terms",
    )
    K = sp.Symbol("K")
    return d.result(
        sp.Symbol(r"\Delta E - \Delta E_{energy-22}"),
        remainder,
        symbols=described(*_SYMBOLS, among=remainder),
        conditions=(SMALL, TILT, "up to O(lambda^6 / epsilon^4)"),
        printed=GAMMA * sp.pi * A**2 * lam**4 * K,
        printed_tex=r"\text{is exact up to $O(\lambda^4,\epsilon)$}",
        verdict=Verdict.UNDERSPECIFIED,
        agrees_when={K: 1 / (48 * slope**2)},
        reason="The remainder is gamma pi a^2 lambda^4 / (48 epsilon^2): O(lambda^4) only while epsilon is held fixed. "
        "Since lambda / epsilon = -2 a / L_0, it is gamma pi a^2 lambda^2 (a/L_0)^2 / 12, a relative correction "
        "(a/L_0)^2/12 to the lambda^2 term; the inner expansion needs a << L_0 as well as lambda << 1. "
        "The statement holds for the consistently closed energy-22, which has the lambda^2 term "
        "gamma pi a^2 lambda^2 / 8 and twice the printed coupling (curvature_energy.aligned).",
    )


# -- numeric functions ------------------------------------------------------------------------

_GEOMETRY = (("L0", L0), ("Rm", Rm), ("psi", psi))
NUMERIC = (
    Numeric("host_height", "asymptotics.host", (("L", L), ("Hm", Hm), ("Rm", Rm), ("psi", psi))),
    Numeric(
        "disturbance_orders",
        "asymptotics.disturbance_orders",
        (("r", R), ("phi", PHI), ("a", A), ("h", h_qp), ("alpha", alpha), *_GEOMETRY),
    ),
    Numeric(
        "overlap_orders",
        "asymptotics.overlap_orders",
        (("r", R), ("phi", PHI), ("a", A), *_GEOMETRY, ("Hm", Hm)),
    ),
)
