//! The box: periodic x, a floor at y = 0, an open top, gravity along −y; or a
//! bi-periodic cell, periodic in x and in y, without a floor.
//!
//! In a bi-periodic cell of width W and height H every separation takes the
//! minimum image in both directions, dy wrapped into [−H/2, H/2) and dx into
//! [−W/2, W/2), and positions are kept in [0, W) × [0, H).
//!
//! **Lees–Edwards.** A sheared cell's image above is displaced by the shift δ
//! in x and moves at Δv = γ̇ H in x: the image of grain j above the cell is at
//! (x_j + δ, y_j + H) with velocity v_j + Δv x̂ (below: −δ, −H, −Δv). A
//! separation that takes the image k = +1 above (dy < −H/2) or k = −1 below
//! (dy ≥ H/2) is dy + k H, dx + k δ (then wrapped in x), dv_x + k Δv; a grain that
//! leaves through the top (y ≥ H) comes back at y − H, x − δ, v_x − Δv.

use crate::material::Material;
use serde::{Deserialize, Serialize};

/// What lies at y = 0.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Floor {
    /// No floor: grains fall forever.
    None,
    /// A flat wall at y = 0 of its own material (E = ∞ for a rigid wall).
    Flat(Material),
    /// A row of fixed grains (they are ordinary grains with inverse mass 0).
    Rough,
}

/// The simulation domain.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Domain {
    /// Period in x (m); `None` for an unbounded, non-periodic x.
    pub width: Option<f64>,
    /// The floor.
    pub floor: Floor,
    /// Gravitational acceleration g ≥ 0 (m/s²), acting along −y.
    pub gravity: f64,
    /// Period in y (m) of a bi-periodic cell (then the floor is `None`); `None`
    /// for an open y.
    pub height: Option<f64>,
    /// A bi-periodic cell's motion: its Lees–Edwards shift and the affine strain
    /// rates (all zero at rest and outside a cell).
    pub motion: CellMotion,
}

/// The kinematics of a bi-periodic cell that the contacts see.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CellMotion {
    /// δ, the x offset of the image above, in [0, W) (m).
    pub shift: f64,
    /// Δv = γ̇ H, the x velocity of the image above relative to the cell (m/s).
    pub shear_velocity: f64,
    /// The affine strain rates (ε̇_x, ε̇_y) of the remap (1/s): a contact's relative
    /// velocity is the peculiar velocities' difference plus (ε̇_x dx, ε̇_y dy).
    pub strain_rate: [f64; 2],
    /// γ, the shear strain since the last neighbour rebuild: the skin check measures a
    /// grain's displacement less the shear profile's, γ (y_ref − H/2) in x.
    pub shear_strain: f64,
}

impl Domain {
    /// Minimum-image x separation dx = x_j − x_i wrapped into [−W/2, W/2).
    #[inline]
    pub fn min_image_dx(&self, dx: f64) -> f64 {
        match self.width {
            // positions are kept in [0, W), so |dx| < W and one shift suffices
            Some(w) if dx >= 0.5 * w => dx - w,
            Some(w) if dx < -0.5 * w => dx + w,
            _ => dx,
        }
    }

    /// The image k of a y separation in a bi-periodic cell: +1 when j's image above is
    /// nearest (dy < −H/2), −1 below (dy ≥ H/2), 0 otherwise (and outside a cell).
    #[inline]
    pub fn image_k(&self, dy: f64) -> f64 {
        match self.height {
            Some(h) if dy >= 0.5 * h => -1.0,
            Some(h) if dy < -0.5 * h => 1.0,
            _ => 0.0,
        }
    }

    /// The minimum-image separation (dx, dy) = r_j − r_i, Lees–Edwards shift included.
    #[inline]
    pub fn min_image(&self, dx: f64, dy: f64) -> (f64, f64) {
        match self.height {
            Some(h) => {
                let k = self.image_k(dy);
                let x = self.min_image_dx(self.min_image_dx(dx + k * self.motion.shift));
                (x, dy + k * h)
            }
            None => (self.min_image_dx(dx), dy),
        }
    }

    /// A point wrapped into the cell: y into [0, H) with the Lees–Edwards shift carried
    /// into x, then x into [0, W).
    #[inline]
    pub fn wrap_point(&self, x: f64, y: f64) -> (f64, f64) {
        match self.height {
            Some(h) => {
                let k = (y / h).floor();
                (
                    self.wrap_x(x - k * self.motion.shift),
                    self.wrap_y(y - k * h),
                )
            }
            None => (self.wrap_x(x), y),
        }
    }

    /// Wraps a y coordinate into [0, H) in a bi-periodic cell.
    #[inline]
    pub fn wrap_y(&self, y: f64) -> f64 {
        match self.height {
            Some(h) => wrap(y, h),
            None => y,
        }
    }

    /// Wraps an x coordinate into [0, W).
    #[inline]
    pub fn wrap_x(&self, x: f64) -> f64 {
        match self.width {
            Some(w) => wrap(x, w),
            None => x,
        }
    }
}

/// x wrapped into [0, w).
#[inline]
fn wrap(x: f64, w: f64) -> f64 {
    let r = x - w * (x / w).floor();
    if r >= w {
        r - w
    } else {
        r
    }
}
