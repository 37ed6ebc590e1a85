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
    """`sea-sim` and the `replay` example of the bindings' crate, release builds: the Rust
    side of the bit-for-bit comparisons, independent of the bindings."""
    subprocess.run(
        ["cargo", "build", "--release", "--quiet", "-p", "sea-sim", "--bin", "sea-sim",
         "-p", "sea-impedance-py", "--example", "replay"],
        cwd=REPO,
        check=True,
    )
    release = _target_dir() / "release"
    return {"sea-sim": release / "sea-sim", "replay": release / "examples" / "replay"}
