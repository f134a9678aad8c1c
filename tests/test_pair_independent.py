"""Independent check of the exact pair interaction of two pinned quadrupoles (the review's
section "Exact solution in bipolar coordinate", Fig. 8) against :mod:`capsym.pair`.

Nothing here uses bipolar coordinates or the package's derivations: the interface is a sum
of multipoles about both centres, the boundary conditions are imposed either mode by mode
with the addition theorem (``solve_pair``, the reference) or point by point by least squares
in real space (``collocation``, the cross-check), and the far field is an exact power series
in a/r12 computed here in rational arithmetic (``free_series``, ``charge_series``).

Geometry and conventions
------------------------
Particle 1 is centred at the origin, particle 2 at (r12, 0).  Both polar angles phi_1, phi_2
are measured counter-clockwise from the +x axis, i.e. from the direction that points from
particle 1 towards particle 2 (for particle 2 that is the direction *away* from particle
1).  Orientations alpha_j are measured from the same axis.  On particle j's contact line

    h = h_j cos 2(phi_j - alpha_j) + c_j + a (p_j cos phi_j + q_j sin phi_j).

Had phi_2 been measured from the direction towards particle 1 (phi_2' = phi_2 - pi), the
quadrupole term and hence the energy would be unchanged (cos 2x has period pi) while
particle 2's tilt components change sign: (p_2', q_2') = -(p_2, q_2).  The tests check this
in the real-space solver, which lets each particle have its own reference direction.

Two formulations:

- "free": h harmonic outside both disks, h -> 0 at infinity, no logarithmic term about
  either centre (no net vertical force); the offsets c_j follow, and the energy
      E = gamma [1/2 int |grad h|^2 dA + sum_j pi a^2 (p_j^2 + q_j^2) / 2]
  is minimised over the tilts.  At the minimum each particle's own field has no dipole,
  so its tilt equals the slope, at its centre, of the rest of the field (exact; tested).
- "fixed": c_j = p_j = q_j = 0 and h bounded.  Then h tends to a constant h_inf at infinity
  and the particles carry equal and opposite logarithmic terms q ln(r_1/r_2) (they feel
  equal and opposite vertical forces).  Equivalently h -> 0 with both particles pinned at
  the common height -h_inf.  This is the problem the review solves with A_0 v + B_0, less
  the dipoles it subtracts.

In both, Delta E = E - gamma pi (h1^2 + h2^2) is returned, in units of gamma times length^2
(h, a, r12 in the same length unit).

Results found here (tested below), with rho = a / r12, c = cos 2(alpha1 + alpha2),
c_j = cos 2 alpha_j, s = arccosh(r12 / 2a):

- free:  Delta E / (gamma pi) = (h1^2 + h2^2) Z + h1 h2 c X exactly (only alpha1 + alpha2
  enters), with Z = 18 rho^8 + 48 rho^10 + 100 rho^12 + 180 rho^14 + O(rho^16) and
  X = -12 rho^4 - 108 rho^12 - 576 rho^14 + O(rho^16): the reflections result is exact to
  relative O(rho^4) (its h1 h2 part to O(rho^8)).
- fixed: Delta E / (gamma pi) = (h1^2 + h2^2) Z_f + h1 h2 c X_f + (h1 c_1 - h2 c_2)^2 e^{-4s} / (2s)
  with Z_f = 4 rho^6 + 18 rho^8 + 52 rho^10 + 132 rho^12 + 352 rho^14 + ... and
  X_f = -12 rho^4 - 8 rho^8 - 48 rho^10 - 212 rho^12 - 816 rho^14 - ...; the last term, the
  energy of the logarithmic terms (q = -(h1 c_1 - h2 c_2) e^{-2s} / (2s)), holds at every
  separation and is ~ rho^4 / (2 ln(r12/a)) far away: not a power of rho.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import mpmath
import numpy as np
import pytest

from capsym.pair import reflections_energy

# ---------------------------------------------------------------------------------------
# Reference solver: multipoles about both centres, matched mode by mode (addition theorem)
# ---------------------------------------------------------------------------------------
#
# With a = 1 and z the complex position, particle k's own field is Re sum_n C_kn / (z - z_k)^n
# (n >= 1: no logarithm, no constant).  About the other centre z_j, with zeta = z - z_j,
#     1 / (zeta + d)^n = sum_m (-1)^m C(n+m-1, m) zeta^m / d^(n+m),   d = z_j - z_k,
# so on circle j (zeta = e^{i theta}) the neighbour contributes Re sum_m T_jm e^{i m theta}
# with T_j = K_j C_k: K_1[m, n] = (-1)^n C(n+m-1, m) rho^(n+m) (d = -r12) and
# K_2[m, n] = (-1)^m C(n+m-1, m) rho^(n+m) (d = +r12).  Writing X_k = conj(C_k), the own field
# on circle k is Re sum X_kn e^{i n theta}, and the contact line Re sum G_km e^{i m theta}
# gives X_k + T_k = G_k for m >= 1 and c_k = Re T_k0 (the height of the rest of the field at
# the centre).  The data: G_k0 = c_k, G_k1 = a (p_k - i q_k), G_k2 = h_k e^{-2 i alpha_k}.
#
# Energy: -1/2 sum_k (contour integral of h dh/dr_k) with dh/dr_k = sum_m (m/a)(T_km - X_km):
#     E_D = pi/2 sum_k sum_m m |G_km|^2 - pi sum_k sum_m m Re[G_km conj T_km],
# where only m = 1, 2 enter (the data have no higher modes and m = 0 carries no flux).  The
# first sum is the isolated particles' energy; the second, the interaction, is computed
# directly, so Delta E carries no cancellation however far apart the particles are (for
# free particles ``solve_pair`` also avoids the cancellation of the minimisation over tilts).


def translation(rho: float, modes: int) -> np.ndarray:
    """P[m, n-1] = C(n+m-1, m) rho^(n+m), m = 0..modes, n = 1..modes.

    Built along anti-diagonals by Pascal's rule, C(n+m-1, m) = C(n+m-2, m) + C(n+m-2, m-1):
    sums of positive terms only, so no overflow (rho < 1/2 bounds every entry) and no
    cancellation.
    """
    p = np.zeros((modes + 1, modes + 1))
    p[0, 1:] = rho ** np.arange(1, modes + 1)
    for diag in range(2, 2 * modes + 1):
        m = np.arange(max(1, diag - modes), min(modes, diag - 1) + 1)
        n = diag - m
        p[m, n] = rho * (p[m, n - 1] + p[m - 1, n])
    return p[:, 1:]


def _neighbour_maps(rho: float, modes: int) -> tuple[np.ndarray, np.ndarray]:
    p = translation(rho, modes)
    m = np.arange(modes + 1)[:, None]
    n = np.arange(1, modes + 1)[None, :]
    return p * (-1.0) ** n, p * (-1.0) ** m


def _log_modes(rho: float, modes: int) -> tuple[np.ndarray, np.ndarray]:
    """Modes 1..modes of ln(r_1 / r_2) on circles 1 and 2 (its parts regular there)."""
    m = np.arange(1, modes + 1)
    return rho**m / m, -((-rho) ** m) / m


def _data(h1: float, h2: float, alpha1: float, alpha2: float, modes: int):
    """Columns of contact-line data G_k[m, col]: the quadrupoles, then unit tilts p1, q1, p2, q2."""
    g1 = np.zeros((modes + 1, 5), complex)
    g2 = np.zeros_like(g1)
    g1[2, 0] = h1 * np.exp(-2j * alpha1)
    g2[2, 0] = h2 * np.exp(-2j * alpha2)
    g1[1, 1], g1[1, 2], g2[1, 3], g2[1, 4] = 1.0, -1.0j, 1.0, -1.0j
    return g1, g2


def _regular_fields(rho, g1, g2, modes, variant, lowest=1):
    """T_k (modes 0..modes) for each data column, the log coefficient q and h_inf ("fixed").

    Own multipoles n = lowest..modes are kept and matched at modes m = lowest..modes; with
    lowest = 2 the own fields have no dipole and the mode-1 data are left free (see
    ``solve_pair``).
    """
    k1, k2 = _neighbour_maps(rho, modes)
    k1, k2 = k1[:, lowest - 1 :], k2[:, lowest - 1 :]  # columns: own modes lowest..modes
    size = modes - lowest + 1
    eye = np.eye(size)
    cos_block = np.block([[eye, k1[lowest:]], [k2[lowest:], eye]])  # U_k + K_k U_j = Re G_k
    sin_block = np.block([[eye, -k1[lowest:]], [-k2[lowest:], eye]])  # V_k - K_k V_j = Im G_k
    rhs = np.vstack([g1[lowest:].real, g2[lowest:].real])
    cols = g1.shape[1]
    q, h_inf = np.zeros(cols), np.zeros(cols)
    if variant == "free":
        u = np.linalg.solve(cos_block, rhs)
    else:
        # unknowns U_1, U_2, q, h_inf; the two extra rows: mode 0 on each circle, where the data
        # vanish: h_inf +- q ln(rho) + (height of the multipoles at the centre) = 0.
        l1, l2 = _log_modes(rho, modes)
        big = np.zeros((2 * size + 2, 2 * size + 2))
        big[: 2 * size, : 2 * size] = cos_block
        big[:size, 2 * size], big[size : 2 * size, 2 * size] = l1[lowest - 1 :], l2[lowest - 1 :]
        big[2 * size, size : 2 * size], big[2 * size + 1, :size] = k1[0], k2[0]
        big[2 * size, 2 * size :] = math.log(rho), 1.0
        big[2 * size + 1, 2 * size :] = -math.log(rho), 1.0
        sol = np.linalg.solve(big, np.vstack([rhs, np.zeros((2, cols))]))
        u, q, h_inf = sol[: 2 * size], sol[2 * size], sol[2 * size + 1]
    v = np.linalg.solve(sin_block, np.vstack([g1[lowest:].imag, g2[lowest:].imag]))
    c1 = u[:size] - 1j * v[:size]  # C = conj(X)
    c2 = u[size:] - 1j * v[size:]
    t1, t2 = k1 @ c2, k2 @ c1
    if variant != "free":
        l1, l2 = _log_modes(rho, modes)
        t1[1:] += l1[:, None] * q
        t2[1:] += l2[:, None] * q
    return t1, t2, q, h_inf


def _interaction_form(g1, g2, t1, t2) -> np.ndarray:
    """-pi sum_k sum_{m=1,2} m Re[G_k,m,i conj T_k,m,j]: the interaction part of the energy form."""
    w = np.array([1.0, 2.0])
    form = np.einsum("m,mi,mj->ij", w, g1[1:3], t1[1:3].conj()) + np.einsum(
        "m,mi,mj->ij", w, g2[1:3], t2[1:3].conj()
    )
    return -np.pi * form.real


@dataclass(frozen=True)
class PairSolution:
    """One solved configuration; see the module docstring for the conventions."""

    energy: float  # Delta E, in units of gamma * length^2
    tilts: tuple[float, float, float, float]  # (p1, q1, p2, q2), slopes (dimensionless)
    offsets: tuple[float, float]  # (c1, c2), lengths; (0, 0) for "fixed"
    charge: float  # coefficient of ln(r_1 / r_2) (length); 0 for free particles
    height_at_infinity: float  # h_inf (length); 0 for free particles
    modes: int


def modes_for(r12_over_a: float, tol: float) -> int:
    """Modes for relative accuracy ``tol``.

    The multipoles of each particle decay as e^{-s n}, s = arccosh(r12/2a) (the image
    singularities sit at the limit points of the bipolar system, a e^{-s} from each
    centre); the energy is stationary in them, so its error falls as e^{-2 s N} (measured:
    rate 2.0-2.2 s for gaps 1e-3 to 0.3 with prefactor below 1).
    """
    s = math.acosh(r12_over_a / 2.0)
    return max(16, math.ceil(math.log(1.0 / tol) / (2 * s)) + 10)


def solve_pair(r12, *, a=1.0, h1, h2, alpha1=0.0, alpha2=0.0, gamma=1.0, variant="free", modes=None):
    """Delta E, tilts and offsets of two pinned quadrupoles by the two-centre multipole method.

    Free particles are solved as force- and torque-free: each own field has neither a
    logarithm nor a dipole (n >= 2), and the tilt is whatever the rest of the field has at
    mode 1 (G_k1 = T_k1, i.e. the particle tilts with the slope of the rest of the field at
    its centre).  This is the minimum over the tilts (``free_by_minimisation`` checks it),
    and with G_k1 = T_k1 the mode-1 energy terms cancel identically, leaving
        Delta E = -2 pi gamma sum_k Re[G_k2 conj T_k2],
    each term computed directly, so the self terms (~ rho^8) carry no cancellation either.
    """
    if variant not in ("free", "fixed"):
        raise ValueError(f"variant must be 'free' or 'fixed'; got {variant!r}")
    if not r12 > 2 * a > 0:
        raise ValueError("r12 must exceed 2a > 0")
    rho = a / r12
    modes = modes or modes_for(r12 / a, 1e-15)
    g1, g2 = _data(h1, h2, alpha1, alpha2, modes)
    g1, g2 = g1[:, :1], g2[:, :1]
    if variant == "free":
        t1, t2, _, _ = _regular_fields(rho, g1, g2, modes, variant, lowest=2)
        t1, t2 = t1[:, 0], t2[:, 0]
        energy = -2 * np.pi * (g1[2, 0] * t1[2].conj() + g2[2, 0] * t2[2].conj()).real
        tilts = (t1[1].real / a, -t1[1].imag / a, t2[1].real / a, -t2[1].imag / a)
        return PairSolution(gamma * energy, tilts, (t1[0].real, t2[0].real), 0.0, 0.0, modes)
    t1, t2, q, h_inf = _regular_fields(rho, g1, g2, modes, variant)
    energy = _interaction_form(g1, g2, t1, t2)[0, 0]
    return PairSolution(gamma * energy, (0.0, 0.0, 0.0, 0.0), (0.0, 0.0), q[0], h_inf[0], modes)


def free_by_minimisation(r12, *, a=1.0, h1, h2, alpha1=0.0, alpha2=0.0, modes, variant="free"):
    """The free problem the way it is posed: solve for the quadrupoles and for unit tilts,
    then minimise E(tau) = form_QQ + 2 b.tau + tau.(form_tt + pi I).tau over
    tau = a (p1, q1, p2, q2) (the isolated tilts cost pi/2 |tau|^2 of area, mode-1 self
    energy, and pi/2 |tau|^2 of projected area).  Returns (Delta E, tilts, offsets, form);
    with variant="fixed" only the form (the logarithmic terms included) is meaningful."""
    rho = a / r12
    g1, g2 = _data(h1, h2, alpha1, alpha2, modes)
    t1, t2, _, _ = _regular_fields(rho, g1, g2, modes, variant)
    form = _interaction_form(g1, g2, t1, t2)
    b = form[0, 1:]
    tau = -np.linalg.solve(form[1:, 1:] + np.pi * np.eye(4), b)
    weights = np.concatenate([[1.0], tau])
    offsets = ((t1[0] @ weights).real, (t2[0] @ weights).real)
    return form[0, 0] + b @ tau, tau / a, offsets, form


# ---------------------------------------------------------------------------------------
# Cross-check: least squares on both contact circles in real space, any placement
# ---------------------------------------------------------------------------------------


def collocation(centres, refs, amplitudes, alphas, *, modes, variant="free", a=1.0, points=None):
    """Delta E, tilts and offsets with the boundary conditions imposed point by point.

    ``centres`` are complex positions, ``refs[j]`` the unit complex direction from which
    particle j's polar angle and orientation are measured; its tilts (p_j, q_j) are returned
    in that frame.  The basis Re, Im of (a / (z - z_j))^n and, for "fixed", ln|z - z1| -
    ln|z - z2| and a constant; the energy is -1/2 sum_j (contour integral of h dh/dr_j) by the
    trapezoidal rule; the interaction is the total minus pi (h1^2 + h2^2), so only for the
    near and intermediate field.
    """
    points = points or 3 * modes
    theta = 2 * np.pi * np.arange(points) / points
    ring = np.exp(1j * theta)
    z = np.concatenate([c + a * ring for c in centres])
    normal = np.concatenate([ring, ring])
    on = [np.repeat([1.0, 0.0], points), np.repeat([0.0, 1.0], points)]
    values, slopes = [], []
    for c in centres:
        w = z - c
        for n in range(1, modes + 1):
            f = (a / w) ** n
            df = -n * f / w * normal  # radial derivative of Re f and Im f: Re, Im of f'(z) e^{i theta}
            values += [f.real, f.imag]
            slopes += [df.real, df.imag]
    if variant == "free":  # h - c_j = data on circle j
        values += [-on[0], -on[1]]
        slopes += [0 * on[0], 0 * on[0]]
    else:
        values += [np.log(np.abs(z - centres[0]) / np.abs(z - centres[1])), np.ones(2 * points)]
        slopes += [(normal / (z - centres[0]) - normal / (z - centres[1])).real, 0 * on[0]]
    basis, dbasis = np.array(values).T, np.array(slopes).T
    data = []
    for j in range(2):
        local = (z - centres[j]) / refs[j]  # a e^{i phi_j} on circle j
        data.append(amplitudes[j] * np.cos(2 * (np.angle(local) - alphas[j])) * on[j])
    data = [data[0] + data[1]]
    if variant == "free":
        for j in range(2):
            local = (z - centres[j]) / refs[j]
            data += [local.real * on[j], local.imag * on[j]]  # a cos phi_j, a sin phi_j
    rhs = np.array(data).T
    sol = np.linalg.lstsq(basis, rhs, rcond=None)[0]
    height = basis[:, :-2] @ sol[:-2] if variant == "free" else basis @ sol
    flux = dbasis @ sol
    form = -0.5 * (2 * np.pi * a / points) * (height.T @ flux)
    form = (form + form.T) / 2
    if variant == "free":
        b = form[0, 1:]
        tau = -np.linalg.solve(form[1:, 1:] + 0.5 * np.pi * a * a * np.eye(4), b)
        total = form[0, 0] + b @ tau
        offsets = sol[-2:, 0] + sol[-2:, 1:] @ tau
    else:
        tau, total, offsets = np.zeros(4), form[0, 0], np.zeros(2)
    return total - np.pi * (amplitudes[0] ** 2 + amplitudes[1] ** 2), tau, offsets


# ---------------------------------------------------------------------------------------
# The far field exactly: power series in rho = a / r12 in rational arithmetic
# ---------------------------------------------------------------------------------------
#
# The same mode equations, with alpha_1 = alpha_2 = 0 (real data), solved by iteration in
# exact series arithmetic: arrays x[d, n-1] hold the coefficient of rho^d of mode n.


def _zeros(*shape):
    return np.full(shape, Fraction(0), dtype=object)


def _times(s, t, order):
    out = _zeros(order + 1)
    for d in range(order + 1):
        if s[d]:
            out[d:] += s[d] * t[: order + 1 - d]
    return out


def _regular_series(circle, x, order):
    """Modes 0..order on ``circle`` of the neighbour's multipole series x."""
    out = _zeros(order + 1, order + 1)
    for m in range(order + 1):
        for n in range(1, order + 1 - m):
            sign = (-1) ** n if circle == 1 else (-1) ** m
            out[m + n :, m] += sign * math.comb(n + m - 1, m) * x[: order + 1 - m - n, n - 1]
    return out


def _solve_series(g1, g2, order):
    x1, x2 = g1, g2
    while True:  # each pass adds at least rho^2: terminates within order/2 passes
        t1, t2 = _regular_series(1, x2, order), _regular_series(2, x1, order)
        n1, n2 = g1 - t1[:, 1:], g2 - t2[:, 1:]
        if np.array_equal(n1, x1) and np.array_equal(n2, x2):
            return t1, t2
        x1, x2 = n1, n2


def _series_data(order, quad=(0, 0), tilt=(0, 0)):
    g = [_zeros(order + 1, order), _zeros(order + 1, order)]
    for k in range(2):
        g[k][0, 1] += Fraction(quad[k])
        g[k][0, 0] += Fraction(tilt[k])
    return g


def _series_form(g, t, order):
    s = _zeros(order + 1)
    for k in range(2):
        for m in (1, 2):
            if g[k][0, m - 1]:
                s -= m * g[k][0, m - 1] * t[k][:, m]
    return s


def free_series(h1, h2, order=14):
    """Delta E / (gamma pi) of free particles with alpha1 = alpha2 = 0, to rho^order exactly."""
    cols = [
        _series_data(order, quad=(h1, h2)),
        _series_data(order, tilt=(1, 0)),
        _series_data(order, tilt=(0, 1)),
    ]
    fields = [_solve_series(*c, order) for c in cols]
    f = [[_series_form(cols[i], fields[j], order) for j in range(3)] for i in range(3)]
    y = [f[0][1], f[0][2]]  # (1 + f_tilts) y = b, by iteration
    for _ in range(order):
        y = [f[0][i] - _times(f[i][1], y[0], order) - _times(f[i][2], y[1], order) for i in (1, 2)]
    return f[0][0] - _times(f[0][1], y[0], order) - _times(f[0][2], y[1], order)


def charge_series(order=14):
    """The fixed variant's pieces for h1 = 1, h2 = 0, alpha1 = 0, exactly to rho^order.

    Returns (E0, d0, eL, dL): E0 the energy without logarithmic terms (offsets free, tilts
    zero); d0 the difference of the multipoles' heights at the two centres; eL the energy per
    unit q of the ln(r_1/r_2) field with its reflections; dL the height difference those
    reflections make.  The mode-0 conditions give q = d0 / (2 ln(1/rho) - dL), and
    Delta E / pi = E0 + q eL.
    """
    g = _series_data(order, quad=(1, 0))
    t = _solve_series(*g, order)
    l1, l2 = _zeros(order + 1, order + 1), _zeros(order + 1, order + 1)
    for m in range(1, order + 1):
        l1[m, m], l2[m, m] = Fraction(1, m), Fraction(-((-1) ** m), m)
    tl = _solve_series(-l1[:, 1:], -l2[:, 1:], order)
    e_l = _series_form(g, [tl[0] + l1, tl[1] + l2], order)
    return _series_form(g, t, order), t[0][:, 0] - t[1][:, 0], e_l, tl[0][:, 0] - tl[1][:, 0]


def _evaluate(series, rho):
    return sum(float(c) * rho**d for d, c in enumerate(series))


@pytest.fixture(scope="module")
def series():
    order = 14
    return {
        "self": free_series(1, 0, order),
        "pair": free_series(1, 1, order),
        "charge": charge_series(order),
        "fixed_pair": charge_series_pair(order),
    }


def charge_series_pair(order):
    """E0 for h1 = h2 = 1 (alpha = 0): tilts zero, offsets free (no logarithmic terms)."""
    g = _series_data(order, quad=(1, 1))
    return _series_form(g, _solve_series(*g, order), order)


# ---------------------------------------------------------------------------------------
# (1) Self-consistency and convergence of the reference
# ---------------------------------------------------------------------------------------


def test_translation_matrix_is_binomial_times_powers():
    rho, modes = 1 / 2.002, 300
    p = translation(rho, modes)
    with mpmath.workdps(30):
        for m, n in [(0, 1), (1, 1), (2, 2), (7, 300), (150, 150), (300, 1), (300, 300), (299, 17)]:
            exact = mpmath.binomial(n + m - 1, m) * mpmath.mpf(rho) ** (n + m)
            assert p[m, n - 1] == pytest.approx(float(exact), rel=5e-14)


@pytest.mark.parametrize("variant", ["free", "fixed"])
@pytest.mark.parametrize("gap", [0.05, 0.5, 3.0])
def test_energy_form_is_symmetric_and_positive(variant, gap):
    """Reciprocity: the interaction form of quadrupoles and tilts (the logarithmic terms
    included for "fixed") is symmetric; the total energy of the free minimum is positive."""
    kw = {"h1": 0.7, "h2": -0.4, "alpha1": 0.3, "alpha2": 1.1}
    energy, _, _, form = free_by_minimisation(2 + gap, modes=modes_for(2 + gap, 1e-15), variant=variant, **kw)
    assert np.max(np.abs(form - form.T)) < 1e-14 * np.max(np.abs(form))
    total = solve_pair(2 + gap, variant=variant, **kw).energy + np.pi * (0.7**2 + 0.4**2)
    assert total > 0
    assert energy + np.pi * (0.7**2 + 0.4**2) > 0


@pytest.mark.parametrize("gap", [0.01, 0.05, 0.3])
@pytest.mark.parametrize("variant", ["free", "fixed"])
def test_error_falls_geometrically_with_rate_two_arccosh(gap, variant):
    """|Delta E_N - Delta E| ~ exp(-2 s N), s = arccosh(r12/2a): the rule behind ``modes_for``."""
    r12, s = 2 + gap, math.acosh(1 + gap / 2)
    kw = {"h1": 1.0, "h2": 0.6, "alpha1": 0.3, "alpha2": 0.7, "variant": variant}
    converged = solve_pair(r12, modes=modes_for(r12, 1e-17) + 40, **kw).energy
    ns = np.array([round(k / (2 * s)) for k in (6, 12, 18, 24)])
    errors = np.array([abs(solve_pair(r12, modes=int(n), **kw).energy - converged) for n in ns])
    rate = -np.polyfit(ns, np.log(errors), 1)[0]
    assert 0.95 * 2 * s < rate < 1.15 * 2 * s
    for tol in (1e-8, 1e-13):
        n = modes_for(r12, tol)
        assert abs(solve_pair(r12, modes=n, **kw).energy - converged) < tol * abs(converged)


def test_near_contact_converges_to_machine_precision():
    """At gap 1e-3 (s = 0.032) the modes of the rule for 1e-13 and 200 more agree to 1e-13."""
    r12 = 2.001
    kw = {"h1": 1.0, "h2": 1.0, "alpha1": 0.3, "alpha2": np.pi / 2}
    n = modes_for(r12, 1e-13)
    e1, e2 = (solve_pair(r12, modes=k, **kw).energy for k in (n, n + 200))
    assert abs(e1 - e2) < 1e-13 * abs(e2)


@pytest.mark.parametrize("gap", [0.02, 0.3, 2.0, 30.0])
@pytest.mark.parametrize("angles", [(0.0, 0.0), (0.3, 1.1), (np.pi / 8, np.pi / 8)])
def test_free_minimum_is_force_and_torque_free(gap, angles):
    """Minimising over the tilts is the same as forbidding each own field a dipole."""
    kw = {"h1": 0.8, "h2": 0.5, "alpha1": angles[0], "alpha2": angles[1]}
    sol = solve_pair(2 + gap, **kw)
    energy, tilts, offsets, _ = free_by_minimisation(2 + gap, modes=sol.modes, **kw)
    # the minimisation cancels the rho^6 self terms of the fixed-tilt energy against the
    # relaxation, leaving rho^8: its rounding grows as (r12/a)^2 (seen where c = 0)
    assert energy == pytest.approx(sol.energy, rel=1e-13 * (2 + gap) ** 2)
    np.testing.assert_allclose(tilts, sol.tilts, rtol=1e-11, atol=1e-15)
    np.testing.assert_allclose(offsets, sol.offsets, rtol=1e-11, atol=1e-15)


@pytest.mark.parametrize("variant", ["free", "fixed"])
@pytest.mark.parametrize("gap", [0.05, 0.3, 1.5])
@pytest.mark.parametrize("angles", [(0.0, 0.0), (0.3, np.pi / 2), (0.3, 0.7)])
def test_reference_agrees_with_real_space_collocation(variant, gap, angles):
    r12, h = 2 + gap, (1.0, 0.6)
    sol = solve_pair(r12, h1=h[0], h2=h[1], alpha1=angles[0], alpha2=angles[1], variant=variant)
    energy, tilts, offsets = collocation((0, r12), (1, 1), h, angles, modes=90, variant=variant)
    assert energy == pytest.approx(sol.energy, rel=2e-12 if gap < 1 else 1e-11)
    np.testing.assert_allclose(tilts, sol.tilts, atol=1e-13)
    np.testing.assert_allclose(offsets, sol.offsets, atol=1e-13)


def test_invariance_under_placement_and_reference_direction():
    """Moving and rotating the pair, exchanging the labels, or measuring phi_2 from the
    direction towards particle 1 leave Delta E unchanged; the tilts follow the frame."""
    r12, h, angles = 2.4, (0.9, 0.5), (0.4, -1.0)
    ref = solve_pair(r12, h1=h[0], h2=h[1], alpha1=angles[0], alpha2=angles[1])
    e_ref, t_ref, _ = collocation((0, r12), (1, 1), h, angles, modes=60)
    assert e_ref == pytest.approx(ref.energy, rel=1e-12)
    # the same pair rotated by beta and moved: both frames rotate with the line of centres
    beta, shift = 2.2, 1.5 - 0.3j
    u = np.exp(1j * beta)
    e, t, _ = collocation((shift, shift + r12 * u), (u, u), h, angles, modes=60)
    assert e == pytest.approx(ref.energy, rel=1e-12)
    np.testing.assert_allclose(t, t_ref, atol=1e-13)
    # phi_2 measured from the direction towards particle 1: same energy, particle 2's tilt flips
    e, t, _ = collocation((0, r12), (1, -1), h, angles, modes=60)
    assert e == pytest.approx(ref.energy, rel=1e-12)
    np.testing.assert_allclose(t, np.multiply(t_ref, [1, 1, -1, -1]), atol=1e-13)
    # the labels exchanged, and the mirror image
    swapped = solve_pair(r12, h1=h[1], h2=h[0], alpha1=angles[1], alpha2=angles[0])
    mirrored = solve_pair(r12, h1=h[0], h2=h[1], alpha1=-angles[0], alpha2=-angles[1])
    assert swapped.energy == pytest.approx(ref.energy, rel=1e-13)
    assert mirrored.energy == pytest.approx(ref.energy, rel=1e-13)


@pytest.mark.parametrize("gap", [0.1, 0.7, 4.0])
def test_orientation_dependence(gap):
    """Free: Delta E = pi [(h1^2 + h2^2) Z + h1 h2 cos 2(alpha1 + alpha2) X]; fixed: plus
    pi (h1 cos 2alpha1 - h2 cos 2alpha2)^2 W, with Z, X, W from aligned solves."""
    r12 = 2 + gap
    rng = np.random.default_rng(0)

    def e(variant, h1, h2, a1=0.0, a2=0.0):
        return solve_pair(r12, h1=h1, h2=h2, alpha1=a1, alpha2=a2, variant=variant).energy / np.pi

    z_free = e("free", 1, 0)
    x_free = e("free", 1, 1) - 2 * z_free
    z_fix = e("fixed", 1, 0, np.pi / 4, 0)  # cos 2alpha1 = 0: no logarithmic terms
    w_fix = e("fixed", 1, 0) - z_fix
    x_fix = e("fixed", 1, 1) - 2 * z_fix  # equal heights: no logarithmic terms
    for _ in range(4):
        h1, h2 = rng.uniform(-1, 1, 2)
        a1, a2 = rng.uniform(-np.pi, np.pi, 2)
        c = math.cos(2 * (a1 + a2))
        assert e("free", h1, h2, a1, a2) == pytest.approx(
            (h1**2 + h2**2) * z_free + h1 * h2 * c * x_free, rel=1e-11
        )
        d = h1 * math.cos(2 * a1) - h2 * math.cos(2 * a2)
        expected = (h1**2 + h2**2) * z_fix + h1 * h2 * c * x_fix + d**2 * w_fix
        assert e("fixed", h1, h2, a1, a2) == pytest.approx(expected, rel=1e-11)


# ---------------------------------------------------------------------------------------
# (2) The far field: the reflections result and the exact series beyond it
# ---------------------------------------------------------------------------------------


def _slope(xs, ys):
    return np.polyfit(np.log(xs), np.log(np.abs(ys)), 1)[0]


def test_far_field_tends_to_the_reflections_energy_free():
    """Free, aligned, equal: Delta E / E_refl - 1 = -3 (a/r12)^4 + ...; exponent fitted."""
    r = np.array([10.0, 20.0, 40.0, 80.0])
    kw = {"a": 1.0, "h1": 0.3, "h2": 0.3, "alpha1": 0.2, "alpha2": -0.2}
    rel = [solve_pair(x, **kw).energy / reflections_energy(x, **kw) - 1 for x in r]
    assert _slope(1 / r, rel) == pytest.approx(4.0, abs=0.02)
    assert np.all(np.abs(np.array(rel) * r**4 + 3.0) < 3.0 * 3 / r**2)


def test_far_field_tends_to_the_reflections_energy_fixed():
    """Fixed, equal heights at the two centres (no logarithmic terms): relative correction
    -(2/3)(a/r12)^2: pinned particles pay for the dipole of the neighbour's field."""
    r = np.array([10.0, 20.0, 40.0, 80.0])
    kw = {"a": 1.0, "h1": 0.3, "h2": 0.3, "alpha1": 0.25, "alpha2": 0.25}
    rel = [solve_pair(x, variant="fixed", **kw).energy / reflections_energy(x, **kw) - 1 for x in r]
    assert _slope(1 / r, rel) == pytest.approx(2.0, abs=0.02)
    c = math.cos(1.0)
    assert np.all(np.abs(np.array(rel) * r**2 + 8 / (12 * c)) < 8 / (12 * c) * 10 / r**2)


def test_cross_term_of_the_free_series_starts_past_the_reflections_order(series):
    """The h1 h2 part of the free series is -12 rho^4 with nothing until rho^12."""
    cross = series["pair"] - 2 * series["self"]
    assert cross[4] == -12
    assert all(c == 0 for c in cross[5:12])
    assert float(cross[4]) * np.pi / 10**4 == pytest.approx(
        reflections_energy(10.0, a=1.0, h1=1, h2=1), rel=1e-15
    )


def test_exact_series_coefficients(series):
    """The coefficients issue 3 asks for, exact (here computed, pinned so a change is seen)."""
    self_free = series["self"]
    cross_free = series["pair"] - 2 * series["self"]
    assert {d: c for d, c in enumerate(self_free) if c} == {8: 18, 10: 48, 12: 100, 14: 180}
    assert {d: c for d, c in enumerate(cross_free) if c} == {4: -12, 12: -108, 14: -576}
    e0, d0, e_l, d_l = series["charge"]
    cross_fixed = series["fixed_pair"] - 2 * e0
    assert {d: c for d, c in enumerate(e0) if c} == {6: 4, 8: 18, 10: 52, 12: 132, 14: 352}
    assert {d: c for d, c in enumerate(cross_fixed) if c} == {4: -12, 8: -8, 10: -48, 12: -212, 14: -816}
    # closed forms: d0 = eL = -(Catalan numbers) = -(e^{-2s}), dL = sum C(2k,k)/k rho^2k, so that
    # 2 ln(1/rho) - dL = 2 arccosh(r12 / 2a) = 2 s (the bipolar coordinate of the contact lines)
    for k in range(1, 8):
        assert d0[2 * k] == e_l[2 * k] == -math.comb(2 * k, k) // (k + 1)
        assert d_l[2 * k] == Fraction(math.comb(2 * k, k), k)
        assert d0[2 * k - 1] == e_l[2 * k - 1] == d_l[2 * k - 1] == 0
    rho = 0.05  # the omitted terms are below 2000 rho^16 = 3e-18
    s = math.acosh(1 / (2 * rho))
    assert _evaluate(d0, rho) == pytest.approx(-math.exp(-2 * s), rel=1e-14)
    assert 2 * math.log(1 / rho) - _evaluate(d_l, rho) == pytest.approx(2 * s, rel=1e-14)


@pytest.mark.parametrize("r12", [8.0, 20.0, 100.0, 1e3, 1e5])
def test_solver_matches_exact_series_without_cancellation(series, r12):
    """The series through rho^14 (error ~ rho^16) against the solver: no cancellation even
    where Delta E is 1e-20 of the particles' own energy."""
    rho = 1 / r12
    tail = 2000 * rho**16  # bound on the first omitted term (coefficients below 2000)
    for h1, h2 in ((1.0, 0.0), (1.0, 1.0)):
        got = solve_pair(r12, h1=h1, h2=h2).energy / np.pi
        want = _evaluate(series["self" if h2 == 0 else "pair"], rho)
        assert abs(got - want) <= 1e-14 * abs(want) + tail
    e0, d0, e_l, _ = series["charge"]
    got = solve_pair(r12, h1=1.0, h2=0.0, variant="fixed").energy / np.pi
    s = math.acosh(r12 / 2)
    want = _evaluate(e0, rho) + _evaluate(d0, rho) * _evaluate(e_l, rho) / (2 * s)
    assert abs(got - want) <= 1e-14 * abs(want) + tail
    got = solve_pair(r12, h1=1.0, h2=1.0, variant="fixed").energy / np.pi
    assert abs(got - _evaluate(series["fixed_pair"], rho)) <= 1e-14 * abs(got) + tail


def test_fixed_logarithmic_term_is_exp_minus_4s_over_2s():
    """At any separation the logarithmic terms carry q = -d e^{-2s} / (2s) and the energy
    pi gamma d^2 e^{-4s} / (2s), d = h1 cos 2alpha1 - h2 cos 2alpha2: the far-field series
    summed (d0 = eL = -e^{-2s}, 2 ln(r12/a) - dL = 2s)."""
    for gap in (0.02, 0.5, 5.0, 50.0):
        r12 = 2 + gap
        s = math.acosh(r12 / 2)
        kw = {"h1": 0.7, "h2": -0.2, "alpha1": 0.3, "alpha2": 1.0, "variant": "fixed"}
        d = 0.7 * math.cos(0.6) + 0.2 * math.cos(2.0)
        assert solve_pair(r12, **kw).charge == pytest.approx(-d * math.exp(-2 * s) / (2 * s), rel=1e-12)
        # the same particle with and without a height difference at the centres (cos 2alpha1 = 0)
        with_log = solve_pair(r12, h1=1.0, h2=0.0, variant="fixed")
        no_log = solve_pair(r12, h1=1.0, h2=0.0, alpha1=np.pi / 4, variant="fixed")
        assert abs(no_log.charge) < 1e-15  # zero up to rounding
        w = (with_log.energy - no_log.energy) / np.pi
        assert w == pytest.approx(math.exp(-4 * s) / (2 * s), rel=1e-11)


# ---------------------------------------------------------------------------------------
# (3) Equilibrium tilts and offsets
# ---------------------------------------------------------------------------------------


def _isolated_field(h, alpha, centre, z, a=1.0):
    """Height and slope (d/dx, d/dy) at z of an isolated pinned quadrupole, Re[h a^2 e^{2i alpha}/(z-c)^2]."""
    amp = h * a * a * np.exp(2j * alpha)
    value = amp / (z - centre) ** 2
    derivative = -2 * amp / (z - centre) ** 3
    return value.real, (derivative.real, -derivative.imag)


def test_far_field_tilts_and_offsets_follow_the_neighbour():
    """Far apart, each particle tilts with the slope, and rides at the height, of its
    neighbour's isolated field at its centre; both deviations fall as (a/r12)^4."""
    h1, h2, a1, a2 = 0.8, 0.5, 0.3, 1.1
    r = np.array([10.0, 20.0, 40.0, 80.0])
    tilt_dev, offset_dev = [], []
    for r12 in r:
        sol = solve_pair(r12, h1=h1, h2=h2, alpha1=a1, alpha2=a2)
        height1, slope1 = _isolated_field(h2, a2, r12, 0.0)
        height2, slope2 = _isolated_field(h1, a1, 0.0, r12)
        slope = np.array([*slope1, *slope2])
        height = np.array([height1, height2])
        tilt_dev.append(np.max(np.abs(np.array(sol.tilts) - slope)) / np.max(np.abs(slope)))
        offset_dev.append(np.max(np.abs(np.array(sol.offsets) - height)) / np.max(np.abs(height)))
    assert _slope(1 / r, tilt_dev) == pytest.approx(4.0, abs=0.05)
    assert _slope(1 / r, offset_dev) == pytest.approx(4.0, abs=0.05)
    assert tilt_dev[-1] < 1e-7 and offset_dev[-1] < 1e-7


def test_tilts_and_offsets_near_contact():
    """Near contact the tilts are no longer the isolated neighbour's slope (and the free
    minimum agrees with the force- and torque-free solve there too)."""
    r12, kw = 2.05, {"h1": 1.0, "h2": 1.0, "alpha1": 0.0, "alpha2": np.pi / 2}
    sol = solve_pair(r12, **kw)
    _, tilts, offsets, _ = free_by_minimisation(r12, modes=sol.modes, **kw)
    np.testing.assert_allclose(tilts, sol.tilts, rtol=1e-11, atol=1e-15)
    np.testing.assert_allclose(offsets, sol.offsets, rtol=1e-11, atol=1e-15)
    _, slope1 = _isolated_field(1.0, np.pi / 2, r12, 0.0)
    assert abs(sol.tilts[0] - slope1[0]) > 0.1 * abs(slope1[0])
    # mirror symmetry of this configuration: no tilt across the line of centres, no y-slope
    assert abs(sol.tilts[1]) < 1e-14 and abs(sol.tilts[3]) < 1e-14


# ---------------------------------------------------------------------------------------
# (4) The package's solver, capsym.pair.energy(..., method="free"), against the reference.
# ---------------------------------------------------------------------------------------

_GAPS = [1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1000.0]
_CONFIGS = [  # (h1, h2, alpha1, alpha2)
    (1.0, 1.0, 0.0, 0.0),  # aligned, Fig. 8
    (0.7, -0.3, 0.3, 1.1),  # unequal amplitudes, general orientation
    (1.0, 0.0, 0.3, 1.1),  # h2 = 0: only the self terms, Delta E > 0
    (0.6, 0.9, np.pi / 8, np.pi / 8),  # cos 2(alpha1 + alpha2) = 0
    (0.4, 1.0, 1.0, np.pi / 4 - 1.0),  # cos 2(alpha1 + alpha2) = 0, other split
]


def _tolerance(reference, h1, h2, gamma=1.0):
    """1e-9 relative, with an absolute floor of 1e-12 gamma h^2 (h the larger amplitude)."""
    return 1e-9 * abs(reference) + 1e-12 * gamma * max(h1 * h1, h2 * h2)


class TestAgainstPairEnergyFree:
    """``capsym.pair.energy(r12, a=..., h1=..., h2=..., alpha1=..., alpha2=..., method="free")``."""

    @pytest.mark.parametrize("gap", _GAPS)
    @pytest.mark.parametrize("config", _CONFIGS)
    def test_scalar(self, gap, config):
        from capsym.pair import energy

        h1, h2, a1, a2 = config
        ref = solve_pair(2 + gap, h1=h1, h2=h2, alpha1=a1, alpha2=a2).energy
        got = energy(2 + gap, a=1.0, h1=h1, h2=h2, alpha1=a1, alpha2=a2, method="free", tol=1e-10)
        assert abs(got - ref) <= _tolerance(ref, h1, h2)

    def test_vectorised_over_separations_and_orientations(self):
        from capsym.pair import energy

        rng = np.random.default_rng(0)
        gaps = 10.0 ** rng.uniform(-2, 3, 12)
        a1, a2 = rng.uniform(-np.pi, np.pi, (2, 12))
        got = energy(2 + gaps, a=1.0, h1=0.5, h2=0.8, alpha1=a1, alpha2=a2, method="free")
        assert np.shape(got) == (12,)
        for k in range(12):
            ref = solve_pair(2 + gaps[k], h1=0.5, h2=0.8, alpha1=a1[k], alpha2=a2[k]).energy
            assert abs(got[k] - ref) <= _tolerance(ref, 0.5, 0.8)

    def test_units_and_zero_amplitudes(self):
        """Lengths scale with a, energies with gamma h^2; no quadrupoles, no interaction."""
        from capsym.pair import energy

        a, gamma, h1, h2 = 2.5e-6, 0.072, 3e-8, -1e-8
        r12 = 2.2 * a
        ref = solve_pair(r12, a=a, h1=h1, h2=h2, alpha1=0.4, alpha2=0.1, gamma=gamma).energy
        got = energy(r12, a=a, h1=h1, h2=h2, alpha1=0.4, alpha2=0.1, gamma=gamma, method="free")
        assert abs(got - ref) <= _tolerance(ref, h1, h2, gamma)
        assert energy(3.0, a=1.0, h1=0.0, h2=0.0, method="free") == 0.0

    def test_far_field_agrees_with_reflections(self):
        from capsym.pair import energy

        r12 = np.array([50.0, 200.0, 1000.0])
        kw = {"a": 1.0, "h1": 0.3, "h2": 0.2, "alpha1": 0.1, "alpha2": 0.5}
        got = energy(r12, method="free", **kw)
        # the reflections result is exact to relative O(rho^4): here 1.5 (h1^2 + h2^2) / (h1 h2 c) = 9.0
        assert np.all(np.abs(got / reflections_energy(r12, **kw) - 1) < 10 / r12**4)
