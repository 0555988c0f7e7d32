//! Cohesion: an attractive normal force between surfaces in contact, for grains with
//! surface energy (docs/contact-models.md, "Cohesion").
//!
//! `dmt` is Derjaguin, Muller & Toporov's model for small, stiff grains: the Hertz force
//! of the overlap less a constant pull-off force,
//!
//! F_n = F_Hertz(α) − F_c,  F_c = 2π w R*,  for α > 0 (no force apart: no range),
//!
//! with w the work of adhesion of the two surfaces (J/m², `material.surface_energy`;
//! w = 2γ for two surfaces of surface energy γ, LAMMPS's `cohesion` coefficient) and R*
//! the pair's effective radius (R_i on a wall). A pair pulled apart quasi-statically
//! separates at α → 0⁺ under the tension F_c: the pull-off force.
//!
//! With it the Coulomb limit of the tangential force and the rolling limit take the
//! compressive load F_n + 2 F_c = F_Hertz + F_c, as LAMMPS's granular models do for
//! `dmt` and `jkr` (the load that presses the asperities together, never negative).
//! The normal damping acts on the Hertz part with its no-attraction clamp, before the
//! pull-off is subtracted: F_n = max(F_Hertz − η v_n, 0) − F_c.

use serde::{Deserialize, Serialize};

/// A cohesion law with its parameter.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Cohesion {
    /// DMT: F_c = 2π w R* (module docs).
    Dmt {
        /// w, the work of adhesion (J/m²), ≥ 0.
        work: f64,
    },
}

impl Cohesion {
    /// κ with F_c = κ R* (N/m): 2π w for DMT.
    #[inline]
    pub fn per_radius(&self) -> f64 {
        match *self {
            Cohesion::Dmt { work } => 2.0 * std::f64::consts::PI * work,
        }
    }

    /// The pull-off force F_c of a contact of effective radius `r_star` (N).
    #[inline]
    pub fn pulloff(&self, r_star: f64) -> f64 {
        self.per_radius() * r_star
    }
}

/// The load of the Coulomb and rolling limits, F_Hertz + F_c = `damped` + κ R*, from the
/// damped Hertz force (exactly `damped` without cohesion: κ = 0 adds nothing, not even a
/// change of the sign of a zero). The pair kernel's lanes and every boundary call it.
#[inline(always)]
pub fn load(kappa: f64, damped: f64, r_star: f64) -> f64 {
    if kappa != 0.0 {
        damped + kappa * r_star
    } else {
        damped
    }
}

/// The normal force from the load: F_n = load − 2 F_c (the load itself without cohesion).
#[inline(always)]
pub fn force(kappa: f64, load: f64, r_star: f64) -> f64 {
    if kappa != 0.0 {
        load - 2.0 * kappa * r_star
    } else {
        load
    }
}

/// κ of an optional law (0 without one).
#[inline]
pub fn per_radius(c: Option<Cohesion>) -> f64 {
    c.map_or(0.0, |c| c.per_radius())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dmt_pulls_off_at_two_pi_w_r_star() {
        let c = Cohesion::Dmt { work: 0.05 };
        let r_star = 6.25e-4;
        let want = 2.0 * std::f64::consts::PI * 0.05 * r_star;
        assert!((c.pulloff(r_star) - want).abs() <= 1e-15 * want);
        assert_eq!(per_radius(None), 0.0);
    }
}
