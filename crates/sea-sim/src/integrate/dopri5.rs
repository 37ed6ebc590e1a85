//! The adaptive Dormand–Prince 5(4) integrator with event location.
//!
//! Explicit, embedded, FSAL: six new right-hand side evaluations per trial step, the fifth-order
//! solution propagated (local extrapolation), the fourth-order companion for the error estimate
//! (`dp_tableau`), the max-norm error test and PI step control of [`StepControl`], and guard
//! events located by re-stepping (`event`). All per-step work is on the stack.

use sea_dynamics::OdeState;

use super::control::{Controller, StepControl, error_norm};
use super::dp_tableau::dp_step;
use super::error::{ConfigError, IntegrateError, check, check_interval, eval};
use super::event::{guard_value, locate};

/// Smallest accepted relative tolerance, `100 ε ≈ 2.2e-14`: below it the error estimate is
/// dominated by rounding.
pub const MIN_RTOL: f64 = 100.0 * f64::EPSILON;

/// Configuration of the Dormand–Prince 5(4) integrator (the immutable "model" half; the
/// mutable half is [`Dopri5Run`]).
///
/// A step is accepted when `max_i |y₁ᵢ − ŷ₁ᵢ| / (atol + rtol · max(|y₀ᵢ|, |y₁ᵢ|)) ≤ 1`, the
/// fifth-order `y₁` against its embedded fourth-order companion `ŷ₁`. The local error is thus
/// controlled; the global error over many steps is typically a small multiple of the
/// tolerance (measured 1.8–4.4 × rtol on a harmonic oscillator over 1.6 periods, with
/// `atol = rtol`, in `tests/integrators.rs`).
///
/// # Tableau
///
/// J. R. Dormand and P. J. Prince, "A family of embedded Runge–Kutta formulae", *J. Comput.
/// Appl. Math.* 6 (1980) 19–26; as tabulated in Hairer, Nørsett and Wanner, *Solving Ordinary
/// Differential Equations I* (2nd ed., 1993), §II.5, Table 5.2. Seven stages, FSAL (the last
/// stage is the next step's first), the fifth-order solution propagated.
///
/// # Event location
///
/// With a guard `g(t, y)` ([`Dopri5Run::advance_with_guard`]), a sign change of `g` across an
/// accepted step is located by *re-stepping*, not by dense output: the unknown is the step
/// size `s ∈ (0, h]`, and `φ(s) = g(t + s, y₁(s))` is the guard at the end of a fresh step of
/// size `s` from the same start, so the located end state is a genuine Dormand–Prince step,
/// not an interpolant. The Illinois variant of regula falsi (Dowell & Jarratt 1971) shrinks a
/// bracket `[a, b]` (`φ(a)` on the start's side, `φ(b)` on the far side or zero) until
/// `b − a ≤` the event tolerance, and the step ends at `b`: on the far side of the crossing, at
/// most the tolerance past it. The next step thus starts with the guard's new sign (no repeat
/// detection), and only that last sliver of a step straddles the kink the event marks (e.g.
/// the contact force switching on), so the kink costs no accuracy. The shortened step is not
/// re-tested against the tolerances: it is a shorter step from the same start as an accepted
/// one. Each refinement iteration costs six right-hand side evaluations.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5 {
    rtol: f64,
    atol: f64,
    h_min: f64,
    h_max: f64,
    h_init: Option<f64>,
    event_tol: f64,
    control: StepControl,
}

impl Dopri5 {
    /// An integrator with relative tolerance `rtol ∈ [MIN_RTOL, 1)` and absolute tolerance
    /// `atol ≥ 0`; defaults `h_min = 1e-12 s`, no `h_max`, automatic first step (Hairer's
    /// `HINIT`), event tolerance 1e-10 s, Hairer's PI controller.
    pub fn new(rtol: f64, atol: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            rtol: check("rtol", "in [100 ε, 1)", rtol, |v| {
                (MIN_RTOL..1.0).contains(&v)
            })?,
            atol: check("atol", "finite and >= 0", atol, |v| v >= 0.0)?,
            h_min: 1e-12,
            h_max: f64::INFINITY,
            h_init: None,
            event_tol: 1e-10,
            control: StepControl::default(),
        })
    }

    /// Bounds on the step: an error when the controller asks for less than `h_min > 0`
    /// (also never less than `16 ε |t|`), and never more than `h_max ≥ h_min` (`∞` allowed).
    /// A small `h_max` also keeps the guard from being stepped over twice within one step.
    pub fn with_step_limits(self, h_min: f64, h_max: f64) -> Result<Self, ConfigError> {
        let h_min = check("h_min", "finite and > 0", h_min, |v| v > 0.0)?;
        if h_max.is_nan() || h_max < h_min {
            return Err(ConfigError {
                field: "h_max",
                rule: ">= h_min (∞ allowed)",
                value: h_max,
            });
        }
        Ok(Self {
            h_min,
            h_max,
            ..self
        })
    }

    /// A fixed first step (finite, > 0) instead of the automatic choice.
    pub fn with_initial_step(self, h: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            h_init: Some(check("h_init", "finite and > 0", h, |v| v > 0.0)?),
            ..self
        })
    }

    /// Time tolerance (s, finite, > 0) to which a guard crossing is located.
    pub fn with_event_tolerance(self, tol: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            event_tol: check("event_tol", "finite and > 0", tol, |v| v > 0.0)?,
            ..self
        })
    }

    /// Another step-size controller (validated).
    pub fn with_control(self, control: StepControl) -> Result<Self, ConfigError> {
        Ok(Self {
            control: control.validate()?,
            ..self
        })
    }

    /// Relative tolerance.
    pub fn rtol(&self) -> f64 {
        self.rtol
    }

    /// Absolute tolerance.
    pub fn atol(&self) -> f64 {
        self.atol
    }

    /// Event time tolerance (s).
    pub fn event_tolerance(&self) -> f64 {
        self.event_tol
    }

    /// A run starting from `y(t0) = y0`, to be advanced with [`Dopri5Run::advance`].
    pub fn start<S: OdeState>(&self, t0: f64, y0: S) -> Dopri5Run<S> {
        Dopri5Run {
            config: *self,
            t: t0,
            y: y0,
            h: self.h_init,
            controller: Controller::new(self.control),
            stats: Stats::default(),
        }
    }

    /// Integrates `ẏ = f(t, y)` from `y(t0) = y0` to `t1`; the returned run holds the end
    /// state and the work statistics.
    pub fn integrate<S, E, F>(
        &self,
        f: &mut F,
        t0: f64,
        y0: S,
        t1: f64,
    ) -> Result<Dopri5Run<S>, IntegrateError<E>>
    where
        S: OdeState,
        F: FnMut(f64, &S) -> Result<S, E>,
    {
        let mut run = self.start(t0, y0);
        run.advance(f, t1)?;
        Ok(run)
    }
}

/// Work done by a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Accepted steps (including located event steps).
    pub accepted: u64,
    /// Rejected trial steps.
    pub rejected: u64,
    /// Right-hand side evaluations, all included (first stages, `HINIT`, event re-steps).
    pub rhs_evals: u64,
    /// Guard crossings located.
    pub events: u64,
}

/// Where [`Dopri5Run::advance_with_guard`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Advance {
    /// The end time was reached.
    Reached,
    /// The guard changed sign: the run stands at the crossing (at most the event tolerance
    /// past it, with the guard already on its new side, or exactly zero). Advance again to go on.
    Event,
}

/// A Dormand–Prince integration in progress: the current time and state, the step-size
/// controller's memory and the work statistics (the mutable "data" half of [`Dopri5`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Run<S> {
    config: Dopri5,
    t: f64,
    y: S,
    h: Option<f64>,
    controller: Controller,
    stats: Stats,
}

impl<S: OdeState> Dopri5Run<S> {
    /// Current time.
    pub fn t(&self) -> f64 {
        self.t
    }

    /// Current state.
    pub fn state(&self) -> &S {
        &self.y
    }

    /// Work so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Integrates on to `t_end ≥ t()`.
    ///
    /// Each call evaluates `f(t, y)` afresh instead of reusing the last call's FSAL stage, so
    /// `f` may differ from call to call (e.g. a new held command): a discontinuity of the
    /// right-hand side at a call boundary is never stepped across. The step-size proposal does
    /// carry over.
    pub fn advance<E, F>(&mut self, f: &mut F, t_end: f64) -> Result<(), IntegrateError<E>>
    where
        F: FnMut(f64, &S) -> Result<S, E>,
    {
        self.counted(f, None::<&mut fn(f64, &S) -> f64>, t_end)
            .map(|_| ())
    }

    /// Like [`Self::advance`], stopping early where the guard `g(t, y)` changes sign.
    ///
    /// A crossing is detected when the guard's signs at the two ends of an accepted step
    /// differ (a zero at the start counts as no side yet). The step is then shortened to end
    /// on the crossing (see [`Dopri5`], "Event location", for the method and its tolerance), and the call
    /// returns [`Advance::Event`]. Two crossings inside one step cancel and go unseen: bound
    /// the step with [`Dopri5::with_step_limits`] where that matters.
    pub fn advance_with_guard<E, F, G>(
        &mut self,
        f: &mut F,
        g: &mut G,
        t_end: f64,
    ) -> Result<Advance, IntegrateError<E>>
    where
        F: FnMut(f64, &S) -> Result<S, E>,
        G: FnMut(f64, &S) -> f64,
    {
        self.counted(f, Some(g), t_end)
    }

    fn counted<E, F, G>(
        &mut self,
        f: &mut F,
        g: Option<&mut G>,
        t_end: f64,
    ) -> Result<Advance, IntegrateError<E>>
    where
        F: FnMut(f64, &S) -> Result<S, E>,
        G: FnMut(f64, &S) -> f64,
    {
        let mut evals = 0;
        let mut f_counted = |t: f64, y: &S| {
            evals += 1;
            f(t, y)
        };
        let result = self.run(&mut f_counted, g, t_end);
        self.stats.rhs_evals += evals;
        result
    }

    fn run<E, F, G>(
        &mut self,
        f: &mut F,
        mut g: Option<&mut G>,
        t_end: f64,
    ) -> Result<Advance, IntegrateError<E>>
    where
        F: FnMut(f64, &S) -> Result<S, E>,
        G: FnMut(f64, &S) -> f64,
    {
        check_interval(self.t, t_end)?;
        if !self.y.is_finite() {
            return Err(IntegrateError::NonFinite {
                what: "state",
                t: self.t,
            });
        }
        if self.t == t_end {
            return Ok(Advance::Reached);
        }
        let cfg = self.config;
        let mut k1 = eval(f, self.t, &self.y)?;
        let mut h = match self.h {
            Some(h) => h,
            None => initial_step(&cfg, f, self.t, &self.y, &k1, t_end - self.t)?,
        };
        let mut g_prev = match &mut g {
            Some(g) => guard_value(&mut **g, self.t, &self.y)?,
            None => 0.0,
        };
        while self.t < t_end {
            let (t, y) = (self.t, self.y);
            let remaining = t_end - t;
            h = h.min(cfg.h_max);
            // Land exactly on `t_end` rather than leave a sliver (Hairer's 1.01 rule).
            let last = 1.01 * h >= remaining;
            if last {
                h = remaining;
            } else {
                let h_min = cfg.h_min.max(16.0 * f64::EPSILON * t.abs());
                if h < h_min {
                    return Err(IntegrateError::StepUnderflow { t, h, h_min });
                }
            }
            let trial = dp_step(f, t, &y, &k1, h)?;
            let err = error_norm(&y, &trial.y, &trial.y_hat, cfg.rtol, cfg.atol);
            if err > 1.0 {
                h = self.controller.reject(h, err);
                self.stats.rejected += 1;
                continue;
            }
            let t_new = if last { t_end } else { t + h };
            let h_next = self.controller.accept(h, err);
            self.h = Some(h_next);
            self.stats.accepted += 1;
            if let Some(g) = &mut g {
                let g_new = guard_value(&mut **g, t_new, &trial.y)?;
                let crossed = g_prev != 0.0 && (g_new == 0.0 || g_new.signum() != g_prev.signum());
                if crossed {
                    let (s, end) = locate(g_prev, h, (trial, g_new), cfg.event_tol, |s| {
                        let tr = dp_step(f, t, &y, &k1, s)?;
                        Ok((tr, guard_value(&mut **g, t + s, &tr.y)?))
                    })?;
                    self.t = if s == h { t_new } else { t + s };
                    self.y = end.y;
                    self.stats.events += 1;
                    return Ok(Advance::Event);
                }
                g_prev = g_new;
            }
            self.t = t_new;
            self.y = trial.y;
            k1 = trial.dy;
            h = h_next;
        }
        Ok(Advance::Reached)
    }
}

/// The first step: `h_init` if configured, else Hairer's `HINIT` (*Solving ODEs I*, §II.4):
/// `h₀ = 0.01 ‖y₀‖/‖f₀‖`, one explicit Euler step to estimate `‖y''‖ ≈ ‖f₁ − f₀‖/h₀`, and
/// `h = min(100 h₀, (0.01 / max(‖f₀‖, ‖y''‖))^(1/5))`, in the scaled max norm.
fn initial_step<S, E, F>(
    cfg: &Dopri5,
    f: &mut F,
    t: f64,
    y: &S,
    f0: &S,
    span: f64,
) -> Result<f64, IntegrateError<E>>
where
    S: OdeState,
    F: FnMut(f64, &S) -> Result<S, E>,
{
    let scaled = |v: &mut dyn Iterator<Item = f64>| -> f64 {
        v.zip(y.components())
            .map(|(vi, yi)| vi.abs() / (cfg.atol + cfg.rtol * yi.abs()))
            .fold(0.0, f64::max)
    };
    let d0 = scaled(&mut y.components());
    let d1 = scaled(&mut f0.components());
    let h0 = if d0 < 1e-5 || d1 < 1e-5 {
        1e-6
    } else {
        0.01 * d0 / d1
    }
    .min(cfg.h_max)
    .min(span);
    let f1 = eval(f, t + h0, &y.add_scaled(h0, f0))?;
    let d2 = scaled(&mut f1.components().zip(f0.components()).map(|(a, b)| a - b)) / h0;
    let d = d1.max(d2);
    let h1 = if d <= 1e-15 {
        (h0 * 1e-3).max(1e-6)
    } else {
        (0.01 / d).powf(0.2)
    };
    Ok((100.0 * h0).min(h1).min(cfg.h_max))
}
