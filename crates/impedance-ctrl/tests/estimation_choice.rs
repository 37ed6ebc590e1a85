//! Which estimator for positions and for the force: every candidate on the paper path against
//! the paper's wall, read by the `lab` and `harsh` rigs (`docs/math.md` §6.1). Prints the
//! table with
//! `cargo test -p impedance-ctrl --test integration estimation_choice -- --nocapture`.

use crate::estimation_support::{DT, HARSH, LAB, Rig, Sample, record, rms_and_lag};
use impedance_ctrl::ForceRate;
use impedance_ctrl::estimation::{AlphaBeta, AlphaBetaGamma, BiasTare, Levant};
use nalgebra::Vector2;

/// A candidate estimator and its one tuning knob.
#[derive(Debug, Clone, Copy)]
enum Candidate {
    /// The backward difference `(y_k − y_{k−1})/dt`, the signal itself unfiltered.
    Difference,
    /// The first-order filtered derivative `s/(τ s + 1)` of [`ForceRate`] (τ in s).
    FirstOrder(f64),
    /// The α-β observer (bandwidth in rad/s).
    AlphaBeta(f64),
    /// The α-β-γ observer (bandwidth in rad/s).
    AlphaBetaGamma(f64),
    /// Levant's differentiator (`L` in units per s²).
    Levant(f64),
}

impl Candidate {
    /// `(estimate, rate)` for each sample of `y`.
    fn run(&self, y: &[Vector2<f64>]) -> Vec<(Vector2<f64>, Vector2<f64>)> {
        let mut out = Vec::with_capacity(y.len());
        match *self {
            Candidate::Difference => {
                let mut last = y[0];
                for yk in y {
                    out.push((*yk, (yk - last) / DT));
                    last = *yk;
                }
            }
            Candidate::FirstOrder(tau) => {
                let mut f = ForceRate::<2>::new(tau);
                for yk in y {
                    let (rate, next) = f.estimate(yk, DT);
                    f = next;
                    out.push((yk - rate * tau, rate));
                }
            }
            Candidate::AlphaBeta(w) => {
                let mut o = AlphaBeta::<2>::new(w).unwrap();
                for yk in y {
                    let (x, next) = o.update(yk, DT).unwrap();
                    o = next;
                    out.push((x[0], x[1]));
                }
            }
            Candidate::AlphaBetaGamma(w) => {
                let mut o = AlphaBetaGamma::<2>::new(w).unwrap();
                for yk in y {
                    let (x, next) = o.update(yk, DT).unwrap();
                    o = next;
                    out.push((x[0], x[1]));
                }
            }
            Candidate::Levant(l) => {
                let mut o = Levant::<2>::new(l).unwrap();
                for yk in y {
                    let (x, next) = o.update(yk, DT).unwrap();
                    o = next;
                    out.push(x);
                }
            }
        }
        out
    }
}

/// The candidates tried on positions.
fn position_candidates() -> Vec<Candidate> {
    let mut c = vec![Candidate::Difference];
    c.extend([0.002, 0.005, 0.01, 0.02].map(Candidate::FirstOrder));
    c.extend([25.0, 50.0, 100.0, 200.0, 400.0].map(Candidate::AlphaBeta));
    c.extend([25.0, 50.0, 100.0, 200.0, 400.0].map(Candidate::AlphaBetaGamma));
    c.extend([2.0, 10.0, 50.0, 250.0].map(Candidate::Levant));
    c
}

/// The candidates tried on the force.
fn force_candidates() -> Vec<Candidate> {
    let mut c = vec![Candidate::FirstOrder(0.2), Candidate::FirstOrder(0.01)];
    c.extend([10.0, 25.0, 50.0, 100.0, 200.0].map(Candidate::AlphaBeta));
    c.extend([10.0, 25.0, 50.0, 100.0, 200.0].map(Candidate::AlphaBetaGamma));
    c.extend([1e3, 1e4, 1e5].map(Candidate::Levant));
    c
}

/// The evaluation window: from 1 s (after the 0.5 s tare and the estimators' start) to the end.
const FROM: usize = 1000;
/// Longest lag searched (samples).
const MAX_LAG: usize = 100;

/// One row: the rate's RMS error, lag, RMS at that lag, and the estimate's RMS error.
#[derive(Debug, Clone, Copy)]
struct Score {
    rate_rms: f64,
    lag: usize,
    rate_rms_at_lag: f64,
    value_rms: f64,
}

fn score(
    c: &Candidate,
    y: &[Vector2<f64>],
    value: &[Vector2<f64>],
    rate: &[Vector2<f64>],
) -> Score {
    let out = c.run(y);
    let (v, r): (Vec<_>, Vec<_>) = out.into_iter().unzip();
    let range = FROM..y.len();
    let (rate_rms, lag, rate_rms_at_lag) = rms_and_lag(&r, rate, range.clone(), MAX_LAG);
    let (value_rms, _, _) = rms_and_lag(&v, value, range, 0);
    Score {
        rate_rms,
        lag,
        rate_rms_at_lag,
        value_rms,
    }
}

fn print_table(title: &str, unit: (&str, &str), rows: &[(Candidate, Score)]) {
    println!("\n{title}");
    println!(
        "{:<26} {:>14} {:>8} {:>16} {:>14}",
        "candidate",
        format!("rate RMS {}", unit.1),
        "lag ms",
        "RMS at lag",
        format!("value RMS {}", unit.0)
    );
    for (c, s) in rows {
        println!(
            "{:<26} {:>14.4e} {:>8} {:>16.4e} {:>14.4e}",
            format!("{c:?}"),
            s.rate_rms,
            s.lag,
            s.rate_rms_at_lag,
            s.value_rms
        );
    }
}

/// The best candidate of `rows` by the rate's RMS error.
fn best(rows: &[(Candidate, Score)]) -> (Candidate, Score) {
    *rows
        .iter()
        .min_by(|a, b| a.1.rate_rms.total_cmp(&b.1.rate_rms))
        .expect("candidates")
}

fn positions(rig: &Rig, s: &[Sample]) -> [Vec<(Candidate, Score)>; 2] {
    let x: Vec<_> = s.iter().map(|s| s.x).collect();
    let xd: Vec<_> = s.iter().map(|s| s.xd).collect();
    let link: Vec<_> = s.iter().map(|s| s.x_link).collect();
    let motor: Vec<_> = s.iter().map(|s| s.x_motor).collect();
    let rows = |y: &[Vector2<f64>]| {
        position_candidates()
            .iter()
            .map(|c| (*c, score(c, y, &x, &xd)))
            .collect::<Vec<_>>()
    };
    let (l, m) = (rows(&link), rows(&motor));
    print_table(
        &format!(
            "{}: link encoders (forward kinematics of quantised joints)",
            rig.name
        ),
        ("m", "m/s"),
        &l,
    );
    print_table(
        &format!("{}: motor side (linear resolution)", rig.name),
        ("m", "m/s"),
        &m,
    );
    [l, m]
}

fn force(rig: &Rig, s: &[Sample]) -> Vec<(Candidate, Score)> {
    let f: Vec<_> = s.iter().map(|s| s.f).collect();
    let fd: Vec<_> = s.iter().map(|s| s.fd).collect();
    let mut tare = BiasTare::<2>::new(0.5).unwrap();
    let tared: Vec<_> = s
        .iter()
        .map(|s| {
            let (out, next) = tare.update(&s.f_sensor, DT).unwrap();
            tare = next;
            out
        })
        .collect();
    let rows: Vec<_> = force_candidates()
        .iter()
        .map(|c| (*c, score(c, &tared, &f, &fd)))
        .collect();
    print_table(
        &format!("{}: force (tared over 0.5 s)", rig.name),
        ("N", "N/s"),
        &rows,
    );
    rows
}

/// The best candidate of `rows` by the estimate's RMS error.
fn best_value(rows: &[(Candidate, Score)]) -> (Candidate, Score) {
    *rows
        .iter()
        .min_by(|a, b| a.1.value_rms.total_cmp(&b.1.value_rms))
        .expect("candidates")
}

/// Runs every candidate under both rigs, prints the tables, and checks the choice of
/// `docs/math.md` §6.1: on every position channel of both rigs the α-β-γ observer (at its
/// best bandwidth) estimates the velocity best; on the force the α-β observer gives both the
/// best force and the best rate.
#[test]
fn candidates_on_the_lab_and_harsh_rigs() {
    for rig in [LAB, HARSH] {
        let s = record(&rig, 40.0, 7);
        let [link, motor] = positions(&rig, &s);
        let f = force(&rig, &s);
        let (l, m, fr, fv) = (best(&link), best(&motor), best(&f), best_value(&f));
        println!(
            "best ({}): link {:?} {:.3e} m/s, motor {:?} {:.3e} m/s, force rate {:?} {:.3e} N/s, force {:?} {:.3e} N",
            rig.name,
            l.0,
            l.1.rate_rms,
            m.0,
            m.1.rate_rms,
            fr.0,
            fr.1.rate_rms,
            fv.0,
            fv.1.value_rms
        );
        assert!(
            matches!(l.0, Candidate::AlphaBetaGamma(_)),
            "{}: link {:?}",
            rig.name,
            l.0
        );
        assert!(
            matches!(m.0, Candidate::AlphaBetaGamma(_)),
            "{}: motor {:?}",
            rig.name,
            m.0
        );
        assert!(
            matches!(fr.0, Candidate::AlphaBeta(_)),
            "{}: force rate {:?}",
            rig.name,
            fr.0
        );
        assert!(
            matches!(fv.0, Candidate::AlphaBeta(_)),
            "{}: force {:?}",
            rig.name,
            fv.0
        );
    }
}
