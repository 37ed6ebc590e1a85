//! The weight pass of rbfnn's NN step (predict with the weights on entry, then the
//! scalar-gain update `v ← v + c_i·φ`: one FMA each, rows in groups of four sharing each
//! load of `φ`) written once over pulp's [`WithSimd`], to measure whether pulp's portable
//! SIMD holds the speed of rbfnn's own per-instruction-set kernels (the crate's README,
//! *Kernels*). Same summation order as rbfnn on AVX2: two accumulators, alternating vectors.

use pulp::{Arch, Simd, WithSimd};

/// One pass over `rows` (row-major, `phi.len()` values each, a multiple of the vector
/// width): `y[i] = Σ_k v_ik φ_k`, then `v_ik ← v_ik + coef[i]·φ_k`.
#[derive(Debug)]
pub struct PulpPass<'a> {
    /// The stored weight rows.
    pub rows: &'a mut [f64],
    /// `φ`.
    pub phi: &'a [f64],
    /// One coefficient per row.
    pub coef: &'a [f64],
    /// One prediction per row.
    pub y: &'a mut [f64],
}

impl PulpPass<'_> {
    /// Runs the pass on the widest instruction set pulp finds.
    pub fn run(self) {
        Arch::new().dispatch(self);
    }
}

impl WithSimd for PulpPass<'_> {
    type Output = ();

    #[inline(always)]
    fn with_simd<S: Simd>(self, simd: S) {
        let n = self.phi.len();
        let (phi, _) = S::as_simd_f64s(self.phi);
        let groups = self
            .rows
            .chunks_mut(4 * n)
            .zip(self.y.chunks_mut(4).zip(self.coef.chunks(4)));
        for (rows, (y, coef)) in groups {
            match y.len() {
                4 => group::<S, 4>(simd, rows, phi, coef, y),
                3 => group::<S, 3>(simd, rows, phi, coef, y),
                2 => group::<S, 2>(simd, rows, phi, coef, y),
                _ => group::<S, 1>(simd, rows, phi, coef, y),
            }
        }
    }
}

/// `R` rows of the pass.
#[inline(always)]
fn group<S: Simd, const R: usize>(
    simd: S,
    rows: &mut [f64],
    phi: &[S::f64s],
    coef: &[f64],
    y: &mut [f64],
) {
    let n = rows.len() / R;
    let mut it = rows.chunks_exact_mut(n);
    let w: [&mut [S::f64s]; R] =
        core::array::from_fn(|_| S::as_mut_simd_f64s(it.next().unwrap_or_default()).0);
    let zero = simd.splat_f64s(0.0);
    let mut c = [zero; R];
    for (c, &k) in c.iter_mut().zip(coef) {
        *c = simd.splat_f64s(k);
    }
    let mut acc = [[zero; 2]; R];
    for (i, &p) in phi.iter().enumerate() {
        let mut old = [zero; R];
        for (old, w) in old.iter_mut().zip(&w) {
            *old = w[i];
        }
        for j in 0..R {
            acc[j][i % 2] = simd.mul_add_f64s(old[j], p, acc[j][i % 2]);
            w[j][i] = simd.mul_add_f64s(p, c[j], old[j]);
        }
    }
    for (y, [a, b]) in y.iter_mut().zip(acc) {
        *y = simd.reduce_sum_f64s(simd.add_f64s(a, b));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rbfnn::{AdaptLaw, Discretisation, Gain, WeightBlock};

    /// The pulp pass computes rbfnn's step: predictions and weights of a 10-row block
    /// (Euler, σ = 0, so the scale stays 1 and `coef = −γ dt s_i`) within rounding.
    #[test]
    fn the_pulp_pass_computes_rbfnns_step() {
        let nodes = 256;
        let phi: Vec<f64> = (0..nodes).map(|k| (k as f64 * 0.37).sin().abs()).collect();
        let signals: Vec<f64> = (0..10).map(|i| 0.1 * f64::from(i) - 0.4).collect();
        let (gamma, dt) = (100.0, 1e-3);
        let law = AdaptLaw::new(Gain::Scalar(gamma), 0.0, Discretisation::Euler).expect("law");
        let start: Vec<f64> = (0..10 * nodes).map(|i| (i as f64 * 0.11).cos()).collect();
        let mut block = WeightBlock::from_weights(10, nodes, start.clone()).expect("block");
        let mut rows = start;
        let coef: Vec<f64> = signals.iter().map(|s| -gamma * dt * s).collect();
        let (mut y, mut want) = ([0.0; 10], [0.0; 10]);
        for _ in 0..3 {
            block
                .predict_adapt(&phi, &signals, &law, dt, &mut want)
                .expect("step");
            PulpPass {
                rows: &mut rows,
                phi: &phi,
                coef: &coef,
                y: &mut y,
            }
            .run();
            for (a, b) in y.iter().zip(&want) {
                assert!((a - b).abs() <= 1e-12 * b.abs().max(1.0), "{a} vs {b}");
            }
        }
        for (a, b) in rows.iter().zip(block.iter()) {
            assert!((a - b).abs() <= 1e-14, "{a} vs {b}");
        }
    }
}
