//! Maximum-likelihood fit of a Gamma law to positive samples.

use serde::Serialize;

use super::special::{digamma, ln_gamma, trigamma};

/// The maximum-likelihood Gamma law P(f) = k f^α e^{−βf} with shape a = α + 1, rate β and
/// k = β^{α+1}/Γ(α+1), with standard errors from the inverse Fisher information
/// I = n [[ψ′(a), −1/β], [−1/β, a/β²]] (k's by the delta method).
#[derive(Debug, Clone, Serialize)]
pub struct GammaMle {
    /// Shape a = α + 1.
    pub shape: f64,
    /// Rate β.
    pub rate: f64,
    /// Standard error of the shape (= that of α).
    pub shape_stderr: f64,
    /// Standard error of the rate.
    pub rate_stderr: f64,
    /// Covariance of (shape, rate).
    pub covariance: f64,
    /// Normalisation k = β^a / Γ(a).
    pub k: f64,
    /// Standard error of k (delta method).
    pub k_stderr: f64,
    /// Log-likelihood at the maximum.
    pub log_likelihood: f64,
    /// Number of samples used (positive values only).
    pub n: usize,
}

/// Fits a Gamma law to the positive values of `xs` by maximum likelihood: the shape solves
/// ln a − ψ(a) = ln x̄ − ⟨ln x⟩ (Newton from Minka's start), the rate is a/x̄.
/// `None` with fewer than 2 positive values or when all are equal.
pub fn gamma_mle(xs: &[f64]) -> Option<GammaMle> {
    let pos: Vec<f64> = xs
        .iter()
        .copied()
        .filter(|x| *x > 0.0 && x.is_finite())
        .collect();
    let n = pos.len();
    if n < 2 {
        return None;
    }
    let nf = n as f64;
    let mean = pos.iter().sum::<f64>() / nf;
    let mean_ln = pos.iter().map(|x| x.ln()).sum::<f64>() / nf;
    from_moments(n, nf, mean, mean_ln)
}

/// The weighted maximum-likelihood Gamma law: maximises Σ w_i ln g(x_i; a, β) over the positive
/// x_i with w_i > 0, so the shape solves ln a − ψ(a) = ln x̄_w − ⟨ln x⟩_w with
/// x̄_w = Σ w x / Σ w, ⟨ln x⟩_w = Σ w ln x / Σ w, and β = a/x̄_w.
///
/// With w = x this fits the size-biased law x·g(x)/⟨x⟩ of the data: for a number density
/// Gamma(s, β) that is Gamma(s + 1, β), so the result estimates shape s + 1 and the same rate.
/// The standard errors are the unweighted formulas at Kish's effective size
/// n_eff = (Σ w)²/Σ w² (an approximation); `n` counts the samples used.
pub fn gamma_mle_weighted(xs: &[f64], ws: &[f64]) -> Option<GammaMle> {
    let pairs: Vec<(f64, f64)> = xs
        .iter()
        .zip(ws)
        .map(|(&x, &w)| (x, w))
        .filter(|&(x, w)| x > 0.0 && x.is_finite() && w > 0.0 && w.is_finite())
        .collect();
    if pairs.len() < 2 {
        return None;
    }
    let sw: f64 = pairs.iter().map(|p| p.1).sum();
    let sw2: f64 = pairs.iter().map(|p| p.1 * p.1).sum();
    let mean = pairs.iter().map(|(x, w)| w * x).sum::<f64>() / sw;
    let mean_ln = pairs.iter().map(|(x, w)| w * x.ln()).sum::<f64>() / sw;
    from_moments(pairs.len(), sw * sw / sw2, mean, mean_ln)
}

/// Solves ln a − ψ(a) = s for s = ln x̄ − ⟨ln x⟩ > 0 by Newton from Minka's start.
fn solve_shape(s: f64) -> f64 {
    let mut a = (3.0 - s + ((s - 3.0).powi(2) + 24.0 * s).sqrt()) / (12.0 * s);
    for _ in 0..100 {
        let g = a.ln() - digamma(a) - s;
        let dg = 1.0 / a - trigamma(a);
        let next = a - g / dg;
        let next = if next <= 0.0 { a / 2.0 } else { next };
        if (next - a).abs() < 1e-14 * a {
            a = next;
            break;
        }
        a = next;
    }
    a
}

/// The Gamma law from the (possibly weighted) sample moments x̄ and ⟨ln x⟩ of `n` samples;
/// `nf` is the sample size used for the Fisher information and the log-likelihood.
fn from_moments(n: usize, nf: f64, mean: f64, mean_ln: f64) -> Option<GammaMle> {
    let s = mean.ln() - mean_ln;
    if s <= 1e-14 || !s.is_finite() {
        return None;
    }
    let a = solve_shape(s);
    let b = a / mean;
    let t = trigamma(a);
    let det = a * t - 1.0; // n·det(I)·β² / n²
    let var_a = a / (nf * det);
    let var_b = t * b * b / (nf * det);
    let cov = b / (nf * det);
    let ln_k = a * b.ln() - ln_gamma(a);
    let k = ln_k.exp();
    let (da, db) = (b.ln() - digamma(a), a / b);
    let var_ln_k = da * da * var_a + db * db * var_b + 2.0 * da * db * cov;
    let log_likelihood = nf * (a * b.ln() - ln_gamma(a)) + (a - 1.0) * nf * mean_ln - b * nf * mean;
    Some(GammaMle {
        shape: a,
        rate: b,
        shape_stderr: var_a.max(0.0).sqrt(),
        rate_stderr: var_b.max(0.0).sqrt(),
        covariance: cov,
        k,
        k_stderr: k * var_ln_k.max(0.0).sqrt(),
        log_likelihood,
        n,
    })
}
