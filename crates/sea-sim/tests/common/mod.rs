//! Shared pieces of the CLI tests.

use std::process::{Command, Output};

/// Runs the built `sea-sim` program with `args`.
pub fn sea_sim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sea-sim"))
        .args(args)
        .output()
        .expect("the binary runs")
}
