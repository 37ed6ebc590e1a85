//! The lab rig: what the controller is told of the plant, and what the plant receives of the
//! controller's command.
//!
//! Sensing ([`Rig::sense`]): link-side joint encoders ([`Encoder`], counts per revolution,
//! optional white noise), the task-space position being the forward kinematics of the
//! *measured* joint angles; motor-side encoders on the actuator position `ϑ`; velocities either
//! measured (the exact rates plus white noise) or not at all (the controller's estimation
//! stage then estimates them from the positions, `impedance_ctrl::estimation`); a
//! [`ForceSensor`] with a first-order bandwidth, a constant bias, white noise and a
//! resolution. Actuation
//! ([`Rig::actuate`]): a [`Delay`] of whole control periods between sampling and the command
//! reaching the plant, then an [`Actuator`] that saturates and slews.
//!
//! Seeded (one ChaCha8 stream for every noise, drawn in a fixed order: joint encoders, motor
//! encoders, velocities, force; a noise of 0 draws nothing), deterministic, and allocation-free
//! after construction. The scenario's `[sensors]` table ([`SensorsConfig`]) chooses the
//! settings by preset, `exact`, `lab` or `harsh`; `exact` leaves every signal untouched.

mod actuator;
mod config;
mod delay;
mod encoder;
mod force;
mod report;

use impedance_ctrl::Measurement;
use impedance_ctrl::estimation::RawSample;
use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

pub use actuator::{Actuated, Actuator, ActuatorLimits};
pub use config::{Preset, SensorValues, SensorsConfig, VelocitySource};
pub use delay::Delay;
pub use encoder::{Encoder, quantise};
pub use force::{ForceSensor, ForceSensorConfig};
pub use report::{ActuatorMetrics, ActuatorObserver, RigRow, rig_rows, rig_table};

use crate::closed_loop::{LoopPlant, PlantSignals};
use encoder::gaussian;

/// How the controller gets its rates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Velocities {
    /// The exact rates plus white noise of this standard deviation (rad/s on the joints; the
    /// actuator's units per s on `ϑ̇`).
    Measured {
        /// The noise (0 = exact).
        noise: f64,
    },
    /// Not measured: the controller receives positions only and estimates the rates.
    Estimated,
}

/// Every setting of a rig for one plant, in that plant's units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigSettings<const N: usize> {
    /// Seed of the noise stream.
    pub seed: u64,
    /// The link-side joint encoders (rad).
    pub joints: Encoder,
    /// The motor-side encoders on `ϑ` (m for the task-level SEA, rad per joint).
    pub motors: Encoder,
    /// Where the rates come from.
    pub velocities: Velocities,
    /// The force sensor.
    pub force: ForceSensorConfig,
    /// Control periods between sampling and the command reaching the plant.
    pub delay: usize,
    /// The actuator's limits, in command units.
    pub actuator: ActuatorLimits<N>,
}

/// Why rig settings cannot run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RigError {
    /// A setting is negative, not finite, or otherwise out of range.
    #[error("sensors.{field} must be {rule}, got {value}")]
    Invalid {
        /// The setting.
        field: &'static str,
        /// What it must be.
        rule: &'static str,
        /// Its value.
        value: f64,
    },
}

impl<const N: usize> RigSettings<N> {
    /// Perfect sensing and actuation.
    pub fn exact() -> Self {
        Self {
            seed: 0,
            joints: Encoder::EXACT,
            motors: Encoder::EXACT,
            velocities: Velocities::Measured { noise: 0.0 },
            force: ForceSensorConfig::EXACT,
            delay: 0,
            actuator: ActuatorLimits::none(),
        }
    }

    /// Whether the controller is told the exact state, and the plant gets the command as is.
    pub fn is_exact(&self) -> bool {
        self.senses_exactly() && self.delay == 0 && self.actuator.is_none()
    }

    fn senses_exactly(&self) -> bool {
        self.joints.is_exact()
            && self.motors.is_exact()
            && self.velocities == (Velocities::Measured { noise: 0.0 })
            && self.force.is_exact()
    }

    /// Checks every setting.
    pub fn validate(&self) -> Result<(), RigError> {
        let non_negative = |field, value: f64| {
            if value.is_finite() && value >= 0.0 {
                Ok(())
            } else {
                Err(RigError::Invalid {
                    field,
                    rule: "finite and >= 0",
                    value,
                })
            }
        };
        non_negative("link encoder count", self.joints.count)?;
        non_negative("link_noise", self.joints.noise)?;
        non_negative("motor encoder count", self.motors.count)?;
        non_negative("motor_noise", self.motors.noise)?;
        if let Velocities::Measured { noise } = self.velocities {
            non_negative("velocity_noise", noise)?;
        }
        non_negative("force_noise", self.force.noise)?;
        if !self.force.bias.is_finite() {
            return Err(RigError::Invalid {
                field: "force_bias",
                rule: "finite",
                value: self.force.bias,
            });
        }
        non_negative("force_bandwidth", self.force.bandwidth)?;
        non_negative("force_resolution", self.force.resolution)?;
        for (field, values) in [
            ("actuator limit", &self.actuator.limit),
            ("actuator slew", &self.actuator.slew),
        ] {
            for &value in values.iter() {
                if value.is_nan() || value <= 0.0 {
                    return Err(RigError::Invalid {
                        field,
                        rule: "> 0 (infinite = none)",
                        value,
                    });
                }
            }
        }
        Ok(())
    }
}

/// A rig at work: its settings and everything they keep between samples.
pub struct Rig<const N: usize> {
    settings: RigSettings<N>,
    rng: ChaCha8Rng,
    force: ForceSensor<N>,
    delay: Delay<N>,
    actuator: Actuator<N>,
}

impl<const N: usize> Rig<N> {
    /// The rig of `settings` sampled every `period` (s).
    pub fn new(settings: &RigSettings<N>, period: f64) -> Result<Self, RigError> {
        settings.validate()?;
        Ok(Self {
            settings: *settings,
            rng: ChaCha8Rng::seed_from_u64(settings.seed),
            force: ForceSensor::new(settings.force, period),
            delay: Delay::new(settings.delay),
            actuator: Actuator::new(settings.actuator, period),
        })
    }

    /// The settings.
    pub fn settings(&self) -> &RigSettings<N> {
        &self.settings
    }

    /// Forgets the history of the sensors' filters (the noise stream goes on): the next
    /// sample is treated as the first.
    pub fn restart(&mut self) {
        self.force.reset();
    }

    /// `(exact, sampled)` of `plant` at `y`: the exact measurement, and the raw sample the
    /// controller receives (without velocities when the rig estimates them). The exact rig
    /// hands the exact measurement on untouched.
    pub fn sense<P: LoopPlant<N>>(
        &mut self,
        plant: &P,
        y: &P::State,
    ) -> (Measurement<N>, RawSample<N>) {
        let exact = plant.signals(y);
        let truth = plant.measurement(&exact);
        if self.settings.senses_exactly() {
            return (truth, RawSample::of(&truth, true));
        }
        let measured = plant.measurement(&self.read(&exact));
        let rates_measured = matches!(self.settings.velocities, Velocities::Measured { .. });
        (truth, RawSample::of(&measured, rates_measured))
    }

    /// The sensors' readings of the exact signals `s`.
    fn read(&mut self, s: &PlantSignals<N>) -> PlantSignals<N> {
        let rng = &mut self.rng;
        let cfg = &self.settings;
        let mut out = *s;
        out.joints = s.joints.map(|v| cfg.joints.read(v, rng));
        if let Some(a) = &mut out.actuator {
            a.theta = a.theta.map(|v| cfg.motors.read(v, rng));
        }
        let rates_noise = match cfg.velocities {
            Velocities::Measured { noise } => Some(noise),
            Velocities::Estimated => None,
        };
        if let Some(noise) = rates_noise.filter(|n| *n > 0.0) {
            out.joint_rates = out.joint_rates.map(|v| v + noise * gaussian(rng));
            if let Some(a) = &mut out.actuator {
                a.theta_dot = a.theta_dot.map(|v| v + noise * gaussian(rng));
            }
        }
        out.force = self.force.read(&s.force, rng);
        out
    }

    /// What the plant receives of the command computed at this sample: the command of
    /// `delay` samples ago, through the actuator.
    pub fn actuate(&mut self, command: &SVector<f64, N>) -> Actuated<N> {
        let delayed = self.delay.push(*command);
        self.actuator.apply(&delayed)
    }
}
