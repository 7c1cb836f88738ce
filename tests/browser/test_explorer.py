"""The explorer in headless Chromium: real input events, the map and its
reversal frequencies against the CLI's, an out-of-range value, the
export's command line against the downloaded CSV, a point, the console.

TWOTAIL_SCREENSHOT=PATH also saves the default view there (the README's
picture, docs/explorer.png).
"""

import os
import pathlib
import subprocess
import tempfile

from explorer import BIN, Explorer, cli_reversal_table


def test_the_explorer_in_a_browser():
    with Explorer() as x:
        shot = os.environ.get("TWOTAIL_SCREENSHOT")
        if shot:
            x.page.screenshot(path=shot, full_page=False)
        # The default view: the CLI's reversal frequencies, digit for digit.
        assert x.reversal_table() == cli_reversal_table()
        before = x.map_pixels()

        # A setting typed in: the map changes and matches the CLI again.
        n = x.draws()
        x.type_setting("tails.radius_um", "2.5")
        x.wait_draws(n + 1)
        x.wait("document.querySelector('#reversal-table td') !== null")
        assert x.map_pixels() != before
        assert x.reversal_table() == cli_reversal_table("--set", "tails.radius_um=2.5")

        # A slider moved with the keyboard redraws the map.
        n, pixels = x.draws(), x.map_pixels()
        x.page.locator('[aria-label="tails.youngs_modulus_pa slider"]').focus()
        for _ in range(5):
            x.page.keyboard.press("ArrowRight")
        x.wait_draws(n + 1)
        x.wait(f"window.twotail.draws.at(-1).inputAt >= window.twotail.state.inputAt")
        assert x.map_pixels() != pixels
        x.type_setting("tails.youngs_modulus_pa", "580000000")
        x.wait_draws(x.draws() + 1)

        # An out-of-range value: the library's message beside the control
        # (Chromium logs the HTTP 400 that carries it: that line alone is
        # expected on the console).
        logged = len(x.console)
        x.type_setting("tails.radius_um", "-1")
        slot = x.page.locator('.error[data-for="tails.radius_um"]')
        slot.wait_for(state="visible")
        assert slot.text_content() == "tails.radius_um = -1 is out of range: expected a value in [1e-3, 1e3]"
        n = x.draws()
        x.type_setting("tails.radius_um", "2.5")
        x.wait_draws(n + 1)
        assert slot.text_content() == ""
        refused = "error: Failed to load resource: the server responded with a status of 400 (Bad Request)"
        assert set(x.console[logged:]) <= {refused}, x.console
        del x.console[logged:]

        # The export's command line reproduces the downloaded CSV.
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            for button, name in [("csv", "downloaded.csv"), ("robot", "robot.json")]:
                with x.page.expect_download() as dl:
                    x.page.click(f'[data-export="{button}"]')
                dl.value.save_as(d / name)
            x.wait("document.getElementById('command').textContent.includes('--config robot.json')")
            command = x.js("document.getElementById('command').textContent").split()
            assert command[0] == "twotail"
            subprocess.run([BIN, *command[1:]], cwd=d, check=True, capture_output=True)
            assert (d / "map.csv").read_bytes() == (d / "downloaded.csv").read_bytes()

        # A click on the map opens that point, with its strobe.
        box = x.page.locator("#map").bounding_box()
        x.page.mouse.click(box["x"] + box["width"] * 0.4, box["y"] + box["height"] * 0.5)
        x.page.locator("#strobe").wait_for(state="visible")
        assert "velocity (µm/s)" in x.page.locator("#point-out").text_content()

        assert x.console == [], x.console
