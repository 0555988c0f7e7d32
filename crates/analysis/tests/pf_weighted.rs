//! Issue 13, must show 2: on a synthetic sample of a Gamma number density of known shape s and
//! rate b, the force-weighted density f·P(f)/⟨f⟩ is Gamma(s + 1, b), and both its fits (least
//! squares on the histogram, size-biased maximum likelihood) recover shape s + 1 (α = s) and the
//! rate b; log-spaced bins give the same least-squares fit as linear bins.

use crate::common;

use forcechain_analysis::fit::gamma_mle_weighted;
use forcechain_analysis::forces::{BinScale, FBins, LOG_DECADES};
use forcechain_analysis::pf_weighted::{paper_fit, pf_weighted};

/// Gamma(shape, rate) for any shape > 0: Marsaglia–Tsang for shape ≥ 1, else the boost
/// Gamma(s) = Gamma(s + 1)·U^{1/s}.
fn gamma(rng: &mut common::Rng, shape: f64, rate: f64) -> f64 {
    if shape >= 1.0 {
        rng.gamma(shape, rate)
    } else {
        rng.gamma(shape + 1.0, rate) * rng.uniform().powf(1.0 / shape)
    }
}

fn sample(seed: u64, shape: f64, rate: f64, n: usize) -> Vec<f64> {
    let mut rng = common::Rng(seed);
    (0..n).map(|_| gamma(&mut rng, shape, rate)).collect()
}

fn rel(a: f64, b: f64) -> f64 {
    (a / b - 1.0).abs()
}

/// The paper's two fits read as force-weighted densities: number densities Gamma(α, β).
const CASES: [(f64, f64); 2] = [(1.590, 1.498), (0.861, 0.794)];

#[test]
fn weighted_mle_recovers_shape_plus_one_and_rate() {
    // 200 000 samples; tolerance 2 % relative (about 5 standard errors at this size).
    for (k, &(s, b)) in CASES.iter().enumerate() {
        let xs = sample(11 + k as u64, s, b, 200_000);
        let m = gamma_mle_weighted(&xs, &xs).unwrap();
        assert!(
            rel(m.shape, s + 1.0) < 0.02,
            "shape {} vs {}",
            m.shape,
            s + 1.0
        );
        assert!(rel(m.rate, b) < 0.02, "rate {} vs {b}", m.rate);
        let w = pf_weighted(&xs, &FBins::new(40, 30.0 / b));
        let mle = w.fit_mle.unwrap();
        assert!(rel(mle.get("alpha"), s) < 0.02 && rel(mle.get("beta"), b) < 0.02);
        // The data's weighted mean Σf²/Σf = (s + 1)/b within 2 %, and the MLE curve's mean too.
        assert!(rel(w.mean_f.unwrap(), (s + 1.0) / b) < 0.02);
        assert!(rel(mle.mean_f.unwrap(), (s + 1.0) / b) < 0.02);
        assert_eq!(mle.mean_consistent, Some(true));
    }
}

#[test]
fn weighted_least_squares_recovers_shape_plus_one_and_rate_on_both_bin_scales() {
    // 400 000 samples, 40 bins up to 10 number-density means (f = 10 for ⟨f⟩ = 1, the range of a
    // pile's f); tolerance 5 % relative on α and β and 0.05 on the mode α/β, on either bin
    // scale; the two scales agree within 5 %.
    for (k, &(s, b)) in CASES.iter().enumerate() {
        let xs = sample(101 + k as u64, s, b, 400_000);
        let f_max = 10.0 * s / b;
        let share = xs.iter().filter(|&&x| x <= f_max).sum::<f64>() / xs.iter().sum::<f64>();
        let mut fits = Vec::new();
        for scale in [BinScale::Linear, BinScale::Log] {
            let w = pf_weighted(&xs, &FBins::with_scale(scale, 40, f_max));
            let ls = w.fit_least_squares.clone().unwrap();
            let (al, be) = (ls.get("alpha"), ls.get("beta"));
            assert!(rel(al, s) < 0.05, "{scale:?} alpha {al} vs {s}");
            assert!(rel(be, b) < 0.05, "{scale:?} beta {be} vs {b}");
            assert!((w.peak_f.unwrap() - s / b).abs() < 0.05, "{scale:?} peak");
            assert!(ls.r2.unwrap() > 0.99);
            // Σ p Δf = the share of the total force that is binned (tolerance 1e-12).
            let total: f64 = w.histogram.iter().map(|h| h.p * (h.f_hi - h.f_lo)).sum();
            assert!(
                (total - share).abs() < 1e-12,
                "{scale:?} sum {total} vs {share}"
            );
            fits.push((al, be));
        }
        assert!(rel(fits[1].0, fits[0].0) < 0.05 && rel(fits[1].1, fits[0].1) < 0.05);
    }
}

#[test]
fn weighted_histogram_is_the_force_share_per_unit_f() {
    // Exact: f = 0.5 (×2), 1.5, 3.5 on 4 bins of width 1: Σf = 6.
    let fs = [0.5, 0.5, 1.5, 3.5];
    let w = pf_weighted(&fs, &FBins::new(4, 4.0));
    let p: Vec<f64> = w.histogram.iter().map(|h| h.p).collect();
    let expect = [1.0 / 6.0, 1.5 / 6.0, 0.0, 3.5 / 6.0];
    for (a, e) in p.iter().zip(expect) {
        assert!((a - e).abs() < 1e-15, "{p:?}");
    }
    assert_eq!(w.histogram[0].count, 2);
    assert!((w.histogram[3].sum_f - 3.5).abs() < 1e-15);
    assert_eq!(w.peak_bin_f, Some(3.5));
    assert!((w.mean_f.unwrap() - (0.25 + 0.25 + 2.25 + 12.25) / 6.0).abs() < 1e-15);
    assert_eq!(w.bin_width, Some(1.0));
}

#[test]
fn log_bins_cover_zero_to_f_max_without_gaps() {
    let b = FBins::log(40, 8.0);
    assert_eq!(b.uniform_width(), None);
    let (lo0, hi0, _) = b.edges(0);
    assert_eq!(lo0, 0.0);
    assert!((hi0 - 8.0 * 10f64.powf(-LOG_DECADES)).abs() < 1e-15);
    assert_eq!(b.edges(39).1, 8.0);
    for k in 1..39 {
        assert_eq!(b.edges(k).1, b.edges(k + 1).0);
        // Equal ratios 10^(D/39) (tolerance 1e-12 relative).
        let r = b.edges(k).1 / b.edges(k).0;
        assert!((r / 10f64.powf(LOG_DECADES / 39.0) - 1.0).abs() < 1e-12);
    }
    for f in [0.0, 1e-4, 8e-3, 0.08, 0.05, 1.0, 7.99, 8.0] {
        let k = b.index(f).unwrap();
        let (lo, hi, _) = b.edges(k);
        assert!(
            lo <= f && (f < hi || k == 39),
            "{f} in bin {k} [{lo}, {hi})"
        );
    }
    assert_eq!(b.index(8.01), None);
    assert_eq!(b.index(-1.0), None);
}

#[test]
fn paper_fits_are_read_at_the_papers_frictions_only() {
    assert_eq!(paper_fit(0.0), Some((1.859, 1.590, 1.498)));
    assert_eq!(paper_fit(0.75), Some((0.689, 0.861, 0.794)));
    assert_eq!(paper_fit(0.3), None);
}
