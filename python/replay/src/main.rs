//! The Rust side of the bindings' bit-for-bit test (`python/tests/test_bits.py`): the
//! controller of a `ControllerSpec` stepped on a recorded sequence of joint-space samples,
//! through `impedance-ctrl` alone (not through the bindings), each command printed in Rust's
//! shortest round-trip form.
//!
//! `sea-impedance-replay SPEC.toml DT < samples.csv > commands.csv`: each input line holds 16
//! numbers, `q`, `q̇`, `ϑ`, `ϑ̇`, the force, `x_d`, `ẋ_d`, `ẍ_d` (two each; the paper's plant:
//! the task-level SEA on the paper's arm); each output line `τ_x,τ_y`.

use std::io::{BufRead, Write};

use impedance_ctrl::{
    Compensation, ControllerSpec, ImpedanceController, MeasurementModel, NnCompensation, Reference,
};
use nalgebra::Vector2;
use sea_dynamics::{PlanarTwoLink, SeaState};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let [_, spec, dt] = args.as_slice() else {
        return Err("usage: sea-impedance-replay SPEC.toml DT < samples.csv".into());
    };
    let spec: ControllerSpec = toml::from_str(&std::fs::read_to_string(spec)?)?;
    if spec.compensation != Compensation::Network {
        return Err("replay runs the network compensation".into());
    }
    let dt: f64 = dt.parse()?;
    let network: NnCompensation<2, 9> = spec.network()?;
    let mut controller = ImpedanceController::new(spec.law()?, network);
    let sensors = MeasurementModel::task_sea(PlanarTwoLink::paper());
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    for line in std::io::stdin().lock().lines() {
        let v = line?
            .split(',')
            .map(str::parse::<f64>)
            .collect::<Result<Vec<_>, _>>()?;
        let [
            q1,
            q2,
            qd1,
            qd2,
            t1,
            t2,
            td1,
            td2,
            f1,
            f2,
            x1,
            x2,
            v1,
            v2,
            a1,
            a2,
        ] = v[..]
        else {
            return Err(format!("expected 16 numbers per line, got {}", v.len()).into());
        };
        let state = SeaState {
            q: Vector2::new(q1, q2),
            q_dot: Vector2::new(qd1, qd2),
            theta: Vector2::new(t1, t2),
            theta_dot: Vector2::new(td1, td2),
        };
        let reference = Reference {
            x: Vector2::new(x1, x2),
            x_dot: Vector2::new(v1, v2),
            x_ddot: Vector2::new(a1, a2),
        };
        let tau = controller.step(&sensors.sea(&state, Vector2::new(f1, f2)), &reference, dt)?;
        writeln!(out, "{:?},{:?}", tau[0], tau[1])?;
    }
    Ok(())
}
