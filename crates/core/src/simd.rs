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
