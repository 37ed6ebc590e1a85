//! Run metrics, accumulated from every control sample (never from a decimated trace).
//!
//! With `e = x − x_d`, `ė = ẋ − ẋ_d` and `τ_f` the exact interaction force:
//!
//! - free-space tracking: RMS and max of `‖e‖` over samples out of contact after a transient;
//! - contact tracking: RMS of `‖e‖` over samples in contact;
//! - impedance residual: `RMS ‖D_d ė + K_d e + τ_f‖ / RMS ‖τ_f‖` over samples in contact (0 on
//!   the target impedance `D_d ė + K_d e = −τ_f`);
//! - peak force at first contact: max `‖τ_f‖` over `[t_c, t_c + window]`, `t_c` the first
//!   sample in contact;
//! - contact onsets: samples in contact whose previous sample was not (a robot that bounces
//!   off the wall makes more onsets than the trajectory enters the wall);
//! - command size: max and 99th percentile of `max_i |τ_i|`.

use impedance_ctrl::ImpedanceTarget;
use serde::{Deserialize, Serialize};

use crate::closed_loop::{LoopSample, Observer};

/// What the metrics need besides the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// Free-space samples before this time (s) are a transient and not counted.
    pub transient: f64,
    /// Length of the first-contact window for the peak force (s).
    pub first_contact_window: f64,
    /// A run whose `‖e‖` ever exceeds this (m) is reported unbounded.
    pub bounded_error: f64,
}

/// The accumulator: O(1) work and no allocation per sample except one pre-reserved `f64` for
/// the command percentile.
#[derive(Debug, Clone)]
pub struct Metrics<const N: usize> {
    cfg: MetricsConfig,
    target: Option<ImpedanceTarget<N>>,
    samples: usize,
    free: (usize, f64, f64),
    contact: (usize, f64),
    residual_sq: f64,
    force_sq: f64,
    first_contact: Option<f64>,
    was_in_contact: bool,
    contact_onsets: usize,
    peak_force: f64,
    max_error: f64,
    max_command: f64,
    commands: Vec<f64>,
    final_weight_norm: Option<f64>,
    max_z: f64,
    max_eta: f64,
}

/// The finished metrics of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunMetrics {
    /// RMS of `‖e‖` in free space after the transient (m); null without such samples.
    pub tracking_rms_free_m: Option<f64>,
    /// Max of `‖e‖` in free space after the transient (m).
    pub tracking_max_free_m: Option<f64>,
    /// RMS of `‖e‖` in contact (m); null without contact.
    pub tracking_rms_contact_m: Option<f64>,
    /// `RMS ‖D_d ė + K_d e + τ_f‖ / RMS ‖τ_f‖` in contact; null without contact or target.
    pub impedance_residual_rel: Option<f64>,
    /// Max `‖τ_f‖` in the first-contact window (N); null without contact.
    pub peak_force_first_contact_n: Option<f64>,
    /// Time of the first contact sample (s).
    pub first_contact_s: Option<f64>,
    /// Max `|τ_i|` over the run.
    pub max_command: f64,
    /// 99th percentile of `max_i |τ_i|` over the samples.
    pub command_p99: f64,
    /// Fraction of samples in contact.
    pub contact_fraction: f64,
    /// Samples in contact whose previous sample was out of contact.
    pub contact_onsets: usize,
    /// Max `‖e‖` over the run (m).
    pub max_error_m: f64,
    /// Max `‖z‖` over the run.
    pub max_z: f64,
    /// Max `‖η‖` over the run (0 for a rigid actuator).
    pub max_eta: f64,
    /// `sqrt(‖Ŵ_M‖² + ‖Ŵ_C‖² + ‖Ŵ_G‖²)` at the end; null for model-based laws.
    pub final_weight_norm: Option<f64>,
    /// Control samples taken.
    pub samples: usize,
}

impl<const N: usize> Metrics<N> {
    /// An empty accumulator for a run of up to `steps` samples; `target` gives `D_d, K_d` of
    /// the residual.
    pub fn new(cfg: MetricsConfig, target: Option<ImpedanceTarget<N>>, steps: usize) -> Self {
        Self {
            cfg,
            target,
            samples: 0,
            free: (0, 0.0, 0.0),
            contact: (0, 0.0),
            residual_sq: 0.0,
            force_sq: 0.0,
            first_contact: None,
            was_in_contact: false,
            contact_onsets: 0,
            peak_force: 0.0,
            max_error: 0.0,
            max_command: 0.0,
            commands: Vec::with_capacity(steps),
            final_weight_norm: None,
            max_z: 0.0,
            max_eta: 0.0,
        }
    }

    /// Whether the run stayed within the error bound.
    pub fn within_bound(&self) -> bool {
        self.max_error <= self.cfg.bounded_error
    }

    /// The metrics so far.
    pub fn finish(mut self) -> RunMetrics {
        let rms = |n: usize, sum: f64| (n > 0).then(|| (sum / n as f64).sqrt());
        let command_p99 = if self.commands.is_empty() {
            0.0
        } else {
            let i = ((self.commands.len() - 1) as f64 * 0.99).round() as usize;
            *self.commands.select_nth_unstable_by(i, f64::total_cmp).1
        };
        let in_contact = self.contact.0 > 0;
        RunMetrics {
            tracking_rms_free_m: rms(self.free.0, self.free.1),
            tracking_max_free_m: (self.free.0 > 0).then_some(self.free.2),
            tracking_rms_contact_m: rms(self.contact.0, self.contact.1),
            impedance_residual_rel: (in_contact && self.target.is_some() && self.force_sq > 0.0)
                .then(|| (self.residual_sq / self.force_sq).sqrt()),
            peak_force_first_contact_n: self.first_contact.map(|_| self.peak_force),
            first_contact_s: self.first_contact,
            max_command: self.max_command,
            command_p99,
            contact_fraction: if self.samples == 0 {
                0.0
            } else {
                self.contact.0 as f64 / self.samples as f64
            },
            contact_onsets: self.contact_onsets,
            max_error_m: self.max_error,
            max_z: self.max_z,
            max_eta: self.max_eta,
            final_weight_norm: self.final_weight_norm,
            samples: self.samples,
        }
    }
}

impl<const N: usize> Observer<N> for Metrics<N> {
    fn observe(&mut self, s: &LoopSample<'_, N>) {
        let e = s.truth.q - s.reference.q;
        let e_dot = s.truth.qd - s.reference.qd;
        let force = s.contact.force;
        let err = e.norm();
        self.samples += 1;
        self.max_error = self.max_error.max(err);
        if s.contact.in_contact && !self.was_in_contact {
            self.contact_onsets += 1;
        }
        self.was_in_contact = s.contact.in_contact;
        if s.contact.in_contact {
            self.contact.0 += 1;
            self.contact.1 += err * err;
            if let Some(target) = &self.target {
                self.residual_sq += target.residual(&e, &e_dot, &force).norm_squared();
                self.force_sq += force.norm_squared();
            }
            let t_c = *self.first_contact.get_or_insert(s.t);
            if s.t <= t_c + self.cfg.first_contact_window {
                self.peak_force = self.peak_force.max(force.norm());
            }
        } else if s.t >= self.cfg.transient {
            self.free.0 += 1;
            self.free.1 += err * err;
            self.free.2 = self.free.2.max(err);
        }
        let command = s.command.amax();
        self.max_command = self.max_command.max(command);
        if self.commands.len() < self.commands.capacity() {
            self.commands.push(command);
        }
        let d = s.diagnostics;
        self.max_z = self.max_z.max(d.z.norm());
        self.max_eta = self.max_eta.max(d.eta.norm());
        self.final_weight_norm = d
            .weight_norms
            .map(|w| w.iter().map(|v| v * v).sum::<f64>().sqrt());
    }
}
