//! The C floor of the NN kernels (`csrc/floor.c`, built by `build.rs` with the `cc` crate):
//! rbfnn's algorithms in plain intrinsics, one function per instruction set, called only
//! when the CPU has it. `cargo xtask bench` times them next to rbfnn in the same run and
//! reports the ratio; the tests below check that they compute rbfnn's numbers.

use rbfnn::{BasisBuffer, Centres, Isa, Widths};

/// Input dimension of the C kernels (the paper's network).
pub const D: usize = 9;

unsafe extern "C" {
    fn floor_step_avx2(
        coords: *const f64,
        stride: usize,
        neg_q: *const f64,
        nodes: usize,
        z: *const f64,
        phi: *mut f64,
        v: *mut f64,
        rows: usize,
        scale: *mut f64,
        signals: *const f64,
        decay: f64,
        step: f64,
        y: *mut f64,
    );
    fn floor_step_avx512(
        coords: *const f64,
        stride: usize,
        neg_q: *const f64,
        nodes: usize,
        z: *const f64,
        phi: *mut f64,
        v: *mut f64,
        rows: usize,
        scale: *mut f64,
        signals: *const f64,
        decay: f64,
        step: f64,
        y: *mut f64,
    );
    fn floor_batch_avx2(
        coords: *const f64,
        stride: usize,
        neg_q: *const f64,
        nodes: usize,
        points: *const f64,
        count: usize,
        out: *mut f64,
    );
    fn floor_batch_avx512(
        coords: *const f64,
        stride: usize,
        neg_q: *const f64,
        nodes: usize,
        points: *const f64,
        count: usize,
        out: *mut f64,
    );
}

/// An instruction set of the C floor that this CPU has (holding one proves it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Floor(Isa);

impl Floor {
    /// The floor for `isa`, if it is AVX2 or AVX-512 and this CPU has it.
    #[must_use]
    pub fn new(isa: Isa) -> Option<Self> {
        let present = match isa {
            Isa::Avx2 => is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma"),
            Isa::Avx512 => is_x86_feature_detected!("avx512f"),
            _ => false,
        };
        present.then_some(Self(isa))
    }

    /// Every floor this CPU can run, widest first.
    pub fn available() -> impl Iterator<Item = Floor> {
        [Isa::Avx512, Isa::Avx2].into_iter().filter_map(Self::new)
    }

    /// The instruction set (the rbfnn kernel to compare with).
    #[must_use]
    pub fn isa(self) -> Isa {
        self.0
    }

    /// Lower-case name for benchmark ids: `avx2`, `avx512`.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self.0 {
            Isa::Avx512 => "avx512",
            _ => "avx2",
        }
    }
}

/// A network in the C kernels' layout (rbfnn's): `D` axes of `stride` values, `−1/b²`,
/// 64-byte aligned, the node count a multiple of 8.
#[derive(Debug, Clone)]
pub struct FloorNet {
    coords: BasisBuffer,
    neg_q: BasisBuffer,
    nodes: usize,
}

/// A weight block `w_i = scale·v_i` (rows of `nodes` values, row-major), as rbfnn keeps it.
#[derive(Debug, Clone)]
pub struct FloorBlock {
    /// The stored vectors.
    pub v: BasisBuffer,
    /// The block's scale.
    pub scale: f64,
    /// Number of rows.
    pub rows: usize,
}

impl FloorBlock {
    /// `rows` rows of zeros over `nodes` nodes.
    #[must_use]
    pub fn zeros(rows: usize, nodes: usize) -> Self {
        Self {
            v: BasisBuffer::zeros(rows * nodes),
            scale: 1.0,
            rows,
        }
    }

    /// The weights `scale·v`, row-major.
    #[must_use]
    pub fn weights(&self) -> Vec<f64> {
        self.v.iter().map(|v| self.scale * v).collect()
    }
}

impl FloorNet {
    /// The network of `centres` and `widths`, or `None` unless the node count is a multiple
    /// of 8 and the widths are valid.
    #[must_use]
    pub fn new(centres: &Centres<D>, widths: &Widths) -> Option<Self> {
        let nodes = centres.len();
        if !nodes.is_multiple_of(8) {
            return None;
        }
        let mut coords = BasisBuffer::zeros(D * nodes);
        for (a, axis) in coords.chunks_exact_mut(nodes).enumerate() {
            axis.copy_from_slice(centres.axis(a)?);
        }
        let mut neg_q = BasisBuffer::zeros(nodes);
        for (k, q) in neg_q.iter_mut().enumerate() {
            let b = widths.get(k)?;
            *q = -1.0 / (b * b);
        }
        Some(Self {
            coords,
            neg_q,
            nodes,
        })
    }

    /// Number of nodes.
    #[must_use]
    pub fn nodes(&self) -> usize {
        self.nodes
    }

    /// One NN step on the direct path (rbfnn's `RbfNet::predict_adapt` with one block and
    /// a scalar-gain law whose step coefficients are `decay` and `step`): `φ(z)` into `phi`,
    /// `y_i = w_iᵀ φ` (weights on entry), then `w_i ← decay·w_i − step·s_i·φ`.
    ///
    /// # Panics
    /// If `phi` is not `nodes()` long, or `signals` and `y` are not `block.rows` long, or
    /// the block is not `block.rows × nodes()`.
    #[allow(clippy::too_many_arguments, reason = "the C kernel's signature")]
    pub fn step(
        &self,
        floor: Floor,
        z: &[f64; D],
        phi: &mut [f64],
        block: &mut FloorBlock,
        signals: &[f64],
        (decay, step): (f64, f64),
        y: &mut [f64],
    ) {
        assert_eq!(phi.len(), self.nodes, "phi");
        assert_eq!(block.v.len(), block.rows * self.nodes, "block");
        assert!(signals.len() == block.rows && y.len() == block.rows, "rows");
        let kernel = match floor.0 {
            Isa::Avx512 => floor_step_avx512,
            _ => floor_step_avx2,
        };
        // SAFETY: `floor` proves the CPU has the function's instruction set; every pointer
        // covers the lengths the C function reads or writes (checked above: D coordinates
        // of `nodes` values, `nodes` of phi and neg_q, `rows × nodes` weights, `rows`
        // signals and predictions).
        unsafe {
            kernel(
                self.coords.as_ptr(),
                self.nodes,
                self.neg_q.as_ptr(),
                self.nodes,
                z.as_ptr(),
                phi.as_mut_ptr(),
                block.v.as_mut_ptr(),
                block.rows,
                &raw mut block.scale,
                signals.as_ptr(),
                decay,
                step,
                y.as_mut_ptr(),
            );
        }
    }

    /// The basis matrix of `count` points (`points[a·count + i]` is coordinate `a` of point
    /// `i`) into `out` (column-major: `out[k·count + i] = φ_k(p_i)`).
    ///
    /// # Panics
    /// If `points` is not `D·count` long or `out` not `nodes()·count`.
    pub fn batch(&self, floor: Floor, points: &[f64], count: usize, out: &mut [f64]) {
        assert_eq!(points.len(), D * count, "points");
        assert_eq!(out.len(), self.nodes * count, "out");
        let kernel = match floor.0 {
            Isa::Avx512 => floor_batch_avx512,
            _ => floor_batch_avx2,
        };
        // SAFETY: `floor` proves the instruction set; the lengths are checked above.
        unsafe {
            kernel(
                self.coords.as_ptr(),
                self.nodes,
                self.neg_q.as_ptr(),
                self.nodes,
                points.as_ptr(),
                count,
                out.as_mut_ptr(),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rbfnn::{AdaptLaw, BlockStep, Discretisation, Gain, Kernel, RbfNet, WeightBlock};

    fn net() -> (Centres<D>, Widths) {
        let centres = Centres::latin_hypercube(256, [(-1.0, 1.0); D], 7).expect("box");
        (centres, Widths::Uniform(2.0))
    }

    fn point(t: f64) -> [f64; D] {
        core::array::from_fn(|a| (0.37 * a as f64 + t).sin() * 0.9)
    }

    /// 6,000 steps of the stacked 10-row block (the scale leaves its range and is folded
    /// back near step 5,540): φ, predictions and weights equal rbfnn's on the same
    /// instruction set, bit for bit.
    #[test]
    fn the_c_step_computes_rbfnns_numbers() {
        let (centres, widths) = net();
        let floor_net = FloorNet::new(&centres, &widths).expect("256 nodes");
        let (gamma, sigma, dt) = (100.0, 0.02, 1e-3);
        let law = AdaptLaw::new(Gain::Scalar(gamma), sigma, Discretisation::Euler).expect("law");
        let coefficients = (1.0 - gamma * sigma * dt, gamma * dt);
        let signals = [0.3, -0.2, 0.1, 0.05, 0.2, 0.1, -0.3, 0.4, 0.5, -0.5];
        let mut checked = 0;
        for floor in Floor::available() {
            let kernel = Kernel::new(floor.isa()).expect("the floor's ISA");
            let rust = RbfNet::new(centres.clone(), widths.clone())
                .expect("net")
                .with_kernel(kernel);
            let mut block = WeightBlock::zeros(10, 256).with_kernel(kernel);
            let mut c_block = FloorBlock::zeros(10, 256);
            let (mut phi, mut c_phi) = (rust.basis_buffer(), rust.basis_buffer());
            let (mut y, mut c_y) = ([0.0; 10], [0.0; 10]);
            for n in 0..6000 {
                let z = point(f64::from(n) * 0.01);
                let mut steps = [BlockStep {
                    block: &mut block,
                    law: &law,
                    signals: &signals,
                    out: &mut y,
                }];
                rust.predict_adapt(&z, dt, &mut phi, &mut steps)
                    .expect("step");
                floor_net.step(
                    floor,
                    &z,
                    &mut c_phi,
                    &mut c_block,
                    &signals,
                    coefficients,
                    &mut c_y,
                );
                assert_eq!(bits(&phi), bits(&c_phi), "{:?} phi, step {n}", floor.isa());
                assert_eq!(bits(&y), bits(&c_y), "{:?} y, step {n}", floor.isa());
            }
            assert_eq!(bits(&block.to_vec()), bits(&c_block.weights()));
            // Unfolded, the scale would be 0.998⁶⁰⁰⁰ ≈ 6·10⁻⁶.
            assert!(c_block.scale > 0.1, "the scale was folded back");
            checked += 1;
        }
        eprintln!("checked {checked} C floor(s)");
    }

    /// The C batch equals rbfnn's batch on the same instruction set, bit for bit, with a
    /// partial last tile and a partial last vector.
    #[test]
    fn the_c_batch_computes_rbfnns_numbers() {
        let (centres, widths) = net();
        let floor_net = FloorNet::new(&centres, &widths).expect("256 nodes");
        let count = 203;
        let points: Vec<[f64; D]> = (0..count).map(|i| point(i as f64 * 0.07)).collect();
        let soa: Vec<f64> = (0..D)
            .flat_map(|a| points.iter().map(move |p| p[a]))
            .collect();
        let mat = faer::Mat::from_fn(count, D, |i, a| points[i][a]);
        for floor in Floor::available() {
            let kernel = Kernel::new(floor.isa()).expect("the floor's ISA");
            let rust = RbfNet::new(centres.clone(), widths.clone())
                .expect("net")
                .with_kernel(kernel);
            let phi = rust.basis_batch(mat.as_ref()).expect("batch");
            let mut out = vec![f64::NAN; 256 * count];
            floor_net.batch(floor, &soa, count, &mut out);
            for k in 0..256 {
                for i in 0..count {
                    assert_eq!(phi[(i, k)].to_bits(), out[k * count + i].to_bits());
                }
            }
        }
    }

    fn bits(x: &[f64]) -> Vec<u64> {
        x.iter().map(|v| v.to_bits()).collect()
    }
}
