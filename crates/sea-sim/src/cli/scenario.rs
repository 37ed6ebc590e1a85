//! `sea-sim scenario`: the embedded scenarios and the variant names.

use std::io::Write;

use clap::{Args, Subcommand};
use sea_sim::scenario::{EMBEDDED, ScenarioError, Variant};

use super::CliError;

/// Arguments of `sea-sim scenario`.
#[derive(Debug, Args)]
pub struct ScenarioArgs {
    #[command(subcommand)]
    command: ScenarioCommand,
}

#[derive(Debug, Subcommand)]
enum ScenarioCommand {
    /// List the embedded scenarios.
    List,
    /// Print an embedded scenario's TOML (a starting point for your own file).
    Show {
        /// Its name (see `scenario list`).
        name: String,
    },
    /// List the variant names `run --variant` accepts.
    Variants,
}

pub fn run(args: ScenarioArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match args.command {
        ScenarioCommand::List => {
            for (name, _) in EMBEDDED {
                writeln!(out, "{name}")?;
            }
        }
        ScenarioCommand::Show { name } => {
            let Some((_, text)) = EMBEDDED.iter().find(|(n, _)| *n == name) else {
                let valid = EMBEDDED.iter().map(|(n, _)| *n).collect::<Vec<_>>();
                return Err(CliError::Usage(format!(
                    "unknown scenario `{name}`; embedded scenarios: {}",
                    valid.join(", ")
                )));
            };
            out.write_all(text.as_bytes())?;
        }
        ScenarioCommand::Variants => {
            for v in Variant::all() {
                writeln!(out, "{v}")?;
            }
        }
    }
    Ok(())
}

impl From<ScenarioError> for CliError {
    fn from(e: ScenarioError) -> Self {
        CliError::Scenario(Box::new(e))
    }
}
