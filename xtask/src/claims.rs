//! A claim: what is measured, against which threshold, and whether it guards CI.

use std::fmt;

/// How a claim's failure is treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Holds today: a regression fails `cargo xtask validate` (and so CI).
    Gate,
    /// Not met yet: shown as failing without failing the command (except with `--strict`).
    Target,
    /// A measured value with no threshold (the literal variants, effort figures).
    Report,
}

impl fmt::Display for Kind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Kind::Gate => "gate",
            Kind::Target => "target",
            Kind::Report => "report",
        })
    }
}

/// Which side of the threshold passes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// `measured ≤ threshold`.
    AtMost(f64),
    /// `measured ≥ threshold`.
    AtLeast(f64),
}

/// One row of the validation table.
#[derive(Debug, Clone, PartialEq)]
pub struct Claim {
    /// Claim number and short name, e.g. `1 free-space RMS`.
    pub claim: String,
    /// The variant or setting it was measured on.
    pub variant: String,
    /// The measured value (`None` when the run failed).
    pub measured: Option<f64>,
    /// Unit of `measured` and the threshold.
    pub unit: &'static str,
    /// The threshold, if any.
    pub bound: Option<Bound>,
    /// Gate, target or report.
    pub kind: Kind,
}

impl Claim {
    /// Whether the claim holds (`None` for a report row).
    pub fn passed(&self) -> Option<bool> {
        let bound = self.bound?;
        Some(match (self.measured, bound) {
            (Some(m), Bound::AtMost(t)) => m <= t,
            (Some(m), Bound::AtLeast(t)) => m >= t,
            (None, _) => false,
        })
    }

    /// The threshold as text, e.g. `≤ 10`.
    pub fn threshold_text(&self) -> String {
        match self.bound {
            Some(Bound::AtMost(t)) => format!("≤ {}", fmt_num(t)),
            Some(Bound::AtLeast(t)) => format!("≥ {}", fmt_num(t)),
            None => "—".into(),
        }
    }

    /// The verdict as text.
    pub fn verdict(&self) -> &'static str {
        match self.passed() {
            Some(true) => "pass",
            Some(false) => "FAIL",
            None => "—",
        }
    }

    /// The measured value as text.
    pub fn measured_text(&self) -> String {
        self.measured.map_or_else(|| "no value".into(), fmt_num)
    }
}

/// A number in 4 significant digits, plain where that reads well.
pub fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else if (1e-3..1e5).contains(&v.abs()) {
        let digits = (3 - v.abs().log10().floor() as i32).clamp(0, 6) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn claim(measured: Option<f64>, bound: Option<Bound>) -> Claim {
        Claim {
            claim: "c".into(),
            variant: "v".into(),
            measured,
            unit: "mm",
            bound,
            kind: Kind::Gate,
        }
    }

    #[test]
    fn verdicts_follow_the_bound() {
        assert_eq!(
            claim(Some(5.0), Some(Bound::AtMost(10.0))).passed(),
            Some(true)
        );
        assert_eq!(
            claim(Some(15.0), Some(Bound::AtMost(10.0))).passed(),
            Some(false)
        );
        assert_eq!(
            claim(Some(0.5), Some(Bound::AtLeast(0.9))).passed(),
            Some(false)
        );
        assert_eq!(claim(None, Some(Bound::AtMost(10.0))).passed(), Some(false));
        assert_eq!(claim(Some(1.0), None).passed(), None);
    }

    #[test]
    fn numbers_read_well() {
        assert_eq!(fmt_num(12.345), "12.35");
        assert_eq!(fmt_num(0.012345), "0.01235");
        assert_eq!(fmt_num(45179.4), "45179");
        assert_eq!(fmt_num(2.5e-6), "2.500e-6");
        assert_eq!(fmt_num(0.0), "0");
    }
}
