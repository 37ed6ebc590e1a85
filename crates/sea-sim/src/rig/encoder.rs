//! Position encoders: a reading quantised to whole counts, with optional white noise.

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

/// One standard-normal draw `n ~ N(0, 1)`.
pub(crate) fn gaussian<G: Rng + ?Sized>(rng: &mut G) -> f64 {
    <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng)
}

/// A quantised position sensor: the reading of a true value `v` is
/// `Q(v + σ n) = δ · round((v + σ n)/δ)`, `n ~ N(0, 1)` white (one draw per axis and sample),
/// `δ` the size of one count (rad per count, `2π/counts` for a rotary encoder, or metres for
/// a linear one). The quantisation error of a value spread over many counts is uniform on
/// `[−δ/2, δ/2]`: zero mean, variance `δ²/12`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Encoder {
    /// One count `δ` (0 = not quantised).
    pub count: f64,
    /// White-noise standard deviation `σ` before quantisation (0 = none).
    pub noise: f64,
}

impl Encoder {
    /// The perfect sensor.
    pub const EXACT: Self = Self {
        count: 0.0,
        noise: 0.0,
    };

    /// A rotary encoder of `counts` per revolution (`δ = 2π/counts`; 0 = not quantised).
    pub fn rotary(counts: u64, noise: f64) -> Self {
        Self {
            count: if counts == 0 {
                0.0
            } else {
                std::f64::consts::TAU / counts as f64
            },
            noise,
        }
    }

    /// Whether it reads every value exactly.
    pub fn is_exact(&self) -> bool {
        self.count == 0.0 && self.noise == 0.0
    }

    /// The reading of `v`.
    pub fn read<G: Rng + ?Sized>(&self, v: f64, rng: &mut G) -> f64 {
        let v = if self.noise > 0.0 {
            v + self.noise * gaussian(rng)
        } else {
            v
        };
        quantise(v, self.count)
    }
}

/// `δ · round(v/δ)`, or `v` itself for `δ = 0`.
pub fn quantise(v: f64, step: f64) -> f64 {
    if step > 0.0 {
        step * (v / step).round()
    } else {
        v
    }
}
