"""Shared fixtures: the repository, and the Rust programs the bindings are compared with,
built (release, as the wheel) by cargo on first use, or taken from the folder that
`SEA_IMPEDANCE_RUST_BIN_DIR` names."""

import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _target_dir() -> Path:
    return Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))


@pytest.fixture(scope="session")
def rust_programs() -> dict[str, Path]:
    """`sea-sim` and `sea-impedance-replay` (python/replay): the Rust side of the bit-for-bit
    comparisons, independent of the bindings. From `SEA_IMPEDANCE_RUST_BIN_DIR` when it is
    set (a folder that holds both, e.g. the dev builds of `cargo build --workspace --bins`,
    which `.ci/run` has made already), else release builds made now, as `cargo xtask` builds
    `sea-sim` (the replay program adds no dependency feature), so that a target dir that has
    it, or the wheel's dependencies, builds little."""
    folder = os.environ.get("SEA_IMPEDANCE_RUST_BIN_DIR")
    if folder is None:
        subprocess.run(
            ["cargo", "build", "--release", "--quiet", "-p", "sea-sim", "-p", "sea-impedance-replay"],
            cwd=REPO,
            check=True,
        )
        bins = _target_dir() / "release"
    else:
        bins = Path(folder)
    programs = {"sea-sim": bins / "sea-sim", "replay": bins / "sea-impedance-replay"}
    for name, path in programs.items():
        if not path.is_file():
            pytest.fail(f"{name}: no program at {path}")
    return programs
