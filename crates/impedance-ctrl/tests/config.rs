//! Bad configurations are rejected with errors that name the field; TOML round trips.

use crate::common;

use impedance_ctrl::{
    ContactOnsetConfig, ControlError, ControllerConfig, Form, Law, MatrixSpec, NnCompensation,
    NnConfig,
};

/// A contact-onset schedule `K_1,o = k1`, recovering over 30 ms.
fn onset(k1: f64) -> Option<ContactOnsetConfig> {
    Some(ContactOnsetConfig::new(k1, 0.03))
}

fn field_of(err: ControlError) -> String {
    match err {
        ControlError::Config { field, .. } => field,
        other => panic!("expected a config error, got {other:?}"),
    }
}

#[test]
fn each_bad_setting_names_its_field() {
    type Spoil = fn(&mut ControllerConfig);
    let cases: [(&str, Spoil); 21] = [
        ("gains.k1", |c| {
            c.gains.k1 = MatrixSpec::Full(vec![vec![1.0, 2.0], vec![2.0, 1.0]])
        }),
        ("gains.k2", |c| {
            c.gains.k2 = MatrixSpec::Diagonal(vec![40.0])
        }),
        ("gains.beta", |c| c.gains.beta = -1.0),
        ("impedance.damping", |c| c.impedance.damping = 0.0.into()),
        ("impedance.stiffness", |c| {
            c.impedance.stiffness = f64::NAN.into()
        }),
        ("command_filter.omega", |c| c.command_filter.omega = 0.0),
        ("force_rate_time_constant", |c| {
            c.force_rate_time_constant = -0.01
        }),
        // β P = 10 < ½ K_p K_1⁻¹ K_p = 60: the consistent law's V̇ is not negative-definite.
        ("gains.p", |c| c.gains.p = 1.0.into()),
        // A 1000 N/m wall puts the contact pole at (20 + 1000)/4 = 255 rad/s > ω_n = 100.
        ("command_filter.omega", |c| {
            c.command_filter.omega = 100.0;
            c.expected_wall_stiffness = Some(1000.0);
        }),
        ("command_filter.acceleration_limit", |c| {
            c.command_filter.acceleration_limit = Some(0.0)
        }),
        // The acceleration-limited (time-optimal) filter is critically damped by construction.
        ("command_filter.zeta", |c| {
            c.command_filter.acceleration_limit = Some(320.0);
            c.command_filter.zeta = 0.7;
        }),
        // Only the time-optimal filter feeds forward the input's acceleration, and κ ≤ 1.
        ("command_filter.acceleration_feedforward", |c| {
            c.command_filter.acceleration_feedforward = 1.0
        }),
        ("command_filter.acceleration_feedforward", |c| {
            c.command_filter.acceleration_limit = Some(320.0);
            c.command_filter.acceleration_feedforward = 1.5;
        }),
        // Only the time-optimal filter limits its jerk, and the limit is positive.
        ("command_filter.jerk_limit", |c| {
            c.command_filter.jerk_limit = Some(50_000.0)
        }),
        ("command_filter.jerk_limit", |c| {
            c.command_filter.acceleration_limit = Some(320.0);
            c.command_filter.jerk_limit = Some(-1.0);
        }),
        ("output_limit", |c| c.output_limit = Some(0.0)),
        ("output_slew_limit", |c| {
            c.output_slew_limit = Some(f64::NAN)
        }),
        ("contact_onset.k1", |c| c.contact_onset = onset(-1.0)),
        // β P = 100 < ½ K_p K_1,o⁻¹ K_p = 180 at the onset end of the schedule.
        ("contact_onset.k1", |c| c.contact_onset = onset(10.0)),
        ("contact_onset.recovery", |c| {
            c.contact_onset = onset(30.0);
            c.contact_onset.as_mut().unwrap().recovery = 0.0;
        }),
        ("contact_onset.force_threshold", |c| {
            c.contact_onset = onset(30.0);
            c.contact_onset.as_mut().unwrap().force_threshold = -1.0;
        }),
    ];
    for (field, spoil) in cases {
        let mut cfg = common::config(Form::Consistent, true);
        spoil(&mut cfg);
        assert_eq!(field_of(cfg.validate::<2>().unwrap_err()), field);
    }
}

/// The contact-pole bound is the linear filter's: the acceleration-limited filter follows its
/// input's rate and is accepted below the pole (its contact stability is measured by the
/// wall sweep of `cargo xtask validate` instead).
#[test]
fn the_contact_pole_bound_applies_to_the_linear_filter_only() {
    let mut cfg = common::config(Form::Consistent, true);
    cfg.command_filter.omega = 50.0;
    cfg.expected_wall_stiffness = Some(500.0); // pole (20 + 500)/4 = 130 rad/s
    assert_eq!(
        field_of(cfg.validate::<2>().unwrap_err()),
        "command_filter.omega"
    );
    cfg.command_filter.acceleration_limit = Some(320.0);
    cfg.validate::<2>().unwrap();
}

#[test]
fn the_paper_settings_validate() {
    for form in [Form::Consistent, Form::Literal] {
        for sea in [true, false] {
            common::config(form, sea).validate::<2>().unwrap();
        }
    }
}

#[test]
fn toml_round_trip_and_unknown_keys() {
    let cfg = common::config(Form::Consistent, true);
    let text = toml::to_string(&cfg).unwrap();
    let back: ControllerConfig = toml::from_str(&text).unwrap();
    assert_eq!(back, cfg);
    let bad = text.replace("beta", "betta");
    assert!(
        toml::from_str::<ControllerConfig>(&bad)
            .unwrap_err()
            .to_string()
            .contains("betta")
    );
}

#[test]
fn bad_network_settings_name_their_field() {
    let good = common::nn_config();
    NnCompensation::<2, 9>::new(&good).unwrap();
    type Spoil = fn(&mut NnConfig);
    let cases: [(&str, Spoil); 4] = [
        ("nn.width", |c| c.width = -2.0),
        ("nn.gamma", |c| c.gamma = 0.0),
        ("nn.sigma", |c| c.sigma = -0.1),
        ("nn.scale.position_offset", |c| {
            c.scale.position_offset = vec![0.0]
        }),
    ];
    for (field, spoil) in cases {
        let mut cfg = good.clone();
        spoil(&mut cfg);
        assert_eq!(
            field_of(NnCompensation::<2, 9>::new(&cfg).unwrap_err()),
            field
        );
    }
    // The input dimension must be 4N + 1.
    assert_eq!(
        field_of(NnCompensation::<2, 8>::new(&good).unwrap_err()),
        "nn"
    );
}

/// The coupling condition checked at both ends of a contact-onset schedule holds along it:
/// `β_ϑ P − ½ K_p K_1(t)⁻¹ K_p ≻ 0` for every `K_1(t)` the schedule passes through, here with
/// non-commuting full matrices whose ends are close to the limit (`docs/math.md` §3.5).
#[test]
fn the_coupling_condition_holds_along_the_onset_schedule() {
    let mut cfg = common::config(Form::Consistent, true);
    cfg.gains.k1 = MatrixSpec::Full(vec![vec![40.0, 12.0], vec![12.0, 20.0]]);
    cfg.gains.p = MatrixSpec::Full(vec![vec![14.0, -3.0], vec![-3.0, 12.0]]);
    cfg.contact_onset = Some(ContactOnsetConfig::new(
        MatrixSpec::Full(vec![vec![25.0, -9.0], vec![-9.0, 30.0]]),
        0.03,
    ));
    let Law::ConsistentSea(law) = cfg.validate::<2>().unwrap() else {
        panic!("the consistent SEA law");
    };
    let onset = *law.contact_onset().unwrap();
    // The matrices above and the paper's K_p = 60, β = 10 (`common::config`), written out.
    let kp = nalgebra::Matrix2::identity() * 60.0;
    let (k1_nominal, p) = (
        nalgebra::Matrix2::new(40.0, 12.0, 12.0, 20.0),
        nalgebra::Matrix2::new(14.0, -3.0, -3.0, 12.0),
    );
    let margin = |k1: &nalgebra::Matrix2<f64>| {
        let m = p * 10.0 - kp * k1.try_inverse().unwrap() * kp * 0.5;
        m.symmetric_eigenvalues().min()
    };
    let ends = [margin(&k1_nominal), margin(&onset.k1)];
    assert!(ends.iter().all(|&e| e > 0.0 && e < 40.0), "{ends:?}");
    for k in 0..=30 {
        let k1 = onset.gain(&k1_nominal, Some(k as f64 * 1e-3));
        assert!(margin(&k1) > 0.0, "t = {k} ms");
    }
}
