//! Tables read by the names in their header: the one reader (on the `csv` crate) of every
//! table forcechain reads — grains.csv and contacts.csv of a run directory (the analysis, the
//! LAMMPS export), the configuration's `[grains] file`, the sections of a LAMMPS dump and
//! Python's `read_csv`.
//!
//! - The header names the columns; their order is free and names match without regard to
//!   ASCII case. A reader states its [`Columns`]: those it needs, those it reads when present,
//!   those it accepts unread, and whether any other name is accepted or is an error.
//! - A record has exactly as many fields as the header; blank lines and, in CSV, lines
//!   starting with `#` are skipped; fields are trimmed.
//! - Every error names the file, the 1-based line and the column, and says what was
//!   expected ([`AnalysisError`]); nothing here panics on bad input.

use std::io::Cursor;
use std::path::{Path, PathBuf};

use crate::AnalysisError;

/// What a reader expects of a table's header.
#[derive(Debug, Clone, Copy)]
pub struct Columns {
    /// Columns that must be present.
    pub required: &'static [&'static str],
    /// Columns read when present.
    pub optional: &'static [&'static str],
    /// Columns accepted and not read (e.g. `id` and `mass` of a grains.csv given as a
    /// configuration's grains).
    pub unused: &'static [&'static str],
    /// Whether a column named in none of the lists above is accepted (and not read) or is an
    /// error naming it.
    pub others_allowed: bool,
}

impl Columns {
    /// Any header: every column is accepted, none is required (read them by position).
    pub const ANY: Columns = Columns {
        required: &[],
        optional: &[],
        unused: &[],
        others_allowed: true,
    };

    fn known(&self) -> impl Iterator<Item = &'static str> {
        self.required
            .iter()
            .chain(self.optional)
            .chain(self.unused)
            .copied()
    }

    /// The expected header in words, for error messages.
    pub fn describe(&self) -> String {
        let list = |names: &[&str]| names.join(", ");
        let mut s = format!("required {}", list(self.required));
        if !self.optional.is_empty() {
            s += &format!("; optional {}", list(self.optional));
        }
        if !self.unused.is_empty() {
            s += &format!("; accepted and not read {}", list(self.unused));
        }
        if self.others_allowed {
            s += "; other columns are ignored";
        }
        s
    }
}

/// How the fields of a line are separated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Separator {
    /// Commas, as in CSV (quotes allowed, `#` starts a comment line).
    Comma,
    /// Runs of blanks, as in the sections of a LAMMPS dump.
    Whitespace,
}

/// A table open for reading, its header checked against the reader's [`Columns`].
pub struct Table {
    reader: csv::Reader<Cursor<Vec<u8>>>,
    layout: Layout,
    lines: LineCounter,
}

/// Where a table's columns are.
struct Layout {
    file: PathBuf,
    header: Vec<String>,
    /// Position in the record of each of `columns.required` then `columns.optional`.
    positions: Vec<Option<usize>>,
    columns: Columns,
}

impl Table {
    /// Opens the CSV file `path` and checks its header.
    pub fn open(path: &Path, columns: Columns) -> Result<Self, AnalysisError> {
        let bytes = std::fs::read(path).map_err(|source| AnalysisError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        Table::new(path, bytes, Separator::Comma, 1, columns)
    }

    /// A table from `text` (its first line the header) that stands at line `first_line` of
    /// `path`; blank-separated text is first folded to one blank between fields.
    pub fn from_text(
        path: &Path,
        text: &str,
        separator: Separator,
        first_line: u64,
        columns: Columns,
    ) -> Result<Self, AnalysisError> {
        let bytes = match separator {
            Separator::Comma => text.as_bytes().to_vec(),
            Separator::Whitespace => {
                let mut s = String::with_capacity(text.len());
                for line in text.lines() {
                    for (k, field) in line.split_whitespace().enumerate() {
                        if k > 0 {
                            s.push(' ');
                        }
                        s.push_str(field);
                    }
                    s.push('\n');
                }
                s.into_bytes()
            }
        };
        Table::new(path, bytes, separator, first_line, columns)
    }

    fn new(
        path: &Path,
        bytes: Vec<u8>,
        separator: Separator,
        first_line: u64,
        columns: Columns,
    ) -> Result<Self, AnalysisError> {
        let mut builder = csv::ReaderBuilder::new();
        builder.flexible(true).trim(csv::Trim::All);
        let comment = match separator {
            Separator::Comma => Some(b'#'),
            Separator::Whitespace => None,
        };
        builder.comment(comment);
        if separator == Separator::Whitespace {
            builder.delimiter(b' ').quoting(false);
        }
        let mut reader = builder.from_reader(Cursor::new(bytes));
        let mut lines = LineCounter {
            byte: 0,
            line: first_line,
            comment,
        };
        let header = match reader.headers() {
            Ok(h) => h.clone(),
            Err(e) => return Err(lines.csv_error(path, reader.get_ref().get_ref(), e)),
        };
        let byte = header.position().map_or(0, |p| p.byte());
        let line = lines.advance(reader.get_ref().get_ref(), byte);
        let header: Vec<String> = header.iter().map(str::to_string).collect();
        let positions = check_header(path, line, &header, &columns)?;
        Ok(Table {
            reader,
            layout: Layout {
                file: path.to_path_buf(),
                header,
                positions,
                columns,
            },
            lines,
        })
    }

    /// The header's names, in the file's order.
    pub fn header(&self) -> &[String] {
        &self.layout.header
    }

    /// Calls `row` for every record, in the file's order.
    pub fn for_each(
        &mut self,
        mut row: impl FnMut(&Row<'_>) -> Result<(), AnalysisError>,
    ) -> Result<(), AnalysisError> {
        let layout = &self.layout;
        let mut rec = csv::StringRecord::new();
        loop {
            let more = self.reader.read_record(&mut rec);
            let bytes = self.reader.get_ref().get_ref();
            match more {
                Ok(false) => return Ok(()),
                Ok(true) => {}
                Err(e) => return Err(self.lines.csv_error(&layout.file, bytes, e)),
            }
            let line = self
                .lines
                .advance(bytes, rec.position().map_or(0, |p| p.byte()));
            if rec.iter().all(str::is_empty) {
                continue;
            }
            if rec.len() != layout.header.len() {
                return Err(layout.field_count_error(line, rec.len()));
            }
            row(&Row {
                layout,
                line,
                record: &rec,
            })?;
        }
    }
}

/// Line numbers of the records. (The `csv` crate's own line count misses blank lines,
/// comment lines and CRLF line ends; its byte offsets are right, but point at the skipped
/// lines before a record.)
struct LineCounter {
    /// Bytes counted so far, and the line at that byte.
    byte: usize,
    line: u64,
    comment: Option<u8>,
}

impl LineCounter {
    /// The line of the record that starts at or after `byte` (past blank and comment lines);
    /// records come in file order, so the file is scanned once.
    fn advance(&mut self, bytes: &[u8], byte: u64) -> u64 {
        let mut b = (byte as usize).clamp(self.byte, bytes.len());
        loop {
            while b < bytes.len() && (bytes[b] == b'\n' || bytes[b] == b'\r') {
                b += 1;
            }
            match self.comment {
                Some(c) if bytes.get(b) == Some(&c) => {
                    while b < bytes.len() && bytes[b] != b'\n' {
                        b += 1;
                    }
                }
                _ => break,
            }
        }
        let newlines = bytes[self.byte..b].iter().filter(|&&c| c == b'\n').count();
        self.line += newlines as u64;
        self.byte = b;
        self.line
    }

    /// A malformed record (an unterminated quote, invalid UTF-8), at its line.
    fn csv_error(&mut self, path: &Path, bytes: &[u8], e: csv::Error) -> AnalysisError {
        let line = match e.position() {
            Some(p) => self.advance(bytes, p.byte()),
            None => 0,
        };
        AnalysisError::Csv {
            file: path.to_path_buf(),
            line,
            message: e.to_string(),
        }
    }
}

impl Layout {
    /// A record of `found` fields where the header names another number of columns.
    fn field_count_error(&self, line: u64, found: usize) -> AnalysisError {
        let n = self.header.len();
        let what = match self.header.get(found) {
            Some(col) if found < n => format!("no value for column `{col}`"),
            _ => "more fields than the header has columns".into(),
        };
        AnalysisError::Csv {
            file: self.file.clone(),
            line,
            message: format!(
                "expected {n} fields, one per column of the header, found {found}: {what}"
            ),
        }
    }
}

/// Checks the header against `columns` and finds the read columns' positions.
fn check_header(
    path: &Path,
    line: u64,
    header: &[String],
    columns: &Columns,
) -> Result<Vec<Option<usize>>, AnalysisError> {
    if header.iter().all(String::is_empty) {
        let expected = if columns.required.is_empty() {
            String::new()
        } else {
            format!(" ({})", columns.describe())
        };
        return Err(AnalysisError::Csv {
            file: path.to_path_buf(),
            line,
            message: format!("no header: expected a first line naming the columns{expected}"),
        });
    }
    let find = |name: &str| header.iter().position(|h| h.eq_ignore_ascii_case(name));
    let mut positions = Vec::with_capacity(columns.required.len() + columns.optional.len());
    for name in columns.required {
        let k = find(name).ok_or_else(|| AnalysisError::MissingColumn {
            file: path.to_path_buf(),
            line,
            column: (*name).into(),
            expected: columns.describe(),
        })?;
        positions.push(Some(k));
    }
    for (k, h) in header.iter().enumerate() {
        if header[..k].iter().any(|o| o.eq_ignore_ascii_case(h)) {
            return Err(AnalysisError::DuplicateColumn {
                file: path.to_path_buf(),
                line,
                column: h.clone(),
            });
        }
        if !columns.others_allowed && !columns.known().any(|n| n.eq_ignore_ascii_case(h)) {
            return Err(AnalysisError::UnknownColumn {
                file: path.to_path_buf(),
                line,
                column: h.clone(),
                expected: columns.describe(),
            });
        }
    }
    positions.extend(columns.optional.iter().map(|name| find(name)));
    Ok(positions)
}

/// One record of a [`Table`], its fields read by column name (or by position).
pub struct Row<'a> {
    layout: &'a Layout,
    line: u64,
    record: &'a csv::StringRecord,
}

impl Row<'_> {
    /// The record's line in the file (1-based).
    pub fn line(&self) -> u64 {
        self.line
    }

    /// The field of column `name` (one of the reader's required or optional columns), `None`
    /// when the header lacks that optional column.
    pub fn get(&self, name: &str) -> Option<&str> {
        let c = &self.layout.columns;
        let k = c
            .required
            .iter()
            .chain(c.optional)
            .position(|n| *n == name)?;
        self.layout.positions[k].and_then(|p| self.record.get(p))
    }

    /// The field at position `k` of the record (the header's `k`-th column).
    pub fn at(&self, k: usize) -> Option<&str> {
        self.record.get(k)
    }

    /// An error at this record's line, in column `column`.
    pub fn err(&self, column: &str, message: String) -> AnalysisError {
        AnalysisError::Parse {
            file: self.layout.file.clone(),
            line: self.line,
            column: column.into(),
            message,
        }
    }

    /// An error at this record's line, in the column at position `k`.
    pub fn err_at(&self, k: usize, message: String) -> AnalysisError {
        let name = self.layout.header.get(k).map_or("?", String::as_str);
        self.err(name, message)
    }

    /// The field of column `name`, parsed by `parse` (whose error says what was expected).
    pub fn parse<T>(
        &self,
        name: &str,
        parse: impl FnOnce(&str) -> Result<T, String>,
    ) -> Result<T, AnalysisError> {
        let s = self
            .get(name)
            .ok_or_else(|| self.err(name, "no such column in the header".into()))?;
        parse(s).map_err(|m| self.err(name, m))
    }

    /// The field at position `k`, parsed by `parse` (for tables read by position).
    pub fn parse_at<T>(
        &self,
        k: usize,
        parse: impl FnOnce(&str) -> Result<T, String>,
    ) -> Result<T, AnalysisError> {
        parse(self.at(k).unwrap_or("")).map_err(|m| self.err_at(k, m))
    }

    /// Like [`Row::parse`], or `default` when the header lacks the optional column `name`.
    pub fn parse_or<T>(
        &self,
        name: &str,
        default: T,
        parse: impl FnOnce(&str) -> Result<T, String>,
    ) -> Result<T, AnalysisError> {
        match self.get(name) {
            Some(s) => parse(s).map_err(|m| self.err(name, m)),
            None => Ok(default),
        }
    }

    /// The finite number in column `name`.
    pub fn f64(&self, name: &str) -> Result<f64, AnalysisError> {
        self.parse(name, finite)
    }

    /// The integer in column `name`.
    pub fn int(&self, name: &str) -> Result<i64, AnalysisError> {
        self.parse(name, integer)
    }

    /// The 0/1/true/false in column `name`.
    pub fn bool(&self, name: &str) -> Result<bool, AnalysisError> {
        self.parse(name, boolean)
    }
}

/// A finite number (Rust's correctly rounded parser: the shortest round-trip text of the
/// writers gives back the same bits).
pub fn finite(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(format!("expected a finite number, found `{s}`")),
        Err(_) => Err(format!("expected a number, found `{s}`")),
    }
}

/// Any number, NaN and ±inf included (`NaN`, `inf`, as the writers spell them).
pub fn number(s: &str) -> Result<f64, String> {
    s.parse::<f64>()
        .map_err(|_| format!("expected a number, found `{s}`"))
}

/// An integer.
pub fn integer(s: &str) -> Result<i64, String> {
    s.parse::<i64>()
        .map_err(|_| format!("expected an integer, found `{s}`"))
}

/// 0, 1, false or true (any case).
pub fn boolean(s: &str) -> Result<bool, String> {
    match s.to_ascii_lowercase().as_str() {
        "0" | "false" => Ok(false),
        "1" | "true" => Ok(true),
        _ => Err(format!("expected 0, 1, false or true, found `{s}`")),
    }
}
