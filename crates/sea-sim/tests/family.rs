//! The scenario family: reachable, within its ranges, reproducible, and two disjoint seeds.

use nalgebra::Vector2;
use sea_dynamics::{InverseKinematics, PlanarTwoLink};
use sea_sim::reference::Trajectory;
use sea_sim::scenario::{FAMILY_SIZE, FamilyKind, MIN_RADIUS, Scenario};

#[test]
fn every_draw_is_reachable_and_within_its_ranges() {
    let paper = Scenario::paper();
    let family = paper.family(FamilyKind::Gated).unwrap();
    let span = |f: &dyn Fn(&sea_sim::scenario::FamilyDraw) -> f64| {
        let v: Vec<f64> = family.iter().map(|m| f(&m.draw)).collect();
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    let (lo, hi) = span(&|d| d.wall_stiffness);
    assert!(lo < 450.0 && hi > 800.0, "stiffness {lo}..{hi}");
    let (lo, hi) = span(&|d| d.m1);
    assert!(lo < 0.9 && hi > 1.1, "m1 {lo}..{hi}");
    assert!(family.len() >= 24 && family.len() == FAMILY_SIZE);
    let base = &paper.config;
    for m in &family {
        let d = &m.draw;
        let c = &m.scenario.config;
        assert!((0.8..=1.2).contains(&d.m1) && (0.8..=1.2).contains(&d.m2));
        assert!((0.85..=1.1).contains(&d.cos_amplitude));
        assert!(d.frequency.iter().all(|f| (0.85..=1.2).contains(f)));
        assert!((0.35..=0.45).contains(&d.wall_offset));
        assert!((250.0..=1000.0).contains(&d.wall_stiffness));
        assert_eq!(c.arm.m1, base.arm.m1 * d.m1);
        assert_eq!(c.arm.m2, base.arm.m2 * d.m2);
        assert_eq!(c.wall.params().offset, d.wall_offset);
        assert_eq!(c.wall.params().stiffness, d.wall_stiffness);
        // Reachable: the desired position keeps MIN_RADIUS from the shoulder and inverts on
        // the scenario's elbow branch at every 10 ms of the run.
        let arm = PlanarTwoLink::new(c.arm).unwrap();
        let steps = (c.simulation.duration / 0.01) as usize;
        for k in 0..=steps {
            let x: Vector2<f64> = c.trajectory.at(k as f64 * 0.01).x;
            assert!(x.norm() >= MIN_RADIUS, "draw {}: {x} at step {k}", d.index);
            arm.inverse(&x, c.elbow).unwrap();
        }
    }
}

#[test]
fn the_same_seed_draws_the_same_family_and_the_tuning_family_is_disjoint() {
    let paper = Scenario::paper();
    let a = paper.family(FamilyKind::Gated).unwrap();
    let b = paper.family(FamilyKind::Gated).unwrap();
    assert_eq!(a, b);
    let tuning = paper.family(FamilyKind::Tuning).unwrap();
    for t in &tuning {
        assert!(
            a.iter()
                .all(|g| g.draw.m1 != t.draw.m1 && g.scenario != t.scenario)
        );
    }
    // A draw does not depend on how many are drawn.
    assert_eq!(
        paper.draws(FamilyKind::Gated.seed(), 3).unwrap()[..],
        a[..3]
    );
}
