//! Project tasks, run as `cargo xtask <task>`:
//!
//! - `validate [--quick] [--strict] [--self-check]`: runs the experiments of the claim table
//!   (`families`) in process, checks each claim of `docs/math.md` §5 against its threshold,
//!   prints the table and writes `docs/validation.md` and `docs/figures/`; `--self-check`
//!   then shows every gate failing on deliberately broken results;
//! - `bench [--quick]`: runs the criterion benchmarks (`benches/benches/rbf.rs`: the
//!   network, its C floor, the batch path, the pulp weight pass; `controller_step.rs`: the
//!   whole control step against the network's step) and the closed-loop timing, and writes
//!   `docs/performance.md` with the ratios, the host CPU and the load averages; a benchmark
//!   the report needs that the run lacks is an error naming it. Its last section times the
//!   Python bindings (`python/bench/bench_step.py`) when `sea_impedance` imports, and says
//!   "skipped: …" otherwise; `bench --python` rewrites that section alone.

mod bench;
mod claims;
mod experiment;
mod families;
mod figures;
mod report;
mod selfcheck;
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
        /// A shortened run (CI): 3-draw Monte Carlo sets instead of 8.
        #[arg(long)]
        quick: bool,
        /// Exit non-zero on any failing claim, targets included.
        #[arg(long)]
        strict: bool,
        /// Also show every gate failing on deliberately broken results.
        #[arg(long)]
        self_check: bool,
    },
    /// Run the benchmarks and write docs/performance.md.
    Bench {
        /// Shorter criterion measurements.
        #[arg(long)]
        quick: bool,
        /// Only the Python bindings' timing: rewrite that section of docs/performance.md.
        #[arg(long)]
        python: bool,
    },
}

/// The workspace root (the parent of this crate's folder).
fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

/// Runs this task again from a release build when this build is unoptimised (the simulations
/// run in process); `None` when it is optimised, as the workspace's dev profile is.
fn in_release() -> Option<ExitCode> {
    if !cfg!(unoptimised) {
        return None;
    }
    let status = std::process::Command::new(env!("CARGO"))
        .current_dir(workspace_root())
        .args(["run", "--release", "--quiet", "--package", "xtask", "--"])
        .args(std::env::args_os().skip(1))
        .status();
    Some(match status {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(_) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: cannot run the release build of xtask: {e}");
            ExitCode::FAILURE
        }
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    if matches!(cli.task, Task::Validate { .. })
        && let Some(code) = in_release()
    {
        return code;
    }
    let root = workspace_root();
    let result = match cli.task {
        Task::Validate {
            quick,
            strict,
            self_check,
        } => validate::run(&root, quick, strict, self_check),
        Task::Bench { quick, python } => bench::run(&root, quick, python).map(|()| true),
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
