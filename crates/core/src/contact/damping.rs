//! Normal damping (docs/model.md §3).
//!
//! Viscous damping of Tsuji et al. (1992): F_d = −η_n v_n with
//! η_n = α_T(e) √(2 m* (4/3) E* a), a = √(R* α), where
//!
//! α_T(e) = 1.2728 − 4.2783e + 11.087e² − 22.348e³ + 27.467e⁴ − 18.022e⁵ + 4.8218e⁶
//!
//! makes a Hertz collision end with coefficient of restitution ≈ e, whatever
//! the impact speed. The total normal force F_n + F_d is clamped at zero: no
//! attraction.
//!
//! **The factor 2 under the root.** Tsuji's α_T is defined with the mass of one
//! of two equal particles, m = 2m*. docs/model.md §3 (and LAMMPS up to 2022, the
//! Debian build of the peer) writes √(m* …) instead; with it a requested e = 0.5
//! gives a measured 0.646 and e = 0.3 gives 0.503 (tests/hertz_impact.rs measured
//! this). With √2, as current LAMMPS (`damping tsuji` multiplies by √2 "for the
//! effective mass convention"), the measured e is within 3 % of the requested one.
//! [`NormalDamping::TsujiReducedMass`] keeps the old convention for side-by-side
//! comparisons with LAMMPS 2022.
//!
//! **No attraction changes e.** Tsuji's polynomial was fitted to a collision in
//! which the damped force may pull at the end of the impact. With the clamp
//! F_n + F_d ≥ 0 that docs/model.md §3 requires, the grains separate earlier and
//! faster: the polynomial's α_T(0.3) then gives e = 0.397, α_T(0.5) gives 0.550
//! (measured). [`NormalDamping::from_restitution`] therefore solves for the α
//! that gives exactly the requested e *with* the clamp, by bisection on the
//! dimensionless collision x'' = −x^{3/2} − √2 α x^{1/4} x' (x(0) = 0, x'(0) = 1,
//! force clamped ≥ 0), which holds for every material, size and speed.

use crate::material::PairParams;
use crate::simd::sel;

/// How the normal contact dissipates energy.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum NormalDamping {
    /// Purely elastic normal contact.
    None,
    /// Tsuji viscous damping with prefactor α_T(e) (see [`tsuji_alpha`]), η = α_T √(2m*·(4/3)E*a).
    Tsuji {
        /// α_T(e), dimensionless.
        alpha: f64,
    },
    /// As LAMMPS 2022 `damping tsuji`: η = α_T √(m*·(4/3)E*a), weaker by √2 than [`NormalDamping::Tsuji`].
    TsujiReducedMass {
        /// α_T(e), dimensionless.
        alpha: f64,
    },
}

impl NormalDamping {
    /// Tsuji-form damping that gives coefficient of restitution `e` ∈ (0, 1] with the
    /// no-attraction clamp (see the module notes); e ≥ 1 gives [`NormalDamping::None`].
    pub fn from_restitution(e: f64) -> Self {
        if e >= 1.0 {
            NormalDamping::None
        } else {
            NormalDamping::Tsuji {
                alpha: clamped_restitution_alpha(e),
            }
        }
    }

    /// Damping coefficient η_n = α_T √(2 m* (4/3) E* a) (kg/s) at contact radius `a`.
    #[inline]
    pub fn coefficient(&self, p: &PairParams, a: f64) -> f64 {
        self.lanes().eta(p.m_star, p.e_star, a)
    }

    /// The constants of [`DampingLanes::eta`], found once per force pass.
    #[inline]
    pub fn lanes(&self) -> DampingLanes {
        match *self {
            NormalDamping::None => DampingLanes {
                damped: false,
                alpha: 0.0,
                two: false,
            },
            NormalDamping::Tsuji { alpha } => DampingLanes {
                damped: true,
                alpha,
                two: true,
            },
            NormalDamping::TsujiReducedMass { alpha } => DampingLanes {
                damped: true,
                alpha,
                two: false,
            },
        }
    }
}

/// A [`NormalDamping`] as the pair kernel's lanes use it: η = α √(c (4/3) E* a) with
/// c = 2 m* (`tsuji`) or m* (`tsuji-lammps2022`), 0 undamped, chosen by selects.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DampingLanes {
    damped: bool,
    alpha: f64,
    two: bool,
}

impl DampingLanes {
    /// The one formula of η_n (kg/s) for a pair of reduced mass `m_star` and modulus
    /// `e_star` at contact radius `a`; [`NormalDamping::coefficient`] and the pair kernel
    /// call it, so every contact has the same bits.
    #[inline(always)]
    pub fn eta(&self, m_star: f64, e_star: f64, a: f64) -> f64 {
        let c = sel(self.two, 2.0 * m_star, m_star);
        sel(
            self.damped,
            self.alpha * (c * (4.0 / 3.0) * e_star * a).sqrt(),
            0.0,
        )
    }
}

/// Tsuji's polynomial α_T(e) (as LAMMPS `damping tsuji`); α_T(0.9) = 0.0529, α_T(0.5) = 0.3407.
pub fn tsuji_alpha(e: f64) -> f64 {
    const C: [f64; 7] = [1.2728, -4.2783, 11.087, -22.348, 27.467, -18.022, 4.8218];
    C.iter().rev().fold(0.0, |acc, c| acc * e + c)
}

/// Restitution of the dimensionless clamped collision with Tsuji prefactor `alpha`:
/// x'' = −max(0, x^{3/2} + √2 α x^{1/4} x'), x(0) = 0, x'(0) = 1; e = −x'(end).
pub fn clamped_restitution(alpha: f64) -> f64 {
    // Velocity Verlet with the damping evaluated at the half-step velocity;
    // the undamped contact lasts ≈ 2.87 time units.
    const DT: f64 = 2.5e-4;
    let c = std::f64::consts::SQRT_2 * alpha;
    let acc = |x: f64, v: f64| -> f64 {
        if x <= 0.0 {
            0.0
        } else {
            -(x * x.sqrt() + c * x.sqrt().sqrt() * v).max(0.0)
        }
    };
    let (mut x, mut v) = (0.0_f64, 1.0_f64);
    let mut a = 0.0;
    for _ in 0..10_000_000 {
        let vh = v + 0.5 * DT * a;
        x += DT * vh;
        a = acc(x, vh);
        v = vh + 0.5 * DT * a;
        if x <= 0.0 {
            return -v;
        }
    }
    0.0 // the grains never separate (over-damped): e = 0
}

/// The Tsuji prefactor α for which the clamped collision has restitution `e` ∈ (0, 1).
pub fn clamped_restitution_alpha(e: f64) -> f64 {
    let e = e.clamp(1e-3, 1.0 - 1e-9);
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    while clamped_restitution(hi) > e && hi < 1e3 {
        hi *= 2.0;
    }
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if clamped_restitution(mid) > e {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Total normal force F_n = max(0, N − η_n v_n) for elastic force `elastic` = N,
/// damping coefficient `eta` and separation rate `v_n` = d(|r_j − r_i|)/dt
/// (positive when the grains move apart).
/// The one no-attraction clamp: the pair kernel and every boundary call it.
#[inline(always)]
pub fn damped_normal(elastic: f64, eta: f64, v_n: f64) -> f64 {
    (elastic - eta * v_n).max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tsuji_reference_values() {
        // docs/model.md §3 quotes these to 4 digits.
        assert!((tsuji_alpha(0.9) - 0.0529).abs() < 5e-4);
        assert!((tsuji_alpha(0.5) - 0.3407).abs() < 5e-4);
    }

    #[test]
    fn no_attraction() {
        assert_eq!(damped_normal(1.0, 10.0, 1.0), 0.0);
        assert_eq!(damped_normal(1.0, 0.5, -1.0), 1.5);
    }
}
