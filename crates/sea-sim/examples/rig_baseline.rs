//! Today's laws on the rigs: every consistent variant under `exact`, `lab` and `harsh`, on the
//! paper scenario and across its gated family, as a Markdown table (and the rows as JSON to the
//! file given by `--json FILE`).
//!
//! ```text
//! cargo run --release -p sea-sim --example rig_baseline -- [--duration S] [--no-family] [--json FILE]
//! ```

use std::process::ExitCode;

use sea_sim::rig::{Preset, rig_rows, rig_table};
use sea_sim::scenario::{FamilyKind, Scenario};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
            .cloned()
    };
    let mut paper = Scenario::paper();
    if let Some(d) = value("--duration") {
        let Ok(d) = d.parse::<f64>() else {
            eprintln!("error: --duration `{d}` is not a number");
            return ExitCode::FAILURE;
        };
        if let Err(e) = paper.set_duration(d) {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    }
    let family = (!args.iter().any(|a| a == "--no-family")).then_some(FamilyKind::Gated);
    let rows = match rig_rows(&paper, &Preset::ALL, family, &|_| {}) {
        Ok(rows) => rows,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::FAILURE;
        }
    };
    if let Some(path) = value("--json") {
        let json = serde_json::to_string_pretty(&rows).expect("rows serialise");
        if let Err(e) = std::fs::write(&path, json) {
            eprintln!("error: {path}: {e}");
            return ExitCode::FAILURE;
        }
    }
    print!("{}", rig_table(&rows, &paper.config.name));
    ExitCode::SUCCESS
}
