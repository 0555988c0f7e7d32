//! A plain-data frame of the world: grains and contacts with their forces, the
//! form in which the analysis and the writers see a pile.

use crate::contact::tangential::TangentialLaw;
use crate::world::World;

/// One grain of a frame (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrainRow {
    /// Grain id (index).
    pub id: usize,
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Velocity x (m/s).
    pub vx: f64,
    /// Velocity y (m/s).
    pub vy: f64,
    /// Angular velocity (rad/s).
    pub omega: f64,
    /// Radius (m).
    pub radius: f64,
    /// Mass (kg).
    pub mass: f64,
}

/// One contact of a frame. n points from i to j, t = (−n_y, n_x); the force on
/// j from i is fn·n + ft·t; j = −1 is the floor.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRow {
    /// First grain.
    pub i: usize,
    /// Second grain, −1 for the floor, or −2 − k for wall k beside it.
    pub j: i64,
    /// Normal force (N).
    pub fn_: f64,
    /// Tangential force (N).
    pub ft: f64,
    /// Normal x.
    pub nx: f64,
    /// Normal y.
    pub ny: f64,
    /// Contact point x (m), wrapped into the periodic box.
    pub cx: f64,
    /// Contact point y (m).
    pub cy: f64,
    /// Overlap (m).
    pub overlap: f64,
    /// Whether the contact slides.
    pub sliding: bool,
    /// Rolling moment on j from i (N m, counter-clockwise positive; on i its
    /// opposite); 0 without a rolling law.
    pub mr: f64,
}

/// A frame: the grains and the contacts in force.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Frame {
    /// Simulated time (s).
    pub time: f64,
    /// Grains by id.
    pub grains: Vec<GrainRow>,
    /// Grain–grain contacts sorted by (i, j), then floor contacts by grain, then wall
    /// contacts wall by wall.
    pub contacts: Vec<ContactRow>,
}

impl<L: TangentialLaw> World<L> {
    /// The grains of the current state.
    pub fn grain_rows(&self) -> Vec<GrainRow> {
        let p = &self.particles;
        (0..p.len())
            .map(|i| GrainRow {
                id: i,
                x: p.x[i],
                y: p.y[i],
                vx: p.vx[i],
                vy: p.vy[i],
                omega: p.omega[i],
                radius: p.radius[i],
                mass: p.mass[i],
            })
            .collect()
    }

    /// The contacts in force at the last evaluation.
    pub fn contact_rows(&self) -> Vec<ContactRow> {
        let p = &self.particles;
        let mut out = Vec::new();
        // the moment on i, M_r, is the history's; on j (the row's) −M_r
        let mr = |rolling: &[crate::contact::rolling::RollingHistory], k: usize| {
            rolling.get(k).map_or(0.0, |h| -h.moment)
        };
        for (k, (&(i, j), f)) in self.pairs.keys.iter().zip(&self.pairs.force).enumerate() {
            if !f.active() {
                continue;
            }
            let (i, j) = (i as usize, j as usize);
            let l = p.radius[i] - 0.5 * f.overlap;
            let (cx, cy) = self.domain.wrap_point(p.x[i] + l * f.nx, p.y[i] + l * f.ny);
            out.push(ContactRow {
                i,
                j: j as i64,
                fn_: f.fn_,
                ft: f.ft,
                nx: f.nx,
                ny: f.ny,
                cx,
                cy,
                overlap: f.overlap,
                sliding: f.sliding,
                mr: mr(&self.pairs.rolling, k),
            });
        }
        for (k, (&i, f)) in self.walls.keys.iter().zip(&self.walls.force).enumerate() {
            let i = i as usize;
            if f.active() {
                out.push(ContactRow {
                    i,
                    j: -1,
                    fn_: f.fn_,
                    ft: f.ft,
                    nx: f.nx,
                    ny: f.ny,
                    cx: p.x[i],
                    cy: 0.0,
                    overlap: f.overlap,
                    sliding: f.sliding,
                    mr: mr(&self.walls.rolling, k),
                });
            }
        }
        // the walls beside the floor and the discs: j = −2 − k, the contact point on
        // the wall (on a disc, midway through the overlap)
        for (c, (k, i, f)) in self.boundaries.touching_indexed() {
            let l = self.boundaries.lever(k, p.radius[i], f.overlap);
            let (cx, cy) = self.domain.wrap_point(p.x[i] + l * f.nx, p.y[i] + l * f.ny);
            out.push(ContactRow {
                i,
                j: crate::walls::wall_j(k),
                fn_: f.fn_,
                ft: f.ft,
                nx: f.nx,
                ny: f.ny,
                cx,
                cy,
                overlap: f.overlap,
                sliding: f.sliding,
                mr: mr(&self.boundaries.contacts.rolling, c),
            });
        }
        out
    }

    /// The current frame.
    pub fn frame(&self) -> Frame {
        Frame {
            time: self.time(),
            grains: self.grain_rows(),
            contacts: self.contact_rows(),
        }
    }
}
