//! The exact rig reproduces the sample loop as it was before the rig, bit for bit: a reference
//! loop written out here (measure the plant exactly, command, hold, integrate the period in
//! RK4 substeps) against `closed_loop::run` and a scenario run on `preset = "exact"`.

use impedance_ctrl::estimation::RawSample;
use impedance_ctrl::{
    ActuatorState, ImpedanceController, Measurement, ModelCompensation, NnCompensation,
    Transmission,
};
use nalgebra::{SVector, Vector2};
use sea_dynamics::{
    Elbow, Environment, InverseKinematics, JointSeaPlant, Kinematics, PaperPlant, PlanarTwoLink,
    Plant, SeaState, TaskSpace, Wall,
};
use sea_sim::closed_loop::{
    IntegratorConfig, LoopConfig, LoopSample, Observer, SampledController, run,
};
use sea_sim::integrate::rk4_substeps;
use sea_sim::reference::{HarmonicTrajectory, Trajectory};
use sea_sim::scenario::{Scenario, Variant};

/// `(x, ẋ, τ)` per sample.
#[derive(Default, PartialEq, Debug)]
struct Record(Vec<(Vector2<f64>, Vector2<f64>, Vector2<f64>)>);

impl Observer<2> for Record {
    fn observe(&mut self, s: &LoopSample<'_, 2>) {
        self.0.push((s.truth.x, s.truth.x_dot, *s.command));
    }
}

/// The measurement of an SEA plant's state as the loop made it: `x = f(q)`, `ẋ = J q̇`, `τ_f`
/// of the wall there, `ϑ, ϑ̇`, and for one SEA per joint the joints and `J` as transmission.
fn measure(arm: &PlanarTwoLink, wall: &Wall<2>, y: &SeaState<2>, joint: bool) -> Measurement<2> {
    let x = arm.forward(&y.q);
    let xd = arm.jacobian(&y.q) * y.q_dot;
    Measurement {
        x,
        x_dot: xd,
        actuator: Some(ActuatorState {
            theta: y.theta,
            theta_dot: y.theta_dot,
            transmission: joint.then(|| Transmission {
                link_position: y.q,
                jacobian: arm.jacobian(&y.q),
            }),
        }),
        force: wall.contact(&x, &xd).force,
    }
}

/// The reference loop on an SEA plant (`joint`: one SEA per joint).
fn reference_loop<P, C>(plant: &P, joint: bool, controller: &mut C, steps: usize) -> Record
where
    P: Plant<2, State = SeaState<2>>,
    C: SampledController<2>,
{
    let arm = PlanarTwoLink::paper();
    let wall = Wall::paper();
    let dt = 1e-3;
    let traj = HarmonicTrajectory::paper();
    let q0 = arm
        .inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)
        .unwrap();
    let relaxed = SeaState {
        q: q0,
        q_dot: SVector::zeros(),
        theta: if joint { q0 } else { arm.forward(&q0) },
        theta_dot: SVector::zeros(),
    };
    let start = controller
        .initial_actuator_position(&measure(&arm, &wall, &relaxed, joint), &traj.at(0.0), dt)
        .unwrap();
    let mut y = SeaState {
        theta: start.unwrap_or(relaxed.theta),
        ..relaxed
    };
    let mut out = Record::default();
    for k in 0..steps {
        let t = k as f64 * dt;
        let m = measure(&arm, &wall, &y, joint);
        let u = controller
            .step(&RawSample::of(&m, true), &traj.at(t), dt)
            .unwrap();
        out.0.push((m.x, m.x_dot, u));
        let t1 = (k + 1) as f64 * dt;
        y = rk4_substeps(&mut |_, s| plant.derivative(s, &u), t, &y, t1, 10).unwrap();
    }
    out
}

/// The same run through `closed_loop::run`.
fn loop_run<P, C>(plant: &P, controller: &mut C, steps: usize) -> Record
where
    P: sea_sim::closed_loop::LoopPlant<2>,
    C: SampledController<2>,
{
    let q0 = PlanarTwoLink::paper()
        .inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)
        .unwrap();
    let cfg = LoopConfig {
        period: 1e-3,
        steps,
        integrator: IntegratorConfig::Rk4 { substeps: 10 },
        noise: None,
    };
    let mut out = Record::default();
    let outcome = run(
        plant,
        controller,
        &HarmonicTrajectory::paper(),
        &q0,
        &cfg,
        &mut out,
        &|_| {},
    )
    .unwrap();
    assert!(outcome.error.is_none());
    out
}

fn params(variant: &str) -> (impedance_ctrl::Law<2>, impedance_ctrl::NnConfig) {
    let (ctrl, nn) = Scenario::paper()
        .variant_configs(Variant::from_name(variant).unwrap())
        .unwrap();
    (ctrl.validate::<2>().unwrap(), nn)
}

#[test]
fn the_loop_reproduces_the_reference_loop_bit_for_bit() {
    let steps = 1500;
    let paper = PaperPlant {
        arm: PlanarTwoLink::paper(),
        sea: sea_dynamics::Sea::paper(),
        env: Wall::paper(),
    };
    let (p, _) = params("model-consistent-sea");
    let model = || {
        let k = TaskSpace::new(PlanarTwoLink::paper(), Elbow::Positive);
        ImpedanceController::new(p, ModelCompensation::new(k))
    };
    assert_eq!(
        loop_run(&paper, &mut model(), steps),
        reference_loop(&paper, false, &mut model(), steps)
    );
    let (p, nn) = params("nn-consistent-joint-sea");
    let joint = JointSeaPlant {
        arm: PlanarTwoLink::paper(),
        sea: p.sea().unwrap().sea,
        env: Wall::paper(),
    };
    let network = || ImpedanceController::new(p, NnCompensation::<2, 9>::new(&nn).unwrap());
    let a = loop_run(&joint, &mut network(), steps);
    assert_eq!(a, reference_loop(&joint, true, &mut network(), steps));
    assert!(
        a.0.iter().any(|(_, _, u)| u.amax() > 1.0),
        "the run does something"
    );
}
