//! The step is staged: the network is evaluated without being changed and adapted only when
//! the step commits. A step that fails after the network was evaluated (a command that
//! overflows) leaves the weights and every other state as they were; the network stepped
//! alone, as the law steps it, gives the fused step's predictions and weights (its `Ĉ` rows
//! driven by the `A` of the step before). Staging the update with the estimate
//! (`estimate_staged`, what the controller does where the signal is known before the
//! estimate) gives the same commands and weights, bit for bit, as estimating and then
//! adapting.

use crate::common;

use impedance_ctrl::{
    Adaptation, CompensationInput, ControlError, Estimate, Form, ImpedanceController, JointSpace,
    Learning, LinkCompensation, Measurement, NnCompensation, NnConfig, NnCoordinates, NnInputScale,
    Reference,
};
use nalgebra::Vector2;
use rbfnn::BlockStep;
use sea_dynamics::{FreeSpace, Wall};

fn sample(k: usize) -> (Measurement<2>, Reference<2>) {
    let m = common::rigid_line_sample(k, Vector2::new(0.0, 1.0));
    let r = Reference {
        x: Vector2::new(1.0, 0.0),
        x_dot: Vector2::new(0.1, 0.2),
        x_ddot: Vector2::new(0.0, 0.5),
    };
    (m, r)
}

/// The compensation's input at sample `k` (`A = ẋ_d`, `Ȧ = ẍ_d`) and the signal `s = ẋ − ẋ_d`.
fn sample_input(k: usize) -> (CompensationInput<2>, Vector2<f64>) {
    let (m, r) = sample(k);
    let input = CompensationInput {
        q: m.x,
        q_dot: m.x_dot,
        a: r.x_dot,
        a_dot: r.x_ddot,
    };
    (input, m.x_dot - r.x_dot)
}

#[test]
fn an_overflowing_command_changes_nothing() {
    for form in [Form::Consistent, Form::Literal] {
        let law = common::config(form, false).validate::<2>().unwrap();
        let nn = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
        let mut c = ImpedanceController::new(law, nn).record_weight_norms(true);
        for k in 0..50 {
            let (m, r) = sample(k);
            c.step(&m, &r, 1e-3).unwrap();
        }
        let twin = c.clone();
        let weights = c.compensation().weights().to_vec();
        assert!(weights.iter().any(|&w| w != 0.0), "the network has learnt");
        // A finite but enormous velocity: z and K_1 z overflow to infinity in the command.
        let (mut m, r) = sample(50);
        m.x_dot[0] = 1e307;
        assert_eq!(c.step(&m, &r, 1e-3), Err(ControlError::NonFiniteOutput));
        assert_eq!(c.compensation().weights().to_vec(), weights, "{form:?}");
        assert_eq!(c.diagnostics(), twin.diagnostics());
        let mut twin = twin;
        for k in 50..60 {
            let (m, r) = sample(k);
            let (a, b) = (
                c.step(&m, &r, 1e-3).unwrap(),
                twin.step(&m, &r, 1e-3).unwrap(),
            );
            assert_eq!(
                a.map(f64::to_bits),
                b.map(f64::to_bits),
                "{form:?} step {k}"
            );
        }
    }
}

/// `estimate` then `adapt` is the fused `RbfNet::predict_adapt` with the law's adaptation law
/// and row signals `s_i Ȧ_j`, `s_i A_j`, `s_i` (the paper's (17)): same `h`, same weights.
#[test]
fn the_network_stepped_alone_is_the_fused_step() {
    let mut nn = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
    let mut scratch = nn.scratch();
    let (net, law) = (nn.net().clone(), nn.adapt_law().clone());
    let mut fused = nn.weights().clone();
    let mut phi = net.basis_buffer();
    let mut out = vec![0.0; 10];
    // The Ĉ rows adapt with `A` of the step before (the step's own on the first).
    let mut previous_a = None;
    for k in 0..200 {
        let (m, r) = sample(k);
        let input = impedance_ctrl::CompensationInput {
            q: m.x,
            q_dot: m.x_dot,
            a: r.x_dot + Vector2::new(k as f64 * 0.002, -(k as f64) * 0.003),
            a_dot: r.x_ddot + Vector2::new(0.0, k as f64 * 0.01),
        };
        let regressor_a: Vector2<f64> = previous_a.unwrap_or(input.a);
        previous_a = Some(input.a);
        let s = m.x_dot - r.x_dot;
        let h = nn.estimate(&input, &mut scratch).unwrap().h;
        nn.adapt(
            &Adaptation {
                signal: s,
                dt: 1e-3,
            },
            &mut scratch,
        )
        .unwrap();
        let signals: Vec<f64> = (0..10)
            .map(|row| match row {
                0..4 => s[row / 2] * input.a_dot[row % 2],
                4..8 => s[(row - 4) / 2] * regressor_a[row % 2],
                _ => s[row - 8],
            })
            .collect();
        // The compensation publishes the same signals (with the `A` its update takes).
        let mut published = vec![0.0; 10];
        let lagged = CompensationInput {
            a: regressor_a,
            ..input
        };
        nn.adaptation_signals(&lagged, &s, &mut published).unwrap();
        assert_eq!(published, signals, "step {k}");
        net.predict_adapt(
            &nn.network_input(&input),
            1e-3,
            &mut phi,
            &mut [BlockStep {
                block: &mut fused,
                law: &law,
                signals: &signals,
                out: &mut out,
            }],
        )
        .unwrap();
        // h_i = Σ_j M̂_ij Ȧ_j + Σ_j Ĉ_ij A_j + Ĝ_i from the fused predictions.
        let want = Vector2::from_fn(|i, _| {
            (0..2).map(|j| out[2 * i + j] * input.a_dot[j]).sum::<f64>()
                + (0..2).map(|j| out[4 + 2 * i + j] * input.a[j]).sum::<f64>()
                + out[8 + i]
        });
        assert_eq!(h, want, "step {k}");
        assert_eq!(nn.weights(), &fused, "step {k}");
    }
    assert!(nn.weight_norms().iter().all(|&n| n > 0.0));
}

/// The adaptation signals need one entry per stacked row, and say so otherwise.
#[test]
fn adaptation_signals_refuse_a_wrong_length() {
    let nn = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
    let (input, s) = sample_input(0);
    for len in [0, 9, 11] {
        let mut signals = vec![0.0; len];
        assert_eq!(
            nn.adaptation_signals(&input, &s, &mut signals),
            Err(ControlError::Network(rbfnn::RbfError::LengthMismatch {
                what: "signals",
                expected: 10,
                got: len
            }))
        );
    }
}

/// `L` without its staging: the trait's default `estimate_staged` (the estimate alone), so
/// the controller adapts in a second pass at commit, as before staging.
#[derive(Debug, Clone)]
struct Unstaged<L>(L);

impl<L: LinkCompensation<2>> LinkCompensation<2> for Unstaged<L> {
    type Scratch = L::Scratch;

    fn scratch(&self) -> L::Scratch {
        self.0.scratch()
    }

    fn estimate(
        &self,
        input: &CompensationInput<2>,
        scratch: &mut L::Scratch,
    ) -> Result<Estimate<2>, ControlError> {
        self.0.estimate(input, scratch)
    }

    fn adapt(
        &mut self,
        adaptation: &Adaptation<2>,
        scratch: &mut L::Scratch,
    ) -> Result<(), ControlError> {
        self.0.adapt(adaptation, scratch)
    }

    fn learning(&self) -> Option<&dyn Learning> {
        self.0.learning()
    }
}

fn weight_bits(nn: &NnCompensation<2, 9>) -> Vec<u64> {
    nn.weights().iter().map(f64::to_bits).collect()
}

/// Every law (consistent and literal, SEA and rigid), in free space and against the wall, with
/// the network in the law's and in the joint coordinates: the staged controller and the
/// unstaged one end in the same state and with the same weights, bit for bit.
#[test]
fn the_staged_controller_steps_as_the_unstaged_one() {
    let reference = |t: f64| Reference {
        x: Vector2::new(0.8 + 0.05 * t.sin(), 0.35 + 0.05 * t.cos()),
        x_dot: Vector2::new(0.05 * t.cos(), -0.05 * t.sin()),
        x_ddot: Vector2::new(-0.05 * t.sin(), -0.05 * t.cos()),
    };
    let x0 = Vector2::new(0.8, 0.3);
    for form in [Form::Consistent, Form::Literal] {
        for sea in [true, false] {
            let law = common::config(form, sea).validate::<2>().unwrap();
            let what = format!("{form:?}, sea {sea}");
            let nn = NnCompensation::<2, 9>::new(&common::nn_config()).unwrap();
            let mut staged = ImpedanceController::new(law, nn.clone());
            let mut unstaged = ImpedanceController::new(law, Unstaged(nn));
            let a = common::run(&mut staged, Wall::paper(), x0, reference, 0.6);
            let b = common::run(&mut unstaged, Wall::paper(), x0, reference, 0.6);
            assert_eq!(
                a.final_x.map(f64::to_bits),
                b.final_x.map(f64::to_bits),
                "{what}"
            );
            assert_eq!(a.max_command.to_bits(), b.max_command.to_bits(), "{what}");
            assert_eq!(
                weight_bits(staged.compensation()),
                weight_bits(&unstaged.compensation().0),
                "{what}"
            );
            assert!(staged.compensation().weight_norms()[2] > 0.0, "{what}");
            // In joint coordinates (the signal mapped by J⁻¹ before staging).
            let joint_nn = NnCompensation::<2, 9>::new(
                &common::nn_config()
                    .with_coordinates(NnCoordinates::Joint)
                    .with_scale(NnInputScale::default().with_position(vec![0.3, 1.2], 1.5)),
            )
            .unwrap();
            let joints = JointSpace::new(common::task(), joint_nn);
            let mut staged = ImpedanceController::new(law, joints.clone());
            let mut unstaged = ImpedanceController::new(law, Unstaged(joints));
            let a = common::run(&mut staged, FreeSpace, x0, reference, 0.3);
            let b = common::run(&mut unstaged, FreeSpace, x0, reference, 0.3);
            assert_eq!(
                a.final_x.map(f64::to_bits),
                b.final_x.map(f64::to_bits),
                "{what}"
            );
            assert_eq!(
                weight_bits(staged.compensation().inner()),
                weight_bits(unstaged.compensation().0.inner()),
                "{what}, joints"
            );
        }
    }
}

/// The compensation on its own: a staged step is applied only for the request it was staged
/// with, on the weights it was staged from; any other request, or weights replaced in
/// between, take the plain update at the last estimate's point.
#[test]
fn a_staged_update_applies_only_to_its_own_request() {
    let cfg: NnConfig = common::nn_config();
    let mut staged = NnCompensation::<2, 9>::new(&cfg).unwrap();
    let mut plain = staged.clone();
    let (mut s_scratch, mut p_scratch) = (staged.scratch(), plain.scratch());
    for k in 0..120 {
        let (m, r) = sample(k);
        let input = CompensationInput {
            q: m.x,
            q_dot: m.x_dot,
            a: r.x_dot + Vector2::new(k as f64 * 0.002, 0.0),
            a_dot: r.x_ddot,
        };
        let signal = m.x_dot - r.x_dot;
        let asked = Adaptation { signal, dt: 1e-3 };
        // Every third step commits another signal (or dt) than the one staged.
        let committed = match k % 3 {
            0 => asked,
            1 => Adaptation {
                signal: signal * 0.5,
                dt: 1e-3,
            },
            _ => Adaptation { signal, dt: 2e-3 },
        };
        let h_staged = staged
            .estimate_staged(&input, &asked, &mut s_scratch)
            .unwrap()
            .h;
        let h_plain = plain.estimate(&input, &mut p_scratch).unwrap().h;
        assert_eq!(
            h_staged.map(f64::to_bits),
            h_plain.map(f64::to_bits),
            "step {k}"
        );
        if k == 60 {
            // New weights between the estimate and the commit: the staged step is stale.
            let w = plain.weights().clone();
            staged.set_weights(w.clone()).unwrap();
            plain.set_weights(w).unwrap();
        }
        staged.adapt(&committed, &mut s_scratch).unwrap();
        plain.adapt(&committed, &mut p_scratch).unwrap();
        assert_eq!(weight_bits(&staged), weight_bits(&plain), "step {k}");
    }
    // With adaptation off, staging is the estimate alone and the commit changes nothing.
    staged.set_adapting(false);
    let before = weight_bits(&staged);
    let (input, signal) = sample_input(200);
    let asked = Adaptation { signal, dt: 1e-3 };
    staged
        .estimate_staged(&input, &asked, &mut s_scratch)
        .unwrap();
    staged.adapt(&asked, &mut s_scratch).unwrap();
    assert_eq!(weight_bits(&staged), before);
}
