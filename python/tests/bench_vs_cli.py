"""The Python face's cost against the command line's, for the same study
writing no picture: each study's best of 5 (runs interleaved), as the
command line's whole process, as a Python process that imports twotail and
calls it, and as the call alone inside Python. Not a test (pytest does not
collect it); run it with the module installed and the CLI built:

    TWOTAIL_BIN=target/release/twotail python python/tests/bench_vs_cli.py
"""

import os
import subprocess
import sys
import tempfile
import time

import twotail

BIN = os.environ.get("TWOTAIL_BIN", "target/release/twotail")
STUDIES = {
    "sweep 201x400": (
        ["sweep", "--ratio", "1:2:201", "--freq", "1:20:400", "--no-plot", "--out", "s.csv"],
        "twotail.sweep('1:2:201', '1:20:400', progress=False)",
    ),
    "fit defaults": (["fit", "--no-plot", "--out", "fit.json"], "twotail.fit()"),
}


def seconds(run):
    start = time.perf_counter()
    run()
    return time.perf_counter() - start


def main():
    binary = os.path.abspath(BIN)
    with tempfile.TemporaryDirectory() as folder:
        for name, (args, call) in STUDIES.items():
            cli, process, inside = [], [], []
            for _ in range(5):
                run = lambda cmd: subprocess.run(cmd, check=True, capture_output=True, cwd=folder)
                cli.append(seconds(lambda: run([binary, *args])))
                process.append(seconds(lambda: run([sys.executable, "-c", f"import twotail; {call}"])))
                inside.append(seconds(lambda: eval(call)))
            c = min(cli)
            print(
                f"{name}: CLI {c:.3f} s; Python process {min(process):.3f} s "
                f"({min(process) / c:.2f} x); the call alone {min(inside):.3f} s ({min(inside) / c:.2f} x)"
            )
    start = seconds(lambda: subprocess.run([sys.executable, "-c", "import twotail"], check=True))
    print(f"a Python process that only imports twotail (numpy with it): {start:.3f} s")


if __name__ == "__main__":
    main()
