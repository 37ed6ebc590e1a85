//! The estimation stage as a whole (`docs/math.md` §6): the pass-through mode reproduces the
//! laws' inputs bit for bit, the bias tare, typed errors with the state untouched, and no NaN
//! for finite inputs.

use impedance_ctrl::ForceRate;
use impedance_ctrl::estimation::{
    EstimationConfig, EstimationError, EstimationStage, ForceSource, RawActuator, RawSample,
    VelocitySource,
};
use nalgebra::Vector2;
use proptest::prelude::*;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal, Uniform};

const DT: f64 = 1e-3;

fn sample(k: usize) -> RawSample<2> {
    let t = k as f64 * DT;
    RawSample {
        position: Vector2::new(t.cos(), (0.2 * t).sin()),
        velocity: Some(Vector2::new(-t.sin(), 0.2 * (0.2 * t).cos())),
        actuator: Some(RawActuator {
            position: Vector2::new(1.1 * t.cos(), 0.3),
            velocity: Some(Vector2::new(-1.1 * t.sin(), 0.0)),
            transmission: None,
        }),
        force: Vector2::new(0.0, (3.0 * t).sin().max(0.0) * 7.0),
    }
}

/// With measured velocities and the raw force the stage hands the laws exactly what they get
/// without it: the sample's positions, velocities and force, and the rate of [`ForceRate`]
/// with the same `τ_c`, bit for bit.
#[test]
fn pass_through_reproduces_the_inputs_bit_for_bit() {
    let mut stage = EstimationStage::new(EstimationConfig::pass_through(0.2)).unwrap();
    let mut rate = ForceRate::<2>::new(0.2);
    for k in 0..3000 {
        let s = sample(k);
        let e = stage.step(&s, DT).unwrap();
        let (r, next) = rate.estimate(&s.force, DT);
        rate = next;
        let a = s.actuator.unwrap();
        assert_eq!(e.position, s.position);
        assert_eq!(Some(e.velocity), s.velocity);
        assert_eq!(e.actuator.map(|a| a.position), Some(a.position));
        assert_eq!(e.actuator.map(|a| a.velocity), a.velocity);
        assert_eq!(e.force, s.force);
        assert_eq!(e.force_rate, r);
        assert_eq!(e.contact, None);
    }
}

/// Each position channel takes its own source: with `actuator_velocities` the link's rate is
/// the backward difference `(x_k − x_{k−1})/dt` of the positions while the actuator's comes
/// from its α-β-γ observer, which follows a ramp `ϑ = c t` without lag once its transient has
/// decayed (`θᵏ` with `θ = e^{−ω dt}`); without it both take `velocities`. The samples carry
/// no rates, as a positions-only rig's.
#[test]
fn link_and_actuator_channels_take_their_own_sources() {
    let slope = Vector2::new(0.3, -0.7);
    let ramp = |k: usize| {
        let mut s = sample(k);
        s.velocity = None;
        s.actuator = Some(RawActuator {
            position: slope * (k as f64 * DT),
            velocity: None,
            transmission: None,
        });
        s
    };
    let mixed = EstimationConfig {
        velocities: VelocitySource::BackwardDifference,
        actuator_velocities: Some(VelocitySource::Observed { bandwidth: 1000.0 }),
        ..EstimationConfig::pass_through(0.2)
    };
    let mut stage = EstimationStage::new(mixed).unwrap();
    let mut last: Option<Vector2<f64>> = None;
    for k in 0..200 {
        let s = ramp(k);
        let e = stage.step(&s, DT).unwrap();
        let difference = last.map_or(Vector2::zeros(), |l| (s.position - l) / DT);
        assert_eq!(e.position, s.position);
        assert!((e.velocity - difference).amax() < 1e-12, "sample {k}");
        if k >= 100 {
            let rate = e.actuator.unwrap().velocity;
            assert!((rate - slope).amax() < 1e-9, "sample {k}: {rate}");
        }
        last = Some(s.position);
    }
    // Without `actuator_velocities` the actuator is differenced too: its rate at the second
    // sample is the ramp's slope exactly.
    let mut same = EstimationStage::new(EstimationConfig {
        actuator_velocities: None,
        ..mixed
    })
    .unwrap();
    same.step(&ramp(0), DT).unwrap();
    let rate = same.step(&ramp(1), DT).unwrap().actuator.unwrap().velocity;
    assert!((rate - slope).amax() < 1e-12, "{rate}");
}

/// The tare: over the window the output is the reading less the running mean; after it the
/// bias is frozen at the mean of the first `K = T_w/dt` readings, within `4σ/√K` of the true
/// bias, and subtracted from every later reading.
#[test]
fn tare_estimates_the_bias_in_free_space_and_subtracts_it() {
    let (sigma, bias) = (0.1, Vector2::new(0.05, -0.2));
    let config = EstimationConfig {
        tare_window: Some(0.5),
        ..EstimationConfig::pass_through(0.2)
    };
    let mut stage = EstimationStage::new(config).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let noise = Normal::new(0.0, sigma).unwrap();
    let mut sum = Vector2::zeros();
    for k in 0..2000 {
        let reading = bias + Vector2::from_fn(|_, _| noise.sample(&mut rng));
        let mut s = sample(k);
        s.force = reading;
        let e = stage.step(&s, DT).unwrap();
        if k < 500 {
            sum += reading;
            let mean = sum / (k + 1) as f64;
            assert!((e.force - (reading - mean)).amax() < 1e-15);
        } else {
            let frozen = sum / 500.0;
            assert_eq!(stage.bias(), Some(frozen));
            assert!((e.force - (reading - frozen)).amax() < 1e-15);
        }
    }
    let error = (stage.bias().unwrap() - bias).amax();
    assert!(error < 4.0 * sigma / 500f64.sqrt(), "{error}");
}

fn full_stage() -> EstimationStage<2> {
    EstimationStage::new(EstimationConfig {
        velocities: VelocitySource::Observed { bandwidth: 100.0 },
        actuator_velocities: None,
        force: ForceSource::Observed { bandwidth: 25.0 },
        tare_window: Some(0.2),
        contact: Some(impedance_ctrl::estimation::ContactConfig::above_noise(
            0.1, 0.005, DT,
        )),
        gate_force: true,
    })
    .unwrap()
}

/// A non-finite input or period gets a typed error naming it, and the stage is untouched; a
/// velocity to pass through that the sample lacks is named too.
#[test]
fn bad_inputs_get_typed_errors_and_leave_the_state_untouched() {
    let mut stage = full_stage();
    for k in 0..50 {
        stage.step(&sample(k), DT).unwrap();
    }
    let before = stage;
    let bad = |f: &dyn Fn(&mut RawSample<2>)| {
        let mut s = sample(50);
        f(&mut s);
        s
    };
    let cases: [(RawSample<2>, f64, &str); 6] = [
        (bad(&|s| s.position[0] = f64::NAN), DT, "position"),
        (
            bad(&|s| s.velocity = Some(Vector2::new(f64::INFINITY, 0.0))),
            DT,
            "velocity",
        ),
        (
            bad(&|s| s.actuator.as_mut().unwrap().position[1] = f64::NAN),
            DT,
            "actuator.position",
        ),
        (bad(&|s| s.force[1] = f64::NEG_INFINITY), DT, "force"),
        (sample(50), 0.0, "dt"),
        (sample(50), f64::NAN, "dt"),
    ];
    for (s, dt, field) in cases {
        assert_eq!(stage.step(&s, dt), Err(EstimationError::BadInput { field }));
        assert_eq!(stage, before);
    }
    let mut measured = EstimationStage::new(EstimationConfig::pass_through(0.2)).unwrap();
    let before = measured;
    let mut s = sample(0);
    s.actuator.as_mut().unwrap().velocity = None;
    assert_eq!(
        measured.step(&s, DT),
        Err(EstimationError::MissingVelocity {
            field: "actuator.velocity"
        })
    );
    assert_eq!(measured, before);
}

/// Configuration values are checked with their field named.
#[test]
fn bad_configs_are_refused() {
    let c = EstimationConfig::pass_through(0.2);
    let refused = |c: EstimationConfig| match EstimationStage::<2>::new(c) {
        Err(EstimationError::Config { field, .. }) => field,
        other => panic!("accepted: {other:?}"),
    };
    assert_eq!(
        refused(EstimationConfig::pass_through(0.0)),
        "force.rate_time_constant"
    );
    let observed = |bandwidth| EstimationConfig {
        velocities: VelocitySource::Observed { bandwidth },
        ..c
    };
    assert_eq!(refused(observed(-1.0)), "velocities.bandwidth");
    assert_eq!(
        refused(EstimationConfig {
            actuator_velocities: Some(VelocitySource::Observed { bandwidth: 0.0 }),
            ..c
        }),
        "actuator_velocities.bandwidth"
    );
    assert_eq!(
        refused(EstimationConfig {
            force: ForceSource::Observed {
                bandwidth: f64::NAN
            },
            ..c
        }),
        "force.bandwidth"
    );
    let filtered = |bandwidth, damping, rate_time_constant| EstimationConfig {
        force: ForceSource::Filtered {
            bandwidth,
            damping,
            rate_time_constant,
        },
        ..c
    };
    assert_eq!(refused(filtered(0.0, 1.0, 0.2)), "force.bandwidth");
    assert_eq!(refused(filtered(150.0, f64::NAN, 0.2)), "force.damping");
    assert_eq!(
        refused(filtered(150.0, 1.0, -0.2)),
        "force.rate_time_constant"
    );
    assert_eq!(
        refused(EstimationConfig {
            tare_window: Some(-0.1),
            ..c
        }),
        "tare.window"
    );
    let mut contact = impedance_ctrl::estimation::ContactConfig::above_noise(0.1, 0.005, DT);
    contact.off = contact.on;
    assert_eq!(
        refused(EstimationConfig {
            contact: Some(contact),
            ..c
        }),
        "contact.on"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Finite inputs, however large or jumpy, never give a NaN: every step is finite or a
    /// typed error.
    #[test]
    fn finite_inputs_never_give_nan(seed in 0u64..1_000_000, scale in 1e-3f64..1e6, dt in 1e-4f64..1e-2) {
        let mut stage = full_stage();
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let u = Uniform::new(-scale, scale).unwrap();
        for _ in 0..200 {
            let mut v = || Vector2::from_fn(|_, _| u.sample(&mut rng));
            let s = RawSample {
                position: v(),
                velocity: None,
                actuator: Some(RawActuator {
                    position: v(),
                    velocity: None,
                    transmission: None,
                }),
                force: v(),
            };
            match stage.step(&s, dt) {
                Ok(e) => {
                    let a = e.actuator.unwrap();
                    for x in [e.position, e.velocity, e.force, e.force_rate, a.position, a.velocity] {
                        prop_assert!(x.iter().all(|x| x.is_finite()));
                    }
                    prop_assert!(e.contact.is_none_or(f64::is_finite));
                }
                Err(EstimationError::NonFiniteOutput { .. }) => {}
                Err(other) => prop_assert!(false, "unexpected error {other}"),
            }
        }
    }
}

/// With `gate_force` the laws get a zero force and rate while the detector reports free space
/// (noise below `f_on`), and the force itself once it reports contact; without the gate, the
/// noise passes.
#[test]
fn a_gated_force_is_zero_in_free_space_and_passes_in_contact() {
    let gated = |gate_force| EstimationConfig {
        contact: Some(impedance_ctrl::estimation::ContactConfig {
            on: 1.0,
            off: 0.5,
            dwell: 0.0,
            time_constant: 1e-3,
        }),
        gate_force,
        ..EstimationConfig::pass_through(0.2)
    };
    let noise = Normal::new(0.0, 0.1).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let (mut on, mut off) = (
        EstimationStage::<2>::new(gated(true)).unwrap(),
        EstimationStage::<2>::new(gated(false)).unwrap(),
    );
    let mut s = sample(0);
    for k in 0..400 {
        // 200 samples of noise alone, then a 5 N push with the same noise.
        let push = if k < 200 { 0.0 } else { 5.0 };
        s.force = Vector2::new(noise.sample(&mut rng), push + noise.sample(&mut rng));
        let (g, u) = (on.step(&s, DT).unwrap(), off.step(&s, DT).unwrap());
        if k < 200 {
            assert_eq!(
                (g.contact, g.force, g.force_rate),
                (None, Vector2::zeros(), Vector2::zeros())
            );
            assert_eq!(u.force, s.force);
        } else if k > 210 {
            assert!(g.contact.is_some(), "sample {k}");
            assert_eq!(g.force, s.force);
        }
    }
}

/// A force sample `f` with everything else at rest.
fn force_sample(f: f64) -> RawSample<2> {
    RawSample {
        position: Vector2::zeros(),
        velocity: Some(Vector2::zeros()),
        actuator: None,
        force: Vector2::new(f, -2.0 * f),
    }
}

/// The filtered force is the low-pass `ω²/(s² + 2ζωs + ω²)` sampled exactly: after a unit
/// step of the force at sample 1 (the filter starting at rest on sample 0), the estimate at
/// sample `k` is the continuous step response at `k·dt` (the state after the sample, the force
/// held over it), critically damped `1 − (1 + ωt)e^{−ωt}` and underdamped
/// `1 − e^{−ζωt}(cos ω_d t + ζ/√(1 − ζ²) sin ω_d t)`, `ω_d = ω√(1 − ζ²)`, on both axes (the
/// second scaled by −2).
#[test]
fn the_filtered_force_is_the_sampled_second_order_step_response() {
    let omega = 150.0;
    for zeta in [1.0_f64, 0.7] {
        let response = |t: f64| -> f64 {
            if zeta == 1.0 {
                1.0 - (1.0 + omega * t) * (-omega * t).exp()
            } else {
                let wd = omega * (1.0 - zeta * zeta).sqrt();
                1.0 - (-zeta * omega * t).exp()
                    * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin())
            }
        };
        let mut stage = EstimationStage::new(EstimationConfig {
            force: ForceSource::Filtered {
                bandwidth: omega,
                damping: zeta,
                rate_time_constant: 0.2,
            },
            ..EstimationConfig::pass_through(0.2)
        })
        .unwrap();
        let e = stage.step(&force_sample(0.0), DT).unwrap();
        assert_eq!(e.force, Vector2::zeros());
        let mut peak: f64 = 0.0;
        for k in 1..200 {
            let e = stage.step(&force_sample(1.0), DT).unwrap();
            let y = response(k as f64 * DT);
            assert!(
                (e.force[0] - y).abs() < 1e-12,
                "ζ = {zeta}, k = {k}: {} against {y}",
                e.force[0]
            );
            assert!((e.force[1] + 2.0 * y).abs() < 2e-12);
            peak = peak.max(e.force[0]);
        }
        // The underdamped filter overshoots by e^{−πζ/√(1−ζ²)} (4.6 % at ζ = 0.7); the
        // critically damped one does not.
        let overshoot = if zeta == 1.0 {
            0.0
        } else {
            (-std::f64::consts::PI * zeta / (1.0 - zeta * zeta).sqrt()).exp()
        };
        assert!(
            (peak - 1.0 - overshoot).abs() < 1e-3,
            "ζ = {zeta}: peak {peak}"
        );
    }
}

/// The filtered force's rate is [`ForceRate`]'s estimate of the filtered force (the same
/// filter, the same bits), and on a ramp `f = a t` it tends to the slope `a` (up to the
/// sampling's factor below) once both filters' transients have decayed, while the filtered
/// force lags the ramp by the low-pass's `2ζ/ω` seconds.
#[test]
fn the_filtered_force_rate_is_the_rate_of_the_filtered_force() {
    let (omega, zeta, tau_c, slope) = (200.0, 1.0, 0.01, 3.0);
    let mut stage = EstimationStage::new(EstimationConfig {
        force: ForceSource::Filtered {
            bandwidth: omega,
            damping: zeta,
            rate_time_constant: tau_c,
        },
        ..EstimationConfig::pass_through(0.2)
    })
    .unwrap();
    let mut rate = ForceRate::<2>::new(tau_c);
    let mut last = None;
    for k in 0..1000 {
        let t = k as f64 * DT;
        let e = stage.step(&force_sample(slope * t), DT).unwrap();
        let (r, next) = rate.estimate(&e.force, DT);
        rate = next;
        assert_eq!(e.force_rate, r, "k = {k}");
        last = Some((t, e));
    }
    let (t, e) = last.unwrap();
    // `ForceRate`'s estimate `(f − w)/τ_c` of a sampled ramp settles at the slope times
    // `(dt/τ_c)/(1 − e^{−dt/τ_c})` (its low-pass `w`, the force held over each sample,
    // trails by `a dt/(1 − e^{−dt/τ_c})`): 1.05 at `dt/τ_c = 0.1`.
    let x = DT / tau_c;
    let expected = slope * x / (1.0 - (-x).exp());
    assert!(
        (e.force_rate[0] - expected).abs() < 1e-6,
        "rate {} against {expected}",
        e.force_rate[0]
    );
    // The state after the sample is the response at `t + dt` to the ramp held over each
    // sample, a staircase that trails the ramp by half a sample on average; the low-pass lags
    // a ramp by `2ζ/ω`.
    let lag = 2.0 * zeta / omega + 0.5 * DT - DT;
    let error = e.force[0] - slope * (t - lag);
    assert!(
        error.abs() < 1e-3 * slope * lag,
        "force {}: {error}",
        e.force[0]
    );
}
