//! Tangential contact laws (docs/model.md §4), selectable by name.
//!
//! In 2D the tangential direction is t = n rotated by +90°, so the tangential
//! force is a scalar T along t and the spring never needs re-projection. Each
//! law advances its own per-contact history by one increment of relative
//! tangential displacement Δδ (of j relative to i at the contact point, along
//! t) and returns T, **signed like the displacement** (an elastic spring gives
//! T = k δ). The force of i on j along t is therefore −T.
//!
//! | name | law | history |
//! |---|---|---|
//! | `mindlin-deresiewicz` | Thornton's incremental M-D scheme, micro-slip and memory | [`MdHistory`], 40 bytes |
//! | `mindlin-deresiewicz-exact` | MDR spring row (Popov & Heß): exact for any N(t), δ(t) | [`ExactHistory`], 280 bytes |
//! | `mindlin-no-slip` | k_t = 8G*a, Coulomb cap, T ← T·a/a_prev on unloading | [`NoSlipHistory`], 16 bytes |
//! | `linear-coulomb` | constant k_t, Coulomb cap | [`LinearHistory`], 8 bytes |
//!
//! Every law obeys |T| ≤ μN, gives T = 0 for μ = 0 or N = 0 (a contact that
//! just opened resets its history), and never produces NaN for α ≥ 0.

mod batch;
mod linear_coulomb;
mod md_step;
mod mindlin_deresiewicz;
mod mindlin_deresiewicz_exact;
mod mindlin_no_slip;

pub use batch::{update_each, BatchScratch, Isa, TangentialBatch, LANES};
pub use linear_coulomb::{LinearCoulomb, LinearHistory, LinearStiffness};
pub use mindlin_deresiewicz::{Branch, MdHistory, MindlinDeresiewicz};
pub use mindlin_deresiewicz_exact::{ExactHistory, MindlinDeresiewiczExact, MAX_POINTS};
pub use mindlin_no_slip::{MindlinNoSlip, NoSlipHistory};

/// What a tangential law needs from the contact at this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentialInput {
    /// Elastic normal force N at the end of the step (N), ≥ 0.
    pub normal_force: f64,
    /// Contact radius a = √(R* α) at the end of the step (m).
    pub contact_radius: f64,
    /// Effective shear modulus G* of the pair (Pa).
    pub g_star: f64,
    /// Effective radius R* of the pair (m).
    pub r_star: f64,
    /// Friction coefficient μ of the pair.
    pub friction: f64,
    /// Increment Δδ = v_t Δt of relative tangential displacement (m).
    pub displacement: f64,
}

impl TangentialInput {
    /// The input for pair `p` at normal state `nf` with displacement increment `displacement`.
    #[inline]
    pub fn new(p: &crate::PairParams, nf: &crate::NormalForce, displacement: f64) -> Self {
        TangentialInput {
            normal_force: nf.elastic,
            contact_radius: nf.contact_radius,
            g_star: p.g_star,
            r_star: p.r_star,
            friction: p.friction,
            displacement,
        }
    }
}

/// Result of one tangential update.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TangentialForce {
    /// Tangential force T (N), signed like the displacement.
    pub force: f64,
    /// `true` when the contact slides: |T| = μN.
    pub sliding: bool,
}

/// A tangential contact law with its per-contact history.
///
/// Implementations are small `Copy` parameter sets; the engine is generic over
/// the law, so the call is static and inlined and the history has exact size.
pub trait TangentialLaw: Copy + Send + Sync + std::fmt::Debug + 'static {
    /// Per-contact memory; `Default` is a fresh (virgin) contact.
    type History: Copy
        + Default
        + Send
        + Sync
        + PartialEq
        + std::fmt::Debug
        + serde::Serialize
        + serde::de::DeserializeOwned;

    /// The law's name as used in configuration files.
    const NAME: &'static str;

    /// Advances `h` by one increment and returns the new tangential force.
    fn update(&self, h: &mut Self::History, input: &TangentialInput) -> TangentialForce;

    /// Advances every contact of `batch` (contact k updates `h[batch.index[k]]`),
    /// writing T and the sliding flag into the batch. The default calls
    /// [`update`](Self::update) per contact; an override must give the same bits.
    fn update_batch(&self, h: &mut [Self::History], batch: &mut TangentialBatch<'_>) {
        update_each(self, h, batch)
    }

    /// The tangential force T stored in a history (N).
    fn force(h: &Self::History) -> f64;
}

/// Clamps `t` to the Coulomb limit ±`limit` (limit = μN ≥ 0).
#[inline]
pub(crate) fn coulomb(t: f64, limit: f64) -> TangentialForce {
    if t >= limit {
        TangentialForce {
            force: limit,
            sliding: true,
        }
    } else if t <= -limit {
        TangentialForce {
            force: -limit,
            sliding: true,
        }
    } else {
        TangentialForce {
            force: t,
            sliding: false,
        }
    }
}

/// `x > 0`, false for NaN: the guard every law applies to μN and a.
#[inline]
pub(crate) fn positive(x: f64) -> bool {
    x > 0.0
}
