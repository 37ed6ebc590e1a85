//! Run metrics, accumulated from every control sample (never from a decimated trace).
//!
//! With `e = x − x_d`, `ė = ẋ − ẋ_d`, `τ_f` the exact interaction force and `τ` the command:
//!
//! - free-space tracking: RMS and max of `‖e‖` over samples out of contact after a transient;
//! - contact tracking: RMS of `‖e‖` over samples in contact;
//! - impedance residual: `RMS ‖D_d ė + K_d e + τ_f‖ / RMS ‖τ_f‖` over samples in contact (0 on
//!   the target impedance `D_d ė + K_d e = −τ_f`, `docs/math.md` §2);
//! - impact, over the first `impact_window` seconds of every contact (`t_on` its first
//!   sample): the peak `‖τ_f‖`, the peak force rate `‖τ_f(t_k) − τ_f(t_{k−1})‖/Δ`, and the
//!   impact energy, the largest work the robot does on the environment since the onset,
//!   `max_t ∫_{t_on}^{t} τ_f · ẋ dt` (`τ_f` is the force on the environment; the rectangle
//!   rule over the samples): the kinetic energy the contact takes out of the robot, stored in
//!   an undamped wall, dissipated in a damped one. For the first contact and the largest over
//!   all contacts;
//! - contact onsets: samples in contact whose previous sample was not, and the onsets of the
//!   desired path itself (its entries into the wall): a robot that bounces off the wall makes
//!   more onsets than its path;
//! - effort, on `|τ|_∞ = max_i |τ_i|`: the peak, the RMS, the 99th percentile over the run and
//!   over the contact samples, the share of samples at the actuator's limit (where there is
//!   one), and the range of the spring deflection `‖ϑ − x‖` (`‖ϑ − q‖` on joint SEAs).
//!
//! A run is **stable** ([`Metrics::instability`]) when every value stayed finite, its
//! free-space error after the transient stayed within `divergence_error`, its command within
//! `divergence_command_multiple` times the actuator's limit (where there is one), and it lost
//! contact at most once per entry of its path into the wall.

use impedance_ctrl::ImpedanceTarget;
use nalgebra::SVector;
use sea_dynamics::Wall;
use serde::{Deserialize, Serialize};

use crate::closed_loop::{LoopSample, Observer};

/// What the metrics need besides the samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MetricsConfig {
    /// Free-space samples before this time (s) are a transient and not counted.
    pub transient: f64,
    /// Length of each contact's impact window (s): the peak force, force rate and impact
    /// energy are taken over it.
    #[serde(default = "default_impact_window")]
    pub impact_window: f64,
    /// A run whose free-space error after the transient exceeds this (m) has diverged.
    #[serde(default = "default_divergence_error")]
    pub divergence_error: f64,
    /// A run whose command exceeds this multiple of the actuator's limit
    /// (`controller.output_limit`, where set) has diverged.
    #[serde(default = "default_divergence_command_multiple")]
    pub divergence_command_multiple: f64,
}

fn default_impact_window() -> f64 {
    0.05
}

fn default_divergence_error() -> f64 {
    0.1
}

fn default_divergence_command_multiple() -> f64 {
    10.0
}

/// Peak force, peak force rate and impact energy of one impact window.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Impact {
    /// Peak `‖τ_f‖` (N).
    pub peak_force_n: f64,
    /// Peak `‖Δτ_f‖/Δ` (N/s).
    pub peak_force_rate_n_s: f64,
    /// Largest work done on the environment since the onset (J).
    pub energy_j: f64,
}

impl Impact {
    /// The entry-wise maximum of two windows.
    fn max(self, other: Impact) -> Impact {
        Impact {
            peak_force_n: self.peak_force_n.max(other.peak_force_n),
            peak_force_rate_n_s: self.peak_force_rate_n_s.max(other.peak_force_rate_n_s),
            energy_j: self.energy_j.max(other.energy_j),
        }
    }
}

/// The accumulator: O(1) work and no allocation per sample except two pre-reserved `f64`
/// buffers for the command percentiles.
#[derive(Debug, Clone)]
pub struct Metrics<const N: usize> {
    cfg: MetricsConfig,
    target: Option<ImpedanceTarget<N>>,
    wall: Option<Wall<N>>,
    actuator_limit: Option<f64>,
    samples: usize,
    free: (usize, f64, f64),
    contact: (usize, f64),
    residual_sq: f64,
    force_sq: f64,
    first_contact: Option<f64>,
    was_in_contact: bool,
    contact_onsets: usize,
    reference_inside: bool,
    reference_onsets: usize,
    /// The open impact window: its onset time, work so far, and figures.
    window: Option<(f64, f64, Impact)>,
    first_impact: Option<Impact>,
    impact: Option<Impact>,
    last_force: Option<(f64, SVector<f64, N>)>,
    max_error: f64,
    max_command: f64,
    command_sq: f64,
    saturated: usize,
    commands: Vec<f64>,
    contact_commands: Vec<f64>,
    deflection: Option<(f64, f64)>,
    finite: bool,
    final_weight_norm: Option<f64>,
    max_z: f64,
    max_eta: f64,
}

/// The finished metrics of one run.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RunMetrics {
    /// RMS of `‖e‖` in free space after the transient (m); null without such samples.
    pub tracking_rms_free_m: Option<f64>,
    /// Max of `‖e‖` in free space after the transient (m).
    pub tracking_max_free_m: Option<f64>,
    /// RMS of `‖e‖` in contact (m); null without contact.
    pub tracking_rms_contact_m: Option<f64>,
    /// `RMS ‖D_d ė + K_d e + τ_f‖ / RMS ‖τ_f‖` in contact; null without contact or target.
    pub impedance_residual_rel: Option<f64>,
    /// Time of the first contact sample (s).
    pub first_contact_s: Option<f64>,
    /// The first contact's impact window; null without contact.
    pub first_impact: Option<Impact>,
    /// The largest figures over every contact's impact window; null without contact.
    pub impact: Option<Impact>,
    /// Max `|τ|_∞` over the run.
    pub max_command: f64,
    /// 99th percentile of `|τ|_∞` over the samples.
    pub command_p99: f64,
    /// RMS of `|τ|_∞` over the samples.
    pub command_rms: f64,
    /// 99th percentile of `|τ|_∞` over the samples in contact; null without contact.
    pub command_p99_contact: Option<f64>,
    /// Share of samples with `|τ|_∞` at the actuator's limit; null without a limit.
    pub saturation_fraction: Option<f64>,
    /// Max minus min of the spring deflection `‖ϑ − x‖` (m; rad on joint SEAs); null without
    /// an SEA.
    pub spring_deflection_range: Option<f64>,
    /// Fraction of samples in contact.
    pub contact_fraction: f64,
    /// Samples in contact whose previous sample was out of contact.
    pub contact_onsets: usize,
    /// Entries of the desired path into the wall; null without a wall.
    pub reference_contact_onsets: Option<usize>,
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

/// The `p`-quantile (nearest rank) of `values`, reordering them; 0 when empty.
fn quantile(values: &mut [f64], p: f64) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    let i = ((values.len() - 1) as f64 * p).round() as usize;
    *values.select_nth_unstable_by(i, f64::total_cmp).1
}

impl<const N: usize> Metrics<N> {
    /// An empty accumulator for a run of up to `steps` samples; `target` gives `D_d, K_d` of
    /// the residual.
    pub fn new(cfg: MetricsConfig, target: Option<ImpedanceTarget<N>>, steps: usize) -> Self {
        Self {
            cfg,
            target,
            wall: None,
            actuator_limit: None,
            samples: 0,
            free: (0, 0.0, 0.0),
            contact: (0, 0.0),
            residual_sq: 0.0,
            force_sq: 0.0,
            first_contact: None,
            was_in_contact: false,
            contact_onsets: 0,
            reference_inside: false,
            reference_onsets: 0,
            window: None,
            first_impact: None,
            impact: None,
            last_force: None,
            max_error: 0.0,
            max_command: 0.0,
            command_sq: 0.0,
            saturated: 0,
            commands: Vec::with_capacity(steps),
            contact_commands: Vec::with_capacity(steps),
            deflection: None,
            finite: true,
            final_weight_norm: None,
            max_z: 0.0,
            max_eta: 0.0,
        }
    }

    /// Counts the desired path's entries into `wall` (for "no repeated loss of contact").
    pub fn against(mut self, wall: Wall<N>) -> Self {
        self.wall = Some(wall);
        self
    }

    /// The actuator's limit on `|τ_i|` (saturation share, divergence of the command).
    pub fn with_actuator_limit(mut self, limit: Option<f64>) -> Self {
        self.actuator_limit = limit;
        self
    }

    /// Why the run so far is not stable, `None` when it is (see the module docs).
    pub fn instability(&self) -> Option<String> {
        if !self.finite {
            return Some("a non-finite state, force or command".to_owned());
        }
        if self.free.2 > self.cfg.divergence_error {
            return Some(format!(
                "free-space error {:.3} m after the transient > {} m",
                self.free.2, self.cfg.divergence_error
            ));
        }
        if let Some(limit) = self.actuator_limit {
            let bound = self.cfg.divergence_command_multiple * limit;
            if self.max_command > bound {
                return Some(format!(
                    "command {:.4e} > {} x the actuator limit {limit}",
                    self.max_command, self.cfg.divergence_command_multiple
                ));
            }
        }
        if self.wall.is_some() && self.contact_onsets > 2 * self.reference_onsets.max(1) {
            return Some(format!(
                "{} contact onsets, more than twice the desired path's {}",
                self.contact_onsets, self.reference_onsets
            ));
        }
        None
    }

    /// The metrics so far.
    pub fn finish(mut self) -> RunMetrics {
        let rms = |n: usize, sum: f64| (n > 0).then(|| (sum / n as f64).sqrt());
        self.close_window();
        let in_contact = self.contact.0 > 0;
        let n = self.samples.max(1) as f64;
        RunMetrics {
            tracking_rms_free_m: rms(self.free.0, self.free.1),
            tracking_max_free_m: (self.free.0 > 0).then_some(self.free.2),
            tracking_rms_contact_m: rms(self.contact.0, self.contact.1),
            impedance_residual_rel: (in_contact && self.target.is_some() && self.force_sq > 0.0)
                .then(|| (self.residual_sq / self.force_sq).sqrt()),
            first_contact_s: self.first_contact,
            first_impact: self.first_impact,
            impact: self.impact,
            max_command: self.max_command,
            command_p99: quantile(&mut self.commands, 0.99),
            command_rms: (self.command_sq / n).sqrt(),
            command_p99_contact: in_contact.then(|| quantile(&mut self.contact_commands, 0.99)),
            saturation_fraction: self.actuator_limit.map(|_| self.saturated as f64 / n),
            spring_deflection_range: self.deflection.map(|(lo, hi)| hi - lo),
            contact_fraction: self.contact.0 as f64 / n,
            contact_onsets: self.contact_onsets,
            reference_contact_onsets: self.wall.map(|_| self.reference_onsets),
            max_error_m: self.max_error,
            max_z: self.max_z,
            max_eta: self.max_eta,
            final_weight_norm: self.final_weight_norm,
            samples: self.samples,
        }
    }

    /// Ends the open impact window, if any, into the first and the largest impact.
    fn close_window(&mut self) {
        if let Some((_, _, w)) = self.window.take() {
            self.first_impact.get_or_insert(w);
            self.impact = Some(self.impact.map_or(w, |i| i.max(w)));
        }
    }

    /// The impact figures of sample `s` (in contact or not) while a window is open.
    fn track_impact(&mut self, s: &LoopSample<'_, N>) {
        let force = s.contact.force;
        let rate = match self.last_force {
            Some((t0, f0)) if s.t > t0 => (force - f0).norm() / (s.t - t0),
            _ => 0.0,
        };
        let dt = self.last_force.map_or(0.0, |(t0, _)| s.t - t0);
        if let Some((t_on, work, w)) = &mut self.window {
            if s.t > *t_on + self.cfg.impact_window {
                self.close_window();
            } else {
                *work += force.dot(&s.truth.x_dot) * dt;
                w.peak_force_n = w.peak_force_n.max(force.norm());
                w.peak_force_rate_n_s = w.peak_force_rate_n_s.max(rate);
                w.energy_j = w.energy_j.max(*work);
            }
        }
        self.last_force = Some((s.t, force));
    }
}

impl<const N: usize> Observer<N> for Metrics<N> {
    fn observe(&mut self, s: &LoopSample<'_, N>) {
        let e = s.truth.x - s.reference.x;
        let e_dot = s.truth.x_dot - s.reference.x_dot;
        let force = s.contact.force;
        let err = e.norm();
        let command = s.command.amax();
        self.finite &= err.is_finite() && e_dot.norm().is_finite() && force.norm().is_finite();
        self.finite &= command.is_finite();
        self.samples += 1;
        self.max_error = self.max_error.max(err);
        if let Some(wall) = &self.wall {
            let inside = wall.penetration(&s.reference.x) > 0.0;
            if inside && !self.reference_inside {
                self.reference_onsets += 1;
            }
            self.reference_inside = inside;
        }
        if s.contact.in_contact && !self.was_in_contact {
            self.contact_onsets += 1;
            self.close_window();
            self.window = Some((s.t, 0.0, Impact::default()));
        }
        self.was_in_contact = s.contact.in_contact;
        self.track_impact(s);
        if s.contact.in_contact {
            self.contact.0 += 1;
            self.contact.1 += err * err;
            if let Some(target) = &self.target {
                self.residual_sq += target.residual(&e, &e_dot, &force).norm_squared();
                self.force_sq += force.norm_squared();
            }
            self.first_contact.get_or_insert(s.t);
            if self.contact_commands.len() < self.contact_commands.capacity() {
                self.contact_commands.push(command);
            }
        } else if s.t >= self.cfg.transient {
            self.free.0 += 1;
            self.free.1 += err * err;
            self.free.2 = self.free.2.max(err);
        }
        self.max_command = self.max_command.max(command);
        self.command_sq += command * command;
        if self
            .actuator_limit
            .is_some_and(|l| command >= l * (1.0 - 1e-9))
        {
            self.saturated += 1;
        }
        if self.commands.len() < self.commands.capacity() {
            self.commands.push(command);
        }
        if let Some(a) = &s.truth.actuator {
            let link = a.transmission.map_or(s.truth.x, |t| t.link_position);
            let d = (a.theta - link).norm();
            self.deflection = Some(
                self.deflection
                    .map_or((d, d), |(lo, hi)| (lo.min(d), hi.max(d))),
            );
        }
        let d = s.diagnostics;
        self.max_z = self.max_z.max(d.z.norm());
        self.max_eta = self.max_eta.max(d.eta.norm());
        self.final_weight_norm = d
            .weight_norms
            .map(|w| w.iter().map(|v| v * v).sum::<f64>().sqrt());
    }
}

#[cfg(test)]
mod tests {
    use impedance_ctrl::{Diagnostics, Measurement, Reference};
    use nalgebra::Vector1;
    use sea_dynamics::{Contact, Environment};

    use super::*;

    const CFG: MetricsConfig = MetricsConfig {
        transient: 0.0,
        impact_window: 0.05,
        divergence_error: 0.1,
        divergence_command_multiple: 10.0,
    };

    /// Feeds `metrics` the sample at `t` of a 1-D robot at `x` moving at `v` against `wall`,
    /// desired at `x_d`, commanding `tau`.
    fn feed(m: &mut Metrics<1>, wall: &Wall<1>, k: usize, t: f64, x: f64, v: f64, x_d: f64) {
        let (q, qd) = (Vector1::new(x), Vector1::new(v));
        let contact: Contact<1> = wall.contact(&q, &qd);
        let truth = Measurement {
            x: q,
            x_dot: qd,
            actuator: None,
            force: contact.force,
        };
        let command = Vector1::new(1.0);
        m.observe(&LoopSample {
            k,
            t,
            truth: &truth,
            measured: &impedance_ctrl::estimation::RawSample::of(&truth, true),
            contact: &contact,
            reference: &Reference {
                x: Vector1::new(x_d),
                x_dot: Vector1::zeros(),
                x_ddot: Vector1::zeros(),
            },
            command: &command,
            actuated: &crate::rig::Actuated {
                applied: command,
                saturated: false,
                slew_limited: false,
            },
            diagnostics: &Diagnostics::default(),
        });
    }

    fn wall(k: f64) -> Wall<1> {
        Wall::new(Vector1::new(1.0), 0.0, k, 0.0).unwrap()
    }

    /// Pressing into a spring wall `k` at constant speed `v`: over a window `w` the force
    /// grows as `k v t`, so the peak force is `k v w`, the force rate `k v`, and the work
    /// `½ k v² w²`.
    #[test]
    fn impact_figures_match_a_constant_speed_press() {
        let (k, v, dt) = (500.0, 0.2, 1e-4);
        let w = wall(k);
        let mut m = Metrics::new(CFG, None, 2000).against(w);
        for i in 0..2000 {
            let t = i as f64 * dt;
            // The robot crosses the surface at t = 0.05 s and keeps going.
            feed(&mut m, &w, i, t, v * (t - 0.05 + dt / 2.0), v, 0.01);
        }
        let r = m.finish();
        let i = r.first_impact.expect("a contact");
        let (peak, rate, energy) = (k * v * 0.05, k * v, 0.5 * k * v * v * 0.05 * 0.05);
        assert!((i.peak_force_n - peak).abs() < 0.01 * peak, "{i:?}");
        assert!((i.peak_force_rate_n_s - rate).abs() < 0.01 * rate, "{i:?}");
        assert!((i.energy_j - energy).abs() < 0.02 * energy, "{i:?}");
        assert_eq!(r.contact_onsets, 1);
        assert_eq!(r.reference_contact_onsets, Some(1));
    }

    #[test]
    fn a_large_free_space_error_or_chatter_is_unstable() {
        let w = wall(500.0);
        let mut far = Metrics::new(CFG, None, 10).against(w);
        feed(&mut far, &w, 0, 0.0, -0.5, 0.0, -0.3);
        assert!(
            far.instability()
                .is_some_and(|why| why.contains("free-space"))
        );
        let mut near = Metrics::new(CFG, None, 10).against(w);
        feed(&mut near, &w, 0, 0.0, -0.05, 0.0, -0.01);
        assert_eq!(near.instability(), None);
        // The path enters the wall once; the robot touches it three times.
        let mut chatter = Metrics::new(CFG, None, 10).against(w);
        for (k, x) in [-0.01, 0.01, -0.01, 0.01, -0.01, 0.01]
            .into_iter()
            .enumerate()
        {
            feed(&mut chatter, &w, k, k as f64 * 0.01, x, 0.0, 0.02);
        }
        assert!(
            chatter
                .instability()
                .is_some_and(|why| why.contains("onsets"))
        );
    }

    #[test]
    fn a_command_far_beyond_the_actuator_limit_is_unstable() {
        let w = wall(500.0);
        let mut m = Metrics::new(CFG, None, 10).with_actuator_limit(Some(0.05));
        feed(&mut m, &w, 0, 0.0, -0.05, 0.0, -0.05);
        assert!(m.instability().is_some_and(|why| why.contains("command")));
        assert_eq!(m.finish().saturation_fraction, Some(1.0));
    }
}
