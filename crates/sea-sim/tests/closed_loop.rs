//! The closed loop against the open-loop plant, and its determinism.

use impedance_ctrl::estimation::RawSample;
use impedance_ctrl::{ControlError, Diagnostics, Measurement, Reference};
use impedance_ctrl::{ImpedanceController, ModelCompensation};
use nalgebra::{SVector, Vector2};
use sea_dynamics::{
    Elbow, FreeSpace, InverseKinematics, JointSeaPlant, PaperPlant, PlanarTwoLink, RigidPlant, Sea,
    TaskSpace, Wall,
};
use sea_sim::closed_loop::{
    IntegratorConfig, LoopConfig, LoopPlant, LoopSample, Observer, SampledController, run,
};
use sea_sim::command::{CommandHistory, CommandRow};
use sea_sim::integrate::Rk4;
use sea_sim::open_loop::{Solver, simulate};
use sea_sim::reference::HarmonicTrajectory;

/// Commands nothing and starts no actuator; fails with a typed model error after
/// `fail_after` samples, if set.
#[derive(Default)]
struct Zero {
    fail_after: Option<usize>,
    taken: usize,
}

impl SampledController<2> for Zero {
    fn initial_actuator_position(
        &mut self,
        _: &Measurement<2>,
        _: &Reference<2>,
        _: f64,
    ) -> Result<Option<SVector<f64, 2>>, ControlError> {
        Ok(None)
    }
    fn step(
        &mut self,
        _: &RawSample<2>,
        _: &Reference<2>,
        _: f64,
    ) -> Result<SVector<f64, 2>, ControlError> {
        self.taken += 1;
        match self.fail_after {
            Some(n) if self.taken > n => {
                Err(ControlError::Model(sea_dynamics::ModelError::Singular {
                    sigma_bound: 0.0,
                    threshold: 1e-3,
                }))
            }
            _ => Ok(SVector::zeros()),
        }
    }
    fn diagnostics(&self) -> Diagnostics<2> {
        Diagnostics::default()
    }
}

/// Records the joint-space state sequence through the measured positions.
#[derive(Default)]
struct Positions(Vec<Vector2<f64>>);

impl Observer<2> for Positions {
    fn observe(&mut self, s: &LoopSample<'_, 2>) {
        self.0.push(s.truth.x);
    }
}

fn cfg(steps: usize) -> LoopConfig {
    LoopConfig {
        period: 1e-3,
        steps,
        integrator: IntegratorConfig::Rk4 { substeps: 10 },
        noise: None,
    }
}

fn q0() -> Vector2<f64> {
    PlanarTwoLink::paper()
        .inverse(&Vector2::new(0.85, 0.39), Elbow::Positive)
        .unwrap()
}

/// The zero-command loop (falling under gravity into the wall) equals `open_loop::simulate`
/// with the same held commands, bit for bit, for both plants.
fn zero_loop_matches_open_loop<P: LoopPlant<2>>(plant: &P)
where
    P::State: PartialEq + std::fmt::Debug,
{
    let steps = 300;
    let mut seen = Positions::default();
    let traj = HarmonicTrajectory::paper();
    let outcome = run(
        plant,
        &mut Zero::default(),
        &traj,
        &q0(),
        &cfg(steps),
        &mut seen,
        &|_| {},
    )
    .unwrap();
    assert_eq!(outcome.samples, steps);
    assert!(outcome.error.is_none());
    let rows = (0..=steps)
        .map(|k| CommandRow {
            t: k as f64 * 1e-3,
            u: Vector2::zeros(),
        })
        .collect();
    let history = CommandHistory::new(rows).unwrap();
    let y0 = plant.at_rest(&q0(), None);
    let open = simulate(
        plant,
        &y0,
        &history,
        &Solver::Rk4(Rk4::new(1e-4).unwrap()),
        None,
    )
    .unwrap();
    for (k, x) in seen.0.iter().enumerate() {
        let expected = plant.measure(&open.samples[k].state).x;
        assert_eq!(*x, expected, "sample {k}");
    }
}

#[test]
fn zero_command_rigid_equals_open_loop() {
    zero_loop_matches_open_loop(&RigidPlant {
        arm: PlanarTwoLink::paper(),
        env: Wall::paper(),
    });
}

#[test]
fn zero_command_paper_plant_equals_open_loop() {
    zero_loop_matches_open_loop(&PaperPlant {
        arm: PlanarTwoLink::paper(),
        sea: Sea::paper(),
        env: Wall::paper(),
    });
}

#[test]
fn zero_command_joint_sea_plant_equals_open_loop() {
    zero_loop_matches_open_loop(&JointSeaPlant {
        arm: PlanarTwoLink::paper(),
        sea: Sea::paper(),
        env: Wall::paper(),
    });
}

/// Worst tracking error after `from` s and the largest command.
struct Tracking {
    from: f64,
    worst: f64,
    max_command: f64,
}

impl Observer<2> for Tracking {
    fn observe(&mut self, s: &LoopSample<'_, 2>) {
        if s.t >= self.from {
            self.worst = self.worst.max((s.truth.x - s.reference.x).norm());
        }
        self.max_command = self.max_command.max(s.command.amax());
    }
}

/// A 3 s closed-loop run of the consistent model law on the joint-SEA plant (the paper
/// scenario's `[joint_sea]` actuators and gains, free space): bounded, and tracking the
/// paper's trajectory within 5 mm from 2 s on (measured: 2.2 mm), from the start 0.18 m off.
#[test]
fn joint_sea_closed_loop_tracks() {
    let scenario = sea_sim::scenario::Scenario::paper();
    let v = sea_sim::scenario::Variant::from_name("model-consistent-joint-sea").unwrap();
    let (ctrl, _) = scenario.variant_configs(v).unwrap();
    let params = ctrl.validate::<2>().unwrap();
    let sea = params.sea().unwrap().sea;
    let arm = PlanarTwoLink::paper();
    let plant = JointSeaPlant {
        arm,
        sea,
        env: FreeSpace,
    };
    let mut controller = ImpedanceController::new(
        params,
        ModelCompensation::new(TaskSpace::new(arm, Elbow::Positive)),
    );
    let q0 = arm
        .inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)
        .unwrap();
    let mut seen = Tracking {
        from: 2.0,
        worst: 0.0,
        max_command: 0.0,
    };
    let outcome = run(
        &plant,
        &mut controller,
        &HarmonicTrajectory::paper(),
        &q0,
        &cfg(3000),
        &mut seen,
        &|_| {},
    )
    .unwrap();
    assert!(outcome.error.is_none(), "{:?}", outcome.error);
    assert_eq!(outcome.samples, 3000);
    assert!(seen.worst < 5e-3, "error {} m after 2 s", seen.worst);
    assert!(seen.max_command.is_finite());
}

#[test]
fn dopri5_with_guard_agrees_with_rk4() {
    let plant = RigidPlant {
        arm: PlanarTwoLink::paper(),
        env: Wall::paper(),
    };
    let traj = HarmonicTrajectory::paper();
    let mut a = Positions::default();
    let mut b = Positions::default();
    run(
        &plant,
        &mut Zero::default(),
        &traj,
        &q0(),
        &cfg(300),
        &mut a,
        &|_| {},
    )
    .unwrap();
    let dp = LoopConfig {
        integrator: IntegratorConfig::Dopri5 {
            rtol: 1e-10,
            atol: 1e-12,
            wall_guard: true,
        },
        ..cfg(300)
    };
    let out = run(
        &plant,
        &mut Zero::default(),
        &traj,
        &q0(),
        &dp,
        &mut b,
        &|_| {},
    )
    .unwrap();
    assert!(out.error.is_none());
    let worst =
        a.0.iter()
            .zip(&b.0)
            .map(|(x, y)| (x - y).amax())
            .fold(0.0, f64::max);
    assert!(worst < 1e-7, "RK4 and DP5 differ by {worst} m");
}

#[test]
fn invalid_loop_config_is_an_error() {
    let plant = RigidPlant {
        arm: PlanarTwoLink::paper(),
        env: Wall::paper(),
    };
    let bad = LoopConfig {
        integrator: IntegratorConfig::Rk4 { substeps: 0 },
        ..cfg(10)
    };
    let traj = HarmonicTrajectory::paper();
    let mut seen = Positions::default();
    assert!(
        run(
            &plant,
            &mut Zero::default(),
            &traj,
            &q0(),
            &bad,
            &mut seen,
            &|_| {}
        )
        .is_err()
    );
}

/// A controller error mid-run ends the run cleanly: the samples before it are observed, the
/// error is recorded, nothing panics.
#[test]
fn controller_error_mid_run_is_recorded() {
    let plant = RigidPlant {
        arm: PlanarTwoLink::paper(),
        env: Wall::paper(),
    };
    let mut seen = Positions::default();
    let mut controller = Zero {
        fail_after: Some(50),
        taken: 0,
    };
    let outcome = run(
        &plant,
        &mut controller,
        &HarmonicTrajectory::paper(),
        &q0(),
        &cfg(300),
        &mut seen,
        &|_| {},
    )
    .unwrap();
    assert_eq!(outcome.samples, 50);
    assert_eq!(seen.0.len(), 50);
    let message = outcome.error.expect("the error is recorded").to_string();
    assert!(message.contains("singular"), "{message}");
}

/// RK4 takes exactly the configured substeps in every control period: over a 40 s run at
/// 1 kHz with 10 substeps, 4 × 10 × 40 000 right-hand side evaluations, counted at the plant.
#[test]
fn rk4_takes_exactly_the_configured_substeps() {
    use std::cell::Cell;

    /// A plant that counts its right-hand side evaluations.
    struct Counting<'a> {
        inner: RigidPlant<PlanarTwoLink, FreeSpace>,
        calls: &'a Cell<u64>,
    }
    impl sea_dynamics::Plant<2> for Counting<'_> {
        type State = sea_dynamics::RigidState<2>;
        fn derivative(
            &self,
            y: &Self::State,
            u: &SVector<f64, 2>,
        ) -> Result<Self::State, sea_dynamics::ModelError> {
            self.calls.set(self.calls.get() + 1);
            self.inner.derivative(y, u)
        }
        fn energy(&self, y: &Self::State) -> Result<f64, sea_dynamics::ModelError> {
            self.inner.energy(y)
        }
        fn joints(&self, y: &Self::State) -> (SVector<f64, 2>, SVector<f64, 2>) {
            self.inner.joints(y)
        }
        fn contact(&self, y: &Self::State) -> sea_dynamics::Contact<2> {
            self.inner.contact(y)
        }
    }
    impl LoopPlant<2> for Counting<'_> {
        fn signals(&self, y: &Self::State) -> sea_sim::closed_loop::PlantSignals<2> {
            self.inner.signals(y)
        }
        fn measurement(&self, s: &sea_sim::closed_loop::PlantSignals<2>) -> Measurement<2> {
            self.inner.measurement(s)
        }
        fn input(&self, y: &Self::State, c: &SVector<f64, 2>) -> SVector<f64, 2> {
            self.inner.input(y, c)
        }
        fn at_rest(&self, q: &SVector<f64, 2>, a: Option<SVector<f64, 2>>) -> Self::State {
            self.inner.at_rest(q, a)
        }
        fn guard(&self, y: &Self::State) -> f64 {
            self.inner.guard(y)
        }
    }
    let calls = Cell::new(0);
    let plant = Counting {
        inner: RigidPlant {
            arm: PlanarTwoLink::paper(),
            env: FreeSpace,
        },
        calls: &calls,
    };
    let steps = 40_000;
    let outcome = run(
        &plant,
        &mut Zero::default(),
        &HarmonicTrajectory::paper(),
        &q0(),
        &cfg(steps),
        &mut Positions::default(),
        &|_| {},
    )
    .unwrap();
    assert!(outcome.error.is_none());
    assert_eq!(calls.get(), 4 * 10 * steps as u64);
    assert_eq!(outcome.rhs_evals, calls.get());
}
