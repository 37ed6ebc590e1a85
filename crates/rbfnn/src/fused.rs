//! The hot path of the NN law: one basis evaluation shared by several weight blocks, each
//! stepped in place ([`BlockStep`]) or into a shadow ([`StagedStep`]).

#[cfg(feature = "alloc")]
use crate::AlignedVec;
use crate::adapt::{Step, check_dt};
use crate::kernel::{Simd, dispatch};
use crate::weights::{NodeChunk, Shadow, chunk_step, step_with};
use crate::{AdaptLaw, RbfError, RbfNet, Storage, WeightBlock, check_finite, check_len};

/// One block's part of a fused step: its weights, law, per-output signals `s_i`, and where
/// its predictions `ŷ_i = w_iᵀ φ` (pre-update) go.
#[derive(Debug)]
pub struct BlockStep<
    'a,
    #[cfg(feature = "alloc")] B: Storage = AlignedVec,
    #[cfg(not(feature = "alloc"))] B: Storage,
> {
    /// The weights, updated in place.
    pub block: &'a mut WeightBlock<B>,
    /// The adaptation law of this block.
    pub law: &'a AdaptLaw,
    /// `s_i`, one per output.
    pub signals: &'a [f64],
    /// Receives `ŷ_i`, one per output.
    pub out: &'a mut [f64],
}

/// One block's part of a staged fused step ([`RbfNet::predict_adapt_into`]): the weights
/// `from`, read only, whose step of `ẇ_i = −Γ(φ s_i + σ w_i)` goes to the shadow `to`; its
/// law, per-output signals `s_i`, and where its predictions `ŷ_i = w_iᵀ φ` (with `from`'s
/// weights) go.
#[derive(Debug)]
pub struct StagedStep<
    'a,
    #[cfg(feature = "alloc")] B: Storage = AlignedVec,
    #[cfg(not(feature = "alloc"))] B: Storage,
    #[cfg(feature = "alloc")] T: Storage = AlignedVec,
    #[cfg(not(feature = "alloc"))] T: Storage,
> {
    /// The weights on entry, unchanged.
    pub from: &'a WeightBlock<B>,
    /// Receives the updated weights (the shape of `from`; its values on entry are not read).
    pub to: &'a mut WeightBlock<T>,
    /// The adaptation law of this block.
    pub law: &'a AdaptLaw,
    /// `s_i`, one per output.
    pub signals: &'a [f64],
    /// Receives `ŷ_i`, one per output.
    pub out: &'a mut [f64],
}

/// What the fused step needs of a block's part, in place or staged: its shape, law, signals
/// and the two kinds of weight pass on it.
trait FusedPart<'a> {
    /// The weights on entry.
    fn source(&self) -> (usize, usize);
    /// The shadow's shape (outputs, nodes), for a staged part.
    fn shadow(&self) -> Option<(usize, usize)>;
    /// The law (borrowed for the step, not from the part).
    fn law(&self) -> &'a AdaptLaw;
    /// `s_i`.
    fn signals(&self) -> &[f64];
    /// How many `ŷ_i` its output takes.
    fn out_len(&self) -> usize;
    /// Where `ŷ_i` go.
    fn out(&mut self) -> &mut [f64];
    /// The whole step of a scalar gain (`step_with`).
    fn step<V: Simd>(&mut self, s: V, phi: &[f64], step: &Step<'_>);
    /// The nodes of one chunk of a diagonal gain (`chunk_step`).
    fn chunk<V: Simd>(&mut self, s: V, chunk: &NodeChunk, phi: &[f64]);
}

impl<'a, B: Storage> FusedPart<'a> for BlockStep<'a, B> {
    #[inline(always)]
    fn source(&self) -> (usize, usize) {
        (self.block.outputs(), self.block.nodes())
    }
    #[inline(always)]
    fn shadow(&self) -> Option<(usize, usize)> {
        None
    }
    #[inline(always)]
    fn law(&self) -> &'a AdaptLaw {
        self.law
    }
    #[inline(always)]
    fn signals(&self) -> &[f64] {
        self.signals
    }
    #[inline(always)]
    fn out_len(&self) -> usize {
        self.out.len()
    }
    #[inline(always)]
    fn out(&mut self) -> &mut [f64] {
        self.out
    }
    #[inline(always)]
    fn step<V: Simd>(&mut self, s: V, phi: &[f64], step: &Step<'_>) {
        step_with(s, self.block, phi, self.signals, step, Some(self.out));
    }
    #[inline(always)]
    fn chunk<V: Simd>(&mut self, s: V, chunk: &NodeChunk, phi: &[f64]) {
        chunk_step(s, self.block, chunk, phi, self.signals, Some(self.out));
    }
}

impl<'a, B: Storage, T: Storage> FusedPart<'a> for StagedStep<'a, B, T> {
    #[inline(always)]
    fn source(&self) -> (usize, usize) {
        (self.from.outputs(), self.from.nodes())
    }
    #[inline(always)]
    fn shadow(&self) -> Option<(usize, usize)> {
        Some((self.to.outputs(), self.to.nodes()))
    }
    #[inline(always)]
    fn law(&self) -> &'a AdaptLaw {
        self.law
    }
    #[inline(always)]
    fn signals(&self) -> &[f64] {
        self.signals
    }
    #[inline(always)]
    fn out_len(&self) -> usize {
        self.out.len()
    }
    #[inline(always)]
    fn out(&mut self) -> &mut [f64] {
        self.out
    }
    #[inline(always)]
    fn step<V: Simd>(&mut self, s: V, phi: &[f64], step: &Step<'_>) {
        let mut io = Shadow::new(self.from, self.to);
        step_with(s, &mut io, phi, self.signals, step, Some(self.out));
    }
    #[inline(always)]
    fn chunk<V: Simd>(&mut self, s: V, chunk: &NodeChunk, phi: &[f64]) {
        let mut io = Shadow::new(self.from, self.to);
        chunk_step(s, &mut io, chunk, phi, self.signals, Some(self.out));
    }
}

impl<const D: usize, S: Storage> RbfNet<D, S> {
    /// The NN law's step, allocation-free: `φ = φ(z)` once into `phi` (length L), then for
    /// every block, `out_i = w_iᵀ φ` and one step of `ẇ_i = −Γ(φ s_i + σ w_i)` over `dt`,
    /// each in a single pass over the weights (a block's rows in groups of five on AVX-512,
    /// four elsewhere, sharing each load of `φ`). Consecutive blocks that share a law (the
    /// same `&AdaptLaw`) share its step coefficients, so `ExactDecay` costs its libm call
    /// once per step (scalar gain) or once per node and step (diagonal gain), not once per
    /// block.
    ///
    /// The whole step runs on the network's instruction set ([`RbfNet::kernel`]) inside one
    /// function compiled for it (one dispatch per step, not one per block); the blocks' own
    /// kernels are not consulted.
    ///
    /// For the paper (M̂: 4 outputs, Ĉ: 4, Ĝ: 2; L = 256) pass three [`BlockStep`]s.
    ///
    /// # Errors
    /// Everything is checked before anything is written: the errors of
    /// [`RbfNet::basis_into`] and [`WeightBlock::predict_adapt`], and
    /// [`RbfError::LengthMismatch`] for a block whose node count is not L. On error no
    /// weight has changed.
    pub fn predict_adapt<B: Storage>(
        &self,
        z: &[f64; D],
        dt: f64,
        phi: &mut [f64],
        steps: &mut [BlockStep<'_, B>],
    ) -> Result<(), RbfError> {
        self.fused(z, dt, phi, steps)
    }

    /// [`RbfNet::predict_adapt`] staged: every block's weights are read from
    /// [`StagedStep::from`], which is unchanged, and their step is written to
    /// [`StagedStep::to`], in the same single pass and with the same bits as the in-place
    /// step ([`WeightBlock::predict_adapt_into`]). For a caller that applies the update only
    /// once the rest of its step has succeeded: it swaps each shadow in then
    /// (`core::mem::swap`, O(1) for heap storage), or drops it.
    ///
    /// # Errors
    /// As [`RbfNet::predict_adapt`], plus [`RbfError::LengthMismatch`] for a shadow whose
    /// shape is not its source's. On error no weight has changed.
    pub fn predict_adapt_into<B: Storage, T: Storage>(
        &self,
        z: &[f64; D],
        dt: f64,
        phi: &mut [f64],
        steps: &mut [StagedStep<'_, B, T>],
    ) -> Result<(), RbfError> {
        self.fused(z, dt, phi, steps)
    }

    /// The fused step of [`RbfNet::predict_adapt`] over parts in place or staged.
    #[inline]
    fn fused<'a, P: FusedPart<'a>>(
        &self,
        z: &[f64; D],
        dt: f64,
        phi: &mut [f64],
        steps: &mut [P],
    ) -> Result<(), RbfError> {
        if !self.arguments_valid(z, dt, phi, steps) {
            self.check_arguments(z, dt, phi, steps)?;
        }
        dispatch!(self.kernel(), |s| {
            self.basis_with(s, z, phi);
            // Consecutive blocks that share a law (the same reference) share its step
            // coefficients: per step for a scalar gain, per chunk of nodes for a diagonal one.
            let mut rest = &mut steps[..];
            while let Some(first) = rest.first() {
                let law = first.law();
                let shared = rest
                    .iter()
                    .take_while(|step| core::ptr::eq(step.law(), law))
                    .count();
                let (run, after) = rest.split_at_mut(shared);
                rest = after;
                match law.step(dt) {
                    Step::PerNode { law, gamma, dt } => {
                        for step in run.iter_mut() {
                            step.out().fill(0.0);
                        }
                        NodeChunk::for_each(
                            law,
                            gamma,
                            dt,
                            phi,
                            #[inline(always)]
                            |chunk| {
                                for step in run.iter_mut() {
                                    step.chunk(s, chunk, phi);
                                }
                            },
                        );
                    }
                    rule => {
                        for step in run.iter_mut() {
                            step.step(s, phi, &rule);
                        }
                    }
                }
            }
        });
        Ok(())
    }

    /// Whether [`RbfNet::check_arguments`] would pass: the same conditions, without
    /// building errors, and every value's finiteness in one branch-free sum (`x·0` is 0
    /// for finite `x`, NaN otherwise). This is the common case of the control loop; it cost
    /// ≈ 4 % of the paper's grid step as a chain of checks, each with its own branch.
    #[inline]
    fn arguments_valid<'a, P: FusedPart<'a>>(
        &self,
        z: &[f64; D],
        dt: f64,
        phi: &[f64],
        steps: &[P],
    ) -> bool {
        let nodes = self.nodes();
        let finite = |x: &[f64]| x.iter().fold(0.0, |acc, &x| acc + x * 0.0);
        let mut zero = finite(z);
        let mut ok = dt > 0.0 && dt.is_finite() && phi.len() == nodes;
        let mut last: Option<&AdaptLaw> = None;
        for step in steps {
            let (outputs, block_nodes) = step.source();
            ok &= block_nodes == nodes
                && step
                    .shadow()
                    .is_none_or(|shape| shape == (outputs, block_nodes))
                && step.out_len() == outputs
                && step.signals().len() == outputs;
            zero += finite(step.signals());
            if !last.is_some_and(|law| core::ptr::eq(law, step.law())) {
                ok &= step.law().is_valid(nodes);
                last = Some(step.law());
            }
        }
        ok && zero == 0.0
    }

    /// The checks of `WeightBlock::predict_adapt` (and, staged, of the shadow's shape) for
    /// every block, those shared by all blocks once, and a law shared by consecutive blocks
    /// once, in this order: the first failure is the error.
    #[cold]
    fn check_arguments<'a, P: FusedPart<'a>>(
        &self,
        z: &[f64; D],
        dt: f64,
        phi: &[f64],
        steps: &[P],
    ) -> Result<(), RbfError> {
        check_dt(dt)?;
        check_len("phi", self.nodes(), phi.len())?;
        let mut checked: Option<&AdaptLaw> = None;
        for step in steps {
            let (outputs, nodes) = step.source();
            check_len("block nodes", self.nodes(), nodes)?;
            if let Some((shadow_outputs, shadow_nodes)) = step.shadow() {
                check_len("shadow outputs", outputs, shadow_outputs)?;
                check_len("shadow nodes", nodes, shadow_nodes)?;
            }
            check_len("out", outputs, step.out_len())?;
            check_len("signals", outputs, step.signals().len())?;
            check_finite("signals", step.signals())?;
            if !checked.is_some_and(|law| core::ptr::eq(law, step.law())) {
                step.law().validate(Some(self.nodes()))?;
                checked = Some(step.law());
            }
        }
        check_finite("z", z)
    }
}
