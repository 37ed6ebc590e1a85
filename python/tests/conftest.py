"""Shared fixtures: the repository, and the Rust programs the bindings are compared with,
built (release, as the wheel) by cargo on first use."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


@pytest.fixture(scope="session")
def rust_programs() -> dict[str, Path]:
    """`sea-sim` and `sea-impedance-replay` (python/replay), release builds: the Rust side of
    the bit-for-bit comparisons, independent of the bindings. Built as `cargo xtask` builds
    `sea-sim` (the replay program adds no dependency feature), so that a target dir that has
    it, or the wheel's dependencies, builds little."""
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "sea-sim", "-p", "sea-impedance-replay"],
        cwd=REPO,
        check=True,
    )
    release = _target_dir() / "release"
    return {"sea-sim": release / "sea-sim", "replay": release / "sea-impedance-replay"}
