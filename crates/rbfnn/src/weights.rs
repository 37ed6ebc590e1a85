//! Weight blocks in the Ge–Lee layout: one weight vector of length L per output entry.

use serde::{Deserialize, Serialize};

use crate::adapt::{AdaptLaw, Gain, check_dt};
use crate::kernel::{Kernel, dispatch, ops};
use crate::{RbfError, check_finite, check_len};

/// Node chunk for per-node (diagonal-gain) coefficients, kept on the stack.
const COEFF_CHUNK: usize = 64;

/// The weights of one estimated quantity in the Ge–Lee layout: `outputs` vectors
/// `w_0 … w_{outputs−1}` of length L, with estimate `ŷ_i = w_iᵀ φ(Z)`. An n×n matrix such as
/// M̂ is a block of n² outputs (entry `(r, c)` is output `r·n + c`, row-major, by the
/// caller's convention), an n-vector such as Ĝ a block of n.
///
/// Stored row-major (`w_i` contiguous). Serialises as `{outputs, nodes, weights}` with the
/// flat row-major weights; the instruction set is chosen again on loading.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(try_from = "BlockRepr", into = "BlockRepr")]
pub struct WeightBlock {
    outputs: usize,
    nodes: usize,
    w: Vec<f64>,
    kernel: Kernel,
}

/// Equal shapes and weights (the instruction set is not compared).
impl PartialEq for WeightBlock {
    fn eq(&self, other: &Self) -> bool {
        (self.outputs, self.nodes) == (other.outputs, other.nodes) && self.w == other.w
    }
}

impl WeightBlock {
    /// All weights zero (the paper's initial condition).
    ///
    /// # Panics
    /// If `outputs·nodes` overflows `usize` or cannot be allocated, like `vec!`.
    #[must_use]
    pub fn zeros(outputs: usize, nodes: usize) -> Self {
        Self {
            outputs,
            nodes,
            w: vec![0.0; outputs.saturating_mul(nodes)],
            kernel: Kernel::detect(),
        }
    }

    /// A block with the given row-major weights (`weights[i·nodes + k]` = `w_i[k]`).
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] if `weights.len() != outputs·nodes`,
    /// [`RbfError::NonFinite`] for a non-finite weight.
    pub fn from_weights(outputs: usize, nodes: usize, weights: Vec<f64>) -> Result<Self, RbfError> {
        let expected = outputs.checked_mul(nodes).ok_or(RbfError::NodeCount {
            what: "overflows usize",
        })?;
        check_len("weights", expected, weights.len())?;
        check_finite("weights", &weights)?;
        Ok(Self {
            outputs,
            nodes,
            w: weights,
            kernel: Kernel::detect(),
        })
    }

    /// The same block on another instruction set.
    #[must_use]
    pub fn with_kernel(mut self, kernel: Kernel) -> Self {
        self.kernel = kernel;
        self
    }

    /// The instruction set in use.
    #[must_use]
    pub fn kernel(&self) -> Kernel {
        self.kernel
    }

    /// Number of outputs (weight vectors).
    #[must_use]
    pub fn outputs(&self) -> usize {
        self.outputs
    }

    /// Number of nodes L (length of each weight vector).
    #[must_use]
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// `w_output`.
    ///
    /// # Panics
    /// If `output >= outputs()` (an index, like slice indexing).
    #[must_use]
    pub fn weights(&self, output: usize) -> &[f64] {
        &self.w[output * self.nodes..(output + 1) * self.nodes]
    }

    /// All weights, row-major.
    #[must_use]
    pub fn as_slice(&self) -> &[f64] {
        &self.w
    }

    /// `‖W‖_F = (Σ_i Σ_k w_i[k]²)^½`.
    #[must_use]
    pub fn norm(&self) -> f64 {
        self.w.iter().map(|w| w * w).sum::<f64>().sqrt()
    }

    /// `out[i] = w_iᵀ φ`.
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] for `phi` or `out` of the wrong length,
    /// [`RbfError::NonFinite`] for a non-finite `φ`.
    pub fn predict_into(&self, phi: &[f64], out: &mut [f64]) -> Result<(), RbfError> {
        check_len("phi", self.nodes, phi.len())?;
        check_len("out", self.outputs, out.len())?;
        check_finite("phi", phi)?;
        let nodes = self.nodes.max(1);
        dispatch!(self.kernel, |s| {
            for (o, w) in out.iter_mut().zip(self.w.chunks_exact(nodes)) {
                *o = ops::dot(s, w, phi);
            }
        });
        Ok(())
    }

    /// One step of `ẇ_i = −Γ(φ s_i + σ w_i)` over `dt` (see [`AdaptLaw`]), for all outputs.
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] for `phi`, `signals` or a diagonal gain of the wrong
    /// length, [`RbfError::NonFinite`] for a non-finite `φ` or signal,
    /// [`RbfError::InvalidParameter`] for an invalid law or `dt ≤ 0`. Weights are unchanged
    /// on error.
    pub fn adapt(
        &mut self,
        phi: &[f64],
        signals: &[f64],
        law: &AdaptLaw,
        dt: f64,
    ) -> Result<(), RbfError> {
        self.check_step(phi, signals, law, dt)?;
        check_finite("phi", phi)?;
        self.step_unchecked(phi, signals, law, dt, None);
        Ok(())
    }

    /// Fused [`WeightBlock::predict_into`] and [`WeightBlock::adapt`] in one pass over the
    /// weights: `out[i] = w_iᵀ φ` with the weights **before** the update, then the update.
    ///
    /// # Errors
    /// As [`WeightBlock::adapt`], plus `out` of the wrong length.
    pub fn predict_adapt(
        &mut self,
        phi: &[f64],
        signals: &[f64],
        law: &AdaptLaw,
        dt: f64,
        out: &mut [f64],
    ) -> Result<(), RbfError> {
        self.check_step(phi, signals, law, dt)?;
        check_len("out", self.outputs, out.len())?;
        check_finite("phi", phi)?;
        self.step_unchecked(phi, signals, law, dt, Some(out));
        Ok(())
    }

    /// Everything [`WeightBlock::adapt`] checks except `φ`'s values.
    pub(crate) fn check_step(
        &self,
        phi: &[f64],
        signals: &[f64],
        law: &AdaptLaw,
        dt: f64,
    ) -> Result<(), RbfError> {
        check_len("phi", self.nodes, phi.len())?;
        check_len("signals", self.outputs, signals.len())?;
        law.validate(Some(self.nodes))?;
        check_dt(dt)?;
        check_finite("signals", signals)
    }

    /// The update, with the arguments already checked; predictions into `out` if given.
    pub(crate) fn step_unchecked(
        &mut self,
        phi: &[f64],
        signals: &[f64],
        law: &AdaptLaw,
        dt: f64,
        mut out: Option<&mut [f64]>,
    ) {
        let (kernel, nodes) = (self.kernel, self.nodes);
        // `max(1)`: a block of zero nodes has no weights to visit (`chunks` needs a size).
        let row_len = nodes.max(1);
        match &law.gain {
            Gain::Scalar(gamma) => {
                let c = law.coefficients(*gamma, dt);
                let rows = self.w.chunks_exact_mut(row_len).zip(signals);
                dispatch!(kernel, |s| {
                    for (i, (w, &signal)) in rows.enumerate() {
                        let y = ops::dot_update(s, w, phi, c.decay, -c.step * signal);
                        if let Some(out) = out.as_deref_mut() {
                            out[i] = y;
                        }
                    }
                });
            }
            Gain::Diagonal(gamma) => {
                if let Some(out) = out.as_deref_mut() {
                    out.fill(0.0);
                }
                let w = &mut self.w;
                // The coefficients of a chunk of nodes are computed once for all outputs.
                dispatch!(kernel, |s| {
                    let (mut decay, mut g) = ([0.0; COEFF_CHUNK], [0.0; COEFF_CHUNK]);
                    for start in (0..nodes).step_by(COEFF_CHUNK) {
                        let end = (start + COEFF_CHUNK).min(nodes);
                        let n = end - start;
                        for (j, k) in (start..end).enumerate() {
                            let c = law.coefficients(gamma[k], dt);
                            decay[j] = c.decay;
                            g[j] = -c.step * phi[k];
                        }
                        let rows = w.chunks_exact_mut(row_len).zip(signals);
                        for (i, (w, &signal)) in rows.enumerate() {
                            let y = ops::dot_update_per_node(
                                s,
                                &mut w[start..end],
                                &phi[start..end],
                                &decay[..n],
                                &g[..n],
                                signal,
                            );
                            if let Some(out) = out.as_deref_mut() {
                                out[i] += y;
                            }
                        }
                    }
                });
            }
        }
    }
}

/// Serialised form of [`WeightBlock`].
#[derive(Serialize, Deserialize)]
struct BlockRepr {
    outputs: usize,
    nodes: usize,
    weights: Vec<f64>,
}

impl From<WeightBlock> for BlockRepr {
    fn from(b: WeightBlock) -> Self {
        Self {
            outputs: b.outputs,
            nodes: b.nodes,
            weights: b.w,
        }
    }
}

impl TryFrom<BlockRepr> for WeightBlock {
    type Error = RbfError;

    fn try_from(r: BlockRepr) -> Result<Self, RbfError> {
        WeightBlock::from_weights(r.outputs, r.nodes, r.weights)
    }
}
