//! `sea-sim simulate`: an open-loop run of a plant under a held command history from CSV.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};
use nalgebra::Vector2;
use sea_dynamics::{
    Environment, FreeSpace, JointSeaPlant, Kinematics, PaperPlant, PlanarTwoLink, Plant,
    RigidPlant, RigidState, Sea, SeaState, Wall,
};
use sea_sim::csv_io::{CsvError, TraceColumns, read_commands, write_trace_to};
use sea_sim::integrate::Rk4;
use sea_sim::limits;
use sea_sim::open_loop::{Solver, simulate};
use sea_sim::output::{AtomicFile, check_output_file};
use sea_sim::preflight::{RK4_STABLE_STEP, fastest_rate};

use super::CliError;

/// Arguments of `sea-sim simulate`.
#[derive(Debug, Args)]
pub struct SimulateArgs {
    /// The plant (the paper's arm, SEA `M_p = 1`, `K_p = 60` where it has one).
    #[arg(long, value_enum)]
    plant: PlantKind,
    /// Command history, CSV with header `t,u1,u2`: each row's command held until the next.
    #[arg(long, value_name = "FILE.csv")]
    torques: PathBuf,
    /// Initial joint angles (rad).
    #[arg(
        long,
        value_name = "Q1,Q2",
        value_delimiter = ',',
        num_args = 1,
        required = true,
        allow_hyphen_values = true
    )]
    q0: Vec<f64>,
    /// Initial joint rates (rad/s); 0 by default.
    #[arg(
        long,
        value_name = "QD1,QD2",
        value_delimiter = ',',
        num_args = 1,
        allow_hyphen_values = true
    )]
    qd0: Vec<f64>,
    /// Initial actuator position of the SEA plants: the task-level actuator point (m) for
    /// `paper`, the motor angles (rad) for `joint-sea`. Default: the spring relaxed
    /// (`x(q0)` resp. `q0`). Not for `rigid`.
    #[arg(
        long,
        value_name = "T1,T2",
        value_delimiter = ',',
        num_args = 1,
        allow_hyphen_values = true
    )]
    theta0: Vec<f64>,
    /// Initial actuator rates of the SEA plants; 0 by default. Not for `rigid`.
    #[arg(
        long,
        value_name = "TD1,TD2",
        value_delimiter = ',',
        num_args = 1,
        allow_hyphen_values = true
    )]
    thetad0: Vec<f64>,
    /// Free space instead of the paper's wall at y = 0.4 m (500 N/m).
    #[arg(long)]
    no_wall: bool,
    /// Longest RK4 substep (s); refused when too long for the plant's fastest mode at the
    /// start.
    #[arg(long, default_value_t = 1e-4)]
    dt: f64,
    /// Output trace, CSV `t,q1,q2,qd1,qd2` (+ `theta1,theta2,thetad1,thetad2` for SEA plants);
    /// replaced atomically, never the torques file.
    #[arg(long, value_name = "FILE.csv")]
    out: PathBuf,
    /// The most RK4 substeps (the command span over `--dt`) to accept.
    #[arg(long, value_name = "N", default_value_t = limits::MAX_OPEN_LOOP_SUBSTEPS)]
    max_substeps: u64,
}

/// Which plant to integrate.
#[derive(Debug, Clone, Copy, ValueEnum)]
enum PlantKind {
    /// Task-level SEA between the actuator point and the end effector (the paper's (1)).
    Paper,
    /// One SEA per joint; the inputs are motor torques.
    JointSea,
    /// Rigid actuators; the inputs are joint torques.
    Rigid,
}

pub fn run(args: SimulateArgs, _out: &mut dyn Write) -> Result<(), CliError> {
    if args.no_wall {
        run_in(&args, FreeSpace)
    } else {
        run_in(&args, Wall::paper())
    }
}

fn run_in<E: Environment<2> + Copy>(args: &SimulateArgs, env: E) -> Result<(), CliError> {
    let has_actuator_state = !(args.theta0.is_empty() && args.thetad0.is_empty());
    if matches!(args.plant, PlantKind::Rigid) && has_actuator_state {
        return Err(CliError::Usage(
            "--theta0 and --thetad0 set the actuator of an SEA plant; --plant rigid has none \
             (use --plant paper or joint-sea)"
                .to_owned(),
        ));
    }
    let arm = PlanarTwoLink::paper();
    let pair = |flag: &str, v: &[f64]| match v {
        &[a, b] if a.is_finite() && b.is_finite() => Ok(Vector2::new(a, b)),
        _ => Err(CliError::Usage(format!(
            "{flag} needs two finite numbers A,B"
        ))),
    };
    let optional = |flag: &str, v: &[f64]| (!v.is_empty()).then(|| pair(flag, v)).transpose();
    let q = pair("--q0", &args.q0)?;
    let qd = optional("--qd0", &args.qd0)?.unwrap_or_else(Vector2::zeros);
    let theta = optional("--theta0", &args.theta0)?;
    let theta_dot = optional("--thetad0", &args.thetad0)?.unwrap_or_else(Vector2::zeros);
    let sea = Sea::paper();
    // By default the SEA starts with its spring relaxed (at `relaxed`) and its actuator at rest.
    let sea_state = |relaxed| SeaState {
        q,
        q_dot: qd,
        theta: theta.unwrap_or(relaxed),
        theta_dot,
    };
    match args.plant {
        PlantKind::Paper => integrate(
            args,
            &PaperPlant { arm, sea, env },
            &sea_state(arm.forward(&q)),
        ),
        PlantKind::JointSea => integrate(args, &JointSeaPlant { arm, sea, env }, &sea_state(q)),
        PlantKind::Rigid => integrate(args, &RigidPlant { arm, env }, &RigidState { q, q_dot: qd }),
    }
}

fn integrate<P>(args: &SimulateArgs, plant: &P, y0: &P::State) -> Result<(), CliError>
where
    P: Plant<2>,
    P::State: TraceColumns,
{
    check_output_file(&args.out, &[&args.torques], "trace.csv")?;
    let rk4 = Rk4::new(args.dt).map_err(|e| CliError::Usage(format!("--dt: {e}")))?;
    let history = read_commands::<2>(&args.torques).map_err(|e| match e {
        // The I/O error names the file already.
        CsvError::Io { .. } => CliError::Usage(format!("--torques: {e}")),
        e => CliError::Usage(format!("{}: {e}", args.torques.display())),
    })?;
    let span = history.last_time() - history.start();
    let substeps: f64 = history
        .segments(history.last_time())
        .map(|(from, to, _)| limits::substeps_over(to - from, args.dt))
        .sum();
    limits::check(
        "RK4 substeps",
        || {
            format!(
                "{} s of commands / --dt {} s",
                limits::number(span),
                limits::number(args.dt)
            )
        },
        substeps,
        args.max_substeps,
        || "give a longer --dt or a shorter command file, or raise --max-substeps".to_owned(),
    )
    .map_err(|source| CliError::Limit {
        flag: "--dt",
        source,
    })?;
    let u0 = &history.rows()[0].u;
    match fastest_rate(plant, y0, u0) {
        Some(rate) if args.dt * rate > RK4_STABLE_STEP => {
            return Err(CliError::Usage(format!(
                "--dt: {} s is too long for this plant: its fastest mode at the start has rate \
                 {rate:.3} 1/s, and RK4 is stable only for dt <= {RK4_STABLE_STEP} / rate = {:.3e} s",
                limits::number(args.dt),
                RK4_STABLE_STEP / rate
            )));
        }
        _ => {}
    }
    // Created before the run, so that an unwritable folder is known before any work.
    let file = AtomicFile::create(&args.out).map_err(|e| CliError::path(&args.out, e))?;
    let run = simulate(plant, y0, &history, &Solver::Rk4(rk4), None)
        .map_err(|e| CliError::Usage(format!("simulation failed: {e}")))?;
    file.write(|w| write_trace_to(w, &run.samples).map_err(std::io::Error::from))
        .map_err(|e| CliError::path(&args.out, e))
}
