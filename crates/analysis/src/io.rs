//! Reading a run directory: grains.csv, contacts.csv and run.json.

use std::path::{Path, PathBuf};

use crate::frame::{Contact, Frame, Grain};
use crate::number::Shortest;
use crate::table::{Columns, Table};
use crate::AnalysisError;

/// Reads RUN_DIR/grains.csv, RUN_DIR/contacts.csv and RUN_DIR/run.json into a [`Frame`].
///
/// - grains.csv: header `id,x,y,vx,vy,omega,radius,mass`, id = row index.
/// - contacts.csv: header `i,j,fn,ft,nx,ny,cx,cy,overlap,sliding`, optionally `mr` (the
///   rolling moment on j from i, N m; 0 when absent); j = −1 is the floor wall;
///   sliding is 0/1 or true/false. Column order is free; a missing or unknown column is an
///   error naming it (the reader is [`Table`], the one of every table forcechain reads).
/// - run.json: the periodic width is `config.domain.width`, else a top-level `domain_width_m`;
///   `config.domain.gravity` (a number or a vector) is recorded when present; with
///   `config.domain.periodic_y` true, `config.domain.height` is the period in y of a
///   bi-periodic cell, and a top-level `cell` gives its size at the end (`width`,
///   `height`), which then replace the configured ones, and its Lees–Edwards `shift`.
///
/// Errors name the file, the line and the column; nothing here panics on bad input.
pub fn read_run_dir(dir: &Path) -> Result<Frame, AnalysisError> {
    let (width, gravity, height, shift) = read_run_json(&dir.join("run.json"))?;
    let grains = read_grains(&dir.join("grains.csv"))?;
    let contacts = read_contacts(&dir.join("contacts.csv"), grains.len())?;
    let frame = Frame {
        grains,
        contacts,
        width,
        gravity_m_s2: gravity,
        height,
        shift,
    };
    frame.validate()?;
    Ok(frame)
}

/// The period in x, gravity, and a bi-periodic cell's period in y and shift of a run.json.
type RunGeometry = (f64, Option<f64>, Option<f64>, f64);

fn read_run_json(path: &Path) -> Result<RunGeometry, AnalysisError> {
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
    let height = match domain.and_then(|d| d.get("periodic_y")) {
        Some(serde_json::Value::Bool(true)) => {
            let h = domain.and_then(|d| d.get("height"));
            Some(
                h.and_then(|h| h.as_f64())
                    .filter(|h| h.is_finite() && *h > 0.0)
                    .ok_or_else(|| AnalysisError::Json {
                        file: path.to_path_buf(),
                        message: format!(
                            "a bi-periodic cell (config.domain.periodic_y) needs a positive \
                             config.domain.height, found {}",
                            h.map_or("none".to_string(), |h| h.to_string())
                        ),
                    })?,
            )
        }
        _ => None,
    };
    // a cell that deformed: its size at the end (run.json `cell`) is the pile's
    let size = |k: &str| {
        v.get("cell")
            .and_then(|c| c.get(k))
            .and_then(|x| x.as_f64())
            .filter(|x| x.is_finite() && *x > 0.0)
    };
    let shift = v
        .get("cell")
        .and_then(|c| c.get("shift"))
        .and_then(|x| x.as_f64())
        .filter(|x| x.is_finite())
        .unwrap_or(0.0);
    match (height, size("width"), size("height")) {
        (Some(_), Some(w), Some(h)) => Ok((w, gravity, Some(h), shift)),
        _ => Ok((width, gravity, height, 0.0)),
    }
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

/// The columns of grains.csv (SI): `id` is the row index. Other columns are
/// ignored: a later forcechain may add columns (the contract is extended, never
/// renamed), and a file from another tool may carry its own.
pub const GRAIN_COLUMNS: Columns = Columns {
    required: &["id", "x", "y", "vx", "vy", "omega", "radius", "mass"],
    optional: &[],
    unused: &[],
    others_allowed: true,
};

/// The columns of contacts.csv: j = −1 is the floor, sliding 0/1 (or false/true).
/// Other columns are ignored, as in [`GRAIN_COLUMNS`].
pub const CONTACT_COLUMNS: Columns = Columns {
    required: &[
        "i", "j", "fn", "ft", "nx", "ny", "cx", "cy", "overlap", "sliding",
    ],
    optional: &["mr"],
    unused: &[],
    others_allowed: true,
};

/// Reads grains.csv (see [`read_run_dir`]).
pub fn read_grains(path: &Path) -> Result<Vec<Grain>, AnalysisError> {
    let mut t = Table::open(path, GRAIN_COLUMNS)?;
    let mut grains = Vec::new();
    t.for_each(|r| {
        let id = r.int("id")?;
        if id != grains.len() as i64 {
            return Err(r.err(
                "id",
                format!("id {id} should equal the row index {}", grains.len()),
            ));
        }
        let radius = r.f64("radius")?;
        if radius <= 0.0 {
            return Err(r.err("radius", format!("radius {radius} must be positive")));
        }
        grains.push(Grain {
            id: grains.len(),
            x: r.f64("x")?,
            y: r.f64("y")?,
            vx: r.f64("vx")?,
            vy: r.f64("vy")?,
            omega: r.f64("omega")?,
            radius,
            mass: r.f64("mass")?,
        });
        Ok(())
    })?;
    Ok(grains)
}

/// Reads contacts.csv (see [`read_run_dir`]); indices are checked against `n_grains`.
pub fn read_contacts(path: &Path, n_grains: usize) -> Result<Vec<Contact>, AnalysisError> {
    let mut t = Table::open(path, CONTACT_COLUMNS)?;
    let mut contacts = Vec::new();
    t.for_each(|r| {
        let i = r.int("i")?;
        if i < 0 || i as usize >= n_grains {
            return Err(r.err("i", format!("grain index {i} out of range 0..{n_grains}")));
        }
        let j = match r.int("j")? {
            // −1 the floor, −2 − k wall k beside it
            j if j < 0 => None,
            j if (j as usize) < n_grains && j != i => Some(j as usize),
            j => {
                return Err(r.err(
                    "j",
                    format!("grain index {j} out of range (< 0 = wall, 0..{n_grains}, ≠ i)"),
                ))
            }
        };
        let (nx, ny) = (r.f64("nx")?, r.f64("ny")?);
        let l = (nx * nx + ny * ny).sqrt();
        if (l - 1.0).abs() > 1e-3 {
            return Err(r.err("nx", format!("normal ({nx}, {ny}) is not a unit vector")));
        }
        contacts.push(Contact {
            i: i as usize,
            j,
            fn_: r.f64("fn")?,
            ft: r.f64("ft")?,
            nx: nx / l,
            ny: ny / l,
            cx: r.f64("cx")?,
            cy: r.f64("cy")?,
            overlap: r.f64("overlap")?,
            sliding: r.bool("sliding")?,
            mr: r.parse_or("mr", 0.0, crate::table::finite)?,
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
    let mut g = GRAIN_COLUMNS.required.join(",") + "\n";
    for p in &frame.grains {
        let _ = writeln!(
            g,
            "{},{},{},{},{},{},{},{}",
            p.id,
            Shortest(p.x),
            Shortest(p.y),
            Shortest(p.vx),
            Shortest(p.vy),
            Shortest(p.omega),
            Shortest(p.radius),
            Shortest(p.mass)
        );
    }
    let mut c = CONTACT_COLUMNS.required.join(",") + "\n";
    for k in &frame.contacts {
        let j = k.j.map_or(-1, |j| j as i64);
        let _ = writeln!(
            c,
            "{},{},{},{},{},{},{},{},{},{}",
            k.i,
            j,
            Shortest(k.fn_),
            Shortest(k.ft),
            Shortest(k.nx),
            Shortest(k.ny),
            Shortest(k.cx),
            Shortest(k.cy),
            Shortest(k.overlap),
            k.sliding as u8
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
