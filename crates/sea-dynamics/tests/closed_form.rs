//! Hand-derived values of `M`, `G` and the tip position of the paper's arm at postures where
//! the arm is a single rigid body (q2 = 0) or two perpendicular links (q2 = π/2), for both
//! mass distributions. Every expected number is worked out in the comments from
//! m1 = 2.0 kg, m2 = 0.85 kg, l1 = 1.40 m, l2 = 1.24 m, g = 9.81 m/s².

use crate::common;

use std::f64::consts::FRAC_PI_2;

use approx::assert_relative_eq;
use nalgebra::{Matrix2, Vector2};
use sea_dynamics::{Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink, TwoLinkParams};

fn terms(dist: MassDistribution, q: [f64; 2]) -> (Matrix2<f64>, Vector2<f64>) {
    let t = common::paper_arm(dist)
        .dynamics(&Vector2::from(q), &Vector2::zeros())
        .unwrap();
    (t.inertia, t.gravity)
}

fn assert_terms(dist: MassDistribution, q: [f64; 2], m: [[f64; 2]; 2], g: [f64; 2]) {
    let (mc, gc) = terms(dist, q);
    let m = Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1]);
    assert_relative_eq!(mc, m, max_relative = 1e-12, epsilon = 1e-12);
    assert_relative_eq!(gc, Vector2::from(g), max_relative = 1e-12, epsilon = 1e-12);
}

/// Uniform rods, straight arm along +x.
///
/// M11: the straight arm is one body turning about the base:
///   rod 1 about its end: m1 l1²/3 = 2·1.96/3 = 1.306666…;
///   rod 2 about the base: m2 l2²/12 + m2 (l1 + l2/2)² = 0.85·1.5376/12 + 0.85·2.02²
///                        = 0.10891333… + 3.46834 = 3.57725333…;
///   M11 = 4.88392.
/// M22: rod 2 about its own end: m2 l2²/3 = 0.85·1.5376/3 = 0.43565333….
/// M12: m2 l2²/12 + m2 (l2/2)(l1 + l2/2) = 0.10891333… + 0.85·0.62·2.02 = 1.17345333….
/// G: torque of the weights about each joint, lever arms along x:
///   G2 = m2 g l2/2 = 0.85·9.81·0.62 = 5.169870;
///   G1 = g (m1 l1/2 + m2 (l1 + l2/2)) = 9.81·(1.4 + 1.717) = 9.81·3.117 = 30.57777.
#[test]
fn uniform_rods_straight_horizontal() {
    assert_terms(
        MassDistribution::UniformRods,
        [0.0, 0.0],
        [
            [4.88392, 1.173_453_333_333_333_4],
            [1.173_453_333_333_333_4, 0.435_653_333_333_333_3],
        ],
        [30.57777, 5.16987],
    );
}

/// Uniform rods, link 1 along +x, link 2 straight up (q2 = π/2).
///
/// M11 = m1 l1²/3 + m2 l2²/12 + m2 (l1² + (l2/2)²) = 1.306666… + 0.10891333… + 0.85·(1.96 + 0.3844)
///     = 1.306666… + 0.10891333… + 1.99274 = 3.40832.
/// M12 = m2 l2²/12 + m2 (l2/2)² + m2 l1 (l2/2) cos q2 = 0.43565333… (cos q2 = 0).
/// M22 = 0.43565333….
/// G2 = 0 (link 2 vertical); G1 = g (m1 l1/2 + m2 l1) = 9.81·(1.4 + 1.19) = 25.4079.
#[test]
fn uniform_rods_elbow_up() {
    assert_terms(
        MassDistribution::UniformRods,
        [0.0, FRAC_PI_2],
        [
            [3.40832, 0.435_653_333_333_333_3],
            [0.435_653_333_333_333_3, 0.435_653_333_333_333_3],
        ],
        [25.4079, 0.0],
    );
}

/// Straight arm pointing up (q1 = π/2) or left (q1 = π): `M` depends on q2 only, and the
/// gravity torque vanishes (vertical) or flips sign (mirror image), for both distributions.
#[test]
fn gravity_follows_the_horizontal_lever_arm() {
    for dist in [
        MassDistribution::UniformRods,
        MassDistribution::DistalPointMasses,
    ] {
        let (m0, g0) = terms(dist, [0.0, 0.0]);
        let (m_up, g_up) = terms(dist, [FRAC_PI_2, 0.0]);
        let (m_left, g_left) = terms(dist, [std::f64::consts::PI, 0.0]);
        assert_relative_eq!(m_up, m0, max_relative = 1e-15);
        assert_relative_eq!(m_left, m0, max_relative = 1e-15);
        assert!(g_up.amax() < 1e-13, "{g_up}");
        assert_relative_eq!(g_left, -g0, max_relative = 1e-14);
    }
}

/// Point masses m1 at the elbow, m2 at the tip; straight arm along +x.
///
/// M11 = m1 l1² + m2 (l1 + l2)² = 2·1.96 + 0.85·6.9696 = 3.92 + 5.92416 = 9.84416.
/// M12 = m2 l2 (l1 + l2) = 0.85·1.24·2.64 = 2.78256.
/// M22 = m2 l2² = 0.85·1.5376 = 1.30696.
/// G1 = g (m1 l1 + m2 (l1 + l2)) = 9.81·(2.8 + 2.244) = 49.48164; G2 = g m2 l2 = 10.33974.
#[test]
fn point_masses_straight_horizontal() {
    assert_terms(
        MassDistribution::DistalPointMasses,
        [0.0, 0.0],
        [[9.84416, 2.78256], [2.78256, 1.30696]],
        [49.48164, 10.33974],
    );
}

/// Point masses, link 2 straight up: m2 sits at (l1, l2).
///
/// M11 = m1 l1² + m2 (l1² + l2²) = 3.92 + 0.85·3.4976 = 6.89296.
/// M12 = M22 = m2 l2² = 1.30696 (its lever arm about the elbow only).
/// G1 = g (m1 + m2) l1 = 9.81·2.85·1.4 = 39.1419; G2 = 0.
#[test]
fn point_masses_elbow_up() {
    assert_terms(
        MassDistribution::DistalPointMasses,
        [0.0, FRAC_PI_2],
        [[6.89296, 1.30696], [1.30696, 1.30696]],
        [39.1419, 0.0],
    );
}

/// Single-link limit: with a negligible second link the arm is a compound pendulum about the
/// base, `M11 = m1 l1²/3` (rod) or `m1 l1²` (point), `G1 = m1 g lc1 cos q1`, and the second
/// joint carries nothing.
#[test]
fn single_link_limit_is_a_pendulum() {
    let q1: f64 = 0.7;
    for (dist, inertia, lc) in [
        (MassDistribution::UniformRods, 2.0 * 1.96 / 3.0, 0.7),
        (MassDistribution::DistalPointMasses, 2.0 * 1.96, 1.4),
    ] {
        let arm = PlanarTwoLink::new(TwoLinkParams {
            m2: 1e-12,
            mass_distribution: dist,
            ..TwoLinkParams::PAPER
        })
        .unwrap();
        let t = arm
            .dynamics(&Vector2::new(q1, -0.4), &Vector2::new(1.0, 2.0))
            .unwrap();
        assert_relative_eq!(t.inertia[(0, 0)], inertia, max_relative = 1e-10);
        assert!(t.inertia[(1, 1)].abs() < 1e-10);
        assert!(t.inertia[(0, 1)].abs() < 1e-10);
        assert_relative_eq!(
            t.gravity[0],
            2.0 * 9.81 * lc * q1.cos(),
            max_relative = 1e-10
        );
        assert!(t.gravity[1].abs() < 1e-10);
        assert!(t.coriolis.amax() < 1e-10);
    }
}

/// Tip positions at the same postures: (l1 + l2, 0), (0, l1 + l2), (l1, l2).
#[test]
fn tip_positions() {
    let arm = PlanarTwoLink::paper();
    let tip = |q1, q2| arm.forward(&Vector2::new(q1, q2));
    assert_relative_eq!(tip(0.0, 0.0), Vector2::new(2.64, 0.0), epsilon = 1e-15);
    assert_relative_eq!(
        tip(FRAC_PI_2, 0.0),
        Vector2::new(0.0, 2.64),
        epsilon = 1e-15
    );
    assert_relative_eq!(
        tip(0.0, FRAC_PI_2),
        Vector2::new(1.4, 1.24),
        epsilon = 1e-15
    );
    // Folded back: the tip sits at l1 − l2 along link 1.
    assert_relative_eq!(
        tip(FRAC_PI_2, std::f64::consts::PI),
        Vector2::new(0.0, 0.16),
        epsilon = 1e-15
    );
}
