//! Project tasks, run as `cargo xtask <task>`:
//!
//! - `validate [--quick] [--strict]`: runs the paper scenario and the extra experiments in
//!   release mode, checks each claim of `docs/math.md` §5 against its threshold, prints the
//!   table and writes `docs/validation.md` and `docs/figures/`;
//! - `bench [--quick]`: runs the criterion benchmarks and the closed-loop timing and writes
//!   `docs/performance.md`.

mod bench;
mod claims;
mod figures;
mod report;
mod sim;
mod validate;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// The error type of the tasks: any failure, with its message.
type Error = Box<dyn std::error::Error>;

#[derive(Parser)]
#[command(name = "xtask", about = "Project tasks: validation and benchmarks")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Check the paper's claims with numbers and write docs/validation.md.
    Validate {
        /// A shortened run (CI): 14 s scenario, small sweeps.
        #[arg(long)]
        quick: bool,
        /// Exit non-zero on any failing claim, targets included.
        #[arg(long)]
        strict: bool,
    },
    /// Run the benchmarks and write docs/performance.md.
    Bench {
        /// Shorter criterion measurements.
        #[arg(long)]
        quick: bool,
    },
}

/// The workspace root (the parent of this crate's folder).
fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let root = workspace_root();
    let result = match cli.task {
        Task::Validate { quick, strict } => validate::run(&root, quick, strict),
        Task::Bench { quick } => bench::run(&root, quick).map(|()| true),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
