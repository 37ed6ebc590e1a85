//! The paper's controllers without std: a `#![no_std]` + `alloc` library that a drive's
//! firmware would call, closing the 1 kHz loop around the paper's SEA plant (simulated here by
//! `sea-dynamics`, itself without std). A crate of its own (outside the workspace), so that its
//! whole dependency graph is impedance-ctrl's no_std graph (no dev-dependencies with std
//! features); it builds for a target that has no std at all (the impedance-ctrl README,
//! *Without std*), and its tests run it on the host:
//!
//! ```text
//! cargo build --manifest-path crates/impedance-ctrl/embedded/Cargo.toml --target thumbv7em-none-eabihf
//! cargo test --manifest-path crates/impedance-ctrl/embedded/Cargo.toml
//! ```
//!
//! [`Run`] names the controllers; [`closed_loop`] runs one and returns every command. The
//! network is pinned to the scalar kernel ([`impedance_ctrl::NnCompensation::with_kernel`]),
//! the one a target without CPU detection takes, so that a std build of this crate (feature
//! `std-libm`) gives the same numbers bit for bit (`examples/commands.rs` prints them).

#![cfg_attr(not(test), no_std)]

extern crate alloc;

use alloc::vec::Vec;

use impedance_ctrl::estimation::{
    ContactConfig, EstimationConfig, ForceSource, RawActuator, RawSample, VelocitySource,
};
use impedance_ctrl::{
    Compensation, ControlError, ControllerSpec, ImpedanceController, LinkCompensation,
    MeasurementModel, ModelCompensation, Reference,
};
use nalgebra::Vector2;
use rbfnn::{Isa, Kernel};
use sea_dynamics::math::{cos, sin};
use sea_dynamics::{
    Contact, Elbow, Environment, InverseKinematics, Kinematics, OdeState, PaperPlant,
    PlanarTwoLink, Plant, Sea, SeaState, TaskSpace, Wall,
};

/// The paper's plant: the arm, its task-level SEA and the wall.
type Paper = PaperPlant<PlanarTwoLink, Wall<2>, 2>;

/// Control period, s (1 kHz).
pub const DT: f64 = 1e-3;
/// RK4 substeps per period.
const SUBSTEPS: usize = 10;

/// The controllers run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Run {
    /// The NN law (consistent form) from zero weights, the paper's settings
    /// ([`ControllerSpec::default`]), exact measurements.
    Network,
    /// The model-based law (consistent form), exact measurements.
    Model,
    /// The NN law behind the estimation stage: positions only (the link rate by backward
    /// difference, the actuator's by an α-β-γ observer), the force tared and gated by a
    /// contact detector.
    NetworkEstimated,
}

impl Run {
    /// Every run.
    pub const ALL: [Run; 3] = [Run::Network, Run::Model, Run::NetworkEstimated];
}

/// An error of the closed loop: the controller's, or the plant's.
#[derive(Debug)]
pub enum LoopError {
    /// The controller refused a step.
    Control(ControlError),
    /// The plant model failed.
    Model(sea_dynamics::ModelError),
}

impl From<ControlError> for LoopError {
    fn from(e: ControlError) -> Self {
        Self::Control(e)
    }
}

impl From<sea_dynamics::ModelError> for LoopError {
    fn from(e: sea_dynamics::ModelError) -> Self {
        Self::Model(e)
    }
}

/// The paper's desired trajectory (Appendix C): `x_d = [0.1 sin t + cos t; sin 0.2t]` m.
pub fn desired(t: f64) -> Reference<2> {
    Reference {
        x: Vector2::new(0.1 * sin(t) + cos(t), sin(0.2 * t)),
        x_dot: Vector2::new(0.1 * cos(t) - sin(t), 0.2 * cos(0.2 * t)),
        x_ddot: Vector2::new(-0.1 * sin(t) - cos(t), -0.04 * sin(0.2 * t)),
    }
}

/// The plant driven by `u` held over one period: RK4 in [`SUBSTEPS`] substeps.
fn hold(plant: &Paper, mut y: SeaState<2>, u: &Vector2<f64>) -> Result<SeaState<2>, LoopError> {
    let h = DT / SUBSTEPS as f64;
    for _ in 0..SUBSTEPS {
        let k1 = plant.derivative(&y, u)?;
        let k2 = plant.derivative(&y.add_scaled(h / 2.0, &k1), u)?;
        let k3 = plant.derivative(&y.add_scaled(h / 2.0, &k2), u)?;
        let k4 = plant.derivative(&y.add_scaled(h, &k3), u)?;
        y = y
            .add_scaled(h / 6.0, &k1)
            .add_scaled(h / 3.0, &k2)
            .add_scaled(h / 3.0, &k3)
            .add_scaled(h / 6.0, &k4);
    }
    Ok(y)
}

/// The estimation stage of [`Run::NetworkEstimated`].
fn estimation() -> EstimationConfig {
    EstimationConfig {
        velocities: VelocitySource::BackwardDifference,
        actuator_velocities: Some(VelocitySource::Observed { bandwidth: 3000.0 }),
        force: ForceSource::Raw {
            rate_time_constant: 0.2,
        },
        tare_window: Some(0.5),
        contact: Some(ContactConfig::above_noise(0.1, 0.005, DT)),
        gate_force: true,
    }
}

/// Runs `run` for `steps` periods from rest at the paper's start `[0.85; 0.1]` m and returns
/// the commands, two values per period.
///
/// # Errors
/// The controller's or the plant's first error.
pub fn closed_loop(run: Run, steps: usize) -> Result<Vec<f64>, LoopError> {
    let spec = ControllerSpec::default();
    let scalar = Kernel::new(Isa::Scalar).map_err(ControlError::from)?;
    match run {
        Run::Network => {
            let nn = spec.network::<2, 9>()?.with_kernel(scalar);
            drive(ImpedanceController::new(spec.law()?, nn), run, steps)
        }
        Run::NetworkEstimated => {
            let nn = spec.network::<2, 9>()?.with_kernel(scalar);
            let controller =
                ImpedanceController::new(spec.law()?, nn).with_estimation(estimation())?;
            drive(controller, run, steps)
        }
        Run::Model => {
            let spec = spec.with_compensation(Compensation::Model);
            let model =
                ModelCompensation::new(TaskSpace::new(PlanarTwoLink::paper(), Elbow::Positive));
            drive(ImpedanceController::new(spec.law()?, model), run, steps)
        }
    }
}

/// The loop of [`closed_loop`] around `controller`.
fn drive<L: LinkCompensation<2>>(
    mut controller: ImpedanceController<L, 2>,
    run: Run,
    steps: usize,
) -> Result<Vec<f64>, LoopError> {
    let (arm, wall) = (PlanarTwoLink::paper(), Wall::paper());
    let plant = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: wall,
    };
    let sensors = MeasurementModel::task_sea(arm);
    let force = |s: &SeaState<2>| -> Vector2<f64> {
        let m = sensors.sea(s, Vector2::zeros());
        let Contact { force, .. } = wall.contact(&m.x, &m.x_dot);
        force
    };
    let q = arm.inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)?;
    let rest = SeaState {
        q,
        q_dot: Vector2::zeros(),
        theta: arm.forward(&q),
        theta_dot: Vector2::zeros(),
    };
    let start = controller.initial_actuator_position(
        &sensors.sea(&rest, force(&rest)),
        &desired(0.0),
        DT,
    )?;
    let mut state = SeaState {
        theta: start.unwrap_or(rest.theta),
        ..rest
    };
    let mut out = Vec::new();
    out.try_reserve_exact(2 * steps)
        .map_err(|_| ControlError::config("steps", "too many to keep"))?;
    for k in 0..steps {
        let t = k as f64 * DT;
        let m = sensors.sea(&state, force(&state));
        let tau = match run {
            Run::NetworkEstimated => {
                let sample = RawSample {
                    position: m.x,
                    velocity: None,
                    actuator: m.actuator.map(|a| RawActuator {
                        position: a.theta,
                        velocity: None,
                        transmission: a.transmission,
                    }),
                    force: m.force,
                };
                controller.step_sample(&sample, &desired(t), DT)?
            }
            Run::Network | Run::Model => controller.step(&m, &desired(t), DT)?,
        };
        out.extend_from_slice(tau.as_slice());
        state = hold(&plant, state, &tau)?;
    }
    Ok(out)
}
