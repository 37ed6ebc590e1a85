//! The contact convention: `τ_f` is the force the robot exerts on the environment, along the
//! wall's outward normal, zero outside the wall, and the damper never pulls.

use nalgebra::Vector2;
use proptest::prelude::*;
use sea_dynamics::{Environment, FreeSpace, Wall};

fn arb_dir() -> impl Strategy<Value = Vector2<f64>> {
    (-std::f64::consts::PI..std::f64::consts::PI).prop_map(|a| Vector2::new(a.cos(), a.sin()))
}

#[test]
fn paper_wall_pushes_up_in_proportion_to_depth() {
    let wall = Wall::paper();
    let below = wall.contact(&Vector2::new(0.85, 0.39), &Vector2::new(0.0, 1.0));
    assert!(!below.in_contact);
    assert_eq!(below.force, Vector2::zeros());
    // 1 cm into the wall: 500 N/m · 0.01 m = 5 N along +y, whatever the tangential position.
    for x in [-2.0, 0.0, 0.85] {
        let c = wall.contact(&Vector2::new(x, 0.41), &Vector2::zeros());
        assert!(c.in_contact);
        assert!(
            (c.force - Vector2::new(0.0, 5.0)).norm() < 1e-12,
            "{}",
            c.force
        );
    }
    // On the surface itself: no force (continuous at δ = 0).
    let at = wall.contact(&Vector2::new(0.5, 0.4), &Vector2::new(0.0, 3.0));
    assert_eq!(at.force, Vector2::zeros());
    // ½ k δ²: 0.5 · 500 · 1e-4 = 0.025 J.
    assert!((wall.energy(&Vector2::new(0.0, 0.41)) - 0.025).abs() < 1e-15);
    assert_eq!(wall.energy(&Vector2::new(0.0, 0.3)), 0.0);
}

#[test]
fn free_space_never_touches() {
    let c = Environment::<2>::contact(
        &FreeSpace,
        &Vector2::new(1e3, -1e3),
        &Vector2::new(5.0, 5.0),
    );
    assert!(!c.in_contact);
    assert_eq!(c.force, Vector2::zeros());
    assert_eq!(
        Environment::<2>::energy(&FreeSpace, &Vector2::new(1.0, 1.0)),
        0.0
    );
}

/// Damping 10 N s/m at 1 cm depth (spring 5 N): moving in at 0.2 m/s adds 2 N, moving out at
/// 0.2 m/s removes 2 N, moving out at 10 m/s would pull with 95 N and is clamped to 0.
#[test]
fn damper_adds_when_pressing_and_never_pulls() {
    let wall = Wall::new(Vector2::new(0.0, 1.0), 0.4, 500.0, 10.0).unwrap();
    let x = Vector2::new(0.0, 0.41);
    let fy = |vy: f64| wall.contact(&x, &Vector2::new(0.0, vy)).force;
    assert!((fy(0.2) - Vector2::new(0.0, 7.0)).norm() < 1e-12);
    assert!((fy(-0.2) - Vector2::new(0.0, 3.0)).norm() < 1e-12);
    let out = wall.contact(&x, &Vector2::new(0.0, -10.0));
    assert!(
        out.in_contact,
        "still inside the wall, only the force is clamped"
    );
    assert_eq!(out.force, Vector2::zeros());
    // Tangential velocity does not load the damper.
    assert!((fy(0.0) - wall.contact(&x, &Vector2::new(7.0, 0.0)).force).norm() < 1e-12);
}

proptest! {
    /// For any wall and any state: the force is a non-negative multiple of the normal, zero
    /// outside, and the spring part is the gradient of the stored energy.
    #[test]
    fn force_is_along_the_normal_and_non_negative(
        n in arb_dir(), scale in 0.1f64..10.0, offset in -1.0f64..1.0,
        k in 1.0f64..1e4, c in 0.0f64..100.0,
        x in (-2.0f64..2.0, -2.0f64..2.0), v in (-20.0f64..20.0, -20.0f64..20.0),
    ) {
        let wall = Wall::new(n * scale, offset, k, c).unwrap();
        let (x, v) = (Vector2::new(x.0, x.1), Vector2::new(v.0, v.1));
        let contact = wall.contact(&x, &v);
        let depth = n.dot(&x) - offset;
        prop_assert!((wall.penetration(&x) - depth).abs() < 1e-12);
        let along = contact.force.dot(&n);
        prop_assert!(along >= 0.0, "pulls: {along}");
        prop_assert!((contact.force - along * n).norm() <= 1e-12 * (1.0 + along), "not along n");
        if depth <= 0.0 {
            prop_assert!(!contact.in_contact);
            prop_assert_eq!(contact.force, Vector2::zeros());
        } else {
            prop_assert!(contact.in_contact);
            let expected = (k * depth + c * n.dot(&v)).max(0.0);
            prop_assert!((along - expected).abs() <= 1e-12 * (1.0 + expected));
        }
        // Undamped: the force is +∇E (the robot pushes the wall's spring; the wall pushes back
        // with −∇E), away from the kink at the surface.
        let spring = Wall::new(n, offset, k, 0.0).unwrap();
        if depth.abs() > 1e-4 {
            let h = 1e-7;
            let grad = Vector2::from_fn(|i, _| {
                let e = if i == 0 { Vector2::x() } else { Vector2::y() };
                (spring.energy(&(x + h * e)) - spring.energy(&(x - h * e))) / (2.0 * h)
            });
            let f = spring.contact(&x, &v).force;
            prop_assert!((grad - f).norm() <= 1e-5 * (1.0 + f.norm()), "∇E {grad} vs f {f}");
        }
    }
}
