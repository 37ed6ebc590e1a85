//! The second-order command filter that produces `ϑ_d, ϑ̇_d, ϑ̈_d` from the raw virtual control.
//!
//! Continuous form, per axis: `p̈ = ω_n² (u − p) − 2 ζ ω_n ṗ` (unit DC gain), as in
//! command-filtered backstepping. It is discretised exactly for an input `u` held over each
//! sample (zero-order hold), so it is stable for any `ω_n dt`.
//!
//! With an acceleration limit `r` the filter is instead Han's time-optimal tracking
//! differentiator (Han, "From PID to active disturbance rejection control", IEEE TIE 2009,
//! `fhan`), tracking `u` and its backward-difference rate: a near-fastest motion to `u` with
//! `|p̈| ≤ r` and no overshoot, critically damped at `ω_n` near the target; optionally it
//! also feeds forward a fraction `κ` of the input's backward-difference acceleration, which
//! removes its small-signal lag ([`docs/math.md`](crate::math) §3.5).
//!
//! At step `k` the law uses `ϑ_d = p_k`, `ϑ̇_d = ṗ_k` and, for `ϑ̈_d`, the *interval-mean*
//! acceleration `(ṗ_{k+1} − ṗ_k) / dt` over the coming hold interval, which is causal because
//! `ṗ_{k+1}` follows from the current input. Feeding forward the instantaneous `p̈_k` instead
//! destabilises fast filters at 1 kHz ([`docs/math.md`](crate::math) §3).

use nalgebra::{Matrix2, SVector, Vector2};
use sea_dynamics::math::{ceil, log2, sqrt};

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
        ceil(log2(norm / 0.5)) as i32
    } else {
        0
    };
    // m / 2^squarings, exactly (a power of two: each halving is exact).
    let scaled = (0..squarings).fold(*m, |s, _| s * 0.5);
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

/// Han's time-optimal synthesis `fhan(x₁, x₂, r, h₀)`: an acceleration in `[−r, r]` that
/// drives the double integrator with position error `x₁` and velocity error `x₂` to rest at
/// the origin without overshoot: `∓r` off the parabolic switching curve
/// `x₂ = −sgn(x₁)√(2r|x₁|)`, linear within a boundary layer of width `r h₀` (in velocity)
/// around it, and near the origin a critically damped filter with `ω_n = 1/h₀`,
/// `fhan = −x₁/h₀² − 2x₂/h₀` (Han 2009, eq. (28); exactly time-optimal for `h₀ = dt`).
fn fhan(x1: f64, x2: f64, r: f64, h0: f64) -> f64 {
    let d = r * h0;
    let d0 = h0 * d;
    let y = x1 + h0 * x2;
    let a = if y.abs() > d0 {
        x2 + 0.5 * (sqrt(d * d + 8.0 * r * y.abs()) - d) * y.signum()
    } else {
        x2 + y / h0
    };
    if a.abs() <= d {
        -r * a / d
    } else {
        -r * a.signum()
    }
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
    /// `κ`: the fraction of the input's acceleration the time-optimal tracker feeds forward.
    acceleration_feedforward: f64,
    discrete: Option<Discrete>,
    position: SVector<f64, N>,
    velocity: SVector<f64, N>,
    started: bool,
    /// The input of the previous step (its rate feeds the time-optimal tracker).
    last_input: Option<SVector<f64, N>>,
    /// The input rate of the previous step (for the input acceleration).
    last_rate: Option<SVector<f64, N>>,
    /// `j`: the limit on the change of the tracker's acceleration per second.
    jerk_limit: Option<f64>,
    /// The tracker's acceleration of the previous step (0 at start, the filter at rest).
    last_acceleration: SVector<f64, N>,
}

impl<const N: usize> CommandFilter<N> {
    /// A filter with natural frequency `ω_n` (rad/s) and damping ratio `ζ` (both > 0, checked
    /// by the caller), not yet started.
    pub fn new(omega: f64, zeta: f64) -> Self {
        Self {
            omega,
            zeta,
            acceleration_limit: None,
            acceleration_feedforward: 0.0,
            discrete: None,
            position: SVector::zeros(),
            velocity: SVector::zeros(),
            started: false,
            last_input: None,
            last_rate: None,
            jerk_limit: None,
            last_acceleration: SVector::zeros(),
        }
    }

    /// The same filter with its acceleration limited to `|ϑ̈_d,i| ≤ r` per axis (`r > 0`,
    /// checked by the caller): the time-optimal tracker `fhan` of the input `u` and its rate
    /// `(u_k − u_{k−1})/dt`, whose small-signal part is critically damped at `ω_n` (`ζ` is not
    /// used). It bounds the actuator effort `M_p ϑ̈_d` the filter asks for without the
    /// overshoot that clipping a linear filter's acceleration causes ([`docs/math.md`](crate::math) §3.5).
    pub fn with_acceleration_limit(mut self, r: f64) -> Self {
        self.acceleration_limit = Some(r);
        self
    }

    /// The same filter feeding forward `κ ü` (`0 ≤ κ ≤ 1`, checked by the caller), with
    /// `ü = (u̇_k − u̇_{k−1})/dt` the input's backward-difference acceleration; only the
    /// time-optimal tracker uses it: `p̈ = clamp(κ ü + fhan(p − u, ṗ − u̇, r, 1/ω_n), ±r)`.
    /// With `κ = 1` the error `p − u` obeys, inside the linear zone, the critically damped
    /// `ë = −ω_n² e − 2ω_n ė` exactly (up to the differences), so the filter follows any
    /// smooth input without the phase lag that the feedback-only tracker has at frequencies
    /// near `ω_n` ([`docs/math.md`](crate::math) §3.5).
    pub fn with_acceleration_feedforward(mut self, kappa: f64) -> Self {
        self.acceleration_feedforward = kappa;
        self
    }

    /// The same time-optimal filter with the change of its acceleration limited to `j dt` per
    /// step (`j > 0`, checked by the caller): `p̈_k = clamp(p̈*_k, p̈_{k−1} − j dt,
    /// p̈_{k−1} + j dt)` with `p̈*_k` the tracker's acceleration. The tracker's bang-bang
    /// switching between `±r` becomes a ramp of slope `j`: an actuator whose command may change
    /// by at most `ρ` per second then follows `M_p ϑ̈_d` when `M_p j ≤ ρ`, where without the
    /// limit each switch asks for a jump of `2 M_p r` (640 N at 320 m/s²) that the slew limit
    /// spreads over milliseconds the law does not know of ([`docs/math.md`](crate::math) §3.5).
    /// The linear filter does not use it.
    pub fn with_jerk_limit(mut self, j: f64) -> Self {
        self.jerk_limit = Some(j);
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

    /// The filter started at rest at `p_0` (`ṗ_0 = 0`, no input rate or acceleration yet):
    /// with the actuator starting at `p_0`, `ϑ̃(0) = 0` as A9 requires.
    pub fn started_at(&self, p0: &SVector<f64, N>) -> Self {
        Self {
            position: *p0,
            velocity: SVector::zeros(),
            started: true,
            last_input: None,
            last_rate: None,
            last_acceleration: SVector::zeros(),
            ..*self
        }
    }

    /// Advances the filter by `dt` with input `u` held, returning this sample's output and the
    /// filter after the step (the caller commits it): [`Self::step`] on a copy.
    pub fn advance(&self, u: &SVector<f64, N>, dt: f64) -> (FilterOutput<N>, Self) {
        let mut next = *self;
        let out = next.step(u, dt);
        (out, next)
    }

    /// Advances the filter in place by `dt` with input `u` held, returning this sample's
    /// output. A filter not yet started starts at rest on `u` ([`Self::started_at`]).
    pub fn step(&mut self, u: &SVector<f64, N>, dt: f64) -> FilterOutput<N> {
        if !self.started {
            *self = self.started_at(u);
        }
        let (p, v) = (self.position, self.velocity);
        let acceleration = match self.acceleration_limit {
            Some(r) => {
                let u_rate = self.last_input.map(|prev| (u - prev) / dt);
                let u_acc = match (u_rate, self.last_rate) {
                    (Some(rate), Some(prev)) => (rate - prev) / dt,
                    _ => SVector::zeros(),
                };
                self.last_rate = u_rate;
                let u_rate = u_rate.unwrap_or_else(SVector::zeros);
                let (h0, kappa) = (1.0 / self.omega, self.acceleration_feedforward);
                let tracker = (p - u).zip_map(&(v - u_rate), |e, e_dot| fhan(e, e_dot, r, h0));
                let mut a = u_acc.zip_map(&tracker, |acc, f| (kappa * acc + f).clamp(-r, r));
                if let Some(j) = self.jerk_limit {
                    let step = j * dt;
                    a = a.zip_map(&self.last_acceleration, |a, last| {
                        a.clamp(last - step, last + step)
                    });
                }
                self.last_acceleration = a;
                // Han's discrete double integrator: position from the old velocity.
                self.position = p + v * dt;
                self.velocity = v + a * dt;
                a
            }
            None => {
                let discrete = match self.discrete {
                    Some(d) if d.dt == dt => d,
                    _ => Discrete::new(self.omega, self.zeta, dt),
                };
                self.discrete = Some(discrete);
                let phi = discrete.phi;
                self.position = p * phi.m11 + v * phi.m12 + u * discrete.gamma.x;
                self.velocity = p * phi.m21 + v * phi.m22 + u * discrete.gamma.y;
                (self.velocity - v) / dt
            }
        };
        self.last_input = Some(*u);
        FilterOutput {
            position: p,
            velocity: v,
            acceleration,
        }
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

    /// Runs the acceleration-limited filter from rest at 0 towards the input `u(t)` for
    /// `steps` samples; returns the outputs.
    fn run_limited(
        r: f64,
        omega: f64,
        steps: usize,
        u: impl Fn(f64) -> f64,
    ) -> Vec<FilterOutput<1>> {
        run_from_rest(
            CommandFilter::<1>::new(omega, 1.0).with_acceleration_limit(r),
            steps,
            u,
        )
    }

    /// Runs the filter `f` from rest at 0 towards `u(t)` for `steps` samples of 1 ms.
    fn run_from_rest(
        f: CommandFilter<1>,
        steps: usize,
        u: impl Fn(f64) -> f64,
    ) -> Vec<FilterOutput<1>> {
        let dt = 1e-3;
        let mut f = f.started_at(&SVector::from([0.0]));
        (0..steps)
            .map(|k| {
                let (out, next) = f.advance(&SVector::from([u(k as f64 * dt)]), dt);
                f = next;
                out
            })
            .collect()
    }

    /// A step much larger than the linear zone (`r/ω_n²` = 0.12 m here): full acceleration
    /// first, never beyond `±r`, no overshoot, and within 1 % of the target no later than the minimum time `2√(Δ/r)`
    /// of a double integrator with `|p̈| ≤ r` plus three time constants `1/ω_n` of the
    /// linear zone.
    #[test]
    fn limited_filter_is_time_optimal_on_a_large_step() {
        let (r, delta, omega) = (300.0, 2.0, 50.0);
        let out = run_limited(r, omega, 600, |_| delta);
        assert!(
            out.iter()
                .all(|o| o.acceleration[0].abs() <= r * (1.0 + 1e-12))
        );
        assert!(
            out.iter().all(|o| o.position[0] <= delta + 1e-9),
            "overshoot"
        );
        let arrival = out
            .iter()
            .position(|o| (o.position[0] - delta).abs() < 1e-2 * delta)
            .expect("arrives") as f64
            * 1e-3;
        let t_min = 2.0 * (delta / r).sqrt();
        assert!(
            arrival >= 0.9 * t_min && arrival < t_min + 3.0 / omega,
            "{arrival} vs {t_min}"
        );
        // It sets off at full acceleration (then brakes inside the boundary layer).
        let first = (0.25 * t_min / 1e-3) as usize;
        assert!(out[..first].iter().all(|o| o.acceleration[0] == r));
    }

    /// The jerk limit: the acceleration changes by at most `j dt` per sample and stays within
    /// `±r`. On the large step (where without the limit the start jumps to `r`) the filter
    /// still arrives within 1 % of the target without overshoot, no later than the unlimited
    /// one plus `2r/j`; on a ramp that stops (a contact, in `ϑ_d`'s terms), where the
    /// feedforward of the input's backward-difference acceleration makes the unlimited
    /// filter jump by `r` in one sample, the limited one ramps and settles on the input.
    #[test]
    fn jerk_limit_turns_jumps_into_ramps() {
        let (r, omega, j, dt) = (300.0, 50.0, 20_000.0, 1e-3);
        let max_jump = |out: &[FilterOutput<1>]| {
            out.windows(2)
                .map(|w| (w[1].acceleration[0] - w[0].acceleration[0]).abs())
                .chain([out[0].acceleration[0].abs()])
                .fold(0.0, f64::max)
        };
        let within_bounds = |out: &[FilterOutput<1>]| {
            max_jump(out) <= j * dt * (1.0 + 1e-12)
                && out
                    .iter()
                    .all(|o| o.acceleration[0].abs() <= r * (1.0 + 1e-12))
        };

        let delta = 2.0;
        let arrival = |out: &[FilterOutput<1>]| {
            out.iter()
                .position(|o| (o.position[0] - delta).abs() < 1e-2 * delta)
                .expect("arrives") as f64
                * dt
        };
        let step = CommandFilter::<1>::new(omega, 1.0).with_acceleration_limit(r);
        let unlimited = run_from_rest(step, 800, |_| delta);
        let limited = run_from_rest(step.with_jerk_limit(j), 800, |_| delta);
        assert!(max_jump(&unlimited) >= r * (1.0 - 1e-12));
        assert!(within_bounds(&limited));
        assert!(
            limited.iter().all(|o| o.position[0] <= delta + 1e-9),
            "overshoot"
        );
        assert!(arrival(&limited) <= arrival(&unlimited) + 2.0 * r / j);

        let ramp_stop = |t: f64| 0.5 * t.min(0.3);
        let fed = step.with_acceleration_feedforward(0.6);
        let unlimited = run_from_rest(fed, 800, ramp_stop);
        let limited = run_from_rest(fed.with_jerk_limit(j), 800, ramp_stop);
        assert!(
            max_jump(&unlimited) >= r * (1.0 - 1e-6),
            "{}",
            max_jump(&unlimited)
        );
        assert!(within_bounds(&limited));
        let settled = limited.last().expect("samples").position[0];
        assert!((settled - ramp_stop(1.0)).abs() < 1e-3, "{settled}");
    }

    /// A small step stays in the linear zone: the critically damped response at `ω_n`,
    /// `1 − e^{−ωt}(1 + ωt)`, up to the discretisation (ω dt = 0.05).
    #[test]
    fn limited_filter_is_critically_damped_near_its_target() {
        let (omega, delta) = (50.0, 1e-3);
        let out = run_limited(300.0, omega, 300, |_| delta);
        for (k, o) in out.iter().enumerate() {
            let t = k as f64 * 1e-3;
            let exact = delta * (1.0 - (-omega * t).exp() * (1.0 + omega * t));
            assert!((o.position[0] - exact).abs() < 0.04 * delta, "k = {k}");
        }
    }

    /// A parabola `u = c t²` inside the linear zone: without acceleration feedforward the
    /// tracker lags by about the type-2 error `ü/ω_n² = 2c/ω_n²`; with `κ = 1` the lag falls
    /// to what the backward differences leave (`≈ 2c·dt/ω_n` here, 4 % of it).
    #[test]
    fn acceleration_feedforward_removes_the_lag_on_a_parabola() {
        let (c, omega) = (2.0, 20.0);
        let run = |kappa: f64| {
            let dt = 1e-3;
            let mut f = CommandFilter::<1>::new(omega, 1.0)
                .with_acceleration_limit(300.0)
                .with_acceleration_feedforward(kappa)
                .started_at(&SVector::from([0.0]));
            let mut last = None;
            for k in 0..600 {
                let t = k as f64 * dt;
                let (out, next) = f.advance(&SVector::from([c * t * t]), dt);
                f = next;
                last = Some((c * t * t - out.position[0], out));
            }
            last.unwrap()
        };
        let type2 = 2.0 * c / (omega * omega);
        let (lag_fb, _) = run(0.0);
        assert!((lag_fb - type2).abs() < 0.1 * type2, "{lag_fb} vs {type2}");
        let (lag_ff, out) = run(1.0);
        assert!(lag_ff.abs() < 0.1 * type2, "{lag_ff} vs {type2}");
        assert!((out.acceleration[0] - 2.0 * c).abs() < 1e-3 * c);
    }

    /// The feedforward never lifts the bound: a sinusoid whose acceleration exceeds `r`.
    #[test]
    fn acceleration_feedforward_respects_the_limit() {
        let r = 100.0;
        let dt = 1e-3;
        let mut f = CommandFilter::<1>::new(50.0, 1.0)
            .with_acceleration_limit(r)
            .with_acceleration_feedforward(1.0);
        for k in 0..2000 {
            let t = k as f64 * dt;
            let (out, next) = f.advance(&SVector::from([0.2 * (40.0 * t).sin()]), dt);
            f = next;
            assert!(out.acceleration[0].abs() <= r, "k = {k}");
        }
    }

    /// A ramp is followed with no steady lag: the tracker feeds forward the input's rate.
    #[test]
    fn limited_filter_tracks_a_ramp_without_lag() {
        let rate = 0.8;
        let out = run_limited(300.0, 50.0, 600, |t| 0.1 + rate * t);
        let last = out.last().unwrap();
        let t = 599e-3;
        assert!((last.velocity[0] - rate).abs() < 1e-9);
        // Han's position update lags the input by one sample of the rate at most.
        assert!((last.position[0] - (0.1 + rate * t)).abs() <= rate * 1e-3 + 1e-9);
    }
}
