//! Compress and expand with AVX2, by tables: AVX2 has no `vcompresspd` /
//! `vexpandpd` (AVX-512's), so the lanes a mask selects are moved by
//! `vpermps` / `vpermd` with indices looked up per mask. Moves bits only.
//!
//! Eight f64 lanes travel as two 4-lane vectors, each packed by the 4-bit half
//! of the mask that covers it ([`compress_f64`], [`expand_f64`]); eight u32
//! lanes as one vector, by the whole 8-bit mask ([`compress_u32`]).

use core::arch::x86_64::*;

/// Set lanes of each 4-bit mask, as the nibbles of one word (no `popcnt`,
/// which AVX2 does not imply).
const NIBBLE_COUNTS: u64 = 0x4332_3221_3221_2110;

/// The number of set bits of the 4-bit mask `m & 15`.
#[inline(always)]
pub(crate) fn count4(m: u8) -> usize {
    (NIBBLE_COUNTS >> (4 * (m & 15)) & 15) as usize
}

/// The number of set bits of an 8-bit mask.
#[inline(always)]
pub(crate) fn count8(m: u8) -> usize {
    count4(m) + count4(m >> 4)
}

/// Per 4-bit mask, the `vpermps` indices (two 32-bit halves per f64) that pack
/// the set lanes of a 4-lane vector to its front, in lane order (the slots past
/// them take lane 0).
static PACK: [[i32; 8]; 16] = permute_table(false);

/// Per 4-bit mask, the `vpermps` indices that send the front entries of a
/// 4-lane vector, in order, to its set lanes (the inverse of [`PACK`]; the
/// other lanes take entry 0 and are blended away).
static EXPAND: [[i32; 8]; 16] = permute_table(true);

/// Per 4-bit mask, all ones in the f64 lanes it sets (`vblendvpd`'s selector).
static LANE_MASK: [[i64; 4]; 16] = lane_mask_table();

/// Per 8-bit mask, the set lanes in order, then lane 0 (the `vpermd` indices
/// that pack the set u32 lanes of an 8-lane vector to its front), as bytes.
static PACK8: [[u8; 8]; 256] = pack8_table();

/// Builds [`PACK`] (`expand` false: for mask `m`, slot `j` takes the `j`-th
/// set lane) or [`EXPAND`] (true: the `j`-th set lane takes slot `j`), as
/// pairs of 32-bit indices per f64.
const fn permute_table(expand: bool) -> [[i32; 8]; 16] {
    let mut t = [[0; 8]; 16];
    let mut m = 0;
    while m < 16 {
        let (mut l, mut j) = (0usize, 0usize);
        while l < 4 {
            if m >> l & 1 == 1 {
                let (to, from) = if expand { (l, j) } else { (j, l) };
                t[m][2 * to] = 2 * from as i32;
                t[m][2 * to + 1] = 2 * from as i32 + 1;
                j += 1;
            }
            l += 1;
        }
        m += 1;
    }
    t
}

/// Builds [`LANE_MASK`]: for mask `m`, −1 in the lanes it sets, 0 elsewhere.
const fn lane_mask_table() -> [[i64; 4]; 16] {
    let mut t = [[0; 4]; 16];
    let mut m = 0;
    while m < 16 {
        let mut l = 0;
        while l < 4 {
            if m >> l & 1 == 1 {
                t[m][l] = -1;
            }
            l += 1;
        }
        m += 1;
    }
    t
}

/// Builds [`PACK8`].
const fn pack8_table() -> [[u8; 8]; 256] {
    let mut t = [[0; 8]; 256];
    let mut m = 0;
    while m < 256 {
        let (mut l, mut j) = (0usize, 0usize);
        while l < 8 {
            if m >> l & 1 == 1 {
                t[m][j] = l as u8;
                j += 1;
            }
            l += 1;
        }
        m += 1;
    }
    t
}

/// Row `m & 15` of a table of 32-byte rows as a vector.
#[target_feature(enable = "avx2")]
#[inline]
fn row<T>(t: &[T; 16], m: u8) -> __m256i {
    const { assert!(core::mem::size_of::<T>() == 32) };
    // SAFETY: `m & 15` is in bounds and each row is 32 bytes of integers.
    unsafe { _mm256_loadu_si256((&t[usize::from(m & 15)] as *const T).cast::<__m256i>()) }
}

/// The set lanes of `mask` (bit `l` for lane `l`; lanes 0–3 in `v[0]`, 4–7 in
/// `v[1]`) stored to the front of `dst`, in lane order: each half's set lanes
/// permuted to its front ([`PACK`]) and stored, the high half's just after the
/// low half's. The entries of `dst` past them are overwritten.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn compress_f64(v: [__m256d; 2], mask: u8, dst: &mut [f64; 8]) {
    let pack = |v: __m256d, m: u8| {
        _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), row(&PACK, m)))
    };
    let (lo, hi) = (pack(v[0], mask & 15), pack(v[1], mask >> 4));
    let p = dst.as_mut_ptr();
    // SAFETY: 4 f64 at entry 0 and 4 at entry count4(..) ≤ 4: within the 8 of `dst`.
    unsafe {
        _mm256_storeu_pd(p, lo);
        _mm256_storeu_pd(p.add(count4(mask)), hi);
    }
}

/// `free` with the set lanes of `mask` replaced by the entries of `y` in lane
/// order (the inverse of [`compress_f64`]): each half's entries loaded from
/// where its first one lies, sent to its set lanes ([`EXPAND`]) and blended
/// into `free`.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn expand_f64(y: &[f64; 8], mask: u8, free: [__m256d; 2]) -> [__m256d; 2] {
    let p = y.as_ptr();
    // SAFETY: 4 f64 at entry 0 and 4 at entry count4(..) ≤ 4: within the 8 of `y`.
    let (y_lo, y_hi) = unsafe { (_mm256_loadu_pd(p), _mm256_loadu_pd(p.add(count4(mask)))) };
    let expand = |y: __m256d, free: __m256d, m: u8| {
        let x = _mm256_permutevar8x32_ps(_mm256_castpd_ps(y), row(&EXPAND, m));
        _mm256_blendv_pd(
            free,
            _mm256_castps_pd(x),
            _mm256_castsi256_pd(row(&LANE_MASK, m)),
        )
    };
    [
        expand(y_lo, free[0], mask & 15),
        expand(y_hi, free[1], mask >> 4),
    ]
}

/// The set u32 lanes of `mask` stored to the front of `dst`, in lane order
/// (one `vpermd` by the [`PACK8`] row); the entries past them are overwritten.
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) fn compress_u32(v: __m256i, mask: u8, dst: &mut [u32; 8]) {
    let at = &PACK8[usize::from(mask)];
    // SAFETY: the row is 8 bytes; the store covers the 32 bytes of `dst`.
    unsafe {
        let idx = _mm256_cvtepu8_epi32(_mm_loadl_epi64(at.as_ptr().cast()));
        _mm256_storeu_si256(dst.as_mut_ptr().cast(), _mm256_permutevar8x32_epi32(v, idx));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The set lanes of `mask` in order: what every compress must store first.
    fn reference<T: Copy>(v: &[T; 8], mask: u8) -> Vec<T> {
        (0..8)
            .filter(|l| mask >> l & 1 == 1)
            .map(|l| v[l])
            .collect()
    }

    fn avx2() -> bool {
        std::arch::is_x86_feature_detected!("avx2")
    }

    /// Every mask: the compressed front equals the set lanes in order, the
    /// counts match `count_ones`, and expanding the compressed front back over
    /// `free` gives the set lanes their values and the others `free`'s.
    #[test]
    fn compress_and_expand_move_the_set_lanes_in_order_for_every_mask() {
        if !avx2() {
            eprintln!("no AVX2 on this CPU: nothing to test");
            return;
        }
        let v: [f64; 8] = std::array::from_fn(|l| 1.5 + l as f64);
        let free: [f64; 8] = std::array::from_fn(|l| -(l as f64) - 0.25);
        let k: [u32; 8] = std::array::from_fn(|l| 100 + l as u32);
        for mask in 0..=255u8 {
            let want = reference(&v, mask);
            assert_eq!(count8(mask), mask.count_ones() as usize);
            assert_eq!(count4(mask), (mask & 15).count_ones() as usize);
            let mut dst = [f64::NAN; 8];
            let mut dk = [0u32; 8];
            // SAFETY: AVX2 was detected above.
            let back = unsafe {
                let vv = core::mem::transmute::<[f64; 8], [__m256d; 2]>(v);
                compress_f64(vv, mask, &mut dst);
                compress_u32(core::mem::transmute::<[u32; 8], __m256i>(k), mask, &mut dk);
                let ff = core::mem::transmute::<[f64; 8], [__m256d; 2]>(free);
                core::mem::transmute::<[__m256d; 2], [f64; 8]>(expand_f64(&dst, mask, ff))
            };
            assert_eq!(&dst[..want.len()], &want[..], "mask {mask:08b}");
            assert_eq!(
                &dk[..want.len()],
                &reference(&k, mask)[..],
                "mask {mask:08b}"
            );
            for l in 0..8 {
                let expect = if mask >> l & 1 == 1 { v[l] } else { free[l] };
                assert_eq!(
                    back[l].to_bits(),
                    expect.to_bits(),
                    "mask {mask:08b} lane {l}"
                );
            }
        }
    }
}
