//! Must show 5: angle folding, f-bin sums (Σ over bins of L equals Σ|r_ij|), and the
//! normalisation ∫P df = 1.

use crate::common;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use forcechain_analysis::forces::{angle_curve, angle_to_gravity, FBins};
use forcechain_analysis::{analyze, AnalyzeOptions, Grain};

#[test]
fn angle_folding_into_zero_to_half_pi() {
    // Tolerance 1e-12 rad.
    let cases = [
        ([0.0, -1.0], 0.0),
        ([0.0, 1.0], 0.0),
        ([1.0, 0.0], FRAC_PI_2),
        ([-3.0, 0.0], FRAC_PI_2),
        ([1.0, 1.0], FRAC_PI_4),
        ([-1.0, -1.0], FRAC_PI_4),
        ([1.0, -3f64.sqrt()], PI / 6.0),
        ([-1.0, 3f64.sqrt()], PI / 6.0),
        ([3f64.sqrt(), 1.0], PI / 3.0),
    ];
    for (v, expect) in cases {
        let t = angle_to_gravity(v);
        assert!((t - expect).abs() < 1e-12, "{v:?}: {t} vs {expect}");
        assert!((0.0..=FRAC_PI_2).contains(&t));
    }
}

#[test]
fn angle_fit_recovers_exact_slope() {
    let bins = FBins::new(20, 4.0);
    let fs: Vec<f64> = (0..20).map(|k| bins.edges(k).2).collect();
    let th: Vec<f64> = fs.iter().map(|f| FRAC_PI_4 - 0.08 * f).collect();
    let c = angle_curve("test", &fs, &th, &bins);
    assert!((c.fit_k.unwrap() + 0.08).abs() < 1e-12);
}

fn random_frame(seed: u64) -> forcechain_analysis::Frame {
    let mut rng = common::Rng(seed);
    let width = 0.05;
    let grains: Vec<Grain> = (0..300)
        .map(|k| {
            Grain::at_rest(
                k,
                rng.uniform() * width,
                0.002 + rng.uniform() * 0.05,
                1e-3 + 2e-4 * rng.uniform(),
            )
        })
        .collect();
    let mut frame = forcechain_analysis::Frame {
        grains,
        contacts: Vec::new(),
        width,
        gravity_m_s2: None,
        height: None,
        shift: 0.0,
    };
    for _ in 0..900 {
        let i = (rng.next_u64() % 300) as usize;
        let j = (rng.next_u64() % 300) as usize;
        if i == j {
            continue;
        }
        let fnv = rng.gamma(2.0, 1.0);
        let ftv = 0.3 * fnv * (2.0 * rng.uniform() - 1.0);
        let c = common::contact_between(&frame, i, j, fnv, ftv);
        frame.contacts.push(c);
    }
    frame.validate().unwrap();
    frame
}

#[test]
fn bin_sums_and_normalisation() {
    let frame = random_frame(3);
    for normal_only in [false, true] {
        let opts = AnalyzeOptions {
            figures: false,
            normal_only,
            bins: 25,
            ..Default::default()
        };
        let a = analyze(&frame, &opts);
        // Σ_bins L = Σ |r_ij| (minimum image), tolerance 1e-12 relative.
        let direct: f64 = frame
            .contacts
            .iter()
            .filter_map(|c| frame.branch(c))
            .map(|r| r[0].hypot(r[1]))
            .sum();
        let binned: f64 = a.chain_length.bins.iter().map(|b| b.sum_length_m).sum();
        assert!(
            (binned - direct).abs() < 1e-12 * direct,
            "{binned} vs {direct}"
        );
        assert!((a.chain_length.total_length_m - direct).abs() < 1e-12 * direct);
        // Minimum image: no branch vector longer than half the width.
        assert!(frame
            .contacts
            .iter()
            .filter_map(|c| frame.branch(c))
            .all(|r| r[0].abs() <= frame.width / 2.0));
        // ∫ P df = Σ P Δf = 1, tolerance 1e-12; all contacts binned.
        let integral: f64 = a.pf.histogram.iter().map(|b| b.p * (b.f_hi - b.f_lo)).sum();
        assert!((integral - 1.0).abs() < 1e-12, "{integral}");
        let n: usize = a.pf.histogram.iter().map(|b| b.count).sum();
        assert_eq!(n, a.n_grain_grain_contacts);
        assert_eq!(a.pf.overflow, 0);
        // ⟨f⟩ = 1 by construction.
        let mean_f: f64 = a
            .forces
            .grain_grain
            .iter()
            .map(|&k| a.forces.f[k])
            .sum::<f64>()
            / a.n_grain_grain_contacts as f64;
        assert!((mean_f - 1.0).abs() < 1e-12);
        // Angle bins count the same contacts, and every mean lies in [0, π/2].
        let na: usize = a.angle.branch.bins.iter().map(|b| b.count).sum();
        assert_eq!(na, n);
        for b in a.angle.branch.bins.iter().chain(&a.angle.force.bins) {
            if let Some(t) = b.mean_theta_rad {
                assert!((0.0..=FRAC_PI_2).contains(&t));
            }
        }
    }
}

#[test]
fn analysis_is_deterministic() {
    let frame = random_frame(11);
    let opts = AnalyzeOptions {
        figures: false,
        ..Default::default()
    };
    let a = serde_json::to_string(&analyze(&frame, &opts)).unwrap();
    let b = serde_json::to_string(&analyze(&frame, &opts)).unwrap();
    assert_eq!(a, b);
}

/// A force that grows linearly with depth, the same within each layer: the global f spreads over
/// [0.1, 1.9] but the depth-normalised f_ℓ is exactly 1 (tolerance 1e-12); a sparse top layer is
/// merged into the one below it.
#[test]
fn layer_normalisation_removes_a_depth_gradient() {
    use forcechain_analysis::forces::layer_normalised;
    let h = 0.1;
    // layers count from the lowest contact point: one at y = 0 carrying layer 0's force
    let (mut mags, mut ys) = (vec![10.0], vec![0.0]);
    for layer in 0..10 {
        for k in 0..50 {
            ys.push(h * (layer as f64 + 0.3 + 0.4 * k as f64 / 50.0));
            mags.push(10.0 - layer as f64);
        }
    }
    let fl = layer_normalised(&mags, &ys, h);
    assert!(fl.iter().all(|&f| (f - 1.0).abs() < 1e-12), "{fl:?}");

    // one contact alone in an 11th layer, carrying 3 N: merged with layer 9 (1 N × 50)
    mags.push(3.0);
    ys.push(h * 10.5);
    let fl = layer_normalised(&mags, &ys, h);
    let mean9 = (50.0 * 1.0 + 3.0) / 51.0;
    assert!((fl[fl.len() - 1] - 3.0 / mean9).abs() < 1e-12);
    assert!((fl[fl.len() - 2] - 1.0 / mean9).abs() < 1e-12);
    assert!((fl[0] - 1.0).abs() < 1e-12 && (fl[1] - 1.0).abs() < 1e-12);
    // degenerate inputs give zeros, never NaN
    assert_eq!(
        layer_normalised(&[1.0, 2.0], &[0.0, 1.0], 0.0),
        vec![0.0, 0.0]
    );
    assert_eq!(layer_normalised(&[0.0], &[0.0], 1.0), vec![0.0]);
}
