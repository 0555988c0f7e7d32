//! forcechain: build static granular piles by DEM and study their force chains.
//!
//! The command line only: arguments (clap) and dispatch to the libraries — forcechain-run
//! (configuration, runs, checkpoints, outputs, LAMMPS, bench), forcechain-analysis and
//! forcechain-paper. Errors print as `error: …` and exit with their code (2: bad input).

mod commands;

use clap::{Parser, Subcommand};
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
    Run(commands::run::Args),
    /// Force-chain statistics, stress maps and figures of a saved pile (RUN_DIR of `run`,
    /// or LAMMPS dumps with --lammps-atoms and --lammps-pairs).
    Analyze(commands::analyze::Args),
    /// How the force network of a run with a frames store changes in time.
    Evolve(commands::evolve::Args),
    /// The paper's friction sweep end to end: runs, analyses, summary and an HTML report.
    Paper(Box<commands::paper::Args>),
    /// Export a pile as a LAMMPS data file and an equivalent input script.
    ExportLammps(commands::export_lammps::Args),
    /// Throughput on a dense pile (built once from a seed, then cached); prints one JSON line.
    Bench(commands::bench::Args),
    /// Configuration helpers.
    Config {
        #[command(subcommand)]
        what: commands::config::Args,
    },
}

fn main() -> ExitCode {
    forcechain_run::run::install_signal_handlers();
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    let done = match cli.command {
        Command::Run(a) => commands::run::main(a),
        Command::Analyze(a) => commands::analyze::main(a),
        Command::Evolve(a) => commands::evolve::main(a),
        Command::Paper(a) => commands::paper::main(*a),
        Command::ExportLammps(a) => commands::export_lammps::main(a),
        Command::Bench(a) => commands::bench::main(a),
        Command::Config { what } => commands::config::main(what),
    };
    match done {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
