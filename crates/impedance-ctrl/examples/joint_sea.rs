//! One SEA per joint: the consistent model-based law drives the motors of the paper's arm
//! through joint springs (`K_q = diag(18, 92) N m/rad`, `M_q = diag(0.3, 1.5) kg m²`, the
//! paper scenario's `[joint_sea]`), the measurement carrying the joint angles and `J(q)`.
//!
//! `cargo run --release -p impedance-ctrl --example joint_sea`

mod common;

use impedance_ctrl::law::{ConsistentSeaConfig, SeaConfig};
use impedance_ctrl::{
    ImpedanceController, LawConfig, MatrixSpec, MeasurementModel, ModelCompensation,
};
use nalgebra::{Matrix2, Vector2};
use sea_dynamics::{
    Elbow, Environment, InverseKinematics, JointSeaPlant, PlanarTwoLink, Sea, SeaState, TaskSpace,
    Wall,
};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (arm, wall) = (PlanarTwoLink::paper(), Wall::paper());
    // The joint SEAs, and the coupling condition for them: β P > ½ b² / λ_min(K_1) with
    // b = 115 ≥ ‖J⁻ᵀ K_q‖ over the workspace, so P = 40 (docs/math.md §3.2).
    let mut law = ConsistentSeaConfig::default();
    law.actuator = SeaConfig::new(
        MatrixSpec::Diagonal(vec![0.3, 1.5]),
        MatrixSpec::Diagonal(vec![18.0, 92.0]),
    );
    law.gains.p = 40.0.into();
    law.coupling_gain_bound = Some(115.0);
    let law = LawConfig::ConsistentSea(law).validate::<2>()?;
    let model = ModelCompensation::new(TaskSpace::new(arm, Elbow::Positive));
    let mut controller = ImpedanceController::new(law, model);
    let sensors = MeasurementModel::joint_sea(arm);
    let force = |s: &SeaState<2>| {
        let m = sensors.sea(s, Vector2::zeros());
        wall.contact(&m.x, &m.x_dot).force
    };
    let q = arm.inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)?;
    let (zero, dt) = (Vector2::zeros(), 1e-3);
    // The motors at the joint angles (springs relaxed), moved to ϑ_d(0) before the start.
    let rest = SeaState {
        q,
        q_dot: zero,
        theta: q,
        theta_dot: zero,
    };
    let m0 = sensors.sea(&rest, force(&rest));
    let start = controller.initial_actuator_position(&m0, &common::desired(0.0), dt)?;
    let mut state = SeaState {
        theta: start.unwrap_or(q),
        ..rest
    };
    let sea = Sea::new(
        Matrix2::from_diagonal(&Vector2::new(0.3, 1.5)),
        Matrix2::from_diagonal(&Vector2::new(18.0, 92.0)),
    )?;
    let plant = JointSeaPlant {
        arm,
        sea,
        env: wall,
    };
    let mut stats = common::Stats::default();
    for k in 0..20_000 {
        let t = k as f64 * dt;
        let m = sensors.sea(&state, force(&state));
        let tau = controller.step(&m, &common::desired(t), dt)?;
        stats.add(t, &m.x, &m.force);
        state = common::hold(&plant, state, &tau, dt);
    }
    stats.report("model law, one SEA per joint, 20 s");
    Ok(())
}
