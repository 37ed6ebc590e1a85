//! Node centres `c_k ∈ ℝ^D` in a structure-of-arrays layout.

#[cfg(feature = "alloc")]
use crate::AlignedVec;
use crate::{RbfError, Storage, centres_len, padded_nodes};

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

/// The caller's storage of the given length, or [`RbfError::LengthMismatch`] naming `what`.
pub(crate) fn provided<S: Storage>(
    what: &'static str,
    storage: S,
) -> impl FnOnce(usize) -> Result<S, RbfError> {
    move |len| crate::check_len(what, len, storage.as_ref().len()).map(|()| storage)
}

/// The centres `c_0 … c_{L−1}` of an RBF network over `ℝ^D` (at most [`MAX_NODES`]), their
/// values in `S` ([`Storage`]: with `alloc`, a heap [`AlignedVec`] by default).
///
/// # Layout
/// Structure of arrays: axis `a` of every node is one contiguous array, padded with zeros to
/// a multiple of the widest vector (8 lanes), so the kernel loads `c_{k..k+8}[a]` as one
/// vector. Node `k`'s axis `a` sits at flat index `a·stride + k`; the storage holds
/// [`centres_len`]`(D, L)` values.
///
/// # Builders
/// [`Centres::grid`] (tensor grid; see there for the node ordering), [`Centres::from_points`]
/// (an explicit list), [`Centres::latin_hypercube`] (seeded, reproducible), each allocating
/// (feature `alloc`); [`Centres::grid_in`] and [`Centres::from_points_in`] into the
/// caller's storage (no allocation).
///
/// # Serde
/// A grid serialises as its per-axis levels (`{"kind":"Grid","levels":[[..],..]}`), any other
/// set as its axes (`{"kind":"Points","axes":[[..],..]}`); loading validates both.
#[derive(Debug, Clone, PartialEq)]
pub struct Centres<
    const D: usize,
    #[cfg(feature = "alloc")] S: Storage = AlignedVec,
    #[cfg(not(feature = "alloc"))] S: Storage,
> {
    len: usize,
    stride: usize,
    /// 64-byte aligned (heap storage), so each vector load of 8 nodes' coordinates is one
    /// cache line.
    coords: S,
    /// The levels per axis if the centres are a tensor grid; level `j` of axis `a` is the
    /// coordinate `a` of node `j·Π_{b<a} m_b`.
    grid: Option<[usize; D]>,
}

impl<const D: usize, S: Storage> Centres<D, S> {
    /// Centres at the given points, in the given order, in `storage` ([`centres_len`]`(D,
    /// points.len())` values, overwritten).
    ///
    /// # Errors
    /// As [`Centres::from_points`], and [`RbfError::LengthMismatch`] for storage of the
    /// wrong length.
    pub fn from_points_in(points: &[[f64; D]], storage: S) -> Result<Self, RbfError> {
        Self::points_with(points, provided("centre storage", storage))
    }

    /// [`Centres::from_points_in`] with the storage made by `storage(len)`.
    pub(crate) fn points_with(
        points: &[[f64; D]],
        storage: impl FnOnce(usize) -> Result<S, RbfError>,
    ) -> Result<Self, RbfError> {
        if let Some(index) = points.as_flattened().iter().position(|v| !v.is_finite()) {
            return Err(RbfError::NonFinite {
                what: "centre coordinate",
                index,
            });
        }
        // `coord` is called for `k < points.len()` and `a < D` only; NaN never shows.
        let coord = |a: usize, k: usize| {
            points
                .get(k)
                .and_then(|p| p.get(a))
                .copied()
                .unwrap_or(f64::NAN)
        };
        Self::from_axes_fn(points.len(), None, coord, storage)
    }

    /// Builds the padded arrays from `coord(axis, node)` (inputs already validated finite)
    /// in the storage `storage(centres_len(D, len))`, called only after `len` has been
    /// checked against [`MAX_NODES`], so nothing is allocated for a refused size.
    pub(crate) fn from_axes_fn(
        len: usize,
        grid: Option<[usize; D]>,
        coord: impl Fn(usize, usize) -> f64,
        storage: impl FnOnce(usize) -> Result<S, RbfError>,
    ) -> Result<Self, RbfError> {
        if len == 0 || D == 0 {
            return Err(RbfError::NodeCount { what: "is zero" });
        }
        check_nodes("centres", len as u128)?;
        let stride = padded_nodes(len);
        let mut coords = storage(centres_len(D, len))?;
        for (a, axis) in coords.as_mut().chunks_exact_mut(stride).enumerate() {
            let (values, padding) = axis.split_at_mut(len);
            for (k, c) in values.iter_mut().enumerate() {
                *c = coord(a, k);
            }
            padding.fill(0.0);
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
        if a >= D {
            return None;
        }
        let start = a * self.stride;
        self.coords.as_ref().get(start..start + self.len)
    }

    /// Centre `c_k`; `None` if `k ≥ L`.
    #[must_use]
    pub fn point(&self, k: usize) -> Option<[f64; D]> {
        if k >= self.len {
            return None;
        }
        let mut c = [0.0; D];
        for (c, axis) in c
            .iter_mut()
            .zip(self.coords.as_ref().chunks_exact(self.stride))
        {
            *c = *axis.get(k)?;
        }
        Some(c)
    }

    /// The number of levels of each axis if these centres are a tensor grid (see
    /// [`Centres::grid`]).
    #[must_use]
    pub fn grid_shape(&self) -> Option<[usize; D]> {
        self.grid
    }

    /// Level `j` of axis `a` if these centres are a tensor grid and it has one; `None`
    /// otherwise.
    #[must_use]
    pub fn grid_level(&self, a: usize, j: usize) -> Option<f64> {
        let shape = self.grid?;
        if j >= *shape.get(a)? {
            return None;
        }
        let below: usize = shape.iter().take(a).product();
        self.coords
            .as_ref()
            .get(a * self.stride + j * below)
            .copied()
    }

    /// The padded SoA array (`D·stride` values) and its stride.
    pub(crate) fn padded(&self) -> (&[f64], usize) {
        (self.coords.as_ref(), self.stride)
    }
}

#[cfg(feature = "alloc")]
impl<const D: usize> Centres<D> {
    /// Centres at the given points, in the given order.
    ///
    /// # Errors
    /// [`RbfError::NodeCount`] for an empty list, [`RbfError::TooLarge`] for more than
    /// [`MAX_NODES`] points, [`RbfError::NonFinite`] for a non-finite coordinate (index
    /// `k·D + a`), [`RbfError::OutOfMemory`] if the centres cannot be allocated.
    pub fn from_points(points: &[[f64; D]]) -> Result<Self, RbfError> {
        Self::points_with(points, heap)
    }
}

/// Heap storage of `len` values for centre coordinates.
#[cfg(feature = "alloc")]
pub(crate) fn heap(len: usize) -> Result<AlignedVec, RbfError> {
    AlignedVec::try_zeros(len, "centre coordinates")
}

#[cfg(feature = "serde")]
mod serde_impl {
    use alloc::vec::Vec;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::{Centres, heap};
    use crate::{RbfError, Storage};

    /// Serialised form of [`Centres`].
    #[derive(Serialize, Deserialize)]
    #[serde(tag = "kind")]
    enum CentresRepr {
        /// Tensor grid: the levels of each axis.
        Grid { levels: Vec<Vec<f64>> },
        /// Explicit: axis `a` of node `k` is `axes[a][k]`.
        Points { axes: Vec<Vec<f64>> },
    }

    impl<const D: usize, S: Storage> Serialize for Centres<D, S> {
        fn serialize<Z: Serializer>(&self, serializer: Z) -> Result<Z::Ok, Z::Error> {
            let repr = match self.grid {
                Some(shape) => CentresRepr::Grid {
                    levels: shape
                        .iter()
                        .enumerate()
                        .map(|(a, &m)| (0..m).filter_map(|j| self.grid_level(a, j)).collect())
                        .collect(),
                },
                None => CentresRepr::Points {
                    axes: (0..D)
                        .filter_map(|a| self.axis(a).map(<[f64]>::to_vec))
                        .collect(),
                },
            };
            repr.serialize(serializer)
        }
    }

    impl<'de, const D: usize> Deserialize<'de> for Centres<D> {
        fn deserialize<Z: Deserializer<'de>>(deserializer: Z) -> Result<Self, Z::Error> {
            from_repr(CentresRepr::deserialize(deserializer)?).map_err(serde::de::Error::custom)
        }
    }

    fn from_repr<const D: usize>(repr: CentresRepr) -> Result<Centres<D>, RbfError> {
        let check_dim = |n: usize| crate::check_len("centre axes", D, n);
        match repr {
            CentresRepr::Grid { levels } => {
                let n = levels.len();
                let levels: [Vec<f64>; D] =
                    levels.try_into().map_err(|_| RbfError::LengthMismatch {
                        what: "centre axes",
                        expected: D,
                        got: n,
                    })?;
                Centres::grid_from_levels(levels)
            }
            CentresRepr::Points { axes } => {
                check_dim(axes.len())?;
                let len = axes.first().map_or(0, Vec::len);
                for axis in &axes {
                    crate::check_len("centre axis", len, axis.len())?;
                }
                crate::check_finite("centre coordinate", axes.concat().as_slice())?;
                // `coord` is called for `a < D` and `k < len` only; NaN never shows.
                let coord = |a: usize, k: usize| {
                    axes.get(a)
                        .and_then(|axis| axis.get(k))
                        .copied()
                        .unwrap_or(f64::NAN)
                };
                Centres::from_axes_fn(len, None, coord, heap)
            }
        }
    }
}
