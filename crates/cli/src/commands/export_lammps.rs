//! `forcechain export-lammps RUN_DIR -o OUT`: a pile as a LAMMPS data file and input script.

use forcechain_run::error::RunError;
use std::path::PathBuf;

/// Export a pile as a LAMMPS data file and an equivalent input script.
#[derive(clap::Args)]
pub struct Args {
    /// A run directory of `forcechain run`.
    run_dir: PathBuf,
    /// Output directory (pile.data, in.forcechain).
    #[arg(short, long)]
    out: PathBuf,
}

/// Writes OUT/pile.data and OUT/in.forcechain and says how to run them.
pub fn main(a: Args) -> Result<(), RunError> {
    forcechain_run::lammps::export(&a.run_dir, &a.out)?;
    let out = a.out.display();
    eprintln!(
        "{out}: pile.data and in.forcechain written; run with: cd {out} && lmp -in in.forcechain [-var nsteps N]"
    );
    Ok(())
}
