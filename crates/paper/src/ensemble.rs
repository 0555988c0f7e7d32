//! Seed ensembles: every number of a pile as mean ± sample standard deviation over
//! the seeds of one μ, and the verdict of a number against the paper's.

use super::readings::{numbers, Tolerance};
use super::RunEntry;
use serde::Serialize;
use std::collections::BTreeMap;

/// Mean and sample standard deviation s = √(Σ(x − x̄)²/(n − 1)); None for the sd
/// of a single value.
pub fn mean_sd(v: &[f64]) -> Option<(f64, Option<f64>)> {
    if v.is_empty() {
        return None;
    }
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let sd =
        (v.len() > 1).then(|| (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt());
    Some((m, sd))
}

/// The piles of one μ, summarised.
#[derive(Clone, Debug, Serialize)]
pub struct Ensemble {
    /// Friction.
    pub mu: f64,
    /// Piles (seeds) of this μ.
    pub n_seeds: usize,
    /// Mean of each number over the piles that have it.
    pub mean: BTreeMap<String, f64>,
    /// Sample sd (n − 1) of each number; null with fewer than two values.
    pub sd: BTreeMap<String, Option<f64>>,
    /// How many piles have each number (equal to n_seeds unless a key is missing).
    pub n: BTreeMap<String, usize>,
}

impl Ensemble {
    /// (mean, sd, n) of the number `key`.
    pub fn get(&self, key: &str) -> Option<(f64, Option<f64>, usize)> {
        let m = *self.mean.get(key)?;
        Some((
            m,
            self.sd.get(key).copied().flatten(),
            self.n.get(key).copied().unwrap_or(0),
        ))
    }
}

/// One ensemble per μ, in increasing μ.
pub fn ensembles(entries: &[RunEntry]) -> Vec<Ensemble> {
    let mut mus: Vec<f64> = entries.iter().map(|e| e.mu).collect();
    mus.sort_by(f64::total_cmp);
    mus.dedup();
    mus.into_iter()
        .map(|mu| {
            let piles: Vec<&RunEntry> = entries.iter().filter(|e| e.mu == mu).collect();
            let mut ens = Ensemble {
                mu,
                n_seeds: piles.len(),
                mean: BTreeMap::new(),
                sd: BTreeMap::new(),
                n: BTreeMap::new(),
            };
            for num in numbers() {
                let v: Vec<f64> = piles
                    .iter()
                    .filter_map(|e| (num.get)(&e.analysis))
                    .filter(|x| x.is_finite())
                    .collect();
                if let Some((m, sd)) = mean_sd(&v) {
                    ens.mean.insert(num.key.into(), m);
                    ens.sd.insert(num.key.into(), sd);
                    ens.n.insert(num.key.into(), v.len());
                }
            }
            ens
        })
        .collect()
}

/// Whether our value agrees with the paper's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// |ours − paper| ≤ max(2 sd, tolerance).
    Agrees,
    /// Otherwise.
    Differs,
}

/// Agrees when |mean − paper| ≤ max(2 sd, tolerance) (sd absent with one seed: the
/// tolerance alone). Returns the verdict and the allowance used.
pub fn verdict(mean: f64, sd: Option<f64>, paper: f64, tol: Tolerance) -> (Verdict, f64) {
    let allow = tol.of(paper).max(2.0 * sd.unwrap_or(0.0));
    let v = if (mean - paper).abs() <= allow {
        Verdict::Agrees
    } else {
        Verdict::Differs
    };
    (v, allow)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sample_sd_uses_n_minus_one() {
        // 1, 2, 3, 4: mean 2.5, Σ(x − x̄)² = 5, s = √(5/3) = 1.2910
        let (m, sd) = mean_sd(&[1.0, 2.0, 3.0, 4.0]).unwrap();
        assert_eq!(m, 2.5);
        assert!((sd.unwrap() - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(mean_sd(&[7.0]), Some((7.0, None)));
        assert_eq!(mean_sd(&[]), None);
    }

    #[test]
    fn verdict_takes_the_larger_of_two_sd_and_the_tolerance() {
        let t = Tolerance::Abs(0.2);
        assert_eq!(verdict(3.95, None, 3.8, t).0, Verdict::Agrees);
        assert_eq!(verdict(4.05, None, 3.8, t).0, Verdict::Differs);
        // 2 sd = 0.3 > 0.2 widens the band
        assert_eq!(verdict(4.05, Some(0.15), 3.8, t), (Verdict::Agrees, 0.3));
        // 15 % of 0.861 = 0.12915
        let rel = Tolerance::Rel(0.15);
        assert_eq!(verdict(0.99, None, 0.861, rel).0, Verdict::Agrees);
        assert_eq!(verdict(0.70, None, 0.861, rel).0, Verdict::Differs);
    }

    #[test]
    fn ensembles_group_by_mu_and_skip_missing_keys() {
        let e = |mu: f64, seed: u64, phi: f64| RunEntry {
            mu,
            seed,
            run: serde_json::Value::Null,
            analysis: serde_json::json!({"packing_fraction": phi}),
            dir: String::new(),
        };
        let es = ensembles(&[e(0.75, 1, 0.80), e(0.0, 1, 0.84), e(0.75, 2, 0.82)]);
        assert_eq!(es.len(), 2);
        assert_eq!((es[0].mu, es[0].n_seeds), (0.0, 1));
        assert_eq!(es[0].get("packing_fraction"), Some((0.84, None, 1)));
        let (m, sd, n) = es[1].get("packing_fraction").unwrap();
        assert!((m - 0.81).abs() < 1e-12 && n == 2);
        assert!((sd.unwrap() - 0.02f64.sqrt() * 0.1).abs() < 1e-12);
        assert!(es[1].get("pf_weighted_alpha").is_none());
    }
}
