//! Energy bookkeeping of the plants, integrated by a fixed-step classical RK4 written here
//! (the crate has no integrator): with `u = 0` and nothing dissipating, kinetic + gravity +
//! SEA spring + wall spring energy is conserved; with wall damping it never increases.
//!
//! Drifts are relative to an energy scale `E_s`: the initial kinetic and spring energies plus
//! the full range of the gravitational energy, `2 g (m1 lc1 + m2 (l1 + lc2))` (the total energy
//! itself can be near zero, since `U = 0` at the height of the base).

use nalgebra::Vector2;
use sea_dynamics::{
    Elbow, Environment, FreeSpace, InverseKinematics, JointSeaPlant, Kinematics, LinkDynamics,
    OdeState, PaperPlant, PlanarTwoLink, Plant, RigidPlant, RigidState, Sea, SeaState, Wall,
};

const DT: f64 = 1e-4;
const DURATION: f64 = 5.0;

/// One classical Runge–Kutta step under a held input.
fn rk4_step<P: Plant<2>>(plant: &P, y: &P::State, u: &Vector2<f64>, h: f64) -> P::State {
    let f = |y: &P::State| plant.derivative(y, u).expect("finite, regular state");
    let k1 = f(y);
    let k2 = f(&y.add_scaled(0.5 * h, &k1));
    let k3 = f(&y.add_scaled(0.5 * h, &k2));
    let k4 = f(&y.add_scaled(h, &k3));
    y.add_scaled(h / 6.0, &k1)
        .add_scaled(h / 3.0, &k2)
        .add_scaled(h / 3.0, &k3)
        .add_scaled(h / 6.0, &k4)
}

/// What an unforced run measured.
struct Run {
    /// max |E(t) − E(0)| / E_s.
    drift: f64,
    /// Largest single-step increase of E, relative to E_s (for dissipative runs).
    max_rise: f64,
    /// max (E(t) − E(0)) / E_s.
    max_above_initial: f64,
    /// E(0) − E(T), relative to E_s.
    loss: f64,
    /// Steps spent in contact, and contact onsets.
    contact_steps: usize,
    onsets: usize,
}

fn run<P: Plant<2>>(plant: &P, y0: P::State, scale: f64) -> Run {
    let zero = Vector2::zeros();
    let e0 = plant.energy(&y0).unwrap();
    let (mut y, mut e_prev) = (y0, e0);
    let mut out = Run {
        drift: 0.0,
        max_rise: f64::NEG_INFINITY,
        max_above_initial: f64::NEG_INFINITY,
        loss: 0.0,
        contact_steps: 0,
        onsets: 0,
    };
    let mut was_in = plant.contact(&y).in_contact;
    let steps = (DURATION / DT).round() as usize;
    for _ in 0..steps {
        y = rk4_step(plant, &y, &zero, DT);
        assert!(y.is_finite());
        let e = plant.energy(&y).unwrap();
        out.drift = out.drift.max((e - e0).abs() / scale);
        out.max_rise = out.max_rise.max((e - e_prev) / scale);
        out.max_above_initial = out.max_above_initial.max((e - e0) / scale);
        e_prev = e;
        let now_in = plant.contact(&y).in_contact;
        out.contact_steps += now_in as usize;
        out.onsets += (now_in && !was_in) as usize;
        was_in = now_in;
    }
    out.loss = (e0 - e_prev) / scale;
    out
}

/// `2 g (m1 lc1 + m2 (l1 + lc2))` for the uniform-rod paper arm: 2·9.81·(1.4 + 1.717).
fn gravity_range() -> f64 {
    2.0 * 9.81 * (2.0 * 0.7 + 0.85 * (1.4 + 0.62))
}

fn q0() -> Vector2<f64> {
    PlanarTwoLink::paper()
        .inverse(&Vector2::new(0.85, 0.1), Elbow::Positive)
        .unwrap()
}

/// Bound on the relative drift of the smooth (contact-free) runs.
///
/// Measured at DT = 1e-4 over 5 s: rigid 1.6e-14, paper plant 4.4e-14, joint-SEA plant
/// 1.9e-13 (its fastest mode, √(200/0.5) = 20 rad/s, gives ω·DT = 2e-3; doubling DT raises it
/// ~10×, RK4's fourth order plus rounding). 1e-11 leaves a 50× margin, while a model error is
/// orders of magnitude above it: scaling one Coriolis entry, `C21`, by 0.9 gives drifts of
/// 5e-3 to 8e-3 in every run of this file (checked by hand once, by mutating the source).
const SMOOTH_BOUND: f64 = 1e-11;

/// Bound on the relative drift of the runs that hit an undamped wall.
///
/// The wall force `k max(0, δ)` is only C⁰ in the state at the surface, so the step that
/// straddles a crossing loses RK4's order: its energy error depends on where in the step the
/// surface lies, between DT² and DT⁴. Measured at DT = 1e-4: paper plant 2.3e-8 (3 contacts),
/// rigid arm 6.8e-10 (1 contact); at DT = 2e-4 they grow to 3.1e-7 and 2.1e-9. 1e-6 leaves a
/// 40× margin for unlucky alignments.
const WALL_BOUND: f64 = 1e-6;

#[test]
fn rigid_arm_conserves_energy_in_free_space() {
    let arm = PlanarTwoLink::paper();
    let plant = RigidPlant {
        arm,
        env: FreeSpace,
    };
    let y0 = RigidState {
        q: q0(),
        q_dot: Vector2::new(1.5, -2.0),
    };
    let scale = arm.kinetic_energy(&y0.q, &y0.q_dot).unwrap() + gravity_range();
    let r = run(&plant, y0, scale);
    eprintln!("rigid/free: drift {:.3e}", r.drift);
    assert!(
        r.drift < SMOOTH_BOUND,
        "drift {:.3e} > {SMOOTH_BOUND:e}",
        r.drift
    );
}

fn sea_state(theta_offset: Vector2<f64>, q: Vector2<f64>, theta: Vector2<f64>) -> SeaState<2> {
    SeaState {
        q,
        q_dot: Vector2::new(0.8, -1.2),
        theta: theta + theta_offset,
        theta_dot: Vector2::new(-0.3, 0.5),
    }
}

fn sea_scale<P: Plant<2, State = SeaState<2>>>(plant: &P, y: &SeaState<2>, u: f64) -> f64 {
    // Everything but gravity is non-negative: E(0) − U(0) is the kinetic + spring part.
    plant.energy(y).unwrap() - u + gravity_range()
}

#[test]
fn paper_plant_conserves_energy_in_free_space() {
    let arm = PlanarTwoLink::paper();
    let plant = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: FreeSpace,
    };
    let q = q0();
    let y0 = sea_state(Vector2::new(0.1, -0.2), q, arm.forward(&q));
    let scale = sea_scale(&plant, &y0, arm.potential_energy(&q).unwrap());
    let r = run(&plant, y0, scale);
    eprintln!("paper/free: drift {:.3e}", r.drift);
    assert!(
        r.drift < SMOOTH_BOUND,
        "drift {:.3e} > {SMOOTH_BOUND:e}",
        r.drift
    );
}

#[test]
fn joint_sea_plant_conserves_energy_in_free_space() {
    let arm = PlanarTwoLink::paper();
    // Motor inertia 0.5 kg m², spring 200 N m/rad per joint: ω up to ~20 rad/s.
    let plant = JointSeaPlant {
        arm,
        sea: Sea::isotropic(0.5, 200.0).unwrap(),
        env: FreeSpace,
    };
    let q = q0();
    let y0 = sea_state(Vector2::new(0.05, -0.1), q, q);
    let scale = sea_scale(&plant, &y0, arm.potential_energy(&q).unwrap());
    let r = run(&plant, y0, scale);
    eprintln!("joint-sea/free: drift {:.3e}", r.drift);
    assert!(
        r.drift < SMOOTH_BOUND,
        "drift {:.3e} > {SMOOTH_BOUND:e}",
        r.drift
    );
}

/// The paper plant with its actuator point 1.2 m above the tip (72 N against the arm's
/// ~28 N weight): the spring lifts the arm
/// into the wall at y = 0.4 m, and it bounces on and off it.
fn wall_run(damping: f64) -> Run {
    let arm = PlanarTwoLink::paper();
    let wall = Wall::new(Vector2::new(0.0, 1.0), 0.4, 500.0, damping).unwrap();
    let plant = PaperPlant {
        arm,
        sea: Sea::paper(),
        env: wall,
    };
    let q = q0();
    let y0 = SeaState {
        q,
        q_dot: Vector2::zeros(),
        theta: arm.forward(&q) + Vector2::new(0.0, 1.2),
        theta_dot: Vector2::zeros(),
    };
    assert_eq!(wall.energy(&arm.forward(&q)), 0.0);
    let scale = sea_scale(&plant, &y0, arm.potential_energy(&q).unwrap());
    run(&plant, y0, scale)
}

/// Looser bound than the smooth runs: see [`WALL_BOUND`].
#[test]
fn paper_plant_conserves_energy_against_an_undamped_wall() {
    let r = wall_run(0.0);
    eprintln!(
        "paper/wall: drift {:.3e}, {} onsets, {} steps in contact",
        r.drift, r.onsets, r.contact_steps
    );
    assert!(
        r.onsets >= 2,
        "the run must exercise contact: {} onsets",
        r.onsets
    );
    assert!(r.contact_steps > 1000);
    assert!(r.drift < WALL_BOUND, "drift {:.3e}", r.drift);
}

#[test]
fn rigid_arm_conserves_energy_against_an_undamped_wall() {
    let arm = PlanarTwoLink::paper();
    let plant = RigidPlant {
        arm,
        env: Wall::paper(),
    };
    // Thrown upwards from below the wall: x = (0.85, 0.1), ẋ = (0, 2) m/s.
    let q = q0();
    let qd = arm
        .jacobian(&q)
        .lu()
        .solve(&Vector2::new(0.0, 2.0))
        .unwrap();
    let y0 = RigidState { q, q_dot: qd };
    let scale = arm.kinetic_energy(&q, &qd).unwrap() + gravity_range();
    let r = run(&plant, y0, scale);
    eprintln!(
        "rigid/wall: drift {:.3e}, {} onsets, {} steps in contact",
        r.drift, r.onsets, r.contact_steps
    );
    assert!(r.onsets >= 1);
    assert!(r.drift < WALL_BOUND, "drift {:.3e}", r.drift);
}

/// With a damper the energy only goes down: no step may raise it, nor may it ever exceed its
/// initial value, by more than the integration error at a crossing; and over the run a clear
/// share is dissipated.
///
/// Measured: largest single-step rise 2.9e-15 (rounding), total loss 9.3e-2 of E_s over three
/// contacts (~5e-5 per contact step on average, which a damper of the wrong sign would add
/// instead). The allowance is one crossing's RK4 error, ≤ 2.3e-8 in the undamped run: 1e-7.
#[test]
fn damped_wall_never_adds_energy() {
    let r = wall_run(20.0);
    eprintln!(
        "paper/damped wall: max single-step rise {:.3e}, max rise over E(0) {:.3e}, loss {:.3e}, {} onsets",
        r.max_rise, r.max_above_initial, r.loss, r.onsets
    );
    assert!(
        r.onsets >= 2,
        "the run must exercise contact: {} onsets",
        r.onsets
    );
    assert!(
        r.max_rise < 1e-7,
        "energy rose by {:.3e} in one step",
        r.max_rise
    );
    assert!(
        r.max_above_initial < 1e-7,
        "energy exceeded E(0) by {:.3e}",
        r.max_above_initial
    );
    assert!(r.loss > 1e-2, "dissipated only {:.3e}", r.loss);
}
