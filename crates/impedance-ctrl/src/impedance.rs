//! The impedance reference: target `D_d ė + K_d e = −τ_f`, and the force-rate estimate.
//!
//! `z = ė + T e − τ_rl` with `T = D_d⁻¹ K_d` and `τ_rl = −D_d⁻¹ τ_f` gives
//! `D_d z = D_d ė + K_d e + τ_f`: driving `z` to zero realises the target impedance
//! ([`docs/math.md`](crate::math) §2).

use nalgebra::{SMatrix, SVector};
use sea_dynamics::math::exp_m1;

/// The target impedance `D_d ė + K_d e = −τ_f` and the matrices derived from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpedanceTarget<const N: usize> {
    /// Desired stiffness `K_d` (SPD).
    pub stiffness: SMatrix<f64, N, N>,
    /// Desired damping `D_d` (SPD).
    pub damping: SMatrix<f64, N, N>,
    /// `T = D_d⁻¹ K_d`.
    pub t: SMatrix<f64, N, N>,
    /// `D_d⁻¹`.
    pub damping_inv: SMatrix<f64, N, N>,
}

impl<const N: usize> ImpedanceTarget<N> {
    /// The target with stiffness `K_d` and damping `D_d` (both SPD, checked by the caller).
    pub fn new(stiffness: SMatrix<f64, N, N>, damping: SMatrix<f64, N, N>) -> Option<Self> {
        let damping_inv = damping.try_inverse()?;
        Some(Self {
            stiffness,
            damping,
            t: damping_inv * stiffness,
            damping_inv,
        })
    }

    /// `τ_rl = −D_d⁻¹ τ_f`.
    pub fn tau_rl(&self, force: &SVector<f64, N>) -> SVector<f64, N> {
        -(self.damping_inv * force)
    }

    /// The impedance residual `D_d ė + K_d e + τ_f` (zero when the target holds).
    pub fn residual(
        &self,
        e: &SVector<f64, N>,
        ed: &SVector<f64, N>,
        force: &SVector<f64, N>,
    ) -> SVector<f64, N> {
        self.damping * ed + self.stiffness * e + force
    }

    /// The pole of the contact direction, `(K_d + k_w) / D_d` (rad/s), for a wall of stiffness
    /// `k_w` along a principal direction of isotropic gains: the speed at which the closed loop
    /// must settle the penetration ([`docs/math.md`](crate::math) §3).
    pub fn contact_pole(&self, wall_stiffness: f64) -> f64 {
        let kd = self.stiffness.diagonal().max();
        let dd = self.damping.diagonal().min();
        (kd + wall_stiffness) / dd
    }
}

/// Filtered derivative of the measured force, `τ̇_f ≈ s / (τ_c s + 1) · τ_f`.
///
/// Discrete form (exact for a force held over each sample): a low-pass state `w` with
/// `w_{k+1} = w_k + (1 − e^{−dt/τ_c}) (τ_f,k − w_k)` and the estimate `(τ_f,k − w_k) / τ_c`.
/// A larger `τ_c` gives a slower, smoother estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceRate<const N: usize> {
    time_constant: f64,
    lowpass: Option<SVector<f64, N>>,
    /// The last call's `dt` and its gain `1 − e^{−dt/τ_c}`: a controller's period rarely
    /// changes, so the exponential is taken once, not at every sample.
    gain: Option<(f64, f64)>,
}

impl<const N: usize> ForceRate<N> {
    /// A filter with time constant `τ_c > 0` (checked by the caller).
    pub fn new(time_constant: f64) -> Self {
        Self {
            time_constant,
            lowpass: None,
            gain: None,
        }
    }

    /// The rate estimate for force `f` held over the coming `dt`, and the filter state after
    /// it (to be committed by the caller). The first call starts the low-pass at `f`
    /// (estimate 0).
    pub fn estimate(&self, f: &SVector<f64, N>, dt: f64) -> (SVector<f64, N>, Self) {
        let w = self.lowpass.unwrap_or(*f);
        let rate = (f - w) / self.time_constant;
        let alpha = match self.gain {
            Some((last, alpha)) if last == dt => alpha,
            _ => -exp_m1(-dt / self.time_constant),
        };
        let next = Self {
            time_constant: self.time_constant,
            lowpass: Some(w + (f - w) * alpha),
            gain: Some((dt, alpha)),
        };
        (rate, next)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    /// The cached gain is the one of the call's own `dt`: with the period changing between
    /// calls, the estimates are bit for bit the recursion of the type's docs written out, an
    /// exponential per sample.
    #[test]
    fn force_rate_follows_a_changing_period() {
        let tau = 0.2;
        let mut filter = ForceRate::<2>::new(tau);
        let mut w: Option<Vector2<f64>> = None;
        for (k, dt) in [1e-3, 1e-3, 2e-3, 2e-3, 1e-3, 5e-4].into_iter().enumerate() {
            let f = Vector2::new((k as f64).sin(), 0.3 * k as f64);
            let (rate, next) = filter.estimate(&f, dt);
            filter = next;
            let lowpass = w.unwrap_or(f);
            assert_eq!(rate, (f - lowpass) / tau, "sample {k}");
            w = Some(lowpass + (f - lowpass) * -exp_m1(-dt / tau));
            assert_eq!(filter.lowpass, w, "sample {k}");
        }
    }
}
