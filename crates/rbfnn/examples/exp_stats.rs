//! Prints the error statistics of the vectorised exp against `f64::exp` (used for the README).
use rbfnn::Kernel;

fn main() {
    let n = 2_000_000;
    let x: Vec<f64> = (0..=n)
        .map(|i| -745.2 * f64::from(i) / f64::from(n))
        .collect();
    let mut y = vec![0.0; x.len()];
    for kernel in Kernel::available() {
        kernel.exp_into(&x, &mut y).unwrap();
        let (mut exact, mut worst_normal, mut worst_sub) = (0usize, 0u64, 0u64);
        for (&x, &y) in x.iter().zip(&y) {
            let r = x.exp();
            let d = (y.to_bits() as i64 - r.to_bits() as i64).unsigned_abs();
            exact += usize::from(d == 0);
            if r >= f64::MIN_POSITIVE {
                worst_normal = worst_normal.max(d);
            } else {
                worst_sub = worst_sub.max(d);
            }
        }
        println!(
            "{:?}: {} samples on [-745.2, 0]: {:.4}% identical to f64::exp, max {} ulp (normal results), {} ulp (subnormal)",
            kernel.isa(),
            x.len(),
            100.0 * exact as f64 / x.len() as f64,
            worst_normal,
            worst_sub
        );
    }
}
