//! Gaussian widths `b_k`.

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

use crate::RbfError;

/// The widths `b_k` of `φ_k(Z) = exp(−‖Z − c_k‖² / b_k²)`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Widths {
    /// One width `b` for every node.
    Uniform(f64),
    /// `b_k` for node `k`; its length must equal the node count (feature `alloc`).
    #[cfg(feature = "alloc")]
    PerNode(Vec<f64>),
}

impl Widths {
    /// Checks the widths against a network of `nodes` nodes.
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] if a per-node list has the wrong length,
    /// [`RbfError::InvalidWidth`] (naming the node) if a width is not positive and finite.
    #[cfg_attr(
        not(feature = "alloc"),
        allow(unused_variables, reason = "per-node widths need alloc")
    )]
    pub fn validate(&self, nodes: usize) -> Result<(), RbfError> {
        let check = |node: usize, value: f64| {
            if value > 0.0 && value.is_finite() {
                Ok(())
            } else {
                Err(RbfError::InvalidWidth { node, value })
            }
        };
        match self {
            Widths::Uniform(b) => check(0, *b),
            #[cfg(feature = "alloc")]
            Widths::PerNode(b) => {
                crate::check_len("widths", nodes, b.len())?;
                b.iter().enumerate().try_for_each(|(k, &v)| check(k, v))
            }
        }
    }

    /// Width of node `k` (for a valid `PerNode`, `k < len`).
    #[must_use]
    #[cfg_attr(
        not(feature = "alloc"),
        allow(unused_variables, reason = "per-node widths need alloc")
    )]
    pub fn get(&self, k: usize) -> Option<f64> {
        match self {
            Widths::Uniform(b) => Some(*b),
            #[cfg(feature = "alloc")]
            Widths::PerNode(b) => b.get(k).copied(),
        }
    }
}
