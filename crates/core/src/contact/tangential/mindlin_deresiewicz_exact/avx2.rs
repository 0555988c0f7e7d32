//! The per-point clamp of `mindlin-deresiewicz-exact` in AVX2 instructions,
//! for the portable step compiled for AVX2: the compiler builds the bit masks
//! of a portable loop with scalar compares there, while `vmovmskpd` gives four
//! lanes' bits at once. The same operations in the same order as
//! [`Portable`](super::Portable), so the same bits.

use super::{ClampPoints, PointMasks, Work};
use core::arch::x86_64::*;

/// Lanes of a register of `f64`.
const L: usize = 4;

/// Proof that this CPU runs AVX2: it can only be made where AVX2 is enabled.
#[derive(Clone, Copy)]
pub(super) struct Avx2(());

impl Avx2 {
    /// The token, inside code compiled (and run) with AVX2.
    #[target_feature(enable = "avx2")]
    pub(super) fn new() -> Self {
        Avx2(())
    }
}

impl ClampPoints for Avx2 {
    #[inline(always)]
    fn clamp(self, w: &mut Work, n: usize, lambda: f64, a2: f64) -> PointMasks {
        // SAFETY: the token exists only where AVX2 is available.
        unsafe { clamp(w, n, lambda, a2) }
    }
}

/// [`ClampPoints::clamp`] four lanes at a time.
#[target_feature(enable = "avx2")]
#[inline]
fn clamp(w: &mut Work, n: usize, lambda: f64, a2: f64) -> PointMasks {
    let (lv, a2v, zero) = (
        _mm256_set1_pd(lambda),
        _mm256_set1_pd(a2),
        _mm256_setzero_pd(),
    );
    let sign = _mm256_set1_pd(-0.0);
    let mut m = PointMasks::default();
    let mut at = 0;
    while at < n {
        // SAFETY: at < n ≤ 18, so at + 4 ≤ 21 < SW for every array of the
        // shifted field.
        let (x, u) = unsafe {
            (
                _mm256_loadu_pd(w.wx.as_ptr().add(at)),
                _mm256_loadu_pd(w.wu.as_ptr().add(at)),
            )
        };
        let lm = _mm256_mul_pd(lv, _mm256_sub_pd(a2v, _mm256_mul_pd(x, x)));
        let neg = _mm256_xor_pd(lm, sign);
        let e = _mm256_cmp_pd::<_CMP_LE_OQ>(lm, zero);
        let up = _mm256_andnot_pd(e, _mm256_cmp_pd::<_CMP_GE_OQ>(u, lm));
        let lo = _mm256_andnot_pd(_mm256_or_pd(e, up), _mm256_cmp_pd::<_CMP_LE_OQ>(u, neg));
        let mut v = _mm256_blendv_pd(u, neg, lo);
        v = _mm256_blendv_pd(v, lm, up);
        v = _mm256_blendv_pd(v, zero, e);
        let (fu, fl) = (_mm256_sub_pd(u, lm), _mm256_add_pd(u, lm));
        // SAFETY: as above.
        unsafe {
            _mm256_storeu_pd(w.lim.as_mut_ptr().add(at), lm);
            _mm256_storeu_pd(w.pu.as_mut_ptr().add(at), v);
        }
        let bits = |r: __m256d| (_mm256_movemask_pd(r) as u64) << at;
        m.edge |= bits(e);
        m.upper |= bits(up);
        m.lower |= bits(lo);
        m.up_pos |= bits(_mm256_cmp_pd::<_CMP_GT_OQ>(fu, zero));
        m.up_nz |= bits(_mm256_cmp_pd::<_CMP_NEQ_UQ>(fu, zero));
        m.lo_pos |= bits(_mm256_cmp_pd::<_CMP_GT_OQ>(fl, zero));
        m.lo_nz |= bits(_mm256_cmp_pd::<_CMP_NEQ_UQ>(fl, zero));
        at += L;
    }
    m
}
