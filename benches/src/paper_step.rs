//! What the step benchmarks and the `nn_steps` example step on: samples along the paper's
//! trajectory, and the paper's network stepped alone as the NN law steps it.

use impedance_ctrl::{
    ActuatorConfig, CompensationInput, ControlError, ControllerConfig, Measurement, NnCompensation,
    PlantKind, Reference,
};
use nalgebra::Vector2;
use rbfnn::{BasisBuffer, BlockStep, WeightBlock};
use sea_dynamics::{Elbow, Environment, InverseKinematics, ModelError, PlanarTwoLink, Wall};

/// The control period of every step (s).
pub const DT: f64 = 1e-3;

/// The paper scenario's controller table (the consistent form) on the task-level SEA
/// (`sea`) or on the rigid arm.
pub fn table(sea: bool) -> ControllerConfig {
    let mut c = ControllerConfig::default();
    if !sea {
        c.actuator = ActuatorConfig::Rigid;
    }
    c
}

/// 64 samples along the paper's trajectory (`t` = 2 … 5.15 s) and their references: the arm a
/// little off the path (2 % short of it), the actuators a little off the arm, touching the
/// wall in part. For the joint SEAs `ϑ` is a set of motor angles, else a task point.
pub fn samples(kind: PlantKind) -> Result<Vec<(Measurement<2>, Reference<2>)>, ModelError> {
    let (arm, wall) = (PlanarTwoLink::paper(), Wall::paper());
    (0..64)
        .map(|k| {
            let t = 2.0 + f64::from(k) * 0.05;
            let x_d = Vector2::new(0.1 * t.sin() + t.cos(), (0.2 * t).sin() + 0.05);
            let x = x_d * 0.98;
            let q = arm.inverse(&x, Elbow::Positive)?;
            let q_dot = Vector2::new(0.3 * t.cos(), -0.2 * t.sin());
            let offset = Vector2::new(0.01 * t.sin(), 0.02 * t.cos());
            let theta = if kind == PlantKind::JointSea { q } else { x } + offset;
            let m = kind.measure(&arm, &q, &q_dot, Some((theta, q_dot)), |x, x_dot| {
                wall.contact(x, x_dot).force
            });
            let r = Reference {
                x: x_d,
                x_dot: Vector2::new(0.1 * t.cos() - t.sin(), 0.2 * (0.2 * t).cos()),
                x_ddot: Vector2::new(-0.1 * t.sin() - t.cos(), -0.04 * (0.2 * t).sin()),
            };
            Ok((m, r))
        })
        .collect()
}

/// One sample of the network alone: the compensation's input (`A = ẋ_d`, `Ȧ = ẍ_d`), its
/// scaled `Z`, and the driving signal `s = ẋ − A`.
#[derive(Debug, Clone, Copy)]
pub struct NetworkSample {
    /// The compensation's input.
    pub input: CompensationInput<2>,
    /// The scaled network input `Z`.
    pub z: [f64; 9],
    /// The adaptation signal.
    pub s: Vector2<f64>,
}

/// [`NetworkSample`]s of the SEA samples of [`samples`] for the network of `nn`.
pub fn network_samples(nn: &NnCompensation<2, 9>) -> Result<Vec<NetworkSample>, ModelError> {
    Ok(samples(PlantKind::TaskSea)?
        .iter()
        .map(|(m, r)| {
            let input = CompensationInput {
                q: m.x,
                q_dot: m.x_dot,
                a: r.x_dot,
                a_dot: r.x_ddot,
            };
            NetworkSample {
                input,
                z: nn.network_input(&input),
                s: m.x_dot - r.x_dot,
            }
        })
        .collect())
}

/// The network of an NN compensation stepped alone as the law steps it: the basis at `Z`, then
/// one fused pass predicting the stacked `M̂, Ĉ, Ĝ` rows and adapting them with the signals of
/// update (17) (`NnCompensation::adaptation_signals`), on weights of its own. The `Ĉ` rows take
/// the sample's own `A` (the compensation takes the step before's): the same work.
#[derive(Debug, Clone)]
pub struct NetworkStep {
    nn: NnCompensation<2, 9>,
    weights: WeightBlock,
    phi: BasisBuffer,
    signals: Vec<f64>,
    out: Vec<f64>,
}

impl NetworkStep {
    /// The network, adaptation law and weights of `nn`.
    pub fn new(nn: &NnCompensation<2, 9>) -> Self {
        let rows = nn.weights().outputs();
        Self {
            nn: nn.clone(),
            weights: nn.weights().clone(),
            phi: nn.net().basis_buffer(),
            signals: vec![0.0; rows],
            out: vec![0.0; rows],
        }
    }

    /// One step at `sample` over `dt`: the stacked predictions (with the weights on entry).
    pub fn step(&mut self, sample: &NetworkSample, dt: f64) -> Result<&[f64], ControlError> {
        self.nn
            .adaptation_signals(&sample.input, &sample.s, &mut self.signals)?;
        self.nn.net().predict_adapt(
            &sample.z,
            dt,
            &mut self.phi,
            &mut [BlockStep {
                block: &mut self.weights,
                law: self.nn.adapt_law(),
                signals: &self.signals,
                out: &mut self.out,
            }],
        )?;
        Ok(&self.out)
    }

    /// The weights after the steps so far.
    pub fn weights(&self) -> &WeightBlock {
        &self.weights
    }
}
