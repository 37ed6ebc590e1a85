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
//! cargo run -p rbfnn --example step_bits -- compare std.txt libm.txt [MAX]
//! ```
//!
//! `compare` prints, for each quantity, how many numbers differ and the largest difference in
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
    let mut axes = [GridAxis::new(-1.0, 1.0, 2); 9];
    axes[8] = GridAxis::new(1.0, 1.0, 1);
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

fn parse(path: &str) -> Result<Vec<Vec<f64>>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    text.lines()
        .map(|l| {
            l.split(' ')
                .map(|h| u64::from_str_radix(h, 16).map(f64::from_bits))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| format!("{path}: {e}"))
        })
        .collect()
}

fn compare(a: &str, b: &str, max: f64) -> Result<bool, String> {
    let (a, b) = (parse(a)?, parse(b)?);
    let width: usize = QUANTITIES.iter().map(|(_, n)| n).sum();
    if a.len() != b.len() || a.iter().chain(&b).any(|l| l.len() != width) {
        return Err(format!(
            "{} lines against {}, or a line not of {width} numbers",
            a.len(),
            b.len()
        ));
    }
    let mut differ = [0usize; QUANTITIES.len()];
    let mut worst = [0.0f64; QUANTITIES.len()];
    for (la, lb) in a.iter().zip(&b) {
        let mut at = 0;
        for (k, (_, n)) in QUANTITIES.iter().enumerate() {
            let (va, vb) = (&la[at..at + n], &lb[at..at + n]);
            let scale = va.iter().fold(f64::MIN_POSITIVE, |s, v| s.max(v.abs()));
            for (x, y) in va.iter().zip(vb) {
                if x.to_bits() != y.to_bits() {
                    differ[k] += 1;
                    worst[k] = worst[k].max((x - y).abs() / (f64::EPSILON * scale));
                }
            }
            at += n;
        }
    }
    let mut ok = true;
    for (k, (name, n)) in QUANTITIES.iter().enumerate() {
        println!(
            "{name:>12}: {} of {} numbers differ, largest difference {:.2} ε·s",
            differ[k],
            n * a.len(),
            worst[k]
        );
        ok &= worst[k] <= max && (max > 0.0 || differ[k] == 0);
    }
    Ok(ok)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.as_slice() {
        [] => match dump() {
            Ok(()) => ExitCode::SUCCESS,
            Err(e) => {
                eprintln!("error: {e}");
                ExitCode::FAILURE
            }
        },
        [cmd, a, b, rest @ ..] if cmd == "compare" && rest.len() <= 1 => {
            let max = match rest.first().map(|m| m.parse::<f64>()) {
                None => Ok(0.0),
                Some(Ok(m)) if m >= 0.0 => Ok(m),
                Some(_) => Err(format!("MAX must be a number >= 0, got {:?}", rest[0])),
            };
            match max.and_then(|max| compare(a, b, max)) {
                Ok(true) => ExitCode::SUCCESS,
                Ok(false) => {
                    eprintln!("the builds differ by more than allowed");
                    ExitCode::FAILURE
                }
                Err(e) => {
                    eprintln!("error: {e}");
                    ExitCode::FAILURE
                }
            }
        }
        _ => {
            eprintln!("usage: step_bits | step_bits compare A B [MAX]");
            ExitCode::FAILURE
        }
    }
}
