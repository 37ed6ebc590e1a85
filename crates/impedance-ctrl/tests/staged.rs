//! The step is staged: the network is evaluated without being changed and adapted only when
//! the step commits. A step that fails after the network was evaluated (a command that
//! overflows) leaves the weights and every other state as they were; the network stepped
//! alone, as the law steps it, gives the fused step's predictions and weights (its `Ĉ` rows
//! driven by the `A` of the step before).

mod common;

use impedance_ctrl::{
    Adaptation, ControlError, Form, ImpedanceController, Learning, LinkCompensation, Measurement,
    NnCompensation, Reference,
};
use nalgebra::Vector2;
use rbfnn::BlockStep;

fn sample(k: usize) -> (Measurement<2>, Reference<2>) {
    let m = common::rigid_line_sample(k, Vector2::new(0.0, 1.0));
    let r = Reference {
        q: Vector2::new(1.0, 0.0),
        qd: Vector2::new(0.1, 0.2),
        qdd: Vector2::new(0.0, 0.5),
    };
    (m, r)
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
            a: r.qd + Vector2::new(k as f64 * 0.002, -(k as f64) * 0.003),
            a_dot: r.qdd + Vector2::new(0.0, k as f64 * 0.01),
        };
        let regressor_a: Vector2<f64> = previous_a.unwrap_or(input.a);
        previous_a = Some(input.a);
        let s = m.x_dot - r.qd;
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
