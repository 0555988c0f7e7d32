//! A run directory's CSV files as columns: each column one numpy array that takes over the
//! Rust vector it was parsed into (no copy).
//!
//! Integer columns (`id`, `i`, `j`, `contact`) become int64, `sliding` and `fixed` bool, every
//! other column float64 (an empty field, as the analysis writes for "none", is NaN). Numbers are parsed by Rust's correctly rounded parser, so the
//! shortest round-trip text of the writers gives back the same bits.

use crate::errors;
use forcechain::error::CliError;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// Columns read as integers.
const INTEGER: [&str; 4] = ["id", "i", "j", "contact"];
/// Columns read as booleans (0 or 1).
const BOOLEAN: [&str; 2] = ["sliding", "fixed"];

/// One parsed column.
enum Column {
    Float(Vec<f64>),
    Int(Vec<i64>),
    Bool(Vec<bool>),
}

impl Column {
    fn for_name(name: &str) -> Column {
        if INTEGER.contains(&name) {
            Column::Int(Vec::new())
        } else if BOOLEAN.contains(&name) {
            Column::Bool(Vec::new())
        } else {
            Column::Float(Vec::new())
        }
    }

    /// Appends `text`, or says what was expected.
    fn push(&mut self, text: &str) -> Result<(), String> {
        let t = text.trim();
        match self {
            Column::Float(v) if t.is_empty() => v.push(f64::NAN),
            Column::Float(v) => v.push(
                t.parse()
                    .map_err(|_| format!("expected a number, got {t:?}"))?,
            ),
            Column::Int(v) => v.push(
                t.parse()
                    .map_err(|_| format!("expected an integer, got {t:?}"))?,
            ),
            Column::Bool(v) => v.push(match t {
                "0" | "false" => false,
                "1" | "true" => true,
                _ => return Err(format!("expected 0 or 1, got {t:?}")),
            }),
        }
        Ok(())
    }
}

/// The error for line `line` of `path`, in the command line's `FILE:LINE: message` form.
fn data_error(path: &Path, line: usize, message: String) -> CliError {
    CliError::Data {
        path: path.to_path_buf(),
        line,
        message,
    }
}

/// Parses the CSV file `path` (header line, then one record per line) into named columns.
fn parse(path: &Path) -> Result<Vec<(String, Column)>, CliError> {
    let text = std::fs::read_to_string(path).map_err(|source| CliError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .from_reader(text.as_bytes());
    let headers = reader
        .headers()
        .map_err(|e| data_error(path, 1, format!("malformed header: {e}")))?
        .clone();
    if headers.is_empty() || headers.iter().all(|h| h.trim().is_empty()) {
        return Err(data_error(path, 1, "empty file, expected a header".into()));
    }
    let mut cols: Vec<(String, Column)> = headers
        .iter()
        .map(|h| (h.trim().to_string(), Column::for_name(h.trim())))
        .collect();
    for (k, rec) in reader.records().enumerate() {
        let line = k + 2;
        let rec = rec.map_err(|e| data_error(path, line, format!("malformed record: {e}")))?;
        for ((name, col), field) in cols.iter_mut().zip(rec.iter()) {
            col.push(field)
                .map_err(|m| data_error(path, line, format!("column `{name}`: {m}")))?;
        }
    }
    Ok(cols)
}

/// Reads a CSV file of a run directory (grains.csv, contacts.csv, the trace files, the
/// analysis' CSVs) into a dict of numpy arrays, one per column, in the file's column order.
#[pyfunction]
pub fn read_csv<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let cols = py.detach(|| parse(&path)).map_err(errors::cli)?;
    let d = PyDict::new(py);
    for (name, col) in cols {
        match col {
            Column::Float(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::Int(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::Bool(v) => d.set_item(name, v.into_pyarray(py))?,
        }
    }
    Ok(d)
}
