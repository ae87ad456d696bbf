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


@pytest.fixture(scope="session")
def cli():
    """Run the praxis CLI; returns the CompletedProcess (text)."""
    binary = _cli()

    def run(*args, check=True):
        p = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True)
        if check and p.returncode != 0:
            raise AssertionError(f"praxis {' '.join(map(str, args))} failed: {p.stderr}")
        return p

    return run
