//! Checkpoints: the whole state of a run, written atomically.
//!
//! Layout (little-endian): magic `FCCKPT\0\0` (8 bytes), format version (u32),
//! configuration fingerprint (u32), payload length (u64), CRC-32 of the payload
//! (u32), then the payload (postcard encoding of [`Payload`]). The file is
//! written to `checkpoint.bin.tmp`, synced, then renamed over
//! `checkpoint.bin`, so a kill at any instant leaves either the old or the new
//! checkpoint, never a torn one. A file with another magic, version, length,
//! checksum or fingerprint is refused with a message, never half-read.

use crate::error::CliError;
use forcechain_core::stop::StaticTracker;
use forcechain_core::WorldState;
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"FCCKPT\0\0";
/// Format version written and accepted.
pub const VERSION: u32 = 3;
const HEADER: usize = 8 + 4 + 4 + 8 + 4;

/// What a checkpoint holds.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Payload<H> {
    /// Tangential law name (the history type depends on it).
    pub law: String,
    /// The world.
    pub world: WorldState<H>,
    /// Stop-rule tracker.
    pub tracker: StaticTracker,
    /// Wall time spent so far over all sessions (s).
    pub wall_time_s: f64,
    /// Bytes of trace_contacts.csv and trace_grains.csv covered by this state.
    pub trace_bytes: (u64, u64),
    /// The run had finished when this was written.
    pub finished: bool,
    /// Why it finished ("static", "max_time"), if it did.
    pub stop_reason: Option<String>,
}

/// The checkpoint file of a run directory.
pub fn path(dir: &Path) -> PathBuf {
    dir.join("checkpoint.bin")
}

/// Writes `payload` atomically into `dir`.
pub fn write<H: Serialize>(
    dir: &Path,
    fingerprint: u32,
    payload: &Payload<H>,
) -> Result<(), CliError> {
    let body =
        postcard::to_stdvec(payload).map_err(|e| CliError::write(dir, std::io::Error::other(e)))?;
    let mut bytes = Vec::with_capacity(HEADER + body.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    bytes.extend_from_slice(&fingerprint.to_le_bytes());
    bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(&body).to_le_bytes());
    bytes.extend_from_slice(&body);
    let tmp = dir.join("checkpoint.bin.tmp");
    let fin = path(dir);
    let mut f = std::fs::File::create(&tmp).map_err(|e| CliError::write(&tmp, e))?;
    f.write_all(&bytes).map_err(|e| CliError::write(&tmp, e))?;
    f.sync_all().map_err(|e| CliError::write(&tmp, e))?;
    drop(f);
    std::fs::rename(&tmp, &fin).map_err(|e| CliError::write(&fin, e))?;
    sync_dir(dir).map_err(|e| CliError::write(dir, e))
}

/// Flushes the directory entry of a rename to disk, so that a power cut after `write`
/// returns cannot bring back the previous checkpoint (POSIX: fsync of the directory).
#[cfg(unix)]
fn sync_dir(dir: &Path) -> std::io::Result<()> {
    std::fs::File::open(dir)?.sync_all()
}

/// Directories cannot be opened as files here; the rename is left to the file system.
#[cfg(not(unix))]
fn sync_dir(_dir: &Path) -> std::io::Result<()> {
    Ok(())
}

/// The format version of the checkpoint in `dir`, if it is a forcechain checkpoint.
pub fn version(dir: &Path) -> Option<u32> {
    let bytes = std::fs::read(path(dir)).ok()?;
    (bytes.len() >= 12 && &bytes[..8] == MAGIC)
        .then(|| u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]))
}

/// Reads the checkpoint of `dir`, checking magic, version, checksum and fingerprint.
pub fn read<H: DeserializeOwned>(dir: &Path, fingerprint: u32) -> Result<Payload<H>, CliError> {
    let p = path(dir);
    let refuse = |message: String| CliError::Checkpoint {
        path: p.clone(),
        message,
    };
    let bytes = std::fs::read(&p).map_err(|e| {
        refuse(format!(
            "cannot read the checkpoint ({e}); start the run without --resume"
        ))
    })?;
    if bytes.len() < HEADER || &bytes[..8] != MAGIC {
        return Err(refuse("not a forcechain checkpoint".into()));
    }
    let u32_at = |k: usize| u32::from_le_bytes(bytes[k..k + 4].try_into().unwrap_or([0; 4]));
    let version = u32_at(8);
    if version != VERSION {
        return Err(refuse(format!(
            "checkpoint format version {version}, this forcechain reads version {VERSION}"
        )));
    }
    if u32_at(12) != fingerprint {
        return Err(refuse(
            "the checkpoint belongs to a different configuration; resume with the configuration it was started with".into(),
        ));
    }
    let len = u64::from_le_bytes(bytes[16..24].try_into().unwrap_or([0; 8])) as usize;
    let body = &bytes[HEADER..];
    if body.len() != len {
        return Err(refuse(format!(
            "truncated or damaged: {} payload bytes, header says {len}",
            body.len()
        )));
    }
    if crc32fast::hash(body) != u32_at(24) {
        return Err(refuse("damaged: checksum mismatch".into()));
    }
    postcard::from_bytes(body).map_err(|e| refuse(format!("damaged: {e}")))
}
