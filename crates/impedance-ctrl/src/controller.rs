//! The impedance controller: one type for every law, generic over its link compensation.
//!
//! | actuator | form | virtual control `ϑ_d` (raw) | command `τ` |
//! |---|---|---|---|
//! | SEA | consistent | `q_a + K_p⁻¹ Jᵀ(h + τ_f − K_1 z + r_z)` | `K_p(ϑ − q_a) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃` |
//! | SEA | literal (A9, A15) | `K_p⁻¹(−K_1 z + τ_f + h) + q_d + e(0) − β ∫(e − ϑ̃)` | `−K_2 η + M_p(ϑ̈_d − β ϑ̃̇) − c z + τ_f + h + r_η` |
//! | rigid | consistent | — | `h + τ_f − K_1 z + r_z` |
//! | rigid | literal | — | `h + τ_f − c z + r_z` |
//!
//! with `h = M Ȧ + C A + G` from the compensation (model or NN), `c = I` (A15 as printed) or
//! `K_1` (derived), `r_s = −K_q ψ(s)` the robust term, and `ϑ_d, ϑ̇_d, ϑ̈_d` from the command
//! filter. NN weights adapt on `η` in the literal SEA law and on `z` otherwise
//! ([`docs/math.md`](crate::math) §3–§4). With a contact-onset schedule ([`crate::ContactOnset`]) the
//! consistent laws use `K_1(t)` in place of `K_1` ([`docs/math.md`](crate::math) §3.5).
//!
//! `q_a` is where the SEA's spring meets the link in actuator coordinates and `Jᵀ` maps task
//! forces to actuator forces ([`Measurement::sea_link_position`],
//! [`Measurement::sea_actuator_force`]): `q_a = q`, `Jᵀ = I` for the paper's task-level SEA;
//! `q_a = q_j`, the joint Jacobian's `Jᵀ` for one SEA per joint (a
//! [`crate::Transmission`]). The literal law is defined for the task-level SEA only.

use nalgebra::{SMatrix, SVector};

use crate::ControlError;
use crate::command_filter::CommandFilter;
use crate::compensation::{Adaptation, CompensationInput, LinkCompensation};
use crate::config::{ControllerParams, Form, SeaModel};
use crate::impedance::ForceRate;
use crate::signals::{Diagnostics, Measurement, Reference, finite};
use crate::start_blend::StartBlend;

/// The controller's evolving state, replaced as a whole at the end of a successful step.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LoopState<const N: usize> {
    force_rate: ForceRate<N>,
    filter: CommandFilter<N>,
    /// `e(0)`, captured at the first step (A9).
    e0: Option<SVector<f64, N>>,
    /// `∫(e − ϑ̃) dt` of A9.
    integral_e: SVector<f64, N>,
    /// `∫(z − η) dt` of the literal Lyapunov function A1.
    integral_z: SVector<f64, N>,
    /// The soft start, if configured.
    blend: Option<StartBlend<N>>,
    /// Time in contact since the onset ([`crate::ContactOnset::clock`]); `None` out of contact
    /// or without a schedule.
    contact_clock: Option<f64>,
}

/// An impedance controller with link compensation `L` on `N` coordinates.
#[derive(Debug, Clone)]
pub struct ImpedanceController<L, const N: usize> {
    params: ControllerParams<N>,
    compensation: L,
    state: LoopState<N>,
    diagnostics: Diagnostics<N>,
}

/// Everything one step computes before it is committed.
struct StepResult<const N: usize> {
    command: SVector<f64, N>,
    state: LoopState<N>,
    diagnostics: Diagnostics<N>,
}

impl<L: LinkCompensation<N>, const N: usize> ImpedanceController<L, N> {
    /// A controller from validated parameters and a compensation.
    pub fn new(params: ControllerParams<N>, compensation: L) -> Self {
        Self {
            state: LoopState {
                force_rate: ForceRate::new(params.force_rate_time_constant),
                filter: {
                    let f = CommandFilter::new(params.filter.omega, params.filter.zeta);
                    match params.filter.acceleration_limit {
                        Some(a) => f
                            .with_acceleration_limit(a)
                            .with_acceleration_feedforward(params.filter.acceleration_feedforward),
                        None => f,
                    }
                },
                e0: None,
                integral_e: SVector::zeros(),
                integral_z: SVector::zeros(),
                blend: params.start_blend.map(StartBlend::new),
                contact_clock: None,
            },
            params,
            compensation,
            diagnostics: Diagnostics::default(),
        }
    }

    /// The validated parameters.
    pub fn params(&self) -> &ControllerParams<N> {
        &self.params
    }

    /// The link compensation (e.g. to read or save NN weights).
    pub fn compensation(&self) -> &L {
        &self.compensation
    }

    /// Mutable access to the link compensation (e.g. to load NN weights).
    pub fn compensation_mut(&mut self) -> &mut L {
        &mut self.compensation
    }

    /// Signals of the last successful step.
    pub fn diagnostics(&self) -> &Diagnostics<N> {
        &self.diagnostics
    }

    /// Where the SEA's actuator should start so that `ϑ̃(0) = 0`: the virtual control `ϑ_d(0)`
    /// at the first sample, in actuator coordinates. Of `m.actuator` only the transmission is
    /// read (`ϑ`, `ϑ̇` are not; `None` means the task-level SEA). `None` for a rigid actuator.
    /// Changes no state.
    pub fn initial_actuator_position(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<Option<SVector<f64, N>>, ControlError> {
        let Some(sea) = self.params.sea else {
            return Ok(None);
        };
        check_inputs(m, r, dt)?;
        self.check_coordinates(m)?;
        let m = &self.law_view(m);
        let (r, _) = self.shaped_reference(m, r, dt);
        let link = self.link_signals(m, &r, dt);
        let estimate = self.compensation.evaluate(&link.input, None)?;
        // At t = 0 both forms agree: A9 gives K_p⁻¹(…) + q_d + e(0) = q + K_p⁻¹(…), with
        // the link gain of the first step.
        let (k1, _) = self.link_gain(m, dt);
        Ok(Some(consistent_virtual_control(
            &sea,
            &m.sea_link_position(),
            &m.sea_actuator_force(&(estimate.h + m.force - k1 * link.z)),
        )))
    }

    /// One control step: measurement and reference at `t_k`, sample time `dt` → command `τ`
    /// to hold over `[t_k, t_k + dt)`. Allocates nothing. On error the state is untouched
    /// (except NN weights when the output turns out non-finite after adaptation).
    pub fn step(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        check_inputs(m, r, dt)?;
        self.check_coordinates(m)?;
        let law_m = self.law_view(m);
        let (r, blend) = self.shaped_reference(&law_m, r, dt);
        let mut result = match self.params.sea {
            Some(sea) => self.sea_step(&sea, &law_m, &r, dt)?,
            None => self.rigid_step(&law_m, &r, dt)?,
        };
        let d = &mut result.diagnostics;
        d.impedance_residual = self.params.target.residual(&d.e, &d.e_dot, &m.force);
        result.state.blend = blend;
        self.state = result.state;
        self.diagnostics = result.diagnostics;
        Ok(result.command)
    }

    /// The reference the law tracks (soft start, if configured) and the blend after the step.
    fn shaped_reference(
        &self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> (Reference<N>, Option<StartBlend<N>>) {
        match self.state.blend {
            Some(b) => {
                let (shaped, next) = b.shape(m, r, dt);
                (shaped, Some(next))
            }
            None => (*r, None),
        }
    }

    /// Refuses a joint transmission for the literal SEA law (A9 is defined in task
    /// coordinates only, [`docs/math.md`](crate::math) §3.1).
    fn check_coordinates(&self, m: &Measurement<N>) -> Result<(), ControlError> {
        let literal_sea = self.params.sea.is_some() && self.params.form == Form::Literal;
        if literal_sea && m.transmission().is_some() {
            return Err(ControlError::LiteralNeedsTaskLevelSea);
        }
        Ok(())
    }

    /// The measurement as the law sees it: without the force when force feedback is off.
    fn law_view(&self, m: &Measurement<N>) -> Measurement<N> {
        if self.params.force_feedback {
            *m
        } else {
            Measurement {
                force: SVector::zeros(),
                ..*m
            }
        }
    }

    /// The link-side signals `e, ė, A, Ȧ, z` and the next force-rate state.
    fn link_signals(&self, m: &Measurement<N>, r: &Reference<N>, dt: f64) -> LinkSignals<N> {
        let target = &self.params.target;
        let e = m.q - r.q;
        let e_dot = m.qd - r.qd;
        let (rate, force_rate) = self.state.force_rate.estimate(&m.force, dt);
        let a = r.qd - target.t * e + target.tau_rl(&m.force);
        let a_dot = r.qdd - target.t * e_dot + target.tau_rl(&rate);
        LinkSignals {
            e,
            e_dot,
            z: m.qd - a,
            input: CompensationInput {
                q: m.q,
                qd: m.qd,
                a,
                a_dot,
            },
            force_rate,
        }
    }

    /// The link gain of this step and the contact clock after it: `K_1`, or for the
    /// consistent laws with a contact-onset schedule, `K_1(t)` ([`crate::ContactOnset`]).
    fn link_gain(&self, m: &Measurement<N>, dt: f64) -> (SMatrix<f64, N, N>, Option<f64>) {
        let p = &self.params;
        match (&p.contact_onset, p.form) {
            (Some(onset), Form::Consistent) => {
                let clock = onset.clock(&m.force, self.state.contact_clock, dt);
                (onset.gain(&p.k1, clock), clock)
            }
            _ => (p.k1, None),
        }
    }

    fn robust(&self, s: &SVector<f64, N>) -> SVector<f64, N> {
        self.params
            .robust
            .map_or_else(SVector::zeros, |r| r.term(s))
    }

    fn sea_step(
        &mut self,
        sea: &SeaModel<N>,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<StepResult<N>, ControlError> {
        let act = m.actuator.ok_or(ControlError::MissingActuatorState)?;
        let p = self.params;
        let link = self.link_signals(m, r, dt);
        let (kp, mp) = (sea.sea.stiffness(), sea.sea.inertia());
        let mut state = self.state;
        state.force_rate = link.force_rate;
        let e0 = *state.e0.get_or_insert(link.e);
        if state.filter.current().is_none() {
            let start = self
                .initial_actuator_position(m, r, dt)?
                .expect("an SEA law has an actuator");
            state.filter = state.filter.started_at(&start);
        }
        let (theta_d, theta_d_dot) = state.filter.current().expect("started above");
        let theta_tilde = act.theta - theta_d;
        let theta_tilde_dot = act.theta_dot - theta_d_dot;
        let eta = theta_tilde_dot + theta_tilde * p.beta;
        let signal = match p.form {
            Form::Consistent => link.z,
            Form::Literal => eta,
        };
        let estimate = self
            .compensation
            .evaluate(&link.input, Some(&Adaptation { signal, dt }))?;
        let link_position = m.sea_link_position();
        let (k1, contact_clock) = self.link_gain(m, dt);
        state.contact_clock = contact_clock;
        let raw = match p.form {
            Form::Consistent => consistent_virtual_control(
                sea,
                &link_position,
                &m.sea_actuator_force(&(estimate.h + m.force - k1 * link.z + self.robust(&link.z))),
            ),
            Form::Literal => {
                sea.stiffness_inv * (estimate.h + m.force - p.k1 * link.z) + r.q + e0
                    - state.integral_e * p.beta
            }
        };
        let (out, filter) = state.filter.advance(&raw, dt);
        state.filter = filter;
        let command = match p.form {
            Form::Consistent => consistent_sea_command(
                &p,
                sea,
                &ActuatorErrors {
                    theta: act.theta,
                    theta_tilde,
                    theta_tilde_dot,
                    theta_d_ddot: out.acceleration,
                },
                &link_position,
            ),
            Form::Literal => {
                mp * (out.acceleration - theta_tilde_dot * p.beta)
                    - p.k2 * eta
                    - p.literal_z_gain * link.z
                    + m.force
                    + estimate.h
                    + self.robust(&eta)
            }
        };
        let lyapunov = estimate.inertia.map(|inertia| {
            let link_energy = 0.5 * link.z.dot(&(inertia * link.z));
            let actuator_energy = 0.5 * eta.dot(&(mp * eta));
            link_energy
                + actuator_energy
                + match p.form {
                    Form::Consistent => 0.5 * theta_tilde.dot(&(p.p * theta_tilde)),
                    Form::Literal => 0.5 * state.integral_z.dot(&(kp * state.integral_z)),
                }
        });
        state.integral_e += (link.e - theta_tilde) * dt;
        state.integral_z += (link.z - eta) * dt;
        let diagnostics = Diagnostics {
            eta,
            theta_d,
            theta_d_raw: raw,
            theta_tilde,
            lyapunov,
            ..self.base_diagnostics(&link)
        };
        self.finish(command, state, diagnostics)
    }

    fn rigid_step(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<StepResult<N>, ControlError> {
        let p = self.params;
        let link = self.link_signals(m, r, dt);
        let estimate = self
            .compensation
            .evaluate(&link.input, Some(&Adaptation { signal: link.z, dt }))?;
        let (k1, contact_clock) = self.link_gain(m, dt);
        let z_gain = match p.form {
            Form::Consistent => k1,
            Form::Literal => p.literal_z_gain,
        };
        let command = estimate.h + m.force - z_gain * link.z + self.robust(&link.z);
        let mut state = self.state;
        state.force_rate = link.force_rate;
        state.contact_clock = contact_clock;
        let diagnostics = Diagnostics {
            lyapunov: estimate
                .inertia
                .map(|inertia| 0.5 * link.z.dot(&(inertia * link.z))),
            ..self.base_diagnostics(&link)
        };
        self.finish(command, state, diagnostics)
    }

    /// Diagnostics common to every law (the impedance residual is set by `step`, with the
    /// measured force).
    fn base_diagnostics(&self, link: &LinkSignals<N>) -> Diagnostics<N> {
        Diagnostics {
            e: link.e,
            e_dot: link.e_dot,
            z: link.z,
            weight_norms: self.compensation.weight_norms(),
            ..Diagnostics::default()
        }
    }

    /// Applies the output limit and checks the command.
    fn finish(
        &self,
        command: SVector<f64, N>,
        state: LoopState<N>,
        mut diagnostics: Diagnostics<N>,
    ) -> Result<StepResult<N>, ControlError> {
        if !finite(&command) {
            return Err(ControlError::NonFiniteOutput);
        }
        diagnostics.command_unsaturated = command;
        let command = match self.params.output_limit {
            Some(limit) => {
                let clipped = command.map(|v| v.clamp(-limit, limit));
                diagnostics.saturated = clipped != command;
                clipped
            }
            None => command,
        };
        Ok(StepResult {
            command,
            state,
            diagnostics,
        })
    }
}

/// The actuator-side signals of the SEA laws at one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorErrors<const N: usize> {
    /// Measured actuator coordinates `ϑ`.
    pub theta: SVector<f64, N>,
    /// `ϑ̃ = ϑ − ϑ_d`.
    pub theta_tilde: SVector<f64, N>,
    /// `ϑ̃̇ = ϑ̇ − ϑ̇_d`.
    pub theta_tilde_dot: SVector<f64, N>,
    /// `ϑ̈_d`.
    pub theta_d_ddot: SVector<f64, N>,
}

/// Virtual control of the consistent law in actuator coordinates, `ϑ_d = q_a + K_p⁻¹ u_a`
/// ([`docs/math.md`](crate::math) §3.2). `q_a` is where the spring meets the link and `u_a` the actuator-side
/// force the link should receive: `u_a = Jᵀ u_x` with `u_x = h + τ_f − K_1 z` (plus the robust
/// term), exactly the command of the rigid law. For the paper's task-level SEA `q_a = x` and
/// `u_a = u_x`; for one SEA per joint `q_a = q_j` and `J` the arm's Jacobian
/// ([`Measurement::sea_link_position`], [`Measurement::sea_actuator_force`]). With `ϑ = ϑ_d`
/// the springs deliver `K_p(ϑ_d − q_a) = u_a`: the SEA law reduces to the rigid law.
pub fn consistent_virtual_control<const N: usize>(
    sea: &SeaModel<N>,
    q_a: &SVector<f64, N>,
    u_a: &SVector<f64, N>,
) -> SVector<f64, N> {
    q_a + sea.stiffness_inv * u_a
}

/// Command of the consistent SEA law in actuator coordinates ([`docs/math.md`](crate::math) §3.2):
/// `τ = K_p(ϑ − q_a) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃` with `η = ϑ̃̇ + β ϑ̃`, which gives
/// `M_p η̇ = −K_2 η − P ϑ̃` on the actuator `M_p ϑ̈ + K_p(ϑ − q_a) = τ`; `q_a` is the link
/// position in actuator coordinates (`x` for the task-level SEA, `q_j` for joint SEAs).
pub fn consistent_sea_command<const N: usize>(
    p: &ControllerParams<N>,
    sea: &SeaModel<N>,
    a: &ActuatorErrors<N>,
    q_a: &SVector<f64, N>,
) -> SVector<f64, N> {
    let eta = a.theta_tilde_dot + a.theta_tilde * p.beta;
    sea.sea.stiffness() * (a.theta - q_a)
        + sea.sea.inertia() * (a.theta_d_ddot - a.theta_tilde_dot * p.beta)
        - p.k2 * eta
        - p.p * a.theta_tilde
}

/// Link-side signals of one step.
struct LinkSignals<const N: usize> {
    e: SVector<f64, N>,
    e_dot: SVector<f64, N>,
    z: SVector<f64, N>,
    input: CompensationInput<N>,
    force_rate: ForceRate<N>,
}

/// Rejects non-finite measurements and references and a non-positive or non-finite `dt`.
fn check_inputs<const N: usize>(
    m: &Measurement<N>,
    r: &Reference<N>,
    dt: f64,
) -> Result<(), ControlError> {
    let checks = [
        (finite(&m.q), "measurement.q"),
        (finite(&m.qd), "measurement.qd"),
        (finite(&m.force), "measurement.force"),
        (
            m.actuator
                .is_none_or(|a| finite(&a.theta) && finite(&a.theta_dot)),
            "measurement.actuator",
        ),
        (
            m.transmission()
                .is_none_or(|t| finite(&t.link_position) && finite(&t.jacobian)),
            "measurement.actuator.transmission",
        ),
        (finite(&r.q), "reference.q"),
        (finite(&r.qd), "reference.qd"),
        (finite(&r.qdd), "reference.qdd"),
        (dt.is_finite() && dt > 0.0, "dt"),
    ];
    match checks.iter().find(|(ok, _)| !ok) {
        Some((_, field)) => Err(ControlError::BadInput { field }),
        None => Ok(()),
    }
}
