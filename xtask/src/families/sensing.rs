//! Sensing: what measurement noise does. The NN law on the SEA plant with 0.05 N of noise on
//! the measured force (the scenario file's noise example, force only) tracks hundreds of
//! millimetres off its path and chatters on the wall: it must come out unstable, and it is
//! the run the accuracy claims must fail on (`Break::Substitute`).

use super::accuracy::{ACCURACY, PAPER_NOISY};
use super::{Family, Settings, stable};
use crate::claims::ClaimDef;
use crate::experiment::{Experiment, Results};

pub const FAMILY: Family = Family {
    name: "sensing",
    experiments,
    claims,
    tables: super::no_tables,
};

const NOISE_WHY: &str = "Reported: the laws assume an exact force measurement; 0.05 N of noise on it \
(seed 1) shows how far that assumption carries. 1 = stable, 0 = not.";

fn experiments(_: &Settings) -> Vec<Experiment> {
    let variants: Vec<&'static str> = ACCURACY.iter().map(|a| a.0).collect();
    let mut noise = toml::Table::new();
    noise.insert("seed".into(), 1.into());
    noise.insert("force".into(), 0.05.into());
    vec![Experiment::new(PAPER_NOISY, &variants).set("simulation.noise", noise)]
}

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
        out.push(ClaimDef::new(
            "sensing: free-space RMS with 0.05 N force noise",
            variant,
            "mm",
            NOISE_WHY,
            move |r: &Results| {
                r.run(PAPER_NOISY, variant, &[])
                    .and_then(|run| run.summary.metrics.tracking_rms_free_m)
                    .map(|m| m * 1e3)
            },
        ));
    }
    out
}
