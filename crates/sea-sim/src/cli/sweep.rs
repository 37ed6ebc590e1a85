//! `sea-sim sweep`: a grid over scenario parameters, optionally times a seeded Monte-Carlo set
//! of plant mismatches, every run on all cores, one summary row per run as CSV. The flags (or
//! `--spec`) make a [`SweepSpec`]; [`sea_sim::sweep`] plans and runs it.

use std::io::Write;
use std::ops::Range;
use std::path::{Path, PathBuf};

use clap::Args;
use sea_sim::output::{AtomicFile, check_output_file};
use sea_sim::scenario::{FamilyKind, PARAMETERS};
use sea_sim::sweep::{GridAxis, ScenarioSource, SweepError, SweepSpec};

use super::run::parse_preset;
use super::{CliError, Status, progress_bar};

/// Arguments of `sea-sim sweep`.
#[derive(Debug, Args)]
#[command(after_help = parameter_help())]
pub struct SweepArgs {
    /// Scenario file (TOML); the embedded paper scenario when omitted.
    #[arg(conflicts_with = "spec")]
    config: Option<PathBuf>,
    /// A sweep spec (TOML; `--print-spec` writes one) instead of the scenario and the sweep's
    /// flags.
    #[arg(long, value_name = "FILE.toml", conflicts_with_all = [
        "params", "monte_carlo", "seed", "variants", "duration", "family", "sensors", "max_runs",
    ])]
    spec: Option<PathBuf>,
    /// A parameter and its values, `NAME=V1,V2,…` (repeatable; the grid is their product).
    #[arg(long = "param", value_name = "NAME=V1,V2,…")]
    params: Vec<String>,
    /// Runs per grid point with random plant mismatch (masses, lengths ±20 %, wall
    /// stiffness ±50 %); 0 = the nominal plant only.
    #[arg(long, default_value_t = 0)]
    monte_carlo: u64,
    /// Seed of the Monte-Carlo draws.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Run only this variant (repeatable); all ten by default.
    #[arg(long = "variant", value_name = "NAME")]
    variants: Vec<String>,
    /// Simulated time (s), instead of the scenario's.
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Run every grid point on each member of a scenario family drawn around it: `gated` (the
    /// one the laws are judged on) or `tuning` (disjoint from it).
    #[arg(long, value_name = "FAMILY")]
    family: Option<String>,
    /// Run on this rig (`exact`, `lab`, `harsh`).
    #[arg(long, value_name = "PRESET")]
    sensors: Option<String>,
    /// Output CSV (replaced atomically; never one of the inputs).
    #[arg(long, value_name = "FILE.csv", required_unless_present = "print_spec")]
    out: Option<PathBuf>,
    /// Compute only the runs START..END (numbered from 0, END excluded): the header and
    /// those rows, the same lines as in the whole sweep's file.
    #[arg(long, value_name = "START..END", value_parser = parse_runs)]
    runs: Option<Range<usize>>,
    /// Write the sweep the other flags describe as a spec (TOML) to stdout, and exit.
    #[arg(long, conflicts_with_all = ["out", "runs"])]
    print_spec: bool,
    /// The most runs (grid points × family members × Monte-Carlo draws × variants) to accept
    /// [default: 100000].
    #[arg(long, value_name = "N")]
    max_runs: Option<u64>,
}

fn parameter_help() -> String {
    let lines: Vec<String> = PARAMETERS
        .iter()
        .map(|(n, what)| format!("  {n:<15} {what}"))
        .collect();
    format!("Parameters (gains as s·I):\n{}", lines.join("\n"))
}

/// `START..END` → the range.
fn parse_runs(text: &str) -> Result<Range<usize>, String> {
    let (start, end) = text
        .split_once("..")
        .ok_or_else(|| format!("`{text}`: expected START..END, e.g. 0..10"))?;
    let index = |s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{text}`: `{s}` is not a run index"))
    };
    Ok(index(start)?..index(end)?)
}

/// `NAME=V1,V2,…` → the grid axis.
fn parse_param(text: &str) -> Result<GridAxis, CliError> {
    let bad = |why: &str| CliError::Usage(format!("--param `{text}`: {why}"));
    let (name, values) = text
        .split_once('=')
        .ok_or_else(|| bad("expected NAME=V1,V2,…"))?;
    let values = values
        .split(',')
        .map(|v| {
            v.trim()
                .parse::<f64>()
                .map_err(|_| bad(&format!("`{v}` is not a number")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(GridAxis {
        name: name.trim().to_owned(),
        values,
    })
}

/// The spec the flags describe, and the name of its scenario in errors.
fn spec_of_flags(args: &SweepArgs) -> Result<(SweepSpec, String), CliError> {
    let (scenario, origin) = match &args.config {
        Some(path) => (
            ScenarioSource::Toml(
                std::fs::read_to_string(path).map_err(|e| CliError::path(path, e))?,
            ),
            path.display().to_string(),
        ),
        None => (
            ScenarioSource::Embedded("paper".to_owned()),
            "<embedded paper>".to_owned(),
        ),
    };
    let family = args
        .family
        .as_deref()
        .map(|name| {
            FamilyKind::from_name(name).ok_or_else(|| {
                CliError::Usage(format!("--family `{name}`: expected `gated` or `tuning`"))
            })
        })
        .transpose()?;
    let spec = SweepSpec {
        monte_carlo: args.monte_carlo,
        seed: args.seed,
        variants: args.variants.clone(),
        duration: args.duration,
        family,
        sensors: args.sensors.as_deref().map(parse_preset).transpose()?,
        max_runs: args.max_runs,
        scenario,
        grid: args
            .params
            .iter()
            .map(|p| parse_param(p))
            .collect::<Result<_, _>>()?,
    };
    Ok((spec, origin))
}

/// The spec of `--spec FILE`, and the name of its scenario in errors.
fn spec_of_file(path: &Path) -> Result<(SweepSpec, String), CliError> {
    let text = std::fs::read_to_string(path).map_err(|e| CliError::path(path, e))?;
    let spec =
        SweepSpec::from_toml(&text, &path.display().to_string()).map_err(sweep_error(true))?;
    Ok((spec, format!("{} [scenario]", path.display())))
}

/// A sweep error as the command reports it: a limit names the options it comes from.
fn sweep_error(from_spec: bool) -> impl Fn(SweepError) -> CliError {
    move |e| match e {
        SweepError::Limit(source) => CliError::Limit {
            flag: if from_spec {
                "--spec"
            } else {
                "--monte-carlo/--param/--variant/--family"
            },
            source,
        },
        e => CliError::Sweep(Box::new(e)),
    }
}

pub fn run(args: SweepArgs, out: &mut dyn Write) -> Result<Status, CliError> {
    let (spec, origin) = match &args.spec {
        Some(path) => spec_of_file(path)?,
        None => spec_of_flags(&args)?,
    };
    let failed = sweep_error(args.spec.is_some());
    if args.print_spec {
        write!(out, "{}", spec.to_toml().map_err(&failed)?)?;
        return Ok(Status::Done);
    }
    let Some(path) = args.out.as_deref() else {
        return Err(CliError::Usage(
            "--out FILE.csv is required unless --print-spec is given".to_owned(),
        ));
    };
    let inputs: Vec<&Path> = args
        .config
        .iter()
        .chain(&args.spec)
        .map(|p| p.as_path())
        .collect();
    check_output_file(path, &inputs, "sweep.csv")?;
    let plan = sea_sim::sweep::SweepPlan::new(&spec, &origin).map_err(&failed)?;
    let runs = args.runs.clone().unwrap_or(0..plan.len());
    plan.check_range(&runs).map_err(&failed)?;
    // Created now, so that an unwritable folder is known before the runs.
    let file = AtomicFile::create(path).map_err(|e| CliError::path(path, e))?;
    let steps = plan.scenario().loop_config().steps;
    let bar = progress_bar((runs.len() * steps) as u64, "sweeping");
    let rows = plan
        .run_range(runs, &|n| bar.inc(n as u64))
        .map_err(&failed)?;
    bar.finish_and_clear();
    file.write(|w| Ok(plan.write_csv(w, &rows)?))
        .map_err(|e| CliError::path(path, e))?;
    writeln!(out, "{} runs written to {}", rows.len(), path.display())?;
    Ok(Status::of(rows.iter().map(|r| &r.summary)))
}
