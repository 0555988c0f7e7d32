//! The force-weighted P(f): the share of the total force carried by the contacts of each f-bin,
//! p_w(f) = Σ_{bin} f / (Σ_all f · Δf) → f·P(f)/⟨f⟩ = f·P(f) (⟨f⟩ = 1), with the fits of `pf`.
//!
//! Why it exists (docs/analysis.md): any number density of f = |F|/⟨|F|⟩ has mean 1, yet the
//! paper's fitted k f^α e^{−βf} curves have means (α+1)/β = 1.73 (μ = 0) and 2.34 (μ = 0.75) and
//! peak above 1; the force-weighted density has mean ⟨f²⟩ and peaks near 1, as the paper's do.

use serde::Serialize;

use crate::fit::gamma_mle_weighted;
use crate::forces::{power_exp, power_exp_least_squares, report_from, BinScale, FBins, FitReport};

/// One bin of the force-weighted density.
#[derive(Debug, Clone, Serialize)]
pub struct WeightedBin {
    /// Lower edge.
    pub f_lo: f64,
    /// Upper edge.
    pub f_hi: f64,
    /// Centre.
    pub f_center: f64,
    /// Number of grain–grain contacts in the bin.
    pub count: usize,
    /// Σ f over the bin's contacts.
    pub sum_f: f64,
    /// p_w = sum_f / (Σ_all f · (f_hi − f_lo)), so that Σ p_w Δf = 1 when nothing overflows.
    pub p: f64,
}

/// The force-weighted density and its fits (analysis.json `pf_weighted`).
#[derive(Debug, Clone, Serialize)]
pub struct PfWeighted {
    /// The mode α/β of the least-squares curve (0 when α ≤ 0), read as one reads a peak off the
    /// paper's fitted curves.
    pub peak_f: Option<f64>,
    /// Centre of the bin of largest p_w.
    pub peak_bin_f: Option<f64>,
    /// Bin width Δf (linear bins; `null` for log bins).
    pub bin_width: Option<f64>,
    /// "linear" or "log", as for `pf`.
    pub bin_scale: BinScale,
    /// The histogram (the same bins and the same f as `pf`).
    pub histogram: Vec<WeightedBin>,
    /// k f^α e^{−βf} by nonlinear least squares on the histogram (as the paper fits P(f)).
    pub fit_least_squares: Option<FitReport>,
    /// The Gamma law g(f; a, β) maximising Σ f_i ln g(f_i): the size-biased form of a Gamma
    /// number density Gamma(a − 1, β); α = a − 1, k = β^a/Γ(a).
    pub fit_mle: Option<FitReport>,
    /// Mean of the force-weighted data, Σ f² / Σ f (= ⟨f²⟩ since ⟨f⟩ = 1); compare the fits' mean_f.
    pub mean_f: Option<f64>,
    /// Remarks (definition, the meaning of p on log bins, fit checks).
    pub notes: Vec<String>,
}

fn histogram(fs: &[f64], bins: &FBins, total: f64) -> (Vec<WeightedBin>, usize) {
    let mut count = vec![0usize; bins.n];
    let mut sum = vec![0.0; bins.n];
    let mut overflow = 0;
    for &f in fs {
        match bins.index(f) {
            Some(k) => {
                count[k] += 1;
                sum[k] += f;
            }
            None => overflow += 1,
        }
    }
    let bins_out = (0..bins.n)
        .map(|k| {
            let (lo, hi, c) = bins.edges(k);
            let p = if total > 0.0 {
                sum[k] / (total * bins.width_of(k))
            } else {
                0.0
            };
            WeightedBin {
                f_lo: lo,
                f_hi: hi,
                f_center: c,
                count: count[k],
                sum_f: sum[k],
                p,
            }
        })
        .collect();
    (bins_out, overflow)
}

/// Marks a density fit's mean as consistent when it lies within 5 % of the data's mean.
fn check_mean(mut r: FitReport, data_mean: Option<f64>) -> FitReport {
    r.mean_consistent = match (r.mean_f, data_mean) {
        (Some(m), Some(d)) if d > 0.0 => Some((m / d - 1.0).abs() <= 0.05),
        _ => None,
    };
    r
}

/// Builds the force-weighted density of the grain–grain f values on `bins` and fits it.
pub fn pf_weighted(fs: &[f64], bins: &FBins) -> PfWeighted {
    let total: f64 = fs.iter().filter(|f| f.is_finite()).sum();
    let (hist, overflow) = histogram(fs, bins, total);
    let mean_f = (total > 0.0).then(|| fs.iter().map(|f| f * f).sum::<f64>() / total);
    let mut notes = vec![
        "p_w(f) = sum of f over the bin / (sum of f over all grain-grain contacts * bin width): \
         the share of the total force per unit f, = f P(f) / <f>; its mean is <f^2>/<f>"
            .to_string(),
    ];
    notes.extend(bins.density_note("p_w(f)"));
    let peak_bin_f = (total > 0.0).then(|| {
        let k = (0..hist.len()).fold(0, |b, k| if hist[k].p > hist[b].p { k } else { b });
        hist[k].f_center
    });
    let xs: Vec<f64> = hist.iter().map(|b| b.f_center).collect();
    let ys: Vec<f64> = hist.iter().map(|b| b.p).collect();

    let mle = gamma_mle_weighted(fs, fs);
    let fit_mle = mle.as_ref().map(|m| {
        let (k, al, be) = (m.k, m.shape - 1.0, m.rate);
        let curve = move |f: f64| power_exp(f, k, al, be);
        let mut r = report_from(
            "p_w(f) = k f^alpha exp(-beta f): the Gamma law (shape alpha+1, rate beta) of largest \
             force-weighted likelihood sum f_i ln p_w(f_i), k = beta^(alpha+1)/Gamma(alpha+1); the \
             number density it implies is Gamma(shape alpha, rate beta)",
            &["k", "alpha", "beta"],
            (&[k, al, be], &[]),
            true,
            (&xs, &ys),
            &curve,
            true,
        );
        r.peak_f = Some(if al > 0.0 { al / be } else { 0.0 });
        r.extra.insert("n_samples".into(), m.n as f64);
        check_mean(r, mean_f)
    });
    let start = mle
        .as_ref()
        .map_or([1.0, 1.0, 1.0], |m| [m.k, m.shape - 1.0, m.rate]);
    let fit_ls = power_exp_least_squares(
        "p_w(f) = k f^alpha exp(-beta f), nonlinear least squares on the histogram",
        &xs,
        &ys,
        &start,
    )
    .map(|r| check_mean(r, mean_f));
    let peak_f = fit_ls.as_ref().and_then(|r| r.peak_f);
    for (name, fit) in [("fit_least_squares", &fit_ls), ("fit_mle", &fit_mle)] {
        if let Some(fit) = fit {
            if fit.mean_consistent == Some(false) {
                notes.push(format!(
                    "{name}: the fitted curve's mean {:.3} differs from the data's {:.3} by more than 5 %",
                    fit.mean_f.unwrap_or(f64::NAN),
                    mean_f.unwrap_or(f64::NAN)
                ));
            }
        }
    }
    if overflow > 0 {
        notes.push(format!(
            "{overflow} contacts lie above f_max and are not binned"
        ));
    }
    PfWeighted {
        peak_f,
        peak_bin_f,
        bin_width: bins.uniform_width(),
        bin_scale: bins.scale,
        histogram: hist,
        fit_least_squares: fit_ls,
        fit_mle,
        mean_f,
        notes,
    }
}

/// The paper's fitted k, α, β of P(f) = k f^α e^{−βf} (Sun & Wang 2008, §4.2, Fig. 5) at the two
/// frictions it quotes: (μ, k, α, β). Their means (α+1)/β are 1.73 and 2.34, which no number
/// density of f can have; they are best read as force-weighted densities (docs/analysis.md).
pub const PAPER_FITS: [(f64, f64, f64, f64); 2] =
    [(0.0, 1.859, 1.590, 1.498), (0.75, 0.689, 0.861, 0.794)];

/// The paper's (k, α, β) at friction `mu`, if it is one of the paper's two (within 10⁻⁹).
pub fn paper_fit(mu: f64) -> Option<(f64, f64, f64)> {
    PAPER_FITS
        .iter()
        .find(|p| (p.0 - mu).abs() < 1e-9)
        .map(|p| (p.1, p.2, p.3))
}
