//! `forcechain._native`: the engine and the analysis of forcechain as a CPython extension
//! module (PyO3, stable ABI ≥ 3.9). The public Python API lives in `python/forcechain/`,
//! which wraps these functions; nothing here changes the physics: a run goes through the
//! same `forcechain_run::run::run` as the command line, so it gives the same bits.

mod analyze;
mod columns;
mod engine;
mod errors;

use pyo3::prelude::*;

/// The commented default configuration (the paper's pile) as TOML text.
#[pyfunction]
fn default_toml() -> &'static str {
    forcechain_run::config::DEFAULT_TOML
}

/// The default configuration as JSON text (the TOML file's tables and keys).
#[pyfunction]
fn default_json() -> PyResult<String> {
    let v: toml::Value = toml::from_str(forcechain_run::config::DEFAULT_TOML)
        .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))?;
    serde_json::to_string(&v).map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
}

/// The forcechain version (the crates' version).
#[pyfunction]
fn version() -> &'static str {
    env!("CARGO_PKG_VERSION")
}

/// The extension module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(default_toml, m)?)?;
    m.add_function(wrap_pyfunction!(default_json, m)?)?;
    m.add_function(wrap_pyfunction!(version, m)?)?;
    m.add_function(wrap_pyfunction!(engine::check_config, m)?)?;
    m.add_function(wrap_pyfunction!(engine::run, m)?)?;
    m.add_function(wrap_pyfunction!(columns::read_csv, m)?)?;
    m.add_function(wrap_pyfunction!(columns::read_run_csv, m)?)?;
    m.add_function(wrap_pyfunction!(analyze::analyze, m)?)?;
    m.add_function(wrap_pyfunction!(analyze::evolve, m)?)?;
    m.add("UnstableError", m.py().get_type::<errors::UnstableError>())?;
    Ok(())
}
