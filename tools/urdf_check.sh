#!/usr/bin/env bash
# Loads the URDF exports in MuJoCo and Pinocchio and compares them with `sea-sim model eval`
# (tools/urdf_check.py), in a virtual environment of its own made once under the target dir.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
venv="$target/urdf-check-venv"
if ! "$venv/bin/python" -c "import mujoco, pinocchio" 2>/dev/null; then
    python3 -m venv "$venv"
    # Wheels only, generous network timeouts and retries; a hard bound on the whole install.
    timeout 900 "$venv/bin/pip" install --disable-pip-version-check --quiet --only-binary=:all: \
        --timeout 60 --retries 5 "mujoco>=3.2" "pin>=3.3" numpy
fi
cargo build --quiet -p sea-sim --bin sea-sim
"$venv/bin/python" tools/urdf_check.py "$target/debug/sea-sim"
