//! Where an estimator plugs in between the raw samples and the law's measurement, for a rig
//! whose controller receives positions only (`velocities = "estimated"`), and the baseline
//! estimator a lab starts with.

use nalgebra::SVector;

/// The raw samples of one control period: positions only, and the force as the sensor
/// reports it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RawSample<const N: usize> {
    /// The link-side encoders: joint angles `q_j` (rad).
    pub joints: SVector<f64, N>,
    /// The motor-side encoders: `ϑ` (task-level metres, or joint radians); `None` without SEA.
    pub actuator: Option<SVector<f64, N>>,
    /// The force sensor's reading (N).
    pub force: SVector<f64, N>,
}

/// What an estimator gives the law: every rate, and the force it should act on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate<const N: usize> {
    /// `q̇_j` (rad/s).
    pub joint_rates: SVector<f64, N>,
    /// `ϑ̇`, where there is an actuator.
    pub actuator_rates: Option<SVector<f64, N>>,
    /// The force (N).
    pub force: SVector<f64, N>,
}

/// A velocity (and force) estimator: one call per control sample, in order, allocation-free.
pub trait Estimator<const N: usize>: Send {
    /// The estimate at this sample from its raw samples, `period` after the previous one.
    fn estimate(&mut self, raw: &RawSample<N>, period: f64) -> Estimate<N>;

    /// Forgets every past sample (the next one is treated as the first, at rest).
    fn reset(&mut self);
}

/// The baseline a lab starts with, not the answer: the backward difference
/// `q̇_k ≈ (q_k − q_{k−1})/Δ` of each position (zero at the first sample, the robot starting at
/// rest) and the force passed through as read. On a quantised encoder its noise is one count
/// per period (`δ/Δ`, 0.05 rad/s for 2¹⁷ counts at 1 kHz), and it lags by half a period.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BackwardDifference<const N: usize> {
    last: Option<RawSample<N>>,
}

impl<const N: usize> Estimator<N> for BackwardDifference<N> {
    fn estimate(&mut self, raw: &RawSample<N>, period: f64) -> Estimate<N> {
        let rate = |now: &SVector<f64, N>, before: Option<&SVector<f64, N>>| {
            before.map_or_else(SVector::zeros, |b| (now - b) / period)
        };
        let last = self.last.replace(*raw);
        Estimate {
            joint_rates: rate(&raw.joints, last.as_ref().map(|l| &l.joints)),
            actuator_rates: raw
                .actuator
                .map(|a| rate(&a, last.as_ref().and_then(|l| l.actuator.as_ref()))),
            force: raw.force,
        }
    }

    fn reset(&mut self) {
        self.last = None;
    }
}
