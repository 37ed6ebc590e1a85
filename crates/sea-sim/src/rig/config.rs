//! The scenario's `[sensors]` table: a preset, every field of which can be overridden.
//!
//! | key | unit | `exact` | `lab` | `harsh` | why |
//! |---|---|---|---|---|---|
//! | `seed` | | 1 | 1 | 1 | the noise stream |
//! | `link_counts_per_rev` | counts | 0 (exact) | 2¹⁷ | 2¹⁴ | 17-bit absolute joint encoders are common on torque-controlled arms; 14 bits a cheap magnetic one |
//! | `link_noise` | rad | 0 | 0 | 0 | an optical encoder's error is its count |
//! | `motor_counts_per_rev` | counts | 0 | 2¹⁷ | 2¹⁴ | the joint SEAs' motor encoders, as the link's |
//! | `motor_resolution` | m | 0 | 1 µm | 10 µm | the task-level SEA's `ϑ` is in metres: a linear scale's resolution |
//! | `motor_noise` | rad or m | 0 | 0 | 0 | as the link's |
//! | `velocities` | | measured | estimated | estimated | a rig has encoders, not tachometers |
//! | `velocity_noise` | rad/s, m/s | 0 | 0 | 0 | with `velocities = "measured"` only |
//! | `force_noise` | N RMS | 0 | 0.1 | 0.3 | a small 6-axis strain-gauge sensor, and a worn one |
//! | `force_bias` | N | 0 | 0.05 | 0.2 | the offset left after taring, and without it |
//! | `force_bandwidth` | Hz (0 = none) | 0 | 300 | 100 | the sensor's filter; below the 1 kHz rate |
//! | `force_resolution` | N | 0 | 0.01 | 0.05 | its digitisation |
//! | `delay` | control periods | 0 | 1 | 2 | the bus: a sample read in one period is acted on in the next |
//! | `actuator_limit` | N (0 = none) | 0 | 350 | 250 | the task-level SEA and the rigid robot: above the 324 N the bounded-effort design needs, below the 5.1 kN the paper's gains ask |
//! | `actuator_slew` | N/s (0 = none) | 0 | 50 000 | 20 000 | a current loop of a few ms from zero to the limit |
//! | `joint_actuator_limit` | N·m per joint (0 = none) | 0 | [193, 434] | [138, 310] | the same in proportion, below |
//! | `joint_actuator_slew` | N·m/s per joint | 0 | [27 600, 62 000] | [11 000, 24 800] | likewise |
//! | `tell_controller` | | false | false | false | whether the law is told the actuator's limits: `actuator_limit` as its `output_limit`, `actuator_slew` as its `output_slew_limit` (for one SEA per joint, the tighter joint's) |
//!
//! The joint SEAs' limits are the task-level ones in proportion to the torque a task force
//! needs on each joint: `|τ_j| ≤ ‖J_j‖ F` for a force of size `F`, `J_j` the Jacobian's column
//! `j` at the first contact `x_d = [−0.38; 0.4]` m (where `[joint_sea]` maps the paper's SEA
//! into joint space): `‖J_1‖ = 0.552` m, `‖J_2‖ = l_2 = 1.24` m, so 350 N gives 193 and
//! 434 N·m, 250 N gives 138 and 310 N·m, and the slew rates scale alike.

use nalgebra::Vector2;
use serde::{Deserialize, Serialize};

use super::{ActuatorLimits, Encoder, ForceSensorConfig, RigSettings, Velocities};
use crate::scenario::Actuation;

/// The named sensor sets.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Preset {
    /// Perfect sensing and actuation: today's numbers.
    #[default]
    Exact,
    /// A well-built laboratory rig.
    Lab,
    /// A worn or cheap one.
    Harsh,
}

impl Preset {
    /// Every preset, in order of severity.
    pub const ALL: [Preset; 3] = [Preset::Exact, Preset::Lab, Preset::Harsh];

    /// Its name in the scenario file.
    pub fn name(self) -> &'static str {
        match self {
            Preset::Exact => "exact",
            Preset::Lab => "lab",
            Preset::Harsh => "harsh",
        }
    }

    /// The preset named `name`.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Its values (the table in the module docs).
    pub fn values(self) -> SensorValues {
        let exact = SensorValues {
            seed: 1,
            link_counts_per_rev: 0,
            link_noise: 0.0,
            motor_counts_per_rev: 0,
            motor_resolution: 0.0,
            motor_noise: 0.0,
            velocities: VelocitySource::Measured,
            velocity_noise: 0.0,
            force_noise: 0.0,
            force_bias: 0.0,
            force_bandwidth: 0.0,
            force_resolution: 0.0,
            delay: 0,
            actuator_limit: 0.0,
            actuator_slew: 0.0,
            joint_actuator_limit: [0.0; 2],
            joint_actuator_slew: [0.0; 2],
            tell_controller: false,
        };
        match self {
            Preset::Exact => exact,
            Preset::Lab => SensorValues {
                link_counts_per_rev: 1 << 17,
                motor_counts_per_rev: 1 << 17,
                motor_resolution: 1e-6,
                velocities: VelocitySource::Estimated,
                force_noise: 0.1,
                force_bias: 0.05,
                force_bandwidth: 300.0,
                force_resolution: 0.01,
                delay: 1,
                actuator_limit: 350.0,
                actuator_slew: 50e3,
                joint_actuator_limit: [193.0, 434.0],
                joint_actuator_slew: [27.6e3, 62.0e3],
                ..exact
            },
            Preset::Harsh => SensorValues {
                link_counts_per_rev: 1 << 14,
                motor_counts_per_rev: 1 << 14,
                motor_resolution: 1e-5,
                velocities: VelocitySource::Estimated,
                force_noise: 0.3,
                force_bias: 0.2,
                force_bandwidth: 100.0,
                force_resolution: 0.05,
                delay: 2,
                actuator_limit: 250.0,
                actuator_slew: 20e3,
                joint_actuator_limit: [138.0, 310.0],
                joint_actuator_slew: [11.0e3, 24.8e3],
                ..exact
            },
        }
    }
}

/// Where the controller's rates come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum VelocitySource {
    /// Measured: the exact rates plus `velocity_noise`.
    Measured,
    /// Estimated by the controller side from the positions alone.
    Estimated,
}

/// Every sensor value, resolved (see the module docs for units and presets).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[allow(missing_docs)]
pub struct SensorValues {
    pub seed: u64,
    pub link_counts_per_rev: u64,
    pub link_noise: f64,
    pub motor_counts_per_rev: u64,
    pub motor_resolution: f64,
    pub motor_noise: f64,
    pub velocities: VelocitySource,
    pub velocity_noise: f64,
    pub force_noise: f64,
    pub force_bias: f64,
    pub force_bandwidth: f64,
    pub force_resolution: f64,
    pub delay: u32,
    pub actuator_limit: f64,
    pub actuator_slew: f64,
    pub joint_actuator_limit: [f64; 2],
    pub joint_actuator_slew: [f64; 2],
    pub tell_controller: bool,
}

/// The `[sensors]` table: `preset` and any field of [`SensorValues`] to override it.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)]
pub struct SensorsConfig {
    /// The preset the other keys override (`exact` when absent).
    #[serde(default)]
    pub preset: Preset,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_counts_per_rev: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub link_noise: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_counts_per_rev: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_resolution: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motor_noise: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocities: Option<VelocitySource>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_noise: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_noise: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_bias: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_bandwidth: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force_resolution: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delay: Option<u32>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator_limit: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub actuator_slew: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_actuator_limit: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint_actuator_slew: Option<[f64; 2]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tell_controller: Option<bool>,
}

impl SensorsConfig {
    /// The preset alone.
    pub fn preset(preset: Preset) -> Self {
        Self {
            preset,
            ..Self::default()
        }
    }

    /// The preset's values with this table's overrides.
    pub fn values(&self) -> SensorValues {
        let p = self.preset.values();
        SensorValues {
            seed: self.seed.unwrap_or(p.seed),
            link_counts_per_rev: self.link_counts_per_rev.unwrap_or(p.link_counts_per_rev),
            link_noise: self.link_noise.unwrap_or(p.link_noise),
            motor_counts_per_rev: self.motor_counts_per_rev.unwrap_or(p.motor_counts_per_rev),
            motor_resolution: self.motor_resolution.unwrap_or(p.motor_resolution),
            motor_noise: self.motor_noise.unwrap_or(p.motor_noise),
            velocities: self.velocities.unwrap_or(p.velocities),
            velocity_noise: self.velocity_noise.unwrap_or(p.velocity_noise),
            force_noise: self.force_noise.unwrap_or(p.force_noise),
            force_bias: self.force_bias.unwrap_or(p.force_bias),
            force_bandwidth: self.force_bandwidth.unwrap_or(p.force_bandwidth),
            force_resolution: self.force_resolution.unwrap_or(p.force_resolution),
            delay: self.delay.unwrap_or(p.delay),
            actuator_limit: self.actuator_limit.unwrap_or(p.actuator_limit),
            actuator_slew: self.actuator_slew.unwrap_or(p.actuator_slew),
            joint_actuator_limit: self.joint_actuator_limit.unwrap_or(p.joint_actuator_limit),
            joint_actuator_slew: self.joint_actuator_slew.unwrap_or(p.joint_actuator_slew),
            tell_controller: self.tell_controller.unwrap_or(p.tell_controller),
        }
    }
}

/// `v` as a limit: 0 is none (infinite).
fn limit(v: f64) -> f64 {
    if v == 0.0 { f64::INFINITY } else { v }
}

impl SensorValues {
    /// The rig of a variant driven by `actuation`: the motor encoders and the limits in its
    /// command's units (linear encoders and task forces for the task-level SEA, counts and motor
    /// torques per joint for one SEA per joint, no motor encoder and task forces for the rigid
    /// robot).
    pub fn settings(&self, actuation: Actuation) -> RigSettings<2> {
        let (motors, limits, slews) = match actuation {
            Actuation::Sea => (
                Encoder {
                    count: self.motor_resolution,
                    noise: self.motor_noise,
                },
                [self.actuator_limit; 2],
                [self.actuator_slew; 2],
            ),
            Actuation::Rigid => (
                Encoder::EXACT,
                [self.actuator_limit; 2],
                [self.actuator_slew; 2],
            ),
            Actuation::JointSea => (
                Encoder::rotary(self.motor_counts_per_rev, self.motor_noise),
                self.joint_actuator_limit,
                self.joint_actuator_slew,
            ),
        };
        RigSettings {
            seed: self.seed,
            joints: Encoder::rotary(self.link_counts_per_rev, self.link_noise),
            motors,
            velocities: match self.velocities {
                VelocitySource::Measured => Velocities::Measured {
                    noise: self.velocity_noise,
                },
                VelocitySource::Estimated => Velocities::Estimated,
            },
            force: ForceSensorConfig {
                noise: self.force_noise,
                bias: self.force_bias,
                bandwidth: self.force_bandwidth,
                resolution: self.force_resolution,
            },
            delay: self.delay as usize,
            actuator: ActuatorLimits {
                limit: Vector2::from(limits.map(limit)),
                slew: Vector2::from(slews.map(limit)),
            },
        }
    }
}
