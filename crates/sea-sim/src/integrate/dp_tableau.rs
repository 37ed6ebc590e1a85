//! The Dormand–Prince 5(4) Butcher tableau and one trial step with it.
//!
//! Coefficients from J. R. Dormand and P. J. Prince, "A family of embedded Runge–Kutta
//! formulae", *J. Comput. Appl. Math.* 6 (1980) 19–26, as tabulated in Hairer–Nørsett–Wanner,
//! *Solving Ordinary Differential Equations I* (2nd ed., 1993), §II.5, Table 5.2. The fifth-order
//! weights equal the last stage row (`b = a₇`), which is what makes the method FSAL: the seventh
//! stage `k₇ = f(t + h, y₁)` is the first stage of the next step.

use sea_dynamics::OdeState;

use super::error::{IntegrateError, eval};

/// Nodes `c₂ … c₇` (`c₁ = 0`).
pub(crate) const C: [f64; 6] = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Stage rows `a₂ … a₇` (lower-triangular, zero-padded on the right).
pub(crate) const A: [[f64; 6]; 6] = [
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Embedded fourth-order weights `b̂₁ … b̂₇` (the fifth-order weights are `A[5]`, `b₇ = 0`).
pub(crate) const B_HAT: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// One trial step: the fifth-order solution, its derivative (the FSAL stage) and the
/// fourth-order companion used only for the error estimate.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trial<S> {
    /// Fifth-order `y₁` (local extrapolation: this is what is propagated).
    pub y: S,
    /// `f(t + h, y₁)`, the next step's first stage.
    pub dy: S,
    /// Fourth-order `ŷ₁`.
    pub y_hat: S,
}

/// One Dormand–Prince step of size `h` from `(t, y)` with first stage `k1 = f(t, y)` given.
/// Six right-hand side evaluations, all on the stack.
pub(crate) fn dp_step<S, E, F>(
    f: &mut F,
    t: f64,
    y: &S,
    k1: &S,
    h: f64,
) -> Result<Trial<S>, IntegrateError<E>>
where
    S: OdeState,
    F: FnMut(f64, &S) -> Result<S, E>,
{
    let mut k = [*k1; 7];
    for stage in 1..6 {
        let row = &A[stage - 1];
        let arg = (0..stage).fold(*y, |acc, j| acc.add_scaled(h * row[j], &k[j]));
        k[stage] = eval(f, t + C[stage - 1] * h, &arg)?;
    }
    // `a₇ = b`: the last stage's argument is the fifth-order solution.
    let y_new = (0..6).fold(*y, |acc, j| acc.add_scaled(h * A[5][j], &k[j]));
    k[6] = eval(f, t + h, &y_new)?;
    let y_hat = (0..7).fold(*y, |acc, j| acc.add_scaled(h * B_HAT[j], &k[j]));
    Ok(Trial {
        y: y_new,
        dy: k[6],
        y_hat,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn b() -> [f64; 7] {
        let mut b = [0.0; 7];
        b[..6].copy_from_slice(&A[5]);
        b
    }

    fn nodes() -> [f64; 7] {
        let mut c = [0.0; 7];
        c[1..].copy_from_slice(&C);
        c
    }

    #[test]
    fn rows_sum_to_their_nodes() {
        for (row, c) in A.iter().zip(C) {
            assert!(
                (row.iter().sum::<f64>() - c).abs() < 1e-14,
                "{row:?} vs {c}"
            );
        }
    }

    /// Quadrature order conditions `Σ bᵢ cᵢ^(q−1) = 1/q`: up to q = 5 for the propagated
    /// weights, q = 4 for the embedded ones (and the embedded ones fail q = 5, so the error
    /// estimate is not identically zero).
    #[test]
    fn quadrature_order_conditions() {
        let c = nodes();
        let moment = |w: &[f64; 7], q: i32| -> f64 {
            w.iter().zip(c).map(|(wi, ci)| wi * ci.powi(q - 1)).sum()
        };
        for q in 1..=5 {
            assert!(
                (moment(&b(), q) - 1.0 / f64::from(q)).abs() < 1e-14,
                "b, q={q}"
            );
        }
        for q in 1..=4 {
            assert!(
                (moment(&B_HAT, q) - 1.0 / f64::from(q)).abs() < 1e-14,
                "b̂, q={q}"
            );
        }
        assert!((moment(&B_HAT, 5) - 0.2).abs() > 1e-6);
    }

    /// The two conditions `Σ bᵢ aᵢⱼ cⱼ = 1/6` and `Σ bᵢ cᵢ aᵢⱼ cⱼ = 1/8` (order 3 and 4 trees).
    #[test]
    fn tree_order_conditions() {
        let c = nodes();
        let a = |i: usize, j: usize| if i == 0 { 0.0 } else { A[i - 1][j] };
        let ac: Vec<f64> = (0..7)
            .map(|i| (0..6).map(|j| a(i, j) * c[j]).sum())
            .collect();
        let b = b();
        let s3: f64 = (0..7).map(|i| b[i] * ac[i]).sum();
        let s4: f64 = (0..7).map(|i| b[i] * c[i] * ac[i]).sum();
        assert!((s3 - 1.0 / 6.0).abs() < 1e-14);
        assert!((s4 - 1.0 / 8.0).abs() < 1e-14);
    }
}
