//! Shared pieces of the impedance-ctrl tests: the paper's settings and a small closed loop;
//! the binary's counting global allocator.
#![allow(dead_code)]

/// The allocations made on the calling thread while `f` runs, counted by the global allocator
/// the `allocation-counter` dev-dependency installs in the test binary (other threads' are
/// not seen: the harness runs other tests on other threads).
pub fn allocations_during(f: impl FnOnce()) -> usize {
    usize::try_from(allocation_counter::measure(f).count_total).unwrap_or(usize::MAX)
}

use impedance_ctrl::SeaModel;
use impedance_ctrl::{
    ActuatorConfig, ActuatorState, ControllerConfig, FilterConfig, Form, ImpedanceController,
    LinkCompensation, Measurement, NnConfig, Reference, ZTerm,
};
use nalgebra::{Matrix2, Vector2};
use sea_dynamics::{
    Elbow, Environment, InverseKinematics, Kinematics, OdeState, PaperPlant, PlanarTwoLink, Plant,
    RigidPlant, RigidState, Sea, SeaState, TaskSpace,
};

/// The paper's gains (Appendix C) with our open settings (D_d = 4, β = 10, P = 10), the
/// derived A15 and a fast filter (1000 rad/s), no soft start.
pub fn config(form: Form, sea: bool) -> ControllerConfig {
    let mut c = ControllerConfig::default();
    c.form = form;
    c.literal_z_term = ZTerm::Derived;
    if !sea {
        c.actuator = ActuatorConfig::Rigid;
    }
    c.command_filter = FilterConfig::linear(1000.0, 1.0);
    c.force_rate_time_constant = 0.01;
    c.start_blend = None;
    c.expected_wall_stiffness = None;
    c
}

/// The paper's network (Appendix C) with our input scaling and the rigid arm's width 3,
/// adapting.
pub fn nn_config() -> NnConfig {
    NnConfig::default().with_width(3.0)
}

pub fn task() -> TaskSpace<PlanarTwoLink, 2> {
    TaskSpace::new(PlanarTwoLink::paper(), Elbow::Positive)
}

/// What a closed-loop run produced.
pub struct Run {
    pub final_x: Vector2<f64>,
    pub final_force: Vector2<f64>,
    pub max_error: f64,
    pub max_command: f64,
}

/// Closes the loop of `c` around the paper plant (SEA) or the rigid plant, in task space,
/// from rest at `x0`, for `duration` s at 1 kHz with 10 RK4 substeps; `reference(t)`.
pub fn run<L: LinkCompensation<2>, E: Environment<2> + Copy>(
    c: &mut ImpedanceController<L, 2>,
    env: E,
    x0: Vector2<f64>,
    reference: impl Fn(f64) -> Reference<2>,
    duration: f64,
) -> Run {
    let arm = PlanarTwoLink::paper();
    let task = task();
    let dt = 1e-3;
    let q0 = arm.inverse(&x0, Elbow::Positive).unwrap();
    let measure = |q: &Vector2<f64>, qd: &Vector2<f64>, act: Option<ActuatorState<2>>| {
        let ts = task.at_joint(q, qd).unwrap();
        Measurement {
            x: ts.x,
            x_dot: ts.x_dot,
            actuator: act,
            force: env.contact(&ts.x, &ts.x_dot).force,
        }
    };
    let mut out = Run {
        final_x: x0,
        final_force: Vector2::zeros(),
        max_error: 0.0,
        max_command: 0.0,
    };
    let steps = (duration / dt).round() as usize;
    if c.law().sea().is_some() {
        let plant = PaperPlant {
            arm,
            sea: Sea::paper(),
            env,
        };
        let m0 = measure(&q0, &Vector2::zeros(), None);
        let theta0 = c
            .initial_actuator_position(&m0, &reference(0.0), dt)
            .unwrap()
            .unwrap();
        let mut y = SeaState {
            q: q0,
            q_dot: Vector2::zeros(),
            theta: theta0,
            theta_dot: Vector2::zeros(),
        };
        for k in 0..steps {
            let act = ActuatorState {
                theta: y.theta,
                theta_dot: y.theta_dot,
                transmission: None,
            };
            let m = measure(&y.q, &y.q_dot, Some(act));
            let u = c.step(&m, &reference(k as f64 * dt), dt).unwrap();
            record(&mut out, c, &m, &u);
            y = hold(&plant, y, &u, dt);
        }
        out.final_x = arm.forward(&y.q);
    } else {
        let plant = RigidPlant { arm, env };
        let mut y = RigidState {
            q: q0,
            q_dot: Vector2::zeros(),
        };
        for k in 0..steps {
            let m = measure(&y.q, &y.q_dot, None);
            let u = c.step(&m, &reference(k as f64 * dt), dt).unwrap();
            record(&mut out, c, &m, &u);
            y = hold(&plant, y, &(arm.jacobian(&y.q).transpose() * u), dt);
        }
        out.final_x = arm.forward(&y.q);
    }
    out
}

fn record<L: LinkCompensation<2>>(
    out: &mut Run,
    c: &ImpedanceController<L, 2>,
    m: &Measurement<2>,
    u: &Vector2<f64>,
) {
    out.final_force = m.force;
    out.max_error = out.max_error.max(c.diagnostics().e.norm());
    out.max_command = out.max_command.max(u.amax());
}

/// Holds `u` over `dt` with 10 RK4 substeps.
pub fn hold<P: Plant<2>>(plant: &P, mut y: P::State, u: &Vector2<f64>, dt: f64) -> P::State {
    let h = dt / 10.0;
    for _ in 0..10 {
        let k1 = plant.derivative(&y, u).unwrap();
        let k2 = plant.derivative(&y.add_scaled(h / 2.0, &k1), u).unwrap();
        let k3 = plant.derivative(&y.add_scaled(h / 2.0, &k2), u).unwrap();
        let k4 = plant.derivative(&y.add_scaled(h, &k3), u).unwrap();
        y = y
            .add_scaled(h / 6.0, &k1)
            .add_scaled(h / 3.0, &k2)
            .add_scaled(h / 3.0, &k3)
            .add_scaled(h / 6.0, &k4);
    }
    y
}

/// A constant desired point.
pub fn fixed(x: Vector2<f64>) -> impl Fn(f64) -> Reference<2> {
    move |_| Reference {
        x,
        x_dot: Vector2::zeros(),
        x_ddot: Vector2::zeros(),
    }
}

/// The errors of the consistent SEA law at one state and their rates along the plant's motion.
pub struct ErrorRates {
    pub z: Vector2<f64>,
    pub z_dot: Vector2<f64>,
    pub eta: Vector2<f64>,
    pub eta_dot: Vector2<f64>,
    pub theta_tilde: Vector2<f64>,
    pub theta_tilde_dot: Vector2<f64>,
}

/// `V̇` of `V = ½zᵀM_x z + ½ηᵀM_p η + ½ϑ̃ᵀPϑ̃` at joint state `(q, q̇)`, with `Ṁ_x` by central
/// differences along `q̇` (`docs/math.md` §3.2).
pub fn lyapunov_rate(
    task: &TaskSpace<PlanarTwoLink, 2>,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    p: &Matrix2<f64>,
    sea: &SeaModel<2>,
    r: &ErrorRates,
) -> f64 {
    let step = 1e-6;
    let m_at = |s: f64| task.at_joint(&(q + qd * s), qd).unwrap().terms.inertia;
    let m = m_at(0.0);
    let m_dot: Matrix2<f64> = (m_at(step) - m_at(-step)) / (2.0 * step);
    r.z.dot(&(m * r.z_dot))
        + 0.5 * r.z.dot(&(m_dot * r.z))
        + r.eta.dot(&(sea.sea.inertia() * r.eta_dot))
        + r.theta_tilde.dot(&(p * r.theta_tilde_dot))
}

/// Sample `k` (1 ms apart) of the rigid paper arm whose end effector moves along a line at
/// `(−0.1, 0.2)` m/s from `[0.85; 0.1]` m, with the measured rate `J q̇` of a fixed joint rate
/// (not the line's: only a law that reads the rate sees it), pressed by `force`.
pub fn rigid_line_sample(k: usize, force: Vector2<f64>) -> Measurement<2> {
    let arm = PlanarTwoLink::paper();
    let t = k as f64 * 1e-3;
    let q = arm
        .inverse(
            &Vector2::new(0.85 - 0.1 * t, 0.1 + 0.2 * t),
            Elbow::Positive,
        )
        .unwrap();
    impedance_ctrl::PlantKind::Rigid.measure(&arm, &q, &Vector2::new(0.2, -0.1), None, |_, _| force)
}
