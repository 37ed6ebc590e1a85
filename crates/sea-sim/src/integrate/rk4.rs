//! The classic fixed-step fourth-order Runge–Kutta method (Kutta 1901; Hairer–Nørsett–Wanner,
//! *Solving ODEs I*, §II.1, Table 1.2, "the" Runge–Kutta method).

use sea_dynamics::OdeState;

use super::error::{ConfigError, IntegrateError, check, check_interval, eval};

/// One classic RK4 step of size `h` from `(t, y)`:
///
/// `k1 = f(t, y)`, `k2 = f(t + h/2, y + h/2·k1)`, `k3 = f(t + h/2, y + h/2·k2)`,
/// `k4 = f(t + h, y + h·k3)`, `y₁ = y + h/6·(k1 + 2 k2 + 2 k3 + k4)`.
///
/// Allocation-free: the stages live on the stack (`S: Copy`). A non-finite derivative is an
/// error; the result itself is not checked (see [`Rk4::integrate`]).
pub fn rk4_step<S, E, F>(f: &mut F, t: f64, y: &S, h: f64) -> Result<S, IntegrateError<E>>
where
    S: OdeState,
    F: FnMut(f64, &S) -> Result<S, E>,
{
    let half = 0.5 * h;
    let k1 = eval(f, t, y)?;
    let k2 = eval(f, t + half, &y.add_scaled(half, &k1))?;
    let k3 = eval(f, t + half, &y.add_scaled(half, &k2))?;
    let k4 = eval(f, t + h, &y.add_scaled(h, &k3))?;
    let sixth = h / 6.0;
    Ok(y.add_scaled(sixth, &k1)
        .add_scaled(2.0 * sixth, &k2)
        .add_scaled(2.0 * sixth, &k3)
        .add_scaled(sixth, &k4))
}

/// Fixed-step RK4 over an interval, in equal substeps no longer than `dt`.
///
/// `[t0, t1]` is cut into `n = ⌈(t1 − t0)/dt⌉` equal substeps (an interval that is a whole
/// number of `dt` up to a relative 1e-12 is not given an extra sliver step), and substep `k`
/// starts at `t0 + k (t1 − t0)/n`, so no time is accumulated by repeated addition. RK4 does
/// not locate events: a kink inside a step (contact onset) is resolved only by a small `dt`;
/// use [`super::Dopri5`] with a guard to end a step on it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4 {
    dt: f64,
}

impl Rk4 {
    /// RK4 with maximum substep `dt` (s), which must be finite and > 0.
    pub fn new(dt: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            dt: check("dt", "finite and > 0", dt, |v| v > 0.0)?,
        })
    }

    /// The maximum substep.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The number of substeps this integrator takes over an interval of length `span ≥ 0`.
    pub fn substeps(&self, span: f64) -> u64 {
        // Saturating float-to-int cast; spans are checked finite by `integrate`.
        ((span / self.dt) * (1.0 - 1e-12)).ceil() as u64
    }

    /// The state at `t1`, integrating `ẏ = f(t, y)` from `y(t0) = y0` in
    /// [`Rk4::substeps`]`(t1 − t0)` equal substeps.
    ///
    /// Errors: a bad interval, a failing or non-finite right-hand side, or a non-finite state
    /// after any substep.
    pub fn integrate<S, E, F>(
        &self,
        f: &mut F,
        t0: f64,
        y0: &S,
        t1: f64,
    ) -> Result<S, IntegrateError<E>>
    where
        S: OdeState,
        F: FnMut(f64, &S) -> Result<S, E>,
    {
        rk4_substeps(f, t0, y0, t1, self.substeps(t1 - t0))
    }
}

/// The state at `t1`, integrating `ẏ = f(t, y)` from `y(t0) = y0` in exactly `n` equal RK4
/// substeps (none for `n = 0`): substep `k` starts at `t0 + k (t1 − t0)/n`. For a caller that
/// knows its count (a control period cut into a configured number of substeps), so that the
/// count never depends on the rounding of `t1 − t0`.
///
/// Errors: a bad interval, a failing or non-finite right-hand side, or a non-finite state
/// after any substep.
pub fn rk4_substeps<S, E, F>(
    f: &mut F,
    t0: f64,
    y0: &S,
    t1: f64,
    n: u64,
) -> Result<S, IntegrateError<E>>
where
    S: OdeState,
    F: FnMut(f64, &S) -> Result<S, E>,
{
    check_interval(t0, t1)?;
    let span = t1 - t0;
    let h = span / n.max(1) as f64;
    let mut y = *y0;
    for k in 0..n {
        let t = t0 + k as f64 * h;
        y = rk4_step(f, t, &y, h)?;
        if !y.is_finite() {
            return Err(IntegrateError::NonFinite {
                what: "state",
                t: t + h,
            });
        }
    }
    Ok(y)
}
