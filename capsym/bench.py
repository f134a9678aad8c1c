"""``capsym bench``: speed against error, printed as Markdown tables.

Timings are the best of several repeats on this machine; errors are measured against
mpmath at 40 digits on the same float64 inputs.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np

__all__ = ["TABLES", "run"]


def _best(fn, repeat=5) -> float:
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def _table(header, rows) -> str:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def _timed(argv, env, cwd=None) -> tuple[float, float, str]:
    """Wall and CPU seconds of a child process (CPU: user + system of the child and its
    children), and its standard output."""
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    out = subprocess.run(argv, env=env, cwd=cwd, check=True, capture_output=True, text=True).stdout
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, out


#: the README's test command, less the cache provider (so that nothing is recalled from an
#: earlier run): every core, the tests of a group in one worker
TEST_COMMAND = ["-m", "pytest", "-q", "-n", "auto", "-p", "no:cacheprovider"]


def check_speed() -> str:
    """`capsym check` cold (empty caches, on every core, and in one process) and warm (caches
    filled), with the checks and results each recalled, and the test suite's time where
    capsym runs from a source checkout."""
    from pathlib import Path

    from capsym.cli import _default_jobs

    rows = []
    jobs = _default_jobs()
    runs = [[("cold", jobs), ("warm", jobs)]]  # each list in fresh caches, in turn
    if jobs > 1:
        runs.append([("cold, one process", 1)])
    for caches in runs:
        with tempfile.TemporaryDirectory() as cache:
            env = {**os.environ, "XDG_CACHE_HOME": cache}
            for label, n in caches:
                argv = [sys.executable, "-m", "capsym.cli", "check", "--jobs", str(n)]
                wall, cpu, out = _timed(argv, env)
                lines = out.strip().splitlines()
                summary = next((x for x in lines if " results derived, " in x), "")
                counts = next((x for x in lines if x.startswith("checks: ")), "")
                rows.append(
                    [
                        f"`capsym check --jobs {n}`, {label}",
                        f"{wall:.1f} s",
                        f"{cpu:.1f} s",
                        f"{summary} {counts}",
                    ]
                )
    root = Path(__file__).resolve().parents[1]
    if (root / "tests").is_dir() and (root / "pyproject.toml").exists():
        env = {**os.environ, "PYTHONPATH": str(root)}
        with tempfile.TemporaryDirectory() as cache:
            env["XDG_CACHE_HOME"] = cache  # nothing recalled from the user's caches
            wall, cpu, out = _timed([sys.executable, *TEST_COMMAND], env, cwd=root)
        last = out.strip().splitlines()[-1] if out.strip() else ""
        rows.append(
            ["`python -m pytest -n auto` (cold caches)", f"{wall:.1f} s", f"{cpu:.1f} s", last.strip("= ")]
        )
    else:
        rows.append(["`python -m pytest -n auto`", "-", "-", "no source checkout (tests/ not found)"])
    return _table(["run", "wall time", "CPU time", "what it did"], rows)


def import_speed() -> str:
    code = "import time; t = time.perf_counter(); import capsym.trapping; print(time.perf_counter() - t)"
    times = [
        float(subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout)
        for _ in range(5)
    ]
    return _table(
        ["import", "best of 5"],
        [["`import capsym.trapping` (numpy, no SymPy)", f"{min(times) * 1e3:.0f} ms"]],
    )


def _errors(fn, thetas) -> tuple[float, float]:
    """Max relative error over random angles, and over small angles."""
    import mpmath

    def ref(t):
        with mpmath.workdps(40):
            return float(-mpmath.pi * (1 - mpmath.cos(mpmath.mpf(float(t)))) ** 2)

    out = []
    for ts in thetas:
        got = np.asarray(fn(ts), dtype=float)
        exact = np.array([ref(t) for t in ts])
        out.append(float(np.max(np.abs(got - exact) / np.abs(exact))))
    return out[0], out[1]


def numeric_speed(points: int = 10**6) -> str:
    """The generated trapping energy against hand-written NumPy, lambdify and evalf."""
    import sympy as sp

    from capsym._generated.planar import trapping_from_liquid
    from capsym.engine import Session
    from capsym.sections import planar as P

    rng = np.random.default_rng(0)
    theta = rng.uniform(0, math.pi, points)
    a = np.ones(points)
    samples = (rng.uniform(1e-2, math.pi, 400), 10 ** rng.uniform(-8, -2, 400))

    # Every variant gets the same arguments: an array of radii, a scalar tension.
    def radii(t):
        return a[: np.size(t)].reshape(np.shape(t))

    def hand_stable(t):
        return -4 * np.pi * radii(t) ** 2 * 1.0 * np.sin(t / 2) ** 4

    def hand_naive(t):
        return -np.pi * radii(t) ** 2 * 1.0 * (1 - np.cos(t)) ** 2

    result = Session().derive("planar.trapping_from_liquid")
    printed_form = result.steps[-1].lhs  # the step before the half-angle rewrite
    naive_lambdified = sp.lambdify((P.A, P.theta0, P.GAMMA), printed_form, "numpy")
    rows = []
    for label, fn in (
        ("generated (`capsym._generated.planar`)", lambda t: trapping_from_liquid(radii(t), t, 1.0)),
        ("hand-written NumPy, same half-angle formula", hand_stable),
        ("hand-written NumPy, (1 - cos)^2 as printed", hand_naive),
        ("sympy.lambdify of the (1 - cos)^2 form", lambda t: naive_lambdified(radii(t), t, 1.0)),
    ):
        seconds = _best(lambda fn=fn: fn(theta))
        err, small = _errors(fn, samples)
        rows.append([label, f"{seconds / points * 1e9:.1f} ns", f"{err:.1e}", f"{small:.1e}"])
    subs = [{P.A: 1, P.theta0: float(t), P.GAMMA: 1} for t in theta[:200]]
    seconds = _best(lambda: [result.rhs.evalf(17, subs=s) for s in subs], repeat=1) / len(subs)

    def evalf(ts):
        return [float(result.rhs.evalf(17, subs={P.A: 1, P.theta0: float(t), P.GAMMA: 1})) for t in ts]

    err, small = _errors(evalf, samples)
    rows.append(
        ["SymPy `evalf` (17 digits) of the result", f"{seconds * 1e9:.0f} ns", f"{err:.1e}", f"{small:.1e}"]
    )
    header = [
        "trapping energy, 10^6 points",
        "time per point",
        "max rel. error, theta in [0.01, pi]",
        "max rel. error, theta in [1e-8, 1e-2]",
    ]
    return _table(header, rows)


def _cases(rng, n):
    """Each public numeric function with random arguments in its domain."""
    from capsym import curvature, pair, trapping

    u = rng.uniform
    return [
        (
            "trapping.trapping_energy",
            trapping.trapping_energy,
            (u(0.1, 10, n), u(0, math.pi, n), u(0.01, 0.1, n)),
            {},
        ),
        ("trapping.distortion_energy", trapping.distortion_energy, (u(-1, 1, n), u(0.01, 0.1, n)), {}),
        (
            "trapping.pinned_trapping_energy",
            trapping.pinned_trapping_energy,
            (u(0.5, 2, n), u(0, math.pi, n), u(0.01, 0.1, n), u(-0.05, 0.05, n)),
            {},
        ),
        (
            "curvature.curvature_energy",
            curvature.curvature_energy,
            (u(0, 0.1, n),),
            {"a": 1.0, "h": u(-0.05, 0.05, n), "alpha": u(0, 3, n)},
        ),
        (
            "curvature.curvature_torque",
            curvature.curvature_torque,
            (u(0, 0.1, n),),
            {"a": 1.0, "h": u(-0.05, 0.05, n), "alpha": u(0, 3, n)},
        ),
        (
            "pair.reflections_energy",
            pair.reflections_energy,
            (u(2.5, 100, n),),
            {"a": 1.0, "h1": u(-0.1, 0.1, n), "h2": u(-0.1, 0.1, n), "alpha1": u(0, 3, n)},
        ),
    ]


def functions_table(points: int = 10**6, checked: int = 200) -> str:
    """Every public numeric function: time per point in float64, and its largest relative
    error against its own mpmath path at 40 digits on ``checked`` random points."""
    rng = np.random.default_rng(0)
    rows = []
    for (name, fn, args, kwargs), (_, _, small_args, small_kwargs) in zip(
        _cases(rng, points), _cases(np.random.default_rng(1), checked), strict=True
    ):
        seconds = _best(lambda fn=fn, args=args, kwargs=kwargs: fn(*args, **kwargs), repeat=3)
        fast = np.asarray(fn(*small_args, **small_kwargs), dtype=float)
        slow = np.asarray(fn(*small_args, **small_kwargs, dps=40), dtype=object)
        exact = np.array([float(v) for v in slow.ravel()]).reshape(fast.shape)
        scale = np.maximum(np.abs(exact), 1e-300)
        rows.append(
            [
                f"`capsym.{name}`",
                f"{seconds / points * 1e9:.0f} ns",
                f"{np.max(np.abs(fast - exact) / scale):.1e}",
            ]
        )
    return _table(
        ["function (10^6 points, validation included)", "time per point", "max rel. error vs mpmath"], rows
    )


def greens_table(points: int = 10**5) -> str:
    """The annulus Green's function: remainder terms against error and time (split form and the
    printed series truncated); the particle solver: singularities N against error and time."""
    from capsym.greens import _largest_ratio, annulus_green, green_terms, particle_near_post

    Rm, Rring = 1.0, 5.0
    rng = np.random.default_rng(0)
    L, Lp = rng.uniform(Rm, Rring, (2, points))
    theta = rng.uniform(-np.pi, np.pi, points)
    exact = annulus_green(L, theta, Lp, 0.0, Rm=Rm, Rring=Rring, terms=200)
    less, greater = np.minimum(L, Lp), np.maximum(L, Lp)
    rho = Rring / Rm

    def printed(terms):  # the mode series as printed (primes restored), no closed forms
        out = np.log(less / Rm) * np.log(Rring / greater) / (2 * np.pi * np.log(rho))
        for n in range(1, terms + 1):
            ratios = (
                less / greater,
                less * greater / Rring**2,
                Rm**2 / (less * greater),
                Rm**2 * greater / (Rring**2 * less),
            )
            c = (ratios[0] ** n - ratios[1] ** n - ratios[2] ** n + ratios[3] ** n) / (1 - rho ** (-2 * n))
            out = out + c * np.cos(n * theta) / (2 * np.pi * n)
        return out

    rows, errors = [], []
    for terms in (0, 2, 4, 8, 16, 32):
        seconds = _best(
            lambda t=terms: annulus_green(L, theta, Lp, 0.0, Rm=Rm, Rring=Rring, terms=t), repeat=3
        )
        err = float(np.max(np.abs(annulus_green(L, theta, Lp, 0.0, Rm=Rm, Rring=Rring, terms=terms) - exact)))
        raw = float(np.max(np.abs(printed(terms) - exact)))
        errors.append(err)
        rows.append([str(terms), f"{err:.1e}", f"{raw:.1e}", f"{seconds / points * 1e9:.0f} ns"])
    rate = np.polyfit([0, 2, 4, 8], np.log(np.maximum(errors[:4], 1e-300)), 1)[0]
    rule = green_terms(_largest_ratio(less, greater, Rm, Rring), 1e-15, Rm, Rring)
    first = _table(
        [
            f"G, Rring/Rm = {rho:g}, {points} random pairs: terms",
            "max error, logs summed",
            "max error, printed series",
            "time per pair",
        ],
        rows,
    )
    first += (
        f"\n\nError of the split form falls as exp({rate:.2f} n) (bound: (Rm/Rring)^n = exp({-math.log(rho):.2f} n)); "
        f"the tolerance rule picks {rule} terms for 1e-15."
    )
    base = {"Rm": 1.0, "Rring": 20.0, "a": 0.1, "h_qp": 1e-3, "psi": 0.2}
    blocks = [first]
    for label, L0 in (("L0 = 3 (gap 19 a)", 3.0), ("L0 = 1.11 (gap a/10)", 1.11)):
        reference = particle_near_post(**base, L0=L0, N=513)
        r = np.linspace(base["a"], 3 * base["a"], 12)
        phi = np.linspace(0, 2 * np.pi, 12)
        X, Y = L0 + r[:, None] * np.cos(phi), r[:, None] * np.sin(phi)
        Lq, Tq = np.hypot(X, Y), np.arctan2(Y, X)
        want = reference.height(Lq, Tq, fill=np.nan)
        rows = []
        for N in (9, 17, 33, 65, 129, 257):
            seconds = _best(lambda N=N, L0=L0: particle_near_post(**base, L0=L0, N=N), repeat=1)
            s = particle_near_post(**base, L0=L0, N=N)
            err = float(np.nanmax(np.abs(s.height(Lq, Tq, fill=np.nan) - want)))
            rows.append(
                [
                    str(N),
                    f"{err / 1e-3:.1e}",
                    f"{s.error / 1e-3:.1e}",
                    f"{abs(s.energy / reference.energy - 1):.1e}",
                    f"{seconds * 1e3:.0f} ms",
                ]
            )
        chosen = particle_near_post(**base, L0=L0, tol=1e-10)
        blocks.append(
            _table(
                [
                    f"solver, {label}: N",
                    "height error / h_qp",
                    "error bound / h_qp",
                    "energy rel. error",
                    "time (two solves)",
                ],
                rows,
            )
            + f"\n\nWith tol = 1e-10 the adaptive rule picks N = {chosen.N} (bound {chosen.error / 1e-3:.1e} h_qp)."
        )
    return "\n\n".join(blocks)


def pair_table(points: int = 10**4, figure: str | None = "capsym-bench-pair.png") -> str:
    """The exact pair solver: modes, error against mpmath, time per call, by gap and method."""
    from capsym import bipolar, pair

    kw = {"a": 1.0, "h1": 1.0, "h2": 0.7, "alpha1": 0.3, "alpha2": 0.2}
    rows, curves = [], {}
    for gap in (1e-3, 1e-2, 0.1, 1.0, 3.0, 6.0, 10.0, 100.0, 1e3):
        r12 = 2.0 + gap
        for method in ("free", "paper", "reflections"):
            e, err = pair.energy(r12, method=method, error=True, **kw)
            ref = bipolar.interaction_mp(r12, 1, 1.0, 0.7, 0.3, 0.2, free=method != "paper", dps=40)
            actual = abs(e - float(ref)) / abs(float(ref))
            seconds = _best(lambda r12=r12, method=method: pair.energy(r12, method=method, **kw), repeat=200)
            modes = "series" if method == "reflections" else str(pair.solve(r12, method=method, **kw).modes)
            if method == "free" and modes == "0":
                modes = "far series"
            rows.append(
                [
                    f"{gap:g}",
                    method,
                    modes,
                    f"{actual:.1e}",
                    f"{float(err) / abs(float(ref)):.1e}",
                    f"{seconds * 1e6:.0f}",
                ]
            )
            curves.setdefault(method, []).append((gap, actual, seconds))
    r12 = 2 + np.geomspace(1e-3, 1e3, points)
    vector = _best(lambda: pair.energy(r12, **kw), repeat=5)
    table = _table(
        [
            "gap (r12-2a)/a",
            "method",
            "modes",
            "error vs mpmath (rel.)",
            "estimate (rel.)",
            "us per scalar call",
        ],
        rows,
    )
    note = (
        f"\n\n{points} separations (gaps 1e-3 to 1e3, free) in one vectorised call: {vector * 1e3:.1f} ms. "
        "Errors of 'reflections' are those of the far-field approximation against the free exact solution."
    )
    if figure:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.5))
        for method, values in curves.items():
            gaps, errors, times = zip(*values, strict=True)
            left.loglog(gaps, np.maximum(errors, 1e-17), "o-", label=method)
            right.semilogx(gaps, np.array(times) * 1e6, "o-", label=method)
        left.set(xlabel="gap (r12 - 2a)/a", ylabel="relative error vs mpmath")
        right.set(xlabel="gap (r12 - 2a)/a", ylabel="time per scalar call (us)")
        left.legend()
        fig.tight_layout()
        fig.savefig(figure, dpi=120)
        plt.close(fig)
        note += f" Figure: {figure}."
    return table + note


def asymptotics_table(points: int = 10**5) -> str:
    """The composite near a micropost, orders 0, 1, 2: speed against error, for a particle at
    three and at six post radii (reference: multipole collocation with the post pinned)."""
    import numpy as np

    from capsym.asymptotics import SCENE, composite_error_table
    from capsym.greens import particle_near_post

    points = min(points, 10**5)
    tables = [composite_error_table(scene={**SCENE, "L0": L0}, points=points) for L0 in (3.0, 6.0)]
    # the boundary-integral solution (ring at 100 R_m) as the exact reference
    keys = ("a", "h_qp", "L0", "Rm", "psi", "Hm", "alpha")
    for L0 in (3.0, 6.0):
        scene = {**SCENE, "L0": L0}
        sol = particle_near_post(Rring=100 * scene["Rm"], **{k: scene[k] for k in keys if k in scene})

        def reference(x, y, sol=sol):
            return sol.height(np.hypot(x, y), np.arctan2(y, x))

        tables.append(
            f"Reference: boundary-integral solution, ring at 100 R_m, L0 = {L0:g} R_m (error bound "
            f"{sol.error:.1e}):\n\n" + composite_error_table(reference, scene=scene, points=points)
        )
    return "\n\n".join(tables)


def electrostatics_table(points: int = 10**6, checked: int = 200) -> str:
    """`capsym.electrostatics.energy` by both methods: time per point, and the largest error
    against mpmath at 40 digits relative to the size of the terms (|q_p|^2 + |psi_0 a^2 q_p| + (psi_0 a^2)^2)."""
    from capsym.electrostatics import METHODS, energy

    rows = []
    for method in METHODS:
        for label, radius in (("R = 3a", 3.0), ("R = inf", math.inf)):
            rng = np.random.default_rng(0)
            args = {
                "a": rng.uniform(0.5, 2, points),
                "psi0": rng.uniform(-1, 1, points),
                "qp": rng.uniform(-1, 1, points),
            }
            seconds = _best(
                lambda args=args, radius=radius, method=method: energy(
                    "charged", **args, R=radius * args["a"], method=method
                ),
                repeat=3,
            )
            small = {k: v[:checked] for k, v in args.items()}
            fast = energy("charged", **small, R=radius * small["a"], method=method)
            slow = energy("charged", **small, R=radius * small["a"], method=method, dps=40)
            s = small["psi0"] * small["a"] ** 2
            scale = 2 * np.pi * (small["qp"] ** 2 + np.abs(s * small["qp"]) + s**2)
            error = np.max(np.abs(fast - np.array(slow, dtype=float)) / scale)
            rows.append(
                [f"`energy`, method={method!r}, {label}", f"{seconds / points * 1e9:.0f} ns", f"{error:.1e}"]
            )
    return _table(
        ["electrostatic energy (10^6 points)", "time per point", "max error / term size vs mpmath"], rows
    )


def migration_table(points: int = 10**6, seeds: int = 10) -> str:
    """h_p recovered from synthetic noisy tracks (200 points, 5 um disk, 100 um post) under each
    closure, against the noise; and the exact host's speed and error against mpmath."""
    from capsym import micropost, migration
    from capsym.track import Track, infer

    kw = {"a": 5e-6, "gamma": 0.05, "mu": 3e-3, "Cd": 10.0, "Rm": 1e-4, "psi": 0.28}
    h = 25e-9
    rows = []
    for closure in ("paper", "pinned"):
        path = migration.trajectory(np.linspace(0, 300, 200), L0=6e-4, h=h, closure=closure, **kw)
        for noise in (0.0, 0.3e-6, 1e-6, 3e-6):
            rng = np.random.default_rng(0)
            got, errs = [], []
            for _ in range(seeds):
                fit = infer(Track(path.t, path.L + rng.normal(0, noise, path.L.size)), boot=30, **kw)
                value, err = (
                    (fit.h_paper, fit.h_paper_err) if closure == "paper" else (fit.h_pinned, fit.h_pinned_err)
                )
                got.append(value / h - 1)
                errs.append(err / h)
            rows.append(
                [
                    closure,
                    f"{noise * 1e6:.1f} um",
                    f"{np.mean(got):+.2%}",
                    f"{np.std(got):.2%}",
                    f"{np.nanmean(errs):.2%}",
                ]
            )
    recovery = _table(
        ["track made with", "position noise", "mean error of h_p", "spread", "reported +-"], rows
    )
    import mpmath

    L = np.geomspace(1.0, 4000.0, points)
    host = {"Rm": 1.0, "psi": 0.3, "Hm": 3.0, "Rring": 4000.0, "lc": 1000.0}
    seconds = _best(lambda: micropost.deviatoric_curvature(L, **host), repeat=3)
    sample = L[:: max(1, points // 200)]
    fast = micropost.deviatoric_curvature(sample, **host)
    slow = micropost.deviatoric_curvature(sample, **host, dps=40)
    worst = max(abs(float(mpmath.mpf(f) / s - 1)) for f, s in zip(fast, slow, strict=True))
    speed = _table(
        ["exact host, deviatoric curvature", "time per point", "max rel. error vs mpmath (40 digits)"],
        [[f"{points} points, Rring/lc = 4", f"{seconds / points * 1e9:.0f} ns", f"{worst:.1e}"]],
    )
    return recovery + "\n\n" + speed


def elongated_table(points: int = 10**5) -> str:
    """Elliptic-quadrupole pairs: the series against the collocation and mpmath, and speed."""
    from capsym import elongated, pair

    rows = []
    for alpha1, alpha2 in ((0.0, 0.0), (0.3, 1.1)):
        kw = {"a": 2.0, "b": 1.0, "H1": 0.1, "H2": 0.07, "alpha1": alpha1, "alpha2": alpha2}
        for ratio in (3.0, 4.0, 6.0, 10.0, 20.0, 100.0):
            r12 = ratio * kw["a"]
            start = time.perf_counter()
            ref, ref_err = elongated.collocation_energy(r12, **kw)
            coll_time = time.perf_counter() - start
            e, est = elongated.pair_energy(r12, error=True, **kw)
            mp = float(elongated.pair_energy(r12, dps=40, **kw))
            lead = pair.reflections_energy(r12, a=1.5, h1=0.1, h2=0.07, alpha1=alpha1, alpha2=alpha2)
            seconds = _best(lambda r12=r12, kw=kw: elongated.pair_energy(r12, **kw), repeat=200)
            rows.append(
                [
                    f"{alpha1:g}, {alpha2:g}",
                    f"{ratio:g}",
                    f"{abs(e - ref) / abs(ref):.1e}",
                    f"{est / abs(ref):.1e}",
                    f"{abs(lead - ref) / abs(ref):.1e}",
                    f"{abs(e - mp) / abs(mp):.1e}",
                    f"{seconds * 1e6:.0f}",
                    f"{ref_err / abs(ref):.0e}, {coll_time * 1e3:.0f} ms",
                ]
            )
    r12 = np.geomspace(4.5, 1e3, points)
    vector = _best(lambda: elongated.pair_energy(r12, a=2.0, b=1.0, H1=0.1, H2=0.07, alpha1=0.3, alpha2=1.1))
    table = _table(
        [
            "alpha1, alpha2",
            "r12/a",
            "series vs collocation (rel.)",
            "estimate (rel.)",
            "-12 pi gamma a_eff^4 ... alone (rel.)",
            "float vs mpmath (rel.)",
            "us per scalar call",
            "collocation: change from half the modes, time",
        ],
        rows,
    )
    return table + (
        f"\n\na = 2, b = 1, H1 = 0.1, H2 = 0.07; {points} separations in one vectorised call: "
        f"{vector * 1e3:.1f} ms. The series is exact through r12^-8; its error is O(r12^-10). At r12 = 100a "
        "the interaction is ~1e-8 of the total energy, and the collocation's rounding, not the series, "
        "sets the difference."
    )


#: name -> table(points), in the order ``capsym bench`` prints them
TABLES = {
    "check": lambda points: check_speed(),
    "import": lambda points: import_speed(),
    "numeric": numeric_speed,
    "functions": functions_table,
    "greens": greens_table,
    "pair": lambda points: pair_table(min(points, 10**4)),
    "asymptotics": asymptotics_table,
    "electrostatics": electrostatics_table,
    "migration": migration_table,
    "elongated": elongated_table,
    "meniscus": lambda points: __import__("capsym.meniscus.benchmark", fromlist=["x"]).meniscus_table(points),
    "repulsion": lambda points: __import__("capsym.repulsion").repulsion.bench(min(points, 10**5)),
    "scene": lambda points: __import__("capsym.scene.benchmark", fromlist=["x"]).scene_table(),
}


def run(what: str = "all", points: int = 10**6) -> None:
    for name, table in TABLES.items():
        if what in ("all", name):
            print(table(points), end="\n\n", flush=True)
