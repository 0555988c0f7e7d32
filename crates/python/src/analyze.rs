//! `analyze`: the statistics, fits, stress and chains of a saved pile, as `forcechain analyze`.

use crate::errors;
use forcechain_analysis::{AnalyzeOptions, Frame};
use numpy::IntoPyArray;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

/// Checks the options as `forcechain analyze` checks its flags (same messages).
fn options(
    normal_only: bool,
    bins: usize,
    f_max: Option<f64>,
    cell_size: f64,
    pf_layer: f64,
    figures: bool,
) -> PyResult<AnalyzeOptions> {
    for (key, v) in [("cell_size", cell_size), ("pf_layer", pf_layer)] {
        if !(v.is_finite() && v > 0.0) {
            return Err(errors::bad_argument(
                key,
                format!("expected a length in diameters > 0, got {v}"),
            ));
        }
    }
    if bins < 2 {
        return Err(errors::bad_argument(
            "bins",
            format!("expected at least 2 bins, got {bins}"),
        ));
    }
    Ok(AnalyzeOptions {
        normal_only,
        bins,
        f_max,
        cell_size_d: cell_size,
        pf_layer_d: pf_layer,
        figures,
        ..Default::default()
    })
}

/// The frame to analyse: a run directory, or LAMMPS dumps (atoms, pairs).
fn frame_of(run_dir: Option<PathBuf>, lammps: Option<(PathBuf, PathBuf)>) -> Result<Frame, PyErr> {
    match (run_dir, lammps) {
        (Some(dir), None) => forcechain_analysis::read_run_dir(&dir).map_err(errors::analysis),
        (None, Some((atoms, pairs))) => {
            forcechain::lammps::read_frame(&atoms, &pairs).map_err(errors::cli)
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
    pf_layer=10.0, figures=true, lammps_atoms=None, lammps_pairs=None))]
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
    figures: bool,
    lammps_atoms: Option<PathBuf>,
    lammps_pairs: Option<PathBuf>,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let opts = options(normal_only, bins, f_max, cell_size, pf_layer, figures)?;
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
        let frame = frame_of(run_dir, lammps)?;
        let a = forcechain_analysis::analyze(&frame, &opts);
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
