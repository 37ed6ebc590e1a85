//! The paper's NN step without std and without a heap: a `#![no_std]` library that a
//! microcontroller firmware would call, its network and weights in one statically sized,
//! 64-byte aligned [`Buffers`]. A crate of its own (outside the workspace), so that its whole
//! dependency graph is rbfnn's no_std graph (no dev-dependencies); it builds for a target
//! that has no std at all (the rbfnn README, *Without std*), and its test runs it on the host:
//!
//! ```text
//! cargo build --manifest-path crates/rbfnn/embedded/Cargo.toml --target thumbv7em-none-eabihf
//! cargo test --manifest-path crates/rbfnn/embedded/Cargo.toml
//! ```
//!
//! The grid is the paper's (2 levels on 8 axes and a bias axis: L = 256); M̂, Ĉ and Ĝ share
//! one law, so they are one stacked block of 4 + 4 + 2 = 10 outputs.

#![cfg_attr(not(test), no_std)]

use rbfnn::{
    AdaptLaw, BlockStep, Centres, Discretisation, Gain, GridAxis, RbfError, RbfNet, WeightBlock,
    Widths, centres_len, padded_nodes,
};

/// Inputs: 8 signals and the bias.
pub const DIM: usize = 9;
/// Nodes of the paper's grid.
pub const NODES: usize = 256;
/// Outputs of the stacked M̂ (4), Ĉ (4), Ĝ (2) block.
pub const OUTPUTS: usize = 10;

/// Every value the network and its weights keep, in one static-sized, aligned block (each
/// array's length is a multiple of 8 values, so each starts on a 64-byte boundary too).
#[repr(C, align(64))]
pub struct Buffers {
    coords: [f64; centres_len(DIM, NODES)],
    neg_q: [f64; padded_nodes(NODES)],
    weights: [f64; OUTPUTS * NODES],
    phi: [f64; NODES],
}

impl Buffers {
    /// All zeros (e.g. for a `static`).
    #[must_use]
    pub const fn new() -> Self {
        Self {
            coords: [0.0; centres_len(DIM, NODES)],
            neg_q: [0.0; padded_nodes(NODES)],
            weights: [0.0; OUTPUTS * NODES],
            phi: [0.0; NODES],
        }
    }
}

impl Default for Buffers {
    fn default() -> Self {
        Self::new()
    }
}

/// The paper's network, its weights (zero at the start) and law, in borrowed [`Buffers`].
pub struct PaperNn<'a> {
    net: RbfNet<DIM, &'a mut [f64]>,
    block: WeightBlock<&'a mut [f64]>,
    phi: &'a mut [f64],
    law: AdaptLaw,
}

impl<'a> PaperNn<'a> {
    /// The network of the paper (width 2, Γ = 100·I, σ = 0.02, forward Euler) in `buffers`.
    ///
    /// # Errors
    /// None for these constants; any [`RbfError`] of the builders otherwise.
    pub fn new(buffers: &'a mut Buffers) -> Result<Self, RbfError> {
        let Buffers {
            coords,
            neg_q,
            weights,
            phi,
        } = buffers;
        let mut axes = [GridAxis::new(-1.0, 1.0, 2); DIM];
        axes[DIM - 1] = GridAxis::new(1.0, 1.0, 1);
        let centres = Centres::grid_in(axes, &mut coords[..])?;
        let net = RbfNet::new_in(centres, Widths::Uniform(2.0), &mut neg_q[..])?;
        weights.fill(0.0);
        Ok(Self {
            net,
            block: WeightBlock::from_storage(OUTPUTS, NODES, &mut weights[..])?,
            phi: &mut phi[..],
            law: AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler)?,
        })
    }

    /// One control step: `out = Ŵᵀφ(z)` with the weights before the step, then one
    /// adaptation step over `dt` driven by `signals` (allocation-free).
    ///
    /// # Errors
    /// [`RbfError::NonFinite`] for a non-finite input, [`RbfError::InvalidParameter`] for
    /// `dt ≤ 0`; nothing is changed then.
    pub fn step(
        &mut self,
        z: &[f64; DIM],
        signals: &[f64; OUTPUTS],
        dt: f64,
        out: &mut [f64; OUTPUTS],
    ) -> Result<(), RbfError> {
        self.net.predict_adapt(
            z,
            dt,
            self.phi,
            &mut [BlockStep {
                block: &mut self.block,
                law: &self.law,
                signals,
                out,
            }],
        )
    }

    /// `‖Ŵ‖_F`.
    #[must_use]
    pub fn norm(&self) -> f64 {
        self.block.norm()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One step from zero weights at `z` with signals `s` gives `w_i = −γ dt s_i φ(z)`, so
    /// the next prediction at `z` is `−γ dt s_i ‖φ(z)‖²`, with `φ` by the textbook formula.
    #[test]
    fn a_second_step_predicts_the_first_steps_update() {
        let mut buffers = Box::new(Buffers::new());
        let mut nn = PaperNn::new(&mut buffers).unwrap();
        let z = [0.3, -0.2, 0.1, 0.0, 0.5, -0.5, 0.2, 0.1, 1.0];
        let s: [f64; OUTPUTS] = core::array::from_fn(|i| 0.1 * i as f64 - 0.4);
        let mut out = [1.0; OUTPUTS];
        nn.step(&z, &s, 1e-3, &mut out).unwrap();
        assert_eq!(out, [0.0; OUTPUTS]);
        nn.step(&z, &s, 1e-3, &mut out).unwrap();
        // Node k's centre: axis a < 8 at +1 if bit a of k is set, else −1; the bias axis at 1.
        let centre = |k: usize, a: usize| {
            if a == DIM - 1 || (k >> a) & 1 == 1 {
                1.0
            } else {
                -1.0
            }
        };
        let phi2: f64 = (0..NODES)
            .map(|k| {
                let d2: f64 = (0..DIM).map(|a| (z[a] - centre(k, a)).powi(2)).sum();
                (-d2 / 4.0).exp().powi(2)
            })
            .sum();
        for (i, &y) in out.iter().enumerate() {
            let want = -100.0 * 1e-3 * s[i] * phi2;
            let tolerance = 1e-12 * want.abs().max(1e-12);
            assert!((y - want).abs() <= tolerance, "output {i}: {y} vs {want}");
        }
        assert!(nn.norm() > 0.0);
        let mut bad = z;
        bad[0] = f64::NAN;
        assert!(nn.step(&bad, &s, 1e-3, &mut out).is_err());
    }
}
