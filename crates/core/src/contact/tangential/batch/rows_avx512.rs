//! The AoS ↔ lane transposition of [`MdHistory`] records with AVX-512
//! instructions: each record's four `f64` as one 256-bit access, eight of them
//! transposed by unpacks and two-source permutes, branch and direction (the two
//! bytes at offset 32) as one 16-bit access per record, widened and converted
//! to `f64` for all eight lanes at once (and back). Moves bits only: the same
//! lanes as [`super::PortableRows`].

use super::{Block, MdHistory, Rows, LANES, LISTED};
use core::arch::x86_64::*;

/// Byte offset of the two tag bytes in [`MdHistory`]: `direction`, then
/// `branch` (the layout the compiler chose, checked here).
const TAGS: usize = core::mem::offset_of!(MdHistory, direction);
const _: () = assert!(core::mem::offset_of!(MdHistory, force) == 0);
const _: () = assert!(core::mem::offset_of!(MdHistory, t_star) == 8);
const _: () = assert!(core::mem::offset_of!(MdHistory, t_2star) == 16);
const _: () = assert!(core::mem::offset_of!(MdHistory, normal_prev) == 24);
const _: () = assert!(TAGS == 32 && core::mem::offset_of!(MdHistory, branch) == 33);

/// Proof that this CPU runs AVX-512 F, DQ and VL: it can only be made where
/// those features are enabled.
#[derive(Clone, Copy)]
pub(super) struct Avx512Rows(());

impl Avx512Rows {
    /// The token, inside code compiled (and run) with AVX-512 F, DQ and VL.
    #[target_feature(enable = "avx512f,avx512dq,avx512vl")]
    pub(super) fn new() -> Self {
        Avx512Rows(())
    }
}

impl Rows for Avx512Rows {
    #[inline(always)]
    fn load(self, h: &[MdHistory], rows: &[usize; LANES]) -> Block {
        let r: [&MdHistory; LANES] = crate::simd::by_lane(|l| &h[rows[l]]);
        // SAFETY: the token exists only where the features are available.
        unsafe { load(&r) }
    }

    #[inline(always)]
    fn roots(self, x: &[f64; LANES]) -> [f64; LANES] {
        // SAFETY: the token exists only where the features are available.
        unsafe { cbrt(x) }
    }

    #[inline(always)]
    fn store(self, h: &mut [MdHistory], rows: &[usize], o: &Block) {
        // SAFETY: as above.
        let (f64s, tags) = unsafe { to_rows(o) };
        // SAFETY: as above (AVX-512 F implies AVX).
        unsafe { super::rows_avx2::write_rows(h, rows, &f64s, &tags) };
    }

    #[inline(always)]
    fn list(self, theta3: &[f64; LANES], need: u8, roots: &mut [f64; LISTED], listed: usize) {
        let at: &mut [f64; LANES] = (&mut roots[listed..listed + LANES])
            .try_into()
            .expect("a block of room");
        // SAFETY: the token exists only where the features are available.
        unsafe { list(theta3, need, at) };
    }

    #[inline(always)]
    fn take(self, y: &[f64; LISTED], from: usize, need: u8, free: &[f64; LANES]) -> [f64; LANES] {
        let y: &[f64; LANES] = y[from..from + LANES].try_into().expect("a block");
        // SAFETY: as above.
        unsafe { take(y, need, free) }
    }
}

/// [`cbrt_unit`](super::super::mindlin_deresiewicz::cbrt_unit) of eight lanes in
/// vectors: the same operations in the same order, so the same bits. The first
/// guess ⌊t/3⌋ of t = bits(x) + 2B (wrapping) is the u64 division's own result,
/// computed without one (no vector instruction divides u64): with
/// t = h 2³² + l and h = 3q + r, ⌊t/3⌋ = q 2³² + ⌊(r 2³² + l)/3⌋, both
/// quotients ⌊v/3⌋ of integers v < 2³⁴ taken in f64 without a division, as
/// v·fl(1/3) + fl(1/6) truncated: v/3 + 1/6 is q + 1/6, q + 1/2 or q + 5/6, at
/// least 1/6 from an integer, and fl(1/3) = (1 − 2⁻⁵⁴)/3 (off by < 2⁻²¹ at
/// v < 2³⁴), fl(1/6) and the two roundings (of values below 2³³, at most 2⁻²¹
/// each) move it by less than 2⁻¹⁹, so the truncation is exact.
/// Then three Halley steps y ← y (y³ + 2x)/(2y³ + x), and 0 where x ≤ 0.
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
#[inline]
fn cbrt(x: &[f64; LANES]) -> [f64; LANES] {
    const B: i64 = 0x3FF0_0000_0000_0000;
    let xv = vector(x);
    let t = _mm512_add_epi64(_mm512_castpd_si512(xv), _mm512_set1_epi64(2 * B));
    let (h, l) = (
        _mm512_srli_epi64::<32>(t),
        _mm512_and_si512(t, _mm512_set1_epi64(0xFFFF_FFFF)),
    );
    let third = |v: __m512i| {
        // ⌊v/3⌋ of an integer v below 2³⁴: v·fl(1/3) + fl(1/6), truncated
        let f = _mm512_mul_pd(_mm512_cvtepu64_pd(v), _mm512_set1_pd(1.0 / 3.0));
        _mm512_cvttpd_epu64(_mm512_add_pd(f, _mm512_set1_pd(1.0 / 6.0)))
    };
    let q = third(h);
    // r = h − 3q, 3q as q + 2q (a 64-bit multiply is three µops)
    let r = _mm512_sub_epi64(h, _mm512_add_epi64(q, _mm512_slli_epi64::<1>(q)));
    let low = third(_mm512_or_si512(_mm512_slli_epi64::<32>(r), l));
    let mut y = _mm512_castsi512_pd(_mm512_add_epi64(_mm512_slli_epi64::<32>(q), low));
    let two = _mm512_set1_pd(2.0);
    for _ in 0..3 {
        let y3 = _mm512_mul_pd(_mm512_mul_pd(y, y), y);
        let ratio = _mm512_div_pd(
            _mm512_add_pd(y3, _mm512_mul_pd(two, xv)),
            _mm512_add_pd(_mm512_mul_pd(two, y3), xv),
        );
        y = _mm512_mul_pd(y, ratio);
    }
    let at_most_zero = _mm512_cmp_pd_mask::<_CMP_LE_OQ>(xv, _mm512_setzero_pd());
    lanes(_mm512_mask_blend_pd(at_most_zero, y, _mm512_setzero_pd()))
}

/// The lanes of `mask` packed to the front of `roots` by `vcompresspd`; the
/// rest is overwritten.
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
#[inline]
fn list(theta3: &[f64; LANES], mask: u8, roots: &mut [f64; LANES]) {
    let x = _mm512_maskz_compress_pd(mask, vector(theta3));
    // SAFETY: 8 f64 into `roots`.
    unsafe { _mm512_storeu_pd(roots.as_mut_ptr(), x) };
}

/// `free` with the lanes of `mask` replaced by the entries of `y` in lane order
/// (`vexpandpd`, the inverse of [`list`]).
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
#[inline]
fn take(y: &[f64; LANES], mask: u8, free: &[f64; LANES]) -> [f64; LANES] {
    // SAFETY: the expanding load reads one f64 per set bit of `mask`, at most
    // the 8 of `y`, from its start.
    lanes(unsafe { _mm512_mask_expandloadu_pd(vector(free), mask, y.as_ptr()) })
}

/// `[f64; 8]` of a vector.
#[inline(always)]
fn lanes(v: __m512d) -> [f64; LANES] {
    // SAFETY: both are 64 bytes of plain f64 bits.
    unsafe { core::mem::transmute::<__m512d, [f64; LANES]>(v) }
}

/// A vector of `[f64; 8]`.
#[inline(always)]
fn vector(a: &[f64; LANES]) -> __m512d {
    // SAFETY: as above.
    unsafe { core::mem::transmute::<[f64; LANES], __m512d>(*a) }
}

/// The eight records `r` as lanes.
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
#[inline]
fn load(r: &[&MdHistory; LANES]) -> Block {
    // SAFETY: each pointer is a valid record; offsets 0–31 are its four f64
    // fields, 32 and 33 its direction (i8) and branch (u8), all initialised.
    let row = |l: usize| unsafe { _mm256_loadu_pd((r[l] as *const MdHistory).cast::<f64>()) };
    let tag = |l: usize| unsafe {
        (r[l] as *const MdHistory)
            .cast::<u8>()
            .add(TAGS)
            .cast::<i16>()
            .read_unaligned()
    };
    // rows l and l + 4 side by side: [f t | t2 np] of l, then of l + 4
    let z = |l: usize| _mm512_insertf64x4::<1>(_mm512_castpd256_pd512(row(l)), row(l + 4));
    let (z0, z1, z2, z3) = (z(0), z(1), z(2), z(3));
    // per 128-bit lane: (f or t2) of rows (0,1) and (2,3), then of (4,5), (6,7)
    let lo01 = _mm512_unpacklo_pd(z0, z1);
    let hi01 = _mm512_unpackhi_pd(z0, z1);
    let lo23 = _mm512_unpacklo_pd(z2, z3);
    let hi23 = _mm512_unpackhi_pd(z2, z3);
    let even = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13);
    let odd = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
    // the two bytes per record: direction (low, signed), branch (high, unsigned)
    let w = _mm_setr_epi16(
        tag(0),
        tag(1),
        tag(2),
        tag(3),
        tag(4),
        tag(5),
        tag(6),
        tag(7),
    );
    let w = _mm256_cvtepu16_epi32(w);
    let branch = _mm256_srli_epi32::<8>(w);
    let direction = _mm256_srai_epi32::<24>(_mm256_slli_epi32::<24>(w));
    Block {
        force: lanes(_mm512_permutex2var_pd(lo01, even, lo23)),
        t_star: lanes(_mm512_permutex2var_pd(hi01, even, hi23)),
        t_2star: lanes(_mm512_permutex2var_pd(lo01, odd, lo23)),
        normal_prev: lanes(_mm512_permutex2var_pd(hi01, odd, hi23)),
        branch: lanes(_mm512_cvtepi32_pd(branch)),
        direction: lanes(_mm512_cvtepi32_pd(direction)),
    }
}

/// The lanes of `o` as eight rows of four f64 and eight (direction, branch)
/// byte pairs. Lanes hold whole numbers (branch 0, 1, 2; direction in i8):
/// truncation gives what `From<Lane> for MdHistory` gives; a branch other
/// than 1 or 2 becomes 0 (loading) as there.
#[target_feature(enable = "avx512f,avx512dq,avx512vl")]
#[inline]
fn to_rows(o: &Block) -> ([__m256d; LANES], [u16; LANES]) {
    let (f, ts, t2, np) = (
        vector(&o.force),
        vector(&o.t_star),
        vector(&o.t_2star),
        vector(&o.normal_prev),
    );
    // per 128-bit lane j: (f, t*) and (t**, np) of rows 2j and 2j + 1
    let u0 = _mm512_unpacklo_pd(f, ts);
    let u1 = _mm512_unpackhi_pd(f, ts);
    let v0 = _mm512_unpacklo_pd(t2, np);
    let v1 = _mm512_unpackhi_pd(t2, np);
    let first = _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11);
    let second = _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15);
    let r02 = _mm512_permutex2var_pd(u0, first, v0);
    let r46 = _mm512_permutex2var_pd(u0, second, v0);
    let r13 = _mm512_permutex2var_pd(u1, first, v1);
    let r57 = _mm512_permutex2var_pd(u1, second, v1);
    let lo = _mm512_castpd512_pd256;
    let hi = _mm512_extractf64x4_pd::<1>;
    let f64s = [
        lo(r02),
        lo(r13),
        hi(r02),
        hi(r13),
        lo(r46),
        lo(r57),
        hi(r46),
        hi(r57),
    ];
    let b = _mm512_cvttpd_epi32(vector(&o.branch));
    let known = _mm256_cmpeq_epi32_mask(b, _mm256_set1_epi32(1))
        | _mm256_cmpeq_epi32_mask(b, _mm256_set1_epi32(2));
    let b = _mm256_maskz_mov_epi32(known, b);
    let d = _mm512_cvttpd_epi32(vector(&o.direction));
    let d = _mm256_and_si256(d, _mm256_set1_epi32(0xff));
    let w = _mm256_or_si256(_mm256_slli_epi32::<8>(b), d);
    let w = _mm256_cvtepi32_epi16(w);
    // SAFETY: 16 bytes of integer bits either way.
    let tags = unsafe { core::mem::transmute::<__m128i, [u16; LANES]>(w) };
    (f64s, tags)
}
