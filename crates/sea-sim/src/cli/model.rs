//! `sea-sim model`: the arm's URDF, and its dynamics terms at one state as JSON.

use std::io::Write;

use clap::{Args, Subcommand, ValueEnum};
use nalgebra::{SMatrix, SVector, Vector2};
use sea_dynamics::{
    InverseKinematics, Kinematics, LinkDynamics, MassDistribution, PlanarTwoLink, TaskSpace,
    TwoLinkParams,
};
use serde::Serialize;

use super::CliError;

/// Name of the robot in the exported URDF.
const ROBOT_NAME: &str = "planar_two_link";

/// Arguments of `sea-sim model`.
#[derive(Debug, Args)]
pub struct ModelArgs {
    #[command(subcommand)]
    command: ModelCommand,
}

#[derive(Debug, Subcommand)]
enum ModelCommand {
    /// Print the arm as a URDF document (load it with gravity (0, -g, 0)).
    Urdf {
        #[command(flatten)]
        arm: ArmArgs,
    },
    /// Print M, C, G (joint space), x, J, J̇·q̇ and Mx, Cx, Gx (task space) at one joint state,
    /// as one JSON object; matrices are row-major nested arrays, SI units.
    Eval {
        #[command(flatten)]
        arm: ArmArgs,
        /// Joint angles q1 (from +x), q2 (relative to link 1), rad.
        #[arg(long, value_name = "Q1,Q2", value_parser = parse_pair, allow_hyphen_values = true)]
        q: Pair,
        /// Joint rates, rad/s.
        #[arg(long, value_name = "QD1,QD2", value_parser = parse_pair, allow_hyphen_values = true)]
        qd: Pair,
    },
}

/// Which arm to build.
#[derive(Debug, Args)]
struct ArmArgs {
    /// Parameter set.
    #[arg(long, value_enum, default_value_t = Preset::Paper)]
    preset: Preset,
    /// Point masses at the distal end of each link instead of uniform slender rods.
    #[arg(long)]
    point_masses: bool,
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum Preset {
    /// The paper's arm (Appendix C): m = (2.0, 0.85) kg, l = (1.40, 1.24) m, g = 9.81 m/s².
    Paper,
}

impl ArmArgs {
    fn arm(&self) -> Result<PlanarTwoLink, CliError> {
        let base = match self.preset {
            Preset::Paper => TwoLinkParams::PAPER,
        };
        let mass_distribution = if self.point_masses {
            MassDistribution::DistalPointMasses
        } else {
            MassDistribution::UniformRods
        };
        Ok(PlanarTwoLink::new(TwoLinkParams {
            mass_distribution,
            ..base
        })?)
    }
}

/// Two finite numbers given as `A,B`.
#[derive(Debug, Clone, Copy)]
struct Pair(Vector2<f64>);

fn parse_pair(s: &str) -> Result<Pair, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 2 {
        return Err(format!(
            "expected two comma-separated numbers such as `0.5,-1.2`, got {} value{}",
            parts.len(),
            if parts.len() == 1 { "" } else { "s" }
        ));
    }
    let mut v = Vector2::zeros();
    for (slot, part) in v.iter_mut().zip(&parts) {
        let x: f64 = part
            .parse()
            .map_err(|_| format!("`{part}` is not a number"))?;
        if !x.is_finite() {
            return Err(format!("`{part}` is not finite"));
        }
        *slot = x;
    }
    Ok(Pair(v))
}

/// Degrees of freedom of the arm the command evaluates.
const N: usize = 2;

/// The output of `model eval`, field names as printed.
#[derive(Debug, Serialize)]
struct Evaluation {
    q: [f64; N],
    qd: [f64; N],
    #[serde(rename = "M")]
    m: [[f64; N]; N],
    #[serde(rename = "C")]
    c: [[f64; N]; N],
    #[serde(rename = "G")]
    g: [f64; N],
    x: [f64; N],
    #[serde(rename = "J")]
    j: [[f64; N]; N],
    #[serde(rename = "Jdot_qd")]
    jdot_qd: [f64; N],
    #[serde(rename = "Mx")]
    mx: [[f64; N]; N],
    #[serde(rename = "Cx")]
    cx: [[f64; N]; N],
    #[serde(rename = "Gx")]
    gx: [f64; N],
}

/// Row-major nested array: `rows(m)[i][j] = m[(i, j)]`.
fn rows<const N: usize>(m: &SMatrix<f64, N, N>) -> [[f64; N]; N] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

fn array<const N: usize>(v: &SVector<f64, N>) -> [f64; N] {
    std::array::from_fn(|i| v[i])
}

/// The largest joint angle `model eval` accepts (rad): beyond it the spacing of `f64`s
/// exceeds 1e-10 rad and sines and cosines of the angle lose their meaning.
const MAX_ANGLE: f64 = 1e6;

impl Evaluation {
    /// The first entry that is not finite, by name.
    fn first_non_finite(&self) -> Option<&'static str> {
        let flat = |m: &[[f64; N]; N]| m.iter().flatten().copied().collect::<Vec<_>>();
        [
            ("M", flat(&self.m)),
            ("C", flat(&self.c)),
            ("G", self.g.to_vec()),
            ("x", self.x.to_vec()),
            ("J", flat(&self.j)),
            ("Jdot_qd", self.jdot_qd.to_vec()),
            ("Mx", flat(&self.mx)),
            ("Cx", flat(&self.cx)),
            ("Gx", self.gx.to_vec()),
        ]
        .into_iter()
        .find(|(_, v)| v.iter().any(|x| !x.is_finite()))
        .map(|(name, _)| name)
    }
}

fn evaluate(arm: PlanarTwoLink, q: Vector2<f64>, qd: Vector2<f64>) -> Result<Evaluation, CliError> {
    if let Some(a) = q.iter().find(|a| a.abs() > MAX_ANGLE) {
        return Err(CliError::Usage(format!(
            "--q: {a:e} rad is too large an angle to evaluate (neighbouring f64 values are {:.1e} \
             rad apart there); give angles within ±{MAX_ANGLE:e} rad, e.g. reduced modulo 2π",
            a.abs() * f64::EPSILON
        )));
    }
    let evaluation = evaluate_terms(arm, q, qd)?;
    match evaluation.first_non_finite() {
        Some(name) => Err(CliError::Usage(format!(
            "--qd: the dynamics overflow at q = [{:e}, {:e}] rad, qd = [{:e}, {:e}] rad/s \
             (`{name}` is not finite); give smaller rates",
            q[0], q[1], qd[0], qd[1]
        ))),
        None => Ok(evaluation),
    }
}

fn evaluate_terms(
    arm: PlanarTwoLink,
    q: Vector2<f64>,
    qd: Vector2<f64>,
) -> Result<Evaluation, CliError> {
    let joint = arm.dynamics(&q, &qd)?;
    let task = TaskSpace::new(arm, arm.branch_of(&q)).at_joint(&q, &qd)?;
    Ok(Evaluation {
        q: array(&q),
        qd: array(&qd),
        m: rows(&joint.inertia),
        c: rows(&joint.coriolis),
        g: array(&joint.gravity),
        x: array(&arm.forward(&q)),
        j: rows(&task.jacobian),
        jdot_qd: array(&task.jdot_q_dot),
        mx: rows(&task.terms.inertia),
        cx: rows(&task.terms.coriolis),
        gx: array(&task.terms.gravity),
    })
}

/// Runs `sea-sim model ...`, writing its output to `out`.
pub fn run(args: ModelArgs, out: &mut dyn Write) -> Result<(), CliError> {
    match args.command {
        ModelCommand::Urdf { arm } => {
            out.write_all(sea_dynamics::urdf::to_urdf(&arm.arm()?, ROBOT_NAME).as_bytes())?;
        }
        ModelCommand::Eval { arm, q, qd } => {
            serde_json::to_writer(&mut *out, &evaluate(arm.arm()?, q.0, qd.0)?)?;
            writeln!(out)?;
        }
    }
    Ok(())
}
