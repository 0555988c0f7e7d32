//! Reading a run directory: grains.csv, contacts.csv and run.json.

use std::path::{Path, PathBuf};

use crate::frame::{Contact, Frame, Grain};
use crate::AnalysisError;

/// Reads RUN_DIR/grains.csv, RUN_DIR/contacts.csv and RUN_DIR/run.json into a [`Frame`].
///
/// - grains.csv: header `id,x,y,vx,vy,omega,radius,mass`, id = row index.
/// - contacts.csv: header `i,j,fn,ft,nx,ny,cx,cy,overlap,sliding`; j = −1 is the floor wall;
///   sliding is 0/1 or true/false. Extra columns are ignored; column order is free.
/// - run.json: the periodic width is `config.domain.width`, else a top-level `domain_width_m`;
///   `config.domain.gravity` (a number or a vector) is recorded when present.
///
/// Errors name the file, the line and the column; nothing here panics on bad input.
pub fn read_run_dir(dir: &Path) -> Result<Frame, AnalysisError> {
    let (width, gravity) = read_run_json(&dir.join("run.json"))?;
    let grains = read_grains(&dir.join("grains.csv"))?;
    let contacts = read_contacts(&dir.join("contacts.csv"), grains.len())?;
    let frame = Frame {
        grains,
        contacts,
        width,
        gravity_m_s2: gravity,
    };
    frame.validate()?;
    Ok(frame)
}

fn read_run_json(path: &Path) -> Result<(f64, Option<f64>), AnalysisError> {
    let text = std::fs::read_to_string(path).map_err(|source| AnalysisError::Io {
        file: path.to_path_buf(),
        source,
    })?;
    let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| AnalysisError::Json {
        file: path.to_path_buf(),
        message: format!("line {}, column {}: {e}", e.line(), e.column()),
    })?;
    let domain = v.get("config").and_then(|c| c.get("domain"));
    let width = domain
        .and_then(|d| d.get("width"))
        .or_else(|| v.get("domain_width_m"))
        .ok_or_else(|| AnalysisError::Json {
            file: path.to_path_buf(),
            message: "no domain width: expected `config.domain.width` or `domain_width_m` (m)"
                .into(),
        })?;
    let width = width
        .as_f64()
        .filter(|w| w.is_finite() && *w > 0.0)
        .ok_or_else(|| AnalysisError::Json {
            file: path.to_path_buf(),
            message: format!("domain width must be a positive number, found {width}"),
        })?;
    let gravity = domain.and_then(|d| d.get("gravity")).and_then(|g| match g {
        serde_json::Value::Number(n) => n.as_f64().map(f64::abs),
        serde_json::Value::Array(a) => {
            let s: Option<Vec<f64>> = a.iter().map(|x| x.as_f64()).collect();
            s.map(|s| s.iter().map(|x| x * x).sum::<f64>().sqrt())
        }
        _ => None,
    });
    Ok((width, gravity))
}

/// The friction coefficient `config.material.friction` of a run.json, if the file and the key
/// exist (it only chooses the paper's curve on a figure, so a missing or bad value is `None`).
pub fn read_friction(path: &Path) -> Option<f64> {
    let text = std::fs::read_to_string(path).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get("config")?
        .get("material")?
        .get("friction")?
        .as_f64()
        .filter(|m| m.is_finite())
}

/// A CSV table with named columns, read record by record with line numbers.
struct Table {
    file: PathBuf,
    reader: csv::Reader<std::fs::File>,
    columns: Vec<usize>,
    names: &'static [&'static str],
}

impl Table {
    fn open(path: &Path, names: &'static [&'static str]) -> Result<Self, AnalysisError> {
        let file = std::fs::File::open(path).map_err(|source| AnalysisError::Io {
            file: path.to_path_buf(),
            source,
        })?;
        let mut reader = csv::ReaderBuilder::new()
            .flexible(true)
            .trim(csv::Trim::All)
            .comment(Some(b'#'))
            .from_reader(file);
        let header = reader.headers().map_err(|e| csv_error(path, e))?.clone();
        let line = header.position().map_or(1, |p| p.line());
        let mut columns = Vec::with_capacity(names.len());
        for name in names {
            let k = header
                .iter()
                .position(|h| h.eq_ignore_ascii_case(name))
                .ok_or_else(|| AnalysisError::MissingColumn {
                    file: path.to_path_buf(),
                    line,
                    column: (*name).into(),
                })?;
            columns.push(k);
        }
        Ok(Table {
            file: path.to_path_buf(),
            reader,
            columns,
            names,
        })
    }

    /// Calls `row` with (line, fields in the order of `names`) for every record.
    fn for_each(
        &mut self,
        mut row: impl FnMut(&Row<'_>) -> Result<(), AnalysisError>,
    ) -> Result<(), AnalysisError> {
        let mut rec = csv::StringRecord::new();
        loop {
            match self.reader.read_record(&mut rec) {
                Ok(false) => return Ok(()),
                Ok(true) => {}
                Err(e) => return Err(csv_error(&self.file, e)),
            }
            let line = rec.position().map_or(0, |p| p.line());
            if rec.iter().all(|f| f.is_empty()) {
                continue;
            }
            let mut fields = Vec::with_capacity(self.columns.len());
            for (k, &col) in self.columns.iter().enumerate() {
                match rec.get(col) {
                    Some(f) => fields.push(f),
                    None => {
                        return Err(AnalysisError::Parse {
                            file: self.file.clone(),
                            line,
                            column: self.names[k].into(),
                            message: format!("missing value (record has {} fields)", rec.len()),
                        })
                    }
                }
            }
            row(&Row {
                file: &self.file,
                line,
                fields: &fields,
                names: self.names,
            })?;
        }
    }
}

struct Row<'a> {
    file: &'a Path,
    line: u64,
    fields: &'a [&'a str],
    names: &'static [&'static str],
}

impl Row<'_> {
    fn err(&self, k: usize, message: String) -> AnalysisError {
        AnalysisError::Parse {
            file: self.file.to_path_buf(),
            line: self.line,
            column: self.names[k].into(),
            message,
        }
    }

    fn f64(&self, k: usize) -> Result<f64, AnalysisError> {
        let s = self.fields[k];
        match s.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(self.err(k, format!("non-finite number `{s}`"))),
            Err(_) => Err(self.err(k, format!("not a number: `{s}`"))),
        }
    }

    fn int(&self, k: usize) -> Result<i64, AnalysisError> {
        let s = self.fields[k];
        s.parse::<i64>()
            .map_err(|_| self.err(k, format!("not an integer: `{s}`")))
    }

    fn bool(&self, k: usize) -> Result<bool, AnalysisError> {
        match self.fields[k].to_ascii_lowercase().as_str() {
            "0" | "false" => Ok(false),
            "1" | "true" => Ok(true),
            s => Err(self.err(k, format!("expected 0/1/true/false, found `{s}`"))),
        }
    }
}

fn csv_error(path: &Path, e: csv::Error) -> AnalysisError {
    let line = e.position().map_or(0, |p| p.line());
    AnalysisError::Csv {
        file: path.to_path_buf(),
        line,
        message: e.to_string(),
    }
}

const GRAIN_COLS: &[&str] = &["id", "x", "y", "vx", "vy", "omega", "radius", "mass"];
const CONTACT_COLS: &[&str] = &[
    "i", "j", "fn", "ft", "nx", "ny", "cx", "cy", "overlap", "sliding",
];

/// Reads grains.csv (see [`read_run_dir`]).
pub fn read_grains(path: &Path) -> Result<Vec<Grain>, AnalysisError> {
    let mut t = Table::open(path, GRAIN_COLS)?;
    let mut grains = Vec::new();
    t.for_each(|r| {
        let id = r.int(0)?;
        if id != grains.len() as i64 {
            return Err(r.err(
                0,
                format!("id {id} should equal the row index {}", grains.len()),
            ));
        }
        let radius = r.f64(6)?;
        if radius <= 0.0 {
            return Err(r.err(6, format!("radius {radius} must be positive")));
        }
        grains.push(Grain {
            id: grains.len(),
            x: r.f64(1)?,
            y: r.f64(2)?,
            vx: r.f64(3)?,
            vy: r.f64(4)?,
            omega: r.f64(5)?,
            radius,
            mass: r.f64(7)?,
        });
        Ok(())
    })?;
    Ok(grains)
}

/// Reads contacts.csv (see [`read_run_dir`]); indices are checked against `n_grains`.
pub fn read_contacts(path: &Path, n_grains: usize) -> Result<Vec<Contact>, AnalysisError> {
    let mut t = Table::open(path, CONTACT_COLS)?;
    let mut contacts = Vec::new();
    t.for_each(|r| {
        let i = r.int(0)?;
        if i < 0 || i as usize >= n_grains {
            return Err(r.err(0, format!("grain index {i} out of range 0..{n_grains}")));
        }
        let j = r.int(1)?;
        let j = match j {
            -1 => None,
            j if j >= 0 && (j as usize) < n_grains && j != i => Some(j as usize),
            j => {
                return Err(r.err(
                    1,
                    format!("grain index {j} out of range (−1 = wall, 0..{n_grains}, ≠ i)"),
                ))
            }
        };
        let (nx, ny) = (r.f64(4)?, r.f64(5)?);
        let l = (nx * nx + ny * ny).sqrt();
        if (l - 1.0).abs() > 1e-3 {
            return Err(r.err(4, format!("normal ({nx}, {ny}) is not a unit vector")));
        }
        contacts.push(Contact {
            i: i as usize,
            j,
            fn_: r.f64(2)?,
            ft: r.f64(3)?,
            nx: nx / l,
            ny: ny / l,
            cx: r.f64(6)?,
            cy: r.f64(7)?,
            overlap: r.f64(8)?,
            sliding: r.bool(9)?,
        });
        Ok(())
    })?;
    Ok(contacts)
}

/// Writes a frame as a run directory (grains.csv, contacts.csv, run.json with
/// `config.domain.width`): the inverse of [`read_run_dir`], used by tests and tools.
pub fn write_run_dir(frame: &Frame, dir: &Path) -> Result<(), AnalysisError> {
    use std::fmt::Write as _;
    let werr = |file: PathBuf| {
        move |source| AnalysisError::Write {
            file: file.clone(),
            source,
        }
    };
    std::fs::create_dir_all(dir).map_err(werr(dir.to_path_buf()))?;
    let mut g = String::from("id,x,y,vx,vy,omega,radius,mass\n");
    for p in &frame.grains {
        let _ = writeln!(
            g,
            "{},{:e},{:e},{:e},{:e},{:e},{:e},{:e}",
            p.id, p.x, p.y, p.vx, p.vy, p.omega, p.radius, p.mass
        );
    }
    let mut c = String::from("i,j,fn,ft,nx,ny,cx,cy,overlap,sliding\n");
    for k in &frame.contacts {
        let j = k.j.map_or(-1, |j| j as i64);
        let _ = writeln!(
            c,
            "{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{}",
            k.i, j, k.fn_, k.ft, k.nx, k.ny, k.cx, k.cy, k.overlap, k.sliding as u8
        );
    }
    let run = serde_json::json!({ "config": { "domain": { "width": frame.width } } });
    for (name, text) in [
        ("grains.csv", g),
        ("contacts.csv", c),
        (
            "run.json",
            serde_json::to_string_pretty(&run).unwrap_or_default(),
        ),
    ] {
        let p = dir.join(name);
        std::fs::write(&p, text).map_err(werr(p.clone()))?;
    }
    Ok(())
}
