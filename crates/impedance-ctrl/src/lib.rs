//! Impedance control for robots driven by series elastic actuators (SEAs): the model-based
//! law of Yu, He et al. (Sci. China Inf. Sci. 2020, their (14) = A9 + A15), their adaptive
//! neural-network law ((16)–(18)), and a consistent backstepping variant of each, with the
//! rigid-robot counterpart of every law for comparison.
//!
//! The maths, with the supplement's inconsistencies and how they are resolved, is in [`math`]
//! (`docs/math.md` of the repository). One type, [`ImpedanceController`], implements every law;
//! it is generic over the link compensation `h = M Ȧ + C A + G`: from a model
//! ([`ModelCompensation`], any [`sea_dynamics::LinkDynamics`]) or learnt
//! ([`NnCompensation`]).

mod command_filter;
pub mod compensation;
mod config;
mod contact_onset;
mod controller;
mod error;
pub mod estimation;
mod impedance;
mod matrix_spec;
mod signals;
mod start_blend;

pub use command_filter::{CommandFilter, FilterOutput};
pub use compensation::{
    JointSpace, LinkCompensation, ModelCompensation, NnCompensation, NnConfig, NnCoordinates,
    NnInputScale,
};
pub use config::{
    ActuatorConfig, ContactOnsetConfig, ControllerConfig, ControllerParams, FilterConfig, Form,
    GainsConfig, ImpedanceConfig, RobustConfig, RobustShape, SeaModel, ZTerm,
};
pub use contact_onset::ContactOnset;
pub use controller::{
    ActuatorErrors, ImpedanceController, consistent_sea_command, consistent_virtual_control,
};
pub use error::ControlError;
pub use impedance::{ForceRate, ImpedanceTarget};
pub use matrix_spec::MatrixSpec;
pub use signals::{ActuatorState, Diagnostics, Measurement, Reference, Transmission};
pub use start_blend::StartBlend;

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

#[doc = include_str!("../docs/math.md")]
pub mod math {}
