//! The impedance controller: one type for every law ([`crate::Law`]), generic over its link
//! compensation.
//!
//! A step is one pipeline, each stage a function of its inputs:
//!
//! 1. **check**: the measurement, reference and `dt` are finite and fit the law;
//! 2. **estimate**: (the place of an estimation stage that turns raw samples into the
//!    measurement; today the measurement is taken as given);
//! 3. **signals**: the reference the law tracks (soft start), the link signals `e, ė, A, Ȧ, z`
//!    and this sample's link gain;
//! 4. **compensation**: `h = M Ȧ + C A + G` from the model or the network, changing nothing;
//! 5. **law**: the command, the adaptation signal and the state after the step
//!    ([`crate::law`]);
//! 6. **commit**: the output check and limit, then the network's adaptation and the new
//!    state, applied only when everything before has succeeded.
//!
//! An error in any stage leaves the controller (network weights included) exactly as it was.

use nalgebra::{SMatrix, SVector};

use crate::ControlError;
use crate::compensation::{Adaptation, LinkCompensation, frozen};
use crate::impedance::ForceRate;
use crate::law::{ActuatorLoop, Law, LawStep, LinkSignals, Signals};
use crate::signals::{Diagnostics, Measurement, Reference, finite};
use crate::start_blend::StartBlend;

/// The controller's evolving state, replaced as a whole when a step commits.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LoopState<const N: usize> {
    force_rate: ForceRate<N>,
    /// The soft start, if configured.
    blend: Option<StartBlend<N>>,
    /// Time in contact since the onset ([`crate::ContactOnset::clock`]); `None` out of contact
    /// or without a schedule.
    contact_clock: Option<f64>,
    /// The SEA laws' state (untouched by the rigid laws).
    actuator: ActuatorLoop<N>,
}

/// An impedance controller with link compensation `L` on `N` coordinates.
#[derive(Debug, Clone)]
pub struct ImpedanceController<L: LinkCompensation<N>, const N: usize> {
    law: Law<N>,
    compensation: L,
    scratch: L::Scratch,
    state: LoopState<N>,
    diagnostics: Diagnostics<N>,
    record_weight_norms: bool,
}

/// The signals stage's output that outlives the law's view of the measurement.
struct Stage<const N: usize> {
    m: Measurement<N>,
    r: Reference<N>,
    link: LinkSignals<N>,
    k1: SMatrix<f64, N, N>,
    contact_clock: Option<f64>,
    blend: Option<StartBlend<N>>,
}

impl<const N: usize> Stage<N> {
    fn signals(&self, dt: f64) -> Signals<'_, N> {
        Signals {
            m: &self.m,
            r: &self.r,
            link: self.link,
            k1: self.k1,
            dt,
        }
    }
}

impl<L: LinkCompensation<N>, const N: usize> ImpedanceController<L, N> {
    /// A controller running `law` with `compensation`.
    pub fn new(law: Law<N>, compensation: L) -> Self {
        let link = law.link();
        Self {
            state: LoopState {
                force_rate: ForceRate::new(link.force_rate_time_constant),
                blend: link.start_blend.map(StartBlend::new),
                contact_clock: None,
                actuator: ActuatorLoop::default(),
            },
            scratch: compensation.scratch(),
            law,
            compensation,
            diagnostics: Diagnostics::default(),
            record_weight_norms: false,
        }
    }

    /// Also records the weight norms of a learning compensation in every step's
    /// [`Diagnostics::weight_norms`] (off by default: one pass over the weights per step).
    pub fn record_weight_norms(mut self, on: bool) -> Self {
        self.record_weight_norms = on;
        self
    }

    /// The validated law.
    pub fn law(&self) -> &Law<N> {
        &self.law
    }

    /// The link compensation (e.g. to read or save NN weights, or
    /// [`crate::Learning::weight_norms`] through [`LinkCompensation::learning`]).
    pub fn compensation(&self) -> &L {
        &self.compensation
    }

    /// Mutable access to the link compensation (e.g. to load NN weights).
    pub fn compensation_mut(&mut self) -> &mut L {
        &mut self.compensation
    }

    /// A copy of the compensation with adaptation off, for a learning compensation (to
    /// replay a run with the learnt weights frozen); `None` for a fixed model.
    pub fn frozen_compensation(&self) -> Option<L>
    where
        L: Clone,
    {
        frozen(&self.compensation)
    }

    /// Signals of the last successful step.
    pub fn diagnostics(&self) -> &Diagnostics<N> {
        &self.diagnostics
    }

    /// Where the SEA's actuator should start so that `ϑ̃(0) = 0`: the virtual control `ϑ_d(0)`
    /// at the first sample, in actuator coordinates. Of `m.actuator` only the transmission is
    /// read (`ϑ`, `ϑ̇` are not; `None` means the task-level SEA). `None` for a rigid law.
    /// Changes nothing (it evaluates the compensation into scratch of its own, allocated
    /// here: call it before the loop).
    pub fn initial_actuator_position(
        &self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<Option<SVector<f64, N>>, ControlError> {
        if self.law.sea().is_none() {
            return Ok(None);
        }
        check_inputs(m, r, dt)?;
        // ϑ, ϑ̇ are not read here: only the literal law's refusal of a transmission applies.
        match self.law.check(m) {
            Err(ControlError::MissingActuatorState) | Ok(()) => {}
            Err(e) => return Err(e),
        }
        let stage = self.signals(m, r, dt);
        let estimate = self
            .compensation
            .estimate(&stage.link.input, &mut self.compensation.scratch())?;
        Ok(self
            .law
            .initial_actuator_position(&stage.signals(dt), &estimate.h))
    }

    /// One control step: measurement and reference at `t_k`, sample time `dt` → command `τ`
    /// to hold over `[t_k, t_k + dt)`. Allocates nothing. On error nothing has changed.
    pub fn step(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        // check
        check_inputs(m, r, dt)?;
        self.check_law(m)?;
        // estimate: an estimation stage (raw samples → `m`) goes here.
        // signals
        let stage = self.signals(m, r, dt);
        // compensation
        let estimate = self
            .compensation
            .estimate(&stage.link.input, &mut self.scratch)?;
        // law
        let signals = stage.signals(dt);
        let step = self.law.step(&signals, &estimate, &self.state.actuator)?;
        // commit
        self.commit(m, &stage, step, dt)
    }

    /// The law's measurement checks ([`Law::check`]).
    fn check_law(&self, m: &Measurement<N>) -> Result<(), ControlError> {
        self.law.check(m)
    }

    /// The signals stage: the measurement as the law sees it (without the force when force
    /// feedback is off), the reference it tracks (soft start, if configured), the link
    /// signals and this sample's link gain.
    fn signals(&self, m: &Measurement<N>, r: &Reference<N>, dt: f64) -> Stage<N> {
        let link = self.law.link();
        let m = if link.force_feedback {
            *m
        } else {
            Measurement {
                force: SVector::zeros(),
                ..*m
            }
        };
        let (r, blend) = match self.state.blend {
            Some(b) => {
                let (shaped, next) = b.shape(&m, r, dt);
                (shaped, Some(next))
            }
            None => (*r, None),
        };
        let signals = link.signals(&m, &r, &self.state.force_rate, dt);
        let (k1, contact_clock) = self.law.link_gain(&m.force, self.state.contact_clock, dt);
        Stage {
            m,
            r,
            link: signals,
            k1,
            contact_clock,
            blend,
        }
    }

    /// The commit stage: the output check and limit, then (only if those pass) the
    /// adaptation, which fails without changing the weights, then the new state. `m` is the
    /// measurement as given (the impedance residual uses the measured force).
    fn commit(
        &mut self,
        m: &Measurement<N>,
        stage: &Stage<N>,
        step: LawStep<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        let link = self.law.link();
        if !finite(&step.command) {
            return Err(ControlError::NonFiniteOutput);
        }
        let (command, saturated) = match link.output_limit {
            Some(limit) => {
                let clipped = step.command.map(|v| v.clamp(-limit, limit));
                (clipped, clipped != step.command)
            }
            None => (step.command, false),
        };
        self.compensation.adapt(
            &Adaptation {
                signal: step.adaptation,
                dt,
            },
            &mut self.scratch,
        )?;
        let d = &stage.link;
        self.diagnostics = Diagnostics {
            e: d.e,
            e_dot: d.e_dot,
            z: d.z,
            impedance_residual: link.target.residual(&d.e, &d.e_dot, &m.force),
            weight_norms: self
                .compensation
                .learning()
                .filter(|_| self.record_weight_norms)
                .map(|l| l.weight_norms()),
            command_unsaturated: step.command,
            saturated,
            ..step.diagnostics
        };
        self.state = LoopState {
            force_rate: d.force_rate,
            blend: stage.blend,
            contact_clock: stage.contact_clock,
            actuator: step.actuator,
        };
        Ok(command)
    }
}

/// Rejects non-finite measurements and references and a non-positive or non-finite `dt`.
fn check_inputs<const N: usize>(
    m: &Measurement<N>,
    r: &Reference<N>,
    dt: f64,
) -> Result<(), ControlError> {
    let checks = [
        (finite(&m.x), "measurement.x"),
        (finite(&m.x_dot), "measurement.x_dot"),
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
