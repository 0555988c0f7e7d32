//! Errors of the analysis crate.

use std::path::PathBuf;

/// Everything that can go wrong while reading a run directory, analysing it or writing outputs.
///
/// Input errors name the file, the (1-based) line and the column, so that a user can find the bad
/// value; the analysis itself never panics on bad input.
#[derive(Debug, thiserror::Error)]
pub enum AnalysisError {
    /// A file could not be opened or read.
    #[error("{}: cannot read: {source}", file.display())]
    Io {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A file or directory could not be written.
    #[error("{}: cannot write: {source}", file.display())]
    Write {
        /// The file.
        file: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A CSV header lacks a required column.
    #[error("{}:{line}: missing column `{column}` in the header (expected columns: {expected})", file.display())]
    MissingColumn {
        /// The file.
        file: PathBuf,
        /// The header's line (1-based).
        line: u64,
        /// The required column.
        column: String,
        /// The columns the reader expects, in words.
        expected: String,
    },
    /// A CSV header names a column the reader does not know.
    #[error("{}:{line}: unknown column `{column}` in the header (expected columns: {expected})", file.display())]
    UnknownColumn {
        /// The file.
        file: PathBuf,
        /// The header's line (1-based).
        line: u64,
        /// The unknown column.
        column: String,
        /// The columns the reader expects, in words.
        expected: String,
    },
    /// A CSV header names a column twice.
    #[error("{}:{line}: column `{column}` appears twice in the header", file.display())]
    DuplicateColumn {
        /// The file.
        file: PathBuf,
        /// The header's line (1-based).
        line: u64,
        /// The repeated column.
        column: String,
    },
    /// A value could not be parsed or is out of range.
    #[error("{}:{line}: column `{column}`: {message}", file.display())]
    Parse {
        /// The file.
        file: PathBuf,
        /// The line (1-based).
        line: u64,
        /// The column's name.
        column: String,
        /// What is wrong.
        message: String,
    },
    /// A CSV record is malformed (e.g. unterminated quote, invalid UTF-8).
    #[error("{}:{line}: malformed CSV record: {message}", file.display())]
    Csv {
        /// The file.
        file: PathBuf,
        /// The line (1-based), 0 when unknown.
        line: u64,
        /// What the CSV reader reported.
        message: String,
    },
    /// run.json is not valid JSON or lacks a required key.
    #[error("{}: {message}", file.display())]
    Json {
        /// The file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The frame is inconsistent (e.g. a contact names a grain that does not exist).
    #[error("invalid frame: {0}")]
    Invalid(String),
    /// A figure could not be drawn.
    #[error("{}: cannot draw figure: {message}", file.display())]
    Figure {
        /// The figure file.
        file: PathBuf,
        /// What the plotting library reported.
        message: String,
    },
}
