//! One writer per run directory: an exclusive advisory lock (`flock`, through fs4) on
//! DIR/.lock, held for the whole life of a run. The file holds the holder's PID, for the
//! message a second writer gets. The kernel releases the lock when its holder exits, however
//! it exits (a kill, a Slurm preemption), so a later or requeued run takes the directory over
//! without any cleanup; a stale PID in the file means nothing while no process holds the lock.

use crate::error::RunError;
use fs4::{FileExt, TryLockError};
use std::fs::{File, OpenOptions};
use std::io::{Read, Seek, SeekFrom, Write};
use std::path::Path;

/// The lock of a run directory, released when dropped.
#[derive(Debug)]
pub struct DirLock {
    file: File,
}

/// The lock file of a run directory.
pub const LOCK_FILE: &str = ".lock";

impl DirLock {
    /// Takes the lock of `dir` (creating both), or fails with [`RunError::Busy`] naming the
    /// holder's PID if another process holds it.
    pub fn acquire(dir: &Path) -> Result<DirLock, RunError> {
        std::fs::create_dir_all(dir).map_err(|e| RunError::write(dir, e))?;
        let p = dir.join(LOCK_FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&p)
            .map_err(|e| RunError::write(&p, e))?;
        match FileExt::try_lock(&file) {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => return Err(busy(dir, &mut file)),
            Err(TryLockError::Error(e)) => return Err(RunError::write(&p, e)),
        }
        let pid = std::process::id().to_string();
        file.set_len(0)
            .and_then(|_| file.seek(SeekFrom::Start(0)))
            .and_then(|_| file.write_all(pid.as_bytes()))
            .and_then(|_| file.flush())
            .map_err(|e| RunError::write(&p, e))?;
        Ok(DirLock { file })
    }
}

impl Drop for DirLock {
    fn drop(&mut self) {
        let _ = FileExt::unlock(&self.file);
    }
}

fn busy(dir: &Path, file: &mut File) -> RunError {
    let mut s = String::new();
    let _ = file.read_to_string(&mut s);
    RunError::Busy {
        dir: dir.to_path_buf(),
        pid: s.trim().parse().ok(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A second lock of the same directory fails naming this process, and succeeds once
    /// the first is dropped.
    #[test]
    fn a_directory_has_one_writer_at_a_time() {
        let dir = tempfile::tempdir().unwrap();
        let first = DirLock::acquire(dir.path()).unwrap();
        match DirLock::acquire(dir.path()) {
            Err(RunError::Busy { pid, .. }) => assert_eq!(pid, Some(std::process::id())),
            other => panic!("expected Busy, got {other:?}"),
        }
        drop(first);
        DirLock::acquire(dir.path()).unwrap();
    }
}
