//! `cargo xtask validate`: the paper's claims (`docs/math.md` §5), checked with numbers.
//!
//! Every threshold is at least as strict as the targets of the project's issues; where a
//! target is not met the claim is reported as failing, never loosened. Which claims are gates
//! (a regression fails the command) and which are targets is fixed in [`GATES`]: a claim moves
//! to the gates when it is met, and never back.

use std::collections::BTreeMap;
use std::path::Path;

use crate::Error;
use crate::claims::{Bound, Claim, Kind, fmt_num};
use crate::sim::{self, SeaSim, Summary};
use crate::{figures, report};

/// Claims (by `claim` text and variant) that hold today and so guard CI. Measured values at
/// the time each became a gate are in `docs/validation.md`'s history (git log).
const GATES: &[(&str, &str)] = &[
    ("1 free-space RMS error", "model-consistent-sea"),
    ("1 free-space RMS error", "model-consistent-rigid"),
    ("1 free-space RMS error", "nn-consistent-rigid"),
    ("1 free-space RMS error", "nn-consistent-sea"),
    ("2 impedance residual (RMS, rel.)", "model-consistent-sea"),
    ("2 impedance residual (RMS, rel.)", "model-consistent-rigid"),
    ("2 impedance residual (RMS, rel.)", "nn-consistent-rigid"),
    ("2 impedance residual (RMS, rel.)", "nn-consistent-sea"),
    (
        "2 static contact force vs closed form",
        "model-consistent-sea",
    ),
    (
        "2 static contact force vs closed form",
        "model-consistent-rigid",
    ),
    (
        "3 first-impact force, SEA / rigid",
        "model-consistent, impedance law",
    ),
    (
        "3 first-impact force, SEA / rigid",
        "model-consistent, no force feedback",
    ),
    (
        "3 first-impact force, SEA / rigid",
        "nn-consistent, no force feedback",
    ),
    ("4 final weight norm (bounded)", "nn-consistent-rigid"),
    ("4 final weight norm (bounded)", "nn-consistent-sea"),
    (
        "4 free-space RMS, adaptation off / on",
        "nn-consistent-rigid",
    ),
    ("4 free-space RMS, adaptation off / on", "nn-consistent-sea"),
    (
        "3 first-impact force, SEA / rigid",
        "nn-consistent, impedance law",
    ),
    (
        "4 free-space RMS shrinks as K_1, K_2 grow",
        "nn-consistent-rigid, K = (60, 80) / (30, 40)",
    ),
    (
        "4 free-space RMS shrinks as K_1, K_2 grow",
        "nn-consistent-rigid, K = (120, 160) / (60, 80)",
    ),
    (
        "6 wall sweep: impedance residual",
        "model-consistent-sea, k_w = 250.0 N/m",
    ),
    (
        "6 wall sweep: impedance residual",
        "model-consistent-sea, k_w = 500.0 N/m",
    ),
    (
        "6 wall sweep: impedance residual",
        "model-consistent-sea, k_w = 1000.0 N/m",
    ),
    ("1 free-space RMS error", "model-consistent-joint-sea"),
    ("1 free-space RMS error", "nn-consistent-joint-sea"),
    (
        "2 impedance residual (RMS, rel.)",
        "model-consistent-joint-sea",
    ),
    (
        "2 impedance residual (RMS, rel.)",
        "nn-consistent-joint-sea",
    ),
    (
        "6 bounded effort: peak |τ|",
        "model-consistent-sea, bounded effort, k_w = 250.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "model-consistent-sea, bounded effort, k_w = 250.0 N/m",
    ),
    (
        "6 bounded effort: peak |τ|",
        "model-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "model-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: free-space RMS error",
        "model-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: peak |τ|",
        "model-consistent-sea, bounded effort, k_w = 375.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "model-consistent-sea, bounded effort, k_w = 375.0 N/m",
    ),
    (
        "6 bounded effort: peak |τ|",
        "model-consistent-sea, bounded effort, k_w = 750.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "model-consistent-sea, bounded effort, k_w = 750.0 N/m",
    ),
    (
        "6 bounded effort: peak |τ|",
        "model-consistent-sea, bounded effort, k_w = 1000.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "model-consistent-sea, bounded effort, k_w = 1000.0 N/m",
    ),
    (
        "6 bounded effort: peak |τ|",
        "nn-consistent-sea, bounded effort, k_w = 250.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "nn-consistent-sea, bounded effort, k_w = 250.0 N/m",
    ),
    (
        "6 bounded effort: free-space RMS error",
        "nn-consistent-sea, bounded effort, k_w = 250.0 N/m",
    ),
    (
        "6 bounded effort: peak |τ|",
        "nn-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "nn-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: free-space RMS error",
        "nn-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: peak |τ|",
        "nn-consistent-sea, bounded effort, k_w = 1000.0 N/m",
    ),
    (
        "6 bounded effort: impedance residual",
        "nn-consistent-sea, bounded effort, k_w = 1000.0 N/m",
    ),
    (
        "6 bounded effort: free-space RMS error",
        "nn-consistent-sea, bounded effort, k_w = 1000.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "model-consistent-sea, bounded effort, k_w = 250.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "model-consistent-sea, bounded effort, k_w = 375.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "model-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "model-consistent-sea, bounded effort, k_w = 750.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "model-consistent-sea, bounded effort, k_w = 1000.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "nn-consistent-sea, bounded effort, k_w = 250.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "nn-consistent-sea, bounded effort, k_w = 500.0 N/m",
    ),
    (
        "6 bounded effort: contact onsets",
        "nn-consistent-sea, bounded effort, k_w = 1000.0 N/m",
    ),
    (
        "4 free-space RMS, adaptation off / on",
        "nn-consistent-sea, bounded effort",
    ),
    (
        "1 free-space RMS error",
        "nn-consistent-rigid, σ = 0.001, Γ = 300, b = 4",
    ),
    (
        "2 impedance residual (RMS, rel.)",
        "nn-consistent-rigid, σ = 0.001, Γ = 300, b = 4",
    ),
    (
        "4 final weight norm (bounded)",
        "nn-consistent-rigid, σ = 0.001, Γ = 300, b = 4",
    ),
    (
        "4 free-space RMS, adaptation off / on",
        "nn-consistent-rigid, σ = 0.001, Γ = 300, b = 4",
    ),
    (
        "4 frozen-weight replay: share of the gain kept",
        "nn-consistent-rigid, σ = 0.001, Γ = 300, b = 4",
    ),
    (
        "1 free-space RMS error",
        "nn-consistent-rigid, network on the joints, σ = 0.002, Γ = 100",
    ),
    (
        "2 impedance residual (RMS, rel.)",
        "nn-consistent-rigid, network on the joints, σ = 0.002, Γ = 100",
    ),
    (
        "4 final weight norm (bounded)",
        "nn-consistent-rigid, network on the joints, σ = 0.002, Γ = 100",
    ),
    (
        "4 free-space RMS, adaptation off / on",
        "nn-consistent-rigid, network on the joints, σ = 0.002, Γ = 100",
    ),
    (
        "4 frozen-weight replay: share of the gain kept",
        "nn-consistent-rigid, network on the joints, σ = 0.002, Γ = 100",
    ),
    (
        "1 free-space RMS error",
        "nn-consistent-sea, network on the joints, K_1 = 40, σ = 0.005, Γ = 30",
    ),
    (
        "2 impedance residual (RMS, rel.)",
        "nn-consistent-sea, network on the joints, K_1 = 40, σ = 0.005, Γ = 30",
    ),
    (
        "4 final weight norm (bounded)",
        "nn-consistent-sea, network on the joints, K_1 = 40, σ = 0.005, Γ = 30",
    ),
    (
        "4 free-space RMS, adaptation off / on",
        "nn-consistent-sea, network on the joints, K_1 = 40, σ = 0.005, Γ = 30",
    ),
    (
        "4 frozen-weight replay: share of the gain kept",
        "nn-consistent-sea, network on the joints, K_1 = 40, σ = 0.005, Γ = 30",
    ),
];

/// The thresholds of claims 1 and 2 for the consistent variants: (variant, free-space RMS
/// in mm, impedance residual in %), from the impedance-ctrl targets; for the joint-SEA plant
/// (not in the paper) what the 40 s run reaches with a margin (2.97 mm, 0.94 %; 11.7 mm,
/// 3.7 % when they became gates).
const ACCURACY: &[(&str, f64, f64)] = &[
    ("model-consistent-sea", 10.0, 2.0),
    ("model-consistent-rigid", 5.0, 1.0),
    ("nn-consistent-rigid", 10.0, 2.0),
    ("nn-consistent-sea", 20.0, 5.0),
    ("model-consistent-joint-sea", 5.0, 2.0),
    ("nn-consistent-joint-sea", 20.0, 5.0),
];

/// The free-space RMS (mm) and residual (%) thresholds of `variant`, if [`ACCURACY`] lists it.
fn accuracy_limits(variant: &str) -> Option<(f64, f64)> {
    ACCURACY.iter().find(|a| a.0 == variant).map(|a| (a.1, a.2))
}

/// [`accuracy_limits`] of a variant that [`ACCURACY`] lists.
fn accuracy_of(variant: &str) -> (f64, f64) {
    accuracy_limits(variant).expect("a variant listed in ACCURACY")
}

/// The physically plausible effort target on the SEA plant (N), and the open goal for the NN
/// law on the SEA plant.
const EFFORT_MODEL_SEA: f64 = 350.0;
const EFFORT_NN_SEA: f64 = 500.0;

/// The bounded-effort design of the consistent model law on the SEA plant (docs/math.md §3.5):
/// a time-optimal command filter with `|ϑ̈_d| ≤ 320 m/s²`, critically damped at 40 rad/s near
/// its target and feeding forward 0.6 of its input's acceleration; `K_1` scheduled from 10 at
/// contact onset back to 60 over 30 ms; `K_2 = 240`, `P = 40`, `D_d = 6` N s/m and a slow
/// force-rate estimate (`τ_c = 1` s); the rest as in the paper scenario. The NN law runs the
/// same design with `K_1 = 180` (its own override; the paper's `Γ = 100` and the scenario's
/// width 2.4). The joint-SEA variants, not run with it, need `P = 100` for their coupling
/// condition at `K_1 = 10`.
const BOUNDED_EFFORT: &[(&str, f64)] = &[
    ("controller.impedance.damping", 6.0),
    ("controller.gains.k1", 60.0),
    ("controller.gains.k2", 240.0),
    ("controller.gains.p", 40.0),
    ("controller.command_filter.omega", 40.0),
    ("controller.command_filter.acceleration_limit", 320.0),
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
];
/// One ingredient of [`BOUNDED_EFFORT`] taken out at a time (a `sea-sim sweep` parameter
/// each), for the ablation table.
const BOUNDED_ABLATIONS: &[(&str, &str)] = &[
    ("no input-acceleration feedforward", "acc_ff=0"),
    ("no contact-onset schedule", "k1_onset=60"),
    ("fast force-rate estimate (τ_c = 0.2 s)", "force_tau=0.2"),
    ("the paper's K_1 = 30, K_2 = 40", "k1=30 k2=40"),
];
/// Its accuracy targets at the paper's wall: free-space RMS (mm) and residual (%).
const BOUNDED_FREE_MM: f64 = 5.0;
const BOUNDED_RESIDUAL_PCT: f64 = 1.5;

/// Runs every experiment, prints and writes the report; `Ok(false)` when a gate (or, with
/// `strict`, any claim) fails.
pub fn run(root: &Path, quick: bool, strict: bool) -> Result<bool, Error> {
    let sim = SeaSim::build(root, "validate")?;
    // `--quick` shortens only the Monte Carlo: every gate is measured on the full 40 s run.
    let paper = sim::paper_scenario(root)?;
    let mut claims = Vec::new();
    let path = sim.write_scenario("paper", &paper)?;
    let main = sim.run("paper", &path, &[])?;
    accuracy_claims(&main, &mut claims);
    effort_claims(&main, &mut claims);
    first_impact_claims(&sim, &paper, &main, &mut claims)?;
    static_contact_claims(&sim, &paper, &mut claims)?;
    adaptation_claims(&sim, &paper, &path, &main, &mut claims)?;
    gain_sweep_claims(&sim, &path, &mut claims)?;
    robustness_claims(&sim, &path, quick, &mut claims)?;
    let walls = wall_sweep_claims(&sim, &path, &mut claims)?;
    let (mut tradeoff, linear) = tradeoff_table(&sim, &path)?;
    let bounded = bounded_effort_claims(&sim, &paper, &mut claims)?;
    tradeoff.push_str(&bounded.table);
    tradeoff.push_str(&figures::effort(
        &root.join("docs/figures"),
        &figures::EffortRuns {
            linear: &linear,
            bounded: &bounded.tradeoff,
            walls: &walls,
            bounded_walls: &bounded.walls,
        },
    )?);
    classify(&mut claims);
    let ok = claims.iter().all(|c| match c.kind {
        Kind::Gate => c.passed() != Some(false),
        Kind::Target => !strict || c.passed() != Some(false),
        Kind::Report => true,
    });
    report::print(&claims);
    report::write(root, &claims, &main, quick, &tradeoff)?;
    Ok(ok)
}

fn claim(
    name: &str,
    variant: &str,
    measured: Option<f64>,
    unit: &'static str,
    bound: Option<Bound>,
) -> Claim {
    Claim {
        claim: name.into(),
        variant: variant.into(),
        measured,
        unit,
        bound,
        kind: if bound.is_some() {
            Kind::Target
        } else {
            Kind::Report
        },
    }
}

/// Claims 1 and 2: free-space tracking after the transient and the impedance residual in
/// contact, for every variant (thresholds for the consistent ones).
fn accuracy_claims(s: &Summary, claims: &mut Vec<Claim>) {
    for name in s.names() {
        let limits = accuracy_limits(&name);
        claims.push(claim(
            "1 free-space RMS error",
            &name,
            s.num(&name, "tracking_rms_free_m").map(|m| m * 1e3),
            "mm",
            limits.map(|(free_mm, _)| Bound::AtMost(free_mm)),
        ));
        claims.push(claim(
            "1 free-space max error",
            &name,
            s.num(&name, "tracking_max_free_m").map(|m| m * 1e3),
            "mm",
            None,
        ));
        claims.push(claim(
            "2 impedance residual (RMS, rel.)",
            &name,
            s.num(&name, "impedance_residual_rel").map(|r| r * 1e2),
            "%",
            limits.map(|(_, residual_pct)| Bound::AtMost(residual_pct)),
        ));
    }
}

/// The plausibility target of a variant's peak `|τ|`: on the SEA plant only.
fn effort_bound(variant: &str) -> Option<Bound> {
    match variant {
        "model-consistent-sea" => Some(Bound::AtMost(EFFORT_MODEL_SEA)),
        "nn-consistent-sea" => Some(Bound::AtMost(EFFORT_NN_SEA)),
        _ => None,
    }
}

/// Claim 6: actuator effort, peak and 99th percentile per variant; the plausibility targets
/// on the SEA plant.
fn effort_claims(s: &Summary, claims: &mut Vec<Claim>) {
    for name in s.names() {
        claims.push(claim(
            "6 peak |τ|",
            &name,
            s.num(&name, "max_command"),
            "N",
            effort_bound(&name),
        ));
        claims.push(claim(
            "6 99th percentile |τ|",
            &name,
            s.num(&name, "command_p99"),
            "N",
            None,
        ));
    }
}

/// Claim 3: the first-impact force with SEA over the force without, per law, with the
/// impedance law as designed and with a controller that does not expect contact.
fn first_impact_claims(
    sim: &SeaSim,
    paper: &toml::Table,
    main: &Summary,
    claims: &mut Vec<Claim>,
) -> Result<(), Error> {
    let mut blind = paper.clone();
    sim::set(&mut blind, "controller.force_feedback", false);
    let path = sim.write_scenario("no-force-feedback", &blind)?;
    let variants = [
        "model-consistent-sea",
        "model-consistent-rigid",
        "nn-consistent-sea",
        "nn-consistent-rigid",
    ];
    let blind_run = sim.run("no-force-feedback", &path, &variants)?;
    for (setting, s) in [("impedance law", main), ("no force feedback", &blind_run)] {
        for law in ["model", "nn"] {
            let peak = |plant: &str| {
                s.num(
                    &format!("{law}-consistent-{plant}"),
                    "peak_force_first_contact_n",
                )
            };
            let ratio = peak("sea").zip(peak("rigid")).map(|(a, b)| a / b);
            claims.push(claim(
                "3 first-impact force, SEA / rigid",
                &format!("{law}-consistent, {setting}"),
                ratio,
                "ratio",
                Some(Bound::AtMost(1.0)),
            ));
        }
    }
    Ok(())
}

/// Claim 2 (closed form): a static desired point inside the wall; the end effector must settle
/// at `y* = (K_d y_d + k_w d)/(K_d + k_w)`, pressing with `k_w (y* − d)`.
fn static_contact_claims(
    sim: &SeaSim,
    paper: &toml::Table,
    claims: &mut Vec<Claim>,
) -> Result<(), Error> {
    let (kd, kw, d, y_d) = (20.0, 500.0, 0.4, 0.5);
    let mut s = paper.clone();
    sim::set(
        &mut s,
        "start",
        toml::Value::Array(vec![0.8.into(), 0.3.into()]),
    );
    let fixed = |offset: f64| {
        let mut t = toml::Table::new();
        t.insert("offset".into(), offset.into());
        toml::Value::Table(t)
    };
    s.insert(
        "trajectory".into(),
        toml::Value::Array(vec![fixed(0.8), fixed(y_d)]),
    );
    sim::set(&mut s, "simulation.duration", 8.0);
    let path = sim.write_scenario("static-contact", &s)?;
    let variants = ["model-consistent-sea", "model-consistent-rigid"];
    let run = sim.run("static-contact", &path, &variants)?;
    let force = kw * ((kd * y_d + kw * d) / (kd + kw) - d);
    for v in variants {
        let last = report::last_trace_value(&run.dir, v, "f_y")?;
        claims.push(claim(
            "2 static contact force vs closed form",
            v,
            last.map(|f| (f - force).abs() / force * 1e2),
            "% error",
            Some(Bound::AtMost(1.0)),
        ));
    }
    Ok(())
}

/// The slow-forgetting setting of the rigid robot's NN law ([`adaptation_claims`]): sweep
/// parameters `σ`, `Γ`, width `b`.
const LEARNING_RIGID: &[(&str, f64)] = &[("sigma", 0.001), ("gamma", 300.0), ("width", 4.0)];
/// The input scaling of the network on the arm's joints (`nn.coordinates = "joint"`,
/// `docs/math.md` §4): offsets `q₀` (rad) and scale `s_q`. On the inverse-kinematics branch the
/// paper's trajectory spans `q1 ∈ [−4.18, 2.10]` (a full turn: `s_q = π`),
/// `q2 ∈ [2.04, 2.96]` rad.
const JOINT_NETWORK_SCALE: (f64, f64, f64) = (-1.04, 2.5, std::f64::consts::PI);
/// Its learning settings: variant and sweep parameters (widths as in the paper scenario). On the
/// SEA plant `K_1 = 40`: at the paper's 30 the run stays over 20 mm (23.7 mm at `Γ = 30`,
/// `σ = 0.002`); `K_1` = 40, `Γ` = 25–35, `σ` = 0.003–0.01 all give 14–20.5 mm and keep
/// 0.58–0.68 of the gain (`sea-sim sweep`, docs/math.md §4).
const JOINT_LEARNING: &[(&str, &[(&str, f64)])] = &[
    ("nn-consistent-rigid", &[("sigma", 0.002), ("gamma", 100.0)]),
    (
        "nn-consistent-sea",
        &[("k1", 40.0), ("sigma", 0.005), ("gamma", 30.0)],
    ),
];

/// Claim 4: the NN law from zero weights keeps its weights bounded, and learning is what
/// does the work (adaptation off is clearly worse); whether a frozen-weight replay keeps the
/// gain, at the paper's `σ = 0.02` and, on the rigid robot, with the slow forgetting of
/// [`LEARNING_RIGID`] (weights from zero, adaptation off does not depend on `σ`, `Γ`, `b`).
fn adaptation_claims(
    sim: &SeaSim,
    paper: &toml::Table,
    paper_path: &Path,
    main: &Summary,
    claims: &mut Vec<Claim>,
) -> Result<(), Error> {
    let variants = ["nn-consistent-rigid", "nn-consistent-sea"];
    for v in variants {
        claims.push(claim(
            "4 final weight norm (bounded)",
            v,
            main.num(v, "final_weight_norm"),
            "",
            Some(Bound::AtMost(1e3)),
        ));
    }
    let mut frozen = paper.clone();
    sim::set(&mut frozen, "nn.adapt", false);
    let path = sim.write_scenario("no-adaptation", &frozen)?;
    let off = sim.run("no-adaptation", &path, &variants)?;
    for v in variants {
        learning_claims(
            v,
            main.num(v, "tracking_rms_free_m"),
            off.num(v, "tracking_rms_free_m"),
            main.num(v, "frozen_replay_tracking_rms_free_m"),
            claims,
        );
    }
    learning_setting_claims(
        sim,
        &LearningSetting {
            name: "learning-rigid",
            scenario: paper_path,
            off_scenario: &path,
            variant: "nn-consistent-rigid",
            params: LEARNING_RIGID,
            on_joints: false,
        },
        claims,
    )?;
    // The same network on the arm's joints, against the same baseline: adaptation off means
    // zero weights, `h = 0` in either coordinates (the joint view's own run with adaptation
    // off ends where the sagging arm nears a singularity, which the view refuses).
    let mut joint = paper.clone();
    let (q1, q2, scale) = JOINT_NETWORK_SCALE;
    sim::set(&mut joint, "nn.coordinates", "joint");
    sim::set(&mut joint, "nn.scale.position_offset", vec![q1, q2]);
    sim::set(&mut joint, "nn.scale.position", scale);
    let joint_path = sim.write_scenario("joint-network", &joint)?;
    for &(v, params) in JOINT_LEARNING {
        learning_setting_claims(
            sim,
            &LearningSetting {
                name: &format!("learning-joint-{v}"),
                scenario: &joint_path,
                off_scenario: &path,
                variant: v,
                params,
                on_joints: true,
            },
            claims,
        )?;
    }
    Ok(())
}

/// One learning setting of claim 4: a variant of a scenario under sweep parameters.
struct LearningSetting<'a> {
    /// Work folder of the sweep.
    name: &'a str,
    scenario: &'a Path,
    /// The scenario with adaptation off (zero weights, `h = 0`), run with the same parameters.
    off_scenario: &'a Path,
    variant: &'a str,
    params: &'a [(&'a str, f64)],
    /// Whether the scenario's network learns on the arm's joints.
    on_joints: bool,
}

impl LearningSetting<'_> {
    /// How the report names it: the variant, where the network learns, and the parameters,
    /// e.g. `nn-consistent-rigid, σ = 0.001, Γ = 300, b = 4`.
    fn label(&self) -> String {
        let symbol = |param: &str| match param {
            "k1" => "K_1",
            "sigma" => "σ",
            "gamma" => "Γ",
            "width" => "b",
            _ => unreachable!("a sweep parameter of a learning setting: {param}"),
        };
        let mut parts = vec![self.variant.to_owned()];
        if self.on_joints {
            parts.push("network on the joints".to_owned());
        }
        parts.extend(
            self.params
                .iter()
                .map(|(k, x)| format!("{} = {x}", symbol(k))),
        );
        parts.join(", ")
    }
}

/// Claims 1, 2, 4 and 6 of one learning setting: its accuracy, its weight norm, its peak
/// effort, and what adaptation and a frozen-weight replay do against the same law with
/// adaptation off.
fn learning_setting_claims(
    sim: &SeaSim,
    s: &LearningSetting,
    claims: &mut Vec<Claim>,
) -> Result<(), Error> {
    let label = s.label();
    let params: Vec<String> = s.params.iter().map(|(k, v)| format!("{k}={v}")).collect();
    let params: Vec<&str> = params.iter().map(String::as_str).collect();
    let rows = sim.sweep_variant(s.name, s.scenario, s.variant, &params)?;
    let row = rows.first();
    let off_rows = sim.sweep_variant(
        &format!("{}-off", s.name),
        s.off_scenario,
        s.variant,
        &params,
    )?;
    let off = off_rows
        .first()
        .and_then(|r| row_num(r, "tracking_rms_free_m"));
    let (free_mm, residual_pct) = accuracy_of(s.variant);
    for (name, key, scale, unit, bound) in [
        (
            "1 free-space RMS error",
            "tracking_rms_free_m",
            1e3,
            "mm",
            free_mm,
        ),
        (
            "2 impedance residual (RMS, rel.)",
            "impedance_residual_rel",
            1e2,
            "%",
            residual_pct,
        ),
        (
            "4 final weight norm (bounded)",
            "final_weight_norm",
            1.0,
            "",
            1e3,
        ),
    ] {
        claims.push(claim(
            name,
            &label,
            row.and_then(|r| row_num(r, key)).map(|x| x * scale),
            unit,
            Some(Bound::AtMost(bound)),
        ));
    }
    claims.push(claim(
        "6 peak |τ|",
        &label,
        row.and_then(|r| row_num(r, "max_command")),
        "N",
        effort_bound(s.variant),
    ));
    learning_claims(
        &label,
        row.and_then(|r| row_num(r, "tracking_rms_free_m")),
        off,
        row.and_then(|r| row_num(r, "frozen_replay_tracking_rms_free_m")),
        claims,
    );
    Ok(())
}

/// Claim 4 for one NN run: free-space RMS error with adaptation off over on, and the share
/// of the learning's gain that a replay with the final weights frozen keeps,
/// `(off − frozen)/(off − on)` (a network that only tracked keeps about none of it).
fn learning_claims(
    variant: &str,
    on: Option<f64>,
    off: Option<f64>,
    frozen: Option<f64>,
    claims: &mut Vec<Claim>,
) {
    claims.push(claim(
        "4 free-space RMS, adaptation off / on",
        variant,
        off.zip(on).map(|(a, b)| a / b),
        "ratio",
        Some(Bound::AtLeast(2.0)),
    ));
    let kept = match (off, on, frozen) {
        (Some(off), Some(on), Some(frozen)) => Some((off - frozen) / (off - on)),
        _ => None,
    };
    claims.push(claim(
        "4 frozen-weight replay: share of the gain kept",
        variant,
        kept,
        "",
        Some(Bound::AtLeast(0.5)),
    ));
}

/// One row of a `sea-sim sweep` CSV, by column.
pub type Row = BTreeMap<String, String>;

/// A table cell: the value of `key` times `scale`, or "diverges" for an unbounded run.
fn cell(r: &Row, key: &str, scale: f64) -> String {
    row_num(r, key).map_or_else(|| "diverges".into(), |v| fmt_num(v * scale))
}

/// A sweep row's number (`None` if empty, unparsable or the run was unbounded).
pub fn row_num(row: &Row, key: &str) -> Option<f64> {
    if row.get("bounded").map(String::as_str) != Some("true") {
        return None;
    }
    row.get(key)?.parse().ok()
}

/// Claim 4: the NN law's free-space error shrinks as `K_1`, `K_2` grow together.
fn gain_sweep_claims(sim: &SeaSim, paper: &Path, claims: &mut Vec<Claim>) -> Result<(), Error> {
    let pairs = [(30.0, 40.0), (60.0, 80.0), (120.0, 160.0)];
    let rows = sim.sweep_variant(
        "gain-sweep",
        paper,
        "nn-consistent-rigid",
        &["k1=30,60,120", "k2=40,80,160"],
    )?;
    let rms = |k1: f64, k2: f64| {
        rows.iter()
            .find(|r| row_num(r, "k1") == Some(k1) && row_num(r, "k2") == Some(k2))
            .and_then(|r| row_num(r, "tracking_rms_free_m"))
    };
    for w in pairs.windows(2) {
        let ratio = rms(w[1].0, w[1].1)
            .zip(rms(w[0].0, w[0].1))
            .map(|(a, b)| a / b);
        claims.push(claim(
            "4 free-space RMS shrinks as K_1, K_2 grow",
            &format!(
                "nn-consistent-rigid, K = ({}, {}) / ({}, {})",
                w[1].0, w[1].1, w[0].0, w[0].1
            ),
            ratio,
            "ratio",
            Some(Bound::AtMost(1.0)),
        ));
    }
    Ok(())
}

/// Claim 5: a seeded Monte Carlo of ±20 % mass and length mismatch and ±50 % wall stiffness;
/// the fraction of runs that meet claims 1 and 2 (per variant) and claim 3 (per draw, SEA
/// against rigid).
fn robustness_claims(
    sim: &SeaSim,
    paper: &Path,
    quick: bool,
    claims: &mut Vec<Claim>,
) -> Result<(), Error> {
    let draws = if quick { 4 } else { 24 };
    let mut args = vec![
        "--monte-carlo".to_string(),
        draws.to_string(),
        "--seed".into(),
        "7".into(),
    ];
    for (v, ..) in ACCURACY {
        args.extend(["--variant".into(), (*v).into()]);
    }
    let rows = sim.sweep("monte-carlo", paper, &args)?;
    for (variant, rms_max, residual_max) in ACCURACY {
        let runs: Vec<_> = rows.iter().filter(|r| r["name"] == *variant).collect();
        let meeting = runs
            .iter()
            .filter(|r| {
                row_num(r, "tracking_rms_free_m").is_some_and(|m| m * 1e3 <= *rms_max)
                    && row_num(r, "impedance_residual_rel")
                        .is_some_and(|m| m * 1e2 <= *residual_max)
            })
            .count();
        claims.push(claim(
            "5 Monte Carlo: fraction meeting 1 and 2",
            &format!("{variant} ({} draws)", runs.len()),
            (!runs.is_empty()).then(|| meeting as f64 / runs.len() as f64),
            "",
            None,
        ));
    }
    for law in ["model", "nn"] {
        let peak = |draw: &str, plant: &str| {
            rows.iter()
                .find(|r| r["draw"] == draw && r["name"] == format!("{law}-consistent-{plant}"))
                .and_then(|r| row_num(r, "peak_force_first_contact_n"))
        };
        let draws_seen: Vec<&String> = rows
            .iter()
            .filter(|r| r["name"] == format!("{law}-consistent-sea"))
            .map(|r| &r["draw"])
            .collect();
        let smaller = draws_seen
            .iter()
            .filter(|d| {
                peak(d, "sea")
                    .zip(peak(d, "rigid"))
                    .is_some_and(|(a, b)| a < b)
            })
            .count();
        claims.push(claim(
            "5 Monte Carlo: fraction with SEA peak < rigid",
            &format!("{law}-consistent ({} draws)", draws_seen.len()),
            (!draws_seen.is_empty()).then(|| smaller as f64 / draws_seen.len() as f64),
            "",
            None,
        ));
    }
    Ok(())
}

/// Claim 6: the same gains on walls from 250 to 1000 N/m (model law, SEA plant): bounded,
/// residual within 2 %, and the effort each needs.
fn wall_sweep_claims(
    sim: &SeaSim,
    paper: &Path,
    claims: &mut Vec<Claim>,
) -> Result<Vec<Row>, Error> {
    let rows = sim.sweep_variant(
        "wall-sweep",
        paper,
        "model-consistent-sea",
        &["wall_stiffness=250,500,1000"],
    )?;
    for r in &rows {
        let k = r.get("wall_stiffness").cloned().unwrap_or_default();
        let v = format!("model-consistent-sea, k_w = {k} N/m");
        claims.push(claim(
            "6 wall sweep: impedance residual",
            &v,
            row_num(r, "impedance_residual_rel").map(|x| x * 1e2),
            "%",
            Some(Bound::AtMost(2.0)),
        ));
        claims.push(claim(
            "6 wall sweep: peak |τ|",
            &v,
            row_num(r, "max_command"),
            "N",
            Some(Bound::AtMost(EFFORT_MODEL_SEA)),
        ));
    }
    Ok(rows)
}

/// Claim 6, the trade-off: free-space error, residual and effort of the model law on the SEA
/// plant over command-filter bandwidths and force-rate time constants, as a markdown table.
fn tradeoff_table(sim: &SeaSim, paper: &Path) -> Result<(String, Vec<Row>), Error> {
    let rows = sim.sweep_variant(
        "tradeoff",
        paper,
        "model-consistent-sea",
        &["omega=200,300,500,1000", "force_tau=0.01,0.05,0.2"],
    )?;
    let mut md = String::from(
        "\n## Effort against accuracy (model law, SEA plant)\n\n\
         `sea-sim sweep --param omega=200,300,500,1000 --param force_tau=0.01,0.05,0.2 \
         --variant model-consistent-sea` on the paper scenario (soft start 1.5 s):\n\n\
         | ω_n (rad/s) | τ_c (s) | free RMS (mm) | residual (%) | peak abs τ (N) | p99 abs τ (N) |\n\
         |---:|---:|---:|---:|---:|---:|\n",
    );
    for r in &rows {
        md.push_str(&effort_row(r, ["omega", "force_tau"]));
    }
    Ok((md, rows))
}

/// One row of an effort table: the two swept parameters, then free RMS (mm), residual (%),
/// peak and 99th percentile of `|τ|` (N).
fn effort_row(r: &Row, params: [&str; 2]) -> String {
    format!(
        "| {} | {} | {} | {} | {} | {} |\n",
        r[params[0]],
        r[params[1]],
        cell(r, "tracking_rms_free_m", 1e3),
        cell(r, "impedance_residual_rel", 1e2),
        cell(r, "max_command", 1.0),
        cell(r, "command_p99", 1.0),
    )
}

/// The bounded-effort runs: the wall sweep, the trade-off sweep and its markdown table.
struct BoundedRuns {
    walls: Vec<Row>,
    tradeoff: Vec<Row>,
    table: String,
}

/// Claim 6 met by the bounded-effort design ([`BOUNDED_EFFORT`]) of the model law on the SEA
/// plant: peak `|τ|`, residual and free-space error on walls from 250 to 1000 N/m, and its
/// trade-off (acceleration limit × target damping) at the paper's wall, as a markdown table.
fn bounded_effort_claims(
    sim: &SeaSim,
    paper: &toml::Table,
    claims: &mut Vec<Claim>,
) -> Result<BoundedRuns, Error> {
    let mut bounded = paper.clone();
    for (key, value) in BOUNDED_EFFORT {
        sim::set(&mut bounded, key, *value);
    }
    let path = sim.write_scenario("bounded-effort", &bounded)?;
    let sweep = |name: &str, params: &[&str]| {
        sim.sweep_variant(name, &path, "model-consistent-sea", params)
    };
    let walls = sweep(
        "bounded-effort-walls",
        &["wall_stiffness=250,375,500,750,1000"],
    )?;
    for r in &walls {
        let k = r.get("wall_stiffness").cloned().unwrap_or_default();
        let paper_wall = k.parse::<f64>().ok() == Some(500.0);
        let v = format!("model-consistent-sea, bounded effort, k_w = {k} N/m");
        claims.push(claim(
            "6 bounded effort: peak |τ|",
            &v,
            row_num(r, "max_command"),
            "N",
            Some(Bound::AtMost(EFFORT_MODEL_SEA)),
        ));
        claims.push(claim(
            "6 bounded effort: impedance residual",
            &v,
            row_num(r, "impedance_residual_rel").map(|x| x * 1e2),
            "%",
            Some(Bound::AtMost(if paper_wall {
                BOUNDED_RESIDUAL_PCT
            } else {
                2.0
            })),
        ));
        claims.push(claim(
            "6 bounded effort: free-space RMS error",
            &v,
            row_num(r, "tracking_rms_free_m").map(|x| x * 1e3),
            "mm",
            paper_wall.then_some(Bound::AtMost(BOUNDED_FREE_MM)),
        ));
        claims.push(onset_claim(r, &v));
    }
    bounded_nn_claims(&bounded, &path, sim, claims)?;
    let rows = sweep(
        "bounded-effort-tradeoff",
        &["acc_limit=250,320,500,1000", "damping=4,5,6,7,8"],
    )?;
    let mut md = String::from(
        "\n## Effort against accuracy: the bounded-effort design (model law, SEA plant)\n\n\
         The bounded-effort design (`docs/math.md` §3.5; a run leaves its scenario in \
         `target/xtask/validate/bounded-effort.toml`) swept over its \
         acceleration limit and the target damping D_d (`sea-sim sweep --param \
         acc_limit=250,320,500,1000 --param damping=4,5,6,7,8 --variant \
         model-consistent-sea`):\n\n\
         | limit (m/s²) | D_d (N s/m) | free RMS (mm) | residual (%) | peak abs τ (N) | p99 abs τ (N) |\n\
         |---:|---:|---:|---:|---:|---:|\n",
    );
    for r in &rows {
        md.push_str(&effort_row(r, ["acc_limit", "damping"]));
    }
    md.push_str(
        "\nEach ingredient of the design taken out in turn (the same sweep over the wall \
         stiffness; residual in %, peak abs τ in N; \"diverges\" when the run leaves the \
         1 m error bound):\n\n\
         | without | 250 N/m | 500 N/m | 1000 N/m |\n|---|---:|---:|---:|\n",
    );
    for (i, (what, params)) in BOUNDED_ABLATIONS.iter().enumerate() {
        let mut params: Vec<&str> = params.split(' ').collect();
        params.push("wall_stiffness=250,500,1000");
        let rows = sweep(&format!("bounded-effort-ablation-{i}"), &params)?;
        let cells: Vec<String> = rows
            .iter()
            .map(|r| {
                match (
                    row_num(r, "impedance_residual_rel"),
                    row_num(r, "max_command"),
                ) {
                    (Some(res), Some(peak)) => {
                        format!("{} % / {} N", fmt_num(res * 1e2), fmt_num(peak))
                    }
                    _ => "diverges".to_owned(),
                }
            })
            .collect();
        md.push_str(&format!("| {what} | {} |\n", cells.join(" | ")));
    }
    Ok(BoundedRuns {
        walls,
        tradeoff: rows,
        table: md,
    })
}

/// "No repeated loss of contact": the desired path enters the wall twice in the 40 s run, so a
/// robot that stays on the wall makes two contact onsets, one that bounces off it more.
fn onset_claim(row: &Row, variant: &str) -> Claim {
    claim(
        "6 bounded effort: contact onsets",
        variant,
        row_num(row, "contact_onsets"),
        "",
        Some(Bound::AtMost(2.0)),
    )
}

/// The open goal of claim 6: the NN law from zero weights on the SEA plant within 500 N, run
/// with the bounded-effort design ([`BOUNDED_EFFORT`], its `K_1 = 180` override) on walls
/// from 250 to 1000 N/m against its accuracy targets (20 mm, 5 %), and whether the network
/// learns (claim 4 on the same design).
fn bounded_nn_claims(
    bounded: &toml::Table,
    path: &Path,
    sim: &SeaSim,
    claims: &mut Vec<Claim>,
) -> Result<(), Error> {
    let v = "nn-consistent-sea";
    let (free_mm, residual_pct) = accuracy_of(v);
    let walls = sim.sweep_variant(
        "bounded-effort-nn-walls",
        path,
        v,
        &["wall_stiffness=250,500,1000"],
    )?;
    for r in &walls {
        let k = r.get("wall_stiffness").cloned().unwrap_or_default();
        let label = format!("{v}, bounded effort, k_w = {k} N/m");
        for (name, key, scale, unit, bound) in [
            (
                "6 bounded effort: peak |τ|",
                "max_command",
                1.0,
                "N",
                EFFORT_NN_SEA,
            ),
            (
                "6 bounded effort: impedance residual",
                "impedance_residual_rel",
                1e2,
                "%",
                residual_pct,
            ),
            (
                "6 bounded effort: free-space RMS error",
                "tracking_rms_free_m",
                1e3,
                "mm",
                free_mm,
            ),
        ] {
            claims.push(claim(
                name,
                &label,
                row_num(r, key).map(|x| x * scale),
                unit,
                Some(Bound::AtMost(bound)),
            ));
        }
        claims.push(onset_claim(r, &label));
    }
    let paper_wall = walls
        .iter()
        .find(|r| r.get("wall_stiffness").and_then(|k| k.parse::<f64>().ok()) == Some(500.0));
    let mut off = bounded.clone();
    sim::set(&mut off, "nn.adapt", false);
    let off_path = sim.write_scenario("bounded-effort-no-adaptation", &off)?;
    let off = sim.sweep_variant("bounded-effort-nn-no-adaptation", &off_path, v, &[])?;
    learning_claims(
        &format!("{v}, bounded effort"),
        paper_wall.and_then(|r| row_num(r, "tracking_rms_free_m")),
        off.first().and_then(|r| row_num(r, "tracking_rms_free_m")),
        paper_wall.and_then(|r| row_num(r, "frozen_replay_tracking_rms_free_m")),
        claims,
    );
    Ok(())
}

/// Marks the claims listed in [`GATES`] as gates.
fn classify(claims: &mut [Claim]) {
    for c in claims.iter_mut() {
        if GATES.contains(&(c.claim.as_str(), c.variant.as_str())) {
            c.kind = Kind::Gate;
        }
    }
}
