//! The estimation stage inside the controller step: on measured samples the pass-through stage
//! is the law alone, bit for bit; a sample the stage refuses is a typed error that changes
//! nothing; the backward-difference source differences the positions; an observing stage runs
//! the law on positions alone; a contact detector times the contact-onset schedule.

use crate::common;

use impedance_ctrl::estimation::{
    ContactConfig, EstimationConfig, EstimationError, ForceSource, RawSample, VelocitySource,
};
use impedance_ctrl::{
    ContactOnsetConfig, ControlError, Form, ImpedanceController, ModelCompensation, Reference,
};
use nalgebra::Vector2;
use sea_dynamics::{PlanarTwoLink, TaskSpace};

/// [`common::rigid_line_sample`] pressed by `force` along `y`, and a reference.
fn sample(k: usize, force: f64) -> (impedance_ctrl::Measurement<2>, Reference<2>) {
    let r = Reference {
        x: Vector2::new(0.8, 0.1),
        x_dot: Vector2::new(-0.1, 0.2),
        x_ddot: Vector2::zeros(),
    };
    (common::rigid_line_sample(k, Vector2::new(0.0, force)), r)
}

fn controller() -> ImpedanceController<ModelCompensation<TaskSpace<PlanarTwoLink, 2>>, 2> {
    let law = common::config(Form::Consistent, false)
        .validate::<2>()
        .unwrap();
    ImpedanceController::new(law, ModelCompensation::new(common::task()))
}

#[test]
fn a_measured_sample_is_the_measurement_bit_for_bit() {
    let (mut a, mut b) = (controller(), controller());
    for k in 0..200 {
        let (m, r) = sample(k, if k > 50 { 2.0 } else { 0.0 });
        let ua = a.step(&m, &r, 1e-3).unwrap();
        let ub = b.step_sample(&RawSample::of(&m, true), &r, 1e-3).unwrap();
        assert_eq!(ua.map(f64::to_bits), ub.map(f64::to_bits), "sample {k}");
        assert_eq!(a.diagnostics(), b.diagnostics());
    }
}

#[test]
fn a_sample_without_velocities_is_refused_by_a_measuring_stage_and_changes_nothing() {
    let mut c = controller();
    let (m, r) = sample(0, 0.0);
    c.step(&m, &r, 1e-3).unwrap();
    let before = c.clone();
    let (m, r) = sample(1, 0.0);
    let err = c
        .step_sample(&RawSample::of(&m, false), &r, 1e-3)
        .unwrap_err();
    assert_eq!(
        err,
        ControlError::Estimation(EstimationError::MissingVelocity { field: "velocity" })
    );
    assert_eq!(
        format!("{:?}", c.diagnostics()),
        format!("{:?}", before.diagnostics())
    );
    assert_eq!(c.estimation(), before.estimation());
    // A non-finite position is named, and changes nothing either.
    let mut bad = RawSample::of(&m, true);
    bad.position[1] = f64::NAN;
    assert_eq!(
        c.step_sample(&bad, &r, 1e-3).unwrap_err(),
        ControlError::Estimation(EstimationError::BadInput { field: "position" })
    );
    assert_eq!(c.estimation(), before.estimation());
}

/// The backward difference, against the positions it was given: 0 at the first sample, then
/// `(y_k − y_{k−1})/dt`, whatever rate the sample carried.
#[test]
fn the_backward_difference_differences_the_positions() {
    let config = EstimationConfig {
        velocities: VelocitySource::BackwardDifference,
        ..EstimationConfig::pass_through(0.2)
    };
    let mut c = controller().with_estimation(config).unwrap();
    let mut last = None;
    for k in 0..20 {
        let (m, r) = sample(k, 0.0);
        c.step_sample(&RawSample::of(&m, false), &r, 1e-3).unwrap();
        // e = x − r.x and ė = ẋ − r.x_dot: the law's rate is ė + r.x_dot.
        let d = c.diagnostics();
        let rate = d.e_dot + r.x_dot;
        let expected = last.map_or(Vector2::zeros(), |l| (m.x - l) / 1e-3);
        assert!(
            (rate - expected).amax() < 1e-9,
            "sample {k}: {rate} vs {expected}"
        );
        last = Some(m.x);
    }
}

/// With an observer the law runs on positions alone, and its rate is the positions' rate
/// (a ramp: the α-β-γ observer follows it without lag once its transient is over).
#[test]
fn an_observing_stage_runs_the_law_on_positions_alone() {
    let config = EstimationConfig {
        velocities: VelocitySource::Observed { bandwidth: 300.0 },
        ..EstimationConfig::pass_through(0.2)
    };
    let mut c = controller().with_estimation(config).unwrap();
    for k in 0..200 {
        let (m, r) = sample(k, 0.0);
        c.step_sample(&RawSample::of(&m, false), &r, 1e-3).unwrap();
        if k >= 100 {
            let rate = c.diagnostics().e_dot + r.x_dot;
            let true_rate = Vector2::new(-0.1, 0.2);
            assert!((rate - true_rate).amax() < 1e-6, "sample {k}: {rate}");
        }
    }
}

/// With a contact detector the contact-onset schedule follows the detector (hysteresis),
/// not its own threshold: a force between the detector's thresholds keeps the state it
/// found. With the schedule's threshold at 0, the threshold clock would call every nonzero
/// force contact; the detector, with `f_on = 1`, calls 0.5 N free space, and the link gain
/// stays nominal: the command equals that of a controller without a schedule.
#[test]
fn a_contact_detector_times_the_contact_onset_schedule() {
    let mut law_cfg = common::config(Form::Consistent, false);
    law_cfg.contact_onset = Some(ContactOnsetConfig::new(6.0, 0.05));
    let scheduled = law_cfg.validate::<2>().unwrap();
    let plain = common::config(Form::Consistent, false)
        .validate::<2>()
        .unwrap();
    let detector = EstimationConfig {
        contact: Some(ContactConfig {
            on: 1.0,
            off: 0.3,
            dwell: 0.0,
            time_constant: 1e-3,
        }),
        force: ForceSource::Raw {
            rate_time_constant: 0.2,
        },
        ..EstimationConfig::pass_through(0.2)
    };
    let task = || ModelCompensation::new(common::task());
    let mut with_detector = ImpedanceController::new(scheduled, task())
        .with_estimation(detector)
        .unwrap();
    let mut threshold_clock = ImpedanceController::new(scheduled, task());
    let mut nominal = ImpedanceController::new(plain, task());
    let mut differs = false;
    for k in 0..100 {
        let (m, r) = sample(k, 0.5);
        let u = with_detector.step(&m, &r, 1e-3).unwrap();
        assert_eq!(u, nominal.step(&m, &r, 1e-3).unwrap(), "sample {k}");
        differs |= threshold_clock.step(&m, &r, 1e-3).unwrap() != u;
    }
    assert!(differs, "the threshold clock should have lowered K_1");
    // Above f_on the detector starts the schedule: the command leaves the nominal one.
    let (m, r) = sample(100, 5.0);
    let detected = with_detector.step(&m, &r, 1e-3).unwrap();
    assert_ne!(detected, nominal.step(&m, &r, 1e-3).unwrap());
}
