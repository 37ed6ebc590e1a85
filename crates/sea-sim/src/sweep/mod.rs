//! Sweeps as a library: a [`SweepSpec`] (serialisable, loadable from TOML) is checked into a
//! [`SweepPlan`], whose runs are numbered `0..len()` in the order `sea-sim sweep` writes them
//! (grid point, then family member, then Monte-Carlo draw, then variant). Each run's row is
//! computed from its index alone ([`SweepPlan::run`]): the same index gives the same row, bit
//! for bit, whichever other runs ran, in which order, on which thread or machine. Rows from
//! many workers, put in index order after [`SweepPlan::header`], make the file a local run
//! writes ([`SweepPlan::write_csv`]).
//!
//! ```
//! use sea_sim::sweep::{GridAxis, ScenarioSource, SweepSpec};
//!
//! let mut spec = SweepSpec::new(ScenarioSource::Embedded("paper".into()));
//! spec.grid.push(GridAxis { name: "k1".into(), values: vec![20.0, 30.0] });
//! spec.variants = vec!["model-consistent-rigid".into()];
//! spec.duration = Some(0.1);
//! let plan = spec.plan().unwrap();
//! assert_eq!(plan.len(), 2);
//! let row = plan.run(1).unwrap();
//! assert_eq!(row.record[0], "30.0");
//! assert_eq!(row.record.len(), plan.header().len());
//! ```

mod columns;
mod spec;

use std::collections::BTreeMap;
use std::ops::Range;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use spec::{GridAxis, ScenarioSource, SweepSpec};

use crate::limits::{self, LimitError};
use crate::provenance::Provenance;
use crate::scenario::{
    EMBEDDED, FAMILY_SIZE, FamilyDraw, PARAMETERS, PlantMismatch, Scenario, ScenarioError, Variant,
    VariantSummary, set_parameter,
};

/// Why a sweep cannot be planned or run. Messages name the key, the value and the limit.
#[derive(Debug, Error)]
pub enum SweepError {
    /// The spec's TOML is malformed or has an unknown, missing or mistyped key.
    #[error("{origin}: {message}")]
    Parse {
        /// Where the spec came from.
        origin: String,
        /// The TOML reader's message (line, column, key).
        message: String,
    },
    /// The spec cannot be written as TOML (e.g. a seed beyond TOML's 64-bit signed integers).
    #[error("cannot write the sweep spec as TOML: {0}")]
    Serialise(#[from] toml::ser::Error),
    /// `scenario.embedded` names no embedded scenario.
    #[error(
        "scenario.embedded: no embedded scenario `{name}`; embedded scenarios: {}",
        embedded_names()
    )]
    UnknownScenario {
        /// The name given.
        name: String,
    },
    /// A grid axis has no values.
    #[error("grid: parameter `{name}` has no values")]
    NoValues {
        /// The parameter.
        name: String,
    },
    /// A parameter is on two grid axes.
    #[error("grid: parameter `{name}` is given twice")]
    DuplicateParameter {
        /// The parameter.
        name: String,
    },
    /// The sweep has more runs than `max_runs`.
    #[error(transparent)]
    Limit(#[from] LimitError),
    /// A run index beyond the sweep.
    #[error("run {index} is out of range: the sweep has {len} runs, 0..{len}")]
    OutOfRange {
        /// The index asked for.
        index: usize,
        /// The number of runs.
        len: usize,
    },
    /// A range of runs not within the sweep.
    #[error("runs {start}..{end}: not a range within the sweep's {len} runs, 0..{len}")]
    BadRange {
        /// The first run asked for.
        start: usize,
        /// The end asked for (excluded).
        end: usize,
        /// The number of runs.
        len: usize,
    },
    /// The scenario cannot be read, changed as the spec says, or run; or a variant or a
    /// parameter is unknown.
    #[error(transparent)]
    Scenario(Box<ScenarioError>),
    /// A run's summary cannot be turned into cells.
    #[error("cannot serialise a run's summary: {0}")]
    Summary(#[from] serde_json::Error),
}

impl From<ScenarioError> for SweepError {
    fn from(e: ScenarioError) -> Self {
        Self::Scenario(Box::new(e))
    }
}

/// The names of the embedded scenarios, comma-separated.
fn embedded_names() -> String {
    EMBEDDED
        .iter()
        .map(|(n, _)| *n)
        .collect::<Vec<_>>()
        .join(", ")
}

/// One run's result: its index, its CSV record and its summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepRow {
    /// The run's index in the plan.
    pub index: usize,
    /// The row's cells, in the order of [`SweepPlan::header`], as the CSV holds them.
    pub record: Vec<String>,
    /// The run's summary (with its wall-clock time, which the record leaves out).
    pub summary: VariantSummary,
}

/// A grid point, or one family member drawn around it: the scenario its runs run.
#[derive(Debug, Clone)]
struct Case {
    point: Vec<f64>,
    member: Option<FamilyDraw>,
    scenario: Scenario,
    provenance: Provenance,
}

/// A checked sweep: every scenario built, its runs numbered, its columns known.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    base: Scenario,
    spec_hash: String,
    cases: Vec<Case>,
    mismatches: Vec<(u64, PlantMismatch)>,
    variants: Vec<Variant>,
    summary_columns: Vec<String>,
    header: Vec<String>,
}

impl SweepPlan {
    /// Checks `spec` and builds every scenario it runs; `origin` names an inline scenario
    /// (`scenario.toml`) in errors. The runs are counted against `max_runs` before any
    /// scenario is built.
    pub fn new(spec: &SweepSpec, origin: &str) -> Result<Self, SweepError> {
        let mut base = match &spec.scenario {
            ScenarioSource::Embedded(name) => Scenario::embedded(name)
                .ok_or_else(|| SweepError::UnknownScenario { name: name.clone() })??,
            ScenarioSource::Toml(text) => Scenario::from_toml(text, origin)?,
        };
        if let Some(d) = spec.duration {
            base.set_duration(d)?;
        }
        if let Some(preset) = spec.sensors {
            base.set_sensors(preset);
        }
        let variants = Variant::select(&spec.variants)?;
        check_grid(&spec.grid)?;
        check_runs(spec, variants.len())?;
        let mut seeds = BTreeMap::new();
        if spec.monte_carlo > 0 {
            seeds.insert("monte_carlo".to_owned(), spec.seed);
        }
        let case = |point: &[f64], member, scenario: Scenario| Case {
            point: point.to_vec(),
            member,
            provenance: Provenance::of(&scenario, seeds.clone(), &[]),
            scenario,
        };
        let mut cases = Vec::new();
        for point in grid(&spec.grid) {
            let mut cfg = base.config.clone();
            for (axis, v) in spec.grid.iter().zip(&point) {
                set_parameter(&mut cfg, &axis.name, *v)?;
            }
            let scenario = Scenario::new(cfg, &base.origin)?;
            match spec.family {
                None => cases.push(case(&point, None, scenario)),
                Some(kind) => {
                    for m in scenario.family(kind)? {
                        cases.push(case(&point, Some(m.draw), m.scenario));
                    }
                }
            }
        }
        let mismatches = if spec.monte_carlo == 0 {
            vec![(0, PlantMismatch::NOMINAL)]
        } else {
            (0..spec.monte_carlo)
                .map(|i| (i, PlantMismatch::sample(spec.seed, i)))
                .collect()
        };
        let sensors = base.sensors();
        let actuator = variants
            .iter()
            .any(|v| !sensors.settings(v.actuation).is_exact());
        let summary_columns = columns::summary_columns(actuator)?;
        let params: Vec<String> = spec.grid.iter().map(|a| a.name.clone()).collect();
        let header = columns::header(&params, spec.family.is_some(), &summary_columns);
        Ok(Self {
            base,
            spec_hash: spec.hash()?,
            cases,
            mismatches,
            variants,
            summary_columns,
            header,
        })
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.cases.len() * self.mismatches.len() * self.variants.len()
    }

    /// Whether the sweep has no runs (never: a checked spec has at least one).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The CSV header.
    pub fn header(&self) -> &[String] {
        &self.header
    }

    /// The base scenario, with the spec's duration and sensors (before any grid parameter).
    pub fn scenario(&self) -> &Scenario {
        &self.base
    }

    /// The spec's hash ([`SweepSpec::hash`]), the `spec_hash` cell of every row.
    pub fn spec_hash(&self) -> &str {
        &self.spec_hash
    }

    /// Runs `index` and returns its row.
    pub fn run(&self, index: usize) -> Result<SweepRow, SweepError> {
        self.run_observed(index, &|_| {})
    }

    /// Runs `index`, reporting progress in control samples, and returns its row.
    pub fn run_observed(
        &self,
        index: usize,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<SweepRow, SweepError> {
        if index >= self.len() {
            return Err(SweepError::OutOfRange {
                index,
                len: self.len(),
            });
        }
        let variant = self.variants[index % self.variants.len()];
        let rest = index / self.variants.len();
        let (draw, mismatch) = &self.mismatches[rest % self.mismatches.len()];
        let case = &self.cases[rest / self.mismatches.len()];
        let run = case.scenario.run_variant(variant, mismatch, progress)?;
        let record = columns::RowParts {
            point: &case.point,
            member: case.member.as_ref(),
            draw: (*draw, mismatch),
            summary: &run.summary,
            summary_columns: &self.summary_columns,
            provenance: &case.provenance,
            spec_hash: &self.spec_hash,
        }
        .record()?;
        Ok(SweepRow {
            index,
            record,
            summary: run.summary,
        })
    }

    /// Checks that `runs` lies within `0..len()`.
    pub fn check_range(&self, runs: &Range<usize>) -> Result<(), SweepError> {
        if runs.start > runs.end || runs.end > self.len() {
            return Err(SweepError::BadRange {
                start: runs.start,
                end: runs.end,
                len: self.len(),
            });
        }
        Ok(())
    }

    /// Runs `runs` on all cores, reporting progress in control samples; the rows in index
    /// order.
    pub fn run_range(
        &self,
        runs: Range<usize>,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<Vec<SweepRow>, SweepError> {
        self.check_range(&runs)?;
        runs.into_par_iter()
            .map(|i| self.run_observed(i, progress))
            .collect()
    }

    /// Writes the header and `rows`, in the order given, as CSV.
    pub fn write_csv<W: std::io::Write>(&self, w: W, rows: &[SweepRow]) -> csv::Result<()> {
        let mut csv = csv::Writer::from_writer(w);
        csv.write_record(&self.header)?;
        for r in rows {
            csv.write_record(&r.record)?;
        }
        csv.flush()?;
        Ok(())
    }
}

/// Checks the grid's axes: known parameters, each once, each with values.
fn check_grid(grid: &[GridAxis]) -> Result<(), SweepError> {
    for (i, axis) in grid.iter().enumerate() {
        if !PARAMETERS.iter().any(|(n, _)| *n == axis.name) {
            return Err(ScenarioError::UnknownParameter {
                name: axis.name.clone(),
            }
            .into());
        }
        if axis.values.is_empty() {
            return Err(SweepError::NoValues {
                name: axis.name.clone(),
            });
        }
        if grid[..i].iter().any(|a| a.name == axis.name) {
            return Err(SweepError::DuplicateParameter {
                name: axis.name.clone(),
            });
        }
    }
    Ok(())
}

/// Checks that the sweep's runs (grid points × family members × draws × variants) are within
/// its `max_runs`, before any of them is listed.
fn check_runs(spec: &SweepSpec, variants: usize) -> Result<(), LimitError> {
    let points: f64 = spec.grid.iter().map(|a| a.values.len() as f64).product();
    let members = if spec.family.is_some() {
        FAMILY_SIZE
    } else {
        1
    };
    let draws = spec.monte_carlo.max(1) as f64;
    let plural = |n: f64| if n == 1.0 { "" } else { "s" };
    limits::check(
        "runs",
        || {
            let family = if members > 1 {
                format!(" × {members} family members")
            } else {
                String::new()
            };
            format!(
                "{points} grid point{}{family} × {draws} draw{} × {variants} variant{}",
                plural(points),
                plural(draws),
                plural(variants as f64)
            )
        },
        points * members as f64 * draws * variants as f64,
        spec.max_runs.unwrap_or(limits::MAX_RUNS),
        || {
            "sweep fewer values, draws or variants, or raise max_runs (--max-runs) if you mean it"
                .to_owned()
        },
    )
}

/// Every combination of the axes' values, the first axis varying slowest (one empty point
/// without axes).
fn grid(axes: &[GridAxis]) -> Vec<Vec<f64>> {
    axes.iter().fold(vec![Vec::new()], |points, axis| {
        points
            .iter()
            .flat_map(|p| {
                axis.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(*v);
                    q
                })
            })
            .collect()
    })
}
