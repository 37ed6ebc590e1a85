//! Ridge least squares: exact recovery and approximation error.

use crate::common::Rng;
use faer::Mat;
use rbfnn::{Centres, GridAxis, RbfError, RbfNet, Solver, WeightBlock, Widths};

fn samples<const D: usize>(
    rng: &mut Rng,
    n: usize,
    f: impl Fn(&[f64; D]) -> Vec<f64>,
) -> (Mat<f64>, Mat<f64>) {
    let points: Vec<[f64; D]> = (0..n).map(|_| rng.point(-1.0, 1.0)).collect();
    let outputs = f(&points[0]).len();
    let x = Mat::from_fn(n, D, |i, a| points[i][a]);
    let y = Mat::from_fn(n, outputs, |i, j| f(&points[i])[j]);
    (x, y)
}

#[test]
fn noise_free_samples_of_a_network_give_back_its_weights() {
    let mut rng = Rng(8);
    let net = RbfNet::new(
        Centres::latin_hypercube(30, [(-1.0, 1.0); 3], 5).unwrap(),
        Widths::Uniform(0.6),
    )
    .unwrap();
    let truth: Vec<f64> = rng.values(2 * 30, -2.0, 2.0);
    let truth = WeightBlock::from_weights(2, 30, truth).unwrap();
    let mut phi = vec![0.0; 30];
    let (x, y) = samples::<3>(&mut rng, 400, |z| {
        let mut phi = vec![0.0; 30];
        let mut out = vec![0.0; 2];
        net.basis_into(z, &mut phi).unwrap();
        truth.predict_into(&phi, &mut out).unwrap();
        out
    });
    for (solver, tol) in [(Solver::Qr, 1e-9), (Solver::Cholesky, 1e-6)] {
        let mut block = WeightBlock::zeros(2, 30);
        let stats = block
            .fit_ridge(&net, x.as_ref(), y.as_ref(), 0.0, solver)
            .unwrap();
        for (got, want) in block.iter().zip(truth.iter()) {
            assert!((got - want).abs() < tol, "{solver:?}: {got} vs {want}");
        }
        assert!(stats.max_abs < 1e-9 && stats.samples == 400, "{stats:?}");
    }
    net.basis_into(&[0.0; 3], &mut phi).unwrap();
}

/// sin(πx)·cos(πy)/(1 + x²) on [−1, 1]² with a 12×12 grid, b = 0.25: the held-out error is
/// the approximation power of 144 nodes: measured RMS 8.7e-4, max 5.4e-3 (asserted: RMS
/// < 2e-3, max < 1e-2).
#[test]
fn a_smooth_function_is_fitted_to_a_stated_error() {
    let mut rng = Rng(9);
    let f = |z: &[f64; 2]| {
        vec![
            (std::f64::consts::PI * z[0]).sin() * (std::f64::consts::PI * z[1]).cos()
                / (1.0 + z[0] * z[0]),
        ]
    };
    let axis = GridAxis::new(-1.1, 1.1, 12);
    let net = RbfNet::new(Centres::grid([axis; 2]).unwrap(), Widths::Uniform(0.25)).unwrap();
    let (x, y) = samples::<2>(&mut rng, 2000, f);
    let (xt, yt) = samples::<2>(&mut rng, 500, f);
    for solver in [Solver::Qr, Solver::Cholesky] {
        let mut block = WeightBlock::zeros(1, net.nodes());
        let train = block
            .fit_ridge(&net, x.as_ref(), y.as_ref(), 1e-10, solver)
            .unwrap();
        let test = block.evaluate(&net, xt.as_ref(), yt.as_ref()).unwrap();
        println!("{solver:?}: train {train:?}, held-out {test:?}");
        assert!(
            test.max_abs < 1e-2 && test.rms < 2e-3,
            "{solver:?}: {test:?}"
        );
        assert!(train.rms <= test.rms * 3.0);
    }
}

#[test]
fn shape_and_parameter_errors() {
    let net = RbfNet::new(
        Centres::from_points(&[[0.0], [1.0]]).unwrap(),
        Widths::Uniform(1.0),
    )
    .unwrap();
    let x = Mat::from_fn(5, 1, |i, _| i as f64 / 4.0);
    let y = Mat::from_fn(5, 1, |i, _| i as f64);
    let mut block = WeightBlock::zeros(1, 2);
    assert!(matches!(
        block.fit_ridge(&net, x.as_ref(), y.as_ref(), -1.0, Solver::Qr),
        Err(RbfError::InvalidParameter { what: "ridge", .. })
    ));
    let y2 = Mat::from_fn(4, 1, |_, _| 0.0);
    assert!(matches!(
        block.fit_ridge(&net, x.as_ref(), y2.as_ref(), 0.0, Solver::Qr),
        Err(RbfError::LengthMismatch {
            what: "target rows",
            ..
        })
    ));
    let mut wrong = WeightBlock::zeros(2, 2);
    assert!(matches!(
        wrong.fit_ridge(&net, x.as_ref(), y.as_ref(), 0.0, Solver::Qr),
        Err(RbfError::LengthMismatch {
            what: "target columns",
            ..
        })
    ));
    let one = Mat::from_fn(1, 1, |_, _| 0.5);
    let one_y = Mat::from_fn(1, 1, |_, _| 0.5);
    assert_eq!(
        block.fit_ridge(&net, one.as_ref(), one_y.as_ref(), 0.0, Solver::Qr),
        Err(RbfError::Singular)
    );
    // With a ridge, one sample is enough for a (regularised) answer.
    assert!(
        block
            .fit_ridge(&net, one.as_ref(), one_y.as_ref(), 1e-3, Solver::Qr)
            .is_ok()
    );
    let bad = Mat::from_fn(5, 1, |i, _| if i == 3 { f64::NAN } else { 0.0 });
    assert!(matches!(
        block.fit_ridge(&net, x.as_ref(), bad.as_ref(), 0.0, Solver::Qr),
        Err(RbfError::NonFinite {
            what: "targets",
            index: 3
        })
    ));
}
