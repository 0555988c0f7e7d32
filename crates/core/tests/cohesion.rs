//! Cohesion (`contact.cohesion = "dmt"`, `forcechain_core::contact::cohesion`) against
//! closed forms:
//!
//! * a pair pulled apart quasi-statically: the tension grows to the pull-off force
//!   F_c = 2π w R* as the overlap goes to 0⁺ (within 1 %) and vanishes apart (DMT has no
//!   range);
//! * a grain under a fixed one hangs, at the overlap where F_Hertz = F_c − m g (within
//!   1 %), when F_c > m g, and falls freely when F_c < m g;
//! * the Coulomb limit takes the compressive load F_n + 2 F_c.

use forcechain_core::contact::cohesion::Cohesion;
use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::{
    Domain, Floor, GrainInit, Material, MindlinDeresiewicz, Particles, Settings, World,
};
use std::f64::consts::PI;

const D: f64 = 2.5e-3;
const R: f64 = 0.5 * D;
const G: f64 = 9.8;

fn settings(work: f64) -> Settings {
    let m = Material {
        friction: 0.5,
        ..Material::PAPER_SAND
    };
    Settings {
        dt: 0.2 * forcechain_core::timestep::rayleigh_time(R, &m),
        skin: 0.1 * D,
        damping: NormalDamping::from_restitution(0.5),
        tangential_damping: 0.0,
        material: m,
        rolling: None,
        cohesion: Some(Cohesion::Dmt { work }),
    }
}

fn grain(x: f64, y: f64, fixed: bool) -> GrainInit {
    GrainInit {
        x,
        y,
        vx: 0.0,
        vy: 0.0,
        omega: 0.0,
        radius: R,
        fixed,
    }
}

fn open(gravity: f64) -> Domain {
    Domain {
        width: None,
        floor: Floor::None,
        gravity,
        height: None,
        motion: Default::default(),
    }
}

/// E* of two grains of the paper's sand: 1/E* = 2(1 − ν²)/E.
fn e_star(m: &Material) -> f64 {
    m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio.powi(2)))
}

/// The normal force of two grains at overlap `overlap`, both at rest (one fixed).
fn pair_force(s: Settings, overlap: f64) -> (f64, bool) {
    let g = [grain(0.0, 0.0, true), grain(0.0, D - overlap, false)];
    let w = World::new(
        MindlinDeresiewicz,
        open(0.0),
        s,
        Particles::from_grains(&g, s.material.density),
    );
    let f = w.pairs.force[0];
    (f.fn_, f.active())
}

#[test]
fn a_pair_pulls_off_at_two_pi_w_r_star_and_has_no_range() {
    let work = 0.05;
    let s = settings(work);
    let fc = 2.0 * PI * work * 0.5 * R;
    // from 1 µm of overlap down to 1 nm, then apart
    let mut min = f64::INFINITY;
    for k in 0..=300 {
        let overlap = 1e-6 * 10f64.powf(-3.0 * k as f64 / 300.0);
        let (f, active) = pair_force(s, overlap);
        assert!(active);
        // Hertz minus the pull-off, to rounding
        let hertz = 4.0 / 3.0 * e_star(&s.material) * (0.5 * R).sqrt() * overlap.powf(1.5);
        assert!(
            (f - (hertz - fc)).abs() < 1e-9 * fc,
            "α {overlap}: {f} vs {}",
            hertz - fc
        );
        min = min.min(f);
    }
    let err = (-min - fc) / fc;
    println!(
        "DMT pull-off {:.6e} N, 2π w R* = {fc:.6e} N ({:+.4} %)",
        -min,
        100.0 * err
    );
    assert!(err.abs() < 0.01);
    let (f, active) = pair_force(s, -1e-9);
    assert!(!active && f == 0.0, "apart: {f}");
}

/// A grain released at rest just touching a fixed grain above it, under gravity, with the
/// pull-off F_c = `ratio` m g: (its overlap, its speed, its fall) after 0.1 s.
fn hang(ratio: f64) -> (f64, f64, f64) {
    let m = Material::PAPER_SAND.sphere_mass(R);
    let work = ratio * m * G / (2.0 * PI * 0.5 * R);
    let s = settings(work);
    let y0 = -(D - 1e-8);
    let g = [grain(0.0, 0.0, true), grain(0.0, y0, false)];
    let mut w = World::new(
        MindlinDeresiewicz,
        open(G),
        s,
        Particles::from_grains(&g, s.material.density),
    );
    let steps = (0.1 / s.dt) as u64;
    w.advance(steps);
    let p = &w.particles;
    let overlap = D - (p.y[0] - p.y[1]).hypot(p.x[0] - p.x[1]);
    (overlap, p.vy[1].hypot(p.vx[1]), y0 - p.y[1])
}

#[test]
fn a_grain_hangs_under_a_fixed_one_iff_the_pull_off_exceeds_its_weight() {
    let mg = Material::PAPER_SAND.sphere_mass(R) * G;
    let s = settings(0.0);
    let k = 4.0 / 3.0 * e_star(&s.material) * (0.5 * R).sqrt();
    for ratio in [1.5, 3.0] {
        let (overlap, v, _) = hang(ratio);
        // F_Hertz(α) = F_c − m g
        let want = ((ratio - 1.0) * mg / k).powf(2.0 / 3.0);
        let err = (overlap - want) / want;
        println!("F_c = {ratio} m g: hangs at α = {overlap:.4e} m, closed form {want:.4e} ({:+.3} %), v = {v:.1e} m/s", 100.0 * err);
        assert!(
            err.abs() < 0.01,
            "F_c = {ratio} m g: α {overlap} against {want}"
        );
        assert!(v < 1e-4, "F_c = {ratio} m g: still moving at {v} m/s");
    }
    for ratio in [0.5, 0.9] {
        let (overlap, _, fall) = hang(ratio);
        // free fall from the moment it lets go (within the first few µs)
        let want = 0.5 * G * 0.1 * 0.1;
        println!("F_c = {ratio} m g: fell {fall:.4e} m, free fall {want:.4e} m");
        assert!(overlap < 0.0, "F_c = {ratio} m g: still touching");
        assert!(
            (fall - want).abs() < 0.01 * want,
            "F_c = {ratio} m g: fell {fall} m"
        );
    }
}

/// A pair sheared at a small overlap, where it is in tension, slides at
/// |F_t| = μ (F_n + 2 F_c) = μ (F_Hertz + F_c), the load LAMMPS's `dmt` caps with.
#[test]
fn the_coulomb_limit_takes_the_load_f_n_plus_two_f_c() {
    let work = 0.05;
    let s = settings(work);
    let fc = 2.0 * PI * work * 0.5 * R;
    let overlap = 2e-7;
    let g = [grain(0.0, 0.0, true), grain(0.0, D - overlap, false)];
    let mut p = Particles::from_grains(&g, s.material.density);
    // slide j along x fast enough to reach the limit in one step
    p.vx[1] = 1.0;
    let mut w = World::new(MindlinDeresiewicz, open(0.0), s, p);
    w.compute_forces(1e-4);
    let f = w.pairs.force[0];
    assert!(f.sliding, "{f:?}");
    let want = 0.5 * (f.fn_ + 2.0 * fc);
    assert!(
        (f.ft.abs() - want).abs() < 1e-12 * want,
        "{} against {want}",
        f.ft
    );
    assert!(
        f.fn_ < 0.0,
        "at this overlap the pair is in tension: {}",
        f.fn_
    );
}
