#!/usr/bin/env bash
# The cores without std (sea-dynamics, rbfnn and impedance-ctrl): each built for a target that
# has no std at all, no `std` feature anywhere in its graph, its tests against the no_std
# build, and its numbers those of a std build that takes the same functions (libm-force) bit
# for bit.
# Only what the checks need is built: no faer or rayon (rbfnn's std runs take `std` alone).
# Runs on its own (from any folder); `--builds` checks the target builds and the dependency
# graphs only, not the host tests and bit comparisons (about 7–9 minutes less on 2 cores):
# .ci/run runs that part, for its time budget; run it whole after a change to the crates'
# numerics.
set -euo pipefail
full=true
[[ "${1:-}" == "--builds" ]] && full=false
cd "$(dirname "$0")/.."
target=thumbv7em-none-eabihf
rustup target add "$target"
bits="${CARGO_TARGET_DIR:-target}/nostd_bits"
mkdir -p "$bits"

# `cargo tree` of a no_std build: fails naming the crate if any dependency has `std` on.
no_std_in_graph() {
    local crate=$1
    shift
    if cargo tree -p "$crate" "$@" --target "$target" -e normal,features,no-proc-macro \
        | grep 'feature "std"'; then
        echo "$crate: a dependency has std on in the no_std build" >&2
        exit 1
    fi
}

# sea-dynamics: its numbers within 512 ε of std's own functions.
nostd=(-p sea-dynamics --no-default-features --features libm)
cargo build "${nostd[@]}" --target "$target"
cargo build "${nostd[@]}" --features alloc,serde --target "$target"
no_std_in_graph sea-dynamics --no-default-features --features libm,alloc,serde
if $full; then
cargo test "${nostd[@]}" --features alloc,serde
cargo run -q "${nostd[@]}" --example terms_bits >"$bits/sea-no-std-libm.txt"
cargo run -q -p sea-dynamics --features libm-force --example terms_bits >"$bits/sea-std-libm.txt"
cargo run -q -p sea-dynamics --example terms_bits >"$bits/sea-std.txt"
python3 tools/compare_bits.py "$bits/sea-std-libm.txt" "$bits/sea-no-std-libm.txt"
python3 tools/compare_bits.py "$bits/sea-std.txt" "$bits/sea-no-std-libm.txt" 512
fi

# rbfnn: without alloc (the paper's network in caller buffers: the check crate
# crates/rbfnn/embedded, whose graph is rbfnn's no_std graph, built for the target and its
# test run on the host) and with alloc and serde; its tests against both; the scalar
# kernel's numbers (basis, fused steps, norms) those of a std build bit for bit, with
# libm-force and with std's own functions alike.
# (Outside the workspace: its builds go to the workspace's target folder explicitly.)
embedded=(--manifest-path crates/rbfnn/embedded/Cargo.toml --target-dir "${CARGO_TARGET_DIR:-target}")
nostd=(-p rbfnn --no-default-features --features libm)
cargo build "${embedded[@]}" --target "$target"
cargo build "${nostd[@]}" --features alloc,serde --target "$target"
no_std_in_graph rbfnn-embedded-check --manifest-path crates/rbfnn/embedded/Cargo.toml
no_std_in_graph rbfnn --no-default-features --features libm,alloc,serde

# impedance-ctrl (no_std + alloc): the library with and without serde, and the check crate
# crates/impedance-ctrl/embedded (the paper's NN and model laws in closed loop with the
# paper's plant, its graph impedance-ctrl's no_std graph), built for the target; on the host
# its test (finite commands, a step that allocates nothing) and its commands those of a std
# build with libm's functions bit for bit (the network on the scalar kernel in both).
ctrl=(--manifest-path crates/impedance-ctrl/embedded/Cargo.toml --target-dir "${CARGO_TARGET_DIR:-target}")
# (The check crate's build is the library's without serde.)
cargo build -p impedance-ctrl --no-default-features --features libm,serde --target "$target"
cargo build "${ctrl[@]}" --target "$target"
no_std_in_graph impedance-ctrl --no-default-features --features libm,serde
no_std_in_graph impedance-ctrl-embedded-check --manifest-path crates/impedance-ctrl/embedded/Cargo.toml
if $full; then
cargo test "${ctrl[@]}"
cargo run -q "${ctrl[@]}" --example commands >"$bits/ctrl-no-std-libm.txt"
cargo run -q "${ctrl[@]}" --example commands --features std-libm >"$bits/ctrl-std-libm.txt"
python3 tools/compare_bits.py "$bits/ctrl-std-libm.txt" "$bits/ctrl-no-std-libm.txt"
fi
$full || exit 0
cargo test "${embedded[@]}"
# (Without alloc the integration binary holds tests/no_alloc.rs and tests/exp.rs only.)
cargo test "${nostd[@]}" --test integration
cargo test "${nostd[@]}" --features alloc,serde
cargo run -q "${nostd[@]}" --example step_bits >"$bits/rbf-no-std-libm.txt"
cargo run -q -p rbfnn --no-default-features --features std,libm-force --example step_bits >"$bits/rbf-std-libm.txt"
cargo run -q -p rbfnn --no-default-features --features std --example step_bits >"$bits/rbf-std.txt"
python3 tools/compare_bits.py "$bits/rbf-std-libm.txt" "$bits/rbf-no-std-libm.txt"
python3 tools/compare_bits.py "$bits/rbf-std.txt" "$bits/rbf-no-std-libm.txt"
