"""Shared fixtures: the command line tool built from the same clone, to compare against."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[3]


def cli_path() -> Path:
    """The CLI binary: $MOVING_MASS_CLI, or target/release/moving-mass of this clone."""
    env = os.environ.get("MOVING_MASS_CLI")
    if env:
        return Path(env)
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    if not target.is_absolute():
        target = REPO / target
    return target / "release" / "moving-mass"


@pytest.fixture(scope="session")
def cli():
    """Runs the CLI with arguments; returns the completed process (stdout/stderr as text)."""
    path = cli_path()
    if not path.exists():
        pytest.fail(f"{path} not found: run `cargo build --release -p moving-mass-cli` first")

    def run(*args, check=True):
        p = subprocess.run([str(path), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"moving-mass {' '.join(map(str, args))}: exit {p.returncode}: {p.stderr}")
        return p

    return run
