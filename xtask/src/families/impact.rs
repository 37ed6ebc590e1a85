//! Claim 3: the impact, SEA against rigid: the peak force, the peak force rate and the impact
//! energy over the first 50 ms of the first contact (`metrics.impact_window`), once with both
//! robots driven to the same target impedance and once with a contact-unaware position law
//! (the same law with the measured force taken as 0, `controller.force_feedback = false`).

use sea_sim::metrics::Impact;

use super::accuracy::PAPER;
use super::{Family, Settings, of, ratio};
use crate::claims::ClaimDef;
use crate::experiment::{Experiment, Results};

pub const FAMILY: Family = Family {
    name: "impact",
    experiments,
    claims,
    tables: super::no_tables,
};

/// The paper scenario's consistent laws with the force taken as 0: a position law that does
/// not expect the wall.
pub const UNAWARE: &str = "contact-unaware";

const IMPACT_WHY: &str = "The paper claims a gentler first collision with the SEA than without. \
The figures are taken over the first 50 ms of the contact, the impact itself (the peak over \
0.5 s was the quasi-static impedance force). None holds with a margin (≤ 0.9, a tenth \
gentler), so every ratio is reported whichever way it comes out.";

/// A compared figure: its name and how to read it.
type Figure = (&'static str, fn(&Impact) -> f64);

/// The figures compared.
const FIGURES: &[Figure] = &[
    ("peak force", |i| i.peak_force_n),
    ("peak force rate", |i| i.peak_force_rate_n_s),
    ("impact energy", |i| i.energy_j),
];

fn experiments(_: &Settings) -> Vec<Experiment> {
    vec![
        Experiment::new(
            UNAWARE,
            &[
                "model-consistent-sea",
                "model-consistent-rigid",
                "nn-consistent-sea",
                "nn-consistent-rigid",
            ],
        )
        .set("controller.force_feedback", false),
    ]
}

fn claims(_: &Settings) -> Vec<ClaimDef> {
    let mut out = Vec::new();
    for (exp, setting) in [(PAPER, "impedance law"), (UNAWARE, "contact-unaware law")] {
        for law in ["model", "nn"] {
            for &(figure, f) in FIGURES {
                let sea = of(exp, format!("{law}-consistent-sea"), vec![], move |s| {
                    s.metrics.first_impact.as_ref().map(f)
                });
                let rigid = of(exp, format!("{law}-consistent-rigid"), vec![], move |s| {
                    s.metrics.first_impact.as_ref().map(f)
                });
                let c = ClaimDef::new(
                    format!("3 first impact: {figure}, SEA / rigid"),
                    format!("{law}-consistent, {setting}"),
                    "ratio",
                    IMPACT_WHY,
                    move |r: &Results| ratio(sea(r), rigid(r)),
                );
                out.push(c);
            }
        }
    }
    out
}
