"""The exact (nonlinear) area beside the small-slope energy, on the FE reference's meshes.

The small-slope energy (1/2) int |grad h|^2 approximates the excess area
int (sqrt(1 + |grad h|^2) - 1) dA; where slopes grow (contact lines close together with
different heights) the two part.  ``minimal_surface`` takes a linear solution from
``fem_reference.solve`` and finds, by Newton's method on the same P2 mesh and with the same
pinned contact lines, the graph of least area: the solution of the minimal-surface
equation div(grad h / sqrt(1 + |grad h|^2)) = 0 (gravity neglected, as in the linear
problem).  It returns the three numbers that tell the departure apart: the small-slope
energy, the exact area of the small-slope shape, and the least area.  Since
sqrt(1 + s) - 1 <= s / 2, least area <= area of the linear shape <= small-slope energy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Area", "departure_table", "minimal_surface"]


@dataclass(frozen=True)
class Area:
    """Small-slope energy, exact area of the small-slope shape, least excess area, and the
    Newton iterations taken (gamma = 1: areas in length^2)."""

    small_slope: float
    linear_shape: float
    minimal: float
    iterations: int


def minimal_surface(linear, tol: float = 1e-12, max_iterations: int = 30) -> Area:
    """Least-area graph with the contact-line data of ``linear`` (a ``fem_reference.Solution``).

    Newton's method from the harmonic height; stops when the update's largest nodal value
    is below ``tol`` (times the data's scale) and raises if it has not after
    ``max_iterations`` (the least-area graph need not exist for steep data).
    """
    import scipy.sparse.linalg
    import skfem
    from skfem.helpers import dot, grad

    basis = linear.basis
    D = np.unique(np.concatenate(linear.owners))
    scale = max(float(np.max(np.abs(linear.u))), 1e-300)

    @skfem.BilinearForm
    def jacobian(du, v, w):
        g = w["h"].grad
        q = np.sqrt(1.0 + dot(g, g))
        return dot(grad(du), grad(v)) / q - dot(g, grad(du)) * dot(g, grad(v)) / q**3

    @skfem.LinearForm
    def residual(v, w):
        g = w["h"].grad
        return dot(g, grad(v)) / np.sqrt(1.0 + dot(g, g))

    @skfem.Functional
    def excess(w):
        g = w["h"].grad
        return np.sqrt(1.0 + dot(g, g)) - 1.0

    h = linear.u.copy()
    linear_shape = float(excess.assemble(basis, h=basis.interpolate(h)))
    for iteration in range(1, max_iterations + 1):
        field = basis.interpolate(h)
        J = skfem.asm(jacobian, basis, h=field)
        r = skfem.asm(residual, basis, h=field)
        A, b, _, interior = skfem.condense(J, -r, D=D)
        lu = scipy.sparse.linalg.splu(
            A.tocsc(), permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options={"SymmetricMode": True}
        )
        step = lu.solve(b)
        h[interior] += step
        if np.max(np.abs(step)) < tol * scale:
            minimal = float(excess.assemble(basis, h=basis.interpolate(h)))
            return Area(linear.energy, linear_shape, minimal, iteration)
    raise ValueError(f"Newton's method for the minimal surface did not converge in {max_iterations} steps")


def departure_table(gaps=(0.6, 0.2, 0.1, 0.05), amplitude: float = 0.05) -> str:
    """Markdown table: the undulated rafts (0.05 cos 6 phi and 0.05 cos 6 (phi - 0.3) on unit
    circles) in the dish at the given gaps, small-slope energy against least area, for the
    pair and for the interaction (pair less each raft alone in the dish).  Element size
    min(0.025, gap / 4) on the contact lines; a few minutes for the default gaps.
    """
    import fem_reference as fr

    rows = [
        "| gap | E pair | A pair | A/E - 1 | E interaction | A interaction | A/E - 1 |",
        "|---|---|---|---|---|---|---|",
    ]
    for gap in gaps:
        d = 1.0 + gap / 2
        centres, phases = [(-d, 0.0), (d, 0.0)], [0.0, 0.3]
        holes = [
            fr.circle(c, 1.0, fr.undulation_data(6, amplitude, p, c), reach=1 + min(0.5, 0.9 * gap))
            for c, p in zip(centres, phases, strict=True)
        ]
        size = min(0.025, gap / 4)
        pair, *alone = (minimal_surface(fr.solve(h, size=size)) for h in (holes, holes[:1], holes[1:]))
        e = pair.small_slope - sum(a.small_slope for a in alone)
        a = pair.minimal - sum(a.minimal for a in alone)
        rows.append(
            f"| {gap:g} | {pair.small_slope:.7f} | {pair.minimal:.7f} | {pair.minimal / pair.small_slope - 1:+.3%} "
            f"| {e:.5e} | {a:.5e} | {a / e - 1:+.2%} |"
        )
    return "\n".join(rows)
