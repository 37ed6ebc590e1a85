//! Contact-onset gain schedule of the consistent laws' link gain `K_1`.
//!
//! At contact onset the virtual control `ϑ_d = q + K_p⁻¹(h + τ_f − K_1 z)` reacts to the
//! measured force through `z = ė + T e + D_d⁻¹ τ_f` with the gain `(I − K_1 D_d⁻¹) τ_f`: on a
//! stiff wall and a soft spring it asks the actuator to travel `(K_1 D_d⁻¹ − I) k_w δ / K_p`
//! per metre of penetration `δ`, far more than a bounded actuator can deliver in the first
//! milliseconds. The schedule lowers `K_1` to `K_1,o` when the force first exceeds a threshold
//! and brings it back along a smooth step over `T_r`:
//!
//! ```text
//! K_1(t) = K_1,o + (K_1 − K_1,o) s((t − t_o)/T_r),   s(x) = 3x² − 2x³ on [0, 1]
//! ```
//!
//! with `t_o` the onset (the first sample with `‖τ_f‖ > f_th` after one without). `K_1,o = D_d`
//! cancels the force term of `ϑ_d` at onset. The Lyapunov bound of [`docs/math.md`](crate::math) §3.2 holds
//! for every `K_1(t)` on the segment between `K_1,o` and `K_1` when it holds at both ends (the
//! matrix inverse is operator-convex, `λ_min` concave), which
//! [`crate::ControllerConfig::validate`] checks; `V` itself does not contain `K_1`, so a
//! time-varying gain adds no term to `V̇` ([`docs/math.md`](crate::math) §3.5).

use nalgebra::{SMatrix, SVector};

/// A validated contact-onset schedule ([`crate::ContactOnsetConfig`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactOnset<const N: usize> {
    /// `K_1,o`, the link gain at onset (SPD).
    pub k1: SMatrix<f64, N, N>,
    /// `T_r`, the time over which `K_1` returns to its nominal value (s, > 0).
    pub recovery: f64,
    /// `f_th`, the force norm above which the robot counts as in contact (N, ≥ 0).
    pub force_threshold: f64,
}

impl<const N: usize> ContactOnset<N> {
    /// The time in contact at this sample, from the previous sample's value: `None` out of
    /// contact, `0` at onset, then growing by `dt`.
    pub fn clock(&self, force: &SVector<f64, N>, previous: Option<f64>, dt: f64) -> Option<f64> {
        (force.norm() > self.force_threshold).then(|| previous.map_or(0.0, |t| t + dt))
    }

    /// `K_1(t)` for the time in contact `clock` and the nominal gain `k1`: `k1` out of contact
    /// and from `T_r` after onset on.
    pub fn gain(&self, k1: &SMatrix<f64, N, N>, clock: Option<f64>) -> SMatrix<f64, N, N> {
        match clock {
            None => *k1,
            Some(t) => {
                let x = (t / self.recovery).clamp(0.0, 1.0);
                let s = x * x * (3.0 - 2.0 * x);
                self.k1 + (k1 - self.k1) * s
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn schedule() -> ContactOnset<2> {
        ContactOnset {
            k1: SMatrix::identity() * 6.0,
            recovery: 0.05,
            force_threshold: 0.5,
        }
    }

    /// The clock starts at the first sample above the threshold and stops below it.
    #[test]
    fn clock_counts_time_in_contact() {
        let s = schedule();
        let (free, touching) = (SVector::from([0.0, 0.4]), SVector::from([0.0, 0.6]));
        assert_eq!(s.clock(&free, Some(1.0), 1e-3), None);
        assert_eq!(s.clock(&touching, None, 1e-3), Some(0.0));
        assert_eq!(s.clock(&touching, Some(0.01), 1e-3), Some(0.011));
    }

    /// `K_1,o` at onset, the nominal gain out of contact and after `T_r`, the midpoint of the
    /// smooth step half way, and monotone in between.
    #[test]
    fn gain_returns_smoothly_to_nominal() {
        let s = schedule();
        let k1 = SMatrix::<f64, 2, 2>::identity() * 80.0;
        assert_eq!(s.gain(&k1, None), k1);
        assert_eq!(s.gain(&k1, Some(0.0)), s.k1);
        assert_eq!(s.gain(&k1, Some(0.05)), k1);
        assert_eq!(s.gain(&k1, Some(1.0)), k1);
        assert!((s.gain(&k1, Some(0.025))[(0, 0)] - 43.0).abs() < 1e-12);
        let mut last = 0.0;
        for k in 0..=50 {
            let g = s.gain(&k1, Some(k as f64 * 1e-3))[(1, 1)];
            assert!(g >= last);
            last = g;
        }
    }
}
