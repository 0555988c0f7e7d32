//! Issue 13, items 2–4: the per-grain force `pw`, the three θ(f) fits and `coordination.by_gap`,
//! on constructed inputs with exact (or seeded statistical) expected values.

use crate::common;

use std::f64::consts::FRAC_PI_4;

use forcechain_analysis::coordination::by_gap::{by_gap, near_pairs};
use forcechain_analysis::forces::{angle_curve, BinScale, FBins};
use forcechain_analysis::grain_force::{force_sums, grain_force};
use forcechain_analysis::{Contact, Frame, Grain};

fn magnitudes(frame: &Frame) -> Vec<f64> {
    frame.contacts.iter().map(|c| c.fn_.hypot(c.ft)).collect()
}

#[test]
fn grain_force_sums_every_contact_of_a_grain_floor_included() {
    // W = (2 + 4, 2 + 1, 1, 0): grain 3 has no contact and is left out; <W> = 10/3.
    let grains = (0..4)
        .map(|k| Grain::at_rest(k, 0.1 + k as f64, 1.0, 0.5))
        .collect();
    let contacts = vec![
        Contact::new(0, Some(1), 2.0, 0.0, [1.0, 0.0], [0.6, 1.0]),
        Contact::new(0, None, 4.0, 0.0, [0.0, -1.0], [0.1, 0.0]),
        Contact::new(1, Some(2), 0.6, 0.8, [1.0, 0.0], [1.6, 1.0]),
    ];
    let frame = Frame::new(grains, contacts, 10.0).unwrap();
    let m = magnitudes(&frame);
    let (sum, count) = force_sums(&frame, &m);
    // Tolerance 1e-15: sums of three numbers.
    let expect = [6.0, 3.0, 1.0, 0.0];
    for (a, e) in sum.iter().zip(expect) {
        assert!((a - e).abs() < 1e-15, "{sum:?}");
    }
    assert_eq!(count, vec![2, 2, 1, 0]);
    let pw = grain_force(&frame, &m, 4, BinScale::Linear);
    assert_eq!(pw.n_grains, 3);
    assert!((pw.mean_force_sum_n - 10.0 / 3.0).abs() < 1e-15);
    assert!(pw.floor_contacts_count);
    // w = 1.8, 0.9, 0.3 on 4 bins of width 0.45: bins 3, 2, 0.
    let counts: Vec<usize> = pw.density.histogram.iter().map(|b| b.count).collect();
    assert_eq!(counts, vec![1, 0, 1, 1]);
}

#[test]
fn grain_force_fits_recover_a_gamma_law_of_grain_loads() {
    // 20 000 grains, each on the floor with a Gamma(shape 2.5) load; w = W/<W> then follows
    // Gamma(2.5, rate 2.5) (up to the sample mean): MLE α = 1.5 and β = 2.5 within 3 standard
    // errors, least squares within 10 %.
    let (shape, n) = (2.5, 20_000);
    let mut rng = common::Rng(77);
    let grains: Vec<Grain> = (0..n)
        .map(|k| Grain::at_rest(k, 1e-3 * k as f64, 0.5e-3, 0.5e-3))
        .collect();
    let contacts: Vec<Contact> = (0..n)
        .map(|k| {
            let f = 0.01 * rng.gamma(shape, 1.0);
            Contact::new(k, None, f, 0.0, [0.0, -1.0], [1e-3 * k as f64, 0.0])
        })
        .collect();
    let frame = Frame::new(grains, contacts, 1e-3 * n as f64).unwrap();
    let pw = grain_force(&frame, &magnitudes(&frame), 40, BinScale::Linear);
    let mle = pw.density.fit_mle.as_ref().unwrap();
    let (sa, sb) = (mle.stderr["alpha"], mle.stderr["beta"]);
    assert!(
        (mle.get("alpha") - (shape - 1.0)).abs() < 3.0 * sa,
        "alpha {}",
        mle.get("alpha")
    );
    assert!(
        (mle.get("beta") - shape).abs() < 3.0 * sb,
        "beta {}",
        mle.get("beta")
    );
    let ls = pw.density.fit_least_squares.as_ref().unwrap();
    assert!(
        (ls.get("alpha") / (shape - 1.0) - 1.0).abs() < 0.1,
        "LS alpha {}",
        ls.get("alpha")
    );
    assert!(
        (ls.get("beta") / shape - 1.0).abs() < 0.1,
        "LS beta {}",
        ls.get("beta")
    );
}

/// Contacts at the centres of 20 bins of width 0.5 on [0, 10], bin b holding b + 1 contacts of
/// angle θ0 + k f_b (radians).
fn line_sample(theta0: f64, k: f64) -> (Vec<f64>, Vec<f64>, FBins) {
    let bins = FBins::new(20, 10.0);
    let (mut fs, mut th) = (Vec::new(), Vec::new());
    for b in 0..20 {
        let f = bins.edges(b).2;
        for _ in 0..=b {
            fs.push(f);
            th.push(theta0 + k * f);
        }
    }
    (fs, th, bins)
}

#[test]
fn angle_fits_recover_a_known_line() {
    // θ = π/4 − 0.042 f exactly: every fit gives k = −0.042 (tolerance 1e-12), θ(0) = 45°,
    // θ(8) = 45° − 8·0.042 rad in degrees.
    let k = -0.042;
    let (fs, th, bins) = line_sample(FRAC_PI_4, k);
    let c = angle_curve("test", &fs, &th, &bins);
    let at8 = (FRAC_PI_4 + 8.0 * k).to_degrees();
    for fit in [
        c.fits.fixed_intercept.as_ref().unwrap(),
        c.fits.count_weighted.as_ref().unwrap(),
        c.fits.free_intercept.as_ref().unwrap(),
    ] {
        assert!((fit.k_rad_per_f - k).abs() < 1e-12, "{}", fit.formula);
        assert!((fit.theta_at_0_deg - 45.0).abs() < 1e-9, "{}", fit.formula);
        assert!((fit.theta_at_8_deg - at8).abs() < 1e-9, "{}", fit.formula);
        assert!((fit.k_deg_per_f - k.to_degrees()).abs() < 1e-12);
        assert_eq!(fit.n_bins, 20);
    }
    assert!((c.fit_k.unwrap() - k).abs() < 1e-12);
}

#[test]
fn angle_fits_differ_as_their_formulas_say_off_the_pi_over_4_intercept() {
    // θ = 0.7 − 0.03 f: the free fit recovers it exactly (1e-12); the fixed-intercept fits give
    // the closed forms Σ w f (θ − π/4) / Σ w f² with w = 1 and w = n_b (1e-12).
    let (t0, k) = (0.7, -0.03);
    let (fs, th, bins) = line_sample(t0, k);
    let c = angle_curve("test", &fs, &th, &bins);
    let free = c.fits.free_intercept.as_ref().unwrap();
    assert!((free.k_rad_per_f - k).abs() < 1e-12);
    assert!((free.theta0_deg - t0.to_degrees()).abs() < 1e-9);
    assert!(free.k_stderr.unwrap() < 1e-9);
    let closed = |weighted: bool| {
        let (mut num, mut den) = (0.0, 0.0);
        for b in 0..20 {
            let f = bins.edges(b).2;
            let w = if weighted { (b + 1) as f64 } else { 1.0 };
            num += w * f * (t0 + k * f - FRAC_PI_4);
            den += w * f * f;
        }
        num / den
    };
    let fixed = c.fits.fixed_intercept.as_ref().unwrap();
    let counted = c.fits.count_weighted.as_ref().unwrap();
    assert!((fixed.k_rad_per_f - closed(false)).abs() < 1e-12);
    assert!((counted.k_rad_per_f - closed(true)).abs() < 1e-12);
    assert!((fixed.k_rad_per_f - counted.k_rad_per_f).abs() > 1e-4);
    assert_eq!(fixed.theta0_deg, 45.0);
}

#[test]
fn mean_theta_of_strong_contacts_is_a_mean_over_contacts() {
    // f = 4.9 (excluded), 5.0 and 7.0 (included) with θ = 0.1, 0.3, 0.5 rad: mean 0.4 rad.
    let fs = [4.9, 5.0, 7.0];
    let th = [0.1, 0.3, 0.5];
    let c = angle_curve("test", &fs, &th, &FBins::new(8, 8.0));
    assert_eq!(c.n_f_ge_5, 2);
    assert!((c.mean_theta_f_ge_5_deg.unwrap() - 0.4f64.to_degrees()).abs() < 1e-12);
    let none = angle_curve("test", &[1.0, 2.0], &[0.1, 0.2], &FBins::new(8, 8.0));
    assert_eq!((none.n_f_ge_5, none.mean_theta_f_ge_5_deg), (0, None));
}

/// A row of discs of diameter 1 at y = 10 with surface gaps −0.01, 0.0005, 0.005, 0.05, 0.02 and
/// −0.002 across the periodic boundary (no floor contacts).
fn row() -> Frame {
    let gaps = [-0.01, 0.0005, 0.005, 0.05, 0.02];
    let mut x = vec![0.3];
    for g in gaps {
        x.push(x.last().unwrap() + 1.0 + g);
    }
    let width = x[5] - x[0] + 1.0 - 0.002;
    let grains = x
        .iter()
        .enumerate()
        .map(|(k, &x)| Grain::at_rest(k, x, 10.0, 0.5))
        .collect();
    Frame::new(grains, Vec::new(), width).unwrap()
}

#[test]
fn by_gap_counts_the_pairs_of_a_row_with_chosen_gaps() {
    let frame = row();
    let g = by_gap(&frame, &[0.0, 1e-3, 1e-2]);
    let pairs: Vec<usize> = g.levels.iter().map(|l| l.n_pairs).collect();
    // gap < 0: (0,1), (5,0); < 1e-3: + (1,2); < 1e-2: + (2,3).
    assert_eq!(pairs, vec![2, 3, 4]);
    for l in &g.levels {
        assert_eq!(l.n_floor, 0);
        assert!((l.mean - 2.0 * l.n_pairs as f64 / 6.0).abs() < 1e-15);
        // A chain with ends (z = 1) loses every grain to the rattler rule.
        assert_eq!(l.n_rattlers, 6);
        assert_eq!(l.mean_without_rattlers, 0.0);
    }
    assert_eq!(g.floor_y_m, None);
    let near = near_pairs(&frame, 1e-2);
    let ids: Vec<(usize, usize)> = near.iter().map(|p| (p.0, p.1)).collect();
    assert_eq!(ids, vec![(0, 1), (0, 5), (1, 2), (2, 3)]);
    assert!(
        (near[1].2 + 0.002).abs() < 1e-12,
        "periodic gap {}",
        near[1].2
    );
}

#[test]
fn by_gap_counts_the_flat_floor_and_keeps_grains_that_close_a_ring() {
    // Three grains above the floor at gaps −0.001 (a listed floor contact), 0.0005 and 0.005,
    // far apart; then a closed ring of 3 touching grains higher up (z = 2 each: no rattlers).
    let mut grains: Vec<Grain> = [-0.001, 0.0005, 0.005]
        .iter()
        .enumerate()
        .map(|(k, g)| Grain::at_rest(k, 2.0 + 3.0 * k as f64, 0.5 + g, 0.5))
        .collect();
    let h = 0.999 * 3f64.sqrt() / 2.0;
    for (k, (x, y)) in [(20.0, 10.0), (20.999, 10.0), (20.4995, 10.0 + h)]
        .into_iter()
        .enumerate()
    {
        grains.push(Grain::at_rest(3 + k, x, y, 0.5));
    }
    let contacts = vec![Contact::new(0, None, 1.0, 0.0, [0.0, -1.0], [2.0, 0.0])];
    let frame = Frame::new(grains, contacts, 40.0).unwrap();
    let g = by_gap(&frame, &[0.0, 1e-3, 1e-2]);
    assert_eq!(g.floor_y_m, Some(0.0));
    let floor: Vec<usize> = g.levels.iter().map(|l| l.n_floor).collect();
    assert_eq!(floor, vec![1, 2, 3]);
    for l in &g.levels {
        assert_eq!(l.n_pairs, 3);
        // The ring's 3 grains stay (z = 2); the floor grains (z = 1) are rattlers.
        assert_eq!(l.n_rattlers, 3);
        assert!((l.mean_without_rattlers - 2.0).abs() < 1e-15);
        assert!((l.mean - (6.0 + l.n_floor as f64) / 6.0).abs() < 1e-15);
    }
}

#[test]
fn near_pairs_equal_the_brute_force_pairs() {
    // 400 random discs (radii 0.4–0.6 mm) in a periodic box: the cell list finds exactly the
    // pairs of the O(N²) scan with gap below 0.05 d, across the boundary too; also on widths
    // of only two cells and of one (cells are 2 R_max + 0.05 d ≈ 1.25 mm wide).
    for (seed, width) in [(3u64, 0.03), (4, 0.0027), (5, 0.0015)] {
        let mut rng = common::Rng(seed);
        let grains: Vec<Grain> = (0..400)
            .map(|k| {
                Grain::at_rest(
                    k,
                    rng.uniform() * width,
                    rng.uniform() * 0.03,
                    4e-4 + 2e-4 * rng.uniform(),
                )
            })
            .collect();
        let frame = Frame::new(grains, Vec::new(), width).unwrap();
        let cut = 0.05 * frame.mean_diameter();
        let fast: Vec<(usize, usize)> =
            near_pairs(&frame, cut).iter().map(|p| (p.0, p.1)).collect();
        let g = &frame.grains;
        let mut slow = Vec::new();
        for i in 0..g.len() {
            for j in i + 1..g.len() {
                let d = frame.min_image(g[j].x - g[i].x).hypot(g[j].y - g[i].y);
                if d - g[i].radius - g[j].radius < cut {
                    slow.push((i, j));
                }
            }
        }
        assert!(slow.len() > 50, "too few pairs to test: {}", slow.len());
        assert_eq!(fast, slow, "width {width}");
    }
}
