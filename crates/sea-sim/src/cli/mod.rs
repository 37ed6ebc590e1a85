//! Argument parsing and dispatch. Each subcommand lives in its own file of this module, with
//! its arguments and its `run`; adding one is a file, a variant of [`Command`] and its arm in
//! [`Command::run`].

use std::io::{self, Write};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod model;

/// Simulation and inspection of SEA-driven robots under adaptive NN impedance control
/// (Yu, He et al., Sci. China Inf. Sci. 2020).
#[derive(Debug, Parser)]
#[command(name = "sea-sim", version, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Inspect the robot model: URDF export, dynamics terms at a state.
    Model(model::ModelArgs),
}

impl Command {
    fn run(self, out: &mut dyn Write) -> Result<(), CliError> {
        match self {
            Command::Model(args) => model::run(args, out),
        }
    }
}

/// Why a command failed; printed as one line on stderr.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The model refused the request (invalid parameters, singular configuration, ...).
    #[error(transparent)]
    Model(#[from] sea_dynamics::ModelError),
    /// Writing the output failed.
    #[error("cannot write output: {0}")]
    Io(#[from] io::Error),
    /// Serialising the output failed.
    #[error("cannot serialise output: {0}")]
    Json(#[from] serde_json::Error),
}

/// Parses the arguments (clap prints usage errors and exits with status 2), runs the command,
/// and reports a failure as `error: <reason>` on one line with status 1.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let stdout = io::stdout();
    let mut out = stdout.lock();
    match cli.command.run(&mut out).and_then(|()| Ok(out.flush()?)) {
        Ok(()) => ExitCode::SUCCESS,
        // A closed pipe (`sea-sim model urdf | head`) is the reader's choice, not a failure.
        Err(CliError::Io(e)) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            let text = e.to_string().replace('\n', " ");
            eprintln!("error: {text}");
            ExitCode::FAILURE
        }
    }
}
