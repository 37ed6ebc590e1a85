//! The CSV columns of a sweep and the cells of one row, as `sea-sim sweep` writes them: the
//! grid point, the family draw (with `--family`), the Monte-Carlo draw and its mismatch, the
//! run's summary, and the provenance.

use serde_json::{Map, Value};

use crate::provenance::Provenance;
use crate::rig::ActuatorMetrics;
use crate::scenario::{FamilyDraw, PlantMismatch, VariantSummary};

/// The family columns (prefixed `family_`).
const FAMILY_COLUMNS: [&str; 8] = [
    "index",
    "m1",
    "m2",
    "cos_amplitude",
    "frequency_x",
    "frequency_y",
    "wall_offset",
    "wall_stiffness",
];

/// The mismatch columns (prefixed `mismatch_`).
const MISMATCH_COLUMNS: [&str; 5] = ["m1", "m2", "l1", "l2", "wall_stiffness"];

/// The provenance columns, the last of every row.
const PROVENANCE_COLUMNS: [&str; 5] = [
    "version",
    "scenario_hash",
    "seeds",
    "duration_s",
    "spec_hash",
];

/// The summary key the rows leave out: the run's wall-clock time, which differs between two
/// runs of the same row.
const UNREPEATABLE: &str = "wall_time_s";

/// The summary's keys in a row, in order: those of every summary, with the actuator's when
/// `actuator` (some variant runs on a rig that is not exact), without [`UNREPEATABLE`].
pub(super) fn summary_columns(actuator: bool) -> Result<Vec<String>, serde_json::Error> {
    let template = VariantSummary {
        actuator: actuator.then(ActuatorMetrics::default),
        ..VariantSummary::default()
    };
    Ok(object(&template)?
        .into_iter()
        .map(|(k, _)| k)
        .filter(|k| k != UNREPEATABLE)
        .collect())
}

/// The header: the parameters, the family's columns (`family`), the draw and its mismatch,
/// the summary's `summary` keys, the provenance.
pub(super) fn header(params: &[String], family: bool, summary: &[String]) -> Vec<String> {
    let mut h = params.to_vec();
    if family {
        h.extend(FAMILY_COLUMNS.map(|n| format!("family_{n}")));
    }
    h.push("draw".to_owned());
    h.extend(MISMATCH_COLUMNS.map(|n| format!("mismatch_{n}")));
    h.extend(summary.iter().cloned());
    h.extend(PROVENANCE_COLUMNS.map(str::to_owned));
    h
}

/// Everything one row's cells come from.
pub(super) struct RowParts<'a> {
    /// The grid point's values.
    pub point: &'a [f64],
    /// The family draw, with a family.
    pub member: Option<&'a FamilyDraw>,
    /// The Monte-Carlo draw's index and mismatch.
    pub draw: (u64, &'a PlantMismatch),
    /// The run's summary.
    pub summary: &'a VariantSummary,
    /// The summary keys of the header.
    pub summary_columns: &'a [String],
    /// The provenance of the point's (or member's) scenario.
    pub provenance: &'a Provenance,
    /// The spec's hash.
    pub spec_hash: &'a str,
}

impl RowParts<'_> {
    /// The row's cells, in the header's order; a summary key the run lacks (the actuator's,
    /// on an exact rig) is an empty cell, as a null is.
    pub(super) fn record(&self) -> Result<Vec<String>, serde_json::Error> {
        let mut r: Vec<String> = self.point.iter().map(|v| format!("{v:?}")).collect();
        if let Some(d) = self.member {
            r.push(d.index.to_string());
            r.extend(
                [d.m1, d.m2, d.cos_amplitude, d.frequency[0], d.frequency[1]]
                    .into_iter()
                    .chain([d.wall_offset, d.wall_stiffness])
                    .map(|v| format!("{v:?}")),
            );
        }
        let (draw, m) = self.draw;
        r.push(draw.to_string());
        r.extend([m.m1, m.m2, m.l1, m.l2, m.wall_stiffness].map(|v| format!("{v:?}")));
        let summary = object(self.summary)?;
        r.extend(self.summary_columns.iter().map(|k| match summary.get(k) {
            None | Some(Value::Null) => String::new(),
            Some(Value::String(s)) => s.clone(),
            Some(other) => other.to_string(),
        }));
        let p = self.provenance;
        let seeds: Vec<String> = p.seeds.iter().map(|(k, v)| format!("{k}={v}")).collect();
        r.extend([
            p.version.clone(),
            p.scenario_hash.clone(),
            seeds.join(" "),
            format!("{:?}", p.duration_s),
            self.spec_hash.to_owned(),
        ]);
        Ok(r)
    }
}

/// A summary as a JSON object, its keys in `serde_json::Map`'s order (sorted).
fn object(summary: &VariantSummary) -> Result<Map<String, Value>, serde_json::Error> {
    serde_json::from_value(serde_json::to_value(summary)?)
}
