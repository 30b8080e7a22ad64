"""The documentation site, built strictly and looked at in headless Chromium.

The site is built with ``mkdocs build --strict`` (or taken from ``UWL_SITE``, a folder that
``.ci/run`` has just built), served on localhost and opened page by page: every internal
link must resolve, its anchor included, and every image must load. Screenshots of the home
page, a tutorial, an API page and a notebook page are written to ``UWL_SCREENSHOTS`` (a
temporary folder unless given).
"""

from __future__ import annotations

import functools
import os
import subprocess
import sys
import threading
from collections.abc import Iterator
from http.server import SimpleHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any
from urllib.parse import urldefrag, urlparse

import pytest

pytestmark = pytest.mark.docs
ROOT = Path(__file__).resolve().parents[2]
SHOTS = {"home": "", "tutorial": "tutorial/", "api": "api/core/",
         "notebook": "examples/quickstart/"}


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A built site: ``UWL_SITE`` if set, else built here with ``mkdocs build --strict``."""
    pytest.importorskip("mkdocs", reason="the site needs uwl's 'docs' extra")
    given = os.environ.get("UWL_SITE")
    if given:
        return Path(given).resolve()
    out = tmp_path_factory.mktemp("site")
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-d", str(out)],
                          cwd=ROOT, capture_output=True, text=True, timeout=900, check=False,
                          env={**os.environ, "NO_MKDOCS_2_WARNING": "1"})
    assert done.returncode == 0, f"mkdocs build --strict failed:\n{done.stderr[-4000:]}"
    return out


@pytest.fixture(scope="module")
def served(site: Path) -> Iterator[str]:
    """The site served on localhost; its base URL."""
    handler = functools.partial(QuietHandler, directory=str(site))
    server = ThreadingHTTPServer(("127.0.0.1", 0), handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}/"
    server.shutdown()
    thread.join()


class QuietHandler(SimpleHTTPRequestHandler):
    """Serves the site without logging every request."""

    def log_message(self, format: str, *args: Any) -> None:
        pass


def pages(site: Path) -> list[str]:
    """Every page of the site, as a path relative to its root (``""`` for the home page)."""
    found = []
    for html in sorted(site.rglob("index.html")):
        rel = html.parent.relative_to(site).as_posix()
        found.append("" if rel == "." else rel + "/")
    return found


def test_the_site_has_every_kind_of_page(site: Path) -> None:
    found = set(pages(site))
    assert {"tutorials/quickstart/", "concepts/method/", "api/core/", "api/models/",
            "api/envs/", "api/analysis/", "api/baselines/", "api/plants/", "api/lab/",
            "examples/quickstart/", "reproduction/"} <= found
    # the API reference is generated from the docstrings, the notebooks are executed
    assert "uwl.learner.Learner" in (site / "api/core/index.html").read_text()
    notebook = (site / "examples/own_plant/index.html").read_text()
    assert "step 500: 21.68" in notebook and "data:image/png;base64" in notebook


def test_every_link_resolves_and_every_image_loads(site: Path, served: str,
                                                   browser: Any) -> None:
    page = browser.new_page()
    anchors: dict[str, set[str]] = {}
    broken: list[str] = []
    links: set[tuple[str, str]] = set()
    for path in pages(site):
        url = served + path
        response = page.goto(url, wait_until="load")
        assert response is not None and response.ok, url
        page.wait_for_load_state("networkidle")
        anchors[url] = set(page.eval_on_selector_all("[id]", "els => els.map(e => e.id)"))
        images = page.eval_on_selector_all(
            "img", "els => els.map(e => [e.currentSrc || e.src, e.complete && e.naturalWidth > 0])")
        broken += [f"{path}: image {src}" for src, ok in images if not ok]
        for href in page.eval_on_selector_all("a[href]", "els => els.map(e => e.href)"):
            if urlparse(href).netloc == urlparse(served).netloc:
                links.add((path, href))
    for source, href in sorted(links):
        target, fragment = urldefrag(href)
        if target not in anchors:  # not a page: a file such as a figure or sitemap
            response = page.request.get(target)
            if not response.ok:
                broken.append(f"{source}: link {href} ({response.status})")
        elif fragment and fragment not in anchors[target]:
            broken.append(f"{source}: link {href} (no such anchor)")
    page.close()
    assert not broken, "\n".join(broken)


def test_screenshots_of_four_kinds_of_page(served: str, browser: Any,
                                          tmp_path: Path) -> None:
    out = Path(os.environ.get("UWL_SCREENSHOTS", tmp_path))
    out.mkdir(parents=True, exist_ok=True)
    page = browser.new_page(viewport={"width": 1280, "height": 900})
    for name, path in SHOTS.items():
        page.goto(served + path, wait_until="networkidle")
        shot = out / f"{name}.png"
        page.screenshot(path=str(shot), full_page=False)
        assert shot.stat().st_size > 20_000, f"{name}: a near-empty screenshot"
        # the page rendered its theme and its text, not a bare or error page
        assert page.locator(".md-content").inner_text().strip()
    page.close()
