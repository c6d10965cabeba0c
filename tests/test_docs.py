"""The documentation site as built (``sphinx-build -W -b html docs docs/_build/html``, the
command of README.md, which CI runs before the tests): every page's internal links, anchors
and figures resolve, and in headless Chromium the index renders, every page loads without a
console error and every figure on it decodes.

Without a build the tests skip with a message, unless ``CRANEDRAKE_REQUIRE_DOCS=1`` (CI sets
it): then a missing build fails. The pages are served on 127.0.0.1 only.
"""

from __future__ import annotations

import functools
import http.server
import json
import os
import threading
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urldefrag, urlparse

import pytest
from conftest import chromium, open_in_chromium

ROOT = Path(__file__).resolve().parent.parent
BUILD = ROOT / "docs" / "_build" / "html"
REQUIRED = os.environ.get("CRANEDRAKE_REQUIRE_DOCS") == "1"

#: The pages the site must have (docs/index.md's toctrees and the generated references).
PAGES = (
    "index.html",
    "getting_started.html",
    "reproducing.html",
    "scenarios.html",
    "seas.html",
    "crane3d.html",
    "operability.html",
    "landing.html",
    "realtime.html",
    "experiment_model.html",
    "performance.html",
    "design_notes.html",
    "cli.html",
    "contributing.html",
    "changelog.html",
    "reference/scenario_keys.html",
    "reference/study_keys.html",
    "reference/api/index.html",
    "reference/api/lanes.html",
    "auto_examples/index.html",
    "auto_examples/plot_scenario_run.html",
    "auto_examples/plot_stability_chart.html",
    "auto_examples/plot_small_operability.html",
    "auto_examples/plot_crane3d_slew.html",
)


@pytest.fixture(scope="module")
def site():
    if not (BUILD / "index.html").exists():
        message = f"the documentation is not built ({BUILD}); build it with the README's command"
        if REQUIRED:
            pytest.fail(message)
        pytest.skip(message)
    return BUILD


class _Refs(HTMLParser):
    def __init__(self):
        super().__init__()
        self.refs: list[tuple[str, str]] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if "id" in a:
            self.ids.add(a["id"])
        if tag == "a" and a.get("name"):
            self.ids.add(a["name"])
        for key in ("href", "src"):
            if a.get(key):
                self.refs.append((tag, a[key]))


@functools.cache
def _parse(path: Path) -> _Refs:
    parser = _Refs()
    parser.feed(path.read_text(encoding="utf-8", errors="replace"))
    return parser


def _internal(ref: str) -> bool:
    parsed = urlparse(ref)
    return not parsed.scheme and not parsed.netloc and not ref.startswith(("mailto:", "data:"))


def test_the_site_has_its_pages(site):
    missing = [page for page in PAGES if not (site / page).exists()]
    assert missing == []


def test_every_internal_link_anchor_and_figure_resolves(site):
    broken = []
    pages = sorted(p for p in site.rglob("*.html") if "_static" not in p.parts)
    assert len(pages) > 30
    for page in pages:
        for tag, ref in _parse(page).refs:
            if not _internal(ref):
                continue
            target, fragment = urldefrag(ref)
            target = urlparse(target).path  # without a ?digest= query
            path = (page.parent / unquote(target)).resolve() if target else page
            if path.is_dir():
                path = path / "index.html"
            if not path.exists():
                broken.append(f"{page.relative_to(site)}: {tag} {ref}")
            elif fragment and path.suffix == ".html" and fragment not in _parse(path).ids:
                broken.append(f"{page.relative_to(site)}: anchor {ref}")
    assert broken == []


def test_the_gallery_ran_and_drew_its_figures(site):
    for example in (
        "plot_scenario_run",
        "plot_stability_chart",
        "plot_small_operability",
        "plot_crane3d_slew",
    ):
        html = (site / "auto_examples" / f"{example}.html").read_text()
        images = [
            ref
            for tag, ref in _parse(site / "auto_examples" / f"{example}.html").refs
            if tag == "img" and "sphx_glr_" in ref
        ]
        assert images, f"{example} drew no figure"
        assert "Out:" in html or "sphx-glr-script-out" in html  # its printed figures


def test_the_scenario_reference_lists_every_schema_key(site):
    from cranedrake.files.scenario_schema import ScenarioFile
    from cranedrake.files.schema_doc import schema_rows
    from cranedrake.operability.file import StudyFile

    for cls, page in ((ScenarioFile, "scenario_keys"), (StudyFile, "study_keys")):
        html = (site / "reference" / f"{page}.html").read_text()
        for path, *_ in schema_rows(cls):
            assert (
                f'<code class="docutils literal notranslate"><span class="pre">{path}'
                f"</span></code>" in html
            ), path


_CHECK = """<!DOCTYPE html><html><head><meta charset="utf-8"><title>check</title></head><body>
<pre id="out"></pre><script>
const pages = PAGES;
const out = {};
let i = 0;
function next() {
  if (i >= pages.length) { document.getElementById("out").textContent = JSON.stringify(out);
                           return; }
  const page = pages[i++];
  const frame = document.createElement("iframe");
  frame.style.width = "1200px"; frame.style.height = "900px";
  frame.onload = () => {
    const doc = frame.contentDocument;
    const imgs = Array.from(doc.images);
    out[page] = {title: doc.title, images: imgs.length,
                 broken: imgs.filter(m => !(m.complete && m.naturalWidth > 0)).map(m => m.src)};
    frame.remove(); next();
  };
  frame.src = page; document.body.appendChild(frame);
}
window.onload = () => setTimeout(next, 0);
</script></body></html>"""


@pytest.mark.skipif(
    chromium() is None,
    reason="headless Chromium is not installed (.ci/run "
    "installs Debian's chromium when it can); the site is not opened",
)
def test_the_site_loads_in_headless_chromium(site, tmp_path):
    check = _CHECK.replace("PAGES", json.dumps(list(PAGES)))

    class Handler(http.server.SimpleHTTPRequestHandler):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, directory=str(site), **kwargs)

        def do_GET(self):  # noqa: N802 (http.server's name)
            if self.path == "/__check__.html":
                body = check.encode()
                self.send_response(200)
                self.send_header("Content-Type", "text/html; charset=utf-8")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)
                return
            super().do_GET()

        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        url = f"http://127.0.0.1:{server.server_address[1]}/__check__.html"
        dom, errors = open_in_chromium(url, tmp_path, budget_ms=60000, timeout=180)
    finally:
        server.shutdown()
        server.server_close()
    start, end = dom.find('<pre id="out">'), dom.find("</pre>")
    assert start >= 0 and end > start, errors
    import html as html_module

    result = json.loads(html_module.unescape(dom[start + len('<pre id="out">') : end]))
    assert sorted(result) == sorted(PAGES)
    for page, seen in result.items():
        assert seen["title"], page
        assert seen["broken"] == [], page
    assert "cranedrake" in result["index.html"]["title"]
    assert result["auto_examples/plot_stability_chart.html"]["images"] >= 1
    assert errors == []
