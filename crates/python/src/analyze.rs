//! `analyze`: the statistics, fits, stress and chains of a saved pile, as `forcechain analyze`.

use crate::errors;
use forcechain_analysis::Frame;
use forcechain_run::analyze_flags::AnalyzeFlags;
use numpy::IntoPyArray;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// The frame to analyse: a run directory, or LAMMPS dumps (atoms, pairs).
fn frame_of(run_dir: Option<PathBuf>, lammps: Option<(PathBuf, PathBuf)>) -> Result<Frame, PyErr> {
    match (run_dir, lammps) {
        (Some(dir), None) => forcechain_analysis::read_run_dir(&dir).map_err(errors::analysis),
        (None, Some((atoms, pairs))) => {
            forcechain_run::lammps::read_frame(&atoms, &pairs).map_err(errors::cli)
        }
        _ => Err(errors::bad_argument(
            "run_dir",
            "give a run directory, or lammps_atoms and lammps_pairs".into(),
        )),
    }
}

/// Analyses a run directory (or LAMMPS dumps) and, when `out` is given, writes what
/// `forcechain analyze DIR -o OUT` writes. Returns analysis.json's text and the per-contact
/// forces (contacts_f.csv's `magnitude_N` and `f`, and which contacts are grain–grain).
#[pyfunction]
#[pyo3(signature = (run_dir, out=None, normal_only=false, bins=40, f_max=None, cell_size=10.0,
    pf_layer=10.0, pf_bins="linear".to_string(), friction=None, figures=true, lammps_atoms=None,
    lammps_pairs=None))]
#[allow(clippy::too_many_arguments)]
pub fn analyze<'py>(
    py: Python<'py>,
    run_dir: Option<PathBuf>,
    out: Option<PathBuf>,
    normal_only: bool,
    bins: usize,
    f_max: Option<f64>,
    cell_size: f64,
    pf_layer: f64,
    pf_bins: String,
    friction: Option<f64>,
    figures: bool,
    lammps_atoms: Option<PathBuf>,
    lammps_pairs: Option<PathBuf>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let mut opts = AnalyzeFlags {
        normal_only,
        bins,
        f_max,
        cell_size,
        pf_layer,
        pf_bins,
        friction,
        figures,
    }
    .options()
    .map_err(|b| errors::bad_argument(b.key, b.message))?;
    // As `forcechain analyze DIR`: μ from the run's record unless given.
    if let (None, Some(dir)) = (opts.friction, &run_dir) {
        opts.friction = forcechain_analysis::io::read_friction(&dir.join("run.json"));
    }
    let lammps = match (lammps_atoms, lammps_pairs) {
        (Some(a), Some(p)) => Some((a, p)),
        (None, None) => None,
        _ => {
            return Err(errors::bad_argument(
                "lammps_atoms",
                "give both lammps_atoms and lammps_pairs".into(),
            ))
        }
    };
    let (json, forces) = py.detach(|| -> PyResult<_> {
        let dir = run_dir.clone();
        let frame = frame_of(run_dir, lammps)?;
        let mut a = forcechain_analysis::analyze(&frame, &opts);
        // as `forcechain analyze DIR`: what the boundaries carry, a heap's profile and an
        // outlet's arches, from the run's files
        if let Some(dir) = &dir {
            forcechain_analysis::from_run_files(&mut a, dir, &frame).map_err(errors::analysis)?;
        }
        if let Some(dir) = &out {
            forcechain_analysis::write_outputs(&a, &frame, dir).map_err(errors::analysis)?;
        }
        let json = serde_json::to_string(&a).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        let mut gg = vec![false; a.forces.f.len()];
        for &k in &a.forces.grain_grain {
            gg[k] = true;
        }
        Ok((json, (a.forces.magnitude_n, a.forces.f, gg)))
    })?;
    let d = PyDict::new(py);
    d.set_item("magnitude_N", forces.0.into_pyarray(py))?;
    d.set_item("f", forces.1.into_pyarray(py))?;
    d.set_item("grain_grain", forces.2.into_pyarray(py))?;
    Ok((json, d))
}

/// `forcechain evolve RUN_DIR [-o OUT] [--min-drop S] [--no-figures]`: the network's
/// changes between the frames of the run's frames store; writes OUT's files when `out`
/// is given; returns evolve.json's text.
#[pyfunction]
#[pyo3(signature = (run_dir, out=None, min_drop=0.0, figures=true))]
pub fn evolve(
    py: Python<'_>,
    run_dir: PathBuf,
    out: Option<PathBuf>,
    min_drop: f64,
    figures: bool,
) -> PyResult<String> {
    py.detach(|| {
        let o = forcechain_run::evolve::EvolveOptions { min_drop, figures };
        let e = forcechain_run::evolve::evolve_with(&run_dir, out.as_deref(), &o, &mut |_, _| {})
            .map_err(errors::cli)?;
        serde_json::to_string(&e).map_err(|e| PyRuntimeError::new_err(e.to_string()))
    })
}
