//! `linear-coulomb`: a constant-stiffness tangential spring with a Coulomb cap.
//!
//! T ← clamp(T + k_t Δδ, −μN, μN).

use super::{coulomb, positive, TangentialForce, TangentialInput, TangentialLaw};

/// Where the constant tangential stiffness k_t comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LinearStiffness {
    /// A given k_t (N/m), the same for every contact.
    Fixed(f64),
    /// The Mindlin stiffness 8G*√(R* α_ref) at a reference overlap α_ref (m), per pair.
    HertzAtOverlap(f64),
}

/// The `linear-coulomb` law.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearCoulomb {
    /// Source of k_t.
    pub stiffness: LinearStiffness,
}

/// History of `linear-coulomb`: the tangential force alone.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LinearHistory {
    /// Tangential force T (N), signed like the displacement.
    pub force: f64,
}

impl LinearCoulomb {
    /// k_t for a pair (N/m).
    #[inline]
    pub fn stiffness(&self, input: &TangentialInput) -> f64 {
        match self.stiffness {
            LinearStiffness::Fixed(k) => k,
            LinearStiffness::HertzAtOverlap(alpha) => {
                8.0 * input.g_star * (input.r_star * alpha).sqrt()
            }
        }
    }
}

impl TangentialLaw for LinearCoulomb {
    type History = LinearHistory;
    const NAME: &'static str = "linear-coulomb";

    #[inline]
    fn update(&self, h: &mut LinearHistory, input: &TangentialInput) -> TangentialForce {
        let limit = input.friction * input.normal_force;
        if !positive(limit) {
            *h = LinearHistory::default();
            return TangentialForce::default();
        }
        let out = coulomb(h.force + self.stiffness(input) * input.displacement, limit);
        h.force = out.force;
        out
    }

    #[inline]
    fn force(h: &LinearHistory) -> f64 {
        h.force
    }
}
