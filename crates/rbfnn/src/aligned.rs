//! `f64` buffers that start on a 64-byte boundary (heap storage: feature `alloc`).

use alloc::vec;
use alloc::vec::Vec;

use crate::RbfError;

/// Bytes of one AVX-512 vector, and of a cache line.
const ALIGN_BYTES: usize = 64;

/// Slack elements that let the values start on an [`ALIGN_BYTES`] boundary.
const ALIGN_SLACK: usize = ALIGN_BYTES / core::mem::size_of::<f64>() - 1;

/// A fixed-length `f64` buffer whose first value sits on a 64-byte boundary: the arrays the
/// kernels stream (centre axes, `−1/b²`, weight rows) then split into whole cache lines, and
/// no 512-bit load or store straddles two (on Sapphire Rapids a straddling access costs a
/// second load or store cycle: with the 16-byte alignment of `malloc` the paper's weight pass
/// was ≈ 30 % slower).
///
/// Safe code only: `ALIGN_SLACK` spare values and the offset of the first aligned one,
/// recomputed for every new allocation (a clone is one).
///
/// The default [`Storage`](crate::Storage) of centres, networks and weight blocks.
#[derive(Debug)]
pub struct AlignedVec {
    buf: Vec<f64>,
    start: usize,
    len: usize,
}

impl AlignedVec {
    /// `values`, copied into an aligned buffer.
    pub(crate) fn from_slice(values: &[f64]) -> Self {
        let mut v = Self::zeros(values.len());
        v.as_mut_slice().copy_from_slice(values);
        v
    }

    /// `values`, copied into an aligned buffer, or [`RbfError::OutOfMemory`] naming `what`.
    pub(crate) fn try_from_slice(values: &[f64], what: &'static str) -> Result<Self, RbfError> {
        let mut v = Self::try_zeros(values.len(), what)?;
        v.as_mut_slice().copy_from_slice(values);
        Ok(v)
    }

    /// `len` zeros.
    ///
    /// # Panics
    /// If the allocation fails or its size overflows, like `vec!` (a size that overflows
    /// saturates, which `vec!` refuses as a capacity overflow).
    pub(crate) fn zeros(len: usize) -> Self {
        let buf = vec![0.0; len.saturating_add(ALIGN_SLACK)];
        Self::aligned(buf, len)
    }

    /// `len` zeros, or [`RbfError::OutOfMemory`] naming `what` if they cannot be allocated
    /// (`try_reserve`: for sizes that come from user input).
    pub(crate) fn try_zeros(len: usize, what: &'static str) -> Result<Self, RbfError> {
        let total = len.saturating_add(ALIGN_SLACK);
        let mut buf = Vec::new();
        buf.try_reserve_exact(total)
            .map_err(|_| RbfError::OutOfMemory {
                what,
                bytes: total as u128 * core::mem::size_of::<f64>() as u128,
            })?;
        buf.resize(total, 0.0);
        Ok(Self::aligned(buf, len))
    }

    /// `buf` (`len + ALIGN_SLACK` values) with its first aligned value located.
    fn aligned(buf: Vec<f64>, len: usize) -> Self {
        // `align_offset` may in principle decline (usize::MAX): the values are then merely
        // unaligned, which costs speed only.
        let start = buf.as_ptr().align_offset(ALIGN_BYTES);
        let start = if start <= ALIGN_SLACK { start } else { 0 };
        Self { buf, start, len }
    }

    /// The values.
    #[inline]
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        // In range: `buf` has `len + ALIGN_SLACK` values and `start ≤ ALIGN_SLACK`.
        self.buf
            .get(self.start..self.start + self.len)
            .unwrap_or_default()
    }

    /// The values, mutable.
    #[inline]
    pub fn as_mut_slice(&mut self) -> &mut [f64] {
        // In range, as in `as_slice`.
        self.buf
            .get_mut(self.start..self.start + self.len)
            .unwrap_or_default()
    }
}

impl AsRef<[f64]> for AlignedVec {
    #[inline]
    fn as_ref(&self) -> &[f64] {
        self.as_slice()
    }
}

impl AsMut<[f64]> for AlignedVec {
    #[inline]
    fn as_mut(&mut self) -> &mut [f64] {
        self.as_mut_slice()
    }
}

/// A buffer for a basis vector `φ` (or any `f64` values the kernels stream) whose first
/// value sits on a 64-byte boundary; it dereferences to `[f64]`, so it goes wherever a
/// `&mut [f64]` does. The kernels take any alignment, but on AVX-512 a `φ` that straddles
/// cache lines splits every vector load and store of it: the paper's fused step on the grid
/// path was 6–12 % slower with a `Vec` that happened to start 32 bytes past a boundary.
#[derive(Debug, Clone, PartialEq)]
pub struct BasisBuffer(AlignedVec);

impl BasisBuffer {
    /// `len` zeros.
    ///
    /// # Panics
    /// If the allocation fails or its size overflows, like `vec!`.
    #[must_use]
    pub fn zeros(len: usize) -> Self {
        Self(AlignedVec::zeros(len))
    }
}

impl core::ops::Deref for BasisBuffer {
    type Target = [f64];

    fn deref(&self) -> &[f64] {
        self.0.as_slice()
    }
}

impl core::ops::DerefMut for BasisBuffer {
    fn deref_mut(&mut self) -> &mut [f64] {
        self.0.as_mut_slice()
    }
}

impl Clone for AlignedVec {
    fn clone(&self) -> Self {
        Self::from_slice(self.as_slice())
    }
}

impl PartialEq for AlignedVec {
    fn eq(&self, other: &Self) -> bool {
        self.as_slice() == other.as_slice()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_start_aligned_and_survive_clone() {
        for len in [0usize, 1, 7, 8, 9, 100, 2560] {
            let values: Vec<f64> = (0..len).map(|i| i as f64 - 3.5).collect();
            let v = AlignedVec::from_slice(&values);
            let copy = v.clone();
            for buf in [&v, &copy] {
                assert_eq!(buf.as_slice(), &values[..]);
                assert_eq!(
                    buf.as_slice().as_ptr() as usize % ALIGN_BYTES,
                    0,
                    "len {len}"
                );
            }
            assert_eq!(copy, v);
            let phi = BasisBuffer::zeros(len);
            assert_eq!((phi.len(), phi.as_ptr() as usize % ALIGN_BYTES), (len, 0));
        }
    }
}
