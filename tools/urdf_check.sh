#!/usr/bin/env bash
# Loads the URDF exports in MuJoCo and Pinocchio, and the MJCF exports in MuJoCo, and compares
# them with `sea-sim model eval` (tools/urdf_check.py), in a virtual environment of its own made
# once under the target dir (or the one `URDF_CHECK_VENV` names; what it lacks is installed
# there). The MJCF files are written by sea-dynamics' test `paper_arm_files`. `SEA_SIM_BIN`
# names a `sea-sim` program to use instead of building one.
set -euo pipefail
cd "$(dirname "$0")/.."
target="${CARGO_TARGET_DIR:-target}"
venv="${URDF_CHECK_VENV:-$target/urdf-check-venv}"
if ! "$venv/bin/python" -c "import mujoco, pinocchio" 2>/dev/null; then
    [[ -x "$venv/bin/python" ]] || python3 -m venv "$venv"
    # Wheels only, generous network timeouts and retries; a hard bound on the whole install.
    timeout 900 "$venv/bin/pip" install --disable-pip-version-check --quiet --only-binary=:all: \
        --timeout 60 --retries 5 "mujoco>=3.2" "pin>=3.3" numpy
fi
sea_sim="${SEA_SIM_BIN:-}"
if [[ -z "$sea_sim" ]]; then
    cargo build --quiet -p sea-sim --bin sea-sim
    sea_sim="$target/debug/sea-sim"
fi
# Absolute: the test runs in the crate's folder.
mkdir -p "$target/urdf-check-mjcf"
mjcf="$(cd "$target/urdf-check-mjcf" && pwd)"
# (`--workspace`: the features the workspace's tests resolve, so that their builds are reused.)
SEA_DYNAMICS_MJCF_DIR="$mjcf" cargo test --quiet --workspace --test integration -- --exact mjcf::paper_arm_files
"$venv/bin/python" tools/urdf_check.py "$sea_sim" "$mjcf"
