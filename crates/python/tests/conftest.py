"""Shared fixtures: the repository's data, the command-line binary, seeded point sets."""

import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[3]
DATA = REPO / "data"
EXAMPLES = REPO / "examples"


@pytest.fixture(scope="session")
def repo():
    return REPO


@pytest.fixture(scope="session")
def cli():
    """The `tetcloud` binary: $TETCLOUD_CLI, else target/release/tetcloud, else built by
    `cargo build --release` (the comparisons need the command line itself, not a copy of its
    code)."""
    env = os.environ.get("TETCLOUD_CLI")
    if env:
        return pathlib.Path(env)
    binary = REPO / "target" / "release" / "tetcloud"
    if not binary.exists():
        cargo = shutil.which("cargo")
        if cargo is None:
            pytest.fail("cargo is needed to build the tetcloud CLI for the comparisons (or set TETCLOUD_CLI)")
        subprocess.run([cargo, "build", "--release", "--bin", "tetcloud"], cwd=REPO, check=True)
    return binary


def run_cli(cli, *args):
    """Runs the CLI; returns (stdout, stderr), failing the test on a non-zero exit."""
    done = subprocess.run([str(cli), *map(str, args)], capture_output=True, text=True)
    assert done.returncode == 0, f"tetcloud {' '.join(map(str, args))} failed:\n{done.stderr}"
    return done.stdout, done.stderr


@pytest.fixture
def rng():
    return np.random.default_rng(20261101)


@pytest.fixture
def cloud(rng):
    """2000 uniform points in the unit cube and a smooth field on them."""
    pts = rng.random((2000, 3))
    f = np.exp(-8.0 * ((pts - 0.5) ** 2).sum(axis=1))
    return pts, f
