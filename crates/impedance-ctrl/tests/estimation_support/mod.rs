//! Synthetic signals and sensor models for the estimation tests: the paper path against the
//! paper's wall, held on the target impedance, sensed by the `lab` and `harsh` rigs.
#![allow(dead_code)] // each test file uses a part

use std::f64::consts::PI;

use nalgebra::Vector2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use sea_dynamics::{Elbow, InverseKinematics, Kinematics, PlanarTwoLink};

/// The control period (1 kHz).
pub const DT: f64 = 1e-3;
/// Substeps of the truth per control period (the truth's own integration step, 0.1 ms).
const SUBSTEPS: usize = 10;
/// The paper's wall: `y = 0.4` m, 500 N/m, and the target impedance `K_d = 20`, `D_d = 4`.
const WALL: f64 = 0.4;
const K_WALL: f64 = 500.0;
const K_D: f64 = 20.0;
const D_D: f64 = 4.0;

/// A sensor preset of the lab rig.
#[derive(Debug, Clone, Copy)]
pub struct Rig {
    pub name: &'static str,
    /// Link encoder counts per revolution.
    pub counts: f64,
    /// Motor-side linear resolution (m).
    pub motor_resolution: f64,
    /// Force noise RMS (N), bias (N), bandwidth (Hz), resolution (N).
    pub force_noise: f64,
    pub force_bias: f64,
    pub force_bandwidth: f64,
    pub force_resolution: f64,
}

pub const LAB: Rig = Rig {
    name: "lab",
    counts: 131_072.0,
    motor_resolution: 1e-6,
    force_noise: 0.1,
    force_bias: 0.05,
    force_bandwidth: 300.0,
    force_resolution: 0.01,
};

pub const HARSH: Rig = Rig {
    name: "harsh",
    counts: 16_384.0,
    motor_resolution: 1e-5,
    force_noise: 0.3,
    force_bias: 0.2,
    force_bandwidth: 100.0,
    force_resolution: 0.05,
};

/// One control sample of the truth and of what the rig reads.
#[derive(Debug, Clone, Copy)]
pub struct Sample {
    pub t: f64,
    /// True end-effector position and velocity.
    pub x: Vector2<f64>,
    pub xd: Vector2<f64>,
    /// True contact force and its rate.
    pub f: Vector2<f64>,
    pub fd: Vector2<f64>,
    /// Forward kinematics of the quantised joint angles.
    pub x_link: Vector2<f64>,
    /// The same motion quantised at the motor-side resolution.
    pub x_motor: Vector2<f64>,
    /// The force sensor's reading.
    pub f_sensor: Vector2<f64>,
}

/// The desired path of the paper, `x_d = [0.1 sin t + cos t, sin 0.2t]`, and its velocity.
fn path(t: f64) -> (Vector2<f64>, Vector2<f64>) {
    (
        Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin()),
        Vector2::new(0.1 * t.cos() - t.sin(), 0.2 * (0.2 * t).cos()),
    )
}

/// The rate of `y` when the target impedance `D_d ė + K_d e = −τ_f` holds exactly against
/// the wall `τ_f = k_w max(0, y − 0.4)`.
fn y_rate(t: f64, y: f64) -> f64 {
    let (xd, vd) = path(t);
    vd[1] - (K_D * (y - xd[1]) + K_WALL * (y - WALL).max(0.0)) / D_D
}

/// `q` quantised to `counts` per revolution (rounding).
fn quantise(v: f64, step: f64) -> f64 {
    (v / step).round() * step
}

/// `duration` seconds of the truth and of the rig's readings, seeded.
pub fn record(rig: &Rig, duration: f64, seed: u64) -> Vec<Sample> {
    let arm = PlanarTwoLink::paper();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let noise = Normal::new(0.0, rig.force_noise).expect("finite RMS");
    let (x0, _) = path(0.0);
    let (mut y, mut sensor) = (x0[1], 0.0);
    let h = DT / SUBSTEPS as f64;
    let lag = (-2.0 * PI * rig.force_bandwidth * h).exp();
    let encoder_step = 2.0 * PI / rig.counts;
    let steps = (duration / DT).round() as usize;
    let mut out = Vec::with_capacity(steps);
    for k in 0..steps {
        let t = k as f64 * DT;
        let (xd_path, vd_path) = path(t);
        let x = Vector2::new(xd_path[0], y);
        let yd = y_rate(t, y);
        let xd = Vector2::new(vd_path[0], yd);
        let touching = y > WALL;
        let f = Vector2::new(0.0, K_WALL * (y - WALL).max(0.0));
        let fd = Vector2::new(0.0, if touching { K_WALL * yd } else { 0.0 });
        let q = arm
            .inverse(&x, Elbow::Positive)
            .expect("the path is reachable");
        let x_link = arm.forward(&q.map(|qi| quantise(qi, encoder_step)));
        let x_motor = x.map(|xi| quantise(xi, rig.motor_resolution));
        let reading = Vector2::new(0.0, sensor).map(|s| {
            quantise(
                s + rig.force_bias + noise.sample(&mut rng),
                rig.force_resolution,
            )
        });
        out.push(Sample {
            t,
            x,
            xd,
            f,
            fd,
            x_link,
            x_motor,
            f_sensor: reading,
        });
        // Advance the truth (RK4) and the sensor's first-order lag over the period.
        for j in 0..SUBSTEPS {
            let s = t + j as f64 * h;
            let k1 = y_rate(s, y);
            let k2 = y_rate(s + h / 2.0, y + h / 2.0 * k1);
            let k3 = y_rate(s + h / 2.0, y + h / 2.0 * k2);
            let k4 = y_rate(s + h, y + h * k3);
            let f_now = K_WALL * (y - WALL).max(0.0);
            y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
            sensor = f_now + (sensor - f_now) * lag;
        }
    }
    out
}

/// The RMS of `‖est[k] − truth[k − d]‖` over `range`, minimised over the delays
/// `d = 0..=max_delay` samples: `(RMS at d = 0, best d, RMS at the best d)`.
pub fn rms_and_lag(
    est: &[Vector2<f64>],
    truth: &[Vector2<f64>],
    range: std::ops::Range<usize>,
    max_delay: usize,
) -> (f64, usize, f64) {
    let rms = |d: usize| {
        let n = range.len() as f64;
        let sum: f64 = range
            .clone()
            .map(|k| (est[k] - truth[k - d]).norm_squared())
            .sum();
        (sum / n).sqrt()
    };
    let (best, best_rms) = (0..=max_delay)
        .map(|d| (d, rms(d)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .expect("at least one delay");
    (rms(0), best, best_rms)
}
