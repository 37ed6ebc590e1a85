//! Plant state vectors and the little algebra an ODE integrator needs of them.

use nalgebra::SVector;

/// What an explicit integrator needs of a state: `y + h·f` and component-wise access.
pub trait OdeState: Copy {
    /// `self + h · d`.
    fn add_scaled(&self, h: f64, d: &Self) -> Self;

    /// All components, in the documented layout order, one after another.
    fn components(&self) -> impl Iterator<Item = f64> + '_;

    /// Whether every component is finite.
    fn is_finite(&self) -> bool {
        self.components().all(f64::is_finite)
    }
}

/// State of an arm with an SEA (the paper plant and the joint-SEA plant).
///
/// Layout of [`OdeState::components`]: `q (N), q̇ (N), ϑ (N), ϑ̇ (N)`, where `q` are the arm's
/// joint angles and `ϑ` the actuator coordinates (a task-space point for the paper plant, the
/// motor angles for the joint-SEA plant).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SeaState<const N: usize> {
    /// Joint angles `q` (rad).
    pub q: SVector<f64, N>,
    /// Joint rates `q̇` (rad/s).
    pub q_dot: SVector<f64, N>,
    /// Actuator coordinates `ϑ`.
    pub theta: SVector<f64, N>,
    /// Actuator rates `ϑ̇`.
    pub theta_dot: SVector<f64, N>,
}

/// State of a rigid-actuator arm. Layout: `q (N), q̇ (N)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidState<const N: usize> {
    /// Joint angles `q` (rad).
    pub q: SVector<f64, N>,
    /// Joint rates `q̇` (rad/s).
    pub q_dot: SVector<f64, N>,
}

impl<const N: usize> OdeState for SeaState<N> {
    fn add_scaled(&self, h: f64, d: &Self) -> Self {
        Self {
            q: self.q + d.q * h,
            q_dot: self.q_dot + d.q_dot * h,
            theta: self.theta + d.theta * h,
            theta_dot: self.theta_dot + d.theta_dot * h,
        }
    }

    fn components(&self) -> impl Iterator<Item = f64> + '_ {
        [&self.q, &self.q_dot, &self.theta, &self.theta_dot]
            .into_iter()
            .flat_map(|v| v.iter().copied())
    }
}

impl<const N: usize> OdeState for RigidState<N> {
    fn add_scaled(&self, h: f64, d: &Self) -> Self {
        Self {
            q: self.q + d.q * h,
            q_dot: self.q_dot + d.q_dot * h,
        }
    }

    fn components(&self) -> impl Iterator<Item = f64> + '_ {
        self.q.iter().chain(self.q_dot.iter()).copied()
    }
}
