//! Checkpoints: the whole state of a run, written atomically.
//!
//! Layout (little-endian): magic `FCCKPT\0\0` (8 bytes), format version (u32),
//! configuration fingerprint (u32), payload length (u64), CRC-32 of the payload
//! (u32), then the payload (postcard encoding of [`Payload`]). The file is
//! written to `checkpoint.bin.tmp`, synced, then renamed over
//! `checkpoint.bin`, so a kill at any instant leaves either the old or the new
//! checkpoint, never a torn one. A file with another magic, version, length,
//! checksum or fingerprint is refused with a message, never half-read.
//!
//! Version 4 holds the protocol runner's state ([`RunnerState`]: the phase, its
//! stop-rule tracker, the closed phases, a rain's insertion counter) where
//! version 3 held only the tracker. A version-3 checkpoint is still read: it
//! comes from a run of one undamped phase without rain, which is what a
//! runner state made from its tracker alone describes (and its fingerprint
//! matches only a configuration that uses none of the protocol keys).
//! Version 5 adds what a phase that ends at the pile's arrest needs (the
//! runner's `risen`, each closed phase's `arrest_reached`); a version-4
//! checkpoint is read with both false, which is what it describes (it was
//! written by a binary without such phases). Version 6 adds the walls beside the
//! floor (their contacts, forces and servo states); version 7 the driven discs after
//! them and each driver's torque, a version-6 checkpoint being read without discs;
//! version 8 the rolling law's histories (a version-7 checkpoint: none); version 9
//! a bi-periodic cell's size, drive state and cell.csv length (a version-8
//! checkpoint: no cell); version 10 a segment wall's second end and the outflow's
//! state (a version-9 checkpoint: lines only, no outflow).

use crate::error::RunError;
use forcechain_core::deposit::RainState;
use forcechain_core::protocol::{PhaseRecord, RunnerState};
use forcechain_core::stop::StaticTracker;
use forcechain_core::world::RollingColumns;
use forcechain_core::{Walls, WorldState};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use std::io::Write;
use std::path::{Path, PathBuf};

const MAGIC: &[u8; 8] = b"FCCKPT\0\0";
/// Format version written and accepted.
pub const VERSION: u32 = 10;
/// An older format version still read (walls without segments, no outflow).
pub const VERSION_9: u32 = 9;
/// An older format version still read (no cell).
pub const VERSION_8: u32 = 8;
/// An older format version still read (no rolling histories).
pub const VERSION_7: u32 = 7;
/// An older format version still read (walls, no discs).
pub const VERSION_6: u32 = 6;
/// An older format version still read (no walls beside the floor).
pub const VERSION_5: u32 = 5;
/// An older format version still read (phases and rain, no arrest).
pub const VERSION_4: u32 = 4;
/// The oldest format version still read (no phases, no rain).
pub const VERSION_3: u32 = 3;
const HEADER: usize = 8 + 4 + 4 + 8 + 4;

/// What a checkpoint holds.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Payload<H> {
    /// Tangential law name (the history type depends on it).
    pub law: String,
    /// The world.
    pub world: WorldState<H>,
    /// The protocol runner: phase, stop-rule tracker, closed phases, rain counter.
    pub runner: RunnerState,
    /// Wall time spent so far over all sessions (s).
    pub wall_time_s: f64,
    /// Bytes of trace_contacts.csv and trace_grains.csv covered by this state.
    pub trace_bytes: (u64, u64),
    /// The run had finished when this was written.
    pub finished: bool,
    /// Why it finished ("static", "max_time"), if it did.
    pub stop_reason: Option<String>,
    /// The walls beside the floor with their contacts' histories and forces.
    pub boundaries: Walls<H>,
    /// Bytes of drivers.csv covered by this state.
    pub drivers_bytes: u64,
    /// The rolling law's histories (empty columns without one).
    pub rolling: RollingColumns,
    /// A bi-periodic cell's state (default outside a cell).
    pub cell: CellCheckpoint,
    /// The outflow's state (default without one).
    pub outflow: crate::outflow::OutflowState,
}

/// What a checkpoint keeps of a bi-periodic cell: its size (it changes as it
/// deforms), its drive's state, and the length of cell.csv.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CellCheckpoint {
    /// W and H (m), for a bi-periodic cell.
    pub size: Option<[f64; 2]>,
    /// The drive's state, if it deforms or shears.
    pub drive: Option<forcechain_core::cell::Cell>,
    /// The Lees–Edwards shift (m).
    pub shift: f64,
    /// Bytes of cell.csv covered by this state.
    pub csv_bytes: u64,
}

/// A wall as versions 6 to 9 wrote it (a line: no segment end).
#[derive(Clone, Copy, Serialize, Deserialize)]
struct WallV9 {
    point: [f64; 2],
    normal: [f64; 2],
    material: forcechain_core::Material,
    motion: forcechain_core::WallMotion,
}

impl From<WallV9> for forcechain_core::Wall {
    fn from(w: WallV9) -> Self {
        forcechain_core::Wall {
            point: w.point,
            normal: w.normal,
            end: None,
            material: w.material,
            motion: w.motion,
        }
    }
}

/// The drivers as versions 7 to 9 wrote them (walls without segments).
#[derive(Serialize, Deserialize)]
struct WallsV9<H> {
    walls: Vec<WallV9>,
    contacts: forcechain_core::contact::table::ContactTable<H, u64>,
    force: Vec<[f64; 2]>,
    servo: Vec<[f64; 2]>,
    discs: Vec<forcechain_core::Disc>,
    disc_state: Vec<forcechain_core::discs::DiscState>,
    torque: Vec<f64>,
}

impl<H> From<WallsV9<H>> for Walls<H> {
    fn from(b: WallsV9<H>) -> Self {
        Walls {
            walls: b.walls.into_iter().map(Into::into).collect(),
            contacts: b.contacts,
            force: b.force,
            servo: b.servo,
            discs: b.discs,
            disc_state: b.disc_state,
            torque: b.torque,
        }
    }
}

/// The version-9 payload (walls without segments, no outflow).
#[derive(Serialize, Deserialize)]
struct PayloadV9<H> {
    law: String,
    world: WorldState<H>,
    runner: RunnerState,
    wall_time_s: f64,
    trace_bytes: (u64, u64),
    finished: bool,
    stop_reason: Option<String>,
    boundaries: WallsV9<H>,
    drivers_bytes: u64,
    rolling: RollingColumns,
    cell: CellCheckpoint,
}

impl<H> From<PayloadV9<H>> for Payload<H> {
    fn from(p: PayloadV9<H>) -> Self {
        Payload {
            law: p.law,
            world: p.world,
            runner: p.runner,
            wall_time_s: p.wall_time_s,
            trace_bytes: p.trace_bytes,
            finished: p.finished,
            stop_reason: p.stop_reason,
            boundaries: p.boundaries.into(),
            drivers_bytes: p.drivers_bytes,
            rolling: p.rolling,
            cell: p.cell,
            outflow: Default::default(),
        }
    }
}

/// The version-8 payload (no cell).
#[derive(Serialize, Deserialize)]
struct PayloadV8<H> {
    law: String,
    world: WorldState<H>,
    runner: RunnerState,
    wall_time_s: f64,
    trace_bytes: (u64, u64),
    finished: bool,
    stop_reason: Option<String>,
    boundaries: WallsV9<H>,
    drivers_bytes: u64,
    rolling: RollingColumns,
}

impl<H> From<PayloadV8<H>> for Payload<H> {
    fn from(p: PayloadV8<H>) -> Self {
        Payload {
            law: p.law,
            world: p.world,
            runner: p.runner,
            wall_time_s: p.wall_time_s,
            trace_bytes: p.trace_bytes,
            finished: p.finished,
            stop_reason: p.stop_reason,
            boundaries: p.boundaries.into(),
            drivers_bytes: p.drivers_bytes,
            rolling: p.rolling,
            cell: CellCheckpoint::default(),
            outflow: Default::default(),
        }
    }
}

/// The version-7 payload (no rolling histories).
#[derive(Serialize, Deserialize)]
struct PayloadV7<H> {
    law: String,
    world: WorldState<H>,
    runner: RunnerState,
    wall_time_s: f64,
    trace_bytes: (u64, u64),
    finished: bool,
    stop_reason: Option<String>,
    boundaries: WallsV9<H>,
    drivers_bytes: u64,
}

impl<H> From<PayloadV7<H>> for Payload<H> {
    fn from(p: PayloadV7<H>) -> Self {
        Payload {
            law: p.law,
            world: p.world,
            runner: p.runner,
            wall_time_s: p.wall_time_s,
            trace_bytes: p.trace_bytes,
            finished: p.finished,
            stop_reason: p.stop_reason,
            boundaries: p.boundaries.into(),
            drivers_bytes: p.drivers_bytes,
            rolling: RollingColumns::default(),
            cell: CellCheckpoint::default(),
            outflow: Default::default(),
        }
    }
}

/// The drivers as version 6 wrote them (walls only).
#[derive(Serialize, Deserialize)]
struct WallsV6<H> {
    walls: Vec<WallV9>,
    contacts: forcechain_core::contact::table::ContactTable<H, u64>,
    force: Vec<[f64; 2]>,
    servo: Vec<[f64; 2]>,
}

/// The version-6 payload (walls without discs).
#[derive(Serialize, Deserialize)]
struct PayloadV6<H> {
    law: String,
    world: WorldState<H>,
    runner: RunnerState,
    wall_time_s: f64,
    trace_bytes: (u64, u64),
    finished: bool,
    stop_reason: Option<String>,
    boundaries: WallsV6<H>,
    drivers_bytes: u64,
}

impl<H> From<PayloadV6<H>> for Payload<H> {
    fn from(p: PayloadV6<H>) -> Self {
        let b = p.boundaries;
        let n = b.walls.len();
        Payload {
            law: p.law,
            world: p.world,
            runner: p.runner,
            wall_time_s: p.wall_time_s,
            trace_bytes: p.trace_bytes,
            finished: p.finished,
            stop_reason: p.stop_reason,
            boundaries: Walls {
                walls: b.walls.into_iter().map(Into::into).collect(),
                contacts: b.contacts,
                force: b.force,
                servo: b.servo,
                discs: Vec::new(),
                disc_state: Vec::new(),
                torque: vec![0.0; n],
            },
            drivers_bytes: p.drivers_bytes,
            rolling: RollingColumns::default(),
            cell: CellCheckpoint::default(),
            outflow: Default::default(),
        }
    }
}

/// The version-5 payload (no walls beside the floor).
#[derive(Serialize, Deserialize)]
struct PayloadV5<H> {
    law: String,
    world: WorldState<H>,
    runner: RunnerState,
    wall_time_s: f64,
    trace_bytes: (u64, u64),
    finished: bool,
    stop_reason: Option<String>,
}

impl<H> From<PayloadV5<H>> for Payload<H> {
    fn from(p: PayloadV5<H>) -> Self {
        Payload {
            law: p.law,
            world: p.world,
            runner: p.runner,
            wall_time_s: p.wall_time_s,
            trace_bytes: p.trace_bytes,
            finished: p.finished,
            stop_reason: p.stop_reason,
            boundaries: Walls::default(),
            drivers_bytes: 0,
            rolling: RollingColumns::default(),
            cell: CellCheckpoint::default(),
            outflow: Default::default(),
        }
    }
}

/// A closed phase as version 4 wrote it (no `arrest_reached`).
#[derive(Serialize, Deserialize)]
struct PhaseRecordV4 {
    name: String,
    local_damping: f64,
    steps: u64,
    sim_time_s: f64,
    wall_time_s: f64,
    static_reached: bool,
}

/// The runner's state as version 4 wrote it (no `risen`).
#[derive(Serialize, Deserialize)]
struct RunnerStateV4 {
    phase: usize,
    tracker: StaticTracker,
    phase_start_step: u64,
    phase_start_wall_s: f64,
    closed: Vec<PhaseRecordV4>,
    rain: Option<RainState>,
}

/// The version-4 payload.
#[derive(Serialize, Deserialize)]
struct PayloadV4<H> {
    law: String,
    world: WorldState<H>,
    runner: RunnerStateV4,
    wall_time_s: f64,
    trace_bytes: (u64, u64),
    finished: bool,
    stop_reason: Option<String>,
}

impl<H> From<PayloadV4<H>> for Payload<H> {
    fn from(p: PayloadV4<H>) -> Self {
        let r = p.runner;
        let closed = r
            .closed
            .into_iter()
            .map(|c| PhaseRecord {
                name: c.name,
                local_damping: c.local_damping,
                steps: c.steps,
                sim_time_s: c.sim_time_s,
                wall_time_s: c.wall_time_s,
                static_reached: c.static_reached,
                arrest_reached: false,
            })
            .collect();
        Payload {
            law: p.law,
            world: p.world,
            runner: RunnerState {
                phase: r.phase,
                tracker: r.tracker,
                phase_start_step: r.phase_start_step,
                phase_start_wall_s: r.phase_start_wall_s,
                closed,
                rain: r.rain,
                risen: false,
            },
            wall_time_s: p.wall_time_s,
            trace_bytes: p.trace_bytes,
            finished: p.finished,
            stop_reason: p.stop_reason,
            boundaries: Walls::default(),
            drivers_bytes: 0,
            rolling: RollingColumns::default(),
            cell: CellCheckpoint::default(),
            outflow: Default::default(),
        }
    }
}

/// The version-3 payload (the tracker where version 4 has the runner).
#[derive(Serialize, Deserialize)]
struct PayloadV3<H> {
    law: String,
    world: WorldState<H>,
    tracker: StaticTracker,
    wall_time_s: f64,
    trace_bytes: (u64, u64),
    finished: bool,
    stop_reason: Option<String>,
}

impl<H> From<PayloadV3<H>> for Payload<H> {
    fn from(p: PayloadV3<H>) -> Self {
        Payload {
            law: p.law,
            world: p.world,
            runner: RunnerState {
                tracker: p.tracker,
                ..RunnerState::default()
            },
            wall_time_s: p.wall_time_s,
            trace_bytes: p.trace_bytes,
            finished: p.finished,
            stop_reason: p.stop_reason,
            boundaries: Walls::default(),
            drivers_bytes: 0,
            rolling: RollingColumns::default(),
            cell: CellCheckpoint::default(),
            outflow: Default::default(),
        }
    }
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
) -> Result<(), RunError> {
    let body =
        postcard::to_stdvec(payload).map_err(|e| RunError::write(dir, std::io::Error::other(e)))?;
    let mut bytes = Vec::with_capacity(HEADER + body.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&VERSION.to_le_bytes());
    bytes.extend_from_slice(&fingerprint.to_le_bytes());
    bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&crc32fast::hash(&body).to_le_bytes());
    bytes.extend_from_slice(&body);
    let tmp = dir.join("checkpoint.bin.tmp");
    let fin = path(dir);
    let mut f = std::fs::File::create(&tmp).map_err(|e| RunError::write(&tmp, e))?;
    f.write_all(&bytes).map_err(|e| RunError::write(&tmp, e))?;
    f.sync_all().map_err(|e| RunError::write(&tmp, e))?;
    drop(f);
    std::fs::rename(&tmp, &fin).map_err(|e| RunError::write(&fin, e))?;
    sync_dir(dir).map_err(|e| RunError::write(dir, e))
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
pub fn read<H: DeserializeOwned>(dir: &Path, fingerprint: u32) -> Result<Payload<H>, RunError> {
    let p = path(dir);
    let refuse = |message: String| RunError::Checkpoint {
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
    if ![
        VERSION, VERSION_9, VERSION_8, VERSION_7, VERSION_6, VERSION_5, VERSION_4, VERSION_3,
    ]
    .contains(&version)
    {
        return Err(refuse(format!(
            "checkpoint format version {version}, this forcechain reads versions {VERSION_3} to {VERSION}"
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
    let damaged = |e: postcard::Error| refuse(format!("damaged: {e}"));
    if version == VERSION_3 {
        return postcard::from_bytes::<PayloadV3<H>>(body)
            .map(Payload::from)
            .map_err(damaged);
    }
    if version == VERSION_4 {
        return postcard::from_bytes::<PayloadV4<H>>(body)
            .map(Payload::from)
            .map_err(damaged);
    }
    if version == VERSION_6 {
        return postcard::from_bytes::<PayloadV6<H>>(body)
            .map(Payload::from)
            .map_err(damaged);
    }
    if version == VERSION_9 {
        return postcard::from_bytes::<PayloadV9<H>>(body)
            .map(Payload::from)
            .map_err(damaged);
    }
    if version == VERSION_8 {
        return postcard::from_bytes::<PayloadV8<H>>(body)
            .map(Payload::from)
            .map_err(damaged);
    }
    if version == VERSION_7 {
        return postcard::from_bytes::<PayloadV7<H>>(body)
            .map(Payload::from)
            .map_err(damaged);
    }
    if version == VERSION_5 {
        return postcard::from_bytes::<PayloadV5<H>>(body)
            .map(Payload::from)
            .map_err(damaged);
    }
    postcard::from_bytes(body).map_err(damaged)
}

#[cfg(test)]
mod tests {
    use super::*;
    use forcechain_core::{GrainInit, MdHistory, Particles};

    /// Writes `payload` into `dir` as a checkpoint of format `version` (as an older
    /// binary wrote it), with configuration fingerprint `fp`.
    fn write_as(dir: &Path, version: u32, fp: u32, payload: &impl Serialize) {
        let body = postcard::to_stdvec(payload).unwrap();
        let mut bytes = MAGIC.to_vec();
        bytes.extend_from_slice(&version.to_le_bytes());
        bytes.extend_from_slice(&fp.to_le_bytes());
        bytes.extend_from_slice(&(body.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&crc32fast::hash(&body).to_le_bytes());
        bytes.extend_from_slice(&body);
        std::fs::write(path(dir), bytes).unwrap();
    }

    /// A version-3 file (as the binary before the protocol runner wrote it) reads
    /// back as a version-4 payload whose runner holds the old tracker, in the one
    /// phase; a version-4 file reads back whole.
    #[test]
    fn version_3_checkpoints_are_read_with_their_tracker() {
        let dir = tempfile::tempdir().unwrap();
        let g = GrainInit {
            x: 0.1,
            y: 0.2,
            vx: 0.0,
            vy: -1.0,
            omega: 0.0,
            radius: 1e-3,
            fixed: false,
        };
        let world = WorldState::<MdHistory> {
            particles: Particles::from_grains(&[g], 2650.0),
            pairs: Default::default(),
            walls: Default::default(),
            ref_x: vec![0.1],
            ref_y: vec![0.2],
            step: 4200,
        };
        let tracker = StaticTracker { since: Some(0.25) };
        let old = PayloadV3 {
            law: "mindlin-deresiewicz".into(),
            world: world.clone(),
            tracker,
            wall_time_s: 3.5,
            trace_bytes: (0, 0),
            finished: false,
            stop_reason: None,
        };
        write_as(dir.path(), VERSION_3, 7, &old);
        let p: Payload<MdHistory> = read(dir.path(), 7).unwrap();
        assert_eq!(p.world, world);
        assert_eq!(p.runner.tracker, tracker);
        assert_eq!(p.runner.phase, 0);
        assert!(p.runner.closed.is_empty() && p.runner.rain.is_none());
        assert_eq!(p.wall_time_s, 3.5);

        let mut new = p.clone();
        new.runner.phase = 1;
        write(dir.path(), 7, &new).unwrap();
        assert_eq!(version(dir.path()), Some(VERSION));
        let back: Payload<MdHistory> = read(dir.path(), 7).unwrap();
        assert_eq!(back.runner, new.runner);
        assert_eq!(back.world, world);
    }

    /// A version-4 file (phases and rain, before the arrest) reads back with its
    /// phases and tracker, `risen` and every `arrest_reached` false.
    #[test]
    fn version_4_checkpoints_are_read_with_their_phases() {
        let dir = tempfile::tempdir().unwrap();
        let world = WorldState::<MdHistory> {
            particles: Particles::from_grains(&[], 2650.0),
            pairs: Default::default(),
            walls: Default::default(),
            ref_x: vec![],
            ref_y: vec![],
            step: 900,
        };
        let old = PayloadV4 {
            law: "mindlin-deresiewicz".into(),
            world: world.clone(),
            runner: RunnerStateV4 {
                phase: 1,
                tracker: StaticTracker { since: Some(0.5) },
                phase_start_step: 600,
                phase_start_wall_s: 2.0,
                closed: vec![PhaseRecordV4 {
                    name: "damped".into(),
                    local_damping: 0.2,
                    steps: 600,
                    sim_time_s: 0.1,
                    wall_time_s: 2.0,
                    static_reached: true,
                }],
                rain: None,
            },
            wall_time_s: 3.0,
            trace_bytes: (0, 0),
            finished: false,
            stop_reason: None,
        };
        write_as(dir.path(), VERSION_4, 9, &old);
        let p: Payload<MdHistory> = read(dir.path(), 9).unwrap();
        assert_eq!(p.world, world);
        let r = &p.runner;
        assert_eq!((r.phase, r.phase_start_step, r.risen), (1, 600, false));
        assert_eq!(r.tracker.since, Some(0.5));
        assert_eq!(r.closed.len(), 1);
        let c = &r.closed[0];
        assert_eq!(
            (c.name.as_str(), c.steps, c.static_reached),
            ("damped", 600, true)
        );
        assert!(!c.arrest_reached);
    }

    /// A version-6 file (walls, before the bodies) reads back with its walls, their
    /// contacts and servo states, no discs and zero torques.
    #[test]
    fn version_6_checkpoints_are_read_with_their_walls() {
        let dir = tempfile::tempdir().unwrap();
        let world = WorldState::<MdHistory> {
            particles: Particles::from_grains(&[], 2650.0),
            pairs: Default::default(),
            walls: Default::default(),
            ref_x: vec![],
            ref_y: vec![],
            step: 40,
        };
        let wall = forcechain_core::Wall {
            point: [0.0, 0.1],
            normal: [0.0, -1.0],
            end: None,
            material: forcechain_core::Material::PAPER_SAND,
            motion: forcechain_core::WallMotion::Servo {
                target: 1.0,
                gain: 0.5,
                max_speed: 0.01,
            },
        };
        let mut contacts = forcechain_core::contact::table::ContactTable::default();
        contacts.merge(&[forcechain_core::walls::wall_key(0, 3)]);
        let old = PayloadV6 {
            law: "mindlin-deresiewicz".into(),
            world: world.clone(),
            runner: RunnerState::default(),
            wall_time_s: 1.0,
            trace_bytes: (0, 0),
            finished: false,
            stop_reason: None,
            boundaries: WallsV6 {
                walls: vec![WallV9 {
                    point: wall.point,
                    normal: wall.normal,
                    material: wall.material,
                    motion: wall.motion,
                }],
                contacts: contacts.clone(),
                force: vec![[0.0, 2.0]],
                servo: vec![[-1e-4, 3e-3]],
            },
            drivers_bytes: 77,
        };
        write_as(dir.path(), VERSION_6, 5, &old);
        let p: Payload<MdHistory> = read(dir.path(), 5).unwrap();
        assert_eq!(p.world, world);
        let b = &p.boundaries;
        assert_eq!(b.walls, vec![wall]);
        assert_eq!(b.contacts, contacts);
        assert_eq!(
            (b.force.clone(), b.servo.clone()),
            (vec![[0.0, 2.0]], vec![[-1e-4, 3e-3]])
        );
        assert!(b.discs.is_empty() && b.disc_state.is_empty());
        assert_eq!(b.torque, vec![0.0]);
        assert_eq!(p.drivers_bytes, 77);
    }

    /// A version-9 file (lines only, no outflow) reads back with its walls as lines
    /// (no segment end) and the outflow's default state.
    #[test]
    fn version_9_checkpoints_are_read_with_line_walls_and_no_outflow() {
        let dir = tempfile::tempdir().unwrap();
        let world = WorldState::<MdHistory> {
            particles: Particles::from_grains(&[], 2650.0),
            pairs: Default::default(),
            walls: Default::default(),
            ref_x: vec![],
            ref_y: vec![],
            step: 12,
        };
        let line = WallV9 {
            point: [0.0, 0.0],
            normal: [1.0, 0.0],
            material: forcechain_core::Material::PAPER_SAND,
            motion: forcechain_core::WallMotion::Fixed,
        };
        let old = PayloadV9 {
            law: "mindlin-deresiewicz".into(),
            world: world.clone(),
            runner: RunnerState::default(),
            wall_time_s: 2.0,
            trace_bytes: (0, 0),
            finished: false,
            stop_reason: None,
            boundaries: WallsV9 {
                walls: vec![line],
                contacts: Default::default(),
                force: vec![[0.0, 0.0]],
                servo: vec![[0.0, 0.0]],
                discs: Vec::new(),
                disc_state: Vec::new(),
                torque: vec![0.0],
            },
            drivers_bytes: 5,
            rolling: RollingColumns::default(),
            cell: CellCheckpoint::default(),
        };
        write_as(dir.path(), VERSION_9, 3, &old);
        let p: Payload<MdHistory> = read(dir.path(), 3).unwrap();
        assert_eq!(p.world, world);
        assert_eq!(p.boundaries.walls.len(), 1);
        assert_eq!(p.boundaries.walls[0].end, None);
        assert_eq!(p.boundaries.walls[0].normal, [1.0, 0.0]);
        assert_eq!(p.outflow, crate::outflow::OutflowState::default());
        assert_eq!(p.drivers_bytes, 5);
    }
}
