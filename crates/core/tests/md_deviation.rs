//! `mindlin-deresiewicz` (Thornton's scheme) and `mindlin-deresiewicz-exact`
//! against the MDR oracle (tests/common/mdr.rs, converged: see mdr_oracle.rs):
//! (a) oblique impacts of Chung & Ooi's alumina sphere on a rigid wall, elastic
//! Hertz normal, 1°–89°; (b) prescribed (α(t), δ(t)) histories.
//!
//! Run with `--nocapture` for the deviation tables.

use crate::common;

use common::mdr::{
    alumina_on_wall, deviation, forces, history, law_force, max_overlap, oblique_impact, row_force,
    History, Rebound, ALUMINA_SPEED,
};
use forcechain_core::{
    Material, MindlinDeresiewicz, MindlinDeresiewiczExact, PairParams, TangentialLaw,
};

/// Steps per Hertz contact time in the impacts (the oracle is converged to 5
/// digits at 1000 springs × 1000 steps, mdr_oracle.rs).
const STEPS: f64 = 2000.0;
const SPRINGS: usize = 2000;
const ANGLES: [f64; 16] = [
    1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 60.0, 70.0, 80.0, 89.0,
];

fn impact(theta: f64, f: impl FnMut(f64, f64) -> f64) -> Rebound {
    let (p, m, r) = alumina_on_wall();
    oblique_impact(&p, m, r, ALUMINA_SPEED, theta, STEPS, f)
}

fn oracle(theta: f64) -> Rebound {
    let (p, m, _) = alumina_on_wall();
    let width = 1.05 * p.contact_radius(max_overlap(&p, m, ALUMINA_SPEED));
    impact(theta, row_force(p, width, SPRINGS))
}

fn rel(x: f64, y: f64) -> f64 {
    (x - y).abs() / y.abs()
}

/// Per angle: (θ, oracle, relative deviation of e_t and of the spin) for `law`.
fn impact_deviations<L: TangentialLaw>(law: L) -> Vec<(f64, Rebound, f64, f64)> {
    let (p, _, _) = alumina_on_wall();
    ANGLES
        .iter()
        .map(|&th| {
            let o = oracle(th);
            let x = impact(th, law_force(law, p));
            (th, o, rel(x.e_t, o.e_t), rel(x.spin, o.spin))
        })
        .collect()
}

fn print_impacts(name: &str, rows: &[(f64, Rebound, f64, f64)]) {
    println!("{name} against the MDR oracle, alumina on a rigid wall, 3.9 m/s");
    println!(
        "{:>5} | {:>9} {:>9} | {:>10} {:>10}",
        "θ °", "e_t MDR", "spin MDR", "Δe_t/e_t", "Δspin/spin"
    );
    for (th, o, de, ds) in rows {
        println!(
            "{th:>5} | {:>9.5} {:>9.5} | {de:>10.2e} {ds:>10.2e}",
            o.e_t, o.spin
        );
    }
}

/// Thornton's scheme: the deviation it actually has, by incidence. Measured at
/// 2000 steps per contact time: the largest is at small incidence (stick
/// dominated, the contact unloads while stuck), falling to rounding in gross
/// sliding. The bounds below are those measurements rounded up.
#[test]
fn thornton_deviation_by_angle() {
    let rows = impact_deviations(MindlinDeresiewicz);
    print_impacts("mindlin-deresiewicz", &rows);
    for &(th, _, de, ds) in &rows {
        let (be, bs) = thornton_impact_bound(th);
        assert!(
            de < be && ds < bs,
            "{th}°: Δe_t {de:e}, Δspin {ds:e} beyond ({be}, {bs})"
        );
    }
    // and it is not exact where it is said to be approximate
    let small = rows
        .iter()
        .filter(|r| r.0 <= 10.0)
        .map(|r| r.3)
        .fold(0.0, f64::max);
    assert!(
        small > 1e-3,
        "Thornton's scheme unexpectedly exact at small angles: {small:e}"
    );
}

/// The bounds of `thornton_deviation_by_angle` (relative, e_t and spin).
fn thornton_impact_bound(theta: f64) -> (f64, f64) {
    match theta {
        t if t <= 2.0 => (0.15, 0.55),
        t if t <= 5.0 => (0.08, 0.25),
        t if t <= 10.0 => (0.02, 0.035),
        t if t <= 25.0 => (2.5e-3, 3.5e-3),
        // gross sliding from the start: Coulomb, as exact as the oracle
        _ => (1e-6, 1e-6),
    }
}

/// The exact law within 1 % of the oracle at every angle.
#[test]
fn exact_law_matches_oracle_impacts() {
    let rows = impact_deviations(MindlinDeresiewiczExact);
    print_impacts("mindlin-deresiewicz-exact", &rows);
    for &(th, _, de, ds) in &rows {
        assert!(de < 0.01 && ds < 0.01, "{th}°: Δe_t {de:e}, Δspin {ds:e}");
    }
}

fn sand() -> PairParams {
    PairParams::identical_spheres(1.25e-3, Material::PAPER_SAND)
}

const ALPHA_MAX: f64 = 2e-6;
const SEEDS: [u64; 4] = [1, 2, 3, 4];
const SEG_STEPS: usize = 400;

/// Worst max|ΔT|/(μN_max) over the seeds, per history kind, for `law`.
fn history_deviations<L: TangentialLaw>(law: L) -> Vec<(History, f64)> {
    let p = sand();
    let width = 1.05 * p.contact_radius(ALPHA_MAX);
    History::ALL
        .iter()
        .map(|&kind| {
            let worst = SEEDS
                .iter()
                .map(|&seed| {
                    let path = history(kind, seed, &p, ALPHA_MAX, SEG_STEPS);
                    let o = forces(&path, row_force(p, width, SPRINGS));
                    let t = forces(&path, law_force(law, p));
                    deviation(&p, &path, &t, &o)
                })
                .fold(0.0, f64::max);
            println!(
                "{:>28} {kind:>12?}: max |ΔT|/(μN_max) = {worst:.2e}",
                L::NAME
            );
            (kind, worst)
        })
        .collect()
}

/// Thornton's scheme along the histories. At constant N it follows the closed
/// forms of one loop (mindlin_deresiewicz.rs) but remembers one pair of turning
/// points (T*, T**), not the stack nested reversals need: the `ConstantN`
/// histories reverse inside earlier loops. Once N changes while the contact
/// sticks, the released traction is a proportional share, not the one the
/// shrinking edge carried.
#[test]
fn thornton_deviation_by_history() {
    for (kind, dev) in history_deviations(MindlinDeresiewicz) {
        // measured (seeds 1–4, 400 steps per segment): 4.19e-2, 8.90e-2, 9.86e-2, 1.36e-1
        let bound = match kind {
            History::UnloadStuck => 0.05,
            History::ConstantN => 0.1,
            History::Oblique => 0.11,
            History::Random => 0.15,
        };
        assert!(dev < bound, "{kind:?}: {dev:e} ≥ {bound}");
    }
}

/// The exact law within 1 % of μN_max of the oracle along every history.
#[test]
fn exact_law_matches_oracle_histories() {
    for (kind, dev) in history_deviations(MindlinDeresiewiczExact) {
        assert!(dev < 0.01, "{kind:?}: {dev:e}");
    }
}

/// The exact law at constant N against the closed forms of docs/model.md §4:
/// loading, unloading to −T*, reloading to T* (1e-3 μN at 4000 steps per
/// branch), and the energy lost per cycle ΔW (1 %).
#[test]
fn exact_law_matches_constant_n_closed_forms() {
    use common::{drive, ramp, work};
    use forcechain_core::{hertz, ExactHistory};
    let p = sand();
    let law = MindlinDeresiewiczExact;
    let nf = hertz(&p, ALPHA_MAX);
    let mu_n = p.friction * nf.elastic;
    let a = nf.contact_radius;
    let ds = 3.0 * mu_n / (16.0 * p.g_star * a);
    let load = |d: f64| mu_n * (1.0 - (1.0 - d / ds).powf(1.5));
    let unload = |ts: f64, dm: f64, d: f64| {
        ts - 2.0 * mu_n * (1.0 - (1.0 - (dm - d) / (2.0 * ds)).powf(1.5))
    };
    let t_frac: f64 = 0.8;
    let dm = ds * (1.0 - (1.0 - t_frac).powf(2.0 / 3.0));
    let t_star = t_frac * mu_n;
    let steps = 4000;
    let mut h = ExactHistory::default();
    drive(&law, &p, &mut h, 0.0, &[(ALPHA_MAX, 0.0)]);
    let l = drive(&law, &p, &mut h, 0.0, &ramp(ALPHA_MAX, 0.0, dm, steps));
    let u = drive(&law, &p, &mut h, dm, &ramp(ALPHA_MAX, dm, -dm, 2 * steps));
    let r = drive(&law, &p, &mut h, -dm, &ramp(ALPHA_MAX, -dm, dm, 2 * steps));
    let worst = l
        .iter()
        .map(|x| (x.force - load(x.delta)).abs())
        .chain(
            u.iter()
                .map(|x| (x.force - unload(t_star, dm, x.delta)).abs()),
        )
        .chain(
            r.iter()
                .map(|x| (x.force + unload(t_star, dm, -x.delta)).abs()),
        )
        .fold(0.0, f64::max)
        / mu_n;
    assert!(worst < 1e-3, "worst {worst:e} μN");
    assert_eq!(h.lossy, 0, "a single loop must fit the store exactly");
    let w = work(l.last().unwrap().force, dm, &u) + work(u.last().unwrap().force, -dm, &r);
    let dw = 9.0 * mu_n * mu_n / (10.0 * a * p.g_star)
        * (1.0
            - (1.0 - t_frac).powf(5.0 / 3.0)
            - 5.0 * t_frac / 6.0 * (1.0 + (1.0 - t_frac).powf(2.0 / 3.0)));
    assert!((w - dw).abs() / dw < 0.01, "dissipated {w:e} vs ΔW {dw:e}");
    // gross sliding: T = μN exactly, flagged
    let s = drive(&law, &p, &mut h, dm, &ramp(ALPHA_MAX, dm, 3.0 * ds, steps));
    let last = s.last().unwrap();
    assert!(last.sliding && last.force == mu_n);
}

/// The 1° impact overflows the store (the contact grows while δ̇/ȧ varies): the
/// lossy merges happen, and the rebound stays within 1 % of the oracle (checked
/// in `exact_law_matches_oracle_impacts`); without merges it would be exact to
/// the oracle's resolution, as the histories are.
#[test]
fn small_incidence_impact_overflows_the_store() {
    use forcechain_core::{hertz, ExactHistory, TangentialInput};
    let (p, _, _) = alumina_on_wall();
    let mut h = ExactHistory::default();
    let mut lossy = 0;
    let mut most = 0;
    let o = impact(1.0, |alpha, dd| {
        let nf = hertz(&p, alpha);
        let t = MindlinDeresiewiczExact.update(&mut h, &TangentialInput::new(&p, &nf, dd));
        lossy = lossy.max(h.lossy);
        most = most.max(h.len);
        t.force
    });
    assert!(lossy > 100, "only {lossy} lossy merges");
    assert_eq!(
        most as usize,
        forcechain_core::contact::tangential::MAX_POINTS
    );
    let r = oracle(1.0);
    assert!(rel(o.spin, r.spin) < 0.01 && rel(o.e_t, r.e_t) < 0.01);
}

/// A contact loaded to T ≈ 0.66 μN, then vibrating for 20 000 steps as
/// contacts in a settling pile do: N oscillating by ±1 % with δ held, δ
/// jittering by random ±2e-3 δ_s per step at constant N, and both. Returns the
/// deviations (exact law, Thornton) in μN_max, the oracle's and Thornton's
/// final T/μN and the exact law's lossy merges.
fn vibrate(n_amp: f64, d_amp: f64) -> (f64, f64, f64, f64, u16) {
    use forcechain_core::{hertz, ExactHistory, TangentialInput};
    use rand::{Rng, SeedableRng};
    let p = sand();
    let ds = p.friction * p.e_star * ALPHA_MAX / (4.0 * p.g_star);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let mut path: Vec<(f64, f64)> = vec![(0.3 * ALPHA_MAX, 0.0)];
    path.extend((1..=400).map(|k| {
        (
            0.3 * ALPHA_MAX + 0.7 * ALPHA_MAX * k as f64 / 400.0,
            0.5 * ds / 400.0,
        )
    }));
    let mut phase: f64 = 0.0;
    for _ in 0..20_000 {
        phase += rng.random_range(0.0..0.6);
        let alpha = ALPHA_MAX * (1.0 + n_amp * phase.sin());
        path.push((alpha, d_amp * rng.random_range(-1.0..1.0) * ds));
    }
    let width = 1.05 * p.contact_radius(1.02 * ALPHA_MAX);
    let o = forces(&path, row_force(p, width, SPRINGS));
    let mut h = ExactHistory::default();
    let t: Vec<f64> = path
        .iter()
        .map(|&(a, d)| {
            let nf = hertz(&p, a);
            MindlinDeresiewiczExact
                .update(&mut h, &TangentialInput::new(&p, &nf, d))
                .force
        })
        .collect();
    let th = forces(&path, law_force(MindlinDeresiewicz, p));
    let mu_n = p.friction * hertz(&p, path.last().unwrap().0).elastic;
    (
        deviation(&p, &path, &t, &o),
        deviation(&p, &path, &th, &o),
        o.last().unwrap() / mu_n,
        th.last().unwrap() / mu_n,
        h.lossy,
    )
}

/// Vibrating contacts (see [`vibrate`]). The exact law's store saturates and
/// merges, yet it stays within 1e-4 μN_max of the oracle. Thornton's scheme
/// ratchets T towards zero where the oracle keeps it: with δ held, every fall
/// of N takes μΔN(1 − θ) off T and no rise gives it back (θ = 1 there); with δ
/// jittering, a reload reaching the last turning point rejoins the soft virgin
/// curve instead of the outer loop. Measured: T/μN at the end 0.592 (oracle)
/// against 0.003 (Thornton), 0.504 against 0.062, 0.496 against −0.037; max
/// deviation 0.585, 0.442, 0.579 μN_max. The bounds are those, rounded up.
#[test]
fn vibrating_contacts_against_the_oracle() {
    for (name, n_amp, d_amp, bound) in [
        ("N ±1 %, δ held", 0.01, 0.0, 0.62),
        ("δ jitter, N constant", 0.0, 2e-3, 0.47),
        ("both", 0.01, 2e-3, 0.62),
    ] {
        let (de, dt, t_o, t_th, lossy) = vibrate(n_amp, d_amp);
        println!(
            "vibrating ({name}): exact {de:.2e}, Thornton {dt:.3} of μN_max; \
             final T/μN oracle {t_o:.3}, Thornton {t_th:.3}; exact law lossy merges {lossy}"
        );
        assert!(
            lossy > 300,
            "{name}: the store must saturate ({lossy} merges)"
        );
        assert!(de < 1e-4, "{name}: exact law {de:e}");
        assert!(dt < bound, "{name}: Thornton {dt:e}");
        assert!(t_o > 0.4, "{name}: the oracle keeps T ({t_o})");
    }
}
