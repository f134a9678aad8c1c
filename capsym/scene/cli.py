"""``capsym scene explain|energy|run|sweep SCENE.toml``."""

from __future__ import annotations

import json
import sys

__all__ = ["add_commands"]


def _load(args):
    from capsym.scene.model import Scene

    return Scene.from_toml(args.scene)


def _compile(args):
    from capsym.scene.compile import compile

    scene = _load(args)
    tol = args.tol if args.tol is not None else scene.tol
    relative = scene.relative if args.absolute is None else not args.absolute
    return compile(scene, tol=tol, relative=relative)


def _explain(args):
    model = _compile(args)
    print(json.dumps(model.explain(as_dict=True), indent=1) if args.json else model.explain())
    return 0


def _energy(args):
    model = _compile(args)
    out = {
        "energy_J": model.energy(),
        "energy_kT": model.energy_kT(),
        "error_bound_J": model.error_bound,
        "forces_N": model.forces().tolist(),
        "torques_Nm": model.torques().tolist(),
    }
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(
            f"energy {out['energy_J']:.10e} J ({out['energy_kT']:.6g} kT), error bound {out['error_bound_J']:.2e} J"
        )
        for k, ((fx, fy), t) in enumerate(zip(out["forces_N"], out["torques_Nm"], strict=True)):
            print(f"particle {k}: force ({fx:.6e}, {fy:.6e}) N, torque {t:.6e} N m")
    return 0


def _run(args):
    from capsym.scene.dynamics import run

    scene = _load(args)
    path = run(
        scene,
        args.time,
        n_out=args.points,
        rtol=args.rtol,
        max_steps=args.max_steps,
        time_limit=args.time_limit,
        progress=None if not args.quiet else False,
        on_contact=args.on_contact,
        skin=args.skin,
    )
    if args.out:
        path.to_csv(args.out)
    if args.plot:
        path.plot(args.plot, scene)
    print(
        f"stopped: {path.stop} at t = {path.t_stop:.6g} s after {path.evaluations} evaluations"
        f" ({path.compiles} fresh compiles, {len(path.merges)} merges)"
    )
    if path.unreachable:
        print(path.unreachable)
    return 0


def _sweep(args):
    from capsym.scene.sweep import parse_set, plot, sweep, write

    sets = [parse_set(s) for s in args.set]
    rows = sweep(args.scene, sets, scheduler=args.scheduler, serial=args.serial)
    if args.plot:
        plot(rows, sets, args.plot)
    if args.out:
        write(rows, args.out)
    else:
        keys = list(rows[0])
        print(",".join(keys))
        for r in rows:
            print(",".join(str(r[k]) for k in keys))
    return 0


def _guarded(run):
    def wrapped(args):
        from capsym.scene.model import SceneError

        try:
            return run(args)
        except SceneError as err:
            print(f"capsym scene: error: {err}", file=sys.stderr)
            return 2

    return wrapped


def add_commands(sub) -> None:
    """Add the ``scene`` command group to capsym's argparse sub-parsers."""
    scene = sub.add_parser("scene", help="model a scene file: explain, energy, run, sweep")
    group = scene.add_subparsers(dest="scene_command", required=True)
    for name, run, text in (
        ("explain", _explain, "every choice of the compiled model"),
        ("energy", _energy, "energy, forces and torques with the error bound"),
    ):
        p = group.add_parser(name, help=text)
        p.add_argument("scene", help="the scene file (TOML)")
        p.add_argument("--tol", type=float, default=None, help="energy tolerance (default: the file's)")
        p.add_argument("--absolute", action="store_true", default=None, help="tol in J rather than relative")
        p.add_argument("--json", action="store_true", help="print JSON")
        p.set_defaults(run=_guarded(run))
    p = group.add_parser("run", help="overdamped trajectories until the end time or contact")
    p.add_argument("scene")
    p.add_argument("--time", type=float, default=60.0, help="end time, s (default 60)")
    p.add_argument("--points", type=int, default=61, help="output times (default 61)")
    p.add_argument("--rtol", type=float, default=1e-6, help="solve_ivp's relative tolerance")
    p.add_argument("--max-steps", type=int, default=100_000, help="limit on force evaluations")
    p.add_argument("--time-limit", type=float, default=None, help="wall-clock limit, s")
    p.add_argument("--out", help="trajectory CSV")
    p.add_argument("--plot", help="image of the paths")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument(
        "--on-contact", choices=("stop", "merge"), default="stop", help="at contact (default stop)"
    )
    p.add_argument(
        "--skin",
        type=float,
        default=None,
        help="m a particle moves before the plan is made again (default a/2)",
    )
    p.set_defaults(run=_guarded(_run))
    p = group.add_parser("sweep", help="a parameter grid, each point a Dask task")
    p.add_argument("scene")
    p.add_argument(
        "--set", action="append", required=True, metavar="KEY=START:STOP:N", help="a swept key (repeatable)"
    )
    p.add_argument(
        "--scheduler", help="address of an existing Dask scheduler (default: an embedded local cluster)"
    )
    p.add_argument("--serial", action="store_true", help="in this process, without Dask")
    p.add_argument("--out", help="results table: CSV, or Parquet for a .parquet name (default: print)")
    p.add_argument("--plot", help="image of the energy against the first swept key")
    p.set_defaults(run=_guarded(_sweep))
