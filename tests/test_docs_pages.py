"""The site's derivation pages hold what ``capsym latex`` renders, and are deterministic."""

from __future__ import annotations

import importlib
import importlib.util
from pathlib import Path

import pytest

from capsym import latex
from capsym.engine import entries

EXT = Path(__file__).resolve().parents[1] / "docs" / "_ext" / "capsym_pages.py"
KEYS = [e.key for e in entries()]


@pytest.fixture(scope="module")
def pages():
    spec = importlib.util.spec_from_file_location("capsym_pages", EXT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("key", KEYS)
def test_a_result_page_shows_every_step_the_result_and_the_verdict(session, pages, key):
    r = session.derive(key)
    page = pages._result_page(r, session.proved(key), latex)
    assert page == pages._result_page(r, session.proved(key), latex)  # deterministic
    for step, how, shown in latex.steps(r):
        assert shown.strip() in page and pages._md(how) in page
        assert latex.prose(step.rule, pages._md) in page
    assert latex.relation(r) in page
    if r.verdict.value == "not printed":
        assert "Not printed in the paper." in page
    else:
        assert f"Verdict: **{r.verdict.value}**." in page
        assert pages._printed(r, latex.prose).strip() in page
        assert "\\text\\{" not in page  # a quoted statement is shown as text


def test_the_api_pages_list_every_public_name(pages):
    for rel, text in pages.api_pages().items():
        if rel == "api/index.rst":
            continue
        module = importlib.import_module(rel.removeprefix("api/").removesuffix(".rst"))
        for name in module.__all__:
            assert f"   {name}\n" in text, (rel, name)
