//! An independent oracle for Cattaneo–Mindlin contacts under any history: the
//! method of dimensionality reduction (MDR; Popov & Heß, *Method of
//! Dimensionality Reduction in Contact Mechanics and Friction*, Springer 2015).
//!
//! The sphere (effective radius R*, moduli E*, G* of `material.rs`) becomes a
//! row of independent springs of width Δx at positions x ≥ 0 (the row is
//! symmetric, so each force is twice the sum over x ≥ 0), pressed by the
//! equivalent 1D profile **g(x) = x²/R***:
//!
//! * normal: u_z(x) = α − x²/R*, spring force E* Δx u_z where u_z > 0;
//! * tangential: stiffness 4G* Δx per spring, so that the row's stiffness
//!   2a·4G* = 8G*a is Mindlin's (G*_MDR = 4G/(2 − ν) for an elastic body on a
//!   rigid one, = 4 × our G* = G/(2 − ν));
//! * each tangential spring sticks (u_x ← u_x + Δδ) until 4G*|u_x| = μE* u_z,
//!   then slides (u_x clamped to ±μE*u_z/(4G*)); a spring leaving the contact
//!   (u_z ≤ 0) forgets u_x and one entering starts at 0. Within a step α is
//!   taken linear in time, so a spring that enters at the fraction τ of the step
//!   collects (1 − τ)Δδ (without this the row converges only to first order in
//!   Δt at small incidence: e.g. spin at 2° 0.55103, 0.55194, 0.55239, 0.55262
//!   at 500, 1000, 2000, 4000 steps per contact time).
//!
//! **Hertz from the row** (continuum limit, Δx → 0): the contact ends where
//! u_z = 0, a = √(R*α), and
//! N = 2∫₀ᵃ E*(α − x²/R*) dx = 2E*(αa − a³/(3R*)) = (4/3)E* a³/R* = (4/3)E*√R* α^{3/2}.
//! The test `row_reproduces_hertz` checks both against the discrete row.
//!
//! The row is stepped exactly as written above, spring by spring, with nothing
//! taken from the laws under test.

use forcechain_core::{hertz, Body, Material, PairParams, TangentialInput, TangentialLaw};

/// The MDR spring row of one contact.
#[derive(Clone, Debug)]
pub struct MdrRow {
    /// Spring midpoints x_j = (j + ½)Δx (m).
    x: Vec<f64>,
    /// Tangential spring displacements u_x (m).
    u: Vec<f64>,
    dx: f64,
    e_star: f64,
    g_mdr: f64,
    r_star: f64,
    mu: f64,
    /// Springs beyond this index are out of contact (u = 0).
    reach: usize,
    /// Overlap at the previous step.
    alpha_prev: f64,
}

impl MdrRow {
    /// A row of `springs` springs covering x ∈ [0, `width`] for pair `p`.
    pub fn new(p: &PairParams, width: f64, springs: usize) -> Self {
        let dx = width / springs as f64;
        MdrRow {
            x: (0..springs).map(|j| (j as f64 + 0.5) * dx).collect(),
            u: vec![0.0; springs],
            dx,
            e_star: p.e_star,
            g_mdr: 4.0 * p.g_star,
            r_star: p.r_star,
            mu: p.friction,
            reach: 0,
            alpha_prev: 0.0,
        }
    }

    /// One step to overlap `alpha` with rigid tangential increment `dd`;
    /// returns (N, T) of the row. Panics if the contact outgrows the row.
    pub fn step(&mut self, alpha: f64, dd: f64) -> (f64, f64) {
        let (mut n, mut t) = (0.0, 0.0);
        let mut reach = 0;
        let limit = self.mu * self.e_star / self.g_mdr;
        for j in 0..self.x.len() {
            let uz = alpha - self.x[j] * self.x[j] / self.r_star;
            if uz <= 0.0 {
                if j >= self.reach {
                    break;
                }
                self.u[j] = 0.0;
                continue;
            }
            reach = j + 1;
            let lim = limit * uz;
            // a spring entering during the step (α linear within it) collects
            // the part of Δδ after it touched: (1 − τ)Δδ
            let before = self.alpha_prev - self.x[j] * self.x[j] / self.r_star;
            let share = if before < 0.0 {
                uz / (alpha - self.alpha_prev)
            } else {
                1.0
            };
            self.u[j] = (self.u[j] + share * dd).clamp(-lim, lim);
            n += self.e_star * uz;
            t += self.g_mdr * self.u[j];
        }
        assert!(
            reach < self.x.len(),
            "contact outgrew the MDR row: widen it"
        );
        self.reach = reach;
        self.alpha_prev = alpha;
        (2.0 * n * self.dx, 2.0 * t * self.dx)
    }
}

/// Outcome of an oblique impact on a rigid flat wall.
#[derive(Clone, Copy, Debug)]
pub struct Rebound {
    /// Tangential restitution of the centre, v_x'/v_x.
    pub e_t: f64,
    /// Rebound spin ω'R/v_x (positive: rolling forward).
    pub spin: f64,
    /// Normal restitution (1 for elastic Hertz, up to time stepping).
    pub e_n: f64,
}

/// A sphere of radius `radius`, mass `m`, I = (2/5)mR², hits a rigid flat wall
/// at speed `v` and incidence `theta_deg` from the normal, without spin.
/// Elastic Hertz normal force; `tangential(α, Δδ)` returns T for the step
/// (Δδ = (v_x + ωR)Δt from the half-step velocities, as in the engine).
/// Velocity Verlet with `steps` steps per Hertz contact time.
pub fn oblique_impact(
    p: &PairParams,
    m: f64,
    radius: f64,
    v: f64,
    theta_deg: f64,
    steps: f64,
    mut tangential: impl FnMut(f64, f64) -> f64,
) -> Rebound {
    let th = theta_deg.to_radians();
    let (vn0, vt0) = (v * th.cos(), v * th.sin());
    let dt = contact_time(p, m, vn0) / steps;
    let inertia = 0.4 * m * radius * radius;
    // α̇ = w (approach speed); m ẇ = −N; m v̇_x = −T; I ω̇ = −R T
    let (mut alpha, mut w, mut vx, mut om) = (0.0_f64, vn0, vt0, 0.0_f64);
    let (mut fn_, mut t) = (0.0, 0.0);
    let mut started = false;
    for _ in 0..(10.0 * steps) as usize {
        w -= 0.5 * dt * fn_ / m;
        vx -= 0.5 * dt * t / m;
        om -= 0.5 * dt * radius * t / inertia;
        alpha += dt * w;
        let dd = (vx + om * radius) * dt;
        fn_ = hertz(p, alpha).elastic;
        t = tangential(alpha, dd);
        w -= 0.5 * dt * fn_ / m;
        vx -= 0.5 * dt * t / m;
        om -= 0.5 * dt * radius * t / inertia;
        started |= alpha > 0.0;
        if started && alpha <= 0.0 {
            return Rebound {
                e_t: vx / vt0,
                spin: -om * radius / vt0,
                e_n: -w / vn0,
            };
        }
    }
    panic!("impact did not end");
}

/// Hertz contact time of a sphere of mass `m` on the wall at normal speed `vn`.
pub fn contact_time(p: &PairParams, m: f64, vn: f64) -> f64 {
    2.94328 * max_overlap(p, m, vn) / vn
}

/// Largest Hertz overlap α_max = (15 m v²/(16 E*√R*))^{2/5}.
pub fn max_overlap(p: &PairParams, m: f64, vn: f64) -> f64 {
    (15.0 * m * vn * vn / (16.0 * p.e_star * p.r_star.sqrt())).powf(0.4)
}

/// T(α, Δδ) of a tangential law for pair `p`, Hertz N from α.
pub fn law_force<L: TangentialLaw>(law: L, p: PairParams) -> impl FnMut(f64, f64) -> f64 {
    let mut h = L::History::default();
    move |alpha, dd| {
        let nf = hertz(&p, alpha);
        law.update(&mut h, &TangentialInput::new(&p, &nf, dd)).force
    }
}

/// T(α, Δδ) of the MDR row for pair `p`.
pub fn row_force(p: PairParams, width: f64, springs: usize) -> impl FnMut(f64, f64) -> f64 {
    let mut row = MdrRow::new(&p, width, springs);
    move |alpha, dd| row.step(alpha, dd).1
}

/// The alumina sphere of Chung & Ooi (2011) Test 4 on a rigid flat wall:
/// E = 380 GPa, ν = 0.23, ρ = 4000 kg/m³, R = 2.5 mm, μ = 0.092 (impact 3.9 m/s).
pub fn alumina_on_wall() -> (PairParams, f64, f64) {
    let m = Material {
        density: 4000.0,
        youngs_modulus: 380e9,
        poisson_ratio: 0.23,
        friction: 0.092,
        rolling_friction: 0.0,
    };
    let rigid = Material {
        youngs_modulus: f64::INFINITY,
        ..m
    };
    let r = 2.5e-3;
    let s = Body::sphere(r, m);
    (
        PairParams::mix(&s, &Body::flat_wall(rigid), m.friction),
        s.mass,
        r,
    )
}

/// Impact speed of Chung & Ooi's Test 4 (m/s).
pub const ALUMINA_SPEED: f64 = 3.9;

/// Kinds of prescribed (α(t), δ(t)) histories.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum History {
    /// Oblique loading, tangential loading, then unloading of N while stuck and a reversal.
    UnloadStuck,
    /// Constant N, random reversals of δ (partial slip, nested loops, some sliding).
    ConstantN,
    /// N rising and falling together with δ at random ratios (micro-slip with ΔN ≠ 0).
    Oblique,
    /// Random targets of α and δ: everything at once, gross sliding included.
    Random,
}

impl History {
    /// Every kind, in table order.
    pub const ALL: [History; 4] = [
        History::UnloadStuck,
        History::ConstantN,
        History::Oblique,
        History::Random,
    ];
}

/// A history of `kind` from `seed`: [(α_k, Δδ_k)], linear segments of `steps`
/// steps each, α ≤ `alpha_max`, δ in units of δ_s = μE*α_max/(4G*) (the slip
/// distance at α_max and constant N). Starts with one step at rest (Δδ = 0).
pub fn history(
    kind: History,
    seed: u64,
    p: &PairParams,
    alpha_max: f64,
    steps: usize,
) -> Vec<(f64, f64)> {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let ds = p.friction * p.e_star * alpha_max / (4.0 * p.g_star);
    let mut r = |lo: f64, hi: f64| rng.random_range(lo..hi);
    // segment targets: (α/α_max, Δδ/δ_s)
    let targets: Vec<(f64, f64)> = match kind {
        History::UnloadStuck => vec![
            (r(0.9, 1.0), r(0.2, 0.4)),
            (1.0, r(0.3, 0.5)),
            (r(0.3, 0.45), 0.0),
            (r(0.3, 0.45), r(-0.15, -0.05)),
            (r(0.6, 0.8), r(-0.3, -0.1)),
            (r(0.2, 0.3), 0.0),
            (r(0.5, 0.7), r(0.1, 0.3)),
        ],
        History::ConstantN => (0..8)
            .map(|k| {
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                (1.0, sign * r(0.2, 1.3))
            })
            .collect(),
        History::Oblique => (0..8)
            .map(|k| {
                let up = k % 2 == 0;
                (if up { r(0.7, 1.0) } else { r(0.25, 0.5) }, r(-0.4, 0.4))
            })
            .collect(),
        History::Random => (0..10).map(|_| (r(0.15, 1.0), r(-0.8, 0.8))).collect(),
    };
    let mut alpha = 0.25 * alpha_max;
    if kind == History::ConstantN {
        alpha = alpha_max;
    }
    let mut path = vec![(alpha, 0.0)];
    for (a_to, d_to) in targets {
        let (a0, a1) = (alpha, a_to * alpha_max);
        for k in 1..=steps {
            path.push((
                a0 + (a1 - a0) * k as f64 / steps as f64,
                d_to * ds / steps as f64,
            ));
        }
        alpha = a1;
    }
    path
}

/// T along `path` for a force function.
pub fn forces(path: &[(f64, f64)], mut f: impl FnMut(f64, f64) -> f64) -> Vec<f64> {
    path.iter().map(|&(a, d)| f(a, d)).collect()
}

/// max_k |T_k − T°_k| / (μ N_max) over a path.
pub fn deviation(p: &PairParams, path: &[(f64, f64)], t: &[f64], oracle: &[f64]) -> f64 {
    let n_max = path
        .iter()
        .map(|&(a, _)| hertz(p, a).elastic)
        .fold(0.0, f64::max);
    t.iter()
        .zip(oracle)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / (p.friction * n_max)
}
