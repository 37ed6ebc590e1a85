//! The closed loop: a plant integrated finely between control samples, a controller sampled
//! at its own rate, its command held constant over each sample interval (zero-order hold).
//!
//! With control period `Δ`, at every `t_k = k Δ` the loop measures the plant (optionally with
//! seeded Gaussian noise), asks the controller for the command `τ_k`, maps it to the plant's
//! input (`u = τ_k` for the paper plant, a task-level actuator force, and for the joint-SEA
//! plant, motor torques; `u = J(q_k)ᵀ τ_k` for the rigid arm, whose laws command a task force,
//! held with `J` of `t_k`), hands the sample to an [`Observer`], and integrates `ẏ = f(y, u)` over
//! `[t_k, t_{k+1}]` by RK4 in equal substeps or by Dormand–Prince 5(4) with the contact guard.
//! Nothing is allocated inside the loop; a controller or plant failure ends the run with the
//! error recorded in the [`LoopOutcome`] (every sample before it has been observed).

use impedance_ctrl::{
    ControlError, Diagnostics, ImpedanceController, LinkCompensation, Measurement, PlantKind,
    Reference,
};
use nalgebra::SVector;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use sea_dynamics::{
    Contact, Environment, FreeSpace, JointSeaPlant, Kinematics, LinkDynamics, ModelError,
    PaperPlant, Plant, RigidPlant, RigidState, SeaState, Wall,
};
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::integrate::{Advance, ConfigError, Dopri5, Dopri5Run, IntegrateError, Rk4};
use crate::reference::Trajectory;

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

    /// The command to hold over `[t_k, t_k + dt)`.
    fn step(
        &mut self,
        m: &Measurement<N>,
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
        m: &Measurement<N>,
        r: &Reference<N>,
        dt: f64,
    ) -> Result<SVector<f64, N>, ControlError> {
        ImpedanceController::step(self, m, r, dt)
    }

    fn diagnostics(&self) -> Diagnostics<N> {
        *ImpedanceController::diagnostics(self)
    }
}

/// An environment whose contact onset a guard function marks (for event location).
pub trait ContactGuard<const N: usize>: Environment<N> {
    /// A function of the end-effector position that changes sign at contact onset.
    fn guard(&self, x: &SVector<f64, N>) -> f64;
}

impl<const N: usize> ContactGuard<N> for Wall<N> {
    /// The penetration depth `n·x − d`.
    fn guard(&self, x: &SVector<f64, N>) -> f64 {
        self.penetration(x)
    }
}

impl<const N: usize> ContactGuard<N> for FreeSpace {
    /// Constant −1: never any contact.
    fn guard(&self, _x: &SVector<f64, N>) -> f64 {
        -1.0
    }
}

/// A plant the closed loop can drive with a task-space controller.
pub trait LoopPlant<const N: usize>: Plant<N> {
    /// The exact task-space measurement `x = f(q)`, `ẋ = J q̇`, `τ_f`, and the actuator state
    /// (with the joint angles and `J` as its [`Transmission`] where the SEAs act on the joints).
    fn measure(&self, y: &Self::State) -> Measurement<N>;

    /// The plant input that realises the controller's command `τ` at state `y` (a task force
    /// for the rigid arm's laws, the actuator command itself for the SEA plants).
    fn input(&self, y: &Self::State, command: &SVector<f64, N>) -> SVector<f64, N>;

    /// The state at rest at joint angles `q`, the actuator (if any) at `actuator`, or with its
    /// spring relaxed when `None`.
    fn at_rest(&self, q: &SVector<f64, N>, actuator: Option<SVector<f64, N>>) -> Self::State;

    /// The contact guard at `y` (sign change = contact onset).
    fn guard(&self, y: &Self::State) -> f64;
}

/// The measurement of `arm` driven as `kind` against `env` at joint state `(q, q̇)` and
/// actuator state `actuator` ([`PlantKind::measure`]), the force from the contact model.
fn measure_arm<A: Kinematics<N>, E: Environment<N>, const N: usize>(
    kind: PlantKind,
    arm: &A,
    env: &E,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    actuator: Option<(SVector<f64, N>, SVector<f64, N>)>,
) -> Measurement<N> {
    kind.measure(arm, q, qd, actuator, |x, xd| env.contact(x, xd).force)
}

/// The paper plant: the command is the task-level actuator force itself.
impl<A, E, const N: usize> LoopPlant<N> for PaperPlant<A, E, N>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: ContactGuard<N>,
{
    fn measure(&self, y: &SeaState<N>) -> Measurement<N> {
        let actuator = Some((y.theta, y.theta_dot));
        measure_arm(
            PlantKind::TaskSea,
            &self.arm,
            &self.env,
            &y.q,
            &y.qd,
            actuator,
        )
    }

    fn input(&self, _y: &SeaState<N>, command: &SVector<f64, N>) -> SVector<f64, N> {
        *command
    }

    fn at_rest(&self, q: &SVector<f64, N>, actuator: Option<SVector<f64, N>>) -> SeaState<N> {
        SeaState {
            q: *q,
            qd: SVector::zeros(),
            theta: actuator.unwrap_or_else(|| self.arm.forward(q)),
            theta_dot: SVector::zeros(),
        }
    }

    fn guard(&self, y: &SeaState<N>) -> f64 {
        self.env.guard(&self.arm.forward(&y.q))
    }
}

/// The joint-SEA plant: one SEA per joint; the command is the motor torque itself, and the
/// measurement carries the joint angles and `J(q)` so that the consistent law asks the springs
/// for `Jᵀ u_x` (`docs/math.md` §3.2).
impl<A, E, const N: usize> LoopPlant<N> for JointSeaPlant<A, E, N>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: ContactGuard<N>,
{
    fn measure(&self, y: &SeaState<N>) -> Measurement<N> {
        let actuator = Some((y.theta, y.theta_dot));
        measure_arm(
            PlantKind::JointSea,
            &self.arm,
            &self.env,
            &y.q,
            &y.qd,
            actuator,
        )
    }

    fn input(&self, _y: &SeaState<N>, command: &SVector<f64, N>) -> SVector<f64, N> {
        *command
    }

    /// At rest; the motors at `actuator`, or at the joint angles (springs relaxed).
    fn at_rest(&self, q: &SVector<f64, N>, actuator: Option<SVector<f64, N>>) -> SeaState<N> {
        SeaState {
            q: *q,
            qd: SVector::zeros(),
            theta: actuator.unwrap_or(*q),
            theta_dot: SVector::zeros(),
        }
    }

    fn guard(&self, y: &SeaState<N>) -> f64 {
        self.env.guard(&self.arm.forward(&y.q))
    }
}

/// The rigid arm: a task-space command `τ` acts through the joint torques `Jᵀ τ`.
impl<A, E, const N: usize> LoopPlant<N> for RigidPlant<A, E>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: ContactGuard<N>,
{
    fn measure(&self, y: &RigidState<N>) -> Measurement<N> {
        measure_arm(PlantKind::Rigid, &self.arm, &self.env, &y.q, &y.qd, None)
    }

    fn input(&self, y: &RigidState<N>, command: &SVector<f64, N>) -> SVector<f64, N> {
        self.arm.jacobian(&y.q).transpose() * command
    }

    fn at_rest(&self, q: &SVector<f64, N>, _actuator: Option<SVector<f64, N>>) -> RigidState<N> {
        RigidState {
            q: *q,
            qd: SVector::zeros(),
        }
    }

    fn guard(&self, y: &RigidState<N>) -> f64 {
        self.env.guard(&self.arm.forward(&y.q))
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
    /// The control period is not finite and positive.
    #[error("control period must be finite and > 0, got {0}")]
    Period(f64),
}

/// Why a run stopped early.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LoopError {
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

/// One control sample as the loop hands it to an [`Observer`]; all plant quantities exact.
#[derive(Debug, Clone, Copy)]
pub struct LoopSample<'a, const N: usize> {
    /// Sample index `k`.
    pub k: usize,
    /// Time `t_k` (s).
    pub t: f64,
    /// The exact (noise-free) measurement.
    pub truth: &'a Measurement<N>,
    /// The contact at `t_k`.
    pub contact: &'a Contact<N>,
    /// The reference at `t_k`.
    pub reference: &'a Reference<N>,
    /// The controller's task-space command.
    pub command: &'a SVector<f64, N>,
    /// The controller's internal signals of this sample.
    pub diagnostics: &'a Diagnostics<N>,
}

/// Something that watches every control sample (metrics, traces, progress).
pub trait Observer<const N: usize> {
    /// Called once per control sample, in order.
    fn observe(&mut self, sample: &LoopSample<'_, N>);
}

impl<A: Observer<N>, B: Observer<N>, const N: usize> Observer<N> for (A, B) {
    fn observe(&mut self, sample: &LoopSample<'_, N>) {
        self.0.observe(sample);
        self.1.observe(sample);
    }
}

impl<O: Observer<N> + ?Sized, const N: usize> Observer<N> for &mut O {
    fn observe(&mut self, sample: &LoopSample<'_, N>) {
        (**self).observe(sample);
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

/// The plant integrator, built once per run.
enum Stepper<S> {
    Rk4(Rk4),
    Dopri5 { run: Dopri5Run<S>, guard: bool },
}

/// Seeded noise on the measured position, velocity and force.
struct Noise {
    cfg: NoiseConfig,
    rng: ChaCha8Rng,
}

impl Noise {
    fn perturb<const N: usize>(&mut self, m: &mut Measurement<N>) {
        let rng = &mut self.rng;
        let mut add = |v: &mut SVector<f64, N>, sd: f64| {
            if sd > 0.0 {
                v.iter_mut().for_each(|x| {
                    *x += sd * <StandardNormal as Distribution<f64>>::sample(&StandardNormal, rng)
                });
            }
        };
        add(&mut m.x, self.cfg.position);
        add(&mut m.x_dot, self.cfg.velocity);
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

/// Runs `controller` on `plant` from rest at joint angles `q0`, tracking `trajectory`, for
/// `cfg.steps` control samples, handing each to `observer`; `progress(n)` is told of every
/// `n` samples done (in batches of 1000).
///
/// The SEA's actuator starts where the controller asks (`initial_actuator_position`, from the
/// first measurement). Deterministic: the same inputs give the same samples bit for bit.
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
    cfg.validate()?;
    let dt = cfg.period;
    let mut outcome = LoopOutcome {
        samples: 0,
        events: 0,
        rhs_evals: 0,
        error: None,
    };
    let mut noise = cfg.noise.map(|cfg| Noise {
        cfg,
        rng: ChaCha8Rng::seed_from_u64(cfg.seed),
    });
    let mut measure = |y: &P::State| {
        let truth = plant.measure(y);
        let mut m = truth;
        if let Some(n) = &mut noise {
            n.perturb(&mut m);
        }
        (truth, m)
    };
    let rest = plant.at_rest(q0, None);
    let (_, m0) = measure(&rest);
    let start = match controller.initial_actuator_position(&m0, &trajectory.at(0.0), dt) {
        Ok(a) => a,
        Err(source) => {
            outcome.error = Some(LoopError::Control { t: 0.0, source });
            return Ok(outcome);
        }
    };
    let mut y = plant.at_rest(q0, start);
    let mut stepper = match cfg.integrator {
        IntegratorConfig::Rk4 { substeps } => Stepper::Rk4(Rk4::new(dt / f64::from(substeps))?),
        IntegratorConfig::Dopri5 {
            rtol,
            atol,
            wall_guard,
        } => Stepper::Dopri5 {
            run: Dopri5::new(rtol, atol)?.start(0.0, y),
            guard: wall_guard,
        },
    };
    for k in 0..cfg.steps {
        let t = k as f64 * dt;
        let (truth, m) = measure(&y);
        let reference = trajectory.at(t);
        let command = match controller.step(&m, &reference, dt) {
            Ok(u) => u,
            Err(source) => {
                outcome.error = Some(LoopError::Control { t, source });
                break;
            }
        };
        observer.observe(&LoopSample {
            k,
            t,
            truth: &truth,
            contact: &plant.contact(&y),
            reference: &reference,
            command: &command,
            diagnostics: &controller.diagnostics(),
        });
        outcome.samples = k + 1;
        let u = plant.input(&y, &command);
        let t1 = (k + 1) as f64 * dt;
        let mut f = |_: f64, s: &P::State| plant.derivative(s, &u);
        let advanced = match &mut stepper {
            Stepper::Rk4(rk4) => rk4.integrate(&mut f, t, &y, t1).inspect(|_| {
                outcome.rhs_evals += 4 * rk4.substeps(t1 - t);
            }),
            Stepper::Dopri5 { run, guard } => advance_dopri5(plant, run, *guard, &mut f, t1),
        };
        match advanced {
            Ok(next) => y = next,
            Err(e) => {
                outcome.error = Some(e.into());
                break;
            }
        }
        if (k + 1).is_multiple_of(1000) {
            progress(1000);
        }
    }
    if let Stepper::Dopri5 { run, .. } = &stepper {
        outcome.events = run.stats().events;
        outcome.rhs_evals = run.stats().rhs_evals;
    }
    progress(outcome.samples % 1000);
    Ok(outcome)
}

/// Advances a Dormand–Prince run to `t1`, stopping at (and passing) every guard crossing.
fn advance_dopri5<P, F, const N: usize>(
    plant: &P,
    run: &mut Dopri5Run<P::State>,
    guard: bool,
    f: &mut F,
    t1: f64,
) -> Result<P::State, IntegrateError<ModelError>>
where
    P: LoopPlant<N>,
    F: FnMut(f64, &P::State) -> Result<P::State, ModelError>,
{
    if guard {
        while run.advance_with_guard(f, &mut |_, s| plant.guard(s), t1)? == Advance::Event {}
    } else {
        run.advance(f, t1)?;
    }
    Ok(*run.state())
}
