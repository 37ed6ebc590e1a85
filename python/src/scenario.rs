//! `sea_impedance.Scenario`: a `sea-sim` scenario (the paper's, or a TOML file), run from
//! Python as `sea-sim run` runs it, the traces as NumPy arrays and the summary as a dict.

use std::path::PathBuf;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use rayon::prelude::*;
use sea_sim::provenance::Provenance;
use sea_sim::rig::Preset;
use sea_sim::scenario::{PlantMismatch, ScenarioSummary, Variant, VariantRun};
use sea_sim::trace::{Trace, TraceRow};

use crate::error::{Error, to_py};

/// A closed-loop scenario of `sea-sim`: the arm, the wall, the trajectory, the controller of
/// every variant and the rig.
#[pyclass(module = "sea_impedance")]
#[derive(Debug, Clone)]
pub struct Scenario {
    scenario: sea_sim::scenario::Scenario,
}

/// The values of one trace row in the order of [`Trace::header`]: `t`, `x`, `x_d`,
/// `e = x − x_d`, `f`, `tau`, `z`, `eta`, then `V`, `w_M`, `w_C`, `w_G` (NaN where the CSV
/// leaves the cell empty).
fn row_values(r: &TraceRow<2>) -> impl Iterator<Item = f64> {
    let e = r.x - r.x_d;
    let vectors = [r.x, r.x_d, e, r.force, r.command, r.z, r.eta];
    let norms = r.weight_norms.unwrap_or([f64::NAN; 3]);
    std::iter::once(r.t)
        .chain(vectors.into_iter().flat_map(|v| [v[0], v[1]]))
        .chain(std::iter::once(r.lyapunov.unwrap_or(f64::NAN)))
        .chain(norms)
}

/// The trace of `run` as a dict of columns named as in the CSV header.
fn trace_dict<'py>(py: Python<'py>, run: &VariantRun) -> PyResult<Bound<'py, PyDict>> {
    let header = Trace::<2>::header();
    let rows = run.trace.rows();
    let mut columns: Vec<Vec<f64>> = header
        .iter()
        .map(|_| Vec::with_capacity(rows.len()))
        .collect();
    for r in rows {
        for (column, v) in columns.iter_mut().zip(row_values(r)) {
            column.push(v);
        }
    }
    let d = PyDict::new(py);
    for (name, column) in header.iter().zip(columns) {
        d.set_item(name, numpy::PyArray1::from_vec(py, column))?;
    }
    Ok(d)
}

#[pymethods]
impl Scenario {
    /// The embedded paper scenario (`crates/sea-sim/scenarios/paper.toml`).
    #[staticmethod]
    fn paper() -> Self {
        Self {
            scenario: sea_sim::scenario::Scenario::paper(),
        }
    }

    /// The scenario in the TOML document `text`; `origin` names it in error messages.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<string>"))]
    fn from_toml(text: &str, origin: &str) -> PyResult<Self> {
        Ok(Self {
            scenario: sea_sim::scenario::Scenario::from_toml(text, origin).map_err(to_py)?,
        })
    }

    /// The scenario in the TOML file at `path`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(Self {
            scenario: sea_sim::scenario::Scenario::load(&path).map_err(to_py)?,
        })
    }

    /// The names of all variants, in run order (`model-consistent-sea`, …).
    #[staticmethod]
    fn variants() -> Vec<String> {
        Variant::all().iter().map(ToString::to_string).collect()
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.scenario.config.name.clone()
    }

    /// The simulated duration (s).
    #[getter]
    fn duration(&self) -> f64 {
        self.scenario.config.simulation.duration
    }

    /// Sets the simulated duration (s), as `sea-sim run --duration` does.
    fn set_duration(&mut self, seconds: f64) -> PyResult<()> {
        self.scenario.set_duration(seconds).map_err(to_py)
    }

    /// Puts the scenario on the rig `preset` (`"exact"`, `"lab"`, `"harsh"`), keeping the
    /// other keys of its `[sensors]` table, as `sea-sim run --sensors` does.
    fn set_sensors(&mut self, preset: &str) -> PyResult<()> {
        let preset = Preset::from_name(preset).ok_or_else(|| {
            let valid = Preset::ALL.map(Preset::name).join(", ");
            Error::new_err(format!(
                "sensors `{preset}`: unknown preset; valid presets: {valid}"
            ))
        })?;
        self.scenario.set_sensors(preset);
        Ok(())
    }

    /// Runs the variants named (all by default), in parallel, as `sea-sim run` does:
    /// returns `{"summary": dict, "traces": {variant: {column: array}}}`, the summary as
    /// `summary.json` has it (its provenance's command line is `sys.argv`), each trace's
    /// columns named as in the CSV files (`t`, `x`, `y`, `x_d`, …, `w_G`; NaN for an empty
    /// cell).
    #[pyo3(signature = (variants = None))]
    fn run<'py>(
        &self,
        py: Python<'py>,
        variants: Option<Vec<String>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let selected: Vec<Variant> = match variants {
            None => Variant::all().to_vec(),
            Some(names) => names
                .iter()
                .map(|n| {
                    Variant::from_name(n).ok_or_else(|| {
                        to_py(sea_sim::scenario::ScenarioError::UnknownVariant { name: n.clone() })
                    })
                })
                .collect::<PyResult<_>>()?,
        };
        let scenario = &self.scenario;
        let runs = py
            .detach(|| {
                selected
                    .par_iter()
                    .map(|&v| scenario.run_variant(v, &PlantMismatch::NOMINAL, &|_| {}))
                    .collect::<Result<Vec<_>, _>>()
            })
            .map_err(to_py)?;
        let argv: Vec<String> = py.import("sys")?.getattr("argv")?.extract()?;
        let summary = ScenarioSummary {
            scenario: scenario.config.name.clone(),
            provenance: Provenance::of(scenario, Default::default(), &argv),
            variants: runs.iter().map(|r| r.summary.clone()).collect(),
        };
        let json = serde_json::to_string(&summary).map_err(to_py)?;
        let out = PyDict::new(py);
        out.set_item(
            "summary",
            py.import("json")?
                .call_method1("loads", (PyString::new(py, &json),))?,
        )?;
        let traces = PyDict::new(py);
        for r in &runs {
            traces.set_item(r.variant.to_string(), trace_dict(py, r)?)?;
        }
        out.set_item("traces", traces)?;
        Ok(out)
    }

    /// `Scenario(name=…, origin=…, duration=…)`.
    fn __repr__(&self) -> String {
        format!(
            "Scenario(name={:?}, origin={:?}, duration={:?})",
            self.scenario.config.name,
            self.scenario.origin,
            self.scenario.config.simulation.duration
        )
    }
}
