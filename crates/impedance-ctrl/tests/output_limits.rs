//! The output limits (`output_slew_limit`, then `output_limit`) against their definition: the
//! law's request is unchanged by them (it does not depend on past outputs), and the command is
//! `clamp(clamp(c_k, u_{k−1} − ρΔt, u_{k−1} + ρΔt), −τ_max, τ_max)` from `u_{−1} = 0`.

use crate::common;

use impedance_ctrl::{
    ActuatorState, ControllerConfig, Form, ImpedanceController, Measurement, ModelCompensation,
};
use nalgebra::Vector2;

const DT: f64 = 1e-3;
const STEPS: usize = 400;

/// Sample `k` of the line of [`common::rigid_line_sample`], pressed by a force that turns on at
/// step 150 (a jump in the request), with an actuator state for the SEA laws.
fn sample(k: usize, sea: bool) -> Measurement<2> {
    let force = if k >= 150 {
        Vector2::new(0.0, -3.0)
    } else {
        Vector2::zeros()
    };
    let mut m = common::rigid_line_sample(k, force);
    if sea {
        m.actuator = Some(ActuatorState {
            theta: m.x + Vector2::new(0.01, -0.02),
            theta_dot: m.x_dot,
            transmission: None,
        });
    }
    m
}

/// The commands and diagnostics of `cfg` along the samples.
fn run(cfg: &ControllerConfig, sea: bool) -> Vec<(Vector2<f64>, Vector2<f64>, bool, bool)> {
    let law = cfg.validate::<2>().unwrap();
    let mut c = ImpedanceController::new(law, ModelCompensation::new(common::task()));
    let reference = common::fixed(Vector2::new(0.6, 0.5));
    (0..STEPS)
        .map(|k| {
            let u = c.step(&sample(k, sea), &reference(0.0), DT).unwrap();
            let d = c.diagnostics();
            (u, d.command_unsaturated, d.saturated, d.slew_limited)
        })
        .collect()
}

fn limits_follow_their_definition(sea: bool, level: f64, step: f64) {
    let free = common::config(Form::Consistent, sea);
    let raw: Vec<Vector2<f64>> = run(&free, sea).into_iter().map(|r| r.0).collect();
    let rate = step / DT;
    let mut limited = free.clone();
    limited.output_limit = Some(level);
    limited.output_slew_limit = Some(rate);
    let mut last = Vector2::zeros();
    let (mut saw_saturated, mut saw_slewed, mut saw_free) = (false, false, false);
    for (k, (u, request, saturated, slewed)) in run(&limited, sea).into_iter().enumerate() {
        assert_eq!(
            request, raw[k],
            "the request at step {k} depends on past outputs"
        );
        let slewed_ref = raw[k].zip_map(&last, |c, l| c.clamp(l - rate * DT, l + rate * DT));
        let expected = slewed_ref.map(|v| v.clamp(-level, level));
        assert_eq!(u, expected, "step {k}");
        assert_eq!(
            saturated,
            expected != slewed_ref,
            "saturated flag at step {k}"
        );
        assert_eq!(slewed, slewed_ref != raw[k], "slew flag at step {k}");
        assert!((u - last).amax() <= rate * DT * (1.0 + 1e-12));
        assert!(u.amax() <= level);
        saw_saturated |= saturated;
        saw_slewed |= slewed;
        saw_free |= !saturated && !slewed;
        last = u;
    }
    assert!(
        saw_saturated && saw_slewed && saw_free,
        "the bounds must bind somewhere, not everywhere: {saw_saturated} {saw_slewed} {saw_free}"
    );
}

// The bounds bind somewhere and not everywhere: the rigid law asks 70 N at the start (reached
// in 4 steps of 20 N), then 327 N when the force turns on (above 150 N), 85 N after 50 ms.
#[test]
fn rigid_law_limits_follow_their_definition() {
    limits_follow_their_definition(false, 150.0, 20.0);
}

// The SEA law asks 474 N at the start (5 steps of 100 N), 1.6 MN when the force turns on (the
// filtered virtual control's second derivative), 543 N after 150 ms.
#[test]
fn sea_law_limits_follow_their_definition() {
    limits_follow_their_definition(true, 1000.0, 100.0);
}

#[test]
fn without_limits_the_command_is_the_request() {
    for sea in [false, true] {
        for (k, (u, request, saturated, slewed)) in run(&common::config(Form::Consistent, sea), sea)
            .into_iter()
            .enumerate()
        {
            assert_eq!(u, request, "step {k}");
            assert!(!saturated && !slewed);
        }
    }
}
