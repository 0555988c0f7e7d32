//! The per-grain force w = W_i/⟨W⟩, W_i = Σ_{c ∋ i} |F_c| over every contact of grain i (the
//! floor contact included), the mean over the grains with at least one contact; its number
//! density and the fits of `pf`. A further reading of "the force distribution": what a force
//! sensor under or inside a pile, loaded by whole grains, records.

use serde::Serialize;

use crate::forces::{pf_analysis, BinScale, FBins, PfAnalysis};
use crate::frame::Frame;

/// The rule, stated in analysis.json.
pub const GRAIN_FORCE_RULE: &str = "w_i = W_i / <W>, W_i = sum of |F| over all contacts of grain \
i (grain-grain and floor contacts, |F| as in pf); <W> and the density over the grains with at \
least one contact; the same bins (count n, linear or log) and fits as pf";

/// The per-grain force distribution (analysis.json `pw`).
#[derive(Debug, Clone, Serialize)]
pub struct GrainForce {
    /// The definition ([`GRAIN_FORCE_RULE`]).
    pub rule: String,
    /// Whether floor contacts count in W_i (they do).
    pub floor_contacts_count: bool,
    /// Grains with at least one contact (the sample).
    pub n_grains: usize,
    /// ⟨W⟩ (N).
    pub mean_force_sum_n: f64,
    /// The number density of w with its fits, keyed as `pf` (f there reads w).
    #[serde(flatten)]
    pub density: PfAnalysis,
}

/// W_i = Σ |F| over the contacts of each grain (`magnitudes` per contact, in the frame's order).
pub fn force_sums(frame: &Frame, magnitudes: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let n = frame.grains.len();
    let (mut sum, mut count) = (vec![0.0; n], vec![0usize; n]);
    for (c, &m) in frame.contacts.iter().zip(magnitudes) {
        sum[c.i] += m;
        count[c.i] += 1;
        if let Some(j) = c.j {
            sum[j] += m;
            count[j] += 1;
        }
    }
    (sum, count)
}

/// The per-grain force distribution of `frame` from the contact magnitudes |F| (N), on `n_bins`
/// bins of `scale` up to the largest w.
pub fn grain_force(
    frame: &Frame,
    magnitudes: &[f64],
    n_bins: usize,
    scale: BinScale,
) -> GrainForce {
    let (sum, count) = force_sums(frame, magnitudes);
    let loaded: Vec<f64> = sum
        .iter()
        .zip(&count)
        .filter(|(_, &c)| c > 0)
        .map(|(&s, _)| s)
        .collect();
    let mean = if loaded.is_empty() {
        0.0
    } else {
        loaded.iter().sum::<f64>() / loaded.len() as f64
    };
    let ws: Vec<f64> = loaded
        .iter()
        .map(|s| if mean > 0.0 { s / mean } else { 0.0 })
        .collect();
    let top = ws.iter().copied().fold(0.0, f64::max);
    let bins = FBins::with_scale(scale, n_bins, if top > 0.0 { top } else { 1.0 });
    GrainForce {
        rule: GRAIN_FORCE_RULE.into(),
        floor_contacts_count: true,
        n_grains: loaded.len(),
        mean_force_sum_n: mean,
        density: pf_analysis(&ws, &bins),
    }
}
