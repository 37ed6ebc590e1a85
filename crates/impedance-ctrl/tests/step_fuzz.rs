//! A million random measurements (100,000 per law and compensation) through every law's
//! `step`: finite, huge, non-finite and
//! adversarial values (zeros, signed zeros, subnormals, `f64::MAX`, the workspace boundary,
//! the wall plane), mixed per component. Every command is finite; every error leaves the
//! controller as it was: a twin that is stepped only with the measurements the controller
//! accepted gives the same command, bit for bit, at every later step, the same diagnostics,
//! and (NN) the same weights at the end.

use crate::common;

use impedance_ctrl::estimation::{EstimationConfig, VelocitySource};
use impedance_ctrl::{
    ActuatorState, Form, ImpedanceController, LinkCompensation, Measurement, ModelCompensation,
    NnCompensation, Reference, Transmission,
};
use nalgebra::{Matrix2, Vector2};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// One value: mostly plausible, sometimes huge, non-finite or a special value.
fn value(rng: &mut ChaCha8Rng, plausible: f64) -> f64 {
    match rng.random_range(0..100) {
        0..80 => plausible + rng.random_range(-0.05..0.05),
        80..86 => rng.random_range(-1e3..1e3),
        86..90 => {
            let sign = if rng.random_bool(0.5) { 1.0 } else { -1.0 };
            sign * 10f64.powf(rng.random_range(10.0..308.0))
        }
        90..93 => [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][rng.random_range(0..3)],
        _ => [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
            2.64, // l1 + l2: the stretched arm (singular)
            0.16, // l1 − l2: the folded arm (singular)
            0.4,  // the wall plane
        ][rng.random_range(0..10)],
    }
}

fn vector(rng: &mut ChaCha8Rng, plausible: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(value(rng, plausible[0]), value(rng, plausible[1]))
}

/// A measurement near a point of the paper's path, every component possibly spoilt; an SEA
/// state for `sea`, with a joint transmission for `joint`.
fn measurement(rng: &mut ChaCha8Rng, t: f64, sea: bool, joint: bool) -> Measurement<2> {
    let x = Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin()) * 0.95;
    Measurement {
        x: vector(rng, x),
        x_dot: vector(rng, Vector2::new(-t.sin(), 0.2)),
        actuator: sea.then(|| ActuatorState {
            theta: vector(rng, x),
            theta_dot: vector(rng, Vector2::zeros()),
            transmission: joint.then(|| Transmission {
                link_position: vector(rng, Vector2::new(-0.95, 2.49)),
                jacobian: Matrix2::new(
                    value(rng, 0.17),
                    value(rng, 0.73),
                    value(rng, 0.74),
                    value(rng, 0.99),
                ),
            }),
        }),
        force: vector(rng, Vector2::new(0.0, 2.0)),
    }
}

fn reference(rng: &mut ChaCha8Rng, t: f64) -> Reference<2> {
    Reference {
        x: vector(rng, Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin())),
        x_dot: vector(rng, Vector2::new(0.1 * t.cos() - t.sin(), 0.2)),
        x_ddot: vector(rng, Vector2::new(-t.cos(), 0.0)),
    }
}

/// `samples` random steps of a fresh controller and its twin, `make()` building both (a
/// fresh pair every 500 steps, so that a controller whose weights an extreme sample blew up
/// does not refuse the rest); the number of accepted steps.
fn fuzz<L: LinkCompensation<2> + Clone>(
    make: impl Fn() -> ImpedanceController<L, 2>,
    weights: impl Fn(&L) -> Vec<f64>,
    seed: u64,
    samples: usize,
    sea: bool,
    joint: bool,
) -> usize {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let (mut c, mut twin) = (make(), make());
    let mut accepted = 0;
    for k in 0..samples {
        if k % 500 == 0 {
            (c, twin) = (make(), make());
        }
        let t = 2.0 + (k % 500) as f64 * 1e-3;
        let m = measurement(&mut rng, t, sea, joint);
        let r = reference(&mut rng, t);
        let dt = if rng.random_range(0..1000) == 0 {
            value(&mut rng, 1e-3)
        } else {
            1e-3
        };
        if let Ok(u) = c.step(&m, &r, dt) {
            assert!(u.iter().all(|v| v.is_finite()), "step {k}: {u}");
            let twin_u = twin.step(&m, &r, dt).expect("the twin accepts it too");
            assert_eq!(u.map(f64::to_bits), twin_u.map(f64::to_bits), "step {k}");
            // Compared as printed: a diagnostic of an extreme sample may be NaN (an
            // overflowing Lyapunov function), which `==` would call unequal to itself.
            assert_eq!(
                format!("{:?}", c.diagnostics()),
                format!("{:?}", twin.diagnostics()),
                "step {k}"
            );
            accepted += 1;
        }
        if k % 500 == 499 {
            let bits = |w: Vec<f64>| w.into_iter().map(f64::to_bits).collect::<Vec<_>>();
            assert_eq!(
                bits(weights(c.compensation())),
                bits(weights(twin.compensation()))
            );
        }
    }
    accepted
}

const PER_LAW: usize = 100_000;

fn run_law(form: Form, sea: bool, joint: bool, seed: u64) {
    let law = common::config(form, sea).validate::<2>().unwrap();
    let model = fuzz(
        || ImpedanceController::new(law, ModelCompensation::new(common::task())),
        |_| Vec::new(),
        seed,
        PER_LAW,
        sea,
        joint,
    );
    let nn = fuzz(
        || {
            ImpedanceController::new(
                law,
                NnCompensation::<2, 9>::new(&common::nn_config()).unwrap(),
            )
        },
        |n| n.weights().to_vec(),
        seed + 1,
        PER_LAW,
        sea,
        joint,
    );
    // The consistent SEA law also with the link's velocity from the model observer, whose
    // drive is built from each sample's positions.
    let observed = (sea && form == Form::Consistent).then(|| {
        fuzz(
            || {
                ImpedanceController::new(law, ModelCompensation::new(common::task()))
                    .with_estimation(EstimationConfig {
                        velocities: VelocitySource::Model { bandwidth: 100.0 },
                        actuator_velocities: Some(VelocitySource::Observed { bandwidth: 3000.0 }),
                        ..EstimationConfig::pass_through(0.2)
                    })
                    .unwrap()
            },
            |_| Vec::new(),
            seed + 2,
            PER_LAW,
            sea,
            joint,
        )
    });
    // Both outcomes are exercised: a test that only ever saw errors would prove little.
    for accepted in [model, nn] {
        assert!(
            accepted > PER_LAW / 10 && accepted < PER_LAW * 9 / 10,
            "{form:?} sea={sea}: {accepted} of {PER_LAW} accepted"
        );
    }
    // The model observer accepts fewer: random positions a metre apart from one sample to the
    // next drive its velocity (and with it the quadratic Coriolis term) past `f64`'s range
    // within a few samples, and from then on it refuses every sample of the block, each
    // refusal leaving it as it was (the twin check above). Thousands of accepted steps still
    // exercise the success path.
    if let Some(accepted) = observed {
        assert!(
            accepted > PER_LAW / 100 && accepted < PER_LAW * 9 / 10,
            "{form:?} sea={sea}, model observer: {accepted} of {PER_LAW} accepted"
        );
    }
}

#[test]
fn consistent_sea_law() {
    run_law(Form::Consistent, true, false, 1);
}

#[test]
fn consistent_sea_law_on_joint_seas() {
    run_law(Form::Consistent, true, true, 3);
}

#[test]
fn literal_sea_law() {
    run_law(Form::Literal, true, false, 5);
}

#[test]
fn consistent_rigid_law() {
    run_law(Form::Consistent, false, false, 7);
}

#[test]
fn literal_rigid_law() {
    run_law(Form::Literal, false, false, 9);
}
