"""Independent numerical check of the review's sections "Isolated particles trapped on
curved interfaces" (paper lines 254-338) and "Capillary curvature energy" (lines 537-553).

Every number is rebuilt from the boundary-value problem with generic numerics (numpy and
scipy only), and compared with what :mod:`capsym` computes (its energies and torque):

* a 2-D Chebyshev(log r) x Fourier(phi) collocation solve of Laplace's equation on the
  annulus a < r < R (in s = log r the Laplacian is conformally h_ss + h_phiphi), cross-
  checked by a second-order finite-difference solve on the same (s, phi) strip;
* area integrals by 2-D quadrature (Gauss-Legendre in s or r, trapezoid in phi), never
  by integrating over the angle analytically first;
* the contact-line torque from the exact, normalised tangent / normal / conormal vectors
  built from the numerical gradient at r = a;
* a two-disk multipole collocation (decaying Fourier modes about each centre) for the
  pair energy.

Small-slope model (gamma = 1).  A disk of radius a with the pinned contact line
h(a, phi) = hq cos 2(phi - alpha) sits in the host saddle h_host = (dc/4) r^2 cos 2phi.
The energy is defined with an outer pinned circle r = R (h = h_host there):

    E(R) = int_{a<r<R} |grad h|^2/2 dA - int_{r<R} |grad h_host|^2/2 dA,   R -> inf.

Claims under test (see the report in the test docstrings):

1. E(inf) = pi hq^2 - pi hq dc a^2 cos 2alpha + pi dc^2 a^4/8, and NOT the paper's
   eq. (energy-23), pi hq^2 - (pi/2) hq dc a^2 cos 2alpha (+ 0 dc^2).
2. T_z (contact-line torque) = -dE/dalpha = -2 pi a^2 hq dc sin 2alpha.
3. In the field of a distant quadrupole the single-particle coupling
   -pi a^2 h1 dc cos 2(alpha1+alpha2), dc = 12 h2 a^2/r12^4, is by itself the pair energy
   -12 pi a^4 h1 h2 cos 2(alpha1+alpha2)/r12^4 of a two-disk solve (the paper's half
   coefficient needs the "superposition" Delta E1 + Delta E2).

Measured numbers (a = 1), quoted in the tests that rely on them:

* spectral annulus solve, N = 24..64 Chebyshev points, M = 16 Fourier points: E(R)
  changes by < 1e-12 (split form, below) for R/a = 10..160; the "direct" form (host
  integrated over the whole disk r < R, cancelling ~ pi dc^2 R^4/16) loses ~1e-15 of that,
  i.e. 2.4e-9 at R = 40a, 2.5e-8 at R = 80a;
* E(R) - E(inf) = K (a/R)^4 (measured exponent 4.00001; for hq = 0 exactly
  E(R) = (pi/8) dc^2 a^4 / (1 - (a/R)^4));
* finite differences (5-point, 4 grids, 3 Richardson steps) agree with the spectral
  E(10a) to 2e-8;
* torque ratio T_z / (-dE/dalpha) = 1 - O(slope^2): 1 - (2..4)e-6 at hq = 1e-3 a,
  dc = 1e-3/a; 1 - (2..4)e-4 at 10x the amplitudes; ~1 + 6e-8 at 0.1x;
* two-disk bilinear pair energy * r12^4 / (a^4 h1 h2 cos 2(alpha1+alpha2)) = -12 pi
  (1 + O((a/r12)^6)): -11.9999767 pi at r12 = 10a, -11.9999996 pi at r12 = 20a.
"""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lu_factor, lu_solve, toeplitz

from capsym.curvature import curvature_energy, curvature_torque
from capsym.trapping import distortion_energy

PI = math.pi


# ---------------------------------------------------------------------------------------
# The two closed forms under comparison (claim 1)
# ---------------------------------------------------------------------------------------


def _magnitude(dc, alpha):
    """capsym takes the deviatoric curvature as a magnitude: a negative dc is the saddle
    turned by a right angle."""
    return (dc, alpha) if dc >= 0 else (-dc, alpha + PI / 2)


def energy_claimed(a, hq, dc, alpha):
    """Claim 1, as capsym computes it: the distortion energy pi hq^2 plus the pinned
    closure's curvature energy, - pi hq dc a^2 cos 2alpha + pi dc^2 a^4 / 8."""
    dc, alpha = _magnitude(dc, alpha)
    return float(distortion_energy(hq, 1.0) + curvature_energy(dc, a=a, h=hq, alpha=alpha))


def energy_paper(a, hq, dc, alpha):
    """Paper eq. (energy-23) (Delta E_0 = pi hq^2), as capsym evaluates the printed closure:
    pi hq^2 - (pi/2) hq dc a^2 cos 2alpha."""
    dc, alpha = _magnitude(dc, alpha)
    return float(distortion_energy(hq, 1.0) + curvature_energy(dc, a=a, h=hq, alpha=alpha, closure="paper"))


@pytest.mark.parametrize("a,hq,dc,alpha", [(1.0, 1.0, 0.7, 0.3), (0.7, 0.3, 2.0, 2.0), (1.0, 0.4, -1.3, 1.1)])
def test_capsym_outputs_are_the_claimed_closed_forms(a, hq, dc, alpha):
    """The closed forms the solves below are compared with, written out once."""
    claimed = PI * hq**2 - PI * hq * dc * a**2 * math.cos(2 * alpha) + PI * dc**2 * a**4 / 8
    paper = PI * hq**2 - 0.5 * PI * hq * dc * a**2 * math.cos(2 * alpha)
    assert energy_claimed(a, hq, dc, alpha) == pytest.approx(claimed, rel=1e-14)
    assert energy_paper(a, hq, dc, alpha) == pytest.approx(paper, rel=1e-14)


# ---------------------------------------------------------------------------------------
# Spectral building blocks
# ---------------------------------------------------------------------------------------


def cheb(n):
    """Chebyshev-Lobatto points x_k = cos(pi k/n) and differentiation matrix (Trefethen)."""
    x = np.cos(PI * np.arange(n + 1) / n)
    c = np.hstack([2.0, np.ones(n - 1), 2.0]) * (-1.0) ** np.arange(n + 1)
    dx = x[:, None] - x[None, :]
    d = np.outer(c, 1.0 / c) / (dx + np.eye(n + 1))
    d -= np.diag(d.sum(axis=1))
    return d, x


def fourier_matrices(m):
    """First and second periodic spectral differentiation matrices on m (even) points."""
    step = 2 * PI / m
    k = np.arange(1, m)
    col1 = np.hstack([0.0, 0.5 * (-1.0) ** k / np.tan(k * step / 2)])
    col2 = np.hstack([-(PI**2) / (3 * step**2) - 1.0 / 6, -0.5 * (-1.0) ** k / np.sin(k * step / 2) ** 2])
    d1 = toeplitz(col1, np.hstack([0.0, col1[:0:-1]]))
    d2 = toeplitz(col2)
    return d1, d2


def cheb_interp_matrix(x, y):
    """Barycentric interpolation from Chebyshev-Lobatto nodes x to points y."""
    w = (-1.0) ** np.arange(len(x))
    w[0] *= 0.5
    w[-1] *= 0.5
    diff = y[:, None] - x[None, :]
    hit = np.abs(diff) < 1e-15
    diff[hit] = 1.0
    p = w / diff
    p /= p.sum(axis=1, keepdims=True)
    rows, cols = np.nonzero(hit)
    p[rows, :] = 0.0
    p[rows, cols] = 1.0
    return p


class Saddle:
    """Host h = (dc/4) r^2 cos 2(phi - beta): value and polar gradient (h_r, h_phi)."""

    def __init__(self, dc, beta=0.0):
        self.c, self.beta = dc / 4.0, beta

    def __call__(self, r, phi):
        return self.c * r**2 * np.cos(2 * (phi - self.beta))

    def grad(self, r, phi):
        return (
            2 * self.c * r * np.cos(2 * (phi - self.beta)),
            -2 * self.c * r**2 * np.sin(2 * (phi - self.beta)),
        )


def disk_dirichlet(host, rmax, nr=40, m=32):
    """int_{r<rmax} |grad host|^2 / 2 dA by Gauss-Legendre (r) x trapezoid (phi)."""
    xg, wg = np.polynomial.legendre.leggauss(nr)
    r = (xg + 1) * rmax / 2
    wr = wg * rmax / 2
    phi = 2 * PI * np.arange(m) / m
    rr, pp = r[:, None], phi[None, :]
    hr, hp = host.grad(rr, pp)
    return 0.5 * np.sum(wr[:, None] * (hr**2 + (hp / rr) ** 2) * rr) * (2 * PI / m)


class Annulus:
    """Chebyshev(s = log r) x Fourier(phi) collocation on a < r < R.

    ``solve(f, g_in, g_out)`` solves  u_ss + u_phiphi = f  with u = g_in at r = a and
    u = g_out at r = R, for arbitrary sampled data (nothing assumes a single Fourier mode).
    """

    def __init__(self, a, R, n=32, m=16):
        self.a, self.R, self.n, self.m = a, R, n, m
        d, x = cheb(n)
        self.x = x
        self.length = math.log(R / a)
        self.s = math.log(a) + (x + 1) * self.length / 2  # s[0] = log R, s[n] = log a
        self.r = np.exp(self.s)
        self.ds = d * 2 / self.length
        self.phi = 2 * PI * np.arange(m) / m
        self.dphi, d2phi = fourier_matrices(m)
        eye_m, eye_n = np.eye(m), np.eye(n + 1)
        self.lap = np.kron(self.ds @ self.ds, eye_m) + np.kron(eye_n, d2phi)
        op = self.lap.copy()
        for k in (0, n):
            op[k * m : (k + 1) * m, :] = 0.0
            op[k * m : (k + 1) * m, k * m : (k + 1) * m] = eye_m
        self.lu = lu_factor(op)
        xg, wg = np.polynomial.legendre.leggauss(2 * n + 16)
        self.interp = cheb_interp_matrix(x, xg)
        self.wq = wg * self.length / 2  # weights in s

    def sample(self, func):
        return func(self.r[:, None], self.phi[None, :])

    def solve(self, f, g_in, g_out):
        n, m = self.n, self.m
        rhs = np.array(f, dtype=float).reshape((n + 1) * m)
        rhs[0:m] = g_out
        rhs[n * m :] = g_in
        return lu_solve(self.lu, rhs).reshape(n + 1, m)

    def gradient(self, u):
        """(u_s, u_phi) on the collocation grid; |grad u|^2 r^2 = u_s^2 + u_phi^2."""
        return self.ds @ u, u @ self.dphi.T

    def dirichlet(self, u, v=None):
        """int_{a<r<R} grad u . grad v dA = int int (u_s v_s + u_phi v_phi) ds dphi."""
        us, up = self.gradient(u)
        vs, vp = (us, up) if v is None else self.gradient(v)
        ius, iup, ivs, ivp = (self.interp @ q for q in (us, up, vs, vp))
        return np.dot(self.wq, (ius * ivs + iup * ivp).sum(axis=1)) * (2 * PI / self.m)


@functools.cache
def annulus(a, R, n, m):
    """Cached grid + LU factorisation (the operator depends only on a, R, n, m)."""
    return Annulus(a, R, n, m)


def pinned_disk_energy(a, R, hq, dc, alpha, n=32, m=16, host_axis=0.0, method="split"):
    """Numerical E(R) for the pinned quadrupole in the saddle (definition in the module doc).

    method="split":  solve for the disturbance eta = h - h_host (Laplace(eta) = -Laplace(h_host),
    evaluated numerically), then E = int |grad eta|^2/2 + int grad eta . grad h_host over the
    annulus - int_{r<a} |grad h_host|^2/2 (algebraically identical to the definition, no
    large cancellation).
    method="direct": solve for h itself and subtract the host Dirichlet integral over r < R.
    """
    ann = annulus(float(a), float(R), n, m)
    host = Saddle(dc, host_axis)
    h_in = hq * np.cos(2 * (ann.phi - alpha))
    hh = ann.sample(host)
    if method == "direct":
        h = ann.solve(np.zeros_like(hh), h_in, hh[0])
        return 0.5 * ann.dirichlet(h) - disk_dirichlet(host, R), ann, h
    lap_host = (ann.lap @ hh.ravel()).reshape(hh.shape)
    eta = ann.solve(-lap_host, h_in - hh[-1], np.zeros(m))
    e = 0.5 * ann.dirichlet(eta) + ann.dirichlet(eta, hh) - disk_dirichlet(host, a)
    return e, ann, eta + hh


def extrapolate_in_R(a, hq, dc, alpha, radii=(10, 20, 40, 80), **kw):
    """E at R = radii*a, the measured exponent p of E(R) - E(inf) ~ R^-p, and E(inf)."""
    es = np.array([pinned_disk_energy(a, r * a, hq, dc, alpha, **kw)[0] for r in radii])
    d = np.diff(es)
    p = math.log2(d[-2] / d[-1]) if d[-1] != 0 and d[-2] / d[-1] > 0 else float("nan")
    e_inf = es[-1] + (es[-1] - es[-2]) / (2.0**4 - 1)  # Richardson with the (a/R)^4 law
    return es, p, e_inf


PARAMS = [  # (a, hq, dc, alpha)
    (1.0, 0.0, 1.0, 0.0),  # flat pinned disk in a saddle
    (1.0, 1.0, 1.0, 0.0),
    (1.0, 1.0, 0.7, 0.3),
    (1.0, 0.4, -1.3, 1.1),
    (1.0, 1.0, 0.0, 0.0),  # planar limit: both formulas give pi hq^2
    (0.7, 0.3, 2.0, 2.0),  # a != 1 checks the a^2 and a^4 scalings
]


# ---------------------------------------------------------------------------------------
# The solver itself
# ---------------------------------------------------------------------------------------


def test_annulus_solver_manufactured_solution():
    """Generic check of the 2-D solve and of the quadrature on a many-mode harmonic field.

    u = log r + r^3 cos 3phi + 0.3 r^-4 sin 4phi - 0.2 r^-1 cos(phi - 1) on 1 < r < 5.
    Measured: max error 3e-13 (relative to max|u| ~ 125); Dirichlet integral matches the
    exact value (from the flux formula) to 1e-13 relative.
    """
    a, R = 1.0, 5.0

    def u_exact(r, p):
        return np.log(r) + r**3 * np.cos(3 * p) + 0.3 * r**-4 * np.sin(4 * p) - 0.2 / r * np.cos(p - 1)

    ann = Annulus(a, R, n=40, m=16)
    ue = ann.sample(u_exact)
    u = ann.solve(np.zeros_like(ue), ue[-1], ue[0])
    assert np.max(np.abs(u - ue)) < 1e-10 * np.max(np.abs(ue))
    # exact Dirichlet integral: sum over modes of the boundary flux  oint u u_r r dphi
    # log r: 2 pi log(R/a);  r^k modes: pi k (R^2k - a^2k) * c^2 with sign by decay
    exact = 2 * PI * math.log(R / a) + PI * 3 * (R**6 - a**6) + PI * 4 * 0.09 * (a**-8 - R**-8)
    exact += PI * 1 * 0.04 * (a**-2 - R**-2)
    assert ann.dirichlet(u) == pytest.approx(exact, rel=1e-11)


# ---------------------------------------------------------------------------------------
# Claim 1: the energy of a pinned quadrupole in a saddle
# ---------------------------------------------------------------------------------------


@pytest.mark.parametrize("a,hq,dc,alpha", PARAMS)
def test_energy_limit_matches_claimed_formula(a, hq, dc, alpha):
    """E(R -> inf) from the numerical solve equals pi hq^2 - pi hq dc a^2 cos2a + pi dc^2 a^4/8.

    Tolerance: 1e-9 of the energy scale; the measured discretisation error (N = 24 vs 40)
    is < 1e-12 of it and the Richardson residual (next term ~ (a/R)^8) ~ 1e-15.
    """
    scale = hq**2 + abs(hq * dc) * a**2 + dc**2 * a**4
    _, p, e_inf = extrapolate_in_R(a, hq, dc, alpha)
    _, _, e_inf_coarse = extrapolate_in_R(a, hq, dc, alpha, n=24)
    disc = abs(e_inf - e_inf_coarse)
    assert disc < 1e-11 * scale  # the measured discretisation error is far below the tolerance
    if dc != 0.0:
        assert p == pytest.approx(4.0, abs=0.02)  # finite-R correction ~ (a/R)^4
    assert e_inf == pytest.approx(energy_claimed(a, hq, dc, alpha), abs=1e-9 * scale)


@pytest.mark.parametrize("a,hq,dc,alpha", [p for p in PARAMS if p[2] != 0.0])
def test_paper_energy_23_is_contradicted(a, hq, dc, alpha):
    """The paper's eq. (energy-23) misses the numerical E(inf) by (pi/2) hq dc a^2 cos2a -
    pi dc^2 a^4/8, i.e. by > 1e6 times the numerical error for every non-planar case here."""
    scale = hq**2 + abs(hq * dc) * a**2 + dc**2 * a**4
    _, _, e_inf = extrapolate_in_R(a, hq, dc, alpha)
    gap = energy_paper(a, hq, dc, alpha) - e_inf
    expected_gap = 0.5 * PI * hq * dc * a**2 * math.cos(2 * alpha) - PI * dc**2 * a**4 / 8
    assert abs(gap) > 1e-3 * scale
    assert gap == pytest.approx(expected_gap, abs=1e-9 * scale)


def test_flat_disk_in_saddle_has_positive_energy_pi_dc2_a4_over_8():
    """hq = 0 (flat pinned disk): Dirichlet's principle gives E(R) > 0 for every R, since
    h extended by 0 into r < a competes with h_host on the whole disk r < R.

    Measured (a = 1, dc = 1): E(10) = 0.3927383555, E(20) = 0.3927015361,
    E(40) = 0.3926992351, E(80) = 0.3926990913 -> E(inf) = 0.39269908170 = pi/8 (to 1e-12);
    at every R, E(R) = (pi/8) dc^2 a^4 / (1 - (a/R)^4) to ~1e-11.  The paper's formula gives 0.
    """
    for dc, a in ((1.0, 1.0), (-0.3, 2.0)):
        es, p, e_inf = extrapolate_in_R(a, 0.0, dc, 0.3)
        assert np.all(es > 0)
        assert p == pytest.approx(4.0, abs=0.02)
        assert e_inf / (dc**2 * a**4) == pytest.approx(PI / 8, rel=1e-10)
        for r, e in zip((10, 20, 40, 80), es, strict=True):
            assert e == pytest.approx(PI / 8 * dc**2 * a**4 / (1 - r**-4.0), rel=1e-10)


def test_coupling_coefficient_is_pi_not_pi_over_2():
    """Coupling coefficient K in E = ... - K hq dc a^2 cos 2alpha, from E(pi/2) - E(0) = 2 K hq dc a^2.

    Measured: K / pi = 1.000000000 (claim: 1, paper: 1/2), alignment-independent of host axis.
    """
    a, hq, dc = 1.0, 0.8, 0.6
    for beta in (0.0, 0.4):  # rotate the host saddle: only alpha - beta matters
        e_par = extrapolate_in_R(a, hq, dc, beta, host_axis=beta)[2]
        e_perp = extrapolate_in_R(a, hq, dc, beta + PI / 2, host_axis=beta)[2]
        k = (e_perp - e_par) / (2 * hq * dc * a**2)
        assert k / PI == pytest.approx(1.0, rel=1e-9)
        assert abs(k / PI - 0.5) > 0.4


def test_direct_and_split_energies_agree():
    """Both area integrals of the definition taken literally (h solved directly, host over
    r < R) agree with the split form; the gap is the cancellation round-off of
    ~pi dc^2 R^4/16 (measured 4e-12 at R = 10a, 1.2e-10 at 20a, 2.4e-9 at 40a)."""
    a, hq, dc, alpha = 1.0, 1.0, 0.7, 0.3
    for r, tol in ((10, 1e-8), (20, 1e-8), (40, 1e-7)):
        e_split = pinned_disk_energy(a, r, hq, dc, alpha)[0]
        e_direct = pinned_disk_energy(a, r, hq, dc, alpha, n=32, method="direct")[0]
        assert e_direct == pytest.approx(e_split, abs=tol)


def fd_energy(a, R, hq, dc, alpha, ns, m):
    """Second-order finite differences on the (s, phi) strip for eta = h - h_host, with the
    discrete Dirichlet form (edge differences) for the area integrals."""
    s = np.linspace(math.log(a), math.log(R), ns + 1)
    h_s = s[1] - s[0]
    phi = 2 * PI * np.arange(m) / m
    h_p = 2 * PI / m
    host = Saddle(dc)
    hh = host(np.exp(s)[:, None], phi[None, :])
    eta = np.zeros((ns + 1, m))
    eta[0] = hq * np.cos(2 * (phi - alpha)) - hh[0]  # s[0] = log a
    ni = ns - 1
    e1 = np.ones(ni)
    lap_s = sp.diags([e1[:-1], -2 * e1, e1[:-1]], [-1, 0, 1]) / h_s**2
    em = np.ones(m)
    lap_p = sp.diags([em[:-1], -2 * em, em[:-1]], [-1, 0, 1], format="lil")
    lap_p[0, m - 1] = lap_p[m - 1, 0] = 1.0
    lap_p = lap_p.tocsr() / h_p**2
    op = sp.kron(lap_s, sp.identity(m)) + sp.kron(sp.identity(ni), lap_p)
    full_host = hh  # Laplace(host) discretised the same way
    lh = (np.diff(full_host, 2, axis=0)[:, :] / h_s**2) + (
        (np.roll(full_host, -1, 1) - 2 * full_host + np.roll(full_host, 1, 1))[1:-1] / h_p**2
    )
    rhs = -lh
    rhs[0] -= eta[0] / h_s**2
    eta[1:-1] = spla.spsolve(op.tocsc(), rhs.ravel()).reshape(ni, m)

    def form(u, v):
        us, vs = np.diff(u, axis=0), np.diff(v, axis=0)
        up, vp = np.roll(u, -1, 1) - u, np.roll(v, -1, 1) - v
        wt = np.ones(ns + 1)
        wt[[0, -1]] = 0.5
        return np.sum(us * vs) * h_p / h_s + np.sum(wt[:, None] * up * vp) * h_s / h_p

    return 0.5 * form(eta, eta) + form(eta, hh) - disk_dirichlet(host, a)


def test_finite_differences_confirm_spectral_energy():
    """A second, unrelated discretisation: 5-point FD on (ns, m) = (40, 16) * 2^k, k = 0..3,
    Richardson in h^2, h^4, h^6.  Measured at R = 10a: raw FD errors -0.54, -0.074, -0.0145,
    -0.0034 (ratios 7.3, 5.1, 4.3 -> 4: second order with a large h^4 term, coming from the
    conditionally convergent cross term int grad eta . grad h_host); after the three
    Richardson steps FD - spectral = 2e-8."""
    a, R, hq, dc, alpha = 1.0, 10.0, 1.0, 0.7, 0.3
    e_spec = pinned_disk_energy(a, R, hq, dc, alpha)[0]
    table = [[fd_energy(a, R, hq, dc, alpha, 40 * 2**k, 16 * 2**k) for k in range(4)]]
    err = [x - e_spec for x in table[0]]
    assert err[2] / err[3] == pytest.approx(4.0, abs=0.5)  # second-order convergence
    for p in (2, 4, 6):
        prev = table[-1]
        table.append([(2**p * prev[i + 1] - prev[i]) / (2**p - 1) for i in range(len(prev) - 1)])
    assert abs(table[2][-1] - e_spec) < abs(table[1][-1] - e_spec) / 8  # h^4 after one step
    assert table[-1][0] == pytest.approx(e_spec, abs=1e-6)
    assert abs(table[-1][0] - energy_paper(a, hq, dc, alpha)) > 0.5


# ---------------------------------------------------------------------------------------
# Claim 2: contact-line torque
# ---------------------------------------------------------------------------------------


def contact_line_torque(a, R, hq, dc, alpha, n=32, m=32):
    """T_z = oint (C x m)_z ds with the exact unit vectors of the numerical surface."""
    _, ann, h = pinned_disk_energy(a, R, hq, dc, alpha, n=n, m=m)
    hs, hp = ann.gradient(h)
    phi = ann.phi
    h0, hr, hphi = h[-1], hs[-1] / a, hp[-1]  # row -1 is r = a
    cos, sin = np.cos(phi), np.sin(phi)
    hx = hr * cos - hphi / a * sin
    hy = hr * sin + hphi / a * cos
    curve = np.stack([a * cos, a * sin, h0], axis=1)
    dcurve = np.stack([-a * sin, a * cos, hphi], axis=1)  # dC/dphi
    speed = np.linalg.norm(dcurve, axis=1)
    e_t = dcurve / speed[:, None]
    e_n = np.stack([-hx, -hy, np.ones_like(hx)], axis=1)
    e_n /= np.linalg.norm(e_n, axis=1)[:, None]
    conormal = np.cross(e_t, e_n)
    assert np.allclose(np.linalg.norm(conormal, axis=1), 1.0, atol=1e-12)  # e_t is tangent to the surface
    assert np.all(conormal[:, 0] * cos + conormal[:, 1] * sin > 0.99)  # points away from the disk
    torque = np.cross(curve, conormal)[:, 2]
    return np.sum(torque * speed) * (2 * PI / m)


def minus_dE_dalpha(a, R, hq, dc, alpha, step=0.02):
    e = [pinned_disk_energy(a, R, hq, dc, alpha + k * step)[0] for k in (-2, -1, 1, 2)]
    return -(e[0] - 8 * e[1] + 8 * e[2] - e[3]) / (12 * step)


@pytest.mark.parametrize("alpha", [0.3, 1.0, 2.5])
def test_contact_line_torque_equals_minus_dE_dalpha(alpha):
    """Measured at hq = 1e-3 a, dc = 1e-3/a, R = 80a (alpha = 0.3, 1.0, 2.5):
    T_z / (-dE/dalpha) - 1 = -2.1e-6, -3.9e-6, -2.9e-6 (the deviation scales as
    amplitude^2: -2.1e-4, -4.0e-4, -2.9e-4 at 10x the amplitudes); T_z / (-2 pi a^2 hq dc
    sin 2alpha) is the same to 6e-8 (the finite-R and finite-step error of -dE/dalpha);
    against the paper's derivative -pi a^2 hq dc sin 2alpha the ratio is 1.999992-1.999996."""
    a, R = 1.0, 80.0
    hq, dc = 1e-3 * a, 1e-3 / a
    tz = contact_line_torque(a, R, hq, dc, alpha)
    md = minus_dE_dalpha(a, R, hq, dc, alpha)
    claimed = float(curvature_torque(dc, a=a, h=hq, alpha=alpha))  # -2 pi a^2 hq dc sin 2alpha
    paper = -PI * a**2 * hq * dc * math.sin(2 * alpha)  # the derivative of the printed energy
    assert tz / md == pytest.approx(1.0, abs=2e-5)
    assert tz / claimed == pytest.approx(1.0, abs=2e-5)
    assert md / claimed == pytest.approx(1.0, abs=3e-7)  # measured -6.1e-8
    assert tz / paper == pytest.approx(2.0, abs=4e-5)
    # the residual is a higher-order (slope^2) effect: it grows ~100x for 10x amplitudes
    dev_small = abs(tz / md - 1)
    dev_big = abs(contact_line_torque(a, R, 10 * hq, 10 * dc, alpha) / (100 * md) - 1)
    assert 30 < dev_big / dev_small < 300


# ---------------------------------------------------------------------------------------
# Claim 3: pair consistency
# ---------------------------------------------------------------------------------------


def pair_energy(h1, h2, alpha1, alpha2, r12, a=1.0, nmodes=16, m=64):
    """Two disks at (0, 0) and (r12, 0), contact lines pinned to h_j cos 2(phi - alpha_j)
    plus free height and tilt (modes 0, 1 free; force- and torque-free <=> no own monopole
    or dipole).  Own fields: sum_{n=2}^{nmodes} Re(C w^-n), w = (z - z_j)/a, collocated on
    m points of each contact line (modes 2..nmodes matched).

    Returns (Dirichlet energy of the fluid, tilt correction sum pi a^2 |tilt|^2/2, residual).
    The tilt correction restores the true hole area pi a^2 of a tilted disk.
    """
    centres = np.array([0.0, r12], dtype=complex)
    amps, angles = (h1, h2), (alpha1, alpha2)
    phi = 2 * PI * np.arange(m) / m
    e = np.exp(1j * phi)
    basis = [(j, n, c) for j in range(2) for n in range(2, nmodes + 1) for c in (1.0, 1j)]
    val = np.zeros((2, m, len(basis)))
    drho = np.zeros((2, m, len(basis)))
    for i in range(2):
        z = centres[i] + a * e
        for col, (j, n, c) in enumerate(basis):
            w = (z - centres[j]) / a
            val[i, :, col] = (c * w**-n).real
            drho[i, :, col] = (c * (-n) * w ** (-n - 1) / a * e).real  # Re(g'(z) e^{i phi})
    rows, rhs = [], []
    for i in range(2):
        target = amps[i] * np.cos(2 * (phi - angles[i]))
        for n in range(2, nmodes + 1):
            for proj in (np.cos(n * phi), np.sin(n * phi)):
                rows.append(proj @ val[i] * 2 / m)
                rhs.append(proj @ target * 2 / m)
    coef = np.linalg.solve(np.array(rows), np.array(rhs))
    energy = tilt = resid = 0.0
    for i in range(2):
        h, hr = val[i] @ coef, drho[i] @ coef
        energy += -0.5 * np.sum(h * hr) * a * (2 * PI / m)  # fluid normal is -e_rho
        c1, s1 = (np.sum(h * f) * 2 / m for f in (np.cos(phi), np.sin(phi)))
        tilt += 0.5 * PI * a**2 * (c1**2 + s1**2) / a**2
        spec = np.fft.rfft(h - amps[i] * np.cos(2 * (phi - angles[i]))) / m
        resid = max(resid, float(np.abs(spec[2:]).max()))
    return energy, tilt, resid


def test_isolated_pinned_quadrupole_energy_is_pi_h2():
    e, tilt, resid = pair_energy(1.0, 0.0, 0.2, 0.0, 1e6)
    assert resid < 1e-14 and tilt < 1e-20
    assert e == pytest.approx(PI, rel=1e-12)


def test_neighbour_field_is_a_saddle_of_deviatoric_curvature_12_h2_a2_over_r12_4():
    """Hessian (finite differences) of h2 a^2 cos 2(theta - alpha2)/rho^2 at distance r12:
    c1 - c2 = 12 h2 a^2/r12^4 (1 + O(a^2/r12^2) from the stencil), principal axis -alpha2."""
    a, h2, alpha2, r12 = 1.0, 0.7, 0.35, 50.0

    def field(x, y):
        w = complex(x - r12, y)
        return h2 * a**2 * math.cos(2 * (math.atan2(w.imag, w.real) - alpha2)) / abs(w) ** 2

    d = 0.05
    hxx = (field(d, 0) - 2 * field(0, 0) + field(-d, 0)) / d**2
    hyy = (field(0, d) - 2 * field(0, 0) + field(0, -d)) / d**2
    hxy = (field(d, d) - field(d, -d) - field(-d, d) + field(-d, -d)) / (4 * d**2)
    eig = np.linalg.eigvalsh([[hxx, hxy], [hxy, hyy]])
    assert abs(hxx + hyy) < 1e-4 * abs(eig).max()  # harmonic: zero mean curvature
    assert abs(eig[1] - eig[0]) == pytest.approx(12 * abs(h2) * a**2 / r12**4, rel=1e-6)
    # host (dc/4) r^2 cos 2(phi + alpha2): hxx - hyy = dc cos 2alpha2, 2 hxy = -dc sin 2alpha2
    dc = 12 * h2 * a**2 / r12**4
    assert hxx - hyy == pytest.approx(dc * math.cos(2 * alpha2), rel=1e-6)
    assert 2 * hxy == pytest.approx(-dc * math.sin(2 * alpha2), rel=1e-6)


@pytest.mark.parametrize("alpha1,alpha2", [(0.0, 0.0), (0.3, 0.1), (0.9, -0.4), (1.2, 0.7)])
def test_pair_energy_is_single_particle_coupling_without_superposition(alpha1, alpha2):
    """Bilinear part of the two-disk energy, [E(h1, h2) - E(h1, -h2)]/2 (exact for a quadratic
    form), versus the single-particle coupling in the neighbour's saddle.

    Measured: bilinear * r12^4 / (pi a^4 h1 h2 cos 2(a1+a2)) = -11.99997665 (r12 = 10a),
    -11.99999963 (20a): -12 (Stamou) with a relative correction ~ (a/r12)^6.
    The single-particle coupling -pi a^2 h1 dc cos 2(a1+a2) (claim 1), dc = 12 h2 a^2/r12^4,
    gives -12 by itself; the paper's -(pi/2) a^2 h1 dc cos gives -6 alone and needs
    Delta E1 + Delta E2; the claimed formula "superposed" would double count (-24).
    """
    a, h1, h2 = 1.0, 1.0, 0.6
    cos_sum = math.cos(2 * (alpha1 + alpha2))
    for r12, tol in ((10.0, 5e-5), (20.0, 1e-6)):
        ep = pair_energy(h1, h2, alpha1, alpha2, r12)[0]
        em = pair_energy(h1, -h2, alpha1, alpha2, r12)[0]
        bilinear = 0.5 * (ep - em)
        stamou = -12 * PI * a**4 * h1 * h2 * cos_sum / r12**4
        assert bilinear == pytest.approx(stamou, abs=tol * abs(12 * PI * a**4 * h1 * h2 / r12**4))
        dc = 12 * h2 * a**2 / r12**4
        # single-particle numerical solve in that saddle (axis -alpha2), coupling part only
        e_both = extrapolate_in_R(a, h1, dc, alpha1, host_axis=-alpha2)[2]
        e_hq = extrapolate_in_R(a, h1, 0.0, alpha1, host_axis=-alpha2)[2]
        e_dc = extrapolate_in_R(a, 0.0, dc, alpha1, host_axis=-alpha2)[2]
        coupling_numeric = e_both - e_hq - e_dc
        scale = 12 * PI * a**4 * abs(h1 * h2) / r12**4
        assert coupling_numeric == pytest.approx(-PI * a**2 * h1 * dc * cos_sum, abs=1e-6 * scale)
        assert coupling_numeric == pytest.approx(bilinear, abs=tol * scale)  # alone, no doubling
        if abs(cos_sum) > 0.1:
            paper_alone = -0.5 * PI * a**2 * h1 * dc * cos_sum
            assert abs(paper_alone - bilinear) > 0.4 * abs(bilinear)
            assert 2 * paper_alone == pytest.approx(bilinear, abs=tol * scale)  # needs Delta E1 + Delta E2
            assert abs(2 * coupling_numeric - bilinear) > 0.9 * abs(bilinear)  # doubling would be wrong


def test_flat_disk_next_to_quadrupole_has_pi_dc2_a4_over_8():
    """h2 = 0: a flat (free to shift/tilt) disk in the field of a quadrupole h1.  With the
    tilt correction, E - pi h1^2 = pi dc^2 a^4/8 (dc = 12 h1 a^2/r12^4), i.e. 18 pi h1^2 a^8/r12^8
    up to O(r12^-10): measured (E + tilt - pi h1^2) r12^8/pi = 18.490, 18.121 for r12 = 10, 20 a
    (-> 17.9975 after removing the r12^-2 correction) -- the dc^2 term of claim 1 (paper: 0).  Without the tilt
    correction the leading term is the -2 pi h1^2 a^6/r12^6 hole of the tilted disk."""
    vals = []
    for r12 in (10.0, 20.0):  # beyond ~30a the O(1e-11) quantity drowns in round-off of E ~ pi
        e, tilt, _ = pair_energy(1.0, 0.0, 0.4, 0.0, r12)
        assert (e - PI) * r12**6 / PI == pytest.approx(-2.0, rel=0.1)
        vals.append((e + tilt - PI) * r12**8 / PI)
    assert vals[0] == pytest.approx(18.49, abs=0.01) and vals[1] == pytest.approx(18.12, abs=0.01)
    extrapolated = (4 * vals[1] - vals[0]) / 3  # O(r12^-2) relative correction removed
    assert extrapolated == pytest.approx(18.0, rel=1e-3)  # measured 17.9975
