//! Force-sensor bias tare over a start-up window in free space ([`docs/math.md`](crate::math) §6.2).
//!
//! A force sensor reads `τ_f + b + n` with a constant bias `b` and zero-mean noise `n`. While
//! the robot is known to be in free space (`τ_f = 0`) the mean of the readings estimates `b`:
//! over the first `T_w` seconds (`K = max(1, round(T_w/dt))` samples, `dt` the sample
//! period) the tare takes
//! `b̂ = (1/K) Σ_k f_k`, with error `(1/K) Σ n_k`, of RMS `σ/√K` for white noise of RMS `σ`
//! (0.1 N over 500 samples: 4.5 mN). During the window it subtracts the running mean of the
//! readings so far (the best estimate at that time); from the end of the window on it
//! subtracts the frozen `b̂`. A contact during the window corrupts `b̂`: the caller must
//! choose `T_w` shorter than the time to the first contact (the paper run reaches the wall
//! after about 2 s).

use nalgebra::SVector;
use sea_dynamics::math::round;

use super::error::{EstimationError, finite, period};

/// The bias tare of a force sensor: a mean over the first `window` seconds, then frozen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiasTare<const N: usize> {
    window: f64,
    sum: SVector<f64, N>,
    samples: u64,
    frozen: Option<SVector<f64, N>>,
}

impl<const N: usize> BiasTare<N> {
    /// A tare over the first `window ≥ 0` seconds (`0`: the first sample alone).
    pub fn new(window: f64) -> Result<Self, EstimationError> {
        if !(window.is_finite() && window >= 0.0) {
            return Err(EstimationError::Config {
                field: "tare.window",
                rule: "must be finite and >= 0 s",
            });
        }
        Ok(Self {
            window,
            sum: SVector::zeros(),
            samples: 0,
            frozen: None,
        })
    }

    /// The bias estimate so far: frozen after the window, the running mean during it, `None`
    /// before the first sample.
    pub fn bias(&self) -> Option<SVector<f64, N>> {
        self.frozen
            .or_else(|| (self.samples > 0).then(|| self.sum / self.samples as f64))
    }

    /// The reading `f` (taken `dt` after the previous one) less the bias estimate that
    /// includes it, and the tare after it (to be committed by the caller).
    pub fn update(
        &self,
        f: &SVector<f64, N>,
        dt: f64,
    ) -> Result<(SVector<f64, N>, Self), EstimationError> {
        finite(f, "force")?;
        period(dt)?;
        let mut next = *self;
        if next.frozen.is_none() {
            next.sum += f;
            next.samples += 1;
            if next.samples >= window_samples(self.window, dt) {
                next.frozen = next.bias();
            }
        }
        let bias = next.bias().unwrap_or_else(SVector::zeros);
        Ok((f - bias, next))
    }
}

/// `K = max(1, round(T_w/dt))`, saturating for absurd ratios.
fn window_samples(window: f64, dt: f64) -> u64 {
    // `as` saturates: a window of more than 2⁶⁴ samples never freezes.
    (round(window / dt) as u64).max(1)
}
