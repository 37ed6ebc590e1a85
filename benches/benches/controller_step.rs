//! The whole control step, `ImpedanceController::step`, for the model-based and the NN law on
//! the paper's SEA plant and on the rigid arm, beside the network's own predict-and-adapt
//! step (the fused `RbfNet::predict_adapt` with the law's adaptation law, signals and
//! weights) measured in the same run: the NN law's step should cost at most 1.3× its network.
//! The NN compensation as the controller stages it (`estimate`, then `adapt` at commit) is
//! timed alone too, so the step splits into the network's share and the rest of the law.
//! Ids: `controller_step/{model,nn}_{sea,rigid}`, `controller_step/network_predict_adapt`,
//! `controller_step/nn_staged_compensation`.
//!
//! Run: `cargo bench -p benches --bench controller_step`.
#![allow(
    missing_docs,
    reason = "criterion_group! expands to an undocumented function"
)]

use std::hint::black_box;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};
use impedance_ctrl::{
    ActuatorConfig, Adaptation, CompensationInput, ControllerConfig, ControllerSpec,
    ImpedanceController, LinkCompensation, Measurement, ModelCompensation, NnCompensation,
    PlantKind, Reference,
};
use nalgebra::Vector2;
use rbfnn::BlockStep;
use sea_dynamics::{Elbow, Environment, InverseKinematics, PlanarTwoLink, TaskSpace, Wall};

const DT: f64 = 1e-3;

/// 64 samples along the paper's trajectory (the arm a little off it, the actuators a little
/// off the arm, touching the wall in part), and their references, cycled through by the timed
/// loops.
fn samples(kind: PlantKind) -> Vec<(Measurement<2>, Reference<2>)> {
    let (arm, wall) = (PlanarTwoLink::paper(), Wall::paper());
    (0..64)
        .map(|k| {
            let t = 2.0 + f64::from(k) * 0.05;
            let x_d = Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin() + 0.05);
            let x = x_d * 0.98;
            let q = arm
                .inverse(&x, Elbow::Positive)
                .expect("inside the workspace");
            let q_dot = Vector2::new(0.3 * t.cos(), -0.2 * t.sin());
            // The task-level SEA's ϑ is a task point, the joint SEAs' a set of motor angles.
            let offset = Vector2::new(0.01 * t.sin(), 0.02 * t.cos());
            let theta = if kind == PlantKind::JointSea { q } else { x } + offset;
            let m = kind.measure(&arm, &q, &q_dot, Some((theta, q_dot)), |x, x_dot| {
                wall.contact(x, x_dot).force
            });
            let r = Reference {
                q: x_d,
                qd: Vector2::new(0.1 * t.cos() - t.sin(), 0.2 * (0.2 * t).cos()),
                qdd: Vector2::new(-0.1 * t.sin() - t.cos(), -0.04 * (0.2 * t).sin()),
            };
            (m, r)
        })
        .collect()
}

/// The paper scenario's controller table (the consistent form) on the SEA or the rigid arm.
fn table(sea: bool) -> ControllerConfig {
    let mut c = ControllerConfig::default();
    if !sea {
        c.actuator = ActuatorConfig::Rigid;
    }
    c
}

fn bench_controller<L: LinkCompensation<2>>(
    group: &mut BenchmarkGroup<'_, WallTime>,
    name: &str,
    mut controller: ImpedanceController<L, 2>,
    samples: &[(Measurement<2>, Reference<2>)],
) {
    let mut k = 0;
    group.bench_function(name, |b| {
        b.iter(|| {
            let (m, r) = &samples[k % samples.len()];
            k += 1;
            black_box(
                controller
                    .step(black_box(m), black_box(r), DT)
                    .expect("a valid sample"),
            )
        });
    });
}

fn controller_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("controller_step");
    let task = TaskSpace::new(PlanarTwoLink::paper(), Elbow::Positive);
    let nn = || ControllerSpec::default().network::<2, 9>().expect("valid");
    for (plant, kind, sea) in [
        ("sea", PlantKind::TaskSea, true),
        ("rigid", PlantKind::Rigid, false),
    ] {
        let law = table(sea).validate::<2>().expect("valid");
        let samples = samples(kind);
        let model = ImpedanceController::new(law, ModelCompensation::new(task));
        bench_controller(&mut group, &format!("model_{plant}"), model, &samples);
        let network = ImpedanceController::new(law, nn());
        bench_controller(&mut group, &format!("nn_{plant}"), network, &samples);
    }
    let inputs = network_inputs(&nn());
    network_step(&mut group, &nn(), &inputs);
    staged_compensation(&mut group, nn(), &inputs);
    group.finish();
}

/// One network sample: the compensation's input, the scaled `Z` and the driving signal
/// `s = ẋ − A`.
type NetworkInput = (CompensationInput<2>, [f64; 9], Vector2<f64>);

/// The compensation inputs of the SEA samples (with `A = ẋ_d`, `Ȧ = ẍ_d`).
fn network_inputs(nn: &NnCompensation<2, 9>) -> Vec<NetworkInput> {
    samples(PlantKind::TaskSea)
        .iter()
        .map(|(m, r)| {
            let input = CompensationInput {
                q: m.x,
                q_dot: m.x_dot,
                a: r.qd,
                a_dot: r.qdd,
            };
            (input, nn.network_input(&input), m.x_dot - r.qd)
        })
        .collect()
}

/// The network alone, stepped as the law steps it: the basis at the scaled `Z`, then one
/// fused pass predicting `ŷ` and adapting the stacked `M̂, Ĉ, Ĝ` rows with `s_i Ȧ_j`,
/// `s_i A_j`, `s_i` (`NnCompensation`'s adaptation law and weights).
fn network_step(
    group: &mut BenchmarkGroup<'_, WallTime>,
    nn: &NnCompensation<2, 9>,
    inputs: &[NetworkInput],
) {
    let (net, law) = (nn.net(), nn.adapt_law().clone());
    let mut weights = nn.weights().clone();
    let mut phi = net.basis_buffer();
    let mut out = vec![0.0; weights.outputs()];
    let mut signals = vec![0.0; weights.outputs()];
    let mut k = 0;
    group.bench_function("network_predict_adapt", |b| {
        b.iter(|| {
            let (input, z, s) = &inputs[k % inputs.len()];
            k += 1;
            for (row, v) in signals.iter_mut().enumerate() {
                *v = match row {
                    0..4 => s[row / 2] * input.a_dot[row % 2],
                    4..8 => s[(row - 4) / 2] * input.a[row % 2],
                    _ => s[row - 8],
                };
            }
            net.predict_adapt(
                black_box(z),
                DT,
                &mut phi,
                &mut [BlockStep {
                    block: &mut weights,
                    law: &law,
                    signals: &signals,
                    out: &mut out,
                }],
            )
            .expect("valid");
            black_box(&out);
        });
    });
}

/// The NN compensation as the controller stages it: `estimate` (changing only the scratch),
/// then `adapt` with the same signal as [`network_step`] (what the commit stage does).
fn staged_compensation(
    group: &mut BenchmarkGroup<'_, WallTime>,
    mut nn: NnCompensation<2, 9>,
    inputs: &[NetworkInput],
) {
    let mut scratch = nn.scratch();
    let mut k = 0;
    group.bench_function("nn_staged_compensation", |b| {
        b.iter(|| {
            let (input, _, s) = &inputs[k % inputs.len()];
            k += 1;
            let estimate = nn.estimate(black_box(input), &mut scratch).expect("valid");
            let adaptation = Adaptation { signal: *s, dt: DT };
            nn.adapt(&adaptation, &mut scratch).expect("valid");
            black_box(estimate.h)
        });
    });
}

criterion_group!(benches, controller_step);
criterion_main!(benches);
