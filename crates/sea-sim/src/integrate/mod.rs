//! ODE integrators over any [`sea_dynamics::OdeState`]: fixed-step classic RK4 ([`Rk4`],
//! [`rk4_step`]) and adaptive Dormand–Prince 5(4) with guard-event location ([`Dopri5`]).
//!
//! The right-hand side is any `FnMut(t, &S) -> Result<S, E>`; its error `E` passes through as
//! [`IntegrateError::Rhs`]. No heap allocation per step: states are `Copy` and stages live on
//! the stack.

mod control;
mod dopri5;
mod dp_tableau;
mod error;
mod event;
mod rk4;

pub use control::StepControl;
pub use dopri5::{Advance, Dopri5, Dopri5Run, MIN_RTOL, Stats};
pub use error::{ConfigError, IntegrateError};
pub use rk4::{Rk4, rk4_step, rk4_substeps};
