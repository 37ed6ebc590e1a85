//! The integrators against closed-form solutions and conservation laws.

use std::convert::Infallible;

use nalgebra::Vector2;
use sea_dynamics::{
    FreeSpace, Kinematics, ModelError, OdeState, PaperPlant, PlanarTwoLink, Plant, RigidPlant,
    RigidState, Sea, SeaState,
};
use sea_sim::integrate::{Advance, ConfigError, Dopri5, IntegrateError, Rk4, rk4_step};

/// A test-only 2-vector state.
#[derive(Debug, Clone, Copy, PartialEq)]
struct V2([f64; 2]);

impl OdeState for V2 {
    fn add_scaled(&self, h: f64, d: &Self) -> Self {
        V2([self.0[0] + h * d.0[0], self.0[1] + h * d.0[1]])
    }
    fn components(&self) -> impl Iterator<Item = f64> + '_ {
        self.0.iter().copied()
    }
}

const OMEGA: f64 = 2.0;
const Y0: V2 = V2([1.0, 0.5]);
const T_END: f64 = 5.0;

/// Harmonic oscillator `ẍ = −ω² x` as `y = (x, ẋ)`.
fn oscillator(_t: f64, y: &V2) -> Result<V2, Infallible> {
    Ok(V2([y.0[1], -OMEGA * OMEGA * y.0[0]]))
}

/// Its closed-form solution from [`Y0`].
fn exact(t: f64) -> V2 {
    let (s, c) = (OMEGA * t).sin_cos();
    V2([
        Y0.0[0] * c + Y0.0[1] / OMEGA * s,
        -Y0.0[0] * OMEGA * s + Y0.0[1] * c,
    ])
}

fn max_err(a: &V2, b: &V2) -> f64 {
    a.components()
        .zip(b.components())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

fn rk4_error(dt: f64) -> f64 {
    let y = Rk4::new(dt)
        .unwrap()
        .integrate(&mut oscillator, 0.0, &Y0, T_END)
        .unwrap();
    max_err(&y, &exact(T_END))
}

#[test]
fn rk4_converges_at_fourth_order() {
    let errors: Vec<f64> = (0..5).map(|k| rk4_error(0.1 / f64::from(1 << k))).collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        eprintln!(
            "RK4 error {:.3e} -> {:.3e}: order {order:.4}",
            pair[0], pair[1]
        );
        assert!((3.8..=4.2).contains(&order), "order {order}");
    }
}

#[test]
fn rk4_substeps_are_equal_and_no_longer_than_dt() {
    let rk = Rk4::new(0.1).unwrap();
    assert_eq!(rk.substeps(0.3), 3);
    assert_eq!(rk.substeps(0.1 + 0.2), 3); // 0.30000000000000004: no sliver step
    assert_eq!(rk.substeps(1.0), 10);
    assert_eq!(rk.substeps(0.25), 3);
    assert_eq!(rk.substeps(0.0), 0);
    // Over one substep, `integrate` is exactly one `rk4_step`.
    let one = rk.integrate(&mut oscillator, 0.0, &Y0, 0.07).unwrap();
    assert_eq!(one, rk4_step(&mut oscillator, 0.0, &Y0, 0.07).unwrap());
    assert_eq!(rk.integrate(&mut oscillator, 2.0, &Y0, 2.0).unwrap(), Y0);
}

fn dopri5_error(rtol: f64) -> (f64, u64) {
    let run = Dopri5::new(rtol, rtol)
        .unwrap()
        .integrate(&mut oscillator, 0.0, Y0, T_END)
        .unwrap();
    assert_eq!(run.t(), T_END);
    (max_err(run.state(), &exact(T_END)), run.stats().rhs_evals)
}

/// Global error after 5 s (1.6 periods) within 20 × rtol (atol = rtol, amplitude ~1), and
/// decreasing with rtol.
#[test]
fn dopri5_meets_its_tolerance() {
    let mut previous = f64::INFINITY;
    for k in 3..=11 {
        let rtol = 10f64.powi(-k);
        let (err, evals) = dopri5_error(rtol);
        eprintln!(
            "DP5(4) rtol {rtol:.0e}: error {err:.3e} = {:.2} rtol, {evals} evaluations",
            err / rtol
        );
        assert!(err <= 20.0 * rtol, "rtol {rtol}: error {err}");
        assert!(
            err < previous,
            "rtol {rtol}: error {err} not below {previous}"
        );
        previous = err;
    }
}

#[test]
fn dopri5_needs_fewer_evaluations_than_rk4_for_equal_accuracy() {
    for rtol in [1e-6, 1e-9] {
        let (err, dp_evals) = dopri5_error(rtol);
        let mut dt = 0.1;
        while rk4_error(dt) > err {
            dt /= 2.0;
        }
        let rk_evals = 4 * Rk4::new(dt).unwrap().substeps(T_END);
        eprintln!("error {err:.2e}: DP5(4) {dp_evals} evaluations, RK4 {rk_evals} (dt {dt:.2e})");
        assert!(dp_evals < rk_evals);
    }
}

/// `x(t) = x0 + v0 t − g t²/2`: both methods are exact on it, so the event time is exact too.
fn falling(_t: f64, y: &V2) -> Result<V2, Infallible> {
    Ok(V2([y.0[1], -9.81]))
}

#[test]
fn event_step_ends_at_the_crossing() {
    let dp = Dopri5::new(1e-8, 1e-8).unwrap();
    let t_hit = (2.0f64 / 9.81).sqrt();
    let mut run = dp.start(0.0, V2([1.0, 0.0]));
    let mut height = |_t: f64, y: &V2| y.0[0];
    let stop = run
        .advance_with_guard(&mut falling, &mut height, 1.0)
        .unwrap();
    assert_eq!(stop, Advance::Event);
    let tol = dp.event_tolerance();
    eprintln!("event at {:.15}, exact {t_hit:.15}", run.t());
    assert!(run.t() >= t_hit - 1e-14 && run.t() <= t_hit + tol + 1e-14);
    assert!(run.state().0[0] <= 0.0, "ends on the far side");
    assert!(run.state().0[0].abs() < 9.81 * t_hit * tol + 1e-14);
    // Going on: no second event, and the end is the exact parabola.
    let stop = run
        .advance_with_guard(&mut falling, &mut height, 1.0)
        .unwrap();
    assert_eq!(stop, Advance::Reached);
    assert_eq!(run.t(), 1.0);
    assert!((run.state().0[0] - (1.0 - 0.5 * 9.81)).abs() < 1e-12);
    assert_eq!(run.stats().events, 1);
}

#[test]
fn events_are_found_in_both_directions_and_a_zero_start_is_no_event() {
    let dp = Dopri5::new(1e-9, 1e-9)
        .unwrap()
        .with_event_tolerance(1e-12)
        .unwrap();
    // Up through 0.3 at t = 0.15 at v = 2; then, with another right-hand side from t = 1 on
    // (each call may have its own), back down through it at t = 1.85.
    let velocity = |v: f64| move |_t: f64, _y: &V2| -> Result<V2, Infallible> { Ok(V2([v, 0.0])) };
    let mut guard = |_t: f64, y: &V2| y.0[0] - 0.3;
    let mut run = dp.start(0.0, V2([0.0, 0.0]));
    let stop = run.advance_with_guard(&mut velocity(2.0), &mut guard, 1.0);
    assert_eq!(stop.unwrap(), Advance::Event);
    assert!((run.t() - 0.15).abs() <= 1e-12 + 1e-15, "{}", run.t());
    let stop = run.advance_with_guard(&mut velocity(2.0), &mut guard, 1.0);
    assert_eq!(stop.unwrap(), Advance::Reached);
    let stop = run.advance_with_guard(&mut velocity(-2.0), &mut guard, 3.0);
    assert_eq!(stop.unwrap(), Advance::Event);
    assert!((run.t() - 1.85).abs() <= 1e-12 + 1e-15, "{}", run.t());
    // ...and a guard that starts at exactly zero has no side yet: nothing to report.
    let mut run = dp.start(0.0, V2([0.3, 0.0]));
    let stop = run.advance_with_guard(&mut velocity(2.0), &mut guard, 0.5);
    assert_eq!(stop.unwrap(), Advance::Reached);
    assert_eq!(run.stats().events, 0);
}

/// The plant's right-hand side with `u = 0`.
fn unforced<P: Plant<2>>(
    plant: &P,
) -> impl FnMut(f64, &P::State) -> Result<P::State, ModelError> + '_ {
    |_t, y| plant.derivative(y, &Vector2::zeros())
}

/// Maximum of `|E(t) − E(0)| / |E(0)|` over samples every 10 ms for 10 s, `step(t0, t1, y)`
/// integrating from `t0` to `t1`.
fn energy_drift<P: Plant<2>>(
    plant: &P,
    y0: P::State,
    mut step: impl FnMut(f64, f64, P::State) -> P::State,
) -> f64 {
    let e0 = plant.energy(&y0).unwrap();
    assert!(
        e0.abs() > 1.0,
        "choose a state with a clearly non-zero energy, got {e0}"
    );
    let mut y = y0;
    let mut drift: f64 = 0.0;
    for k in 0..1000 {
        y = step(f64::from(k) * 0.01, f64::from(k + 1) * 0.01, y);
        drift = drift.max((plant.energy(&y).unwrap() - e0).abs() / e0.abs());
    }
    drift
}

fn rk4_drift<P: Plant<2>>(plant: &P, y0: P::State) -> f64 {
    let rk = Rk4::new(1e-4).unwrap();
    let mut f = unforced(plant);
    energy_drift(plant, y0, |t0, t1, y| {
        rk.integrate(&mut f, t0, &y, t1).unwrap()
    })
}

fn dopri5_drift<P: Plant<2>>(plant: &P, y0: P::State) -> f64 {
    let mut run = Dopri5::new(1e-10, 1e-10).unwrap().start(0.0, y0);
    let mut f = unforced(plant);
    energy_drift(plant, y0, |_t0, t1, _y| {
        run.advance(&mut f, t1).unwrap();
        *run.state()
    })
}

fn rigid() -> (RigidPlant<PlanarTwoLink, FreeSpace>, RigidState<2>) {
    let plant = RigidPlant {
        arm: PlanarTwoLink::paper(),
        env: FreeSpace,
    };
    let y0 = RigidState {
        q: Vector2::new(0.3, 0.9),
        q_dot: Vector2::new(1.0, -2.0),
    };
    (plant, y0)
}

fn paper() -> (PaperPlant<PlanarTwoLink, FreeSpace, 2>, SeaState<2>) {
    let arm = PlanarTwoLink::paper();
    let plant = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: FreeSpace,
    };
    let q = Vector2::new(0.3, 0.9);
    let y0 = SeaState {
        q,
        q_dot: Vector2::new(1.0, -2.0),
        theta: arm.forward(&q) + Vector2::new(0.05, -0.1),
        theta_dot: Vector2::new(-0.5, 0.3),
    };
    (plant, y0)
}

/// Unforced, undamped: energy is conserved, so its drift is integration error only.
/// Bounds (measured ~1e-12 and ~2e-9): RK4 at dt = 1e-4 below 1e-11 relative; DP5(4) at
/// rtol = atol = 1e-10 below 2e-8.
#[test]
fn energy_drift_of_unforced_plants() {
    let (plant, y0) = rigid();
    let (rk, dp) = (rk4_drift(&plant, y0), dopri5_drift(&plant, y0));
    eprintln!("rigid plant: relative energy drift RK4 {rk:.2e}, DP5(4) {dp:.2e}");
    assert!(rk < 1e-11 && dp < 2e-8);
    let (plant, y0) = paper();
    let (rk, dp) = (rk4_drift(&plant, y0), dopri5_drift(&plant, y0));
    eprintln!("paper plant: relative energy drift RK4 {rk:.2e}, DP5(4) {dp:.2e}");
    assert!(rk < 1e-11 && dp < 2e-8);
}

#[test]
fn bad_configurations_are_typed_errors() {
    let field = |e: ConfigError| e.field;
    assert_eq!(Rk4::new(0.0).map_err(field), Err("dt"));
    assert_eq!(Rk4::new(f64::NAN).map_err(field), Err("dt"));
    assert_eq!(Dopri5::new(0.0, 1e-6).map_err(field), Err("rtol"));
    assert_eq!(Dopri5::new(1e-16, 1e-6).map_err(field), Err("rtol"));
    assert_eq!(Dopri5::new(1e-6, -1.0).map_err(field), Err("atol"));
    let dp = Dopri5::new(1e-6, 1e-6).unwrap();
    assert_eq!(dp.with_step_limits(1e-3, 1e-4).map_err(field), Err("h_max"));
    assert_eq!(dp.with_step_limits(0.0, 1.0).map_err(field), Err("h_min"));
    assert!(dp.with_step_limits(1e-9, f64::INFINITY).is_ok());
    assert_eq!(
        dp.with_event_tolerance(0.0).map_err(field),
        Err("event_tol")
    );
    let e = Rk4::new(-1.0).unwrap_err();
    assert_eq!(e.to_string(), "`dt` must be finite and > 0, got -1");
}

#[derive(Debug, Clone, PartialEq)]
struct Refused;

#[test]
fn integration_failures_are_typed_errors() {
    // The right-hand side's own error passes through, with the time it failed at.
    let mut refuse_late = |t: f64, y: &V2| if t > 0.5 { Err(Refused) } else { Ok(*y) };
    let rk = Rk4::new(0.1).unwrap();
    match rk.integrate(&mut refuse_late, 0.0, &Y0, 1.0) {
        Err(IntegrateError::Rhs { t, source: Refused }) => assert!(t > 0.5 && t <= 0.6),
        other => panic!("{other:?}"),
    }
    let dp = Dopri5::new(1e-6, 1e-6).unwrap();
    assert!(matches!(
        dp.integrate(&mut refuse_late, 0.0, Y0, 1.0),
        Err(IntegrateError::Rhs {
            source: Refused,
            ..
        })
    ));
    // Backwards intervals.
    assert!(matches!(
        rk.integrate(&mut oscillator, 1.0, &Y0, 0.0),
        Err(IntegrateError::BadInterval { .. })
    ));
    assert!(matches!(
        dp.integrate(&mut oscillator, 0.0, Y0, f64::NAN),
        Err(IntegrateError::BadInterval { .. })
    ));
    // ẏ = y², y(0) = 1 blows up at t = 1: the adaptive step collapses just before it.
    let mut blow_up =
        |_t: f64, y: &V2| -> Result<V2, Infallible> { Ok(V2([y.0[0] * y.0[0], 0.0])) };
    match dp.integrate(&mut blow_up, 0.0, V2([1.0, 0.0]), 2.0) {
        Err(IntegrateError::StepUnderflow { t, .. }) => assert!((t - 1.0).abs() < 1e-3, "{t}"),
        other => panic!("{other:?}"),
    }
    // A fixed step far too large overflows instead.
    assert!(matches!(
        Rk4::new(1.0)
            .unwrap()
            .integrate(&mut blow_up, 0.0, &V2([1e200, 0.0]), 1.0),
        Err(IntegrateError::NonFinite { .. })
    ));
    // A non-finite guard is refused.
    let mut run = dp.start(0.0, Y0);
    assert!(matches!(
        run.advance_with_guard(&mut oscillator, &mut |_t, _y| f64::NAN, 1.0),
        Err(IntegrateError::NonFinite { what: "guard", .. })
    ));
}
