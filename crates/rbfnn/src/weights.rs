//! Weight blocks in the Ge–Lee layout: one weight vector of length L per output entry.

#[cfg(feature = "alloc")]
use alloc::vec::Vec;

#[cfg(feature = "alloc")]
use crate::AlignedVec;
use crate::adapt::{AdaptLaw, Step, StepCoefficients, check_dt};
use crate::kernel::{Kernel, Simd, dispatch, ops};
use crate::{RbfError, Storage, check_finite, check_len, math};

/// Node chunk for per-node (diagonal-gain) coefficients, kept on the stack.
const COEFF_CHUNK: usize = 64;

/// The range of `|scale|` a scalar-gain step keeps (see [`WeightBlock`]); a step whose
/// decay would take the scale outside it folds the scale into the stored vectors instead.
/// Any range around 1 is exact to rounding; this one keeps the stored vectors within
/// 2^16 of the weights, and with a decay of `1 − 10⁻³` per step it folds once in about
/// 11,000 steps.
const SCALE_RANGE: core::ops::RangeInclusive<f64> = (1.0 / 65_536.0)..=65_536.0;

/// The weights of one estimated quantity in the Ge–Lee layout: `outputs` vectors
/// `w_0 … w_{outputs−1}` of length L, with estimate `ŷ_i = w_iᵀ φ(Z)`. An n×n matrix such as
/// M̂ is a block of n² outputs (entry `(r, c)` is output `r·n + c`, row-major, by the
/// caller's convention), an n-vector such as Ĝ a block of n.
///
/// Stored as one scale for the block times row-major vectors (`v_i` contiguous):
/// `w_i = scale · v_i`. The σ term of a scalar-gain step, `w ← d·w − h·φ s`, then changes
/// only the scale (`scale ← d·scale`, `v_i ← v_i − (h s_i / scale)·φ`), so each weight
/// costs two vector operations per step (the prediction and the update) instead of three;
/// the weight pass is bound by them and by its loads and stores. Every value this type
/// reports is a weight (`scale · v`, one rounding), never a stored value.
///
/// The stored vectors live in `S` ([`Storage`]: with `alloc`, a heap [`AlignedVec`] by
/// default; [`WeightBlock::from_storage`] takes the caller's, `outputs × nodes` values).
///
/// Serialises as `{outputs, nodes, weights}` with the flat row-major weights; the
/// instruction set is chosen again on loading.
#[derive(Debug, Clone)]
pub struct WeightBlock<
    #[cfg(feature = "alloc")] S: Storage = AlignedVec,
    #[cfg(not(feature = "alloc"))] S: Storage,
> {
    outputs: usize,
    nodes: usize,
    /// `w = scale · v`; `|scale|` in [`SCALE_RANGE`].
    scale: f64,
    v: S,
    kernel: Kernel,
}

/// Equal shapes and weights (the instruction set, the storage, and how the weights are split
/// into scale and vectors, are not compared).
impl<S: Storage, T: Storage> PartialEq<WeightBlock<T>> for WeightBlock<S> {
    fn eq(&self, other: &WeightBlock<T>) -> bool {
        (self.outputs, self.nodes) == (other.outputs, other.nodes) && self.iter().eq(other.iter())
    }
}

#[cfg(feature = "alloc")]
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
            scale: 1.0,
            v: AlignedVec::zeros(outputs.saturating_mul(nodes)),
            kernel: Kernel::detect(),
        }
    }

    /// A block with the given row-major weights (`weights[i·nodes + k]` = `w_i[k]`).
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] if `weights.len() != outputs·nodes`,
    /// [`RbfError::TooLarge`] if that product overflows `usize`, [`RbfError::NonFinite`] for
    /// a non-finite weight, [`RbfError::OutOfMemory`] if the block cannot be allocated.
    pub fn from_weights(outputs: usize, nodes: usize, weights: Vec<f64>) -> Result<Self, RbfError> {
        check_len("weights", block_len(outputs, nodes)?, weights.len())?;
        check_finite("weights", &weights)?;
        Ok(Self {
            outputs,
            nodes,
            scale: 1.0,
            v: AlignedVec::try_from_slice(&weights, "weights")?,
            kernel: Kernel::detect(),
        })
    }
}

impl<S: Storage> WeightBlock<S> {
    /// A block whose row-major weights are the values in `storage` (`storage[i·nodes + k]` =
    /// `w_i[k]`; zeros for the paper's initial condition): no allocation.
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] if `storage` does not hold `outputs·nodes` values,
    /// [`RbfError::TooLarge`] if that product overflows `usize`, [`RbfError::NonFinite`] for
    /// a non-finite weight.
    pub fn from_storage(outputs: usize, nodes: usize, storage: S) -> Result<Self, RbfError> {
        let expected = block_len(outputs, nodes)?;
        check_len("weights", expected, storage.as_ref().len())?;
        check_finite("weights", storage.as_ref())?;
        Ok(Self {
            outputs,
            nodes,
            scale: 1.0,
            v: storage,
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

    /// `w_output[node]`, or `None` past the block.
    #[must_use]
    pub fn weight(&self, output: usize, node: usize) -> Option<f64> {
        if output >= self.outputs || node >= self.nodes {
            return None;
        }
        let v = self.v.as_ref().get(output * self.nodes + node)?;
        Some(self.scale * v)
    }

    /// The weights of `w_output`, node by node; none if `output >= outputs()`.
    pub fn weights(&self, output: usize) -> impl ExactSizeIterator<Item = f64> + '_ {
        let scale = self.scale;
        let row = if output < self.outputs {
            self.v.as_ref().chunks_exact(self.nodes.max(1)).nth(output)
        } else {
            None
        };
        row.unwrap_or_default().iter().map(move |v| scale * v)
    }

    /// All weights, row-major (`w_i[k]` at `i·nodes + k`).
    pub fn iter(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        let scale = self.scale;
        self.v.as_ref().iter().map(move |v| scale * v)
    }

    /// All weights, row-major, as a new vector (feature `alloc`).
    #[cfg(feature = "alloc")]
    #[must_use]
    pub fn to_vec(&self) -> Vec<f64> {
        self.iter().collect()
    }

    /// `‖W‖_F = (Σ_i Σ_k w_i[k]²)^½`.
    #[must_use]
    pub fn norm(&self) -> f64 {
        self.scale.abs() * math::sqrt(self.v.as_ref().iter().map(|v| v * v).sum::<f64>())
    }

    /// `out[i] = w_iᵀ φ`.
    ///
    /// # Errors
    /// [`RbfError::LengthMismatch`] for `phi` or `out` of the wrong length,
    /// [`RbfError::NonFinite`] for a non-finite `φ`.
    pub fn predict_into(&self, phi: &[f64], out: &mut [f64]) -> Result<(), RbfError> {
        check_len("phi", self.nodes, phi.len())?;
        check_len("out", self.outputs, out.len())?;
        self.check_phi(phi)?;
        let nodes = self.nodes.max(1);
        dispatch!(self.kernel, |s| {
            for (o, v) in out.iter_mut().zip(self.v.as_ref().chunks_exact(nodes)) {
                *o = self.scale * ops::dot(s, v, phi);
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
        self.check_phi(phi)?;
        self.step_unchecked(phi, signals, &law.step(dt), None);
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
        self.check_phi(phi)?;
        self.step_unchecked(phi, signals, &law.step(dt), Some(out));
        Ok(())
    }

    /// [`WeightBlock::predict_adapt`] out of place, a *staged* step: `out[i] = w_iᵀ φ` with
    /// this block's weights, and the weights after the step written to `next` (a shadow of
    /// the same shape, whose values on entry are not read), in the same single pass; this
    /// block is unchanged. `next` then equals, bit for bit, what [`WeightBlock::adapt`] makes
    /// of a copy of this block (its instruction set included), so a caller that must be able
    /// to drop the step (e.g. when the rest of a control step fails) commits it by swapping
    /// the two, `core::mem::swap(&mut block, &mut next)`: O(1) for heap ([`AlignedVec`]) or
    /// borrowed storage, which swap their pointers, not their values.
    ///
    /// # Errors
    /// As [`WeightBlock::predict_adapt`], plus [`RbfError::LengthMismatch`] for a `next` of
    /// another shape. On error neither block has changed.
    pub fn predict_adapt_into<T: Storage>(
        &self,
        phi: &[f64],
        signals: &[f64],
        law: &AdaptLaw,
        dt: f64,
        out: &mut [f64],
        next: &mut WeightBlock<T>,
    ) -> Result<(), RbfError> {
        self.check_step(phi, signals, law, dt)?;
        check_len("out", self.outputs, out.len())?;
        self.check_shadow(next)?;
        self.check_phi(phi)?;
        let step = law.step(dt);
        let mut io = Shadow::new(self, next);
        dispatch!(self.kernel, |s| step_with(
            s,
            &mut io,
            phi,
            signals,
            &step,
            Some(&mut *out)
        ));
        Ok(())
    }

    /// `next` has this block's shape (outputs, then nodes).
    pub(crate) fn check_shadow<T: Storage>(&self, next: &WeightBlock<T>) -> Result<(), RbfError> {
        check_len("shadow outputs", self.outputs, next.outputs)?;
        check_len("shadow nodes", self.nodes, next.nodes)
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
        self.check_signals(signals)?;
        law.validate(Some(self.nodes))?;
        check_dt(dt)
    }

    /// `signals`: one finite value per output.
    pub(crate) fn check_signals(&self, signals: &[f64]) -> Result<(), RbfError> {
        check_len("signals", self.outputs, signals.len())?;
        check_finite("signals", signals)
    }

    /// `Err(NonFinite)` for a non-finite `φ`: a vector scan on this block's kernel (the
    /// scalar scan names the index, on error only).
    fn check_phi(&self, phi: &[f64]) -> Result<(), RbfError> {
        if self.kernel.all_finite(phi) {
            Ok(())
        } else {
            check_finite("phi", phi)
        }
    }

    /// The update, with the arguments already checked; predictions into `out` if given.
    pub(crate) fn step_unchecked(
        &mut self,
        phi: &[f64],
        signals: &[f64],
        step: &Step<'_>,
        out: Option<&mut [f64]>,
    ) {
        dispatch!(self.kernel, |s| step_with(s, self, phi, signals, step, out));
    }
}

/// Where a weight step reads the weights and writes the update: one block in place
/// ([`WeightBlock`] itself), or a block into a shadow of the same shape ([`Shadow`]: a staged
/// step, the source unchanged). Both run the same pass ([`ops::weight_pass`]).
pub(crate) trait BlockIo {
    /// One row as the pass takes it.
    type Row<'r>: ops::WeightRow<'r>
    where
        Self: 'r;

    /// The scale of the weights on entry (`w = scale · v`).
    fn scale(&self) -> f64;

    /// Sets the scale of the updated weights.
    fn set_scale(&mut self, scale: f64);

    /// The rows, in output order (the source's values on entry, the destination's place).
    fn rows(&mut self) -> impl ExactSizeIterator<Item = Self::Row<'_>>;
}

impl<S: Storage> BlockIo for WeightBlock<S> {
    type Row<'r>
        = &'r mut [f64]
    where
        S: 'r;

    #[inline(always)]
    fn scale(&self) -> f64 {
        self.scale
    }

    #[inline(always)]
    fn set_scale(&mut self, scale: f64) {
        self.scale = scale;
    }

    #[inline(always)]
    fn rows(&mut self) -> impl ExactSizeIterator<Item = &mut [f64]> {
        // `max(1)`: a block of zero nodes has no weights to visit (`chunks` needs a size).
        self.v.as_mut().chunks_exact_mut(self.nodes.max(1))
    }
}

/// A staged step's blocks: the weights are read from `from` and the update written to `to`,
/// of the same shape (checked by the callers), which takes `from`'s instruction set.
pub(crate) struct Shadow<'a, S: Storage, T: Storage> {
    from: &'a WeightBlock<S>,
    to: &'a mut WeightBlock<T>,
}

impl<'a, S: Storage, T: Storage> Shadow<'a, S, T> {
    /// `from` stepped into `to` (whose shape the caller has checked).
    #[inline(always)]
    pub(crate) fn new(from: &'a WeightBlock<S>, to: &'a mut WeightBlock<T>) -> Self {
        to.kernel = from.kernel;
        Self { from, to }
    }
}

impl<S: Storage, T: Storage> BlockIo for Shadow<'_, S, T> {
    type Row<'r>
        = (&'r [f64], &'r mut [f64])
    where
        Self: 'r;

    #[inline(always)]
    fn scale(&self) -> f64 {
        self.from.scale
    }

    #[inline(always)]
    fn set_scale(&mut self, scale: f64) {
        self.to.scale = scale;
    }

    #[inline(always)]
    fn rows(&mut self) -> impl ExactSizeIterator<Item = (&[f64], &mut [f64])> {
        let nodes = self.from.nodes.max(1);
        self.from
            .v
            .as_ref()
            .chunks_exact(nodes)
            .zip(self.to.v.as_mut().chunks_exact_mut(nodes))
    }
}

/// [`WeightBlock::step_unchecked`] on `io` with the vector operations of `s`, for callers
/// already inside [`dispatch!`] (the fused step of [`crate::RbfNet::predict_adapt`]).
#[inline(always)]
pub(crate) fn step_with<V: Simd, B: BlockIo>(
    s: V,
    io: &mut B,
    phi: &[f64],
    signals: &[f64],
    step: &Step<'_>,
    mut out: Option<&mut [f64]>,
) {
    match *step {
        Step::Uniform(c) => uniform_step(s, io, phi, signals, c, out),
        Step::PerNode { law, gamma, dt } => {
            if let Some(out) = out.as_deref_mut() {
                out.fill(0.0);
            }
            NodeChunk::for_each(
                law,
                gamma,
                dt,
                phi,
                #[inline(always)]
                |chunk| chunk_step(s, io, chunk, phi, signals, out.as_deref_mut()),
            );
        }
    }
}

/// A scalar-gain step `w ← d·w − h·φ s_i`, predictions (pre-update) into `out`. With
/// `scale' = d·scale` in [`SCALE_RANGE`], the decay goes to the scale and each stored
/// vector takes one fused multiply-add, `v_i ← v_i − (h s_i / scale')·φ`; otherwise the
/// scale is folded in, `v_i ← scale'·v_i − h s_i·φ` with `scale ← 1` (also the path for
/// `d ≤ 0`, which forward Euler gives when `Γσ dt ≥ 1`).
#[inline(always)]
fn uniform_step<V: Simd, B: BlockIo>(
    s: V,
    io: &mut B,
    phi: &[f64],
    signals: &[f64],
    c: StepCoefficients,
    mut out: Option<&mut [f64]>,
) {
    let before = io.scale();
    let after = c.decay * before;
    // `i < outputs`, which is `out.len()` and `signals.len()` (checked by the callers).
    let mut emit = |i, y| {
        if let Some(o) = out.as_deref_mut().and_then(|out| out.get_mut(i)) {
            *o = before * y;
        }
    };
    let signal = |i: usize| signals.get(i).copied().unwrap_or(0.0);
    if SCALE_RANGE.contains(&after.abs()) {
        let h = c.step / after;
        io.set_scale(after);
        ops::weight_pass(
            s,
            io.rows(),
            phi,
            [],
            #[inline(always)]
            |i| -h * signal(i),
            #[inline(always)]
            |v, p, [], drive| s.mul_add(p, drive, v),
            &mut emit,
        );
    } else {
        let decay = s.splat(after);
        io.set_scale(1.0);
        ops::weight_pass(
            s,
            io.rows(),
            phi,
            [],
            #[inline(always)]
            |i| -c.step * signal(i),
            #[inline(always)]
            |v, p, [], drive| s.mul_add(p, drive, s.mul(v, decay)),
            &mut emit,
        );
    }
}

/// The per-node (diagonal-gain) update of the nodes of `chunk`, predictions added to
/// `out` (zeroed by the caller before the first chunk). The decay differs per node, so
/// the scale stays and the drive is divided by it: `v_ik ← d_k·v_ik − h_k φ_k (s_i / scale)`.
#[inline(always)]
pub(crate) fn chunk_step<V: Simd, B: BlockIo>(
    s: V,
    io: &mut B,
    chunk: &NodeChunk,
    phi: &[f64],
    signals: &[f64],
    mut out: Option<&mut [f64]>,
) {
    // `start..end` is within `nodes` (a chunk of `phi`, which has `nodes` values: checked
    // by the callers), and `i < outputs`, which is `out.len()` and `signals.len()`.
    let range = chunk.start..chunk.end;
    let scale = io.scale();
    io.set_scale(scale);
    ops::weight_pass(
        s,
        io.rows().map(
            #[inline(always)]
            |v| ops::WeightRow::sub(v, range.clone()),
        ),
        phi.get(range.clone()).unwrap_or_default(),
        // Cut to the chunk's length by `weight_pass`.
        [&chunk.decay, &chunk.g],
        #[inline(always)]
        |i| signals.get(i).copied().unwrap_or(0.0) / scale,
        #[inline(always)]
        |v, _, [d, g], signal| s.mul_add(g, signal, s.mul(v, d)),
        #[inline(always)]
        |i, y| {
            if let Some(o) = out.as_deref_mut().and_then(|out| out.get_mut(i)) {
                *o += scale * y;
            }
        },
    );
}

/// The coefficients of a diagonal-gain step for one chunk of nodes `start..end`, computed
/// once for every output of every block that shares the law (its libm call per node would
/// otherwise be made per block).
pub(crate) struct NodeChunk {
    start: usize,
    end: usize,
    /// The decay factor per node.
    decay: [f64; COEFF_CHUNK],
    /// `−step·φ_k` per node (the signal is the row factor).
    g: [f64; COEFF_CHUNK],
}

impl NodeChunk {
    /// Calls `apply` with the coefficients of each chunk of [`COEFF_CHUNK`] nodes of `phi`
    /// in turn (the last may be shorter), for a diagonal gain `gamma` of `law` over `dt`.
    #[inline(always)]
    pub(crate) fn for_each(
        law: &AdaptLaw,
        gamma: &[f64],
        dt: f64,
        phi: &[f64],
        mut apply: impl FnMut(&NodeChunk),
    ) {
        let mut chunk = Self {
            start: 0,
            end: 0,
            decay: [0.0; COEFF_CHUNK],
            g: [0.0; COEFF_CHUNK],
        };
        for start in (0..phi.len()).step_by(COEFF_CHUNK) {
            chunk.compute(law, gamma, dt, phi, start);
            apply(&chunk);
        }
    }

    /// The chunk from node `start` (at most [`COEFF_CHUNK`] nodes, up to `phi.len()`).
    fn compute(&mut self, law: &AdaptLaw, gamma: &[f64], dt: f64, phi: &[f64], start: usize) {
        self.start = start;
        self.end = (start + COEFF_CHUNK).min(phi.len());
        // `gamma` and `phi` have one value per node (checked by the callers).
        let range = self.start..self.end;
        let nodes = gamma
            .get(range.clone())
            .unwrap_or_default()
            .iter()
            .zip(phi.get(range).unwrap_or_default());
        for ((decay, g), (&gamma, &phi)) in self.decay.iter_mut().zip(&mut self.g).zip(nodes) {
            let c = law.coefficients(gamma, dt);
            *decay = c.decay;
            *g = -c.step * phi;
        }
    }
}

/// `outputs·nodes`, or [`RbfError::TooLarge`] if it overflows `usize`.
fn block_len(outputs: usize, nodes: usize) -> Result<usize, RbfError> {
    outputs.checked_mul(nodes).ok_or(RbfError::TooLarge {
        what: "outputs × nodes",
        value: outputs as u128 * nodes as u128,
        limit: usize::MAX as u128,
    })
}

#[cfg(feature = "serde")]
mod serde_impl {
    use alloc::vec::Vec;

    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    use super::WeightBlock;
    use crate::Storage;

    /// Serialised form of [`WeightBlock`].
    #[derive(Serialize, Deserialize)]
    struct BlockRepr {
        outputs: usize,
        nodes: usize,
        weights: Vec<f64>,
    }

    impl<S: Storage> Serialize for WeightBlock<S> {
        fn serialize<Z: Serializer>(&self, serializer: Z) -> Result<Z::Ok, Z::Error> {
            BlockRepr {
                outputs: self.outputs,
                nodes: self.nodes,
                weights: self.iter().collect(),
            }
            .serialize(serializer)
        }
    }

    impl<'de> Deserialize<'de> for WeightBlock {
        fn deserialize<Z: Deserializer<'de>>(deserializer: Z) -> Result<Self, Z::Error> {
            let r = BlockRepr::deserialize(deserializer)?;
            WeightBlock::from_weights(r.outputs, r.nodes, r.weights)
                .map_err(serde::de::Error::custom)
        }
    }
}
