"""The small-slope meniscus around any footprints: a second-kind boundary-integral solver.

The interface height is h = h_host + eta, eta harmonic outside the particles' footprints
(and any posts, inside any container).  Each particle's field alone on an unbounded planar
interface, u_k, is solved first (``isolated``); the rest, w = eta - sum_k u_k, solves a
second system whose data on each curve are small where the particles are far apart (the
neighbours' fields and the host there), so the interaction energy and the forces are
computed from small quantities only and keep their relative accuracy in the far field.

Representation: a double layer of density tau on every curve (``capsym.meniscus.kernels``),
plus, on each curve pinned in heave, a logarithm log|z - z_k| (its net vertical force is
2 pi gamma times its coefficient) and, on an unbounded interface with a pinned curve, the
height at infinity.  A free particle's unknown heave fills the double layer's null space on
its curve instead of the logarithm (no net vertical force), and its unknown tilt is fixed
by the zero torque about both horizontal axes, which (with the projected-area cost of the
tilted contact line, as in ``capsym.pair``) is exactly a condition on the density's dipole
moment: int sigma n ds = -int f n ds for the particle alone with data f, and int tau n ds = 0
for the rest of the field (result ``meniscus.free_tilt``).  Normal derivatives on a curve
come from the interior Dirichlet-to-Neumann map of the double layer's interior limit, so no
hypersingular or near-singular integral is ever formed.

With gravity (finite ``lc``) the same decomposition and bookkeeping run on the
modified-Helmholtz kernel: see ``capsym.meniscus.gravity``.

Energy (gamma = 1 below; result ``meniscus.interaction_energy``):

    E = (1/2) int |grad eta|^2 + int grad h_host . grad eta - (1/2) sum_k int_{hole k} |grad h_host|^2
        + sum_k (1/2) A_k |tilt_k|^2,

the second term with the far interface pinned to the host (the boundary term there
vanishes), minus each particle's energy alone.  Forces and torques in the plane: the
Maxwell stress of the area functional on each contact line,
F_k = -gamma int [(dh/dn) grad h - (1/2) |grad h|^2 n] ds (n into the liquid), which is
-dE/dx_k for rigidly moving footprints that carry their data (result
``meniscus.stress_force``); ``Solution.forces_from_energy`` gives the same by differences of
the energy, as an independent check.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field

import numpy as np

from capsym.meniscus import gravity, kernels
from capsym.meniscus.dish import Dish
from capsym.meniscus.geometry import approaches, inside
from capsym.meniscus.heights import as_height
from capsym.meniscus.hosts import Host, Planar
from capsym.meniscus.nodes import Bump, CurveNodes, place
from capsym.meniscus.operator import FMM_PRECISION, Operator
from capsym.meniscus.shapes import Circle, Shape

__all__ = ["Particle", "Solution", "solve"]

_EPS = np.finfo(float).eps
#: total nodes the solver accepts (memory and time grow with it; beyond
#: ``operator.DENSE`` the matrix is never assembled)
MAX_NODES = 200_000
#: nodes up to which the system is solved directly (LU), beyond by GMRES
DIRECT = 2500
#: nodes above which a solve warns that it will take a while
SLOW = 50_000
#: planned nodes up to which the first pass is at 3/2 of the plan: a pass this small costs
#: its fixed overhead, not its nodes, and the plan is often just short of the tolerance,
#: so starting finer saves a pass (the check still compares passes 2/3 apart)
SMALL = 200


@dataclass(frozen=True)
class Particle:
    """A footprint with a pinned contact line.

    ``height`` is the contact-line height relative to the particle's own plane (a Height,
    a number, or a vectorised callable of the shape's parameter theta).  ``free``: True (heave
    and tilt free: no net vertical force, no torque about the horizontal axes), "heave"
    (heave free, tilt held at zero), or False (pinned: contact line held as given).
    """

    shape: Shape
    height: object = 0.0
    free: object = True

    def __post_init__(self):
        if not isinstance(self.shape, Shape):
            raise TypeError(f"shape must be a Circle, Ellipse, Polygon or Curve; got {self.shape!r}")
        object.__setattr__(self, "height", as_height(self.height))
        if self.free not in (True, False, "heave"):
            raise ValueError(f'free must be True, False or "heave"; got {self.free!r}')

    @property
    def heave_free(self) -> bool:
        return self.free is True or self.free == "heave"

    @property
    def tilt_free(self) -> bool:
        return self.free is True

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)) -> Particle:
        """The particle translated and turned; its contact-line data turn with it."""
        return Particle(self.shape.moved(shift, rotation, about), self.height.rotated(rotation), self.free)


@dataclass
class _Curve:
    shape: Shape
    kind: str  # "particle", "wall" (a post: eta = 0) or "container" (eta = 0, domain inside)
    particle: Particle | None = None
    index: int = -1
    nodes: CurveNodes | None = None

    @property
    def heave_free(self):
        return self.kind == "particle" and self.particle.heave_free

    @property
    def tilt_free(self):
        return self.kind == "particle" and self.particle.tilt_free

    @property
    def centre(self) -> complex:
        return complex(*self.shape.centre)


@dataclass(frozen=True)
class Solution:
    """The solved meniscus.  Energies in gamma L^2, forces in gamma L, torques in gamma L^2.

    Attributes
    ----------
    energy : float
        Interaction energy: the total minus each particle alone on an unbounded planar
        interface and minus the undisturbed host (far interface pinned to the host).
    total_energy : float
        energy + sum(self_energies).
    self_energies : ndarray (N,)
        Each particle's energy alone on an unbounded planar interface.
    forces : ndarray (N, 2)
        In-plane capillary force on each particle, from the contact-line stress.
    torques : ndarray (N,)
        Torque about the vertical through each particle's centre (counter-clockwise > 0).
    heave, tilt : ndarray (N,), (N, 2)
        Each contact line's rigid motion: it sits at data + heave + tilt . (x - centre).
    error : float
        A-posteriori estimate of the energy's error: its change from a solve with 2/3 of
        the nodes, plus rounding; the solve converges spectrally, so this bounds the error
        of the returned (finer) solution.
    self_error : float
        The same for the particles' own energies (largest change of any), so that
        ``total_energy`` is good to ``error + N self_error``.
    force_error : float
        The same for the forces and torques (largest change of any component).
    nodes : ndarray (N_curves,)
        Nodes per curve (particles, then posts, then the container).
    """

    energy: float
    total_energy: float
    self_energies: np.ndarray
    forces: np.ndarray
    torques: np.ndarray
    heave: np.ndarray
    tilt: np.ndarray
    error: float
    self_error: float
    force_error: float
    nodes: np.ndarray
    gamma: float
    _state: dict = field(repr=False)

    def height(self, x, y):
        """The interface height at points (x, y) of the interface (vectorised).

        Accurate to the solve's tolerance up to the contact lines: the double layers are
        evaluated by the barycentric Cauchy formula, which does not lose accuracy near a
        curve (measured against the FE at 1.002 times an ellipse's size: 1.5e-7 on heights
        ~0.04, the FE's own change between meshes 8e-7).  Points inside a footprint or
        post, or outside the container, raise ValueError.
        """
        z = _points(x, y, self._state)
        return self._state["host"].value(z) + _field(self._state, z)[0]

    def slope(self, x, y):
        """grad h at points of the interface: an array (..., 2) of (dh/dx, dh/dy)."""
        z = _points(x, y, self._state)
        g = _field(self._state, z)[1] + self._state["host"].gradient(z)
        return np.stack([g.real, g.imag], axis=-1)

    def excess_area_density(self, x, y):
        """(1/2) (grad h)^2: the interface's excess area per unit projected area (small slopes)."""
        s = self.slope(x, y)
        return 0.5 * (s[..., 0] ** 2 + s[..., 1] ** 2)

    def contact_line(self, k: int):
        """(points z, normal derivative dh/dn, arclength weights) on particle k's contact line."""
        c = self._state["lines"][k]
        return c["z"], c["dn"], c["ds"]

    def forces_from_energy(self, step: float | None = None):
        """(forces, torques) as -dE/dx, -dE/dy, -dE/dphi by centred differences, Richardson-extrapolated.

        Every particle is moved in turn (its data moving with it), so this costs 12 N
        solves, each a single pass at the nodes the solve converged on.  ``step`` (default
        1e-3 of the smallest particle size, and 1e-3 rad) sets the differences; the
        truncation error is O(step^4).
        """
        return _energy_derivatives(self._state, step)


def _points(x, y, state):
    try:
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    except (TypeError, ValueError) as err:
        raise TypeError(f"x and y must be real arrays of one shape: {err}") from err
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValueError("x and y must be finite")
    z = x + 1j * y
    for c in state["curves"]:
        inner = inside(c.shape, z)
        bad = ~inner if c.kind == "container" else inner
        if np.any(bad):
            p = z.reshape(-1)[np.flatnonzero(bad.reshape(-1))[0]]
            where = "outside the container" if c.kind == "container" else f"inside {c.kind} {c.index}"
            raise ValueError(f"({p.real:g}, {p.imag:g}) is not on the interface ({where})")
    return z


def _upsample(values: np.ndarray, factor: int) -> np.ndarray:
    """The trigonometric interpolant of periodic samples at ``factor`` times as many points."""
    n = values.size
    c = np.fft.fft(values)
    fine = np.zeros(n * factor, complex)
    half = n // 2
    fine[:half] = c[:half]
    fine[-half:] = c[-half:]
    if n % 2 == 0:  # split the Nyquist mode between +n/2 and -n/2
        fine[half] = fine[-half] = c[half] / 2
    else:
        fine[half] = c[half]
    return np.real(np.fft.ifft(fine)) * factor


#: targets closer to a curve than this many node spacings use that curve refined (by powers
#: of two, at most _REFINE_MAX times) until they are this many fine spacings away
_NEAR, _REFINE_MAX = 6.0, 1024


def _field(state, z):
    """(eta, grad eta as d/dx + i d/dy) at points z: the double layers (subtracted near their curves) and logarithms.

    With gravity (``state["lc"]`` finite) the modified-Helmholtz double layer is this Laplace
    one plus a bounded difference kernel (``gravity.difference``) on the same refined nodes,
    and the logarithms are the monopoles K0(|z - z_k| / lc).

    The double layers (Re F, and F' for the slope) are evaluated by the barycentric form of
    the Cauchy integral (``_barycentric``), which stays spectrally accurate up to the curve.
    The gravity difference kernel, bounded, is summed on each curve refined near the
    targets (the density interpolated spectrally) until they are six fine spacings away.
    """
    flat = z.reshape(-1)
    lc = state.get("lc")
    eta = np.full(flat.shape, state.get("at_infinity", 0.0), dtype=float)
    deriv = np.zeros(flat.shape, complex)
    base, bumps, _ = state["plan"]
    for k, (c, sigma) in enumerate(zip(state["curves"], state["densities"], strict=True)):
        nd = c.nodes
        e, g = _barycentric(nd, sigma, flat, c.centre, inside=c.kind == "container")
        eta += e
        deriv += np.conj(g)  # grad Re F = conj(F')
        if lc is None:
            continue
        dist = np.abs(nd.z[None, :] - flat[:, None])
        nearest = np.argmin(dist, axis=1)
        # the distance to the curve, not to its nearest node: the offset along that node's
        # normal (the tangential offset is at most half a spacing)
        offset = flat - nd.z[nearest]
        across = np.abs(np.real(np.conj(nd.normal[nearest]) * offset))
        spacings = np.minimum(across, np.abs(offset)) / (nd.speed[nearest] * nd.dt)
        # refine each target's curve until it is _NEAR fine spacings away (powers of two)
        factor = np.where(
            spacings < _NEAR,
            2.0 ** np.ceil(np.log2(_NEAR / np.maximum(spacings, _NEAR / _REFINE_MAX))),
            1.0,
        )
        for f in np.unique(factor):
            mask = factor == f
            if f == 1:
                nodes, density = nd, sigma
            else:
                nodes = place(c.shape, base[k], bumps[k], n=int(f) * nd.n)
                density = _upsample(sigma, int(f))
            e, g = gravity.difference(nodes, density, flat[mask], lc)
            eta[mask] += e
            deriv[mask] += g
    if lc is not None:
        for centre, coef, radius in state["monopoles"]:
            g, dg = gravity.monopole(flat, centre, lc, radius)
            eta += coef * g
            deriv += coef * dg
    for centre, coef in state.get("logs", ()):
        eta += coef * np.log(np.abs(flat - centre))
        deriv += coef / np.conj(flat - centre)
    return eta.reshape(z.shape), deriv.reshape(z.shape)


def _barycentric(nd: CurveNodes, sigma, targets, centre: complex, inside: bool):
    """Re F and F' at targets off the curve by the barycentric Cauchy formula (spectral up to the curve).

    F, the Cauchy integral of the density, is holomorphic off the curve; its boundary values
    on the curve's side of the domain are the subtracted sums of ``kernels`` (the exterior
    limit, plus the density for the interior one), complex here, with the integrand's limit
    (d sigma/dt) dt / (2 pi i) on the diagonal; F' has boundary values (dF/dt) / zeta'.
    From boundary values f_j of a function holomorphic inside (a container), and decaying
    outside (a footprint, a post; a a point inside the curve), the trapezoidal rule's
    barycentric form

        F(x) = sum_j f_j c_j / (zeta_j - x) / sum_j c_j / (zeta_j - x),
        c_j = zeta'_j dt (inside),  zeta'_j dt / (zeta_j - a) (outside),

    is exact for the quadrature's own interpolant, and keeps its accuracy as x approaches
    the curve, where the plain rule's error grows like the inverse distance in spacings
    (the formula tends to f_j at a node).  References: Ioakimidis, Papadakis & Perdios, BIT
    31 (1991); Helsing & Ojala, J. Comput. Phys. 227 (2008); Barnett, Wu & Veerapaneni,
    SIAM J. Sci. Comput. 37 (2015).
    """
    c = kernels.cauchy_matrix(nd)
    f = c @ sigma - c.sum(axis=1) * sigma + nd.derivative(sigma) * nd.dt / (2j * np.pi)
    if inside:
        f = f + sigma
    fp = nd.derivative(f) / nd.zt
    w = nd.zt * nd.dt
    weights = w if inside else w / (nd.z - centre)
    d = nd.z[None, :] - targets[:, None]
    hit = d == 0
    with np.errstate(divide="ignore", invalid="ignore"):
        k = weights[None, :] / np.where(hit, 1.0, d)
    k[hit] = 0.0
    total = k.sum(axis=1)
    value = (k @ f) / total
    slope = (k @ fp) / total
    on = np.flatnonzero(hit.any(axis=1))  # a target on a node takes the node's boundary value
    j = np.argmax(hit[on], axis=1)
    value[on], slope[on] = f[j], fp[j]
    return np.real(value), slope


# -- set-up ---------------------------------------------------------------------------------


def _validate(particles, host, container, tol, gamma):
    if isinstance(particles, Particle):
        particles = [particles]
    try:
        particles = list(particles)
    except TypeError as err:
        raise TypeError(f"particles must be a list of Particle; got {particles!r}") from err
    if not particles:
        raise ValueError("particles must hold at least one Particle (N = 0 has no meniscus to solve)")
    for k, p in enumerate(particles):
        if not isinstance(p, Particle):
            raise TypeError(f"particles[{k}] must be a Particle; got {p!r}")
    host = Planar() if host is None else host
    if not isinstance(host, Host):
        raise TypeError(
            f"host must be a capsym.meniscus host (Planar, Tilt, Saddle, Harmonic, Micropost); got {host!r}"
        )
    if container is not None and not isinstance(container, Shape):
        raise TypeError(f"container must be a shape enclosing every particle; got {container!r}")
    if isinstance(tol, bool) or not isinstance(tol, int | float) or not 1e-14 <= tol < 1:
        raise ValueError(f"tol must be a number in [1e-14, 1); got {tol!r}")
    if (
        isinstance(gamma, bool)
        or not isinstance(gamma, int | float)
        or not (math.isfinite(gamma) and gamma > 0)
    ):
        raise ValueError(f"gamma must be a finite number > 0; got {gamma!r}")
    return particles, host, container


def _curves(particles, host, container):
    curves = [_Curve(p.shape, "particle", p, k) for k, p in enumerate(particles)]
    curves += [_Curve(w, "wall", None, k) for k, w in enumerate(host.walls)]
    if container is not None:
        curves.append(_Curve(container, "container", None, 0))
    names = [f"particle {c.index}" if c.kind == "particle" else f"{c.kind} {c.index}" for c in curves]
    sizes = [c.shape.size for c in curves]
    exterior = [k for k, c in enumerate(curves) if c.kind != "container"]
    shapes = [curves[k].shape for k in exterior]
    # crossing or touching curves come within rounding of each other; a footprint wholly
    # inside another has a point inside it
    for a in approaches(shapes, within=0.5 * min(sizes)):
        i, j = exterior[a.i], exterior[a.j]
        point = np.array([0.0])
        nested = (
            inside(curves[j].shape, curves[i].shape.z(point))[0]
            or inside(curves[i].shape, curves[j].shape.z(point))[0]
        )
        if nested or a.distance < 1e-9 * max(sizes[i], sizes[j]):
            raise ValueError(f"{names[i]} and {names[j]} touch or overlap (gap {a.distance:.2g})")
    if container is not None:
        ring = 2 * np.pi * np.arange(512) / 512
        for k in exterior:
            if not np.all(inside(container, curves[k].shape.z(ring))):
                raise ValueError(f"{names[k]} is not inside the container")
        for a in approaches([container, *shapes], within=1e-9 * max(sizes), enclosing=0):
            raise ValueError(f"{names[exterior[a.j - 1]]} touches the container")
    return curves


def _plan(curves, tol):
    """Base nodes and clustering bumps per curve."""
    beta = (math.log(1 / tol) + 4) / (2 * math.pi)  # node spacing = gap / beta near an approach
    base, bumps = [], [[] for _ in curves]
    for k, c in enumerate(curves):
        n = c.shape.base_nodes
        if c.kind == "particle" and c.particle.height.bandwidth is not None:
            n = max(n, 4 * c.particle.height.bandwidth + 16)
        elif c.kind == "particle":
            n = max(n, 64)
        base.append(n)
        for at, width in c.shape.corners():
            bumps[k].append(Bump(at, width, 8 * math.pi * beta))  # a quarter turn at spacing r_c / beta
    spacing = [2 * math.pi * c.shape.size / n for c, n in zip(curves, base, strict=True)]
    enclosing = next((k for k, c in enumerate(curves) if c.kind == "container"), None)
    near = approaches([c.shape for c in curves], within=beta * max(spacing), enclosing=enclosing)
    for a in near:
        for k, theta, curv in ((a.i, a.theta_i, a.curvature_i), (a.j, a.theta_j, a.curvature_j)):
            if a.distance >= beta * spacing[k]:
                continue  # the uniform nodes already resolve this neighbour
            other = a.curvature_j if k == a.i else a.curvature_i
            sign_k = -1.0 if curves[k].kind == "container" else 1.0
            sign_o = -1.0 if curves[a.j if k == a.i else a.i].kind == "container" else 1.0
            total = max(sign_k * curv + sign_o * other, 1.0 / (10 * max(c.shape.size for c in curves)))
            ell = math.sqrt(2 * a.distance / total)  # where the gap has doubled
            speed = abs(complex(curves[k].shape.dz(np.array([theta]))[0]))
            width = ell / speed
            nodes = math.pi * ell * beta / a.distance
            if width < 0.5:
                bumps[k].append(Bump(theta, width, nodes))
            else:
                base[k] = max(base[k], int(2 * math.pi * speed * beta / a.distance))
    return base, bumps


# -- the discrete problems ------------------------------------------------------------------


def _isolated(c: _Curve, block: np.ndarray, data: np.ndarray):
    """Particle c alone: density, heave (or height at infinity) and tilt."""
    nd = c.nodes
    n = nd.n
    rel = nd.z - c.centre
    cols = [np.full(n, -1.0 if c.heave_free else 1.0)]
    rows = [np.full(n, 1.0 / n)]
    if c.tilt_free:
        cols += [-rel.real, -rel.imag]
        rows += [nd.normal.real * nd.ds, nd.normal.imag * nd.ds]
    extra = len(cols)
    a = np.zeros((n + extra, n + extra))
    a[:n, :n] = block
    a[:n, n:] = np.column_stack(cols)
    a[n:, :n] = np.array(rows)
    # zero torque about the horizontal axes: int sigma n ds = -int data n ds (result
    # meniscus.free_tilt; the data's own dipole moment is half relieved by the tilt)
    moments = [0.0]
    if c.tilt_free:
        moments += [-np.sum(data * nd.normal.real * nd.ds), -np.sum(data * nd.normal.imag * nd.ds)]
    x = np.linalg.solve(a, np.concatenate([data, moments]))
    sigma, constant = x[:n], x[n]
    tilt = x[n + 1 : n + 3] if c.tilt_free else np.zeros(2)
    return sigma, constant, tilt


def _solve_once(host, container, curves, base, bumps, scale, gamma):
    for c, n, b in zip(curves, base, bumps, strict=True):
        c.nodes = place(c.shape, n, b, scale)
    sizes = [c.nodes.n for c in curves]
    total = sum(sizes)
    if total > MAX_NODES:
        raise ValueError(
            f"the solve needs {total} nodes, above the budget of {MAX_NODES} "
            "(loosen tol, or space the particles further apart)"
        )
    if total > SLOW and scale == 1.0:
        warnings.warn(
            f"the meniscus solve needs {total} nodes on its first pass (and about 1.5 times as many "
            "on its check): expect minutes, not seconds",
            stacklevel=3,
        )
    start = np.concatenate([[0], np.cumsum(sizes)])
    op = Operator(curves, start)
    blocks = op.blocks

    # each particle alone
    iso = {}
    for k, c in enumerate(curves):
        if c.kind != "particle":
            continue
        data = c.particle.height.on(c.shape, c.nodes.theta)
        sigma, constant, tilt = _isolated(c, blocks[k], data)
        rel = c.nodes.z - c.centre
        f = data + (constant + tilt[0] * rel.real + tilt[1] * rel.imag if c.heave_free else 0.0)
        if not c.tilt_free:
            f = data + (constant if c.heave_free else 0.0)
        iso[k] = {
            "sigma": sigma,
            "f": f,
            "tilt": tilt,
            "heave": constant if c.heave_free else 0.0,
            "infinity": 0.0 if c.heave_free else constant,
            "data": data,
        }

    # the correction w: right-hand side from the neighbours' isolated fields and the host
    rhs = -op.neighbours([iso[k]["sigma"] if k in iso else None for k in range(len(curves))])
    for k, c in enumerate(curves):
        rows = op.rows(k)
        if c.kind == "particle":
            rhs[rows] -= host.value(c.nodes.z)
        rhs[rows] -= sum(v["infinity"] for j, v in iso.items() if j != k)

    system = _System(op, curves, container is None)
    x = system.solve(rhs)
    tau, extra, labels = x[:total], x[total:], system.labels
    logs = [(curves[k].centre, extra[i]) for i, (kind, k) in enumerate(labels) if kind == "log"]
    heave = {k: extra[i] for i, (kind, k) in enumerate(labels) if kind == "heave"}
    tilt = {}
    for i, (kind, k) in enumerate(labels):
        if kind == "tilt":
            tilt.setdefault(k, []).append(extra[i])
    w_inf = next((extra[i] for i, (kind, _) in enumerate(labels) if kind == "infinity"), 0.0)
    state = _finish(curves, host, iso, blocks, start, tau, logs, heave, tilt, w_inf, gamma)
    state["plan"] = (base, bumps, scale)
    if not op.dense:  # the multipole sums' precision, relative to the particles' own fields
        state["rounding"] += FMM_PRECISION * float(np.sum(np.abs(state["self_energies"])))
    state["iterations"] = system.iterations
    return state


class _System:
    """The augmented system: double layers plus heave, tilt, logarithm and height-at-infinity unknowns.

    Columns: per exterior curve, its heave (free) or its logarithm (pinned in heave); its
    tilts (free tilt); the height at infinity on an unbounded interface with a pinned curve.
    Rows: per exterior curve, the density's mean (the double layer's null space) and its
    dipole moment (free tilt); the total flux (no net force on an unbounded interface).
    Solved directly when the operator is assembled and small, otherwise by GMRES with the
    curves' own blocks (the isolated problems) as a block-diagonal preconditioner.
    """

    def __init__(self, op, curves, unbounded):
        self.op, self.iterations = op, 0
        n = op.total
        cols, rows, labels, pinned = [], [], [], []
        for k, c in enumerate(curves):
            if c.kind == "container":
                continue
            if c.heave_free:
                cols.append(("local", k, -np.ones(c.nodes.n)))
                labels.append(("heave", k))
            else:
                cols.append(("log", k, None))
                labels.append(("log", k))
                pinned.append(len(cols) - 1)
            rows.append((k, np.ones(c.nodes.n) / c.nodes.n))
            if c.tilt_free:
                rel = c.nodes.z - c.centre
                for part in (np.real, np.imag):
                    cols.append(("local", k, -part(rel)))
                    labels.append(("tilt", k))
                    rows.append((k, part(c.nodes.normal) * c.nodes.ds))
        self.flux = unbounded and bool(pinned)
        if self.flux:
            cols.append(("ones", -1, None))
            labels.append(("infinity", -1))
        self.cols, self.rows, self.labels, self.pinned = cols, rows, labels, pinned
        self.m = len(cols)
        centres = np.array([curves[k].centre for kind, k, _ in cols if kind == "log"])
        self.logs = np.log(np.abs(op.z[:, None] - centres[None, :])) if len(centres) else np.zeros((n, 0))
        self.n = n

    def _matvec(self, x):
        n, op = self.n, self.op
        tau, e = x[:n], x[n:]
        y = np.zeros(n + self.m)
        y[:n] = op.apply(tau)
        li = 0
        for i, (kind, k, v) in enumerate(self.cols):
            if kind == "local":
                y[op.rows(k)] += v * e[i]
            elif kind == "log":
                y[:n] += self.logs[:, li] * e[i]
                li += 1
            else:
                y[:n] += e[i]
        for r, (k, v) in enumerate(self.rows):
            y[n + r] = v @ tau[op.rows(k)]
        if self.flux:
            y[n + len(self.rows)] = e[self.pinned].sum()
        return y

    def _dense(self):
        n = self.n
        a = np.zeros((n + self.m, n + self.m))
        a[:n, :n] = self.op.matrix
        li = 0
        for i, (kind, k, v) in enumerate(self.cols):
            if kind == "local":
                a[self.op.rows(k), n + i] = v
            elif kind == "log":
                a[:n, n + i] = self.logs[:, li]
                li += 1
            else:
                a[:n, n + i] = 1.0
        for r, (k, v) in enumerate(self.rows):
            a[n + r, self.op.rows(k)] = v
        if self.flux:
            a[n + len(self.rows), n + np.array(self.pinned)] = 1.0
        return a

    def solve(self, rhs):
        b = np.concatenate([rhs, np.zeros(self.m)])
        if self.op.dense and self.n <= DIRECT:
            return np.linalg.solve(self._dense(), b)
        return self._gmres(b)

    def _gmres(self, b):
        from scipy.linalg import lu_factor, lu_solve
        from scipy.sparse.linalg import LinearOperator, gmres

        n, op = self.n, self.op
        # block-diagonal preconditioner: each curve's own block with its own columns and rows
        local = []
        for k, c in enumerate(op.curves):
            own = [i for i, (kind, kk, _) in enumerate(self.cols) if kk == k]
            own_rows = [r for r, (kk, _) in enumerate(self.rows) if kk == k]
            nk = c.nodes.n
            a = np.zeros((nk + len(own), nk + len(own)))
            a[:nk, :nk] = op.blocks[k] + (np.eye(nk) if c.kind == "container" else 0.0)
            for col, i in enumerate(own):
                kind, _, v = self.cols[i]
                a[:nk, nk + col] = v if kind == "local" else self.logs[op.rows(k), self.pinned.index(i)]
            for row, r in enumerate(own_rows):
                a[nk + row, :nk] = self.rows[r][1]
            if len(own) != len(own_rows):  # a container: no extra unknowns
                a = a[:nk, :nk]
                own, own_rows = [], []
            local.append((op.rows(k), own, own_rows, lu_factor(a)))

        def precondition(y):
            x = y.copy()
            for rows, own, own_rows, lu in local:
                part = np.concatenate([y[rows], y[n + np.array(own_rows, dtype=int)]])
                sol = lu_solve(lu, part)
                x[rows] = sol[: rows.stop - rows.start]
                x[n + np.array(own, dtype=int)] = sol[rows.stop - rows.start :]
            return x

        size = n + self.m
        a = LinearOperator((size, size), matvec=self._matvec, dtype=float)
        m = LinearOperator((size, size), matvec=precondition, dtype=float)
        count = [0]

        def callback(_):
            count[0] += 1

        x, info = gmres(
            a,
            b,
            M=m,
            rtol=1e-14,
            atol=0.0,
            restart=100,
            maxiter=3,
            callback=callback,
            callback_type="pr_norm",
        )
        self.iterations = count[0]
        if info != 0:
            residual = np.linalg.norm(self._matvec(x) - b) / np.linalg.norm(b)
            if residual > 1e-10:
                raise RuntimeError(f"GMRES did not converge (relative residual {residual:.1e})")
        return x


def _finish(curves, host, iso, blocks, start, tau, logs, dheave, dtilt, w_inf, gamma):
    lines, self_energies, e_int, forces, torques = [], [], 0.0, [], []
    heaves, tilts, rounding = [], [], 0.0
    for k, c in enumerate(curves):
        if c.kind != "particle":
            continue
        nd = c.nodes
        t_k = tau[start[k] : start[k + 1]]
        rel = nd.z - c.centre
        dc = dheave.get(k, 0.0)
        dt = np.array(dtilt.get(k, (0.0, 0.0)))
        delta = dc + dt[0] * rel.real + dt[1] * rel.imag
        hv, gv = host.value(nd.z), host.gradient(nd.z)
        dn_host = np.real(np.conj(nd.normal) * gv)
        log_v = sum((coef * np.log(np.abs(nd.z - cz)) for cz, coef in logs), np.zeros(nd.n))
        log_dn = sum(
            (coef * np.real(np.conj(nd.normal) * (nd.z - cz)) / np.abs(nd.z - cz) ** 2 for cz, coef in logs),
            np.zeros(nd.n),
        )
        f, g = iso[k]["f"], delta - hv
        radius = c.shape.radius if isinstance(c.shape, Circle) and nd.uniform else None
        # the double layers' interior limits (exterior value + density) and their normal derivative
        inner = np.column_stack([f + iso[k]["sigma"], g - log_v + t_k])
        du, dv = kernels.interior_dtn(nd, blocks[k], inner, radius).T
        dv = dv + log_dn
        ds = nd.ds
        t_iso = iso[k]["tilt"]
        area = c.shape.area
        terms = (-0.5 * (f * dv + g * du + g * dv) - (f + g) * dn_host - 0.5 * hv * dn_host) * ds
        e_k = terms.sum() + 0.5 * area * (2 * t_iso @ dt + dt @ dt)
        e_int += e_k
        rounding += np.abs(terms).sum() + 0.5 * area * (2 * abs(t_iso) @ abs(dt) + dt @ dt)
        self_energies.append(-0.5 * np.sum(f * du * ds) + 0.5 * area * t_iso @ t_iso)
        # the stress on the contact line, less that of the particle alone (which sums to zero)
        a_s, a_n = nd.derivative(f) / nd.speed, du
        b_s, b_n = np.real(np.conj(nd.tangent) * (dt[0] + 1j * dt[1])), dn_host + dv
        traction = (a_n * b_s + b_n * a_s + b_n * b_s) * nd.tangent + (
            a_n * b_n - a_s * b_s + 0.5 * (b_n**2 - b_s**2)
        ) * nd.normal
        force = -gamma * np.sum(traction * ds)
        forces.append([force.real, force.imag])
        torques.append(-gamma * np.sum(np.imag(np.conj(rel) * traction) * ds))
        heaves.append(iso[k]["heave"] + dc)
        tilts.append(t_iso + dt)
        lines.append({"z": nd.z, "dn": dn_host + du + dv, "ds": ds})
    densities = [
        tau[start[k] : start[k + 1]] + (iso[k]["sigma"] if k in iso else 0.0) for k in range(len(curves))
    ]
    at_infinity = w_inf + sum(v["infinity"] for v in iso.values())
    return {
        "energy": gamma * e_int,
        # gamma pi max|data|^2 per particle: an energy scale that is never zero by accident
        "data_scale": gamma * math.pi * sum(float(np.max(np.abs(v["data"]))) ** 2 for v in iso.values()),
        "rounding": gamma * rounding * 16 * _EPS,
        "self_energies": gamma * np.array(self_energies),
        "forces": np.array(forces),
        "torques": np.array(torques),
        "heave": np.array(heaves),
        "tilt": np.array(tilts),
        "lines": lines,
        "densities": densities,
        "logs": logs,
        "at_infinity": at_infinity,
        "nodes": np.array([c.nodes.n for c in curves]),
    }


def _energy_derivatives(state, step):
    particles, kw = state["particles"], state["kwargs"]
    size = min(p.shape.size for p in particles)
    h_x = 1e-3 * size if step is None else float(step)
    h_a = 1e-3 if step is None else float(step) / size
    forces, torques = np.zeros((len(particles), 2)), np.zeros(len(particles))

    host, container, lc, gamma = kw["host"], kw["container"], kw["lc"], kw["gamma"]
    base, bumps, scale = state["plan"]

    def energy(k, shift=(0.0, 0.0), rotation=0.0):
        # the converged solve's nodes (counts, clustering, scale), not a new refinement: one
        # solve per move, and the discretisation error then varies smoothly with the move
        # rather than jumping where a refinement would choose other nodes
        moved = list(particles)
        moved[k] = particles[k].moved(shift, rotation, tuple(particles[k].shape.centre))
        curves = _curves(moved, host, container)
        if math.isfinite(lc):
            return gravity.solve_once(
                host, container, curves, base, bumps, scale, gamma, float(lc), MAX_NODES
            )["energy"]
        return _solve_once(host, container, curves, base, bumps, scale, gamma)["energy"]

    def derivative(k, kind, h):
        def at(s):
            if kind == "x":
                return energy(k, (s, 0.0))
            if kind == "y":
                return energy(k, (0.0, s))
            return energy(k, rotation=s)

        d1 = (at(h) - at(-h)) / (2 * h)
        d2 = (at(h / 2) - at(-h / 2)) / h
        return (4 * d2 - d1) / 3

    for k in range(len(particles)):
        forces[k] = [-derivative(k, "x", h_x), -derivative(k, "y", h_x)]
        torques[k] = -derivative(k, "a", h_a)
    return forces, torques


def solve(
    particles, *, host=None, container=None, container_height=None, lc=math.inf, tol=1e-10, gamma=1.0
) -> Solution:
    """Solve the small-slope meniscus around ``particles`` and return energies, forces and torques.

    Parameters
    ----------
    particles : list of Particle
        Footprints (Circle, Ellipse, Polygon, Curve) with their pinned contact-line data.
    host : Host, optional
        The undisturbed interface (``Planar`` by default; ``Tilt``, ``Saddle``, ``Harmonic``,
        ``Micropost``, whose post is a boundary where the host is pinned).
    container : Shape, optional
        A curve enclosing everything, on which the interface is pinned to the host (a dish,
        or the ring around a micropost).  Without one the interface is unbounded: free
        particles' fields decay, and pinned ones' tend to a constant (no net vertical force
        overall).
    container_height : Height, number or callable, optional
        The wall's own contact-line data: its height relative to the host, a function of
        the container's parameter (for a Circle, the polar angle phi about its centre; e.g.
        ``undulation(2, H)`` for a dish whose wall height varies as H cos 2 phi).  The
        undisturbed interface is then the host plus the harmonic field with these data
        (``capsym.meniscus.dish.Dish``), and the energy is relative to it.  Without gravity
        and without posts only (ValueError otherwise).
    lc : float
        Capillary length (L).  ``math.inf``: no gravity, the height is harmonic.  Finite:
        (laplacian - 1/lc^2) h = 0 (``capsym.meniscus.gravity``); pinned particles may then
        carry a net vertical force (a K0 monopole), free ones balance it against the liquid
        their heave and tilt displace (result ``meniscus.gravity_free``).  The host must be
        ``Planar`` (the other hosts are harmonic fields; ValueError); containers work.
        Nodes are spaced at most lc / beta, beta = (ln(1/tol) + 4) / (2 pi), and the
        assembled operator is limited to ``gravity.DENSE`` nodes (no fast multipole path
        for this kernel), so a footprint perimeter beyond ~1000 lc at tol 1e-10 raises.
        As lc -> infinity the solution tends to the Laplace one, algebraically (~ (a/lc)^2
        ln lc) for particles free in heave, but only like 1/ln(lc / a) for pinned ones
        whose Laplace solution carries net vertical forces (its logarithms, which sum to
        zero: generic for two or more pinned particles), since each becomes a K0 monopole,
        ln(2 lc / r) - gamma; and a lone pinned flat contact line's energy tends to 0 like
        pi gamma H^2 / ln(2 lc / a), whereas the Laplace solve lifts the far height to H
        at no cost.
    tol : float
        Relative tolerance on the interaction energy (floored at the rounding of the
        particles' own energies).  The solve refines every curve's nodes by 3/2 until two
        successive energies agree to it.
    gamma : float
        Interfacial tension (energy / L^2).

    Returns
    -------
    Solution

    Examples
    --------
    >>> from capsym.meniscus import Circle, Particle, quadrupole, solve
    >>> pair = [Particle(Circle((0, 0), 1.0), quadrupole(0.1)), Particle(Circle((3, 0), 1.0), quadrupole(0.1))]
    >>> sol = solve(pair)
    >>> from capsym import pair as exact
    >>> bool(abs(sol.energy - exact.energy(3.0, a=1.0, h1=0.1, h2=0.1)) < 1e-12)
    True

    With gravity, a pinned disk's quadrupole has the energy (pi/2) h^2 x (K1(x) + K3(x)) / (2 K2(x)),
    x = a / lc (result ``meniscus.gravity_disk``):

    >>> from scipy.special import kv
    >>> one = solve([Particle(Circle((0, 0), 1.0), quadrupole(0.1), free=False)], lc=2.0)
    >>> x = 0.5
    >>> bool(abs(one.self_energies[0] - math.pi / 2 * 0.01 * x * (kv(1, x) + kv(3, x)) / (2 * kv(2, x))) < 1e-14)
    True
    """
    particles, host, container = _validate(particles, host, container, tol, gamma)
    if isinstance(lc, bool) or not isinstance(lc, int | float) or not lc > 0 or math.isnan(lc):
        raise ValueError(f"lc must be a capillary length > 0 (math.inf: no gravity); got {lc!r}")
    finite = math.isfinite(lc)
    if container_height is not None:
        if container is None:
            raise ValueError("container_height needs a container")
        if finite:
            raise ValueError(
                f"container_height is supported without gravity only (lc=math.inf); got lc={lc!r}"
            )
        # the wall's field to well below the solve's tolerance: it enters every curve's data
        host = Dish(host, container, container_height, tol=max(1e-3 * tol, 1e-14))
    if finite:
        host = gravity.check_host(host, lc)
    curves = _curves(particles, host, container)
    base, bumps = _plan(curves, tol)
    if finite:
        base = gravity.resolve(curves, base, tol, float(lc))
    planned = sum(n + sum(b.nodes for b in bb) for n, bb in zip(base, bumps, strict=True))
    scale, previous, changes = (1.5 if planned <= SMALL else 1.0), None, []
    while True:
        if finite:
            state = gravity.solve_once(
                host, container, curves, base, bumps, scale, gamma, float(lc), MAX_NODES
            )
        else:
            state = _solve_once(host, container, curves, base, bumps, scale, gamma)
        if previous is not None:
            change = abs(state["energy"] - previous["energy"])
            self_change = float(np.max(np.abs(state["self_energies"] - previous["self_energies"])))
            own = float(np.sum(np.abs(state["self_energies"])))
            floor = 64 * _EPS * (own + abs(state["energy"]) + state["data_scale"])
            goal = max(tol * abs(state["energy"]), floor, state["rounding"])
            if change <= goal and self_change <= max(tol * own, floor):
                break
            changes.append(change + self_change)
            # spectral convergence shrinks the change every round; if two rounds did not
            # halve it, rounding or an unresolved feature has the last word: say so
            stalled = len(changes) >= 3 and changes[-1] > 0.5 * changes[-3]
            if stalled or 1.5 * sum(state["nodes"]) > MAX_NODES:
                raise ValueError(
                    f"tol={tol:g} is not reached ({'the refinement stalled' if stalled else 'node budget'}, "
                    f"{MAX_NODES} nodes at most): the energy "
                    f"{state['energy']:.6g} changed by {change:.2g} (the particles' own energies by "
                    f"{self_change:.2g}) at {sum(state['nodes'])} nodes"
                )
        previous, scale = state, 1.5 * scale
    force_change = max(
        float(np.max(np.abs(state["forces"] - previous["forces"]), initial=0.0)),
        float(np.max(np.abs(state["torques"] - previous["torques"]), initial=0.0)),
    )
    state.update(
        plan=(base, bumps, scale),
        curves=curves,
        host=host,
        particles=particles,
        kwargs={"host": host, "container": container, "lc": lc, "tol": tol, "gamma": gamma},
    )
    return Solution(
        energy=float(state["energy"]),
        total_energy=float(state["energy"] + state["self_energies"].sum()),
        self_energies=state["self_energies"],
        forces=state["forces"],
        torques=state["torques"],
        heave=state["heave"],
        tilt=state["tilt"],
        error=float(change + state["rounding"]),
        self_error=float(self_change + floor),
        force_error=force_change,
        nodes=state["nodes"],
        gamma=float(gamma),
        _state=state,
    )
