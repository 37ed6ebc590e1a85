//! The second-order command filter that produces `ϑ_d, ϑ̇_d, ϑ̈_d` from the raw virtual control.
//!
//! Continuous form, per axis: `p̈ = ω_n² (u − p) − 2 ζ ω_n ṗ` (unit DC gain), as in
//! command-filtered backstepping. It is discretised exactly for an input `u` held over each
//! sample (zero-order hold), so it is stable for any `ω_n dt`.
//!
//! At step `k` the law uses `ϑ_d = p_k`, `ϑ̇_d = ṗ_k` and, for `ϑ̈_d`, the *interval-mean*
//! acceleration `(ṗ_{k+1} − ṗ_k) / dt` over the coming hold interval, which is causal because
//! `ṗ_{k+1}` follows from the current input. Feeding forward the instantaneous `p̈_k` instead
//! destabilises fast filters at 1 kHz (`docs/math.md` §3).

use nalgebra::{Matrix2, SVector, Vector2};

/// Exact zero-order-hold discretisation of one axis, `[p, ṗ]_{k+1} = Φ [p, ṗ]_k + Γ u_k`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Discrete {
    dt: f64,
    phi: Matrix2<f64>,
    gamma: Vector2<f64>,
}

impl Discrete {
    /// `Φ = e^{A dt}` with `A = [[0, 1], [−ω², −2ζω]]`, `Γ = (I − Φ) [1, 0]ᵀ` (unit DC gain:
    /// `A⁻¹ B = −[1, 0]ᵀ`).
    fn new(omega: f64, zeta: f64, dt: f64) -> Self {
        let a = Matrix2::new(0.0, 1.0, -omega * omega, -2.0 * zeta * omega);
        let phi = expm2(&(a * dt));
        let gamma = (Matrix2::identity() - phi) * Vector2::new(1.0, 0.0);
        Self { dt, phi, gamma }
    }
}

/// Matrix exponential of a 2×2 matrix by scaling and squaring with a Taylor series (accurate
/// to round-off for the norms this filter sees).
fn expm2(m: &Matrix2<f64>) -> Matrix2<f64> {
    let norm = m.abs().row_sum().max();
    let squarings = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let scaled = m / 2f64.powi(squarings);
    let mut term = Matrix2::identity();
    let mut sum = Matrix2::identity();
    for k in 1..=16 {
        term = term * scaled / k as f64;
        sum += term;
    }
    for _ in 0..squarings {
        sum = sum * sum;
    }
    sum
}

/// The filter's output at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FilterOutput<const N: usize> {
    /// `ϑ_d = p_k`.
    pub position: SVector<f64, N>,
    /// `ϑ̇_d = ṗ_k`.
    pub velocity: SVector<f64, N>,
    /// `ϑ̈_d`: the mean acceleration `(ṗ_{k+1} − ṗ_k) / dt` over the coming interval.
    pub acceleration: SVector<f64, N>,
}

/// A second-order command filter on `N` independent axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandFilter<const N: usize> {
    omega: f64,
    zeta: f64,
    acceleration_limit: Option<f64>,
    discrete: Option<Discrete>,
    position: SVector<f64, N>,
    velocity: SVector<f64, N>,
    started: bool,
}

impl<const N: usize> CommandFilter<N> {
    /// A filter with natural frequency `ω_n` (rad/s) and damping ratio `ζ` (both > 0, checked
    /// by the caller), not yet started.
    pub fn new(omega: f64, zeta: f64) -> Self {
        Self {
            omega,
            zeta,
            acceleration_limit: None,
            discrete: None,
            position: SVector::zeros(),
            velocity: SVector::zeros(),
            started: false,
        }
    }

    /// The same filter with its mean acceleration limited to `|ϑ̈_d,i| ≤ a_max` per axis
    /// (`a_max > 0`, checked by the caller). Where the linear filter would exceed the limit
    /// over an interval, the interval is integrated at the clipped constant acceleration
    /// instead (`p_{k+1} = p_k + ṗ_k dt + ½ a dt²`, `ṗ_{k+1} = ṗ_k + a dt`), so the fed-forward
    /// acceleration is exactly the one of the trajectory `ϑ_d` follows. This bounds the
    /// actuator effort `M_p ϑ̈_d` the filter asks for (`docs/math.md` §3.4).
    pub fn with_acceleration_limit(mut self, a_max: f64) -> Self {
        self.acceleration_limit = Some(a_max);
        self
    }

    /// Natural frequency `ω_n` (rad/s).
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The current output `(p_k, ṗ_k)`, or `None` before the first [`Self::advance`].
    pub fn current(&self) -> Option<(SVector<f64, N>, SVector<f64, N>)> {
        self.started.then_some((self.position, self.velocity))
    }

    /// The filter started at rest at `p_0` (`ṗ_0 = 0`): with the actuator starting at `p_0`,
    /// `ϑ̃(0) = 0` as A9 requires.
    pub fn started_at(&self, p0: &SVector<f64, N>) -> Self {
        Self {
            position: *p0,
            velocity: SVector::zeros(),
            started: true,
            ..*self
        }
    }

    /// Advances the filter by `dt` with input `u` held, returning this sample's output and the
    /// filter after the step (the caller commits it). A filter not yet started starts at rest
    /// on `u` ([`Self::started_at`]).
    pub fn advance(&self, u: &SVector<f64, N>, dt: f64) -> (FilterOutput<N>, Self) {
        let mut next = if self.started {
            *self
        } else {
            self.started_at(u)
        };
        let discrete = match next.discrete {
            Some(d) if d.dt == dt => d,
            _ => Discrete::new(self.omega, self.zeta, dt),
        };
        next.discrete = Some(discrete);
        let (p, v) = (next.position, next.velocity);
        let phi = discrete.phi;
        let new_p = p * phi[(0, 0)] + v * phi[(0, 1)] + u * discrete.gamma[0];
        let new_v = p * phi[(1, 0)] + v * phi[(1, 1)] + u * discrete.gamma[1];
        let mut acceleration = (new_v - v) / dt;
        match self.acceleration_limit {
            Some(limit) if acceleration.amax() > limit => {
                acceleration = acceleration.map(|a| a.clamp(-limit, limit));
                next.position = p + v * dt + acceleration * (0.5 * dt * dt);
                next.velocity = v + acceleration * dt;
            }
            _ => {
                next.position = new_p;
                next.velocity = new_v;
            }
        }
        (
            FilterOutput {
                position: p,
                velocity: v,
                acceleration,
            },
            next,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `e^{A t}` of the critically damped oscillator in closed form:
    /// `e^{−ωt} [[1 + ωt, t], [−ω² t, 1 − ωt]]`.
    #[test]
    fn expm_matches_critically_damped_closed_form() {
        let (w, t): (f64, f64) = (130.0, 1e-3);
        let a = Matrix2::new(0.0, 1.0, -w * w, -2.0 * w);
        let exact = Matrix2::new(1.0 + w * t, t, -w * w * t, 1.0 - w * t) * (-w * t).exp();
        assert!((expm2(&(a * t)) - exact).amax() < 1e-13 * exact.amax());
        let t: f64 = 0.5; // many squarings
        let exact = Matrix2::new(1.0 + w * t, t, -w * w * t, 1.0 - w * t) * (-w * t).exp();
        assert!((expm2(&(a * t)) - exact).amax() < 1e-12);
    }

    /// A step input: the discrete filter samples the continuous step response exactly,
    /// `p(t) = 1 − e^{−ωt}(1 + ωt)` for ζ = 1.
    #[test]
    fn step_response_is_sampled_exactly() {
        let (w, dt) = (50.0, 1e-3);
        let mut f = CommandFilter::<1>::new(w, 1.0);
        f = f.started_at(&SVector::from([0.0]));
        for k in 1..200 {
            let (out, next) = f.advance(&SVector::from([1.0]), dt);
            let t = (k - 1) as f64 * dt;
            let exact = 1.0 - (-w * t).exp() * (1.0 + w * t);
            assert!((out.position[0] - exact).abs() < 1e-12, "k = {k}");
            f = next;
        }
    }

    /// The mean acceleration integrates exactly to the velocity change.
    #[test]
    fn mean_acceleration_integrates_to_velocity() {
        let mut f = CommandFilter::<2>::new(80.0, 0.7);
        let dt = 1e-3;
        let mut v_sum = SVector::<f64, 2>::zeros();
        for k in 0..500 {
            let u = SVector::from([(k as f64 * 0.01).sin(), 1.0]);
            let (out, next) = f.advance(&u, dt);
            v_sum += out.acceleration * dt;
            f = next;
        }
        let (_, v) = f.current().unwrap();
        assert!((v_sum - v).amax() < 1e-12);
    }
}
