"""Shared fixtures: the `boxgrasp` command-line binary (built with cargo when missing), and
small arrays."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `boxgrasp` binary of this checkout: $BOXGRASP_CLI, else `cargo build --release`."""
    if "BOXGRASP_CLI" in os.environ:
        return pathlib.Path(os.environ["BOXGRASP_CLI"])
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "boxgrasp-cli"], cwd=REPO, check=True
    )
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    return target / "release" / "boxgrasp"


@pytest.fixture
def box_points() -> np.ndarray:
    """A 12 x 8 x 5 cm grid of points, metres, resting on z = 0."""
    x, y, z = np.meshgrid(
        np.linspace(0, 0.12, 13), np.linspace(0, 0.08, 9), np.linspace(0, 0.05, 6), indexing="ij"
    )
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])
