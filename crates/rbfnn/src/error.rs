//! The crate's error type.

use crate::kernel::Isa;

/// Everything that can go wrong in `rbfnn`. Each variant names the quantity at fault.
///
/// No function of this crate panics on user input; it returns one of these instead.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RbfError {
    /// Two sizes that must agree do not.
    #[error("length mismatch for {what}: expected {expected}, got {got}")]
    LengthMismatch {
        /// The argument or field whose length is wrong (e.g. `"out"`, `"signals"`).
        what: &'static str,
        /// The length it must have.
        expected: usize,
        /// The length it has.
        got: usize,
    },
    /// A number that must be finite is NaN or infinite.
    #[error("{what} is not finite (index {index})")]
    NonFinite {
        /// The argument or field holding the value (e.g. `"z"`, `"centre coordinate"`).
        what: &'static str,
        /// Flat index of the offending value in that argument.
        index: usize,
    },
    /// A Gaussian width b_k is not a positive finite number.
    #[error("width of node {node} is {value}; widths must be positive and finite")]
    InvalidWidth {
        /// Node index (0 for [`Widths::Uniform`](crate::Widths::Uniform)).
        node: usize,
        /// The rejected value.
        value: f64,
    },
    /// A parameter is outside its admissible range.
    #[error("{what} = {value} violates: {rule}")]
    InvalidParameter {
        /// The parameter (e.g. `"gain"`, `"sigma"`, `"dt"`, `"ridge"`).
        what: &'static str,
        /// The rejected value.
        value: f64,
        /// The rule it breaks (e.g. `"> 0 and finite"`).
        rule: &'static str,
    },
    /// A grid axis is malformed (no levels, or `lo > hi`, or `lo == hi` with several levels).
    #[error("grid axis {axis}: {reason}")]
    InvalidGridAxis {
        /// The axis index.
        axis: usize,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// A network would have no node.
    #[error("node count {what}")]
    NodeCount {
        /// `"is zero"`.
        what: &'static str,
    },
    /// A size computed from the input exceeds its documented limit (e.g. the node count of
    /// a grid, [`MAX_NODES`](crate::MAX_NODES)); checked before anything is allocated.
    #[error("{what} = {value} exceeds the limit of {limit}")]
    TooLarge {
        /// The quantity (e.g. `"grid nodes (product of the axes' levels)"`).
        what: &'static str,
        /// Its value (exact; saturated at `u128::MAX` for a product that overflows even that).
        value: u128,
        /// The limit it exceeds.
        limit: u128,
    },
    /// An allocation within the limits failed (the machine has not that much memory free).
    #[error("cannot allocate {bytes} bytes for {what}")]
    OutOfMemory {
        /// What the memory was for (e.g. `"centre coordinates"`).
        what: &'static str,
        /// The size requested.
        bytes: u128,
    },
    /// The requested instruction set is not available on this CPU (or this target).
    #[error("instruction set {0:?} is not available on this machine")]
    UnsupportedIsa(Isa),
    /// The normal equations of a least-squares fit are not positive definite
    /// (use a ridge parameter > 0, or the QR solver).
    #[error("normal equations are not positive definite; use ridge > 0 or the QR solver")]
    Singular,
}
