//! Levant's robust exact differentiator, first order ([`docs/math.md`](crate::math) §6.1).
//!
//! For a signal whose second derivative is bounded, `|ÿ| ≤ L`, the super-twisting
//! differentiator (Levant 1998; the form of Levant 2003 with `λ_1 = 1.5`, `λ_0 = 1.1`)
//!
//! ```text
//! ż_0 = −λ_1 L^{1/2} |z_0 − y|^{1/2} sgn(z_0 − y) + z_1,     ż_1 = −λ_0 L sgn(z_0 − y)
//! ```
//!
//! reaches `z_0 = y`, `z_1 = ẏ` in finite time without noise; with a measurement error `ε`
//! its velocity error is of order `(L ε)^{1/2}`, and the explicit Euler step used here adds a
//! chattering of order `L dt`. It is nonlinear: it has no transfer function and no fixed lag.
//! The output is the state after the Euler step that takes in the sample `y_k`.

use nalgebra::SVector;
use sea_dynamics::math::sqrt;

use super::ValueAndRate;
use super::error::{EstimationError, finite, period, positive};

/// `λ_1` of the first-order differentiator (Levant 2003).
const LAMBDA_1: f64 = 1.5;
/// `λ_0` of the first-order differentiator (Levant 2003).
const LAMBDA_0: f64 = 1.1;

/// Levant's first-order robust exact differentiator, per axis, for `|ÿ| ≤ L`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Levant<const N: usize> {
    lipschitz: f64,
    /// `(z_0, z_1)` after the last sample; `None` before the first.
    state: Option<(SVector<f64, N>, SVector<f64, N>)>,
}

impl<const N: usize> Levant<N> {
    /// A differentiator for signals with `|ÿ| ≤ L` (`L > 0`), not yet started.
    pub fn new(lipschitz: f64) -> Result<Self, EstimationError> {
        positive(lipschitz, "lipschitz", "must be finite and > 0")?;
        Ok(Self {
            lipschitz,
            state: None,
        })
    }

    /// The estimates `(y, ẏ)` after the sample `y` taken `dt` after the previous one, and the
    /// differentiator after it (to be committed by the caller). The first sample starts it on
    /// `y` at rest.
    pub fn update(
        &self,
        y: &SVector<f64, N>,
        dt: f64,
    ) -> Result<(ValueAndRate<N>, Self), EstimationError> {
        finite(y, "signal")?;
        period(dt)?;
        let (z0, z1) = match self.state {
            None => (*y, SVector::zeros()),
            Some((z0, z1)) => {
                let l = self.lipschitz;
                let s = z0 - y;
                let z0_rate = s.zip_map(&z1, |si, z1i| {
                    -LAMBDA_1 * sqrt(l) * sqrt(si.abs()) * sgn(si) + z1i
                });
                let z1_rate = s.map(|si| -LAMBDA_0 * l * sgn(si));
                (z0 + z0_rate * dt, z1 + z1_rate * dt)
            }
        };
        if !(z0.iter().chain(z1.iter()).all(|v| v.is_finite())) {
            return Err(EstimationError::NonFiniteOutput { field: "levant" });
        }
        Ok((
            (z0, z1),
            Self {
                lipschitz: self.lipschitz,
                state: Some((z0, z1)),
            },
        ))
    }
}

/// `sgn(x)` with `sgn(0) = 0`.
fn sgn(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x.signum() }
}
