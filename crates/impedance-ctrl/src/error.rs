//! The one error type of the crate.

use alloc::string::String;
use sea_dynamics::ModelError;
use thiserror::Error;

/// What went wrong when building a controller or taking a control step.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// A configuration value breaks a rule; `field` is its path in the config file.
    #[error("invalid config `{field}`: {rule}")]
    Config {
        /// Path of the offending field, e.g. `gains.k1`.
        field: String,
        /// The rule it breaks.
        rule: String,
    },
    /// A measurement, reference or sample time handed to `step` is not finite (or `dt ≤ 0`).
    /// The controller state is left untouched.
    #[error("non-finite or invalid input `{field}`")]
    BadInput {
        /// Which input.
        field: &'static str,
    },
    /// The law's output would not be finite (the state is left untouched).
    #[error("control output is not finite")]
    NonFiniteOutput,
    /// The law needs the actuator state (ϑ, ϑ̇) but the measurement has none.
    #[error("this law drives an SEA and needs the actuator state in the measurement")]
    MissingActuatorState,
    /// The paper-literal SEA law (A9 mixes task and actuator coordinates) was given a
    /// measurement whose SEA acts in joint coordinates (`ActuatorState::transmission` set); it
    /// is defined for the task-level SEA only. The consistent form serves both.
    #[error(
        "the paper-literal SEA law (A9) is defined for the task-level SEA only, but the measurement has a joint transmission; use the consistent form"
    )]
    LiteralNeedsTaskLevelSea,
    /// The link model failed (e.g. a task-space view near a singularity).
    #[error("link model: {0}")]
    Model(#[from] ModelError),
    /// The estimation stage refused its configuration or a sample (the controller state is
    /// left untouched).
    #[error("estimation: {0}")]
    Estimation(#[from] crate::estimation::EstimationError),
    /// The neural network failed.
    #[error("neural network: {0}")]
    Network(#[from] rbfnn::RbfError),
}

impl ControlError {
    /// A [`ControlError::Config`] for `field` breaking `rule`.
    pub fn config(field: impl Into<String>, rule: impl Into<String>) -> Self {
        Self::Config {
            field: field.into(),
            rule: rule.into(),
        }
    }
}
