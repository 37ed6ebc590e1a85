//! `sea_impedance.Arm`: the planar two-link arm of `sea-dynamics` (joint-space `M`, `C`, `G`,
//! forward and inverse kinematics, the Jacobian, the task-space terms, the URDF export).

use pyo3::prelude::*;
use pyo3::types::PyDict;
use sea_dynamics::{
    Elbow, InverseKinematics, Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink, TaskSpace,
    TwoLinkParams,
};

use crate::arrays::{ArrayArg, new_matrix, vector, write_vector};
use crate::error::{Error, to_py};

/// The elbow branch named `name` (`"positive"`: `q2 ∈ [0, π]`, `"negative"`).
pub fn elbow(name: &str) -> PyResult<Elbow> {
    match name {
        "positive" => Ok(Elbow::Positive),
        "negative" => Ok(Elbow::Negative),
        _ => Err(Error::new_err(format!(
            "elbow `{name}`: expected \"positive\" or \"negative\""
        ))),
    }
}

/// The planar two-link arm in a vertical plane (gravity along −y), SI units; `q1` from +x,
/// `q2` relative to link 1, the end effector at the tip of link 2.
#[pyclass(module = "sea_impedance", frozen, from_py_object)]
#[derive(Debug, Clone, Copy)]
pub struct Arm {
    /// The validated arm.
    pub arm: PlanarTwoLink,
}

#[pymethods]
impl Arm {
    /// An arm with these masses (kg), lengths (m) and gravity (m/s²); the masses as
    /// `"uniform-rods"` or `"distal-point-masses"`. The defaults are the paper's arm.
    #[new]
    #[pyo3(signature = (m1 = 2.0, m2 = 0.85, l1 = 1.40, l2 = 1.24, gravity = 9.81, mass_distribution = "uniform-rods"))]
    fn new(
        m1: f64,
        m2: f64,
        l1: f64,
        l2: f64,
        gravity: f64,
        mass_distribution: &str,
    ) -> PyResult<Self> {
        let mass_distribution = match mass_distribution {
            "uniform-rods" => MassDistribution::UniformRods,
            "distal-point-masses" => MassDistribution::DistalPointMasses,
            other => {
                return Err(Error::new_err(format!(
                    "mass_distribution `{other}`: expected \"uniform-rods\" or \"distal-point-masses\""
                )));
            }
        };
        let params = TwoLinkParams {
            m1,
            m2,
            l1,
            l2,
            gravity,
            mass_distribution,
        };
        Ok(Self {
            arm: PlanarTwoLink::new(params).map_err(to_py)?,
        })
    }

    /// The paper's arm (Appendix C): m = (2.0, 0.85) kg, l = (1.40, 1.24) m, g = 9.81 m/s²,
    /// uniform rods.
    #[staticmethod]
    fn paper() -> Self {
        Self {
            arm: PlanarTwoLink::paper(),
        }
    }

    /// The parameters, as a dict.
    fn params<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let p = self.arm.params();
        let d = PyDict::new(py);
        d.set_item("m1", p.m1)?;
        d.set_item("m2", p.m2)?;
        d.set_item("l1", p.l1)?;
        d.set_item("l2", p.l2)?;
        d.set_item("gravity", p.gravity)?;
        let distribution = match p.mass_distribution {
            MassDistribution::UniformRods => "uniform-rods",
            MassDistribution::DistalPointMasses => "distal-point-masses",
        };
        d.set_item("mass_distribution", distribution)?;
        Ok(d)
    }

    /// The joint-space terms at `(q, q̇)`: `(M, C, G)`, shapes (2, 2), (2, 2), (2,).
    fn dynamics<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
        qd: ArrayArg<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let terms = self
            .arm
            .dynamics(&vector("q", &q)?, &vector("qd", &qd)?)
            .map_err(to_py)?;
        Ok((
            new_matrix(py, &terms.inertia),
            new_matrix(py, &terms.coriolis),
            write_vector(py, &terms.gravity, None)?.into_any(),
        ))
    }

    /// The end-effector position `x = f(q)`, shape (2,).
    #[pyo3(signature = (q, *, out = None))]
    fn forward<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
        out: Option<Bound<'py, numpy::PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        write_vector(py, &self.arm.forward(&vector("q", &q)?), out)
    }

    /// The Jacobian `J(q)` (`ẋ = J q̇`), shape (2, 2).
    fn jacobian<'py>(&self, py: Python<'py>, q: ArrayArg<'py>) -> PyResult<Bound<'py, PyAny>> {
        Ok(new_matrix(py, &self.arm.jacobian(&vector("q", &q)?)))
    }

    /// Its rate `J̇(q, q̇)`, shape (2, 2).
    fn jacobian_dot<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
        qd: ArrayArg<'py>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let jd = self
            .arm
            .jacobian_dot(&vector("q", &q)?, &vector("qd", &qd)?);
        Ok(new_matrix(py, &jd))
    }

    /// The joint angles that put the end effector at `x`, on the elbow branch `elbow`
    /// (`"positive"`: `q2 ∈ [0, π]`, or `"negative"`); an error out of reach.
    #[pyo3(signature = (x, elbow = "positive"))]
    fn inverse<'py>(
        &self,
        py: Python<'py>,
        x: ArrayArg<'py>,
        elbow: &str,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let q = self
            .arm
            .inverse(&vector("x", &x)?, self::elbow(elbow)?)
            .map_err(to_py)?;
        write_vector(py, &q, None)
    }

    /// The task-space view at the joint state `(q, q̇)`: a dict of `x`, `xd` (`ẋ = J q̇`), `J`,
    /// `jdot_qd` (`J̇ q̇`) and the task-space `Mx`, `Cx`, `Gx`; an error near a singularity.
    #[pyo3(signature = (q, qd, elbow = "positive"))]
    fn task_space<'py>(
        &self,
        py: Python<'py>,
        q: ArrayArg<'py>,
        qd: ArrayArg<'py>,
        elbow: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let view = TaskSpace::new(self.arm, self::elbow(elbow)?);
        let s = view
            .at_joint(&vector("q", &q)?, &vector("qd", &qd)?)
            .map_err(to_py)?;
        let d = PyDict::new(py);
        d.set_item("x", write_vector(py, &s.x, None)?)?;
        d.set_item("xd", write_vector(py, &s.x_dot, None)?)?;
        d.set_item("J", new_matrix(py, &s.jacobian))?;
        d.set_item("jdot_qd", write_vector(py, &s.jdot_q_dot, None)?)?;
        d.set_item("Mx", new_matrix(py, &s.terms.inertia))?;
        d.set_item("Cx", new_matrix(py, &s.terms.coriolis))?;
        d.set_item("Gx", write_vector(py, &s.terms.gravity, None)?)?;
        Ok(d)
    }

    /// The arm as a URDF document (load it with gravity (0, −g, 0)).
    #[pyo3(signature = (robot_name = "planar_two_link"))]
    fn urdf(&self, robot_name: &str) -> String {
        sea_dynamics::urdf::to_urdf(&self.arm, robot_name)
    }

    /// `Arm(m1=…, m2=…, l1=…, l2=…, gravity=…)`.
    fn __repr__(&self) -> String {
        let p = self.arm.params();
        format!(
            "Arm(m1={:?}, m2={:?}, l1={:?}, l2={:?}, gravity={:?})",
            p.m1, p.m2, p.l1, p.l2, p.gravity
        )
    }
}
