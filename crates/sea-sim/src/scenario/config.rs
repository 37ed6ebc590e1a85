//! The scenario file: every setting of a run, as TOML (`scenarios/paper.toml` is the paper's).
//!
//! The controller is the `impedance-ctrl` [`ControllerConfig`] itself (`[controller]`, with
//! the SEA actuator and the consistent form; each variant switches `form` and, for `-rigid`,
//! `actuator`), the network the [`NnConfig`] itself (`[nn]`). A table
//! `[overrides.<variant>]` with sub-tables `controller` and/or `nn` is merged key by key into
//! the variant's tables. Unknown keys are rejected everywhere.

use std::collections::BTreeMap;

use impedance_ctrl::{ControllerConfig, MatrixSpec, ModelTerms, NnConfig};
use sea_dynamics::{Elbow, TwoLinkParams, Wall};
use serde::{Deserialize, Serialize};

use crate::closed_loop::{IntegratorConfig, NoiseConfig};
use crate::limits::Limits;
use crate::metrics::MetricsConfig;
use crate::reference::HarmonicTrajectory;
use crate::rig::SensorsConfig;

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScenarioConfig {
    /// Name, used in reports.
    pub name: String,
    /// One line on what it is.
    #[serde(default)]
    pub description: String,
    /// Elbow branch of the inverse kinematics for the start and the task-space model.
    pub elbow: Elbow,
    /// Start position of the end effector (m), at rest.
    pub start: [f64; 2],
    /// The arm (the plant's, and the model-based law's model).
    pub arm: TwoLinkParams,
    /// The wall.
    pub wall: Wall<2>,
    /// Desired trajectory, one `[[trajectory]]` table per task coordinate.
    pub trajectory: HarmonicTrajectory,
    /// Timing and integration.
    pub simulation: SimulationConfig,
    /// Metric settings.
    pub metrics: MetricsConfig,
    /// The rig's sensors and actuators (`exact` when absent; `crate::rig` lists the presets).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<SensorsConfig>,
    /// The controller of every variant before its switches and overrides.
    pub controller: ControllerConfig,
    /// Keys merged into the controller's estimation stage, which is matched to the sensors
    /// otherwise (`crate::scenario::estimation`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimation: Option<toml::Table>,
    /// What the model-based variants know of the link (every term when absent).
    #[serde(default, skip_serializing_if = "ModelConfig::is_default")]
    pub model: ModelConfig,
    /// The network of the NN variants.
    pub nn: NnConfig,
    /// The joint SEAs of the `-joint-sea` variants (plant and law).
    pub joint_sea: JointSeaConfig,
    /// Per-variant overrides.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub overrides: BTreeMap<String, VariantOverride>,
    /// Size limits of the runs (`crate::limits`; the defaults when absent).
    #[serde(default, skip_serializing_if = "Limits::is_default")]
    pub limits: Limits,
}

/// The `[model]` table: the terms of the link model the model-based variants use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelConfig {
    /// `"full"` (`h = M Ȧ + C A + G`, the paper's (14)) or `"gravity"` (`h = G`: a PD law on
    /// the impedance error plus gravity, the baseline of claim 4).
    #[serde(default)]
    pub terms: ModelTerms,
}

impl ModelConfig {
    /// Whether this is the default (every term), which a scenario need not write.
    fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// One SEA per joint (`sea_dynamics::JointSeaPlant`): motor inertias and spring stiffnesses in
/// joint space. The `-joint-sea` variants use it as the plant's SEA and as the law's
/// `[controller.actuator]` (the law knows its actuators exactly, as on the paper plant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSeaConfig {
    /// Motor inertias `M_p` (kg m²).
    pub inertia: MatrixSpec,
    /// Joint spring stiffnesses `K_p` (N m/rad).
    pub stiffness: MatrixSpec,
}

/// Timing, integration and measurement of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimulationConfig {
    /// Simulated time (s).
    pub duration: f64,
    /// Controller sample rate (Hz).
    pub control_rate: f64,
    /// The plant integrator.
    pub integrator: IntegratorConfig,
    /// Keep every this many control samples in the CSV trace (metrics use all).
    pub trace_every: usize,
    /// Measurement noise (none when absent).
    #[serde(default)]
    pub noise: Option<NoiseConfig>,
}

/// Keys merged into one variant's tables.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantOverride {
    /// Merged into `[controller]`.
    #[serde(default)]
    pub controller: Option<toml::Table>,
    /// Merged into `[nn]`.
    #[serde(default)]
    pub nn: Option<toml::Table>,
    /// Merged into the estimation stage (after `[estimation]`).
    #[serde(default)]
    pub estimation: Option<toml::Table>,
    /// The variant is run to show how it fails: its failure does not fail the command
    /// (`sea-sim run` exits 0), and the table says it was expected.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub expected_failure: bool,
}

/// Merges `patch` into `base` key by key (tables recursively, other values replaced).
///
/// A patch table whose `kind` differs from the base's names another variant of a tagged enum
/// (`actuator = { kind = "rigid" }`, `force = { kind = "raw", … }`): it replaces the base
/// table whole, since the old variant's keys do not apply to the new one.
pub(crate) fn merge(base: &mut toml::Table, patch: &toml::Table) {
    for (key, value) in patch {
        match (base.get_mut(key), value) {
            (Some(toml::Value::Table(b)), toml::Value::Table(p))
                if p.get("kind").is_none_or(|k| b.get("kind") == Some(k)) =>
            {
                merge(b, p)
            }
            _ => {
                base.insert(key.clone(), value.clone());
            }
        }
    }
}
