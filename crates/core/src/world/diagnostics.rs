//! What a world reports about its state: kinetic energy, unbalanced force and
//! contacts for the stop rule, energies for the tests, and the first sign of a
//! numerical blow-up.

use super::World;
use crate::contact::tangential::TangentialLaw;
use serde::{Deserialize, Serialize};

/// Diagnostics of the current state.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Diagnostics {
    /// Kinetic energy (translation + rotation) of the mobile grains (J).
    pub kinetic_energy: f64,
    /// Mean kinetic energy per mobile grain divided by m g d of the mean grain; in a
    /// bi-periodic cell divided instead by p d² (p the servo's target, else the measured
    /// mean stress, d the mean diameter), the confining scale that works at g = 0.
    pub kinetic_per_grain_mgd: f64,
    /// Unbalanced force ratio: mean over mobile grains of |ΣF + m g| divided by the
    /// mean contact force magnitude (∞ with no contact).
    pub unbalanced_force_ratio: f64,
    /// Largest |ΣF + m g| / (m g) over mobile grains with two or more contacts.
    pub max_imbalance_mg: f64,
    /// Contacts in force (grain–grain and grain–floor).
    pub contacts: usize,
    /// A pressure-servoed cell's |p − p_t|/p_t (0 otherwise).
    pub pressure_error: f64,
}

/// What made a state unusable.
#[derive(Clone, Debug, PartialEq)]
pub enum Instability {
    /// A grain's position, velocity or angular velocity is NaN or infinite.
    NonFinite {
        /// The grain.
        grain: usize,
        /// Which quantity.
        quantity: &'static str,
    },
    /// Two bodies overlap by more than the safe fraction of the smaller radius.
    Overlap {
        /// The grain.
        grain: usize,
        /// The other grain, −1 for the floor, or −2 − k for wall k ([`crate::walls::wall_j`]).
        other: i64,
        /// Overlap / smaller radius.
        fraction: f64,
    },
}

impl<L: TangentialLaw> World<L> {
    /// Contacts (grain–grain and floor) of each grain at the last evaluation.
    pub fn contact_counts(&self) -> &[u32] {
        &self.contact_count
    }

    /// Elastic energy stored in the normal contacts, Σ (2/5) K α^{5/2} with
    /// K = (4/3)E*√R* (J). Tangential springs are not included.
    pub fn normal_elastic_energy(&self) -> f64 {
        let p = &self.particles;
        let mut u = 0.0;
        for (&(i, j), f) in self.pairs.keys.iter().zip(&self.pairs.force) {
            if f.active() {
                let (ri, rj) = (p.radius[i as usize], p.radius[j as usize]);
                let k = 4.0 / 3.0 * self.grain_pair.e_star * (ri * rj / (ri + rj)).sqrt();
                u += 0.4 * k * f.overlap.powf(2.5);
            }
        }
        if let Some(wp) = self.wall_pair {
            for (&i, f) in self.walls.keys.iter().zip(&self.walls.force) {
                let i = i as usize;
                if f.active() {
                    u += 0.4 * 4.0 / 3.0 * wp.e_star * p.radius[i].sqrt() * f.overlap.powf(2.5);
                }
            }
        }
        u
    }

    /// Gravitational potential energy Σ m g y of the mobile grains (J).
    pub fn gravity_energy(&self) -> f64 {
        let p = &self.particles;
        (0..p.len())
            .filter(|&i| p.is_mobile(i))
            .map(|i| p.mass[i] * self.domain.gravity * p.y[i])
            .sum()
    }

    /// The first sign of a numerical blow-up, if any: a non-finite grain state, or
    /// an overlap beyond `max_overlap` × the smaller radius (a sound Hertz contact
    /// stays below a few per cent).
    pub fn check_stability(&self, max_overlap: f64) -> Result<(), Instability> {
        let p = &self.particles;
        for i in 0..p.len() {
            for (quantity, v) in [
                ("x", p.x[i]),
                ("y", p.y[i]),
                ("vx", p.vx[i]),
                ("vy", p.vy[i]),
                ("omega", p.omega[i]),
            ] {
                if !v.is_finite() {
                    return Err(Instability::NonFinite { grain: i, quantity });
                }
            }
        }
        for (&(i, j), f) in self.pairs.keys.iter().zip(&self.pairs.force) {
            let r = p.radius[i as usize].min(p.radius[j as usize]);
            if f.overlap > max_overlap * r {
                return Err(Instability::Overlap {
                    grain: i as usize,
                    other: j as i64,
                    fraction: f.overlap / r,
                });
            }
        }
        for (&i, f) in self.walls.keys.iter().zip(&self.walls.force) {
            let i = i as usize;
            if f.overlap > max_overlap * p.radius[i] {
                return Err(Instability::Overlap {
                    grain: i,
                    other: -1,
                    fraction: f.overlap / p.radius[i],
                });
            }
        }
        for (k, i, f) in self.boundaries.touching() {
            if f.overlap > max_overlap * p.radius[i] {
                return Err(Instability::Overlap {
                    grain: i,
                    other: crate::walls::wall_j(k),
                    fraction: f.overlap / p.radius[i],
                });
            }
        }
        Ok(())
    }

    /// Kinetic energy, unbalanced force ratio and contact count of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        let p = &self.particles;
        let g = self.domain.gravity;
        let mobile = p.mobile_count().max(1) as f64;
        let ke = p.kinetic_energy();
        let (mut m_sum, mut d_sum) = (0.0, 0.0);
        let (mut net_sum, mut worst) = (0.0_f64, 0.0_f64);
        for i in 0..p.len() {
            if !p.is_mobile(i) {
                continue;
            }
            m_sum += p.mass[i];
            d_sum += 2.0 * p.radius[i];
            let (fx, fy) = match &self.undamped {
                Some(u) => (u[0][i], u[1][i]),
                None => (p.fx[i], p.fy[i]),
            };
            let fy = fy - p.mass[i] * g;
            let net = (fx * fx + fy * fy).sqrt();
            net_sum += net;
            if self.contact_count.get(i).copied().unwrap_or(0) >= 2 && g > 0.0 {
                worst = worst.max(net / (p.mass[i] * g));
            }
        }
        let (mut fsum, mut nc) = (0.0, 0usize);
        let walls = &self.boundaries.contacts.force;
        for f in self
            .pairs
            .force
            .iter()
            .chain(&self.walls.force)
            .chain(walls)
        {
            if f.active() {
                fsum += (f.fn_ * f.fn_ + f.ft * f.ft).sqrt();
                nc += 1;
            }
        }
        let d_mean = d_sum / mobile;
        let (mgd, pressure_error) = match (self.domain.height, self.cell) {
            (Some(_), cell) => {
                let (p, err) = match cell.and_then(|c| c.drive) {
                    Some(crate::cell::CellDrive::Pressure { target, .. }) => {
                        let p = self.cell_response().pressure;
                        (target, ((p - target) / target).abs())
                    }
                    _ => (self.cell_stress().pressure(), 0.0),
                };
                (p.max(f64::MIN_POSITIVE) * d_mean * d_mean, err)
            }
            (None, _) => ((m_sum / mobile) * g.max(f64::MIN_POSITIVE) * d_mean, 0.0),
        };
        Diagnostics {
            kinetic_energy: ke,
            kinetic_per_grain_mgd: ke / mobile / mgd,
            unbalanced_force_ratio: if nc > 0 && fsum > 0.0 {
                (net_sum / mobile) / (fsum / nc as f64)
            } else {
                f64::INFINITY
            },
            max_imbalance_mg: worst,
            contacts: nc,
            pressure_error,
        }
    }
}
