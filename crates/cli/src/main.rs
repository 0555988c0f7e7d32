//! forcechain: build static granular piles by DEM and study their force chains.

use clap::{Parser, Subcommand};
use forcechain::analyze_flags::{bad_flag, AnalyzeFlags};
use forcechain::config::{RunSpec, DEFAULT_TOML};
use forcechain::error::CliError;
use forcechain::run::{run, RunOptions};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "forcechain",
    version,
    about = "Static granular piles by DEM, and the force chains inside them"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Settle a pile described by a TOML configuration.
    Run {
        /// The configuration file (see `forcechain config default`).
        config: PathBuf,
        /// Output directory.
        #[arg(short, long)]
        out: PathBuf,
        /// Continue an interrupted run from DIR/checkpoint.bin.
        #[arg(long)]
        resume: bool,
        /// No progress bar and no warnings.
        #[arg(short, long)]
        quiet: bool,
        /// Threads for the force computation (default: all cores). Results do not depend on it.
        #[arg(long)]
        threads: Option<usize>,
        /// Testing aid: checkpoint and stop after this many steps.
        #[arg(long, hide = true)]
        stop_after_steps: Option<u64>,
    },
    /// Force-chain statistics, stress maps and figures of a saved pile (RUN_DIR of `run`,
    /// or LAMMPS dumps with --lammps-atoms and --lammps-pairs).
    Analyze {
        /// A run directory with grains.csv, contacts.csv and run.json.
        #[arg(required_unless_present = "lammps_atoms")]
        run_dir: Option<PathBuf>,
        /// LAMMPS `dump custom` of atoms with columns id x y radius (box x bounds = periodic width).
        #[arg(long, requires = "lammps_pairs", conflicts_with = "run_dir")]
        lammps_atoms: Option<PathBuf>,
        /// LAMMPS `dump local` of pairs: two atom-id columns (property/local patom1 patom2),
        /// then fx fy of compute pair/local (force on the first atom).
        #[arg(long, requires = "lammps_atoms")]
        lammps_pairs: Option<PathBuf>,
        /// Output directory (analysis.json, CSVs, PNG and SVG figures).
        #[arg(short, long)]
        out: PathBuf,
        /// f from the normal force only (default: the resultant |F| = √(F_n² + F_t²)).
        #[arg(long)]
        normal_only: bool,
        /// Number of f-bins.
        #[arg(long, default_value_t = 40)]
        bins: usize,
        /// Upper end of the f-bins (default: the largest f).
        #[arg(long)]
        f_max: Option<f64>,
        /// Stress cell size in mean diameters.
        #[arg(long, default_value_t = 10.0)]
        cell_size: f64,
        /// Layer height for the depth-normalised P(f) (pf_layer), in mean diameters.
        #[arg(long, default_value_t = 10.0)]
        pf_layer: f64,
        /// Spacing of the bins of P(f), the force-weighted P(f) and the per-grain force
        /// (log: bin 0 = [0, 10⁻² f_max], the others equal in ln f; p stays a density per unit f).
        #[arg(long, default_value = "linear", value_parser = ["linear", "log"])]
        pf_bins: String,
        /// μ of the pile, for the paper's curve on the pf_weighted figure (default: run.json's
        /// config.material.friction).
        #[arg(long)]
        friction: Option<f64>,
        /// Skip the figures.
        #[arg(long)]
        no_figures: bool,
        /// Print nothing but errors.
        #[arg(short, long)]
        quiet: bool,
    },
    /// The paper's friction sweep end to end: runs, analyses, summary and an HTML report.
    Paper {
        /// Output directory (reused: finished piles are not recomputed).
        #[arg(short, long)]
        out: PathBuf,
        /// Grains per pile.
        #[arg(long, default_value_t = 12000)]
        grains: usize,
        /// Friction values, comma-separated.
        #[arg(long, value_delimiter = ',', default_values_t = forcechain::paper::DEFAULT_FRICTION)]
        friction: Vec<f64>,
        /// Seeds per μ (an ensemble, reported as mean ± spread).
        #[arg(long, default_value_t = 1)]
        seeds: u64,
        /// Tangential law.
        #[arg(long, default_value = "mindlin-deresiewicz")]
        tangential: String,
        /// Piles run at once (threads are shared among them).
        #[arg(long, default_value_t = 1)]
        jobs: usize,
        /// Wall-clock seconds between checkpoints of each pile.
        #[arg(long, default_value_t = 60.0)]
        checkpoint_every: f64,
        /// Deposition protocol: lattice, rain or gas (`[deposit] protocol`, its keys at their defaults).
        #[arg(long, default_value = "lattice")]
        protocol: String,
        /// Cundall local damping γ of the settling (`[settle] local_damping`, as in `config default`); 0: the undamped run.
        #[arg(long, default_value_t = forcechain::config::protocol::DEFAULT_LOCAL_DAMPING)]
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
    },
    /// Export a pile as a LAMMPS data file and an equivalent input script.
    ExportLammps {
        /// A run directory of `forcechain run`.
        run_dir: PathBuf,
        /// Output directory (pile.data, in.forcechain).
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Throughput on a dense pile (built once from a seed, then cached); prints one JSON line.
    Bench {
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
    },
    /// Configuration helpers.
    Config {
        #[command(subcommand)]
        what: ConfigCommand,
    },
}

#[derive(Subcommand)]
enum ConfigCommand {
    /// Print the commented default configuration (the paper's pile).
    Default,
    /// Check a configuration and print it fully resolved, as JSON.
    Check {
        /// The configuration file.
        config: PathBuf,
    },
}

fn main() -> ExitCode {
    forcechain::run::install_signal_handlers();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}

fn fmt3(v: &serde_json::Value) -> String {
    v.as_f64()
        .map(|x| format!("{x:.3}"))
        .unwrap_or_else(|| "n/a".into())
}

/// `paper --emit-slurm FILE`: the sbatch script, with DIR made absolute (tasks
/// may start in another directory) and the log directory DIR/slurm created.
fn emit_slurm_script(
    args: &forcechain::paper::PaperArgs,
    file: &std::path::Path,
    opts: &[String],
) -> Result<(), CliError> {
    use forcechain::paper::slurm;
    let opts = opts
        .iter()
        .map(|o| slurm::parse_opt(o))
        .collect::<Result<Vec<_>, _>>()?;
    let logs = args.out.join("slurm");
    std::fs::create_dir_all(&logs).map_err(|e| CliError::write(&logs, e))?;
    let out = std::fs::canonicalize(&args.out).map_err(|e| CliError::Read {
        path: args.out.clone(),
        source: e,
    })?;
    let exe = std::env::current_exe()
        .map_err(|e| CliError::Usage(format!("cannot locate forcechain itself: {e}")))?;
    let text = slurm::script(args, &exe, &out, &opts);
    std::fs::write(file, text).map_err(|e| CliError::write(file, e))?;
    if !args.quiet {
        eprintln!(
            "{}: {} cells; submit with: bash {}",
            file.display(),
            forcechain::paper::cells::cells(args).len(),
            file.display()
        );
    }
    Ok(())
}

fn set_threads(threads: Option<usize>) -> Result<(), CliError> {
    if let Some(n) = threads {
        if n == 0 {
            return Err(bad_flag("threads", "expected at least 1".into()));
        }
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    Ok(())
}

fn dispatch(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run {
            config,
            out,
            resume,
            quiet,
            threads,
            stop_after_steps,
        } => {
            let spec = RunSpec::from_file(&config)?;
            set_threads(threads)?;
            let r = run(
                &spec,
                &RunOptions {
                    out: out.clone(),
                    resume,
                    quiet,
                    stop_after_steps,
                    checkpoint_every: None,
                    progress: None,
                },
            )?;
            if r.stop_reason == "interrupted" {
                eprintln!(
                    "{}: stopped at step {} (checkpoint written); continue with: forcechain run {} -o {} --resume",
                    out.display(),
                    r.steps,
                    config.display(),
                    out.display()
                );
            } else if !quiet {
                eprintln!(
                    "{}: {} after {} steps, {:.4} s simulated, {:.1} s wall ({:.3e} grain-steps/s); {} grains, {} contacts",
                    out.display(),
                    r.stop_reason,
                    r.steps,
                    r.sim_time_s,
                    r.wall_time_s,
                    r.grain_steps_per_s,
                    r.grains,
                    r.contacts
                );
            }
            Ok(())
        }
        Command::ExportLammps { run_dir, out } => {
            forcechain::lammps::export(&run_dir, &out)?;
            eprintln!(
                "{}: pile.data and in.forcechain written; run with: cd {} && lmp -in in.forcechain [-var nsteps N]",
                out.display(),
                out.display()
            );
            Ok(())
        }
        Command::Analyze {
            run_dir,
            lammps_atoms,
            lammps_pairs,
            out,
            normal_only,
            bins,
            f_max,
            cell_size,
            pf_layer,
            pf_bins,
            friction,
            no_figures,
            quiet,
        } => {
            let opts = AnalyzeFlags {
                normal_only,
                bins,
                f_max,
                cell_size,
                pf_layer,
                pf_bins,
                friction,
                figures: !no_figures,
            }
            .options()?;
            let a = match (run_dir, lammps_atoms, lammps_pairs) {
                (Some(dir), _, _) => forcechain_analysis::analyze_dir(&dir, &out, &opts)
                    .map_err(|e| CliError::Analysis(e.to_string()))?,
                (None, Some(atoms), Some(pairs)) => {
                    let frame = forcechain::lammps::read_frame(&atoms, &pairs)?;
                    let a = forcechain_analysis::analyze(&frame, &opts);
                    forcechain_analysis::write_outputs(&a, &frame, &out)
                        .map_err(|e| CliError::Analysis(e.to_string()))?;
                    a
                }
                _ => {
                    return Err(CliError::Invalid {
                        path: "analyze".into(),
                        key: "RUN_DIR".into(),
                        message: "give a run directory, or --lammps-atoms and --lammps-pairs"
                            .into(),
                    })
                }
            };
            if !quiet {
                let v = serde_json::to_value(&a).unwrap_or_default();
                eprintln!(
                    "{}: packing fraction {}, mean coordination {}, P(f) peak at f = {}; see {}",
                    out.display(),
                    fmt3(&v["packing_fraction"]),
                    fmt3(&v["coordination"]["mean"]),
                    fmt3(&v["pf"]["peak_f"]),
                    out.join("analysis.json").display()
                );
            }
            Ok(())
        }
        Command::Paper {
            out,
            grains,
            friction,
            seeds,
            tangential,
            jobs,
            checkpoint_every,
            protocol,
            local_damping,
            damping_start,
            arrest_kinetic,
            floor,
            roughness,
            drop_height,
            entry_speed,
            rain_rate,
            gas_fraction,
            reanalyze,
            threads,
            list_cells,
            cell,
            gather,
            emit_slurm,
            slurm_opt,
            quiet,
        } => {
            let bad = bad_flag;
            if threads == Some(0) {
                return Err(bad("threads", "expected at least 1".into()));
            }
            if grains < 50 {
                return Err(bad("grains", format!("expected at least 50, got {grains}")));
            }
            if friction.is_empty() || friction.iter().any(|m| !(m.is_finite() && *m >= 0.0)) {
                return Err(bad(
                    "friction",
                    format!("expected friction values ≥ 0, got {friction:?}"),
                ));
            }
            if !(checkpoint_every.is_finite() && checkpoint_every > 0.0) {
                return Err(bad(
                    "checkpoint-every",
                    format!("expected seconds > 0, got {checkpoint_every}"),
                ));
            }
            if !forcechain::config::protocol::PROTOCOLS.contains(&protocol.as_str()) {
                return Err(bad(
                    "protocol",
                    format!(
                        "expected one of {:?}, got {protocol}",
                        forcechain::config::protocol::PROTOCOLS
                    ),
                ));
            }
            if !(0.0..1.0).contains(&local_damping) {
                return Err(bad(
                    "local-damping",
                    format!("expected a damping fraction γ in [0, 1), got {local_damping}"),
                ));
            }
            if seeds < 1 || jobs < 1 {
                return Err(bad("seeds", "seeds and jobs must be at least 1".into()));
            }
            if !forcechain::config::LAWS.contains(&tangential.as_str()) {
                return Err(bad(
                    "tangential",
                    format!(
                        "expected one of {:?}, got {tangential}",
                        forcechain::config::LAWS
                    ),
                ));
            }
            let args = forcechain::paper::PaperArgs {
                out: out.clone(),
                grains,
                friction,
                seeds,
                tangential,
                jobs,
                threads,
                checkpoint_every,
                protocol,
                local_damping,
                keys: forcechain::paper::preparation::ProtocolKeys {
                    floor,
                    roughness,
                    drop_height,
                    entry_speed,
                    rain_rate,
                    gas_fraction,
                    damping_start,
                    arrest_kinetic,
                },
                reanalyze,
                quiet,
            };
            // The configuration checks the protocol's keys (exit 2 naming the key).
            forcechain::paper::spec_with(&args, args.friction[0], 1)?;
            if list_cells {
                print!("{}", forcechain::paper::cells::listing(&args));
                return Ok(());
            }
            if let Some(file) = emit_slurm {
                return emit_slurm_script(&args, &file, &slurm_opt);
            }
            if let Some(k) = cell {
                forcechain::paper::run_cell(&args, k)?;
                return Ok(());
            }
            if gather {
                forcechain::paper::gather(&args)?;
            } else {
                forcechain::paper::paper(&args)?;
            }
            if !quiet {
                eprintln!("report: {}", out.join("report/index.html").display());
            }
            Ok(())
        }
        Command::Bench {
            grains,
            steps,
            threads,
            friction,
            tangential,
            seed,
            settle_time,
            cache,
            verbose,
            rounds,
            lammps,
            lammps_cmd,
            against,
        } => {
            set_threads(threads)?;
            let cache = cache.unwrap_or_else(|| {
                std::env::var_os("CARGO_TARGET_DIR")
                    .map(PathBuf::from)
                    .unwrap_or_else(|| PathBuf::from("target"))
                    .join("forcechain-bench")
            });
            let r = forcechain::bench::bench(&forcechain::bench::BenchArgs {
                grains,
                steps,
                friction,
                law: tangential,
                seed,
                settle_time,
                cache,
                verbose,
                rounds: rounds as usize,
                lammps: lammps.then_some(lammps_cmd),
                against,
            })?;
            println!("{}", serde_json::to_string(&r).unwrap_or_default());
            Ok(())
        }
        Command::Config { what } => match what {
            ConfigCommand::Default => {
                print!("{DEFAULT_TOML}");
                Ok(())
            }
            ConfigCommand::Check { config } => {
                let spec = RunSpec::from_file(&config)?;
                println!(
                    "{}",
                    serde_json::to_string_pretty(&spec).unwrap_or_default()
                );
                Ok(())
            }
        },
    }
}
