"""Shared fixtures: the `rotpend` command line (to compare the package against) and scratch folders."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def _binary() -> pathlib.Path:
    given = os.environ.get("ROTPEND_BIN")
    path = pathlib.Path(given) if given else REPO / "target" / "release" / "rotpend"
    if not path.is_file():
        pytest.fail(f"the rotpend binary is needed to compare against: build it (cargo build --release) or set ROTPEND_BIN (looked at {path})")
    return path


@pytest.fixture(scope="session")
def cli():
    """Runs `rotpend ARGS…` in a folder; returns the CompletedProcess."""
    binary = _binary()

    def run(args, cwd, check=True):
        done = subprocess.run([str(binary), *args], cwd=cwd, capture_output=True, text=True)
        if check and done.returncode != 0:
            raise AssertionError(f"rotpend {' '.join(args)} failed: {done.stderr}")
        return done

    return run
