"""Shared fixtures: the `boxgrasp` command-line binary (built with cargo when missing or older
than the sources), and small arrays."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

REPO = pathlib.Path(__file__).resolve().parents[2]


def _newest_source_mtime() -> float:
    """The newest modification time of what the CLI is built from."""
    files = [REPO / "Cargo.toml", REPO / "Cargo.lock"]
    for crate in (REPO / "crates").iterdir():
        files.append(crate / "Cargo.toml")
        files.extend(p for p in (crate / "src").rglob("*") if p.is_file())
    return max(p.stat().st_mtime for p in files if p.exists())


@pytest.fixture(scope="session")
def cli() -> pathlib.Path:
    """The `boxgrasp` binary of this checkout: $BOXGRASP_CLI, else the release binary that
    `cargo test --release` left in the target folder when it is newer than every source, else
    `cargo build --release`. (`cargo build -p boxgrasp-cli` alone would rebuild the CLI for
    minutes: its features differ from the test build's.)"""
    if "BOXGRASP_CLI" in os.environ:
        return pathlib.Path(os.environ["BOXGRASP_CLI"])
    target = pathlib.Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    binary = target / "release" / "boxgrasp"
    if binary.exists() and binary.stat().st_mtime >= _newest_source_mtime():
        return binary
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "boxgrasp-cli"], cwd=REPO, check=True
    )
    return binary


@pytest.fixture
def box_points() -> np.ndarray:
    """A 12 x 8 x 5 cm grid of points, metres, resting on z = 0."""
    x, y, z = np.meshgrid(
        np.linspace(0, 0.12, 13), np.linspace(0, 0.08, 9), np.linspace(0, 0.05, 6), indexing="ij"
    )
    return np.column_stack([x.ravel(), y.ravel(), z.ravel()])
