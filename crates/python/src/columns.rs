//! A run directory's CSV files as columns: each column one numpy array that takes over the
//! Rust vector it was parsed into (no copy).
//!
//! Integer columns (`id`, `i`, `j`, `contact`, `wall`) become int64, `sliding` and `fixed`
//! bool, `kind` (drivers.csv) a list of str, every other column float64 (an empty field, as the analysis writes for "none", is NaN). Numbers are parsed by Rust's correctly rounded parser, so the
//! shortest round-trip text of the writers gives back the same bits.

use crate::errors;
use forcechain_analysis::io::{CONTACT_COLUMNS, GRAIN_COLUMNS};
use forcechain_analysis::table::{self, Columns, Table};
use forcechain_run::error::RunError;
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};

/// Columns read as integers.
const INTEGER: [&str; 5] = ["id", "i", "j", "contact", "wall"];
/// Columns read as text.
const TEXT: [&str; 1] = ["kind"];
/// Columns read as booleans (0 or 1).
const BOOLEAN: [&str; 2] = ["sliding", "fixed"];

/// One parsed column.
enum Column {
    Float(Vec<f64>),
    Int(Vec<i64>),
    Bool(Vec<bool>),
    Text(Vec<String>),
}

impl Column {
    fn for_name(name: &str) -> Column {
        if INTEGER.contains(&name) {
            Column::Int(Vec::new())
        } else if BOOLEAN.contains(&name) {
            Column::Bool(Vec::new())
        } else if TEXT.contains(&name) {
            Column::Text(Vec::new())
        } else {
            Column::Float(Vec::new())
        }
    }

    /// Appends `text`, or says what was expected.
    fn push(&mut self, text: &str) -> Result<(), String> {
        match self {
            Column::Float(v) if text.is_empty() => v.push(f64::NAN),
            Column::Float(v) => v.push(table::number(text)?),
            Column::Int(v) => v.push(table::integer(text)?),
            Column::Bool(v) => v.push(table::boolean(text)?),
            Column::Text(v) => v.push(text.to_string()),
        }
        Ok(())
    }
}

/// Parses the CSV file `path` into named columns with the analysis' table reader (the one
/// reader of every table): with `columns`, the header must be exactly those (in any order).
fn parse(path: &Path, columns: Columns) -> Result<Vec<(String, Column)>, RunError> {
    let mut t = Table::open(path, columns).map_err(RunError::from_table)?;
    let mut cols: Vec<(String, Column)> = t
        .header()
        .iter()
        .map(|h| (h.clone(), Column::for_name(h)))
        .collect();
    t.for_each(|r| {
        for (k, (_, col)) in cols.iter_mut().enumerate() {
            r.parse_at(k, |field| col.push(field))?;
        }
        Ok(())
    })
    .map_err(RunError::from_table)?;
    Ok(cols)
}

/// The columns as a dict of numpy arrays, in the file's order.
fn to_dict(py: Python<'_>, cols: Vec<(String, Column)>) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    for (name, col) in cols {
        match col {
            Column::Float(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::Int(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::Bool(v) => d.set_item(name, v.into_pyarray(py))?,
            Column::Text(v) => d.set_item(name, v)?,
        }
    }
    Ok(d)
}

/// Reads a CSV file of a run directory (grains.csv, contacts.csv, the trace files, the
/// analysis' CSVs) into a dict of numpy arrays, one per column, in the file's column order.
#[pyfunction]
pub fn read_csv<'py>(py: Python<'py>, path: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let cols = py
        .detach(|| parse(&path, Columns::ANY))
        .map_err(errors::cli)?;
    to_dict(py, cols)
}

/// Reads grains.csv (`kind = "grains"`) or contacts.csv (`"contacts"`) of a run directory,
/// whose header must hold the contract's columns (in any order; other columns are
/// carried): a missing column raises ValueError naming the file and the column.
#[pyfunction]
pub fn read_run_csv<'py>(
    py: Python<'py>,
    path: PathBuf,
    kind: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let columns = match kind {
        "grains" => GRAIN_COLUMNS,
        "contacts" => CONTACT_COLUMNS,
        _ => {
            return Err(pyo3::exceptions::PyValueError::new_err(format!(
                "kind must be \"grains\" or \"contacts\", got {kind:?}"
            )))
        }
    };
    let cols = py.detach(|| parse(&path, columns)).map_err(errors::cli)?;
    to_dict(py, cols)
}
