//! Every command of the three closed-loop runs of the check crate ([`Run::ALL`], 4 s each: free
//! space, then the wall from about 2 s), as bit patterns, so that the no_std build and a std
//! build can be compared number by number (`tools/compare_bits.py`, the impedance-ctrl
//! README, *Without std*):
//!
//! ```text
//! cargo run --manifest-path crates/impedance-ctrl/embedded/Cargo.toml --example commands > no-std.txt
//! cargo run --manifest-path crates/impedance-ctrl/embedded/Cargo.toml --example commands --features std-libm > std.txt
//! tools/compare_bits.py std.txt no-std.txt
//! ```

use std::process::ExitCode;

use impedance_ctrl_embedded_check::{Run, closed_loop};

/// Control periods per run (4 s at 1 kHz).
const STEPS: usize = 4_000;

fn main() -> ExitCode {
    let runs: Result<Vec<_>, _> = Run::ALL
        .iter()
        .map(|&run| closed_loop(run, STEPS))
        .collect();
    let runs = match runs {
        Ok(runs) => runs,
        Err(e) => {
            eprintln!("a run failed: {e:?}");
            return ExitCode::FAILURE;
        }
    };
    let layout: Vec<String> = Run::ALL
        .iter()
        .map(|run| format!("[\"{run:?} τ\", 2]"))
        .collect();
    println!("# layout: [{}]", layout.join(", "));
    for k in 0..STEPS {
        let line: Vec<String> = runs
            .iter()
            .flat_map(|commands| &commands[2 * k..2 * k + 2])
            .map(|v| format!("{:016x}", v.to_bits()))
            .collect();
        println!("{}", line.join(" "));
    }
    ExitCode::SUCCESS
}
