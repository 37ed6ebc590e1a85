//! Soft start: the reference the law tracks begins on the robot and blends into `q_d`.
//!
//! A robot that starts off its trajectory (the paper's start is 0.18 m from `x_d(0)`, at rest
//! while `ẋ_d(0) ≠ 0`) has `z(0) ≠ 0`, and the SEA laws answer with a burst of effort whose
//! size grows with the command filter's bandwidth. With a blend of duration `T_b`, the law
//! tracks `q_r = q_d + s(t/T_b) (e₀ + ė₀ t)` with `e₀ = q(0) − q_d(0)`, `ė₀ = q̇(0) − q̇_d(0)`
//! and the septic `s(τ) = 1 − 35τ⁴ + 84τ⁵ − 70τ⁶ + 20τ⁷` (`s(0) = 1`, `s(1) = 0`, first to
//! third derivatives zero at both ends): `q_r(0) = q(0)`, `q̇_r(0) = q̇(0)`, so `z(0) = 0`, and
//! `q_r = q_d` from `T_b` on ([`docs/math.md`](crate::math) §3.5). The third derivative matters because the
//! virtual control contains `q̈_r` (through `Ȧ`): with a continuous jerk its rate is
//! continuous, and a command filter that feeds forward its input's acceleration sees no
//! impulse when the blend ends.

use nalgebra::SVector;

use crate::signals::{Measurement, Reference};

/// The blend's state: its duration, the start offsets once known, and the time elapsed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StartBlend<const N: usize> {
    duration: f64,
    start: Option<(SVector<f64, N>, SVector<f64, N>)>,
    elapsed: f64,
}

/// `s(τ)`, `ṡ`, `s̈` of the septic blend at `t` for duration `d` (derivatives in time):
/// `ds/dτ = −140 τ³(1 − τ)³`, `d²s/dτ² = −420 τ²(1 − τ)²(1 − 2τ)`.
fn septic(t: f64, d: f64) -> (f64, f64, f64) {
    if t >= d {
        return (0.0, 0.0, 0.0);
    }
    let u = t / d;
    let (u2, w) = (u * u, 1.0 - u);
    let s = 1.0 - u2 * u2 * (35.0 - 84.0 * u + 70.0 * u2 - 20.0 * u2 * u);
    let ds = -140.0 * u2 * u * w * w * w / d;
    let dds = -420.0 * u2 * w * w * (1.0 - 2.0 * u) / (d * d);
    (s, ds, dds)
}

impl<const N: usize> StartBlend<N> {
    /// A blend over `duration` s (> 0, checked by the caller).
    pub fn new(duration: f64) -> Self {
        Self {
            duration,
            start: None,
            elapsed: 0.0,
        }
    }

    /// The reference the law tracks at this sample, and the blend after a step of `dt`. The
    /// first call fixes the start offsets from `m` and `r`.
    pub fn shape(&self, m: &Measurement<N>, r: &Reference<N>, dt: f64) -> (Reference<N>, Self) {
        let mut next = *self;
        let shaped = next.advance(m, r, dt);
        (shaped, next)
    }

    /// [`StartBlend::shape`] in place: the reference to track, this blend stepped by `dt`.
    /// Once the blend is over that is `r` itself (the offset's share `s(t)` and its rates are 0
    /// from `t = d` on, so the shaped terms add nothing).
    pub(crate) fn advance(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Reference<N> {
        let t = self.elapsed;
        self.elapsed = t + dt;
        if t >= self.duration {
            return *r;
        }
        let (e0, ed0) = *self.start.get_or_insert((m.x - r.x, m.x_dot - r.x_dot));
        let (s, ds, dds) = septic(t, self.duration);
        let p = e0 + ed0 * t;
        Reference {
            x: r.x + p * s,
            x_dot: r.x_dot + p * ds + ed0 * s,
            x_ddot: r.x_ddot + p * dds + ed0 * (2.0 * ds),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The blend's derivatives against central differences, its end conditions, and a
    /// third derivative that vanishes at both ends (the jerk of `q_r` is continuous).
    #[test]
    fn septic_derivatives_and_ends() {
        let d = 1.5;
        assert_eq!(septic(0.0, d), (1.0, 0.0, 0.0));
        assert_eq!(septic(d, d), (0.0, 0.0, 0.0));
        let h = 1e-5;
        for t in [0.1, 0.5, 0.75, 1.2, 1.4] {
            let (_, ds, dds) = septic(t, d);
            let fd = (septic(t + h, d).0 - septic(t - h, d).0) / (2.0 * h);
            let fdd = (septic(t + h, d).1 - septic(t - h, d).1) / (2.0 * h);
            assert!((ds - fd).abs() < 1e-8, "ṡ at {t}");
            assert!((dds - fdd).abs() < 1e-6, "s̈ at {t}");
        }
        // A quintic's jerk would be ∓60/d³ ≈ 17.8 s⁻³ at the ends.
        let jerk = |t: f64| (septic(t + h, d).2 - septic(t - h, d).2) / (2.0 * h);
        assert!(jerk(0.0).abs() < 1e-2 && jerk(d).abs() < 1e-2);
        assert!(jerk(0.3).abs() > 1.0, "the check can fail");
    }

    /// The shaped reference starts on the robot and is `q_d` after the blend.
    #[test]
    fn starts_on_the_robot_and_ends_on_the_reference() {
        let m = Measurement {
            x: SVector::from([0.85, 0.1]),
            x_dot: SVector::zeros(),
            actuator: None,
            force: SVector::zeros(),
        };
        let r = |t: f64| Reference {
            x: SVector::from([t.cos(), 0.2 * t]),
            x_dot: SVector::from([-t.sin(), 0.2]),
            x_ddot: SVector::from([-t.cos(), 0.0]),
        };
        let blend = StartBlend::<2>::new(1.0);
        let (first, mut b) = blend.shape(&m, &r(0.0), 1e-3);
        assert!((first.x - m.x).norm() < 1e-15 && (first.x_dot - m.x_dot).norm() < 1e-15);
        let mut last = first;
        for k in 1..=1100 {
            let (shaped, next) = b.shape(&m, &r(k as f64 * 1e-3), 1e-3);
            // Shaped while the blend lasts, the reference itself once it is over.
            match k {
                ..=990 => assert_ne!(shaped, r(k as f64 * 1e-3), "step {k}"),
                1010.. => assert_eq!(shaped, r(k as f64 * 1e-3), "step {k}"),
                _ => {}
            }
            last = shaped;
            b = next;
        }
        assert_eq!(last, r(1.1));
    }
}
