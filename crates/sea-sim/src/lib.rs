//! Simulation of SEA-driven robots: ODE integrators, open-loop runs of a plant under a held
//! command history, the sampled closed loop ([`closed_loop`]), the paper's wall-collision
//! scenario and its variants ([`scenario`]), run metrics, traces and figures.
//!
//! ```
//! use sea_dynamics::{FreeSpace, PlanarTwoLink, RigidPlant, RigidState};
//! use sea_sim::integrate::Rk4;
//! use sea_sim::command::{CommandHistory, CommandRow};
//! use sea_sim::open_loop::{Solver, simulate};
//! use nalgebra::Vector2;
//!
//! let plant = RigidPlant { arm: PlanarTwoLink::paper(), env: FreeSpace };
//! let y0 = RigidState { q: Vector2::new(-0.5, 1.0), q_dot: Vector2::zeros() };
//! let history = CommandHistory::new(vec![
//!     CommandRow { t: 0.0, u: Vector2::zeros() },
//!     CommandRow { t: 0.5, u: Vector2::zeros() },
//! ])
//! .unwrap();
//! let run = simulate(&plant, &y0, &history, &Solver::Rk4(Rk4::new(1e-3).unwrap()), None).unwrap();
//! assert_eq!(run.samples.len(), 2);
//! assert_eq!(run.samples[1].t, 0.5);
//! ```

pub mod closed_loop;
pub mod command;
pub mod csv_io;
pub mod integrate;
pub mod limits;
pub mod metrics;
pub mod open_loop;
pub mod output;
pub mod plot;
pub mod preflight;
pub mod provenance;
pub mod reference;
pub mod rig;
pub mod scenario;
pub mod sweep;
pub mod trace;
