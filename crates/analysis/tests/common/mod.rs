//! Constructed inputs shared by the tests.
#![allow(dead_code)]

use forcechain_analysis::{Contact, Frame, Grain};

/// A hexagonal lattice of `ncol` × `nrow` grains of radius `r`, spacing `a` (a < 2r: compressed),
/// periodic in x with width ncol·a; row k at y = y0 + k (√3/2) a, even rows at x = (i + 0.1) a,
/// odd rows at x = (i + 0.6) a. Every nearest-neighbour pair is a contact with normal force `f`
/// (no tangential force), contact point at the midpoint (x wrapped).
pub fn hex_lattice(ncol: usize, nrow: usize, r: f64, a: f64, y0: f64, f: f64) -> Frame {
    let width = ncol as f64 * a;
    let h = 3f64.sqrt() / 2.0 * a;
    let id = |i: usize, k: usize| k * ncol + i;
    let mut grains = Vec::new();
    for k in 0..nrow {
        let off = if k % 2 == 0 { 0.1 } else { 0.6 };
        for i in 0..ncol {
            grains.push(Grain::at_rest(
                id(i, k),
                (i as f64 + off) * a,
                y0 + k as f64 * h,
                r,
            ));
        }
    }
    let mut frame = Frame {
        grains,
        contacts: Vec::new(),
        width,
        gravity_m_s2: None,
        height: None,
        shift: 0.0,
    };
    let mut pairs = Vec::new();
    for k in 0..nrow {
        for i in 0..ncol {
            pairs.push((id(i, k), id((i + 1) % ncol, k)));
            if k + 1 < nrow {
                let (left, right) = if k % 2 == 0 {
                    ((i + ncol - 1) % ncol, i)
                } else {
                    (i, (i + 1) % ncol)
                };
                pairs.push((id(i, k), id(left, k + 1)));
                pairs.push((id(i, k), id(right, k + 1)));
            }
        }
    }
    for (i, j) in pairs {
        frame.contacts.push(contact_between(&frame, i, j, f, 0.0));
    }
    frame
}

/// A square lattice ncol × nrow of radius r, spacing a, grain (i, k) at ((i + 0.5) a, y0 + k a),
/// periodic width ncol·a, without contacts.
pub fn square_lattice(ncol: usize, nrow: usize, r: f64, a: f64, y0: f64) -> Frame {
    let mut grains = Vec::new();
    for k in 0..nrow {
        for i in 0..ncol {
            grains.push(Grain::at_rest(
                k * ncol + i,
                (i as f64 + 0.5) * a,
                y0 + k as f64 * a,
                r,
            ));
        }
    }
    Frame {
        grains,
        contacts: Vec::new(),
        width: ncol as f64 * a,
        gravity_m_s2: None,
        height: None,
        shift: 0.0,
    }
}

/// A contact from grain i to grain j (minimum image) with normal force `fn_` and tangential `ft`,
/// contact point at the midpoint of the branch vector (x wrapped into [0, width)).
pub fn contact_between(frame: &Frame, i: usize, j: usize, fn_: f64, ft: f64) -> Contact {
    let (gi, gj) = (&frame.grains[i], &frame.grains[j]);
    let dx = frame.min_image(gj.x - gi.x);
    let dy = gj.y - gi.y;
    let c = [frame.wrap_x(gi.x + dx / 2.0), gi.y + dy / 2.0];
    Contact::new(i, Some(j), fn_, ft, [dx, dy], c)
}

/// Deterministic generator: SplitMix64.
pub struct Rng(pub u64);

impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
    /// Gamma(shape, rate) by Marsaglia & Tsang (shape ≥ 1).
    pub fn gamma(&mut self, shape: f64, rate: f64) -> f64 {
        assert!(shape >= 1.0);
        let d = shape - 1.0 / 3.0;
        let c = 1.0 / (9.0 * d).sqrt();
        loop {
            let x = self.normal();
            let v = (1.0 + c * x).powi(3);
            if v <= 0.0 {
                continue;
            }
            let u = self.uniform();
            if u.ln() < 0.5 * x * x + d - d * v + d * v.ln() {
                return d * v / rate;
            }
        }
    }
}

/// A scratch directory under the target's tmp dir, emptied first.
pub fn scratch(name: &str) -> std::path::PathBuf {
    let p = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}
