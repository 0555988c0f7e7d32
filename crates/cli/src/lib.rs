//! The forcechain command line as a library: configuration, run loop,
//! checkpoints and writers, so that commands can call each other in-process.

pub mod analyze_flags;
pub mod bench;
pub mod bench_lammps;
pub mod checkpoint;
pub mod config;
pub mod error;
pub mod lammps;
pub mod lock;
pub mod output;
pub mod paper;
pub mod run;
