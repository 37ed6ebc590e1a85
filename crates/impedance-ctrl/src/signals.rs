//! What goes into a control step and what comes out besides the command.

use nalgebra::SVector;

/// The actuator state of an SEA-driven robot: `ϑ` and `ϑ̇`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorState<const N: usize> {
    /// Actuator coordinates `ϑ`.
    pub theta: SVector<f64, N>,
    /// Actuator rates `ϑ̇`.
    pub theta_dot: SVector<f64, N>,
}

/// One sample of what the robot measures, in the law's coordinates (task space in the paper).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize> {
    /// Link coordinates `q` (the end-effector position in the paper).
    pub q: SVector<f64, N>,
    /// Link rates `q̇`.
    pub qd: SVector<f64, N>,
    /// The SEA state; `None` for a rigid robot.
    pub actuator: Option<ActuatorState<N>>,
    /// Interaction force `τ_f` the robot exerts on the environment.
    pub force: SVector<f64, N>,
}

/// The desired motion at one sample: `q_d, q̇_d, q̈_d`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference<const N: usize> {
    /// Desired position `q_d`.
    pub q: SVector<f64, N>,
    /// Desired velocity `q̇_d`.
    pub qd: SVector<f64, N>,
    /// Desired acceleration `q̈_d`.
    pub qdd: SVector<f64, N>,
}

/// Internal signals of the last step, readable without allocation (`docs/math.md` §2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics<const N: usize> {
    /// Tracking error `e = q − q_d` against the reference the law tracks (during a soft start,
    /// the blended reference of [`crate::StartBlend`]; `q_d` itself after it).
    pub e: SVector<f64, N>,
    /// Its rate `ė`.
    pub e_dot: SVector<f64, N>,
    /// Link filtered error `z = q̇ − A`.
    pub z: SVector<f64, N>,
    /// Impedance residual `D_d ė + K_d e + τ_f = D_d z`.
    pub impedance_residual: SVector<f64, N>,
    /// Actuator filtered error `η = ϑ̃̇ + β_ϑ ϑ̃` (zero for a rigid robot).
    pub eta: SVector<f64, N>,
    /// Filtered virtual control `ϑ_d` (zero for a rigid robot).
    pub theta_d: SVector<f64, N>,
    /// Raw virtual control before the command filter.
    pub theta_d_raw: SVector<f64, N>,
    /// Actuator error `ϑ̃ = ϑ − ϑ_d`.
    pub theta_tilde: SVector<f64, N>,
    /// The law's Lyapunov function, where the law knows the link inertia (model-based laws).
    pub lyapunov: Option<f64>,
    /// Frobenius norms of the weight blocks `[M̂, Ĉ, Ĝ]` (NN laws).
    pub weight_norms: Option<[f64; 3]>,
    /// The command before output saturation.
    pub command_unsaturated: SVector<f64, N>,
    /// Whether saturation clipped the command.
    pub saturated: bool,
}

impl<const N: usize> Default for Diagnostics<N> {
    fn default() -> Self {
        let zero = SVector::zeros();
        Self {
            e: zero,
            e_dot: zero,
            z: zero,
            impedance_residual: zero,
            eta: zero,
            theta_d: zero,
            theta_d_raw: zero,
            theta_tilde: zero,
            lyapunov: None,
            weight_norms: None,
            command_unsaturated: zero,
            saturated: false,
        }
    }
}

/// `true` when every entry is finite.
pub(crate) fn finite<const N: usize>(v: &SVector<f64, N>) -> bool {
    v.iter().all(|x| x.is_finite())
}
