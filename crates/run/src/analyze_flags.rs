//! The options of `forcechain analyze`, checked in one place for the command line and for
//! Python's `forcechain.analyze` (same rules, same messages).

use crate::error::RunError;
use forcechain_analysis::forces::BinScale;
use forcechain_analysis::AnalyzeOptions;

/// The user-facing analysis options, as given on the command line or from Python.
#[derive(Debug, Clone)]
pub struct AnalyzeFlags {
    /// f from the normal force only.
    pub normal_only: bool,
    /// Number of f-bins (≥ 2).
    pub bins: usize,
    /// Upper end of the f-bins (default: the largest f).
    pub f_max: Option<f64>,
    /// Stress cell size in mean diameters (> 0).
    pub cell_size: f64,
    /// Layer height of the depth-normalised P(f), in mean diameters (> 0).
    pub pf_layer: f64,
    /// `linear` or `log` spacing of the P(f) bins.
    pub pf_bins: String,
    /// μ of the pile (≥ 0); `None`: read from run.json by the analysis of a run directory.
    pub friction: Option<f64>,
    /// Draw the figures.
    pub figures: bool,
}

/// A bad analysis option: its name as a Python keyword (`cell_size`) and what was wrong.
/// Into a [`RunError`] it becomes the command line's flag (`--cell-size`).
#[derive(Debug, Clone)]
pub struct BadOption {
    /// The option's name, with underscores.
    pub key: &'static str,
    /// What was expected and what was given.
    pub message: String,
}

impl From<BadOption> for RunError {
    fn from(b: BadOption) -> Self {
        bad_flag(&b.key.replace('_', "-"), b.message)
    }
}

fn bad(key: &'static str, message: String) -> BadOption {
    BadOption { key, message }
}

/// A bad option: exit code 2, naming the flag (`--key`, underscores as dashes).
pub fn bad_flag(key: &str, message: String) -> RunError {
    RunError::Invalid {
        path: format!("--{}", key.replace('_', "-")).into(),
        key: key.into(),
        message,
    }
}

impl AnalyzeFlags {
    /// Checks every option and builds the analysis options (the rest at their defaults).
    pub fn options(&self) -> Result<AnalyzeOptions, BadOption> {
        for (key, v) in [("cell_size", self.cell_size), ("pf_layer", self.pf_layer)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(
                    key,
                    format!("expected a length in diameters > 0, got {v}"),
                ));
            }
        }
        if self.bins < 2 {
            return Err(bad(
                "bins",
                format!("expected at least 2 bins, got {}", self.bins),
            ));
        }
        if let Some(f) = self.f_max.filter(|f| !(f.is_finite() && *f > 0.0)) {
            return Err(bad(
                "f_max",
                format!("expected an upper end of the f-bins > 0, got {f}"),
            ));
        }
        if let Some(mu) = self.friction.filter(|m| !(m.is_finite() && *m >= 0.0)) {
            return Err(bad(
                "friction",
                format!("expected a friction coefficient >= 0, got {mu}"),
            ));
        }
        let pf_bins = BinScale::parse(&self.pf_bins).ok_or_else(|| {
            bad(
                "pf_bins",
                format!("expected linear or log, got {}", self.pf_bins),
            )
        })?;
        Ok(AnalyzeOptions {
            normal_only: self.normal_only,
            bins: self.bins,
            f_max: self.f_max,
            pf_bins,
            friction: self.friction,
            cell_size_d: self.cell_size,
            pf_layer_d: self.pf_layer,
            figures: self.figures,
            ..Default::default()
        })
    }
}
