//! The estimators against their closed forms (`docs/math.md` §6.1): DC gain, the steady state
//! on ramps and parabolas, the step response, the poles (the bandwidth) and the frequency
//! response against the transfer function; Levant's differentiator against its accuracy bound.
//! Every expected value is derived in the test from the estimator's definition, not read from
//! the code.

use impedance_ctrl::estimation::{AlphaBeta, AlphaBetaGamma, Levant, PolynomialObserver};
use nalgebra::{Complex, Vector1, Vector2};

const DT: f64 = 1e-3;

/// Feeds `y(t_k)`, `k = 0..n`, to the observer and returns `[y, ẏ, …]` after each sample.
fn run<const M: usize>(
    mut o: PolynomialObserver<1, M>,
    y: impl Fn(f64) -> f64,
    n: usize,
) -> Vec<[f64; M]> {
    (0..n)
        .map(|k| {
            let (x, next) = o.update(&Vector1::new(y(k as f64 * DT)), DT).unwrap();
            o = next;
            x.map(|v| v[0])
        })
        .collect()
}

/// The fading-memory gains of the textbook (module docs of the observer) and `c = 1 − θ`.
fn gains(m: usize, omega: f64) -> (Vec<f64>, f64) {
    let th = (-omega * DT).exp();
    let c = 1.0 - th;
    let g = match m {
        2 => vec![1.0 - th * th, c * c],
        _ => vec![1.0 - th.powi(3), 1.5 * c * c * (1.0 + th), 0.5 * c.powi(3)],
    };
    (g, c)
}

/// A polynomial of degree `M − 1` is followed with no steady-state error in any state: the
/// α-β observer on a ramp, the α-β-γ on a parabola (no lag), and both hold a constant (DC
/// gain 1, rates 0).
#[test]
fn polynomials_of_the_model_degree_are_followed_without_lag() {
    let ramp = |t: f64| 0.2 - 1.3 * t;
    let x = run(AlphaBeta::new(50.0).unwrap(), ramp, 3000);
    let last = x[2999];
    assert!((last[0] - ramp(2.999)).abs() < 1e-10, "{last:?}");
    assert!((last[1] + 1.3).abs() < 1e-8, "{last:?}");

    let parabola = |t: f64| 0.1 + 0.4 * t - 0.9 * t * t;
    let x = run(AlphaBetaGamma::new(50.0).unwrap(), parabola, 4000);
    let (t, last) = (3.999, x[3999]);
    assert!((last[0] - parabola(t)).abs() < 1e-10, "{last:?}");
    assert!((last[1] - (0.4 - 1.8 * t)).abs() < 1e-8, "{last:?}");
    assert!((last[2] + 1.8).abs() < 1e-5, "{last:?}");

    for x in [
        run(AlphaBeta::new(20.0).unwrap(), |_| 0.7, 3000)
            .last()
            .map(|x| x.to_vec()),
        run(AlphaBetaGamma::new(20.0).unwrap(), |_| 0.7, 3000)
            .last()
            .map(|x| x.to_vec()),
    ] {
        let x = x.unwrap();
        assert_eq!(x[0], 0.7);
        assert!(x[1..].iter().all(|r| r.abs() < 1e-12), "{x:?}");
    }
}

/// The α-β observer under a constant acceleration `a`: the innovation settles at
/// `r = a dt²/β`, the position error at `−(1 − α) r` and the velocity error at
/// `a dt (1/2 − α/β)`, a lag of `dt (α/β − 1/2) ≈ 2/ω` (derived in the observer's docs by
/// equating the per-sample increments of the estimate and of the truth).
#[test]
fn alpha_beta_lags_an_acceleration_by_its_closed_form() {
    let (omega, a) = (80.0, 2.5);
    let (g, _) = gains(2, omega);
    let (alpha, beta) = (g[0], g[1]);
    let y = |t: f64| 0.5 * a * t * t;
    let x = run(AlphaBeta::new(omega).unwrap(), y, 3000);
    let (t, last) = (2.999, x[2999]);
    let r = a * DT * DT / beta;
    let position_error = last[0] - y(t);
    let velocity_error = last[1] - a * t;
    assert!(
        (position_error + (1.0 - alpha) * r).abs() < 1e-9 * r,
        "{position_error}"
    );
    let expected = a * DT * (0.5 - alpha / beta);
    assert!(
        (velocity_error - expected).abs() < 1e-8 * expected.abs(),
        "{velocity_error}"
    );
    let lag = -velocity_error / a;
    assert!((lag - 2.0 / omega).abs() < 0.02 * 2.0 / omega, "lag {lag}");
}

/// The step response of the α-β observer from rest, `x̂_k = 1 − θ^{k+2} + k (1 − θ) θ^{k+1}`:
/// the error `θ^{k+2}(1 − k (1 − θ)/θ)` of a double pole at `θ = e^{−ω dt}` fitted to the
/// first two samples (`x̂_0 = α`, `x̂_1 = α + β + (1 − α)(1 − α − β)`).
#[test]
fn alpha_beta_step_response_has_its_closed_form() {
    let omega = 40.0;
    let th = (-omega * DT).exp();
    let x = run(
        AlphaBeta::new(omega).unwrap(),
        |t| if t > 0.5 * DT { 1.0 } else { 0.0 },
        400,
    );
    for (k, xk) in x.iter().skip(1).enumerate() {
        let k = k as f64;
        let expected = 1.0 - th.powf(k + 2.0) + k * (1.0 - th) * th.powf(k + 1.0);
        assert!(
            (xk[0] - expected).abs() < 1e-12,
            "k = {k}: {} vs {expected}",
            xk[0]
        );
    }
}

/// The bandwidth: after an impulse the position estimate obeys the recurrence of an `M`-fold
/// pole at `θ = e^{−ω dt}`, `Σ_i C(M, i) (−θ)^{M−i} h_{k+i} = 0`.
#[test]
fn all_poles_sit_at_the_bandwidth() {
    fn check<const M: usize>(omega: f64) {
        let th = (-omega * DT).exp();
        let h: Vec<f64> = run(
            PolynomialObserver::<1, M>::new(omega).unwrap(),
            |t| if (t - DT).abs() < 0.5 * DT { 1.0 } else { 0.0 },
            300,
        )
        .iter()
        .map(|x| x[0])
        .collect();
        let binomial =
            |n: usize, k: usize| (0..k).fold(1.0, |c, i| c * (n - i) as f64 / (i + 1) as f64);
        for k in 1..300 - M {
            let sum: f64 = (0..=M)
                .map(|i| binomial(M, i) * (-th).powi((M - i) as i32) * h[k + i])
                .sum();
            assert!(sum.abs() < 1e-13, "M = {M}, k = {k}: {sum}");
        }
    }
    check::<2>(60.0);
    check::<3>(60.0);
    check::<3>(300.0);
}

/// The velocity's frequency response against the transfer function derived from the update
/// (with `u = z − 1`, `c = 1 − θ`): `H_v(z) = g₁ u z / ((u + c)² dt)` for `M = 2` (that is
/// `β z (z − 1)/((z − θ)² dt)`), `H_v(z) = u (g₁u² + (g₁ + 2g₂)u + 2g₂) / ((u + c)³ dt)` for
/// `M = 3`, measured by projecting the settled response to a sine on
/// sine and cosine over whole periods.
#[test]
fn velocity_frequency_response_matches_the_transfer_function() {
    fn check<const M: usize>(omega: f64, w: f64) {
        let (g, c) = gains(M, omega);
        let z = Complex::new(0.0, w * DT).exp();
        let u = z - 1.0;
        let h = match M {
            2 => u * z * g[1] / ((u + c).powi(2) * DT),
            _ => u * (u * u * g[1] + u * (g[1] + 2.0 * g[2]) + 2.0 * g[2]) / ((u + c).powi(3) * DT),
        };
        let period = 2.0 * std::f64::consts::PI / w;
        let settle = (20.0 / omega / DT) as usize;
        let cycles = 10.0;
        let n = (cycles * period / DT).round() as usize;
        let x = run(
            PolynomialObserver::<1, M>::new(omega).unwrap(),
            |t| (w * t).sin(),
            settle + n,
        );
        let (mut s, mut co) = (0.0, 0.0);
        for (k, xk) in x.iter().enumerate().skip(settle) {
            let phase = w * k as f64 * DT;
            s += xk[1] * phase.sin();
            co += xk[1] * phase.cos();
        }
        let measured = Complex::new(s, co) * (2.0 / n as f64);
        assert!(
            (measured - h).norm() < 2e-3 * h.norm(),
            "M = {M}: {measured} vs {h}"
        );
        // At low frequency both differentiate: |H_v| ≈ w.
        assert!((h.norm() / w - 1.0).abs() < 0.25, "{}", h.norm() / w);
    }
    check::<2>(100.0, 30.0);
    check::<3>(100.0, 30.0);
    check::<3>(200.0, 150.0);
}

/// Levant's differentiator on a signal with `|ÿ| ≤ 1.3 < L = 4`: after its finite-time
/// convergence the velocity error stays within the Euler step's chattering, here bounded by
/// `4 L dt`; with `L` below the true bound (0.2 < 1.3) it does not converge to that accuracy.
#[test]
fn levant_converges_within_its_discretisation_bound() {
    let y = |t: f64| Vector2::new(0.3 * t + 0.5 * (2.0 * t).sin(), -0.2 * t * t / 2.0);
    let yd = |t: f64| Vector2::new(0.3 + (2.0 * t).cos(), -0.2 * t);
    let worst = |l: f64| {
        let mut o = Levant::<2>::new(l).unwrap();
        let mut worst: f64 = 0.0;
        for k in 0..6000 {
            let t = k as f64 * DT;
            let ((_, v), next) = o.update(&y(t), DT).unwrap();
            o = next;
            if t > 3.0 {
                worst = worst.max((v - yd(t + DT)).amax());
            }
        }
        worst
    };
    let l = 4.0;
    assert!(worst(l) < 4.0 * l * DT, "{}", worst(l));
    assert!(worst(0.2) > 4.0 * l * DT, "{}", worst(0.2));
}
