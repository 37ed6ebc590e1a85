//! The adaptation law: convergence, σ fixed point, discretisations, fused = separate.

use crate::common::{Rng, paper_grid};
use rbfnn::{
    AdaptLaw, BlockStep, Centres, Discretisation, Gain, Isa, Kernel, RbfError, RbfNet, WeightBlock,
    Widths,
};

fn law(gain: f64, sigma: f64, scheme: Discretisation) -> AdaptLaw {
    AdaptLaw::new(Gain::Scalar(gain), sigma, scheme).unwrap()
}

/// ẇ = −Γ φ (ŷ − y) on a realisable target (y = w*ᵀφ): the error over the training points
/// goes to zero with σ = 0.
#[test]
fn gradient_adaptation_drives_a_realisable_error_to_zero() {
    let mut rng = Rng(5);
    let axis = rbfnn::GridAxis::new(-1.0, 1.0, 4);
    let net = RbfNet::new(Centres::grid([axis; 2]).unwrap(), Widths::Uniform(0.4)).unwrap();
    let nodes = net.nodes();
    let target: Vec<f64> = rng.values(2 * nodes, -1.0, 1.0);
    let target = WeightBlock::from_weights(2, nodes, target).unwrap();
    // The centres (so every node is excited) and as many random points.
    let mut points: Vec<[f64; 2]> = (0..nodes).filter_map(|k| net.centres().point(k)).collect();
    points.extend((0..nodes).map(|_| rng.point::<2>(-1.0, 1.0)));
    let mut block = WeightBlock::zeros(2, nodes);
    let law = law(6.0, 0.0, Discretisation::Euler);
    let (mut phi, mut y, mut y_hat) = (vec![0.0; nodes], [0.0; 2], [0.0; 2]);
    let max_error = |block: &WeightBlock, phi: &mut Vec<f64>| {
        let mut worst = 0.0_f64;
        for z in &points {
            let (mut y, mut y_hat) = ([0.0; 2], [0.0; 2]);
            net.basis_into(z, phi).unwrap();
            target.predict_into(phi, &mut y).unwrap();
            block.predict_into(phi, &mut y_hat).unwrap();
            worst = worst
                .max((y[0] - y_hat[0]).abs())
                .max((y[1] - y_hat[1]).abs());
        }
        worst
    };
    let initial = max_error(&block, &mut phi);
    for sweep in 0..20_000 {
        let z = &points[sweep % points.len()];
        net.basis_into(z, &mut phi).unwrap();
        target.predict_into(&phi, &mut y).unwrap();
        block.predict_into(&phi, &mut y_hat).unwrap();
        let s = [y_hat[0] - y[0], y_hat[1] - y[1]];
        block.adapt(&phi, &s, &law, 0.05).unwrap();
    }
    let last = max_error(&block, &mut phi);
    assert!(initial > 0.1, "{initial}");
    assert!(last < 1e-6 * initial, "{initial} -> {last}");
}

/// With constant φ and s, ẇ = −Γ(φ s + σ w) has the fixed point w* = −φ s / σ; both schemes
/// converge to it and stay bounded on the way.
#[test]
fn sigma_modification_bounds_the_weights_at_the_expected_fixed_point() {
    let phi = [0.9, 0.1, 0.4, 0.0, 1.0];
    let s = [2.0, -3.0];
    let sigma = 0.5;
    for scheme in [Discretisation::Euler, Discretisation::ExactDecay] {
        let mut block = WeightBlock::zeros(2, 5);
        let law = law(10.0, sigma, scheme);
        // Every weight moves monotonically from 0 to its fixed point: ‖W‖ ≤ ‖φ‖‖s‖/σ.
        let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
        let bound = norm(&phi) * norm(&s) / sigma;
        for _ in 0..2_000 {
            block.adapt(&phi, &s, &law, 0.01).unwrap();
            assert!(block.norm() <= bound * (1.0 + 1e-12));
        }
        for (i, &si) in s.iter().enumerate() {
            for (k, &p) in phi.iter().enumerate() {
                let want = -p * si / sigma;
                let got = block.weight(i, k).unwrap();
                assert!(
                    (got - want).abs() <= 1e-9 * want.abs().max(1.0),
                    "{scheme:?} w[{i}][{k}] = {got}, want {want}"
                );
            }
        }
    }
}

#[test]
fn one_step_matches_the_closed_forms() {
    let phi = [0.25, 0.5, 1.0];
    let w0 = vec![1.0, -2.0, 0.5];
    let (gamma, sigma, dt, s): (f64, f64, f64, f64) = (3.0, 0.2, 0.1, 0.7);
    for (scheme, decay, step) in [
        (Discretisation::Euler, 1.0 - gamma * sigma * dt, gamma * dt),
        (
            Discretisation::ExactDecay,
            (-gamma * sigma * dt).exp(),
            (1.0 - (-gamma * sigma * dt).exp()) / sigma,
        ),
    ] {
        let mut block = WeightBlock::from_weights(1, 3, w0.clone()).unwrap();
        block
            .adapt(&phi, &[s], &law(gamma, sigma, scheme), dt)
            .unwrap();
        for k in 0..3 {
            let want = decay * w0[k] - step * phi[k] * s;
            approx::assert_relative_eq!(block.weight(0, k).unwrap(), want, max_relative = 1e-14);
        }
    }
    // σ = 0: both schemes are the plain Euler step of ẇ = −Γ φ s.
    for scheme in [Discretisation::Euler, Discretisation::ExactDecay] {
        let mut block = WeightBlock::from_weights(1, 3, w0.clone()).unwrap();
        block
            .adapt(&phi, &[s], &law(gamma, 0.0, scheme), dt)
            .unwrap();
        for k in 0..3 {
            approx::assert_relative_eq!(
                block.weight(0, k).unwrap(),
                w0[k] - gamma * dt * phi[k] * s,
                max_relative = 1e-15
            );
        }
    }
}

#[test]
fn fused_step_equals_predict_then_adapt_on_every_kernel() {
    let mut rng = Rng(6);
    let net = RbfNet::new(paper_grid(), Widths::Uniform(2.0)).unwrap();
    let mut phi = vec![0.0; 256];
    net.basis_into(&rng.point(-1.0, 1.0), &mut phi).unwrap();
    for kernel in Kernel::available() {
        for nodes in [256, 13] {
            let phi = &phi[..nodes];
            let w: Vec<f64> = rng.values(3 * nodes, -1.0, 1.0);
            let law = law(100.0, 0.02, Discretisation::ExactDecay);
            let mut fused = WeightBlock::from_weights(3, nodes, w.clone())
                .unwrap()
                .with_kernel(kernel);
            let mut separate = fused.clone();
            let s = [0.1, -0.2, 0.3];
            let (mut a, mut b) = ([0.0; 3], [0.0; 3]);
            fused.predict_adapt(phi, &s, &law, 1e-3, &mut a).unwrap();
            separate.predict_into(phi, &mut b).unwrap();
            separate.adapt(phi, &s, &law, 1e-3).unwrap();
            assert_eq!(a, b, "{:?}", kernel.isa());
            assert_eq!(fused, separate);
            // The prediction is w·φ of the weights on entry.
            let naive: f64 = w[..nodes].iter().zip(phi).map(|(w, p)| w * p).sum();
            approx::assert_relative_eq!(a[0], naive, max_relative = 1e-12, epsilon = 1e-14);
        }
    }
}

#[test]
fn diagonal_gain_with_equal_entries_equals_scalar_gain() {
    let mut rng = Rng(7);
    let nodes = 150; // more than one coefficient chunk, and a partial vector
    let phi: Vec<f64> = rng.values(nodes, 0.0, 1.0);
    let w: Vec<f64> = rng.values(2 * nodes, -1.0, 1.0);
    for scheme in [Discretisation::Euler, Discretisation::ExactDecay] {
        let scalar = law(5.0, 0.1, scheme);
        let diagonal = AdaptLaw::new(Gain::Diagonal(vec![5.0; nodes]), 0.1, scheme).unwrap();
        let mut a = WeightBlock::from_weights(2, nodes, w.clone()).unwrap();
        let mut b = a.clone();
        let (mut ya, mut yb) = ([0.0; 2], [0.0; 2]);
        a.predict_adapt(&phi, &[0.3, -0.4], &scalar, 0.01, &mut ya)
            .unwrap();
        b.predict_adapt(&phi, &[0.3, -0.4], &diagonal, 0.01, &mut yb)
            .unwrap();
        for (x, y) in a.iter().zip(b.iter()) {
            approx::assert_relative_eq!(x, y, max_relative = 1e-14, epsilon = 1e-16);
        }
        approx::assert_relative_eq!(ya[..], yb[..], max_relative = 1e-13);
    }
}

#[test]
fn a_diagonal_gain_scales_each_node() {
    let phi = [1.0, 1.0];
    let law = AdaptLaw::new(Gain::Diagonal(vec![1.0, 4.0]), 0.0, Discretisation::Euler).unwrap();
    let mut block = WeightBlock::zeros(1, 2);
    block.adapt(&phi, &[1.0], &law, 0.5).unwrap();
    assert_eq!(block.to_vec(), [-0.5, -2.0]);
}

#[test]
fn invalid_laws_steps_and_sizes_are_errors_and_change_nothing() {
    assert!(AdaptLaw::new(Gain::Scalar(0.0), 0.0, Discretisation::Euler).is_err());
    assert!(AdaptLaw::new(Gain::Scalar(1.0), -0.1, Discretisation::Euler).is_err());
    assert!(
        AdaptLaw::new(
            Gain::Diagonal(vec![1.0, f64::NAN]),
            0.0,
            Discretisation::Euler
        )
        .is_err()
    );
    let good = law(1.0, 0.1, Discretisation::Euler);
    let mut block = WeightBlock::from_weights(2, 3, vec![1.0; 6]).unwrap();
    let before = block.clone();
    let phi = [0.5; 3];
    let mut out = [0.0; 2];
    assert_eq!(
        block.adapt(&phi, &[1.0], &good, 0.1).unwrap_err(),
        RbfError::LengthMismatch {
            what: "signals",
            expected: 2,
            got: 1
        }
    );
    assert!(matches!(
        block.adapt(&phi[..2], &[1.0, 1.0], &good, 0.1),
        Err(RbfError::LengthMismatch { what: "phi", .. })
    ));
    assert!(matches!(
        block.adapt(&phi, &[1.0, 1.0], &good, 0.0),
        Err(RbfError::InvalidParameter { what: "dt", .. })
    ));
    assert!(matches!(
        block.adapt(&phi, &[1.0, f64::NAN], &good, 0.1),
        Err(RbfError::NonFinite {
            what: "signals",
            index: 1
        })
    ));
    assert!(matches!(
        block.adapt(&[0.5, f64::INFINITY, 0.5], &[1.0, 1.0], &good, 0.1),
        Err(RbfError::NonFinite {
            what: "phi",
            index: 1
        })
    ));
    let wrong_diag =
        AdaptLaw::new(Gain::Diagonal(vec![1.0; 4]), 0.0, Discretisation::Euler).unwrap();
    assert!(matches!(
        block.adapt(&phi, &[1.0, 1.0], &wrong_diag, 0.1),
        Err(RbfError::LengthMismatch {
            what: "gain diagonal",
            ..
        })
    ));
    let mut tampered = good.clone();
    tampered.sigma = f64::NAN;
    assert!(
        block
            .predict_adapt(&phi, &[1.0, 1.0], &tampered, 0.1, &mut out)
            .is_err()
    );
    assert!(
        block
            .predict_adapt(&phi, &[1.0, 1.0], &good, 0.1, &mut [0.0; 3])
            .is_err()
    );
    assert_eq!(block, before);
}

/// The weight pass runs rows in groups of up to five (AVX-512) or four (other paths) and
/// nodes in blocks of 16, whole vectors and a zero-padded partial one: every group size and
/// tail, on every kernel, against the textbook step (and the scalar kernel), for both gains.
#[test]
fn weight_pass_matches_the_textbook_step_for_every_shape_and_kernel() {
    let mut rng = Rng(11);
    let scalar = Kernel::new(Isa::Scalar).unwrap();
    for nodes in [1usize, 3, 7, 8, 9, 15, 16, 17, 24, 33, 64, 150, 256] {
        let phi: Vec<f64> = rng.values(nodes, 0.0, 1.0);
        for outputs in 1..=11 {
            let w: Vec<f64> = rng.values(outputs * nodes, -1.0, 1.0);
            let signals: Vec<f64> = rng.values(outputs, -1.0, 1.0);
            let (gamma, sigma, dt) = (50.0, 0.3, 1e-3);
            let gains = [
                Gain::Scalar(gamma),
                Gain::Diagonal(
                    (0..nodes)
                        .map(|k| gamma * (1.0 + k as f64 * 0.01))
                        .collect(),
                ),
            ];
            for gain in gains {
                let law = AdaptLaw::new(gain.clone(), sigma, Discretisation::Euler).unwrap();
                let gamma_k = |k: usize| match &gain {
                    Gain::Scalar(g) => *g,
                    Gain::Diagonal(g) => g[k],
                };
                let mut reference = WeightBlock::from_weights(outputs, nodes, w.clone())
                    .unwrap()
                    .with_kernel(scalar);
                let mut y_ref = vec![0.0; outputs];
                reference
                    .predict_adapt(&phi, &signals, &law, dt, &mut y_ref)
                    .unwrap();
                for kernel in Kernel::available() {
                    let mut block = WeightBlock::from_weights(outputs, nodes, w.clone())
                        .unwrap()
                        .with_kernel(kernel);
                    let mut y = vec![0.0; outputs];
                    block
                        .predict_adapt(&phi, &signals, &law, dt, &mut y)
                        .unwrap();
                    let what = format!("{:?}, {outputs} x {nodes}, {gain:?}", kernel.isa());
                    for i in 0..outputs {
                        let row = &w[i * nodes..(i + 1) * nodes];
                        let naive: f64 = row.iter().zip(&phi).map(|(w, p)| w * p).sum();
                        let scale: f64 = row.iter().zip(&phi).map(|(w, p)| (w * p).abs()).sum();
                        assert!((y[i] - naive).abs() <= 1e-14 * scale, "{what}: y[{i}]");
                        assert!((y[i] - y_ref[i]).abs() <= 1e-14 * scale, "{what}: y[{i}]");
                        for k in 0..nodes {
                            let g = gamma_k(k);
                            let want =
                                (1.0 - g * sigma * dt) * row[k] - g * dt * phi[k] * signals[i];
                            let got = block.weight(i, k).unwrap();
                            assert!(
                                (got - want).abs() <= 1e-15 * (1.0 + want.abs()),
                                "{what}: w[{i}][{k}]"
                            );
                        }
                    }
                    // The separate prediction sums in the same order as the fused one (a
                    // diagonal gain sums the fused one per chunk of 64 nodes).
                    let mut before = WeightBlock::from_weights(outputs, nodes, w.clone())
                        .unwrap()
                        .with_kernel(kernel);
                    let mut y_sep = vec![0.0; outputs];
                    before.predict_into(&phi, &mut y_sep).unwrap();
                    if matches!(gain, Gain::Scalar(_)) || nodes <= 64 {
                        assert_eq!(y, y_sep, "{what}");
                    }
                    before.adapt(&phi, &signals, &law, dt).unwrap();
                    assert_eq!(before, block, "{what}");
                }
            }
        }
    }
}

/// The fused step computes each law's coefficients once and shares them among the blocks
/// that use the same law (a diagonal gain chunk by chunk of nodes: one chunk, and several
/// with a partial last one); blocks with another law get their own.
#[test]
fn fused_network_step_equals_block_steps_with_shared_and_distinct_laws() {
    let mut rng = Rng(12);
    for nodes in [37, 150] {
        let net = RbfNet::new(
            Centres::latin_hypercube(nodes, [(-1.0, 1.0); 9], 5).unwrap(),
            Widths::Uniform(1.5),
        )
        .unwrap();
        let a = law(100.0, 0.02, Discretisation::ExactDecay);
        let b = law(30.0, 0.5, Discretisation::ExactDecay);
        let c = AdaptLaw::new(
            Gain::Diagonal((0..nodes).map(|k| 7.0 + k as f64).collect()),
            0.1,
            Discretisation::ExactDecay,
        )
        .unwrap();
        let laws = [&a, &a, &b, &a, &c, &c, &c];
        for kernel in Kernel::available() {
            let net = net.clone().with_kernel(kernel);
            let blocks: Vec<WeightBlock> = (0..laws.len())
                .map(|i| {
                    let w = rng.values((i + 1) * nodes, -1.0, 1.0);
                    WeightBlock::from_weights(i + 1, nodes, w)
                        .unwrap()
                        .with_kernel(kernel)
                })
                .collect();
            let signals: Vec<Vec<f64>> = (0..laws.len())
                .map(|i| rng.values(i + 1, -1.0, 1.0))
                .collect();
            let z: [f64; 9] = rng.point(-1.0, 1.0);
            let mut phi = vec![0.0; nodes];
            let mut fused = blocks.clone();
            let mut outs: Vec<Vec<f64>> = (0..laws.len()).map(|i| vec![0.0; i + 1]).collect();
            let mut steps: Vec<BlockStep<'_>> = fused
                .iter_mut()
                .zip(&mut outs)
                .zip(laws.iter().zip(&signals))
                .map(|((block, out), (law, signals))| BlockStep {
                    block,
                    law,
                    signals,
                    out,
                })
                .collect();
            net.predict_adapt(&z, 1e-3, &mut phi, &mut steps).unwrap();
            let mut separate = blocks;
            for (i, block) in separate.iter_mut().enumerate() {
                let mut y = vec![0.0; i + 1];
                block
                    .predict_adapt(&phi, &signals[i], laws[i], 1e-3, &mut y)
                    .unwrap();
                assert_eq!(y, outs[i], "{:?} block {i}", kernel.isa());
            }
            assert_eq!(fused, separate, "{:?}", kernel.isa());
        }
    }
}

#[test]
fn a_non_finite_phi_is_rejected_on_every_kernel_wherever_it_is() {
    for kernel in Kernel::available() {
        for nodes in [1usize, 8, 19, 256] {
            for at in [0, nodes / 2, nodes - 1] {
                for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    let mut phi = vec![0.5; nodes];
                    phi[at] = bad;
                    let mut block = WeightBlock::zeros(2, nodes).with_kernel(kernel);
                    let law = law(1.0, 0.0, Discretisation::Euler);
                    let want = RbfError::NonFinite {
                        what: "phi",
                        index: at,
                    };
                    let mut y = [0.0; 2];
                    assert_eq!(block.predict_into(&phi, &mut y), Err(want.clone()));
                    assert_eq!(block.adapt(&phi, &[1.0, 1.0], &law, 0.1), Err(want.clone()));
                    assert_eq!(
                        block.predict_adapt(&phi, &[1.0, 1.0], &law, 0.1, &mut y),
                        Err(want)
                    );
                    assert_eq!(block, WeightBlock::zeros(2, nodes));
                }
            }
        }
    }
}

#[test]
fn weights_stay_the_same_through_clone_and_serde() {
    let w: Vec<f64> = (0..3 * 21).map(|i| f64::from(i) * 0.25 - 3.0).collect();
    let block = WeightBlock::from_weights(3, 21, w.clone()).unwrap();
    assert_eq!(block.to_vec(), w);
    let copy = block.clone();
    assert_eq!(copy.to_vec(), w);
    assert!(copy.weights(2).eq(w[42..].iter().copied()));
    // Past the block: no weights (as `weight` is `None`), not a panic.
    assert_eq!(copy.weights(3).len(), 0);
    assert_eq!(copy.weights(usize::MAX).len(), 0);
    assert_eq!(copy.weight(3, 0), None);
    let json = serde_json::to_string(&copy).unwrap();
    let back: WeightBlock = serde_json::from_str(&json).unwrap();
    assert_eq!(back, block);
}

/// A scalar-gain block keeps its weights as one scale times stored vectors and folds the
/// scale in when the decay would take it out of range (and at once when the decay is zero
/// or negative: forward Euler with Γσ dt ≥ 1). Over many steps, through folds, on every
/// kernel, the weights and predictions follow the textbook recursion
/// `w ← d·w − h·φ s` computed weight by weight.
#[test]
fn a_long_run_follows_the_textbook_recursion_through_every_rescaling() {
    let (outputs, nodes) = (3, 37);
    let mut rng = Rng(11);
    let w0: Vec<f64> = rng.values(outputs * nodes, -1.0, 1.0);
    let inputs: Vec<(Vec<f64>, Vec<f64>)> = (0..64)
        .map(|_| {
            let phi = rng.values(nodes, 0.0, 1.0);
            let s = rng.values(outputs, -2.0, 2.0);
            (phi, s)
        })
        .collect();
    // Γσ dt: slow decay (a fold every ≈ 1,100 steps), fast decay (every ≈ 11), and the
    // Euler cases of a zero and a negative decay factor.
    let cases = [
        (Discretisation::ExactDecay, 0.01),
        (Discretisation::Euler, 0.01),
        (Discretisation::ExactDecay, 1.0),
        (Discretisation::Euler, 1.0),
        (Discretisation::Euler, 1.5),
    ];
    for (scheme, rate) in cases {
        let (gamma, dt) = (2.0, 0.01);
        let sigma: f64 = rate / (gamma * dt);
        let law = law(gamma, sigma, scheme);
        let (decay, step) = match scheme {
            Discretisation::Euler => (1.0 - rate, gamma * dt),
            Discretisation::ExactDecay => ((-rate).exp(), -(-rate).exp_m1() / sigma),
        };
        for kernel in Kernel::available() {
            let mut block = WeightBlock::from_weights(outputs, nodes, w0.clone())
                .unwrap()
                .with_kernel(kernel);
            let mut want = w0.clone();
            let mut y = vec![0.0; outputs];
            for n in 0..3_000 {
                let (phi, s) = &inputs[n % inputs.len()];
                block.predict_adapt(phi, s, &law, dt, &mut y).unwrap();
                for i in 0..outputs {
                    let row = &mut want[i * nodes..(i + 1) * nodes];
                    let y_want: f64 = row.iter().zip(phi).map(|(w, p)| w * p).sum();
                    let size: f64 = row.iter().zip(phi).map(|(w, p)| (w * p).abs()).sum();
                    let what = format!("{scheme:?} rate {rate}, {:?}, step {n}", kernel.isa());
                    assert!((y[i] - y_want).abs() <= 1e-12 * size, "{what}: y[{i}]");
                    for (w, p) in row.iter_mut().zip(phi) {
                        *w = decay * *w - step * p * s[i];
                    }
                }
            }
            let size = want.iter().fold(0.0_f64, |m, w| m.max(w.abs()));
            for (k, (got, want)) in block.iter().zip(&want).enumerate() {
                assert!(
                    (got - want).abs() <= 1e-12 * size,
                    "{scheme:?} rate {rate}, {:?}: w[{k}] = {got}, want {want}",
                    kernel.isa()
                );
            }
        }
    }
}

/// A diagonal-gain step applies a decay per node, which cannot go to the block's scale: it
/// divides the drive by the scale instead. After scalar-gain steps have moved the scale
/// away from 1, alternating diagonal and scalar steps still follow the textbook recursion.
#[test]
fn diagonal_steps_after_scalar_ones_follow_the_textbook_recursion() {
    let (outputs, nodes) = (2, 21);
    let mut rng = Rng(23);
    let w0: Vec<f64> = rng.values(outputs * nodes, -1.0, 1.0);
    let phi: Vec<f64> = rng.values(nodes, 0.0, 1.0);
    let gains: Vec<f64> = rng.values(nodes, 0.5, 4.0);
    let (sigma, dt) = (0.5, 0.01);
    let scalar = law(2.0, sigma, Discretisation::Euler);
    let diagonal =
        AdaptLaw::new(Gain::Diagonal(gains.clone()), sigma, Discretisation::Euler).unwrap();
    for kernel in Kernel::available() {
        let mut block = WeightBlock::from_weights(outputs, nodes, w0.clone())
            .unwrap()
            .with_kernel(kernel);
        let mut want = w0.clone();
        let mut y = [0.0; 2];
        for n in 0..400 {
            let s = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
            // 100 scalar steps first (the scale falls to 0.99^100 ≈ 0.37), then alternating.
            let diagonal_step = n >= 100 && n % 2 == 0;
            let (law, gamma_k): (&AdaptLaw, &dyn Fn(usize) -> f64) = if diagonal_step {
                (&diagonal, &|k| gains[k])
            } else {
                (&scalar, &|_| 2.0)
            };
            block.predict_adapt(&phi, &s, law, dt, &mut y).unwrap();
            for i in 0..outputs {
                let row = &mut want[i * nodes..(i + 1) * nodes];
                let y_want: f64 = row.iter().zip(&phi).map(|(w, p)| w * p).sum();
                let size: f64 = row.iter().zip(&phi).map(|(w, p)| (w * p).abs()).sum();
                assert!(
                    (y[i] - y_want).abs() <= 1e-12 * size,
                    "{:?}, step {n}: y[{i}]",
                    kernel.isa()
                );
                for (k, (w, p)) in row.iter_mut().zip(&phi).enumerate() {
                    let g = gamma_k(k);
                    *w = (1.0 - g * sigma * dt) * *w - g * dt * p * s[i];
                }
            }
        }
        for (k, (got, want)) in block.iter().zip(&want).enumerate() {
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "{:?}: w[{k}] = {got}, want {want}",
                kernel.isa()
            );
        }
    }
}
