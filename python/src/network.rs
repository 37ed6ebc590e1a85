//! `sea_impedance.Network`: the controller's adaptive RBF network alone
//! ([`NnCompensation`] on the two-link arm, input `Z = [q, q̇, A, Ȧ, 1]`), to study or
//! reproduce its step outside the law.

use impedance_ctrl::compensation::NnScratch;
use impedance_ctrl::{Adaptation, CompensationInput, LinkCompensation, NnCompensation, NnConfig};
use nalgebra::{Matrix4x2, Vector2};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::arrays::{ArrayArg, matrix, vector, write_vector};
use crate::error::to_py;
use crate::spec::parse;

/// The network of an `[nn]` table on two link coordinates (9 inputs, the weights of `M̂`,
/// `Ĉ`, `Ĝ` stacked in 10 rows), weights zero.
#[pyclass(module = "sea_impedance")]
pub struct Network {
    net: NnCompensation<2, 9>,
    scratch: NnScratch<2>,
    config: NnConfig,
}

/// The compensation input in `input` (rows `q`, `q̇`, `A`, `Ȧ`).
fn compensation_input(input: &ArrayArg<'_>) -> PyResult<CompensationInput<2>> {
    let s: Matrix4x2<f64> = matrix("input", &[4, 2], input)?;
    let row = |i: usize| -> Vector2<f64> { s.row(i).transpose() };
    Ok(CompensationInput {
        q: row(0),
        q_dot: row(1),
        a: row(2),
        a_dot: row(3),
    })
}

#[pymethods]
impl Network {
    /// The network of `nn` (the `[nn]` table as TOML text or a dict, or `None` for the
    /// default: the paper's 2 levels on [−1, 1], width 2.4, Γ = 100, σ = 0.02).
    #[new]
    #[pyo3(signature = (nn = None))]
    fn new(nn: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let config: NnConfig = parse(nn)?;
        let net = NnCompensation::<2, 9>::new(&config).map_err(to_py)?;
        Ok(Self {
            scratch: net.scratch(),
            net,
            config,
        })
    }

    /// The estimate `h = M̂ Ȧ + Ĉ A + Ĝ` at `input` (shape (4, 2): rows `q`, `q̇`, `A`,
    /// `Ȧ`), shape (2,); the point the next `adapt` adapts at.
    #[pyo3(signature = (input, *, out = None))]
    fn estimate<'py>(
        &mut self,
        py: Python<'py>,
        input: ArrayArg<'py>,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let input = compensation_input(&input)?;
        let e = self
            .net
            .estimate(&input, &mut self.scratch)
            .map_err(to_py)?;
        write_vector(py, &e.h, out)
    }

    /// One step of the adaptation law over `dt` with the driving signal `signal` (2,) (the
    /// law's `z` or `η`), at the point of the last `estimate` (the `Ĉ` rows with the `A` of
    /// the estimate before, as in the controller). Does nothing before any estimate.
    fn adapt(&mut self, signal: ArrayArg<'_>, dt: f64) -> PyResult<()> {
        let adaptation = Adaptation {
            signal: vector("signal", &signal)?,
            dt,
        };
        self.net
            .adapt(&adaptation, &mut self.scratch)
            .map_err(to_py)
    }

    /// The scaled input `Z` (9,) of `input` (shape (4, 2) as for `estimate`).
    fn network_input<'py>(
        &self,
        py: Python<'py>,
        input: ArrayArg<'py>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let z = self.net.network_input(&compensation_input(&input)?);
        Ok(PyArray1::from_slice(py, &z))
    }

    /// The weights, shape (10, nodes): the rows of `M̂` (entry (i, j) at row 2 i + j), of
    /// `Ĉ`, then of `Ĝ` (a copy).
    #[getter]
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let w = self.net.weights();
        let flat = PyArray1::from_vec(py, w.to_vec());
        flat.reshape([w.outputs(), w.nodes()]).map_err(to_py)
    }

    /// The centres, shape (nodes, 9).
    #[getter]
    fn centres<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let centres = self.net.net().centres();
        let points: Vec<f64> = (0..centres.len())
            .filter_map(|k| centres.point(k))
            .flatten()
            .collect();
        PyArray1::from_vec(py, points)
            .reshape([centres.len(), 9])
            .map_err(to_py)
    }

    /// The Gaussian width `b` of `φ_k = exp(−‖Z − c_k‖² / b²)`.
    #[getter]
    fn width(&self) -> f64 {
        self.config.width
    }

    /// The adaptation gain `Γ`.
    #[getter]
    fn gamma(&self) -> f64 {
        self.config.gamma
    }

    /// The σ-modification `σ`.
    #[getter]
    fn sigma(&self) -> f64 {
        self.config.sigma
    }

    /// Whether the σ term is integrated exactly (else by forward Euler).
    #[getter]
    fn exact_decay(&self) -> bool {
        self.config.exact_decay
    }
}
