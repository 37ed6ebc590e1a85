//! The straightforward Gaussian RBF network the `rbfnn` benchmarks are measured against:
//! `nalgebra::DMatrix`, scalar `f64::exp`, a fresh allocation for every intermediate.
//!
//! This is what one writes first, reading the formulas off the paper:
//! `φ_k = exp(−‖Z − c_k‖²/b²)`, `ŷ = Wφ`, `W ← W − Γ dt (s φᵀ + σ W)`.

use nalgebra::{DMatrix, DVector};

/// A network with centres as the rows of a matrix and one width.
#[derive(Debug, Clone)]
pub struct NaiveNet {
    /// Centres, one per row (L × D).
    pub centres: DMatrix<f64>,
    /// The width b.
    pub width: f64,
}

impl NaiveNet {
    /// `φ(z)`, allocating the result and one difference vector per node.
    #[must_use]
    pub fn basis(&self, z: &DVector<f64>) -> DVector<f64> {
        let b2 = self.width * self.width;
        DVector::from_iterator(
            self.centres.nrows(),
            self.centres.row_iter().map(|c| {
                let d: DVector<f64> = z - c.transpose();
                (-d.norm_squared() / b2).exp()
            }),
        )
    }

    /// The basis matrix of a batch of points (one per row): points × nodes.
    #[must_use]
    pub fn basis_batch(&self, points: &DMatrix<f64>) -> DMatrix<f64> {
        let mut phi = DMatrix::zeros(points.nrows(), self.centres.nrows());
        for (i, p) in points.row_iter().enumerate() {
            phi.set_row(i, &self.basis(&p.transpose()).transpose());
        }
        phi
    }
}

/// A weight block as a matrix, one output per row (outputs × L).
#[derive(Debug, Clone)]
pub struct NaiveBlock {
    /// The weights.
    pub w: DMatrix<f64>,
}

impl NaiveBlock {
    /// `ŷ = Wφ` with the weights on entry, then one Euler step of
    /// `Ẇ = −γ(s φᵀ + σ W)`.
    pub fn predict_adapt(
        &mut self,
        phi: &DVector<f64>,
        signals: &DVector<f64>,
        gamma: f64,
        sigma: f64,
        dt: f64,
    ) -> DVector<f64> {
        let y = &self.w * phi;
        let w_dot = -(signals * phi.transpose() + &self.w * sigma) * gamma;
        self.w += w_dot * dt;
        y
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The baseline computes the same numbers as `rbfnn` (so the benchmark compares like with
    /// like).
    #[test]
    fn baseline_agrees_with_rbfnn() {
        let centres = rbfnn::Centres::latin_hypercube(40, [(-1.0, 1.0); 3], 1).expect("box");
        let net = rbfnn::RbfNet::new(centres.clone(), rbfnn::Widths::Uniform(0.8)).expect("net");
        let naive = NaiveNet {
            centres: DMatrix::from_fn(40, 3, |k, a| centres.point(k).expect("k < 40")[a]),
            width: 0.8,
        };
        let z = [0.3, -0.7, 0.1];
        let mut phi = vec![0.0; 40];
        net.basis_into(&z, &mut phi).expect("ok");
        let reference = naive.basis(&DVector::from_column_slice(&z));
        for (a, b) in phi.iter().zip(reference.iter()) {
            assert!((a - b).abs() <= 1e-14 * b, "{a} vs {b}");
        }
        let law =
            rbfnn::AdaptLaw::new(rbfnn::Gain::Scalar(10.0), 0.1, rbfnn::Discretisation::Euler)
                .expect("law");
        let mut block = rbfnn::WeightBlock::zeros(2, 40);
        let mut naive_block = NaiveBlock {
            w: DMatrix::zeros(2, 40),
        };
        let (s, mut y) = ([0.5, -0.25], [0.0; 2]);
        for _ in 0..3 {
            block
                .predict_adapt(&phi, &s, &law, 0.01, &mut y)
                .expect("ok");
            let y_naive = naive_block.predict_adapt(
                &reference,
                &DVector::from_column_slice(&s),
                10.0,
                0.1,
                0.01,
            );
            assert!((y[0] - y_naive[0]).abs() < 1e-13 && (y[1] - y_naive[1]).abs() < 1e-13);
        }
    }
}
