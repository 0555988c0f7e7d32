//! The AoS ↔ lane transposition of [`MdHistory`] records with AVX2: as
//! [`super::rows_avx512`] with 4-lane registers (two per field), the rows of each half
//! block transposed by `unpck{l,h}pd` + `vperm2f128`; the list lane by lane.

use super::{Block, MdHistory, Rows, LANES};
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
        let r: [&MdHistory; LANES] = super::by_lane(|l| &h[rows[l]]);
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
