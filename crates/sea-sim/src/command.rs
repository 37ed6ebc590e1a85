//! A held command history: rows `(t, u)`, the command `u` held from its row's time to the next.

use nalgebra::SVector;
use thiserror::Error;

/// One row of a command history: from time `t` on, the command is `u` (until the next row).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommandRow<const N: usize> {
    /// Time the command starts to act (s).
    pub t: f64,
    /// The command (whatever the plant's input is: joint torques, actuator forces, ...).
    pub u: SVector<f64, N>,
}

/// Why rows do not make a command history.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HistoryError {
    /// No rows at all.
    #[error("a command history needs at least one row")]
    Empty,
    /// A time or command value is NaN or infinite.
    #[error("row {row}: `{}` is {value}, not a finite number", column_name(*.column))]
    NonFinite {
        /// Index of the row (0-based).
        row: usize,
        /// Index of the value in `t, u1, …, uN` (0 is `t`, `j` is `u_j`).
        column: usize,
        /// The value.
        value: f64,
    },
    /// A row's time does not exceed the previous row's.
    #[error("row {row}: time {t} does not increase past the previous row's {previous}")]
    NotIncreasing {
        /// Index of the row (0-based).
        row: usize,
        /// Its time.
        t: f64,
        /// The previous row's time.
        previous: f64,
    },
}

/// The name of value `column` in `t, u1, …, uN`.
pub fn column_name(column: usize) -> String {
    if column == 0 {
        "t".to_owned()
    } else {
        format!("u{column}")
    }
}

/// A validated command history: at least one row, strictly increasing finite times, finite
/// commands. The first row's time is the start of a simulation.
#[derive(Debug, Clone, PartialEq)]
pub struct CommandHistory<const N: usize> {
    rows: Vec<CommandRow<N>>,
}

impl<const N: usize> CommandHistory<N> {
    /// Validates `rows`: non-empty, every value finite, times strictly increasing.
    pub fn new(rows: Vec<CommandRow<N>>) -> Result<Self, HistoryError> {
        if rows.is_empty() {
            return Err(HistoryError::Empty);
        }
        for (row, r) in rows.iter().enumerate() {
            let values = std::iter::once(r.t).chain(r.u.iter().copied());
            if let Some((column, value)) = values.enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(HistoryError::NonFinite { row, column, value });
            }
        }
        if let Some(row) = (1..rows.len()).find(|&i| rows[i].t <= rows[i - 1].t) {
            return Err(HistoryError::NotIncreasing {
                row,
                t: rows[row].t,
                previous: rows[row - 1].t,
            });
        }
        Ok(Self { rows })
    }

    /// The rows.
    pub fn rows(&self) -> &[CommandRow<N>] {
        &self.rows
    }

    /// The first row's time.
    pub fn start(&self) -> f64 {
        self.rows[0].t
    }

    /// The last row's time.
    pub fn last_time(&self) -> f64 {
        self.rows[self.rows.len() - 1].t
    }

    /// The intervals `(from, to, u)` over which each command acts when the history is run
    /// until `until`: row `i` acts from its time to `min(t_{i+1}, until)`, the last row to
    /// `until`. Rows at or after `until` do not act. With `until` = the last row's time (the
    /// default of [`crate::open_loop::simulate`]) the last row's command acts for zero time.
    pub fn segments(&self, until: f64) -> impl Iterator<Item = (f64, f64, &SVector<f64, N>)> {
        self.rows
            .iter()
            .enumerate()
            .take_while(move |(_, r)| r.t < until)
            .map(move |(i, r)| {
                let to = self.rows.get(i + 1).map_or(until, |next| next.t.min(until));
                (r.t, to, &r.u)
            })
    }
}
