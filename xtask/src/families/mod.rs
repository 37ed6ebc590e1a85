//! The claim table: every experiment and every claim of `cargo xtask validate`, declared once,
//! by claim family (`docs/math.md` §5). A family is one module here and one line in
//! [`FAMILIES`]: its experiments, its claims, and the tables it adds to the report.

mod accuracy;
mod adaptation;
mod effort;
mod impact;
mod rig;
mod robustness;
mod sensing;

use std::path::Path;

use sea_sim::scenario::VariantSummary;

use crate::Error;
use crate::claims::ClaimDef;
use crate::experiment::{Experiment, Results};

/// How large a run: `--quick` shortens the Monte Carlo sets only.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// The shortened run.
    pub quick: bool,
}

/// One claim family.
pub struct Family {
    /// Its name.
    pub name: &'static str,
    /// The experiments it declares (ids unique across families; a family may use another's).
    pub experiments: fn(&Settings) -> Vec<Experiment>,
    /// Its claims.
    pub claims: fn(&Settings) -> Vec<ClaimDef>,
    /// Markdown tables (and figures, written into the folder given) it adds after the claim
    /// table (may be empty).
    pub tables: fn(&Settings, &Results, &Path) -> Result<String, Error>,
}

/// Every family, in report order.
pub const FAMILIES: &[Family] = &[
    accuracy::FAMILY,
    impact::FAMILY,
    adaptation::FAMILY,
    robustness::FAMILY,
    effort::FAMILY,
    sensing::FAMILY,
    rig::FAMILY,
];

/// Every experiment of every family.
pub fn experiments(s: &Settings) -> Vec<Experiment> {
    FAMILIES.iter().flat_map(|f| (f.experiments)(s)).collect()
}

/// Every claim of every family, in report order.
pub fn claims(s: &Settings) -> Vec<ClaimDef> {
    FAMILIES.iter().flat_map(|f| (f.claims)(s)).collect()
}

/// Every family's tables, its figures written into `figures`.
pub fn tables(s: &Settings, r: &Results, figures: &Path) -> Result<String, Error> {
    FAMILIES.iter().map(|f| (f.tables)(s, r, figures)).collect()
}

/// A metric of the stable nominal run of `variant` in experiment `exp` at `point`.
pub fn of(
    exp: &'static str,
    variant: impl Into<String>,
    point: Vec<(&'static str, f64)>,
    f: impl Fn(&VariantSummary) -> Option<f64> + Send + Sync + 'static,
) -> impl Fn(&Results) -> Option<f64> + Send + Sync + 'static {
    let variant = variant.into();
    move |r: &Results| r.stable(exp, &variant, &point).and_then(&f)
}

/// A metric of the nominal run of `variant` in experiment `exp` at `point`, stable or not
/// (a baseline far off the path by design, a run whose failure is itself the report).
pub fn raw(
    exp: &'static str,
    variant: &'static str,
    point: Vec<(&'static str, f64)>,
    f: fn(&VariantSummary) -> Option<f64>,
) -> impl Fn(&Results) -> Option<f64> + Send + Sync + 'static {
    move |r: &Results| r.run(exp, variant, &point).and_then(|run| f(&run.summary))
}

/// 1 for a stable nominal run of `variant` in experiment `exp` at `point`, 0 for an unstable
/// one; `None` when the run is missing.
pub fn stable(
    exp: &'static str,
    variant: impl Into<String>,
    point: Vec<(&'static str, f64)>,
) -> impl Fn(&Results) -> Option<f64> + Send + Sync + 'static {
    let variant = variant.into();
    move |r: &Results| {
        r.run(exp, &variant, &point)
            .map(|run| f64::from(u8::from(run.summary.stable)))
    }
}

/// The share of `exp`'s draws (Monte Carlo or family) on which `variant` is stable and
/// within `free_mm` of free-space RMS and `res_pct` of impedance residual; `None` without
/// draws.
pub fn share_within(
    exp: &'static str,
    variant: &'static str,
    free_mm: f64,
    res_pct: f64,
) -> impl Fn(&Results) -> Option<f64> + Send + Sync + 'static {
    move |r: &Results| {
        let runs: Vec<_> = r
            .outcome(exp)?
            .runs
            .iter()
            .filter(|run| run.draw.is_some() && run.summary.name == variant)
            .collect();
        let meets = runs
            .iter()
            .filter(|run| {
                let m = &run.summary.metrics;
                run.summary.stable
                    && m.tracking_rms_free_m.is_some_and(|e| e * 1e3 <= free_mm)
                    && m.impedance_residual_rel.is_some_and(|e| e * 1e2 <= res_pct)
            })
            .count();
        (!runs.is_empty()).then(|| meets as f64 / runs.len() as f64)
    }
}

/// No tables.
fn no_tables(_: &Settings, _: &Results, _: &Path) -> Result<String, Error> {
    Ok(String::new())
}

/// `a / b` of two optional numbers.
pub fn ratio(a: Option<f64>, b: Option<f64>) -> Option<f64> {
    a.zip(b).map(|(a, b)| a / b)
}

/// The experiment whose traces draw Figure 1.
pub const FIGURE_EXPERIMENT: &str = accuracy::PAPER;
