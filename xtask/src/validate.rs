//! `cargo xtask validate`: the paper's claims (`docs/math.md` §5), checked with numbers.
//!
//! The experiments and claims are declared in [`crate::families`]; this runs them in process
//! through the `sea-sim` library (typed summaries, no CSV), evaluates each claim, prints the
//! table and writes `docs/validation.md`. Every threshold is at least as strict as the targets
//! of the project's issues; where a target is not met the claim is reported as failing, never
//! loosened. A gate is a claim that holds today: a regression, or no measurement at all, fails
//! the command.

use std::path::Path;

use crate::Error;
use crate::claims::Kind;
use crate::experiment;
use crate::families::{self, Settings};
use crate::{report, selfcheck};

/// Runs every experiment, prints and writes the report; `Ok(false)` when a gate (or, with
/// `strict`, any claim) fails, or, with `self_check`, when a gate survives a broken result.
pub fn run(root: &Path, quick: bool, strict: bool, self_check: bool) -> Result<bool, Error> {
    let settings = Settings { quick };
    let paper: toml::Table = sea_sim::scenario::PAPER_TOML.parse()?;
    let command_line: Vec<String> = std::env::args().collect();
    let experiments = families::experiments(&settings);
    let defs = families::claims(&settings);
    let names: Vec<&str> = families::FAMILIES.iter().map(|f| f.name).collect();
    eprintln!(
        "running {} experiments of the families {}",
        experiments.len(),
        names.join(", ")
    );
    let results = experiment::run_all(&paper, &experiments, &command_line)?;
    let claims: Vec<_> = defs.iter().map(|d| d.evaluate(&results)).collect();
    let ok = claims.iter().all(|c| match c.kind {
        Kind::Gate => c.passed() == Some(true),
        Kind::Target => !strict || c.passed() == Some(true),
        Kind::Report => true,
    });
    report::print(&claims);
    let extra = families::tables(&settings, &results, &root.join("docs/figures"))?;
    report::write(
        root,
        &claims,
        &results,
        families::FIGURE_EXPERIMENT,
        quick,
        &extra,
    )?;
    if self_check {
        let (lines, survivors) = selfcheck::check(&defs, &results);
        for l in &lines {
            println!("self-check: {l}");
        }
        for s in &survivors {
            println!("self-check FAILED: {s}");
        }
        println!(
            "self-check: {} broken results failed their gates, {} did not",
            lines.len(),
            survivors.len()
        );
        return Ok(ok && survivors.is_empty());
    }
    Ok(ok)
}
