"""``capsym bench scene``: compiled scenes against the naive model (every pair exact, every host term kept)."""

from __future__ import annotations

import math
import time

import numpy as np

from capsym.meniscus import Circle, Particle, quadrupole, solve
from capsym.meniscus import Micropost as PostHost
from capsym.scene import scatter
from capsym.scene.compile import Unreachable, _host_terms, _pair_values, _prepare, compile
from capsym.scene.model import Micropost, Scene

A, RM, PSI, H = 5e-6, 1e-4, 0.28, 25e-9


def crowd(n: int, spacing: float = 40.0, seed: int = 0) -> Scene:
    """``n`` disks (a = 5 um, h = 25 nm, near the local axis) from 2 post radii out, a mean
    spacing of ``spacing`` radii apart, around a 100 um post on a ring of 1 cm."""
    rng = np.random.default_rng(seed)
    outer = math.sqrt(n * (spacing * A) ** 2 / math.pi + (2 * RM) ** 2)
    cs, ps = [], []
    while len(ps) < n:
        L, phi = math.sqrt(rng.uniform((2 * RM) ** 2, outer**2)), rng.uniform(0, 2 * math.pi)
        c = np.array([L * math.cos(phi), L * math.sin(phi)])
        if all(np.hypot(*(c - d)) > 4 * A for d in cs[-200:]) and (
            not cs or np.min(np.hypot(*(np.array(cs) - c).T)) > 4 * A
        ):
            cs.append(c)
            ps.append(Particle(Circle(tuple(c), A), quadrupole(H, phi + rng.normal(0, 0.3))))
    return Scene(ps, interface=Micropost(Rm=RM, psi=PSI, Rring=1e-2), gamma=0.05, viscosity=3e-3)


def naive(scene: Scene):
    """Energy (J) and forces (N): every host term, every pair by the exact pair solution
    (``capsym.pair``'s free solution, which takes the far-field series only where it equals
    the modal sum to 3e-14), with no bound and no three-body, post or host-mode terms.

    The forces are the gradient of that energy: each pair's through its geometry and through
    both effective quadrupoles Q - Q_host, which move with the host's field."""
    ell = min(p.shape.size for p in scene.particles)
    prep = _prepare(scene, ell, True)
    E_host, F, _, _, _ = _host_terms(prep, scene, ell, math.inf)
    n = len(prep.z)
    i, j = np.triu_indices(n, 1)
    d = prep.z[j] - prep.z[i]
    q1, q2 = prep.Q[i] - prep.Qhost[i], prep.Q[j] - prep.Qhost[j]
    e, dr, dth, W1, W2, *_ = _pair_values("exact", 0, np.abs(d), prep.a[i], q1, q2, np.angle(d))
    u = np.exp(1j * np.angle(d))
    g = dr * u + dth * 1j * u / np.abs(d)
    F = F - scatter.at(j, g, n) + scatter.at(i, g, n)
    for W, k in ((W1, i), (W2, j)):  # dE/dx_k = 2 Re(W_k dQe_k/dx), dQe/dx = -dQhost/dx
        fx = 2 * np.real(W * prep.dQhost[k, 0])
        fy = 2 * np.real(W * prep.dQhost[k, 1])
        F += scatter.at(k, fx + 1j * fy, n)
    unit = scene.gamma * ell**2
    return (float(np.sum(E_host)) + float(np.sum(e))) * unit, np.column_stack([F.real, F.imag]) * unit / ell


def reference(scene: Scene) -> float:
    ell = A
    ps = [
        Particle(
            Circle((p.shape.centre[0] / ell, p.shape.centre[1] / ell), 1.0),
            quadrupole(p.height.amplitude / ell, p.height.phase),
        )
        for p in scene.particles
    ]
    sol = solve(ps, host=PostHost(RM / ell, PSI), container=Circle((0, 0), 1e-2 / ell), tol=1e-12)
    return sol.energy * scene.gamma * ell**2


def moved(scene: Scene, distance: float, seed: int = 1) -> Scene:
    """The scene with every particle moved by up to ``distance`` (m) in a random direction."""
    rng = np.random.default_rng(seed)
    start = np.array([p.shape.centre for p in scene.particles])
    step = rng.normal(size=start.shape)
    step *= distance * rng.uniform(0, 1, (len(start), 1)) / np.hypot(*step.T)[:, None]
    return scene.moved(start + step, np.zeros(len(start)))


def scene_table(sizes=(10, 100, 1000), tols=(1e-6, 1e-9)) -> str:
    """Compiled against naive: CPU seconds of the compile (its planning and its first
    evaluation, with a skin of a/2 as a trajectory uses), of the re-evaluation of energy and
    forces with its plan at positions moved by up to the skin (what each step of a trajectory
    pays), and of the naive model; errors against the solver where feasible."""
    from capsym.bench import _table

    clock = time.process_time  # CPU: the machine's two cores are shared
    rows = []
    for n in sizes:
        scene = crowd(n)
        t = clock()
        e_naive, _ = naive(scene)
        t_naive = clock() - t
        ref = reference(scene) if n <= 10 else None
        step = moved(scene, 0.999 * A / 2)
        for tol in tols:
            t = clock()
            try:
                m = compile(scene, tol=tol, relative=True, skin=A / 2)
                e, _ = m.energy(), m.forces()
            except Unreachable as err:
                row = [str(n), f"{tol:g}", f"{clock() - t:.3g}", "-", "-", f"{t_naive:.3g}", "-", "-", "-"]
                rows.append([*row, f"unreachable: {err.relative:.1e}", "-"])
                continue
            t_c = clock() - t
            split = f"{m.timings['plan CPU (s)']:.2g} + {m.timings['evaluate CPU (s)']:.2g}"
            t = clock()
            again = compile(step, tol=tol, relative=True, plan=m.plan)
            again.energy(), again.forces()
            t_p = clock() - t
            err_c = "-" if ref is None else f"{abs(e - ref) / abs(ref):.1e}"
            err_n = "-" if ref is None else f"{abs(e_naive - ref) / abs(ref):.1e}"
            rows.append(
                [
                    str(n),
                    f"{tol:g}",
                    f"{t_c:.3g}",
                    split,
                    f"{t_p:.3g}",
                    f"{t_naive:.3g}",
                    f"{t_naive / t_c:.2g} / {t_naive / t_p:.2g}",
                    err_c,
                    err_n,
                    f"{m.error_bound / abs(e):.1e} / {again.error_bound / abs(again.energy()):.1e}",
                    f"{abs(e - e_naive) / abs(e):.1e}",
                ]
            )
    head = [
        "N",
        "tol (rel.)",
        "compile CPU s",
        "plan + first evaluation",
        "moved, with its plan CPU s",
        "naive CPU s",
        "speed-up (compile / step)",
        "compiled err vs solve",
        "naive err vs solve",
        "bound (rel.; compiled / moved)",
        "compiled - naive (rel.)",
    ]
    return _table(head, rows)
