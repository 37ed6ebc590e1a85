//! Scenarios: a plant, a trajectory and a controller per variant, read from TOML, run to a
//! summary and a trace. The paper's wall collision (Appendix C) is embedded
//! ([`Scenario::paper`], `scenarios/paper.toml`).

mod config;
pub mod estimation;
mod family;
mod params;
mod variants;

use std::path::{Path, PathBuf};
use std::time::Instant;

use impedance_ctrl::estimation::{EstimationConfig, EstimationStage};
use impedance_ctrl::{
    ActuatorConfig, ControllerConfig, ImpedanceController, JointSpace, Law as ValidatedLaw,
    LinkCompensation, ModelCompensation, ModelTerms, NnCompensation, NnConfig, NnCoordinates,
};
use nalgebra::Vector2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sea_dynamics::{
    InverseKinematics, JointSeaPlant, PaperPlant, PlanarTwoLink, RigidPlant, Sea, TaskSpace,
    TwoLinkParams, Wall,
};
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use config::{JointSeaConfig, ModelConfig, ScenarioConfig, SimulationConfig, VariantOverride};
pub use family::{
    FamilyDraw, FamilyKind, FamilyMember, GATED_SEED, MIN_RADIUS, SIZE as FAMILY_SIZE, TUNING_SEED,
};
pub use params::{PARAMETERS, set_parameter};
pub use variants::{Actuation, Law, Variant};

use crate::closed_loop::{self, LoopConfig, LoopPlant};
use crate::metrics::{Metrics, RunMetrics};
use crate::reference::Trajectory;
use crate::rig::{ActuatorMetrics, ActuatorObserver, Preset, Rig, SensorValues, SensorsConfig};
use crate::trace::Trace;

/// The paper scenario's TOML text, as shipped in `scenarios/paper.toml`.
pub const PAPER_TOML: &str = include_str!("../../scenarios/paper.toml");

/// The names of the embedded scenarios.
pub const EMBEDDED: &[(&str, &str)] = &[("paper", PAPER_TOML)];

/// Why a scenario cannot be read, built or run. Messages name the file (or `<embedded NAME>`)
/// and the key.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The TOML is malformed or has an unknown, missing or mistyped key.
    #[error("{origin}: {message}")]
    Parse {
        /// File or embedded name.
        origin: String,
        /// The TOML reader's message (line, column, key).
        message: String,
    },
    /// A value breaks a rule.
    #[error("{origin}: `{key}`: {problem}")]
    Invalid {
        /// File or embedded name.
        origin: String,
        /// The key.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// No variant of that name.
    #[error("unknown variant `{name}`; valid variants: {}", Variant::valid_names())]
    UnknownVariant {
        /// The name given.
        name: String,
    },
    /// No sweep parameter of that name.
    #[error("unknown parameter `{name}`; valid parameters: {}", params::names())]
    UnknownParameter {
        /// The name given.
        name: String,
    },
}

/// A loaded, checked scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Where it came from (a path, or `<embedded paper>`).
    pub origin: String,
    /// Its settings.
    pub config: ScenarioConfig,
}

/// Multiplicative model mismatch applied to the plant only (1 = nominal).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PlantMismatch {
    /// Factor on `m1`.
    pub m1: f64,
    /// Factor on `m2`.
    pub m2: f64,
    /// Factor on `l1`.
    pub l1: f64,
    /// Factor on `l2`.
    pub l2: f64,
    /// Factor on the wall stiffness.
    pub wall_stiffness: f64,
}

impl Default for PlantMismatch {
    fn default() -> Self {
        Self::NOMINAL
    }
}

impl PlantMismatch {
    /// No mismatch.
    pub const NOMINAL: Self = Self {
        m1: 1.0,
        m2: 1.0,
        l1: 1.0,
        l2: 1.0,
        wall_stiffness: 1.0,
    };

    /// Draw `index` of a seeded Monte-Carlo set: masses and lengths uniform in ±20 %, the wall
    /// stiffness in ±50 %.
    pub fn sample(seed: u64, index: u64) -> Self {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(index);
        let mut f = |half: f64| rng.random_range(1.0 - half..=1.0 + half);
        Self {
            m1: f(0.2),
            m2: f(0.2),
            l1: f(0.2),
            l2: f(0.2),
            wall_stiffness: f(0.5),
        }
    }
}

impl PlantMismatch {
    /// The mass part of this draw alone (lengths and wall nominal): a wrong dynamic model on
    /// the right kinematics.
    pub fn masses_only(self) -> Self {
        Self {
            m1: self.m1,
            m2: self.m2,
            ..Self::NOMINAL
        }
    }

    /// The length part of this draw alone (masses and wall nominal): a kinematic mismatch.
    pub fn lengths_only(self) -> Self {
        Self {
            l1: self.l1,
            l2: self.l2,
            ..Self::NOMINAL
        }
    }
}

/// Summary of one variant's run (one object of `summary.json`); the default is an empty one,
/// whose keys are those of every summary.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct VariantSummary {
    /// Variant name.
    pub name: String,
    /// `"model"` or `"nn"`.
    pub law: String,
    /// `"literal"` or `"consistent"`.
    pub form: String,
    /// Whether it drives an SEA.
    pub sea: bool,
    /// Ran to the end without error, and stable ([`Metrics::instability`]): finite, the
    /// free-space error after the transient within `metrics.divergence_error`, the command
    /// within its multiple of the actuator's limit, no repeated loss of contact.
    pub stable: bool,
    /// Why it is not stable (the early stop, or the divergence), if it is not.
    pub instability: Option<String>,
    /// The scenario runs this variant to show how it fails (`expected_failure` in its
    /// `[overrides.<variant>]` table): a failure is reported but does not fail the command.
    #[serde(default)]
    pub expected_failure: bool,
    /// Why it stopped early, if it did.
    pub error: Option<String>,
    /// The metrics (computed from every control sample).
    #[serde(flatten)]
    pub metrics: RunMetrics,
    /// NN laws: the free-space RMS error of a replay of the run with the final weights frozen
    /// (null for model-based laws or when the replay stops early; a replay far off the path is
    /// reported as it is: it measures how much of the learning the weights kept).
    pub frozen_replay_tracking_rms_free_m: Option<f64>,
    /// What the plant's actuator received (absent on the exact rig, where it is the command).
    #[serde(flatten, skip_serializing_if = "Option::is_none")]
    pub actuator: Option<ActuatorMetrics>,
    /// Plant right-hand side evaluations.
    pub rhs_evals: u64,
    /// Wall-clock time of the run (s); the one non-deterministic number.
    pub wall_time_s: f64,
}

impl VariantSummary {
    /// Whether the run failed (not [`stable`](Self::stable)): the one
    /// place that decides it, for the exit status of `sea-sim run` and `sea-sim sweep` and for
    /// their reports.
    pub fn failed(&self) -> bool {
        !self.stable
    }

    /// Whether the run failed although the scenario did not expect it to.
    pub fn failed_unexpectedly(&self) -> bool {
        self.failed() && !self.expected_failure
    }
}

/// `summary.json`: the scenario's name, what produced it, and one summary per variant run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScenarioSummary {
    /// Scenario name.
    pub scenario: String,
    /// Version, effective-scenario hash, seeds, duration, command line.
    pub provenance: crate::provenance::Provenance,
    /// The variants, in run order.
    pub variants: Vec<VariantSummary>,
}

/// The result of one variant.
#[derive(Debug, Clone)]
pub struct VariantRun {
    /// The variant.
    pub variant: Variant,
    /// Its summary.
    pub summary: VariantSummary,
    /// Its decimated trace.
    pub trace: Trace<2>,
}

impl Scenario {
    /// The embedded paper scenario.
    pub fn paper() -> Self {
        Self::from_toml(PAPER_TOML, "<embedded paper>").expect("the embedded scenario is valid")
    }

    /// The embedded scenario `name`, if there is one.
    pub fn embedded(name: &str) -> Option<Result<Self, ScenarioError>> {
        EMBEDDED
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(n, text)| Self::from_toml(text, &format!("<embedded {n}>")))
    }

    /// Reads and checks the scenario file at `path`.
    pub fn load(path: &Path) -> Result<Self, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::from_toml(&text, &path.display().to_string())
    }

    /// Parses and checks a scenario; `origin` names it in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, ScenarioError> {
        let config = toml::from_str(text).map_err(|e: toml::de::Error| ScenarioError::Parse {
            origin: origin.to_owned(),
            message: parse_message(&e, text),
        })?;
        Self::new(config, origin)
    }

    /// Checks `config`: the arm, start, timing and every variant's controller and network.
    pub fn new(config: ScenarioConfig, origin: &str) -> Result<Self, ScenarioError> {
        let s = Self {
            origin: origin.to_owned(),
            config,
        };
        s.check()?;
        Ok(s)
    }

    fn invalid(&self, key: impl Into<String>, problem: impl ToString) -> ScenarioError {
        ScenarioError::Invalid {
            origin: self.origin.clone(),
            key: key.into(),
            problem: problem.to_string(),
        }
    }

    fn check(&self) -> Result<(), ScenarioError> {
        let c = &self.config;
        let arm = PlanarTwoLink::new(c.arm).map_err(|e| self.invalid("arm", e))?;
        arm.inverse(&Vector2::from(c.start), c.elbow)
            .map_err(|e| self.invalid("start", e))?;
        if c.trajectory.coordinates.len() != 2
            || !c.trajectory.coordinates.iter().all(|t| t.is_finite())
        {
            return Err(self.invalid("trajectory", "needs 2 coordinates of finite numbers"));
        }
        let sim = &c.simulation;
        if !(sim.duration.is_finite() && sim.duration >= 0.0) {
            return Err(self.invalid("simulation.duration", "must be finite and >= 0"));
        }
        if !(sim.control_rate.is_finite() && sim.control_rate > 0.0) {
            return Err(self.invalid("simulation.control_rate", "must be finite and > 0"));
        }
        if sim.trace_every == 0 {
            return Err(self.invalid("simulation.trace_every", "must be >= 1"));
        }
        crate::preflight::check(c).map_err(|p| self.invalid(p.key, p.problem))?;
        self.loop_config()
            .validate()
            .map_err(|e| self.invalid("simulation", e))?;
        for actuation in [Actuation::Sea, Actuation::Rigid, Actuation::JointSea] {
            self.sensors()
                .settings(actuation)
                .validate()
                .map_err(|e| self.invalid("sensors", e))?;
        }
        let m = &c.metrics;
        for (key, v) in [
            ("metrics.transient", m.transient),
            ("metrics.impact_window", m.impact_window),
            ("metrics.divergence_error", m.divergence_error),
            (
                "metrics.divergence_command_multiple",
                m.divergence_command_multiple,
            ),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(self.invalid(key, "must be finite and >= 0"));
            }
        }
        if !matches!(c.controller.actuator, ActuatorConfig::Sea { .. }) {
            return Err(self.invalid(
                "controller.actuator",
                "must be the SEA (`kind = \"sea\"`): it is also the plant's SEA",
            ));
        }
        self.plant_sea()?;
        self.joint_sea()?;
        for name in c.overrides.keys() {
            if Variant::from_name(name).is_none() {
                return Err(self.invalid(
                    format!("overrides.{name}"),
                    format!(
                        "no such variant; valid variants: {}",
                        Variant::valid_names()
                    ),
                ));
            }
        }
        for v in Variant::all() {
            let (ctrl, nn) = self.variant_configs(v)?;
            ctrl.validate::<2>()
                .map_err(|e| self.control_error(v, "controller", e))?;
            EstimationStage::<2>::new(self.variant_estimation(v, &ctrl)?)
                .map_err(|e| self.control_error(v, "estimation", e.into()))?;
            if v.law == Law::Nn {
                NnCompensation::<2, 9>::new(&nn).map_err(|e| self.control_error(v, "nn", e))?;
            }
        }
        Ok(())
    }

    /// A controller error as an [`ScenarioError::Invalid`] naming the config key.
    fn control_error(
        &self,
        v: Variant,
        table: &str,
        e: impedance_ctrl::ControlError,
    ) -> ScenarioError {
        let key = match &e {
            // Network errors name their field with its table already (`nn.width`).
            impedance_ctrl::ControlError::Config { field, .. } if field.starts_with(table) => {
                field.clone()
            }
            impedance_ctrl::ControlError::Config { field, .. } => format!("{table}.{field}"),
            _ => table.to_owned(),
        };
        self.invalid(key, format!("{e} (variant {v})"))
    }

    /// The paper plant's SEA: the `[controller.actuator]` table (the paper's law knows it
    /// exactly).
    fn plant_sea(&self) -> Result<Sea<2>, ScenarioError> {
        let ActuatorConfig::Sea { inertia, stiffness } = &self.config.controller.actuator else {
            return Err(self.invalid("controller.actuator", "must be the SEA"));
        };
        self.sea("controller.actuator", inertia, stiffness)
    }

    /// The joint-SEA plant's SEAs: the `[joint_sea]` table.
    fn joint_sea(&self) -> Result<Sea<2>, ScenarioError> {
        let j = &self.config.joint_sea;
        self.sea("joint_sea", &j.inertia, &j.stiffness)
    }

    /// An SEA from the table `key`'s `inertia` and `stiffness`.
    fn sea(
        &self,
        key: &str,
        inertia: &impedance_ctrl::MatrixSpec,
        stiffness: &impedance_ctrl::MatrixSpec,
    ) -> Result<Sea<2>, ScenarioError> {
        let spd = |m: &impedance_ctrl::MatrixSpec, field: &str| {
            m.spd::<2>(field)
                .map_err(|e| self.invalid(format!("{key}.{field}"), e))
        };
        Sea::new(spd(inertia, "inertia")?, spd(stiffness, "stiffness")?)
            .map_err(|e| self.invalid(key, e))
    }

    /// The controller and network configs of variant `v`: the base tables with `form`, the
    /// actuator (rigid for `-rigid`, the `[joint_sea]` SEAs for `-joint-sea`) and the variant's
    /// overrides applied.
    pub fn variant_configs(
        &self,
        v: Variant,
    ) -> Result<(ControllerConfig, NnConfig), ScenarioError> {
        let c = &self.config;
        let mut ctrl = c.controller.clone();
        ctrl.form = v.form;
        match v.actuation {
            Actuation::Sea => {}
            Actuation::Rigid => ctrl.actuator = ActuatorConfig::Rigid,
            Actuation::JointSea => {
                ctrl.actuator = ActuatorConfig::Sea {
                    inertia: c.joint_sea.inertia.clone(),
                    stiffness: c.joint_sea.stiffness.clone(),
                };
            }
        }
        let sensors = self.sensors();
        if sensors.tell_controller {
            // The rig's limits in the variant's command units (infinite where none); the
            // controller's are one bound for every axis: the tighter axis's.
            let actuator = sensors.settings(v.actuation).actuator;
            let finite = |v: f64| Some(v).filter(|v| v.is_finite());
            ctrl.output_limit = finite(actuator.limit.min()).or(ctrl.output_limit);
            ctrl.output_slew_limit = finite(actuator.slew.min()).or(ctrl.output_slew_limit);
        }
        let mut nn = c.nn.clone();
        if let Some(o) = c.overrides.get(&v.to_string()) {
            let key = |t: &str| format!("overrides.{v}.{t}");
            if let Some(patch) = &o.controller {
                ctrl = patched(&ctrl, patch).map_err(|e| self.invalid(key("controller"), e))?;
            }
            if let Some(patch) = &o.nn {
                nn = patched(&nn, patch).map_err(|e| self.invalid(key("nn"), e))?;
            }
        }
        Ok((ctrl, nn))
    }

    /// The estimation stage of variant `v` with the controller `ctrl`: matched to the sensors
    /// ([`estimation::matched`]; `base = "pass-through"` in `[estimation]` starts from the
    /// pass-through stage instead), then `[estimation]` and the variant's
    /// `[overrides.<variant>.estimation]` merged into it key by key.
    pub fn variant_estimation(
        &self,
        v: Variant,
        ctrl: &ControllerConfig,
    ) -> Result<EstimationConfig, ScenarioError> {
        let c = &self.config;
        let tau_c = ctrl.force_rate_time_constant;
        let mut cfg = estimation::matched(&self.sensors(), tau_c, self.loop_config().period);
        if let Some(table) = &c.estimation {
            let mut patch = table.clone();
            match patch.remove("base") {
                None => {}
                Some(toml::Value::String(b)) if b == "matched" => {}
                Some(toml::Value::String(b)) if b == "pass-through" => {
                    cfg = EstimationConfig::pass_through(tau_c);
                }
                Some(other) => {
                    return Err(self.invalid(
                        "estimation.base",
                        format!("must be \"matched\" or \"pass-through\", got {other}"),
                    ));
                }
            }
            cfg = patched(&cfg, &patch).map_err(|e| self.invalid("estimation", e))?;
        }
        if let Some(patch) = c
            .overrides
            .get(&v.to_string())
            .and_then(|o| o.estimation.as_ref())
        {
            cfg = patched(&cfg, patch)
                .map_err(|e| self.invalid(format!("overrides.{v}.estimation"), e))?;
        }
        Ok(cfg)
    }

    /// Whether the scenario runs variant `v` to show how it fails (`expected_failure`).
    pub fn expects_failure(&self, v: Variant) -> bool {
        self.config
            .overrides
            .get(&v.to_string())
            .is_some_and(|o| o.expected_failure)
    }

    /// The closed-loop timing of the scenario.
    pub fn loop_config(&self) -> LoopConfig {
        let sim = &self.config.simulation;
        let period = 1.0 / sim.control_rate;
        LoopConfig {
            period,
            steps: (sim.duration / period).round() as usize,
            integrator: sim.integrator,
            noise: sim.noise,
        }
    }

    /// The rig's values: the `[sensors]` table resolved against its preset.
    pub fn sensors(&self) -> SensorValues {
        self.config.sensors.unwrap_or_default().values()
    }

    /// Runs on the rig `preset`, keeping the `[sensors]` table's other keys.
    pub fn set_sensors(&mut self, preset: Preset) {
        let table = self
            .config
            .sensors
            .get_or_insert_with(SensorsConfig::default);
        table.preset = preset;
    }

    /// Sets the simulated duration (s).
    pub fn set_duration(&mut self, duration: f64) -> Result<(), ScenarioError> {
        if !(duration.is_finite() && duration >= 0.0) {
            return Err(self.invalid("--duration", "must be finite and >= 0"));
        }
        self.config.simulation.duration = duration;
        self.check().map_err(|e| match e {
            ScenarioError::Invalid {
                origin,
                key,
                problem,
            } if key == "simulation.duration" => ScenarioError::Invalid {
                origin,
                key: "--duration".to_owned(),
                problem,
            },
            e => e,
        })
    }

    /// The closest and farthest approach (m) of the desired path to the arm's base over the
    /// run, from the path at every control sample.
    pub fn path_radii(&self) -> (f64, f64) {
        let cfg = self.loop_config();
        (0..=cfg.steps)
            .map(|k| {
                Trajectory::<2>::at(&self.config.trajectory, k as f64 * cfg.period)
                    .x
                    .norm()
            })
            .fold((f64::INFINITY, 0.0), |(lo, hi), r| (lo.min(r), hi.max(r)))
    }

    /// Whether the arm drawn with `mismatch` reaches the whole desired path with `margin` (m)
    /// to spare: a two-link arm reaches the annulus `|l1 − l2| ≤ ‖x‖ ≤ l1 + l2`, so the path
    /// must lie in `[|l1 − l2| + margin, l1 + l2 − margin]`. A draw that fails this makes the
    /// task impossible and measures nothing.
    pub fn reachable(&self, mismatch: &PlantMismatch, margin: f64) -> bool {
        let (l1, l2) = (
            self.config.arm.l1 * mismatch.l1,
            self.config.arm.l2 * mismatch.l2,
        );
        let (lo, hi) = self.path_radii();
        (l1 - l2).abs() + margin <= lo && hi <= l1 + l2 - margin
    }

    /// Runs variant `v` on the plant with `mismatch`, reporting progress in control samples.
    pub fn run_variant(
        &self,
        v: Variant,
        mismatch: &PlantMismatch,
        progress: &(dyn Fn(usize) + Sync),
    ) -> Result<VariantRun, ScenarioError> {
        let c = &self.config;
        let nominal = PlanarTwoLink::new(c.arm).map_err(|e| self.invalid("arm", e))?;
        let p = c.arm;
        let plant_arm = PlanarTwoLink::new(TwoLinkParams {
            m1: p.m1 * mismatch.m1,
            m2: p.m2 * mismatch.m2,
            l1: p.l1 * mismatch.l1,
            l2: p.l2 * mismatch.l2,
            ..p
        })
        .map_err(|e| self.invalid("arm (with mismatch)", e))?;
        let wall = c
            .wall
            .with_stiffness(c.wall.params().stiffness * mismatch.wall_stiffness)
            .map_err(|e| self.invalid("wall.stiffness (with mismatch)", e))?;
        let q0 = plant_arm
            .inverse(&Vector2::from(c.start), c.elbow)
            .map_err(|e| self.invalid("start (with mismatch)", e))?;
        let (ctrl, nn) = self.variant_configs(v)?;
        let params = ctrl
            .validate::<2>()
            .map_err(|e| self.control_error(v, "controller", e))?;
        let estimation = EstimationStage::new(self.variant_estimation(v, &ctrl)?)
            .map_err(|e| self.control_error(v, "estimation", e.into()))?;
        // The model observer runs on the model law's full model and the SEA's spring: a
        // network and the gravity-only baseline give no model, a rigid robot no measured
        // drive (the controller would refuse at t = 0).
        let full_model = v.law == Law::Model && c.model.terms == ModelTerms::Full;
        if estimation.needs_link_model() && !(full_model && v.actuation != Actuation::Rigid) {
            return Err(self.invalid(
                "estimation.velocities",
                format!(
                    "kind \"model\" needs the model law with its full model (`[model] terms = \
                     \"full\"`) on an SEA plant (its model and the spring's deflection drive \
                     the observer), not variant {v}"
                ),
            ));
        }
        let setup = Setup {
            scenario: self,
            variant: v,
            q0,
            params,
            estimation,
            wall,
            plant_arm,
            progress,
        };
        let kinematics = TaskSpace::new(nominal, c.elbow);
        let model = || ModelCompensation::new(kinematics).with_terms(c.model.terms);
        Ok(match (v.law, v.actuation) {
            (Law::Model, Actuation::Sea) => setup.run(&setup.sea_plant()?, model()),
            (Law::Model, Actuation::Rigid) => setup.run(&setup.rigid_plant(), model()),
            (Law::Model, Actuation::JointSea) => setup.run(&setup.joint_sea_plant()?, model()),
            (Law::Nn, Actuation::Sea) => setup.run_network(&setup.sea_plant()?, &nn, kinematics)?,
            (Law::Nn, Actuation::Rigid) => {
                setup.run_network(&setup.rigid_plant(), &nn, kinematics)?
            }
            (Law::Nn, Actuation::JointSea) => {
                setup.run_network(&setup.joint_sea_plant()?, &nn, kinematics)?
            }
        })
    }
}

/// The TOML reader's message on one line; a missing key is not placed at the table's first
/// character (for the top level, line 1, column 1) but named with its table's line.
pub(crate) fn parse_message(e: &toml::de::Error, text: &str) -> String {
    if !e.message().starts_with("missing field") {
        return e.to_string().trim_end().replace('\n', " ");
    }
    let place = match e.span() {
        Some(span) if span.start > 0 => {
            let line = text[..span.start.min(text.len())].lines().count().max(1);
            format!("in the table at line {line}")
        }
        _ => "at the top level".to_owned(),
    };
    format!("{} {place}", e.message().trim_end())
}

/// Serialises `base`, merges `patch` into it and reads it back.
fn patched<T: Serialize + for<'de> Deserialize<'de>>(
    base: &T,
    patch: &toml::Table,
) -> Result<T, String> {
    let mut table = toml::Table::try_from(base).map_err(|e| e.to_string())?;
    config::merge(&mut table, patch);
    toml::Value::Table(table)
        .try_into()
        .map_err(|e: toml::de::Error| e.to_string().trim_end().replace('\n', " "))
}

/// Everything one variant's run needs besides its plant and compensation.
struct Setup<'a> {
    scenario: &'a Scenario,
    variant: Variant,
    q0: Vector2<f64>,
    params: ValidatedLaw<2>,
    estimation: EstimationStage<2>,
    wall: Wall<2>,
    plant_arm: PlanarTwoLink,
    progress: &'a (dyn Fn(usize) + Sync),
}

impl Setup<'_> {
    fn sea_plant(&self) -> Result<PaperPlant<PlanarTwoLink, Wall<2>, 2>, ScenarioError> {
        Ok(PaperPlant {
            arm: self.plant_arm,
            sea: self.scenario.plant_sea()?,
            env: self.wall,
        })
    }

    fn joint_sea_plant(&self) -> Result<JointSeaPlant<PlanarTwoLink, Wall<2>, 2>, ScenarioError> {
        Ok(JointSeaPlant {
            arm: self.plant_arm,
            sea: self.scenario.joint_sea()?,
            env: self.wall,
        })
    }

    fn rigid_plant(&self) -> RigidPlant<PlanarTwoLink, Wall<2>> {
        RigidPlant {
            arm: self.plant_arm,
            env: self.wall,
        }
    }

    /// Runs the NN law on `plant` with the network of `nn`, in the coordinates it names (on the
    /// joints through the nominal arm's `kinematics`).
    fn run_network<P: LoopPlant<2>>(
        &self,
        plant: &P,
        nn: &NnConfig,
        kinematics: TaskSpace<PlanarTwoLink, 2>,
    ) -> Result<VariantRun, ScenarioError> {
        let network = NnCompensation::<2, 9>::new(nn)
            .map_err(|e| self.scenario.control_error(self.variant, "nn", e))?;
        Ok(match nn.coordinates {
            NnCoordinates::Law => self.run(plant, network),
            NnCoordinates::Joint => self.run(plant, JointSpace::new(kinematics, network)),
        })
    }

    /// Closes the loop of the variant's controller with `compensation` around `plant`, every
    /// sample to `observer`; returns the outcome and the controller as it ended.
    fn close_loop<P, L, O>(
        &self,
        plant: &P,
        compensation: L,
        observer: &mut O,
        progress: &(dyn Fn(usize) + Sync),
    ) -> (
        Result<closed_loop::LoopOutcome, closed_loop::LoopConfigError>,
        ImpedanceController<L, 2>,
    )
    where
        P: LoopPlant<2>,
        L: LinkCompensation<2>,
        O: closed_loop::Observer<2>,
    {
        let c = &self.scenario.config;
        let mut controller = ImpedanceController::new(self.params, compensation)
            .record_weight_norms(true)
            .with_estimation_stage(self.estimation);
        let cfg = self.scenario.loop_config();
        let rig = self.scenario.sensors().settings(self.variant.actuation);
        let outcome = Rig::new(&rig, cfg.period)
            .map_err(closed_loop::LoopConfigError::from)
            .and_then(|rig| {
                closed_loop::run_on(
                    plant,
                    &mut controller,
                    &c.trajectory,
                    &self.q0,
                    &cfg,
                    rig,
                    observer,
                    progress,
                )
            });
        (outcome, controller)
    }

    /// A fresh metrics accumulator for one run of this variant.
    fn metrics(&self) -> Metrics<2> {
        let steps = self.scenario.loop_config().steps;
        Metrics::new(
            self.scenario.config.metrics,
            Some(*self.params.target()),
            steps,
        )
        .against(self.wall)
        .with_actuator_limit(self.params.output_limit())
    }

    /// Free-space RMS error of the run replayed with `compensation` (no trace), `None` when the
    /// replay stops early.
    fn replay<P, L>(&self, plant: &P, compensation: L) -> Option<f64>
    where
        P: LoopPlant<2>,
        L: LinkCompensation<2>,
    {
        let mut metrics = self.metrics();
        let (outcome, _) = self.close_loop(plant, compensation, &mut metrics, &|_| {});
        let completed = outcome.ok()?.error.is_none();
        completed
            .then(|| metrics.finish().tracking_rms_free_m)
            .flatten()
    }

    /// The one generic run: any plant, any compensation.
    fn run<P, L>(&self, plant: &P, compensation: L) -> VariantRun
    where
        P: LoopPlant<2>,
        L: LinkCompensation<2> + Clone,
    {
        let c = &self.scenario.config;
        let mut metrics = self.metrics();
        let mut trace = Trace::new(c.simulation.trace_every, self.scenario.loop_config().steps);
        let cfg = self.scenario.loop_config();
        let mut actuator = ActuatorObserver::new(cfg.period, cfg.steps);
        let started = Instant::now();
        let (outcome, controller) = self.close_loop(
            plant,
            compensation,
            &mut (&mut metrics, (&mut trace, &mut actuator)),
            self.progress,
        );
        let wall_time_s = started.elapsed().as_secs_f64();
        let (error, rhs_evals) = match outcome {
            Ok(o) => (o.error.map(|e| e.to_string()), o.rhs_evals),
            Err(e) => (Some(e.to_string()), 0),
        };
        let instability = error.clone().or_else(|| metrics.instability());
        let frozen_replay_tracking_rms_free_m = controller
            .frozen_compensation()
            .and_then(|frozen| self.replay(plant, frozen));
        let v = self.variant;
        VariantRun {
            variant: v,
            summary: VariantSummary {
                name: v.to_string(),
                law: v.law_name().to_owned(),
                form: v.form_name().to_owned(),
                sea: v.sea(),
                stable: instability.is_none(),
                instability,
                expected_failure: self.scenario.expects_failure(v),
                error,
                metrics: metrics.finish(),
                frozen_replay_tracking_rms_free_m,
                actuator: (!self.scenario.sensors().settings(v.actuation).is_exact())
                    .then(|| actuator.finish()),
                rhs_evals,
                wall_time_s,
            },
            trace,
        }
    }
}
