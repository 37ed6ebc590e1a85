//! The rig against the definitions of its sensors and actuator, through the closed loop.

use impedance_ctrl::estimation::RawSample;
use impedance_ctrl::{ControlError, Diagnostics, Measurement, Reference};
use nalgebra::{SVector, Vector2};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use sea_dynamics::{
    Elbow, FreeSpace, InverseKinematics, PaperPlant, PlanarTwoLink, RigidPlant, Sea, Wall,
};
use sea_sim::closed_loop::{
    IntegratorConfig, LoopConfig, LoopPlant, LoopSample, Observer, SampledController, run_on,
};
use sea_sim::command::{CommandHistory, CommandRow};
use sea_sim::integrate::Rk4;
use sea_sim::open_loop::{Solver, simulate};
use sea_sim::reference::HarmonicTrajectory;
use sea_sim::rig::{
    ActuatorLimits, Delay, Encoder, ForceSensor, ForceSensorConfig, Preset, Rig, RigSettings,
    SensorsConfig, Velocities,
};
use sea_sim::scenario::{PlantMismatch, Scenario, Variant};

/// Mean and (population) variance.
fn moments(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let mean = v.iter().sum::<f64>() / n;
    (mean, v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n)
}

/// Values spread evenly over many counts (not aligned with them).
fn spread(n: usize) -> impl Iterator<Item = f64> {
    (0..n).map(move |i| -2.0 + 4.0 * (i as f64 + 0.5) / n as f64 * 0.999_7)
}

#[test]
fn encoder_quantises_to_whole_counts_with_uniform_error() {
    let enc = Encoder::rotary(1 << 14, 0.0);
    let delta = std::f64::consts::TAU / 16384.0;
    assert_eq!(enc.count, delta);
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let errors: Vec<f64> = spread(200_000)
        .map(|v| {
            let r = enc.read(v, &mut rng);
            let counts = r / delta;
            assert!(
                (counts - counts.round()).abs() < 1e-9,
                "{r} is not a whole count"
            );
            r - v
        })
        .collect();
    assert!(
        errors
            .iter()
            .all(|e| e.abs() <= 0.5 * delta * (1.0 + 1e-12))
    );
    let (mean, var) = moments(&errors);
    // Uniform on [−δ/2, δ/2]: mean 0, variance δ²/12.
    assert!(mean.abs() < 0.01 * delta, "mean {mean}");
    let expected = delta * delta / 12.0;
    assert!(
        (var / expected - 1.0).abs() < 0.01,
        "variance {var}, δ²/12 = {expected}"
    );
}

#[test]
fn encoder_noise_is_white_with_its_standard_deviation() {
    let enc = Encoder {
        count: 0.0,
        noise: 1e-3,
    };
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let n = 100_000;
    let e: Vec<f64> = (0..n).map(|_| enc.read(0.5, &mut rng) - 0.5).collect();
    let (mean, var) = moments(&e);
    assert!(mean.abs() < 4.0 * 1e-3 / (n as f64).sqrt(), "mean {mean}");
    assert!((var.sqrt() / 1e-3 - 1.0).abs() < 0.01, "sd {}", var.sqrt());
    // White: the lag-1 correlation vanishes (|ρ| < 4/√n).
    let rho = e.windows(2).map(|w| w[0] * w[1]).sum::<f64>() / (n as f64 * var);
    assert!(
        rho.abs() < 4.0 / (n as f64).sqrt(),
        "lag-1 correlation {rho}"
    );
}

#[test]
fn force_sensor_lag_matches_the_first_order_step_response() {
    let period = 1e-3;
    let bandwidth = 100.0;
    let cfg = ForceSensorConfig {
        bandwidth,
        ..ForceSensorConfig::EXACT
    };
    let mut sensor = ForceSensor::<1>::new(cfg, period);
    let mut rng = ChaCha8Rng::seed_from_u64(0);
    assert_eq!(sensor.read(&SVector::zeros(), &mut rng)[0], 0.0);
    for k in 1..50 {
        let s = sensor.read(&SVector::repeat(1.0), &mut rng)[0];
        // T ṡ = f − s, f stepping to 1: s(t) = 1 − exp(−t/T), T = 1/(2π f_c).
        let t = k as f64 * period;
        let closed = 1.0 - (-t * std::f64::consts::TAU * bandwidth).exp();
        assert!((s - closed).abs() < 1e-12, "sample {k}: {s} vs {closed}");
    }
}

#[test]
fn force_sensor_bias_noise_and_resolution_follow_their_definitions() {
    let cfg = ForceSensorConfig {
        noise: 0.3,
        bias: 0.2,
        bandwidth: 0.0,
        resolution: 0.05,
    };
    let mut sensor = ForceSensor::<2>::new(cfg, 1e-3);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let truth = Vector2::new(4.321, -1.234);
    let n = 100_000;
    let mut readings = [Vec::with_capacity(n), Vec::with_capacity(n)];
    for _ in 0..n {
        let r = sensor.read(&truth, &mut rng);
        for i in 0..2 {
            let steps = r[i] / 0.05;
            assert!(
                (steps - steps.round()).abs() < 1e-9,
                "{} off the 0.05 N grid",
                r[i]
            );
            readings[i].push(r[i] - truth[i]);
        }
    }
    for e in &readings {
        let (mean, var) = moments(e);
        // Mean = bias; variance = σ² + r²/12 (the noise spreads the value over many steps).
        assert!(
            (mean - 0.2).abs() < 4.0 * 0.3 / (n as f64).sqrt(),
            "mean {mean}"
        );
        let expected = 0.3f64.powi(2) + 0.05f64.powi(2) / 12.0;
        assert!(
            (var / expected - 1.0).abs() < 0.02,
            "variance {var} vs {expected}"
        );
    }
}

#[test]
fn delay_queue_returns_the_command_of_k_samples_ago() {
    for d in 0..4 {
        let mut delay = Delay::<1>::new(d);
        for k in 0..20 {
            let out = delay.push(SVector::repeat(k as f64 + 1.0))[0];
            let expected = if k >= d { (k - d) as f64 + 1.0 } else { 0.0 };
            assert_eq!(out, expected, "delay {d}, sample {k}");
        }
    }
}

/// Commands `level` from sample `from` on, 0 before; never asks for an actuator start.
struct StepCommand {
    from: usize,
    level: Vector2<f64>,
    taken: usize,
}

impl SampledController<2> for StepCommand {
    fn initial_actuator_position(
        &mut self,
        _: &Measurement<2>,
        _: &Reference<2>,
        _: f64,
    ) -> Result<Option<SVector<f64, 2>>, ControlError> {
        Ok(None)
    }
    fn step(
        &mut self,
        _: &RawSample<2>,
        _: &Reference<2>,
        _: f64,
    ) -> Result<SVector<f64, 2>, ControlError> {
        self.taken += 1;
        Ok(if self.taken > self.from {
            self.level
        } else {
            Vector2::zeros()
        })
    }
    fn diagnostics(&self) -> Diagnostics<2> {
        Diagnostics::default()
    }
}

/// Records what the plant received and what the controller saw.
#[derive(Default)]
struct Applied {
    applied: Vec<Vector2<f64>>,
    saturated: Vec<bool>,
    measured: Vec<RawSample<2>>,
    truth: Vec<Measurement<2>>,
}

impl Observer<2> for Applied {
    fn observe(&mut self, s: &LoopSample<'_, 2>) {
        self.applied.push(s.actuated.applied);
        self.saturated.push(s.actuated.saturated);
        self.measured.push(*s.measured);
        self.truth.push(*s.truth);
    }
}

fn cfg(steps: usize) -> LoopConfig {
    LoopConfig {
        period: 1e-3,
        steps,
        integrator: IntegratorConfig::Rk4 { substeps: 10 },
        noise: None,
    }
}

fn paper_plant() -> PaperPlant<PlanarTwoLink, Wall<2>, 2> {
    PaperPlant {
        arm: PlanarTwoLink::paper(),
        sea: Sea::paper(),
        env: Wall::paper(),
    }
}

fn q0() -> Vector2<f64> {
    PlanarTwoLink::paper()
        .inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)
        .unwrap()
}

/// Runs a step command from sample `from` through `settings`, recording every sample.
fn run_step<P: LoopPlant<2>>(
    plant: &P,
    settings: &RigSettings<2>,
    from: usize,
    level: Vector2<f64>,
    steps: usize,
) -> Applied {
    let mut seen = Applied::default();
    let mut controller = StepCommand {
        from,
        level,
        taken: 0,
    };
    let rig = Rig::new(settings, 1e-3).unwrap();
    let outcome = run_on(
        plant,
        &mut controller,
        &HarmonicTrajectory::paper(),
        &q0(),
        &cfg(steps),
        rig,
        &mut seen,
        &|_| {},
    )
    .unwrap();
    assert!(outcome.error.is_none(), "{:?}", outcome.error);
    seen
}

#[test]
fn delay_is_exactly_k_periods_in_the_loop() {
    let level = Vector2::new(3.0, -2.0);
    for d in [0, 1, 2, 5] {
        let settings = RigSettings {
            delay: d,
            ..RigSettings::exact()
        };
        let seen = run_step(&paper_plant(), &settings, 10, level, 30);
        for (k, u) in seen.applied.iter().enumerate() {
            let expected = if k >= 10 + d { level } else { Vector2::zeros() };
            assert_eq!(*u, expected, "delay {d}, sample {k}");
        }
    }
}

#[test]
fn plant_receives_the_saturated_slew_limited_command() {
    let limit = Vector2::new(350.0, 250.0);
    let slew = Vector2::new(50e3, 20e3);
    let settings = RigSettings {
        actuator: ActuatorLimits { limit, slew },
        ..RigSettings::exact()
    };
    let plant = paper_plant();
    let steps = 60;
    let seen = run_step(&plant, &settings, 5, Vector2::new(1e4, -1e4), steps);
    let mut last: Vector2<f64> = Vector2::zeros();
    for (k, u) in seen.applied.iter().enumerate() {
        for i in 0..2 {
            assert!(u[i].abs() <= limit[i], "sample {k}: {u:?} beyond the limit");
            assert!(
                (u[i] - last[i]).abs() <= slew[i] * 1e-3 * (1.0 + 1e-12),
                "sample {k}: {u:?} from {last:?} slews faster than allowed"
            );
        }
        last = *u;
    }
    // The ramp: 50 N and 20 N per period from sample 5 until each axis saturates.
    assert_eq!(seen.applied[5], Vector2::new(50.0, -20.0));
    assert_eq!(seen.applied[11], Vector2::new(350.0, -140.0));
    assert_eq!(seen.applied[40], Vector2::new(350.0, -250.0));
    assert!(seen.saturated[40] && !seen.saturated[5]);
    // The plant integrates exactly what it received: the open-loop plant under the recorded
    // inputs passes through the same states.
    let rows = seen
        .applied
        .iter()
        .enumerate()
        .map(|(k, u)| CommandRow {
            t: k as f64 * 1e-3,
            u: *u,
        })
        .chain(std::iter::once(CommandRow {
            t: steps as f64 * 1e-3,
            u: Vector2::zeros(),
        }))
        .collect();
    let history = CommandHistory::new(rows).unwrap();
    let y0 = plant.at_rest(&q0(), None);
    let open = simulate(
        &plant,
        &y0,
        &history,
        &Solver::Rk4(Rk4::new(1e-4).unwrap()),
        None,
    )
    .unwrap();
    for (k, m) in seen.truth.iter().enumerate() {
        assert_eq!(*m, plant.measure(&open.samples[k].state), "sample {k}");
    }
}

#[test]
fn task_position_is_the_kinematics_of_the_quantised_joint_angles() {
    let settings = RigSettings {
        joints: Encoder::rotary(1 << 10, 0.0),
        ..RigSettings::exact()
    };
    let plant = RigidPlant {
        arm: PlanarTwoLink::paper(),
        env: FreeSpace,
    };
    let seen = run_step(&plant, &settings, 0, Vector2::zeros(), 50);
    let delta = std::f64::consts::TAU / 1024.0;
    let arm = PlanarTwoLink::paper();
    for (m, truth) in seen.measured.iter().zip(&seen.truth) {
        let q = arm.inverse(&truth.x, Elbow::Positive).unwrap();
        let measured_q = q.map(|v| delta * (v / delta).round());
        let x = sea_dynamics::Kinematics::forward(&arm, &measured_q);
        assert!((m.position - x).amax() < 1e-12, "{} vs {}", m.position, x);
        assert_ne!(m.position, truth.x);
    }
}

/// A rig without tachometers hands the controller positions only: no velocity, link or
/// actuator, and the actuator position in whole counts of its encoder.
#[test]
fn an_estimating_rig_samples_positions_only() {
    let settings = RigSettings {
        joints: Encoder::rotary(1 << 17, 0.0),
        motors: Encoder {
            count: 1e-6,
            noise: 0.0,
        },
        velocities: Velocities::Estimated,
        ..RigSettings::exact()
    };
    let seen = run_step(&paper_plant(), &settings, 0, Vector2::zeros(), 200);
    for s in &seen.measured {
        assert_eq!(s.velocity, None);
        let a = s.actuator.unwrap();
        assert_eq!(a.velocity, None);
        let counts = a.position / 1e-6;
        assert!((counts - counts.map(f64::round)).amax() < 1e-6);
    }
    let measured = RigSettings {
        velocities: Velocities::Measured { noise: 0.0 },
        ..settings
    };
    let seen = run_step(&paper_plant(), &measured, 0, Vector2::zeros(), 10);
    assert!(seen.measured.iter().all(|s| s.velocity.is_some()));
}

/// The paper scenario on `preset` for `duration` s.
fn scenario_on(preset: Preset, duration: f64) -> Scenario {
    let mut s = Scenario::paper();
    s.set_duration(duration).unwrap();
    s.set_sensors(preset);
    s
}

/// The noise seed reaches the trace. The matched stage gates the force to zero in free space,
/// where the first 0.5 s is run, so the gate is off here: the force sensor's noise (the seeded
/// part of the rig) then drives the law.
#[test]
fn same_seed_same_bytes_other_seed_other_bytes() {
    let v = Variant::from_name("model-consistent-sea").unwrap();
    let csv = |s: &Scenario| {
        let run = s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
        let mut bytes = Vec::new();
        run.trace.write_csv(&mut bytes).unwrap();
        bytes
    };
    let mut lab = scenario_on(Preset::Harsh, 0.5);
    lab.config.estimation = Some(toml::toml! { gate_force = false });
    let first = csv(&lab);
    assert_eq!(first, csv(&lab));
    let mut other = lab.clone();
    other.config.sensors = Some(SensorsConfig {
        seed: Some(2),
        ..SensorsConfig::preset(Preset::Harsh)
    });
    assert_ne!(first, csv(&other));
    assert_ne!(first, csv(&scenario_on(Preset::Exact, 0.5)));
}

#[test]
fn presets_resolve_and_fields_override() {
    let lab = SensorsConfig::preset(Preset::Lab).values();
    assert_eq!(lab.link_counts_per_rev, 1 << 17);
    assert_eq!(lab.delay, 1);
    let table: SensorsConfig =
        toml::from_str("preset = \"harsh\"\ndelay = 0\nforce_bias = 0.0").unwrap();
    let harsh = table.values();
    assert_eq!(
        (harsh.delay, harsh.force_bias, harsh.force_noise),
        (0, 0.0, 0.3)
    );
    assert!(toml::from_str::<SensorsConfig>("preset = \"lab\"\nfoo = 1").is_err());
    let bad = Scenario::from_toml(
        &sea_sim::scenario::PAPER_TOML
            .replace("preset = \"exact\"", "preset = \"lab\"\nforce_noise = -1.0"),
        "test",
    )
    .unwrap_err()
    .to_string();
    assert!(
        bad.contains("sensors") && bad.contains("force_noise"),
        "{bad}"
    );
}

/// Told its actuator's limits (`tell_controller`), the controller keeps its command within
/// them: the rig's actuator, fed the same commands a period later, never clips or slows one.
/// Untold, the law on the SEA plant asks beyond both within the first second on `lab`.
#[test]
fn a_controller_told_the_limits_keeps_the_actuator_within_them() {
    let v = Variant::from_name("model-consistent-sea").unwrap();
    let actuator = |tell: bool| {
        let mut s = scenario_on(Preset::Lab, 1.0);
        s.config.sensors = Some(SensorsConfig {
            tell_controller: Some(tell),
            ..SensorsConfig::preset(Preset::Lab)
        });
        let run = s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
        run.summary.actuator.unwrap()
    };
    let untold = actuator(false);
    assert!(
        untold.saturated_s > 0.0 && untold.slew_limited_s > 0.0,
        "{untold:?}"
    );
    let told = actuator(true);
    assert_eq!(
        (told.saturated_s, told.slew_limited_s),
        (0.0, 0.0),
        "{told:?}"
    );
    assert!(told.applied_max <= 350.0, "{told:?}");
}

/// A scenario's `[estimation]` takes the filtered force source by its serde name; its checks
/// reach the user as an error naming the key.
#[test]
fn the_filtered_force_source_is_a_scenario_key() {
    let v = Variant::from_name("model-consistent-sea").unwrap();
    let mut s = scenario_on(Preset::Lab, 0.05);
    s.config.estimation = Some(toml::toml! {
        force = { kind = "filtered", bandwidth = 150.0, damping = 0.7, rate_time_constant = 0.2 }
    });
    s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
    s.config.estimation = Some(toml::toml! {
        force = { kind = "filtered", bandwidth = 150.0, damping = 0.0, rate_time_constant = 0.2 }
    });
    let err = s
        .run_variant(v, &PlantMismatch::NOMINAL, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(err.contains("force.damping"), "{err}");
}

/// A scenario's `[estimation]` takes the model observer for the link (`kind = "model"`) for the
/// model law on both SEA plants, and refuses it, naming the key, where there is no model (the
/// network, the gravity-only baseline) or no spring to read (the rigid robot).
#[test]
fn the_model_observer_is_a_scenario_key_for_the_model_law_on_seas() {
    let mut s = scenario_on(Preset::Lab, 0.05);
    s.config.estimation = Some(toml::toml! {
        velocities = { kind = "model", bandwidth = 100.0 }
        actuator_velocities = { kind = "observed", bandwidth = 3000.0 }
    });
    for name in ["model-consistent-sea", "model-consistent-joint-sea"] {
        let v = Variant::from_name(name).unwrap();
        let run = s.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}).unwrap();
        assert!(
            run.summary.error.is_none(),
            "{name}: {:?}",
            run.summary.error
        );
    }
    for name in ["nn-consistent-sea", "model-consistent-rigid"] {
        let v = Variant::from_name(name).unwrap();
        let err = s
            .run_variant(v, &PlantMismatch::NOMINAL, &|_| {})
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("estimation.velocities") && err.contains(name),
            "{name}: {err}"
        );
    }
    // The gravity-only baseline is not handed the model through the observer.
    s.config.model.terms = impedance_ctrl::ModelTerms::Gravity;
    let v = Variant::from_name("model-consistent-sea").unwrap();
    let err = s
        .run_variant(v, &PlantMismatch::NOMINAL, &|_| {})
        .unwrap_err()
        .to_string();
    assert!(err.contains("estimation.velocities"), "{err}");
}
