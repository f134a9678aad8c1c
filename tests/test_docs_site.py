"""The built site in a real browser: math rendered, figures loaded, no broken link inside it.

Needs the site (``sphinx-build -W -b html docs docs/_build/html``) and Debian's headless
Chromium with its driver (``apt-get install chromium chromium-driver``); skipped without
them, except in CI (``CAPSYM_DOCS_SITE=required``, set by ``.ci/run``), where a missing
site or browser fails. Screenshots go to ``docs/_build/screenshots``.
"""

from __future__ import annotations

import os
import re
import shutil
import tempfile
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[1]
SITE = ROOT / "docs" / "_build" / "html"
SHOTS = ROOT / "docs" / "_build" / "screenshots"
CHROMIUM, DRIVER = Path("/usr/bin/chromium"), Path("/usr/bin/chromedriver")
REQUIRED = os.environ.get("CAPSYM_DOCS_SITE", "").lower() == "required"

PAGES = {
    "index": "index.html",
    "notebook": "notebooks/planar_trapping.html",
    "derivation": "derivations/results/planar.trapping_energy.html",
    "errata": "derivations/errata.html",  # every printed form that differs, in the paper's TeX
    "printed_text": "derivations/results/elongated.aperture.html",  # words, math and \\kern
    "printed_layout": "derivations/results/asymptotics.matching.html",  # \\hfill in \\atop
}
# flags for a headless Chromium run as root on a machine without a network
FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-dev-shm-usage",
    "--window-size=1280,1600",
]


def _missing() -> str | None:
    if not (SITE / "index.html").exists():
        return f"the site is not built at {SITE}"
    if not (CHROMIUM.exists() and DRIVER.exists()):
        return f"{CHROMIUM} and {DRIVER} are needed (apt-get install chromium chromium-driver)"
    return None


def _require():
    why = _missing()
    if why:
        if REQUIRED:
            pytest.fail(f"{why}; CI needs the site checked in a browser")
        pytest.skip(why)


@pytest.fixture(scope="module")
def browser():
    _require()
    webdriver = pytest.importorskip("selenium.webdriver")
    from selenium.webdriver.chrome.service import Service

    os.environ["SE_OFFLINE"] = "true"  # never let Selenium Manager look for a browser
    profile = tempfile.mkdtemp(prefix="capsym-chromium-")
    options = webdriver.ChromeOptions()
    options.binary_location = str(CHROMIUM)
    for flag in [*FLAGS, f"--user-data-dir={profile}"]:
        options.add_argument(flag)
    driver = webdriver.Chrome(service=Service(str(DRIVER)), options=options)
    driver.set_page_load_timeout(60)
    SHOTS.mkdir(parents=True, exist_ok=True)
    yield driver
    driver.quit()
    shutil.rmtree(profile, ignore_errors=True)


def _load(driver, name: str):
    """Open a page, wait for MathJax to finish, and save a screenshot."""
    from selenium.webdriver.support.ui import WebDriverWait

    driver.get((SITE / PAGES[name]).as_uri())
    WebDriverWait(driver, 60).until(lambda d: d.execute_script("return document.readyState") == "complete")
    # MathJax 3 resolves this promise once it has typeset the page
    driver.execute_async_script(
        "const done = arguments[arguments.length - 1];"
        "if (window.MathJax && MathJax.startup) { MathJax.startup.promise.then(() => done(true)); }"
        "else { done(false); }"
    )
    driver.save_screenshot(str(SHOTS / f"{name}.png"))


@pytest.mark.parametrize("name", list(PAGES))
def test_math_is_rendered(browser, name):
    _load(browser, name)
    rendered = browser.execute_script("return document.querySelectorAll('mjx-container').length")
    failed = browser.execute_script(
        "return Array.from(document.querySelectorAll('mjx-merror')).map(e => e.textContent)"
    )
    assert rendered > 0, f"{PAGES[name]}: no MathJax output"
    assert not failed, f"{PAGES[name]}: MathJax could not typeset {failed}"


def test_notebook_figures_are_loaded(browser):
    _load(browser, "notebook")
    images = browser.execute_script(
        "return Array.from(document.querySelectorAll('article img'))"
        ".map(i => [i.getAttribute('src'), i.complete, i.naturalWidth])"
    )
    assert len(images) >= 3, f"expected the notebook's figures, found {images}"
    broken = [src for src, complete, width in images if not complete or width == 0]
    assert not broken, f"figures that did not load: {broken}"


class _Links(HTMLParser):
    """The ids a page defines and the relative links it makes."""

    def __init__(self):
        super().__init__()
        self.ids: set[str] = set()
        self.links: list[str] = []

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        for key in ("id", "name"):
            if attrs.get(key):
                self.ids.add(attrs[key])
        for key in ("href", "src"):
            value = attrs.get(key)
            if value and not re.match(r"^([a-z][a-z0-9+.-]*:|//)", value, re.I):
                self.links.append(value)


def test_no_link_inside_the_site_is_broken():
    _require()
    pages = {}
    for path in SITE.rglob("*.html"):
        if "_static" in path.relative_to(SITE).parts:  # the theme's templates, not pages
            continue
        parser = _Links()
        parser.feed(path.read_text(errors="replace"))
        pages[path.resolve()] = parser
    assert len(pages) > 100, f"only {len(pages)} pages built"
    broken = []
    for path, parser in pages.items():
        for link in parser.links:
            parts = urlsplit(link)
            target = (path.parent / unquote(parts.path)).resolve() if parts.path else path
            if target.is_dir():
                target = target / "index.html"
            if not target.exists():
                broken.append(f"{path.relative_to(SITE)}: {link} (no file)")
            elif parts.fragment and target.suffix == ".html":
                ids = pages[target].ids if target in pages else set()
                if unquote(parts.fragment) not in ids:
                    broken.append(f"{path.relative_to(SITE)}: {link} (no anchor)")
    assert not broken, f"{len(broken)} broken links, e.g.\n" + "\n".join(broken[:20])
