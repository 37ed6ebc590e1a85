//! The force sensor: a first-order bandwidth, a constant bias, white noise and a resolution.

use nalgebra::SVector;
use rand::Rng;

use super::encoder::{gaussian, quantise};

/// A force sensor's settings (all 0 = the exact force).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSensorConfig {
    /// White-noise standard deviation `σ_f` on each axis (N).
    pub noise: f64,
    /// Constant bias `b` added to each axis (N).
    pub bias: f64,
    /// −3 dB bandwidth `f_c` of the first-order lag (Hz); 0 = none (infinite bandwidth).
    pub bandwidth: f64,
    /// The smallest step `r` of the reading (N); 0 = not quantised.
    pub resolution: f64,
}

impl ForceSensorConfig {
    /// The perfect sensor.
    pub const EXACT: Self = Self {
        noise: 0.0,
        bias: 0.0,
        bandwidth: 0.0,
        resolution: 0.0,
    };

    /// Whether it reads every force exactly.
    pub fn is_exact(&self) -> bool {
        *self == Self::EXACT
    }
}

/// A force sensor sampled every `Δ`: the sensing element lags the true force `τ_f` as
/// `T ṡ = τ_f − s`, `T = 1/(2π f_c)`, discretised exactly for a force held at its sampled value
/// over each period, `s_k = a s_{k−1} + (1 − a) τ_f(t_k)`, `a = exp(−Δ/T)`; the reading is
/// `Q_r(s_k + b + σ_f n_k)` per axis (`Q_r` rounding to whole multiples of the resolution,
/// `n_k ~ N(0, 1)` white). The element starts settled on the first force it sees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForceSensor<const N: usize> {
    cfg: ForceSensorConfig,
    /// `a`, the lag's pole per period (0 without a bandwidth).
    pole: f64,
    state: Option<SVector<f64, N>>,
}

impl<const N: usize> ForceSensor<N> {
    /// The sensor `cfg` sampled every `period` (s).
    pub fn new(cfg: ForceSensorConfig, period: f64) -> Self {
        let pole = if cfg.bandwidth > 0.0 {
            (-period * std::f64::consts::TAU * cfg.bandwidth).exp()
        } else {
            0.0
        };
        Self {
            cfg,
            pole,
            state: None,
        }
    }

    /// Forgets the element's state (the next sample settles it again).
    pub fn reset(&mut self) {
        self.state = None;
    }

    /// The reading of the true force `force` at this sample.
    pub fn read<G: Rng + ?Sized>(
        &mut self,
        force: &SVector<f64, N>,
        rng: &mut G,
    ) -> SVector<f64, N> {
        let a = self.pole;
        let lagged = match self.state {
            Some(s) if a > 0.0 => s * a + force * (1.0 - a),
            _ => *force,
        };
        self.state = Some(lagged);
        let cfg = self.cfg;
        lagged.map(|s| {
            let mut v = s + cfg.bias;
            if cfg.noise > 0.0 {
                v += cfg.noise * gaussian(rng);
            }
            quantise(v, cfg.resolution)
        })
    }
}
