//! Hertz head-on impact and Tsuji restitution against closed forms (docs/model.md §3, §7).

use crate::common;

use common::head_on;
use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::{Body, Material, PairParams};

/// Relative tolerance of issue 2, test 1.
const TOL_IMPACT: f64 = 0.005;

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn glass_impact_matches_physics_md_example() {
    // docs/model.md §7: glass, E = 48 GPa, ν = 0.2, ρ = 2800, R = 10 mm, ±10 m/s.
    let glass = Material {
        density: 2800.0,
        youngs_modulus: 48e9,
        poisson_ratio: 0.2,
        friction: 0.0,
        rolling_friction: 0.0,
    };
    let s = Body::sphere(0.01, glass);
    let p = PairParams::mix(&s, &s, 0.0);
    let r = head_on(&p, s.mass, 20.0, NormalDamping::None, 20_000.0);
    assert!(
        rel(r.alpha_max, 274.11e-6) < TOL_IMPACT,
        "alpha_max {:e}",
        r.alpha_max
    );
    assert!(
        rel(r.force_max, 10.697e3) < TOL_IMPACT,
        "F_max {}",
        r.force_max
    );
    assert!(
        rel(r.contact_time, 40.34e-6) < TOL_IMPACT,
        "t_c {:e}",
        r.contact_time
    );
    // elastic: the spheres leave with the speed they came in
    assert!((r.restitution - 1.0).abs() < 1e-4, "e {}", r.restitution);
}

#[test]
fn sand_impact_matches_closed_forms() {
    // The paper's sand, R = 1.25 mm, relative speed 1 m/s.
    let m = Material::PAPER_SAND;
    let s = Body::sphere(1.25e-3, m);
    let p = PairParams::mix(&s, &s, m.friction);
    let v = 1.0;
    let alpha_max = (15.0 * p.m_star * v * v / (16.0 * p.e_star * p.r_star.sqrt())).powf(0.4);
    let f_max = p.hertz_k() * alpha_max.powf(1.5);
    let t_c = 2.94328 * alpha_max / v;
    // docs/model.md §5's other form of the contact time, ≈ 104 µs for this sand at 1 m/s
    let t_c5 = 2.8683 * (p.m_star * p.m_star / (p.r_star * p.e_star * p.e_star * v)).powf(0.2);
    assert!(
        rel(t_c, t_c5) < 1e-3 && (t_c - 104e-6).abs() < 1e-6,
        "{t_c:e} {t_c5:e}"
    );

    let r = head_on(&p, s.mass, v, NormalDamping::None, 20_000.0);
    assert!(
        rel(r.alpha_max, alpha_max) < TOL_IMPACT,
        "alpha_max {:e} vs {alpha_max:e}",
        r.alpha_max
    );
    assert!(
        rel(r.force_max, f_max) < TOL_IMPACT,
        "F_max {} vs {f_max}",
        r.force_max
    );
    assert!(
        rel(r.contact_time, t_c) < TOL_IMPACT,
        "t_c {:e} vs {t_c:e}",
        r.contact_time
    );
}

#[test]
fn tsuji_damping_gives_requested_restitution() {
    // Issue 2, test 2: measured e within 3 % of the requested e, at two speeds.
    let m = Material::PAPER_SAND;
    let s = Body::sphere(1.25e-3, m);
    let p = PairParams::mix(&s, &s, m.friction);
    for e in [0.3, 0.5, 0.7, 0.9] {
        for v in [0.1, 2.0] {
            let r = head_on(&p, s.mass, v, NormalDamping::from_restitution(e), 5_000.0);
            assert!(
                rel(r.restitution, e) < 0.03,
                "requested e = {e}, measured {} at v = {v}",
                r.restitution
            );
        }
    }
}

/// The resolution behind the run's warning (`MIN_STEPS_PER_COLLISION` = 10 in
/// forcechain-run): the paper's sand at e = 0.5 (the default), 1 m/s, with n steps
/// per contact time. Measured (velocity Verlet, contact starting on a step):
/// n = 8: e = 0.5244 (+4.9 %), 10: 0.5154 (+3.1 %), 12: 0.5091 (+1.8 %),
/// 15: 0.5079, 20: 0.5043, 30: 0.5022, 60: 0.5007; elastic impacts keep their
/// energy to 0.09 % at n = 10. So at 10 steps per collision the restitution is
/// within ~3 % of the requested one (the tolerance of the Tsuji test above), and the
/// error falls as the resolution grows.
#[test]
fn restitution_error_by_steps_per_collision() {
    let m = Material::PAPER_SAND;
    let s = Body::sphere(1.25e-3, m);
    let p = PairParams::mix(&s, &s, m.friction);
    let e_at =
        |n: f64| head_on(&p, s.mass, 1.0, NormalDamping::from_restitution(0.5), n).restitution;
    let err = |n: f64| rel(e_at(n), 0.5);
    // tolerances: 3.5 % at 10 steps, 2 % at 12, 0.5 % at 30, 0.2 % at 60
    for (n, tol) in [(10.0, 0.035), (12.0, 0.02), (30.0, 0.005), (60.0, 0.002)] {
        assert!(err(n) < tol, "n = {n}: e = {}", e_at(n));
    }
    // below the threshold the error is larger than at it
    assert!(err(8.0) > err(10.0), "{} {}", e_at(8.0), e_at(10.0));
    let elastic = head_on(&p, s.mass, 1.0, NormalDamping::None, 10.0).restitution;
    assert!(
        (elastic - 1.0).abs() < 0.002,
        "elastic e at n = 10: {elastic}"
    );
}
