//! The paper's arm's `M`, `C`, `G`, tip position `x`, Jacobian `J`, task-space `M_x`, `C_x`,
//! `G_x` and inverse kinematics at 4,000 seeded states, as bit patterns, so that two builds of
//! the crate can be compared number by number (the crate README, *Without std*):
//!
//! ```text
//! cargo run -p sea-dynamics --example terms_bits > std.txt
//! cargo run -p sea-dynamics --example terms_bits --no-default-features --features libm > libm.txt
//! tools/compare_bits.py std.txt libm.txt [MAX]
//! ```
//!
//! The first line names the quantities of each line (`# layout: [["name", count], …]`);
//! `tools/compare_bits.py` prints, for each quantity, how many numbers differ and the largest difference in
//! units of `ε · s` (`s` the largest magnitude of that quantity at that state), and fails when
//! one exceeds `MAX` (0 by default: bit for bit).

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
    print_layout();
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

/// The first line of the dump: the quantities of each line, for `tools/compare_bits.py`.
fn print_layout() {
    let entries: Vec<String> = QUANTITIES
        .iter()
        .map(|(name, n)| format!("[\"{name}\", {n}]"))
        .collect();
    println!("# layout: [{}]", entries.join(", "));
}

fn main() {
    dump();
}
