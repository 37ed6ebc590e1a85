//! The adaptive NN law on the paper's SEA-driven arm, in a 1 kHz loop written as a control
//! callback `|state, dt| -> command` (the shape of libfranka / franka-rs callbacks).
//!
//! `cargo run --release -p impedance-ctrl --example paper_nn`

mod common;

use impedance_ctrl::{ControlError, ControllerSpec, ImpedanceController, MeasurementModel};
use nalgebra::Vector2;
use sea_dynamics::{
    Elbow, Environment, InverseKinematics, Kinematics, PaperPlant, PlanarTwoLink, Sea, SeaState,
    Wall,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The controller: the paper's NN law with the settings validated on this plant.
    let spec = ControllerSpec::default();
    let mut controller = ImpedanceController::new(spec.law()?, spec.network::<2, 9>()?);
    let (arm, wall) = (PlanarTwoLink::paper(), Wall::paper());
    let sensors = MeasurementModel::task_sea(arm);
    // The force sensor at the end effector (here: the wall's contact model).
    let force = |s: &SeaState<2>| {
        let m = sensors.sea(s, Vector2::zeros());
        wall.contact(&m.x, &m.x_dot).force
    };
    // At rest at x = (0.85, 0.1) m; the actuators start where the law wants them.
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

    // The control callback: state in, command out, once per millisecond.
    let mut t = 0.0;
    let mut callback = |state: &SeaState<2>, dt: f64| -> Result<Vector2<f64>, ControlError> {
        let tau = controller.step(&sensors.sea(state, force(state)), &common::desired(t), dt)?;
        t += dt;
        Ok(tau)
    };

    let plant = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: wall,
    };
    let mut stats = common::Stats::default();
    for k in 0..20_000 {
        let tau = callback(&state, dt)?;
        stats.add(k as f64 * dt, &arm.forward(&state.q), &force(&state));
        state = common::hold(&plant, state, &tau, dt);
    }
    stats.report("NN law, paper plant, 20 s");
    Ok(())
}
