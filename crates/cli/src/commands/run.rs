//! `forcechain run CONFIG -o DIR`: settle one pile.

use forcechain_run::config::RunSpec;
use forcechain_run::error::RunError;
use forcechain_run::run::{run, RunOptions};
use std::path::PathBuf;

/// Settle a pile described by a TOML configuration.
#[derive(clap::Args)]
pub struct Args {
    /// The configuration file (see `forcechain config default`).
    config: PathBuf,
    /// Output directory.
    #[arg(short, long)]
    out: PathBuf,
    /// Set a key of the configuration, e.g. `--set grains.count=500` (repeatable; a dotted
    /// key as in the file, `wall.0.friction` for the first `[[wall]]`; checked as the file is).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    sets: Vec<String>,
    /// Continue an interrupted run from DIR/checkpoint.bin.
    #[arg(long)]
    resume: bool,
    /// Start from the finished pile in PILE_DIR (its grains and every contact history),
    /// time 0, with the configuration's walls added: a loading run. The configuration's
    /// [grains] and [deposit] are not used; its laws, materials, floor, width and time
    /// step must be the pile's.
    #[arg(long, value_name = "PILE_DIR", conflicts_with = "resume")]
    from: Option<PathBuf>,
    /// No progress bar and no warnings.
    #[arg(short, long)]
    quiet: bool,
    /// Threads for the force computation (default: all cores). Results do not depend on it.
    #[arg(long)]
    threads: Option<usize>,
    /// Testing aid: checkpoint and stop after this many steps.
    #[arg(long, hide = true)]
    stop_after_steps: Option<u64>,
}

/// Runs the pile and reports how it ended (or how to resume it).
pub fn main(a: Args) -> Result<(), RunError> {
    let spec = RunSpec::from_file_with(&a.config, &a.sets)?;
    super::set_threads(a.threads)?;
    let r = run(
        &spec,
        &RunOptions {
            out: a.out.clone(),
            resume: a.resume,
            quiet: a.quiet,
            stop_after_steps: a.stop_after_steps,
            checkpoint_every: None,
            progress: None,
            from: a.from.clone(),
        },
    )?;
    let out = a.out.display();
    if r.stop_reason == "interrupted" {
        eprintln!(
            "{out}: stopped at step {} (checkpoint written); continue with: forcechain run {}{} -o {out} --resume",
            r.steps,
            a.config.display(),
            a.sets
                .iter()
                .map(|s| format!(" --set '{s}'"))
                .collect::<String>(),
        );
    } else if !a.quiet {
        eprintln!(
            "{out}: {} after {} steps, {:.4} s simulated, {:.1} s wall ({:.3e} grain-steps/s); {} grains, {} contacts",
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
