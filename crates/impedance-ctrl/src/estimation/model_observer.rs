//! The link observer driven by the link's model ([`docs/math.md`](crate::math) §6.1).
//!
//! The α-β observer ([`super::AlphaBeta`]) predicts a constant velocity over each sample, so
//! it lags whatever the link's acceleration does and must be fast to follow it, passing the
//! encoders' noise. This one predicts with the acceleration the link's model gives for the
//! forces on it,
//!
//! ```text
//! a_j = M(x_{k−1})⁻¹ (f_j − C(x_{k−1}, v̂) v̂ − G(x_{k−1})),   j = k − 1, k,
//! x⁻  = x̂ + v̂ dt + (a_{k−1}/3 + a_k/6) dt²,      v⁻ = v̂ + ½ (a_{k−1} + a_k) dt
//! ```
//!
//! (exact for a force that changes linearly over the sample, the model's terms held), where
//! the model is evaluated at the last measured position (an encoder's quantisation changes
//! `M, C, G` by nothing that matters, and a bad estimate cannot carry the observer into a
//! configuration the model refuses, where it would stay) and `f` is the net force on the
//! link at a sample, its actuators' less the contact force
//! (for an SEA the spring's, `K_p(ϑ − x)`, read from the two encoders, less the tared force
//! sensor; [`LinkDrive`]), and corrects with the α-β gains `g = [1 − θ², (1 − θ)²]`,
//! `θ = e^{−ω dt}`:
//!
//! ```text
//! r = x_k − x⁻,      x̂ = x⁻ + g_0 r,      v̂ = v⁻ + (g_1/dt) r.
//! ```
//!
//! The estimation error obeys the α-β observer's error dynamics (both poles at `θ`), driven
//! by the model's acceleration error `δ = ẍ − a` instead of the signal's whole acceleration.
//! A right model leaves no lag at any bandwidth, so `ω` can be low enough to reject the
//! encoders' noise; a constant `δ` leaves the velocity `δ dt (g_0/g_1 − ½) ≈ 2δ/ω` behind
//! the true one (the α-β observer's lag under a constant acceleration; tested).

use nalgebra::SVector;
use sea_dynamics::LinkDynamics;

use super::ValueAndRate;
use super::error::{EstimationError, finite, period};
use super::observer::AlphaBeta;

/// What the model observer needs at one sample besides the measured position: the link's
/// dynamics and the force its actuators exert on it.
#[derive(Clone, Copy)]
pub struct LinkDrive<'a, const N: usize> {
    /// The link's dynamics `M, C, G` in the coordinates of the measured position (task space
    /// for the laws).
    pub model: &'a dyn LinkDynamics<N>,
    /// The actuators' force on the link at this sample, in the same coordinates (an SEA's
    /// spring: `K_p(ϑ − x)`, or `J⁻ᵀK_p(ϑ − q_j)` for one SEA per joint).
    pub actuation: SVector<f64, N>,
}

impl<const N: usize> core::fmt::Debug for LinkDrive<'_, N> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("LinkDrive")
            .field("actuation", &self.actuation)
            .finish_non_exhaustive()
    }
}

/// The model-driven link observer of bandwidth `ω` (module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelObserver<const N: usize> {
    gains: AlphaBeta<N>,
    /// `(x̂, v̂, x, f)` after the last sample, `x` and `f` that sample's measured position
    /// and net force; `None` before the first.
    state: Option<[SVector<f64, N>; 4]>,
}

impl<const N: usize> ModelObserver<N> {
    /// An observer of bandwidth `ω > 0` (rad/s), not yet started.
    pub fn new(bandwidth: f64) -> Result<Self, EstimationError> {
        Ok(Self {
            gains: AlphaBeta::new(bandwidth)?,
            state: None,
        })
    }

    /// The bandwidth `ω` (rad/s).
    pub fn bandwidth(&self) -> f64 {
        self.gains.bandwidth()
    }

    /// Takes in the measured position `x` and the net force `force` on the link (actuators'
    /// less contact) at this sample, `dt` after the previous one, and returns `(x̂, v̂)` and
    /// the observer after the sample. The first sample starts it at rest on `x`. Errors (the
    /// observer unchanged): a non-finite input or `dt`, the model's refusal of the state, an
    /// inertia that is not positive definite, a non-finite estimate.
    pub fn update<D: LinkDynamics<N> + ?Sized>(
        &self,
        model: &D,
        x: &SVector<f64, N>,
        force: &SVector<f64, N>,
        dt: f64,
    ) -> Result<(ValueAndRate<N>, Self), EstimationError> {
        period(dt)?;
        finite(x, "position")?;
        finite(force, "link force")?;
        let (xh, vh) = match self.state {
            None => (*x, SVector::zeros()),
            Some([xh, vh, last_x, last]) => {
                let terms = model.dynamics(&last_x, &vh)?;
                let inertia = terms
                    .inertia
                    .cholesky()
                    .ok_or(EstimationError::LinkModelInertia)?;
                let mean =
                    inertia.solve(&(0.5 * (last + force) - terms.coriolis * vh - terms.gravity));
                let change = inertia.solve(&(force - last));
                let xp = xh + vh * dt + (mean * 0.5 - change / 12.0) * (dt * dt);
                let vp = vh + mean * dt;
                let [g0, g1] = self.gains.gains(dt);
                let r = x - xp;
                (xp + r * g0, vp + r * (g1 / dt))
            }
        };
        if !xh.iter().chain(vh.iter()).all(|v| v.is_finite()) {
            return Err(EstimationError::NonFiniteOutput { field: "velocity" });
        }
        Ok((
            (xh, vh),
            Self {
                state: Some([xh, vh, *x, *force]),
                ..*self
            },
        ))
    }
}
