//! Critically damped polynomial observers: the α-β and α-β-γ filters ([`docs/math.md`](crate::math) §6.1).
//!
//! A signal `y` is modelled per axis as a polynomial of degree `M − 1` over each sample
//! (constant velocity for `M = 2`, constant acceleration for `M = 3`), with state
//! `x = [y, ẏ, …, y^{(M−1)}]`. Each step predicts with the Taylor matrix over `dt`,
//! `x⁻_i = Σ_{j≥i} x_j dt^{j−i}/(j−i)!`, and corrects with the innovation `r = y_k − x⁻_0`:
//!
//! ```text
//! x_i = x⁻_i + g_i · i!/dtⁱ · r
//! ```
//!
//! The gains place all `M` poles of the error dynamics at `θ = e^{−ω dt}` (the fading-memory
//! polynomial filter, a discounted least-squares fit of the past samples with weight `θ^age`):
//!
//! ```text
//! M = 2:  g = [1 − θ², (1 − θ)²]                              (α, β)
//! M = 3:  g = [1 − θ³, 3/2 (1 − θ)² (1 + θ), 1/2 (1 − θ)³]     (α, β, γ)
//! ```
//!
//! so `ω` (rad/s) is the bandwidth: the error of any initial state decays like `kᴹ⁻¹ θᵏ`.
//! Closed forms (tested): the DC gain of the position is 1; a polynomial of degree `M − 1` is
//! followed with zero steady-state error in every state (no lag on a ramp for `M = 2`, on a
//! parabola for `M = 3`). For `M = 2` under a constant acceleration `a` the innovation settles
//! at `r = a dt²/β`, the position at `−(1 − α) r` and the velocity lags the true one by
//! `dt (α/β − 1/2) ≈ 2/ω`; the velocity's transfer function is
//! `H_v(z) = (β/dt) z (z − 1) / (z² + (α + β − 2) z + (1 − α))`, the discrete form of the
//! second-order filtered (state-variable) differentiator `ω² s / (s + ω)²`.

use nalgebra::SVector;
use sea_dynamics::math::{exp, exp_m1};

use super::error::{EstimationError, finite, period, positive};

/// A critically damped polynomial observer with `M` states per axis (`M = 2`: α-β, position and
/// velocity; `M = 3`: α-β-γ, with acceleration), of bandwidth `ω`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolynomialObserver<const N: usize, const M: usize> {
    bandwidth: f64,
    /// `[y, ẏ, …]` after the last sample; `None` before the first.
    state: Option<[SVector<f64, N>; M]>,
}

/// The α-β observer: position and velocity, no lag on a ramp.
pub type AlphaBeta<const N: usize> = PolynomialObserver<N, 2>;
/// The α-β-γ observer: position, velocity and acceleration, no lag on a parabola.
pub type AlphaBetaGamma<const N: usize> = PolynomialObserver<N, 3>;

impl<const N: usize, const M: usize> PolynomialObserver<N, M> {
    /// An observer of bandwidth `ω > 0` (rad/s), not yet started. `M` must be 2 or 3.
    pub fn new(bandwidth: f64) -> Result<Self, EstimationError> {
        positive(bandwidth, "bandwidth", "must be finite and > 0")?;
        if !(2..=3).contains(&M) {
            return Err(EstimationError::Config {
                field: "order",
                rule: "the observer has 2 (alpha-beta) or 3 (alpha-beta-gamma) states",
            });
        }
        Ok(Self {
            bandwidth,
            state: None,
        })
    }

    /// The bandwidth `ω` (rad/s).
    pub fn bandwidth(&self) -> f64 {
        self.bandwidth
    }

    /// The gains `g` for the sample period `dt` (module docs).
    pub fn gains(&self, dt: f64) -> [f64; M] {
        let th = exp(-self.bandwidth * dt);
        let c = -exp_m1(-self.bandwidth * dt); // 1 − θ, accurate for small ω dt
        let mut g = [0.0; M];
        match M {
            2 => {
                g[0] = c * (1.0 + th);
                g[1] = c * c;
            }
            _ => {
                g[0] = c * (1.0 + th + th * th);
                g[1] = 1.5 * c * c * (1.0 + th);
                g[2] = 0.5 * c * c * c;
            }
        }
        g
    }

    /// The estimates `[y, ẏ, …]` after the sample `y` taken `dt` after the previous one, and
    /// the observer after it (to be committed by the caller). The first sample starts the
    /// observer on `y` at rest (every derivative 0).
    pub fn update(
        &self,
        y: &SVector<f64, N>,
        dt: f64,
    ) -> Result<([SVector<f64, N>; M], Self), EstimationError> {
        finite(y, "signal")?;
        period(dt)?;
        let x = match self.state {
            None => {
                let mut x = [SVector::zeros(); M];
                x[0] = *y;
                x
            }
            Some(prev) => {
                let mut x = predict(&prev, dt);
                let r = y - x[0];
                let g = self.gains(dt);
                let mut scale = 1.0; // i!/dtⁱ
                for (i, (xi, gi)) in x.iter_mut().zip(g).enumerate() {
                    if i > 0 {
                        scale *= i as f64 / dt;
                    }
                    *xi += r * (gi * scale);
                }
                x
            }
        };
        if !x.iter().all(|v| v.iter().all(|e| e.is_finite())) {
            return Err(EstimationError::NonFiniteOutput { field: "observer" });
        }
        Ok((
            x,
            Self {
                bandwidth: self.bandwidth,
                state: Some(x),
            },
        ))
    }
}

/// The Taylor prediction `x⁻_i = Σ_{j≥i} x_j dt^{j−i}/(j−i)!` over `dt`.
fn predict<const N: usize, const M: usize>(
    x: &[SVector<f64, N>; M],
    dt: f64,
) -> [SVector<f64, N>; M] {
    let mut p = *x;
    for (i, pi) in p.iter_mut().enumerate() {
        let mut c = 1.0; // dt^{j−i}/(j−i)!
        for (m, xj) in x.iter().enumerate().skip(i + 1) {
            c *= dt / (m - i) as f64;
            *pi += xj * c;
        }
    }
    p
}
