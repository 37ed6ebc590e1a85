//! The staged (out-of-place) step: the same predictions and, bit for bit, the same updated
//! weights as the in-place step, on every kernel, for every gain and discretisation, through
//! the scale's rescalings; the source unchanged; errors that change nothing.

use crate::common::{Rng, paper_grid};
use rbfnn::{
    AdaptLaw, BlockStep, Centres, Discretisation, Gain, Kernel, RbfError, RbfNet, StagedStep,
    WeightBlock, Widths,
};

/// The weights' bit patterns (`PartialEq` of blocks takes `−0` for `0`).
fn bits(block: &WeightBlock) -> Vec<u64> {
    block.iter().map(f64::to_bits).collect()
}

fn values_bits(values: &[f64]) -> Vec<u64> {
    values.iter().map(|v| v.to_bits()).collect()
}

/// Scalar and diagonal gains, both schemes, a mild decay and one that rescales the block's
/// scale every few steps (`d = 1 − Γσ dt = 0.5`), and one with `d ≤ 0` (forward Euler with
/// `Γσ dt ≥ 1`).
fn laws(nodes: usize) -> Vec<AdaptLaw> {
    let mut laws = Vec::new();
    for scheme in [Discretisation::Euler, Discretisation::ExactDecay] {
        laws.push(AdaptLaw::new(Gain::Scalar(100.0), 0.02, scheme).unwrap());
        laws.push(AdaptLaw::new(Gain::Scalar(50.0), 10.0, scheme).unwrap());
        let diagonal = (0..nodes).map(|k| 20.0 + k as f64).collect();
        laws.push(AdaptLaw::new(Gain::Diagonal(diagonal), 0.3, scheme).unwrap());
    }
    laws.push(AdaptLaw::new(Gain::Scalar(100.0), 20.0, Discretisation::Euler).unwrap());
    laws
}

#[test]
fn a_staged_step_equals_the_in_place_step_bit_for_bit_on_every_kernel() {
    let mut rng = Rng(21);
    for nodes in [1usize, 7, 13, 64, 65, 150, 256] {
        let outputs_set = [1usize, 4, 5, 10, 11];
        for law in laws(nodes) {
            for kernel in Kernel::available() {
                for outputs in outputs_set {
                    let what = format!("{:?}, {outputs} x {nodes}, {law:?}", kernel.isa());
                    let w = rng.values(outputs * nodes, -1.0, 1.0);
                    let mut in_place = WeightBlock::from_weights(outputs, nodes, w.clone())
                        .unwrap()
                        .with_kernel(kernel);
                    let mut staged = in_place.clone();
                    // The shadow's values on entry are not read: start it from other weights
                    // on another kernel.
                    let other = rng.values(outputs * nodes, -5.0, 5.0);
                    let mut shadow = WeightBlock::from_weights(outputs, nodes, other).unwrap();
                    for step in 0..40 {
                        let phi = rng.values(nodes, 0.0, 1.0);
                        let signals = rng.values(outputs, -2.0, 2.0);
                        let (mut y_in, mut y_staged) = (vec![0.0; outputs], vec![0.0; outputs]);
                        in_place
                            .predict_adapt(&phi, &signals, &law, 1e-3, &mut y_in)
                            .unwrap();
                        let before = bits(&staged);
                        staged
                            .predict_adapt_into(
                                &phi,
                                &signals,
                                &law,
                                1e-3,
                                &mut y_staged,
                                &mut shadow,
                            )
                            .unwrap();
                        assert_eq!(bits(&staged), before, "{what}, step {step}: source");
                        assert_eq!(values_bits(&y_staged), values_bits(&y_in), "{what}");
                        assert_eq!(bits(&shadow), bits(&in_place), "{what}, step {step}");
                        assert_eq!(shadow.kernel(), kernel, "{what}");
                        core::mem::swap(&mut staged, &mut shadow);
                    }
                    // And the plain update of a copy, for the last step's inputs.
                    let phi = rng.values(nodes, 0.0, 1.0);
                    let signals = rng.values(outputs, -2.0, 2.0);
                    let mut y = vec![0.0; outputs];
                    staged
                        .predict_adapt_into(&phi, &signals, &law, 1e-3, &mut y, &mut shadow)
                        .unwrap();
                    in_place.adapt(&phi, &signals, &law, 1e-3).unwrap();
                    assert_eq!(bits(&shadow), bits(&in_place), "{what}: adapt");
                }
            }
        }
    }
}

/// The network's staged step against its in-place one, blocks sharing laws and not (as in
/// `tests/adapt.rs`): the same predictions and weights, the sources unchanged.
#[test]
fn the_staged_network_step_equals_the_in_place_one_on_every_kernel() {
    let mut rng = Rng(22);
    let paper = RbfNet::new(paper_grid(), Widths::Uniform(2.4)).unwrap();
    let scattered = RbfNet::new(
        Centres::latin_hypercube(150, [(-1.0, 1.0); 9], 5).unwrap(),
        Widths::Uniform(1.5),
    )
    .unwrap();
    for net in [paper, scattered] {
        let nodes = net.nodes();
        let a = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler).unwrap();
        let b = AdaptLaw::new(Gain::Scalar(30.0), 0.5, Discretisation::ExactDecay).unwrap();
        let c = AdaptLaw::new(
            Gain::Diagonal((0..nodes).map(|k| 7.0 + k as f64).collect()),
            0.1,
            Discretisation::ExactDecay,
        )
        .unwrap();
        let laws = [&a, &a, &b, &c, &c];
        for kernel in Kernel::available() {
            let net = net.clone().with_kernel(kernel);
            let mut in_place: Vec<WeightBlock> = (0..laws.len())
                .map(|i| {
                    let w = rng.values((i + 1) * nodes, -1.0, 1.0);
                    WeightBlock::from_weights(i + 1, nodes, w)
                        .unwrap()
                        .with_kernel(kernel)
                })
                .collect();
            let mut staged = in_place.clone();
            let mut shadows: Vec<WeightBlock> = (0..laws.len())
                .map(|i| WeightBlock::zeros(i + 1, nodes))
                .collect();
            for step in 0..5 {
                let z: [f64; 9] = rng.point(-1.0, 1.0);
                let signals: Vec<Vec<f64>> = (0..laws.len())
                    .map(|i| rng.values(i + 1, -1.0, 1.0))
                    .collect();
                let mut outs_in: Vec<Vec<f64>> =
                    (0..laws.len()).map(|i| vec![0.0; i + 1]).collect();
                let mut outs_staged = outs_in.clone();
                let (mut phi_in, mut phi_staged) = (vec![0.0; nodes], vec![0.0; nodes]);
                let mut steps: Vec<BlockStep<'_>> = in_place
                    .iter_mut()
                    .zip(&mut outs_in)
                    .zip(laws.iter().zip(&signals))
                    .map(|((block, out), (law, signals))| BlockStep {
                        block,
                        law,
                        signals,
                        out,
                    })
                    .collect();
                net.predict_adapt(&z, 1e-3, &mut phi_in, &mut steps)
                    .unwrap();
                let before: Vec<Vec<u64>> = staged.iter().map(bits).collect();
                let mut steps: Vec<StagedStep<'_>> = staged
                    .iter()
                    .zip(&mut shadows)
                    .zip(&mut outs_staged)
                    .zip(laws.iter().zip(&signals))
                    .map(|(((from, to), out), (law, signals))| StagedStep {
                        from,
                        to,
                        law,
                        signals,
                        out,
                    })
                    .collect();
                net.predict_adapt_into(&z, 1e-3, &mut phi_staged, &mut steps)
                    .unwrap();
                let what = format!("{:?}, {nodes} nodes, step {step}", kernel.isa());
                assert_eq!(values_bits(&phi_staged), values_bits(&phi_in), "{what}");
                for i in 0..laws.len() {
                    assert_eq!(bits(&staged[i]), before[i], "{what}: source {i}");
                    assert_eq!(bits(&shadows[i]), bits(&in_place[i]), "{what}: block {i}");
                    assert_eq!(
                        values_bits(&outs_staged[i]),
                        values_bits(&outs_in[i]),
                        "{what}: block {i}"
                    );
                }
                for (block, shadow) in staged.iter_mut().zip(&mut shadows) {
                    core::mem::swap(block, shadow);
                }
            }
        }
    }
}

/// The staged step on caller storage (the no-alloc path): borrowed slices, swapped by their
/// references.
#[test]
fn a_staged_step_runs_on_borrowed_storage() {
    let mut rng = Rng(23);
    let (outputs, nodes) = (3, 20);
    let law = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler).unwrap();
    let w = rng.values(outputs * nodes, -1.0, 1.0);
    let (mut a, mut b) = (w.clone(), vec![0.0; outputs * nodes]);
    let mut block = WeightBlock::from_storage(outputs, nodes, &mut a[..]).unwrap();
    let mut shadow = WeightBlock::from_storage(outputs, nodes, &mut b[..]).unwrap();
    let mut reference = WeightBlock::from_weights(outputs, nodes, w).unwrap();
    for _ in 0..3 {
        let phi = rng.values(nodes, 0.0, 1.0);
        let signals = rng.values(outputs, -1.0, 1.0);
        let (mut y, mut y_ref) = ([0.0; 3], [0.0; 3]);
        block
            .predict_adapt_into(&phi, &signals, &law, 1e-3, &mut y, &mut shadow)
            .unwrap();
        reference
            .predict_adapt(&phi, &signals, &law, 1e-3, &mut y_ref)
            .unwrap();
        core::mem::swap(&mut block, &mut shadow);
        assert_eq!(values_bits(&y), values_bits(&y_ref));
        let got: Vec<u64> = block.iter().map(f64::to_bits).collect();
        assert_eq!(got, bits(&reference));
    }
}

#[test]
fn a_refused_staged_step_changes_neither_block() {
    let mut rng = Rng(24);
    let net = RbfNet::new(paper_grid(), Widths::Uniform(2.4)).unwrap();
    let nodes = net.nodes();
    let law = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler).unwrap();
    let block = WeightBlock::from_weights(2, nodes, rng.values(2 * nodes, -1.0, 1.0)).unwrap();
    let phi = rng.values(nodes, 0.0, 1.0);
    let z: [f64; 9] = rng.point(-1.0, 1.0);
    let mut net_phi = vec![0.0; nodes];
    let mut out = [0.0; 2];
    // A shadow of another shape.
    for (outputs, shadow_nodes, what) in [(3, nodes, "shadow outputs"), (2, 8, "shadow nodes")] {
        let mut shadow = WeightBlock::zeros(outputs, shadow_nodes);
        let before = (bits(&block), bits(&shadow));
        let err = block
            .predict_adapt_into(&phi, &[0.1, 0.2], &law, 1e-3, &mut out, &mut shadow)
            .unwrap_err();
        assert!(
            matches!(err, RbfError::LengthMismatch { what: w, .. } if w == what),
            "{err:?}"
        );
        let err = net
            .predict_adapt_into(
                &z,
                1e-3,
                &mut net_phi,
                &mut [StagedStep {
                    from: &block,
                    to: &mut shadow,
                    law: &law,
                    signals: &[0.1, 0.2],
                    out: &mut out,
                }],
            )
            .unwrap_err();
        assert!(
            matches!(err, RbfError::LengthMismatch { what: w, .. } if w == what),
            "{err:?}"
        );
        assert_eq!((bits(&block), bits(&shadow)), before);
    }
    // A non-finite signal.
    let mut shadow = WeightBlock::from_weights(2, nodes, rng.values(2 * nodes, -1.0, 1.0)).unwrap();
    let before = (bits(&block), bits(&shadow));
    let signals = [0.1, f64::NAN];
    let err = block
        .predict_adapt_into(&phi, &signals, &law, 1e-3, &mut out, &mut shadow)
        .unwrap_err();
    assert!(
        matches!(
            err,
            RbfError::NonFinite {
                what: "signals",
                index: 1
            }
        ),
        "{err:?}"
    );
    let err = net
        .predict_adapt_into(
            &z,
            1e-3,
            &mut net_phi,
            &mut [StagedStep {
                from: &block,
                to: &mut shadow,
                law: &law,
                signals: &signals,
                out: &mut out,
            }],
        )
        .unwrap_err();
    assert!(
        matches!(
            err,
            RbfError::NonFinite {
                what: "signals",
                index: 1
            }
        ),
        "{err:?}"
    );
    assert_eq!((bits(&block), bits(&shadow)), before);
}
