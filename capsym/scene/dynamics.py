"""Overdamped dynamics of a scene: every particle translates and turns against its drag.

    zeta_t dx_k/dt = F_k + F_ext,k,        zeta_r dphi_k/dt = T_k,

F_k and T_k from the compiled model (``capsym.scene.compile``).  Its plan is reused along
the trajectory as a Verlet list: compiled once with a skin (pairs enumerated to the
neighbour radius plus twice the skin), every later evaluation keeps the plan's choices and
re-evaluates the numbers and every bound at the particles' positions; it is compiled afresh
when a particle has moved beyond the skin, a neglected pair comes within 4 sizes, or the
re-evaluated bound no longer meets the tolerance.  Integrated by scipy's ``solve_ivp``
(its embedded error control, ``rtol`` on every coordinate, ``atol`` rtol times the smallest
size for positions and rtol for angles).  The run stops at the end time, at contact (a
gap between two footprints' bounding circles, or between a particle and the post, below
``contact_gap``), or at a step or wall-time limit; a progress bar (tqdm) goes to stderr.

With ``on_contact="merge"`` a contact joins the two bodies into one rigid body instead of
stopping: it translates with the summed force against the summed translational drag, about
its centre of drag X = sum zeta_t,k x_k / sum zeta_t,k, and turns with the summed torque
about X, sum (T_k + (x_k - X) x F_k), against sum (zeta_r,k + zeta_t,k abs(x_k - X)^2) (each
member's own drag, no hydrodynamic interaction between members); a body that touches the
post stays there.  The run then stops at the end time, when no body is free, or at a limit.
"""

from __future__ import annotations

import itertools
import math
import sys
import time
from dataclasses import dataclass

import numpy as np

from capsym.scene.compile import StalePlan, compile
from capsym.scene.model import Micropost, Scene, SceneError

__all__ = ["Trajectory", "run"]


@dataclass(frozen=True)
class Trajectory:
    """A run: times (s), positions (m, shape (M, N, 2)), turns from the start (rad, (M, N)),
    energies (J), why it stopped (``"end"``, ``"contact i j"``, ``"post k"``, ``"held"`` when
    merging left no body free, ``"steps"``, ``"time"``, ``"tol"`` when the tolerance became out
    of reach (``Trajectory.unreachable`` says why; that point's energy is NaN)), the stop time, the number of right-hand-side evaluations, and (with
    ``error=True``) the largest position difference from a run at 100 x looser ``rtol`` (m)."""

    t: np.ndarray
    positions: np.ndarray
    angles: np.ndarray
    energies: np.ndarray
    stop: str
    t_stop: float
    evaluations: int
    error: float | None = None
    merges: tuple = ()  # (time (s), "contact i j" or "post k") for each merge
    compiles: int = 0  # fresh compiles (the plan made again); the other evaluations reuse it
    unreachable: str | None = None  # with stop "tol": the compiler's message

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


def _gaps(scene: Scene, pos, sizes, body=None, fixed=None):
    """Smallest gap between bounding circles of particles in different bodies (m), and which
    contact it is; ``body`` labels each particle's body, ``fixed`` marks bodies held by the post."""
    best, what = math.inf, ""
    n = len(sizes)
    body = np.arange(n) if body is None else body
    if n > 1:
        from scipy.spatial import cKDTree

        k = min(n, 9)
        d, j = cKDTree(pos).query(pos, k=k)
        gap = d[:, 1:] - sizes[:, None] - sizes[j[:, 1:]]
        gap = np.where(body[j[:, 1:]] == body[:, None], np.inf, gap)
        if not np.isfinite(gap).any() and len(np.unique(body)) > 1:  # all near ones in one body
            d = np.hypot(*(pos[:, None, :] - pos[None, :, :]).transpose(2, 0, 1))
            j = np.argsort(d, axis=1)
            gap = np.take_along_axis(d, j, 1)[:, 1:] - sizes[:, None] - sizes[j[:, 1:]]
            gap = np.where(body[j[:, 1:]] == body[:, None], np.inf, gap)
        if np.isfinite(gap).any():
            a, b = np.unravel_index(int(np.argmin(gap)), gap.shape)
            other = int(j[a, 1 + b])
            best, what = float(gap[a, b]), f"contact {min(a, other)} {max(a, other)}"
    iface = scene.interface
    if isinstance(iface, Micropost):
        L = np.hypot(pos[:, 0] - iface.centre[0], pos[:, 1] - iface.centre[1]) - sizes - iface.Rm
        if fixed is not None:
            L = np.where(fixed[body], np.inf, L)
        k = int(np.argmin(L))
        if L[k] < best:
            best, what = float(L[k]), f"post {k}"
    return best, what


class _Bodies:
    """Rigid bodies of particles: each free body's state is its centre of drag and a turn."""

    def __init__(self, pos, ang, drags):
        n = len(pos)
        self.drags = drags
        self.label = np.arange(n)
        self.fixed = np.zeros(n, bool)  # per body label
        self.base_pos = np.array(pos, float)  # members' offsets from their body's centre at turn 0
        self.base_ang = np.array(ang, float)
        self.centre = np.array(pos, float)  # per label (rows of unused labels ignored)
        self.offset = np.zeros((n, 2))
        self.turn = np.zeros(n)

    def free(self):
        return [b for b in np.unique(self.label) if not self.fixed[b]]

    def y(self):
        fb = self.free()
        return np.concatenate([self.centre[fb].ravel(), self.turn[fb]])

    def particles(self, y):
        """Positions (N, 2) and angles (N,) from a state vector."""
        fb = self.free()
        m = len(fb)
        centre, turn = self.centre.copy(), self.turn.copy()
        centre[fb] = y[: 2 * m].reshape(m, 2)
        turn[fb] = y[2 * m :]
        c, s = np.cos(turn[self.label]), np.sin(turn[self.label])
        o = self.offset
        rot = np.column_stack([c * o[:, 0] - s * o[:, 1], s * o[:, 0] + c * o[:, 1]])
        return centre[self.label] + rot, self.base_ang + turn[self.label]

    def rates(self, pos, f, t):
        """d(state)/dt from per-particle forces (N, 2) and torques (N,)."""
        fb = self.free()
        zt, zr = self.drags[:, 0], self.drags[:, 1]
        out_v, out_w = [], []
        for b in fb:
            k = self.label == b
            X = (zt[k, None] * pos[k]).sum(axis=0) / zt[k].sum()  # the centre of drag
            rel = pos[k] - X
            F = f[k].sum(axis=0)
            T = np.sum(t[k] + rel[:, 0] * f[k, 1] - rel[:, 1] * f[k, 0])
            out_v.append(F / zt[k].sum())
            out_w.append(T / np.sum(zr[k] + zt[k] * np.sum(rel**2, axis=1)))
        return np.concatenate([np.ravel(out_v), out_w]) if fb else np.zeros(0)

    def merge(self, y, what, pos, ang):
        """Join the bodies of a contact ("contact i j") or hold a body at the post ("post k")."""
        self.centre_from(y)
        kind, *who = what.split()
        if kind == "post":
            self.fixed[self.label[int(who[0])]] = True
            return
        i, j = (int(w) for w in who)
        bi, bj = self.label[i], self.label[j]
        new = min(bi, bj)
        members = (self.label == bi) | (self.label == bj)
        self.label[members] = new
        self.fixed[new] = self.fixed[bi] or self.fixed[bj]
        zt = self.drags[members, 0]
        X = (zt[:, None] * pos[members]).sum(axis=0) / zt.sum()
        self.centre[new] = X
        self.turn[new] = 0.0
        self.offset[members] = pos[members] - X
        self.base_ang[members] = ang[members]

    def centre_from(self, y):
        fb = self.free()
        m = len(fb)
        self.centre[fb] = y[: 2 * m].reshape(m, 2)
        self.turn[fb] = y[2 * m :]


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
    on_contact: str = "stop",
    skin: float | None = None,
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
    on_contact : {"stop", "merge"}
        At contact, stop the run, or join the two into a rigid body (a body touching the post
        is held there) and go on; ``Trajectory.merges`` lists them.
    skin : float, optional
        How far (m) a particle may move before the model's plan is made again (default half
        the smallest size; 0 compiles afresh at every evaluation).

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
    if on_contact not in ("stop", "merge"):
        raise SceneError(f'on_contact: expected "stop" or "merge"; got {on_contact!r}')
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
    skin = 0.5 * ell if skin is None else skin
    if isinstance(skin, bool) or not isinstance(skin, int | float) or not (math.isfinite(skin) and skin >= 0):
        raise SceneError(f"skin: expected a distance >= 0 (m); got {skin!r}")
    counter = {"n": 0, "compiles": 0}
    current = {"plan": None}
    unreachable = {"why": None}

    def model_at(pos, ang):
        moved = scene.moved(pos, ang)
        if current["plan"] is not None and skin > 0:
            try:
                return compile(moved, tol=tol, relative=relative, plan=current["plan"])
            except StalePlan:
                pass
        counter["compiles"] += 1
        try:
            model = compile(moved, tol=tol, relative=relative, skin=skin)
        except SceneError as why:
            if not str(why).startswith("tol:"):
                raise
            unreachable["why"] = str(why)
            raise _Limit("tol") from None
        current["plan"] = model.plan
        return model

    wall0 = time.perf_counter()

    class _Limit(Exception):
        pass

    class _Overlap(Exception):
        pass

    def rate_of(bodies):
        def rate(t, y):
            counter["n"] += 1
            if counter["n"] > max_steps:
                raise _Limit("steps")
            if time_limit is not None and time.perf_counter() - wall0 > time_limit:
                raise _Limit("time")
            pos, ang = bodies.particles(y)
            if _gaps(scene, pos, sizes, bodies.label, bodies.fixed)[0] <= 0:
                raise _Overlap
            model = model_at(pos, ang)
            f = model.forces()
            if force_ext is not None:
                f = f + np.asarray(force_ext(t, pos), dtype=float)
            return bodies.rates(pos, f, model.torques())

        def contact(t, y):
            return _gaps(scene, bodies.particles(y)[0], sizes, bodies.label, bodies.fixed)[0] - gap0

        contact.terminal = True
        contact.direction = -1
        return rate, contact

    if _gaps(scene, start, sizes)[0] - gap0 <= 0:
        raise SceneError(f"contact_gap: the particles start closer than it ({gap0:.3g} m)")

    def integrate(rt, bar):
        times = np.linspace(0.0, float(t_end), n_out)
        bodies = _Bodies(start, np.zeros(n), drags)
        rate, contact = rate_of(bodies)
        y = bodies.y()
        ts, ps, angs, stop, t_stop, merges = [0.0], [start.copy()], [np.zeros(n)], "end", float(t_end), []
        cap = math.inf
        for t0, t1 in itertools.pairwise(times):
            t = t0
            try:
                while t < t1 and stop == "end":
                    m = len(bodies.free())
                    atol = np.concatenate([np.full(2 * m, rt * ell), np.full(m, rt)])
                    # sub-steps short enough that no trial stage closes more than half the gap
                    gap = contact(t, y)
                    speed = float(np.max(np.abs(rate(t, y)[: 2 * m]))) + 1e-300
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
                        t_ev, y_ev = float(sol.t_events[0][0]), sol.y_events[0][0]
                        pos, ang = bodies.particles(y_ev)
                        what = _gaps(scene, pos, sizes, bodies.label, bodies.fixed)[1]
                        if on_contact == "stop":
                            t_stop, stop = t_ev, what
                            ts.append(t_ev)
                            ps.append(pos)
                            angs.append(ang)
                            break
                        merges.append((t_ev, what))
                        bodies.merge(y_ev, what, pos, ang)
                        t, y = t_ev, bodies.y()
                        if not bodies.free():
                            t_stop, stop = t_ev, "held"
                            ts.append(t_ev)
                            ps.append(pos)
                            angs.append(ang)
                        continue
                    t, y = t + dt, sol.y[:, -1]
            except _Limit as why:
                stop, t_stop = str(why), t
            if stop != "end":
                break
            if bar is not None:
                bar.update(1)
            pos, ang = bodies.particles(y)
            ts.append(t1)
            ps.append(pos)
            angs.append(ang)
        return np.array(ts), np.array(ps), np.array(angs), stop, t_stop, tuple(merges)

    show = sys.stderr.isatty() if progress is None else progress
    bar = None
    if show:
        from tqdm import tqdm

        bar = tqdm(total=n_out - 1, file=sys.stderr, desc="scene run", unit="interval")
    try:
        ts, positions, angles, stop, t_stop, merges = integrate(rtol, bar)
    finally:
        if bar is not None:
            bar.close()

    def energy_at(p, a):
        try:
            return model_at(p, a).energy()
        except _Limit:
            return math.nan  # the tolerance is out of reach there: the run stopped with "tol"

    energies = np.array([energy_at(p, a) for p, a in zip(positions, angles, strict=True)])
    err = None
    if error:
        ts2, p2, _, _, _, _ = integrate(min(rtol * 100, 1e-2), None)
        m = min(len(ts), len(ts2))
        err = float(np.max(np.abs(positions[:m] - p2[:m])))
    return Trajectory(
        ts,
        positions,
        angles,
        energies,
        stop,
        t_stop,
        counter["n"],
        err,
        merges,
        counter["compiles"],
        unreachable["why"],
    )
