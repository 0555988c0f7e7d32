//! Must show 3: Peters finds the one straight strong chain in a weak background and only it;
//! rattler removal and coordination on a hand-built example match the hand count.

use crate::common;

use forcechain_analysis::chains::peters_chains;
use forcechain_analysis::coordination::coordination;
use forcechain_analysis::{Contact, Frame, Grain};

/// 7 × 7 square lattice (touching discs, periodic in x), weak contacts of 1 N everywhere, strong
/// vertical contacts of 100 N along column 3, and a strong horizontal pair (grains 0–1, 2 grains).
fn chain_network() -> Frame {
    let (n, r) = (7, 1e-3);
    let a = 2.0 * r;
    let mut frame = common::square_lattice(n, n, r, a, r);
    let id = |i: usize, k: usize| k * n + i;
    for k in 0..n {
        for i in 0..n {
            let right = id((i + 1) % n, k);
            let fh = if k == 0 && i == 0 { 100.0 } else { 1.0 };
            let c = common::contact_between(&frame, id(i, k), right, fh, 0.0);
            frame.contacts.push(c);
            if k + 1 < n {
                let fv = if i == 3 { 100.0 } else { 1.0 };
                let c = common::contact_between(&frame, id(i, k), id(i, k + 1), fv, 0.0);
                frame.contacts.push(c);
            }
        }
    }
    frame.validate().unwrap();
    frame
}

#[test]
fn peters_finds_exactly_the_strong_chain() {
    let frame = chain_network();
    let ch = peters_chains(&frame, 45.0, 3);
    assert_eq!(ch.count, 1, "chains: {:?}", ch.chains);
    let mut ids = ch.chains[0].grains.clone();
    ids.sort_unstable();
    let expect: Vec<usize> = (0..7).map(|k| k * 7 + 3).collect();
    assert_eq!(ids, expect);
    // Vertical chain: 0° to gravity (tolerance 1e-9 deg); length histogram {7: 1}.
    assert!(ch.chains[0].angle_to_gravity_deg.abs() < 1e-9);
    assert_eq!(
        ch.length_histogram.last().map(|b| (b.length, b.count)),
        Some((7, 1))
    );
    assert_eq!(
        ch.length_histogram.iter().map(|b| b.count).sum::<usize>(),
        1
    );
    // The two-grain strong pair is a candidate link but shorter than 3 grains.
    assert!(ch.n_candidates >= 9, "candidates {}", ch.n_candidates);
}

#[test]
fn peters_thresholds_and_weak_background() {
    // The straight chain survives a 1° alignment threshold; it is shorter than 8 grains;
    // a uniform (isotropic) network has no candidates above the mean and so no chain.
    let frame = chain_network();
    assert_eq!(peters_chains(&frame, 1.0, 3).count, 1);
    assert_eq!(peters_chains(&frame, 45.0, 8).count, 0);
    // Without the strong forces there is no chain at all.
    let mut weak = frame.clone();
    for c in &mut weak.contacts {
        c.fn_ = 1.0;
    }
    assert_eq!(peters_chains(&weak, 45.0, 3).count, 0);
}

/// Hand-built: triangle 0–1–2 with floor contacts for 0 and 1; a dangling branch 2–3–4–5;
/// an isolated grain 6; grain 7 touching 2 and the floor.
fn rattler_network() -> Frame {
    let grains: Vec<Grain> = (0..8)
        .map(|k| Grain::at_rest(k, k as f64 * 0.01, 0.01, 0.001))
        .collect();
    let cc = |i, j: Option<usize>| Contact::new(i, j, 1.0, 0.0, [1.0, 0.0], [0.0, 0.0]);
    let contacts = vec![
        cc(0, Some(1)),
        cc(1, Some(2)),
        cc(2, Some(0)),
        cc(0, None),
        cc(1, None),
        cc(3, Some(2)),
        cc(4, Some(3)),
        cc(4, Some(5)),
        cc(7, None),
        cc(7, Some(2)),
    ];
    Frame::new(grains, contacts, 1.0).unwrap()
}

#[test]
fn rattlers_and_coordination_match_hand_count() {
    let c = coordination(&rattler_network());
    // By hand: z = [3, 3, 4, 2, 2, 1, 0, 2]; removing 5 and 6, then 4, then 3 leaves 0, 1, 2, 7
    // with z = [3, 3, 3, 2]. Exact comparisons (tolerance 1e-12).
    assert_eq!(c.z, vec![3, 3, 4, 2, 2, 1, 0, 2]);
    assert_eq!(
        c.rattler,
        vec![false, false, false, true, true, true, true, false]
    );
    assert_eq!(c.n_rattlers, 4);
    assert!((c.rattler_fraction - 0.5).abs() < 1e-12);
    assert!((c.mean - 17.0 / 8.0).abs() < 1e-12);
    assert!((c.mean_without_rattlers - 11.0 / 4.0).abs() < 1e-12);
    assert_eq!(c.peak, 2);
    assert_eq!(c.peak_without_rattlers, 3);
    let h: Vec<usize> = c.histogram.iter().map(|b| b.count).collect();
    assert_eq!(h, vec![1, 1, 3, 2, 1]);
    let h2: Vec<usize> = c
        .histogram_without_rattlers
        .iter()
        .map(|b| b.count)
        .collect();
    assert_eq!(h2, vec![0, 0, 1, 3]);
    assert!(c.rule.contains("fewer than 2"));
}
