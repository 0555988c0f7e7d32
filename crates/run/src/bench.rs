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
use crate::config::edit::Edit;
use crate::config::RunSpec;
use crate::error::RunError;
use crate::run::{build, run, with_law, RunOptions};
use forcechain_core::contact::registry::WithTangential;
use forcechain_core::{TangentialLaw, World, WorldState};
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
    /// A second tangential law to time in the same process (on its own pile),
    /// the two piles advanced in alternating blocks of [`BLOCK_STEPS`] steps.
    pub against: Option<String>,
    /// With Some(μ_r): the `epsd` rolling law with that μ_r (grains and floor).
    pub rolling_friction: Option<f64>,
    /// With Some(w): DMT cohesion with that work of adhesion (J/m²).
    pub surface_energy: Option<f64>,
    /// A bi-periodic cell instead of the pile: 50:50 bidisperse (ratio 1.4), filled by
    /// the gas at φ 0.42, compressed to φ 0.81 while sheared at [`CELL_SHEAR_RATE`] over
    /// the settling time, sheared [`CELL_STEADY_TIME`] more at that size, then timed under
    /// that Lees–Edwards shear.
    pub cell: bool,
    /// The pile of the cell's mixture: 50:50 bidisperse grains (ratio 1.4, the small ones
    /// of the default diameter), so that a cell's cost per contact can be held against a
    /// pile of the same grains.
    pub bidisperse: bool,
    /// With `cell`: also time the pile of the cell's mixture (`bidisperse`) in the same
    /// process, the cell and the pile advanced in alternating blocks of
    /// [`BLOCK_STEPS`] steps, for the cell's cost per contact against the pile's.
    pub against_pile: bool,
    /// A refilled flat silo discharging through an outlet [`SILO_OUTLET_D`] d wide instead
    /// of the pile, timed against the static pile of as many grains in the same process
    /// (alternating blocks), for the discharge's throughput against the pile's.
    pub silo: bool,
}

/// The outlet of the `--silo` bench, in d.
pub const SILO_OUTLET_D: f64 = 10.0;
/// How long the `--silo` bench's silo discharges after the settling time before it is
/// timed (s): the released lattice collapses over the first few tenths of a second (grains
/// at 2 m/s at 0.6 s), and the timed steps should be those of a steady discharge.
const SILO_STEADY_TIME: f64 = 0.6;

/// The build protocol of the cached piles, part of the cache's directory names: raised
/// when a change of the deposits or the engine gives the same configuration another
/// pile (2: the cell's gas numbered bottom-up; 3: the cell sheared at its final size before
/// it is timed), so that no bench times a pile an older
/// binary built.
const PILE_PROTOCOL: u32 = 3;

/// The shear rate γ̇ of the `--cell` bench (1/s).
pub const CELL_SHEAR_RATE: f64 = 2.0;
/// The area fraction the `--cell` bench's gas starts from and the one it is compressed to.
const CELL_PHI: [f64; 2] = [0.42, 0.81];
/// How long the `--cell` bench's cell is sheared at its final size before it is timed (s):
/// the compression leaves the grains agitated (non-affine speeds of 11 γ̇ d at the median
/// when timed at once), and the timed steps should be those of steady shear.
const CELL_STEADY_TIME: f64 = 0.4;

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
    /// μ_r of the `epsd` rolling law benched (with `--rolling-friction`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rolling_friction: Option<f64>,
    /// w of the DMT cohesion benched (with `--surface-energy`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub surface_energy: Option<f64>,
    /// γ̇ of the sheared bi-periodic cell benched (with `--cell`, 1/s).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cell_shear_rate: Option<f64>,
    /// Whether the pile is the cell's 50:50 bidisperse mixture (with `--bidisperse`).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub bidisperse: bool,
    /// D/d of the refilled silo benched (with `--silo`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub silo_outlet_d: Option<f64>,
    /// A second law timed in the same process and rounds (with `--against`);
    /// this line's other fields are then the first law's from the same blocks.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub against: Option<AgainstSide>,
}

/// A second tangential law timed beside the first in one process: the two
/// laws' piles advanced in alternating blocks of [`BLOCK_STEPS`] steps (which of
/// the two goes first alternating too), so that the load of other processes on a
/// shared machine falls on both alike, and their ratio means something where
/// rounds of separate processes differ by tens of per cent.
#[derive(Clone, Debug, Serialize)]
pub struct AgainstSide {
    /// The second law.
    pub law: String,
    /// Whether the second side is the pile of the cell's mixture (`--against-pile`;
    /// the first is then the sheared cell, both with the same law).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub bidisperse: bool,
    /// Contacts in force on its pile at the start of the timed steps.
    pub contacts: usize,
    /// Its neighbour-list pairs (within the skin) per grain, as `candidate_pairs_per_grain`.
    pub candidate_pairs_per_grain: f64,
    /// Its wall time per step per contact (ns), over its blocks.
    pub ns_per_contact: f64,
    /// Its CPU time per step per contact (ns), over its blocks.
    pub ns_per_contact_cpu: f64,
    /// The median over its blocks of their wall time per step per contact (ns).
    pub ns_per_contact_block_median: f64,
    /// The first law's `ns_per_contact` over the second's: by wall time, by CPU
    /// time, and by block medians (the median round's for each).
    pub ratio: f64,
    /// As `ratio`, by CPU time.
    pub ratio_cpu: f64,
    /// As `ratio`, by the block medians.
    pub ratio_block_median: f64,
    /// Every round's `ratio_block_median`, in order.
    pub ratio_block_median_rounds: Vec<f64>,
    /// The second side's median over its blocks of grain-steps per second.
    pub grain_steps_per_s_block_median: f64,
    /// The first side's `grain_steps_per_s_block_median` over the second's (the median
    /// round's): with `--silo`, the discharge's throughput against the static pile's.
    pub throughput_ratio: f64,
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
pub fn base_spec(args: &BenchArgs) -> Result<RunSpec, RunError> {
    let n = args.grains.min(BASE_GRAINS);
    let width = (0.25 * n as f64 / BASE_GRAINS as f64).max(10.0 * 2.5e-3);
    // the undamped laws to a fixed time: no settling aid, no stop rule
    let mut edit = Edit::default_config();
    edit.set("grains", "count", n as i64)
        .set("grains", "seed", args.seed as i64)
        .set("material", "friction", args.friction)
        .set("contact", "tangential", args.law.as_str())
        .set("domain", "width", width)
        .set("time", "max_time", args.settle_time)
        .set("time", "stop", "max_time")
        .remove_table("settle");
    if let Some(mu_r) = args.rolling_friction {
        edit.set("contact", "rolling", "epsd")
            .set("material", "rolling_friction", mu_r);
    }
    if let Some(w) = args.surface_energy {
        edit.set("contact", "cohesion", "dmt")
            .set("material", "surface_energy", w);
    }
    if args.bidisperse && !args.cell {
        edit.set("grains", "distribution", "bidisperse")
            .set("grains", "size_ratio", 1.4)
            .set("grains", "large_fraction", 0.5);
    }
    if args.cell {
        // a square cell whose gas fills CELL_PHI[0] with the bidisperse mixture's mean
        // disc area (d = 2.5 mm small, 3.5 mm large, 50:50)
        let d = 2.5e-3;
        let mean_area = std::f64::consts::PI / 4.0 * d * d * 0.5 * (1.0 + 1.4 * 1.4);
        let side = (n as f64 * mean_area / CELL_PHI[0]).sqrt();
        let rate = -0.5 * (CELL_PHI[1] / CELL_PHI[0]).ln() / args.settle_time;
        edit.set("grains", "distribution", "bidisperse")
            .set("grains", "size_ratio", 1.4)
            .set("grains", "large_fraction", 0.5)
            .set("deposit", "protocol", "gas")
            .set("domain", "periodic_y", true)
            .set("domain", "width", side)
            .set("domain", "height", side)
            .set("domain", "floor", "none")
            .set("domain", "gravity", 0.0)
            .set("cell", "strain_rate", rate)
            .set("cell", "phi", CELL_PHI[1])
            .set("cell", "shear_rate", CELL_SHEAR_RATE)
            .set("time", "max_time", args.settle_time + CELL_STEADY_TIME);
    }
    let mut text = edit.text();
    if args.silo {
        // the pile's box between side walls, its floor two segments with the outlet in the
        // middle, refilled: the discharge after the lattice's fall, over the settling time
        let d = 2.5e-3;
        // at least three outlets wide
        let width = width.max(3.0 * SILO_OUTLET_D * d);
        let (l, r) = (
            0.5 * (width - SILO_OUTLET_D * d),
            0.5 * (width + SILO_OUTLET_D * d),
        );
        let mut e = Edit::parse(&text).map_err(|e| RunError::Usage(e.to_string()))?;
        e.set("domain", "width", width)
            .set("domain", "floor", "none")
            .set("domain", "sides", "walls")
            .set("time", "max_time", args.settle_time + SILO_STEADY_TIME);
        text = e.text()
            + &format!(
                "\n[[wall]]\nfrom = [0.0, 0.0]\nto = [{l}, 0.0]\n\n[[wall]]\nfrom = [{r}, 0.0]\n\
                 to = [{width}, 0.0]\n\n[outflow]\nbelow = {}\nreinsert = true\n",
                -3.0 * d
            );
    }
    RunSpec::from_str(&text, Path::new("<bench pile>"))
}

/// Runs the bench.
pub fn bench(args: &BenchArgs) -> Result<BenchResult, RunError> {
    if args.cell && args.grains > BASE_GRAINS {
        return Err(RunError::Usage(format!(
            "--cell benches one cell of at most {BASE_GRAINS} grains (asked {}): cells are not tiled",
            args.grains
        )));
    }
    if args.lammps.is_some() && args.grains > BASE_GRAINS {
        return Err(RunError::Usage(format!(
            "--lammps times the base pile only: --grains must be at most {BASE_GRAINS} (asked \
             {}), since larger piles are tiled in memory and never written; to time LAMMPS on \
             a larger pile, export a run with `forcechain export-lammps`",
            args.grains
        )));
    }
    if args.silo {
        if args.cell
            || args.bidisperse
            || args.against_pile
            || args.lammps.is_some()
            || args.against.is_some()
            || args.grains > BASE_GRAINS
        {
            return Err(RunError::Usage(format!(
                "--silo times a refilled silo of at most {BASE_GRAINS} grains against the \
                 static pile of as many: not with --cell, --bidisperse, --against-pile, \
                 --lammps or --against (asked {} grains)",
                args.grains
            )));
        }
        let second = BenchArgs {
            silo: false,
            ..args.clone()
        };
        return bench_against(args, &second);
    }
    if args.against_pile {
        if !args.cell || args.lammps.is_some() || args.against.is_some() {
            return Err(RunError::Usage(
                "--against-pile times the sheared cell against the pile of its mixture: it \
                 needs --cell, and not --lammps or --against"
                    .into(),
            ));
        }
        let second = BenchArgs {
            cell: false,
            bidisperse: true,
            ..args.clone()
        };
        return bench_against(args, &second);
    }
    if let Some(other) = &args.against {
        if args.lammps.is_some() {
            return Err(RunError::Usage(
                "--against and --lammps cannot be combined: time LAMMPS and the second law \
                 in separate benches"
                    .into(),
            ));
        }
        let second = BenchArgs {
            law: other.to_string(),
            ..args.clone()
        };
        return bench_against(args, &second);
    }
    if let Some(cmd) = &args.lammps {
        crate::bench_lammps::check(cmd)?;
    }
    let (spec, dir) = ready_pile(args)?;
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
    let ours_laws = format!(
        "{}{}{}",
        args.law,
        if args.rolling_friction.is_some() {
            " + rolling epsd"
        } else {
            ""
        },
        if args.surface_energy.is_some() {
            " + dmt"
        } else {
            ""
        },
    );
    let (normal, rolling) = (
        if args.surface_energy.is_some() {
            "dmt"
        } else {
            "hertz/material"
        },
        if args.rolling_friction.is_some() {
            " + rolling sds"
        } else {
            ""
        },
    );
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
                "forcechain {ours_laws} on {} thread(s) against LAMMPS pair granular {normal} + \
                 tangential mindlin (no-slip, no M-D memory) + damping tsuji{rolling} on 1 \
                 process, identical pile and time step",
                rayon::current_num_threads(),
            ),
        }
    });
    result.grain_steps_per_s_rounds = rates;
    Ok(result)
}

/// The configuration and cache directory of the base pile of `args` (its law,
/// μ, seed and size), building the pile first unless it is cached.
fn ready_pile(args: &BenchArgs) -> Result<(RunSpec, PathBuf), RunError> {
    let spec = base_spec(args)?;
    let dir = args
        .cache
        .join(format!("pile-{:08x}-p{PILE_PROTOCOL}", spec.fingerprint()));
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
                from: None,
            },
        )?;
    }
    Ok((spec, dir))
}

/// `--against` and `--against-pile`: both piles (of the two laws, or the cell and the
/// pile of its mixture) timed in alternating blocks in this process.
fn bench_against(args: &BenchArgs, second_args: &BenchArgs) -> Result<BenchResult, RunError> {
    let (spec_a, dir_a) = ready_pile(args)?;
    let (spec_b, dir_b) = ready_pile(second_args)?;
    let mut rounds = Vec::new();
    for _ in 0..args.rounds.max(1) {
        let mut a = load_timed(&spec_a, &dir_a, args)?;
        let mut b = load_timed(&spec_b, &dir_b, second_args)?;
        let mut sides = [Side::default(), Side::default()];
        let mut left = args.steps;
        let mut block = 0;
        while left > 0 {
            let k = left.min(BLOCK_STEPS);
            for which in [block % 2, 1 - block % 2] {
                let w: &mut dyn Timed = if which == 0 { &mut *a } else { &mut *b };
                sides[which].time(w, k)?;
            }
            block += 1;
            left -= k;
        }
        rounds.push((a.result(&sides[0], args), b.result(&sides[1], second_args)));
    }
    // ns per contact from a rate of grain-steps per second
    let ns = |r: &BenchResult, rate: f64| {
        1e9 * r.grains as f64 / (rate.max(1e-300) * r.contacts.max(1) as f64)
    };
    let ns_cpu = |r: &BenchResult| ns(r, r.grain_steps_per_cpu_s);
    let ns_block = |r: &BenchResult| ns(r, r.grain_steps_per_s_block_median);
    let ratios: Vec<f64> = rounds
        .iter()
        .map(|(a, b)| ns_block(a) / ns_block(b))
        .collect();
    // the round of the median ratio
    let mut order: Vec<usize> = (0..rounds.len()).collect();
    order.sort_by(|&x, &y| ratios[x].total_cmp(&ratios[y]));
    let (mut first, second) = rounds.swap_remove(order[order.len() / 2]);
    first.rounds = ratios.len();
    first.against = Some(AgainstSide {
        law: second.law.clone(),
        bidisperse: second_args.bidisperse && !second_args.cell,
        contacts: second.contacts,
        candidate_pairs_per_grain: second.candidate_pairs_per_grain,
        ns_per_contact: second.ns_per_contact,
        ns_per_contact_cpu: ns_cpu(&second),
        ns_per_contact_block_median: ns_block(&second),
        ratio: first.ns_per_contact / second.ns_per_contact,
        ratio_cpu: ns_cpu(&first) / ns_cpu(&second),
        ratio_block_median: ns_block(&first) / ns_block(&second),
        ratio_block_median_rounds: ratios,
        grain_steps_per_s_block_median: second.grain_steps_per_s_block_median,
        throughput_ratio: first.grain_steps_per_s_block_median
            / second.grain_steps_per_s_block_median.max(1e-300),
    });
    Ok(first)
}

/// Wall and CPU time of one pile's blocks in an alternating bench.
#[derive(Default)]
struct Side {
    wall: f64,
    cpu: f64,
    blocks: Vec<f64>,
}

impl Side {
    /// Advances `w` by `k` steps, timed.
    fn time(&mut self, w: &mut dyn Timed, k: u64) -> Result<(), RunError> {
        let (c0, t0) = (process_cpu_ns(), Instant::now());
        w.advance(k)?;
        let dt = t0.elapsed().as_secs_f64().max(1e-12);
        self.cpu += process_cpu_ns().saturating_sub(c0) as f64 * 1e-9;
        self.wall += dt;
        self.blocks.push(k as f64 / dt);
        Ok(())
    }
}

/// A bench pile of any law, advanced block by block.
trait Timed {
    /// Advances `k` steps.
    fn advance(&mut self, k: u64) -> Result<(), RunError>;
    /// The bench line of the blocks timed in `side`.
    fn result(&self, side: &Side, args: &BenchArgs) -> BenchResult;
}

/// A loaded pile and what it held before the timed steps.
struct Loaded<L: TangentialLaw> {
    world: World<L>,
    contacts: usize,
    rebuilds0: u64,
    dt: f64,
    /// A silo's outflow and the steps between its checks (exits and reinsertions at
    /// every check, as in a run).
    outflow: Option<(crate::outflow::Outflow, u64)>,
}

impl<L: TangentialLaw> Timed for Loaded<L> {
    // `u64::is_multiple_of` is newer than the workspace's rust-version (1.85)
    #[allow(clippy::manual_is_multiple_of)]
    fn advance(&mut self, k: u64) -> Result<(), RunError> {
        let Some((o, every)) = &mut self.outflow else {
            self.world.advance(k);
            return Ok(());
        };
        let mut left = k;
        while left > 0 {
            if self.world.step % *every == 0 {
                o.at_check(&mut self.world)?;
            }
            let n = left.min(*every - self.world.step % *every);
            self.world.advance(n);
            left -= n;
        }
        Ok(())
    }

    fn result(&self, side: &Side, args: &BenchArgs) -> BenchResult {
        let world = &self.world;
        let grains = world.particles.mobile_count();
        let steps = args.steps;
        BenchResult {
            grain_steps_per_s: grains as f64 * steps as f64 / side.wall.max(1e-12),
            ns_per_contact: side.wall * 1e9 / (steps.max(1) as f64 * self.contacts.max(1) as f64),
            contacts: self.contacts,
            threads: rayon::current_num_threads(),
            grains,
            steps,
            wall_s: side.wall,
            cpu_s: side.cpu,
            grain_steps_per_cpu_s: if side.cpu > 0.0 {
                grains as f64 * steps as f64 / side.cpu
            } else {
                0.0
            },
            rebuilds: world.rebuilds - self.rebuilds0,
            law: L::NAME.to_string(),
            friction: args.friction,
            dt_s: self.dt,
            peak_rss_bytes_per_grain: proc_status_bytes("VmHWM:") as f64
                / world.particles.len() as f64,
            rss_bytes_per_grain: proc_status_bytes("VmRSS:") as f64 / world.particles.len() as f64,
            candidate_pairs_per_grain: world.pairs.keys.len() as f64 / world.particles.len() as f64,
            simd: forcechain_core::contact::tangential::Isa::detect()
                .name()
                .to_string(),
            grain_steps_per_s_block_median: median(&side.blocks) * grains as f64,
            rounds: 1,
            grain_steps_per_s_rounds: Vec::new(),
            lammps: None,
            against: None,
            rolling_friction: world
                .settings
                .rolling
                .map(|_| world.settings.material.rolling_friction),
            surface_energy: world.settings.cohesion.map(|c| match c {
                forcechain_core::contact::cohesion::Cohesion::Dmt { work } => work,
            }),
            cell_shear_rate: world.cell().map(|c| c.shear_rate),
            bidisperse: args.bidisperse && !args.cell,
            silo_outlet_d: self.outflow.as_ref().map(|_| SILO_OUTLET_D),
        }
    }
}

/// The cached pile of `args`'s law, loaded for timing.
fn load_timed(spec: &RunSpec, dir: &Path, args: &BenchArgs) -> Result<Box<dyn Timed>, RunError> {
    struct Load<'a>(&'a RunSpec, &'a Path, &'a BenchArgs);
    impl WithTangential for Load<'_> {
        type Output = Result<Box<dyn Timed>, RunError>;
        fn with<L: TangentialLaw>(self, law: L) -> Self::Output {
            Ok(Box::new(loaded(law, self.0, self.1, self.2)?))
        }
    }
    // the law of the bench pile's configuration, whose tangential is args.law
    with_law(spec, Load(spec, dir, args))?
}

/// The pile cached in `dir` (tiled to `args.grains`) as a world of `law`, its
/// forces computed.
fn loaded<L: TangentialLaw>(
    law: L,
    spec: &RunSpec,
    dir: &Path,
    args: &BenchArgs,
) -> Result<Loaded<L>, RunError> {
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
    if let Some([w, h]) = c.cell.size {
        // the cell as it ended, then at fixed size under its Lees–Edwards shear
        world.domain.width = Some(w);
        world.domain.height = Some(h);
        world.domain.motion.shift = c.cell.shift;
        let shear = c.cell.drive.map_or(0.0, |d| d.shear_rate);
        world.set_cell(Some(forcechain_core::cell::Cell::new(None, shear)));
        // a fresh cell state: fresh lists for its skin account
        world.rebuild();
    }
    if copies == 1 && !c.boundaries.walls.is_empty() {
        world.boundaries = c.boundaries;
    }
    world.compute_forces(0.0);
    // a silo's outflow, its logs in a scratch directory beside the cached silo
    let outflow = match &spec.outflow {
        Some(_) => {
            let logs = dir.join("bench-logs");
            std::fs::create_dir_all(&logs).map_err(|e| RunError::write(&logs, e))?;
            crate::outflow::Outflow::start(&logs, spec, None, &world)?
                .map(|o| (o, spec.time.check_every))
        }
        None => None,
    };
    let contacts = world.diagnostics().contacts;
    let rebuilds0 = world.rebuilds;
    Ok(Loaded {
        world,
        contacts,
        rebuilds0,
        dt: settings.dt,
        outflow,
    })
}

/// The median of `v` (the upper one of an even count); 0 for none.
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s.get(s.len() / 2).copied().unwrap_or(0.0)
}

/// One timed round of the chosen law, in blocks of [`BLOCK_STEPS`] steps (the
/// same bits as one advance), each timed.
fn time_once(spec: &RunSpec, dir: &Path, args: &BenchArgs) -> Result<BenchResult, RunError> {
    let mut w = load_timed(spec, dir, args)?;
    let mut side = Side::default();
    let (c0, t0) = (process_cpu_ns(), Instant::now());
    let mut left = args.steps;
    while left > 0 {
        let k = left.min(BLOCK_STEPS);
        side.time(&mut *w, k)?;
        left -= k;
    }
    // the round as a whole (its blocks and their bookkeeping)
    side.wall = t0.elapsed().as_secs_f64();
    side.cpu = process_cpu_ns().saturating_sub(c0) as f64 * 1e-9;
    Ok(w.result(&side, args))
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
