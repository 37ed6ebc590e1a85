//! `JointSpace`: a joint-space compensation serving a task-space law (`docs/math.md` §4,
//! *Coordinates of the network*).
//!
//! The reference is independent of the mapping under test: the task-space model
//! `M_x Ȧ + C_x A + G_x` of `sea_dynamics::TaskSpace` (itself checked against the joint-space
//! dynamics in `sea-dynamics/tests/identities.rs`).

use crate::common;

use impedance_ctrl::compensation::{Adaptation, CompensationInput, Estimate, frozen};
use impedance_ctrl::{
    ControlError, JointSpace, Learning, LinkCompensation, ModelCompensation, NnCompensation,
};
use nalgebra::{DMatrix, Matrix2, Vector2};
use proptest::prelude::*;
use sea_dynamics::{Elbow, InverseKinematics, Kinematics, LinkDynamics, PlanarTwoLink};

/// Task signals at the joint state `(q, q̇)` with reference rates `A`, `Ȧ`.
fn task_input(
    q: Vector2<f64>,
    qd: Vector2<f64>,
    a: Vector2<f64>,
    a_dot: Vector2<f64>,
) -> CompensationInput<2> {
    let arm = PlanarTwoLink::paper();
    CompensationInput {
        q: arm.forward(&q),
        q_dot: arm.jacobian(&q) * qd,
        a,
        a_dot,
    }
}

fn vec2() -> impl Strategy<Value = Vector2<f64>> {
    (-2.0..2.0f64, -2.0..2.0f64).prop_map(|(a, b)| Vector2::new(a, b))
}

proptest! {
    /// With the joint-space model inside, `J⁻ᵀ(M q̈_r + C q̇_r + G)` is the task-space model's
    /// `M_x Ȧ + C_x A + G_x`, and the inertia `J⁻ᵀ M J⁻¹` is `M_x`.
    #[test]
    fn the_joint_model_gives_the_task_model(
        q1 in -3.0..3.0f64,
        q2 in 0.3..2.8f64,
        qd in vec2(),
        a in vec2(),
        a_dot in vec2(),
    ) {
        let input = task_input(Vector2::new(q1, q2), qd, a, a_dot);
        let on_joints = JointSpace::new(common::task(), ModelCompensation::new(PlanarTwoLink::paper()));
        let task = ModelCompensation::new(common::task());
        let got = on_joints.estimate(&input, &mut on_joints.scratch()).unwrap();
        let want = task.estimate(&input, &mut ()).unwrap();
        let scale = 1.0 + want.h.norm();
        prop_assert!((got.h - want.h).norm() < 1e-9 * scale, "h {} vs {}", got.h, want.h);
        let (mi, mw) = (got.inertia.unwrap(), want.inertia.unwrap());
        prop_assert!((mi - mw).norm() < 1e-9 * (1.0 + mw.norm()));
    }
}

/// Records the signal it is adapted with (its scratch records the input it is evaluated
/// at); `h` is the joint-space input `A`.
#[derive(Debug, Clone, Default)]
struct Recorder {
    signal: Option<Vector2<f64>>,
    frozen: bool,
}

impl LinkCompensation<2> for Recorder {
    type Scratch = Option<CompensationInput<2>>;

    fn scratch(&self) -> Self::Scratch {
        None
    }

    fn estimate(
        &self,
        input: &CompensationInput<2>,
        scratch: &mut Self::Scratch,
    ) -> Result<Estimate<2>, ControlError> {
        *scratch = Some(*input);
        Ok(Estimate {
            h: input.a,
            inertia: None,
        })
    }

    fn adapt(
        &mut self,
        adaptation: &Adaptation<2>,
        _scratch: &mut Self::Scratch,
    ) -> Result<(), ControlError> {
        self.signal = Some(adaptation.signal);
        Ok(())
    }

    fn learning(&self) -> Option<&dyn Learning> {
        Some(self)
    }

    fn learning_mut(&mut self) -> Option<&mut dyn Learning> {
        Some(self)
    }
}

impl Learning for Recorder {
    fn weight_norms(&self) -> [f64; 3] {
        [0.0; 3]
    }

    fn adapting(&self) -> bool {
        !self.frozen
    }

    fn set_adapting(&mut self, on: bool) {
        self.frozen = !on;
    }
}

/// The joint signals handed on are `q`, `q̇ = J⁻¹ẋ`, `q̇_r = J⁻¹ A`, `q̈_r = J⁻¹(Ȧ − J̇ q̇_r)`,
/// the adaptation signal is `J⁻¹ s`, and the estimate comes back as `J⁻ᵀ h_q`.
#[test]
fn signals_are_mapped_through_the_jacobian() {
    let arm = PlanarTwoLink::paper();
    let (q, qd) = (Vector2::new(0.4, 1.9), Vector2::new(0.3, -0.7));
    let (a, a_dot) = (Vector2::new(0.2, -0.1), Vector2::new(1.5, 0.5));
    let input = task_input(q, qd, a, a_dot);
    let j = arm.jacobian(&q);
    let j_inv = j.try_inverse().unwrap();
    let s = Vector2::new(0.05, -0.02);
    let mut c = JointSpace::new(common::task(), Recorder::default());
    let mut scratch = c.scratch();
    let h = c.estimate(&input, &mut scratch).unwrap().h;
    c.adapt(
        &Adaptation {
            signal: s,
            dt: 1e-3,
        },
        &mut scratch,
    )
    .unwrap();
    let seen = scratch.inner().unwrap();
    let qd_r = j_inv * a;
    let qdd_r = j_inv * (a_dot - arm.jacobian_dot(&q, &qd) * qd_r);
    for (got, want) in [
        (seen.q, q),
        (seen.q_dot, qd),
        (seen.a, qd_r),
        (seen.a_dot, qdd_r),
        (c.inner().signal.unwrap(), j_inv * s),
        (h, j_inv.transpose() * qd_r),
    ] {
        assert!((got - want).norm() < 1e-12, "{got} vs {want}");
    }
}

/// A point the arm cannot reach is an error of the link model, not a panic.
#[test]
fn unreachable_points_are_errors() {
    let c = JointSpace::new(common::task(), Recorder::default());
    let input = CompensationInput {
        q: Vector2::new(5.0, 0.0),
        q_dot: Vector2::zeros(),
        a: Vector2::zeros(),
        a_dot: Vector2::zeros(),
    };
    let mut scratch = c.scratch();
    assert!(matches!(
        c.estimate(&input, &mut scratch),
        Err(ControlError::Model(_))
    ));
    assert!(scratch.inner().is_none());
}

/// The frozen copy freezes the inner compensation (a fixed model has none).
#[test]
fn frozen_follows_the_inner_compensation() {
    let with_recorder = JointSpace::new(common::task(), Recorder::default());
    let copy = frozen(&with_recorder).expect("a learning compensation");
    assert!(copy.inner().frozen && !with_recorder.inner().frozen);
    let with_model = JointSpace::new(
        common::task(),
        ModelCompensation::new(PlanarTwoLink::paper()),
    );
    assert!(frozen(&with_model).is_none());
}

/// One sample of the paper's trajectory: the network inputs in task and in joint
/// coordinates, the true `h` in each, and `J⁻ᵀ` (joint to task forces).
struct Sample {
    task: CompensationInput<2>,
    joint: CompensationInput<2>,
    h_task: Vector2<f64>,
    h_joint: Vector2<f64>,
    j_inv_t: Matrix2<f64>,
}

/// `n` samples of `x_d(t)` over the paper's 40 s, with the wall at `y = 0.4` holding the
/// end effector as the contact does, on the rigid robot tracking it exactly (`A = ẋ`,
/// `Ȧ = ẍ`).
fn trajectory(n: usize) -> Vec<Sample> {
    let arm = PlanarTwoLink::paper();
    (0..n)
        .map(|k| {
            let t = 40.0 * k as f64 / n as f64;
            let mut x = Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin());
            let mut xd = Vector2::new(0.1 * t.cos() - t.sin(), 0.2 * (0.2 * t).cos());
            let mut xdd = Vector2::new(-0.1 * t.sin() - t.cos(), -0.04 * (0.2 * t).sin());
            if x[1] > 0.4 {
                (x[1], xd[1], xdd[1]) = (0.4, 0.0, 0.0);
            }
            let q = arm.inverse(&x, Elbow::Positive).unwrap();
            let j_inv = arm.jacobian(&q).try_inverse().unwrap();
            let qd = j_inv * xd;
            let qdd = j_inv * (xdd - arm.jacobian_dot(&q, &qd) * qd);
            let terms = arm.dynamics(&q, &qd).unwrap();
            let h_joint = terms.inertia * qdd + terms.coriolis * qd + terms.gravity;
            Sample {
                task: CompensationInput {
                    q: x,
                    q_dot: xd,
                    a: xd,
                    a_dot: xdd,
                },
                joint: CompensationInput {
                    q,
                    q_dot: qd,
                    a: qd,
                    a_dot: qdd,
                },
                h_task: j_inv.transpose() * h_joint,
                h_joint,
                j_inv_t: j_inv.transpose(),
            }
        })
        .collect()
}

/// The network's regressor at `s`: `h_i = Σ_j (w_M,ij·φ) Ȧ_j + Σ_j (w_C,ij·φ) A_j + w_G,i·φ`
/// is linear in the weights of row `i` with the row `[φ Ȧ_1, φ Ȧ_2, φ A_1, φ A_2, φ]`.
fn regressor(nn: &NnCompensation<2, 9>, s: &CompensationInput<2>) -> Vec<f64> {
    let mut phi = vec![0.0; nn.net().nodes()];
    nn.net().basis_into(&nn.network_input(s), &mut phi).unwrap();
    let factors = [s.a_dot[0], s.a_dot[1], s.a[0], s.a[1], 1.0];
    factors
        .iter()
        .flat_map(|f| phi.iter().map(move |p| p * f))
        .collect()
}

/// RMS over the odd samples of the task-space error of the ridge fit, on the even samples,
/// of the network's `h` to `target` (in the network's coordinates, mapped to task space by
/// `to_task`).
fn held_out_task_rms(
    nn: &NnCompensation<2, 9>,
    samples: &[Sample],
    input: impl Fn(&Sample) -> &CompensationInput<2>,
    target: impl Fn(&Sample) -> Vector2<f64>,
    to_task: impl Fn(&Sample) -> Matrix2<f64>,
) -> f64 {
    let (fit, held_out): (Vec<_>, Vec<_>) =
        samples.iter().enumerate().partition(|(k, _)| k % 2 == 0);
    let rows: Vec<Vec<f64>> = fit.iter().map(|(_, s)| regressor(nn, input(s))).collect();
    let x = DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j]);
    let y = DMatrix::from_fn(fit.len(), 2, |i, j| target(fit[i].1)[j]);
    let normal = x.tr_mul(&x) + DMatrix::identity(x.ncols(), x.ncols()) * 1e-8;
    let weights = normal.cholesky().unwrap().solve(&x.tr_mul(&y));
    let sq: f64 = held_out
        .iter()
        .map(|(_, s)| {
            let r = DMatrix::from_row_slice(1, weights.nrows(), &regressor(nn, input(s)));
            let p = &r * &weights;
            (to_task(s) * (Vector2::new(p[0], p[1]) - target(s))).norm_squared()
        })
        .sum();
    (sq / held_out.len() as f64).sqrt()
}

/// Why the network learns on the joints: along the paper's trajectory the best weights of the
/// same 256-node network leave a far smaller error of `h` in joint coordinates (`M(q)`,
/// `C(q, q̇)`, `G(q)`, smooth in the angles) than in task coordinates (`M_x = J⁻ᵀ M J⁻¹`, …,
/// which grow near the inner singular circle the path passes at 0.29 m).
#[test]
fn the_network_represents_the_joint_terms_better() {
    let samples = trajectory(3000);
    let task_nn = NnCompensation::<2, 9>::new(&common::nn_config().with_width(2.4)).unwrap();
    let mut joint_cfg = common::nn_config().with_width(2.4);
    joint_cfg.scale.position_offset = vec![-1.04, 2.5];
    // q1 spans a full turn on the path ([−4.18, 2.10] rad), q2 [2.04, 2.96] rad.
    joint_cfg.scale.position = std::f64::consts::PI;
    let joint_nn = NnCompensation::<2, 9>::new(&joint_cfg).unwrap();
    let task = held_out_task_rms(
        &task_nn,
        &samples,
        |s| &s.task,
        |s| s.h_task,
        |_| Matrix2::identity(),
    );
    let joint = held_out_task_rms(
        &joint_nn,
        &samples,
        |s| &s.joint,
        |s| s.h_joint,
        |s| s.j_inv_t,
    );
    let scale = (samples.iter().map(|s| s.h_task.norm_squared()).sum::<f64>()
        / samples.len() as f64)
        .sqrt();
    println!(
        "RMS |h| {scale:.2} N; held-out RMS error: task network {task:.3} N, joint network {joint:.3} N"
    );
    assert!(joint < task / 3.0, "joint {joint} vs task {task}");
}
