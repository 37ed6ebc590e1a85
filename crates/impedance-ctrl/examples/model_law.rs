//! The model-based law (the consistent form of the paper's (14)) on the paper's SEA-driven
//! arm, with the arm's own model as the link compensation, in a 1 kHz loop.
//!
//! `cargo run --release -p impedance-ctrl --example model_law`

mod common;

use impedance_ctrl::{ImpedanceController, LawConfig, MeasurementModel, ModelCompensation};
use nalgebra::Vector2;
use sea_dynamics::{
    Elbow, Environment, InverseKinematics, Kinematics, PaperPlant, PlanarTwoLink, Sea, SeaState,
    TaskSpace, Wall,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (arm, wall) = (PlanarTwoLink::paper(), Wall::paper());
    // The default law (the model laws' validated settings, `ControllerConfig::default`); the
    // compensation from the arm's task-space model.
    let law = LawConfig::default().validate::<2>()?;
    let model = ModelCompensation::new(TaskSpace::new(arm, Elbow::Positive));
    let mut controller = ImpedanceController::new(law, model);
    let sensors = MeasurementModel::task_sea(arm);
    let force = |s: &SeaState<2>| {
        let m = sensors.sea(s, Vector2::zeros());
        wall.contact(&m.x, &m.x_dot).force
    };
    let q = arm.inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)?;
    let (zero, dt) = (Vector2::zeros(), 1e-3);
    let rest = SeaState {
        q,
        q_dot: zero,
        theta: arm.forward(&q),
        theta_dot: zero,
    };
    let m0 = sensors.sea(&rest, force(&rest));
    let start = controller.initial_actuator_position(&m0, &common::desired(0.0), dt)?;
    let mut state = SeaState {
        theta: start.unwrap_or(rest.theta),
        ..rest
    };
    let plant = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: wall,
    };
    let mut stats = common::Stats::default();
    for k in 0..20_000 {
        let t = k as f64 * dt;
        let tau = controller.step(&sensors.sea(&state, force(&state)), &common::desired(t), dt)?;
        stats.add(t, &arm.forward(&state.q), &force(&state));
        state = common::hold(&plant, state, &tau, dt);
    }
    stats.report("model law, paper plant, 20 s");
    Ok(())
}
