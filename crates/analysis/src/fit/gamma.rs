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
    let s = mean.ln() - mean_ln;
    if s <= 1e-14 || !s.is_finite() {
        return None;
    }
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
