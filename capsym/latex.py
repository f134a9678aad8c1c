"""Write the derivations as LaTeX: one file per paper section, the errata, a master file.

The output depends only on the results (SymPy's printer is deterministic), so a fresh
``capsym latex`` reproduces the committed ``derivations/`` byte for byte.
"""

from __future__ import annotations

import re
from pathlib import Path

from sympy.printing.latex import LatexPrinter

from capsym.engine import Check, Result, Session, Verdict, entries
from capsym.engine.results import TIES
from capsym.sections import PAPER

__all__ = [
    "CHECK_WORDS",
    "DERIVATIONS",
    "README",
    "math",
    "prose",
    "regions",
    "relation",
    "render",
    "stale",
    "standing",
    "steps",
    "write",
]


def _root() -> Path:
    """The repository of an editable install, else the working directory."""
    here = Path(__file__).resolve().parents[1]
    return here if (here / "pyproject.toml").exists() else Path.cwd()


DERIVATIONS = _root() / "derivations"
README = _root() / "README.md"
_START, _END = "<!-- results:start (capsym latex) -->", "<!-- results:end -->"

_PREAMBLE = r"""\documentclass[11pt]{article}
\usepackage[margin=2cm]{geometry}
\usepackage{amsmath,amssymb}
\allowdisplaybreaks
\setlength{\parindent}{0pt}
\title{capsym: the review's results, derived and checked}
\date{}
\begin{document}
\maketitle
Every step below was checked by SymPy when this file was generated: as a symbolic
identity, an identity once a result it uses is substituted (by result), an exact integral,
a series to the stated order, or (marked as such, never a proof) a numeric spot check at
high precision.  Premises are stated and definitions chosen, not checked; a result resting
on them is proved relative to them.
Each result is compared with the paper's printed form; the errata list the differences.
"""

CHECK_WORDS = {
    Check.PREMISE: "premise",
    Check.DEFINITION: "definition (chosen, not a proof)",
    Check.IDENTITY: "identity",
    Check.BY_RESULT: "by result",
    Check.INTEGRAL: "exact integral",
    Check.SERIES: "series",
    Check.NUMERIC: "numeric spot check (not a proof)",
    Check.COMPUTED: "computed by SymPy (not a check)",
}


def _text(s: str) -> str:
    """Escape plain text for LaTeX; inline $...$ is kept."""
    parts = re.split(r"(\$[^$]*\$)", s)
    table = {
        "\\": r"\textbackslash{}",
        "_": r"\_",
        "&": r"\&",
        "%": r"\%",
        "#": r"\#",
        "^": r"\^{}",
        "{": r"\{",
        "}": r"\}",
        "~": r"\~{}",
        "<": r"$<$",  # OT1 text fonts have no < > |
        ">": r"$>$",
        "|": r"$|$",
    }
    return "".join(p if p.startswith("$") else "".join(table.get(c, c) for c in p) for p in parts)


_GREEK = (
    "alpha beta gamma delta epsilon varepsilon zeta eta theta vartheta iota kappa lambda mu nu xi pi "
    "rho sigma tau upsilon phi varphi chi psi omega Gamma Delta Theta Lambda Xi Pi Sigma Phi Psi Omega"
).split()
_ALIASES = {"eps": "epsilon"}
# a symbol written in prose: a Greek name or one letter, with an optional tilde, subscript
# and superscript (one letter alone is a word, not a symbol)
_NAMES = "|".join(sorted(_GREEK + list(_ALIASES), key=len, reverse=True))
_SYMBOL = re.compile(
    r"(?<![\w\\.])(?P<base>" + _NAMES + r"|[A-Za-z])(?P<tilde>~)?"
    r"(?P<sub>_(?:\{[^{}$]*\}|[A-Za-z0-9]+))?(?P<sup>\^(?:\{[^{}$]*\}|-?[A-Za-z0-9]+))?(?![\w{])"
)


def _symbol_tex(match: re.Match) -> str | None:
    base, tilde, sub, sup = match.group("base", "tilde", "sub", "sup")
    greek = _ALIASES.get(base, base)
    if greek not in _GREEK and not (tilde or sub or sup):
        return None
    tex = f"\\{greek}" if greek in _GREEK else base
    if tilde:
        tex = f"\\tilde{{{tex}}}"
    for mark, part in (("_", sub), ("^", sup)):
        if part:
            body = part[1:].strip("{}")
            tex += f"{mark}{{{body}}}"
    return f"${tex}$"


def prose(s: str, escape=_text) -> str:
    """Escape prose for LaTeX, with the symbols it names (theta_0, vartheta, h~_1, r^-n)
    typeset as mathematics; inline $...$ is kept. ``escape`` escapes the plain text
    between them (the site passes a Markdown escape)."""
    out = []
    for part in re.split(r"(\$[^$]*\$)", s):
        if part.startswith("$"):
            out.append(part)
            continue
        pos = 0
        for match in _SYMBOL.finditer(part):
            tex = _symbol_tex(match)
            if tex is None:
                continue
            out.append(escape(part[pos : match.start()]) + tex)
            pos = match.end()
        out.append(escape(part[pos:]))
    return "".join(out)


class _Printer(LatexPrinter):
    """SymPy's printer, except that a symbol named in LaTeX (a backslash in its name, such
    as ``\\int_I (\\nabla h_j)^2 \\, dA``) is printed as written, not split into a base,
    subscripts and superscripts."""

    def _print_Symbol(self, expr, style="plain"):
        if "\\" in expr.name:
            return "{" + expr.name + "}"
        return super()._print_Symbol(expr, style=style)


def math(expr) -> str:
    """An expression as LaTeX math (SymPy's printer; symbols named in LaTeX kept)."""
    return _Printer().doprint(expr)


def relation(result: Result) -> str:
    """The result as LaTeX math, lhs = rhs."""
    return f"{math(result.lhs)} = {math(result.rhs)}"


def _provenance(result: Result) -> str:
    where = f"; paper: ``{_text(result.subsection)}''" if result.subsection else ""
    label = f", eq.~\\texttt{{{_text(result.label)}}}" if result.label else ""
    return f"Result \\texttt{{{_text(result.key)}}}{where}{label}."


def standing(result: Result, proved: bool) -> str:
    """What the result rests on: the kinds of its steps, and whether it is proved."""
    kinds = ", ".join(f"{n} {CHECK_WORDS[Check(k)].split(' (')[0]}" for k, n in result.kinds.items())
    if proved:
        return f"Steps: {kinds}. Proved.\n"
    why = []
    if result.tie == "definition":
        why.append("the result is a definition, chosen; the steps check what it is chosen for")
    if Check.COMPUTED.value in result.kinds:
        why.append("some steps were computed by SymPy, not checked")
    if Check.NUMERIC.value in result.kinds:
        why.append("some rest on numeric evidence")
    if result.tie not in TIES:
        why.append("the result is not a side of a checked step")
    if not why:
        why.append("it uses a result that is not proved")
    return f"Steps: {kinds}. Not proved: " + "; ".join(why) + ".\n"


def steps(result: Result) -> list[tuple]:
    """Each step with how it was checked (words) and its relation as LaTeX math."""
    out = []
    for step in result.steps:
        detail = step.detail if step.check is not Check.COMPUTED else ""
        how = CHECK_WORDS[step.check] + (f", {detail}" if detail else "")
        if step.check is Check.COMPUTED:  # one expression: "x = x" would be vacuous
            out.append((step, how, math(step.rhs)))
        elif step.check is Check.DEFINITION:
            out.append((step, how, f"{math(step.lhs)} \\stackrel{{\\text{{def}}}}{{=}} {math(step.rhs)}"))
        else:
            out.append((step, how, f"{math(step.lhs)} = {math(step.rhs)}"))
    return out


def _result(result: Result, proved: bool) -> str:
    lines = [f"\\subsection*{{{prose(result.title)}}}", _provenance(result), ""]
    lines.append("\\begin{enumerate}")
    for step, how, shown in steps(result):
        lines.append(f"\\item {prose(step.rule)} \\hfill[{_text(how)}]")
        lines.append(f"\\[ {shown} \\]")
    lines.append("\\end{enumerate}")
    lines.append(f"Result: \\[ {relation(result)} \\]")
    if result.regions:
        lines.append(regions(result))
    lines.append(standing(result, proved))
    if result.conditions:
        lines.append("Valid for: " + "; ".join(prose(c) for c in result.conditions) + ".\n")
    if result.verdict is Verdict.NOT_PRINTED:
        lines.append("Not printed in the paper.\n")
    else:
        lines.append(f"Printed: {_printed(result)}")
        reason = f" {prose(result.reason)}" if result.reason else ""
        lines.append(f"Verdict: \\textbf{{{result.verdict.value}}}.{reason}\n")
    return "\n".join(lines)


def regions(result: Result) -> str:
    """For a result tied region by region: what its piecewise symbols are in each region."""
    parts = [
        f"for ${math(case)}$: " + ", ".join(f"${math(k)} = {math(v)}$" for k, v in values)
        for case, values in result.regions
    ]
    return (
        "Tied region by region, each piece a side of a step taken for its region: " + "; ".join(parts) + ".\n"
    )


def _printed(result) -> str:
    """The printed form as display math, or as the paper's own text where it mixes words and math."""
    shown = result.printed_display
    return shown if "$" in shown else f"\\[ {shown} \\]"


def render(session: Session | None = None) -> dict[str, str]:
    """File name -> contents of every generated LaTeX file."""
    session = session or Session()
    files: dict[str, str] = {}
    results = [session.derive(e.key) for e in entries()]
    unknown = {r.section for r in results} - set(PAPER.values())
    if unknown:
        raise ValueError(f"results name sections the paper does not have: {sorted(unknown)}")
    slugs = [slug for slug, title in PAPER.items() if any(r.section == title for r in results)]
    for slug in slugs:
        body = [_result(r, session.proved(r.key)) for r in results if r.section == PAPER[slug]]
        files[f"{slug}.tex"] = f"\\section{{{_text(PAPER[slug])}}}\n\n" + "\n".join(body)
    errata = [r for r in results if r.verdict.is_erratum]
    rows = []
    for r in errata:
        rows.append(
            f"\\paragraph{{{prose(r.title)}}} {_provenance(r)} Verdict: \\textbf{{{r.verdict.value}}}.\n"
            f"Printed: {_printed(r)}\nDerived: \\[ {relation(r)} \\]\n{prose(r.reason)}\n"
        )
    files["errata.tex"] = "\\section{Errata}\n\n" + "\n".join(rows)
    inputs = "".join(f"\\input{{{slug}}}\n" for slug in slugs)
    files["main.tex"] = _PREAMBLE + "\n" + inputs + "\\input{errata}\n\\end{document}\n"
    return {name: text if text.endswith("\n") else text + "\n" for name, text in files.items()}


def results_table(session: Session) -> str:
    """The README's table of results and verdicts (Markdown)."""
    rows = ["| result | paper label | verdict | steps |", "|---|---|---|---|"]
    for e in entries():
        r = session.derive(e.key)
        rows.append(f"| `{r.key}` | {r.label or '-'} | {r.verdict.value} | {len(r.steps)} |")
    return "\n".join(rows)


def _readme(session: Session) -> str | None:
    """README.md with its results table regenerated, or None if it has no table markers."""
    if not README.exists():
        return None
    text = README.read_text()
    if _START not in text or _END not in text:
        return None
    head, rest = text.split(_START, 1)
    _, tail = rest.split(_END, 1)
    return f"{head}{_START}\n{results_table(session)}\n{_END}{tail}"


def _outputs(directory: Path, session: Session | None) -> dict[Path, str]:
    session = session or Session()
    files = {directory / name: text for name, text in render(session).items()}
    readme = _readme(session)
    if readme is not None:
        files[README] = readme
    return files


def write(directory: Path = DERIVATIONS, session: Session | None = None) -> list[Path]:
    """Regenerate derivations/ and the README's results table."""
    directory.mkdir(parents=True, exist_ok=True)
    files = _outputs(directory, session)
    for path, text in files.items():
        path.write_text(text)
    return list(files)


def stale(directory: Path = DERIVATIONS, session: Session | None = None) -> list[Path]:
    """Generated files whose committed copy differs from a fresh rendering."""
    return [p for p, text in _outputs(directory, session).items() if not p.exists() or p.read_text() != text]
