//! The plants' right-hand sides against their documented equations, evaluated term by term
//! with the (separately tested) `M`, `C`, `G`, `J`, and the sign of every coupling force.

use crate::common::{arb_params, arb_q_regular, arb_rate, close};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;
use sea_dynamics::{
    Elbow, Environment, FreeSpace, JointSeaPlant, Kinematics, LinkDynamics, PaperPlant,
    PlanarTwoLink, Plant, RigidPlant, RigidState, Sea, SeaState, TaskSpace, TwoLinkParams, Wall,
};

/// A tilted wall with the tip 2 cm inside it: spring force 16 N, and a damper (0.5 N s/m)
/// that tip speeds below 18 m/s (|ẋ| ≤ (l1 + l2)|q̇1| + l2|q̇2| here) cannot cancel.
fn wall_through(x: Vector2<f64>) -> Wall<2> {
    let n = Vector2::new(0.3, 1.0).normalize();
    Wall::new(n, n.dot(&x) - 0.02, 800.0, 0.5).unwrap()
}

fn spd(a: f64, b: f64, c: f64) -> Matrix2<f64> {
    // [[a, c], [c, b]] with a, b ≥ 1 and |c| ≤ 0.5: diagonally dominant, SPD.
    Matrix2::new(a, c, c, b)
}

proptest! {
    /// Paper plant, link side in task coordinates: `M_x ẍ + C_x ẋ + G_x + τ_f = K_p(ϑ − x)`
    /// (the paper's (1) with `q` read as `x`); actuator side `M_p ϑ̈ + K_p(ϑ − x) = u`.
    #[test]
    fn paper_plant_is_the_task_space_equation(
        p in arb_params(), q in arb_q_regular(), qd in arb_rate(),
        dth in arb_rate(), thd in arb_rate(), u in arb_rate(),
        mp in (1.0f64..3.0, 1.0f64..3.0, -0.5f64..0.5), kp in (10.0f64..100.0, 10.0f64..100.0, -5.0f64..5.0),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let x = arm.forward(&q);
        let sea = Sea::new(spd(mp.0, mp.1, mp.2), spd(kp.0, kp.1, kp.2)).unwrap();
        let env = wall_through(x);
        let plant = PaperPlant { arm, sea, env };
        let y = SeaState { q, q_dot: qd, theta: x + 0.1 * dth, theta_dot: thd };
        let d = plant.derivative(&y, &u).unwrap();
        prop_assert_eq!(d.q, qd);
        prop_assert_eq!(d.theta, thd);

        let ts = TaskSpace::new(arm, Elbow::Positive).at_joint(&q, &qd).unwrap();
        let xdd = ts.jacobian * d.q_dot + ts.jdot_q_dot;
        let tau_f = env.contact(&x, &ts.x_dot).force;
        prop_assert!(tau_f.norm() > 0.0);
        let lhs = ts.terms.inverse_dynamics(&ts.x_dot, &xdd) + tau_f;
        let rhs = sea.stiffness() * (y.theta - x);
        prop_assert!(close(&lhs, &rhs, 1e-9), "link side {lhs} vs spring {rhs}");
        let act = sea.inertia() * d.theta_dot + sea.stiffness() * (y.theta - x);
        prop_assert!(close(&act, &u, 1e-12), "actuator side {act} vs u {u}");
        prop_assert_eq!(plant.joints(&y), (q, qd));
        prop_assert_eq!(plant.contact(&y).force, tau_f);
    }

    /// Joint-SEA plant: `M q̈ + C q̇ + G + Jᵀ τ_f = K_p(ϑ − q)`, `M_p ϑ̈ + K_p(ϑ − q) = u`.
    #[test]
    fn joint_sea_plant_matches_its_equations(
        p in arb_params(), q in arb_q_regular(), qd in arb_rate(),
        dth in arb_rate(), thd in arb_rate(), u in arb_rate(),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let sea = Sea::new(spd(0.5, 0.7, 0.1), spd(200.0, 150.0, 0.0)).unwrap();
        let env = wall_through(arm.forward(&q));
        let plant = JointSeaPlant { arm, sea, env };
        let y = SeaState { q, q_dot: qd, theta: q + 0.1 * dth, theta_dot: thd };
        let d = plant.derivative(&y, &u).unwrap();
        prop_assert_eq!(d.q, qd);
        let t = arm.dynamics(&q, &qd).unwrap();
        let j = arm.jacobian(&q);
        let tau_f = env.contact(&arm.forward(&q), &(j * qd)).force;
        let lhs = t.inverse_dynamics(&qd, &d.q_dot) + j.transpose() * tau_f;
        let rhs = sea.stiffness() * (y.theta - q);
        prop_assert!(close(&lhs, &rhs, 1e-9), "link side {lhs} vs spring {rhs}");
        let act = sea.inertia() * d.theta_dot + sea.stiffness() * (y.theta - q);
        prop_assert!(close(&act, &u, 1e-12));
    }

    /// Rigid plant: `M q̈ + C q̇ + G + Jᵀ τ_f = u`.
    #[test]
    fn rigid_plant_matches_its_equation(
        p in arb_params(), q in arb_q_regular(), qd in arb_rate(), u in arb_rate(),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let env = wall_through(arm.forward(&q));
        let plant = RigidPlant { arm, env };
        let d = plant.derivative(&RigidState { q, q_dot: qd }, &u).unwrap();
        prop_assert_eq!(d.q, qd);
        let t = arm.dynamics(&q, &qd).unwrap();
        let j = arm.jacobian(&q);
        let tau_f = env.contact(&arm.forward(&q), &(j * qd)).force;
        let lhs = t.inverse_dynamics(&qd, &d.q_dot) + j.transpose() * tau_f;
        prop_assert!(close(&lhs, &u, 1e-9), "{lhs} vs u {u}");
    }
}

/// An arm at rest without gravity, 2 cm inside the paper's wall, no command: the wall pushes
/// it back out (ẍ_y < 0) in all three plants, and the SEA spring pulls the tip towards ϑ.
#[test]
fn environment_pushes_back_and_spring_pulls_towards_theta() {
    let arm = PlanarTwoLink::new(TwoLinkParams {
        gravity: 0.0,
        ..TwoLinkParams::PAPER
    })
    .unwrap();
    let q =
        sea_dynamics::InverseKinematics::inverse(&arm, &Vector2::new(0.85, 0.42), Elbow::Positive)
            .unwrap();
    let (j, jd) = (arm.jacobian(&q), Vector2::zeros());
    let zero = Vector2::zeros();
    let tip_acc = |qdd: Vector2<f64>| j * qdd + jd;

    let rigid = RigidPlant {
        arm,
        env: Wall::paper(),
    };
    let a = tip_acc(
        rigid
            .derivative(&RigidState { q, q_dot: zero }, &zero)
            .unwrap()
            .q_dot,
    );
    assert!(a.y < 0.0, "rigid: {a}");

    let x = arm.forward(&q);
    let relaxed = |theta| SeaState {
        q,
        q_dot: zero,
        theta,
        theta_dot: zero,
    };
    let paper = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: Wall::paper(),
    };
    let a = tip_acc(paper.derivative(&relaxed(x), &zero).unwrap().q_dot);
    assert!(a.y < 0.0, "paper: {a}");
    let joint = JointSeaPlant {
        arm,
        sea: Sea::isotropic(0.5, 200.0).unwrap(),
        env: Wall::paper(),
    };
    let a = tip_acc(joint.derivative(&relaxed(q), &zero).unwrap().q_dot);
    assert!(a.y < 0.0, "joint SEA: {a}");

    // Free space, ϑ 0.1 m to the right of the tip: the tip accelerates towards it
    // (ẍ = M_x⁻¹ F with M_x SPD, so ẍ·F > 0), and the actuator towards the tip:
    // ϑ̈ = −K_p (ϑ − x) / M_p = (−6, 0) m/s².
    let free = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: FreeSpace,
    };
    let d = free
        .derivative(&relaxed(x + Vector2::new(0.1, 0.0)), &zero)
        .unwrap();
    let a = tip_acc(d.q_dot);
    assert!(a.x > 0.0, "{a}");
    assert!((d.theta_dot - Vector2::new(-6.0, 0.0)).norm() < 1e-12);
}
