//! The parallel force loop against the serial one: same bits on any thread count
//! and for any split of a run into `advance` calls, on piles whose grain order
//! makes the block plan defer many contributions, floor contacts included.

use super::*;
use crate::contact::damping::NormalDamping;
use crate::deposit;
use crate::pair_kernel::FORCE_CHUNK;
use crate::{GrainInit, Material, MindlinDeresiewicz};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};

const D: f64 = 2.5e-3;

/// 900 grains packed close above a flat floor with random velocities; `shuffle` scrambles the
/// grain order (so that the pairs of a grain spread over every range).
fn world(shuffle: bool) -> World<MindlinDeresiewicz> {
    world_with(shuffle, None)
}

/// [`world`] with rolling resistance (μ_r = 0.1) and DMT cohesion at every contact.
fn rolling_world(shuffle: bool) -> World<MindlinDeresiewicz> {
    let mut w = world_with(shuffle, None);
    w.settings.rolling = Some(crate::contact::rolling::Rolling::Epsd { damping_ratio: 0.3 });
    w.settings.cohesion = Some(crate::contact::cohesion::Cohesion::Dmt { work: 0.02 });
    w.settings.material.rolling_friction = 0.1;
    w.grain_pair = crate::material::Mixed::of(&w.settings.material, &w.settings.material, 0.5);
    if let Floor::Flat(m) = &mut w.domain.floor {
        m.rolling_friction = 0.2;
        w.wall_pair = Some(crate::material::Mixed::of(
            &w.settings.material,
            m,
            m.friction,
        ));
    }
    w.compute_forces(0.0);
    w
}

/// [`world`], plus one grain of radius `extra` far above the pile (touching nothing).
fn world_with(shuffle: bool, extra: Option<f64>) -> World<MindlinDeresiewicz> {
    let width = 30.0 * D;
    // a lattice 2.5 % wider than a grain, the lowest row just above the floor
    let mut g: Vec<GrainInit> = deposit::lattice(900, 0.82 * D, width, -0.01 * D, 0.01, 3);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(9);
    for x in &mut g {
        x.radius = 0.5 * D;
        x.vx = 0.3 * rng.random_range(-1.0..1.0);
        x.vy = 0.3 * rng.random_range(-1.0..1.0) - 0.2;
        x.omega = 0.3 / x.radius * rng.random_range(-1.0..1.0);
    }
    if shuffle {
        g.shuffle(&mut rng);
    }
    if let Some(radius) = extra {
        g.push(GrainInit {
            x: 0.5 * width,
            y: 20.0 * width,
            radius,
            ..g[0]
        });
    }
    let m = Material {
        friction: 0.5,
        ..Material::PAPER_SAND
    };
    let settings = Settings {
        dt: 0.2 * crate::timestep::rayleigh_time(0.5 * D, &m),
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
        MindlinDeresiewicz,
        domain,
        settings,
        Particles::from_grains(&g, 2650.0),
    )
}

fn in_pool<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
        .install(f)
}

/// Every bit of the grain state, forces and contact table.
fn bits(w: &World<MindlinDeresiewicz>) -> Vec<u64> {
    let p = &w.particles;
    let mut out: Vec<u64> = [&p.x, &p.y, &p.vx, &p.vy, &p.omega, &p.fx, &p.fy, &p.torque]
        .iter()
        .flat_map(|c| c.iter().map(|v| v.to_bits()))
        .collect();
    for f in w.pairs.force.iter().chain(&w.walls.force) {
        out.extend([f.fn_, f.ft, f.overlap].map(f64::to_bits));
    }
    for h in w.pairs.rolling.iter().chain(&w.walls.rolling) {
        out.extend([h.spring, h.moment].map(f64::to_bits));
    }
    for h in w.pairs.history.iter().chain(&w.walls.history) {
        // Debug prints each f64 so that it reads back to the same bits
        out.extend(format!("{h:?}").bytes().map(u64::from));
    }
    out.extend(w.contact_counts().iter().map(|&c| u64::from(c)));
    out
}

fn check(shuffle: bool) {
    check_with(shuffle, world)
}

fn check_with(shuffle: bool, world: fn(bool) -> World<MindlinDeresiewicz>) {
    const STEPS: u64 = 600;
    let reference = in_pool(1, || {
        let mut w = world(shuffle);
        for _ in 0..STEPS {
            w.step();
        }
        w
    });
    assert!(
        reference.pairs.active_count() > 200,
        "the grains must collide: {} contacts",
        reference.pairs.active_count()
    );
    let floor = reference.walls.force.iter().filter(|f| f.active()).count();
    assert!(floor > 10, "grains must rest on the floor: {floor}");
    assert!(
        reference.pairs.keys.len() >= 3 * FORCE_CHUNK,
        "three ranges need three chunks"
    );
    let want = bits(&reference);
    for (threads, splits) in [
        (2, vec![STEPS]),
        (3, vec![1, 250, 349]),
        (2, vec![STEPS / 2; 2]),
    ] {
        let (got, late_on_floor, outliers) = in_pool(threads, || {
            let mut w = world(shuffle);
            for &k in &splits {
                w.advance(k);
            }
            let late_on_floor = w
                .plan
                .late
                .iter()
                .filter(|&&g| {
                    w.walls
                        .force
                        .get(w.floor_slot[g as usize] as usize)
                        .is_some_and(|f| f.active())
                })
                .count();
            let outliers: usize = w.plan.outliers.iter().map(Vec::len).sum();
            (bits(&w), late_on_floor, outliers)
        });
        assert!(
            got == want,
            "{threads} threads, steps {splits:?}: state differs from 1 thread"
        );
        if shuffle {
            assert!(
                late_on_floor > 0,
                "the shuffled pile must have late grains on the floor"
            );
            assert!(outliers > 0, "the shuffled pile must have outliers");
        }
    }
}

#[test]
fn same_bits_on_any_thread_count() {
    check(false);
}

#[test]
fn same_bits_when_every_grain_is_spread_over_the_ranges() {
    check(true);
}

/// Rolling moments (advanced in the force pass's chunks, added per grain after it) and
/// cohesion: the same bits on any thread count and split, the pile spread over the ranges.
#[test]
fn rolling_and_cohesion_have_the_same_bits_on_any_thread_count() {
    check_with(true, rolling_world);
    let w = in_pool(2, || {
        let mut w = rolling_world(true);
        w.advance(600);
        w
    });
    let carried = w.pairs.rolling.iter().filter(|h| h.moment != 0.0).count();
    assert!(carried > 200, "only {carried} pairs carry a rolling moment");
    assert!(
        w.pairs.force.iter().any(|f| f.active() && f.fn_ < 0.0),
        "no pair in tension"
    );
}

/// Equal grains take the kernel's constant-R, constant-1/m path; one grain of another
/// radius, far from the rest, sends the same pile down the gathering path. Every
/// other grain must come out with the same bits.
#[test]
fn equal_grains_path_gives_the_bits_of_the_gathering_path() {
    const STEPS: u64 = 400;
    let run = |extra: Option<f64>| {
        in_pool(1, || {
            let mut w = world_with(false, extra);
            w.advance(STEPS);
            w
        })
    };
    let (equal, mixed) = (run(None), run(Some(0.3 * D)));
    let p = &equal.particles;
    assert!(Uniform::of(&p.radius, &p.inv_mass).is_some());
    let q = &mixed.particles;
    assert!(Uniform::of(&q.radius, &q.inv_mass).is_none());
    assert!(equal.pairs.active_count() > 200, "the grains must collide");
    let n = p.len();
    assert_eq!(q.len(), n + 1);
    for (name, a, b) in [
        ("x", &p.x, &q.x),
        ("y", &p.y, &q.y),
        ("vx", &p.vx, &q.vx),
        ("omega", &p.omega, &q.omega),
        ("fx", &p.fx, &q.fx),
        ("torque", &p.torque, &q.torque),
    ] {
        let differ = (0..n).filter(|&i| a[i].to_bits() != b[i].to_bits()).count();
        assert_eq!(differ, 0, "{name}: {differ} grains differ");
    }
    assert_eq!(equal.pairs.keys, mixed.pairs.keys);
    assert_eq!(equal.pairs.history, mixed.pairs.history);
}

/// Local damping on, and grains inserted between advances (forcing a rebuild):
/// the same bits on 1, 2 and 3 threads and for any split of the run around the
/// insertion, and the damping changes the run (so it is applied).
#[test]
fn damped_run_with_insertion_same_bits_on_any_thread_count() {
    const STEPS: u64 = 600;
    const AT: u64 = 300;
    let drop = |w: &World<MindlinDeresiewicz>| {
        let width = w.domain.width.unwrap();
        (0..5)
            .map(|k| GrainInit {
                x: (k as f64 + 0.5) * width / 5.0,
                y: 40.0 * D,
                vx: 0.0,
                vy: -0.1,
                omega: 0.0,
                radius: 0.5 * D,
                fixed: false,
            })
            .collect::<Vec<_>>()
    };
    let run = |threads: usize, splits: &[u64], gamma: Option<f64>| {
        in_pool(threads, || {
            let mut w = world(false);
            w.local_damping = gamma.map(|gamma| LocalDamping { gamma });
            let mut done = 0;
            for &k in splits {
                if done == AT {
                    let g = drop(&w);
                    w.insert(&g);
                }
                w.advance(k);
                done += k;
            }
            assert_eq!(done, STEPS);
            w
        })
    };
    let singles: Vec<u64> = vec![1; STEPS as usize];
    let reference = run(1, &singles, Some(0.6));
    assert_eq!(reference.particles.len(), 905);
    let active = reference.pairs.active_count();
    assert!(active > 50, "the grains must collide: {active} contacts");
    let want = bits(&reference);
    for (threads, splits) in [
        (2, vec![AT, AT]),
        (3, vec![1, 299, 100, 200]),
        (1, vec![AT, AT]),
    ] {
        let got = bits(&run(threads, &splits, Some(0.6)));
        assert!(
            got == want,
            "{threads} threads, steps {splits:?}: state differs"
        );
    }
    let undamped = bits(&run(1, &[AT, AT], None));
    assert!(undamped != want, "local damping must change the run");
}

/// The AVX-512 pair kernel reads the grains' packed (x, y, v_x, v_y) copy that
/// the kick–drift pass writes. Moved and re-aimed grains between advances (the
/// public `particles`, as a protocol or a user changes them) must be seen by the
/// next force pass: its normal forces equal a fresh world's built from the same
/// grains (the normal force depends on the positions and velocities only), and
/// differ from those before the change.
#[test]
fn grains_changed_between_advances_are_seen_by_the_next_force_pass() {
    let mut w = world(false);
    w.advance(20);
    let normal = |w: &World<MindlinDeresiewicz>| -> Vec<(u32, u32, u64)> {
        w.pairs
            .keys
            .iter()
            .zip(&w.pairs.force)
            .filter(|(_, f)| f.active())
            .map(|(&(i, j), f)| (i, j, f.fn_.to_bits()))
            .collect()
    };
    let before = normal(&w);
    // every grain a little lower and faster: every overlap and v_n changes
    for i in 0..w.particles.len() {
        w.particles.y[i] -= 1e-4 * D;
        w.particles.vy[i] -= 0.05;
    }
    w.compute_forces(w.settings.dt);
    let changed = normal(&w);
    let fresh = World::new(
        MindlinDeresiewicz,
        w.domain,
        w.settings,
        w.particles.clone(),
    );
    assert_ne!(changed, before, "the change moved no normal force");
    let fresh_normal = normal(&fresh);
    assert!(!changed.is_empty());
    assert_eq!(
        changed, fresh_normal,
        "the force pass after the change used stale grain state"
    );
}
