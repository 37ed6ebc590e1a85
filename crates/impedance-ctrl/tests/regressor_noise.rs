//! The adaptation's regressor shares no noise sample with its error signal: the law's
//! `z = ẋ − A` and `A = ẋ_d − D_d⁻¹(K_d e + τ_f)` carry the same force sample with opposite
//! signs, so with `A(t_k)` in the `Ĉ` rows' signals `s_i A_j` the product of one sample has the
//! mean `−σ²` for white noise of variance `σ²` on `A`, and the `Ĉ` weights settle at a bias
//! that the noise alone drives: `E[w_C,ii] = φ σ²/σ_m` per node under σ-modification `σ_m`.
//! The network adapts with `A(t_{k−1})` instead (`NnCompensation`'s `adapt`, docs/math.md §4,
//! *Noise in the regressor*): the mean is 0.

use impedance_ctrl::{Adaptation, CompensationInput, LinkCompensation, NnCompensation, NnConfig};
use nalgebra::Vector2;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Runs the paper's network on a point at rest where only noise excites it: `A = n`,
/// `z = −n` (`n` white, `σ` each axis), `Ȧ = 0`; returns the diagonal `Ĉ` weights averaged
/// over the last half of the run and over the nodes, in units of the bias `φ̄ σ²/σ_m` that a
/// regressor sharing the sample with `z` would give (`φ̄` the mean basis value).
fn c_diagonal_in_bias_units(sigma: f64, steps: usize) -> f64 {
    let cfg = NnConfig::default();
    let mut nn = NnCompensation::<2, 9>::new(&cfg).unwrap();
    let mut scratch = nn.scratch();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let noise = Normal::new(0.0, sigma).unwrap();
    let (dt, nodes) = (1e-3, nn.net().nodes());
    let (mut sum, mut count, mut phi_sum) = (0.0, 0usize, 0.0);
    let mut phi = nn.net().basis_buffer();
    for k in 0..steps {
        let n = Vector2::from_fn(|_, _| noise.sample(&mut rng));
        let input = CompensationInput {
            q: Vector2::new(0.3, 0.2),
            q_dot: Vector2::zeros(),
            a: n,
            a_dot: Vector2::zeros(),
        };
        nn.estimate(&input, &mut scratch).unwrap();
        nn.adapt(&Adaptation { signal: -n, dt }, &mut scratch)
            .unwrap();
        if k >= steps / 2 {
            // Rows 4..8 are Ĉ, row-major: Ĉ_00 is row 4, Ĉ_11 row 7.
            let w = nn.weights();
            sum += (0..nodes)
                .map(|j| w.weight(4, j).unwrap() + w.weight(7, j).unwrap())
                .sum::<f64>()
                / (2 * nodes) as f64;
            let z = nn.network_input(&input);
            nn.net().basis_into(&z, &mut phi).unwrap();
            phi_sum += phi.iter().take(nodes).sum::<f64>() / nodes as f64;
            count += 1;
        }
    }
    let bias = phi_sum / count as f64 * sigma * sigma / cfg.sigma;
    sum / count as f64 / bias
}

#[test]
fn noise_shared_by_the_error_and_the_regressor_does_not_bias_the_weights() {
    // 10 s: twenty times the σ-modification's time constant 1/(Γ σ_m) = 0.5 s.
    let ratio = c_diagonal_in_bias_units(0.1, 10_000);
    // The regressor of the same sample gives 1 (measured: 1.001 with it); one sample late
    // leaves the mean to the noise's fluctuation (measured: 0.015).
    assert!(
        ratio.abs() < 0.1,
        "Ĉ's diagonal sits at {ratio:.3} of the noise bias"
    );
}
