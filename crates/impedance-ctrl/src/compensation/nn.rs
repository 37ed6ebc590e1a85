//! Compensation learnt by a Gaussian RBF network (the paper's (16)–(17)).
//!
//! Ge–Lee layout: one weight vector per entry of `M̂` (N×N), `Ĉ` (N×N) and `Ĝ` (N), all on one
//! basis `φ(Z)` with `Z = [q, q̇, A, Ȧ, 1]` (dimension `D = 4N + 1`), so that
//! `h = M̂ Ȧ + Ĉ A + Ĝ` with `M̂_ij = w_M,ij · φ` and so on. The three share one law, so
//! their `2N² + N` rows are stacked in one [`WeightBlock`] (`M̂` row-major, then `Ĉ`, then
//! `Ĝ`): one weight pass groups rows across the three, which separate blocks cannot
//! (`crates/rbfnn/README.md`, *Measured speed*). The inputs are scaled into the
//! centre box before evaluation ([`docs/math.md`](crate::math) §4): `Z = [(q − q₀)/s_q, q̇/s_v, A/s_A,
//! Ȧ/s_Ȧ, 1]`.

use alloc::{format, vec, vec::Vec};
use nalgebra::SVector;
use rbfnn::{
    AdaptLaw, BasisBuffer, Centres, Discretisation, Gain, GridAxis, Kernel, RbfNet, StagedStep,
    WeightBlock, Widths,
};
use sea_dynamics::math::sqrt;

use super::{Adaptation, CompensationInput, Estimate, Learning, LinkCompensation};
use crate::ControlError;
use crate::matrix_spec::{non_negative, positive};

/// How the signals are scaled into the centre box `[−bound, bound]`.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct NnInputScale {
    /// Position offset `q₀` (the workspace centre), one entry per link coordinate.
    pub position_offset: Vec<f64>,
    /// Position scale `s_q`.
    pub position: f64,
    /// Velocity scale `s_v`.
    pub velocity: f64,
    /// Scale `s_A` of the reference velocity.
    pub reference_velocity: f64,
    /// Scale `s_Ȧ` of its rate.
    pub reference_acceleration: f64,
}

/// Configuration of the network and its adaptation.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
#[non_exhaustive]
pub struct NnConfig {
    /// Grid levels per signal axis (the paper: 2, giving 2^(4N) nodes).
    pub levels: usize,
    /// Centres span `[−bound, bound]` on each signal axis (the paper: 1).
    pub bound: f64,
    /// Gaussian width `b` of `φ_k = exp(−‖Z − c_k‖² / b²)` (not given by the paper).
    pub width: f64,
    /// Adaptation gain `Γ` (the paper: 100).
    pub gamma: f64,
    /// σ-modification `σ` (the paper: 0.02).
    pub sigma: f64,
    /// Input scaling.
    pub scale: NnInputScale,
    /// Adapt the weights (switch off to replay frozen weights or to show what learning does).
    #[cfg_attr(feature = "serde", serde(default = "crate::default_true"))]
    pub adapt: bool,
    /// Integrate the σ term exactly (exponential decay) rather than by forward Euler.
    #[cfg_attr(feature = "serde", serde(default))]
    pub exact_decay: bool,
    /// The coordinates the network learns `M, C, G` in. The network itself is the same in
    /// either; whoever assembles the law reads this (`sea-sim` wraps the network in
    /// [`super::JointSpace`] for [`NnCoordinates::Joint`]).
    #[cfg_attr(feature = "serde", serde(default))]
    pub coordinates: NnCoordinates,
}

impl Default for NnInputScale {
    /// The paper scenario's scaling of task signals ([`docs/math.md`](crate::math) §4): positions about the
    /// origin by 1 m, rates by 1 m/s, `A` by 1 m/s, `Ȧ` by 5 m/s².
    fn default() -> Self {
        Self {
            position_offset: vec![0.0; 2],
            position: 1.0,
            velocity: 1.0,
            reference_velocity: 1.0,
            reference_acceleration: 5.0,
        }
    }
}

impl Default for NnConfig {
    /// The paper's network (Appendix C: 2 levels per signal axis, centres on `[−1, 1]`,
    /// `Γ = 100`, `σ = 0.02`, adapting, forward Euler) with the width validated on the paper's
    /// SEA plant, `b = 2.4` (`docs/validation.md`; the rigid arm tracks best at 3.0, which
    /// diverges on the SEA plant), in task coordinates with [`NnInputScale::default`].
    fn default() -> Self {
        Self {
            levels: 2,
            bound: 1.0,
            width: 2.4,
            gamma: 100.0,
            sigma: 0.02,
            scale: NnInputScale::default(),
            adapt: true,
            exact_decay: false,
            coordinates: NnCoordinates::Law,
        }
    }
}

impl NnConfig {
    /// The same with Gaussian width `b`.
    pub fn with_width(mut self, width: f64) -> Self {
        self.width = width;
        self
    }

    /// The same with adaptation gain `Γ` and σ-modification `σ`.
    pub fn with_adaptation(mut self, gamma: f64, sigma: f64) -> Self {
        self.gamma = gamma;
        self.sigma = sigma;
        self
    }

    /// The same with adaptation on or off.
    pub fn with_adapt(mut self, adapt: bool) -> Self {
        self.adapt = adapt;
        self
    }

    /// The same with the input scaling `scale`.
    pub fn with_scale(mut self, scale: NnInputScale) -> Self {
        self.scale = scale;
        self
    }

    /// The same learning in `coordinates`.
    pub fn with_coordinates(mut self, coordinates: NnCoordinates) -> Self {
        self.coordinates = coordinates;
        self
    }
}

impl NnInputScale {
    /// Joint-angle scaling: offset `q₀` and scale `s_q` of the angles, the rest as the
    /// default (for [`NnCoordinates::Joint`]).
    pub fn with_position(mut self, offset: Vec<f64>, scale: f64) -> Self {
        self.position_offset = offset;
        self.position = scale;
        self
    }
}

/// Where the network's `M̂, Ĉ, Ĝ` live ([`docs/math.md`](crate::math) §4, *Coordinates of the network*).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "kebab-case"))]
pub enum NnCoordinates {
    /// The law's own coordinates (the paper: task space).
    #[default]
    Law,
    /// The arm's joints, mapped into the law's task coordinates by its kinematics
    /// ([`super::JointSpace`]).
    Joint,
}

/// The learnt compensation on `N` link coordinates with network input dimension `D = 4N + 1`.
#[derive(Debug, Clone)]
pub struct NnCompensation<const N: usize, const D: usize> {
    net: RbfNet<D>,
    law: AdaptLaw,
    adapt: bool,
    offset: SVector<f64, N>,
    scale: [f64; 4],
    /// The rows of `M̂`, `Ĉ`, `Ĝ`, stacked (see the module documentation).
    weights: WeightBlock,
    /// `A` of the last adaptation step: the factor of the `Ĉ` rows' signals one sample late,
    /// so that it shares no force-noise sample with `z` (see [`LinkCompensation::adapt`]).
    previous_a: Option<SVector<f64, N>>,
    /// Counts the changes of the weights (adaptation steps, [`NnCompensation::set_weights`],
    /// [`NnCompensation::with_kernel`]): a step staged at another count is stale.
    generation: u64,
}

/// The buffers of one network evaluation ([`LinkCompensation::Scratch`] of
/// [`NnCompensation`]).
#[derive(Debug, Clone)]
pub struct NnScratch<const N: usize> {
    /// `φ(Z)` at the last estimate.
    phi: BasisBuffer,
    /// The signal `s_i` of each row (see [`LinkCompensation::adapt`]).
    signals: Vec<f64>,
    /// The prediction `ŷ_i` of each row.
    predictions: Vec<f64>,
    /// The input of the last estimate (its `A`, `Ȧ` multiply the rows' signals).
    input: Option<CompensationInput<N>>,
    /// The weights after the adaptation step staged by the last estimate, if it staged one
    /// ([`LinkCompensation::estimate_staged`]); swapped in by [`LinkCompensation::adapt`].
    shadow: WeightBlock,
    /// What the step in `shadow` was staged with.
    staged: Option<StagedUpdate<N>>,
}

/// The request and weights a staged update was computed for: [`LinkCompensation::adapt`]
/// swaps it in only for the same request (bit for bit) on the same weights.
#[derive(Debug, Clone, Copy)]
struct StagedUpdate<const N: usize> {
    adaptation: Adaptation<N>,
    /// [`NnCompensation`]'s `generation` when staged.
    generation: u64,
}

impl<const N: usize> StagedUpdate<N> {
    /// Whether this is the update `adaptation` asks for on weights of `generation`: the same
    /// bits of `s` and `dt` (`==` would take `−0` for `0`).
    fn is_for(&self, adaptation: &Adaptation<N>, generation: u64) -> bool {
        let staged = &self.adaptation;
        generation == self.generation
            && staged.dt.to_bits() == adaptation.dt.to_bits()
            && staged
                .signal
                .iter()
                .zip(adaptation.signal.iter())
                .all(|(a, b)| a.to_bits() == b.to_bits())
    }
}

/// The stacked rows of `M̂` (`N²`), `Ĉ` (`N²`) and `Ĝ` (`N`) for `N` link coordinates.
const fn rows(n: usize) -> [core::ops::Range<usize>; 3] {
    [0..n * n, n * n..2 * n * n, 2 * n * n..2 * n * n + n]
}

impl<const N: usize, const D: usize> NnCompensation<N, D> {
    /// A network with zero weights (the paper's initial condition), validated.
    pub fn new(cfg: &NnConfig) -> Result<Self, ControlError> {
        if D != 4 * N + 1 {
            return Err(ControlError::config(
                "nn",
                format!("input dimension D = {D} must be 4N + 1 = {}", 4 * N + 1),
            ));
        }
        if cfg.levels == 0 {
            return Err(ControlError::config("nn.levels", "must be >= 1"));
        }
        let bound = positive("nn.bound", cfg.bound)?;
        let width = positive("nn.width", cfg.width)?;
        let gamma = positive("nn.gamma", cfg.gamma)?;
        let sigma = non_negative("nn.sigma", cfg.sigma)?;
        let s = &cfg.scale;
        let scale = [
            positive("nn.scale.position", s.position)?,
            positive("nn.scale.velocity", s.velocity)?,
            positive("nn.scale.reference_velocity", s.reference_velocity)?,
            positive("nn.scale.reference_acceleration", s.reference_acceleration)?,
        ];
        if s.position_offset.len() != N || s.position_offset.iter().any(|v| !v.is_finite()) {
            return Err(ControlError::config(
                "nn.scale.position_offset",
                format!("needs {N} finite entries"),
            ));
        }
        let signal_axis = GridAxis {
            lo: -bound,
            hi: bound,
            levels: cfg.levels,
        };
        // The bias coordinate Z_D = 1 sits on a one-level axis (the centre box's midpoint).
        let bias_axis = GridAxis {
            lo: -bound,
            hi: bound,
            levels: 1,
        };
        let axes = core::array::from_fn(|a| if a + 1 == D { bias_axis } else { signal_axis });
        let net = RbfNet::new(Centres::grid(axes)?, Widths::Uniform(width))?;
        let law = AdaptLaw::new(
            Gain::Scalar(gamma),
            sigma,
            if cfg.exact_decay {
                Discretisation::ExactDecay
            } else {
                Discretisation::Euler
            },
        )?;
        let nodes = net.nodes();
        Ok(Self {
            law,
            adapt: cfg.adapt,
            offset: SVector::from_column_slice(&s.position_offset),
            scale,
            weights: WeightBlock::zeros(2 * N * N + N, nodes),
            net,
            previous_a: None,
            generation: 0,
        })
    }

    /// The same network on `kernel`'s instruction set, for the basis and every weight pass
    /// (the default is [`Kernel::detect`]'s, the widest this CPU has): e.g. `Isa::Scalar` to
    /// give a `no_std` build's numbers bit for bit (the crate README, *Without std*), or one
    /// instruction set on every machine of a study. The weights are kept.
    #[must_use]
    pub fn with_kernel(self, kernel: Kernel) -> Self {
        Self {
            net: self.net.with_kernel(kernel),
            weights: self.weights.with_kernel(kernel),
            generation: self.generation.wrapping_add(1),
            ..self
        }
    }

    /// The network (centres and widths).
    pub fn net(&self) -> &RbfNet<D> {
        &self.net
    }

    /// The adaptation law (17) of every weight row: `Γ`, `σ` and the discretisation (to step
    /// the network alone as the law steps it, e.g. with [`RbfNet::predict_adapt`]).
    pub fn adapt_law(&self) -> &AdaptLaw {
        &self.law
    }

    /// The weights: the rows of `M̂` (entry `(i, j)` at row `i·N + j`), then of `Ĉ`, then of
    /// `Ĝ`, `2N² + N` in all.
    pub fn weights(&self) -> &WeightBlock {
        &self.weights
    }

    /// Replaces the weights (e.g. to replay a run with frozen final weights, or to start from
    /// a fit), laid out as [`NnCompensation::weights`]. They run on the network's instruction
    /// set ([`NnCompensation::with_kernel`]), whatever `weights` was made with.
    pub fn set_weights(&mut self, weights: WeightBlock) -> Result<(), ControlError> {
        let (nodes, outputs) = (self.net.nodes(), 2 * N * N + N);
        if weights.nodes() != nodes || weights.outputs() != outputs {
            return Err(ControlError::config(
                "nn.weights",
                format!("must be {outputs} outputs (M, C, G stacked) × {nodes} nodes"),
            ));
        }
        self.weights = weights.with_kernel(self.net.kernel());
        self.generation = self.generation.wrapping_add(1);
        Ok(())
    }

    /// The signals of the adaptation (17) as the law steps the network: for the stacked rows
    /// of [`NnCompensation::weights`], `s_i Ȧ_j` (the `N²` rows of `M̂`), `s_i A_j` (of `Ĉ`),
    /// then `s_i` (of `Ĝ`), with `A`, `Ȧ` of `input` and `s` the law's adaptation signal (`z`
    /// of the consistent laws). With [`NnCompensation::net`] and
    /// [`NnCompensation::adapt_law`] they step the network alone, as the law does
    /// (`rbfnn::RbfNet::predict_adapt`); the compensation's own update takes `A` of the step
    /// before for the `Ĉ` rows ([`LinkCompensation::adapt`]), so `input.a` is that `A` to
    /// reproduce it exactly. `signals` must hold one entry per row (`2N² + N`); an error
    /// names its length otherwise.
    pub fn adaptation_signals(
        &self,
        input: &CompensationInput<N>,
        s: &SVector<f64, N>,
        signals: &mut [f64],
    ) -> Result<(), ControlError> {
        let rows = self.weights.outputs();
        if signals.len() != rows {
            return Err(rbfnn::RbfError::LengthMismatch {
                what: "signals",
                expected: rows,
                got: signals.len(),
            }
            .into());
        }
        fill_signals(signals, input, s);
        Ok(())
    }

    /// The scaled network input `Z = [(q − q₀)/s_q, q̇/s_v, A/s_A, Ȧ/s_Ȧ, 1]` at `s` (e.g. to
    /// fit the weights offline with `rbfnn::WeightBlock::fit_ridge`, rbfnn's `fit` feature).
    pub fn network_input(&self, s: &CompensationInput<N>) -> [f64; D] {
        let mut z = [1.0; D];
        let [s_q, s_v, s_a, s_a_dot] = self.scale;
        let signals =
            s.q.iter()
                .zip(self.offset.iter())
                .map(|(q, q0)| (q - q0) / s_q)
                .chain(s.q_dot.iter().map(|v| v / s_v))
                .chain(s.a.iter().map(|a| a / s_a))
                .chain(s.a_dot.iter().map(|a| a / s_a_dot));
        // D = 4N + 1 (checked at construction): the 4N signals, then the bias 1.
        for (zi, v) in z.iter_mut().zip(signals) {
            *zi = v;
        }
        z
    }
}

/// Entry `(i, j)` of `M̂` multiplies `Ȧ_j`, of `Ĉ` multiplies `A_j`; `Ĝ`'s entry `i` stands
/// alone: the factors of the three stacked row ranges.
fn factors<const N: usize>(input: &CompensationInput<N>) -> [Option<&SVector<f64, N>>; 3] {
    [Some(&input.a_dot), Some(&input.a), None]
}

/// The stacked signals of adaptation (17), N at a time as the predictions: `s_i Ȧ_j`,
/// `s_i A_j`, `s_i`, with `Ȧ` and `A` of `regressor`.
fn fill_signals<const N: usize>(
    signals: &mut [f64],
    regressor: &CompensationInput<N>,
    s: &SVector<f64, N>,
) {
    let mut blocks = signals.chunks_exact_mut(N);
    for factor in factors(regressor) {
        match factor {
            Some(v) => {
                for (row, si) in blocks.by_ref().take(N).zip(s.iter()) {
                    for (out, vj) in row.iter_mut().zip(v.iter()) {
                        *out = si * vj;
                    }
                }
            }
            None => {
                let g = blocks.next().unwrap_or_default();
                for (out, si) in g.iter_mut().zip(s.iter()) {
                    *out = *si;
                }
            }
        }
    }
}

/// `h = M̂ Ȧ + Ĉ A + Ĝ` from the stacked predictions, N at a time: the N rows of `M̂` (times
/// `Ȧ`), of `Ĉ` (times `A`), then `Ĝ`.
fn link_estimate<const N: usize>(input: &CompensationInput<N>, predictions: &[f64]) -> Estimate<N> {
    let mut h = SVector::<f64, N>::zeros();
    let mut blocks = predictions.chunks_exact(N);
    for factor in factors(input) {
        match factor {
            Some(v) => {
                for (hi, row) in h.iter_mut().zip(blocks.by_ref().take(N)) {
                    *hi += row.iter().zip(v.iter()).map(|(p, vj)| p * vj).sum::<f64>();
                }
            }
            None => {
                let g = blocks.next().unwrap_or_default();
                for (hi, gi) in h.iter_mut().zip(g) {
                    *hi += gi;
                }
            }
        }
    }
    Estimate { h, inertia: None }
}

impl<const N: usize, const D: usize> LinkCompensation<N> for NnCompensation<N, D> {
    type Scratch = NnScratch<N>;

    fn scratch(&self) -> NnScratch<N> {
        NnScratch {
            phi: self.net.basis_buffer(),
            signals: vec![0.0; 2 * N * N + N],
            predictions: vec![0.0; 2 * N * N + N],
            input: None,
            shadow: self.weights.clone(),
            staged: None,
        }
    }

    /// `h = M̂ Ȧ + Ĉ A + Ĝ` with the current weights: the basis `φ(Z)` once
    /// ([`RbfNet::basis_into`]), one pass over the stacked weights
    /// ([`WeightBlock::predict_into`]). Stages nothing.
    fn estimate(
        &self,
        input: &CompensationInput<N>,
        scratch: &mut NnScratch<N>,
    ) -> Result<Estimate<N>, ControlError> {
        scratch.staged = None;
        let z = self.network_input(input);
        self.net.basis_into(&z, &mut scratch.phi)?;
        self.weights
            .predict_into(&scratch.phi, &mut scratch.predictions)?;
        scratch.input = Some(*input);
        Ok(link_estimate(input, &scratch.predictions))
    }

    /// The estimate, and the adaptation step (17) at this point staged in the scratch's
    /// shadow weights, in one pass over the weights ([`RbfNet::predict_adapt_into`]): the
    /// predictions `ŷ_i = w_iᵀ φ` use the weights on entry (those of `t_k`, which `h` needs),
    /// and the same loads of `w_i` give their step of `ẇ_i = −Γ(φ s_i + σ w_i)` over `dt`
    /// (update (17), [`docs/math.md`](crate::math) §4) into the shadow, with the signals of
    /// [`LinkCompensation::adapt`] (the `Ĉ` rows with the step before's `A`). One pass is
    /// possible because the signal `s` does not depend on `h`: the laws adapt on `z` or on
    /// `η` against the command filter of the step before, both known before the estimate
    /// (the controller calls [`LinkCompensation::estimate`] where it is not, and `adapt`
    /// then takes a second pass). The weights themselves do not change:
    /// [`LinkCompensation::adapt`] with the same request swaps the shadow in (O(1)), so a
    /// step that fails after the estimate leaves them as they were.
    ///
    /// With adaptation off this is [`LinkCompensation::estimate`]: the prediction pass only.
    /// If the fused step refuses the request (signals that overflow), nothing is staged and
    /// this too is the plain estimate; [`LinkCompensation::adapt`] then runs its own update
    /// (with its fallback to this step's `A`) and reports its error.
    fn estimate_staged(
        &self,
        input: &CompensationInput<N>,
        adaptation: &Adaptation<N>,
        scratch: &mut NnScratch<N>,
    ) -> Result<Estimate<N>, ControlError> {
        if !self.adapt {
            return self.estimate(input, scratch);
        }
        let lagged = CompensationInput {
            a: self.previous_a.unwrap_or(input.a),
            ..*input
        };
        fill_signals(&mut scratch.signals, &lagged, &adaptation.signal);
        let z = self.network_input(input);
        let staged = self.net.predict_adapt_into(
            &z,
            adaptation.dt,
            &mut scratch.phi,
            &mut [StagedStep {
                from: &self.weights,
                to: &mut scratch.shadow,
                law: &self.law,
                signals: &scratch.signals,
                out: &mut scratch.predictions,
            }],
        );
        if staged.is_err() {
            return self.estimate(input, scratch);
        }
        scratch.input = Some(*input);
        scratch.staged = Some(StagedUpdate {
            adaptation: *adaptation,
            generation: self.generation,
        });
        Ok(link_estimate(input, &scratch.predictions))
    }

    /// Adaptation (17) at the basis of the last estimate: `ẇ_M,ij = −Γ(φ s_i Ȧ_j + σ w_M,ij)`,
    /// `ẇ_C,ij = −Γ(φ s_i A_j + σ w_C,ij)`, `ẇ_G,i = −Γ(φ s_i + σ w_G,i)`, one pass over the
    /// stacked weights ([`WeightBlock::adapt`]; the same update, bit for bit, as the fused
    /// [`RbfNet::predict_adapt`]). Nothing to do with adaptation off or before any estimate.
    /// When the last estimate staged this very step ([`LinkCompensation::estimate_staged`]
    /// with the same `s` and `dt`, on the same weights), its shadow is swapped in instead:
    /// no second pass.
    ///
    /// The `Ĉ` rows take `A` of the step before (`A(t_{k−1})`; on the first step `A(t_k)`):
    /// `A = ẋ_d − D_d⁻¹(K_d e + τ_f)` and the law's `z = ẋ − A` carry the same force sample
    /// with opposite signs, so the product `s_i A_j` of one sample has the mean `−σ_f²/d²`
    /// (force noise of variance `σ_f²`, `D_d = d I`) whatever the error: a drift of the `Ĉ`
    /// weights that the noise alone drives. One sample apart, white noise shares nothing
    /// ([`docs/math.md`](crate::math) §4, *Noise in the regressor*).
    fn adapt(
        &mut self,
        adaptation: &Adaptation<N>,
        scratch: &mut NnScratch<N>,
    ) -> Result<(), ControlError> {
        let Some(input) = scratch.input.filter(|_| self.adapt) else {
            return Ok(());
        };
        if scratch
            .staged
            .take()
            .is_some_and(|staged| staged.is_for(adaptation, self.generation))
        {
            core::mem::swap(&mut self.weights, &mut scratch.shadow);
            self.previous_a = Some(input.a);
            self.generation = self.generation.wrapping_add(1);
            return Ok(());
        }
        let lagged = CompensationInput {
            a: self.previous_a.unwrap_or(input.a),
            ..input
        };
        fill_signals(&mut scratch.signals, &lagged, &adaptation.signal);
        let update = self
            .weights
            .adapt(&scratch.phi, &scratch.signals, &self.law, adaptation.dt);
        if update.is_err() && lagged.a != input.a {
            // The step before's `A` made the signals overflow (an extreme sample before this
            // one): this step's own, so that no one sample can stall the adaptation for good.
            fill_signals(&mut scratch.signals, &input, &adaptation.signal);
            self.weights
                .adapt(&scratch.phi, &scratch.signals, &self.law, adaptation.dt)?;
        } else {
            update?;
        }
        self.previous_a = Some(input.a);
        self.generation = self.generation.wrapping_add(1);
        Ok(())
    }

    fn learning(&self) -> Option<&dyn Learning> {
        Some(self)
    }

    fn learning_mut(&mut self) -> Option<&mut dyn Learning> {
        Some(self)
    }
}

impl<const N: usize, const D: usize> Learning for NnCompensation<N, D> {
    /// `‖W_M‖_F, ‖W_C‖_F, ‖W_G‖_F`, each over its rows of the stacked block, summed in row
    /// order.
    fn weight_norms(&self) -> [f64; 3] {
        rows(N).map(|range| {
            sqrt(
                range
                    .flat_map(|i| self.weights.weights(i))
                    .map(|w| w * w)
                    .sum::<f64>(),
            )
        })
    }

    fn adapting(&self) -> bool {
        self.adapt
    }

    fn set_adapting(&mut self, on: bool) {
        self.adapt = on;
    }
}
