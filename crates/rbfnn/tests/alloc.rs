//! The control-loop paths allocate nothing: the binary's counting global allocator
//! (`allocation-counter`'s, which counts the calling thread's allocations) proves it.

use crate::common::allocations_during;
use rbfnn::{
    AdaptLaw, BlockStep, Centres, Discretisation, Gain, GridAxis, Kernel, RbfNet, WeightBlock,
    Widths, centres_len, padded_nodes,
};

// Each test's count is its own thread's: the other tests run in parallel threads.
#[test]
fn single_point_and_fused_paths_do_not_allocate() {
    let mut axes = [GridAxis::new(-1.0, 1.0, 2); 9];
    axes[8] = GridAxis::new(-1.0, 1.0, 1);
    let nets = [
        RbfNet::new(Centres::grid(axes).unwrap(), Widths::Uniform(2.0)).unwrap(),
        RbfNet::new(
            Centres::latin_hypercube(250, [(-1.0, 1.0); 9], 3).unwrap(),
            Widths::Uniform(2.0),
        )
        .unwrap(),
    ];
    let laws = [
        AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler).unwrap(),
        AdaptLaw::new(
            Gain::Diagonal(vec![100.0; 256]),
            0.02,
            Discretisation::ExactDecay,
        )
        .unwrap(),
    ];
    for kernel in Kernel::available() {
        for net in &nets {
            let net = net.clone().with_kernel(kernel);
            let l = net.nodes();
            let law = if l == 256 { &laws[1] } else { &laws[0] };
            let mut m = WeightBlock::zeros(4, l).with_kernel(kernel);
            let mut g = WeightBlock::zeros(2, l).with_kernel(kernel);
            let mut phi = vec![0.0; l];
            let (mut m_hat, mut g_hat) = ([0.0; 4], [0.0; 2]);
            let z = [0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7, -0.8, 1.0];
            let n = allocations_during(|| {
                for _ in 0..10 {
                    net.basis_into(&z, &mut phi).unwrap();
                    net.basis_direct_into(&z, &mut phi).unwrap();
                    m.predict_into(&phi, &mut m_hat).unwrap();
                    m.adapt(&phi, &[0.1; 4], law, 1e-3).unwrap();
                    g.predict_adapt(&phi, &[0.1, 0.2], law, 1e-3, &mut g_hat)
                        .unwrap();
                    let mut steps = [
                        BlockStep {
                            block: &mut m,
                            law,
                            signals: &[0.1; 4],
                            out: &mut m_hat,
                        },
                        BlockStep {
                            block: &mut g,
                            law,
                            signals: &[0.3, 0.4],
                            out: &mut g_hat,
                        },
                    ];
                    net.predict_adapt(&z, 1e-3, &mut phi, &mut steps).unwrap();
                    // Error paths do not allocate either.
                    assert!(net.basis_into(&[f64::NAN; 9], &mut phi).is_err());
                }
            });
            assert_eq!(n, 0, "{:?}, L = {l}", kernel.isa());
            assert!(m.norm() > 0.0);
        }
    }
    // In caller buffers (the storage without `alloc`), building the paper's network and
    // block allocates nothing either, nor does its fused step.
    let (mut coords, mut neg_q) = (vec![0.0; centres_len(9, 256)], vec![0.0; padded_nodes(256)]);
    let (mut weights, mut phi) = (vec![0.0; 10 * 256], vec![0.0; 256]);
    let n = allocations_during(|| {
        let centres = Centres::grid_in(axes, &mut coords[..]).unwrap();
        let net = RbfNet::new_in(centres, Widths::Uniform(2.0), &mut neg_q[..]).unwrap();
        let mut block = WeightBlock::from_storage(10, 256, &mut weights[..]).unwrap();
        let mut out = [0.0; 10];
        for _ in 0..10 {
            let z = [0.1, -0.2, 0.3, 0.4, -0.5, 0.6, 0.7, -0.8, 1.0];
            let mut steps = [BlockStep {
                block: &mut block,
                law: &laws[0],
                signals: &[0.1; 10],
                out: &mut out,
            }];
            net.predict_adapt(&z, 1e-3, &mut phi, &mut steps).unwrap();
        }
        assert!(block.norm() > 0.0);
    });
    assert_eq!(n, 0, "caller buffers");
    // Sizes over the limits are refused before anything is allocated (`tests/limits.rs`).
    let n = allocations_during(|| {
        let axes = [GridAxis::new(-1.0, 1.0, 100); 9];
        assert!(matches!(
            Centres::grid(axes),
            Err(rbfnn::RbfError::TooLarge { .. })
        ));
        assert!(Centres::latin_hypercube(usize::MAX, [(0.0, 1.0); 9], 1).is_err());
    });
    assert_eq!(n, 0, "refusals allocate nothing");
    // The counter works.
    assert!(allocations_during(|| drop(std::hint::black_box(vec![1u8; 10]))) > 0);
}
