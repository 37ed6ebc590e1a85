//! `sea_impedance.SweepPlan`: a checked `sea-sim` sweep, each run computed from its index
//! alone (the GIL released meanwhile), and its rows written as the Rust CSV writer writes
//! them, so that rows computed anywhere make the file `sea-sim sweep --spec` writes.

use pyo3::prelude::*;
use sea_sim::sweep::SweepSpec;

use crate::error::to_py;

/// A sweep planned from its spec (`sea-sim sweep --print-spec`): `len()` runs numbered in the
/// order of the CSV, each run's record a function of its index.
#[pyclass(module = "sea_impedance", frozen)]
#[derive(Debug)]
pub struct SweepPlan {
    plan: sea_sim::sweep::SweepPlan,
}

#[pymethods]
impl SweepPlan {
    /// The plan of the sweep spec in the TOML document `text`; `origin` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, origin = "<sweep spec>"))]
    fn from_toml(text: &str, origin: &str) -> PyResult<Self> {
        let spec = SweepSpec::from_toml(text, origin).map_err(to_py)?;
        Ok(Self {
            plan: spec.plan().map_err(to_py)?,
        })
    }

    /// The number of runs.
    fn __len__(&self) -> usize {
        self.plan.len()
    }

    /// The number of runs (as `len(plan)`).
    fn len(&self) -> usize {
        self.plan.len()
    }

    /// The CSV header.
    #[getter]
    fn header(&self) -> Vec<String> {
        self.plan.header().to_vec()
    }

    /// The spec's hash, the `spec_hash` cell of every row.
    #[getter]
    fn spec_hash(&self) -> String {
        self.plan.spec_hash().to_owned()
    }

    /// Runs `index` (without the GIL) and returns its CSV record, in the order of `header`.
    fn run(&self, py: Python<'_>, index: usize) -> PyResult<Vec<String>> {
        let plan = &self.plan;
        py.detach(|| plan.run(index))
            .map(|row| row.record)
            .map_err(to_py)
    }

    /// The CSV text of the header and `records`, in the order given, exactly as
    /// `sea-sim sweep` writes them (quoting, line ends).
    fn csv(&self, records: Vec<Vec<String>>) -> PyResult<String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(self.plan.header()).map_err(to_py)?;
        for r in &records {
            w.write_record(r).map_err(to_py)?;
        }
        let bytes = w.into_inner().map_err(to_py)?;
        String::from_utf8(bytes).map_err(to_py)
    }

    /// `SweepPlan(runs=…, spec_hash=…)`.
    fn __repr__(&self) -> String {
        format!(
            "SweepPlan(runs={}, spec_hash={:?})",
            self.plan.len(),
            self.plan.spec_hash()
        )
    }
}
