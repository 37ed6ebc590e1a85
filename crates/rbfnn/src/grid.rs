//! Tensor-grid centres.

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

use crate::centres::{check_nodes, provided};
use crate::{Centres, RbfError, Storage};

/// One axis of a tensor grid: `levels` equally spaced values over `[lo, hi]`.
///
/// Level `j` is `lo + j·(hi − lo)/(levels − 1)` for `levels ≥ 2` (both ends included);
/// `levels == 1` gives the single midpoint `(lo + hi)/2` (e.g. a constant bias input).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct GridAxis {
    /// Lower end.
    pub lo: f64,
    /// Upper end (`≥ lo`; `> lo` when `levels ≥ 2`).
    pub hi: f64,
    /// Number of levels (`≥ 1`).
    pub levels: usize,
}

impl GridAxis {
    /// `levels` levels over `[lo, hi]`.
    #[must_use]
    pub fn new(lo: f64, hi: f64, levels: usize) -> Self {
        Self { lo, hi, levels }
    }

    /// Why axis number `axis` has no levels, if it has none.
    fn check(&self, axis: usize) -> Result<(), RbfError> {
        let fail = |reason| Err(RbfError::InvalidGridAxis { axis, reason });
        if !(self.lo.is_finite() && self.hi.is_finite()) {
            return fail("bounds must be finite");
        }
        match self.levels {
            0 => fail("levels must be >= 1"),
            1 => Ok(()),
            _ if self.lo >= self.hi => fail("lo < hi is required for 2 or more levels"),
            _ => Ok(()),
        }
    }

    /// Level `j < levels` of a checked axis.
    fn level(&self, j: usize) -> f64 {
        match self.levels {
            1 => 0.5 * (self.lo + self.hi),
            m if j + 1 == m => self.hi,
            m => {
                let step = (self.hi - self.lo) / (m - 1) as f64;
                self.lo + j as f64 * step
            }
        }
    }
}

impl<const D: usize, S: Storage> Centres<D, S> {
    /// [`Centres::grid`] into `storage` ([`centres_len`](crate::centres_len)`(D, L)`
    /// values, overwritten): no allocation.
    ///
    /// # Errors
    /// As [`Centres::grid`], and [`RbfError::LengthMismatch`] for storage of the wrong
    /// length.
    pub fn grid_in(axes: [GridAxis; D], storage: S) -> Result<Self, RbfError> {
        Self::grid_with(axes, provided("centre storage", storage))
    }

    /// The grid of `axes` in the storage `storage(len)`.
    fn grid_with(
        axes: [GridAxis; D],
        storage: impl FnOnce(usize) -> Result<S, RbfError>,
    ) -> Result<Self, RbfError> {
        // The count first, so a huge `levels` is an error rather than an allocation failure.
        let len = grid_nodes(axes.iter().map(|axis| axis.levels))?;
        for (a, axis) in axes.iter().enumerate() {
            axis.check(a)?;
        }
        let shape = axes.map(|axis| axis.levels);
        // `coord` is called for `a < D` only, each axis checked (levels ≥ 1, so no division
        // by zero); NaN never shows.
        let coord = |a: usize, k: usize| {
            let below: usize = shape.iter().take(a).product();
            axes.get(a)
                .map_or(f64::NAN, |axis| axis.level((k / below) % axis.levels))
        };
        Self::from_axes_fn(len, Some(shape), coord, storage)
    }
}

#[cfg(feature = "alloc")]
impl<const D: usize> Centres<D> {
    /// The tensor grid `levels_0 × … × levels_{D−1}`; L = Π_a levels_a.
    ///
    /// # Node ordering
    /// The **first axis varies fastest** (column-major): node
    /// `k = j_0 + m_0·(j_1 + m_1·(j_2 + …))` sits at `(level_0[j_0], level_1[j_1], …)`.
    /// The paper's grid, `[GridAxis::new(-1., 1., 2); 8]` plus a bias axis
    /// `GridAxis::new(-1., 1., 1)` (its one level the midpoint 0), has 2⁸ = 256 nodes; node 1
    /// is `(1, −1, …, −1, 0)`.
    ///
    /// With one width for all nodes, [`RbfNet`](crate::RbfNet) evaluates such a grid by the
    /// separable fast path.
    ///
    /// # Errors
    /// [`RbfError::InvalidGridAxis`] for a malformed axis, [`RbfError::TooLarge`] if the
    /// product of the levels exceeds [`MAX_NODES`](crate::MAX_NODES) (checked before
    /// anything is allocated), [`RbfError::OutOfMemory`] if the centres cannot be allocated.
    pub fn grid(axes: [GridAxis; D]) -> Result<Self, RbfError> {
        Self::grid_with(axes, crate::centres::heap)
    }

    /// The tensor grid of arbitrary (finite, strictly increasing) level values per axis, with
    /// the ordering of [`Centres::grid`].
    ///
    /// # Errors
    /// [`RbfError::InvalidGridAxis`] for an empty, non-finite or non-increasing axis,
    /// [`RbfError::TooLarge`] if the product of the levels exceeds
    /// [`MAX_NODES`](crate::MAX_NODES).
    pub fn grid_from_levels(levels: [Vec<f64>; D]) -> Result<Self, RbfError> {
        let len = grid_nodes(levels.iter().map(Vec::len))?;
        for (axis, values) in levels.iter().enumerate() {
            let fail = |reason| Err(RbfError::InvalidGridAxis { axis, reason });
            if values.iter().any(|v| !v.is_finite()) {
                return fail("levels must be finite");
            }
            if values.windows(2).any(|w| matches!(w, [lo, hi] if lo >= hi)) {
                return fail("levels must be strictly increasing");
            }
        }
        let shape = levels.each_ref().map(Vec::len);
        // `coord` is called for `a < D` only, each axis checked non-empty (so no division by
        // zero); NaN never shows.
        let coord = |a: usize, k: usize| {
            let below: usize = shape.iter().take(a).product();
            levels
                .get(a)
                .and_then(|axis| axis.get((k / below) % axis.len()))
                .copied()
                .unwrap_or(f64::NAN)
        };
        Self::from_axes_fn(len, Some(shape), coord, crate::centres::heap)
    }
}
/// The node count of a grid with `levels` per axis: an axis without levels is
/// [`RbfError::InvalidGridAxis`], a product above [`MAX_NODES`](crate::MAX_NODES)
/// [`RbfError::TooLarge`] (the product in `u128`, saturating, so any `usize` levels are
/// reported exactly or as `u128::MAX`).
fn grid_nodes(levels: impl Iterator<Item = usize>) -> Result<usize, RbfError> {
    let mut nodes: u128 = 1;
    for (axis, m) in levels.enumerate() {
        if m == 0 {
            return Err(RbfError::InvalidGridAxis {
                axis,
                reason: "levels must be >= 1",
            });
        }
        nodes = nodes.saturating_mul(m as u128);
    }
    check_nodes("grid nodes (product of the axes' levels)", nodes)
}
