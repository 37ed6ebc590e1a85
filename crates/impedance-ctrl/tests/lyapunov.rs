//! The derivation of the consistent SEA law, checked against the plant (`docs/math.md` §3.2).
//!
//! At random states, with the exact model and the law's own `ϑ̇_d, ϑ̈_d` (so no filter lag),
//! the derivative of `V = ½zᵀM_x z + ½ηᵀM_p η + ½ϑ̃ᵀPϑ̃` is computed from the *plant's*
//! right-hand side (sea-dynamics) and `Ṁ_x` by central differences, and must equal
//! `−zᵀK_1 z + zᵀK_p ϑ̃ − ηᵀK_2 η − β ϑ̃ᵀPϑ̃` and be at most
//! `−½zᵀK_1 z − ϑ̃ᵀ(βP − ½K_p K_1⁻¹ K_p)ϑ̃ − ηᵀK_2 η ≤ 0`.

use crate::common;

use impedance_ctrl::{ActuatorErrors, Form, Law, consistent_virtual_control};
use nalgebra::Matrix2;
use nalgebra::Vector2;
use proptest::prelude::*;
use sea_dynamics::{FreeSpace, Kinematics, PaperPlant, PlanarTwoLink, Plant, Sea, SeaState};

fn v2() -> impl Strategy<Value = Vector2<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64).prop_map(|(a, b)| Vector2::new(a, b))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn lyapunov_derivative_matches_the_derivation(
        q1 in -3.0..3.0f64, q2 in 0.3..2.8f64, qd in v2(), xd_ref in v2(), xdd_ref in v2(),
        e in v2(), theta_tilde in v2(), theta_tilde_dot in v2(), theta_d_dot in v2(),
        theta_d_ddot in v2(),
    ) {
        let Law::ConsistentSea(law) = common::config(Form::Consistent, true).validate::<2>().unwrap() else {
            panic!("the consistent SEA law");
        };
        let sea_model = *law.sea();
        // The gains of `common::config`, written out (not read back from the law).
        let (k1, k2, beta, p) = (Matrix2::identity() * 30.0, Matrix2::identity() * 40.0, 10.0, Matrix2::identity() * 10.0);
        let t = Matrix2::identity() * (20.0 / 4.0);
        let task = common::task();
        let arm = PlanarTwoLink::paper();
        let q = Vector2::new(q1, q2);
        let ts = task.at_joint(&q, &qd).unwrap();
        let (m, c, g) = (ts.terms.inertia, ts.terms.coriolis, ts.terms.gravity);
        // Free space: τ_f = 0, so A = ẋ_d − T e and Ȧ = ẍ_d − T ė.
        let x_d = ts.x - e * 0.1;
        let e = ts.x - x_d;
        let e_dot = ts.x_dot - xd_ref;
        let a = xd_ref - t * e;
        let a_dot = xdd_ref - t * e_dot;
        let z = ts.x_dot - a;
        let h = m * a_dot + c * a + g;
        let theta_d = consistent_virtual_control(&sea_model, &ts.x, &(h - k1 * z));
        let theta = theta_d + theta_tilde * 0.1;
        let theta_tilde = theta - theta_d;
        let theta_dot = theta_d_dot + theta_tilde_dot;
        let tau = law.command(
            &ActuatorErrors { theta, theta_tilde, theta_tilde_dot, theta_d_ddot },
            &ts.x,
        );
        // The plant: joint accelerations, then ẍ = J q̈ + J̇ q̇.
        let plant = PaperPlant { arm, sea: Sea::paper(), env: FreeSpace };
        let dy = plant
            .derivative(&SeaState { q, q_dot: qd, theta, theta_dot }, &tau)
            .unwrap();
        let xdd = ts.jacobian * dy.q_dot + ts.jdot_q_dot;
        let z_dot = xdd - a_dot;
        let eta = theta_tilde_dot + theta_tilde * beta;
        let eta_dot = dy.theta_dot - theta_d_ddot + theta_tilde_dot * beta;
        let v_dot = common::lyapunov_rate(&task, &q, &qd, &p, &sea_model, &common::ErrorRates {
            z, z_dot, eta, eta_dot, theta_tilde, theta_tilde_dot,
        });
        let kp = sea_model.sea.stiffness();
        let derived = -z.dot(&(k1 * z)) + z.dot(&(kp * theta_tilde))
            - eta.dot(&(k2 * eta))
            - beta * theta_tilde.dot(&(p * theta_tilde));
        let scale = 1.0 + z.norm_squared() * 30.0 + eta.norm_squared() * 40.0 + theta.norm_squared() * 60.0;
        prop_assert!((v_dot - derived).abs() < 1e-6 * scale, "V̇ = {v_dot}, derived {derived}");
        let k1_inv = k1.try_inverse().unwrap();
        let bound = -0.5 * z.dot(&(k1 * z))
            - theta_tilde.dot(&((p * beta - kp * k1_inv * kp * 0.5) * theta_tilde))
            - eta.dot(&(k2 * eta));
        prop_assert!(v_dot <= bound + 1e-6 * scale, "V̇ = {v_dot} above the bound {bound}");
        prop_assert!(bound <= 0.0);
    }
}

/// With `ϑ = ϑ_d` the spring delivers exactly the rigid law's command: the consistent SEA law
/// reduces to its rigid counterpart (`docs/math.md` §3.2).
#[test]
fn sea_law_reduces_to_the_rigid_law_when_the_actuator_tracks() {
    let law = common::config(Form::Consistent, true)
        .validate::<2>()
        .unwrap();
    let sea = *law.sea().unwrap();
    let x = Vector2::new(0.8, 0.3);
    let rigid_command = Vector2::new(12.5, -3.25);
    let theta_d = consistent_virtual_control(&sea, &x, &rigid_command);
    let spring = sea.sea.spring_force(&theta_d, &x);
    assert!((spring - rigid_command).norm() < 1e-12);
    // And the arm does not care which of the two delivered the force.
    let arm = PlanarTwoLink::paper();
    let q =
        sea_dynamics::InverseKinematics::inverse(&arm, &x, sea_dynamics::Elbow::Positive).unwrap();
    assert!((arm.forward(&q) - x).norm() < 1e-12);
}
