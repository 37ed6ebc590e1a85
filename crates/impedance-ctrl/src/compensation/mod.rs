//! Link compensation: the estimate `h = M Ȧ + C A + G` that a law feeds forward.
//!
//! The model-based laws compute it from a model ([`ModelCompensation`]); the NN laws learn it
//! ([`NnCompensation`], the paper's (16)–(17)). [`JointSpace`] runs either in the arm's joint
//! coordinates for a law in task coordinates. The law itself is one type,
//! [`crate::ImpedanceController`], generic over this trait.
//!
//! A compensation is split as Pinocchio splits a model from its data: the compensation holds
//! what persists (a model, or a network and its weights), its [`LinkCompensation::Scratch`]
//! the buffers one evaluation fills. [`LinkCompensation::estimate`] changes only the scratch;
//! the weight update of a learning compensation is a separate call,
//! [`LinkCompensation::adapt`], which the controller makes only once the rest of the step has
//! succeeded (so an error leaves the weights as they were). Where the adaptation signal is
//! known before the estimate, [`LinkCompensation::estimate_staged`] computes the update with
//! the estimate, into the scratch, and [`LinkCompensation::adapt`] then only applies it.

mod joint_space;
mod model;
mod nn;

pub use joint_space::{JointSpace, JointSpaceScratch};
pub use model::{ModelCompensation, ModelTerms};
pub use nn::{NnCompensation, NnConfig, NnCoordinates, NnInputScale, NnScratch};

use nalgebra::{SMatrix, SVector};

use crate::ControlError;

/// The signals a compensation is evaluated at: `Z = [q, q̇, A, Ȧ]` of the paper, in the
/// compensation's own link coordinates (task space for the paper's law, `x` and `ẋ`; the
/// joints inside a [`JointSpace`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompensationInput<const N: usize> {
    /// Link coordinates `q`.
    pub q: SVector<f64, N>,
    /// Link rates `q̇`.
    pub q_dot: SVector<f64, N>,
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
    /// The buffers one evaluation fills (and the adaptation step reads).
    type Scratch: Clone + core::fmt::Debug;

    /// Fresh scratch for this compensation (allocates; made once, outside the loop). A
    /// scratch serves the compensation that made it (or the one that last filled it).
    fn scratch(&self) -> Self::Scratch;

    /// The estimate at `input`. Changes nothing but `scratch`, which then holds what
    /// [`LinkCompensation::adapt`] needs to adapt at this point.
    fn estimate(
        &self,
        input: &CompensationInput<N>,
        scratch: &mut Self::Scratch,
    ) -> Result<Estimate<N>, ControlError>;

    /// [`LinkCompensation::estimate`], and the adaptation step `adaptation` at `input`
    /// (the paper's (17)) computed and held in `scratch` ("staged"), for a caller that knows
    /// the signal before the estimate: [`LinkCompensation::adapt`] with the same request then
    /// applies it, and the result is that of `estimate` then `adapt`, bit for bit. Changes
    /// nothing but `scratch`. The default (a fixed model, nothing to adapt) is `estimate`.
    fn estimate_staged(
        &self,
        input: &CompensationInput<N>,
        adaptation: &Adaptation<N>,
        scratch: &mut Self::Scratch,
    ) -> Result<Estimate<N>, ControlError> {
        let _ = adaptation;
        self.estimate(input, scratch)
    }

    /// One adaptation step (the paper's (17)) at the point of the last
    /// [`LinkCompensation::estimate`] (or [`LinkCompensation::estimate_staged`]) into
    /// `scratch`; if that staged this very step, it is applied as staged. A fixed model has
    /// nothing to adapt (the default). Fails without changing anything.
    fn adapt(
        &mut self,
        adaptation: &Adaptation<N>,
        scratch: &mut Self::Scratch,
    ) -> Result<(), ControlError> {
        let _ = (adaptation, scratch);
        Ok(())
    }

    /// The learning hooks, for a compensation that learns (`None`, the default, for a fixed
    /// model).
    fn learning(&self) -> Option<&dyn Learning> {
        None
    }

    /// Mutable access to the learning hooks (e.g. to freeze the weights).
    fn learning_mut(&mut self) -> Option<&mut dyn Learning> {
        None
    }

    /// The link's model, for a compensation built on one (`None`, the default, for one
    /// that has none, such as a network): the estimation stage's model observer runs on it
    /// ([`crate::estimation::VelocitySource::Model`]).
    fn link_model(&self) -> Option<&dyn sea_dynamics::LinkDynamics<N>> {
        None
    }
}

/// What only a learning compensation has: weights whose size can be read and whose adaptation
/// can be switched off. Nothing here runs in the control step unless asked for.
pub trait Learning {
    /// Frobenius norms `‖W_M‖_F, ‖W_C‖_F, ‖W_G‖_F` of the weight blocks `[M̂, Ĉ, Ĝ]`, computed
    /// on demand (one pass over the weights).
    fn weight_norms(&self) -> [f64; 3];

    /// Whether [`LinkCompensation::adapt`] changes the weights.
    fn adapting(&self) -> bool;

    /// Switches adaptation on or off (off: replay learnt weights frozen; a network that learnt
    /// keeps most of its gain, one that only tracked does not).
    fn set_adapting(&mut self, on: bool);
}

/// A copy of `compensation` with adaptation off, for a learning compensation; `None` for a
/// fixed model.
pub fn frozen<L: LinkCompensation<N> + Clone, const N: usize>(compensation: &L) -> Option<L> {
    let mut copy = compensation.clone();
    copy.learning_mut()?.set_adapting(false);
    Some(copy)
}
