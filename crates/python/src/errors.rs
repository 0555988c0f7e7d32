//! The command line's errors as Python exceptions, carrying the command line's message.

use forcechain_analysis::AnalysisError;
use forcechain_run::error::RunError;
use pyo3::exceptions::{PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyValueError};
use pyo3::PyErr;

pyo3::create_exception!(
    forcechain,
    UnstableError,
    pyo3::exceptions::PyRuntimeError,
    "A run blew up numerically (NaN, an overlap beyond 10 % of a radius); the message names the \
     grain, the step and the likely cause, and the last good checkpoint is kept."
);

/// Bad input (a configuration, a CSV, a checkpoint, an option) → ValueError; a file that
/// cannot be read → FileNotFoundError / OSError; writing → OSError; an unstable run →
/// UnstableError; an interrupted run → KeyboardInterrupt. The text is the command line's.
pub fn cli(e: RunError) -> PyErr {
    let msg = e.to_string();
    match &e {
        RunError::Read { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(msg)
        }
        RunError::Read { .. } | RunError::Write { .. } => PyOSError::new_err(msg),
        RunError::Unstable(_) => UnstableError::new_err(msg),
        RunError::Interrupted(_) => PyKeyboardInterrupt::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

/// An analysis error: a file that cannot be read or written → FileNotFoundError / OSError,
/// anything else (a bad CSV line, a bad run.json) → ValueError, with the analysis' message.
pub fn analysis(e: AnalysisError) -> PyErr {
    let msg = e.to_string();
    match &e {
        AnalysisError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
            PyFileNotFoundError::new_err(msg)
        }
        AnalysisError::Io { .. } | AnalysisError::Write { .. } => PyOSError::new_err(msg),
        _ => PyValueError::new_err(msg),
    }
}

/// A bad keyword argument, worded as the command line words a bad flag (`--key: key ...`).
pub fn bad_argument(key: &str, message: String) -> PyErr {
    cli(RunError::Invalid {
        path: format!("--{}", key.replace('_', "-")).into(),
        key: key.to_string(),
        message,
    })
}
