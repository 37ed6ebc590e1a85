//! The paper's NN law stepped on a fixed set of samples, for counting what one control step
//! costs: under `valgrind --tool=callgrind`, the instructions of a step are the run's total
//! over its steps (repeatable where timings on a shared host are not). `nn-sea` and
//! `nn-rigid` step `ImpedanceController::step` (the paper scenario's consistent NN law on
//! the SEA plant or the rigid arm); `network` steps the network alone, as the law steps it
//! (the basis and the fused `RbfNet::predict_adapt` of the stacked `M̂, Ĉ, Ĝ` rows with the
//! signals of update (17)).
//!
//! `cargo run --release -p impedance-ctrl --example nn_steps -- nn-sea 20000`

use std::hint::black_box;

use impedance_ctrl::{
    ActuatorConfig, ControllerConfig, ControllerSpec, ImpedanceController, Measurement, PlantKind,
    Reference,
};
use nalgebra::Vector2;
use rbfnn::BlockStep;
use sea_dynamics::{Elbow, Environment, InverseKinematics, PlanarTwoLink, Wall};

const DT: f64 = 1e-3;

/// 64 samples along the paper's trajectory (the arm a little off it, the actuators a little
/// off the arm, touching the wall in part) and their references.
fn samples(
    kind: PlantKind,
) -> Result<Vec<(Measurement<2>, Reference<2>)>, Box<dyn std::error::Error>> {
    let (arm, wall) = (PlanarTwoLink::paper(), Wall::paper());
    (0..64)
        .map(|k| {
            let t = 2.0 + f64::from(k) * 0.05;
            let x_d = Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin() + 0.05);
            let q = arm.inverse(&(x_d * 0.98), Elbow::Positive)?;
            let q_dot = Vector2::new(0.3 * t.cos(), -0.2 * t.sin());
            let theta = x_d * 0.98 + Vector2::new(0.01 * t.sin(), 0.02 * t.cos());
            let m = kind.measure(&arm, &q, &q_dot, Some((theta, q_dot)), |x, x_dot| {
                wall.contact(x, x_dot).force
            });
            let r = Reference {
                q: x_d,
                qd: Vector2::new(0.1 * t.cos() - t.sin(), 0.2 * (0.2 * t).cos()),
                qdd: Vector2::new(-0.1 * t.sin() - t.cos(), -0.04 * (0.2 * t).sin()),
            };
            Ok((m, r))
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let what = args.next().unwrap_or_else(|| "nn-sea".into());
    let steps: usize = args.next().map_or(Ok(20_000), |s| s.parse())?;
    let spec = ControllerSpec::default();
    let nn = spec.network::<2, 9>()?;
    let (kind, sea) = match what.as_str() {
        "nn-sea" | "network" => (PlantKind::TaskSea, true),
        "nn-rigid" => (PlantKind::Rigid, false),
        other => return Err(format!("unknown run {other:?}: nn-sea, nn-rigid or network").into()),
    };
    let samples = samples(kind)?;
    if what == "network" {
        let (net, law) = (nn.net(), nn.adapt_law());
        let mut weights = nn.weights().clone();
        let mut phi = net.basis_buffer();
        let (mut out, mut signals) = ([0.0; 10], [0.0; 10]);
        for k in 0..steps {
            let (m, r) = &samples[k % samples.len()];
            let input = impedance_ctrl::CompensationInput {
                q: m.x,
                q_dot: m.x_dot,
                a: r.qd,
                a_dot: r.qdd,
            };
            let s = m.x_dot - r.qd;
            for (row, v) in signals.iter_mut().enumerate() {
                *v = match row {
                    0..4 => s[row / 2] * input.a_dot[row % 2],
                    4..8 => s[(row - 4) / 2] * input.a[row % 2],
                    _ => s[row - 8],
                };
            }
            net.predict_adapt(
                black_box(&nn.network_input(&input)),
                DT,
                &mut phi,
                &mut [BlockStep {
                    block: &mut weights,
                    law,
                    signals: &signals,
                    out: &mut out,
                }],
            )?;
            black_box(&out);
        }
        println!("network: {steps} steps, ‖W‖ = {:.6e}", weights.norm());
        return Ok(());
    }
    let mut table = ControllerConfig::default();
    if !sea {
        table.actuator = ActuatorConfig::Rigid;
    }
    let mut controller = ImpedanceController::new(table.validate::<2>()?, nn);
    let mut last = Vector2::zeros();
    for k in 0..steps {
        let (m, r) = &samples[k % samples.len()];
        last = controller.step(black_box(m), black_box(r), DT)?;
    }
    println!("{what}: {steps} steps, last command {last:?}");
    Ok(())
}
