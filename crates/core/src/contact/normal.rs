//! Hertz normal contact (docs/model.md §3).
//!
//! F_n = (4/3) E* √R* α^{3/2},  a = √(R* α),
//!
//! computed from the overlap α directly, never integrated, so that it cannot
//! drift. Its derivative dF_n/dα = 2 E* a is the tangent normal stiffness.

use crate::material::PairParams;

/// Elastic normal force and contact radius at one overlap.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct NormalForce {
    /// Elastic (Hertz) normal force N ≥ 0 (N), repulsive.
    pub elastic: f64,
    /// Contact radius a = √(R* α) (m).
    pub contact_radius: f64,
}

/// Hertz normal force at overlap `overlap` = α (m): F_n = (4/3)E*√R* α^{3/2}.
///
/// No tensile force: α ≤ 0 (or NaN) gives zero force and zero contact radius.
///
/// ```
/// use forcechain_core::{hertz, Material, PairParams};
/// let p = PairParams::identical_spheres(0.01, Material::PAPER_SAND);
/// let f = hertz(&p, 1e-5);
/// let expected = 4.0 / 3.0 * p.e_star * p.r_star.sqrt() * 1e-5_f64.powf(1.5);
/// assert!((f.elastic - expected).abs() < 1e-12 * expected);
/// assert_eq!(hertz(&p, -1e-6).elastic, 0.0);
/// ```
#[inline]
pub fn hertz(p: &PairParams, overlap: f64) -> NormalForce {
    if overlap > 0.0 {
        let a = (p.r_star * overlap).sqrt();
        NormalForce {
            // K α^{3/2} = (4/3)E*√R* α^{3/2} = (4/3)E* a α: one square root for both
            elastic: (4.0 / 3.0) * p.e_star * a * overlap,
            contact_radius: a,
        }
    } else {
        NormalForce::default()
    }
}

/// Tangent normal stiffness dF_n/dα = 2 E* a (N/m).
#[inline]
pub fn hertz_stiffness(p: &PairParams, overlap: f64) -> f64 {
    2.0 * p.e_star * p.contact_radius(overlap)
}
