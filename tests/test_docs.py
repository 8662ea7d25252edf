"""The Sphinx docs build offline with warnings as errors (pages are executed), and
render in a real browser: headless Chromium typesets every equation with the local
MathJax, loads every image, and logs no errors."""

import functools
import http.server
import os
import pathlib
import re
import subprocess
import sys
import threading

import pytest

DOCS = pathlib.Path(__file__).parents[1] / "docs"
CHROMIUM = os.environ.get("CTRLFRIC_CHROMIUM", "/usr/bin/chromium")
#: Chromium flags for a closed network (no background connections) as root in CI
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync"]
#: text that must not appear on a built page: leaked warnings, build paths, stray reprs
LEAKS = re.compile(r"UserWarning|RuntimeWarning|DeprecationWarning|site-packages|/work/|"
                   r"/tmp/|\bText\(|<Figure size|<matplotlib\.|\[<matplotlib")


@pytest.fixture(scope="module")
def html(tmp_path_factory):
    pytest.importorskip("sphinx")
    pytest.importorskip("myst_nb")
    out = tmp_path_factory.mktemp("docs")
    env = dict(os.environ)
    env.pop("MPLBACKEND", None)          # myst-nb captures figures with its own backend
    env.pop("CTRLFRIC_INTERSPHINX", None)  # no network
    proc = subprocess.run(
        [sys.executable, "-m", "sphinx", "-W", "--keep-going", "-q", "-b", "html",
         "-d", str(out / "doctrees"), str(DOCS), str(out / "html")],
        capture_output=True, text=True, env=env, timeout=1500)
    assert proc.returncode == 0, proc.stderr[-4000:]
    return out / "html"


@pytest.mark.slow
def test_docs_build_without_warnings(html):
    assert (html / "gallery" / "fig16_comparison.html").exists()
    assert (html / "_static" / "mathjax" / "tex-chtml.js").exists()
    for page in html.rglob("*.html"):
        text = page.read_text(encoding="utf-8")
        assert "cdn.jsdelivr" not in text and "mathjax@" not in text, f"CDN MathJax in {page}"


def _pages(html):
    skip = {"search.html", "genindex.html", "py-modindex.html"}
    return sorted(p.relative_to(html).as_posix() for p in html.rglob("*.html")
                  if p.name not in skip and "_static" not in p.parts)


#: the page's text without the elements of ``selector``, after MathJax has typeset it
TEXT_WITHOUT = """(selector) => {
  const clone = document.body.cloneNode(true);
  clone.querySelectorAll(selector).forEach(e => e.remove());
  return clone.innerText;
}"""


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    def log_message(self, *args):
        pass


@pytest.mark.slow
def test_docs_render_in_headless_chromium(html):
    if not os.path.exists(CHROMIUM):
        pytest.fail(f"{CHROMIUM} is missing: install Debian's chromium (.ci/run does) or set "
                    "CTRLFRIC_CHROMIUM to a Chromium binary")
    sync_api = pytest.importorskip("playwright.sync_api")
    handler = functools.partial(_QuietHandler, directory=str(html))
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    base = f"http://127.0.0.1:{server.server_address[1]}/"
    problems, typeset = [], {}
    try:
        with sync_api.sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS,
                                         headless=True)
            page = browser.new_page()
            current = {}
            page.on("console", lambda msg: msg.type == "error" and problems.append(
                f"{current['name']}: console error: {msg.text}"))
            page.on("pageerror", lambda err: problems.append(f"{current['name']}: {err}"))
            # (a request cut short by the next navigation, like a favicon, is not a failure)
            page.on("requestfailed", lambda req: req.failure != "net::ERR_ABORTED"
                    and problems.append(f"{current['name']}: failed to load {req.url}"))
            page.on("response", lambda resp: resp.status >= 400 and problems.append(
                f"{current['name']}: HTTP {resp.status} for {resp.url}"))
            for name in _pages(html):
                current["name"] = name
                page.goto(base + name, wait_until="load")
                has_math = page.evaluate("() => !!document.querySelector('.math')")
                if has_math:
                    page.wait_for_function("() => window.MathJax && MathJax.startup && "
                                           "MathJax.startup.promise", timeout=20000)
                    page.evaluate("() => MathJax.startup.promise")
                    typeset[name] = page.evaluate(
                        "() => document.querySelectorAll('mjx-container').length")
                    if page.evaluate("() => document.querySelectorAll('mjx-merror').length"):
                        problems.append(f"{name}: MathJax reports a TeX error")
                prose = page.evaluate(TEXT_WITHOUT, "pre, code, script, style, mjx-container")
                for raw in (r"\[", r"\(", "$$"):
                    if raw in prose:
                        problems.append(f"{name}: raw math {raw!r} left on the page")
                # what the reader sees, executed outputs included, without the code cells
                shown = page.evaluate(TEXT_WITHOUT, ".cell_input, script, style")
                leak = LEAKS.search(shown)
                if leak:
                    at = shown[max(leak.start() - 80, 0):leak.end() + 80]
                    problems.append(f"{name}: leaked {leak.group(0)!r}: ...{at}...")
                broken = page.evaluate("() => Array.from(document.images).filter(i => "
                                       "!(i.complete && i.naturalWidth > 0)).map(i => i.src)")
                problems += [f"{name}: image does not load: {src}" for src in broken]
            browser.close()
    finally:
        server.shutdown()
    assert not problems, "\n".join(problems[:40])
    # the theory page states the paper's equations 1-26, all typeset
    assert typeset.get("theory.html", 0) >= 26, typeset
    theory = (html / "theory.html").read_text(encoding="utf-8")
    for number in range(1, 27):
        assert rf"\tag{{{number}}}" in theory, f"Eq. {number} missing from the theory page"

