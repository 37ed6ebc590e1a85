//! The paper's network on the portable scalar kernel, as bit patterns, so that two builds of
//! the crate can be compared number by number (the crate README, *Without std*): at 2,000
//! seeded points, the basis by the grid path and by the direct path, and the predictions of
//! two stacked 10-output blocks taking one fused step each, one with a forward-Euler law and
//! one with `ExactDecay` (its coefficients call `expm1`), and the two blocks' norms (`sqrt`).
//! The network lives in caller buffers, so every build runs it, `alloc` or not:
//!
//! ```text
//! cargo run -p rbfnn --example step_bits > std.txt
//! cargo run -p rbfnn --example step_bits --no-default-features --features libm > libm.txt
//! tools/compare_bits.py std.txt libm.txt [MAX]
//! ```
//!
//! The first line names the quantities of each line (`# layout: [["name", count], …]`);
//! `tools/compare_bits.py` prints, for each quantity, how many numbers differ and the largest difference in
//! units of `ε · s` (`s` the largest magnitude of that quantity at that point), and fails when
//! one exceeds `MAX` (0 by default: bit for bit).

use std::process::ExitCode;

use rbfnn::{
    AdaptLaw, BlockStep, Centres, Discretisation, Gain, GridAxis, Isa, Kernel, RbfError, RbfNet,
    WeightBlock, Widths, centres_len, padded_nodes,
};

/// Points (and steps).
const POINTS: usize = 2_000;
const NODES: usize = 256;
const OUTPUTS: usize = 10;

/// The quantities of one line, in order, with their number of entries.
const QUANTITIES: [(&str, usize); 5] = [
    ("φ grid", NODES),
    ("φ direct", NODES),
    ("ŷ Euler", OUTPUTS),
    ("ŷ ExactDecay", OUTPUTS),
    ("‖W‖", 2),
];

/// xorshift64: the same points in every build.
struct Rng(u64);

impl Rng {
    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        lo + (hi - lo) * ((self.0 >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn dump() -> Result<(), RbfError> {
    print_layout();
    let mut axes = [GridAxis::new(-1.0, 1.0, 2); 9];
    axes[8] = GridAxis::new(-1.0, 1.0, 1);
    let (mut coords, mut neg_q) = (
        vec![0.0; centres_len(9, NODES)],
        vec![0.0; padded_nodes(NODES)],
    );
    let centres = Centres::grid_in(axes, &mut coords[..])?;
    let net = RbfNet::new_in(centres, Widths::Uniform(2.0), &mut neg_q[..])?
        .with_kernel(Kernel::new(Isa::Scalar)?);
    let euler = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::Euler)?;
    let exact = AdaptLaw::new(Gain::Scalar(100.0), 0.02, Discretisation::ExactDecay)?;
    let (mut w1, mut w2) = (vec![0.0; OUTPUTS * NODES], vec![0.0; OUTPUTS * NODES]);
    let scalar = Kernel::new(Isa::Scalar)?;
    let mut b1 = WeightBlock::from_storage(OUTPUTS, NODES, &mut w1[..])?.with_kernel(scalar);
    let mut b2 = WeightBlock::from_storage(OUTPUTS, NODES, &mut w2[..])?.with_kernel(scalar);
    let (mut grid, mut direct) = (vec![0.0; NODES], vec![0.0; NODES]);
    let (mut y1, mut y2) = ([0.0; OUTPUTS], [0.0; OUTPUTS]);
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..POINTS {
        let mut z: [f64; 9] = core::array::from_fn(|_| rng.uniform(-1.5, 1.5));
        z[8] = 1.0;
        let signals: [f64; OUTPUTS] = core::array::from_fn(|_| rng.uniform(-1.0, 1.0));
        net.basis_direct_into(&z, &mut direct)?;
        net.predict_adapt(
            &z,
            1e-3,
            &mut grid,
            &mut [
                BlockStep {
                    block: &mut b1,
                    law: &euler,
                    signals: &signals,
                    out: &mut y1,
                },
                BlockStep {
                    block: &mut b2,
                    law: &exact,
                    signals: &signals,
                    out: &mut y2,
                },
            ],
        )?;
        let line: Vec<String> = grid
            .iter()
            .chain(&direct)
            .chain(&y1)
            .chain(&y2)
            .chain(&[b1.norm(), b2.norm()])
            .map(|f| format!("{:016x}", f.to_bits()))
            .collect();
        println!("{}", line.join(" "));
    }
    Ok(())
}

/// The first line of the dump: the quantities of each line, for `tools/compare_bits.py`.
fn print_layout() {
    let entries: Vec<String> = QUANTITIES
        .iter()
        .map(|(name, n)| format!("[\"{name}\", {n}]"))
        .collect();
    println!("# layout: [{}]", entries.join(", "));
}

fn main() -> ExitCode {
    match dump() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
