"""The global double-layer operator: assembled for moderate sizes, fast-multipole beyond.

On the nodes of every curve, ``apply(tau)`` is the exterior limit of the double layers
(interior for a container), i.e. the block matrix whose diagonal blocks are
``kernels.self_block`` and whose off-diagonal blocks are the plain trapezoidal rule.  Up to
``DENSE`` nodes the matrix is assembled; beyond, the off-diagonal sums are the Cauchy sums
sum_j q_j / (z_i - z_j) of the Laplace fast multipole method of FMMLIB2D (``pyfmmlib``),
whose own-curve part is then corrected exactly: the trapezoidal sum over a curve's own
nodes is what the subtracted self block needs, less the density at the target times the
row sum.  (The neighbours' fields are then a total less a curve's own field: far apart they
keep the multipole precision relative to the own field, not to themselves; the assembled
path never forms that difference.)  Its relative precision (measured 3e-16 of the largest sum at ``iprec=4``;
taken as 1e-14 of the particles' own fields) is an error floor the solution reports.
"""

from __future__ import annotations

import numpy as np

from capsym.meniscus import kernels

__all__ = ["DENSE", "FMM_PRECISION", "Operator"]

#: nodes up to which the operator is an assembled matrix (nodes^2 doubles of memory)
DENSE = 6000
#: relative precision of the multipole sums at pyfmmlib's iprec = 4 (measured: 3e-16)
FMM_PRECISION = 1e-14


class Operator:
    """The double layers of every curve, evaluated on every node."""

    def __init__(self, curves, start):
        self.curves, self.start = curves, start
        self.total = int(start[-1])
        self.z = np.concatenate([c.nodes.z for c in curves])
        self.weights = np.concatenate([c.nodes.zt * c.nodes.dt / (2j * np.pi) for c in curves])
        self.inside = np.concatenate([np.full(c.nodes.n, c.kind == "container", dtype=float) for c in curves])
        self.dense = self.total <= DENSE
        if self.dense:
            m = kernels.double_layer_matrix(
                self.z, self.z, np.concatenate([c.nodes.zt * c.nodes.dt for c in curves])
            )
            # each self block is its diagonal block of the plain rule with the singularity
            # subtracted (``kernels.self_block``, read from the assembled matrix)
            self.blocks = []
            for k, c in enumerate(curves):
                rows = self.rows(k)
                if c.nodes.circle_radius is not None:
                    block = kernels.self_block(c.nodes)
                else:
                    block = m[rows, rows].copy()
                    block[np.diag_indices_from(block)] = -block.sum(axis=1)
                self.blocks.append(block)
                m[rows, rows] = block
                if c.kind == "container":
                    m[rows, rows] += np.eye(c.nodes.n)
            self.matrix = m
        else:
            self.blocks = [kernels.self_block(c.nodes) for c in curves]
            self.matrix = None
            self._rowsum = np.concatenate([-np.diag(b) for b in self.blocks])
            self._sources = np.ascontiguousarray(np.vstack([self.z.real, self.z.imag]))

    def rows(self, k: int) -> slice:
        return slice(int(self.start[k]), int(self.start[k + 1]))

    def _cauchy(self, density):
        """Re (1/2 pi i) sum_{j != i} density_j zeta'_j dt / (zeta_j - z_i), by the FMM."""
        import pyfmmlib

        n = self.total
        q = density * self.weights
        out = pyfmmlib.lfmm2dparttarg(
            4,
            self._sources,
            1,
            q,
            0,
            np.zeros(n, complex),
            np.zeros((2, n)),
            0,
            1,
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
        fld = out[2]
        # sum_j q_j / (z_i - z_j) = fld_x - i fld_y; the kernel wants q_j / (z_j - z_i)
        return -np.real(fld[0] - 1j * fld[1])

    def apply(self, tau):
        """The double layers' limits on the nodes (exterior; interior on a container)."""
        if self.dense:
            return self.matrix @ tau
        return self._cauchy(tau) - self._rowsum * tau + self.inside * tau

    def neighbours(self, densities):
        """At each node, the double layers of the other curves only (densities per curve, or None)."""
        tau = np.concatenate(
            [np.zeros(c.nodes.n) if d is None else d for c, d in zip(self.curves, densities, strict=True)]
        )
        if self.dense:
            # skip each curve's own block rather than subtract it: far apart, the neighbours'
            # fields are small against a curve's own, and a difference would lose their digits
            out = np.empty(self.total)
            for k in range(len(self.curves)):
                rows = self.rows(k)
                out[rows] = self.matrix[rows, : rows.start] @ tau[: rows.start]
                out[rows] += self.matrix[rows, rows.stop :] @ tau[rows.stop :]
            return out
        out = self._cauchy(tau)
        for k, d in enumerate(densities):
            if d is not None:
                # remove the curve's own plain trapezoidal sum (zero diagonal) at its nodes
                rows = self.rows(k)
                own = self.blocks[k] + np.diag(self._rowsum[rows])
                out[rows] -= own @ d
        return out
