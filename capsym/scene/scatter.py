"""Sums of per-pair (or per-item) values into per-particle totals, real or complex.

Every term of a scene (pair, triple, host mode) is computed for many index tuples at once
and then added to the particles it belongs to; ``np.bincount`` does that for real weights,
and complex ones are added part by part.
"""

from __future__ import annotations

import numpy as np

__all__ = ["at", "at_ends"]


def at(idx, values, n: int) -> np.ndarray:
    """(n,) totals: each of ``values`` added at its index in ``idx`` (real or complex)."""
    values = np.asarray(values)
    if np.iscomplexobj(values):
        return np.bincount(idx, values.real, n) + 1j * np.bincount(idx, values.imag, n)
    return np.bincount(idx, values, n)


def at_ends(i_idx, j_idx, at_i, at_j, n: int) -> np.ndarray:
    """(n,) totals over pairs (i, j): ``at_i`` added at i and ``at_j`` at j.

    >>> at_ends(np.array([0, 0]), np.array([1, 2]), np.array([1.0, 2.0]), np.array([3j, 4.0]), 3)
    array([3.+0.j, 0.+3.j, 4.+0.j])
    """
    return at(i_idx, at_i, n) + at(j_idx, at_j, n)
