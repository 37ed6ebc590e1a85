//! Claim 5: a seeded Monte Carlo of plant mismatch (masses and lengths ±20 %, wall stiffness
//! ±50 %), and its mass part and length part apart. Draws whose path the drawn arm cannot
//! reach with a margin (`experiment::REACH_MARGIN`) measure nothing: they are rejected and
//! counted. Reported: the share of draws meeting claims 1 and 2 per variant, and of draws with
//! a gentler first impact (peak force over 50 ms) with the SEA than without.

use super::accuracy::ACCURACY;
use super::{Family, Settings};
use crate::claims::ClaimDef;
use crate::experiment::{Draws, Experiment, Mismatch, Results};

pub const FAMILY: Family = Family {
    name: "robustness",
    experiments,
    claims,
    tables: super::no_tables,
};

/// The Monte Carlo of masses only (lengths and wall nominal): a wrong dynamic model.
pub const MASSES: &str = "monte-carlo-masses";
const ALL: &str = "monte-carlo";
const LENGTHS: &str = "monte-carlo-lengths";
const SEED: u64 = 7;

const MC_WHY: &str = "Reported: the thresholds of claims 1 and 2 are set for the nominal plant; the \
share of mismatched draws that still meet them says how robust each law is. Unreachable draws \
are rejected, not counted as failures.";

fn draws(s: &Settings, part: Mismatch) -> Draws {
    Draws::MonteCarlo {
        n: if s.quick { 3 } else { 8 },
        seed: SEED,
        part,
    }
}

fn experiments(s: &Settings) -> Vec<Experiment> {
    let variants: Vec<&'static str> = ACCURACY.iter().map(|a| a.0).collect();
    [
        (ALL, Mismatch::All),
        (MASSES, Mismatch::Masses),
        (LENGTHS, Mismatch::Lengths),
    ]
    .into_iter()
    .map(|(id, part)| Experiment::new(id, &variants).draws(draws(s, part)))
    .collect()
}

/// The share of `exp`'s draws where `law`'s SEA run has a smaller first-impact peak force
/// than its rigid run (both stable).
fn gentler(exp: &'static str, law: &'static str) -> impl Fn(&Results) -> Option<f64> + Send + Sync {
    move |r: &Results| {
        let o = r.outcome(exp)?;
        let peak = |plant: &str, draw: u64| {
            o.runs
                .iter()
                .find(|run| {
                    run.summary.name == format!("{law}-consistent-{plant}")
                        && run.draw.is_some_and(|d| d.0 == draw)
                        && run.summary.stable
                })
                .and_then(|run| run.summary.metrics.first_impact.map(|i| i.peak_force_n))
        };
        let mut draws: Vec<u64> = o
            .runs
            .iter()
            .filter_map(|run| run.draw.map(|d| d.0))
            .collect();
        draws.dedup();
        let smaller = draws
            .iter()
            .filter(|&&d| {
                peak("sea", d)
                    .zip(peak("rigid", d))
                    .is_some_and(|(a, b)| a < b)
            })
            .count();
        (!draws.is_empty()).then(|| smaller as f64 / draws.len() as f64)
    }
}

fn claims(_: &Settings) -> Vec<ClaimDef> {
    let mut out = Vec::new();
    for (exp, what) in [
        (ALL, "masses, lengths, wall"),
        (MASSES, "masses only"),
        (LENGTHS, "lengths only"),
    ] {
        out.push(ClaimDef::new(
            format!("5 Monte Carlo ({what}): draws rejected as unreachable"),
            "all variants",
            "draws",
            MC_WHY,
            move |r: &Results| r.outcome(exp).map(|o| o.rejected.len() as f64),
        ));
        for &(variant, free_mm, res_pct) in ACCURACY {
            out.push(ClaimDef::new(
                format!("5 Monte Carlo ({what}): fraction meeting 1 and 2"),
                variant,
                "",
                MC_WHY,
                super::share_within(exp, variant, free_mm, res_pct),
            ));
        }
        if exp == ALL {
            for law in ["model", "nn"] {
                out.push(ClaimDef::new(
                    format!("5 Monte Carlo ({what}): fraction with SEA impact peak < rigid"),
                    format!("{law}-consistent"),
                    "",
                    MC_WHY,
                    gentler(exp, law),
                ));
            }
        }
    }
    out
}
