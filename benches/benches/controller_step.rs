//! The whole control step, `ImpedanceController::step`, for the model-based and the NN law on
//! the paper's SEA plant and on the rigid arm, beside the network's own predict-and-adapt
//! step (the fused `RbfNet::predict_adapt` with the law's adaptation law, signals and
//! weights) measured in the same run: the NN law's step should cost at most 1.3× its network.
//! The NN compensation as the controller stages it (`estimate_staged`, then `adapt` at
//! commit) is timed alone too, so the step splits into the network's share and the rest of the law.
//! Ids: `controller_step/{model,nn}_{sea,rigid}`, `controller_step/network_predict_adapt`,
//! `controller_step/nn_staged_compensation`.
//!
//! After criterion, [`paired`] times each NN benchmark against the network's step interleaved
//! ([`benches::paired`]: criterion's ratios also measure how the load changed between two
//! benchmarks, the round ratios do not), the ratio `cargo xtask bench` reports first, as JSON
//! to the file named by `BENCH_PAIRED_OUT` (stdout if unset).
//!
//! Run: `cargo bench -p benches --bench controller_step`.
use std::hint::black_box;

use benches::paired::{self, Call, Paired};
use benches::paper_step::{DT, NetworkSample, NetworkStep, network_samples, samples, table};
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion};
use impedance_ctrl::{
    Adaptation, ControllerSpec, ImpedanceController, LinkCompensation, Measurement,
    ModelCompensation, NnCompensation, PlantKind, Reference,
};
use sea_dynamics::{Elbow, PlanarTwoLink, TaskSpace};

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
        calls.push((
            model,
            controller_call(controller, samples(kind).expect("inside the workspace")),
        ));
        let controller = ImpedanceController::new(law, nn());
        calls.push((
            network,
            controller_call(controller, samples(kind).expect("inside the workspace")),
        ));
    }
    let inputs = network_samples(&nn()).expect("inside the workspace");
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

/// Each NN benchmark against the network's step, interleaved ([`Paired::time`]).
fn paired(calls: &mut [(&'static str, Call)]) -> Vec<Paired> {
    let at = calls
        .iter()
        .position(|(id, _)| *id == NETWORK)
        .expect("the network's step is a benchmark");
    let (network, others) = {
        let (network, rest) = calls.split_at_mut(at);
        let (n, after) = rest.split_first_mut().expect("at < len");
        (&mut n.1, network.iter_mut().chain(after))
    };
    others
        .filter(|(id, _)| id.starts_with("nn_"))
        .map(|(id, call)| {
            Paired::time(
                &format!("controller_step/{id}"),
                call,
                &format!("controller_step/{NETWORK}"),
                network,
                ROUNDS,
                CALLS_PER_ROUND,
            )
        })
        .collect()
}

fn main() {
    let mut calls = calls();
    let mut c = Criterion::default().configure_from_args();
    controller_step(&mut c, &mut calls);
    c.final_summary();
    paired::write(&paired(&mut calls));
}

/// The network alone, stepped as the law steps it ([`NetworkStep`]).
fn network_step(nn: &NnCompensation<2, 9>, inputs: Vec<NetworkSample>) -> Call {
    let mut network = NetworkStep::new(nn);
    let mut k = 0;
    Box::new(move || {
        let sample = &inputs[k % inputs.len()];
        k += 1;
        black_box(network.step(black_box(sample), DT).expect("valid"));
    })
}

/// The NN compensation as the controller stages it: `estimate_staged` (the prediction and
/// the update into the scratch's shadow weights in one pass, the weights unchanged), then
/// `adapt` with the same signal as [`network_step`] (what the commit stage does: the shadow
/// swapped in).
fn staged_compensation(mut nn: NnCompensation<2, 9>, inputs: Vec<NetworkSample>) -> Call {
    let mut scratch = nn.scratch();
    let mut k = 0;
    Box::new(move || {
        let sample = &inputs[k % inputs.len()];
        k += 1;
        let adaptation = Adaptation {
            signal: sample.s,
            dt: DT,
        };
        let estimate = nn
            .estimate_staged(black_box(&sample.input), &adaptation, &mut scratch)
            .expect("valid");
        nn.adapt(&adaptation, &mut scratch).expect("valid");
        black_box(estimate.h);
    })
}
