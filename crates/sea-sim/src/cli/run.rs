//! `sea-sim run`: every (or the selected) variant of a scenario, in parallel, to CSV traces,
//! `summary.json` and the Figure 1 plots.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use rayon::prelude::*;
use sea_sim::output::{OutputDir, write_atomic};
use sea_sim::plot::Figure;
use sea_sim::provenance::Provenance;
use sea_sim::rig::Preset;
use sea_sim::scenario::{
    Actuation, Law, PlantMismatch, Scenario, ScenarioSummary, Variant, VariantRun,
};

use super::{CliError, Status, progress_bar};

/// Arguments of `sea-sim run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML); the embedded paper scenario when omitted.
    config: Option<PathBuf>,
    /// Output folder: created, or replaced whole when it holds an earlier sea-sim output.
    #[arg(long)]
    out: PathBuf,
    /// Replace `--out` even when it holds files no sea-sim run wrote (they are deleted).
    #[arg(long)]
    force: bool,
    /// Run only this variant (repeatable); all ten by default.
    #[arg(long = "variant", value_name = "NAME")]
    variants: Vec<String>,
    /// Simulated time (s), instead of the scenario's.
    #[arg(long, value_name = "S")]
    duration: Option<f64>,
    /// Run on this rig (`exact`, `lab`, `harsh`; `scenario show` documents them), keeping the
    /// scenario's other `[sensors]` keys.
    #[arg(long, value_name = "PRESET")]
    sensors: Option<String>,
}

/// The rig `--sensors NAME` names.
pub(super) fn parse_preset(name: &str) -> Result<Preset, CliError> {
    Preset::from_name(name).ok_or_else(|| {
        let valid = Preset::ALL.map(Preset::name).join(", ");
        CliError::Usage(format!(
            "--sensors `{name}`: unknown preset; valid presets: {valid}"
        ))
    })
}

/// Puts `scenario` on the rig `preset`, if one is named.
fn set_sensors(scenario: &mut Scenario, preset: Option<&str>) -> Result<(), CliError> {
    if let Some(name) = preset {
        scenario.set_sensors(parse_preset(name)?);
    }
    Ok(())
}

/// The scenario of `config`, or the embedded paper scenario.
fn load(config: Option<&Path>) -> Result<Scenario, CliError> {
    Ok(match config {
        Some(path) => Scenario::load(path)?,
        None => Scenario::paper(),
    })
}

pub fn run(args: RunArgs, out: &mut dyn Write) -> Result<Status, CliError> {
    let mut scenario = load(args.config.as_deref())?;
    if let Some(d) = args.duration {
        scenario.set_duration(d)?;
    }
    set_sensors(&mut scenario, args.sensors.as_deref())?;
    let variants = Variant::select(&args.variants)?;
    let inputs: Vec<&Path> = args.config.as_deref().into_iter().collect();
    let dir = OutputDir::prepare(&args.out, args.force, &inputs)?;
    let steps = scenario.loop_config().steps;
    let bar = progress_bar((steps * variants.len()) as u64, "simulating");
    let tick = |n: usize| bar.inc(n as u64);
    let runs = variants
        .par_iter()
        .map(|&v| scenario.run_variant(v, &PlantMismatch::NOMINAL, &tick))
        .collect::<Result<Vec<_>, _>>()?;
    bar.finish_and_clear();
    // Errors name the output folder, never the staging folder the files go to first.
    let failed = |e| CliError::path(dir.target(), sea_sim::output::plain(e));
    let command_line: Vec<String> = std::env::args().collect();
    let provenance = Provenance::of(&scenario, Default::default(), &command_line);
    for r in &runs {
        let path = dir.path().join(format!("{}.csv", r.variant));
        write_atomic(&path, |w| r.trace.write_csv_with_provenance(w, &provenance))
            .map_err(failed)?;
    }
    let summary = ScenarioSummary {
        scenario: scenario.config.name.clone(),
        provenance,
        variants: runs.iter().map(|r| r.summary.clone()).collect(),
    };
    let json = serde_json::to_string_pretty(&summary)?;
    write_atomic(&dir.path().join("summary.json"), |w| writeln!(w, "{json}")).map_err(failed)?;
    for law in [Law::Model, Law::Nn] {
        write_figure(&runs, law, dir.path()).map_err(failed)?;
    }
    dir.commit()?;
    print_table(&summary, out)?;
    Ok(Status::of(&summary.variants))
}

/// Figure 1 for `law` (consistent form), when both its SEA and rigid variants ran.
fn write_figure(runs: &[VariantRun], law: Law, dir: &Path) -> std::io::Result<()> {
    let find = |actuation| {
        runs.iter().find(|r| {
            r.variant
                == Variant {
                    law,
                    form: impedance_ctrl::Form::Consistent,
                    actuation,
                }
        })
    };
    let (Some(sea), Some(rigid)) = (find(Actuation::Sea), find(Actuation::Rigid)) else {
        return Ok(());
    };
    let name = sea.variant.law_name();
    let figure = Figure {
        title: format!("Figure 1: {name} law, consistent form, with and without SEA"),
        sea: sea.trace.rows(),
        rigid: rigid.trace.rows(),
    };
    let stem = format!("figure1-{name}");
    figure.write(dir, &stem)
}

/// The summary as a fixed-width table.
fn print_table(s: &ScenarioSummary, out: &mut dyn Write) -> Result<(), CliError> {
    let opt = |v: Option<f64>, scale: f64| {
        v.map_or_else(|| "-".to_owned(), |v| format!("{:.2}", v * scale))
    };
    writeln!(
        out,
        "{:<26} {:>17} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10} {:>9} {:>8}",
        "variant",
        "stable",
        "free rms",
        "free max",
        "cont rms",
        "imp res",
        "peak f",
        "max |τ|",
        "|w| end",
        "wall"
    )?;
    writeln!(
        out,
        "{:<26} {:>17} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10} {:>9} {:>8}",
        "", "", "mm", "mm", "mm", "%", "N", "", "", "s"
    )?;
    for v in &s.variants {
        let m = &v.metrics;
        writeln!(
            out,
            "{:<26} {:>17} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10.1} {:>9} {:>8.3}",
            v.name,
            verdict(v),
            opt(m.tracking_rms_free_m, 1e3),
            opt(m.tracking_max_free_m, 1e3),
            opt(m.tracking_rms_contact_m, 1e3),
            opt(m.impedance_residual_rel, 1e2),
            opt(m.first_impact.map(|i| i.peak_force_n), 1.0),
            m.max_command,
            opt(m.final_weight_norm, 1.0),
            v.wall_time_s,
        )?;
        if let Some(e) = &v.instability {
            writeln!(out, "  {}: {e}", v.name)?;
        }
    }
    if s.variants.iter().any(|v| v.expected_failure) {
        writeln!(
            out,
            "(expected: the scenario runs this variant to show how it fails; its failure does \
             not fail the command)"
        )?;
    }
    Ok(())
}

/// The table's verdict of one run: `yes`, `NO`, or `no (expected)` / `yes (expected no)` for a
/// variant the scenario expects to fail.
fn verdict(v: &sea_sim::scenario::VariantSummary) -> &'static str {
    match (v.failed(), v.expected_failure) {
        (false, false) => "yes",
        (true, false) => "NO",
        (true, true) => "no (expected)",
        (false, true) => "yes (expected no)",
    }
}
