//! Open-loop runs: a plant driven by a held command history, no controller.
//!
//! The plant starts at the history's first row time in the given state; each row's command is
//! held (zero-order hold) until the next row's time, and the last row's until the end time.
//! The run is sampled at every row time up to the end and at the end itself.

use sea_dynamics::{ModelError, Plant};
use thiserror::Error;

use crate::command::CommandHistory;
use crate::integrate::{Advance, Dopri5, IntegrateError, Rk4, Stats};

/// A guard `g(t, y)` whose sign changes mark events (e.g. the wall penetration of the end
/// effector, `Wall::penetration(arm.forward(q))`).
pub type Guard<'g, S> = &'g dyn Fn(f64, &S) -> f64;

/// How to integrate an open-loop run.
#[derive(Clone, Copy)]
pub enum Solver<'g, S> {
    /// Fixed-step RK4, substeps no longer than `dt` inside each command interval.
    Rk4(Rk4),
    /// Adaptive Dormand–Prince 5(4); with a guard, each sign change of the guard ends a step
    /// (to the config's event tolerance) and is reported in [`OpenLoopRun::events`].
    Dopri5 {
        /// Tolerances and step limits.
        config: Dopri5,
        /// Optional event guard.
        guard: Option<Guard<'g, S>>,
    },
}

/// The state at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample<S> {
    /// Time (s).
    pub t: f64,
    /// The plant state.
    pub state: S,
}

/// The result of [`simulate`].
#[derive(Debug, Clone, PartialEq)]
pub struct OpenLoopRun<S> {
    /// The initial state, then the state at each later row time before the end, then at the
    /// end time (once, also when it is a row time).
    pub samples: Vec<Sample<S>>,
    /// The located guard crossings, in time order (Dormand–Prince with a guard only).
    pub events: Vec<Sample<S>>,
    /// Work done (for RK4: `accepted` = substeps, `rhs_evals` = 4 per substep).
    pub stats: Stats,
}

/// Why an open-loop run failed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum OpenLoopError {
    /// The end time is not finite or lies before the first row's time.
    #[error("end time {until} must be finite and >= the first command time {start}")]
    BadEndTime {
        /// The end time asked for.
        until: f64,
        /// The history's first row time.
        start: f64,
    },
    /// The integration failed (model error, non-finite state, step collapse).
    #[error(transparent)]
    Integrate(#[from] IntegrateError<ModelError>),
}

/// Runs `plant` from `y0` (at the history's first row time) under the held `history`, until
/// `until` (default: the last row's time, so the last row's command then acts for zero time;
/// pass a later `until` to let it act, an earlier one to stop before some rows).
pub fn simulate<P, const N: usize>(
    plant: &P,
    y0: &P::State,
    history: &CommandHistory<N>,
    solver: &Solver<'_, P::State>,
    until: Option<f64>,
) -> Result<OpenLoopRun<P::State>, OpenLoopError>
where
    P: Plant<N>,
{
    let start = history.start();
    let until = until.unwrap_or(history.last_time());
    if !(until.is_finite() && until >= start) {
        return Err(OpenLoopError::BadEndTime { until, start });
    }
    let mut run = OpenLoopRun {
        samples: vec![Sample {
            t: start,
            state: *y0,
        }],
        events: Vec::new(),
        stats: Stats::default(),
    };
    match solver {
        Solver::Rk4(rk4) => {
            let mut y = *y0;
            for (from, to, u) in history.segments(until) {
                y = rk4.integrate(&mut |_, s| plant.derivative(s, u), from, &y, to)?;
                let n = rk4.substeps(to - from);
                run.stats.accepted += n;
                run.stats.rhs_evals += 4 * n;
                run.samples.push(Sample { t: to, state: y });
            }
        }
        Solver::Dopri5 { config, guard } => {
            let mut dp = config.start(start, *y0);
            for (_, to, u) in history.segments(until) {
                let mut f = |_: f64, s: &P::State| plant.derivative(s, u);
                match guard {
                    Some(g) => {
                        while dp.advance_with_guard(&mut f, &mut |t, s| g(t, s), to)?
                            == Advance::Event
                        {
                            run.events.push(Sample {
                                t: dp.t(),
                                state: *dp.state(),
                            });
                        }
                    }
                    None => dp.advance(&mut f, to)?,
                }
                run.samples.push(Sample {
                    t: to,
                    state: *dp.state(),
                });
            }
            run.stats = dp.stats();
        }
    }
    Ok(run)
}
