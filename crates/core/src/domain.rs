//! The box: periodic x, a floor at y = 0, an open top, gravity along −y; or a
//! bi-periodic cell, periodic in x and in y, without a floor.
//!
//! In a bi-periodic cell of width W and height H every separation takes the
//! minimum image in both directions, dy wrapped into [−H/2, H/2) and dx into
//! [−W/2, W/2), and positions are kept in [0, W) × [0, H).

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

    /// Minimum-image y separation dy = y_j − y_i wrapped into [−H/2, H/2) in a
    /// bi-periodic cell (positions in [0, H), so one shift suffices).
    #[inline]
    pub fn min_image_dy(&self, dy: f64) -> f64 {
        match self.height {
            Some(h) if dy >= 0.5 * h => dy - h,
            Some(h) if dy < -0.5 * h => dy + h,
            _ => dy,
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
