//! What goes into a control step and what comes out besides the command.

use nalgebra::{SMatrix, SVector};

/// The actuator state of an SEA-driven robot: `ϑ`, `ϑ̇`, and where the SEAs act.
///
/// Two kinds of SEA are served ([`docs/math.md`](crate::math) §1):
///
/// - `transmission: None`: the paper's task-level SEA, `M_p ϑ̈ + K_p(ϑ − x) = τ` with `ϑ` a
///   point in the law's (task) coordinates, joined by the spring to the measured position `x`
///   ([`Measurement::x`]);
/// - `transmission: Some(t)`: one SEA per joint, `M_p ϑ̈ + K_p(ϑ − q_j) = τ` with `ϑ` the motor
///   angles, `q_j = t.link_position` the joint angles and `J = t.jacobian`; the springs drive the
///   arm with joint torques `K_p(ϑ − q_j)`, and a task force `f` is realised by the joint
///   torques `Jᵀ f`. `ϑ`, `ϑ̇`, `K_p`, `M_p` and the command are then in joint coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorState<const N: usize> {
    /// Actuator coordinates `ϑ`.
    pub theta: SVector<f64, N>,
    /// Actuator rates `ϑ̇`.
    pub theta_dot: SVector<f64, N>,
    /// How the actuators couple to the link; `None` for the paper's task-level SEA.
    pub transmission: Option<Transmission<N>>,
}

/// The link as an SEA acting in joint coordinates sees it: the joint angles and the Jacobian.
///
/// With `ẋ = J q̇_j`, a task force `f` at the end effector is statically equivalent to the joint
/// torques `Jᵀ f`: the consistent law asks the springs for `Jᵀ u_x` ([`docs/math.md`](crate::math) §3.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Transmission<const N: usize> {
    /// The link position in actuator coordinates: the joint angles `q_j` (rad).
    pub link_position: SVector<f64, N>,
    /// The Jacobian `J(q_j)` of the task coordinates (`ẋ = J q̇_j`).
    pub jacobian: SMatrix<f64, N, N>,
}

impl<const N: usize> Measurement<N> {
    /// The SEA's transmission, when its actuators act in joint coordinates.
    pub fn transmission(&self) -> Option<&Transmission<N>> {
        self.actuator.as_ref()?.transmission.as_ref()
    }

    /// Where the SEA's spring meets the link, in actuator coordinates: the joint angles `q_j`
    /// with a transmission, else the task position `x` (the task-level SEA).
    pub fn sea_link_position(&self) -> SVector<f64, N> {
        self.transmission().map_or(self.x, |t| t.link_position)
    }

    /// The actuator-side force that realises the task force `f` on the link: `Jᵀ f` with a
    /// transmission, else `f` itself (exactly; not multiplied by `I`).
    pub fn sea_actuator_force(&self, f: &SVector<f64, N>) -> SVector<f64, N> {
        self.transmission()
            .map_or(*f, |t| t.jacobian.transpose() * f)
    }
}

/// One sample of what the robot measures, in the law's task coordinates (build it from a
/// joint-space state with [`crate::MeasurementModel`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement<const N: usize> {
    /// Task position `x` (the end-effector position in the paper).
    pub x: SVector<f64, N>,
    /// Task velocity `ẋ`.
    pub x_dot: SVector<f64, N>,
    /// The SEA state (with its transmission, for SEAs acting in joint coordinates); `None`
    /// for a rigid robot.
    pub actuator: Option<ActuatorState<N>>,
    /// Interaction force `τ_f` the robot exerts on the environment.
    pub force: SVector<f64, N>,
}

/// The desired motion at one sample, in the task coordinates of [`Measurement::x`]: the
/// position `x_d` (`q_d` in [`docs/math.md`](crate::math)), its velocity and acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reference<const N: usize> {
    /// Desired position `x_d`.
    pub x: SVector<f64, N>,
    /// Desired velocity `ẋ_d`.
    pub x_dot: SVector<f64, N>,
    /// Desired acceleration `ẍ_d`.
    pub x_ddot: SVector<f64, N>,
}

/// Internal signals of the last step, readable without allocation ([`docs/math.md`](crate::math) §2).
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
    /// Actuator filtered error `η = ϑ̃̇ + β_ϑ ϑ̃` (zero for a rigid robot). This and the other
    /// actuator signals below are in actuator coordinates: joint space for SEAs with a
    /// [`Transmission`].
    pub eta: SVector<f64, N>,
    /// Filtered virtual control `ϑ_d` (zero for a rigid robot).
    pub theta_d: SVector<f64, N>,
    /// Raw virtual control before the command filter.
    pub theta_d_raw: SVector<f64, N>,
    /// Actuator error `ϑ̃ = ϑ − ϑ_d`.
    pub theta_tilde: SVector<f64, N>,
    /// The law's Lyapunov function, where the law knows the link inertia (model-based laws).
    pub lyapunov: Option<f64>,
    /// Frobenius norms of the weight blocks `[M̂, Ĉ, Ĝ]` after the step, for a learning
    /// compensation and only when asked for
    /// ([`crate::ImpedanceController::record_weight_norms`]; on demand at any time:
    /// [`crate::Learning::weight_norms`]).
    pub weight_norms: Option<[f64; 3]>,
    /// The command before the output limits (rate and level).
    pub command_unsaturated: SVector<f64, N>,
    /// Whether the level limit (`output_limit`) clipped the command.
    pub saturated: bool,
    /// Whether the rate limit (`output_slew_limit`) held the command back.
    pub slew_limited: bool,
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
            slew_limited: false,
        }
    }
}

/// `true` when every entry is finite.
pub(crate) fn finite<const R: usize, const C: usize>(v: &SMatrix<f64, R, C>) -> bool {
    v.iter().all(|x| x.is_finite())
}
