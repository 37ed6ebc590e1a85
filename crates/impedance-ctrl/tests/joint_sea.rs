//! The consistent law on SEAs that act in joint coordinates (`docs/math.md` §3.2):
//! `ϑ_d = q_j + K_p⁻¹ Jᵀ u_x`, `τ = K_p(ϑ − q_j) + M_p(ϑ̈_d − β ϑ̃̇) − K_2 η − P ϑ̃`.
//!
//! - With `J = I` and `q_j = x` it is the task-level law, bit for bit.
//! - On the joint-SEA plant with the actuator on its desired motion, the springs deliver the
//!   rigid law's joint torques `Jᵀ u_x` (checked against the rigid plant) and the link obeys
//!   `M_x ż + C_x z = −K_1 z`; off it, `V̇` matches the derivation with the cross term
//!   `zᵀ J⁻ᵀ K_p ϑ̃`.
//! - The literal law refuses a joint measurement with a typed error.

use crate::common;

use impedance_ctrl::{
    ActuatorConfig, ActuatorErrors, ActuatorState, ConsistentSea, ControlError, Form,
    ImpedanceController, ImpedanceTarget, Law, LinkCompensation, Measurement, ModelCompensation,
    NnCompensation, Reference, Transmission, consistent_virtual_control,
};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;
use sea_dynamics::{
    Environment, FreeSpace, JointSeaPlant, PlanarTwoLink, Plant, RigidPlant, RigidState, Sea,
    SeaState, Wall,
};

/// The joint SEAs of the paper scenario's `-joint-sea` variants: `M_q = diag(0.3, 1.5)`,
/// `K_q = diag(18, 92)`, with `P = 40` and the coupling bound `b = 115`.
fn joint_params() -> Law<2> {
    let mut c = common::config(Form::Consistent, true);
    c.actuator = ActuatorConfig::Sea {
        inertia: impedance_ctrl::MatrixSpec::Diagonal(vec![0.3, 1.5]),
        stiffness: impedance_ctrl::MatrixSpec::Diagonal(vec![18.0, 92.0]),
    };
    c.gains.p = 40.0.into();
    c.coupling_gain_bound = Some(115.0);
    c.validate::<2>().unwrap()
}

/// The consistent SEA law of `law`.
fn consistent(law: &Law<2>) -> ConsistentSea<2> {
    match law {
        Law::ConsistentSea(l) => *l,
        other => panic!("expected the consistent SEA law, got {other:?}"),
    }
}

/// The gains of [`joint_params`], written out (not read back from the law).
struct Gains {
    k1: Matrix2<f64>,
    k2: Matrix2<f64>,
    beta: f64,
    p: Matrix2<f64>,
    target: ImpedanceTarget<2>,
}

fn gains() -> Gains {
    let i = Matrix2::identity();
    Gains {
        k1: i * 30.0,
        k2: i * 40.0,
        beta: 10.0,
        p: i * 40.0,
        target: ImpedanceTarget::new(i * 20.0, i * 4.0).unwrap(),
    }
}

fn joint_sea() -> Sea<2> {
    Sea::new(
        Matrix2::from_diagonal(&Vector2::new(0.3, 1.5)),
        Matrix2::from_diagonal(&Vector2::new(18.0, 92.0)),
    )
    .unwrap()
}

fn v2() -> impl Strategy<Value = Vector2<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64).prop_map(|(a, b)| Vector2::new(a, b))
}

fn reference(k: usize) -> Reference<2> {
    let t = k as f64 * 1e-3;
    Reference {
        x: Vector2::new(t.cos() + 0.1 * t.sin(), (0.2 * t).sin()),
        x_dot: Vector2::new(-t.sin() + 0.1 * t.cos(), 0.2 * (0.2 * t).cos()),
        x_ddot: Vector2::new(-t.cos() - 0.1 * t.sin(), -0.04 * (0.2 * t).sin()),
    }
}

/// A sequence of measurements that move, touch the wall and carry actuator states off their
/// desired ones.
fn measurement(k: usize, transmission: bool) -> Measurement<2> {
    let s = k as f64 * 1e-2;
    let q = Vector2::new(0.85 - 0.1 * s, 0.1 + 0.4 * s);
    Measurement {
        x: q,
        x_dot: Vector2::new(-0.1 + 0.01 * s.sin(), 0.4 - 0.02 * s),
        actuator: Some(ActuatorState {
            theta: q + Vector2::new(0.05 * s.cos(), 0.3 - 0.1 * s),
            theta_dot: Vector2::new(0.2 * s.sin(), -0.1),
            transmission: transmission.then_some(Transmission {
                link_position: q,
                jacobian: Matrix2::identity(),
            }),
        }),
        force: Vector2::new(0.0, (500.0 * (q.y - 0.4)).max(0.0)),
    }
}

/// The same controller stepped on the task-level measurement and on the same measurement
/// with an identity transmission gives the same bits, step after step.
fn identity_transmission_is_the_task_level_law<L: LinkCompensation<2> + Clone>(compensation: L) {
    let params = common::config(Form::Consistent, true)
        .validate::<2>()
        .unwrap();
    let mut task = ImpedanceController::new(params, compensation.clone());
    let mut joint = ImpedanceController::new(params, compensation);
    let dt = 1e-3;
    let start = |c: &mut ImpedanceController<L, 2>, t| {
        c.initial_actuator_position(&measurement(0, t), &reference(0), dt)
            .unwrap()
            .unwrap()
    };
    let (a, b) = (start(&mut task, false), start(&mut joint, true));
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits));
    for k in 0..200 {
        let a = task
            .step(&measurement(k, false), &reference(k), dt)
            .unwrap();
        let b = joint
            .step(&measurement(k, true), &reference(k), dt)
            .unwrap();
        assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "step {k}");
        assert_eq!(task.diagnostics(), joint.diagnostics(), "step {k}");
    }
    // The run touched the wall and moved the actuator: the comparison saw every term.
    assert!(measurement(199, false).force.y > 0.0);
    assert!(task.diagnostics().theta_tilde.norm() > 1e-3);
}

#[test]
fn identity_transmission_gives_the_task_level_law_bit_for_bit() {
    identity_transmission_is_the_task_level_law(ModelCompensation::new(common::task()));
    identity_transmission_is_the_task_level_law(
        NnCompensation::<2, 9>::new(&common::nn_config()).unwrap(),
    );
}

/// A transmission other than the identity changes the command (else the test above could
/// not tell a law that ignores the transmission).
#[test]
fn a_real_transmission_changes_the_command() {
    let params = common::config(Form::Consistent, true)
        .validate::<2>()
        .unwrap();
    let step = |jacobian: Matrix2<f64>| {
        let mut c = ImpedanceController::new(params, ModelCompensation::new(common::task()));
        let mut m = measurement(50, true);
        if let Some(a) = &mut m.actuator {
            a.transmission = Some(Transmission {
                link_position: m.x,
                jacobian,
            });
        }
        c.step(&m, &reference(50), 1e-3).unwrap()
    };
    assert_ne!(
        step(Matrix2::identity()),
        step(Matrix2::new(1.0, 0.2, -0.1, 0.9))
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    /// On the joint-SEA plant, with the exact model and no filter lag: the controller's
    /// virtual control at the first sample (`initial_actuator_position`, the raw `ϑ_d`) puts the
    /// motors where the springs deliver `Jᵀ u_x`, `u_x = h + τ_f − K_1 z` computed here from
    /// the task-space model; with `ϑ = ϑ_d`, `ϑ̇ = ϑ̇_d = 0` (the filter starts at rest there)
    /// the first step sees `ϑ̃ = η = 0`, and the arm moves exactly as the rigid arm under the
    /// rigid law's joint torques (an independent reference, `RigidPlant`), the link obeying
    /// `M_x ż + C_x z = −K_1 z`. At random states, against the paper's wall.
    #[test]
    fn the_joint_law_reduces_to_the_rigid_law_when_the_motors_track(
        q1 in -3.0..3.0f64, q2 in 0.3..2.8f64, qd in v2(), xd_ref in v2(), xdd_ref in v2(),
        e in v2(),
    ) {
        let params = joint_params();
        let g = gains();
        let task = common::task();
        let arm = PlanarTwoLink::paper();
        let wall = Wall::paper();
        let q = Vector2::new(q1, q2);
        let ts = task.at_joint(&q, &qd).unwrap();
        let (mx, cx, gx) = (ts.terms.inertia, ts.terms.coriolis, ts.terms.gravity);
        let force = wall.contact(&ts.x, &ts.x_dot).force;
        let r = Reference { x: ts.x - e * 0.1, x_dot: xd_ref, x_ddot: xdd_ref };
        // The law's signals (§2), the force rate 0 at the first sample.
        let target = &g.target;
        let a = r.x_dot - target.t * (ts.x - r.x) + target.tau_rl(&force);
        let a_dot = r.x_ddot - target.t * (ts.x_dot - r.x_dot);
        let z = ts.x_dot - a;
        let u_x = mx * a_dot + cx * a + gx + force - g.k1 * z;
        let jt_u = ts.jacobian.transpose() * u_x;
        let mut m = Measurement {
            x: ts.x,
            x_dot: ts.x_dot,
            actuator: Some(ActuatorState {
                theta: q,
                theta_dot: Vector2::zeros(),
                transmission: Some(Transmission { link_position: q, jacobian: ts.jacobian }),
            }),
            force,
        };
        let mut c = ImpedanceController::new(params, ModelCompensation::new(task));
        let theta = c.initial_actuator_position(&m, &r, 1e-3).unwrap().unwrap();
        let sea = joint_sea();
        let spring = sea.spring_force(&theta, &q);
        let scale = 1.0 + jt_u.norm();
        prop_assert!((spring - jt_u).norm() <= 1e-9 * scale, "{spring} vs {jt_u}");
        if let Some(act) = &mut m.actuator {
            act.theta = theta;
        }
        let tau = c.step(&m, &r, 1e-3).unwrap();
        let d = c.diagnostics();
        prop_assert_eq!(d.theta_tilde, Vector2::zeros());
        prop_assert_eq!(d.eta, Vector2::zeros());
        prop_assert!((d.z - z).norm() <= 1e-9 * (1.0 + z.norm()));
        let plant = JointSeaPlant { arm, sea, env: wall };
        let dy = plant
            .derivative(&SeaState { q, q_dot: qd, theta, theta_dot: Vector2::zeros() }, &tau)
            .unwrap();
        let rigid = RigidPlant { arm, env: wall }
            .derivative(&RigidState { q, q_dot: qd }, &jt_u)
            .unwrap();
        let scale = 1.0 + rigid.q_dot.norm();
        prop_assert!((dy.q_dot - rigid.q_dot).norm() <= 1e-8 * scale, "{} vs {}", dy.q_dot, rigid.q_dot);
        let z_dot = ts.jacobian * dy.q_dot + ts.jdot_q_dot - a_dot;
        let residual = mx * z_dot + cx * z + g.k1 * z;
        prop_assert!(residual.norm() <= 1e-8 * (1.0 + u_x.norm()), "residual {residual}");
    }

    /// The actuator side of the joint law (`ConsistentSea::command` in joint coordinates): with
    /// `ϑ = ϑ_d`, `ϑ̇ = ϑ̇_d` the motors follow `ϑ̈ = ϑ̈_d` on the joint-SEA plant (`η̇ = 0`).
    #[test]
    fn the_motors_follow_their_desired_acceleration(
        q1 in -3.0..3.0f64, q2 in 0.3..2.8f64, qd in v2(), u in v2(), theta_d_dot in v2(),
        theta_d_ddot in v2(),
    ) {
        let params = joint_params();
        let sea_model = *consistent(&params).sea();
        let q = Vector2::new(q1, q2);
        let theta = consistent_virtual_control(&sea_model, &q, &(u * 50.0));
        let tau = consistent(&params).command(
            &ActuatorErrors {
                theta,
                theta_tilde: Vector2::zeros(),
                theta_tilde_dot: Vector2::zeros(),
                theta_d_ddot,
            },
            &q,
        );
        let plant = JointSeaPlant { arm: PlanarTwoLink::paper(), sea: joint_sea(), env: FreeSpace };
        let dy = plant
            .derivative(&SeaState { q, q_dot: qd, theta, theta_dot: theta_d_dot }, &tau)
            .unwrap();
        prop_assert!((dy.theta_dot - theta_d_ddot).norm() <= 1e-9 * (1.0 + tau.norm()));
    }

    /// Off the desired motor motion, `V = ½zᵀM_x z + ½ηᵀM_p η + ½ϑ̃ᵀPϑ̃` (task-space `z`,
    /// joint-space `η`, `ϑ̃`) has, on the joint-SEA plant in free space,
    /// `V̇ = −zᵀK_1 z + zᵀJ⁻ᵀK_p ϑ̃ − ηᵀK_2 η − β ϑ̃ᵀPϑ̃` (`Ṁ_x` by central differences), and the
    /// bound with `b = 115 ≥ ‖J⁻ᵀK_p‖` holds where `b` does.
    #[test]
    fn lyapunov_derivative_matches_the_joint_derivation(
        q1 in -3.0..3.0f64, q2 in 0.3..2.8f64, qd in v2(), xd_ref in v2(), xdd_ref in v2(),
        e in v2(), theta_tilde in v2(), theta_tilde_dot in v2(), theta_d_dot in v2(),
        theta_d_ddot in v2(),
    ) {
        let params = joint_params();
        let g = gains();
        let sea_model = *consistent(&params).sea();
        let task = common::task();
        let arm = PlanarTwoLink::paper();
        let q = Vector2::new(q1, q2);
        let ts = task.at_joint(&q, &qd).unwrap();
        let (mx, cx, gx) = (ts.terms.inertia, ts.terms.coriolis, ts.terms.gravity);
        let e = e * 0.1;
        let a = xd_ref - g.target.t * e;
        let a_dot = xdd_ref - g.target.t * (ts.x_dot - xd_ref);
        let z = ts.x_dot - a;
        let u_x = mx * a_dot + cx * a + gx - g.k1 * z;
        let theta_d = consistent_virtual_control(&sea_model, &q, &(ts.jacobian.transpose() * u_x));
        let theta = theta_d + theta_tilde * 0.1;
        let theta_tilde = theta - theta_d;
        let tau = consistent(&params).command(
            &ActuatorErrors { theta, theta_tilde, theta_tilde_dot, theta_d_ddot },
            &q,
        );
        let plant = JointSeaPlant { arm, sea: joint_sea(), env: FreeSpace };
        let theta_dot = theta_d_dot + theta_tilde_dot;
        let dy = plant.derivative(&SeaState { q, q_dot: qd, theta, theta_dot }, &tau).unwrap();
        let z_dot = ts.jacobian * dy.q_dot + ts.jdot_q_dot - a_dot;
        let eta = theta_tilde_dot + theta_tilde * g.beta;
        let eta_dot = dy.theta_dot - theta_d_ddot + theta_tilde_dot * g.beta;
        let v_dot = common::lyapunov_rate(&task, &q, &qd, &g.p, &sea_model, &common::ErrorRates {
            z, z_dot, eta, eta_dot, theta_tilde, theta_tilde_dot,
        });
        let kp = sea_model.sea.stiffness();
        let j_inv_t = ts.jacobian.try_inverse().unwrap().transpose();
        let cross = z.dot(&(j_inv_t * kp * theta_tilde));
        let derived = -z.dot(&(g.k1 * z)) + cross
            - eta.dot(&(g.k2 * eta))
            - g.beta * theta_tilde.dot(&(g.p * theta_tilde));
        let scale = 1.0 + z.norm_squared() * 30.0 + eta.norm_squared() * 40.0
            + theta.norm_squared() * 100.0 + cross.abs();
        prop_assert!((v_dot - derived).abs() < 1e-6 * scale, "V̇ = {v_dot}, derived {derived}");
        let b = 115.0;
        if (j_inv_t * kp).norm() <= b {
            let k1_min = g.k1.symmetric_eigenvalues().min();
            let bound = -0.5 * z.dot(&(g.k1 * z))
                - theta_tilde.dot(&((g.p * g.beta) * theta_tilde))
                + 0.5 * b * b / k1_min * theta_tilde.norm_squared()
                - eta.dot(&(g.k2 * eta));
            prop_assert!(v_dot <= bound + 1e-6 * scale, "V̇ = {v_dot} above the bound {bound}");
            prop_assert!(bound <= 0.0);
        }
    }
}

/// The literal law (A9 mixes task and actuator coordinates) refuses a joint measurement with
/// a typed error, from `initial_actuator_position` and from `step`, leaving its state (and the
/// NN weights) untouched.
#[test]
fn the_literal_law_refuses_a_joint_measurement() {
    let params = common::config(Form::Literal, true).validate::<2>().unwrap();
    let nn = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
    let mut c = ImpedanceController::new(params, nn.clone());
    let (joint, task) = (measurement(10, true), measurement(10, false));
    assert_eq!(
        c.initial_actuator_position(&joint, &reference(10), 1e-3),
        Err(ControlError::LiteralNeedsTaskLevelSea)
    );
    assert_eq!(
        c.step(&joint, &reference(10), 1e-3),
        Err(ControlError::LiteralNeedsTaskLevelSea)
    );
    let message = ControlError::LiteralNeedsTaskLevelSea.to_string();
    assert!(message.contains("literal") && message.contains("transmission"));
    // Untouched: the next task-level step equals a fresh controller's.
    let mut fresh = ImpedanceController::new(params, nn);
    assert_eq!(
        c.step(&task, &reference(10), 1e-3).unwrap(),
        fresh.step(&task, &reference(10), 1e-3).unwrap()
    );
    // The consistent law and the rigid literal law accept it.
    for (form, sea) in [(Form::Consistent, true), (Form::Literal, false)] {
        let p = common::config(form, sea).validate::<2>().unwrap();
        let mut c = ImpedanceController::new(p, ModelCompensation::new(common::task()));
        assert!(
            c.step(&joint, &reference(10), 1e-3).is_ok(),
            "{form:?} {sea}"
        );
    }
}

#[test]
fn a_non_finite_transmission_is_bad_input() {
    let params = joint_params();
    let mut c = ImpedanceController::new(params, ModelCompensation::new(common::task()));
    let mut m = measurement(3, true);
    if let Some(t) = m.actuator.as_mut().and_then(|a| a.transmission.as_mut()) {
        t.jacobian[(1, 0)] = f64::NAN;
    }
    assert_eq!(
        c.step(&m, &reference(3), 1e-3),
        Err(ControlError::BadInput {
            field: "measurement.actuator.transmission"
        })
    );
}

/// The construction-time check of the coupling condition: `β P > ½ K_p K_1⁻¹ K_p` without a
/// bound (the task-level SEA), `β P > ½ b² / λ_min(K_1)` with one.
#[test]
fn the_coupling_condition_uses_the_bound() {
    let base = || {
        let mut c = common::config(Form::Consistent, true);
        c.actuator = ActuatorConfig::Sea {
            inertia: impedance_ctrl::MatrixSpec::Diagonal(vec![0.3, 1.5]),
            stiffness: impedance_ctrl::MatrixSpec::Diagonal(vec![18.0, 92.0]),
        };
        c
    };
    let rule = |c: impedance_ctrl::ControllerConfig| match c.validate::<2>() {
        Ok(_) => None,
        Err(ControlError::Config { field, rule }) => Some((field, rule)),
        Err(e) => panic!("unexpected {e}"),
    };
    // Without a bound, K_p = diag(18, 92): ½ · 92² / 30 = 141 > β P = 100.
    let (field, text) = rule(base()).expect("refused");
    assert_eq!(field, "gains.p");
    assert!(text.contains("K_p K_1⁻¹ K_p"), "{text}");
    // b = 115: ½ · 115² / 30 = 220.4; P = 22 (β P = 220) fails, P = 22.1 passes.
    let with = |p: f64| {
        let mut c = base();
        c.coupling_gain_bound = Some(115.0);
        c.gains.p = p.into();
        c
    };
    let (field, text) = rule(with(22.0)).expect("refused");
    assert_eq!(field, "gains.p");
    assert!(text.contains("coupling_gain_bound"), "{text}");
    assert!(rule(with(22.1)).is_none());
    let mut bad = with(25.0);
    bad.coupling_gain_bound = Some(-1.0);
    assert_eq!(
        rule(bad).map(|r| r.0).as_deref(),
        Some("coupling_gain_bound")
    );
}
