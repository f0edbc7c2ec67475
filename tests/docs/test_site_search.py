"""The documentation site works in a real browser, served from this machine alone: its search
finds pages, and its math is rendered by the KaTeX it serves itself.

The site is built with ``mkdocs build --strict``, served on 127.0.0.1 by ``http.server`` in a
thread, and driven in Debian's headless Chromium through ChromeDriver's W3C WebDriver HTTP
interface (plain ``urllib``: no client library, nothing downloaded). Chromium resolves no
host but 127.0.0.1, so a page that needed a CDN would show it.
"""

import contextlib
import functools
import http.server
import json
import os
import pathlib
import shutil
import socket
import subprocess
import sys
import threading
import time
import urllib.error
import urllib.request

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
CHROMEDRIVER = shutil.which("chromedriver")
ELEMENT = "element-6066-11e4-a52e-4f735466cecf"     # the W3C WebDriver element key

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(CHROMIUM is None or CHROMEDRIVER is None,
                       reason="needs Debian's chromium and chromium-driver "
                              "(apt-get install -y chromium chromium-driver)"),
]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    """The built site's folder (mkdocs comes with the docs extra: pip install '.[docs]')."""
    out = tmp_path_factory.mktemp("site")
    env = {**os.environ, "PYTHONPATH": str(ROOT), "NO_MKDOCS_2_WARNING": "1"}
    built = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "-q", "-d",
                            str(out)], cwd=ROOT, env=env, capture_output=True, text=True,
                           timeout=600)
    assert built.returncode == 0, ("mkdocs build failed (is the docs extra installed?):\n"
                                   + built.stderr[-3000:])
    return out


@pytest.fixture(scope="module")
def base_url(site):
    """The site served on 127.0.0.1 from a thread."""
    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0),
                                             functools.partial(Quiet, directory=str(site)))
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    yield f"http://127.0.0.1:{server.server_address[1]}"
    server.shutdown()
    server.server_close()


class WebDriver:
    """The few W3C WebDriver commands the tests need, over HTTP to a ChromeDriver."""

    def __init__(self, url: str):
        self.url = url
        self.session = None

    def _call(self, method: str, path: str, body=None):
        data = None if body is None else json.dumps(body).encode()
        request = urllib.request.Request(self.url + path, data=data, method=method,
                                         headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(request, timeout=60) as response:
                return json.loads(response.read() or b"{}").get("value")
        except urllib.error.HTTPError as error:
            raise AssertionError(f"WebDriver {method} {path}: {error.read()[:2000]!r}") from None

    def start(self, user_data_dir: pathlib.Path):
        flags = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic",
                 "--no-first-run", "--disable-background-networking",
                 "--disable-component-update", "--disable-sync",
                 f"--user-data-dir={user_data_dir}", "--window-size=1280,900",
                 # Every host but this machine fails to resolve: no CDN can hide.
                 "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1"]
        capabilities = {"alwaysMatch": {"browserName": "chrome", "goog:chromeOptions": {
            "binary": CHROMIUM, "args": flags}}}
        self.session = self._call("POST", "/session", {"capabilities": capabilities})[
            "sessionId"]

    def command(self, method: str, path: str, body=None):
        return self._call(method, f"/session/{self.session}{path}", body)

    def get(self, url: str):
        self.command("POST", "/url", {"url": url})

    def find(self, css: str) -> str:
        return self.command("POST", "/element", {"using": "css selector", "value": css})[ELEMENT]

    def script(self, source: str, *args):
        return self.command("POST", "/execute/sync", {"script": source, "args": list(args)})

    def wait_for(self, source: str, timeout: float = 30.0):
        """Poll a script until it returns something true; return that."""
        deadline = time.monotonic() + timeout
        while True:
            value = self.script(source)
            if value or time.monotonic() > deadline:
                return value
            time.sleep(0.2)


@pytest.fixture(scope="module")
def browser(tmp_path_factory):
    port = _free_port()
    driver = subprocess.Popen([CHROMEDRIVER, f"--port={port}"], stdout=subprocess.DEVNULL,
                              stderr=subprocess.DEVNULL)
    web = WebDriver(f"http://127.0.0.1:{port}")
    try:
        deadline = time.monotonic() + 30
        while True:
            with contextlib.suppress(OSError, AssertionError):
                if web._call("GET", "/status").get("ready"):
                    break
            assert time.monotonic() < deadline, "chromedriver did not start"
            time.sleep(0.2)
        web.start(tmp_path_factory.mktemp("chromium-profile"))
        yield web
        with contextlib.suppress(Exception):
            web.command("DELETE", "")
    finally:
        driver.terminate()
        driver.wait(timeout=30)


RESOURCES = "return performance.getEntriesByType('resource').map(e => e.name)"


def test_search_finds_pages(browser, base_url):
    browser.get(base_url + "/")
    field = browser.find("input.md-search__input")
    browser.command("POST", f"/element/{field}/click", {})
    browser.command("POST", f"/element/{field}/value", {"text": "dispersion"})
    results = browser.wait_for(
        "const items = document.querySelectorAll('.md-search-result__item');"
        "return items.length ? Array.from(items, i => [i.querySelector('a').href,"
        " i.textContent]) : null")
    assert results, "no search results appeared for 'dispersion'"
    assert len(results) >= 3
    assert all(href.startswith(base_url) for href, _ in results)
    assert any("dispersion" in text.lower() for _, text in results)
    meta = browser.script("return document.querySelector('.md-search-result__meta')"
                          ".textContent")
    assert "matching" in meta.lower()
    assert all(url.startswith(base_url) for url in browser.script(RESOURCES))


@pytest.mark.parametrize("page", ["physics", "frames", "verification"])
def test_math_is_rendered_by_the_sites_own_katex(browser, base_url, page):
    browser.get(f"{base_url}/{page}/")
    rendered = browser.wait_for(
        "const math = document.querySelectorAll('.arithmatex');"
        "const done = document.querySelectorAll('.arithmatex .katex');"
        "return math.length && done.length === math.length ? done.length : 0")
    total = browser.script("return document.querySelectorAll('.arithmatex').length")
    assert total > 0 and rendered == total, f"{rendered} of {total} formulas rendered"
    assert browser.script("return document.querySelectorAll('.katex-error').length") == 0
    # Display math is typeset as KaTeX's display blocks, in its own fonts.
    assert browser.script("return document.querySelectorAll('.katex-display').length") > 0
    assert browser.wait_for("return document.fonts.check('16px KaTeX_Main')")
    resources = browser.script(RESOURCES)
    assert any(url.endswith("javascripts/katex/katex.min.js") for url in resources)
    assert all(url.startswith(base_url) for url in resources), [
        url for url in resources if not url.startswith(base_url)]
