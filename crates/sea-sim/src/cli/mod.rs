//! Argument parsing and dispatch. Each subcommand lives in its own file of this module, with
//! its arguments and its `run`; adding one is a file, a variant of [`Command`] and its arm in
//! [`Command::run`].

use std::io::{self, Write};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod model;
mod run;
mod scenario;
mod simulate;
mod sweep;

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
    /// Run a scenario's variants (the embedded paper scenario by default): CSV traces,
    /// summary.json, Figure 1 as SVG and PNG.
    Run(run::RunArgs),
    /// List, show and inspect the embedded scenarios and the variant names.
    Scenario(scenario::ScenarioArgs),
    /// Sweep scenario parameters (and Monte-Carlo plant mismatch) to one CSV row per run.
    Sweep(sweep::SweepArgs),
    /// Integrate a plant open loop under a held command history from CSV.
    Simulate(simulate::SimulateArgs),
}

impl Command {
    fn run(self, out: &mut dyn Write) -> Result<(), CliError> {
        match self {
            Command::Model(args) => model::run(args, out),
            Command::Run(args) => run::run(args, out),
            Command::Scenario(args) => scenario::run(args, out),
            Command::Sweep(args) => sweep::run(args, out),
            Command::Simulate(args) => simulate::run(args, out),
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
    /// A scenario could not be read, checked or run.
    #[error(transparent)]
    Scenario(Box<sea_sim::scenario::ScenarioError>),
    /// Reading or writing a named file failed.
    #[error("{}: {source}", path.display())]
    File {
        /// The file.
        path: std::path::PathBuf,
        /// The error.
        #[source]
        source: io::Error,
    },
    /// A request the command cannot serve (bad value, unknown name, failed input file).
    #[error("{0}")]
    Usage(String),
}

impl CliError {
    /// An I/O error on `path`.
    pub fn path(path: &std::path::Path, source: io::Error) -> Self {
        Self::File {
            path: path.to_owned(),
            source,
        }
    }
}

/// A progress bar on stderr over `len` units, hidden when stderr is not a terminal.
pub fn progress_bar(len: u64, what: &str) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if !io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg} [{bar:40}] {percent:>3}% {elapsed_precise} (eta {eta})",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_owned());
    bar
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
