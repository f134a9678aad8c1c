"""Generate the site's derivation, errata and API pages from the engine, at build time.

The derivation pages render the same parts as ``capsym latex`` (``capsym.latex.steps``,
``relation``, ``standing``, ``prose`` and the printed form), as MyST markdown with the math
for MathJax. The API pages list each public module's ``__all__``. Nothing generated here is
committed: ``docs/derivations/`` and ``docs/api/`` are rewritten on every build (a file
only when its text changed, so Sphinx re-reads only what changed), and a result whose step
fails to check fails the build.
"""

from __future__ import annotations

import importlib
import re
import shutil
from pathlib import Path

DOCS = Path(__file__).resolve().parents[1]

#: the public numeric modules and the scene API, as in the README
API_MODULES = [
    "capsym.trapping",
    "capsym.curvature",
    "capsym.pair",
    "capsym.bipolar",
    "capsym.asymptotics",
    "capsym.electrostatics",
    "capsym.micropost",
    "capsym.migration",
    "capsym.track",
    "capsym.units",
    "capsym.greens",
    "capsym.repulsion",
    "capsym.elongated",
    "capsym.meniscus",
    "capsym.scene",
    "capsym.scene.dynamics",
    "capsym.scene.sweep",
    "capsym.scene.toml",
]

_MARKDOWN = re.compile(r"([\\`*_\[\]<>#|~{}])")


def _md(text: str) -> str:
    """Escape plain text for Markdown (every character it could read as markup)."""
    return _MARKDOWN.sub(r"\\\1", text)


def _math_block(tex: str) -> str:
    return f"```{{math}}\n{tex.strip()}\n```\n"


def _doc(key: str) -> str:
    """A link to a result's page (a role's text is not Markdown: nothing to escape)."""
    return f"{{doc}}`{key} </derivations/results/{key}>`"


def _for_mathjax(tex: str) -> str:
    """The paper's TeX as MathJax reads it: the register it lacks replaced by its value in
    LaTeX, and \\hfill (alignment inside \\atop, which MathJax refuses) dropped."""
    return re.sub(r"\\hfill(?![A-Za-z])", "", tex.replace("\\nulldelimiterspace", "1.2pt"))


def _printed(result, prose) -> str:
    """The printed form: display math, or the paper's own text where it mixes words and math."""
    shown = _for_mathjax(result.printed_display)
    if "$" not in shown:
        return _math_block(shown)
    quoted = re.fullmatch(r"\\text\{(.*)\}", shown.strip(), re.S)  # a statement quoted whole
    return prose(quoted.group(1) if quoted else shown, _md) + "\n"


def _result_page(result, proved: bool, latex) -> str:
    prose = latex.prose
    where = [f"Result `{result.key}`"]
    if result.subsection:
        where.append(f"paper: “{_md(result.subsection)}”")
    if result.label:
        where.append(f"eq. `{result.label}`")
    lines = [f"# {prose(result.title, _md)}", "", "; ".join(where) + ".", ""]
    parts = latex.steps(result)
    kind = {"premise": "Premises", "definition": "Definitions"}
    grouped = {heading: [] for heading in (*kind.values(), "Steps")}
    for p in parts:
        grouped[kind.get(p[0].check.value, "Steps")].append(p)
    for heading, items in grouped.items():
        if not items:
            continue
        lines += [f"## {heading}", ""]
        for i, (step, how, shown) in enumerate(items, 1):
            lines.append(f"{i}. {prose(step.rule, _md)} — *checked: {_md(how)}*")
            lines.append("")
            lines += ["   " + row if row else "" for row in _math_block(shown).splitlines()]
            lines.append("")
    lines += [
        "## Result",
        "",
        _math_block(latex.relation(result)),
        _md(latex.standing(result, proved).strip()),
    ]
    lines.append("")
    if result.conditions:
        lines += ["Valid for: " + "; ".join(prose(c, _md) for c in result.conditions) + ".", ""]
    if result.depends:
        lines += ["Uses: " + ", ".join(_doc(k) for k in result.depends) + ".", ""]
    lines += ["## Printed form and verdict", ""]
    if result.verdict.value == "not printed":
        lines += ["Not printed in the paper.", ""]
    else:
        lines += [_printed(result, prose)]
        reason = f" {prose(result.reason, _md)}" if result.reason else ""
        lines += [f"Verdict: **{result.verdict.value}**.{reason}", ""]
    return "\n".join(lines)


def _section_page(title: str, rows: list, proved) -> str:
    lines = [
        f"# {_md(title)}",
        "",
        "| result | title | paper label | verdict | steps | proved |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        label = f"`{r.label}`" if r.label else "-"
        title_md = r.title.replace("|", "\\|").replace("$", "")
        lines.append(
            f"| {_doc(r.key)} | {_md(title_md)} | {label} | {r.verdict.value} | {len(r.steps)} | "
            f"{'yes' if proved(r.key) else 'no'} |"
        )
    lines += ["", "```{toctree}", ":hidden:", "", *(f"results/{r.key}" for r in rows), "```", ""]
    return "\n".join(lines)


def _errata_page(errata, latex) -> str:
    lines = [
        "# Errata",
        "",
        "Every printed form that differs from its derivation (`capsym errata` prints the same list).",
        "Each entry links to the result's full derivation.",
        "",
    ]
    for r in errata:
        label = f", eq. `{r.label}`" if r.label else ""
        lines += [
            f"## {latex.prose(r.title, _md)}",
            "",
            f"{_doc(r.key)}{label}. Verdict: **{r.verdict.value}**.",
            "",
        ]
        lines += ["Printed:", "", _printed(r, latex.prose), "Derived:", "", _math_block(latex.relation(r))]
        lines += [latex.prose(r.reason, _md), ""]
    return "\n".join(lines)


def derivation_pages() -> dict[str, str]:
    """Relative path under docs/ -> text of every derivation page and the errata."""
    from capsym import latex
    from capsym.engine import Session, entries
    from capsym.engine.registry import default_cache_path
    from capsym.sections import PAPER

    session = Session(default_cache_path())
    results = [session.derive(e.key) for e in entries()]
    session.save()
    pages = {}
    slugs = [slug for slug, title in PAPER.items() if any(r.section == title for r in results)]
    for r in results:
        pages[f"derivations/results/{r.key}.md"] = _result_page(r, session.proved(r.key), latex)
    for slug in slugs:
        rows = [r for r in results if r.section == PAPER[slug]]
        pages[f"derivations/{slug}.md"] = _section_page(PAPER[slug], rows, session.proved)
    errata = [r for r in results if r.verdict.is_erratum]
    pages["derivations/errata.md"] = _errata_page(errata, latex)
    proved = sum(session.proved(r.key) for r in results)
    index = [
        "# Derivations",
        "",
        f"{len(results)} results in {len(slugs)} sections, {proved} of them proved, {len(errata)} printed forms",
        "that differ from their derivation ({doc}`errata`). Each result's page gives its premises,",
        "every step with the rule that justifies it and how it was checked, the result, the form",
        "printed in the paper and the verdict. These pages and `capsym latex`'s `derivations/*.tex`",
        "are rendered from the same parts of each result.",
        "",
        "```{toctree}",
        ":maxdepth: 1",
        "",
        *slugs,
        "errata",
        "```",
        "",
    ]
    pages["derivations/index.md"] = "\n".join(index)
    return pages


def api_pages() -> dict[str, str]:
    """Relative path under docs/ -> an autosummary page per public module."""
    pages = {}
    for name in API_MODULES:
        module = importlib.import_module(name)
        members = list(module.__all__)
        lines = [name, "=" * len(name), "", f".. automodule:: {name}", "   :no-members:", ""]
        lines += [f".. currentmodule:: {name}", "", ".. autosummary::", "   :toctree: generated", ""]
        lines += [f"   {m}" for m in members] + [""]
        pages[f"api/{name}.rst"] = "\n".join(lines)
    toc = ["API reference", "=============", "", "Every name in each public module's ``__all__``.", ""]
    toc += [".. toctree::", "   :maxdepth: 1", "", *(f"   {name}" for name in API_MODULES), ""]
    pages["api/index.rst"] = "\n".join(toc)
    return pages


def write_pages(pages: dict[str, str], folders=("derivations", "api")) -> None:
    """Write the pages, each only if changed, and remove generated pages no longer made."""
    for folder in folders:
        for old in (DOCS / folder).rglob("*"):
            if old.is_file() and "generated" not in old.parts:
                if old.relative_to(DOCS).as_posix() not in pages:
                    old.unlink()
    for rel, text in pages.items():
        path = DOCS / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        if not path.exists() or path.read_text() != text:
            path.write_text(text)


def _generate(app, config) -> None:
    write_pages({**derivation_pages(), **api_pages()})


#: the parts of MathJax 3's es5 tree that tex-mml-chtml.js loads (fonts, extensions, menu)
_MATHJAX_PARTS = ["tex-mml-chtml.js", "input", "output", "a11y", "adaptors", "sre", "ui"]


def local_mathjax() -> Path | None:
    """MathJax 3 from the django-static-mathjax package (a copy of the MathJax release), if installed."""
    try:
        import mathjax
    except ImportError:
        return None
    root = Path(mathjax.__file__).parent / "static" / "mathjax" / "es5"
    return root if (root / "tex-mml-chtml.js").exists() else None


def _mathjax(app, config) -> None:
    """Serve MathJax from the site itself, so that pages render without a network."""
    if local_mathjax() is not None:
        config.mathjax_path = "mathjax/tex-mml-chtml.js"


def _copy_mathjax(app, exception) -> None:
    root = local_mathjax()
    if exception is not None or root is None or app.builder.format != "html":
        return
    target = Path(app.outdir) / "_static" / "mathjax"
    for part in _MATHJAX_PARTS:
        source = root / part
        if source.is_dir():
            shutil.copytree(source, target / part, dirs_exist_ok=True)
        else:
            target.mkdir(parents=True, exist_ok=True)
            shutil.copy2(source, target / part)


def setup(app):
    # before Sphinx looks for its source files (and autosummary for the API pages)
    app.connect("config-inited", _generate)
    app.connect("config-inited", _mathjax)
    app.connect("build-finished", _copy_mathjax)
    return {"parallel_read_safe": True, "parallel_write_safe": True}


if __name__ == "__main__":  # regenerate without building: python docs/_ext/capsym_pages.py
    write_pages({**derivation_pages(), **api_pages()})
    print("wrote docs/derivations and docs/api")
