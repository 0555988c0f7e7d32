//! forcechain-run: how a pile is run — the library that the command line, the paper
//! study and Python share.
//!
//! It owns the configuration (the TOML as written, [`config::raw`], and as resolved and
//! checked, [`config::RunSpec`]), the preparation protocols and settling phases it
//! builds from it, the run session with its progress reports and stop rules
//! ([`run::run`]), the checkpoints that make a run resumable bit for bit, the lock that
//! keeps one writer per run directory, the run's output files and their readers
//! (grains.csv, contacts.csv, VTP, run.json), LAMMPS export and import, the engine's
//! benchmark (`forcechain bench`) and the check of `analyze`'s options. Every failure is
//! an [`error::RunError`] that names the file and key and carries an exit code.
//!
//! It must not parse command-line arguments or print anything but the progress a caller
//! asks for: the engine is `forcechain-core`, the statistics are `forcechain-analysis`,
//! the friction sweep is `forcechain-paper`, and the binary is `forcechain`.

pub mod analyze_flags;
pub mod bench;
pub mod bench_lammps;
pub mod checkpoint;
pub mod config;
pub mod error;
pub mod evolve;
pub mod evolve_player;
pub mod lammps;
pub mod lock;
pub mod outflow;
pub mod output;
pub mod run;
