//! `cargo xtask validate --self-check`: every gate shown able to fail. Each gate is evaluated
//! on deliberately broken copies of the real results ([`Break`]): every run diverged, and the
//! gate's own breaks (a noisy run, a contact-unaware law, adaptation off). A gate that passes on any of them cannot guard what it claims.

use crate::claims::{Break, ClaimDef, Kind};
use crate::experiment::Results;

/// `results` broken as `b`: `None` when `b` names an experiment that did not run.
pub fn broken(results: &Results, b: Break) -> Option<Results> {
    let mut r = results.clone();
    let outcomes = r.outcomes_mut();
    match b {
        Break::Diverged => {
            for o in outcomes.values_mut() {
                for run in &mut o.runs {
                    run.summary.stable = false;
                    run.summary.instability = Some("broken on purpose: diverged".into());
                }
            }
        }
        Break::Substitute { exp, by } => {
            let runs = outcomes.get(by)?.runs.clone();
            outcomes.get_mut(exp)?.runs = runs;
        }
    }
    Some(r)
}

/// One line per gate and break; the gates that survived a break (or whose break could not be
/// built) as the second value.
pub fn check(defs: &[ClaimDef], results: &Results) -> (Vec<String>, Vec<String>) {
    let (mut lines, mut survivors) = (Vec::new(), Vec::new());
    for d in defs.iter().filter(|d| d.kind == Kind::Gate) {
        for &b in std::iter::once(&Break::Diverged).chain(&d.breaks) {
            let name = format!("{} [{}] on {b}", d.claim, d.setting);
            match broken(results, b).map(|r| d.evaluate(&r)) {
                Some(row) if row.passed() == Some(false) => {
                    lines.push(format!(
                        "fails as it must: {name} ({})",
                        row.measured_text()
                    ));
                }
                Some(row) => {
                    survivors.push(format!("{name}: still passes ({})", row.measured_text()));
                }
                None => survivors.push(format!("{name}: the break names a missing experiment")),
            }
        }
    }
    (lines, survivors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::claims::Bound;
    use crate::experiment::{Experiment, run_all};
    use crate::families::of;

    const VARIANTS: &[&str] = &["model-consistent-rigid", "model-consistent-sea"];

    /// 3 s of the paper scenario (the first contact at about 2.06 s), with the law as designed
    /// and with the force taken as 0.
    fn results() -> Results {
        let paper: toml::Table = sea_sim::scenario::PAPER_TOML.parse().unwrap();
        let short = |id| Experiment::new(id, VARIANTS).set("simulation.duration", 3.0);
        let experiments = vec![
            short("law"),
            short("unaware").set("controller.force_feedback", false),
        ];
        run_all(&paper, &experiments, &[]).unwrap()
    }

    fn residual_gate(exp: &'static str) -> ClaimDef {
        ClaimDef::new(
            "residual",
            "model-consistent-rigid",
            "%",
            "test",
            of(exp, "model-consistent-rigid", vec![], |s| {
                s.metrics.impedance_residual_rel.map(|r| r * 1e2)
            }),
        )
        // Over the first second of contact of a 3 s run the law's residual is about 9 %
        // (the impact transient dominates it); the contact-unaware law's is far above.
        .gate(
            Bound::AtMost(20.0),
            &[Break::Substitute {
                exp: "law",
                by: "unaware",
            }],
        )
    }

    #[test]
    fn a_gate_fails_on_diverged_runs_and_on_a_contact_unaware_law() {
        let r = results();
        let gate = residual_gate("law");
        assert_eq!(
            gate.evaluate(&r).passed(),
            Some(true),
            "{:?}",
            gate.evaluate(&r)
        );
        let (lines, survivors) = check(std::slice::from_ref(&gate), &r);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(survivors.is_empty(), "{survivors:?}");
    }

    #[test]
    fn a_gate_without_a_measurement_fails_and_a_survivor_is_named() {
        let r = results();
        let missing = residual_gate("no-such-experiment");
        assert_eq!(missing.evaluate(&r).passed(), Some(false));
        // A gate that its break cannot touch (it reads `unaware`, the break replaces `law`)
        // survives it, and the self-check says so.
        let untouched = residual_gate("unaware").gate(
            Bound::AtMost(1e9),
            &[Break::Substitute {
                exp: "law",
                by: "unaware",
            }],
        );
        let (_, survivors) = check(&[untouched], &r);
        assert_eq!(survivors.len(), 1, "{survivors:?}");
    }
}
