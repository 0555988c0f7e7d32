//! Rolling resistance: a moment at each contact that opposes the relative rotation of
//! the two bodies, the way DEM gives round grains some of the resistance of angular
//! ones (docs/contact-models.md, "Rolling resistance").
//!
//! `epsd` is the elastic–plastic spring–dashpot model, type C of Ai, Chen, Rotter &
//! Ooi (2011), with the limit and the rescaling of LAMMPS's `rolling sds`. In 2D with
//! rotations about z the relative rolling of bodies i and j is one angle, increment
//! Δθ_r = (ω_i − ω_j) Δt (ω_j = 0 for a wall, the floor or a driven disc, which do not
//! turn), and the moment on i is a scalar M_r (on j: −M_r):
//!
//! * spring, incremental: M_k ← M_k − k_r Δθ_r, with k_r = 2.25 μ_r² R_r² k_n and
//!   k_n = 2 E* a Hertz's normal stiffness dF_n/dα at the contact radius a = √(R* α);
//! * dashpot: M_d = −C_r (ω_i − ω_j), C_r = η_r · 2 √(I_r k_r), with η_r the damping
//!   ratio (`contact.rolling_damping`) and I_r the equivalent inertia
//!   1/I_r = 1/(I_i + m_i R_i²) + 1/(I_j + m_j R_j²) (the second term 0 for a wall or a
//!   fixed grain);
//! * limit: M_r = M_k + M_d, and when |M_r| > M_max = μ_r R_r F_n the moment is
//!   M_max sgn(M_r) and the spring is set to M_k = M_r − M_d (LAMMPS's rescaling).
//!
//! R_r = R* (R_i on a wall) and F_n is the contact's normal force, damping included,
//! the same N the tangential law's Coulomb limit uses (LAMMPS caps with |F_n,total|).
//! k_r ∝ μ_r² keeps the rolling spring softer than the normal one for any μ_r < 0.5
//! (k_r / (R_r² k_n) = 2.25 μ_r²), so the time step chosen for the normal contact
//! resolves it. A contact that opens forgets its history.

use serde::{Deserialize, Serialize};

/// A rolling-resistance law with its parameters (the per-pair μ_r is the pair's).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Rolling {
    /// Ai et al.'s type C, as LAMMPS's `rolling sds` (module docs).
    Epsd {
        /// η_r, the dashpot's fraction of critical damping (dimensionless, ≥ 0).
        damping_ratio: f64,
    },
}

/// The per-contact memory of the rolling law (16 bytes).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RollingHistory {
    /// The spring's moment M_k on body i (N m).
    pub spring: f64,
    /// The moment M_r applied to body i at the last evaluation (N m), 0 when not touching.
    pub moment: f64,
}

/// What the rolling law needs from one contact at this step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RollingInput {
    /// μ_r of the pair.
    pub friction: f64,
    /// R_r (m): R* for two grains, R_i on a wall.
    pub radius: f64,
    /// Normal force F_n (N), damping included; ≤ 0 releases the contact.
    pub normal_force: f64,
    /// Hertz's normal stiffness k_n = 2 E* a (N/m).
    pub normal_stiffness: f64,
    /// 1/I_r (1/(kg m²)).
    pub inv_inertia: f64,
    /// ω_i − ω_j (rad/s).
    pub relative_spin: f64,
    /// Δt (s).
    pub dt: f64,
}

impl Rolling {
    /// Advances `h` by one step and returns the moment M_r on body i (N m).
    #[inline]
    pub fn update(&self, h: &mut RollingHistory, c: &RollingInput) -> f64 {
        let Rolling::Epsd { damping_ratio } = *self;
        let limit = c.friction * c.radius * c.normal_force;
        // `!(limit > 0)` is also NaN: no moment, no memory
        #[allow(clippy::neg_cmp_op_on_partial_ord)]
        if !(limit > 0.0) {
            *h = RollingHistory::default();
            return 0.0;
        }
        let k_r = 2.25 * c.friction * c.friction * c.radius * c.radius * c.normal_stiffness;
        let spring = h.spring - k_r * c.relative_spin * c.dt;
        let c_r = if c.inv_inertia > 0.0 {
            damping_ratio * 2.0 * (k_r / c.inv_inertia).sqrt()
        } else {
            0.0
        };
        let dashpot = -c_r * c.relative_spin;
        let total = spring + dashpot;
        let (moment, spring) = if total > limit {
            (limit, limit - dashpot)
        } else if total < -limit {
            (-limit, -limit - dashpot)
        } else {
            (total, spring)
        };
        *h = RollingHistory { spring, moment };
        moment
    }

    /// The largest moment the contact can carry, M_max = μ_r R_r F_n (N m).
    pub fn limit(c: &RollingInput) -> f64 {
        (c.friction * c.radius * c.normal_force).max(0.0)
    }
}

/// 1/(I + m R²) of a body with inverse inertia `inv_inertia` (0 for a fixed body), mass
/// `mass` and radius `radius`: its term of 1/I_r.
#[inline]
pub fn inverse_rolling_inertia(inv_inertia: f64, mass: f64, radius: f64) -> f64 {
    inv_inertia / (1.0 + mass * radius * radius * inv_inertia)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(spin: f64) -> RollingInput {
        RollingInput {
            friction: 0.1,
            radius: 1e-3,
            normal_force: 2.0,
            normal_stiffness: 4e5,
            inv_inertia: 1e9,
            relative_spin: spin,
            dt: 1e-6,
        }
    }

    const UNDAMPED: Rolling = Rolling::Epsd { damping_ratio: 0.0 };

    #[test]
    fn the_spring_gives_k_r_times_the_angle() {
        // k_r = 2.25 · 0.01 · 1e-6 · 4e5 = 9e-3 N m/rad; θ = 10 steps of 1e-6 s at 1 rad/s
        let mut h = RollingHistory::default();
        let mut m = 0.0;
        for _ in 0..10 {
            m = UNDAMPED.update(&mut h, &input(1.0));
        }
        let want = -9e-3 * 1e-5;
        assert!((m - want).abs() <= 1e-12 * want.abs(), "{m} vs {want}");
        assert_eq!(h.moment, m);
    }

    #[test]
    fn the_moment_saturates_at_mu_r_r_f_n_and_the_spring_unloads_from_there() {
        let mut h = RollingHistory::default();
        let c = RollingInput {
            dt: 1.0,
            ..input(1.0)
        };
        let limit = Rolling::limit(&c);
        assert!((limit - 2e-4).abs() < 1e-18);
        assert_eq!(UNDAMPED.update(&mut h, &c), -limit);
        assert_eq!(h.spring, -limit);
        // turning back by a small angle unloads elastically from the limit
        let back = RollingInput {
            dt: 1e-3,
            ..input(-1.0)
        };
        let m = UNDAMPED.update(&mut h, &back);
        assert!((m - (-limit + 9e-3 * 1e-3)).abs() < 1e-15, "{m}");
    }

    #[test]
    fn the_dashpot_is_critical_damping_times_the_ratio_and_counts_in_the_limit() {
        let law = Rolling::Epsd { damping_ratio: 0.3 };
        let mut h = RollingHistory::default();
        let c = RollingInput {
            dt: 0.0,
            ..input(1e-3)
        };
        let c_r = 0.3 * 2.0 * (9e-3f64 / 1e9).sqrt();
        let m = law.update(&mut h, &c);
        assert!((m + c_r * 1e-3).abs() < 1e-18, "{m}");
        assert_eq!(h.spring, 0.0);
        // a fast spin: the dashpot alone exceeds the limit, the spring takes the rest
        let fast = RollingInput {
            dt: 0.0,
            ..input(1e5)
        };
        let m = law.update(&mut h, &fast);
        assert_eq!(m, -Rolling::limit(&fast));
        assert!((h.spring - (-2e-4 + c_r * 1e5)).abs() < 1e-15);
    }

    #[test]
    fn an_open_or_frictionless_contact_has_no_moment_and_forgets() {
        for c in [
            RollingInput {
                normal_force: 0.0,
                ..input(1.0)
            },
            RollingInput {
                normal_force: -1.0,
                ..input(1.0)
            },
            RollingInput {
                friction: 0.0,
                ..input(1.0)
            },
            RollingInput {
                normal_force: f64::NAN,
                ..input(1.0)
            },
        ] {
            let mut h = RollingHistory {
                spring: 1.0,
                moment: 1.0,
            };
            assert_eq!(UNDAMPED.update(&mut h, &c), 0.0);
            assert_eq!(h, RollingHistory::default());
        }
    }

    #[test]
    fn the_inverse_inertia_of_a_sphere_is_that_of_its_contact_point() {
        // I = (2/5) m R²: 1/(I + m R²) = 1/((7/5) m R²)
        let (m, r) = (2.0, 0.5);
        let inv_i = 1.0 / (0.4 * m * r * r);
        let got = inverse_rolling_inertia(inv_i, m, r);
        assert!((got - 1.0 / (1.4 * m * r * r)).abs() < 1e-14);
        assert_eq!(inverse_rolling_inertia(0.0, m, r), 0.0);
    }
}
