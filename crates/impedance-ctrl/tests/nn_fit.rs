//! An NN law whose weights are fitted by least squares to the true `M_x, C_x, G_x` behaves like
//! the model-based law: the network's structure is the model's (`docs/math.md` §4).
//!
//! A model-based run on the rigid robot along the paper's trajectory (free space, started on
//! the trajectory) gives the samples `Z` and the true `M_x, C_x, G_x` at each of them; the three
//! blocks are fitted by ridge least squares (`rbfnn`); the NN law then replays the same run with
//! the fitted weights frozen. Its tracking error must stay within a small multiple of the model
//! law's (4×: the network fits the terms only to its approximation error), and far below the
//! same NN with zero weights (5×).

use crate::common;

use faer::Mat;
use impedance_ctrl::compensation::CompensationInput;
use impedance_ctrl::{
    Form, ImpedanceController, LinkCompensation, ModelCompensation, NnCompensation, NnConfig,
    Reference,
};
use nalgebra::Vector2;
use rbfnn::{Solver, WeightBlock};
use sea_dynamics::{FreeSpace, LinkDynamics};

fn reference(t: f64) -> Reference<2> {
    Reference {
        x: Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin()),
        x_dot: Vector2::new(0.1 * t.cos() - t.sin(), 0.2 * (0.2 * t).cos()),
        x_ddot: Vector2::new(-0.1 * t.sin() - t.cos(), -0.04 * (0.2 * t).sin()),
    }
}

/// The common network with its weights frozen (they are fitted, not learnt).
fn nn_config() -> NnConfig {
    common::nn_config().with_adapt(false)
}

const DURATION: f64 = 1.5;

/// Records `(CompensationInput)` along a model-based run with a recording compensation: its
/// scratch holds the input of each estimate, kept when the step commits (adapts).
struct Recorder<D> {
    inner: ModelCompensation<D>,
    inputs: Vec<CompensationInput<2>>,
}

impl<D: LinkDynamics<2>> LinkCompensation<2> for Recorder<D> {
    type Scratch = Option<CompensationInput<2>>;

    fn scratch(&self) -> Self::Scratch {
        None
    }

    fn estimate(
        &self,
        input: &CompensationInput<2>,
        scratch: &mut Self::Scratch,
    ) -> Result<impedance_ctrl::compensation::Estimate<2>, impedance_ctrl::ControlError> {
        *scratch = Some(*input);
        self.inner.estimate(input, &mut ())
    }

    fn adapt(
        &mut self,
        _adaptation: &impedance_ctrl::compensation::Adaptation<2>,
        scratch: &mut Self::Scratch,
    ) -> Result<(), impedance_ctrl::ControlError> {
        self.inputs.extend(scratch.take());
        Ok(())
    }
}

#[test]
fn fitted_network_tracks_like_the_model() {
    let params = common::config(Form::Consistent, false)
        .validate::<2>()
        .unwrap();
    let x0 = reference(0.0).x;
    let mut model = ImpedanceController::new(
        params,
        Recorder {
            inner: ModelCompensation::new(common::task()),
            inputs: Vec::new(),
        },
    );
    let model_run = common::run(&mut model, FreeSpace, x0, reference, DURATION);
    let samples = &model.compensation().inputs;

    // Fit the stacked M, C, G rows to the true task-space terms in a tube around the visited samples
    // (samples on the trajectory alone leave the fit free off it).
    let mut nn = NnCompensation::<2, 9>::new(&nn_config()).unwrap();
    let task = common::task();
    let mut rng = XorShift(0x9e37_79b9_7f4a_7c15);
    let samples: Vec<CompensationInput<2>> = samples
        .iter()
        .flat_map(|s| [*s, rng.perturb(s), rng.perturb(s), rng.perturb(s)])
        .collect();
    let samples = &samples;
    let inputs = Mat::from_fn(samples.len(), 9, |i, a| nn.network_input(&samples[i])[a]);
    let terms: Vec<_> = samples
        .iter()
        .map(|s| task.dynamics(&s.q, &s.q_dot).unwrap())
        .collect();
    // The stacked rows: M (row-major), C, G.
    let targets = Mat::from_fn(samples.len(), 10, |i, k| match k {
        0..4 => terms[i].inertia[(k / 2, k % 2)],
        4..8 => terms[i].coriolis[((k - 4) / 2, (k - 4) % 2)],
        _ => terms[i].gravity[k - 8],
    });
    let mut weights = WeightBlock::zeros(10, 256);
    weights
        .fit_ridge(
            nn.net(),
            inputs.as_ref(),
            targets.as_ref(),
            1e-6,
            Solver::Qr,
        )
        .unwrap();
    nn.set_weights(weights).unwrap();

    let mut fitted = ImpedanceController::new(params, nn);
    let fitted_run = common::run(&mut fitted, FreeSpace, x0, reference, DURATION);
    let mut untrained =
        ImpedanceController::new(params, NnCompensation::<2, 9>::new(&nn_config()).unwrap());
    let untrained_run = common::run(&mut untrained, FreeSpace, x0, reference, DURATION);
    println!(
        "max tracking error: model {:.2e} m, fitted NN {:.2e} m, zero-weight NN {:.2e} m",
        model_run.max_error, fitted_run.max_error, untrained_run.max_error
    );
    // Measured: 9.9 mm, 30 mm and 279 mm. 256 nodes on an 8-D box fit M_x, C_x, G_x only
    // roughly (the approximation error ε of (16)), hence the factor 4, not 1.
    assert!(fitted_run.max_error < 4.0 * model_run.max_error);
    assert!(untrained_run.max_error > 5.0 * fitted_run.max_error);
}

/// A small deterministic generator for the sample tube.
struct XorShift(u64);

impl XorShift {
    /// Uniform in [−1, 1].
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    fn vec(&mut self, scale: f64) -> Vector2<f64> {
        Vector2::new(self.next(), self.next()) * scale
    }

    /// `s` moved by up to 5 cm, 0.1 m/s and 0.5 m/s².
    fn perturb(&mut self, s: &CompensationInput<2>) -> CompensationInput<2> {
        CompensationInput {
            q: s.q + self.vec(0.05),
            q_dot: s.q_dot + self.vec(0.1),
            a: s.a + self.vec(0.1),
            a_dot: s.a_dot + self.vec(0.5),
        }
    }
}
