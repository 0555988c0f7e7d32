//! `forcechain analyze RUN_DIR -o OUT` (or LAMMPS dumps): the force-chain statistics.

use forcechain_run::analyze_flags::AnalyzeFlags;
use forcechain_run::error::RunError;
use std::path::PathBuf;

/// Force-chain statistics, stress maps and figures of a saved pile (RUN_DIR of `run`,
/// or LAMMPS dumps with --lammps-atoms and --lammps-pairs).
#[derive(clap::Args)]
pub struct Args {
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
}

/// Analyses the pile, writes OUT and prints its headline numbers.
pub fn main(a: Args) -> Result<(), RunError> {
    let opts = AnalyzeFlags {
        normal_only: a.normal_only,
        bins: a.bins,
        f_max: a.f_max,
        cell_size: a.cell_size,
        pf_layer: a.pf_layer,
        pf_bins: a.pf_bins,
        friction: a.friction,
        figures: !a.no_figures,
    }
    .options()?;
    let analysis_error = |e: forcechain_analysis::AnalysisError| RunError::Analysis(e.to_string());
    let result = match (a.run_dir, a.lammps_atoms, a.lammps_pairs) {
        (Some(dir), _, _) => {
            forcechain_analysis::analyze_dir(&dir, &a.out, &opts).map_err(analysis_error)?
        }
        (None, Some(atoms), Some(pairs)) => {
            let frame = forcechain_run::lammps::read_frame(&atoms, &pairs)?;
            let result = forcechain_analysis::analyze(&frame, &opts);
            forcechain_analysis::write_outputs(&result, &frame, &a.out).map_err(analysis_error)?;
            result
        }
        _ => {
            return Err(RunError::Invalid {
                path: "analyze".into(),
                key: "RUN_DIR".into(),
                message: "give a run directory, or --lammps-atoms and --lammps-pairs".into(),
            })
        }
    };
    if !a.quiet {
        let v = serde_json::to_value(&result).unwrap_or_default();
        eprintln!(
            "{}: packing fraction {}, mean coordination {}, P(f) peak at f = {}; see {}",
            a.out.display(),
            fmt3(&v["packing_fraction"]),
            fmt3(&v["coordination"]["mean"]),
            fmt3(&v["pf"]["peak_f"]),
            a.out.join("analysis.json").display()
        );
        if let Some(b) = &result.force_balance {
            eprintln!("{}", b.line());
        }
    }
    Ok(())
}

/// A JSON number with three decimals, or `n/a`.
fn fmt3(v: &serde_json::Value) -> String {
    v.as_f64()
        .map(|x| format!("{x:.3}"))
        .unwrap_or_else(|| "n/a".into())
}
