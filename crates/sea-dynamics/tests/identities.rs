//! Structural identities of the dynamics, in joint space and in task space:
//! `M` symmetric positive-definite, `Ṁ − 2C` skew-symmetric (with `Ṁ` by central differences
//! along the motion), and the task-space equation of motion equal to the joint-space one
//! mapped through `J⁻ᵀ`.

use crate::common;

use crate::common::{arb_params, arb_q, arb_q_regular, arb_rate, close};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;
use sea_dynamics::{Elbow, InverseKinematics, Kinematics, LinkDynamics, PlanarTwoLink, TaskSpace};

/// Central-difference step for `Ṁ`: truncation ~h²·|M'''|·|q̇|³ ≈ 1e-9, rounding
/// ~ε·|M|/h ≈ 1e-10, both far below the tolerances used.
const H: f64 = 1e-5;

fn task(arm: PlanarTwoLink) -> TaskSpace<PlanarTwoLink, 2> {
    TaskSpace::new(arm, Elbow::Positive)
}

/// Smallest eigenvalue over largest, of a symmetric matrix.
fn eig_ratio(m: &Matrix2<f64>) -> (f64, f64) {
    let e = m.symmetric_eigen().eigenvalues;
    (e.min(), e.max())
}

proptest! {
    #[test]
    fn joint_inertia_is_symmetric_positive_definite(p in arb_params(), q in arb_q()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let m = arm.dynamics(&q, &Vector2::zeros()).unwrap().inertia;
        prop_assert_eq!(m, m.transpose());
        let (lo, hi) = eig_ratio(&m);
        // det M = (m1 lc1² + I1 + m2 l1²)(m2 lc2² + I2) − (m2 l1 lc2 cos q2)² > 0 for every q2;
        // for these parameters λmin/λmax stays above ~1e-4, so 1e-9 tests definiteness only.
        prop_assert!(lo > 1e-9 * hi, "eigenvalues {lo}, {hi} of {m}");
    }

    #[test]
    fn task_inertia_is_symmetric_positive_definite(
        p in arb_params(), q in arb_q_regular(), qd in arb_rate(),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let mx = task(arm).at_joint(&q, &qd).unwrap().terms.inertia;
        // J⁻ᵀ M J⁻¹ is symmetric up to rounding in the two products.
        prop_assert!(close(&mx, &mx.transpose(), 1e-12), "{mx}");
        let (lo, hi) = eig_ratio(&(0.5 * (mx + mx.transpose())));
        prop_assert!(lo > 0.0 && lo > 1e-12 * hi, "eigenvalues {lo}, {hi} of {mx}");
    }

    #[test]
    fn joint_mdot_minus_2c_is_skew(p in arb_params(), q in arb_q(), qd in arb_rate()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let m = |q: Vector2<f64>| arm.dynamics(&q, &Vector2::zeros()).unwrap().inertia;
        let mdot = (m(q + H * qd) - m(q - H * qd)) / (2.0 * H);
        let c = arm.dynamics(&q, &qd).unwrap().coriolis;
        let s = mdot - 2.0 * c;
        let scale = m(q).amax() * (1.0 + qd.amax());
        prop_assert!((s + s.transpose()).amax() <= 1e-7 * scale, "Ṁ−2C = {s}");
    }

    #[test]
    fn task_mdot_minus_2c_is_skew(p in arb_params(), q in arb_q_regular(), qd in arb_rate()) {
        let ts = task(PlanarTwoLink::new(p).unwrap());
        // M_x along q(t) = q + t q̇, differenced at t = ±H.
        let mx = |q: Vector2<f64>| ts.at_joint(&q, &Vector2::zeros()).unwrap().terms.inertia;
        let mdot = (mx(q + H * qd) - mx(q - H * qd)) / (2.0 * H);
        let cx = ts.at_joint(&q, &qd).unwrap().terms.coriolis;
        let s = mdot - 2.0 * cx;
        // M_x grows like 1/sin²q2 and its derivatives faster: scale by |Ṁ_x| + |C_x| too.
        let scale = mx(q).amax() * (1.0 + qd.amax()) + mdot.amax() + cx.amax();
        prop_assert!((s + s.transpose()).amax() <= 1e-6 * scale, "Ṁx−2Cx = {s}");
    }

    /// `M_x ẍ + C_x ẋ + G_x = J⁻ᵀ (M q̈ + C q̇ + G)` with `ẋ = J q̇`, `ẍ = J q̈ + J̇ q̇`: the
    /// virtual-work identity `Fᵀ δx = τᵀ δq`. `J⁻ᵀ` is applied by an LU solve of `Jᵀ F = τ`,
    /// not by the task-space view's own inverse.
    #[test]
    fn task_space_equation_equals_mapped_joint_equation(
        p in arb_params(), q in arb_q_regular(), qd in arb_rate(), qdd in arb_rate(),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let joint = arm.dynamics(&q, &qd).unwrap();
        let tau = joint.inertia * qdd + joint.coriolis * qd + joint.gravity;
        let j = arm.jacobian(&q);
        let force = j.transpose().lu().solve(&tau).unwrap();

        let ts = task(arm).at_joint(&q, &qd).unwrap();
        let xd = j * qd;
        let xdd = j * qdd + arm.jacobian_dot(&q, &qd) * qd;
        prop_assert!(close(&ts.x_dot, &xd, 0.0));
        prop_assert!(close(&ts.jdot_q_dot, &(arm.jacobian_dot(&q, &qd) * qd), 0.0));
        let lhs = ts.terms.inverse_dynamics(&xd, &xdd);
        prop_assert!(close(&lhs, &force, 1e-9), "task {lhs} vs mapped joint {force}");
    }

    /// The `LinkDynamics` impl of the view (task coordinates in, inverse kinematics inside)
    /// answers what `at_joint` answers at the corresponding joint state.
    #[test]
    fn task_coordinates_and_joint_evaluation_agree(
        p in arb_params(), q in arb_q_regular(), qd in arb_rate(),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let branch = arm.branch_of(&q);
        let ts = TaskSpace::new(arm, branch);
        let at_q = ts.at_joint(&q, &qd).unwrap();
        let by_x = ts.dynamics(&at_q.x, &at_q.x_dot).unwrap();
        // IK recovers q to ~1e-15·cond(J); M_x, C_x amplify that by a few more 1/sin q2.
        prop_assert!(close(&by_x.inertia, &at_q.terms.inertia, 1e-9));
        prop_assert!(close(&by_x.coriolis, &at_q.terms.coriolis, 1e-9));
        prop_assert!(close(&by_x.gravity, &at_q.terms.gravity, 1e-9));
        let u_x = ts.potential_energy(&at_q.x).unwrap();
        let u_q = arm.potential_energy(&q).unwrap();
        prop_assert!((u_x - u_q).abs() <= 1e-9 * (1.0 + u_q.abs()));
    }
}

/// The skew test above must be able to fail: a Coriolis matrix that is right in `C q̇` but
/// not in Christoffel form (here `C' = C + S` with `S q̇ = 0`, `S` not skew) is caught.
#[test]
fn skew_test_rejects_a_non_christoffel_coriolis_matrix() {
    let arm = common::paper_arm(Default::default());
    let (q, qd) = (Vector2::new(0.3, 1.1), Vector2::new(0.7, -1.3));
    let m = |q: Vector2<f64>| arm.dynamics(&q, &Vector2::zeros()).unwrap().inertia;
    let mdot = (m(q + H * qd) - m(q - H * qd)) / (2.0 * H);
    let c = arm.dynamics(&q, &qd).unwrap().coriolis;
    // A symmetric S with S q̇ = 0: S = v vᵀ, v ⟂ q̇.
    let v = Vector2::new(-qd[1], qd[0]);
    let bad = c + v * v.transpose();
    assert!(((bad * qd) - (c * qd)).amax() < 1e-12);
    let s_good = mdot - 2.0 * c;
    let s_bad = mdot - 2.0 * bad;
    assert!((s_good + s_good.transpose()).amax() < 1e-8);
    assert!((s_bad + s_bad.transpose()).amax() > 1.0);
}

/// The paper's initial end-effector position `(0.85, 0.1)` m is a regular point of the
/// positive-elbow view, where both ways of evaluating it agree.
#[test]
fn paper_initial_point_is_regular_in_task_space() {
    let arm = PlanarTwoLink::paper();
    let ts = TaskSpace::new(arm, Elbow::Positive);
    let x0 = Vector2::new(0.85, 0.1);
    let q0 = arm.inverse(&x0, Elbow::Positive).unwrap();
    let terms = ts.dynamics(&x0, &Vector2::zeros()).unwrap();
    let direct = ts.at_joint(&q0, &Vector2::zeros()).unwrap().terms;
    assert!(close(&terms.inertia, &direct.inertia, 1e-12));
    assert!(terms.inertia.cholesky().is_some());
}
