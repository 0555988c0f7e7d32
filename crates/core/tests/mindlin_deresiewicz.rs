//! Thornton's M-D scheme against the closed forms of docs/model.md §4.
//!
//! Constant N is obtained by holding the overlap α fixed; δ(t) is prescribed.

use crate::common;

use common::{drive, ramp, work};
use forcechain_core::{hertz, Material, MdHistory, MindlinDeresiewicz, PairParams};

/// Tolerance on T along the branches, as a fraction of μN (issue 2, test 3).
const TOL_T: f64 = 1e-3;
/// Relative tolerance on the energy dissipated per cycle.
const TOL_W: f64 = 0.01;
/// Steps per branch of the prescribed path.
const STEPS: usize = 20_000;
const ALPHA: f64 = 2e-6;

struct Setup {
    p: PairParams,
    mu_n: f64,
    a: f64,
    delta_s: f64,
}

fn setup() -> Setup {
    let p = PairParams::identical_spheres(1.25e-3, Material::PAPER_SAND);
    let nf = hertz(&p, ALPHA);
    let mu_n = p.friction * nf.elastic;
    let a = nf.contact_radius;
    Setup {
        p,
        mu_n,
        a,
        delta_s: 3.0 * mu_n / (16.0 * p.g_star * a),
    }
}

fn loading(s: &Setup, d: f64) -> f64 {
    s.mu_n * (1.0 - (1.0 - d / s.delta_s).powf(1.5))
}

fn unloading(s: &Setup, t_star: f64, d_m: f64, d: f64) -> f64 {
    t_star - 2.0 * s.mu_n * (1.0 - (1.0 - (d_m - d) / (2.0 * s.delta_s)).powf(1.5))
}

/// A fresh contact at constant N (one zero-displacement step fixes N_prev).
fn fresh(s: &Setup) -> MdHistory {
    let mut h = MdHistory::default();
    drive(&MindlinDeresiewicz, &s.p, &mut h, 0.0, &[(ALPHA, 0.0)]);
    h
}

#[test]
fn full_cycle_matches_closed_form_and_dissipation() {
    let s = setup();
    let t_frac = 0.8;
    let t_star = t_frac * s.mu_n;
    let d_m = s.delta_s * (1.0 - (1.0 - t_frac).powf(2.0 / 3.0));
    let mut h = fresh(&s);
    let law = MindlinDeresiewicz;

    let load = drive(&law, &s.p, &mut h, 0.0, &ramp(ALPHA, 0.0, d_m, STEPS));
    for x in &load {
        let err = (x.force - loading(&s, x.delta)).abs() / s.mu_n;
        assert!(err < TOL_T, "loading at δ = {:e}: err {err:e}", x.delta);
    }
    // initial tangent stiffness is Mindlin's 8G*a
    let k0 = load[0].force / load[0].delta;
    assert!(
        (k0 / (8.0 * s.p.g_star * s.a) - 1.0).abs() < 1e-9,
        "k0 {k0}"
    );

    let unload = drive(&law, &s.p, &mut h, d_m, &ramp(ALPHA, d_m, -d_m, 2 * STEPS));
    for x in &unload {
        let err = (x.force - unloading(&s, t_star, d_m, x.delta)).abs() / s.mu_n;
        assert!(err < TOL_T, "unloading at δ = {:e}: err {err:e}", x.delta);
    }
    assert!((unload.last().unwrap().force + t_star).abs() / s.mu_n < TOL_T);

    let reload = drive(&law, &s.p, &mut h, -d_m, &ramp(ALPHA, -d_m, d_m, 2 * STEPS));
    for x in &reload {
        // mirror image of the unloading branch
        let expected = -unloading(&s, t_star, d_m, -x.delta);
        let err = (x.force - expected).abs() / s.mu_n;
        assert!(err < TOL_T, "reloading at δ = {:e}: err {err:e}", x.delta);
    }
    // the loop closes at T*
    let end = reload.last().unwrap().force;
    assert!(
        (end - t_star).abs() / s.mu_n < TOL_T,
        "loop end {end} vs T* {t_star}"
    );

    // energy lost over the cycle δ_m → −δ_m → δ_m
    let t_m = unload[0].force; // ≈ T* one step after the turn; use the exact start below
    let _ = t_m;
    let w = work(load.last().unwrap().force, d_m, &unload)
        + work(unload.last().unwrap().force, -d_m, &reload);
    let dw = 9.0 * s.mu_n * s.mu_n / (10.0 * s.a * s.p.g_star)
        * (1.0
            - (1.0 - t_frac).powf(5.0 / 3.0)
            - 5.0 * t_frac / 6.0 * (1.0 + (1.0 - t_frac).powf(2.0 / 3.0)));
    assert!(dw > 0.0);
    assert!((w - dw).abs() / dw < TOL_W, "dissipated {w:e} vs ΔW {dw:e}");
}

#[test]
fn mirror_loading_is_exact_mirror() {
    let s = setup();
    let law = MindlinDeresiewicz;
    let d_m = 0.7 * s.delta_s;
    let path: Vec<(f64, f64)> = ramp(ALPHA, 0.0, d_m, 3000)
        .into_iter()
        .chain(ramp(ALPHA, d_m, -0.4 * d_m, 2000))
        .chain(ramp(ALPHA, -0.4 * d_m, 1.2 * d_m, 3000))
        .collect();
    let mirrored: Vec<(f64, f64)> = path.iter().map(|&(a, d)| (a, -d)).collect();
    let (mut h1, mut h2) = (fresh(&s), fresh(&s));
    let a = drive(&law, &s.p, &mut h1, 0.0, &path);
    let b = drive(&law, &s.p, &mut h2, 0.0, &mirrored);
    for (x, y) in a.iter().zip(&b) {
        assert_eq!(
            x.force.to_bits(),
            (-y.force).to_bits(),
            "mirror differs at δ = {:e}",
            x.delta
        );
        assert_eq!(x.sliding, y.sliding);
    }
    assert!(
        a.iter().any(|x| x.force > 0.5 * s.mu_n),
        "path must reach the non-linear range"
    );
}

#[test]
fn partial_unload_then_reload_rejoins_loading_curve_at_t_star() {
    let s = setup();
    let law = MindlinDeresiewicz;
    let d_m = 0.5 * s.delta_s;
    let d_r = 0.1 * s.delta_s; // partial unload: δ_m → δ_r, then back beyond δ_m
    let mut h = fresh(&s);
    let load = drive(&law, &s.p, &mut h, 0.0, &ramp(ALPHA, 0.0, d_m, STEPS));
    let t_star = load.last().unwrap().force;
    let un = drive(&law, &s.p, &mut h, d_m, &ramp(ALPHA, d_m, d_r, STEPS));
    for x in &un {
        let err = (x.force - unloading(&s, t_star, d_m, x.delta)).abs() / s.mu_n;
        assert!(
            err < TOL_T,
            "partial unloading at δ = {:e}: err {err:e}",
            x.delta
        );
    }
    let t_2star = un.last().unwrap().force;
    let re = drive(&law, &s.p, &mut h, d_r, &ramp(ALPHA, d_r, d_m, STEPS));
    for x in &re {
        let expected =
            t_2star + 2.0 * s.mu_n * (1.0 - (1.0 - (x.delta - d_r) / (2.0 * s.delta_s)).powf(1.5));
        let err = (x.force - expected).abs() / s.mu_n;
        assert!(err < TOL_T, "reloading at δ = {:e}: err {err:e}", x.delta);
    }
    let back = re.last().unwrap().force;
    assert!(
        (back - t_star).abs() / s.mu_n < TOL_T,
        "reload reaches {back} vs T* {t_star}"
    );
    // beyond δ_m the contact follows the virgin loading curve again
    let d_end = 0.9 * s.delta_s;
    let more = drive(&law, &s.p, &mut h, d_m, &ramp(ALPHA, d_m, d_end, STEPS));
    for x in &more {
        let err = (x.force - loading(&s, x.delta)).abs() / s.mu_n;
        assert!(
            err < TOL_T,
            "continued loading at δ = {:e}: err {err:e}",
            x.delta
        );
    }
}

#[test]
fn gross_sliding_caps_at_mu_n() {
    let s = setup();
    let mut h = fresh(&s);
    let out = drive(
        &MindlinDeresiewicz,
        &s.p,
        &mut h,
        0.0,
        &ramp(ALPHA, 0.0, 2.0 * s.delta_s, STEPS),
    );
    let last = out.last().unwrap();
    assert!(last.sliding);
    assert!((last.force - s.mu_n).abs() <= 1e-12 * s.mu_n);
}

/// Issue 2, test 4: rising N with ΔT/ΔN < μ has no micro-slip: θ = 1, stiffness 8G*a.
#[test]
fn rising_normal_force_below_mu_gives_no_slip() {
    let p = PairParams::identical_spheres(1.25e-3, Material::PAPER_SAND);
    let law = MindlinDeresiewicz;
    let (a0, a1) = (1e-6, 4e-6);
    let n = 10_000;
    let (n0, n1) = (hertz(&p, a0).elastic, hertz(&p, a1).elastic);
    let k = 8.0 * p.g_star * p.r_star.sqrt();
    // δ1 chosen so that the elastic T at the end is 0.6 μ (N1 − N0): ΔT/ΔN < μ on average
    let t_lin = 2.0 / 3.0 * (a1.powf(1.5) - a0.powf(1.5)) / (a1 - a0); // mean of √α
    let delta1 = 0.6 * p.friction * (n1 - n0) / (k * t_lin);
    let path: Vec<(f64, f64)> = (1..=n)
        .map(|i| (a0 + (a1 - a0) * i as f64 / n as f64, delta1 / n as f64))
        .collect();
    let mut h = MdHistory::default();
    drive(&law, &p, &mut h, 0.0, &[(a0, 0.0)]);
    let out = drive(&law, &p, &mut h, 0.0, &path);
    let mut prev = 0.0;
    for (i, x) in out.iter().enumerate() {
        let a = p.contact_radius(path[i].0);
        let dt = x.force - prev;
        assert!(
            (dt - 8.0 * p.g_star * a * path[i].1).abs() <= 1e-9 * dt.abs(),
            "step {i}: θ ≠ 1"
        );
        prev = x.force;
    }
    // the force path against ∫ 8G*√(R*α) dδ
    for (i, x) in out.iter().enumerate().step_by(500) {
        let s = (i + 1) as f64 / n as f64;
        let al = a0 + (a1 - a0) * s;
        let exact = k * delta1 / (a1 - a0) * 2.0 / 3.0 * (al.powf(1.5) - a0.powf(1.5));
        assert!(
            (x.force - exact).abs() <= 1e-3 * exact,
            "step {i}: {} vs {exact}",
            x.force
        );
    }

    // Control: the same displacement without the rise of N micro-slips (T falls below elastic).
    let mut h = MdHistory::default();
    drive(&law, &p, &mut h, 0.0, &[(a1, 0.0)]);
    let flat: Vec<(f64, f64)> = path.iter().map(|&(_, d)| (a1, d)).collect();
    let out_flat = drive(&law, &p, &mut h, 0.0, &flat);
    let elastic = 8.0 * p.g_star * p.contact_radius(a1) * delta1;
    assert!(out_flat.last().unwrap().force < (1.0 - 1e-3) * elastic);
}
