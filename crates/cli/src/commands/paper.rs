//! `forcechain paper -o DIR`: the friction sweep of Sun & Wang (2008), whole or one cell
//! at a time (Slurm).

use forcechain_paper::preparation::ProtocolKeys;
use forcechain_paper::{cells, slurm, PaperArgs};
use forcechain_run::error::RunError;
use std::path::PathBuf;

/// The paper's friction sweep end to end: runs, analyses, summary and an HTML report.
#[derive(clap::Args)]
pub struct Args {
    /// Output directory (reused: finished piles are not recomputed).
    #[arg(short, long)]
    out: PathBuf,
    /// Grains per pile.
    #[arg(long, default_value_t = 12000)]
    grains: usize,
    /// Friction values, comma-separated.
    #[arg(long, value_delimiter = ',', default_values_t = forcechain_paper::DEFAULT_FRICTION)]
    friction: Vec<f64>,
    /// Seeds per μ (an ensemble, reported as mean ± spread).
    #[arg(long, default_value_t = 1)]
    seeds: u64,
    /// Tangential law.
    #[arg(long, default_value = "mindlin-deresiewicz")]
    tangential: String,
    /// Piles run at once, the cores shared among them (default: one per core, each on one
    /// thread, as measured fastest: docs/results.md). Results do not depend on it.
    #[arg(long)]
    jobs: Option<usize>,
    /// Wall-clock seconds between checkpoints of each pile.
    #[arg(long, default_value_t = 60.0)]
    checkpoint_every: f64,
    /// Deposition protocol: lattice, rain or gas (`[deposit] protocol`, its keys at their defaults).
    #[arg(long, default_value = "lattice")]
    protocol: String,
    /// Cundall local damping γ of the settling (`[settle] local_damping`, as in `config default`); 0: the undamped run.
    #[arg(long, default_value_t = forcechain_run::config::protocol::DEFAULT_LOCAL_DAMPING)]
    local_damping: f64,
    /// When the damped phase starts: arrest (the default configuration's) or release (`[settle] damping_start`).
    #[arg(long)]
    damping_start: Option<String>,
    /// With arrest: the mean kinetic energy per grain, in m g d, that marks the arrest (`[settle] arrest_kinetic`; default: the default configuration's).
    #[arg(long)]
    arrest_kinetic: Option<f64>,
    /// Floor: flat, rough (a row of fixed grains) or none (`[domain] floor`; default flat).
    #[arg(long)]
    floor: Option<String>,
    /// Rough floor's grain diameter in d (`[floor] roughness`; default 1).
    #[arg(long)]
    roughness: Option<f64>,
    /// Rain: drop height above the pile's local top, in d (`[deposit] drop_height`; default 1).
    #[arg(long)]
    drop_height: Option<f64>,
    /// Rain: entry speed downwards, m/s (`[deposit] entry_speed`; default 0).
    #[arg(long)]
    entry_speed: Option<f64>,
    /// Rain: grains per second per metre of width (`[deposit] rate`; default 8000).
    #[arg(long)]
    rain_rate: Option<f64>,
    /// Gas: initial area fraction (`[deposit] gas_fraction`; default 0.34).
    #[arg(long)]
    gas_fraction: Option<f64>,
    /// Recompute every analysis (settled piles are still reused), e.g. after an upgrade.
    #[arg(long)]
    reanalyze: bool,
    /// Threads per pile (default: the cores shared among the --jobs piles).
    #[arg(long)]
    threads: Option<usize>,
    /// Print the sweep's cells (cell, mu, seed, law, protocol, dir; mu outer, seed inner) and exit.
    #[arg(long, conflicts_with_all = ["cell", "gather", "emit_slurm"])]
    list_cells: bool,
    /// Run only cell K of --list-cells (its pile and analysis), into the same layout; no summary.
    #[arg(long, value_name = "K", conflicts_with_all = ["gather", "emit_slurm"])]
    cell: Option<usize>,
    /// Only gather: summary.json, summary.csv and the report from finished cells; runs no pile.
    #[arg(long, conflicts_with = "emit_slurm")]
    gather: bool,
    /// Write an sbatch script (a job array, one task per cell, and a gather job) to FILE and exit.
    #[arg(long, value_name = "FILE")]
    emit_slurm: Option<PathBuf>,
    /// An sbatch option for --emit-slurm, KEY=VALUE (e.g. partition=short, time=02:00:00); repeatable.
    #[arg(long, value_name = "KEY=VALUE", requires = "emit_slurm")]
    slurm_opt: Vec<String>,
    /// No progress on stderr.
    #[arg(short, long)]
    quiet: bool,
    /// Set a key of every pile's configuration, e.g. `--set material.restitution=0.3`
    /// (repeatable; applied after the options above; checked as a file is).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
}

/// Checks the sweep's settings, then lists its cells, writes its Slurm script, runs one
/// cell, gathers, or runs the whole sweep.
pub fn main(a: Args) -> Result<(), RunError> {
    let args = PaperArgs {
        out: a.out.clone(),
        grains: a.grains,
        friction: a.friction,
        seeds: a.seeds,
        tangential: a.tangential,
        jobs: a.jobs.unwrap_or_else(forcechain_paper::default_jobs),
        threads: a.threads,
        checkpoint_every: a.checkpoint_every,
        protocol: a.protocol,
        local_damping: a.local_damping,
        keys: ProtocolKeys {
            floor: a.floor,
            roughness: a.roughness,
            drop_height: a.drop_height,
            entry_speed: a.entry_speed,
            rain_rate: a.rain_rate,
            gas_fraction: a.gas_fraction,
            damping_start: a.damping_start,
            arrest_kinetic: a.arrest_kinetic,
        },
        reanalyze: a.reanalyze,
        quiet: a.quiet,
        sets: a.sets,
    };
    args.check()?;
    if a.list_cells {
        print!("{}", cells::listing(&args));
    } else if let Some(file) = a.emit_slurm {
        let n = slurm::emit(&args, &file, &a.slurm_opt)?;
        if !a.quiet {
            let f = file.display();
            eprintln!("{f}: {n} cells; submit with: bash {f}");
        }
    } else if let Some(k) = a.cell {
        forcechain_paper::run_cell(&args, k)?;
    } else {
        if a.gather {
            forcechain_paper::gather(&args)?;
        } else {
            forcechain_paper::paper(&args)?;
        }
        if !a.quiet {
            eprintln!("report: {}", a.out.join("report/index.html").display());
        }
    }
    Ok(())
}
