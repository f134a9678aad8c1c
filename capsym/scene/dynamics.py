"""Overdamped dynamics of a scene: every particle translates and turns against its drag.

    zeta_t dx_k/dt = F_k + F_ext,k,        zeta_r dphi_k/dt = T_k,

F_k and T_k from the compiled model (``capsym.scene.compile``, recompiled at every
evaluation so that the ladder follows the particles), integrated by scipy's ``solve_ivp``
(its embedded error control, ``rtol`` on every coordinate, ``atol`` rtol times the smallest
size for positions and rtol for angles).  The run stops at the end time, at contact (a
gap between two footprints' bounding circles, or between a particle and the post, below
``contact_gap``), or at a step or wall-time limit; a progress bar (tqdm) goes to stderr.
"""

from __future__ import annotations

import itertools
import math
import sys
import time
from dataclasses import dataclass

import numpy as np

from capsym.scene.compile import compile
from capsym.scene.model import Micropost, Scene, SceneError

__all__ = ["Trajectory", "run"]


@dataclass(frozen=True)
class Trajectory:
    """A run: times (s), positions (m, shape (M, N, 2)), turns from the start (rad, (M, N)),
    energies (J), why it stopped (``"end"``, ``"contact i j"``, ``"post k"``, ``"steps"``,
    ``"time"``), the stop time, the number of right-hand-side evaluations, and (with
    ``error=True``) the largest position difference from a run at 100 x looser ``rtol`` (m)."""

    t: np.ndarray
    positions: np.ndarray
    angles: np.ndarray
    energies: np.ndarray
    stop: str
    t_stop: float
    evaluations: int
    error: float | None = None

    def to_csv(self, path) -> None:
        """One row per time and particle: t, particle, x, y, angle, energy (SI units)."""
        with open(path, "w", encoding="utf-8") as out:
            out.write("t_s,particle,x_m,y_m,angle_rad,energy_J\n")
            for m, t in enumerate(self.t):
                for k in range(self.positions.shape[1]):
                    x, y = self.positions[m, k]
                    out.write(f"{t!r},{k},{x!r},{y!r},{self.angles[m, k]!r},{self.energies[m]!r}\n")

    def plot(self, path, scene: Scene | None = None) -> None:
        """Paths of every particle (and the post, if any) to an image file."""
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 5))
        for k in range(self.positions.shape[1]):
            ax.plot(self.positions[:, k, 0], self.positions[:, k, 1], lw=1)
            ax.plot(*self.positions[-1, k], "o", ms=3)
        if scene is not None and isinstance(scene.interface, Micropost):
            ax.add_patch(plt.Circle(scene.interface.centre, scene.interface.Rm, color="0.6"))
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        ax.set_title(f"stopped: {self.stop} at t = {self.t_stop:.3g} s")
        fig.savefig(path, dpi=120, bbox_inches="tight")
        plt.close(fig)


def _gaps(scene: Scene, pos, sizes):
    """Smallest gap between bounding circles (m) and which contact it is."""
    best, what = math.inf, ""
    if len(sizes) > 1:
        from scipy.spatial import cKDTree

        d, j = cKDTree(pos).query(pos, k=2)
        gap = d[:, 1] - sizes - sizes[j[:, 1]]
        k = int(np.argmin(gap))
        best, what = float(gap[k]), f"contact {min(k, j[k, 1])} {max(k, j[k, 1])}"
    iface = scene.interface
    if isinstance(iface, Micropost):
        L = np.hypot(pos[:, 0] - iface.centre[0], pos[:, 1] - iface.centre[1]) - sizes - iface.Rm
        k = int(np.argmin(L))
        if L[k] < best:
            best, what = float(L[k]), f"post {k}"
    return best, what


def run(
    scene: Scene,
    t_end: float,
    *,
    n_out: int = 100,
    external=None,
    rtol: float = 1e-6,
    tol: float | None = None,
    relative: bool | None = None,
    contact_gap: float | None = None,
    max_steps: int = 100_000,
    time_limit: float | None = None,
    progress: bool | None = None,
    error: bool = False,
    method: str = "RK45",
) -> Trajectory:
    """Integrate the overdamped motion of every particle from t = 0 to ``t_end`` (s).

    Parameters
    ----------
    scene : Scene
    t_end : float
        End time (s), > 0.
    n_out : int
        Output times, uniform in [0, t_end] (the run stops earlier at contact).
    external : array_like (N, 2) or callable(t, positions) -> (N, 2), optional
        External in-plane force on each particle (N).
    rtol : float
        solve_ivp's relative tolerance.
    tol, relative : the model's energy tolerance (default the scene's).
    contact_gap : float
        Stop when a gap falls below this (m; default 1e-2 of the smallest size).
    max_steps : int
        Limit on right-hand-side evaluations.
    time_limit : float, optional
        Wall-clock limit (s).
    progress : bool
        A tqdm bar on stderr (default: when stderr is a terminal).
    error : bool
        Also run at 100 x looser rtol and report the largest position difference.

    Returns
    -------
    Trajectory

    Examples
    --------
    >>> from capsym.meniscus import Circle, Particle, quadrupole
    >>> s = Scene([Particle(Circle((0, 0), 1e-5), quadrupole(1e-7)), Particle(Circle((6e-5, 0), 1e-5), quadrupole(1e-7))])
    >>> path = run(s, 1.0, n_out=5, progress=False)
    >>> bool(path.positions[-1, 1, 0] - path.positions[-1, 0, 0] < 6e-5)   # they attract
    True
    """
    from scipy.integrate import solve_ivp

    if not isinstance(scene, Scene):
        raise SceneError(f"scene: expected a Scene; got {scene!r}")
    if (
        isinstance(t_end, bool)
        or not isinstance(t_end, int | float)
        or not (math.isfinite(t_end) and t_end > 0)
    ):
        raise SceneError(f"t_end: expected a time > 0 (s); got {t_end!r}")
    if isinstance(n_out, bool) or not isinstance(n_out, int) or n_out < 2:
        raise SceneError(f"n_out: expected an integer >= 2; got {n_out!r}")
    if not (isinstance(rtol, float) and 1e-13 <= rtol < 1):
        raise SceneError(f"rtol: expected a number in [1e-13, 1); got {rtol!r}")
    if isinstance(max_steps, bool) or not isinstance(max_steps, int) or max_steps < 1:
        raise SceneError(f"max_steps: expected a positive integer; got {max_steps!r}")
    n = len(scene.particles)
    sizes = np.array([p.shape.size for p in scene.particles])
    ell = float(sizes.min())
    gap0 = 1e-2 * ell if contact_gap is None else float(contact_gap)
    drags = scene.drags()
    start = np.array([p.shape.centre for p in scene.particles], dtype=float)
    if callable(external):
        force_ext = external
    elif external is None:
        force_ext = None
    else:
        fixed = np.asarray(external, dtype=float)
        if fixed.shape != (n, 2) or not np.all(np.isfinite(fixed)):
            raise SceneError(
                f"external: expected an (N, 2) array of finite forces (N = {n}); got shape {fixed.shape}"
            )
        force_ext = lambda t, pos: fixed  # noqa: E731
    tol = scene.tol if tol is None else tol
    relative = scene.relative if relative is None else relative
    counter = {"n": 0}
    wall0 = time.perf_counter()

    class _Limit(Exception):
        pass

    class _Overlap(Exception):
        pass

    def state(y):
        return y[: 2 * n].reshape(n, 2), y[2 * n :]

    def rate(t, y):
        counter["n"] += 1
        if counter["n"] > max_steps:
            raise _Limit("steps")
        if time_limit is not None and time.perf_counter() - wall0 > time_limit:
            raise _Limit("time")
        pos, ang = state(y)
        if _gaps(scene, pos, sizes)[0] <= 0:
            raise _Overlap
        model = compile(scene.moved(pos, ang), tol=tol, relative=relative)
        f = model.forces()
        if force_ext is not None:
            f = f + np.asarray(force_ext(t, pos), dtype=float)
        return np.concatenate([(f / drags[:, :1]).ravel(), model.torques() / drags[:, 1]])

    def contact(t, y):
        return _gaps(scene, state(y)[0], sizes)[0] - gap0

    contact.terminal = True
    contact.direction = -1
    if contact(0.0, np.concatenate([start.ravel(), np.zeros(n)])) <= 0:
        raise SceneError(f"contact_gap: the particles start closer than it ({gap0:.3g} m)")

    def integrate(rt, bar):
        times = np.linspace(0.0, float(t_end), n_out)
        y = np.concatenate([start.ravel(), np.zeros(n)])
        ts, ys, stop, t_stop = [0.0], [y], "end", float(t_end)
        atol = np.concatenate([np.full(2 * n, rt * ell), np.full(n, rt)])
        cap = math.inf
        for t0, t1 in itertools.pairwise(times):
            t = t0
            try:
                while t < t1 and stop == "end":
                    # sub-steps short enough that no trial stage closes more than half the gap
                    gap = _gaps(scene, state(y)[0], sizes)[0] - gap0
                    speed = float(np.max(np.abs(rate(t, y)[: 2 * n]))) + 1e-300
                    dt = min(t1 - t, max(0.25 * gap / speed, 1e-12 * float(t_end)), cap)
                    try:
                        sol = solve_ivp(
                            rate, (t, t + dt), y, method=method, rtol=rt, atol=atol, events=contact
                        )
                    except _Overlap:
                        cap = (
                            dt / 4
                        )  # a trial stage overlapped: the particles accelerate, take shorter sub-steps
                        continue
                    cap = 2 * dt
                    if sol.status == -1:
                        raise SceneError(f"the integration failed at t = {t:.3g} s: {sol.message}")
                    if sol.status == 1:
                        t_stop = float(sol.t_events[0][0])
                        ts.append(t_stop)
                        ys.append(sol.y_events[0][0])
                        stop = _gaps(scene, state(sol.y_events[0][0])[0], sizes)[1]
                        break
                    t, y = t + dt, sol.y[:, -1]
            except _Limit as why:
                stop, t_stop = str(why), t
            if stop != "end":
                break
            if bar is not None:
                bar.update(1)
            ts.append(t1)
            ys.append(y)
        return np.array(ts), np.array(ys), stop, t_stop

    show = sys.stderr.isatty() if progress is None else progress
    bar = None
    if show:
        from tqdm import tqdm

        bar = tqdm(total=n_out - 1, file=sys.stderr, desc="scene run", unit="interval")
    try:
        ts, ys, stop, t_stop = integrate(rtol, bar)
    finally:
        if bar is not None:
            bar.close()
    positions = ys[:, : 2 * n].reshape(len(ts), n, 2)
    angles = ys[:, 2 * n :]
    energies = np.array(
        [
            compile(scene.moved(p, a), tol=tol, relative=relative).energy()
            for p, a in zip(positions, angles, strict=True)
        ]
    )
    err = None
    if error:
        ts2, ys2, _, _ = integrate(min(rtol * 100, 1e-2), None)
        m = min(len(ts), len(ts2))
        err = float(np.max(np.abs(ys[:m, : 2 * n] - ys2[:m, : 2 * n])))
    return Trajectory(ts, positions, angles, energies, stop, t_stop, counter["n"], err)
