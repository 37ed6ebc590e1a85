//! Claims 1 and 2: free-space tracking after the transient and the impedance residual in
//! contact, every variant of the paper scenario (thresholds for the consistent ones), and the
//! static contact force against its closed form.

use sea_sim::scenario::Variant;

use super::adaptation::OFF;
use super::impact::UNAWARE;
use super::{Family, Settings, of};
use crate::claims::{Bound, Break, ClaimDef};
use crate::experiment::{Experiment, Results};

pub const FAMILY: Family = Family {
    name: "accuracy",
    experiments,
    claims,
    tables: super::no_tables,
};

/// The paper scenario, every variant: the run most claims read.
pub const PAPER: &str = "paper";
const STATIC: &str = "static-contact";
const STATIC_UNAWARE: &str = "static-contact-unaware";

/// The thresholds of claims 1 and 2 for the consistent variants: (variant, free-space RMS in
/// mm, impedance residual in %).
pub const ACCURACY: &[(&str, f64, f64)] = &[
    ("model-consistent-sea", 10.0, 2.0),
    ("model-consistent-rigid", 5.0, 1.0),
    ("nn-consistent-rigid", 10.0, 2.0),
    ("nn-consistent-sea", 20.0, 5.0),
    ("model-consistent-joint-sea", 5.0, 2.0),
    ("nn-consistent-joint-sea", 20.0, 5.0),
];

const ACCURACY_WHY: &str = "The targets of the control-law work: model law 10 mm / 2 % on the SEA plant, \
5 mm / 1 % on the rigid robot; NN law from zero weights 10 mm / 2 % rigid, 20 mm / 5 % on the \
SEA plant; on the joint-SEA plant (not in the paper) what the 40 s run reaches with a margin. \
Free space: no contact, after the 2 s transient; residual: RMS of D_d ė + K_d e + τ_f over RMS \
of τ_f in contact.";
const LITERAL_WHY: &str =
    "Paper-literal variants are reported whatever they do (docs/math.md §3.1, §4).";
const STATIC_WHY: &str = "A desired point 0.1 m inside the wall must settle where K_d e = −τ_f meets \
the wall: τ_f* = k_w K_d (y_d − 0.4)/(K_d + k_w) = 1.923 N; 1 % of it.";

/// The (free-space mm, residual %) thresholds of `variant`, if it has any.
pub fn limits(variant: &str) -> Option<(f64, f64)> {
    ACCURACY.iter().find(|a| a.0 == variant).map(|a| (a.1, a.2))
}

/// The broken results a gate of claim 1 (`contact` false) or 2 (`contact` true) on `variant`
/// must fail on, besides diverged runs: a contact-unaware law for the residual, adaptation off
/// for the NN law's free-space error (the joint-SEA variants have neither run).
fn breaks(variant: &str, contact: bool) -> Vec<Break> {
    let substitute = |by| Break::Substitute { exp: PAPER, by };
    let mut out = Vec::new();
    let on_paper_plants = !variant.ends_with("joint-sea");
    if contact && on_paper_plants {
        out.push(substitute(UNAWARE));
    }
    if !contact && on_paper_plants && variant.starts_with("nn") {
        out.push(substitute(OFF));
    }
    out
}

fn experiments(_: &Settings) -> Vec<Experiment> {
    let y_d = 0.5;
    let fixed = |offset: f64| {
        let mut t = toml::Table::new();
        t.insert("offset".into(), offset.into());
        toml::Value::Table(t)
    };
    let static_contact = |id| {
        Experiment::new(id, &["model-consistent-sea", "model-consistent-rigid"])
            .set("start", vec![0.8, 0.3])
            .set("trajectory", vec![fixed(0.8), fixed(y_d)])
            .set("simulation.duration", 8.0)
    };
    vec![
        Experiment::new(PAPER, &[]).with_traces(),
        static_contact(STATIC),
        static_contact(STATIC_UNAWARE).set("controller.force_feedback", false),
    ]
}

fn claims(_: &Settings) -> Vec<ClaimDef> {
    let mut out = Vec::new();
    for v in Variant::all() {
        let name = v.to_string();
        let limits = limits(&name);
        let why = if limits.is_some() {
            ACCURACY_WHY
        } else {
            LITERAL_WHY
        };
        let free = ClaimDef::new(
            "1 free-space RMS error",
            &name,
            "mm",
            why,
            of(PAPER, &name, vec![], |s| {
                s.metrics.tracking_rms_free_m.map(|m| m * 1e3)
            }),
        );
        let residual = ClaimDef::new(
            "2 impedance residual (RMS, rel.)",
            &name,
            "%",
            why,
            of(PAPER, &name, vec![], |s| {
                s.metrics.impedance_residual_rel.map(|r| r * 1e2)
            }),
        );
        match limits {
            Some((free_mm, res_pct)) => {
                out.push(free.gate(Bound::AtMost(free_mm), &breaks(&name, false)));
                out.push(residual.gate(Bound::AtMost(res_pct), &breaks(&name, true)));
            }
            None => out.extend([free, residual]),
        }
        out.push(ClaimDef::new(
            "1 free-space max error",
            &name,
            "mm",
            why,
            of(PAPER, &name, vec![], |s| {
                s.metrics.tracking_max_free_m.map(|m| m * 1e3)
            }),
        ));
    }
    let (kd, kw, d, y_d) = (20.0, 500.0, 0.4, 0.5);
    let force = kw * ((kd * y_d + kw * d) / (kd + kw) - d);
    for v in ["model-consistent-sea", "model-consistent-rigid"] {
        out.push(
            ClaimDef::new(
                "2 static contact force vs closed form",
                v,
                "% error",
                STATIC_WHY,
                move |r: &Results| {
                    let run = r.run(STATIC, v, &[])?;
                    run.summary
                        .stable
                        .then(|| (run.final_force[1] - force).abs() / force * 1e2)
                },
            )
            .gate(
                Bound::AtMost(1.0),
                &[Break::Substitute {
                    exp: STATIC,
                    by: STATIC_UNAWARE,
                }],
            ),
        );
    }
    out
}
