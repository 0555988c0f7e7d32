//! Rolling resistance (`contact.rolling = "epsd"`, `forcechain_core::contact::rolling`)
//! against rigid-body closed forms for a sphere (I = (2/5) m R²) with μ_r < μ, so that it
//! rolls without slipping and the full rolling moment μ_r R F_n = μ_r R m g cos θ acts:
//!
//! * on a level floor, rolling at v₀, it decelerates at (5/7) μ_r g and stops after
//!   v₀² / (2 (5/7) μ_r g);
//! * on an incline of angle θ it stays at rest iff tan θ ≤ μ_r, and otherwise
//!   accelerates at g (sin θ − μ_r cos θ) / (7/5).
//!
//! Tolerance 2 % (the issue's), the measured errors are printed.

use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::contact::rolling::Rolling;
use forcechain_core::walls::{Wall, WallMotion};
use forcechain_core::{
    Domain, Floor, GrainInit, Material, MindlinDeresiewicz, Particles, Settings, World,
};

const D: f64 = 2.5e-3;
const G: f64 = 9.8;

fn settings(mu: f64, mu_r: f64) -> Settings {
    let m = Material {
        friction: mu,
        rolling_friction: mu_r,
        ..Material::PAPER_SAND
    };
    Settings {
        dt: 0.2 * forcechain_core::timestep::rayleigh_time(0.5 * D, &m),
        skin: 0.1 * D,
        damping: NormalDamping::from_restitution(0.5),
        tangential_damping: 0.0,
        material: m,
        rolling: Some(Rolling::Epsd { damping_ratio: 0.3 }),
        cohesion: None,
    }
}

/// The static Hertz overlap of a sphere of radius r pressed by force f on a wall of its
/// own material: f = (4/3) E* √r α^{3/2}, 1/E* = 2(1 − ν²)/E.
fn overlap(m: &Material, r: f64, f: f64) -> f64 {
    let e_star = m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio.powi(2)));
    (f / (4.0 / 3.0 * e_star * r.sqrt())).powf(2.0 / 3.0)
}

fn sphere(x: f64, y: f64, vx: f64, vy: f64, omega: f64) -> GrainInit {
    GrainInit {
        x,
        y,
        vx,
        vy,
        omega,
        radius: 0.5 * D,
        fixed: false,
    }
}

#[test]
fn a_rolling_sphere_stops_after_v0_squared_over_two_five_sevenths_mu_r_g() {
    for (mu_r, v0) in [(0.05, 0.02), (0.1, 0.05), (0.2, 0.05)] {
        let s = settings(0.5, mu_r);
        let r = 0.5 * D;
        let m = s.material.sphere_mass(r);
        let y0 = r - overlap(&s.material, r, m * G);
        // rolling to +x without slip: ω = −v/R
        let p = Particles::from_grains(&[sphere(0.0, y0, v0, 0.0, -v0 / r)], s.material.density);
        let dom = Domain {
            width: None,
            floor: Floor::Flat(s.material),
            gravity: G,
            height: None,
            motion: Default::default(),
        };
        let mut w = World::new(MindlinDeresiewicz, dom, s, p);
        let want = v0 * v0 / (2.0 * 5.0 / 7.0 * mu_r * G);
        let limit = (4.0 * want / v0 / s.dt) as u64;
        let mut steps = 0;
        while w.particles.vx[0] > 0.0 && steps < limit {
            w.advance(10);
            steps += 10;
        }
        assert!(
            steps < limit,
            "μ_r {mu_r}: still rolling after {steps} steps"
        );
        let got = w.particles.x[0];
        let err = (got - want) / want;
        println!(
            "μ_r {mu_r} v₀ {v0}: stopped after {got:.6e} m, closed form {want:.6e} m ({:+.3} %)",
            100.0 * err
        );
        assert!(err.abs() < 0.02, "μ_r {mu_r}: {got} m against {want} m");
    }
}

/// A sphere released at rest on an incline of angle θ (a wall through the origin with
/// normal (−sin θ, cos θ), no floor), run for `steps`: its velocity along the slope
/// (down positive) at `steps / 2` and at `steps`, and the time between.
fn incline(theta: f64, mu: f64, mu_r: f64, steps: u64) -> (f64, f64, f64) {
    let s = settings(mu, mu_r);
    let (sn, cs) = theta.sin_cos();
    let n = [-sn, cs];
    let r = 0.5 * D;
    let m = s.material.sphere_mass(r);
    let a0 = overlap(&s.material, r, m * G * cs);
    let c = [n[0] * (r - a0), n[1] * (r - a0)];
    let p = Particles::from_grains(&[sphere(c[0], c[1], 0.0, 0.0, 0.0)], s.material.density);
    let dom = Domain {
        width: None,
        floor: Floor::None,
        gravity: G,
        height: None,
        motion: Default::default(),
    };
    let wall = Wall {
        point: [0.0, 0.0],
        normal: n,
        end: None,
        material: s.material,
        motion: WallMotion::Fixed,
    };
    let mut w = World::with_walls(MindlinDeresiewicz, dom, s, p, vec![wall]);
    // down the slope: (−cos θ, −sin θ)
    let down = |w: &World<MindlinDeresiewicz>| -(w.particles.vx[0] * cs + w.particles.vy[0] * sn);
    w.advance(steps / 2);
    let v1 = down(&w);
    w.advance(steps - steps / 2);
    (v1, down(&w), (steps - steps / 2) as f64 * s.dt)
}

#[test]
fn a_sphere_on_an_incline_rests_iff_tan_theta_is_at_most_mu_r() {
    let mu_r: f64 = 0.2;
    // at rest below the angle: the rolling spring holds it (a creep of the spring's
    // deflection only, M / k_r)
    let (_, v, _) = incline((0.9 * mu_r).atan(), 0.5, mu_r, 20_000);
    println!("tan θ = 0.9 μ_r: v = {v:.3e} m/s");
    assert!(v.abs() < 1e-4, "it should rest: v = {v} m/s");
    // above the angle: it accelerates at g (sin θ − μ_r cos θ) / (7/5)
    for tan in [1.5 * mu_r, 2.0 * mu_r] {
        let theta = f64::atan(tan);
        let (v1, v2, t) = incline(theta, 0.5, mu_r, 20_000);
        let got = (v2 - v1) / t;
        let want = G * (theta.sin() - mu_r * theta.cos()) / 1.4;
        let err = (got - want) / want;
        println!(
            "tan θ = {tan}: a = {got:.5} m/s², closed form {want:.5} ({:+.3} %)",
            100.0 * err
        );
        assert!(err.abs() < 0.02, "tan θ {tan}: a {got} against {want}");
    }
    // without rolling resistance it rolls at (5/7) g sin θ at any angle
    let theta = f64::atan(0.5 * mu_r);
    let (v1, v2, t) = incline(theta, 0.5, 0.0, 20_000);
    let got = (v2 - v1) / t;
    let want = G * theta.sin() / 1.4;
    assert!(
        (got - want).abs() < 0.02 * want,
        "μ_r = 0: a {got} against {want}"
    );
}

/// A frictionless grain (μ = 0: no tangential force) resting on a fixed one and spinning
/// at ω₀: the only torque is the pair's rolling moment, −μ_r R* m g once it saturates
/// (R* = R/2), so ω falls at μ_r (R/2) m g / I = 1.25 μ_r g / R (within 2 %) and the fixed
/// grain takes the opposite moment.
#[test]
fn a_spinning_grain_on_a_fixed_one_slows_at_mu_r_r_star_m_g_over_i() {
    let mu_r = 0.1;
    let s = settings(0.0, mu_r);
    let r = 0.5 * D;
    let m = s.material.sphere_mass(r);
    // two grains of the same material: 1/E* = 2(1 − ν²)/E, R* = R/2
    let e_pair = s.material.youngs_modulus / (2.0 * (1.0 - s.material.poisson_ratio.powi(2)));
    let a0 = (m * G / (4.0 / 3.0 * e_pair * (0.5 * r).sqrt())).powf(2.0 / 3.0);
    let fixed = GrainInit {
        fixed: true,
        ..sphere(0.0, 0.0, 0.0, 0.0, 0.0)
    };
    let omega0 = 10.0;
    let top = sphere(0.0, D - a0, 0.0, 0.0, omega0);
    let p = Particles::from_grains(&[fixed, top], s.material.density);
    let dom = Domain {
        width: None,
        floor: Floor::None,
        gravity: G,
        height: None,
        motion: Default::default(),
    };
    let mut w = World::new(MindlinDeresiewicz, dom, s, p);
    let (t1, t2) = (2e-3, 6e-3);
    w.advance((t1 / s.dt) as u64);
    let w1 = w.particles.omega[1];
    let torque_fixed = w.particles.torque[0];
    let torque_top = w.particles.torque[1];
    w.advance(((t2 - t1) / s.dt) as u64);
    let got = (w1 - w.particles.omega[1]) / (((t2 - t1) / s.dt) as u64 as f64 * s.dt);
    let want = 1.25 * mu_r * G / r;
    let err = (got - want) / want;
    println!(
        "dω/dt = {got:.2} rad/s², closed form {want:.2} ({:+.3} %)",
        100.0 * err
    );
    assert!(err.abs() < 0.02, "{got} against {want}");
    assert!(w.particles.omega[1] > 0.0 && w.particles.omega[1] < w1);
    assert_eq!(
        torque_fixed, -torque_top,
        "the moments are equal and opposite"
    );
}
