"""The HTML report in a real browser: headless Chromium, driven over the DevTools protocol.

Chromium is started with ``--remote-debugging-pipe``: the protocol runs over two inherited file
descriptors (3: commands in, 4: events out, NUL-separated JSON), so no websocket library and no
network port are needed. The page is loaded from file://, and the test asserts what a reader
would see: every formula and figure has a layout size, nothing spills sideways at laptop width,
no console errors, no request that leaves the file.
"""
from __future__ import annotations

import json
import os
import select
import shutil
import subprocess
import time
from pathlib import Path

import pytest

from nhstudy.report import write_report
from nhstudy.report.example import sleigh_records

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser") or shutil.which("google-chrome")
pytestmark = pytest.mark.skipif(CHROMIUM is None, reason="Chromium is not installed (Debian package "
                                                         "'chromium'; .ci/run installs it)")


class Browser:
    """A minimal DevTools-protocol client over --remote-debugging-pipe."""

    def __init__(self, profile: Path):
        to_r, self._to_w = os.pipe()          # we write commands; Chromium reads fd 3
        self._from_r, from_w = os.pipe()      # Chromium writes fd 4; we read events

        def child_fds():
            os.dup2(to_r, 3)
            os.dup2(from_w, 4)

        self.proc = subprocess.Popen(
            [CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
             "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-extensions",
             "--disable-default-apps", "--mute-audio", f"--user-data-dir={profile}",
             "--remote-debugging-pipe", "about:blank"],
            pass_fds=(3, 4), preexec_fn=child_fds, stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_r)
        os.close(from_w)
        self._buf = b""
        self._id = 0
        self.events: list[dict] = []

    def _read_message(self, deadline: float) -> dict:
        while b"\0" not in self._buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("Chromium did not answer in time")
            ready, _, _ = select.select([self._from_r], [], [], left)
            if ready:
                chunk = os.read(self._from_r, 1 << 20)
                if not chunk:
                    raise RuntimeError("Chromium closed the DevTools pipe")
                self._buf += chunk
        raw, _, self._buf = self._buf.partition(b"\0")
        return json.loads(raw)

    def send(self, method: str, params: dict | None = None, session: str | None = None,
             timeout: float = 30.0) -> dict:
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._to_w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + timeout
        while True:
            m = self._read_message(deadline)
            if m.get("id") == self._id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_for(self, method: str, timeout: float = 30.0) -> dict:
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(i)
        deadline = time.monotonic() + timeout
        while True:
            m = self._read_message(deadline)
            if m.get("method") == method:
                return m
            self.events.append(m)

    def close(self):
        try:
            self.send("Browser.close", timeout=5)
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._to_w)
        os.close(self._from_r)


MEASURE = """(() => {
  const box = e => { const r = e.getBoundingClientRect(); return [r.width, r.height]; };
  const maths = [...document.querySelectorAll('math')];
  const svgs = [...document.querySelectorAll('svg')];
  const tall = [...document.querySelectorAll('math mtable')].map(box);
  const frac = document.querySelector('mfrac');
  return {
    maths: maths.map(box), svgs: svgs.map(box), tables: tall,
    mathDisplay: maths.length ? getComputedStyle(maths[0]).display : null,
    fracIsMath: frac ? getComputedStyle(frac).display : null,
    scrollWidth: document.documentElement.scrollWidth, innerWidth: window.innerWidth,
    spill: [...document.querySelectorAll('main *')].filter(e => e.getBoundingClientRect().right
             > window.innerWidth + 1).slice(0, 5).map(e => e.tagName + '.' + e.className),
    title: document.title, sections: [...document.querySelectorAll('section')].map(s => s.id),
    navVisible: box(document.querySelector('nav.toc'))[0] > 0,
  };
})()"""



pytestmark = [pytestmark, pytest.mark.usefixtures("strict_templates")]

@pytest.fixture(scope="module")
def page(tmp_path_factory):
    out = tmp_path_factory.mktemp("browser")
    records = sleigh_records(out)
    html = write_report(records, out, {"html"})["html"]
    browser = Browser(tmp_path_factory.mktemp("profile"))
    try:
        target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.send(f"{domain}.enable", session=session)
        browser.send("Emulation.setDeviceMetricsOverride",
                     {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False}, session=session)
        browser.send("Page.navigate", {"url": html.resolve().as_uri()}, session=session)
        browser.wait_for("Page.loadEventFired")
        result = browser.send("Runtime.evaluate", {"expression": MEASURE, "returnByValue": True},
                              session=session)["result"]["value"]
        # a narrow window too: the layout must still not spill sideways
        browser.send("Emulation.setDeviceMetricsOverride",
                     {"width": 420, "height": 800, "deviceScaleFactor": 1, "mobile": False}, session=session)
        narrow = browser.send("Runtime.evaluate", {"expression": MEASURE, "returnByValue": True},
                              session=session)["result"]["value"]
        time.sleep(0.2)      # let late console messages arrive
        browser.send("Runtime.evaluate", {"expression": "1"}, session=session)
        events = list(browser.events)
    finally:
        browser.close()
    result["expected_svgs"] = len(records["figures"]) + 1     # + the stability chart
    return result, narrow, events, html


def test_every_formula_has_a_layout_size(page):
    result, _, _, _ = page
    assert result["mathDisplay"] in ("block math", "inline math", "block", "math")  # rendered as MathML
    assert result["fracIsMath"] in ("block math", "math", "block"), result["fracIsMath"]
    assert len(result["maths"]) > 30
    empty = [i for i, (w, h) in enumerate(result["maths"]) if w <= 1 or h <= 1]
    assert not empty, f"{len(empty)} <math> elements have no size"
    # a 3×3 matrix is a real table: taller than one line of text
    assert max(h for _, h in result["tables"]) > 40


def test_every_figure_has_a_layout_size(page):
    result, _, _, _ = page
    assert len(result["svgs"]) == result["expected_svgs"]
    for w, h in result["svgs"]:
        assert w > 200 and h > 100, (w, h)


def test_no_console_errors_and_nothing_fetched_from_outside(page):
    _, _, events, html = page
    errors = []
    for e in events:
        m, p = e.get("method"), e.get("params", {})
        if m == "Runtime.exceptionThrown":
            errors.append(p["exceptionDetails"].get("text"))
        elif m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert", "warning"):
            errors.append(str(p.get("args")))
        elif m == "Log.entryAdded" and p["entry"].get("level") in ("error", "warning"):
            errors.append(p["entry"].get("text"))
        elif m == "Network.loadingFailed":
            errors.append(f"failed to load: {p.get('errorText')}")
    assert not errors, errors
    requested = [e["params"]["request"]["url"] for e in events if e.get("method") == "Network.requestWillBeSent"]
    assert requested and all(u.startswith(("file:", "data:", "about:")) for u in requested), requested


def test_nothing_spills_sideways_and_sections_are_navigable(page):
    result, narrow, _, _ = page
    assert result["scrollWidth"] <= result["innerWidth"], "the page scrolls sideways at 1280 px"
    assert narrow["scrollWidth"] <= narrow["innerWidth"] + 1, f"the page scrolls sideways at 420 px: {narrow['spill']}"
    assert result["navVisible"]
    assert result["sections"][0] == "summary" and "claims" in result["sections"]
    assert result["title"].startswith("Chaplygin sleigh")
