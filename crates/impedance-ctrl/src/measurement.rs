//! The measurement model: from a joint-space state (joint angles `q`, rates `q̇`, and the
//! actuators' `ϑ`, `ϑ̇` if any) and the measured force to the task-space [`Measurement`] the
//! laws take: `x = f(q)`, `ẋ = J(q) q̇` ([`docs/math.md`](crate::math) §1).

use nalgebra::SVector;
use sea_dynamics::{Kinematics, RigidState, SeaState};

use crate::signals::{ActuatorState, Measurement, Transmission};

/// What drives the arm, as far as the measurement is concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PlantKind {
    /// The paper's task-level SEA: `ϑ` is a point in task coordinates, joined by the spring
    /// to `x` (no transmission).
    TaskSea,
    /// A rigid actuator: no actuator state.
    Rigid,
    /// One SEA per joint: `ϑ` are motor angles, the measurement carries the joint angles and
    /// `J(q)` as its [`Transmission`].
    JointSea,
}

impl PlantKind {
    /// The measurement of `arm` at joint angles `q`, rates `q_dot` and actuator state
    /// `(ϑ, ϑ̇)` (ignored for a rigid plant), with the force `force(x, ẋ)` at the end effector
    /// (a sensor reading, or a contact model of the task state): `x = f(q)`, `ẋ = J(q) q̇`,
    /// and for one SEA per joint the transmission `(q, J(q))`.
    pub fn measure<K: Kinematics<N>, const N: usize>(
        self,
        arm: &K,
        q: &SVector<f64, N>,
        q_dot: &SVector<f64, N>,
        actuator: Option<(SVector<f64, N>, SVector<f64, N>)>,
        force: impl FnOnce(&SVector<f64, N>, &SVector<f64, N>) -> SVector<f64, N>,
    ) -> Measurement<N> {
        let x = arm.forward(q);
        let jacobian = arm.jacobian(q);
        let x_dot = jacobian * q_dot;
        let transmission = match self {
            PlantKind::JointSea => Some(Transmission {
                link_position: *q,
                jacobian,
            }),
            PlantKind::TaskSea | PlantKind::Rigid => None,
        };
        let actuator = match self {
            PlantKind::Rigid => None,
            PlantKind::TaskSea | PlantKind::JointSea => {
                actuator.map(|(theta, theta_dot)| ActuatorState {
                    theta,
                    theta_dot,
                    transmission,
                })
            }
        };
        Measurement {
            force: force(&x, &x_dot),
            x,
            x_dot,
            actuator,
        }
    }
}

/// Turns joint-space states of an arm with kinematics `A` into [`Measurement`]s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurementModel<A> {
    arm: A,
    kind: PlantKind,
}

impl<A> MeasurementModel<A> {
    /// The model of `arm` driven as `kind`.
    pub fn new(arm: A, kind: PlantKind) -> Self {
        Self { arm, kind }
    }

    /// The paper's plant: a task-level SEA.
    pub fn task_sea(arm: A) -> Self {
        Self::new(arm, PlantKind::TaskSea)
    }

    /// A rigid arm.
    pub fn rigid(arm: A) -> Self {
        Self::new(arm, PlantKind::Rigid)
    }

    /// One SEA per joint.
    pub fn joint_sea(arm: A) -> Self {
        Self::new(arm, PlantKind::JointSea)
    }

    /// The arm.
    pub fn arm(&self) -> &A {
        &self.arm
    }

    /// The plant kind.
    pub fn kind(&self) -> PlantKind {
        self.kind
    }

    /// The measurement at joint angles `q`, rates `q_dot` and actuator state `(ϑ, ϑ̇)`
    /// ([`PlantKind::measure`]).
    pub fn measure_with<const N: usize>(
        &self,
        q: &SVector<f64, N>,
        q_dot: &SVector<f64, N>,
        actuator: Option<(SVector<f64, N>, SVector<f64, N>)>,
        force: impl FnOnce(&SVector<f64, N>, &SVector<f64, N>) -> SVector<f64, N>,
    ) -> Measurement<N>
    where
        A: Kinematics<N>,
    {
        self.kind.measure(&self.arm, q, q_dot, actuator, force)
    }

    /// The measurement of an SEA-driven arm's state with the measured `force`.
    pub fn sea<const N: usize>(&self, state: &SeaState<N>, force: SVector<f64, N>) -> Measurement<N>
    where
        A: Kinematics<N>,
    {
        self.measure_with(
            &state.q,
            &state.q_dot,
            Some((state.theta, state.theta_dot)),
            |_, _| force,
        )
    }

    /// The measurement of a rigid arm's state with the measured `force`.
    pub fn rigid_state<const N: usize>(
        &self,
        state: &RigidState<N>,
        force: SVector<f64, N>,
    ) -> Measurement<N>
    where
        A: Kinematics<N>,
    {
        self.measure_with(&state.q, &state.q_dot, None, |_, _| force)
    }
}
