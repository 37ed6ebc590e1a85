//! An actuator that saturates and slews: what the plant receives of a command.

use nalgebra::SVector;

/// Per-axis limits of the actuator, in command units (N for a task force, N·m for a motor
/// torque); infinite = none.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorLimits<const N: usize> {
    /// `τ_max`: `|u_i| ≤ τ_max,i`.
    pub limit: SVector<f64, N>,
    /// The slew rate `ρ` (per s): `|u_i(t_k) − u_i(t_{k−1})| ≤ ρ_i Δ`.
    pub slew: SVector<f64, N>,
}

impl<const N: usize> ActuatorLimits<N> {
    /// No limit.
    pub fn none() -> Self {
        Self {
            limit: SVector::repeat(f64::INFINITY),
            slew: SVector::repeat(f64::INFINITY),
        }
    }

    /// Whether every limit is infinite.
    pub fn is_none(&self) -> bool {
        self.limit
            .iter()
            .chain(self.slew.iter())
            .all(|v| v.is_infinite())
    }
}

/// What the actuator did with one command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuated<const N: usize> {
    /// The input the plant receives, held over the period.
    pub applied: SVector<f64, N>,
    /// Whether an axis was held at `τ_max` (the request was beyond it).
    pub saturated: bool,
    /// Whether an axis was held back by the slew rate.
    pub slew_limited: bool,
}

/// The actuator: the held input follows the request `c_k` as
/// `u_k = clamp(clamp(c_k, u_{k−1} − ρΔ, u_{k−1} + ρΔ), −τ_max, τ_max)` per axis, from
/// `u_{−1} = 0` (a motor at rest before the first command). The slew bound acts on the held
/// samples (a zero-order-hold drive), not within a period.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator<const N: usize> {
    limits: ActuatorLimits<N>,
    period: f64,
    last: SVector<f64, N>,
}

impl<const N: usize> Actuator<N> {
    /// An actuator with `limits`, commanded every `period` (s).
    pub fn new(limits: ActuatorLimits<N>, period: f64) -> Self {
        Self {
            limits,
            period,
            last: SVector::zeros(),
        }
    }

    /// The input realised for the request `command`.
    pub fn apply(&mut self, command: &SVector<f64, N>) -> Actuated<N> {
        let mut out = Actuated {
            applied: *command,
            saturated: false,
            slew_limited: false,
        };
        for i in 0..N {
            let step = self.limits.slew[i] * self.period;
            let last = self.last[i];
            let slewed = command[i].clamp(last - step, last + step);
            let limit = self.limits.limit[i];
            let u = slewed.clamp(-limit, limit);
            out.slew_limited |= slewed != command[i];
            out.saturated |= u != slewed;
            out.applied[i] = u;
        }
        self.last = out.applied;
        out
    }
}
