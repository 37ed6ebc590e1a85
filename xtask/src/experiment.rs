//! Experiments: a patch of the paper scenario, the variants it runs, a sweep over scenario
//! parameters and a set of plant draws, run in process through the `sea-sim` library into
//! typed [`Results`].

use std::collections::BTreeMap;

use rayon::prelude::*;
use sea_sim::provenance::Provenance;
use sea_sim::scenario::{
    FamilyKind, PlantMismatch, Scenario, ScenarioConfig, Variant, VariantSummary, set_parameter,
};
use sea_sim::trace::TraceRow;

use crate::Error;

/// Which plant draws an experiment runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Draws {
    /// The nominal plant only.
    Nominal,
    /// A seeded Monte Carlo ([`PlantMismatch::sample`]) of `n` draws, restricted to `part`;
    /// draws whose path the drawn arm cannot reach with [`REACH_MARGIN`] to spare are rejected.
    MonteCarlo {
        /// Number of draws.
        n: u64,
        /// Seed.
        seed: u64,
        /// Which part of each draw applies.
        part: Mismatch,
    },
    /// Every member of the scenario family `kind` drawn around the experiment's scenario
    /// (robots, paths and walls; the plant each member's own, nominal): draw `i` is member `i`.
    Family(FamilyKind),
}

/// The part of a Monte-Carlo draw applied to the plant.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mismatch {
    /// Masses, lengths and wall stiffness.
    All,
    /// Masses only: a wrong dynamic model.
    Masses,
    /// Lengths only: a wrong kinematic model.
    Lengths,
}

/// Margin (m) by which the drawn arm must reach the desired path at its closest and
/// farthest approach; a tighter draw is rejected.
pub const REACH_MARGIN: f64 = 0.05;

/// One experiment: what it changes in the paper scenario and what it runs.
#[derive(Debug, Clone)]
pub struct Experiment {
    /// Its name, unique among the experiments.
    pub id: &'static str,
    /// Settings changed in the paper scenario: a dotted key of its TOML and the value.
    pub patch: Vec<(&'static str, toml::Value)>,
    /// The variants run (all when empty).
    pub variants: Vec<&'static str>,
    /// The sweep: sweep parameters ([`set_parameter`]) and their values; the grid is their
    /// product, applied after the patch.
    pub sweep: Vec<(&'static str, Vec<f64>)>,
    /// The plant draws.
    pub draws: Draws,
    /// Keep each run's decimated trace (for figures).
    pub traces: bool,
}

impl Experiment {
    /// The nominal paper scenario's variants `variants`.
    pub fn new(id: &'static str, variants: &[&'static str]) -> Self {
        Self {
            id,
            patch: Vec::new(),
            variants: variants.to_vec(),
            sweep: Vec::new(),
            draws: Draws::Nominal,
            traces: false,
        }
    }

    /// Keeps the runs' traces.
    pub fn with_traces(mut self) -> Self {
        self.traces = true;
        self
    }

    /// Sets `key` (dotted) of the scenario to `value`.
    pub fn set(mut self, key: &'static str, value: impl Into<toml::Value>) -> Self {
        self.patch.push((key, value.into()));
        self
    }

    /// Sweeps parameter `name` over `values`.
    pub fn sweep(mut self, name: &'static str, values: &[f64]) -> Self {
        self.sweep.push((name, values.to_vec()));
        self
    }

    /// Runs the plant draws `draws`.
    pub fn draws(mut self, draws: Draws) -> Self {
        self.draws = draws;
        self
    }

    /// The patched scenario (before the sweep).
    fn scenario(&self, paper: &toml::Table) -> Result<Scenario, Error> {
        let mut table = paper.clone();
        for (key, value) in &self.patch {
            set(&mut table, key, value.clone());
        }
        let cfg: ScenarioConfig = toml::Value::Table(table)
            .try_into()
            .map_err(|e| format!("experiment {}: {e}", self.id))?;
        Ok(Scenario::new(cfg, &format!("<experiment {}>", self.id))?)
    }

    /// Every grid point of the sweep (one empty point without a sweep).
    fn grid(&self) -> Vec<Vec<f64>> {
        self.sweep
            .iter()
            .fold(vec![Vec::new()], |points, (_, values)| {
                points
                    .iter()
                    .flat_map(|p| {
                        values.iter().map(move |v| {
                            let mut q = p.clone();
                            q.push(*v);
                            q
                        })
                    })
                    .collect()
            })
    }
}

/// Sets `value` at the dotted `path` of `table`, creating tables on the way.
fn set(table: &mut toml::Table, path: &str, value: toml::Value) {
    let mut keys: Vec<&str> = path.split('.').collect();
    let last = keys.pop().expect("a non-empty path");
    let mut t = table;
    for k in keys {
        t = t
            .entry(k)
            .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            .as_table_mut()
            .expect("a table on the path");
    }
    t.insert(last.to_string(), value);
}

/// One run of an experiment.
#[derive(Debug, Clone)]
pub struct Run {
    /// The sweep point, in the order of [`Experiment::sweep`].
    pub point: Vec<f64>,
    /// The draw index and its mismatch (`None` for the nominal plant; for a family member its
    /// index and no mismatch).
    pub draw: Option<(u64, PlantMismatch)>,
    /// The summary.
    pub summary: VariantSummary,
    /// The interaction force at the last traced sample (N).
    pub final_force: [f64; 2],
    /// The decimated trace, for experiments that keep it.
    pub trace: Option<Vec<TraceRow<2>>>,
}

/// The runs of one experiment.
#[derive(Debug, Clone)]
pub struct Outcome {
    /// The experiment.
    pub experiment: Experiment,
    /// Its runs, grid point by grid point, draw by draw, variant by variant.
    pub runs: Vec<Run>,
    /// Draws rejected as unreachable.
    pub rejected: Vec<(u64, PlantMismatch)>,
    /// What produced them (the patched scenario before the sweep).
    pub provenance: Provenance,
}

/// The outcomes of every experiment, by id.
#[derive(Debug, Clone, Default)]
pub struct Results {
    outcomes: BTreeMap<&'static str, Outcome>,
}

impl Results {
    /// The outcome of experiment `id`.
    pub fn outcome(&self, id: &str) -> Option<&Outcome> {
        self.outcomes.get(id)
    }

    /// Every outcome, by id.
    pub fn outcomes(&self) -> impl Iterator<Item = &Outcome> {
        self.outcomes.values()
    }

    /// Mutable access, for the self-check's broken results.
    pub fn outcomes_mut(&mut self) -> &mut BTreeMap<&'static str, Outcome> {
        &mut self.outcomes
    }

    /// The nominal run of `variant` in experiment `id` at sweep point `point` (name, value
    /// pairs; the rest of the grid unconstrained, the first match wins).
    pub fn run(&self, id: &str, variant: &str, point: &[(&str, f64)]) -> Option<&Run> {
        let o = self.outcome(id)?;
        o.runs
            .iter()
            .find(|r| r.draw.is_none() && r.summary.name == variant && o.at(r, point))
    }

    /// [`Self::run`]'s summary, if the run is stable (a metric of an unstable run means
    /// nothing).
    pub fn stable(
        &self,
        id: &str,
        variant: &str,
        point: &[(&str, f64)],
    ) -> Option<&VariantSummary> {
        self.run(id, variant, point)
            .map(|r| &r.summary)
            .filter(|s| s.stable)
    }
}

impl Outcome {
    /// Whether run `r` lies at the sweep point `point`.
    pub fn at(&self, r: &Run, point: &[(&str, f64)]) -> bool {
        point.iter().all(|(name, value)| {
            self.experiment
                .sweep
                .iter()
                .position(|(n, _)| n == name)
                .is_some_and(|i| r.point[i] == *value)
        })
    }

    /// The value of sweep parameter `name` in run `r`.
    pub fn param(&self, r: &Run, name: &str) -> Option<f64> {
        let i = self.experiment.sweep.iter().position(|(n, _)| *n == name)?;
        r.point.get(i).copied()
    }
}

/// One case of an experiment: a grid point, the scenario there (a family member's for a
/// family), and the plant draw.
type Case = (Vec<f64>, Scenario, Option<(u64, PlantMismatch)>);

/// One job: a case of an experiment, a variant.
struct Job<'a> {
    experiment: usize,
    case: &'a Case,
    variant: Variant,
    traces: bool,
}

/// Runs every experiment on the paper scenario `paper` (its TOML table), all jobs spread over
/// the cores; `command_line` goes into each outcome's provenance.
pub fn run_all(
    paper: &toml::Table,
    experiments: &[Experiment],
    command_line: &[String],
) -> Result<Results, Error> {
    let mut ids = std::collections::BTreeSet::new();
    for e in experiments {
        if !ids.insert(e.id) {
            return Err(format!("experiment `{}` is declared twice", e.id).into());
        }
    }
    let mut prepared = Vec::new();
    for e in experiments {
        let base = e.scenario(paper)?;
        let (draws, rejected) = draws(&base, e.draws);
        let mut cases: Vec<Case> = Vec::new();
        for point in e.grid() {
            let mut cfg = base.config.clone();
            for ((name, _), v) in e.sweep.iter().zip(&point) {
                set_parameter(&mut cfg, name, *v)?;
            }
            let scenario = Scenario::new(cfg, &base.origin)?;
            match e.draws {
                Draws::Family(kind) => {
                    for (i, m) in (0u64..).zip(scenario.family(kind)?) {
                        cases.push((point.clone(), m.scenario, Some((i, PlantMismatch::NOMINAL))));
                    }
                }
                Draws::Nominal | Draws::MonteCarlo { .. } => {
                    cases.extend(draws.iter().map(|d| (point.clone(), scenario.clone(), *d)));
                }
            }
        }
        let variants = if e.variants.is_empty() {
            Variant::all().to_vec()
        } else {
            e.variants
                .iter()
                .map(|n| {
                    Variant::from_name(n)
                        .ok_or_else(|| format!("experiment {}: no variant `{n}`", e.id))
                })
                .collect::<Result<_, _>>()?
        };
        let mut seeds = BTreeMap::new();
        match e.draws {
            Draws::MonteCarlo { seed, .. } => {
                seeds.insert("monte_carlo".to_owned(), seed);
            }
            Draws::Family(kind) => {
                seeds.insert("family".to_owned(), kind.seed());
            }
            Draws::Nominal => {}
        }
        let provenance = Provenance::of(&base, seeds, command_line);
        prepared.push((cases, rejected, variants, provenance));
    }
    let mut jobs = Vec::new();
    for (i, (cases, _, variants, _)) in prepared.iter().enumerate() {
        for case in cases {
            for v in variants {
                jobs.push(Job {
                    experiment: i,
                    case,
                    variant: *v,
                    traces: experiments[i].traces,
                });
            }
        }
    }
    let runs = jobs
        .par_iter()
        .map(|j| {
            let (point, scenario, draw) = j.case;
            let mismatch = draw.map_or(PlantMismatch::NOMINAL, |d| d.1);
            let r = scenario.run_variant(j.variant, &mismatch, &|_| {})?;
            let f = r
                .trace
                .rows()
                .last()
                .map_or([0.0; 2], |row| row.force.into());
            Ok((
                j.experiment,
                Run {
                    point: point.clone(),
                    draw: *draw,
                    summary: r.summary,
                    final_force: f,
                    trace: j.traces.then(|| r.trace.rows().to_vec()),
                },
            ))
        })
        .collect::<Result<Vec<_>, sea_sim::scenario::ScenarioError>>()?;
    let mut results = Results::default();
    for (i, (e, (_, rejected, _, provenance))) in experiments.iter().zip(prepared).enumerate() {
        results.outcomes.insert(
            e.id,
            Outcome {
                experiment: e.clone(),
                runs: runs
                    .iter()
                    .filter(|(j, _)| *j == i)
                    .map(|(_, r)| r.clone())
                    .collect(),
                rejected,
                provenance,
            },
        );
    }
    Ok(results)
}

/// The draws of `d` on `scenario`, and those rejected as unreachable.
#[allow(clippy::type_complexity)]
fn draws(
    scenario: &Scenario,
    d: Draws,
) -> (Vec<Option<(u64, PlantMismatch)>>, Vec<(u64, PlantMismatch)>) {
    match d {
        Draws::Nominal | Draws::Family(_) => (vec![None], Vec::new()),
        Draws::MonteCarlo { n, seed, part } => {
            let (mut kept, mut rejected) = (Vec::new(), Vec::new());
            for i in 0..n {
                let m = PlantMismatch::sample(seed, i);
                let m = match part {
                    Mismatch::All => m,
                    Mismatch::Masses => m.masses_only(),
                    Mismatch::Lengths => m.lengths_only(),
                };
                if scenario.reachable(&m, REACH_MARGIN) {
                    kept.push(Some((i, m)));
                } else {
                    rejected.push((i, m));
                }
            }
            (kept, rejected)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A family experiment runs every member once per variant, draw `i` on member `i`'s own
    /// scenario with the nominal plant, exactly as the member runs alone; a nominal lookup does
    /// not see those runs.
    #[test]
    fn a_family_experiment_runs_every_member_on_its_own_scenario() {
        let paper: toml::Table = sea_sim::scenario::PAPER_TOML.parse().unwrap();
        let variant = "model-consistent-rigid";
        let e = Experiment::new("family", &[variant])
            .set("simulation.duration", 0.5)
            .draws(Draws::Family(FamilyKind::Gated));
        let r = run_all(&paper, &[e], &[]).unwrap();
        let o = r.outcome("family").unwrap();
        let draws: Vec<u64> = o.runs.iter().map(|run| run.draw.unwrap().0).collect();
        let size = sea_sim::scenario::FAMILY_SIZE as u64;
        assert_eq!(draws, (0..size).collect::<Vec<_>>());
        assert_eq!(o.provenance.seeds["family"], FamilyKind::Gated.seed());
        assert!(r.run("family", variant, &[]).is_none());
        let mut base = Scenario::paper();
        base.set_duration(0.5).unwrap();
        let members = base.family(FamilyKind::Gated).unwrap();
        let v = Variant::from_name(variant).unwrap();
        for (run, member) in o.runs.iter().zip(&members) {
            assert_eq!(run.draw.unwrap().1, PlantMismatch::NOMINAL);
            let alone = member
                .scenario
                .run_variant(v, &PlantMismatch::NOMINAL, &|_| {})
                .unwrap();
            assert_eq!(run.summary.metrics, alone.summary.metrics);
        }
        let first = &o.runs[0].summary.metrics;
        assert!(o.runs.iter().any(|run| run.summary.metrics != *first));
    }
}
