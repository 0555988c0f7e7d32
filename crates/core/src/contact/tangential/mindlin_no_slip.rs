//! `mindlin-no-slip`: Mindlin's no-slip stiffness with a Coulomb cap, and
//! the unloading rescale of Thornton et al. (2013) (LAMMPS `mindlin_rescale`).
//!
//! T ← T · a/a_prev when the contact radius shrinks (a < a_prev), then
//! T ← clamp(T + 8 G* a Δδ, −μN, μN).

use super::{coulomb, positive, TangentialForce, TangentialInput, TangentialLaw};

/// The `mindlin-no-slip` law (no parameters beyond the pair's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MindlinNoSlip;

/// History of `mindlin-no-slip`.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NoSlipHistory {
    /// Tangential force T (N), signed like the displacement.
    pub force: f64,
    /// Contact radius a at the previous step (m), for the unloading rescale.
    pub radius_prev: f64,
}

impl TangentialLaw for MindlinNoSlip {
    type History = NoSlipHistory;
    const NAME: &'static str = "mindlin-no-slip";

    #[inline]
    fn update(&self, h: &mut NoSlipHistory, input: &TangentialInput) -> TangentialForce {
        let a = input.contact_radius;
        let limit = input.friction * input.normal_force;
        if !positive(limit) || !positive(a) {
            *h = NoSlipHistory {
                force: 0.0,
                radius_prev: a.max(0.0),
            };
            return TangentialForce::default();
        }
        let mut t = h.force;
        if a < h.radius_prev {
            t *= a / h.radius_prev;
        }
        let out = coulomb(t + 8.0 * input.g_star * a * input.displacement, limit);
        *h = NoSlipHistory {
            force: out.force,
            radius_prev: a,
        };
        out
    }

    #[inline]
    fn force(h: &NoSlipHistory) -> f64 {
        h.force
    }
}
