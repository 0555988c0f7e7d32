//! Helpers of the branch-free code that runs in SIMD lanes.

#[cfg(target_arch = "x86_64")]
#[allow(unsafe_code)]
pub(crate) mod avx2;

/// `[f(0), f(1), …, f(7)]`, a block of eight SIMD lanes built element by
/// element like `std::array::from_fn` but always inlined: an outlined
/// `from_fn` is compiled without the caller's target features (its loop then
/// ran in SSE2). Arrays built so, rather than stored lane by lane into a
/// zeroed block, stay in registers.
#[inline(always)]
pub(crate) fn by_lane<T, F: Fn(usize) -> T>(f: F) -> [T; 8] {
    [f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)]
}

/// `if c { a } else { b }`, written so that the compiler emits a select (a blend
/// across lanes), not a branch.
#[inline(always)]
pub(crate) fn sel(c: bool, a: f64, b: f64) -> f64 {
    if c {
        a
    } else {
        b
    }
}

/// Asks the CPU to bring the cache lines of `s` into its first-level cache
/// (`prefetcht0`): a hint, which changes no result.
#[inline(always)]
#[allow(unsafe_code)]
pub(crate) fn prefetch<T>(s: &[T]) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // from the start of the line that holds the first byte, so that the line
        // of the last byte is fetched too
        let first = s.as_ptr().cast::<i8>();
        let skew = first as usize % 64;
        let line = first.wrapping_sub(skew);
        let mut at = 0;
        while at < skew + core::mem::size_of_val(s) {
            // SAFETY: a prefetch neither reads nor writes memory and cannot
            // fault, whatever the address.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(line.wrapping_add(at)) };
            at += 64;
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = s;
}
