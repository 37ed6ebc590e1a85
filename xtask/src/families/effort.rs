//! Claim 6: actuator effort. For every SEA variant of the paper scenario the peak, 99th
//! percentile and RMS of `|τ|`, its 99th percentile in contact and the spring-deflection range;
//! the accuracy-first design over wall stiffnesses and its effort/accuracy trade-off; and the
//! bounded-effort design (`docs/math.md` §3.5) on the same walls, with effort figures its own
//! acceleration limit does not fix by construction (the 99th percentile of `|τ|` in contact,
//! and the peak with the limit doubled).

use std::path::Path;

use sea_sim::scenario::VariantSummary;

use super::accuracy::PAPER;
use super::{Family, Settings, of, raw, stable};
use crate::Error;
use crate::claims::{Bound, ClaimDef, fmt_num};
use crate::experiment::{Experiment, Outcome, Results, Run};
use crate::figures;

pub const FAMILY: Family = Family {
    name: "effort",
    experiments,
    claims,
    tables,
};

const SEA_VARIANTS: &[&str] = &[
    "model-consistent-sea",
    "model-literal-sea",
    "nn-consistent-sea",
    "nn-literal-sea",
    "model-consistent-joint-sea",
    "nn-consistent-joint-sea",
];
const WALLS: &str = "wall-sweep";
const TRADEOFF: &str = "tradeoff";
const LIMITED: &str = "output-limit";
const BOUNDED_WALLS: &str = "bounded-effort-walls";
const BOUNDED_DOUBLED: &str = "bounded-effort-limit-doubled";
const BOUNDED_NN: &str = "bounded-effort-nn-walls";
const BOUNDED_NN_OFF: &str = "bounded-effort-nn-off";
const BOUNDED_TRADEOFF: &str = "bounded-effort-tradeoff";
const BOUNDED_SLEW: &str = "bounded-effort-slew";
const BOUNDED_SLEW_JERK: &str = "bounded-effort-slew-jerk";
/// The actuator's slew limit of the `lab` rig (N/s), and the command filter's jerk limit that
/// matches it: `ρ/M_p` with `M_p` = 1 kg (m/s³).
const SLEW: f64 = 50_000.0;
/// The plausibility bounds on peak `|τ|` (N): model law, NN law on the SEA plant.
const EFFORT_MODEL_SEA: f64 = 350.0;
const EFFORT_NN_SEA: f64 = 500.0;
/// The bounded-effort design's acceleration limit (m/s²): `M_p r` = 320 N.
const LIMIT: f64 = 320.0;

/// The bounded-effort design of the consistent laws on the SEA plant (`docs/math.md` §3.5): a
/// time-optimal command filter with `|ϑ̈_d| ≤ 320 m/s²`, critically damped at 40 rad/s near
/// its target and feeding forward 0.6 of its input's acceleration; `K_1` scheduled from 10 at
/// contact onset back to 60 over 30 ms; `K_2 = 240`, `P = 40`, `D_d = 6` N s/m and a slow
/// force-rate estimate (`τ_c = 1` s). The NN law runs it with `K_1 = 180`; the joint-SEA
/// variants need `P = 100` for their coupling condition at `K_1 = 10`.
const BOUNDED_EFFORT: &[(&str, f64)] = &[
    ("controller.impedance.damping", 6.0),
    ("controller.gains.k1", 60.0),
    ("controller.gains.k2", 240.0),
    ("controller.gains.p", 40.0),
    ("controller.command_filter.omega", 40.0),
    ("controller.command_filter.acceleration_limit", LIMIT),
    ("controller.command_filter.acceleration_feedforward", 0.6),
    ("controller.force_rate_time_constant", 1.0),
    ("controller.contact_onset.k1", 10.0),
    ("controller.contact_onset.recovery", 0.03),
    (
        "overrides.model-consistent-joint-sea.controller.gains.p",
        100.0,
    ),
    (
        "overrides.nn-consistent-joint-sea.controller.gains.p",
        100.0,
    ),
    ("overrides.nn-consistent-sea.controller.gains.k1", 180.0),
    // The NN variants' own linear filter (paper.toml) gives way to the design's.
    (
        "overrides.nn-consistent-sea.controller.command_filter.omega",
        40.0,
    ),
    (
        "overrides.nn-consistent-joint-sea.controller.command_filter.omega",
        40.0,
    ),
];
/// An ablation: experiment id, what is taken out, its sweep parameters.
type Ablation = (&'static str, &'static str, &'static [(&'static str, f64)]);

/// One ingredient of the design taken out at a time.
const ABLATIONS: &[Ablation] = &[
    (
        "bounded-effort-ablation-feedforward",
        "no input-acceleration feedforward",
        &[("acc_ff", 0.0)],
    ),
    (
        "bounded-effort-ablation-onset",
        "no contact-onset schedule",
        &[("k1_onset", 60.0)],
    ),
    (
        "bounded-effort-ablation-force-rate",
        "fast force-rate estimate (τ_c = 0.2 s)",
        &[("force_tau", 0.2)],
    ),
    (
        "bounded-effort-ablation-gains",
        "the paper's K_1 = 30, K_2 = 40",
        &[("k1", 30.0), ("k2", 40.0)],
    ),
];
const SWEEP_WALLS: &[f64] = &[250.0, 500.0, 1000.0];
const BOUNDED_SWEEP_WALLS: &[f64] = &[250.0, 375.0, 500.0, 750.0, 1000.0];

const EFFORT_WHY: &str = "A physically plausible SEA command: peak |τ| ≤ 350 N with the model law, \
≤ 500 N with the NN law (the open goal); every other effort figure is reported.";
const WALL_WHY: &str =
    "The same gains on walls from 250 to 1000 N/m must keep the residual within 2 %.";
const BOUNDED_WHY: &str = "The bounded-effort design's accuracy targets: 5 mm and 1.5 % at the paper's \
wall, 2 % on the others (the NN law: 20 mm, 5 %).";
const SLEW_WHY: &str = "The bounded-effort design on an actuator whose command changes by at most \
50 kN/s (the lab rig's slew, exact sensing otherwise): without a jerk limit the tracker's jumps of \
its acceleration outrun the actuator (reported); with the filter's jerk limit set to the slew over \
M_p (50 000 m/s³, from the data sheet, not searched) every wall must stay stable and the paper's \
wall keep the design's targets, 5 mm and 1.5 %.";
const OWN_LIMIT_WHY: &str = "Reported: the design's peak is its own acceleration limit M_p r = 320 N \
plus a few newtons at every limit (the NN law: plus 28 N); it restates the design, it does not measure it.";
const P99_WHY: &str = "An effort figure the limit does not fix: the 99th percentile of |τ| in contact. \
Measured 42–56 N from 250 to 1000 N/m when it became a gate; gated at 75 N.";
const DOUBLED_WHY: &str = "The peak with the acceleration limit doubled (640 m/s²): whether the design \
stays within 350 N by more than its own limit. A target.";
const LIMITED_WHY: &str = "Reported: the accuracy-first design on an actuator limited to 350 N \
(controller.output_limit): the share of samples at the limit and whether it stays stable.";

/// Experiment `id` of `variants` on the bounded-effort design.
fn bounded(id: &'static str, variants: &[&'static str]) -> Experiment {
    BOUNDED_EFFORT
        .iter()
        .fold(Experiment::new(id, variants), |e, (k, v)| e.set(k, *v))
}

fn experiments(_: &Settings) -> Vec<Experiment> {
    let model = "model-consistent-sea";
    let nn = "nn-consistent-sea";
    let mut out = vec![
        Experiment::new(WALLS, &[model]).sweep("wall_stiffness", SWEEP_WALLS),
        // The paper's own wall: filters slower than the family's 1020 rad/s are allowed.
        Experiment::new(TRADEOFF, &[model])
            .set("controller.expected_wall_stiffness", 500.0)
            .sweep("omega", &[200.0, 300.0, 500.0, 1020.0])
            .sweep("force_tau", &[0.01, 0.05, 0.2]),
        Experiment::new(LIMITED, &[model, nn]).set("controller.output_limit", EFFORT_MODEL_SEA),
        bounded(BOUNDED_WALLS, &[model]).sweep("wall_stiffness", BOUNDED_SWEEP_WALLS),
        bounded(BOUNDED_DOUBLED, &[model])
            .set("controller.command_filter.acceleration_limit", 2.0 * LIMIT)
            .sweep("wall_stiffness", SWEEP_WALLS),
        bounded(BOUNDED_NN, &[nn]).sweep("wall_stiffness", SWEEP_WALLS),
        bounded(BOUNDED_NN_OFF, &[nn]).set("nn.adapt", false),
        bounded(BOUNDED_SLEW, &[model])
            .set("sensors.actuator_slew", SLEW)
            .sweep("wall_stiffness", SWEEP_WALLS),
        bounded(BOUNDED_SLEW_JERK, &[model])
            .set("sensors.actuator_slew", SLEW)
            .set("controller.command_filter.jerk_limit", SLEW)
            .sweep("wall_stiffness", SWEEP_WALLS),
        bounded(BOUNDED_TRADEOFF, &[model])
            .sweep("acc_limit", &[250.0, 320.0, 500.0, 1000.0])
            .sweep("damping", &[4.0, 5.0, 6.0, 7.0, 8.0]),
    ];
    for (id, _, params) in ABLATIONS {
        let e = params
            .iter()
            .fold(bounded(id, &[model]), |e, (k, v)| e.sweep(k, &[*v]));
        out.push(e.sweep("wall_stiffness", SWEEP_WALLS));
    }
    out
}

/// The per-variant effort reports: name, unit, scale and field.
#[allow(clippy::type_complexity)]
const FIGURES: &[(&str, &str, fn(&VariantSummary) -> Option<f64>)] = &[
    ("6 99th percentile |τ|", "N", |s| {
        Some(s.metrics.command_p99)
    }),
    ("6 RMS |τ|", "N", |s| Some(s.metrics.command_rms)),
    ("6 99th percentile |τ| in contact", "N", |s| {
        s.metrics.command_p99_contact
    }),
    ("6 spring-deflection range", "m", |s| {
        s.metrics.spring_deflection_range
    }),
];

fn claims(_: &Settings) -> Vec<ClaimDef> {
    let mut out = Vec::new();
    for &v in SEA_VARIANTS {
        let peak = ClaimDef::new(
            "6 peak |τ|",
            v,
            "N",
            EFFORT_WHY,
            of(PAPER, v, vec![], |s| Some(s.metrics.max_command)),
        );
        out.push(match v {
            "model-consistent-sea" => peak.target(Bound::AtMost(EFFORT_MODEL_SEA)),
            "nn-consistent-sea" => peak.target(Bound::AtMost(EFFORT_NN_SEA)),
            _ => peak,
        });
        for &(name, unit, f) in FIGURES {
            out.push(ClaimDef::new(
                name,
                v,
                unit,
                EFFORT_WHY,
                of(PAPER, v, vec![], f),
            ));
        }
    }
    for v in ["model-consistent-sea", "nn-consistent-sea"] {
        out.push(ClaimDef::new(
            "6 time at a 350 N actuator limit",
            v,
            "share",
            LIMITED_WHY,
            raw(LIMITED, v, vec![], |s| s.metrics.saturation_fraction),
        ));
        out.push(ClaimDef::new(
            "6 stable on a 350 N actuator",
            v,
            "",
            LIMITED_WHY,
            stable(LIMITED, v, vec![]),
        ));
    }
    let model = "model-consistent-sea";
    for &k in SWEEP_WALLS {
        let setting = format!("{model}, k_w = {k} N/m");
        out.push(
            ClaimDef::new(
                "6 wall sweep: impedance residual",
                &setting,
                "%",
                WALL_WHY,
                of(WALLS, model, vec![("wall_stiffness", k)], |s| {
                    s.metrics.impedance_residual_rel.map(|r| r * 1e2)
                }),
            )
            .gate(Bound::AtMost(2.0), &[]),
        );
        out.push(
            ClaimDef::new(
                "6 wall sweep: peak |τ|",
                &setting,
                "N",
                EFFORT_WHY,
                of(WALLS, model, vec![("wall_stiffness", k)], |s| {
                    Some(s.metrics.max_command)
                }),
            )
            .target(Bound::AtMost(EFFORT_MODEL_SEA)),
        );
    }
    for &k in BOUNDED_SWEEP_WALLS {
        let setting = format!("{model}, bounded effort, k_w = {k} N/m");
        let at = vec![("wall_stiffness", k)];
        let paper_wall = k == 500.0;
        out.push(
            ClaimDef::new(
                "6 bounded effort: impedance residual",
                &setting,
                "%",
                BOUNDED_WHY,
                of(BOUNDED_WALLS, model, at.clone(), |s| {
                    s.metrics.impedance_residual_rel.map(|r| r * 1e2)
                }),
            )
            .gate(Bound::AtMost(if paper_wall { 1.5 } else { 2.0 }), &[]),
        );
        let free = ClaimDef::new(
            "6 bounded effort: free-space RMS error",
            &setting,
            "mm",
            BOUNDED_WHY,
            of(BOUNDED_WALLS, model, at.clone(), |s| {
                s.metrics.tracking_rms_free_m.map(|m| m * 1e3)
            }),
        );
        out.push(if paper_wall {
            free.gate(Bound::AtMost(5.0), &[])
        } else {
            free
        });
        out.push(ClaimDef::new(
            "6 bounded effort: peak |τ|",
            &setting,
            "N",
            OWN_LIMIT_WHY,
            of(BOUNDED_WALLS, model, at.clone(), |s| {
                Some(s.metrics.max_command)
            }),
        ));
        out.push(
            ClaimDef::new(
                "6 bounded effort: 99th percentile |τ| in contact",
                &setting,
                "N",
                P99_WHY,
                of(BOUNDED_WALLS, model, at.clone(), |s| {
                    s.metrics.command_p99_contact
                }),
            )
            .gate(Bound::AtMost(75.0), &[]),
        );
    }
    for &k in SWEEP_WALLS {
        let at = vec![("wall_stiffness", k)];
        for (id, label) in [
            (BOUNDED_SLEW, "no jerk limit"),
            (BOUNDED_SLEW_JERK, "jerk limit"),
        ] {
            let stable = ClaimDef::new(
                "6 bounded effort, 50 kN/s slew: stable",
                format!("{model}, {label}, k_w = {k} N/m"),
                "",
                SLEW_WHY,
                stable(id, model, at.clone()),
            );
            out.push(if id == BOUNDED_SLEW_JERK {
                stable.gate(Bound::AtLeast(1.0), &[])
            } else {
                stable
            });
        }
        let setting = format!("{model}, jerk limit, k_w = {k} N/m");
        let paper_wall = k == 500.0;
        let residual = ClaimDef::new(
            "6 bounded effort, 50 kN/s slew: impedance residual",
            &setting,
            "%",
            SLEW_WHY,
            of(BOUNDED_SLEW_JERK, model, at.clone(), |s| {
                s.metrics.impedance_residual_rel.map(|r| r * 1e2)
            }),
        );
        let free = ClaimDef::new(
            "6 bounded effort, 50 kN/s slew: free-space RMS error",
            &setting,
            "mm",
            SLEW_WHY,
            of(BOUNDED_SLEW_JERK, model, at, |s| {
                s.metrics.tracking_rms_free_m.map(|m| m * 1e3)
            }),
        );
        if paper_wall {
            out.push(residual.gate(Bound::AtMost(1.5), &[]));
            out.push(free.gate(Bound::AtMost(5.0), &[]));
        } else {
            out.push(residual);
            out.push(free);
        }
    }
    for &k in SWEEP_WALLS {
        out.push(
            ClaimDef::new(
                "6 bounded effort, limit doubled: peak |τ|",
                format!("{model}, bounded effort, k_w = {k} N/m"),
                "N",
                DOUBLED_WHY,
                of(BOUNDED_DOUBLED, model, vec![("wall_stiffness", k)], |s| {
                    Some(s.metrics.max_command)
                }),
            )
            .target(Bound::AtMost(EFFORT_MODEL_SEA)),
        );
    }
    let nn = "nn-consistent-sea";
    for &k in SWEEP_WALLS {
        let setting = format!("{nn}, bounded effort, k_w = {k} N/m");
        let at = vec![("wall_stiffness", k)];
        out.push(
            ClaimDef::new(
                "6 bounded effort: impedance residual",
                &setting,
                "%",
                BOUNDED_WHY,
                of(BOUNDED_NN, nn, at.clone(), |s| {
                    s.metrics.impedance_residual_rel.map(|r| r * 1e2)
                }),
            )
            .gate(Bound::AtMost(5.0), &[]),
        );
        out.push(
            ClaimDef::new(
                "6 bounded effort: free-space RMS error",
                &setting,
                "mm",
                BOUNDED_WHY,
                of(BOUNDED_NN, nn, at.clone(), |s| {
                    s.metrics.tracking_rms_free_m.map(|m| m * 1e3)
                }),
            )
            .gate(Bound::AtMost(20.0), &[]),
        );
        out.push(ClaimDef::new(
            "6 bounded effort: peak |τ|",
            &setting,
            "N",
            OWN_LIMIT_WHY,
            of(BOUNDED_NN, nn, at.clone(), |s| Some(s.metrics.max_command)),
        ));
    }
    let on = of(BOUNDED_NN, nn, vec![("wall_stiffness", 500.0)], |s| {
        s.metrics.tracking_rms_free_m
    });
    // The adaptation-off baseline as it comes (zero weights: far off the path by design).
    let off = raw(BOUNDED_NN_OFF, nn, vec![], |s| {
        s.metrics.tracking_rms_free_m
    });
    out.push(ClaimDef::new(
        "4 free-space RMS, adaptation off (zero weights) / on",
        format!("{nn}, bounded effort"),
        "ratio",
        "Adaptation off means zero weights: not a fair alternative, so a report.",
        move |r: &Results| super::ratio(off(r), on(r)),
    ));
    out
}

/// A table cell: the value of `f` on a run, or "unstable".
fn cell(run: &Run, f: impl Fn(&VariantSummary) -> Option<f64>) -> String {
    if run.summary.stable {
        f(&run.summary).map_or_else(|| "—".into(), fmt_num)
    } else {
        "unstable".into()
    }
}

/// One row of an effort table: the two swept parameters, then free RMS (mm), residual (%),
/// peak, 99th percentile and 99th percentile in contact of `|τ|` (N).
fn effort_row(o: &Outcome, r: &Run, params: [&str; 2]) -> String {
    let p = |n| o.param(r, n).map_or_else(String::new, fmt_num);
    format!(
        "| {} | {} | {} | {} | {} | {} | {} |\n",
        p(params[0]),
        p(params[1]),
        cell(r, |s| s.metrics.tracking_rms_free_m.map(|m| m * 1e3)),
        cell(r, |s| s.metrics.impedance_residual_rel.map(|x| x * 1e2)),
        cell(r, |s| Some(s.metrics.max_command)),
        cell(r, |s| Some(s.metrics.command_p99)),
        cell(r, |s| s.metrics.command_p99_contact),
    )
}

const HEAD: &str =
    "| free RMS (mm) | residual (%) | peak abs τ (N) | p99 abs τ (N) | p99 in contact (N) |\n";

fn tables(_: &Settings, r: &Results, dir: &Path) -> Result<String, Error> {
    let get = |id| {
        r.outcome(id)
            .ok_or_else(|| format!("experiment `{id}` did not run"))
    };
    let linear = get(TRADEOFF)?;
    let mut md = format!(
        "\n## Effort against accuracy (model law, SEA plant)\n\n\
         Experiment `{TRADEOFF}`: the paper scenario swept over the command filter's ω_n and \
         the force-rate time constant τ_c (soft start 1.5 s):\n\n\
         | ω_n (rad/s) | τ_c (s) {HEAD}|---:|---:|---:|---:|---:|---:|---:|\n"
    );
    for run in &linear.runs {
        md.push_str(&effort_row(linear, run, ["omega", "force_tau"]));
    }
    let bounded = get(BOUNDED_TRADEOFF)?;
    md.push_str(&format!(
        "\n## Effort against accuracy: the bounded-effort design (model law, SEA plant)\n\n\
         Experiment `{BOUNDED_TRADEOFF}`: the bounded-effort design (`docs/math.md` §3.5) \
         swept over its acceleration limit and the target damping D_d:\n\n\
         | limit (m/s²) | D_d (N s/m) {HEAD}|---:|---:|---:|---:|---:|---:|---:|\n"
    ));
    for run in &bounded.runs {
        md.push_str(&effort_row(bounded, run, ["acc_limit", "damping"]));
    }
    md.push_str(
        "\nEach ingredient of the design taken out in turn (residual in %, peak abs τ in N; \
         \"unstable\" when the run is not stable):\n\n\
         | without | 250 N/m | 500 N/m | 1000 N/m |\n|---|---:|---:|---:|\n",
    );
    for (id, what, _) in ABLATIONS {
        let o = get(id)?;
        let cells: Vec<String> = o
            .runs
            .iter()
            .map(|run| match &run.summary {
                s if s.stable => format!(
                    "{} % / {} N",
                    s.metrics
                        .impedance_residual_rel
                        .map_or_else(|| "—".into(), |x| fmt_num(x * 1e2)),
                    fmt_num(s.metrics.max_command)
                ),
                _ => "unstable".to_owned(),
            })
            .collect();
        md.push_str(&format!("| {what} | {} |\n", cells.join(" | ")));
    }
    md.push_str(&figures::effort(
        dir,
        &figures::EffortRuns {
            linear,
            bounded,
            walls: get(WALLS)?,
            bounded_walls: get(BOUNDED_WALLS)?,
        },
    )?);
    Ok(md)
}
