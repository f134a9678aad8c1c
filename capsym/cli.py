"""The ``capsym`` command: check, list, errata, latex, codegen, bench."""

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
    args = parser.parse_args(argv)
    return args.run(args)


if __name__ == "__main__":
    sys.exit(main())
