//! Mismatched sizes, bad widths and non-finite inputs are errors, never panics.

use crate::common;

use rbfnn::{Centres, Isa, Kernel, RbfError, RbfNet, WeightBlock, Widths};

#[test]
fn widths_must_be_positive_finite_and_match() {
    let c = || Centres::from_points(&[[0.0], [1.0], [2.0]]).unwrap();
    for (widths, node) in [
        (Widths::Uniform(0.0), 0),
        (Widths::Uniform(f64::NAN), 0),
        (Widths::PerNode(vec![1.0, -1.0, 1.0]), 1),
        (Widths::PerNode(vec![1.0, 1.0, f64::INFINITY]), 2),
        (Widths::PerNode(vec![1.0, 1e-200, 1.0]), 1), // 1/b² overflows
    ] {
        match RbfNet::new(c(), widths) {
            Err(RbfError::InvalidWidth { node: n, .. }) => assert_eq!(n, node),
            other => panic!("expected InvalidWidth, got {other:?}"),
        }
    }
    assert_eq!(
        RbfNet::new(c(), Widths::PerNode(vec![1.0; 2])).unwrap_err(),
        RbfError::LengthMismatch {
            what: "widths",
            expected: 3,
            got: 2
        }
    );
}

#[test]
fn basis_inputs_are_checked() {
    let net = RbfNet::new(common::paper_grid(), Widths::Uniform(1.0)).unwrap();
    let mut phi = vec![7.0; 256];
    let mut z = [0.0; 9];
    z[4] = f64::INFINITY;
    assert_eq!(
        net.basis_into(&z, &mut phi).unwrap_err(),
        RbfError::NonFinite {
            what: "z",
            index: 4
        }
    );
    assert!(phi.iter().all(|&p| p == 7.0), "out unchanged on error");
    assert_eq!(
        net.basis_into(&[0.0; 9], &mut phi[..255]).unwrap_err(),
        RbfError::LengthMismatch {
            what: "out",
            expected: 256,
            got: 255
        }
    );
    let points = faer::Mat::from_fn(3, 8, |_, _| 0.0);
    assert!(matches!(
        net.basis_batch(points.as_ref()),
        Err(RbfError::LengthMismatch {
            what: "points columns",
            ..
        })
    ));
    let points = faer::Mat::from_fn(3, 9, |i, a| if (i, a) == (2, 1) { f64::NAN } else { 0.0 });
    assert_eq!(
        net.basis_batch(points.as_ref()).unwrap_err(),
        RbfError::NonFinite {
            what: "points",
            index: 19
        }
    );
}

#[test]
fn block_shapes_are_checked() {
    let block = WeightBlock::zeros(2, 4);
    assert!(block.predict_into(&[0.0; 3], &mut [0.0; 2]).is_err());
    assert!(block.predict_into(&[0.0; 4], &mut [0.0; 1]).is_err());
    assert!(WeightBlock::from_weights(2, 4, vec![0.0; 7]).is_err());
    assert!(WeightBlock::from_weights(1, 1, vec![f64::NAN]).is_err());
    let net = RbfNet::new(
        Centres::from_points(&[[0.0]; 5]).unwrap(),
        Widths::Uniform(1.0),
    )
    .unwrap();
    let mut wrong = WeightBlock::zeros(1, 4);
    let law =
        rbfnn::AdaptLaw::new(rbfnn::Gain::Scalar(1.0), 0.0, rbfnn::Discretisation::Euler).unwrap();
    let mut phi = vec![0.0; 5];
    let mut out = [0.0];
    let mut steps = [rbfnn::BlockStep {
        block: &mut wrong,
        law: &law,
        signals: &[1.0],
        out: &mut out,
    }];
    assert!(matches!(
        net.predict_adapt(&[0.0], 1e-3, &mut phi, &mut steps),
        Err(RbfError::LengthMismatch {
            what: "block nodes",
            ..
        })
    ));
}

#[test]
fn unavailable_isas_are_reported() {
    for isa in Isa::ALL {
        match Kernel::new(isa) {
            Ok(k) => assert_eq!(k.isa(), isa),
            Err(e) => assert_eq!(e, RbfError::UnsupportedIsa(isa)),
        }
    }
    assert_eq!(
        Kernel::available().last().map(Kernel::isa),
        Some(Isa::Scalar)
    );
    assert_eq!(Kernel::available().next(), Some(Kernel::detect()));
    #[cfg(target_arch = "x86_64")]
    assert!(Kernel::new(Isa::Neon).is_err());
}
