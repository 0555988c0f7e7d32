//! cell.csv: a bi-periodic cell over time, one row per record (every
//! `output.record_every` steps, default `time.check_every`, the start and the end):
//! `t,width,height,shift,phi,sxx,syy,sxy,z,ke`: the cell's size (m), the Lees–Edwards
//! shift of its upper image in x (m; 0 without shear), the area fraction of the
//! discs Σ π R²/(W H), the stress tensor (N/m, compression positive: the contact
//! virial plus the kinetic part, [`forcechain_core::cell`]), the mean coordination
//! z = 2 C/N (C grain–grain contacts in force, N grains) and the kinetic energy (J).
//! Appended as the run goes; a resumed run cuts it back to the checkpoint's length
//! first, so it ends with the bytes of an uninterrupted run.

use crate::error::RunError;
use forcechain_analysis::number::Shortest;
use forcechain_core::contact::tangential::TangentialLaw;
use forcechain_core::World;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

/// Header of cell.csv.
pub const CELL_HEADER: &str = "t,width,height,shift,phi,sxx,syy,sxy,z,ke";

/// The open cell.csv of a run.
pub struct CellLog {
    file: BufWriter<File>,
    path: PathBuf,
}

impl CellLog {
    /// Opens DIR/cell.csv: new (header and the first row from `w`), or, resuming, cut
    /// back to `resume_at` bytes.
    pub fn start<L: TangentialLaw>(
        dir: &Path,
        resume_at: Option<u64>,
        w: &World<L>,
    ) -> Result<CellLog, RunError> {
        let path = dir.join("cell.csv");
        let fail = |e| RunError::write(&path, e);
        let f = super::open_appended(&path, resume_at)?;
        let mut log = CellLog {
            file: BufWriter::new(f),
            path: path.clone(),
        };
        if resume_at.is_none() {
            writeln!(log.file, "{CELL_HEADER}").map_err(fail)?;
            log.record(w)?;
        }
        Ok(log)
    }

    /// One row: the cell at the world's time.
    pub fn record<L: TangentialLaw>(&mut self, w: &World<L>) -> Result<(), RunError> {
        let row = CellRow::of(w);
        writeln!(
            self.file,
            "{},{},{},{},{},{},{},{},{},{}",
            Shortest(w.time()),
            Shortest(row.width),
            Shortest(row.height),
            Shortest(row.shift),
            Shortest(row.phi),
            Shortest(row.stress.sxx),
            Shortest(row.stress.syy),
            Shortest(row.stress.sxy),
            Shortest(row.z),
            Shortest(row.ke)
        )
        .map_err(|e| RunError::write(&self.path, e))
    }

    /// Flushes and returns the file's length (for the checkpoint).
    pub fn flush(&mut self) -> Result<u64, RunError> {
        let fail = |e| RunError::write(&self.path, e);
        self.file.flush().map_err(fail)?;
        self.file.get_mut().sync_data().map_err(fail)?;
        self.file.get_mut().stream_position().map_err(fail)
    }
}

/// What one row of cell.csv (and run.json's `cell`) says of a world.
#[derive(Clone, Copy, Debug)]
pub struct CellRow {
    /// W (m).
    pub width: f64,
    /// H (m).
    pub height: f64,
    /// The Lees–Edwards shift (m).
    pub shift: f64,
    /// Σ π R² / (W H).
    pub phi: f64,
    /// The stress tensor (N/m).
    pub stress: forcechain_core::cell::CellStress,
    /// 2 C / N.
    pub z: f64,
    /// Kinetic energy (J).
    pub ke: f64,
}

impl CellRow {
    /// The row of `w` (a bi-periodic world; zeros in size otherwise).
    pub fn of<L: TangentialLaw>(w: &World<L>) -> CellRow {
        let (width, height) = (
            w.domain.width.unwrap_or(0.0),
            w.domain.height.unwrap_or(0.0),
        );
        let p = &w.particles;
        let area: f64 = p.radius.iter().map(|r| std::f64::consts::PI * r * r).sum();
        let contacts = w.pairs.active_count();
        CellRow {
            width,
            height,
            shift: w.domain.motion.shift,
            phi: area / (width * height),
            stress: w.cell_stress(),
            z: 2.0 * contacts as f64 / p.len().max(1) as f64,
            ke: p.kinetic_energy(),
        }
    }
}
