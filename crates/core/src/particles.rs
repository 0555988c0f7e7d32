//! Grain state as struct-of-arrays (docs/model.md §1).
//!
//! Spheres with coplanar centres: positions and velocities are 2D, ω is a
//! scalar about z, but m = ρ(4/3)πR³ and I = (2/5)mR² are those of 3D spheres.
//! A fixed grain (a grain of a rough floor) has inverse mass and inertia 0.

use serde::{Deserialize, Serialize};

/// All grains, one column per quantity, indexed by grain id.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Particles {
    /// x of the centre (m), in [0, width) when x is periodic.
    pub x: Vec<f64>,
    /// y of the centre (m).
    pub y: Vec<f64>,
    /// Velocity, x (m/s).
    pub vx: Vec<f64>,
    /// Velocity, y (m/s).
    pub vy: Vec<f64>,
    /// Angular velocity about z (rad/s), counter-clockwise positive.
    pub omega: Vec<f64>,
    /// Radius (m).
    pub radius: Vec<f64>,
    /// Mass (kg), that of the sphere even for a fixed grain.
    pub mass: Vec<f64>,
    /// 1/m (1/kg); 0 for a fixed grain.
    pub inv_mass: Vec<f64>,
    /// 1/I with I = (2/5) m R² (1/(kg m²)); 0 for a fixed grain.
    pub inv_inertia: Vec<f64>,
    /// Contact force, x (N), of the last force evaluation (gravity not included).
    pub fx: Vec<f64>,
    /// Contact force, y (N).
    pub fy: Vec<f64>,
    /// Contact torque about z (N m).
    pub torque: Vec<f64>,
}

/// One grain as users describe it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GrainInit {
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
    /// Fixed in space (never integrated).
    pub fixed: bool,
}

impl Particles {
    /// Builds the columns from grain descriptions and the grains' density ρ (kg/m³).
    pub fn from_grains(grains: &[GrainInit], density: f64) -> Self {
        let mut p = Particles::default();
        for g in grains {
            let m = density * 4.0 / 3.0 * std::f64::consts::PI * g.radius.powi(3);
            let inertia = 0.4 * m * g.radius * g.radius;
            p.x.push(g.x);
            p.y.push(g.y);
            p.vx.push(g.vx);
            p.vy.push(g.vy);
            p.omega.push(g.omega);
            p.radius.push(g.radius);
            p.mass.push(m);
            p.inv_mass.push(if g.fixed { 0.0 } else { 1.0 / m });
            p.inv_inertia
                .push(if g.fixed { 0.0 } else { 1.0 / inertia });
            p.fx.push(0.0);
            p.fy.push(0.0);
            p.torque.push(0.0);
        }
        p
    }

    /// Number of grains.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// `true` when there are no grains.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// `true` for a grain that moves (not fixed).
    #[inline]
    pub fn is_mobile(&self, i: usize) -> bool {
        self.inv_mass[i] > 0.0
    }

    /// Kinetic energy of the mobile grains, ½mv² + ½Iω² summed (J).
    pub fn kinetic_energy(&self) -> f64 {
        (0..self.len())
            .filter(|&i| self.is_mobile(i))
            .map(|i| {
                let v2 = self.vx[i] * self.vx[i] + self.vy[i] * self.vy[i];
                0.5 * self.mass[i] * v2 + 0.5 * self.omega[i] * self.omega[i] / self.inv_inertia[i]
            })
            .sum()
    }

    /// The largest radius (0 without grains).
    pub fn max_radius(&self) -> f64 {
        self.radius.iter().fold(0.0, |a: f64, &r| a.max(r))
    }

    /// Number of mobile grains.
    pub fn mobile_count(&self) -> usize {
        (0..self.len()).filter(|&i| self.is_mobile(i)).count()
    }
}
