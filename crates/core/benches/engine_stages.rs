//! The stages of one step on a dense pile: neighbour rebuild, contact forces
//! (per law), integration. Throughput in grain-steps per second.
//!
//! The pile is built geometrically (no settling, so the bench starts at once):
//! a triangular lattice of 12000 grains of the paper's sand, 100 columns, with
//! neighbours overlapping by 1e-4 d and positions jittered by 1e-5 d (seeded),
//! resting on a flat floor — about three contacts per grain, like a settled pile.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::contact::tangential::LinearStiffness;
use forcechain_core::{
    Domain, Floor, GrainInit, LinearCoulomb, Material, MindlinDeresiewicz, MindlinNoSlip,
    Particles, Settings, TangentialLaw, World,
};
use rand::{Rng, SeedableRng};

const COLS: usize = 100;
const ROWS: usize = 120;

fn pile<L: TangentialLaw>(law: L) -> World<L> {
    let d = 2.5e-3;
    let s = d * (1.0 - 1e-4);
    let width = COLS as f64 * s;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut g = Vec::with_capacity(COLS * ROWS);
    for row in 0..ROWS {
        for col in 0..COLS {
            let x =
                (col as f64 + 0.5 * (row % 2) as f64) * s + 1e-5 * d * rng.random_range(-1.0..1.0);
            g.push(GrainInit {
                x: x.rem_euclid(width),
                y: 0.5 * d * (1.0 - 1e-4) + row as f64 * s * 3f64.sqrt() / 2.0,
                vx: 0.0,
                vy: 0.0,
                omega: 0.0,
                radius: 0.5 * d,
                fixed: false,
            });
        }
    }
    let m = Material::PAPER_SAND;
    let dt = 0.2 * forcechain_core::timestep::rayleigh_time(0.5 * d, &m);
    World::new(
        law,
        Domain {
            width: Some(width),
            floor: Floor::Flat(m),
            gravity: 9.8,
            height: None,
            motion: Default::default(),
        },
        Settings {
            dt,
            skin: 0.1 * d,
            damping: NormalDamping::from_restitution(0.5),
            tangential_damping: 0.0,
            material: m,
            rolling: None,
            cohesion: None,
        },
        Particles::from_grains(&g, m.density),
    )
}

fn stages(c: &mut Criterion) {
    let n = (COLS * ROWS) as u64;
    let mut grp = c.benchmark_group("stage");
    grp.throughput(Throughput::Elements(n));
    grp.sample_size(20);
    let mut w = pile(MindlinDeresiewicz);
    grp.bench_function("neighbour_rebuild", |b| b.iter(|| w.rebuild()));
    let dt = w.settings.dt;
    grp.bench_function("integration_kick_drift_kick", |b| {
        b.iter(|| {
            w.kick(0.5 * dt);
            w.drift(dt);
            w.kick(0.5 * dt);
        })
    });
    grp.bench_function("forces/mindlin-deresiewicz", |b| {
        b.iter(|| w.compute_forces(dt))
    });
    let mut w = pile(MindlinNoSlip);
    grp.bench_function("forces/mindlin-no-slip", |b| {
        b.iter(|| w.compute_forces(dt))
    });
    let mut w = pile(LinearCoulomb {
        stiffness: LinearStiffness::HertzAtOverlap(2.5e-6),
    });
    grp.bench_function("forces/linear-coulomb", |b| b.iter(|| w.compute_forces(dt)));
    let mut w = pile(MindlinDeresiewicz);
    grp.bench_function("full_step/mindlin-deresiewicz", |b| b.iter(|| w.step()));
    grp.finish();
    // a run of steps as `forcechain run` takes them between two stop-rule checks
    let mut grp = c.benchmark_group("advance");
    grp.throughput(Throughput::Elements(100 * n));
    grp.sample_size(10);
    grp.bench_function("100_steps/mindlin-deresiewicz", |b| {
        b.iter(|| w.advance(100))
    });
    grp.finish();
    println!(
        "contacts in the bench pile: {}",
        pile(MindlinDeresiewicz).diagnostics().contacts
    );
}

criterion_group!(benches, stages);
criterion_main!(benches);
