//! Sensing: what noise on the measured force does. The paper scenario with 0.05 N RMS of white
//! noise on the force (the scenario file's noise example, force only; exact otherwise and no
//! actuator limit), reported: whether each law stays stable, its accuracy, and what the noise
//! costs in command. With their 1500 rad/s command filter the NN laws on the SEA plants stay
//! stable and accurate (with the earlier 500 rad/s filter they diverged, 278 and 281 mm), but
//! only by asking tens of kN of noise: not a result a real actuator reproduces, so not a gate.

use sea_sim::scenario::VariantSummary;

use super::accuracy::ACCURACY;
use super::{Family, Settings, raw, stable};
use crate::claims::ClaimDef;
use crate::experiment::Experiment;

pub const FAMILY: Family = Family {
    name: "sensing",
    experiments,
    claims,
    tables: super::no_tables,
};

/// The paper scenario with 0.05 N of force-measurement noise.
const PAPER_NOISY: &str = "paper-force-noise";

const NOISE_WHY: &str = "Reported: 0.05 N of noise on the measured force (seed 1, exact otherwise, \
no actuator limit) and how far the laws' assumption of an exact force carries; stable: 1 = yes, \
0 = no. The command's RMS says what the noise costs: the SEA laws pass it to the actuator \
multiplied by about M_p ω_n²/K_p (docs/math.md §6.5).";

fn experiments(_: &Settings) -> Vec<Experiment> {
    let variants: Vec<&'static str> = ACCURACY.iter().map(|a| a.0).collect();
    let mut noise = toml::Table::new();
    noise.insert("seed".into(), 1.into());
    noise.insert("force".into(), 0.05.into());
    vec![Experiment::new(PAPER_NOISY, &variants).set("simulation.noise", noise)]
}

/// The reported figures of the noisy run, stable or not: name, unit and metric.
#[allow(clippy::type_complexity)]
const FIGURES: &[(&str, &str, fn(&VariantSummary) -> Option<f64>)] = &[
    (
        "sensing: free-space RMS with 0.05 N force noise",
        "mm",
        |s| s.metrics.tracking_rms_free_m.map(|m| m * 1e3),
    ),
    (
        "sensing: impedance residual with 0.05 N force noise",
        "%",
        |s| s.metrics.impedance_residual_rel.map(|r| r * 1e2),
    ),
    ("sensing: RMS |τ| with 0.05 N force noise", "N", |s| {
        Some(s.metrics.command_rms)
    }),
];

fn claims(_: &Settings) -> Vec<ClaimDef> {
    let mut out = Vec::new();
    for &(variant, ..) in ACCURACY {
        out.push(ClaimDef::new(
            "sensing: stable with 0.05 N force noise",
            variant,
            "",
            NOISE_WHY,
            stable(PAPER_NOISY, variant, vec![]),
        ));
        for &(name, unit, metric) in FIGURES {
            out.push(ClaimDef::new(
                name,
                variant,
                unit,
                NOISE_WHY,
                raw(PAPER_NOISY, variant, vec![], metric),
            ));
        }
    }
    out
}
