//! Construction-time validation (every invalid parameter is refused with the variant that
//! names it), the typed errors on non-finite states and inputs. The serde forms: `tests/serde.rs`.

use nalgebra::{Matrix2, Vector2};
use sea_dynamics::{
    Elbow, FreeSpace, InverseKinematics, LinkDynamics, ModelError, PaperPlant, PlanarTwoLink,
    Plant, RigidPlant, RigidState, Sea, TaskSpace, TwoLinkParams, Wall,
};

fn arm_error(edit: impl FnOnce(&mut TwoLinkParams)) -> ModelError {
    let mut p = TwoLinkParams::PAPER;
    edit(&mut p);
    PlanarTwoLink::new(p).expect_err("invalid parameters accepted")
}

/// The field a parameter error names (panics on state-level variants).
fn field(e: &ModelError) -> &'static str {
    match e {
        ModelError::NonFinite { field, .. }
        | ModelError::NonPositive { field, .. }
        | ModelError::Negative { field, .. }
        | ModelError::NotPositiveDefinite { field }
        | ModelError::ZeroVector { field } => field,
        other => panic!("not a parameter error: {other:?}"),
    }
}

#[test]
fn masses_and_lengths_must_be_finite_and_positive() {
    type Setter = fn(&mut TwoLinkParams, f64);
    let fields: [(&str, Setter); 4] = [
        ("m1", |p, v| p.m1 = v),
        ("m2", |p, v| p.m2 = v),
        ("l1", |p, v| p.l1 = v),
        ("l2", |p, v| p.l2 = v),
    ];
    for (name, set) in fields {
        for bad in [0.0, -0.0, -1.0] {
            let e = arm_error(|p| set(p, bad));
            assert!(
                matches!(e, ModelError::NonPositive { field, value } if field == name && value == bad),
                "{name} = {bad}: {e:?}"
            );
            assert!(e.to_string().contains(name));
        }
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let e = arm_error(|p| set(p, bad));
            assert!(
                matches!(e, ModelError::NonFinite { field, .. } if field == name),
                "{name} = {bad}: {e:?}"
            );
        }
    }
}

#[test]
fn gravity_must_be_finite_and_non_negative() {
    let e = arm_error(|p| p.gravity = -9.81);
    assert_eq!(
        e,
        ModelError::Negative {
            field: "gravity",
            value: -9.81
        }
    );
    assert_eq!(field(&arm_error(|p| p.gravity = f64::NAN)), "gravity");
    assert!(matches!(
        arm_error(|p| p.gravity = f64::INFINITY),
        ModelError::NonFinite { .. }
    ));
    // A horizontal arm is valid.
    let flat = PlanarTwoLink::new(TwoLinkParams {
        gravity: 0.0,
        ..TwoLinkParams::PAPER
    })
    .unwrap();
    let t = flat
        .dynamics(&Vector2::new(0.3, 0.2), &Vector2::zeros())
        .unwrap();
    assert_eq!(t.gravity, Vector2::zeros());
}

#[test]
fn sea_matrices_must_be_symmetric_positive_definite() {
    let good = Matrix2::identity();
    let cases = [
        (Matrix2::zeros(), "zero"),
        (Matrix2::new(1.0, 0.0, 0.0, -1.0), "indefinite"),
        (-Matrix2::identity(), "negative definite"),
        (Matrix2::new(1.0, 0.5, 0.0, 1.0), "not symmetric"),
        (
            Matrix2::new(1.0, 2.0, 2.0, 1.0),
            "symmetric, eigenvalues 3 and -1",
        ),
    ];
    for (bad, what) in cases {
        assert_eq!(
            Sea::new(bad, good).unwrap_err(),
            ModelError::NotPositiveDefinite {
                field: "sea.inertia"
            },
            "{what}"
        );
        assert_eq!(
            Sea::new(good, bad).unwrap_err(),
            ModelError::NotPositiveDefinite {
                field: "sea.stiffness"
            },
            "{what}"
        );
    }
    let nan = Matrix2::new(1.0, 0.0, 0.0, f64::NAN);
    assert!(
        matches!(Sea::new(nan, good), Err(ModelError::NonFinite { field: "sea.inertia", value }) if value.is_nan())
    );
    assert!(matches!(
        Sea::new(good, nan),
        Err(ModelError::NonFinite {
            field: "sea.stiffness",
            ..
        })
    ));
    for (m, k, name) in [
        (0.0, 60.0, "sea.inertia"),
        (-1.0, 60.0, "sea.inertia"),
        (1.0, 0.0, "sea.stiffness"),
        (1.0, f64::NAN, "sea.stiffness"),
    ] {
        assert_eq!(field(&Sea::<2>::isotropic(m, k).unwrap_err()), name);
    }
}

#[test]
fn wall_parameters_are_checked() {
    let n = Vector2::new(0.0, 1.0);
    assert_eq!(
        Wall::new(Vector2::zeros(), 0.4, 500.0, 0.0).unwrap_err(),
        ModelError::ZeroVector {
            field: "wall.normal"
        }
    );
    assert_eq!(
        field(&Wall::new(Vector2::new(f64::NAN, 1.0), 0.4, 500.0, 0.0).unwrap_err()),
        "wall.normal"
    );
    assert_eq!(
        field(&Wall::new(n, f64::INFINITY, 500.0, 0.0).unwrap_err()),
        "wall.offset"
    );
    for k in [0.0, -500.0, f64::NAN] {
        assert_eq!(
            field(&Wall::new(n, 0.4, k, 0.0).unwrap_err()),
            "wall.stiffness"
        );
    }
    assert_eq!(
        Wall::new(n, 0.4, 500.0, -1.0).unwrap_err(),
        ModelError::Negative {
            field: "wall.damping",
            value: -1.0
        }
    );
    assert_eq!(
        field(&Wall::paper().with_stiffness(0.0).unwrap_err()),
        "wall.stiffness"
    );
}

/// Normals of any finite, non-zero length are good directions, even where `|n|²` would
/// overflow or underflow.
#[test]
fn wall_normal_is_normalised_at_any_scale() {
    for scale in [1e-200, 1e-3, 2.0, 1e200] {
        let w = Wall::new(Vector2::new(0.0, scale), 0.4, 500.0, 0.0).unwrap();
        assert_eq!(w.params().normal, Vector2::new(0.0, 1.0), "scale {scale}");
    }
    let w = Wall::new(Vector2::new(3.0, -4.0), 1.0, 500.0, 0.0).unwrap();
    assert!((w.params().normal - Vector2::new(0.6, -0.8)).norm() < 1e-15);
}

#[test]
fn singularity_threshold_must_be_positive() {
    let ts = TaskSpace::new(PlanarTwoLink::paper(), Elbow::Positive);
    for bad in [0.0, -1e-3, f64::NAN] {
        assert_eq!(
            field(&ts.with_threshold(bad).unwrap_err()),
            "singularity threshold"
        );
    }
}

#[test]
fn non_finite_states_and_inputs_are_refused_by_name() {
    let arm = PlanarTwoLink::paper();
    let ok = Vector2::new(0.1, 0.2);
    let nan = Vector2::new(f64::NAN, 0.0);
    let state_field = |r: Result<_, ModelError>| match r {
        Err(ModelError::NonFiniteState { field }) => field,
        other => panic!("{other:?}"),
    };
    assert_eq!(state_field(arm.dynamics(&nan, &ok).map(|_| ())), "q");
    assert_eq!(state_field(arm.dynamics(&ok, &nan).map(|_| ())), "q_dot");
    assert_eq!(state_field(arm.potential_energy(&nan).map(|_| ())), "q");
    assert_eq!(
        state_field(arm.inverse(&nan, Elbow::Positive).map(|_| ())),
        "x"
    );
    let ts = TaskSpace::new(arm, Elbow::Positive);
    assert_eq!(
        state_field(ts.joint_state(&Vector2::new(0.85, 0.1), &nan).map(|_| ())),
        "x_dot"
    );
    let plant = RigidPlant {
        arm,
        env: FreeSpace,
    };
    let y = RigidState { q: ok, q_dot: ok };
    assert_eq!(state_field(plant.derivative(&y, &nan).map(|_| ())), "u");
    let paper = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: Wall::paper(),
    };
    let ys = sea_dynamics::SeaState {
        q: ok,
        q_dot: ok,
        theta: ok,
        theta_dot: ok,
    };
    assert_eq!(
        state_field(
            paper
                .derivative(&ys, &Vector2::new(0.0, f64::INFINITY))
                .map(|_| ())
        ),
        "u"
    );
}
