//! The dynamics against a second, independent derivation from the Lagrangian.
//!
//! The test builds the kinetic energy `T = ½ Σ (m_i |v_ci|² + I_i ω_i²)` from the velocities of
//! the link centres of mass and the potential `U = g Σ m_i y_ci` from their heights, both
//! written here from the parameters (`common::Reference`), then checks the crate's `M`, `G`
//! and `C q̇` against them, for both mass distributions.

use crate::common::{Reference, arb_params, arb_q, arb_rate, close};
use nalgebra::Vector2;
use proptest::prelude::*;
use sea_dynamics::{LinkDynamics, PlanarTwoLink};

/// Central-difference step for gradients of `T` and `U` (smooth, unit-scale angles).
const H: f64 = 1e-6;

fn gradient(f: impl Fn(Vector2<f64>) -> f64, q: Vector2<f64>) -> Vector2<f64> {
    let e = [Vector2::x(), Vector2::y()];
    Vector2::from_fn(|i, _| (f(q + H * e[i]) - f(q - H * e[i])) / (2.0 * H))
}

proptest! {
    /// `M(q)` equals the matrix of the quadratic form `q̇ ↦ T(q, q̇)` (exact polarisation).
    #[test]
    fn inertia_matches_kinetic_energy_of_link_coms(p in arb_params(), q in arb_q()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let m = arm.dynamics(&q, &Vector2::zeros()).unwrap().inertia;
        let reference = Reference::new(&p).inertia(&q);
        prop_assert!(close(&m, &reference, 1e-13), "crate {m} vs reference {reference}");
    }

    #[test]
    fn kinetic_energy_matches_link_coms(p in arb_params(), q in arb_q(), qd in arb_rate()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let t = arm.kinetic_energy(&q, &qd).unwrap();
        let reference = Reference::new(&p).kinetic_energy(&q, &qd);
        prop_assert!((t - reference).abs() <= 1e-12 * (1.0 + reference.abs()));
    }

    #[test]
    fn potential_energy_matches_com_heights(p in arb_params(), q in arb_q()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let u = arm.potential_energy(&q).unwrap();
        let reference = Reference::new(&p).potential_energy(&q);
        prop_assert!((u - reference).abs() <= 1e-12 * (1.0 + reference.abs()));
    }

    /// `G = ∂U/∂q`, differencing the crate's own `U` (so `G` and `U` are consistent, which the
    /// energy checks rely on) and the reference `U`.
    #[test]
    fn gravity_is_gradient_of_potential(p in arb_params(), q in arb_q()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let g = arm.dynamics(&q, &Vector2::zeros()).unwrap().gravity;
        let own = gradient(|q| arm.potential_energy(&q).unwrap(), q);
        let reference = Reference::new(&p);
        let indep = gradient(|q| reference.potential_energy(&q), q);
        // Error ~ ε|U|/H ≈ 1e-9 of the potential's scale.
        prop_assert!(close(&g, &own, 1e-8), "G {g} vs ∂U/∂q {own}");
        prop_assert!(close(&g, &indep, 1e-8), "G {g} vs reference ∂U/∂q {indep}");
    }

    /// Euler–Lagrange: `C q̇ = Ṁ q̇ − ∂T/∂q`, with `Ṁ` and `∂T/∂q` from the reference `T`
    /// by central differences. This fixes the velocity-product force that the skew test
    /// (which only sees the symmetric part of C) does not.
    #[test]
    fn coriolis_force_matches_euler_lagrange(p in arb_params(), q in arb_q(), qd in arb_rate()) {
        let arm = PlanarTwoLink::new(p).unwrap();
        let c = arm.dynamics(&q, &qd).unwrap().coriolis;
        let reference = Reference::new(&p);
        let mdot = (reference.inertia(&(q + H * qd)) - reference.inertia(&(q - H * qd))) / (2.0 * H);
        let dt_dq = gradient(|q| reference.kinetic_energy(&q, &qd), q);
        let expected = mdot * qd - dt_dq;
        let scale = reference.inertia(&q).amax() * qd.norm_squared();
        prop_assert!(
            (c * qd - expected).amax() <= 1e-7 * (1.0 + scale),
            "C q̇ = {} vs Euler–Lagrange {expected}", c * qd
        );
    }
}
