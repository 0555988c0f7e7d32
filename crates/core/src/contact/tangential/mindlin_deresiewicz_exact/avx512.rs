//! The step of `mindlin-deresiewicz-exact` written with AVX-512 instructions:
//! the same operations in the same order as the portable array form (so the
//! same bits, held to the point-by-point form by the tests), with the field's
//! line flags kept as bit masks over its points instead of bytes.
//!
//! - **Shifted field:** the 16 stored points in two registers, the fresh point,
//!   the old edge and the new edge blended in at their lanes.
//! - **Clamp and crossing tests:** three registers of points; the per-segment
//!   test "the sign of u ∓ λ(a² − q) changes" is a shift and an exclusive or of
//!   the per-point masks (bit i against bit i + 1).
//! - **Crossings:** computed only for the set bits, in order; the clamped
//!   field is assembled forward in blocks of 8 lanes, the flags by shifts.
//! - **Runs on a limit line:** the interior points are found by shifts of the
//!   masks and dropped by `vcompresspd`. After that only point 0's flag is
//!   read (full sliding), and point 0 is never dropped, so the masks are not
//!   carried further.
//! - **Overflow:** the least change is found by a vector minimum and the first
//!   lane equal to it (the portable form's strict `<` keeps the first).
//!
//! The sum of the segment integrals stays sequential, in the order of x.

use super::{
    begin, finish, insert_crossings, low, merge_runs, ExactHistory, Flags, PointMasks,
    TangentialBatch, TangentialForce, TangentialInput, Work, CW, MAX_POINTS,
};
use core::arch::x86_64::*;

/// Lanes of a register of `f64`.
const L: usize = 8;

/// Whether this CPU runs [`batch`]: AVX-512 F, DQ and VL, and POPCNT.
pub(super) fn supported() -> bool {
    super::Isa::best_supported() == super::Isa::Avx512 && std::is_x86_feature_detected!("popcnt")
}

/// [`super::step`] for every contact of a batch.
#[target_feature(enable = "avx512f,avx512dq,avx512vl,popcnt")]
pub(super) fn batch(h: &mut [ExactHistory], b: &mut TangentialBatch<'_>) {
    let mut s = Work::new();
    for k in 0..b.len() {
        let out = step(&mut h[b.index[k] as usize], &b.input(k), &mut s);
        b.force[k] = out.force;
        b.sliding[k] = out.sliding;
    }
}

/// One step of the law on `h`, with the bits of [`super::step`].
#[target_feature(enable = "avx512f,avx512dq,avx512vl,popcnt")]
#[inline]
pub(super) fn step(h: &mut ExactHistory, input: &TangentialInput, s: &mut Work) -> TangentialForce {
    let Some(p) = begin(h, input) else {
        return TangentialForce::default();
    };
    let (x, u, n) = shifted(h, p.a, p.d);
    let (n, flags) = clamped(s, &x, &u, n, p.lambda, p.a2);
    let n = merge_runs(s, flags, n, |v, keep, n| compress(v, keep, n));
    segments(s, n);
    let (n, lossy, exact) = fit(s, n);
    if !exact {
        segments(s, n);
    }
    finish(h, s, n, flags, lossy, &p)
}

/// [`super::fit`]: removes interior points of the `n`-point clamped field, least
/// change first (the first of equal changes; the first point when no change is
/// finite), until at most `MAX_POINTS` remain besides the edge. Returns the point
/// count, the number removed and whether every change was finite (if not, `seg`
/// is to be recomputed).
#[target_feature(enable = "avx512f,avx512dq,avx512vl,popcnt")]
#[inline]
pub(super) fn fit(s: &mut Work, mut n: usize) -> (usize, u16, bool) {
    let mut lossy = 0u16;
    let mut exact = true;
    while n > MAX_POINTS + 1 {
        let (j, chord) = least_change(s, n);
        exact &= j.is_some();
        let i = j.unwrap_or(0) + 1;
        shift_down(&mut s.cx, i, n);
        shift_down(&mut s.cu, i, n);
        shift_down(&mut s.seg, i, n - 1);
        s.seg[i - 1] = chord;
        n -= 1;
        lossy += 1;
    }
    (n, lossy, exact)
}

/// Sets lane `k` of the three registers `r` to `v`.
#[target_feature(enable = "avx512f")]
#[inline]
fn put(r: &mut [__m512d; 3], k: usize, v: f64) {
    let m = 1u32 << k;
    let v = _mm512_set1_pd(v);
    for (c, reg) in r.iter_mut().enumerate() {
        *reg = _mm512_mask_mov_pd(*reg, (m >> (L * c)) as u8, v);
    }
}

/// The stored field shifted by Δδ and carried to the new edge `a` (the
/// portable `shifted`): three registers of x and of u, and the point count.
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
#[inline]
fn shifted(h: &ExactHistory, a: f64, d: f64) -> ([__m512d; 3], [__m512d; 3], usize) {
    let dv = _mm512_set1_pd(d);
    // SAFETY: h.x and h.u hold 16 entries.
    let (mut x, mut u) = unsafe {
        (
            [
                _mm512_loadu_pd(h.x.as_ptr()),
                _mm512_loadu_pd(h.x.as_ptr().add(L)),
                _mm512_setzero_pd(),
            ],
            [
                _mm512_add_pd(_mm512_loadu_pd(h.u.as_ptr()), dv),
                _mm512_add_pd(_mm512_loadu_pd(h.u.as_ptr().add(L)), dv),
                dv,
            ],
        )
    };
    // a history without an edge holds no field (as in the portable form)
    let stored = if h.edge > 0.0 {
        usize::from(h.len).min(MAX_POINTS)
    } else {
        0
    };
    // the points before the old edge, and the scalar x, u of point i < n
    let base = stored.max(1);
    if stored == 0 {
        put(&mut x, 0, 0.0);
        put(&mut u, 0, d);
    }
    let point = |i: usize| -> (f64, f64) {
        if i < base {
            if stored == 0 {
                (0.0, d)
            } else {
                (h.x[i], h.u[i] + d)
            }
        } else {
            (h.edge, d)
        }
    };
    let mut n = base;
    if h.edge > 0.0 {
        put(&mut x, n, h.edge);
        put(&mut u, n, d);
        n += 1;
    }
    if a > point(n - 1).0 {
        // entering springs: the segment to (a, 0)
        put(&mut x, n, a);
        put(&mut u, n, 0.0);
        return (x, u, n + 1);
    }
    // shrinking: cut at the first point at or beyond a (point 0 has x = 0 < a)
    let av = _mm512_set1_pd(a);
    let mut beyond = 0u64;
    for (c, r) in x.iter().enumerate() {
        beyond |= u64::from(_mm512_cmp_pd_mask::<_CMP_GE_OQ>(*r, av)) << (L * c);
    }
    beyond &= low(n) & !1;
    let k = if beyond != 0 {
        beyond.trailing_zeros() as usize
    } else {
        n - 1
    };
    let ((x0, u0), (x1, u1)) = (point(k - 1), point(k));
    let (q0, q1) = (x0 * x0, x1 * x1);
    let t = (a * a - q0) / (q1 - q0);
    put(&mut x, k, a);
    put(&mut u, k, u0 + t * (u1 - u0));
    (x, u, k + 1)
}

/// The field clamped to the limit lines ±λ(a² − x²), with a breakpoint
/// wherever a segment crosses one (the portable `clamped`), written to
/// `s.cx`, `s.cu`: its point count and flags.
#[target_feature(enable = "avx512f,avx512dq,avx512vl,popcnt")]
#[inline]
fn clamped(
    s: &mut Work,
    x: &[__m512d; 3],
    u: &[__m512d; 3],
    n: usize,
    lambda: f64,
    a2: f64,
) -> (usize, Flags) {
    let (lv, a2v, zero) = (
        _mm512_set1_pd(lambda),
        _mm512_set1_pd(a2),
        _mm512_setzero_pd(),
    );
    let sign = _mm512_set1_pd(-0.0);
    let (mut edge, mut upper, mut lower) = (0u64, 0u64, 0u64);
    let (mut up_pos, mut up_nz, mut lo_pos, mut lo_nz) = (0u64, 0u64, 0u64, 0u64);
    let mut held = [zero; 3];
    for c in 0..3 {
        let (xr, ur) = (x[c], u[c]);
        let lm = _mm512_mul_pd(lv, _mm512_sub_pd(a2v, _mm512_mul_pd(xr, xr)));
        let neg = _mm512_xor_pd(lm, sign);
        let e = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(lm, zero);
        let up = !e & _mm512_cmp_pd_mask::<_CMP_GE_OQ>(ur, lm);
        let lo = !e & !up & _mm512_cmp_pd_mask::<_CMP_LE_OQ>(ur, neg);
        let mut v = _mm512_mask_mov_pd(ur, lo, neg);
        v = _mm512_mask_mov_pd(v, up, lm);
        v = _mm512_mask_mov_pd(v, e, zero);
        held[c] = v;
        let (fu, fl) = (_mm512_sub_pd(ur, lm), _mm512_add_pd(ur, lm));
        let at = L * c;
        edge |= u64::from(e) << at;
        upper |= u64::from(up) << at;
        lower |= u64::from(lo) << at;
        up_pos |= u64::from(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(fu, zero)) << at;
        up_nz |= u64::from(_mm512_cmp_pd_mask::<_CMP_NEQ_UQ>(fu, zero)) << at;
        lo_pos |= u64::from(_mm512_cmp_pd_mask::<_CMP_GT_OQ>(fl, zero)) << at;
        lo_nz |= u64::from(_mm512_cmp_pd_mask::<_CMP_NEQ_UQ>(fl, zero)) << at;
        // SAFETY: the scratch arrays hold SW ≥ 24 entries.
        unsafe {
            _mm512_storeu_pd(s.lim.as_mut_ptr().add(at), lm);
        }
    }
    let m = PointMasks {
        edge,
        upper,
        lower,
        up_pos,
        up_nz,
        lo_pos,
        lo_nz,
    };
    let (flags, cross_upper, cross_lower) = m.segments(n);
    if cross_upper | cross_lower == 0 {
        // SAFETY: cx and cu hold CW ≥ 24 entries.
        unsafe {
            for (c, v) in held.iter().enumerate() {
                _mm512_storeu_pd(s.cx.as_mut_ptr().add(L * c), x[c]);
                _mm512_storeu_pd(s.cu.as_mut_ptr().add(L * c), *v);
            }
        }
        return (n, flags);
    }
    // SAFETY: the scratch arrays hold SW ≥ 24 entries.
    unsafe {
        for c in 0..3 {
            _mm512_storeu_pd(s.wx.as_mut_ptr().add(L * c), x[c]);
            _mm512_storeu_pd(s.wu.as_mut_ptr().add(L * c), u[c]);
            _mm512_storeu_pd(s.pu.as_mut_ptr().add(L * c), held[c]);
        }
    }
    insert_crossings(s, n, flags, (cross_upper, cross_lower), lambda, a2)
}

/// Keeps the entries of `keep` among the first `n` of `v`, in order, at its start.
#[target_feature(enable = "avx512f,popcnt")]
#[inline]
fn compress(v: &mut [f64; CW], keep: u64, n: usize) {
    let mut out = 0usize;
    let mut c = 0;
    while c < n {
        let m = (keep >> c) as u8;
        // SAFETY: c < n ≤ CW − 8 (at most 3·18 − 2 points); block c is loaded
        // before its store, which (out ≤ c) ends at or before c + 8, the start
        // of the next block, so no block is written before it is read.
        unsafe {
            let r = _mm512_loadu_pd(v.as_ptr().add(c));
            _mm512_mask_compressstoreu_pd(v.as_mut_ptr().add(out).cast(), m, r);
        }
        out += m.count_ones() as usize;
        c += L;
    }
}

/// Moves entries `i + 1..n` of `v` down by one.
#[target_feature(enable = "avx512f")]
#[inline]
fn shift_down(v: &mut [f64; CW], i: usize, n: usize) {
    let mut k = i;
    while k + 1 < n {
        // SAFETY: k + 9 ≤ n + 7 < CW; each block is read before the next is written.
        unsafe {
            let r = _mm512_loadu_pd(v.as_ptr().add(k + 1));
            _mm512_storeu_pd(v.as_mut_ptr().add(k), r);
        }
        k += L;
    }
}

/// The segment integrals of the clamped field (`seg[i]` from point i to i + 1).
#[target_feature(enable = "avx512f,avx512dq")]
#[inline]
fn segments(s: &mut Work, n: usize) {
    let mut at = 0;
    while at < n - 1 {
        // SAFETY: at + 9 ≤ n + 7 < CW.
        unsafe {
            let x0 = _mm512_loadu_pd(s.cx.as_ptr().add(at));
            let x1 = _mm512_loadu_pd(s.cx.as_ptr().add(at + 1));
            let u0 = _mm512_loadu_pd(s.cu.as_ptr().add(at));
            let u1 = _mm512_loadu_pd(s.cu.as_ptr().add(at + 1));
            _mm512_storeu_pd(s.seg.as_mut_ptr().add(at), integral(x0, u0, x1, u1));
        }
        at += L;
    }
}

/// [`segment`] in eight lanes: the same operations in the same order.
#[target_feature(enable = "avx512f,avx512dq")]
#[inline]
fn integral(x0: __m512d, u0: __m512d, x1: __m512d, u1: __m512d) -> __m512d {
    let (two, three) = (_mm512_set1_pd(2.0), _mm512_set1_pd(3.0));
    let width = _mm512_mul_pd(two, _mm512_sub_pd(x1, x0));
    let w0 = _mm512_mul_pd(u0, _mm512_add_pd(_mm512_mul_pd(two, x1), x0));
    let w1 = _mm512_mul_pd(u1, _mm512_add_pd(x1, _mm512_mul_pd(two, x0)));
    let num = _mm512_mul_pd(width, _mm512_add_pd(w0, w1));
    let s = _mm512_div_pd(num, _mm512_mul_pd(three, _mm512_add_pd(x1, x0)));
    let empty = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(x1, x0);
    _mm512_mask_mov_pd(s, empty, _mm512_setzero_pd())
}

/// For the overflow: the first j < n − 2 whose point j + 1, replaced by the
/// chord of its neighbours, changes ∫u q^{−1/2}dq the least (`None` if no
/// change is finite), and that chord's integral (0 for `None`).
#[target_feature(enable = "avx512f,avx512dq")]
#[inline]
fn least_change(s: &mut Work, n: usize) -> (Option<usize>, f64) {
    let inf = _mm512_set1_pd(f64::INFINITY);
    let mut best = inf;
    let mut at = 0;
    let mut finite = 0u64;
    while at < n - 2 {
        // SAFETY: at + 10 ≤ n + 8 < CW.
        unsafe {
            let x0 = _mm512_loadu_pd(s.cx.as_ptr().add(at));
            let x2 = _mm512_loadu_pd(s.cx.as_ptr().add(at + 2));
            let u0 = _mm512_loadu_pd(s.cu.as_ptr().add(at));
            let u2 = _mm512_loadu_pd(s.cu.as_ptr().add(at + 2));
            let chord = integral(x0, u0, x2, u2);
            let s0 = _mm512_loadu_pd(s.seg.as_ptr().add(at));
            let s1 = _mm512_loadu_pd(s.seg.as_ptr().add(at + 1));
            let change = _mm512_abs_pd(_mm512_sub_pd(_mm512_add_pd(s0, s1), chord));
            let valid = (low(n - 2) >> at) as u8;
            let ok = _mm512_mask_cmp_pd_mask::<_CMP_LT_OQ>(valid, change, inf);
            finite |= u64::from(ok) << at;
            best = _mm512_mask_min_pd(best, ok, best, change);
            _mm512_storeu_pd(s.chord.as_mut_ptr().add(at), chord);
            _mm512_storeu_pd(s.change.as_mut_ptr().add(at), change);
        }
        at += L;
    }
    if finite == 0 {
        return (None, 0.0);
    }
    let least = _mm512_reduce_min_pd(best);
    let lv = _mm512_set1_pd(least);
    let mut at = 0;
    while at < n - 2 {
        // SAFETY: as above.
        let change = unsafe { _mm512_loadu_pd(s.change.as_ptr().add(at)) };
        let eq = u64::from(_mm512_cmp_pd_mask::<_CMP_EQ_OQ>(change, lv)) & (finite >> at);
        if eq != 0 {
            let j = at + eq.trailing_zeros() as usize;
            return (Some(j), s.chord[j]);
        }
        at += L;
    }
    // not reached: the least is one of the finite lanes
    (None, 0.0)
}
