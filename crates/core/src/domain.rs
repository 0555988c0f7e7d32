//! The box: periodic x, a floor at y = 0, an open top, gravity along −y.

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

    /// Wraps an x coordinate into [0, W).
    #[inline]
    pub fn wrap_x(&self, x: f64) -> f64 {
        match self.width {
            Some(w) => {
                let r = x - w * (x / w).floor();
                if r >= w {
                    r - w
                } else {
                    r
                }
            }
            None => x,
        }
    }
}
