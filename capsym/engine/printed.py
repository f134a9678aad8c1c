"""The paper's printed LaTeX read by SymPy's LaTeX parser, to check the hand transcription.

A printed form is only as good as its transcription.  :func:`read_printed` parses the
``printed_tex`` string after a small normalisation of the paper's macros and compares it
with ``printed``; where the parser cannot read it, it says so.  The normalisation, in order:

1. Alignment marks ``&``, line breaks ``\\\\``, ``\\left``/``\\right``, spacing (``\\,``
   ``\\;`` ``\\!`` ``~`` ``\\quad``), ``\\limits``, ``\\displaystyle`` and trailing
   punctuation are dropped; ``{\\rm{x}}``, ``\\rm{x}``, ``\\mathrm{x}`` become ``x``.
2. Only the right-most side of a chain ``A = B = C`` (or ``\\sim``, ``\\approx``) is read:
   the transcription is of the result's right side.
3. A symbol with a subscript (``{\\theta _0}``, ``h_{{{qp}_2}}``, ``{\\gamma _{LV}}``), a
   decorated symbol (``\\tilde r``, ``\\hat h``) and ``\\Delta`` followed by a symbol
   (``\\Delta {c_0}``) become one symbol each, named by their letters with the braces,
   spaces and backslashes removed (``theta_0``, ``h_qp2``, ``tilder``, ``Deltac_0``).
4. The parsed symbols are matched to the transcription's by the same flattened name;
   ``\\pi`` is the constant.  A parsed symbol that matches none is reported.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass

import sympy as sp

__all__ = ["Reading", "flat_name", "normalise", "parser_available", "read_printed"]


@dataclass(frozen=True)
class Reading:
    """The outcome: ``status`` is "agrees", "differs", "unmatched" or "unparsed"."""

    status: str
    detail: str = ""
    parsed: sp.Basic | None = None


def flat_name(name: str) -> str:
    """A symbol's name with braces, spaces, backslashes and ``\\mathrm`` removed."""
    name = re.sub(r"\\(mathrm|rm|mathit|bf)\b", "", name)
    return re.sub(r"[\\{}\s]", "", name)


def _drop_wrappers(tex: str) -> str:
    # {\rm{d}} and \rm{d} and \mathrm{d} -> d
    for _ in range(3):
        tex = re.sub(r"\{\\rm\s*\{([^{}]*)\}\}", r"\1", tex)
        tex = re.sub(r"\\(?:rm|mathrm)\s*\{([^{}]*)\}", r"\1", tex)
    return tex


def _balanced(tex: str, start: int) -> int:
    """The index just past the group that opens at ``tex[start] == '{'``."""
    depth = 0
    for i in range(start, len(tex)):
        depth += {"{": 1, "}": -1}.get(tex[i], 0)
        if depth == 0:
            return i + 1
    raise ValueError("unbalanced braces")


_SYMBOL_START = re.compile(r"(\\(?:Delta\s*)?(?:[A-Za-z]+)|[A-Za-z])\s*")


def _symbols_with_subscripts(tex: str, names: dict[str, str]) -> str:
    """Replace every subscripted, decorated or Delta-prefixed symbol by a placeholder."""
    out, i = [], 0
    decor = re.compile(r"\\(tilde|hat|bar)\s*(\{[^{}]*\}|[A-Za-z])")
    tex = decor.sub(lambda m: _placeholder(m.group(1) + flat_name(m.group(2)), names), tex)
    while i < len(tex):
        m = (
            re.compile(r"\\Delta\s*\{?\s*(\\?[A-Za-z]+)").match(tex, i)
            if tex.startswith("\\Delta", i)
            else None
        )
        if m and not re.match(r"\\Delta\s*\{?\s*\\(frac|left|cos|sin)", tex[i:]):
            j = m.end()
            sub, j = _subscript(tex, j)
            if tex[m.start() :].lstrip("\\Delta").lstrip().startswith("{"):
                close = tex.find("}", j)
                if close >= 0 and not tex[j:close].strip():
                    j = close + 1
            out.append(_placeholder("Delta" + flat_name(m.group(1)) + sub, names))
            i = j
            continue
        m = re.compile(r"(\\[A-Za-z]+|[A-Za-z])\s*").match(tex, i)
        if m and m.group(1) in _COMMANDS:
            out.append(tex[i : m.end()])
            i = m.end()
            continue
        if m:
            sub, j = _subscript(tex, m.end())
            if sub:
                out.append(_placeholder(flat_name(m.group(1)) + sub, names))
                i = j
                continue
            out.append(tex[i : m.end()])
            i = m.end()
            continue
        out.append(tex[i])
        i += 1
    return "".join(out)


_COMMANDS = {
    "\\frac", "\\cos", "\\sin", "\\tan", "\\ln", "\\log", "\\exp", "\\sqrt", "\\int",
    "\\sum", "\\lim", "\\cosh", "\\sinh", "\\tanh", "\\pi", "\\infty", "\\cdot", "\\to",
    "\\left", "\\right", "\\partial", "\\nabla", "\\text", "\\mathit", "\\operatorname",
}  # fmt: skip


def _subscript(tex: str, j: int) -> tuple[str, int]:
    k = j
    while k < len(tex) and tex[k] == " ":
        k += 1
    if k >= len(tex) or tex[k] != "_":
        return "", j
    k += 1
    while k < len(tex) and tex[k] == " ":
        k += 1
    if k < len(tex) and tex[k] == "{":
        end = _balanced(tex, k)
        return "_" + flat_name(tex[k + 1 : end - 1]).replace("_", ""), end
    m = re.compile(r"\\[A-Za-z]+|[A-Za-z0-9]").match(tex, k)
    if not m:
        return "", j
    return "_" + flat_name(m.group(0)), m.end()


def _placeholder(name: str, names: dict[str, str]) -> str:
    for key, value in names.items():
        if value == name:
            return f" \\mathit{{{key}}} "
    key = "zz" + "".join(chr(ord("a") + int(c)) for c in str(len(names)))
    names[key] = name
    return f" \\mathit{{{key}}} "


def normalise(tex: str) -> tuple[list[str], dict[str, str]]:
    """The paper's LaTeX made parseable (module docstring, steps 1-3); returns the sides of
    the printed chain and the placeholders' flattened names."""
    tex = _drop_wrappers(tex)
    tex = re.sub(
        r"\\(left|right)\b\s*([.(\[)\]|]|\\\{|\\\})?",
        lambda m: (m.group(2) or "") if m.group(2) not in (".",) else "",
        tex,
    )
    tex = re.sub(r"\\[,;!]|~|\\quad|\\qquad|\\limits|\\displaystyle|&|\\\\", " ", tex)
    tex = _slash_fractions(tex)
    tex = re.sub(r"[\s,.]+$", "", tex.strip())
    tex = re.sub(r",?\s*for\s.*$", "", tex)  # a trailing condition
    names: dict[str, str] = {}
    sides = []
    for side in _top_level_sides(tex):
        side = re.sub(r"\+\s*O\s*\(.*\)\s*$", "", side.strip())  # the order term, not transcribed
        side = re.sub(r"[\s,.]+$", "", side)
        sides.append(_function_arguments(_symbols_with_subscripts(side, names)))
    return sides, names


_FUNCTION = r"\\(sin|cos|tan|cot|sinh|cosh|tanh|ln|log)"


def _function_arguments(tex: str) -> str:
    """``\\tan \\psi R_m`` is tan(psi) R_m: a function applied to one symbol takes only
    that symbol; ``{\\sin ^2}{x}`` is sin^2 x."""
    tex = re.sub(r"\{\s*" + _FUNCTION + r"\s*\^\s*(\d)\s*\}", r"\\\1^{\2}", tex)
    one = r"\\mathit\{\w+\}|\\(?!frac|left|sqrt)[A-Za-z]+(?![A-Za-z])|[A-Za-z](?![A-Za-z])"
    power = r"(\^\{?\d\}?)?"
    arg = r"(?:\{\s*(" + one + r")\s*\}|(" + one + r"))(?!\s*[_^])"
    return re.sub(
        _FUNCTION + r"\s*" + power + r"\s*" + arg,
        lambda m: f"\\{m.group(1)}{m.group(2) or ''}({m.group(3) or m.group(4)})",
        tex,
    )


def _top_level_sides(tex: str) -> list[str]:
    """The sides of a chain A = B ~ C, split only outside braces and parentheses."""
    sides, depth, start, i = [], 0, 0, 0
    while i < len(tex):
        c = tex[i]
        depth += 1 if c in "{([" else -1 if c in "})]" else 0
        if depth == 0 and c == "=" and tex[i - 1 : i] != "\\":
            sides.append(tex[start:i])
            start = i + 1
        for word in ("\\sim", "\\approx"):
            if (
                depth == 0
                and tex.startswith(word, i)
                and not tex[i + len(word) : i + len(word) + 1].isalpha()
            ):
                sides.append(tex[start:i])
                start = i + len(word)
        i += 1
    sides.append(tex[start:])
    return [s for s in sides if s.strip()]


def _slash_fractions(tex: str) -> str:
    """MathType's {A \\mathord{\\left/ {\\vphantom {A B}} \\right. \\kern-\\nulldelimiterspace} B}
    is A / B."""
    while (k := tex.find("\\mathord")) >= 0:
        start = tex.find("{", k)
        if start < 0:
            break
        end = _balanced(tex, start)
        tex = tex[:k] + " / " + tex[end:]
    return tex


#: the reading of every printed form where SymPy's LaTeX parser cannot run
NO_PARSER = "the LaTeX parser needs antlr4-python3-runtime 4.11"


def _parser():
    try:
        from sympy.parsing.latex import parse_latex

        parse_latex("x")
    except ImportError:
        return None
    return parse_latex


def parser_available() -> bool:
    """Whether SymPy's LaTeX parser can run (it needs antlr4-python3-runtime 4.11)."""
    return _parser() is not None


def read_printed(tex: str, printed: sp.Basic, same: Callable[[sp.Basic, sp.Basic], bool]) -> Reading:
    """Parse ``tex`` (normalised) and compare it with the transcription ``printed`` by
    ``same`` (the identity checker)."""
    parse = _parser()
    if parse is None:
        return Reading("unparsed", NO_PARSER)
    if tex.lstrip().startswith("\\text"):
        return Reading("unparsed", "a statement in words")
    if isinstance(printed, sp.MatrixBase):
        return Reading("unparsed", "a vector")
    try:
        sides, names = normalise(tex)
    except ValueError as why:
        return Reading("unparsed", str(why))
    ours = {flat_name(s.name): s for s in printed.free_symbols if isinstance(s, sp.Symbol)}
    readings = [_read_side(parse, side, names, ours, printed, same) for side in reversed(sides)]
    agreeing = [r for r in readings if r.status == "agrees"]
    return agreeing[0] if agreeing else readings[0]  # else what the right-most side gave


def _read_side(parse, text, names, ours, printed, same) -> Reading:
    """One side of the printed chain, parsed and compared (the right-most side first)."""
    try:
        parsed = parse(text)
    except Exception as why:  # the parser raises several kinds; each means "cannot read"
        return Reading("unparsed", f"{type(why).__name__}: {str(why).splitlines()[0][:80]}")
    if isinstance(parsed, sp.core.relational.Relational) or not isinstance(parsed, sp.Expr):
        return Reading("unparsed", "not an expression")
    mapping, unmatched = {}, []
    for s in parsed.free_symbols:
        name = names.get(s.name, flat_name(s.name))
        if name == "pi":
            mapping[s] = sp.pi
        elif name in ours:
            mapping[s] = ours[name]
        else:
            unmatched.append(name)
    if unmatched:
        return Reading("unmatched", "no transcribed symbol for " + ", ".join(sorted(unmatched)), parsed)
    value = parsed.xreplace(mapping)
    if same(value, printed):
        return Reading("agrees", "", value)
    return Reading("differs", f"parsed {value}", value)
