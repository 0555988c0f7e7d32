//! `mindlin-deresiewicz-exact`: Cattaneo–Mindlin for any history of N and δ,
//! by the method of dimensionality reduction (MDR; Popov & Heß 2015, ch. 4–5),
//! kept as a compact, fixed-size description of the MDR spring row.
//!
//! **The model.** The 3D sphere contact is a row of independent springs along
//! x ∈ [−a, a] (symmetric, so only x ≥ 0 is kept), with the 1D profile
//! g(x) = x²/R*: normal spring displacement u_z = α − x²/R*, tangential spring
//! displacement u(x). Each spring sticks (u grows with the rigid tangential
//! displacement δ) until its traction reaches the local Coulomb limit
//! 4G*|u| = μE* u_z, then slides; a spring leaving the contact forgets u, one
//! entering it starts at u = 0. With G* as in `material.rs` (1/G* = Σ(2−ν)/G),
//! the tangential stiffness of a spring of width Δx is 4G*Δx, so the row's
//! stiffness is 8G*a (Mindlin). The force is
//!
//! T = 2 ∫₀ᵃ 4G* u(x) dx = 4G* ∫₀^{a²} u(q) q^{−1/2} dq,  q = x²,
//!
//! and the limit is |u| ≤ λ (a² − x²) with λ = μE*/(4G*R*) = 3μN/(16 G* a³)
//! (Hertz: N = (4/3)E* a³/R*). The law computes λ from the N it is given, so
//! when N includes viscous damping (as in the engine) the traction limit is
//! scaled in proportion along the row and full slip still gives |T| = μN.
//!
//! **The memory.** In q = x², every operation of a step keeps u piecewise
//! *linear* in q: adding δ to every stuck spring, clamping to the limit lines
//! ±λ(a² − q) (straight in q), dropping springs beyond a shrinking edge, and the
//! springs that enter a growing contact during a step in which a² and δ vary
//! linearly (a spring at q enters at the fraction τ = (q − a₀²)/(a² − a₀²) of the
//! step and collects (1 − τ)Δδ, a straight line in q). So u is exactly the
//! piecewise-linear function through a list of breakpoints (xᵢ, uᵢ), x₀ = 0,
//! ending at the edge (a, 0), and T is a closed-form sum over its segments,
//!
//! ∫ u q^{−1/2} dq over [x₀², x₁²] = 2(x₁ − x₀)[u₀(2x₁ + x₀) + u₁(x₁ + 2x₀)] / (3(x₁ + x₀)).
//!
//! A step: shift every stored uᵢ by Δδ; extend to the new edge (growth) or cut
//! the list at it (shrinking, interpolating linearly in q); clamp to the limit
//! lines, inserting a breakpoint where a segment crosses one; drop the interior
//! points of runs lying on one limit line (exact: they are collinear). The
//! result is exact for a path on which a² and δ are linear within each step —
//! the only approximation besides rounding, and it vanishes as Δt → 0.
//!
//! **Bounded size.** At most [`MAX_POINTS`] breakpoints are kept besides the
//! edge. Constant N needs two per nested reversal (the Masing/Jäger turning
//! points); a contact that grows while δ changes at a varying rate adds one per
//! step. On **overflow** the interior breakpoint whose removal changes
//! ∫ u q^{−1/2} dq the least is removed (replaced by the chord of its neighbours,
//! which stays within the limit lines because the admissible set is convex),
//! until the list fits — the law is then approximate by at most that change per
//! removal, counted in [`ExactHistory::lossy`]. Gross sliding (the whole row on
//! one limit line) is one segment and gives T = ±μN exactly.
//!
//! **Accuracy against the MDR oracle** (`tests/md_deviation.rs`, the oracle a
//! spring row stepped spring by spring, `tests/common/mdr.rs`): on random
//! (α, δ) histories (unloading while stuck, nested reversals at constant N, N and
//! δ varying together, random) max|ΔT| ≤ 2.5e-7 μN_max, the oracle's own
//! discretisation; on oblique elastic impacts of Chung & Ooi's alumina sphere
//! on a rigid wall the rebound spin is within 3.4e-3 (1°), 2.6e-3 (2°), 1.3e-3
//! (5°), 5e-6 (10°) and 1e-8 beyond, e_t within a third of that. The impacts
//! at small incidence overflow the store (a growing contact whose δ̇/ȧ varies
//! adds a breakpoint every step): the spin error at 1° is 6.8e-3, 3.4e-3,
//! 1.7e-3 and 6.8e-4 with 12, 16, 20 and 30 points; 16 keeps it a third of
//! the 1 % the law promises at 280 bytes per contact.
//!
//! **Cost.** Scalar (no SIMD batch), O(`MAX_POINTS`) per contact and step, a
//! division per segment. Measured at commit 629de9a (2026-12-16), before the
//! default law's SIMD batch (today's ratios: docs/performance.md):
//! `forcechain bench`, 12000-grain pile at μ = 0.5, 1
//! thread, Intel Xeon (2 shared vCPUs), 1000 steps, three alternating rounds
//! per law: 1.34–1.48e6 grain-steps/s (381–421 ns per contact and step, whole
//! step) against 0.75–1.01e7 (56–76 ns) for `mindlin-deresiewicz`, about 6×
//! slower (medians 1.43e6 and 8.45e6). A 1500-grain pile (default
//! configuration, 35 d wide, μ = 0.5) settled to static in 366 300 steps and
//! 863 s against 360 200 steps and 98 s (same machine, one after the other).

use super::{positive, TangentialForce, TangentialInput, TangentialLaw};

/// Breakpoints of the displacement field kept per contact (the edge excluded).
pub const MAX_POINTS: usize = 16;

/// Points of the shifted field: the stored ones, the old and the new edge.
const SHIFTED: usize = MAX_POINTS + 2;
/// Points of the clamped field: those, and two crossings per segment.
const CLAMPED: usize = 3 * SHIFTED - 2;

/// The `mindlin-deresiewicz-exact` law (no parameters beyond the pair's).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MindlinDeresiewiczExact;

/// History of one `mindlin-deresiewicz-exact` contact: the breakpoints of the
/// tangential displacement u(x) of the MDR springs, 280 bytes.
///
/// Points `0..len` are (x\[i\], u\[i\]) with x\[0\] = 0 < x\[1\] < … < `edge`; the
/// field ends at (`edge`, 0) and is linear in x² between points. `len = 0` is
/// a zero field (a fresh contact).
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ExactHistory {
    /// Positions xᵢ along the row (m).
    pub x: [f64; MAX_POINTS],
    /// Tangential displacements uᵢ of the springs at xᵢ (m), signed like δ.
    pub u: [f64; MAX_POINTS],
    /// Contact radius a at the last step (m); 0 for a fresh contact.
    pub edge: f64,
    /// Tangential force T (N), signed like the displacement.
    pub force: f64,
    /// Breakpoints in use.
    pub len: u8,
    /// Lossy merges since the contact formed (saturating): 0 means the field is
    /// the exact MDR field of the stepped path.
    pub lossy: u16,
}

/// Which limit line a working point lies on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum On {
    Free,
    Upper,
    Lower,
    /// The edge, where both lines meet (u = 0).
    Edge,
}

impl On {
    /// `self` may sit in a run on line `line` (Upper or Lower).
    fn joins(self, line: On) -> bool {
        self == line || self == On::Edge
    }
}

#[derive(Clone, Copy, Debug)]
struct Pt {
    x: f64,
    u: f64,
    on: On,
}

const ZERO: Pt = Pt {
    x: 0.0,
    u: 0.0,
    on: On::Free,
};

/// A fixed-capacity list of working points.
struct Work<const N: usize> {
    p: [Pt; N],
    n: usize,
}

impl<const N: usize> Work<N> {
    fn new() -> Self {
        Work { p: [ZERO; N], n: 0 }
    }

    fn push(&mut self, x: f64, u: f64, on: On) {
        self.p[self.n] = Pt { x, u, on };
        self.n += 1;
    }

    fn pts(&self) -> &[Pt] {
        &self.p[..self.n]
    }
}

/// ∫ u q^{−1/2} dq over the segment from (x0, u0) to (x1, u1), u linear in q = x².
#[inline]
fn segment(x0: f64, u0: f64, x1: f64, u1: f64) -> f64 {
    if x1 <= x0 {
        return 0.0;
    }
    2.0 * (x1 - x0) * (u0 * (2.0 * x1 + x0) + u1 * (x1 + 2.0 * x0)) / (3.0 * (x1 + x0))
}

/// The stored field shifted by Δδ and carried to the new edge `a`: extended by
/// the springs entering during the step, or cut at `a` (linear in q).
fn shifted(h: &ExactHistory, a: f64, d: f64) -> Work<SHIFTED> {
    let mut w = Work::new();
    if h.len == 0 {
        w.push(0.0, d, On::Free);
    } else {
        for i in 0..h.len as usize {
            w.push(h.x[i], h.u[i] + d, On::Free);
        }
    }
    if h.edge > 0.0 {
        w.push(h.edge, d, On::Free);
    }
    if a > w.p[w.n - 1].x {
        // entering springs: u = Δδ (a² − q)/(a² − a₀²), the segment to (a, 0)
        w.push(a, 0.0, On::Edge);
        return w;
    }
    // shrinking: cut at the first point at or beyond a (point 0 has x = 0 < a)
    let k = (1..w.n).find(|&i| w.p[i].x >= a).unwrap_or(w.n - 1);
    let (p0, p1) = (w.p[k - 1], w.p[k]);
    let (q0, q1) = (p0.x * p0.x, p1.x * p1.x);
    let t = (a * a - q0) / (q1 - q0);
    w.n = k;
    w.push(a, p0.u + t * (p1.u - p0.u), On::Free);
    w
}

/// `p` clamped to the limit lines ±λ(a² − x²).
#[inline]
fn clamp_point(p: Pt, lambda: f64, a2: f64) -> Pt {
    let lim = lambda * (a2 - p.x * p.x);
    if lim <= 0.0 {
        Pt {
            x: p.x,
            u: 0.0,
            on: On::Edge,
        }
    } else if p.u >= lim {
        Pt {
            x: p.x,
            u: lim,
            on: On::Upper,
        }
    } else if p.u <= -lim {
        Pt {
            x: p.x,
            u: -lim,
            on: On::Lower,
        }
    } else {
        Pt { on: On::Free, ..p }
    }
}

/// The field of `w` clamped to the limit lines, with a breakpoint wherever a
/// segment crosses one (u and the lines are linear in q between points).
fn clamped(w: &Work<SHIFTED>, lambda: f64, a2: f64) -> Work<CLAMPED> {
    let mut c = Work::new();
    let pts = w.pts();
    for (i, &p) in pts.iter().enumerate() {
        let cp = clamp_point(p, lambda, a2);
        c.push(cp.x, cp.u, cp.on);
        let Some(&p1) = pts.get(i + 1) else { break };
        let (q0, q1) = (p.x * p.x, p1.x * p1.x);
        let (l0, l1) = (lambda * (a2 - q0), lambda * (a2 - q1));
        let (up0, up1) = (p.u - l0, p1.u - l1);
        let (lo0, lo1) = (p.u + l0, p1.u + l1);
        let cross = |f0: f64, f1: f64| {
            ((f0 > 0.0) != (f1 > 0.0) && f0 != 0.0 && f1 != 0.0).then(|| f0 / (f0 - f1))
        };
        let mut ts = [(cross(up0, up1), 1.0), (cross(lo0, lo1), -1.0)];
        if ts[1].0 < ts[0].0 || ts[0].0.is_none() {
            ts.swap(0, 1);
        }
        for (t, side) in ts {
            let Some(t) = t else { continue };
            let q = q0 + t * (q1 - q0);
            if q > q0 && q < q1 {
                let u = side * lambda * (a2 - q);
                let on = if side > 0.0 { On::Upper } else { On::Lower };
                c.push(q.sqrt(), u, on);
            }
        }
    }
    c
}

/// Drops the interior points of runs lying on one limit line (exact).
fn merge_runs(c: &mut Work<CLAMPED>) {
    let n = c.n;
    let mut k = 1;
    for i in 1..n {
        let (prev, here) = (c.p[i - 1].on, c.p[i].on);
        let line = matches!(here, On::Upper | On::Lower);
        let inside = i + 1 < n && line && prev.joins(here) && c.p[i + 1].on.joins(here);
        if !inside {
            c.p[k] = c.p[i];
            k += 1;
        }
    }
    c.n = k;
}

/// Removes interior points, least change of ∫u q^{−1/2}dq first, until at most
/// `MAX_POINTS` remain besides the edge. Returns the number removed.
fn fit(c: &mut Work<CLAMPED>) -> u16 {
    if c.n <= MAX_POINTS + 1 {
        return 0;
    }
    // integrals of the segments (seg[i] from point i to i + 1), kept up to date
    let mut seg = [0.0; CLAMPED];
    for (s, w) in seg.iter_mut().zip(c.pts().windows(2)) {
        *s = segment(w[0].x, w[0].u, w[1].x, w[1].u);
    }
    let mut removed = 0;
    while c.n > MAX_POINTS + 1 {
        let p = &c.p;
        let mut best = (f64::INFINITY, 1, 0.0);
        for i in 1..c.n - 1 {
            let (l, r) = (p[i - 1], p[i + 1]);
            let chord = segment(l.x, l.u, r.x, r.u);
            let change = (seg[i - 1] + seg[i] - chord).abs();
            if change < best.0 {
                best = (change, i, chord);
            }
        }
        let (_, i, chord) = best;
        c.p.copy_within(i + 1..c.n, i);
        seg.copy_within(i + 1..c.n - 1, i);
        seg[i - 1] = chord;
        c.n -= 1;
        removed += 1;
    }
    removed
}

impl TangentialLaw for MindlinDeresiewiczExact {
    type History = ExactHistory;
    const NAME: &'static str = "mindlin-deresiewicz-exact";

    fn update(&self, h: &mut ExactHistory, input: &TangentialInput) -> TangentialForce {
        let a = input.contact_radius;
        let mu_n = input.friction * input.normal_force;
        let lambda = 3.0 * mu_n / (16.0 * input.g_star * a * a * a);
        let d = input.displacement;
        if !positive(mu_n) || !positive(a) || !lambda.is_finite() || !d.is_finite() {
            // μ = 0, an open contact or non-finite input: no force, fresh memory
            *h = ExactHistory::default();
            return TangentialForce::default();
        }
        let a2 = a * a;
        let mut c = clamped(&shifted(h, a, d), lambda, a2);
        merge_runs(&mut c);
        let lossy = fit(&mut c);

        let pts = c.pts();
        let slides = pts.len() == 2 && matches!(pts[0].on, On::Upper | On::Lower);
        let t = if slides {
            if pts[0].on == On::Upper {
                mu_n
            } else {
                -mu_n
            }
        } else {
            let s: f64 = pts
                .windows(2)
                .map(|s| segment(s[0].x, s[0].u, s[1].x, s[1].u))
                .sum();
            (4.0 * input.g_star * s).clamp(-mu_n, mu_n)
        };
        let len = pts.len() - 1;
        for (i, p) in pts[..len].iter().enumerate() {
            h.x[i] = p.x;
            h.u[i] = p.u;
        }
        h.x[len..].fill(0.0);
        h.u[len..].fill(0.0);
        h.len = len as u8;
        h.edge = a;
        h.force = t;
        h.lossy = h.lossy.saturating_add(lossy);
        TangentialForce {
            force: t,
            sliding: slides,
        }
    }

    #[inline]
    fn force(h: &ExactHistory) -> f64 {
        h.force
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn input(n: f64, a: f64, d: f64) -> TangentialInput {
        TangentialInput {
            normal_force: n,
            contact_radius: a,
            g_star: 1.0e9,
            r_star: 1e-3,
            friction: 0.5,
            displacement: d,
        }
    }

    #[test]
    fn history_size_is_stated() {
        assert_eq!(std::mem::size_of::<ExactHistory>(), 280);
    }

    /// A segment of constant u gives 2u(x₁ − x₀); the full-slip line gives (4/3)λa³.
    #[test]
    fn segment_integral_closed_forms() {
        let (x0, x1, u) = (0.3, 0.7, 2.0);
        assert!((segment(x0, u, x1, u) - 2.0 * u * (x1 - x0)).abs() < 1e-15);
        let (lambda, a): (f64, f64) = (3.0, 0.8);
        let full = segment(0.0, lambda * a * a, a, 0.0);
        assert!((full - 4.0 / 3.0 * lambda * a.powi(3)).abs() < 1e-14);
        // a line split at an interior point integrates to the same
        let xm = 0.45;
        let um = lambda * (a * a - xm * xm);
        let split = segment(0.0, lambda * a * a, xm, um) + segment(xm, um, a, 0.0);
        assert!((split - full).abs() < 1e-14);
    }

    /// Initial stiffness 8G*a on a fresh contact held at constant a.
    #[test]
    fn initial_stiffness_is_mindlin() {
        let (n, a) = (1.0, 1e-4);
        let mut h = ExactHistory::default();
        MindlinDeresiewiczExact.update(&mut h, &input(n, a, 0.0));
        let d = 1e-12;
        let t = MindlinDeresiewiczExact
            .update(&mut h, &input(n, a, d))
            .force;
        let k = t / d;
        assert!((k / (8.0 * 1.0e9 * a) - 1.0).abs() < 1e-6, "k {k:e}");
    }

    /// Many reversals of growing amplitude while the contact grows fill the
    /// store: the count stays bounded, the overflow is counted, |T| ≤ μN.
    #[test]
    fn overflow_is_bounded_and_counted() {
        let mut h = ExactHistory::default();
        let mut a: f64 = 1e-4;
        for k in 0..400 {
            a *= 1.001;
            let n = (a / 1e-4).powi(3);
            let d = 1e-9 * ((k as f64) * 0.7).sin() * (1.0 + 0.01 * k as f64);
            let out = MindlinDeresiewiczExact.update(&mut h, &input(n, a, d));
            assert!(h.len as usize <= MAX_POINTS);
            assert!(out.force.abs() <= 0.5 * n * (1.0 + 1e-12));
            assert!(h.x[..h.len as usize].windows(2).all(|w| w[0] < w[1]));
            assert!(h.x[..h.len as usize].iter().all(|&x| x < h.edge));
        }
        assert!(h.lossy > 0, "the drive must overflow the store");
    }
}
