//! One contact evaluation per law (Hertz normal + tangential update), in ns per contact.
//!
//! The contact is driven through a fixed, pre-computed cycle of overlaps and
//! tangential increments so that every branch of each law is exercised.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use forcechain_core::contact::tangential::LinearStiffness;
use forcechain_core::{
    hertz, LinearCoulomb, Material, MindlinDeresiewicz, MindlinDeresiewiczExact, MindlinNoSlip,
    PairParams, TangentialInput, TangentialLaw,
};
use std::hint::black_box;

const N: usize = 1024;

fn drive() -> (PairParams, Vec<(f64, f64)>) {
    let p = PairParams::identical_spheres(1.25e-3, Material::PAPER_SAND);
    let alpha0 = 1e-6;
    let path = (0..N)
        .map(|k| {
            let ph = k as f64 / N as f64 * std::f64::consts::TAU;
            (alpha0 * (1.0 + 0.3 * ph.sin()), 2e-8 * (3.0 * ph).cos())
        })
        .collect();
    (p, path)
}

fn bench_law<L: TangentialLaw>(c: &mut Criterion, law: L) {
    let (p, path) = drive();
    let mut g = c.benchmark_group("contact_eval");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function(L::NAME, |b| {
        let mut h = L::History::default();
        b.iter(|| {
            let mut sum = 0.0;
            for &(alpha, dd) in &path {
                let nf = hertz(&p, black_box(alpha));
                let inp = TangentialInput {
                    normal_force: nf.elastic,
                    contact_radius: nf.contact_radius,
                    g_star: p.g_star,
                    r_star: p.r_star,
                    friction: p.friction,
                    displacement: black_box(dd),
                };
                sum += law.update(&mut h, &inp).force + nf.elastic;
            }
            sum
        })
    });
    g.finish();
}

fn laws(c: &mut Criterion) {
    bench_law(c, MindlinDeresiewicz);
    bench_law(c, MindlinDeresiewiczExact);
    bench_law(c, MindlinNoSlip);
    bench_law(
        c,
        LinearCoulomb {
            stiffness: LinearStiffness::HertzAtOverlap(1e-6),
        },
    );
}

criterion_group!(benches, laws);
criterion_main!(benches);
