//! `forcechain bench`: throughput of the engine on a dense pile.
//!
//! The pile is built reproducibly from a seed: the paper's sand deposited as
//! by `forcechain run` (a base of at most 12000 grains in a box 100 d wide per
//! 12000 grains), settled for `settle_time` simulated seconds with the chosen μ
//! and law, and cached under `cache/pile-<fingerprint>/` so that later benches
//! start at once. More grains than the base are made by tiling the base side
//! by side along the periodic x axis: since the base is periodic, every copy is
//! in the same mechanical state, contacts and histories included, so a tiled
//! pile of any size has the same contacts per grain as the base.
//!
//! Only the stepping is timed (no I/O).

use crate::checkpoint::{self, Payload};
use crate::config::{RunSpec, DEFAULT_TOML};
use crate::error::CliError;
use crate::run::{build, run, RunOptions};
use forcechain_core::{
    LinearCoulomb, MindlinDeresiewicz, MindlinDeresiewiczExact, MindlinNoSlip, TangentialLaw,
    World, WorldState,
};
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Grains in one base pile.
pub const BASE_GRAINS: usize = 12000;

/// What to bench.
#[derive(Clone, Debug)]
pub struct BenchArgs {
    /// Grains wanted (rounded up to whole copies of the base pile when above it).
    pub grains: usize,
    /// Steps timed.
    pub steps: u64,
    /// Friction μ.
    pub friction: f64,
    /// Tangential law.
    pub law: String,
    /// Deposition seed.
    pub seed: u64,
    /// Simulated settling time of the base pile (s).
    pub settle_time: f64,
    /// Cache directory of base piles.
    pub cache: PathBuf,
    /// Print progress of the pile build.
    pub verbose: bool,
    /// Timed rounds (the result is the median round; with LAMMPS, each round
    /// times forcechain then LAMMPS).
    pub rounds: usize,
    /// LAMMPS binary to time on the identical pile in the same rounds.
    pub lammps: Option<String>,
}

/// One JSON line of results.
#[derive(Clone, Debug, Serialize)]
pub struct BenchResult {
    /// Mobile grain-steps per wall second.
    pub grain_steps_per_s: f64,
    /// Wall time per step per contact in force (ns).
    pub ns_per_contact: f64,
    /// Contacts in force at the start of the timed steps.
    pub contacts: usize,
    /// Threads of the force computation.
    pub threads: usize,
    /// Grains (mobile) in the benched pile.
    pub grains: usize,
    /// Steps timed.
    pub steps: u64,
    /// Wall time of the timed steps (s).
    pub wall_s: f64,
    /// CPU time of the process's threads during the timed steps (s), from
    /// /proc/self/task/*/schedstat (0 where unavailable; it lags by up to one
    /// scheduler tick per thread, a few ms, so it means something for rounds of
    /// a second or more): on a shared machine
    /// `grains × steps / cpu_s` on one thread is less disturbed by other
    /// processes than the wall-clock rate.
    pub cpu_s: f64,
    /// Mobile grain-steps per CPU second of the process (all threads).
    pub grain_steps_per_cpu_s: f64,
    /// Neighbour-list rebuilds during the timed steps.
    pub rebuilds: u64,
    /// Law benched.
    pub law: String,
    /// μ.
    pub friction: f64,
    /// Δt (s).
    pub dt_s: f64,
    /// Peak resident memory of the process divided by the grains (bytes).
    pub peak_rss_bytes_per_grain: f64,
    /// Resident memory after the timed steps divided by the grains (bytes).
    pub rss_bytes_per_grain: f64,
    /// Candidate pairs (within the skin) per grain.
    pub candidate_pairs_per_grain: f64,
    /// Instruction set of the lane-parallel M-D update on this CPU (`avx512`,
    /// `avx2` or `baseline`; the same bits on each).
    pub simd: String,
    /// The median over the blocks of [`BLOCK_STEPS`] steps of the timed steps of
    /// their grain-steps per wall second: on a shared machine, where other
    /// processes take the cores in bursts, less disturbed than the mean rate
    /// `grain_steps_per_s` (each block ends with the half kick an advance ends
    /// with, one pass over the grains in BLOCK_STEPS steps).
    pub grain_steps_per_s_block_median: f64,
    /// Timed rounds; the other fields are those of the median round.
    pub rounds: usize,
    /// `grain_steps_per_s` of every round, in order.
    pub grain_steps_per_s_rounds: Vec<f64>,
    /// LAMMPS on the identical pile in the same rounds (with `--lammps`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub lammps: Option<LammpsSide>,
}

/// LAMMPS timed beside forcechain.
#[derive(Clone, Debug, Serialize)]
pub struct LammpsSide {
    /// The binary run.
    pub command: String,
    /// MPI processes (1) and OpenMP threads (1) of the LAMMPS runs.
    pub processes: u64,
    /// Median over the rounds of LAMMPS's atom-steps per second.
    pub grain_steps_per_s: f64,
    /// Every round's LAMMPS throughput, in order.
    pub grain_steps_per_s_rounds: Vec<f64>,
    /// Median over the rounds of forcechain's throughput divided by LAMMPS's in
    /// the same round.
    pub ratio: f64,
    /// What is compared.
    pub note: String,
}

/// The base pile's configuration.
pub fn base_spec(args: &BenchArgs) -> Result<RunSpec, CliError> {
    let n = args.grains.min(BASE_GRAINS);
    let width = (0.25 * n as f64 / BASE_GRAINS as f64).max(10.0 * 2.5e-3);
    let text = DEFAULT_TOML
        .replace("count = 12000 ", &format!("count = {n} "))
        .replace("seed = 1 ", &format!("seed = {} ", args.seed))
        .replace("friction = 0.5 ", &format!("friction = {} ", args.friction))
        .replace(
            "tangential = \"mindlin-deresiewicz\"",
            &format!("tangential = \"{}\"", args.law),
        )
        .replace("width = 0.25 ", &format!("width = {width} "))
        .replace(
            "max_time = 60.0 ",
            &format!("max_time = {} ", args.settle_time),
        )
        .replace("stop = \"static\" ", "stop = \"max_time\" ");
    RunSpec::from_str(&text, Path::new("<bench pile>"))
}

/// Runs the bench.
pub fn bench(args: &BenchArgs) -> Result<BenchResult, CliError> {
    if args.lammps.is_some() && args.grains > BASE_GRAINS {
        return Err(CliError::Usage(format!(
            "--lammps times the base pile only: --grains must be at most {BASE_GRAINS} (asked \
             {}), since larger piles are tiled in memory and never written; to time LAMMPS on \
             a larger pile, export a run with `forcechain export-lammps`",
            args.grains
        )));
    }
    if let Some(cmd) = &args.lammps {
        crate::bench_lammps::check(cmd)?;
    }
    let spec = base_spec(args)?;
    let dir = args.cache.join(format!("pile-{:08x}", spec.fingerprint()));
    // a pile cached by an older checkpoint format is rebuilt
    let ready =
        dir.join("run.json").exists() && checkpoint::version(&dir) == Some(checkpoint::VERSION);
    if !ready {
        if args.verbose {
            eprintln!(
                "building the bench pile: {} grains, μ = {}, {} s simulated, cached in {}",
                spec.grains.count,
                args.friction,
                args.settle_time,
                dir.display()
            );
        }
        run(
            &spec,
            &RunOptions {
                out: dir.clone(),
                resume: false,
                quiet: !args.verbose,
                stop_after_steps: None,
                checkpoint_every: None,
                progress: None,
            },
        )?;
    }
    let lammps = match &args.lammps {
        Some(cmd) => Some((cmd.as_str(), crate::bench_lammps::prepare(&dir)?)),
        None => None,
    };
    let (mut ours, mut theirs) = (Vec::new(), Vec::new());
    for _ in 0..args.rounds.max(1) {
        ours.push(time_once(&spec, &dir, args)?);
        if let Some((cmd, lmp_dir)) = &lammps {
            theirs.push(crate::bench_lammps::time(cmd, lmp_dir, args.steps)?);
        }
    }
    let rates: Vec<f64> = ours.iter().map(|r| r.grain_steps_per_s).collect();
    let mut order: Vec<usize> = (0..ours.len()).collect();
    order.sort_by(|&a, &b| rates[a].total_cmp(&rates[b]));
    let mut result = ours.swap_remove(order[order.len() / 2]);
    result.rounds = rates.len();
    result.lammps = lammps.map(|(cmd, _)| {
        let l: Vec<f64> = theirs.iter().map(|t| t.grain_steps_per_s).collect();
        let ratios: Vec<f64> = rates.iter().zip(&l).map(|(a, b)| a / b).collect();
        LammpsSide {
            command: cmd.to_string(),
            processes: theirs.first().map_or(1, |t| t.processes),
            grain_steps_per_s: median(&l),
            grain_steps_per_s_rounds: l,
            ratio: median(&ratios),
            note: format!(
                "forcechain {} on {} thread(s) against LAMMPS pair granular hertz/material + \
                 tangential mindlin (no-slip, no M-D memory) + damping tsuji on 1 process, \
                 identical pile and time step",
                args.law,
                rayon::current_num_threads()
            ),
        }
    });
    result.grain_steps_per_s_rounds = rates;
    Ok(result)
}

/// The median of `v` (the upper one of an even count); 0 for none.
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s.get(s.len() / 2).copied().unwrap_or(0.0)
}

/// One timed round of the chosen law.
fn time_once(spec: &RunSpec, dir: &Path, args: &BenchArgs) -> Result<BenchResult, CliError> {
    match args.law.as_str() {
        "mindlin-no-slip" => time_law(MindlinNoSlip, spec, dir, args),
        "mindlin-deresiewicz-exact" => time_law(MindlinDeresiewiczExact, spec, dir, args),
        "linear-coulomb" => time_law(
            LinearCoulomb {
                stiffness: forcechain_core::contact::tangential::LinearStiffness::HertzAtOverlap(
                    spec.contact.linear_reference_overlap,
                ),
            },
            spec,
            dir,
            args,
        ),
        _ => time_law(MindlinDeresiewicz, spec, dir, args),
    }
}

/// `copies` copies of a periodic pile side by side, ids copy-major.
pub fn tile<H: Copy + Default + PartialEq>(
    s: &WorldState<H>,
    width: f64,
    copies: usize,
) -> WorldState<H> {
    let n = s.particles.len();
    let mut out = WorldState {
        particles: Default::default(),
        pairs: Default::default(),
        walls: Default::default(),
        ref_x: Vec::with_capacity(n * copies),
        ref_y: Vec::with_capacity(n * copies),
        step: s.step,
    };
    let p = &s.particles;
    let q = &mut out.particles;
    // exact capacities: growing by doubling would briefly hold two copies
    let total = n * copies;
    for col in [
        &mut q.x,
        &mut q.y,
        &mut q.vx,
        &mut q.vy,
        &mut q.omega,
        &mut q.radius,
        &mut q.mass,
        &mut q.inv_mass,
        &mut q.inv_inertia,
        &mut q.fx,
        &mut q.fy,
        &mut q.torque,
    ] {
        col.reserve_exact(total);
    }
    for c in 0..copies {
        let shift = c as f64 * width;
        q.x.extend(p.x.iter().map(|x| x + shift));
        q.y.extend_from_slice(&p.y);
        q.vx.extend_from_slice(&p.vx);
        q.vy.extend_from_slice(&p.vy);
        q.omega.extend_from_slice(&p.omega);
        q.radius.extend_from_slice(&p.radius);
        q.mass.extend_from_slice(&p.mass);
        q.inv_mass.extend_from_slice(&p.inv_mass);
        q.inv_inertia.extend_from_slice(&p.inv_inertia);
        q.fx.extend_from_slice(&p.fx);
        q.fy.extend_from_slice(&p.fy);
        q.torque.extend_from_slice(&p.torque);
        out.ref_x.extend(s.ref_x.iter().map(|x| x + shift));
        out.ref_y.extend_from_slice(&s.ref_y);
        out.walls
            .keys
            .extend(s.walls.keys.iter().map(|&i| i + (c * n) as u32));
        out.walls.history.extend_from_slice(&s.walls.history);
        out.walls.force.extend_from_slice(&s.walls.force);
    }
    // Pairs: a pair closer through the seam connects to the neighbouring copy.
    // Swapping i and j keeps the history valid (n and t both flip). Keys are
    // sorted through an index, so that no second copy of the table is held.
    let m = s.pairs.keys.len();
    let key_of = |e: usize| -> ((u32, u32), bool) {
        let (c, k) = (e / m, e % m);
        let (i, j) = s.pairs.keys[k];
        let dx = p.x[j as usize] - p.x[i as usize];
        let cj = if dx > 0.5 * width {
            (c + copies - 1) % copies
        } else if dx < -0.5 * width {
            (c + 1) % copies
        } else {
            c
        };
        let (a, b) = ((c * n) as u32 + i, (cj * n) as u32 + j);
        if a < b {
            ((a, b), false)
        } else {
            ((b, a), true)
        }
    };
    let mut order: Vec<u32> = (0..(m * copies) as u32).collect();
    order.sort_unstable_by_key(|&e| key_of(e as usize).0);
    out.pairs.keys = order.iter().map(|&e| key_of(e as usize).0).collect();
    out.pairs.history = order
        .iter()
        .map(|&e| s.pairs.history[e as usize % m])
        .collect();
    out.pairs.force = order
        .iter()
        .map(|&e| {
            let mut f = s.pairs.force[e as usize % m];
            if key_of(e as usize).1 {
                f.nx = -f.nx;
                f.ny = -f.ny;
            }
            f
        })
        .collect();
    out
}

fn time_law<L: TangentialLaw>(
    law: L,
    spec: &RunSpec,
    dir: &Path,
    args: &BenchArgs,
) -> Result<BenchResult, CliError> {
    let c: Payload<L::History> = checkpoint::read(dir, spec.fingerprint())?;
    let base = c.world.particles.len();
    let copies = args.grains.div_ceil(base).max(1);
    let (mut domain, settings, _) = build(spec);
    let width = spec.domain.width;
    domain.width = Some(width * copies as f64);
    let state = if copies > 1 {
        tile(&c.world, width, copies)
    } else {
        c.world
    };
    let mut world = World::from_state(law, domain, settings, state);
    world.compute_forces(0.0);
    let contacts = world.diagnostics().contacts;
    let rebuilds0 = world.rebuilds;
    let cpu0 = process_cpu_ns();
    let t0 = Instant::now();
    // in blocks of BLOCK_STEPS steps (the same bits as one advance), each timed
    let mut blocks = Vec::new();
    let mut left = args.steps;
    while left > 0 {
        let k = left.min(BLOCK_STEPS);
        let b0 = Instant::now();
        world.advance(k);
        blocks.push(k as f64 / b0.elapsed().as_secs_f64().max(1e-12));
        left -= k;
    }
    let wall = t0.elapsed().as_secs_f64();
    let cpu = process_cpu_ns().saturating_sub(cpu0) as f64 * 1e-9;
    let grains = world.particles.mobile_count();
    Ok(BenchResult {
        grain_steps_per_s: grains as f64 * args.steps as f64 / wall,
        ns_per_contact: wall * 1e9 / (args.steps as f64 * contacts.max(1) as f64),
        contacts,
        threads: rayon::current_num_threads(),
        grains,
        steps: args.steps,
        wall_s: wall,
        cpu_s: cpu,
        grain_steps_per_cpu_s: if cpu > 0.0 {
            grains as f64 * args.steps as f64 / cpu
        } else {
            0.0
        },
        rebuilds: world.rebuilds - rebuilds0,
        law: L::NAME.to_string(),
        friction: args.friction,
        dt_s: settings.dt,
        peak_rss_bytes_per_grain: proc_status_bytes("VmHWM:") as f64 / world.particles.len() as f64,
        rss_bytes_per_grain: proc_status_bytes("VmRSS:") as f64 / world.particles.len() as f64,
        candidate_pairs_per_grain: world.pairs.keys.len() as f64 / world.particles.len() as f64,
        simd: forcechain_core::contact::tangential::Isa::detect()
            .name()
            .to_string(),
        grain_steps_per_s_block_median: median(&blocks) * grains as f64,
        rounds: 1,
        grain_steps_per_s_rounds: Vec::new(),
        lammps: None,
    })
}

/// Steps of each separately timed block of a round.
pub const BLOCK_STEPS: u64 = 100;

/// CPU time (ns) the process's threads have run so far: the sum of the first
/// field of /proc/self/task/*/schedstat; 0 where that is unavailable.
pub fn process_cpu_ns() -> u64 {
    let Ok(tasks) = std::fs::read_dir("/proc/self/task") else {
        return 0;
    };
    tasks
        .filter_map(|t| std::fs::read_to_string(t.ok()?.path().join("schedstat")).ok())
        .filter_map(|s| s.split_whitespace().next()?.parse::<u64>().ok())
        .sum()
}

/// A memory line of /proc/self/status (`VmHWM:` peak, `VmRSS:` current) in bytes; 0 if unknown.
pub fn proc_status_bytes(key: &str) -> u64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines().find(|l| l.starts_with(key)).and_then(|l| {
                l.split_whitespace()
                    .nth(1)
                    .and_then(|v| v.parse::<u64>().ok())
            })
        })
        .map(|kb| kb * 1024)
        .unwrap_or(0)
}
