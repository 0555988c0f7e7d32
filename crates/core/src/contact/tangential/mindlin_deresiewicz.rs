//! `mindlin-deresiewicz`: Thornton's incremental Mindlin–Deresiewicz scheme
//! (Thornton & Yin 1991; Thornton, Cummins & Cleary 2011), docs/model.md §4.
//!
//! In the frame where the current loading direction is positive,
//!
//! ΔT = 8 G* a θ_k Δδ + (−1)^k μ ΔN (1 − θ_k),  k = 0 loading, 1 unloading, 2 reloading,
//!
//! * loading:   θ³ = 1 − (T + μΔN)/(μN)
//! * unloading: θ³ = 1 − (T* − T + 2μΔN)/(2μN)
//! * reloading: θ³ = 1 − (T − T** + 2μΔN)/(2μN)
//! * θ = 1 (no micro-slip) when the elastic trial increment |8G*a Δδ| < μΔN,
//! * T* ← T* + μΔN and T** ← T** − μΔN every step, and |T| ≤ μN.
//!
//! T* and T** are the forces at the last reversals loading→unloading and
//! unloading→reloading. Branch changes:
//!
//! * a reversal of Δδ switches loading→unloading (T* ← T), unloading→reloading
//!   (T** ← T) or reloading→unloading (T* ← T);
//! * reloading that reaches T* rejoins the loading curve (Masing memory rule);
//! * unloading that passes −T* (T* > 0) becomes loading in the other direction;
//! * gross sliding (|T| = μN) erases the memory: loading in the sliding direction.
//!
//! At constant N this integrates the closed forms of docs/model.md §4, e.g.
//! loading T = μN[1 − (1 − δ/δ_s)^{3/2}] with δ_s = 3μN/(16 G* a).
//!
//! Choices where the literature is silent: θ³ is clamped to [0, 1] before the
//! cube root, and T*, T** are kept within ±μN.
//!
//! **Where it is approximate** (measured against the MDR oracle of
//! `tests/common/mdr.rs`, `tests/md_deviation.rs`; `mindlin-deresiewicz-exact`
//! is within 1 % everywhere):
//!
//! * a stuck contact whose N falls: the traction released at the shrinking edge
//!   is a share μΔN(1 − θ), not the traction that edge carried. Oblique elastic
//!   impacts of an alumina sphere on a rigid wall (Chung & Ooi 2011, Test 4,
//!   3.9 m/s, μ = 0.092), relative deviation of the tangential restitution e_t
//!   and of the rebound spin: 1° 14 % / 51 %, 2° 12 % / 44 %, 5° 7.4 % / 21 %,
//!   10° 1.7 % / 3.1 %, 15° 0.20 % / 0.29 %, 20°–25° ≤ 0.04 %, and from 30°
//!   (gross sliding throughout) rounding only;
//! * nested reversals: one pair of turning points (T*, T**) is remembered, not
//!   the stack of Masing loops, so a reversal inside an inner loop follows the
//!   wrong branch — up to 8.9 % of μN on random constant-N reversal histories;
//! * histories mixing both: up to 4.2 % (oblique load, unload while stuck,
//!   reversal), 9.9 % (N and δ varying together), 13.6 % (random) of μN_max;
//! * **vibration ratchets T away**: a contact at T ≈ 0.6 μN whose N oscillates
//!   by ±1 % with δ held loses T to 0.003 μN in 20 000 steps (each fall of N
//!   takes μΔN(1 − θ) off T, no rise gives it back since θ = 1 then), and at
//!   constant N with δ jittering by ±2e-3 δ_s per step T falls to 0.06 μN (a
//!   reload reaching the last turning point rejoins the soft virgin curve, not
//!   the outer loop); the MDR row keeps 0.59 and 0.50 μN. Settling piles
//!   vibrate like this, so this scheme may under-state the tangential forces
//!   of a static pile. What the scheme changes in static piles, beside the
//!   other laws and the seed scatter (3000 grains, 3 seeds; and a 15-seed check
//!   of a suspected flat θ slope at 1500 grains, which was a seed effect), is
//!   measured in docs/laws.md.
//!
//! It is exact (to step error) for one loading–unloading–reloading loop at
//! constant N, for monotonic oblique loading with ΔT/ΔN < μ, and in gross sliding.

use super::md_step::cbrt_unit;
pub use super::md_step::{Branch, MdHistory};
use super::{coulomb, positive, TangentialBatch, TangentialForce, TangentialInput, TangentialLaw};

/// The `mindlin-deresiewicz` law (no parameters beyond the pair's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MindlinDeresiewicz;
impl TangentialLaw for MindlinDeresiewicz {
    type History = MdHistory;
    const NAME: &'static str = "mindlin-deresiewicz";

    /// The scheme branch by branch (the fastest form contact by contact); the
    /// batch update runs the branch-free `advance` instead, with the same bits.
    #[inline]
    fn update(&self, h: &mut MdHistory, input: &TangentialInput) -> TangentialForce {
        let n = input.normal_force;
        let a = input.contact_radius;
        let mu_n = input.friction * n;
        if !positive(mu_n) || !positive(a) {
            // μ = 0, an open contact or non-finite input: no tangential force, fresh memory
            // (keeping N so that ΔN stays right if the contact carries on).
            *h = MdHistory {
                normal_prev: if n.is_finite() { n.max(0.0) } else { 0.0 },
                ..MdHistory::default()
            };
            return TangentialForce::default();
        }
        let mu_dn = input.friction * (n - h.normal_prev);
        h.normal_prev = n;

        if h.direction == 0 {
            if input.displacement == 0.0 {
                // a virgin contact carries no tangential force and no memory
                *h = MdHistory {
                    normal_prev: n,
                    ..MdHistory::default()
                };
                return TangentialForce::default();
            }
            h.direction = if input.displacement > 0.0 { 1 } else { -1 };
            h.branch = Branch::Loading;
            h.t_star = 0.0;
            h.t_2star = 0.0;
        }
        let mut s = f64::from(h.direction);
        let mut t = s * h.force;
        let dd = s * input.displacement;

        // Turning points follow the normal load.
        h.t_star = (h.t_star + mu_dn).clamp(-mu_n, mu_n);
        h.t_2star = (h.t_2star - mu_dn).clamp(-mu_n, mu_n);

        // Reversals of the displacement.
        match h.branch {
            Branch::Loading if dd < 0.0 => {
                h.t_star = t;
                h.branch = Branch::Unloading;
            }
            Branch::Unloading if dd > 0.0 => {
                h.t_2star = t;
                h.branch = Branch::Reloading;
            }
            Branch::Reloading if dd < 0.0 => {
                h.t_star = t;
                h.branch = Branch::Unloading;
            }
            _ => {}
        }

        let kt = 8.0 * input.g_star * a;
        let trial = kt * dd;
        let dt = if trial.abs() < mu_dn {
            trial
        } else {
            let inv = 1.0 / mu_n;
            let (theta3, sign) = match h.branch {
                Branch::Loading => (1.0 - (t + mu_dn) * inv, 1.0),
                Branch::Unloading => (1.0 - (h.t_star - t + 2.0 * mu_dn) * (0.5 * inv), -1.0),
                Branch::Reloading => (1.0 - (t - h.t_2star + 2.0 * mu_dn) * (0.5 * inv), 1.0),
            };
            let theta = cbrt_unit(theta3.clamp(0.0, 1.0));
            kt * theta * dd + sign * mu_dn * (1.0 - theta)
        };
        t += dt;

        match h.branch {
            Branch::Reloading if t >= h.t_star => h.branch = Branch::Loading,
            Branch::Unloading if h.t_star > 0.0 && t <= -h.t_star => {
                s = -s;
                t = -t;
                h.branch = Branch::Loading;
            }
            Branch::Loading if t < 0.0 => {
                s = -s;
                t = -t;
            }
            _ => {}
        }

        let out = coulomb(t, mu_n);
        if out.sliding {
            // Gross sliding: the memory is wiped; the contact loads in the sliding direction.
            h.branch = Branch::Loading;
            if out.force < 0.0 {
                s = -s;
            }
            h.force = s * mu_n;
        } else {
            h.force = s * out.force;
        }
        h.direction = if s > 0.0 { 1 } else { -1 };
        TangentialForce {
            force: h.force,
            sliding: out.sliding,
        }
    }

    fn update_batch(&self, h: &mut [MdHistory], batch: &mut TangentialBatch<'_>) {
        super::batch::md_update_batch(h, batch);
    }

    #[inline]
    fn force(h: &MdHistory) -> f64 {
        h.force
    }
}
