//! Errors of a run, its configuration and its files (shared by the command line, the
//! paper study and Python), each with the exit code the command line gives it.

use std::path::PathBuf;

/// Exit code for bad input: a configuration, a file or an argument.
pub const EXIT_BAD_INPUT: i32 = 2;
/// Exit code for a run that failed while running (I/O during a run).
pub const EXIT_RUNTIME: i32 = 1;
/// Exit code for a numerically unstable run (NaN, runaway overlap).
pub const EXIT_UNSTABLE: i32 = 3;
/// Exit code for a run stopped by SIGINT or SIGTERM after writing its checkpoint.
pub const EXIT_INTERRUPTED: i32 = 130;

/// What went wrong, with the file and key that caused it.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// A file could not be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// A configuration file is not valid TOML or has an unknown key or wrong type.
    #[error("{path}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// The parser's message, with line and column.
        message: String,
    },
    /// A key has a value out of its range.
    #[error("{path}: key `{key}`: {message}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Dotted key path, e.g. `material.poisson_ratio`.
        key: String,
        /// What was expected and what was found.
        message: String,
    },
    /// A data file (CSV) has a bad line.
    #[error("{path}:{line}: {message}")]
    Data {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What was expected and what was found.
        message: String,
    },
    /// A run directory holds a checkpoint that cannot be used.
    #[error("{path}: {message}")]
    Checkpoint {
        /// The checkpoint file.
        path: PathBuf,
        /// Why it was refused.
        message: String,
    },
    /// Writing an output failed.
    #[error("{path}: cannot write: {source}")]
    Write {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The run blew up numerically; the last good checkpoint is kept.
    #[error("{0}")]
    Unstable(String),
    /// SIGINT or SIGTERM: the checkpoint is written, the run can resume.
    #[error("{0}")]
    Interrupted(String),
    /// The analysis failed.
    #[error("{0}")]
    Analysis(String),
    /// Options that do not go together, or an external program the options name
    /// that cannot be run.
    #[error("{0}")]
    Usage(String),
    /// Another process is writing the same run directory.
    #[error("{dir}: another forcechain process{} is writing this directory; wait for it to finish, or stop it (it checkpoints on SIGTERM)", .pid.map(|p| format!(" (PID {p})")).unwrap_or_default())]
    Busy {
        /// The run directory.
        dir: PathBuf,
        /// The holder's process id, as it wrote it in the lock file.
        pid: Option<u32>,
    },
}

impl RunError {
    /// The process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self {
            RunError::Write { .. } => EXIT_RUNTIME,
            RunError::Unstable(_) => EXIT_UNSTABLE,
            RunError::Interrupted(_) => EXIT_INTERRUPTED,
            _ => EXIT_BAD_INPUT,
        }
    }

    /// A table reader's error ([`forcechain_analysis::table`]): a file that cannot be read
    /// stays a `Read` error (FileNotFoundError in Python), any other is bad input (exit 2)
    /// with the reader's message (file, line, column, what was expected).
    pub fn from_table(e: forcechain_analysis::AnalysisError) -> Self {
        match e {
            forcechain_analysis::AnalysisError::Io { file, source } => {
                RunError::Read { path: file, source }
            }
            e => RunError::Analysis(e.to_string()),
        }
    }

    /// A `RunError::Write` for `path`.
    pub fn write(path: &std::path::Path, source: std::io::Error) -> Self {
        RunError::Write {
            path: path.to_path_buf(),
            source,
        }
    }
}
