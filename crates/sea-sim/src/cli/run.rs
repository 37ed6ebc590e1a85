//! `sea-sim run`: every (or the selected) variant of a scenario, in parallel, to CSV traces,
//! `summary.json` and the Figure 1 plots.

use std::io::Write;
use std::path::{Path, PathBuf};

use clap::Args;
use rayon::prelude::*;
use sea_sim::output::write_atomic;
use sea_sim::plot::Figure;
use sea_sim::rig::Preset;
use sea_sim::scenario::{
    Actuation, Law, PlantMismatch, Scenario, ScenarioSummary, Variant, VariantRun,
};

use super::{CliError, progress_bar};

/// Arguments of `sea-sim run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// Scenario file (TOML); the embedded paper scenario when omitted.
    config: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long)]
    out: PathBuf,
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

/// Puts `scenario` on the rig `preset`, if one is named.
pub(super) fn set_sensors(scenario: &mut Scenario, preset: Option<&str>) -> Result<(), CliError> {
    if let Some(name) = preset {
        let preset = Preset::from_name(name).ok_or_else(|| {
            let valid = Preset::ALL.map(Preset::name).join(", ");
            CliError::Usage(format!(
                "--sensors `{name}`: unknown preset; valid presets: {valid}"
            ))
        })?;
        scenario.set_sensors(preset);
    }
    Ok(())
}

/// The scenario of `config`, or the embedded paper scenario.
pub(super) fn load(config: Option<&Path>) -> Result<Scenario, CliError> {
    Ok(match config {
        Some(path) => Scenario::load(path)?,
        None => Scenario::paper(),
    })
}

/// The variants named, or all.
pub(super) fn select(names: &[String]) -> Result<Vec<Variant>, CliError> {
    if names.is_empty() {
        return Ok(Variant::all().to_vec());
    }
    names
        .iter()
        .map(|n| {
            Variant::from_name(n).ok_or_else(|| {
                sea_sim::scenario::ScenarioError::UnknownVariant { name: n.clone() }.into()
            })
        })
        .collect()
}

pub fn run(args: RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let mut scenario = load(args.config.as_deref())?;
    if let Some(d) = args.duration {
        scenario.set_duration(d)?;
    }
    set_sensors(&mut scenario, args.sensors.as_deref())?;
    let variants = select(&args.variants)?;
    std::fs::create_dir_all(&args.out).map_err(|e| CliError::path(&args.out, e))?;
    let steps = scenario.loop_config().steps;
    let bar = progress_bar((steps * variants.len()) as u64, "simulating");
    let tick = |n: usize| bar.inc(n as u64);
    let runs = variants
        .par_iter()
        .map(|&v| scenario.run_variant(v, &PlantMismatch::NOMINAL, &tick))
        .collect::<Result<Vec<_>, _>>()?;
    bar.finish_and_clear();
    for r in &runs {
        let path = args.out.join(format!("{}.csv", r.variant));
        write_atomic(&path, |w| r.trace.write_csv(w)).map_err(|e| CliError::path(&path, e))?;
    }
    let summary = ScenarioSummary {
        scenario: scenario.config.name.clone(),
        variants: runs.iter().map(|r| r.summary.clone()).collect(),
    };
    let path = args.out.join("summary.json");
    let json = serde_json::to_string_pretty(&summary)?;
    write_atomic(&path, |w| writeln!(w, "{json}")).map_err(|e| CliError::path(&path, e))?;
    for law in [Law::Model, Law::Nn] {
        write_figure(&runs, law, &args.out)?;
    }
    print_table(&summary, out)?;
    Ok(())
}

/// Figure 1 for `law` (consistent form), when both its SEA and rigid variants ran.
fn write_figure(runs: &[VariantRun], law: Law, dir: &Path) -> Result<(), CliError> {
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
    figure
        .write(dir, &stem)
        .map_err(|e| CliError::path(&dir.join(stem), e))
}

/// The summary as a fixed-width table.
fn print_table(s: &ScenarioSummary, out: &mut dyn Write) -> Result<(), CliError> {
    let opt = |v: Option<f64>, scale: f64| {
        v.map_or_else(|| "-".to_owned(), |v| format!("{:.2}", v * scale))
    };
    writeln!(
        out,
        "{:<26} {:>7} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10} {:>9} {:>8}",
        "variant",
        "bounded",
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
        "{:<26} {:>7} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10} {:>9} {:>8}",
        "", "", "mm", "mm", "mm", "%", "N", "", "", "s"
    )?;
    for v in &s.variants {
        let m = &v.metrics;
        writeln!(
            out,
            "{:<26} {:>7} {:>9} {:>9} {:>9} {:>8} {:>9} {:>10.1} {:>9} {:>8.3}",
            v.name,
            if v.bounded { "yes" } else { "NO" },
            opt(m.tracking_rms_free_m, 1e3),
            opt(m.tracking_max_free_m, 1e3),
            opt(m.tracking_rms_contact_m, 1e3),
            opt(m.impedance_residual_rel, 1e2),
            opt(m.peak_force_first_contact_n, 1.0),
            m.max_command,
            opt(m.final_weight_norm, 1.0),
            v.wall_time_s,
        )?;
        if let Some(e) = &v.error {
            writeln!(out, "  {}: {e}", v.name)?;
        }
    }
    Ok(())
}
