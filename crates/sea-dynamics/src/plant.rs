//! Right-hand sides of the three plants a simulator integrates. No integrator here.
//!
//! All three integrate the arm in joint coordinates (well-defined through singularities, unlike
//! the task-space form), with the contact force mapped through `Jᵀ`:
//!
//! | plant | link side | actuator side | input `u` |
//! |---|---|---|---|
//! | [`PaperPlant`] | `M q̈ + C q̇ + G = Jᵀ (K_p(ϑ − x) − τ_f)` | `M_p ϑ̈ + K_p(ϑ − x) = u` | task-space actuator force |
//! | [`JointSeaPlant`] | `M q̈ + C q̇ + G + Jᵀ τ_f = K_p(ϑ − q)` | `M_p ϑ̈ + K_p(ϑ − q) = u` | motor torques |
//! | [`RigidPlant`] | `M q̈ + C q̇ + G + Jᵀ τ_f = u` | — | joint torques |
//!
//! The paper plant is the paper's (1) read in task space ([`docs/math.md` §1][math]): with
//! `x = f(q)` and `J` invertible, its link side is exactly
//! `M_x ẍ + C_x ẋ + G_x + τ_f = K_p(ϑ − x)`.
//!
//! [math]: https://docs.rs/impedance-ctrl/latest/impedance_ctrl/math/index.html#1-the-plant

use nalgebra::SVector;

use crate::linalg::check_finite_vec;
use crate::state::{OdeState, RigidState, SeaState};
use crate::{Contact, Environment, Kinematics, LinkDynamics, ModelError, Sea};

/// A plant: its state derivative under a held input, and its total mechanical energy.
pub trait Plant<const N: usize> {
    /// The state vector.
    type State: OdeState;

    /// `ẏ = f(y, u)`.
    fn derivative(&self, y: &Self::State, u: &SVector<f64, N>) -> Result<Self::State, ModelError>;

    /// Kinetic + gravitational + spring (SEA and environment) energy; conserved when `u = 0`
    /// and nothing dissipates.
    fn energy(&self, y: &Self::State) -> Result<f64, ModelError>;

    /// The arm's joint angles and rates.
    fn joints(&self, y: &Self::State) -> (SVector<f64, N>, SVector<f64, N>);

    /// The end-effector contact at the state.
    fn contact(&self, y: &Self::State) -> Contact<N>;
}

/// Joint accelerations `q̈ = M⁻¹ (τ − C q̇ − G)` by Cholesky of the SPD inertia.
fn joint_acceleration<A: LinkDynamics<N>, const N: usize>(
    arm: &A,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Result<SVector<f64, N>, ModelError> {
    let t = arm.dynamics(q, q_dot)?;
    let chol = t
        .inertia
        .cholesky()
        .ok_or(ModelError::NotPositiveDefinite { field: "inertia" })?;
    Ok(chol.solve(&(tau - t.coriolis * q_dot - t.gravity)))
}

/// End-effector contact of `arm` at joint state `(q, q̇)` against `env`.
fn arm_contact<A: Kinematics<N>, E: Environment<N>, const N: usize>(
    arm: &A,
    env: &E,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
) -> Contact<N> {
    env.contact(&arm.forward(q), &(arm.jacobian(q) * q_dot))
}

/// Arm energy `½ q̇ᵀ M q̇ + U(q)` plus the environment's stored energy.
fn arm_energy<A: LinkDynamics<N> + Kinematics<N>, E: Environment<N>, const N: usize>(
    arm: &A,
    env: &E,
    q: &SVector<f64, N>,
    q_dot: &SVector<f64, N>,
) -> Result<f64, ModelError> {
    Ok(arm.kinetic_energy(q, q_dot)? + arm.potential_energy(q)? + env.energy(&arm.forward(q)))
}

fn check_input<const N: usize>(u: &SVector<f64, N>) -> Result<(), ModelError> {
    check_finite_vec("u", u)
}

/// The paper plant: a task-level SEA whose spring joins the actuator point `ϑ` to the end
/// effector `x` (the paper's (1) with `q` read as `x`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperPlant<A, E, const N: usize> {
    /// The arm.
    pub arm: A,
    /// The task-level SEA.
    pub sea: Sea<N>,
    /// What the end effector touches.
    pub env: E,
}

impl<A, E, const N: usize> Plant<N> for PaperPlant<A, E, N>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: Environment<N>,
{
    type State = SeaState<N>;

    fn derivative(&self, y: &SeaState<N>, u: &SVector<f64, N>) -> Result<SeaState<N>, ModelError> {
        check_input(u)?;
        let x = self.arm.forward(&y.q);
        let contact = arm_contact(&self.arm, &self.env, &y.q, &y.q_dot);
        let spring = self.sea.spring_force(&y.theta, &x);
        let tau = self.arm.jacobian(&y.q).transpose() * (spring - contact.force);
        Ok(SeaState {
            q: y.q_dot,
            q_dot: joint_acceleration(&self.arm, &y.q, &y.q_dot, &tau)?,
            theta: y.theta_dot,
            theta_dot: self.sea.acceleration(&y.theta, &x, u),
        })
    }

    fn energy(&self, y: &SeaState<N>) -> Result<f64, ModelError> {
        let x = self.arm.forward(&y.q);
        Ok(arm_energy(&self.arm, &self.env, &y.q, &y.q_dot)?
            + self.sea.energy(&y.theta, &y.theta_dot, &x))
    }

    fn joints(&self, y: &SeaState<N>) -> (SVector<f64, N>, SVector<f64, N>) {
        (y.q, y.q_dot)
    }

    fn contact(&self, y: &SeaState<N>) -> Contact<N> {
        arm_contact(&self.arm, &self.env, &y.q, &y.q_dot)
    }
}

/// One SEA per joint: motor angles `ϑ` drive the joints through springs `K_p(ϑ − q)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointSeaPlant<A, E, const N: usize> {
    /// The arm.
    pub arm: A,
    /// The joint SEAs (motor inertias and spring stiffnesses, joint space).
    pub sea: Sea<N>,
    /// What the end effector touches.
    pub env: E,
}

impl<A, E, const N: usize> Plant<N> for JointSeaPlant<A, E, N>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: Environment<N>,
{
    type State = SeaState<N>;

    fn derivative(&self, y: &SeaState<N>, u: &SVector<f64, N>) -> Result<SeaState<N>, ModelError> {
        check_input(u)?;
        let contact = arm_contact(&self.arm, &self.env, &y.q, &y.q_dot);
        let tau = self.sea.spring_force(&y.theta, &y.q)
            - self.arm.jacobian(&y.q).transpose() * contact.force;
        Ok(SeaState {
            q: y.q_dot,
            q_dot: joint_acceleration(&self.arm, &y.q, &y.q_dot, &tau)?,
            theta: y.theta_dot,
            theta_dot: self.sea.acceleration(&y.theta, &y.q, u),
        })
    }

    fn energy(&self, y: &SeaState<N>) -> Result<f64, ModelError> {
        Ok(arm_energy(&self.arm, &self.env, &y.q, &y.q_dot)?
            + self.sea.energy(&y.theta, &y.theta_dot, &y.q))
    }

    fn joints(&self, y: &SeaState<N>) -> (SVector<f64, N>, SVector<f64, N>) {
        (y.q, y.q_dot)
    }

    fn contact(&self, y: &SeaState<N>) -> Contact<N> {
        arm_contact(&self.arm, &self.env, &y.q, &y.q_dot)
    }
}

/// The rigid-actuator arm ("without SEA"): the command is the joint torque.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidPlant<A, E> {
    /// The arm.
    pub arm: A,
    /// What the end effector touches.
    pub env: E,
}

impl<A, E, const N: usize> Plant<N> for RigidPlant<A, E>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: Environment<N>,
{
    type State = RigidState<N>;

    fn derivative(
        &self,
        y: &RigidState<N>,
        u: &SVector<f64, N>,
    ) -> Result<RigidState<N>, ModelError> {
        check_input(u)?;
        let contact = arm_contact(&self.arm, &self.env, &y.q, &y.q_dot);
        let tau = u - self.arm.jacobian(&y.q).transpose() * contact.force;
        Ok(RigidState {
            q: y.q_dot,
            q_dot: joint_acceleration(&self.arm, &y.q, &y.q_dot, &tau)?,
        })
    }

    fn energy(&self, y: &RigidState<N>) -> Result<f64, ModelError> {
        arm_energy(&self.arm, &self.env, &y.q, &y.q_dot)
    }

    fn joints(&self, y: &RigidState<N>) -> (SVector<f64, N>, SVector<f64, N>) {
        (y.q, y.q_dot)
    }

    fn contact(&self, y: &RigidState<N>) -> Contact<N> {
        arm_contact(&self.arm, &self.env, &y.q, &y.q_dot)
    }
}
