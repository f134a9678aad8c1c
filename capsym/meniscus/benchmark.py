"""``capsym bench meniscus``: the boundary-integral solver's error against its nodes, and its time against N.

Errors: two free circles against the exact bipolar series (``capsym.pair``, an independent
method); ellipses and rounded rectangles against the same solver with 2.25 times the nodes
of the finest row (self-convergence: the spectral rate is what is measured, not an
independent value).  Times: random non-overlapping crowds of unit disks with random
quadrupole orientations, gaps down to 0.1 radius, at ``tol=1e-8``, on this machine; wall
and CPU seconds (CPU time is what another load on the machine does not inflate).
With gravity (lc finite): a disk given as a warped ``Curve`` (the general Kress quadrature)
against its closed form, an ellipse and two close disks self-converged, at a/lc = 0.1 and
1; times for crowds at lc = 1 up to N = 100 (the FMM beyond 6,000 nodes).
"""

from __future__ import annotations

import math
import time

import numpy as np

from capsym.meniscus import (
    Circle,
    Curve,
    Ellipse,
    Particle,
    Polygon,
    elliptic_quadrupole,
    gravity,
    quadrupole,
    solve,
)
from capsym.meniscus import solver as _solver

__all__ = ["crowd", "meniscus_table"]


def crowd(n: int, *, gap: float = 0.1, area_fraction: float = 0.25, seed: int = 0) -> list[Particle]:
    """``n`` free unit disks with quadrupoles h = 0.1 at random orientations, no two closer than ``gap``."""
    rng = np.random.default_rng(seed)
    half = math.sqrt(math.pi * n / area_fraction) / 2
    centres: list[np.ndarray] = []
    while len(centres) < n:
        p = rng.uniform(-half, half, 2)
        if all(np.hypot(*(p - q)) >= 2 + gap for q in centres):
            centres.append(p)
    return [Particle(Circle(tuple(c), 1.0), quadrupole(0.1, rng.uniform(0, math.pi))) for c in centres]


def _at_scale(particles, scale, tol=1e-10, lc=math.inf, energy="energy", **kw):
    particles, host, container = _solver._validate(particles, kw.get("host"), kw.get("container"), tol, 1.0)
    curves = _solver._curves(particles, host, container)
    base, bumps = _solver._plan(curves, tol)
    if math.isfinite(lc):
        base = gravity.resolve(curves, base, tol, lc)
        state = gravity.solve_once(host, container, curves, base, bumps, scale, 1.0, lc, _solver.MAX_NODES)
    else:
        state = _solver._solve_once(host, container, curves, base, bumps, scale, 1.0)
    value = state["energy"] if energy == "energy" else float(state["self_energies"].sum())
    return value, int(np.mean(state["nodes"][: len(particles)]))


def _gravity_rows():
    """Gravity: one pinned disk against the closed form (mpmath), an ellipse and two disks self-converged."""
    import mpmath

    rows = []
    for a_over_lc in (0.1, 1.0):
        lc = 1.0 / a_over_lc
        x = mpmath.mpf(1) / lc
        exact = float(
            mpmath.pi
            / 2
            * 0.1**2
            * x
            * (mpmath.besselk(1, x) + mpmath.besselk(3, x))
            / (2 * mpmath.besselk(2, x))
        )
        disk = [
            Particle(
                Curve(lambda t: (np.cos(t + 0.3 * np.sin(t)), np.sin(t + 0.3 * np.sin(t)))),
                lambda t: 0.1 * np.cos(2 * (t + 0.3 * np.sin(t))),
                free=False,
            )
        ]
        ellipse = [Particle(Ellipse((0, 0), 1.0, 0.5), quadrupole(0.1, 0.2), free=False)]
        pair = [
            Particle(Circle((0, 0), 1.0), quadrupole(0.1, 0.3) + 0.05, free=False),
            Particle(Circle((2.1, 0), 1.0), quadrupole(0.07, 0.2), free=False),
        ]
        cases = [
            (
                f"a/lc = {a_over_lc:g}: disk as a warped Curve, pinned quadrupole (vs closed form)",
                disk,
                exact,
                "self",
            ),
            (f"a/lc = {a_over_lc:g}: ellipse 1 x 0.5, pinned quadrupole", ellipse, None, "self"),
            (f"a/lc = {a_over_lc:g}: two pinned disks, gap 0.1", pair, None, "energy"),
        ]
        for label, particles, reference, which in cases:
            scales = (0.25, 0.5, 0.75, 1.0)
            values = [_at_scale(particles, s, lc=lc, energy=which) for s in scales]
            if reference is None:
                reference = _at_scale(particles, 2.25, lc=lc, energy=which)[0]
            for energy, nodes in values:
                rows.append([label, nodes, f"{abs(energy - reference) / abs(reference):.1e}"])
    return rows


def _convergence_rows():
    from capsym import pair

    rows = []
    circles = [
        Particle(Circle((0, 0), 1.0), quadrupole(0.1, 0.3)),
        Particle(Circle((2.1, 0), 1.0), quadrupole(0.07, 0.2)),
    ]
    ref = pair.energy(2.1, a=1.0, h1=0.1, h2=0.07, alpha1=0.3, alpha2=0.2, tol=1e-13)
    cases = [("two circles, gap 0.1 (vs bipolar series)", circles, ref)]
    for aspect in (1, 2, 5, 10):
        b = 1.0 / aspect
        shapes = [Ellipse((0, 0), 1.0, b, math.pi / 2), Ellipse((2 * b + 0.2, 0), 1.0, b, math.pi / 2)]
        cases.append(
            (
                f"two ellipses side by side, aspect {aspect}, gap 0.2",
                [Particle(s, elliptic_quadrupole(0.1)) for s in shapes],
                None,
            )
        )
    rect = [(-2, -0.5), (2, -0.5), (2, 0.5), (-2, 0.5)]
    cases.append(
        (
            "rounded rectangle 4 x 1, corner radius 0.1",
            [Particle(Polygon(rect, 0.1), quadrupole(0.1)), Particle(Circle((0, 2.0), 1.0), quadrupole(0.1))],
            None,
        )
    )
    for label, particles, reference in cases:
        scales = (0.5, 0.75, 1.0, 1.5)
        values = [_at_scale(particles, s) for s in scales]
        if reference is None:
            reference = _at_scale(particles, 2.25 * scales[-1])[0]
        for energy, nodes in values:
            rows.append([label, nodes, f"{abs(energy - reference) / abs(reference):.1e}"])
    return rows


def _timing_rows(sizes=(2, 10, 30, 100, 300, 1000), lc=math.inf):
    rows, points = [], []
    for n in sizes:
        particles = crowd(n)
        start, cpu = time.perf_counter(), time.process_time()
        sol = solve(particles, tol=1e-8, lc=lc)
        seconds, cpu = time.perf_counter() - start, time.process_time() - cpu
        points.append((n, cpu))
        path = (
            "direct"
            if sol.nodes.sum() <= _solver.DIRECT
            else ("GMRES, assembled" if sol.nodes.sum() <= 6000 else "GMRES, FMM")
        )
        rows.append(
            [
                n,
                int(sol.nodes.sum()),
                path,
                f"{seconds:.2f}",
                f"{cpu:.2f}",
                f"{sol.error / abs(sol.energy):.1e}",
            ]
        )
    n, t = np.array(points).T
    big = n >= 30
    slope = np.polyfit(np.log(n[big]), np.log(t[big]), 1)[0] if big.sum() >= 2 else float("nan")
    return rows, slope


def meniscus_table(points: int = 0, sizes=(2, 10, 30, 100, 300, 1000)) -> str:
    from capsym.bench import _table

    conv = _table(["case", "nodes per particle", "relative error of the energy"], _convergence_rows())
    rows, slope = _timing_rows(sizes)
    timing = _table(
        ["N particles", "nodes", "linear solve", "wall seconds", "CPU seconds", "estimated relative error"],
        rows,
    )
    grav = _table(["case (gravity)", "nodes per particle", "relative error of the energy"], _gravity_rows())
    gsizes = tuple(n for n in sizes if n <= 100)
    grows, gslope = _timing_rows(gsizes, lc=1.0)
    gtiming = _table(
        [
            "N particles (lc = 1)",
            "nodes",
            "linear solve",
            "wall seconds",
            "CPU seconds",
            "estimated relative error",
        ],
        grows,
    )
    return (
        f"{conv}\n\n{timing}\n\nCPU time ~ N^{slope:.2f} from N = 30 on\n\n{grav}\n\n{gtiming}\n\n"
        f"CPU time ~ N^{gslope:.2f} from N = 30 on (with gravity: assembled up to 6,000 nodes, "
        "FMMLIB2D's Helmholtz FMM at wavenumber i/lc beyond)"
    )
