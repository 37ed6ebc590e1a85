//! Helpers shared by the integration tests (the module `common` of `tests/main.rs`), and the
//! binary's counting global allocator.
#![allow(dead_code, reason = "each test file uses a subset")]

/// The allocations made on the calling thread while `f` runs, counted by the global allocator
/// the `allocation-counter` dev-dependency installs in the test binary (other threads' are
/// not seen: the harness runs other tests on other threads).
pub fn allocations_during(f: impl FnOnce()) -> usize {
    usize::try_from(allocation_counter::measure(f).count_total).unwrap_or(usize::MAX)
}

/// The paper's grid: 2 levels on `[−1, 1]` on 8 axes, a constant bias axis whose one level is
/// the box's midpoint 0 (as `impedance-ctrl` places it).
#[cfg(feature = "alloc")]
pub fn paper_grid() -> rbfnn::Centres<9> {
    let mut axes = [rbfnn::GridAxis::new(-1.0, 1.0, 2); 9];
    axes[8] = rbfnn::GridAxis::new(-1.0, 1.0, 1);
    rbfnn::Centres::grid(axes).unwrap()
}

/// A small deterministic generator for test data (SplitMix64), uniform in `[lo, hi)`.
pub struct Rng(pub u64);

impl Rng {
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }

    /// `n` values uniform in `[lo, hi)`.
    pub fn values(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    pub fn point<const D: usize>(&mut self, lo: f64, hi: f64) -> [f64; D] {
        core::array::from_fn(|_| self.uniform(lo, hi))
    }
}

/// The textbook formula `exp(−Σ_a (z_a − c_a)² / b²)` with `f64::exp`, and its argument.
pub fn gaussian<const D: usize>(z: &[f64; D], c: &[f64; D], b: f64) -> (f64, f64) {
    let d2: f64 = z.iter().zip(c).map(|(z, c)| (z - c) * (z - c)).sum();
    let x = -d2 / (b * b);
    (x.exp(), x)
}

/// The accuracy bound of `RbfNet::basis_into` for a value against `reference` (computed
/// with argument `x`), doubled because the reference rounds as well, plus `extra_ulps`
/// (the grid path's products); subnormal results may also be off by two subnormal ulps.
pub fn within_bound(got: f64, reference: f64, x: f64, d: usize, extra_ulps: f64) -> bool {
    let ulps = 2.0 * (1.0 + (d as f64 + 2.0) * x.abs()) + extra_ulps;
    (got - reference).abs() <= ulps * f64::EPSILON * reference + 2.0 * 5e-324
}
