//! The estimation stage: from raw samples (quantised positions, a noisy and biased force) to
//! the signals the laws need, `x, ẋ, ϑ, ϑ̇, τ_f, τ̇_f`, and the time in contact
//! ([`docs/math.md`](crate::math) §6).
//!
//! Every estimator here is allocation-free and generic over the dimension `N`, and every
//! update is a pure function `(&self, sample, dt) → (estimate, next)` (the model observer's
//! takes the link model too): the caller commits the
//! new state only when the whole step succeeded.

mod contact;
mod error;
mod levant;
mod model_observer;
mod observer;
mod stage;
mod tare;

pub use contact::{ContactConfig, ContactDetector};
pub use error::EstimationError;
pub(crate) use error::unavailable;
pub use levant::Levant;
pub use model_observer::{LinkDrive, ModelObserver};
pub use observer::{AlphaBeta, AlphaBetaGamma, PolynomialObserver};
pub use stage::{
    ActuatorEstimate, Estimate, EstimationConfig, EstimationStage, ForceSource, RawActuator,
    RawSample, VelocitySource,
};
pub use tare::BiasTare;

/// A signal's estimate and its rate, `(y, ẏ)`.
pub type ValueAndRate<const N: usize> = (nalgebra::SVector<f64, N>, nalgebra::SVector<f64, N>);
