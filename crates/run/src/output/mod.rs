//! Writers of a run's outputs: CSV frames, VTK PolyData, the walls' record, traces.

pub mod cell;
pub mod csv;
pub mod drivers;
pub mod frames;
pub mod vtp;

use crate::error::RunError;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

/// Opens a record appended as a run goes (drivers.csv, cell.csv): new and empty, or, resuming,
/// cut back to `resume_at` bytes (the checkpoint's length) and positioned at its end.
pub(crate) fn open_appended(path: &Path, resume_at: Option<u64>) -> Result<File, RunError> {
    use std::io::Seek;
    let fail = |e| RunError::write(path, e);
    let mut f = std::fs::OpenOptions::new()
        .create(true)
        .write(true)
        .truncate(resume_at.is_none())
        .open(path)
        .map_err(fail)?;
    if let Some(len) = resume_at {
        f.set_len(len).map_err(fail)?;
        f.seek(std::io::SeekFrom::End(0)).map_err(fail)?;
    }
    Ok(f)
}

/// Writes `path` whole or not at all: into `path.tmp`, synced, then renamed over `path`
/// (the temporary file is removed if any write fails), as the checkpoint is written.
/// The finished run's files and the frames store's shortened index are written so.
pub(crate) fn write_file(
    path: &Path,
    f: impl FnOnce(&mut BufWriter<File>) -> std::io::Result<()>,
) -> Result<(), RunError> {
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(".tmp");
    let tmp = PathBuf::from(tmp);
    let written = (|| {
        let mut w = BufWriter::new(File::create(&tmp)?);
        f(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()
    })();
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(RunError::write(path, e));
    }
    std::fs::rename(&tmp, path).map_err(|e| RunError::write(path, e))
}
