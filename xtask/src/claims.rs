//! A claim: what is measured, against which threshold, whether it guards CI, and why the
//! threshold has its value. [`ClaimDef`] declares one (its metric a function of the typed
//! [`Results`]); [`Claim`] is its evaluated row.

use std::fmt;

use crate::experiment::Results;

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

/// A claim's metric: a number computed from the typed results, `None` when the runs it needs
/// are missing or not stable.
pub type Metric = Box<dyn Fn(&Results) -> Option<f64> + Send + Sync>;

/// A deliberately broken result a gate must fail on (`cargo xtask validate --self-check`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Break {
    /// Every run of every experiment marked as diverged (not stable).
    Diverged,
    /// The runs of experiment `exp` replaced by those of experiment `by` (same variants and
    /// sweep points): a contact-unaware law, adaptation off, a noisy run.
    Substitute {
        /// The experiment whose runs are replaced.
        exp: &'static str,
        /// The experiment whose runs stand in for them.
        by: &'static str,
    },
}

impl fmt::Display for Break {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Break::Diverged => f.write_str("every run diverged"),
            Break::Substitute { exp, by } => write!(f, "`{exp}` replaced by `{by}`"),
        }
    }
}

/// One declared claim.
pub struct ClaimDef {
    /// Claim number and short name, e.g. `1 free-space RMS error`.
    pub claim: String,
    /// The variant or setting it is measured on.
    pub setting: String,
    /// Unit of the metric and the bound.
    pub unit: &'static str,
    /// The bound, if any (a report has none).
    pub bound: Option<Bound>,
    /// Gate, target or report.
    pub kind: Kind,
    /// Why the bound has its value (or why the row is a report).
    pub reason: &'static str,
    /// The metric.
    pub metric: Metric,
    /// Broken results the claim must fail on, besides [`Break::Diverged`] (gates only).
    pub breaks: Vec<Break>,
}

impl ClaimDef {
    /// A claim; [`Self::gate`], [`Self::target`] or a report (no bound) by default.
    pub fn new(
        claim: impl Into<String>,
        setting: impl Into<String>,
        unit: &'static str,
        reason: &'static str,
        metric: impl Fn(&Results) -> Option<f64> + Send + Sync + 'static,
    ) -> Self {
        Self {
            claim: claim.into(),
            setting: setting.into(),
            unit,
            bound: None,
            kind: Kind::Report,
            reason,
            metric: Box::new(metric),
            breaks: Vec::new(),
        }
    }

    /// A gate with `bound`, which must fail on each of `breaks` (and on diverged runs).
    pub fn gate(mut self, bound: Bound, breaks: &[Break]) -> Self {
        self.bound = Some(bound);
        self.kind = Kind::Gate;
        self.breaks = breaks.to_vec();
        self
    }

    /// A target with `bound`.
    pub fn target(mut self, bound: Bound) -> Self {
        self.bound = Some(bound);
        self.kind = Kind::Target;
        self
    }

    /// The row of this claim on `results`.
    pub fn evaluate(&self, results: &Results) -> Claim {
        Claim {
            claim: self.claim.clone(),
            variant: self.setting.clone(),
            measured: (self.metric)(results).filter(|v| v.is_finite()),
            unit: self.unit,
            bound: self.bound,
            kind: self.kind,
            reason: self.reason,
        }
    }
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
    /// Why the threshold has its value.
    pub reason: &'static str,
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
            reason: "",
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
