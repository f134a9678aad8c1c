"""The ``capsym`` command: check, list, errata, latex, codegen, bench, migrate, fit."""

from __future__ import annotations

import argparse
import json
import sys
import time

__all__ = ["main"]


def _session(use_cache: bool):
    from capsym.engine import Session
    from capsym.engine.registry import default_cache_path

    return Session(default_cache_path() if use_cache else None)


def _derive_all(session, progress: bool):
    """Derive every result; returns (rows, failures), rows in registry order."""
    from capsym.engine import entries
    from capsym.engine.derivation import StepError, VerdictError

    todo = entries()
    rows, failures = [], []
    for i, entry in enumerate(todo, 1):
        if progress:
            print(f"[{i:>3}/{len(todo)}] {entry.key} ...", end=" ", file=sys.stderr, flush=True)
        start = time.perf_counter()
        try:
            result = session.derive(entry.key)
        except (StepError, VerdictError) as err:
            failures.append((entry, str(err)))
            if progress:
                print("FAILED", file=sys.stderr, flush=True)
            continue
        seconds = time.perf_counter() - start
        rows.append((result, seconds))
        if progress:
            print(f"ok ({seconds:.2f} s)", file=sys.stderr, flush=True)
    return rows, failures


def _table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows, strict=True)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join(
        [fmt.format(*header), fmt.format(*("-" * w for w in widths)), *(fmt.format(*r) for r in rows)]
    )


def _check(args) -> int:
    session = _session(not args.no_cache)
    start = time.perf_counter()
    rows, failures = _derive_all(session, progress=not args.json)
    session.save()
    if args.json:
        print(json.dumps([_summary(r, s) for r, s in rows], indent=2))
    else:
        header = ["result", "paper label", "verdict", "steps", "proved", "seconds"]
        body = [
            [
                r.key,
                r.label or "-",
                r.verdict.value,
                str(len(r.steps)),
                "yes" if r.proved else "numeric",
                f"{s:.2f}",
            ]
            for r, s in rows
        ]
        print(_table(header, body))
        print(
            f"\n{len(rows)} results derived, {len(failures)} failed, in {time.perf_counter() - start:.1f} s"
        )
    for entry, message in failures:
        print(f"\nFAILED {entry.key}:\n{message}", file=sys.stderr)
    return 1 if failures else 0


def _summary(result, seconds: float) -> dict:
    return {
        "key": result.key,
        "title": result.title,
        "section": result.section,
        "subsection": result.subsection,
        "paper_label": result.label,
        "verdict": result.verdict.value,
        "steps": len(result.steps),
        "proved": result.proved,
        "checks": sorted({s.check.value for s in result.steps}),
        "seconds": round(seconds, 4),
    }


def _list(args) -> int:
    from capsym.engine import entries

    print(
        _table(
            ["result", "paper label", "section", "title"],
            [[e.key, e.label or "-", e.section, e.title] for e in entries()],
        )
    )
    return 0


def _errata(args) -> int:
    import sympy as sp

    session = _session(True)
    rows, failures = _derive_all(session, progress=False)
    session.save()
    errata = [r for r, _ in rows if r.verdict.is_erratum]
    if args.json:
        out = [
            {
                "key": r.key,
                "section": r.section,
                "paper_label": r.label,
                "printed": r.printed_tex,
                "derived": f"{sp.latex(r.lhs)} = {sp.latex(r.rhs)}",
                "verdict": r.verdict.value,
                "reason": r.reason,
            }
            for r in errata
        ]
        print(json.dumps(out, indent=2))
    else:
        for r in errata:
            print(f"{r.key} ({r.label or 'unlabelled'}): {r.verdict.value}")
            print(f"  printed: {r.printed_tex}")
            print(f"  derived: {sp.sstr(r.lhs)} = {sp.sstr(r.rhs)}")
            print(f"  reason:  {r.reason}\n")
    return 1 if failures else 0


def _generated(args, module, what: str) -> int:
    if args.check:
        stale = module.stale()
        for path in stale:
            print(f"stale: {path}", file=sys.stderr)
        if stale:
            print(f"{what} are stale; run `capsym {args.command}` and commit the result", file=sys.stderr)
        return 1 if stale else 0
    for path in module.write() if hasattr(module, "write") else module.generate():
        print(f"wrote {path}")
    return 0


def _latex(args) -> int:
    from capsym import latex

    return _generated(args, latex, "derivations/")


def _codegen(args) -> int:
    from capsym import codegen

    return _generated(args, codegen, "the generated numeric modules")


def _bench(args) -> int:
    from capsym import bench

    bench.run(args.what, points=args.points)
    return 0


def _particle_args(p) -> None:
    """Options shared by ``migrate`` and ``fit``: SI units throughout."""
    p.add_argument("--a", type=float, default=5e-6, help="particle radius, m (default 5e-6)")
    p.add_argument("--gamma", type=float, default=0.05, help="interfacial tension, N/m (default 0.05)")
    p.add_argument("--mu", type=float, default=3e-3, help="viscosity, Pa s (default 3e-3, hexadecane)")
    p.add_argument(
        "--cd", type=float, default=None, help="drag coefficient (default: Lamb's disk, 16/3 (1 + ratio))"
    )
    p.add_argument(
        "--viscosity-ratio", type=float, default=0.3, help="other fluid's viscosity / mu (default 0.3)"
    )
    p.add_argument("--Rm", type=float, default=1e-4, help="post radius, m (default 1e-4)")
    p.add_argument("--psi", type=float, default=16.5, help="slope angle at the post, degrees (default 16.5)")
    p.add_argument("--lc", type=float, default=None, help="capillary length, m (default: the log host)")
    p.add_argument("--Rring", type=float, default=None, help="ring radius, m (needed with --lc)")
    p.add_argument("--Hm", type=float, default=0.0, help="height at the post's edge, m (with --lc)")
    p.add_argument("--plot", metavar="PNG", help="write a figure to this file")


def _scene(args) -> dict:
    import math

    from capsym.migration import drag_coefficient

    if args.lc is not None and args.Rring is None:
        raise SystemExit("capsym: --lc needs --Rring")
    cd = args.cd if args.cd is not None else drag_coefficient("disk", viscosity_ratio=args.viscosity_ratio)
    return {
        "a": args.a,
        "gamma": args.gamma,
        "mu": args.mu,
        "Cd": cd,
        "Rm": args.Rm,
        "psi": math.radians(args.psi),
        "Hm": args.Hm,
        "Rring": args.Rring if args.Rring is not None else math.inf,
        "lc": args.lc if args.lc is not None else math.inf,
    }


def _migrate(args) -> int:
    import numpy as np

    from capsym.migration import trajectory

    scene = _scene(args)
    times = np.linspace(0.0, args.time, args.points)
    rows = {}
    for closure in ("pinned", "paper"):
        try:
            path = trajectory(times, L0=args.L0, h=args.h, closure=closure, **scene)
        except ValueError as err:
            raise SystemExit(f"capsym migrate: {err}") from None
        rows[closure] = path
        stop = "not reached" if path.t_stop is None else f"{path.t_stop:.4g} s"
        print(f"# closure {closure}: contact with the post {stop}; integration error <= {path.error:.1e} m")
    print("t_s,L_pinned_m,L_paper_m")
    n = min(rows["pinned"].t.size, rows["paper"].t.size)
    for i in range(n):
        print(f"{rows['pinned'].t[i]:.6g},{rows['pinned'].L[i]:.6g},{rows['paper'].L[i]:.6g}")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 3.5))
        for closure, path in rows.items():
            ax.plot(path.t, path.L * 1e6, label=f"{closure} closure")
        ax.set(xlabel="t (s)", ylabel="L (um)", title="migration towards the post")
        ax.legend()
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"# wrote {args.plot}")
    return 0


def _fit(args) -> int:
    from capsym.track import TrackError, infer, loglog_slope, read_track
    from capsym.units import to_kT

    scene = _scene(args)
    try:
        track = read_track(args.track, centre=(args.x0, args.y0))
    except (OSError, TrackError) as err:
        print(f"capsym fit: {err}", file=sys.stderr)
        return 2
    try:
        fit = infer(track, boot=args.boot, **scene)
        slope = loglog_slope(track)
    except (ValueError, RuntimeError) as err:
        print(f"capsym fit: {err}", file=sys.stderr)
        return 2
    print(f"{track.source}: {track.t.size} points, L from {track.L[0]:.4g} to {track.L[-1]:.4g} m")
    print(fit.summary())
    print(f"energy dissipated along the path: {to_kT(fit.W[-1]):.3g} kT")
    print(f"log-log slope against t_c - t: {slope.n:.4f} +- {slope.n_err:.4f} (the paper's law: 0.25)")
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.5))
        left.plot(fit.X, to_kT(fit.W), ".", label="track")
        left.set(xlabel="dc0(L) - dc0(L0) (1/m)", ylabel="energy dissipated (kT)")
        right.loglog(slope.tc - track.t, track.L, ".")
        right.set(xlabel="t_c - t (s)", ylabel="L (m)", title=f"slope {slope.n:.3f}")
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"wrote {args.plot}")
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="capsym", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("check", help="re-derive every result and check every step")
    p.add_argument("--json", action="store_true", help="print a JSON list instead of the table")
    p.add_argument("--no-cache", action="store_true", help="re-prove every step (ignore the check cache)")
    p.set_defaults(run=_check)
    sub.add_parser("list", help="list the registered results").set_defaults(run=_list)
    p = sub.add_parser("errata", help="every place where the printed form differs from the derivation")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=_errata)
    for name, run, what in (
        ("latex", _latex, "derivations/*.tex"),
        ("codegen", _codegen, "capsym/_generated/*.py"),
    ):
        p = sub.add_parser(name, help=f"regenerate {what}")
        p.add_argument("--check", action="store_true", help="fail if the committed copy is stale")
        p.set_defaults(run=run)
    from capsym.bench import TABLES

    p = sub.add_parser("bench", help="speed against error")
    p.add_argument("what", nargs="?", default="all", choices=["all", *TABLES])
    p.add_argument("--points", type=int, default=10**6, help="points for the numeric benchmark")
    p.set_defaults(run=_bench)
    p = sub.add_parser("migrate", help="a particle's path towards a micropost, under both closures")
    _particle_args(p)
    p.add_argument("--L0", type=float, default=6e-4, help="starting distance from the post's centre, m")
    p.add_argument("--h", type=float, default=25e-9, help="quadrupole amplitude, m (default 25e-9)")
    p.add_argument("--time", type=float, default=600.0, help="duration, s (default 600)")
    p.add_argument("--points", type=int, default=61, help="output times (default 61)")
    p.set_defaults(run=_migrate)
    p = sub.add_parser("fit", help="infer h_p from a tracked trajectory (CSV: t,L or t,x,y)")
    p.add_argument("track", help="CSV file with a header: t and L, or t, x and y")
    _particle_args(p)
    p.add_argument("--x0", type=float, default=0.0, help="x of the post's centre (with x,y columns)")
    p.add_argument("--y0", type=float, default=0.0, help="y of the post's centre")
    p.add_argument("--boot", type=int, default=100, help="bootstrap replicates for the uncertainty")
    p.set_defaults(run=_fit)
    _scene_commands(sub)
    args = parser.parse_args(argv)
    return args.run(args)


def _scene_commands(sub) -> None:
    from capsym.scene.cli import add_commands

    add_commands(sub)


if __name__ == "__main__":
    sys.exit(main())
