//! `forcechain bench --lammps`: LAMMPS timed on the identical bench pile, in the
//! same rounds as forcechain, so that the ratio comes from one session.
//!
//! The base pile is exported once with [`crate::lammps::export`] (same grains,
//! velocities, contacts in force, time step and Hertz/Tsuji parameters; LAMMPS's
//! `mindlin` is its no-slip Mindlin, not the full M-D scheme) and `lmp -in
//! in.forcechain -var nsteps S` is run as one process with one OpenMP thread.
//! Its throughput is atoms × steps / "Loop time" from the LAMMPS log, which
//! times only the steps, as forcechain's bench does.

use crate::error::RunError;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One timed LAMMPS run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LammpsTiming {
    /// Atom-steps per second of the loop.
    pub grain_steps_per_s: f64,
    /// Atoms in the run.
    pub atoms: u64,
    /// MPI processes LAMMPS reported.
    pub processes: u64,
}

/// Exports the pile of `run_dir` for LAMMPS into `run_dir/lammps` (again at
/// every bench, so that the input always comes from this version's exporter).
pub fn prepare(run_dir: &Path) -> Result<PathBuf, RunError> {
    let out = run_dir.join("lammps");
    crate::lammps::export(run_dir, &out)?;
    Ok(out)
}

/// Fails early, with the reason, when `command` cannot be started.
pub fn check(command: &str) -> Result<(), RunError> {
    Command::new(command)
        .arg("-h")
        .output()
        .map(|_| ())
        .map_err(|e| cannot_run(command, &e))
}

fn cannot_run(command: &str, e: &std::io::Error) -> RunError {
    RunError::Usage(format!(
        "--lammps: cannot run `{command}`: {e} (install LAMMPS, e.g. the Debian package \
         `lammps`, or name its binary with --lammps-cmd)"
    ))
}

/// Runs `command` on the exported pile in `dir` for `steps` steps.
pub fn time(command: &str, dir: &Path, steps: u64) -> Result<LammpsTiming, RunError> {
    let log = dir.join("bench.log");
    // a log left by an earlier run must not be read as this one's
    if log.exists() {
        std::fs::remove_file(&log).map_err(|e| RunError::write(&log, e))?;
    }
    let output = Command::new(command)
        .current_dir(dir)
        .env("OMP_NUM_THREADS", "1")
        .args(["-in", "in.forcechain", "-var", "nsteps"])
        .arg(steps.to_string())
        // relative to current_dir
        .args(["-screen", "none", "-log", "bench.log"])
        .output()
        .map_err(|e| cannot_run(command, &e))?;
    let text = std::fs::read_to_string(&log).unwrap_or_default();
    if !output.status.success() {
        let tail: Vec<&str> = text.lines().rev().take(5).collect();
        return Err(RunError::Usage(format!(
            "--lammps: `{command} -in {}` failed ({}); last lines of {}:\n{}",
            dir.join("in.forcechain").display(),
            output.status,
            log.display(),
            tail.into_iter().rev().collect::<Vec<_>>().join("\n")
        )));
    }
    parse_loop_time(&text).ok_or_else(|| {
        RunError::Usage(format!(
            "--lammps: {}: no line \"Loop time of T on P procs for N steps with A atoms\"",
            log.display()
        ))
    })
}

/// Throughput from the "Loop time of T on P procs for N steps with A atoms" line
/// of a LAMMPS log with the most steps (the exported input ends with a `run 0`
/// that writes the dumps).
pub fn parse_loop_time(log: &str) -> Option<LammpsTiming> {
    log.lines()
        .filter(|l| l.starts_with("Loop time of "))
        .filter_map(|line| {
            let w: Vec<&str> = line.split_whitespace().collect();
            let num = |k: usize| w.get(k).and_then(|v| v.parse::<f64>().ok());
            let (t, p, n, a) = (num(3)?, num(5)?, num(8)?, num(11)?);
            (t > 0.0 && n > 0.0).then_some((
                n,
                LammpsTiming {
                    grain_steps_per_s: a * n / t,
                    atoms: a as u64,
                    processes: p as u64,
                },
            ))
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, t)| t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loop_time_line_is_read() {
        let log = "run 2000\nLoop time of 3.5 on 1 procs for 2000 steps with 12000 atoms\n\n\
                   run 0\nLoop time of 1.9e-06 on 1 procs for 0 steps with 12000 atoms\n";
        let t = parse_loop_time(log).expect("parsed");
        assert_eq!(t.atoms, 12000);
        assert_eq!(t.processes, 1);
        assert!((t.grain_steps_per_s - 12000.0 * 2000.0 / 3.5).abs() < 1e-6);
        assert_eq!(parse_loop_time("no timing here"), None);
        assert_eq!(
            parse_loop_time("Loop time of 0 on 1 procs for 2 steps with 3 atoms"),
            None
        );
    }
}
