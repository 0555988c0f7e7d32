//! forcechain: build static granular piles by DEM and study their force chains.

use clap::{Parser, Subcommand};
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
            if let Some(n) = threads {
                if n == 0 {
                    return Err(CliError::Invalid {
                        path: "--threads".into(),
                        key: "threads".into(),
                        message: "expected at least 1".into(),
                    });
                }
                let _ = rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build_global();
            }
            let r = run(
                &spec,
                &RunOptions {
                    out: out.clone(),
                    resume,
                    quiet,
                    stop_after_steps,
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
