//! Helpers of the branch-free code that runs in SIMD lanes.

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

/// Lanes of the block loops (8 f64: one AVX-512 register, two AVX2 ones).
pub(crate) const LANES: usize = 8;

/// `[f(0), f(1), …, f(LANES − 1)]`, built element by element like
/// `std::array::from_fn` but always inlined: an outlined `from_fn` is compiled
/// without the caller's target features (its loop then ran in SSE2).
#[inline(always)]
pub(crate) fn by_lane<T, F: Fn(usize) -> T>(f: F) -> [T; LANES] {
    const _: () = assert!(LANES == 8);
    [f(0), f(1), f(2), f(3), f(4), f(5), f(6), f(7)]
}
