//! Where networks and weight blocks keep their values.

/// The `f64` values of a [`Centres`](crate::Centres), an [`RbfNet`](crate::RbfNet)'s
/// `−1/b²` or a [`WeightBlock`](crate::WeightBlock): any owned or borrowed slice of `f64`.
///
/// With `alloc` the default is [`AlignedVec`](crate::AlignedVec), a heap buffer on a 64-byte
/// boundary, and the plain builders (`Centres::grid`, `RbfNet::new`, `WeightBlock::zeros`)
/// allocate it. Without `alloc` the caller provides the buffer to the `*_in` builders
/// ([`Centres::grid_in`](crate::Centres::grid_in), [`RbfNet::new_in`](crate::RbfNet::new_in),
/// [`WeightBlock::from_storage`](crate::WeightBlock::from_storage)), e.g. a
/// `&'static mut [f64]` or a `&mut [f64]` into an array of a `#[repr(align(64))]` struct:
/// the kernels take any alignment, but run fastest on 64-byte boundaries (see the README,
/// *Layout*). The lengths each one needs: [`centres_len`] for centres, [`padded_nodes`] for a
/// network's `−1/b²`, `outputs × nodes` for a block.
pub trait Storage: AsRef<[f64]> + AsMut<[f64]> {}

impl<T: AsRef<[f64]> + AsMut<[f64]> + ?Sized> Storage for T {}

/// Nodes rounded up to a multiple of the widest vector (8 lanes): the length of each axis
/// of the centres and of an [`RbfNet`](crate::RbfNet)'s `−1/b²` storage.
///
/// ```
/// assert_eq!(rbfnn::padded_nodes(256), 256);
/// assert_eq!(rbfnn::padded_nodes(250), 256);
/// ```
#[must_use]
pub const fn padded_nodes(nodes: usize) -> usize {
    nodes
        .div_ceil(crate::kernel::ops::MAX_LANES)
        .saturating_mul(crate::kernel::ops::MAX_LANES)
}

/// The length of the storage of `nodes` centres in `ℝ^dim` (`dim` padded axes; saturating).
///
/// ```
/// // The paper's network: 256 nodes on 9 axes.
/// const COORDS: usize = rbfnn::centres_len(9, 256);
/// assert_eq!(COORDS, 2304);
/// ```
#[must_use]
pub const fn centres_len(dim: usize, nodes: usize) -> usize {
    dim.saturating_mul(padded_nodes(nodes))
}
