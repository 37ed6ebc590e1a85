//! The model compensation with its gravity term alone turns the consistent rigid law into a
//! PD law on the impedance error plus gravity: `τ = G + τ_f − K_1 (ė + D_d⁻¹(K_d e + τ_f))`,
//! checked against that closed form built here from the settings.

use crate::common;

use approx::assert_relative_eq;
use impedance_ctrl::{Form, ImpedanceController, ModelCompensation, ModelTerms, Reference};
use nalgebra::{Matrix2, Vector2};
use sea_dynamics::LinkDynamics;

#[test]
fn gravity_alone_is_pd_plus_gravity() {
    let cfg = common::config(Form::Consistent, false);
    let law = cfg.validate::<2>().unwrap();
    let model = ModelCompensation::new(common::task()).with_terms(ModelTerms::Gravity);
    assert_eq!(model.terms(), ModelTerms::Gravity);
    let mut c = ImpedanceController::new(law, model);
    let (k_d, d_d, k1) = (20.0, 4.0, 30.0);
    let reference = Reference {
        x: Vector2::new(0.8, 0.15),
        x_dot: Vector2::new(-0.05, 0.1),
        x_ddot: Vector2::new(0.3, -0.2),
    };
    for k in 0..50 {
        let force = Vector2::new(0.5, -2.0) * (k as f64 / 50.0);
        let m = common::rigid_line_sample(k, force);
        let u = c.step(&m, &reference, 1e-3).unwrap();
        let g = common::task().dynamics(&m.x, &m.x_dot).unwrap().gravity;
        let (e, e_dot) = (m.x - reference.x, m.x_dot - reference.x_dot);
        let z = e_dot + (k_d * e + force) / d_d;
        let expected = g + force - Matrix2::identity() * k1 * z;
        assert_relative_eq!(u, expected, epsilon = 1e-9, max_relative = 1e-12);
        assert!(c.diagnostics().lyapunov.is_none());
    }
    // Every term, for contrast: the inertial and Coriolis terms are not zero on this path.
    let full = ModelCompensation::new(common::task());
    let mut c = ImpedanceController::new(cfg.validate::<2>().unwrap(), full);
    let m = common::rigid_line_sample(10, Vector2::zeros());
    let u = c.step(&m, &reference, 1e-3).unwrap();
    let g = common::task().dynamics(&m.x, &m.x_dot).unwrap().gravity;
    let z = m.x_dot - reference.x_dot + k_d * (m.x - reference.x) / d_d;
    assert!((u - (g - k1 * z)).norm() > 1e-3);
}
