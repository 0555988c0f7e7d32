//! One module per command: its arguments (clap) and the function that carries it out
//! with the libraries.

pub mod analyze;
pub mod bench;
pub mod config;
pub mod evolve;
pub mod export_lammps;
pub mod paper;
pub mod run;

use forcechain_run::analyze_flags::bad_flag;
use forcechain_run::error::RunError;

/// Sizes the global thread pool (`--threads N`, N ≥ 1); absent: all cores.
fn set_threads(threads: Option<usize>) -> Result<(), RunError> {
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
