//! Link compensation: the estimate `h = M Ȧ + C A + G` that a law feeds forward.
//!
//! The model-based laws compute it from a model ([`ModelCompensation`]); the NN laws learn it
//! ([`NnCompensation`], the paper's (16)–(17)). [`JointSpace`] runs either in the arm's joint
//! coordinates for a law in task coordinates. The law itself is one type,
//! [`crate::ImpedanceController`], generic over this trait.

mod joint_space;
mod model;
mod nn;

pub use joint_space::JointSpace;
pub use model::ModelCompensation;
pub use nn::{NnCompensation, NnConfig, NnCoordinates, NnInputScale};

use nalgebra::{SMatrix, SVector};

use crate::ControlError;

/// The signals a compensation is evaluated at: `Z = [q, q̇, A, Ȧ]` of the paper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompensationInput<const N: usize> {
    /// Link coordinates `q`.
    pub q: SVector<f64, N>,
    /// Link rates `q̇`.
    pub qd: SVector<f64, N>,
    /// Reference velocity `A = q̇_d − T e + τ_rl`.
    pub a: SVector<f64, N>,
    /// Its rate `Ȧ`.
    pub a_dot: SVector<f64, N>,
}

/// An adaptation request: the per-row driving signal `s` (`z` or `η`) and the sample time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Adaptation<const N: usize> {
    /// Driving signal: entry `(i, j)` of `M̂` adapts with `s_i Ȧ_j`, of `Ĉ` with `s_i A_j`, of
    /// `Ĝ` with `s_i` (the paper's (17)).
    pub signal: SVector<f64, N>,
    /// Sample time (s).
    pub dt: f64,
}

/// The estimate at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate<const N: usize> {
    /// `h = M Ȧ + C A + G` (or its estimate).
    pub h: SVector<f64, N>,
    /// The link inertia, where known (for the Lyapunov function).
    pub inertia: Option<SMatrix<f64, N, N>>,
}

/// A source of the link compensation `h = M Ȧ + C A + G`.
pub trait LinkCompensation<const N: usize> {
    /// The estimate at `input`, with the estimate of *before* any adaptation; then, if
    /// `adapt` is given, one adaptation step (the paper's (17)). Fails without changing
    /// anything when the input cannot be evaluated.
    fn evaluate(
        &mut self,
        input: &CompensationInput<N>,
        adapt: Option<&Adaptation<N>>,
    ) -> Result<Estimate<N>, ControlError>;

    /// Frobenius norms of the weight blocks `[M̂, Ĉ, Ĝ]`, for a learning compensation.
    fn weight_norms(&self) -> Option<[f64; 3]>;

    /// For a learning compensation, a copy with its current weights and adaptation off (to
    /// replay a run with the learnt weights frozen: a network that learnt keeps most of its
    /// gain, one that only tracked does not). `None` for a fixed model.
    fn frozen(&self) -> Option<Self>
    where
        Self: Sized,
    {
        None
    }
}
