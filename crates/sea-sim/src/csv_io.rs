//! CSV in and out: command histories (`t,u1,…,uN`) in, open-loop traces
//! (`t,q1,…,qd1,…[,theta1,…,thetad1,…]`) out.
//!
//! Numbers are written in Rust's shortest round-trip form (`{:?}`: `0.1`, `1e-7`), so reading
//! a trace back gives the very same `f64`s.

use std::fs::File;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};

use nalgebra::SVector;
use sea_dynamics::{OdeState, RigidState, SeaState};
use thiserror::Error;

use crate::command::{CommandHistory, CommandRow, HistoryError, column_name};
use crate::open_loop::Sample;

/// Why a CSV file could not be read or written. Line and column numbers are 1-based; line 1 is
/// the header.
#[derive(Debug, Error)]
pub enum CsvError {
    /// Opening, writing or renaming the file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: io::Error,
    },
    /// The CSV itself is malformed (e.g. invalid UTF-8).
    #[error("line {line}: {source}")]
    Syntax {
        /// Line of the reader when it failed.
        line: u64,
        /// The CSV reader's error.
        #[source]
        source: csv::Error,
    },
    /// The header is not exactly the expected one.
    #[error(
        "line 1: header must be exactly `{expected}`, found `{}`",
        crate::limits::excerpt(found)
    )]
    Header {
        /// The header required.
        expected: String,
        /// The header found (cut in the message when long).
        found: String,
    },
    /// A row has the wrong number of fields.
    #[error("line {line}: expected {expected} fields, found {found}")]
    FieldCount {
        /// The row's line.
        line: u64,
        /// Fields required.
        expected: usize,
        /// Fields found.
        found: usize,
    },
    /// A field is not a number.
    #[error(
        "line {line}, column {column} (`{name}`): `{}` is not a number",
        crate::limits::excerpt(text)
    )]
    NotANumber {
        /// The row's line.
        line: u64,
        /// The field's column.
        column: usize,
        /// The column's name.
        name: String,
        /// The field's text (cut in the message when long).
        text: String,
    },
    /// A field is NaN or infinite.
    #[error("line {line}, column {column} (`{name}`): {value} is not finite")]
    NonFinite {
        /// The row's line.
        line: u64,
        /// The field's column.
        column: usize,
        /// The column's name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A row's time does not exceed the previous row's.
    #[error("line {line}, column 1 (`t`): time {t} does not increase past the previous {previous}")]
    NotIncreasing {
        /// The row's line.
        line: u64,
        /// Its time.
        t: f64,
        /// The previous row's time.
        previous: f64,
    },
    /// The header is followed by no data row.
    #[error("no data rows after the header")]
    NoRows,
}

/// The command header `t,u1,…,uN`.
pub fn command_header(n: usize) -> String {
    (0..=n).map(column_name).collect::<Vec<_>>().join(",")
}

/// Reads a command history from the CSV file at `path` (see [`parse_commands`]).
pub fn read_commands<const N: usize>(path: &Path) -> Result<CommandHistory<N>, CsvError> {
    let file = File::open(path).map_err(|source| CsvError::Io {
        path: path.to_owned(),
        source,
    })?;
    parse_commands(file)
}

/// Parses a command history: the header exactly `t,u1,…,uN`, then one row per command with
/// strictly increasing finite times and finite values (surrounding spaces in a field are
/// allowed, blank lines skipped). Errors name the line and column.
pub fn parse_commands<const N: usize, R: Read>(reader: R) -> Result<CommandHistory<N>, CsvError> {
    let mut csv = csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .from_reader(reader);
    let mut record = csv::StringRecord::new();
    let expected = command_header(N);
    let found = if next(&mut csv, &mut record)? {
        record.iter().collect::<Vec<_>>().join(",")
    } else {
        String::new()
    };
    if found != expected {
        return Err(CsvError::Header { expected, found });
    }
    let mut rows = Vec::new();
    let mut lines = Vec::new();
    while next(&mut csv, &mut record)? {
        let line = record.position().map_or(0, |p| p.line());
        if record.len() != N + 1 {
            return Err(CsvError::FieldCount {
                line,
                expected: N + 1,
                found: record.len(),
            });
        }
        let mut values = vec![0.0; N + 1];
        for (column, (text, value)) in record.iter().zip(values.iter_mut()).enumerate() {
            *value = text.trim().parse().map_err(|_| CsvError::NotANumber {
                line,
                column: column + 1,
                name: column_name(column),
                text: text.to_owned(),
            })?;
        }
        rows.push(CommandRow {
            t: values[0],
            u: SVector::from_iterator(values[1..].iter().copied()),
        });
        lines.push(line);
    }
    CommandHistory::new(rows).map_err(|e| match e {
        HistoryError::Empty => CsvError::NoRows,
        HistoryError::NonFinite { row, column, value } => CsvError::NonFinite {
            line: lines[row],
            column: column + 1,
            name: column_name(column),
            value,
        },
        HistoryError::NotIncreasing { row, t, previous } => CsvError::NotIncreasing {
            line: lines[row],
            t,
            previous,
        },
    })
}

/// Reads the next record; `false` at the end of input.
fn next<R: Read>(
    csv: &mut csv::Reader<R>,
    record: &mut csv::StringRecord,
) -> Result<bool, CsvError> {
    csv.read_record(record).map_err(|source| CsvError::Syntax {
        line: csv.position().line(),
        source,
    })
}

/// The names of a state's trace columns, in the order of [`OdeState::components`].
pub trait TraceColumns: OdeState {
    /// Column names after `t`.
    fn column_names() -> Vec<String>;
}

fn numbered(prefix: &str, n: usize) -> impl Iterator<Item = String> + '_ {
    (1..=n).map(move |i| format!("{prefix}{i}"))
}

/// `q1…qN, qd1…qdN`.
impl<const N: usize> TraceColumns for RigidState<N> {
    fn column_names() -> Vec<String> {
        numbered("q", N).chain(numbered("qd", N)).collect()
    }
}

/// `q1…qN, qd1…qdN, theta1…thetaN, thetad1…thetadN`.
impl<const N: usize> TraceColumns for SeaState<N> {
    fn column_names() -> Vec<String> {
        numbered("q", N)
            .chain(numbered("qd", N))
            .chain(numbered("theta", N))
            .chain(numbered("thetad", N))
            .collect()
    }
}

/// Writes `samples` as CSV to `writer`: the header `t,<S::column_names()>`, then one row per
/// sample.
pub fn write_trace_to<S: TraceColumns, W: Write>(
    writer: W,
    samples: &[Sample<S>],
) -> Result<(), csv::Error> {
    let mut csv = csv::Writer::from_writer(writer);
    csv.write_record(std::iter::once("t".to_owned()).chain(S::column_names()))?;
    for s in samples {
        let values = std::iter::once(s.t).chain(s.state.components());
        csv.write_record(values.map(|v| format!("{v:?}")))?;
    }
    csv.flush()?;
    Ok(())
}

/// Writes `samples` to the CSV file at `path` atomically ([`crate::output::write_atomic`]),
/// so a reader never sees a half-written trace.
pub fn write_trace<S: TraceColumns>(path: &Path, samples: &[Sample<S>]) -> Result<(), CsvError> {
    crate::output::write_atomic(path, |w| {
        write_trace_to(w, samples).map_err(std::io::Error::from)
    })
    .map_err(|source| CsvError::Io {
        path: path.to_owned(),
        source,
    })
}
