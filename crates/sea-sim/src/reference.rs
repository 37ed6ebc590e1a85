//! Desired trajectories with analytic derivatives: each task coordinate a constant plus a sum
//! of sines and cosines (the paper's `x_d = [0.1 sin t + cos t; sin 0.2t]` m, Appendix C).

use impedance_ctrl::Reference;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};

/// A desired trajectory `q_d(t)` with its first two derivatives.
pub trait Trajectory<const N: usize> {
    /// `q_d, q̇_d, q̈_d` at time `t`.
    fn at(&self, t: f64) -> Reference<N>;
}

/// Which harmonic a [`Harmonic`] term is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Wave {
    /// `a sin(ω t)`.
    Sin,
    /// `a cos(ω t)`.
    Cos,
}

/// One term `a sin(ω t)` or `a cos(ω t)` of a coordinate.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// Sine or cosine.
    pub wave: Wave,
    /// Amplitude `a` (m).
    pub amplitude: f64,
    /// Angular frequency `ω` (rad/s).
    pub frequency: f64,
}

/// One coordinate: `offset + Σ terms`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coordinate {
    /// Constant part (m).
    #[serde(default)]
    pub offset: f64,
    /// The harmonic terms.
    #[serde(default)]
    pub terms: Vec<Harmonic>,
}

impl Coordinate {
    /// `(p, ṗ, p̈)` at `t`.
    fn at(&self, t: f64) -> (f64, f64, f64) {
        self.terms
            .iter()
            .fold((self.offset, 0.0, 0.0), |(p, v, a), h| {
                let (s, c) = (h.frequency * t).sin_cos();
                let (w, amp) = (h.frequency, h.amplitude);
                match h.wave {
                    Wave::Sin => (p + amp * s, v + amp * w * c, a - amp * w * w * s),
                    Wave::Cos => (p + amp * c, v - amp * w * s, a - amp * w * w * c),
                }
            })
    }

    /// Whether every number is finite.
    pub fn is_finite(&self) -> bool {
        self.offset.is_finite()
            && self
                .terms
                .iter()
                .all(|h| h.amplitude.is_finite() && h.frequency.is_finite())
    }
}

/// A trajectory given coordinate by coordinate as harmonic sums.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct HarmonicTrajectory {
    /// One entry per task coordinate.
    pub coordinates: Vec<Coordinate>,
}

impl HarmonicTrajectory {
    /// The paper's desired trajectory (Appendix C): `[(0.1 sin t + cos t); sin(0.2 t)]` m.
    pub fn paper() -> Self {
        let term = |wave, amplitude, frequency| Harmonic {
            wave,
            amplitude,
            frequency,
        };
        Self {
            coordinates: vec![
                Coordinate {
                    offset: 0.0,
                    terms: vec![term(Wave::Sin, 0.1, 1.0), term(Wave::Cos, 1.0, 1.0)],
                },
                Coordinate {
                    offset: 0.0,
                    terms: vec![term(Wave::Sin, 1.0, 0.2)],
                },
            ],
        }
    }
}

impl<const N: usize> Trajectory<N> for HarmonicTrajectory {
    /// Coordinates beyond those given are held at 0.
    fn at(&self, t: f64) -> Reference<N> {
        let mut r = Reference {
            x: SVector::zeros(),
            x_dot: SVector::zeros(),
            x_ddot: SVector::zeros(),
        };
        for (i, c) in self.coordinates.iter().take(N).enumerate() {
            (r.x[i], r.x_dot[i], r.x_ddot[i]) = c.at(t);
        }
        r
    }
}
