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
//! **Cost.** O(`MAX_POINTS`) per contact and step. The breakpoints are kept
//! as arrays and the line flags as bit masks over the points: a step clamps
//! every point in chunks of 8 lanes, finds the segments that cross a limit
//! line by shifts of the masks, computes only those crossings, drops the
//! interior points of runs on a line by the masks and integrates the segments
//! in chunks; the sum of the integrals stays sequential in the order of x. It
//! is compiled for AVX-512 and AVX2 ([`Isa`]), the per-point clamp in AVX2
//! instructions there (`avx2.rs`); on a CPU with AVX-512 the batch runs the
//! whole step in intrinsics instead (`avx512.rs`). Every
//! instruction set gives the bits of the first, point-by-point form
//! (`reference.rs`, held to them by the tests). Timings: docs/performance.md.
//!
//! **What settling piles use.** On the 12000-grain bench pile at μ = 0.5
//! (0.6 s settled, then 300 steps: 6.4·10⁶ contact-steps), 67 % of the
//! contacts enter a step with all 16 breakpoints. A crossing is inserted in
//! 92 % of the steps, a run on a limit line is merged in 56 %, and the store
//! overflows (a lossy merge) in 41 %. Only 4 % of the steps stick everywhere
//! and 2 % slide fully. A smaller store would therefore be lossy in most steps
//! of a settling pile, and no common case is frequent enough to be worth a
//! path of its own.

use super::{positive, Isa, TangentialBatch, TangentialForce, TangentialInput, TangentialLaw};
use crate::simd::sel;

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx2;
#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
mod avx512;
#[cfg(test)]
mod reference;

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

/// Lanes of the working arrays' chunks: the loops over points run in whole
/// chunks, which the compiler turns into SIMD code.
const CHUNK: usize = 8;
/// Capacity of the shifted field's arrays (≥ [`SHIFTED`] + 7, whole chunks).
const SW: usize = 32;
/// Capacity of the clamped field's arrays (≥ [`CLAMPED`] + 8, whole chunks).
const CW: usize = 64;
#[allow(clippy::manual_is_multiple_of)] // rust-version 1.85
const _: () = assert!(SW >= SHIFTED + 7 && SW % CHUNK == 0 && CW >= CLAMPED + 8 && CW % CHUNK == 0);

/// Working space of a step, reused from contact to contact (a step reads
/// nothing it has not written for the contact at hand). Entries beyond a
/// field's points are finite and unused.
#[derive(Clone, Copy)]
struct Work {
    /// The shifted field (x, u), the limit λ(a² − x²) at its points and its
    /// points clamped to the limit lines.
    wx: [f64; SW],
    wu: [f64; SW],
    lim: [f64; SW],
    pu: [f64; SW],
    /// The clamped field, with its crossings.
    cx: [f64; CW],
    cu: [f64; CW],
    /// Segment integrals, and the chords and changes of the overflow.
    seg: [f64; CW],
    chord: [f64; CW],
    change: [f64; CW],
}

impl Work {
    #[inline(always)]
    fn new() -> Self {
        Work {
            wx: [0.0; SW],
            wu: [0.0; SW],
            lim: [0.0; SW],
            pu: [0.0; SW],
            cx: [0.0; CW],
            cu: [0.0; CW],
            seg: [0.0; CW],
            chord: [0.0; CW],
            change: [0.0; CW],
        }
    }
}

/// The line flags of a field: bit i for point i, on the upper line, on the
/// lower one, or at the edge (where both meet, u = 0); neither is free.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Flags {
    upper: u64,
    lower: u64,
    edge: u64,
}

/// The clamped field's point count and flags, and the segments of the shifted
/// field that cross the upper and the lower line (bit i: points i, i + 1).
#[derive(Clone, Copy, Debug)]
#[cfg_attr(not(test), allow(dead_code))] // the crossings are counted by the tests
struct Clamp {
    n: usize,
    flags: Flags,
    cross_upper: u64,
    cross_lower: u64,
}

/// The low `n` bits set (`n` ≤ 63).
#[inline(always)]
fn low(n: usize) -> u64 {
    (1u64 << n) - 1
}

/// Whole chunks covering `n` entries.
#[inline(always)]
fn chunks(n: usize) -> usize {
    n.div_ceil(CHUNK)
}

/// ∫ u q^{−1/2} dq over the segment from (x0, u0) to (x1, u1), u linear in q = x²
/// (0 unless x1 > x0), written without a branch for SIMD lanes.
#[inline(always)]
fn segment(x0: f64, u0: f64, x1: f64, u1: f64) -> f64 {
    let s = 2.0 * (x1 - x0) * (u0 * (2.0 * x1 + x0) + u1 * (x1 + 2.0 * x0)) / (3.0 * (x1 + x0));
    sel(x1 <= x0, 0.0, s)
}

/// The stored field shifted by Δδ and carried to the new edge `a`, in
/// `w.wx`, `w.wu`: extended by the springs entering during the step, or cut
/// at `a` (linear in q). Returns its point count.
#[inline(always)]
fn shifted(w: &mut Work, h: &ExactHistory, a: f64, d: f64) -> usize {
    for i in 0..MAX_POINTS {
        w.wx[i] = h.x[i];
        w.wu[i] = h.u[i] + d;
    }
    // a history without an edge holds no field (a step always leaves edge = a
    // > 0 with its points; a hand-made or corrupted one may not)
    let mut n = if h.edge > 0.0 {
        usize::from(h.len).min(MAX_POINTS)
    } else {
        0
    };
    if n == 0 {
        w.wx[0] = 0.0;
        w.wu[0] = d;
        n = 1;
    }
    if h.edge > 0.0 {
        w.wx[n] = h.edge;
        w.wu[n] = d;
        n += 1;
    }
    if a > w.wx[n - 1] {
        // entering springs: u = Δδ (a² − q)/(a² − a₀²), the segment to (a, 0)
        w.wx[n] = a;
        w.wu[n] = 0.0;
        return n + 1;
    }
    // shrinking: cut at the first point at or beyond a (point 0 has x = 0 < a)
    let k = (1..n).find(|&i| w.wx[i] >= a).unwrap_or(n - 1);
    let (x0, u0, x1, u1) = (w.wx[k - 1], w.wu[k - 1], w.wx[k], w.wu[k]);
    let (q0, q1) = (x0 * x0, x1 * x1);
    let t = (a * a - q0) / (q1 - q0);
    w.wx[k] = a;
    w.wu[k] = u0 + t * (u1 - u0);
    k + 1
}

/// The per-point part of the clamp, as bit masks over the shifted field's
/// points: the flags, and where u − lim and u + lim are positive and nonzero.
#[derive(Clone, Copy, Debug, Default)]
struct PointMasks {
    edge: u64,
    upper: u64,
    lower: u64,
    up_pos: u64,
    up_nz: u64,
    lo_pos: u64,
    lo_nz: u64,
}

/// How the per-point clamp runs: in portable lanes, or in AVX2 instructions
/// (`avx2.rs`); both give the same bits.
trait ClampPoints: Copy {
    /// For each of the `n` points of `w.wx`, `w.wu`: the limit λ(a² − x²) into
    /// `w.lim`, the value clamped to ±lim into `w.pu` (whole chunks written),
    /// and the masks.
    fn clamp(self, w: &mut Work, n: usize, lambda: f64, a2: f64) -> PointMasks;
}

/// The per-point clamp in portable lanes.
#[derive(Clone, Copy)]
struct Portable;

impl ClampPoints for Portable {
    #[inline(always)]
    fn clamp(self, w: &mut Work, n: usize, lambda: f64, a2: f64) -> PointMasks {
        let mut m = PointMasks::default();
        // masks combined without short circuits, so that the lanes run in SIMD
        for ch in 0..chunks(n) {
            let at = ch * CHUNK;
            let (mut e, mut up, mut lo) = (0u8, 0u8, 0u8);
            let (mut upp, mut upz, mut lop, mut loz) = (0u8, 0u8, 0u8, 0u8);
            for l in 0..CHUNK {
                let (x, u) = (w.wx[at + l], w.wu[at + l]);
                let lm = lambda * (a2 - x * x);
                w.lim[at + l] = lm;
                let on_edge = lm <= 0.0;
                let on_upper = !on_edge & (u >= lm);
                let on_lower = !on_edge & !on_upper & (u <= -lm);
                w.pu[at + l] = sel(on_edge, 0.0, sel(on_upper, lm, sel(on_lower, -lm, u)));
                e |= u8::from(on_edge) << l;
                up |= u8::from(on_upper) << l;
                lo |= u8::from(on_lower) << l;
                let (fu, fl) = (u - lm, u + lm);
                upp |= u8::from(fu > 0.0) << l;
                upz |= u8::from(fu != 0.0) << l;
                lop |= u8::from(fl > 0.0) << l;
                loz |= u8::from(fl != 0.0) << l;
            }
            m.edge |= u64::from(e) << at;
            m.upper |= u64::from(up) << at;
            m.lower |= u64::from(lo) << at;
            m.up_pos |= u64::from(upp) << at;
            m.up_nz |= u64::from(upz) << at;
            m.lo_pos |= u64::from(lop) << at;
            m.lo_nz |= u64::from(loz) << at;
        }
        m
    }
}

impl PointMasks {
    /// The flags of the `n` points, and the segments i (points i, i + 1) that
    /// cross the upper and the lower line: where the sign of u ∓ lim changes
    /// between the ends, neither end on the line.
    #[inline(always)]
    fn segments(self, n: usize) -> (Flags, u64, u64) {
        let points = low(n);
        let flags = Flags {
            upper: self.upper & points,
            lower: self.lower & points,
            edge: self.edge & points,
        };
        let segs = low(n - 1);
        let cross = |pos: u64, nz: u64| (pos ^ (pos >> 1)) & nz & (nz >> 1) & segs;
        (
            flags,
            cross(self.up_pos, self.up_nz),
            cross(self.lo_pos, self.lo_nz),
        )
    }
}

/// The `n`-point shifted field clamped to the limit lines ±λ(a² − x²), with a
/// breakpoint wherever a segment crosses one (u and the lines are linear in q
/// between points), in the order of x, in `w.cx`, `w.cu`.
#[inline(always)]
fn clamped<P: ClampPoints>(p: P, w: &mut Work, n: usize, lambda: f64, a2: f64) -> Clamp {
    let (flags, cross_upper, cross_lower) = p.clamp(w, n, lambda, a2).segments(n);
    let (n, flags) = insert_crossings(w, n, flags, (cross_upper, cross_lower), lambda, a2);
    Clamp {
        n,
        flags,
        cross_upper,
        cross_lower,
    }
}

/// The clamped points (`w.wx`, `w.pu`, with `flags`) and the crossings of the
/// segments of `cross` (upper, lower) that lie inside them, in the order of x,
/// into `w.cx`, `w.cu`: the point count and flags. Reads `w.wu` and `w.lim`.
#[inline(always)]
fn insert_crossings(
    w: &mut Work,
    n: usize,
    flags: Flags,
    cross: (u64, u64),
    lambda: f64,
    a2: f64,
) -> (usize, Flags) {
    let (cross_upper, cross_lower) = cross;
    let mut out = Flags::default();
    let (mut m, mut next) = (0, 0);
    let mut bits = cross_upper | cross_lower;
    while bits != 0 {
        let i = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        let (cu, cl) = (cross_upper >> i & 1 != 0, cross_lower >> i & 1 != 0);
        let (x0, x1, u0, u1) = (w.wx[i], w.wx[i + 1], w.wu[i], w.wu[i + 1]);
        let (q0, q1) = (x0 * x0, x1 * x1);
        let (l0, l1) = (w.lim[i], w.lim[i + 1]);
        let (up0, up1) = (u0 - l0, u1 - l1);
        let (lo0, lo1) = (u0 + l0, u1 + l1);
        let (tu, tl) = (up0 / (up0 - up1), lo0 / (lo0 - lo1));
        let (qu, ql) = (q0 + tu * (q1 - q0), q0 + tl * (q1 - q0));
        let vu = cu && qu > q0 && qu < q1;
        let vl = cl && ql > q0 && ql < q1;
        if !vu && !vl {
            continue;
        }
        // where the segment crosses, in the order of q; a tie puts the upper
        // line first
        let upper = (qu, lambda * (a2 - qu), true, vu);
        let lower = (ql, -lambda * (a2 - ql), false, vl);
        let order = if cl && (!cu || tl < tu) {
            [lower, upper]
        } else {
            [upper, lower]
        };
        // the points up to i, then the crossings kept
        m = copy_block(w, &mut out, flags, next, i + 1, m);
        next = i + 1;
        for (q, u, on_upper, keep) in order {
            if keep {
                w.cx[m] = q.sqrt();
                w.cu[m] = u;
                if on_upper {
                    out.upper |= 1 << m;
                } else {
                    out.lower |= 1 << m;
                }
                m += 1;
            }
        }
    }
    (copy_block(w, &mut out, flags, next, n, m), out)
}

/// Copies the clamped points `from..to` of the shifted field to the clamped
/// field at `at`, with their flags; returns the position after them. Copies
/// whole chunks: the entries beyond are written over later or unused.
#[inline(always)]
fn copy_block(
    w: &mut Work,
    out: &mut Flags,
    flags: Flags,
    from: usize,
    to: usize,
    at: usize,
) -> usize {
    let len = to - from;
    let mut k = 0;
    while k < len {
        // from + k + 8 ≤ n + 7 ≤ SW and at + k + 8 ≤ at + len + 7 ≤ CW
        let (src, dst) = (from + k, at + k);
        w.cx[dst..dst + CHUNK].copy_from_slice(&w.wx[src..src + CHUNK]);
        w.cu[dst..dst + CHUNK].copy_from_slice(&w.pu[src..src + CHUNK]);
        k += CHUNK;
    }
    let take = |f: u64| ((f >> from) & low(len)) << at;
    out.upper |= take(flags.upper);
    out.lower |= take(flags.lower);
    out.edge |= take(flags.edge);
    at + len
}

/// The interior points of runs lying on one limit line (each neighbour on the
/// same line or at the edge), whose removal is exact: bits 1..n − 1.
#[inline(always)]
fn interior_of_runs(f: Flags, n: usize) -> u64 {
    let ue = f.upper | f.edge;
    let le = f.lower | f.edge;
    let inside = (f.upper & (ue << 1) & (ue >> 1)) | (f.lower & (le << 1) & (le >> 1));
    inside & low(n - 1) & !1
}

/// Drops the interior points of runs on one limit line from the `n`-point
/// clamped field (exact: they are collinear), moving the others down by
/// `compress`; returns the point count. The flags are not updated: from here
/// on only point 0's is read, and point 0 stays.
#[inline(always)]
fn merge_runs(
    w: &mut Work,
    flags: Flags,
    n: usize,
    compress: impl Fn(&mut [f64; CW], u64, usize),
) -> usize {
    let inside = interior_of_runs(flags, n);
    if inside == 0 {
        return n;
    }
    let keep = low(n) & !inside;
    compress(&mut w.cx, keep, n);
    compress(&mut w.cu, keep, n);
    keep.count_ones() as usize
}

/// Keeps the entries of `keep` among the first `n` of `v`, in order, at its start.
#[inline(always)]
fn compress(v: &mut [f64; CW], keep: u64, n: usize) {
    let mut out = 0;
    for i in 0..n {
        v[out] = v[i];
        out += (keep >> i & 1) as usize;
    }
}

/// The segment integrals of the clamped field (`seg[i]` from point i to i + 1,
/// for i < n − 1).
#[inline(always)]
fn segments(w: &mut Work, n: usize) {
    for ch in 0..chunks(n - 1) {
        let at = ch * CHUNK;
        let (x, u) = (&w.cx[at..at + CHUNK + 1], &w.cu[at..at + CHUNK + 1]);
        let s = &mut w.seg[at..at + CHUNK];
        for l in 0..CHUNK {
            s[l] = segment(x[l], u[l], x[l + 1], u[l + 1]);
        }
    }
}

/// Removes interior points of the `n`-point clamped field, least change of
/// ∫u q^{−1/2}dq first, until at most `MAX_POINTS` remain besides the edge;
/// `seg` holds the segment integrals on entry and on return (unless it returns
/// `false` in the third place: then they are to be recomputed). Returns the
/// point count and the number removed.
#[inline(always)]
fn fit(w: &mut Work, mut n: usize) -> (usize, u16, bool) {
    let mut removed = 0;
    let mut exact = true;
    while n > MAX_POINTS + 1 {
        // candidate i = j + 1, between points j and j + 2
        for ch in 0..chunks(n - 2) {
            let at = ch * CHUNK;
            let (x, u) = (&w.cx[at..at + CHUNK + 2], &w.cu[at..at + CHUNK + 2]);
            let sg = &w.seg[at..at + CHUNK + 1];
            let (cd, cg) = (&mut w.chord[at..at + CHUNK], &mut w.change[at..at + CHUNK]);
            for l in 0..CHUNK {
                let s = segment(x[l], u[l], x[l + 2], u[l + 2]);
                cd[l] = s;
                cg[l] = (sg[l] + sg[l + 1] - s).abs();
            }
        }
        let mut best = (f64::INFINITY, 0, 0.0);
        for j in 0..n - 2 {
            if w.change[j] < best.0 {
                best = (w.change[j], j, w.chord[j]);
            }
        }
        // none finite: the first point goes, as the point-by-point form does
        exact &= best.0 < f64::INFINITY;
        let (_, j, s) = best;
        let i = j + 1;
        w.cx.copy_within(i + 1..n, i);
        w.cu.copy_within(i + 1..n, i);
        w.seg.copy_within(i + 1..n - 1, i);
        w.seg[i - 1] = s;
        n -= 1;
        removed += 1;
    }
    (n, removed, exact)
}

/// What a step needs of its input besides the history.
#[derive(Clone, Copy)]
struct Params {
    /// The contact radius a and a².
    a: f64,
    a2: f64,
    /// μN, the force of full sliding.
    mu_n: f64,
    /// λ = 3μN/(16 G* a³), the slope of the limit lines in q.
    lambda: f64,
    /// Δδ.
    d: f64,
    /// G*.
    g_star: f64,
}

/// The parameters of a step, or `None` after resetting `h` (μ = 0, an open
/// contact or non-finite input: no force, fresh memory).
#[inline(always)]
fn begin(h: &mut ExactHistory, input: &TangentialInput) -> Option<Params> {
    let a = input.contact_radius;
    let mu_n = input.friction * input.normal_force;
    let lambda = 3.0 * mu_n / (16.0 * input.g_star * a * a * a);
    let d = input.displacement;
    if !positive(mu_n) || !positive(a) || !lambda.is_finite() || !d.is_finite() {
        *h = ExactHistory::default();
        return None;
    }
    Some(Params {
        a,
        a2: a * a,
        mu_n,
        lambda,
        d,
        g_star: input.g_star,
    })
}

/// The end of a step: T from the `n`-point field of `w` (its segment
/// integrals in `w.seg`; `flags` read at point 0 only), written back to `h`
/// with the `lossy` merges of the step.
#[inline(always)]
fn finish(
    h: &mut ExactHistory,
    w: &Work,
    n: usize,
    flags: Flags,
    lossy: u16,
    p: &Params,
) -> TangentialForce {
    let slides = n == 2 && (flags.upper | flags.lower) & 1 != 0;
    let t = if slides {
        if flags.upper & 1 != 0 {
            p.mu_n
        } else {
            -p.mu_n
        }
    } else {
        let s: f64 = w.seg[..n - 1].iter().sum();
        (4.0 * p.g_star * s).clamp(-p.mu_n, p.mu_n)
    };
    let len = n - 1;
    for i in 0..MAX_POINTS {
        h.x[i] = sel(i < len, w.cx[i], 0.0);
        h.u[i] = sel(i < len, w.cu[i], 0.0);
    }
    h.len = len as u8;
    h.edge = p.a;
    h.force = t;
    h.lossy = h.lossy.saturating_add(lossy);
    TangentialForce {
        force: t,
        sliding: slides,
    }
}

/// One step of the law on `h`: the arithmetic of the point-by-point form (the
/// tests hold it to the same bits), laid out as arrays over the breakpoints
/// with the line flags as bit masks.
#[inline(always)]
fn step<P: ClampPoints>(
    clamp: P,
    h: &mut ExactHistory,
    input: &TangentialInput,
    w: &mut Work,
) -> TangentialForce {
    let Some(p) = begin(h, input) else {
        return TangentialForce::default();
    };
    let n = shifted(w, h, p.a, p.d);
    let Clamp { n, flags, .. } = clamped(clamp, w, n, p.lambda, p.a2);
    let n = merge_runs(w, flags, n, compress);
    segments(w, n);
    let (n, lossy, exact) = fit(w, n);
    if !exact {
        segments(w, n);
    }
    finish(h, w, n, flags, lossy, &p)
}

/// [`step`] for every contact of a batch, compiled for AVX-512.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
fn batch_avx512(h: &mut [ExactHistory], b: &mut TangentialBatch<'_>) {
    batch_body(Portable, h, b)
}

/// [`step`] for every contact of a batch, compiled for AVX2, its per-point
/// clamp in AVX2 instructions.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn batch_avx2(h: &mut [ExactHistory], b: &mut TangentialBatch<'_>) {
    batch_body(avx2::Avx2::new(), h, b)
}

#[inline(always)]
fn batch_body<P: ClampPoints>(p: P, h: &mut [ExactHistory], b: &mut TangentialBatch<'_>) {
    let mut work = Work::new();
    for k in 0..b.len() {
        let out = step(p, &mut h[b.index[k] as usize], &b.input(k), &mut work);
        b.force[k] = out.force;
        b.sliding[k] = out.sliding;
    }
}

impl TangentialLaw for MindlinDeresiewiczExact {
    type History = ExactHistory;
    const NAME: &'static str = "mindlin-deresiewicz-exact";

    fn update(&self, h: &mut ExactHistory, input: &TangentialInput) -> TangentialForce {
        step(Portable, h, input, &mut Work::new())
    }

    #[allow(unsafe_code)]
    fn update_batch(&self, h: &mut [ExactHistory], b: &mut TangentialBatch<'_>) {
        #[cfg(target_arch = "x86_64")]
        match Isa::detect() {
            // SAFETY: Isa::detect reports only features detected on this CPU,
            // and POPCNT is detected here.
            Isa::Avx512 if avx512::supported() => return unsafe { avx512::batch(h, b) },
            // SAFETY: Isa::detect reports only features detected on this CPU.
            Isa::Avx512 => return unsafe { batch_avx512(h, b) },
            // SAFETY: as above.
            Isa::Avx2 => return unsafe { batch_avx2(h, b) },
            Isa::Baseline => {}
        }
        batch_body(Portable, h, b)
    }

    #[inline]
    fn force(h: &ExactHistory) -> f64 {
        h.force
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A random drive of one contact: the radius a random walk (growing and
    /// shrinking, now and then opening), N from Hertz with a little noise, Δδ
    /// of random sign and size relative to the slip displacement λa², so that
    /// sticking, partial and full slip, reversals and overflow all occur.
    fn drive(seed: u64, steps: usize) -> Vec<TangentialInput> {
        let mut state = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64) / ((1u64 << 53) as f64)
        };
        let mut a: f64 = 1e-4;
        let mut out = Vec::with_capacity(steps);
        let (mut trend, mut spell) = (0.0, 1.0);
        for k in 0..steps {
            if k % 100 == 0 {
                // spells of steady growth (which add a breakpoint a step), of
                // shrinking, and of jitter
                trend = [0.002, -0.001, 0.0][(next() * 3.0) as usize % 3];
                spell = [1e-4, 1e-2, 1.0][(next() * 3.0) as usize % 3];
            }
            let r = next();
            a *= 1.0 + trend + 0.004 * (next() - 0.5) * if r < 0.1 { 10.0 } else { 1.0 };
            let open = next() < 0.005;
            let n = (a / 1e-4).powi(3) * (1.0 + 0.01 * (next() - 0.5));
            let slip = 3.0 * 0.5 * n / (16.0 * 1.0e9 * a);
            let scale = spell * [1e-4, 1e-2, 0.3, 3.0][(next() * 4.0) as usize % 4];
            let d = slip * scale * (next() - 0.45);
            let mut i = input(if open { 0.0 } else { n }, a, d);
            if next() < 0.02 {
                i.displacement = 0.0;
            }
            out.push(i);
        }
        out
    }

    fn bits(h: &ExactHistory) -> Vec<u64> {
        h.x.iter()
            .chain(&h.u)
            .chain([&h.edge, &h.force])
            .map(|v| v.to_bits())
            .chain([u64::from(h.len), u64::from(h.lossy)])
            .collect()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The array form gives the bits of the point-by-point form, step by
        /// step, on random drives (every case of the step is visited: see
        /// `random_drives_visit_every_case`).
        #[test]
        fn array_form_gives_the_bits_of_the_point_form(seed in any::<u64>()) {
            let (mut new, mut old) = (ExactHistory::default(), ExactHistory::default());
            // one working space for the whole drive, as a batch reuses it
            let mut work = Work::new();
            for (k, i) in drive(seed, 600).iter().enumerate() {
                let (a, b) = (step(Portable, &mut new, i, &mut work), reference::update(&mut old, i));
                prop_assert_eq!(a.force.to_bits(), b.force.to_bits(), "step {}", k);
                prop_assert_eq!(a.sliding, b.sliding, "step {}", k);
                prop_assert_eq!(bits(&new), bits(&old), "step {}", k);
            }
        }

        /// The step with the AVX2 clamp gives the bits of the point-by-point
        /// form, step by step, on the same random drives (where this CPU runs it).
        #[test]
        fn avx2_step_gives_the_bits_of_the_point_form(seed in any::<u64>()) {
            #[cfg(target_arch = "x86_64")]
            if std::is_x86_feature_detected!("avx2") {
                #[target_feature(enable = "avx2")]
                fn avx2_step(h: &mut ExactHistory, i: &TangentialInput, w: &mut Work) -> TangentialForce {
                    step(avx2::Avx2::new(), h, i, w)
                }
                let (mut new, mut old) = (ExactHistory::default(), ExactHistory::default());
                let mut work = Work::new();
                for (k, i) in drive(seed, 600).iter().enumerate() {
                    // SAFETY: the CPU has AVX2.
                    #[allow(unsafe_code)]
                    let a = unsafe { avx2_step(&mut new, i, &mut work) };
                    let b = reference::update(&mut old, i);
                    prop_assert_eq!(a.force.to_bits(), b.force.to_bits(), "step {}", k);
                    prop_assert_eq!(a.sliding, b.sliding, "step {}", k);
                    prop_assert_eq!(bits(&new), bits(&old), "step {}", k);
                }
            }
        }

        /// The AVX-512 step gives the bits of the point-by-point form, step by
        /// step, on the same random drives (where this CPU runs it).
        #[test]
        fn avx512_step_gives_the_bits_of_the_point_form(seed in any::<u64>()) {
            #[cfg(target_arch = "x86_64")]
            if avx512::supported() {
                let (mut new, mut old) = (ExactHistory::default(), ExactHistory::default());
                let mut scratch = Work::new();
                for (k, i) in drive(seed, 600).iter().enumerate() {
                    // SAFETY: avx512::supported() checked the CPU's features.
                    #[allow(unsafe_code)]
                    let a = unsafe { avx512::step(&mut new, i, &mut scratch) };
                    let b = reference::update(&mut old, i);
                    prop_assert_eq!(a.force.to_bits(), b.force.to_bits(), "step {}", k);
                    prop_assert_eq!(a.sliding, b.sliding, "step {}", k);
                    prop_assert_eq!(bits(&new), bits(&old), "step {}", k);
                }
            }
        }
    }

    /// Every instruction set's batch gives the bits of the scalar step.
    #[test]
    fn every_instruction_set_gives_the_same_bits() {
        let contacts = 40;
        let drives: Vec<_> = (0..contacts).map(|c| drive(c as u64, 300)).collect();
        let run = |batch: &dyn Fn(&mut [ExactHistory], &mut TangentialBatch<'_>)| {
            let mut h = vec![ExactHistory::default(); contacts];
            let mut out = Vec::new();
            let mut scratch = super::super::BatchScratch::default();
            #[allow(clippy::needless_range_loop)] // step k of every drive
            for k in 0..300 {
                // contacts in reverse order through the index
                let index: Vec<u32> = (0..contacts as u32).rev().collect();
                let pick = |f: fn(&TangentialInput) -> f64| -> Vec<f64> {
                    index.iter().map(|&c| f(&drives[c as usize][k])).collect()
                };
                let (nf, ca, rs, dd) = (
                    pick(|i| i.normal_force),
                    pick(|i| i.contact_radius),
                    pick(|i| i.r_star),
                    pick(|i| i.displacement),
                );
                let mut force = vec![0.0; contacts];
                let mut sliding = vec![false; contacts];
                let mut b = TangentialBatch {
                    index: &index,
                    normal_force: &nf,
                    contact_radius: &ca,
                    r_star: &rs,
                    displacement: &dd,
                    g_star: 1.0e9,
                    friction: 0.5,
                    force: &mut force,
                    sliding: &mut sliding,
                    scratch: &mut scratch,
                };
                batch(&mut h, &mut b);
                out.extend(force.iter().map(|f| f.to_bits()));
                out.extend(sliding.iter().map(|&s| u64::from(s)));
                out.extend(h.iter().flat_map(bits));
            }
            out
        };
        let scalar = run(&|h, b| {
            for k in 0..b.len() {
                let out = reference::update(&mut h[b.index[k] as usize], &b.input(k));
                b.force[k] = out.force;
                b.sliding[k] = out.sliding;
            }
        });
        let each = run(&|h, b| super::super::update_each(&MindlinDeresiewiczExact, h, b));
        assert_eq!(scalar, each, "update");
        let body = run(&|h, b| batch_body(Portable, h, b));
        assert_eq!(scalar, body, "baseline batch");
        let dispatched = run(&|h, b| MindlinDeresiewiczExact.update_batch(h, b));
        assert_eq!(scalar, dispatched, "{:?}", Isa::detect());
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        {
            if Isa::best_supported() == Isa::Avx512 {
                // SAFETY: the CPU has AVX-512 F, DQ and VL
                let v = run(&|h, b| unsafe { batch_avx512(h, b) });
                assert_eq!(scalar, v, "avx512");
            }
            if avx512::supported() {
                // SAFETY: the CPU has AVX-512 F, DQ and VL and POPCNT
                let v = run(&|h, b| unsafe { avx512::batch(h, b) });
                assert_eq!(scalar, v, "avx512 intrinsics");
            }
            if std::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2
                let v = run(&|h, b| unsafe { batch_avx2(h, b) });
                assert_eq!(scalar, v, "avx2");
            }
        }
    }

    /// A jagged stuck field (a growing contact whose Δδ alternates in sign,
    /// 40 steps) unloaded 1000-fold in one step: most of its points leave the
    /// shrunken limit lines, crossings are inserted on most segments and the
    /// store sheds many points in one step, as the point-by-point form does.
    #[test]
    fn a_sudden_unloading_removes_many_points_as_the_point_form_does() {
        let (mut new, mut old) = (ExactHistory::default(), ExactHistory::default());
        let mut work = Work::new();
        let mut a: f64 = 1e-4;
        let mut inputs = Vec::new();
        for k in 0..40 {
            a *= 1.002;
            let n = (a / 1e-4).powi(3);
            let slip = 3.0 * 0.5 * n / (16.0 * 1.0e9 * a);
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            inputs.push(input(n, a, sign * 1e-4 * slip));
        }
        let n_last = (a / 1e-4).powi(3);
        inputs.push(input(1e-3 * n_last, a, 0.0));
        let mut removed = 0;
        #[cfg(target_arch = "x86_64")]
        let (mut vec, mut scratch) = (ExactHistory::default(), Work::new());
        for (k, i) in inputs.iter().enumerate() {
            let before = new.lossy;
            let (x, y) = (
                step(Portable, &mut new, i, &mut work),
                reference::update(&mut old, i),
            );
            assert_eq!(x.force.to_bits(), y.force.to_bits(), "step {k}");
            assert_eq!(bits(&new), bits(&old), "step {k}");
            #[cfg(target_arch = "x86_64")]
            if avx512::supported() {
                // SAFETY: avx512::supported() checked the CPU's features.
                #[allow(unsafe_code)]
                let v = unsafe { avx512::step(&mut vec, i, &mut scratch) };
                assert_eq!(v.force.to_bits(), y.force.to_bits(), "avx512 step {k}");
                assert_eq!(bits(&vec), bits(&old), "avx512 step {k}");
            }
            removed = new.lossy - before;
        }
        assert!(removed > 4, "the last step removed {removed}");
    }

    /// Overflow with a tie: a full store whose field is zero at its 16 points
    /// (u = −Δδ before the shift, 0 after it, exactly), the old edge at u = Δδ
    /// and a growing contact give 18 points; removing any of points 1 to 14
    /// changes the integral by exactly 0. Every form removes the first of them,
    /// point 1, and gives the same bits (a "last of the least" rule would remove
    /// point 14).
    #[test]
    fn an_overflow_tie_removes_the_first_of_the_least_changes_in_every_form() {
        let (a, d) = (1e-4, 1e-9);
        let mut h = ExactHistory {
            len: MAX_POINTS as u8,
            edge: 9e-5,
            ..ExactHistory::default()
        };
        for k in 0..MAX_POINTS {
            h.x[k] = k as f64 * 5e-6;
            h.u[k] = -d;
        }
        let i = input(1.0, a, d);
        let mut forms = vec![("point form", h)];
        let mut portable = h;
        step(Portable, &mut portable, &i, &mut Work::new());
        forms.push(("array form", portable));
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        {
            if avx512::supported() {
                let mut v = h;
                // SAFETY: avx512::supported() checked the CPU's features.
                unsafe { avx512::step(&mut v, &i, &mut Work::new()) };
                forms.push(("avx512", v));
            }
            if std::is_x86_feature_detected!("avx2") {
                let mut v = h;
                // SAFETY: the CPU has AVX2.
                unsafe { step(avx2::Avx2::new(), &mut v, &i, &mut Work::new()) };
                forms.push(("avx2", v));
            }
        }
        reference::update(&mut forms[0].1, &i);
        let want = forms[0].1;
        assert_eq!(want.lossy, 1, "one point removed");
        assert_eq!(usize::from(want.len), MAX_POINTS);
        assert_eq!(want.x[1], h.x[2], "point 1 removed: {:?}", want.x);
        assert_eq!(want.x[MAX_POINTS - 1], h.edge, "the old edge kept");
        for (name, v) in &forms {
            assert_eq!(bits(v), bits(&want), "{name}");
        }
    }

    /// Overflow where changes are not finite (a field holding NaN): those
    /// candidates are passed over; when none is finite the first interior point
    /// goes and the segments are to be recomputed. The array form's and the
    /// AVX-512 form's removals agree bit for bit.
    #[test]
    fn an_overflow_without_finite_changes_removes_the_first_point_in_every_form() {
        let n = MAX_POINTS + 3;
        // (the NaN points, the point the fit must remove first)
        for (nan, first) in [
            (vec![], None),
            ((0..n - 1).collect::<Vec<_>>(), Some(1)),
            ((0..9).collect(), None),
        ] {
            let mut w = Work::new();
            for k in 0..n {
                w.cx[k] = k as f64 * 1e-5;
                // a bumpy field, so that the finite changes differ
                w.cu[k] = if nan.contains(&k) {
                    f64::NAN
                } else {
                    1e-9 * ((k * 7 % 5) as f64 - 2.0)
                };
            }
            w.cu[n - 1] = 0.0;
            segments(&mut w, n);
            let before = w;
            let (m, removed, exact) = fit(&mut w, n);
            assert_eq!((m, removed), (MAX_POINTS + 1, 2), "NaN at {nan:?}");
            assert_eq!(exact, first.is_none(), "NaN at {nan:?}");
            if let Some(i) = first {
                // the first point, twice: 1 and then the old 2
                assert_eq!(w.cx[i], before.cx[i + 2], "NaN at {nan:?}");
            }
            #[cfg(target_arch = "x86_64")]
            if avx512::supported() {
                let mut v = before;
                // SAFETY: avx512::supported() checked the CPU's features.
                #[allow(unsafe_code)]
                let got = unsafe { avx512::fit(&mut v, n) };
                assert_eq!(got, (m, removed, exact), "NaN at {nan:?}");
                let b = |w: &Work| -> Vec<u64> {
                    w.cx[..m]
                        .iter()
                        .chain(&w.cu[..m])
                        .chain(&w.seg[..m - 1])
                        .map(|x| x.to_bits())
                        .collect()
                };
                assert_eq!(b(&v), b(&w), "NaN at {nan:?}");
            }
        }
    }

    /// The random drives reach every branch of a step: crossings inserted,
    /// runs merged, overflow, full sliding, sticking, reset.
    #[test]
    fn random_drives_visit_every_case() {
        let (mut crossings, mut merged, mut lossy, mut slides, mut sticks, mut resets) =
            (0, 0, 0, 0, 0, 0);
        let (mut both_lines, mut cuts) = (0, 0);
        for seed in 0..16 {
            let mut h = ExactHistory::default();
            for i in drive(seed, 600) {
                let before = h;
                let a2 = i.contact_radius * i.contact_radius;
                let mut work = Work::new();
                let out = step(Portable, &mut h, &i, &mut work);
                if h.len == 0 {
                    resets += 1;
                    continue;
                }
                let mu_n = i.friction * i.normal_force;
                let lambda = 3.0 * mu_n / (16.0 * i.g_star * a2 * i.contact_radius);
                let n = shifted(&mut work, &before, i.contact_radius, i.displacement);
                let c = clamped(Portable, &mut work, n, lambda, a2);
                crossings += usize::from(c.n > n);
                both_lines += usize::from(c.cross_upper & c.cross_lower != 0);
                cuts += usize::from(i.contact_radius < before.edge);
                merged += usize::from(interior_of_runs(c.flags, c.n) != 0);
                lossy += usize::from(h.lossy > before.lossy);
                slides += usize::from(out.sliding);
                let f = c.flags;
                sticks += usize::from((f.upper | f.lower | f.edge) & low(c.n - 1) == 0);
            }
        }
        for (name, k) in [
            ("crossings", crossings),
            ("merged runs", merged),
            ("lossy", lossy),
            ("slides", slides),
            ("sticks", sticks),
            ("resets", resets),
            ("segments crossing both lines", both_lines),
            ("shrinking cuts", cuts),
        ] {
            assert!(k > 20, "{name}: {k}");
        }
    }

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

    /// A history that lists points but has no edge (hand-made or corrupted:
    /// every step leaves edge = a > 0) is stepped as a fresh contact by every
    /// form, without a panic.
    #[test]
    fn a_history_without_an_edge_steps_as_a_fresh_contact() {
        let i = input(1.0, 0.5e-4, 1e-9);
        let mut fresh = ExactHistory::default();
        let expected = step(Portable, &mut fresh, &i, &mut Work::new());
        for edge in [0.0, -1.0, f64::NAN] {
            let mut bad = ExactHistory {
                len: 1,
                edge,
                ..ExactHistory::default()
            };
            bad.x[0] = 1.0;
            bad.u[0] = 1e-9;
            let mut h = bad;
            let out = step(Portable, &mut h, &i, &mut Work::new());
            assert_eq!(out.force.to_bits(), expected.force.to_bits(), "edge {edge}");
            assert_eq!(bits(&h), bits(&fresh), "edge {edge}");
            #[cfg(target_arch = "x86_64")]
            if avx512::supported() {
                let mut h = bad;
                // SAFETY: avx512::supported() checked the CPU's features.
                #[allow(unsafe_code)]
                let out = unsafe { avx512::step(&mut h, &i, &mut Work::new()) };
                assert_eq!(
                    out.force.to_bits(),
                    expected.force.to_bits(),
                    "avx512, edge {edge}"
                );
                assert_eq!(bits(&h), bits(&fresh), "avx512, edge {edge}");
            }
        }
        assert!(expected.force > 0.0);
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
