//! Must show 2: forces drawn from a known Gamma law (seeded) — the MLE recovers α and β within
//! 3 standard errors, and the least-squares fit recovers them on a large sample.

use crate::common;

use forcechain_analysis::fit::special::{digamma, ln_gamma, trigamma};
use forcechain_analysis::fit::{gamma_mle, levenberg_marquardt};
use forcechain_analysis::forces::{curve_moments, pf_analysis, power_exp, FBins};
use forcechain_analysis::{analyze, AnalyzeOptions, Contact, Frame, Grain};

#[test]
fn special_functions_match_known_values() {
    // Tolerance 1e-12 (absolute) against closed forms.
    assert!((ln_gamma(1.0)).abs() < 1e-12);
    assert!((ln_gamma(0.5) - std::f64::consts::PI.sqrt().ln()).abs() < 1e-12);
    assert!((ln_gamma(10.0) - 362_880f64.ln()).abs() < 1e-11);
    let euler = 0.577_215_664_901_532_9;
    assert!((digamma(1.0) + euler).abs() < 1e-12);
    assert!((trigamma(1.0) - std::f64::consts::PI.powi(2) / 6.0).abs() < 1e-12);
}

#[test]
fn mle_recovers_paper_gamma_law_within_three_standard_errors() {
    // The paper's μ = 0 law as a density: α = 1.590, β = 1.498 (shape 2.59, rate 1.498).
    let (alpha, beta) = (1.590, 1.498);
    let mut rng = common::Rng(20080817);
    let xs: Vec<f64> = (0..20_000).map(|_| rng.gamma(alpha + 1.0, beta)).collect();
    let m = gamma_mle(&xs).unwrap();
    let (a_hat, b_hat) = (m.shape - 1.0, m.rate);
    assert!(
        (a_hat - alpha).abs() < 3.0 * m.shape_stderr,
        "alpha {a_hat} ± {}",
        m.shape_stderr
    );
    assert!(
        (b_hat - beta).abs() < 3.0 * m.rate_stderr,
        "beta {b_hat} ± {}",
        m.rate_stderr
    );
    // The errors are meaningful: of the order 1/√n, not huge.
    assert!(m.shape_stderr < 0.05 && m.rate_stderr < 0.05);
    // k = β^{α+1}/Γ(α+1).
    let k = ((a_hat + 1.0) * b_hat.ln() - ln_gamma(a_hat + 1.0)).exp();
    assert!((m.k - k).abs() < 1e-12 * k);
}

#[test]
fn analyze_mle_on_normalised_forces() {
    // Contact forces F = F0 g, g ~ Gamma(shape a, rate a), so f = F/<F> follows Gamma(a, a):
    // α = a − 1, β = a. Two grains, many (parallel) contacts between them.
    let a = 2.2;
    let mut rng = common::Rng(7);
    let grains = vec![
        Grain::at_rest(0, 0.0, 0.0, 0.5e-3),
        Grain::at_rest(1, 1e-3, 0.0, 0.5e-3),
    ];
    let contacts: Vec<Contact> = (0..5000)
        .map(|_| {
            Contact::new(
                0,
                Some(1),
                3.7 * rng.gamma(a, a),
                0.0,
                [1.0, 0.0],
                [0.5e-3, 0.0],
            )
        })
        .collect();
    let frame = Frame::new(grains, contacts, 0.02).unwrap();
    let opts = AnalyzeOptions {
        figures: false,
        ..Default::default()
    };
    let an = analyze(&frame, &opts);
    let mle = an.pf.fit_mle.as_ref().unwrap();
    let (sa, sb) = (mle.stderr["alpha"], mle.stderr["beta"]);
    assert!(
        (mle.get("alpha") - (a - 1.0)).abs() < 3.0 * sa,
        "alpha {} ± {sa}",
        mle.get("alpha")
    );
    assert!(
        (mle.get("beta") - a).abs() < 3.0 * sb,
        "beta {} ± {sb}",
        mle.get("beta")
    );
    assert_eq!(mle.mean_consistent, Some(true));
    // The least-squares fit within 15 % at n = 5000 (40 bins).
    let ls = an.pf.fit_least_squares.as_ref().unwrap();
    assert!(
        (ls.get("alpha") / (a - 1.0) - 1.0).abs() < 0.15,
        "LS alpha {}",
        ls.get("alpha")
    );
    assert!(
        (ls.get("beta") / a - 1.0).abs() < 0.15,
        "LS beta {}",
        ls.get("beta")
    );
    assert!(ls.r2.unwrap() > 0.95);
    assert!(an.pf.fit_radjai.is_some() && an.pf.fit_mueth.is_some());
}

#[test]
fn least_squares_recovers_gamma_on_large_sample() {
    let (shape, rate) = (2.59, 2.59);
    let mut rng = common::Rng(42);
    let mut fs: Vec<f64> = (0..400_000).map(|_| rng.gamma(shape, rate)).collect();
    let mean = fs.iter().sum::<f64>() / fs.len() as f64;
    for f in &mut fs {
        *f /= mean;
    }
    let pf = pf_analysis(&fs, &FBins::new(60, 6.0));
    let ls = pf.fit_least_squares.unwrap();
    // Tolerance 2 % relative on α and β, and within 5 LS standard errors.
    let (al, be) = (ls.get("alpha"), ls.get("beta"));
    assert!((al / (shape - 1.0) - 1.0).abs() < 0.02, "alpha {al}");
    assert!((be / rate - 1.0).abs() < 0.02, "beta {be}");
    assert!((al - (shape - 1.0)).abs() < 5.0 * ls.stderr["alpha"] + 0.005);
    assert!(ls.r2.unwrap() > 0.999);
    assert_eq!(ls.mean_consistent, Some(true));
}

#[test]
fn paper_fit_mean_disagrees_with_unit_mean() {
    // The paper's μ = 0 parameters: mean (α+1)/β = 1.729, integral k Γ(α+1)/β^{α+1}.
    let curve = |f: f64| power_exp(f, 1.859, 1.590, 1.498);
    let (int, mean) = curve_moments(&curve);
    let expect_int = 1.859 * ln_gamma(2.59).exp() / 1.498f64.powf(2.59);
    assert!((int.unwrap() - expect_int).abs() < 1e-6 * expect_int);
    assert!((mean.unwrap() - 2.59 / 1.498).abs() < 1e-6);
}

#[test]
fn levenberg_marquardt_fits_exact_exponential() {
    let xs: Vec<f64> = (0..30).map(|k| k as f64 * 0.2).collect();
    let ys: Vec<f64> = xs.iter().map(|x| 3.0 * (-1.3 * x).exp()).collect();
    let m = |x: f64, p: &[f64]| p[0] * (-p[1] * x).exp();
    let fit = levenberg_marquardt(&m, &xs, &ys, &[1.0, 0.5]).unwrap();
    // Exact data: parameters to 1e-8 relative.
    assert!(
        (fit.params[0] - 3.0).abs() < 1e-8 && (fit.params[1] - 1.3).abs() < 1e-8,
        "{:?}",
        fit.params
    );
    assert!(fit.r2 > 1.0 - 1e-12);
}
