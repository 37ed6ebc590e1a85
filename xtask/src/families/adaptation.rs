//! Claim 4: the NN law from zero weights learns what the model-based law is given. Against
//! fair alternatives: the model-based law with a wrong model (the masses of the Monte-Carlo
//! draws, lengths nominal), and the same law given the nominal gravity alone (PD plus gravity,
//! same gains); adaptation off (zero weights: no gravity compensation at all) is a report. Whether a replay with the final weights frozen keeps the gain (learning, not
//! tracking), at the paper's setting and at the learning settings of `docs/math.md` §4; the
//! gain sweep; the weight norm.

use sea_sim::scenario::VariantSummary;

use super::accuracy::PAPER;
use super::robustness::MASSES;
use super::{Family, Settings, of, ratio, raw};
use crate::claims::{Bound, Break, ClaimDef};
use crate::experiment::{Experiment, Results};

pub const FAMILY: Family = Family {
    name: "adaptation",
    experiments,
    claims,
    tables: super::no_tables,
};

/// The paper scenario's NN variants with adaptation off (zero weights).
pub const OFF: &str = "no-adaptation";
const GAINS: &str = "gain-sweep";
/// The model-based variants given the nominal model's gravity term alone (`[model] terms =
/// "gravity"`): a PD law on the impedance error plus gravity.
const PD_GRAVITY: &str = "pd-gravity";

/// A learning setting: experiment id, variant, whether the network learns on the joints, the
/// sweep parameters, and whether its claims are gates (they held with a margin and the run
/// is stable).
struct Learning {
    id: &'static str,
    off: &'static str,
    variant: &'static str,
    joints: bool,
    params: &'static [(&'static str, f64)],
    gate: bool,
}

/// The paper's setting, slow forgetting on the rigid robot and on the SEA plant (there chosen
/// on the tuning family: the most accurate of `σ` 0.001–0.005 × `Γ` 100, 300, `docs/math.md`
/// §4; it does not keep half its gain across the family, so a target), and the network on the
/// arm's joints (its input scaling `q₀ = (−1.04, 2.5)` rad, `s_q = π`: the path spans a full
/// turn of `q1`), at `K_1 = 40` on the SEA plant (at the paper's 30 the run stays over 20 mm).
const LEARNING: &[Learning] = &[
    Learning {
        id: "paper",
        off: OFF,
        variant: "nn-consistent-rigid",
        joints: false,
        params: &[],
        gate: false,
    },
    Learning {
        id: "paper",
        off: OFF,
        variant: "nn-consistent-sea",
        joints: false,
        params: &[],
        gate: false,
    },
    Learning {
        id: "learning-rigid",
        off: "learning-rigid-off",
        variant: "nn-consistent-rigid",
        joints: false,
        params: &[("sigma", 0.001), ("gamma", 300.0), ("width", 4.0)],
        gate: true,
    },
    Learning {
        id: "learning-sea",
        off: "learning-sea-off",
        variant: "nn-consistent-sea",
        joints: false,
        params: &[("sigma", 0.001), ("gamma", 300.0)],
        gate: false,
    },
    Learning {
        id: "learning-joint-rigid",
        off: "learning-joint-rigid-off",
        variant: "nn-consistent-rigid",
        joints: true,
        params: &[("sigma", 0.002), ("gamma", 100.0)],
        gate: true,
    },
    Learning {
        id: "learning-joint-sea",
        off: "learning-joint-sea-off",
        variant: "nn-consistent-sea",
        joints: true,
        params: &[("k1", 40.0), ("sigma", 0.005), ("gamma", 30.0)],
        gate: false,
    },
];

const FROZEN_WHY: &str = "A replay of the run with the final weights frozen must keep at least half of \
the learning's gain, (off − frozen)/(off − on) ≥ 0.5, or the network tracks (a fast adaptive \
compensator) rather than learns the model (off and the replay are taken as they come: both may \
be far off the path). Accuracy as in claims 1, 2. Gated where it held (0.55–0.65) on a stable \
run; a target elsewhere: the joint-network setting on the SEA plant (18 mm, 0.64 under the old \
1 m error bound) is not stable, and slow forgetting on the SEA plant keeps a median 0.34 of its \
gain across the tuning family (docs/math.md §4).";
const OFF_WHY: &str = "Adaptation off means zero weights, h = 0: no gravity compensation at all. Not a \
fair alternative, so a report.";
const PD_GRAVITY_WHY: &str = "The baseline a lab would try first: the same law and gains given the \
nominal model's gravity alone, h = G (a PD law on the impedance error plus gravity; [model] \
terms = \"gravity\"), against the NN law from zero weights, which is given no model. The NN law's \
free-space RMS over the baseline's (taken stable or not: at these gains the baseline stays about \
0.2 m off the path at the worst). Gated at ≤ 0.5, the NN law at least twice as accurate: measured \
0.08 (rigid) and 0.17 (SEA) when it became a gate; it must fail with adaptation off.";
const NORM_WHY: &str = "Reported: a diverging run is caught by `stable`, not by a norm bound.";
const GAIN_WHY: &str = "A monotone claim needs a margin: the error must drop by ≥ 10 % per doubling of \
K_1, K_2 (ratio ≤ 0.9). Measured about 0.96, so a report.";
const MASS_WHY: &str = "The fair alternative: the model-based law given a wrong model, the masses of the \
Monte-Carlo draws (±20 %, lengths nominal). The median over the draws of the NN law's free-space \
RMS over the model law's. Gated where the NN law beats the mismatched model (ratio ≤ 0.9, a tenth \
better); reported where it does not.";

impl Learning {
    /// How the report names it, e.g. `nn-consistent-rigid, σ = 0.001, Γ = 300, b = 4`.
    fn label(&self) -> String {
        let mut parts = vec![self.variant.to_owned()];
        if self.joints {
            parts.push("network on the joints".to_owned());
        }
        for (k, x) in self.params {
            let symbol = match *k {
                "k1" => "K_1",
                "sigma" => "σ",
                "gamma" => "Γ",
                _ => "b",
            };
            parts.push(format!("{symbol} = {x}"));
        }
        parts.join(", ")
    }

    /// Its experiment and the adaptation-off one (zero weights in either coordinates: the
    /// joint view's own run with adaptation off nears a singularity, which the view refuses).
    fn experiments(&self) -> Vec<Experiment> {
        let mut on = Experiment::new(self.id, &[self.variant]);
        let mut off = Experiment::new(self.off, &[self.variant]).set("nn.adapt", false);
        if self.joints {
            on = on
                .set("nn.coordinates", "joint")
                .set("nn.scale.position_offset", vec![-1.04, 2.5])
                .set("nn.scale.position", std::f64::consts::PI);
        }
        for (k, v) in self.params {
            on = on.sweep(k, &[*v]);
            off = off.sweep(k, &[*v]);
        }
        vec![on, off]
    }
}

fn experiments(_: &Settings) -> Vec<Experiment> {
    let mut out = vec![
        Experiment::new(OFF, &["nn-consistent-rigid", "nn-consistent-sea"]).set("nn.adapt", false),
        Experiment::new(
            PD_GRAVITY,
            &["model-consistent-rigid", "model-consistent-sea"],
        )
        .set("model.terms", "gravity"),
        Experiment::new(GAINS, &["nn-consistent-rigid"])
            .sweep("k1", &[30.0, 60.0, 120.0])
            .sweep("k2", &[40.0, 80.0, 160.0]),
    ];
    out.extend(
        LEARNING
            .iter()
            .filter(|l| l.id != "paper")
            .flat_map(Learning::experiments),
    );
    out
}

/// The free-space RMS (m) of a summary.
fn free(s: &VariantSummary) -> Option<f64> {
    s.metrics.tracking_rms_free_m
}

/// The `q`-quantile (nearest rank) of `v`, `None` when empty.
fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    Some(v[v.len() / 2])
}

/// The fair comparison on `plant`: the median over the mass draws of NN / model free RMS
/// (a draw where either is unstable counts as a loss for the unstable law).
fn against_wrong_model(plant: &'static str) -> impl Fn(&Results) -> Option<f64> + Send + Sync {
    move |r: &Results| {
        let o = r.outcome(MASSES)?;
        let at = |law: &str, draw: u64| {
            o.runs.iter().find(|run| {
                run.summary.name == format!("{law}-consistent-{plant}")
                    && run.draw.is_some_and(|d| d.0 == draw)
            })
        };
        let draws: Vec<u64> = o
            .runs
            .iter()
            .filter_map(|run| run.draw.map(|d| d.0))
            .collect();
        let mut draws = draws;
        draws.dedup();
        let ratios: Vec<f64> = draws
            .iter()
            .filter_map(|&d| {
                let value = |law| {
                    at(law, d).map(|run| {
                        if run.summary.stable {
                            free(&run.summary).unwrap_or(f64::INFINITY)
                        } else {
                            f64::INFINITY
                        }
                    })
                };
                Some(value("nn")? / value("model")?)
            })
            .collect();
        median(ratios).filter(|m| !m.is_nan())
    }
}

fn claims(_: &Settings) -> Vec<ClaimDef> {
    let mut out = Vec::new();
    for plant in ["rigid", "sea"] {
        let c = ClaimDef::new(
            "4 NN / model law with a wrong model (masses ±20 %), free RMS",
            format!("consistent laws, {plant} plant (median over draws)"),
            "ratio",
            MASS_WHY,
            against_wrong_model(plant),
        );
        // The NN law beats the mismatched model law on the rigid robot (0.55 over the quick
        // run's draws when it became a gate); on the SEA plant it does not (1.17).
        out.push(if plant == "rigid" {
            c.gate(Bound::AtMost(0.9), &[])
        } else {
            c
        });
    }
    for (nn, baseline, plant) in [
        ("nn-consistent-rigid", "model-consistent-rigid", "rigid"),
        ("nn-consistent-sea", "model-consistent-sea", "sea"),
    ] {
        let nn = of(PAPER, nn, vec![], free);
        let baseline = raw(PD_GRAVITY, baseline, vec![], free);
        out.push(
            ClaimDef::new(
                "4 NN law / PD plus gravity (same gains), free RMS",
                format!("consistent laws, {plant} plant"),
                "ratio",
                PD_GRAVITY_WHY,
                move |r: &Results| ratio(nn(r), baseline(r)),
            )
            .gate(
                Bound::AtMost(0.5),
                &[Break::Substitute {
                    exp: PAPER,
                    by: OFF,
                }],
            ),
        );
    }
    for l in LEARNING {
        let label = l.label();
        let point: Vec<(&'static str, f64)> = l.params.to_vec();
        let on = of(l.id, l.variant, point.clone(), free);
        let off = raw(l.off, l.variant, point.clone(), free);
        let frozen = of(l.id, l.variant, point.clone(), |s| {
            s.frozen_replay_tracking_rms_free_m
        });
        let adaptation_off = [Break::Substitute {
            exp: l.id,
            by: l.off,
        }];
        let claim = |c: ClaimDef, bound| {
            if l.gate {
                c.gate(bound, &adaptation_off)
            } else {
                c.target(bound)
            }
        };
        if l.id != "paper" {
            let (free_mm, res_pct) =
                super::accuracy::limits(l.variant).expect("a consistent variant");
            out.push(claim(
                ClaimDef::new(
                    "1 free-space RMS error",
                    &label,
                    "mm",
                    FROZEN_WHY,
                    of(l.id, l.variant, point.clone(), |s| free(s).map(|m| m * 1e3)),
                ),
                Bound::AtMost(free_mm),
            ));
            out.push(claim(
                ClaimDef::new(
                    "2 impedance residual (RMS, rel.)",
                    &label,
                    "%",
                    FROZEN_WHY,
                    of(l.id, l.variant, point.clone(), |s| {
                        s.metrics.impedance_residual_rel.map(|r| r * 1e2)
                    }),
                ),
                Bound::AtMost(res_pct),
            ));
        }
        out.push(ClaimDef::new(
            "4 final weight norm",
            &label,
            "",
            NORM_WHY,
            of(l.id, l.variant, point.clone(), |s| {
                s.metrics.final_weight_norm
            }),
        ));
        let on2 = of(l.id, l.variant, point.clone(), free);
        let off2 = raw(l.off, l.variant, point.clone(), free);
        out.push(ClaimDef::new(
            "4 free-space RMS, adaptation off (zero weights) / on",
            &label,
            "ratio",
            OFF_WHY,
            move |r: &Results| ratio(off2(r), on2(r)),
        ));
        let kept = ClaimDef::new(
            "4 frozen-weight replay: share of the gain kept",
            &label,
            "",
            FROZEN_WHY,
            move |r: &Results| {
                let (off, on, frozen) = (off(r)?, on(r)?, frozen(r)?);
                Some((off - frozen) / (off - on))
            },
        );
        out.push(claim(kept, Bound::AtLeast(0.5)));
    }
    let pairs = [(30.0, 40.0), (60.0, 80.0), (120.0, 160.0)];
    for w in pairs.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        let a = of(
            GAINS,
            "nn-consistent-rigid",
            vec![("k1", hi.0), ("k2", hi.1)],
            free,
        );
        let b = of(
            GAINS,
            "nn-consistent-rigid",
            vec![("k1", lo.0), ("k2", lo.1)],
            free,
        );
        out.push(ClaimDef::new(
            "4 free-space RMS per doubling of K_1, K_2",
            format!(
                "nn-consistent-rigid, K = ({}, {}) / ({}, {})",
                hi.0, hi.1, lo.0, lo.1
            ),
            "ratio",
            GAIN_WHY,
            move |r: &Results| ratio(a(r), b(r)),
        ));
    }
    out
}
