//! Checks of a scenario before any run: its sizes against [`crate::limits`], and the
//! geometry and timing without which a run can only fail.
//!
//! - The run covers at least one control period (else nothing is simulated).
//! - The start lies outside the wall, and inside the arm's reachable ring `|l1 − l2| ≤ ‖x‖ ≤
//!   l1 + l2` with a margin of [`RING_MARGIN`] `(l1 + l2)` from either edge: on the edges
//!   `sin q2 = 0` and the Jacobian is singular (`docs/math.md` §1).
//! - The desired path stays inside that ring with the same margin over the whole run, at every
//!   control sample (at most [`PATH_SAMPLES`] of them, evenly spread).

use nalgebra::Vector2;

use crate::limits::{self, Limits};
use crate::reference::Trajectory;
use crate::scenario::ScenarioConfig;

/// The margin from the edges of the reachable ring, as a fraction of the reach `l1 + l2`.
pub const RING_MARGIN: f64 = 0.02;

/// Desired-path samples checked at most.
pub const PATH_SAMPLES: u64 = 100_000;

/// What is wrong: the scenario key and the problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// The key, e.g. `simulation.duration`.
    pub key: String,
    /// What is wrong with it, in the user's terms.
    pub problem: String,
}

fn problem(key: &str, problem: impl ToString) -> Problem {
    Problem {
        key: key.to_owned(),
        problem: problem.to_string(),
    }
}

/// Checks `c`'s sizes (against `c.limits`), timing, start and desired path. Assumes the
/// duration and control rate are finite and positive and the trajectory has two finite
/// coordinates (checked before).
pub fn check(c: &ScenarioConfig) -> Result<(), Problem> {
    let steps = sizes(c)?;
    let sim = &c.simulation;
    if steps < 1.0 {
        return Err(problem(
            "simulation.duration",
            format!(
                "{} s is shorter than one control period (1/control_rate = {} s): nothing would \
                 be simulated",
                sim.duration,
                1.0 / sim.control_rate
            ),
        ));
    }
    let (l1, l2) = (c.arm.l1, c.arm.l2);
    let margin = RING_MARGIN * (l1 + l2);
    let (inner, outer) = ((l1 - l2).abs() + margin, l1 + l2 - margin);
    let ring = format!(
        "the arm reaches {:.3}–{:.3} m from the shoulder, and is singular within {margin:.3} m of \
         either end",
        (l1 - l2).abs(),
        l1 + l2
    );
    let start = Vector2::from(c.start);
    let r = start.norm();
    if !(inner..=outer).contains(&r) {
        return Err(problem(
            "start",
            format!("{:?} is {r:.3} m from the shoulder; {ring}", c.start),
        ));
    }
    let depth = c.wall.penetration(&start);
    if depth >= 0.0 {
        return Err(problem(
            "start",
            format!(
                "{:?} is inside the wall ({depth:.3} m deep); start the arm outside it",
                c.start
            ),
        ));
    }
    let period = 1.0 / sim.control_rate;
    let points = (steps as u64).min(PATH_SAMPLES);
    let span = steps * period;
    for i in 0..=points {
        let t = span * i as f64 / points as f64;
        let x: Vector2<f64> = c.trajectory.at(t).x;
        let r = x.norm();
        if !(inner..=outer).contains(&r) {
            return Err(problem(
                "trajectory",
                format!(
                    "the desired path is at [{:.3}, {:.3}] m at t = {t:.3} s, {r:.3} m from the \
                     shoulder; {ring}",
                    x[0], x[1]
                ),
            ));
        }
    }
    Ok(())
}

/// A size error as the problem of `key`.
fn at(key: &'static str) -> impl Fn(limits::LimitError) -> Problem {
    move |e| problem(key, e)
}

/// Checks the run's sizes against `c.limits`; returns the number of control samples.
fn sizes(c: &ScenarioConfig) -> Result<f64, Problem> {
    let sim = &c.simulation;
    let Limits {
        samples,
        substeps,
        trace_rows,
        integration_steps,
    } = c.limits;
    let steps = (sim.duration * sim.control_rate).round();
    let timing = || {
        format!(
            "simulation.duration {} s × simulation.control_rate {} Hz",
            limits::number(sim.duration),
            limits::number(sim.control_rate)
        )
    };
    let raise = |key: &str| format!("shorten the run, or raise `limits.{key}` if you mean it");
    limits::check("control samples", timing, steps, samples, || {
        raise("samples")
    })
    .map_err(at("simulation.duration"))?;
    let rows = (steps / sim.trace_every as f64).ceil();
    limits::check(
        "trace rows",
        || format!("{} / simulation.trace_every {}", timing(), sim.trace_every),
        rows,
        trace_rows,
        || format!("raise `simulation.trace_every`, or {}", raise("trace_rows")),
    )
    .map_err(at("simulation.trace_every"))?;
    if let crate::closed_loop::IntegratorConfig::Rk4 { substeps: n } = sim.integrator {
        let key = "simulation.integrator.substeps";
        if n == 0 {
            return Err(problem(key, "must be at least 1, got 0"));
        }
        limits::check(
            "RK4 substeps per control period",
            || "simulation.integrator.substeps".to_owned(),
            f64::from(n),
            substeps,
            || raise("substeps"),
        )
        .map_err(at(key))?;
        limits::check(
            "RK4 substeps per run",
            || format!("{} × {n} substeps", timing()),
            steps * f64::from(n),
            integration_steps,
            || raise("integration_steps"),
        )
        .map_err(at(key))?;
    }
    Ok(steps)
}

/// The largest `h |λ|` at which classic RK4 is taken to be stable, a margin below the edges of
/// its stability region on the real axis (2.785) and the imaginary axis (2√2 ≈ 2.828)
/// (Hairer–Wanner, *Solving ODEs II*, §IV.2, Fig. 2.1).
pub const RK4_STABLE_STEP: f64 = 2.5;

/// Power iterations of [`fastest_rate`].
const POWER_ITERATIONS: usize = 40;

/// An estimate of the spectral radius of `∂f/∂y` of `plant` at `y` under the held input `u`
/// (1/s): the rate of the plant's fastest mode there. Power iteration `v ← J v / ‖J v‖` with
/// `J v` by a forward difference, the radius from the geometric mean of the growth factors of
/// the last half of the iterations (complex pairs, the plant's oscillations, make the single
/// factors oscillate; their mean converges). `None` where the plant cannot be evaluated.
pub fn fastest_rate<P: sea_dynamics::Plant<N>, const N: usize>(
    plant: &P,
    y: &P::State,
    u: &nalgebra::SVector<f64, N>,
) -> Option<f64> {
    use sea_dynamics::OdeState;
    let norm = |s: &P::State| s.components().map(|c| c * c).sum::<f64>().sqrt();
    let scaled = |s: &P::State, c: f64| s.add_scaled(c - 1.0, s);
    let f0 = plant.derivative(y, u).ok()?;
    let size = norm(y).max(1.0);
    // Start from the derivative itself, or any direction if the plant is at rest there.
    let mut v = if norm(&f0) > 0.0 { f0 } else { *y };
    let n0 = norm(&v);
    if !(n0 > 0.0 && n0.is_finite()) {
        return Some(0.0);
    }
    v = scaled(&v, 1.0 / n0);
    let eps = 1e-7 * size;
    let mut log_growth = 0.0;
    for i in 0..POWER_ITERATIONS {
        let f1 = plant.derivative(&y.add_scaled(eps, &v), u).ok()?;
        let jv = scaled(&f1.add_scaled(-1.0, &f0), 1.0 / eps);
        let g = norm(&jv);
        if !g.is_finite() {
            return None;
        }
        if g == 0.0 {
            return Some(0.0);
        }
        if i >= POWER_ITERATIONS / 2 {
            log_growth += g.ln();
        }
        v = scaled(&jv, 1.0 / g);
    }
    Some((log_growth / (POWER_ITERATIONS / 2) as f64).exp())
}
