//! The contact-onset schedule of `K_1`: which gain the laws use, sample by sample.

use crate::common;

use impedance_ctrl::{
    ContactOnsetConfig, Form, ImpedanceController, Measurement, ModelCompensation, Reference,
};
use nalgebra::Vector2;

type Controller = ImpedanceController<
    ModelCompensation<sea_dynamics::TaskSpace<sea_dynamics::PlanarTwoLink, 2>>,
    2,
>;

const DT: f64 = 1e-3;
const K1: f64 = 30.0;
const K1_ONSET: f64 = 6.0;
const RECOVERY: f64 = 0.01;

/// The rigid law `τ = h + τ_f − K_1 z`, with or without the schedule (`K_1,o = 6`, 10 ms).
fn rigid(form: Form, scheduled: bool) -> Controller {
    let mut cfg = common::config(form, false);
    if scheduled {
        cfg.contact_onset =
            Some(ContactOnsetConfig::new(K1_ONSET, RECOVERY).with_force_threshold(0.5));
    }
    ImpedanceController::new(
        cfg.validate::<2>().unwrap(),
        ModelCompensation::new(common::task()),
    )
}

/// A robot 5 mm into a wall along `y`, moving into it, pressed with `force_y`.
fn measurement(force_y: f64) -> Measurement<2> {
    Measurement {
        x: Vector2::new(-0.395, 0.405),
        x_dot: Vector2::new(0.05, 0.18),
        actuator: None,
        force: Vector2::new(0.0, force_y),
    }
}

fn reference() -> Reference<2> {
    Reference {
        x: Vector2::new(-0.38, 0.41),
        x_dot: Vector2::new(0.0, 0.18),
        x_ddot: Vector2::zeros(),
    }
}

/// Steps both controllers through the force sequence; per sample, the command difference
/// divided by `z`, i.e. `K_1 − K_1(t)` on each axis (the rigid law is linear in `K_1`).
fn gain_drop(form: Form, forces: &[f64]) -> Vec<Vector2<f64>> {
    let (mut plain, mut scheduled) = (rigid(form, false), rigid(form, true));
    forces
        .iter()
        .map(|&f| {
            let m = measurement(f);
            let a = plain.step(&m, &reference(), DT).unwrap();
            let b = scheduled.step(&m, &reference(), DT).unwrap();
            let z = scheduled.diagnostics().z;
            assert_eq!(z, plain.diagnostics().z);
            (b - a).component_div(&z)
        })
        .collect()
}

/// Below the threshold nothing changes; at onset the law uses `K_1,o`; it returns along the
/// smooth step to `K_1` after `T_r`, and a new onset after losing contact starts over.
#[test]
fn consistent_law_uses_the_onset_gain_after_the_force_first_exceeds_the_threshold() {
    let forces = [
        0.0, 0.3, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 0.0, 2.0,
    ];
    let drop = gain_drop(Form::Consistent, &forces);
    let close = |v: Vector2<f64>, want: f64| (v - Vector2::repeat(want)).norm() < 1e-9;
    assert!(
        close(drop[0], 0.0) && close(drop[1], 0.0),
        "below the threshold"
    );
    assert!(close(drop[2], K1 - K1_ONSET), "onset: {:?}", drop[2]);
    // 5 ms after onset: half way along s(x) = 3x² − 2x³.
    assert!(close(drop[7], 0.5 * (K1 - K1_ONSET)), "{:?}", drop[7]);
    assert!(close(drop[12], 0.0), "recovered after T_r");
    assert!(drop[3..13].windows(2).all(|w| w[1][1] <= w[0][1] + 1e-12));
    assert!(
        close(drop[13], 0.0) && close(drop[14], K1 - K1_ONSET),
        "a new onset"
    );
}

/// The literal law keeps A15 as printed: the schedule does not touch it.
#[test]
fn literal_law_ignores_the_schedule() {
    let drop = gain_drop(Form::Literal, &[0.0, 2.0, 2.0]);
    assert!(drop.iter().all(|d| d.norm() == 0.0));
}
