"""The explorer (`twotail serve`) in a real browser: headless Chromium driven
by Playwright, with the page's own input events.

Shared by the browser test (test_explorer.py) and the redraw benchmark
(bench_redraw.py). TWOTAIL_BIN names the binary (default: the release
build of this checkout), CHROMIUM the browser (default /usr/bin/chromium).
"""

import os
import pathlib
import subprocess
import time

from playwright.sync_api import sync_playwright

ROOT = pathlib.Path(__file__).resolve().parents[2]
BIN = os.environ.get("TWOTAIL_BIN", str(ROOT / "target" / "release" / "twotail"))
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")
# Without the background-networking flags Chromium keeps reaching for
# Google's hosts, which a closed network refuses.
FLAGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"]


class Explorer:
    """A `twotail serve --port 0` and a Chromium page on it."""

    def __enter__(self):
        self.server = subprocess.Popen([BIN, "serve", "--port", "0"], stdout=subprocess.PIPE, text=True)
        self.url = self.server.stdout.readline().split()[3]
        self.pw = sync_playwright().start()
        self.browser = self.pw.chromium.launch(executable_path=CHROMIUM, args=FLAGS)
        self.context = self.browser.new_context(viewport={"width": 1500, "height": 1180}, accept_downloads=True)
        self.page = self.context.new_page()
        self.console = []
        self.page.on("console", lambda m: self.console.append(f"{m.type}: {m.text}") if m.type == "error" else None)
        self.page.on("pageerror", lambda e: self.console.append(f"pageerror: {e}"))
        self.page.goto(self.url)
        self.wait_draws(1)
        return self

    def __exit__(self, *exc):
        self.browser.close()
        self.pw.stop()
        self.server.terminate()
        self.server.wait(timeout=10)

    def js(self, expression):
        """The value of `expression` in the page (evaluated by the
        browser's debugger, which the page's policy does not restrict)."""
        return self.page.evaluate(f"() => ({expression})")

    def wait(self, expression, timeout=30.0):
        start = time.time()
        while not self.js(expression):
            if time.time() - start > timeout:
                raise TimeoutError(expression)
            time.sleep(0.01)

    def draws(self):
        return self.js("window.twotail.draws.length")

    def wait_draws(self, n, timeout=30.0):
        self.wait(f"window.twotail.draws.length >= {n}", timeout)

    def setting(self, path):
        return self.page.locator(f'[id="set-{path}"]')

    def type_setting(self, path, text):
        """Replaces a setting's value by typing it, as a user does."""
        box = self.setting(path)
        box.click()
        self.page.keyboard.press("Control+A")
        self.page.keyboard.type(text)

    def reversal_table(self):
        return self.js("[...document.querySelectorAll('#reversal-table tbody tr')]"
                       ".map(r => [...r.cells].map(c => c.textContent))")

    def map_pixels(self):
        return self.js("document.getElementById('map').toDataURL()")


def cli_reversal_table(*args):
    """`twotail reversal` (the default grid) as [ratio, cell] rows."""
    text = subprocess.run([BIN, "reversal", *args], capture_output=True, text=True, check=True).stdout
    rows = []
    for line in text.splitlines()[2:]:
        ratio, cell = line.strip().split(None, 1)
        rows.append([ratio, cell.strip()])
    return rows
