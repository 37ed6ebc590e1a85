//! Shared pieces of the CLI tests, and the binary's counting global allocator.

/// The allocations made on the calling thread while `f` runs, counted by the global allocator
/// the `allocation-counter` dev-dependency installs in the test binary (other threads' are
/// not seen: the harness runs other tests on other threads).
pub fn allocations_during(f: impl FnOnce()) -> usize {
    usize::try_from(allocation_counter::measure(f).count_total).unwrap_or(usize::MAX)
}

use std::process::{Command, Output};

/// Runs the built `sea-sim` program with `args`.
pub fn sea_sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sea-sim"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Runs the built `sea-sim` program with `args` in the folder `dir`.
#[allow(dead_code)]
pub fn sea_sim_in(dir: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sea-sim"))
        .current_dir(dir)
        .args(args)
        .output()
        .expect("the binary runs")
}
