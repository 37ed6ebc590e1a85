//! The whole control step, `ImpedanceController::step`, for the model-based and the NN law on
//! the paper's SEA plant and on the rigid arm, beside the network's own predict-and-adapt
//! step (the fused `RbfNet::predict_adapt` with the law's adaptation law, signals and
//! weights) measured in the same run: the NN law's step should cost at most 1.3× its network.
//! The NN compensation as the controller stages it (`estimate_staged`, then `adapt` at
//! commit) is timed alone too, so the step splits into the network's share and the rest of the law.
//! Ids: `controller_step/{model,nn}_{sea,rigid}`, `controller_step/network_predict_adapt`,
//! `controller_step/nn_staged_compensation`.
//!
//! Criterion times one benchmark after another, so on a shared host a ratio of two of them
//! also measures how the load changed in between. After criterion, [`paired`] times each NN
//! benchmark against the network's step interleaved (short rounds of each, alternating), and
//! gives the ratio of every round pair: the ratio `cargo xtask bench` reports first. It
//! writes JSON to the file named by `BENCH_PAIRED_OUT` (stdout if unset).
//!
//! Run: `cargo bench -p benches --bench controller_step`.
use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion};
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

/// One benchmark's call: a step per call, cycling through samples it owns.
type Call = Box<dyn FnMut()>;

/// `controller.step` at each of `samples` in turn.
fn controller_call<L: LinkCompensation<2> + 'static>(
    mut controller: ImpedanceController<L, 2>,
    samples: Vec<(Measurement<2>, Reference<2>)>,
) -> Call {
    let mut k = 0;
    Box::new(move || {
        let (m, r) = &samples[k % samples.len()];
        k += 1;
        black_box(
            controller
                .step(black_box(m), black_box(r), DT)
                .expect("a valid sample"),
        );
    })
}

/// The benchmarks of this program, by id within the group `controller_step`.
fn calls() -> Vec<(&'static str, Call)> {
    let task = TaskSpace::new(PlanarTwoLink::paper(), Elbow::Positive);
    let nn = || ControllerSpec::default().network::<2, 9>().expect("valid");
    let mut calls: Vec<(&'static str, Call)> = Vec::new();
    for (model, network, kind, sea) in [
        ("model_sea", "nn_sea", PlantKind::TaskSea, true),
        ("model_rigid", "nn_rigid", PlantKind::Rigid, false),
    ] {
        let law = table(sea).validate::<2>().expect("valid");
        let controller = ImpedanceController::new(law, ModelCompensation::new(task));
        calls.push((model, controller_call(controller, samples(kind))));
        let controller = ImpedanceController::new(law, nn());
        calls.push((network, controller_call(controller, samples(kind))));
    }
    let inputs = network_inputs(&nn());
    calls.push((NETWORK, network_step(&nn(), inputs.clone())));
    calls.push((STAGED, staged_compensation(nn(), inputs)));
    calls
}

/// The network's own step, the reference of every ratio.
const NETWORK: &str = "network_predict_adapt";
/// The NN compensation as the controller stages it.
const STAGED: &str = "nn_staged_compensation";

fn controller_step(c: &mut Criterion, calls: &mut [(&'static str, Call)]) {
    let mut group: BenchmarkGroup<'_, WallTime> = c.benchmark_group("controller_step");
    for (id, call) in calls.iter_mut() {
        group.bench_function(*id, |b| b.iter(&mut *call));
    }
    group.finish();
}

/// Calls per round and rounds of [`paired`].
const CALLS_PER_ROUND: u32 = 1000;
const ROUNDS: usize = 301;

/// Each NN benchmark against the network's step, interleaved: [`ROUNDS`] rounds of
/// [`CALLS_PER_ROUND`] calls of each (which goes first alternates by round), after one round
/// of warm-up. Per pair, the median over rounds of the round's time ratio, and the ratio of
/// the two fastest rounds; as JSON.
fn paired(calls: &mut [(&'static str, Call)]) -> String {
    let time = |call: &mut Call| {
        let start = Instant::now();
        for _ in 0..CALLS_PER_ROUND {
            call();
        }
        start.elapsed().as_secs_f64() * 1e9 / f64::from(CALLS_PER_ROUND)
    };
    let at = calls
        .iter()
        .position(|(id, _)| *id == NETWORK)
        .expect("the network's step is a benchmark");
    let (network, others) = {
        let (network, rest) = calls.split_at_mut(at);
        let (n, after) = rest.split_first_mut().expect("at < len");
        (&mut n.1, network.iter_mut().chain(after))
    };
    let mut json = String::from("[");
    for (id, call) in others.filter(|(id, _)| id.starts_with("nn_")) {
        let (mut ratios, mut fastest) = (Vec::with_capacity(ROUNDS), [f64::INFINITY; 2]);
        let _ = (time(call), time(network));
        for round in 0..ROUNDS {
            let (a, b) = if round % 2 == 0 {
                let a = time(call);
                (a, time(network))
            } else {
                let b = time(network);
                (time(call), b)
            };
            ratios.push(a / b);
            fastest = [fastest[0].min(a), fastest[1].min(b)];
        }
        ratios.sort_by(f64::total_cmp);
        if json.len() > 1 {
            json.push(',');
        }
        write!(
            json,
            "{{\"id\":\"controller_step/{id}\",\"over\":\"controller_step/{NETWORK}\",\
             \"rounds\":{ROUNDS},\"calls_per_round\":{CALLS_PER_ROUND},\
             \"median_ratio\":{},\"fastest_ns\":{},\"over_fastest_ns\":{}}}",
            ratios[ROUNDS / 2],
            fastest[0],
            fastest[1]
        )
        .expect("writing to a String");
    }
    json.push(']');
    json
}

fn main() {
    let mut calls = calls();
    let mut c = Criterion::default().configure_from_args();
    controller_step(&mut c, &mut calls);
    c.final_summary();
    let json = paired(&mut calls);
    match std::env::var_os("BENCH_PAIRED_OUT") {
        Some(path) => std::fs::write(path, json).expect("BENCH_PAIRED_OUT is writable"),
        None => println!("{json}"),
    }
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
fn network_step(nn: &NnCompensation<2, 9>, inputs: Vec<NetworkInput>) -> Call {
    let (net, law) = (nn.net().clone(), nn.adapt_law().clone());
    let mut weights = nn.weights().clone();
    let mut phi = net.basis_buffer();
    let mut out = vec![0.0; weights.outputs()];
    let mut signals = vec![0.0; weights.outputs()];
    let mut k = 0;
    Box::new(move || {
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
    })
}

/// The NN compensation as the controller stages it: `estimate_staged` (the prediction and
/// the update into the scratch's shadow weights in one pass, the weights unchanged), then
/// `adapt` with the same signal as [`network_step`] (what the commit stage does: the shadow
/// swapped in).
fn staged_compensation(mut nn: NnCompensation<2, 9>, inputs: Vec<NetworkInput>) -> Call {
    let mut scratch = nn.scratch();
    let mut k = 0;
    Box::new(move || {
        let (input, _, s) = &inputs[k % inputs.len()];
        k += 1;
        let adaptation = Adaptation { signal: *s, dt: DT };
        let estimate = nn
            .estimate_staged(black_box(input), &adaptation, &mut scratch)
            .expect("valid");
        nn.adapt(&adaptation, &mut scratch).expect("valid");
        black_box(estimate.h);
    })
}
