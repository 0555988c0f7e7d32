//! Hertz normal contact (docs/model.md §3).
//!
//! F_n = (4/3) E* √R* α^{3/2},  a = √(R* α),
//!
//! computed from the overlap α directly, never integrated, so that it cannot
//! drift. Its derivative dF_n/dα = 2 E* a is the tangent normal stiffness.

use crate::material::PairParams;
use crate::simd::sel;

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
    let (contact_radius, elastic) = hertz_lane(p.e_star, p.r_star, overlap);
    NormalForce {
        elastic,
        contact_radius,
    }
}

/// The one Hertz formula, for a pair of effective modulus `e_star` and radius `r_star`:
/// (a, F_n) = (√(R* α), (4/3) E* a α) for α > 0, (0, 0) otherwise (NaN too). Written with
/// selects, without a branch, so that the pair kernel runs it in SIMD lanes; [`hertz`] and
/// every boundary call it, so every contact has the same bits.
#[inline(always)]
pub fn hertz_lane(e_star: f64, r_star: f64, overlap: f64) -> (f64, f64) {
    let pos = overlap > 0.0;
    let a = (r_star * overlap).sqrt();
    // K α^{3/2} = (4/3)E*√R* α^{3/2} = (4/3)E* a α: one square root for both
    let elastic = (4.0 / 3.0) * e_star * a * overlap;
    (sel(pos, a, 0.0), sel(pos, elastic, 0.0))
}

/// Tangent normal stiffness dF_n/dα = 2 E* a (N/m).
#[inline]
pub fn hertz_stiffness(p: &PairParams, overlap: f64) -> f64 {
    2.0 * p.e_star * p.contact_radius(overlap)
}
