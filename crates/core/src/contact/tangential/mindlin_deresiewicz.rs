//! `mindlin-deresiewicz`: Thornton's incremental Mindlin–Deresiewicz scheme
//! (Thornton & Yin 1991; Thornton, Cummins & Cleary 2011), physics.md §4.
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
//! At constant N this integrates the closed forms of physics.md §4, e.g.
//! loading T = μN[1 − (1 − δ/δ_s)^{3/2}] with δ_s = 3μN/(16 G* a).
//!
//! Choices where the literature is silent: θ³ is clamped to [0, 1] before the
//! cube root, and T*, T** are kept within ±μN.

use super::{coulomb, positive, TangentialForce, TangentialInput, TangentialLaw};

/// The `mindlin-deresiewicz` law (no parameters beyond the pair's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MindlinDeresiewicz;

/// Which branch of the hysteresis loop a contact is on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[repr(u8)]
pub enum Branch {
    /// k = 0: loading (virgin curve), |T| growing in the loading direction.
    #[default]
    Loading = 0,
    /// k = 1: unloading from the turning point T*.
    Unloading = 1,
    /// k = 2: reloading from the turning point T**.
    Reloading = 2,
}

/// History of one `mindlin-deresiewicz` contact: 4 × f64 + 2 bytes, 40 bytes with alignment.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MdHistory {
    /// Tangential force T (N), in the global t frame, signed like the displacement.
    pub force: f64,
    /// Turning point T* (loading → unloading), in the loading frame (N).
    pub t_star: f64,
    /// Turning point T** (unloading → reloading), in the loading frame (N).
    pub t_2star: f64,
    /// Elastic normal force N at the previous step (N), for ΔN.
    pub normal_prev: f64,
    /// Current branch k.
    pub branch: Branch,
    /// Loading direction in the global frame: +1, −1, or 0 for a virgin contact with T = 0.
    pub direction: i8,
}

impl TangentialLaw for MindlinDeresiewicz {
    type History = MdHistory;
    const NAME: &'static str = "mindlin-deresiewicz";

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

    #[inline]
    fn force(h: &MdHistory) -> f64 {
        h.force
    }
}

/// Cube root of x ∈ [0, 1], within a few ulp of `f64::cbrt`, without a libm call.
///
/// An exponent-division bit trick gives a first guess within ~6 %; three Halley
/// steps y ← y (y³ + 2x)/(2y³ + x) (cubic convergence) then reach full double
/// precision. Pure arithmetic, hence the same bits on every machine; the libm
/// call it replaces was 21 % of a pile's step time.
#[inline]
pub fn cbrt_unit(x: f64) -> f64 {
    if x <= 0.0 {
        return 0.0;
    }
    // a third of the exponent, bias kept: bits(x^{1/3}) ≈ (bits(x) + 2 B)/3, B = bits(1.0)
    const B: u64 = 0x3FF0_0000_0000_0000;
    let mut y = f64::from_bits((x.to_bits() + 2 * B) / 3);
    for _ in 0..3 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cbrt_unit_matches_std() {
        let mut worst: f64 = 0.0;
        for k in 0..=100_000 {
            let x = (k as f64 / 100_000.0).powi(3) * 0.999 + 1e-300 * (k % 7) as f64;
            let (a, b) = (cbrt_unit(x), x.cbrt());
            worst = worst.max((a - b).abs() / b.max(f64::MIN_POSITIVE));
        }
        assert!(worst < 5e-16, "worst relative error {worst:e}");
        assert_eq!(cbrt_unit(0.0), 0.0);
        assert_eq!(cbrt_unit(1.0), 1.0);
    }

    #[test]
    fn history_is_forty_bytes() {
        assert_eq!(std::mem::size_of::<MdHistory>(), 40);
    }
}
