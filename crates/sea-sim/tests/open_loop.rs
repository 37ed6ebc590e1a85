//! Open-loop runs, their CSV input and output.

use nalgebra::Vector2;
use sea_dynamics::{
    Elbow, FreeSpace, InverseKinematics, Kinematics, PaperPlant, PlanarTwoLink, Plant, RigidPlant,
    RigidState, Sea, SeaState, Wall,
};
use sea_sim::command::{CommandHistory, CommandRow, HistoryError};
use sea_sim::csv_io::{CsvError, parse_commands, read_commands, write_trace, write_trace_to};
use sea_sim::integrate::{Dopri5, Rk4, rk4_step};
use sea_sim::open_loop::{OpenLoopError, Sample, Solver, simulate};

type Rigid = RigidPlant<PlanarTwoLink, FreeSpace>;

fn rigid() -> (Rigid, RigidState<2>) {
    let plant = RigidPlant {
        arm: PlanarTwoLink::paper(),
        env: FreeSpace,
    };
    let y0 = RigidState {
        q: Vector2::new(-0.4, 1.1),
        q_dot: Vector2::new(0.3, -0.2),
    };
    (plant, y0)
}

/// Rows at `0, step, 2 step, …, n step`, all with command `u`.
fn constant(u: Vector2<f64>, n: u32, step: f64) -> CommandHistory<2> {
    CommandHistory::new(
        (0..=n)
            .map(|i| CommandRow {
                t: f64::from(i) * step,
                u,
            })
            .collect(),
    )
    .unwrap()
}

fn max_diff(a: &RigidState<2>, b: &RigidState<2>) -> f64 {
    (a.q - b.q).abs().max().max((a.q_dot - b.q_dot).abs().max())
}

#[test]
fn zero_history_equals_direct_integration() {
    let (plant, y0) = rigid();
    let history = constant(Vector2::zeros(), 10, 0.1);
    let mut f = |_t: f64, y: &RigidState<2>| plant.derivative(y, &Vector2::zeros());

    let rk4 = Rk4::new(1e-3).unwrap();
    let run = simulate(&plant, &y0, &history, &Solver::Rk4(rk4), None).unwrap();
    assert_eq!(run.samples.len(), 11);
    for (sample, row) in run.samples.iter().zip(history.rows()) {
        assert_eq!(sample.t, row.t);
        let direct = rk4.integrate(&mut f, 0.0, &y0, row.t).unwrap();
        assert!(max_diff(&sample.state, &direct) < 1e-12, "t = {}", row.t);
    }
    assert_eq!(run.stats.accepted, 1000);

    // Dormand–Prince: the row times force step ends, so agreement is to the tolerance only.
    let dp = Dopri5::new(1e-11, 1e-11).unwrap();
    let solver = Solver::Dopri5 {
        config: dp,
        guard: None,
    };
    let run = simulate(&plant, &y0, &history, &solver, None).unwrap();
    let direct = dp.integrate(&mut f, 0.0, y0, 1.0).unwrap();
    let diff = max_diff(&run.samples[10].state, direct.state());
    eprintln!("DP5(4) open loop vs direct at rtol 1e-11: {diff:.2e}");
    assert!(diff < 1e-9);
}

#[test]
fn constant_command_split_into_rows_equals_one_row() {
    let (plant, y0) = rigid();
    let u = Vector2::new(12.0, -3.5);
    let one_row = CommandHistory::new(vec![CommandRow { t: 0.0, u }]).unwrap();
    let split = constant(u, 20, 0.05);
    let solver = Solver::Rk4(Rk4::new(1e-3).unwrap());
    let a = simulate(&plant, &y0, &one_row, &solver, Some(1.0)).unwrap();
    let b = simulate(&plant, &y0, &split, &solver, None).unwrap();
    assert_eq!(a.samples.len(), 2);
    assert_eq!(b.samples.len(), 21);
    let (end_a, end_b) = (a.samples[1], b.samples[20]);
    assert_eq!((end_a.t, end_b.t), (1.0, 1.0));
    assert!(max_diff(&end_a.state, &end_b.state) < 1e-12);
}

#[test]
fn end_time_extends_or_truncates_the_history() {
    let (plant, y0) = rigid();
    let history = constant(Vector2::zeros(), 4, 0.25);
    let solver = Solver::Rk4(Rk4::new(1e-2).unwrap());
    let times = |until| -> Vec<f64> {
        let run = simulate(&plant, &y0, &history, &solver, until).unwrap();
        run.samples.iter().map(|s| s.t).collect()
    };
    assert_eq!(times(None), [0.0, 0.25, 0.5, 0.75, 1.0]);
    assert_eq!(times(Some(1.5)), [0.0, 0.25, 0.5, 0.75, 1.0, 1.5]);
    assert_eq!(times(Some(0.6)), [0.0, 0.25, 0.5, 0.6]);
    assert_eq!(times(Some(0.0)), [0.0]);
    for bad in [-0.1, f64::NAN] {
        assert!(matches!(
            simulate(&plant, &y0, &history, &solver, Some(bad)),
            Err(OpenLoopError::BadEndTime { .. })
        ));
    }
}

#[test]
fn history_rows_are_validated() {
    let row = |t, u1| CommandRow {
        t,
        u: Vector2::new(u1, 0.0),
    };
    assert_eq!(CommandHistory::<2>::new(vec![]), Err(HistoryError::Empty));
    assert_eq!(
        CommandHistory::new(vec![row(0.0, 1.0), row(0.0, 1.0)]),
        Err(HistoryError::NotIncreasing {
            row: 1,
            t: 0.0,
            previous: 0.0
        })
    );
    let e = CommandHistory::new(vec![row(0.0, 1.0), row(1.0, f64::INFINITY)]).unwrap_err();
    assert_eq!(e.to_string(), "row 1: `u1` is inf, not a finite number");
}

/// Paper plant against the paper's wall (`y = 0.4 m`), the end effector starting 0.1 m below
/// it and moving up at 1.5 m/s, the actuator pushed up by a command that changes every 50 ms.
struct Collision {
    plant: PaperPlant<PlanarTwoLink, Wall<2>, 2>,
    y0: SeaState<2>,
    history: CommandHistory<2>,
}

impl Collision {
    fn new() -> Self {
        let arm = PlanarTwoLink::paper();
        let x0 = Vector2::new(1.0, 0.3);
        let xd0 = Vector2::new(0.0, 1.5);
        let q = arm.inverse(&x0, Elbow::Positive).unwrap();
        let qd = arm.jacobian(&q).try_inverse().unwrap() * xd0;
        let rows = (0..=10)
            .map(|i| CommandRow {
                t: 0.05 * f64::from(i),
                u: Vector2::new(2.0, 20.0 + 5.0 * f64::from(i)),
            })
            .collect();
        Self {
            plant: PaperPlant {
                arm,
                sea: Sea::paper(),
                env: Wall::paper(),
            },
            y0: SeaState {
                q,
                q_dot: qd,
                theta: x0,
                theta_dot: xd0,
            },
            history: CommandHistory::new(rows).unwrap(),
        }
    }

    fn penetration(&self, y: &SeaState<2>) -> f64 {
        Wall::paper().penetration(&self.plant.arm.forward(&y.q))
    }

    /// Reference: plain RK4 steps of 1e-5 s through each row, the first wall crossing found by
    /// linear interpolation of the penetration between two steps (error ~ dt² |δ̈| / (8 |δ̇|),
    /// below 1e-10 s here), and the final state.
    fn reference(&self) -> (f64, SeaState<2>) {
        let mut y = self.y0;
        let mut crossing = None;
        for (from, to, u) in self.history.segments(self.history.last_time()) {
            let mut f = |_t: f64, s: &SeaState<2>| self.plant.derivative(s, u);
            let n = ((to - from) / 1e-5).round() as u32;
            let h = (to - from) / f64::from(n);
            for k in 0..n {
                let t = from + f64::from(k) * h;
                let next = rk4_step(&mut f, t, &y, h).unwrap();
                let (d0, d1) = (self.penetration(&y), self.penetration(&next));
                if crossing.is_none() && d0 < 0.0 && d1 >= 0.0 {
                    crossing = Some(t + h * d0 / (d0 - d1));
                }
                y = next;
            }
        }
        (crossing.expect("the arm reaches the wall"), y)
    }
}

#[test]
fn contact_onset_is_located_where_a_fine_reference_crosses() {
    let c = Collision::new();
    let (t_ref, y_ref) = c.reference();
    let guard = |_t: f64, y: &SeaState<2>| c.penetration(y);
    let solver = Solver::Dopri5 {
        config: Dopri5::new(1e-10, 1e-10).unwrap(),
        guard: Some(&guard),
    };
    let run = simulate(&c.plant, &c.y0, &c.history, &solver, None).unwrap();
    assert_eq!(run.samples.len(), 11);
    let onset = run.events.first().expect("a contact event");
    let y_end = run.samples[10].state;
    let end_err = (y_end.q - y_ref.q)
        .abs()
        .max()
        .max((y_end.q_dot - y_ref.q_dot).abs().max());
    eprintln!(
        "contact onset {:.12} s vs reference {t_ref:.12} s ({:.1e}); {} events; end state \
         differs by {end_err:.1e}; {:?}",
        onset.t,
        onset.t - t_ref,
        run.events.len(),
        run.stats
    );
    assert!(t_ref > 0.0 && t_ref < 0.5);
    assert!((onset.t - t_ref).abs() < 1e-9);
    assert!(c.penetration(&onset.state) >= 0.0 && c.penetration(&onset.state) < 1e-9);
    // The kink at onset is not smeared: the end of the run agrees with the fine reference.
    assert!(end_err < 1e-8);
}

#[test]
fn trace_csv_round_trips_exactly() {
    let c = Collision::new();
    let solver = Solver::Rk4(Rk4::new(1e-3).unwrap());
    let run = simulate(&c.plant, &c.y0, &c.history, &solver, None).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("trace.csv");
    write_trace(&path, &run.samples).unwrap();
    // Only the trace itself is left behind: the temporary file was renamed over it.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);

    let mut reader = csv::Reader::from_path(&path).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    assert_eq!(
        header.join(","),
        "t,q1,q2,qd1,qd2,theta1,theta2,thetad1,thetad2"
    );
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), run.samples.len());
    for (row, s) in rows.iter().zip(&run.samples) {
        let y = &s.state;
        let expected = [s.t, y.q[0], y.q[1], y.q_dot[0], y.q_dot[1]]
            .into_iter()
            .chain([y.theta[0], y.theta[1], y.theta_dot[0], y.theta_dot[1]]);
        assert!(row.iter().copied().eq(expected), "bit-exact values");
    }

    // A rigid trace has no actuator columns.
    let mut out = Vec::new();
    let (_, y0) = rigid();
    write_trace_to(&mut out, &[Sample { t: 0.0, state: y0 }]).unwrap();
    let text = String::from_utf8(out).unwrap();
    assert_eq!(text, "t,q1,q2,qd1,qd2\n0.0,-0.4,1.1,0.3,-0.2\n");
}

#[test]
fn command_csv_is_read_exactly() {
    let text = "t,u1,u2\n0,1.5,-2\n\n0.1, 1e-7 ,3.25\n0.30000000000000004,0,0\n";
    let h = parse_commands::<2, _>(text.as_bytes()).unwrap();
    let expected = [
        (0.0, 1.5, -2.0),
        (0.1, 1e-7, 3.25),
        (0.30000000000000004, 0.0, 0.0),
    ];
    assert_eq!(h.rows().len(), 3);
    for (row, (t, u1, u2)) in h.rows().iter().zip(expected) {
        assert_eq!((row.t, row.u[0], row.u[1]), (t, u1, u2));
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("u.csv");
    std::fs::write(&path, text).unwrap();
    assert_eq!(read_commands::<2>(&path).unwrap(), h);
    assert!(matches!(
        read_commands::<2>(&dir.path().join("missing.csv")),
        Err(CsvError::Io { .. })
    ));
}

fn parse_err(text: &str) -> CsvError {
    parse_commands::<2, _>(text.as_bytes()).unwrap_err()
}

#[test]
fn bad_command_csv_names_line_and_column() {
    let e = parse_err("time,u1,u2\n0,0,0\n");
    assert!(matches!(e, CsvError::Header { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "line 1: header must be exactly `t,u1,u2`, found `time,u1,u2`"
    );
    assert!(matches!(parse_err(""), CsvError::Header { .. }));
    assert!(matches!(parse_err("t,u1,u2\n"), CsvError::NoRows));

    let e = parse_err("t,u1,u2\n0,0,0\n0.1,x,0\n");
    assert_eq!(
        e.to_string(),
        "line 3, column 2 (`u1`): `x` is not a number"
    );
    let e = parse_err("t,u1,u2\n0,0,0\n0.2,0,0\n0.2,1,1\n");
    assert!(
        matches!(e, CsvError::NotIncreasing { line: 4, .. }),
        "{e:?}"
    );
    assert!(e.to_string().starts_with("line 4, column 1 (`t`)"), "{e}");
    let e = parse_err("t,u1,u2\n0,0,0\n0.1,0,NaN\n");
    assert_eq!(e.to_string(), "line 3, column 3 (`u2`): NaN is not finite");
    let e = parse_err("t,u1,u2\n0,0\n");
    assert!(matches!(
        e,
        CsvError::FieldCount {
            line: 2,
            expected: 3,
            found: 2
        }
    ));
}
