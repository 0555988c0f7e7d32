//! Neighbour search against the brute-force oracle, and conservation laws of the
//! time stepper (issue 3, tests 1 and 2).

use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::neighbor::{brute_force_pairs, CellGrid};
use forcechain_core::{
    deposit, Domain, Floor, GrainInit, Material, MindlinDeresiewicz, MindlinNoSlip, Particles,
    Settings, World,
};
use proptest::prelude::*;

fn gas(n: usize, d: f64, width: f64, seed: u64, speed: f64) -> Vec<GrainInit> {
    use rand::{Rng, SeedableRng};
    let mut g = deposit::lattice(n, d, width, 0.0, 0.1, seed);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5eed);
    for x in &mut g {
        x.vx = speed * rng.random_range(-1.0..1.0);
        x.vy = speed * rng.random_range(-1.0..1.0);
        x.omega = speed / x.radius * rng.random_range(-1.0..1.0);
    }
    g
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Random positions in a periodic box, radii varied: the cell grid finds
    /// exactly the pairs the O(n²) oracle finds, seam-crossing pairs included.
    #[test]
    fn cell_grid_equals_brute_force(
        pts in prop::collection::vec((0.0f64..1.0, 0.0f64..1.0, 0.5f64..1.0), 2..200),
        width in 0.02f64..0.2,
        skin in 0.0f64..0.002,
        periodic in any::<bool>(),
    ) {
        let d = 0.004;
        let height = 0.05;
        let grains: Vec<GrainInit> = pts.iter().map(|&(u, v, r)| GrainInit {
            x: u * width, y: v * height, vx: 0.0, vy: 0.0, omega: 0.0, radius: 0.5 * d * r, fixed: false,
        }).collect();
        let p = Particles::from_grains(&grains, 2650.0);
        let dom = Domain { width: periodic.then_some(width), floor: Floor::None, gravity: 0.0, height: None, motion: Default::default() };
        let mut grid = CellGrid::default();
        let mut got = Vec::new();
        grid.pairs(&dom, &p, skin, &mut got);
        let want = brute_force_pairs(&dom, &p, skin);
        prop_assert_eq!(&got, &want);
    }
}

#[test]
fn seam_pairs_are_found() {
    // two grains touching through the periodic seam only
    let g = |x: f64| GrainInit {
        x,
        y: 0.01,
        vx: 0.0,
        vy: 0.0,
        omega: 0.0,
        radius: 0.001,
        fixed: false,
    };
    let p = Particles::from_grains(&[g(0.0005), g(0.0995), g(0.05)], 2650.0);
    let dom = Domain {
        width: Some(0.1),
        floor: Floor::None,
        gravity: 0.0,
        height: None,
        motion: Default::default(),
    };
    let mut out = Vec::new();
    CellGrid::default().pairs(&dom, &p, 0.0, &mut out);
    assert_eq!(out, vec![(0, 1)]);
}

fn settings(damping: NormalDamping, mu: f64, dt_frac: f64, d: f64) -> Settings {
    let m = Material {
        friction: mu,
        ..Material::PAPER_SAND
    };
    let dt = dt_frac * forcechain_core::timestep::rayleigh_time(0.5 * d, &m);
    Settings {
        dt,
        skin: 0.1 * d,
        damping,
        tangential_damping: 0.0,
        material: m,
        rolling: None,
        cohesion: None,
    }
}

#[test]
fn linear_momentum_is_conserved_in_a_dense_gas() {
    // Issue 3, test 2: no gravity, no floor; friction and damping on; 1e-12 relative.
    let d = 2.5e-3;
    let width = 40.0 * d;
    let grains = gas(600, d, width, 7, 1.0);
    let dom = Domain {
        width: Some(width),
        floor: Floor::None,
        gravity: 0.0,
        height: None,
        motion: Default::default(),
    };
    let p = Particles::from_grains(&grains, 2650.0);
    let s = settings(NormalDamping::from_restitution(0.5), 0.5, 0.2, d);
    let mut w = World::new(MindlinDeresiewicz, dom, s, p);
    let momentum = |w: &World<MindlinDeresiewicz>| {
        let p = &w.particles;
        let (mut px, mut py, mut scale) = (0.0, 0.0, 0.0);
        for i in 0..p.len() {
            px += p.mass[i] * p.vx[i];
            py += p.mass[i] * p.vy[i];
            scale += p.mass[i] * (p.vx[i].abs() + p.vy[i].abs());
        }
        (px, py, scale)
    };
    let (px0, py0, scale) = momentum(&w);
    let mut max_contacts = 0;
    for _ in 0..10_000 {
        w.step();
        max_contacts = max_contacts.max(w.pairs.active_count());
    }
    let (px, py, _) = momentum(&w);
    assert!(
        max_contacts > 50,
        "the gas must collide: {max_contacts} contacts"
    );
    assert!(
        (px - px0).abs() <= 1e-12 * scale,
        "Δpx {:e} (scale {scale:e})",
        px - px0
    );
    assert!((py - py0).abs() <= 1e-12 * scale, "Δpy {:e}", py - py0);
}

#[test]
fn energy_is_conserved_without_damping_or_friction() {
    // Issue 3, test 2: no damping, μ = 0: |ΔE|/E < 1e-4 over 1e4 steps.
    let d = 2.5e-3;
    let width = 40.0 * d;
    let grains = gas(600, d, width, 11, 1.0);
    let dom = Domain {
        width: Some(width),
        floor: Floor::None,
        gravity: 0.0,
        height: None,
        motion: Default::default(),
    };
    let p = Particles::from_grains(&grains, 2650.0);
    // Δt = 0.05 T_R: ~60 steps per collision at 1 m/s (at 0.2 T_R the bounded
    // Verlet fluctuation during collisions alone reaches 3e-4)
    let s = settings(NormalDamping::None, 0.0, 0.05, d);
    let mut w = World::new(MindlinNoSlip, dom, s, p);
    let energy =
        |w: &World<MindlinNoSlip>| w.particles.kinetic_energy() + w.normal_elastic_energy();
    let e0 = energy(&w);
    let mut worst: f64 = 0.0;
    let mut collisions = 0;
    for _ in 0..10_000 {
        w.step();
        worst = worst.max((energy(&w) - e0).abs() / e0);
        collisions += w.pairs.active_count();
    }
    assert!(collisions > 10_000, "the gas must collide");
    assert!(worst < 1e-4, "energy drift {worst:e}");
}
