"""Shared fixtures: the praxis CLI (the Rust side the Python package is checked against)."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _cli() -> Path:
    if os.environ.get("PRAXIS_BIN"):
        return Path(os.environ["PRAXIS_BIN"])
    for profile in ("debug", "release", "dist"):
        p = ROOT / "target" / profile / "praxis"
        if p.exists():
            return p
    raise RuntimeError(
        "the praxis binary is needed to compare with the Rust side: run `cargo build -p praxis` or set PRAXIS_BIN"
    )


def _runner(binary: Path):
    def run(*args, check=True):
        p = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"praxis {' '.join(map(str, args))} failed: {p.stderr}")
        return p

    return run


@pytest.fixture(scope="session")
def cli():
    """Run the praxis CLI; returns the CompletedProcess (text)."""
    return _runner(_cli())


@pytest.fixture(scope="session")
def train_cli():
    """The CLI that trains what a test then evaluates with `cli`: `PRAXIS_TRAIN_BIN` where
    set (CI runs the viewer tests with its unoptimised viewer build as PRAXIS_BIN and trains
    with its optimised test build; run folders are the same for both), else `cli`'s."""
    train_bin = os.environ.get("PRAXIS_TRAIN_BIN")
    return _runner(Path(train_bin) if train_bin else _cli())
