//! Decimated closed-loop traces and their CSV form.
//!
//! Header (for `N = 2`; axis names `x, y`, then `3, 4, …`):
//!
//! ```text
//! t,x,y,x_d,y_d,e_x,e_y,f_x,f_y,tau_x,tau_y,z_x,z_y,eta_x,eta_y,V,w_M,w_C,w_G
//! ```
//!
//! `t` time (s); `x, y` end-effector position (m); `x_d, y_d` desired position (m); `e = x − x_d`
//! (m); `f` the interaction force `τ_f` (N); `tau` the controller's command (a task force, N;
//! the motor torques, N m, on the joint-SEA plant); `z`, `eta` the filtered errors
//! `z = ẋ − A`, `η = ϑ̃̇ + β ϑ̃` (0 for a rigid actuator; joint space on the joint-SEA plant); `V` the
//! law's Lyapunov function (empty where the law has none: NN laws); `w_M, w_C, w_G` the
//! Frobenius norms of the NN weight blocks (empty for model-based laws). Numbers in Rust's
//! shortest round-trip form. `sea-sim run` heads each trace with one `# provenance: {json}`
//! line (the run's [`Provenance`], as in `summary.json`).

use std::io::{self, Write};

use nalgebra::SVector;

use crate::closed_loop::{LoopSample, Observer};
use crate::provenance::Provenance;

/// One traced sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TraceRow<const N: usize> {
    /// Time (s).
    pub t: f64,
    /// End-effector position (m).
    pub x: SVector<f64, N>,
    /// Desired position (m).
    pub x_d: SVector<f64, N>,
    /// Interaction force `τ_f` (N).
    pub force: SVector<f64, N>,
    /// The controller's command (task space, or motor torques on the joint-SEA plant).
    pub command: SVector<f64, N>,
    /// `z`.
    pub z: SVector<f64, N>,
    /// `η`.
    pub eta: SVector<f64, N>,
    /// Lyapunov function, where known.
    pub lyapunov: Option<f64>,
    /// NN weight-block norms `[M, C, G]`, for NN laws.
    pub weight_norms: Option<[f64; 3]>,
}

/// A trace recorder keeping every `every`-th sample, into storage reserved up front.
#[derive(Debug, Clone)]
pub struct Trace<const N: usize> {
    every: usize,
    rows: Vec<TraceRow<N>>,
}

/// The name of axis `i` (0-based).
fn axis(i: usize) -> String {
    match i {
        0 => "x".to_owned(),
        1 => "y".to_owned(),
        _ => (i + 1).to_string(),
    }
}

impl<const N: usize> Trace<N> {
    /// A recorder for a run of `steps` samples keeping samples `0, every, 2 every, …`
    /// (`every` ≥ 1; 0 is taken as 1).
    pub fn new(every: usize, steps: usize) -> Self {
        let every = every.max(1);
        Self {
            every,
            rows: Vec::with_capacity(steps.div_ceil(every)),
        }
    }

    /// The recorded rows.
    pub fn rows(&self) -> &[TraceRow<N>] {
        &self.rows
    }

    /// The CSV header (see the module docs).
    pub fn header() -> Vec<String> {
        let axes = |prefix: &str, suffix: &str| {
            (0..N)
                .map(|i| {
                    if prefix.is_empty() {
                        format!("{}{suffix}", axis(i))
                    } else {
                        format!("{prefix}_{}", axis(i))
                    }
                })
                .collect::<Vec<_>>()
        };
        let mut h = vec!["t".to_owned()];
        h.extend(axes("", ""));
        h.extend(axes("", "_d"));
        for p in ["e", "f", "tau", "z", "eta"] {
            h.extend(axes(p, ""));
        }
        h.extend(["V", "w_M", "w_C", "w_G"].map(str::to_owned));
        h
    }

    /// Writes the trace as CSV, headed by the comment line of `provenance`
    /// ([`Provenance::comment_line`]: read it back with `#` as the comment character, e.g.
    /// `pandas.read_csv(path, comment="#")`).
    pub fn write_csv_with_provenance<W: Write>(
        &self,
        mut w: W,
        provenance: &Provenance,
    ) -> io::Result<()> {
        writeln!(w, "{}", provenance.comment_line())?;
        self.write_csv(w)
    }

    /// Writes the trace as CSV.
    pub fn write_csv<W: Write>(&self, w: W) -> io::Result<()> {
        let mut csv = csv::Writer::from_writer(w);
        csv.write_record(Self::header())?;
        let num = |v: f64| format!("{v:?}");
        let mut record = Vec::new();
        for r in &self.rows {
            record.clear();
            record.push(num(r.t));
            let e = r.x - r.x_d;
            for v in [&r.x, &r.x_d, &e, &r.force, &r.command, &r.z, &r.eta] {
                record.extend(v.iter().map(|&x| num(x)));
            }
            record.push(r.lyapunov.map_or_else(String::new, num));
            match r.weight_norms {
                Some(w) => record.extend(w.map(num)),
                None => record.extend(std::iter::repeat_n(String::new(), 3)),
            }
            csv.write_record(&record)?;
        }
        csv.flush()
    }
}

impl<const N: usize> Observer<N> for Trace<N> {
    fn observe(&mut self, s: &LoopSample<'_, N>) {
        if s.k.is_multiple_of(self.every) && self.rows.len() < self.rows.capacity() {
            self.rows.push(TraceRow {
                t: s.t,
                x: s.truth.x,
                x_d: s.reference.x,
                force: s.contact.force,
                command: *s.command,
                z: s.diagnostics.z,
                eta: s.diagnostics.eta,
                lyapunov: s.diagnostics.lyapunov,
                weight_norms: s.diagnostics.weight_norms,
            });
        }
    }
}
