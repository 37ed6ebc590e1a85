//! The description of a sweep ([`SweepSpec`]): everything its rows depend on, as TOML, with
//! no file behind it, so that any machine can plan the same sweep from the text alone.

use serde::{Deserialize, Serialize};

use super::{SweepError, SweepPlan};
use crate::rig::Preset;
use crate::scenario::FamilyKind;

/// Where a sweep's base scenario comes from (`[scenario]`, one of its two keys).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScenarioSource {
    /// An embedded scenario by name (`sea-sim scenario list`), e.g. `paper`.
    Embedded(String),
    /// The text of a scenario file, carried whole.
    Toml(String),
}

/// One axis of the grid (`[[grid]]`): a parameter and its values, in order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridAxis {
    /// The parameter's name ([`PARAMETERS`](crate::scenario::PARAMETERS)).
    pub name: String,
    /// Its values.
    pub values: Vec<f64>,
}

/// A sweep: a grid over scenario parameters, each point optionally on the members of a
/// scenario family, each times a seeded Monte-Carlo set of plant mismatches, each run on the
/// variants named. Plain keys come before `[scenario]` and the `[[grid]]` tables, as TOML
/// wants them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Draws of plant mismatch per grid point (and family member); 0 = the nominal plant only.
    #[serde(default)]
    pub monte_carlo: u64,
    /// Seed of the Monte-Carlo draws.
    #[serde(default)]
    pub seed: u64,
    /// The variants to run, by name, in this order; all ten when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub variants: Vec<String>,
    /// Simulated time (s), instead of the scenario's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub duration: Option<f64>,
    /// Run every grid point on each member of this family drawn around it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub family: Option<FamilyKind>,
    /// Run on this rig, keeping the scenario's other `[sensors]` keys.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<Preset>,
    /// The most runs to accept; [`limits::MAX_RUNS`](crate::limits::MAX_RUNS) when absent. A
    /// limit, not a setting: it is no part of [`SweepSpec::hash`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_runs: Option<u64>,
    /// The base scenario.
    pub scenario: ScenarioSource,
    /// The grid's axes; the grid is their product, the first axis varying slowest. No axes
    /// make one point, the scenario as it is.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub grid: Vec<GridAxis>,
}

impl SweepSpec {
    /// The sweep of one point, the nominal plant, every variant, on `scenario`.
    pub fn new(scenario: ScenarioSource) -> Self {
        Self {
            monte_carlo: 0,
            seed: 0,
            variants: Vec::new(),
            duration: None,
            family: None,
            sensors: None,
            max_runs: None,
            scenario,
            grid: Vec::new(),
        }
    }

    /// Parses a spec; `origin` names the text in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, SweepError> {
        toml::from_str(text).map_err(|e: toml::de::Error| SweepError::Parse {
            origin: origin.to_owned(),
            message: crate::scenario::parse_message(&e, text),
        })
    }

    /// The spec as TOML, for a person to read (`sea-sim sweep --print-spec`);
    /// [`SweepSpec::from_toml`] reads it back to an equal spec.
    pub fn to_toml(&self) -> Result<String, SweepError> {
        toml::to_string_pretty(self).map_err(SweepError::from)
    }

    /// The spec's hash (the `spec_hash` column): 64-bit FNV-1a of its canonical TOML, this
    /// spec without [`max_runs`](Self::max_runs) written by `toml::to_string`, in hex. Two
    /// rows with the same hash and index come from the same sweep, however they were launched.
    pub fn hash(&self) -> Result<String, SweepError> {
        let canonical = Self {
            max_runs: None,
            ..self.clone()
        };
        let text = toml::to_string(&canonical)?;
        Ok(crate::provenance::fnv1a_hex(&text))
    }

    /// The checked plan of this sweep; an error in an inline scenario names `<sweep spec>`.
    pub fn plan(&self) -> Result<SweepPlan, SweepError> {
        SweepPlan::new(self, "<sweep spec>")
    }
}
