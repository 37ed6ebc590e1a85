//! `sea-sim sweep`: a grid over scenario parameters, optionally times a seeded Monte-Carlo set
//! of plant mismatches, every run on all cores, one summary row per run as CSV.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;
use rayon::prelude::*;
use sea_sim::limits;
use sea_sim::output::{AtomicFile, check_output_file};
use sea_sim::provenance::Provenance;
use sea_sim::scenario::{
    FamilyKind, PARAMETERS, PlantMismatch, Scenario, ScenarioError, set_parameter,
};

use super::run::{load, select, set_sensors};
use super::{CliError, Status, progress_bar};

/// Arguments of `sea-sim sweep`.
#[derive(Debug, Args)]
#[command(after_help = parameter_help())]
pub struct SweepArgs {
    /// Scenario file (TOML); the embedded paper scenario when omitted.
    config: Option<PathBuf>,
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
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// The most runs (grid points × Monte-Carlo draws × variants) to accept.
    #[arg(long, value_name = "N", default_value_t = limits::MAX_RUNS)]
    max_runs: u64,
}

/// The family columns of the CSV (prefixed `family_`).
const FAMILY_COLUMNS: [&str; 8] = [
    "index",
    "m1",
    "m2",
    "cos_amplitude",
    "frequency_x",
    "frequency_y",
    "wall_offset",
    "wall_stiffness",
];

fn parameter_help() -> String {
    let lines: Vec<String> = PARAMETERS
        .iter()
        .map(|(n, what)| format!("  {n:<15} {what}"))
        .collect();
    format!("Parameters (gains as s·I):\n{}", lines.join("\n"))
}

/// `NAME=V1,V2,…` → `(NAME, [V1, V2, …])`.
fn parse_param(text: &str) -> Result<(String, Vec<f64>), CliError> {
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
    Ok((name.trim().to_owned(), values))
}

/// Every combination of the parameters' values (one empty point without parameters).
fn grid(params: &[(String, Vec<f64>)]) -> Vec<Vec<f64>> {
    params.iter().fold(vec![Vec::new()], |points, (_, values)| {
        points
            .iter()
            .flat_map(|p| {
                values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(*v);
                    q
                })
            })
            .collect()
    })
}

/// The provenance columns of every row (the effective scenario of its grid point).
const PROVENANCE_COLUMNS: [&str; 5] = [
    "version",
    "scenario_hash",
    "seeds",
    "duration_s",
    "command_line",
];

/// A row's [`PROVENANCE_COLUMNS`].
fn provenance_cells(p: &Provenance) -> [String; 5] {
    let seeds: Vec<String> = p.seeds.iter().map(|(k, v)| format!("{k}={v}")).collect();
    [
        p.version.clone(),
        p.scenario_hash.clone(),
        seeds.join(" "),
        format!("{:?}", p.duration_s),
        p.command_line.join(" "),
    ]
}

/// Checks that the sweep's runs (grid points × draws × variants) are within `max_runs`,
/// before any of them is listed.
fn check_runs(
    params: &[(String, Vec<f64>)],
    monte_carlo: u64,
    variants: usize,
    max_runs: u64,
) -> Result<(), CliError> {
    let points: f64 = params.iter().map(|(_, v)| v.len() as f64).product();
    let draws = monte_carlo.max(1) as f64;
    limits::check(
        "runs",
        || {
            format!(
                "{points} grid point{} × {draws} draw{} × {variants} variant{}",
                if points == 1.0 { "" } else { "s" },
                if draws == 1.0 { "" } else { "s" },
                if variants == 1 { "" } else { "s" }
            )
        },
        points * draws * variants as f64,
        max_runs,
        || "sweep fewer values, draws or variants, or raise --max-runs if you mean it".to_owned(),
    )
    .map_err(|source| CliError::Limit {
        flag: "--monte-carlo/--param/--variant",
        source,
    })
}

pub fn run(args: SweepArgs, out: &mut dyn Write) -> Result<Status, CliError> {
    let inputs: Vec<&std::path::Path> = args.config.as_deref().into_iter().collect();
    check_output_file(&args.out, &inputs, "sweep.csv")?;
    let mut base = load(args.config.as_deref())?;
    if let Some(d) = args.duration {
        base.set_duration(d)?;
    }
    set_sensors(&mut base, args.sensors.as_deref())?;
    let family = args
        .family
        .as_deref()
        .map(|name| {
            FamilyKind::from_name(name).ok_or_else(|| {
                CliError::Usage(format!("--family `{name}`: expected `gated` or `tuning`"))
            })
        })
        .transpose()?;
    let variants = select(&args.variants)?;
    let params = args
        .params
        .iter()
        .map(|p| parse_param(p))
        .collect::<Result<Vec<_>, _>>()?;
    check_runs(&params, args.monte_carlo, variants.len(), args.max_runs)?;
    // Created now, so that an unwritable folder is known before the runs.
    let file = AtomicFile::create(&args.out).map_err(|e| CliError::path(&args.out, e))?;
    let command_line: Vec<String> = std::env::args().collect();
    let scenarios = grid(&params)
        .into_iter()
        .map(|point| {
            let mut cfg = base.config.clone();
            for ((name, _), v) in params.iter().zip(&point) {
                set_parameter(&mut cfg, name, *v)?;
            }
            let scenario = Scenario::new(cfg, &base.origin)?;
            let mut seeds = std::collections::BTreeMap::new();
            if args.monte_carlo > 0 {
                seeds.insert("monte_carlo".to_owned(), args.seed);
            }
            Ok(match family {
                None => {
                    let provenance = Provenance::of(&scenario, seeds, &command_line);
                    vec![(point, None, scenario, provenance)]
                }
                Some(kind) => scenario
                    .family(kind)?
                    .into_iter()
                    .map(|m| {
                        let provenance = Provenance::of(&m.scenario, seeds.clone(), &command_line);
                        (point.clone(), Some(m.draw), m.scenario, provenance)
                    })
                    .collect(),
            })
        })
        .collect::<Result<Vec<_>, ScenarioError>>()?
        .concat();
    let mismatches: Vec<(u64, PlantMismatch)> = if args.monte_carlo == 0 {
        vec![(0, PlantMismatch::NOMINAL)]
    } else {
        (0..args.monte_carlo)
            .map(|i| (i, PlantMismatch::sample(args.seed, i)))
            .collect()
    };
    let mut jobs = Vec::new();
    for (point, member, scenario, provenance) in &scenarios {
        for m in &mismatches {
            jobs.extend(
                variants
                    .iter()
                    .map(|v| ((point, member, scenario, provenance), m, *v)),
            );
        }
    }
    let bar = progress_bar((jobs.len() * base.loop_config().steps) as u64, "sweeping");
    let tick = |n: usize| bar.inc(n as u64);
    let rows = jobs
        .par_iter()
        .map(
            |((point, member, scenario, provenance), (draw, mismatch), v)| {
                let run = scenario.run_variant(*v, mismatch, &tick)?;
                Ok((point, member, *draw, *mismatch, run.summary, provenance))
            },
        )
        .collect::<Result<Vec<_>, ScenarioError>>()?;
    bar.finish_and_clear();
    let mut header: Vec<String> = params.iter().map(|(n, _)| n.clone()).collect();
    if family.is_some() {
        header.extend(FAMILY_COLUMNS.map(|n| format!("family_{n}")));
    }
    header.push("draw".to_owned());
    header.extend(["m1", "m2", "l1", "l2", "wall_stiffness"].map(|n| format!("mismatch_{n}")));
    let mut records = Vec::with_capacity(rows.len());
    for (point, member, draw, m, summary, provenance) in &rows {
        let serde_json::Value::Object(map) = serde_json::to_value(summary)? else {
            unreachable!("a summary serialises to an object");
        };
        if records.is_empty() {
            header.extend(map.keys().cloned());
            header.extend(PROVENANCE_COLUMNS.map(str::to_owned));
        }
        let mut record: Vec<String> = point.iter().map(|v| format!("{v:?}")).collect();
        if let Some(d) = member {
            record.push(d.index.to_string());
            record.extend(
                [d.m1, d.m2, d.cos_amplitude, d.frequency[0], d.frequency[1]]
                    .into_iter()
                    .chain([d.wall_offset, d.wall_stiffness])
                    .map(|v| format!("{v:?}")),
            );
        }
        record.push(draw.to_string());
        record.extend([m.m1, m.m2, m.l1, m.l2, m.wall_stiffness].map(|v| format!("{v:?}")));
        record.extend(map.values().map(|v| match v {
            serde_json::Value::Null => String::new(),
            serde_json::Value::String(s) => s.clone(),
            other => other.to_string(),
        }));
        record.extend(provenance_cells(provenance));
        records.push(record);
    }
    file.write(|w| {
        let mut csv = csv::Writer::from_writer(w);
        csv.write_record(&header)?;
        for r in &records {
            csv.write_record(r)?;
        }
        csv.flush()
    })
    .map_err(|e| CliError::path(&args.out, e))?;
    writeln!(
        out,
        "{} runs written to {}",
        records.len(),
        args.out.display()
    )?;
    Ok(Status::of(rows.iter().map(|(_, _, _, _, s, _)| s)))
}
