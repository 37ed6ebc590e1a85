//! Contact detection with hysteresis above the force noise floor ([`docs/math.md`](crate::math) §6.3).
//!
//! The detector low-passes the tared force with its own first-order filter,
//! `w_{k+1} = w_k + a (f_k − w_k)`, `a = 1 − e^{−dt/τ_d}`, whose step response never
//! overshoots (the α-β force observer's does, after a fast release, and its norm would then
//! read as a new contact). On `‖w‖` it switches *on* when `‖w‖ > f_on` and *off* when
//! `‖w‖ < f_off`, `f_off < f_on`, and holds each state for at least `T_dwell` after a switch.
//! White noise of RMS `σ` per axis on the reading leaves `σ̂ = σ √(a/(2 − a))` on `w`;
//! [`ContactConfig::above_noise`] takes `f_on = 6σ̂`, `f_off = 3σ̂`: on two axes `‖n‖` is
//! Rayleigh, and one sample exceeds `cσ̂` with probability `e^{−c²/2}` (`1.5·10⁻⁸` at 6σ̂,
//! `1.1·10⁻²` at 3σ̂; the filtered noise is correlated over `τ_d`, which makes excursions
//! rarer still). A crossing of the true force is detected late by the filter's lag: about
//! `√(2 τ_d f_on / ṡ)` for a rise at the rate `ṡ` (a few ms for an impact), and
//! `τ_d ln(ṡ τ_d / f_off)` after a release at the rate `ṡ`. The output is the time in contact,
//! as the contact-onset schedule ([`crate::ContactOnset`]) uses it: `None` out of contact, `0`
//! at the onset, then growing by `dt`; it restarts at `0` at the next onset after a release.

use nalgebra::SVector;
use sea_dynamics::math::{exp_m1, sqrt};

use super::error::{EstimationError, finite, period, positive};

/// Thresholds of the contact detector (N) and its minimum dwell (s).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ContactConfig {
    /// `f_on`: the force norm above which contact begins.
    pub on: f64,
    /// `f_off`: the force norm below which contact ends (`0 ≤ f_off < f_on`).
    pub off: f64,
    /// `T_dwell ≥ 0`: the least time between two switches.
    #[cfg_attr(feature = "serde", serde(default))]
    pub dwell: f64,
    /// `τ_d > 0`: the time constant of the detector's low-pass (s).
    pub time_constant: f64,
}

impl ContactConfig {
    /// `f_on = 6σ̂`, `f_off = 3σ̂` with `σ̂ = σ √(a/(2 − a))` the noise left by the low-pass of
    /// time constant `τ_d` at the sample period `dt` on white noise of RMS `σ` per axis, and no
    /// dwell (module docs).
    pub fn above_noise(noise_rms: f64, time_constant: f64, dt: f64) -> Self {
        let a = lowpass_gain(dt, time_constant);
        let floor = noise_rms * sqrt(a / (2.0 - a));
        Self {
            on: 6.0 * floor,
            off: 3.0 * floor,
            dwell: 0.0,
            time_constant,
        }
    }

    /// Checks `0 ≤ f_off < f_on` (finite) and `T_dwell ≥ 0`.
    pub fn validate(&self) -> Result<(), EstimationError> {
        let bad = |field, rule| Err(EstimationError::Config { field, rule });
        if !(self.off.is_finite() && self.on.is_finite() && self.off >= 0.0) {
            return bad("contact.off", "thresholds must be finite and >= 0");
        }
        if self.off >= self.on {
            return bad(
                "contact.on",
                "must exceed contact.off (the hysteresis band)",
            );
        }
        if !(self.dwell.is_finite() && self.dwell >= 0.0) {
            return bad("contact.dwell", "must be finite and >= 0 s");
        }
        positive(
            self.time_constant,
            "contact.time_constant",
            "must be finite and > 0 s",
        )?;
        Ok(())
    }
}

/// The contact detector: [`ContactConfig`] and the state of the hysteresis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactDetector<const N: usize> {
    config: ContactConfig,
    /// The low-passed force `w` (`None` before the first sample).
    lowpass: Option<SVector<f64, N>>,
    /// Time in contact (`None` out of contact).
    clock: Option<f64>,
    /// Time since the last switch (`∞` before the first).
    since_switch: f64,
}

impl<const N: usize> ContactDetector<N> {
    /// A detector out of contact, free to switch at once.
    pub fn new(config: ContactConfig) -> Result<Self, EstimationError> {
        config.validate()?;
        Ok(Self {
            config,
            lowpass: None,
            clock: None,
            since_switch: f64::INFINITY,
        })
    }

    /// The time in contact after the (tared) force `f` sampled `dt` after the previous sample,
    /// and the detector after it (to be committed by the caller). The low-pass starts at the
    /// first sample.
    pub fn update(
        &self,
        f: &SVector<f64, N>,
        dt: f64,
    ) -> Result<(Option<f64>, Self), EstimationError> {
        finite(f, "force")?;
        period(dt)?;
        let c = &self.config;
        let w = match self.lowpass {
            None => *f,
            Some(w) => w + (f - w) * lowpass_gain(dt, c.time_constant),
        };
        let norm = w.norm();
        let since = self.since_switch + dt;
        let may_switch = since >= c.dwell;
        let (clock, since_switch) = match self.clock {
            None if may_switch && norm > c.on => (Some(0.0), 0.0),
            Some(_) if may_switch && norm < c.off => (None, 0.0),
            previous => (previous.map(|t| t + dt), since),
        };
        Ok((
            clock,
            Self {
                config: self.config,
                lowpass: Some(w),
                clock,
                since_switch,
            },
        ))
    }
}

/// `a = 1 − e^{−dt/τ}`.
fn lowpass_gain(dt: f64, time_constant: f64) -> f64 {
    -exp_m1(-dt / time_constant)
}
