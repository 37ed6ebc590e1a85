//! The model-driven link observer (`docs/math.md` §6.1), against closed forms and the plants:
//!
//! - a right model leaves no lag at a bandwidth far below the motion's, where the α-β
//!   observer lags by its whole rate (a point mass under a sinusoidal force, exact solution);
//! - a constant unmodelled force `b` on a mass `m` leaves the α-β observer's lag under a
//!   constant acceleration, `v̂ − v = −(b/m) dt (g_0/g_1 − ½)`, with the gains written out;
//! - in the controller, on the paper plant and on one SEA per joint, the drive it builds from
//!   the spring's deflection makes the estimate follow the plant's true `ẋ` at 20 rad/s;
//! - what it lacks (a link model, an SEA, the model at the step) is a typed error.

use crate::common;

use impedance_ctrl::estimation::{
    AlphaBeta, EstimationConfig, EstimationError, EstimationStage, ForceSource, LinkDrive,
    ModelObserver, RawActuator, RawSample, VelocitySource,
};
use impedance_ctrl::{
    ActuatorConfig, ControlError, Form, ImpedanceController, LinkCompensation, MeasurementModel,
    ModelCompensation, ModelTerms, NnCompensation, Reference,
};
use nalgebra::{Matrix2, Vector2};
use sea_dynamics::{
    DynamicsTerms, Elbow, FreeSpace, InverseKinematics, JointSeaPlant, LinkDynamics, ModelError,
    PaperPlant, PlanarTwoLink, Sea, SeaState,
};

/// A point mass `m` under gravity `g` (along −y): `M = m I`, `C = 0`, `G = [0, m g]`.
struct PointMass {
    m: f64,
    g: f64,
}

impl LinkDynamics<2> for PointMass {
    fn dynamics(
        &self,
        _q: &Vector2<f64>,
        _q_dot: &Vector2<f64>,
    ) -> Result<DynamicsTerms<2>, ModelError> {
        Ok(DynamicsTerms {
            inertia: Matrix2::identity() * self.m,
            coriolis: Matrix2::zeros(),
            gravity: Vector2::new(0.0, self.m * self.g),
        })
    }

    fn potential_energy(&self, q: &Vector2<f64>) -> Result<f64, ModelError> {
        Ok(self.m * self.g * q.y)
    }
}

const DT: f64 = 1e-3;

/// The mass pushed by `f(t) = G + F₀ sin(Ωt)` along both axes from rest at `x₀`:
/// `v = F₀/(mΩ) (1 − cos Ωt)`, `x = x₀ + F₀/(mΩ) (t − sin(Ωt)/Ω)`; returns the largest
/// velocity error after `settle` s of the model observer and of the α-β observer, both at
/// `bandwidth`, and the largest `|v|`.
fn sinusoid_errors(bandwidth: f64, settle: f64) -> (f64, f64, f64) {
    let body = PointMass { m: 2.0, g: 9.81 };
    let (f0, w) = (3.0, 20.0);
    let x0 = Vector2::new(0.5, -0.2);
    let gravity = Vector2::new(0.0, body.m * body.g);
    let mut model = ModelObserver::<2>::new(bandwidth).unwrap();
    let mut alpha_beta = AlphaBeta::<2>::new(bandwidth).unwrap();
    let (mut worst_model, mut worst_ab, mut peak) = (0.0f64, 0.0f64, 0.0f64);
    for k in 0..3000 {
        let t = k as f64 * DT;
        let c = f0 / (body.m * w);
        let x = x0 + Vector2::repeat(c * (t - (w * t).sin() / w));
        let v = Vector2::repeat(c * (1.0 - (w * t).cos()));
        let force = gravity + Vector2::repeat(f0 * (w * t).sin());
        let ((_, vm), next) = model.update(&body, &x, &force, DT).unwrap();
        model = next;
        let (ab, next) = alpha_beta.update(&x, DT).unwrap();
        alpha_beta = next;
        if t >= settle {
            worst_model = worst_model.max((vm - v).amax());
            worst_ab = worst_ab.max((ab[1] - v).amax());
        }
        peak = peak.max(v.amax());
    }
    (worst_model, worst_ab, peak)
}

#[test]
fn a_right_model_leaves_no_lag_at_a_low_bandwidth() {
    // 5 rad/s against a 20 rad/s motion: the α-β observer misses most of it.
    let (model, alpha_beta, peak) = sinusoid_errors(5.0, 0.0);
    assert!(model <= 1e-4 * peak, "model observer: {model} of {peak}");
    assert!(
        alpha_beta >= 0.3 * peak,
        "α-β observer: {alpha_beta} of {peak}"
    );
}

#[test]
fn a_constant_model_error_leaves_the_alpha_beta_lag() {
    let (m, b, omega) = (2.0, 0.7, 50.0);
    let body = PointMass { m, g: 0.0 };
    let mut observer = ModelObserver::<2>::new(omega).unwrap();
    let given = Vector2::new(1.5, -0.5);
    let accel = (given + Vector2::repeat(b)) / m;
    let mut error = Vector2::zeros();
    for k in 0..5000 {
        let t = k as f64 * DT;
        let x = accel * (0.5 * t * t);
        let ((_, v), next) = observer.update(&body, &x, &given, DT).unwrap();
        observer = next;
        error = v - accel * t;
    }
    let theta = (-omega * DT).exp();
    let (g0, g1) = (1.0 - theta * theta, (1.0 - theta) * (1.0 - theta));
    let expected = -(b / m) * DT * (g0 / g1 - 0.5);
    for e in error.iter() {
        assert!(
            (e - expected).abs() <= 1e-9 * expected.abs(),
            "{e} against {expected}"
        );
    }
    // about 2δ/ω
    assert!((expected / (-2.0 * b / (m * omega)) - 1.0).abs() < 0.05);
}

/// The stage of the lab rig's SEA laws with the link's velocity from the model at `bandwidth`.
fn model_stage(bandwidth: f64) -> EstimationConfig {
    EstimationConfig {
        velocities: VelocitySource::Model { bandwidth },
        actuator_velocities: Some(VelocitySource::Observed { bandwidth: 3000.0 }),
        ..EstimationConfig::pass_through(0.2)
    }
}

#[test]
fn the_stage_refuses_what_the_observer_lacks() {
    let sample = RawSample {
        position: Vector2::new(0.8, 0.1),
        velocity: None,
        actuator: Some(RawActuator {
            position: Vector2::new(0.8, 0.3),
            velocity: None,
            transmission: None,
        }),
        force: Vector2::zeros(),
    };
    let mut stage = EstimationStage::<2>::new(model_stage(100.0)).unwrap();
    assert!(stage.needs_link_model());
    let before = stage;
    assert!(matches!(
        stage.step(&sample, DT),
        Err(EstimationError::LinkModelUnavailable { .. })
    ));
    assert_eq!(stage, before, "a refused step changes nothing");
    let body = PointMass { m: 1.0, g: 0.0 };
    let drive = LinkDrive {
        model: &body,
        actuation: Vector2::new(f64::NAN, 0.0),
    };
    assert_eq!(
        stage.step_with_model(&sample, DT, &drive),
        Err(EstimationError::BadInput {
            field: "link drive"
        })
    );
    assert_eq!(stage, before);
    let drive = LinkDrive {
        actuation: Vector2::zeros(),
        ..drive
    };
    assert!(stage.step_with_model(&sample, DT, &drive).is_ok());
    assert_eq!(
        EstimationStage::<2>::new(model_stage(0.0)).unwrap_err(),
        EstimationError::Config {
            field: "velocities.bandwidth",
            rule: "must be finite and > 0"
        }
    );
    let both = EstimationConfig {
        actuator_velocities: None,
        ..model_stage(100.0)
    };
    assert!(matches!(
        EstimationStage::<2>::new(both),
        Err(EstimationError::Config {
            field: "actuator_velocities",
            ..
        })
    ));
    // Without the model observer the stage needs no model.
    let plain = EstimationStage::<2>::new(EstimationConfig {
        force: ForceSource::Raw {
            rate_time_constant: 0.2,
        },
        ..EstimationConfig::pass_through(0.2)
    })
    .unwrap();
    assert!(!plain.needs_link_model());
}

#[test]
fn the_controller_refuses_a_model_observer_without_model_or_spring() {
    let unavailable = |r: Result<(), ControlError>| {
        assert!(
            matches!(
                r,
                Err(ControlError::Estimation(
                    EstimationError::LinkModelUnavailable { .. }
                ))
            ),
            "{r:?}"
        );
    };
    let sea = common::config(Form::Consistent, true)
        .validate::<2>()
        .unwrap();
    let rigid = common::config(Form::Consistent, false)
        .validate::<2>()
        .unwrap();
    let network = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
    unavailable(
        ImpedanceController::new(sea, network)
            .with_estimation(model_stage(100.0))
            .map(drop),
    );
    unavailable(
        ImpedanceController::new(rigid, ModelCompensation::new(common::task()))
            .with_estimation(model_stage(100.0))
            .map(drop),
    );
    assert!(
        ImpedanceController::new(sea, ModelCompensation::new(common::task()))
            .with_estimation(model_stage(100.0))
            .is_ok()
    );
}

/// The consistent model law on an SEA plant, from rest at `[0.85, 0.1]` m towards a point
/// 0.2 m away, its link velocity from the model observer at 20 rad/s on exact positions;
/// `joint`: one SEA per joint (the scenario's), else the paper's task-level SEA. Returns the
/// largest error of the estimated `ẋ` (the law's `ė + ẋ_d`) against the plant's, and the
/// largest `|ẋ|`.
fn closed_loop_velocity_error(joint: bool) -> (f64, f64) {
    let arm = PlanarTwoLink::paper();
    let task = common::task();
    let mut config = common::config(Form::Consistent, true);
    let sea = if joint {
        config.actuator = ActuatorConfig::Sea {
            inertia: impedance_ctrl::MatrixSpec::Diagonal(vec![0.3, 1.5]),
            stiffness: impedance_ctrl::MatrixSpec::Diagonal(vec![18.0, 92.0]),
        };
        config.gains.p = 40.0.into();
        config.coupling_gain_bound = Some(115.0);
        Sea::new(
            Matrix2::from_diagonal(&Vector2::new(0.3, 1.5)),
            Matrix2::from_diagonal(&Vector2::new(18.0, 92.0)),
        )
        .unwrap()
    } else {
        Sea::paper()
    };
    let mut c = ImpedanceController::new(
        config.validate::<2>().unwrap(),
        ModelCompensation::new(task),
    )
    .with_estimation(model_stage(20.0))
    .unwrap();
    let x0 = Vector2::new(0.85, 0.1);
    let reference = common::fixed(Vector2::new(0.7, 0.25));
    let q0 = arm.inverse(&x0, Elbow::Positive).unwrap();
    let readout = if joint {
        MeasurementModel::joint_sea(arm)
    } else {
        MeasurementModel::task_sea(arm)
    };
    // The sample the stage is given has positions only: its `ẋ` is the plant's, to compare.
    let measure = |y: &SeaState<2>| {
        let m = readout.sea(y, Vector2::zeros());
        (m, m.x_dot)
    };
    let mut y = SeaState {
        q: q0,
        q_dot: Vector2::zeros(),
        theta: Vector2::zeros(),
        theta_dot: Vector2::zeros(),
    };
    let theta0 = c
        .initial_actuator_position(&measure(&y).0, &reference(0.0), DT)
        .unwrap()
        .unwrap();
    y.theta = theta0;
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in 0..1500 {
        let (m, x_dot) = measure(&y);
        let r: Reference<2> = reference(k as f64 * DT);
        let u = c.step_sample(&RawSample::of(&m, false), &r, DT).unwrap();
        let estimated = c.diagnostics().e_dot + r.x_dot;
        worst = worst.max((estimated - x_dot).amax());
        peak = peak.max(x_dot.amax());
        y = if joint {
            common::hold(
                &JointSeaPlant {
                    arm,
                    sea,
                    env: FreeSpace,
                },
                y,
                &u,
                DT,
            )
        } else {
            common::hold(
                &PaperPlant {
                    arm,
                    sea,
                    env: FreeSpace,
                },
                y,
                &u,
                DT,
            )
        };
    }
    (worst, peak)
}

#[test]
fn in_the_loop_the_estimate_follows_the_plant_on_both_seas() {
    for joint in [false, true] {
        let (worst, peak) = closed_loop_velocity_error(joint);
        assert!(peak > 0.1, "the arm moves ({peak} m/s)");
        eprintln!("joint SEAs {joint}: velocity error {worst} m/s of {peak}");
        assert!(
            worst <= 1e-2 * peak,
            "joint SEAs {joint}: velocity error {worst} m/s of {peak}"
        );
    }
}

#[test]
fn a_model_compensation_hands_its_model_and_a_network_none() {
    let model = ModelCompensation::new(common::task());
    let network = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
    let x = Vector2::new(0.85, 0.1);
    let from_model = model
        .link_model()
        .unwrap()
        .dynamics(&x, &Vector2::zeros())
        .unwrap();
    assert_eq!(
        from_model,
        common::task().dynamics(&x, &Vector2::zeros()).unwrap()
    );
    assert!(network.link_model().is_none());
    // The gravity-only baseline is not handed M and C through the observer either.
    let gravity = ModelCompensation::new(common::task()).with_terms(ModelTerms::Gravity);
    assert!(gravity.link_model().is_none());
}
