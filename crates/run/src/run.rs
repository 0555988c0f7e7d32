//! `forcechain run`: settle a pile from a configuration, with progress,
//! checkpoints, resume and the output files.

use crate::checkpoint::{self, Payload};
use crate::config::RunSpec;
use crate::error::RunError;
use crate::lock::DirLock;
use crate::output::cell::{CellLog, CellRow};
use crate::output::drivers::Drivers;
use crate::output::{csv, vtp, write_file};
use forcechain_analysis::number::Shortest;
use forcechain_core::contact::registry::{self, WithTangential};
use forcechain_core::protocol::{Phase, PhaseEnd, PhaseRecord, Runner, Verdict};
use forcechain_core::stop::StaticRule;
use forcechain_core::timestep::{hertz_contact_time, rayleigh_time};
use forcechain_core::{
    Domain, Floor, Material, PairParams, Particles, Settings, TangentialLaw, World,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, IsTerminal, Seek, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Fewest steps per fastest expected collision before a warning. At 10 steps per
/// Hertz contact time the restitution of the paper's sand at e = 0.5 comes out 3.1 %
/// high (12 steps: 1.8 %, 30: 0.4 %) and an elastic impact keeps its energy to 0.1 %
/// (forcechain-core `tests/hertz_impact.rs`, `restitution_error_by_steps_per_collision`).
/// The expected speed is a free fall from the pile's top to the floor, an upper
/// bound: the default 12000-grain pile (step_fraction 0.2) resolves it by 11.8 steps.
pub const MIN_STEPS_PER_COLLISION: f64 = 10.0;

/// Largest overlap, as a fraction of the smaller radius, before a run is declared unstable.
pub const MAX_OVERLAP_FRACTION: f64 = 0.1;

static STOP_REQUESTED: std::sync::LazyLock<std::sync::Arc<std::sync::atomic::AtomicBool>> =
    std::sync::LazyLock::new(Default::default);

/// Makes SIGINT and SIGTERM request a clean stop (finish the step, write the
/// checkpoint, exit with a message) instead of killing the process; a second
/// signal while the first is pending exits at once (code 1).
pub fn install_signal_handlers() {
    for sig in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
        let flag = STOP_REQUESTED.clone();
        let _ = signal_hook::flag::register_conditional_shutdown(sig, 1, flag.clone());
        let _ = signal_hook::flag::register(sig, flag);
    }
}

/// Whether SIGINT or SIGTERM asked for a clean stop.
pub fn stop_requested() -> bool {
    STOP_REQUESTED.load(std::sync::atomic::Ordering::Relaxed)
}

/// Asks the running runs of this process for the clean stop a SIGINT gives (finish the
/// step, write the checkpoint, return [`RunError::Interrupted`]), for embedders that
/// handle signals themselves (the Python module).
pub fn request_stop() {
    STOP_REQUESTED.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// Withdraws a stop request of [`request_stop`] (or of a signal), before a new run.
pub fn clear_stop_request() {
    STOP_REQUESTED.store(false, std::sync::atomic::Ordering::Relaxed);
}

/// The diagnostic of an unstable run: what, where, when, and the likely cause.
fn instability_message(
    i: &forcechain_core::Instability,
    step: u64,
    t: f64,
    timing: &Timing,
    spec: &RunSpec,
    dir: &Path,
) -> String {
    let what = match i {
        forcechain_core::Instability::NonFinite { grain, quantity } => {
            format!("grain {grain} has a non-finite {quantity}")
        }
        forcechain_core::Instability::Overlap {
            grain,
            other,
            fraction,
        } => format!(
            "grain {grain} overlaps {} by {:.1} % of its radius (limit {:.0} %)",
            if *other < 0 {
                "the floor".to_string()
            } else {
                format!("grain {other}")
            },
            100.0 * fraction,
            100.0 * MAX_OVERLAP_FRACTION
        ),
    };
    // in a deforming or sheared cell the drive loads the contacts, and the grains' speeds at the
    // start (a shear profile, or nearly none) say nothing of the collisions
    let cause = if spec.cell.is_some() {
        format!(
            "in a cell the drive loads the contacts, here faster than the grains could give \
             way: a strain, shear or servo rate too high for the packing (start a high shear \
             rate with cell.shear_ramp, or compress more slowly), or too large a \
             time.step_fraction (Δt = {:.3e} s = {} T_R)",
            timing.dt, spec.time.step_fraction
        )
    } else {
        format!(
            "the time step is too large for the collisions — Δt = {:.3e} s = {} T_R resolves \
             the fastest expected collision ({:.2} m/s) by {:.1} steps; reduce \
             time.step_fraction (≤ 0.2 is usual), or check material.youngs_modulus and the \
             initial velocities",
            timing.dt, spec.time.step_fraction, timing.v_max, timing.steps_per_collision
        )
    };
    format!(
        "unstable at step {step} (t = {t:.6} s): {what}. Likely cause: {cause}. The last good \
         checkpoint in {} is kept; outputs were not written.",
        dir.display()
    )
}

/// How to run.
#[derive(Clone, Debug)]
pub struct RunOptions {
    /// Output directory.
    pub out: PathBuf,
    /// Continue from DIR/checkpoint.bin.
    pub resume: bool,
    /// No progress bar, no warnings on stderr.
    pub quiet: bool,
    /// Stop (as if interrupted, checkpoint written) after this many steps in this
    /// session: a testing aid, never changes the physics.
    pub stop_after_steps: Option<u64>,
    /// Wall-clock seconds between checkpoints, overriding `output.checkpoint_every`
    /// (the physics and the run record's config are unchanged).
    pub checkpoint_every: Option<f64>,
    /// Called at every check of the stop rule (every `time.check_every` steps).
    pub progress: Option<ProgressHook>,
    /// Start from the finished pile of this run directory (its grains and every contact
    /// history, from its checkpoint) instead of the configuration's grains; time starts
    /// at 0 and the configuration's walls are added.
    pub from: Option<PathBuf>,
}

/// The state of a run at a check of its stop rule, for callers that show progress.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunProgress {
    /// Steps taken.
    pub step: u64,
    /// Simulated time (s).
    pub sim_time_s: f64,
    /// Mean kinetic energy per grain / (m g d).
    pub kinetic_per_grain_mgd: f64,
    /// Threshold of `kinetic_per_grain_mgd` that ends the current phase: the static
    /// rule's, or in a phase that ends at the pile's arrest, the arrest's.
    pub kinetic_threshold: f64,
    /// Unbalanced force ratio.
    pub unbalanced_force_ratio: f64,
    /// Threshold of `unbalanced_force_ratio`.
    pub unbalanced_threshold: f64,
    /// Steps per wall-clock second in this session.
    pub steps_per_s: f64,
}

/// A progress callback (shared, callable from the run's thread).
#[derive(Clone)]
pub struct ProgressHook(pub std::sync::Arc<dyn Fn(&RunProgress) + Send + Sync>);

impl std::fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("ProgressHook")
    }
}

/// DIR/run.json.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct RunRecord {
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub sim_time_s: f64,
    /// Wall time over all sessions (s).
    pub wall_time_s: f64,
    /// Time step (s).
    pub dt_s: f64,
    /// Rayleigh time of the smallest grain (s).
    pub rayleigh_time_s: f64,
    /// Whether the `static` rule was met.
    pub static_reached: bool,
    /// "static", "max_time" or "interrupted".
    pub stop_reason: String,
    /// Kinetic energy of the mobile grains at the end (J).
    #[serde(rename = "kinetic_energy_J")]
    pub kinetic_energy_j: f64,
    /// Mean kinetic energy per grain / (m g d) at the end.
    #[serde(deserialize_with = "nan_if_null")]
    pub kinetic_per_grain_mgd: f64,
    /// Unbalanced force ratio at the end (NaN, written null, when no grain has a force).
    #[serde(deserialize_with = "nan_if_null")]
    pub unbalanced_force_ratio: f64,
    /// Worst |ΣF + mg|/(mg) of grains with ≥ 2 contacts at the end.
    #[serde(deserialize_with = "nan_if_null")]
    pub max_imbalance_mg: f64,
    /// Grains (fixed floor grains included).
    pub grains: usize,
    /// Contacts in force at the end (grain–grain and floor).
    pub contacts: usize,
    /// Seed of the deposition.
    pub seed: u64,
    /// forcechain version.
    pub version: String,
    /// Mobile grain-steps per wall second over the whole run.
    #[serde(deserialize_with = "nan_if_null")]
    pub grain_steps_per_s: f64,
    /// Estimated fastest collision speed (m/s): initial speed + free fall from the top.
    #[serde(deserialize_with = "nan_if_null")]
    pub fastest_collision_speed_m_s: f64,
    /// Steps resolving the Hertz contact at that speed.
    #[serde(deserialize_with = "nan_if_null")]
    pub steps_per_fastest_collision: f64,
    /// Threads of the force computation.
    pub threads: usize,
    /// Each phase of the protocol: steps, simulated and wall time, γ.
    #[serde(default)]
    pub phases: Vec<PhaseRecord>,
    /// Rain: the step at which the last grain entered.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rain_complete_step: Option<u64>,
    /// With cohesion: the Bond number Bo = F_c / (m g), the pull-off force of two grains
    /// of the mean radius R̄ (R* = R̄/2) over the weight of one (∞ at g = 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bond_number: Option<f64>,
    /// A bi-periodic cell at the end: its final size, shift, stress and packing.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cell: Option<CellRecord>,
    /// With `[outflow]`: the grains at the start, present, removed, the exits and clogs.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outflow: Option<crate::outflow::OutflowRecord>,
    /// The resolved configuration.
    pub config: RunSpec,
}

/// A number of run.json that JSON writes as null when it is not finite (a ratio of nothing
/// to nothing): read back as NaN.
fn nan_if_null<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

impl RunRecord {
    /// DIR/run.json read back as the record it is: a file that cannot be read, or that is
    /// not a run's record (a missing key, a wrong type), names the file and serde's
    /// message (exit code 2).
    pub fn read(path: &Path) -> Result<RunRecord, RunError> {
        let text = std::fs::read_to_string(path).map_err(|source| RunError::Read {
            path: path.to_path_buf(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|e| RunError::Parse {
            path: path.to_path_buf(),
            message: format!("not a forcechain run record: {e}"),
        })
    }
}

/// Runs the configuration `spec`, writing into `opts.out`.
pub fn run(spec: &RunSpec, opts: &RunOptions) -> Result<RunRecord, RunError> {
    struct Run<'a>(&'a RunSpec, &'a RunOptions);
    impl WithTangential for Run<'_> {
        type Output = Result<RunRecord, RunError>;
        fn with<L: TangentialLaw>(self, law: L) -> Self::Output {
            run_law(law, self.0, self.1)
        }
    }
    with_law(spec, Run(spec, opts))?
}

/// The tangential law of `spec.contact`, built by the registry and handed to `v`. A
/// name the registry does not know (a configuration is checked against it when read, so
/// only a hand-made spec can have one) is a usage error naming the key; the damping's
/// name is checked here too, for [`build`].
pub fn with_law<V: WithTangential>(spec: &RunSpec, v: V) -> Result<V::Output, RunError> {
    let c = &spec.contact;
    let bad = |key: &str, e: registry::UnknownSubModel| RunError::Usage(format!("{key}: {e}"));
    registry::find(registry::Slot::Damping, &c.damping).map_err(|e| bad("contact.damping", e))?;
    registry::with_tangential(&c.tangential, &c.tangential_params(), v)
        .map_err(|e| bad("contact.tangential", e))
}

/// Time step, Rayleigh time and the collision check of a configuration.
pub struct Timing {
    /// Δt (s).
    pub dt: f64,
    /// T_R of the smallest grain (s).
    pub rayleigh: f64,
    /// Estimated fastest collision speed (m/s).
    pub v_max: f64,
    /// Steps per contact at that speed.
    pub steps_per_collision: f64,
}

/// Δt = step_fraction × T_R; the fastest collision is the largest initial speed
/// plus free fall from the highest grain to the floor (for rain: the entry
/// speed plus free fall from the drop height). T_R is that of the smallest
/// grain, the rain's grains included (they are not there yet at the start).
pub fn timing(spec: &RunSpec, p: &Particles) -> Timing {
    let m = spec.grain_material();
    let r0 = match spec.rain() {
        Some(r) => 0.5 * r.diameter,
        None => f64::INFINITY,
    };
    let r_min = p.radius.iter().cloned().fold(r0, f64::min);
    let rayleigh = rayleigh_time(r_min, &m);
    let dt = spec.time.step_fraction * rayleigh;
    let y_top = p.y.iter().cloned().fold(0.0, f64::max);
    let v0 = (0..p.len())
        .map(|i| p.vx[i].hypot(p.vy[i]))
        .fold(0.0, f64::max);
    let v_max = match spec.rain() {
        Some(r) => r.entry_speed + (2.0 * spec.domain.gravity * r.drop_height * r.diameter).sqrt(),
        None => v0 + (2.0 * spec.domain.gravity * y_top.max(0.0)).sqrt(),
    };
    let pair = PairParams::identical_spheres(r_min, m);
    let steps_per_collision = if v_max > 0.0 {
        hertz_contact_time(&pair, v_max) / dt
    } else {
        f64::INFINITY
    };
    Timing {
        dt,
        rayleigh,
        v_max,
        steps_per_collision,
    }
}

/// Domain, settings and grains of a configuration.
pub fn build(spec: &RunSpec) -> (Domain, Settings, Particles) {
    let m = spec.grain_material();
    let floor = match spec.domain.floor.as_str() {
        "flat" => Floor::Flat(Material {
            density: m.density,
            youngs_modulus: if spec.floor.rigid {
                f64::INFINITY
            } else {
                spec.floor.youngs_modulus
            },
            poisson_ratio: spec.floor.poisson_ratio,
            friction: spec.floor.friction,
            rolling_friction: spec.floor.rolling_friction,
        }),
        "rough" => Floor::Rough,
        _ => Floor::None,
    };
    let domain = Domain {
        width: spec.domain.periodic.then_some(spec.domain.width),
        floor,
        gravity: spec.domain.gravity,
        height: spec.domain.height.filter(|_| spec.domain.periodic_y),
        motion: Default::default(),
    };
    let particles = Particles::from_grains(&spec.initial_grains(), m.density);
    // the name was checked against the registry with the configuration (and by with_law)
    let damping = registry::damping(&spec.contact.damping, spec.material.restitution)
        .expect("contact.damping is checked against the registry before a pile is built");
    let t = timing(spec, &particles);
    let settings = Settings {
        dt: t.dt,
        skin: 0.1 * spec.max_diameter(),
        damping,
        tangential_damping: spec.contact.tangential_damping,
        material: m,
        rolling: spec.contact.rolling.as_deref().map(|name| {
            registry::rolling(name, spec.contact.rolling_damping.unwrap_or(0.0))
                .expect("contact.rolling is checked against the registry before a pile is built")
                .expect("a rolling name other than none builds a law")
        }),
        cohesion: spec.contact.cohesion.as_deref().map(|name| {
            registry::cohesion(name, spec.material.surface_energy)
                .expect("contact.cohesion is checked against the registry before a pile is built")
                .expect("a cohesion name other than none builds a law")
        }),
    };
    (domain, settings, particles)
}

/// The stop rule of a configuration.
pub fn static_rule(spec: &RunSpec) -> StaticRule {
    StaticRule {
        kinetic: spec.time.static_kinetic,
        unbalanced: spec.time.static_unbalanced,
        max_imbalance: spec.time.static_max_imbalance,
        window: spec.time.static_window,
    }
}

struct Trace {
    contacts: BufWriter<File>,
    grains: BufWriter<File>,
}

impl Trace {
    fn open(dir: &Path, resume_at: Option<(u64, u64)>) -> Result<Trace, RunError> {
        let open =
            |name: &str, len: Option<u64>, header: &str| -> Result<BufWriter<File>, RunError> {
                let p = dir.join(name);
                let mut f = OpenOptions::new()
                    .create(true)
                    .write(true)
                    .truncate(len.is_none())
                    .open(&p)
                    .map_err(|e| RunError::write(&p, e))?;
                match len {
                    Some(l) => {
                        f.set_len(l).map_err(|e| RunError::write(&p, e))?;
                        f.seek(std::io::SeekFrom::End(0))
                            .map_err(|e| RunError::write(&p, e))?;
                    }
                    None => writeln!(f, "{header}").map_err(|e| RunError::write(&p, e))?,
                }
                Ok(BufWriter::new(f))
            };
        Ok(Trace {
            contacts: open(
                "trace_contacts.csv",
                resume_at.map(|r| r.0),
                "t,i,j,overlap,fn,ft",
            )?,
            grains: open(
                "trace_grains.csv",
                resume_at.map(|r| r.1),
                "t,id,x,y,vx,vy,omega",
            )?,
        })
    }

    /// Opens the trace files (continuing at `resume_at`) and, on a fresh run,
    /// records the initial state.
    fn start<L: TangentialLaw>(
        dir: &Path,
        resume_at: Option<(u64, u64)>,
        w: &World<L>,
    ) -> Result<Trace, RunError> {
        let mut t = Trace::open(dir, resume_at)?;
        if resume_at.is_none() {
            t.record(w).map_err(|e| RunError::write(dir, e))?;
        }
        Ok(t)
    }

    fn record<L: TangentialLaw>(&mut self, w: &World<L>) -> std::io::Result<()> {
        let t = w.time();
        for c in w.contact_rows() {
            writeln!(
                self.contacts,
                "{},{},{},{},{},{}",
                Shortest(t),
                c.i,
                c.j,
                Shortest(c.overlap),
                Shortest(c.fn_),
                Shortest(c.ft)
            )?;
        }
        let p = &w.particles;
        for i in 0..p.len() {
            writeln!(
                self.grains,
                "{},{i},{},{},{},{},{}",
                Shortest(t),
                Shortest(p.x[i]),
                Shortest(p.y[i]),
                Shortest(p.vx[i]),
                Shortest(p.vy[i]),
                Shortest(p.omega[i])
            )?;
        }
        Ok(())
    }

    fn flush(&mut self) -> std::io::Result<(u64, u64)> {
        self.contacts.flush()?;
        self.grains.flush()?;
        Ok((
            self.contacts.get_ref().metadata()?.len(),
            self.grains.get_ref().metadata()?.len(),
        ))
    }
}

/// A run in progress: the world, its protocol runner, and this session's
/// bookkeeping (bar, clocks, trace, checkpoints). `run_law` is its stage list:
/// open, then per cycle feed → advance → check, then finish.
struct Session<'a, L: TangentialLaw> {
    /// This process's exclusive lock on the output directory, for the session's life.
    _lock: DirLock,
    spec: &'a RunSpec,
    opts: &'a RunOptions,
    fingerprint: u32,
    timing: Timing,
    world: World<L>,
    runner: Runner,
    /// Wall time of the earlier sessions (s).
    wall_before: f64,
    start: Instant,
    trace: Option<Trace>,
    /// drivers.csv, when the run has walls beside the floor.
    drivers: Option<Drivers>,
    /// cell.csv, in a bi-periodic cell.
    cell_log: Option<CellLog>,
    /// outflow.csv and avalanches.csv, with `[outflow]`.
    outflow: Option<crate::outflow::Outflow>,
    /// The frames store, with `output.frames_every`.
    frames: Option<crate::output::frames::Frames>,
    stop_reason: Option<String>,
    /// The run had finished before this session (a resume of a finished run): its
    /// logs already end with the final state.
    resumed_finished: bool,
    bar: ProgressBar,
    last_ckpt: Instant,
    last_log: Instant,
    plain_log: bool,
    steps_at_start: u64,
    max_steps: u64,
    /// Steps per `advance` call, adapted to keep each call near 0.5 s of wall time at most.
    chunk_cap: u64,
}

/// How a cycle of the loop ended the session early.
enum Early {
    /// `stop_after_steps` reached: checkpoint written, the record so far.
    Paused(Box<RunRecord>),
}

fn run_law<L: TangentialLaw>(
    law: L,
    spec: &RunSpec,
    opts: &RunOptions,
) -> Result<RunRecord, RunError> {
    let mut s = Session::open(law, spec, opts)?;
    while s.stop_reason.is_none() {
        if let Some(Early::Paused(r)) = s.cycle()? {
            return Ok(*r);
        }
    }
    s.finish()
}

/// The protocol runner of a configuration: its phases, stop rule and rain.
pub fn runner(spec: &RunSpec) -> Runner {
    let gamma = spec.settle.local_damping;
    let phases = match spec.settle.arrest() {
        Some(kinetic) => Phase::settle_after_arrest(gamma, kinetic),
        None => Phase::settle(gamma),
    };
    Runner::new(phases, static_rule(spec), spec.rain())
}

/// The configuration keys a loading run must share with the pile it starts from (the
/// contact histories are those of these laws and materials).
const SAME_AS_PILE: [(&str, &str); 6] = [
    ("material", ""),
    ("contact", ""),
    ("floor", ""),
    ("domain", "width"),
    ("domain", "floor"),
    ("time", "step_fraction"),
];

/// The world of a loading run: the finished pile of `pile` (grains, pairs, floor contacts
/// and their histories from its checkpoint), time reset to 0, the configuration's walls
/// added (grains that overlap one are refused). Refused: a pile that has not finished,
/// of another law, or whose material, contact laws, floor, width or time step differ.
fn start_from<L: TangentialLaw>(
    law: L,
    spec: &RunSpec,
    pile: &Path,
    domain: Domain,
    settings: Settings,
    walls: Vec<forcechain_core::Wall>,
    discs: Vec<forcechain_core::Disc>,
) -> Result<World<L>, RunError> {
    let run_json = pile.join("run.json");
    if !run_json.exists() && checkpoint::path(pile).exists() {
        return Err(RunError::Checkpoint {
            path: checkpoint::path(pile),
            message: format!(
                "the pile has not finished: continue it first (forcechain run CONFIG -o {} --resume)",
                pile.display()
            ),
        });
    }
    let text = std::fs::read_to_string(&run_json).map_err(|e| RunError::Read {
        path: run_json.clone(),
        source: e,
    })?;
    let rec: serde_json::Value = serde_json::from_str(&text).map_err(|e| RunError::Parse {
        path: run_json.clone(),
        message: e.to_string(),
    })?;
    let mine = serde_json::to_value(spec).unwrap_or_default();
    let theirs = &rec["config"];
    for (table, key) in SAME_AS_PILE {
        let (a, b) = match key {
            "" => (&mine[table], &theirs[table]),
            k => (&mine[table][k], &theirs[table][k]),
        };
        if a != b {
            let name = if key.is_empty() {
                table.to_string()
            } else {
                format!("{table}.{key}")
            };
            return Err(RunError::Invalid {
                path: spec.path.clone(),
                key: name,
                message: format!(
                    "differs from the pile's ({}): {a} against {b}; a loading run keeps the pile's laws and materials",
                    run_json.display()
                ),
            });
        }
    }
    let pile_spec: RunSpec =
        serde_json::from_value(theirs.clone()).map_err(|e| RunError::Parse {
            path: run_json.clone(),
            message: format!("config: {e}"),
        })?;
    let c: Payload<L::History> = checkpoint::read(pile, pile_spec.fingerprint())?;
    let refuse = |message: String| RunError::Checkpoint {
        path: checkpoint::path(pile),
        message,
    };
    if c.law != L::NAME {
        return Err(refuse(format!(
            "written by law {}, the configuration says {}",
            c.law,
            L::NAME
        )));
    }
    if !c.finished {
        return Err(refuse(format!(
            "the pile has not finished: continue it first (forcechain run CONFIG -o {} --resume)",
            pile.display()
        )));
    }
    let t_pile = c.world.step as f64 * settings.dt;
    let kept = forcechain_core::Walls::matching(&walls, &c.boundaries, t_pile, 1e-9);
    // segments on the pile's walls (its floor with an outlet cut into it) carry the grains
    // resting there: in contact, not overlapping (their contacts start afresh)
    let mut clear = kept.clone();
    clear.extend(forcechain_core::Walls::lying_on(
        &walls,
        &c.boundaries,
        t_pile,
        1e-9,
    ));
    let remove = crate::config::start::grains_to_remove(
        spec,
        &c.world.particles,
        &format!("the pile {}", pile.display()),
        &clear,
    )?;
    let mut state = c.world;
    let mut from = c.boundaries;
    // the rolling histories go with their contacts (dropped where the pile had none)
    let fit = |col: Vec<_>, n: usize| if col.len() == n { col } else { Vec::new() };
    state.pairs.rolling = fit(c.rolling.pairs, state.pairs.keys.len());
    state.walls.rolling = fit(c.rolling.floor, state.walls.keys.len());
    from.contacts.rolling = fit(c.rolling.drivers, from.contacts.keys.len());
    let new_id = state.remove_grains(&remove);
    state.step = 0;
    let mut w = World::from_state(law, domain, settings, state);
    w.add_drivers_from(walls, discs, &from, t_pile, &new_id);
    Ok(w)
}

/// `p` without the grains `remove`, the others renumbered in order.
fn without(p: forcechain_core::Particles, remove: &[usize]) -> forcechain_core::Particles {
    if remove.is_empty() {
        return p;
    }
    let mut s = forcechain_core::WorldState::<()> {
        ref_x: p.x.clone(),
        ref_y: p.y.clone(),
        particles: p,
        pairs: Default::default(),
        walls: Default::default(),
        step: 0,
    };
    s.remove_grains(remove);
    s.particles
}

impl<'a, L: TangentialLaw> Session<'a, L> {
    /// A fresh world, or the one of the checkpoint with `--resume`.
    fn open(law: L, spec: &'a RunSpec, opts: &'a RunOptions) -> Result<Self, RunError> {
        let dir = &opts.out;
        let lock = DirLock::acquire(dir)?;
        let fingerprint = spec.fingerprint();
        let (domain, settings, particles0) = build(spec);
        let timing = timing(spec, &particles0);
        let mut runner = runner(spec);
        let walls: Vec<_> = spec
            .walls
            .iter()
            .map(|w| w.wall(spec.material.density))
            .collect();
        let discs: Vec<_> = spec
            .bodies
            .iter()
            .map(|b| b.disc(spec.material.density))
            .collect();
        let mut cell_at = None;
        let mut outflow_at = None;
        let (world, wall_before, trace_at, finished, drivers_at) = if opts.resume {
            let c: Payload<L::History> = checkpoint::read(dir, fingerprint)?;
            if c.law != L::NAME {
                return Err(RunError::Checkpoint {
                    path: checkpoint::path(dir),
                    message: format!("written by law {}, configuration says {}", c.law, L::NAME),
                });
            }
            runner.state = c.runner;
            let mut w = World::from_state(law, domain, settings, c.world);
            if c.boundaries.walls != walls || c.boundaries.discs != discs {
                return Err(RunError::Checkpoint {
                    path: checkpoint::path(dir),
                    message: "its walls or bodies are not the configuration's".into(),
                });
            }
            w.boundaries = c.boundaries;
            w.restore_rolling(c.rolling);
            if let Some([width, height]) = c.cell.size {
                w.domain.width = Some(width);
                w.domain.height = Some(height);
            }
            w.set_cell(c.cell.drive);
            w.domain.motion.shift = c.cell.shift;
            cell_at = Some(c.cell.csv_bytes);
            outflow_at = Some(c.outflow);
            let fin = c
                .finished
                .then(|| c.stop_reason.clone().unwrap_or_default());
            let drivers = Some(c.drivers_bytes);
            (w, c.wall_time_s, Some(c.trace_bytes), fin, drivers)
        } else if let Some(pile) = &opts.from {
            if spec.domain.periodic_y {
                return Err(RunError::Invalid {
                    path: spec.path.clone(),
                    key: "domain.periodic_y".into(),
                    message: "a loading run (--from) starts from a pile on a floor, not in a bi-periodic cell"
                        .into(),
                });
            }
            let _ = std::fs::remove_file(checkpoint::path(dir));
            let _ = std::fs::remove_file(dir.join("drivers.csv"));
            let w = start_from(law, spec, pile, domain, settings, walls, discs)?;
            (w, 0.0, None, None, None)
        } else {
            let _ = std::fs::remove_file(checkpoint::path(dir));
            let _ = std::fs::remove_file(dir.join("drivers.csv"));
            let remove = crate::config::start::grains_to_remove(
                spec,
                &particles0,
                "the configuration",
                &[],
            )?;
            let particles0 = without(particles0, &remove);
            let _ = std::fs::remove_file(dir.join("cell.csv"));
            let mut w = World::with_drivers(law, domain, settings, particles0, walls, discs);
            if let Some(c) = &spec.cell {
                let p = &w.particles;
                let grain_area: f64 = (0..p.len())
                    .map(|i| std::f64::consts::PI * p.radius[i] * p.radius[i])
                    .sum();
                let area = w.domain.width.unwrap_or(0.0) * w.domain.height.unwrap_or(0.0);
                w.set_cell(Some(c.cell(timing.dt, grain_area, area)));
                // a sheared cell starts on the affine profile v_x = γ̇ (y − H/2)
                w.impose_shear_profile();
            }
            (w, 0.0, None, None, None)
        };
        let mut world = world;
        // a ramped shear rate, from the start or from the checkpoint's current rate
        world.set_shear_ramp(spec.cell.as_ref().and_then(|c| c.ramp()));
        runner.enter(&mut world);
        warn_collision(spec, opts, &timing);
        let trace = match spec.output.trace {
            true => Some(Trace::start(dir, trace_at, &world)?),
            false => None,
        };
        let drivers = match spec.walls.is_empty() && spec.bodies.is_empty() {
            false => Some(Drivers::start(dir, drivers_at, &world)?),
            true => None,
        };
        let cell_log = match spec.domain.periodic_y {
            true => Some(CellLog::start(dir, cell_at, &world)?),
            false => None,
        };
        if outflow_at.is_none() {
            let _ = std::fs::remove_file(dir.join("outflow.csv"));
            let _ = std::fs::remove_file(dir.join("avalanches.csv"));
        }
        let outflow = crate::outflow::Outflow::start(dir, spec, outflow_at, &world)?;
        let frames = match spec.output.frames_every {
            Some(every) => {
                let steps = (every / timing.dt).round().max(1.0) as u64;
                let resume_at = opts.resume.then_some(world.step);
                let mut f = crate::output::frames::Frames::open(dir, steps, resume_at)?;
                if f.due(world.step) {
                    f.write(&world)?;
                }
                Some(f)
            }
            None => None,
        };
        let max_steps = (spec.time.max_time / timing.dt).ceil() as u64;
        let bar = progress_bar(opts.quiet, max_steps, world.step);
        Ok(Session {
            _lock: lock,
            spec,
            opts,
            fingerprint,
            timing,
            steps_at_start: world.step,
            world,
            runner,
            wall_before,
            start: Instant::now(),
            trace,
            drivers,
            cell_log,
            outflow,
            frames,
            resumed_finished: finished.is_some(),
            stop_reason: finished,
            bar,
            last_ckpt: Instant::now(),
            last_log: Instant::now(),
            // without a terminal the bar is hidden: log a plain line every 30 s instead
            plain_log: !opts.quiet && !std::io::stderr().is_terminal(),
            max_steps,
            chunk_cap: 1,
        })
    }

    /// Wall time over all sessions (s).
    fn wall(&self) -> f64 {
        self.wall_before + self.start.elapsed().as_secs_f64()
    }

    fn unstable(&self, i: &forcechain_core::Instability) -> RunError {
        let w = &self.world;
        RunError::Unstable(instability_message(
            i,
            w.step,
            w.time(),
            &self.timing,
            self.spec,
            &self.opts.out,
        ))
    }

    /// Writes the checkpoint (`fin`: the run has finished, for that reason).
    fn save(&mut self, fin: Option<&String>) -> Result<(), RunError> {
        let dir = &self.opts.out;
        let trace_bytes = match &mut self.trace {
            Some(t) => t.flush().map_err(|e| RunError::write(dir, e))?,
            None => (0, 0),
        };
        let drivers_bytes = match &mut self.drivers {
            Some(d) => d.flush()?,
            None => 0,
        };
        let cell = match &mut self.cell_log {
            Some(log) => checkpoint::CellCheckpoint {
                size: self
                    .world
                    .domain
                    .width
                    .zip(self.world.domain.height)
                    .map(|(w, h)| [w, h]),
                drive: self.world.cell().copied(),
                shift: self.world.domain.motion.shift,
                csv_bytes: log.flush()?,
            },
            None => checkpoint::CellCheckpoint::default(),
        };
        let outflow = match &mut self.outflow {
            Some(o) => o.flush()?,
            None => Default::default(),
        };
        checkpoint::write(
            dir,
            self.fingerprint,
            &Payload {
                law: L::NAME.to_string(),
                world: self.world.state(),
                runner: self.runner.state.clone(),
                wall_time_s: self.wall(),
                trace_bytes,
                finished: fin.is_some(),
                stop_reason: fin.cloned(),
                boundaries: self.world.boundaries.clone(),
                drivers_bytes,
                rolling: self.world.rolling_columns(),
                cell,
                outflow,
            },
        )
    }

    /// Steps of the next advance: up to the next check of the stop rule (the
    /// second half kick of each step fused with the first of the next; the same
    /// bits as single steps), and at most about 0.5 s of work, so that an
    /// interrupt is answered promptly on large piles (the split changes no bit).
    fn chunk(&self) -> u64 {
        let (step, every) = (self.world.step, self.spec.time.check_every);
        let mut chunk = (every - step % every).min(self.max_steps - step);
        if let Some(n) = self.opts.stop_after_steps {
            chunk = chunk.min((self.steps_at_start + n).saturating_sub(step).max(1));
        }
        chunk = chunk.min(self.chunk_cap);
        if let Some(f) = &self.frames {
            chunk = chunk.min(f.every - step % f.every);
        }
        if self.trace.is_some() {
            chunk = 1;
        }
        chunk
    }

    /// One cycle: feed the rain (at a check), advance, trace, answer a stop
    /// request, and at a check apply the stop rule.
    // `u64::is_multiple_of` is newer than the workspace's rust-version (1.85)
    #[allow(clippy::manual_is_multiple_of)]
    fn cycle(&mut self) -> Result<Option<Early>, RunError> {
        if self.world.step >= self.max_steps {
            self.stop_reason = Some("max_time".into());
            return Ok(None);
        }
        if self
            .opts
            .stop_after_steps
            .is_some_and(|n| self.world.step - self.steps_at_start >= n)
        {
            self.save(None)?;
            self.bar.finish_and_clear();
            let wall = self.wall();
            return Ok(Some(Early::Paused(Box::new(record(
                self,
                wall,
                "interrupted",
            )))));
        }
        let check_every = self.spec.time.check_every;
        if self.world.step % check_every == 0 {
            // grains leave and enter only at checks, so that every split of the run
            // removes and feeds alike
            if let Some(o) = &mut self.outflow {
                let clogged = o.at_check(&mut self.world)?;
                if clogged && self.spec.time.stop == "clog" {
                    self.stop_reason = Some("clog".into());
                    return Ok(None);
                }
            }
            self.runner.feed(&mut self.world);
        }
        let chunk = self.chunk();
        let t_chunk = Instant::now();
        self.world.advance(chunk);
        let per_step = t_chunk.elapsed().as_secs_f64() / chunk as f64;
        self.chunk_cap = ((0.5 / per_step.max(1e-9)) as u64).clamp(1, self.spec.time.check_every);
        if let Some(t) = &mut self.trace {
            t.record(&self.world)
                .map_err(|e| RunError::write(&self.opts.out, e))?;
        }
        if let Some(f) = &mut self.frames {
            if f.due(self.world.step) {
                f.write(&self.world)?;
            }
        }
        if stop_requested() {
            return Err(self.interrupted());
        }
        if self.world.step % check_every == 0 {
            let every = self.spec.output.record_every.unwrap_or(check_every);
            if let (Some(d), 0) = (&mut self.drivers, self.world.step % every) {
                d.record(&self.world)?;
            }
            if let (Some(c), 0) = (&mut self.cell_log, self.world.step % every) {
                c.record(&self.world)?;
            }
            self.check()?;
        }
        Ok(None)
    }

    /// SIGINT/SIGTERM: checkpoint and the message to continue.
    fn interrupted(&mut self) -> RunError {
        if let Err(i) = self.world.check_stability(MAX_OVERLAP_FRACTION) {
            return self.unstable(&i);
        }
        if let Err(e) = self.save(None) {
            return e;
        }
        self.bar.finish_and_clear();
        let (w, dir) = (&self.world, &self.opts.out);
        RunError::Interrupted(format!(
            "interrupted at step {} (t = {:.6} s); checkpoint written to {}. Continue with: forcechain run CONFIG -o {} --resume",
            w.step,
            w.time(),
            checkpoint::path(dir).display(),
            dir.display()
        ))
    }

    /// At a check of the stop rule: stability, the runner's verdict (the next
    /// phase, or static), progress, and a checkpoint when one is due.
    fn check(&mut self) -> Result<(), RunError> {
        if let Err(i) = self.world.check_stability(MAX_OVERLAP_FRACTION) {
            self.bar.finish_and_clear();
            return Err(self.unstable(&i));
        }
        let d = self.world.diagnostics();
        if self.spec.time.stop == "static" {
            let wall = self.wall();
            match self.runner.check(&mut self.world, &d, wall) {
                Verdict::Static => self.stop_reason = Some("static".into()),
                Verdict::NextPhase(k) => {
                    if self.plain_log {
                        let how = match self.runner.phases[k - 1].end {
                            PhaseEnd::Static => "static",
                            PhaseEnd::Arrest { .. } => "arrested",
                        };
                        eprintln!(
                            "step {}: phase \"{}\" {how}, phase \"{}\" begins",
                            self.world.step,
                            self.runner.phases[k - 1].name,
                            self.runner.phases[k].name
                        );
                    }
                }
                Verdict::Continue => {}
            }
        }
        if let Some(reason) = driver_stop(self.spec, &self.world) {
            self.stop_reason = Some(reason.into());
        }
        self.report(&d);
        if self.last_ckpt.elapsed().as_secs_f64()
            >= self
                .opts
                .checkpoint_every
                .unwrap_or(self.spec.output.checkpoint_every)
        {
            self.save(None)?;
            self.last_ckpt = Instant::now();
        }
        Ok(())
    }

    /// Progress: the hook, the bar, and a plain line every 30 s without a terminal.
    fn report(&mut self, d: &forcechain_core::Diagnostics) {
        let rule = &self.runner.rule;
        let w = &self.world;
        let steps_per_s =
            (w.step - self.steps_at_start) as f64 / self.start.elapsed().as_secs_f64().max(1e-9);
        if let Some(hook) = &self.opts.progress {
            (hook.0)(&RunProgress {
                step: w.step,
                sim_time_s: w.time(),
                kinetic_per_grain_mgd: d.kinetic_per_grain_mgd,
                kinetic_threshold: match self.runner.phase().end {
                    PhaseEnd::Arrest { kinetic } => kinetic,
                    PhaseEnd::Static => rule.kinetic,
                },
                unbalanced_force_ratio: d.unbalanced_force_ratio,
                unbalanced_threshold: rule.unbalanced,
                steps_per_s,
            });
        }
        self.bar.set_position(w.step);
        let phase = &self.runner.phase().name;
        if self.plain_log && self.last_log.elapsed().as_secs_f64() >= 30.0 {
            eprintln!(
                "step {} t = {:.4} s  [{phase}, {} grains]  KE/(N m g d) = {:.2e}  unbalanced = {:.2e}  contacts {}  {steps_per_s:.0} steps/s",
                w.step,
                w.time(),
                w.particles.len(),
                d.kinetic_per_grain_mgd,
                d.unbalanced_force_ratio,
                d.contacts,
            );
            self.last_log = Instant::now();
        }
        let goal = match self.runner.phase().end {
            PhaseEnd::Arrest { kinetic } if self.runner.state.risen => {
                format!("arrest < {kinetic:.0e}")
            }
            PhaseEnd::Arrest { kinetic } => format!("arrest: rise above, then < {kinetic:.0e}"),
            PhaseEnd::Static => format!("stop < {:.0e}", rule.kinetic),
        };
        self.bar.set_message(format!(
            "{:.4} s [{phase}]  KE/(N m g d) = {:.2e} ({goal})  unbalanced = {:.2e} (stop < {:.0e})  {steps_per_s:.0} steps/s",
            w.time(),
            d.kinetic_per_grain_mgd,
            d.unbalanced_force_ratio,
            rule.unbalanced,
        ));
    }

    /// The end: final checkpoint, run record, output files.
    // `u64::is_multiple_of` is newer than the workspace's rust-version (1.85)
    #[allow(clippy::manual_is_multiple_of)]
    fn finish(mut self) -> Result<RunRecord, RunError> {
        self.bar.finish_and_clear();
        if let Err(i) = self.world.check_stability(MAX_OVERLAP_FRACTION) {
            return Err(self.unstable(&i));
        }
        let reason = self.stop_reason.clone().unwrap_or_default();
        // drivers.csv ends with the final state, recorded or not by the schedule
        let every = self.spec.time.check_every;
        let every_record = self.spec.output.record_every.unwrap_or(every);
        let step = self.world.step;
        // (a resumed finished run's logs have that row already: its checkpoint came after)
        let recorded = self.resumed_finished || (step % every == 0 && step % every_record == 0);
        if let (Some(d), false) = (&mut self.drivers, recorded) {
            d.record(&self.world)?;
        }
        if let (Some(c), false) = (&mut self.cell_log, recorded) {
            c.record(&self.world)?;
        }
        if let Some(f) = &mut self.frames {
            f.write(&self.world)?;
        }
        self.save(Some(&reason))?;
        let rec = record(&self, self.wall(), &reason);
        write_outputs(&self.opts.out, &self.world, &rec)?;
        Ok(rec)
    }
}

/// The warning for a fastest expected collision resolved by too few steps.
fn warn_collision(spec: &RunSpec, opts: &RunOptions, timing: &Timing) {
    if !opts.quiet && timing.steps_per_collision < MIN_STEPS_PER_COLLISION {
        eprintln!(
            "warning: the fastest expected collision ({:.2} m/s) is resolved by only {:.1} steps \
             (Δt = {:.3e} s = {} T_R); consider a smaller time.step_fraction",
            timing.v_max, timing.steps_per_collision, timing.dt, spec.time.step_fraction
        );
    }
}

/// The progress bar (hidden with `quiet`).
fn progress_bar(quiet: bool, max_steps: u64, at: u64) -> ProgressBar {
    let bar = if quiet {
        ProgressBar::with_draw_target(Some(max_steps), ProgressDrawTarget::hidden())
    } else {
        ProgressBar::new(max_steps)
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{spinner} [{elapsed_precise} ETA≤{eta_precise}] {bar:30} t = {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_position(at);
    bar
}

/// The run record of the current state of a session.
fn record<L: TangentialLaw>(s: &Session<'_, L>, wall: f64, stop_reason: &str) -> RunRecord {
    let (spec, world, timing) = (s.spec, &s.world, &s.timing);
    let d = world.diagnostics();
    RunRecord {
        steps: world.step,
        sim_time_s: world.time(),
        wall_time_s: wall,
        dt_s: timing.dt,
        rayleigh_time_s: timing.rayleigh,
        static_reached: stop_reason == "static",
        stop_reason: stop_reason.to_string(),
        kinetic_energy_j: d.kinetic_energy,
        kinetic_per_grain_mgd: d.kinetic_per_grain_mgd,
        unbalanced_force_ratio: d.unbalanced_force_ratio,
        max_imbalance_mg: d.max_imbalance_mg,
        grains: world.particles.len(),
        contacts: d.contacts,
        seed: spec.grains.seed,
        version: env!("CARGO_PKG_VERSION").to_string(),
        grain_steps_per_s: world.particles.mobile_count() as f64 * world.step as f64
            / wall.max(1e-9),
        fastest_collision_speed_m_s: timing.v_max,
        steps_per_fastest_collision: timing.steps_per_collision,
        threads: rayon::current_num_threads(),
        phases: s.runner.records(world, wall),
        rain_complete_step: s.runner.state.rain.and_then(|r| r.complete_step),
        bond_number: world.settings.cohesion.map(|c| {
            let p = &world.particles;
            let n = p.len().max(1) as f64;
            let r = p.radius.iter().sum::<f64>() / n;
            let m = world.settings.material.sphere_mass(r);
            c.pulloff(0.5 * r) / (m * world.domain.gravity)
        }),
        outflow: s.outflow.as_ref().map(|o| o.record(world.particles.len())),
        cell: world.domain.height.map(|_| {
            let row = CellRow::of(world);
            CellRecord {
                width: row.width,
                height: row.height,
                shift: row.shift,
                phi: row.phi,
                pressure: row.stress.pressure(),
                sxx: row.stress.sxx,
                syy: row.stress.syy,
                sxy: row.stress.sxy,
                z: row.z,
            }
        }),
        config: spec.clone(),
    }
}

/// run.json's `cell`: a bi-periodic cell at the end of the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CellRecord {
    /// W (m).
    pub width: f64,
    /// H (m).
    pub height: f64,
    /// The Lees–Edwards shift of the upper image in x (m; 0 without shear).
    pub shift: f64,
    /// Area fraction Σ π R² / (W H).
    pub phi: f64,
    /// Mean stress (σ_xx + σ_yy)/2 (N/m).
    pub pressure: f64,
    /// σ_xx (N/m, compression positive).
    pub sxx: f64,
    /// σ_yy (N/m).
    pub syy: f64,
    /// σ_xy (N/m).
    pub sxy: f64,
    /// Mean coordination 2 C / N.
    pub z: f64,
}

/// `time.stop = "displacement"` or `"force"`: the reason to stop when driver
/// `time.stop_driver` has moved `stop_distance` from its position at t = 0 (its `point` or
/// `centre`), or feels a force of magnitude `stop_force`; `None` otherwise.
fn driver_stop<L: TangentialLaw>(spec: &RunSpec, world: &World<L>) -> Option<&'static str> {
    let t = &spec.time;
    let k = t.stop_driver?;
    let b = &world.boundaries;
    match t.stop.as_str() {
        "displacement" => {
            let start = match k.checked_sub(spec.walls.len()) {
                None => spec.walls.get(k)?.point,
                Some(j) => spec.bodies.get(j)?.centre,
            };
            let p = b.position(k, world.time());
            let moved = (p[0] - start[0]).hypot(p[1] - start[1]);
            (moved >= t.stop_distance?).then_some("displacement")
        }
        "force" => {
            let f = b.force.get(k)?;
            (f[0].hypot(f[1]) >= t.stop_force?).then_some("force")
        }
        _ => None,
    }
}

/// The drivers' outlines at the world's time: each wall a segment through its point,
/// centred on the foot of the grains' centroid and as long as the grains' bounding
/// box's diagonal (a segment wall: itself); each body a circle.
fn outlines<L: TangentialLaw>(
    world: &World<L>,
    grains: &[forcechain_core::snapshot::GrainRow],
) -> Vec<vtp::Outline> {
    let b = &world.boundaries;
    let t = world.time();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let mut c = [0.0, 0.0];
    for g in grains {
        lo = [lo[0].min(g.x - g.radius), lo[1].min(g.y - g.radius)];
        hi = [hi[0].max(g.x + g.radius), hi[1].max(g.y + g.radius)];
        c = [c[0] + g.x, c[1] + g.y];
    }
    let n = grains.len().max(1) as f64;
    let c = [c[0] / n, c[1] / n];
    let half = 0.5 * (hi[0] - lo[0]).hypot(hi[1] - lo[1]);
    let half = if half.is_finite() && half > 0.0 {
        half
    } else {
        1.0
    };
    (0..b.len())
        .map(|k| {
            let p = b.position(k, t);
            match b.disc(k) {
                Some(d) => vtp::Outline::Circle {
                    centre: p,
                    radius: d.radius,
                },
                None if b.walls[k].end.is_some() => {
                    let v = b.walls[k].segment_vector().unwrap_or([0.0, 0.0]);
                    vtp::Outline::Segment {
                        a: p,
                        b: [p[0] + v[0], p[1] + v[1]],
                    }
                }
                None => {
                    let nrm = b.walls[k].normal;
                    let tan = [-nrm[1], nrm[0]];
                    // the foot of the centroid on the wall
                    let s = (c[0] - p[0]) * tan[0] + (c[1] - p[1]) * tan[1];
                    let f = [p[0] + s * tan[0], p[1] + s * tan[1]];
                    vtp::Outline::Segment {
                        a: [f[0] - half * tan[0], f[1] - half * tan[1]],
                        b: [f[0] + half * tan[0], f[1] + half * tan[1]],
                    }
                }
            }
        })
        .collect()
}

/// The output files of a finished run, each written whole ([`write_file`]), run.json
/// last: a run.json names a complete set of outputs.
fn write_outputs<L: TangentialLaw>(
    dir: &Path,
    world: &World<L>,
    record: &RunRecord,
) -> Result<(), RunError> {
    let grains = world.grain_rows();
    let contacts = world.contact_rows();
    let rolling = world.settings.rolling.is_some();
    write_file(&dir.join("grains.csv"), |w| csv::write_grains(w, &grains))?;
    write_file(&dir.join("contacts.csv"), |w| {
        csv::write_contacts(w, &contacts, rolling)
    })?;
    write_file(&dir.join("grains.vtp"), |w| {
        w.write_all(vtp::grains(&grains).as_bytes())
    })?;
    write_file(&dir.join("contacts.vtp"), |w| {
        let cell = world.domain.height.is_some();
        let text = vtp::contacts(&grains, &contacts, world.domain.width, cell, rolling);
        w.write_all(text.as_bytes())
    })?;
    if !world.boundaries.is_empty() {
        let outlines = outlines(world, &grains);
        write_file(&dir.join("drivers.vtp"), |w| {
            w.write_all(vtp::drivers(&outlines, &world.boundaries.force).as_bytes())
        })?;
    }
    write_file(&dir.join("run.json"), |w| {
        serde_json::to_writer_pretty(&mut *w, record).map_err(std::io::Error::other)?;
        writeln!(w)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run that ends before any contact writes its force ratio as null (not finite);
    /// its record still reads back, with NaN there and every other field as written.
    #[test]
    fn a_record_with_no_contact_reads_back() {
        let tmp = tempfile::tempdir().unwrap();
        let text = "[grains]\ncount = 20\n[domain]\nwidth = 0.02\n[time]\nmax_time = 0.001\n\
                    stop = \"max_time\"\n[settle]\nlocal_damping = 0.0\n";
        let spec = RunSpec::from_str(text, Path::new("c.toml")).unwrap();
        let opts = RunOptions {
            out: tmp.path().join("r"),
            resume: false,
            quiet: true,
            stop_after_steps: None,
            checkpoint_every: None,
            progress: None,
            from: None,
        };
        let written = run(&spec, &opts).unwrap();
        let text = std::fs::read_to_string(tmp.path().join("r/run.json")).unwrap();
        assert!(text.contains("\"unbalanced_force_ratio\": null"), "{text}");
        let back = RunRecord::read(&tmp.path().join("r/run.json")).unwrap();
        assert!(back.unbalanced_force_ratio.is_nan());
        assert_eq!(back.steps, written.steps);
        assert_eq!(back.dt_s.to_bits(), written.dt_s.to_bits());
        assert_eq!(back.config.fingerprint(), spec.fingerprint());
        // a file that is not a record names itself
        std::fs::write(tmp.path().join("x.json"), "{\"steps\": 3}").unwrap();
        let e = RunRecord::read(&tmp.path().join("x.json")).unwrap_err();
        assert!(
            e.to_string().contains("x.json")
                && e.to_string().contains("not a forcechain run record"),
            "{e}"
        );
        assert_eq!(e.exit_code(), 2);
    }
}
