//! The state of one `mindlin-deresiewicz` contact ([`MdHistory`]) and the branch-free
//! arithmetic of one step of Thornton's scheme on it ([`Lane`], [`prelude`],
//! [`advance_with_prelude`], [`cbrt_unit`]), shared by the scalar law
//! (`mindlin_deresiewicz`) and the lane-parallel batch (`batch`), which both depend on
//! this module and not on each other. The scheme itself is documented on the law.

use crate::simd::sel;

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
    /// Loading direction in the global frame: +1, −1, or 0 for a virgin contact
    /// (no loading direction yet). The law writes a virgin contact only with T,
    /// T* and T** 0 and branch loading (a fresh history, an opened contact, a
    /// virgin one that did not move).
    pub direction: i8,
}
/// One contact's [`MdHistory`] with every field an `f64` (branch 0, 1, 2;
/// direction −1, 0, +1), the form [`advance`] works on, so that a block of
/// contacts can be advanced in SIMD lanes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Lane {
    pub force: f64,
    pub t_star: f64,
    pub t_2star: f64,
    pub normal_prev: f64,
    pub branch: f64,
    pub direction: f64,
}

impl From<MdHistory> for Lane {
    #[inline]
    fn from(h: MdHistory) -> Self {
        Lane {
            force: h.force,
            t_star: h.t_star,
            t_2star: h.t_2star,
            normal_prev: h.normal_prev,
            branch: f64::from(h.branch as u8),
            direction: f64::from(h.direction),
        }
    }
}

impl From<Lane> for MdHistory {
    #[inline]
    fn from(l: Lane) -> Self {
        MdHistory {
            force: l.force,
            t_star: l.t_star,
            t_2star: l.t_2star,
            normal_prev: l.normal_prev,
            // a lane holds exactly 0, 1 or 2 and −1, 0 or +1: float-to-int casts
            // (which saturate and send NaN to 0) read them without compares
            branch: match l.branch as u8 {
                1 => Branch::Unloading,
                2 => Branch::Reloading,
                _ => Branch::Loading,
            },
            direction: l.direction as i8,
        }
    }
}

/// `x.clamp(lo, hi)` without its `lo ≤ hi` assertion (lanes that are discarded may
/// have lo > hi); the same result whenever lo ≤ hi.
#[inline(always)]
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    let x = sel(x < lo, lo, x);
    sel(x > hi, hi, x)
}

/// The part of a step that precedes the cube root: the branch after the
/// reversals, the signed force and displacement in the loading frame, the
/// turning points after they followed N, and the guards.
#[derive(Clone, Copy)]
pub(crate) struct Prelude {
    mu_n: f64,
    mu_dn: f64,
    valid: bool,
    hold: bool,
    reset_np: f64,
    s: f64,
    t: f64,
    dd: f64,
    t_star: f64,
    t_2star: f64,
    branch: f64,
    kt: f64,
    trial: f64,
}

/// The quantities of a step's [`Prelude`] that are cheap to recompute: μN, the
/// guards and the stiffness 8G*a (shared by [`prelude`] and
/// [`prelude_from_kept`], so that both compute them alike).
struct Guards {
    mu_n: f64,
    valid: bool,
    virgin: bool,
    hold: bool,
    kt: f64,
}

#[inline(always)]
fn guards(direction: f64, n: f64, a: f64, g_star: f64, mu: f64, disp: f64) -> Guards {
    let mu_n = mu * n;
    // μ = 0, an open contact or non-finite input: no tangential force, fresh memory
    // (keeping N so that ΔN stays right if the contact carries on).
    let valid = mu_n > 0.0 && a > 0.0;
    // a virgin contact (T = 0, no direction) starts loading in the direction of Δδ;
    // with Δδ = 0 it stays virgin
    let virgin = direction == 0.0;
    let hold = virgin && disp == 0.0;
    Guards {
        mu_n,
        valid,
        virgin,
        hold,
        kt: 8.0 * g_star * a,
    }
}

#[inline(always)]
pub(crate) fn prelude(st: &Lane, n: f64, a: f64, g_star: f64, mu: f64, disp: f64) -> Prelude {
    let Guards {
        mu_n,
        valid,
        virgin,
        hold,
        kt,
    } = guards(st.direction, n, a, g_star, mu, disp);
    let reset_np = sel(n.is_finite(), n.max(0.0), 0.0);
    let mu_dn = mu * (n - st.normal_prev);
    let s = sel(virgin, sel(disp > 0.0, 1.0, -1.0), st.direction);
    let branch = sel(virgin, 0.0, st.branch);
    let t_star = sel(virgin, 0.0, st.t_star);
    let t_2star = sel(virgin, 0.0, st.t_2star);

    let t = s * st.force;
    let dd = s * disp;

    // Turning points follow the normal load.
    let t_star = clamp(t_star + mu_dn, -mu_n, mu_n);
    let t_2star = clamp(t_2star - mu_dn, -mu_n, mu_n);

    // Reversals of the displacement: loading or reloading → unloading (T* ← T),
    // unloading → reloading (T** ← T).
    let to_unloading = (branch == 0.0 || branch == 2.0) && dd < 0.0;
    let to_reloading = branch == 1.0 && dd > 0.0;
    let t_star = sel(to_unloading, t, t_star);
    let t_2star = sel(to_reloading, t, t_2star);
    let branch = sel(to_unloading, 1.0, sel(to_reloading, 2.0, branch));

    let trial = kt * dd;
    Prelude {
        mu_n,
        mu_dn,
        valid,
        hold,
        reset_np,
        s,
        t,
        dd,
        t_star,
        t_2star,
        branch,
        kt,
        trial,
    }
}

/// The parts of a [`Prelude`] that cost the most to recompute (the sign of
/// the loading frame, T and Δδ in it, the turning points and the branch after
/// the reversals, μΔN, the elastic trial and the N a reset keeps): what the
/// batch keeps from its first pass for its third, which rebuilds the rest
/// ([`prelude_from_kept`]: μN, the guards, 8G*a).
#[derive(Clone, Copy)]
pub(crate) struct Kept {
    pub s: f64,
    pub t: f64,
    pub dd: f64,
    pub t_star: f64,
    pub t_2star: f64,
    pub branch: f64,
    pub mu_dn: f64,
    pub trial: f64,
    pub reset_np: f64,
}

impl Prelude {
    #[inline(always)]
    pub(crate) fn kept(&self) -> Kept {
        Kept {
            s: self.s,
            t: self.t,
            dd: self.dd,
            t_star: self.t_star,
            t_2star: self.t_2star,
            branch: self.branch,
            mu_dn: self.mu_dn,
            trial: self.trial,
            reset_np: self.reset_np,
        }
    }
}

/// `prelude(st, n, a, g_star, mu, disp)` from its kept parts `k` and the
/// state's `direction` (`st.direction`): the others recomputed by the same
/// operations, so the same bits (test `kept_prelude_has_the_bits_of_the_prelude`).
#[inline(always)]
pub(crate) fn prelude_from_kept(
    direction: f64,
    n: f64,
    a: f64,
    g_star: f64,
    mu: f64,
    disp: f64,
    k: &Kept,
) -> Prelude {
    let Guards {
        mu_n,
        valid,
        hold,
        kt,
        ..
    } = guards(direction, n, a, g_star, mu, disp);
    Prelude {
        mu_n,
        mu_dn: k.mu_dn,
        valid,
        hold,
        reset_np: k.reset_np,
        s: k.s,
        t: k.t,
        dd: k.dd,
        t_star: k.t_star,
        t_2star: k.t_2star,
        branch: k.branch,
        kt,
        trial: k.trial,
    }
}

/// θ³ of the step, clamped to [0, 1]: the argument of the cube root (module doc,
/// loading θ³ = 1 − (T + μΔN)/(μN), unloading and reloading with 2μN).
#[inline(always)]
pub(crate) fn theta_cubed_of(p: &Prelude) -> f64 {
    let inv = 1.0 / p.mu_n;
    let theta3 = sel(
        p.branch == 0.0,
        1.0 - (p.t + p.mu_dn) * inv,
        sel(
            p.branch == 1.0,
            1.0 - (p.t_star - p.t + 2.0 * p.mu_dn) * (0.5 * inv),
            1.0 - (p.t - p.t_2star + 2.0 * p.mu_dn) * (0.5 * inv),
        ),
    );
    clamp(theta3, 0.0, 1.0)
}

/// One step of the law for one contact, without a single data-dependent branch:
/// every branch of the scheme (module doc) is computed and the right one selected,
/// so the same code runs contact by contact or in SIMD lanes with the same bits.
///
/// Inputs: total normal force N, contact radius a, G*, μ and the increment Δδ.
/// Returns the new state, T (signed like the displacement) and 1.0 when sliding.
/// The batch runs its two halves with the cube roots of a group in between.
#[cfg(test)]
#[inline(always)]
pub(crate) fn advance(
    st: Lane,
    n: f64,
    a: f64,
    g_star: f64,
    mu: f64,
    disp: f64,
) -> (Lane, f64, f64) {
    let theta = cbrt_unit(theta_cubed(&st, n, a, g_star, mu, disp));
    advance_with_theta(st, n, a, g_star, mu, disp, theta)
}

/// The first half of [`advance`]: θ³ clamped to [0, 1], whose cube root
/// [`advance_with_theta`] takes. A batch computes it for many contacts (as
/// [`theta_cubed_of`] of their [`prelude`]), takes their cube roots together
/// (independent divisions in flight at once) and then finishes each contact
/// ([`advance_with_prelude`]): the same operations, so the same bits. These
/// one-contact halves are the reference the tests hold the batch to.
#[cfg(test)]
#[inline(always)]
pub(crate) fn theta_cubed(st: &Lane, n: f64, a: f64, g_star: f64, mu: f64, disp: f64) -> f64 {
    theta_cubed_of(&prelude(st, n, a, g_star, mu, disp))
}

/// Whether the step of this contact uses its cube root: θ³ strictly inside
/// (0, 1) (at 0 and 1 the root is the argument itself, as for NaN) and the
/// elastic trial |8G*a Δδ| not below μΔN (then θ = 1 is taken without the root).
/// A contact the step does not advance (μN ≤ 0, a ≤ 0, a virgin contact with Δδ = 0)
/// uses no θ either. Where this is false, `theta` = [`cube_root_free`]`(θ³)` gives
/// [`advance_with_theta`] the bits it gets from `cbrt_unit(θ³)`, or a θ it does not use.
// the negated comparison is the step's own `sel(trial.abs() < mu_dn, …)` (NaN included)
#[cfg(test)]
#[inline(always)]
pub(crate) fn needs_cube_root(
    st: &Lane,
    n: f64,
    a: f64,
    g_star: f64,
    mu: f64,
    disp: f64,
    theta3: f64,
) -> bool {
    needs_root_of(&prelude(st, n, a, g_star, mu, disp), theta3)
}

/// Whether the step with this [`Prelude`] and θ³ uses its cube root (see
/// `needs_cube_root`, the one-contact form the tests use).
// the negated comparison is the step's own `sel(trial.abs() < mu_dn, …)` (NaN included)
#[allow(clippy::neg_cmp_op_on_partial_ord)]
#[inline(always)]
pub(crate) fn needs_root_of(p: &Prelude, theta3: f64) -> bool {
    p.valid && !p.hold && theta3 > 0.0 && theta3 < 1.0 && !(p.trial.abs() < p.mu_dn)
}

/// `cbrt_unit(x)` for x ≤ 0, x = 1 and NaN, without the root: 0, 1 and NaN.
#[inline(always)]
pub(crate) fn cube_root_free(x: f64) -> f64 {
    sel(x <= 0.0, 0.0, x)
}

/// The second half of [`advance`], given θ = ∛θ³ (see [`theta_cubed`]): the
/// micro-slip increment ΔT = 8G*aθΔδ ± μΔN(1 − θ), the branch changes, Coulomb.
#[cfg(test)]
#[inline(always)]
pub(crate) fn advance_with_theta(
    st: Lane,
    n: f64,
    a: f64,
    g_star: f64,
    mu: f64,
    disp: f64,
    theta: f64,
) -> (Lane, f64, f64) {
    advance_with_prelude(n, &prelude(&st, n, a, g_star, mu, disp), theta)
}

/// The second half of the step (`advance_with_theta`) given its [`Prelude`]:
/// the micro-slip increment ΔT = 8G*aθΔδ ± μΔN(1 − θ), the branch changes,
/// Coulomb. It needs nothing of the state beyond the prelude: a contact the step
/// does not advance is open or virgin and held, and keeps no memory but N.
#[inline(always)]
pub(crate) fn advance_with_prelude(n: f64, p: &Prelude, theta: f64) -> (Lane, f64, f64) {
    let Prelude {
        mu_n,
        mu_dn,
        valid,
        hold,
        reset_np,
        s,
        t,
        dd,
        t_star,
        t_2star,
        branch,
        kt,
        trial,
    } = *p;
    let loading = branch == 0.0;
    let unloading = branch == 1.0;
    let sign = sel(unloading, -1.0, 1.0);
    let micro = kt * theta * dd + sign * mu_dn * (1.0 - theta);
    // θ = 1 (no micro-slip) while the elastic increment is below μΔN
    let t = t + sel(trial.abs() < mu_dn, trial, micro);

    // Reloading that reaches T* rejoins the loading curve; unloading that passes
    // −T* (T* > 0), or loading that crosses zero, loads in the other direction.
    let rejoin = branch == 2.0 && t >= t_star;
    let passes = unloading && t_star > 0.0 && t <= -t_star;
    let flip = passes || (loading && t < 0.0);
    let s = sel(flip, -s, s);
    let t = sel(flip, -t, t);
    let branch = sel(rejoin || passes, 0.0, branch);

    // Coulomb: gross sliding erases the memory and loads in the sliding direction.
    let above = t >= mu_n;
    let below = t <= -mu_n;
    let sliding = above || below;
    let capped = sel(above, mu_n, sel(below, -mu_n, t));
    let branch = sel(sliding, 0.0, branch);
    let s_out = sel(sliding && capped < 0.0, -s, s);
    let force = sel(sliding, s_out * mu_n, s * capped);
    let direction = sel(s_out > 0.0, 1.0, -1.0);

    // open contacts (not valid) and virgin ones held (Δδ = 0) keep no memory
    let live = valid && !hold;
    let out = Lane {
        force: sel(live, force, 0.0),
        t_star: sel(live, t_star, 0.0),
        t_2star: sel(live, t_2star, 0.0),
        normal_prev: sel(valid, n, reset_np),
        branch: sel(live, branch, 0.0),
        direction: sel(live, direction, 0.0),
    };
    (out, sel(live, force, 0.0), sel(live && sliding, 1.0, 0.0))
}

/// Cube root of x ∈ [0, 1], within a few ulp of `f64::cbrt`, without a libm call.
///
/// An exponent-division bit trick gives a first guess within ~6 %; three Halley
/// steps y ← y (y³ + 2x)/(2y³ + x) (cubic convergence) then reach full double
/// precision. Pure arithmetic, hence the same bits on every machine; the libm
/// call it replaces was 21 % of a pile's step time.
#[inline(always)]
pub fn cbrt_unit(x: f64) -> f64 {
    // a third of the exponent, bias kept: bits(x^{1/3}) ≈ (bits(x) + 2 B)/3, B = bits(1.0)
    const B: u64 = 0x3FF0_0000_0000_0000;
    let mut y = f64::from_bits(x.to_bits().wrapping_add(2 * B) / 3);
    for _ in 0..3 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * x) / (2.0 * y3 + x);
    }
    // x ≤ 0 (and the lanes of a batch that are discarded) give 0, selected rather
    // than branched to, so that a block of contacts runs in SIMD lanes
    sel(x <= 0.0, 0.0, y)
}

#[cfg(test)]
mod tests {
    use super::super::{MindlinDeresiewicz, TangentialForce, TangentialInput, TangentialLaw};
    use super::*;

    /// One contact through the branch-free [`advance`].
    fn update_lane(h: &mut MdHistory, input: &TangentialInput) -> TangentialForce {
        let (st, force, sliding) = advance(
            Lane::from(*h),
            input.normal_force,
            input.contact_radius,
            input.g_star,
            input.friction,
            input.displacement,
        );
        *h = st.into();
        TangentialForce {
            force,
            sliding: sliding != 0.0,
        }
    }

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

    /// Random lane states: every branch and direction, T, T* and T** within
    /// ±0.06 N, the previous N around the drives' 0.05 N.
    fn any_lane() -> impl proptest::strategy::Strategy<Value = Lane> {
        use proptest::strategy::Strategy;
        (
            -0.06f64..0.06,
            -0.06f64..0.06,
            -0.06f64..0.06,
            proptest::sample::select(vec![0.0, 0.04, 0.05, 0.0501, 0.06]),
            0u8..3,
            -1i8..=1,
        )
            .prop_map(
                |(force, t_star, t_2star, normal_prev, branch, direction)| Lane {
                    force,
                    t_star,
                    t_2star,
                    normal_prev,
                    branch: f64::from(branch),
                    direction: f64::from(direction),
                },
            )
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(3000))]
        /// Where [`needs_cube_root`] is false, the step with θ = `cube_root_free(θ³)`
        /// has exactly the bits of the step with θ = `cbrt_unit(θ³)` (the batch's
        /// fast lanes), over random states in every branch, clamped θ³ (0 and 1),
        /// elastic trials below μΔN, open and virgin contacts and non-finite N.
        #[test]
        fn lanes_without_cube_root_keep_their_bits(
            st in any_lane(),
            n in proptest::sample::select(vec![0.0, 0.04, 0.0499, 0.05, 0.0502, 0.08, f64::NAN]),
            disp in proptest::sample::select(vec![0.0, 1e-12, -1e-12, 1e-9, -1e-9, 3e-8, -3e-8]),
            mu in proptest::sample::select(vec![0.0, 0.5]),
        ) {
            let a = if n > 0.0 { 1e-5 * (n / 0.05).cbrt() } else { 0.0 };
            let g = 1.2e10;
            let x = theta_cubed(&st, n, a, g, mu, disp);
            if !needs_cube_root(&st, n, a, g, mu, disp, x) {
                let (s1, f1, l1) = advance_with_theta(st, n, a, g, mu, disp, cbrt_unit(x));
                let (s2, f2, l2) = advance_with_theta(st, n, a, g, mu, disp, cube_root_free(x));
                let b = |s: &Lane| [s.force, s.t_star, s.t_2star, s.normal_prev, s.branch, s.direction]
                    .map(f64::to_bits);
                proptest::prop_assert_eq!(b(&s1), b(&s2), "θ³ = {}", x);
                proptest::prop_assert_eq!(f1.to_bits(), f2.to_bits());
                proptest::prop_assert_eq!(l1.to_bits(), l2.to_bits());
            }
        }
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(3000))]
        /// The prelude rebuilt from its kept part (the batch's third pass) has the
        /// bits of the prelude, and the step from it the bits of the step: random
        /// states in every branch and direction, open, virgin and non-finite
        /// contacts, both signs of Δδ and μ = 0.
        #[test]
        fn kept_prelude_has_the_bits_of_the_prelude(
            st in any_lane(),
            n in proptest::sample::select(vec![0.0, -0.0, 0.04, 0.05, 0.08, f64::NAN, f64::INFINITY]),
            disp in proptest::sample::select(vec![0.0, -0.0, 1e-12, -1e-9, 3e-8, -3e-8]),
            mu in proptest::sample::select(vec![0.0, 0.5]),
            theta in 0.0f64..=1.0,
        ) {
            let a = if n > 0.0 { 1e-5 * (n.min(1.0) / 0.05).cbrt() } else { 0.0 };
            let g = 1.2e10;
            let p = prelude(&st, n, a, g, mu, disp);
            let q = prelude_from_kept(st.direction, n, a, g, mu, disp, &p.kept());
            let bits = |p: &Prelude| {
                (
                    [p.mu_n, p.mu_dn, p.reset_np, p.s, p.t, p.dd, p.t_star, p.t_2star, p.branch, p.kt, p.trial]
                        .map(f64::to_bits),
                    p.valid,
                    p.hold,
                )
            };
            proptest::prop_assert_eq!(bits(&p), bits(&q));
            let (s1, f1, l1) = advance_with_theta(st, n, a, g, mu, disp, theta);
            let (s2, f2, l2) = advance_with_prelude(n, &q, theta);
            let b = |s: &Lane| [s.force, s.t_star, s.t_2star, s.normal_prev, s.branch, s.direction]
                .map(f64::to_bits);
            proptest::prop_assert_eq!(b(&s1), b(&s2));
            proptest::prop_assert_eq!((f1.to_bits(), l1.to_bits()), (f2.to_bits(), l2.to_bits()));
        }
    }

    /// The drive of `lanes_without_cube_root_keep_their_bits` reaches each kind of
    /// lane that skips the root: θ³ clamped to 0 and to 1, and a trial below μΔN
    /// with θ³ inside (0, 1); and lanes that need it.
    #[test]
    fn every_kind_of_lane_occurs() {
        let g = 1.2e10;
        let st = |force: f64, branch: f64, np: f64| Lane {
            force,
            t_star: 0.02,
            t_2star: -0.01,
            normal_prev: np,
            branch,
            direction: 1.0,
        };
        let a = 1e-5;
        // loading with T + μΔN ≤ 0: θ³ = 1 exactly; T ≥ μN: θ³ = 0
        assert_eq!(
            theta_cubed(&st(-0.03, 0.0, 0.05), 0.05, a, g, 0.5, 1e-9),
            1.0
        );
        assert_eq!(
            theta_cubed(&st(0.03, 0.0, 0.05), 0.05, a, g, 0.5, 1e-9),
            0.0
        );
        // rising N with a tiny Δδ: the trial is below μΔN, θ³ inside (0, 1)
        let s = st(0.01, 0.0, 0.05);
        let x = theta_cubed(&s, 0.0502, a, g, 0.5, 1e-12);
        assert!(x > 0.0 && x < 1.0);
        assert!(!needs_cube_root(&s, 0.0502, a, g, 0.5, 1e-12, x));
        // the same with a larger Δδ needs the root
        let x = theta_cubed(&s, 0.0502, a, g, 0.5, 1e-9);
        assert!(needs_cube_root(&s, 0.0502, a, g, 0.5, 1e-9, x));
        assert_eq!(cube_root_free(0.0), cbrt_unit(0.0));
        assert_eq!(cube_root_free(1.0), cbrt_unit(1.0));
        assert!(cube_root_free(f64::NAN).is_nan() && cbrt_unit(f64::NAN).is_nan());
    }

    #[test]
    fn history_is_forty_bytes() {
        assert_eq!(std::mem::size_of::<MdHistory>(), 40);
    }

    fn bits(h: &MdHistory) -> [u64; 6] {
        [
            h.force.to_bits(),
            h.t_star.to_bits(),
            h.t_2star.to_bits(),
            h.normal_prev.to_bits(),
            h.branch as u64,
            h.direction as u64,
        ]
    }

    /// Drives the branch-free step and the branchy law through the same inputs;
    /// every state and output must agree bit for bit.
    fn same_as_reference(inputs: &[(f64, f64, f64)], mu: f64) -> Result<(), String> {
        let (mut a, mut b) = (MdHistory::default(), MdHistory::default());
        let g_star = 1.2e10;
        for (k, &(n, radius, disp)) in inputs.iter().enumerate() {
            let input = TangentialInput {
                normal_force: n,
                contact_radius: radius,
                g_star,
                r_star: 5e-4,
                friction: mu,
                displacement: disp,
            };
            let fa = update_lane(&mut a, &input);
            let fb = MindlinDeresiewicz.update(&mut b, &input);
            if bits(&a) != bits(&b)
                || fa.force.to_bits() != fb.force.to_bits()
                || fa.sliding != fb.sliding
            {
                return Err(format!(
                    "step {k}: {input:?}\n branch-free {a:?} {fa:?}\n reference {b:?} {fb:?}"
                ));
            }
        }
        Ok(())
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(400))]
        /// Random loading paths: N rising, falling, vanishing; Δδ of either sign or 0.
        #[test]
        fn branch_free_matches_reference(
            mu in proptest::sample::select(vec![0.0, 0.15, 0.5, 0.75]),
            steps in proptest::collection::vec(
                (0u8..8, -3e-8f64..3e-8, 0u8..6),
                1..200,
            ),
        ) {
            let mut n: f64 = 0.05;
            let inputs: Vec<(f64, f64, f64)> = steps
                .iter()
                .map(|&(kind, d, nk)| {
                    n = match nk {
                        0 => n * 1.01,
                        1 => n * 0.99,
                        2 if kind == 0 => 0.0,
                        3 => n + 0.002,
                        _ => n,
                    };
                    let disp = if kind == 1 { 0.0 } else { d };
                    let a = if n > 0.0 { 1e-5 * (n / 0.05).cbrt() } else { 0.0 };
                    (n, a, disp)
                })
                .collect();
            if let Err(e) = same_as_reference(&inputs, mu) {
                return Err(proptest::test_runner::TestCaseError::fail(e));
            }
        }
    }

    /// Through the batch: blocks of lanes (with a ragged last block) give the
    /// scalar law's bits for every contact.
    #[test]
    fn batch_matches_scalar() {
        use crate::contact::tangential::{BatchScratch, TangentialBatch};
        // three groups of the batch (a group is 128 contacts), the third of 6 full
        // blocks of 8 and a ragged one
        let count = 2 * 128 + 53;
        let mut scratch = BatchScratch::default();
        let mut hb = vec![MdHistory::default(); count];
        let mut hs = hb.clone();
        let index: Vec<u32> = (0..count as u32).rev().collect();
        for step in 0..400 {
            let ph = step as f64 * 0.07;
            let n: Vec<f64> = (0..count)
                .map(|c| {
                    (0.05 * (1.0 + 0.5 * (ph + c as f64).sin())).max(0.0)
                        * ((c % 11 != 0) as u8 as f64)
                })
                .collect();
            let a: Vec<f64> = n.iter().map(|&n| 1e-5 * (n / 0.05).cbrt()).collect();
            let r = vec![5e-4; count];
            let disp: Vec<f64> = (0..count)
                .map(|c| {
                    if c % 7 == 0 {
                        0.0
                    } else {
                        2e-8 * (3.0 * ph + 0.3 * c as f64).cos()
                    }
                })
                .collect();
            let (mut fb, mut sb) = (vec![0.0; count], vec![false; count]);
            let mut batch = TangentialBatch {
                index: &index,
                normal_force: &n,
                contact_radius: &a,
                r_star: &r,
                displacement: &disp,
                g_star: 1.2e10,
                friction: 0.5,
                force: &mut fb,
                sliding: &mut sb,
                scratch: &mut scratch,
            };
            MindlinDeresiewicz.update_batch(&mut hb, &mut batch);
            let inputs: Vec<TangentialInput> = (0..count).map(|k| batch.input(k)).collect();
            for (k, input) in inputs.iter().enumerate() {
                let out = MindlinDeresiewicz.update(&mut hs[index[k] as usize], input);
                assert_eq!(
                    out.force.to_bits(),
                    fb[k].to_bits(),
                    "step {step}, contact {k}"
                );
                assert_eq!(out.sliding, sb[k], "step {step}, contact {k}");
            }
            for (x, y) in hb.iter().zip(&hs) {
                assert_eq!(bits(x), bits(y), "step {step}");
            }
        }
    }
}
