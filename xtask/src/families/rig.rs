//! The lab rig (`[sensors]` presets of the scenario, `crate::rig` in sea-sim): every consistent
//! variant on the paper run under `lab` and `harsh`, its controller's estimation stage matched
//! to the sensors (`sea_sim::scenario::estimation`), every metric on the plant's true signals.
//!
//! The accuracy thresholds on `lab` are those the laws must meet there; on the paper run they
//! are targets, not gates: none of today's SEA laws meets them, and the estimation settings
//! that let the rigid laws meet their own were chosen on this very run (and on the tuning
//! family). Without `--quick`, every variant also runs on `lab` across the gated scenario
//! family, on which nothing was chosen: the share of its draws meeting the thresholds is a
//! gate (≥ 90 %) for the laws on the rigid robot, a target for the SEA laws; and the report
//! tabulates the baseline across that family on every rig.

use std::fmt::Write as _;
use std::path::Path;

use sea_sim::rig::{Preset, rig_rows, rig_table};
use sea_sim::scenario::{FamilyKind, Scenario};

use super::{Family, Settings, raw, stable};
use crate::Error;
use crate::claims::{Bound, ClaimDef};
use crate::experiment::{Draws, Experiment, Results};

pub const FAMILY: Family = Family {
    name: "rig",
    experiments,
    claims,
    tables,
};

const LAB: &str = "paper-lab";
const HARSH: &str = "paper-harsh";
/// Every variant on `lab` across the gated family (without `--quick`).
const LAB_FAMILY: &str = "family-lab";

/// The consistent variants and their `lab` thresholds: free-space RMS (mm), impedance
/// residual (%).
const LAB_LIMITS: &[(&str, f64, f64)] = &[
    ("model-consistent-sea", 10.0, 2.0),
    ("model-consistent-rigid", 5.0, 1.0),
    ("nn-consistent-rigid", 10.0, 2.0),
    ("nn-consistent-sea", 20.0, 5.0),
    ("model-consistent-joint-sea", 10.0, 2.0),
    ("nn-consistent-joint-sea", 20.0, 5.0),
];

const LAB_WHY: &str = "Target: on a well-built lab rig (17-bit encoders, rates estimated, 0.1 N of \
force noise with a 0.05 N bias, one period of delay, a 350 N actuator slewing at 50 kN/s) each law \
should keep the accuracy it has with exact sensing, within 2-3x (the SEA laws a looser bound than \
the rigid ones); a target, not a gate, since today's SEA laws do not meet it and the estimation \
settings were chosen on this run.";

const HARSH_WHY: &str = "Target: on a worn rig (14-bit encoders, 0.3 N of noise, 0.2 N of bias, \
two periods of delay, 250 N) every law should at least stay stable; its accuracy is reported.";

const FAMILY_WHY: &str = "On robots, paths and walls it was never tuned on (the 24 members of the \
gated family: masses x[0.8, 1.2], path amplitude and frequencies, wall offset 0.35-0.45 m and \
stiffness 250-1000 N/m; the estimation stage and the settings were chosen on the paper run and \
the tuning family) each law should meet its lab thresholds in at least 90 % of the draws, a run \
counting only if stable. Gated for the laws on the rigid robot; a target for the SEA laws, which \
do not hold on lab at all.";

const SATURATION_WHY: &str = "Reported: the time an actuator axis spent at its limit on the rig \
(the plant's true input), where the law's command asked for more than the actuator gives.";

fn experiments(s: &Settings) -> Vec<Experiment> {
    let variants: Vec<&'static str> = LAB_LIMITS.iter().map(|l| l.0).collect();
    let mut out: Vec<Experiment> = [(LAB, "lab"), (HARSH, "harsh")]
        .into_iter()
        .map(|(id, preset)| Experiment::new(id, &variants).set("sensors.preset", preset))
        .collect();
    if !s.quick {
        out.push(
            Experiment::new(LAB_FAMILY, &variants)
                .set("sensors.preset", "lab")
                .draws(Draws::Family(FamilyKind::Gated)),
        );
    }
    out
}

fn claims(s: &Settings) -> Vec<ClaimDef> {
    let mut out = Vec::new();
    for &(variant, free_mm, res_pct) in LAB_LIMITS {
        if !s.quick {
            let share = ClaimDef::new(
                "rig: share of the gated family within the lab thresholds",
                variant,
                "",
                FAMILY_WHY,
                super::share_within(LAB_FAMILY, variant, free_mm, res_pct),
            );
            out.push(if variant.ends_with("-rigid") {
                share.gate(Bound::AtLeast(0.9), &[])
            } else {
                share.target(Bound::AtLeast(0.9))
            });
        }
        out.push(
            ClaimDef::new(
                "rig: stable on lab",
                variant,
                "",
                LAB_WHY,
                stable(LAB, variant, vec![]),
            )
            .target(Bound::AtLeast(1.0)),
        );
        out.push(
            ClaimDef::new(
                "rig: free-space RMS on lab",
                variant,
                "mm",
                LAB_WHY,
                super::of(LAB, variant, vec![], |s| {
                    s.metrics.tracking_rms_free_m.map(|m| m * 1e3)
                }),
            )
            .target(Bound::AtMost(free_mm)),
        );
        out.push(
            ClaimDef::new(
                "rig: impedance residual on lab",
                variant,
                "%",
                LAB_WHY,
                super::of(LAB, variant, vec![], |s| {
                    s.metrics.impedance_residual_rel.map(|m| m * 1e2)
                }),
            )
            .target(Bound::AtMost(res_pct)),
        );
        out.push(ClaimDef::new(
            "rig: time in saturation on lab",
            variant,
            "s",
            SATURATION_WHY,
            raw(LAB, variant, vec![], |s| s.actuator.map(|a| a.saturated_s)),
        ));
        out.push(
            ClaimDef::new(
                "rig: stable on harsh",
                variant,
                "",
                HARSH_WHY,
                stable(HARSH, variant, vec![]),
            )
            .target(Bound::AtLeast(1.0)),
        );
        out.push(ClaimDef::new(
            "rig: free-space RMS on harsh",
            variant,
            "mm",
            HARSH_WHY,
            super::of(HARSH, variant, vec![], |s| {
                s.metrics.tracking_rms_free_m.map(|m| m * 1e3)
            }),
        ));
    }
    out
}

/// The baseline across the gated scenario family on every rig (without `--quick`; its 450
/// runs take minutes).
fn tables(s: &Settings, _: &Results, _: &Path) -> Result<String, Error> {
    if s.quick {
        return Ok(String::new());
    }
    let paper = Scenario::paper();
    let rows = rig_rows(&paper, &Preset::ALL, Some(FamilyKind::Gated), &|_| {})?;
    let mut md = String::from("\n## The laws on the rigs, across the gated family\n\n");
    writeln!(
        md,
        "Every consistent variant on the paper run and on the {} members of the gated \
         scenario family (seed {}), on each `[sensors]` preset, the estimation stage matched \
         to the sensors. Medians over the stable runs; peak and p99 of the plant's true input \
         `max_i |u_i|` (N, or N·m for the joint SEAs). Reported, not gated: the baseline the \
         laws on the rig are measured against. The matched stage was chosen on the paper run \
         and on the tuning family (seed {}), never on this one (`docs/math.md` §6.5).\n",
        sea_sim::scenario::FAMILY_SIZE,
        sea_sim::scenario::GATED_SEED,
        sea_sim::scenario::TUNING_SEED
    )?;
    md.push_str(&rig_table(&rows, &paper.config.name));
    Ok(md)
}
