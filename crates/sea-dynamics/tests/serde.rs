//! The serde forms: round trips, unknown fields refused, and deserialisation through the same
//! validation as the constructors (feature `serde`).

use nalgebra::{Matrix2, Vector2};
use sea_dynamics::{MassDistribution, Sea, SeaParams, TwoLinkParams, Wall, WallParams};

#[test]
fn two_link_params_round_trip_and_reject_unknown_fields() {
    for dist in [
        MassDistribution::UniformRods,
        MassDistribution::DistalPointMasses,
    ] {
        let p = TwoLinkParams {
            mass_distribution: dist,
            ..TwoLinkParams::PAPER
        };
        let json = serde_json::to_string(&p).unwrap();
        assert_eq!(serde_json::from_str::<TwoLinkParams>(&json).unwrap(), p);
    }
    let json = r#"{"m1":2.0,"m2":0.85,"l1":1.4,"l2":1.24,"gravity":9.81,
                   "mass_distribution":"distal-point-masses"}"#;
    let p: TwoLinkParams = serde_json::from_str(json).unwrap();
    assert_eq!(p.mass_distribution, MassDistribution::DistalPointMasses);
    // The distribution defaults to uniform rods.
    let p: TwoLinkParams =
        serde_json::from_str(r#"{"m1":2.0,"m2":0.85,"l1":1.4,"l2":1.24,"gravity":9.81}"#).unwrap();
    assert_eq!(p, TwoLinkParams::PAPER);
    let typo = r#"{"m1":2.0,"m2":0.85,"l1":1.4,"l2":1.24,"gravity":9.81,"mass":1}"#;
    assert!(serde_json::from_str::<TwoLinkParams>(typo).is_err());
}

#[test]
fn sea_round_trips_and_invalid_sea_fails_to_deserialise() {
    let sea = Sea::new(
        Matrix2::new(2.0, 0.3, 0.3, 1.0),
        Matrix2::new(60.0, -5.0, -5.0, 40.0),
    )
    .unwrap();
    let json = serde_json::to_string(&sea).unwrap();
    assert_eq!(serde_json::from_str::<Sea<2>>(&json).unwrap(), sea);

    let bad = SeaParams {
        inertia: Matrix2::identity(),
        stiffness: Matrix2::new(60.0, 0.0, 0.0, -60.0),
    };
    let json = serde_json::to_string(&bad).unwrap();
    let e = serde_json::from_str::<Sea<2>>(&json).unwrap_err();
    assert!(e.to_string().contains("sea.stiffness"), "{e}");
}

#[test]
fn wall_round_trips_and_invalid_wall_fails_to_deserialise() {
    let wall = Wall::new(Vector2::new(0.0, 1.0), 0.4, 500.0, 3.0).unwrap();
    let json = serde_json::to_string(&wall).unwrap();
    assert_eq!(serde_json::from_str::<Wall<2>>(&json).unwrap(), wall);

    // Damping defaults to 0; the normal is normalised on the way in.
    let p = WallParams {
        normal: Vector2::new(0.0, 2.0),
        offset: 0.4,
        stiffness: 500.0,
        damping: 0.0,
    };
    let mut value = serde_json::to_value(p).unwrap();
    value.as_object_mut().unwrap().remove("damping");
    let w: Wall<2> = serde_json::from_value(value).unwrap();
    assert_eq!(w, Wall::paper());

    for (edit, name) in [
        (
            WallParams {
                stiffness: 0.0,
                ..p
            },
            "wall.stiffness",
        ),
        (WallParams { damping: -1.0, ..p }, "wall.damping"),
        (
            WallParams {
                normal: Vector2::zeros(),
                ..p
            },
            "wall.normal",
        ),
    ] {
        let json = serde_json::to_string(&edit).unwrap();
        let e = serde_json::from_str::<Wall<2>>(&json).unwrap_err();
        assert!(e.to_string().contains(name), "{e}");
    }
}
