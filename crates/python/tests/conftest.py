"""Shared fixtures: the `rotpend` command line (to compare the package against) and scratch folders."""

import os
import pathlib
import subprocess

import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]


def _binary() -> pathlib.Path:
    given = os.environ.get("ROTPEND_BIN")
    # `cargo build --release`'s, else the one the README's test command builds (profile `ci`).
    candidates = [pathlib.Path(given)] if given else [REPO / "target" / p / "rotpend" for p in ("release", "ci")]
    for path in candidates:
        if path.is_file():
            return path
    looked = ", ".join(str(p) for p in candidates)
    pytest.fail(f"the rotpend binary is needed to compare against: build it (cargo build --release) or set ROTPEND_BIN (looked at {looked})")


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
