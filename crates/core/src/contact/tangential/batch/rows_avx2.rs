//! The AoS ↔ lane transposition of [`MdHistory`] records with AVX2: as
//! [`super::rows_avx512`] with 4-lane registers (two per field), the rows of each half
//! block transposed by `unpck{l,h}pd` + `vperm2f128`. The list of the lanes that
//! take their root and its inverse by the table-driven permutes of
//! [`crate::simd::avx2`], where AVX-512 has `vcompresspd` / `vexpandpd`; the cube roots in
//! vectors, the first guess's u64 division by 3 as in `rows_avx512::cbrt` with
//! the u64 ↔ f64 conversions AVX2 lacks done by the 2⁵² bias.

use super::{Block, MdHistory, Rows, LANES, LISTED};
use crate::simd::avx2;
use core::arch::x86_64::*;

/// Byte offset of the tag bytes (`direction`, `branch`; checked in
/// [`super::rows_avx512`]).
const TAGS: usize = core::mem::offset_of!(MdHistory, direction);
const _: () = assert!(TAGS == 32 && core::mem::offset_of!(MdHistory, branch) == 33);

/// Proof that this CPU runs AVX2 (made only where it is enabled).
#[derive(Clone, Copy)]
pub(super) struct Avx2Rows(());

impl Avx2Rows {
    /// The token, inside code compiled (and run) with AVX2.
    #[target_feature(enable = "avx2")]
    pub(super) fn new() -> Self {
        Avx2Rows(())
    }
}

impl Rows for Avx2Rows {
    #[inline(always)]
    fn load(self, h: &[MdHistory], rows: &[usize; LANES]) -> Block {
        let r: [&MdHistory; LANES] = crate::simd::by_lane(|l| &h[rows[l]]);
        // SAFETY: the token exists only where AVX2 is available.
        unsafe { load(&r) }
    }

    #[inline(always)]
    fn store(self, h: &mut [MdHistory], rows: &[usize], o: &Block) {
        // SAFETY: as above.
        let (f64s, tags) = unsafe { to_rows(o) };
        // SAFETY: as above (AVX2 implies AVX).
        unsafe { write_rows(h, rows, &f64s, &tags) };
    }

    #[inline(always)]
    fn roots(self, x: &[f64; LANES]) -> [f64; LANES] {
        // SAFETY: the token exists only where AVX2 is available.
        unsafe { cbrt(x) }
    }

    #[inline(always)]
    fn list(self, theta3: &[f64; LANES], need: u8, roots: &mut [f64; LISTED], listed: usize) {
        let at: &mut [f64; LANES] = (&mut roots[listed..listed + LANES])
            .try_into()
            .expect("a block of room");
        // SAFETY: as above.
        unsafe { list(theta3, need, at) };
    }

    #[inline(always)]
    fn take(self, y: &[f64; LISTED], from: usize, need: u8, free: &[f64; LANES]) -> [f64; LANES] {
        let y: &[f64; LANES] = y[from..from + LANES].try_into().expect("a block");
        // SAFETY: as above.
        unsafe { take(y, need, free) }
    }
}

/// The lanes of `mask` packed to the front of `roots`, in lane order
/// ([`avx2::compress_f64`]); the rest is overwritten.
#[target_feature(enable = "avx2")]
#[inline]
fn list(theta3: &[f64; LANES], mask: u8, roots: &mut [f64; LANES]) {
    avx2::compress_f64(vectors(theta3), mask, roots);
}

/// `free` with the lanes of `mask` replaced by the entries of `y` in lane
/// order (the inverse of [`list`], [`avx2::expand_f64`]).
#[target_feature(enable = "avx2")]
#[inline]
fn take(y: &[f64; LANES], mask: u8, free: &[f64; LANES]) -> [f64; LANES] {
    lanes(avx2::expand_f64(y, mask, vectors(free)))
}

/// [`cbrt_unit`](super::super::md_step::cbrt_unit) of eight lanes in two
/// 4-lane vectors: the operations of `rows_avx512::cbrt` (whose comment shows
/// the first guess's ⌊t/3⌋ exact), with the conversions of integers below 2⁵²
/// to f64 as bits(v | 2⁵²) − 2⁵², and of the truncated quotients (integers
/// below 2⁵²) back as bits(q + 2⁵²) − bits(2⁵²): each exact, so the same bits.
#[target_feature(enable = "avx2")]
#[inline]
fn cbrt(x: &[f64; LANES]) -> [f64; LANES] {
    const B: i64 = 0x3FF0_0000_0000_0000;
    /// bits(2⁵²)
    const P52: i64 = 0x4330_0000_0000_0000;
    let p52 = _mm256_set1_epi64x(P52);
    let to_f64 = |v: __m256i| {
        _mm256_sub_pd(
            _mm256_castsi256_pd(_mm256_or_si256(v, p52)),
            _mm256_castsi256_pd(p52),
        )
    };
    let to_int = |f: __m256d| {
        let q = _mm256_round_pd::<{ _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC }>(f);
        _mm256_sub_epi64(
            _mm256_castpd_si256(_mm256_add_pd(q, _mm256_castsi256_pd(p52))),
            p52,
        )
    };
    let third = |v: __m256i| {
        // ⌊v/3⌋ of an integer v below 2³⁴: v·fl(1/3) + fl(1/6), truncated
        let f = _mm256_mul_pd(to_f64(v), _mm256_set1_pd(1.0 / 3.0));
        to_int(_mm256_add_pd(f, _mm256_set1_pd(1.0 / 6.0)))
    };
    let root = |xv: __m256d| {
        let t = _mm256_add_epi64(_mm256_castpd_si256(xv), _mm256_set1_epi64x(2 * B));
        let (h, l) = (
            _mm256_srli_epi64::<32>(t),
            _mm256_and_si256(t, _mm256_set1_epi64x(0xFFFF_FFFF)),
        );
        let q = third(h);
        // r = h − 3q, 3q as q + 2q
        let r = _mm256_sub_epi64(h, _mm256_add_epi64(q, _mm256_slli_epi64::<1>(q)));
        let low = third(_mm256_or_si256(_mm256_slli_epi64::<32>(r), l));
        let mut y = _mm256_castsi256_pd(_mm256_add_epi64(_mm256_slli_epi64::<32>(q), low));
        let two = _mm256_set1_pd(2.0);
        for _ in 0..3 {
            let y3 = _mm256_mul_pd(_mm256_mul_pd(y, y), y);
            let ratio = _mm256_div_pd(
                _mm256_add_pd(y3, _mm256_mul_pd(two, xv)),
                _mm256_add_pd(_mm256_mul_pd(two, y3), xv),
            );
            y = _mm256_mul_pd(y, ratio);
        }
        let at_most_zero = _mm256_cmp_pd::<_CMP_LE_OQ>(xv, _mm256_setzero_pd());
        _mm256_blendv_pd(y, _mm256_setzero_pd(), at_most_zero)
    };
    let [lo, hi] = vectors(x);
    lanes([root(lo), root(hi)])
}

/// Writes record `rows[l]` of `h` from lane `l`'s four f64 (`f64s`) and tag
/// bytes (`tags`), for `l < rows.len()`, in lane order: the write-back of both
/// the AVX2 and the AVX-512 rows (which need only AVX for it).
#[target_feature(enable = "avx")]
#[inline]
pub(super) fn write_rows(
    h: &mut [MdHistory],
    rows: &[usize],
    f64s: &[__m256d; LANES],
    tags: &[u16; LANES],
) {
    for (l, &r) in rows.iter().enumerate() {
        let p: *mut MdHistory = &mut h[r];
        // SAFETY: `p` is a valid, exclusive record (bounds-checked above); the
        // 256-bit store covers exactly its four f64 fields (offsets 0–31), and
        // `tags[l]` holds an `i8` direction and a valid `Branch` discriminant
        // (0, 1 or 2, see `to_rows`), written to offsets 32 and 33; the padding
        // is not touched.
        unsafe {
            _mm256_storeu_pd(p.cast::<f64>(), f64s[l]);
            p.cast::<u8>()
                .add(TAGS)
                .cast::<u16>()
                .write_unaligned(tags[l]);
        }
    }
}

/// `[f64; 8]` of two 4-lane vectors (lanes 0–3, 4–7).
#[inline(always)]
fn lanes(v: [__m256d; 2]) -> [f64; LANES] {
    // SAFETY: both are 64 bytes of plain f64 bits, in lane order.
    unsafe { core::mem::transmute::<[__m256d; 2], [f64; LANES]>(v) }
}

/// Two 4-lane vectors of `[f64; 8]`.
#[inline(always)]
fn vectors(a: &[f64; LANES]) -> [__m256d; 2] {
    // SAFETY: as above.
    unsafe { core::mem::transmute::<[f64; LANES], [__m256d; 2]>(*a) }
}

/// Four rows `[f t* t** np]` as the four fields' 4-lane vectors.
#[target_feature(enable = "avx2")]
#[inline]
fn transpose(r: [__m256d; 4]) -> [__m256d; 4] {
    let t0 = _mm256_unpacklo_pd(r[0], r[1]);
    let t1 = _mm256_unpackhi_pd(r[0], r[1]);
    let t2 = _mm256_unpacklo_pd(r[2], r[3]);
    let t3 = _mm256_unpackhi_pd(r[2], r[3]);
    [
        _mm256_permute2f128_pd::<0x20>(t0, t2),
        _mm256_permute2f128_pd::<0x20>(t1, t3),
        _mm256_permute2f128_pd::<0x31>(t0, t2),
        _mm256_permute2f128_pd::<0x31>(t1, t3),
    ]
}

/// The eight records `r` as lanes.
#[target_feature(enable = "avx2")]
#[inline]
fn load(r: &[&MdHistory; LANES]) -> Block {
    // SAFETY: as in `rows_avx512::load`.
    let row = |l: usize| unsafe { _mm256_loadu_pd((r[l] as *const MdHistory).cast::<f64>()) };
    let tag = |l: usize| unsafe {
        (r[l] as *const MdHistory)
            .cast::<u8>()
            .add(TAGS)
            .cast::<i16>()
            .read_unaligned()
    };
    let a = transpose([row(0), row(1), row(2), row(3)]);
    let b = transpose([row(4), row(5), row(6), row(7)]);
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
    let to_f64 = |x: __m256i| {
        [
            _mm256_cvtepi32_pd(_mm256_castsi256_si128(x)),
            _mm256_cvtepi32_pd(_mm256_extracti128_si256::<1>(x)),
        ]
    };
    Block {
        force: lanes([a[0], b[0]]),
        t_star: lanes([a[1], b[1]]),
        t_2star: lanes([a[2], b[2]]),
        normal_prev: lanes([a[3], b[3]]),
        branch: lanes(to_f64(_mm256_srli_epi32::<8>(w))),
        direction: lanes(to_f64(_mm256_srai_epi32::<24>(_mm256_slli_epi32::<24>(w)))),
    }
}

/// The lanes of `o` as eight rows and eight (direction, branch) byte pairs,
/// as `rows_avx512::to_rows` (a branch other than 1 or 2 becomes 0).
#[target_feature(enable = "avx2")]
#[inline]
fn to_rows(o: &Block) -> ([__m256d; LANES], [u16; LANES]) {
    let (f, ts, t2, np) = (
        vectors(&o.force),
        vectors(&o.t_star),
        vectors(&o.t_2star),
        vectors(&o.normal_prev),
    );
    // the transposition is its own inverse on 4 × 4
    let a = transpose([f[0], ts[0], t2[0], np[0]]);
    let b = transpose([f[1], ts[1], t2[1], np[1]]);
    let f64s = [a[0], a[1], a[2], a[3], b[0], b[1], b[2], b[3]];
    let ints =
        |v: [__m256d; 2]| _mm256_set_m128i(_mm256_cvttpd_epi32(v[1]), _mm256_cvttpd_epi32(v[0]));
    let br = ints(vectors(&o.branch));
    let known = _mm256_or_si256(
        _mm256_cmpeq_epi32(br, _mm256_set1_epi32(1)),
        _mm256_cmpeq_epi32(br, _mm256_set1_epi32(2)),
    );
    let br = _mm256_and_si256(br, known);
    let d = _mm256_and_si256(ints(vectors(&o.direction)), _mm256_set1_epi32(0xff));
    let w = _mm256_or_si256(_mm256_slli_epi32::<8>(br), d);
    // every word is at most 0x2ff: the unsigned saturating pack keeps it
    let w = _mm_packus_epi32(_mm256_castsi256_si128(w), _mm256_extracti128_si256::<1>(w));
    // SAFETY: 16 bytes of integer bits either way.
    let tags = unsafe { core::mem::transmute::<__m128i, [u16; LANES]>(w) };
    (f64s, tags)
}
