//! Segment walls (`Wall::segment`) against closed forms: a grain on a segment's straight
//! part is a grain on the line through it, to the bit; a grain resting on a segment's
//! rounded end, held by a frictionless vertical wall beside it, sinks along the line
//! from the end to its centre by the Hertz overlap of the end's reaction, m g / cos θ
//! (docs/flows.md, "Segment walls").

use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::walls::{Wall, WallMotion};
use forcechain_core::{
    Domain, Floor, GrainInit, Material, MindlinDeresiewicz, Particles, Settings, World,
};

const D: f64 = 2.5e-3;

fn settings(mu: f64) -> Settings {
    let m = Material {
        friction: mu,
        ..Material::PAPER_SAND
    };
    Settings {
        dt: 0.2 * forcechain_core::timestep::rayleigh_time(0.5 * D, &m),
        skin: 0.1 * D,
        damping: NormalDamping::from_restitution(0.3),
        tangential_damping: 0.0,
        material: m,
        rolling: None,
        cohesion: None,
    }
}

fn open() -> Domain {
    Domain {
        width: None,
        floor: Floor::None,
        gravity: 9.8,
        height: None,
        motion: Default::default(),
    }
}

fn grain(x: f64, y: f64) -> GrainInit {
    GrainInit {
        x,
        y,
        vx: 0.0,
        vy: 0.0,
        omega: 0.0,
        radius: 0.5 * D,
        fixed: false,
    }
}

/// Three grains dropped on the middle of a long segment and on the line through it
/// (the same point and normal): the same bits after landing and settling.
#[test]
fn a_segments_straight_part_is_its_line() {
    let s = settings(0.5);
    let p = Particles::from_grains(
        &[
            grain(0.0, 0.6 * D),
            grain(1.05 * D, 0.7 * D),
            grain(0.5 * D, 1.6 * D),
        ],
        s.material.density,
    );
    let seg = Wall::segment([-0.02, 0.0], [0.02, 0.0], s.material, WallMotion::Fixed).unwrap();
    assert_eq!(seg.normal, [-0.0, 1.0]);
    let line = Wall {
        point: [-0.02, 0.0],
        normal: [0.0, 1.0],
        end: None,
        material: s.material,
        motion: WallMotion::Fixed,
    };
    let mut a = World::with_walls(MindlinDeresiewicz, open(), s, p.clone(), vec![seg]);
    let mut b = World::with_walls(MindlinDeresiewicz, open(), s, p, vec![line]);
    a.advance(20_000);
    b.advance(20_000);
    let (pa, pb) = (&a.particles, &b.particles);
    for (u, v) in [
        (&pa.x, &pb.x),
        (&pa.y, &pb.y),
        (&pa.vx, &pb.vx),
        (&pa.omega, &pb.omega),
    ] {
        for (x, y) in u.iter().zip(v) {
            assert_eq!(x.to_bits(), y.to_bits());
        }
    }
    assert!(a.boundaries.touching().count() >= 2, "the grains landed");
}

/// A grain on the rounded end of a segment from (0, 0) to (4 d, 0), leaning against a
/// frictionless vertical wall at x = −0.6 d: frictionless, it settles where the end's
/// reaction F along n (from the end to the centre) and the wall's push balance its
/// weight, F n_y = m g, and the end's overlap is Hertz's for that force,
/// F = (4/3) E* √R α^{3/2} (R* = R on a wall). Tolerances: 1e-9 on the normal's
/// direction against the line from the end to the centre, 1e-4 relative on the overlap.
#[test]
fn a_grain_on_a_rounded_end_sinks_by_the_hertz_overlap_of_its_reaction() {
    let s = settings(0.0);
    let r = 0.5 * D;
    let m = s.material.density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    // touching the end at about 37° from the vertical, and the wall
    let (x0, y0) = (
        -0.6 * D + r,
        (r * r - (0.6 * D - r).powi(2)).max(0.0).sqrt() + 0.3 * r,
    );
    let p = Particles::from_grains(&[grain(x0, y0 + 0.2 * r)], s.material.density);
    let frictionless = Material {
        friction: 0.0,
        ..s.material
    };
    let end = Wall::segment([0.0, 0.0], [4.0 * D, 0.0], frictionless, WallMotion::Fixed).unwrap();
    let side = Wall {
        point: [-0.6 * D, 0.0],
        normal: [1.0, 0.0],
        end: None,
        material: frictionless,
        motion: WallMotion::Fixed,
    };
    let mut w = World::with_walls(MindlinDeresiewicz, open(), s, p, vec![end, side]);
    for _ in 0..40 {
        w.advance(5_000);
    }
    let g = &w.particles;
    assert!(
        g.vx[0].hypot(g.vy[0]) < 1e-6,
        "at rest: v = ({}, {})",
        g.vx[0],
        g.vy[0]
    );
    let (_, _, f) = w
        .boundaries
        .touching()
        .find(|(k, _, _)| *k == 0)
        .expect("the grain touches the segment's end");
    // n from the grain to the wall: against the line from the end to the centre
    let (cx, cy) = (g.x[0], g.y[0]);
    let l = cx.hypot(cy);
    assert!(
        (f.nx + cx / l).abs() < 1e-9 && (f.ny + cy / l).abs() < 1e-9,
        "n = ({}, {})",
        f.nx,
        f.ny
    );
    assert!(
        cx < 0.0,
        "on the rounded end, not the straight part: x = {cx}"
    );
    let reaction = m * 9.8 / (cy / l);
    let e_star = s.material.youngs_modulus / (2.0 * (1.0 - s.material.poisson_ratio.powi(2)));
    let alpha = (reaction / (4.0 / 3.0 * e_star * r.sqrt())).powf(2.0 / 3.0);
    assert!(
        (f.overlap - alpha).abs() < 1e-4 * alpha,
        "overlap {} against Hertz's {alpha}",
        f.overlap
    );
    assert!(
        (f.overlap - (r - l)).abs() < 1e-15,
        "the overlap is R − |c − E|"
    );
}
