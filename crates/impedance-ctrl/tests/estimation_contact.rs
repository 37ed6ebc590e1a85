//! Contact detection with hysteresis (`docs/math.md` §6.3): on a noisy, biased force with
//! known crossings every crossing is detected within the stated delay, with no extra toggles,
//! and the contact-onset schedule restarts at each onset and is back at the nominal gain
//! after each release.

use impedance_ctrl::ContactOnset;
use impedance_ctrl::estimation::{
    ContactConfig, EstimationConfig, EstimationStage, ForceSource, RawSample, VelocitySource,
};
use nalgebra::{Matrix2, Vector2};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

const DT: f64 = 1e-3;
/// The `lab` force sensor: 0.1 N RMS white noise, 0.05 N bias.
const SIGMA: f64 = 0.1;
const BIAS: f64 = 0.05;
/// The force observer's bandwidth (rad/s), the detector's time constant (s) and the stated
/// detection delay (s).
const BANDWIDTH: f64 = 25.0;
const TIME_CONSTANT: f64 = 0.005;
const DELAY: f64 = 0.03;

/// Trapezoidal pushes on the wall: `(start, rise, hold, fall, peak)` (s, s, s, s, N), with
/// rises from 20 ms (an impact) to 0.5 s and peaks from 1.5 to 12 N.
const PUSHES: [(f64, f64, f64, f64, f64); 5] = [
    (1.0, 0.02, 1.0, 0.05, 8.0),
    (3.0, 0.2, 0.5, 0.2, 3.0),
    (4.5, 0.5, 2.0, 0.5, 12.0),
    (8.0, 0.05, 0.3, 0.02, 1.5),
    (9.5, 0.1, 0.1, 0.1, 4.0),
];

/// The true force norm at `t`.
fn push(t: f64) -> f64 {
    PUSHES
        .iter()
        .map(|&(t0, rise, hold, fall, peak)| {
            let s = t - t0;
            if s <= 0.0 || s >= rise + hold + fall {
                0.0
            } else if s < rise {
                peak * s / rise
            } else if s < rise + hold {
                peak
            } else {
                peak * (rise + hold + fall - s) / fall
            }
        })
        .sum()
}

/// The times at which the true force crosses `level` upwards (`up`) or downwards.
fn crossings(level: f64, up: bool, n: usize) -> Vec<f64> {
    (1..n)
        .filter_map(|k| {
            let (a, b) = (push((k - 1) as f64 * DT), push(k as f64 * DT));
            let crossed = if up {
                a <= level && b > level
            } else {
                a >= level && b < level
            };
            crossed.then_some(k as f64 * DT)
        })
        .collect()
}

/// Runs the stage on 12 s of the pushes, read along the direction `(0.6, 0.8)` with noise
/// on both axes, and returns the onsets, the releases, and the schedule's gain at each sample.
fn detect(config: ContactConfig, seed: u64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let mut stage = EstimationStage::new(EstimationConfig {
        velocities: VelocitySource::Observed { bandwidth: 100.0 },
        actuator_velocities: None,
        force: ForceSource::Observed {
            bandwidth: BANDWIDTH,
        },
        tare_window: Some(0.5),
        contact: Some(config),
        gate_force: false,
    })
    .unwrap();
    let onset = ContactOnset {
        k1: Matrix2::identity() * 10.0,
        recovery: 0.03,
        force_threshold: 0.0,
    };
    let k1 = Matrix2::identity() * 60.0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, SIGMA).unwrap();
    let (mut on, mut off, mut gain) = (vec![], vec![], vec![]);
    let mut previous = None;
    for k in 0..12_000 {
        let t = k as f64 * DT;
        let truth = Vector2::new(0.6, 0.8) * push(t);
        let reading = truth + Vector2::from_fn(|_, _| BIAS + noise.sample(&mut rng));
        let s = RawSample {
            position: Vector2::zeros(),
            velocity: None,
            actuator: None,
            force: reading,
        };
        let e = stage.step(&s, DT).unwrap();
        match (previous, e.contact) {
            (None, Some(c)) => {
                assert_eq!(c, 0.0, "the clock starts at 0 at onset");
                on.push(t);
            }
            (Some(_), None) => off.push(t),
            _ => {}
        }
        previous = e.contact;
        gain.push(onset.gain(&k1, e.contact)[(0, 0)]);
    }
    (on, off, gain)
}

/// The thresholds from the noise floor: every true crossing of `f_on` upwards is detected
/// within [`DELAY`] after it, every crossing of `f_off` downwards likewise, and there are
/// exactly as many toggles as pushes (no chatter), over several noise seeds. The schedule's
/// gain is `K_1,o` at each detected onset and the nominal gain after each release.
#[test]
fn hysteresis_detects_each_crossing_once_within_the_stated_delay() {
    let config = ContactConfig::above_noise(SIGMA, TIME_CONSTANT, DT);
    let up = crossings(config.on, true, 12_000);
    let down = crossings(config.off, false, 12_000);
    assert_eq!((up.len(), down.len()), (PUSHES.len(), PUSHES.len()));
    for seed in 0..8 {
        let (on, off, gain) = detect(config, seed);
        assert_eq!(on.len(), PUSHES.len(), "seed {seed}: onsets {on:?}");
        assert_eq!(off.len(), PUSHES.len(), "seed {seed}: releases {off:?}");
        for (detected, truth) in on.iter().zip(&up).chain(off.iter().zip(&down)) {
            let delay = detected - truth;
            assert!((0.0..=DELAY).contains(&delay), "seed {seed}: delay {delay}");
        }
        for (&t_on, &t_off) in on.iter().zip(&off) {
            assert_eq!(gain[(t_on / DT).round() as usize], 10.0);
            assert_eq!(gain[(t_off / DT).round() as usize], 60.0);
        }
    }
}

/// The check has teeth: thresholds inside the noise band (`f_on = 1.5 σ̂`, `f_off = σ̂`)
/// chatter, giving far more toggles than pushes.
#[test]
fn thresholds_inside_the_noise_chatter() {
    let floor = ContactConfig::above_noise(SIGMA, TIME_CONSTANT, DT).off / 3.0;
    let (on, _, _) = detect(
        ContactConfig {
            on: 1.5 * floor,
            off: floor,
            dwell: 0.0,
            time_constant: TIME_CONSTANT,
        },
        0,
    );
    assert!(on.len() > 4 * PUSHES.len(), "{}", on.len());
}
