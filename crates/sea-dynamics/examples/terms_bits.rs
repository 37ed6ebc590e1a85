//! The paper's arm's `M`, `C`, `G`, tip position `x`, Jacobian `J`, task-space `M_x`, `C_x`,
//! `G_x` and inverse kinematics at 4,000 seeded states, as bit patterns, so that two builds of
//! the crate can be compared number by number (the crate README, *Without std*):
//!
//! ```text
//! cargo run -p sea-dynamics --example terms_bits > std.txt
//! cargo run -p sea-dynamics --example terms_bits --no-default-features --features libm > libm.txt
//! cargo run -p sea-dynamics --example terms_bits -- compare std.txt libm.txt [MAX]
//! ```
//!
//! `compare` prints, for each quantity, how many numbers differ and the largest difference in
//! units of `ε · s` (`s` the largest magnitude of that quantity at that state), and fails when
//! one exceeds `MAX` (0 by default: bit for bit).

use std::process::ExitCode;

use nalgebra::{SMatrix, Vector2};
use sea_dynamics::{
    InverseKinematics, Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink, TaskSpace,
    TwoLinkParams,
};

/// States per mass distribution.
const STATES: usize = 2_000;

/// The quantities of one line, in order, with their number of entries.
const QUANTITIES: [(&str, usize); 9] = [
    ("M", 4),
    ("C", 4),
    ("G", 2),
    ("x", 2),
    ("J", 4),
    ("M_x", 4),
    ("C_x", 4),
    ("G_x", 2),
    ("q(x)", 2),
];

/// xorshift64: the same states in every build.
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

fn push<const R: usize, const C: usize>(out: &mut Vec<f64>, m: &SMatrix<f64, R, C>) {
    out.extend(m.iter().copied());
}

/// Every quantity of [`QUANTITIES`] at one state, or `None` where the task-space view refuses
/// (near a singularity; both builds must then refuse alike, which the line records).
fn line(arm: &PlanarTwoLink, q: Vector2<f64>, qd: Vector2<f64>) -> Option<Vec<f64>> {
    let mut out = Vec::new();
    let t = arm.dynamics(&q, &qd).ok()?;
    push(&mut out, &t.inertia);
    push(&mut out, &t.coriolis);
    push(&mut out, &t.gravity);
    let x = arm.forward(&q);
    push(&mut out, &x);
    push(&mut out, &arm.jacobian(&q));
    let task = TaskSpace::new(*arm, arm.branch_of(&q))
        .at_joint(&q, &qd)
        .ok()?;
    push(&mut out, &task.terms.inertia);
    push(&mut out, &task.terms.coriolis);
    push(&mut out, &task.terms.gravity);
    push(&mut out, &arm.inverse(&x, arm.branch_of(&q)).ok()?);
    Some(out)
}

fn dump() {
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    let tau = core::f64::consts::TAU;
    for mass_distribution in [
        MassDistribution::UniformRods,
        MassDistribution::DistalPointMasses,
    ] {
        let arm = PlanarTwoLink::new(TwoLinkParams {
            mass_distribution,
            ..TwoLinkParams::PAPER
        })
        .expect("the paper's arm is valid");
        for _ in 0..STATES {
            let q = Vector2::new(rng.uniform(-tau, tau), rng.uniform(-tau, tau));
            let qd = Vector2::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
            match line(&arm, q, qd) {
                Some(v) => {
                    let hex: Vec<String> =
                        v.iter().map(|f| format!("{:016x}", f.to_bits())).collect();
                    println!("{}", hex.join(" "));
                }
                None => println!("refused"),
            }
        }
    }
}

fn parse(path: &str) -> Result<Vec<Option<Vec<f64>>>, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    text.lines()
        .map(|l| {
            if l == "refused" {
                return Ok(None);
            }
            l.split(' ')
                .map(|h| u64::from_str_radix(h, 16).map(f64::from_bits))
                .collect::<Result<Vec<_>, _>>()
                .map(Some)
                .map_err(|e| format!("{path}: {e}"))
        })
        .collect()
}

fn compare(a: &str, b: &str, max: f64) -> Result<bool, String> {
    let (a, b) = (parse(a)?, parse(b)?);
    if a.len() != b.len() {
        return Err(format!("{} lines against {}", a.len(), b.len()));
    }
    let mut differ = [0usize; QUANTITIES.len()];
    let mut worst = [0.0f64; QUANTITIES.len()];
    for (i, (la, lb)) in a.iter().zip(&b).enumerate() {
        let (Some(la), Some(lb)) = (la, lb) else {
            if la.is_some() != lb.is_some() {
                return Err(format!("line {}: refused in one build only", i + 1));
            }
            continue;
        };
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
            "{name:>5}: {} of {} numbers differ, largest difference {:.2} ε·s",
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
        [] => {
            dump();
            ExitCode::SUCCESS
        }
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
            eprintln!("usage: terms_bits | terms_bits compare A B [MAX]");
            ExitCode::FAILURE
        }
    }
}
