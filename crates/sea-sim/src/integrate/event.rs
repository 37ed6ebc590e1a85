//! Event location: shortening a step so that it ends where a guard `g(t, y)` changes sign.
//!
//! Re-stepping with the Illinois variant of regula falsi; the method and its guarantees are
//! documented on [`super::Dopri5`] ("Event location").

use super::error::IntegrateError;

/// The guard `g(t, y)`, which must be finite.
pub(crate) fn guard_value<S, E, G>(g: &mut G, t: f64, y: &S) -> Result<f64, IntegrateError<E>>
where
    G: FnMut(f64, &S) -> f64 + ?Sized,
{
    let v = g(t, y);
    if v.is_finite() {
        Ok(v)
    } else {
        Err(IntegrateError::NonFinite { what: "guard", t })
    }
}

/// Iteration cap: Illinois converges superlinearly; this only guards against a guard that is
/// discontinuous inside the bracket.
const MAX_ITERATIONS: usize = 100;

/// Refines a sign change of the guard inside an accepted step of size `h`.
///
/// `g_start` is the guard at the step's start (non-zero), `end` the step's result with its
/// guard value (opposite sign or zero), and `step(s)` takes a fresh step of size `s` and
/// returns its result with its guard value. Returns the located step size and its result.
pub(crate) fn locate<T, E>(
    g_start: f64,
    h: f64,
    end: (T, f64),
    tol: f64,
    mut step: impl FnMut(f64) -> Result<(T, f64), IntegrateError<E>>,
) -> Result<(f64, T), IntegrateError<E>> {
    let (mut a, mut ga) = (0.0, g_start);
    let (mut b, (mut yb, mut gb)) = (h, end);
    // Which end moved last: +1 for `b`, −1 for `a`.
    let mut moved = 0;
    for _ in 0..MAX_ITERATIONS {
        if b - a <= tol || gb == 0.0 {
            break;
        }
        let secant = (a * gb - b * ga) / (gb - ga);
        let s = if secant > a && secant < b {
            secant
        } else {
            0.5 * (a + b)
        };
        let (ys, gs) = step(s)?;
        if gs == 0.0 || gs.signum() != ga.signum() {
            (b, yb, gb) = (s, ys, gs);
            if moved == 1 {
                ga *= 0.5;
            }
            moved = 1;
        } else {
            (a, ga) = (s, gs);
            if moved == -1 {
                gb *= 0.5;
            }
            moved = -1;
        }
    }
    Ok((b, yb))
}
