//! `rbfnn` against the straightforward implementation ([`benches::naive_rbf`]) and the C
//! floor (`benches::floor`), in one run: single-point basis, the paper's full NN step,
//! batch throughput, and the weight pass by rbfnn and by pulp (`benches::pulp_pass`).
//! `cargo xtask bench` reads the ids `floor_step_scattered/<isa>/{rbfnn,c}`,
//! `floor_batch_4096x256_1_core/<isa>/{rbfnn,c}`, `batch_4096x256/rbfnn_into_1_core` and
//! `weight_pass_10x256/{rbfnn,pulp}` by name.
//!
//! After criterion, each rbfnn / C pair is timed again interleaved ([`benches::paired`]), the
//! ratio `cargo xtask bench` reports first, as JSON to the file named by `BENCH_PAIRED_OUT`
//! (stdout if unset).
//!
//! Run: `cargo bench -p benches --bench rbf` (no `target-cpu` flags: the kernel finds the
//! instruction set at run time).

use std::hint::black_box;
use std::rc::Rc;

use benches::naive_rbf::{NaiveBlock, NaiveNet};
use benches::paired::{self, Call, Paired};
use criterion::{BenchmarkId, Criterion, Throughput};
use nalgebra::{DMatrix, DVector};
use rbfnn::{
    AdaptLaw, BasisBuffer, BlockStep, Centres, Discretisation, Gain, GridAxis, RbfNet, WeightBlock,
    Widths,
};

const D: usize = 9;
const L: usize = 256;
const WIDTH: f64 = 2.0;
/// M̂ (2×2), Ĉ (2×2), Ĝ (2): 10 outputs, 2,560 weights.
const OUTPUTS: [usize; 3] = [4, 4, 2];

/// The paper's grid: 2 levels on 8 axes, the 9th a constant bias whose single centre is the
/// box's midpoint 0 (as the NN law places it, `impedance_ctrl::NnCompensation`).
fn paper_grid() -> Centres<D> {
    let mut axes = [GridAxis::new(-1.0, 1.0, 2); D];
    axes[D - 1] = GridAxis::new(-1.0, 1.0, 1);
    Centres::grid(axes).expect("valid grid")
}

/// Arbitrary centres (no structure to exploit), same box.
fn scattered() -> Centres<D> {
    Centres::latin_hypercube(L, [(-1.0, 1.0); D], 7).expect("valid box")
}

fn point(t: f64) -> [f64; D] {
    core::array::from_fn(|a| (0.37 * a as f64 + t).sin() * 0.9)
}

/// 64 precomputed inputs, cycled through by the timed loops (so no `sin` is timed and the
/// branch predictor does not see one input forever).
fn inputs() -> Vec<[f64; D]> {
    (0..64).map(|i| point(f64::from(i) * 0.1)).collect()
}

fn naive_net(centres: &Centres<D>) -> NaiveNet {
    NaiveNet {
        centres: DMatrix::from_fn(centres.len(), D, |k, a| centres.point(k).expect("k < L")[a]),
        width: WIDTH,
    }
}

fn single_point(c: &mut Criterion) {
    let mut group = c.benchmark_group("basis_single_L256_D9");
    let zs = inputs();
    let mut phi = BasisBuffer::zeros(L);
    for (name, centres) in [("scattered", scattered()), ("grid", paper_grid())] {
        let net = RbfNet::new(centres, Widths::Uniform(WIDTH)).expect("valid net");
        group.bench_function(BenchmarkId::new("rbfnn", name), |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % zs.len();
                net.basis_into(black_box(&zs[i]), &mut phi).expect("ok");
            });
        });
    }
    let naive = naive_net(&scattered());
    let zv: Vec<DVector<f64>> = zs.iter().map(|z| DVector::from_column_slice(z)).collect();
    group.bench_function(BenchmarkId::new("naive", "scattered"), |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % zv.len();
            naive.basis(black_box(&zv[i]))
        });
    });
    group.finish();
}

/// The signals of the 10 rows (M̂, Ĉ, Ĝ stacked).
const SIGNALS: [f64; 10] = [0.3, -0.2, 0.1, 0.05, 0.2, 0.1, -0.3, 0.4, 0.5, -0.5];
/// The control period.
const DT: f64 = 1e-3;

/// [`SIGNALS`] cut into consecutive pieces of `rows` values (one per block).
fn signal_parts<const B: usize>(rows: [usize; B]) -> [&'static [f64]; B] {
    let mut start = 0;
    rows.map(|n| {
        start += n;
        &SIGNALS[start - n..start]
    })
}

/// The fused step of `net` over blocks of `rows` rows (10 in all), one `BlockStep` each, at
/// each of [`inputs`] in turn.
fn step_call<const B: usize>(net: Rc<RbfNet<D>>, law: AdaptLaw, rows: [usize; B]) -> Call {
    let mut blocks = rows.map(|n| WeightBlock::zeros(n, L));
    let mut outs = rows.map(|n| vec![0.0; n]);
    let signals = signal_parts(rows);
    let mut phi = net.basis_buffer();
    let zs = inputs();
    let mut i = 0;
    Box::new(move || {
        i = (i + 1) % zs.len();
        let mut parts = blocks
            .each_mut()
            .into_iter()
            .zip(outs.each_mut())
            .zip(signals);
        let mut steps: [BlockStep<'_>; B] = core::array::from_fn(|_| {
            let ((block, out), signals) = parts.next().expect("one part per block");
            BlockStep {
                block,
                law: &law,
                signals,
                out,
            }
        });
        net.predict_adapt(black_box(&zs[i]), DT, &mut phi, &mut steps)
            .expect("ok");
    })
}

/// [`step_call`] as the benchmark `id` of `group`.
fn bench_step<const B: usize>(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    net: &RbfNet<D>,
    law: &AdaptLaw,
    rows: [usize; B],
) {
    let mut call = step_call(Rc::new(net.clone()), law.clone(), rows);
    group.bench_function(id, |b| b.iter(&mut *call));
}

fn nn_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("nn_step_2560_weights");
    let law = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler).expect("valid");
    // The NN law's layout (`impedance_ctrl::NnCompensation`): M̂, Ĉ, Ĝ stacked in one block
    // of 10 rows; and the same weights as three blocks of 4, 4 and 2 rows.
    for (name, centres) in [("scattered", scattered()), ("grid", paper_grid())] {
        let net = RbfNet::new(centres, Widths::Uniform(WIDTH)).expect("valid net");
        bench_step(
            &mut group,
            BenchmarkId::new("rbfnn", name),
            &net,
            &law,
            [10],
        );
        let id = BenchmarkId::new("rbfnn", format!("{name}_three_blocks"));
        bench_step(&mut group, id, &net, &law, OUTPUTS);
    }
    let naive = naive_net(&scattered());
    let mut blocks = OUTPUTS.map(|n| NaiveBlock {
        w: DMatrix::zeros(n, L),
    });
    let sig = signal_parts(OUTPUTS).map(DVector::from_column_slice);
    let zs: Vec<DVector<f64>> = inputs()
        .iter()
        .map(|z| DVector::from_column_slice(z))
        .collect();
    let mut i = 0;
    group.bench_function(BenchmarkId::new("naive", "scattered"), |b| {
        b.iter(|| {
            i = (i + 1) % zs.len();
            let phi = naive.basis(black_box(&zs[i]));
            for (block, s) in blocks.iter_mut().zip(&sig) {
                black_box(block.predict_adapt(&phi, s, 100.0, 0.02, DT));
            }
        });
    });
    group.finish();
}

fn batch(c: &mut Criterion) {
    let mut group = c.benchmark_group("batch_4096x256");
    // Milliseconds per iteration (the naive baseline: tens): criterion's fewest samples.
    group.sample_size(10);
    let rows = 4096;
    group.throughput(Throughput::Elements(rows as u64));
    let points = faer::Mat::from_fn(rows, D, |i, a| point(i as f64 * 0.01)[a]);
    let net = RbfNet::new(scattered(), Widths::Uniform(WIDTH)).expect("valid net");
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    let mut out = faer::Mat::<f64>::zeros(rows, L);
    group.bench_function("rbfnn_into_1_core", |b| {
        b.iter(|| {
            one.install(|| net.basis_batch_into(points.as_ref(), out.as_mut()))
                .expect("ok");
        });
    });
    group.bench_function("rbfnn_1_core", |b| {
        b.iter(|| one.install(|| net.basis_batch(points.as_ref()).expect("ok")));
    });
    let cores = rayon::current_num_threads();
    group.bench_function(format!("rbfnn_into_{cores}_cores"), |b| {
        b.iter(|| {
            net.basis_batch_into(points.as_ref(), out.as_mut())
                .expect("ok")
        });
    });
    let naive = naive_net(&scattered());
    let pts = DMatrix::from_fn(rows, D, |i, a| points[(i, a)]);
    group.bench_function("naive_1_core", |b| {
        b.iter(|| naive.basis_batch(black_box(&pts)))
    });
    group.finish();
}

/// rbfnn and the C floor on one instruction set, for one benchmark group (`floor_<what>`),
/// with the rounds and calls per round of their interleaved timing.
#[cfg_attr(
    not(target_arch = "x86_64"),
    allow(dead_code, reason = "only the x86-64 floor has pairs")
)]
struct FloorPair {
    group: &'static str,
    isa: &'static str,
    rounds: usize,
    calls_per_round: u32,
    rbfnn: Call,
    c: Call,
}

/// rbfnn against the C floor of the same algorithms (`benches::floor`) on every instruction
/// set both have on this CPU, in the same run: the NN step on the direct path (scattered
/// centres, the stacked block of 10 rows) and the batch basis on one core. Ids:
/// `floor_<what>/<isa>/{rbfnn,c}`. The pairs are returned for [`floor_paired`].
#[cfg(target_arch = "x86_64")]
fn floor(c: &mut Criterion) -> Vec<FloorPair> {
    use benches::floor::{Floor, FloorBlock, FloorNet};
    let law = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler).expect("valid");
    let coefficients = (1.0 - 100.0 * 0.02 * DT, 100.0 * DT);
    let floor_net =
        Rc::new(FloorNet::new(&scattered(), &Widths::Uniform(WIDTH)).expect("256 nodes"));
    let zs = Rc::new(inputs());
    let rows = 4096;
    let points: Vec<[f64; D]> = (0..rows).map(|i| point(i as f64 * 0.01)).collect();
    let mat = Rc::new(faer::Mat::from_fn(rows, D, |i, a| points[i][a]));
    let soa: Rc<Vec<f64>> = Rc::new(
        (0..D)
            .flat_map(|a| points.iter().map(move |p| p[a]))
            .collect(),
    );
    let one = Rc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .expect("pool"),
    );
    let mut pairs = Vec::new();
    for fl in Floor::available() {
        let kernel = rbfnn::Kernel::new(fl.isa()).expect("the floor's ISA");
        let net = Rc::new(
            RbfNet::new(scattered(), Widths::Uniform(WIDTH))
                .expect("valid net")
                .with_kernel(kernel),
        );
        let step_c: Call = {
            let (floor_net, zs) = (Rc::clone(&floor_net), Rc::clone(&zs));
            let mut block = FloorBlock::zeros(10, L);
            let mut phi = net.basis_buffer();
            let mut y = [0.0; 10];
            let mut i = 0;
            Box::new(move || {
                i = (i + 1) % zs.len();
                floor_net.step(
                    fl,
                    black_box(&zs[i]),
                    &mut phi,
                    &mut block,
                    &SIGNALS,
                    coefficients,
                    &mut y,
                );
            })
        };
        pairs.push(FloorPair {
            group: "floor_step_scattered",
            isa: fl.name(),
            rounds: 101,
            calls_per_round: 1000,
            rbfnn: step_call(Rc::clone(&net), law.clone(), [10]),
            c: step_c,
        });
        let batch_rbfnn: Call = {
            let (net, mat, one) = (Rc::clone(&net), Rc::clone(&mat), Rc::clone(&one));
            let mut out = faer::Mat::<f64>::zeros(rows, L);
            Box::new(move || {
                let (net, mat) = (&*net, &*mat);
                one.install(|| net.basis_batch_into(mat.as_ref(), out.as_mut()))
                    .expect("ok");
            })
        };
        // On the pool's thread too, as rbfnn's side: the same thread hand-off in both.
        let batch_c: Call = {
            let (floor_net, soa, one) = (Rc::clone(&floor_net), Rc::clone(&soa), Rc::clone(&one));
            let mut c_out = vec![0.0; rows * L];
            Box::new(move || {
                let (floor_net, soa) = (&*floor_net, &*soa);
                one.install(|| floor_net.batch(fl, black_box(soa), rows, &mut c_out));
            })
        };
        pairs.push(FloorPair {
            group: "floor_batch_4096x256_1_core",
            isa: fl.name(),
            rounds: 101,
            calls_per_round: 1,
            rbfnn: batch_rbfnn,
            c: batch_c,
        });
    }
    for pair in &mut pairs {
        let mut group = c.benchmark_group(pair.group);
        if pair.group.starts_with("floor_batch") {
            group.sample_size(10);
            group.throughput(Throughput::Elements(rows as u64));
        }
        group.bench_function(BenchmarkId::new(pair.isa, "rbfnn"), |b| {
            b.iter(&mut *pair.rbfnn);
        });
        group.bench_function(BenchmarkId::new(pair.isa, "c"), |b| b.iter(&mut *pair.c));
        group.finish();
    }
    pairs
}

#[cfg(not(target_arch = "x86_64"))]
fn floor(_: &mut Criterion) -> Vec<FloorPair> {
    Vec::new()
}

/// Each floor pair timed interleaved ([`Paired::time`]): rbfnn over C.
fn floor_paired(pairs: &mut [FloorPair]) -> Vec<Paired> {
    pairs
        .iter_mut()
        .map(|pair| {
            Paired::time(
                &format!("{}/{}/rbfnn", pair.group, pair.isa),
                &mut pair.rbfnn,
                &format!("{}/{}/c", pair.group, pair.isa),
                &mut pair.c,
                pair.rounds,
                pair.calls_per_round,
            )
        })
        .collect()
}

/// The weight pass of the step (10 rows × 256, predict + update) by rbfnn's
/// `WeightBlock::predict_adapt` (which also checks its arguments, a scan of `φ` included)
/// and by the same loop written over pulp's `WithSimd` (`benches::pulp_pass`).
fn pulp_pass(c: &mut Criterion) {
    let mut group = c.benchmark_group("weight_pass_10x256");
    let law = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler).expect("valid");
    let net = RbfNet::new(scattered(), Widths::Uniform(WIDTH)).expect("valid net");
    let mut phi = net.basis_buffer();
    net.basis_into(&point(0.3), &mut phi).expect("ok");
    let mut block = WeightBlock::zeros(10, L);
    let mut y = [0.0; 10];
    group.bench_function("rbfnn", |b| {
        b.iter(|| {
            block
                .predict_adapt(black_box(&phi), &SIGNALS, &law, DT, &mut y)
                .expect("ok");
        });
    });
    let mut rows = BasisBuffer::zeros(10 * L);
    let coef = SIGNALS.map(|s| -0.1 * s);
    group.bench_function("pulp", |b| {
        b.iter(|| {
            benches::pulp_pass::PulpPass {
                rows: &mut rows,
                phi: black_box(&phi),
                coef: &coef,
                y: &mut y,
            }
            .run();
        });
    });
    group.finish();
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    single_point(&mut c);
    nn_step(&mut c);
    batch(&mut c);
    let mut floors = floor(&mut c);
    pulp_pass(&mut c);
    c.final_summary();
    paired::write(&floor_paired(&mut floors));
}
