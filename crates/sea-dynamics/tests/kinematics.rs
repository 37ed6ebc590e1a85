//! Forward kinematics, the Jacobian and its rate against finite differences, the inverse
//! kinematics on both elbow branches, and the typed errors at the edges of the workspace.

use std::f64::consts::PI;

use crate::common::{arb_params, arb_q, arb_q_regular, arb_rate, close, wrap};
use nalgebra::{Matrix2, Vector2};
use proptest::prelude::*;
use sea_dynamics::{
    DEFAULT_SINGULARITY_THRESHOLD, Elbow, InverseKinematics, Kinematics, ModelError, PlanarTwoLink,
    TaskSpace, TwoLinkParams,
};

/// Central-difference step: truncation ~h²·L ≈ 1e-12 m, rounding ~ε·L/h ≈ 1e-10.
const H: f64 = 1e-6;

/// A target strictly inside the annulus of `arm`, from fractions in (0, 1).
fn target(arm: &PlanarTwoLink, radial: f64, angle: f64) -> Vector2<f64> {
    let (lo, hi) = arm.reach();
    let r = lo + radial * (hi - lo);
    Vector2::new(r * angle.cos(), r * angle.sin())
}

proptest! {
    /// `|x|² = l1² + l2² + 2 l1 l2 cos q2` (law of cosines) and the direction of the tip at
    /// `q2 = 0` is `q1`: two facts about `f` that do not go through its formula.
    #[test]
    fn forward_kinematics_obeys_law_of_cosines(p in arb_params(), q in arb_q()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let x = arm.forward(&q);
        let r2 = p.l1 * p.l1 + p.l2 * p.l2 + 2.0 * p.l1 * p.l2 * q[1].cos();
        prop_assert!((x.norm_squared() - r2).abs() <= 1e-12 * r2.max(1.0));
        let straight = arm.forward(&Vector2::new(q[0], 0.0));
        prop_assert!(wrap(straight.y.atan2(straight.x) - q[0]).abs() < 1e-12);
    }

    #[test]
    fn jacobian_matches_finite_differences(p in arb_params(), q in arb_q()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let e = [Vector2::x(), Vector2::y()];
        let fd = Matrix2::from_fn(|r, c| {
            (arm.forward(&(q + H * e[c]))[r] - arm.forward(&(q - H * e[c]))[r]) / (2.0 * H)
        });
        let j = arm.jacobian(&q);
        prop_assert!(close(&j, &fd, 1e-8), "J {j} vs fd {fd}");
        // det J = l1 l2 sin q2.
        prop_assert!((j.determinant() - p.l1 * p.l2 * q[1].sin()).abs() < 1e-12);
    }

    #[test]
    fn jacobian_rate_matches_finite_differences(p in arb_params(), q in arb_q(), qd in arb_rate()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let fd = (arm.jacobian(&(q + H * qd)) - arm.jacobian(&(q - H * qd))) / (2.0 * H);
        let jd = arm.jacobian_dot(&q, &qd);
        prop_assert!(close(&jd, &fd, 1e-7), "J̇ {jd} vs fd {fd}");
    }

    /// IK(FK(q)) = q on the branch of q, and the other branch is the mirror posture with the
    /// same tip. Kept off the fully stretched/folded postures, where acos loses half the digits.
    #[test]
    fn inverse_of_forward_recovers_q_on_both_branches(
        p in arb_params(), q1 in -PI..PI, q2 in 0.05f64..(PI - 0.05), neg in any::<bool>(),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let q = Vector2::new(q1, if neg { -q2 } else { q2 });
        let (own, other) = if neg {
            (Elbow::Negative, Elbow::Positive)
        } else {
            (Elbow::Positive, Elbow::Negative)
        };
        prop_assert_eq!(arm.branch_of(&q), own);
        let x = arm.forward(&q);
        let back = arm.inverse(&x, own).unwrap();
        prop_assert!(wrap(back[0] - q[0]).abs() < 1e-9, "{back} vs {q}");
        prop_assert!(wrap(back[1] - q[1]).abs() < 1e-9, "{back} vs {q}");
        let mirror = arm.inverse(&x, other).unwrap();
        prop_assert!(wrap(mirror[1] + q[1]).abs() < 1e-9);
        prop_assert_eq!(arm.branch_of(&mirror), other);
        prop_assert!((arm.forward(&mirror) - x).norm() < 1e-12 * (p.l1 + p.l2) * 10.0);
    }

    #[test]
    fn forward_of_inverse_recovers_x(
        p in arb_params(), radial in 0.001f64..0.999, angle in -PI..PI, neg in any::<bool>(),
    ) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let x = target(&arm, radial, angle);
        let branch = if neg { Elbow::Negative } else { Elbow::Positive };
        let q = arm.inverse(&x, branch).unwrap();
        prop_assert!((arm.forward(&q) - x).norm() < 1e-12 * (p.l1 + p.l2) * 10.0);
        prop_assert_eq!(arm.branch_of(&q), branch);
    }

    #[test]
    fn targets_outside_the_annulus_are_unreachable(p in arb_params(), angle in -PI..PI, f in 0.0f64..0.99) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let (lo, hi) = ((p.l1 - p.l2).abs(), p.l1 + p.l2);
        prop_assert_eq!(arm.reach(), (lo, hi));
        let dir = Vector2::new(angle.cos(), angle.sin());
        for r in [hi * (1.0 + 1e-9) + f, lo * f] {
            if r >= lo && r <= hi {
                continue; // lo·f with lo = 0 (equal links) is the reachable base
            }
            match arm.inverse(&(r * dir), Elbow::Positive) {
                Err(ModelError::Unreachable { distance, min_reach, max_reach }) => {
                    prop_assert!((distance - r).abs() <= 1e-12 * r.max(1.0));
                    prop_assert_eq!((min_reach, max_reach), (lo, hi));
                }
                other => prop_assert!(false, "r = {r} in [{lo}, {hi}]: {other:?}"),
            }
        }
    }

    /// `Singular` carries `s = 1/‖J⁻¹‖_F`, documented as `σmin/√2 ≤ s ≤ σmin` for N = 2; a
    /// threshold above any attainable value makes every configuration report it.
    #[test]
    fn singular_error_reports_a_valid_singular_value_bound(p in arb_params(), q in arb_q_regular()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let ts = TaskSpace::new(arm, Elbow::Positive).with_threshold(1e9).unwrap();
        let sigma_min = arm.jacobian(&q).singular_values().min();
        match ts.at_joint(&q, &Vector2::zeros()) {
            Err(ModelError::Singular { sigma_bound, threshold }) => {
                prop_assert_eq!(threshold, 1e9);
                prop_assert!(sigma_bound <= sigma_min * (1.0 + 1e-12));
                prop_assert!(sigma_bound >= sigma_min / 2f64.sqrt() * (1.0 - 1e-12));
            }
            other => prop_assert!(false, "{other:?}"),
        }
    }
}

#[test]
fn fully_stretched_and_folded_targets_are_reachable() {
    let arm = PlanarTwoLink::paper();
    let q = arm
        .inverse(&Vector2::new(2.64, 0.0), Elbow::Positive)
        .unwrap();
    assert!(q.amax() < 1e-7, "{q}");
    let folded = arm
        .inverse(&Vector2::new(0.16, 0.0), Elbow::Positive)
        .unwrap();
    assert!((folded[1] - PI).abs() < 1e-7, "{folded}");
    assert!((arm.forward(&folded) - Vector2::new(0.16, 0.0)).norm() < 1e-12);
}

#[test]
fn equal_links_reach_the_base() {
    let arm = PlanarTwoLink::new(TwoLinkParams {
        l2: 1.4,
        ..TwoLinkParams::PAPER
    })
    .unwrap();
    let q = arm.inverse(&Vector2::zeros(), Elbow::Positive).unwrap();
    assert!(arm.forward(&q).norm() < 1e-12);
}

#[test]
fn task_space_is_singular_at_stretched_and_folded_postures() {
    let ts = TaskSpace::new(PlanarTwoLink::paper(), Elbow::Positive);
    for q2 in [0.0, PI, -PI, 2.0 * PI, 1e-4] {
        let q = Vector2::new(0.4, q2);
        match ts.at_joint(&q, &Vector2::new(1.0, -1.0)) {
            Err(ModelError::Singular {
                sigma_bound,
                threshold,
            }) => {
                assert_eq!(threshold, DEFAULT_SINGULARITY_THRESHOLD);
                assert!(sigma_bound < threshold, "q2 = {q2}: {sigma_bound}");
            }
            other => panic!("q2 = {q2}: expected Singular, got {other:?}"),
        }
    }
    // Just inside the documented threshold (|sin q2| ≈ 1.5e-3) the view answers again.
    assert!(
        ts.at_joint(&Vector2::new(0.4, 0.01), &Vector2::zeros())
            .is_ok()
    );
    // In task coordinates: the fully stretched tip is singular too.
    assert!(matches!(
        sea_dynamics::LinkDynamics::dynamics(&ts, &Vector2::new(2.64, 0.0), &Vector2::zeros()),
        Err(ModelError::Singular { .. })
    ));
    // The error text names the bound and the threshold.
    let text = ts
        .at_joint(&Vector2::new(0.4, 0.0), &Vector2::zeros())
        .unwrap_err()
        .to_string();
    assert!(
        text.contains("near-singular") && text.contains("threshold"),
        "{text}"
    );
}
