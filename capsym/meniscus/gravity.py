"""The meniscus with gravity: (laplacian - 1/lc^2) eta = 0 outside the footprints, by a second-kind equation.

The same decomposition as the Laplace solver (``capsym.meniscus.solver``): each particle's
field alone, u_k, then the rest w, whose data are small where the particles are far apart.
Representation on every curve: the modified-Helmholtz double layer of a density
(``capsym.meniscus.helmholtz``: exterior limit D - 1/2, interior D + 1/2 on a container),
plus on each exterior curve the monopole c_k K0(|z - z_k| / lc) with the density's mean held
at zero.  Without the monopole the double layer alone would carry a net vertical force only
through its near-null constant mode (eigenvalue ~ (a/lc)^2 ln(lc/a)), so the system would
degrade as lc grows; with it the conditioning is that of the Laplace solver at every lc.

Normal derivatives on a contact line: the double layer's normal derivative is continuous,
so everything except the curve's own monopole is, near the curve, a regular solution inside
it too, with interior values (exterior value + own density - own monopole); its normal
derivative is the interior Dirichlet-to-Neumann map ``helmholtz.dtn`` of those values (self
blocks only: no near-singular sum between curves is ever formed), plus the monopole's, exact.

Footprint bookkeeping (result ``meniscus.gravity_free``): a particle's rigid motion
rho = C + p . (x - x_c) counts its footprint as interface at the plane rho, i.e. adds
(gamma/2) int_footprint (|p|^2 + rho^2 / lc^2) dA, the projected-area term of ``capsym.pair``
with the hydrostatic energy of the liquid the heave and tilt displace (a particle whose
weight balances its buoyancy at rho = 0).  Then the free conditions are, for each rigid
mode phi in (1, x - x_c, y - y_c) the particle is free in,

    int_contact line phi dh/dn ds = <rho, phi>,   <u, v> = int_footprint (grad u . grad v + u v / lc^2) dA,

n into the liquid: the vertical force and the torques of the contact line balance the
buoyancy of the displaced liquid (and the tilted footprint's area).

Hosts: ``Planar`` and ``Micropost`` (made ``DecayingMicropost``, lc tan(psi) K0(L/lc) /
K1(Rm/lc): result ``meniscus.gravity_post_host``); the harmonic hosts (Tilt, Saddle,
Harmonic) solve Laplace's equation, not this one, and are refused.  Containers work (the
interior limit D + 1/2 on them, no monopole).  Size: the operator is assembled (``DENSE``
nodes at most; GMRES with the curves' own blocks as preconditioner beyond ``DIRECT``); the
FMMLIB2D Helmholtz sums (``hfmm2dparttarg``) would need an imaginary wavenumber, which
this path does not use.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
from scipy import special

from capsym.meniscus import helmholtz
from capsym.meniscus.hosts import DecayingMicropost, Micropost, Planar
from capsym.meniscus.nodes import place
from capsym.meniscus.shapes import Circle

__all__ = ["DENSE", "PER_CURVE", "check_host", "difference", "monopole", "resolve", "solve_once"]

#: nodes up to which the gravity operator is assembled; beyond there is no fast path
DENSE = 6000
#: nodes up to which the system is solved by LU, beyond by GMRES
DIRECT = 2500
#: nodes per curve up to which its self blocks (dense, several n^2 arrays) are assembled
PER_CURVE = 4000
#: relative precision of the Helmholtz multipole sums at iprec = 4 (measured 1e-13 at lc = 1e8)
FMM_PRECISION = 1e-12
_EPS = np.finfo(float).eps
_EULER = 0.5772156649015329


def check_host(host, lc):
    """The host with gravity: Planar, or a Micropost made decaying (others raise, saying why)."""
    if isinstance(host, Planar):
        return host
    if isinstance(host, Micropost):
        return host.with_gravity(lc)
    if isinstance(host, DecayingMicropost):
        if host.lc != lc:
            raise ValueError(f"the host's capillary length {host.lc:g} is not the solve's lc={lc:g}")
        return host
    raise ValueError(
        f"with a finite capillary length lc={lc:g} the host must solve (laplacian - 1/lc^2) h = 0: "
        f"{type(host).__name__} is a harmonic (Laplace) field and does not; use Planar() "
        "or Micropost (or lc=math.inf)"
    )


def resolve(curves, base, tol, lc):
    """Base nodes raised so that the spacing is at most lc / beta (the kernels' decay length).

    beta = (ln(1/tol) + 4) / (2 pi), as the clustering near close approaches: the
    trapezoidal rule for a kernel analytic in a strip of width ~ lc then errs by ~ tol.
    """
    beta = (math.log(1 / tol) + 4) / (2 * math.pi)
    out = []
    for c, n in zip(curves, base, strict=True):
        perimeter = float(np.sum(np.abs(c.shape.dz(2 * np.pi * np.arange(256) / 256))) * 2 * np.pi / 256)
        out.append(max(n, math.ceil(perimeter * beta / lc)))
    return out


def _k0(x):
    return special.k0e(x) * np.exp(-x)


def _k1(x):
    return special.k1e(x) * np.exp(-x)


def monopole(z, centre, lc, radius):
    """K0(|z - centre| / lc) / K0(radius / lc) and its gradient (d/dx + i d/dy) at points z.

    Scaled by the value at ``radius`` (the footprint's size) so that it neither under- nor
    overflows on its own curve for any radius / lc.
    """
    w = np.asarray(z) - centre
    r = np.abs(w)
    x, x0 = r / lc, radius / lc
    scale = np.exp(x0 - x) / special.k0e(x0)
    return special.k0e(x) * scale, -special.k1e(x) * scale / lc * w / r


def _modes(c):
    """The rigid modes the particle is free in: values on its nodes, and their gradients."""
    rel = c.nodes.z - c.centre
    modes = []
    if c.heave_free:
        modes.append((np.ones(c.nodes.n), 0j))
    if c.tilt_free:
        modes += [(rel.real, 1.0 + 0j), (rel.imag, 1j)]
    return modes


def _gram(c, lc):
    """<phi_i, phi_j> over the footprint for the free rigid modes (area moments by Green's theorem)."""
    nd = c.nodes
    rel = nd.z - c.centre
    X, Y = rel.real, rel.imag
    nx = nd.normal.real * nd.ds

    def integral(p):  # int_footprint p dA = oint P n_x ds with dP/dX = p
        return float(np.sum(p * nx))

    area = integral(X)
    mx, my = integral(X**2 / 2), integral(X * Y)
    jxx, jxy, jyy = integral(X**3 / 3), integral(X**2 * Y / 2), integral(X * Y**2)
    full = np.array(
        [
            [area / lc**2, mx / lc**2, my / lc**2],
            [mx / lc**2, area + jxx / lc**2, jxy / lc**2],
            [my / lc**2, jxy / lc**2, area + jyy / lc**2],
        ]
    )
    keep = ([0] if c.heave_free else []) + ([1, 2] if c.tilt_free else [])
    return full[np.ix_(keep, keep)]


class _Blocks:
    """Per curve: its self blocks, its interior Dirichlet-to-Neumann map and its monopole."""

    def __init__(self, c, lc):
        nd = c.nodes
        if nd.circle_radius is not None:
            self.S, self.D, self.T, self.dtn = _circle_blocks(nd.n, nd.circle_radius, lc)
        else:
            self.S, self.D, self.T = helmholtz.self_blocks(nd, lc)
            self.dtn = helmholtz.dtn(nd, self.D, self.T, lc)
        sign = 0.5 if c.kind == "container" else -0.5
        self.limit = self.D + sign * np.eye(nd.n)
        if c.kind != "container":
            g, grad = monopole(nd.z, c.centre, lc, c.shape.size)
            self.g, self.dn_g = g, np.real(np.conj(nd.normal) * grad)


@lru_cache(maxsize=32)
def _circle_blocks(n: int, radius: float, lc: float):
    """(S, D, T, dtn) of a circle with n uniform nodes (read-only, shared between calls).

    The kernels depend on the nodes' distances and normals only, the same for every circle
    of one radius (its centre and the node count fixed), so one set serves them all.
    """
    nd = place(Circle((0.0, 0.0), radius), n, [], n=n)
    S, D, T = helmholtz.self_blocks(nd, lc)
    out = (S, D, T, helmholtz.dtn(nd, D, T, lc, radius))
    for a in out:
        a.flags.writeable = False
    return out


def _isolated(c, b, data, lc):
    """Particle c alone: density, monopole, rigid motion (coefficients of the free modes)."""
    nd = c.nodes
    n = nd.n
    modes = _modes(c)
    m = len(modes)
    a = np.zeros((n + 1 + m, n + 1 + m))
    rhs = np.zeros(n + 1 + m)
    a[:n, :n] = b.limit
    a[:n, n] = b.g
    for j, (phi, _) in enumerate(modes):
        a[:n, n + 1 + j] = -phi
    a[n, :n] = 1.0 / n
    rhs[:n] = data
    gram = _gram(c, lc)
    for i, (phi, _) in enumerate(modes):
        row = (phi * nd.ds) @ b.dtn
        a[n + 1 + i, :n] = row
        a[n + 1 + i, n] = np.sum(phi * b.dn_g * nd.ds) - row @ b.g
        for j, (phj, _) in enumerate(modes):
            a[n + 1 + i, n + 1 + j] = row @ phj - gram[i, j]
        rhs[n + 1 + i] = -row @ data
    x = np.linalg.solve(a, rhs)
    return x[:n], x[n], x[n + 1 :]


def _assemble(curves, blocks, start, lc):
    """The double layers of every curve at every node (self blocks: the limits)."""
    total = int(start[-1])
    mat = np.empty((total, total))
    z = np.concatenate([c.nodes.z for c in curves])
    for j, c in enumerate(curves):
        cols = slice(int(start[j]), int(start[j + 1]))
        for i in range(len(curves)):
            rows = slice(int(start[i]), int(start[i + 1]))
            if i == j:
                mat[rows, cols] = blocks[j].limit
            else:
                mat[rows, cols] = helmholtz.double_layer_matrix(z[rows], c.nodes, lc)
    return mat, z


def solve_once(host, container, curves, base, bumps, scale, gamma, lc, max_nodes):
    for c, n, bb in zip(curves, base, bumps, strict=True):
        c.nodes = place(c.shape, n, bb, scale)
    sizes = [c.nodes.n for c in curves]
    total = sum(sizes)
    worst = int(np.argmax(sizes))
    if sizes[worst] > PER_CURVE:
        c = curves[worst]
        name = f"particle {c.index}" if c.kind == "particle" else f"{c.kind} {c.index}"
        raise ValueError(
            f"{name} needs {sizes[worst]} nodes (spacing at most lc / beta along it, lc={lc:g}), above the "
            f"{PER_CURVE} nodes per curve whose self blocks are assembled: loosen tol, or raise lc"
        )
    if total > max_nodes:
        raise ValueError(
            f"the solve needs {total} nodes, above the budget of {max_nodes} (loosen tol, or use fewer "
            "or further-apart particles; with gravity the node spacing is at most lc / beta)"
        )
    start = np.concatenate([[0], np.cumsum(sizes)])
    blocks = [_Blocks(c, lc) for c in curves]

    iso = {}
    for k, c in enumerate(curves):
        if c.kind != "particle":
            continue
        data = c.particle.height.on(c.shape, c.nodes.theta)
        sigma, coef, rigid = _isolated(c, blocks[k], data, lc)
        f = data + sum((r * phi for r, (phi, _) in zip(rigid, _modes(c), strict=True)), np.zeros(c.nodes.n))
        iso[k] = {"sigma": sigma, "coef": coef, "rigid": rigid, "f": f, "data": data}

    # unknowns: tau, then per exterior curve its monopole, then per particle its free modes
    exterior = [k for k, c in enumerate(curves) if c.kind != "container"]
    free = [(k, i) for k in exterior for i in range(len(_modes(curves[k])))]
    grams = {k: _gram(curves[k], lc) for k in exterior}
    local = _LocalRows(curves, blocks, start, exterior, free, grams, host, lc)
    if total <= DENSE:
        x = _dense_solve(curves, blocks, start, iso, host, lc, local)
    else:
        x = _fast_solve(curves, blocks, start, iso, host, lc, local)
    tau = x[:total]
    coefs = dict(zip(exterior, x[total : total + len(exterior)], strict=True))
    drigid = {}
    for r, (k, _) in enumerate(free):
        drigid.setdefault(k, []).append(x[total + len(exterior) + r])
    state = _finish(curves, host, iso, blocks, start, tau, coefs, drigid, gamma, lc)
    if not (np.isfinite(state["energy"]) and np.all(np.isfinite(state["forces"]))):
        raise ValueError(f"the gravity solve gave a non-finite energy at lc={lc:g} with {total} nodes")
    state["plan"] = (base, bumps, scale)
    state["iterations"] = 0
    diam = max(2 * c.shape.size for c in curves)
    # the self blocks' log split cancels up to I0(diameter / lc) against K0 (``helmholtz``)
    state["rounding"] *= helmholtz.rounding_floor(diam, lc) / _EPS
    if total > DENSE:  # the multipole sums' precision, relative to the particles' own fields
        state["rounding"] += FMM_PRECISION * float(np.sum(np.abs(state["self_energies"])))
    return state


class _LocalRows:
    """The augmented system's parts local to one curve: monopole rows, free-mode columns and rows."""

    def __init__(self, curves, blocks, start, exterior, free, grams, host, lc):
        self.exterior, self.free, self.total = exterior, free, int(start[-1])
        self.m = len(exterior) + len(free)
        self.rows_of = [slice(int(start[k]), int(start[k + 1])) for k in range(len(curves))]
        self.entries = []  # per free row: (curve, phi, dtn row, monopole coefficient, {column: value}, rhs)
        for k, i in free:
            c, bk = curves[k], blocks[k]
            modes = _modes(c)
            phi = modes[i][0]
            row = (phi * c.nodes.ds) @ bk.dtn
            own = {r2: row @ modes[j][0] - grams[k][i, j] for r2, (k2, j) in enumerate(free) if k2 == k}
            hv = host.value(c.nodes.z)
            dn_host = np.real(np.conj(c.nodes.normal) * host.gradient(c.nodes.z))
            mono = np.sum(phi * bk.dn_g * c.nodes.ds) - row @ bk.g
            self.entries.append((k, phi, row, mono, own, row @ hv - np.sum(phi * dn_host * c.nodes.ds)))

    def rhs(self):
        return np.array([0.0] * len(self.exterior) + [e[5] for e in self.entries])


def _dense_solve(curves, blocks, start, iso, host, lc, local):
    total, ext, m = local.total, local.exterior, local.m
    mat, z_all = _assemble(curves, blocks, start, lc)
    sig_all = np.concatenate(
        [iso[k]["sigma"] if k in iso else np.zeros(c.nodes.n) for k, c in enumerate(curves)]
    )
    rhs = np.zeros(total)
    for i, ci in enumerate(curves):
        rows = local.rows_of[i]
        for k in iso:
            if k == i:
                continue
            cols = local.rows_of[k]
            rhs[rows] -= mat[rows, cols] @ sig_all[cols]
            rhs[rows] -= iso[k]["coef"] * monopole(ci.nodes.z, curves[k].centre, lc, curves[k].shape.size)[0]
        if ci.kind == "particle":
            rhs[rows] -= host.value(ci.nodes.z)
    a = np.zeros((total + m, total + m))
    b = np.concatenate([rhs, local.rhs()])
    a[:total, :total] = mat
    for col, k in enumerate(ext):
        a[:total, total + col] = monopole(z_all, curves[k].centre, lc, curves[k].shape.size)[0]
        a[total + col, local.rows_of[k]] = 1.0 / curves[k].nodes.n
    for r, (k, phi, row, mono, own, _) in enumerate(local.entries):
        rows, rr = local.rows_of[k], total + len(ext) + r
        a[rows, total + len(ext) + r] = -phi
        a[rr, rows] = row
        a[rr, total + ext.index(k)] = mono
        for r2, value in own.items():
            a[rr, total + len(ext) + r2] = value
    return _linear_solve(a, b, curves, start, blocks, total)


class _Fast:
    """The double layers and monopoles of every curve at every node, by FMMLIB2D's Helmholtz FMM.

    With the wavenumber k = i / lc, ``hfmm2dparttarg`` sums K0(r/lc) / (2 pi) per unit charge
    ((i/4) H0(i r/lc)) and (v . grad_source) of it per unit dipole (measured: 1e-13 of the
    largest sum at lc = 1e8, 1e-15 at lc = 1, at iprec = 4); the plain trapezoidal sums over a
    curve's own nodes are then replaced by its self block, exactly as the Laplace operator does.
    """

    def __init__(self, curves, blocks, start, lc):
        self.curves, self.blocks, self.lc = curves, blocks, lc
        self.rows = [slice(int(start[k]), int(start[k + 1])) for k in range(len(curves))]
        z = np.concatenate([c.nodes.z for c in curves])
        self.n = z.size
        self.exterior = [k for k, c in enumerate(curves) if c.kind != "container"]
        centres = np.array([curves[k].centre for k in self.exterior], dtype=complex)
        pts = np.concatenate([z, centres])
        self.sources = np.ascontiguousarray(np.vstack([pts.real, pts.imag]))
        normal = np.concatenate([c.nodes.normal for c in curves])
        self.dipvec = np.ascontiguousarray(
            np.vstack(
                [
                    np.concatenate([normal.real, np.zeros(centres.size)]),
                    np.concatenate([normal.imag, np.zeros(centres.size)]),
                ]
            )
        )
        self.ds = np.concatenate([c.nodes.ds for c in curves])
        # each monopole's charge per unit coefficient: 2 pi / K0(size / lc)
        sizes = np.array([curves[k].shape.size for k in self.exterior]) / lc
        if np.any(sizes > 700):
            raise ValueError(
                f"a footprint is over 700 capillary lengths across (lc={lc:g}): not solvable here"
            )
        self.charge_scale = 2 * np.pi * np.exp(sizes) / special.k0e(sizes)
        # the plain rule over each curve's own nodes (zero diagonal), to be replaced by its self block
        self.own = [_plain_self(c.nodes, lc) for c in curves]

    def _sums(self, density, coefs):
        import pyfmmlib

        n, m = self.n, len(self.exterior)
        dip = np.concatenate([-density * self.ds, np.zeros(m)]).astype(complex)
        charge = np.concatenate([np.zeros(n), coefs * self.charge_scale]).astype(complex)
        out = pyfmmlib.hfmm2dparttarg(
            4,
            1j / self.lc,
            self.sources,
            1,
            charge,
            1,
            dip,
            self.dipvec,
            1,
            0,
            0,
            1,
            np.zeros((2, 1)),
            0,
            np.zeros(1, complex),
            0,
            np.zeros((2, 1), complex),
            0,
            np.zeros((3, 1), complex),
        )
        if out[0] != 0:
            raise RuntimeError(f"the fast multipole sum failed (pyfmmlib ier={out[0]})")
        return np.real(out[1][:n])

    def apply(self, tau, coefs):
        """The double layers' limits plus the monopoles, at every node."""
        out = self._sums(tau, coefs)
        for k, rows in enumerate(self.rows):
            out[rows] += self.blocks[k].limit @ tau[rows] - self.own[k] @ tau[rows]
        return out

    def neighbours(self, sigma, coefs):
        """At each node, the fields of the other curves only (double layers and monopoles)."""
        out = self._sums(sigma, coefs)
        for k, rows in enumerate(self.rows):
            out[rows] -= self.own[k] @ sigma[rows]
            if k in self.exterior:
                out[rows] -= coefs[self.exterior.index(k)] * self.blocks[k].g
        return out


def _plain_self(nodes, lc):
    """The plain trapezoidal double layer of a curve at its own nodes, diagonal zero."""
    n = nodes.n
    diff = nodes.z[None, :] - nodes.z[:, None]
    r = np.abs(diff)
    np.fill_diagonal(r, 1.0)
    ndot = np.real(np.conj(nodes.normal)[None, :] * diff) / r
    k = _k1(r / lc) / lc * ndot * (nodes.ds / (2 * np.pi))[None, :]
    k[np.diag_indices(n)] = 0.0
    return k


def _fast_solve(curves, blocks, start, iso, host, lc, local):
    from scipy.linalg import lu_factor, lu_solve
    from scipy.sparse.linalg import LinearOperator, gmres

    fast = _Fast(curves, blocks, start, lc)
    total, ext = local.total, local.exterior
    n_ext = len(ext)
    sig_all = np.concatenate(
        [iso[k]["sigma"] if k in iso else np.zeros(c.nodes.n) for k, c in enumerate(curves)]
    )
    iso_coefs = np.array([iso[k]["coef"] if k in iso else 0.0 for k in ext])
    rhs = -fast.neighbours(sig_all, iso_coefs)
    for i, ci in enumerate(curves):
        if ci.kind == "particle":
            rhs[local.rows_of[i]] -= host.value(ci.nodes.z)
    b = np.concatenate([rhs, local.rhs()])

    def matvec(x):
        tau, coefs, rigid = x[:total], x[total : total + n_ext], x[total + n_ext :]
        y = np.empty_like(x)
        y[:total] = fast.apply(tau, coefs)
        for col, k in enumerate(ext):
            y[total + col] = np.mean(tau[local.rows_of[k]])
        for r, (k, phi, row, mono, own, _) in enumerate(local.entries):
            y[local.rows_of[k]] -= phi * rigid[r]
            y[total + n_ext + r] = (
                row @ tau[local.rows_of[k]]
                + mono * coefs[ext.index(k)]
                + sum(value * rigid[r2] for r2, value in own.items())
            )
        return y

    # block-diagonal preconditioner: each curve's own augmented system (its isolated problem)
    pre = []
    for k, c in enumerate(curves):
        rows = local.rows_of[k]
        nk = c.nodes.n
        cols = [total + ext.index(k)] if k in ext else []
        frees = [r for r, e in enumerate(local.entries) if e[0] == k]
        cols += [total + n_ext + r for r in frees]
        a = np.zeros((nk + len(cols), nk + len(cols)))
        a[:nk, :nk] = blocks[k].limit
        if k in ext:
            a[:nk, nk] = blocks[k].g
            a[nk, :nk] = 1.0 / nk
        for j, r in enumerate(frees):
            _, phi, row, mono, own, _ = local.entries[r]
            a[:nk, nk + 1 + j] = -phi
            a[nk + 1 + j, :nk] = row
            a[nk + 1 + j, nk] = mono
            for j2, r2 in enumerate(frees):
                a[nk + 1 + j, nk + 1 + j2] = own.get(r2, 0.0)
        pre.append((rows, np.array(cols, dtype=int), lu_factor(a)))

    def precondition(y):
        x = y.copy()
        for rows, cols, lu in pre:
            sol = lu_solve(lu, np.concatenate([y[rows], y[cols]]))
            x[rows] = sol[: rows.stop - rows.start]
            x[cols] = sol[rows.stop - rows.start :]
        return x

    size = b.size
    op = LinearOperator((size, size), matvec=matvec, dtype=float)
    m = LinearOperator((size, size), matvec=precondition, dtype=float)
    x, info = gmres(op, b, M=m, rtol=1e-14, atol=0.0, restart=100, maxiter=3)
    residual = np.linalg.norm(matvec(x) - b) / np.linalg.norm(b)
    if info != 0 and residual > 1e-10:
        raise RuntimeError(f"GMRES did not converge (relative residual {residual:.1e})")
    return x


def _linear_solve(a, b, curves, start, blocks, total):
    if a.shape[0] <= DIRECT + 3 * len(curves):
        return np.linalg.solve(a, b)
    from scipy.linalg import lu_factor, lu_solve
    from scipy.sparse.linalg import LinearOperator, gmres

    # block-diagonal preconditioner: each curve's own block (the extra unknowns left as they are)
    lus = [lu_factor(bk.limit) for bk in blocks]

    def precondition(y):
        out = y.copy()
        for k in range(len(curves)):
            rows = slice(int(start[k]), int(start[k + 1]))
            out[rows] = lu_solve(lus[k], y[rows])
        return out

    size = a.shape[0]
    op = LinearOperator((size, size), matvec=lambda v: a @ v, dtype=float)
    pre = LinearOperator((size, size), matvec=precondition, dtype=float)
    x, info = gmres(op, b, M=pre, rtol=1e-14, atol=0.0, restart=200, maxiter=5)
    residual = np.linalg.norm(a @ x - b) / np.linalg.norm(b)
    if info != 0 and residual > 1e-10:
        raise RuntimeError(f"GMRES did not converge (relative residual {residual:.1e})")
    return x


def _finish(curves, host, iso, blocks, start, tau, coefs, drigid, gamma, lc):
    lines, self_energies, e_int, forces, torques = [], [], 0.0, [], []
    heaves, tilts, rounding = [], [], 0.0
    for k, c in enumerate(curves):
        if c.kind != "particle":
            continue
        nd, bk = c.nodes, blocks[k]
        t_k = tau[start[k] : start[k + 1]]
        modes = _modes(c)
        dr = np.array(drigid.get(k, []))
        r0 = iso[k]["rigid"]
        delta = sum((v * phi for v, (phi, _) in zip(dr, modes, strict=True)), np.zeros(nd.n))
        hv, gv = host.value(nd.z), host.gradient(nd.z)
        dn_host = np.real(np.conj(nd.normal) * gv)
        f, g = iso[k]["f"], delta - hv
        ci, cc = iso[k]["coef"], coefs[k]
        du = bk.dtn @ (f + iso[k]["sigma"] - ci * bk.g) + ci * bk.dn_g
        dv = bk.dtn @ (g + t_k - cc * bk.g) + cc * bk.dn_g
        ds = nd.ds
        gram = _gram(c, lc)
        terms = (-0.5 * (f * dv + g * du + g * dv) - (f + g) * dn_host - 0.5 * hv * dn_host) * ds
        quad = r0 @ gram @ dr + 0.5 * dr @ gram @ dr if dr.size else 0.0
        e_int += terms.sum() + quad
        rounding += np.abs(terms).sum() + (
            abs(r0) @ abs(gram) @ abs(dr) + 0.5 * abs(dr) @ abs(gram) @ abs(dr) if dr.size else 0.0
        )
        self_energies.append(-0.5 * np.sum(f * du * ds) + (0.5 * r0 @ gram @ r0 if r0.size else 0.0))
        # the stress on the contact line, less that of the particle alone (which sums to zero)
        a_s, a_n = nd.derivative(f) / nd.speed, du
        b_s, b_n = nd.derivative(delta) / nd.speed, dn_host + dv
        traction = (a_n * b_s + b_n * a_s + b_n * b_s) * nd.tangent + (
            a_n * b_n - a_s * b_s + 0.5 * (b_n**2 - b_s**2) - (f * delta + 0.5 * delta**2) / lc**2
        ) * nd.normal
        force = -gamma * np.sum(traction * ds)
        forces.append([force.real, force.imag])
        rel = nd.z - c.centre
        torques.append(-gamma * np.sum(np.imag(np.conj(rel) * traction) * ds))
        total_rigid = np.zeros(3)
        names = ([0] if c.heave_free else []) + ([1, 2] if c.tilt_free else [])
        for v, idx in zip(r0 + (dr if dr.size else 0.0), names, strict=True):
            total_rigid[idx] = v
        heaves.append(total_rigid[0])
        tilts.append(total_rigid[1:])
        lines.append({"z": nd.z, "dn": dn_host + du + dv, "ds": ds})
    densities = [
        tau[start[k] : start[k + 1]] + (iso[k]["sigma"] if k in iso else 0.0) for k in range(len(curves))
    ]
    monopoles = [
        (curves[k].centre, coefs[k] + (iso[k]["coef"] if k in iso else 0.0), curves[k].shape.size)
        for k in coefs
    ]
    return {
        "energy": gamma * e_int,
        "data_scale": gamma * math.pi * sum(float(np.max(np.abs(v["data"]))) ** 2 for v in iso.values()),
        "rounding": gamma * rounding * 16 * _EPS,
        "self_energies": gamma * np.array(self_energies),
        "forces": np.array(forces),
        "torques": np.array(torques),
        "heave": np.array(heaves),
        "tilt": np.array(tilts),
        "lines": lines,
        "densities": densities,
        "monopoles": monopoles,
        "lc": lc,
        "nodes": np.array([c.nodes.n for c in curves]),
    }


def difference(nd, sigma, targets, lc):
    """The double layer's modified-Helmholtz part beyond Laplace at targets: value and gradient.

    Kernel (1/2 pi) n.(zeta - z) q(r), q = (x K1(x) - 1) / r^2 with x = r / lc: bounded
    (~ ln(r) / lc^2), so the plain rule on the refined nodes sums it.  The gradient is
    d/dx + i d/dy with respect to the target, using d(x K1(x))/dx = -x K0(x).
    """
    d = nd.z[None, :] - targets[:, None]  # zeta - z
    r = np.abs(d)
    x = r / lc
    ndot = np.real(np.conj(nd.normal)[None, :] * d)
    small = x < 1e-2
    xs = np.where(small, 1.0, x)
    log = np.log(np.where(small, x, 1.0) / 2) + _EULER
    # x K1(x) - 1 = (x^2/2)(L - 1/2) + (x^4/16)(L - 5/4) + O(x^6 ln x), L = ln(x/2) + gamma
    series = (x**2 / 2) * (log - 0.5) + (x**4 / 16) * (log - 1.25)
    q = np.where(small, series, xs * _k1(xs) - 1) / r**2
    dq = -x * _k0(np.where(small, x, xs)) / (lc * r**2) - 2 * q / r
    w = sigma[None, :] * nd.ds[None, :] / (2 * np.pi)
    value = np.sum(w * ndot * q, axis=1)
    grad = np.sum(w * (-nd.normal[None, :] * q - ndot * dq * d / r), axis=1)
    return value, grad
