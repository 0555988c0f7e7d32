//! `forcechain evolve DIR -o OUT`: how the force network of a run changes between the
//! frames of its frames store.

use forcechain_run::error::RunError;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

/// The force network's changes in time: per frame, per interval, lifetimes, drops.
#[derive(clap::Args)]
pub struct Args {
    /// A run directory with a frames store (`[output] frames_every`).
    run_dir: PathBuf,
    /// Output directory (evolve.json, frames.csv, intervals.csv, spells.csv, drops.csv,
    /// player.html and the figures).
    #[arg(short, long)]
    out: PathBuf,
    /// Count only the drops of a driver's |F| of at least this share of its mean |F| over
    /// the run (0: every decrease between a maximum and the next minimum).
    #[arg(long, default_value_t = 0.0, value_name = "SHARE")]
    min_drop: f64,
    /// Write no figures (evolve_*.png / .svg).
    #[arg(long)]
    no_figures: bool,
    /// Print nothing but errors.
    #[arg(short, long)]
    quiet: bool,
}

/// Evolves the run and prints its headline numbers.
pub fn main(a: Args) -> Result<(), RunError> {
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(0);
        b.set_style(
            ProgressStyle::with_template("frames {pos}/{len} [{bar:30}] {eta} left")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };
    let opts = forcechain_run::evolve::EvolveOptions {
        min_drop: a.min_drop,
        figures: !a.no_figures,
    };
    let e =
        forcechain_run::evolve::evolve_with(&a.run_dir, Some(&a.out), &opts, &mut |done, all| {
            bar.set_length(all as u64);
            bar.set_position(done as u64);
        })?;
    bar.finish_and_clear();
    if !a.quiet {
        let made: usize = e.intervals.iter().map(|i| i.made).sum();
        let lost: usize = e.intervals.iter().map(|i| i.lost).sum();
        let kept: Vec<f64> = e
            .intervals
            .iter()
            .filter_map(|i| i.strong_kept_share)
            .collect();
        let mean_kept = kept.iter().sum::<f64>() / kept.len().max(1) as f64;
        eprintln!(
            "{}: {} frames; {made} contacts made and {lost} lost over {} intervals; strong \
             contacts still strong one interval later: {:.3} on average; see {}",
            a.out.display(),
            e.n_frames,
            e.intervals.len(),
            mean_kept,
            a.out.join("evolve.json").display()
        );
    }
    Ok(())
}
