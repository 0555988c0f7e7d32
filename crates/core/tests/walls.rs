//! Walls beside the floor (`forcechain_core::walls`) against closed forms: a wall in the
//! floor's place gives the floor's bits, a sphere on an incline rolls or slides as rigid
//! body mechanics says, a resting sphere sinks by the Hertz overlap of its weight's
//! normal part, and a grain pushed by a moving wall receives exactly the impulse the
//! wall gives (docs/model.md §2–§4).

use forcechain_core::contact::damping::NormalDamping;
use forcechain_core::walls::{Wall, WallMotion};
use forcechain_core::{
    deposit, Domain, Floor, GrainInit, Material, MindlinDeresiewicz, Particles, Settings, World,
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
        damping: NormalDamping::from_restitution(0.5),
        tangential_damping: 0.0,
        material: m,
        rolling: None,
        cohesion: None,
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

/// A wall through the origin with normal (0, 1) and the floor's material is the flat
/// floor, to the bit: a 300-grain lattice pile falling and landing (20 000 steps).
#[test]
fn a_wall_in_the_floors_place_gives_the_floors_bits() {
    let s = settings(0.5);
    let width = 20.0 * D;
    let grains = deposit::lattice(300, D, width, 0.0, 0.1, 7);
    let p = Particles::from_grains(&grains, s.material.density);
    let floor = Domain {
        width: Some(width),
        floor: Floor::Flat(s.material),
        gravity: 9.8,
        height: None,
        motion: Default::default(),
    };
    let mut a = World::new(MindlinDeresiewicz, floor, s, p.clone());
    let open = Domain {
        floor: Floor::None,
        ..floor
    };
    let wall = Wall {
        point: [0.0, 0.0],
        normal: [0.0, 1.0],
        end: None,
        material: s.material,
        motion: WallMotion::Fixed,
    };
    let mut b = World::with_walls(MindlinDeresiewicz, open, s, p, vec![wall]);
    for _ in 0..40 {
        a.advance(500);
        b.advance(500);
    }
    let (pa, pb) = (&a.particles, &b.particles);
    for (name, u, v) in [
        ("x", &pa.x, &pb.x),
        ("y", &pa.y, &pb.y),
        ("vx", &pa.vx, &pb.vx),
        ("vy", &pa.vy, &pb.vy),
        ("omega", &pa.omega, &pb.omega),
        ("fx", &pa.fx, &pb.fx),
        ("fy", &pa.fy, &pb.fy),
    ] {
        let same = u
            .iter()
            .zip(v.iter())
            .all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(same, "{name} differs");
    }
    // the pile has reached the floor: the wall carries contacts and a load
    let floor_contacts = a.walls.force.iter().filter(|f| f.active()).count();
    assert!(floor_contacts > 10, "{floor_contacts} floor contacts");
    assert_eq!(b.boundaries.touching().count(), floor_contacts);
    assert!(
        b.boundaries.force[0][1] < 0.0,
        "the grains push the wall down"
    );
    assert_eq!(a.diagnostics(), b.diagnostics());
}

/// One sphere on an incline of angle θ (a wall through the origin with normal
/// (−sin θ, cos θ), no floor, gravity along −y), released at rest touching it, run for
/// `steps`; returns (distance travelled down the slope, final velocity along it,
/// normal overlap, whether the contact slid at the end).
fn incline(theta: f64, mu: f64, steps: u64) -> (f64, f64, f64, bool) {
    let s = settings(mu);
    let (sn, cs) = theta.sin_cos();
    let n = [-sn, cs];
    let r = 0.5 * D;
    // the centre at distance r − α₀ from the wall (α₀ the static overlap), over the origin
    let m = s.material.density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let k = 4.0 / 3.0 * e_star_wall(&s.material) * r.sqrt();
    let alpha0 = (m * 9.8 * cs / k).powf(2.0 / 3.0);
    let c = [n[0] * (r - alpha0), n[1] * (r - alpha0)];
    let p = Particles::from_grains(&[grain(c[0], c[1])], s.material.density);
    let dom = Domain {
        width: None,
        floor: Floor::None,
        gravity: 9.8,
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
    w.advance(steps);
    // down the slope: along (−cos θ, −sin θ)
    let (dx, dy) = (w.particles.x[0] - c[0], w.particles.y[0] - c[1]);
    let along = -(dx * cs + dy * sn);
    let v = -(w.particles.vx[0] * cs + w.particles.vy[0] * sn);
    let f = w.boundaries.touching().next().map(|(_, _, f)| *f);
    let f = f.expect("the sphere left the incline");
    (along, v, f.overlap, f.sliding)
}

/// E* of a grain on a wall of the same material: 1/E* = 2 (1 − ν²)/E.
fn e_star_wall(m: &Material) -> f64 {
    m.youngs_modulus / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio))
}

/// Below tan θ = 3.5 μ a sphere rolls without slipping, a = (5/7) g sin θ (its friction
/// (2/7) m g sin θ is within μ m g cos θ); above it slides, a = g (sin θ − μ cos θ).
/// The normal overlap is Hertz's under m g cos θ. Tolerances: 1 % on the
/// accelerations (from the distance after t, s = a t²/2, and from v = a t) and on the
/// overlap (the normal oscillation of the release is damped by e = 0.5).
#[test]
fn a_sphere_on_an_incline_rolls_or_slides_as_rigid_body_mechanics_says() {
    let g = 9.8;
    let steps = 20_000;
    let t = steps as f64 * settings(0.5).dt;
    for (theta_deg, mu, rolls) in [(20.0_f64, 0.5, true), (30.0, 0.5, true), (30.0, 0.1, false)] {
        let theta = theta_deg.to_radians();
        let (s, v, alpha, sliding) = incline(theta, mu, steps);
        let a_expected = if rolls {
            5.0 / 7.0 * g * theta.sin()
        } else {
            g * (theta.sin() - mu * theta.cos())
        };
        let a_from_s = 2.0 * s / (t * t);
        let a_from_v = v / t;
        for a in [a_from_s, a_from_v] {
            assert!(
                (a / a_expected - 1.0).abs() < 0.01,
                "θ = {theta_deg}°, μ = {mu}: a = {a}, expected {a_expected}"
            );
        }
        assert_eq!(sliding, !rolls, "θ = {theta_deg}°, μ = {mu}");
        let m = settings(mu);
        let r = 0.5 * D;
        let mass = m.material.density * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
        let k = 4.0 / 3.0 * e_star_wall(&m.material) * r.sqrt();
        let alpha_expected = (mass * g * theta.cos() / k).powf(2.0 / 3.0);
        assert!(
            (alpha / alpha_expected - 1.0).abs() < 0.01,
            "θ = {theta_deg}°: α = {alpha:e}, Hertz {alpha_expected:e}"
        );
    }
}

/// A vertical wall moving at constant speed into a grain at rest (no gravity): Newton's
/// third law step by step — the grain's momentum gain equals the impulse Σ F_wall Δt the
/// wall takes with the opposite sign, to rounding — and the grain leaves faster than
/// the wall (it is struck by a rigid, massive body: v = (1 + e) v_w in the limit).
#[test]
fn a_moving_wall_gives_a_grain_the_impulse_it_takes() {
    let s = settings(0.5);
    let r = 0.5 * D;
    let vw = 0.05;
    let p = Particles::from_grains(&[grain(r + 1e-5, 0.0)], s.material.density);
    let dom = Domain {
        width: None,
        floor: Floor::None,
        gravity: 0.0,
        height: None,
        motion: Default::default(),
    };
    let wall = Wall {
        point: [0.0, 0.0],
        normal: [1.0, 0.0],
        end: None,
        material: Material {
            youngs_modulus: f64::INFINITY,
            ..s.material
        },
        motion: WallMotion::Velocity { v: [vw, 0.0] },
    };
    let mut w = World::with_walls(MindlinDeresiewicz, dom, s, p, vec![wall]);
    let mass = w.particles.mass[0];
    let (mut impulse, mut touched) = (0.0, false);
    for _ in 0..4000 {
        w.advance(1);
        // the force evaluated in this step acts over one Δt (its two half kicks)
        impulse += w.boundaries.force[0][0] * s.dt;
        touched |= w.boundaries.touching().count() > 0;
    }
    assert!(touched, "the wall never reached the grain");
    assert!(w.boundaries.touching().count() == 0, "still in contact");
    // the grain's momentum gain is −(the wall's impulse)
    let gain = mass * w.particles.vx[0];
    assert!(
        (gain + impulse).abs() <= 1e-9 * gain.abs(),
        "gain {gain:e}, wall impulse {impulse:e}"
    );
    let v = w.particles.vx[0];
    assert!(v > vw && v < 2.0 * vw, "v = {v}, wall {vw}");
}

/// A silo: 120 grains between two frictional side walls (x = 0 and x = 12 d, no
/// periodicity) on the flat floor, settled with Cundall damping and then undamped.
/// Returns the world.
fn silo(threads: usize) -> World<MindlinDeresiewicz> {
    let s = settings(0.5);
    let width = 12.0 * D;
    // the lattice's columns inside [0, W): the outer ones 0.5 d from the walls
    let grains: Vec<GrainInit> = deposit::lattice(120, D, width, 0.0, 0.1, 3);
    let p = Particles::from_grains(&grains, s.material.density);
    let dom = Domain {
        width: None,
        floor: Floor::Flat(s.material),
        gravity: 9.8,
        height: None,
        motion: Default::default(),
    };
    let side = |x: f64, nx: f64| Wall {
        point: [x, 0.0],
        normal: [nx, 0.0],
        end: None,
        material: s.material,
        motion: WallMotion::Fixed,
    };
    let walls = vec![side(0.0, 1.0), side(width, -1.0)];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut w = World::with_walls(MindlinDeresiewicz, dom, s, p, walls);
        w.local_damping = Some(forcechain_core::LocalDamping { gamma: 0.3 });
        w.advance(60_000);
        w.local_damping = None;
        w.advance(5_000);
        w
    })
}

/// Force balance of the static silo: the floor and the walls carry the grains' weight.
/// Identity to rounding: F_floor + F_walls = −W ŷ − Σ m a (m a the net force on each
/// grain: the pairs' forces cancel in the sum); and within 10⁻³ of the weight once
/// static. Same bits on 1 and 2 threads.
#[test]
fn a_static_silo_puts_its_weight_on_the_floor_and_the_walls() {
    let w = silo(1);
    let p = &w.particles;
    let g = 9.8;
    let weight: f64 = p.mass.iter().sum::<f64>() * g;
    // force on the floor from the grains: fn n + ft t with n = (0, −1), t = (1, 0)
    let floor_y: f64 = w
        .walls
        .force
        .iter()
        .filter(|f| f.active())
        .map(|f| -f.fn_)
        .sum();
    let floor_x: f64 = w
        .walls
        .force
        .iter()
        .filter(|f| f.active())
        .map(|f| f.ft)
        .sum();
    let walls_y: f64 = w.boundaries.force.iter().map(|f| f[1]).sum();
    let walls_x: f64 = w.boundaries.force.iter().map(|f| f[0]).sum();
    // Σ m a = Σ (F_contacts − m g ŷ)
    let ma_y: f64 = (0..p.len()).map(|i| p.fy[i] - p.mass[i] * g).sum();
    let ma_x: f64 = p.fx.iter().sum();
    let total_y = floor_y + walls_y;
    assert!(
        (total_y + weight + ma_y).abs() < 1e-9 * weight,
        "identity: {total_y} + {weight} + {ma_y}"
    );
    assert!(
        (total_y + weight).abs() < 1e-3 * weight,
        "static balance: boundaries {total_y}, weight {weight}"
    );
    assert!(
        (floor_x + walls_x + ma_x).abs() < 1e-9 * weight,
        "{floor_x} {walls_x} {ma_x}"
    );
    // the side walls touch the pile and carry part of the load, by friction up or down
    // (in this small lattice pile the net is a percent of the weight either way)
    assert!(w.boundaries.touching().count() >= 4);
    assert!(
        walls_y.abs() < 0.1 * weight,
        "side walls carry {walls_y} N of {weight} N"
    );
    // the two side walls push back equally, but for the floor's friction (and the
    // static residual)
    let [l, r] = [w.boundaries.force[0][0], w.boundaries.force[1][0]];
    assert!(l < 0.0 && r > 0.0, "{l} {r}");
    assert!((l + r + floor_x).abs() < 1e-3 * weight, "{l} {r} {floor_x}");
    let two = silo(2);
    for (a, b) in p.x.iter().zip(&two.particles.x) {
        assert_eq!(a.to_bits(), b.to_bits());
    }
    assert_eq!(w.boundaries, two.boundaries);
}

/// A servo wall pressing a grain onto the floor (no gravity) settles at its target force
/// within 1 %, the floor then carrying the same force, and its speed falls to ~0.
#[test]
fn a_servo_wall_settles_at_its_target_force() {
    let s = settings(0.5);
    let r = 0.5 * D;
    let p = Particles::from_grains(&[grain(0.0, r)], s.material.density);
    let dom = Domain {
        width: None,
        floor: Floor::Flat(s.material),
        gravity: 0.0,
        height: None,
        motion: Default::default(),
    };
    let target = 2e-3; // N, about 10 m g of the grain
                       // inside both stability bounds: G k Δt ≈ 0.05 (k ≈ 3.4e3 N/m, the contact's
                       // stiffness at the target) and G η ≈ 0.2 (η ≈ 0.085 N s/m, its viscous damping: the
                       // force the servo feels includes η times its own speed). With G = 20 the servo
                       // bangs between ±v_max instead (measured: a period-2 cycle, P = 0 and 3.5e-3 N).
    let servo = Wall {
        point: [0.0, 2.0 * r + 1e-6],
        normal: [0.0, -1.0],
        end: None,
        material: s.material,
        motion: WallMotion::Servo {
            target,
            gain: 2.0,
            max_speed: 0.02,
        },
    };
    let mut w = World::with_walls(MindlinDeresiewicz, dom, s, p, vec![servo]);
    w.advance(60_000);
    // P = −F·n with n = (0, −1): the force on the wall, y
    let on_wall = w.boundaries.force[0][1];
    assert!(
        (on_wall / target - 1.0).abs() < 0.01,
        "servo force {on_wall} N, target {target} N"
    );
    let floor: f64 = w
        .walls
        .force
        .iter()
        .filter(|f| f.active())
        .map(|f| f.fn_)
        .sum();
    assert!((floor / target - 1.0).abs() < 0.01, "floor {floor} N");
    assert!(w.boundaries.servo[0][1].abs() < 1e-6, "servo still moving");
    // it moved down into the grain from where it started
    assert!(w.boundaries.servo[0][0] > 0.0);
}
