//! Bad input: non-finite measurements leave the controller untouched; outputs are never NaN.

use crate::common;

use impedance_ctrl::{
    ActuatorState, ControlError, Form, ImpedanceController, Measurement, ModelCompensation,
    Reference,
};
use nalgebra::Vector2;
use proptest::prelude::*;

fn measurement() -> Measurement<2> {
    Measurement {
        x: Vector2::new(0.85, 0.1),
        x_dot: Vector2::zeros(),
        actuator: Some(ActuatorState {
            theta: Vector2::new(0.9, 0.4),
            theta_dot: Vector2::zeros(),
            transmission: None,
        }),
        force: Vector2::zeros(),
    }
}

fn reference() -> Reference<2> {
    Reference {
        x: Vector2::new(1.0, 0.0),
        x_dot: Vector2::new(0.1, 0.2),
        x_ddot: Vector2::zeros(),
    }
}

fn controller() -> ImpedanceController<
    ModelCompensation<sea_dynamics::TaskSpace<sea_dynamics::PlanarTwoLink, 2>>,
    2,
> {
    let params = common::config(Form::Consistent, true)
        .validate::<2>()
        .unwrap();
    ImpedanceController::new(params, ModelCompensation::new(common::task()))
}

#[test]
fn non_finite_measurement_is_rejected_and_changes_nothing() {
    let mut c = controller();
    c.step(&measurement(), &reference(), 1e-3).unwrap();
    let mut twin = c.clone();
    type Spoil = fn(&mut Measurement<2>);
    let cases: [(&str, Spoil); 4] = [
        ("measurement.x", |m| m.x[0] = f64::NAN),
        ("measurement.x_dot", |m| m.x_dot[1] = f64::INFINITY),
        ("measurement.force", |m| m.force[1] = f64::NAN),
        ("measurement.actuator", |m| {
            m.actuator.as_mut().unwrap().theta[0] = f64::NAN
        }),
    ];
    for (field, spoil) in cases {
        let mut bad = measurement();
        spoil(&mut bad);
        assert_eq!(
            c.step(&bad, &reference(), 1e-3),
            Err(ControlError::BadInput { field })
        );
    }
    assert_eq!(
        c.step(&measurement(), &reference(), 0.0),
        Err(ControlError::BadInput { field: "dt" })
    );
    // The rejected steps left no trace: the next good step equals the twin's.
    let a = c.step(&measurement(), &reference(), 1e-3).unwrap();
    let b = twin.step(&measurement(), &reference(), 1e-3).unwrap();
    assert_eq!(a, b);
    assert_eq!(c.diagnostics(), twin.diagnostics());
}

#[test]
fn sea_law_without_actuator_state_is_an_error() {
    let mut c = controller();
    let mut m = measurement();
    m.actuator = None;
    assert_eq!(
        c.step(&m, &reference(), 1e-3),
        Err(ControlError::MissingActuatorState)
    );
}

#[test]
fn near_singular_configuration_is_a_typed_error_not_nan() {
    let mut c = controller();
    let mut m = measurement();
    // Fully stretched: |x| = l1 + l2, the Jacobian is singular there.
    m.x = Vector2::new(2.64, 0.0);
    assert!(matches!(
        c.step(&m, &reference(), 1e-3),
        Err(ControlError::Model(
            sea_dynamics::ModelError::Singular { .. }
        ))
    ));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]
    /// Any finite input gives a finite command or a typed error: never NaN.
    #[test]
    fn finite_inputs_never_give_nan(
        x in -3.0..3.0f64, y in -3.0..3.0f64, vx in -50.0..50.0f64, vy in -50.0..50.0f64,
        f in -1e3..1e3f64, th in -10.0..10.0f64,
    ) {
        let mut c = controller();
        let mut m = measurement();
        m.x = Vector2::new(x, y);
        m.x_dot = Vector2::new(vx, vy);
        m.force = Vector2::new(0.0, f);
        m.actuator.as_mut().unwrap().theta = Vector2::new(th, -th);
        for _ in 0..3 {
            if let Ok(u) = c.step(&m, &reference(), 1e-3) {
                prop_assert!(u.iter().all(|v| v.is_finite()));
            }
        }
    }
}
