//! The closed loop: a plant integrated finely between control samples, a controller sampled
//! at its own rate, its command held constant over each sample interval (zero-order hold).
//!
//! A [`Simulation`] owns everything a run changes: the plant's state, the sensors (a
//! [`Rig`]), the controller and the integrator (the plant and the trajectory it only reads).
//! Each [`Simulation::step`] takes one control sample: with control period `Δ`, at `t_k = k Δ`
//! it measures the plant through the rig's sensors (and optionally the seeded Gaussian
//! [`NoiseConfig`] on the task-space signals), asks the controller for the command `τ_k`,
//! passes it through the rig's delay and actuator limits, maps the result to the plant's input (`u = τ_k` for the paper plant, a task-level
//! actuator force, and for the joint-SEA plant, motor torques; `u = J(q_k)ᵀ τ_k` for the rigid
//! arm, whose laws command a task force, held with `J` of `t_k`), hands the sample to an
//! [`Observer`] (metrics, traces, [`Progress`]), and integrates `ẏ = f(y, u)` over
//! `[t_k, t_{k+1}]` by RK4 in exactly the configured number of equal substeps or by
//! Dormand–Prince 5(4) with the contact guard.
//! Every failure, of the settings, the controller or the plant, is a [`LoopError`]; a run ends
//! at the first one, every sample before it observed. Nothing is allocated inside the loop.

mod plant;

pub use plant::{ActuatorSignals, ContactGuard, LoopPlant, PlantSignals};

use impedance_ctrl::estimation::RawSample;
use impedance_ctrl::{
    ControlError, Diagnostics, ImpedanceController, LinkCompensation, Measurement, Reference,
};
use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use sea_dynamics::{Contact, ModelError, OdeState};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::integrate::{
    Advance, ConfigError, Dopri5, Dopri5Run, IntegrateError, Rk4, rk4_substeps,
};
use crate::reference::Trajectory;
use crate::rig::{Actuated, Rig, RigError, RigSettings};

/// A sampled controller: what the loop asks of it. Implemented by every
/// [`ImpedanceController`]; tests use a zero controller to compare with the open-loop plant.
pub trait SampledController<const N: usize> {
    /// Where an SEA's actuator must start (`ϑ(0) = ϑ_d(0)`, `docs/math.md` §3); `None` when
    /// the controller drives no SEA or does not care.
    fn initial_actuator_position(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<Option<SVector<f64, N>>, ControlError>;

    /// The command to hold over `[t_k, t_k + dt)` from the sensors' raw sample (positions,
    /// velocities where the rig measures them, the force as read).
    fn step(
        &mut self,
        s: &RawSample<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError>;

    /// Internal signals of the last step.
    fn diagnostics(&self) -> Diagnostics<N>;
}

impl<L: LinkCompensation<N>, const N: usize> SampledController<N> for ImpedanceController<L, N> {
    fn initial_actuator_position(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<Option<SVector<f64, N>>, ControlError> {
        ImpedanceController::initial_actuator_position(self, m, r, dt)
    }

    fn step(
        &mut self,
        s: &RawSample<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        ImpedanceController::step_sample(self, s, r, dt)
    }

    fn diagnostics(&self) -> Diagnostics<N> {
        *ImpedanceController::diagnostics(self)
    }
}

impl<C: SampledController<N> + ?Sized, const N: usize> SampledController<N> for &mut C {
    fn initial_actuator_position(
        &mut self,
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<Option<SVector<f64, N>>, ControlError> {
        (**self).initial_actuator_position(m, r, dt)
    }

    fn step(
        &mut self,
        s: &RawSample<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        (**self).step(s, r, dt)
    }

    fn diagnostics(&self) -> Diagnostics<N> {
        (**self).diagnostics()
    }
}

/// How the plant is integrated between control samples.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum IntegratorConfig {
    /// Classic RK4 with `substeps` equal substeps per control period.
    Rk4 {
        /// Substeps per control period (≥ 1).
        substeps: u32,
    },
    /// Adaptive Dormand–Prince 5(4), one run across the whole simulation.
    Dopri5 {
        /// Relative tolerance.
        rtol: f64,
        /// Absolute tolerance.
        atol: f64,
        /// End a step exactly at contact onset (the environment's guard).
        wall_guard: bool,
    },
}

/// Seeded Gaussian measurement noise: standard deviations per signal (0 = exact). The
/// actuator state, and the joint angles and Jacobian of a joint-SEA measurement, stay exact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NoiseConfig {
    /// Seed of the ChaCha8 generator.
    pub seed: u64,
    /// On the position `x` (m).
    #[serde(default)]
    pub position: f64,
    /// On the velocity `ẋ` (m/s).
    #[serde(default)]
    pub velocity: f64,
    /// On the interaction force `τ_f` (N).
    #[serde(default)]
    pub force: f64,
}

/// The timing of a closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoopConfig {
    /// Control period `Δ` (s).
    pub period: f64,
    /// Number of control samples (the run covers `[0, steps Δ]`).
    pub steps: usize,
    /// The plant integrator.
    pub integrator: IntegratorConfig,
    /// Measurement noise, if any.
    pub noise: Option<NoiseConfig>,
}

/// Why a [`LoopConfig`] cannot run.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LoopConfigError {
    /// An integrator setting breaks a rule.
    #[error("integrator: {0}")]
    Integrator(#[from] ConfigError),
    /// A noise standard deviation is negative or not finite.
    #[error("noise.{field} must be finite and >= 0, got {value}")]
    Noise {
        /// The setting.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// A rig setting breaks a rule.
    #[error(transparent)]
    Rig(#[from] RigError),
    /// The control period is not finite and positive.
    #[error("control period must be finite and > 0, got {0}")]
    Period(f64),
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LoopError {
    /// The settings cannot run.
    #[error(transparent)]
    Config(#[from] LoopConfigError),
    /// The controller refused a sample (e.g. a singular task-space view).
    #[error("controller failed at t = {t} s: {source}")]
    Control {
        /// Sample time.
        t: f64,
        /// The controller's error.
        #[source]
        source: ControlError,
    },
    /// The plant integration failed.
    #[error("plant integration failed: {0}")]
    Plant(#[from] IntegrateError<ModelError>),
}

/// One control sample as the loop hands it to an [`Observer`]; `truth` and `contact` are the
/// plant's exact signals, `measured` what the controller was told.
#[derive(Debug, Clone, Copy)]
pub struct LoopSample<'a, const N: usize> {
    /// Sample index `k`.
    pub k: usize,
    /// Time `t_k` (s).
    pub t: f64,
    /// The exact (noise-free) measurement.
    pub truth: &'a Measurement<N>,
    /// The sample the controller received (after the rig's sensors and any noise).
    pub measured: &'a RawSample<N>,
    /// The contact at `t_k`.
    pub contact: &'a Contact<N>,
    /// The reference at `t_k`.
    pub reference: &'a Reference<N>,
    /// The controller's task-space command.
    pub command: &'a SVector<f64, N>,
    /// What the plant receives over `[t_k, t_{k+1})` in the command's units: the command of
    /// `delay` samples ago, after the actuator's saturation and slew limit.
    pub actuated: &'a Actuated<N>,
    /// The controller's internal signals of this sample.
    pub diagnostics: &'a Diagnostics<N>,
}

/// Something that watches every control sample (metrics, traces, progress).
pub trait Observer<const N: usize> {
    /// Called once per control sample, in order.
    fn observe(&mut self, sample: &LoopSample<'_, N>);

    /// Called once when a run ends, with how it ended.
    fn finish(&mut self, _outcome: &LoopOutcome) {}
}

impl<A: Observer<N>, B: Observer<N>, const N: usize> Observer<N> for (A, B) {
    fn observe(&mut self, sample: &LoopSample<'_, N>) {
        self.0.observe(sample);
        self.1.observe(sample);
    }

    fn finish(&mut self, outcome: &LoopOutcome) {
        self.0.finish(outcome);
        self.1.finish(outcome);
    }
}

impl<O: Observer<N> + ?Sized, const N: usize> Observer<N> for &mut O {
    fn observe(&mut self, sample: &LoopSample<'_, N>) {
        (**self).observe(sample);
    }

    fn finish(&mut self, outcome: &LoopOutcome) {
        (**self).finish(outcome);
    }
}

/// Progress reporting as an observer: tells `report(n)` of every `n` samples done, in batches
/// of [`Progress::BATCH`] and the remainder when the run ends.
pub struct Progress<'a> {
    report: &'a (dyn Fn(usize) + Sync),
    pending: usize,
}

impl<'a> Progress<'a> {
    /// Samples per report.
    pub const BATCH: usize = 1000;

    /// Reports to `report`.
    pub fn new(report: &'a (dyn Fn(usize) + Sync)) -> Self {
        Self { report, pending: 0 }
    }
}

impl<const N: usize> Observer<N> for Progress<'_> {
    fn observe(&mut self, _sample: &LoopSample<'_, N>) {
        self.pending += 1;
        if self.pending == Self::BATCH {
            (self.report)(self.pending);
            self.pending = 0;
        }
    }

    fn finish(&mut self, _outcome: &LoopOutcome) {
        (self.report)(self.pending);
        self.pending = 0;
    }
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopOutcome {
    /// Control samples taken and observed.
    pub samples: usize,
    /// Located contact events (Dormand–Prince with the guard).
    pub events: u64,
    /// Plant right-hand side evaluations.
    pub rhs_evals: u64,
    /// Why the run stopped before `steps`, if it did.
    pub error: Option<LoopError>,
}

/// The plant integrator of a run.
enum Stepper<S> {
    Rk4 { substeps: u64, rhs_evals: u64 },
    Dopri5 { run: Dopri5Run<S>, guard: bool },
}

impl<S: OdeState> Stepper<S> {
    /// The integrator `cfg` for control period `dt`, starting at `(0, y0)`.
    fn new(cfg: &IntegratorConfig, dt: f64, y0: S) -> Result<Self, ConfigError> {
        Ok(match *cfg {
            IntegratorConfig::Rk4 { substeps } => {
                Rk4::new(dt / f64::from(substeps))?;
                Stepper::Rk4 {
                    substeps: u64::from(substeps),
                    rhs_evals: 0,
                }
            }
            IntegratorConfig::Dopri5 {
                rtol,
                atol,
                wall_guard,
            } => Stepper::Dopri5 {
                run: Dopri5::new(rtol, atol)?.start(0.0, y0),
                guard: wall_guard,
            },
        })
    }

    /// The state at `t1` from `y` at `t0` under the held input `u` (Dormand–Prince stopping at,
    /// and passing, every guard crossing).
    fn advance<P, const N: usize>(
        &mut self,
        plant: &P,
        u: &SVector<f64, N>,
        t0: f64,
        y: &S,
        t1: f64,
    ) -> Result<S, IntegrateError<ModelError>>
    where
        P: LoopPlant<N, State = S>,
    {
        let mut f = |_: f64, s: &S| plant.derivative(s, u);
        match self {
            Stepper::Rk4 {
                substeps,
                rhs_evals,
            } => {
                let next = rk4_substeps(&mut f, t0, y, t1, *substeps)?;
                *rhs_evals += 4 * *substeps;
                Ok(next)
            }
            Stepper::Dopri5 { run, guard: true } => {
                while run.advance_with_guard(&mut f, &mut |_, s| plant.guard(s), t1)?
                    == Advance::Event
                {}
                Ok(*run.state())
            }
            Stepper::Dopri5 { run, guard: false } => {
                run.advance(&mut f, t1)?;
                Ok(*run.state())
            }
        }
    }

    /// `(located events, right-hand side evaluations)` so far.
    fn work(&self) -> (u64, u64) {
        match self {
            Stepper::Rk4 { rhs_evals, .. } => (0, *rhs_evals),
            Stepper::Dopri5 { run, .. } => (run.stats().events, run.stats().rhs_evals),
        }
    }
}

/// Seeded noise on the measured position, velocity and force.
struct Noise {
    cfg: NoiseConfig,
    rng: ChaCha8Rng,
}

impl Noise {
    fn perturb<const N: usize>(&mut self, m: &mut RawSample<N>) {
        let rng = &mut self.rng;
        let mut add = |v: &mut SVector<f64, N>, sd: f64| {
            if sd > 0.0 {
                v.iter_mut().for_each(|x| {
                    *x += sd * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng)
                });
            }
        };
        add(&mut m.position, self.cfg.position);
        if let Some(v) = &mut m.velocity {
            add(v, self.cfg.velocity);
        }
        add(&mut m.force, self.cfg.force);
    }
}

impl LoopConfig {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LoopConfigError> {
        if !(self.period.is_finite() && self.period > 0.0) {
            return Err(LoopConfigError::Period(self.period));
        }
        match self.integrator {
            IntegratorConfig::Rk4 { substeps } => {
                Rk4::new(self.period / f64::from(substeps))?;
            }
            IntegratorConfig::Dopri5 { rtol, atol, .. } => {
                Dopri5::new(rtol, atol)?;
            }
        }
        if let Some(n) = self.noise {
            for (field, value) in [
                ("position", n.position),
                ("velocity", n.velocity),
                ("force", n.force),
            ] {
                if !(value.is_finite() && value >= 0.0) {
                    return Err(LoopConfigError::Noise { field, value });
                }
            }
        }
        Ok(())
    }
}

/// One closed-loop run and everything it changes: the plant's state, the sensors, the
/// controller and the integrator; the plant and the trajectory it reads.
///
/// Deterministic: the same inputs give the same samples bit for bit.
pub struct Simulation<'a, P: LoopPlant<N>, C, R, const N: usize> {
    plant: &'a P,
    trajectory: &'a R,
    state: P::State,
    rig: Rig<N>,
    noise: Option<Noise>,
    controller: C,
    stepper: Stepper<P::State>,
    period: f64,
    steps: usize,
    k: usize,
}

impl<'a, P, C, R, const N: usize> Simulation<'a, P, C, R, N>
where
    P: LoopPlant<N>,
    C: SampledController<N>,
    R: Trajectory<N>,
{
    /// A run of `controller` on `plant` through `rig` from rest at joint angles `q0`, tracking
    /// `trajectory`, for `cfg.steps` control samples. The SEA's actuator starts where the
    /// controller asks (`initial_actuator_position`, from the first measurement; the rig's
    /// filters then restart).
    ///
    /// Errors: bad settings ([`LoopError::Config`]), or the controller refusing the start
    /// ([`LoopError::Control`] at `t = 0`).
    pub fn new(
        plant: &'a P,
        mut controller: C,
        trajectory: &'a R,
        q0: &SVector<f64, N>,
        cfg: &LoopConfig,
        mut rig: Rig<N>,
    ) -> Result<Self, LoopError> {
        cfg.validate()?;
        let dt = cfg.period;
        let mut noise = cfg.noise.map(|cfg| Noise {
            cfg,
            rng: ChaCha8Rng::seed_from_u64(cfg.seed),
        });
        let (_, mut s0) = rig.sense(plant, &plant.at_rest(q0, None));
        if let Some(n) = &mut noise {
            n.perturb(&mut s0);
        }
        let start = controller
            .initial_actuator_position(&at_rest(&s0), &trajectory.at(0.0), dt)
            .map_err(|source| LoopError::Control { t: 0.0, source })?;
        rig.restart();
        let state = plant.at_rest(q0, start);
        let stepper = Stepper::new(&cfg.integrator, dt, state).map_err(LoopConfigError::from)?;
        Ok(Self {
            plant,
            trajectory,
            state,
            rig,
            noise,
            controller,
            stepper,
            period: dt,
            steps: cfg.steps,
            k: 0,
        })
    }

    /// Takes control sample `k` and advances the plant to `t_{k+1}`. On an error the state
    /// stays at `t_k` (a controller error) or where the integrator failed.
    pub fn step<O: Observer<N>>(&mut self, observer: &mut O) -> Result<(), LoopError> {
        let (k, dt) = (self.k, self.period);
        let t = k as f64 * dt;
        let (truth, mut sample) = self.rig.sense(self.plant, &self.state);
        if let Some(n) = &mut self.noise {
            n.perturb(&mut sample);
        }
        let reference = self.trajectory.at(t);
        let command = self
            .controller
            .step(&sample, &reference, dt)
            .map_err(|source| LoopError::Control { t, source })?;
        let actuated = self.rig.actuate(&command);
        observer.observe(&LoopSample {
            k,
            t,
            truth: &truth,
            measured: &sample,
            contact: &self.plant.contact(&self.state),
            reference: &reference,
            command: &command,
            actuated: &actuated,
            diagnostics: &self.controller.diagnostics(),
        });
        self.k = k + 1;
        let u = self.plant.input(&self.state, &actuated.applied);
        let t1 = (k + 1) as f64 * dt;
        self.state = self.stepper.advance(self.plant, &u, t, &self.state, t1)?;
        Ok(())
    }

    /// Steps to the end or the first error, then tells `observer` how the run ended.
    pub fn run<O: Observer<N>>(&mut self, observer: &mut O) -> LoopOutcome {
        let mut error = None;
        while self.k < self.steps {
            if let Err(e) = self.step(observer) {
                error = Some(e);
                break;
            }
        }
        let (events, rhs_evals) = self.stepper.work();
        let outcome = LoopOutcome {
            samples: self.k,
            events,
            rhs_evals,
            error,
        };
        observer.finish(&outcome);
        outcome
    }

    /// Control samples taken.
    pub fn samples(&self) -> usize {
        self.k
    }

    /// The plant's state (at `t_k`, `k` = [`Simulation::samples`]).
    pub fn state(&self) -> &P::State {
        &self.state
    }

    /// The controller.
    pub fn controller(&self) -> &C {
        &self.controller
    }

    /// The controller, the run over.
    pub fn into_controller(self) -> C {
        self.controller
    }
}

/// The measurement of the first sample `s`, the robot at rest: its velocities, where it
/// has none, are 0.
fn at_rest<const N: usize>(s: &RawSample<N>) -> Measurement<N> {
    Measurement {
        x: s.position,
        x_dot: s.velocity.unwrap_or_else(SVector::zeros),
        actuator: s.actuator.map(|a| impedance_ctrl::ActuatorState {
            theta: a.position,
            theta_dot: a.velocity.unwrap_or_else(SVector::zeros),
            transmission: a.transmission,
        }),
        force: s.force,
    }
}

/// Runs `controller` on `plant` from rest at joint angles `q0`, tracking `trajectory`, for
/// `cfg.steps` control samples, handing each to `observer`; `progress(n)` is told of every
/// `n` samples done (in batches of [`Progress::BATCH`]), on the exact rig. See [`run_on`].
pub fn run<P, C, R, O, const N: usize>(
    plant: &P,
    controller: &mut C,
    trajectory: &R,
    q0: &SVector<f64, N>,
    cfg: &LoopConfig,
    observer: &mut O,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<LoopOutcome, LoopConfigError>
where
    P: LoopPlant<N>,
    C: SampledController<N>,
    R: Trajectory<N>,
    O: Observer<N>,
{
    let rig = Rig::new(&RigSettings::exact(), cfg.period)?;
    run_on(
        plant, controller, trajectory, q0, cfg, rig, observer, progress,
    )
}

/// [`run`] through `rig`: a [`Simulation`] run to its end. Bad settings are the `Err`; a
/// failure during the run (or of the controller at the start) is [`LoopOutcome::error`].
#[allow(clippy::too_many_arguments)]
pub fn run_on<P, C, R, O, const N: usize>(
    plant: &P,
    controller: &mut C,
    trajectory: &R,
    q0: &SVector<f64, N>,
    cfg: &LoopConfig,
    rig: Rig<N>,
    observer: &mut O,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<LoopOutcome, LoopConfigError>
where
    P: LoopPlant<N>,
    C: SampledController<N>,
    R: Trajectory<N>,
    O: Observer<N>,
{
    match Simulation::new(plant, controller, trajectory, q0, cfg, rig) {
        Ok(mut sim) => Ok(sim.run(&mut (observer, Progress::new(progress)))),
        Err(LoopError::Config(e)) => Err(e),
        Err(error) => Ok(LoopOutcome {
            samples: 0,
            events: 0,
            rhs_evals: 0,
            error: Some(error),
        }),
    }
}
