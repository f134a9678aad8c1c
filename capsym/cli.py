"""The ``capsym`` command: check, list, errata, latex, codegen, bench, migrate, fit.

Exit codes, the same for every command: 0 success; 1 a failed check (a derivation step,
a stale generated file); 2 bad input or usage (an option out of range, a malformed or
unreadable file, a plot path in a missing folder), with a one-line message on stderr and
no traceback; 130 interrupted.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time

__all__ = ["EXIT_FAILED", "EXIT_USAGE", "UsageError", "main"]

EXIT_FAILED, EXIT_USAGE = 1, 2


class UsageError(ValueError):
    """Bad input or usage: reported in one line, exit code 2."""


class _Parser(argparse.ArgumentParser):
    """argparse with its usage errors in one line (it prints the usage and a message)."""

    def error(self, message):
        raise UsageError(f"{message} (see `{self.prog} --help`)")


def _number(kind, *, lo=-math.inf, hi=math.inf, lo_open=False):
    """An argparse type: a finite number of ``kind`` in the stated range."""

    def parse(text: str):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"not {'an integer' if kind is int else 'a number'}: {text!r}"
            ) from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"must be finite; got {text!r}")
        if value < lo or (lo_open and value == lo) or value > hi:
            low = f"{'>' if lo_open else '>='} {lo:g}" if lo > -math.inf else ""
            high = f"<= {hi:g}" if hi < math.inf else ""
            raise argparse.ArgumentTypeError(
                f"must be {' and '.join(x for x in (low, high) if x)}; got {text!r}"
            )
        return value

    parse.__name__ = kind.__name__  # argparse names the type in its messages
    return parse


_POSITIVE = _number(float, lo=0.0, lo_open=True)
_REAL = _number(float)


#: the figure formats matplotlib's Agg back end writes
_FORMATS = {
    "png",
    "pdf",
    "svg",
    "svgz",
    "eps",
    "ps",
    "jpg",
    "jpeg",
    "tif",
    "tiff",
    "webp",
    "gif",
    "pgf",
    "raw",
    "rgba",
}


def _plot_target(path: str | None) -> None:
    """Fail before any work if a figure could not be written there."""
    if path is None:
        return
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise UsageError(f"--plot: the folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise UsageError(f"--plot: the folder {folder} is not writable")
    if os.path.isdir(path):
        raise UsageError(f"--plot: {path} is a folder")
    extension = os.path.splitext(path)[1].lstrip(".").lower()
    if extension and extension not in _FORMATS:
        raise UsageError(
            f"--plot: unknown figure format {extension!r}; use one of {', '.join(sorted(_FORMATS))}"
        )


def _save(fig, path: str) -> None:
    try:
        fig.savefig(path, dpi=120)
    except (OSError, ValueError) as err:  # ValueError: an unknown file extension
        raise UsageError(f"--plot: cannot write {path}: {err}") from None


def _session(use_cache: bool):
    from capsym.engine import Session
    from capsym.engine.registry import default_cache_path

    return Session(default_cache_path() if use_cache else None)


def _derive_all(session, progress: bool, jobs: int = 1):
    """Derive every result, in up to ``jobs`` processes; returns (rows, failures), rows in
    registry order."""
    from capsym.engine import entries
    from capsym.engine.parallel import derive_many

    todo = entries()
    done = iter(range(1, len(todo) + 1))

    def show(key, seconds, error):
        if progress:
            status = "FAILED" if error is not None else f"ok ({seconds:.2f} s)"
            print(f"[{next(done):>3}/{len(todo)}] {key} ... {status}", file=sys.stderr, flush=True)

    seconds, failed = derive_many(session, [e.key for e in todo], jobs=jobs, progress=show)
    rows = [(session.outline(e.key), seconds[e.key]) for e in todo if e.key not in failed]
    failures = [(e, failed[e.key]) for e in todo if e.key in failed]
    return rows, failures


def _default_jobs() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on every platform
        return os.cpu_count() or 1


def _table(header: list[str], rows: list[list[str]]) -> str:
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows, strict=True)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join(
        [fmt.format(*header), fmt.format(*("-" * w for w in widths)), *(fmt.format(*r) for r in rows)]
    )


def _status(session, result) -> str:
    """proved, or what keeps the result from being proved."""
    if session.proved(result.key):
        return "yes"
    kinds = result.kinds
    parts = [
        f"{kinds[k]} {w}"
        for k, w in (("computed by SymPy", "computed"), ("numeric spot check", "numeric"))
        if k in kinds
    ]
    from capsym.engine.results import TIES

    if result.tie == "definition":
        parts.append("a definition (chosen, not derived)")
    elif result.tie not in TIES:
        parts.append("not a side of a checked step")
    if any(not session.proved(k) and session.outline(k).tie != "definition" for k in result.depends):
        parts.append("uses an unproved result")
    return "no: " + ", ".join(parts)


_READINGS = {
    "agrees": "agree with the transcription",
    "differs": "differ from it",
    "unmatched": "name symbols the transcription lacks",
    "unparsed": "could not be parsed",
}


def _check(args) -> int:
    from collections import Counter

    session = _session(not args.no_cache)
    start = time.perf_counter()
    rows, failures = _derive_all(session, progress=not args.json, jobs=args.jobs)
    session.save()
    if args.json:
        # the full results: the JSON shows their definitions, regions and premises' values
        print(json.dumps([_summary(session, session.derive(r.key), s) for r, s in rows], indent=2))
    else:
        header = ["result", "paper label", "verdict", "steps", "proved", "seconds"]
        body = [
            [r.key, r.label or "-", r.verdict.value, str(len(r.steps)), _status(session, r), f"{s:.2f}"]
            for r, s in rows
        ]
        print(_table(header, body))
        kinds = Counter()
        for r, _ in rows:
            kinds.update(r.kinds)
        from capsym.engine.results import TIES

        untied = sum(r.tie not in TIES for r, _ in rows)
        defined = sum(r.tie == "definition" for r, _ in rows)
        print(
            f"\n{len(rows)} results derived, {len(failures)} failed, "
            f"{sum(session.proved(r.key) for r, _ in rows)} proved, {defined} definitions, "
            f"{untied} not a side of a checked step, in {time.perf_counter() - start:.1f} s"
        )
        print("steps: " + ", ".join(f"{n} {k}" for k, n in kinds.most_common()))
        readings = Counter(r.reading for r, _ in rows if r.reading)
        derived_itself = (
            f"{sum(r.printed_is_derived for r, _ in rows)} transcriptions are the derived expression itself"
        )
        from capsym.engine.printed import NO_PARSER

        # read from the results (a recalled result was read when it was derived, by the
        # parser runtime its stamp records), without loading the parser
        if any(r.reading_detail == NO_PARSER for r, _ in rows):
            # without antlr every reading is "unparsed": say why rather than count them
            print(
                "printed forms not read: SymPy's LaTeX parser needs antlr4-python3-runtime 4.11 "
                f'(pip install "capsym[test]"); {derived_itself}'
            )
        else:
            print(
                "printed forms read by the LaTeX parser: "
                + ", ".join(f"{readings[k]} {w}" for k, w in _READINGS.items())
                + f"; {derived_itself}"
            )
        print(
            f"checks: {session.proofs} run now, {session.hits} from the cache, "
            f"{session.repeats} repeated in this run; {session.recalled} results recalled "
            "unchanged from the results cache"
        )
    for entry, message in failures:
        print(f"\nFAILED {entry.key}:\n{message}", file=sys.stderr)
    return 1 if failures else 0


def _summary(session, result, seconds: float) -> dict:
    return {
        "key": result.key,
        "title": result.title,
        "section": result.section,
        "subsection": result.subsection,
        "paper_label": result.label,
        "verdict": result.verdict.value,
        "steps": len(result.steps),
        "proved": session.proved(result.key),
        "kinds": result.kinds,
        "tie": result.tie,
        "printed_reading": None
        if result.reading is None
        else {"status": result.reading, "detail": result.reading_detail},
        "printed_is_derived": result.printed_is_derived,
        # premises, then the definitions it takes and those of the results it uses: what it
        # is proved relative to
        "premises": [s.rule for s in result.steps if s.check.value == "premise"]
        + [f"definition: {s.lhs} = {s.rhs} ({s.rule})" for s in result.definitions]
        + [
            f"definition ({k}): {session.derive(k).lhs} = {session.derive(k).rhs}"
            for k in result.depends
            if session.outline(k).tie == "definition"
        ],
        "definitions": [
            {"symbol": str(s.lhs), "value": str(s.rhs), "rule": s.rule} for s in result.definitions
        ],
        "by_result": [s.uses for s in result.steps if s.uses is not None],
        "regions": [
            {"region": str(case), "values": {str(k): str(v) for k, v in values}}
            for case, values in result.regions
        ],
        "uses": list(result.depends),
        "checks": sorted({s.check.value for s in result.steps}),
        # each exact integral's independent confirmation: the sample points and the difference
        "quadrature": [s.detail for s in result.steps if s.check.value == "exact integral"],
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
    rows, failures = _derive_all(session, progress=False, jobs=_default_jobs())
    session.save()
    errata = [session.derive(r.key) for r, _ in rows if r.verdict.is_erratum]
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
    # the caches of `capsym check`: a result whose sources are unchanged is recalled, not
    # derived again (each is keyed by its sources, so a recalled result is the derived one)
    session = _session(True)
    try:
        if args.check:
            stale = module.stale(session=session)
            for path in stale:
                print(f"stale: {path}", file=sys.stderr)
            if stale:
                print(f"{what} are stale; run `capsym {args.command}` and commit the result", file=sys.stderr)
            return 1 if stale else 0
        written = module.write(session=session) if hasattr(module, "write") else module.generate(session)
        for path in written:
            print(f"wrote {path}")
        return 0
    finally:
        session.save()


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
    p.add_argument("--a", type=_POSITIVE, default=5e-6, help="particle radius, m (default 5e-6)")
    p.add_argument("--gamma", type=_POSITIVE, default=0.05, help="interfacial tension, N/m (default 0.05)")
    p.add_argument("--mu", type=_POSITIVE, default=3e-3, help="viscosity, Pa s (default 3e-3, hexadecane)")
    p.add_argument(
        "--cd", type=_POSITIVE, default=None, help="drag coefficient (default: Lamb's disk, 16/3 (1 + ratio))"
    )
    p.add_argument(
        "--viscosity-ratio",
        type=_number(float, lo=0.0),
        default=0.3,
        help="other fluid's viscosity / mu (default 0.3)",
    )
    p.add_argument("--Rm", type=_POSITIVE, default=1e-4, help="post radius, m (default 1e-4)")
    p.add_argument(
        "--psi",
        type=_number(float, lo=-90.0, hi=90.0),
        default=16.5,
        help="slope angle at the post, degrees (default 16.5)",
    )
    p.add_argument("--lc", type=_POSITIVE, default=None, help="capillary length, m (default: the log host)")
    p.add_argument("--Rring", type=_POSITIVE, default=None, help="ring radius, m (needed with --lc)")
    p.add_argument("--Hm", type=_REAL, default=0.0, help="height at the post's edge, m (with --lc)")
    p.add_argument("--plot", metavar="PNG", help="write a figure to this file")


def _scene(args) -> dict:
    import math

    from capsym.migration import drag_coefficient

    if args.lc is not None and args.Rring is None:
        raise UsageError("--lc needs --Rring")
    if abs(args.psi) >= 90:
        raise UsageError(f"--psi must be strictly between -90 and 90 degrees; got {args.psi:g}")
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
    _plot_target(args.plot)
    times = np.linspace(0.0, args.time, args.points)
    rows = {}
    for closure in ("pinned", "paper"):
        path = trajectory(times, L0=args.L0, h=args.h, closure=closure, **scene)
        rows[closure] = path
        stop = "not reached" if path.t_stop is None else f"{path.t_stop:.4g} s"
        stall = "" if path.t_stall is None else f"; stalled at {path.t_stall:.4g} s, L = {path.L[-1]:.6g} m"
        print(
            f"# closure {closure}: contact with the post {stop}{stall}; integration error <= {path.error:.1e} m"
        )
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
        _save(fig, args.plot)
        print(f"# wrote {args.plot}")
    return 0


def _fit(args) -> int:
    from capsym.track import MAX_ROWS, MAX_WORK, infer, loglog_slope, read_track
    from capsym.units import to_kT

    scene = _scene(args)
    _plot_target(args.plot)
    limit = MAX_WORK // (args.boot + 1)
    why = f" with {args.boot} bootstrap replicates (at most {MAX_WORK:.0e} point-fits; lower --boot)"
    track = read_track(
        args.track, centre=(args.x0, args.y0), max_rows=limit, why=why if limit < MAX_ROWS else ""
    )
    fit = infer(track, boot=args.boot, **scene)
    slope = loglog_slope(track)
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
        _save(fig, args.plot)
        print(f"wrote {args.plot}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run a command; every error a user can cause ends in one line on stderr and exit 2."""
    command = "capsym"
    try:
        parser = _parser(_command(sys.argv[1:] if argv is None else argv))
        args = parser.parse_args(argv)
        command = f"capsym {args.command}"
        return args.run(args)
    except SystemExit as done:  # --help, --version: argparse's own, successful exits
        return done.code if isinstance(done.code, int) else 0
    except KeyboardInterrupt:
        print(f"{command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # the reader of our output went away (| head)
        sys.stderr.close()
        return 0
    except (ValueError, TypeError, OSError, RuntimeError, ArithmeticError, MemoryError, ImportError) as err:
        # ValueError includes the track's TrackError, UsageError and UnicodeDecodeError;
        # RuntimeError an integration or fit that failed on the data given
        message = " ".join(str(err).split()) or type(err).__name__
        if isinstance(err, OSError) and err.filename is not None:
            message = f"{err.filename}: {err.strerror or message}"
        print(f"{command}: {message}", file=sys.stderr)
        return EXIT_USAGE


def _command(argv: list[str]) -> str | None:
    """The command word of ``argv`` (the top level has no options that take a value)."""
    return next((a for a in argv if not a.startswith("-")), None)


#: commands whose parsers import more than the command itself needs (the scene group
#: imports the meniscus solver and SciPy, bench NumPy): added in full only when run or for
#: the whole parser (--help, the documentation), so that ``capsym check`` does not import them
_HEAVY = ("bench", "scene")


def _parser(command: str | None = None) -> argparse.ArgumentParser:
    """capsym's parser; with ``command`` (the one to be run), the other heavy commands are
    listed without their options."""
    full = command is None or command in _HEAVY or command not in _COMMANDS
    parser = _Parser(prog="capsym", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("check", help="re-derive every result and check every step")
    p.add_argument("--json", action="store_true", help="print a JSON list instead of the table")
    p.add_argument("--no-cache", action="store_true", help="re-prove every step (ignore the check cache)")
    p.add_argument(
        "--jobs",
        type=_number(int, lo=1),
        default=_default_jobs(),
        help="worker processes deriving results at once (default: one per core available)",
    )
    p.set_defaults(run=_check)
    sub.add_parser("list", help="list the registered results").set_defaults(run=_list)
    p = sub.add_parser("errata", help="every place where the printed form differs from the derivation")
    p.add_argument("--json", action="store_true")
    p.set_defaults(run=_errata)
    for name, run, what in (
        ("latex", _latex, "the derivations' LaTeX in derivations/ and the README's table"),
        ("codegen", _codegen, "the numeric modules in capsym/_generated/"),
    ):
        p = sub.add_parser(name, help=f"regenerate {what}")
        p.add_argument("--check", action="store_true", help="fail if the committed copy is stale")
        p.set_defaults(run=run)
    p = sub.add_parser("bench", help="speed against error")
    if full:
        from capsym.bench import TABLES

        p.add_argument("what", nargs="?", default="all", choices=["all", *TABLES])
    p.add_argument(
        "--points", type=_number(int, lo=1, hi=10**7), default=10**6, help="points for the numeric benchmark"
    )
    p.set_defaults(run=_bench)
    p = sub.add_parser("migrate", help="a particle's path towards a micropost, under both closures")
    _particle_args(p)
    p.add_argument("--L0", type=_POSITIVE, default=6e-4, help="starting distance from the post's centre, m")
    p.add_argument("--h", type=_POSITIVE, default=25e-9, help="quadrupole amplitude, m (default 25e-9)")
    p.add_argument("--time", type=_POSITIVE, default=600.0, help="duration, s (default 600)")
    p.add_argument(
        "--points", type=_number(int, lo=2, hi=10**5), default=61, help="output times, 2 to 1e5 (default 61)"
    )
    p.set_defaults(run=_migrate)
    p = sub.add_parser("fit", help="infer h_p from a tracked trajectory (CSV: t,L or t,x,y)")
    p.add_argument("track", help="CSV file with a header: t and L, or t, x and y")
    _particle_args(p)
    p.add_argument("--x0", type=_REAL, default=0.0, help="x of the post's centre (with x,y columns)")
    p.add_argument("--y0", type=_REAL, default=0.0, help="y of the post's centre")
    p.add_argument(
        "--boot",
        type=_number(int, lo=0, hi=10**4),
        default=100,
        help="bootstrap replicates for the uncertainty (0 to 1e4, default 100)",
    )
    p.set_defaults(run=_fit)
    if full:
        _scene_commands(sub)
    else:
        sub.add_parser("scene", help="model a scene file: explain, energy, run, sweep")
    return parser


#: every command of the parser
_COMMANDS = ("check", "list", "errata", "latex", "codegen", "bench", "migrate", "fit", "scene")


def _scene_commands(sub) -> None:
    from capsym.scene.cli import add_commands

    add_commands(sub)


if __name__ == "__main__":
    sys.exit(main())
