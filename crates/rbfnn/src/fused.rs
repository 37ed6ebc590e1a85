//! The hot path of the NN law: one basis evaluation shared by several weight blocks.

#[cfg(feature = "alloc")]
use crate::AlignedVec;
use crate::adapt::{Step, check_dt};
use crate::kernel::dispatch;
use crate::weights::NodeChunk;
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

impl<const D: usize, S: Storage> RbfNet<D, S> {
    /// The NN law's step, allocation-free: `φ = φ(z)` once into `phi` (length L), then for
    /// every block, `out_i = w_iᵀ φ` and one step of `ẇ_i = −Γ(φ s_i + σ w_i)` over `dt`,
    /// each in a single pass over the weights (a block's rows in groups of five on AVX-512,
    /// four elsewhere, sharing each load of `φ`). Consecutive blocks that share a law (the same `&AdaptLaw`) share its step
    /// coefficients, so `ExactDecay` costs its libm call once per step (scalar gain) or once
    /// per node and step (diagonal gain), not once per block.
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
        if !self.arguments_valid(z, dt, phi, steps) {
            self.check_arguments(z, dt, phi, steps)?;
        }
        dispatch!(self.kernel(), |s| {
            self.basis_with(s, z, phi);
            // Consecutive blocks that share a law (the same reference) share its step
            // coefficients: per step for a scalar gain, per chunk of nodes for a diagonal one.
            let mut rest = &mut steps[..];
            while let Some(first) = rest.first() {
                let law = first.law;
                let shared = rest
                    .iter()
                    .take_while(|step| core::ptr::eq(step.law, law))
                    .count();
                let (run, after) = rest.split_at_mut(shared);
                rest = after;
                match law.step(dt) {
                    Step::PerNode { law, gamma, dt } => {
                        for step in run.iter_mut() {
                            step.out.fill(0.0);
                        }
                        NodeChunk::for_each(
                            law,
                            gamma,
                            dt,
                            phi,
                            #[inline(always)]
                            |chunk| {
                                for step in run.iter_mut() {
                                    step.block.chunk_step(
                                        s,
                                        chunk,
                                        phi,
                                        step.signals,
                                        Some(step.out),
                                    );
                                }
                            },
                        );
                    }
                    rule => {
                        for step in run.iter_mut() {
                            step.block
                                .step_with(s, phi, step.signals, &rule, Some(step.out));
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
    fn arguments_valid<B: Storage>(
        &self,
        z: &[f64; D],
        dt: f64,
        phi: &[f64],
        steps: &[BlockStep<'_, B>],
    ) -> bool {
        let nodes = self.nodes();
        let finite = |x: &[f64]| x.iter().fold(0.0, |acc, &x| acc + x * 0.0);
        let mut zero = finite(z);
        let mut ok = dt > 0.0 && dt.is_finite() && phi.len() == nodes;
        let mut last: Option<&AdaptLaw> = None;
        for step in steps {
            let outputs = step.block.outputs();
            ok &= step.block.nodes() == nodes
                && step.out.len() == outputs
                && step.signals.len() == outputs;
            zero += finite(step.signals);
            if !last.is_some_and(|law| core::ptr::eq(law, step.law)) {
                ok &= step.law.is_valid(nodes);
                last = Some(step.law);
            }
        }
        ok && zero == 0.0
    }

    /// The checks of `WeightBlock::predict_adapt` for every block, those shared by all
    /// blocks once, and a law shared by consecutive blocks once, in this order: the first
    /// failure is the error.
    #[cold]
    fn check_arguments<B: Storage>(
        &self,
        z: &[f64; D],
        dt: f64,
        phi: &[f64],
        steps: &[BlockStep<'_, B>],
    ) -> Result<(), RbfError> {
        check_dt(dt)?;
        check_len("phi", self.nodes(), phi.len())?;
        let mut checked: Option<&AdaptLaw> = None;
        for step in steps {
            check_len("block nodes", self.nodes(), step.block.nodes())?;
            check_len("out", step.block.outputs(), step.out.len())?;
            step.block.check_signals(step.signals)?;
            if !checked.is_some_and(|law| core::ptr::eq(law, step.law)) {
                step.law.validate(Some(self.nodes()))?;
                checked = Some(step.law);
            }
        }
        check_finite("z", z)
    }
}
