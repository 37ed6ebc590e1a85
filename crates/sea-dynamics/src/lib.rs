//! Models of SEA-driven robots for impedance control: link dynamics in joint and task space,
//! the series elastic actuator, the rigid actuator, and the contact environment.
//!
//! The crate holds models only: no controller, no integrator. Its plants give right-hand sides
//! `ẏ = f(y, u)` that a simulator integrates (`sea-sim`), and its traits
//! ([`LinkDynamics`], [`Kinematics`], [`InverseKinematics`]) let the model-based laws of
//! `impedance-ctrl` run on any robot that implements them.
//!
//! ```
//! use sea_dynamics::{LinkDynamics, PlanarTwoLink, TaskSpace, Elbow, Kinematics};
//! use nalgebra::Vector2;
//!
//! let arm = PlanarTwoLink::paper();
//! let task = TaskSpace::new(arm, Elbow::Positive);
//! let q = sea_dynamics::InverseKinematics::inverse(&arm, &Vector2::new(0.85, 0.1), Elbow::Positive).unwrap();
//! let x = arm.forward(&q);
//! assert!((x - Vector2::new(0.85, 0.1)).norm() < 1e-12);
//! let terms = task.dynamics(&x, &Vector2::zeros()).unwrap();
//! assert!(terms.inertia.cholesky().is_some());
//! ```
//!
//! # Features
//!
//! | feature | default | what it gives |
//! |---|---|---|
//! | `std` | yes | std's `f64` functions; implies `alloc` |
//! | `alloc` | with `std` | [`urdf`] and [`mjcf`], the two items that allocate (a `String`) |
//! | `libm` | no | the `f64` functions from the `libm` crate when `std` is off: the crate is then `#![no_std]` |
//! | `libm-force` | no | `libm`'s functions even with `std`, so that a std build gives the `no_std` build's numbers bit for bit |
//! | `serde` | no | `Serialize`/`Deserialize` for the parameter types, validated on loading |
//!
//! Without std, depend on it with `default-features = false, features = ["libm"]` (add
//! `"alloc"` for the URDF and MJCF exports, `"serde"` for configuration files). Every model,
//! plant and trait is then available, and nothing but [`urdf`] and [`mjcf`] allocates.

#![cfg_attr(not(feature = "std"), no_std)]
// No panic on the library's own account (clippy's restriction lints; the paper's constant
// constructors say why their `expect` holds).
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::unreachable,
        clippy::indexing_slicing
    )
)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "sea-dynamics needs its `std` feature (the default) or, without std, its `libm` feature"
);

#[cfg(feature = "alloc")]
extern crate alloc;

mod actuator;
mod contact;
mod dynamics;
mod error;
mod kinematics;
mod linalg;
pub mod math;
#[cfg(feature = "alloc")]
pub mod mjcf;
mod plant;
mod state;
mod task_space;
mod two_link;
#[cfg(feature = "alloc")]
pub mod urdf;

pub use actuator::{Sea, SeaParams};
pub use contact::{Contact, Environment, FreeSpace, Wall, WallParams};
pub use dynamics::{DynamicsTerms, LinkDynamics};
pub use error::ModelError;
pub use kinematics::{InverseKinematics, Kinematics};
pub use plant::{JointSeaPlant, PaperPlant, Plant, RigidPlant};
pub use state::{OdeState, RigidState, SeaState};
pub use task_space::{DEFAULT_SINGULARITY_THRESHOLD, TaskSpace, TaskState};
pub use two_link::{Elbow, LinkInertial, MassDistribution, PlanarTwoLink, TwoLinkParams};
