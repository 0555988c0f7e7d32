//! Deposition protocols: where the grains start.
//!
//! `lattice`: the grains sit on a square lattice of spacing 1.25 d (columns
//! across the periodic width, rows upward from 0.625 d above the floor or the
//! rough floor's top), each displaced uniformly by up to ±`jitter`·d in x and
//! y with a seeded ChaCha8 generator, at rest. It is the protocol of the LAMMPS
//! peer (80 × 150 grains in a 100 d wide box for the paper's pile), so both
//! programs start from statistically identical states. Released together, the
//! grains fall as a block and collapse onto the floor from below.

use crate::particles::GrainInit;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Lattice spacing in diameters.
pub const SPACING: f64 = 1.25;

/// `count` grains of diameter `d` on a jittered lattice in a box of `width`,
/// the lowest row at `y0` + 0.625 d.
pub fn lattice(
    count: usize,
    d: f64,
    width: f64,
    y0: f64,
    jitter: f64,
    seed: u64,
) -> Vec<GrainInit> {
    let columns = ((width / (SPACING * d)).floor() as usize).max(1);
    let dx = width / columns as f64;
    let dy = SPACING * d;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..count)
        .map(|k| {
            let (row, col) = (k / columns, k % columns);
            let jx = rng.random_range(-1.0..=1.0) * jitter * d;
            let jy = rng.random_range(-1.0..=1.0) * jitter * d;
            let x = (col as f64 + 0.5) * dx + jx;
            GrainInit {
                x: x - width * (x / width).floor(),
                y: y0 + 0.5 * dy + row as f64 * dy + jy,
                vx: 0.0,
                vy: 0.0,
                omega: 0.0,
                radius: 0.5 * d,
                fixed: false,
            }
        })
        .collect()
}

/// A rough floor: one row of fixed grains of diameter `d` resting on y = 0,
/// as many as fit across `width` (evenly spaced, touching or nearly).
pub fn rough_floor(d: f64, width: f64) -> Vec<GrainInit> {
    let n = ((width / d).floor() as usize).max(1);
    let dx = width / n as f64;
    (0..n)
        .map(|k| GrainInit {
            x: (k as f64 + 0.5) * dx,
            y: 0.5 * d,
            vx: 0.0,
            vy: 0.0,
            omega: 0.0,
            radius: 0.5 * d,
            fixed: true,
        })
        .collect()
}
