//! Latin-hypercube centres.

use alloc::vec::Vec;

use crate::centres::{check_nodes, heap};
use crate::{Centres, RbfError};

/// SplitMix64 (Steele, Lea, Flood 2014): a tiny, fixed generator, so a seed gives the same
/// centres on every platform and every version of this crate.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform in `[0, 1)` with 53 random bits.
    fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in `0..n` (`n ≥ 1`), by Lemire's multiply-shift (bias < n/2⁶⁴).
    fn below(&mut self, n: usize) -> usize {
        ((u128::from(self.next_u64()) * n as u128) >> 64) as usize
    }
}

impl<const D: usize> Centres<D> {
    /// `n` centres by Latin-hypercube sampling of the box `Π_a [lo_a, hi_a]`: on every axis
    /// the `n` centres fall one in each of the `n` equal strata, at a uniform position within
    /// it, the strata paired across axes by independent random permutations (Fisher–Yates).
    /// The same `seed` gives the same centres everywhere.
    ///
    /// # Errors
    /// [`RbfError::NodeCount`] for `n == 0`, [`RbfError::TooLarge`] for `n` above
    /// [`MAX_NODES`](crate::MAX_NODES) (before anything is allocated),
    /// [`RbfError::InvalidGridAxis`] for a bound pair that is not finite with `lo ≤ hi`.
    pub fn latin_hypercube(n: usize, bounds: [(f64, f64); D], seed: u64) -> Result<Self, RbfError> {
        for (axis, &(lo, hi)) in bounds.iter().enumerate() {
            if !(lo.is_finite() && hi.is_finite() && lo <= hi) {
                return Err(RbfError::InvalidGridAxis {
                    axis,
                    reason: "bounds must be finite with lo <= hi",
                });
            }
        }
        if n == 0 {
            return Err(RbfError::NodeCount { what: "is zero" });
        }
        check_nodes("latin hypercube nodes", n as u128)?;
        let mut rng = SplitMix64(seed);
        let mut axes = Vec::with_capacity(D);
        for &(lo, hi) in &bounds {
            let mut strata: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                strata.swap(i, rng.below(i + 1));
            }
            let width = (hi - lo) / n as f64;
            let axis: Vec<f64> = strata
                .iter()
                .map(|&s| (lo + (s as f64 + rng.next_f64()) * width).min(hi))
                .collect();
            axes.push(axis);
        }
        // `coord` is called for `a < D` and `k < n` only; NaN never shows.
        let coord = |a: usize, k: usize| {
            axes.get(a)
                .and_then(|axis| axis.get(k))
                .copied()
                .unwrap_or(f64::NAN)
        };
        Self::from_axes_fn(n, None, coord, heap)
    }
}
