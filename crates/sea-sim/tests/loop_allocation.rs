//! The closed loop allocates nothing per step: with the paper's NN law on the SEA plant and on
//! the joint-SEA plant, exact and with every sensor of the rig on, a run of 2,000 samples
//! allocates exactly as often as a run of 200 (the binary's counting global allocator,
//! `allocation-counter`'s, which counts the calling thread's allocations; the loop runs on it).

use crate::common::allocations_during;
use impedance_ctrl::estimation::{ContactConfig, EstimationConfig, ForceSource, VelocitySource};
use impedance_ctrl::{ImpedanceController, NnCompensation};
use sea_dynamics::{Elbow, InverseKinematics, JointSeaPlant, PaperPlant, PlanarTwoLink, Sea, Wall};
use sea_sim::closed_loop::{
    IntegratorConfig, LoopConfig, LoopPlant, LoopSample, NoiseConfig, Observer, run_on,
};
use sea_sim::reference::HarmonicTrajectory;
use sea_sim::rig::{Encoder, Preset, Rig, RigSettings, SensorsConfig, Velocities};
use sea_sim::scenario::{Scenario, Variant};

/// Sums the measured positions (so the loop's output is used) without storing anything.
struct Sum(f64);

impl Observer<2> for Sum {
    fn observe(&mut self, s: &LoopSample<'_, 2>) {
        self.0 += s.truth.x.sum();
    }
}

/// Every sensor and actuator stage on, in the units of `variant`'s plant: the harsh preset with
/// white noise on the encoders, and with measured (noisy) or estimated velocities.
fn every_sensor(variant: Variant, estimated: bool) -> RigSettings<2> {
    let harsh = SensorsConfig::preset(Preset::Harsh).values();
    let mut s = harsh.settings(variant.actuation);
    s.joints.noise = 1e-5;
    s.motors = Encoder {
        noise: 1e-6,
        ..s.motors
    };
    if !estimated {
        s.velocities = Velocities::Measured { noise: 1e-3 };
    }
    s
}

/// Allocations of one closed-loop run of `steps` samples of `variant` on `plant` through `rig`
/// (the exact rig when `None`), controller built beforehand.
fn allocations_of_run<P: LoopPlant<2>>(
    plant: &P,
    variant: &str,
    steps: usize,
    rig: Option<RigSettings<2>>,
) -> usize {
    let scenario = Scenario::paper();
    let (ctrl, nn) = scenario
        .variant_configs(Variant::from_name(variant).unwrap())
        .unwrap();
    let params = ctrl.validate::<2>().unwrap();
    let nn = NnCompensation::<2, 9>::new(&nn).unwrap();
    // On a rig, every part of the estimation stage is on: observers, tare and detector.
    let estimation = match rig {
        None => EstimationConfig::pass_through(ctrl.force_rate_time_constant),
        Some(_) => EstimationConfig {
            velocities: VelocitySource::BackwardDifference,
            actuator_velocities: Some(VelocitySource::Observed { bandwidth: 3000.0 }),
            force: ForceSource::Raw {
                rate_time_constant: ctrl.force_rate_time_constant,
            },
            tare_window: Some(0.05),
            contact: Some(ContactConfig::above_noise(1e-3, 0.005, 1e-3)),
            gate_force: false,
        },
    };
    let mut controller = ImpedanceController::new(params, nn)
        .with_estimation(estimation)
        .unwrap();
    let arm = PlanarTwoLink::paper();
    let q0 = arm
        .inverse(&nalgebra::Vector2::new(0.85, 0.1), Elbow::Positive)
        .unwrap();
    let cfg = LoopConfig {
        period: 1e-3,
        steps,
        integrator: IntegratorConfig::Rk4 { substeps: 10 },
        noise: rig.map(|_| NoiseConfig {
            seed: 3,
            position: 1e-6,
            velocity: 1e-5,
            force: 1e-3,
        }),
    };
    let trajectory = HarmonicTrajectory::paper();
    let mut sum = Sum(0.0);
    let mut outcome = None;
    let allocations = allocations_during(|| {
        let rig = Rig::new(&rig.unwrap_or_else(RigSettings::exact), cfg.period).unwrap();
        outcome = Some(run_on(
            plant,
            &mut controller,
            &trajectory,
            &q0,
            &cfg,
            rig,
            &mut sum,
            &|_| {},
        ));
    });
    let outcome = outcome.expect("the run ran").unwrap();
    assert!(outcome.error.is_none() && sum.0.is_finite());
    allocations
}

#[test]
fn allocations_do_not_grow_with_the_run() {
    let arm = PlanarTwoLink::paper();
    let paper = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: Wall::paper(),
    };
    let v = Variant::from_name("nn-consistent-sea").unwrap();
    for rig in [
        None,
        Some(every_sensor(v, true)),
        Some(every_sensor(v, false)),
    ] {
        let short = allocations_of_run(&paper, "nn-consistent-sea", 200, rig);
        let long = allocations_of_run(&paper, "nn-consistent-sea", 2_000, rig);
        // The counter is installed and sees the run's setup (the rig, the controller's scratch).
        assert!(short > 0, "no allocation seen at all");
        assert_eq!(
            short, long,
            "paper plant, rig {rig:?}, 200 steps: {short} allocations, 2000 steps: {long}"
        );
    }
}

#[test]
fn joint_sea_allocations_do_not_grow_with_the_run() {
    let scenario = Scenario::paper();
    let v = Variant::from_name("nn-consistent-joint-sea").unwrap();
    let (ctrl, _) = scenario.variant_configs(v).unwrap();
    let sea = ctrl.validate::<2>().unwrap().sea().unwrap().sea;
    let joint = JointSeaPlant {
        arm: PlanarTwoLink::paper(),
        sea,
        env: Wall::paper(),
    };
    for rig in [None, Some(every_sensor(v, true))] {
        let short = allocations_of_run(&joint, "nn-consistent-joint-sea", 200, rig);
        let long = allocations_of_run(&joint, "nn-consistent-joint-sea", 2_000, rig);
        // The counter is installed and sees the run's setup (the rig, the controller's scratch).
        assert!(short > 0, "no allocation seen at all");
        assert_eq!(
            short, long,
            "joint-SEA plant, rig {rig:?}, 200 steps: {short} allocations, 2000 steps: {long}"
        );
    }
}
