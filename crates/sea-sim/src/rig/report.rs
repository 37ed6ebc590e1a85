//! What the actuator did over a run (the size of the input the plant received, not the
//! controller's request, and the time spent at its limits), and the baseline of today's laws
//! on the rigs: every consistent variant under each preset, on a scenario and its family.

use impedance_ctrl::Form;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::Preset;
use crate::closed_loop::{LoopSample, Observer};
use crate::scenario::{FamilyKind, PlantMismatch, Scenario, ScenarioError, Variant};

/// The actuator's metrics of one run, on the plant's true input.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ActuatorMetrics {
    /// Max `max_i |u_i|` of the input the plant received.
    pub applied_max: f64,
    /// 99th percentile of `max_i |u_i|` over the samples.
    pub applied_p99: f64,
    /// Time an axis was held at `τ_max` (s).
    pub saturated_s: f64,
    /// Time an axis was held back by the slew rate (s).
    pub slew_limited_s: f64,
}

/// Accumulates [`ActuatorMetrics`]; one `f64` per sample into storage reserved up front.
#[derive(Debug, Clone)]
pub struct ActuatorObserver {
    period: f64,
    sizes: Vec<f64>,
    saturated: usize,
    slew_limited: usize,
}

impl ActuatorObserver {
    /// For a run of up to `steps` samples of `period` (s).
    pub fn new(period: f64, steps: usize) -> Self {
        Self {
            period,
            sizes: Vec::with_capacity(steps),
            saturated: 0,
            slew_limited: 0,
        }
    }

    /// The metrics so far.
    pub fn finish(mut self) -> ActuatorMetrics {
        let n = self.sizes.len();
        let applied_max = self.sizes.iter().copied().fold(0.0, f64::max);
        let applied_p99 = if n == 0 {
            0.0
        } else {
            let i = ((n - 1) as f64 * 0.99).round() as usize;
            *self.sizes.select_nth_unstable_by(i, f64::total_cmp).1
        };
        ActuatorMetrics {
            applied_max,
            applied_p99,
            saturated_s: self.saturated as f64 * self.period,
            slew_limited_s: self.slew_limited as f64 * self.period,
        }
    }
}

impl<const N: usize> Observer<N> for ActuatorObserver {
    fn observe(&mut self, s: &LoopSample<'_, N>) {
        if self.sizes.len() < self.sizes.capacity() {
            self.sizes.push(s.actuated.applied.amax());
        }
        self.saturated += usize::from(s.actuated.saturated);
        self.slew_limited += usize::from(s.actuated.slew_limited);
    }
}

/// One run of the rig baseline: a consistent variant of today's laws on one scenario and rig,
/// every number on the plant's true signals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RigRow {
    /// The rig.
    pub preset: Preset,
    /// The scenario (`paper`, or `paper-family-<i>`).
    pub scenario: String,
    /// The variant.
    pub variant: String,
    /// Ran to the end, the error within the scenario's bound.
    pub stable: bool,
    /// Free-space RMS of `‖x − x_d‖` after the transient (m).
    pub tracking_rms_free_m: Option<f64>,
    /// The impedance residual `RMS ‖D_d ė + K_d e + τ_f‖ / RMS ‖τ_f‖` in contact.
    pub impedance_residual_rel: Option<f64>,
    /// What the plant received: max and 99th percentile of `max_i |u_i|`, time at `τ_max`.
    #[serde(flatten)]
    pub actuator: ActuatorMetrics,
}

/// Runs every consistent-form variant on `base` and on each member of `family` (when given),
/// on each rig of `presets`, all on rayon's pool; `progress(n)` is told of control samples.
pub fn rig_rows(
    base: &Scenario,
    presets: &[Preset],
    family: Option<FamilyKind>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<RigRow>, ScenarioError> {
    let mut scenarios = vec![base.clone()];
    if let Some(kind) = family {
        scenarios.extend(base.family(kind)?.into_iter().map(|m| m.scenario));
    }
    let variants: Vec<Variant> = Variant::all()
        .into_iter()
        .filter(|v| v.form == Form::Consistent)
        .collect();
    let mut jobs = Vec::new();
    for &preset in presets {
        for s in &scenarios {
            let mut s = s.clone();
            s.set_sensors(preset);
            jobs.extend(variants.iter().map(|&v| (preset, s.clone(), v)));
        }
    }
    jobs.par_iter()
        .map(|(preset, scenario, v)| {
            let run = scenario.run_variant(*v, &PlantMismatch::NOMINAL, progress)?;
            let s = run.summary;
            let m = &s.metrics;
            Ok(RigRow {
                preset: *preset,
                scenario: scenario.config.name.clone(),
                variant: s.name.clone(),
                stable: s.stable,
                tracking_rms_free_m: m.tracking_rms_free_m,
                impedance_residual_rel: m.impedance_residual_rel,
                // The exact rig hands the command on as it is.
                actuator: s.actuator.unwrap_or(ActuatorMetrics {
                    applied_max: m.max_command,
                    applied_p99: m.command_p99,
                    saturated_s: 0.0,
                    slew_limited_s: 0.0,
                }),
            })
        })
        .collect()
}

/// The median of `v` (NaN-free), `None` when empty.
fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (n > 0).then(|| 0.5 * (v[(n - 1) / 2] + v[n / 2]))
}

/// The rows as a Markdown table: per rig and variant, the paper scenario's numbers and, over
/// the family, how many runs were stable and the medians (of the stable runs) of the same
/// numbers; peak |u| is the family's max over stable runs.
pub fn rig_table(rows: &[RigRow], paper: &str) -> String {
    let mut out = String::from(
        "| rig | variant | paper: stable | free RMS (mm) | residual (%) | peak \\|u\\| | p99 \\|u\\| | saturated (s) | family: stable | median free RMS (mm) | median residual (%) | max peak \\|u\\| | median p99 \\|u\\| | median saturated (s) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let fmt = |v: Option<f64>, scale: f64| {
        v.map_or_else(|| "–".to_owned(), |v| format!("{:.3}", v * scale))
    };
    let mut keys: Vec<(Preset, &str)> = Vec::new();
    for r in rows {
        if !keys.contains(&(r.preset, r.variant.as_str())) {
            keys.push((r.preset, r.variant.as_str()));
        }
    }
    for (preset, variant) in keys {
        let of = |r: &&RigRow| r.preset == preset && r.variant == variant;
        let p = rows.iter().filter(of).find(|r| r.scenario == paper);
        let fam: Vec<&RigRow> = rows
            .iter()
            .filter(of)
            .filter(|r| r.scenario != paper)
            .collect();
        let stable: Vec<&&RigRow> = fam.iter().filter(|r| r.stable).collect();
        let med = |f: &dyn Fn(&RigRow) -> Option<f64>| {
            median(stable.iter().filter_map(|r| f(r)).collect())
        };
        let peak = stable
            .iter()
            .map(|r| r.actuator.applied_max)
            .reduce(f64::max);
        let paper_cells = p.map_or_else(
            || "– | – | – | – | – | –".to_owned(),
            |r| {
                format!(
                    "{} | {} | {} | {:.0} | {:.0} | {:.3}",
                    if r.stable { "yes" } else { "NO" },
                    fmt(r.tracking_rms_free_m, 1e3),
                    fmt(r.impedance_residual_rel, 1e2),
                    r.actuator.applied_max,
                    r.actuator.applied_p99,
                    r.actuator.saturated_s
                )
            },
        );
        let family_cells = if fam.is_empty() {
            "– | – | – | – | – | –".to_owned()
        } else {
            format!(
                "{}/{} | {} | {} | {} | {} | {}",
                stable.len(),
                fam.len(),
                fmt(med(&|r| r.tracking_rms_free_m), 1e3),
                fmt(med(&|r| r.impedance_residual_rel), 1e2),
                fmt(peak, 1.0),
                fmt(med(&|r| Some(r.actuator.applied_p99)), 1.0),
                fmt(med(&|r| Some(r.actuator.saturated_s)), 1.0),
            )
        };
        out.push_str(&format!(
            "| {} | {variant} | {paper_cells} | {family_cells} |\n",
            preset.name()
        ));
    }
    out
}
