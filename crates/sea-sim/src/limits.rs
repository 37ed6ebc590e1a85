//! Size limits, checked before anything is allocated or integrated.
//!
//! Storage and work grow with the number of control samples of a run (the metrics keep one
//! number per sample, the trace one row per `trace_every` samples), with the RK4 substeps per
//! control period, with the runs of a sweep and with the substeps of an open-loop run. Each
//! has a documented limit ([`Limits::default`], `[limits]` in a scenario file, `--max-runs` and
//! `--max-substeps` on the command line) that a user who really wants more raises explicitly;
//! an absurd value (`duration = 1e9`, `control_rate = 1e12`, `--monte-carlo 1000000000`,
//! `--dt 1e-300`) is refused with the field, the value and the limit instead of aborting on a
//! failed allocation or running for years.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The limits of one scenario's runs (`[limits]` in a scenario file; every key optional).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Limits {
    /// Control samples per run, `duration × control_rate` (the metrics keep 8 bytes each).
    pub samples: u64,
    /// RK4 substeps per control period.
    pub substeps: u64,
    /// Trace rows per run, `samples / trace_every` (about 150 bytes each).
    pub trace_rows: u64,
    /// RK4 substeps per run, `samples × substeps` (four plant evaluations each).
    pub integration_steps: u64,
}

impl Default for Limits {
    /// 10⁷ samples (2.8 h at 1 kHz), 10⁴ substeps per period, 10⁶ trace rows, 10⁹ substeps per
    /// run (minutes of work).
    fn default() -> Self {
        Self {
            samples: 10_000_000,
            substeps: 10_000,
            trace_rows: 1_000_000,
            integration_steps: 1_000_000_000,
        }
    }
}

impl Limits {
    /// Whether these are the defaults (then a scenario file need not mention them).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }
}

/// Runs per sweep by default (`sea-sim sweep --max-runs`).
pub const MAX_RUNS: u64 = 100_000;

/// RK4 substeps of one open-loop run by default (`sea-sim simulate --max-substeps`).
pub const MAX_OPEN_LOOP_SUBSTEPS: u64 = 100_000_000;

/// Characters of user input quoted in an error message at most ([`excerpt`]).
pub const EXCERPT_CHARS: usize = 80;

/// A size over its limit: the quantity, what it comes from, its value and the limit.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{quantity} ({from}) is {}, over the limit of {}; {remedy}", number(*.value), number(*.limit as f64))]
pub struct LimitError {
    /// What is counted, e.g. "control samples".
    pub quantity: &'static str,
    /// The settings it comes from, e.g. "duration 1e9 s × control_rate 1000 Hz".
    pub from: String,
    /// The count asked for (a float: it may be far beyond any integer type).
    pub value: f64,
    /// The limit.
    pub limit: u64,
    /// How to get more, if one really wants it.
    pub remedy: String,
}

/// `value` for a message: as written when of an ordinary size (`0.5`, `40`, `10000000`),
/// else in scientific notation (`1e-300`, `1.000e12`).
pub fn number(value: f64) -> String {
    let a = value.abs();
    if a == 0.0 || (1e-4..=1e7).contains(&a) {
        format!("{value}")
    } else if value.fract() == 0.0 {
        format!("{value:.3e}")
    } else {
        format!("{value:e}")
    }
}

/// Checks `value ≤ limit`.
pub fn check(
    quantity: &'static str,
    from: impl FnOnce() -> String,
    value: f64,
    limit: u64,
    remedy: impl FnOnce() -> String,
) -> Result<(), LimitError> {
    if value.is_nan() || value > limit as f64 {
        return Err(LimitError {
            quantity,
            from: from(),
            value,
            limit,
            remedy: remedy(),
        });
    }
    Ok(())
}

/// The number of RK4 substeps no longer than `dt` over `span` (as a float, so that an absurd
/// count is reported rather than wrapped).
pub fn substeps_over(span: f64, dt: f64) -> f64 {
    (span / dt).ceil().max(1.0)
}

/// `text` cut to [`EXCERPT_CHARS`] characters, with a note of its full length when cut.
pub fn excerpt(text: &str) -> String {
    match text.char_indices().nth(EXCERPT_CHARS) {
        None => text.to_owned(),
        Some((end, _)) => format!(
            "{}… ({} characters in all)",
            &text[..end],
            text.chars().count()
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_absurd_count_names_the_value_and_the_limit() {
        let e = check(
            "control samples",
            || "duration 1e9 s × control_rate 1000 Hz".to_owned(),
            1e12,
            10_000_000,
            || "raise [limits] samples".to_owned(),
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "control samples (duration 1e9 s × control_rate 1000 Hz) is 1.000e12, over the limit \
             of 10000000; raise [limits] samples"
        );
        assert!(check("x", String::new, f64::NAN, 1, String::new).is_err());
        assert!(check("x", String::new, 10.0, 10, String::new).is_ok());
    }

    #[test]
    fn numbers_in_messages_stay_short() {
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(1e7), "10000000");
        assert_eq!(number(1e9), "1.000e9");
        assert_eq!(number(1e-300), "1e-300");
    }

    #[test]
    fn substeps_are_counted_without_overflow() {
        assert_eq!(substeps_over(0.1, 1e-300), 1e299);
        assert_eq!(substeps_over(0.1, 0.03), 4.0);
        assert_eq!(substeps_over(0.0, 0.03), 1.0);
    }

    #[test]
    fn excerpts_cut_long_inputs_on_character_boundaries() {
        assert_eq!(excerpt("t,u1,u2"), "t,u1,u2");
        let long = "é".repeat(5_000_000);
        let e = excerpt(&long);
        assert!(e.starts_with(&"é".repeat(EXCERPT_CHARS)), "{e}");
        assert!(e.ends_with("(5000000 characters in all)"), "{e}");
        assert!(e.len() < 300);
    }
}
