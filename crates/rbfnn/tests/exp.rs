//! The vectorised exp against `f64::exp`, on every instruction set this machine has.

use rbfnn::{Isa, Kernel};

/// Distance in ulps between two non-negative finite doubles (monotone bit patterns).
fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

/// Dense sample of `[−745.2, 0]`: a uniform sweep, every integer neighbourhood and the
/// subnormal range in fine steps.
fn samples() -> Vec<f64> {
    let mut x: Vec<f64> = (0..=400_000)
        .map(|i| -745.2 * f64::from(i) / 400_000.0)
        .collect();
    x.extend((0..=20_000).map(|i| -708.0 - 37.2 * f64::from(i) / 20_000.0));
    x.extend((0..=20_000).map(|i| -1e-3 * f64::from(i) / 20_000.0));
    x.extend((0..=745).flat_map(|k| {
        let k = -f64::from(k);
        [k, k + 1e-9, k - 1e-9, k * std::f64::consts::LN_2]
    }));
    x.retain(|&x| x >= -745.2);
    x
}

#[test]
fn every_kernel_is_within_one_ulp_of_std_exp_on_the_basis_range() {
    let x = samples();
    let mut y = vec![0.0; x.len()];
    let kernels: Vec<Kernel> = Kernel::available().collect();
    assert!(kernels.iter().any(|k| k.isa() == Isa::Scalar));
    for kernel in kernels {
        kernel.exp_into(&x, &mut y).unwrap();
        let (worst, at) = x
            .iter()
            .zip(&y)
            .map(|(&x, &y)| (ulps(y, x.exp()), x))
            .max_by(|a, b| a.0.cmp(&b.0))
            .unwrap();
        println!("{:?}: max {worst} ulp at x = {at}", kernel.isa());
        assert!(worst <= 1, "{:?}: {worst} ulp at x = {at}", kernel.isa());
    }
}

#[test]
fn scalar_function_matches_the_scalar_kernel_bit_for_bit() {
    let x = samples();
    let mut y = vec![0.0; x.len()];
    Kernel::new(Isa::Scalar)
        .unwrap()
        .exp_into(&x, &mut y)
        .unwrap();
    for (&x, &y) in x.iter().zip(&y) {
        assert_eq!(rbfnn::exp::exp(x).to_bits(), y.to_bits(), "x = {x}");
    }
}

#[test]
fn limits_and_special_values() {
    let x = [
        0.0,
        -0.0,
        -745.2,
        -746.0,
        -1e300,
        f64::NEG_INFINITY,
        -745.0,
        709.0,
        710.0,
        f64::INFINITY,
        f64::NAN,
    ];
    for kernel in Kernel::available() {
        // Odd lengths exercise the padded tail of every vector width.
        for n in 1..=x.len() {
            let mut y = vec![0.0; n];
            kernel.exp_into(&x[..n], &mut y).unwrap();
            let want = [
                1.0,
                1.0,
                0.0,
                0.0,
                0.0,
                0.0,
                5e-324,
                709f64.exp(),
                f64::INFINITY,
                f64::INFINITY,
                f64::NAN,
            ];
            for (i, (&got, &want)) in y.iter().zip(&want).enumerate() {
                if want.is_nan() {
                    assert!(got.is_nan(), "{:?}: exp(NaN) = {got}", kernel.isa());
                } else if want.is_finite() && want > 1e300 {
                    assert!(ulps(got, want) <= 1, "{:?}: exp(709) = {got}", kernel.isa());
                } else {
                    assert_eq!(got, want, "{:?}: exp({}) = {got}", kernel.isa(), x[i]);
                }
            }
        }
    }
}

#[test]
fn paths_agree_to_two_ulp() {
    let x = samples();
    let reference: Vec<f64> = x.iter().map(|&x| rbfnn::exp::exp(x)).collect();
    let mut y = vec![0.0; x.len()];
    for kernel in Kernel::available() {
        kernel.exp_into(&x, &mut y).unwrap();
        let worst = y.iter().zip(&reference).map(|(&a, &b)| ulps(a, b)).max();
        assert!(worst <= Some(2), "{:?}: {worst:?} ulp", kernel.isa());
    }
}

#[test]
fn mismatched_lengths_are_an_error() {
    let err = Kernel::detect()
        .exp_into(&[0.0; 3], &mut [0.0; 2])
        .unwrap_err();
    assert_eq!(
        err,
        rbfnn::RbfError::LengthMismatch {
            what: "out",
            expected: 3,
            got: 2
        }
    );
}
