"""Shared fixtures: the command-line tool the module is compared with."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _binary():
    given = os.environ.get("TWOTAIL_BIN")
    path = pathlib.Path(given) if given else REPO / "target" / "release" / "twotail"
    if not path.is_file():
        pytest.fail(
            f"the twotail command-line tool is not at {path}: build it with "
            "`cargo build --release` (or set TWOTAIL_BIN) before running these tests"
        )
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI in a folder; returns the completed process."""
    binary = _binary()

    def run(*args, cwd, check=True):
        done = subprocess.run(
            [str(binary), *map(str, args)], cwd=cwd, capture_output=True, text=True
        )
        if check and done.returncode != 0:
            raise AssertionError(f"twotail {' '.join(map(str, args))}: {done.stderr}")
        return done

    return run


@pytest.fixture(scope="session")
def repo():
    return REPO
