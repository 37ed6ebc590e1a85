//! The paper's NN step (L = 256, D = 9; M̂, Ĉ, Ĝ with 4 + 4 + 2 outputs) in a loop:
//! a usage example of the fused path, and a quick timing of it (inputs computed in the loop)
//! and of the basis alone on every instruction set (`cargo run --release --example
//! nn_step`); the criterion benchmarks in `benches/` are the measurements of record.

use std::time::Instant;

use rbfnn::{
    AdaptLaw, BlockStep, Centres, Discretisation, Gain, GridAxis, RbfError, RbfNet, WeightBlock,
    Widths,
};

fn main() -> Result<(), RbfError> {
    let mut axes = [GridAxis::new(-1.0, 1.0, 2); 9];
    axes[8] = GridAxis::new(-1.0, 1.0, 1); // the bias centre: the midpoint 0
    let grid = Centres::grid(axes)?;
    let scattered = Centres::latin_hypercube(256, [(-1.0, 1.0); 9], 7)?;
    let law = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler)?;
    for (name, centres) in [("scattered", scattered), ("grid", grid)] {
        let net = RbfNet::new(centres, Widths::Uniform(2.0))?;
        let (mut m, mut c, mut g) = (
            WeightBlock::zeros(4, 256),
            WeightBlock::zeros(4, 256),
            WeightBlock::zeros(2, 256),
        );
        let (mut m_hat, mut c_hat, mut g_hat) = ([0.0; 4], [0.0; 4], [0.0; 2]);
        let mut phi = net.basis_buffer(); // 64-byte aligned: whole-cache-line vectors
        let iterations = 1_000_000;
        let start = Instant::now();
        for i in 0..iterations {
            let t = f64::from(i) * 1e-3;
            let z: [f64; 9] = core::array::from_fn(|a| (0.37 * a as f64 + t).sin() * 0.9);
            let s = [0.3 * t.cos(), -0.2, 0.1, 0.05];
            let mut steps = [
                BlockStep {
                    block: &mut m,
                    law: &law,
                    signals: &s,
                    out: &mut m_hat,
                },
                BlockStep {
                    block: &mut c,
                    law: &law,
                    signals: &s,
                    out: &mut c_hat,
                },
                BlockStep {
                    block: &mut g,
                    law: &law,
                    signals: &s[..2],
                    out: &mut g_hat,
                },
            ];
            net.predict_adapt(&z, 1e-3, &mut phi, &mut steps)?;
        }
        let per_step = start.elapsed().as_secs_f64() / f64::from(iterations);
        let zs: Vec<[f64; 9]> = (0..64)
            .map(|i| core::array::from_fn(|a| (0.37 * a as f64 + f64::from(i)).sin() * 0.9))
            .collect();
        for kernel in rbfnn::Kernel::available() {
            let net = net.clone().with_kernel(kernel);
            let start = Instant::now();
            for i in 0..iterations {
                net.basis_into(&zs[i as usize % 64], &mut phi)?;
            }
            let per_basis = start.elapsed().as_secs_f64() / f64::from(iterations);
            println!("basis only {:?}: {:.0} ns", kernel.isa(), per_basis * 1e9);
        }
        println!(
            "{name:>9} ({:?}, grid path: {}): {:.0} ns per step, |W_M| = {:.3e}",
            net.kernel().isa(),
            net.uses_grid_path(),
            per_step * 1e9,
            m.norm()
        );
    }
    Ok(())
}
