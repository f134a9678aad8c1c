"""A container with its own contact-line data: the dish's field, a host for the particles.

Without particles the interface inside a container whose wall holds it at h_host + g (g the
wall's height relative to the host, a ``Height`` of the container's parameter) is
h_host + u, u harmonic inside with u = g on the wall.  That field is the undisturbed
interface the particles then disturb, so ``solve`` takes ``Dish(host, container, g)`` as its
host, with the container pinned to it: the energy bookkeeping, the forces and the
contact-line stress are those of any harmonic host (u is harmonic under the footprints too).

u is the interior double layer of a density mu on the container, (I + K) mu = g (the
interior limit of ``kernels``), on nodes refined by 3/2 until u at probe points inside and
its energy (1/2) int u du/dn ds agree with the previous pass to ``tol`` of max|g|; it is
evaluated by the barycentric Cauchy formula, accurate up to the wall.

Example: a circular dish of radius R whose wall is at H cos 2 phi holds u = H (r/R)^2 cos 2 phi
(``Harmonic((0, 0, H / R^2))``).

Units: lengths (and heights) in any unit L.
"""

from __future__ import annotations

import math

import numpy as np

from capsym.meniscus import kernels
from capsym.meniscus.heights import as_height
from capsym.meniscus.hosts import Host
from capsym.meniscus.nodes import Bump, place
from capsym.meniscus.shapes import Shape

__all__ = ["Dish"]

#: nodes on the wall beyond which the dish's field is not refined further (ValueError)
MAX_WALL_NODES = 6000


class Dish(Host):
    """The host ``base`` plus the harmonic field with the wall's data ``height`` on ``container``.

    Parameters
    ----------
    base : Host
        The host without the wall's data (posts are not supported: ``walls`` must be empty).
    container : Shape
        The wall.
    height : Height, number or callable
        The wall's height relative to ``base``, as a function of the container's parameter
        (for a Circle, the polar angle phi about its centre).
    tol : float
        Relative accuracy of the field, on the scale max|height|.

    Examples
    --------
    >>> import numpy as np
    >>> from capsym.meniscus import Circle, Planar, undulation
    >>> dish = Dish(Planar(), Circle((0, 0), 2.0), undulation(2, 0.1))
    >>> bool(abs(dish.value(np.array([1.0 + 0j]))[0] - 0.1 * (1 / 2) ** 2) < 1e-13)
    True
    """

    def __init__(self, base: Host, container: Shape, height, tol: float = 1e-12):
        if not isinstance(base, Host):
            raise TypeError(f"base must be a capsym.meniscus host; got {base!r}")
        if base.walls:
            raise ValueError("a container with its own data is supported on hosts without posts only")
        if not isinstance(container, Shape):
            raise TypeError(f"container must be a shape; got {container!r}")
        self.base, self.container, self.height = base, container, as_height(height)
        self.tol = float(tol)
        self._solve()

    walls = ()

    def _solve(self):
        c = self.container
        beta = (math.log(1 / self.tol) + 4) / (2 * math.pi)
        n = c.base_nodes
        if self.height.bandwidth is not None:
            n = max(n, 4 * self.height.bandwidth + 16)
        else:
            n = max(n, 64)
        bumps = [Bump(at, width, 8 * math.pi * beta) for at, width in c.corners()]
        # probes well inside: the wall's points drawn half-way to its centre (kept if inside)
        from capsym.meniscus.geometry import inside

        ring = c.z(2 * np.pi * np.arange(64) / 64)
        centre = complex(*c.centre)
        probes = centre + 0.5 * (ring - centre)
        probes = probes[inside(c, probes)]
        scale, previous, change = 1.0, None, math.inf
        while True:
            nd = place(c, n, bumps, scale)
            if nd.n > MAX_WALL_NODES:
                raise ValueError(
                    f"the container's data are not resolved to tol={self.tol:g} within {MAX_WALL_NODES} "
                    f"wall nodes (last change {change:.2g} of max|height|)"
                )
            g = self.height.on(c, nd.theta)
            if not np.all(np.isfinite(g)):
                raise ValueError("the container's height must be finite on the wall")
            block = kernels.self_block(nd)
            mu = np.linalg.solve(np.eye(nd.n) + block, g)
            self._nodes, self._mu = nd, mu
            values = self._field(probes)[0]
            radius = nd.circle_radius
            energy = 0.5 * float(
                np.sum(g * kernels.interior_dtn(nd, block, g[:, None], radius)[:, 0] * nd.ds)
            )
            size = max(float(np.max(np.abs(g))), np.finfo(float).tiny)
            if previous is not None:
                change = max(
                    float(np.max(np.abs(values - previous[0]), initial=0.0)) / size,
                    abs(energy - previous[1]) / size**2,
                )
                if change <= max(self.tol, 64 * np.finfo(float).eps):
                    break
            previous, scale = (values, energy), 1.5 * scale
        #: the dish field's energy (1/2) int |grad u|^2 over the container (gamma = 1)
        self.energy = energy
        self.error = change * size

    def _field(self, z):
        from capsym.meniscus.solver import _barycentric

        flat = np.asarray(z, dtype=complex).reshape(-1)
        value, slope = _barycentric(self._nodes, self._mu, flat, complex(*self.container.centre), inside=True)
        return value.reshape(np.shape(z)), np.conj(slope).reshape(np.shape(z))

    def value(self, z):
        return self.base.value(z) + self._field(z)[0]

    def gradient(self, z):
        return self.base.gradient(z) + self._field(z)[1]

    def moved(self, shift=(0.0, 0.0), rotation=0.0, about=(0.0, 0.0)) -> Dish:
        return Dish(
            self.base.moved(shift, rotation, about),
            self.container.moved(shift, rotation, about),
            self.height.rotated(rotation),
            self.tol,
        )

    def __repr__(self):
        return f"Dish({self.base!r}, {self.container!r}, {self.height!r})"
