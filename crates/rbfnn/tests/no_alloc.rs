//! The paper's network in caller-provided buffers, the storage of builds without `alloc`
//! (this file also runs against `--no-default-features --features libm`): the basis against
//! the textbook formula, the fused step against the textbook recursion, wrong buffer sizes
//! refused by name, and (with `alloc`) the same bits as the heap network.

use crate::common::{Rng, gaussian, within_bound};
use rbfnn::{
    AdaptLaw, BlockStep, Centres, Discretisation, Gain, GridAxis, RbfError, RbfNet, WeightBlock,
    Widths, centres_len, padded_nodes,
};

const NODES: usize = 256;
const OUTPUTS: usize = 10;
const WIDTH: f64 = 2.0;
const GAMMA: f64 = 100.0;
const SIGMA: f64 = 0.02;
const DT: f64 = 1e-3;

fn paper_axes() -> [GridAxis; 9] {
    let mut axes = [GridAxis::new(-1.0, 1.0, 2); 9];
    axes[8] = GridAxis::new(-1.0, 1.0, 1);
    axes
}

fn point(rng: &mut Rng) -> [f64; 9] {
    let mut z = rng.point(-1.5, 1.5);
    z[8] = 1.0;
    z
}

fn euler() -> AdaptLaw {
    AdaptLaw::new(Gain::Scalar(GAMMA), SIGMA, Discretisation::Euler).unwrap()
}

#[test]
fn the_paper_network_in_caller_buffers_follows_the_formula_and_the_textbook_step() {
    // NaN-filled: every value the crate reads must have been written by it.
    let mut coords = vec![f64::NAN; centres_len(9, NODES)];
    let mut neg_q = vec![f64::NAN; padded_nodes(NODES)];
    let centres = Centres::grid_in(paper_axes(), &mut coords[..]).unwrap();
    let net = RbfNet::new_in(centres, Widths::Uniform(WIDTH), &mut neg_q[..]).unwrap();
    assert_eq!(net.nodes(), NODES);
    assert!(net.uses_grid_path());
    assert_eq!(
        net.centres().point(1),
        Some([1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, -1.0, 0.0])
    );

    let mut rng = Rng(11);
    let mut phi = vec![0.0; NODES];
    for _ in 0..50 {
        let z = point(&mut rng);
        net.basis_into(&z, &mut phi).unwrap();
        for (k, &got) in phi.iter().enumerate() {
            let (want, x) = gaussian(&z, &net.centres().point(k).unwrap(), WIDTH);
            // The grid path: D factors and D − 1 products on top of the direct bound.
            assert!(
                within_bound(got, want, x, 9, 17.0),
                "node {k}: {got} vs {want}"
            );
        }
    }

    let mut storage = vec![0.0; OUTPUTS * NODES];
    let mut block = WeightBlock::from_storage(OUTPUTS, NODES, &mut storage[..]).unwrap();
    let law = euler();
    let mut w = vec![0.0; OUTPUTS * NODES];
    let mut out = [0.0; OUTPUTS];
    for _ in 0..300 {
        let z = point(&mut rng);
        let signals: [f64; OUTPUTS] = rng.point(-1.0, 1.0);
        let mut steps = [BlockStep {
            block: &mut block,
            law: &law,
            signals: &signals,
            out: &mut out,
        }];
        net.predict_adapt(&z, DT, &mut phi, &mut steps).unwrap();
        // ŷ_i = w_iᵀφ with the weights before the step, then w ← (1 − γσ dt)·w − γ dt·φ s.
        for (i, row) in w.chunks_exact_mut(NODES).enumerate() {
            let y: f64 = row.iter().zip(&phi).map(|(w, p)| w * p).sum();
            let scale = row.iter().map(|w| w.abs()).sum::<f64>().max(1e-300);
            assert!(
                (out[i] - y).abs() <= 1e-13 * scale,
                "output {i}: {} vs {y}",
                out[i]
            );
            for (w, p) in row.iter_mut().zip(&phi) {
                *w = (1.0 - GAMMA * SIGMA * DT) * *w - GAMMA * DT * p * signals[i];
            }
        }
    }
    for (i, row) in w.chunks_exact(NODES).enumerate() {
        for (k, &want) in row.iter().enumerate() {
            let got = block.weight(i, k).unwrap();
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1e-3),
                "w[{i}][{k}]"
            );
        }
    }
    assert!(block.norm() > 0.0);
}

#[test]
fn buffers_of_the_wrong_length_or_with_non_finite_weights_are_refused_by_name() {
    let short = |what, expected| RbfError::LengthMismatch {
        what,
        expected,
        got: expected - 1,
    };
    let mut coords = vec![0.0; centres_len(9, NODES) - 1];
    assert_eq!(
        Centres::grid_in(paper_axes(), &mut coords[..]).unwrap_err(),
        short("centre storage", 2304)
    );
    coords.push(0.0);
    let centres = Centres::grid_in(paper_axes(), &mut coords[..]).unwrap();
    let mut neg_q = vec![0.0; padded_nodes(NODES) - 1];
    assert_eq!(
        RbfNet::new_in(centres, Widths::Uniform(WIDTH), &mut neg_q[..]).unwrap_err(),
        short("width storage", 256)
    );
    let mut weights = vec![0.0; OUTPUTS * NODES - 1];
    assert_eq!(
        WeightBlock::from_storage(OUTPUTS, NODES, &mut weights[..]).unwrap_err(),
        short("weights", 2560)
    );
    weights.push(f64::INFINITY);
    assert_eq!(
        WeightBlock::from_storage(OUTPUTS, NODES, &mut weights[..]).unwrap_err(),
        RbfError::NonFinite {
            what: "weights",
            index: 2559
        }
    );
    let mut points = vec![0.0; centres_len(2, 2)];
    assert_eq!(
        Centres::from_points_in(&[[0.0, 1.0], [2.0, f64::NAN]], &mut points[..]).unwrap_err(),
        RbfError::NonFinite {
            what: "centre coordinate",
            index: 3
        }
    );
}

#[cfg(feature = "alloc")]
#[test]
fn caller_buffers_give_the_bits_of_the_heap_network_on_every_kernel() {
    let heap = RbfNet::new(Centres::grid(paper_axes()).unwrap(), Widths::Uniform(WIDTH)).unwrap();
    let law = euler();
    for kernel in rbfnn::Kernel::available() {
        let mut coords = vec![0.0; centres_len(9, NODES)];
        let mut neg_q = vec![0.0; padded_nodes(NODES)];
        let centres = Centres::grid_in(paper_axes(), &mut coords[..]).unwrap();
        let a = RbfNet::new_in(centres, Widths::Uniform(WIDTH), &mut neg_q[..])
            .unwrap()
            .with_kernel(kernel);
        let b = heap.clone().with_kernel(kernel);
        let mut storage = vec![0.0; OUTPUTS * NODES];
        let mut wa = WeightBlock::from_storage(OUTPUTS, NODES, &mut storage[..]).unwrap();
        let mut wb = WeightBlock::zeros(OUTPUTS, NODES);
        let (mut pa, mut pb) = (vec![0.0; NODES], b.basis_buffer());
        let (mut ya, mut yb) = ([0.0; OUTPUTS], [0.0; OUTPUTS]);
        let mut rng = Rng(5);
        for _ in 0..100 {
            let z = point(&mut rng);
            let signals: [f64; OUTPUTS] = rng.point(-1.0, 1.0);
            a.predict_adapt(
                &z,
                DT,
                &mut pa,
                &mut [BlockStep {
                    block: &mut wa,
                    law: &law,
                    signals: &signals,
                    out: &mut ya,
                }],
            )
            .unwrap();
            b.predict_adapt(
                &z,
                DT,
                &mut pb,
                &mut [BlockStep {
                    block: &mut wb,
                    law: &law,
                    signals: &signals,
                    out: &mut yb,
                }],
            )
            .unwrap();
            assert_eq!(
                pa.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                pb.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
            );
            assert_eq!(
                ya.map(f64::to_bits),
                yb.map(f64::to_bits),
                "{:?}",
                kernel.isa()
            );
        }
        assert!(wa == wb, "{:?}", kernel.isa());
    }
}
