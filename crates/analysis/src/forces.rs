//! Contact-force statistics: f = |F|/⟨|F|⟩, the distribution P(f) and its fits, the chain length
//! L(f) and the angle to gravity θ(f) (Sun & Wang 2008 eqs. 9–10; docs/model.md §6).

use std::collections::BTreeMap;
use std::f64::consts::FRAC_PI_4;

use serde::Serialize;

pub use crate::angle_fits::AngleBin;
use crate::angle_fits::{angle_fits, AngleFits};
use crate::fit::{gamma_mle, levenberg_marquardt, special::ln_gamma};
use crate::frame::Frame;

/// Per-contact force magnitudes and their normalisation.
#[derive(Debug, Clone, Serialize)]
pub struct ContactForces {
    /// ⟨|F|⟩ over grain–grain contacts (N).
    pub mean_force_n: f64,
    /// f = |F|/⟨|F|⟩ for every contact, in the frame's contact order (wall contacts too, normalised
    /// by the same grain–grain mean; they take no part in the statistics).
    pub f: Vec<f64>,
    /// |F| (N) for every contact: √(f_n² + f_t²), or |f_n| when normal-only.
    pub magnitude_n: Vec<f64>,
    /// Indices of the grain–grain contacts.
    pub grain_grain: Vec<usize>,
    /// Whether |F| is the normal force only.
    pub normal_only: bool,
}

/// Computes |F| per contact (the resultant √(f_n² + f_t²) by default, |f_n| with `normal_only`)
/// and f = |F|/⟨|F|⟩ with the mean over grain–grain contacts.
pub fn contact_forces(frame: &Frame, normal_only: bool) -> ContactForces {
    let magnitude_n: Vec<f64> = frame
        .contacts
        .iter()
        .map(|c| {
            if normal_only {
                c.fn_.abs()
            } else {
                c.fn_.hypot(c.ft)
            }
        })
        .collect();
    let grain_grain: Vec<usize> = (0..frame.contacts.len())
        .filter(|&k| frame.contacts[k].is_grain_grain())
        .collect();
    let mean = if grain_grain.is_empty() {
        0.0
    } else {
        grain_grain.iter().map(|&k| magnitude_n[k]).sum::<f64>() / grain_grain.len() as f64
    };
    let f = magnitude_n
        .iter()
        .map(|m| if mean > 0.0 { m / mean } else { 0.0 })
        .collect();
    ContactForces {
        mean_force_n: mean,
        f,
        magnitude_n,
        grain_grain,
        normal_only,
    }
}

/// f normalised by depth: f_ℓ = |F|/⟨|F|⟩_ℓ, the mean taken over the contacts whose contact point
/// lies in the same horizontal layer ℓ = ⌊(y − y_min)/h⌋ of height `layer` (m).
///
/// Under gravity the mean force grows with depth (p ≈ ρ g φ (H − y)), so the global f of
/// [`contact_forces`] mixes distributions of different scales; f_ℓ removes that gradient. A top
/// layer holding fewer than half as many contacts as the mean layer is merged into the one below
/// it (the free surface would otherwise make a few-contact layer). Returns one value per input.
pub fn layer_normalised(magnitudes: &[f64], ys: &[f64], layer: f64) -> Vec<f64> {
    let n = magnitudes.len().min(ys.len());
    if n == 0 || !(layer > 0.0 && layer.is_finite()) {
        return vec![0.0; n];
    }
    let y_min = ys[..n].iter().copied().fold(f64::INFINITY, f64::min);
    let index = |y: f64| (((y - y_min) / layer).floor().max(0.0)) as usize;
    let top = ys[..n].iter().map(|&y| index(y)).max().unwrap_or(0);
    let mut count = vec![0usize; top + 1];
    for &y in &ys[..n] {
        count[index(y)] += 1;
    }
    let merge_top = top > 0 && 2 * count[top] * (top + 1) < n;
    let layer_of = |y: f64| {
        let k = index(y);
        if merge_top && k == top {
            top - 1
        } else {
            k
        }
    };
    let mut sum = vec![0.0; top + 1];
    let mut cnt = vec![0usize; top + 1];
    for k in 0..n {
        let l = layer_of(ys[k]);
        sum[l] += magnitudes[k];
        cnt[l] += 1;
    }
    (0..n)
        .map(|k| {
            let l = layer_of(ys[k]);
            let mean = sum[l] / cnt[l] as f64;
            if mean > 0.0 {
                magnitudes[k] / mean
            } else {
                0.0
            }
        })
        .collect()
}

/// θ = arccos(|v̂·ĝ|) with ĝ = (0, −1): the angle between the line of `v` and gravity, folded into
/// [0, π/2] (a vector and its opposite give the same angle). 0 for a zero vector.
pub fn angle_to_gravity(v: [f64; 2]) -> f64 {
    let l = v[0].hypot(v[1]);
    if l == 0.0 {
        return 0.0;
    }
    (v[1].abs() / l).min(1.0).acos()
}

/// How the f-bins of the densities are spaced (`--pf-bins`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BinScale {
    /// Equal widths Δf = f_max/n on [0, f_max] (the default, and the paper's reading).
    #[default]
    Linear,
    /// Bin 0 = [0, f_max·10^−[`LOG_DECADES`]], the other n − 1 bins equal in ln f up to f_max.
    Log,
}

impl BinScale {
    /// Parses "linear" or "log"; `None` for anything else.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "linear" => Some(BinScale::Linear),
            "log" => Some(BinScale::Log),
            _ => None,
        }
    }
}

/// Decades of f spanned by the log-spaced bins below f_max (their first bin holds the rest down
/// to 0). Two, not three: with 40 bins and f_max ≈ 8, a third decade puts bins of width ~0.002
/// at f ~ 0.01 that expect well under one contact each on a 1500-grain pile, and the
/// least-squares fits of the number densities then chase those bins (on the 1500-grain μ = 0.75
/// pile P(f) gave β = 8.6 with three decades, 0.40 with two; 0.49 on linear bins).
pub const LOG_DECADES: f64 = 2.0;

/// Bins of f on [0, f_max]: equal widths ([`FBins::new`]) or log-spaced ([`FBins::log`]); the last
/// bin is closed so that f = f_max falls in it.
#[derive(Debug, Clone, Serialize)]
pub struct FBins {
    /// Number of bins.
    pub n: usize,
    /// Upper edge of the last bin.
    pub f_max: f64,
    /// Bin width Δf = f_max / n (linear bins; for log bins see [`FBins::width_of`]).
    pub width: f64,
    /// The spacing.
    pub scale: BinScale,
    /// The n + 1 edges of log-spaced bins (empty for linear bins, whose edges are k·Δf).
    #[serde(skip)]
    log_edges: Vec<f64>,
}

impl FBins {
    /// `n` equal bins over [0, f_max] (n ≥ 1, f_max > 0 enforced).
    pub fn new(n: usize, f_max: f64) -> Self {
        let n = n.max(1);
        let f_max = if f_max > 0.0 && f_max.is_finite() {
            f_max
        } else {
            1.0
        };
        FBins {
            n,
            f_max,
            width: f_max / n as f64,
            scale: BinScale::Linear,
            log_edges: Vec::new(),
        }
    }

    /// `n` bins over [0, f_max] (n ≥ 2 enforced): edges e₀ = 0 and
    /// e_k = f_max·10^{−D (n−k)/(n−1)} for k = 1..n, D = [`LOG_DECADES`]; so bin 0 is
    /// [0, f_max·10^−D] and bins 1..n−1 have equal ratios e_{k+1}/e_k = 10^{D/(n−1)}.
    pub fn log(n: usize, f_max: f64) -> Self {
        let lin = FBins::new(n.max(2), f_max);
        let (n, top) = (lin.n, lin.f_max);
        let mut edges = vec![0.0];
        edges.extend(
            (1..=n).map(|k| top * 10f64.powf(-LOG_DECADES * (n - k) as f64 / (n - 1) as f64)),
        );
        edges[n] = top;
        FBins {
            scale: BinScale::Log,
            log_edges: edges,
            ..lin
        }
    }

    /// Bins of the given spacing (see [`FBins::new`], [`FBins::log`]).
    pub fn with_scale(scale: BinScale, n: usize, f_max: f64) -> Self {
        match scale {
            BinScale::Linear => FBins::new(n, f_max),
            BinScale::Log => FBins::log(n, f_max),
        }
    }

    /// The bin of f, `None` when f > f_max (or negative / not finite).
    pub fn index(&self, f: f64) -> Option<usize> {
        if !(f >= 0.0 && f <= self.f_max) {
            return None;
        }
        if self.log_edges.is_empty() {
            return Some(((f / self.width) as usize).min(self.n - 1));
        }
        let above = self.log_edges.partition_point(|&e| e <= f);
        Some(above.saturating_sub(1).min(self.n - 1))
    }

    /// (lower edge, upper edge, centre) of bin k; the centre is the arithmetic midpoint for both
    /// spacings (where a bin's mean density is met to second order in its width).
    pub fn edges(&self, k: usize) -> (f64, f64, f64) {
        if self.log_edges.is_empty() {
            let lo = k as f64 * self.width;
            return (lo, lo + self.width, lo + 0.5 * self.width);
        }
        let (lo, hi) = (self.log_edges[k], self.log_edges[k + 1]);
        (lo, hi, 0.5 * (lo + hi))
    }

    /// Width f_hi − f_lo of bin k (Δf for linear bins).
    pub fn width_of(&self, k: usize) -> f64 {
        if self.log_edges.is_empty() {
            self.width
        } else {
            self.log_edges[k + 1] - self.log_edges[k]
        }
    }

    /// Δf for linear bins, `None` for log bins (whose widths vary: f_hi − f_lo per bin).
    pub fn uniform_width(&self) -> Option<f64> {
        self.log_edges.is_empty().then_some(self.width)
    }

    /// What p means on these bins, for the `notes` of a density.
    pub fn density_note(&self, what: &str) -> Option<String> {
        (self.scale == BinScale::Log).then(|| {
            format!(
                "log-spaced bins (bin 0 = [0, {:.3e}], then {} bins equal in ln f up to {:.4}): \
                 p of {what} is a density per unit f, p = share / (f_hi - f_lo), so that the fits \
                 use the same k f^alpha exp(-beta f) as on linear bins; the density per unit ln f is f p",
                self.edges(0).1,
                self.n - 1,
                self.f_max
            )
        })
    }
}

/// One bin of P(f).
#[derive(Debug, Clone, Serialize)]
pub struct PfBin {
    /// Lower edge.
    pub f_lo: f64,
    /// Upper edge.
    pub f_hi: f64,
    /// Centre.
    pub f_center: f64,
    /// Number of grain–grain contacts in the bin.
    pub count: usize,
    /// P = count / (N Δf), so that Σ P Δf = 1.
    pub p: f64,
}

/// One bin of L(f) = Σ |r_ij| over the contacts in the bin.
#[derive(Debug, Clone, Serialize)]
pub struct LengthBin {
    /// Lower edge.
    pub f_lo: f64,
    /// Upper edge.
    pub f_hi: f64,
    /// Centre.
    pub f_center: f64,
    /// Number of contacts.
    pub count: usize,
    /// L = Σ |r_ij| (m).
    pub sum_length_m: f64,
}

/// A fitted curve with its parameters, standard errors and goodness of fit.
#[derive(Debug, Clone, Serialize)]
pub struct FitReport {
    /// The fitted formula.
    pub formula: String,
    /// Parameters by name (flattened into the JSON object).
    #[serde(flatten)]
    pub params: BTreeMap<String, f64>,
    /// Standard errors by parameter name.
    pub stderr: BTreeMap<String, f64>,
    /// r² of the curve against the binned data.
    pub r2: Option<f64>,
    /// Residual sum of squares against the binned data.
    pub rss: Option<f64>,
    /// ∫₀^∞ P df of the fitted curve (P(f) fits only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub integral: Option<f64>,
    /// Mean of the fitted curve taken as a density, ∫ f P df / ∫ P df (P(f) fits only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_f: Option<f64>,
    /// Whether |mean_f − 1| ≤ 5 % (⟨f⟩ = 1 by construction of f).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean_consistent: Option<bool>,
    /// Peak position of the fitted curve.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub peak_f: Option<f64>,
    /// Other numbers (e.g. the log-likelihood).
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub extra: BTreeMap<String, f64>,
    /// Whether the optimiser converged.
    pub converged: bool,
}

impl FitReport {
    /// Parameter by name (NaN if absent).
    pub fn get(&self, name: &str) -> f64 {
        self.params.get(name).copied().unwrap_or(f64::NAN)
    }
}

/// The paper's form P(f) = k f^α e^{−βf} (eq. 9).
pub fn power_exp(f: f64, k: f64, alpha: f64, beta: f64) -> f64 {
    if f <= 0.0 {
        return if alpha > 0.0 {
            0.0
        } else if alpha == 0.0 {
            k
        } else {
            f64::INFINITY
        };
    }
    k * f.powf(alpha) * (-beta * f).exp()
}

/// Radjai et al. 1996 two-regime form: P = k f^α for f < 1, P = k e^{β(1−f)} for f ≥ 1
/// (continuous at f = 1).
pub fn radjai(f: f64, k: f64, alpha: f64, beta: f64) -> f64 {
    if f < 1.0 {
        power_exp(f, k, alpha, 0.0)
    } else {
        k * (beta * (1.0 - f)).exp()
    }
}

/// Mueth et al. 1998 form P(f) = a (1 − b e^{−f²}) e^{−βf}.
pub fn mueth(f: f64, a: f64, b: f64, beta: f64) -> f64 {
    a * (1.0 - b * (-f * f).exp()) * (-beta * f).exp()
}

/// ∫₀^∞ P df and the mean ∫ f P df / ∫ P df by the midpoint rule on [0, 60] (Δf = 5·10⁻⁴);
/// `None` if not finite.
pub fn curve_moments(p: &dyn Fn(f64) -> f64) -> (Option<f64>, Option<f64>) {
    let (n, top) = (120_000, 60.0);
    let h = top / n as f64;
    let (mut i0, mut i1) = (0.0, 0.0);
    for k in 0..n {
        let f = (k as f64 + 0.5) * h;
        let v = p(f);
        i0 += v * h;
        i1 += f * v * h;
    }
    let i0 = i0.is_finite().then_some(i0);
    let mean = i0.and_then(|z| (z != 0.0 && i1.is_finite()).then_some(i1 / z));
    (i0, mean)
}

fn grid_peak(p: &dyn Fn(f64) -> f64) -> Option<f64> {
    let mut best: Option<(f64, f64)> = None;
    for k in 0..=20_000 {
        let f = k as f64 * 5e-4;
        let v = p(f);
        if v.is_finite() && best.is_none_or(|(_, b)| v > b) {
            best = Some((f, v));
        }
    }
    best.map(|(f, _)| f)
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

fn r2_against(xs: &[f64], ys: &[f64], p: &dyn Fn(f64) -> f64) -> (Option<f64>, Option<f64>) {
    if ys.is_empty() {
        return (None, None);
    }
    let ybar = ys.iter().sum::<f64>() / ys.len() as f64;
    let tss: f64 = ys.iter().map(|y| (y - ybar).powi(2)).sum();
    let rss: f64 = xs.iter().zip(ys).map(|(&x, &y)| (y - p(x)).powi(2)).sum();
    let r2 = if tss > 0.0 { 1.0 - rss / tss } else { f64::NAN };
    (finite(r2), finite(rss))
}

fn names(v: &[&str]) -> Vec<String> {
    v.iter().map(|s| s.to_string()).collect()
}

/// The least-squares fit of k f^α e^{−βf} to histogram points (xs, ys) from `start`
/// (Levenberg–Marquardt), reported with its curve's peak α/β (0 when α ≤ 0 or β ≤ 0).
pub(crate) fn power_exp_least_squares(
    formula: &str,
    xs: &[f64],
    ys: &[f64],
    start: &[f64; 3],
) -> Option<FitReport> {
    let model = |f: f64, p: &[f64]| power_exp(f, p[0], p[1], p[2]);
    levenberg_marquardt(&model, xs, ys, start).map(|fit| {
        let p = fit.params.clone();
        let curve = move |f: f64| power_exp(f, p[0], p[1], p[2]);
        let mut r = report_from(
            formula,
            &["k", "alpha", "beta"],
            (&fit.params, &fit.stderr),
            fit.converged,
            (xs, ys),
            &curve,
            true,
        );
        let (al, be) = (fit.params[1], fit.params[2]);
        r.peak_f = Some(if al > 0.0 && be > 0.0 { al / be } else { 0.0 });
        r
    })
}

pub(crate) fn report_from(
    formula: &str,
    pnames: &[&str],
    (params, stderr): (&[f64], &[f64]),
    converged: bool,
    (xs, ys): (&[f64], &[f64]),
    curve: &dyn Fn(f64) -> f64,
    density: bool,
) -> FitReport {
    let pn = names(pnames);
    let (r2, rss) = r2_against(xs, ys, curve);
    let (integral, mean_f, peak_f) = if density {
        let (i, m) = curve_moments(curve);
        (i, m, grid_peak(curve))
    } else {
        (None, None, None)
    };
    FitReport {
        formula: formula.into(),
        params: pn.iter().cloned().zip(params.iter().copied()).collect(),
        stderr: pn.into_iter().zip(stderr.iter().copied()).collect(),
        r2,
        rss,
        integral,
        mean_f,
        mean_consistent: mean_f.map(|m| (m - 1.0).abs() <= 0.05),
        peak_f,
        extra: BTreeMap::new(),
        converged,
    }
}

/// P(f) with its four fits.
#[derive(Debug, Clone, Serialize)]
pub struct PfAnalysis {
    /// Peak of the histogram: centre of the bin of largest p (the fullest bin on linear bins).
    pub peak_f: Option<f64>,
    /// Bin width Δf (linear bins; `null` for log bins, whose widths are f_hi − f_lo).
    pub bin_width: Option<f64>,
    /// "linear" or "log" (see [`BinScale`]).
    pub bin_scale: BinScale,
    /// Contacts with f above the last bin (0 with the default range).
    pub overflow: usize,
    /// The normalised histogram, Σ P Δf = 1.
    pub histogram: Vec<PfBin>,
    /// Paper eq. 9, k f^α e^{−βf}, by nonlinear least squares on the histogram (as the paper).
    pub fit_least_squares: Option<FitReport>,
    /// The same shape as a normalised density by maximum likelihood on the f values: a Gamma law,
    /// α = shape − 1, β = rate, k = β^{α+1}/Γ(α+1); standard errors from the Fisher information.
    pub fit_mle: Option<FitReport>,
    /// Radjai et al. 1996 two-regime form, least squares on the histogram.
    pub fit_radjai: Option<FitReport>,
    /// Mueth et al. 1998 form, least squares on the histogram.
    pub fit_mueth: Option<FitReport>,
    /// Remarks, e.g. where a fitted curve's mean disagrees with ⟨f⟩ = 1.
    pub notes: Vec<String>,
}

/// Builds P(f) = count/(N Δf) over grain–grain contacts and fits it (see [`PfAnalysis`]).
pub fn pf_analysis(fs: &[f64], bins: &FBins) -> PfAnalysis {
    let n = fs.len();
    let mut counts = vec![0usize; bins.n];
    let mut overflow = 0;
    for &f in fs {
        match bins.index(f) {
            Some(k) => counts[k] += 1,
            None => overflow += 1,
        }
    }
    let histogram: Vec<PfBin> = (0..bins.n)
        .map(|k| {
            let (lo, hi, c) = bins.edges(k);
            let p = if n > 0 {
                counts[k] as f64 / (n as f64 * bins.width_of(k))
            } else {
                0.0
            };
            PfBin {
                f_lo: lo,
                f_hi: hi,
                f_center: c,
                count: counts[k],
                p,
            }
        })
        .collect();
    let peak_f = if n == 0 {
        None
    } else {
        let p = |k: usize| histogram[k].p;
        let kmax = (0..bins.n).fold(0, |b, k| if p(k) > p(b) { k } else { b });
        Some(histogram[kmax].f_center)
    };
    let xs: Vec<f64> = histogram.iter().map(|b| b.f_center).collect();
    let ys: Vec<f64> = histogram.iter().map(|b| b.p).collect();
    let mut notes: Vec<String> = bins.density_note("P(f)").into_iter().collect();

    let mle = gamma_mle(fs);
    let fit_mle = mle.as_ref().map(|m| {
        let (k, al, be) = (m.k, m.shape - 1.0, m.rate);
        let curve = move |f: f64| power_exp(f, k, al, be);
        let mut r = report_from(
            "P(f) = k f^alpha exp(-beta f), Gamma law by maximum likelihood, k = beta^(alpha+1)/Gamma(alpha+1)",
            &["k", "alpha", "beta"],
            (&[k, al, be], &[m.k_stderr, m.shape_stderr, m.rate_stderr]),
            true,
            (&xs, &ys),
            &curve,
            true,
        );
        r.peak_f = Some(if al > 0.0 { al / be } else { 0.0 });
        r.extra.insert("log_likelihood".into(), m.log_likelihood);
        r.extra.insert("n_samples".into(), m.n as f64);
        r.extra.insert("cov_alpha_beta".into(), m.covariance);
        r
    });
    if n > 0 && mle.as_ref().is_some_and(|m| m.n < n) {
        notes.push(format!(
            "MLE used the {} contacts with f > 0 of {n}",
            mle.as_ref().map_or(0, |m| m.n)
        ));
    }

    let start = mle
        .as_ref()
        .map_or([1.0, 1.0, 2.0], |m| [m.k, m.shape - 1.0, m.rate]);
    let fit_ls = power_exp_least_squares(
        "P(f) = k f^alpha exp(-beta f), nonlinear least squares on the histogram",
        &xs,
        &ys,
        &start,
    )
    .map(|mut r| {
        let (al, be) = (r.params["alpha"], r.params["beta"]);
        // The normalisation the shape would need: β^{α+1}/Γ(α+1).
        if al > -1.0 && be > 0.0 {
            r.extra.insert(
                "k_normalised".into(),
                ((al + 1.0) * be.ln() - ln_gamma(al + 1.0)).exp(),
            );
        }
        r
    });

    let k1 = histogram
        .iter()
        .min_by(|a, b| {
            (a.f_center - 1.0)
                .abs()
                .total_cmp(&(b.f_center - 1.0).abs())
        })
        .map_or(0.5, |b| b.p.max(1e-3));
    let model_r = |f: f64, p: &[f64]| radjai(f, p[0], p[1], p[2]);
    let fit_radjai = levenberg_marquardt(&model_r, &xs, &ys, &[k1, 0.5, 1.5]).map(|fit| {
        let p = fit.params.clone();
        let curve = move |f: f64| radjai(f, p[0], p[1], p[2]);
        report_from(
            "Radjai 1996: P = k f^alpha (f < 1), P = k exp(beta (1 - f)) (f >= 1), least squares",
            &["k", "alpha", "beta"],
            (&fit.params, &fit.stderr),
            fit.converged,
            (&xs, &ys),
            &curve,
            true,
        )
    });
    let model_m = |f: f64, p: &[f64]| mueth(f, p[0], p[1], p[2]);
    let fit_mueth = levenberg_marquardt(&model_m, &xs, &ys, &[3.0, 0.75, 1.5]).map(|fit| {
        let p = fit.params.clone();
        let curve = move |f: f64| mueth(f, p[0], p[1], p[2]);
        report_from(
            "Mueth 1998: P(f) = a (1 - b exp(-f^2)) exp(-beta f), least squares",
            &["a", "b", "beta"],
            (&fit.params, &fit.stderr),
            fit.converged,
            (&xs, &ys),
            &curve,
            true,
        )
    });
    for (name, fit) in [
        ("fit_least_squares", &fit_ls),
        ("fit_mle", &fit_mle),
        ("fit_radjai", &fit_radjai),
        ("fit_mueth", &fit_mueth),
    ] {
        if let Some(fit) = fit {
            if fit.mean_consistent == Some(false) {
                notes.push(format!(
                    "{name}: the fitted curve's mean {:.3} disagrees with <f> = 1 by more than 5 %",
                    fit.mean_f.unwrap_or(f64::NAN)
                ));
            }
            if let Some(i) = fit.integral {
                if (i - 1.0).abs() > 0.05 {
                    notes.push(format!(
                        "{name}: the fitted curve integrates to {i:.3}, not 1"
                    ));
                }
            }
        }
    }
    if overflow > 0 {
        notes.push(format!(
            "{overflow} contacts lie above f_max and are not binned"
        ));
    }
    PfAnalysis {
        peak_f,
        bin_width: bins.uniform_width(),
        bin_scale: bins.scale,
        overflow,
        histogram,
        fit_least_squares: fit_ls,
        fit_mle,
        fit_radjai,
        fit_mueth,
        notes,
    }
}

/// L(f) with its fit A e^{−λf}.
#[derive(Debug, Clone, Serialize)]
pub struct ChainLengthAnalysis {
    /// L per bin: Σ |r_ij| (m) over the grain–grain contacts in the bin.
    pub bins: Vec<LengthBin>,
    /// Σ |r_ij| over all grain–grain contacts (m); equals Σ over bins when nothing overflows.
    pub total_length_m: f64,
    /// A e^{−λf} by nonlinear least squares on the bins (A in m).
    pub fit: Option<FitReport>,
}

/// L(f) = Σ_{contacts in the f-bin} |r_ij| (eq. 10) and its fit A e^{−λf}.
pub fn chain_length(fs: &[f64], lengths: &[f64], bins: &FBins) -> ChainLengthAnalysis {
    let mut count = vec![0usize; bins.n];
    let mut sum = vec![0.0; bins.n];
    for (&f, &l) in fs.iter().zip(lengths) {
        if let Some(k) = bins.index(f) {
            count[k] += 1;
            sum[k] += l;
        }
    }
    let bins_out: Vec<LengthBin> = (0..bins.n)
        .map(|k| {
            let (lo, hi, c) = bins.edges(k);
            LengthBin {
                f_lo: lo,
                f_hi: hi,
                f_center: c,
                count: count[k],
                sum_length_m: sum[k],
            }
        })
        .collect();
    let xs: Vec<f64> = bins_out.iter().map(|b| b.f_center).collect();
    let ys: Vec<f64> = bins_out.iter().map(|b| b.sum_length_m).collect();
    // Start from a log-linear regression on the positive bins.
    let pos: Vec<(f64, f64)> = xs
        .iter()
        .zip(&ys)
        .filter(|(_, y)| **y > 0.0)
        .map(|(x, y)| (*x, y.ln()))
        .collect();
    let start = if pos.len() >= 2 {
        let m = pos.len() as f64;
        let (sx, sy) = pos.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
        let (mx, my) = (sx / m, sy / m);
        let sxx: f64 = pos.iter().map(|(x, _)| (x - mx).powi(2)).sum();
        let sxy: f64 = pos.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
        let slope = if sxx > 0.0 { sxy / sxx } else { -1.0 };
        [(my - slope * mx).exp(), -slope]
    } else {
        [ys.iter().cloned().fold(0.0, f64::max).max(1e-12), 1.0]
    };
    let model = |f: f64, p: &[f64]| p[0] * (-p[1] * f).exp();
    let fit = levenberg_marquardt(&model, &xs, &ys, &start).map(|fit| {
        let p = fit.params.clone();
        let curve = move |f: f64| p[0] * (-p[1] * f).exp();
        report_from(
            "L(f) = A exp(-lambda f), nonlinear least squares on the bins (A in m)",
            &["A", "lambda"],
            (&fit.params, &fit.stderr),
            fit.converged,
            (&xs, &ys),
            &curve,
            false,
        )
    });
    ChainLengthAnalysis {
        bins: bins_out,
        total_length_m: lengths.iter().sum(),
        fit,
    }
}

/// θ(f) for one direction (branch vector or force) with the fit θ = π/4 + k f.
#[derive(Debug, Clone, Serialize)]
pub struct AngleCurve {
    /// Which direction: "branch vector r_ij" or "contact force F".
    pub direction: String,
    /// Mean angle to gravity per bin.
    pub bins: Vec<AngleBin>,
    /// k (rad per unit f) of θ = π/4 + k f, least squares on the non-empty bins' means (unweighted).
    pub fit_k: Option<f64>,
    /// Standard error of k (rad).
    pub fit_k_stderr: Option<f64>,
    /// k in degrees per unit f.
    pub fit_k_deg: Option<f64>,
    /// r² of the fit against the bin means.
    pub r2: Option<f64>,
    /// The fixed-intercept, count-weighted and free-intercept lines with θ_fit(0) and θ_fit(8).
    pub fits: AngleFits,
    /// Mean θ (degrees) of the contacts with f ≥ 5 (each contact once, not per bin).
    pub mean_theta_f_ge_5_deg: Option<f64>,
    /// Contacts with f ≥ 5.
    pub n_f_ge_5: usize,
}

/// Mean angle to gravity per f-bin and the one-parameter fit θ = π/4 + k f,
/// k = Σ f_b (θ_b − π/4) / Σ f_b² over non-empty bins.
pub fn angle_curve(direction: &str, fs: &[f64], thetas: &[f64], bins: &FBins) -> AngleCurve {
    let mut count = vec![0usize; bins.n];
    let mut sum = vec![0.0; bins.n];
    for (&f, &t) in fs.iter().zip(thetas) {
        if let Some(k) = bins.index(f) {
            count[k] += 1;
            sum[k] += t;
        }
    }
    let bins_out: Vec<AngleBin> = (0..bins.n)
        .map(|k| {
            let (lo, hi, c) = bins.edges(k);
            let m = (count[k] > 0).then(|| sum[k] / count[k] as f64);
            AngleBin {
                f_lo: lo,
                f_hi: hi,
                f_center: c,
                count: count[k],
                mean_theta_rad: m,
                mean_theta_deg: m.map(f64::to_degrees),
            }
        })
        .collect();
    let pts: Vec<(f64, f64)> = bins_out
        .iter()
        .filter_map(|b| b.mean_theta_rad.map(|t| (b.f_center, t)))
        .collect();
    let sff: f64 = pts.iter().map(|(f, _)| f * f).sum();
    let (fit_k, fit_k_stderr, r2) = if pts.len() >= 2 && sff > 0.0 {
        let k = pts.iter().map(|(f, t)| f * (t - FRAC_PI_4)).sum::<f64>() / sff;
        let rss: f64 = pts
            .iter()
            .map(|(f, t)| (t - FRAC_PI_4 - k * f).powi(2))
            .sum();
        let se = (rss / (pts.len() - 1) as f64 / sff).sqrt();
        let tbar = pts.iter().map(|(_, t)| t).sum::<f64>() / pts.len() as f64;
        let tss: f64 = pts.iter().map(|(_, t)| (t - tbar).powi(2)).sum();
        (Some(k), Some(se), (tss > 0.0).then(|| 1.0 - rss / tss))
    } else {
        (None, None, None)
    };
    let strong: Vec<f64> = fs
        .iter()
        .zip(thetas)
        .filter(|(&f, _)| f >= 5.0)
        .map(|(_, &t)| t)
        .collect();
    AngleCurve {
        direction: direction.into(),
        fits: angle_fits(&bins_out),
        bins: bins_out,
        fit_k,
        fit_k_stderr,
        fit_k_deg: fit_k.map(f64::to_degrees),
        r2,
        mean_theta_f_ge_5_deg: (!strong.is_empty())
            .then(|| (strong.iter().sum::<f64>() / strong.len() as f64).to_degrees()),
        n_f_ge_5: strong.len(),
    }
}
