//! Impedance control for robots driven by series elastic actuators (SEAs): the model-based
//! law of Yu, He et al. (Sci. China Inf. Sci. 2020, their (14) = A9 + A15), their adaptive
//! neural-network law ((16)–(18)), and a consistent backstepping variant of each, with the
//! rigid-robot counterpart of every law for comparison.
//!
//! The maths, with the supplement's inconsistencies and how they are resolved, is in
//! [`math`] (`docs/math.md` of the repository). Each law is a type ([`law`]: [`ConsistentSea`],
//! [`LiteralSea`], [`ConsistentRigid`], [`LiteralRigid`]), configured by a [`LawConfig`];
//! one controller, [`ImpedanceController`], runs any of them and is generic over the link
//! compensation `h = M Ȧ + C A + G`: from a model ([`ModelCompensation`], any
//! [`sea_dynamics::LinkDynamics`]) or learnt ([`NnCompensation`]). A [`ControllerSpec`]
//! holds a whole controller's settings (law, compensation, network), with defaults that work
//! on the paper's plant; a [`MeasurementModel`] turns a joint-space state into the
//! [`Measurement`] the laws take.
//!
//! The NN law on the paper's SEA-driven arm, stepped once:
//!
//! ```
//! use impedance_ctrl::{ControllerSpec, ImpedanceController, MeasurementModel, Reference};
//! use nalgebra::Vector2;
//! use sea_dynamics::{Elbow, InverseKinematics, Kinematics, PlanarTwoLink, SeaState};
//!
//! let spec = ControllerSpec::default(); // consistent SEA law, the paper's network
//! let mut controller = ImpedanceController::new(spec.law()?, spec.network::<2, 9>()?);
//! let arm = PlanarTwoLink::paper();
//! let sensors = MeasurementModel::task_sea(arm);
//! // The arm at rest, its actuators where the law wants them to start.
//! let q = arm.inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)?;
//! let at_rest = SeaState { q, q_dot: Vector2::zeros(), theta: arm.forward(&q), theta_dot: Vector2::zeros() };
//! let reference = Reference { x: Vector2::new(1.0, 0.0), x_dot: Vector2::new(0.1, 0.2), x_ddot: Vector2::zeros() };
//! let m = sensors.sea(&at_rest, Vector2::zeros());
//! let start = controller.initial_actuator_position(&m, &reference, 1e-3)?;
//! let state = SeaState { theta: start.unwrap(), ..at_rest };
//! let tau = controller.step(&sensors.sea(&state, Vector2::zeros()), &reference, 1e-3)?;
//! assert!(tau.iter().all(|t| t.is_finite()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The crate's examples (`cargo run -p impedance-ctrl --example paper_nn`, `model_law`,
//! `joint_sea`) close a 1 kHz loop around the paper's plant.
//!
//! # Features
//!
//! | feature | default | what it gives |
//! |---|---|---|
//! | `std` | yes | std's `f64` functions and the network's run-time choice of instruction set |
//! | `serde` | yes | `Serialize`/`Deserialize` for every configuration |
//! | `libm` | no | the `f64` functions from the `libm` crate when `std` is off: the crate is then `#![no_std]` (it needs `alloc`) |
//! | `libm-force` | no | `libm`'s functions even with `std`, so that a std build gives the `no_std` build's numbers bit for bit |
//!
//! Without std, depend on it with `default-features = false, features = ["libm"]` (the crate
//! README, *Without std*, says how that build is checked).
//!
//! The library cannot panic on its own account: it denies `unwrap`, `expect`, `panic!`,
//! `unreachable!` and unchecked indexing (clippy's restriction lints); the two places that
//! keep an `expect` or an index say at the site why it holds.
#![cfg_attr(not(feature = "std"), no_std)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::unreachable,
        clippy::indexing_slicing
    )
)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "impedance-ctrl needs its `std` feature (the default) or, without std, its `libm` feature"
);

extern crate alloc;

mod command_filter;
pub mod compensation;
mod config;
mod contact_onset;
mod controller;
mod error;
pub mod estimation;
mod impedance;
pub mod law;
mod matrix_spec;
mod measurement;
mod signals;
mod spec;
mod start_blend;

pub use command_filter::{CommandFilter, FilterOutput};
pub use compensation::{
    Adaptation, CompensationInput, Estimate, JointSpace, Learning, LinkCompensation,
    ModelCompensation, ModelTerms, NnCompensation, NnConfig, NnCoordinates, NnInputScale,
};
pub use config::{
    ActuatorConfig, ContactOnsetConfig, ControllerConfig, FilterConfig, Form, GainsConfig,
    ImpedanceConfig, RobustConfig, RobustShape, ZTerm,
};
pub use contact_onset::ContactOnset;
pub use controller::ImpedanceController;
pub use error::ControlError;
pub use impedance::{ForceRate, ImpedanceTarget};
pub use law::{
    ActuatorErrors, ConsistentRigid, ConsistentSea, Law, LawConfig, LiteralRigid, LiteralSea,
    SeaModel, consistent_virtual_control,
};
pub use matrix_spec::MatrixSpec;
pub use measurement::{MeasurementModel, PlantKind};
pub use signals::{ActuatorState, Diagnostics, Measurement, Reference, Transmission};
pub use spec::{Compensation, ControllerSpec, NN_SEA_FILTER_OMEGA};
pub use start_blend::StartBlend;

/// `true`, the serde default of the `force_feedback` and `adapt` switches.
#[cfg(feature = "serde")]
pub(crate) fn default_true() -> bool {
    true
}

/// The README's example, compiled and run as a doctest.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

#[doc = include_str!("../docs/math.md")]
pub mod math {}
