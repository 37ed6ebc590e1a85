//! `sea-sim`: the command-line program of the sea-impedance workspace.
//!
//! Run `sea-sim --help` for the commands. Exit status: 0 on success, 1 when the command fails
//! (the reason on one line of stderr), 2 on a usage error (clap's message).

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
