//! Straight-line fits of θ(f), the mean angle to gravity per f-bin, three ways, each with its
//! fitted end-points θ_fit(0) and θ_fit(8) (the paper quotes 45° → 26° at μ = 0.75 over f ∈ [0, 8]):
//!
//! - `fixed_intercept`: θ = π/4 + k f, unweighted least squares on the non-empty bins' means
//!   (the paper's form; today's `fit_k`): k = Σ f_b (θ_b − π/4) / Σ f_b²;
//! - `count_weighted`: the same line with each bin weighted by its number of contacts n_b,
//!   k = Σ n_b f_b (θ_b − π/4) / Σ n_b f_b² (the per-contact least squares on bin centres: the
//!   sparse strong-force bins no longer weigh as much as the crowded weak ones);
//! - `free_intercept`: θ = θ₀ + k f, unweighted least squares on the bins' means
//!   (k = S_fθ/S_ff about the means, θ₀ = θ̄ − k f̄), which tests the π/4 intercept.

use std::f64::consts::FRAC_PI_4;

use serde::Serialize;

/// One bin of θ(f): the mean angle to gravity of the contacts in the bin.
#[derive(Debug, Clone, Serialize)]
pub struct AngleBin {
    /// Lower edge.
    pub f_lo: f64,
    /// Upper edge.
    pub f_hi: f64,
    /// Centre.
    pub f_center: f64,
    /// Number of contacts.
    pub count: usize,
    /// ⟨θ⟩ (rad), `None` for an empty bin.
    pub mean_theta_rad: Option<f64>,
    /// ⟨θ⟩ (degrees), `None` for an empty bin.
    pub mean_theta_deg: Option<f64>,
}

/// The f at which the fitted lines are read for the far end-point (the paper's plot ends at 8).
pub const THETA_END_F: f64 = 8.0;

/// One straight-line fit θ = θ₀ + k f of θ(f).
#[derive(Debug, Clone, Serialize)]
pub struct AngleFit {
    /// The line and its weighting.
    pub formula: String,
    /// Slope k (rad per unit f).
    pub k_rad_per_f: f64,
    /// Slope k (degrees per unit f).
    pub k_deg_per_f: f64,
    /// Standard error of k (rad per unit f), from the residuals.
    pub k_stderr: Option<f64>,
    /// Intercept θ₀ (degrees): 45 for the fixed-intercept fits.
    pub theta0_deg: f64,
    /// Standard error of θ₀ (degrees), free-intercept fit only.
    pub theta0_stderr_deg: Option<f64>,
    /// θ_fit(0) (degrees), = θ₀.
    pub theta_at_0_deg: f64,
    /// θ_fit(8) (degrees).
    pub theta_at_8_deg: f64,
    /// Weighted r² of the line against the bin means.
    pub r2: Option<f64>,
    /// Non-empty bins used.
    pub n_bins: usize,
}

/// The three fits (see the module documentation).
#[derive(Debug, Clone, Serialize)]
pub struct AngleFits {
    /// θ = π/4 + k f, bins unweighted.
    pub fixed_intercept: Option<AngleFit>,
    /// θ = π/4 + k f, bins weighted by their contact counts.
    pub count_weighted: Option<AngleFit>,
    /// θ = θ₀ + k f, bins unweighted.
    pub free_intercept: Option<AngleFit>,
}

/// (f_b, θ_b, weight) of the non-empty bins.
fn points(bins: &[AngleBin], weighted: bool) -> Vec<(f64, f64, f64)> {
    bins.iter()
        .filter_map(|b| {
            b.mean_theta_rad.map(|t| {
                let w = if weighted { b.count as f64 } else { 1.0 };
                (b.f_center, t, w)
            })
        })
        .collect()
}

fn make(formula: &str, pts: &[(f64, f64, f64)], theta0: f64, k: f64) -> AngleFit {
    let sw: f64 = pts.iter().map(|p| p.2).sum();
    let tbar = pts.iter().map(|p| p.2 * p.1).sum::<f64>() / sw;
    let rss: f64 = pts
        .iter()
        .map(|(f, t, w)| w * (t - theta0 - k * f).powi(2))
        .sum();
    let tss: f64 = pts.iter().map(|(_, t, w)| w * (t - tbar).powi(2)).sum();
    AngleFit {
        formula: formula.into(),
        k_rad_per_f: k,
        k_deg_per_f: k.to_degrees(),
        k_stderr: None,
        theta0_deg: theta0.to_degrees(),
        theta0_stderr_deg: None,
        theta_at_0_deg: theta0.to_degrees(),
        theta_at_8_deg: (theta0 + k * THETA_END_F).to_degrees(),
        r2: (tss > 0.0).then(|| 1.0 - rss / tss),
        n_bins: pts.len(),
    }
}

fn fixed(pts: &[(f64, f64, f64)], formula: &str) -> Option<AngleFit> {
    let sff: f64 = pts.iter().map(|(f, _, w)| w * f * f).sum();
    if pts.len() < 2 || sff <= 0.0 {
        return None;
    }
    let k = pts
        .iter()
        .map(|(f, t, w)| w * f * (t - FRAC_PI_4))
        .sum::<f64>()
        / sff;
    let mut fit = make(formula, pts, FRAC_PI_4, k);
    let rss: f64 = pts
        .iter()
        .map(|(f, t, w)| w * (t - FRAC_PI_4 - k * f).powi(2))
        .sum();
    // Weights as inverse variances up to a common σ² (a bin mean of n_b contacts has variance
    // σ²/n_b): σ̂² = RSS_w/(n − 1) and var k = σ̂²/Σ w f², for either weighting.
    fit.k_stderr = Some((rss / ((pts.len() - 1) as f64 * sff)).sqrt());
    Some(fit)
}

fn free(pts: &[(f64, f64, f64)]) -> Option<AngleFit> {
    let n = pts.len();
    if n < 2 {
        return None;
    }
    let nf = n as f64;
    let fbar = pts.iter().map(|p| p.0).sum::<f64>() / nf;
    let tbar = pts.iter().map(|p| p.1).sum::<f64>() / nf;
    let sff: f64 = pts.iter().map(|(f, _, _)| (f - fbar).powi(2)).sum();
    if sff <= 0.0 {
        return None;
    }
    let sft: f64 = pts.iter().map(|(f, t, _)| (f - fbar) * (t - tbar)).sum();
    let k = sft / sff;
    let theta0 = tbar - k * fbar;
    let mut fit = make(
        "theta = theta0 + k f, least squares on the non-empty bins' means (unweighted)",
        pts,
        theta0,
        k,
    );
    let rss: f64 = pts
        .iter()
        .map(|(f, t, _)| (t - theta0 - k * f).powi(2))
        .sum();
    if n > 2 {
        let s2 = rss / (nf - 2.0);
        fit.k_stderr = Some((s2 / sff).sqrt());
        fit.theta0_stderr_deg = Some((s2 * (1.0 / nf + fbar * fbar / sff)).sqrt().to_degrees());
    }
    Some(fit)
}

/// The three straight-line fits of θ(f) on `bins` (see the module documentation).
pub fn angle_fits(bins: &[AngleBin]) -> AngleFits {
    AngleFits {
        fixed_intercept: fixed(
            &points(bins, false),
            "theta = pi/4 + k f, least squares on the non-empty bins' means (unweighted)",
        ),
        count_weighted: fixed(
            &points(bins, true),
            "theta = pi/4 + k f, least squares on the bins' means weighted by their contact counts",
        ),
        free_intercept: free(&points(bins, false)),
    }
}
