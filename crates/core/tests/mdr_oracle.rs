//! The MDR oracle (tests/common/mdr.rs) against Hertz, the closed forms of
//! docs/model.md §4 and §7, and its own refinement (the convergence table).
//!
//! Convergence (`oracle_converges -- --nocapture`), alumina sphere on a rigid
//! wall at 3.9 m/s, e_t and spin ω'R/v_t:
//!
//! | springs | steps/t_c | e_t 2° | spin 2° | e_t 10° | spin 10° | e_t 45° | spin 45° |
//! |---|---|---|---|---|---|---|---|
//! | 250 | 2000 | 0.77886 | 0.55284 | 0.63995 | 0.90013 | 0.81600 | 0.46000 |
//! | 1000–4000 | 2000 | 0.77886 | 0.55284 | 0.63995 | 0.90013 | 0.81600 | 0.46000 |
//! | 2000 | 500 | 0.77887 | 0.55284 | 0.63995 | 0.90012 | 0.81600 | 0.46000 |
//! | 2000 | 1000–4000 | 0.77886 | 0.55284 | 0.63995 | 0.90013 | 0.81600 | 0.46000 |
//!
//! so 5 digits are reached from 250 springs (at 2000 steps) and from 1000 steps
//! per contact time (at 2000 springs); the
//! comparisons use 2000 × 2000. Without the entering rule (a spring entering
//! mid-step collects (1 − τ)Δδ) the spin at 2° converged only to first order in
//! Δt. On the prescribed histories (sand, α ≤ 2 µm) the row's T at the ends of
//! the linear segments does not depend on the steps per segment (the row is
//! exact for a path linear within each step), and differs from 4000 springs by
//! 3.3e-6, 4.2e-7, 1.2e-7 μN_max at 500, 1000, 2000 springs.

use crate::common;

use common::mdr::{
    alumina_on_wall, forces, history, max_overlap, oblique_impact, row_force, History, MdrRow,
    ALUMINA_SPEED,
};
use common::ramp;
use forcechain_core::{hertz, Material, PairParams};

const ALPHA: f64 = 2e-6;

fn sand() -> PairParams {
    PairParams::identical_spheres(1.25e-3, Material::PAPER_SAND)
}

/// N and a of the row against Hertz: N = (4/3)E*√R* α^{3/2} and a = √(R*α),
/// the error falling as the row is refined (midpoint rule: about Δx²).
#[test]
fn row_reproduces_hertz() {
    let p = sand();
    let a = p.contact_radius(ALPHA);
    let mut prev = f64::INFINITY;
    for springs in [100, 400, 1600, 6400] {
        let mut row = MdrRow::new(&p, 1.5 * a, springs);
        let (n, _) = row.step(ALPHA, 0.0);
        let err = (n / hertz(&p, ALPHA).elastic - 1.0).abs();
        let dx = 1.5 * a / springs as f64;
        // the last spring in contact lies within Δx of a
        let inside = (0..springs)
            .filter(|&j| ALPHA - ((j as f64 + 0.5) * dx).powi(2) / p.r_star > 0.0)
            .count();
        assert!(
            (inside as f64 * dx - a).abs() <= dx,
            "edge at {springs} springs"
        );
        assert!(
            err < 4.0 / (springs * springs) as f64,
            "{springs}: N error {err:e}"
        );
        assert!(err < prev, "N error must fall with refinement");
        prev = err;
    }
}

/// Loading, unloading and reloading at constant N: the oracle follows
/// Mindlin–Deresiewicz's closed forms (docs/model.md §4) within 2e-3 μN at 4000
/// springs and 4000 steps per branch, and the loop closes at T*.
#[test]
fn oracle_matches_constant_n_closed_forms() {
    let p = sand();
    let nf = hertz(&p, ALPHA);
    let mu_n = p.friction * nf.elastic;
    let ds = 3.0 * mu_n / (16.0 * p.g_star * nf.contact_radius);
    let load = |d: f64| mu_n * (1.0 - (1.0 - d / ds).powf(1.5));
    let unload = |ts: f64, dm: f64, d: f64| {
        ts - 2.0 * mu_n * (1.0 - (1.0 - (dm - d) / (2.0 * ds)).powf(1.5))
    };
    let mut row = MdrRow::new(&p, 1.2 * nf.contact_radius, 4000);
    row.step(ALPHA, 0.0);
    let dm = 0.8 * ds;
    let steps = 4000;
    let mut delta = 0.0;
    let mut worst: f64 = 0.0;
    for (dd, _) in ramp(ALPHA, 0.0, dm, steps).iter().map(|&(_, d)| (d, ())) {
        delta += dd;
        worst = worst.max((row.step(ALPHA, dd).1 - load(delta)).abs() / mu_n);
    }
    let t_star = load(dm);
    for &(_, dd) in &ramp(ALPHA, dm, -dm, 2 * steps) {
        delta += dd;
        worst = worst.max((row.step(ALPHA, dd).1 - unload(t_star, dm, delta)).abs() / mu_n);
    }
    let mut end = 0.0;
    for &(_, dd) in &ramp(ALPHA, -dm, dm, 2 * steps) {
        delta += dd;
        end = row.step(ALPHA, dd).1;
        worst = worst.max((end + unload(t_star, dm, -delta)).abs() / mu_n);
    }
    assert!(worst < 2e-3, "worst deviation {worst:e} μN");
    assert!(
        (end - t_star).abs() < 2e-3 * mu_n,
        "loop end {end} vs T* {t_star}"
    );
    // gross sliding caps at μN (of the row's own N, within its Hertz error)
    let (n_row, t) = row.step(ALPHA, 2.0 * ds);
    assert!((t - p.friction * n_row).abs() <= 1e-12 * t);
    assert!((n_row / nf.elastic - 1.0).abs() < 1e-5);
}

/// Oblique impacts in gross sliding (tan θ > 3.5μ(1 + e), e = 1): the oracle's
/// rebound against docs/model.md §7, v_t'/v_t = 1 − 2μ/tan θ and ω'R/v_t = 5μ/tan θ,
/// within 2e-3 (the short stick phase at the start of the contact is the rest).
#[test]
fn oracle_matches_gross_sliding_impacts() {
    let (p, m, r) = alumina_on_wall();
    let amax = max_overlap(&p, m, ALUMINA_SPEED);
    let width = 1.05 * p.contact_radius(amax);
    for theta in [45.0_f64, 60.0, 80.0] {
        let mu2 = 2.0 * p.friction / theta.to_radians().tan();
        let out = oblique_impact(
            &p,
            m,
            r,
            ALUMINA_SPEED,
            theta,
            2000.0,
            row_force(p, width, 2000),
        );
        assert!((out.e_n - 1.0).abs() < 1e-5, "e_n {}", out.e_n);
        assert!(
            (out.e_t - (1.0 - mu2)).abs() < 2e-3,
            "{theta}°: e_t {}",
            out.e_t
        );
        assert!(
            (out.spin - 2.5 * mu2).abs() < 2e-3 * 2.5 * mu2.max(0.1),
            "{theta}°: spin {}",
            out.spin
        );
    }
}

/// The convergence table: the oracle's outputs against springs and steps.
/// Impacts (2°, 10°, 45°) and two histories; at 2000 springs × 2000 steps per
/// contact time (impacts) or 400 steps per segment (histories) the asserted
/// quantities stop changing beyond 2e-4 when either is doubled.
#[test]
fn oracle_converges() {
    let (p, m, r) = alumina_on_wall();
    let amax = max_overlap(&p, m, ALUMINA_SPEED);
    let width = 1.05 * p.contact_radius(amax);
    println!("impacts: e_t and spin ω'R/v_t; springs × steps per contact time");
    println!(
        "{:>7} {:>6} | {:>9} {:>9} | {:>9} {:>9} | {:>9} {:>9}",
        "springs", "steps", "e_t 2°", "spin 2°", "e_t 10°", "spin 10°", "e_t 45°", "spin 45°"
    );
    let run = |springs: usize, steps: f64| -> Vec<f64> {
        [2.0, 10.0, 45.0]
            .iter()
            .flat_map(|&th| {
                let o = oblique_impact(
                    &p,
                    m,
                    r,
                    ALUMINA_SPEED,
                    th,
                    steps,
                    row_force(p, width, springs),
                );
                [o.e_t, o.spin]
            })
            .collect()
    };
    let mut table = Vec::new();
    for (springs, steps) in [
        (250, 2000.0),
        (500, 2000.0),
        (1000, 2000.0),
        (2000, 2000.0),
        (4000, 2000.0),
        (2000, 500.0),
        (2000, 1000.0),
        (2000, 4000.0),
    ] {
        let v = run(springs, steps);
        println!(
            "{springs:>7} {steps:>6} | {:>9.5} {:>9.5} | {:>9.5} {:>9.5} | {:>9.5} {:>9.5}",
            v[0], v[1], v[2], v[3], v[4], v[5]
        );
        table.push(((springs, steps as usize), v));
    }
    let get = |k: (usize, usize)| table.iter().find(|x| x.0 == k).unwrap().1.clone();
    let base = get((2000, 2000));
    for other in [get((4000, 2000)), get((2000, 4000))] {
        for (a, b) in base.iter().zip(&other) {
            assert!((a - b).abs() < 2e-4, "impact not converged: {a} vs {b}");
        }
    }

    let sand = sand();
    let hmax = 2e-6;
    let hw = 1.05 * sand.contact_radius(hmax);
    println!("histories: max |T − T(4000 springs, 1600 steps)| / μN_max");
    let refh = |kind, springs, steps| {
        let path = history(kind, 7, &sand, hmax, steps);
        let t = forces(&path, row_force(sand, hw, springs));
        (path, t)
    };
    for kind in [History::UnloadStuck, History::Random] {
        // compare at the ends of segments, common to every step count
        let ends = |steps: usize, t: &[f64]| -> Vec<f64> {
            (0..t.len())
                .filter(|k| k % steps == 0)
                .map(|k| t[k])
                .collect()
        };
        let (path, fine) = refh(kind, 4000, 1600);
        let n_max = path
            .iter()
            .map(|&(a, _)| hertz(&sand, a).elastic)
            .fold(0.0, f64::max);
        let fine = ends(1600, &fine);
        for (springs, steps) in [
            (500, 400),
            (1000, 400),
            (2000, 400),
            (2000, 100),
            (2000, 200),
            (2000, 800),
        ] {
            let (_, t) = refh(kind, springs, steps);
            let e = ends(steps, &t)
                .iter()
                .zip(&fine)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max)
                / (sand.friction * n_max);
            println!("{kind:?} {springs:>5} springs {steps:>4} steps/segment: {e:.2e}");
            if (springs, steps) == (2000, 400) {
                assert!(e < 2e-3, "{kind:?} not converged: {e:e}");
            }
        }
    }
}
