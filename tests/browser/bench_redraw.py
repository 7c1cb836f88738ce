"""The explorer's redraw latency, measured from the browser (not a test):
20 moves of a slider by real key presses, each timed from the input event
to the map drawn with the answer, on the default 101 x 191 map.

    python tests/browser/bench_redraw.py [MOVES]

prints the median and the worst, in ms.
"""

import statistics
import sys

from explorer import Explorer


def main(moves=20):
    with Explorer() as x:
        slider = x.page.locator('[aria-label="tails.radius_um slider"]')
        slider.focus()
        latencies = []
        for k in range(moves):
            n = x.draws()
            x.page.keyboard.press("ArrowRight" if k % 2 == 0 else "ArrowLeft")
            x.wait_draws(n + 1)
            latencies.append(x.js("window.twotail.draws.at(-1).ms"))
        points = x.js("window.twotail.draws.at(-1).points")
        assert x.console == [], x.console
    print(f"{moves} slider moves on a {points}-point map: median {statistics.median(latencies):.1f} ms, "
          f"worst {max(latencies):.1f} ms (from the input event to the map drawn)")
    print("each:", " ".join(f"{v:.0f}" for v in latencies))


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 20)
