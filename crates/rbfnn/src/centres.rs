//! Node centres `c_k ∈ ℝ^D` in a structure-of-arrays layout.

use serde::{Deserialize, Serialize};

use crate::RbfError;
use crate::aligned::AlignedVec;
use crate::kernel::ops::MAX_LANES;

/// The most nodes a set of centres may have: 2²⁰ = 1,048,576. Every builder checks its node
/// count against it before allocating anything (a grid's count is the product of its axes'
/// levels, so a few small numbers can ask for exabytes: 100 levels on each of 9 axes are
/// 10¹⁸ nodes). Larger networks are beyond any control loop this crate serves: one basis
/// evaluation of 2²⁰ nodes alone takes about a millisecond.
pub const MAX_NODES: usize = 1 << 20;

/// `Ok(n)` if `n ≤ MAX_NODES` nodes (`what` names the count), else [`RbfError::TooLarge`].
pub(crate) fn check_nodes(what: &'static str, n: u128) -> Result<usize, RbfError> {
    match usize::try_from(n) {
        Ok(n) if n <= MAX_NODES => Ok(n),
        _ => Err(RbfError::TooLarge {
            what,
            value: n,
            limit: MAX_NODES as u128,
        }),
    }
}

/// The centres `c_0 … c_{L−1}` of an RBF network over `ℝ^D` (at most [`MAX_NODES`]).
///
/// # Layout
/// Structure of arrays: axis `a` of every node is one contiguous array, padded with zeros to
/// a multiple of the widest vector (8 lanes), so the kernel loads `c_{k..k+8}[a]` as one
/// vector. Node `k`'s axis `a` sits at flat index `a·stride + k`.
///
/// # Builders
/// [`Centres::grid`] (tensor grid; see there for the node ordering), [`Centres::from_points`]
/// (an explicit list), [`Centres::latin_hypercube`] (seeded, reproducible).
///
/// # Serde
/// A grid serialises as its per-axis levels (`{"kind":"Grid","levels":[[..],..]}`), any other
/// set as its axes (`{"kind":"Points","axes":[[..],..]}`); loading validates both.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "CentresRepr", into = "CentresRepr")]
pub struct Centres<const D: usize> {
    len: usize,
    stride: usize,
    /// 64-byte aligned, so each vector load of 8 nodes' coordinates is one cache line.
    coords: AlignedVec,
    grid: Option<Vec<Vec<f64>>>,
}

impl<const D: usize> Centres<D> {
    /// Centres at the given points, in the given order.
    ///
    /// # Errors
    /// [`RbfError::NodeCount`] for an empty list, [`RbfError::TooLarge`] for more than
    /// [`MAX_NODES`] points, [`RbfError::NonFinite`] for a non-finite coordinate (index
    /// `k·D + a`), [`RbfError::OutOfMemory`] if the centres cannot be allocated.
    pub fn from_points(points: &[[f64; D]]) -> Result<Self, RbfError> {
        if let Some(index) = points.as_flattened().iter().position(|v| !v.is_finite()) {
            return Err(RbfError::NonFinite {
                what: "centre coordinate",
                index,
            });
        }
        Self::from_axes_fn(points.len(), None, |a, k| points[k][a])
    }

    /// Builds the padded arrays from `coord(axis, node)`; inputs already validated finite.
    /// Checks `len` against [`MAX_NODES`] before allocating.
    pub(crate) fn from_axes_fn(
        len: usize,
        grid: Option<Vec<Vec<f64>>>,
        coord: impl Fn(usize, usize) -> f64,
    ) -> Result<Self, RbfError> {
        if len == 0 || D == 0 {
            return Err(RbfError::NodeCount { what: "is zero" });
        }
        check_nodes("centres", len as u128)?;
        let stride = len.div_ceil(MAX_LANES) * MAX_LANES;
        // `stride ≤ MAX_NODES`: `D` would have to exceed 2⁴⁴ to overflow.
        let total = stride.saturating_mul(D);
        let mut coords = AlignedVec::try_zeros(total, "centre coordinates")?;
        for (a, axis) in coords.as_mut_slice().chunks_exact_mut(stride).enumerate() {
            for (k, c) in axis[..len].iter_mut().enumerate() {
                *c = coord(a, k);
            }
        }
        Ok(Self {
            len,
            stride,
            coords,
            grid,
        })
    }

    /// Number of nodes L.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether L = 0 (never: every builder rejects an empty set).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Axis `a` of every node, `[c_0[a], …, c_{L−1}[a]]` (unpadded); `None` if `a ≥ D`.
    #[must_use]
    pub fn axis(&self, a: usize) -> Option<&[f64]> {
        (a < D).then(|| &self.coords.as_slice()[a * self.stride..a * self.stride + self.len])
    }

    /// Centre `c_k`; `None` if `k ≥ L`.
    #[must_use]
    pub fn point(&self, k: usize) -> Option<[f64; D]> {
        (k < self.len)
            .then(|| core::array::from_fn(|a| self.coords.as_slice()[a * self.stride + k]))
    }

    /// The per-axis levels if these centres are a tensor grid (see [`Centres::grid`]).
    #[must_use]
    pub fn grid_levels(&self) -> Option<&[Vec<f64>]> {
        self.grid.as_deref()
    }

    /// The padded SoA array (`D·stride` values) and its stride.
    pub(crate) fn padded(&self) -> (&[f64], usize) {
        (self.coords.as_slice(), self.stride)
    }
}

/// Serialised form of [`Centres`].
#[derive(Serialize, Deserialize)]
#[serde(tag = "kind")]
enum CentresRepr {
    /// Tensor grid: the levels of each axis.
    Grid { levels: Vec<Vec<f64>> },
    /// Explicit: axis `a` of node `k` is `axes[a][k]`.
    Points { axes: Vec<Vec<f64>> },
}

impl<const D: usize> From<Centres<D>> for CentresRepr {
    fn from(c: Centres<D>) -> Self {
        match c.grid {
            Some(levels) => CentresRepr::Grid { levels },
            None => CentresRepr::Points {
                axes: (0..D)
                    .filter_map(|a| c.axis(a).map(<[f64]>::to_vec))
                    .collect(),
            },
        }
    }
}

impl<const D: usize> TryFrom<CentresRepr> for Centres<D> {
    type Error = RbfError;

    fn try_from(repr: CentresRepr) -> Result<Self, RbfError> {
        let check_dim = |n: usize| crate::check_len("centre axes", D, n);
        match repr {
            CentresRepr::Grid { levels } => {
                check_dim(levels.len())?;
                let levels: [Vec<f64>; D] = core::array::from_fn(|a| levels[a].clone());
                Centres::grid_from_levels(levels)
            }
            CentresRepr::Points { axes } => {
                check_dim(axes.len())?;
                let len = axes.first().map_or(0, Vec::len);
                for axis in &axes {
                    crate::check_len("centre axis", len, axis.len())?;
                }
                crate::check_finite("centre coordinate", axes.concat().as_slice())?;
                Centres::from_axes_fn(len, None, |a, k| axes[a][k])
            }
        }
    }
}
