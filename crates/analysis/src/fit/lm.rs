//! Levenberg–Marquardt nonlinear least squares with standard errors.

use serde::Serialize;

use super::{invert, solve};

/// The result of a least-squares fit y ≈ m(x; p).
#[derive(Debug, Clone, Serialize)]
pub struct LmFit {
    /// Best-fit parameters.
    pub params: Vec<f64>,
    /// Standard errors √(s² (JᵀJ)⁻¹)_kk with s² = RSS/(n − p).
    pub stderr: Vec<f64>,
    /// Residual sum of squares RSS = Σ (y − m)².
    pub rss: f64,
    /// Coefficient of determination r² = 1 − RSS/Σ(y − ȳ)².
    pub r2: f64,
    /// Number of data points.
    pub n: usize,
    /// Iterations used.
    pub iterations: usize,
    /// Whether the relative change of RSS fell below the tolerance.
    pub converged: bool,
}

fn rss_of(model: &dyn Fn(f64, &[f64]) -> f64, x: &[f64], y: &[f64], p: &[f64]) -> f64 {
    let s: f64 = x
        .iter()
        .zip(y)
        .map(|(&xi, &yi)| (yi - model(xi, p)).powi(2))
        .sum();
    if s.is_finite() {
        s
    } else {
        f64::INFINITY
    }
}

fn jacobian(model: &dyn Fn(f64, &[f64]) -> f64, x: &[f64], p: &[f64]) -> Vec<Vec<f64>> {
    // Central differences, one column per parameter.
    let mut cols = Vec::with_capacity(p.len());
    for k in 0..p.len() {
        let h = 1e-6 * p[k].abs().max(1e-3);
        let (mut pp, mut pm) = (p.to_vec(), p.to_vec());
        pp[k] += h;
        pm[k] -= h;
        cols.push(
            x.iter()
                .map(|&xi| (model(xi, &pp) - model(xi, &pm)) / (2.0 * h))
                .collect::<Vec<_>>(),
        );
    }
    cols
}

/// Fits y ≈ model(x, p) from the start `p0` by Levenberg–Marquardt (damping λ·diag(JᵀJ),
/// numerical Jacobian by central differences). Returns `None` when there are no more points
/// than parameters or the start is not finite.
pub fn levenberg_marquardt(
    model: &dyn Fn(f64, &[f64]) -> f64,
    x: &[f64],
    y: &[f64],
    p0: &[f64],
) -> Option<LmFit> {
    let (n, np) = (x.len(), p0.len());
    if n <= np || y.len() != n {
        return None;
    }
    let mut p = p0.to_vec();
    let mut rss = rss_of(model, x, y, &p);
    if !rss.is_finite() {
        return None;
    }
    let mut lambda = 1e-3;
    let mut converged = false;
    let mut iterations = 0;
    while iterations < 500 {
        iterations += 1;
        let jac = jacobian(model, x, &p);
        let r: Vec<f64> = x
            .iter()
            .zip(y)
            .map(|(&xi, &yi)| yi - model(xi, &p))
            .collect();
        let jtj: Vec<Vec<f64>> = (0..np)
            .map(|a| {
                (0..np)
                    .map(|b| (0..n).map(|i| jac[a][i] * jac[b][i]).sum())
                    .collect()
            })
            .collect();
        let jtr: Vec<f64> = (0..np)
            .map(|a| (0..n).map(|i| jac[a][i] * r[i]).sum())
            .collect();
        let mut improved = false;
        while lambda < 1e15 {
            let mut m = jtj.clone();
            for (k, row) in m.iter_mut().enumerate() {
                row[k] += lambda * jtj[k][k].max(1e-12);
            }
            if let Some(step) = solve(&m, &jtr) {
                let trial: Vec<f64> = p.iter().zip(&step).map(|(a, b)| a + b).collect();
                let rss_t = rss_of(model, x, y, &trial);
                if rss_t < rss {
                    let rel = (rss - rss_t) / rss.max(1e-300);
                    p = trial;
                    rss = rss_t;
                    lambda = (lambda / 10.0).max(1e-12);
                    improved = true;
                    if rel < 1e-12 {
                        converged = true;
                    }
                    break;
                }
            }
            lambda *= 10.0;
        }
        if !improved {
            converged = true; // no downhill step exists at any damping: a minimum to precision
        }
        if converged || rss == 0.0 {
            converged = true;
            break;
        }
    }
    let jac = jacobian(model, x, &p);
    let jtj: Vec<Vec<f64>> = (0..np)
        .map(|a| {
            (0..np)
                .map(|b| (0..n).map(|i| jac[a][i] * jac[b][i]).sum())
                .collect()
        })
        .collect();
    let s2 = rss / (n - np) as f64;
    let stderr = match invert(&jtj) {
        Some(cov) => (0..np).map(|k| (s2 * cov[k][k]).max(0.0).sqrt()).collect(),
        None => vec![f64::NAN; np],
    };
    let ybar = y.iter().sum::<f64>() / n as f64;
    let tss: f64 = y.iter().map(|v| (v - ybar).powi(2)).sum();
    let r2 = if tss > 0.0 { 1.0 - rss / tss } else { f64::NAN };
    Some(LmFit {
        params: p,
        stderr,
        rss,
        r2,
        n,
        iterations,
        converged,
    })
}
