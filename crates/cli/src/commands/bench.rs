//! `forcechain bench`: the engine's throughput on a dense cached pile, as one JSON line.

use forcechain_run::bench::{bench, BenchArgs};
use forcechain_run::error::RunError;
use std::path::PathBuf;

/// Throughput on a dense pile (built once from a seed, then cached); prints one JSON line.
#[derive(clap::Args)]
pub struct Args {
    /// Grains (above 12000: whole copies of the 12000-grain base pile, tiled in x).
    #[arg(long, default_value_t = 12000)]
    grains: usize,
    /// Steps to time.
    #[arg(long, default_value_t = 2000)]
    steps: u64,
    /// Threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Friction μ of the pile.
    #[arg(long, default_value_t = 0.5)]
    friction: f64,
    /// Tangential law.
    #[arg(long, default_value = "mindlin-deresiewicz")]
    tangential: String,
    /// Deposition seed of the pile.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Simulated settling time of the base pile (s).
    #[arg(long, default_value_t = 0.6)]
    settle_time: f64,
    /// Cache of base piles (default: $CARGO_TARGET_DIR or ./target, then forcechain-bench).
    #[arg(long)]
    cache: Option<PathBuf>,
    /// Report the pile build on stderr.
    #[arg(short, long)]
    verbose: bool,
    /// Timed rounds; the JSON line reports the median round and every round's throughput.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
    rounds: u64,
    /// Also time LAMMPS (1 process) on the identical pile in the same rounds
    /// (base pile only, at most 12000 grains); adds "lammps" with the ratio.
    #[arg(long)]
    lammps: bool,
    /// The LAMMPS binary for --lammps.
    #[arg(long, default_value = "lmp")]
    lammps_cmd: String,
    /// Also time this tangential law (on its own pile) in the same process, the
    /// two laws' piles advanced in alternating 100-step blocks, so that the load
    /// of other processes falls on both alike; adds "against" with the ratios.
    #[arg(long)]
    against: Option<String>,
    /// Rolling resistance: the `epsd` law with this μ_r on the grains and the floor
    /// (its own pile, settled with it); with --lammps, LAMMPS runs `rolling sds`.
    #[arg(long)]
    rolling_friction: Option<f64>,
    /// Cohesion: DMT with this work of adhesion w (J/m²) at every contact (its own pile,
    /// settled with it); with --lammps, LAMMPS runs `dmt`.
    #[arg(long)]
    surface_energy: Option<f64>,
    /// A sheared bi-periodic cell instead of the pile: 50:50 bidisperse grains (ratio 1.4)
    /// compressed from φ 0.42 to 0.81 while sheared at γ̇ = 2/s over the settling time,
    /// sheared 0.4 s more at that size to a steady flow, then timed under that Lees–Edwards
    /// shear (at most 12000 grains).
    #[arg(long)]
    cell: bool,
    /// The pile of the cell's mixture: 50:50 bidisperse grains, ratio 1.4 (its own pile),
    /// to hold --cell's cost per contact against a pile of the same grains.
    #[arg(long)]
    bidisperse: bool,
    /// With --cell: also time the pile of the cell's mixture (--bidisperse) in the same
    /// process, the two advanced in alternating 100-step blocks so that the load of
    /// other processes falls on both alike; adds "against" with the cell's cost per
    /// contact over the pile's.
    #[arg(long)]
    against_pile: bool,
    /// A refilled flat silo instead of the pile: the pile's box between side walls, its
    /// floor two segments with an outlet 10 d wide, the grains that leave put back at the
    /// top, discharging over the settling time; timed against the static pile of as many
    /// grains in alternating 100-step blocks (at most 12000 grains); adds "against" with
    /// the discharge's throughput over the pile's.
    #[arg(long)]
    silo: bool,
}

/// Times the pile (and LAMMPS or a second law in the same rounds) and prints the JSON.
pub fn main(a: Args) -> Result<(), RunError> {
    super::set_threads(a.threads)?;
    let cache = a.cache.unwrap_or_else(|| {
        std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| PathBuf::from("target"))
            .join("forcechain-bench")
    });
    let r = bench(&BenchArgs {
        grains: a.grains,
        steps: a.steps,
        friction: a.friction,
        law: a.tangential,
        seed: a.seed,
        settle_time: a.settle_time,
        cache,
        verbose: a.verbose,
        rounds: a.rounds as usize,
        lammps: a.lammps.then_some(a.lammps_cmd),
        against: a.against,
        rolling_friction: a.rolling_friction,
        surface_energy: a.surface_energy,
        cell: a.cell,
        bidisperse: a.bidisperse,
        against_pile: a.against_pile,
        silo: a.silo,
    })?;
    println!("{}", serde_json::to_string(&r).unwrap_or_default());
    Ok(())
}
