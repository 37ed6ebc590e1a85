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
    fn run(self, out: &mut dyn Write) -> Result<Status, CliError> {
        match self {
            Command::Model(args) => model::run(args, out).map(|()| Status::Done),
            Command::Run(args) => run::run(args, out),
            Command::Scenario(args) => scenario::run(args, out).map(|()| Status::Done),
            Command::Sweep(args) => sweep::run(args, out),
            Command::Simulate(args) => simulate::run(args, out).map(|()| Status::Done),
        }
    }
}

/// The exit statuses of `sea-sim` (documented in the README).
pub mod exit {
    /// The command did what was asked; every requested run succeeded (or failed as the
    /// scenario expected).
    pub const SUCCESS: u8 = 0;
    /// The command failed (bad input, refused output, I/O error): nothing was written.
    pub const FAILURE: u8 = 1;
    /// The command line is malformed (clap's message).
    pub const USAGE: u8 = 2;
    /// Every output was written, but at least one requested run failed, diverged or left its
    /// error bound, and the scenario did not expect it to.
    pub const RUNS_FAILED: u8 = 3;
    /// Interrupted by SIGINT, SIGTERM or SIGHUP: temporary files removed, no output written.
    pub const INTERRUPTED: u8 = 130;
}

/// How a command that did not fail ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// Everything succeeded.
    Done,
    /// The outputs are written, but `failed` of the `runs` runs failed unexpectedly.
    RunsFailed {
        /// Runs that failed unexpectedly.
        failed: usize,
        /// Runs in all.
        runs: usize,
    },
}

impl Status {
    /// The status of a command whose runs' summaries are `summaries`.
    pub fn of<'a>(
        summaries: impl IntoIterator<Item = &'a sea_sim::scenario::VariantSummary>,
    ) -> Self {
        let (mut failed, mut runs) = (0, 0);
        for s in summaries {
            runs += 1;
            failed += usize::from(s.failed_unexpectedly());
        }
        if failed == 0 {
            Status::Done
        } else {
            Status::RunsFailed { failed, runs }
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
    /// The output cannot be written where it was asked for.
    #[error("--out: {0}")]
    Output(#[from] sea_sim::output::OutputError),
    /// A sweep could not be planned or run.
    #[error(transparent)]
    Sweep(Box<sea_sim::sweep::SweepError>),
    /// A size is over its limit.
    #[error("{flag}: {source}")]
    Limit {
        /// The option or input it comes from.
        flag: &'static str,
        /// The limit broken.
        #[source]
        source: sea_sim::limits::LimitError,
    },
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

/// Removes the temporary files of the outputs in flight when SIGINT, SIGTERM or SIGHUP
/// arrives, then exits with [`exit::INTERRUPTED`].
fn remove_temporaries_on_signal() {
    let handler = || {
        sea_sim::output::remove_in_flight();
        eprintln!("interrupted: no output written, earlier outputs untouched");
        std::process::exit(i32::from(exit::INTERRUPTED));
    };
    if let Err(e) = ctrlc::set_handler(handler) {
        eprintln!(
            "warning: cannot catch interrupts ({e}); an interrupted run may leave temporary files"
        );
    }
}

/// Parses the arguments (clap prints usage errors and exits with [`exit::USAGE`]), runs the
/// command, and reports a failure as `error: <reason>` on one line with [`exit::FAILURE`], or
/// failed runs with [`exit::RUNS_FAILED`].
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // `--help` and `--version` print to stdout and succeed.
            let code = if e.use_stderr() {
                exit::USAGE
            } else {
                exit::SUCCESS
            };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    remove_temporaries_on_signal();
    let stdout = io::stdout();
    let mut out = stdout.lock();
    let status = cli
        .command
        .run(&mut out)
        .and_then(|status| Ok(out.flush().map(|()| status)?));
    match status {
        Ok(Status::Done) => ExitCode::from(exit::SUCCESS),
        Ok(Status::RunsFailed { failed, runs }) => {
            eprintln!(
                "error: {failed} of {runs} run{} failed unexpectedly (outputs written; see the \
                 table and the `error` fields)",
                if runs == 1 { "" } else { "s" }
            );
            ExitCode::from(exit::RUNS_FAILED)
        }
        // A closed pipe (`sea-sim model urdf | head`) is the reader's choice, not a failure.
        Err(CliError::Io(e)) if e.kind() == io::ErrorKind::BrokenPipe => {
            ExitCode::from(exit::SUCCESS)
        }
        Err(e) => {
            let text = e.to_string().replace('\n', " ");
            eprintln!("error: {text}");
            ExitCode::from(exit::FAILURE)
        }
    }
}
