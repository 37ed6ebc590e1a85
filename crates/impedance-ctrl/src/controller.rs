//! The impedance controller: one type for every law ([`crate::Law`]), generic over its link
//! compensation.
//!
//! A step is one pipeline, each stage a function of its inputs:
//!
//! 1. **check**: the measurement, reference and `dt` are finite and fit the law;
//! 2. **estimate**: the [`EstimationStage`] turns the raw sample into the measurement the
//!    laws take and the force rate `τ̇_f` (and, with a detector, the time in contact); by
//!    default it passes the measurement through, the rate from [`crate::ForceRate`] with the
//!    law's `τ_c` ([`EstimationConfig::pass_through`]), so that [`ImpedanceController::step`]
//!    on exact measurements is the law alone;
//! 3. **signals**: the reference the law tracks (soft start), the link signals `e, ė, A, Ȧ, z`
//!    and this sample's link gain;
//! 4. **compensation**: `h = M Ȧ + C A + G` from the model or the network, changing nothing
//!    (where the adaptation signal is already known, the network's update is computed with
//!    the estimate, in one pass, and held in the scratch: [`LinkCompensation::estimate_staged`]);
//! 5. **law**: the command, the adaptation signal and the state after the step
//!    ([`crate::law`]);
//! 6. **commit**: the output check and limit, then the network's adaptation (the staged
//!    update swapped in, or computed now) and the new state, applied only when everything
//!    before has succeeded.
//!
//! An error in any stage leaves the controller (network weights included) exactly as it was.

use nalgebra::{SMatrix, SVector};

use crate::ControlError;
use crate::compensation::{Adaptation, LinkCompensation, frozen};
use crate::estimation::unavailable;
use crate::estimation::{EstimationConfig, EstimationStage, LinkDrive, RawSample};
use crate::law::{ActuatorLoop, Law, LawStep, LinkSignals, Signals};
use crate::signals::{Diagnostics, Measurement, Reference, finite};
use crate::start_blend::StartBlend;

/// The controller's evolving state, replaced as a whole when a step commits.
#[derive(Debug, Clone, Copy, PartialEq)]
struct LoopState<const N: usize> {
    /// The estimation stage (its filters and observers).
    estimation: EstimationStage<N>,
    /// The soft start, if configured.
    blend: Option<StartBlend<N>>,
    /// Time in contact since the onset ([`crate::ContactOnset::clock`]); `None` out of contact
    /// or without a schedule.
    contact_clock: Option<f64>,
    /// The SEA laws' state (untouched by the rigid laws).
    actuator: ActuatorLoop<N>,
    /// The last command returned (0 before the first step), for the rate limit.
    last_command: SVector<f64, N>,
}

/// The loop state twice over: the committed copy and the one a step writes. A step starts by
/// copying the committed state into the other slot ([`Committed::begin`]) and works there;
/// the commit makes that slot the committed one ([`Committed::commit`], an index flip where a
/// copy back would move the whole state, about a kilobyte, a second time); an error before
/// it leaves the committed slot as it was.
#[derive(Debug, Clone)]
struct Committed<T: Copy> {
    slots: [T; 2],
    /// Whether the committed state is the second slot.
    second: bool,
}

impl<T: Copy> Committed<T> {
    fn new(state: T) -> Self {
        Self {
            slots: [state; 2],
            second: false,
        }
    }

    /// The committed state.
    fn get(&self) -> &T {
        let [first, second] = &self.slots;
        if self.second { second } else { first }
    }

    /// The committed state and the other slot.
    fn slots(&mut self) -> (&mut T, &mut T) {
        let [first, second] = &mut self.slots;
        if self.second {
            (second, first)
        } else {
            (first, second)
        }
    }

    /// The committed state, to change between steps.
    fn get_mut(&mut self) -> &mut T {
        self.slots().0
    }

    /// The state a step writes, starting as a copy of the committed one.
    fn begin(&mut self) -> &mut T {
        let (committed, next) = self.slots();
        *next = *committed;
        next
    }

    /// The state the step since [`Committed::begin`] has written.
    fn pending(&mut self) -> &mut T {
        self.slots().1
    }

    /// The written state becomes the committed one.
    fn commit(&mut self) {
        self.second = !self.second;
    }
}

/// An impedance controller with link compensation `L` on `N` coordinates.
#[derive(Debug, Clone)]
pub struct ImpedanceController<L: LinkCompensation<N>, const N: usize> {
    law: Law<N>,
    compensation: L,
    scratch: L::Scratch,
    state: Committed<LoopState<N>>,
    diagnostics: Diagnostics<N>,
    record_weight_norms: bool,
}

/// The signals stage's output that outlives the law's view of the measurement.
struct Stage<const N: usize> {
    m: Measurement<N>,
    r: Reference<N>,
    link: LinkSignals<N>,
    k1: SMatrix<f64, N, N>,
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
    /// A controller running `law` with `compensation`, taking measurements as given (the
    /// pass-through estimation stage, [`EstimationConfig::pass_through`] with the law's `τ_c`).
    #[allow(
        clippy::expect_used,
        reason = "the law's validation made its force-rate time constant finite and positive, \
                  all the pass-through stage asks"
    )]
    pub fn new(law: Law<N>, compensation: L) -> Self {
        let link = law.link();
        let estimation = EstimationStage::new(EstimationConfig::pass_through(
            link.force_rate_time_constant,
        ))
        .expect("the law validated its force-rate time constant");
        Self {
            state: Committed::new(LoopState {
                estimation,
                blend: link.start_blend.map(StartBlend::new),
                contact_clock: None,
                actuator: ActuatorLoop::default(),
                last_command: SVector::zeros(),
            }),
            scratch: compensation.scratch(),
            law,
            compensation,
            diagnostics: Diagnostics::default(),
            record_weight_norms: false,
        }
    }

    /// The same controller with the estimation stage of `config` before its law: raw samples
    /// in ([`ImpedanceController::step_sample`]), every rate, the filtered force and the time
    /// in contact estimated ([`docs/math.md`](crate::math) §6). With a contact detector, the
    /// detector's clock drives the contact-onset schedule in place of its force threshold.
    /// A stage whose link velocity comes from the model ([`crate::estimation::VelocitySource::Model`])
    /// needs a compensation with a link model and an SEA law (the spring is the measured
    /// drive): otherwise [`crate::estimation::EstimationError::LinkModelUnavailable`].
    pub fn with_estimation(self, config: EstimationConfig) -> Result<Self, ControlError> {
        let stage = EstimationStage::new(config)?;
        if stage.needs_link_model() {
            self.front().drive_source()?;
        }
        Ok(self.with_estimation_stage(stage))
    }

    /// The same controller with the (validated, not yet started) estimation stage `stage`
    /// ([`ImpedanceController::with_estimation`]).
    pub fn with_estimation_stage(mut self, stage: EstimationStage<N>) -> Self {
        self.state.get_mut().estimation = stage;
        self
    }

    /// The estimation stage (e.g. its force-bias estimate, [`EstimationStage::bias`]).
    pub fn estimation(&self) -> &EstimationStage<N> {
        &self.state.get().estimation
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
    /// at the first sample, in actuator coordinates, `m` seen through the estimation stage (an
    /// observer starts at rest on it, whatever `m.x_dot` says). Of `m.actuator` only the
    /// transmission is read (`ϑ`, `ϑ̇` are not; `None` means the task-level SEA).
    /// `None` for a rigid law. Changes nothing (it evaluates the compensation into scratch of
    /// its own, allocated here: call it before the loop).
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
        // Stepped on a copy of the state, dropped: nothing changes.
        let stage = self
            .front()
            .sensed(&RawSample::of(m, true), r, dt, &mut { *self.state.get() })?;
        let estimate = self
            .compensation
            .estimate(&stage.link.input, &mut self.compensation.scratch())?;
        Ok(self
            .law
            .initial_actuator_position(&stage.signals(dt), &estimate.h))
    }

    /// One control step on a measurement: measurement and reference at `t_k`, sample time
    /// `dt` → command `τ` to hold over `[t_k, t_k + dt)`. The measurement passes through the
    /// estimation stage with its velocities ([`ImpedanceController::step_sample`]). Allocates
    /// nothing. On error nothing has changed.
    pub fn step(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        check_inputs(m, r, dt)?;
        self.step_checked(&RawSample::of(m, true), r, dt)
    }

    /// One control step on a raw sample (positions, and velocities where the rig measures
    /// them, the force as read): the estimation stage gives the measurement, then the law
    /// runs as in [`ImpedanceController::step`]. Allocates nothing. On error (a bad sample is
    /// [`ControlError::Estimation`]) nothing has changed, the estimation stage included.
    pub fn step_sample(
        &mut self,
        sample: &RawSample<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        check_reference(r, dt)?;
        if let Some(t) = sample.actuator.and_then(|a| a.transmission)
            && !(finite(&t.link_position) && finite(&t.jacobian))
        {
            return Err(ControlError::BadInput {
                field: "measurement.actuator.transmission",
            });
        }
        EstimationStage::check_sample(sample, dt)?;
        self.step_checked(sample, r, dt)
    }

    /// The step after the checks of the sample, the reference, `dt` and the transmission:
    /// estimate, signals, compensation, law, commit. Every stage writes into one copy of the
    /// loop state, `next` ([`Committed::begin`]), which the commit makes the controller's; an
    /// error before it leaves it unused.
    fn step_checked(
        &mut self,
        sample: &RawSample<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        // By field, not `self.front()`: `next` borrows the state beside it.
        let front = Front {
            law: &self.law,
            compensation: &self.compensation,
        };
        let next = self.state.begin();
        // estimate, signals
        let stage = front.sensed(sample, r, dt, next)?;
        self.law.check(&stage.m)?;
        // compensation: with the adaptation staged in the scratch where its signal is already
        // known (one pass over the weights; commit swaps it in), else the estimate alone
        let signals = stage.signals(dt);
        let compensation = match self.law.early_adaptation(&signals, &next.actuator) {
            Some(signal) => self.compensation.estimate_staged(
                &stage.link.input,
                &Adaptation { signal, dt },
                &mut self.scratch,
            ),
            None => self
                .compensation
                .estimate(&stage.link.input, &mut self.scratch),
        }?;
        // law
        let mut diagnostics = Diagnostics::default();
        let step = self.law.step(
            &signals,
            &compensation,
            &mut next.actuator,
            &mut diagnostics,
        )?;
        // commit
        self.commit(&stage, step, diagnostics, dt)
    }

    /// The read-only parts the estimate and signals stages take.
    fn front(&self) -> Front<'_, L, N> {
        Front {
            law: &self.law,
            compensation: &self.compensation,
        }
    }

    /// The commit stage: the output check and limit, then (only if those pass) the
    /// adaptation, which fails without changing the weights, then the state the step wrote
    /// ([`Committed::pending`]) becomes the controller's and the law's `diagnostics`,
    /// completed, the last step's. The impedance residual uses the force the law acted on.
    fn commit(
        &mut self,
        stage: &Stage<N>,
        step: LawStep<N>,
        mut diagnostics: Diagnostics<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        let link = self.law.link();
        if !finite(&step.command) {
            return Err(ControlError::NonFiniteOutput);
        }
        let limited = link.limit_output(&step.command, &self.state.get().last_command, dt);
        self.compensation.adapt(
            &Adaptation {
                signal: step.adaptation,
                dt,
            },
            &mut self.scratch,
        )?;
        let d = &stage.link;
        diagnostics.e = d.e;
        diagnostics.e_dot = d.e_dot;
        diagnostics.z = d.z;
        diagnostics.impedance_residual = link.target.residual(&d.e, &d.e_dot, &stage.m.force);
        diagnostics.weight_norms = self
            .compensation
            .learning()
            .filter(|_| self.record_weight_norms)
            .map(|l| l.weight_norms());
        diagnostics.command_unsaturated = step.command;
        diagnostics.saturated = limited.saturated;
        diagnostics.slew_limited = limited.slew_limited;
        self.state.pending().last_command = limited.command;
        self.state.commit();
        self.diagnostics = diagnostics;
        Ok(limited.command)
    }
}

/// What the estimate and signals stages read of the controller, borrowed apart from the
/// loop state a step writes.
struct Front<'a, L, const N: usize> {
    law: &'a Law<N>,
    compensation: &'a L,
}

impl<'a, L: LinkCompensation<N>, const N: usize> Front<'a, L, N> {
    /// The estimate and signals stages of a checked `sample`: the estimation stage of `next`
    /// stepped (with the link's drive where it needs one), the measurement it gives, and the
    /// law's signals.
    fn sensed(
        &self,
        sample: &RawSample<N>,
        r: &Reference<N>,
        dt: f64,
        next: &mut LoopState<N>,
    ) -> Result<Stage<N>, ControlError> {
        let drive = next
            .estimation
            .needs_link_model()
            .then(|| self.link_drive(sample))
            .transpose()?;
        let estimate = next.estimation.advance(sample, dt, drive.as_ref())?;
        let m = estimate.measurement(sample);
        Ok(self.signals(m, estimate.force_rate, estimate.contact, r, dt, next))
    }

    /// What the model observer runs on: the compensation's link model and the law's SEA,
    /// whose spring is the link's drive.
    fn drive_source(
        &self,
    ) -> Result<(&dyn sea_dynamics::LinkDynamics<N>, &sea_dynamics::Sea<N>), ControlError> {
        let model = self.compensation.link_model().ok_or(unavailable(
            "the compensation gives no link model (a network, or the gravity-only model, has none)",
        ))?;
        let sea = self.law.sea().ok_or(unavailable(
            "the law drives no SEA (the spring's deflection is the measured drive)",
        ))?;
        Ok((model, &sea.sea))
    }

    /// The link's drive at `sample` for the model observer: the SEA's spring force on the
    /// link, `K_p(ϑ − x)` for the task-level SEA and `J⁻ᵀK_p(ϑ − q_j)` for one SEA per joint,
    /// from the raw positions ([`docs/math.md`](crate::math) §6.1).
    fn link_drive(&self, sample: &RawSample<N>) -> Result<LinkDrive<'_, N>, ControlError> {
        let (model, sea) = self.drive_source()?;
        let actuator = sample
            .actuator
            .ok_or(unavailable("the sample has no actuator position"))?;
        let actuation = match actuator.transmission {
            None => sea.spring_force(&actuator.position, &sample.position),
            Some(t) => {
                t.jacobian
                    .transpose()
                    .try_inverse()
                    .ok_or(unavailable("the transmission's Jacobian is singular"))?
                    * sea.spring_force(&actuator.position, &t.link_position)
            }
        };
        Ok(LinkDrive { model, actuation })
    }

    /// The signals stage: the measurement as the law sees it (without the force and its rate
    /// when force feedback is off), the reference it tracks (soft start, if configured, its
    /// state advanced in `next`), the link signals and this sample's link gain `K_1(t)`: on a
    /// contact-onset schedule, timed by the estimation stage's detector where it has one
    /// (`detected`), else by the schedule's own force threshold (its clock advanced in `next`).
    fn signals(
        &self,
        mut m: Measurement<N>,
        mut rate: SVector<f64, N>,
        detected: Option<f64>,
        r: &Reference<N>,
        dt: f64,
        next: &mut LoopState<N>,
    ) -> Stage<N> {
        let link = self.law.link();
        if !link.force_feedback {
            m.force = SVector::zeros();
            rate = SVector::zeros();
        }
        let r = match &mut next.blend {
            Some(b) => b.advance(&m, r, dt),
            None => *r,
        };
        let signals = link.signals(&m, &r, &rate);
        let onset = self.law.contact_onset();
        next.contact_clock = match onset {
            None => None,
            Some(_) if next.estimation.detects_contact() => detected,
            Some(o) => o.clock(&m.force, next.contact_clock, dt),
        };
        let k1 = onset.map_or(link.k1, |o| o.gain(&link.k1, next.contact_clock));
        Stage {
            m,
            r,
            link: signals,
            k1,
        }
    }
}

/// Rejects non-finite measurements and references and a non-positive or non-finite `dt`
/// (each failure named by its field in the measurement).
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
    ];
    match checks.iter().find(|(ok, _)| !ok) {
        Some((_, field)) => Err(ControlError::BadInput { field }),
        None => check_reference(r, dt),
    }
}

/// Rejects a non-finite reference and a non-positive or non-finite `dt`.
fn check_reference<const N: usize>(r: &Reference<N>, dt: f64) -> Result<(), ControlError> {
    let checks = [
        (finite(&r.x), "reference.x"),
        (finite(&r.x_dot), "reference.x_dot"),
        (finite(&r.x_ddot), "reference.x_ddot"),
        (dt.is_finite() && dt > 0.0, "dt"),
    ];
    match checks.iter().find(|(ok, _)| !ok) {
        Some((_, field)) => Err(ControlError::BadInput { field }),
        None => Ok(()),
    }
}
