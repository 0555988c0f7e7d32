//! `mindlin-deresiewicz-exact` in the engine: every bit of a run (grains, forces,
//! histories) on 1, 2 and 3 threads and for any split into `advance` calls, on a
//! pile with a shuffled grain order (contributions deferred across ranges and
//! floor contacts), as world/thread_tests.rs does for Thornton's law.

use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::{
    deposit, Domain, Floor, Material, MindlinDeresiewiczExact, Particles, Settings, World,
};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};

const D: f64 = 2.5e-3;

fn world() -> World<MindlinDeresiewiczExact> {
    let width = 30.0 * D;
    let mut g = deposit::lattice(900, 0.82 * D, width, -0.01 * D, 0.01, 3);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for x in &mut g {
        x.radius = 0.5 * D;
        x.vx = 0.3 * rng.random_range(-1.0..1.0);
        x.vy = 0.3 * rng.random_range(-1.0..1.0) - 0.2;
        x.omega = 0.3 / x.radius * rng.random_range(-1.0..1.0);
    }
    g.shuffle(&mut rng);
    let m = Material {
        friction: 0.5,
        ..Material::PAPER_SAND
    };
    let settings = Settings {
        dt: 0.2 * forcechain_core::timestep::rayleigh_time(0.5 * D, &m),
        skin: 0.1 * D,
        damping: NormalDamping::from_restitution(0.5),
        tangential_damping: 0.0,
        material: m,
        rolling: None,
        cohesion: None,
    };
    let domain = Domain {
        width: Some(width),
        floor: Floor::Flat(m),
        gravity: 9.81,
        height: None,
        motion: Default::default(),
    };
    World::new(
        MindlinDeresiewiczExact,
        domain,
        settings,
        Particles::from_grains(&g, 2650.0),
    )
}

fn bits(w: &World<MindlinDeresiewiczExact>) -> Vec<u64> {
    let p = &w.particles;
    let mut out: Vec<u64> = [&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque]
        .iter()
        .flat_map(|c| c.iter().map(|v| v.to_bits()))
        .collect();
    for h in w.pairs.history.iter().chain(&w.walls.history) {
        out.extend(h.x.iter().chain(&h.u).map(|v| v.to_bits()));
        out.extend([h.edge.to_bits(), h.force.to_bits(), u64::from(h.len)]);
    }
    out
}

fn in_pool<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(f)
}

#[test]
fn exact_law_same_bits_on_any_thread_count_and_split() {
    const STEPS: u64 = 500;
    let reference = in_pool(1, || {
        let mut w = world();
        for _ in 0..STEPS {
            w.step();
        }
        w
    });
    let stuck = reference.pairs.history.iter().filter(|h| h.len > 1).count();
    assert!(stuck > 100, "contacts must carry a field: {stuck}");
    let want = bits(&reference);
    for (threads, splits) in [
        (2, vec![STEPS]),
        (3, vec![1, 200, 299]),
        (2, vec![250, 250]),
    ] {
        let got = in_pool(threads, || {
            let mut w = world();
            for &k in &splits {
                w.advance(k);
            }
            bits(&w)
        });
        assert!(
            got == want,
            "{threads} threads, steps {splits:?}: differs from 1 thread"
        );
    }
}
