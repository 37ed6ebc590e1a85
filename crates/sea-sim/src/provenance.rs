//! Provenance: what produced a result, recorded beside it (`summary.json`, sweep CSVs, trace
//! headers): the project version, the scenario's name and a hash of the effective scenario
//! (after its variants' overrides are stated and every command-line change is applied), every
//! seed, the simulated duration and the command line.

use std::collections::BTreeMap;
use std::hash::Hasher;

use serde::{Deserialize, Serialize};

use crate::scenario::Scenario;

/// What produced a result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The `sea-sim` version (the project's).
    pub version: String,
    /// The scenario's name.
    pub scenario: String,
    /// 64-bit FNV-1a hash of the effective scenario's TOML, in hex: two results with the same
    /// hash ran the same settings.
    pub scenario_hash: String,
    /// Every seed: the measurement noise's (`noise`), when there is noise, and any others
    /// the caller names (e.g. `monte_carlo`).
    pub seeds: BTreeMap<String, u64>,
    /// Simulated duration (s).
    pub duration_s: f64,
    /// The command line that ran it.
    pub command_line: Vec<String>,
}

impl Provenance {
    /// The provenance of a run of `scenario` (as it will run), with `seeds` beside the
    /// scenario's own, started by `command_line`.
    pub fn of(
        scenario: &Scenario,
        mut seeds: BTreeMap<String, u64>,
        command_line: &[String],
    ) -> Self {
        let c = &scenario.config;
        if let Some(noise) = c.simulation.noise {
            seeds.insert("noise".to_owned(), noise.seed);
        }
        Self {
            version: env!("CARGO_PKG_VERSION").to_owned(),
            scenario: c.name.clone(),
            scenario_hash: scenario_hash(scenario),
            seeds,
            duration_s: c.simulation.duration,
            command_line: command_line.to_vec(),
        }
    }

    /// One line for the head of a CSV file: `# provenance: {json}` (CSV readers skip it with
    /// `#` as the comment character).
    pub fn comment_line(&self) -> String {
        format!(
            "# provenance: {}",
            serde_json::to_string(self).expect("provenance serialises")
        )
    }
}

/// The hash of [`Provenance::scenario_hash`].
pub fn scenario_hash(scenario: &Scenario) -> String {
    let text = toml::to_string(&scenario.config).expect("a scenario serialises to TOML");
    fnv1a_hex(&text)
}

/// 64-bit FNV-1a hash of `text`, as 16 hex digits.
pub(crate) fn fnv1a_hex(text: &str) -> String {
    let mut h = fnv::FnvHasher::default();
    h.write(text.as_bytes());
    format!("{:016x}", h.finish())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hash_follows_every_change_and_only_changes() {
        let paper = Scenario::paper();
        let same = Scenario::paper();
        assert_eq!(scenario_hash(&paper), scenario_hash(&same));
        let mut shorter = Scenario::paper();
        shorter.set_duration(3.0).unwrap();
        assert_ne!(scenario_hash(&paper), scenario_hash(&shorter));
        let p = Provenance::of(&shorter, BTreeMap::new(), &["sea-sim".into(), "run".into()]);
        assert_eq!(p.duration_s, 3.0);
        assert_eq!(p.scenario, "paper");
        assert!(p.seeds.is_empty(), "the paper scenario has no noise");
        assert!(p.comment_line().starts_with("# provenance: {"));
    }
}
