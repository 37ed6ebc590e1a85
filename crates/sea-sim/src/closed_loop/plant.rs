//! The plant side of the loop: what a plant offers its sensors ([`PlantSignals`]), and the one
//! place where those signals, exact or measured, become the controller's [`Measurement`].

use impedance_ctrl::{Measurement, PlantKind};
use nalgebra::SVector;
use sea_dynamics::{
    Environment, FreeSpace, JointSeaPlant, Kinematics, LinkDynamics, PaperPlant, Plant, RigidPlant,
    RigidState, SeaState, Wall,
};

/// An environment whose contact onset a guard function marks (for event location).
pub trait ContactGuard<const N: usize>: Environment<N> {
    /// A function of the end-effector position that changes sign at contact onset.
    fn guard(&self, x: &SVector<f64, N>) -> f64;
}

impl<const N: usize> ContactGuard<N> for Wall<N> {
    /// The penetration depth `n·x − d`.
    fn guard(&self, x: &SVector<f64, N>) -> f64 {
        self.penetration(x)
    }
}

impl<const N: usize> ContactGuard<N> for FreeSpace {
    /// Constant −1: never any contact.
    fn guard(&self, _x: &SVector<f64, N>) -> f64 {
        -1.0
    }
}

/// The actuator's coordinates and rates `ϑ, ϑ̇` (task-level metres for the paper's SEA, joint
/// radians for one SEA per joint).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorSignals<const N: usize> {
    /// `ϑ`.
    pub theta: SVector<f64, N>,
    /// `ϑ̇`.
    pub theta_dot: SVector<f64, N>,
}

/// What a plant's sensors see at one instant: the joint angles and rates (link-side encoders),
/// the actuator state (motor-side encoders; `None` without SEA) and the interaction force
/// `τ_f` at the end effector (the force sensor).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantSignals<const N: usize> {
    /// Joint angles `q_j` (rad).
    pub joints: SVector<f64, N>,
    /// Joint rates `q̇_j` (rad/s).
    pub joint_rates: SVector<f64, N>,
    /// The actuator state, for an SEA plant.
    pub actuator: Option<ActuatorSignals<N>>,
    /// Interaction force `τ_f` (N).
    pub force: SVector<f64, N>,
}

/// A plant the closed loop can drive with a task-space controller.
pub trait LoopPlant<const N: usize>: Plant<N> {
    /// The exact signals at `y`: joint state, actuator state, and `τ_f` of the environment at
    /// the end effector's `x = f(q_j)`, `ẋ = J(q_j) q̇_j`.
    fn signals(&self, y: &Self::State) -> PlantSignals<N>;

    /// The controller's measurement from `s` (exact or as sensed): `x = f(q_j)` and
    /// `ẋ = J(q_j) q̇_j` of the given joint angles and rates (the task-space position is the
    /// forward kinematics of the joint angles it is handed), the force and the actuator state
    /// as given, with the joint angles and `J(q_j)` as its
    /// [`Transmission`](impedance_ctrl::Transmission) where the SEAs act on the joints.
    fn measurement(&self, s: &PlantSignals<N>) -> Measurement<N>;

    /// The exact measurement at `y`.
    fn measure(&self, y: &Self::State) -> Measurement<N> {
        self.measurement(&self.signals(y))
    }

    /// The plant input that realises the controller's command `τ` at state `y` (a task force
    /// for the rigid arm's laws, the actuator command itself for the SEA plants).
    fn input(&self, y: &Self::State, command: &SVector<f64, N>) -> SVector<f64, N>;

    /// The state at rest at joint angles `q`, the actuator (if any) at `actuator`, or with its
    /// spring relaxed when `None`.
    fn at_rest(&self, q: &SVector<f64, N>, actuator: Option<SVector<f64, N>>) -> Self::State;

    /// The contact guard at `y` (sign change = contact onset).
    fn guard(&self, y: &Self::State) -> f64;
}

/// The exact signals of `arm` against `env` at the joint state `(q, q̇)`.
fn arm_signals<A: Kinematics<N>, E: Environment<N>, const N: usize>(
    arm: &A,
    env: &E,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    actuator: Option<ActuatorSignals<N>>,
) -> PlantSignals<N> {
    let x = arm.forward(q);
    let xd = arm.jacobian(q) * qd;
    PlantSignals {
        joints: *q,
        joint_rates: *qd,
        actuator,
        force: env.contact(&x, &xd).force,
    }
}

/// The measurement of `arm` driven as `kind` from `s` ([`PlantKind::measure`]).
fn arm_measurement<A: Kinematics<N>, const N: usize>(
    arm: &A,
    kind: PlantKind,
    s: &PlantSignals<N>,
) -> Measurement<N> {
    let actuator = s.actuator.map(|a| (a.theta, a.theta_dot));
    kind.measure(arm, &s.joints, &s.joint_rates, actuator, |_, _| s.force)
}

/// The SEA state's actuator part.
fn sea_actuator<const N: usize>(y: &SeaState<N>) -> Option<ActuatorSignals<N>> {
    Some(ActuatorSignals {
        theta: y.theta,
        theta_dot: y.theta_dot,
    })
}

/// The paper plant: the command is the task-level actuator force itself.
impl<A, E, const N: usize> LoopPlant<N> for PaperPlant<A, E, N>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: ContactGuard<N>,
{
    fn signals(&self, y: &SeaState<N>) -> PlantSignals<N> {
        arm_signals(&self.arm, &self.env, &y.q, &y.q_dot, sea_actuator(y))
    }

    fn measurement(&self, s: &PlantSignals<N>) -> Measurement<N> {
        arm_measurement(&self.arm, PlantKind::TaskSea, s)
    }

    fn input(&self, _y: &SeaState<N>, command: &SVector<f64, N>) -> SVector<f64, N> {
        *command
    }

    fn at_rest(&self, q: &SVector<f64, N>, actuator: Option<SVector<f64, N>>) -> SeaState<N> {
        SeaState {
            q: *q,
            q_dot: SVector::zeros(),
            theta: actuator.unwrap_or_else(|| self.arm.forward(q)),
            theta_dot: SVector::zeros(),
        }
    }

    fn guard(&self, y: &SeaState<N>) -> f64 {
        self.env.guard(&self.arm.forward(&y.q))
    }
}

/// The joint-SEA plant: one SEA per joint; the command is the motor torque itself, and the
/// measurement carries the joint angles and `J(q)` so that the consistent law asks the springs
/// for `Jᵀ u_x` (`docs/math.md` §3.2).
impl<A, E, const N: usize> LoopPlant<N> for JointSeaPlant<A, E, N>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: ContactGuard<N>,
{
    fn signals(&self, y: &SeaState<N>) -> PlantSignals<N> {
        arm_signals(&self.arm, &self.env, &y.q, &y.q_dot, sea_actuator(y))
    }

    fn measurement(&self, s: &PlantSignals<N>) -> Measurement<N> {
        arm_measurement(&self.arm, PlantKind::JointSea, s)
    }

    fn input(&self, _y: &SeaState<N>, command: &SVector<f64, N>) -> SVector<f64, N> {
        *command
    }

    /// At rest; the motors at `actuator`, or at the joint angles (springs relaxed).
    fn at_rest(&self, q: &SVector<f64, N>, actuator: Option<SVector<f64, N>>) -> SeaState<N> {
        SeaState {
            q: *q,
            q_dot: SVector::zeros(),
            theta: actuator.unwrap_or(*q),
            theta_dot: SVector::zeros(),
        }
    }

    fn guard(&self, y: &SeaState<N>) -> f64 {
        self.env.guard(&self.arm.forward(&y.q))
    }
}

/// The rigid arm: a task-space command `τ` acts through the joint torques `Jᵀ τ`.
impl<A, E, const N: usize> LoopPlant<N> for RigidPlant<A, E>
where
    A: LinkDynamics<N> + Kinematics<N>,
    E: ContactGuard<N>,
{
    fn signals(&self, y: &RigidState<N>) -> PlantSignals<N> {
        arm_signals(&self.arm, &self.env, &y.q, &y.q_dot, None)
    }

    fn measurement(&self, s: &PlantSignals<N>) -> Measurement<N> {
        arm_measurement(&self.arm, PlantKind::Rigid, s)
    }

    fn input(&self, y: &RigidState<N>, command: &SVector<f64, N>) -> SVector<f64, N> {
        self.arm.jacobian(&y.q).transpose() * command
    }

    fn at_rest(&self, q: &SVector<f64, N>, _actuator: Option<SVector<f64, N>>) -> RigidState<N> {
        RigidState {
            q: *q,
            q_dot: SVector::zeros(),
        }
    }

    fn guard(&self, y: &RigidState<N>) -> f64 {
        self.env.guard(&self.arm.forward(&y.q))
    }
}
