//! `sea_impedance.Controller`: an [`ImpedanceController`] built from a [`ControllerSpec`],
//! stepped on joint-space states through its [`MeasurementModel`].

use std::time::Instant;

use impedance_ctrl::{
    Compensation, ControlError, ControllerSpec, Diagnostics, ImpedanceController, JointSpace,
    LinkCompensation, Measurement, MeasurementModel, ModelCompensation, NnCompensation,
    NnCoordinates, PlantKind, Reference,
};
use nalgebra::{Matrix2, Matrix3x2, Matrix4x2, SVector, Vector2};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sea_dynamics::{Elbow, PlanarTwoLink, TaskSpace};

use crate::arm::{Arm, elbow};
use crate::arrays::{ArrayArg, check_out, matrix, vector, write_vector};
use crate::error::{Error, to_py};
use crate::spec::parse;

/// What the Python class needs of an [`ImpedanceController`], whatever its compensation.
trait Stepper: Send + Sync {
    /// [`ImpedanceController::step`].
    fn step(
        &mut self,
        m: &Measurement<2>,
        r: &Reference<2>,
        dt: f64,
    ) -> Result<Vector2<f64>, ControlError>;
    /// [`ImpedanceController::initial_actuator_position`].
    fn initial_actuator_position(
        &self,
        m: &Measurement<2>,
        r: &Reference<2>,
        dt: f64,
    ) -> Result<Option<Vector2<f64>>, ControlError>;
    /// [`ImpedanceController::diagnostics`].
    fn diagnostics(&self) -> &Diagnostics<2>;
    /// The weight norms of a learning compensation.
    fn weight_norms(&self) -> Option<[f64; 3]>;
}

impl<L: LinkCompensation<2> + Send + Sync> Stepper for ImpedanceController<L, 2>
where
    L::Scratch: Send + Sync,
{
    fn step(
        &mut self,
        m: &Measurement<2>,
        r: &Reference<2>,
        dt: f64,
    ) -> Result<Vector2<f64>, ControlError> {
        ImpedanceController::step(self, m, r, dt)
    }

    fn initial_actuator_position(
        &self,
        m: &Measurement<2>,
        r: &Reference<2>,
        dt: f64,
    ) -> Result<Option<Vector2<f64>>, ControlError> {
        ImpedanceController::initial_actuator_position(self, m, r, dt)
    }

    fn diagnostics(&self) -> &Diagnostics<2> {
        ImpedanceController::diagnostics(self)
    }

    fn weight_norms(&self) -> Option<[f64; 3]> {
        self.compensation().learning().map(|l| l.weight_norms())
    }
}

/// The controller of `spec` on `arm` (the model compensation's model, and the joint-space
/// network's kinematics, on the elbow branch `branch`).
fn build(
    spec: &ControllerSpec,
    arm: PlanarTwoLink,
    branch: Elbow,
) -> Result<Box<dyn Stepper>, ControlError> {
    let law = spec.law::<2>()?;
    let kinematics = TaskSpace::new(arm, branch);
    Ok(match spec.compensation {
        Compensation::Model => Box::new(ImpedanceController::new(
            law,
            ModelCompensation::new(kinematics),
        )),
        Compensation::Network => {
            let network = spec.network::<2, 9>()?;
            match spec.nn.coordinates {
                NnCoordinates::Law => Box::new(ImpedanceController::new(law, network)),
                NnCoordinates::Joint => Box::new(ImpedanceController::new(
                    law,
                    JointSpace::<_, NnCompensation<2, 9>, 2>::new(kinematics, network),
                )),
            }
        }
        _ => return Err(ControlError::config("compensation", "not supported")),
    })
}

/// The plant kind named `name`.
fn plant_kind(name: &str) -> PyResult<PlantKind> {
    match name {
        "task-sea" => Ok(PlantKind::TaskSea),
        "rigid" => Ok(PlantKind::Rigid),
        "joint-sea" => Ok(PlantKind::JointSea),
        _ => Err(Error::new_err(format!(
            "plant `{name}`: expected \"task-sea\", \"rigid\" or \"joint-sea\""
        ))),
    }
}

/// An impedance controller on the two-link arm, from the TOML of `impedance_ctrl::ControllerSpec`
/// (`compensation`, `[controller]`, `[nn]`), stepped on joint-space states.
#[pyclass(module = "sea_impedance")]
pub struct Controller {
    inner: Box<dyn Stepper>,
    sensors: MeasurementModel<PlanarTwoLink>,
}

impl Controller {
    /// The measurement of `state` (rows `q`, `q̇`, and for an SEA plant `ϑ`, `ϑ̇`) with the
    /// end-effector force `force`.
    fn measurement(&self, state: &ArrayArg<'_>, force: &ArrayArg<'_>) -> PyResult<Measurement<2>> {
        let force = vector::<2>("force", force)?;
        Ok(match self.sensors.kind() {
            PlantKind::Rigid => {
                let s: Matrix2<f64> = matrix("state", &[2, 2], state)?;
                self.sensors
                    .measure_with(&row(&s, 0), &row(&s, 1), None, |_, _| force)
            }
            _ => {
                let s: Matrix4x2<f64> = matrix("state", &[4, 2], state)?;
                let actuator = Some((row(&s, 2), row(&s, 3)));
                self.sensors
                    .measure_with(&row(&s, 0), &row(&s, 1), actuator, |_, _| force)
            }
        })
    }
}

/// Row `i` of `m` as a vector.
fn row<const R: usize>(m: &nalgebra::SMatrix<f64, R, 2>, i: usize) -> Vector2<f64> {
    m.row(i).transpose()
}

/// The reference in `reference` (rows `x_d`, `ẋ_d`, `ẍ_d`).
fn reference(reference: &ArrayArg<'_>) -> PyResult<Reference<2>> {
    let r: Matrix3x2<f64> = matrix("reference", &[3, 2], reference)?;
    Ok(Reference {
        x: row(&r, 0),
        x_dot: row(&r, 1),
        x_ddot: row(&r, 2),
    })
}

#[pymethods]
impl Controller {
    /// The controller of `spec` (TOML text, a dict of the same tables, or `None` for the
    /// default: the NN law, consistent form, on the paper's SEA) driving `arm` (the paper's
    /// by default) as `plant`: `"task-sea"` (the paper's task-level SEA), `"rigid"` or
    /// `"joint-sea"` (one SEA per joint). `elbow` is the branch the task-space model and a
    /// joint-space network invert the kinematics on.
    #[new]
    #[pyo3(signature = (spec = None, *, plant = "task-sea", arm = None, elbow = "positive"))]
    fn new(
        spec: Option<&Bound<'_, PyAny>>,
        plant: &str,
        arm: Option<Arm>,
        elbow: &str,
    ) -> PyResult<Self> {
        let spec: ControllerSpec = parse(spec)?;
        let arm = arm.map_or_else(PlanarTwoLink::paper, |a| a.arm);
        Ok(Self {
            inner: build(&spec, arm, self::elbow(elbow)?).map_err(to_py)?,
            sensors: MeasurementModel::new(arm, plant_kind(plant)?),
        })
    }

    /// One control step: the joint-space `state` (shape (4, 2): rows `q`, `q̇`, `ϑ`, `ϑ̇`;
    /// (2, 2) for a rigid plant), the end-effector `force` (2,), the `reference` (3, 2):
    /// rows `x_d`, `ẋ_d`, `ẍ_d`) and the sample time `dt` → the command (2,), written into
    /// `out` when given (a writeable float64 array of shape (2,), checked before the step,
    /// returned). On error the controller is unchanged.
    #[pyo3(signature = (state, force, reference, dt, *, out = None))]
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        state: ArrayArg<'py>,
        force: ArrayArg<'py>,
        reference: ArrayArg<'py>,
        dt: f64,
        out: Option<Bound<'py, PyArray1<f64>>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = self.measurement(&state, &force)?;
        let r = self::reference(&reference)?;
        if let Some(out) = &out {
            check_out::<2>(out)?;
        }
        let tau = self.inner.step(&m, &r, dt).map_err(to_py)?;
        write_vector(py, &tau, out)
    }

    /// Where an SEA's actuators should start so that the actuator error is zero at the first
    /// step (the virtual control at this sample), shape (2,); `None` for a rigid law. The
    /// arguments as for `step` (the state's `ϑ`, `ϑ̇` are not read). Changes nothing.
    fn initial_actuator_position<'py>(
        &self,
        py: Python<'py>,
        state: ArrayArg<'py>,
        force: ArrayArg<'py>,
        reference: ArrayArg<'py>,
        dt: f64,
    ) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        let m = self.measurement(&state, &force)?;
        let r = self::reference(&reference)?;
        self.inner
            .initial_actuator_position(&m, &r, dt)
            .map_err(to_py)?
            .map(|p| write_vector(py, &p, None))
            .transpose()
    }

    /// The signals of the last successful step, as a dict: `e`, `e_dot`, `z`,
    /// `impedance_residual`, `eta`, `theta_d`, `theta_d_raw`, `theta_tilde`,
    /// `command_unsaturated` (arrays (2,)), `lyapunov` (float or None), `saturated`,
    /// `slew_limited` (bool) and `weight_norms` (the NN weight blocks' norms `[M, C, G]`, or
    /// None for a model compensation).
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = self.inner.diagnostics();
        let out = PyDict::new(py);
        let vectors: [(&str, &SVector<f64, 2>); 9] = [
            ("e", &d.e),
            ("e_dot", &d.e_dot),
            ("z", &d.z),
            ("impedance_residual", &d.impedance_residual),
            ("eta", &d.eta),
            ("theta_d", &d.theta_d),
            ("theta_d_raw", &d.theta_d_raw),
            ("theta_tilde", &d.theta_tilde),
            ("command_unsaturated", &d.command_unsaturated),
        ];
        for (name, v) in vectors {
            out.set_item(name, write_vector(py, v, None)?)?;
        }
        out.set_item("lyapunov", d.lyapunov)?;
        out.set_item("saturated", d.saturated)?;
        out.set_item("slew_limited", d.slew_limited)?;
        out.set_item("weight_norms", self.inner.weight_norms().map(Vec::from))?;
        Ok(out)
    }

    /// Runs `step` `repeat` times in Rust on the same arguments (the controller's state moves
    /// on as in `repeat` real steps) and returns the mean wall time of one `step` of the Rust
    /// controller, in seconds: the cost of the law without Python around it.
    #[pyo3(signature = (state, force, reference, dt, repeat))]
    fn time_step(
        &mut self,
        py: Python<'_>,
        state: ArrayArg<'_>,
        force: ArrayArg<'_>,
        reference: ArrayArg<'_>,
        dt: f64,
        repeat: usize,
    ) -> PyResult<f64> {
        let m = self.measurement(&state, &force)?;
        let r = self::reference(&reference)?;
        let inner = &mut self.inner;
        let elapsed = py.detach(|| {
            let start = Instant::now();
            for _ in 0..repeat {
                inner.step(std::hint::black_box(&m), &r, dt)?;
            }
            Ok::<_, ControlError>(start.elapsed())
        });
        Ok(elapsed.map_err(to_py)?.as_secs_f64() / repeat.max(1) as f64)
    }
}
