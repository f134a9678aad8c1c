"""Every result's printed form is the paper's own LaTeX, and every cited label exists."""

import os
import re
from pathlib import Path

import pytest

from capsym.engine import Verdict, entries, is_zero
from capsym.sections import OWN
from capsym.sections import PAPER as SECTIONS

PAPER = Path(__file__).resolve().parents[2] / "shared" / "paper" / "capillary-interactions-review.tex"
KEYS = [e.key for e in entries()]


@pytest.fixture(scope="module")
def paper():
    if not PAPER.exists():
        if os.environ.get("CI", "").lower() in ("1", "true", "yes"):  # CI must check provenance
            pytest.fail(f"the paper's source is not at {PAPER}; CI needs it")
        pytest.skip(f"the paper's source is not at {PAPER}")
    return PAPER.read_text()


def _squash(tex: str) -> str:
    """Whitespace removed; a statement quoted as \\text{...} is searched for as prose."""
    tex = re.sub(r"^\\text\{(.*)\}$", r"\1", tex.strip(), flags=re.S)
    return re.sub(r"\s+", "", tex).lower()


@pytest.mark.parametrize("key", KEYS)
def test_printed_form_is_transcribed_verbatim_from_the_paper(session, paper, key):
    r = session.derive(key)
    if r.printed_tex is not None:
        assert _squash(r.printed_tex) in _squash(paper).lower()


@pytest.mark.parametrize("key", KEYS)
def test_labels_and_sections_exist(session, paper, key):
    r = session.derive(key)
    if r.label:
        assert f"\\label{{{r.label}}}" in paper
    if r.section in {SECTIONS[slug] for slug in OWN}:
        assert r.verdict is Verdict.NOT_PRINTED and not r.label  # capsym's own: nothing printed
        return
    flat = paper.replace("\\section{ ", "\\section{")
    # a section of PAPER may be a subsection of the paper's (Non-spherical particles)
    assert f"\\section{{{r.section}}}" in flat or f"\\subsection{{{r.section}}}" in flat
    if r.subsection:
        assert f"\\subsection{{{r.subsection}}}" in paper


@pytest.mark.parametrize("key", KEYS)
def test_verdict_has_its_evidence(session, key):
    r = session.derive(key)
    # a printed comparison rests on steps that were checked or computed, never on a
    # numeric spot check alone
    assert not r.numeric_only or r.verdict is Verdict.NOT_PRINTED
    if r.verdict is Verdict.NOT_PRINTED:
        assert r.printed is None
    else:
        compared = r.rhs.subs(dict(r.printed_case)) if r.printed_case else r.rhs
        assert (r.verdict is Verdict.AGREES) == is_zero(compared - r.printed)
        assert r.verdict is Verdict.AGREES or r.reason
